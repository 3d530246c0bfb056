/*
 * trim/region.c - regions: the object, copies of loops and segments, nesting
 * and kerf_region_from_curves.
 *
 * Takes the caller's curves; gives every later stage a region whose closed
 * loops are oriented by nesting (even depth counter-clockwise), so the normal
 * points out of the material and the sign of d means grow or shrink, with the
 * note whether its loops cross (trimming.md, "Orientation").
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "trim_internal.h"

/* A gap below this fraction of the coordinates' size is their rounding:
 * a closed loop that returns to its start that near is closed (a circle
 * of radius 1e8 closes 2.4e-8 apart; double precision rounds at 1.1e-16,
 * a loop's end computed by a few operations at some 1e-15). */
#define KERF_TRIM_ROUNDING 1e-12

void kerf_region_free(kerf_region *region)
{
    size_t i;
    kerf_allocator a;
    const kerf_allocator *pa;
    if (!region) return;
    a = region->alloc;
    pa = region->has_alloc ? &a : NULL;
    for (i = 0; i < region->count; ++i) kerf_curve_free(region->loops[i]);
    kerf__free(pa, region->loops);
    kerf__free(pa, region->origin);
    kerf__free(pa, region);
}

size_t kerf_region_loop_count(const kerf_region *region) { return region ? region->count : 0; }

const kerf_curve *kerf_region_loop(const kerf_region *region, size_t i)
{
    if (!region || i >= region->count) return NULL;
    return region->loops[i];
}

kerf_region *kerf__trim_region_new(const kerf_allocator *alloc, size_t cap)
{
    kerf_region *r = (kerf_region *)kerf__alloc(alloc, sizeof *r);
    if (!r) return NULL;
    memset(r, 0, sizeof *r);
    if (alloc) {
        r->alloc = *alloc;
        r->has_alloc = 1;
    }
    r->loops = (kerf_curve **)kerf__alloc(alloc, (cap ? cap : 1) * sizeof(kerf_curve *));
    if (!r->loops) {
        kerf__free(alloc, r);
        return NULL;
    }
    return r;
}

kerf_status kerf_region_loop_area(const kerf_region *region, size_t i, double *area, kerf_report *report)
{
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(region, 1, "region", report));
    if (i >= region->count) return kerf__fail(report, KERF_ERR_DOMAIN, 2, (long long)i, "loop %zu does not exist", i);
    KERF_TRY(kerf__check_ptr(area, 3, "area", report));
    *area = kerf_curve_is_closed(region->loops[i]) ? kerf__curve_area(region->loops[i]) : 0.0;
    return kerf__done(report, KERF_OK);
}

/* The m-th (0, 1, 2) of the three points of closed chain c that nesting
 * tests take: at a sixth, a half and five sixths of its segments (the
 * middle of a segment where that is a joint), moved inside c by h along
 * the normal (h > 0: c runs counter-clockwise; h < 0: clockwise), so that
 * they lie on no loop that shares c's edges -- a porch drawn into a wall
 * line's dent had all three on the wall's line, where the winding number
 * is undecided, and was read as a hole.  (Not checked to lie inside c:
 * that cost 0.14 s of 0.39 on 1000 stars; where a part of c is thinner
 * than |h| the point is |h| off c, on the side of every other loop that c
 * is on there.) */
void kerf__trim_nest_point(const kerf_curve *c, int m, double h, double *q)
{
    size_t n = kerf_curve_segment_count(c), k;
    double pos = (m + 0.5) * (double)n / 3.0, u, D[4], L;
    kerf_bezier s;
    k = (size_t)pos;
    if (k >= n) k = n - 1;
    u = pos - (double)k;
    if (u < 1e-3 || u > 1.0 - 1e-3) u = 0.5;
    kerf_curve_segment(c, k, &s, NULL, NULL, NULL);
    kerf__eval_point(&s, u, q);
    kerf_bezier_deriv(&s, 1, u, D, NULL);
    L = hypot(D[2], D[3]);
    if (h == 0.0 || !(L > 0)) return;
    q[0] -= h * D[3] / L;
    q[1] += h * D[2] / L;
}

/* The step of nest_point for closed chain c of signed area `area` and box
 * `box`: KERF_TRIM_NEST_IN of the box's diagonal (above the gaps of loops
 * that touch to the intersections' tolerance, 1e-8 of a drawing; far
 * below its features), to its inside. */
