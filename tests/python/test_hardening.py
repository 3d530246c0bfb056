"""Hostile and careless input: every class gets a clear status and a message
naming the element, never a hang, a traceback or a silently wrong result
(docs/error-handling.md).  Each test is a small case of one class that the
code before the fix took (exit 0, a traceback, or a hang)."""

import json
import math
import warnings

import numpy as np
import pytest

import kerf
from kerf import io as kio
from kerf.gcode import GcodeOptions, comment

from test_io_cli import run_kerf

SQUARE = [[[0, 0], [10, 0]], [[10, 0], [10, 10]], [[10, 10], [0, 10]], [[0, 10], [0, 0]]]


def square_json(closed=True, **extra):
    loop = {"segments": [{"points": s} for s in SQUARE], "closed": closed}
    loop.update(extra)
    return {"loops": [loop]}


def write(tmp_path, name, value):
    p = tmp_path / name
    p.write_text(value if isinstance(value, str) else json.dumps(value))
    return p


def refused(p, *fragments):
    """The command exits 2 with one line naming what is wrong, no traceback."""
    assert p.returncode == 2, (p.returncode, p.stdout, p.stderr)
    assert "Traceback" not in p.stderr
    for f in fragments:
        assert f in p.stderr, p.stderr


# ---- the numeric range contract ------------------------------------------------------


def test_coordinates_beyond_the_range_are_refused_not_iterated_on():
    # a line to (1e200, 1e200): the arc length's speed squared overflowed
    # and it bisected to depth 40 everywhere (a hang)
    with pytest.raises(kerf.RangeError, match="control point 1"):
        kerf.Bezier([[0, 0], [1e200, 1e200]]).length()
    with pytest.raises(kerf.RangeError):
        kerf.Bezier([[0, 0], [1e300, 0]])
    assert issubclass(kerf.RangeError, ValueError)


def circle(R):
    segs = []
    for k in range(4):
        a0, a1 = k * math.pi / 2, (k + 1) * math.pi / 2
        m, r1 = 0.5 * (a0 + a1), R / math.cos(math.pi / 4)
        segs.append(kerf.Bezier([[R * math.cos(a0), R * math.sin(a0)], [r1 * math.cos(m), r1 * math.sin(m)],
                                 [R * math.cos(a1), R * math.sin(a1)]], [1, math.cos(math.pi / 4), 1]))
    return kerf.Curve(segs, closed=True)


@pytest.mark.parametrize("R", [1e3, 1e5, 1e6, 1e7, 1e8])
@pytest.mark.parametrize("tol", [1e-3, 1e-5])
def test_a_circle_far_larger_than_d_is_offset(R, tol):
    # a circle of radius 1e8 grown by 1 gave nothing: the classification's
    # Bernstein test of the squared distance had coefficients of 1e16 and
    # rounding of 1 against a margin of 1e-3 (d_rounding in trim/classify.c
    # hands such segments to the nearest point); and its quarters close
    # 2.4e-8 apart (sin(2 pi) rounded), refused at the closing tolerance
    # 1e-9 before (KERF_TRIM_ROUNDING)
    if tol < 1e-13 * R * 1.0000001:
        with pytest.raises(kerf.RangeError, match="double precision"):
            kerf.offset_region([circle(R)], 1.0, tol=tol)
        return
    for d in (1.0, -1.0):
        (got,) = kerf.offset_region([circle(R)], d, tol=tol)
        p = got.eval(np.linspace(0, len(got.segments), 401))
        assert got.closed and np.max(np.abs(np.hypot(p[:, 0], p[:, 1]) - (R + d))) < tol


def test_a_tolerance_not_smaller_than_d_is_refused(tmp_path):
    # --tol 0.5 at d = 0.1 gave an offset "within tolerance" of nothing, exit 0
    src = write(tmp_path, "sq.json", square_json())
    refused(run_kerf("offset", src, "-d", "0.1", "--tol", "0.5", "-o", tmp_path / "o.json"),
            "--tol 0.5 is not smaller than |d| = 0.1")
    assert not (tmp_path / "o.json").exists()
    with pytest.raises(kerf.InvalidArgumentError, match=r"\|d\|"):
        kerf.offset_region(kio.load(src), 0.1, tol=0.5)


def test_a_negative_distance_in_exponent_form_is_a_value(tmp_path):
    # argparse read -1e-1 as an option ("expected one argument")
    src = write(tmp_path, "sq.json", square_json())
    p = run_kerf("offset", src, "-d", "-1e-1", "-o", tmp_path / "o.json")
    assert p.returncode == 0, p.stderr
    (c,) = kio.load(tmp_path / "o.json")
    assert abs(c.bbox()[1][0] - 9.9) < 1e-9


# ---- strict JSON -----------------------------------------------------------------------


