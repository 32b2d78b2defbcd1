#!/bin/sh
# The back end per instruction set in one run: the raster stage (--stats
# ms_per_stage.raster, median of REPEAT frames) of the bunny in Phong at
# 1080p and 2160p and of one full-screen 1080p Phong layer, per instruction
# set, THREADS threads (default 2); then the shading floor
# (bench/shading_floor_bench.cpp, target tessera_shading_floor_bench, built
# in BUILD_DIR if it is not there), its 2-thread median.
# Usage, from the repository root: tools/measure_backend.sh [BUILD_DIR]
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
floor_bin="$build/bin/tessera_shading_floor_bench"
[ -x "$floor_bin" ] || cmake --build "$build" --target tessera_shading_floor_bench >/dev/null
"$floor_bin" --benchmark_filter='/threads:2/' --benchmark_format=json 2>/dev/null |
  python3 -c "
import json, sys
runs = {}
for b in json.load(sys.stdin)['benchmarks']:
    if 'aggregate_name' in b:
        runs.setdefault(b['run_name'].split('/')[0], {})[b['aggregate_name']] = b['real_time']
for name, label in (('BM_ShadingFloor_BlinnPhong1080p', 'streaming'), ('BM_ShadingFloor_BlinnPhong1080pInCache', 'in cache')):
    a = runs[name]
    print('shading floor (%s), 2 threads: median %.2f ms, min %.2f ms' % (label, a['median'], a['min']))"
echo "raster stage, ms, median of $repeat frames, $threads threads; $(nproc) CPUs: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load $(cut -d' ' -f1-3 /proc/loadavg)"
