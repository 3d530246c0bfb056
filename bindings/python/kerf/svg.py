"""SVG in and out for kerf geometry.

Out (``Picture``, ``save_svg``): coordinates are model units (millimetres),
y up; the document flips y so the picture looks like the model, and states
its units (width/height in mm, a viewBox in mm).  Integral segments of degree
1-3 are written exactly as SVG line, quadratic and cubic commands; rational
quadratics that are circular or elliptical arcs as exact SVG arcs (``A``);
any other segment (rational cubics, degree above 3) as integral cubics
within ``tol`` (Hermite cubics on pieces halved until their parametric
distance, at 16 parameters per piece, is at most tol -- an upper bound of the
geometric one there).

In (``load_svg``): parsed with svgelements (a maintained, pure-Python SVG
parser that resolves every path command, relative and absolute, transforms,
basic shapes, units and the viewBox: kerf does not write its own parser);
lengths come out in CSS pixels at 96 per inch and are converted to
millimetres, y flipped up.  Lines, quadratic and cubic curves stay as they are
(no flattening); elliptical and circular arcs become exact rational
quadratics (kerf.arcs).  Each subpath is one chain, closed when it ends with Z
or returns to its start.
"""

from __future__ import annotations

import math
import re

import numpy as np

from . import arcs as _arcs
from . import svgpath as _svgpath
from .curves import Bezier, Curve

__all__ = ["Picture", "save_svg", "load_svg", "SVGError"]

MM_PER_PX = 25.4 / 96.0
# coordinates beyond this (in mm) are refused as nonsense
MAX_COORD = 1e9


from ._errors import FormatError  # noqa: E402


class SVGError(FormatError):
    """The SVG cannot be read as kerf geometry; the message says where."""


def _fmt(v, digits=6):
    return f"{float(v):.{digits}g}"


def hermite_cubics(seg, tol, max_depth=30):
    """Integral cubics within tol of seg (Hermite interpolation of positions
    and derivatives on pieces halved until the parametric distance at 16
    parameters per piece is at most tol)."""
    out = []
    stack = [(0.0, 1.0, 0)]
    while stack:
        a, b, depth = stack.pop()
        p0, p3 = np.asarray(seg.eval(a)), np.asarray(seg.eval(b))
        d0 = np.asarray(seg.deriv(a, 1))[-1] * (b - a)
        d1 = np.asarray(seg.deriv(b, 1))[-1] * (b - a)
        h = Bezier([p0, p0 + d0 / 3.0, p3 - d1 / 3.0, p3])
        u = np.linspace(0.0, 1.0, 17)
        err = float(np.max(np.linalg.norm(h.eval(u) - seg.eval(a + u * (b - a)), axis=1)))
        if err <= tol or depth >= max_depth:
            out.append((a, h))
        else:
            m = 0.5 * (a + b)
            stack.append((m, b, depth + 1))
            stack.append((a, m, depth + 1))
    return [h for _, h in sorted(out, key=lambda x: x[0])]


