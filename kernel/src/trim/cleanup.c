/*
 * trim/cleanup.c - the clean-up of the assembled loops: duplicates and
 * slivers on other loops, loops on the wrong side of the input, misoriented
 * loops, and left-overs inside another part's band.
 *
 * Takes the chained region; gives kerf_region_offset its result (trimming.md,
 * "Clean-up").
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "trim_internal.h"

/* Samples per segment testing a left-over open chain or sliver for lying on
 * the other loops (drop_duplicates), and what makes a closed loop a sliver:
 * mean width below KERF_TRIM_SLIVER tol, every sample within
 * KERF_TRIM_SLIVER_NEAR tol of the other loops. */
#define KERF_TRIM_DUP_SAMPLES 8
#define KERF_TRIM_SLIVER 1.0
#define KERF_TRIM_SLIVER_NEAR 2.0

/* The segments of a region's loops in a box tree, for "is another loop
 * near this point" (drop_duplicates); loops dropped meanwhile are marked
 * gone. */
typedef struct {
    const kerf_region *r;
    kerf__boxtree *tree;
    size_t *loop, *seg; /* per box */
    unsigned char *gone;  /* per loop */
    const double *q;
    size_t skip;
    double lim;
} seg_index;

static int seg_index_build(seg_index *x, const kerf_region *r, const kerf_allocator *alloc)
{
    size_t i, k, n = 0, m = 0;
    double *boxes;
    memset(x, 0, sizeof *x);
    x->r = r;
    for (i = 0; i < r->count; ++i) n += kerf_curve_segment_count(r->loops[i]);
    boxes = (double *)kerf__alloc(alloc, (n ? n : 1) * 4 * sizeof(double));
    x->loop = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof(size_t));
    x->seg = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof(size_t));
    x->gone = (unsigned char *)kerf__alloc(alloc, r->count ? r->count : 1);
    if (boxes && x->loop && x->seg && x->gone) {
        memset(x->gone, 0, r->count ? r->count : 1);
        for (i = 0; i < r->count; ++i)
            for (k = 0; k < kerf_curve_segment_count(r->loops[i]); ++k, ++m) {
                kerf_bezier s;
                kerf_curve_segment(r->loops[i], k, &s, NULL, NULL, NULL);
                kerf_bezier_bbox_hull(&s, boxes + 4 * m, boxes + 4 * m + 2, NULL);
                x->loop[m] = i;
                x->seg[m] = k;
            }
        x->tree = kerf__boxtree_new(boxes, n, alloc);
    }
    kerf__free(alloc, boxes);
    return x->tree ? 0 : -1;
}

static void seg_index_free(seg_index *x, const kerf_allocator *alloc)
{
    kerf__boxtree_free(x->tree);
    kerf__free(alloc, x->loop);
    kerf__free(alloc, x->seg);
    kerf__free(alloc, x->gone);
}

static int seg_near(void *ctx, size_t id)
{
    const seg_index *x = (const seg_index *)ctx;
    kerf_bezier s;
    double dist;
    if (x->loop[id] == x->skip || x->gone[x->loop[id]]) return 0;
    kerf_curve_segment(x->r->loops[x->loop[id]], x->seg[id], &s, NULL, NULL, NULL);
    return kerf_bezier_nearest(&s, x->q, NULL, NULL, &dist, NULL) == KERF_OK && dist <= x->lim;
}

/* Whether a loop of x other than skip (and not gone) comes within lim of q. */
static int others_within(seg_index *x, size_t skip, const double *q, double lim)
{
    double box[4];
    kerf__box_about(q, lim, box);
    x->q = q;
    x->skip = skip;
    x->lim = lim;
    return kerf__boxtree_query(x->tree, box, seg_near, x);
}

/* The length of the control polygons of c (at least its arc length). */
static double polygon_length(const kerf_curve *c)
{
    size_t k, j;
    double L = 0.0;
    for (k = 0; k < kerf_curve_segment_count(c); ++k) {
        kerf_bezier s;
        kerf_curve_segment(c, k, &s, NULL, NULL, NULL);
        for (j = 0; j < s.degree; ++j)
            L += hypot(s.points[2 * j + 2] - s.points[2 * j], s.points[2 * j + 3] - s.points[2 * j + 1]);
    }
    return L;
}

