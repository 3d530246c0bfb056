#!/usr/bin/env python3
"""Corpus benchmark: `kerf offset` on every SVG and DXF file under DIR, at
d = +-REL and tol = TOL times each drawing's size (the diagonal of its
box), every output validated by an independent checker (offset_check.py:
dense flattening, shapely's faces and buffer).

One line per file and distance: ok / refused (exit 2, with the message) /
wrong (exit 0, with the failing check) / failed (exit 1, another status, a
crash or a time-out, with the message), and the time kerf took; then a
table per folder and the times (median, p95, max, the slowest files).

    python3 tools/bench/bench_corpus.py ../shared/corpus [-d 0.005] [--tol 1e-4] [--jobs 2]

Each run of `kerf offset` is the command's own main() in a forked child of a
worker that has imported kerf once (the same code path as the installed
command, without paying Python's start-up per file).  Exit status: 0 when
nothing is wrong or failed, 1 otherwise (CI's stage; --fail-on crash: 1
only when kerf died of a signal or with a traceback).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import signal
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import offset_check  # noqa: E402

EXTS = (".svg", ".dxf")


def run_cli(argv, timeout):
    """(exit status, stdout + stderr, seconds) of kerf's main(argv) in a
    forked child, killed after timeout seconds (status None)."""
    with tempfile.TemporaryFile() as log:
        t0 = time.perf_counter()
        pid = os.fork()
        if pid == 0:  # the child: kerf offset, its output to log
            rc = 1
            try:
                os.dup2(log.fileno(), 1)
                os.dup2(log.fileno(), 2)
                sys.stdout = os.fdopen(1, "w", closefd=False)
                sys.stderr = os.fdopen(2, "w", closefd=False)
                from kerf import cli

                rc = cli.main(argv)
            except SystemExit as e:
                rc = e.code if isinstance(e.code, int) else 1
            except BaseException:
                import traceback

                traceback.print_exc()
                rc = 70
            finally:
                sys.stdout.flush()
                sys.stderr.flush()
                os._exit(rc)
        status = None
        while time.perf_counter() - t0 < timeout:
            done, st = os.waitpid(pid, os.WNOHANG)
            if done:
                status = os.waitstatus_to_exitcode(st)
                break
            time.sleep(0.005)
        if status is None:
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
        secs = time.perf_counter() - t0
        log.seek(0)
        return status, log.read().decode("utf-8", "replace"), secs


def _last_message(text):
    lines = [ln.strip() for ln in text.strip().splitlines() if ln.strip()]
    msg = next((ln for ln in reversed(lines) if ln.startswith("kerf:")), lines[-1] if lines else "")
    return msg[:300]


def drawing_chains(path, close_tol):
    """The input chains as kerf reads them (the checker compares the offset
    with them; the reading itself is checked by the tests)."""
    try:
        from kerf.drawing import read_drawing
    except ImportError:  # a kerf before kerf.drawing (to compare versions): its plain reader
        from kerf import io as kio

        chains = [c.to_curve() if hasattr(c, "to_curve") else c for c in kio.load_any(path)]
        lo = np.min([c.bbox()[0] for c in chains], axis=0)
        hi = np.max([c.bbox()[1] for c in chains], axis=0)
        return chains, float(np.hypot(*(hi - lo)))
    dr = read_drawing(path, close_tol=close_tol)
    return dr.chains, dr.size()


def validate(chains, out_path, d, tol):
    from kerf import io as kio

    eps = offset_check.FLAT * tol
    closed = [offset_check.flatten(c, eps) for c in chains if c.closed]
    open_ = [offset_check.flatten(c, eps) for c in chains if not c.closed]
    outs = kio.load(out_path)
    outs = [(offset_check.flatten(c, eps), c.closed) for c in outs]
    return offset_check.check(closed, open_, outs, d, tol)


def _warm():
    """Worker start: import what every run needs once."""
    import ezdxf  # noqa: F401
    import shapely  # noqa: F401
    import svgelements  # noqa: F401

    from kerf import cli, dxf, svg  # noqa: F401  (the same modules the runs use)


def one(task):
    """The lines of one file: one result per distance."""
    path, rel, label, args = task
    results = []
    try:
        chains, size = drawing_chains(path, args.close_tol)
    except Exception as e:  # unreadable: the CLI says why, below
        chains, size = None, 1.0
        read_error = str(e)
    else:
        read_error = None
    for sign in (+1, -1):
        d, tol = sign * args.d * size, args.tol * size
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "out.json")
            argv = ["offset", path, "-d", repr(d), "--tol", repr(tol), "-o", out] + args.extra
            rc, text, secs = run_cli(argv, args.timeout)
            row = {"file": rel, "folder": label, "d": d, "tol": tol, "secs": secs}
            if rc is None:
                row.update(result="failed", why=f"timed out after {args.timeout:g} s")
            elif rc == 2:
                row.update(result="refused", why=_last_message(text))
            elif rc != 0:
                row.update(result="failed", why=f"exit {rc}: {_last_message(text)}")
            elif chains is None:
                row.update(result="wrong", why=f"exit 0 but the file does not read: {read_error[:200]}")
            elif not os.path.exists(out):
                row.update(result="wrong", why="exit 0 and no output file")
            else:
                try:
                    fails, figures = validate(chains, out, d, tol)
                except Exception as e:
                    fails, figures = [f"checker: {type(e).__name__}: {e}"], {}
                row["figures"] = figures
                row.update(result="wrong", why="; ".join(fails)) if fails else row.update(result="ok", why="")
            results.append(row)
    return results


def files_under(root):
    out = []
    for dirpath, _, names in os.walk(root):
        for n in sorted(names):
            if n.lower().endswith(EXTS):
                out.append(os.path.join(dirpath, n))
    return sorted(out)


def folder_of(rel):
    parts = rel.split(os.sep)
    return os.sep.join(parts[:2]) if parts[0] == "icons" and len(parts) > 2 else parts[0] if len(parts) > 1 else "."


def summary(rows):
    kinds = ("ok", "refused", "wrong", "failed")
    folders = sorted({r["folder"] for r in rows})
    print("\nper folder (runs: files x 2 distances)")
    print(f"| {'folder':<18} | runs | " + " | ".join(f"{k:>7}" for k in kinds) + " |")
    print("|" + "-" * 20 + "|------|" + "|".join("-" * 9 for _ in kinds) + "|")
    for f in folders + ["all"]:
        sel = [r for r in rows if f == "all" or r["folder"] == f]
        counts = [sum(1 for r in sel if r["result"] == k) for k in kinds]
        print(f"| {f:<18} | {len(sel):>4} | " + " | ".join(f"{c:>7}" for c in counts) + " |")
    secs = np.array([r["secs"] for r in rows])
    if len(secs):
        print(f"\ntime per run of kerf offset: median {np.median(secs):.3f} s, p95 {np.percentile(secs, 95):.3f} s, "
              f"max {secs.max():.3f} s, total {secs.sum():.1f} s")
        for r in sorted(rows, key=lambda r: -r["secs"])[:5]:
            print(f"  slowest: {r['secs']:.2f} s  {r['file']} d {r['d']:+.4g}")
    figs = [r["figures"] for r in rows if r.get("figures")]
    for key in ("distance", "outside", "covered"):
        vals = [f[key] for f in figs if key in f]
        if vals:
            print(f"worst {key} error over ok and wrong runs: {max(vals):.3g} tol (median {np.median(vals):.3g})")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir")
    ap.add_argument("-d", type=float, default=0.005, help="distance relative to each drawing's size (default 0.005)")
    ap.add_argument("--tol", type=float, default=1e-4, help="tolerance relative to the size (default 1e-4)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--timeout", type=float, default=120.0, help="seconds per run (default 120)")
    ap.add_argument("--close-tol", type=float, default=None, help="passed to the reader and to kerf offset (mm)")
    ap.add_argument("--only", default=None, help="only files whose path contains this")
    ap.add_argument("--quiet", action="store_true", help="print only the runs that are not ok, and the summary")
    ap.add_argument("--json", default=None, help="also write every row to this file")
    ap.add_argument("--fail-on", default="any", choices=["any", "crash"],
                    help="exit 1 when any run is wrong or failed (any, the default), or only when kerf "
                         "crashed: died of a signal or raised a traceback (crash)")
    args, extra = ap.parse_known_args(argv)
    args.extra = extra + ([] if args.close_tol is None else ["--close-tol", repr(args.close_tol)])
    root = os.path.abspath(args.dir)
    paths = [p for p in files_under(root) if args.only is None or args.only in p]
    tasks = [(p, os.path.relpath(p, root), folder_of(os.path.relpath(p, root)), args) for p in paths]
    rows = []
    ctx = multiprocessing.get_context("fork")
    with ctx.Pool(max(1, args.jobs), initializer=_warm) as pool:
        for res in pool.imap_unordered(one, tasks):
            for r in res:
                rows.append(r)
                if not args.quiet or r["result"] != "ok":
                    print(f"{r['result']:<8} {r['secs']:7.2f} s  {r['file']}  d {r['d']:+.4g}"
                          + (f"  -- {r['why']}" if r["why"] else ""), flush=True)
    rows.sort(key=lambda r: (r["file"], -r["d"]))
    summary(rows)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)
    if args.fail_on == "crash":
        crashed = [r for r in rows if r["why"].startswith("exit -") or r["why"].startswith("exit 70")]
        for r in crashed:
            print(f"crashed: {r['file']} d {r['d']:+.4g}: {r['why']}")
        return 1 if crashed else 0
    return 0 if all(r["result"] in ("ok", "refused") for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
