"""Surfaces over the C ABI: Patch (a tensor-product Bézier patch) and Surface
(a B-spline / NURBS surface, or one patch), with their differential geometry
and the exact offset surface.

Conventions (kerf/surface.h): control points ``points[i, j]`` with i along u
and j along v (the rows of the net run along u); the normal is
S_u x S_v / |S_u x S_v|; normal curvatures are positive when the centre of
curvature lies opposite to the normal (k = -II/I), so a sphere with its
outward normal has k = 1/R and its offset by d has 1/(R + d).

JSON (docs/json-format.md)::

    {"surface": {"degree": [p, q], "points": [[[x, y, z], ...], ...],
                 "weights": [[...], ...], "knots": [[u...], [v...]]}}

weights and knots optional; without knots the net is one Bézier patch.
"""

from __future__ import annotations

import os
from typing import Any, Dict, List, Tuple, Union

import numpy as np

from . import _kerf
from ._errors import SIZE, U32
from ._errors import count_arg as _count

__all__ = ["Patch", "Surface", "offset_surface", "export_mesh"]


def _net(points):
    a = np.asarray(points, dtype=np.float64)
    if a.ndim != 3:
        raise ValueError(f"a control net has shape (p+1, q+1, dim), got {a.shape}")
    return np.ascontiguousarray(a)


def _wts(weights, shape):
    if weights is None:
        return None
    w = np.ascontiguousarray(np.asarray(weights, dtype=np.float64))
    if w.shape != shape:
        raise ValueError(f"weights must have shape {shape}, got {w.shape}")
    return w


class Patch:
    """A tensor-product Bézier patch on [0, 1]^2."""

    __slots__ = ("points", "weights")

    def __init__(self, points: Any, weights: Any = None) -> None:
        self.points = _net(points)
        self.weights = _wts(weights, self.points.shape[:2])

    def __getstate__(self):
        return (self.points, self.weights)

    def __setstate__(self, state):
        self.points, self.weights = state

    @property
    def degree(self) -> Tuple[int, int]:
        return (self.points.shape[0] - 1, self.points.shape[1] - 1)

    def __repr__(self):
        return f"Patch(degree {self.degree}, {'rational' if self.weights is not None else 'integral'})"

    def deriv(self, u: float, v: float) -> Any:
        """(6, dim): S, S_u, S_v, S_uu, S_uv, S_vv."""
        return _kerf.patch_deriv(self.points, self.weights, float(u), float(v))

    def eval(self, u: float, v: float) -> Any:
        return self.deriv(u, v)[0]

    def frame(self, u: float, v: float) -> Dict[str, Any]:
        """dict: point, du, dv, normal, E..N, K, H, k_max, k_min, dir_max, dir_min."""
        return _kerf.patch_frame(self.points, self.weights, float(u), float(v))

    def offset_frame(self, d: float, u: float, v: float) -> Dict[str, Any]:
        """The exact offset S + d n at (u, v): its point, normal (13.20) and
        curvatures (13.21-13.24)."""
        return _kerf.patch_offset_frame(self.points, self.weights, float(d), float(u), float(v))

    def curvature_range(self) -> Dict[str, Any]:
        """dict: k_min, k_max over the patch, and the critical offset
        distances d_pos, d_neg (no degenerate point for d_neg < d < d_pos)."""
        return _kerf.patch_curvature_range(self.points, self.weights)

    def split(self, t: float, direction: str = "u") -> Tuple["Patch", "Patch"]:
        (a, wa), (b, wb) = _kerf.patch_split(self.points, self.weights, 0 if direction == "u" else 1, float(t))
        return Patch(a, wa), Patch(b, wb)

    def elevate(self, ru: int = 1, rv: int = 1) -> "Patch":
        p, w = _kerf.patch_elevate(self.points, self.weights, _count(ru, "ru", 0, _kerf.MAX_DEGREE),
                                   _count(rv, "rv", 0, _kerf.MAX_DEGREE))
        return Patch(p, w)

    def ridges(self, d: float, grid: int = 0) -> Any:
        """Ridge polylines of the offset at d (1 + d k = 0): a list of dicts
        {which, closed, uv, points, offset_points}."""
        return _kerf.patch_ridges(self.points, self.weights, float(d), _count(grid, "grid", 0, U32))

    def self_intersections(self, d: float, step: float = 0.0) -> Any:
        """Self-intersection curves of the offset at d (13.25-13.46): a list
        of dicts {closed, isolated, st, uv, points}: the two pre-image
        polylines (s, t) and (u, v) and the curve in space; isolated: a
        point-type self-intersection, a whole pre-image curve (s, t) that
        meets in one point (the paraboloid of revolution), uv repeating st."""
        return _kerf.patch_self_intersect(self.points, self.weights, float(d), float(step))

    def offset_mesh(self, d: float, tol: float, path: Any = None, trim: bool = True, grid: int = 0) -> Any:
        """Triangulation of the exact offset within the chordal tolerance tol,
        the self-intersected (swallowtail) regions cut away unless
        trim=False: dict of vertices, normals, k_max, k_min, uv, triangles,
        error, grid.  grid = n fixes the n x n grid.  With a path (.obj, .ply,
        .off, .stl) also written through OpenMesh (vertex normals; PLY also
        the curvatures), and "written" holds the (vertices, triangles) counts
        in the file (None without a path); a mesh that is not manifold is
        not written (kerf.DegenerateError)."""
        return _kerf.patch_offset_mesh(self.points, self.weights, float(d), float(tol),
                                       "" if path is None else str(path), bool(trim), _count(grid, "grid", 0, U32))

    def offset_approx(self, d: float, tol: float, method: str = "lsq", max_level: int = 6, samples: int = 8) -> Any:
        """(Surface, error): a B-spline surface within tol of the offset at d
        (method "lsq": least-squares bicubics; "net": Patrikalakis-Prakash
        control-net offset), error measured both ways.  A ToleranceWarning
        when max_level is reached."""
        deg, pts, w, ku, kv, err, _ = _kerf.patch_offset_approx(self.points, self.weights, float(d), float(tol),
                                                                str(method), _count(max_level, "max_level", 0, U32),
                                                                _count(samples, "samples", 0, U32))
        return Surface(pts, w, degree=deg, knots=[ku, kv]), float(err)


