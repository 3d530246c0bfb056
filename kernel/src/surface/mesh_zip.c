/* Zipping the cracks of a trimmed offset mesh along its creases.
 *
 * Takes a consistently oriented triangle mesh whose vertices on a cut are
 * flagged, and gives it back with the cracks between cut edges closed.
 * The cut of a self-intersecting offset removes the swallowtail from both
 * sheets; each sheet's cut vertices lie (to the cut's margin) on the same
 * crease in space, but they are different vertices, so the mesh is open
 * along it.  The boundary edges between cut vertices form chains; a crack
 * is two stretches of chain that run along the crease in opposite
 * directions, side A and side B.
 *
 * The crack is closed by merging the two sides (the clip-and-merge of
 * zippered range images), from a vertex both sides share outwards: of the
 * two sides' next vertices the nearer one along the crease comes first,
 * and is put into the other side's edge (the triangle of that edge split
 * in two at it); a next vertex across from the shared one, or two next
 * vertices nearer each other than `snap`, are welded into one.  Either way
 * the two sides then share one more edge, so the merged stretch is closed
 * with no new sliver: every triangle is a piece of one of the sheets' own.
 * A vertex farther than `thin` from the other side's edge cannot be put
 * into it (where the sheets part, as near the end of a crease): there the
 * crack is filled with triangles instead, each turning as its neighbours
 * do and its new edge's midpoint and centroid accepted, until the sides
 * can merge again.  A front starts
 *   - at a bridge: the end of one chain welded to the nearest start of a
 *     chain (a crease from border to border: each sheet's chain ends at the
 *     border), nearest first, when no farther apart than `small` and the
 *     midpoint is accepted;
 *   - at a rung: two closed chains (a closed crease) welded at their
 *     nearest vertices, likewise;
 * and a closed chain no larger than `small` that bounds a hole (the cut
 * about a point-type self-intersection: the offset of a torus through its
 * axis) is filled by its ears, shortest first, each ear's new edge
 * midpoint and centroid accepted. */
#include "mesh_zip.h"

#include <math.h>
#include <string.h>

typedef struct {
    const kerf_allocator *a;
    kerf__zip_mesh *m;
    kerf__zip_accept accept;
    void *ctx;
    uint64_t *ek;  /* open addressing of directed edges: (a << 32 | b) + 1; 0 empty, ~0 deleted */
    uint32_t *et;  /* each edge's triangle */
    size_t ecap, eused;
    long *nxt, *prv; /* the chains: per vertex the next and previous vertex, -1 none */
    double thin, snap, small;
} zipper;

#define EDGE_GONE (~(uint64_t)0)

/* Two next vertices nearer each other than this many `thin` are welded
 * rather than one put into the other's edge: it trades moving a vertex by
 * up to a tenth of the tolerance for no sliver (as KERF_MESH_CUT_SNAP does
 * for the cut itself). */
#define KERF_ZIP_SNAP 0.1
/* A closed chain whose triangles (those joined to it) number at most this
 * bounds an island, not a hole: the cut's crumbs have a few (3 each on the
 * elliptic paraboloid at 1.2, tol 2e-3: filled, each folded shut into a
 * closed pillow); the ring about a point-type self-intersection has as many
 * as its vertices (512 on the torus at 3.5, tol 3e-3). */
#define KERF_ZIP_ISLAND 64

static uint64_t edge_key(uint32_t a, uint32_t b) { return ((uint64_t)a << 32 | b) + 1; }

static size_t edge_hash(const zipper *z, uint64_t k)
{
    uint64_t x = k * 0x9E3779B97F4A7C15ULL;
    return (size_t)(x ^ (x >> 31)) & (z->ecap - 1);
}

/* The triangle of edge a -> b, or -1. */
static long edge_tri(const zipper *z, uint32_t a, uint32_t b)
{
    uint64_t k = edge_key(a, b);
    size_t i = edge_hash(z, k);
    while (z->ek[i]) {
        if (z->ek[i] == k) return (long)z->et[i];
        i = (i + 1) & (z->ecap - 1);
    }
    return -1;
}

static int edge_has(const zipper *z, long a, long b) { return edge_tri(z, (uint32_t)a, (uint32_t)b) >= 0; }

static void edge_del(zipper *z, uint32_t a, uint32_t b)
{
    uint64_t k = edge_key(a, b);
    size_t i = edge_hash(z, k);
    while (z->ek[i]) {
        if (z->ek[i] == k) {
            z->ek[i] = EDGE_GONE;
            return;
        }
        i = (i + 1) & (z->ecap - 1);
    }
}

