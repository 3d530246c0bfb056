/*
 * mesh.c - the offset mesh of one patch: adaptive refinement by chordal
 * error from a 4 x 4 grid, crack-free fans about leaves next to finer ones,
 * the cut (mesh_cut.c), pinched vertices split, compaction, the offset's
 * frames at the vertices, and the creases zipped (mesh_zip.c); gives
 * kerf_patch_offset_mesh and, to mesh_surface.c, mesh_patch.
 * docs/algorithms/offset-surfaces.md: "Tessellation and the mesh exporter".
 */
#include "mesh_internal.h"

typedef struct {
    long *t; /* 3 per leaf */
    size_t n, cap;
} leaves;

static int leaf_push(const kerf_allocator *a, leaves *l, long x, long y, long z)
{
    if (l->n == l->cap) {
        size_t nc = l->cap ? 2 * l->cap : 1024;
        long *nt = (long *)kerf__enlarge(a, l->t, l->n, nc, 3 * sizeof(long));
        if (!nt) return -1;
        l->t = nt;
        l->cap = nc;
    }
    l->t[3 * l->n] = x;
    l->t[3 * l->n + 1] = y;
    l->t[3 * l->n + 2] = z;
    ++l->n;
    return 0;
}

/* Chordal error of triangle (a, b, c): the exact offset at the edge
 * midpoints against the chords, at the centroid against the plane point. */
static int tri_error(const mbuild *m, long a, long b, long c, double *err)
{
    const double *ua = m->uv + 2 * a, *ub = m->uv + 2 * b, *uc = m->uv + 2 * c;
    const double *pa = m->xyz + 3 * a, *pb = m->xyz + 3 * b, *pc = m->xyz + 3 * c;
    double q[3], e = 0.0, x[3];
    int k;
    if (kerf__surf_offset_pt(m->patch, m->d, 0.5 * (ua[0] + ub[0]), 0.5 * (ua[1] + ub[1]), q) != 0) return -1;
    e = fmax(e, kerf__surf_seg_dist(q, pa, pb));
    if (kerf__surf_offset_pt(m->patch, m->d, 0.5 * (ub[0] + uc[0]), 0.5 * (ub[1] + uc[1]), q) != 0) return -1;
    e = fmax(e, kerf__surf_seg_dist(q, pb, pc));
    if (kerf__surf_offset_pt(m->patch, m->d, 0.5 * (uc[0] + ua[0]), 0.5 * (uc[1] + ua[1]), q) != 0) return -1;
    e = fmax(e, kerf__surf_seg_dist(q, pc, pa));
    if (kerf__surf_offset_pt(m->patch, m->d, (ua[0] + ub[0] + uc[0]) / 3, (ua[1] + ub[1] + uc[1]) / 3, q) != 0) return -1;
    for (k = 0; k < 3; ++k) x[k] = (pa[k] + pb[k] + pc[k]) / 3 - q[k];
    *err = fmax(e, sqrt(dot3(x, x)));
    return 0;
}

/* Split triangles until their chordal error is at most tol (or depth runs
 * out); leaves collected.  Returns 0, -1 memory, -2 no normal. */
