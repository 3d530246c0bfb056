#!/usr/bin/env python3
"""Peer benchmark: kerf against kurbo on kerf's own cubic set.

Builds the kurbo harness (tools/bench/kurbo_harness, kurbo 0.13.1 from
crates.io) with cargo, then for every curve of the set and every relative
tolerance 1e-3 .. 1e-6 (of the curve's size) offsets it with kerf (`auto` and,
for reference, `pnc-cubic`) and with kurbo, and measures every result with
kerf's independent checker (kerf_curve_offset_error: dense sampling with
global nearest points, both directions) -- the same for both.  Prints, per
case: segments, control points, achieved error / tol, and time per offset and
per output segment.  Both are timed inside their own processes: kurbo in its
harness, kerf in `kerf_bench_offset` (tools/bench/bench_offset.c, the same
protocol, built here with CMake in Release like the wheel); each harness is
run three times, interleaved, and the best time per job kept.  The results
are computed again through the Python binding for the checker (the harness
prints its segment counts, which must agree).  Figures, not a test.

    python3 tools/bench/bench_offset.py [--quick]
"""

import argparse
import os
import pathlib
import shutil
import subprocess
import sys

import numpy as np

import kerf

ROOT = pathlib.Path(__file__).resolve().parents[2]
HARNESS = ROOT / "tools" / "bench" / "kurbo_harness"

# kerf's curve set: planar cubics of different character (size ~ 1..4).
METHODS = ("auto", "pnc-cubic")

CURVES = {
    "one-inflection S": [[0, 0], [1, 2], [3, -1], [4, 1]],
    "C arc-like": [[0, 0], [0, 2], [3, 2], [3, 0]],
    "flat, near-straight": [[0, 0], [1, 0.1], [2, -0.1], [3, 0]],
    "tight turn": [[0, 0], [2, 0], [2, 0.8], [0, 0.8]],
    "asymmetric": [[0, 0], [0.2, 1.5], [3.5, 1.2], [4, -0.5]],
}


def build_harness():
    cargo = shutil.which("cargo")
    if not cargo:
        return None
    target = ROOT / "build" / "kurbo_harness"
    r = subprocess.run([cargo, "build", "--release", "--quiet", "--manifest-path", str(HARNESS / "Cargo.toml"),
                        "--target-dir", str(target)], capture_output=True, text=True)
    if r.returncode != 0:
        print("kurbo harness did not build:\n" + r.stderr, file=sys.stderr)
        return None
    return target / "release" / "kurbo_harness"


def build_kerf_harness():
    cmake = shutil.which("cmake")
    if not cmake:
        return None
    build = ROOT / "build" / "bench-release"
    gen = ["-G", "Ninja"] if shutil.which("ninja") else []
    for cmd in ([cmake, "-S", str(ROOT), "-B", str(build), *gen, "-DCMAKE_BUILD_TYPE=Release",
                 "-DKERF_BUILD_TESTS=OFF", "-DKERF_BUILD_PLOT=OFF", "-DKERF_BUILD_MESH=OFF",
                 "-DKERF_BUILD_SHARED=OFF"],
                [cmake, "--build", str(build), "--target", "kerf_bench_offset"]):
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            print("kerf harness did not build:\n" + r.stdout + r.stderr, file=sys.stderr)
            return None
    return build / "tools" / "bench" / "kerf_bench_offset"


def job_text(jobs):
    return "".join(f"{d!r} {tol!r} " + " ".join(repr(float(v)) for v in np.ravel(p)) + "\n" for d, tol, p in jobs)


def run_kerf(exe, jobs, method):
    r = subprocess.run([str(exe), method], input=job_text(jobs), capture_output=True, text=True, check=True)
    return [(float(v[0]), int(v[1])) for v in (line.split() for line in r.stdout.splitlines())]