static int edge_grow(zipper *z)
{
    size_t old = z->ecap, i, cap = old ? 2 * old : 1024;
    uint64_t *k = z->ek;
    uint32_t *t = z->et;
    z->ek = (uint64_t *)kerf__alloc(z->a, cap * sizeof(uint64_t));
    z->et = (uint32_t *)kerf__alloc(z->a, cap * sizeof(uint32_t));
    if (!z->ek || !z->et) {
        kerf__free(z->a, z->ek);
        kerf__free(z->a, z->et);
        z->ek = k;
        z->et = t;
        return -1;
    }
    memset(z->ek, 0, cap * sizeof(uint64_t));
    z->ecap = cap;
    z->eused = 0;
    for (i = 0; i < old; ++i)
        if (k[i] && k[i] != EDGE_GONE) {
            size_t j = edge_hash(z, k[i]);
            while (z->ek[j]) j = (j + 1) & (cap - 1);
            z->ek[j] = k[i];
            z->et[j] = t[i];
            ++z->eused;
        }
    kerf__free(z->a, k);
    kerf__free(z->a, t);
    return 0;
}

/* Edge a -> b is triangle t's (added, or moved to t). */
static int edge_set(zipper *z, uint32_t a, uint32_t b, uint32_t t)
{
    uint64_t k = edge_key(a, b);
    size_t i;
    if (2 * (z->eused + 1) > z->ecap && edge_grow(z) != 0) return -1;
    i = edge_hash(z, k);
    while (z->ek[i] && z->ek[i] != k) i = (i + 1) & (z->ecap - 1);
    if (!z->ek[i]) ++z->eused;
    z->ek[i] = k;
    z->et[i] = t;
    return 0;
}

/* Triangle t := (a, b, c), its edges recorded. */
static int tri_set(zipper *z, size_t t, long a, long b, long c)
{
    uint32_t *T = z->m->tri + 3 * t;
    T[0] = (uint32_t)a;
    T[1] = (uint32_t)b;
    T[2] = (uint32_t)c;
    return edge_set(z, T[0], T[1], (uint32_t)t) || edge_set(z, T[1], T[2], (uint32_t)t) ||
                   edge_set(z, T[2], T[0], (uint32_t)t)
               ? -1
               : 0;
}

static int tri_room(zipper *z)
{
    kerf__zip_mesh *m = z->m;
    if (m->nt == m->cap) {
        size_t nc = m->cap ? 2 * m->cap : 1024;
        uint32_t *t = (uint32_t *)kerf__enlarge(z->a, m->tri, m->nt, nc, 3 * sizeof(uint32_t));
        if (!t) return -1;
        m->tri = t;
        m->cap = nc;
    }
    return 0;
}

static double dist3(const double *p, const double *q)
{
    double x = p[0] - q[0], y = p[1] - q[1], w = p[2] - q[2];
    return sqrt(x * x + y * y + w * w);
}

static int accept_mid(const zipper *z, long a, long b)
{
    const double *X = z->m->xyz;
    double mid[3];
    int k;
    for (k = 0; k < 3; ++k) mid[k] = 0.5 * (X[3 * a + k] + X[3 * b + k]);
    return z->accept(z->ctx, mid);
}

/* Split the triangle of edge a -> b at p, a point near the edge (within
 * z->thin of it, strictly between its ends): (a, b, c) becomes (a, p, c)
 * and (p, b, c).  1 done, 0 p is not near the edge, -1 out of memory. */
static int split(zipper *z, long a, long b, long p)
{
    const double *X = z->m->xyz, *A = X + 3 * a, *B = X + 3 * b, *P = X + 3 * p;
    long t = edge_tri(z, (uint32_t)a, (uint32_t)b), c;
    double ab[3], ap[3], L2 = 0, s = 0, e[3];
    const uint32_t *T;
    int k;
    if (t < 0) return 0;
    for (k = 0; k < 3; ++k) {
        ab[k] = B[k] - A[k];
        ap[k] = P[k] - A[k];
        L2 += ab[k] * ab[k];
        s += ab[k] * ap[k];
    }
    if (!(L2 > 0)) return 0;
    s /= L2;
    if (!(s > 0 && s < 1)) return 0;
    for (k = 0; k < 3; ++k) e[k] = A[k] + s * ab[k];
    if (!(dist3(e, P) <= z->thin)) return 0;
    T = z->m->tri + 3 * t;
    c = (long)(T[0] != (uint32_t)a && T[0] != (uint32_t)b ? T[0] : (T[1] != (uint32_t)a && T[1] != (uint32_t)b ? T[1] : T[2]));
    if (c == p || edge_has(z, a, p) || edge_has(z, p, b) || edge_has(z, p, c) || edge_has(z, c, p)) return 0;
    if (tri_room(z) != 0) return -1;
    edge_del(z, (uint32_t)a, (uint32_t)b);
    if (tri_set(z, (size_t)t, a, p, c) != 0 || tri_set(z, z->m->nt, p, b, c) != 0) return -1;
    ++z->m->nt;
    return 1;
}