static int adapt(mbuild *m, leaves *L, const polys *P, double tol, long a, long b, long c, unsigned depth,
                 unsigned cdepth, unsigned level, double *worst, unsigned *deepest)
{
    double e;
    long ab, bc, ca;
    const double *ua, *ub, *uc;
    int simple = 1;
    if (P && P->n) {
        /* wholly inside a region the cut removes: no need to refine it */
        double t[6] = { m->uv[2 * a], m->uv[2 * a + 1], m->uv[2 * b], m->uv[2 * b + 1], m->uv[2 * c], m->uv[2 * c + 1] };
        if (kerf__surf_inside_polys(P, t[0], t[1]) && kerf__surf_inside_polys(P, t[2], t[3]) && kerf__surf_inside_polys(P, t[4], t[5]) &&
            !kerf__surf_polys_cross_tri(P, t))
            return 0;
        /* where the cut crosses it, split until mb_clip's chord follows the cut within tol */
        simple = kerf__surf_cut_simple(m, P, a, b, c, tol);
        if (simple < 0) return -2;
    }
    if (tri_error(m, a, b, c, &e) != 0) return -2;
    if ((e <= tol || depth == 0) && (simple || cdepth == 0)) {
        if (e > *worst) *worst = e;
        if (level > *deepest) *deepest = level;
        return leaf_push(m->a, L, a, b, c);
    }
    ua = m->uv + 2 * a;
    ub = m->uv + 2 * b;
    uc = m->uv + 2 * c;
    ab = kerf__surf_mb_vertex(m, 0.5 * (ua[0] + ub[0]), 0.5 * (ua[1] + ub[1]));
    if (ab < 0) return m->degenerate ? -2 : -1;
    ub = m->uv + 2 * b; /* the arrays may have moved */
    uc = m->uv + 2 * c;
    bc = kerf__surf_mb_vertex(m, 0.5 * (ub[0] + uc[0]), 0.5 * (ub[1] + uc[1]));
    if (bc < 0) return m->degenerate ? -2 : -1;
    ua = m->uv + 2 * a;
    uc = m->uv + 2 * c;
    ca = kerf__surf_mb_vertex(m, 0.5 * (uc[0] + ua[0]), 0.5 * (uc[1] + ua[1]));
    if (ca < 0) return m->degenerate ? -2 : -1;
    {
        int r;
        unsigned dn = depth ? depth - 1 : 0, cn = cdepth ? cdepth - 1 : 0;
        if ((r = adapt(m, L, P, tol, a, ab, ca, dn, cn, level + 1, worst, deepest)) != 0) return r;
        if ((r = adapt(m, L, P, tol, ab, b, bc, dn, cn, level + 1, worst, deepest)) != 0) return r;
        if ((r = adapt(m, L, P, tol, ca, bc, c, dn, cn, level + 1, worst, deepest)) != 0) return r;
        return adapt(m, L, P, tol, ab, bc, ca, dn, cn, level + 1, worst, deepest);
    }
}

/* The vertices strictly inside edge a-b that neighbours' refinement made
 * (midpoints of midpoints ...), in order from a to b, appended to out. */
static size_t edge_inner(const mbuild *m, long a, long b, long *out, size_t n, size_t cap)
{
    long mid;
    if (n >= cap) return n;
    mid = kerf__surf_mb_find(m, 0.5 * (m->uv[2 * a] + m->uv[2 * b]), 0.5 * (m->uv[2 * a + 1] + m->uv[2 * b + 1]));
    if (mid < 0) return n;
    n = edge_inner(m, a, mid, out, n, cap);
    if (n < cap) out[n++] = mid;
    return edge_inner(m, mid, b, out, n, cap);
}

/* A copy of vertex v (its parameters and point), outside the hash: the
 * same (u, v) on another sheet of the cut; -1 out of memory. */
static long mb_copy_vertex(mbuild *m, long v)
{
    if (kerf__surf_mb_room(m) != 0) return -1;
    memcpy(m->uv + 2 * m->nv, m->uv + 2 * v, 2 * sizeof(double));
    memcpy(m->xyz + 3 * m->nv, m->xyz + 3 * v, 3 * sizeof(double));
    if (m->src) m->src[m->nv] = m->src[v];
    if ((size_t)v < m->ninside) {
        if (kerf__surf_mb_side_room(m, m->nv) != 0) return -1;
        m->inside[m->nv] = m->inside[v];
    }
    return (long)m->nv++;
}

/* Where a thin strip of the swallowtail passes through a vertex (narrower
 * than the mesh there), the kept triangles about it form two fans that
 * touch only at it: a pinched vertex, which OpenMesh cannot link.  Each fan
 * but the first gets its own copy of the vertex (the two sheets meet there;
 * they are not one piece of surface).  0 or -1 out of memory. */
