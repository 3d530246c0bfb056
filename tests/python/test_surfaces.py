"""Surfaces from Python: closed forms, ridges, B-spline patches, JSON, pickling."""

import math
import pickle

import numpy as np
import pytest

import kerf


def quadric(alpha, beta):
    lin, sq = [-1.0, 0.0, 1.0], [1.0, -1.0, 1.0]
    return kerf.Patch([[[lin[i], lin[j], 0.5 * (alpha * sq[i] + beta * sq[j])] for j in range(3)] for i in range(3)])


def sphere_band(R):
    h1, h2 = math.pi / 4, math.pi / 8
    lon = [(1, 0, 1), (1, math.tan(h1), math.cos(h1)), (0, 1, 1)]
    lat = [(1, 0, 1), (1, math.tan(h2), math.cos(h2)), (math.cos(2 * h2), math.sin(2 * h2), 1)]
    pts = [[[R * lat[j][0] * lon[i][0], R * lat[j][0] * lon[i][1], R * lat[j][1]] for j in range(3)] for i in range(3)]
    w = [[lon[i][2] * lat[j][2] for j in range(3)] for i in range(3)]
    return kerf.Patch(pts, w)


def test_sphere_offsets_exactly():
    s = sphere_band(2.0)
    for u, v in [(0.1, 0.2), (0.5, 0.5), (0.9, 0.7)]:
        f = s.frame(u, v)
        assert np.linalg.norm(f["point"]) == pytest.approx(2.0, abs=1e-14)
        assert f["k_max"] == pytest.approx(0.5, abs=1e-12) and f["k_min"] == pytest.approx(0.5, abs=1e-12)
        o = s.offset_frame(1.5, u, v)
        assert np.linalg.norm(o["point"]) == pytest.approx(3.5, abs=1e-13)
        assert o["K"] == pytest.approx(1 / 3.5**2, abs=1e-12)


def test_quadric_curvatures_and_critical_distance():
    q = quadric(1.75, 2.0)
    f = q.frame(0.5, 0.5)
    assert (f["k_max"], f["k_min"]) == (pytest.approx(-1.75), pytest.approx(-2.0))
    r = q.curvature_range()
    assert r["d_pos"] == pytest.approx(0.5, abs=1e-9) and math.isinf(r["d_neg"])
    with pytest.raises(kerf.DegenerateError):
        q.offset_frame(0.5, 0.5, 0.5)  # the vertex is a ridge point at d = 1/beta


def test_paraboloid_ridges_are_circles():
    q = quadric(2.0, 2.0)
    rs = q.ridges(0.6, grid=64)
    assert {r["which"] for r in rs} == {"k_min", "k_max"}
    r = next(r for r in rs if r["which"] == "k_min")
    assert r["closed"]
    x = 2 * r["uv"] - 1
    assert np.allclose(np.hypot(x[:, 0], x[:, 1]), math.sqrt(1.2**2 - 1) / 2, atol=1e-9)
    assert q.ridges(0.4) == []


def test_bspline_surface_patches_split_elevate_json_pickle(tmp_path):
    rng = np.random.default_rng(5)
    pts = rng.uniform(-1, 1, size=(5, 4, 3))
    w = rng.uniform(0.5, 2, size=(5, 4))
    s = kerf.Surface(pts, w, degree=(2, 2), knots=[[0, 0, 0, 1, 2, 3, 3, 3], [0, 0, 0, 1, 2, 2, 2]])
    assert s.domain == ((0.0, 3.0), (0.0, 2.0))
    assert len(s.patches()) == 3 * 2
    # patches join: the surface is continuous across span boundaries
    for u in (1.0, 2.0):
        assert np.allclose(s.eval(u - 1e-12, 0.5), s.eval(u + 1e-12, 0.5), atol=1e-9)
    p = s.patches()[0][0]
    lo, hi = p.split(0.3)
    assert np.allclose(lo.eval(1.0, 0.4), p.eval(0.3, 0.4), atol=1e-13)
    assert np.allclose(p.elevate(1, 2).eval(0.2, 0.7), p.eval(0.2, 0.7), atol=1e-13)
    f = tmp_path / "s.json"
    kerf.io.dump([s], f)
    (back,) = kerf.io.load(f)
    assert np.allclose(back.eval(1.3, 0.7), s.eval(1.3, 0.7), atol=1e-14)
    again = pickle.loads(pickle.dumps(s))
    assert np.allclose(again.eval(2.5, 1.5), s.eval(2.5, 1.5), atol=1e-15)
    # the minimal form: one Bezier patch, no knots
    (one,) = kerf.io.loads('{"surface": {"degree": [1, 1], "points": [[[0,0,0],[0,1,0]],[[1,0,0],[1,1,1]]]}}')
    assert np.allclose(one.eval(0.5, 0.5), [0.5, 0.5, 0.25])
    assert np.allclose(one.frame(0.0, 0.0)["normal"], [0, 0, 1])


