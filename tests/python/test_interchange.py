"""SVG, DXF and G-code in and out: oracles, round trips, measured G-code, bad files."""

import math
import pickle

import numpy as np
import pytest

import kerf
from kerf import arcs
from kerf import io as kio

svgelements = pytest.importorskip("svgelements")
ezdxf = pytest.importorskip("ezdxf")
pygcode = pytest.importorskip("pygcode")

from kerf.dxf import DXFError, load_dxf, save_dxf  # noqa: E402
from kerf.gcode import GcodeOptions, pocket_passes, polyline_moves, toolpath  # noqa: E402
from kerf.svg import SVGError, load_svg, save_svg  # noqa: E402

# every path command, relative and absolute, transforms and the basic shapes
SVG_ALL = """<svg xmlns="http://www.w3.org/2000/svg" width="120mm" height="60mm" viewBox="0 0 240 120">
  <path id="cmds" d="M 10 10 L 30 10 H 40 V 20 h 5 v 5 l 5 5 C 60 30 60 50 50 50 S 40 60 30 55
                     Q 20 50 15 40 T 10 25 A 8 5 20 0 1 12 15 a 3 3 0 1 0 -2 -5 Z"/>
  <path id="rel" d="m 70 10 c 10 0 10 10 20 10 s 10 10 0 10 q -5 0 -10 -5 t -10 -5 z"/>
  <rect id="r" x="100" y="10" width="40" height="30" rx="6" ry="4"/>
  <circle id="c" cx="170" cy="30" r="15"/>
  <ellipse id="e" cx="210" cy="30" rx="20" ry="10" transform="rotate(15 210 30)"/>
  <polygon id="pg" points="10,80 40,70 50,100 20,110"/>
  <polyline id="pl" points="70,80 90,90 110,80"/>
  <line id="ln" x1="120" y1="80" x2="150" y2="100"/>
  <g transform="translate(160 70) scale(1.5) skewX(10)"><path id="g" d="M 0 0 h 20 v 20 h -20 z"/></g>
</svg>"""


def _size(curves):
    lo = np.min([c.bbox()[0] for c in curves], axis=0)
    hi = np.max([c.bbox()[1] for c in curves], axis=0)
    return float(np.hypot(*(hi - lo)))


def _same(a_list, b_list, tol):
    """Chains pairwise equal within tol (same segment kinds, sampled points)."""
    assert len(a_list) == len(b_list)
    worst = 0.0
    for a, b in zip(a_list, b_list):
        assert len(a) == len(b) and a.closed == b.closed
        for s, t in zip(a.segments, b.segments):
            assert s.degree == t.degree and (s.weights is None) == (t.weights is None)
            assert (arcs.conic_of(s) is None) == (arcs.conic_of(t) is None)
            u = np.linspace(0, 1, 17)
            worst = max(worst, float(np.abs(s.eval(u) - t.eval(u)).max()))
    assert worst <= tol, worst
    return worst