class Picture:
    """Collects styled elements, then writes one SVG file."""

    def __init__(self, tol=1e-6, digits=6):
        self.tol = tol
        self.digits = digits
        self.items = []
        self.lo = np.array([np.inf, np.inf])
        self.hi = np.array([-np.inf, -np.inf])

    def _grow(self, pts):
        pts = np.asarray(pts, dtype=np.float64)[:, :2]
        self.lo = np.minimum(self.lo, pts.min(axis=0))
        self.hi = np.maximum(self.hi, pts.max(axis=0))

    def _n(self, v):
        return _fmt(v, self.digits)

    def _xy(self, p):
        return f"{self._n(p[0])},{self._n(-p[1])}"

    def _segment_d(self, seg, first):
        p = seg.points
        d = f"M {self._xy(p[0])} " if first else ""
        if seg.weights is None and seg.degree == 1:
            return d + f"L {self._xy(p[1])} "
        if seg.weights is None and seg.degree == 2:
            return d + f"Q {self._xy(p[1])} {self._xy(p[2])} "
        if seg.weights is None and seg.degree == 3:
            return d + f"C {self._xy(p[1])} {self._xy(p[2])} {self._xy(p[3])} "
        k = _arcs.conic_of(seg)
        if k is not None:
            # an exact SVG arc; y is flipped, so the rotation and the turning
            # direction flip too (counter-clockwise in the model = sweep 0)
            _, u, v, _, sweep = k
            rx, ry, rot = _arcs.ellipse_axes(u, v)
            ccw = (p[1][0] - p[0][0]) * (p[2][1] - p[1][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[1][0]) > 0
            return d + (f"A {self._n(rx)} {self._n(ry)} {self._n(-math.degrees(rot))} "
                        f"{1 if sweep > math.pi else 0} {0 if ccw else 1} {self._xy(p[2])} ")
        for h in hermite_cubics(seg, self.tol):
            q = h.points
            d += f"C {self._xy(q[1])} {self._xy(q[2])} {self._xy(q[3])} "
        return d

    def curve(self, curve, style):
        """A chain (kerf.Curve) as one path."""
        d = ""
        for i, seg in enumerate(curve.segments):
            d += self._segment_d(seg, i == 0)
            self._grow(seg.points)
        if curve.closed:
            d += "Z"
        self.items.append(f'<path d="{d.strip()}" style="{style}"/>')

    def segment(self, seg, style):
        self._grow(seg.points)
        self.items.append(f'<path d="{self._segment_d(seg, True).strip()}" style="{style}"/>')

    def polyline(self, pts, style, closed=False):
        pts = np.asarray(pts, dtype=np.float64)
        self._grow(pts)
        tag = "polygon" if closed else "polyline"
        coords = " ".join(self._xy(p) for p in pts)
        self.items.append(f'<{tag} points="{coords}" style="{style}"/>')

    def dot(self, p, r, style):
        self._grow(np.array([p]))
        self.items.append(f'<circle cx="{self._n(p[0])}" cy="{self._n(-p[1])}" r="{self._n(r)}" style="{style}"/>')

    def rect(self, lo, hi, style):
        self._grow(np.array([lo, hi]))
        self.items.append(
            f'<rect x="{self._n(lo[0])}" y="{self._n(-hi[1])}" width="{self._n(hi[0] - lo[0])}" '
            f'height="{self._n(hi[1] - lo[1])}" style="{style}"/>'
        )

    def text(self, p, s, size):
        self._grow(np.array([p]))
        self.items.append(
            f'<text x="{self._n(p[0])}" y="{self._n(-p[1])}" font-family="sans-serif" '
            f'font-size="{self._n(size)}">{s}</text>'
        )

    def write(self, path, title="kerf", margin=0.05):
        """Write the picture (atomically: nothing partly written on failure)."""
        if not self.items:
            self.lo = np.zeros(2)
            self.hi = np.ones(2)
        span = self.hi - self.lo
        m = margin * float(max(span.max(), 1e-9))
        x0, y0 = self.lo[0] - m, -(self.hi[1] + m)
        w, h = span[0] + 2 * m, span[1] + 2 * m
        body = "\n  ".join(self.items)
        svg = (
            '<?xml version="1.0" encoding="UTF-8"?>\n'
            f'<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="{INKSCAPE_NS}" '
            f'width="{self._n(w)}mm" height="{self._n(h)}mm" '
            f'viewBox="{self._n(x0)} {self._n(y0)} {self._n(w)} {self._n(h)}">\n'
            f"  <title>{title}</title>\n"
            "  <!-- units: millimetres; written by kerf -->\n"
            f"  {body}\n</svg>\n"
        )
        from .sources import write_text_atomic

        write_text_atomic(path, svg)


# ---- files ------------------------------------------------------------------------

STYLES = {
    "input": "fill:none;stroke:#000000;stroke-width:0.25",
    "raw": "fill:none;stroke:#d62728;stroke-width:0.15;stroke-dasharray:0.8,0.4",
    "trimmed": "fill:none;stroke:#1f77b4;stroke-width:0.35",
    "cusp": "fill:#2ca02c;stroke:none",
}
# STYLES' widths and dashes are for a drawing this size (mm, its box's
# diagonal); a drawing of another size gets them scaled alike, so a 6 mm
# icon's strokes do not swamp it nor a 2 m sheet's vanish
STYLE_SIZE = 100.0


def _scaled(style, size):
    """style with its stroke-width and dasharray scaled for a drawing of size."""
    f = size / STYLE_SIZE if size > 0 else 1.0

    def num(m):
        return ",".join(f"{float(v) * f:.4g}" for v in m.group(2).split(","))

    return re.sub(r"(stroke-width:|stroke-dasharray:)([\d.,]+)", lambda m: m.group(1) + num(m), style)


INKSCAPE_NS = "http://www.inkscape.org/namespaces/inkscape"


def _layer_groups(curves, layers):
    """[(name or None, [curves])] in the order the layers first come."""
    if layers is None:
        return [(None, list(curves))]
    if len(layers) != len(curves):
        from ._errors import InvalidArgumentError

        raise InvalidArgumentError(f"layers: one name per curve ({len(curves)}), got {len(layers)}", -2, 3, -1)
    groups = {}
    for c, name in zip(curves, layers):
        groups.setdefault(name, []).append(c)
    return list(groups.items())


def save_svg(path, curves, tol=1e-6, input=None, raw=None, cusps=None, title="kerf offset", layers=None):
    """Write curves (the result) as an SVG file in millimetres: exact lines,
    quadratics, cubics and arcs (other segments as cubics within tol).
    Optionally the input (black), the raw untrimmed offset (dashed red) and
    cusp points (green dots) underneath, each in a group with its id.  With
    layers (a name per curve), the result is one Inkscape layer per name (a
    top-level group with inkscape:groupmode="layer" and its label), which
    kerf and Inkscape read back as layers."""
    from xml.sax.saxutils import quoteattr

    groups = _layer_groups(curves, layers)
    pic = Picture(tol=tol, digits=15)
    boxes = [np.asarray(c.bbox())[:, :2] for c in list(curves) + list(input or []) + list(raw or [])]
    size = float(np.hypot(*(np.max([b[1] for b in boxes], axis=0) - np.min([b[0] for b in boxes], axis=0)))) \
        if boxes else STYLE_SIZE
    for name, group in (("input", input), ("raw", raw)):
        if group:
            pic.items.append(f'<g id="{name}">')
            for c in group:
                pic.curve(c, _scaled(STYLES[name], size))
            pic.items.append("</g>")
    if cusps is not None and len(cusps):
        pic.items.append('<g id="cusps">')
        for q in cusps:
            pic.dot(q, 0.005 * size, STYLES["cusp"])
        pic.items.append("</g>")
    for k, (name, group) in enumerate(groups):
        if name is None:
            pic.items.append('<g id="offset">')
        else:
            pic.items.append(f'<g id="layer{k + 1}" inkscape:groupmode="layer" inkscape:label={quoteattr(str(name))}>')
        for c in group:
            pic.curve(c, _scaled(STYLES["trimmed"], size))
        pic.items.append("</g>")
    pic.write(path, title=title)


def _svg_module():
    try:
        import svgelements
    except ImportError:  # pragma: no cover - a dependency of the package
        raise SVGError("reading SVG needs the svgelements package (pip install svgelements)") from None
    return svgelements


_UNIT_MM = {"mm": 1.0, "cm": 10.0, "in": 25.4, "pt": 25.4 / 72.0, "pc": 25.4 / 6.0, "px": MM_PER_PX,
            "q": 0.25, "": MM_PER_PX}


def _length_mm(text, where):
    """A root width/height in millimetres (None for percentages or absent)."""
    if text is None:
        return None
    m = re.fullmatch(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-zA-Z%]*)\s*", text)
    if not m:
        raise SVGError(f"{where}: cannot read the length {text!r}")
    unit = m.group(2).lower()
    if unit == "%":
        return None
    if unit not in _UNIT_MM:
        raise SVGError(f"{where}: unknown unit {m.group(2)!r} in {text!r}")
    return float(m.group(1)) * _UNIT_MM[unit]


