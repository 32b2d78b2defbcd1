#!/bin/sh
# The big cases of issue 8 (docs/numerics.md, "Big cases"): an 8192 x 8192
# image and a 10M-triangle mesh, each rendered once by `tessera render` under
# /usr/bin/time -v; prints wall time and peak resident memory (maximum
# resident set size) per case, and the frame's --stats. Not a unit test (it
# takes tens of seconds and ~3 GB). Usage, from the repository root:
#   bench/big/run_big_cases.sh [BUILD_DIR]      (THREADS=2 by default)
set -eu
build=${1:-build}
threads=${THREADS:-2}
tessera="$build/bin/tessera"
[ -x "$tessera" ] || { echo "$tessera not built" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "/usr/bin/time not installed (Debian package: time)" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

run() {  # name, then the tessera arguments
  name=$1
  shift
  /usr/bin/time -v "$tessera" "$@" --threads "$threads" --stats "$out/stats.json" 2> "$out/time.txt" ||
    { cat "$out/time.txt" >&2; exit 1; }
  wall=$(sed -n 's/^.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$out/time.txt")
  rss=$(sed -n 's/^.*Maximum resident set size (kbytes): //p' "$out/time.txt")
  echo "$name: wall $wall, peak RSS $((rss / 1024)) MiB ($rss kB)"
  echo "  tessera $*"
  echo "  stats: $(tr -d '\n' < "$out/stats.json")"
}

run "default scene, 8192x8192, PNG" render scenes/default.json -o "$out/big.png" --size 8192x8192
run "default scene, 8192x8192, EXR" render scenes/default.json -o "$out/big.exr" --size 8192x8192
run "10M-triangle sphere, Phong, 1920x1080" render bench/big/sphere-10m-phong.json -o "$out/sphere.png"
run "10M-triangle sphere, Phong, 8192x8192, PNG" render bench/big/sphere-10m-phong.json -o "$out/both.png" --size 8192x8192
echo "$threads thread(s); $(nproc) CPUs: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); $(free -g | awk '/^Mem:/ {print $2}') GiB"