/* Take triangle t out (the last one moved into its place). */
static int tri_drop(zipper *z, size_t t)
{
    uint32_t *T = z->m->tri;
    size_t last = z->m->nt - 1;
    int k;
    for (k = 0; k < 3; ++k) edge_del(z, T[3 * t + k], T[3 * t + (k + 1) % 3]);
    if (t != last && tri_set(z, t, (long)T[3 * last], (long)T[3 * last + 1], (long)T[3 * last + 2]) != 0) return -1;
    z->m->nt = last;
    return 0;
}

/* Weld vertex b into a: every triangle of b takes a instead.  Where a and
 * b are the ends of a boundary edge its triangle goes (the edge collapses);
 * not done where another triangle holds both or an edge would be doubled.
 * 1 done, 0 not, -1 out of memory. */
static int weld(zipper *z, long b, long a)
{
    uint32_t *T = z->m->tri;
    long drop = -1;
    size_t t;
    int k;
    if (edge_has(z, a, b) != edge_has(z, b, a)) {
        drop = edge_has(z, a, b) ? edge_tri(z, (uint32_t)a, (uint32_t)b) : edge_tri(z, (uint32_t)b, (uint32_t)a);
    }
    for (t = 0; t < z->m->nt; ++t) {
        const uint32_t *q = T + 3 * t;
        int hb = q[0] == (uint32_t)b || q[1] == (uint32_t)b || q[2] == (uint32_t)b;
        if (!hb || (long)t == drop) continue;
        if (q[0] == (uint32_t)a || q[1] == (uint32_t)a || q[2] == (uint32_t)a) return 0;
        for (k = 0; k < 3; ++k) {
            uint32_t x = q[k], y = q[(k + 1) % 3];
            long e1 = x == (uint32_t)b ? edge_tri(z, (uint32_t)a, y) : -1;
            long e2 = y == (uint32_t)b ? edge_tri(z, x, (uint32_t)a) : -1;
            if ((e1 >= 0 && e1 != drop) || (e2 >= 0 && e2 != drop)) return 0;
        }
    }
    if (drop >= 0 && tri_drop(z, (size_t)drop) != 0) return -1;
    for (t = 0; t < z->m->nt; ++t) {
        uint32_t *q = T + 3 * t;
        if (q[0] != (uint32_t)b && q[1] != (uint32_t)b && q[2] != (uint32_t)b) continue;
        for (k = 0; k < 3; ++k) edge_del(z, q[k], q[(k + 1) % 3]);
        for (k = 0; k < 3; ++k)
            if (q[k] == (uint32_t)b) q[k] = (uint32_t)a;
        if (tri_set(z, t, (long)q[0], (long)q[1], (long)q[2]) != 0) return -1;
    }
    return 1;
}

/* Triangle t's unit normal added to N. */
static void add_normal(const zipper *z, long t, double *N)
{
    const double *X = z->m->xyz;
    const uint32_t *T;
    double e[3], f[3], g[3], L;
    int k;
    if (t < 0) return;
    T = z->m->tri + 3 * t;
    for (k = 0; k < 3; ++k) {
        e[k] = X[3 * T[1] + k] - X[3 * T[0] + k];
        f[k] = X[3 * T[2] + k] - X[3 * T[0] + k];
    }
    g[0] = e[1] * f[2] - e[2] * f[1];
    g[1] = e[2] * f[0] - e[0] * f[2];
    g[2] = e[0] * f[1] - e[1] * f[0];
    L = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (L > 0)
        for (k = 0; k < 3; ++k) N[k] += g[k] / L;
}

/* Whether triangle (v, p, n) may fill the crack: the reverses of its
 * edges v -> p and n -> v are edges (of the triangles it joins), p -> n is
 * not one yet; it has area and turns the way those triangles do; the
 * midpoint of p -> n and its centroid are accepted. */