class _Frame:
    """User units of the root to model millimetres: x_mm = s (x + ox),
    y_mm = -s (y + oy), where svgelements reports root user coordinates
    minus the viewBox origin (ox, oy)."""

    def __init__(self, scale, ox, oy):
        self.s, self.ox, self.oy = scale, ox, oy

    def pt(self, p, where):
        x, y = self.s * (float(p[0]) + self.ox), -self.s * (float(p[1]) + self.oy)
        if not (math.isfinite(x) and math.isfinite(y)) or abs(x) > MAX_COORD or abs(y) > MAX_COORD:
            raise SVGError(f"{where}: coordinate ({x:g}, {y:g}) mm is not a finite drawing coordinate "
                           f"(|x|, |y| <= {MAX_COORD:g} mm)")
        return np.array([x, y])


def _root_frame(root, name):
    """Rewrite the root so svgelements keeps user units (width and height =
    the viewBox size, unitless) and return the exact user-unit scale in mm."""
    w = _length_mm(root.get("width"), f"{name}: <svg width>")
    h = _length_mm(root.get("height"), f"{name}: <svg height>")
    for key, v in (("width", w), ("height", h)):
        # (a negative size is an error in SVG; read as a scale it mirrored
        # the drawing)
        if v is not None and not (v > 0 and math.isfinite(v)):
            raise SVGError(f"{name}: <svg {key}> {root.get(key)!r} is not a positive length")
    vb = root.get("viewBox")
    if vb is None:
        # user units are CSS pixels
        return _Frame(MM_PER_PX, 0.0, 0.0)
    try:
        x0, y0, vw, vh = (float(v) for v in vb.replace(",", " ").split())
    except ValueError:
        raise SVGError(f"{name}: <svg viewBox> {vb!r} is not four numbers") from None
    if not (vw > 0 and vh > 0) or not all(math.isfinite(v) for v in (x0, y0, vw, vh)):
        raise SVGError(f"{name}: <svg viewBox> {vb!r} needs a positive width and height")
    scales = [v for v in ((w / vw) if w else None, (h / vh) if h else None) if v]
    # preserveAspectRatio's default (meet) keeps the smaller scale; no size: px
    scale = min(scales) if scales else MM_PER_PX
    root.set("width", repr(vw))
    root.set("height", repr(vh))
    return _Frame(scale, x0, y0)


