"""What shapely, vpype and Inkscape users reach for: lengths with units,
pipes, file objects, shapely's spellings, and a Curve that compares, maps,
measures and draws itself."""

import io
import math
import pickle
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import kerf
from kerf import io as kio
from kerf.units import length

SVG = ('<svg xmlns="http://www.w3.org/2000/svg" width="20mm" height="20mm" viewBox="0 0 20 20">'
       '<circle cx="5" cy="5" r="3"/><rect x="10" y="10" width="5" height="5"/></svg>')


def kerf_cmd():
    exe = shutil.which("kerf")
    return [exe] if exe else [sys.executable, "-m", "kerf.cli"]


def run(*args, stdin=None):
    return subprocess.run(kerf_cmd() + [str(a) for a in args], input=stdin, capture_output=True)


def rectangle(w=3.0, h=2.0):
    pts = [(0, 0), (w, 0), (w, h), (0, h)]
    return kerf.Curve([kerf.Bezier([pts[i], pts[(i + 1) % 4]]) for i in range(4)], closed=True)


def unit_circle():
    w = math.sqrt(0.5)
    q = [((1, 0), (1, 1), (0, 1)), ((0, 1), (-1, 1), (-1, 0)), ((-1, 0), (-1, -1), (0, -1)), ((0, -1), (1, -1), (1, 0))]
    return kerf.Curve([kerf.Bezier(p, [1, w, 1]) for p in q], closed=True)


def star():
    pat = [2.0, 4.0, 4.5]
    pts = [[pat[i % 3] * math.cos(2 * math.pi * (i + 0.5) / 15), pat[i % 3] * math.sin(2 * math.pi * (i + 0.5) / 15)]
           for i in range(15)]
    return kerf.BSpline(3, range(16), pts, periodic=True).to_curve()


# ---- lengths -------------------------------------------------------------------------


@pytest.mark.parametrize("text, mm", [("3mm", 3.0), ("3", 3.0), ("0.125in", 3.175), ("-2 cm", -20.0),
                                      ("72pt", 25.4), ("96px", 25.4), ("1e-3", 1e-3), (".5MM", 0.5), (2, 2.0)])
def test_a_length_reads_its_unit(text, mm):
    assert length(text) == pytest.approx(mm, rel=1e-15)


@pytest.mark.parametrize("bad", ["3 m", "2ft", "", "mm", "1e999", "nan", True, None, [1]])
def test_what_is_no_length_is_kerfs_error(bad):
    with pytest.raises(kerf.InvalidArgumentError):
        length(bad, "d")


def test_cli_lengths_take_units(tmp_path):
    src = tmp_path / "a.svg"
    src.write_text(SVG)
    outs = {}
    for d in ("3mm", "3", "0.125in", "3.175", "-0.5mm", "-0.5"):
        out = tmp_path / f"o{d}.json"
        r = run("offset", src, "-d", d, "--tol", "0.001", "-o", out)
        assert r.returncode == 0, r.stderr
        outs[d] = out.read_text()
    assert outs["3mm"] == outs["3"]
    assert outs["0.125in"] == outs["3.175"]
    assert outs["-0.5mm"] == outs["-0.5"]
    # a tolerance in inches is that many mm
    r = run("offset", src, "-d", "1", "--tol", "0.0001in", "-o", tmp_path / "t.json")
    assert r.returncode == 0 and b"tol 0.00254" in r.stdout


@pytest.mark.parametrize("flag, value", [("--tol", "0"), ("--tol", "-1e-3"), ("--tol", "1ft"), ("-d", "x"),
                                         ("--miter-limit", "0.5"), ("--fillet", "-1"), ("--close-tol", "-1mm"),
                                         ("--feed", "0"), ("--spindle", "0"), ("--depth", "nan")])
def test_bad_flag_values_are_usage_errors(tmp_path, flag, value):
    src = tmp_path / "a.svg"
    src.write_text(SVG)
    args = ["offset", src, "-d", "1", "-o", tmp_path / "o.nc"]
    if flag == "-d":
        args[3] = value
    else:
        args += [flag, value]
    r = run(*args)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert flag.encode() in r.stderr and b"Traceback" not in r.stderr
    assert not (tmp_path / "o.nc").exists()


