"""DXF in and out through ezdxf.

In (``load_dxf``): the modelspace's LINE, ARC, CIRCLE, LWPOLYLINE (with
bulges), POLYLINE (2-D), SPLINE (its NURBS data: degree, knots, control points,
weights; fit-point-only splines through ezdxf's construction) and ELLIPSE
entities, in millimetres ($INSUNITS: unitless and mm as they are; inches,
feet, cm, m converted), INSERTs exploded with their transforms (nested
blocks too), entities drawn seen from below (extrusion (0, 0, -1)) mirrored
into the drawing's plane.  Arcs and ellipses become exact rational
quadratics (kerf.arcs).  Duplicate and overlapping collinear LINEs are
merged, exact duplicate pieces dropped, and entities that share end points
are joined into chains (closed when they return to their start), per layer.
Entities that are not geometry to offset (TEXT, MTEXT, DIMENSION, HATCH,
POINT, 3DFACE, ...) are skipped and counted by type (read_dxf's skipped);
kerf does not guess what a TEXT or HATCH should cut.  A damaged file is read
in ezdxf's recover mode, with a note.

Out (``save_dxf``): R2010, $INSUNITS = mm; straight segments as LINE,
circular arcs as ARC, elliptical ones as ELLIPSE,
everything else as one SPLINE per segment with its exact rational data.
"""

from __future__ import annotations

import math
import os

import numpy as np

from . import arcs as _arcs
from .chaining import chain_pieces
from .curves import BSpline, Bezier, Curve

__all__ = ["load_dxf", "save_dxf", "DXFError", "ENTITIES"]

ENTITIES = ("LINE", "ARC", "CIRCLE", "LWPOLYLINE", "POLYLINE", "SPLINE", "ELLIPSE")
# $INSUNITS codes -> millimetres per drawing unit
_UNITS = {0: 1.0, 1: 25.4, 2: 304.8, 4: 1.0, 5: 10.0, 6: 1000.0}
MAX_COORD = 1e9


from ._errors import FormatError  # noqa: E402


class DXFError(FormatError):
    """The DXF cannot be read as kerf geometry; the message says where."""


class _NotPlanar(Exception):
    """An entity outside the drawing plane (skipped, counted)."""


def _ezdxf():
    try:
        import ezdxf
    except ImportError:  # pragma: no cover - a dependency of the package
        raise DXFError("DXF needs the ezdxf package (pip install ezdxf)") from None
    return ezdxf


def _ellipse_ratios(name):
    """{handle: group-40 value} of the ELLIPSE entities of an ASCII DXF file,
    read from its tags (None for a binary file or one that cannot be read
    so)."""
    try:
        with open(name, "rb") as f:
            raw = f.read()
    except OSError:
        return None
    if raw.startswith(b"AutoCAD Binary DXF"):
        return None
    lines = raw.decode("latin-1").splitlines()
    out, i, n = {}, 0, len(lines) - 1
    while i < n:
        if lines[i].strip() == "0" and lines[i + 1].strip() == "ELLIPSE":
            handle, ratio, j = None, None, i + 2
            while j < n and lines[j].strip() != "0":
                code, value = lines[j].strip(), lines[j + 1].strip()
                if code == "5":
                    handle = value
                elif code == "40":
                    try:
                        ratio = float(value)
                    except ValueError:
                        ratio = None
                j += 2
            if handle is not None and ratio is not None:
                out[handle] = ratio
            i = j
        else:
            i += 2 if lines[i].strip() != "0" else 2
    return out


