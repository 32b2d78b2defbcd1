#!/bin/bash
# same_bytes.sh A B — every scene in bench/scenes/ and scenes/ rendered by two
# tessera binaries, A at 2 threads and tile 64, B at 1 thread and tile 32;
# prints per scene whether the colour PNG, the colour EXR, the depth and the
# primitive-ID images are byte-identical. Exit 1 if any differs or fails.
# The check that a refactoring keeps every output byte (and, in passing, that
# the output does not depend on threads or tiles); tools/ab_render.sh times
# two binaries on one scene.
set -u
A=$1; B=$2
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail=0
for scene in "$root"/bench/scenes/*.json "$root"/scenes/*.json; do
  name=$(basename "$scene" .json)
  for side in a b; do
    exe=$A; opts=(--threads 2 --tile-size 64)
    [ "$side" = b ] && exe=$B && opts=(--threads 1 --tile-size 32)
    "$exe" render "$scene" -o "$work/$side.png" "${opts[@]}" >/dev/null 2>&1 || { echo "$name: $side png failed"; fail=1; }
    "$exe" render "$scene" -o "$work/$side.exr" --depth "$work/$side.d.exr" --primitive-ids "$work/$side.i.exr" \
      "${opts[@]}" >/dev/null 2>&1 || { echo "$name: $side exr failed"; fail=1; }
  done
  line="$name:"
  for f in png exr d.exr i.exr; do
    if cmp -s "$work/a.$f" "$work/b.$f"; then line+=" $f same"; else line+=" $f DIFFERS"; fail=1; fi
  done
  echo "$line"
done
exit $fail
