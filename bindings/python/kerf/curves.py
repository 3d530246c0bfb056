"""Curve classes over the C ABI: Bezier, BSpline and Curve (a chain).

All three are plain Python objects holding numpy arrays, so they pickle and
travel to multiprocessing, Dask or Ray workers without extra code.  Arrays
are float64, C-contiguous, control points of shape (count, dim) with dim in
1..4; weights of shape (count,) or None for integral curves.  Conventions
(normal to the right of travel, signed curvature) are in docs/conventions.md.
"""

from __future__ import annotations

from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._errors import SIZE, U32
from ._errors import count_arg as _count

from . import _kerf
from . import curve_ops as ops
from .units import length

__all__ = ["Bezier", "BSpline", "Curve", "OffsetResult", "offset", "OFFSET_METHODS", "JOINS"]

# the types of the public API's arguments (docs/conventions.md)
ArrayLike = npt.ArrayLike
F64 = npt.NDArray[np.float64]
Length = Union[str, float]  # a number (mm) or a length with a unit (kerf.units)

JOINS = ("round", "miter", "bevel")
JOIN_ALIASES = {"mitre": "miter"}  # shapely's spelling
CAPS = ("butt", "round", "square")

OFFSET_METHODS = tuple(_kerf.offset_methods())


def _points(points):
    a = np.ascontiguousarray(points, dtype=np.float64)
    if a.ndim != 2:
        from ._errors import InvalidArgumentError

        raise InvalidArgumentError(
            f"points must have shape (count, dim), got {a.shape}", -2, 1, -1
        )
    return a


def _weights(weights):
    if weights is None:
        return None
    return np.ascontiguousarray(weights, dtype=np.float64)


class Bezier:
    """One Bézier segment on [0, 1], integral or rational."""

    __slots__ = ("points", "weights")

    def __init__(self, points: ArrayLike, weights: Optional[ArrayLike] = None) -> None:
        self.points = _points(points)
        self.weights = _weights(weights)
        # validate once, eagerly: a bad segment fails here, not later
        _kerf.bezier_bbox(self.points, self.weights, False)

    @classmethod
    def _from_kernel(cls, points, weights):
        # a segment the kernel made: already valid float64 arrays of the right
        # shapes, so no conversion and no second validation
        b = object.__new__(cls)
        b.points = points
        b.weights = weights
        return b

    @property
    def degree(self) -> int:
        return self.points.shape[0] - 1

    @property
    def dim(self) -> int:
        return self.points.shape[1]

    @property
    def rational(self) -> bool:
        return self.weights is not None

    def __repr__(self) -> str:
        kind = "rational " if self.rational else ""
        return f"Bezier({kind}degree {self.degree}, dim {self.dim})"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Bezier):
            return NotImplemented
        return np.array_equal(self.points, other.points) and (
            (self.weights is None and other.weights is None)
            or (
                self.weights is not None
                and other.weights is not None
                and np.array_equal(self.weights, other.weights)
            )
        )

    def __getstate__(self):
        return (self.points, self.weights)

    def __setstate__(self, state):
        self.points, self.weights = state

    def eval(self, t: Union[float, ArrayLike]) -> F64:
        """Point at t (shape (dim,)) or points at an array of t (shape (m, dim))."""
        if np.ndim(t) == 0:
            return _kerf.bezier_eval(self.points, self.weights, float(t))
        return _kerf.bezier_eval(self.points, self.weights, np.asarray(t, dtype=np.float64))

    __call__ = eval

    def deriv(self, t: float, order: int = 1) -> F64:
        """Derivatives 0..order at t, shape (order+1, dim)."""
        return _kerf.bezier_deriv(self.points, self.weights, _count(order, "order", 0, _kerf.MAX_DEGREE + 1), float(t))

    def hodograph(self) -> "Bezier":
        """The derivative curve of an integral segment (a rational one's
        derivative is no Bézier curve of its degree: use deriv)."""
        if self.weights is not None:
            from ._errors import InvalidArgumentError

            raise InvalidArgumentError("the hodograph of a rational segment is not a Bezier curve of its points "
                                       "(its derivative is rational of twice the degree): use deriv", -2, 1, -1)
        return Bezier(_kerf.bezier_hodograph(self.points)) if self.degree > 0 else self

    def split(self, t: float) -> Tuple["Bezier", "Bezier"]:
        """(left, right) halves at t."""
        lp, lw, rp, rw = _kerf.bezier_split(self.points, self.weights, float(t))
        return Bezier(lp, lw), Bezier(rp, rw)

    def reversed(self) -> "Bezier":
        """The same segment traversed the other way (t -> 1 - t)."""
        return Bezier(self.points[::-1].copy(), None if self.weights is None else self.weights[::-1].copy())

    def subsegment(self, a: float, b: float) -> "Bezier":
        """The piece over [a, b], reparametrised to [0, 1]."""
        p, w = _kerf.bezier_subsegment(self.points, self.weights, float(a), float(b))
        return Bezier(p, w)

    def elevate(self, r: int = 1) -> "Bezier":
        """The same curve with degree raised by r."""
        p, w = _kerf.bezier_elevate(self.points, self.weights, _count(r, "r", 0, _kerf.MAX_DEGREE))
        return Bezier(p, w)

    def reduce(self, degree: int) -> Tuple["Bezier", float]:
        """(segment of the given lower degree, max control point deviation)."""
        p, w, err = _kerf.bezier_reduce(self.points, self.weights, _count(degree, "degree", 0, _kerf.MAX_DEGREE))
        return Bezier(p, w), err

    def bbox(self, tight: bool = True) -> Tuple[F64, F64]:
        """(lo, hi) of the curve (tight) or of its control points."""
        return _kerf.bezier_bbox(self.points, self.weights, bool(tight))

    def frame(self, t: float) -> Dict[str, Any]:
        """dict: point, tangent, normal, speed, curvature, dcurvature (dk/ds)."""
        return _kerf.bezier_frame(self.points, self.weights, float(t))

    def curvature(self, t: float) -> float:
        return self.frame(t)["curvature"]

    def length(self, a: float = 0.0, b: float = 1.0, tol: float = 1e-12) -> float:
        return _kerf.bezier_length(self.points, self.weights, float(a), float(b), float(tol))

    def nearest(self, query: ArrayLike) -> Tuple[float, F64, float]:
        """(t, point, distance) of the globally nearest point."""
        return _kerf.bezier_nearest(self.points, self.weights, np.asarray(query, dtype=np.float64))


