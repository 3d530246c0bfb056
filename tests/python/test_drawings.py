"""Real drawings' failure classes, each as a small synthetic file: what the
kerf command does with a drawing's chains (closed ones the region, open
ones outlined), degenerate segments, DXF as CAD programs write it, gaps,
and what is not offset.  Offsets are checked against closed forms and
against the independent checker of tools/bench/offset_check.py (dense
flattening, shapely's buffer)."""

import math
import os
import sys

import ezdxf
import numpy as np
import pytest

import kerf
from kerf import io as kio
from kerf.curves import Bezier, Curve
from kerf.drawing import IncompleteOffsetError, dangling_ends, offset_drawing, read_drawing

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools", "bench"))
import offset_check  # noqa: E402
from test_io_cli import run_kerf  # noqa: E402


def area(c):
    t = np.linspace(c.domain[0], c.domain[1], 4000 * len(c) + 1)
    p = c.eval(t)
    return 0.5 * float(np.sum(p[:-1, 0] * p[1:, 1] - p[1:, 0] * p[:-1, 1]))


def svg(body, w=120, h=60):
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}mm" height="{h}mm" viewBox="0 0 {w} {h}">'
            f"{body}</svg>")


def check_against_reference(chains, out, d, tol):
    """The independent checker's failures (none expected)."""
    eps = offset_check.FLAT * tol
    closed = [offset_check.flatten(c, eps) for c in chains if c.closed]
    opened = [offset_check.flatten(c, eps) for c in chains if not c.closed]
    outs = [(offset_check.flatten(c, eps), c.closed) for c in out]
    fails, _ = offset_check.check(closed, opened, outs, d, tol)
    return fails


def assert_offsets(chains, cases, tol):
    """For each (d, count): offset_drawing gives count closed loops that
    pass the independent checker."""
    for d, count in cases:
        out = offset_drawing(chains, d, tol=tol)
        assert len(out) == count and all(c.closed for c in out)
        assert check_against_reference(chains, out, d, tol) == []


# ---- 1. one open curve no longer switches the whole file to raw offsets ----------


RECT_AND_LINE = svg('<rect x="10" y="10" width="100" height="30" fill="none" stroke="black"/>'
                    '<path d="M 115 5 L 115 45" fill="none" stroke="black"/>')


def test_rectangle_and_line_give_the_grown_rectangle_and_the_lines_outline(tmp_path):
    src, out = tmp_path / "rl.svg", tmp_path / "o.json"
    src.write_text(RECT_AND_LINE)
    p = run_kerf("offset", src, "-d", "1", "--tol", "1e-6", "-o", out)
    assert p.returncode == 0, p.stderr
    loops = kio.load(out)
    assert len(loops) == 2 and all(c.closed for c in loops)
    areas = sorted(abs(area(c)) for c in loops)
    # the line's outline (40 long, round caps) and the rectangle grown by 1
    assert areas[0] == pytest.approx(40 * 2 + math.pi, rel=1e-6)
    assert areas[1] == pytest.approx(100 * 30 + 2 * (100 + 30) + math.pi, rel=1e-6)
    # shrunk, the line has no inside: the rectangle alone
    p = run_kerf("offset", src, "-d", "-1", "--tol", "1e-6", "-o", out)
    assert p.returncode == 0, p.stderr
    (inner,) = kio.load(out)
    assert abs(area(inner)) == pytest.approx(98 * 28, rel=1e-9)
    assert "left out" in p.stdout


def test_open_modes_and_raw(tmp_path):
    src, out = tmp_path / "rl.svg", tmp_path / "o.json"
    src.write_text(RECT_AND_LINE)
    p = run_kerf("offset", src, "-d", "1", "--open", "skip", "-o", out)
    assert p.returncode == 0 and len(kio.load(out)) == 1
    p = run_kerf("offset", src, "-d", "1", "--open", "one-sided", "-o", out)
    assert p.returncode == 0
    got = kio.load(out)
    assert sum(c.closed for c in got) == 1 and sum(not c.closed for c in got) == 1
    p = run_kerf("offset", src, "-d", "1", "--raw", "-o", out)
    # the raw offsets as they are: the rectangle's four edges' offsets
    # (apart at its corners: the format's chains meet, so each is a chain
    # of its own) and the line's
    got = kio.load(out)
    assert p.returncode == 0 and len(got) == 5 and not any(c.closed for c in got) and "achieved error" in p.stdout


