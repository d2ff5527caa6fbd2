#!/usr/bin/env bash
# Builds the scene-parser and command-line fuzzers with clang (libFuzzer, AddressSanitizer,
# UndefinedBehaviorSanitizer) and runs it for a bounded time from the
# project's scenes as the seed corpus. Fails on any crash, leak or uncaught
# exception (libFuzzer keeps the input as crash-*).
#   tests/fuzz/fuzz_scene.sh ROOT BUILD_DIR [seconds, default 60]
set -euo pipefail
root=$(cd "$1" && pwd) build=$(mkdir -p "$2" && cd "$2" && pwd) seconds=${3:-60}
bin=$build/fuzz_scene
clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$root/src" "$root/tests/fuzz/fuzz_scene.cpp" "$root"/src/setup/scene_*.cpp \
  "$root/src/model/scene.cpp" "$root/src/model/mesh.cpp" "$root/src/setup/seed_lattice.cpp" \
  -lyaml-cpp -o "$bin"
corpus=$build/fuzz_corpus
mkdir -p "$corpus"
cp "$root"/runs/*.yaml "$root"/runs/validation/*.yaml "$root"/runs/stability/*.yaml "$corpus"/
cd "$build"
"$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 "$corpus"

# The command line the same way, from the README's and the scripts' own commands.
args=$build/fuzz_args
clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$root/src" "$root/tests/fuzz/fuzz_args.cpp" "$root/src/driver/args.cpp" -o "$args"
args_corpus=$build/fuzz_args_corpus
mkdir -p "$args_corpus"
printf '%s\0' run runs/default.yaml --out out/a --steps 2 -pressure_ksp_monitor > "$args_corpus/run"
printf '%s\0' render out --size 1280x720 --camera 1,2,3,0,0,0 --fps 24 > "$args_corpus/render"
printf '%s\0' run s.yaml --set time.frames=10 --restart out --preview 5 --check > "$args_corpus/set"
"$args" -max_total_time="$(( seconds / 3 + 1 ))" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  "$args_corpus"
echo "fuzz: ok"
