#!/bin/sh
# Issue 6's full-screen ratio, alternated: ROUNDS rounds (default 7) of the
# raster stage of bench/scenes/fullscreen-phong-1080p.json (--stats
# ms_per_stage.raster, median of REPEAT frames) and then the pure-shading
# floor (../shared/tools/phong_floor.cpp, its 2-thread median), so that both
# see the same minutes of this shared machine; prints every round, the
# median of each and the ratio of the medians. The floor alone moves by 1.5x
# from one minute to the next here, which is why a ratio of two separate
# runs means little.
# Usage, from the repository root: tools/floor_ratio.sh [BUILD_DIR]
set -eu
build=${1:-build}
rounds=${ROUNDS:-7}
repeat=${REPEAT:-10}
threads=${THREADS:-2}
floor_src=../shared/tools/phong_floor.cpp
[ -f "$floor_src" ] || { echo "floor_ratio.sh: $floor_src not found" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
g++ -O3 -march=native -ffast-math -fopenmp-simd "$floor_src" -lmvec -lpthread -o "$out/phong_floor"
for i in $(seq "$rounds"); do
  "$build/bin/tessera" render bench/scenes/fullscreen-phong-1080p.json -o "$out/img.png" --repeat "$repeat" \
    --threads "$threads" --stats "$out/s.json" >/dev/null 2>&1
  raster=$(python3 -c "import json; print('%.2f' % json.load(open('$out/s.json'))['ms_per_stage']['raster'])")
  floor=$("$out/phong_floor" | sed -n "s/^threads=$threads .*median \([0-9.]*\) ms.*/\1/p")
  echo "round $i: raster $raster ms, floor $floor ms"
done | tee "$out/rounds.txt"
python3 - "$out/rounds.txt" <<'PY'
import re, statistics, sys
rows = [re.findall(r"[0-9.]+ ms", line) for line in open(sys.argv[1])]
raster = statistics.median(float(r[0].split()[0]) for r in rows)
floor = statistics.median(float(r[1].split()[0]) for r in rows)
print("median raster %.2f ms, median floor %.2f ms: raster / floor = %.2fx" % (raster, floor, raster / floor))
PY
echo "$threads threads, $(nproc) CPUs: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load $(cut -d' ' -f1-3 /proc/loadavg)"