def test_a_line_across_a_circle_is_one_set_with_it():
    # the outline of a line through a disc joins the disc's offset: one loop
    circle = read_drawing_text(svg('<circle cx="50" cy="30" r="20" fill="none" stroke="black"/>'
                                   '<path d="M 10 30 L 90 30" fill="none" stroke="black"/>'))
    out = offset_drawing(circle.chains, 2.0, tol=1e-3)
    assert len(out) == 1 and out[0].closed
    assert check_against_reference(circle.chains, out, 2.0, 1e-3) == []


def read_drawing_text(text, tmp=None, **kw):
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "in.svg")
        with open(path, "w") as f:
            f.write(text)
        return read_drawing(path, **kw)


# ---- 2. cubics with coincident control points, short and zero-length segments ---


def blob(first):
    """A closed chain: the cubic `first` from (0, 0) to (10, 0), then round
    by lines through (10, -10) and (0, -10)."""
    return Curve([Bezier(first), Bezier([[10, 0], [10, -10]]), Bezier([[10, -10], [0, -10]]),
                  Bezier([[0, -10], [0, 0]])], closed=True)


@pytest.mark.parametrize("first", [
    [[0, 0], [0, 0], [10, 5], [10, 0]],     # P0 = P1
    [[0, 0], [3, 5], [10, 0], [10, 0]],     # P2 = P3
    [[0, 0], [3, 5], [3, 5], [10, 0]],      # P1 = P2 (regular)
    [[0, 0], [0, 0], [0, 0], [10, 0]],      # P0 = P1 = P2 (a straight cubic)
    [[0, 0], [10, 0], [10, 0], [10, 0]],    # P1 = P2 = P3
], ids=["P0=P1", "P2=P3", "P1=P2", "P0=P1=P2", "P1=P2=P3"])
@pytest.mark.parametrize("d", [0.5, -0.5])
def test_cubics_with_coincident_control_points_are_smooth_curves(first, d):
    c = blob(first)
    out = kerf.offset_region([c], d, tol=1e-4)
    assert out and all(r.closed for r in out)
    assert check_against_reference([c], out, d, 1e-4) == []


def test_the_limit_tangent_at_a_degenerate_end():
    c = Bezier([[0, 0], [0, 0], [10, 5], [10, 0]])
    f = c.frame(0.0)
    near = c.frame(1e-7)
    assert np.allclose(f["tangent"], near["tangent"], atol=1e-6)
    assert f["speed"] == 0.0 and f["curvature"] == -math.inf and near["curvature"] < -1e4
    back = Bezier([[10, 0], [3, 2], [0, 0], [0, 0]]).frame(1.0)
    assert np.allclose(back["tangent"], Bezier([[10, 0], [3, 2], [0, 0], [0, 0]]).frame(1 - 1e-7)["tangent"],
                       atol=1e-6)


def test_short_and_zero_length_segments(tmp_path):
    # a closing segment of 10 um and a segment of length 0, in a file
    src, out = tmp_path / "s.svg", tmp_path / "o.json"
    src.write_text(svg('<path d="M 10 10 C 30 0 50 20 70 10 L 70 40 L 70 40 L 10 40 L 10 10.01 Z" '
                       'fill="none" stroke="black"/>'))
    dr = read_drawing(src)
    assert len(dr.chains) == 1 and dr.chains[0].closed
    for d in (0.5, -0.5):
        p = run_kerf("offset", src, "-d", str(d), "--tol", "1e-3", "-o", out)
        assert p.returncode == 0, p.stderr
        assert check_against_reference(dr.chains, kio.load(out), d, 1e-3) == []
    # a chain of zero length is left out and said
    src.write_text(svg('<path d="M 5 5 L 5 5" stroke="black"/><rect x="10" y="10" width="5" height="5"/>'))
    p = run_kerf("offset", src, "-d", "1", "-o", out)
    assert p.returncode == 0 and "zero-size" in p.stdout


# ---- 3. closed input gives closed output, or the run fails ------------------------