class _Reader:
    def __init__(self, name, scale):
        self.name = name
        self.s = scale
        self._ratios = False  # not read yet

    def raw_ratio(self, handle, loaded):
        """The ratio an ELLIPSE has in the file itself (ezdxf keeps at most 1)."""
        if self._ratios is False:
            self._ratios = _ellipse_ratios(self.name)
        if not self._ratios or handle is None:
            return loaded
        return self._ratios.get(str(handle), loaded)

    def pt(self, p, where):
        x, y = float(p[0]) * self.s, float(p[1]) * self.s
        if not (math.isfinite(x) and math.isfinite(y)) or abs(x) > MAX_COORD or abs(y) > MAX_COORD:
            raise DXFError(f"{where}: coordinate ({x:g}, {y:g}) mm is not a finite drawing coordinate "
                           f"(|x|, |y| <= {MAX_COORD:g} mm)")
        return np.array([x, y])

    def bulge_arc(self, p0, p1, b):
        """The arc from p0 to p1 with bulge b = tan(sweep / 4)."""
        sweep = 4.0 * math.atan(b)
        ch = p1 - p0
        L = float(np.linalg.norm(ch))
        r = L / (2.0 * math.sin(abs(sweep) / 2.0))
        mid = 0.5 * (p0 + p1)
        n = np.array([-ch[1], ch[0]]) / L  # left of the chord
        # the centre is left of the chord for a counter-clockwise arc below 180 degrees
        h = r * math.cos(abs(sweep) / 2.0)
        c = mid + (h if (sweep > 0) == (abs(sweep) < math.pi) else -h) * n
        a0 = math.atan2(p0[1] - c[1], p0[0] - c[0])
        segs = _arcs.circle_arc(c, r, a0, sweep)
        return _snap(segs, p0, p1)


def _snap(segs, p0, p1):
    s0, s1 = segs[0], segs[-1]
    segs[0] = Bezier([p0, *s0.points[1:]], s0.weights)
    s1 = segs[-1]
    segs[-1] = Bezier([*s1.points[:-1], p1], s1.weights)
    return segs


def _entity_pieces(rd, e, where):
    """(segments, closed) of one entity."""
    t = e.dxftype()
    if t == "LINE":
        p0, p1 = rd.pt(e.dxf.start, where), rd.pt(e.dxf.end, where)
        return ([Bezier([p0, p1])] if np.linalg.norm(p1 - p0) > 0 else []), False
    if t in ("ARC", "CIRCLE"):
        c = rd.pt(e.dxf.center, where)
        r = float(e.dxf.radius) * rd.s
        if not (0 < r <= MAX_COORD):
            # (a radius of 1e60 made control points past the kernel's range: a RangeError naming no entity)
            raise DXFError(f"{where}: radius {float(e.dxf.radius):g} must be positive and at most "
                           f"{MAX_COORD:g} mm")
        if t == "CIRCLE":
            return _arcs.circle_arc(c, r, 0.0, 2 * math.pi), True
        a0, a1 = math.radians(e.dxf.start_angle), math.radians(e.dxf.end_angle)
        if not (math.isfinite(a0) and math.isfinite(a1)):
            raise DXFError(f"{where}: arc angles {e.dxf.start_angle:g} and {e.dxf.end_angle:g} are not finite")
        sweep = (a1 - a0) % (2 * math.pi) or 2 * math.pi
        return _arcs.circle_arc(c, r, a0, sweep), False
    if t == "ELLIPSE":
        c = rd.pt(e.dxf.center, where)
        u = np.array([e.dxf.major_axis[0], e.dxf.major_axis[1]], dtype=np.float64) * rd.s
        ratio = float(e.dxf.ratio)
        if ratio == 1.0:
            # ezdxf clamps a ratio above 1 to 1 when it loads the file:
            # the file's own value (the "major" axis is then the minor one)
            ratio = rd.raw_ratio(e.dxf.get("handle", None), ratio)
        major = float(np.linalg.norm(u))
        if not (0 < ratio < math.inf) or not (0 < major <= MAX_COORD and ratio * major <= MAX_COORD):
            raise DXFError(f"{where}: ellipse with major axis ({u[0]:g}, {u[1]:g}) and ratio {ratio:g} is degenerate")
        v = ratio * np.array([-u[1], u[0]])
        if float(e.dxf.extrusion[2]) < 0:
            v = -v  # drawn in a mirrored plane
        t0, t1 = float(e.dxf.start_param), float(e.dxf.end_param)
        sweep = (t1 - t0) % (2 * math.pi) or 2 * math.pi
        closed = abs(sweep - 2 * math.pi) < 1e-12
        return _arcs.ellipse_arc(c, u, v, t0, sweep), closed
    if t in ("LWPOLYLINE", "POLYLINE"):
        if t == "LWPOLYLINE":
            pts = [(x, y, b) for x, y, b in e.get_points("xyb")]
            closed = bool(e.closed)
        else:
            mode = e.get_mode()
            zs = {float(v.dxf.location[2]) for v in e.vertices} if mode == "AcDb3dPolyline" else {0.0}
            if mode not in ("AcDb2dPolyline", "AcDb3dPolyline") or len(zs) > 1:
                raise _NotPlanar(f"a {mode} that is not flat")
            pts = [(v.dxf.location[0], v.dxf.location[1], v.dxf.bulge) for v in e.vertices]
            closed = bool(e.is_closed)
        if len(pts) < 2:
            return [], False
        segs = []
        n = len(pts) if closed else len(pts) - 1
        for i in range(n):
            x0, y0, b = pts[i]
            x1, y1, _ = pts[(i + 1) % len(pts)]
            p0, p1 = rd.pt((x0, y0), where), rd.pt((x1, y1), where)
            if np.linalg.norm(p1 - p0) == 0:
                continue
            segs.extend(rd.bulge_arc(p0, p1, b) if b else [Bezier([p0, p1])])
        return segs, closed
    if t == "SPLINE":
        try:
            if e.control_point_count() == 0:
                tool = e.construction_tool()
                cps, knots, w, deg = tool.control_points, list(tool.knots()), list(tool.weights()), tool.degree
            else:
                cps, knots, w, deg = e.control_points, list(e.knots), list(e.weights), e.dxf.degree
        except Exception as ex:  # ezdxf's own validation
            raise DXFError(f"{where}: spline data are invalid ({ex})") from None
        pts = np.array([rd.pt(p, where) for p in cps])
        if len(knots) != len(pts) + deg + 1:
            raise DXFError(f"{where}: {len(knots)} knots for {len(pts)} control points of degree {deg} "
                           f"(need {len(pts) + deg + 1})")
        try:
            sp = BSpline(deg, knots, pts, w if len(w) else None)
            curve = sp.to_curve()
        except ValueError as ex:
            raise DXFError(f"{where}: {ex}") from None
        ends = np.linalg.norm(curve.segments[0].points[0] - curve.segments[-1].points[-1])
        return list(curve.segments), bool(e.closed) or ends == 0
    raise DXFError(f"{where}: {t} is not geometry kerf offsets (it reads {', '.join(ENTITIES)})")