@pytest.mark.parametrize("text, expect", [
    ('{"surface": {"points": [[0, 0, 0]]}}', "rows of [x, y, z]"),
    ('{"surface": {"points": [[[0,0,0],[0,1,0]],[[1,0,0],[1,1,"x"]]]}}', "expected"),
    ('{"surface": {"points": [[[0,0,0],[0,1,0]],[[1,0,0],[1,1,1e999]]]}}', "non-finite"),
    ('{"surface": {"degree": [3, 3], "points": [[[0,0,0],[0,1,0]],[[1,0,0],[1,1,1]]]}}', "one patch of degree"),
    ('{"surface": 5}', "an object with 'points'"),
])
def test_bad_surface_json(text, expect):
    with pytest.raises(kerf.io.FormatError) as e:
        kerf.io.loads(text)
    assert expect in str(e.value)


def test_offset_approx_from_python():
    q = quadric(1.75, 2.0)
    for method in ("lsq", "net"):
        s, err = q.offset_approx(0.1, 1e-3, method=method)
        assert err <= 1e-3
        # spot check: approximation points at distance 0.1 from the paraboloid
        for u, v in [(0.3, 0.4), (0.8, 0.1)]:
            x = s.eval(u, v)
            assert abs(np.linalg.norm(x - q.offset_frame(0.1, u, v)["point"])) < 0.05
    with pytest.warns(kerf.ToleranceWarning):
        s, err = q.offset_approx(0.1, 1e-9, method="net", max_level=1)
    assert err > 1e-9


@pytest.mark.skipif(not kerf._kerf.have_mesh_exporter(), reason="built without OpenMesh")
@pytest.mark.parametrize("ext", [".obj", ".ply", ".off", ".stl"])
def test_exported_meshes_read_back_by_meshio(tmp_path, ext):
    meshio = pytest.importorskip("meshio")
    s = sphere_band(2.0)
    path = tmp_path / f"band{ext}"
    m = kerf.export_mesh(s, 0.5, 1e-3, path)
    assert m["error"] <= 1e-3
    back = meshio.read(path)
    tri = np.concatenate([c.data for c in back.cells if c.type == "triangle"])
    assert len(tri) == len(m["triangles"])
    pts = back.points
    # STL repeats vertices per triangle; the others share them
    if ext != ".stl":
        assert len(pts) == len(m["vertices"])
    # every vertex at distance |d| from the progenitor sphere (radius 2): |x| = 2.5
    # (OpenMesh's writers store floats: about 1e-7 relative)
    assert np.abs(np.linalg.norm(pts, axis=1) - 2.5).max() < 1e-6
    # consistent orientation: every triangle faces outwards
    a, b, c = pts[tri[:, 0]], pts[tri[:, 1]], pts[tri[:, 2]]
    n = np.cross(b - a, c - a)
    assert np.all(np.einsum("ij,ij->i", n, a) > 0)
    # every edge inside the patch is shared by exactly two triangles, in opposite directions
    edges = {}
    for t in tri:
        for i in range(3):
            e = (int(t[i]), int(t[(i + 1) % 3]))
            edges[e] = edges.get(e, 0) + 1
    if ext != ".stl":
        assert all(v == 1 for v in edges.values())  # no edge twice in the same direction


def test_surface_offset_cli(tmp_path):
    from test_io_cli import run_kerf

    src = tmp_path / "q.json"
    q = quadric(1.75, 2.0)
    kerf.io.dump([kerf.Surface(q.points)], src)
    p = run_kerf("surface-offset", src, "-d", "0.1", "--tol", "1e-3", "-o", tmp_path / "o.json")
    assert p.returncode == 0, p.stderr
    (approx,) = kerf.io.load(tmp_path / "o.json")
    assert isinstance(approx, kerf.Surface)
    assert "error" in p.stdout and "cusp-free offsets for -inf < d < 0.5" in p.stdout
    if kerf._kerf.have_mesh_exporter():
        p = run_kerf("surface-offset", src, "-d", "0.1", "--tol", "1e-3", "-o", tmp_path / "o.ply")
        assert p.returncode == 0, p.stderr
        assert (tmp_path / "o.ply").stat().st_size > 0
    p = run_kerf("surface-offset", src, "-d", "0.1", "-o", tmp_path / "o.xyz")
    assert p.returncode == 2 and "unknown output format" in p.stderr
    bad = tmp_path / "bad.json"
    bad.write_text('{"segments": [{"points": [[0, 0], [1, 1]]}]}')
    p = run_kerf("surface-offset", bad, "-d", "0.1", "-o", tmp_path / "o.obj")
    assert p.returncode == 2 and "expected one surface" in p.stderr
    assert not (tmp_path / "o.obj").exists()


