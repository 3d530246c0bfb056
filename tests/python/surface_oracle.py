"""An independent measure of how far an approximation lies from an exact offset.

numpy evaluates the progenitor and the approximation from their Bernstein
bases (rational by the quotient rule), vectorised over all sample points, and
measures both ways on a dense grid of parameters (u, v):

- from every approximation point A(u, v), its distance to the exact offset
  sheet O = S + d n near (u, v): damped Gauss-Newton on O from (u, v) and
  from the nearest of a grid of O's points within 0.15 of (u, v);
- from every exact offset point O(u, v), its distance to the approximation
  likewise.

Every distance is that to a point actually on the other surface, and the
smaller of it and the parametric distance |A(u, v) - O(u, v)|, so each sample
is an upper bound of the true distance there; the grid is several times
denser than kerf's own samples.  Past a critical distance the exact offset
sheet is the whole (untrimmed) S + d n, swallowtails included: the distance
to it near corresponding parameters is what an approximation of that sheet
must keep small.
"""

import math

import numpy as np


def bernstein(n, t, deriv):
    """Degree-n Bernstein basis (deriv = 0), or its first or second
    derivative, at the parameters t: shape (len(t), n + 1)."""
    t = np.asarray(t, dtype=float)[:, None]

    def at(m, offset):
        out = np.zeros((t.shape[0], n + 1))
        if m < 0:
            return out
        j = np.arange(m + 1)[None, :]
        c = np.array([math.comb(m, k) for k in range(m + 1)], dtype=float)[None, :]
        out[:, offset : offset + m + 1] = c * t**j * (1 - t) ** (m - j)
        return out

    if deriv == 0:
        return at(n, 0)
    if deriv == 1:
        return n * (at(n - 1, 1) - at(n - 1, 0))
    return n * (n - 1) * (at(n - 2, 2) - 2 * at(n - 2, 1) + at(n - 2, 0))


class Patches:
    """A surface given by its Bézier patches on a grid of parameter spans."""

    def __init__(self, surface):
        rows = surface.patches()
        us = sorted({r[1] for r in rows})
        vs = sorted({r[2] for r in rows})
        self.bu = np.array([a for a, _ in us] + [us[-1][1]])
        self.bv = np.array([a for a, _ in vs] + [vs[-1][1]])
        first = rows[0][0]
        m, n = first.points.shape[0] - 1, first.points.shape[1] - 1
        self.m, self.n = m, n
        self.H = np.zeros((len(us), len(vs), m + 1, n + 1, 4))
        for patch, su, sv in rows:
            a, b = us.index(su), vs.index(sv)
            w = np.ones((m + 1, n + 1)) if patch.weights is None else np.asarray(patch.weights)
            self.H[a, b, ..., :3] = np.asarray(patch.points) * w[..., None]
            self.H[a, b, ..., 3] = w

    @property
    def domain(self):
        return (self.bu[0], self.bu[-1]), (self.bv[0], self.bv[-1])

    def d2(self, u, v):
        """S, S_u, S_v, S_uu, S_uv, S_vv at the parameters (arrays)."""
        u = np.clip(np.asarray(u, float), self.bu[0], self.bu[-1])
        v = np.clip(np.asarray(v, float), self.bv[0], self.bv[-1])
        iu = np.clip(np.searchsorted(self.bu, u, side="right") - 1, 0, len(self.bu) - 2)
        iv = np.clip(np.searchsorted(self.bv, v, side="right") - 1, 0, len(self.bv) - 2)
        hu = self.bu[iu + 1] - self.bu[iu]
        hv = self.bv[iv + 1] - self.bv[iv]
        s, t = (u - self.bu[iu]) / hu, (v - self.bv[iv]) / hv
        H = self.H[iu, iv]  # (N, m+1, n+1, 4)
        Bu = [bernstein(self.m, s, k) for k in range(3)]
        Bv = [bernstein(self.n, t, k) for k in range(3)]

        def h(a, b):
            return np.einsum("ni,nj,nijc->nc", Bu[a], Bv[b], H) / (hu[:, None] ** a * hv[:, None] ** b)

        X, Xu, Xv, Xuu, Xuv, Xvv = h(0, 0), h(1, 0), h(0, 1), h(2, 0), h(1, 1), h(0, 2)
        w = X[:, 3:]
        S = X[:, :3] / w
        Su = (Xu[:, :3] - S * Xu[:, 3:]) / w
        Sv = (Xv[:, :3] - S * Xv[:, 3:]) / w
        Suu = (Xuu[:, :3] - 2 * Su * Xu[:, 3:] - S * Xuu[:, 3:]) / w
        Suv = (Xuv[:, :3] - Su * Xv[:, 3:] - Sv * Xu[:, 3:] - S * Xuv[:, 3:]) / w
        Svv = (Xvv[:, :3] - 2 * Sv * Xv[:, 3:] - S * Xvv[:, 3:]) / w
        return S, Su, Sv, Suu, Suv, Svv


def offset_d1(prog, d, u, v):
    """O = S + d n and its first derivatives O_u, O_v."""
    S, Su, Sv, Suu, Suv, Svv = prog.d2(u, v)
    W = np.cross(Su, Sv)
    lw = np.linalg.norm(W, axis=1, keepdims=True)
    n = W / lw

    def dn(Wd):
        return (Wd - n * (n * Wd).sum(1, keepdims=True)) / lw

    nu = dn(np.cross(Suu, Sv) + np.cross(Su, Suv))
    nv = dn(np.cross(Suv, Sv) + np.cross(Su, Svv))
    return S + d * n, Su + d * nu, Sv + d * nv


