"""Lengths with units: ``"3mm"``, ``"0.125in"``, ``"12pt"``, ``"96px"``.

One parser serves the command line's length options and the Python API's
string lengths (``kerf.offset_region(curves, "0.5mm")``).  kerf works in
millimetres: a bare number is millimetres, and so is a float.

    >>> length("0.125in")
    3.175
    >>> length("-2 cm")
    -20.0
"""

from __future__ import annotations

import math
import re
from typing import Union

__all__ = ["UNITS", "length"]

# millimetres per unit; px is CSS's 96 per inch, as SVG and Inkscape use
UNITS = {"mm": 1.0, "cm": 10.0, "in": 25.4, "pt": 25.4 / 72.0, "px": 25.4 / 96.0}

_LENGTH = re.compile(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-zA-Z]*)\s*")


def length(value: Union[str, float, int], what: str = "length") -> float:
    """A length in millimetres from a number (millimetres) or a string with
    an optional unit: mm, cm, in, pt or px (96 per inch).  A ValueError
    (kerf.InvalidArgumentError) names what and the text when it is no
    length; the result is finite."""
    from ._errors import InvalidArgumentError

    if isinstance(value, bool):
        raise InvalidArgumentError(f"{what}: a length is a number or a string like '3mm', got {value!r}", -2, 1, -1)
    if isinstance(value, (int, float)):
        v = float(value)
    elif isinstance(value, str):
        m = _LENGTH.fullmatch(value)
        unit = m.group(2).lower() if m else ""
        if not m or (unit and unit not in UNITS):
            raise InvalidArgumentError(
                f"{what}: not a length: {value!r} (a number, or one with a unit: {', '.join(UNITS)})", -2, 1, -1)
        v = float(m.group(1)) * UNITS.get(unit, 1.0)
    else:
        try:
            v = float(value)  # numpy scalars
        except (TypeError, ValueError):
            raise InvalidArgumentError(
                f"{what}: a length is a number or a string like '3mm', got {type(value).__name__}", -2, 1, -1) from None
    if not math.isfinite(v):
        from ._errors import NonFiniteError

        raise NonFiniteError(f"{what}: a length must be finite, got {value!r}", -3, 1, -1)
    return v
