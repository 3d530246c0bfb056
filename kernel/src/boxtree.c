/*
 * boxtree.c - a static R-tree over axis-aligned boxes (sort-tile-recursive
 * packing), for the candidate searches of the trimming: which raw pieces
 * come near which, which input segments lie near a point.
 *
 * The leaves are the boxes in a top-down sort-tile order: the boxes of a
 * subtree are sorted by their centres along the longer side of the centres'
 * extent and cut into KERF_BOXTREE_FAN runs, one per child subtree, each
 * ordered in turn.  Each level above groups KERF_BOXTREE_FAN consecutive
 * nodes of the one below (the runs are whole subtrees, so the groups are
 * the runs).  A query walks down from the root into every node whose box
 * overlaps the query box: for boxes of like size, O(log n + hits) in any
 * layout.  (Bottom-up STR slices by x first: a column of 1 000 stars made
 * every slice as tall as the column, and a point query walked into all 43
 * of them; a sweep over x visits every box sharing the query's x-range.)
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

/* Children per node: 8 keeps the tree shallow (5 levels for 32 768 boxes)
 * and a node's box test cheap against the up to 8 child tests it saves. */
#define KERF_BOXTREE_FAN 8

struct kerf__boxtree {
    const kerf_allocator *alloc;
    size_t n, levels;
    size_t *order;    /* leaf k holds box order[k] */
    double *box;      /* all nodes' boxes, level 0 (the leaves) first, 4 each */
    size_t start[40]; /* first node of each level in box[] */
    size_t count[40]; /* nodes per level */
};

/* A leaf's sort key (its centre along the axis of the split) and its box. */
typedef struct {
    double key;
    size_t id;
} keyed;

static double centre(const double *boxes, size_t id, int axis)
{
    return boxes[4 * id + axis] + boxes[4 * id + axis + 2];
}

/* The total order of the splits: by key, ties by id (the tree is the same
 * whatever order the boxes came in with equal centres). */
static int before(const keyed *a, const keyed *b)
{
    return a->key < b->key || (a->key == b->key && a->id < b->id);
}

static int cmp_keyed(const void *x, const void *y)
{
    const keyed *a = (const keyed *)x, *b = (const keyed *)y;
    return before(a, b) ? -1 : (before(b, a) ? 1 : 0);
}

static void swap_keyed(keyed *a, keyed *b)
{
    keyed t = *a;
    *a = *b;
    *b = t;
}

/* Rearrange v[0..n) so that v[k] is where sorting puts it, the ones before
 * it no later and the ones after no earlier (quickselect, median-of-three
 * pivots: O(n) expected).  After 2 log2(n) + 8 rounds a sort finishes it
 * (O(n log n) whatever the keys). */