static int tri_fits(const zipper *z, long v, long p, long n)
{
    const double *X = z->m->xyz, *V = X + 3 * v, *P = X + 3 * p, *Q = X + 3 * n;
    double a[3], b[3], c[3], N[3] = { 0, 0, 0 }, cen[3];
    int k;
    if (p < 0 || n < 0 || p == n || p == v || n == v || edge_has(z, p, n)) return 0;
    for (k = 0; k < 3; ++k) {
        a[k] = P[k] - V[k];
        b[k] = Q[k] - V[k];
        cen[k] = (P[k] + Q[k] + V[k]) / 3;
    }
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
    add_normal(z, edge_tri(z, (uint32_t)p, (uint32_t)v), N);
    add_normal(z, edge_tri(z, (uint32_t)v, (uint32_t)n), N);
    if (!(c[0] * N[0] + c[1] * N[1] + c[2] * N[2] > 0)) return 0;
    return accept_mid(z, p, n) && z->accept(z->ctx, cen);
}

/* Add triangle (v, p, n) between chain links p -> v and v -> n: v leaves
 * the chain, p -> n joins it.  0 or -1. */
static int fill(zipper *z, long v, long p, long n)
{
    if (tri_room(z) != 0 || tri_set(z, z->m->nt, v, p, n) != 0) return -1;
    ++z->m->nt;
    z->prv[v] = z->nxt[v] = -1;
    z->nxt[p] = n;
    z->prv[n] = p;
    return 0;
}

/* One merging step from m, a vertex both sides share (side A goes on by
 * prv, side B by nxt): the nearer next vertex put into the other side's
 * edge, or the two welded.  1 done (*mp the new shared vertex), 0 no step
 * fits, -1 out of memory. */
static int merge_step(zipper *z, long *mp)
{
    const double *X = z->m->xyz;
    long m = *mp, a = z->prv[m], b = z->nxt[m];
    double u[3], la, lb, ta = 0, tb = 0;
    const double *F;
    int r, k;
    /* the two next vertices' places along the crease from m, along
     * the longer step (the shorter may be mostly across the crack) */
    la = dist3(X + 3 * a, X + 3 * m);
    lb = dist3(X + 3 * b, X + 3 * m);
    F = la >= lb ? X + 3 * a : X + 3 * b;
    for (k = 0; k < 3; ++k) u[k] = (F[k] - X[3 * m + k]) / fmax(la, lb);
    for (k = 0; k < 3; ++k) {
        ta += (X[3 * a + k] - X[3 * m + k]) * u[k];
        tb += (X[3 * b + k] - X[3 * m + k]) * u[k];
    }
    /* the first of these that fits */
    if (tb <= z->snap && lb <= z->thin) {
        /* b across from m: welded into it (edge m -> b collapses) */
        long bn = z->nxt[b];
        r = weld(z, b, m);
        if (r < 0) return r;
        if (r) {
            z->prv[b] = z->nxt[b] = -1;
            z->nxt[m] = bn;
            if (bn >= 0) z->prv[bn] = m;
            return 1;
        }
    }
    if (ta <= z->snap && la <= z->thin) {
        long ap = z->prv[a];
        r = weld(z, a, m);
        if (r < 0) return r;
        if (r) {
            z->prv[a] = z->nxt[a] = -1;
            z->prv[m] = ap;
            if (ap >= 0) z->nxt[ap] = m;
            return 1;
        }
    }
    if (dist3(X + 3 * a, X + 3 * b) <= z->snap) {
        /* weld b into a: m -> b becomes m -> a, the reverse of a -> m */
        long bn = z->nxt[b];
        r = weld(z, b, a);
        if (r < 0) return r;
        if (r) {
            z->prv[b] = z->nxt[b] = -1;
            z->prv[m] = z->nxt[m] = -1;
            z->nxt[a] = bn;
            if (bn >= 0) z->prv[bn] = a;
            *mp = a;
            return 1;
        }
    }
    for (k = 0; k < 2; ++k) {
        if ((ta < tb) == (k == 0)) {
            /* a first: into B's edge m -> b, which becomes m -> a -> b */
            r = split(z, m, b, a);
            if (r < 0) return r;
            if (r) {
                z->prv[m] = z->nxt[m] = -1;
                z->nxt[a] = b;
                z->prv[b] = a;
                *mp = a;
                return 1;
            }
        } else {
            /* b first: into A's edge a -> m, which becomes a -> b -> m */
            r = split(z, a, m, b);
            if (r < 0) return r;
            if (r) {
                z->prv[m] = z->nxt[m] = -1;
                z->prv[b] = a;
                z->nxt[a] = b;
                *mp = b;
                return 1;
            }
        }
    }
    return 0;
}

