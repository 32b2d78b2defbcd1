#!/usr/bin/python3
"""Plots of `tessera accuracy` (docs/accuracy/README.md).

  tools/plot_accuracy.py curves CSV OUT.png [--title T] [--time ms_median|ms_min]
      error (RMSE over the pixels covered in both) against median frame time,
      log-log, one curve per shading path and precision (solid float,
      dash-dotted fast, dashed double; dotted with open squares: Mesa llvmpipe, rows of
      bench/llvmpipe_accuracy.cpp), one panel per specular model; points
      labelled with the sphere's stacks.
  tools/plot_accuracy.py heat HEATFILE OUT.png [--title T]
      a per-pixel error heat map written by `tessera accuracy --heat-map`
      (max abs error over R,G,B, log scale; coverage differences magenta).

Needs Debian's python3-matplotlib (and numpy, which it depends on).
"""
import argparse
import csv
import sys

import matplotlib
import matplotlib.lines

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

PATH_COLOURS = {"flat_constant": "tab:gray", "flat": "tab:orange", "gouraud": "tab:blue", "phong": "tab:green"}
PATHS = ["flat_constant", "flat", "gouraud", "phong"]
# Each precision's line style and marker: solid float, dash-dotted fast (the
# fast math tier, docs/fast-math.md), dashed double, dotted llvmpipe.
PRECISIONS = [("float", "-", "o"), ("fast", "-.", "^"), ("double", "--", "x"), ("llvmpipe", ":", "s")]


def curves(args):
    with open(args.input, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{args.input}: no rows")
    models = [m for m in ("phong", "blinn") if any(r["model"] == m for r in rows)]
    fig, axes = plt.subplots(1, len(models), figsize=(6.5 * len(models), 6.0), squeeze=False, sharey=True)
    r0 = rows[0]
    handles = {}  # (path, precision) -> a line of that series, for the legend
    for ax, model in zip(axes[0], models):
        for path in PATHS:
            for precision, style, marker in PRECISIONS:
                sel = [r for r in rows if r["model"] == model and r["path"] == path and r["precision"] == precision]
                sel.sort(key=lambda r: int(r["stacks"]))
                if not sel:
                    continue
                t = [float(r[args.time]) for r in sel]
                e = [max(float(r["rmse"]), 1e-9) for r in sel]
                (handles[(path, precision)],) = ax.plot(
                    t, e, style, marker=marker, color=PATH_COLOURS[path], label=f"{path} {precision}", markersize=4,
                    markerfacecolor="none" if precision == "llvmpipe" else None)
                if precision == "float":
                    for r, x, y in zip(sel, t, e):
                        ax.annotate(r["stacks"], (x, y), fontsize=6, xytext=(2, 2), textcoords="offset points",
                                    color=PATH_COLOURS[path])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.set_xlabel(("median" if args.time == "ms_median" else "minimum") + " frame time [ms]")
        ax.set_title(f"specular model: {model}")
    axes[0][0].set_ylabel("RMSE vs ground truth (pixels covered in both)")
    # One legend for both panels, below them (inside a panel it hid the
    # finest tessellations' points, where float, fast and double part): a
    # column per path, a row per precision, a blank where a path has no such
    # rows (fast is the Phong path's only), so that each row reads as one
    # precision.
    paths = [p for p in PATHS if any(k[0] == p for k in handles)]
    blank = matplotlib.lines.Line2D([], [], linestyle="none")
    entries = [(handles[(p, q)], f"{p} {q}") if (p, q) in handles else (blank, "")
               for p in paths for q, _, _ in PRECISIONS]
    fig.legend([h for h, _ in entries], [label for _, label in entries], loc="lower center", fontsize=7,
               ncol=len(paths), frameon=False)
    fig.suptitle(args.title or f"{r0['scene']}: {r0['width']}x{r0['height']}, {r0['threads']} thread(s), "
                 f"{'median' if args.time == 'ms_median' else 'minimum'} of {r0['repeat']} frames; labels: sphere stacks (slices = 2x)")
    fig.tight_layout(rect=(0, 0.11, 1, 1))
    fig.savefig(args.output, dpi=110)


def heat(args):
    with open(args.input, "rb") as f:
        header = f.readline().split()
        w, h = int(header[0]), int(header[1])
        data = np.frombuffer(f.read(), dtype="<f4", count=w * h).reshape(h, w)
    fig, ax = plt.subplots(figsize=(8, 6.4))
    err = np.ma.masked_where(data <= 0, data)
    im = ax.imshow(err, cmap="inferno", norm=LogNorm(vmin=max(1e-7, float(err.min()) if err.count() else 1e-7),
                                                     vmax=max(float(err.max()) if err.count() else 1, 1e-6)),
                   interpolation="nearest")
    rgba = np.zeros((h, w, 4))
    rgba[data == -1] = (1, 0, 1, 1)        # coverage differs
    rgba[data == -2] = (0.85, 0.85, 0.85, 1)  # neither covers
    rgba[data == 0] = (0, 0, 0, 1)         # exact
    ax.imshow(rgba, interpolation="nearest")
    fig.colorbar(im, ax=ax, label="max abs error over R,G,B (linear)")
    ax.set_title(args.title or args.input)
    ax.set_xticks([])
    ax.set_yticks([])
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("kind", choices=["curves", "heat"])
    p.add_argument("input")
    p.add_argument("output")
    p.add_argument("--title")
    p.add_argument("--time", choices=["ms_median", "ms_min"], default="ms_median")
    args = p.parse_args()
    (curves if args.kind == "curves" else heat)(args)


if __name__ == "__main__":
    main()
