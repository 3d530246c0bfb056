"""An independent check of a drawing's trimmed offset (bench_corpus.py and
the tests use it).

The reference is built by another method than kerf's: the input chains are
flattened densely (chords within FLAT of each curve, by sampling), the
region they bound is formed from the faces of their noded linework (shapely),
and it is offset by shapely's buffer with round joins fine enough that the
chords of its arcs stay within FLAT of the circle.  Open chains (d > 0) are
buffered with round caps and joined to it: the union, as shapely's buffer of
a collection gives.  The region follows kerf's nesting rule: a closed loop is
a shape or a hole by the parity of the loops around it that it does not
cross (or crosses by no more than tol), and a point is in the region where
the shapes around it outnumber the holes (for loops that do not cross, that
is even-odd); a loop crossing itself bounds the points it winds about.
Where loops cross or share a stretch, the set they fill is read first and
the loops that do neither are nested anew among its boundary (a circle in
the lens of two overlapping discs is a hole).
Rings within CLOSE tol of another are snapped onto it first: kerf reads
loops that close as touching.

The checks, each within tol plus the reference's own error (SLACK * tol):
  closed   every output chain is closed;
  distance every output point is at |d| from the input (the boundary of
           the region the closed chains bound, and for d > 0 the open chains);
  outside  every output point lies on the right side of the input: inside
           the region for d < 0, outside it for d > 0 (with distance, that
           puts it on the true offset's boundary exactly: catches a loop at
           the right distance on the wrong side);
  covered  every point of the reference's boundary lies on the output
           (catches a lost piece or loop).  The reference's vertices are put
           back at |d| from the input first: GEOS simplifies the input of a
           buffer by up to 1 % of the distance, which is more than tol.
"""

from __future__ import annotations

import math

import numpy as np

FLAT = 0.02   # flattening error of the reference, as a fraction of tol
CLOSE = 1e-4  # rings within this fraction of tol of each other touch (_snapped; kerf's intersection tolerance)
SLACK = 0.06  # what the reference's flattening and buffer may add to an error, as a fraction of tol


def flatten_segment(seg, eps):
    """Points along a Bezier segment whose chords stay within eps of it
    (the mid-parameter point of every chord checked, the sampling doubled
    until it is)."""
    if seg.degree == 1 and seg.weights is None:
        return np.asarray(seg.points, dtype=np.float64)[:, :2]
    n = 8
    while True:
        t = np.linspace(0.0, 1.0, n + 1)
        p = np.asarray(seg.eval(t))[:, :2]
        mid = np.asarray(seg.eval(0.5 * (t[:-1] + t[1:])))[:, :2]
        dev = np.linalg.norm(mid - 0.5 * (p[:-1] + p[1:]), axis=1)
        if float(dev.max()) <= eps or n >= 1 << 16:
            return p
        n *= 2


def flatten(curve, eps):
    """One polyline (m, 2) along a chain; a closed chain's ends coincide."""
    parts = [flatten_segment(s, eps) for s in curve.segments]
    pts = np.vstack([parts[0]] + [q[1:] for q in parts[1:]])
    if curve.closed:
        pts[-1] = pts[0]
    return pts


def winding(ring, pts):
    """Winding numbers of a closed polyline about points (n, 2): signed
    crossings of the upward ray from each point."""
    a, b = ring[:-1], ring[1:]
    x, y = pts[:, 0:1], pts[:, 1:2]
    up = (a[:, 1] <= y) & (b[:, 1] > y)
    down = (b[:, 1] <= y) & (a[:, 1] > y)
    side = (b[:, 0] - a[:, 0]) * (y - a[:, 1]) - (x - a[:, 0]) * (b[:, 1] - a[:, 1])
    return np.sum(up & (side > 0), axis=1) - np.sum(down & (side < 0), axis=1)


