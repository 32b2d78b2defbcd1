#!/usr/bin/env bash
# tools/fuzz.sh — build the libFuzzer targets (fuzz/*_fuzzer.cpp) with clang-14
# and ASan+UBSan, then fuzz each for a bounded time.
#
#   tools/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]    (default 600 s; targets: scene mesh)
#
# Builds into build-fuzz/ (only the sources the targets need, not the whole
# project). Each target starts from its committed seed corpus
# fuzz/corpus/TARGET/ and grows a working corpus in build-fuzz/corpus-TARGET/
# (not committed). Crashing inputs land in build-fuzz/crashes-TARGET/; after
# a fix, copy them into fuzz/corpus/TARGET/regressions/ so that the g++
# replay ctests (fuzz_replay_TARGET, run on every CI run) keep them fixed.
# Debian packages: clang-14 libclang-rt-14-dev (not needed by CI).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene mesh)
CXX=${CXX:-clang++-14}
out=build-fuzz
mkdir -p "$out/obj"

flags=(-std=c++20 -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined
       -ffp-contract=off -I. -DTESSERA_VERSION=\"fuzz\")
# What the targets link: the scene parser and mesh loader with what they call.
sources=(scenes/scene_file.cpp scenes/json_fields.cpp scenes/parse_camera.cpp scenes/parse_lights_materials.cpp
         scenes/parse_objects.cpp scenes/input_file.cpp scenes/mesh_loader.cpp scenes/shapes.cpp
         scenes/memory_budget.cpp scenes/child_import.cpp
         shading/normals.cpp shading/lighting.cpp raster/index_validation.cpp)
objects=()
for src in "${sources[@]}"; do
  obj="$out/obj/$(echo "$src" | tr / _).o"
  if [ ! -f "$obj" ] || [ "$src" -nt "$obj" ] || [ -n "$(find scenes shading raster -name '*.h' -newer "$obj" | head -1)" ]; then
    echo "fuzz.sh: compiling $src"
    "$CXX" "${flags[@]}" -fsanitize=fuzzer-no-link -c "$src" -o "$obj"
  fi
  objects+=("$obj")
done

for target in "${targets[@]}"; do
  exe="$out/${target}_fuzzer"
  echo "fuzz.sh: linking $exe"
  "$CXX" "${flags[@]}" -fsanitize=fuzzer "fuzz/${target}_fuzzer.cpp" "${objects[@]}" -lassimp -o "$exe"
done

for target in "${targets[@]}"; do
  corpus="$out/corpus-$target"
  crashes="$out/crashes-$target"
  mkdir -p "$corpus" "$crashes"
  echo "fuzz.sh: fuzzing $target for $seconds s (corpus $corpus, crashes in $crashes)"
  # -fork=1 with -ignore_ooms/-ignore_timeouts: keep going past inputs that
  # only ask for too much memory or time (a scene within --max-memory's
  # default may still exceed libFuzzer's -rss_limit_mb),
  # stop at the first real crash. The seed corpus is read, never written.
  # Leaks: off for the mesh target, whose first finding was a leak inside
  # assimp 5.2.5's X importer on a malformed file (third-party, not fixable
  # here; see docs/robustness.md), which would stop every run.
  leaks=1
  [ "$target" = mesh ] && leaks=0
  ASAN_OPTIONS=detect_leaks=$leaks:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "$out/${target}_fuzzer" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 -max_len=65536 \
      -fork=1 -ignore_ooms=1 -ignore_timeouts=1 -artifact_prefix="$crashes/" \
      "$corpus" "fuzz/corpus/$target" 2>&1 | tee "$out/fuzz-$target.log" | grep -E '^#|ERROR|Done|INFO: fuzzed' || true
done