def run_kurbo(exe, jobs):
    r = subprocess.run([str(exe)], input=job_text(jobs), capture_output=True, text=True, check=True)
    out = []
    for line in r.stdout.splitlines():
        v = line.split()
        t, n = float(v[0]), int(v[1])
        cub = np.array(v[2:], dtype=float).reshape(n, 4, 2)
        out.append((t, cub))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="two curves, two tolerances")
    args = ap.parse_args()
    exe = build_harness()
    kexe = build_kerf_harness()
    if kexe is None:
        sys.exit("bench_offset: kerf_bench_offset could not be built (cmake and a C compiler are needed)")
    rels = [1e-3, 1e-6] if args.quick else [1e-3, 1e-4, 1e-5, 1e-6]
    curves = dict(list(CURVES.items())[:2]) if args.quick else CURVES
    print(f"kerf {kerf.__version__} vs kurbo 0.13.1 (offset_cubic); d = 0.1 x size; errors by kerf's checker; "
          "both timed in-process (best of 3 interleaved rounds)")
    print(f"{'curve':22} {'tol/size':>8} {'impl':10} {'segs':>5} {'ctrl':>5} {'err/tol':>8} "
          f"{'us/offset':>10} {'us/seg':>8}")
    totals = {}
    for name, pts in curves.items():
        pts = np.array(pts, dtype=float)
        chain = kerf.Curve([kerf.Bezier(pts)])
        lo, hi = chain.bbox()
        size = float(np.hypot(*(hi - lo)))
        d = 0.1 * size
        jobs = [(d, rel * size, pts) for rel in rels]
        # three interleaved rounds of each harness; the best time per job
        ktime = {m: [float("inf")] * len(jobs) for m in METHODS}
        kseg = {m: [0] * len(jobs) for m in METHODS}
        kres = [None] * len(jobs)
        for _ in range(3):
            for m in METHODS:
                for i, (t, n) in enumerate(run_kerf(kexe, jobs, m)):
                    ktime[m][i] = min(ktime[m][i], t)
                    kseg[m][i] = n
            if exe:
                for i, (t, cub) in enumerate(run_kurbo(exe, jobs)):
                    kres[i] = (min(t, kres[i][0]) if kres[i] else t, cub)
        for i, ((dd, tol, _), rel, kr) in enumerate(zip(jobs, rels, kres)):
            rows = []
            for method in METHODS:
                res = chain.offset(dd, tol=tol, method=method)
                if len(res.curve) != kseg[method][i]:
                    sys.exit(f"bench_offset: the harness and the binding disagree ({method}, {name}, {rel:g})")
                err = chain.offset_error(dd, res.curve, samples=200)
                rows.append((f"kerf {method if method != 'auto' else ''}".strip(), len(res.curve),
                             res.curve.control_points, err / tol, ktime[method][i]))
            if kr is not None:
                t, cub = kr
                kc = kerf.Curve([kerf.Bezier(c) for c in cub], params=np.linspace(0, 1, len(cub) + 1))
                err = chain.offset_error(dd, kc, samples=200)
                rows.append(("kurbo", len(cub), kc.control_points, err / tol, t))
            for impl, segs, ctrl, er, t in rows:
                print(f"{name:22} {rel:8.0e} {impl:10} {segs:5d} {ctrl:5d} {er:8.3f} {t * 1e6:10.1f} "
                      f"{t * 1e6 / segs:8.2f}")
                tot = totals.setdefault((impl, rel), [0, 0, 0.0, 0.0, 0])
                tot[0] += segs
                tot[1] += ctrl
                tot[2] = max(tot[2], er)
                tot[3] += t
    print("\ntotals over the set (control points, worst err/tol, time per output segment):")
    for rel in rels:
        line = f"  tol {rel:.0e}:"
        for impl in ("kerf", "kerf pnc-cubic", "kurbo"):
            if (impl, rel) in totals:
                s, c, e, t, _ = totals[(impl, rel)]
                line += f"  {impl}: {c} ctrl, err/tol {e:.3f}, {t * 1e6 / s:.2f} us/seg;"
        if ("kerf", rel) in totals and ("kurbo", rel) in totals:
            k, q = totals[("kerf", rel)], totals[("kurbo", rel)]
            line += f"  ctrl ratio kerf/kurbo {k[1] / q[1]:.2f}, speed per segment kerf/kurbo {(q[3] / q[0]) / (k[3] / k[0]):.4f}x"
        print(line)


if __name__ == "__main__":
    main()
