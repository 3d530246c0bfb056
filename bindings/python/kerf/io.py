"""kerf's JSON curve format (docs/json-format.md): read and write.

Accepted forms:

* ``{"segments": [{"degree": 3, "points": [[x, y], ...], "weights": [...]}, ...],
  "closed": false, "params": [...]}`` -- Bézier segments sharing end points
  (degree, weights and params optional; params are the segments' parameter
  breaks, 0, 1, 2, ... by default);
* ``{"bspline": {"degree": 3, "knots": [...], "points": [...],
  "weights": [...], "periodic": false}}`` -- periodic splines in kerf's
  layout (count + 1 knots) or in the wrapped layout other tools write
  (count + degree + 1 knots, the last degree points repeating the first);
* ``{"loops": [<curve>, <curve>, ...]}`` -- several curves.

Errors name the element and what is wrong (FormatError, a ValueError).
"""

from __future__ import annotations

import json
import os
from typing import IO, Any, Iterable, List, Optional, Sequence, Union

import numpy as np

from ._errors import FormatError
from .curves import BSpline, Bezier, Curve
from .sources import write_text_atomic

__all__ = ["FormatError", "load", "loads", "parse", "dump", "dumps", "to_json", "load_any", "save_any",
           "READ_FORMATS", "WRITE_FORMATS"]

READ_FORMATS = (".json", ".svg", ".dxf")
WRITE_FORMATS = (".json", ".svg", ".dxf", ".gcode", ".nc", ".ngc")


# Consecutive segments of a chain meet within this fraction of the chain's
# size (the diagonal of its control points' box), and a closed chain's last
# segment ends that near its first one's start: files other tools write
# round coordinates to 6-7 significant digits (a 10 mm gap was offset
# without a word); kerf's own output meets exactly.
JOIN_REL = 1e-6


def _leaves(value, where, depth):
    """Every leaf of a nested list is a JSON number (not a boolean, a string
    or null): numpy would read True as 1.0."""
    if depth == 0:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise FormatError(f"{where}: expected a number, got {json.dumps(value)[:40]}")
        if isinstance(value, int) and abs(value) > 1.7976931348623157e308:
            raise FormatError(f"{where}: an integer of {len(str(abs(value)))} digits, beyond the range of a double")
        return
    if not isinstance(value, list):
        raise FormatError(f"{where}: expected a list, got {json.dumps(value)[:40]}")
    for i, v in enumerate(value):
        _leaves(v, f"{where}[{i}]", depth - 1)


def _array(value, where, ndim):
    _leaves(value, where, ndim)
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise FormatError(f"{where}: expected numbers of one shape, within the range of a double") from None
    if a.ndim != ndim:
        shape = "[[x, y], ...]" if ndim == 2 else "[number, ...]"
        raise FormatError(f"{where}: expected {shape}")
    if not np.all(np.isfinite(a)):
        raise FormatError(f"{where}: contains a non-finite number")
    return a


def _flag(obj, key, where):
    """A JSON boolean (absent: false); the string "false" is no boolean."""
    v = obj.get(key, False)
    if not isinstance(v, bool):
        raise FormatError(f"{where}.{key}: expected true or false, got {json.dumps(v)[:40]}")
    return v


def _join_limit(segs):
    """How far apart consecutive segments of a chain may end: JOIN_REL of
    its size (the diagonal of its control points' box)."""
    pts = np.vstack([s.points for s in segs])
    return JOIN_REL * max(float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0))), 1e-300)


def _check_joints(segs, closed, where):
    """Consecutive segments meet (_join_limit)."""
    lim = _join_limit(segs)
    pairs = [(i, i + 1) for i in range(len(segs) - 1)] + ([(len(segs) - 1, 0)] if closed else [])
    for i, j in pairs:
        gap = float(np.linalg.norm(segs[i].points[-1] - segs[j].points[0]))
        if gap > lim:
            what = "the first segment's start (closed)" if j == 0 and closed else f"segment {j}'s start"
            raise FormatError(f"{where}.segments[{i}]: ends {gap:.6g} from {what}; segments of a chain "
                              f"must meet within {JOIN_REL:g} of its size ({lim:.3g})")