def _arc_segments(fr, a, where):
    """An svgelements Arc as exact rational quadratics (in mm, y up)."""
    c = fr.pt(a.center, where)
    u = fr.pt(a.prx, where) - c
    v = fr.pt(a.pry, where) - c
    p0, p1 = fr.pt(a.start, where), fr.pt(a.end, where)
    M = np.column_stack([u, v])
    if abs(np.linalg.det(M)) <= 1e-300:
        return [Bezier([p0, p1])]
    t0 = math.atan2(*np.linalg.solve(M, p0 - c)[::-1])
    t1 = math.atan2(*np.linalg.solve(M, p1 - c)[::-1])
    mid = fr.pt(a.point(0.5), where)
    best = None
    for sweep in ((t1 - t0) % (2 * math.pi), (t1 - t0) % (2 * math.pi) - 2 * math.pi):
        if sweep == 0:
            sweep = 2 * math.pi
        m = c + u * math.cos(t0 + sweep / 2) + v * math.sin(t0 + sweep / 2)
        e = float(np.linalg.norm(m - mid))
        if best is None or e < best[0]:
            best = (e, sweep)
    segs = _arcs.ellipse_arc(c, u, v, t0, best[1])
    # exact end points (the arc's own), so chains close without gaps
    s0, s1 = segs[0], segs[-1]
    segs[0] = Bezier([p0, *s0.points[1:]], s0.weights)
    segs[-1] = Bezier([*s1.points[:-1], p1], s1.weights)
    return segs


def _differ(p, q):
    """Whether the planar points p and q differ (np.array_equal's cost per
    joint, without its generality)."""
    return p[0] != q[0] or p[1] != q[1]


