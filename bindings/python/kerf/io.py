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

import numpy as np

from .curves import BSpline, Bezier, Curve

__all__ = ["FormatError", "load", "loads", "parse", "dump", "dumps", "to_json", "load_any", "save_any",
           "READ_FORMATS", "WRITE_FORMATS"]

READ_FORMATS = (".json", ".svg", ".dxf")
WRITE_FORMATS = (".json", ".svg", ".dxf", ".gcode", ".nc", ".ngc")


class FormatError(ValueError):
    """The JSON does not describe kerf geometry; the message says where."""


def _array(value, where, ndim):
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise FormatError(f"{where}: expected numbers") from None
    if a.ndim != ndim:
        shape = "[[x, y], ...]" if ndim == 2 else "[number, ...]"
        raise FormatError(f"{where}: expected {shape}")
    if not np.all(np.isfinite(a)):
        raise FormatError(f"{where}: contains a non-finite number")
    return a


def _segment(obj, where):
    if not isinstance(obj, dict) or "points" not in obj:
        raise FormatError(f"{where}: a segment is an object with 'points'")
    pts = _array(obj["points"], f"{where}.points", 2)
    if len(pts) < 2:
        raise FormatError(f"{where}.points: a segment needs at least 2 points")
    if pts.shape[1] not in (2, 3):
        raise FormatError(f"{where}.points: points must be [x, y] or [x, y, z]")
    if "degree" in obj and obj["degree"] != len(pts) - 1:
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
    periodic = bool(obj.get("periodic", False))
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
        return Curve(out, closed=bool(obj.get("closed", False)), params=params)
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


def loads(text):
    try:
        obj = json.loads(text)
    except json.JSONDecodeError as e:
        raise FormatError(f"not valid JSON: {e}") from None
    return parse(obj)


def load(path):
    """Curves from a JSON file; errors name the file."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise FormatError(f"{path}: {e.strerror}") from None
    try:
        return loads(text)
    except FormatError as e:
        raise FormatError(f"{path}: {e}") from None


def _num(x):
    x = float(x)
    return int(x) if x.is_integer() and abs(x) < 2**53 else x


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
        d = {"degree": s.degree, "points": [[_num(v) for v in p] for p in s.points]}
        if s.weights is not None:
            d["weights"] = [_num(w) for w in s.weights]
        segs.append(d)
    d = {"segments": segs, "closed": curve.closed}
    if not np.array_equal(curve.params, np.arange(len(segs) + 1)):
        d["params"] = [_num(p) for p in curve.params]
    return d


def dumps(curves, indent=None):
    curves = list(curves)
    value = to_json(curves[0]) if len(curves) == 1 else {"loops": [to_json(c) for c in curves]}
    return json.dumps(value, indent=indent)


def dump_empty(path):
    """Write an empty set of loops ({"loops": []}) atomically."""
    _write(json.dumps({"loops": []}), path)


def write_text_atomic(path, text, encoding="utf-8"):
    """Write text to a temporary file beside path and rename it into place:
    a failure leaves nothing partly written (the writers of every format)."""
    tmp = f"{path}.tmp{os.getpid()}"
    try:
        with open(tmp, "w", encoding=encoding) as f:
            f.write(text)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def _write(text, path):
    write_text_atomic(path, text + "\n")


def dump(curves, path, indent=1):
    """Write curves atomically: a temporary file renamed into place, so a
    failure leaves nothing partly written."""
    _write(dumps(curves, indent=indent), path)


def _ext(path):
    return os.path.splitext(str(path))[1].lower()


def load_any(path):
    """Curves from a JSON, SVG or DXF file, picked by the extension (SVG and
    DXF in millimetres, y up)."""
    ext = _ext(path)
    if ext == ".json":
        return load(path)
    if ext == ".svg":
        from .svg import load_svg

        return load_svg(path)
    if ext == ".dxf":
        from .dxf import load_dxf

        return load_dxf(path)
    raise FormatError(f"{path}: unknown input format {ext or '(no extension)'!r} "
                      f"(kerf reads {', '.join(READ_FORMATS)})")


def save_any(path, curves, **svg_layers):
    """Write curves as JSON, SVG or DXF by the extension (G-code needs
    machining parameters: kerf.gcode.write_gcode)."""
    ext = _ext(path)
    curves = list(curves)
    if ext == ".json":
        if curves:
            dump(curves, path)
        else:
            dump_empty(path)
    elif ext == ".svg":
        from .svg import save_svg

        save_svg(path, [c if isinstance(c, Curve) else c.to_curve() for c in curves], **svg_layers)
    elif ext == ".dxf":
        from .dxf import save_dxf

        save_dxf(path, [c if isinstance(c, Curve) else c.to_curve() for c in curves])
    else:
        raise FormatError(f"{path}: unknown output format {ext or '(no extension)'!r} "
                          f"(kerf writes {', '.join(WRITE_FORMATS)})")
