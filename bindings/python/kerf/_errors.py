"""Exceptions and warnings raised by kerf.

Every kernel status has its class; the bad-argument family derives from
ValueError so ordinary ``except ValueError`` code catches it.  Each instance
carries the kernel's ``status`` code, the 1-based ``argument`` position and the
offending ``index`` (control point, knot, parameter, segment; -1 if none).
"""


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


class KerfWarning(UserWarning):
    """Base class of kerf's warnings: the result is valid, with a caveat."""


class ToleranceWarning(KerfWarning):
    """A tolerance was not reached within the limits; the best result is returned."""


class IllConditionedWarning(KerfWarning):
    """A linear problem was solved but is close to singular."""
