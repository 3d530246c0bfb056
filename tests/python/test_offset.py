"""Offset curves through the Python API: oracles, every method against the
independent checker on seeded random cubics, quartics and B-splines at
tolerances from 1e-2 to 1e-7 of the curve size, and the command line."""

import math
import pickle
import warnings

import numpy as np
import pytest

import kerf
from kerf import io as kio

METHODS = [m for m in kerf.OFFSET_METHODS if m != "exact"]
SEED = 20261214


def arc(cx, cy, R, a0, a1):
    h, m = 0.5 * (a1 - a0), 0.5 * (a0 + a1)
    r1 = R / math.cos(h)
    pts = [[cx + R * math.cos(a0), cy + R * math.sin(a0)], [cx + r1 * math.cos(m), cy + r1 * math.sin(m)],
           [cx + R * math.cos(a1), cy + R * math.sin(a1)]]
    return kerf.Bezier(pts, [1, math.cos(h), 1])


@pytest.mark.parametrize("method", ["exact", "auto", "tiller-hanson", "pnc-rational"])
def test_arc_offsets_are_exact(method):
    c = kerf.Curve([arc(0, 0, 2.0, 0.1, 2.9)])
    for d in (-1.0, 0.5, 3.0):
        r = c.offset(d, tol=1e-9, method=method)
        assert len(r.curve) == 1
        assert c.offset_error(d, r.curve) < 1e-12
        p = r.curve.eval(np.linspace(0, 1, 11))
        np.testing.assert_allclose(np.hypot(p[:, 0], p[:, 1]), 2.0 + d, atol=1e-13)


@pytest.mark.parametrize("far", [450.0, 44445.0, 4.4e6])
def test_a_small_arc_far_from_the_origin_is_still_exact(far):
    # the circle test's centre was computed from the coordinates themselves
    # and its rounding grew with their square: a radius-3 arc at 450 from
    # the origin was approximated (4.6e-4 off, and a trimmed circle in 5 to
    # 8 segments instead of 4)
    c = kerf.Curve([arc(far, far, 3.0, 0.1, 1.6)])
    for d in (-1.0, 0.5):
        r = c.offset(d, tol=1e-3)
        assert len(r.curve) == 1 and r.error == 0.0
        p = r.curve.eval(np.linspace(0, 1, 11))
        np.testing.assert_allclose(np.hypot(p[:, 0] - far, p[:, 1] - far), 3.0 + d, atol=1e-15 * far * 64)
    ring = kerf.Curve([arc(far, far, 3.0, k * math.pi / 2, (k + 1) * math.pi / 2) for k in range(4)], closed=True)
    out = kerf.offset_region([ring], 0.5, tol=1e-3)
    assert [len(o) for o in out] == [4]


def test_lines_are_exact():
    c = kerf.Curve([kerf.Bezier([[0, 0], [1, 1], [3, 3], [4, 4]])])
    r = c.offset(0.5, tol=1e-10)
    assert len(r.curve) == 1 and r.error < 1e-14
    with pytest.raises(kerf.InvalidArgumentError, match="neither a line nor a circular arc"):
        kerf.Curve([kerf.Bezier([[0, 0], [1, 1], [2, -1], [3, 0]])]).offset(0.1, method="exact")


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("d", [-0.3, 0.3])
def test_parabola_meets_1e6(method, d):
    c = kerf.Curve([kerf.Bezier([[-1, 1], [0, -1], [1, 1]])])
    r = c.offset(d, tol=1e-6, method=method)
    assert r.error <= 1e-6
    assert c.offset_error(d, r.curve, samples=400) <= 1e-6


def random_curves():
    rng = np.random.default_rng(SEED)
    print(f"offset property tests: numpy seed {SEED}")
    out = []
    for kind in ("cubic", "quartic", "bspline"):
        for _ in range(2):
            if kind == "bspline":
                n = 7
                x = np.cumsum(rng.uniform(0.5, 1.5, n))
                pts = np.c_[x, rng.uniform(-1, 1, n)]
                knots = np.r_[[0.0] * 4, np.cumsum(rng.uniform(0.5, 1.5, n - 4)), [0.0] * 4]
                knots[-4:] = knots[-5] + rng.uniform(0.5, 1.5)
                out.append((kind, kerf.BSpline(3, knots, pts).to_curve()))
            else:
                deg = 3 if kind == "cubic" else 4
                x = np.cumsum(rng.uniform(0.5, 1.5, deg + 1))
                pts = np.c_[x, rng.uniform(-1, 1, deg + 1)]
                out.append((kind, kerf.Curve([kerf.Bezier(pts)])))
    return out


CURVES = random_curves()


@pytest.mark.parametrize("kind, curve", CURVES, ids=[f"{k}{i % 2}" for i, (k, _) in enumerate(CURVES)])
@pytest.mark.parametrize("rel", [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7])
@pytest.mark.parametrize("method", METHODS)
def test_every_method_meets_tolerance(kind, curve, rel, method):
    lo, hi = curve.bbox()
    size = float(np.hypot(*(hi - lo)))
    d_neg, d_pos = curve.critical_distances()
    d = min(0.05 * size, 0.5 * min(d_pos, -d_neg))
    tol = rel * size
    with warnings.catch_warnings():
        warnings.simplefilter("error", kerf.KerfWarning)  # a miss must say so: here it would fail
        r = curve.offset(d, tol=tol, method=method)
    assert r.error <= tol
    assert curve.offset_error(d, r.curve, samples=100) <= tol


