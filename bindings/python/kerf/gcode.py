"""G-code for 2.5-D milling and plotters from kerf toolpaths.

The tool centre follows the trimmed offset.  Straight segments become G1,
circular arcs G2/G3 exactly (kerf's offsets of arcs are arcs), every other
segment a biarc fit within the tolerance (kerf.arcs.fit_arcs, deviation
measured in both directions), so the file stays small where a polyline would
need thousands of G1 moves.

Conventions (a comment header in every file repeats them): millimetres (G21),
absolute coordinates (G90), the XY plane (G17), arcs with incremental centre
offsets I, J (G91.1 is the default of grbl and LinuxCNC).  Spindle clockwise
(M3): climb milling keeps the material on the right of the direction of
travel, conventional on the left.  A kerf region's loops have the region on
their left; the region is the material when the offset grows it (d > 0: a
part cut out around its outline) and the pocket when it shrinks it (d < 0),
so loops are reversed where the requested direction needs it.

    passes    several offsets of the same region, e.g. ``pocket_passes`` (inward
              rings from the wall at the tool radius to the middle, cut from the
              middle out so the last pass finishes the wall)
    depth     total cut depth, in ``step_down`` increments (one pass per level)
    lead      radius of tangent quarter-arc lead-in and lead-out moves on the
              side away from the material (0: none)
"""

from __future__ import annotations

import math
import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import arcs as _arcs
from .curves import Curve
from .regions import offset_region

__all__ = ["GcodeOptions", "toolpath", "write_gcode", "pocket_passes", "polyline_moves"]


# Bounds of the machining options: no hobby or industrial machine feeds
# faster or spins faster, and a toolpath of more levels is a typo.
MAX_FEED = 1e6
MAX_SPINDLE = 1e6
MAX_LEVELS = 10000


def comment(text):
    """Text as a G-code comment's content: parentheses and ';' (which would
    end or start a comment, so that the rest became words: a file named
    'x) G0 Z-50 (.json'), line breaks and other control or non-ASCII
    characters become '_'."""
    return "".join(c if 32 <= ord(c) < 127 and c not in "();" else "_" for c in str(text))


class GcodeOptions:
    """Machining parameters (mm, mm/min)."""

    def __init__(self, feed: float = 600.0, plunge_feed: float = 200.0, safe_z: float = 5.0, depth: float = 1.0,
                 step_down: Optional[float] = None, direction: str = "climb", lead: float = 0.0,
                 spindle: Optional[float] = None, plotter: bool = False) -> None:
        if direction not in ("climb", "conventional"):
            raise ValueError(f"direction must be 'climb' or 'conventional', got {direction!r}")
        for key, v in (("feed", feed), ("plunge_feed", plunge_feed)):
            if not (v > 0) or not math.isfinite(v):
                raise ValueError(f"{key} must be a positive number, got {v!r}")
        for key, v in (("feed", feed), ("plunge_feed", plunge_feed)):
            if v > MAX_FEED:
                raise ValueError(f"{key} {v:g} mm/min is beyond {MAX_FEED:g}")
        if not (depth >= 0) or not math.isfinite(depth):
            raise ValueError(f"depth must be a finite number >= 0, got {depth!r}")
        # the part's top is Z = 0 and every cut lies at or below it: a safe
        # Z at or below 0 would rapid through the part
        if not math.isfinite(safe_z) or not (safe_z > 0):
            raise ValueError(f"safe_z must lie above the part's top (Z = 0) and the cut, got {safe_z!r}")
        if step_down is not None and (not (step_down > 0) or not math.isfinite(step_down)):
            raise ValueError(f"step_down must be a positive number, got {step_down!r}")
        if step_down and depth / step_down > MAX_LEVELS:
            raise ValueError(f"depth {depth:g} in steps of {step_down:g} is more than {MAX_LEVELS} levels")
        if spindle is not None and (not math.isfinite(spindle) or not (0 < spindle <= MAX_SPINDLE)):
            raise ValueError(f"spindle must be a speed in (0, {MAX_SPINDLE:g}] rpm, got {spindle!r}")
        if not (lead >= 0) or not math.isfinite(lead):
            raise ValueError(f"lead must be >= 0, got {lead!r}")
        self.feed = float(feed)
        self.plunge_feed = float(plunge_feed)
        self.safe_z = float(safe_z)
        self.depth = float(depth)
        self.step_down = float(step_down) if step_down else None
        self.direction = direction
        self.lead = float(lead)
        self.spindle = spindle
        self.plotter = bool(plotter)

    def levels(self):
        if self.plotter or self.depth == 0:
            return [0.0]
        step = self.step_down or self.depth
        n = max(1, int(math.ceil(self.depth / step - 1e-9)))
        return [-min(self.depth, (k + 1) * step) for k in range(n)]


