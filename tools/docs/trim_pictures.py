#!/usr/bin/env python3
"""Pictures for docs/algorithms/trimming.md: raw offsets (thin red) and
trimmed offsets (blue) of the parabola of seed 002 (d = -0.8, Figure 13.8),
of a five-petal star (shrunk until its stems pinch off) and of a crescent
with bevel joins at its tips, grown past its inner arc's radius (the fan of
the inner arc's normals beyond their centre, step 2); and one path of two
overlapping circles and a square drawn the same way round, filled by the
nonzero and the even-odd rule and shrunk (fill rules).

    python3 tools/docs/trim_pictures.py docs/algorithms/img
"""

import math
import pathlib
import sys

import numpy as np

import kerf
import kerf.arcs
from kerf.svg import Picture


def star():
    pat = [0.8, 6, 8, 6, 0.8]
    n = 5 * len(pat)
    pts = [[pat[i % len(pat)] * math.cos(2 * math.pi * (i + 0.5) / n),
            pat[i % len(pat)] * math.sin(2 * math.pi * (i + 0.5) / n)] for i in range(n)]
    return kerf.BSpline(3, range(n + 1), pts, periodic=True).to_curve()


def crescent():
    """Arcs of radius 2 about the origin and 1.7 about (0, 1.2 + sqrt(0.33)),
    meeting at the tips (-+1.6, 1.2)."""
    def arc(cx, cy, r, a0, a1):
        h, m = 0.5 * (a1 - a0), 0.5 * (a0 + a1)
        pts = [[cx + r * math.cos(a0), cy + r * math.sin(a0)],
               [cx + r / math.cos(h) * math.cos(m), cy + r / math.cos(h) * math.sin(m)],
               [cx + r * math.cos(a1), cy + r * math.sin(a1)]]
        return kerf.Bezier(pts, [1.0, math.cos(h), 1.0])
    yc = 1.2 + math.sqrt(0.33)
    a0, b0, b1 = math.atan2(1.2 - yc, 1.6), math.atan2(1.2, -1.6), math.atan2(1.2, 1.6) + 2 * math.pi
    a1 = -math.pi - a0
    segs = [arc(0, 0, 2, b0 + k * (b1 - b0) / 4, b0 + (k + 1) * (b1 - b0) / 4) for k in range(4)]
    segs += [arc(0, yc, 1.7, a0 + k * (a1 - a0) / 2, a0 + (k + 1) * (a1 - a0) / 2) for k in range(2)]
    return kerf.Curve(segs, closed=True)


def draw(path, curve, d, w, join="round"):
    pic = Picture()
    raw = curve.offset(d, tol=1e-6).curve
    pic.curve(curve, f"fill:none;stroke:#222;stroke-width:{w}")
    pic.curve(raw, f"fill:none;stroke:#d62728;stroke-width:{w / 2}")
    for loop in kerf.offset_region([curve], d, tol=1e-6, join=join):
        pic.curve(loop, f"fill:none;stroke:#1f77b4;stroke-width:{2 * w}")
    pic.write(path, f"trimmed offset, d = {d}")
    print(f"wrote {path}")


def circle(cx, cy, r):
    return kerf.Curve(kerf.arcs.circle_arc([cx, cy], r, 0.0, 2 * math.pi), closed=True)


def draw_fills(path, d, w):
    """One path of two overlapping circles and a square inside the first, all
    counter-clockwise: the nonzero rule fills their union, even-odd leaves
    the lens and the square empty; each shrunk by d (blue), side by side."""
    pic = Picture()
    for dx, rule in ((0.0, "nonzero"), (6.0, "evenodd")):
        sq = [[dx - 0.5, -0.5], [dx + 0.5, -0.5], [dx + 0.5, 0.5], [dx - 0.5, 0.5]]
        square = kerf.Curve([kerf.Bezier([sq[k], sq[(k + 1) % 4]]) for k in range(4)], closed=True)
        path_ = [circle(dx, 0, 2), circle(dx + 2.2, 0, 1.6), square]
        for c in path_:
            pic.curve(c, f"fill:none;stroke:#222;stroke-width:{w}")
        for loop in kerf.offset_region(path_, d, tol=1e-6, fill=rule):
            pic.curve(loop, f"fill:none;stroke:#1f77b4;stroke-width:{2 * w}")
    pic.write(path, f"fill rules nonzero (left) and evenodd (right), shrunk by {-d}")
    print(f"wrote {path}")


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "docs/algorithms/img")
    out.mkdir(parents=True, exist_ok=True)
    draw(out / "trim-parabola.svg", kerf.Curve([kerf.Bezier([[-1, 1], [0, -1], [1, 1]])]), -0.8, 0.01)
    draw(out / "trim-star.svg", star(), -0.7, 0.05)
    draw(out / "trim-crescent-bevel.svg", crescent(), 2.0, 0.02, join="bevel")
    draw_fills(out / "trim-fill-rules.svg", -0.15, 0.03)


if __name__ == "__main__":
    main()
