"""Drawings: the chains of an SVG, DXF or JSON file as a CAM tool reads
them, and their offset as one set.

``read_drawing(path, close_tol=None, layers=None)`` reads a file into a
``Drawing``: its chains, a label per chain naming the file's element (SVG
id or element number, DXF handle and layer), the elements it does not
offset (counted by kind), and the chains' dangling ends.  Open chains whose
ends lie within ``close_tol`` of each other are joined end to end, and a
chain whose two ends lie within it is closed (a line bridges a gap wider
than the drawing's rounding); the default is CLOSE_TOL_REL of the drawing's
size.

``offset_drawing(chains, d, ...)`` offsets them the way the ``kerf`` command
does: the closed chains bound the region (by nesting, or by fill rules), and
for d > 0 the open chains become their outlines at distance d with round
caps; for d < 0 they are left out (a line has no inside).  The region's
offset and the outlines are one set, their union.  ``open="one-sided"``
offsets open chains on the side of d instead, ``open="skip"`` leaves them
out.  Closed input that gives open output raises IncompleteOffsetError,
naming the chain and where the gap is (``allow_partial=True``: a warning
and what there is).
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from ._errors import KerfError, KerfWarning
from .chaining import Grid, chain_pieces
from .curves import Bezier, Curve
from .regions import _as_chain, fill_region, offset_region

__all__ = ["Drawing", "read_drawing", "offset_drawing", "close_gaps", "dangling_ends", "IncompleteOffsetError",
           "DrawingWarning", "OPEN_MODES", "CLOSE_TOL_REL"]

OPEN_MODES = ("outline", "one-sided", "skip")
# The default gap closed and joined, as a fraction of the drawing's size:
# above the rounding of coordinates written with 6-7 significant digits
# (the common SVG and DXF output), far below any gap drawn on purpose.
CLOSE_TOL_REL = 1e-6
# Closed chains whose control points all agree within this fraction of the
# drawing's size are one chain drawn twice (a part exported twice with its
# transform rounded apart in the 7th digit: 1.6e-6 of the size apart, which
# made two crossing squares): 1 um on a 100 mm drawing, far below any shape
# drawn on purpose.
DUPLICATE_REL = 1e-5


class IncompleteOffsetError(KerfError):
    """Closed input gave an offset with open chains (a piece could not be
    closed); the message names the chain and where the gap is."""


class DrawingWarning(KerfWarning):
    """Something in a drawing was not offset: skipped elements, a file
    read in recovery mode, an incomplete offset written on request."""


class Drawing:
    """A file's chains (kerf.Curve), a label per chain, the elements left
    out ({kind: [names]}), and the layer of each chain (None when the
    format has none)."""

    def __init__(self, chains, labels, skipped=None, layers=None, name=""):
        self.chains = list(chains)
        self.labels = list(labels)
        self.skipped = dict(skipped or {})
        self.layers = list(layers) if layers is not None else [None] * len(self.chains)
        self.name = name
        self.notes = []  # warnings of the reader (recover mode, merged duplicates)
        self.layer_counts = None  # {layer: entities} where the format counts them
        self.fills = None  # SVG: (shape, fill-rule) per chain

    def keep(self, indices):
        """Keep only the chains at these indices (with their labels, layers
        and fills), in place."""
        self.chains = [self.chains[i] for i in indices]
        self.labels = [self.labels[i] for i in indices]
        self.layers = [self.layers[i] for i in indices]
        if self.fills is not None:
            self.fills = [self.fills[i] for i in indices]

    def size(self):
        """The diagonal of the chains' box (1 for an empty drawing), kept
        until the chains change (it is asked for at every step)."""
        key = tuple(map(id, self.chains))
        if getattr(self, "_size", None) is not None and self._size[0] == key:
            return self._size[1]
        if not self.chains:
            return 1.0
        lo = np.min([c.bbox()[0] for c in self.chains], axis=0)
        hi = np.max([c.bbox()[1] for c in self.chains], axis=0)
        self._size = (key, float(np.hypot(*(hi - lo))) or 1.0)
        return self._size[1]

    def skipped_message(self):
        """One line that counts what was left out, by kind, with some names;
        "" when nothing was."""
        if not self.skipped:
            return ""
        parts = []
        for kind, names in sorted(self.skipped.items()):
            shown = [n for n in names if n][:4]
            more = f": {', '.join(shown)}" + (", ..." if len(names) > len(shown) else "") if shown else ""
            parts.append(f"{len(names)} {kind}{more}")
        total = sum(len(v) for v in self.skipped.values())
        return f"{self.name}: {total} element{'s' if total != 1 else ''} not offset ({'; '.join(parts)})"


def _read_as(src, name, ext, layers):
    """The Drawing of the file src in format ext, named name in messages."""
    from . import io as kio

    if ext == ".svg":
        from .svg import read_svg

        got = read_svg(src, layers=layers)
        dr = Drawing(got["curves"], got["labels"], got["skipped"], got["layers"], name)
        dr.fills = got["fills"]
    elif ext == ".dxf":
        from .dxf import read_dxf

        got = read_dxf(src, layers=layers)
        dr = Drawing(got["curves"], got["labels"], got["skipped"], got["layers"], name)
        dr.notes = got["notes"]
        dr.layer_counts = got["layer_counts"]
    elif ext == ".json":
        items = kio.load(src)
        if any(hasattr(c, "patches") for c in items):
            raise kio.FormatError(f"{name}: a surface, not curves (kerf surface-offset offsets surfaces)")
        chains = [_as_chain(c) for c in items]
        dr = Drawing(chains, [f"loop {i}" for i in range(len(chains))], name=name)
    else:
        raise kio.FormatError(f"{name}: unknown input format {ext or '(no extension)'!r} "
                              f"(kerf reads {', '.join(kio.READ_FORMATS)})")
    return dr


def read_drawing(path, close_tol=None, layers=None, format=None):
    """The Drawing of a JSON, SVG or DXF file (module doc).  path: a path,
    "-" (standard input) or a file object; format: "json", "svg" or "dxf"
    (default: the extension, else the content).  layers: names to keep (SVG
    layers and DXF layers), None for all."""
    from . import io as kio
    from .sources import readable

    with readable(path, format) as (src, name, ext):
        dr = _read_as(src, name, ext, layers)
    dr.format = ext
    dr.notes = [n.replace(src, name) for n in dr.notes]  # (a stream's temporary copy is no name to print)
    tol = CLOSE_TOL_REL * dr.size() if close_tol is None else float(close_tol)
    if not (tol >= 0) or not math.isfinite(tol):
        raise kio.FormatError(f"close_tol must be a finite length >= 0, got {close_tol!r}")
    close_gaps(dr, tol)
    size = dr.size()  # (joining and closing move no box by more than tol)
    _drop_dots(dr, max(tol, 1e-9 * size))
    _open_flat(dr, 1e-9 * size)
    _drop_copies(dr, max(tol, DUPLICATE_REL * size))
    return dr


def _reversals(P, eps):
    """Indices of the vertices of the closed polygon P (k, 2) where it runs
    straight back along itself: the legs in and out collinear within eps
    and opposed."""
    a, b = P - np.roll(P, 1, axis=0), np.roll(P, -1, axis=0) - P
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    size = np.maximum(np.hypot(*a.T), np.hypot(*b.T))
    return np.nonzero((np.abs(cross) <= eps * size) & ((a * b).sum(axis=1) < 0))[0]


def _folds_whole(P, eps):
    """Whether the closed polygon P folds away whole: removing, one at a
    time, the vertices where it runs straight back leaves two points."""
    P = [tuple(p) for p in P]
    changed = True
    while changed and len(P) > 2:
        changed = False
        rev = _reversals(np.asarray(P), eps)
        if len(rev):
            del P[int(rev[0])]
            P = [p for k, p in enumerate(P) if math.dist(p, P[k - 1]) > eps]
            changed = True
    return len(P) <= 2


def _open_flat(dr, eps):
    """A closed polyline that runs back along itself whole (a line drawn
    there and back: zero area) is a line, not a region: it becomes the open
    chains between its turning points, each stretch once (in place, with a
    note)."""
    for i, c in enumerate(list(dr.chains)):
        if not c.closed or any(sg.degree != 1 for sg in c.segments):
            continue
        P = np.array([sg.points[0][:2] for sg in c.segments], dtype=float)
        if len(P) < 2 or not _folds_whole(P, eps):
            continue
        cut = sorted(set(_reversals(P, eps).tolist())) or [0]
        k0 = cut[0]
        Q = np.vstack([P[k0:], P[:k0], P[k0:k0 + 1]])  # from a turning point round to it
        marks = [k - k0 for k in cut] + [len(P)]
        runs, seen = [], set()
        for a, b in zip(marks, marks[1:]):
            run = Q[a:b + 1]
            key = min(tuple(np.round(run / eps).astype(np.int64).ravel()),
                      tuple(np.round(run[::-1] / eps).astype(np.int64).ravel()))
            if len(run) >= 2 and key not in seen:
                seen.add(key)
                runs.append(run)
        dr.chains[i] = Curve([Bezier(runs[0][k:k + 2]) for k in range(len(runs[0]) - 1)])
        extra = [Curve([Bezier(run[k:k + 2]) for k in range(len(run) - 1)]) for run in runs[1:]]
        dr.notes.append(f"{dr.name}: {dr.labels[i]} is closed but runs back along itself (no area): "
                        "offset as a line")
        for e in extra:
            dr.chains.append(e)
            dr.labels.append(dr.labels[i])
            dr.layers.append(dr.layers[i])
            if dr.fills is not None:
                dr.fills.append(dr.fills[i])


def _same_chain(a, b, eps):
    """Whether closed chains a and b have the same segments within eps (each
    control point), from any start and in either direction."""
    if len(a) != len(b):
        return False
    pb = [np.asarray(sg.points)[:, :2] for sg in b.segments]
    used = [False] * len(pb)
    for sg in a.segments:
        pa = np.asarray(sg.points)[:, :2]
        for k, q in enumerate(pb):
            if not used[k] and len(q) == len(pa) and (np.abs(q - pa).max() <= eps or np.abs(q[::-1] - pa).max() <= eps):
                used[k] = True
                break
        else:
            return False
    return True


def _drop_copies(dr, eps):
    """Closed chains drawn twice (the same segments, from any start and in
    either direction, each control point within eps: a part exported twice
    with its transform rounded apart) are kept once, with a note: a copy
    would nest in its original and make it a hole, or cross it."""
    closed = [i for i, c in enumerate(dr.chains) if c.closed]
    boxes = {i: np.concatenate(dr.chains[i].bbox()).tolist() for i in closed}
    # a copy's box lies within eps of its original's: hashed by the lower
    # corner on a grid of cells of 2 eps, a copy is in the original's cell
    # or a neighbour (a sweep over x compared every pair of a column)
    cell = max(2.0 * eps, 1e-9 * dr.size())  # (any cell of at least 2 eps will do)
    grid, gone = {}, set()
    for i in closed:
        b = boxes[i]
        cx, cy = math.floor(b[0] / cell), math.floor(b[1] / cell)
        for j in (j for x in (cx - 1, cx, cx + 1) for y in (cy - 1, cy, cy + 1) for j in grid.get((x, y), ())):
            if max(abs(p - q) for p, q in zip(boxes[j], b)) <= eps and _same_chain(dr.chains[j], dr.chains[i], eps):
                gone.add(i)
                dr.notes.append(f"{dr.name}: {dr.labels[i]} repeats {dr.labels[j]} (within {eps:.3g}): offset once")
                break
        else:
            grid.setdefault((cx, cy), []).append(i)
    if gone:
        dr.keep([i for i in range(len(dr.chains)) if i not in gone])


def _spread(sg):
    """The larger side of a segment's control box (plain floats, as _reach)."""
    p = sg.points.tolist()
    xs, ys = [q[0] for q in p], [q[1] for q in p]
    return max(max(xs) - min(xs), max(ys) - min(ys))