int kerf__surf_split_pinched(mbuild *m)
{
    size_t nv = m->nv, nt = m->nt, k, v;
    size_t *first = (size_t *)kerf__alloc(m->a, (nv + 1) * sizeof(size_t));
    size_t *list = (size_t *)kerf__alloc(m->a, (nt ? 3 * nt : 1) * sizeof(size_t));
    size_t *comp = NULL, cap = 0;
    long *copies = NULL;
    int r = 0;
    if (!first || !list) {
        r = -1;
        goto out;
    }
    memset(first, 0, (nv + 1) * sizeof(size_t));
    for (k = 0; k < 3 * nt; ++k) ++first[m->tri[k] + 1];
    for (v = 0; v < nv; ++v) first[v + 1] += first[v];
    {
        size_t *fill = (size_t *)kerf__alloc(m->a, (nv ? nv : 1) * sizeof(size_t));
        if (!fill) {
            r = -1;
            goto out;
        }
        memcpy(fill, first, nv * sizeof(size_t));
        for (k = 0; k < 3 * nt; ++k) list[fill[m->tri[k]]++] = k / 3;
        kerf__free(m->a, fill);
    }
    for (v = 0; v < nv; ++v) {
        size_t a = first[v], n = first[v + 1] - a, i, j, q;
        if (n < 2) continue;
        if (n > cap) {
            kerf__free(m->a, comp);
            kerf__free(m->a, copies);
            cap = 2 * n;
            comp = (size_t *)kerf__alloc(m->a, cap * sizeof(size_t));
            copies = (long *)kerf__alloc(m->a, cap * sizeof(long));
            if (!comp || !copies) {
                r = -1;
                goto out;
            }
        }
        for (i = 0; i < n; ++i) {
            comp[i] = i;
            copies[i] = -1;
        }
        /* join the triangles that share an edge through v, until nothing changes */
        for (q = 1; q;) {
            q = 0;
            for (i = 0; i < n; ++i)
                for (j = i + 1; j < n; ++j) {
                    const uint32_t *ti = m->tri + 3 * list[a + i], *tj = m->tri + 3 * list[a + j];
                    int e, f, shared = 0;
                    if (comp[i] == comp[j]) continue;
                    for (e = 0; e < 3; ++e)
                        for (f = 0; f < 3; ++f) shared += ti[e] != v && ti[e] == tj[f];
                    if (shared) {
                        size_t lo = comp[i] < comp[j] ? comp[i] : comp[j];
                        comp[i] = comp[j] = lo;
                        q = 1;
                    }
                }
        }
        for (i = 0; i < n; ++i) {
            /* each fan but the one with the first triangle (comp 0) its own copy */
            uint32_t *t = m->tri + 3 * list[a + i];
            int e;
            if (comp[i] == 0) continue;
            if (copies[comp[i]] < 0) copies[comp[i]] = mb_copy_vertex(m, (long)v);
            if (copies[comp[i]] < 0) {
                r = -1;
                goto out;
            }
            for (e = 0; e < 3; ++e)
                if (t[e] == v) t[e] = (uint32_t)copies[comp[i]];
        }
    }
out:
    kerf__free(m->a, first);
    kerf__free(m->a, list);
    kerf__free(m->a, comp);
    kerf__free(m->a, copies);
    return r;
}

/* Whether and how the cut is made: where the offset self-intersects (P has
 * curves), d is past a critical distance (a swallowtail whose
 * self-intersection lies beyond the patch: the parabolic cylinder between
 * its ridges) or the progenitor has other patches (whose offsets may cross
 * this one's), the sides are taken by the distance to the progenitor D;
 * else nothing is cut. */
