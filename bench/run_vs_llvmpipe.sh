#!/bin/sh
# Runs tessera-vs-llvmpipe on every scene in bench/scenes/ and prints the
# Markdown table (README, Performance). Usage, from the repository root:
#   bench/run_vs_llvmpipe.sh [BUILD_DIR]      (THREADS=2 FRAMES=10 ONE_THREAD=1 MATH=both by default)
# MATH=both times Tessera's exact and fast math tiers (docs/fast-math.md) in
# the same rounds as llvmpipe, with the fast columns beside the exact ones
# and the 8-bit pixels where fast differs from exact; MATH=exact gives the
# table of before the fast tier (about 2/3 of the time), MATH=fast the fast
# tier alone.
# ONE_THREAD=0 skips Tessera's 1-thread frames (the scaling columns): 12 frames
# per scene and tier, about 1/6 of the run with one tier (5.6 min in all on the
# loaded 2-core machine), most of it on the two 4.2M-triangle spheres.
# Scenes whose mesh is missing (the bunny needs glmark2-data) are reported and skipped.
set -eu
build=${1:-build}
threads=${THREADS:-2}
frames=${FRAMES:-10}
one_thread=${ONE_THREAD:-1}
math=${MATH:-both}
tool="$build/bin/tessera-vs-llvmpipe"
[ -x "$tool" ] || { echo "$tool not built (needs libosmesa6-dev)" >&2; exit 1; }
skip=""
[ "$one_thread" = 0 ] && skip="--no-one-thread"
"$tool" --markdown --header --math "$math"
for scene in bench/scenes/*.json; do
  # shellcheck disable=SC2086  # $skip is one option or nothing
  "$tool" "$scene" --threads "$threads" --frames "$frames" --math "$math" $skip --markdown || echo "skipped $scene" >&2
done
echo
echo "\`MATH=$math bench/run_vs_llvmpipe.sh $build\`: $threads thread(s) (and 1 for the scaling), Tessera's math tier(s): $math;" \
     "$frames frames after 2 warm-up in 5 rounds alternating the renderers, medians; fast vs exact: 8-bit pixels differing in any channel (largest difference in levels);" \
     "peak: VmHWM after Tessera's frames (in brackets: VmRSS at start, the libraries);" \
     "$(nproc) CPUs: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load average $(cut -d' ' -f1-3 /proc/loadavg)"