def test_svg_reads_every_command_and_shape_exactly():
    cs = load_svg(SVG_ALL)
    assert len(cs) == 9
    assert [c.closed for c in cs] == [True, True, True, True, True, True, False, False, True]
    # 0.5 mm per user unit: the circle r = 15 is an exact arc of 7.5 mm about (85, -15)
    circ = cs[3]
    for s in circ.segments:
        k = arcs.circle_of(s)
        assert k is not None
        assert k[1] == pytest.approx(7.5, abs=1e-12)
        assert np.allclose(k[0], [85.0, -15.0], atol=1e-12)
    # the rounded rectangle: 4 elliptical corner arcs (rx 3 mm, ry 2 mm) and 4 lines
    rect = cs[2]
    corners = [arcs.conic_of(s) for s in rect.segments if s.weights is not None]
    assert len(corners) == 4
    for c, u, v, t0, sweep in corners:
        rx, ry, _ = arcs.ellipse_axes(u, v)
        assert (rx, ry) == (pytest.approx(3.0, abs=1e-12), pytest.approx(2.0, abs=1e-12))
    # the rotated ellipse keeps its axes
    for s in cs[4].segments:
        rx, ry, rot = arcs.ellipse_axes(*arcs.conic_of(s)[1:3])
        assert (rx, ry) == (pytest.approx(10.0, abs=1e-12), pytest.approx(5.0, abs=1e-12))
    # curves are not flattened: the path keeps its cubics and quadratics
    kinds = {(s.degree, s.weights is not None) for s in cs[0].segments}
    assert {(1, False), (2, False), (3, False), (2, True)} <= kinds
    # S and T reflect the previous control point: C1 at those joints
    for c in (cs[0], cs[1]):
        for j in range(len(c) - 1):
            a, b = c.segments[j], c.segments[j + 1]
            if b.weights is None and b.degree in (2, 3) and a.weights is None and a.degree == b.degree:
                ta = a.points[-1] - a.points[-2]
                tb = b.points[1] - b.points[0]
                assert abs(ta[0] * tb[1] - ta[1] * tb[0]) <= 1e-9 * np.linalg.norm(ta) * np.linalg.norm(tb)


@pytest.mark.parametrize("width, vb, mm", [("2in", "0 0 2 1", 25.4), ("10cm", "0 0 10 5", 10.0),
                                           ("72pt", "0 0 72 36", 25.4 / 72), ("96px", "0 0 96 48", 25.4 / 96),
                                           ("96", "0 0 96 48", 25.4 / 96), ("50mm", "-5 -5 100 50", 0.5)])
def test_svg_units_become_millimetres(width, vb, mm):
    x0, y0 = (float(v) for v in vb.split()[:2])
    svg = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" viewBox="{vb}">'
           f'<path d="M {x0 + 1} {y0 + 0.5} L {x0 + 2} {y0 + 0.5}"/></svg>')
    (c,) = load_svg(svg)
    p = c.segments[0].points
    assert np.allclose(p, [[(x0 + 1) * mm, -(y0 + 0.5) * mm], [(x0 + 2) * mm, -(y0 + 0.5) * mm]], rtol=1e-13)


def test_svg_round_trip_preserves_geometry_and_arcs(tmp_path):
    cs = load_svg(SVG_ALL)
    out = tmp_path / "rt.svg"
    save_svg(out, cs)
    text = out.read_text()
    assert "mm" in text and "units: millimetres" in text
    assert text.count(" A ") >= 12  # arcs written as arcs
    cs2 = load_svg(out)
    _same(cs, cs2, 1e-9 * _size(cs))


def test_svg_writes_offsets_exactly_or_within_tol(tmp_path):
    # a rational cubic (from `auto`) has no SVG command: cubics within tol
    c = kerf.Curve([kerf.Bezier([[0, 0], [10, 20], [30, -10], [40, 10]])])
    r = c.offset(2.0, tol=1e-4).curve
    assert any(s.weights is not None and arcs.conic_of(s) is None for s in r.segments)
    out = tmp_path / "o.svg"
    save_svg(out, [r], tol=1e-6)
    (back,) = load_svg(out)
    worst = max(r.nearest(q)[2] for s in back.segments for q in s.eval(np.linspace(0, 1, 9)))
    assert worst <= 1e-6


def _dxf_all(path, units=4):
    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = units
    msp = doc.modelspace()
    msp.add_line((0, 0), (10, 0))
    msp.add_arc((10, 5), 5, -90, 90)
    msp.add_line((10, 10), (0, 10))
    msp.add_line((0, 10), (0, 0))
    msp.add_circle((30, 5), 3)
    msp.add_lwpolyline([(40, 0, 0.5), (50, 0, 0), (50, 10, -0.3), (40, 10, 0)], format="xyb", close=True)
    msp.add_ellipse((70, 5), major_axis=(6, 2, 0), ratio=0.4, start_param=0.3, end_param=4.0)
    msp.add_open_spline([(80, 0, 0), (85, 8, 0), (90, -3, 0), (95, 4, 0), (100, 0, 0)], degree=3)
    msp.add_rational_spline([(110, 0, 0), (115, 8, 0), (120, 0, 0), (125, 3, 0)], [1, 0.5, 2, 1], degree=2)
    doc.saveas(path)


