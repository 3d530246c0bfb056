"""Trimmed offsets through Python and the command line."""

import math
import warnings

import numpy as np
import pytest

import kerf
from kerf import io as kio
from test_drawings import check_against_reference


def arc(cx, cy, R, a0, a1):
    """The arc of radius R about (cx, cy) from angle a0 to a1 (|a1 - a0| < pi)."""
    h, m = 0.5 * (a1 - a0), 0.5 * (a0 + a1)
    r1 = R / math.cos(h)
    return kerf.Bezier([[cx + R * math.cos(a0), cy + R * math.sin(a0)],
                        [cx + r1 * math.cos(m), cy + r1 * math.sin(m)],
                        [cx + R * math.cos(a1), cy + R * math.sin(a1)]], [1, math.cos(h), 1])


def circle(cx, cy, R, ccw=True):
    segs = []
    for k in range(4):
        a0, a1 = k * math.pi / 2, (k + 1) * math.pi / 2
        segs.append(arc(cx, cy, R, a0, a1) if ccw else arc(cx, cy, R, -a0, -a1))
    return kerf.Curve(segs, closed=True)


def area(c):
    t = np.linspace(0, len(c), 20001)
    p = c.eval(t)
    return 0.5 * float(np.sum(p[:-1, 0] * p[1:, 1] - p[1:, 0] * p[:-1, 1]))


@pytest.mark.parametrize("ccw", [True, False])
def test_circle_grows_shrinks_vanishes(ccw):
    c = circle(0, 0, 2, ccw)
    (out,) = kerf.offset_region([c], 0.5, tol=1e-7)
    assert area(out) == pytest.approx(math.pi * 2.5 ** 2, rel=1e-6)
    (inn,) = kerf.offset_region([c], -0.5, tol=1e-7)
    assert area(inn) == pytest.approx(math.pi * 1.5 ** 2, rel=1e-6)
    assert kerf.offset_region([c], -2.5, tol=1e-7) == []


def test_two_circles_merge_and_a_hole_closes():
    a, b = circle(0, 0, 1), circle(3, 0, 1)
    assert len(kerf.offset_region([a, b], 0.4, tol=1e-7)) == 2
    assert len(kerf.offset_region([a, b], 0.8, tol=1e-7)) == 1
    outer, hole = circle(0, 0, 5), circle(0, 0, 1)
    res = kerf.offset_region([outer, hole], 0.5, tol=1e-7)
    assert len(res) == 2
    areas = sorted(area(r) for r in res)
    assert areas[0] == pytest.approx(-math.pi * 0.25, rel=1e-6)  # the hole, clockwise, radius 0.5
    assert areas[1] == pytest.approx(math.pi * 30.25, rel=1e-6)
    assert len(kerf.offset_region([outer, hole], 1.5, tol=1e-7)) == 1


def test_a_hole_touching_its_outer_boundary_stays_a_hole():
    # the hole touches the outer circle at (2, 0), its first point
    outer, hole = circle(0, 0, 2), circle(1, 0, 1)
    res = kerf.offset_region([outer, hole], 0.2, tol=1e-7)
    areas = sorted(area(r) for r in res)
    assert areas == pytest.approx([-math.pi * 0.8 ** 2, math.pi * 2.2 ** 2], rel=1e-6)
    # two unit circles 3 apart: offsets touch at d = 0.5 and merge past it,
    # with no loop left of the lens where they overlap by less than tol
    a, b = circle(0, 0, 1), circle(3, 0, 1)
    assert len(kerf.offset_region([a, b], 0.5 - 3e-5, tol=1e-4)) == 2
    assert len(kerf.offset_region([a, b], 0.5 + 3e-5, tol=1e-4)) == 1


def test_joins():
    sq = kerf.Curve([kerf.Bezier([[0, 0], [4, 0]]), kerf.Bezier([[4, 0], [4, 4]]),
                     kerf.Bezier([[4, 4], [0, 4]]), kerf.Bezier([[0, 4], [0, 0]])], closed=True)
    expect = {"round": 24 + math.pi / 4, "miter": 25.0, "bevel": 24.5}
    for join, a in expect.items():
        (r,) = kerf.offset_region([sq], 0.5, tol=1e-8, join=join)
        assert area(r) == pytest.approx(a, rel=1e-6), join
    with pytest.raises(kerf.InvalidArgumentError):
        kerf.offset_region([sq], 0.5, join="nonsense")


