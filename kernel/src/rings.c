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

struct kerf__rings {
    const kerf_allocator *alloc;
    const double *pts;    /* the polygons' points, 2 each */
    const size_t *first;  /* polygon i: points first[i] .. first[i + 1] */
    size_t *chunk_ring;   /* per chunk: its polygon */
    size_t *chunk_k;      /* per chunk: its first edge (edge k joins point k - 1 to k) */
    kerf__boxtree *tree;
    int *w;               /* per polygon: its winding number about the query so far */
    size_t *stamp;        /* per polygon: the last query that listed it in touched */
    size_t *touched;      /* the polygons the query's chunks crossed the ray in */
    size_t ntouched, query;
    const double *q;
};

static size_t chunks_of(size_t m) { return (m + KERF_RINGS_CHUNK - 1) / KERF_RINGS_CHUNK; }

kerf__rings *kerf__rings_new(const double *pts, const size_t *first, size_t n, const kerf_allocator *alloc)
{
    kerf__rings *x = (kerf__rings *)kerf__alloc(alloc, sizeof *x);
    size_t i, nc = 0, c = 0;
    double *boxes;
    if (!x) return NULL;
    memset(x, 0, sizeof *x);
    x->alloc = alloc;
    x->pts = pts;
    x->first = first;
    for (i = 0; i < n; ++i) nc += chunks_of(first[i + 1] - first[i]);
    boxes = (double *)kerf__alloc(alloc, (nc ? nc : 1) * 4 * sizeof(double));
    x->chunk_ring = (size_t *)kerf__alloc(alloc, (nc ? nc : 1) * sizeof(size_t));
    x->chunk_k = (size_t *)kerf__alloc(alloc, (nc ? nc : 1) * sizeof(size_t));
    x->w = (int *)kerf__alloc(alloc, (n ? n : 1) * sizeof(int));
    x->touched = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof(size_t));
    x->stamp = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof(size_t));
    if (boxes && x->chunk_ring && x->chunk_k && x->w && x->touched && x->stamp) {
        memset(x->w, 0, (n ? n : 1) * sizeof(int));
        memset(x->stamp, 0, (n ? n : 1) * sizeof(size_t));
        for (i = 0; i < n; ++i) {
            const double *P = pts + 2 * first[i];
            size_t m = first[i + 1] - first[i], k0, k;
            for (k0 = 0; k0 < m; k0 += KERF_RINGS_CHUNK, ++c) {
                double *b = boxes + 4 * c;
                b[0] = b[1] = DBL_MAX;
                b[2] = b[3] = -DBL_MAX;
                for (k = k0; k < m && k < k0 + KERF_RINGS_CHUNK; ++k) {
                    const double *a = P + 2 * ((k + m - 1) % m), *p = P + 2 * k;
                    b[0] = fmin(b[0], fmin(a[0], p[0]));
                    b[1] = fmin(b[1], fmin(a[1], p[1]));
                    b[2] = fmax(b[2], fmax(a[0], p[0]));
                    b[3] = fmax(b[3], fmax(a[1], p[1]));
                }
                x->chunk_ring[c] = i;
                x->chunk_k[c] = k0;
            }
        }
        x->tree = kerf__boxtree_new(boxes, nc, alloc);
    }
    kerf__free(alloc, boxes);
    if (!x->tree) {
        kerf__rings_free(x);
        return NULL;
    }
    return x;
}

void kerf__rings_free(kerf__rings *x)
{
    if (!x) return;
    kerf__boxtree_free(x->tree);
    kerf__free(x->alloc, x->chunk_ring);
    kerf__free(x->alloc, x->chunk_k);
    kerf__free(x->alloc, x->w);
    kerf__free(x->alloc, x->touched);
    kerf__free(x->alloc, x->stamp);
    kerf__free(x->alloc, x);
}

static int chunk_winds(void *ctx, size_t c)
{
    kerf__rings *x = (kerf__rings *)ctx;
    size_t i = x->chunk_ring[c], m = x->first[i + 1] - x->first[i], k;
    const double *q = x->q, *P = x->pts + 2 * x->first[i];
    int w = 0;
    for (k = x->chunk_k[c]; k < m && k < x->chunk_k[c] + KERF_RINGS_CHUNK; ++k) {
        const double *prev = P + 2 * ((k + m - 1) % m), *p = P + 2 * k;
        if (prev[1] <= q[1]) {
            if (p[1] > q[1] && (p[0] - prev[0]) * (q[1] - prev[1]) - (q[0] - prev[0]) * (p[1] - prev[1]) > 0) ++w;
        } else if (p[1] <= q[1] && (p[0] - prev[0]) * (q[1] - prev[1]) - (q[0] - prev[0]) * (p[1] - prev[1]) < 0) {
            --w;
        }
    }
    if (w != 0) {
        if (x->stamp[i] != x->query) {
            x->stamp[i] = x->query;
            x->touched[x->ntouched++] = i;
        }
        x->w[i] += w;
    }
    return 0;
}

int kerf__rings_parity(kerf__rings *x, const double *q)
{
    double ray[4];
    size_t t;
    int count = 0;
    ray[0] = q[0];
    ray[1] = ray[3] = q[1];
    ray[2] = DBL_MAX;
    x->q = q;
    x->ntouched = 0;
    ++x->query; /* (from 1: a stamp of 0 is no query's) */
    kerf__boxtree_query(x->tree, ray, chunk_winds, x);
    for (t = 0; t < x->ntouched; ++t) {
        size_t i = x->touched[t];
        if (x->w[i] != 0) ++count;
        x->w[i] = 0;
    }
    return count & 1;
}