def test_surface_offset_cli_says_a_missed_tolerance_in_one_line(tmp_path):
    # past the critical distance at tol 1e-8 the fit stops at max_level (its
    # error there is 3.7e-7): the warning is one plain line on stdout (no
    # Python warning with a source line on stderr), the result is written,
    # and the exit status is 3
    from test_io_cli import run_kerf

    src = tmp_path / "q.json"
    kerf.io.dump([kerf.Surface(quadric(1.75, 2.0).points)], src)
    p = run_kerf("surface-offset", src, "-d", "1.2", "--tol", "1e-8", "-o", tmp_path / "o.json")
    assert p.returncode == 3, p.stderr
    assert "** warning: max_level 6 reached" in p.stdout
    assert "Warning" not in p.stderr and ".py" not in p.stderr
    assert (tmp_path / "o.json").exists()


def test_self_intersections_from_python():
    q = quadric(1.75, 2.0)
    assert q.self_intersections(0.45) == []
    (c,) = q.self_intersections(0.55)
    x, y = 2 * c["st"][:, 0] - 1, 2 * c["st"][:, 1] - 1
    assert np.allclose(1.75**2 * x**2 + 4 * y**2, 4 * 0.55**2 - 1, atol=1e-9)
    assert np.allclose(c["points"][:, 1], 0, atol=1e-9)
    assert len(q.self_intersections(0.6)) == 2
    assert not c["isolated"]
    # the paraboloid of revolution: the circle a^2 (x^2 + y^2) = (a d)^2 - 1
    # of pre-images meets in the one point (0, 0, ((a d)^2 + 1) / (2 a))
    (p,) = quadric(2.0, 2.0).self_intersections(0.6)
    assert p["isolated"] and p["closed"]
    x, y = 2 * p["st"][:, 0] - 1, 2 * p["st"][:, 1] - 1
    assert np.allclose(np.hypot(x, y), math.sqrt(1.44 - 1) / 2, atol=1e-9)
    assert np.allclose(p["points"], [0, 0, 2.44 / 4], atol=1e-9)


def torus(R=3.0, r=1.0):
    """The NURBS torus: degree (2, 2), 9 x 9 net, double interior knots (16 patches)."""
    h = math.sqrt(0.5)
    circ = [(1, 0, 1), (1, 1, h), (0, 1, 1), (-1, 1, h), (-1, 0, 1), (-1, -1, h), (0, -1, 1), (1, -1, h), (1, 0, 1)]
    tube = [(R + r * x, r * y, w) for x, y, w in circ]
    pts = [[[tx * cx, tx * cy, tz] for tx, tz, _ in tube] for cx, cy, _ in circ]
    w = [[cw * tw for _, _, tw in tube] for _, _, cw in circ]
    k = [0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4]
    return kerf.Surface(pts, w, degree=(2, 2), knots=[k, k])


def test_multi_patch_mesh_is_watertight_torus(tmp_path):
    s = torus()
    assert len(s.patches()) == 16
    d, tol = 0.25, 2e-3
    m = s.offset_mesh(d, tol)
    v, t = m["vertices"], m["triangles"].astype(np.int64)
    assert m["error"] <= tol
    # every vertex on the offset torus: distance 1 + d from the tube's centre circle
    rho = np.hypot(v[:, 0], v[:, 1])
    assert np.abs(np.hypot(rho - 3.0, v[:, 2]) - (1.0 + d)).max() < 1e-12
    # watertight and consistently oriented: every directed edge once, its reverse once
    directed = {}
    for a, b, c in t:
        for e in ((a, b), (b, c), (c, a)):
            directed[e] = directed.get(e, 0) + 1
    assert all(n == 1 for n in directed.values())
    assert all((b, a) in directed for a, b in directed)
    # a torus: V - E + F = 0
    assert len(v) - len(directed) // 2 + len(t) == 0
    # outward: triangle normals away from the tube's centre circle
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    n = np.cross(b - a, c - a)
    cen = np.column_stack([3.0 * a[:, 0] / np.hypot(a[:, 0], a[:, 1]), 3.0 * a[:, 1] / np.hypot(a[:, 0], a[:, 1]),
                           np.zeros(len(a))])
    assert np.all(np.einsum("ij,ij->i", n, a - cen) > 0)
    if kerf._kerf.have_mesh_exporter():
        meshio = pytest.importorskip("meshio")
        path = tmp_path / "torus.ply"
        kerf.export_mesh(s, d, tol, path)
        back = meshio.read(path)
        tri = np.concatenate([c.data for c in back.cells if c.type == "triangle"])
        assert len(back.points) == len(v) and len(tri) == len(t)