def _segment(obj, where):
    if not isinstance(obj, dict) or "points" not in obj:
        raise FormatError(f"{where}: a segment is an object with 'points'")
    pts = _array(obj["points"], f"{where}.points", 2)
    if len(pts) < 2:
        raise FormatError(f"{where}.points: a segment needs at least 2 points")
    if pts.shape[1] not in (2, 3):
        raise FormatError(f"{where}.points: points must be [x, y] or [x, y, z]")
    if "degree" in obj and (isinstance(obj["degree"], bool) or obj["degree"] != len(pts) - 1):
        raise FormatError(f"{where}.degree: {obj['degree']} does not match {len(pts)} points")
    w = obj.get("weights")
    if w is not None:
        w = _array(w, f"{where}.weights", 1)
        if len(w) != len(pts):
            raise FormatError(f"{where}.weights: {len(w)} weights for {len(pts)} points")
        if np.any(w <= 0):
            raise FormatError(f"{where}.weights: weights must be positive")
    try:
        return Bezier(pts, w)
    except ValueError as e:
        raise FormatError(f"{where}: {e}") from None


def _bspline(obj, where):
    if not isinstance(obj, dict):
        raise FormatError(f"{where}: expected an object")
    for key in ("degree", "knots", "points"):
        if key not in obj:
            raise FormatError(f"{where}: missing '{key}'")
    p = obj["degree"]
    if not isinstance(p, int) or isinstance(p, bool) or p < 1:
        raise FormatError(f"{where}.degree: expected a positive integer")
    pts = _array(obj["points"], f"{where}.points", 2)
    knots = _array(obj["knots"], f"{where}.knots", 1)
    w = obj.get("weights")
    w = None if w is None else _array(w, f"{where}.weights", 1)
    periodic = _flag(obj, "periodic", where)
    if periodic and len(knots) == len(pts) + p + 1 and len(pts) > 2 * p:
        # wrapped layout: drop the repeated points, keep one period of knots
        if not np.allclose(pts[-p:], pts[:p], rtol=0, atol=1e-12 * (1 + np.abs(pts).max())):
            raise FormatError(
                f"{where}: periodic with {len(knots)} knots needs the last {p} points to repeat the first"
            )
        pts = pts[:-p]
        if w is not None:
            w = w[:-p]
        knots = knots[p : p + len(pts) + 1]
    try:
        return BSpline(p, knots, pts, w, periodic)
    except ValueError as e:
        raise FormatError(f"{where}: {e}") from None


def _curve(obj, where):
    if not isinstance(obj, dict):
        raise FormatError(f"{where}: expected an object")
    if "segments" in obj:
        segs = obj["segments"]
        if not isinstance(segs, list) or not segs:
            raise FormatError(f"{where}.segments: expected a non-empty list")
        out = [_segment(s, f"{where}.segments[{i}]") for i, s in enumerate(segs)]
        dims = {s.dim for s in out}
        if len(dims) != 1:
            raise FormatError(f"{where}.segments: mixed 2-D and 3-D points")
        params = obj.get("params")
        if params is not None:
            params = _array(params, f"{where}.params", 1)
            if len(params) != len(out) + 1 or np.any(np.diff(params) <= 0):
                raise FormatError(f"{where}.params: {len(out) + 1} increasing numbers expected")
        closed = _flag(obj, "closed", where)
        _check_joints(out, closed, where)
        return Curve(out, closed=closed, params=params)
    if "bspline" in obj:
        return _bspline(obj["bspline"], f"{where}.bspline")
    raise FormatError(f"{where}: expected 'segments', 'bspline' or 'loops'")


def parse(obj):
    """A list of curves (Curve or BSpline), or [Surface], from a decoded JSON value."""
    if isinstance(obj, dict) and "surface" in obj:
        from .surfaces import Surface

        return [Surface.from_json(obj["surface"])]
    if isinstance(obj, dict) and "loops" in obj:
        loops = obj["loops"]
        if not isinstance(loops, list):
            raise FormatError("loops: expected a list")
        return [_curve(c, f"loops[{i}]") for i, c in enumerate(loops)]
    return [_curve(obj, "curve")]


