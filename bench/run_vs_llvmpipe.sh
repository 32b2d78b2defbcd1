#!/bin/sh
# Runs tessera-vs-llvmpipe on every scene in bench/scenes/ and prints the
# Markdown table (README, Performance). Usage, from the repository root:
#   bench/run_vs_llvmpipe.sh [BUILD_DIR]      (THREADS=2 FRAMES=10 by default)
# Scenes whose mesh is missing (the bunny needs glmark2-data) are reported and skipped.
set -eu
build=${1:-build}
threads=${THREADS:-2}
frames=${FRAMES:-10}
tool="$build/bin/tessera-vs-llvmpipe"
[ -x "$tool" ] || { echo "$tool not built (needs libosmesa6-dev)" >&2; exit 1; }
"$tool" --markdown --header
for scene in bench/scenes/*.json; do
  "$tool" "$scene" --threads "$threads" --frames "$frames" --markdown || echo "skipped $scene" >&2
done
echo
echo "$threads thread(s), $frames frames after 2 warm-up, medians; $(nproc) CPUs: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
