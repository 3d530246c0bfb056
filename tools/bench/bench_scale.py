#!/usr/bin/env python3
"""Scale benchmark: the time and peak memory of kerf's whole jobs on big
inputs, at 1x, 10x and 100x sizes, with the growth exponent between sizes
(log(t2 / t1) / log(n2 / n1): 1 is linear), and GEOS (shapely) on the
polygon rows in the same run.  Every case runs in its own process, so its
peak memory (ru_maxrss) is its own; the detail gives the output's size
(segments; GEOS: coordinates) and the bytes per output segment: the peak
memory the job added over the process's baseline, divided by the output
segments.  Figures, not a test.

Rows (the sizes are 1x, 10x, 100x of the first):
  polygon    a convex closed polygon of n edges, trimmed offset (API; GEOS buffer)
  polyline   an open zigzag polyline of n edges, trimmed offset (API; GEOS offset_curve)
  circles    n separate circles in one SVG (the CLI: kerf offset in.svg -o out.json)
  selfcross  a closed self-crossing path of n segments in an SVG (the CLI)
  dxf        a DXF of n LINE entities, n / 4 squares (the CLI)
  column, row, grid, scatter
             n stars (closed cubic B-splines) in a column, a row, a grid and
             scattered at random, trimmed offset at tol = 1e-4 of a star's
             size (API; GEOS on the stars flattened within tol)
  chain      one short open chain of 6 cubics: the fixed cost of a call (n calls)
  planner    kerf-plot --dry-run on n mm of 0.1 mm chords at look-ahead 4096
             (the real-time factor: planned time / wall time)

    python3 tools/bench/bench_scale.py [--rows polygon,circles,...] [--scale 0.1]
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

SIZES = {  # the 1x size of each row (planner: mm of chords)
    "polygon": 1000, "polyline": 1000, "circles": 200, "selfcross": 2000, "dxf": 200,
    "column": 100, "row": 100, "grid": 100, "scatter": 100, "chain": 10, "planner": 100,
}
POLYGON_ROWS = ("polygon", "polyline", "column", "row", "grid", "scatter")
STAR = 9.0  # a star's size (the bench_trim star)
LOOKAHEAD = 4096  # the planner row's buffer (--lookahead)


# ---- inputs --------------------------------------------------------------------------


def polygon_points(n):
    import numpy as np

    a = 2 * math.pi * np.arange(n) / n
    return np.c_[100 * np.cos(a), 100 * np.sin(a)]


def zigzag_points(n):
    import numpy as np

    x = np.arange(n + 1) * 1.0
    return np.c_[x, np.where(np.arange(n + 1) % 2 == 0, 0.0, 3.0)]


def star_places(layout, n):
    import numpy as np

    if layout == "column":
        return [(0.0, 12.0 * i) for i in range(n)]
    if layout == "row":
        return [(12.0 * i, 0.0) for i in range(n)]
    if layout == "grid":
        k = int(math.ceil(math.sqrt(n)))
        return [(12.0 * (i % k), 12.0 * (i // k)) for i in range(n)]
    rng = np.random.default_rng(1)  # scatter: a square with room for twice the stars
    side = 12.0 * math.sqrt(2 * n)
    return [tuple(p) for p in rng.uniform(0, side, (n, 2))]


def star(cx, cy):
    import kerf

    pat = [2.0, 4.0, 4.5]
    n = 5 * len(pat)
    pts = [[cx + pat[i % 3] * math.cos(2 * math.pi * (i + 0.5) / n),
            cy + pat[i % 3] * math.sin(2 * math.pi * (i + 0.5) / n)] for i in range(n)]
    return kerf.BSpline(3, range(n + 1), pts, periodic=True).to_curve()


def write_circles_svg(path, n):
    k = int(math.ceil(math.sqrt(n)))
    body = "".join(f'<circle cx="{5 + 10 * (i % k)}" cy="{5 + 10 * (i // k)}" r="3"/>' for i in range(n))
    side = 10 * k
    with open(path, "w") as f:
        f.write(f'<svg xmlns="http://www.w3.org/2000/svg" width="{side}mm" height="{side}mm" '
                f'viewBox="0 0 {side} {side}">{body}</svg>')


def write_selfcross_svg(path, n):
    # a rose r = 40 + 30 cos(7 t) wound 13 times round, as n line segments:
    # it crosses itself everywhere
    pts = []
    for i in range(n):
        t = 2 * math.pi * 13 * i / n
        r = 40 + 30 * math.cos(7 * t / 13 * 12.9)
        pts.append(f"{100 + r * math.cos(t):.5f} {100 + r * math.sin(t):.5f}")
    with open(path, "w") as f:
        f.write('<svg xmlns="http://www.w3.org/2000/svg" width="200mm" height="200mm" viewBox="0 0 200 200">'
                f'<path fill-rule="evenodd" d="M {" L ".join(pts)} Z"/></svg>')


def write_dxf(path, n):
    import ezdxf

    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = 4
    msp = doc.modelspace()
    k = int(math.ceil(math.sqrt(n / 4)))
    for i in range(n // 4):
        x, y = 10.0 * (i % k), 10.0 * (i // k)
        sq = [(x, y), (x + 6, y), (x + 6, y + 6), (x, y + 6)]
        for a in range(4):
            msp.add_line(sq[a], sq[(a + 1) % 4])
    doc.saveas(path)


def write_chords_json(path, n_mm):
    # a square spiral of 0.1 mm chords, n_mm long, inside 100 x 100 mm
    pts, x, y, step, leg, d = [], 50.0, 50.0, 0.1, 1, 0
    dirs = [(1, 0), (0, 1), (-1, 0), (0, -1)]
    total = 0.0
    pts.append([x, y])
    while total < n_mm:
        for _ in range(leg):
            x += dirs[d][0] * step
            y += dirs[d][1] * step
            pts.append([round(x, 4), round(y, 4)])
            total += step
            if total >= n_mm:
                break
        d = (d + 1) % 4
        if d % 2 == 0:
            leg += 1
        if leg * step > 95:
            leg = 1
            x, y = 50.0, 50.0
    segs = [{"degree": 1, "points": [pts[i], pts[i + 1]]} for i in range(len(pts) - 1)]
    with open(path, "w") as f:
        json.dump({"segments": segs, "closed": False}, f)


# ---- the workers (one case per process) ---------------------------------------------


def work_api(row, n, impl):
    import numpy as np

    import kerf

    tol = 1e-4 * (200 if row in ("polygon",) else STAR if row not in ("polyline", "chain") else 3)
    if row in ("polygon", "polyline"):
        closed = row == "polygon"
        P, d = (polygon_points(n), 1.0) if closed else (zigzag_points(n), 0.25)
        if impl == "geos":
            from shapely.geometry import LineString, Polygon

            quad = max(1, int(math.ceil(math.pi / (4 * math.acos(1 - tol / d)))))
            g = Polygon(P) if closed else LineString(P)
            t0 = time.perf_counter()
            r = g.buffer(d, quad_segs=quad) if closed else g.offset_curve(d, quad_segs=quad)
            size = len(r.exterior.coords) if closed else len(getattr(r, "coords", []))
            return time.perf_counter() - t0, size
        m = len(P) if closed else len(P) - 1
        c = kerf.Curve([kerf.Bezier([P[i], P[(i + 1) % len(P)]]) for i in range(m)], closed=closed)
        t0 = time.perf_counter()
        out = kerf.offset_region([c], d, tol=tol)
        return time.perf_counter() - t0, sum(len(x) for x in out)
    if row == "chain":
        segs = [kerf.Bezier([[3 * i, 0], [3 * i + 1, 2 - (i % 2) * 4], [3 * i + 2, -2 + (i % 2) * 4],
                             [3 * i + 3, 0]]) for i in range(6)]
        c = kerf.Curve(segs)
        t0 = time.perf_counter()
        for _ in range(n):
            kerf.offset_region([c], 0.3, tol=tol)
        return time.perf_counter() - t0, n
    # stars
    curves = [star(x, y) for x, y in star_places(row, n)]
    d = 0.5
    if impl == "geos":
        import shapely
        from shapely.geometry import Polygon

        from bench_trim import flatten

        geoms = [Polygon(flatten(c, tol)) for c in curves]
        quad = max(1, int(math.ceil(math.pi / (4 * math.acos(1 - tol / abs(d))))))
        t0 = time.perf_counter()
        res = shapely.unary_union([g.buffer(d, quad_segs=quad) for g in geoms])
        return time.perf_counter() - t0, int(shapely.get_num_coordinates(res))
    t0 = time.perf_counter()
    out = kerf.offset_region(curves, d, tol=tol)
    return time.perf_counter() - t0, sum(len(x) for x in out)


def kerf_cli():
    exe = os.path.join(os.path.dirname(sys.executable), "kerf")
    return [exe] if os.path.exists(exe) else [sys.executable, "-m", "kerf.cli"]


def case_command(row, n, impl, tmp):
    """The command of one case, and its input's path (a file row) or None."""
    if row in ("circles", "selfcross", "dxf"):
        src = os.path.join(tmp, f"{row}-{n}.{'dxf' if row == 'dxf' else 'svg'}")
        make_input(row, n, src)
        return kerf_cli() + ["offset", src, "-d", "0.5", "-o", os.path.join(tmp, "out.json")]
    if row == "planner":
        src = os.path.join(tmp, f"chords-{n}.json")
        make_input(row, n, src)
        return [helper_output("from kerf.cli import _kerf_plot_binary; print(_kerf_plot_binary())"), "--dry-run",
                "--no-order", "--set", f"motion.lookahead={LOOKAHEAD}", "--set", "machine.width=100",
                "--set", "machine.height=100", "plot", src]
    return [sys.executable, os.path.abspath(__file__), "--worker", row, str(n), impl]


