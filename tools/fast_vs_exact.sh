#!/bin/bash
# fast_vs_exact.sh — every scene of bench/scenes/ rendered to 8-bit PNG with
# `--math exact` and `--math fast` by one tessera binary; prints per scene
# the pixels that differ at all, the largest difference in 8-bit levels
# (idiff, OpenImageIO's: its "Max error" times 255) and the image size.
# docs/fast-math.md quotes its output; the tier's promise is a largest
# difference of at most 1 level.
# usage: tools/fast_vs_exact.sh [build/bin/tessera] [SCENE_NAME...]
set -euo pipefail
bin=${1:-build/bin/tessera}; shift || true
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
scenes=("$@")
if [ ${#scenes[@]} -eq 0 ]; then
  for f in "$root"/bench/scenes/*.json; do scenes+=("$(basename "$f" .json)"); done
fi
printf '%-32s %12s %14s %10s\n' scene pixels differing max_levels
worst=0
for s in "${scenes[@]}"; do
  for m in exact fast; do
    "$bin" render "$root/bench/scenes/$s.json" -o "$work/$m.png" --math "$m" --threads 2 2>/dev/null
  done
  out=$(idiff "$work/exact.png" "$work/fast.png" 2>&1 || true)  # exit status 2 when they differ
  size=$(oiiotool --info "$work/exact.png" | sed -nE 's/.*: +([0-9]+) x +([0-9]+),.*/\1 \2/p')
  pixels=$(( ${size% *} * ${size#* } ))
  if ! grep -q "Max error" <<<"$out"; then
    differing=0; levels=0
  else
    differing=$(sed -nE 's/.* ([0-9]+) pixels \([0-9.e+-]+%\) over 1e-06.*/\1/p' <<<"$out" | head -1)
    differing=${differing:-0}
    levels=$(sed -nE 's/.*Max error += +([0-9.e+-]+).*/\1/p' <<<"$out" | head -1 |
             python3 -c 'import sys; print(round(float(sys.stdin.read() or 0) * 255))')
  fi
  [ "$levels" -gt "$worst" ] && worst=$levels
  printf '%-32s %12d %14d %10d\n' "$s" "$pixels" "$differing" "$levels"
done
echo "largest difference: $worst level(s)"