def test_an_incomplete_offset_fails_and_writes_nothing(tmp_path, monkeypatch, capsys):
    from kerf import cli, drawing

    src, out = tmp_path / "sq.json", tmp_path / "o.json"
    sq = Curve([Bezier([[0, 0], [4, 0]]), Bezier([[4, 0], [4, 4]]), Bezier([[4, 4], [0, 4]]),
                Bezier([[0, 4], [0, 0]])], closed=True)
    kio.dump([sq], src)
    real = drawing.offset_region

    def broken(curves, d, **kw):  # the kernel's result with a piece missing
        loops = real(curves, d, **kw)
        return [Curve(loops[0].segments[:-1])] + loops[1:]

    monkeypatch.setattr(drawing, "offset_region", broken)
    assert cli.main(["offset", str(src), "-d", "1", "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert "the offset of loop 0 is incomplete: 1 open piece" in err and "ending at (" in err
    assert not out.exists()
    assert cli.main(["offset", str(src), "-d", "1", "-o", str(out), "--allow-partial"]) == 0
    assert "incomplete" in capsys.readouterr().out and out.exists()
    with pytest.raises(IncompleteOffsetError):
        offset_drawing([sq], 1.0, tol=1e-3)


def test_exit_statuses(tmp_path):
    src, out = tmp_path / "rl.svg", tmp_path / "o.json"
    src.write_text(RECT_AND_LINE)
    assert run_kerf("offset", src, "-d", "1", "-o", out).returncode == 0
    p = run_kerf("offset", src, "-d", "1", "--open", "sideways", "-o", out)
    assert p.returncode == 2
    bad = tmp_path / "bad.svg"
    bad.write_text("<svg><!-- a -- b --></svg>")
    out.unlink()
    p = run_kerf("offset", bad, "-d", "1", "-o", out)
    assert p.returncode == 2 and "bad.svg" in p.stderr and not out.exists()
    p = run_kerf("offset", src, "-d", "1", "-o", tmp_path / "nodir" / "o.json")
    assert p.returncode == 2 and "does not exist" in p.stderr
    for args in (("offset", "--help"), ("--help",)):
        p = run_kerf(*args)
        assert "exit status" in p.stdout and "incomplete" in p.stdout and "3  " in p.stdout


# ---- 4. DXF the way CAD files are ----------------------------------------------


def cad_dxf(path):
    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = 4
    blk = doc.blocks.new("TILE")
    for a, b in (((0, 0), (10, 0)), ((10, 0), (10, 10)), ((10, 10), (0, 10)), ((0, 10), (0, 0))):
        blk.add_line(a, b)
    inner = doc.blocks.new("PAIR")
    inner.add_blockref("TILE", (0, 0))
    inner.add_blockref("TILE", (20, 0), dxfattribs={"rotation": 90, "xscale": 0.5, "yscale": 0.5})
    msp = doc.modelspace()
    msp.add_blockref("PAIR", (0, 0))
    # a square of LINEs with one edge drawn twice and overlapping halves
    for a, b in (((50, 0), (60, 0)), ((60, 0), (60, 10)), ((60, 10), (50, 10)), ((50, 10), (50, 0)),
                 ((50, 0), (60, 0)), ((52, 0), (58, 0))):
        msp.add_line(a, b, dxfattribs={"layer": "cut"})
    msp.add_text("part A", dxfattribs={"layer": "notes"})
    dim = msp.add_linear_dim(base=(50, 15), p1=(50, 10), p2=(60, 10))
    dim.render()
    msp.add_ellipse((80, 5), major_axis=(0, 2, 0), ratio=0.5)
    doc.saveas(path)
    # an ELLIPSE of ratio 2.5, as some exporters write it (the "major" axis is
    # the minor one; ezdxf writes at most 1)
    text = open(path).read()
    at = text.index("AcDbEllipse")
    k = text.index("\n 40\n", at)
    end = text.index("\n", k + 5)
    open(path, "w").write(text[:k] + "\n 40\n2.5" + text[end:])


def test_dxf_with_insert_dimension_and_duplicate_lines(tmp_path):
    src, out = tmp_path / "cad.dxf", tmp_path / "o.json"
    cad_dxf(src)
    dr = read_drawing(src)
    closed = [c for c in dr.chains if c.closed]
    assert len(dr.chains) == 4 and len(closed) == 4
    areas = sorted(abs(area(c)) for c in closed)
    assert areas == pytest.approx([25, math.pi * 2 * 5, 100, 100], rel=1e-6)
    assert set(dr.skipped) == {"TEXT", "DIMENSION"}
    p = run_kerf("offset", src, "-d", "1", "--tol", "1e-6", "-o", out)
    assert p.returncode == 0, p.stderr
    assert "DIMENSION" in p.stdout and "TEXT" in p.stdout
    loops = kio.load(out)
    assert len(loops) == 4 and all(c.closed for c in loops)
    assert sorted(abs(area(c)) for c in loops)[2:] == pytest.approx([100 + 40 + math.pi] * 2, rel=1e-6)
    p = run_kerf("offset", src, "-d", "1", "--layers", "cut", "-o", out)
    assert p.returncode == 0 and len(kio.load(out)) == 1
    p = run_kerf("info", src)
    assert p.returncode == 0 and "cut: 6 entities" in p.stdout and "notes: 1 entity" in p.stdout
    p = run_kerf("offset", src, "-d", "1", "--layers", "nosuch", "-o", out)
    assert p.returncode == 2 and "no layer 'nosuch'" in p.stderr


def test_dxf_line_drawn_again_backwards_is_merged(tmp_path):
    # the same LINE twice, once reversed: equal spans on one line (sorting
    # them compared the segments, a TypeError before)
    src = tmp_path / "twice.dxf"
    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = 4  # mm
    msp = doc.modelspace()
    sq = [(0, 0), (10, 0), (10, 10), (0, 10)]
    for a, b in zip(sq, sq[1:] + sq[:1]):
        msp.add_line(a, b)
    msp.add_line((10, 0), (0, 0))
    msp.add_line((0, 0), (10, 0))
    doc.saveas(src)
    dr = read_drawing(src)
    assert len(dr.chains) == 1 and dr.chains[0].closed
    assert abs(area(dr.chains[0])) == pytest.approx(100, rel=1e-12)


def test_damaged_dxf_is_read_in_recover_mode(tmp_path):
    src = tmp_path / "cad.dxf"
    doc = ezdxf.new("R12")
    doc.modelspace().add_circle((0, 0), 5)
    doc.saveas(src)
    text = src.read_text().replace("ENDSEC\n  0\nEOF", "ENDSEC\n  0\nEOF\n")
    # a tag with a broken group code: strict reading fails, recover mode reads it
    text = text.replace("CIRCLE", "CIRCLE\n999\ncomment", 1)
    src.write_text(text)
    dr = read_drawing(src)
    assert len(dr.chains) == 1


def test_dxf_circles_arcs_and_ellipses_beyond_the_coordinate_range_are_refused_by_name(tmp_path):
    # a fuzz finding: an ARC of radius 1e60 made control points past the
    # kernel's range, a RangeError naming no entity (a traceback from the
    # readers); radii and axes are held to the coordinates' bound (1e9 mm)
    for add in (lambda m: m.add_circle((0, 0), 1e60), lambda m: m.add_arc((0, 0), 1e12, 0, 90),
                lambda m: m.add_ellipse((0, 0), major_axis=(1e12, 0), ratio=0.5)):
        src = tmp_path / "far.dxf"
        doc = ezdxf.new("R2010")
        add(doc.modelspace())
        doc.saveas(src)
        p = run_kerf("offset", src, "-d", "1", "-o", tmp_path / "o.json")
        assert p.returncode == 2, p.stderr
        assert "#0 (handle" in p.stderr and ("1e+09 mm" in p.stderr or "degenerate" in p.stderr), p.stderr
        assert "Traceback" not in p.stderr


# ---- 5. gaps ---------------------------------------------------------------------


def test_a_gap_of_0_3_mm_is_closed_with_close_tol(tmp_path):
    src, out = tmp_path / "gap.svg", tmp_path / "o.json"
    src.write_text(svg('<path d="M 10 10 L 60 10 L 60 40 L 10 40 L 10 10.3" fill="none" stroke="black"/>'))
    p = run_kerf("info", src)
    assert p.returncode == 0 and "dangling ends: 2" in p.stdout and "0.3 from the nearest other end" in p.stdout
    p = run_kerf("offset", src, "-d", "-1", "-o", out)
    assert p.returncode == 0 and kio.load(out) == []  # an open chain has no inside
    p = run_kerf("offset", src, "-d", "-1", "--close-tol", "0.5", "--tol", "1e-6", "-o", out)
    assert p.returncode == 0, p.stderr
    (inner,) = kio.load(out)
    assert abs(area(inner)) == pytest.approx(48 * 28, rel=1e-9)


def test_chains_are_joined_end_to_end_within_close_tol():
    a = Curve([Bezier([[0, 0], [10, 0]])])
    b = Curve([Bezier([[10.2, 0.1], [10, 9.9]])])
    c = Curve([Bezier([[0, 10], [10, 10]])])  # drawn the other way round
    e = Curve([Bezier([[0, 10.2], [0, 0.1]])])
    ends = dangling_ends([a, b, c, e])
    assert len(ends) == 8
    assert min(g for _, _, _, g, _ in ends) == pytest.approx(0.1, abs=1e-12)
    from kerf.drawing import Drawing, close_gaps

    dr = Drawing([a, b, c, e], ["a", "b", "c", "e"])
    close_gaps(dr, 0.3)
    assert len(dr.chains) == 1 and dr.chains[0].closed and len(dr.chains[0]) == 8  # 4 lines, 4 bridges


# ---- 6. what is not offset is said -----------------------------------------------


def test_svg_text_images_and_hidden_shapes_are_listed(tmp_path):
    src, out = tmp_path / "t.svg", tmp_path / "o.json"
    src.write_text(svg('<rect x="10" y="10" width="20" height="20"/><text id="label" x="5" y="5">A</text>'
                       '<image href="x.png" width="5" height="5"/><circle r="0" cx="3" cy="3"/>'
                       '<g style="display:none"><rect width="3" height="3"/></g>'
                       '<path d="M0 0h24v24H0z" stroke="none" fill="none"/>'))
    p = run_kerf("offset", src, "-d", "1", "-o", out)
    assert p.returncode == 0, p.stderr
    line = next(ln for ln in p.stdout.splitlines() if "not offset" in ln)
    for word in ("5 elements", "1 text: text #1 (id 'label')", "1 image", "zero-size", "display:none",
                 "invisible"):
        assert word in line, line
    assert len(kio.load(out)) == 1


def test_svg_fonts_are_refused_by_name(tmp_path):
    src = tmp_path / "f.svg"
    src.write_text('<svg xmlns="http://www.w3.org/2000/svg"><defs><font><glyph d="M 0 0 L 1 1 L 1 0 Z"/>'
                   "</font></defs></svg>")
    p = run_kerf("offset", src, "-d", "1", "-o", tmp_path / "o.json")
    assert p.returncode == 2 and "SVG font" in p.stderr


# ---- the checker itself ------------------------------------------------------------


def test_the_checker_finds_each_kind_of_wrong_offset():
    sq = Curve([Bezier([[0, 0], [10, 0]]), Bezier([[10, 0], [10, 10]]), Bezier([[10, 10], [0, 10]]),
                Bezier([[0, 10], [0, 0]])], closed=True)
    hole = Curve([Bezier([[3, 3], [3, 7]]), Bezier([[3, 7], [7, 7]]), Bezier([[7, 7], [7, 3]]),
                  Bezier([[7, 3], [3, 3]])], closed=True)
    tol = 1e-4
    good = kerf.offset_region([sq, hole], 1.0, tol=tol)
    assert check_against_reference([sq, hole], good, 1.0, tol) == []
    outer = max(good, key=lambda c: abs(area(c)))
    # the hole grown instead of shrunk: right distance, wrong side
    wrong_side = [outer] + kerf.offset_region([hole], 1.0, tol=tol)
    assert any(f.startswith("outside") for f in check_against_reference([sq, hole], wrong_side, 1.0, tol))
    # a loop lost
    assert any(f.startswith("covered") for f in check_against_reference([sq, hole], [outer], 1.0, tol))
    # off by 2 tol
    moved = kerf.offset_region([sq, hole], 1.0 + 2 * tol, tol=tol)
    assert any(f.startswith("distance") for f in check_against_reference([sq, hole], moved, 1.0, tol))
    # an open piece
    cut = [Curve(outer.segments[:-1])] + [c for c in good if c is not outer]
    assert any(f.startswith("closed") for f in check_against_reference([sq, hole], cut, 1.0, tol))


@pytest.mark.parametrize("delta", [2e-3, 4e-3])
def test_a_small_hole_among_three_offsets_is_kept(delta):
    # three unit circles on a triangle, grown until the spot in the middle is
    # delta short of being covered: a hole of a few tol that the trimming
    # took for a swallowtail's remnant (smaller than the chaining distance)
    from kerf.arcs import circle_arc

    rc = 10.0 / math.sqrt(3.0)
    cs = [Curve(circle_arc(np.array([rc * math.cos(a), rc * math.sin(a)]), 1.0, 0.0, 2 * math.pi), closed=True)
          for a in (math.pi / 2, math.pi / 2 + 2 * math.pi / 3, math.pi / 2 + 4 * math.pi / 3)]
    d, tol = rc - 1.0 - delta, 1e-3
    out = kerf.offset_region(cs, d, tol=tol)
    assert len(out) == 2
    assert check_against_reference(cs, out, d, tol) == []


def test_fine_polylines_are_simplified_within_a_twentieth_of_tol():
    # a circle exported as 6 000 chords: Douglas-Peucker within 0.05 tol
    # leaves a few dozen, every dropped vertex within that of the rest, and
    # the offset (the kernel getting 0.95 tol) within tol of the exact one
    from kerf.drawing import SIMPLIFY_REL, simplify_lines

    t = np.linspace(0.0, 2 * math.pi, 6001)[:-1]
    pts = np.c_[3 * np.cos(t), 3 * np.sin(t)]
    ring = Curve([Bezier([pts[i], pts[(i + 1) % len(pts)]]) for i in range(len(pts))], closed=True)
    tol = 0.01
    eps = SIMPLIFY_REL * tol
    s = simplify_lines(ring, eps)
    assert s.closed and 100 < len(s) < 400  # (a chord of sagitta 5e-4 on radius 3 spans 2 acos(1 - 5e-4 / 3) rad)
    import shapely

    simple = shapely.LinearRing([sg.points[0] for sg in s.segments])
    assert max(simple.distance(shapely.Point(p)) for p in pts) <= eps * (1 + 1e-9)
    for d in (6.0, -1.0):
        out = offset_drawing([ring], d, tol=tol)
        assert check_against_reference([ring], out, d, tol) == []
    # curved segments and short runs are left alone
    assert simplify_lines(blob([[0, 0], [3, 5], [9, 0.7], [10, 0]]), eps).segments[0].degree == 3


# ---- spikes, lines drawn there and back, dots smaller than tol ------------------


def test_a_closed_path_drawn_there_and_back_is_a_line(tmp_path):
    # "M a L b L a Z": closed, but it runs back along itself and bounds
    # nothing (an icon's `l-.087.065z`, a plotter's stroke drawn twice): it
    # is read as the line it is, outlined at d > 0 and left out at d < 0
    src = tmp_path / "flat.svg"
    src.write_text(svg('<rect x="10" y="10" width="30" height="30"/>'
                       '<path d="M 60 20 L 90 35 L 60 20 Z" fill="none" stroke="black"/>'))
    dr = read_drawing(src)
    assert [c.closed for c in dr.chains] == [True, False]
    assert any("runs back along itself" in n for n in dr.notes)
    assert_offsets(dr.chains, ((1.0, 2), (-1.0, 1)), 1e-3)


def test_a_spike_on_a_hole_is_no_part_of_the_region(tmp_path):
    # a hole whose closing segment overshoots its start by 0.8 tol and comes
    # back (`V 4.673 Z` where the path began at 4.674): every such file left
    # an open piece at d < 0 and failed with exit 1
    src, out = tmp_path / "spike.svg", tmp_path / "o.json"
    src.write_text(svg('<path d="M 0 0 H 40 V 40 H 0 Z M 10 10.001 H 30 V 30 H 10 V 10 Z"/>'))
    for d in (0.5, -0.5):
        p = run_kerf("offset", src, "-d", str(d), "--tol", "1.25e-3", "-o", out)
        assert p.returncode == 0, p.stderr
        loops = kio.load(out)
        assert len(loops) == 2 and all(c.closed for c in loops)


def test_a_dot_with_a_short_closing_line_keeps_its_shrunk_offset(tmp_path):
    # a halftone dot: an arc the long way round and a closing line of 0.02
    # tol; shrunk to a circle of radius 0.07 tol.  The line, merged into the
    # arc (merge_short), made the dot's offset vanish
    src, out = tmp_path / "dot.svg", tmp_path / "o.json"
    r, tol = 0.6, 0.01
    src.write_text(svg(f'<path d="M 50,30 a {r} {r} 0 1 0 0.0002 0 Z"/>'))
    dr = read_drawing(src)
    d = -(r - 7e-4)
    p = run_kerf("offset", src, "-d", repr(d), "--tol", repr(tol), "-o", out)
    assert p.returncode == 0, p.stderr
    loops = kio.load(out)
    assert len(loops) == 1 and check_against_reference(dr.chains, loops, d, tol) == []


def test_merge_short_moves_no_point_by_more_than_eps():
    from kerf.drawing import merge_short

    c = Curve([Bezier([[0, 0], [5, 4], [10, 0]]), Bezier([[10, 0], [10.0004, 0]]),
               Bezier([[10.0004, 0], [10.0004, -5]]), Bezier([[10.0004, -5], [0, 0]])], closed=True)
    m = merge_short(c, 1e-3)
    assert len(m) == 3 and m.closed and np.allclose(m.segments[1].points[0], [10, 0])
    # a run of chords each shorter than eps is not collapsed beyond eps
    t = np.linspace(0.0, 2 * math.pi, 6001)[:-1]
    pts = np.c_[3 * np.cos(t), 3 * np.sin(t)]
    ring = Curve([Bezier([pts[i], pts[(i + 1) % len(pts)]]) for i in range(len(pts))], closed=True)
    m = merge_short(ring, 0.01)
    kept = np.array([sg.points[0] for sg in m.segments])
    gaps = np.linalg.norm(np.diff(np.vstack([kept, kept[:1]]), axis=0), axis=1)
    assert len(m) > 1000 and gaps.max() <= 0.01 + 2 * 3 * 2 * math.pi / 6000


def test_a_square_drawn_twice_with_its_transform_rounded_apart_is_offset_once(tmp_path):
    # two copies of one square whose transforms differ in the 7th digit
    # (1.6e-6 of the drawing apart): they crossed, and their union failed;
    # within 1e-5 of the size they are one chain, with a note
    src = tmp_path / "twice.svg"
    src.write_text(svg('<rect x="10" y="10" width="30" height="30" transform="matrix(1.0000013 0 0 1.0000013 0 0)"/>'
                       '<rect x="10" y="10" width="30" height="30" transform="matrix(1.0000026 0 0 1.0000026 0 0.0002)"/>'
                       '<path d="M 10 10 L 40 40" fill="none" stroke="black"/>'))
    dr = read_drawing(src)
    assert sum(c.closed for c in dr.chains) == 1 and any("repeats" in n for n in dr.notes)
    assert_offsets(dr.chains, ((1.0, 1),), 1e-3)


def test_squares_of_a_grid_sharing_edges_rounded_apart_are_offset_as_their_union(tmp_path):
    # a QR code drawn as separate squares inside a frame's hole, each with
    # its own transform: shared edges 1e-8 apart; the squares on the hole's
    # edge merge with the frame.  Each square was shrunk alone, and the
    # frame's shrunk boundary had arcs where it should be straight
    cells = "".join(f'<rect x="{x}" y="{y}" width="1" height="1" transform="matrix(1 0 0 1 {k * 1e-8} 0)"/>'
                    for k, (x, y) in enumerate([(10, 10), (11, 10), (12, 10), (10, 11), (12, 11), (10, 19), (11, 19)]))
    src = tmp_path / "grid.svg"
    src.write_text(svg('<path d="M 0 0 H 30 V 30 H 0 Z M 10 10 H 20 V 20 H 10 Z" fill-rule="evenodd"/>' + cells))
    assert_offsets(read_drawing(src).chains, ((-0.3, 2), (0.3, 2)), 1e-3)


def test_a_slit_crossing_its_hole_by_less_than_tol_is_a_shape_inside_it(tmp_path):
    # a pen nib's slit drawn from the hole's tip, out of the hole by 0.2 tol
    # along its last stretch: it was read as a hole in the hole and lost
    src = tmp_path / "nib.svg"
    src.write_text(svg('<path d="M 0 0 H 40 V 40 H 0 Z M 10 10 V 30 H 30 V 10 Z '
                       'M 20 9.9998 L 25 20 L 20 25 L 15 20 Z" fill-rule="evenodd"/>'))
    assert_offsets(read_drawing(src).chains, ((-0.5, 3), (0.5, 2)), 1e-3)


def test_the_checkers_region_follows_kerfs_rules():
    import shapely

    tol = 1e-3
    # a pentagram bounds the points it winds about, its pentagon (winding
    # 2) too: ten triangles (centre, outer corner, inner corner); the parity
    # make_valid takes would leave the pentagon out
    k = np.arange(6) * 4 * math.pi / 5
    star = np.c_[np.sin(k), np.cos(k)]
    r_in = math.cos(2 * math.pi / 5) / math.cos(math.pi / 5)
    reg = offset_check.region_of(shapely, [star], tol)
    assert abs(reg.area - 5 * r_in * math.sin(math.pi / 5)) < 1e-12
    # squares 1e-8 apart are one set
    a = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]], float)
    assert len(shapely.get_parts(offset_check.region_of(shapely, [a, a + [1 + 1e-8, 0]], tol))) == 1
    # a diamond in a square, its corners on the square's edges, one 1e-12
    # outside: a hole in it, not a shape crossing it
    square = 2 * a
    diamond = np.array([[1, -1e-12], [2, 1], [1, 2], [0, 1], [1, -1e-12]])
    assert abs(offset_check.region_of(shapely, [square, diamond], tol).area - 2.0) < 1e-9
    # a circle inside the lens of two overlapping squares crosses nothing
    # and is nested anew among their union's boundary: a hole in it
    # (sum-of-roles alone read it as a shape in two shapes)
    t = np.linspace(0, 2 * math.pi, 65)
    disc = np.c_[1.5 + 0.2 * np.cos(t), 0.5 + 0.2 * np.sin(t)]
    reg = offset_check.region_of(shapely, [square, square + [1, -1], disc], tol)
    assert abs(reg.area - (7.0 - shapely.Polygon(disc).area)) < 1e-9
    # a hole sharing three edges with its shape (a floor plan's garage
    # drawn against the house's outline), and a hole crossing it: rings
    # that share a stretch are cut there as crossing ones are, so the shape
    # is in the union with the two (taken alone and nested anew, its edges
    # along the hole would have been counted twice: the whole square)
    hole = np.array([[0, 0], [10, 0], [10, 4], [0, 4], [0, 0]], float)
    notch = np.array([[4, 3], [6, 3], [6, 5], [4, 5], [4, 3]], float)
    reg = offset_check.region_of(shapely, [10 * a, hole, notch], tol)
    assert abs(reg.area - (60.0 - 2.0)) < 1e-9