#define KERF_TRIM_NEST_IN 1e-6
double kerf__trim_nest_step(double area, const double *box)
{
    double diag = hypot(box[2] - box[0], box[3] - box[1]);
    return area == 0.0 ? 0.0 : (area > 0 ? 1.0 : -1.0) * KERF_TRIM_NEST_IN * diag;
}

/* Whether the closed chain with the nest points q[0..5] (nest_point) lies
 * inside closed chain `outer` (whose box is ob): by the majority of the
 * three points.  Loops of a region do not cross but may touch (a hole
 * touching the outer boundary, islands touching at a point); one point may
 * fall on the other loop, where the winding number is undecided -- two of
 * three cannot. */
int kerf__trim_nested_in(const kerf_curve *outer, const double *ob, const double *q)
{
    int m, in = 0;
    for (m = 0; m < 3; ++m) {
        const double *x = q + 2 * m;
        if (x[0] >= ob[0] && x[0] <= ob[2] && x[1] >= ob[1] && x[1] <= ob[3]) in += kerf__winding(outer, x) != 0;
        if (in == 2 || in + (2 - m) < 2) break;
    }
    return in >= 2;
}

#define SEGCOPY_SLOT ((KERF_MAX_DEGREE + 1) * 3)

int kerf__trim_segcopy_new(segcopy *sc, size_t n, const kerf_allocator *alloc)
{
    sc->v = (kerf_bezier *)kerf__alloc(alloc, (n ? n : 1) * sizeof *sc->v);
    sc->buf = (double *)kerf__alloc(alloc, (n ? n : 1) * SEGCOPY_SLOT * sizeof(double));
    return sc->v && sc->buf ? 0 : -1;
}

void kerf__trim_segcopy_free(segcopy *sc, const kerf_allocator *alloc)
{
    kerf__free(alloc, sc->v);
    kerf__free(alloc, sc->buf);
}

/* Slot i: segment s (reversed when `reverse`). */
void kerf__trim_segcopy_set(segcopy *sc, size_t i, const kerf_bezier *s, int reverse)
{
    double *pts = sc->buf + i * SEGCOPY_SLOT, *w = pts + (KERF_MAX_DEGREE + 1) * 2;
    size_t k, deg = s->degree;
    for (k = 0; k <= deg; ++k) {
        size_t from = reverse ? deg - k : k;
        pts[2 * k] = s->points[2 * from];
        pts[2 * k + 1] = s->points[2 * from + 1];
        w[k] = s->weights ? s->weights[from] : 1.0;
    }
    sc->v[i].degree = deg;
    sc->v[i].dim = 2;
    sc->v[i].points = pts;
    sc->v[i].weights = s->weights ? w : NULL;
}

/* A point of slot i's segment that may move: its first (last = 0) or last
 * control point. */
double *kerf__trim_segcopy_end(segcopy *sc, size_t i, int last)
{
    return sc->buf + i * SEGCOPY_SLOT + (last ? 2 * sc->v[i].degree : 0);
}

/* A copy of c, reversed when `reverse`. */
kerf_status kerf__trim_copy_curve(const kerf_curve *c, int reverse, const kerf_allocator *alloc, kerf_curve **out)
{
    size_t n = kerf_curve_segment_count(c), i;
    segcopy sc;
    kerf_status st;
    if (kerf__trim_segcopy_new(&sc, n, alloc)) {
        kerf__trim_segcopy_free(&sc, alloc);
        return KERF_ERR_NOMEM;
    }
    for (i = 0; i < n; ++i) {
        kerf_bezier s;
        kerf_curve_segment(c, reverse ? n - 1 - i : i, &s, NULL, NULL, NULL);
        kerf__trim_segcopy_set(&sc, i, &s, reverse);
    }
    st = kerf_curve_from_beziers(n, sc.v, kerf_curve_is_closed(c), alloc, out, NULL);
    kerf__trim_segcopy_free(&sc, alloc);
    return st;
}

void kerf__trim_chain_end(const kerf_curve *c, int last, double *p)
{
    kerf_bezier s;
    kerf_curve_segment(c, last ? kerf_curve_segment_count(c) - 1 : 0, &s, NULL, NULL, NULL);
    kerf__eval_point(&s, last ? 1.0 : 0.0, p);
}