/* The shoelace area of closed c's control polygons, *ap, and the sum of its
 * pieces' control point box areas, *boxes: the curve and its control
 * polygon differ in area by at most 2 *boxes, so |*ap| > 2 *boxes gives the
 * sign of the area without quadrature.  all (if not NULL) grows by the
 * control points' box. */
static void polygon_area(const kerf_curve *c, double *ap, double *boxes, double *all)
{
    size_t k, j, n = kerf_curve_segment_count(c);
    double o[2] = { 0.0, 0.0 }; /* the first point, as in kerf__curve_area */
    *ap = *boxes = 0.0;
    for (k = 0; k < n; ++k) {
        kerf_bezier s;
        double b[4] = BOX_EMPTY;
        kerf_curve_segment(c, k, &s, NULL, NULL, NULL);
        if (k == 0) o[0] = s.points[0], o[1] = s.points[1];
        for (j = 0; j < s.degree; ++j) {
            const double *p = s.points + 2 * j;
            *ap += 0.5 * ((p[0] - o[0]) * (p[3] - o[1]) - (p[1] - o[1]) * (p[2] - o[0]));
        }
        kerf__trim_box_add(b, s.points, s.degree + 1);
        *boxes += (b[2] - b[0]) * (b[3] - b[1]);
        if (all) kerf__trim_box_add(all, s.points, s.degree + 1);
    }
    /* (consecutive pieces share their end points, so the shoelace already
     * runs around the whole polygon) */
}

/* Whether closed c is a sliver candidate: 2 |area| <= width * length, L its
 * control polygons' length; the exact area (quadrature on rational pieces)
 * only when the control polygon's does not decide. */
static int thin_loop(const kerf_curve *c, double width)
{
    double ap, boxes, L = polygon_length(c);
    polygon_area(c, &ap, &boxes, NULL);
    if (fabs(ap) - 2.0 * boxes > 0.5 * width * L) return 0;
    return 2.0 * fabs(kerf__curve_area(c)) <= width * L;
}

/* Free the loops of r that x marks gone and the index (after the search:
 * the index views them), keeping the others in order. */
static void sweep_gone(kerf_region *r, seg_index *x, const kerf_allocator *alloc)
{
    size_t i, kept = 0;
    for (i = 0; i < r->count; ++i) {
        if (x->gone[i]) {
            kerf_curve_free(r->loops[i]);
            continue;
        }
        r->loops[kept++] = r->loops[i];
    }
    r->count = kept;
    seg_index_free(x, alloc);
}

/* Drop the loops of r that duplicate parts of its other loops: the open
 * chains all of whose sampled points lie within KERF_TRIM_SLIVER_NEAR tol of
 * them (for closed input every open chain is left over; for open input, a
 * spur of a shallow crossing, kept with the branch it runs along), and
 * the closed slivers -- mean width 2 |area| / length below
 * KERF_TRIM_SLIVER tol -- all of whose sampled points lie within
 * KERF_TRIM_SLIVER_NEAR tol of them.  A sliver is what is left of a crossing
 * too shallow to be trimmed: two raw pieces that cross at a small angle run
 * within tol of each other on both sides of it, so neither is closer to the
 * input than |d| - KERF_TRIM_KEEP tol and both are kept; the loop they close
 * touches the outline at the crossing.  Dropping it keeps the true boundary
 * within (KERF_TRIM_SLIVER_NEAR + KERF_TRIM_RAW) tol of the rest. */