class BSpline:
    """A B-spline / NURBS curve, open (clamped or not) or periodic.

    Knot layouts are those of kerf/bspline.h: open splines have
    count + degree + 1 knots; periodic ones count + 1 knots of one period
    (count distinct points, the span [u_k, u_k+1] governed by P_k..P_k+p).
    """

    __slots__ = ("degree", "points", "weights", "knots", "periodic")

    def __init__(self, degree: int, knots: ArrayLike, points: ArrayLike, weights: Optional[ArrayLike] = None,
                 periodic: bool = False) -> None:
        self.degree = _count(degree, "degree", 0, SIZE)
        self.points = _points(points)
        self.weights = _weights(weights)
        self.knots = np.ascontiguousarray(knots, dtype=np.float64)
        self.periodic = bool(periodic)
        self.domain  # validates

    def _args(self):
        return (self.degree, self.points, self.weights, self.knots, self.periodic)

    def __getstate__(self):
        return self._args()

    def __setstate__(self, state):
        self.degree, self.points, self.weights, self.knots, self.periodic = state

    def __repr__(self) -> str:
        kind = "periodic " if self.periodic else ""
        kind += "NURBS" if self.weights is not None else "B-spline"
        return f"BSpline({kind}, degree {self.degree}, {len(self.points)} points)"

    @property
    def dim(self) -> int:
        return self.points.shape[1]

    @property
    def domain(self) -> Tuple[float, float]:
        return _kerf.bspline_domain(*self._args())

    def eval(self, t: Union[float, ArrayLike]) -> F64:
        if np.ndim(t) == 0:
            return _kerf.bspline_eval(*self._args(), float(t))
        return _kerf.bspline_eval(*self._args(), np.asarray(t, dtype=np.float64))

    __call__ = eval

    def deriv(self, t: float, order: int = 1) -> F64:
        return _kerf.bspline_deriv(*self._args(), _count(order, "order", 0, _kerf.MAX_DEGREE + 1), float(t))

    def insert_knot(self, u: float, times: int = 1) -> "BSpline":
        p, w, k = _kerf.bspline_insert_knot(*self._args(), float(u), _count(times, "times", 1, _kerf.MAX_DEGREE))
        return BSpline(self.degree, k, p, w, self.periodic)

    def frame(self, t: float) -> Dict[str, Any]:
        return _kerf.bspline_frame(*self._args(), float(t))

    def length(self, a: Optional[float] = None, b: Optional[float] = None, tol: float = 1e-12) -> float:
        lo, hi = self.domain
        return _kerf.bspline_length(
            *self._args(), lo if a is None else float(a), hi if b is None else float(b), float(tol)
        )

    def nearest(self, query: ArrayLike) -> Tuple[float, F64, float]:
        return _kerf.bspline_nearest(*self._args(), np.asarray(query, dtype=np.float64))

    def to_curve(self) -> "Curve":
        """The piecewise Bézier chain (one segment per non-empty knot span)."""
        segs, closed = _kerf.bspline_to_beziers(*self._args())
        if not closed:
            # a clamped spline whose ends meet is a closed profile
            first, last = segs[0][0][0], segs[-1][0][-1]
            scale = max(float(np.abs(self.points).max()), 1e-300)
            closed = bool(np.max(np.abs(first - last)) <= 1e-12 * scale)
        return Curve._from_kernel(segs, closed)


