"""Conversions to and from shapely, and matplotlib plotting.

Both libraries are optional: they are imported when these functions run.

``to_shapely`` flattens curves within a tolerance (chords whose sagitta is at
most tol) into shapely geometry: closed curves become polygons (assembled
with their holes by nesting: even-odd), open ones line strings.
``from_shapely`` turns polygons, line strings and their multi- and collection
forms back into kerf chains of straight segments.  ``plot`` draws curves on a
matplotlib Axes exactly where matplotlib can (lines, quadratics and cubics as
path codes) and rational or higher-degree segments as integral cubics within
``tol`` (kerf.svg.hermite_cubics).
"""

from __future__ import annotations

import math

import numpy as np

from typing import Any, List, Sequence, Union

from .curves import BSpline, Bezier, Curve

__all__ = ["chords", "flatten", "to_shapely", "from_shapely", "plot"]


def chords(seg, tol):
    """Chords a polyline needs for the segment within tol: sagitta <= tol,
    n = ceil(L sqrt(k_max / (8 tol))) with k_max from 33 samples (1 for a line)."""
    if seg.degree == 1:
        return 1
    k = max(abs(seg.curvature(u)) for u in np.linspace(0.0, 1.0, 33))
    return max(1, int(math.ceil(seg.length() * math.sqrt(max(k, 1e-300) / (8.0 * tol)))))


def flatten(curve, tol):
    """Points of a polyline within tol of the chain (per segment, `chords`
    of equal parameter steps); closed chains do not repeat their first point."""
    out = []
    for s in curve.segments:
        n = chords(s, tol)
        out.append(s.eval(np.linspace(0.0, 1.0, n + 1))[:-1])
    if not curve.closed:
        out.append(np.asarray(curve.segments[-1].points[-1:], dtype=np.float64))
    return np.vstack(out)


def to_shapely(curves: Sequence[Union[Curve, BSpline]], tol: float = 1e-3) -> Any:
    """shapely geometry of kerf curves (a Polygon, MultiPolygon, LineString,
    MultiLineString or GeometryCollection)."""
    from shapely.geometry import GeometryCollection, LineString, MultiLineString, MultiPolygon, Point, Polygon

    curves = list(curves)
    rings = [Polygon(flatten(c, tol)) for c in curves if c.closed]
    lines = [LineString(flatten(c, tol)) for c in curves if not c.closed]
    polys = []
    if rings:
        # even-odd nesting: a ring inside an odd number of others is a hole
        # (tested with a point of the ring itself: rings do not cross)
        pts = [Point(r.exterior.coords[0]) for r in rings]
        depth = [sum(1 for j, o in enumerate(rings) if j != i and o.contains(pts[i])) for i in range(len(rings))]
        for i, r in enumerate(rings):
            if depth[i] % 2:
                continue
            holes = [rings[j].exterior for j in range(len(rings))
                     if depth[j] == depth[i] + 1 and r.contains(pts[j])]
            polys.append(Polygon(r.exterior, holes))
    poly = None if not polys else (polys[0] if len(polys) == 1 else MultiPolygon(polys))
    line = None if not lines else (lines[0] if len(lines) == 1 else MultiLineString(lines))
    parts = [g for g in (poly, line) if g is not None]
    if not parts:
        return GeometryCollection()
    return parts[0] if len(parts) == 1 else GeometryCollection(parts)


def _ring_curve(coords, closed):
    pts = np.asarray(coords, dtype=np.float64)[:, :2]
    if closed and len(pts) > 1 and np.array_equal(pts[0], pts[-1]):
        pts = pts[:-1]
    keep = [pts[0]]
    for p in pts[1:]:
        if not np.array_equal(p, keep[-1]):
            keep.append(p)
    pts = np.asarray(keep)
    n = len(pts) if closed else len(pts) - 1
    segs = [Bezier([pts[i], pts[(i + 1) % len(pts)]]) for i in range(n)]
    return Curve(segs, closed=closed)


def from_shapely(geom: Any) -> List[Curve]:
    """kerf chains of straight segments from shapely geometry."""
    t = geom.geom_type
    if t == "Polygon":
        if geom.is_empty:
            return []
        return [_ring_curve(geom.exterior.coords, True)] + [_ring_curve(r.coords, True) for r in geom.interiors]
    if t in ("LineString", "LinearRing"):
        return [] if geom.is_empty else [_ring_curve(geom.coords, t == "LinearRing")]
    if t in ("MultiPolygon", "MultiLineString", "GeometryCollection"):
        return [c for g in geom.geoms for c in from_shapely(g)]
    raise ValueError(f"from_shapely: {t} has no curves (points carry no length)")


def plot(curves: Sequence[Union[Curve, BSpline]], ax: Any = None, tol: float = 1e-3, **style: Any) -> Any:
    """Draw kerf curves on a matplotlib Axes (a new one if None); style goes
    to the PathPatch (default: no fill).  Returns the Axes."""
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path

    from .svg import hermite_cubics

    if ax is None:
        import matplotlib.pyplot as plt

        ax = plt.figure().add_subplot()
    if isinstance(curves, Curve):
        curves = [curves]
    verts, codes = [], []
    for c in curves:
        for i, s in enumerate(c.segments):
            p = np.asarray(s.points, dtype=np.float64)[:, :2]
            if i == 0:
                verts.append(p[0])
                codes.append(Path.MOVETO)
            if s.weights is None and s.degree <= 3:
                verts.extend(p[1:])
                codes.extend([(Path.LINETO, Path.CURVE3, Path.CURVE4)[s.degree - 1]] * s.degree)
            else:
                for h in hermite_cubics(s, tol):
                    verts.extend(np.asarray(h.points)[1:])
                    codes.extend([Path.CURVE4] * 3)
        if c.closed:
            verts.append(verts[-1])
            codes.append(Path.CLOSEPOLY)
    style = {"fill": False, **style}
    ax.add_patch(PathPatch(Path(np.asarray(verts), codes), **style))
    ax.set_aspect("equal")
    ax.autoscale_view()
    return ax
