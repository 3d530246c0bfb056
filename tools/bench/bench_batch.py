#!/usr/bin/env python3
"""Batch benchmark: `kerf offset DIR -o OUT --jobs N` over a folder of
drawings (the shared corpus' icons), as a user runs it: the installed
command in a fresh process, wall time from start to exit, for each N.

    python3 tools/bench/bench_batch.py ../shared/corpus/icons [-d 0.1] [--jobs 1 2] [--repeat 1]

Prints one line per run (files, seconds, files per second, outputs
written, exit status) and the speed-up of each N over the first, from the
same run.  Exit status 0 unless a run failed to start.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time


def drawings(root):
    """The SVG and DXF files under root, as the batch command finds them."""
    found = []
    for base, _, names in os.walk(root):
        found += [os.path.join(base, n) for n in names if n.lower().endswith((".svg", ".dxf"))]
    return sorted(found)


def one_run(kerf, root, d, tol, jobs):
    """(seconds, outputs written, exit status) of one batch run."""
    out = tempfile.mkdtemp(prefix="kerf-batch-")
    try:
        argv = kerf + ["offset", root, "-o", out, "-d", d, "--jobs", str(jobs)]
        if tol:
            argv += ["--tol", tol]
        t0 = time.perf_counter()
        p = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        dt = time.perf_counter() - t0
        written = sum(len(files) for _, _, files in os.walk(out))
        return dt, written, p.returncode, p.stderr.strip().splitlines()[-1:] or [""]
    finally:
        shutil.rmtree(out, ignore_errors=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("root", help="a folder of drawings (e.g. ../shared/corpus/icons)")
    ap.add_argument("-d", default="0.1", help="the offset distance (default 0.1 mm)")
    ap.add_argument("--tol", default=None, help="the tolerance (default: the command's)")
    ap.add_argument("--jobs", type=int, nargs="+", default=[1, 2], help="process counts to compare (default 1 2)")
    ap.add_argument("--repeat", type=int, default=1, help="runs per process count; the fastest is reported")
    ap.add_argument("--kerf", default=None, help="the kerf command (default: this Python's kerf module)")
    args = ap.parse_args(argv)
    kerf = args.kerf.split() if args.kerf else [sys.executable, "-m", "kerf"]
    n = len(drawings(args.root))
    print(f"batch of {n} drawings under {args.root}, d {args.d}, tol {args.tol or 'default'}, "
          f"{os.cpu_count()} cores")
    best = {}
    for jobs in args.jobs:
        runs = []
        for _ in range(max(1, args.repeat)):
            try:
                runs.append(one_run(kerf, args.root, args.d, args.tol, jobs))
            except OSError as e:
                print(f"cannot run {kerf}: {e}", file=sys.stderr)
                return 2
        dt, written, rc, last = min(runs)
        best[jobs] = dt
        print(f"--jobs {jobs:<3} {dt:8.2f} s  {n / dt:7.1f} files/s  {written} outputs  exit {rc}"
              + (f"  ({last[0]})" if rc else ""))
    first = args.jobs[0]
    for jobs in args.jobs[1:]:
        print(f"speed-up of --jobs {jobs} over --jobs {first}: {best[first] / best[jobs]:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