def _f(v):
    s = f"{v:.6f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def pocket_passes(curves: Sequence[Curve], tool_radius: float, stepover: float, tol: float,
                  max_passes: int = 1000) -> List[Tuple[float, List[Curve]]]:
    """Inward offsets of a region (outer boundaries and islands) at the tool
    radius, then every stepover further in, until nothing is left: a list of
    (d, loops), innermost first (so the last pass finishes the wall)."""
    if not (tool_radius > 0) or not (0 < stepover <= 2 * tool_radius):
        raise ValueError("pocket_passes needs tool_radius > 0 and 0 < stepover <= 2 tool_radius")
    out = []
    d = -tool_radius
    for _ in range(max_passes):
        loops = offset_region(curves, d, tol=tol)
        if not loops:
            break
        out.append((d, loops))
        d -= stepover
    return out[::-1]


def _oriented(loops, d, direction):
    """Loops in cutting direction: material on the right for climb."""
    material_left = d > 0
    want_left = direction == "conventional"
    if material_left == want_left:
        return list(loops)
    return [c.reversed() for c in loops]


def _start_frame(prims, end=False):
    p = prims[-1] if end else prims[0]
    if isinstance(p, _arcs.Line):
        t = p.p1 - p.p0
        t = t / np.linalg.norm(t)
        return (p.p1 if end else p.p0), t
    q = p.p1 if end else p.p0
    r = q - p.c
    t = np.array([-r[1], r[0]]) if p.ccw else np.array([r[1], -r[0]])
    return q, t / np.linalg.norm(t)


def _lead(q, t, L, side, incoming):
    """A quarter arc of radius L tangent to the path at q on `side` (+1
    left, -1 right of travel): ending at q (incoming) or starting there."""
    nl = np.array([-t[1], t[0]])
    c = q + side * L * nl
    if incoming:
        s = c - L * t
        return _arcs.Arc(s, q, c, side > 0)
    e = c + L * t
    return _arcs.Arc(q, e, c, side > 0)


def _move(p, cur):
    if isinstance(p, _arcs.Line):
        return f"G1 X{_f(p.p1[0])} Y{_f(p.p1[1])}"
    ij = p.c - cur
    return f"{'G3' if p.ccw else 'G2'} X{_f(p.p1[0])} Y{_f(p.p1[1])} I{_f(ij[0])} J{_f(ij[1])}"


