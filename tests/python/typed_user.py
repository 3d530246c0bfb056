"""A user's script that calls kerf's public API, checked by `mypy --strict`
(test_habits.py): every call must be typed, so a type checker sees kerf's
annotations, not Any.  It also runs (the test runs it), so the types it
states are the ones kerf returns."""

from __future__ import annotations

import io
import math
import os
import sys
import tempfile
from typing import List

import numpy as np

import kerf
from kerf.batch import FileResult, offset_file, targets_for
from kerf.gcode import GcodeOptions, pocket_passes, toolpath
from kerf.units import length


def square(side: float) -> kerf.Curve:
    pts = [(0.0, 0.0), (side, 0.0), (side, side), (0.0, side)]
    return kerf.Curve([kerf.Bezier([pts[i], pts[(i + 1) % 4]]) for i in range(4)], closed=True)


def main(out_dir: str) -> int:
    c = square(10.0)
    b: kerf.Bezier = c.segments[0]
    p: np.ndarray = b.eval(0.5)
    left, right = b.split(0.5)
    lo, hi = c.bbox()
    area: float = c.area
    turn: int = c.orientation
    star = kerf.BSpline(3, list(range(16)), [[math.cos(i), math.sin(i)] for i in range(15)], periodic=True).to_curve()
    moved = star.translate(20.0, 0.0).rotate(15.0).scale(2.0)
    pl = moved.to_polyline("0.01mm")
    res: kerf.OffsetResult = c.offset("0.5mm", tol=1e-4)
    grown: List[kerf.Curve] = kerf.offset_region([c, moved], 0.5, tol="1e-3mm", join="mitre")
    filled = kerf.fill_region([c], fill="evenodd")
    d_neg, d_pos = star.critical_distances()
    same = res.curve == res.curve and c.almost_equals(c.reversed().reversed())
    buf = io.StringIO()
    kerf.write(buf, grown, format="svg")
    back = kerf.read(io.StringIO(buf.getvalue()))
    path = os.path.join(out_dir, "grown.dxf")
    kerf.write(path, grown, layers=["cut"] * len(grown))
    text, stats = toolpath([(0.5, grown)], 1e-3, GcodeOptions(feed=length("24in")))
    pockets = pocket_passes([c], 1.0, 0.8, 1e-3)
    src = os.path.join(out_dir, "part.svg")
    kerf.write(src, [c], format="svg")
    done: FileResult = offset_file(src, targets_for([src], out_dir, ".json")[0], "1mm", tol=1e-3)
    # surfaces: a bicubic patch, its offset approximated and meshed
    net = [[[i / 3.0, j / 3.0, 0.1 * (i - 1.5) * (j - 1.5)] for j in range(4)] for i in range(4)]
    patch = kerf.Patch(net)
    approx, err = kerf.offset_surface(patch, 0.05, 1e-3)
    mesh = kerf.export_mesh(patch, 0.05, 1e-3, os.path.join(out_dir, "patch.obj"))
    pu, pv = patch.degree
    # shapely and matplotlib
    geom = kerf.to_shapely(grown, tol=1e-3)
    again: List[kerf.Curve] = kerf.from_shapely(geom)
    import matplotlib

    matplotlib.use("Agg")
    ax = kerf.plot(grown)
    print(len(p), left.degree + right.degree, float(lo[0] + hi[0]), area, turn, len(pl), res.error, len(grown),
          len(filled), d_neg < d_pos, same, len(back), stats["loops"], len(text) > 0, len(pockets), done.ok,
          err, len(mesh), pu + pv, len(again), ax is not None, approx is not None)
    return 0 if done.ok and same else 1


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        sys.exit(main(tmp))