def test_python_lengths_take_units():
    c = rectangle()
    a = kerf.offset_region([c], "0.02in", tol="1e-3mm")
    b = kerf.offset_region([c], 0.508, tol=1e-3)
    assert len(a) == len(b) and all(x == y for x, y in zip(a, b))
    assert c.offset("0.5mm").curve == c.offset(0.5).curve


# ---- pipes and file objects ----------------------------------------------------------


def test_a_pipe_in_and_out(tmp_path):
    """cat a.svg | kerf offset - -d 1 --format svg -o - > b.svg"""
    (tmp_path / "a.svg").write_text(SVG)
    cmd = " ".join(kerf_cmd()) + " offset - -d 1 --format svg -o - > b.svg"
    r = subprocess.run(f"cat a.svg | {cmd}", shell=True, cwd=tmp_path, capture_output=True)
    assert r.returncode == 0, r.stderr
    assert b"trimmed: 2 loops" in r.stderr and r.stdout == b""  # the report on stderr, the SVG alone on stdout
    ET.fromstring((tmp_path / "b.svg").read_bytes())  # well-formed
    assert run("offset", tmp_path / "a.svg", "-d", "1", "-o", tmp_path / "c.svg").returncode == 0
    assert (tmp_path / "b.svg").read_bytes() == (tmp_path / "c.svg").read_bytes()
    # G-code and JSON the same way, the input's format told by its content
    g = run("offset", "-", "-d", "1", "--format", "gcode", "-o", "-", stdin=SVG.encode())
    assert g.returncode == 0 and g.stdout.startswith(b"(kerf") and b"standard input" in g.stdout
    j = run("offset", "-", "-d", "1", "--format", "json", "-o", "-", stdin=SVG.encode())
    assert len(kio.loads(j.stdout.decode())) == 2


def test_a_pipe_without_a_format_is_a_usage_error(tmp_path):
    r = run("offset", "-", "-d", "1", "-o", "-", stdin=SVG.encode())
    assert r.returncode == 2 and b"--format" in r.stderr
    r = run("offset", "-", "-d", "1", "-o", tmp_path / "o.json", stdin=b"hello")
    assert r.returncode == 2 and b"<stdin>" in r.stderr and b"/tmp" not in r.stderr
    assert not (tmp_path / "o.json").exists()
    # a bad SVG on stdin is named as standard input, not as a temporary file
    r = run("offset", "-", "-d", "1", "-o", tmp_path / "o.json", stdin=b"<svg><path d='M 0 0 L x'/></svg>")
    assert r.returncode == 2 and r.stderr.startswith(b"kerf: <stdin>") and b"kerf-" not in r.stderr


def test_read_and_write_file_objects():
    by_path_free = kerf.read(io.StringIO(SVG))  # the format from the content
    assert len(by_path_free) == 2
    assert [c == d for c, d in zip(by_path_free, kerf.read(io.BytesIO(SVG.encode()), format="svg"))] == [True, True]
    for fmt in ("json", "svg", "dxf"):
        text, raw = io.StringIO(), io.BytesIO()
        kerf.write(text, by_path_free, format=fmt)
        kerf.write(raw, by_path_free, format=fmt)
        if fmt != "dxf":  # (a DXF file holds the time it was written)
            assert text.getvalue().encode() == raw.getvalue()
        back = kerf.read(io.BytesIO(raw.getvalue()))
        assert len(back) == 2
        # (DXF keeps no direction for a CIRCLE: |area|)
        assert all(abs(abs(a.area) - abs(b.area)) < 1e-9 for a, b in zip(by_path_free, back))
    with pytest.raises(kio.FormatError, match="<stream>"):
        kerf.read(io.StringIO("not a drawing"))
    with pytest.raises(kio.FormatError, match="unknown format"):
        kerf.write(io.StringIO(), by_path_free, format="png")