def _drop_dots(dr, eps):
    """Segments whose control points all lie within eps of each other are
    dropped (their neighbours meet where they were), and chains that lie
    within eps whole are listed as zero-size and left out (in place)."""
    keep = []
    for i, c in enumerate(dr.chains):
        segs = [sg for sg in c.segments if _spread(sg) > eps]
        if not segs:
            dr.skipped.setdefault("zero-size chain", []).append(dr.labels[i])
            continue
        if len(segs) < len(c.segments):
            for k in range(1, len(segs)):
                if not np.array_equal(segs[k - 1].points[-1], segs[k].points[0]):
                    s = segs[k]
                    segs[k] = Bezier([segs[k - 1].points[-1], *s.points[1:]], s.weights)
            if c.closed:
                s = segs[-1]
                segs[-1] = Bezier([*s.points[:-1], segs[0].points[0]], s.weights)
            dr.chains[i] = Curve(segs, closed=c.closed)
        keep.append(i)
    if len(keep) < len(dr.chains):
        dr.keep(keep)


# ---- gaps ----------------------------------------------------------------------


def _ends(chains):
    """(k, 2) end points of the open chains and, per row, (chain, which end)."""
    pts, who = [], []
    for i, c in enumerate(chains):  # (open chains only)
        if not c.closed:
            pts += [c.segments[0].points[0][:2], c.segments[-1].points[-1][:2]]
            who += [(i, 0), (i, 1)]
    return np.array(pts, dtype=np.float64).reshape(-1, 2), who


