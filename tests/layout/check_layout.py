#!/usr/bin/env python3
"""The house's rules, checked against the tree (docs/design.md, "Layout").

- src/ is one folder per layer; a file includes only its own layer and the
  layers below it (LAYERS, bottom up), save the arrows in UPWARD, each with why.
- No C++ file of src/, tests/ or runs/ is over 500 lines.
- Kernels and stages make no MPI call and include no <mpi.h>; kernels write
  no output.
- CMakeLists.txt's FLOE_LAUNCHES names every macro and function of
  src/backend/ that launches a kernel (so a host-only file that launches one
  stops the configure).
- Every kernel header src/kernels/*_k.hpp is included by a test.
- README.md's Layout section names every folder of src/ and nothing else.
Prints each break with its file and exits 1 if there is one.
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else '.').resolve()
SRC = ROOT / 'src'
LAYERS = ['backend', 'model', 'kernels', 'decomposition', 'solvers', 'state', 'stages', 'setup',
          'io', 'driver', 'tools']
# (from layer, to layer): why that arrow runs back up. None today.
UPWARD = {}
MOST_LINES = 500
errors = []


def layer_of(rel):
    """The layer of a path under src/ ('main' for src/main.cpp, the top)."""
    parts = pathlib.PurePosixPath(rel).parts
    return parts[0] if len(parts) > 1 else 'main'


def rank(layer):
    return len(LAYERS) if layer == 'main' else LAYERS.index(layer)


cpp = [p for p in SRC.rglob('*') if p.suffix in ('.cpp', '.hpp', '.cu')]
for p in cpp:
    rel = p.relative_to(SRC).as_posix()
    here = layer_of(rel)
    if here != 'main' and here not in LAYERS:
        errors.append(f'src/{rel}: folder {here}/ is not a layer ({", ".join(LAYERS)})')
        continue
    for n, line in enumerate(p.read_text().splitlines(), 1):
        m = re.match(r'#include "([^"]+)"', line)
        if not m or not (SRC / m.group(1)).exists():
            continue
        there = layer_of(m.group(1))
        if rank(there) > rank(here) and (here, there) not in UPWARD:
            errors.append(f'src/{rel}:{n}: {here}/ includes {m.group(1)}, a layer above it')

for folder in ('src', 'tests', 'runs'):
    for p in (ROOT / folder).rglob('*'):
        if p.suffix in ('.cpp', '.hpp', '.cu', '.h') and p.is_file():
            lines = len(p.read_text().splitlines())
            if lines > MOST_LINES:
                errors.append(f'{p.relative_to(ROOT)}: {lines} lines (at most {MOST_LINES})')

mpi_call = re.compile(r'\bMPI_[A-Z][a-z_]+\s*\(')
for layer in ('kernels', 'stages'):
    for p in (SRC / layer).rglob('*'):
        if p.suffix not in ('.cpp', '.hpp'):
            continue
        for n, line in enumerate(p.read_text().splitlines(), 1):
            code = line.split('//')[0]
            if mpi_call.search(code) or '<mpi.h>' in code:
                errors.append(f'{p.relative_to(ROOT)}:{n}: MPI in {layer}/ (the decomposition '
                              'makes the exchanges)')
            if layer == 'kernels' and re.search(r'\b(printf|fprintf|std::cout|std::cerr)\b', code):
                errors.append(f'{p.relative_to(ROOT)}:{n}: output from a kernel')

cmake = (ROOT / 'CMakeLists.txt').read_text()
m = re.search(r'set\(FLOE_LAUNCHES "([^"]*)"\)', cmake)
listed = set(re.findall(r'([A-Za-z_]+)', m.group(1))) if m else set()
if not m:
    errors.append('CMakeLists.txt: no FLOE_LAUNCHES list')
launchers = set()
for p in (SRC / 'backend').glob('*.hpp'):
    text = p.read_text()
    # Macros that take a loop body, and the lambda macro itself.
    launchers |= set(re.findall(r'#define (FLOE_(?:FOR|SUM|MAX|KERNEL))\(', text))
    if '#define FLOE_LAMBDA' in text:
        launchers.add('FLOE_LAMBDA')
    # Templates whose body launches: each function that calls check_launch.
    for fn in re.finditer(r'\n(?:template <[^\n]*>\n)?[\w:<>, ]+? (\w+)\([^)]*\) \{(.*?)\n\}', text,
                          re.S):
        if 'check_launch(' in fn.group(2) or '<<<' in fn.group(2):
            launchers.add(fn.group(1))
for name in sorted(launchers - listed):
    errors.append(f'CMakeLists.txt: FLOE_LAUNCHES leaves out {name} (src/backend/ launches through it)')

# The headers the tests reach: what they include, and what those include.
reached, todo = set(), []
for p in (ROOT / 'tests').rglob('*.cpp'):
    todo += re.findall(r'#include "([^"]+)"', p.read_text())
while todo:
    h = todo.pop()
    if h in reached or not (SRC / h).exists():
        continue
    reached.add(h)
    todo += re.findall(r'#include "([^"]+)"', (SRC / h).read_text())
for p in sorted((SRC / 'kernels').glob('*_k.hpp')):
    if f'kernels/{p.name}' not in reached:
        errors.append(f'src/kernels/{p.name}: no test includes it')

readme = (ROOT / 'README.md').read_text()
sec = re.search(r'\n## Layout\n(.*?)(\n## |\Z)', readme, re.S)
if not sec:
    errors.append('README.md: no Layout section')
else:
    named = set(re.findall(r'^\s*src/(\w+)/', sec.group(1), re.M))
    folders = {d.name for d in SRC.iterdir() if d.is_dir()}
    for f in sorted(folders - named):
        errors.append(f'README.md, Layout: src/{f}/ is not named')
    for f in sorted(named - folders):
        errors.append(f'README.md, Layout: src/{f}/ does not exist')
    for p in sorted((SRC / 'kernels').glob('*_k.hpp')):
        topic = p.name[:-len('_k.hpp')]
        if topic not in sec.group(1):
            errors.append(f'README.md, Layout: the kernels\' list leaves out {topic} ({p.name})')

for e in errors:
    print(e)
print(f'layout: {len(cpp)} files in {len(LAYERS)} layers; {len(errors)} break(s)')
sys.exit(1 if errors else 0)