def test_help_names_the_parameters():
    assert "format" in kerf.read.__doc__ and "file object" in kerf.read.__doc__
    import inspect

    params = inspect.signature(kerf.write).parameters
    assert {"target", "curves", "format", "tol", "input", "raw", "cusps", "title"} <= set(params)


# ---- shapely's spellings -------------------------------------------------------------


def test_join_mitre_is_miter(tmp_path):
    c = rectangle()
    a = kerf.offset_region([c], 0.5, join="mitre")
    b = kerf.offset_region([c], 0.5, join="miter")
    assert len(a) == 1 and a[0] == b[0]
    src = tmp_path / "a.svg"
    src.write_text(SVG)
    assert run("offset", src, "-d", "1", "--join", "mitre", "-o", tmp_path / "m.json").returncode == 0
    assert run("offset", src, "-d", "1", "--join", "miter", "-o", tmp_path / "n.json").returncode == 0
    assert (tmp_path / "m.json").read_text() == (tmp_path / "n.json").read_text()


# ---- Curve ---------------------------------------------------------------------------


def test_curves_compare_by_value():
    c = star()
    assert pickle.loads(pickle.dumps(c)) == c
    assert c != c.translate(1e-12) and c.almost_equals(c.translate(1e-12), tol=1e-9)
    assert not c.almost_equals(c.translate(1e-6), tol=1e-9)
    assert c != rectangle() and not c.almost_equals(rectangle())
    with pytest.raises(TypeError):
        hash(c)


def test_area_and_orientation_against_closed_forms_and_geos():
    shapely = pytest.importorskip("shapely")
    assert rectangle().area == 6.0 and rectangle().orientation == 1
    assert unit_circle().area == pytest.approx(math.pi, rel=1e-14)
    r = rectangle().reversed()
    assert r.area == -6.0 and r.orientation == -1 and r.reversed() == rectangle()
    s = star()
    poly = shapely.geometry.Polygon(s.to_polyline(1e-7))
    assert s.area == pytest.approx(poly.area, rel=1e-6)
    # far from the origin, small: the area of the rounding is not added
    tiny = rectangle(1e-6, 1e-6).translate(1e4, 1e4)
    w = (1e4 + 1e-6) - 1e4
    assert tiny.area == pytest.approx(w * w, rel=1e-6)
    with pytest.raises(kerf.InvalidArgumentError):
        kerf.Curve(s.segments[:3]).area


def test_reversed_traces_the_same_points_backwards():
    s = star()
    r = s.reversed()
    lo, hi = s.domain
    for t in np.linspace(lo, hi, 37):
        assert np.allclose(r.eval(lo + hi - t), s.eval(t), atol=1e-12)


def test_affine_maps_are_exact():
    s, c = star(), unit_circle()
    assert s.scale(2, 3).area == pytest.approx(6 * s.area, rel=1e-13)
    assert s.scale(-1, 1).area == pytest.approx(-s.area, rel=1e-13)
    q = c.rotate(90)
    for t in np.linspace(0, 4, 17):
        p = c.eval(t)
        assert np.allclose(q.eval(t), [-p[1], p[0]], atol=1e-15)
    assert np.allclose(c.rotate(math.pi / 2, use_radians=True).eval(0.3), q.eval(0.3))
    m = c.translate(5, -2).rotate(30, origin=(5, -2))
    assert np.allclose(m.eval(0.0), [5 + math.cos(math.radians(30)), -2 + math.sin(math.radians(30))])
    # a rotated rational circle is still a circle: every point at radius 1
    ts = np.linspace(0, 4, 101)
    assert np.allclose(np.hypot(*q.eval(ts).T), 1.0, atol=1e-14)
    A = [[1, 2, 3], [0, 1, -1], [0, 0, 1]]
    assert s.transform(A) == s.transform(np.array(A)[:2])
    with pytest.raises(kerf.InvalidArgumentError):
        s.transform([[1, 0, 0], [0, 1, 0], [0.1, 0, 1]])