def toolpath(passes: Sequence[Tuple[Any, ...]], tol: float, options: Optional["GcodeOptions"] = None, source: str = "",
             version: Optional[str] = None, notes: Sequence[str] = ()) -> Tuple[str, Dict[str, Any]]:
    """G-code text for passes [(d, loops), ...] or [(d, loops, layer), ...]
    (loops: kerf Curves, the trimmed offsets at signed distance d; a layer's
    name starts its passes with a comment).  Returns (text, stats) with stats
    the counts of moves and the largest measured fit deviation.  The header
    names kerf's version (version=None) and the source, and says each of
    notes (the placement, kerf.placement) on a comment line of its own."""
    o = options or GcodeOptions()
    if version is None:
        from . import __version__ as version
    lines = [
        f"(kerf {comment(version)} -- offset toolpath{': ' + comment(source) if source else ''})",
        f"(units mm, absolute, XY plane, tolerance {_f(tol)} mm, arcs exact where circular, "
        "biarcs within tolerance elsewhere)",
        f"(direction {o.direction}, spindle clockwise, feed {_f(o.feed)} mm/min, plunge {_f(o.plunge_feed)}, "
        f"safe z {_f(o.safe_z)}, depth {_f(o.depth)}"
        + (f" in steps of {_f(o.step_down)}" if o.step_down else "") + ")",
    ] + [f"({comment(n)})" for n in notes] + [
        "G21 G90 G17",
    ]
    if o.spindle and not o.plotter:
        lines.append(f"M3 S{_f(o.spindle)}")
    lines.append(f"G0 Z{_f(o.safe_z)}")
    stats = {"G0": 0, "G1": 0, "G2": 0, "G3": 0, "deviation": 0.0, "loops": 0}
    layer = None
    for item in passes:
        d, loops = item[0], item[1]
        if len(item) > 2 and item[2] is not None and item[2] != layer:
            layer = item[2]
            lines.append(f"(layer {comment(str(layer))})")
        for c in _oriented(loops, d, o.direction):
            prims, dev = _arcs.fit_arcs(c, tol)
            if not prims:
                continue
            stats["deviation"] = max(stats["deviation"], dev)
            stats["loops"] += 1
            # leads go on the side away from the material: left for climb
            side = 1.0 if o.direction == "climb" else -1.0
            q0, t0 = _start_frame(prims)
            q1, t1 = _start_frame(prims, end=True)
            lead_in = _lead(q0, t0, o.lead, side, True) if o.lead > 0 else None
            lead_out = _lead(q1, t1, o.lead, side, False) if o.lead > 0 else None
            start = lead_in.p0 if lead_in is not None else q0
            lines.append(f"(pass d {_f(d)}: {len(prims)} moves)")
            for z in o.levels():
                lines.append(f"G0 X{_f(start[0])} Y{_f(start[1])}")
                stats["G0"] += 1
                if o.plotter:
                    lines.append("M3 (pen down)")
                else:
                    lines.append(f"G1 Z{_f(z)} F{_f(o.plunge_feed)}")
                cur = start.copy()
                first = True
                seq = ([lead_in] if lead_in is not None else []) + prims + ([lead_out] if lead_out is not None else [])
                for k, p in enumerate(seq):
                    text = _move(p, cur)
                    if first:
                        text += f" F{_f(o.feed)}"
                        first = False
                    if (lead_in is not None and k == 0) or (lead_out is not None and k == len(seq) - 1):
                        text += " (lead)"
                    lines.append(text)
                    stats[text[:2]] += 1
                    cur = p.p1.copy()
                if o.plotter:
                    lines.append("M5 (pen up)")
                else:
                    lines.append(f"G0 Z{_f(o.safe_z)}")
    if o.spindle and not o.plotter:
        lines.append("M5")
    lines.append("M2")
    return "\n".join(lines) + "\n", stats


def write_gcode(path: Union[str, "os.PathLike[str]"], passes: Sequence[Tuple[Any, ...]], tol: float,
                options: Optional["GcodeOptions"] = None, source: str = "", version: Optional[str] = None,
                notes: Sequence[str] = ()) -> Dict[str, Any]:
    """toolpath() written to path atomically; returns the stats."""
    from .sources import write_text_atomic

    text, stats = toolpath(passes, tol, options, source, version, notes)
    write_text_atomic(path, text, encoding="ascii")
    return stats


def polyline_moves(curve, tol):
    """G1 moves a polyline toolpath needs for the chain at the same
    tolerance: per segment, chords whose sagitta stays below tol
    (n = ceil(L sqrt(k_max / (8 tol))))."""
    from .interop import chords

    return sum(chords(s, tol) for s in curve.segments)