def _join(pieces, tol):
    """Chains from open pieces (lists of segments) whose ends meet within
    tol (kerf.chaining: nearest ends first, no all-pairs loop)."""
    return [Curve(segs, closed=closed and len(segs) > 1) for segs, closed, _ in chain_pieces(pieces, tol, tol)]


_OCS_TYPES = ("ARC", "CIRCLE", "LWPOLYLINE", "POLYLINE")
# INSERTs nested deeper than this are refused (a block that inserts itself)
MAX_INSERT_DEPTH = 32


def _wcs_pieces(rd, e, where):
    """_entity_pieces in world coordinates: entities drawn in a plane
    seen from below (extrusion (0, 0, -1), a mirrored block) are mirrored
    in x; any other plane is not the drawing's (_NotPlanar)."""
    segs, closed = _entity_pieces(rd, e, where)
    if e.dxftype() in _OCS_TYPES and e.dxf.hasattr("extrusion"):
        ex = [float(v) for v in e.dxf.extrusion]
        if abs(ex[0]) > 1e-9 or abs(ex[1]) > 1e-9:
            raise _NotPlanar("drawn in a tilted plane")
        if ex[2] < 0:
            segs = [Bezier(np.asarray(sg.points) * np.array([-1.0, 1.0]), sg.weights) for sg in segs]
    return segs, closed