@pytest.mark.parametrize("curve", [star, unit_circle], ids=["star", "rational circle"])
def test_to_polyline_stays_within_tol(curve):
    shapely = pytest.importorskip("shapely")
    c = curve()
    for tol in (1e-2, 1e-4):
        P = c.to_polyline(tol)
        line = shapely.geometry.LineString(P)
        dense = np.concatenate([s.eval(np.linspace(0, 1, 400)) for s in c.segments])
        far = max(line.distance(shapely.geometry.Point(q)) for q in dense)
        assert far <= tol
        assert np.allclose(P[0], P[-1])  # closed
        if curve is unit_circle:  # within 4x the fewest chords of sagitta tol
            assert len(P) - 1 <= 4 * math.pi / math.acos(1 - tol)


def test_a_region_draws_itself_for_notebooks():
    loops = kerf.offset_region([star(), star().translate(20, 0)], 0.5)
    assert isinstance(loops, kerf.Loops) and isinstance(loops, list) and len(loops) == 2
    root = ET.fromstring(loops._repr_svg_())
    assert len(root.findall(".//{http://www.w3.org/2000/svg}path")) == 2
    assert pickle.loads(pickle.dumps(loops)) == loops
    ET.fromstring(kerf.Loops()._repr_svg_())


def test_a_curve_draws_itself_for_notebooks():
    for c in (star(), star().scale(1e-3), star().scale(1e3)):
        svg = c._repr_svg_()
        root = ET.fromstring(svg)
        vb = [float(v) for v in root.get("viewBox").split()]
        size = max(vb[2], vb[3])
        width = float(root.find(".//{http://www.w3.org/2000/svg}g").get("stroke-width"))
        assert 0.001 < width / size < 0.02  # the stroke scales with the drawing


def test_svg_strokes_scale_with_the_drawing(tmp_path):
    widths = []
    for k in (0.01, 1.0, 100.0):  # a 0.09 mm, a 9 mm and a 900 mm star
        c = star().scale(k)
        out = tmp_path / f"s{k}.svg"
        kerf.write(out, kerf.offset_region([c], 0.05 * k, tol=1e-4 * k), input=[c])
        root = ET.parse(out).getroot()
        vb = [float(v) for v in root.get("viewBox").split()]
        styles = [e.get("style") for e in root.iter() if e.get("style")]
        w = [float(st.split("stroke-width:")[1].split(";")[0]) for st in styles if "stroke-width:" in st]
        widths.append(max(w) / max(vb[2], vb[3]))
    assert widths[0] == pytest.approx(widths[1], rel=0.05) and widths[2] == pytest.approx(widths[1], rel=0.05)
    assert 1e-3 < widths[1] < 1e-2


def test_gcode_from_python_names_kerfs_version():
    from kerf.gcode import toolpath

    text, _ = toolpath([(0.5, kerf.offset_region([rectangle()], 0.5))], 1e-3)
    assert text.splitlines()[0] == f"(kerf {kerf.__version__} -- offset toolpath)"


# ---- placement -----------------------------------------------------------------------

PART = ('<svg xmlns="http://www.w3.org/2000/svg" width="60mm" height="40mm" viewBox="0 0 60 40">'
        '<rect x="5" y="2" width="50" height="36" rx="6"/><circle cx="20" cy="20" r="6"/></svg>')


def _gcode_box(text):
    """The box of every X/Y position the G-code moves to, pygcode parsing it
    (the parts here reach their extremes on lines, so the end points bound
    them)."""
    pygcode = pytest.importorskip("pygcode")
    pos, pts = np.zeros(2), []
    for raw in text.splitlines():
        for g in pygcode.Line(raw).block.gcodes:
            p = g.get_param_dict()
            if str(g.word) in ("G00", "G01", "G02", "G03") and ("X" in p or "Y" in p):
                pos = np.array([p.get("X", pos[0]), p.get("Y", pos[1])], dtype=float)
                pts.append(pos)
    pts = np.array(pts)
    return pts.min(axis=0), pts.max(axis=0)