def test_dxf_reads_every_entity_exactly(tmp_path):
    _dxf_all(tmp_path / "in.dxf")
    cs = load_dxf(tmp_path / "in.dxf")
    assert len(cs) == 6
    closed = [c for c in cs if c.closed]
    assert len(closed) == 3  # the joined LINE/ARC loop, the CIRCLE, the closed LWPOLYLINE
    # the joined loop: its arc is exact, radius 5 about (10, 5)
    loop = next(c for c in closed if np.allclose(np.concatenate(c.bbox()), [0, 0, 15, 10]))
    ks = [arcs.circle_of(s) for s in loop.segments if s.weights is not None]
    assert ks and all(k[1] == pytest.approx(5.0, abs=1e-12) and np.allclose(k[0], [10, 5]) for k in ks)
    # a bulge of 0.5 is a counter-clockwise arc of 4 atan(0.5)
    poly = next(c for c in closed if np.allclose(c.segments[0].points[0], [40, 0]))
    k = arcs.circle_of(poly.segments[0])
    total = sum(arcs.circle_of(s)[3] for s in poly.segments if arcs.circle_of(s) is not None and s.points[0][1] < 1)
    assert k is not None and total == pytest.approx(4 * math.atan(0.5), abs=1e-12)
    # the spline keeps its NURBS geometry
    spl = next(c for c in cs if np.allclose(c.segments[0].points[0], [80, 0]))
    bs = kerf.BSpline(3, [0, 0, 0, 0, 0.5, 1, 1, 1, 1], [[80, 0], [85, 8], [90, -3], [95, 4], [100, 0]])
    for t in np.linspace(0, 1, 11):
        assert spl.nearest(bs.eval(t))[2] < 1e-12


def test_dxf_units_inches(tmp_path):
    _dxf_all(tmp_path / "in.dxf", units=1)
    cs = load_dxf(tmp_path / "in.dxf")
    circ = next(c for c in cs if c.closed and len(c) == 4 and all(s.weights is not None for s in c.segments))
    assert arcs.circle_of(circ.segments[0])[1] == pytest.approx(3 * 25.4, abs=1e-11)


def test_dxf_round_trip_preserves_geometry_and_arcs(tmp_path):
    _dxf_all(tmp_path / "in.dxf")
    cs = load_dxf(tmp_path / "in.dxf")
    save_dxf(tmp_path / "out.dxf", cs)
    doc = ezdxf.readfile(tmp_path / "out.dxf")
    assert doc.header["$INSUNITS"] == 4
    kinds = {e.dxftype() for e in doc.modelspace()}
    assert {"LINE", "ARC", "ELLIPSE", "SPLINE"} <= kinds
    cs2 = load_dxf(tmp_path / "out.dxf")
    size = _size(cs)
    assert len(cs2) == len(cs)
    for a in cs:
        # the same chain (entities may come back in another order or direction)
        b = min(cs2, key=lambda c: float(np.abs(np.asarray(c.bbox()) - np.asarray(a.bbox())).max()))
        assert a.closed == b.closed
        pts = np.vstack([s.eval(np.linspace(0, 1, 9)) for s in a.segments])
        assert max(b.nearest(q)[2] for q in pts) <= 1e-9 * size
        pts = np.vstack([s.eval(np.linspace(0, 1, 9)) for s in b.segments])
        assert max(a.nearest(q)[2] for q in pts) <= 1e-9 * size
        # arcs stay arcs
        assert (sum(arcs.conic_of(s) is not None for s in a.segments) > 0) == \
            (sum(arcs.conic_of(s) is not None for s in b.segments) > 0)


