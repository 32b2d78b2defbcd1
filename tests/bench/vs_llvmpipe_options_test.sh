#!/bin/sh
# vs_llvmpipe_options_test.sh TOOL TESSERA SCENE — tessera-vs-llvmpipe's
# --math option: a bad value is a usage error (non-zero exit, a message
# naming the option and the value, nothing on stdout); --math exact (the
# default) prints the header the tool printed before it had the option
# (its text copied here from the commit before); --math both adds the fast
# columns, and a row has as many cells as its header; the row's "fast vs
# exact" count equals the pixels that differ between `tessera render -o
# x.png --math exact` and `--math fast` (counted here by OpenImageIO's
# idiff, as tools/fast_vs_exact.sh does). One frame each: no timing is
# asserted, only the table's shape and the 8-bit count.
set -u
tool=$1 tessera=$2 scene=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/tessera-vs-llvmpipe-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cells() { echo "$1" | awk -F'|' '{ print NF - 2 }'; }  # "| a | b |" has 2 cells

# A bad --math value, and a missing one.
"$tool" --math sloppy --markdown --header >"$work/out" 2>"$work/err" && fail "--math sloppy exited 0"
grep -q "^tessera-vs-llvmpipe: --math: 'sloppy' is not exact, fast or both$" "$work/err" ||
  fail "--math sloppy: unexpected message: $(cat "$work/err")"
[ -s "$work/out" ] && fail "--math sloppy printed a header: $(cat "$work/out")"
"$tool" "$scene" --math >/dev/null 2>"$work/err" && fail "--math without a value exited 0"
grep -q -- "--math needs a value" "$work/err" || fail "--math without a value: $(cat "$work/err")"

# The default and --math exact: the header of before.
old="| scene | size | triangles | Tessera ms (median / min) | llvmpipe ms (median / min) | llvmpipe / Tessera | Tessera 1-thread ms | scaling 1 -> N | Tessera peak MiB (at start) | PSNR dB (covered in both) | RMSE | max abs | only Tessera / only llvmpipe px |"
oldcsv="scene,width,height,threads,triangles,tessera_ms_median,tessera_ms_min,llvmpipe_ms_median,llvmpipe_ms_min,ratio,tessera_1thread_ms_median,scaling,tessera_peak_mib,start_mib,psnr_db,rmse,max_abs,only_tessera,only_llvmpipe,different_triangle"
for m in "" "--math exact"; do
  # shellcheck disable=SC2086  # $m is an option and its value, or nothing
  [ "$("$tool" --markdown --header $m | head -1)" = "$old" ] || fail "the Markdown header changed ($m)"
  # shellcheck disable=SC2086
  [ "$("$tool" --csv --header $m)" = "$oldcsv" ] || fail "the CSV header changed ($m)"
done

# --math both: the fast columns beside the exact ones.
both=$("$tool" --markdown --header --math both | head -1)
for column in "Tessera ms (median / min)" "Tessera fast ms (median / min)" "llvmpipe / Tessera" "llvmpipe / fast" \
              "fast 1-thread ms" "fast scaling 1 -> N" "fast vs exact, 8-bit px differing (max levels)"; do
  echo "$both" | grep -qF "| $column |" || fail "--math both: no column '$column' in: $both"
done
[ "$(cells "$both")" -eq 18 ] || fail "--math both: $(cells "$both") columns, expected 13 + 5"
# --math fast: the fast tier's columns instead of the exact tier's.
fast=$("$tool" --markdown --header --math fast | head -1)
echo "$fast" | grep -qF "| Tessera fast ms (median / min) |" || fail "--math fast: no fast column in: $fast"
echo "$fast" | grep -qF "| Tessera ms (median / min) |" && fail "--math fast: an exact column in: $fast"
[ "$(cells "$fast")" -eq 13 ] || fail "--math fast: $(cells "$fast") columns, expected 13"

# One run of --math both: the row's shape, and its fast-vs-exact count.
run="--math both --threads 2 --frames 1 --warmup 1 --rounds 1"
# shellcheck disable=SC2086  # $run is a list of options
"$tool" "$scene" $run --markdown --header >"$work/md" 2>"$work/err" || fail "the run failed: $(cat "$work/err")"
[ "$(sed -n 1p "$work/md")" = "$both" ] || fail "the header of a run differs from --header alone"
row=$(sed -n 3p "$work/md")
[ "$(cells "$row")" -eq 18 ] || fail "the row has $(cells "$row") cells, expected 18: $row"
# shellcheck disable=SC2086
"$tool" "$scene" $run --no-one-thread --csv --header >"$work/csv" 2>"$work/err" || fail "the CSV run failed: $(cat "$work/err")"
field() {  # the CSV field named $1 of $work/csv's row
  awk -F, -v name="$1" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == name) c = i } NR == 2 { print $c }' "$work/csv"
}
[ "$(head -1 "$work/csv" | tr ',' '\n' | wc -l)" -eq "$(sed -n 2p "$work/csv" | tr ',' '\n' | wc -l)" ] ||
  fail "CSV header and row differ in length"
[ "$(field fast_1thread_ms_median)" = "0.000" ] || fail "--no-one-thread: fast_1thread_ms_median is $(field fast_1thread_ms_median)"
differing=$(field fast_vs_exact_differing_px) levels=$(field fast_vs_exact_max_levels)
for m in exact fast; do
  "$tessera" render "$scene" -o "$work/$m.png" --math "$m" --threads 2 2>"$work/err" || fail "tessera render: $(cat "$work/err")"
done
out=$(idiff "$work/exact.png" "$work/fast.png" 2>&1)  # exit status 2 when they differ
expected=$(echo "$out" | sed -nE 's/.* ([0-9]+) pixels \([0-9.e+-]+%\) over 1e-06.*/\1/p' | head -1)
expected=${expected:-0}
echo "fast vs exact: tool $differing pixels ($levels level(s) at most), idiff $expected pixels"
[ "$differing" -eq "$expected" ] || fail "fast vs exact: the tool counts $differing pixels, idiff $expected"
[ "$expected" -gt 0 ] || fail "the scene has no pixel where fast differs from exact: the count is not checked"
[ "$levels" -eq 1 ] || fail "fast vs exact: largest difference $levels levels (docs/fast-math.md: 1)"
exit 0