static void select_kth(keyed *v, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1, rounds = 8;
    for (size_t m = n; m > 1; m >>= 1) rounds += 2;
    while (hi > lo) {
        size_t mid = lo + (hi - lo) / 2, i, j;
        keyed pivot;
        if (rounds-- == 0) {
            qsort(v + lo, hi - lo + 1, sizeof *v, cmp_keyed);
            return;
        }
        if (before(&v[mid], &v[lo])) swap_keyed(&v[mid], &v[lo]);
        if (before(&v[hi], &v[lo])) swap_keyed(&v[hi], &v[lo]);
        if (before(&v[hi], &v[mid])) swap_keyed(&v[hi], &v[mid]);
        pivot = v[mid];
        i = lo;
        j = hi;
        while (i <= j) {
            while (before(&v[i], &pivot)) ++i;
            while (before(&pivot, &v[j])) --j;
            if (i <= j) {
                swap_keyed(&v[i], &v[j]);
                ++i;
                if (j == 0) break;
                --j;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            return;
    }
}

/* The axis along which the centres of boxes a[0..n) spread the most. */
static int longer_axis(const size_t *a, size_t n, const double *boxes)
{
    double lo[2] = { HUGE_VAL, HUGE_VAL }, hi[2] = { -HUGE_VAL, -HUGE_VAL };
    size_t i;
    int k;
    for (i = 0; i < n; ++i)
        for (k = 0; k < 2; ++k) {
            double v = centre(boxes, a[i], k);
            if (v < lo[k]) lo[k] = v;
            if (v > hi[k]) hi[k] = v;
        }
    return hi[1] - lo[1] > hi[0] - lo[0];
}

/* Order the n leaves a[] of one subtree: split along the longer axis of
 * their centres into runs of the child subtrees' size (the smallest power
 * of KERF_BOXTREE_FAN of which FAN runs hold n; all runs full but the
 * last, so every run starts where a node of the level below starts), each
 * run ordered alike.  A run needs only its members, not
 * their order: the splits are selections, O(n) each, O(n log n) in all. */
static void tile_order(size_t *a, keyed *tmp, size_t n, const double *boxes)
{
    size_t child = 1, s, i;
    int axis;
    if (n <= KERF_BOXTREE_FAN) return; /* one group: its order does not matter */
    while (child * KERF_BOXTREE_FAN < n) child *= KERF_BOXTREE_FAN;
    axis = longer_axis(a, n, boxes);
    for (i = 0; i < n; ++i) {
        tmp[i].key = centre(boxes, a[i], axis);
        tmp[i].id = a[i];
    }
    for (s = child; s < n; s += child) select_kth(tmp + s - child, n - (s - child), child);
    for (i = 0; i < n; ++i) a[i] = tmp[i].id;
    for (s = 0; s < n; s += child) tile_order(a + s, tmp, n - s < child ? n - s : child, boxes);
}

kerf__boxtree *kerf__boxtree_new(const double *boxes, size_t n, const kerf_allocator *alloc)
{
    kerf__boxtree *t = (kerf__boxtree *)kerf__alloc(alloc, sizeof *t);
    keyed *tmp = NULL;
    size_t total = 0, m, i, lv;
    if (!t) return NULL;
    memset(t, 0, sizeof *t);
    t->alloc = alloc;
    t->n = n;
    for (m = n ? n : 1, lv = 0;; m = (m + KERF_BOXTREE_FAN - 1) / KERF_BOXTREE_FAN, ++lv) {
        t->count[lv] = m;
        t->start[lv] = total;
        total += m;
        if (m == 1) break;
    }
    t->levels = lv + 1;
    t->order = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof(size_t));
    t->box = (double *)kerf__alloc(alloc, 4 * total * sizeof(double));
    tmp = (keyed *)kerf__alloc(alloc, (n ? n : 1) * sizeof(keyed));
    if (!t->order || !t->box || !tmp) {
        kerf__free(alloc, tmp);
        kerf__boxtree_free(t);
        return NULL;
    }
    for (i = 0; i < n; ++i) t->order[i] = i;
    tile_order(t->order, tmp, n, boxes);
    kerf__free(alloc, tmp);
    if (n == 0) {
        /* an empty tree: a root that overlaps nothing */
        t->box[0] = t->box[1] = HUGE_VAL;
        t->box[2] = t->box[3] = -HUGE_VAL;
    }
    for (i = 0; i < n; ++i) memcpy(t->box + 4 * i, boxes + 4 * t->order[i], 4 * sizeof(double));
    for (lv = 1; lv < t->levels; ++lv) {
        const double *below = t->box + 4 * t->start[lv - 1];
        double *here = t->box + 4 * t->start[lv];
        size_t k, q;
        for (k = 0; k < t->count[lv]; ++k) {
            double *b = here + 4 * k;
            size_t first = k * KERF_BOXTREE_FAN, last = first + KERF_BOXTREE_FAN;
            if (last > t->count[lv - 1]) last = t->count[lv - 1];
            memcpy(b, below + 4 * first, 4 * sizeof(double));
            for (q = first + 1; q < last; ++q) {
                b[0] = fmin(b[0], below[4 * q]);
                b[1] = fmin(b[1], below[4 * q + 1]);
                b[2] = fmax(b[2], below[4 * q + 2]);
                b[3] = fmax(b[3], below[4 * q + 3]);
            }
        }
    }
    return t;
}

void kerf__boxtree_free(kerf__boxtree *t)
{
    if (!t) return;
    kerf__free(t->alloc, t->order);
    kerf__free(t->alloc, t->box);
    kerf__free(t->alloc, t);
}

static int overlaps(const double *a, const double *q)
{
    return a[0] <= q[2] && q[0] <= a[2] && a[1] <= q[3] && q[1] <= a[3];
}

/* The node tests of the walks: a box query, a disc, a ray. */
typedef struct {
    const double *q; /* box: the query box; disc: the centre; ray: its origin */
    double r;        /* disc: the radius */
    double dir[2];   /* ray: its direction (unit) */
    double tmin;     /* ray: where it starts along dir (may be < 0) */
    double tmax;     /* ray: where it ends (HUGE_VAL: never) */
    int kind;        /* 0 box, 1 disc, 2 ray */
} probe;

static int ray_meets(const double *a, const probe *pr)
{
    double lo = pr->tmin, hi = pr->tmax;
    int k;
    for (k = 0; k < 2; ++k) {
        double o = pr->q[k], d = pr->dir[k];
        if (d == 0.0) {
            if (o < a[k] || o > a[k + 2]) return 0;
        } else {
            double t0 = (a[k] - o) / d, t1 = (a[k + 2] - o) / d;
            if (t0 > t1) {
                double t = t0;
                t0 = t1;
                t1 = t;
            }
            if (t0 > lo) lo = t0;
            if (t1 < hi) hi = t1;
            if (lo > hi) return 0;
        }
    }
    return 1;
}

static int passes(const double *a, const probe *pr)
{
    if (pr->kind == 0) return overlaps(a, pr->q);
    if (pr->kind == 1) {
        /* (comparisons, not fmax: libm's is a call on the hottest test) */
        double x = pr->q[0], y = pr->q[1];
        double dx = x < a[0] ? a[0] - x : (x > a[2] ? x - a[2] : 0.0);
        double dy = y < a[1] ? a[1] - y : (y > a[3] ? y - a[3] : 0.0);
        return dx * dx + dy * dy < pr->r * pr->r;
    }
    return ray_meets(a, pr);
}

/* Every leaf whose box passes the probe, walking only into nodes that do. */
static int walk(const kerf__boxtree *t, const probe *pr, int (*fn)(void *ctx, size_t id), void *ctx)
{
    /* (level, node) pairs still to visit: at most FAN per level */
    size_t stack_lv[40 * KERF_BOXTREE_FAN], stack_k[40 * KERF_BOXTREE_FAN], top = 0;
    if (t->n == 0) return 0;
    stack_lv[top] = t->levels - 1;
    stack_k[top++] = 0;
    while (top > 0) {
        size_t lv = stack_lv[--top], k = stack_k[top], first, last, c;
        if (!passes(t->box + 4 * (t->start[lv] + k), pr)) continue;
        if (lv == 0) {
            int res = fn(ctx, t->order[k]);
            if (res) return res;
            continue;
        }
        first = k * KERF_BOXTREE_FAN;
        last = first + KERF_BOXTREE_FAN;
        if (last > t->count[lv - 1]) last = t->count[lv - 1];
        for (c = last; c > first; --c) {
            stack_lv[top] = lv - 1;
            stack_k[top++] = c - 1;
        }
    }
    return 0;
}

int kerf__boxtree_query(const kerf__boxtree *t, const double *q, int (*fn)(void *ctx, size_t id), void *ctx)
{
    probe pr;
    memset(&pr, 0, sizeof pr);
    pr.q = q;
    return walk(t, &pr, fn, ctx);
}

int kerf__boxtree_near(const kerf__boxtree *t, const double *p, double r, int (*fn)(void *ctx, size_t id), void *ctx)
{
    probe pr;
    if (!(r > 0)) return 0;
    memset(&pr, 0, sizeof pr);
    pr.q = p;
    pr.r = r;
    pr.kind = 1;
    return walk(t, &pr, fn, ctx);
}

int kerf__boxtree_ray(const kerf__boxtree *t, const double *p, const double *dir, double tmin, double tmax,
                      int (*fn)(void *ctx, size_t id), void *ctx)
{
    probe pr;
    memset(&pr, 0, sizeof pr);
    pr.q = p;
    pr.dir[0] = dir[0];
    pr.dir[1] = dir[1];
    pr.tmin = tmin;
    pr.tmax = tmax;
    pr.kind = 2;
    return walk(t, &pr, fn, ctx);
}

typedef struct {
    size_t i, count, *out;
} after_ctx;

static int after_hit(void *ctx, size_t j)
{
    after_ctx *a = (after_ctx *)ctx;
    if (j > a->i) a->out[a->count++] = j;
    return 0;
}

static int cmp_id(const void *x, const void *y)
{
    size_t a = *(const size_t *)x, b = *(const size_t *)y;
    return a < b ? -1 : a > b;
}

size_t kerf__boxtree_after(const kerf__boxtree *t, const double *q, size_t i, size_t *out)
{
    after_ctx a;
    a.i = i;
    a.count = 0;
    a.out = out;
    kerf__boxtree_query(t, q, after_hit, &a);
    if (a.count > 1) qsort(out, a.count, sizeof *out, cmp_id);
    return a.count;
}

void kerf__box_grown(const double *b, double g, double *out)
{
    out[0] = b[0] - g;
    out[1] = b[1] - g;
    out[2] = b[2] + g;
    out[3] = b[3] + g;
}

void kerf__box_about(const double *p, double r, double *out)
{
    out[0] = p[0] - r;
    out[1] = p[1] - r;
    out[2] = p[0] + r;
    out[3] = p[1] + r;
}
