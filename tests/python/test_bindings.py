"""The bindings over the C ABI: shapes, values against oracles, statuses as
exceptions and warnings, the GIL released around kernel calls."""

import math
import pickle
import threading
import warnings

import numpy as np
import pytest

import kerf
from kerf import _kerf

R2 = math.sqrt(0.5)
QUARTER = kerf.Bezier([[1, 0], [1, 1], [0, 1]], [1, R2, 1])


def test_version_handshake():
    assert kerf.__version__.count(".") == 2
    assert kerf.abi_version() == 0
    assert kerf.status_str(0).startswith("KERF_OK")


def test_quarter_circle_is_exact():
    t = np.linspace(0, 1, 101)
    p = QUARTER.eval(t)
    assert p.shape == (101, 2)
    assert np.max(np.abs(np.hypot(p[:, 0], p[:, 1]) - 1)) < 1e-15
    assert QUARTER.length() == pytest.approx(math.pi / 2, abs=1e-12)
    f = QUARTER.frame(0.3)
    assert f["curvature"] == pytest.approx(1.0, abs=1e-13)
    np.testing.assert_allclose(f["normal"], f["point"], atol=1e-13)  # outward = right of travel


def test_split_elevate_subsegment_reproduce_the_curve():
    rng = np.random.default_rng(7)
    print("seed 7")
    for _ in range(20):
        pts = rng.uniform(-1, 1, (5, 2))
        w = rng.uniform(0.5, 2, 5)
        b = kerf.Bezier(pts, w)
        left, right = b.split(0.3)
        u = np.linspace(0, 1, 11)
        np.testing.assert_allclose(left.eval(u), b.eval(0.3 * u), atol=1e-13)
        np.testing.assert_allclose(right.eval(u), b.eval(0.3 + 0.7 * u), atol=1e-13)
        np.testing.assert_allclose(b.elevate(3).eval(u), b.eval(u), atol=1e-13)
        np.testing.assert_allclose(b.subsegment(0.2, 0.6).eval(u), b.eval(0.2 + 0.4 * u), atol=1e-13)


def test_derivatives_match_finite_differences():
    b = kerf.Bezier([[0, 0], [1, 2], [3, -1], [4, 1]])
    d = b.deriv(0.4, 2)
    h = 1e-6
    fd = (b.eval(0.4 + h) - b.eval(0.4 - h)) / (2 * h)
    np.testing.assert_allclose(d[1], fd, atol=1e-7)
    np.testing.assert_allclose(b.hodograph().eval(0.4), d[1], atol=1e-13)


def test_reduce_recovers_an_elevated_curve():
    b = kerf.Bezier([[0, 0], [1, 3], [4, 1]])
    r, err = b.elevate(2).reduce(2)
    assert err < 1e-12
    np.testing.assert_allclose(r.points, b.points, atol=1e-12)


def test_bbox_tight_and_hull():
    b = kerf.Bezier([[0, 0], [1, 2], [2, 0]])
    lo, hi = b.bbox()
    np.testing.assert_allclose(lo, [0, 0], atol=1e-15)
    np.testing.assert_allclose(hi, [2, 1], atol=1e-12)  # the apex at t = 1/2
    lo, hi = b.bbox(tight=False)
    np.testing.assert_allclose(hi, [2, 2])


def test_nearest_agrees_with_dense_sampling():
    b = kerf.Bezier([[0, 0], [1, 2], [3, -2], [4, 0]])
    q = np.array([2.0, 1.5])
    t, p, d = b.nearest(q)
    s = b.eval(np.linspace(0, 1, 20001))
    assert d <= np.min(np.linalg.norm(s - q, axis=1)) + 1e-12
    np.testing.assert_allclose(b.eval(t), p, atol=1e-12)


def test_bspline_roundtrip_and_insertion():
    rng = np.random.default_rng(3)
    pts = rng.uniform(-1, 1, (7, 2))
    knots = [0, 0, 0, 0, 0.5, 1.5, 1.5, 3, 3, 3, 3]
    s = kerf.BSpline(3, knots, pts)
    t = np.linspace(0, 3, 31)
    c = s.to_curve()
    np.testing.assert_allclose(c.eval(t), s.eval(t), atol=1e-13)
    back = c.to_bspline()
    np.testing.assert_allclose(back.eval(t), s.eval(t), atol=1e-13)
    ins = s.insert_knot(1.0, 2)
    assert len(ins.knots) == len(knots) + 2
    np.testing.assert_allclose(ins.eval(t), s.eval(t), atol=1e-13)


def test_lsq_and_roots_and_newton():
    A = np.array([[1.0, 0], [0, 1], [1, 1]])
    x, res = kerf.lsq_solve(A, [1.0, 2.0, 3.0])
    np.testing.assert_allclose(x, [1, 2], atol=1e-14)
    assert res == pytest.approx(0, abs=1e-14)
    x, res = kerf.lsq_solve(A, [1.0, 2.0, 4.0], C=[[1.0, -1.0]], D=[0.0])
    assert x[0] == pytest.approx(x[1], abs=1e-14)
    # (t - 1/4)(t - 3/4) in Bernstein form: c = [3/16, -5/16, 3/16]
    np.testing.assert_allclose(kerf.bernstein_roots([3 / 16, -5 / 16, 3 / 16]), [0.25, 0.75], atol=1e-14)
    x, it, r = kerf.newton_solve1(lambda v: (math.cos(v) - v, -math.sin(v) - 1), 0, 1, 0.5)
    assert x == pytest.approx(0.7390851332151607, abs=1e-14)
    sol, it, r = kerf.newton_solve(
        lambda v: (np.array([v[0] ** 2 + v[1] ** 2 - 4, v[0] - v[1] - 1]),
                   np.array([[2 * v[0], 2 * v[1]], [1, -1]])), [3.0, 0.0])
    assert sol[0] == pytest.approx((1 + math.sqrt(7)) / 2, abs=1e-13)