class Surface:
    """A B-spline / NURBS surface (degree (p, q), control net (count_u,
    count_v, dim), knots per direction), or a single Bézier patch when no
    knots are given.  Pickles; converts to patches."""

    __slots__ = ("degree", "points", "weights", "knots_u", "knots_v", "_patches")

    def __init__(self, points: Any, weights: Any = None, degree: Any = None, knots: Any = None) -> None:
        self.points = _net(points)
        self.weights = _wts(weights, self.points.shape[:2])
        cu, cv = self.points.shape[:2]
        if knots is None:
            self.degree = (cu - 1, cv - 1) if degree is None else tuple(_count(x, "degree", 0, SIZE) for x in degree)
            if self.degree != (cu - 1, cv - 1):
                raise ValueError(f"without knots the net is one patch of degree {(cu - 1, cv - 1)}, "
                                 f"not {self.degree}")
            p, q = self.degree
            self.knots_u = np.array([0.0] * (p + 1) + [1.0] * (p + 1))
            self.knots_v = np.array([0.0] * (q + 1) + [1.0] * (q + 1))
        else:
            if degree is None or len(knots) != 2:
                raise ValueError("a B-spline surface needs degree [p, q] and knots [[u...], [v...]]")
            self.degree = tuple(_count(x, "degree", 0, SIZE) for x in degree)
            self.knots_u = np.ascontiguousarray(np.asarray(knots[0], dtype=np.float64))
            self.knots_v = np.ascontiguousarray(np.asarray(knots[1], dtype=np.float64))
        self._patches = None

    def __getstate__(self):
        return (self.degree, self.points, self.weights, self.knots_u, self.knots_v)

    def __setstate__(self, state):
        self.degree, self.points, self.weights, self.knots_u, self.knots_v = state
        self._patches = None

    def __repr__(self):
        return (f"Surface(degree {self.degree}, net {self.points.shape[0]} x {self.points.shape[1]}, "
                f"{'rational' if self.weights is not None else 'integral'})")

    @property
    def domain(self) -> Any:
        p, q = self.degree
        cu, cv = self.points.shape[:2]
        return (float(self.knots_u[p]), float(self.knots_u[cu])), (float(self.knots_v[q]), float(self.knots_v[cv]))

    def patches(self) -> List[Tuple["Patch", Tuple[float, float], Tuple[float, float]]]:
        """[(Patch, (u0, u1), (v0, v1)), ...] over the non-empty spans."""
        if self._patches is None:
            pts, w, su, sv = _kerf.bsurface_to_patches(self.degree[0], self.degree[1], self.points, self.weights,
                                                       self.knots_u, self.knots_v)
            out = []
            for a in range(pts.shape[0]):
                for b in range(pts.shape[1]):
                    out.append((Patch(pts[a, b], None if w is None else w[a, b]),
                                (float(su[a]), float(su[a + 1])), (float(sv[b]), float(sv[b + 1]))))
            self._patches = out
        return self._patches

    def locate(self, u: float, v: float) -> Any:
        """(patch, local u, local v) holding the surface parameters (u, v)."""
        (u0, u1), (v0, v1) = self.domain
        if not (u0 <= u <= u1 and v0 <= v <= v1):
            from ._errors import DomainError

            raise DomainError(f"({u}, {v}) is outside the domain [{u0}, {u1}] x [{v0}, {v1}]", -10, 2, -1)
        for patch, (a, b), (c, d) in self.patches():
            if a <= u <= b and c <= v <= d:
                return patch, (u - a) / (b - a), (v - c) / (d - c)
        raise AssertionError("unreachable: the spans cover the domain")

    def eval(self, u: float, v: float) -> Any:
        p, s, t = self.locate(u, v)
        return p.eval(s, t)

    def frame(self, u: float, v: float) -> Dict[str, Any]:
        """Frame at surface parameters (u, v); du, dv are with respect to the
        patch's local parameters."""
        p, s, t = self.locate(u, v)
        return p.frame(s, t)

    def offset_frame(self, d: float, u: float, v: float) -> Dict[str, Any]:
        p, s, t = self.locate(u, v)
        return p.offset_frame(d, s, t)

    def curvature_range(self) -> Dict[str, Any]:
        """Curvature extremes and critical offset distances over all patches."""
        rs = [p.curvature_range() for p, _, _ in self.patches()]
        kmin = min(r["k_min"] for r in rs)
        kmax = max(r["k_max"] for r in rs)
        return {"k_min": kmin, "k_max": kmax, "d_pos": -1.0 / kmin if kmin < 0 else float("inf"),
                "d_neg": -1.0 / kmax if kmax > 0 else float("-inf")}

    def ridges(self, d: float, grid: int = 0) -> Any:
        """Ridge polylines per patch (uv mapped to surface parameters)."""
        out = []
        for p, (a, b), (c, e) in self.patches():
            for r in p.ridges(d, grid):
                r["uv"] = np.column_stack([a + (b - a) * r["uv"][:, 0], c + (e - c) * r["uv"][:, 1]])
                out.append(r)
        return out

    def offset_approx(self, d: float, tol: float, max_level: int = 6, samples: int = 8) -> Any:
        """(Surface, error): one least-squares bicubic B-spline on this
        surface's domain within tol of its offset at d (all spans at once;
        the control-net method is Patch.offset_approx)."""
        pts, ku, kv, err = _kerf.bsurface_offset_approx(self.degree[0], self.degree[1], self.points, self.weights,
                                                         self.knots_u, self.knots_v, float(d), float(tol),
                                                         _count(max_level, "max_level", 0, U32),
                                                         _count(samples, "samples", 0, U32))
        return Surface(pts, None, degree=(3, 3), knots=[ku, kv]), float(err)

    def offset_mesh(self, d: float, tol: float, path: Any = None, trim: bool = True, grid: int = 0) -> Any:
        """The offset of every patch meshed on one common grid (grid, or the
        finest any patch needs for tol), with the vertices the patches share
        welded (equal positions to 1e-9 of the surface's size), so the mesh
        of a closed surface is watertight; with trim, cut against the whole
        surface (a swallowtail where two patches' offsets cross is cut away
        too) and zipped along the creases.  Same dict as Patch.offset_mesh
        (uv in the surface's parameters); with a path, also written through
        OpenMesh ("written": the counts in the file)."""
        return _kerf.bsurface_offset_mesh(self.degree[0], self.degree[1], self.points, self.weights, self.knots_u,
                                          self.knots_v, float(d), float(tol), "" if path is None else os.fspath(path),
                                          bool(trim), _count(grid, "grid", 0, U32))

    def to_json(self) -> Dict[str, Any]:
        d = {"degree": list(self.degree), "points": self.points.tolist()}
        if self.weights is not None:
            d["weights"] = self.weights.tolist()
        p, q = self.degree
        bezier = (np.array_equal(self.knots_u, [0.0] * (p + 1) + [1.0] * (p + 1)) and
                  np.array_equal(self.knots_v, [0.0] * (q + 1) + [1.0] * (q + 1)) and
                  self.points.shape[:2] == (p + 1, q + 1))
        if not bezier:
            d["knots"] = [self.knots_u.tolist(), self.knots_v.tolist()]
        return {"surface": d}

    @classmethod
    def from_json(cls, obj: Any, where: str = "surface") -> "Surface":
        from ._errors import FormatError

        if not isinstance(obj, dict) or "points" not in obj:
            raise FormatError(f"{where}: a surface is an object with 'points'")
        try:
            pts = np.asarray(obj["points"], dtype=np.float64)
        except (TypeError, ValueError):
            raise FormatError(f"{where}.points: expected [[[x, y, z], ...], ...] (rows along u)") from None
        if pts.ndim != 3 or pts.shape[0] < 2 or pts.shape[1] < 2 or pts.shape[2] != 3:
            raise FormatError(f"{where}.points: expected rows of [x, y, z] points, at least 2 x 2, "
                              f"got shape {pts.shape}")
        if not np.all(np.isfinite(pts)):
            raise FormatError(f"{where}.points: contains a non-finite number")
        try:
            return cls(pts, obj.get("weights"), obj.get("degree"), obj.get("knots"))
        except ValueError as e:
            raise FormatError(f"{where}: {e}") from None