def test_miter_and_bevel_joins_past_the_curvature_radius_close():
    # a crescent: arcs of radius 2 about the origin and 1.7 about (0, yc),
    # tips (-+1.6, 1.2); grown by 2, more than the inner radius, its bevel
    # joins leave the fan of the inner arc's normals beyond their centre
    # standing out, its top at (0, yc + 0.3)
    yc = 1.2 + math.sqrt(0.33)
    a0, b0, b1 = math.atan2(1.2 - yc, 1.6), math.atan2(1.2, -1.6), math.atan2(1.2, 1.6) + 2 * math.pi
    a1 = -math.pi - a0
    segs = [arc(0, 0, 2, b0 + k * (b1 - b0) / 4, b0 + (k + 1) * (b1 - b0) / 4) for k in range(4)]
    segs += [arc(0, yc, 1.7, a0 + k * (a1 - a0) / 2, a0 + (k + 1) * (a1 - a0) / 2) for k in range(2)]
    crescent = kerf.Curve(segs, closed=True)
    areas = {}
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # closed: no "open chains" warning
        for join in ("round", "miter", "bevel"):
            (r,) = kerf.offset_region([crescent], 2.0, tol=1e-6, join=join)
            assert r.closed
            areas[join] = area(r)
            if join == "bevel":
                assert r.nearest([0, yc + 0.3])[2] < 1e-6
    # bevels cut the round joins' discs, miters grow past them
    assert areas["bevel"] < areas["round"] < areas["miter"]


