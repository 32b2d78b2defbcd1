#!/usr/bin/env bash
# Renders scenes with `tessera render` and with tessera-vk and compares them:
# colour over pixels covered in both (tessera diff --mask-ids, psnr:60), the
# primitive IDs (exact; the number of differing pixels), and the largest depth
# difference over pixels covered in both. Prints one Markdown table row a scene.
#
#   runners/vk/check_scenes.sh TESSERA_VK TESSERA OUT_DIR [WxH] SCENE.json...
#
# A scene that `tessera render` refuses (e.g. a missing mesh) is listed as skipped.
set -u
if [ $# -lt 4 ]; then
  echo "usage: $0 TESSERA_VK TESSERA OUT_DIR WxH SCENE.json..." >&2
  exit 2
fi
vk=$1 tessera=$2 out=$3 size=$4
shift 4
mkdir -p "$out"
status=0
echo "| scene | colour PSNR (dB), covered in both | psnr:60 | ID pixels differing (only ref / only vk / other triangle) | covered (ref) | max depth diff |"
echo "|---|---|---|---|---|---|"
for scene in "$@"; do
  name=$(basename "$scene" .json)
  d="$out/$name"
  mkdir -p "$d"
  if ! "$tessera" render "$scene" -o "$d/ref.exr" --depth "$d/ref_depth.exr" --primitive-ids "$d/ref_ids.exr" \
       --size "$size" >"$d/ref.log" 2>&1; then
    echo "| $name | skipped: $(grep -m1 -i 'error\|tessera' "$d/ref.log" | cut -c1-100) | | | | |"
    continue
  fi
  if ! TESSERA="$tessera" "$vk" "$scene" -o "$d/vk.exr" --depth "$d/vk_depth.exr" --primitive-ids "$d/vk_ids.exr" \
       --size "$size" >"$d/vk.log" 2>&1; then
    echo "| $name | tessera-vk failed: $(tail -n1 "$d/vk.log" | cut -c1-100) | FAIL | | | |"
    status=1
    continue
  fi
  mask=(--mask-ids "$d/ref_ids.exr" "$d/vk_ids.exr")
  "$tessera" diff "$d/ref.exr" "$d/vk.exr" "${mask[@]}" --test psnr:60 --json "$d/color.json" >/dev/null 2>&1
  "$tessera" diff "$d/ref_ids.exr" "$d/vk_ids.exr" --ids --json "$d/ids.json" >/dev/null 2>&1
  "$tessera" diff "$d/ref_depth.exr" "$d/vk_depth.exr" "${mask[@]}" --json "$d/depth.json" >/dev/null 2>&1
  psnr=$(jq -r '.overall.psnr | if . > 1e6 then "inf" else (. * 100 | round / 100 | tostring) end' "$d/color.json")
  pass=$(jq -r 'if .test.passed then "pass" else "FAIL" end' "$d/color.json")
  [ "$pass" = pass ] || status=1
  ids=$(jq -r '"\(.mismatching) (\(.only_in_a.count) / \(.only_in_b.count) / \(.different_triangle.count))"' "$d/ids.json")
  covered=$(jq -r '.covered_a' "$d/ids.json")
  depth=$(jq -r '.overall.max_abs' "$d/depth.json")
  echo "| $name | $psnr | $pass | $ids | $covered | $depth |"
done
exit $status
