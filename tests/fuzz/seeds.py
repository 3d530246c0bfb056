#!/usr/bin/env python3
"""Seed corpora for the fuzz targets (scripts/fuzz), from the tests' own
inputs: tests/data's JSON curves and kerf-plot's example configuration and
G-code for fuzz_plot, and the test shapes (squares, circles' control
polygons, a parabola, crossing lines) encoded in contract.h's number format
for the kernel targets; plus tests/fuzz/regress (inputs that once failed).

    python3 tests/fuzz/seeds.py OUTDIR
"""

import glob
import hashlib
import math
import os
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def num(v):
    """contract.h's fuzz_num: tag < 200 reads ((b - 128) / 16 + (tag % 8) / 128)."""
    b = max(0, min(255, int(round(v * 16)) + 128))
    return bytes([0, b])


def nums(vs):
    return b"".join(num(v) for v in vs)


SHAPES = [
    [0, 0, 4, 0, 4, 4, 0, 4],                      # a square's corners
    [1, 0, 1, 1, 0, 1],                            # a quarter circle's control polygon
    [-1, 1, 0, -1, 1, 1],                          # the parabola (t, t^2)
    [0, 0, 2, 3, 4, -2, 6, 0],                     # an S cubic
    [-2, 0, 2, 0, 0, -2, 0, 2],                    # crossing lines
    [math.cos(a) * 3 for a in range(8)] + [math.sin(a) * 3 for a in range(8)],
]


