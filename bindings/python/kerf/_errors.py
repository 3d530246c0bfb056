"""Exceptions and warnings raised by kerf.

Every kernel status has its class; the bad-argument family derives from
ValueError so ordinary ``except ValueError`` code catches it.  Each instance
carries the kernel's ``status`` code, the 1-based ``argument`` position and the
offending ``index`` (control point, knot, parameter, segment; -1 if none).
"""


import functools
import numbers

# The largest values of the C types of the ABI's integer arguments.
U32 = 2**32 - 1
SIZE = 2**63 - 1


class KerfError(Exception):
    """Base class of every kerf error."""

    def __init__(self, message="", status=0, argument=0, index=-1):
        super().__init__(message)
        self.message = message
        self.status = status
        self.argument = argument
        self.index = index

    def __reduce__(self):
        return (type(self), (self.message, self.status, self.argument, self.index))


class InvalidArgumentError(KerfError, ValueError):
    """An argument is missing, out of range, or has the wrong shape."""


class NonFiniteError(InvalidArgumentError):
    """A coordinate, weight, knot or parameter is NaN or infinite."""


class WeightError(InvalidArgumentError):
    """A weight is zero or negative."""


class KnotError(InvalidArgumentError):
    """Knots decrease, or a multiplicity is too high."""


class DomainError(InvalidArgumentError):
    """A parameter lies outside the domain."""


class RangeError(InvalidArgumentError):
    """A finite number beyond the accepted range: a coordinate, knot,
    distance or tolerance above KERF_COORD_MAX (1e50), a weight outside
    [1e-10, 1e10] (docs/error-handling.md)."""


class DegenerateError(InvalidArgumentError):
    """Degenerate input: no tangent, rank deficiency, a gap in a chain."""


class ConvergenceError(KerfError, ArithmeticError):
    """An iteration did not converge."""


class KerfMemoryError(KerfError, MemoryError):
    """The kernel ran out of memory."""


class FormatError(ValueError):
    """A drawing or JSON file does not describe kerf geometry; the message
    says where (kerf.io, and the SVG and DXF readers' SVGError, DXFError)."""


class KerfWarning(UserWarning):
    """Base class of kerf's warnings: the result is valid, with a caveat."""


class ToleranceWarning(KerfWarning):
    """A tolerance was not reached within the limits; the best result is returned."""


class IllConditionedWarning(KerfWarning):
    """A linear problem was solved but is close to singular."""


def count_arg(v, name, lo, hi):
    """An integer argument in [lo, hi], as kerf's InvalidArgumentError when
    not (the binding's own check is a TypeError listing C++ signatures, and
    int() would truncate 2.7 to 2)."""
    if isinstance(v, bool) or not isinstance(v, numbers.Integral) or not lo <= int(v) <= hi:
        raise InvalidArgumentError(f"{name} must be an integer in {lo}..{hi}, got {v!r}", -2, 0, -1)
    return int(v)


def native(fn):
    """A function of the extension module whose pybind11 TypeError for an
    argument of the wrong type or range ("incompatible function arguments")
    is raised as InvalidArgumentError naming the function and what it was
    given.  (A TypeError of the caller's own callback passes unchanged.)"""

    @functools.wraps(fn)
    def call(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except TypeError as e:
            text = str(e)
            if "incompatible function arguments" not in text:
                raise
            given = " ".join(text.split("Invoked with:", 1)[-1].split())
            raise InvalidArgumentError(f"{fn.__name__}: an argument has the wrong type or is out of range "
                                       f"(given: {given[:300]})", -2, 0, -1) from None

    return call
