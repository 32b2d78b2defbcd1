#!/bin/sh
# Checks that a guard of docs/numerics.md has a test that fails without it:
# builds tests/shading/stiff_cases_test.cpp alone against a copy of one
# header with the guard taken out (the copy's folder is searched first;
# the source tree is not touched), links it with the built libraries, and
# runs the given tests. Usage, from the repository root, after building
# tessera_shading_tests in BUILD_DIR (default build):
#   tools/check_guard_removal.sh G1|G3 [BUILD_DIR]
# Exit status 0 when every listed test FAILS without the guard (and passed
# with it), 1 otherwise.
set -eu
guard=$1
build=${2:-build}
src=$(pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/shading"
case "$guard" in
  G1) header=shading/lane_math.h
      old='const F inv = lanesSelect(lengthSquared > F(0), F(1) / lanesSqrt(lengthSquared), F(0));'
      new='const F inv = F(1) / lanesSqrt(lengthSquared);'
      tests='StiffLight.PointCloserToTheEyeThanSqrtFltMinHasNoViewDirection:StiffNormals.SafeNormalizeGivesZeroForZeroAndDenormalVectors' ;;
  G3) header=shading/lighting.h
      old='l = toLight * lanesSelect(d > F(0.0f), F(1.0f) / d, F(0.0f));'
      new='l = toLight * (F(1.0f) / d);'
      tests='StiffLight.CloserThanSqrtFltMinIsOnTheSurfaceInFloat' ;;
  *) echo "unknown guard $guard (G1 or G3)" >&2; exit 2 ;;
esac
python3 - "$src/$header" "$work/$header" "$old" "$new" <<'PY'
import sys
text = open(sys.argv[1]).read()
if text.count(sys.argv[3]) != 1:
    sys.exit(f"{sys.argv[1]}: the guard's line was not found exactly once")
open(sys.argv[2], "w").write(text.replace(sys.argv[3], sys.argv[4]))
PY
libs="$build/shading/libtessera_shading.a $build/tests/support/libtessera_test_support.a $build/raster/libtessera_raster.a"
for variant in with without; do
  include=""
  [ "$variant" = without ] && include="-I$work"
  # The test file alone first on the link line: its inline copies of the
  # equation are the ones the linker keeps.
  c++ $include -I"$src" -O3 -DNDEBUG -ffp-contract=off -fno-math-errno -Wno-psabi -std=c++20 \
      -c "$src/tests/shading/stiff_cases_test.cpp" -o "$work/stiff_$variant.o"
  c++ "$work/stiff_$variant.o" -o "$work/stiff_$variant" $libs -lgtest_main -lgtest -ltbb -lpthread
  if "$work/stiff_$variant" --gtest_filter="$tests" > "$work/$variant.log" 2>&1; then
    result=pass
  else
    result=fail
  fi
  echo "$guard $variant the guard: $result ($(grep -c '^\[  FAILED  \] Stiff.*ms)$' "$work/$variant.log" || true) failing of $tests)"
  grep -E 'Which is|actual|Failure|Value of|  Actual' "$work/$variant.log" | head -12 || true
  eval "result_$variant=$result"
done
[ "$result_with" = pass ] && [ "$result_without" = fail ]