def test_bevel_joins_next_to_elliptic_arcs_close():
    # the same with ellipse arcs (SVG's arcs are elliptic): the outer
    # x^2/2.4^2 + y^2/2^2 = 1, the inner with semi-axes 1.9, 1.2 about
    # (0, 1.3), meeting at the tips; the inner arc's radius of curvature runs
    # from 3 at its bottom (0, 0.1) to 0.76, so its offset runs backwards
    # next to the tips for d from 0.8 on, and its evolute bounds the band
    from kerf.arcs import ellipse_arc

    def f(t):
        x, y = 1.9 * math.cos(t), 1.3 + 1.2 * math.sin(t)
        return x * x / 2.4 ** 2 + y * y / 4 - 1

    lo, hi = -math.pi / 2, 0.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < 0 else (lo, mid)
    t1 = 0.5 * (lo + hi)
    x, y = 1.9 * math.cos(t1), 1.3 + 1.2 * math.sin(t1)
    s0, s1 = math.atan2(y / 2, -x / 2.4), math.atan2(y / 2, x / 2.4) + 2 * math.pi
    segs = ellipse_arc([0, 0], [2.4, 0], [0, 2], s0, s1 - s0)
    segs += ellipse_arc([0, 1.3], [1.9, 0], [0, 1.2], t1, -math.pi - 2 * t1)
    crescent = kerf.Curve(segs, closed=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # closed: no "open chains" warning
        for d in (0.8, 2.0, 2.6):
            areas = {}
            for join in ("round", "miter", "bevel"):
                (r,) = kerf.offset_region([crescent], d, tol=1e-6, join=join)
                assert r.closed
                areas[join] = area(r)
                if join == "bevel":
                    # the offset of the inner arc's bottom vertex bounds the
                    # top (the round joins' discs about the tips and the
                    # miters reach over it at larger d)
                    assert r.nearest([0, 0.1 + d])[2] < 1e-6
            assert areas["bevel"] < areas["round"] < areas["miter"]


def test_crossing_input_loops_are_offset_as_their_union():
    # overlapping circles bound the union of their discs: grown, one loop of
    # the grown union's area; shrunk by 0.3, one loop of arcs of radius 0.7
    # about the centres and 0.3 about the crossings (0.6, +-0.8)
    t = math.atan2(0.8, 0.6)

    def arc_area(cx, cy, R, a0, a1):
        return 0.5 * (R * R * (a1 - a0) + R * (cx * (math.sin(a1) - math.sin(a0)) - cy * (math.cos(a1) - math.cos(a0))))

    shrunk = (arc_area(0, 0, 0.7, t, 2 * math.pi - t) + arc_area(0.6, -0.8, 0.3, math.pi - t, t)
              + arc_area(1.2, 0, 0.7, t - math.pi, math.pi - t) + arc_area(0.6, 0.8, 0.3, -t, t - math.pi))
    grown = 2 * math.pi * 1.69 - (2 * 1.69 * math.acos(0.6 / 1.3) - 0.6 * math.sqrt(4 * 1.69 - 1.44))
    for ccw in (True, False):
        a, b = circle(0, 0, 1), circle(1.2, 0, 1, ccw)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            (g,) = kerf.offset_region([a, b], 0.3, tol=1e-6)
            (s,) = kerf.offset_region([a, b], -0.3, tol=1e-6)
        assert g.closed and s.closed
        assert area(g) == pytest.approx(grown, rel=1e-6)
        assert area(s) == pytest.approx(shrunk, rel=1e-6)
        assert s.nearest([0.6, 0.5])[2] < 1e-6  # the corner arc's lowest point


def test_loops_crossing_at_shared_corners_are_offset_as_their_union():
    # a kite sharing the corners (0, 0) and (2, 2) with the square [0, 2]^2,
    # inside it between them and outside back: their union is the convex
    # quadrilateral Q = (0, 0), (2, 0), (2, 2), (-2, 4).  Grown by d its
    # area is Steiner's A + P d + pi d^2; shrunk, the polygon of its edges
    # moved in by d.
    def poly(p):
        return kerf.Curve([kerf.Bezier([p[i], p[(i + 1) % len(p)]]) for i in range(len(p))], closed=True)

    q = np.array([[0, 0], [2, 0], [2, 2], [-2, 4]], dtype=float)
    e = np.roll(q, -1, axis=0) - q
    shoelace = lambda v: 0.5 * float(np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1]))
    per = float(np.sum(np.hypot(e[:, 0], e[:, 1])))
    nrm = np.stack([-e[:, 1], e[:, 0]], axis=1) / np.hypot(e[:, 0], e[:, 1])[:, None]  # inward (Q counter-clockwise)
    inner = []
    for k in range(4):  # moved edges k - 1 and k meet at the new corner k
        a0, a1 = q[k - 1] + 0.1 * nrm[k - 1], q[k] + 0.1 * nrm[k]
        t = np.linalg.solve(np.stack([e[k - 1], -e[k]], axis=1), a1 - a0)[0]
        inner.append(a0 + t * e[k - 1])
    for kite in ([[0, 0], [1.8, 0.2], [2, 2], [-2, 4]], [[-2, 4], [2, 2], [1.8, 0.2], [0, 0]]):
        square, k = poly([[0, 0], [2, 0], [2, 2], [0, 2]]), poly(kite)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            (g,) = kerf.offset_region([square, k], 0.1, tol=1e-7)
            (s,) = kerf.offset_region([square, k], -0.1, tol=1e-7)
        assert area(g) == pytest.approx(shoelace(q) + 0.1 * per + math.pi * 0.01, rel=1e-6)
        assert area(s) == pytest.approx(shoelace(np.array(inner)), rel=1e-6)


def test_cli_offsets_overlapping_shapes_as_their_union(tmp_path):
    # a lone circle apart from a crossing pair: two loops, no warning
    from test_io_cli import run_kerf

    src = tmp_path / "crossing.json"
    src.write_text(kio.dumps([circle(10, 0, 1), circle(0, 0, 1), circle(1.2, 0, 1)]))
    p = run_kerf("offset", src, "-d", "-0.3", "--tol", "1e-6", "-o", tmp_path / "out.json")
    assert p.returncode == 0, p.stderr
    assert "warning" not in p.stdout
    loops = kio.load(tmp_path / "out.json")
    assert len(loops) == 2 and all(c.closed for c in loops)


def test_parabola_trimmed():
    p = kerf.Curve([kerf.Bezier([[-1, 1], [0, -1], [1, 1]])])
    (r,) = kerf.offset_region([p], -0.8, tol=1e-7)
    assert not r.closed
    tc = math.sqrt(4 * 0.64 - 1) / 2
    assert r.nearest([0, tc * tc + 0.5])[2] < 1e-7
    assert len(r.self_intersections()) == 0
    raw = p.offset(-0.8, tol=1e-10).curve
    xs = raw.self_intersections(tol=1e-10)
    # the double point of the swallowtail (near-cusp contacts of pieces that
    # are not neighbours can add spurious ones: a known limitation, see notes)
    assert any(np.allclose(pt, [0, tc * tc + 0.5], atol=1e-8) for _, _, pt, _ in xs)


