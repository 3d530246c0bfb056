"""What the ``kerf`` command's subcommands share: the argparse types of
lengths and numbers (a bad value is a usage error, exit 2), number
formatting, the input as a Drawing with its warnings said, and a progress
bar for long runs.  (kerf.cli builds the parser; kerf.cli_offset is the
offset command.)"""

from __future__ import annotations

import argparse
import sys

from . import io as kio
from .curves import BSpline
from .units import length

def _length_of(kind):
    """An argparse type: a length with an optional unit (kerf.units: mm, cm,
    in, pt, px; a bare number is mm), "signed" any finite one, "nonneg" one
    >= 0, "positive" one > 0.  A bad value is a usage error (exit 2)."""

    def parse(text):
        try:
            v = length(text)
        except ValueError as e:
            raise argparse.ArgumentTypeError(str(e).replace("length: ", "", 1)) from None
        if (kind == "positive" and not v > 0.0) or (kind == "nonneg" and not v >= 0.0):
            raise argparse.ArgumentTypeError(f"must be a length {'> 0' if kind == 'positive' else '>= 0'}, got {text!r}")
        return v

    parse.__name__ = "length"  # (argparse names the type in its messages)
    return parse


_signed = _length_of("signed")
_positive = _length_of("positive")
_nonneg = _length_of("nonneg")


def _number_in(lo, lo_open, what):
    """An argparse type: a plain finite number >= lo (> lo when lo_open)."""

    def parse(text):
        try:
            v = float(text)
        except ValueError:
            v = float("nan")
        if not ((v > lo if lo_open else v >= lo) and v < float("inf")):
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}")
        return v

    parse.__name__ = "number"
    return parse


def _point(text):
    """--place: X,Y (two lengths) or one length for both."""
    parts = text.split(",")
    if len(parts) not in (1, 2):
        raise argparse.ArgumentTypeError(f"must be X,Y or one length, got {text!r}")
    v = [_signed(p) for p in parts]
    return (v[0], v[-1])


_ratio = _number_in(1.0, False, "a number >= 1")  # --miter-limit: a miter's length over |d|
_rpm = _number_in(0.0, True, "a number > 0")


def _fmt(v):
    return f"{float(v):.10g}"


def _vec(a):
    return "(" + ", ".join(_fmt(x) for x in a) + ")"


def _as_curve(c):
    return c.to_curve() if isinstance(c, BSpline) else c


def _pick(curves, index, path):
    if not 0 <= index < len(curves):
        raise kio.FormatError(f"{path}: loop {index} does not exist ({len(curves)} loops)")
    return curves[index]


def _progress(items, total, label):
    """tqdm over items when there are many and stderr is a terminal."""
    if total >= 20 and sys.stderr.isatty():
        try:
            from tqdm import tqdm

            return tqdm(items, total=total, desc=label, unit="path", file=sys.stderr)
        except ImportError:
            pass
    return items


def _read(args):
    """The input as a Drawing (kerf.drawing), its notes and skipped
    elements said as warnings."""
    from .drawing import read_drawing

    layers = [n for n in args.layers.split(",") if n] if getattr(args, "layers", None) else None
    dr = read_drawing(args.file, close_tol=getattr(args, "close_tol", None), layers=layers,
                      format=getattr(args, "input_format", None))
    for note in getattr(dr, "notes", []):
        print(f"  ** warning: {note} **")
    msg = dr.skipped_message()
    if msg:
        print(f"  ** warning: {msg} **")
    return dr


def say_warnings(caught):
    """Each kerf warning of a catch_warnings(record=True) list once, as one
    plain line (no source line, no category); whether one of them said the
    tolerance was missed."""
    from ._errors import KerfWarning, ToleranceWarning

    said, missed = set(), False
    for w in caught:
        if issubclass(w.category, KerfWarning) and str(w.message) not in said:
            said.add(str(w.message))
            missed = missed or issubclass(w.category, ToleranceWarning)
            print(f"  ** warning: {w.message} **")
    return missed