def test_callback_errors_propagate():
    def boom(x):
        raise RuntimeError("from the callback")

    with pytest.raises(RuntimeError, match="from the callback"):
        kerf.newton_solve1(boom, 0, 1, 0.5)
    with pytest.raises(ValueError, match=r"\(f, df\)"):
        kerf.newton_solve1(lambda x: (1.0,), 0, 1, 0.5)


@pytest.mark.parametrize(
    "call, cls, index",
    [
        (lambda: kerf.Bezier([[0, 0], [1, np.nan], [2, 0]]), kerf.NonFiniteError, 1),
        (lambda: kerf.Bezier([[0, 0], [1, 1], [2, 0]], [1, 0, 1]), kerf.WeightError, 1),
        (lambda: kerf.Bezier([[0, 0], [1, 1], [2, 0]], [1, -2, 1]), kerf.WeightError, 1),
        (lambda: kerf.BSpline(2, [0, 0, 0, 2, 1, 1, 1], [[0, 0], [1, 1], [2, 0], [3, 1]]), kerf.KnotError, 4),
        (lambda: QUARTER.eval(1.5), kerf.DomainError, 0),
        (lambda: QUARTER.eval([0.1, 2.0]), kerf.DomainError, 1),
        (lambda: QUARTER.length(tol=0), kerf.InvalidArgumentError, -1),
        (lambda: kerf.Bezier(np.zeros((40, 2))), kerf.InvalidArgumentError, -1),
        (lambda: kerf.lsq_solve([[1.0, 2], [2, 4]], [1.0, 2]), kerf.DegenerateError, 1),
        (lambda: kerf.bernstein_roots([0.0, 0.0]), kerf.DegenerateError, -1),
    ],
)
def test_bad_input_raises_with_index(call, cls, index):
    with pytest.raises(cls) as e:
        call()
    assert isinstance(e.value, ValueError)
    assert e.value.status < 0
    assert e.value.index == index
    assert str(e.value)


@pytest.mark.parametrize(
    "points, weights, message",
    [
        ([0, 1, 2], None, r"shape \(count, dim\).*got \(3,\)"),
        (np.zeros((3, 5)), None, r"dim in 1..4, got \(3, 5\)"),
        (np.zeros((3, 2)), [1, 1], r"weights must have shape \(3,\), got \(2,\)"),
    ],
)
def test_shape_errors_name_the_expected_shape(points, weights, message):
    with pytest.raises(kerf.InvalidArgumentError, match=message):
        _kerf.bezier_eval(points, weights, 0.5)


def test_convergence_error_is_arithmetic():
    with pytest.raises(kerf.ConvergenceError) as e:
        kerf.newton_solve1(lambda x: (x * x + 1, 2 * x), -1, 1, 0.5, max_iterations=20)
    assert isinstance(e.value, ArithmeticError)


def test_warnings_for_positive_statuses():
    n = 11
    H = 1.0 / (np.arange(n)[:, None] + np.arange(n)[None, :] + 1)
    with pytest.warns(kerf.IllConditionedWarning):
        x, _ = kerf.lsq_solve(H, H.sum(axis=1))
    assert np.max(np.abs(x - 1)) < 0.1
    with warnings.catch_warnings():
        warnings.simplefilter("error", kerf.KerfWarning)
        with pytest.raises(kerf.IllConditionedWarning):
            kerf.lsq_solve(H, H.sum(axis=1))


def test_exceptions_pickle():
    e = kerf.DomainError("outside", -10, 2, 5)
    f = pickle.loads(pickle.dumps(e))
    assert type(f) is kerf.DomainError and f.index == 5 and f.status == -10


def test_objects_pickle():
    s = kerf.BSpline(3, range(7), np.random.default_rng(1).uniform(-1, 1, (6, 2)), periodic=True)
    s2 = pickle.loads(pickle.dumps(s))
    np.testing.assert_array_equal(s2.eval(np.linspace(0, 6, 13)), s.eval(np.linspace(0, 6, 13)))
    c = s.to_curve()
    c2 = pickle.loads(pickle.dumps(c))
    assert c2.closed and len(c2) == len(c)


def test_gil_is_released_during_batch_evaluation():
    # Two threads evaluating big batches overlap only if the GIL is released;
    # a Python-side counter keeps ticking while a kernel call runs.
    b = kerf.Bezier([[0, 0], [1, 2], [3, -2], [4, 0]])
    t = np.random.default_rng(0).uniform(0, 1, 3_000_000)
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(1)

    th = threading.Thread(target=ticker)
    th.start()
    try:
        before = len(ticks)
        for _ in range(5):
            b.eval(t)
        during = len(ticks) - before
    finally:
        done.set()
        th.join()
    assert during > 10