/* Merge the crack from m, a vertex both sides share (side A goes on from
 * m by prv, side B by nxt).  Where no merging step fits (near a tip the
 * two sides part wider than thin), the crack is filled with triangles
 * instead: the wedge a -> m -> b closed, then from the front x -> y (a
 * link across) the next vertex of either side is put into the other
 * side's edge with the triangle between, or (neither fits) a triangle
 * takes the front one vertex along the side whose new edge is the
 * shorter, until the sides are near enough to merge again.  0 or -1. */
static int zip_from(zipper *z, long m)
{
    for (;;) {
        long a = z->prv[m], b = z->nxt[m], x, y;
        int r;
        if (a < 0 || b < 0 || a == b) return 0;
        if (edge_has(z, b, a) && !edge_has(z, a, b)) {
            /* the last hole, a -> m -> b -> a: one triangle closes it */
            if (tri_room(z) != 0 || tri_set(z, z->m->nt, m, a, b) != 0) return -1;
            ++z->m->nt;
            z->prv[m] = z->nxt[m] = z->nxt[a] = z->prv[b] = -1;
            if (z->nxt[b] == a) z->nxt[b] = z->prv[a] = -1;
            return 0;
        }
        r = merge_step(z, &m);
        if (r < 0) return -1;
        if (r) continue;
        if (!tri_fits(z, m, a, b)) return 0;
        if (fill(z, m, a, b) != 0) return -1;
        /* the front a -> b */
        for (x = a, y = b;;) {
            long p = z->prv[x], n = z->nxt[y];
            const double *X = z->m->xyz;
            if (p >= 0 && p != y && n != x && split(z, y, n, p) == 1) {
                /* p into B's y -> n, then (x, p, y) closes x -> y */
                if (tri_room(z) != 0 || tri_set(z, z->m->nt, x, p, y) != 0) return -1;
                ++z->m->nt;
                z->prv[x] = z->nxt[x] = -1;
                z->prv[y] = z->nxt[y] = -1;
                z->nxt[p] = n;
                if (n >= 0) z->prv[n] = p;
                m = p;
                break;
            }
            if (n >= 0 && n != x && p != y && split(z, p, x, n) == 1) {
                /* n into A's p -> x, then (x, n, y) closes x -> y */
                if (tri_room(z) != 0 || tri_set(z, z->m->nt, x, n, y) != 0) return -1;
                ++z->m->nt;
                z->prv[x] = z->nxt[x] = -1;
                z->prv[y] = z->nxt[y] = -1;
                z->prv[n] = p;
                if (p >= 0) z->nxt[p] = n;
                m = n;
                break;
            }
            {
                int okp = p >= 0 && p != y && tri_fits(z, x, p, y);
                int okn = n >= 0 && n != x && tri_fits(z, y, x, n);
                if (okp && okn) {
                    if (dist3(X + 3 * p, X + 3 * y) <= dist3(X + 3 * x, X + 3 * n))
                        okn = 0;
                    else
                        okp = 0;
                }
                if (okp) {
                    if (fill(z, x, p, y) != 0) return -1;
                    x = p;
                } else if (okn) {
                    if (fill(z, y, x, n) != 0) return -1;
                    y = n;
                } else {
                    return 0;
                }
                if (z->nxt[y] == x) {
                    /* closed: the last two links are each other's reverse */
                    z->nxt[x] = z->prv[x] = z->nxt[y] = z->prv[y] = -1;
                    return 0;
                }
            }
        }
    }
}

/* The chains: boundary edges (no reverse) between cut vertices; a vertex
 * on more than one such edge each way is left out (a pinch). */
static void chains(zipper *z, unsigned char *bad)
{
    const kerf__zip_mesh *m = z->m;
    size_t t;
    int e;
    for (t = 0; t < m->nt; ++t)
        for (e = 0; e < 3; ++e) {
            uint32_t a = m->tri[3 * t + e], b = m->tri[3 * t + (e + 1) % 3];
            if (!m->cut[a] || !m->cut[b] || edge_has(z, b, a)) continue;
            if (z->nxt[a] >= 0) bad[a] = 1;
            if (z->prv[b] >= 0) bad[b] = 1;
            z->nxt[a] = (long)b;
            z->prv[b] = (long)a;
        }
    for (t = 0; t < m->nv; ++t) {
        if (bad[t] || (z->nxt[t] >= 0 && bad[z->nxt[t]])) z->nxt[t] = -1;
        if (bad[t] || (z->prv[t] >= 0 && bad[z->prv[t]])) z->prv[t] = -1;
    }
}

typedef struct {
    double key;
    long i, j;
} pair;

/* Sort pairs by key (insertion sort: a handful of chain ends). */
static void pairs_sort(pair *P, size_t n)
{
    size_t i, j;
    for (i = 1; i < n; ++i) {
        pair x = P[i];
        for (j = i; j > 0 && P[j - 1].key > x.key; --j) P[j] = P[j - 1];
        P[j] = x;
    }
}

