#!/usr/bin/env python3
"""Where the samples of one function go, by inlined source line.

The back end's kernels are single functions with everything inlined (the
`flatten` entries of raster/tile_kernels.h), so `perf report` puts all their
samples on one symbol. This maps each sampled address back through its
inlining chain (`addr2line -i`) and sums the samples per source line of the
outermost frame in FILE (default shade_pass.h), or, with --group, per category
(pow, lighting, shader, weights, store, shadePacket, scan).

Build with -g (e.g. cmake -S . -B build-prof -DCMAKE_BUILD_TYPE=Release
-DCMAKE_CXX_FLAGS=-g), then:
  perf record -o p.data build-prof/bin/tessera render SCENE -o x.png --threads 1 --repeat 40
  tools/perf_inline_lines.py p.data build-prof/bin/tessera 'SYMBOL SUBSTRING' [--file shade_pass.h] [--group]
Caveat: without precise events (this VM has no hardware counters) a sample
lands on the instruction after a stall, e.g. the one waiting on a division.
"""
import argparse
import collections
import subprocess

parser = argparse.ArgumentParser()
parser.add_argument("data")
parser.add_argument("binary")
parser.add_argument("symbol", help="substring of the demangled symbol, e.g. 'shade<tessera::shading::PhongFragmentShader'")
parser.add_argument("--file", default="shade_pass.h")
parser.add_argument("--group", action="store_true")
args = parser.parse_args()

script = subprocess.run(["perf", "script", "-i", args.data, "-F", "ip,sym,symoff"], capture_output=True, text=True).stdout
offsets = collections.Counter()
symbols = set()
for line in script.splitlines():
    line = line.strip()
    if args.symbol not in line or "+0x" not in line:
        continue
    name, offset = line.split(maxsplit=1)[1].rsplit("+0x", 1)  # "IP NAME+0xOFFSET"
    symbols.add(name)
    offsets[int(offset, 16)] += 1
if len(symbols) != 1:
    raise SystemExit(f"{len(symbols)} symbols match; make the substring unique: {sorted(symbols)[:5]}")
(name,) = symbols
nm = subprocess.run(["nm", "-C", args.binary], capture_output=True, text=True).stdout
# perf names a function without its return type and parameter list, nm -C
# with both (templates) or with the parameters.
base = next(int(l.split()[0], 16) for l in nm.splitlines() if (name + "(") in l or l.endswith(" " + name))
rows = sorted(offsets.items())
out = subprocess.run(["addr2line", "-i", "-a", "-f", "-C", "-e", args.binary] + [hex(base + o) for o, _ in rows],
                     capture_output=True, text=True).stdout.splitlines()
blocks = []
for line in out:
    if line.startswith("0x"):
        blocks.append([])
    elif line:
        blocks[-1].append(line)
totals = collections.Counter()
for (_, count), block in zip(rows, blocks):
    frames = [(block[i], block[i + 1].split("/")[-1].split(" ")[0]) for i in range(0, len(block) - 1, 2)]
    names = " ".join(f for f, _ in frames)
    locations = " ".join(loc for _, loc in frames)
    first = lambda pattern: next((loc for _, loc in frames if pattern in loc), "?")
    if not args.group:
        key = first(args.file)
    elif "pow" in names.lower() or "lane_exp_log" in locations:
        key = "pow"
    elif "evaluateLighting" in names:
        key = "lighting"
    elif "shadeFragments" in names:
        key = "shader"
    elif "storeRgbaRun" in names:
        key = "store"
    elif "weightsOf" in names:
        key = "weights"
    elif "shadePacket" in names:
        key = "shadePacket"
    else:
        key = "scan"
    totals[key] += count
total = sum(totals.values())
print(f"{total} samples in {name}")
for key, count in totals.most_common(30):
    print(f"{100 * count / total:5.1f} {key}")
