#!/usr/bin/env python3
"""Seed corpora for the fuzz targets (scripts/fuzz), from the tests' own
inputs: tests/data's JSON curves and kerf-plot's example configuration and
G-code for fuzz_plot, and the test shapes (squares, circles' control
polygons, a parabola, crossing lines) encoded in contract.h's number format
for the kernel targets; plus tests/fuzz/regress (inputs that once failed).

    python3 tests/fuzz/seeds.py OUTDIR
"""

import glob
import hashlib
import math
import os
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def num(v):
    """contract.h's fuzz_num: tag < 200 reads ((b - 128) / 16 + (tag % 8) / 128)."""
    b = max(0, min(255, int(round(v * 16)) + 128))
    return bytes([0, b])


def nums(vs):
    return b"".join(num(v) for v in vs)


SHAPES = [
    [0, 0, 4, 0, 4, 4, 0, 4],                      # a square's corners
    [1, 0, 1, 1, 0, 1],                            # a quarter circle's control polygon
    [-1, 1, 0, -1, 1, 1],                          # the parabola (t, t^2)
    [0, 0, 2, 3, 4, -2, 6, 0],                     # an S cubic
    [-2, 0, 2, 0, 0, -2, 0, 2],                    # crossing lines
    [math.cos(a) * 3 for a in range(8)] + [math.sin(a) * 3 for a in range(8)],
]


def kernel_seeds():
    out = []
    for s in SHAPES:
        deg = max(1, len(s) // 2 - 1)
        out.append(bytes([deg % 8, 1]) + nums(s) + nums(s[::-1]))           # bezier, intersect
        out.append(bytes([3, 1, 7]) + nums(s * 2) + bytes([1] * 24))          # bspline
        out.append(bytes([1, 0]) + num(0.5) + num(0.01) + bytes([2]) + num(s[0]) + num(s[1]) +
                   b"".join(bytes([0]) + num(x) for x in s[2:]))              # offset
    return out


def plot_seeds():
    out = []
    for f in sorted(glob.glob(os.path.join(ROOT, "tests", "data", "*.json"))):
        out.append(b"\x01" + open(f, "rb").read())
    cfg = os.path.join(ROOT, "docs", "plotter-example.cfg")
    if os.path.exists(cfg):
        out.append(b"\x02" + open(cfg, "rb").read())
    out.append(b"\x00G21 G90\nG0 X1 Y1\nM3\nG1 X5 Y1 F600\nG2 X5 Y5 I0 J2\nG1 X1 Y5\nM5\nM2\n")
    out.append(b"\x00(kerf -- a toolpath)\nG0 Z5\nG0 X0 Y0\nG1 Z-1 F200\nG3 X4 Y0 I2 J0 F600\nG0 Z5\n")
    return out


def main(outdir):
    seeds = {t: kernel_seeds() for t in ("bezier", "bspline", "intersect", "offset")}
    seeds["plot"] = plot_seeds()
    for target, items in seeds.items():
        d = os.path.join(outdir, target)
        os.makedirs(d, exist_ok=True)
        for data in items:
            with open(os.path.join(d, "seed-" + hashlib.sha1(data).hexdigest()[:16]), "wb") as f:
                f.write(data)
        for f in glob.glob(os.path.join(HERE, "regress", target, "*")):
            shutil.copy(f, os.path.join(d, "regress-" + os.path.basename(f)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
