#!/bin/sh
# The back end's three figures in one run, so that every figure sees the same
# minutes of this shared machine:
#  1. the raster stage of the bunny in Phong at 1080p (and at 2160p) against
#     another tessera binary (for example one built before a change to the
#     back end), 2 threads, alternated rounds (tools/ab_render.sh);
#  2. the full-screen 1080p Phong layer's raster stage against the shading
#     floor, alternated rounds (tools/floor_ratio.sh, which runs
#     bench/shading_floor_bench.cpp);
#  3. the raster stage per instruction set (tools/measure_backend.sh); that
#     every target writes the same bytes is a test (scenes tests,
#     IsaIdentity.EveryReferenceSceneAndPathIsBitIdenticalOnEveryTarget),
#     not measured here.
# OLD_BIN is a tessera binary built from another revision REV with the same
# flags, e.g.
#   git worktree add /tmp/old REV && cmake -S /tmp/old -B /tmp/old/build -G Ninja \
#     -DCMAKE_BUILD_TYPE=Release && ninja -C /tmp/old/build tessera
# Usage, from the repository root: tools/backend_floors.sh BUILD_DIR OLD_BIN
# ROUNDS (default 7) sets the rounds of 1 and 2. Takes about a minute.
set -eu
build=$1
old=$2
rounds=${ROUNDS:-7}
root=$(cd "$(dirname "$0")/.." && pwd)
echo "== 1. bunny raster stage, A: $old and B: $build/bin/tessera, 2 threads, $rounds rounds"
for scene in bunny-phong bunny-phong-2160p; do
  echo "$scene:"
  FORMAT=png "$root/tools/ab_render.sh" "$rounds" 2 10 "$scene" "$old" "$build/bin/tessera"
done
echo "== 2. full-screen layer against the shading floor"
ROUNDS=$rounds "$root/tools/floor_ratio.sh" "$build"
echo "== 3. raster stage per instruction set"
"$root/tools/measure_backend.sh" "$build"