def _no_duplicates(pairs):
    obj = {}
    for k, v in pairs:
        if k in obj:
            raise FormatError(f"the key {json.dumps(k)} appears twice in one object")
        obj[k] = v
    return obj


def loads(text: str) -> List[Any]:
    """Curves from JSON text: strict (no key twice in an object, booleans
    where the format says true or false, numbers where it says numbers;
    NaN and Infinity, which Python's json reads, are refused where they
    stand, naming the element)."""
    try:
        obj = json.loads(text, object_pairs_hook=_no_duplicates)
    except json.JSONDecodeError as e:
        raise FormatError(f"not valid JSON: {e}") from None
    except RecursionError:
        raise FormatError("not kerf JSON: nested too deeply") from None
    return parse(obj)


def load(path: Union[str, "os.PathLike[str]"]) -> List[Any]:
    """Curves from a JSON file (UTF-8); errors name the file."""
    try:
        with open(path, "rb") as f:
            raw = f.read()
    except OSError as e:
        raise FormatError(f"{path}: {e.strerror}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise FormatError(f"{path}: not UTF-8 text (byte {e.start}: {raw[e.start:e.start + 1]!r})") from None
    try:
        return loads(text)
    except FormatError as e:
        raise FormatError(f"{path}: {e}") from None


def _num(x):
    x = float(x)
    return int(x) if x.is_integer() and abs(x) < 2**53 else x


def _nums(a):
    """An array as nested lists for JSON, integers where every value is one
    (as _num writes a single number): the per-value _num calls, and numpy's
    reductions on arrays this small, were most of the time of writing 20 000
    loops."""
    rows = np.asarray(a, dtype=np.float64).tolist()
    nested = bool(rows) and isinstance(rows[0], list)
    flat = [v for r in rows for v in r] if nested else rows
    if flat and all(v.is_integer() and -2**53 < v < 2**53 for v in flat):
        return [[int(v) for v in r] for r in rows] if nested else [int(v) for v in rows]
    return rows


def to_json(curve):
    """The JSON value of one Curve, BSpline or Surface."""
    if hasattr(curve, "patches"):
        return curve.to_json()
    if isinstance(curve, BSpline):
        d = {
            "degree": curve.degree,
            "knots": [_num(k) for k in curve.knots],
            "points": [[_num(v) for v in p] for p in curve.points],
            "periodic": curve.periodic,
        }
        if curve.weights is not None:
            d["weights"] = [_num(w) for w in curve.weights]
        return {"bspline": d}
    segs = []
    for s in curve.segments:
        d = {"degree": s.degree, "points": _nums(s.points)}
        if s.weights is not None:
            d["weights"] = _nums(s.weights)
        segs.append(d)
    d = {"segments": segs, "closed": curve.closed}
    if not np.array_equal(curve.params, np.arange(len(segs) + 1)):
        d["params"] = [_num(p) for p in curve.params]
    return d


def _pieces(curve):
    """A Curve split where its segments do not meet (JOIN_REL): a raw
    offset is open at the input's corners, and the format's chains meet
    (what kerf writes, it reads back)."""
    if not isinstance(curve, Curve) or len(curve.segments) == 0:
        return [curve]
    segs = curve.segments
    lim = _join_limit(segs)
    cuts = [i + 1 for i in range(len(segs) - 1)
            if float(np.linalg.norm(segs[i].points[-1] - segs[i + 1].points[0])) > lim]
    shut = curve.closed and float(np.linalg.norm(segs[-1].points[-1] - segs[0].points[0])) <= lim
    if not cuts and (shut or not curve.closed):
        return [curve]
    out = []
    for a, b in zip([0] + cuts, cuts + [len(segs)]):
        out.append(Curve(segs[a:b], closed=False, params=curve.params[a:b + 1]))
    if shut and len(out) > 1:  # (the last piece goes on into the first)
        last, first = out.pop(), out.pop(0)
        out.append(Curve(last.segments + first.segments, closed=False,
                         params=np.concatenate([last.params, first.params[1:] - first.params[0] + last.params[-1]])))
    return out


def dumps(curves: Iterable[Union[Curve, BSpline]], indent: Optional[int] = None) -> str:
    """JSON text of the curves: one curve as itself, several as {"loops":
    [...]}.  With indent, several are written one compact curve per line
    (json's C encoder; its indenting one is pure Python, 4x slower)."""
    curves = [p for c in curves for p in _pieces(c)]
    if len(curves) == 1:
        return json.dumps(to_json(curves[0]), indent=indent)
    if indent is None:
        return json.dumps({"loops": [to_json(c) for c in curves]})
    return '{"loops": [\n' + ",\n".join(json.dumps(to_json(c)) for c in curves) + "\n]}"


def dump_empty(path):
    """Write an empty set of loops ({"loops": []}) atomically."""
    _write(json.dumps({"loops": []}), path)


def _write(text, path):
    write_text_atomic(path, text + "\n")


def dump(curves: Iterable[Union[Curve, BSpline]], path: Union[str, "os.PathLike[str]"], indent: int = 1) -> None:
    """Write curves atomically: a temporary file renamed into place, so a
    failure leaves nothing partly written."""
    _write(dumps(curves, indent=indent), path)


def _ext(path):
    return os.path.splitext(str(path))[1].lower()


def load_any(source: Union[str, "os.PathLike[str]", IO[Any]], format: Optional[str] = None) -> List[Any]:
    """Curves from a JSON, SVG or DXF drawing (SVG and DXF in millimetres,
    y up).  source: a path, "-" for standard input, or a file object (text
    or binary: io.StringIO(svg_text) works).  format: "json", "svg" or
    "dxf"; by default the extension, else (a stream) the content's first
    bytes."""
    from .sources import readable

    with readable(source, format) as (path, name, ext):
        if ext == ".json":
            return load(path)
        if ext == ".svg":
            from .svg import load_svg

            return load_svg(path)
        if ext == ".dxf":
            from .dxf import load_dxf

            return load_dxf(path)
        raise FormatError(f"{name}: unknown input format {ext or '(no extension)'!r} "
                          f"(kerf reads {', '.join(READ_FORMATS)})")


def save_any(target: Union[str, "os.PathLike[str]", IO[Any]], curves: Iterable[Union[Curve, BSpline]],
             format: Optional[str] = None, tol: float = 1e-6, input: Optional[Sequence[Curve]] = None,
             raw: Optional[Sequence[Curve]] = None, cusps: Optional[Sequence[Any]] = None, title: str = "kerf offset",
             layers: Optional[Sequence[Optional[str]]] = None) -> None:
    """Write curves as JSON, SVG or DXF, atomically (a failure leaves
    nothing partly written).  target: a path, "-" for standard output, or a
    file object (text or binary).  format: "json", "svg" or "dxf"; by
    default the extension.  layers: a layer name per curve, kept as SVG
    layers (Inkscape's) and DXF layers.  SVG only: tol (the cubics SVG draws
    stay within it of rational segments), input and raw (curves drawn
    underneath, black and dashed red), cusps (points marked green), title.
    G-code needs machining parameters: kerf.gcode.write_gcode."""
    from .sources import writable

    curves = list(curves)
    with writable(target, format) as (path, ext):
        if ext == ".json":
            if curves:
                dump(curves, path)
            else:
                dump_empty(path)
        elif ext == ".svg":
            from .svg import save_svg

            save_svg(path, [c if isinstance(c, Curve) else c.to_curve() for c in curves], tol=tol, input=input,
                     raw=raw, cusps=cusps, title=title, layers=layers)
        elif ext == ".dxf":
            from .dxf import save_dxf

            save_dxf(path, [c if isinstance(c, Curve) else c.to_curve() for c in curves], layers=layers)
        else:
            raise FormatError(f"{path}: unknown output format {ext or '(no extension)'!r} "
                              f"(kerf writes {', '.join(WRITE_FORMATS)})")