def approx_d1(approx, u, v):
    S, Su, Sv, _, _, _ = approx.d2(u, v)
    return S, Su, Sv


def descend(fn, q, u, v, dom, iters=40):
    """Smallest distance from the points q to the surface fn seen along a
    damped Gauss-Newton descent from (u, v).  Each iteration tries the full
    step, then (where it fails, as at a border the step points out of) the
    steps along u alone and along v alone, each halved up to 12 times until
    it lowers the distance, so the path only goes down; a point none of the
    three lowers is done."""
    (u0, u1), (v0, v1) = dom
    u, v = u.copy(), v.copy()
    X, Xu, Xv = fn(u, v)
    best = np.linalg.norm(X - q, axis=1)
    lim = 0.25 * (u1 - u0)
    act = np.arange(len(q))
    for _ in range(iters):
        if len(act) == 0:
            break
        r = X[act] - q[act]
        xu, xv = Xu[act], Xv[act]
        a, b, c = (xu * xu).sum(1), (xu * xv).sum(1), (xv * xv).sum(1)
        g0, g1 = (xu * r).sum(1), (xv * r).sum(1)
        det = a * c - b * b
        ok = det > 1e-300
        steps = [(np.where(ok, -(c * g0 - b * g1) / np.where(ok, det, 1), 0.0),
                  np.where(ok, -(a * g1 - b * g0) / np.where(ok, det, 1), 0.0)),
                 (np.where(a > 0, -g0 / np.where(a > 0, a, 1), 0.0), np.zeros(len(act))),
                 (np.zeros(len(act)), np.where(c > 0, -g1 / np.where(c > 0, c, 1), 0.0))]
        moved = np.zeros(len(act), dtype=bool)
        for du, dv in steps:
            du, dv = np.clip(du, -lim, lim), np.clip(dv, -lim, lim)
            tried = moved | ((np.abs(du) < 1e-13) & (np.abs(dv) < 1e-13))
            for _ in range(12):
                idx = np.nonzero(~tried)[0]
                if len(idx) == 0:
                    break
                k = act[idx]
                nu, nv = np.clip(u[k] + du[idx], u0, u1), np.clip(v[k] + dv[idx], v0, v1)
                Y, Yu, Yv = fn(nu, nv)
                e = np.linalg.norm(Y - q[k], axis=1)
                take = e < best[k] * (1 - 1e-15)
                t = k[take]
                u[t], v[t], best[t] = nu[take], nv[take], e[take]
                X[t], Xu[t], Xv[t] = Y[take], Yu[take], Yv[take]
                moved[idx[take]] = True
                tried[idx[take]] = True
                du[idx], dv[idx] = 0.5 * du[idx], 0.5 * dv[idx]
                tried |= (np.abs(du) < 1e-13) & (np.abs(dv) < 1e-13)
        act = act[moved]
    return best


def nearest(fn, q, u, v, dom, window=0.15, seeds=33):
    """Distance from the points q to the surface fn near the parameters
    (u, v): the nearest of a seeds x seeds grid of it within a parameter
    window of (u, v) and (u, v) itself each start a descent; the smaller."""
    (u0, u1), (v0, v1) = dom
    a, b = np.meshgrid(np.linspace(u0, u1, seeds), np.linspace(v0, v1, seeds), indexing="ij")
    a, b = a.ravel(), b.ravel()
    P, _, _ = fn(a, b)
    su, sv = np.empty(len(q)), np.empty(len(q))
    for k in range(0, len(q), 2048):
        sl = slice(k, k + 2048)
        dist = np.linalg.norm(q[sl, None, :] - P[None, :, :], axis=2)
        far = (np.abs(a[None, :] - u[sl, None]) > window * (u1 - u0)) | (np.abs(b[None, :] - v[sl, None]) > window * (v1 - v0))
        dist[far] = np.inf
        best = dist.argmin(axis=1)
        su[sl], sv[sl] = a[best], b[best]
    return np.minimum(descend(fn, q, u, v, dom), descend(fn, q, su, sv, dom))


def measured_error(progenitor, d, approximation, grid=161):
    """The larger of the two directions' maxima on a grid x grid sample of
    the common domain (the progenitor's; the approximation is on [0, 1]^2
    for one patch or on the surface's domain)."""
    prog, appr = Patches(progenitor), Patches(approximation)
    (pu0, pu1), (pv0, pv1) = prog.domain
    (au0, au1), (av0, av1) = appr.domain
    s, t = np.meshgrid(np.linspace(0, 1, grid), np.linspace(0, 1, grid), indexing="ij")
    s, t = s.ravel(), t.ravel()
    pu, pv = pu0 + s * (pu1 - pu0), pv0 + t * (pv1 - pv0)
    au, av = au0 + s * (au1 - au0), av0 + t * (av1 - av0)
    O, _, _ = offset_d1(prog, d, pu, pv)
    A, _, _ = approx_d1(appr, au, av)
    para = np.linalg.norm(A - O, axis=1)
    to_offset = nearest(lambda a, b: offset_d1(prog, d, a, b), A, pu, pv, prog.domain)
    to_approx = nearest(lambda a, b: approx_d1(appr, a, b), O, au, av, appr.domain)
    return float(max(np.minimum(to_offset, para).max(), np.minimum(to_approx, para).max()))