def _run_gcode(text):
    """Parse with pygcode; the cutting moves as kerf.arcs primitives (lead
    moves marked by their comment are returned apart), the words seen."""
    pos = np.zeros(2)
    z = 0.0
    cuts, leads, seen = [], [], set()
    for raw in text.splitlines():
        line = pygcode.Line(raw)
        for g in line.block.gcodes:
            w = str(g.word)
            seen.add(w)
            p = g.get_param_dict()
            if w in ("G00", "G01", "G02", "G03"):
                nxt = np.array([p.get("X", pos[0]), p.get("Y", pos[1])], dtype=float)
                z = p.get("Z", z)
                if w == "G01" and "Z" not in p and z < 0:
                    prim = arcs.Line(pos, nxt)
                elif w in ("G02", "G03"):
                    prim = arcs.Arc(pos, nxt, pos + np.array([p["I"], p["J"]]), w == "G03")
                    # the centre is equidistant from both ends
                    assert abs(np.linalg.norm(prim.c - pos) - np.linalg.norm(prim.c - nxt)) < 1e-5
                else:
                    prim = None
                if prim is not None:
                    (leads if line.comment and "lead" in str(line.comment) else cuts).append(prim)
                pos = nxt
    return cuts, leads, seen


def _gallery_part():
    # a plate with a rounded outline and two holes (one circular, one a slot)
    outer = kerf.Curve([*arcs.circle_arc([0, 0], 5, math.pi, math.pi / 2),
                        kerf.Bezier([[0, -5], [40, -5]]), *arcs.circle_arc([40, 0], 5, -math.pi / 2, math.pi / 2),
                        kerf.Bezier([[45, 0], [45, 20]]),
                        kerf.Bezier([[45, 20], [35, 35], [10, 30], [-5, 20]]), kerf.Bezier([[-5, 20], [-5, 0]])],
                       closed=True)
    hole = kerf.Curve(arcs.circle_arc([10, 10], 4, 0, 2 * math.pi), closed=True)
    slot = kerf.Curve([kerf.Bezier([[25, 6], [35, 6]]), *arcs.circle_arc([35, 10], 4, -math.pi / 2, math.pi),
                       kerf.Bezier([[35, 14], [25, 14]]), *arcs.circle_arc([25, 10], 4, math.pi / 2, math.pi)],
                      closed=True)
    return [outer, hole, slot]


def _snap_closed(c):
    segs = list(c.segments)
    segs[-1] = kerf.Bezier([*segs[-1].points[:-1], segs[0].points[0]], segs[-1].weights)
    for k in range(1, len(segs)):
        segs[k] = kerf.Bezier([segs[k - 1].points[-1], *segs[k].points[1:]], segs[k].weights)
    return kerf.Curve(segs, closed=True)


@pytest.mark.parametrize("d, direction", [(3.0, "climb"), (-1.5, "conventional"), (-1.5, "climb")])
def test_gcode_is_parsed_and_follows_the_trimmed_offset(d, direction):
    part = [_snap_closed(c) for c in _gallery_part()]
    tol = 1e-3
    loops = kerf.offset_region(part, d, tol=tol)
    text, st = toolpath([(d, loops)], tol, GcodeOptions(depth=2, step_down=1, lead=2.0, direction=direction),
                        source="test", version=kerf.__version__)
    assert text.startswith("(kerf ")
    cuts, leads, seen = _run_gcode(text)
    assert {"G21", "G90", "G17", "G00", "G01"} <= seen and ("G02" in seen or "G03" in seen)
    assert len(leads) == 2 * len(loops) * 2  # in and out, per loop and depth level
    # every cutting move lies within tol of the trimmed offset ...
    worst = 0.0
    for p in cuts:
        for q in p.points(9):
            worst = max(worst, min(c.nearest(q)[2] for c in loops))
    assert worst <= tol
    # ... and every point of the trimmed offset within tol of a cutting move
    worst = 0.0
    for c in loops:
        for s in c.segments:
            for q in s.eval(np.linspace(0, 1, 9)):
                worst = max(worst, min(p.distance(q) for p in cuts))
    assert worst <= tol
    # exact arcs where the offset is circular: the outline's corner arcs of
    # radius 5 + d, and for d < 0 the grown hole, a circle of radius 4 - d
    radii = [p.radius for p in cuts if isinstance(p, arcs.Arc)]
    assert any(abs(r - (5 + d)) < 1e-6 for r in radii)
    if d < 0:
        assert any(abs(r - (4 - d)) < 1e-6 for r in radii)
    # climb: material on the right of travel (M3); the material is the part
    # for d > 0 (tool outside: clockwise around it), the pocket side else
    a = sum(p.p0[0] * p.p1[1] - p.p1[0] * p.p0[1] for p in cuts[: st["G1"] + st["G2"] + st["G3"]])
    if d > 0:
        # the outer loop dominates the signed area
        assert (a < 0) == (direction == "climb")
    # far fewer moves than a polyline toolpath at the same tolerance
    moves = st["G1"] + st["G2"] + st["G3"]
    poly = sum(polyline_moves(c, tol) for c in loops) * 2 + 4 * len(loops)
    assert moves < poly / 3