static void mb_trim_setup(mbuild *m, const polys *P, double tol, const mdist *D)
{
    double dpos = HUGE_VAL, dneg = -HUGE_VAL;
    if (kerf_patch_curvature_range(m->patch, NULL, NULL, &dpos, &dneg, NULL) != KERF_OK) dpos = dneg = 0.0;
    m->trimming = D->np > 1 || P->n > 0 || m->d >= dpos || m->d <= dneg;
    m->dlim = fabs(m->d) - KERF_MESH_DIST_MARGIN * tol;
    m->dist = D;
    m->skip = -1;
    if (P->n == 0 && !P->warn && m->d < dpos && m->d > dneg && m->patch >= D->patch && m->patch < D->patch + D->np)
        /* (no fold and no self-intersection: this patch's own offset is
         * nowhere nearer to it than |d|, as for a patch alone) */
        m->skip = (long)(m->patch - D->patch);
}

void kerf__surf_mb_free(mbuild *m)
{
    kerf__free(m->a, m->uv);
    kerf__free(m->a, m->xyz);
    kerf__free(m->a, m->tri);
    kerf__free(m->a, m->hash);
    kerf__free(m->a, m->inside);
    kerf__free(m->a, m->src);
    memset(m, 0, sizeof *m);
}

/* The leaves of the adaptive refinement from the start grid n x n (depth
 * levels more, the cut's triangles refine more): L, the error in *err and
 * the finest level as a grid size in *grid.  0, -1 memory, -2 no normal. */
static int mesh_leaves(mbuild *mb, const polys *P, const kerf_mesh_options *o, double tol, size_t n, leaves *L,
                       double *err, size_t *grid)
{
    unsigned deepest = 0, depth = 0;
    size_t i, j;
    *err = 0.0;
    /* the start grid's triangles, (u, v) counter-clockwise: their normal
     * is r_u x r_v = g S_u x S_v, the direction of the offset's normal
     * (13.18); with a fixed grid they are the leaves, else each is split
     * where its chordal error exceeds tol */
    while (!o->grid && (n << (depth + 1)) <= KERF_MESH_MAX_GRID) ++depth;
    for (i = 0; i < n; ++i)
        for (j = 0; j < n; ++j) {
            long a = (long)(i * (n + 1) + j), b = (long)((i + 1) * (n + 1) + j), c = b + 1, e = a + 1;
            double t = o->grid ? HUGE_VAL : tol;
            int r = adapt(mb, L, P, t, a, b, c, depth, depth + o->refine, 0, err, &deepest);
            if (r == 0) r = adapt(mb, L, P, t, a, c, e, depth, depth + o->refine, 0, err, &deepest);
            if (r != 0) return r;
        }
    if (o->grid) {
        /* the fixed grid's error, measured the same way */
        size_t k;
        for (k = 0; k < L->n; ++k) {
            double e;
            if (tri_error(mb, L->t[3 * k], L->t[3 * k + 1], L->t[3 * k + 2], &e) != 0) return -2;
            if (e > *err) *err = e;
        }
    }
    *grid = n << deepest;
    return 0;
}

/* The leaves as triangles: where a neighbour was split finer, the leaf's
 * edges carry its vertices: then a fan about the leaf's centroid, so the
 * mesh has no cracks.  All of them first, then each cut (mb_clip): a
 * crossing vertex made before a later leaf's edges were read could pass
 * for a neighbour's midpoint there. */
