#!/bin/sh
# The full-screen layer against the shading floor, alternated: ROUNDS rounds
# (default 7) of the raster stage of bench/scenes/fullscreen-phong-1080p.json
# (--stats ms_per_stage.raster, median of REPEAT frames) and then the
# shading floor (bench/shading_floor_bench.cpp, target
# tessera_shading_floor_bench: its median of 15 frames at THREADS threads)
# in both forms: streaming the whole screen's arrays through memory, and
# in cache (one 64 x 64 block per thread, as many pixels),
# so that both see the same minutes of this shared machine; prints every
# round, the median of each and the ratio of the medians. The floor alone
# moves by 1.5x from one minute to the next here, which is why a ratio of two
# separate runs means little. Builds the floor benchmark in BUILD_DIR if it
# is not there.
# Usage, from the repository root: [MATH=exact|fast] tools/floor_ratio.sh [BUILD_DIR]
set -eu
build=${1:-build}
rounds=${ROUNDS:-7}
repeat=${REPEAT:-10}
threads=${THREADS:-2}
math=${MATH:-exact}  # the tier rendered: exact or fast (tessera render --math)
floor_bin="$build/bin/tessera_shading_floor_bench"
[ -x "$floor_bin" ] || cmake --build "$build" --target tessera_shading_floor_bench >/dev/null
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
floor_ms() {  # $1: benchmark name -> its median ms per frame at $threads threads
  "$floor_bin" --benchmark_filter="^$1/threads:$threads/" --benchmark_format=json 2>/dev/null |
    python3 -c "import json,sys; print('%.2f' % [b for b in json.load(sys.stdin)['benchmarks'] if b.get('aggregate_name') == 'median'][0]['real_time'])"
}
for i in $(seq "$rounds"); do
  "$build/bin/tessera" render bench/scenes/fullscreen-phong-1080p.json -o "$out/img.png" --repeat "$repeat" \
    --threads "$threads" --math "$math" --stats "$out/s.json" >/dev/null 2>&1
  raster=$(python3 -c "import json; print('%.2f' % json.load(open('$out/s.json'))['ms_per_stage']['raster'])")
  floor=$(floor_ms BM_ShadingFloor_BlinnPhong1080p)
  cached=$(floor_ms BM_ShadingFloor_BlinnPhong1080pInCache)
  echo "round $i: raster $raster ms, floor $floor ms, floor in cache $cached ms"
done | tee "$out/rounds.txt"
python3 - "$out/rounds.txt" <<'PY'
import re, statistics, sys
rows = [re.findall(r"[0-9.]+ ms", line) for line in open(sys.argv[1])]
raster = statistics.median(float(r[0].split()[0]) for r in rows)
floor = statistics.median(float(r[1].split()[0]) for r in rows)
cached = statistics.median(float(r[2].split()[0]) for r in rows)
print("median raster %.2f ms, median floor %.2f ms (in cache %.2f ms): raster / floor = %.2fx (in cache %.2fx)"
      % (raster, floor, cached, raster / floor, raster / cached))
PY
echo "--math $math, $threads threads, $(nproc) CPUs: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load $(cut -d' ' -f1-3 /proc/loadavg)"