def test_gcode_lies_in_positive_xy_by_default(tmp_path):
    src = tmp_path / "part.svg"
    src.write_text(PART)
    out = tmp_path / "part.nc"
    r = run("offset", src, "-d", "3", "-o", out)
    assert r.returncode == 0, r.stderr
    text = out.read_text()
    lo, hi = _gcode_box(text)
    # the outline offset by 3 around a 50 x 36 rectangle: 56 x 42, its lower-left at the origin
    assert lo == pytest.approx([0, 0], abs=1e-9) and hi == pytest.approx([56, 42], abs=1e-6)
    assert "(placement: the lower-left corner of the toolpath's box at X0 Y0, moved by -2, 41 from" in text
    assert "_" not in next(l for l in text.splitlines() if "placement" in l)  # no parentheses or semicolons turned into _
    # as drawn it lies at negative y (SVG is read y-up); centred at a place
    r = run("offset", src, "-d", "3", "--origin", "as-drawn", "-o", out)
    lo, hi = _gcode_box(out.read_text())
    assert lo == pytest.approx([2, -41], abs=1e-6) and hi == pytest.approx([58, 1], abs=1e-6)
    r = run("offset", src, "-d", "3", "--origin", "center", "--place", "100,2in", "-o", out)
    lo, hi = _gcode_box(out.read_text())
    assert (lo + hi) / 2 == pytest.approx([100, 50.8], abs=1e-6)
    # JSON keeps the drawing's coordinates unless told
    r = run("offset", src, "-d", "3", "-o", tmp_path / "o.json")
    lo, hi = kerf.read(tmp_path / "o.json")[0].bbox()
    assert lo[1] == pytest.approx(-41, abs=1e-6)


def test_plot_places_the_drawing_in_the_work_area(tmp_path):
    src = tmp_path / "part.svg"
    src.write_text(PART)
    base = ["plot", src, "--backend", "sim", "--dry-run", "--set", "machine.width=100", "--set", "machine.height=60"]
    r = run(*base)
    assert r.returncode == 0, r.stderr
    r = run(*base, "--origin", "as-drawn")  # y < 0: outside the work area, as before
    assert r.returncode == 2 and b"outside the work area" in r.stderr
    r = run(*base, "--place", "45")  # 45 + 50 > 100
    assert r.returncode == 2 and b"outside the work area" in r.stderr
    assert run(*base, "--place", "40,20").returncode == 0


# ---- layers --------------------------------------------------------------------------

INKSCAPE = ('<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" '
            'width="60mm" height="40mm" viewBox="0 0 60 40">'
            '<g inkscape:groupmode="layer" inkscape:label="cut" id="layer1"><rect x="5" y="5" width="20" height="20"/>'
            '<rect x="20" y="10" width="10" height="10"/></g>'
            '<g inkscape:groupmode="layer" inkscape:label="engrave" id="layer2"><circle cx="45" cy="20" r="5"/></g></svg>')


def _dxf_three_layers(path):
    ezdxf = pytest.importorskip("ezdxf")
    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = 4
    msp = doc.modelspace()
    for k, name in enumerate(("outline", "holes", "marks")):
        x = 30.0 * k
        sq = [(x, 0), (x + 10, 0), (x + 10, 10), (x, 10)]
        doc.layers.add(name)
        msp.add_lwpolyline(sq, close=True, dxfattribs={"layer": name})
    doc.saveas(path)


def test_svg_layers_round_trip(tmp_path):
    src = tmp_path / "layers.svg"
    src.write_text(INKSCAPE)
    out = tmp_path / "out.svg"
    r = run("offset", src, "-d", "1", "--by-layer", "-o", out)
    assert r.returncode == 0, r.stderr
    # each layer its own region: the two overlapping squares of "cut" unite,
    # the circle of "engrave" stays apart
    assert b"layers: cut (1 loop), engrave (1 loop)" in r.stdout
    from kerf.drawing import read_drawing

    back = read_drawing(out)
    assert sorted(set(back.layers)) == ["cut", "engrave"]
    assert back.layers.count("cut") == 1 and back.layers.count("engrave") == 1
    # --layers selects
    r = run("offset", src, "-d", "1", "--layers", "engrave", "--by-layer", "-o", out)
    assert r.returncode == 0 and read_drawing(out).layers == ["engrave"]
    # without --by-layer the layers are one region, as before: the result is
    # kerf's one group ("offset"), no layer of the input
    r = run("offset", src, "-d", "1", "-o", out)
    assert r.returncode == 0 and read_drawing(out).layers == ["offset", "offset"]


