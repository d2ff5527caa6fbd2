#!/usr/bin/env bash
# Builds the scene-parser fuzzer with clang (libFuzzer, AddressSanitizer,
# UndefinedBehaviorSanitizer) and runs it for a bounded time from the
# project's scenes as the seed corpus. Fails on any crash, leak or uncaught
# exception (libFuzzer keeps the input as crash-*).
#   tests/fuzz/fuzz_scene.sh ROOT BUILD_DIR [seconds, default 60]
set -euo pipefail
root=$(cd "$1" && pwd) build=$(mkdir -p "$2" && cd "$2" && pwd) seconds=${3:-60}
bin=$build/fuzz_scene
clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$root/include" -I"$root" "$root/tests/fuzz/fuzz_scene.cpp" "$root/src/setup/scene.cpp" \
  "$root/src/tools/mesh.cpp" "$root/src/setup/seed_lattice.cpp" -lyaml-cpp -o "$bin"
corpus=$build/fuzz_corpus
mkdir -p "$corpus"
cp "$root"/runs/*.yaml "$root"/runs/validation/*.yaml "$root"/runs/stability/*.yaml "$corpus"/
cd "$build"
"$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 "$corpus"
echo "fuzz: ok"