/* Weld the end of each chain to the nearest start of a chain (another, or
 * its own), nearest pairs first, and merge from each.  0 or -1. */
static int bridges(zipper *z)
{
    const double *X = z->m->xyz;
    size_t nv = z->m->nv, i, j, ne = 0, ns = 0, np = 0;
    long *ends, *starts;
    pair *P;
    int r = 0;
    for (i = 0; i < nv; ++i) {
        ne += z->prv[i] >= 0 && z->nxt[i] < 0;
        ns += z->nxt[i] >= 0 && z->prv[i] < 0;
    }
    if (!ne || !ns) return 0;
    ends = (long *)kerf__alloc(z->a, ne * sizeof(long));
    starts = (long *)kerf__alloc(z->a, ns * sizeof(long));
    P = (pair *)kerf__alloc(z->a, ne * ns * sizeof(pair));
    if (!ends || !starts || !P) {
        r = -1;
        goto out;
    }
    ne = ns = 0;
    for (i = 0; i < nv; ++i) {
        if (z->prv[i] >= 0 && z->nxt[i] < 0) ends[ne++] = (long)i;
        if (z->nxt[i] >= 0 && z->prv[i] < 0) starts[ns++] = (long)i;
    }
    for (i = 0; i < ne; ++i)
        for (j = 0; j < ns; ++j) {
            long e = ends[i], s = starts[j];
            double L = dist3(X + 3 * e, X + 3 * s);
            if (s == e || z->prv[e] == s || !(L <= z->small) || !accept_mid(z, e, s)) continue;
            P[np].key = L;
            P[np].i = e;
            P[np].j = s;
            ++np;
        }
    pairs_sort(P, np);
    for (i = 0; i < np && r == 0; ++i) {
        long e = P[i].i, s = P[i].j, sn = z->nxt[s];
        if (z->nxt[e] >= 0 || z->prv[s] >= 0 || z->prv[e] < 0 || sn < 0) continue;
        r = weld(z, s, e);
        if (r <= 0) continue;
        z->nxt[s] = -1;
        z->nxt[e] = sn;
        z->prv[sn] = e;
        r = zip_from(z, e);
    }
out:
    kerf__free(z->a, ends);
    kerf__free(z->a, starts);
    kerf__free(z->a, P);
    return r < 0 ? -1 : 0;
}

/* The closed chains left (at most cap): each one's first vertex and its
 * extent (the largest coordinate range) in ext. */
static size_t cycles(zipper *z, long *first, unsigned char *seen, double *ext, size_t cap)
{
    const double *X = z->m->xyz;
    size_t v, n = 0;
    memset(seen, 0, z->m->nv);
    for (v = 0; v < z->m->nv && n < cap; ++v) {
        long x = (long)v;
        double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
        int k;
        if (seen[v] || z->nxt[v] < 0) continue;
        do {
            seen[x] = 1;
            for (k = 0; k < 3; ++k) {
                lo[k] = fmin(lo[k], X[3 * x + k]);
                hi[k] = fmax(hi[k], X[3 * x + k]);
            }
            x = z->nxt[x];
        } while (x >= 0 && x != (long)v && !seen[x]);
        if (x != (long)v) continue;
        first[n] = (long)v;
        ext[n] = fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
        ++n;
    }
    return n;
}

/* Vertex x's ear on a ring (triangle (x, prv, nxt)): |prv - nxt|, or
 * HUGE_VAL where it may not be clipped (the new edge there already, of no
 * area, or its new edge's midpoint or centroid not accepted).  No normal's
 * test: a ring's cut vertices lie about the point within the cut's
 * margin, some of them past it, where the offset's normal has turned. */
static double ring_ear(const zipper *z, long x)
{
    const double *X = z->m->xyz;
    long p = z->prv[x], n = z->nxt[x];
    double a[3], b[3], c[3], cen[3];
    int k;
    if (p < 0 || n < 0 || p == n || edge_has(z, p, n)) return HUGE_VAL;
    for (k = 0; k < 3; ++k) {
        a[k] = X[3 * p + k] - X[3 * x + k];
        b[k] = X[3 * n + k] - X[3 * x + k];
        cen[k] = (X[3 * p + k] + X[3 * n + k] + X[3 * x + k]) / 3;
    }
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
    if (!(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] > 0)) return HUGE_VAL;
    if (!accept_mid(z, p, n) || !z->accept(z->ctx, cen)) return HUGE_VAL;
    return dist3(X + 3 * p, X + 3 * n);
}

