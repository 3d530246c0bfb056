"""The JSON curve format and the kerf command line, on the golden data."""

import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import kerf
from kerf import io as kio


def run_kerf(*args, cwd=None):
    exe = shutil.which("kerf")
    cmd = [exe] if exe else [sys.executable, "-m", "kerf.cli"]
    return subprocess.run(cmd + [str(a) for a in args], capture_output=True, text=True, cwd=cwd)


def test_read_all_forms(data):
    (q,) = kio.load(data / "quarter_circle.json")
    assert isinstance(q, kerf.Curve) and q.rational
    assert q.length() == pytest.approx(math.pi / 2, abs=1e-12)
    (c,) = kio.load(data / "nurbs_circle.json")
    assert isinstance(c, kerf.BSpline)
    assert c.length() == pytest.approx(2 * math.pi, abs=1e-12)
    loops = kio.load(data / "two_loops.json")
    assert len(loops) == 2 and loops[0].closed
    assert loops[0].length() == pytest.approx(40.0, abs=1e-12)
    assert loops[1].length() == pytest.approx(4 * math.pi, abs=1e-11)


def test_periodic_layouts_agree(data):
    (a,) = kio.load(data / "periodic_blob.json")
    (b,) = kio.load(data / "periodic_blob_wrapped.json")
    assert a.periodic and b.periodic and len(b.points) == 6
    t = np.linspace(0, 6, 61)
    np.testing.assert_allclose(a.eval(t), b.eval(t), atol=1e-14)


def test_json_roundtrip(data, tmp_path):
    for name in ("s_curve.json", "nurbs_circle.json", "two_loops.json", "periodic_blob.json"):
        curves = kio.load(data / name)
        out = tmp_path / name
        kio.dump(curves, out)
        again = kio.load(out)
        assert len(again) == len(curves)
        for x, y in zip(curves, again):
            lo, hi = x.domain
            t = np.linspace(lo, hi, 17)
            np.testing.assert_array_equal(x.eval(t), y.eval(t))


@pytest.mark.parametrize(
    "name, message",
    [
        ("bad_truncated.json", "not valid JSON"),
        ("bad_weights.json", r"segments\[0\]\.weights: weights must be positive"),
        ("bad_knots.json", r"bspline: knot 4 = 1 decreases from 2"),
        ("bad_empty.json", r"segments: expected a non-empty list"),
        ("bad_nan.json", r"segments\[0\]\.points: contains a non-finite number"),
        ("bad_unknown.json", r"expected 'segments', 'bspline' or 'loops'"),
    ],
)
def test_bad_files(data, name, message, tmp_path):
    with pytest.raises(kio.FormatError, match=message):
        kio.load(data / name)
    out = tmp_path / "out.json"
    r = run_kerf("split", data / name, "-t", "0.5", "-o", out)
    assert r.returncode == 2
    assert name in r.stderr
    assert not out.exists()  # nothing partly written
    r = run_kerf("info", data / name)
    assert r.returncode == 2 and name in r.stderr


def test_cli_info(data):
    r = run_kerf("info", data / "two_loops.json")
    assert r.returncode == 0, r.stderr
    assert "2 curves" in r.stdout
    assert "length 40" in r.stdout
    assert "closed" in r.stdout


def test_cli_eval(data):
    r = run_kerf("eval", data / "s_curve.json", "-t", "0", "1", "2", "--deriv", "1", "--json")
    assert r.returncode == 0, r.stderr
    rows = json.loads(r.stdout)
    np.testing.assert_allclose(rows[0]["derivatives"][0], [0, 0])
    np.testing.assert_allclose(rows[1]["derivatives"][0], [4, 0])
    np.testing.assert_allclose(rows[2]["derivatives"][0], [7, 1])
    np.testing.assert_allclose(rows[0]["derivatives"][1], [3, 6])  # 3 (P1 - P0)
    r = run_kerf("eval", data / "s_curve.json", "-t", "2.5")
    # (a bad argument is bad usage: 2; 1 is for a kernel failure)
    assert r.returncode == 2 and "outside the domain" in r.stderr


def test_cli_split(data, tmp_path):
    out = tmp_path / "parts.json"
    r = run_kerf("split", data / "nurbs_circle.json", "-t", "1.5", "-o", out)
    assert r.returncode == 0, r.stderr
    a, b = kio.load(out)
    (c,) = kio.load(data / "nurbs_circle.json")
    assert a.length() + b.length() == pytest.approx(2 * math.pi, abs=1e-11)
    np.testing.assert_allclose(a.eval(a.domain[1]), c.eval(1.5), atol=1e-14)
    np.testing.assert_allclose(b.eval(b.domain[0]), c.eval(1.5), atol=1e-14)


def test_cli_demo(tmp_path):
    r = run_kerf("demo", "-o", "demo.svg", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    svg = (tmp_path / "demo.svg").read_text()
    assert svg.startswith("<?xml") and svg.rstrip().endswith("</svg>")
    assert svg.count("<path") >= 5
    assert "8 cubic segments" in r.stdout
    for d in ("+3", "-3", "+8"):
        line = next(l for l in r.stdout.splitlines() if f"d = {d} mm" in l)
        # achieved and independently checked errors are printed, both within tol
        err = float(line.split("independent check ")[1].split()[0])
        assert err <= 1.05e-3