def test_pocket_passes_shrink_to_nothing_and_keep_clear_of_islands():
    part = [_snap_closed(c) for c in _gallery_part()]
    passes = pocket_passes(part[:1], 1.0, 1.5, 1e-3)
    ds = [d for d, _ in passes]
    assert ds == sorted(ds) and ds[-1] == -1.0  # innermost first, the wall last
    assert len(passes) >= 5
    assert kerf.offset_region(part[:1], ds[0] - 1.5, tol=1e-3) == []
    # with islands (the hole and the slot stand as islands in the pocket):
    # every ring keeps the tool radius from the wall and from every island,
    # and the rings step by the stepover
    r, step, tol = 1.0, 1.5, 1e-3
    passes = pocket_passes(part, r, step, tol)
    assert len(passes) >= 3
    for d, loops in passes:
        for c in loops:
            for seg in c.segments:
                for q in seg.eval(np.linspace(0, 1, 5)):
                    dist = min(b.nearest(q)[2] for b in part)
                    assert dist == pytest.approx(-d, abs=1.05 * tol)
    # the islands' rings: around the circular hole of radius 4, the first
    # ring is a circle of radius 4 + r
    wall = passes[-1][1]
    assert any(all(arcs.circle_of(s) is not None and abs(arcs.circle_of(s)[1] - (4 + r)) < 1e-9
                   for s in c.segments) for c in wall)


def test_curves_pickle_and_run_under_multiprocessing():
    import multiprocessing as mp

    part = [_snap_closed(c) for c in _gallery_part()]
    back = pickle.loads(pickle.dumps(part))
    assert all(len(a) == len(b) for a, b in zip(part, back))
    ctx = mp.get_context("spawn")
    with ctx.Pool(2) as pool:
        res = pool.starmap(kerf.offset, [(c, 0.5, 1e-4) for c in part])
    for c, r in zip(part, res):
        assert r.curve.control_points == c.offset(0.5, tol=1e-4).curve.control_points


# ---- bad files: a clear message naming file and element, exit 2, nothing written ----------

BAD_SVG = {
    "truncated.svg": '<svg xmlns="http://www.w3.org/2000/svg" width="10mm" viewBox="0 0 10 10"><path d="M 0 0 L',
    "empty.svg": '<svg xmlns="http://www.w3.org/2000/svg" width="10mm" viewBox="0 0 10 10"><path d=""/></svg>',
    "selfclosing.svg": "<svg/>",
    "notsvg.svg": "<html><body/></html>",
    "huge.svg": '<svg xmlns="http://www.w3.org/2000/svg"><path id="far" d="M 0 0 L 1e300 0"/></svg>',
    # (a moveto alone is checked too: kerf.svgpath's reader skipped it at first)
    "hugemove.svg": '<svg xmlns="http://www.w3.org/2000/svg"><path id="far" d="M 0 0 L 1 1 M 1e300 0"/></svg>',
    "badbox.svg": '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 -1 5"><path d="M 0 0 L 1 1"/></svg>',
    "badunit.svg": '<svg xmlns="http://www.w3.org/2000/svg" width="10furlong" viewBox="0 0 1 1">'
                   '<path d="M 0 0 L 1 1"/></svg>',
}
EXPECT = {"truncated.svg": "not well-formed", "empty.svg": "no drawable geometry",
          "selfclosing.svg": "no drawable geometry", "notsvg.svg": "not <svg>", "huge.svg": "id 'far'", "hugemove.svg": "id 'far'",
          "badbox.svg": "viewBox", "badunit.svg": "unknown unit"}