def kernel_seeds():
    out = []
    for s in SHAPES:
        deg = max(1, len(s) // 2 - 1)
        out.append(bytes([deg % 8, 1]) + nums(s) + nums(s[::-1]))           # bezier, intersect
        out.append(bytes([3, 1, 7]) + nums(s * 2) + bytes([1] * 24))          # bspline
        out.append(bytes([1, 0]) + num(0.5) + num(0.01) + bytes([2]) + num(s[0]) + num(s[1]) +
                   b"".join(bytes([0]) + num(x) for x in s[2:]))              # offset
    return out


def patch_seeds():
    """A paraboloid's bicubic net and a saddle's biquadratic one: for
    fuzz_patch (first byte even, then read_patch's shape byte) and
    fuzz_surface (shape, knobs, d, tol, step, then the net)."""
    nets = []
    for deg, f in ((3, lambda x, y: 0.5 * (x * x + y * y)), (2, lambda x, y: x * y)):
        net = []
        for i in range(deg + 1):
            for j in range(deg + 1):
                x, y = -1 + 2 * i / deg, -1 + 2 * j / deg
                net += [x, y, f(x, y)]
        nets.append((deg, net))
    patch, surface = [], []
    for deg, net in nets:
        shape = (deg - 1) | ((deg - 1) << 2)
        patch.append(bytes([0, shape]) + nums(net) + nums([0.5, 0.25, 0.6]))
        patch.append(bytes([1, shape, 2, 2]) + nums(net + net[:12]))
        for knobs in (0, 1, 0x22, 0x63, 0x32):  # (0x10: the two-patch surface too)
            surface.append(bytes([shape, knobs]) + nums([0.6, 0.01, 0.125]) + nums(net) + bytes([4]))
    return patch, surface


def solve_seeds():
    return [
        bytes([0, 4, 2, 1, 0]) + nums([1, 0, 0, 1, 1, 1, 1, 2] + [0] * 28) + nums([0] * 36) + nums([1, 0] * 12),
        bytes([1, 3, 0]) + nums([1, -2, 2, -1]) + bytes([8]),
        bytes([2, 0, 2]) + nums([-2, 0, 1, 0, -3, 6, 1]) + nums([0.25] * 100) + bytes([50]),
    ]


def region_seeds():
    out = []
    for s in SHAPES[:4]:
        pts = b"".join(bytes([0]) + num(x) for x in s[2:])
        out.append(bytes([1, 0, 0, 2]) + num(s[0]) + num(s[1]) + pts + bytes([1, 2]) + num(1) + num(1) + pts)
    return out


SVG_SEEDS = [
    '<svg xmlns="http://www.w3.org/2000/svg" width="40mm" height="30mm" viewBox="0 0 40 30">'
    '<path d="M2 2h20v10H2z M5 5l3 0 0 3z" fill-rule="evenodd"/>'
    '<g transform="translate(5 5) rotate(30)"><circle cx="10" cy="10" r="4"/>'
    '<ellipse cx="3" cy="2" rx="2" ry="1"/><rect x="1" y="1" width="4" height="3" rx="1"/></g>'
    '<path d="M1 20 C 5 25 10 15 15 20 S 25 25 30 20 Q 35 15 38 20 T 39 28 A 3 2 20 1 0 30 28"/>'
    '<polyline points="1,1 5,5 9,1"/><polygon points="20,20 25,25 20,28"/><line x1="0" y1="0" x2="3" y2="4"/>'
    '<g id="layer1" inkscape:groupmode="layer" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape">'
    '<use href="#p"/></g><path id="p" d="m30 2 4 0 0 4z"/></svg>',
]

DXF_LINES = ["0", "SECTION", "2", "HEADER", "9", "$INSUNITS", "70", "4", "0", "ENDSEC",
             "0", "SECTION", "2", "ENTITIES",
             "0", "LINE", "8", "0", "10", "0", "20", "0", "11", "10", "21", "0",
             "0", "LINE", "8", "0", "10", "10", "20", "0", "11", "0", "21", "0",
             "0", "CIRCLE", "8", "cut", "10", "5", "20", "5", "40", "2",
             "0", "ARC", "8", "0", "10", "20", "20", "5", "40", "3", "50", "0", "51", "90",
             "0", "LWPOLYLINE", "8", "0", "100", "AcDbEntity", "100", "AcDbPolyline", "90", "3", "70", "1", "10", "0", "20", "10", "42", "0.5",
             "10", "5", "20", "10", "10", "5", "20", "15",
             "0", "ENDSEC", "0", "EOF"]


def reader_seeds():
    """fuzz_readers: the first byte picks SVG (0), JSON (1) or DXF (2)."""
    out = [b"\x00" + s.encode() for s in SVG_SEEDS]
    out.append(b"\x02" + "\n".join(DXF_LINES).encode() + b"\n")
    for f in sorted(glob.glob(os.path.join(ROOT, "tests", "data", "*.json"))):
        out.append(b"\x01" + open(f, "rb").read())
    return out


def plot_seeds():
    out = []
    for f in sorted(glob.glob(os.path.join(ROOT, "tests", "data", "*.json"))):
        out.append(b"\x01" + open(f, "rb").read())
    cfg = os.path.join(ROOT, "docs", "plotter-example.cfg")
    if os.path.exists(cfg):
        out.append(b"\x02" + open(cfg, "rb").read())
    out.append(b"\x00G21 G90\nG0 X1 Y1\nM3\nG1 X5 Y1 F600\nG2 X5 Y5 I0 J2\nG1 X1 Y5\nM5\nM2\n")
    out.append(b"\x00(kerf -- a toolpath)\nG0 Z5\nG0 X0 Y0\nG1 Z-1 F200\nG3 X4 Y0 I2 J0 F600\nG0 Z5\n")
    return out


def main(outdir):
    seeds = {t: kernel_seeds() for t in ("bezier", "measure", "bspline", "intersect", "offset")}
    seeds["patch"], seeds["surface"] = patch_seeds()
    seeds["solve"] = solve_seeds()
    seeds["region"] = region_seeds()
    seeds["plot"] = plot_seeds()
    seeds["readers"] = reader_seeds()
    for target, items in seeds.items():
        d = os.path.join(outdir, target)
        os.makedirs(d, exist_ok=True)
        for data in items:
            with open(os.path.join(d, "seed-" + hashlib.sha1(data).hexdigest()[:16]), "wb") as f:
                f.write(data)
        for f in glob.glob(os.path.join(HERE, "regress", target, "*")):
            shutil.copy(f, os.path.join(d, "regress-" + os.path.basename(f)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