def close_gaps(dr, tol):
    """Join the drawing's open chains end to end where their ends lie within
    tol, and close those whose ends meet within tol (in place): each end
    joins its nearest partner, nearest pairs first (kerf.chaining)."""
    opened = [i for i, c in enumerate(dr.chains) if not c.closed]
    if tol <= 0 or not opened:
        return
    got = chain_pieces([list(dr.chains[i].segments) for i in opened], tol, 1e-9 * dr.size())
    if len(got) == len(opened) and not any(closed for _, closed, _ in got):
        return
    keep = [i for i, c in enumerate(dr.chains) if c.closed]
    chains = [dr.chains[i] for i in keep]
    labels = [dr.labels[i] for i in keep]
    layers = [dr.layers[i] for i in keep]
    for segs, closed, members in got:
        names = [dr.labels[opened[m]] for m in members]
        chains.append(Curve(segs, closed=closed))
        labels.append(" + ".join(names[:3]) + (" + ..." if len(names) > 3 else ""))
        layers.append(dr.layers[opened[members[0]]])
    if dr.fills is not None:
        # closed chains keep their path and rule; joined ones are paths of their own
        kept = [dr.fills[i] for i in keep]
        top = max((p for p, _ in dr.fills), default=-1)
        dr.fills = kept + [(top + 1 + k, "nonzero") for k in range(len(chains) - len(kept))]
    dr.chains, dr.labels, dr.layers = chains, labels, layers