static kerf_status mesh_emit(mbuild *mb, const leaves *L)
{
    size_t k, cap = 4 * ((size_t)1 << 11);
    long *ring = (long *)kerf__alloc(mb->a, (3 * cap + 3) * sizeof(long));
    kerf_status st = KERF_OK;
    leaves F;
    memset(&F, 0, sizeof F);
    if (!ring) return KERF_ERR_NOMEM;
    for (k = 0; k < L->n && st >= 0; ++k) {
        long t3[3] = { L->t[3 * k], L->t[3 * k + 1], L->t[3 * k + 2] };
        size_t nr = 0, e, q;
        double gu, gv;
        long g;
        for (e = 0; e < 3; ++e) {
            ring[nr++] = t3[e];
            nr = edge_inner(mb, t3[e], t3[(e + 1) % 3], ring, nr, 3 * cap);
        }
        if (nr == 3) {
            if (leaf_push(mb->a, &F, t3[0], t3[1], t3[2])) st = KERF_ERR_NOMEM;
            continue;
        }
        gu = (mb->uv[2 * t3[0]] + mb->uv[2 * t3[1]] + mb->uv[2 * t3[2]]) / 3;
        gv = (mb->uv[2 * t3[0] + 1] + mb->uv[2 * t3[1] + 1] + mb->uv[2 * t3[2] + 1]) / 3;
        g = kerf__surf_mb_vertex(mb, gu, gv);
        if (g < 0) {
            st = mb->degenerate ? KERF_ERR_DEGENERATE : KERF_ERR_NOMEM;
            break;
        }
        for (q = 0; q < nr && st >= 0; ++q)
            if (leaf_push(mb->a, &F, ring[q], ring[(q + 1) % nr], g)) st = KERF_ERR_NOMEM;
    }
    if (mb->trimming)
        for (k = 0; k < F.n && st >= 0; ++k) {
            size_t e;
            for (e = 0; e < 3 && st >= 0; ++e)
                if (kerf__surf_mb_mark_on(mb, F.t[3 * k + e], F.t[3 * k + (e + 1) % 3])) st = KERF_ERR_NOMEM;
        }
    for (k = 0; k < F.n && st >= 0; ++k)
        if (kerf__surf_mb_clip(mb, F.t[3 * k], F.t[3 * k + 1], F.t[3 * k + 2]))
            st = mb->degenerate ? KERF_ERR_DEGENERATE : KERF_ERR_NOMEM;
    kerf__free(mb->a, F.t);
    kerf__free(mb->a, ring);
    return st;
}

/* Drop the vertices the cut left unused and renumber the triangles; each
 * kept vertex's cut flag into *cut (allocated).  0 or -1 out of memory. */
static int mesh_compact(mbuild *mb, unsigned char **cut)
{
    long *map = (long *)kerf__alloc(mb->a, (mb->nv ? mb->nv : 1) * sizeof(long));
    size_t k, nv = 0;
    *cut = (unsigned char *)kerf__alloc(mb->a, mb->nv ? mb->nv : 1);
    if (!map || !*cut) {
        kerf__free(mb->a, map);
        return -1;
    }
    for (k = 0; k < mb->nv; ++k) map[k] = -1;
    for (k = 0; k < 3 * mb->nt; ++k) map[mb->tri[k]] = 0;
    for (k = 0; k < mb->nv; ++k)
        if (map[k] == 0) {
            map[k] = (long)nv;
            (*cut)[nv] = (unsigned char)(k < mb->ninside && mb->inside[k] >= 0 && (mb->inside[k] & 2));
            mb->uv[2 * nv] = mb->uv[2 * k];
            mb->uv[2 * nv + 1] = mb->uv[2 * k + 1];
            memmove(mb->xyz + 3 * nv, mb->xyz + 3 * k, 3 * sizeof(double));
            ++nv;
        }
    for (k = 0; k < 3 * mb->nt; ++k) mb->tri[k] = (uint32_t)map[mb->tri[k]];
    mb->nv = nv;
    kerf__free(mb->a, map);
    return 0;
}

/* A mesh of nv vertices whose normals and curvatures are to be filled;
 * NULL out of memory. */
