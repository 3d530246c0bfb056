#!/usr/bin/env python3
"""The gallery of docs/gallery/: offsets of real-looking drawings.

    python3 tools/docs/gallery.py --inputs    # (re)draw the input drawings
    python3 tools/docs/gallery.py             # offset them: pictures + G-code

Inputs (docs/gallery/input/*.svg, drawn by this script, committed):
  lettering.svg  "kerf" in DejaVu Sans Bold (matplotlib's TextPath: the
                 font's quadratic outlines, letters with holes)
  gear.svg       an involute spur gear, module 2, 14 teeth, 20 degrees, with a
                 bore: involute flanks as Hermite cubics (6 per flank), tip and
                 root circles as arcs, radial feet below the base circle
  plate.svg      a plate with rounded corners, two holes and a slot (arcs)
For each: the trimmed offsets (outward and inward) over the input, written as
docs/gallery/<name>.svg, and the toolpath as docs/gallery/<name>.gcode.
The test suite (tests/python/test_gallery.py) runs the same offsets, renders
every picture to PNG with cairosvg and checks the G-code.
"""

import argparse
import math
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
GALLERY = ROOT / "docs" / "gallery"
INPUT = GALLERY / "input"

# name: (offset distances, tolerance), in mm
CASES = {
    "lettering": ((0.6, -0.35), 1e-3),
    "gear": ((1.0, -0.8), 1e-3),
    "plate": ((3.0, -1.5), 1e-3),
}


def _svg(d_paths, size, title):
    w, h = size
    body = "\n  ".join(f'<path d="{d}" fill="none" stroke="black" stroke-width="0.3"/>' for d in d_paths)
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}mm" height="{h}mm" viewBox="0 0 {w} {h}">\n'
            f"  <title>{title}</title>\n  {body}\n</svg>\n")


def lettering():
    from matplotlib.font_manager import FontProperties
    from matplotlib.path import Path
    from matplotlib.textpath import TextPath

    tp = TextPath((0, 0), "kerf", size=20, prop=FontProperties(family="DejaVu Sans", weight="bold"))
    v, codes = tp.vertices, tp.codes
    lo, hi = v.min(axis=0), v.max(axis=0)
    ox, oy = 5 - lo[0], hi[1] + 5

    def xy(p):
        return f"{p[0] + ox:.6f},{oy - p[1]:.6f}"

    d, i = [], 0
    while i < len(codes):
        c = codes[i]
        if c == Path.MOVETO:
            d.append(f"M {xy(v[i])}")
            i += 1
        elif c == Path.LINETO:
            d.append(f"L {xy(v[i])}")
            i += 1
        elif c == Path.CURVE3:
            d.append(f"Q {xy(v[i])} {xy(v[i + 1])}")
            i += 2
        elif c == Path.CURVE4:
            d.append(f"C {xy(v[i])} {xy(v[i + 1])} {xy(v[i + 2])}")
            i += 3
        elif c == Path.CLOSEPOLY:
            d.append("Z")
            i += 1
        else:
            i += 1
    size = (math.ceil(hi[0] - lo[0] + 10), math.ceil(hi[1] - lo[1] + 10))
    return _svg([" ".join(d)], size, "kerf in DejaVu Sans Bold")


def _involute(rb, t, sign=1.0):
    return rb * np.array([math.cos(t) + t * math.sin(t), sign * (math.sin(t) - t * math.cos(t))])