def dangling_ends(chains):
    """Every end of an open chain: [(chain, which end, point, gap to the
    nearest other end or None, that end's chain)], nearest ends found
    through a grid of the ends (no all-pairs loop)."""
    pts, who = _ends(chains)
    n = len(pts)
    if n == 0:
        return []
    span = float(np.max(pts.max(axis=0) - pts.min(axis=0))) or 1.0
    h = span / max(1.0, math.sqrt(n))
    grid = Grid(pts, h)
    out = []
    for k, p in enumerate(pts):
        best, bj = None, None
        ring = 1
        while ring <= 2 + int(span / h):
            kx, ky = grid._key(p)
            for dx in range(-ring, ring + 1):
                for dy in range(-ring, ring + 1):
                    for j in grid.cells.get((kx + dx, ky + dy), ()):
                        if j != k:
                            g = float(np.hypot(*(pts[j] - p)))
                            if best is None or g < best:
                                best, bj = g, j
            if best is not None and best <= ring * h:
                break
            ring *= 2
        out.append((who[k][0], who[k][1], p, best, who[bj][0] if bj is not None else None))
    return out


# ---- the offset ----------------------------------------------------------------


def _hull_box(c):
    """The box of a chain's control points (it holds the chain: positive
    weights): one numpy call per chain, where the tight box took a kernel
    call per segment (2 s of offsetting 20 000 circles)."""
    P = np.concatenate([s.points for s in c.segments])[:, :2]
    return np.concatenate([P.min(axis=0), P.max(axis=0)])


