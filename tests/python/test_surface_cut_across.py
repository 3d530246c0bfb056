"""Offset meshes of B-spline surfaces cut across their patches (issue 27).

A swallowtail that one patch's offset makes with another's is cut away
(every vertex kept lies within tol of |d| from the whole surface), and the
two sheets' cuts are zipped into one crease, so the mesh is closed where
the offset is.  Oracles: closed forms of the distance to the surface (the V,
the torus) and surface_oracle's independent nearest-point search; the
topology is counted on the mesh itself."""
import math

import numpy as np
import pytest

import kerf

from surface_oracle import Patches, approx_d1, nearest
from test_surfaces import torus


def topology(m):
    """(directed edges seen more than once, boundary edges, V - E + F)."""
    t = m["triangles"].astype(np.int64)
    directed = {}
    for a, b, c in t:
        for e in ((a, b), (b, c), (c, a)):
            directed[e] = directed.get(e, 0) + 1
    doubled = sum(1 for n in directed.values() if n > 1)
    open_ = [e for e in directed if (e[1], e[0]) not in directed]
    edges = (len(directed) + len(open_)) // 2
    return doubled, open_, len(set(t.ravel())) - edges + len(t)


def on_border(uv, dom, idx):
    (u0, u1), (v0, v1) = dom
    x = uv[idx]
    return np.minimum.reduce([abs(x[:, 0] - u0), abs(x[:, 0] - u1), abs(x[:, 1] - v0), abs(x[:, 1] - v1)]) < 1e-9


def vee():
    """z = |x| on [-1, 1] x [0, 1]: cubic in u with a triple knot at 1/2 (a C0 crease), linear in v."""
    xs = [-1 + i / 3 for i in range(7)]
    pts = [[[x, y, abs(x)] for y in (0.0, 1.0)] for x in xs]
    return kerf.Surface(pts, None, degree=(3, 1), knots=[[0, 0, 0, 0, 0.5, 0.5, 0.5, 1, 1, 1, 1], [0, 0, 1, 1]])


def split_cylinder():
    """z = y^2 on [-2, 2]^2 as two quadratic spans in y (the knot at y = 0)."""
    ys, zs = [-2, -1, 0, 1, 2], [4, 0, 0, 0, 4]
    pts = [[[x, y, z] for y, z in zip(ys, zs)] for x in (-2.0, 2.0)]
    return kerf.Surface(pts, None, degree=(1, 2), knots=[[0, 0, 1, 1], [0, 0, 0, 0.5, 0.5, 1, 1, 1]])


def distance_to(surface, m):
    P = Patches(surface)
    v, uv = m["vertices"], m["uv"]
    return nearest(lambda a, b: approx_d1(P, a, b), v, uv[:, 0], uv[:, 1], P.domain, window=2.0, seeds=65)


@pytest.mark.parametrize("make, d", [(vee, 0.3), (split_cylinder, 1.2)], ids=["vee", "cylinder-across-its-seam"])
def test_offsets_of_two_patches_that_cross_are_cut_and_zipped(make, d):
    # the vee's halves cross past the crease; the parabolic cylinder at 1.2
    # (past its critical distance 0.5) self-intersects at y = +-1.09, one
    # pre-image in each patch.  Every vertex at |d| to tol from the whole
    # surface (untrimmed, down to 0.21 and 0.7 nearer), each directed edge
    # once, the only boundary on the domain's border: one disk
    s, tol = make(), 1e-3
    m = s.offset_mesh(d, tol)
    assert len(s.patches()) == 2 and len(m["triangles"]) > 0
    g = distance_to(s, m)
    assert g.min() >= abs(d) - 0.5 * tol - 1e-9 and g.max() <= abs(d) + tol
    doubled, open_, euler = topology(m)
    assert doubled == 0
    ends = np.array([x for e in open_ for x in e])
    assert len(ends) and on_border(m["uv"], Patches(s).domain, ends).all()
    assert euler == 1
    u = s.offset_mesh(d, tol, trim=False)
    assert distance_to(s, u).min() < abs(d) - 0.2


def test_the_torus_past_its_tube_radius_is_cut_across_its_patches_and_closed():
    # R 3, r 1, d 3.5: the offset's inner half passes through the axis and
    # lies nearer the far side of the torus (other patches) than d.  Cut
    # against the whole surface, what is left is the apple (a sphere: V - E
    # + F = 2), closed at the two points on the axis; untrimmed, vertices
    # lie down to 3.5 below d
    s, d, tol = torus(), 3.5, 3e-3
    m = s.offset_mesh(d, tol)
    v = m["vertices"]
    dist = np.hypot(np.hypot(v[:, 0], v[:, 1]) - 3.0, v[:, 2]) - 1.0
    # (within the cut's margin, tol/2: skipping patches whose seeds lie
    # farther than the bound by less than their cells' reach kept one 0.71
    # tol below)
    assert dist.min() >= d - 0.5 * tol - 1e-9 and dist.max() <= d + tol
    doubled, open_, euler = topology(m)
    assert doubled == 0 and not open_ and euler == 2
    u = s.offset_mesh(d, tol, trim=False)["vertices"]
    udist = np.hypot(np.hypot(u[:, 0], u[:, 1]) - 3.0, u[:, 2]) - 1.0
    assert udist.min() < d - 1.0


def test_the_torus_inward_past_its_tube_radius_is_all_swallowtail():
    # d = -1.5 goes through the tube's centre circle: every point of that
    # offset lies nearer the torus than 1.5 (closed form below), so nothing
    # is kept -- where the cut per patch kept parts of it
    s, d, tol = torus(), -1.5, 3e-3
    u = s.offset_mesh(d, tol, trim=False)["vertices"]
    udist = np.abs(np.hypot(np.hypot(u[:, 0], u[:, 1]) - 3.0, u[:, 2]) - 1.0)
    assert udist.max() < abs(d) - tol
    assert len(s.offset_mesh(d, tol)["triangles"]) == 0


def closed_components(m):
    """How many connected pieces of the mesh have no boundary edge."""
    t = m["triangles"].astype(np.int64)
    parent = np.arange(len(m["vertices"]))

    def root(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for a, b, c in t:
        for x, y in ((a, b), (b, c)):
            rx, ry = root(x), root(y)
            if rx != ry:
                parent[rx] = ry
    directed = {(a, b) for a, b, c in t} | {(b, c) for a, b, c in t} | {(c, a) for a, b, c in t}
    pieces = {root(a) for a, _, _ in t}
    open_pieces = {root(a) for a, b in directed if (b, a) not in directed}
    return len(pieces - open_pieces)


def test_a_crumb_the_cut_leaves_is_not_folded_shut():
    # the elliptic paraboloid at 1.2 (tol 2e-3 absolute) leaves two crumbs
    # of 3 triangles by the cut: a closed chain of cut edges about each, but
    # an island's boundary, not a hole's (KERF_ZIP_ISLAND): filled, each
    # became a closed pillow of 4 triangles
    from test_surfaces import quadric

    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", kerf.IllConditionedWarning)
        m = quadric(1.75, 2.0).offset_mesh(1.2, 2e-3)
    assert len(m["triangles"]) > 0
    assert closed_components(m) == 0