def test_cli_trims_closed_input_and_lists_cusps(data, tmp_path):
    from test_io_cli import run_kerf

    out = tmp_path / "t.json"
    p = run_kerf("offset", data / "two_loops.json", "-d", "1", "--tol", "1e-6", "-o", out)
    assert p.returncode == 0, p.stderr
    assert "trimmed: 2 loops" in p.stdout
    loops = kio.load(out)
    assert len(loops) == 2 and all(c.closed for c in loops)
    p = run_kerf("offset", data / "two_loops.json", "-d", "-6", "--tol", "1e-6", "-o", out)
    assert p.returncode == 0 and "vanishes" in p.stdout
    assert kio.load(out) == []
    p = run_kerf("cusps", data / "s_curve.json", "-d", "0.8")
    assert p.returncode == 0, p.stderr
    assert "2 cusps" in p.stdout and "ordinary" in p.stdout
    assert "raw offset self-intersections: 1" in p.stdout


@pytest.mark.parametrize("cap, expect", [("butt", 4.0), ("round", 4.0 + math.pi / 4), ("square", 5.0)])
def test_stroke_outlines(cap, expect):
    line = kerf.Curve([kerf.Bezier([[0, 0], [4, 0]])])
    (o,) = kerf.offset_region([line], 0.5, tol=1e-8, outline=True, cap=cap)
    assert o.closed
    assert area(o) == pytest.approx(expect, rel=1e-6)


def test_cli_cap_outlines_open_input(data, tmp_path):
    from test_io_cli import run_kerf

    out = tmp_path / "stroke.json"
    p = run_kerf("offset", data / "s_curve.json", "-d", "0.2", "--cap", "round", "--tol", "1e-6", "-o", out)
    assert p.returncode == 0, p.stderr
    (o,) = kio.load(out)
    assert o.closed


def test_fillet_rounds_the_trimmed_parabola():
    # the fillet's centre is where the offset at distance 0.8 + rho crosses
    # itself on x = 0: (0, t'^2 + 1/2), t' = sqrt(4 (0.8 + rho)^2 - 1) / 2
    p = kerf.Curve([kerf.Bezier([[-1, 1], [0, -1], [1, 1]])])
    rho, tol = 0.1, 1e-7
    (plain,) = kerf.offset_region([p], -0.8, tol=tol)
    (r,) = kerf.offset_region([p], -0.8, tol=tol, fillet=rho)
    tq = math.sqrt(4 * (0.8 + rho) ** 2 - 1) / 2
    centre = np.array([0.0, tq * tq + 0.5])
    arcs = [s for s in r.segments if s.weights is not None and len(s.points) == 3
            and np.allclose(np.hypot(*(s.eval(np.linspace(0, 1, 9)) - centre).T), rho, atol=1e-6)]
    assert arcs
    # the corner is gone: nothing of the output comes nearer to it than the arc
    corner = [0.0, math.sqrt(4 * 0.64 - 1) ** 2 / 4 + 0.5]
    assert plain.nearest(corner)[2] < 1e-7
    assert r.nearest(corner)[2] > 0.05
    with pytest.raises(kerf.InvalidArgumentError):
        kerf.offset_region([p], -0.8, tol=tol, fillet=-1)


def test_cli_fillet(data, tmp_path):
    from test_io_cli import run_kerf

    out = tmp_path / "f.json"
    p = run_kerf("offset", data / "s_curve.json", "-d", "0.8", "--trim", "--fillet", "0.05", "--tol", "1e-6",
                 "-o", out)
    assert p.returncode == 0, p.stderr
    assert "fillet 0.05" in p.stdout
    p = run_kerf("offset", data / "s_curve.json", "-d", "0.8", "--fillet", "-1", "-o", out)
    assert p.returncode == 2 and "--fillet" in p.stderr


def test_cli_names_crossing_loops_in_the_files_terms():
    # the kernel names a group's loops; the CLI says which chains of the file
    from kerf.drawing import in_file_terms

    msg = "closed input left 3 open chains: input loops 0 and 1 cross at (0.6, 0.8)"
    assert in_file_terms(msg, ["path #1", "rect #2"]) == (
        "closed input left 3 open chains: input chains path #1 and rect #2 cross at (0.6, 0.8)")
    assert in_file_terms("an offset missed its tolerance somewhere", ["a"]) == "an offset missed its tolerance somewhere"


