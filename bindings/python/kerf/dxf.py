"""DXF in and out through ezdxf.

In (``load_dxf``): the modelspace's LINE, ARC, CIRCLE, LWPOLYLINE (with
bulges), POLYLINE (2-D), SPLINE (its NURBS data: degree, knots, control points,
weights; fit-point-only splines through ezdxf's construction) and ELLIPSE
entities, in millimetres ($INSUNITS: unitless and mm as they are; inches,
feet, cm, m converted).  Arcs and ellipses become exact rational quadratics
(kerf.arcs).  Entities that share end points are joined into chains (closed
when they return to their start).  Any other entity is refused with a
DXFError naming it (kerf does not guess what a TEXT or HATCH should cut).

Out (``save_dxf``): R2010, $INSUNITS = mm; straight segments as LINE,
circular arcs as ARC, elliptical ones as ELLIPSE,
everything else as one SPLINE per segment with its exact rational data.
"""

from __future__ import annotations

import math
import os

import numpy as np

from . import arcs as _arcs
from .curves import BSpline, Bezier, Curve

__all__ = ["load_dxf", "save_dxf", "DXFError", "ENTITIES"]

ENTITIES = ("LINE", "ARC", "CIRCLE", "LWPOLYLINE", "POLYLINE", "SPLINE", "ELLIPSE")
# $INSUNITS codes -> millimetres per drawing unit
_UNITS = {0: 1.0, 1: 25.4, 2: 304.8, 4: 1.0, 5: 10.0, 6: 1000.0}
MAX_COORD = 1e9


from .io import FormatError  # noqa: E402


class DXFError(FormatError):
    """The DXF cannot be read as kerf geometry; the message says where."""


def _ezdxf():
    try:
        import ezdxf
    except ImportError:  # pragma: no cover - a dependency of the package
        raise DXFError("DXF needs the ezdxf package (pip install ezdxf)") from None
    return ezdxf


class _Reader:
    def __init__(self, name, scale):
        self.name = name
        self.s = scale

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
        if not (r > 0):
            raise DXFError(f"{where}: radius {e.dxf.radius!r} must be positive")
        if t == "CIRCLE":
            return _arcs.circle_arc(c, r, 0.0, 2 * math.pi), True
        a0, a1 = math.radians(e.dxf.start_angle), math.radians(e.dxf.end_angle)
        sweep = (a1 - a0) % (2 * math.pi) or 2 * math.pi
        return _arcs.circle_arc(c, r, a0, sweep), False
    if t == "ELLIPSE":
        c = rd.pt(e.dxf.center, where)
        u = np.array([e.dxf.major_axis[0], e.dxf.major_axis[1]], dtype=np.float64) * rd.s
        ratio = float(e.dxf.ratio)
        if not (0 < ratio <= 1) or not np.linalg.norm(u) > 0:
            raise DXFError(f"{where}: ellipse with major axis {tuple(u)} and ratio {ratio} is degenerate")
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
            if e.get_mode() != "AcDb2dPolyline":
                raise DXFError(f"{where}: only 2-D POLYLINEs are read (this one is {e.get_mode()})")
            pts = [(v.dxf.location[0], v.dxf.location[1], v.dxf.bulge) for v in e.vertices]
            closed = bool(e.is_closed)
        if len(pts) < 2:
            raise DXFError(f"{where}: a polyline needs at least 2 vertices")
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
    """Chains from open pieces (lists of segments) whose ends meet within tol."""
    chains = []
    pool = [list(p) for p in pieces]

    def rev(segs):
        return [Bezier(s.points[::-1], None if s.weights is None else s.weights[::-1]) for s in segs[::-1]]

    while pool:
        chain = pool.pop(0)
        grown = True
        while grown and pool:
            grown = False
            head, tail = chain[0].points[0], chain[-1].points[-1]
            for i, p in enumerate(pool):
                a, b = p[0].points[0], p[-1].points[-1]
                if np.linalg.norm(a - tail) <= tol:
                    chain = chain + p
                elif np.linalg.norm(b - tail) <= tol:
                    chain = chain + rev(p)
                elif np.linalg.norm(b - head) <= tol:
                    chain = p + chain
                elif np.linalg.norm(a - head) <= tol:
                    chain = rev(p) + chain
                else:
                    continue
                pool.pop(i)
                grown = True
                break
        # shared end points exactly
        for k in range(1, len(chain)):
            s = chain[k]
            if not np.array_equal(chain[k - 1].points[-1], s.points[0]):
                chain[k] = Bezier([chain[k - 1].points[-1], *s.points[1:]], s.weights)
        closed = len(chain) > 1 and np.linalg.norm(chain[0].points[0] - chain[-1].points[-1]) <= tol
        if closed:
            s = chain[-1]
            chain[-1] = Bezier([*s.points[:-1], chain[0].points[0]], s.weights)
        chains.append(Curve(chain, closed=closed))
    return chains