kerf_mesh *kerf__surf_mesh_new(const kerf_allocator *a, size_t nv)
{
    kerf_mesh *m = (kerf_mesh *)kerf__alloc(a, sizeof *m);
    if (!m) return NULL;
    memset(m, 0, sizeof *m);
    m->alloc = a;
    m->nv = nv;
    m->nrm = (double *)kerf__alloc(a, (nv ? nv : 1) * 3 * sizeof(double));
    m->kmax = (double *)kerf__alloc(a, (nv ? nv : 1) * sizeof(double));
    m->kmin = (double *)kerf__alloc(a, (nv ? nv : 1) * sizeof(double));
    if (!m->nrm || !m->kmax || !m->kmin) {
        kerf_mesh_free(m);
        return NULL;
    }
    return m;
}

/* Vertex i's normal and curvatures: the offset's, or at a ridge point
 * (no normal there) the progenitor's normal and no curvature. */
static void mesh_frame(kerf_mesh *m, size_t i, const kerf_patch *patch, double d, double u, double w)
{
    kerf_surface_frame f;
    int k;
    if (kerf_patch_offset_frame(patch, d, u, w, &f, NULL) == KERF_OK) {
        for (k = 0; k < 3; ++k) m->nrm[3 * i + k] = f.normal[k];
        m->kmax[i] = f.k_max;
        m->kmin[i] = f.k_min;
    } else {
        kerf__surf_frame_at(patch, u, w, &f, NULL, NULL);
        for (k = 0; k < 3; ++k) m->nrm[3 * i + k] = f.normal[k];
        m->kmax[i] = m->kmin[i] = NAN;
    }
}

/* Every boundary vertex of a patch's trimmed mesh inside the patch's
 * domain lies on the cut, flagged or not (a vertex the cut's margin kept
 * next to a triangle it removed), so the zipper takes it.  0 or -1. */
static int mesh_mark_cut(kerf_mesh *m)
{
    unsigned char *open = (unsigned char *)kerf__alloc(m->alloc, m->nv ? m->nv : 1);
    size_t i;
    if (!open || kerf__mesh_boundary(m->alloc, m->tri, m->nt, m->nv, open) != 0) {
        kerf__free(m->alloc, open);
        return -1;
    }
    for (i = 0; i < m->nv; ++i) {
        double u = m->uv[2 * i], v = m->uv[2 * i + 1];
        if (open[i] && u > 0 && u < 1 && v > 0 && v < 1) m->cut[i] = 1;
    }
    kerf__free(m->alloc, open);
    return 0;
}

/* The zipper's test (mesh_zip.h): x within tol of |d| from the progenitor. */
typedef struct {
    const mdist *D;
    double lo, hi;
} zip_band;

static int zip_accept(void *ctx, const double *x)
{
    const zip_band *b = (const zip_band *)ctx;
    double g = kerf__surf_mdist_to(b->D, x, HUGE_VAL, -HUGE_VAL, -1);
    return g >= b->lo && g <= b->hi;
}

/* Drop the vertices no triangle uses (welded away by the zipper), every
 * per-vertex array with them.  0 or -1 out of memory. */
static int mesh_drop_unused(kerf_mesh *m)
{
    long *map = (long *)kerf__alloc(m->alloc, (m->nv ? m->nv : 1) * sizeof(long));
    size_t k, nv = 0;
    if (!map) return -1;
    for (k = 0; k < m->nv; ++k) map[k] = -1;
    for (k = 0; k < 3 * m->nt; ++k) map[m->tri[k]] = 0;
    for (k = 0; k < m->nv; ++k) {
        if (map[k] < 0) continue;
        map[k] = (long)nv;
        memmove(m->xyz + 3 * nv, m->xyz + 3 * k, 3 * sizeof(double));
        memmove(m->nrm + 3 * nv, m->nrm + 3 * k, 3 * sizeof(double));
        memmove(m->uv + 2 * nv, m->uv + 2 * k, 2 * sizeof(double));
        m->kmax[nv] = m->kmax[k];
        m->kmin[nv] = m->kmin[k];
        m->cut[nv] = m->cut[k];
        ++nv;
    }
    for (k = 0; k < 3 * m->nt; ++k) m->tri[k] = (uint32_t)map[m->tri[k]];
    m->nv = nv;
    kerf__free(m->alloc, map);
    return 0;
}