@pytest.mark.parametrize("name", sorted(BAD_SVG))
def test_bad_svg_files(tmp_path, name):
    from test_io_cli import run_kerf

    f = tmp_path / name
    f.write_text(BAD_SVG[name])
    with pytest.raises(SVGError) as e:
        load_svg(f)
    assert name in str(e.value) and EXPECT[name] in str(e.value)
    out = tmp_path / "out.gcode"
    p = run_kerf("offset", f, "-d", "1", "-o", out)
    assert p.returncode == 2, p.stdout + p.stderr
    assert name in p.stderr and EXPECT[name] in p.stderr
    assert not out.exists() and not list(tmp_path.glob("out.gcode*"))


def test_bad_dxf_files(tmp_path):
    from test_io_cli import run_kerf

    doc = ezdxf.new("R2010")
    doc.modelspace().add_text("hello")
    doc.saveas(tmp_path / "text.dxf")
    (tmp_path / "garbage.dxf").write_text("0\nSECTION\n2\nHEADER\nthis is not dxf")
    doc = ezdxf.new("R2010")
    doc.saveas(tmp_path / "empty.dxf")
    doc = ezdxf.new("R2010")
    doc.modelspace().add_line((0, 0), (1e200, 0))
    doc.saveas(tmp_path / "huge.dxf")
    cases = {"text.dxf": "TEXT", "garbage.dxf": "not a readable DXF", "empty.dxf": "no geometry",
             "huge.dxf": "LINE"}
    for name, expect in cases.items():
        with pytest.raises(DXFError) as e:
            load_dxf(tmp_path / name)
        assert name in str(e.value) and expect in str(e.value), str(e.value)
        out = tmp_path / "o.dxf"
        p = run_kerf("offset", tmp_path / name, "-d", "1", "-o", out)
        assert p.returncode == 2 and expect in p.stderr, p.stderr
        assert not out.exists()


def test_cli_formats_by_extension(tmp_path):
    from test_io_cli import run_kerf

    src = tmp_path / "part.svg"
    save_svg(src, [_snap_closed(c) for c in _gallery_part()])
    for ext in (".json", ".svg", ".dxf", ".gcode", ".nc"):
        out = tmp_path / f"o{ext}"
        p = run_kerf("offset", src, "-d", "1.5", "--tol", "1e-3", "-o", out, "--lead", "1")
        assert p.returncode == 0, p.stderr
        assert out.exists()
    assert len(kio.load_any(tmp_path / "o.json")) == len(load_dxf(tmp_path / "o.dxf")) == len(
        load_svg(tmp_path / "o.svg"))
    assert "G-code:" in run_kerf("offset", src, "-d", "1.5", "-o", tmp_path / "p.ngc", "--pocket", "1").stdout
    p = run_kerf("offset", src, "-d", "1.5", "-o", tmp_path / "o.xyz")
    assert p.returncode == 2 and "unknown output format" in p.stderr
    p = run_kerf("info", src)
    assert p.returncode == 0 and "cusp-free offsets" in p.stdout
    p = run_kerf("offset", src, "-d", "1.5", "-o", tmp_path / "bad.gcode", "--feed", "-5")
    assert p.returncode == 2 and "feed" in p.stderr and not (tmp_path / "bad.gcode").exists()
