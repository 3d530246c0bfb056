#!/usr/bin/env python3
"""Fuzz kerf's readers of SVG, DXF and JSON drawings through Python, as the
command line reads them (kerf.io.load_any), with atheris (libFuzzer for
Python; scripts/fuzz installs it).  The first byte of an input picks the
format, the rest is the file.  Every input must either read, giving curves
of finite coordinates, or raise kerf's FormatError (SVGError, DXFError)
with a message: any other exception -- a TypeError, an IndexError, a
RecursionError, a kernel error that escaped the reader -- is a finding, and
so is a hang (libFuzzer's -timeout).

    python3 tests/fuzz/fuzz_readers.py [libFuzzer options] [CORPUS ...]
"""

import os
import sys
import tempfile

import atheris

with atheris.instrument_imports(include=["kerf"]):
    import kerf
    from kerf import io as kio

import numpy as np

FORMATS = (".svg", ".json", ".dxf")
_DIR = tempfile.mkdtemp(prefix="kerf-fuzz-readers-")


def check_curves(curves):
    for c in curves:
        for pts in ([s.points for s in c.segments] if isinstance(c, kerf.Curve) else [c.points]):
            if not np.all(np.isfinite(pts)):
                raise AssertionError(f"a read curve has a non-finite point: {pts!r}")


def one_input(data):
    if not data:
        return
    ext = FORMATS[data[0] % len(FORMATS)]
    path = os.path.join(_DIR, "input" + ext)
    with open(path, "wb") as f:
        f.write(data[1:])
    try:
        curves = kio.load_any(path)
    except kio.FormatError as e:
        if not str(e):
            raise AssertionError("a FormatError without a message") from e
        return
    check_curves(curves)


def main():
    atheris.Setup(sys.argv, one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
