#!/usr/bin/env python3
"""Pictures for docs/algorithms/trimming.md: raw offsets (thin red) and
trimmed offsets (blue) of the parabola of seed 002 (d = -0.8, Figure 13.8)
and of a five-petal star (shrunk until its stems pinch off).

    python3 tools/docs/trim_pictures.py docs/algorithms/img
"""

import math
import pathlib
import sys

import numpy as np

import kerf
from kerf.svg import Picture


def star():
    pat = [0.8, 6, 8, 6, 0.8]
    n = 5 * len(pat)
    pts = [[pat[i % len(pat)] * math.cos(2 * math.pi * (i + 0.5) / n),
            pat[i % len(pat)] * math.sin(2 * math.pi * (i + 0.5) / n)] for i in range(n)]
    return kerf.BSpline(3, range(n + 1), pts, periodic=True).to_curve()


def draw(path, curve, d, w):
    pic = Picture()
    raw = curve.offset(d, tol=1e-6).curve
    pic.curve(curve, f"fill:none;stroke:#222;stroke-width:{w}")
    pic.curve(raw, f"fill:none;stroke:#d62728;stroke-width:{w / 2}")
    for loop in kerf.offset_region([curve], d, tol=1e-6):
        pic.curve(loop, f"fill:none;stroke:#1f77b4;stroke-width:{2 * w}")
    pic.write(path, f"trimmed offset, d = {d}")
    print(f"wrote {path}")


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "docs/algorithms/img")
    out.mkdir(parents=True, exist_ok=True)
    draw(out / "trim-parabola.svg", kerf.Curve([kerf.Bezier([[-1, 1], [0, -1], [1, 1]])]), -0.8, 0.01)
    draw(out / "trim-star.svg", star(), -0.7, 0.05)


if __name__ == "__main__":
    main()