def _shape_segments(se, fr, el, where):
    """A shape's segments in mm, as tuples: ("M",), ("Z",), ("L", p0, p1),
    ("Q", p0, c, p1), ("C", p0, c1, c2, p1) (numpy points) and ("A", [its
    exact rational pieces]); a path's from its data by kerf.svgpath, any
    other shape's through svgelements' path of it."""
    data = el.values.get(_KERF_D) if isinstance(el, se.Path) else None
    if data is None:
        path = se.Path(el)
        path.reify()
        return [_from_svgelements(se, fr, sg, where) for sg in path]
    M = el.transform
    a, b, c, d, e, f = float(M.a), float(M.b), float(M.c), float(M.d), float(M.e), float(M.f)

    def pt(p):
        return fr.pt((a * p[0] + c * p[1] + e, b * p[0] + d * p[1] + f), where)

    out = []
    for sg in _svgpath.segments(data):
        kind = sg[0]
        if kind == "M":
            pt(sg[1])  # checked like every coordinate (a lone moveto too)
        if kind in "MZ":
            out.append((kind,))
        elif kind == "A":
            p0, p1, centre, u, v, t0, dt = sg[1:]
            cm = pt(centre)
            segs = _arcs.ellipse_arc(cm, pt((centre[0] + u[0], centre[1] + u[1])) - cm,
                                     pt((centre[0] + v[0], centre[1] + v[1])) - cm, t0, dt)
            q0, q1 = pt(p0), pt(p1)  # exact end points (the arc's own), so chains close without gaps
            segs[0] = Bezier([q0, *segs[0].points[1:]], segs[0].weights)
            segs[-1] = Bezier([*segs[-1].points[:-1], q1], segs[-1].weights)
            out.append(("A", segs))
        else:
            out.append((kind, *[pt(p) for p in sg[1:]]))
    return out


def _from_svgelements(se, fr, s, where):
    """One svgelements segment as _shape_segments' tuple."""
    if isinstance(s, se.Move):
        fr.pt(s.end, where)  # checked like every coordinate
        return ("M",)
    if isinstance(s, se.Close):
        return ("Z",)
    if isinstance(s, se.Line):
        return ("L", fr.pt(s.start, where), fr.pt(s.end, where))
    if isinstance(s, se.QuadraticBezier):
        return ("Q", fr.pt(s.start, where), fr.pt(s.control, where), fr.pt(s.end, where))
    if isinstance(s, se.CubicBezier):
        return ("C", fr.pt(s.start, where), fr.pt(s.control1, where), fr.pt(s.control2, where), fr.pt(s.end, where))
    if isinstance(s, se.Arc):
        if float(np.linalg.norm(fr.pt(s.end, where) - fr.pt(s.start, where))) > 0:
            return ("A", _arc_segments(fr, s, where))
        return ("A", [])
    return ("A", [])  # (nothing to draw)


def _ellipse_segments(fr, el, where):
    """A <circle> or <ellipse> as its four exact rational quarter arcs in mm,
    straight from its centre, radii and transform (svgelements' path of four
    arcs, each taken apart again, cost 30 times as much: 20 000 circles took
    most of a minute); None when a radius is not positive."""
    rx, ry = float(el.rx), float(el.ry)
    if not (rx > 0 and ry > 0 and math.isfinite(rx) and math.isfinite(ry)):
        return None
    M = el.transform
    cx, cy = float(el.cx), float(el.cy)
    c = fr.pt(M.point_in_matrix_space((cx, cy)), where)
    u = fr.pt(M.point_in_matrix_space((cx + rx, cy)), where) - c
    v = fr.pt(M.point_in_matrix_space((cx, cy + ry)), where) - c
    if abs(u[0] * v[1] - u[1] * v[0]) <= 1e-300:
        return None
    return _arcs.ellipse_arc(c, u, v, 0.0, 2 * math.pi)


_NOT_GEOMETRY = {"text": "text", "image": "image", "foreignObject": "foreignObject", "video": "video",
                 "audio": "audio", "canvas": "canvas", "iframe": "iframe"}