def _readfile(ezdxf, name, notes):
    try:
        return ezdxf.readfile(name)
    except OSError as e:
        raise DXFError(f"{name}: cannot read ({e.strerror or e})") from None
    except Exception as first:  # ezdxf.DXFStructureError and friends: try the recover mode
        from ezdxf import recover

        try:
            doc, auditor = recover.readfile(name)
        except Exception as e:
            raise DXFError(f"{name}: not a readable DXF file ({first}; recover mode: {e})") from None
        fixes = len(getattr(auditor, "fixes", []) or [])
        notes.append(f"{name}: damaged DXF ({first}), read in ezdxf's recover mode ({fixes} fixes)")
        return doc


def _explode(ins):
    """The entities of an INSERT in world coordinates, every cell of a
    MINSERT array (a zero z scale, common in 2-D files, made 1: it scales
    nothing of a flat drawing)."""
    if float(ins.dxf.get("zscale", 1.0)) == 0.0:
        ins.dxf.zscale = 1.0
    cells = list(ins.multi_insert()) if getattr(ins, "mcount", 1) > 1 else [ins]
    for cell in cells:
        if float(cell.dxf.get("zscale", 1.0)) == 0.0:
            cell.dxf.zscale = 1.0
        yield from cell.virtual_entities()


def _attr(e, key, default):
    """An entity's DXF attribute, or default where its type has none (an
    entity of a type ezdxf does not know is kept as bare tags)."""
    try:
        return e.dxf.get(key, default)
    except _ezdxf().DXFAttributeError:
        return default


def _entities(msp, notes, name):
    """(entity, where, layer) of the modelspace, INSERTs exploded with their
    transforms (nested blocks too)."""
    def walk(ents, depth, path):
        for k, e in enumerate(ents):
            t = e.dxftype()
            layer = str(_attr(e, "layer", "0"))
            handle = _attr(e, "handle", None) or "virtual"
            where = f"{path}{t} #{k} (handle {handle}, layer {layer})"
            if t == "INSERT":
                if depth >= MAX_INSERT_DEPTH:
                    raise DXFError(f"{name}: {where}: blocks nested deeper than {MAX_INSERT_DEPTH} "
                                   "(a block that inserts itself?)")
                try:
                    parts = list(_explode(e))
                except Exception as ex:
                    notes.append(f"{name}: {where}: block {e.dxf.get('name', '?')!r} cannot be exploded ({ex})")
                    continue
                block = e.dxf.get("name", "?")
                yield from walk(parts, depth + 1, f"{where} > block {block!r}: ")
            else:
                yield e, where, layer

    yield from walk(list(msp), 0, "")


def _line_key(p0, p1, eps):
    """(angle, offset) of the line through p0, p1: its direction folded
    into [0, pi) and its signed distance from the origin."""
    d = p1 - p0
    ang = math.atan2(d[1], d[0]) % math.pi
    u = np.array([math.cos(ang), math.sin(ang)])
    return ang, float(u[0] * p0[1] - u[1] * p0[0]), u


def merge_lines(pieces, eps):
    """Pieces with their duplicate and overlapping collinear lines merged:
    single straight segments on one line (angle within 1e-9, offset within
    eps) whose extents overlap by more than eps become one; exact copies of
    other pieces (either direction) are dropped.  Returns (pieces, how many
    were merged away)."""
    lines, others, seen = [], [], set()
    for p in pieces:
        if len(p) == 1 and p[0].degree == 1 and p[0].weights is None:
            lines.append(p[0])
            continue
        key = tuple(np.round(np.concatenate([s.points.ravel() for s in p]) / max(eps, 1e-300)).astype(np.int64))
        rkey = tuple(np.round(np.concatenate([s.points[::-1].ravel() for s in p[::-1]])
                              / max(eps, 1e-300)).astype(np.int64))
        if key in seen or rkey in seen:
            continue
        seen.add(key)
        others.append(p)
    dropped = len(pieces) - len(lines) - len(others)
    info = []
    for s in lines:
        ang, off, u = _line_key(s.points[0], s.points[-1], eps)
        info.append((ang, off, u, s))
    info.sort(key=lambda r: (r[0], r[1]))
    out, i = [], 0
    while i < len(info):
        j = i + 1  # a run of the same direction and offset
        while j < len(info) and info[j][0] - info[i][0] <= 1e-9 and abs(info[j][1] - info[j - 1][1]) <= eps:
            j += 1
        run = info[i:j]
        u = run[0][2]
        spans = sorted(((min(float(u @ r[3].points[0]), float(u @ r[3].points[-1])),
                        max(float(u @ r[3].points[0]), float(u @ r[3].points[-1])), r[3]) for r in run),
                       key=lambda sp: (sp[0], sp[1]))  # (equal spans: the segments do not order)
        cur = None
        for a, b, seg in spans:
            if cur is not None and a < cur[1] - eps:  # overlaps the current one: merge
                if b > cur[1]:
                    far = seg.points[0] if float(u @ seg.points[0]) > float(u @ seg.points[-1]) else seg.points[-1]
                    cur = (cur[0], b, cur[2], far)
                dropped += 1
                continue
            if cur is not None:
                out.append([Bezier([cur[2], cur[3]])])
            ends = (seg.points[0], seg.points[-1]) if float(u @ seg.points[0]) <= float(u @ seg.points[-1]) \
                else (seg.points[-1], seg.points[0])
            cur = (a, b, ends[0], ends[1])
        if cur is not None:
            out.append([Bezier([cur[2], cur[3]])])
        i = j
    return others + out, dropped