def load_dxf(path):
    """Curves of a DXF file's modelspace (see the module doc), in mm."""
    ezdxf = _ezdxf()
    name = str(path)
    try:
        doc = ezdxf.readfile(name)
    except OSError as e:
        raise DXFError(f"{name}: cannot read ({e.strerror or e})") from None
    except Exception as e:  # ezdxf.DXFStructureError and friends
        raise DXFError(f"{name}: not a readable DXF file ({e})") from None
    units = int(doc.header.get("$INSUNITS", 0))
    if units not in _UNITS:
        raise DXFError(f"{name}: $INSUNITS = {units} is not a length unit kerf reads (0, 1, 2, 4, 5, 6)")
    rd = _Reader(name, _UNITS[units])
    closed, open_pieces = [], []
    for k, e in enumerate(doc.modelspace()):
        where = f"{name}: {e.dxftype()} #{k} (handle {e.dxf.handle})"
        segs, is_closed = _entity_pieces(rd, e, where)
        if not segs:
            continue
        if is_closed:
            s = segs[-1]
            segs[-1] = Bezier([*s.points[:-1], segs[0].points[0]], s.weights)
            closed.append(Curve(segs, closed=True))
        else:
            open_pieces.append(segs)
    size = 1.0
    boxes = [np.asarray(c.bbox()) for c in closed] + [np.asarray(Curve(p).bbox()) for p in open_pieces]
    if boxes:
        lo = np.min([b[0] for b in boxes], axis=0)
        hi = np.max([b[1] for b in boxes], axis=0)
        size = max(1.0, float(np.hypot(*(hi - lo))))
    curves = closed + _join(open_pieces, 1e-9 * size)
    if not curves:
        raise DXFError(f"{name}: no geometry in the modelspace")
    return curves


def _angle_deg(p, c):
    return math.degrees(math.atan2(p[1] - c[1], p[0] - c[0]))


def save_dxf(path, curves):
    """Write curves as a DXF file (R2010, mm), atomically."""
    ezdxf = _ezdxf()
    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = 4
    doc.units = 4
    msp = doc.modelspace()
    for c in curves:
        for seg in c.segments:
            p = np.asarray(seg.points, dtype=np.float64)
            if _arcs._is_line(seg):
                msp.add_line(tuple(p[0]), tuple(p[-1]))
                continue
            k = _arcs.circle_of(seg)
            if k is not None:
                ctr, r, _, sweep = k
                a, b = (p[0], p[-1]) if sweep > 0 else (p[-1], p[0])  # ARC runs counter-clockwise
                msp.add_arc(tuple(ctr), r, _angle_deg(a, ctr), _angle_deg(b, ctr))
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
                                start_param=param(a), end_param=param(b))
                continue
            n = seg.degree
            knots = [0.0] * (n + 1) + [1.0] * (n + 1)
            pts3 = [(float(x), float(y), 0.0) for x, y in p[:, :2]]
            if seg.weights is None:
                msp.add_open_spline(pts3, degree=n, knots=knots)
            else:
                msp.add_rational_spline(pts3, [float(w) for w in seg.weights], degree=n, knots=knots)
    tmp = f"{path}.tmp{os.getpid()}"
    try:
        doc.saveas(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
