"""curvature_range contains the true range of the principal curvatures.

The oracle is an independent dense measurement: numpy evaluates each Bézier
patch's first and second derivatives from its Bernstein basis, and the
principal curvatures are the eigenvalues of -I^-1 II by numpy's eigvals, on a
121 x 121 grid per patch.  kerf's bounds must never be narrower than that
sampled range, and must stay close to it (the grid sees the true extremes to
about its spacing squared).
"""

import math

import numpy as np
import pytest

import kerf
from surface_oracle import bernstein

GRID = 121


def sampled_range(points):
    """Dense (min k_min, max k_max) of the polynomial patch with control net
    points (m + 1, n + 1, 3)."""
    P = np.asarray(points, dtype=float)
    m, n = P.shape[0] - 1, P.shape[1] - 1
    t = np.linspace(0.0, 1.0, GRID)
    Bu = [bernstein(m, t, k) for k in range(3)]
    Bv = [bernstein(n, t, k) for k in range(3)]

    def d(a, b):
        return np.einsum("ui,vj,ijc->uvc", Bu[a], Bv[b], P)

    Su, Sv, Suu, Suv, Svv = d(1, 0), d(0, 1), d(2, 0), d(1, 1), d(0, 2)
    nrm = np.cross(Su, Sv)
    nrm /= np.linalg.norm(nrm, axis=2, keepdims=True)
    E, F, G = (Su * Su).sum(2), (Su * Sv).sum(2), (Sv * Sv).sum(2)
    L, M, N = (Suu * nrm).sum(2), (Suv * nrm).sum(2), (Svv * nrm).sum(2)
    I = np.stack([np.stack([E, F], -1), np.stack([F, G], -1)], -2)
    II = np.stack([np.stack([L, M], -1), np.stack([M, N], -1)], -2)
    k = np.linalg.eigvals(-np.linalg.solve(I, II)).real
    return float(k.min()), float(k.max())


def random_surface(rng, nu, nv, amp):
    """A bicubic B-spline surface on a regular (nu x nv) grid of control points
    with random heights: (nu - 3) x (nv - 3) patches, a wave for amp ~ 0.3."""
    x, y = np.meshgrid(np.arange(nu, dtype=float), np.arange(nv, dtype=float), indexing="ij")
    pts = np.stack([x + rng.uniform(-0.2, 0.2, x.shape), y + rng.uniform(-0.2, 0.2, y.shape),
                    amp * rng.normal(size=x.shape)], axis=-1)
    ku = [0.0] * 4 + list(range(1, nu - 3)) + [float(nu - 3)] * 4
    kv = [0.0] * 4 + list(range(1, nv - 3)) + [float(nv - 3)] * 4
    return kerf.Surface(pts, degree=(3, 3), knots=(ku, kv))


def check_contains(surface):
    r = surface.curvature_range()
    lo, hi = math.inf, -math.inf
    for patch, _, _ in surface.patches():
        a, b = sampled_range(patch.points)
        lo, hi = min(lo, a), max(hi, b)
    scale = max(abs(lo), abs(hi))
    assert r["k_min"] <= lo, (r["k_min"], lo)
    assert r["k_max"] >= hi, (r["k_max"], hi)
    # and no looser than the grid's own error (spacing^2 of a smooth extreme)
    assert r["k_min"] >= lo - 1e-3 * scale and r["k_max"] <= hi + 1e-3 * scale
    return r, lo, hi


def test_the_basis_oracle_is_right():
    # the explicit quadric z = (1.75 x^2 + 2 y^2)/2 on [-1, 1]^2: k in [-2, -1.75 / (1 + 1.75^2)^1.5 ...]
    lin, sq = [-1.0, 0.0, 1.0], [1.0, -1.0, 1.0]
    pts = [[[lin[i], lin[j], 0.5 * (1.75 * sq[i] + 2.0 * sq[j])] for j in range(3)] for i in range(3)]
    lo, hi = sampled_range(pts)
    assert lo == pytest.approx(-2.0, abs=1e-12)  # at the vertex
    f = kerf.Patch(pts).frame(0.3, 0.8)
    # the oracle at one point agrees with kerf's frame
    P = np.asarray(pts)
    Bu = [bernstein(2, [0.3], k) for k in range(3)]
    Bv = [bernstein(2, [0.8], k) for k in range(3)]
    Su = np.einsum("ui,vj,ijc->c", Bu[1], Bv[0], P)
    assert np.allclose(Su, f["du"], atol=1e-14)
    Suv = np.einsum("ui,vj,ijc->c", Bu[1], Bv[1], P)
    assert float(Suv @ np.asarray(f["normal"])) == pytest.approx(f["M"], abs=1e-14)


@pytest.mark.parametrize("seed", range(1, 9))
def test_curvature_range_contains_the_sampled_range(seed):
    rng = np.random.default_rng(seed)
    for nu, nv, amp in [(7, 7, 0.3), (5, 6, 0.6)]:
        check_contains(random_surface(rng, nu, nv, amp))


def test_a_sixteen_patch_wave():
    # z = 0.4 sin(x) cos(y) sampled into a 7 x 7 net: 16 patches
    x, y = np.meshgrid(np.arange(7.0), np.arange(7.0), indexing="ij")
    pts = np.stack([x, y, 0.4 * np.sin(x) * np.cos(y)], axis=-1)
    knots = [0.0] * 4 + [1.0, 2.0, 3.0] + [4.0] * 4
    s = kerf.Surface(pts, degree=(3, 3), knots=(knots, knots))
    assert len(s.patches()) == 16
    r, lo, hi = check_contains(s)
    assert r["d_neg"] >= -1.0 / hi and r["d_pos"] <= -1.0 / lo


def test_umbilics_are_accurate_to_rounding():
    # every point of a sphere is an umbilic: k_max = k_min = 1/R to rounding
    h1, h2, R = math.pi / 4, math.pi / 8, 2.0
    lon = [(1, 0, 1), (1, math.tan(h1), math.cos(h1)), (0, 1, 1)]
    lat = [(1, 0, 1), (1, math.tan(h2), math.cos(h2)), (math.cos(2 * h2), math.sin(2 * h2), 1)]
    pts = [[[R * lat[j][0] * lon[i][0], R * lat[j][0] * lon[i][1], R * lat[j][1]] for j in range(3)] for i in range(3)]
    w = [[lon[i][2] * lat[j][2] for j in range(3)] for i in range(3)]
    p = kerf.Patch(pts, w)
    worst = 0.0
    for u in np.linspace(0, 1, 41):
        for v in np.linspace(0, 1, 41):
            f = p.frame(u, v)
            worst = max(worst, abs(f["k_max"] - 0.5), abs(f["k_min"] - 0.5))
    assert worst <= 8 * np.finfo(float).eps  # was 1.05e-8 by H +- sqrt(H^2 - K)
    r = p.curvature_range()
    assert 0.5 - 1e-12 <= r["k_min"] <= 0.5 <= r["k_max"] <= 0.5 + 1e-12