# The inputs are written, and kerf's paths found, in processes of their own:
# a child's peak memory (ru_maxrss) starts from its parent's size at the
# fork, and ezdxf building 20 000 entities made this process 121 MB.
WRITERS = {"circles": "write_circles_svg", "selfcross": "write_selfcross_svg", "dxf": "write_dxf",
           "planner": "write_chords_json"}


def make_input(row, n, path):
    if not os.path.exists(path):
        subprocess.run([sys.executable, os.path.abspath(__file__), "--make", row, str(n), path], check=True)


def helper_output(code):
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()


def run_case(row, n, impl, tmp):
    """(seconds, peak MB, detail) of one case in its own process."""
    cmd = case_command(row, n, impl, tmp)
    with tempfile.TemporaryFile("w+") as fo, tempfile.TemporaryFile("w+") as fe:
        t0 = time.perf_counter()
        p = subprocess.Popen(cmd, stdout=fo, stderr=fe, text=True)
        _, status, ru = os.wait4(p.pid, 0)  # (its own peak memory: ru_maxrss, KB)
        wall = time.perf_counter() - t0
        p.returncode = os.waitstatus_to_exitcode(status)
        fo.seek(0)
        fe.seek(0)
        out, err = fo.read(), fe.read()
    rss = ru.ru_maxrss / 1024.0
    if p.returncode != 0:
        return wall, rss, "FAILED: " + (err.strip().splitlines() or ["?"])[-1][:80]
    if row == "planner":
        est = float(out.split("time estimate ")[1].split()[0])
        blocks = int(out.split("blocks ")[1].split()[0])
        return wall, rss, f"{est / wall:.0f}x real time, {wall / blocks * 1e6:.1f} us/block"
    if cmd[0] == sys.executable and "--worker" in cmd:
        t, size, base = json.loads(out.strip().splitlines()[-1])
        return t, rss, f"output {size}" + per_segment(rss - base / 1024.0, size if row != "chain" else 0)
    if row in ("circles", "selfcross", "dxf"):
        with open(os.path.join(tmp, "out.json")) as f:
            doc = json.load(f)  # (one loop is written as itself)
            segs = sum(len(loop["segments"]) for loop in doc.get("loops", [doc]))
        return wall, rss, f"output {segs}" + per_segment(rss - CLI_BASE_MB, segs)
    return wall, rss, ""