def _single_patch(surface):
    if isinstance(surface, Patch):
        return surface
    ps = surface.patches()
    if len(ps) != 1:
        raise ValueError(f"{len(ps)} patches: kerf offsets and meshes one patch at a time so far "
                         "(take surface.patches())")
    return ps[0][0]


def offset_surface(surface: Union["Patch", "Surface"], d: float, tol: float, method: str = "lsq",
                   max_level: int = 6) -> Tuple[Any, float]:
    """(Surface, error): the offset as a B-spline surface within tol: a Patch
    by either method (Patch.offset_approx), a Surface by least squares over
    all its spans (Surface.offset_approx; the net method needs one patch)."""
    if isinstance(surface, Surface) and (method == "lsq" or len(surface.patches()) > 1):
        if method != "lsq":
            raise ValueError("the control-net method takes one patch (surface.patches())")
        return surface.offset_approx(d, tol, max_level=max_level)
    return _single_patch(surface).offset_approx(d, tol, method=method, max_level=max_level)


def export_mesh(surface: Union["Patch", "Surface"], d: float, tol: float, path: Union[str, "os.PathLike[str]"],
                trim: bool = True) -> Dict[str, Any]:
    """Triangulate the offset within the chordal tolerance tol (every patch
    of a Surface, welded: watertight where the offset is closed) and write it
    through OpenMesh (.obj, .ply, .off, .stl); returns the mesh dict, with
    "written": the (vertices, triangles) counts in the file.  A mesh that is
    not manifold (an edge of more than two triangles, a vertex where
    OpenMesh cannot link the faces) is not written: kerf.DegenerateError
    names the first triangle at fault, and no file is left behind."""
    if isinstance(surface, Patch):
        return surface.offset_mesh(d, tol, path, trim=trim)
    m = surface.offset_mesh(d, tol, trim=trim)
    m["written"] = _kerf.mesh_write(m["vertices"], m["normals"], m["k_max"], m["k_min"], m["triangles"], str(path))
    return m