/* Close the cracks along the creases of a trimmed mesh (kerf__mesh_zip);
 * 0 or -1 out of memory. */
int kerf__surf_mesh_zip(kerf_mesh *m, const mdist *D, double d, double tol, size_t *cap)
{
    kerf__zip_mesh z;
    zip_band band;
    int r;
    z.xyz = m->xyz;
    z.cut = m->cut;
    z.nv = m->nv;
    z.tri = m->tri;
    z.nt = m->nt;
    z.cap = *cap;
    band.D = D;
    band.lo = fabs(d) - tol;
    band.hi = fabs(d) + tol;
    r = kerf__mesh_zip(m->alloc, &z, tol, KERF_MESH_ZIP_POINT * tol, zip_accept, &band);
    m->tri = z.tri;
    m->nt = z.nt;
    *cap = z.cap;
    return r < 0 || mesh_drop_unused(m) != 0 ? -1 : 0;
}

/* The offset mesh of one patch (options resolved): cut against D where
 * trimming (D NULL: not), with the cut vertices flagged in the mesh and,
 * with zip, its creases closed.  *err the measured chordal error, *grid the
 * finest level as a grid size, *warn the self-intersection search's
 * warning.  KERF_OK or a negative status. */
kerf_status kerf__surf_mesh_patch(const kerf_patch *patch, double d, double tol, const kerf_mesh_options *o,
                              const kerf_allocator *alloc, const mdist *D, int zip, kerf_mesh **out, double *err,
                              size_t *grid, kerf_status *warn)
{
    size_t n = o->grid ? o->grid : KERF_MESH_START_GRID, i, j, capt;
    kerf_mesh *m = NULL;
    mbuild mb;
    polys P;
    leaves L;
    kerf_status st = KERF_OK;
    int r;
    *out = NULL;
    *warn = KERF_OK;
    memset(&mb, 0, sizeof mb);
    mb.a = alloc;
    mb.patch = patch;
    mb.d = d;
    mb.snap = KERF_MESH_CUT_SNAP * tol;
    memset(&P, 0, sizeof P);
    memset(&L, 0, sizeof L);
    if (D) {
        /* the cut first: the adaptive refinement skips what it removes */
        st = kerf__surf_cut_polys(patch, d, o->grid ? fmin(1.0 / 64.0, 0.5 / (double)o->grid) : 1.0 / 256.0, alloc, &P);
        if (st < 0) goto done;
        *warn = P.warn;
        mb_trim_setup(&mb, &P, tol, D);
    }
    for (i = 0; i <= n; ++i)
        for (j = 0; j <= n; ++j)
            if (kerf__surf_mb_vertex(&mb, (double)i / (double)n, (double)j / (double)n) < 0) {
                st = mb.degenerate ? KERF_ERR_DEGENERATE : KERF_ERR_NOMEM;
                goto done;
            }
    r = mesh_leaves(&mb, D ? &P : NULL, o, tol, n, &L, err, grid);
    if (r != 0) {
        st = r == -2 ? KERF_ERR_DEGENERATE : KERF_ERR_NOMEM;
        goto done;
    }
    st = mesh_emit(&mb, &L);
    if (st < 0) goto done;
    if (mb.trimming && kerf__surf_split_pinched(&mb) != 0) {
        st = KERF_ERR_NOMEM;
        goto done;
    }
    {
        unsigned char *cut = NULL;
        if (mesh_compact(&mb, &cut) != 0 || !(m = kerf__surf_mesh_new(alloc, mb.nv))) {
            kerf__free(alloc, cut);
            st = KERF_ERR_NOMEM;
            goto done;
        }
        m->cut = cut;
    }
    m->nt = mb.nt;
    m->uv = mb.uv;
    m->tri = mb.tri;
    m->xyz = mb.xyz;
    capt = mb.capt;
    mb.uv = NULL;
    mb.tri = NULL;
    mb.xyz = NULL;
    for (i = 0; i < m->nv; ++i) mesh_frame(m, i, patch, d, m->uv[2 * i], m->uv[2 * i + 1]);
    if (mb.trimming && mesh_mark_cut(m) != 0) st = KERF_ERR_NOMEM;
    if (zip && mb.trimming && kerf__surf_mesh_zip(m, D, d, tol, &capt) != 0) st = KERF_ERR_NOMEM;
done:
    kerf__surf_mb_free(&mb);
    kerf__free(alloc, L.t);
    kerf__free(alloc, P.xy);
    kerf__free(alloc, P.start);
    kerf__free(alloc, P.first);
    if (st < 0) {
        kerf_mesh_free(m);
        return st;
    }
    *out = m;
    return KERF_OK;
}