def _ring_line(shapely, pts):
    """A ring's linework, closed exactly (a ring of too few points: its
    line)."""
    return shapely.LinearRing(pts) if len(pts) >= 4 else shapely.LineString(pts)


def _ring_polygon(shapely, pts):
    """The set a closed polyline bounds by kerf's rule for a loop crossing
    itself: the points it winds about (nonzero; shapely's make_valid would
    take the parity, leaving out where the loop overlaps itself)."""
    poly = shapely.Polygon(pts)
    if poly.is_valid:
        return poly
    faces = list(shapely.get_parts(shapely.polygonize(shapely.get_parts(shapely.unary_union(_ring_line(shapely, pts))))))
    if not faces:
        return shapely.Polygon()
    probes = shapely.get_coordinates(shapely.point_on_surface(faces))
    keep = [f for f, w in zip(faces, winding(np.asarray(pts), probes)) if w != 0]
    return shapely.unary_union(keep) if keep else shapely.Polygon()


def _snapped(shapely, rings, eps):
    """The rings, each one's vertices within eps of another ring snapped
    onto it: edges that two shapes share, 1e-8 apart where their transforms
    rounded differently, become one (exactly, a slit of the other side would
    lie between them; kerf reads loops that close as touching).  A ring is
    not snapped to itself: the chords of two tangent arcs of one loop cross
    near their contact, and snapping would move that."""
    if eps <= 0 or len(rings) < 2:
        return rings
    lines = [shapely.LineString(r) for r in rings]
    tree = shapely.STRtree(lines)
    out = []
    for i, r in enumerate(rings):
        near = [j for j in tree.query(lines[i].buffer(eps)) if j != i]
        if not near:
            out.append(r)
            continue
        # (onto the rings before it as they were snapped: two rings sharing
        # a vertex 1e-16 apart would otherwise swap their copies of it)
        ref = [out[j] if j < i else rings[j] for j in near]
        got = shapely.snap(lines[i], shapely.MultiLineString(ref), eps)
        out.append(np.asarray(got.coords))
    return out


def _roles(shapely, rings, polys, tree, tol):
    """Each ring's role, +1 a shape and -1 a hole, by the parity of the
    larger rings around it that it does not cross (or crosses by no more
    than tol); and which rings cross another or themselves, or share a
    stretch with another."""
    role, crossing = [], set()
    for i in range(len(rings)):
        if len(rings[i]) >= 4 and not shapely.LinearRing(rings[i]).is_simple:
            crossing.add(i)  # (a loop crossing itself: kerf cuts it there too)
        # (a point inside it, not on it: a square of a grid drawn on a
        # frame's edge has its longest edge on the frame)
        probe = polys[i].representative_point()
        depth = 0
        for j in tree.query(polys[i]):
            if j == i:
                continue
            over = polys[i].overlaps(polys[j])
            if over or polys[i].relate_pattern(polys[j], "****1****"):
                crossing.update((i, int(j)))  # (or share a stretch of edge: kerf cuts both there)
            if over and not polys[j].buffer(tol).contains(polys[i]):
                continue
            if polys[j].contains(probe) and polys[j].area > polys[i].area:
                depth += 1
        role.append(1 if depth % 2 == 0 else -1)
    return role, crossing


def _filled(shapely, rings, polys, tree, role):
    """The union of the faces of the rings' linework where the shapes
    around a face outnumber the holes."""
    lines = shapely.unary_union([_ring_line(shapely, r) for r in rings])
    faces = list(shapely.get_parts(shapely.polygonize(shapely.get_parts(lines))))
    keep = [f for f in faces
            if sum(role[j] for j in tree.query(f.representative_point(), predicate="within")) > 0]
    return shapely.unary_union(keep) if keep else shapely.Polygon()


