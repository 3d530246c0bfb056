#!/usr/bin/env python3
"""G-code moves against a polyline toolpath at the same tolerance, for the
gallery's drawings (docs/gallery): kerf's G1/G2/G3 (exact arcs, biarcs within
tol) against the G1 moves of the trimmed offsets flattened to chords of
sagitta <= tol.  Figures, not a test.

    python3 tools/bench/bench_gcode.py [--tol T ...]
"""

import argparse
import pathlib
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools" / "docs"))
import gallery  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tol", type=float, nargs="*", default=[1e-2, 1e-3, 1e-4])
    args = ap.parse_args()
    print(f"{'drawing':10} {'tol':>7} {'segments':>8} {'G1':>6} {'G2+G3':>6} {'kerf moves':>10} "
          f"{'polyline':>9} {'ratio':>7} {'bytes':>8}")
    with tempfile.TemporaryDirectory() as tmp:
        for tol in args.tol:
            for name in gallery.CASES:
                ds, _ = gallery.CASES[name]
                gallery.CASES[name] = (ds, tol)
                s = gallery.offsets(name, pathlib.Path(tmp))
                st = s["stats"]
                moves = st["G1"] + st["G2"] + st["G3"]
                print(f"{name:10} {tol:7.0e} {s['segments']:8d} {st['G1']:6d} {st['G2'] + st['G3']:6d} "
                      f"{moves:10d} {s['polyline_moves']:9d} {s['polyline_moves'] / moves:7.1f} "
                      f"{s['gcode'].stat().st_size:8d}")


if __name__ == "__main__":
    main()