def test_fill_region_by_the_nonzero_and_evenodd_rules():
    # two circles about the origin, both drawn counter-clockwise: nonzero
    # fills the disc, even-odd the ring; the inner one drawn the other way:
    # a ring by both; a second path is painted over the first
    big, small, rev = circle(0, 0, 2), circle(0, 0, 1), circle(0, 0, 1, False)
    (disc,) = kerf.fill_region([big, small], "nonzero")
    assert area(disc) == pytest.approx(4 * math.pi, rel=1e-6)
    ring = kerf.fill_region([big, small], "evenodd")
    assert len(ring) == 2 and sum(area(c) for c in ring) == pytest.approx(3 * math.pi, rel=1e-6)
    assert len(kerf.fill_region([big, rev], "nonzero")) == 2
    assert len(kerf.fill_region([big, small], "evenodd", paths=[0, 1])) == 1  # the disc painted over the ring
    assert len(kerf.fill_region([big, small], ["evenodd", "nonzero"], paths=[0, 1])) == 1
    # offset_region with a rule offsets that set: the ring shrunk by 0.1
    shrunk = kerf.offset_region([big, small], -0.1, tol=1e-7, fill="evenodd")
    assert sum(area(c) for c in shrunk) == pytest.approx(math.pi * (1.9**2 - 1.1**2), rel=1e-6)
    (grown,) = kerf.offset_region([big, small], 0.1, tol=1e-7, fill="nonzero")
    assert area(grown) == pytest.approx(math.pi * 2.1**2, rel=1e-6)


def test_fill_region_bad_input():
    big, small = circle(0, 0, 2), circle(0, 0, 1)
    with pytest.raises(kerf.InvalidArgumentError, match="fill must be one of"):
        kerf.fill_region([big, small], "winding")
    with pytest.raises(kerf.InvalidArgumentError, match="one entry per curve"):
        kerf.fill_region([big, small], ["nonzero"])
    with pytest.raises(kerf.InvalidArgumentError, match="paths needs a fill rule"):
        kerf.offset_region([big, small], 0.1, paths=[0, 1])
    with pytest.raises(kerf.InvalidArgumentError, match="two rules"):
        kerf.fill_region([big, small], ["nonzero", "evenodd"])
    with pytest.raises(kerf.InvalidArgumentError, match="open"):
        kerf.fill_region([big, kerf.Curve([kerf.Bezier([[0, 0], [1, 0]])])], "nonzero")


RING_SVG = """<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" viewBox="0 0 100 100">
  <path {attr} d="M 10 50 A 40 40 0 1 1 90 50 A 40 40 0 1 1 10 50 Z
                  M 30 50 A 20 20 0 1 1 70 50 A 20 20 0 1 1 30 50 Z"/>
</svg>"""


def test_svg_fill_rules_are_read_and_offset(tmp_path):
    # one path of two circles drawn the same way round: SVG's default rule
    # (nonzero) fills the disc, fill-rule evenodd (on the path or inherited
    # from a group's style) the ring
    from kerf.svg import load_svg
    from test_io_cli import run_kerf

    curves, fills = load_svg(RING_SVG.format(attr=""), fills=True)
    assert len(curves) == 2 and fills == [(0, "nonzero"), (0, "nonzero")]
    grouped = RING_SVG.format(attr="").replace("<path", '<g style="fill-rule:evenodd"><path').replace("/>\n</svg>", "/></g>\n</svg>")
    assert load_svg(grouped, fills=True)[1] == [(0, "evenodd"), (0, "evenodd")]
    for attr, loops in (("", 1), ('fill-rule="evenodd"', 2)):
        src = tmp_path / "ring.svg"
        src.write_text(RING_SVG.format(attr=attr))
        p = run_kerf("offset", src, "-d", "-1", "--tol", "1e-4", "--fill", "svg", "-o", tmp_path / "out.json")
        assert p.returncode == 0, p.stderr
        assert "fill: " in p.stdout
        out = kio.load(tmp_path / "out.json")
        assert len(out) == loops
    # by default (nesting, as without --fill) the inner circle is a hole
    for extra in ([], ["--fill", "nesting"]):
        p = run_kerf("offset", src, "-d", "-1", "--tol", "1e-4", *extra, "-o", tmp_path / "out.json")
        assert p.returncode == 0, p.stderr
        assert "fill: " not in p.stdout
        assert len(kio.load(tmp_path / "out.json")) == 2
    p = run_kerf("offset", src, "-d", "-1", "--tol", "1e-4", "--fill", "nonzero", "-o", tmp_path / "out.json")
    assert p.returncode == 0 and len(kio.load(tmp_path / "out.json")) == 1
    # the file's rules need an SVG file, and every fill closed curves
    js = tmp_path / "ring.json"
    kio.dump(kio.load(tmp_path / "out.json"), js)
    p = run_kerf("offset", js, "-d", "-1", "--fill", "svg", "-o", tmp_path / "o2.json")
    assert p.returncode == 2 and "needs SVG input" in p.stderr
    # an open subpath is filled as if closed, as SVG fills it: the triangle
    # (1, 1), (5, 5), (9, 1) grown by 1 (with --fill; by nesting it is a
    # line outlined)
    opened = tmp_path / "open.svg"
    opened.write_text('<svg xmlns="http://www.w3.org/2000/svg" width="10mm" height="10mm" viewBox="0 0 10 10">'
                      '<path d="M 1 1 L 5 5 L 9 1"/></svg>')
    p = run_kerf("offset", opened, "-d", "1", "--fill", "evenodd", "--tol", "1e-6", "-o", tmp_path / "o3.json")
    assert p.returncode == 0, p.stderr
    (tri,) = kio.load(tmp_path / "o3.json")
    assert tri.closed and area(tri) == pytest.approx(16 + 1 * (8 + 2 * 4 * math.sqrt(2)) + math.pi, rel=1e-6)


