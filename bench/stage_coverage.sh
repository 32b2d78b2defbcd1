#!/bin/sh
# How much of each frame's wall time `tessera render --stats` assigns to a
# stage (issue 7: at least 95 %), for every scene in bench/scenes/.
# Usage, from the repository root:
#   bench/stage_coverage.sh [BUILD_DIR]      (THREADS=2 REPEAT=10 by default)
# Per scene: ms_median, the stage medians (clear, application, vertex, setup,
# raster) and their sum as a share of ms_median. The stage medians are taken
# separately, so on a noisy machine the share can be a little above or below
# the per-frame truth (within a frame the stage timers are contiguous laps).
set -eu
build=${1:-build}
threads=${THREADS:-2}
repeat=${REPEAT:-10}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '%-30s %9s %7s %7s %7s %7s %7s %7s\n' scene ms/frame clear app vertex setup raster covered
for scene in bench/scenes/*.json; do
  name=$(basename "$scene" .json)
  if ! "$build/bin/tessera" render "$scene" -o "$out/$name.png" --threads "$threads" --repeat "$repeat" \
      --stats "$out/$name.json" 2>/dev/null; then
    echo "skipped $scene" >&2
    continue
  fi
  python3 - "$name" "$out/$name.json" <<'PY'
import json, sys
name, path = sys.argv[1], sys.argv[2]
j = json.load(open(path))
s = j["ms_per_stage"]
stages = [s[k] for k in ("clear", "application", "vertex", "setup", "raster")]
print("%-30s %9.2f %7.2f %7.2f %7.2f %7.2f %7.2f %6.1f%%"
      % (name, j["ms_median"], *stages, 100.0 * sum(stages) / j["ms_median"]))
PY
done
echo "$threads thread(s), medians of $repeat frames; load average $(cut -d' ' -f1-3 /proc/loadavg)"
