"""kerf: an offset kernel for curves and surfaces (Python package).

The numeric core lives in libkerf (C99) and is reached through its public C
ABI by the extension module ``kerf._kerf``; this package adds the classes
Bezier, BSpline and Curve, file formats (kerf.read / kerf.write: JSON, SVG,
DXF; kerf.gcode for toolpaths), shapely and matplotlib helpers, and the
``kerf`` command-line tool (kerf.cli); lengths may carry units ("3mm",
"0.125in": kerf.units).  Conventions: docs/conventions.md;
a tutorial: docs/tutorial.md.
"""

from . import _errors
from ._errors import (
    ConvergenceError,
    DegenerateError,
    DomainError,
    FormatError,
    IllConditionedWarning,
    InvalidArgumentError,
    KerfError,
    KerfMemoryError,
    KerfWarning,
    KnotError,
    NonFiniteError,
    RangeError,
    ToleranceWarning,
    WeightError,
)
from . import _kerf
from ._kerf import abi_version, status_str

# the solvers straight from the extension, with kerf's errors for bad arguments
bernstein_basis = _errors.native(_kerf.bernstein_basis)
bernstein_roots = _errors.native(_kerf.bernstein_roots)
lsq_solve = _errors.native(_kerf.lsq_solve)
newton_solve = _errors.native(_kerf.newton_solve)
newton_solve1 = _errors.native(_kerf.newton_solve1)
from .curves import JOINS, OFFSET_METHODS, BSpline, Bezier, Curve, OffsetResult, offset
from .regions import FILL_RULES, Loops, fill_region, offset_region
from . import batch, io, units
from .surfaces import Patch, Surface, export_mesh, offset_surface
from .interop import from_shapely, plot, to_shapely
from .io import load_any as read
from .io import save_any as write

__version__ = _kerf.version()
MAX_DEGREE = _kerf.MAX_DEGREE
MAX_DIM = _kerf.MAX_DIM

__all__ = [
    "Bezier",
    "BSpline",
    "Curve",
    "Loops",
    "OffsetResult",
    "offset",
    "offset_region",
    "fill_region",
    "FILL_RULES",
    "JOINS",
    "OFFSET_METHODS",
    "io",
    "units",
    "batch",
    "Patch",
    "Surface",
    "offset_surface",
    "export_mesh",
    "read",
    "write",
    "plot",
    "to_shapely",
    "from_shapely",
    "abi_version",
    "bernstein_basis",
    "bernstein_roots",
    "lsq_solve",
    "newton_solve",
    "newton_solve1",
    "status_str",
    "KerfError",
    "FormatError",
    "InvalidArgumentError",
    "NonFiniteError",
    "WeightError",
    "KnotError",
    "DomainError",
    "DegenerateError",
    "RangeError",
    "ConvergenceError",
    "KerfMemoryError",
    "KerfWarning",
    "ToleranceWarning",
    "IllConditionedWarning",
    "MAX_DEGREE",
    "MAX_DIM",
]
del _errors