/* A box tree over the n boxes (4 doubles each) at base + k * size + off. */
kerf__boxtree *kerf__trim_tree_of(const void *base, size_t n, size_t size, size_t off, const kerf_allocator *alloc)
{
    double *flat = (double *)kerf__alloc(alloc, (n ? n : 1) * 4 * sizeof(double));
    kerf__boxtree *t;
    size_t k;
    if (!flat) return NULL;
    for (k = 0; k < n; ++k) memcpy(flat + 4 * k, (const char *)base + k * size + off, 4 * sizeof(double));
    t = kerf__boxtree_new(flat, n, alloc);
    kerf__free(alloc, flat);
    return t;
}

int kerf__trim_idset_new(idset *s, size_t n, const kerf_allocator *alloc)
{
    s->n = 0;
    s->ids = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof(size_t));
    s->mark = (unsigned char *)kerf__alloc(alloc, n ? n : 1);
    if (s->mark) memset(s->mark, 0, n ? n : 1);
    return s->ids && s->mark ? 0 : -1;
}

void kerf__trim_idset_free(idset *s, const kerf_allocator *alloc)
{
    kerf__free(alloc, s->ids);
    kerf__free(alloc, s->mark);
}

static int idset_add(void *ctx, size_t id)
{
    idset *s = (idset *)ctx;
    if (!s->mark[id]) {
        s->mark[id] = 1;
        s->ids[s->n++] = id;
    }
    return 0;
}

/* The boxes of tree t that hold the nest point q[0..1] or q[2..3], each
 * once, into s: a loop holding two of the three nest points (nested_in)
 * holds one of these two.  A search of the tree, not a sweep over x: the
 * boxes of a column of shapes all share its x-range (10 000 stars: 50
 * million box tests). */
void kerf__trim_nest_candidates(const kerf__boxtree *t, const double *q, idset *s)
{
    size_t k;
    int m;
    s->n = 0;
    for (m = 0; m < 2; ++m) {
        double pb[4];
        pb[0] = pb[2] = q[2 * m];
        pb[1] = pb[3] = q[2 * m + 1];
        kerf__boxtree_query(t, pb, idset_add, s);
    }
    for (k = 0; k < s->n; ++k) s->mark[s->ids[k]] = 0;
}

/* The box of a loop: of its control points (hull 1), or of its segments'
 * end points (hull 0): points on it, so inside any box that holds the
 * loop, which its control box need not be (an ellipse's control points lie
 * past the wall it is inside of). */
static void loop_box_of(const kerf_curve *c, int hull, double *box)
{
    size_t k, n = kerf_curve_segment_count(c);
    box[0] = box[1] = HUGE_VAL;
    box[2] = box[3] = -HUGE_VAL;
    for (k = 0; k < n; ++k) {
        kerf_bezier s;
        double lo[2], hi[2];
        kerf_curve_segment(c, k, &s, NULL, NULL, NULL);
        if (hull)
            kerf_bezier_bbox_hull(&s, lo, hi, NULL);
        else {
            lo[0] = hi[0] = s.points[0]; /* (its start: a segment passes through its end points) */
            lo[1] = hi[1] = s.points[1];
        }
        box[0] = fmin(box[0], lo[0]);
        box[1] = fmin(box[1], lo[1]);
        box[2] = fmax(box[2], hi[0]);
        box[3] = fmax(box[3], hi[1]);
    }
}

void kerf__trim_ends_box(const kerf_curve *c, double *box) { loop_box_of(c, 0, box); }

void kerf__trim_loop_box(const kerf_curve *c, double *box) { loop_box_of(c, 1, box); }

/* The nest points q[0..5] of closed chain c (nest_point). */
void kerf__trim_nest_points(const kerf_curve *c, double h, double *q)
{
    int m;
    for (m = 0; m < 3; ++m) kerf__trim_nest_point(c, m, h, q + 2 * m);
}

