"""Where a drawing goes on the machine: --origin and --place.

SVG is read y-up (docs/conventions.md), so a part drawn on an A4 page lies
at negative y: cut as drawn, a machine whose work area is positive X/Y
would refuse it.  The G-code and plotter outputs therefore put the box of
what they write with its lower-left corner at the origin unless told
otherwise, and say so in their header.

  origin  as-drawn    the drawing's own (0, 0) goes to --place
          lower-left  the lower-left corner of the box goes to --place
          center      the centre of the box goes to --place
  place   (x, y), default (0, 0)
"""

from __future__ import annotations

import numpy as np

__all__ = ["ORIGINS", "shift_for", "moved", "describe"]

ORIGINS = ("as-drawn", "lower-left", "center")


def box_of(curves):
    """(lo, hi) of the curves' boxes (planar: x and y)."""
    boxes = [c.bbox() for c in curves]
    lo = np.min([np.asarray(b[0])[:2] for b in boxes], axis=0)
    hi = np.max([np.asarray(b[1])[:2] for b in boxes], axis=0)
    return lo, hi


def shift_for(curves, origin, place=(0.0, 0.0)):
    """The translation (dx, dy) that puts the reference point of origin (a
    name of ORIGINS) of the curves' box at place."""
    from ._errors import InvalidArgumentError

    if origin not in ORIGINS:
        raise InvalidArgumentError(f"origin must be one of {ORIGINS}, got {origin!r}", -2, 2, -1)
    px, py = float(place[0]), float(place[1])
    if origin == "as-drawn" or not curves:
        return px, py
    lo, hi = box_of(curves)
    ref = lo if origin == "lower-left" else 0.5 * (lo + hi)
    return px - float(ref[0]), py - float(ref[1])


def moved(curves, shift):
    """The curves translated by shift (the same list when it is (0, 0))."""
    if shift == (0.0, 0.0):
        return list(curves)
    return [c.translate(*shift) for c in curves]


def describe(origin, place, shift):
    """One line for a header: where the drawing was put."""
    where = {"as-drawn": "the drawing's origin", "lower-left": "the lower-left corner of the toolpath's box",
             "center": "the centre of the toolpath's box"}[origin]
    # (no parentheses or semicolons: a G-code comment cannot nest them, and the writer
    # would turn them into underscores)
    return (f"placement: {where} at X{place[0]:.6g} Y{place[1]:.6g}, "
            f"moved by {shift[0]:.6g}, {shift[1]:.6g} from the drawing's coordinates, see --origin and --place")
