#!/usr/bin/env bash
# Renders scenes with `tessera render` and with a runner (tessera-gl,
# tessera-vk) and compares them: colour over pixels covered in both
# (tessera diff --mask-ids, psnr:60), the primitive IDs (exact; the number of
# differing pixels), and the largest depth difference over pixels covered in
# both. Prints one Markdown table row a scene; exits 1 if a scene fails.
#
#   runners/check_scenes.sh RUNNER TESSERA OUT_DIR WxH SCENE.json...
#
# A scene that `tessera render` refuses (e.g. a missing mesh) is listed as
# skipped. tests/runners (a gtest) checks the same scenes pass/fail, with
# coverage differences allowed only at edges; this script reports the numbers
# (depth included) for a README or a bug report.
set -u
if [ $# -lt 5 ]; then
  echo "usage: $0 RUNNER TESSERA OUT_DIR WxH SCENE.json..." >&2
  exit 2
fi
runner=$1 tessera=$2 out=$3 size=$4
shift 4
name=$(basename "$runner")
r=${name#tessera-}  # "gl", "vk": the file names' prefix
mkdir -p "$out"
status=0
echo "| scene | colour PSNR (dB), covered in both | psnr:60 | ID pixels differing (only ref / only $r / other triangle) | covered (ref) | max depth diff |"
echo "|---|---|---|---|---|---|"
for scene in "$@"; do
  s=$(basename "$scene" .json)
  d="$out/$s"
  mkdir -p "$d"
  if ! "$tessera" render "$scene" -o "$d/ref.exr" --depth "$d/ref_depth.exr" --primitive-ids "$d/ref_ids.exr" \
       --size "$size" >"$d/ref.log" 2>&1; then
    echo "| $s | skipped: $(grep -m1 -i 'error\|tessera' "$d/ref.log" | cut -c1-100) | | | | |"
    continue
  fi
  if ! TESSERA="$tessera" "$runner" "$scene" -o "$d/$r.exr" --depth "$d/${r}_depth.exr" --primitive-ids "$d/${r}_ids.exr" \
       --size "$size" >"$d/$r.log" 2>&1; then
    echo "| $s | $name failed: $(tail -n1 "$d/$r.log" | cut -c1-100) | FAIL | | | |"
    status=1
    continue
  fi
  mask=(--mask-ids "$d/ref_ids.exr" "$d/${r}_ids.exr")
  "$tessera" diff "$d/ref.exr" "$d/$r.exr" "${mask[@]}" --test psnr:60 --json "$d/color.json" >/dev/null 2>&1
  "$tessera" diff "$d/ref_ids.exr" "$d/${r}_ids.exr" --ids --json "$d/ids.json" >/dev/null 2>&1
  "$tessera" diff "$d/ref_depth.exr" "$d/${r}_depth.exr" "${mask[@]}" --json "$d/depth.json" >/dev/null 2>&1
  psnr=$(jq -r '.overall.psnr | if . > 1e6 then "inf" else (. * 100 | round / 100 | tostring) end' "$d/color.json")
  pass=$(jq -r 'if .test.passed then "pass" else "FAIL" end' "$d/color.json")
  [ "$pass" = pass ] || status=1
  ids=$(jq -r '"\(.mismatching) (\(.only_in_a.count) / \(.only_in_b.count) / \(.different_triangle.count))"' "$d/ids.json")
  covered=$(jq -r '.covered_a' "$d/ids.json")
  depth=$(printf '%.1e' "$(jq -r '.overall.max_abs' "$d/depth.json")")
  echo "| $s | $psnr | $pass | $ids | $covered | $depth |"
done
exit $status
