#!/bin/sh
# Regenerates docs/accuracy/: the CSVs and tables (tessera accuracy; rows
# already in a CSV are kept and skipped, so delete a CSV to re-measure it),
# llvmpipe's rows (bench/llvmpipe_accuracy.cpp, when bin/llvmpipe-accuracy is
# built: needs libosmesa6-dev) and the plots (tools/plot_accuracy.py). From
# the repository root, after building bin/tessera (and bin/llvmpipe-accuracy):
#   docs/accuracy/run.sh [build/bin/tessera]
set -eu
TESSERA=${1:-build/bin/tessera}
LLVMPIPE=${LLVMPIPE:-$(dirname "$TESSERA")/llvmpipe-accuracy}
PYTHON=${PYTHON:-/usr/bin/python3}  # Debian's, with python3-matplotlib
D=docs/accuracy
COMMON="--size 480x360 --threads 2 --repeat 5"
for s in close-point-light spot-edge directional; do
  case $s in
    close-point-light) HEAT=gouraud,blinn,64x128,float ;;
    spot-edge)         HEAT=phong,blinn,32x64,float ;;
    directional)       HEAT=flat,blinn,32x64,float ;;
  esac
  # Every path up to 512x1024 ...
  "$TESSERA" accuracy $D/scenes/$s.json --csv $D/$s.csv $COMMON \
    --tessellations 8x16,16x32,32x64,64x128,128x256,256x512,512x1024 \
    --heat-map "$HEAT=$D/$s-heat.f32"
  # The fast math tier changes the Phong path only (docs/fast-math.md).
  "$TESSERA" accuracy $D/scenes/$s.json --csv $D/$s.csv $COMMON --paths phong --precisions fast \
    --tessellations 8x16,16x32,32x64,64x128,128x256,256x512,512x1024,1024x2048
  # Mesa llvmpipe with the emitted GLSL, the same cases (before the markdown,
  # so that the table has its rows too).
  if [ -x "$LLVMPIPE" ]; then
    "$LLVMPIPE" $D/scenes/$s.json --csv $D/$s.csv $COMMON \
      --tessellations 8x16,16x32,32x64,64x128,128x256,256x512,512x1024
    "$LLVMPIPE" $D/scenes/$s.json --csv $D/$s.csv $COMMON --paths gouraud,phong --tessellations 1024x2048
  fi
  # ... and the per-vertex and per-fragment paths at 1024x2048 too.
  "$TESSERA" accuracy $D/scenes/$s.json --csv $D/$s.csv --markdown $D/$s.md $COMMON \
    --paths gouraud,phong --tessellations 1024x2048
  "$PYTHON" tools/plot_accuracy.py curves $D/$s.csv $D/$s-error-vs-time.png
  "$PYTHON" tools/plot_accuracy.py curves $D/$s.csv $D/$s-error-vs-min-time.png --time ms_min
  "$PYTHON" tools/plot_accuracy.py heat $D/$s-heat.f32 $D/$s-heat.png --title "$s: per-pixel error of $HEAT"
  rm -f $D/$s-heat.f32
done