class Curve:
    """A chain of Bézier segments, open or closed.

    Segment i covers the parameter interval [params[i], params[i+1]]
    (0, 1, 2, ... unless given); parameters of the chain are in that range.
    """

    __slots__ = ("segments", "closed", "params")

    def __init__(self, segments: Sequence[Union["Bezier", Tuple[Any, ...]]], closed: bool = False,
                 params: Optional[ArrayLike] = None) -> None:
        self.segments = [s if isinstance(s, Bezier) else Bezier(*s) for s in segments]
        if not self.segments:
            from ._errors import InvalidArgumentError

            raise InvalidArgumentError("a curve needs at least one segment", -2, 1, -1)
        dims = {s.dim for s in self.segments}
        if len(dims) != 1:
            from ._errors import InvalidArgumentError

            raise InvalidArgumentError(f"segments have different dimensions {sorted(dims)}", -2, 1, -1)
        self.closed = bool(closed)
        if params is None:
            params = np.arange(len(self.segments) + 1, dtype=np.float64)
        self.params = np.asarray(params, dtype=np.float64)
        if self.params.shape != (len(self.segments) + 1,) or np.any(np.diff(self.params) <= 0):
            from ._errors import InvalidArgumentError

            raise InvalidArgumentError("params must increase, one more than the segments", -2, 3, -1)
        if not np.all(np.isfinite(self.params)):
            from ._errors import NonFiniteError

            raise NonFiniteError("params must be finite", -3, 3, int(np.flatnonzero(~np.isfinite(self.params))[0]))

    @classmethod
    def _from_kernel(cls, segs, closed, with_params=True):
        # the kernel's (points, weights, a, b) segments of one chain: valid, one
        # dimension, increasing parameters
        c = object.__new__(cls)
        c.segments = [Bezier._from_kernel(p, w) for p, w, _, _ in segs]
        c.closed = bool(closed)
        if with_params:
            c.params = np.array([segs[0][2]] + [b for _, _, _, b in segs], dtype=np.float64)
        else:
            c.params = np.arange(len(segs) + 1, dtype=np.float64)
        return c

    def __getstate__(self):
        return (self.segments, self.closed, self.params)

    def __setstate__(self, state):
        self.segments, self.closed, self.params = state

    def __repr__(self) -> str:
        return (
            f"Curve({len(self.segments)} segments, dim {self.dim}, "
            f"{'closed' if self.closed else 'open'})"
        )

    def __len__(self) -> int:
        return len(self.segments)

    def __eq__(self, other: object) -> bool:
        """Exactly the same chain: segments (points, weights), closedness and
        parameters.  (almost_equals compares within a tolerance.)"""
        if not isinstance(other, Curve):
            return NotImplemented
        return (self.closed == other.closed and len(self.segments) == len(other.segments)
                and np.array_equal(self.params, other.params)
                and all(a == b for a, b in zip(self.segments, other.segments)))

    __hash__ = None  # (mutable, compared by value)

    def almost_equals(self, other: object, tol: float = 1e-9) -> bool:
        """The same chain up to tol: as many segments of the same degrees,
        the same closedness, control points within tol (max norm) and
        weights within tol relative to their size.  Parameters are not
        compared (two parametrisations of one geometry are equal)."""
        if not isinstance(other, Curve) or self.closed != other.closed or len(self) != len(other):
            return False
        for a, b in zip(self.segments, other.segments):
            if a.points.shape != b.points.shape or (a.weights is None) != (b.weights is None):
                return False
            if np.max(np.abs(a.points - b.points)) > tol:
                return False
            if a.weights is not None and np.max(np.abs(a.weights - b.weights)) > tol * np.max(np.abs(a.weights)):
                return False
        return True

    def reversed(self) -> "Curve":
        """The same curve traversed the other way, over the same parameter
        range (t -> lo + hi - t)."""
        segs = [s.reversed() for s in reversed(self.segments)]
        lo, hi = self.domain
        return Curve(segs, self.closed, (lo + hi) - self.params[::-1])

    @property
    def area(self) -> float:
        """The signed area a closed planar curve bounds: > 0 counter-clockwise
        (y up), < 0 clockwise; a figure eight gives the sum of its lobes'
        signed areas.  Exact for integral segments."""
        return float(_kerf.curve_area(*self._abi()))

    @property
    def orientation(self) -> int:
        """1 for a counter-clockwise closed curve (y up), -1 clockwise, 0 when
        it bounds no area."""
        a = self.area
        return 1 if a > 0 else (-1 if a < 0 else 0)

    def transform(self, matrix: ArrayLike) -> "Curve":
        """The curve mapped by an affine map: a dim x dim matrix, dim x (dim+1)
        (translation in the last column) or homogeneous (dim+1) x (dim+1).
        Affine maps move control points and keep weights, so the result is
        exact."""
        A, b = ops.affine_matrix(matrix, self.dim)
        segs = [Bezier(s.points @ A.T + b, s.weights) for s in self.segments]
        return Curve(segs, self.closed, self.params.copy())

    def translate(self, dx: float = 0.0, dy: float = 0.0) -> "Curve":
        """The curve moved by (dx, dy) (planar)."""
        return self.transform(np.array([[1.0, 0.0, float(dx)], [0.0, 1.0, float(dy)]]))

    def scale(self, sx: float, sy: Optional[float] = None, origin: Sequence[float] = (0.0, 0.0)) -> "Curve":
        """The curve scaled by sx (and sy, default sx) about origin (planar).
        A negative factor mirrors it (and reverses its orientation)."""
        sy = sx if sy is None else sy
        o = np.asarray(origin, dtype=np.float64)
        A = np.diag([float(sx), float(sy)])
        return self.transform(np.c_[A, o - A @ o])

    def rotate(self, angle: float, origin: Sequence[float] = (0.0, 0.0), use_radians: bool = False) -> "Curve":
        """The curve rotated counter-clockwise by angle (degrees, as shapely's
        affinity.rotate, unless use_radians) about origin (planar)."""
        A, b = ops.rotation(float(angle), origin, use_radians)
        return self.transform(np.c_[A, b])

    def to_polyline(self, tol: Length = 1e-3) -> F64:
        """Points (shape (m, dim)) of a polyline within tol of the curve, by
        adaptive halving of each segment until its control points lie within
        tol of its chord; a closed curve's last point repeats its first."""
        tol = length(tol, "tol")
        if not tol > 0:
            from ._errors import InvalidArgumentError

            raise InvalidArgumentError(f"to_polyline: tol must be > 0, got {tol!r}", -2, 1, -1)
        out = [self.segments[0].points[0]]
        for s in self.segments:
            ops.flatten_segment(s.points, s.weights, tol, out)
        return np.array(out)

    def _repr_svg_(self) -> str:
        # Jupyter draws a Curve as this picture (y up)
        lo, hi = self.bbox()
        size = float(np.max(hi[:2] - lo[:2])) or 1.0
        return ops.svg_picture([self.to_polyline(size * 1e-3)[:, :2]], [self.closed])

    def __iter__(self) -> Iterator[Bezier]:
        return iter(self.segments)

    @property
    def dim(self) -> int:
        return self.segments[0].dim

    @property
    def domain(self) -> Tuple[float, float]:
        return float(self.params[0]), float(self.params[-1])

    @property
    def rational(self) -> bool:
        return any(s.rational for s in self.segments)

    @classmethod
    def from_bspline(cls, spline: BSpline) -> "Curve":
        return spline.to_curve()

    def to_bspline(self, tol: float = 1e-9) -> BSpline:
        """One clamped B-spline (degree = largest segment degree); joints
        farther apart than tol raise DegenerateError."""
        p, pts, w, knots = _kerf.beziers_to_bspline(
            [(s.points, s.weights) for s in self.segments], self.closed, float(tol)
        )
        # the kernel's knots are 0..count; map them onto this chain's params
        knots = np.interp(knots, np.arange(len(self.params)), self.params)
        return BSpline(p, knots, pts, w)

    def continuity(self, joint: int, tol: float = 1e-9, angle_tol: float = 1e-9) -> Any:
        """Continuity at joint i (between segments i and i+1): -1 gap, 0 G0,
        1 G1 (tangent angle <= angle_tol), 2 G2 (curvatures agree too)."""
        return _kerf.curve_continuity(*self._abi(), _count(joint, "joint", 0, SIZE), float(tol), float(angle_tol))

    def to_nurbs(self, tol: float = 1e-9, angle_tol: float = 1e-9) -> "BSpline":
        """One clamped NURBS whose knot multiplicities match the continuity:
        p - 1 at G1 joints (reparametrised to C1), p at corners.  The shape
        is kept, the parametrisation is not."""
        p, pts, w, knots = _kerf.curve_to_nurbs(*self._abi(), float(tol), float(angle_tol))
        return BSpline(p, knots, pts, w)

    def locate(self, t: float) -> Tuple[int, float]:
        """(segment index, local parameter in [0, 1]) of chain parameter t."""
        lo, hi = self.domain
        if not (lo <= t <= hi):
            from ._errors import DomainError

            raise DomainError(f"parameter {t} is outside the domain [{lo}, {hi}]", -10, 2, -1)
        i = int(np.searchsorted(self.params, t, side="right") - 1)
        i = min(max(i, 0), len(self.segments) - 1)
        a, b = self.params[i], self.params[i + 1]
        return i, min(1.0, max(0.0, (t - a) / (b - a)))

    def eval(self, t: Union[float, ArrayLike]) -> F64:
        if np.ndim(t) == 0:
            i, u = self.locate(float(t))
            return self.segments[i].eval(u)
        return np.array([self.eval(float(x)) for x in np.asarray(t, dtype=np.float64)])

    __call__ = eval

    def frame(self, t: float) -> Dict[str, Any]:
        i, u = self.locate(float(t))
        return self.segments[i].frame(u)

    def split(self, t: float) -> Tuple[Optional["Curve"], Optional["Curve"]]:
        """(before, after) chains at chain parameter t."""
        i, u = self.locate(float(t))
        segs, params = self.segments, self.params
        tt = float(t)
        if u <= 0.0:
            left, right = segs[:i], segs[i:]
            lp, rp = params[: i + 1], params[i:]
        elif u >= 1.0:
            left, right = segs[: i + 1], segs[i + 1 :]
            lp, rp = params[: i + 2], params[i + 1 :]
        else:
            a, b = segs[i].split(u)
            left, right = segs[:i] + [a], [b] + segs[i + 1 :]
            lp = np.concatenate([params[: i + 1], [tt]])
            rp = np.concatenate([[tt], params[i + 1 :]])
        out = []
        for s, p in ((left, lp), (right, rp)):
            out.append(Curve(s, False, p) if s else None)
        return tuple(out)

    def length(self, tol: float = 1e-12) -> float:
        return sum(s.length(tol=tol / len(self.segments)) for s in self.segments)

    def bbox(self) -> Tuple[F64, F64]:
        if all(s.points.shape[0] == 2 for s in self.segments):  # lines: the box of their end points
            pts = np.concatenate([s.points for s in self.segments])
            return pts.min(axis=0), pts.max(axis=0)
        boxes = [s.bbox() for s in self.segments]
        return np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)

    def nearest(self, query: ArrayLike) -> Tuple[float, F64, float]:
        """(chain parameter, point, distance) of the globally nearest point."""
        best = None
        for i, s in enumerate(self.segments):
            t, p, d = s.nearest(query)
            if best is None or d < best[2]:
                a, b = self.params[i], self.params[i + 1]
                best = (a + t * (b - a), p, d)
        return best

    def _abi(self):
        return ([(s.points, s.weights) for s in self.segments], self.closed, self.params)

    def curvature_range(self) -> Dict[str, float]:
        """dict: k_min, t_min, k_max, t_max (signed curvature extremes, exact
        from the roots of dk/dt for integral segments) and the critical offset
        distances d_pos = -1/k_min, d_neg = -1/k_max (planar chains)."""
        return _kerf.curve_curvature_range(*self._abi())

    def critical_distances(self) -> Tuple[float, float]:
        """(d_neg, d_pos): the offset has no cusps for d_neg < d < d_pos."""
        r = self.curvature_range()
        return r["d_neg"], r["d_pos"]

    def cusps(self, d: float, kinds: bool = False) -> Any:
        """Chain parameters where the offset at d has cusps (1 + d k = 0);
        with kinds=True also the list of "ordinary" / "extraordinary"."""
        params, k = _kerf.curve_offset_cusps(*self._abi(), float(d))
        return (params, k) if kinds else params

    def self_intersections(self, tol: float = 1e-9) -> List[Tuple[float, float, F64, bool]]:
        """[(s, t, point, tangential)] pairs of chain parameters s < t with C(s) = C(t)."""
        return [(s, t, np.array([x, y]), tg)
                for s, t, x, y, tg in _kerf.curve_self_intersect(*self._abi(), float(tol))]

    def offset_frame(self, d: float, t: float) -> Dict[str, Any]:
        """Frame of the exact offset r + d n at chain parameter t."""
        return _kerf.curve_offset_frame(*self._abi(), float(d), float(t))

    def offset(self, d: Length, tol: Length = 1e-3, method: str = "auto", max_segments: int = 100000,
               samples: int = 24) -> "OffsetResult":
        """Approximate the offset at signed distance d (normal to the right
        of travel) within the absolute tolerance tol (numbers, or lengths
        with a unit: "0.5mm", "0.02in"; kerf.units).  Returns an
        OffsetResult (curve, error, fits, method); a result that missed tol
        (segment limit, or a method that cannot) comes with a
        ToleranceWarning and its achieved error."""
        d, tol = length(d, "d"), length(tol, "tol")
        segs, closed, err, fits = _kerf.curve_offset(
            *self._abi(), d, tol, str(method), _count(max_segments, "max_segments", 0, U32), _count(samples, "samples", 0, U32)
        )
        curve = Curve._from_kernel(segs, closed)
        return OffsetResult(curve, err, fits, method, d, tol)

    def offset_error(self, d: float, offset: "Curve", samples: int = 200) -> float:
        """Independent two-sided error of `offset` (a Curve) against the exact
        offset at d: dense sampling with global nearest points."""
        return _kerf.curve_offset_error(
            *self._abi(), float(d), [(s.points, s.weights) for s in offset.segments], offset.params, _count(samples, "samples", 0, U32)
        )

    @property
    def control_points(self) -> int:
        """Number of control points of the chain, a joint shared by two
        segments (same end point) counted once."""
        # (in one pass over all control points: per joint numpy calls took a
        # second to summarise 20 000 loops)
        P = np.concatenate([s.points for s in self.segments])
        ends = np.cumsum([len(s.points) for s in self.segments])
        last, first = P[ends - 1], P[np.r_[0, ends[:-1]]]
        gaps = np.abs(last[:-1] - first[1:])
        if self.closed and len(self.segments) > 1:
            gaps = np.vstack([gaps, np.abs(last[-1] - first[0])])
        scale = float(np.abs(P).max()) or 1.0
        # a joint: the same point up to rounding (neighbours computed from different segments)
        return int(len(P) - np.count_nonzero(gaps.max(axis=1) <= 1e-12 * scale)) if len(gaps) else len(P)