def region_of(shapely, rings, tol=0.0):
    """The region closed rings bound by kerf's nesting rule (module doc).
    A ring that sticks out of another by no more than tol does not cross it
    (two corners of a rectangle drawn on an octagon's edges, 1e-12 outside
    in floating point, leave it inside).  Where rings cross, the set they
    fill is read first, and the rings that cross nothing are nested anew
    among its boundary: a circle inside the lens of two overlapping ones is
    a hole (kerf's input union, trimming.md)."""
    if not rings:
        return shapely.Polygon()
    rings = _snapped(shapely, rings, CLOSE * tol)
    polys = [_ring_polygon(shapely, r) for r in rings]
    tree = shapely.STRtree(polys)
    role, crossing = _roles(shapely, rings, polys, tree, tol)
    filled = _filled(shapely, rings, polys, tree, role)
    if not crossing:
        return filled
    # kerf's union: the filled set's boundary where the crossing rings bound
    # it, nested with the rings that cross nothing.  Such a ring bounding
    # the set itself changes nothing; one inside or outside the set (a
    # circle in a lens) turns what it holds over (symmetric difference)
    edge = filled.boundary
    eps = max(CLOSE * tol, 1e-12)
    out = filled
    for i in range(len(rings)):
        if i in crossing:
            continue
        pts = np.asarray(rings[i])
        mid = 0.5 * (pts[:-1] + pts[1:]) if len(pts) > 1 else pts
        on = shapely.distance(shapely.points(mid), edge) <= eps if not edge.is_empty else np.zeros(len(mid), bool)
        if np.mean(on) < 0.5:
            out = shapely.symmetric_difference(out, polys[i])
    return out


def reference(shapely, closed, open_, d, tol):
    """The reference offset set: polylines of the closed and open chains,
    offset by d (module doc)."""
    eps = FLAT * tol
    q = max(8, math.ceil(math.pi / (4.0 * math.acos(max(-1.0, 1.0 - eps / max(abs(d), 1e-300))))))
    q = min(q, 2048)
    region = region_of(shapely, closed, tol)
    out = region.buffer(d, quad_segs=q) if not region.is_empty else region
    if d > 0 and open_:
        bands = [shapely.LineString(p).buffer(d, quad_segs=q) for p in open_ if len(p) >= 2]
        out = shapely.unary_union([out, *bands])
    return region, out


# Points of the reference's boundary the covered check takes at most: its
# sampling step is 4 tol, or longer where that would give more (a piece
# lost must then be longer than the step to be seen).
MAX_SAMPLES = 200_000


def _boundary_points(shapely, geom, step):
    b = geom.boundary
    if b.is_empty:
        return np.zeros((0, 2))
    b = shapely.segmentize(b, max(step, b.length / MAX_SAMPLES))
    return shapely.get_coordinates(b)


def _chunks(shapely, polylines, size=32):
    """Short LineStrings covering polylines (for a spatial index)."""
    out = []
    for p in polylines:
        for a in range(0, max(len(p) - 1, 1), size):
            piece = p[a:a + size + 1]
            if len(piece) >= 2:
                out.append(shapely.LineString(piece))
    return out


def nearest(shapely, pts, polylines, feet=False):
    """Distance from each point to the nearest of the polylines (an
    STRtree over their short pieces: no all-pairs loop); with feet, also
    the nearest points themselves."""
    pieces = _chunks(shapely, polylines)
    tree = shapely.STRtree(pieces)
    geoms = shapely.points(pts)
    idx, dist = tree.query_nearest(geoms, return_distance=True, all_matches=False)
    out = np.full(len(pts), np.inf)
    np.minimum.at(out, idx[0], dist)
    if not feet:
        return out
    lines = np.asarray(pieces, dtype=object)[idx[1]]
    at = shapely.line_interpolate_point(lines, shapely.line_locate_point(lines, geoms[idx[0]]))
    foot = np.zeros((len(pts), 2))
    foot[idx[0]] = shapely.get_coordinates(at)
    return out, foot


def _rings_of(shapely, geom):
    return [np.asarray(g.coords) for g in shapely.get_parts(geom.boundary)] if not geom.is_empty else []


