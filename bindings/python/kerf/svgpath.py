"""SVG path data (SVG 1.1, 8.3) to segments, for kerf.svg's reader.

svgelements parses path data into an object per point and per segment; on a
path of 200 000 segments that was 12 s of a 23 s job.  This reads the data
kerf.svg's grammar check (path_data_error) has accepted, straight into
tuples of floats in the path's own coordinates:

    ("M", p)                       a moveto (p: (x, y))
    ("Z",)                         a closepath (the pen returns to the subpath's start)
    ("L", p0, p1)                  a line
    ("Q", p0, c, p1)               a quadratic
    ("C", p0, c1, c2, p1)          a cubic
    ("A", p0, p1, centre, u, v, t0, sweep)
                                   an elliptical arc E(t) = centre + u cos t + v sin t,
                                   t from t0 over sweep (radians), from p0 to p1

S and T reflect the previous control point (or use the current point);
H and V are lines; an arc with a zero radius is a line, and radii too small
to reach the end point are scaled up (F.6.6).  Arcs are converted from the
end-point form to the centre form by F.6.5.
"""

import math
import re

_TOKEN = re.compile(r"\s*,?\s*([MmLlHhVvCcSsQqTtAaZz])|\s*,?\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)")
_FLAG = re.compile(r"\s*,?\s*([01])")
_ARGS = {"m": 2, "l": 2, "h": 1, "v": 1, "c": 6, "s": 4, "q": 4, "t": 2, "a": 7, "z": 0}


def _groups(d):
    """(command letter, arguments) for every group of arguments, in order;
    an implicit repetition repeats the letter (after a moveto: a lineto)."""
    i, cmd = 0, None
    while True:
        m = _TOKEN.match(d, i)
        if not m:
            return
        if m.group(1):
            cmd, i = m.group(1), m.end()
            if cmd in "Zz":
                yield cmd, ()
                continue
        elif cmd is None or cmd in "Zz":
            return  # (refused by path_data_error before)
        args = []
        for k in range(_ARGS[cmd.lower()]):
            if cmd in "Aa" and k in (3, 4):
                f = _FLAG.match(d, i)
                args.append(float(f.group(1)))
                i = f.end()
                continue
            t = _TOKEN.match(d, i)
            args.append(float(t.group(2)))
            i = t.end()
        yield cmd, args
        if cmd == "M":
            cmd = "L"
        elif cmd == "m":
            cmd = "l"


def _arc(p0, rx, ry, phi_deg, large, sweep_flag, p1):
    """The centre form of an SVG arc (F.6.5, F.6.6), or None for a line."""
    if p0 == p1:
        return "skip"
    rx, ry = abs(rx), abs(ry)
    if rx == 0 or ry == 0:
        return None
    phi = math.radians(phi_deg % 360.0)
    cp, sp = math.cos(phi), math.sin(phi)
    dx, dy = (p0[0] - p1[0]) / 2, (p0[1] - p1[1]) / 2
    x1, y1 = cp * dx + sp * dy, -sp * dx + cp * dy
    lam = (x1 / rx) ** 2 + (y1 / ry) ** 2
    if lam > 1:
        s = math.sqrt(lam)
        rx, ry = rx * s, ry * s
    num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1
    den = rx * rx * y1 * y1 + ry * ry * x1 * x1
    k = math.sqrt(max(0.0, num / den)) if den > 0 else 0.0
    if large == sweep_flag:
        k = -k
    cx1, cy1 = k * rx * y1 / ry, -k * ry * x1 / rx
    cx = cp * cx1 - sp * cy1 + (p0[0] + p1[0]) / 2
    cy = sp * cx1 + cp * cy1 + (p0[1] + p1[1]) / 2
    t0 = math.atan2((y1 - cy1) / ry, (x1 - cx1) / rx)
    t1 = math.atan2((-y1 - cy1) / ry, (-x1 - cx1) / rx)
    dt = t1 - t0
    if sweep_flag and dt < 0:
        dt += 2 * math.pi
    elif not sweep_flag and dt > 0:
        dt -= 2 * math.pi
    u = (rx * cp, rx * sp)
    v = (-ry * sp, ry * cp)
    return (cx, cy), u, v, t0, dt


def segments(d):
    """The segments of path data d (module doc), in its coordinates."""
    out = []
    cur = start = (0.0, 0.0)
    last_c = last_q = None  # the previous cubic's / quadratic's second control point
    for cmd, a in _groups(d):
        rel = cmd.islower()
        c = cmd.lower()
        ox, oy = cur if rel else (0.0, 0.0)
        prev_c, prev_q, last_c, last_q = last_c, last_q, None, None
        if c == "z":
            out.append(("Z",))
            cur = start
            continue
        if c == "m":
            cur = start = (ox + a[0], oy + a[1])
            out.append(("M", cur))
            continue
        if c in "lhv":
            p = (ox + a[0], oy + a[1]) if c == "l" else (ox + a[0], cur[1]) if c == "h" else (cur[0], oy + a[0])
            out.append(("L", cur, p))
            cur = p
            continue
        if c in "cs":
            if c == "c":
                c1, c2, p = (ox + a[0], oy + a[1]), (ox + a[2], oy + a[3]), (ox + a[4], oy + a[5])
            else:
                c1 = (2 * cur[0] - prev_c[0], 2 * cur[1] - prev_c[1]) if prev_c else cur
                c2, p = (ox + a[0], oy + a[1]), (ox + a[2], oy + a[3])
            out.append(("C", cur, c1, c2, p))
            cur, last_c = p, c2
            continue
        if c in "qt":
            if c == "q":
                q1, p = (ox + a[0], oy + a[1]), (ox + a[2], oy + a[3])
            else:
                q1 = (2 * cur[0] - prev_q[0], 2 * cur[1] - prev_q[1]) if prev_q else cur
                p = (ox + a[0], oy + a[1])
            out.append(("Q", cur, q1, p))
            cur, last_q = p, q1
            continue
        # c == "a"
        p = (ox + a[5], oy + a[6])
        form = _arc(cur, a[0], a[1], a[2], a[3] != 0, a[4] != 0, p)
        if form is None:
            out.append(("L", cur, p))
        elif form != "skip":
            centre, u, v, t0, dt = form
            out.append(("A", cur, p, centre, u, v, t0, dt))
        cur = p
    return out
