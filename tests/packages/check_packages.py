#!/usr/bin/env python3
"""Every header the build compiled against, and every library floe links, comes from
a Debian package that scripts/setup.sh (without --tests) installs, by name or through
apt's dependencies.

  check_packages.py SOURCE_DIR BUILD_DIR BINARY [BINARY ...]

The headers are read from the compiler's dependency files (*.o.d under BUILD_DIR), the
libraries from ldd; `dpkg -S` names the package of each file, and `apt-cache depends
--recurse` what setup.sh's packages pull in. Packages marked Essential are on every
Debian machine and count as installed. Files under SOURCE_DIR or BUILD_DIR are the
project's own; files under /usr/local (CUDA's toolkit) are not Debian's and are listed
apart. A header or library of a package that setup.sh does not bring fails the check,
named with its package (the fresh-machine failure of a package that happens to be on
this machine for another reason). Prints "packages: ok" when all are accounted for.
"""
import glob
import os
import re
import subprocess
import sys


def dependency_files(build_dir):
    """Headers named in the compiler's dependency files (make syntax: target: deps \\)."""
    headers = set()
    for path in glob.glob(os.path.join(build_dir, "**", "*.o.d"), recursive=True):
        with open(path, errors="replace") as f:
            text = f.read().replace("\\\n", " ")
        for line in text.splitlines():
            if ":" not in line:
                continue
            _, deps = line.split(":", 1)
            headers.update(d for d in deps.split() if d.startswith("/"))
    return headers


def linked_libraries(binary):
    out = subprocess.run(["ldd", binary], capture_output=True, text=True, check=True).stdout
    return {m.group(1) for m in re.finditer(r"=>\s+(/\S+)", out)}


def candidates(path):
    """The names dpkg may have recorded for a file: as given, resolved, and either side of
    the merged /usr (Debian 12 records /lib/... for files that live in /usr/lib/...)."""
    names = [os.path.normpath(path), os.path.realpath(path)]
    for n in list(names):
        if n.startswith("/usr/"):
            names.append(n[4:])
        else:
            names.append("/usr" + n)
    seen = []
    for n in names:
        if n not in seen:
            seen.append(n)
    return seen


def owners(paths):
    """file -> package for the files dpkg knows (one dpkg call for all the names)."""
    names = {}
    for p in paths:
        for c in candidates(p):
            names.setdefault(c, p)
    found = {}
    keys = sorted(names)
    for i in range(0, len(keys), 500):
        out = subprocess.run(["dpkg-query", "-S"] + keys[i:i + 500], capture_output=True,
                             text=True).stdout
        for line in out.splitlines():
            m = re.match(r"^(.+?): (/.*)$", line)
            if not m or m.group(2) not in names:
                continue
            pkg = m.group(1).split(",")[0].split(":")[0].strip()  # "libfoo-dev:amd64"
            found.setdefault(names[m.group(2)], pkg)
    return found


def installed_by(packages):
    """The packages the named ones pull in through apt's dependencies (not recommends)."""
    cmd = ["apt-cache", "depends", "--recurse", "--installed", "--no-recommends",
           "--no-suggests", "--no-conflicts", "--no-breaks", "--no-replaces",
           "--no-enhances"] + packages
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    closure = set()
    for line in out.splitlines():
        if line and not line[0].isspace() and not line.startswith("<"):
            closure.add(line.strip().split(":")[0])
    return closure


def essential():
    out = subprocess.run(["dpkg-query", "-W", "-f", "${Package} ${Essential}\n"],
                         capture_output=True, text=True, check=True).stdout
    return {l.split()[0] for l in out.splitlines() if l.endswith(" yes")}


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    source, build, binaries = (os.path.realpath(sys.argv[1]), os.path.realpath(sys.argv[2]),
                               sys.argv[3:])
    setup = os.path.join(source, "scripts", "setup.sh")
    named = subprocess.run(["bash", setup, "--list"], capture_output=True, text=True,
                           check=True).stdout.split()
    files = {h: "header" for h in dependency_files(build)}
    for b in binaries:
        files.update({l: "library of " + os.path.basename(b) for l in linked_libraries(b)})
    if not [k for k, v in files.items() if v == "header"]:
        sys.exit(f"packages: no dependency files (*.o.d) under {build}: is it a build folder?")
    ours = lambda p: os.path.realpath(p).startswith((source + "/", build + "/"))
    outside = sorted(p for p in files if not ours(p) and p.startswith("/usr/local/"))
    debian = sorted(p for p in files if not ours(p) and not p.startswith("/usr/local/"))
    pkg_of = owners(debian)
    have = installed_by(named) | essential()
    missing, unowned = {}, []
    for p in debian:
        if p not in pkg_of:
            unowned.append(p)
        elif pkg_of[p] not in have:
            missing.setdefault(pkg_of[p], []).append(p)
    print(f"packages: setup.sh names {len(named)} packages, which bring {len(have)} "
          f"(with the essential ones); the build uses {len(debian)} files of "
          f"{len({pkg_of[p] for p in pkg_of})} packages, {len(outside)} under /usr/local")
    for pkg, paths in sorted(missing.items()):
        print(f"packages: {pkg} is not installed by scripts/setup.sh, yet the build uses "
              f"{len(paths)} of its files, e.g. {paths[0]} ({files[paths[0]]})")
    for p in unowned:
        print(f"packages: {p} ({files[p]}) belongs to no Debian package")
    if missing or unowned:
        sys.exit(1)
    print("packages: ok")


if __name__ == "__main__":
    main()