kerf_status kerf_region_from_curves(size_t count, const kerf_curve *const *curves, double tol,
                                    const kerf_allocator *alloc, kerf_region **out, kerf_report *report)
{
    size_t i, j, nb = 0;
    lbox *boxes;
    kerf__boxtree *tree = NULL;
    idset cand = { NULL, 0, NULL };
    kerf_region *r;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(out, 5, "out", report));
    *out = NULL;
    if (count == 0) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "a region needs at least one curve");
    KERF_TRY(kerf__check_ptr(curves, 2, "curves", report));
    if (!(tol > 0) || !kerf__finite(tol)) return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "tol must be positive");
    KERF_TRY(kerf__check_length(tol, 3, "tol", report));
    for (i = 0; i < count; ++i) {
        if (!curves[i]) return kerf__fail(report, KERF_ERR_NULL, 2, (long long)i, "curve %zu is NULL", i);
        if (kerf_curve_dim(curves[i]) != 2)
            return kerf__fail(report, KERF_ERR_INVALID, 2, (long long)i, "curve %zu is not planar", i);
        if (kerf_curve_is_closed(curves[i])) {
            /* (or within rounding of the coordinates' size: a circle of
             * radius 1e8 closes 2.4e-8 apart, sin(2 pi) rounded) */
            double a[2], b[2], m;
            kerf__trim_chain_end(curves[i], 0, a);
            kerf__trim_chain_end(curves[i], 1, b);
            m = fmax(fmax(fabs(a[0]), fabs(a[1])), fmax(fabs(b[0]), fabs(b[1])));
            if (hypot(a[0] - b[0], a[1] - b[1]) > fmax(tol, KERF_TRIM_ROUNDING * m))
                return kerf__fail(report, KERF_ERR_INVALID, 2, (long long)i,
                                  "closed curve %zu does not return to its start (gap %g)", i,
                                  hypot(a[0] - b[0], a[1] - b[1]));
        }
    }
    r = kerf__trim_region_new(alloc, count);
    boxes = (lbox *)kerf__alloc(alloc, count * sizeof *boxes);
    if (r && boxes) {
        /* the closed curves' boxes in a tree: a nest point can only be
         * inside curves whose box holds it */
        for (i = 0; i < count; ++i) {
            kerf__trim_loop_box(curves[i], boxes[nb].box);
            boxes[nb].i = i;
            if (kerf_curve_is_closed(curves[i])) ++nb;
        }
        tree = kerf__trim_tree_of(boxes, nb, sizeof *boxes, offsetof(lbox, box), alloc);
    }
    if (!r || !boxes || !tree || kerf__trim_idset_new(&cand, nb, alloc) != 0) {
        kerf__free(alloc, boxes);
        kerf__boxtree_free(tree);
        kerf__trim_idset_free(&cand, alloc);
        if (r) kerf_region_free(r);
        return kerf__fail(report, KERF_ERR_NOMEM, 4, -1, "out of memory");
    }
    for (i = 0; i < count; ++i) {
        int reverse = 0;
        if (kerf_curve_is_closed(curves[i])) {
            double q[6], area = kerf__curve_area(curves[i]), cb[4];
            int depth = 0;
            size_t k;
            kerf__trim_loop_box(curves[i], cb);
            /* a containing loop's box holds two of the points */
            kerf__trim_nest_points(curves[i], kerf__trim_nest_step(area, cb), q);
            kerf__trim_nest_candidates(tree, q, &cand);
            for (k = 0; k < cand.n; ++k) {
                const lbox *b = &boxes[cand.ids[k]];
                j = b->i;
                if (j != i && kerf__trim_nested_in(curves[j], b->box, q)) ++depth;
            }
            reverse = (depth % 2 == 0) ? area < 0 : area > 0;
        }
        if (kerf__trim_copy_curve(curves[i], reverse, alloc, &r->loops[i]) != KERF_OK) {
            r->count = i;
            kerf_region_free(r);
            kerf__free(alloc, boxes);
            kerf__boxtree_free(tree);
            kerf__trim_idset_free(&cand, alloc);
            return kerf__fail(report, KERF_ERR_NOMEM, 4, -1, "out of memory");
        }
        r->count = i + 1;
    }
    kerf__free(alloc, boxes);
    kerf__boxtree_free(tree);
    kerf__trim_idset_free(&cand, alloc);
    /* loops that cross are read as their union when offset (input_union):
     * found once here, to the closing tolerance */
    r->crossing = kerf__trim_loops_cross(r, tol, alloc, NULL, NULL, NULL, NULL);
    if (r->crossing < 0) {
        kerf_region_free(r);
        return kerf__fail(report, KERF_ERR_NOMEM, 4, -1, "out of memory");
    }
    *out = r;
    return kerf__done(report, KERF_OK);
}