def gear(m=2.0, z=14, alpha=math.radians(20), bore=6.0):
    """Traversed counter-clockwise (model y up; SVG's y down flips that)."""
    rp = m * z / 2
    ra, rf, rb = rp + m, rp - 1.25 * m, rp * math.cos(alpha)
    ta = math.sqrt((ra / rb) ** 2 - 1)  # involute parameter at the tip
    # start a little above the base circle: the involute's speed vanishes there
    t0 = max(0.08, math.sqrt(max((rf / rb) ** 2 - 1, 0.0)))
    inv = math.tan(alpha) - alpha
    c = ra + 4

    def rot(p, a):
        return np.array([p[0] * math.cos(a) - p[1] * math.sin(a), p[0] * math.sin(a) + p[1] * math.cos(a)])

    def P(p):
        return f"{c + p[0]:.9f},{c - p[1]:.9f}"

    def flank(base, sign, pieces=6):
        """Hermite cubics of the involute from t0 to ta, mirrored by sign and
        rotated to base (the angle where it leaves the base circle)."""
        out = []
        ts = np.linspace(t0, ta, pieces + 1)
        for u0, u1 in zip(ts[:-1], ts[1:]):
            h = u1 - u0
            p0, p1 = _involute(rb, u0, sign), _involute(rb, u1, sign)
            d0 = rb * u0 * np.array([math.cos(u0), sign * math.sin(u0)]) * h
            d1 = rb * u1 * np.array([math.cos(u1), sign * math.sin(u1)]) * h
            out.append([rot(q, base) for q in (p0, p0 + d0 / 3, p1 - d1 / 3, p1)])
        return out

    d = []
    for k in range(z):
        a = 2 * math.pi * k / z
        lo = flank(a - math.pi / (2 * z) - inv, 1.0)
        hi = flank(a + math.pi / (2 * z) + inv, -1.0)
        foot_lo = lo[0][0] / np.linalg.norm(lo[0][0]) * rf
        foot_hi = hi[0][0] / np.linalg.norm(hi[0][0]) * rf
        d.append(f"{'M' if k == 0 else 'A'} " + (f"{P(foot_lo)}" if k == 0 else
                                                   f"{rf:.9f} {rf:.9f} 0 0 0 {P(foot_lo)}"))
        d.append(f"L {P(lo[0][0])}")
        d += [f"C {P(q[1])} {P(q[2])} {P(q[3])}" for q in lo]
        d.append(f"A {ra:.9f} {ra:.9f} 0 0 0 {P(hi[-1][3])}")
        d += [f"C {P(q[2])} {P(q[1])} {P(q[0])}" for q in reversed(hi)]
        d.append(f"L {P(foot_hi)}")
        if k == z - 1:
            first = flank(-math.pi / (2 * z) - inv, 1.0)[0][0]
            d.append(f"A {rf:.9f} {rf:.9f} 0 0 0 {P(first / np.linalg.norm(first) * rf)} Z")
    bore_d = (f"M {c + bore:.9f},{c:.9f} A {bore} {bore} 0 1 0 {c - bore:.9f},{c:.9f} "
              f"A {bore} {bore} 0 1 0 {c + bore:.9f},{c:.9f} Z")
    size = (math.ceil(2 * c), math.ceil(2 * c))
    return _svg([" ".join(d), bore_d], size, f"involute spur gear, module {m}, {z} teeth")


def plate():
    d_outer = ("M 15,5 L 75,5 A 10,10 0 0 1 85,15 L 85,45 A 10,10 0 0 1 75,55 L 50,55 "
               "C 40,55 38,42 30,42 L 15,42 A 10,10 0 0 1 5,32 L 5,15 A 10,10 0 0 1 15,5 Z")
    d_hole1 = "M 26,22 A 6,6 0 1 0 14,22 A 6,6 0 1 0 26,22 Z"
    d_hole2 = "M 75,40 A 4,4 0 1 0 67,40 A 4,4 0 1 0 75,40 Z"
    d_slot = "M 40,16 L 60,16 A 5,5 0 0 1 60,26 L 40,26 A 5,5 0 0 1 40,16 Z"
    return _svg([d_outer, d_hole1, d_hole2, d_slot], (90, 60), "plate with holes and a slot")


def draw_inputs():
    INPUT.mkdir(parents=True, exist_ok=True)
    for name, fn in (("lettering", lettering), ("gear", gear), ("plate", plate)):
        (INPUT / f"{name}.svg").write_text(fn())
        print(f"wrote {INPUT / name}.svg")


def offsets(name, out_dir):
    """Offset one gallery input; write the picture and the G-code; return a
    summary dict (used by the test and the benchmark)."""
    import kerf
    from kerf.gcode import GcodeOptions, polyline_moves, write_gcode
    from kerf.svg import save_svg

    ds, tol = CASES[name]
    curves = kerf.read(INPUT / f"{name}.svg")
    results, passes = [], []
    for d in ds:
        loops = kerf.offset_region(curves, d, tol=tol)
        results += loops
        passes.append((d, loops))
    pic = out_dir / f"{name}.svg"
    save_svg(pic, results, tol=tol, input=curves, title=f"kerf gallery: {name}, d = {ds}")
    gc = out_dir / f"{name}.gcode"
    stats = write_gcode(gc, passes, tol, GcodeOptions(depth=1.0, lead=0.0), source=f"gallery {name}",
                        version=kerf.__version__)
    poly = sum(polyline_moves(c, tol) for c in results)
    return {"name": name, "curves": curves, "passes": passes, "picture": pic, "gcode": gc, "stats": stats,
            "polyline_moves": poly, "segments": sum(len(c) for c in results), "tol": tol}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--inputs", action="store_true", help="redraw the input drawings")
    args = ap.parse_args()
    if args.inputs:
        draw_inputs()
        return 0
    for name in CASES:
        s = offsets(name, GALLERY)
        st = s["stats"]
        print(f"{name}: {s['segments']} offset segments; G-code {st['G1']} G1 + {st['G2']} G2 + {st['G3']} G3 "
              f"vs {s['polyline_moves']} polyline G1 at tol {s['tol']:g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