@pytest.mark.parametrize(
    "value, message",
    [
        (square_json(closed="false"), 'loops[0].closed: expected true or false, got "false"'),
        ({"loops": [{"segments": [{"points": [[0, True], [10, 0]]}]}]}, "points[0][1]: expected a number, got true"),
        ({"loops": [{"segments": [{"points": [[0, "1"], [10, 0]]}]}]}, 'expected a number, got "1"'),
        ({"loops": [{"segments": [{"points": [[0, 0], [10, 0]]}, {"points": [[10, 10], [0, 0]]}]}]},
         "segments[0]: ends 10 from segment 1's start"),
        ({"bspline": {"degree": 1, "knots": [0, 0, 1, 1], "points": [[0, 0], [1, 1]], "periodic": "no"}},
         'periodic: expected true or false, got "no"'),
    ],
)
def test_json_types_are_what_the_format_says(tmp_path, value, message):
    # "closed": "false" was read as closed, "periodic": "no" as periodic,
    # true as the coordinate 1, and a chain whose segments do not meet (a
    # 10 mm gap) was offset without a word
    src = write(tmp_path, "bad.json", value)
    with pytest.raises(kio.FormatError) as e:
        kio.load(src)
    assert message in str(e.value)
    refused(run_kerf("offset", src, "-d", "1", "-o", tmp_path / "o.json"), message)


def test_json_that_is_no_kerf_file_is_refused_with_a_message(tmp_path):
    # each gave a traceback: a key twice, non-UTF-8 bytes, 100 000 levels
    # of nesting, a 400-digit integer
    dup = '{"loops": [{"closed": true, "segments": [{"points": [[0,0],[1,0]]}], "closed": false}]}'
    cases = [
        (write(tmp_path, "dup.json", dup), 'the key "closed" appears twice'),
        (tmp_path / "bytes.json", "not UTF-8 text (byte 0"),
        (write(tmp_path, "deep.json", "[" * 100000 + "]" * 100000), "nested too deeply"),
        (write(tmp_path, "big.json", '{"segments": [{"points": [[0, 0], [1' + "0" * 400 + ', 0]]}]}'),
         "an integer of 401 digits"),
    ]
    (tmp_path / "bytes.json").write_bytes(b'\xff\xfe{"loops": []}')
    for src, message in cases:
        refused(run_kerf("offset", src, "-d", "1", "-o", tmp_path / "o.json"), message)


def test_segments_meeting_within_rounding_are_a_chain_and_kerfs_output_reads_back(tmp_path):
    value = square_json()
    value["loops"][0]["segments"][1]["points"][0] = [10 + 3e-6, 0]  # (JOIN_REL 1e-6 of 14.1: 1.4e-5)
    (c,) = kio.loads(json.dumps(value))
    assert c.closed
    # a raw offset is open at the input's corners: written as its pieces
    src = write(tmp_path, "sq.json", square_json())
    p = run_kerf("offset", src, "-d", "1", "--raw", "-o", tmp_path / "raw.json")
    assert p.returncode == 0, p.stderr
    assert len(kio.load(tmp_path / "raw.json")) == 4


# ---- the Python API --------------------------------------------------------------------


def test_api_arguments_are_checked_by_kerf():
    q = kerf.Bezier([[1, 0], [1, 1], [0, 1]], [1, math.sqrt(0.5), 1])
    # the hodograph dropped the weights: the derivative of the polygon
    with pytest.raises(kerf.InvalidArgumentError, match="rational"):
        q.hodograph()
    with pytest.raises(kerf.NonFiniteError):
        kerf.Curve([kerf.Bezier([[0, 0], [1, 0]])], params=[0, math.inf])
    # negative or non-integer counts: kerf's error, not pybind's TypeError
    for bad in (-1, 1.5, True):
        with pytest.raises(kerf.InvalidArgumentError, match="order"):
            q.deriv(0.5, bad)
    np.testing.assert_allclose(q.deriv(0.0, 1)[1], [0, 2 * math.sqrt(0.5)])


# ---- SVG -------------------------------------------------------------------------------


SVG = '<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="100" viewBox="0 0 100 100">{body}</svg>'


@pytest.mark.parametrize(
    "body, width, message",
    [
        ('<path id="a" d="M 0 0 L 10 x 10 L 5 5"/>', "100", "path #0 (id 'a'): a number expected for L at character 11"),
        ('<path d="L 10 10 20 20"/>', "100", "path #0: path data must start with a moveto"),
        ('<path d="M 0 0 A 5 5 0 2 1 10 10"/>', "100", "arc flag expected"),
        ('<rect width="10" height="10"/>', "-100", "<svg width> '-100' is not a positive length"),
    ],
)
def test_svg_syntax_errors_name_the_element(tmp_path, body, width, message):
    # a bad token cut the path there without a word, a path without a
    # moveto was a traceback, and a negative root width mirrored the drawing
    src = write(tmp_path, "bad.svg", SVG.format(w=width, body=body))
    refused(run_kerf("offset", src, "-d", "1", "-o", tmp_path / "o.json"), message)


def test_svg_path_grammar_takes_what_drawing_programs_write():
    from kerf.svg import path_data_error

    for d in ("M10-5L.5.5", "M0 0a1 1 0 00 1 1", "M0 0 1 1 2 2", "m0,0z m1 1 z", "M 1e-5 2E+3 L3,4", "M0,0 l10-10-10e1.5"):
        assert path_data_error(d) is None, d


