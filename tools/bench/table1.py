#!/usr/bin/env python3
"""Valasek & Vida's Table 1, reproduced with kerf, and the same for every method.

Segments needed to reach the relative errors 1e-2 and 1e-5 (of the curve's
bounding-box diagonal) for a cubic, a quartic and a circular arc, offset at
d = 0.1 x size towards the convex side, measured by kerf's independent checker.
The paper gives no curves or distances, so ours are stated here; its numbers
are printed beside ours for the three PNC variants it reports.

    python3 tools/bench/table1.py [--pictures DIR]
"""

import argparse
import math
import pathlib

import numpy as np

import kerf

PAPER = {  # seed 001, Table 1: integral quintic, rational quintic, integral quartic
    ("cubic", 1e-2): (4, 3, 5), ("cubic", 1e-5): (18, 10, 77),
    ("quartic", 1e-2): (4, 4, 9), ("quartic", 1e-5): (20, 12, 65),
    ("circular arc", 1e-2): (4, 1, 5), ("circular arc", 1e-5): (17, 4, 79),
}
PNC = ("pnc-quintic", "pnc-rational", "pnc-quartic")


def curves():
    h = math.pi / 4  # a 90 degree arc of radius 2
    arc = kerf.Bezier([[2, 0], [2, 2 * math.tan(h)], [2 * math.cos(2 * h), 2 * math.sin(2 * h)]], [1, math.cos(h), 1])
    return {
        "cubic": kerf.Curve([kerf.Bezier([[0, 0], [1, 2], [3, 2.5], [4, 0.5]])]),
        "quartic": kerf.Curve([kerf.Bezier([[0, 0], [0.5, 1.5], [2, 2.2], [3.5, 1.5], [4, 0]])]),
        "circular arc": kerf.Curve([arc]),
    }


def run(curve, method, rel):
    lo, hi = curve.bbox()
    size = float(np.hypot(*(hi - lo)))
    # towards the convex side: the right of travel for these clockwise-turning curves is inward,
    # so d < 0 moves out (k < 0 means d_pos = -1/k_min); take whichever keeps away from cusps
    d_neg, d_pos = curve.critical_distances()
    d = 0.1 * size if d_pos > 0.1 * size else -0.1 * size
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = curve.offset(d, tol=rel * size, method=method)
    err = curve.offset_error(d, r.curve, samples=200) / size
    return len(r.curve), err, r.curve


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pictures", type=pathlib.Path)
    args = ap.parse_args()
    cs = curves()
    print("PNC variants, kerf (paper):\n")
    print("| curve, rel. error | integral quintic | rational quintic | integral quartic |")
    print("|---|---|---|---|")
    for name, c in cs.items():
        for rel in (1e-2, 1e-5):
            cells = []
            for m, paper in zip(PNC, PAPER[(name, rel)]):
                n, err, _ = run(c, m, rel)
                cells.append(f"{n} ({paper})" + ("" if err <= rel * 1.02 else f" missed: {err:.1e}"))
            print(f"| {name} {rel:.0e} | " + " | ".join(cells) + " |")
    methods = [m for m in kerf.OFFSET_METHODS if m != "exact"]
    print("\nEvery method (segments; control points in brackets):\n")
    print("| curve, rel. error | " + " | ".join(methods) + " |")
    print("|---|" + "---|" * len(methods))
    for name, c in cs.items():
        for rel in (1e-2, 1e-5):
            cells = []
            for m in methods:
                n, err, out = run(c, m, rel)
                cells.append(f"{n} [{out.control_points}]" + ("" if err <= rel * 1.02 else " (missed)"))
            print(f"| {name} {rel:.0e} | " + " | ".join(cells) + " |")
    print("\nMeasured convergence order (cubic; segments n at rel. 1e-3 and 1e-6: order = 3 / log10(n6/n3))")
    print("and continuity at the output's joints (largest tangent angle, largest relative curvature jump):\n")
    print("| method | n(1e-3) | n(1e-6) | order | max angle (rad) | max rel. curvature jump | continuity |")
    print("|---|---|---|---|---|---|---|")
    c = cs["cubic"]
    for m in methods:
        n3, _, _ = run(c, m, 1e-3)
        n6, _, out = run(c, m, 1e-6)
        order = 3 / math.log10(n6 / n3) if n6 > n3 else float("inf")
        ang, jump = 0.0, 0.0
        for a, b in zip(out.segments, out.segments[1:]):
            fa, fb = a.frame(1.0), b.frame(0.0)
            ta, tb = fa["tangent"], fb["tangent"]
            ang = max(ang, abs(math.atan2(ta[0] * tb[1] - ta[1] * tb[0], float(np.dot(ta, tb)))))
            jump = max(jump, abs(fa["curvature"] - fb["curvature"]) / max(abs(fa["curvature"]), abs(fb["curvature"]), 1e-300))
        cont = "G2" if ang < 1e-9 and jump < 1e-6 else ("G1" if ang < 1e-9 else "G0")
        print(f"| {m} | {n3} | {n6} | {order:.1f} | {ang:.1e} | {jump:.1e} | {cont} |")
    if args.pictures:
        from kerf.svg import Picture

        args.pictures.mkdir(parents=True, exist_ok=True)
        for name, c in cs.items():
            for m in ("auto", "tiller-hanson", "pnc-quintic"):
                _, _, out = run(c, m, 1e-3)
                pic = Picture()
                pic.curve(c, "fill:none;stroke:#222;stroke-width:0.02")
                pic.curve(out, "fill:none;stroke:#1f77b4;stroke-width:0.02")
                for s in out.segments:
                    pic.dot(s.points[0], 0.03, "fill:#d62728")
                path = args.pictures / f"offset-{name.replace(' ', '-')}-{m}.svg"
                pic.write(path, f"{name}, {m}, 1e-3")
                print(f"wrote {path}")


if __name__ == "__main__":
    main()