def test_holes_sharing_a_wall_are_one_hole_next_to_an_open_line(tmp_path):
    # two slots of a laser-cut plate sharing a wall of no width, and a line
    # drawn along the plate: with an open chain in the group the union of
    # the crossing loops was not read, and the grown plate kept the wall
    # (two remnants of the slots instead of one)
    src = tmp_path / "slots.svg"
    src.write_text(svg('<path d="M 0 0 H 60 V 30 H 0 Z M 10 10 H 30 V 20 H 10 Z"/>'
                       '<path d="M 30 10 H 50 V 20 H 30 Z"/>'
                       '<path d="M 0 32 H 60" fill="none" stroke="black"/>'))
    assert_offsets(read_drawing(src).chains, ((4.0, 2),), 1e-3)


@pytest.mark.parametrize("jog", [2e-4, 5e-4, 2e-3])
def test_a_closing_jog_shorter_than_tol_on_a_slanted_side_closes(tmp_path, jog):
    # a path that starts where a corner's curve begins and comes back to it
    # along a slanted side that ends `jog` beside the start (`l .792 -1.848 Z`
    # of an icon): the Z is a segment shorter than tol across the side's
    # direction.  Its offset's joins leave a piece of the side's offset as a
    # spur at the chain's start and a rounding-level loop at the other jog;
    # the chain took that loop's fork and the result had one open piece
    # (exit 1) at d = -0.3, tol 1e-3 for jogs of 2e-4 and 5e-4
    src = tmp_path / "jog.svg"
    src.write_text(svg(f'<path d="M {14 - jog} 29.333 c 0.8 1.8667 2.5 2.667 4.5 2.667 H 30 '
                       f'c 2 0 3.7 -0.8 4.5 -2.667 L 38 20 c 0.4 -1 -0.5 -2 -1.5 -2 H 11.5 '
                       f'c -1 0 -1.9 1 -1.5 2 L 14 29.333 Z"/>'))
    dr = read_drawing(src)
    for d in (0.1, 0.378, -0.1, -0.3):
        for tol in (1e-4, 1e-3):
            out = offset_drawing(dr.chains, d, tol=tol)
            assert len(out) == 1 and out[0].closed, (d, tol)
            assert check_against_reference(dr.chains, out, d, tol) == [], (d, tol)
