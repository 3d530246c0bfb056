"""Conic arcs as rational quadratic Bézier segments, and arcs out of them.

kerf represents circular and elliptical arcs exactly, as rational quadratics
of at most 90 degrees each.  An elliptical arc is the affine image of a
circular one: with centre C and conjugate semi-diameters u, v,

    E(t) = C + u cos t + v sin t,

the arc from t0 over an angle h (|h| <= pi/2) is the rational quadratic with
control points E(t0), C + (u cos m + v sin m) / cos(h/2), E(t0 + h)
(m = t0 + h/2) and weights 1, cos(h/2), 1.  Conversely a rational quadratic
with standard-form middle weight w < 1 is an ellipse arc (``conic_of``), and
a circular one when its two control legs are equal and w is the cosine of
the angle between leg and chord (``circle_of``).

Also the biarc: two circular arcs through two points with given end tangents,
meeting with a common tangent (``biarc``), and ``fit_arcs``, which covers a
curve with lines and arcs within a tolerance (G-code's G1/G2/G3).
"""

from __future__ import annotations

import math

import numpy as np

from .curves import Bezier

__all__ = ["ellipse_arc", "circle_arc", "conic_of", "circle_of", "biarc", "fit_arcs", "Arc", "Line"]


def ellipse_arc(center, u, v, t0, sweep):
    """Bezier segments of E(t) = center + u cos t + v sin t for t from t0
    over sweep (signed radians, |sweep| <= 2 pi), at most 90 degrees each."""
    c = np.asarray(center, dtype=np.float64)
    u = np.asarray(u, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    n = max(1, int(math.ceil(abs(sweep) / (math.pi / 2) - 1e-12)))
    h = sweep / n
    out = []
    for k in range(n):
        a = t0 + k * h
        m = a + h / 2
        p0 = c + u * math.cos(a) + v * math.sin(a)
        p2 = c + u * math.cos(a + h) + v * math.sin(a + h)
        p1 = c + (u * math.cos(m) + v * math.sin(m)) / math.cos(h / 2)
        out.append(Bezier([p0, p1, p2], [1.0, math.cos(h / 2), 1.0]))
    return out


def circle_arc(center, radius, a0, sweep):
    """Bezier segments of the circle about center from angle a0 over sweep
    (signed radians; positive is counter-clockwise)."""
    return ellipse_arc(center, [radius, 0.0], [0.0, radius], a0, sweep)


def _standard(seg):
    """(P0, P1, P2, w) of a rational quadratic in standard form (w0 = w2 = 1)."""
    if seg.degree != 2 or seg.weights is None or seg.dim != 2:
        return None
    w0, w1, w2 = (float(x) for x in seg.weights)
    w = w1 / math.sqrt(w0 * w2)
    p0, p1, p2 = (np.asarray(p, dtype=np.float64) for p in seg.points)
    return p0, p1, p2, w


def conic_of(seg, rel=1e-9):
    """For a rational quadratic that is an ellipse arc (standard weight
    0 < w < 1): (center, u, v, t0, sweep) with seg = E(t) on [t0, t0 + sweep];
    else None."""
    s = _standard(seg)
    if s is None:
        return None
    p0, p1, p2, w = s
    if not (0.0 < w < 1.0 - 1e-15):
        return None
    m = 0.5 * (p0 + p2)
    size = max(np.linalg.norm(p1 - p0), np.linalg.norm(p2 - p1), 1e-300)
    if np.linalg.norm(p1 - m) <= rel * size:
        return None  # a straight segment
    # the unit circle arc from -a to a (cos a = w) mapped by E
    u = (p1 - m) * w / (1.0 - w * w)
    c = m - w * u
    sa = math.sqrt(1.0 - w * w)
    v = (p2 - m) / sa
    a = math.acos(w)
    return c, u, v, -a, 2 * a


def circle_of(seg, rel=1e-9):
    """For a rational quadratic that is a circular arc: (center, radius,
    start angle, signed sweep); else None."""
    k = conic_of(seg, rel)
    if k is None:
        return None
    c, u, v, t0, sweep = k
    ru, rv = np.linalg.norm(u), np.linalg.norm(v)
    if abs(ru - rv) > rel * max(ru, rv) or abs(float(np.dot(u, v))) > rel * ru * rv:
        return None
    cross = u[0] * v[1] - u[1] * v[0]
    p0 = np.asarray(seg.points[0], dtype=np.float64)
    a0 = math.atan2(p0[1] - c[1], p0[0] - c[0])
    return c, 0.5 * (ru + rv), a0, sweep if cross > 0 else -sweep


def ellipse_axes(u, v):
    """Principal semi-axes (rx, ry, rotation in radians) of the ellipse with
    conjugate semi-diameters u, v."""
    M = np.column_stack([u, v])
    U, S, _ = np.linalg.svd(M)
    return float(S[0]), float(S[1]), math.atan2(U[1, 0], U[0, 0])


# ---- lines and arcs for G-code -----------------------------------------------------


class Line:
    """A straight move from p0 to p1."""

    __slots__ = ("p0", "p1")

    def __init__(self, p0, p1):
        self.p0 = np.asarray(p0, dtype=np.float64)
        self.p1 = np.asarray(p1, dtype=np.float64)

    def points(self, n):
        t = np.linspace(0.0, 1.0, n)[:, None]
        return self.p0 * (1 - t) + self.p1 * t

    def distance(self, q):
        d = self.p1 - self.p0
        L2 = float(d @ d)
        t = 0.0 if L2 == 0 else min(1.0, max(0.0, float((q - self.p0) @ d) / L2))
        return float(np.linalg.norm(q - (self.p0 + t * d)))

    def reversed(self):
        return Line(self.p1, self.p0)


class Arc:
    """A circular move from p0 to p1 about center c; ccw: counter-clockwise."""

    __slots__ = ("p0", "p1", "c", "ccw")

    def __init__(self, p0, p1, c, ccw):
        self.p0 = np.asarray(p0, dtype=np.float64)
        self.p1 = np.asarray(p1, dtype=np.float64)
        self.c = np.asarray(c, dtype=np.float64)
        self.ccw = bool(ccw)

    @property
    def radius(self):
        return float(np.linalg.norm(self.p0 - self.c))

    def sweep(self):
        a0 = math.atan2(*(self.p0 - self.c)[::-1])
        a1 = math.atan2(*(self.p1 - self.c)[::-1])
        s = a1 - a0
        if self.ccw and s <= 0:
            s += 2 * math.pi
        if not self.ccw and s >= 0:
            s -= 2 * math.pi
        return a0, s

    def points(self, n):
        a0, s = self.sweep()
        a = a0 + s * np.linspace(0.0, 1.0, n)
        r = self.radius
        return np.column_stack([self.c[0] + r * np.cos(a), self.c[1] + r * np.sin(a)])

    def distance(self, q):
        a0, s = self.sweep()
        a = math.atan2(q[1] - self.c[1], q[0] - self.c[0])
        rel = (a - a0) % (2 * math.pi) if s > 0 else (a0 - a) % (2 * math.pi)
        if rel <= abs(s):
            return abs(float(np.linalg.norm(q - self.c)) - self.radius)
        return min(float(np.linalg.norm(q - self.p0)), float(np.linalg.norm(q - self.p1)))

    def reversed(self):
        return Arc(self.p1, self.p0, self.c, not self.ccw)


def _arc_through(p0, t0, p1):
    """The arc from p0 with unit tangent t0 through p1 (a Line if collinear)."""
    n = np.array([-t0[1], t0[0]])
    ch = p1 - p0
    den = 2.0 * float(n @ ch)
    L2 = float(ch @ ch)
    if abs(den) <= 1e-12 * math.sqrt(L2):
        return Line(p0, p1)
    r = L2 / den  # signed: > 0 centre on the left (counter-clockwise)
    return Arc(p0, p1, p0 + r * n, r > 0)


def biarc(p0, t0, p1, t1):
    """Two arcs (or lines) from p0 (unit tangent t0) to p1 (unit tangent t1),
    tangent at their joint: the equal-length construction, joint at
    (p0 + a t0 + p1 - a t1) / 2."""
    p0, t0, p1, t1 = (np.asarray(x, dtype=np.float64) for x in (p0, t0, p1, t1))
    v = p1 - p0
    t = t0 + t1
    c = 1.0 - float(t0 @ t1)
    vt = float(v @ t)
    vv = float(v @ v)
    if c < 1e-12:
        den = 4.0 * float(v @ t1)
        if abs(den) < 1e-300:
            return [Line(p0, p1)]
        a = vv / den
    else:
        a = (-vt + math.sqrt(vt * vt + 2.0 * c * vv)) / (2.0 * c)
    if not (a > 0) or not math.isfinite(a):
        return [Line(p0, p1)]
    j = 0.5 * (p0 + a * t0 + p1 - a * t1)
    first = _arc_through(p0, t0, j)
    # the second arc, built backwards from p1 with tangent -t1, then reversed
    second = _arc_through(p1, -t1, j).reversed()
    return [first, second]


def _unit(x):
    n = float(np.linalg.norm(x))
    return x / n if n > 0 else x


def _deviation(seg, a, b, prims, samples=16):
    """Largest distance between seg on [a, b] and the primitives, both ways:
    sampled curve points to the primitives, sampled primitive points to the
    curve (kerf's global nearest point on the sub-segment)."""
    sub = seg.subsegment(a, b)
    pts = sub.eval(np.linspace(0.0, 1.0, samples + 1))
    worst = max(min(p.distance(q) for p in prims) for q in pts)
    for p in prims:
        for q in p.points(samples // 2 + 1)[1:-1]:
            worst = max(worst, sub.nearest(q)[2])
    return worst


def _is_line(seg, rel=1e-12):
    p = np.asarray(seg.points, dtype=np.float64)
    d = p[-1] - p[0]
    L = float(np.linalg.norm(d))
    if L == 0:
        return False
    n = np.array([-d[1], d[0]]) / L
    if np.max(np.abs((p - p[0]) @ n)) > rel * L:
        return False
    s = (p - p[0]) @ (d / L)
    return bool(np.all(np.diff(s) >= -rel * L))


def fit_arcs(curve, tol, max_depth=30):
    """Lines and circular arcs covering the chain within tol: straight
    segments as lines, circular ones as exact arcs, every other segment by
    biarcs on pieces halved until the measured deviation (both directions)
    is at most tol.  Returns (primitives, largest measured deviation)."""
    prims = []
    worst = 0.0
    for seg in curve.segments:
        if _is_line(seg):
            prims.append(Line(seg.points[0], seg.points[-1]))
            continue
        k = circle_of(seg)
        if k is not None:
            c, r, a0, s = k
            prims.append(Arc(seg.points[0], seg.points[-1], c, s > 0))
            continue
        stack = [(0.0, 1.0, 0)]
        done = []
        while stack:
            a, b, depth = stack.pop()
            f0, f1 = seg.frame(a), seg.frame(b)
            p0 = np.asarray(seg.eval(a), dtype=np.float64)
            p1 = np.asarray(seg.eval(b), dtype=np.float64)
            bi = biarc(p0, _unit(np.asarray(f0["tangent"])), p1, _unit(np.asarray(f1["tangent"])))
            e = _deviation(seg, a, b, bi)
            if e <= tol or depth >= max_depth:
                done.append((a, bi))
                worst = max(worst, e)
            else:
                m = 0.5 * (a + b)
                stack.append((m, b, depth + 1))
                stack.append((a, m, depth + 1))
        for _, bi in sorted(done, key=lambda x: x[0]):
            prims.extend(bi)
    return prims, worst
