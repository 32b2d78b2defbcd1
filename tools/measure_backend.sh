#!/bin/sh
# The issue-6 back-end figures in one run: the raster stage (--stats
# ms_per_stage.raster, median of REPEAT frames) of the bunny in Phong at
# 1080p and 2160p and of one full-screen 1080p Phong layer, per instruction
# set, 2 threads; then the pure-shading floor (../shared/tools/phong_floor.cpp
# if present). Usage, from the repository root: tools/measure_backend.sh [BUILD_DIR]
set -eu
build=${1:-build}
repeat=${REPEAT:-10}
threads=${THREADS:-2}
tessera="$build/bin/tessera"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
raster_ms() {  # scene isa -> median raster ms
  "$tessera" render "$1" -o "$out/img.png" --repeat "$repeat" --threads "$threads" --isa "$2" --stats "$out/s.json" >/dev/null 2>&1
  python3 -c "import json,sys; s=json.load(open('$out/s.json')); print('%.1f' % s['ms_per_stage']['raster'])"
}
isas=""
for isa in scalar sse4 avx2 avx512; do
  if "$tessera" render bench/scenes/fullscreen-phong-1080p.json -o "$out/probe.png" --isa "$isa" --size 64x36 >/dev/null 2>&1; then
    isas="$isas $isa"
  fi
done
echo "| scene | $(echo $isas | sed 's/ / | /g') |"
echo "|---|$(for i in $isas; do printf -- '---|'; done)"
for scene in bench/scenes/bunny-phong.json bench/scenes/bunny-phong-2160p.json bench/scenes/fullscreen-phong-1080p.json; do
  [ -f "$scene" ] || continue
  row="| $(basename "$scene" .json) |"
  for isa in $isas; do row="$row $(raster_ms "$scene" "$isa") |"; done
  echo "$row"
done
floor=../shared/tools/phong_floor.cpp
if [ -f "$floor" ]; then
  g++ -O3 -march=native -ffast-math -fopenmp-simd "$floor" -lmvec -lpthread -o "$out/phong_floor"
  "$out/phong_floor" | grep 'threads=2'
fi
echo "raster stage, ms, median of $repeat frames, $threads threads; $(nproc) CPUs: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load $(cut -d' ' -f1-3 /proc/loadavg)"