def _clusters(chains, reach):
    """Groups of chains (their indices) whose boxes, grown by reach, overlap
    (transitively): groups that cannot interact are offset separately.  The
    boxes are hashed into a grid of cells the size of the median box, and a
    cell keeps one box per group it holds (the union of that group's boxes
    there), so a new box is tested against the groups of its cells, not
    against every box in them (8 744 crossing lines of a plotter drawing:
    7 million tests, 4 s).  The union boxes can join groups whose own boxes
    do not overlap: fewer, larger groups, never a wrong offset."""
    n = len(chains)
    boxes = np.array([_hull_box(c) for c in chains]).reshape(n, 4)
    boxes += np.array([-reach, -reach, reach, reach])
    parent = list(range(n))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    if n:
        h = max(float(np.median(np.maximum(boxes[:, 2] - boxes[:, 0], boxes[:, 3] - boxes[:, 1]))), 1e-300)
        cells = {}
        big = []  # boxes over 4 n cells: tested against every group's box at the end
        for i, b in enumerate(boxes.tolist()):
            x0, y0 = int(math.floor(b[0] / h)), int(math.floor(b[1] / h))
            x1, y1 = int(math.floor(b[2] / h)), int(math.floor(b[3] / h))
            if (x1 - x0 + 1) * (y1 - y0 + 1) > 4 * n:
                big.append(i)
                continue
            for x in range(x0, x1 + 1):
                for y in range(y0, y1 + 1):
                    cell = cells.setdefault((x, y), {})
                    for root, ub in list(cell.items()):
                        if ub[0] <= b[2] and b[0] <= ub[2] and ub[1] <= b[3] and b[1] <= ub[3]:
                            parent[find(i)] = find(root)
                    _cell_add(cell, find, i, b)
        for i in big:
            b = boxes[i]
            for j in range(n):
                bj = boxes[j]
                if j != i and bj[0] <= b[2] and b[0] <= bj[2] and bj[1] <= b[3] and b[1] <= bj[3]:
                    parent[find(i)] = find(j)
    groups = {}
    for i in range(n):
        groups.setdefault(find(i), []).append(i)
    return list(groups.values())


def _cell_add(cell, find, i, b):
    """Box b of chain i into a cell of _clusters: the cell's groups merged by
    their current roots, b grown into its group's box."""
    merged = {}
    for root, ub in cell.items():
        r = find(root)
        if r in merged:
            m = merged[r]
            merged[r] = [min(m[0], ub[0]), min(m[1], ub[1]), max(m[2], ub[2]), max(m[3], ub[3])]
        else:
            merged[r] = list(ub)
    r = find(i)
    m = merged.get(r)
    merged[r] = list(b) if m is None else [min(m[0], b[0]), min(m[1], b[1]), max(m[2], b[2]), max(m[3], b[3])]
    cell.clear()
    cell.update(merged)


# Before offsetting, segments shorter than half this fraction of tol are
# merged into their neighbours (merge_short) and runs of straight segments
# are simplified (Douglas-Peucker) within the other half; the kernel gets
# the rest of tol.  Fine polyline exports (a circle as 6 000 chords of 2 um)
# otherwise make every raw piece overlap every other (quadratic trimming),
# and a closing line of 0.02 tol next to a halftone dot's arc made the
# dot's shrunk offset (smaller than tol) vanish; 5 % of the tolerance is far
# below what a user sees and leaves 95 % to the offset.
SIMPLIFY_REL = 0.05


def _reach(sg):
    """How far a segment's control points reach from its first one (plain
    floats: numpy's calls on arrays this small cost 3 us each, 2 s on a
    path of 200 000 segments)."""
    p = sg.points.tolist()
    x, y = p[0][0], p[0][1]
    return max(math.hypot(q[0] - x, q[1] - y) for q in p[1:]) if len(p) > 1 else 0.0


def merge_short(chain, eps):
    """The chain without its segments whose control points all lie within
    eps of their first one: each is dropped and the next segment starts
    where the one before it ends (moving no point by more than eps).  A
    chain with nothing to drop is returned as it is."""
    segs = list(chain.segments)
    short = [_reach(sg) <= eps for sg in segs]
    if not any(short) or all(short):
        return chain
    kept, anchor = [], None  # anchor: where the last kept segment ends
    for sg, sh in zip(segs, short):
        # (a run of short segments goes only as far as stays within eps of
        # the anchor: a circle of 6 000 chords shorter than eps is kept)
        if sh and anchor is not None and math.dist(anchor, sg.points[-1][:2]) <= eps:
            continue
        kept.append(sg)
        anchor = sg.points[-1][:2]
    if len(kept) == len(segs):
        return chain
    n = len(kept)
    for k in range(n if chain.closed else n - 1):
        a, b = kept[k], kept[(k + 1) % n]
        if not np.array_equal(a.points[-1], b.points[0]):
            kept[(k + 1) % n] = Bezier([a.points[-1], *b.points[1:]], b.weights)
    return Curve(kept, closed=chain.closed)


