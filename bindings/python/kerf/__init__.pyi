from ._errors import (
    ConvergenceError as ConvergenceError,
    DegenerateError as DegenerateError,
    RangeError as RangeError,
    DomainError as DomainError,
    FormatError as FormatError,
    IllConditionedWarning as IllConditionedWarning,
    InvalidArgumentError as InvalidArgumentError,
    KerfError as KerfError,
    KerfMemoryError as KerfMemoryError,
    KerfWarning as KerfWarning,
    KnotError as KnotError,
    NonFiniteError as NonFiniteError,
    ToleranceWarning as ToleranceWarning,
    WeightError as WeightError,
)
from ._kerf import (
    abi_version as abi_version,
    bernstein_basis as bernstein_basis,
    bernstein_roots as bernstein_roots,
    lsq_solve as lsq_solve,
    newton_solve as newton_solve,
    newton_solve1 as newton_solve1,
    status_str as status_str,
)
from .curves import (
    JOINS as JOINS,
    OFFSET_METHODS as OFFSET_METHODS,
    BSpline as BSpline,
    Bezier as Bezier,
    Curve as Curve,
    OffsetResult as OffsetResult,
    offset as offset,
)
from .regions import (
    FILL_RULES as FILL_RULES,
    Loops as Loops,
    offset_region as offset_region,
    fill_region as fill_region,
)
from . import batch as batch, io as io, units as units
from .surfaces import Patch as Patch, Surface as Surface, export_mesh as export_mesh, offset_surface as offset_surface
from .interop import from_shapely as from_shapely, plot as plot, to_shapely as to_shapely
from .io import load_any as _load_any, save_any as _save_any

# (re-exported under other names: mypy's strict re-export check needs them bound here)
read = _load_any
write = _save_any

__version__: str
MAX_DEGREE: int
MAX_DIM: int
