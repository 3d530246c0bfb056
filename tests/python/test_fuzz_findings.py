"""Inputs the readers' fuzz target (tests/fuzz/fuzz_readers.py) once failed
on, kept in tests/fuzz/regress/readers: each must read, giving finite
curves, or be refused with kerf's FormatError and a message -- as the fuzz
target requires -- never another exception."""

import glob
import os

import numpy as np
import pytest

import kerf
from kerf import io as kio

HERE = os.path.dirname(os.path.abspath(__file__))
REGRESS = sorted(glob.glob(os.path.join(HERE, "..", "fuzz", "regress", "readers", "*")))
FORMATS = (".svg", ".json", ".dxf")  # the first byte picks one, as in fuzz_readers.py


def test_there_are_findings_to_replay():
    assert len(REGRESS) >= 2


@pytest.mark.parametrize("path", REGRESS, ids=os.path.basename)
def test_a_fuzz_finding_reads_or_is_refused_with_a_message(path, tmp_path):
    data = open(path, "rb").read()
    src = tmp_path / ("input" + FORMATS[data[0] % len(FORMATS)])
    src.write_bytes(data[1:])
    try:
        curves = kio.load_any(src)
    except kio.FormatError as e:
        assert str(src) in str(e) or "<" in str(e)
        return
    assert curves
    for c in curves:
        pts = [s.points for s in c.segments] if isinstance(c, kerf.Curve) else [c.points]
        assert all(np.all(np.isfinite(p)) for p in pts)