int kerf__trim_drop_duplicates(kerf_region *r, double tol, const kerf_allocator *alloc)
{
    size_t i, k;
    seg_index x;
    if (seg_index_build(&x, r, alloc) != 0) {
        seg_index_free(&x, alloc);
        return -1;
    }
    for (i = 0; i < r->count; ++i) {
        const kerf_curve *c = r->loops[i];
        int closed = kerf_curve_is_closed(c), dup;
        double near = KERF_TRIM_SLIVER_NEAR * tol;
        dup = closed ? thin_loop(c, KERF_TRIM_SLIVER * tol) : 1;
        for (k = 0; dup && k < kerf_curve_segment_count(c); ++k) {
            kerf_bezier s;
            int j;
            kerf_curve_segment(c, k, &s, NULL, NULL, NULL);
            for (j = 0; j <= KERF_TRIM_DUP_SAMPLES && dup; ++j) {
                double q[2];
                kerf__eval_point(&s, (double)j / KERF_TRIM_DUP_SAMPLES, q);
                if (!others_within(&x, i, q, near)) dup = 0;
            }
        }
        if (dup) x.gone[i] = 1;
    }
    sweep_gone(r, &x, alloc);
    return 0;
}

/* A lens piece ending at nothing at both ends is dropped only when its box
 * is smaller than this many tol (a loop that did not close, 48 000 tol
 * round, has points that deep where the rest of the result is amiss too:
 * said, not dropped). */
#define KERF_TRIM_LENS_MAX 1000.0

/* Drop the left-over open chains of a closed result that are no part of
 * its boundary (the boundary is closed curves; a loop that did not close
 * leaves two free ends, or ends at other open chains, and is still said):
 * - a spur: it goes on from a loop at one end (within jtol) and ends at
 *   nothing at the other.  Past the tip of a sliver whose sides meet at a
 *   small angle (two rings of a drawing 2 d + tol apart, grown by d), one
 *   side runs on inside the other's band by less than the classification's
 *   margin KERF_TRIM_KEEP tol;
 * - a lens piece: it ends at a loop, and has a point nearer the input than
 *   |d| - KERF_TRIM_DEEP tol, where the boundary's points all are at
 *   |d| +- KERF_TRIM_RAW tol (with 0.1 tol for the sampling): where two
 *   bands overlap by less than tol the lens between them is kept by the
 *   margin where it is thinnest and dropped where it is not (two contour
 *   lines 2 |d| - 0.5 tol apart, outlined: a chain 25 tol long, 0.57 tol
 *   deep, was left open).
 * rdeep: |d| - KERF_TRIM_DEEP tol.  Returns nonzero when out of memory. */
int kerf__trim_drop_leftovers(kerf_region *r, const input_index *ix, double rdeep, double jtol, double tol,
                              const kerf_allocator *alloc)
{
    size_t i, k;
    seg_index x;
    int changed = 0, any_open = 0;
    for (i = 0; i < r->count && !any_open; ++i) any_open = !kerf_curve_is_closed(r->loops[i]);
    if (!any_open) return 0; /* (no open chain: no index to build) */
    changed = 1;
    if (seg_index_build(&x, r, alloc) != 0) {
        seg_index_free(&x, alloc);
        return -1;
    }
    /* (until nothing changes: a piece that ended at a dropped one may end at
     * nothing now) */
    while (changed) {
        changed = 0;
        for (i = 0; i < r->count; ++i) {
            const kerf_curve *c = r->loops[i];
            size_t n = kerf_curve_segment_count(c);
            kerf_bezier s;
            double p0[2], p1[2], box[4];
            int a0, a1, j, deep = 0, small;
            if (kerf_curve_is_closed(c) || x.gone[i]) continue;
            kerf_curve_segment(c, 0, &s, NULL, NULL, NULL);
            kerf__eval_point(&s, 0.0, p0);
            kerf_curve_segment(c, n - 1, &s, NULL, NULL, NULL);
            kerf__eval_point(&s, 1.0, p1);
            a0 = others_within(&x, i, p0, jtol);
            a1 = others_within(&x, i, p1, jtol);
            kerf__trim_loop_box(c, box);
            small = kerf__trim_box_diag(box) <= KERF_TRIM_LENS_MAX * tol;
            for (k = 0; (a0 || a1 || small) && !deep && k < n; ++k) {
                kerf_curve_segment(c, k, &s, NULL, NULL, NULL);
                for (j = 0; j <= KERF_TRIM_DUP_SAMPLES && !deep; ++j) {
                    double q[2];
                    kerf__eval_point(&s, (double)j / KERF_TRIM_DUP_SAMPLES, q);
                    deep = kerf__trim_input_closer(ix, q, rdeep);
                }
            }
            if (a0 != a1 || deep) x.gone[i] = changed = 1;
        }
    }
    sweep_gone(r, &x, alloc);
    return 0;
}

