#!/bin/bash
# ab_render.sh — two tessera binaries side by side on one scene, alternated
# (A, B, A, B, ...) so that both see the same machine state; prints, per
# binary, the median over rounds of the frame median, the raster stage and
# the front end (application + vertex + setup), the smallest frame time and
# the smallest per-round raster median (on this shared VM the minimums of
# one-thread runs are stable to a few percent where two-thread medians move
# by tens of percent), and whether the two EXR outputs are byte-identical.
# usage: tools/ab_render.sh ROUNDS THREADS REPEAT SCENE BINARY_A BINARY_B
#   SCENE: a name in bench/scenes/ (without .json)
# FORMAT=png|exr (default exr) picks the output file, and with it the colour
# plane: a .png is rendered into RGBA8 (raster::ColorPlane::Unorm8), a .exr
# into float RGBA; FORMAT_A / FORMAT_B set it per binary (the same binary
# twice with FORMAT_A=exr FORMAT_B=png compares the two planes).
set -euo pipefail
R=$1; T=$2; K=$3; S=$4; A=$5; B=$6
FA=${FORMAT_A:-${FORMAT:-exr}}; FB=${FORMAT_B:-${FORMAT:-exr}}
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
for i in $(seq "$R"); do
  for b in A B; do
    bin=$A; ext=$FA; [ "$b" = B ] && bin=$B && ext=$FB
    "$bin" render "$root/bench/scenes/$S.json" -o "$work/$b.$ext" --repeat "$K" --threads "$T" --stats - 2>/dev/null |
      python3 -c '
import json, sys
d = json.load(sys.stdin); p = d["ms_per_stage"]
print(sys.argv[1], d["ms_median"], p["raster"], p.get("setup", 0) + p.get("vertex", 0) + p.get("application", 0), d["ms_min"])' "$b"
  done
done | python3 -c '
import statistics as st, sys
rows = {}
for line in sys.stdin:
    b, *v = line.split()
    rows.setdefault(b, []).append([float(x) for x in v])
for b in sorted(rows):
    cols = list(zip(*rows[b]))
    print(b, "frame %.1f raster %.1f front %.1f" % tuple(st.median(c) for c in cols[:3]),
          " (raster range %.1f-%.1f; frame min %.2f)" % (min(cols[1]), max(cols[1]), min(cols[3])))
'
if [ "$FA" = "$FB" ]; then
  cmp -s "$work/A.$FA" "$work/B.$FB" && echo "  same $FA bytes" || echo "  $FA bytes differ"
fi