/* Clip the ring's ear at x: triangle (x, p, n), whose edges x -> p and
 * n -> x reverse the chain's; p -> n joins the chain unless its reverse is
 * an edge (the ring is closed).  1 closed, 0 not, -1 out of memory. */
static int ring_clip(zipper *z, long x)
{
    long p = z->prv[x], n = z->nxt[x];
    if (tri_room(z) != 0 || tri_set(z, z->m->nt, x, p, n) != 0) return -1;
    ++z->m->nt;
    z->prv[x] = z->nxt[x] = -1;
    if (edge_has(z, n, p)) {
        z->nxt[p] = z->prv[n] = -1;
        if (z->nxt[n] == p) z->nxt[n] = z->prv[p] = -1;
        return 1;
    }
    z->nxt[p] = n;
    z->prv[n] = p;
    return 0;
}

/* Whether the closed chain through v bounds a hole, not an island: the
 * triangles joined to its first edge are more than KERF_ZIP_ISLAND (a
 * crumb of the sheet that the cut left whole, whose one boundary the chain
 * is, has a few; filling it would fold it shut).  0, 1, or -1 out of
 * memory. */
static int ring_is_hole(const zipper *z, long v)
{
    long queue[KERF_ZIP_ISLAND + 1], n = 0, h = 0, t0 = edge_tri(z, (uint32_t)v, (uint32_t)z->nxt[v]);
    int k;
    if (t0 < 0) return 0;
    queue[n++] = t0;
    while (h < n && n <= KERF_ZIP_ISLAND) {
        const uint32_t *T = z->m->tri + 3 * queue[h++];
        for (k = 0; k < 3 && n <= KERF_ZIP_ISLAND; ++k) {
            long o = edge_tri(z, T[(k + 1) % 3], T[k]), q;
            int seen = 0;
            if (o < 0) continue;
            for (q = 0; q < n && !seen; ++q) seen = queue[q] == o;
            if (!seen) queue[n++] = o;
        }
    }
    return n > KERF_ZIP_ISLAND;
}

/* Fill the closed chain through v by its ears, shortest acceptable first
 * (each vertex's ear kept in key[], only the clipped vertex's neighbours'
 * measured again), if it bounds a hole.  0 or -1. */
static int fill_ring(zipper *z, long v, double *key)
{
    long x = v;
    if (!ring_is_hole(z, v)) return 0;
    do {
        key[x] = ring_ear(z, x);
        x = z->nxt[x];
    } while (x >= 0 && x != v);
    for (;;) {
        long best = -1, p, n;
        double bk = HUGE_VAL;
        int r;
        if (z->nxt[v] < 0) return 0;
        x = v;
        do {
            if (key[x] < bk) {
                bk = key[x];
                best = x;
            }
            x = z->nxt[x];
        } while (x >= 0 && x != v);
        if (best < 0) return 0;
        if (best == v) v = z->nxt[v];
        p = z->prv[best];
        n = z->nxt[best];
        r = ring_clip(z, best);
        if (r != 0) return r < 0 ? -1 : 0;
        key[p] = ring_ear(z, p);
        key[n] = ring_ear(z, n);
    }
}

/* The nearest vertices of closed chains i0 and j0 (from their first
 * vertices): *a, *b and their distance. */
static double nearest_pair(const zipper *z, long i0, long j0, long *a, long *b)
{
    const double *X = z->m->xyz;
    double best = HUGE_VAL;
    long x = i0, y;
    do {
        y = j0;
        do {
            double L = dist3(X + 3 * x, X + 3 * y);
            if (L < best) {
                best = L;
                *a = x;
                *b = y;
            }
            y = z->nxt[y];
        } while (y >= 0 && y != j0);
        x = z->nxt[x];
    } while (x >= 0 && x != i0);
    return best;
}

/* The closed chains: small ones filled; the others welded in pairs at
 * their nearest vertices (nearest pairs first: the two sides of a closed
 * crease) and merged from there.  (One left unpaired is a slit: the
 * crease of a swallowtail within the sheet, both of its ends tips, where
 * the sheets cross at a small angle and the cut's margin parts them wider
 * than thin: left open.)  0 or -1. */