class OffsetResult:
    """The result of Curve.offset: the approximating chain, the achieved
    (measured) error, the number of fits the driver made and the method."""

    __slots__ = ("curve", "error", "fits", "method", "d", "tol")

    def __init__(self, curve: Curve, error: float, fits: int, method: str, d: float, tol: float) -> None:
        self.curve = curve
        self.error = error
        self.fits = fits
        self.method = method
        self.d = d
        self.tol = tol

    def __getstate__(self):
        return (self.curve, self.error, self.fits, self.method, self.d, self.tol)

    def __setstate__(self, state):
        self.curve, self.error, self.fits, self.method, self.d, self.tol = state

    def __repr__(self) -> str:
        return (f"OffsetResult({len(self.curve)} segments, {self.curve.control_points} control points, "
                f"error {self.error:.3g}, method {self.method})")


def offset(curve: Union[Bezier, BSpline, Curve], d: Length, tol: Length = 1e-3, method: str = "auto",
           **kw: Any) -> OffsetResult:
    """Offset a Curve, BSpline or Bezier at signed distance d within tol
    (absolute, model units).  See Curve.offset."""
    if isinstance(curve, BSpline):
        curve = curve.to_curve()
    elif isinstance(curve, Bezier):
        curve = Curve([curve])
    return curve.offset(d, tol=tol, method=method, **kw)