def test_offset_surface_of_a_torus_from_python():
    s = torus()
    approx, err = kerf.offset_surface(s, 0.25, 1e-3)
    assert err <= 1e-3
    # points of the approximation on the offset torus (tube radius 1.25) within tol
    for u, v in [(0.3, 0.7), (1.9, 3.2), (3.5, 0.1)]:
        x = approx.eval(u, v)
        assert abs(np.hypot(np.hypot(x[0], x[1]) - 3.0, x[2]) - 1.25) <= 1e-3


@pytest.mark.skipif(not kerf._kerf.have_mesh_exporter(), reason="the OpenMesh exporter was not built")
@pytest.mark.parametrize("ext", [".obj", ".ply", ".off", ".stl"])
def test_the_exporter_writes_every_face_or_nothing(tmp_path, ext):
    # OpenMesh's add_face refuses a face at an edge of more than two
    # triangles, between two triangles wound against each other, or at a
    # vertex whose fan is already closed, and its writers then write the
    # rest: kerf refuses the whole mesh (DegenerateError naming the triangle)
    # and leaves no file, and for a manifold mesh says the counts written
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [2, 2, 0], [2, 3, 0]], float)
    N = np.tile([0.0, 0.0, 1.0], (len(V), 1))
    K = np.zeros(len(V))
    cases = {
        "more than two triangles": [[0, 1, 2], [1, 0, 3], [0, 1, 4]],
        "wound against each other": [[0, 1, 2], [0, 1, 3]],
        "repeats a vertex": [[0, 1, 1]],
        # a closed fan around vertex 0, then one more face at it
        "non-manifold vertex": [[0, 1, 2], [0, 2, 4], [0, 4, 1], [0, 5, 6]],
    }
    for why, T in cases.items():
        out = tmp_path / ("bad" + ext)
        with pytest.raises(kerf.DegenerateError, match=why):
            kerf._kerf.mesh_write(V, N, K, K, np.array(T, np.uint32), str(out))
        assert not out.exists() and list(tmp_path.iterdir()) == []
    good = tmp_path / ("good" + ext)
    T = np.array([[0, 1, 2], [1, 0, 3], [0, 2, 4]], np.uint32)
    assert kerf._kerf.mesh_write(V, N, K, K, T, str(good)) == (7, 3)
    import meshio

    back = meshio.read(str(good))
    assert sum(len(c.data) for c in back.cells) == 3


@pytest.mark.skipif(not kerf._kerf.have_mesh_exporter(), reason="the OpenMesh exporter was not built")
def test_the_torus_past_its_tube_radius_is_written_whole_in_every_format(tmp_path):
    # issue 28's case: the NURBS torus offset by 3.5 (past its tube radius 1):
    # the in-memory triangles, the counts the exporter says it wrote and what
    # meshio reads back agree in all four formats (OpenMesh's writers had
    # dropped 193 of 89 806 faces silently)
    import meshio

    for ext in (".obj", ".ply", ".off", ".stl"):
        m = kerf.export_mesh(torus(), 3.5, 3e-3, tmp_path / ("t" + ext))
        back = meshio.read(str(tmp_path / ("t" + ext)))
        assert m["written"] == (len(m["vertices"]), len(m["triangles"]))
        assert sum(len(c.data) for c in back.cells) == len(m["triangles"])
        assert len(back.points) == len(m["vertices"])


@pytest.mark.skipif(not kerf._kerf.have_mesh_exporter(), reason="the OpenMesh exporter was not built")
def test_surface_offset_cli_refuses_a_mesh_that_is_not_manifold(tmp_path, monkeypatch, capsys):
    # the kernel's mesh at fault (made so here: its first triangle twice,
    # every edge of it twice in one direction) is exit 1 with the exporter's
    # message naming the triangles, and no file
    from kerf import cli, surfaces

    real = surfaces.Surface.offset_mesh

    def broken(self, d, tol, trim=True):
        m = real(self, d, tol, trim=trim)
        m["triangles"] = np.vstack([m["triangles"], m["triangles"][:1]])  # the first triangle twice
        return m

    monkeypatch.setattr(surfaces.Surface, "offset_mesh", broken)
    src, out = tmp_path / "q.json", tmp_path / "o.obj"
    kerf.io.dump([kerf.Surface(quadric(1.75, 2.0).points)], src)
    assert cli.main(["surface-offset", str(src), "-d", "0.1", "--tol", "1e-2", "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert "not manifold" in err and "triangles 0 and" in err
    assert not out.exists()