# Douglas-Peucker ranges up to this many points are searched in plain
# Python (numpy's fixed cost per call outweighs its speed on fewer points).
_DP_SMALL = 48


def _dp_far(p, i, j, eps):
    """The index of the point of p[i + 1 .. j - 1] farthest from the segment
    p[i] p[j] when it is farther than eps, else None (as _dp's numpy
    branch, in plain floats)."""
    ax, ay = p[i]
    dx, dy = p[j][0] - ax, p[j][1] - ay
    L2 = dx * dx + dy * dy
    best, far = -1.0, None
    for k in range(i + 1, j):
        qx, qy = p[k][0] - ax, p[k][1] - ay
        t = min(1.0, max(0.0, (qx * dx + qy * dy) / L2)) if L2 > 0 else 0.0
        dist = math.hypot(qx - t * dx, qy - t * dy)
        if dist > best:
            best, far = dist, k
    return far if best > eps else None


def _dp(pts, eps):
    """Indices of the points Douglas-Peucker keeps within eps (the first and
    the last always): every dropped point lies within eps of the chord that
    replaces it, so the polylines are within eps of each other."""
    keep = np.zeros(len(pts), bool)
    keep[0] = keep[-1] = True
    stack = [(0, len(pts) - 1)]
    plain = pts.tolist()
    while stack:
        i, j = stack.pop()
        if j <= i + 1:
            continue
        if j - i <= _DP_SMALL:
            m = _dp_far(plain, i, j, eps)
            if m is not None:
                keep[m] = True
                stack += [(i, m), (m, j)]
            continue
        a, b = pts[i], pts[j]
        ab = b - a
        L2 = float(ab @ ab)
        q = pts[i + 1:j] - a
        if L2 > 0:
            t = np.clip(q @ ab / L2, 0.0, 1.0)
            dist = np.linalg.norm(q - t[:, None] * ab, axis=1)
        else:
            dist = np.linalg.norm(q, axis=1)
        k = int(np.argmax(dist))
        if dist[k] > eps:
            m = i + 1 + k
            keep[m] = True
            stack += [(i, m), (m, j)]
    return np.flatnonzero(keep)


def simplify_lines(chain, eps):
    """The chain with each run of consecutive straight (integral, degree 1)
    segments replaced by fewer lines within eps (Douglas-Peucker); curved
    segments are kept as they are.  A chain with nothing to drop is returned
    as it is."""
    segs = list(chain.segments)
    straight = [sg.degree == 1 and sg.weights is None for sg in segs]
    if sum(straight) < 3:
        return chain
    n = len(segs)
    start = 0
    if chain.closed and not all(straight):
        start = next(i for i in range(n) if not straight[i])  # runs never wrap past a curved segment
        segs = segs[start:] + segs[:start]
        straight = straight[start:] + straight[:start]
    out, i, changed = [], 0, False
    while i < n:
        if not straight[i]:
            out.append(segs[i])
            i += 1
            continue
        j = i
        while j < n and straight[j]:
            j += 1
        pts = np.array([sg.points[0][:2] for sg in segs[i:j]] + [segs[j - 1].points[-1][:2]])
        if chain.closed and i == 0 and j == n:
            far = int(np.argmax(np.linalg.norm(pts - pts[0], axis=1)))  # a closed polygon: split at its far point
            idx = np.concatenate([_dp(pts[:far + 1], eps), far + _dp(pts[far:], eps)[1:]])
        else:
            idx = _dp(pts, eps)
        changed = changed or len(idx) < len(pts)
        out += [Bezier([pts[a], pts[b]]) for a, b in zip(idx[:-1], idx[1:])]
        i = j
    return Curve(out, closed=chain.closed) if changed else chain