# the CLI rows' baseline: the peak memory of the interpreter with kerf and its
# readers' libraries imported (measured once, in main)
CLI_BASE_MB = 0.0


def per_segment(mb, segs):
    """', N bytes per output segment': the peak memory the job added, per
    segment of its output (its inputs' and its working memory included)."""
    if segs <= 0:
        return ""
    return f", {max(0.0, mb) * 1048576 / segs:.0f} B/segment"


def cli_base_mb():
    code = ("import resource, kerf.cli, kerf.svg, kerf.dxf, svgelements, ezdxf; "
            "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)")
    return float(helper_output(code) or 0) / 1024.0


def main():
    global LOOKAHEAD, CLI_BASE_MB
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rows", default=",".join(SIZES))
    ap.add_argument("--scale", type=float, default=1.0, help="multiply the sizes (0.1: a quick pass)")
    ap.add_argument("--steps", type=int, default=3, help="sizes per row: 1x, 10x, 100x")
    ap.add_argument("--lookahead", type=int, default=4096, help="the planner row's buffer, blocks")
    ap.add_argument("--worker", nargs=3, help=argparse.SUPPRESS)
    ap.add_argument("--make", nargs=3, help=argparse.SUPPRESS)
    args = ap.parse_args()
    LOOKAHEAD = args.lookahead
    if args.make:
        row, n, path = args.make
        globals()[WRITERS[row]](path, int(n))
        return 0
    if args.worker:
        import resource

        row, n, impl = args.worker
        base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # (KB, the imports' and the input's)
        t, size = work_api(row, int(n), impl)
        print(json.dumps([t, size, base]))
        return 0
    import importlib.util

    geos = importlib.util.find_spec("shapely") is not None  # (not imported here: see WRITERS)
    CLI_BASE_MB = cli_base_mb()
    print(f"{'row':10} {'impl':5} {'n':>8} {'time s':>9} {'peak MB':>8} {'growth':>7}  detail")
    with tempfile.TemporaryDirectory() as tmp:
        for row in args.rows.split(","):
            impls = ["kerf"] + (["geos"] if geos and row in POLYGON_ROWS else [])
            for impl in impls:
                prev = None
                for k in range(args.steps):
                    n = max(1, int(round(SIZES[row] * args.scale * 10 ** k)))
                    t, rss, detail = run_case(row, n, impl, tmp)
                    g = f"{math.log(t / prev[1]) / math.log(n / prev[0]):7.2f}" if prev and t > 0 and prev[1] > 0 \
                        else "       "
                    print(f"{row:10} {impl:5} {n:8d} {t:9.3f} {rss:8.1f} {g}  {detail}", flush=True)
                    prev = (n, t)
                    if detail.startswith("FAILED"):
                        break
    return 0


if __name__ == "__main__":
    sys.exit(main())