def test_segment_limit_gives_a_warning_and_the_reached_error():
    c = kerf.Curve([kerf.Bezier([[0, 0], [1, 2], [3, -1], [4, 1]])])
    with pytest.warns(kerf.ToleranceWarning, match="did not meet"):
        r = c.offset(0.1, tol=1e-9, method="tiller-hanson", max_segments=5)
    assert len(r.curve) <= 6
    assert r.error > 1e-9


def test_cusps_and_critical_distances():
    c = kerf.Curve([kerf.Bezier([[-1, 1], [0, -1], [1, 1]])])
    tc = math.sqrt((4 * 0.64) ** (1 / 3) - 1) / 2
    np.testing.assert_allclose(c.cusps(-0.8), [(1 - tc) / 2, (1 + tc) / 2], atol=1e-12)
    assert len(c.cusps(0.8)) == 0
    d_neg, d_pos = c.critical_distances()
    assert d_neg == pytest.approx(-0.5, abs=1e-12) and math.isinf(d_pos)
    r = c.offset(-0.8, tol=1e-6)
    starts = [r.curve.params[i] for i in range(len(r.curve))]
    for t in ((1 - tc) / 2, (1 + tc) / 2):
        assert min(abs(s - t) for s in starts) < 1e-12


def test_offset_frame_matches_the_closed_form():
    c = kerf.Curve([kerf.Bezier([[-1, 1], [0, -1], [1, 1]])])
    d = -0.3
    for u in (0.1, 0.5, 0.8):
        x = 2 * u - 1
        f = c.offset_frame(d, u)
        n = np.array([2 * x, -1]) / math.sqrt(1 + 4 * x * x)
        np.testing.assert_allclose(f["point"], np.array([x, x * x]) + d * n, atol=1e-14)
        k = 2 / (1 + 4 * x * x) ** 1.5
        assert f["curvature"] == pytest.approx(k / abs(1 + d * k), rel=1e-12)


def test_results_pickle():
    c = kerf.Curve([kerf.Bezier([[0, 0], [1, 2], [3, -1], [4, 1]])])
    r = c.offset(0.1, tol=1e-5)
    r2 = pickle.loads(pickle.dumps(r))
    assert len(r2.curve) == len(r.curve) and r2.error == r.error


def test_cli_offset(data, tmp_path):
    from test_io_cli import run_kerf

    out = tmp_path / "off.json"
    p = run_kerf("offset", data / "s_curve.json", "-d", "0.2", "--tol", "1e-5", "--raw", "--check", "-o", out)
    assert p.returncode == 0, p.stderr
    assert "achieved error" in p.stdout and "independent check" in p.stdout
    (o,) = kio.load(out)
    (c,) = kio.load(data / "s_curve.json")
    assert c.offset_error(0.2, o) <= 1.05e-5
    p = run_kerf("offset", data / "s_curve.json", "-d", "0.2", "--tol", "1e-9", "--method", "tiller-hanson",
                 "--raw", "-o", out)
    assert p.returncode in (0, 3)
    p = run_kerf("offset", data / "s_curve.json", "-d", "0.2", "--method", "nonsense", "-o", out)
    assert p.returncode == 2 and "invalid choice" in p.stderr


PROMISE = {"tiller-hanson": 1, "hoschek-cubic": 1, "hoschek-rational": 1, "auto": 1, "klass": 2,
           "hoschek-quintic": 2, "fit": 2, "pnc-quintic": 2, "pnc-rational": 2, "pnc-cubic": 2, "pnc-quartic": 2}


@pytest.mark.parametrize("method", METHODS)
def test_joints_have_the_promised_continuity(method):
    c = kerf.Curve([kerf.Bezier([[0, 0], [1, 2], [3, 2.5], [4, 0.5]])])
    r = c.offset(-0.3, tol=1e-6, method=method)
    assert len(r.curve) >= 2
    worst = min(r.curve.continuity(i, tol=1e-9, angle_tol=1e-7) for i in range(len(r.curve) - 1))
    assert worst >= PROMISE[method]


def test_offset_to_nurbs_keeps_the_shape_and_matches_multiplicities():
    c = kerf.Curve([kerf.Bezier([[0, 0], [1, 2], [3, 2.5], [4, 0.5]])])
    r = c.offset(-0.3, tol=1e-6, method="pnc-cubic")
    n = r.curve.to_nurbs()
    k = n.knots
    interior = k[4:-4]
    # all joints G2 and integral: every interior knot has multiplicity p - 1 = 2
    assert len(interior) == 2 * (len(r.curve) - 1)
    np.testing.assert_array_equal(interior[0::2], interior[1::2])
    lo, hi = n.domain
    pts = n.eval(np.linspace(lo, hi, 101))
    assert max(r.curve.nearest(p)[2] for p in pts) < 1e-10
