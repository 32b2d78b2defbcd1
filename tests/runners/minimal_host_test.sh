#!/bin/sh
# minimal_host_test.sh TESSERA MINIMAL_HOST SOURCE_DIR — the host written from
# glsl/README.md alone (runners/minimal) draws every scene of scenes/ at
# 192x144 on the machine's OpenGL driver; `tessera diff` must find no pixel
# more than 8/255 off Tessera's image (threshold:8; measured at most 4/255 on
# these scenes, llvmpipe) and a PSNR of at least 60 dB.
# Exit 77 (ctest: skipped) when the host finds no EGL display or context.
set -u
tessera=$1; host=$2; src=$3
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
status=0
for scene in "$src"/scenes/*.json; do
  name=$(basename "$scene" .json)
  "$tessera" glsl "$scene" -o "$work/$name" --size 192x144 >/dev/null 2>&1 || { echo "$name: tessera glsl failed"; status=1; continue; }
  if ! "$host" "$work/$name" "$work/$name.ppm" 2>"$work/host.err"; then
    if grep -qi "egl" "$work/host.err"; then echo "no EGL: skipped"; cat "$work/host.err"; exit 77; fi
    echo "$name: host failed"; cat "$work/host.err"; status=1; continue
  fi
  "$tessera" render "$scene" -o "$work/$name.png" --size 192x144 >/dev/null 2>&1 || { echo "$name: render failed"; status=1; continue; }
  "$tessera" diff "$work/$name.png" "$work/$name.ppm" --test threshold:8 > "$work/t.txt" 2>&1 || { echo "$name: threshold:8 FAIL"; cat "$work/t.txt"; status=1; }
  "$tessera" diff "$work/$name.png" "$work/$name.ppm" --test psnr:60 > "$work/p.txt" 2>&1 || { echo "$name: psnr:60 FAIL"; cat "$work/p.txt"; status=1; }
  echo "$name: $(grep '^all' "$work/p.txt")"
done
exit $status