def _on_true_boundary(shapely, pts, src, r):
    """Points moved onto the set at distance r from the polylines src: each
    put at r from its nearest point on them, twice (GEOS simplifies its
    buffer's input by up to 1 % of the distance; this puts its vertices
    back on the exact boundary of the flattened input's offset)."""
    for _ in range(2):
        dist, foot = nearest(shapely, pts, src, feet=True)
        ok = dist > 0
        pts = pts.copy()
        pts[ok] = foot[ok] + (pts[ok] - foot[ok]) * (r / dist[ok])[:, None]
    return pts


def check(closed_in, open_in, outputs, d, tol):
    """Checks one drawing's offset.  closed_in / open_in: polylines (from
    flatten) of the input's closed and open chains that take part (open ones
    only for d > 0); outputs: (polyline, closed) per output chain.  Returns
    (failures, figures): the names of the checks that fail with what was
    measured, and the worst figures of each check (in tol)."""
    import shapely

    eps = FLAT * tol
    lim = tol * (1.0 + SLACK)
    fails, figures = [], {}
    open_out = sum(1 for _, c in outputs if not c)
    if open_out:
        fails.append(f"closed: {open_out} of {len(outputs)} output chains are open")
    region, ref = reference(shapely, closed_in, open_in if d > 0 else [], d, tol)
    # the boundary of the set the input bounds (not the input's own lines:
    # a stretch two shapes share, or loops' crossing parts, lie inside it),
    # and for d > 0 the open chains
    src = _rings_of(shapely, region) + (list(open_in) if d > 0 else [])
    out_pts = np.vstack([p for p, _ in outputs]) if outputs else np.zeros((0, 2))
    lines = [p for p, _ in outputs if len(p) >= 2]
    if len(out_pts) and not src:
        fails.append(f"outside: {len(outputs)} output chains from an input that bounds nothing")
    elif len(out_pts):
        dist = nearest(shapely, out_pts, src)
        worst = float(np.max(np.abs(dist - abs(d))))
        figures["distance"] = worst / tol
        if worst > lim:
            k = int(np.argmax(np.abs(dist - abs(d))))
            fails.append(f"distance: point ({out_pts[k][0]:.6g}, {out_pts[k][1]:.6g}) is {dist[k]:.6g} "
                         f"from the input, |d| = {abs(d):.6g} (off by {worst / tol:.3g} tol)")
        # at |d| from the input, a point is on the offset's boundary exactly
        # when it lies on the right side: inside the region for d < 0,
        # outside it for d > 0 (the margin is |d|, not tol)
        inside = shapely.contains_xy(region, out_pts[:, 0], out_pts[:, 1]) if not region.is_empty \
            else np.zeros(len(out_pts), bool)
        wrong = np.flatnonzero(inside != (d < 0))
        figures["outside"] = float(len(wrong))
        if len(wrong):
            k = wrong[0]
            fails.append(f"outside: {len(wrong)} output points on the wrong side of the input, the first "
                         f"({out_pts[k][0]:.6g}, {out_pts[k][1]:.6g}) ({'outside' if d < 0 else 'inside'} the region)")
    ref_pts = _boundary_points(shapely, ref, max(tol, 1e-300) * 4.0)
    if len(ref_pts) and src:
        ref_pts = _on_true_boundary(shapely, ref_pts, src, abs(d))
        if not lines:
            fails.append(f"covered: the output is empty, the true offset is not ({ref.length:.6g} long)")
        else:
            dist = nearest(shapely, ref_pts, lines)
            worst = float(np.max(dist))
            figures["covered"] = worst / tol
            if worst > lim + eps:
                k = int(np.argmax(dist))
                fails.append(f"covered: the true offset's point ({ref_pts[k][0]:.6g}, {ref_pts[k][1]:.6g}) is "
                             f"{worst:.6g} from the output ({worst / tol:.3g} tol)")
    return fails, figures