def test_cli_offsets_adjacent_svg_shapes_as_one(tmp_path):
    # two rects sharing an edge are painted as one 20 x 10 rectangle: with
    # --fill svg, shrunk by 1 it is one loop of area 18 x 8; by nesting (the
    # default) too, since loops sharing a stretch bound the set they fill
    # together, as loops that cross do (trimming.md)
    from test_io_cli import run_kerf

    src = tmp_path / "tiles.svg"
    src.write_text('<svg xmlns="http://www.w3.org/2000/svg" width="40mm" height="20mm" viewBox="0 0 40 20">'
                   '<rect x="5" y="5" width="10" height="10"/><rect x="15" y="5" width="10" height="10"/></svg>')
    for fill, loops, total in (("svg", 1, 18 * 8), (None, 1, 18 * 8)):
        extra = ["--fill", fill] if fill else []
        p = run_kerf("offset", src, "-d", "-1", "--tol", "1e-4", *extra, "-o", tmp_path / "out.json")
        assert p.returncode == 0, p.stderr
        out = kio.load(tmp_path / "out.json")
        assert len(out) == loops
        assert sum(area(c) for c in out) == pytest.approx(total, rel=1e-6)


def test_outlines_overlapping_by_less_than_tol_leave_no_open_chain():
    # two contour lines about 2 d apart (between 2 d - tol and 2 d + 0.3
    # tol at the first line's vertex, both a little slanted), outlined with
    # round caps: where the bands overlap by less than tol the lens between
    # them is within tol of |d| and kept where it is thinnest -- 26 of these
    # 200 left an open chain; with drop_leftovers' depth rule alone
    # (KERF_TRIM_DEEP 0.45) 3, with its spur rule alone 6, with both none
    # (trimming.md)
    d, tol = 1.559, 0.0296
    rng = np.random.default_rng(3)
    failed = []
    for k in range(200):
        gap = 2 * d + rng.uniform(-1.0, 0.3) * tol
        s1, s2, sb = rng.uniform(-0.02, 0.02, 3)
        vx = rng.uniform(-2, 2)
        a = np.array([[vx - 10, gap - 10 * s1], [vx, gap], [vx + 17, gap + 17 * s2]])
        bx = vx + rng.uniform(-1, 1)
        b = np.array([[bx, 0.0], [bx + 6.6, 6.6 * sb]])
        cs = [kerf.Curve([kerf.Bezier([p[i], p[i + 1]]) for i in range(len(p) - 1)]) for p in (a, b)]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            got = kerf.offset_region(cs, d, tol=tol, outline=True, cap="round")
        fails = check_against_reference(cs, got, d, tol)
        if fails:
            failed.append((k, fails[0]))
    print("FAILED", failed); assert failed == []