def test_dxf_layers_round_trip_and_order_the_cut(tmp_path):
    src = tmp_path / "three.dxf"
    _dxf_three_layers(src)
    out = tmp_path / "out.dxf"
    r = run("offset", src, "-d", "1", "--by-layer", "-o", out)
    assert r.returncode == 0, r.stderr
    from kerf.drawing import read_drawing

    assert read_drawing(out).layers == ["outline", "holes", "marks"]
    assert b"layers: outline (1 loop), holes (1 loop), marks (1 loop)" in r.stdout
    r = run("offset", src, "-d", "1", "--layers", "marks,outline", "--by-layer", "-o", out)
    assert sorted(read_drawing(out).layers) == ["marks", "outline"]
    # G-code: the passes of each layer after its comment, in --layers' order
    nc = tmp_path / "out.nc"
    r = run("offset", src, "-d", "1", "--layers", "marks,outline", "--by-layer", "-o", nc)
    text = nc.read_text()
    assert text.index("(layer marks)") < text.index("(layer outline)") and "(layer holes)" not in text
    assert r.returncode == 0


# ---- batches -------------------------------------------------------------------------


def _batch_dir(tmp_path, n=6):
    src = tmp_path / "parts"
    (src / "sub").mkdir(parents=True)
    for i in range(n):
        w, h = 10 + i, 5 + i
        svg = (f'<svg xmlns="http://www.w3.org/2000/svg" width="40mm" height="40mm" viewBox="0 0 40 40">'
               f'<rect x="2" y="2" width="{w}" height="{h}" rx="1"/><circle cx="30" cy="30" r="{2 + i % 3}"/></svg>')
        (src / ("sub" if i % 2 else ".") / f"p{i}.svg").write_text(svg)
    (src / "broken.svg").write_text("<svg")
    return src


def test_cli_batch_over_a_folder(tmp_path):
    src = _batch_dir(tmp_path)
    out = tmp_path / "out"
    r = run("offset", src, "-d", "-0.5mm", "--join", "mitre", "--jobs", "2", "--format", "json", "-o", out)
    assert r.returncode == 2, r.stderr  # the broken file's status, the others written
    text = r.stdout.decode()
    assert "batch: 7 files" in text and "6 written, 1 failed" in text and "broken.svg" in text
    for i in range(6):
        one = tmp_path / f"one{i}.json"
        path = src / ("sub" if i % 2 else ".") / f"p{i}.svg"
        assert run("offset", path, "-d", "-0.5", "--join", "miter", "-o", one).returncode == 0
        assert (out / f"p{i}.json").read_text() == one.read_text()  # each as if alone


def test_batch_from_python_and_on_a_dask_cluster(tmp_path):
    from kerf.batch import drawings_in, offset_file, offset_files, targets_for

    src = _batch_dir(tmp_path)
    files = drawings_in([src])
    serial = offset_files(files, tmp_path / "serial", 0.5, ext=".json", jobs=1, tol="1e-3mm")
    pooled = offset_files(files, tmp_path / "pooled", 0.5, ext=".json", jobs=2, tol="1e-3mm")
    assert [r.status for r in serial] == [r.status for r in pooled] and sorted(r.status for r in serial) == [0] * 6 + [2]
    assert not serial[0].ok or serial[0].report
    distributed = pytest.importorskip("distributed")
    targets = targets_for(files, str(tmp_path / "dask"), ".json")
    (tmp_path / "dask").mkdir()
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        results = client.gather(client.map(offset_file, files, targets, d=0.5, tol="1e-3mm"))
    assert [r.status for r in results] == [r.status for r in serial]
    for a, b in zip(serial, results):
        if a.status == 0:
            assert open(a.target).read() == open(b.target).read()


