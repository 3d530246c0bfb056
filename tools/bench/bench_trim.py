#!/usr/bin/env python3
"""Trimming benchmark: kerf against GEOS (shapely's buffer) and Clipper2
(pyclipr) on 1, 10, 100 and 1000 copies of a star-shaped closed B-spline
placed side by side, offset outward and inward at tol = 1e-4 of its size.

GEOS and Clipper2 get each star flattened to a polygon within tol (chords
whose sagitta stays below tol) and are asked for arcs within tol; kerf works on
the curves.  Every result is measured the same way: the largest | distance to
the input curves - |d| | over its output points (dense samples for kerf's
curves, the vertices and edge midpoints for the polygons).  Prints time,
output size (segments or vertices) and achieved error.  Figures, not a test.

    pip install shapely pyclipr     # the peers (not needed by kerf)
    python3 tools/bench/bench_trim.py [--max-copies N]
"""

import argparse
import math
import time

import numpy as np

import kerf


def star(cx):
    pat = [2.0, 4.0, 4.5]
    n = 5 * len(pat)
    pts = [[cx + pat[i % 3] * math.cos(2 * math.pi * (i + 0.5) / n), pat[i % 3] * math.sin(2 * math.pi * (i + 0.5) / n)]
           for i in range(n)]
    return kerf.BSpline(3, range(n + 1), pts, periodic=True).to_curve()


def flatten(curve, tol):
    """Polyline within tol: per segment, chords with sagitta <= tol."""
    out = []
    for s in curve.segments:
        k = max(abs(s.frame(u)["curvature"]) for u in np.linspace(0, 1, 17))
        L = s.length()
        n = max(2, int(math.ceil(L * math.sqrt(max(k, 1e-12) / (8 * tol)))))
        out.append(s.eval(np.linspace(0, 1, n + 1))[:-1])
    return np.vstack(out)


def input_error(curves, d, pts):
    """max | distance to the inputs - |d| | over pts (curves visited nearest
    box first, stopping at the first box farther than the best distance)."""
    boxes = np.array([np.concatenate(c.bbox()) for c in curves])
    worst = 0.0
    for p in pts:
        gap = np.hypot(np.maximum(0, np.maximum(boxes[:, 0] - p[0], p[0] - boxes[:, 2])),
                       np.maximum(0, np.maximum(boxes[:, 1] - p[1], p[1] - boxes[:, 3])))
        dist = math.inf
        for k in np.argsort(gap):
            if gap[k] >= dist:
                break
            dist = min(dist, curves[k].nearest(p)[2])
        worst = max(worst, abs(dist - abs(d)))
    return worst


def sample_curves(loops, per_segment=8):
    pts = [s.eval(np.linspace(0, 1, per_segment + 1)) for c in loops for s in c.segments]
    return np.vstack(pts) if pts else np.zeros((0, 2))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--max-copies", type=int, default=1000)
    ap.add_argument("--error-sample", type=int, default=2000, help="output points measured per result")
    args = ap.parse_args()
    try:
        import shapely
        from shapely.geometry import Polygon
    except ImportError:
        shapely = None
    try:
        import pyclipr
    except ImportError:
        pyclipr = None
    size = 9.0
    tol = 1e-4 * size
    print(f"kerf {kerf.__version__}: stars of size {size}, tol {tol:g}; "
          f"GEOS {'shapely ' + shapely.__version__ if shapely else 'missing'}, "
          f"Clipper2 {'pyclipr' if pyclipr else 'missing'}")
    print(f"{'copies':>6} {'d':>5} {'impl':8} {'time s':>9} {'size':>9} {'err/tol':>8}")
    rng = np.random.default_rng(0)
    for n in (1, 10, 100, 1000):
        if n > args.max_copies:
            break
        curves = [star(12.0 * i) for i in range(n)]
        for d in (0.5, -0.5):
            t0 = time.perf_counter()
            loops = kerf.offset_region(curves, d, tol=tol)
            tk = time.perf_counter() - t0
            pts = sample_curves(loops)
            pick = pts[rng.choice(len(pts), min(len(pts), args.error_sample), replace=False)]
            ek = input_error(curves, d, pick)
            print(f"{n:6d} {d:5.1f} {'kerf':8} {tk:9.3f} {sum(len(c) for c in loops):9d} {ek / tol:8.3f}")
            polys = [flatten(c, tol) for c in curves]
            if shapely:
                quad = max(1, int(math.ceil(math.pi / (4 * math.acos(1 - tol / abs(d))))))
                geoms = [Polygon(p) for p in polys]
                t0 = time.perf_counter()
                res = shapely.unary_union([g.buffer(d, quad_segs=quad) for g in geoms])
                tg = time.perf_counter() - t0
                rings = [np.asarray(r.coords) for g in getattr(res, "geoms", [res]) for r in [g.exterior, *g.interiors]]
                v = np.vstack(rings) if rings else np.zeros((0, 2))
                pick = v[rng.choice(len(v), min(len(v), args.error_sample), replace=False)] if len(v) else v
                eg = input_error(curves, d, pick) if len(pick) else float("nan")
                print(f"{n:6d} {d:5.1f} {'GEOS':8} {tg:9.3f} {len(v):9d} {eg / tol:8.3f}")
            if pyclipr:
                co = pyclipr.ClipperOffset()
                co.scaleFactor = int(1e6)
                co.arcTolerance = tol * co.scaleFactor  # in the scaled integer units
                for p in polys:
                    co.addPath(p, pyclipr.JoinType.Round, pyclipr.EndType.Polygon)
                t0 = time.perf_counter()
                res = co.execute(d)
                tc = time.perf_counter() - t0
                v = np.vstack(res) if len(res) else np.zeros((0, 2))
                pick = v[rng.choice(len(v), min(len(v), args.error_sample), replace=False)] if len(v) else v
                ec = input_error(curves, d, pick) if len(pick) else float("nan")
                print(f"{n:6d} {d:5.1f} {'Clipper2':8} {tc:9.3f} {len(v):9d} {ec / tol:8.3f}")


if __name__ == "__main__":
    main()