def test_blocks_about_2d_apart_grown_by_d_leave_no_open_chain():
    # two blocks whose facing edges are polylines with vertices jittered by
    # up to 0.6 tol, 2 d -+ dl apart: grown by d, the gap between them is a
    # crack whose sides meet at a small angle, and one side ran on past the
    # tip inside the other's band (drop_leftovers): 4 of these 108 were left
    # open.  (12 of them lose a lens thinner than tol but longer than it,
    # that the checker counts: trimming.md, known limits -- closedness is
    # what is asserted here.)
    d, tol = 0.8, 0.016
    rng = np.random.default_rng(5)
    still_open = []
    for dl in (0.005, 0.01, 0.02, 0.05):
        for n in (8, 16, 32):
            for eta in (0.002, 0.005, 0.01):
                for rep in range(3):
                    ys = np.linspace(0, 10, n + 1)
                    xl = 10 + rng.uniform(-eta, eta, n + 1)
                    xl[0] = xl[-1] = 10
                    left = [[0, 0]] + [[x, y] for x, y in zip(xl, ys)] + [[0, 10]]
                    xr = 10 + 2 * d - dl + 2 * dl * ys / 10 + rng.uniform(-eta, eta, n + 1)
                    right = [[xr[0], 0], [30, 0], [30, 10]] + [[x, y] for x, y in zip(xr[::-1], ys[::-1])][:-1]
                    cs = [kerf.Curve([kerf.Bezier([p[i], p[(i + 1) % len(p)]]) for i in range(len(p))], closed=True)
                          for p in (left, right)]
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore")
                        got = kerf.offset_region(cs, d, tol=tol)
                    if not all(c.closed for c in got):
                        still_open.append((dl, n, eta, rep))
    assert still_open == []


def test_a_porch_in_a_walls_dent_is_a_shape_whatever_its_loop_starts_at():
    # a wall between two lines 4 apart, and a porch drawn into the inner
    # line's dent, crossing the outer one: the porch's three nest points all
    # fell on the inner line's edges (its loop started on the dent's top),
    # where the winding number is undecided, and it was read as a hole: one
    # loop instead of two, a third of the region gone (nest_point now steps
    # 1e-6 of the loop's size inside it)
    def poly(p):
        return kerf.Curve([kerf.Bezier([p[i], p[(i + 1) % len(p)]]) for i in range(len(p))], closed=True)

    inner = [(0, 0), (40, 0), (40, 30), (60, 30), (60, -50), (100, -50), (100, 100), (0, 100)]
    outer = [(-4, -4), (44, -4), (44, 26), (56, 26), (56, -54), (104, -54), (104, 104), (-4, 104)]
    for porch in ([(60, 30), (40, 30), (40, 0), (60, 0)], [(40, 30), (40, 0), (60, 0), (60, 30)]):
        cs = [poly(inner), poly(outer), poly(porch)]
        for d in (0.2, -0.2):
            got = kerf.offset_region(cs, d, tol=0.01)
            assert len(got) == 2 and check_against_reference(cs, got, d, 0.01) == []


def test_a_mesh_walk_drawn_both_ways_along_its_inner_edges_is_the_mesh():
    # four triangles of a mesh around X whose edges a plotter file drew as
    # single segments, chained into one closed walk that runs both ways
    # along the inner edges X-C and X-D and there and back along X-A: the set
    # it winds about is the quadrilateral.  The loop running back along
    # itself was no crossing (only two loops' shared stretches were), and
    # its own second pass through a piece's probe was not counted: shrunk,
    # it gave three triangles
    A, B, C, X, D = (0, 10), (2, 0), (18, -1), (8, 3), (17, 7)
    walk = [A, B, C, X, D, A, X, C, D, X]
    chain = kerf.Curve([kerf.Bezier([walk[i], walk[(i + 1) % len(walk)]]) for i in range(len(walk))], closed=True)
    for d in (0.5, -0.5):
        got = kerf.offset_region([chain], d, tol=1e-3)
        assert len(got) == 1 and check_against_reference([chain], got, d, 1e-3) == []