# ---- types ---------------------------------------------------------------------------

USER_SCRIPT = __import__("pathlib").Path(__file__).with_name("typed_user.py")


def _mypy(tmp_path, script):
    pytest.importorskip("mypy")
    return subprocess.run([sys.executable, "-m", "mypy", "--strict", "--cache-dir", str(tmp_path / "cache"), str(script)],
                          capture_output=True, text=True, cwd=tmp_path)


def test_a_users_script_passes_mypy_strict_and_runs(tmp_path):
    r = _mypy(tmp_path, USER_SCRIPT)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "no issues found" in r.stdout
    run_it = subprocess.run([sys.executable, str(USER_SCRIPT)], capture_output=True, text=True)
    assert run_it.returncode == 0, run_it.stderr


def test_the_annotations_are_types_not_any(tmp_path):
    """A script that misuses kerf's types fails the check: the annotations
    say float, Curve, List[Curve], not Any."""
    bad = tmp_path / "bad.py"
    bad.write_text("import kerf\n"
                   "c = kerf.Curve([kerf.Bezier([[0.0, 0.0], [1.0, 0.0]])])\n"
                   "a: str = c.length()\n"
                   "loops: int = kerf.offset_region([c], 0.5)\n"
                   "r: kerf.Curve = c.offset(0.5)\n"
                   "kerf.write(3.5, [c])\n")
    r = _mypy(tmp_path, bad)
    assert r.returncode == 1
    for line in (3, 4, 5, 6):
        assert f"bad.py:{line}: error" in r.stdout, r.stdout


def test_offset_region_takes_shapely_geometry_and_arrays():
    """Polygons with holes, multi-geometries and (N, 2) arrays offset as
    their kerf curves do; the areas against shapely's own buffer (GEOS)."""
    sg = pytest.importorskip("shapely.geometry")
    poly = sg.Polygon([(0, 0), (4, 0), (4, 3), (0, 3)], [[(1, 1), (2, 1), (2, 2), (1, 2)]])
    for d in (0.2, -0.2):
        got = kerf.offset_region(poly, d, tol=1e-5)
        geos = poly.buffer(d, quad_segs=256)
        assert sum(c.area for c in got) == pytest.approx(geos.area, rel=1e-5)
    mp = sg.MultiPolygon([sg.box(0, 0, 1, 1), sg.box(3, 0, 4, 1)])
    got = kerf.offset_region(mp, 0.1, tol=1e-5)
    assert len(got) == 2 and sum(c.area for c in got) == pytest.approx(mp.buffer(0.1, quad_segs=256).area, rel=1e-5)
    lines = sg.MultiLineString([[(0, 0), (5, 0)], [(0, 2), (5, 2), (5, 4)]])
    got = kerf.offset_region(lines, 0.3, tol=1e-5, outline=True, cap="round")
    assert sum(c.area for c in got) == pytest.approx(lines.buffer(0.3, quad_segs=256).area, rel=1e-5)
    # arrays: a repeated first point closes the ring; otherwise a polyline
    ring = np.array([[0, 0], [4, 0], [4, 3], [0, 3], [0, 0]], float)
    assert kerf.offset_region(ring, 0.5)[0].area == pytest.approx(12 + 0.5 * 14 + math.pi * 0.25, rel=1e-6)
    path = np.array([[0, 0], [4, 0], [4, 3]], float)
    got = kerf.offset_region(path, 0.5, outline=True, cap="round", tol=1e-5)
    assert got[0].area == pytest.approx(sg.LineString(path).buffer(0.5, quad_segs=256).area, rel=1e-5)
    assert kerf.offset_region([ring, rectangle().translate(10, 0)], 0.5) != []


def test_python_dash_m_kerf_is_the_command():
    # `python -m kerf` as pip, pytest and black run: the same main() as `kerf`
    p = subprocess.run([sys.executable, "-m", "kerf", "--version"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == ["kerf", kerf.__version__]