def read_dxf(path, layers=None):
    """The geometry of a DXF file's modelspace (see the module doc) as a
    dict: curves (mm), labels (each chain's entities: handle and layer),
    layers (each chain's layer), skipped ({kind: [entity names]}: what is
    not offset), layer_counts ({layer: entities}), notes (warnings: recover
    mode, blocks that cannot be exploded).  layers: names to keep, None for
    all."""
    ezdxf = _ezdxf()
    name = str(path)
    notes = []
    doc = _readfile(ezdxf, name, notes)
    try:
        units = int(doc.header.get("$INSUNITS", 0))
    except (TypeError, ValueError):
        units = 0
    if units not in _UNITS:
        raise DXFError(f"{name}: $INSUNITS = {units} is not a length unit kerf reads (0, 1, 2, 4, 5, 6)")
    rd = _Reader(name, _UNITS[units])
    skipped, counts = {}, {}
    closed, closed_labels, closed_layers = [], [], []
    open_by_layer = {}
    for e, where, layer in _entities(doc.modelspace(), notes, name):
        counts[layer] = counts.get(layer, 0) + 1
        if layers is not None and layer not in layers:
            continue
        t = e.dxftype()
        if t not in ENTITIES:
            skipped.setdefault(t, []).append(where)
            continue
        try:
            segs, is_closed = _wcs_pieces(rd, e, f"{name}: {where}")
        except _NotPlanar as why:
            skipped.setdefault(f"{t} ({why})", []).append(where)
            continue
        except ezdxf.DXFError as ex:  # (an attribute a damaged entity lacks, or of the wrong kind)
            raise DXFError(f"{name}: {where}: cannot be read ({ex})") from None
        if not segs:
            skipped.setdefault("zero-size " + t, []).append(where)
            continue
        if is_closed:
            s = segs[-1]
            segs[-1] = Bezier([*s.points[:-1], segs[0].points[0]], s.weights)
            closed.append(Curve(segs, closed=True))
            closed_labels.append(where)
            closed_layers.append(layer)
        else:
            open_by_layer.setdefault(layer, []).append((segs, where))
    if layers is not None:
        unknown = [n for n in layers if n not in counts]
        if unknown:
            raise DXFError(f"{name}: no layer {unknown[0]!r} (the file's layers: {', '.join(map(repr, counts))})")
    boxes = [np.asarray(c.bbox()) for c in closed] + [np.asarray(Curve(p).bbox()) for v in open_by_layer.values()
                                                       for p, _ in v]
    size = 1.0
    if boxes:
        lo = np.min([b[0] for b in boxes], axis=0)
        hi = np.max([b[1] for b in boxes], axis=0)
        size = max(1.0, float(np.hypot(*(hi - lo))))
    curves, labels, layer_of = list(closed), list(closed_labels), list(closed_layers)
    merged = 0
    for layer, items in open_by_layer.items():
        pieces, gone = merge_lines([p for p, _ in items], 1e-9 * size)
        merged += gone
        chains = _join(pieces, 1e-9 * size)
        curves += chains
        first = items[0][1]
        labels += [f"open entities of layer {layer} (the first: {first})"] * len(chains)
        layer_of += [layer] * len(chains)
    if merged:
        notes.append(f"{name}: {merged} duplicate or overlapping LINE/ARC piece{'s' if merged != 1 else ''} "
                     "merged before chaining")
    if not curves:
        raise DXFError(f"{name}: no geometry to offset in the modelspace"
                       + (f" ({sum(len(v) for v in skipped.values())} entities of other kinds: "
                          f"{', '.join(sorted(skipped))})" if skipped else ""))
    return {"curves": curves, "labels": labels, "layers": layer_of, "skipped": skipped, "layer_counts": counts,
            "notes": notes}