_SHAPES = ("path", "rect", "circle", "ellipse", "line", "polyline", "polygon")
_KERF_LAYER = "data-kerf-layer"
_KERF_NUM = "data-kerf-element"
_KERF_D = "data-kerf-d"  # a path's data, kept from svgelements (kerf.svgpath reads it)


def _local(tag):
    return tag.rsplit("}", 1)[-1] if isinstance(tag, str) else ""


def _hidden(el):
    style = (el.get("style") or "").replace(" ", "").lower()
    return el.get("display") == "none" or "display:none" in style


def _zero_size(el, tag):
    def num(key):
        try:
            return float(re.sub(r"[a-zA-Z%]+$", "", (el.get(key) or "").strip()) or "nan")
        except ValueError:
            return float("nan")

    if tag == "rect":
        return num("width") == 0 or num("height") == 0
    if tag == "circle":
        return num("r") == 0
    if tag == "ellipse":
        return num("rx") == 0 or num("ry") == 0
    if tag == "path":
        return not (el.get("d") or "").strip()
    if tag in ("polyline", "polygon"):
        return not (el.get("points") or "").strip()
    return False


_PATH_ARGS = {"m": 2, "l": 2, "h": 1, "v": 1, "c": 6, "s": 4, "q": 4, "t": 2, "a": 7, "z": 0}
_PATH_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_PATH_SEP = re.compile(r"[\s,]*")


def path_data_error(d):
    """What is wrong with SVG path data d by the grammar of SVG 1.1 (8.3.9),
    or None: it starts with a moveto, and every command has whole groups of
    arguments (an arc's flags are single digits 0 or 1, which may run on).
    svgelements stops reading at a bad token, which silently cut the path
    there."""
    i, n, cmd, first = 0, len(d), None, True

    def skip(j):
        return _PATH_SEP.match(d, j).end()

    i = skip(0)
    while i < n:
        c = d[i]
        if c.isalpha():
            if c.lower() not in _PATH_ARGS:
                return f"unknown command {c!r} at character {i}"
            if first and c.lower() != "m":
                return f"path data must start with a moveto (M or m), not {c!r}"
            cmd, first = c.lower(), False
            i = skip(i + 1)
            if cmd == "z":
                continue
        elif cmd is None:
            return f"path data must start with a moveto (M or m), not {c!r}"
        elif cmd == "z":
            return f"a number after closepath at character {i}"
        groups = 0
        while True:
            for k in range(_PATH_ARGS[cmd]):
                if cmd == "a" and k in (3, 4):
                    if i < n and d[i] in "01":
                        i = skip(i + 1)
                        continue
                    return f"arc flag expected at character {i}"
                m = _PATH_NUMBER.match(d, i)
                if not m:
                    if k == 0 and groups > 0:
                        break
                    what = repr(d[i:i + 12]) if i < n else "the end"
                    return f"a number expected for {cmd.upper()} at character {i}, found {what}"
                i = skip(m.end())
            else:
                groups += 1
                if i >= n or d[i].isalpha():
                    break
                continue
            break
    return None


def _prescan(root):
    """Mark the shapes of the XML tree (their number, their layer) and list
    what will not be offset: {kind: [names]} for text, images and the like,
    hidden subtrees (display:none), zero-size shapes; and the number of SVG
    font glyphs.  Shapes inside <defs>, <symbol>, <clipPath>, <mask>,
    <marker> and <pattern> are drawn only where used (svgelements resolves
    <use>)."""
    skipped, glyphs = {}, 0
    layer_names = []

    def name_of(el, tag, k):
        i = el.get("id")
        return f"{tag} #{k}" + (f" (id {i!r})" if i else "")

    counter = [0]

    def walk(el, layer, hidden, in_defs):
        nonlocal glyphs
        tag = _local(el.tag)
        if tag == "glyph":
            glyphs += 1
        hidden = hidden or _hidden(el)
        in_defs = in_defs or tag in ("defs", "symbol", "clipPath", "mask", "marker", "pattern", "font")
        if tag in _SHAPES or tag in _NOT_GEOMETRY:
            k = counter[0]
            counter[0] += 1
            el.set(_KERF_NUM, str(k))
            if layer is not None:
                el.set(_KERF_LAYER, layer)
            if not in_defs:
                if hidden:
                    skipped.setdefault("hidden (display:none)", []).append(name_of(el, tag, k))
                elif tag in _NOT_GEOMETRY:
                    skipped.setdefault(_NOT_GEOMETRY[tag], []).append(name_of(el, tag, k))
                elif _zero_size(el, tag):
                    skipped.setdefault("zero-size shape", []).append(name_of(el, tag, k))
                elif tag == "path":
                    bad = path_data_error(el.get("d") or "")
                    if bad:
                        raise SVGError(f"{name_of(el, tag, k)}: {bad}")
            if tag == "path":
                el.set(_KERF_D, el.get("d") or "")
                el.set("d", "")
        for ch in list(el):
            walk(ch, layer, hidden, in_defs)

    for ch in list(root):
        tag = _local(ch.tag)
        layer = None
        if tag == "g":
            label = None
            for key, v in ch.attrib.items():
                if key.endswith("}label") or key == "inkscape:label":
                    label = v
            layer = label or ch.get("id") or f"layer {len(layer_names) + 1}"
            layer_names.append(layer)
        walk(ch, layer, False, False)
    return skipped, glyphs, layer_names