def in_file_terms(message, names):
    """A kernel warning about a group's loops, with the loops named as the
    file's chains (names: the group's labels)."""
    import re

    return re.sub(r"input loops (\d+) and (\d+)",
                  lambda m: f"input chains {names[int(m.group(1))]} and {names[int(m.group(2))]}", message)


def _incomplete(results, chains, labels):
    """The message for open output chains of closed input: the first gap's
    position and the input chain nearest to it."""
    gaps = [r for r in results if not r.closed]
    p = gaps[0].segments[0].points[0][:2]
    near = min(range(len(chains)), key=lambda i: chains[i].nearest(p)[2])
    return (f"the offset of {labels[near]} is incomplete: {len(gaps)} open piece{'s' if len(gaps) != 1 else ''} "
            f"left where the result should be closed, the first ending at ({p[0]:.6g}, {p[1]:.6g})")


def offset_drawing(curves, d, tol=1e-3, join="round", miter_limit=4.0, method="auto", open="outline",
                   cap="round", fillet=0.0, fill=None, paths=None, allow_partial=False, labels=None,
                   progress=None):
    """The trimmed offset of a drawing's chains, closed and open (module
    doc), as a list of Curves: the region of the closed chains (by nesting;
    with fill, by those rules as for offset_region) offset by d, joined for
    d > 0 by the outlines of the open chains with caps ``cap`` (open=
    "outline"), or with the open chains offset on the side of d
    ("one-sided"), or without them ("skip").  Groups of chains whose
    offsets cannot meet are offset separately; runs of straight segments are
    simplified within SIMPLIFY_REL tol first (merge_short, simplify_lines;
    the offset keeps the rest of tol: within tol of the exact offset of the
    input as given).  labels: a
    name per chain
    for messages.  Raises IncompleteOffsetError when closed input or an
    outline gives open output (allow_partial: a DrawingWarning instead)."""
    from ._errors import InvalidArgumentError

    if open not in OPEN_MODES:
        raise InvalidArgumentError(f"open must be one of {OPEN_MODES}, got {open!r}", -2, 7, -1)
    chains = [_as_chain(c) for c in (curves if isinstance(curves, (list, tuple)) else [curves])]
    labels = list(labels) if labels is not None else [f"chain {i}" for i in range(len(chains))]
    keep = [i for i, c in enumerate(chains) if c.closed or (open == "one-sided" or (open == "outline" and d > 0))]
    if fill is not None:
        keep_closed = [i for i in keep if chains[i].closed]
        rules = [fill] * len(chains) if isinstance(fill, str) else list(fill)
        pth = [0] * len(chains) if paths is None else list(paths)
        loops = fill_region([chains[i] for i in keep_closed], [rules[i] for i in keep_closed],
                            [pth[i] for i in keep_closed]) if keep_closed else []
        opened = [i for i in keep if not chains[i].closed]
        work = loops + [chains[i] for i in opened]
        names = [f"the filled set's boundary {k}" for k in range(len(loops))] + [labels[i] for i in opened]
    else:
        work = [chains[i] for i in keep]
        names = [labels[i] for i in keep]
    if not work or d == 0:
        return [c for c in work] if d == 0 else []
    work = [simplify_lines(merge_short(c, 0.5 * SIMPLIFY_REL * tol), 0.5 * SIMPLIFY_REL * tol) for c in work]
    tol = (1.0 - SIMPLIFY_REL) * tol
    results = []
    groups = _clusters(work, 2.0 * abs(d) + tol)
    for g in (progress(groups) if progress else groups):
        sub = [work[i] for i in g]
        with warnings.catch_warnings(record=True) as said:
            warnings.simplefilter("always", KerfWarning)
            got = offset_region(sub, d, tol=tol, join=join, miter_limit=miter_limit, method=method,
                                outline=(open == "outline"), cap=cap, fillet=fillet)
        for w in said:  # the group's loops named as the file's chains
            warnings.warn_explicit(in_file_terms(str(w.message), [names[i] for i in g]), w.category,
                                   w.filename, w.lineno)
        expect_closed = all(c.closed for c in sub) or open == "outline"
        if expect_closed and any(not r.closed for r in got):
            msg = _incomplete(got, sub, [names[i] for i in g])
            if not allow_partial:
                raise IncompleteOffsetError(msg)
            warnings.warn(msg, DrawingWarning, stacklevel=2)
        results += got
    return results
