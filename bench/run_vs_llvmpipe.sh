#!/bin/sh
# Runs tessera-vs-llvmpipe on every scene in bench/scenes/ and prints the
# Markdown table (README, Performance). Usage, from the repository root:
#   bench/run_vs_llvmpipe.sh [BUILD_DIR]      (THREADS=2 FRAMES=10 ONE_THREAD=1 by default)
# ONE_THREAD=0 skips Tessera's 1-thread frames (the scaling column): 12 frames
# per scene, about 1/6 of the run (5.6 min in all on the loaded 2-core
# machine), most of it on the two 4.2M-triangle spheres.
# Scenes whose mesh is missing (the bunny needs glmark2-data) are reported and skipped.
set -eu
build=${1:-build}
threads=${THREADS:-2}
frames=${FRAMES:-10}
one_thread=${ONE_THREAD:-1}
tool="$build/bin/tessera-vs-llvmpipe"
[ -x "$tool" ] || { echo "$tool not built (needs libosmesa6-dev)" >&2; exit 1; }
skip=""
[ "$one_thread" = 0 ] && skip="--no-one-thread"
"$tool" --markdown --header
for scene in bench/scenes/*.json; do
  # shellcheck disable=SC2086  # $skip is one option or nothing
  "$tool" "$scene" --threads "$threads" --frames "$frames" $skip --markdown || echo "skipped $scene" >&2
done
echo
echo "$threads thread(s) (and 1 for the scaling), $frames frames after 2 warm-up in 5 rounds alternating the renderers, medians; peak: VmHWM after Tessera's frames (in brackets: VmRSS at start, the libraries);" \
     "$(nproc) CPUs: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load average $(cut -d' ' -f1-3 /proc/loadavg)"
