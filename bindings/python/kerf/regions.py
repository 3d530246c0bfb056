"""Regions over the C ABI: offset_region (the trimmed offset of closed and
open curves, kernel/src/trim/) and fill_region (the set closed curves fill
by SVG's rules), their curves arguments read as chains, their loops as
Curves.  Above curves.py and interop.py (shapely input), below drawing.py
and gcode.py."""

from __future__ import annotations

from typing import Any, List, Optional, Sequence, Union

import numpy as np

from ._errors import U32
from ._errors import count_arg as _count

from . import _kerf
from . import curve_ops as ops
from .curves import CAPS, JOIN_ALIASES, JOINS, BSpline, Bezier, Curve, Length
from .interop import from_shapely
from .units import length

__all__ = ["Loops", "offset_region", "fill_region", "FILL_RULES"]


def _as_chain(c):
    if isinstance(c, BSpline):
        return c.to_curve()
    if isinstance(c, Bezier):
        return Curve([c])
    return c


def _polyline(a):
    """An (N, 2) array as a chain of lines: closed when its last point
    repeats its first (shapely's rings), open otherwise; repeated points
    are dropped."""
    P = np.asarray(a, dtype=np.float64)
    keep = np.r_[True, np.any(P[1:] != P[:-1], axis=1)]
    P = P[keep]
    closed = len(P) > 3 and np.array_equal(P[0], P[-1])
    if len(P) < 2:
        from ._errors import DegenerateError

        raise DegenerateError("a polyline needs two distinct points", -7, 1, -1)
    return Curve([Bezier(P[i:i + 2]) for i in range(len(P) - 1)], closed=closed)


def _chains_of(curves):
    """The chains of offset_region's and fill_region's curves argument: one
    curve or a list of them -- Curve, BSpline, Bezier, shapely geometry
    ((Multi)Polygon, (Multi)LineString, LinearRing, collections of them:
    kerf.from_shapely) or an (N, 2) array of points (a polyline)."""
    items = curves if isinstance(curves, (list, tuple)) else [curves]
    out = []
    for c in items:
        if hasattr(c, "geom_type"):  # shapely, without importing it
            out += from_shapely(c)
        elif isinstance(c, np.ndarray) and c.ndim == 2 and c.shape[1] == 2:
            out.append(_polyline(c))
        else:
            out.append(_as_chain(c))
    return out


FILL_RULES = ("nonzero", "evenodd")


def _fills(chains, fill, paths):
    """[(path, rule index), ...] per chain for the kernel's fills, or None
    (fill None: the region by nesting)."""
    from ._errors import InvalidArgumentError

    if fill is None:
        if paths is not None:
            raise InvalidArgumentError("paths needs a fill rule (fill='nonzero' or 'evenodd')", -2, 3, -1)
        return None
    rules = [fill] * len(chains) if isinstance(fill, str) else list(fill)
    paths = [0] * len(chains) if paths is None else [_count(p, "paths[i]", 0, U32) for p in paths]
    if len(rules) != len(chains) or len(paths) != len(chains):
        raise InvalidArgumentError(f"fill and paths need one entry per curve ({len(chains)})", -2, 3, -1)
    for r in rules:
        if r not in FILL_RULES:
            raise InvalidArgumentError(f"fill must be one of {FILL_RULES}, got {r!r}", -2, 3, -1)
    return [(p, FILL_RULES.index(r)) for p, r in zip(paths, rules)]


def _no_gc(work):
    """work() with Python's cyclic garbage collector paused: converting a
    region of 300 000 segments to and from the kernel allocates millions of
    arrays and tuples, none of them in a cycle, and the collections they
    started walked every live object again and again (8 % of a 10 000-star
    offset, and growing with the count)."""
    import gc

    paused = gc.isenabled()
    gc.disable()
    try:
        return work()
    finally:
        if paused:
            gc.enable()


