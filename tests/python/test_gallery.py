"""The gallery (docs/gallery/): every drawing offset, rendered from SVG to PNG
(a broken picture fails), and its G-code parsed and measured."""

import pathlib
import sys

import numpy as np
import pytest

cairosvg = pytest.importorskip("cairosvg")
pytest.importorskip("pygcode")
pytest.importorskip("svgelements")
mpimg = pytest.importorskip("matplotlib.image")

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools" / "docs"))
import gallery  # noqa: E402
from test_interchange import _run_gcode  # noqa: E402

OFFSET_RGB = np.array([0x1F, 0x77, 0xB4]) / 255.0


@pytest.mark.parametrize("name", sorted(gallery.CASES))
def test_gallery_picture_renders(tmp_path, name):
    s = gallery.offsets(name, tmp_path)
    # both distances give loops: outward always, inward for these drawings too
    assert all(loops for _, loops in s["passes"])
    png = tmp_path / f"{name}.png"
    cairosvg.svg2png(url=str(s["picture"]), write_to=str(png), output_width=600, background_color="white")
    img = mpimg.imread(str(png))[:, :, :3]
    assert img.shape[1] == 600 and img.shape[0] > 100
    ink = np.any(img < 0.9, axis=2).mean()
    assert 0.01 < ink < 0.6, ink  # something drawn, not a filled blob
    blue = (np.abs(img - OFFSET_RGB).max(axis=2) < 0.08).mean()
    black = (img.max(axis=2) < 0.15).mean()
    assert blue > 0.005 and black > 0.001, (blue, black)


@pytest.mark.parametrize("name", sorted(gallery.CASES))
def test_gallery_gcode_follows_the_offsets(tmp_path, name):
    s = gallery.offsets(name, tmp_path)
    tol = s["tol"]
    cuts, leads, seen = _run_gcode(s["gcode"].read_text())
    assert not leads and {"G21", "G90", "G17", "G00", "G01"} <= seen
    loops = [c for _, ls in s["passes"] for c in ls]
    boxes = [np.concatenate(c.bbox()) for c in loops]

    def dist_to_loops(q):
        best = np.inf
        for c, b in zip(loops, boxes):
            gap = max(b[0] - q[0], q[0] - b[2], b[1] - q[1], q[1] - b[3], 0.0)
            if gap < best:
                best = min(best, c.nearest(q)[2])
        return best

    worst = max(dist_to_loops(q) for p in cuts for q in p.points(5))
    assert worst <= tol, worst
    # every offset point is covered by a move
    for c in loops:
        for seg in c.segments:
            for q in seg.eval(np.linspace(0, 1, 5)):
                assert min(p.distance(q) for p in cuts) <= tol
    st = s["stats"]
    assert st["G1"] + st["G2"] + st["G3"] < s["polyline_moves"] / 2