def test_a_round_hole_whose_control_points_pass_the_wall_it_lies_within():
    # a floor plan's basin drawn as an ellipse against a room's wall and
    # crossing a cupboard: its arcs' control points lie past the wall, and
    # the box test before the nesting test used that box, so the basin was
    # not counted inside the room and became a shape (the hole lost); the
    # box of its on-curve end points decides now
    def poly(p):
        return kerf.Curve([kerf.Bezier([p[i], p[(i + 1) % len(p)]]) for i in range(len(p))], closed=True)

    room = poly([(0, 0), (10, 0), (10, 10), (0, 10)])
    third = 2 * math.pi / 3
    basin = kerf.Curve([arc(5, 8.8, 1, k * third, (k + 1) * third) for k in range(3)], closed=True)
    assert max(p[1] for s in basin.segments for p in s.points) > 10  # (control points past the wall)
    cupboard = poly([(4.5, 7), (5.5, 7), (5.5, 8), (4.5, 8)])
    cs = [room, basin, cupboard]
    for d in (0.1, -0.1):
        got = kerf.offset_region(cs, d, tol=1e-3)
        assert len(got) == 2 and check_against_reference(cs, got, d, 1e-3) == []


def _meeting_at_a_point(rng, many=(2, 6), lines=0.4):
    """Lines, spikes drawn there and back, and triangles, all from one
    point: their round caps and joins there are arcs of one circle."""
    p = rng.uniform(-1, 1, 2)
    out = []
    for _ in range(rng.integers(*many)):
        a, length = rng.uniform(0, 2 * math.pi), rng.uniform(1, 4)
        q = p + length * np.array([math.cos(a), math.sin(a)])
        kind = rng.uniform()
        if kind < lines:
            out.append(kerf.Curve([kerf.Bezier([p, q])], closed=False))
        elif kind < 0.7:
            out.append(kerf.Curve([kerf.Bezier([p, q]), kerf.Bezier([q, p])], closed=False))
        else:
            b = a + rng.uniform(0.3, 1.5)
            r = p + length * np.array([math.cos(b), math.sin(b)])
            out.append(kerf.Curve([kerf.Bezier([p, q]), kerf.Bezier([q, r]), kerf.Bezier([r, p])], closed=True))
    return out


def test_chains_meeting_at_a_point_with_coincident_round_caps_close():
    # a plotter's mesh drawn as strokes: several chains end at one vertex,
    # and their caps there are copies of one circle.  A sliver of one copy,
    # within tol of a neighbouring line's band, was kept and led nowhere:
    # the chain took it at the fork and stopped (two open chains); now a
    # dead end goes back to the fork (build_loops, KERF_TRIM_SPUR_BACK).
    # 150 drawings of 2-5 chains, d = 0.3, 0.5, 1: 2 failed before; of 4-8
    # chains, mostly spikes, number 118 needs the search to go back 2
    # pieces (1 left it open)
    from kerf.drawing import offset_drawing

    failed = []
    for seed, count, many, lines, first in ((7, 150, (2, 6), 0.4, 0), (11, 120, (4, 9), 0.3, 100)):
        rng = np.random.default_rng(seed)
        for k in range(count):
            cs = _meeting_at_a_point(rng, many, lines)
            d = (0.3, 0.5, 1.0)[k % 3]
            if k < first:
                continue
            got = offset_drawing(cs, d, tol=1e-3, allow_partial=True)
            if not all(c.closed for c in got) or check_against_reference(cs, got, d, 1e-3):
                failed.append((seed, k))
    assert failed == []


def test_a_hole_sharing_two_edges_with_its_outer_boundary():
    # a mesh's triangle drawn as a loop inside the quadrilateral of it and
    # its neighbour, both the same way round: the quadrilateral's nest
    # points on the shared edges lie inside the triangle too, and it was
    # read as lying in it (two holes: nothing filled, the loops offset as
    # they are, the shared edges' zero-width strip grown as material); a
    # loop lies only in a larger one now
    def poly(p):
        return kerf.Curve([kerf.Bezier([p[i], p[(i + 1) % len(p)]]) for i in range(len(p))], closed=True)

    a, b, c, e = (311.034, -175.559), (310.435, -168.549), (313.903, -165.11), (313.039, -169.489)
    spikes = ([a, b, (310.001, -168.467), b, c, e, a, (307.76, -178.166)],
              [(310.113, -167.919), b, c, a, b, (310.511, -165.983), b])
    for quad, tri in (([a, b, c, e], [b, c, a]), spikes):
        cs = [poly(quad), poly(tri)]
        for d in (0.5, -0.1):
            got = kerf.offset_region(cs, d, tol=1e-3)
            assert all(g.closed for g in got) and check_against_reference(cs, got, d, 1e-3) == []