static int rings(zipper *z)
{
    size_t nv = z->m->nv, nc, i, j, np = 0, cap = 64;
    long *first = (long *)kerf__alloc(z->a, cap * sizeof(long));
    unsigned char *seen = (unsigned char *)kerf__alloc(z->a, nv + 1);
    double *ext = (double *)kerf__alloc(z->a, cap * sizeof(double));
    double *key = (double *)kerf__alloc(z->a, (nv + 1) * sizeof(double));
    pair *P = (pair *)kerf__alloc(z->a, cap * cap * sizeof(pair));
    int r = 0;
    if (!first || !seen || !ext || !key || !P) {
        r = -1;
        goto out;
    }
    nc = cycles(z, first, seen, ext, cap);
    for (i = 0; i < nc && r == 0; ++i)
        if (ext[i] <= z->small) r = fill_ring(z, first[i], key);
    for (i = 0; i < nc; ++i)
        for (j = i + 1; j < nc; ++j) {
            long a = -1, b = -1;
            double L;
            if (ext[i] <= z->small || ext[j] <= z->small) continue;
            L = nearest_pair(z, first[i], first[j], &a, &b);
            if (a < 0 || !(L <= z->small) || !accept_mid(z, a, b)) continue;
            P[np].key = L;
            P[np].i = a;
            P[np].j = b;
            ++np;
        }
    pairs_sort(P, np);
    for (i = 0; i < np && r == 0; ++i) {
        long a = P[i].i, b = P[i].j, bn = z->nxt[b];
        if (z->prv[a] < 0 || z->prv[b] < 0 || bn < 0) continue;
        /* weld b into a: A's links through a stay, B goes on from a by b's successor */
        r = weld(z, b, a);
        if (r <= 0) continue;
        z->nxt[z->prv[b]] = -1; /* (B's link into b is where its side ends: its front is a's other side) */
        z->prv[b] = z->nxt[b] = -1;
        z->nxt[a] = bn;
        z->prv[bn] = a;
        r = zip_from(z, a);
    }
out:
    kerf__free(z->a, first);
    kerf__free(z->a, seen);
    kerf__free(z->a, ext);
    kerf__free(z->a, key);
    kerf__free(z->a, P);
    return r < 0 ? -1 : 0;
}

int kerf__mesh_zip(const kerf_allocator *a, kerf__zip_mesh *m, double thin, double small, kerf__zip_accept accept,
                   void *ctx)
{
    zipper z;
    unsigned char *bad = NULL;
    size_t i;
    int r = -1;
    memset(&z, 0, sizeof z);
    z.a = a;
    z.m = m;
    z.accept = accept;
    z.ctx = ctx;
    z.thin = thin;
    z.snap = KERF_ZIP_SNAP * thin;
    z.small = small;
    z.nxt = (long *)kerf__alloc(a, (m->nv + 1) * sizeof(long));
    z.prv = (long *)kerf__alloc(a, (m->nv + 1) * sizeof(long));
    bad = (unsigned char *)kerf__alloc(a, m->nv + 1);
    if (!z.nxt || !z.prv || !bad) goto out;
    for (i = 0; i < m->nv; ++i) {
        z.nxt[i] = z.prv[i] = -1;
        bad[i] = 0;
    }
    for (i = 0; i < m->nt; ++i)
        if (tri_set(&z, i, (long)m->tri[3 * i], (long)m->tri[3 * i + 1], (long)m->tri[3 * i + 2])) goto out;
    chains(&z, bad);
    if (bridges(&z) != 0) goto out;
    /* the chains as the fronts left them (a front that stopped leaves its
     * links as they were): found again for the closed ones */
    for (i = 0; i < m->nv; ++i) {
        z.nxt[i] = z.prv[i] = -1;
        bad[i] = 0;
    }
    chains(&z, bad);
    if (rings(&z) != 0) goto out;
    r = 0;
out:
    kerf__free(a, z.ek);
    kerf__free(a, z.et);
    kerf__free(a, z.nxt);
    kerf__free(a, z.prv);
    kerf__free(a, bad);
    return r;
}

int kerf__mesh_boundary(const kerf_allocator *a, const uint32_t *tri, size_t nt, size_t nv, unsigned char *out)
{
    zipper z;
    size_t i;
    memset(&z, 0, sizeof z);
    z.a = a;
    memset(out, 0, nv);
    for (i = 0; i < 3 * nt; ++i)
        if (edge_set(&z, tri[i], tri[i % 3 == 2 ? i - 2 : i + 1], (uint32_t)(i / 3)) != 0) {
            kerf__free(a, z.ek);
            kerf__free(a, z.et);
            return -1;
        }
    for (i = 0; i < 3 * nt; ++i) {
        uint32_t x = tri[i], y = tri[i % 3 == 2 ? i - 2 : i + 1];
        if (!edge_has(&z, (long)y, (long)x)) out[x] = out[y] = 1;
    }
    kerf__free(a, z.ek);
    kerf__free(a, z.et);
    return 0;
}
