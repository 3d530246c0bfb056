/*
 * rings.c - how many of a set of closed polygons wind about a point, by a
 * box tree of their edges in chunks: the side test of the trimming asks it
 * once per raw piece, and a single polygon of 100 000 edges made a test
 * that visits every edge of every polygon whose box holds the point
 * quadratic (34 s for a 100 000-gon's offset).
 *
 * The winding number of polygon P about q counts the edges crossing the
 * horizontal line through q to the right of q (upward +1, downward -1;
 * the classic crossing rule with the half-open y test, so a vertex on the
 * line counts once).  Only edges whose box meets the ray from q to +x can
 * cross it there, so the edges are grouped in chunks of KERF_RINGS_CHUNK
 * consecutive ones, each chunk's box goes into a kerf__boxtree, and a query
 * walks the chunks the ray meets: O(log n + the ray's chunks) per point,
 * with the same arithmetic per edge as the plain loop, so the same answer.
 */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

/* Edges per chunk: a chunk the ray meets costs this many edge tests, a
 * chunk fewer costs one box more in the tree; 32 keeps the tree at 1/32 of
 * the edges and a query's edge tests to a few chunks' worth. */
#define KERF_RINGS_CHUNK 32
/* Polygons of at most this many chunks are scanned whole, without a tree
 * of their own (256 edges: a tree's walk costs about as much). */
#define KERF_RINGS_SMALL 8

struct kerf__rings {
    const kerf_allocator *alloc;
    const double *pts;    /* the polygons' points, 2 each */
    const size_t *first;  /* polygon i: points first[i] .. first[i + 1] */
    size_t n;
    kerf__boxtree *rings; /* the polygons' boxes */
    kerf__boxtree **tree; /* per polygon: a tree of its chunks, or NULL (scanned whole) */
    int w;                /* the query's: the winding number so far of the polygon in hand */
    size_t ring, count;   /* the polygon in hand; how many polygons wind about q */
    const double *q;
};

static size_t chunks_of(size_t m) { return (m + KERF_RINGS_CHUNK - 1) / KERF_RINGS_CHUNK; }

/* The box of polygon P's edges k0 .. k1 - 1 (edge k joins point k - 1 to k). */
static void edges_box(const double *P, size_t m, size_t k0, size_t k1, double *b)
{
    size_t k;
    b[0] = b[1] = DBL_MAX;
    b[2] = b[3] = -DBL_MAX;
    for (k = k0; k < k1; ++k) {
        const double *a = P + 2 * ((k + m - 1) % m), *p = P + 2 * k;
        b[0] = fmin(b[0], fmin(a[0], p[0]));
        b[1] = fmin(b[1], fmin(a[1], p[1]));
        b[2] = fmax(b[2], fmax(a[0], p[0]));
        b[3] = fmax(b[3], fmax(a[1], p[1]));
    }
}

kerf__rings *kerf__rings_new(const double *pts, const size_t *first, size_t n, const kerf_allocator *alloc)
{
    kerf__rings *x = (kerf__rings *)kerf__alloc(alloc, sizeof *x);
    size_t i, c, nc, cap = KERF_RINGS_SMALL + 1;
    double *boxes, *cb;
    int fail = 0;
    if (!x) return NULL;
    memset(x, 0, sizeof *x);
    x->alloc = alloc;
    x->pts = pts;
    x->first = first;
    x->n = n;
    for (i = 0; i < n; ++i)
        if (chunks_of(first[i + 1] - first[i]) > cap) cap = chunks_of(first[i + 1] - first[i]);
    boxes = (double *)kerf__alloc(alloc, (n ? n : 1) * 4 * sizeof(double));
    cb = (double *)kerf__alloc(alloc, cap * 4 * sizeof(double));
    x->tree = (kerf__boxtree **)kerf__alloc(alloc, (n ? n : 1) * sizeof *x->tree);
    if (!boxes || !cb || !x->tree) fail = 1;
    if (x->tree) memset(x->tree, 0, (n ? n : 1) * sizeof *x->tree);
    for (i = 0; i < n && !fail; ++i) {
        const double *P = pts + 2 * first[i];
        size_t m = first[i + 1] - first[i];
        edges_box(P, m, 0, m, boxes + 4 * i);
        nc = chunks_of(m);
        if (nc <= KERF_RINGS_SMALL) continue;
        for (c = 0; c < nc; ++c)
            edges_box(P, m, c * KERF_RINGS_CHUNK, c * KERF_RINGS_CHUNK + KERF_RINGS_CHUNK < m ? c * KERF_RINGS_CHUNK + KERF_RINGS_CHUNK : m,
                      cb + 4 * c);
        x->tree[i] = kerf__boxtree_new(cb, nc, alloc);
        if (!x->tree[i]) fail = 1;
    }
    if (!fail) x->rings = kerf__boxtree_new(boxes, n, alloc);
    kerf__free(alloc, boxes);
    kerf__free(alloc, cb);
    if (fail || !x->rings) {
        kerf__rings_free(x);
        return NULL;
    }
    return x;
}

void kerf__rings_free(kerf__rings *x)
{
    size_t i;
    if (!x) return;
    kerf__boxtree_free(x->rings);
    for (i = 0; x->tree && i < x->n; ++i) kerf__boxtree_free(x->tree[i]);
    kerf__free(x->alloc, x->tree);
    kerf__free(x->alloc, x);
}

/* The crossings of the ray from q by edges k0 .. k1 - 1 of the polygon in hand. */
static int edges_wind(const kerf__rings *x, size_t k0, size_t k1)
{
    size_t i = x->ring, m = x->first[i + 1] - x->first[i], k;
    const double *q = x->q, *P = x->pts + 2 * x->first[i];
    int w = 0;
    for (k = k0; k < k1 && k < m; ++k) {
        const double *prev = P + 2 * ((k + m - 1) % m), *p = P + 2 * k;
        if (prev[1] <= q[1]) {
            if (p[1] > q[1] && (p[0] - prev[0]) * (q[1] - prev[1]) - (q[0] - prev[0]) * (p[1] - prev[1]) > 0) ++w;
        } else if (p[1] <= q[1] && (p[0] - prev[0]) * (q[1] - prev[1]) - (q[0] - prev[0]) * (p[1] - prev[1]) < 0) {
            --w;
        }
    }
    return w;
}

static int chunk_winds(void *ctx, size_t c)
{
    kerf__rings *x = (kerf__rings *)ctx;
    x->w += edges_wind(x, c * KERF_RINGS_CHUNK, c * KERF_RINGS_CHUNK + KERF_RINGS_CHUNK);
    return 0;
}

static int ring_winds(void *ctx, size_t i)
{
    kerf__rings *x = (kerf__rings *)ctx;
    x->ring = i;
    x->w = 0;
    if (x->tree[i]) {
        double ray[4];
        ray[0] = x->q[0];
        ray[1] = ray[3] = x->q[1];
        ray[2] = DBL_MAX;
        kerf__boxtree_query(x->tree[i], ray, chunk_winds, x);
    } else {
        x->w = edges_wind(x, 0, x->first[i + 1] - x->first[i]);
    }
    if (x->w != 0) ++x->count;
    return 0;
}

int kerf__rings_parity(kerf__rings *x, const double *q)
{
    double box[4];
    box[0] = box[2] = q[0];
    box[1] = box[3] = q[1];
    x->q = q;
    x->count = 0;
    kerf__boxtree_query(x->rings, box, ring_winds, x);
    return (int)(x->count & 1);
}