def test_an_unknown_xml_encoding_is_a_message(tmp_path):
    src = write(tmp_path, "enc.svg", '<?xml version="1.0" encoding="x-bogus"?>' + SVG.format(w=100, body=""))
    refused(run_kerf("offset", src, "-d", "1", "-o", tmp_path / "o.json"), "unknown encoding")


# ---- the command line: one handler -------------------------------------------------------


def test_cli_failures_are_messages(tmp_path):
    src = write(tmp_path, "sq.json", square_json())
    refused(run_kerf("offset", src, "-d", "-1", "--pocket", "0", "-o", tmp_path / "o.gcode"), "--pocket", "> 0")
    refused(run_kerf("eval", src, "-t", "0.5", "--deriv", "-1"), "order must be an integer")
    surf = write(tmp_path, "s.json", {"surface": {"degree_u": 1, "degree_v": 1, "knots_u": [0, 0, 1, 1],
                                                  "knots_v": [0, 0, 1, 1],
                                                  "points": [[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 0]]]}})
    refused(run_kerf("offset", surf, "-d", "1", "-o", tmp_path / "o.json"), "a surface, not curves")


# ---- G-code safety ---------------------------------------------------------------------


def test_gcode_options_are_validated():
    # a safe Z below the cut rapids through the part; --spindle nan wrote
    # "M3 Snan"
    for kw, message in ((dict(safe_z=-1.0), "safe_z must lie above"), (dict(safe_z=0.0), "safe_z must lie above"),
                        (dict(spindle=math.nan), "spindle"), (dict(spindle=-5.0), "spindle"),
                        (dict(feed=math.inf), "feed"), (dict(feed=1e9), "feed"),
                        (dict(depth=10.0, step_down=1e-6), "levels")):
        with pytest.raises(ValueError, match=message):
            GcodeOptions(**kw)
    GcodeOptions(safe_z=5.0, spindle=12000, depth=3.0, step_down=0.5)


def test_a_file_name_cannot_become_gcode_words(tmp_path):
    # a file named "x) G0 Z-50 (.json" put "G0 Z-50" outside the header's
    # comment, and kerf-plot executed it
    src = write(tmp_path, "x) G0 Z-50 (.json", square_json())
    out = tmp_path / "o.gcode"
    p = run_kerf("offset", src, "-d", "1", "-o", out)
    assert p.returncode == 0, p.stderr
    for line in out.read_text().splitlines():
        words = line.split("(")[0]
        assert "Z-50" not in words
        assert line.count("(") == line.count(")") <= 1 or line.startswith("(")
    assert comment("a) b; c\nd(é") == "a_ b_ c_d__"


# ---- arguments of the wrong type or range: kerf's error, not pybind11's -----------


def _bad_argument_calls():
    c = kerf.Curve([kerf.Bezier([[0, 0], [1, 0]])])
    patch = kerf.Patch(np.array([[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 1]]], dtype=float))
    return {
        "max_segments": lambda: c.offset(0.1, tol=1e-3, max_segments=-1),
        "max_segments ": lambda: c.offset(0.1, tol=1e-3, max_segments=2**70),
        "samples": lambda: c.offset(0.1, tol=1e-3, samples=2.5),
        "r ": lambda: kerf.Bezier([[0, 0], [1, 0]]).elevate(-1),
        "degree": lambda: kerf.Bezier([[0, 0], [1, 0], [2, 1]]).reduce(-1),
        "joint": lambda: c.continuity(-1),
        "grid": lambda: patch.ridges(0.1, grid=-1),
        "ru": lambda: patch.elevate(1.5),
        "max_level": lambda: patch.offset_approx(0.1, 1e-3, max_level=-1),
        "bernstein_roots": lambda: kerf.bernstein_roots([1.0, -1.0], tol="x"),
        "newton_solve1": lambda: kerf.newton_solve1(lambda x: (x, 1.0), -1.0, 1.0, 0.0, max_iterations=-1),
        "bernstein_basis": lambda: kerf.bernstein_basis(-3, 0.5),
        "paths[i]": lambda: kerf.fill_region([kerf.Curve([kerf.Bezier([[0, 0], [1, 0]]), kerf.Bezier([[1, 0], [0, 1]]),
                                                          kerf.Bezier([[0, 1], [0, 0]])], closed=True)], paths=[-1]),
    }


@pytest.mark.parametrize("name", list(_bad_argument_calls()))
def test_an_argument_of_the_wrong_type_or_range_is_kerfs_error(name):
    # (pybind11 raised TypeError "incompatible function arguments" with the
    # C++ signatures, or int() truncated 2.5 to 2)
    with pytest.raises(kerf.InvalidArgumentError) as e:
        _bad_argument_calls()[name]()
    assert name.strip() in str(e.value)


def test_a_callbacks_own_type_error_passes_unchanged():
    def f(x):
        return None + 1

    with pytest.raises(TypeError, match="NoneType"):
        kerf.newton_solve1(f, -1.0, 1.0, 0.0)