typedef struct {
    double size;   /* |area|, or |control polygon area| where that orders it */
    double lo, hi; /* bounds on |area| (the control polygon's -+ 2 its boxes) */
    double area;   /* signed area: the control polygon's where it decides the sign, else exact */
    double q[6];   /* the nest points */
    int exact;     /* size and area are exact */
    size_t i;
} oloop;

static int cmp_oloop(const void *x, const void *y)
{
    double a = ((const oloop *)x)->size, b = ((const oloop *)y)->size;
    return a > b ? -1 : (a < b ? 1 : 0);
}

static void oloop_exact(oloop *o, const kerf_curve *c)
{
    if (o->exact) return;
    o->area = kerf__curve_area(c);
    o->size = fabs(o->area);
    o->exact = 1;
}

/* The loops of r, each with its bounds, sign and nest points (o[i] for
 * loop i; open chains size -1: last, never containers), and the boxes of
 * the closed ones (boxes[0..*nb)). */
static void oloops_of(const kerf_region *r, oloop *o, lbox *boxes, size_t *nb)
{
    size_t i;
    *nb = 0;
    for (i = 0; i < r->count; ++i) {
        const kerf_curve *c = r->loops[i];
        double ap, bx, *box = boxes[*nb].box;
        o[i].i = i;
        o[i].exact = 0;
        o[i].size = -1.0;
        if (!kerf_curve_is_closed(c)) continue;
        box[0] = box[1] = HUGE_VAL;
        box[2] = box[3] = -HUGE_VAL;
        polygon_area(c, &ap, &bx, box);
        o[i].size = fabs(ap);
        o[i].lo = fabs(ap) - 2.0 * bx;
        o[i].hi = fabs(ap) + 2.0 * bx;
        o[i].area = ap;
        if (!(fabs(ap) > 2.0 * bx)) oloop_exact(&o[i], c);
        kerf__trim_nest_points(c, kerf__trim_nest_step(o[i].area, box), o[i].q);
        boxes[*nb].i = i;
        ++*nb;
    }
}

/* The order's key made exact where it could be wrong: for loops that may
 * lie one inside the other (one's box holds the other's nest points) and
 * whose area bounds overlap, the areas (a loop lies only inside a larger
 * one; the control polygons' areas can order them the other way round: a
 * hole 0.27 inside its outer loop, of 8 cubics against the outer's 16, had
 * the larger control polygon, came first, counted depth 0 and was
 * dropped).  Where the bounds do not overlap any key within them orders
 * the two right, and quadrature is spared (most loops: 1 000 stars). */
static void oloops_order(const kerf_region *r, oloop *o, const lbox *boxes, const kerf__boxtree *tree,
                         idset *cand)
{
    size_t i, b;
    for (i = 0; i < r->count; ++i) {
        if (o[i].size < 0) continue;
        kerf__trim_nest_candidates(tree, o[i].q, cand);
        for (b = 0; b < cand->n; ++b) {
            size_t j = boxes[cand->ids[b]].i;
            if (j == i || o[j].lo > o[i].hi || o[i].lo > o[j].hi) continue;
            oloop_exact(&o[i], r->loops[i]);
            oloop_exact(&o[j], r->loops[j]);
        }
    }
}

/* Drop the closed loops of r whose orientation contradicts their nesting
 * (counter-clockwise at even depth, clockwise at odd).  Every kept raw piece
 * has the offset region on its left, so every loop of the true boundary is
 * oriented by its depth; a loop that is not consists of pieces with the
 * region on the wrong side: where two offsets overlap by less than tol (two
 * profiles whose offsets just touch), the lens between them is within tol of
 * |d| everywhere and survives the distance test, but it bounds the overlap,
 * not the union.  Loops are taken largest first (oloops_order: a loop can
 * only lie inside a larger one), their depth counted among the loops kept
 * before them. */