class Loops(List[Curve]):
    """The loops of a region (offset_region, fill_region): a list of Curves
    that draws itself in Jupyter (_repr_svg_), as a Curve does."""

    def _repr_svg_(self) -> str:
        if not self:
            return '<svg xmlns="http://www.w3.org/2000/svg" width="0" height="0"/>'
        boxes = [c.bbox() for c in self]
        lo = np.min([b[0][:2] for b in boxes], axis=0)
        hi = np.max([b[1][:2] for b in boxes], axis=0)
        size = float(np.max(hi - lo)) or 1.0
        return ops.svg_picture([c.to_polyline(size * 1e-3)[:, :2] for c in self], [c.closed for c in self])


def _curves_of(loops):
    return Loops(Curve._from_kernel(segs, closed, with_params=False) for segs, closed in loops)


def fill_region(curves: Any,
                fill: Union[str, Sequence[str]] = "nonzero", paths: Optional[Sequence[int]] = None,
                close_tol: float = 1e-9) -> Loops:
    """The boundary of the set closed curves fill the way SVG fills paths,
    as a list of Curves (outer loops counter-clockwise, holes clockwise):
    the curves of one path (paths: a path number per curve, default all
    one path) fill where their winding numbers, as drawn, sum to nonzero
    (fill="nonzero") or to an odd number ("evenodd"; fill may also be a
    rule per curve, one per path), and the paths' sets are painted together
    (their union).  [] when nothing is filled."""
    chains = _chains_of(curves)
    fills = _fills(chains, fill, paths)
    return _no_gc(lambda: _curves_of(_kerf.region_fill([c._abi() for c in chains], fills, float(close_tol))))


def offset_region(curves: Any, d: Length,
                  tol: Length = 1e-3, join: str = "round", miter_limit: float = 4.0, method: str = "auto",
                  outline: bool = False, cap: str = "butt", fillet: Length = 0.0,
                  fill: Optional[Union[str, Sequence[str]]] = None, paths: Optional[Sequence[int]] = None) -> Loops:
    """Trimmed offset of a region: the boundary of the points within |d| of
    the curves (d > 0) or of the region shrunk by |d| (d < 0), as a list of
    Curves.  Closed curves are oriented by nesting (outer counter-clockwise,
    holes clockwise) whatever their drawn direction, so d > 0 grows the
    region; closed curves that cross (each other or themselves) bound the
    set they fill -- overlapping shapes their union, a figure eight both
    lobes -- and that set is offset; open curves are offset on the side of d
    and trimmed.  join:
    "round", "miter" (with miter_limit) or "bevel" at corners.  With
    outline=True open curves become the closed outline of their stroke of
    half-width |d|, with caps "butt", "round" or "square".  fillet > 0
    rounds the corners trimming leaves (where swallowtails were cut away)
    with arcs of that radius, tangent to both sides on the inside of the
    turn: they keep farther than |d| from the input; a corner whose fillet
    does not touch both sides stays sharp.  With fill ("nonzero",
    "evenodd", or a rule per curve; paths as for fill_region) the closed
    curves bound the set they fill by that rule, as SVG fills paths, and
    that set is offset.  An offset that vanishes gives [].  d, tol and
    fillet are numbers or lengths with a unit ("0.5mm", "0.02in": kerf.units);
    join also takes shapely's spelling "mitre".  curves: one or a list of
    Curve, BSpline, Bezier, shapely geometries ((Multi)Polygon,
    (Multi)LineString: as kerf.from_shapely reads them) and (N, 2) arrays
    (polylines, closed when the last point repeats the first)."""
    join = JOIN_ALIASES.get(join, join) if isinstance(join, str) else join
    if join not in JOINS:
        from ._errors import InvalidArgumentError

        raise InvalidArgumentError(f"join must be one of {JOINS} (or 'mitre'), got {join!r}", -2, 4, -1)
    if cap not in CAPS:
        from ._errors import InvalidArgumentError

        raise InvalidArgumentError(f"cap must be one of {CAPS}, got {cap!r}", -2, 8, -1)
    chains = _chains_of(curves)
    d, tol, fillet, fills = length(d, "d"), length(tol, "tol"), length(fillet, "fillet"), _fills(chains, fill, paths)
    return _no_gc(lambda: _curves_of(_kerf.region_offset(
        [c._abi() for c in chains], d, tol, JOINS.index(join), float(miter_limit), str(method), 1e-9, bool(outline),
        CAPS.index(cap), fillet, fills)))