/* The arguments shared by the mesh functions; options into *o. */
kerf_status kerf__surf_check_mesh_args(double d, double tol, const kerf_mesh_options *options, kerf_mesh **out,
                                   kerf_mesh_options *o, kerf_report *report)
{
    KERF_TRY(kerf__check_ptr(out, 6, "out", report));
    *out = NULL;
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    if (!(tol > 0) || !kerf__finite(tol))
        return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "tolerance %g must be positive and finite", tol);
    KERF_TRY(kerf__check_length(tol, 3, "tol", report));
    if (options) {
        if (options->version != KERF_MESH_OPTIONS_VERSION)
            return kerf__fail(report, KERF_ERR_VERSION, 4, -1, "mesh options version %u is unknown", options->version);
        if (options->refine > 10 || options->grid > KERF_MESH_MAX_GRID)
            return kerf__fail(report, KERF_ERR_INVALID, 4, -1, "refine %u must be <= 10 and grid %u <= %u",
                              options->refine, options->grid, KERF_MESH_MAX_GRID);
        *o = *options;
    }
    return KERF_OK;
}

/* The mesh functions' ending: the report and the warnings. */
kerf_status kerf__surf_mesh_done(kerf_status st, double err, size_t n, double tol, kerf_status warn, kerf_report *report)
{
    if (st < 0) return kerf__fail(report, st, 1, -1, "meshing failed: %s", kerf_status_str(st));
    if (report) {
        report->residual = err;
        report->iterations = (int64_t)n;
    }
    if (!(err <= tol))
        return kerf__fail(report, KERF_WARN_TOLERANCE, 3, -1, "grid %zu reached: chordal error %g > tol %g", n, err, tol);
    if (warn)
        return kerf__fail(report, KERF_WARN_ILL_CONDITIONED, 1, -1, "the trim may be incomplete: the search for "
                          "self-intersections stopped early (a degenerate patch?)");
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_patch_offset_mesh(const kerf_patch *patch, double d, double tol, const kerf_mesh_options *options,
                                   const kerf_allocator *alloc, kerf_mesh **out, kerf_report *report)
{
    kerf_mesh_options o = KERF_MESH_OPTIONS_INIT;
    kerf_status st, warn = KERF_OK;
    double err = HUGE_VAL;
    size_t n = 0;
    mdist D;
    KERF_BEGIN(report);
    KERF_TRY(kerf__surf_check_mesh_args(d, tol, options, out, &o, report));
    KERF_TRY(kerf__surf_check_patch(patch, 1, report));
    if (patch->dim != 3) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "offset meshes need dim 3");
    memset(&D, 0, sizeof D);
    st = o.trim ? kerf__surf_mdist_init(alloc, &D, patch, 1) : KERF_OK;
    if (st == KERF_OK) st = kerf__surf_mesh_patch(patch, d, tol, &o, alloc, o.trim ? &D : NULL, 1, out, &err, &n, &warn);
    kerf__surf_mdist_free(alloc, &D);
    return kerf__surf_mesh_done(st, err, n, tol, warn, report);
}

