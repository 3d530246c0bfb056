"""Chaining pieces end to end: the ends hashed into a grid, each end
linked to its nearest partner within a tolerance (nearest pairs first), the
links walked into chains (open, or closed where they come round).  Used by
the DXF reader (entities into chains) and the drawing reader (gaps).  No
all-pairs loop: O(n) expected for n ends spread over the drawing."""

from __future__ import annotations

import math

import numpy as np

from .curves import Bezier

__all__ = ["Grid", "chain_pieces", "reversed_segments"]


class Grid:
    """Points hashed into square cells of side h: the points near a point
    without comparing all pairs."""

    def __init__(self, pts, h):
        self.pts, self.h = pts, h
        self.cells = {}
        for k, p in enumerate(pts):
            self.cells.setdefault(self._key(p), []).append(k)

    def _key(self, p):
        return (int(math.floor(p[0] / self.h)), int(math.floor(p[1] / self.h)))

    def near(self, p, r):
        """Indices of the points within r (<= h) of p."""
        kx, ky = self._key(p)
        out = []
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for k in self.cells.get((kx + dx, ky + dy), ()):
                    if float(np.hypot(*(self.pts[k] - p))) <= r:
                        out.append(k)
        return out


def reversed_segments(segs):
    """The segments of a piece run backwards."""
    return [s.reversed() for s in segs[::-1]]


def _bridge(segs_a, segs_b, gap_snap):
    """segs_a followed by segs_b: their shared end snapped, or bridged by a
    line when the gap is wider than gap_snap."""
    a_end, b_start = segs_a[-1].points[-1], segs_b[0].points[0]
    if float(np.linalg.norm(a_end - b_start)) <= gap_snap:
        s = segs_b[0]
        return segs_a + [Bezier([a_end, *s.points[1:]], s.weights)] + segs_b[1:]
    return segs_a + [Bezier([a_end, b_start])] + segs_b


def _links(pts, tol, tiny=()):
    """end -> partner end: each end linked to at most one other end within
    tol, nearest pairs first (the ends hashed into a grid).  The two ends of
    a piece in tiny (no larger than tol) are never linked to each other: such
    a piece lies within a gap, not round a loop."""
    grid = Grid(pts, tol)
    pairs = []
    for k, p in enumerate(pts):
        for j in grid.near(p, tol):
            if j > k and not (j == k + 1 and k % 2 == 0 and k // 2 in tiny):
                pairs.append((float(np.hypot(*(pts[j] - p))), k, j))
    pairs.sort()
    link = {}
    for _, k, j in pairs:
        if k not in link and j not in link:
            link[k], link[j] = j, k
    return link


def _walks(n, link):
    """The chains (0 .. n-1, ends 2m and 2m + 1) in the order the links
    join them: [(seq, closed)], seq a list of (chain, reversed)."""
    seen, out = set(), []
    for m in range(n):
        if m in seen:
            continue
        start, cur, cycle = 2 * m, 2 * m, False
        while cur in link:  # back to a free end, or round a cycle
            p = link[cur]
            if p // 2 == m:
                cycle = True
                break
            cur = p ^ 1
        start = 2 * m if cycle else cur
        seq, e = [], start
        while True:
            seq.append((e // 2, e % 2 == 1))
            seen.add(e // 2)
            nxt = link.get(e ^ 1)
            if nxt is None or nxt // 2 == start // 2:
                break
            e = nxt
        out.append((seq, cycle))
    return out




def _extent(segs):
    pts = np.vstack([s.points[:, :2] for s in segs])
    return float(np.hypot(*(pts.max(axis=0) - pts.min(axis=0))))


def chain_pieces(pieces, tol, snap):
    """Chains from open pieces (lists of segments) whose ends meet within
    tol: [(segments, closed, members)], members the pieces' indices in
    order.  Ends within snap are snapped together, wider gaps bridged by a
    line; a chain whose ends meet is closed, unless all of it lies within
    tol (then it is a dot: left open)."""
    if not pieces:
        return []
    pts = np.array([[p[0].points[0][:2], p[-1].points[-1][:2]] for p in pieces], dtype=np.float64).reshape(-1, 2)
    tiny = {m for m, p in enumerate(pieces) if _extent(p) <= tol}
    link = _links(pts, tol, tiny) if tol > 0 else {}
    out = []
    for seq, cycle in _walks(len(pieces), link):
        segs = []
        for m, rev in seq:
            part = reversed_segments(pieces[m]) if rev else list(pieces[m])
            segs = _bridge(segs, part, snap) if segs else part
        cycle = cycle and _extent(segs) > tol
        if cycle:
            gap = float(np.linalg.norm(segs[-1].points[-1] - segs[0].points[0]))
            if gap > snap:
                segs = segs + [Bezier([segs[-1].points[-1], segs[0].points[0]])]
            else:
                last = segs[-1]
                segs[-1] = Bezier([*last.points[:-1], segs[0].points[0]], last.weights)
        out.append((segs, cycle, [m for m, _ in seq]))
    return out