kerf_status kerf__trim_drop_misoriented(kerf_region *r, const kerf_allocator *alloc)
{
    size_t n = r->count, i, k, m, nb = 0;
    oloop *order = (oloop *)kerf__alloc(alloc, (n ? n : 1) * sizeof *order);
    lbox *boxes = (lbox *)kerf__alloc(alloc, (n ? n : 1) * sizeof *boxes);
    size_t *rank = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof *rank);
    unsigned char *keep = (unsigned char *)kerf__alloc(alloc, n ? n : 1);
    kerf__boxtree *tree = NULL;
    idset cand = { NULL, 0, NULL };
    kerf_status st = KERF_OK;
    if (!order || !boxes || !rank || !keep || kerf__trim_idset_new(&cand, n, alloc) != 0) {
        st = KERF_ERR_NOMEM;
        goto done;
    }
    oloops_of(r, order, boxes, &nb);
    tree = kerf__trim_tree_of(boxes, nb, sizeof *boxes, offsetof(lbox, box), alloc);
    if (!tree) {
        st = KERF_ERR_NOMEM;
        goto done;
    }
    oloops_order(r, order, boxes, tree, &cand);
    qsort(order, n, sizeof *order, cmp_oloop);
    for (i = 0; i < n; ++i) {
        rank[order[i].i] = i;
        keep[i] = 1;
    }
    for (k = 0; k < n; ++k) {
        size_t b;
        int depth = 0;
        const oloop *o = &order[k];
        if (o->size < 0) continue; /* (open) */
        kerf__trim_nest_candidates(tree, o->q, &cand);
        for (b = 0; b < cand.n; ++b) {
            const lbox *lb = &boxes[cand.ids[b]];
            size_t j = lb->i;
            if (rank[j] < k && keep[j] && kerf__trim_nested_in(r->loops[j], lb->box, o->q)) ++depth;
        }
        /* (zero area counts as wrong: a doubled stretch, where two raw
         * pieces overlap in opposite directions -- a part of the region
         * with no interior) */
        if (depth % 2 == 0 ? !(o->area > 0) : !(o->area < 0)) keep[o->i] = 0;
    }
    for (i = 0, m = 0; i < n; ++i) {
        if (keep[i])
            r->loops[m++] = r->loops[i];
        else
            kerf_curve_free(r->loops[i]);
    }
    r->count = m;
done:
    kerf__free(alloc, order);
    kerf__free(alloc, boxes);
    kerf__free(alloc, rank);
    kerf__free(alloc, keep);
    kerf__boxtree_free(tree);
    kerf__trim_idset_free(&cand, alloc);
    return st;
}

/* Drop the closed loops of r that lie on the wrong side of the input:
 * every point of the offset's boundary lies outside the closed loops'
 * region for d > 0 and inside it for d < 0, |d| away from its boundary (so
 * one point decides, with a margin of |d|, not tol).  What survives the
 * distance test on the wrong side: a swallowtail's remnant small enough
 * that all of it is within tol of |d|, and the raw offset of a loop smaller
 * than tol turned inside out (a halftone dot of radius r < 0.3 tol shrunk
 * by |d|: a circle of radius |d| - r, at |d| - 2 r from the dot).  Small
 * holes and islands of the offset stay.  (For d < 0 with outlined open
 * chains the outlines lie outside the region: not called then.)  Not
 * where the rings are coarse (closed_index): their answer is not sure
 * there. */
void kerf__trim_drop_wrong_side(kerf_region *r, closed_index *region, double d)
{
    size_t i = 0;
    if (region->coarse) return;
    while (i < r->count) {
        const kerf_curve *c = r->loops[i];
        double q[2];
        kerf_bezier s;
        if (!kerf_curve_is_closed(c)) {
            ++i;
            continue;
        }
        kerf_curve_segment(c, 0, &s, NULL, NULL, NULL);
        kerf__eval_point(&s, 0.5, q);
        if (kerf__trim_in_closed_region(region, q) == (d < 0.0)) {
            ++i;
            continue;
        }
        kerf_curve_free(r->loops[i]);
        memmove(r->loops + i, r->loops + i + 1, (r->count - i - 1) * sizeof *r->loops);
        --r->count;
    }
}
