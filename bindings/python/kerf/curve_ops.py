"""Plain geometry on the control points of Bézier chains, for kerf.Curve:
affine maps, flattening to a polyline, and an SVG picture.

Everything here works on (points, weights) pairs -- points of shape
(count, dim), weights of shape (count,) or None -- and imports nothing of
kerf's classes, so curves.py can use it without a cycle.
"""

from __future__ import annotations

import math

import numpy as np

# Flattening depth: 2^30 pieces of a segment at most (a tolerance 1e-9 of a
# 1 m curve needs about 2^15)
_FLAT_DEPTH = 30


def affine_matrix(matrix, dim):
    """(A, b) of x -> A x + b from a dim x dim matrix, a dim x (dim + 1) one
    (b its last column), or a homogeneous (dim + 1) x (dim + 1) one whose
    last row is (0, ..., 0, 1).  A ValueError when it is none of these."""
    from ._errors import InvalidArgumentError

    M = np.asarray(matrix, dtype=np.float64)
    if M.shape == (dim, dim):
        return M, np.zeros(dim)
    if M.shape == (dim, dim + 1):
        return M[:, :dim], M[:, dim]
    if M.shape == (dim + 1, dim + 1):
        if not np.array_equal(M[dim], np.r_[np.zeros(dim), 1.0]):
            raise InvalidArgumentError("transform: a projective matrix (last row not 0 ... 0 1) is not affine; "
                                       "kerf maps curves by affine maps", -2, 1, -1)
        return M[:dim, :dim], M[:dim, dim]
    raise InvalidArgumentError(f"transform: a {dim}-D curve takes a {dim}x{dim}, {dim}x{dim + 1} or "
                               f"{dim + 1}x{dim + 1} matrix, got shape {M.shape}", -2, 1, -1)


def _split_half(P, w):
    """Both halves at t = 1/2 of a segment in homogeneous form."""
    H = P * w[:, None] if w is not None else P
    ww = w.copy() if w is not None else None
    left, right = [H[0]], [H[-1]]
    lw, rw = ([ww[0]], [ww[-1]]) if ww is not None else (None, None)
    while len(H) > 1:
        H = 0.5 * (H[:-1] + H[1:])
        left.append(H[0])
        right.append(H[-1])
        if ww is not None:
            ww = 0.5 * (ww[:-1] + ww[1:])
            lw.append(ww[0])
            rw.append(ww[-1])
    L, R = np.array(left), np.array(right[::-1])
    if w is None:
        return (L, None), (R, None)
    lw, rw = np.array(lw), np.array(rw[::-1])
    return (L / lw[:, None], lw), (R / rw[:, None], rw)


def _flat_enough(P, tol):
    """Whether every control point lies within tol of the chord (the segment
    lies in their hull: positive weights), so the chord is within tol."""
    a, b = P[0], P[-1]
    ab = b - a
    L2 = float(ab @ ab)
    if L2 == 0.0:
        return float(np.max(np.linalg.norm(P - a, axis=1))) <= tol
    t = np.clip((P - a) @ ab / L2, 0.0, 1.0)
    return float(np.max(np.linalg.norm(P - (a + t[:, None] * ab), axis=1))) <= tol


def flatten_segment(points, weights, tol, out):
    """Append the points after the first of a polyline within tol of the
    segment (adaptive halving) to out."""
    stack = [(np.asarray(points, dtype=np.float64), None if weights is None else np.asarray(weights, dtype=np.float64), 0)]
    while stack:
        P, w, depth = stack.pop()
        if len(P) <= 2 or depth >= _FLAT_DEPTH or _flat_enough(P, tol):
            out.append(P[-1])
            continue
        left, right = _split_half(P, w)
        stack.append((right[0], right[1], depth + 1))
        stack.append((left[0], left[1], depth + 1))


def svg_picture(polylines, closed, size_px=240):
    """An SVG document drawing the polylines (y up), scaled to size_px, with
    a stroke a fixed share of the picture whatever the drawing's size."""
    pts = np.concatenate(polylines)[:, :2]
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = float(max(hi[0] - lo[0], hi[1] - lo[1])) or 1.0
    pad = 0.05 * span
    x0, y0, w, h = lo[0] - pad, -(hi[1] + pad), hi[0] - lo[0] + 2 * pad, hi[1] - lo[1] + 2 * pad
    paths = []
    for P, c in zip(polylines, closed):
        d = "M " + " L ".join(f"{x:.6g} {-y:.6g}" for x, y in P[:, :2]) + (" Z" if c else "")
        paths.append(f'<path d="{d}"/>')
    scale = size_px / max(w, h)
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{w * scale:.0f}" height="{h * scale:.0f}" '
            f'viewBox="{x0:.6g} {y0:.6g} {w:.6g} {h:.6g}"><g fill="none" stroke="#1f5fa8" '
            f'stroke-width="{1.5 / scale:.4g}" stroke-linejoin="round">' + "".join(paths) + "</g></svg>")


def rotation(angle, origin, use_radians):
    """(A, b) of the rotation by angle (degrees unless use_radians) about origin."""
    a = angle if use_radians else math.radians(angle)
    c, s = math.cos(a), math.sin(a)
    A = np.array([[c, -s], [s, c]])
    o = np.asarray(origin, dtype=np.float64)
    return A, o - A @ o