def read_svg(source, layers=None):
    """The geometry of an SVG file (path or text) as a dict: curves (one
    kerf.Curve per subpath of every shape, in millimetres with y up), fills
    ((shape number, fill-rule) per curve), labels (the element of each
    curve), layers (the top-level group of each, None outside one), skipped
    ({kind: [element names]}: what is not offset).  layers: names of the
    top-level groups (Inkscape layers) to keep, None for all.  Raises
    SVGError naming the file and the element on anything that is not usable
    geometry."""
    se = _svg_module()
    import io as _io
    import xml.etree.ElementTree as ET

    text_given = isinstance(source, str) and source.lstrip().startswith("<")
    name = "<svg text>" if text_given else str(source)
    try:
        if text_given:
            root = ET.fromstring(source)
        else:
            root = ET.parse(str(source)).getroot()
    except ET.ParseError as e:
        raise SVGError(f"{name}: not well-formed XML ({e})") from None
    except LookupError as e:  # (an encoding Python does not know)
        raise SVGError(f"{name}: cannot be read: {e}") from None
    except OSError as e:
        raise SVGError(f"{name}: cannot read ({e.strerror or e})") from None
    if root.tag not in ("svg", "{http://www.w3.org/2000/svg}svg"):
        raise SVGError(f"{name}: the root element is <{root.tag}>, not <svg>"
                       + (" of the SVG namespace http://www.w3.org/2000/svg" if root.tag.endswith("}svg") else ""))
    fr = _root_frame(root, name)
    try:
        skipped, glyphs, layer_names = _prescan(root)
    except SVGError as e:
        raise SVGError(f"{name}: {e}") from None
    if layers is not None:
        unknown = [n for n in layers if n not in layer_names]
        if unknown:
            raise SVGError(f"{name}: no layer {unknown[0]!r} (the file's layers: "
                           f"{', '.join(map(repr, layer_names)) or 'none'})")
    try:
        # (transforms kept on the elements, not applied: a path's data comes
        # to kerf.svgpath with its element's transform)
        svg = se.SVG.parse(_io.StringIO(ET.tostring(root, encoding="unicode")), ppi=96.0, reify=False)
    except Exception as e:  # svgelements raises assorted errors on bad data
        raise SVGError(f"{name}: cannot be parsed ({e})") from None
    if not isinstance(svg, se.SVG):
        raise SVGError(f"{name}: cannot be parsed (no <svg> document in it)")
    curves, fill_of, labels, layer_of = [], [], [], []
    shapes = 0
    for el in svg.elements():
        if not isinstance(el, se.Shape):
            continue
        num = el.values.get(_KERF_NUM)
        layer = el.values.get(_KERF_LAYER)
        tag = type(el).__name__.lower()
        k = num if num is not None else "?"
        label = f"{tag} #{k}" + (f" (id {el.id!r})" if getattr(el, "id", None) else "")
        if layers is not None and layer not in layers:
            continue
        if all(str(el.values.get(key) or "none").strip().lower() == "none" for key in ("fill", "stroke")):
            skipped.setdefault("invisible (fill and stroke none)", []).append(label)
            continue
        rule = str(el.values.get("fill-rule") or "nonzero").strip().lower()
        if rule not in ("nonzero", "evenodd"):
            rule = "nonzero"  # (an unknown value: the initial one, as SVG renderers do)
        shape = shapes
        shapes += 1
        where = f"{name}: {label}"
        ring = _ellipse_segments(fr, el, where) if isinstance(el, (se.Circle, se.Ellipse)) else None
        try:
            segments = [] if ring is not None else _shape_segments(se, fr, el, where)
        except SVGError:
            raise
        except Exception as e:  # svgelements raises assorted errors on bad data
            raise SVGError(f"{where}: cannot be parsed ({e})") from None
        cur, closed, drawn = [], False, False

        def flush():
            nonlocal cur, drawn
            if drawn and not cur:
                skipped.setdefault("zero-size subpath", []).append(label)
            drawn = False
            if cur:
                chain_closed = closed or float(np.linalg.norm(cur[-1].points[-1] - cur[0].points[0])) <= 1e-9 * (
                    1.0 + float(np.abs(cur[0].points[0]).max()))
                if chain_closed:
                    last = cur[-1]
                    cur[-1] = Bezier([*last.points[:-1], cur[0].points[0]], last.weights)
                curves.append(Curve(cur, closed=chain_closed))
                fill_of.append((shape, rule))
                labels.append(label)
                layer_of.append(layer)
            cur = []

        if ring is not None:
            cur, closed, drawn = ring, True, True
        for s in segments:
            kind = s[0]
            if kind == "M":
                flush()
                closed = False
                continue
            if kind == "Z":
                if cur:
                    gap = float(np.linalg.norm(cur[-1].points[-1] - cur[0].points[0]))
                    size = 1.0 + float(np.abs(cur[0].points[0]).max())
                    if gap > 1e-9 * size:  # Z draws the closing line; below that it only snaps
                        cur.append(Bezier([cur[-1].points[-1], cur[0].points[0]]))
                closed = True
                flush()
                closed = False
                continue
            drawn = True
            if kind == "L":
                p, q = s[1], s[2]
                if p[0] != q[0] or p[1] != q[1]:
                    # (the points passed _Frame.pt's checks: a line of them
                    # needs no second validation, which took a tenth of
                    # reading a path of 200 000 lines)
                    cur.append(Bezier._from_kernel(np.array((p, q)), None))
            elif kind in "QC":
                cur.append(Bezier(list(s[1:])))
            elif kind == "A":
                cur.extend(s[1])
            if cur:
                # consecutive segments share their end points exactly
                prev = cur[-2] if len(cur) > 1 else None
                if prev is not None and _differ(prev.points[-1], cur[-1].points[0]):
                    last = cur[-1]
                    cur[-1] = Bezier([prev.points[-1], *last.points[1:]], last.weights)
        flush()
    if not curves:
        if glyphs:
            raise SVGError(f"{name}: an SVG font ({glyphs} glyphs in <font>): kerf offsets drawn shapes, "
                           "not font glyphs (convert the text to paths first)")
        raise SVGError(f"{name}: no drawable geometry (no path or shape with a segment)")
    return {"curves": curves, "fills": fill_of, "labels": labels, "layers": layer_of, "skipped": skipped,
            "layer_names": layer_names}


def load_svg(source, fills=False):
    """Curves of an SVG file (path or text): one kerf.Curve per subpath of
    every shape, in millimetres with y up.  With fills=True, (curves, fills):
    per curve (path, rule) -- the number of the shape it comes from and that
    shape's fill-rule ("nonzero", SVG's default, or "evenodd"), for
    kerf.fill_region and offset_region's fill and paths.  Raises SVGError
    naming the file and the element on anything that is not usable
    geometry (read_svg: the labels, layers and skipped elements too)."""
    got = read_svg(source)
    return (got["curves"], got["fills"]) if fills else got["curves"]