def load_dxf(path, layers=None):
    """Curves of a DXF file's modelspace (see the module doc), in mm
    (read_dxf: with labels, layers and what was skipped)."""
    return read_dxf(path, layers)["curves"]


def _angle_deg(p, c):
    return math.degrees(math.atan2(p[1] - c[1], p[0] - c[0]))


def save_dxf(path, curves, layers=None):
    """Write curves as a DXF file (R2010, mm), atomically; with layers (a
    name per curve) each curve's entities on its layer (layer "0" without)."""
    ezdxf = _ezdxf()
    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = 4
    doc.units = 4
    msp = doc.modelspace()
    if layers is not None and len(layers) != len(curves):
        from ._errors import InvalidArgumentError

        raise InvalidArgumentError(f"layers: one name per curve ({len(curves)}), got {len(layers)}", -2, 3, -1)
    for i, c in enumerate(curves):
        name = "0" if layers is None or layers[i] is None else str(layers[i])
        if name not in doc.layers:
            doc.layers.add(name)
        _add_curve(msp, c, {"layer": name})
    tmp = f"{path}.tmp{os.getpid()}"
    try:
        doc.saveas(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def _add_curve(msp, c, attribs):
    """The entities of curve c: LINE, ARC, ELLIPSE or SPLINE per segment."""
    for seg in c.segments:
        p = np.asarray(seg.points, dtype=np.float64)
        if _arcs._is_line(seg):
            msp.add_line(tuple(p[0]), tuple(p[-1]), dxfattribs=attribs)
            continue
        k = _arcs.circle_of(seg)
        if k is not None:
            ctr, r, _, sweep = k
            a, b = (p[0], p[-1]) if sweep > 0 else (p[-1], p[0])  # ARC runs counter-clockwise
            msp.add_arc(tuple(ctr), r, _angle_deg(a, ctr), _angle_deg(b, ctr), dxfattribs=attribs)
            continue
        k = _arcs.conic_of(seg)
        if k is not None:
            ctr, u, v, _, sweep = k
            rx, ry, rot = _arcs.ellipse_axes(u, v)
            major = rx * np.array([math.cos(rot), math.sin(rot)])
            minor_dir = np.array([-math.sin(rot), math.cos(rot)])
            ccw = (p[1][0] - p[0][0]) * (p[2][1] - p[1][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[1][0]) > 0
            a, b = (p[0], p[-1]) if ccw else (p[-1], p[0])

            def param(q):
                d = q - ctr
                return math.atan2(float(d @ minor_dir) / ry, float(d @ major) / (rx * rx))

            msp.add_ellipse(tuple(ctr), major_axis=(major[0], major[1], 0.0), ratio=ry / rx,
                            start_param=param(a), end_param=param(b), dxfattribs=attribs)
            continue
        n = seg.degree
        knots = [0.0] * (n + 1) + [1.0] * (n + 1)
        pts3 = [(float(x), float(y), 0.0) for x, y in p[:, :2]]
        if seg.weights is None:
            msp.add_open_spline(pts3, degree=n, knots=knots, dxfattribs=attribs)
        else:
            msp.add_rational_spline(pts3, [float(w) for w in seg.weights], degree=n, knots=knots,
                                    dxfattribs=attribs)
