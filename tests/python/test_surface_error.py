"""The error the surface approximations report bounds the measured one.

The oracle (surface_oracle.measured_error) is numpy's own evaluation of the
progenitor and of the approximation and a dense two-way distance search: it
shares no code with kerf's measure.  Cases: a torus, a sphere, a cylinder,
the elliptic paraboloid of seed 002 and random bicubic patches, at distances
on both sides of each critical distance, by both methods.

KERF_TEST_SEEDS="1-8" (or "3" or "1,4") replays the random patches at other
seeds; the default is the suite's one seed.
"""

import math
import os
import statistics
import warnings

import numpy as np
import pytest

import kerf
from surface_oracle import measured_error

GRID = 81  # the oracle's samples per direction: above kerf's 8 per span at level 2 (33)


def seeds():
    spec = os.environ.get("KERF_TEST_SEEDS", "20261214")
    out = []
    for part in spec.split(","):
        a, _, b = part.partition("-")
        out += list(range(int(a), int(b or a) + 1))
    return out


def arc(a0, a1):
    """A circular arc as a rational quadratic: [(x, y, w)] of the unit circle."""
    h = (a1 - a0) / 2
    return [(math.cos(a0), math.sin(a0), 1.0), (math.cos(a0 + h) / math.cos(h), math.sin(a0 + h) / math.cos(h),
                                                math.cos(h)), (math.cos(a1), math.sin(a1), 1.0)]


def revolve(profile, a0, a1):
    """The rational (2, 2) patch of a profile [(rho, z, w)] revolved about z."""
    c = arc(a0, a1)
    pts = [[[p[0] * x, p[0] * y, p[1]] for p in profile] for x, y, _ in c]
    w = [[p[2] * cw for p in profile] for _, _, cw in c]
    return kerf.Patch(pts, w)


def torus(R, r):
    return revolve([(R + r * x, r * y, w) for x, y, w in arc(0, math.pi / 2)], 0, math.pi / 2)


def sphere(R):
    return revolve([(R * x, R * y, w) for x, y, w in arc(0, math.pi / 4)], 0, math.pi / 2)


def cylinder(R, H):
    c = arc(0, math.pi / 2)
    return kerf.Patch([[[R * x, R * y, z] for z in (0.0, H)] for x, y, _ in c], [[w, w] for _, _, w in c])


def paraboloid():
    lin, sq = [-1.0, 0.0, 1.0], [1.0, -1.0, 1.0]
    return kerf.Patch([[[lin[i], lin[j], 0.5 * (1.75 * sq[i] + 2.0 * sq[j])] for j in range(3)] for i in range(3)])


def random_patch(rng):
    q = np.zeros((4, 4, 3))
    q[..., 0] = np.arange(4)[:, None] / 3 + rng.uniform(-0.05, 0.05, (4, 4))
    q[..., 1] = np.arange(4)[None, :] / 3 + rng.uniform(-0.05, 0.05, (4, 4))
    q[..., 2] = rng.normal(scale=0.15, size=(4, 4))
    return kerf.Patch(q)


def distances(patch):
    """Half and 1.3 times every finite critical distance (0.3 if none)."""
    r = patch.curvature_range()
    ds = [f * dc for dc in (r["d_pos"], r["d_neg"]) if math.isfinite(dc) for f in (0.5, 1.3)]
    return ds or [0.3]


def ratios(patch, level=2):
    out = []
    prog = kerf.Surface(patch.points, patch.weights)
    for d in distances(patch):
        for method in ("lsq", "net"):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", kerf.ToleranceWarning)
                approx, reported = patch.offset_approx(d, 1e-12, method=method, max_level=level)
            measured = measured_error(prog, d, approx, grid=GRID)
            out.append((reported / measured, f"d {d:.4g} {method}: reported {reported:.4g} measured {measured:.4g}"))
    return out


def check(rs):
    worst = min(rs)
    assert worst[0] >= 1.0, worst[1]
    assert statistics.median(r for r, _ in rs) <= 1.5, rs


def test_reported_error_bounds_the_measured_on_closed_forms():
    rs = []
    for patch in (torus(2.0, 1.0), sphere(2.0), cylinder(1.5, 3.0), paraboloid()):
        rs += ratios(patch)
    check(rs)


@pytest.mark.parametrize("seed", seeds())
def test_reported_error_bounds_the_measured_on_random_patches(seed):
    rng = np.random.default_rng(seed)
    check(ratios(random_patch(rng)))


def test_paraboloid_estimates_fall_with_the_truth_past_the_critical_distance():
    # z = (1.75 x^2 + 2 y^2)/2 at d = 1.2 (d_crit = 0.5): the swallowtail's
    # points lie nearer the patch than |d|, which the former measure
    # (| |A - S(foot)| - |d| |) counted: it reported 0.50-0.58 at every level.
    p = paraboloid()
    prog = kerf.Surface(p.points)
    for method, levels, tol in (("net", (2, 3, 4), 1e-2), ("lsq", (2, 3, 4), 1e-3)):
        last = None
        for level in levels:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", kerf.ToleranceWarning)
                approx, reported = p.offset_approx(1.2, 1e-12, method=method, max_level=level)
            measured = measured_error(prog, 1.2, approx, grid=GRID)
            assert reported >= measured, (method, level, reported, measured)
            assert reported <= 1.5 * measured, (method, level, reported, measured)
            if last is not None:
                assert reported < 0.5 * last[0] and measured < 0.5 * last[1], (method, level, last, reported, measured)
            last = (reported, measured)
        # refinement stops at the first level that meets tol, without a warning
        with warnings.catch_warnings():
            warnings.simplefilter("error", kerf.ToleranceWarning)
            approx, reported = p.offset_approx(1.2, tol, method=method)
        # (the last level's result: the level before missed tol, this one meets it, measured too)
        assert reported == last[0] and reported <= tol and last[1] <= tol
        assert approx.points.shape[0] == (2 * 2 ** levels[-1] + 1 if method == "net" else 2 ** levels[-1] + 3)
