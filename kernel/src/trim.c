/*
 * trim.c - regions and their trimmed offsets.
 *
 * Method (global trimming by distance, the approach of seed 000's "remove
 * loops" made global): the raw offset of every loop (kerf_curve_offset) with
 * joins at its G0 corners is cut at all its intersections (self and between
 * loops, kerf_bezier_intersect and kerf_curve_self_intersect); a piece of the
 * raw offset belongs to the boundary of the offset region exactly when its
 * points lie at distance |d| from the whole input, so each piece is kept when
 * its middle point's global distance to the input is at least
 * |d| - KERF_TRIM_KEEP tol (pieces inside swallowtails and overlaps are
 * closer by far more than tol) -- decided per input segment whose box is
 * near by the sign of the squared-distance polynomial's Bernstein
 * coefficients (input_closer), the nearest point only where that cannot;
 * the kept pieces are chained end to end into loops.  Input orientation is
 * normalised by nesting (even depth counter-clockwise), so the normal points
 * out of the material on every loop and the sign of d means grow / shrink.
 * References: seed 000 (regularisation, loop removal), seed 002 13.9-13.14 and
 * Figure 13.8 (the trimmed parabola offset), Farouki & Neff (1990) on the
 * trimmed offset as the boundary of the |d|-neighbourhood.
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "internal.h"

/* The raw offset is computed within KERF_TRIM_RAW tol.  Where two raw pieces
 * cross at an angle phi, each within e of its exact offset, the cut moves by
 * up to e / sin(phi / 2) from the true corner: at 0.35 tol that stays within
 * tol down to phi = 41 degrees (at 0.5 tol only to 60; the random-star sweep
 * met a 67-degree corner 1.052 tol off).  The offset driver's time is not
 * monotone in its tolerance (200 stars inward: 0.5 tol 0.24 s, 0.4 tol
 * 0.47 s, 0.35 tol 0.21 s); 0.35 is no slower than 0.5 on the trimming
 * benchmark. */
#define KERF_TRIM_RAW 0.35
/* When trimming cut a corner sharper than that (sin(phi / 2) < KERF_TRIM_RAW),
 * the region is offset once more with the raw offsets within
 * KERF_TRIM_RAW_SHARP sin(phi / 2) tol, but not finer than KERF_TRIM_RAW_MIN tol
 * (crossings under 2.3 degrees stay beyond the bound). */
#define KERF_TRIM_RAW_SHARP 0.9
#define KERF_TRIM_RAW_MIN 0.02
/* A piece is kept when its middle is at least |d| - KERF_TRIM_KEEP tol from
 * the input: valid pieces are at |d| +- KERF_TRIM_RAW tol; the margin above
 * that keeps swallowtails as small as the tolerance from passing. */
#define KERF_TRIM_KEEP 0.6
/* Kept pieces are chained when their end points are within this many tol. */
#define KERF_TRIM_JOIN 10.0
/* In an assembled loop, a run of consecutive pieces whose control points all
 * lie within a box of diagonal KERF_TRIM_TINY tol is replaced by its
 * neighbours meeting at its middle (collapse_tiny). */
#define KERF_TRIM_TINY 0.05
/* A loop with a piece smaller than KERF_TRIM_TANGLE tol is checked for
 * crossing itself; the side of each crossing whose control points fit in a
 * box of that diagonal is cut out (untangle). */
#define KERF_TRIM_TANGLE 4.0
/* ... and so is a loop whose control polygon turns back somewhere: the
 * cosine of the angle between consecutive legs below KERF_TRIM_REVERSE. */
#define KERF_TRIM_REVERSE (-0.95)
/* A join whose unit tangents' dot product is below this (a turn of over 154
 * degrees) has its side decided by how the two segments part at |d| from
 * the corner, curvature as well as angle (push_join); every other corner by
 * the sign of the turn alone, as before.  The curvature term matters only
 * where |d| (k_a + k_b) / 2 rivals sin(turn), which needs turns near 180
 * degrees: -0.9 (sin = 0.44) takes those in and leaves ordinary corners to
 * the rule that has always held for them.  An exact reversal (turn 0) needs
 * the curvature term: the cusp between two arcs of a letter B (test_trim:
 * "a cusp between two arcs is rounded ..."). */
#define KERF_TRIM_HAIRPIN (-0.9)
/* Raw pieces are tested for the side of the input they lie on (inside the
 * closed loops' region for d < 0, outside for d > 0) where |d| exceeds this
 * many tol: the test point is |d| +- tol from the input, so at 2 tol it is
 * at least tol clear of the boundary, where the winding number is sure. */
#define KERF_TRIM_SIDE 2.0
/* A closed loop whose joints come within KERF_TRIM_PINCH tol of each other
 * (not neighbours) is two loops touching there, split (build_loops).  Small:
 * a neck of the region thinner than this is lost with it (at a tangential
 * contact the two raw pieces' cuts may agree only to ~0.1 tol along the
 * tangent: the loop is then one, through a neck that thin). */
#define KERF_TRIM_PINCH 0.05
/* Intersections are computed to tol / KERF_TRIM_ISECT. */
#define KERF_TRIM_ISECT 1e4
/* A gap below this fraction of the coordinates' size is their rounding:
 * a closed loop that returns to its start that near is closed (a circle
 * of radius 1e8 closes 2.4e-8 apart; double precision rounds at 1.1e-16,
 * a loop's end computed by a few operations at some 1e-15). */
#define KERF_TRIM_ROUNDING 1e-12
/* The classification's test "is the input nearer than r" decides on
 * Bernstein coefficients up to this input degree, halving at most
 * KERF_TRIM_CLOSE_DEPTH times (then, and above the degree, by the nearest
 * point). */
#define KERF_TRIM_CLOSE_DEGREE 7
#define KERF_TRIM_CLOSE_DEPTH 40
/* ... when the coefficients stay below this multiple of r^2: their
 * rounding is then some 1e-7 r^2, below the margin of a tolerance 1e-6 of
 * the distance; a segment some 1e4 times longer than |d| goes to the
 * nearest point instead (test_hardening.py: circles of radius 1e3..1e8
 * offset by 1 at tol 1e-3 and 1e-5; with 1e12 here radius 1e6 at 1e-5
 * fails, and without the limit radius 1e8 gave nothing). */
#define KERF_TRIM_CLOSE_RANGE 1e8
/* Samples per segment testing a left-over open chain or sliver for lying on
 * the other loops (drop_duplicates), and what makes a closed loop a sliver:
 * mean width below KERF_TRIM_SLIVER tol, every sample within
 * KERF_TRIM_SLIVER_NEAR tol of the other loops. */
#define KERF_TRIM_DUP_SAMPLES 8
#define KERF_TRIM_SLIVER 1.0
#define KERF_TRIM_SLIVER_NEAR 2.0
/* Turns of the tangent (radians) below which a joint is no corner to fillet. */
#define KERF_TRIM_CORNER 1e-4

struct kerf_region {
    kerf_allocator alloc;
    int has_alloc;
    size_t count;
    kerf_curve **loops;
    int crossing; /* closed loops cross (kerf_region_from_curves): offset as their union */
    size_t *origin; /* the input index of each loop (NULL: the same): messages name that */
};

/* The index a message gives loop i: its index in the caller's input. */
static size_t loop_name(const kerf_region *r, size_t i) { return r->origin ? r->origin[i] : i; }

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

static kerf_region *region_new(const kerf_allocator *alloc, size_t cap)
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

/* ---- loop geometry ----------------------------------------------------------- */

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
static void nest_point(const kerf_curve *c, int m, double h, double *q)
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
static double nest_step(double area, const double *box)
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
static int nested_in(const kerf_curve *outer, const double *ob, const double *q)
{
    int m, in = 0;
    for (m = 0; m < 3; ++m) {
        const double *x = q + 2 * m;
        if (x[0] >= ob[0] && x[0] <= ob[2] && x[1] >= ob[1] && x[1] <= ob[3]) in += kerf__winding(outer, x) != 0;
        if (in == 2 || in + (2 - m) < 2) break;
    }
    return in >= 2;
}

/* Owned copies of n segments, so that their end points can move: views v[i]
 * into slots of one buffer (points, then weights). */
typedef struct {
    kerf_bezier *v;
    double *buf;
} segcopy;

#define SEGCOPY_SLOT ((KERF_MAX_DEGREE + 1) * 3)

static int segcopy_new(segcopy *sc, size_t n, const kerf_allocator *alloc)
{
    sc->v = (kerf_bezier *)kerf__alloc(alloc, (n ? n : 1) * sizeof *sc->v);
    sc->buf = (double *)kerf__alloc(alloc, (n ? n : 1) * SEGCOPY_SLOT * sizeof(double));
    return sc->v && sc->buf ? 0 : -1;
}

static void segcopy_free(segcopy *sc, const kerf_allocator *alloc)
{
    kerf__free(alloc, sc->v);
    kerf__free(alloc, sc->buf);
}

/* Slot i: segment s (reversed when `reverse`). */
static void segcopy_set(segcopy *sc, size_t i, const kerf_bezier *s, int reverse)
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
static double *segcopy_end(segcopy *sc, size_t i, int last)
{
    return sc->buf + i * SEGCOPY_SLOT + (last ? 2 * sc->v[i].degree : 0);
}

/* A copy of c, reversed when `reverse`. */
static kerf_status copy_curve(const kerf_curve *c, int reverse, const kerf_allocator *alloc, kerf_curve **out)
{
    size_t n = kerf_curve_segment_count(c), i;
    segcopy sc;
    kerf_status st;
    if (segcopy_new(&sc, n, alloc)) {
        segcopy_free(&sc, alloc);
        return KERF_ERR_NOMEM;
    }
    for (i = 0; i < n; ++i) {
        kerf_bezier s;
        kerf_curve_segment(c, reverse ? n - 1 - i : i, &s, NULL, NULL, NULL);
        segcopy_set(&sc, i, &s, reverse);
    }
    st = kerf_curve_from_beziers(n, sc.v, kerf_curve_is_closed(c), alloc, out, NULL);
    segcopy_free(&sc, alloc);
    return st;
}

static void chain_end(const kerf_curve *c, int last, double *p)
{
    kerf_bezier s;
    kerf_curve_segment(c, last ? kerf_curve_segment_count(c) - 1 : 0, &s, NULL, NULL, NULL);
    kerf__eval_point(&s, last ? 1.0 : 0.0, p);
}

/* A curve's box (of its segments' control points) and its index. */
typedef struct {
    double box[4];
    size_t i;
} lbox;

/* A box tree over the n boxes (4 doubles each) at base + k * size + off. */
static kerf__boxtree *tree_of(const void *base, size_t n, size_t size, size_t off, const kerf_allocator *alloc)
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

/* Box ids, each listed once: mark[id] set while listed. */
typedef struct {
    size_t *ids, n;
    unsigned char *mark;
} idset;

static int idset_new(idset *s, size_t n, const kerf_allocator *alloc)
{
    s->n = 0;
    s->ids = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof(size_t));
    s->mark = (unsigned char *)kerf__alloc(alloc, n ? n : 1);
    if (s->mark) memset(s->mark, 0, n ? n : 1);
    return s->ids && s->mark ? 0 : -1;
}

static void idset_free(idset *s, const kerf_allocator *alloc)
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
static void nest_candidates(const kerf__boxtree *t, const double *q, idset *s)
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

static void ends_box(const kerf_curve *c, double *box) { loop_box_of(c, 0, box); }

static void loop_box(const kerf_curve *c, double *box) { loop_box_of(c, 1, box); }

/* The nest points q[0..5] of closed chain c (nest_point). */
static void nest_points(const kerf_curve *c, double h, double *q)
{
    int m;
    for (m = 0; m < 3; ++m) nest_point(c, m, h, q + 2 * m);
}

/* A crossing of a region's closed loops (loops_cross): loop la at chain
 * parameter ta with loop lb at tb (la == lb: a loop crossing itself). */
typedef struct {
    size_t la, lb;
    double ta, tb;
} xing;

typedef struct {
    xing *v;
    size_t n, cap;
} xinglist;

static int loops_cross(const kerf_region *region, double itol, const kerf_allocator *alloc, size_t *la, size_t *lb,
                       double *at, xinglist *all);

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
            chain_end(curves[i], 0, a);
            chain_end(curves[i], 1, b);
            m = fmax(fmax(fabs(a[0]), fabs(a[1])), fmax(fabs(b[0]), fabs(b[1])));
            if (hypot(a[0] - b[0], a[1] - b[1]) > fmax(tol, KERF_TRIM_ROUNDING * m))
                return kerf__fail(report, KERF_ERR_INVALID, 2, (long long)i,
                                  "closed curve %zu does not return to its start (gap %g)", i,
                                  hypot(a[0] - b[0], a[1] - b[1]));
        }
    }
    r = region_new(alloc, count);
    boxes = (lbox *)kerf__alloc(alloc, count * sizeof *boxes);
    if (r && boxes) {
        /* the closed curves' boxes in a tree: a nest point can only be
         * inside curves whose box holds it */
        for (i = 0; i < count; ++i) {
            loop_box(curves[i], boxes[nb].box);
            boxes[nb].i = i;
            if (kerf_curve_is_closed(curves[i])) ++nb;
        }
        tree = tree_of(boxes, nb, sizeof *boxes, offsetof(lbox, box), alloc);
    }
    if (!r || !boxes || !tree || idset_new(&cand, nb, alloc) != 0) {
        kerf__free(alloc, boxes);
        kerf__boxtree_free(tree);
        idset_free(&cand, alloc);
        if (r) kerf_region_free(r);
        return kerf__fail(report, KERF_ERR_NOMEM, 4, -1, "out of memory");
    }
    for (i = 0; i < count; ++i) {
        int reverse = 0;
        if (kerf_curve_is_closed(curves[i])) {
            double q[6], area = kerf__curve_area(curves[i]), cb[4];
            int depth = 0;
            size_t k;
            loop_box(curves[i], cb);
            /* a containing loop's box holds two of the points */
            nest_points(curves[i], nest_step(area, cb), q);
            nest_candidates(tree, q, &cand);
            for (k = 0; k < cand.n; ++k) {
                const lbox *b = &boxes[cand.ids[k]];
                j = b->i;
                if (j != i && nested_in(curves[j], b->box, q)) ++depth;
            }
            reverse = (depth % 2 == 0) ? area < 0 : area > 0;
        }
        if (copy_curve(curves[i], reverse, alloc, &r->loops[i]) != KERF_OK) {
            r->count = i;
            kerf_region_free(r);
            kerf__free(alloc, boxes);
            kerf__boxtree_free(tree);
            idset_free(&cand, alloc);
            return kerf__fail(report, KERF_ERR_NOMEM, 4, -1, "out of memory");
        }
        r->count = i + 1;
    }
    kerf__free(alloc, boxes);
    kerf__boxtree_free(tree);
    idset_free(&cand, alloc);
    /* loops that cross are read as their union when offset (input_union):
     * found once here, to the closing tolerance */
    r->crossing = loops_cross(r, tol, alloc, NULL, NULL, NULL, NULL);
    if (r->crossing < 0) {
        kerf_region_free(r);
        return kerf__fail(report, KERF_ERR_NOMEM, 4, -1, "out of memory");
    }
    *out = r;
    return kerf__done(report, KERF_OK);
}

/* ---- raw offset pieces ---------------------------------------------------------- */

/* A piece's control points and weights live in its list's pool (plist_push
 * copies them there) or, while it is being built, in a caller's buffer of
 * PIECE_BUF doubles (piece_init): pieces are mostly cubics, and a list of
 * them is a few times smaller than one with room for KERF_MAX_DEGREE in
 * each (the star benchmark's 60 000 pieces: 11 MB, not 49 MB of fresh pages
 * to fault in). */
#define PIECE_BUF (3 * (KERF_MAX_DEGREE + 1))

typedef struct {
    size_t degree;
    int rational;
    double *pts; /* (degree + 1) points, x y interleaved */
    double *w;   /* degree + 1 weights (1 for polynomial pieces) */
    double box[4];
    int kind;       /* PIECE_OFFSET, _JOIN, _NORMAL or _EVOLUTE (how step 4 classifies it) */
    int side;       /* +1: the input lies on the piece's left (d > 0), -1: on its right */
    int backward;   /* an offset piece of a rational segment where 1 + d k < 0 (it runs
                       against its progenitor) */
    int cut_end;    /* the piece ends where trimming cut a raw piece (at a crossing) */
    int cut_start;  /* ...starts there */
    int cutter;     /* not part of the offset: only cuts the raw pieces (open chains) */
    int free_end;   /* the piece ends where a cutter cut it: nothing continues it there */
    int crowded;    /* a raw piece other than its neighbours in the chain comes within tol of its box */
} tpiece;

/* Kinds of raw pieces: the offset itself (and inner corner links, round
 * joins and caps); a miter or bevel line or a butt or square cap's; an end
 * normal of a segment at a miter or bevel corner (the corner to the end of
 * that segment's offset); the
 * evolute of a segment next to a miter or bevel corner where its offset
 * turns back (1 + d k < 0 there: the band's edge, trimming.md step 2). */
enum { PIECE_OFFSET = 0, PIECE_JOIN = 1, PIECE_NORMAL = 2, PIECE_EVOLUTE = 3 };

/* Storage blocks of a list's control points, never moved (pieces point
 * into them), freed with the list. */
typedef struct tblock {
    struct tblock *next;
    size_t used, cap;
    double v[]; /* cap doubles */
} tblock;

/* Doubles per storage block (more for a piece that needs more). */
#define PIECE_BLOCK 8192

typedef struct {
    const kerf_allocator *alloc;
    tpiece *p;
    size_t count, cap;
    tblock *pool;
} plist;

/* The shape of a miter or bevel join (trimming.md, step 4): the convex
 * polygon corner, end of one offset, [miter point,] start of the next,
 * counter-clockwise.  Near such a corner the points within |d| of the input
 * are the bands swept by its segments' normals and this polygon, not the disc
 * about the corner: the corner is an end (bit 0: t = 0, bit 1: t = 1) of
 * the two input segments whose points arrays are seg[0], seg[1], and those
 * ends' discs do not count. */
typedef struct {
    double v[4][2];
    int n;
    double box[4];
    const double *seg[2];
    unsigned end[2];
} jshape;

typedef struct {
    const kerf_allocator *alloc;
    jshape *s;
    size_t count, cap;
    kerf__boxtree *tree; /* of the shapes' boxes, for in_shape (built once all are in) */
} jlist;

/* Room for one more element in the array *p of count elements (capacity
 * *cap, doubled from `first`); nonzero when out of memory. */
static int room_for_one(const kerf_allocator *a, void **p, size_t count, size_t *cap, size_t elem, size_t first)
{
    void *np;
    size_t nc;
    if (count < *cap) return 0;
    nc = *cap ? 2 * *cap : first;
    np = kerf__enlarge(a, *p, count, nc, elem);
    if (!np) return -1;
    *p = np;
    *cap = nc;
    return 0;
}

static int jlist_push(jlist *l, const jshape *j)
{
    void *p = l->s;
    int r = room_for_one(l->alloc, &p, l->count, &l->cap, sizeof *j, 16);
    l->s = (jshape *)p;
    if (r) return -1;
    l->s[l->count++] = *j;
    return 0;
}

/* Whether all control points of p lie within eps of its first one (a
 * degenerate piece, e.g. an arc offset onto its centre). */
static int degenerate(const tpiece *p, double eps)
{
    size_t k;
    for (k = 1; k <= p->degree; ++k)
        if (hypot(p->pts[2 * k] - p->pts[0], p->pts[2 * k + 1] - p->pts[1]) > eps) return 0;
    return 1;
}

/* Start building a piece in buf (PIECE_BUF doubles): all fields zero. */
static void piece_init(tpiece *p, double *buf)
{
    memset(p, 0, sizeof *p);
    p->pts = buf;
    p->w = buf + 2 * (KERF_MAX_DEGREE + 1);
}

/* A copy of p at the end of l, its points and weights in l's pool. */
static int plist_push(plist *l, const tpiece *p)
{
    void *q = l->p;
    size_t n = p->degree + 1, need = 3 * n;
    tblock *b = l->pool;
    tpiece *e;
    int r = room_for_one(l->alloc, &q, l->count, &l->cap, sizeof *p, 64);
    l->p = (tpiece *)q;
    if (r) return -1;
    if (!b || b->cap - b->used < need) {
        size_t cap = need > PIECE_BLOCK ? need : PIECE_BLOCK;
        b = (tblock *)kerf__alloc(l->alloc, offsetof(tblock, v) + cap * sizeof(double));
        if (!b) return -1;
        b->next = l->pool;
        b->used = 0;
        b->cap = cap;
        l->pool = b;
    }
    e = &l->p[l->count++];
    *e = *p;
    e->pts = b->v + b->used;
    e->w = e->pts + 2 * n;
    b->used += need;
    memcpy(e->pts, p->pts, 2 * n * sizeof(double));
    memcpy(e->w, p->w, n * sizeof(double));
    return 0;
}

/* Free l's pieces and their storage. */
static void plist_free(plist *l)
{
    while (l->pool) {
        tblock *b = l->pool;
        l->pool = b->next;
        kerf__free(l->alloc, b);
    }
    kerf__free(l->alloc, l->p);
    l->p = NULL;
    l->count = l->cap = 0;
}

static kerf_bezier pview(const tpiece *p)
{
    kerf_bezier b;
    b.degree = p->degree;
    b.dim = 2;
    b.points = p->pts;
    b.weights = p->rational ? p->w : NULL;
    return b;
}

static void pbox(tpiece *p)
{
    kerf_bezier b = pview(p);
    kerf_bezier_bbox_hull(&b, p->box, p->box + 2, NULL);
}

static void from_bezier(const kerf_bezier *b, tpiece *p, double *buf)
{
    size_t k;
    piece_init(p, buf);
    p->degree = b->degree;
    p->rational = b->weights != NULL;
    memcpy(p->pts, b->points, (b->degree + 1) * 2 * sizeof(double));
    for (k = 0; k <= b->degree; ++k) p->w[k] = b->weights ? b->weights[k] : 1.0;
    pbox(p);
}

/* A straight piece P -> Q of the given kind. */
static int push_line(plist *l, const double *P, const double *Q, int kind)
{
    tpiece t;
    double buf[PIECE_BUF];
    piece_init(&t, buf);
    t.degree = 1;
    t.pts[0] = P[0];
    t.pts[1] = P[1];
    t.pts[2] = Q[0];
    t.pts[3] = Q[1];
    t.w[0] = t.w[1] = 1;
    t.kind = kind;
    pbox(&t);
    return plist_push(l, &t);
}

/* The arc of radius R about C from angle a0 sweeping ang (signed, |ang| <
 * 4 pi / 3) as rational quadratics of at most 2 pi / 3 each, its ends
 * snapped to P and Q. */
static int push_arc(plist *l, const double *C, double R, double a0, double ang, const double *P,
                    const double *Q)
{
    int parts = fabs(ang) > 2.0 * KERF_PI / 3.0 ? 2 : 1, k;
    double step = ang / parts;
    tpiece t;
    double buf[PIECE_BUF];
    piece_init(&t, buf);
    for (k = 0; k < parts; ++k) {
        double s0 = a0 + k * step, s1 = s0 + step, h = 0.5 * step, m = s0 + h;
        t.degree = 2;
        t.rational = 1;
        t.pts[0] = k == 0 ? P[0] : C[0] + R * cos(s0);
        t.pts[1] = k == 0 ? P[1] : C[1] + R * sin(s0);
        t.pts[2] = C[0] + R / cos(h) * cos(m);
        t.pts[3] = C[1] + R / cos(h) * sin(m);
        t.pts[4] = k == parts - 1 ? Q[0] : C[0] + R * cos(s1);
        t.pts[5] = k == parts - 1 ? Q[1] : C[1] + R * sin(s1);
        t.w[0] = 1;
        t.w[1] = cos(h);
        t.w[2] = 1;
        pbox(&t);
        if (plist_push(l, &t)) return -1;
    }
    return 0;
}

/* 1 + d k(t) of segment s (k signed, positive where s turns left), from
 * its point and derivatives D at t: the factor of the offset's speed,
 * negative where it runs backwards. */
static double factor_of(const double *D, double d)
{
    double v2 = D[2] * D[2] + D[3] * D[3];
    if (!(v2 > 0)) return 1.0;
    return 1.0 + d * (D[2] * D[5] - D[3] * D[4]) / (v2 * sqrt(v2));
}

/* ... at t of s, its point and derivatives into D (6 doubles). */
static double speed_factor_d(const kerf_bezier *s, double d, double t, double *D)
{
    kerf_bezier_deriv(s, 2, t, D, NULL);
    return factor_of(D, d);
}

static double speed_factor(const kerf_bezier *s, double d, double t)
{
    double D[6];
    return speed_factor_d(s, d, t, D);
}

/* Segments push_evolute gives an evolute: polynomial of degree 2..11
 * (evolute degree 3n - 3), rational of degree 2..6 (6n - 6). */
static int has_evolute(const kerf_bezier *s)
{
    if (s->degree < 2) return 0;
    return s->weights ? 6 * s->degree - 6 <= KERF_MAX_DEGREE : 3 * s->degree - 3 <= KERF_MAX_DEGREE;
}

/* Where s's offset by d runs backwards at t (1 + d k < 0): its centre of
 * curvature there into Z (on the normal at t, within |d| on the side of d:
 * where the evolute piece ends on the end normal or cap through s(t), which
 * is split there -- for a circular arc the point its end normals cross at);
 * 0 otherwise. */
static int back_centre(const kerf_bezier *s, double d, double t, double *Z)
{
    double D[6], v2, c;
    if (!(speed_factor_d(s, d, t, D) < 0)) return 0;
    v2 = D[2] * D[2] + D[3] * D[3];
    c = D[2] * D[5] - D[3] * D[4];
    Z[0] = D[0] - v2 * D[3] / c;
    Z[1] = D[1] + v2 * D[2] / c;
    return 1;
}

/* The straight pieces A -> Z -> B (A -> B when Z is NULL) of the given kind. */
static int push_split(plist *l, const double *A, const double *B, const double *Z, int kind)
{
    if (!Z) return push_line(l, A, B, kind);
    return push_line(l, A, Z, kind) || push_line(l, Z, B, kind) ? -1 : 0;
}

/* The polygon c[0..n-1] (n = 3, 4) into sh, counter-clockwise, with its box. */
static void shape_set(jshape *sh, const double *const *c, int n)
{
    double area = 0.0;
    int k, ccw;
    for (k = 0; k < n; ++k) area += c[k][0] * c[(k + 1) % n][1] - c[k][1] * c[(k + 1) % n][0];
    ccw = area > 0;
    sh->n = n;
    sh->box[0] = sh->box[1] = HUGE_VAL;
    sh->box[2] = sh->box[3] = -HUGE_VAL;
    for (k = 0; k < n; ++k) {
        const double *src = c[ccw ? k : (n - k) % n];
        sh->v[k][0] = src[0];
        sh->v[k][1] = src[1];
        sh->box[0] = fmin(sh->box[0], src[0]);
        sh->box[1] = fmin(sh->box[1], src[1]);
        sh->box[2] = fmax(sh->box[2], src[0]);
        sh->box[3] = fmax(sh->box[3], src[1]);
    }
}

/* The distance between the end points of s. */
static double chord(const kerf_bezier *s)
{
    const double *p = s->points, *q = s->points + 2 * s->degree;
    return hypot(q[0] - p[0], q[1] - p[1]);
}

/* A join at corner V from P (end of one offset) to Q (start of the next);
 * a miter or bevel also writes its shape's polygon into sh (sh->n = 0
 * otherwise) and pushes the end normals V -> P and Q -> V, split where the
 * segments before and after (a, b) have their centres of curvature on them
 * (back_centre). */
static int push_join(plist *l, const double *V, const double *P, const double *Q, const double *tP,
                     const double *tQ, double d, const kerf_trim_options *o, const kerf_bezier *a,
                     const kerf_bezier *b, jshape *sh)
{
    double Za[2], Zb[2];
    double u[2] = { P[0] - V[0], P[1] - V[1] }, v[2] = { Q[0] - V[0], Q[1] - V[1] };
    double ang = atan2(u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1]);
    double R = fabs(d), turn = tP[0] * tQ[1] - tP[1] * tQ[0];
    int outer = turn * d > 0;
    double X[2];
    sh->n = 0;
    if (hypot(P[0] - Q[0], P[1] - Q[1]) == 0.0) return 0;
    if (tP[0] * tQ[0] + tP[1] * tQ[1] < KERF_TRIM_HAIRPIN) {
        /* the chain turns back (a cusp of the boundary, a stroke's hairpin):
         * the two segments leave the corner side by side, and which side
         * of them the offset is on is decided by how they part near it, by
         * angle and by curvature:
         *   (b(s) - a(-s)) . n / s = -turn + s (k_a + k_b) / 2
         * (n the right-hand normal of the incoming tangent, a(-s) the point
         * s back along a), at s half the least of |d| and the two chords:
         * where the parting is decided, before segments that meet again
         * (a lens) come back together.  At an exact reversal turn is 0 and
         * has no sign; where the two also part by nothing (a straight
         * hairpin) the offset rounds the tip.  The arc then runs through
         * V + |d| tP. */
        kerf_frame fa, fb;
        double sep = -turn, ca = chord(a), cb = chord(b), at = 0.5 * fmin(R, fmin(ca, cb));
        if (kerf_bezier_frame(a, 1.0, &fa, NULL) == KERF_OK && kerf_bezier_frame(b, 0.0, &fb, NULL) == KERF_OK)
            sep += 0.5 * at * (fa.curvature + fb.curvature);
        outer = sep * d < 0 || sep == 0.0;
        if (outer && o->join == KERF_JOIN_ROUND) {
            double a0 = atan2(u[1], u[0]), sweep = atan2(v[1], v[0]) - a0, tip = atan2(tP[1], tP[0]) - a0;
            while (sweep <= 0.0) sweep += 2 * KERF_PI;
            while (tip < 0.0) tip += 2 * KERF_PI;
            if (tip > sweep) sweep -= 2 * KERF_PI; /* the other way round */
            return push_arc(l, V, R, a0, sweep, P, Q);
        }
    }
    /* at an inner corner the raw offset's two sides cross: the straight
     * piece between them lies inside the offset region and is classified
     * like any raw piece (as a join against its corner it would survive at
     * corners that turn by a few degrees: its middle is nearer to the input
     * than |d| by |d| sin^2(ang / 2), nearer than the corner by less) */
    if (!outer) return push_line(l, P, Q, PIECE_OFFSET);
    /* round: an arc is at distance |d| from its corner: classified like any piece */
    if (o->join == KERF_JOIN_ROUND) return push_arc(l, V, R, atan2(u[1], u[0]), ang, P, Q);
    sh->n = 3;
    if (o->join == KERF_JOIN_MITER) {
        double den = tP[0] * tQ[1] - tP[1] * tQ[0];
        if (fabs(den) > 1e-12) {
            double w2[2] = { Q[0] - P[0], Q[1] - P[1] }, s = (w2[0] * tQ[1] - w2[1] * tQ[0]) / den;
            X[0] = P[0] + s * tP[0];
            X[1] = P[1] + s * tP[1];
            if (s > 0 && hypot(X[0] - V[0], X[1] - V[1]) <= o->miter_limit * R) sh->n = 4;
        }
    }
    /* (beyond the miter limit: a bevel) */
    if (sh->n == 4 ? push_line(l, P, X, PIECE_JOIN) || push_line(l, X, Q, PIECE_JOIN)
                   : push_line(l, P, Q, PIECE_JOIN))
        return -1;
    if (push_split(l, V, P, back_centre(a, d, 1.0, Za) ? Za : NULL, PIECE_NORMAL) ||
        push_split(l, Q, V, back_centre(b, d, 0.0, Zb) ? Zb : NULL, PIECE_NORMAL))
        return -1;
    {
        const double *c[4];
        c[0] = V;
        c[1] = P;
        c[2] = sh->n == 4 ? X : Q;
        c[3] = Q;
        shape_set(sh, c, sh->n);
    }
    return 0;
}

/* End cap at point E (parameter te of segment s) of an open chain, from P
 * (end of one side's offset) to Q (start of the other side's), T the
 * chain's unit tangent pointing out of the chain at E, R = |d|.  A butt or
 * square cap replaces the disc about E, like a miter or bevel the disc about
 * its corner: sh receives its polygon (square: the rectangle beyond the end;
 * butt: none, sh->n = 0) and the caller marks the chain's end; the square
 * cap's end normals E -> P and Q -> E are pieces too, and the end normal
 * (the butt cap) is split at s's centre of curvature where it lies on it. */
static int push_cap(plist *l, const double *E, const double *P, const double *Q, const double *T, double R,
                    int cap, const kerf_bezier *s, double te, jshape *sh)
{
    double Z[2], *z = back_centre(s, R, te, Z) || back_centre(s, -R, te, Z) ? Z : NULL;
    int zp; /* Z on E -> P (else on E -> Q) */
    sh->n = 0;
    zp = z && hypot(Z[0] - P[0], Z[1] - P[1]) < hypot(Z[0] - Q[0], Z[1] - Q[1]);
    if (cap == KERF_CAP_ROUND) {
        /* two quarter arcs about E through E + R T */
        double M[2] = { E[0] + R * T[0], E[1] + R * T[1] };
        const double *from[2] = { P, M }, *to[2] = { M, Q };
        int k;
        for (k = 0; k < 2; ++k) {
            double a0 = atan2(from[k][1] - E[1], from[k][0] - E[0]), a1 = atan2(to[k][1] - E[1], to[k][0] - E[0]);
            double sweep = a1 - a0;
            while (sweep > KERF_PI) sweep -= 2 * KERF_PI;
            while (sweep < -KERF_PI) sweep += 2 * KERF_PI;
            if (push_arc(l, E, R, a0, sweep, from[k], to[k]) != 0) return -1;
        }
        return 0;
    }
    if (cap == KERF_CAP_SQUARE) {
        double P2[2] = { P[0] + R * T[0], P[1] + R * T[1] }, Q2[2] = { Q[0] + R * T[0], Q[1] + R * T[1] };
        const double *c[4];
        c[0] = P;
        c[1] = P2;
        c[2] = Q2;
        c[3] = Q;
        shape_set(sh, c, 4);
        return push_line(l, P, P2, PIECE_JOIN) || push_line(l, P2, Q2, PIECE_JOIN) ||
                       push_line(l, Q2, Q, PIECE_JOIN) || push_split(l, E, P, zp ? z : NULL, PIECE_NORMAL) ||
                       push_split(l, Q, E, z && !zp ? z : NULL, PIECE_NORMAL)
                   ? -1
                   : 0;
    }
    return push_split(l, P, Q, z, PIECE_JOIN);
}

/* The cap at end point E of a stroked chain (push_cap), its pieces with the
 * input on their left; a butt or square cap's shape recorded with the
 * chain's end there (the end of segment seg: bit as in jshape.end).
 * Nonzero when out of memory. */
static int add_cap(plist *l, jlist *shapes, const double *E, const double *P, const double *Q, const double *T,
                   double R, int cap, const kerf_bezier *seg, unsigned bit)
{
    jshape sh;
    size_t first = l->count, k;
    if (push_cap(l, E, P, Q, T, R, cap, seg, bit == 1u ? 0.0 : 1.0, &sh)) return -1;
    for (k = first; k < l->count; ++k) l->p[k].side = 1;
    if (cap == KERF_CAP_ROUND) return 0;
    if (sh.n == 0) {
        /* butt: no polygon, only the end's disc gone */
        sh.box[0] = sh.box[1] = HUGE_VAL;
        sh.box[2] = sh.box[3] = -HUGE_VAL;
    }
    sh.seg[0] = seg->points;
    sh.end[0] = bit;
    sh.seg[1] = NULL;
    sh.end[1] = 0;
    if (jlist_push(shapes, &sh)) return -1;
    return 0;
}

/* Unit tangent of segment s at u (end points: the limit direction). */
static void unit_tangent(const kerf_bezier *s, double u, double *t)
{
    double d[6], L;
    kerf_bezier_deriv(s, 1, u, d, NULL);
    L = hypot(d[2], d[3]);
    if (L == 0.0) {
        kerf_bezier_deriv(s, 2, u, d, NULL);
        L = hypot(d[4], d[5]);
        t[0] = d[4] / L;
        t[1] = d[5] / L;
        return;
    }
    t[0] = d[2] / L;
    t[1] = d[3] / L;
}

/* Pieces of the rational rows h (x w, y w, w; degree m) over [0, 1] with
 * weights of one sign, halved until they are (at most `depth` times), in
 * Cartesian form with positive weights, pushed as evolute pieces. */
static int push_rows(plist *l, size_t m, const double *h, int depth)
{
    double left[3 * (KERF_MAX_DEGREE + 1)], right[3 * (KERF_MAX_DEGREE + 1)];
    size_t k;
    int pos = 1, neg = 1;
    for (k = 0; k <= m; ++k) {
        pos = pos && h[3 * k + 2] > 0;
        neg = neg && h[3 * k + 2] < 0;
    }
    if (pos || neg) {
        tpiece t;
        double buf[PIECE_BUF];
        piece_init(&t, buf);
        t.degree = m;
        t.rational = 1;
        t.kind = PIECE_EVOLUTE;
        for (k = 0; k <= m; ++k) {
            double w = h[3 * k + 2];
            t.pts[2 * k] = h[3 * k] / w;
            t.pts[2 * k + 1] = h[3 * k + 1] / w;
            t.w[k] = fabs(w);
        }
        pbox(&t);
        return plist_push(l, &t);
    }
    if (depth == 0) return 0; /* the weight vanishes in there: left out */
    kerf__split_rows(m, 3, h, 0.5, left, right);
    return push_rows(l, m, left, depth - 1) || push_rows(l, m, right, depth - 1) ? -1 : 0;
}

/* Samples along a segment for the stretches where 1 + d k < 0. */
#define KERF_TRIM_EVOLUTE_SAMPLES 64

/* The parameter between a (factor < 0) and b (factor >= 0) where s's speed
 * factor changes sign (bisection; the offset's cusp there). */
static double factor_root(const kerf_bezier *s, double d, double a, double b)
{
    int it;
    for (it = 0; it < 60 && fabs(b - a) > 1e-14; ++it) {
        double mid = 0.5 * (a + b);
        if (speed_factor(s, d, mid) < 0)
            a = mid;
        else
            b = mid;
    }
    return b;
}

/* The Bernstein polynomial c of degree N, whose true degree is below N,
 * in degree N - 1 (out): the two recursions of degree elevation solved from
 * the left for the first half of the coefficients and from the right for
 * the second, each dividing by the larger factor (stable). */
static void bern_lower(size_t N, const double *c, double *out)
{
    double left[3 * KERF_MAX_DEGREE + 1], right[3 * KERF_MAX_DEGREE + 1];
    size_t i;
    left[0] = c[0];
    for (i = 1; i < N; ++i) left[i] = ((double)N * c[i] - (double)i * left[i - 1]) / (double)(N - i);
    right[N - 1] = c[N];
    for (i = N - 1; i >= 1; --i) right[i - 1] = ((double)N * c[i] - (double)(N - i) * right[i]) / (double)i;
    for (i = 0; i < N; ++i) out[i] = 2 * i < N ? left[i] : right[i];
}

/* The first and second derivatives' Bernstein coefficients of c (degree n):
 * d1 (degree n - 1), d2 (degree n - 2). */
static void bern_derivs(size_t n, const double *c, double *d1, double *d2)
{
    size_t i;
    for (i = 0; i < n; ++i) d1[i] = (double)n * (c[i + 1] - c[i]);
    for (i = 0; i + 1 < n; ++i) d2[i] = (double)(n - 1) * (d1[i + 1] - d1[i]);
}

/* The evolute e = x + |x'|^2 J x' / (x' x x'') of segment s (degree n >= 2)
 * as homogeneous rows h (x w, y w, w), stride 3; returns its degree.
 * Polynomial: x c - v2 y', y c + v2 x', c with c = x' x x'' (degree
 * 2n - 3) and v2 = |x'|^2, degree 3n - 3.  Rational, from the homogeneous
 * X = (X, Y, W): x' = Q / W^2 with Q = X' W - X W' (true degree 2n - 2)
 * and x' x x'' = det(X, X', X'') / W^3 (true degree 3n - 6), so e is
 * (X W^2 det - |Q|^2 Qy, Y W^2 det + |Q|^2 Qx, W^3 det), degree 6n - 6 (an
 * ellipse's, a sextic). */
static size_t evolute_rows(const kerf_bezier *s, double *h)
{
    enum { M = 3 * KERF_MAX_DEGREE + 1 };
    size_t n = s->degree, m, i;
    double t1[2 * M], t2[2 * M];
    if (!s->weights) {
        double px[KERF_MAX_DEGREE + 1], py[KERF_MAX_DEGREE + 1], x1[2][KERF_MAX_DEGREE], x2[2][KERF_MAX_DEGREE];
        double c[2 * KERF_MAX_DEGREE], v2[2 * KERF_MAX_DEGREE], wr[M];
        m = 3 * n - 3;
        for (i = 0; i <= n; ++i) {
            px[i] = s->points[2 * i];
            py[i] = s->points[2 * i + 1];
        }
        bern_derivs(n, px, x1[0], x2[0]);
        bern_derivs(n, py, x1[1], x2[1]);
        /* c = x' x x'' (degree 2n - 3), v2 = |x'|^2 (degree 2n - 2) */
        kerf__bern_mul(n - 1, x1[0], n - 2, x2[1], t1);
        kerf__bern_mul(n - 1, x1[1], n - 2, x2[0], t2);
        for (i = 0; i <= 2 * n - 3; ++i) c[i] = t1[i] - t2[i];
        kerf__bern_mul(n - 1, x1[0], n - 1, x1[0], t1);
        kerf__bern_mul(n - 1, x1[1], n - 1, x1[1], t2);
        for (i = 0; i <= 2 * n - 2; ++i) v2[i] = t1[i] + t2[i];
        kerf__bern_mul(n, px, 2 * n - 3, c, t1);
        kerf__bern_mul(2 * n - 2, v2, n - 1, x1[1], t2);
        for (i = 0; i <= m; ++i) h[3 * i] = t1[i] - t2[i];
        kerf__bern_mul(n, py, 2 * n - 3, c, t1);
        kerf__bern_mul(2 * n - 2, v2, n - 1, x1[0], t2);
        for (i = 0; i <= m; ++i) h[3 * i + 1] = t1[i] + t2[i];
        kerf__elevate_rows(2 * n - 3, 1, c, n, wr);
        for (i = 0; i <= m; ++i) h[3 * i + 2] = wr[i];
        return m;
    } else {
        double X[3][KERF_MAX_DEGREE + 1], X1[3][KERF_MAX_DEGREE], X2[3][KERF_MAX_DEGREE];
        double Q[2][2 * KERF_MAX_DEGREE], det[M], minor[2 * KERF_MAX_DEGREE], v2[M], w2d[M], tmp[M];
        size_t k, a, b;
        m = 6 * n - 6;
        for (i = 0; i <= n; ++i) {
            X[2][i] = s->weights[i];
            X[0][i] = s->points[2 * i] * s->weights[i];
            X[1][i] = s->points[2 * i + 1] * s->weights[i];
        }
        for (k = 0; k < 3; ++k) bern_derivs(n, X[k], X1[k], X2[k]);
        /* Q = X' W - X W' (degree 2n - 1, true 2n - 2) */
        for (k = 0; k < 2; ++k) {
            kerf__bern_mul(n - 1, X1[k], n, X[2], t1);
            kerf__bern_mul(n, X[k], n - 1, X1[2], t2);
            for (i = 0; i <= 2 * n - 1; ++i) t1[i] -= t2[i];
            bern_lower(2 * n - 1, t1, Q[k]);
        }
        /* det(X, X', X'') = sum over the rows of X_k (X'_a X''_b - X'_b X''_a),
         * (k, a, b) cyclic (degree 3n - 3, true 3n - 6) */
        for (i = 0; i <= 3 * n - 3; ++i) det[i] = 0.0;
        for (k = 0; k < 3; ++k) {
            a = (k + 1) % 3;
            b = (k + 2) % 3;
            kerf__bern_mul(n - 1, X1[a], n - 2, X2[b], t1);
            kerf__bern_mul(n - 1, X1[b], n - 2, X2[a], t2);
            for (i = 0; i <= 2 * n - 3; ++i) minor[i] = t1[i] - t2[i];
            kerf__bern_mul(n, X[k], 2 * n - 3, minor, t1);
            for (i = 0; i <= 3 * n - 3; ++i) det[i] += t1[i];
        }
        for (k = 3 * n - 3; k > 3 * n - 6; --k) {
            bern_lower(k, det, tmp);
            memcpy(det, tmp, k * sizeof(double));
        }
        /* v2 = |Q|^2 (degree 4n - 4); w2d = W^2 det (degree 5n - 6) */
        kerf__bern_mul(2 * n - 2, Q[0], 2 * n - 2, Q[0], t1);
        kerf__bern_mul(2 * n - 2, Q[1], 2 * n - 2, Q[1], t2);
        for (i = 0; i <= 4 * n - 4; ++i) v2[i] = t1[i] + t2[i];
        kerf__bern_mul(n, X[2], n, X[2], t1);
        kerf__bern_mul(2 * n, t1, 3 * n - 6, det, w2d);
        for (k = 0; k < 2; ++k) {
            kerf__bern_mul(n, X[k], 5 * n - 6, w2d, t1);
            kerf__bern_mul(4 * n - 4, v2, 2 * n - 2, Q[1 - k], t2);
            for (i = 0; i <= m; ++i) h[3 * i + k] = k == 0 ? t1[i] - t2[i] : t1[i] + t2[i];
        }
        kerf__bern_mul(n, X[2], 5 * n - 6, w2d, t1);
        for (i = 0; i <= m; ++i) h[3 * i + 2] = t1[i];
        return m;
    }
}

/* The larger side of segment s's control box. */
static double seg_size(const kerf_bezier *s)
{
    double lo[2], hi[2];
    kerf_bezier_bbox_hull(s, lo, hi, NULL);
    return fmax(hi[0] - lo[0], hi[1] - lo[1]);
}

/* Whether the rows h (degree m) are one point: a circular arc's evolute
 * (its centre) -- within 1e-9 of the segment's size. */
static int rows_one_point(size_t m, const double *h, double size)
{
    double x0, y0;
    size_t i;
    if (h[2] == 0.0) return 0;
    x0 = h[0] / h[2];
    y0 = h[1] / h[2];
    for (i = 1; i <= m; ++i) {
        double w = h[3 * i + 2];
        if (w == 0.0 || fabs(h[3 * i] / w - x0) > 1e-9 * size || fabs(h[3 * i + 1] / w - y0) > 1e-9 * size)
            return 0;
    }
    return 1;
}

/* The evolute of segment s (its centres of curvature) over each stretch
 * where its offset by d runs backwards (1 + d k < 0, between two of the
 * offset's cusps or a cusp and an end), as raw pieces in s's direction: next
 * to a miter or bevel corner, where the disc about the corner no longer
 * covers it, the evolute can be the edge of the band (trimming.md, step 2).
 * Segments of has_evolute (evolute_rows); a circular arc's evolute is a
 * point, its centre, and gives no piece. */
static int push_evolute(plist *l, const kerf_bezier *s, double d)
{
    double h[3 * (KERF_MAX_DEGREE + 1)], lo[3 * (KERF_MAX_DEGREE + 1)], hi[3 * (KERF_MAX_DEGREE + 1)];
    double start = -1.0, prev = 0.0;
    size_t m;
    int k, neg;
    if (!has_evolute(s)) return 0;
    m = evolute_rows(s, h);
    if (s->weights && rows_one_point(m, h, seg_size(s))) return 0;
    /* the stretches, by samples and bisection at each change of sign */
    neg = speed_factor(s, d, 0.0) < 0;
    if (neg) start = 0.0;
    for (k = 1; k <= KERF_TRIM_EVOLUTE_SAMPLES; ++k) {
        double t = (double)k / KERF_TRIM_EVOLUTE_SAMPLES, a, b;
        int now = speed_factor(s, d, t) < 0;
        if (now && !neg) start = factor_root(s, d, t, prev);
        if (now == neg && k < KERF_TRIM_EVOLUTE_SAMPLES) {
            prev = t;
            continue;
        }
        if (!now && neg) {
            /* a stretch [start, its end] */
            a = start;
            b = factor_root(s, d, prev, t);
        } else if (now && k == KERF_TRIM_EVOLUTE_SAMPLES) {
            a = start;
            b = 1.0;
        } else {
            neg = now;
            prev = t;
            continue;
        }
        neg = now;
        prev = t;
        if (!(b > a)) continue;
        kerf__split_rows(m, 3, h, a, lo, hi);
        if (b < 1) {
            double keep[3 * (KERF_MAX_DEGREE + 1)];
            memcpy(keep, hi, 3 * (m + 1) * sizeof(double));
            kerf__split_rows(m, 3, keep, (b - a) / (1.0 - a), lo, hi);
            if (push_rows(l, m, lo, 8)) return -1;
        } else if (push_rows(l, m, hi, 8)) {
            return -1;
        }
    }
    return 0;
}

enum { EVO_WANT = 1, EVO_G1_AFTER = 2 };

/* One loop's raw offset under construction (raw_loop). */
typedef struct {
    const kerf_curve *loop, *src;
    kerf_curve *off; /* the loop's offset */
    int reversed, closed;
    int shaped; /* this loop's joins or caps can make shapes (push_join, add_cap) */
    double d, tol;
    const kerf_trim_options *o;
    plist *l;
    jlist *shapes;
    /* per segment: EVO_WANT, next to a miter or bevel corner or a butt or
     * square end (it gets its evolute); EVO_G1_AFTER, G1 at its end joint */
    unsigned char *evo;
    size_t n, m, next; /* input segments, offset segments, the next offset segment */
} rawctx;

/* The offset segments of input segment `in` (parameters a..b) appended as
 * pieces (output segments are in order, grouped by input segment);
 * nonzero when out of memory. */
static int raw_pieces(rawctx *R, const kerf_bezier *in, double a, double b)
{
    while (R->next < R->m) {
        kerf_bezier s;
        double sa, sb;
        tpiece t;
        double buf[PIECE_BUF];
        kerf_curve_segment(R->off, R->next, &s, &sa, &sb, NULL);
        if (0.5 * (sa + sb) > b) break;
        from_bezier(&s, &t, buf);
        /* (rational segments only: a circular arc's backward offset is the
         * outer edge of the fan of its normals, and an ellipse arc's can be
         * the band's edge between its evolute and the corner (the elliptic
         * crescent at d = 2.6); a polynomial one's band edge there is its
         * evolute piece; and only where joins or caps make shapes, the
         * flag's one use) */
        t.backward = R->shaped && in && in->weights && b > a &&
                     speed_factor(in, R->d, (0.5 * (sa + sb) - a) / (b - a)) < 0;
        ++R->next;
        if (degenerate(&t, 1e-3 * R->tol)) continue;
        if (plist_push(R->l, &t)) return -1;
    }
    return 0;
}

/* The join after input segment i (`in`) to the next, unless G1 there, and
 * its shape; nonzero when out of memory. */
static int raw_join(rawctx *R, size_t i, const kerf_bezier *in)
{
    int32_t g = kerf__joint_continuity(R->loop, i, R->tol, 1e-9, KERF_G1, NULL);
    size_t j = (i + 1) % R->n, fi = R->next < R->m ? R->next : 0;
    kerf_bezier sj, last, first;
    double V[2], P[2], Q[2], tP[2], tQ[2];
    jshape sh;
    if (g >= KERF_G1) {
        R->evo[i] |= EVO_G1_AFTER;
        return 0;
    }
    kerf_curve_segment(R->loop, j, &sj, NULL, NULL, NULL);
    kerf__eval_point(in, 1.0, V);
    unit_tangent(in, 1.0, tP);
    unit_tangent(&sj, 0.0, tQ);
    if (R->next > 0) {
        kerf_curve_segment(R->off, R->next - 1, &last, NULL, NULL, NULL);
        kerf__eval_point(&last, 1.0, P);
    } else {
        /* no offset segment ends here yet (the first input segments'
         * offsets were too short to keep): the exact offset point, on the
         * right-hand normal */
        P[0] = V[0] + R->d * tP[1];
        P[1] = V[1] - R->d * tP[0];
    }
    kerf_curve_segment(R->off, fi, &first, NULL, NULL, NULL);
    kerf__eval_point(&first, 0.0, Q);
    if (push_join(R->l, V, P, Q, tP, tQ, R->d, R->o, in, &sj, &sh)) return -1;
    if (sh.n > 0) {
        /* the corner ends segment i and starts segment j (in src's
         * direction the other way round when reversed) */
        kerf_bezier s0, s1;
        size_t n = R->n;
        kerf_curve_segment(R->src, R->reversed ? n - 1 - i : i, &s0, NULL, NULL, NULL);
        kerf_curve_segment(R->src, R->reversed ? n - 1 - j : j, &s1, NULL, NULL, NULL);
        sh.seg[0] = s0.points;
        sh.seg[1] = s1.points;
        sh.end[0] = R->reversed ? 1u : 2u;
        sh.end[1] = R->reversed ? 2u : 1u;
        if (R->shapes && jlist_push(R->shapes, &sh)) return -1;
        R->evo[i] |= EVO_WANT;
        R->evo[j] |= EVO_WANT;
    }
    return 0;
}

/* A stretch where the offset turns back can run on across a G1 joint (an
 * ellipse's vertex between its quarter arcs): its evolute goes on along
 * the next segment, which gets one too. */
static void spread_evolutes(rawctx *R)
{
    size_t i, n = R->n;
    int changed = 1;
    while (changed) {
        changed = 0;
        for (i = 0; i < n && (i + 1 < n || R->closed); ++i) {
            size_t j = (i + 1) % n;
            kerf_bezier si, sj;
            if (!(R->evo[i] & EVO_G1_AFTER) || (R->evo[i] & EVO_WANT) == (R->evo[j] & EVO_WANT)) continue;
            kerf_curve_segment(R->loop, i, &si, NULL, NULL, NULL);
            kerf_curve_segment(R->loop, j, &sj, NULL, NULL, NULL);
            if (R->evo[i] & EVO_WANT ? speed_factor(&si, R->d, 1.0) < 0 : speed_factor(&sj, R->d, 0.0) < 0) {
                R->evo[i] |= EVO_WANT;
                R->evo[j] |= EVO_WANT;
                changed = 1;
            }
        }
    }
}

/* The pieces of R->off with its joins, then the evolutes where the
 * wanted segments' offsets turn back; nonzero when out of memory. */
static int raw_build(rawctx *R)
{
    size_t i, n = R->n;
    for (i = 0; i < n; ++i) {
        double a, b;
        kerf_bezier in;
        kerf_curve_segment(R->loop, i, &in, &a, &b, NULL);
        if (raw_pieces(R, &in, a, b)) return -1;
        if ((i + 1 < n || R->closed) && raw_join(R, i, &in)) return -1;
    }
    if (raw_pieces(R, NULL, 0.0, HUGE_VAL)) return -1; /* (the rest: past the last input segment) */
    if (R->shaped) spread_evolutes(R);
    for (i = 0; i < n; ++i) {
        kerf_bezier s;
        if (!(R->evo[i] & EVO_WANT)) continue;
        kerf_curve_segment(R->loop, i, &s, NULL, NULL, NULL);
        if (push_evolute(R->l, &s, R->d)) return -1;
    }
    return 0;
}

/* Raw offset of one loop with joins, appended to l; the shapes of its miter
 * and bevel joins appended to shapes (src: the region's loop, which is loop
 * or, reversed, loop's reversed copy -- the shapes name src's segments). */
static kerf_status raw_loop(const kerf_curve *loop, const kerf_curve *src, int reversed, double d, double tol,
                            double raw, const kerf_trim_options *o, const kerf_allocator *alloc, plist *l,
                            jlist *shapes, int *missed)
{
    kerf_offset_options oo = KERF_OFFSET_OPTIONS_INIT;
    kerf_report rep = KERF_REPORT_INIT;
    size_t i, first_piece = l->count;
    kerf_status st;
    rawctx R;
    memset(&R, 0, sizeof R);
    R.loop = loop;
    R.src = src;
    R.reversed = reversed;
    R.closed = kerf_curve_is_closed(loop);
    R.shaped = o->join != KERF_JOIN_ROUND || (!R.closed && o->outline && o->cap != KERF_CAP_ROUND);
    R.d = d;
    R.tol = tol;
    R.o = o;
    R.l = l;
    R.shapes = shapes;
    R.n = kerf_curve_segment_count(loop);
    oo.method = o->method;
    R.evo = (unsigned char *)kerf__alloc(alloc, R.n);
    if (!R.evo) return KERF_ERR_NOMEM;
    memset(R.evo, 0, R.n);
    if (!R.closed && o->outline && o->cap != KERF_CAP_ROUND) R.evo[0] = R.evo[R.n - 1] = EVO_WANT;
    st = kerf_curve_offset(loop, d, raw * tol, &oo, alloc, &R.off, &rep);
    if (st < 0) {
        kerf__free(alloc, R.evo);
        return st;
    }
    if (st > 0) *missed = 1;
    R.m = kerf_curve_segment_count(R.off);
    st = raw_build(&R) ? KERF_ERR_NOMEM : KERF_OK;
    if (st == KERF_OK)
        for (i = first_piece; i < l->count; ++i) l->p[i].side = d > 0 ? 1 : -1;
    kerf_curve_free(R.off);
    kerf__free(alloc, R.evo);
    return st;
}

/* ---- cutting, classifying, chaining ------------------------------------------- */

static void pend(const tpiece *p, int last, double *x);

typedef struct {
    double *u;
    size_t count, cap;
} ulist;

static int ulist_push(const kerf_allocator *a, ulist *l, double u)
{
    if (l->count == l->cap) {
        size_t nc = l->cap ? 2 * l->cap : 8;
        double *nu = (double *)kerf__enlarge(a, l->u, l->count, nc, sizeof *nu);
        if (!nu) return -1;
        l->u = nu;
        l->cap = nc;
    }
    l->u[l->count++] = u;
    return 0;
}

/* Sort piece indices by their boxes' smallest x (bottom-up merge sort: qsort
 * has no context argument, and a global would break reentrancy). */
/* For each raw piece i, the pieces j > i whose boxes come within tol of
 * its box (not two cutters): j[first[i] .. first[i + 1]), ascending. */
typedef struct {
    const kerf_allocator *alloc;
    size_t *first, *j, count, cap;
} pair_list;

static void pair_list_free(pair_list *l)
{
    kerf__free(l->alloc, l->first);
    kerf__free(l->alloc, l->j);
}

/* Returns 0, or -1 when out of memory (l freed by the caller). */
static int near_pairs(const plist *raw, double tol, pair_list *l)
{
    size_t i, k, n = raw->count, *hit;
    double *boxes = (double *)kerf__alloc(l->alloc, (n ? n : 1) * 4 * sizeof(double));
    kerf__boxtree *tree;
    l->first = (size_t *)kerf__alloc(l->alloc, (n + 1) * sizeof(size_t));
    hit = (size_t *)kerf__alloc(l->alloc, (n ? n : 1) * sizeof(size_t));
    if (!boxes || !l->first || !hit) {
        kerf__free(l->alloc, boxes);
        kerf__free(l->alloc, hit);
        return -1;
    }
    for (i = 0; i < n; ++i) memcpy(boxes + 4 * i, raw->p[i].box, 4 * sizeof(double));
    tree = kerf__boxtree_new(boxes, n, l->alloc);
    kerf__free(l->alloc, boxes);
    if (!tree) {
        kerf__free(l->alloc, hit);
        return -1;
    }
    for (i = 0; i < n; ++i) {
        const double *b = raw->p[i].box;
        double q[4];
        size_t m;
        kerf__box_grown(b, tol, q);
        l->first[i] = l->count;
        m = kerf__boxtree_after(tree, q, i, hit);
        for (k = 0; k < m; ++k) {
            if (raw->p[i].cutter && raw->p[hit[k]].cutter) continue;
            if (l->count == l->cap) {
                size_t cap = l->cap ? 2 * l->cap : 64;
                size_t *p = (size_t *)kerf__enlarge(l->alloc, l->j, l->count, cap, sizeof *p);
                if (!p) {
                    kerf__boxtree_free(tree);
                    kerf__free(l->alloc, hit);
                    return -1;
                }
                l->j = p;
                l->cap = cap;
            }
            l->j[l->count++] = hit[k];
        }
    }
    l->first[n] = l->count;
    kerf__boxtree_free(tree);
    kerf__free(l->alloc, hit);
    return 0;
}

static int cmp_double(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return a < b ? -1 : (a > b ? 1 : 0);
}

static int boxes_near(const double *a, const double *b, double g)
{
    return !(a[0] - g > b[2] || b[0] - g > a[2] || a[1] - g > b[3] || b[1] - g > a[3]);
}

/* The input's segments sorted by their boxes' smallest x, for distance
 * queries within a radius (the classification only needs to know whether
 * the input comes closer than |d|). */
typedef struct {
    kerf_bezier seg;
    double box[4];
    unsigned skip; /* its ends at miter or bevel corners (jshape.end bits): their discs do not count */
} iseg;

typedef struct {
    iseg *s;
    size_t n;
    kerf__boxtree *tree; /* over the segments' boxes (s's order) */
} input_index;

static int cmp_iseg_points(const void *x, const void *y)
{
    uintptr_t a = (uintptr_t)(*(const iseg *const *)x)->seg.points, b = (uintptr_t)(*(const iseg *const *)y)->seg.points;
    return a < b ? -1 : (a > b ? 1 : 0);
}

/* The index of the region's segments, with the ends at the join shapes'
 * corners marked (shapes may be empty) and, when there are shapes, the ends
 * at G1 joints too (within tol): the region there is the bands, the disc
 * about a point inside a smooth chain is no part of it (its normals are). */
static int index_build(const kerf_region *in, const jlist *shapes, double tol, const kerf_allocator *alloc,
                       input_index *ix)
{
    size_t i, k, n = 0;
    for (i = 0; i < in->count; ++i) n += kerf_curve_segment_count(in->loops[i]);
    ix->s = (iseg *)kerf__alloc(alloc, (n ? n : 1) * sizeof(iseg));
    ix->n = 0;
    if (!ix->s) return -1;
    for (i = 0; i < in->count; ++i) {
        const kerf_curve *c = in->loops[i];
        size_t ns = kerf_curve_segment_count(c), base = ix->n;
        for (k = 0; k < ns; ++k) {
            iseg *e = &ix->s[ix->n++];
            kerf_curve_segment(c, k, &e->seg, NULL, NULL, NULL);
            kerf_bezier_bbox_hull(&e->seg, e->box, e->box + 2, NULL);
            e->skip = 0;
        }
        /* joint k ends segment k and starts the next one (before sorting,
         * the loop's segments are ix->s[base..]) */
        for (k = 0; shapes->count > 0 && k < ns; ++k)
            if ((k + 1 < ns || kerf_curve_is_closed(c)) &&
                kerf__joint_continuity(c, k, tol, 1e-9, KERF_G1, NULL) >= KERF_G1) {
                ix->s[base + k].skip |= 2u;
                ix->s[base + (k + 1) % ns].skip |= 1u;
            }
    }
    {
        double *boxes = (double *)kerf__alloc(alloc, (ix->n ? ix->n : 1) * 4 * sizeof(double));
        if (!boxes) return -1;
        for (i = 0; i < ix->n; ++i) memcpy(boxes + 4 * i, ix->s[i].box, 4 * sizeof(double));
        ix->tree = kerf__boxtree_new(boxes, ix->n, alloc);
        kerf__free(alloc, boxes);
        if (!ix->tree) return -1;
    }
    if (shapes->count > 0 && ix->n > 0) {
        /* the shapes name their segments by points array: found by bisection */
        iseg **by = (iseg **)kerf__alloc(alloc, ix->n * sizeof(iseg *));
        if (!by) return -1;
        for (i = 0; i < ix->n; ++i) by[i] = &ix->s[i];
        qsort(by, ix->n, sizeof(iseg *), cmp_iseg_points);
        for (i = 0; i < shapes->count; ++i)
            for (k = 0; k < 2; ++k) {
                iseg key, *kp = &key, **hit;
                key.seg.points = shapes->s[i].seg[k];
                hit = (iseg **)bsearch(&kp, by, ix->n, sizeof(iseg *), cmp_iseg_points);
                if (hit) (*hit)->skip |= shapes->s[i].end[k];
            }
        kerf__free(alloc, by);
    }
    return 0;
}

/* Whether the Bernstein polynomial c (degree m) takes a negative value on
 * [0, 1]: no when every coefficient is >= 0 (the polynomial lies in their
 * convex hull), yes when an end value or the midpoint value is negative,
 * otherwise decided on both halves; -1 when still undecided after `depth`
 * halvings. */
static int bern_negative(size_t m, const double *c, int depth)
{
    double lo[2 * KERF_TRIM_CLOSE_DEGREE + 1], hi[2 * KERF_TRIM_CLOSE_DEGREE + 1];
    size_t i;
    int all = 1, r1, r2;
    if (c[0] < 0 || c[m] < 0) return 1;
    for (i = 1; i < m && all; ++i) all = c[i] >= 0;
    if (all) return 0;
    if (depth == 0) return -1;
    kerf__bern_halve(m, c, lo, hi); /* lo[m] = hi[0]: the midpoint value */
    if (lo[m] < 0) return 1;
    r1 = bern_negative(m, lo, depth - 1);
    if (r1 == 1) return 1;
    r2 = bern_negative(m, hi, depth - 1);
    if (r2 == 1) return 1;
    return r1 < 0 || r2 < 0 ? -1 : 0;
}

/* Whether some point of segment s is nearer than r to q: the sign of
 * D(t) = |A(t) - q w(t)|^2 - r^2 w(t)^2 in Bernstein form (A, w the
 * homogeneous points and weight, w > 0: D < 0 exactly where the distance is
 * below r), degree 2n; -1 when undecided (degree above
 * KERF_TRIM_CLOSE_DEGREE, or the depth limit: distance within rounding of r). */
static int seg_closer(const kerf_bezier *s, const double *q, double r)
{
    double X[KERF_TRIM_CLOSE_DEGREE + 1], Y[KERF_TRIM_CLOSE_DEGREE + 1], W[KERF_TRIM_CLOSE_DEGREE + 1];
    double D[2 * KERF_TRIM_CLOSE_DEGREE + 1], cn[KERF_TRIM_CLOSE_DEGREE + 1], c2n[2 * KERF_TRIM_CLOSE_DEGREE + 1];
    double r2 = r * r;
    size_t n = s->degree, i, j;
    if (n > KERF_TRIM_CLOSE_DEGREE || s->dim != 2) return -1;
    /* the products in one pass: with the binomials folded into the factors,
     * D_k = sum over i + j = k of (X_i X_j + Y_i Y_j - r^2 W_i W_j) / C(2n, k);
     * integral, the weight terms sum to r^2 (Vandermonde's identity) */
    kerf__binom_row(n, cn);
    kerf__binom_row(2 * n, c2n);
    for (i = 0; i <= n; ++i) {
        double w = s->weights ? s->weights[i] : 1.0;
        X[i] = cn[i] * w * (s->points[2 * i] - q[0]);
        Y[i] = cn[i] * w * (s->points[2 * i + 1] - q[1]);
        W[i] = cn[i] * w;
    }
    for (i = 0; i <= 2 * n; ++i) D[i] = 0.0;
    for (i = 0; i <= n; ++i) {
        double xi = X[i], yi = Y[i], wi = s->weights ? r2 * W[i] : 0.0;
        for (j = 0; j <= n; ++j) D[i + j] += xi * X[j] + yi * Y[j] - wi * W[j];
    }
    {
        double big = 0.0;
        for (i = 0; i <= 2 * n; ++i) {
            D[i] = D[i] / c2n[i] - (s->weights ? 0.0 : r2);
            big = fmax(big, fabs(D[i]));
        }
        /* coefficients so large next to r^2 that their rounding (~1e-15 of
         * them) is no longer small next to the margin the classification
         * decides by: undecided, the nearest point decides (an arc of
         * radius 1e8 offset by 1 read every raw piece as too near, and the
         * offset vanished) */
        if (big > KERF_TRIM_CLOSE_RANGE * r2) return -1;
    }
    return bern_negative(2 * n, D, KERF_TRIM_CLOSE_DEPTH);
}

/* Whether segment s is nearer than r to q (its box b first): by
 * seg_closer, by the nearest point where that cannot decide.  With ends in
 * skip (at miter or bevel corners), only its band and its other ends count
 * (kerf__bezier_band), once seg_closer finds it nearer at all. */
static int one_closer(const kerf_bezier *s, const double *b, const double *q, double r, unsigned skip)
{
    double dx = fmax(0.0, fmax(b[0] - q[0], q[0] - b[2])), dy = fmax(0.0, fmax(b[1] - q[1], q[1] - b[3])), dist;
    int c;
    if (hypot(dx, dy) >= r) return 0;
    c = seg_closer(s, q, r);
    if (c == 0) return 0;
    if (skip) return kerf__bezier_band(s, q, r, skip);
    if (c == 1) return 1;
    return kerf_bezier_nearest(s, q, NULL, NULL, &dist, NULL) == KERF_OK && dist < r;
}

/* Whether the input comes nearer than r to q (r <= 0: never), the segments
 * whose boxes are within r tested. */
typedef struct {
    const input_index *ix;
    const double *q;
    double r;
} closer_query;

static int closer_hit(void *ctx, size_t k)
{
    const closer_query *c = (const closer_query *)ctx;
    const iseg *e = &c->ix->s[k];
    return one_closer(&e->seg, e->box, c->q, c->r, e->skip);
}

static int input_closer(const input_index *ix, const double *q, double r)
{
    closer_query c;
    if (!(r > 0)) return 0;
    c.ix = ix;
    c.q = q;
    c.r = r;
    return kerf__boxtree_near(ix->tree, q, r, closer_hit, &c);
}

static int cmp_jshape(const void *x, const void *y)
{
    double a = ((const jshape *)x)->box[0], b = ((const jshape *)y)->box[0];
    return a < b ? -1 : (a > b ? 1 : 0);
}

/* Whether q lies strictly inside one of the join shapes (sorted by their
 * boxes' smallest x). */
typedef struct {
    const jlist *sh;
    const double *q;
} shape_query;

static int shape_hit(void *ctx, size_t k)
{
    const shape_query *sq = (const shape_query *)ctx;
    const jshape *j = &sq->sh->s[k];
    const double *q = sq->q;
    int e, in = 1;
    if (j->n < 3 || q[0] < j->box[0] || q[0] >= j->box[2] || q[1] <= j->box[1] || q[1] >= j->box[3]) return 0;
    for (e = 0; e < j->n && in; ++e) {
        const double *a = j->v[e], *b = j->v[(e + 1) % j->n];
        in = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]) > 0;
    }
    return in;
}

static int in_shape(const jlist *sh, const double *q)
{
    shape_query sq;
    double pb[4];
    if (!sh->tree) return 0;
    sq.sh = sh;
    sq.q = q;
    pb[0] = pb[2] = q[0];
    pb[1] = pb[3] = q[1];
    return kerf__boxtree_query(sh->tree, pb, shape_hit, &sq);
}

/* An end point of a piece: its end control point. */
static void pend(const tpiece *p, int last, double *x)
{
    const double *q = p->pts + (last ? 2 * p->degree : 0);
    x[0] = q[0];
    x[1] = q[1];
}

/* ---- fillets at the corners trimming leaves -------------------------------------- */

typedef struct {
    kerf_bezier a, b;
    double rs; /* signed radius: + on the left of both pieces */
} fillet_ctx;

/* The centre offset o(s) = c(s) + rs n(s) (n the left normal) and
 * o'(s) = c'(s) (1 - rs k(s)); *g = 1 - rs k. */
static void centre_offset(const kerf_bezier *c, double rs, double s, double *o, double *o1, double *g)
{
    double D[6], v, k;
    kerf_bezier_deriv(c, 2, s, D, NULL);
    v = hypot(D[2], D[3]);
    k = v > 0 ? (D[2] * D[5] - D[3] * D[4]) / (v * v * v) : 0.0;
    *g = 1.0 - rs * k;
    o[0] = D[0] - rs * D[3] / v;
    o[1] = D[1] + rs * D[2] / v;
    o1[0] = D[2] * *g;
    o1[1] = D[3] * *g;
}

static int fillet_fn(void *ctx, const double *x, double *f, double *jac)
{
    const fillet_ctx *c = (const fillet_ctx *)ctx;
    double oa[2], ob[2], da[2], db[2], ga, gb;
    centre_offset(&c->a, c->rs, x[0], oa, da, &ga);
    centre_offset(&c->b, c->rs, x[1], ob, db, &gb);
    f[0] = oa[0] - ob[0];
    f[1] = oa[1] - ob[1];
    if (jac) {
        jac[0] = da[0];
        jac[1] = -db[0];
        jac[2] = da[1];
        jac[3] = -db[1];
    }
    return 0;
}

/* Chord length of a piece's control polygon (an upper bound of its length). */
static double plen(const tpiece *p)
{
    double L = 0.0;
    size_t k;
    for (k = 0; k < p->degree; ++k)
        L += hypot(p->pts[2 * k + 2] - p->pts[2 * k], p->pts[2 * k + 3] - p->pts[2 * k + 1]);
    return L;
}

/* The fillet circle of signed radius rs tangent to a (at x[0]) and b (at
 * x[1]), from x0.  Returns 0 when found with both tangent points inside the
 * pieces and the circle on the convex side of both (1 - rs k > 0); else a
 * mask of where the solution is stuck: 1 at a's start, 2 at a's end, 4 at
 * b's start, 8 at b's end; 16 when it failed otherwise. */
static int fillet_solve(const tpiece *a, const tpiece *b, double rs, const double *x0, double *x)
{
    fillet_ctx c;
    double lo[2] = { 0.0, 0.0 }, hi[2] = { 1.0, 1.0 }, oa[2], ob[2], da[2], db[2], ga, gb;
    kerf_newton_options no = KERF_NEWTON_OPTIONS_INIT;
    int stuck = 0;
    c.a = pview(a);
    c.b = pview(b);
    c.rs = rs;
    no.xtol = 1e-14;
    no.max_iterations = 60;
    x[0] = x0[0]; /* a failed solve writes nothing: judge it from the start */
    x[1] = x0[1];
    if (kerf_newton_solve(2, fillet_fn, &c, lo, hi, x0, &no, x, NULL) < 0) {
        /* no root in the box: say which side the best point leans to */
        if (x[0] <= 1e-9) stuck |= 1;
        if (x[1] >= 1.0 - 1e-9) stuck |= 8;
        return stuck ? stuck : 16;
    }
    if (x[0] <= 1e-9) stuck |= 1;
    if (x[0] >= 1.0 - 1e-9) stuck |= 2;
    if (x[1] <= 1e-9) stuck |= 4;
    if (x[1] >= 1.0 - 1e-9) stuck |= 8;
    centre_offset(&c.a, rs, x[0], oa, da, &ga);
    centre_offset(&c.b, rs, x[1], ob, db, &gb);
    if (!(hypot(oa[0] - ob[0], oa[1] - ob[1]) <= 1e-9 * fabs(rs))) stuck |= 16;
    if (!(ga > 0) || !(gb > 0)) stuck |= 16;
    return stuck;
}

/* The fillet's tangent pieces by trial: every pair of pieces within reach of
 * the corner (back from k and on from k + 1, never past a cut or a dropped
 * piece), each from three starts, nearest pairs first.  Returns 1 and sets
 * *ia, *ib, x when a circle is found. */
static int fillet_scan(tpiece **P, size_t len, int closed, size_t k, const unsigned char *drop, double rs,
                       size_t *ia, size_t *ib, double *x)
{
    static const double starts[3][2] = { { 0.5, 0.5 }, { 0.9, 0.1 }, { 0.1, 0.9 } };
    size_t back[64], fwd[64], nb = 0, nf = 0, i, j, s, a = k, b = (k + 1) % len;
    back[nb++] = a;
    while (nb < 64 && nb + 1 < len && (closed || a > 0) && !drop[(a + len - 1) % len] &&
           !P[(a + len - 1) % len]->cut_end && !P[a]->cut_start) {
        a = (a + len - 1) % len;
        back[nb++] = a;
    }
    fwd[nf++] = b;
    while (nf < 64 && nb + nf < len && (closed || b + 1 < len) && !drop[(b + 1) % len] && !P[b]->cut_end &&
           !P[(b + 1) % len]->cut_start) {
        b = (b + 1) % len;
        fwd[nf++] = b;
    }
    for (s = 0; s + 2 <= nb + nf; ++s)      /* s = i + j: nearest pairs first */
        for (i = 0; i < nb && i <= s; ++i) {
            j = s - i;
            if (j >= nf || back[i] == fwd[j]) continue;
            {
                size_t q;
                for (q = 0; q < 3; ++q)
                    if (fillet_solve(P[back[i]], P[fwd[j]], rs, starts[q], x) == 0) {
                        *ia = back[i];
                        *ib = fwd[j];
                        return 1;
                    }
            }
        }
    return 0;
}

/* Round the corner of a loop between positions k and k + 1 of its pieces
 * P[0..len) (closed: cyclic) with the circle of radius rho tangent to both
 * sides on the inside of the turn.  The tangent points may lie several
 * pieces away from the corner (never past another cut corner): the pieces
 * between them and the corner are marked in drop, the two touched pieces are
 * cut back to the tangent points, and the arc is pushed onto arcs, to follow
 * position *after.  Returns 1 when filleted, 0 when there is no corner (turn
 * below KERF_TRIM_CORNER) or no tangent circle touches the two sides (too
 * large for them, or beyond their radius of curvature), -1 out of memory. */
static int fillet_corner(tpiece **P, size_t len, int closed, size_t k, unsigned char *drop, double rho,
                         plist *arcs, size_t *after)
{
    double ta[2], tb[2], ang, L, x0[2], x[2], rs;
    size_t ia = k, ib = (k + 1) % len, steps, walked = 2;
    int attempt;
    {
        kerf_bezier va = pview(P[k]), vb = pview(P[(k + 1) % len]);
        unit_tangent(&va, 1.0, ta);
        unit_tangent(&vb, 0.0, tb);
    }
    ang = atan2(ta[0] * tb[1] - ta[1] * tb[0], ta[0] * tb[0] + ta[1] * tb[1]);
    if (fabs(ang) < KERF_TRIM_CORNER) return 0;
    rs = ang > 0 ? rho : -rho;
    /* first guess: the pieces holding the tangent points of the fillet of
     * the two tangent lines, at distance L from the corner */
    L = rho * tan(0.5 * fabs(ang));
    {
        double acc = plen(P[ia]);
        while (acc < L && walked < len && (closed || ia > 0) && !drop[(ia + len - 1) % len] &&
               !P[(ia + len - 1) % len]->cut_end && !P[ia]->cut_start) {
            ia = (ia + len - 1) % len;
            acc += plen(P[ia]);
            ++walked;
        }
        x0[0] = acc > L ? (acc - L) / plen(P[ia]) : 0.0;
        acc = plen(P[ib]);
        while (acc < L && walked < len && (closed || ib + 1 < len) && !drop[(ib + 1) % len] &&
               !P[ib]->cut_end && !P[(ib + 1) % len]->cut_start) {
            ib = (ib + 1) % len;
            acc += plen(P[ib]);
            ++walked;
        }
        x0[1] = acc > L ? 1.0 - (acc - L) / plen(P[ib]) : 1.0;
    }
    for (attempt = 0; attempt < 16 + 2 * (int)len; ++attempt) {
        int stuck = fillet_solve(P[ia], P[ib], rs, x0, x);
        if (!stuck) break;
        if (stuck & 16 && !(stuck & 15)) {
            /* Newton found nothing it can lean on: try the pieces within reach */
            if (!fillet_scan(P, len, closed, k, drop, rs, &ia, &ib, x)) return 0;
            break;
        }
        /* move the piece on a stuck side one step: away from the corner when
         * stuck at its far end, towards it when stuck at its near end */
        steps = 0;
        if ((stuck & 1) && walked < len && (closed || ia > 0) && !P[ia]->cut_start &&
            !P[(ia + len - 1) % len]->cut_end) {
            ia = (ia + len - 1) % len;
            ++walked;
            ++steps;
        } else if ((stuck & 2) && ia != k) {
            ia = (ia + 1) % len;
            --walked;
            ++steps;
        }
        if ((stuck & 8) && walked < len && (closed || ib + 1 < len) && !P[ib]->cut_end &&
            !P[(ib + 1) % len]->cut_start) {
            ib = (ib + 1) % len;
            ++walked;
            ++steps;
        } else if ((stuck & 4) && ib != (k + 1) % len) {
            ib = (ib + len - 1) % len;
            --walked;
            ++steps;
        }
        if (!steps) {
            if (!fillet_scan(P, len, closed, k, drop, rs, &ia, &ib, x)) return 0;
            break; /* the scan found the circle */
        }
        x0[0] = 0.5;
        x0[1] = 0.5;
    }
    if (attempt == 16 + 2 * (int)len && !fillet_scan(P, len, closed, k, drop, rs, &ia, &ib, x)) return 0;
    {
        /* cut the two pieces back to the tangent points, drop those between */
        kerf_bezier va = pview(P[ia]), vb = pview(P[ib]);
        double pa[(KERF_MAX_DEGREE + 1) * 2], pb[(KERF_MAX_DEGREE + 1) * 2], wa[KERF_MAX_DEGREE + 1],
            wb[KERF_MAX_DEGREE + 1], PA[2], PB[2], C[2], o1[2], g, a0, a1, sweep;
        size_t q;
        if (kerf_bezier_subsegment(&va, 0.0, x[0], pa, wa, NULL) != KERF_OK ||
            kerf_bezier_subsegment(&vb, x[1], 1.0, pb, wb, NULL) != KERF_OK)
            return 0;
        kerf__eval_point(&va, x[0], PA);
        kerf__eval_point(&vb, x[1], PB);
        centre_offset(&va, rs, x[0], C, o1, &g);
        a0 = atan2(PA[1] - C[1], PA[0] - C[0]);
        a1 = atan2(PB[1] - C[1], PB[0] - C[0]);
        sweep = a1 - a0; /* the arc turns with the corner */
        if (ang > 0 && sweep < 0) sweep += 2.0 * KERF_PI;
        if (ang < 0 && sweep > 0) sweep -= 2.0 * KERF_PI;
        if (push_arc(arcs, C, rho, a0, sweep, PA, PB) != 0) return -1;
        memcpy(P[ia]->pts, pa, (P[ia]->degree + 1) * 2 * sizeof(double));
        memcpy(P[ib]->pts, pb, (P[ib]->degree + 1) * 2 * sizeof(double));
        for (q = 0; q <= P[ia]->degree; ++q) P[ia]->w[q] = P[ia]->rational ? wa[q] : 1.0;
        for (q = 0; q <= P[ib]->degree; ++q) P[ib]->w[q] = P[ib]->rational ? wb[q] : 1.0;
        pbox(P[ia]);
        pbox(P[ib]);
        for (q = (ia + 1) % len; q != ib; q = (q + 1) % len) drop[q] = 1;
        *after = ia;
    }
    return 1;
}

/* The acute angle (radians) between the tangents where piece a ends and b starts. */
/* The acute angle (0 to pi/2) between the lines of directions ta and tb. */
static double acute_angle(const double *ta, const double *tb)
{
    double turn = fabs(atan2(ta[0] * tb[1] - ta[1] * tb[0], ta[0] * tb[0] + ta[1] * tb[1]));
    return turn < KERF_PI - turn ? turn : KERF_PI - turn;
}

static double crossing_angle(const tpiece *a, const tpiece *b)
{
    kerf_bezier va = pview(a), vb = pview(b);
    double ta[2], tb[2];
    unit_tangent(&va, 1.0, ta);
    unit_tangent(&vb, 0.0, tb);
    return acute_angle(ta, tb);
}

/* Boxes b = (x lo, y lo, x hi, y hi) of control points: BOX_EMPTY grows by
 * box_add (count planar points); box_diag is its diagonal (0 when empty). */
#define BOX_EMPTY { HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL }

static void box_add(double *b, const double *pts, size_t count)
{
    size_t k;
    for (k = 0; k < count; ++k) {
        b[0] = fmin(b[0], pts[2 * k]);
        b[1] = fmin(b[1], pts[2 * k + 1]);
        b[2] = fmax(b[2], pts[2 * k]);
        b[3] = fmax(b[3], pts[2 * k + 1]);
    }
}

static double box_diag(const double *b)
{
    return b[2] >= b[0] ? hypot(b[2] - b[0], b[3] - b[1]) : 0.0;
}

/* The box of the control points of p grown by those of box b. */
static void grow_box(const tpiece *p, double *b)
{
    box_add(b, p->pts, p->degree + 1);
}

static int within_box(const tpiece *p, const double *b0, double tiny)
{
    double b[4];
    memcpy(b, b0, sizeof b);
    grow_box(p, b);
    return box_diag(b) <= tiny;
}

/* Collapse the runs of tiny pieces of the chain idx[0..len) of `kept`
 * (closed or open; joints already snapped): a run of consecutive pieces whose
 * control points all fit in a box of diagonal `tiny`, between two pieces
 * that do not, is removed and its neighbours meet at the middle of its end
 * points (each moves by at most tiny / 2).  Where the raw offset of an input
 * arc of radius near |d| collapses towards its centre, it is a cluster of
 * such pieces turning back and forth, crossing each other at the rounding
 * level: the loop would not be simple.  Cut flags of a removed run pass to
 * the joint that replaces it.  A run at an end of an open chain is dropped.
 * Returns the new length. */
static size_t collapse_tiny(plist *kept, size_t *idx, size_t len, int closed, double tiny)
{
    size_t k, first = 0, out = 0, r;
    double empty[4] = BOX_EMPTY;
    if (len < 3) return len;
    if (closed) {
        /* start the scan at a piece that is not tiny (none: leave the chain) */
        while (first < len && within_box(&kept->p[idx[first]], empty, tiny)) ++first;
        if (first == len) return len;
        if (first > 0) {
            /* rotate idx so that it starts there */
            for (r = 0; r < first; ++r) {
                size_t t = idx[0];
                memmove(idx, idx + 1, (len - 1) * sizeof *idx);
                idx[len - 1] = t;
            }
        }
    }
    for (k = 0; k < len;) {
        size_t m = k;
        double b[4];
        memcpy(b, empty, sizeof b);
        while (m < len && within_box(&kept->p[idx[m]], b, tiny)) grow_box(&kept->p[idx[m++]], b);
        if (m == k) {
            idx[out++] = idx[k++];
            continue;
        }
        /* a run [k, m): removed, its neighbours meeting in its middle, when
         * both exist (the one before is the last kept, idx[out - 1]: after a
         * run dropped at an open chain's start there is none, and idx[-1]
         * was read -- the fuzzer's UB report) */
        if (out > 0 && (m < len || closed) && m - k < len - 1) {
            tpiece *a = &kept->p[idx[out - 1]], *c = &kept->p[idx[m % len]], *f = &kept->p[idx[k]],
                   *l = &kept->p[idx[m - 1]];
            double mx = 0.5 * (f->pts[0] + l->pts[2 * l->degree]), my = 0.5 * (f->pts[1] + l->pts[2 * l->degree + 1]);
            size_t q;
            int cut = 0;
            for (q = k; q < m; ++q) cut |= kept->p[idx[q]].cut_start | kept->p[idx[q]].cut_end;
            a->pts[2 * a->degree] = c->pts[0] = mx;
            a->pts[2 * a->degree + 1] = c->pts[1] = my;
            if (cut) a->cut_end = c->cut_start = 1;
            k = m;
            continue;
        }
        if (!closed && m - k < len - 1) {
            /* a run at an end of an open chain (a cusp's slivers there, next
             * to the end point): dropped, the chain ends within tiny of where
             * it did */
            k = m;
            continue;
        }
        while (k < m) idx[out++] = idx[k++];
    }
    return out;
}

/* ---- untangling ----------------------------------------------------------------- */

typedef struct {
    double a, b;
} span;

static int cmp_span(const void *x, const void *y)
{
    double a = ((const span *)x)->a, b = ((const span *)y)->a;
    return a < b ? -1 : (a > b ? 1 : 0);
}

/* The part [a, b] of segment i of c (chain parameters, clamped to the
 * segment) as control points and weights; returns its degree, or -1 when the
 * segment and [a, b] do not overlap. */
static int part_of(const kerf_curve *c, size_t i, double a, double b, double *pts, double *w)
{
    kerf_bezier s;
    double sa, sb, ua, ub;
    size_t k;
    kerf_curve_segment(c, i, &s, &sa, &sb, NULL);
    if (!(b > sa && a < sb)) return -1;
    ua = a <= sa ? 0.0 : (a - sa) / (sb - sa);
    ub = b >= sb ? 1.0 : (b - sa) / (sb - sa);
    if (!(ub > ua) || kerf_bezier_subsegment(&s, ua, ub, pts, w, NULL) != KERF_OK) return -1;
    if (!s.weights)
        for (k = 0; k <= s.degree; ++k) w[k] = 1.0;
    return (int)s.degree;
}

/* Diagonal of the box of the control points of the part [a, b] of c. */
static double part_extent(const kerf_curve *c, double a, double b)
{
    double box[4] = BOX_EMPTY, pts[(KERF_MAX_DEGREE + 1) * 2], w[KERF_MAX_DEGREE + 1];
    size_t i, last = kerf__curve_locate(c, b);
    for (i = kerf__curve_locate(c, a); i <= last; ++i) {
        int deg = part_of(c, i, a, b, pts, w);
        if (deg >= 0) box_add(box, pts, (size_t)deg + 1);
    }
    return box_diag(box);
}

/* Whether the direction b turns back from a: cos(a, b) < KERF_TRIM_REVERSE
 * (< 0), without square roots. */
static int turns_back(const double *a, const double *b)
{
    double dot = a[0] * b[0] + a[1] * b[1];
    return dot < 0 && dot * dot > KERF_TRIM_REVERSE * KERF_TRIM_REVERSE * (a[0] * a[0] + a[1] * a[1]) *
                                       (b[0] * b[0] + b[1] * b[1]);
}

/* Cut out of *loop the small sides of its self-crossings.  Where a raw
 * offset collapses almost to a point (an input arc whose radius is within
 * rounding of |d|), its two cusps are so close that the swallowtail between
 * them is far below tol: its branches run within rounding of each other,
 * cross at every few ulps, and no piece of it is nearer to the input than
 * |d| - KERF_TRIM_KEEP tol, so all of them are kept and chained into a
 * loop that crosses itself.  Each crossing s < t whose loop part [s, t] (or,
 * closed, the rest) has control points within a box of diagonal
 * KERF_TRIM_TANGLE tol marks that part; the union of the marked parts is cut
 * out and the parts left meet at the middle of the cut's ends.  Only loops
 * with a piece that small are checked (a swallowtail's pieces are).  Returns
 * KERF_OK (also when nothing changed) or an error; *loop is replaced only on
 * success. */
/* Whether loop c may cross itself where untangle looks: a segment within
 * a box of diagonal lim, or a control polygon that turns back (across
 * joints too): a cusp of the raw offset that survived within tol, or a fit
 * with a hook next to one -- the two branches there run within tol of each
 * other and may cross. */
static int tangle_suspect(const kerf_curve *c, double lim)
{
    size_t n = kerf_curve_segment_count(c), i, j;
    double prev[2] = { 0.0, 0.0 }, first[2] = { 0.0, 0.0 };
    int have = 0, small = 0;
    kerf_bezier s;
    for (i = 0; i < n && !small; ++i) {
        double b[4] = BOX_EMPTY;
        kerf_curve_segment(c, i, &s, NULL, NULL, NULL);
        box_add(b, s.points, s.degree + 1);
        small = box_diag(b) <= lim;
    }
    if (small) return 1;
    for (i = 0; i < n && !small; ++i) {
        kerf_curve_segment(c, i, &s, NULL, NULL, NULL);
        for (j = 0; j < s.degree && !small; ++j) {
            double l[2], ll;
            l[0] = s.points[2 * j + 2] - s.points[2 * j];
            l[1] = s.points[2 * j + 3] - s.points[2 * j + 1];
            ll = l[0] * l[0] + l[1] * l[1];
            if (!(ll > 0)) continue;
            if (have) small = turns_back(prev, l);
            if (!have) {
                first[0] = l[0];
                first[1] = l[1];
            }
            prev[0] = l[0];
            prev[1] = l[1];
            have = 1;
        }
    }
    if (kerf_curve_is_closed(c) && have && !small) small = turns_back(prev, first);
    return small;
}

/* The self-intersections of c into a fresh *x (their count *cnt): the
 * status of kerf_curve_self_intersect, KERF_ERR_NOMEM when out of memory. */
static kerf_status tangle_hits(const kerf_curve *c, double tol, const kerf_allocator *alloc, kerf_intersection **x,
                               size_t *cnt)
{
    size_t cap = 64;
    kerf_status st;
    for (;;) {
        kerf_report rep = KERF_REPORT_INIT;
        *x = (kerf_intersection *)kerf__alloc(alloc, cap * sizeof **x);
        if (!*x) return KERF_ERR_NOMEM;
        st = kerf_curve_self_intersect(c, tol / KERF_TRIM_ISECT, alloc, *x, cap, cnt, &rep);
        if (st != KERF_ERR_BUFFER || rep.index <= (int64_t)cap) return st;
        kerf__free(alloc, *x);
        *x = NULL;
        cap = (size_t)rep.index;
    }
}

/* The spans [a, b] of chain parameter cut out at the cnt crossings x: the
 * side of each crossing within lim (the rest of a closed loop as two
 * spans), sorted and merged; their count. */
static size_t tangle_spans(const kerf_curve *c, const kerf_intersection *x, size_t cnt, double lim, double lo,
                           double hi, span *sp)
{
    int closed = kerf_curve_is_closed(c);
    size_t k, m, nsp = 0;
    for (k = 0; k < cnt; ++k) {
        double a = fmin(x[k].s, x[k].t), b = fmax(x[k].s, x[k].t), ein = part_extent(c, a, b);
        double eout = closed ? fmax(part_extent(c, b, hi), part_extent(c, lo, a)) : HUGE_VAL;
        if (ein <= eout && ein <= lim) {
            sp[nsp].a = a;
            sp[nsp++].b = b;
        } else if (eout < ein && eout <= lim) {
            /* the rest of the closed loop: [b, hi] and [lo, a] */
            sp[nsp].a = b;
            sp[nsp++].b = hi;
            sp[nsp].a = lo;
            sp[nsp++].b = a;
        }
    }
    if (nsp == 0) return 0;
    qsort(sp, nsp, sizeof *sp, cmp_span);
    for (k = 1, m = 1; k < nsp; ++k) {
        if (sp[k].a <= sp[m - 1].b)
            sp[m - 1].b = fmax(sp[m - 1].b, sp[k].b);
        else
            sp[m++] = sp[k];
    }
    return m;
}

/* The parts left between the m cut spans, in loop order: between the
 * cuts, and (closed) the one across the closing joint as the last (past
 * hi: it wraps to lo); their count. */
static size_t tangle_gaps(int closed, const span *sp, size_t m, double lo, double hi, span *gaps)
{
    size_t k, ng = 0;
    if (!closed && sp[0].a > lo) {
        gaps[ng].a = lo;
        gaps[ng++].b = sp[0].a;
    }
    for (k = 0; k + 1 < m; ++k) {
        gaps[ng].a = sp[k].b;
        gaps[ng++].b = sp[k + 1].a;
    }
    if (sp[m - 1].b < hi || (closed && sp[0].a > lo)) {
        gaps[ng].a = sp[m - 1].b;
        gaps[ng++].b = closed ? sp[0].a + (hi - lo) : hi;
    }
    return ng;
}

/* Views a and b meet at the middle of a's end and b's start. */
static void meet_middle(kerf_bezier *pa, kerf_bezier *pb)
{
    double *ea = (double *)pa->points + 2 * pa->degree, *eb = (double *)pb->points;
    ea[0] = eb[0] = 0.5 * (ea[0] + eb[0]);
    ea[1] = eb[1] = 0.5 * (ea[1] + eb[1]);
}

/* The segments of c within the ng gaps into views (their points in pts,
 * weights in wts, room for n + 2 ng segments), each gap meeting the one
 * before at the middle of the cut's ends: their count. */
static size_t gap_views(const kerf_curve *c, const span *gaps, size_t ng, double lo, double hi, double *pts,
                        double *wts, kerf_bezier *views)
{
    size_t n = kerf_curve_segment_count(c), g, i, k, m = 0;
    for (g = 0; g < ng; ++g) {
        size_t first = m;
        int turn;
        for (turn = 0; turn < 2; ++turn) {
            /* a gap past hi continues from lo */
            double a = turn ? lo : gaps[g].a, b = turn ? gaps[g].b - (hi - lo) : fmin(gaps[g].b, hi);
            if (turn && gaps[g].b <= hi) break;
            for (i = 0; i < n; ++i) {
                double *P = pts + m * (KERF_MAX_DEGREE + 1) * 2, *W = wts + m * (KERF_MAX_DEGREE + 1);
                int deg = part_of(c, i, a, b, P, W);
                if (deg < 0) continue;
                views[m].degree = (size_t)deg;
                views[m].dim = 2;
                views[m].points = P;
                views[m].weights = W;
                ++m;
            }
        }
        if (m > first && g > 0) meet_middle(&views[first - 1], &views[first]);
    }
    if (kerf_curve_is_closed(c) && m > 1) meet_middle(&views[m - 1], &views[0]);
    for (k = 0; k < m; ++k) {
        size_t q, rational = 0;
        for (q = 0; q <= views[k].degree; ++q) rational |= views[k].weights[q] != 1.0;
        if (!rational) views[k].weights = NULL;
    }
    return m;
}

/* *loop rebuilt from its parts in the ng gaps (unchanged when that
 * fails). */
static kerf_status tangle_rebuild(kerf_curve **loop, const span *gaps, size_t ng, double lo, double hi,
                                  const kerf_allocator *alloc)
{
    kerf_curve *c = *loop, *nc = NULL;
    size_t n = kerf_curve_segment_count(c), m;
    double *pts = (double *)kerf__alloc(alloc, (n + 2 * ng) * (KERF_MAX_DEGREE + 1) * 2 * sizeof *pts);
    double *wts = (double *)kerf__alloc(alloc, (n + 2 * ng) * (KERF_MAX_DEGREE + 1) * sizeof *wts);
    kerf_bezier *views = (kerf_bezier *)kerf__alloc(alloc, (n + 2 * ng) * sizeof *views);
    kerf_status st = KERF_OK;
    if (!pts || !wts || !views) {
        st = KERF_ERR_NOMEM;
    } else {
        m = gap_views(c, gaps, ng, lo, hi, pts, wts, views);
        if (m > 0 && kerf_curve_from_beziers(m, views, kerf_curve_is_closed(c), alloc, &nc, NULL) == KERF_OK) {
            kerf_curve_free(c);
            *loop = nc;
        }
    }
    kerf__free(alloc, pts);
    kerf__free(alloc, wts);
    kerf__free(alloc, views);
    return st;
}

static kerf_status untangle(kerf_curve **loop, double tol, const kerf_allocator *alloc)
{
    kerf_curve *c = *loop;
    size_t n = kerf_curve_segment_count(c), cnt = 0, m, ng;
    int closed = kerf_curve_is_closed(c);
    double lo, hi, lim = KERF_TRIM_TANGLE * tol, dummy;
    kerf_intersection *x = NULL;
    span *sp, *gaps;
    kerf_bezier s;
    kerf_status st;
    if (!tangle_suspect(c, lim)) return KERF_OK;
    kerf_curve_segment(c, 0, &s, &lo, &dummy, NULL);
    kerf_curve_segment(c, n - 1, &s, &dummy, &hi, NULL);
    st = tangle_hits(c, tol, alloc, &x, &cnt);
    if (st < 0 || cnt == 0) {
        kerf__free(alloc, x);
        return st == KERF_ERR_NOMEM ? st : KERF_OK;
    }
    sp = (span *)kerf__alloc(alloc, 2 * cnt * sizeof *sp);
    if (!sp) {
        kerf__free(alloc, x);
        return KERF_ERR_NOMEM;
    }
    m = tangle_spans(c, x, cnt, lim, lo, hi, sp);
    kerf__free(alloc, x);
    if (m == 0) {
        kerf__free(alloc, sp);
        return KERF_OK;
    }
    gaps = (span *)kerf__alloc(alloc, (m + 2) * sizeof *gaps);
    if (!gaps) {
        kerf__free(alloc, sp);
        return KERF_ERR_NOMEM;
    }
    ng = tangle_gaps(closed, sp, m, lo, hi, gaps);
    kerf__free(alloc, sp);
    st = ng ? tangle_rebuild(loop, gaps, ng, lo, hi, alloc) : KERF_OK;
    kerf__free(alloc, gaps);
    return st;
}

/* A joint of a closed loop: the end point of segment k. */
typedef struct {
    double x, y;
    size_t k;
} joint_pt;

static int cmp_joint(const void *a, const void *b)
{
    double x = ((const joint_pt *)a)->x, y = ((const joint_pt *)b)->x;
    return x < y ? -1 : (x > y ? 1 : 0);
}

/* A closed loop that passes twice through one point -- two joints that are
 * not neighbours, each with at least two segments between them either way,
 * within eps of each other -- is two loops touching there (where offsets
 * touch tangentially both raw pieces are cut at the contact, and chaining
 * may turn from one onto the other).  Splits c into *a and *b (both new;
 * the joint moved to the two points' middle) and returns 1; 0 when c has no
 * such point; -1 when out of memory. */
static int split_pinch(const kerf_curve *c, double eps, const kerf_allocator *alloc, kerf_curve **a,
                       kerf_curve **b)
{
    size_t n = kerf_curve_segment_count(c), i, j, k0 = 0, m0 = 0;
    joint_pt Js[64], *J = Js;
    segcopy sc;
    double P[2] = { 0.0, 0.0 };
    int found = 0, r = 1;
    if (n < 4) return 0;
    if (n > 64 && !(J = (joint_pt *)kerf__alloc(alloc, n * sizeof *J))) return -1;
    for (i = 0; i < n; ++i) {
        kerf_bezier s;
        double e[2];
        kerf_curve_segment(c, i, &s, NULL, NULL, NULL);
        e[0] = s.points[2 * s.degree];
        e[1] = s.points[2 * s.degree + 1];
        J[i].x = e[0];
        J[i].y = e[1];
        J[i].k = i;
    }
    /* pairs by a sweep over x (all pairs, x first, when there are few) */
    if (n > 64) qsort(J, n, sizeof *J, cmp_joint);
    for (i = 0; i < n && !found; ++i)
        for (j = i + 1; j < n && (n <= 64 || J[j].x - J[i].x <= eps) && !found; ++j) {
            size_t k = J[i].k < J[j].k ? J[i].k : J[j].k, m = J[i].k < J[j].k ? J[j].k : J[i].k;
            if (fabs(J[j].x - J[i].x) > eps || m - k < 2 || n - (m - k) < 2 ||
                hypot(J[j].x - J[i].x, J[j].y - J[i].y) > eps)
                continue;
            k0 = k;
            m0 = m;
            P[0] = 0.5 * (J[i].x + J[j].x);
            P[1] = 0.5 * (J[i].y + J[j].y);
            found = 1;
        }
    if (J != Js) kerf__free(alloc, J);
    if (!found) return 0;
    if (segcopy_new(&sc, n, alloc)) {
        segcopy_free(&sc, alloc);
        return -1;
    }
    /* the segments in the order [k0+1 .. m0] (the first loop), then
     * [m0+1 .. n-1, 0 .. k0] (the second) */
    for (i = 0; i < n; ++i) {
        kerf_bezier s;
        kerf_curve_segment(c, (k0 + 1 + i) % n, &s, NULL, NULL, NULL);
        segcopy_set(&sc, i, &s, 0);
    }
    {
        size_t na = m0 - k0, ends[4], q;
        kerf_status sa, sb = KERF_OK;
        /* the first and last segment of either loop meet at P */
        ends[0] = 0;
        ends[1] = na - 1;
        ends[2] = na;
        ends[3] = n - 1;
        for (q = 0; q < 4; ++q) {
            double *x = segcopy_end(&sc, ends[q], q % 2);
            x[0] = P[0];
            x[1] = P[1];
        }
        *a = *b = NULL;
        sa = kerf_curve_from_beziers(na, sc.v, 1, alloc, a, NULL);
        if (sa == KERF_OK) sb = kerf_curve_from_beziers(n - na, sc.v + na, 1, alloc, b, NULL);
        if (sa != KERF_OK || sb != KERF_OK) {
            /* (not out of memory: the loop stays as it is) */
            kerf_curve_free(*a);
            kerf_curve_free(*b);
            *a = *b = NULL;
            r = sa == KERF_ERR_NOMEM || sb == KERF_ERR_NOMEM ? -1 : 0;
        }
    }
    segcopy_free(&sc, alloc);
    return r;
}

/* The open chain a followed by the open chain b, their joint (and, when
 * `closed`, the closing joint) moved to the middle of the two end points:
 * 0, or -1 when out of memory, 1 when they do not make a chain. */
static int concat_chains(const kerf_curve *a, const kerf_curve *b, int closed, const kerf_allocator *alloc,
                         kerf_curve **out)
{
    size_t na = kerf_curve_segment_count(a), n = na + kerf_curve_segment_count(b), i, q;
    segcopy sc;
    int r = -1;
    *out = NULL;
    if (segcopy_new(&sc, n, alloc) == 0) {
        kerf_status st;
        for (i = 0; i < n; ++i) {
            kerf_bezier s;
            kerf_curve_segment(i < na ? a : b, i < na ? i : i - na, &s, NULL, NULL, NULL);
            segcopy_set(&sc, i, &s, 0);
        }
        for (q = 0; q < (closed ? 2u : 1u); ++q) {
            /* the joint between slot e (its end) and slot f (its start) */
            double *pe = segcopy_end(&sc, q == 0 ? na - 1 : n - 1, 1), *pf = segcopy_end(&sc, q == 0 ? na : 0, 0);
            pe[0] = pf[0] = 0.5 * (pe[0] + pf[0]);
            pe[1] = pf[1] = 0.5 * (pe[1] + pf[1]);
        }
        st = kerf_curve_from_beziers(n, sc.v, closed, alloc, out, NULL);
        r = st == KERF_OK ? 0 : (st == KERF_ERR_NOMEM ? -1 : 1);
    }
    segcopy_free(&sc, alloc);
    return r;
}

/* Chains are built forward from the first unused piece, so an open chain
 * whose first piece continues another's last (offsets of an open chain on
 * one side meeting at a corner where the chain crosses itself) comes out in
 * two.  Joins open chain ends to the nearest open chain start within eps
 * (the cut at a crossing: both ends are its point); a chain that then
 * returns to its own start closes.  -1 when out of memory. */
static int join_open_chains(kerf_curve **loops, size_t *count, double eps, const kerf_allocator *alloc)
{
    size_t n = *count, i, j;
    int changed = 1;
    while (changed) {
        changed = 0;
        for (i = 0; i < n && !changed; ++i) {
            double e[2], bd = HUGE_VAL;
            size_t bj = n;
            if (kerf_curve_is_closed(loops[i])) continue;
            chain_end(loops[i], 1, e);
            for (j = 0; j < n; ++j) {
                double st[2], dd;
                if (j == i || kerf_curve_is_closed(loops[j])) continue;
                chain_end(loops[j], 0, st);
                dd = hypot(st[0] - e[0], st[1] - e[1]);
                if (dd < bd) {
                    bd = dd;
                    bj = j;
                }
            }
            if (bj < n && bd <= eps) {
                kerf_curve *m = NULL;
                double s0[2], e1[2];
                int cr;
                chain_end(loops[i], 0, s0);
                chain_end(loops[bj], 1, e1);
                cr = concat_chains(loops[i], loops[bj], hypot(e1[0] - s0[0], e1[1] - s0[1]) <= eps, alloc, &m);
                if (cr < 0) return -1;
                if (cr > 0) break; /* the two stay as they are, and the joining ends */
                kerf_curve_free(loops[i]);
                kerf_curve_free(loops[bj]);
                loops[i] = m;
                loops[bj] = loops[n - 1];
                --n;
                changed = 1;
            }
        }
    }
    *count = n;
    return 0;
}

/* Chain the kept pieces into loops (with fillets; cleaned up by
 * collapse_tiny, untangle and split_pinch; open chains joined with
 * join_open); *sharpest receives the smallest acute angle at a joint where
 * trimming cut (pi/2 if none). */
/* Whether the closed chain of segments v[0..len) encloses no area (its
 * control polygon's, which is zero exactly when all of it lies on one
 * line, there and back). */
static int no_area(const kerf_bezier *v, size_t len)
{
    double A = 0.0;
    size_t k, i;
    for (k = 0; k < len; ++k)
        for (i = 0; i < v[k].degree; ++i) {
            const double *p = v[k].points + 2 * i, *q = p + 2;
            A += p[0] * q[1] - q[0] * p[1];
        }
    return A == 0.0;
}

/* The start points of the kept pieces in a box tree (build_loops). */
typedef struct {
    const plist *kept;
    kerf__boxtree *tree;
    const unsigned char *used;
    const double *at;
    double r, best;
    size_t skip, hit;
    int nearest; /* the nearest (ties: the lowest index), else the lowest index */
} start_index;

static int start_index_build(start_index *x, const plist *kept, const kerf_allocator *alloc)
{
    size_t k, n = kept->count;
    double *boxes = (double *)kerf__alloc(alloc, (n ? n : 1) * 4 * sizeof(double));
    x->kept = kept;
    x->tree = NULL;
    if (!boxes) return -1;
    for (k = 0; k < n; ++k) {
        pend(&kept->p[k], 0, boxes + 4 * k);
        boxes[4 * k + 2] = boxes[4 * k];
        boxes[4 * k + 3] = boxes[4 * k + 1];
    }
    x->tree = kerf__boxtree_new(boxes, n, alloc);
    kerf__free(alloc, boxes);
    return x->tree ? 0 : -1;
}

static int start_hit(void *ctx, size_t j)
{
    start_index *x = (start_index *)ctx;
    double e[2], dd;
    if (x->used[j] || j == x->skip) return 0;
    pend(&x->kept->p[j], 0, e);
    dd = hypot(e[0] - x->at[0], e[1] - x->at[1]);
    if (dd > x->r) return 0;
    if (x->nearest ? (dd < x->best || (dd == x->best && j < x->hit)) : j < x->hit) {
        x->best = dd;
        x->hit = j;
    }
    return 0;
}

/* The unused piece (not skip) whose start lies within r of p: the nearest
 * when dist is given (its distance there), else the first in raw order;
 * (size_t)-1 when none. */
static size_t nearest_start(start_index *x, const double *p, double r, const unsigned char *used, size_t skip,
                            double *dist)
{
    double q[4];
    kerf__box_about(p, r, q);
    x->used = used;
    x->at = p;
    x->r = r;
    x->skip = skip;
    x->hit = (size_t)-1;
    x->best = HUGE_VAL;
    x->nearest = dist != NULL;
    kerf__boxtree_query(x->tree, q, start_hit, x);
    if (dist) *dist = x->best;
    return x->hit;
}

/* Whether one of the pieces idx[0..k-1] of a chain starts within r of p. */
static int starts_own(const plist *kept, const size_t *idx, size_t k, const double *p, double r)
{
    size_t q;
    for (q = 0; q < k; ++q) {
        double e[2];
        pend(&kept->p[idx[q]], 0, e);
        if (hypot(e[0] - p[0], e[1] - p[1]) <= r) return 1;
    }
    return 0;
}

/* Where a chain idx[0..len) that ends at `end` began on a spur: the k >= 1
 * (with at least two pieces from k on) where piece idx[k] starts within r
 * of the end, so that idx[k..len) closes and idx[0..k) is a piece of a
 * crossing too shallow to trim, kept with the branch it leads into (its
 * other end lies on no piece; also when the chain closed across a gap onto
 * it: next to a cusp, a sliver of the swallowtail thinner than the
 * classification's margin, where the cusp's evolute ends too); 0 when
 * there is none, or when the loop would be the smaller part: a tiny loop
 * at the end of a chain (rounding-level cuts) is no spur's remainder. */
static size_t spur_start(const plist *kept, const size_t *idx, size_t len, const double *end, double r)
{
    double bs[4] = BOX_EMPTY, bl[4] = BOX_EMPTY;
    size_t k, q;
    for (k = 1; k + 1 < len; ++k) {
        double e[2];
        pend(&kept->p[idx[k]], 0, e);
        if (hypot(e[0] - end[0], e[1] - end[1]) <= r) break;
    }
    if (k + 1 >= len) return 0;
    for (q = 0; q < len; ++q) grow_box(&kept->p[idx[q]], q < k ? bs : bl);
    return box_diag(bl) > box_diag(bs) ? k : 0;
}

/* How many pieces back from a dead end build_loops looks for a fork whose
 * other branch goes on, or for the start of one of the chain's own pieces
 * (the chain began on a spur too).  Copies of one round cap, where several
 * strokes end at a vertex, give spurs of a piece or a few: 1 leaves one of
 * the coincident-caps drawings of test_trim.py open, 3 the corpus's
 * plotter mesh (vpype-plotter-lines, five strokes at one vertex); a larger
 * value scans further at each dead end, and where a chain ends at a real
 * gap it may cut a longer stretch before the gap as a spur. */
#define KERF_TRIM_SPUR_BACK 4

/* The chaining of kept pieces into loops (build_loops), its state. */
typedef struct {
    plist *kept;
    double jtol, tol, fillet;
    int join_open;
    const kerf_allocator *alloc;
    double *sharpest;
    start_index sx;
    unsigned char *used; /* per kept piece: in a chain */
    kerf_bezier *v;      /* the chain's views */
    size_t *idx;         /* the chain: kept pieces in order */
    size_t *starts;      /* the order chains start in (open chains: where no piece ends first), or NULL */
    kerf_curve **loops;
    size_t nl, cap;
    /* the fillets' buffers */
    plist arcs;
    size_t *afrom, fcap;
    kerf_bezier *fv;
    tpiece **fp;
    unsigned char *fdrop;
} chainer;

/* Open chains start where no piece ends: chains are only built forward,
 * and one started in the middle of a run (after the turn at a crossing)
 * leaves the run's beginning to end on the wrong branch.  C->starts: the
 * pieces no other ends at, then the rest.  Nonzero when out of memory. */
static int open_starts(chainer *C)
{
    size_t n = C->kept->count, m = 0, k, lo, hi;
    joint_pt *ends = (joint_pt *)kerf__alloc(C->alloc, n * sizeof *ends);
    int pass;
    C->starts = (size_t *)kerf__alloc(C->alloc, n * sizeof *C->starts);
    if (!ends || !C->starts) {
        kerf__free(C->alloc, ends);
        return -1;
    }
    for (k = 0; k < n; ++k) {
        double e[2];
        pend(&C->kept->p[k], 1, e);
        ends[k].x = e[0];
        ends[k].y = e[1];
        ends[k].k = k;
    }
    qsort(ends, n, sizeof *ends, cmp_joint);
    for (pass = 0; pass < 2; ++pass)
        for (k = 0; k < n; ++k) {
            double b[2], eps = 1e-3 * C->jtol;
            int pred = 0;
            pend(&C->kept->p[k], 0, b);
            for (lo = 0, hi = n; lo < hi;) {
                size_t mid = (lo + hi) / 2;
                if (ends[mid].x < b[0] - eps)
                    lo = mid + 1;
                else
                    hi = mid;
            }
            for (; lo < n && ends[lo].x <= b[0] + eps && !pred; ++lo)
                pred = ends[lo].k != k && hypot(ends[lo].x - b[0], ends[lo].y - b[1]) <= eps;
            if (pred == pass) C->starts[m++] = k;
        }
    kerf__free(C->alloc, ends);
    return 0;
}

/* The piece that goes on from `end`, where piece cur ends (or none), and
 * *bd the gap to it.  The kept pieces mostly follow each other in raw
 * order: the next one is tried first, the starts' tree asked only at the
 * points where trimming cut. */
static size_t successor(chainer *C, size_t cur, const double *end, double *bd)
{
    size_t bj = (size_t)-1;
    double e[2], exact = 1e-3 * C->jtol;
    *bd = HUGE_VAL;
    if (cur + 1 < C->kept->count && !C->used[cur + 1]) {
        pend(&C->kept->p[cur + 1], 0, e);
        if (hypot(e[0] - end[0], e[1] - end[1]) <= exact) {
            *bd = 0.0;
            bj = cur + 1;
        }
    }
    /* at a crossing whose four sub-pieces were all kept (a swallowtail
     * within tol of |d|) the boundary turns onto the other branch: another
     * piece starting exactly here wins over the raw successor */
    if (bj == cur + 1 && C->kept->p[cur].cut_end) {
        /* (the first such piece in raw order) */
        size_t first = nearest_start(&C->sx, end, exact, C->used, cur + 1, NULL);
        if (first != (size_t)-1) bj = first;
    }
    if (*bd > 0.0) {
        /* the nearest unused start within jtol (nearer ones decide nothing
         * beyond the gap: see walk_chain) */
        double dd;
        size_t j2 = nearest_start(&C->sx, end, C->jtol, C->used, (size_t)-1, &dd);
        if (j2 != (size_t)-1 && dd < *bd) {
            *bd = dd;
            bj = j2;
        }
    }
    return bj;
}

/* Nothing goes on within the gap from the chain's *len pieces ending at
 * `end`: nonzero when the chain ends here (*closed, *len and end set),
 * zero when it goes on from *bj (after *len pieces). */
static int dead_end(chainer *C, size_t *len, double *end, const double *start, double dclose, double gap,
                    int *closed, size_t *bj)
{
    const plist *kept = C->kept;
    const size_t *idx = C->idx;
    size_t q, alt = (size_t)-1, L = *len;
    double exact = 1e-3 * C->jtol;
    if (L == 1 && dclose <= gap) {
        *closed = 1;
        return 1;
    }
    /* back where one of its own pieces starts: the loop closes there (cut
     * by cut_spur), before any fork behind is tried (a tiny closing segment
     * of the input leaves a spur of a piece at the chain's start and a
     * rounding-level sliver loop just before its end, whose fork led
     * away) */
    if (spur_start(kept, idx, L, end, exact)) return 1;
    /* a dead end after a fork (coincident round caps of chains that meet
     * at one point: a sliver of one circle, within tol of another line's
     * band, ends where nothing goes on): the pieces since the last point
     * where another unused piece starts are a spur, left out; the chain
     * goes on along that piece instead.  (Only where every chain must
     * close: an open chain's offset ends at its end.) */
    for (q = L - 1; !C->join_open && L > KERF_TRIM_SPUR_BACK && q >= 2 && L - q <= KERF_TRIM_SPUR_BACK; --q) {
        double f[2];
        pend(&kept->p[idx[q - 1]], 1, f);
        if (starts_own(kept, idx, q - 1, f, exact)) break;
        alt = nearest_start(&C->sx, f, exact, C->used, (size_t)-1, NULL);
        if (alt != (size_t)-1) break;
    }
    if (!C->join_open && L > KERF_TRIM_SPUR_BACK && q >= 2 && L - q <= KERF_TRIM_SPUR_BACK && alt == (size_t)-1) {
        /* (or back where one of its own pieces starts: the chain began on
         * a spur too, cut off by cut_spur) */
        *len = q;
        pend(&kept->p[idx[q - 1]], 1, end);
        *closed = hypot(end[0] - start[0], end[1] - start[1]) <= exact;
        return 1;
    }
    if (alt == (size_t)-1) return 1;
    *len = q;
    *bj = alt;
    return 0;
}

/* The chain from kept piece i into C->idx: its length; its start and end
 * points, whether it closed. */
static size_t walk_chain(chainer *C, size_t i, double *start, double *end, int *closed)
{
    size_t len = 0, cur = i;
    *closed = 0;
    pend(&C->kept->p[i], 0, start);
    for (;;) {
        size_t bj;
        double bd, dclose, gap;
        C->used[cur] = 1;
        C->idx[len++] = cur;
        pend(&C->kept->p[cur], 1, end);
        dclose = hypot(end[0] - start[0], end[1] - start[1]);
        if (len > 1 && dclose <= 1e-3 * C->jtol) {
            *closed = 1;
            break;
        }
        bj = successor(C, cur, end, &bd);
        /* back at the start across a gap: closed, unless a piece starts
         * nearer (the gap is a piece still to come, not a closure).  A
         * piece that a cutter cut has a free end: only an exact
         * continuation goes on from it (bridging a gap there joined
         * unrelated pieces, moving their ends by up to 5 tol) */
        gap = C->kept->p[cur].free_end ? 1e-3 * C->jtol : C->jtol;
        if (len > 1 && dclose <= gap && !(bd < dclose)) {
            *closed = 1;
            break;
        }
        if ((bj == (size_t)-1 || bd > gap) && dead_end(C, &len, end, start, dclose, gap, closed, &bj)) break;
        cur = bj;
    }
    return len;
}

/* A chain that ends where one of its own pieces starts began on a spur
 * (spur_start): the loop is the rest, the spur is left out. */
static size_t cut_spur(chainer *C, size_t len, const double *start, const double *end, int *closed)
{
    if (len > 2 && (!*closed || hypot(end[0] - start[0], end[1] - start[1]) > 1e-3 * C->jtol)) {
        size_t k = spur_start(C->kept, C->idx, len, end, 1e-3 * C->jtol), q;
        if (k) {
            for (q = k; q < len; ++q) C->idx[q - k] = C->idx[q];
            len -= k;
            *closed = 1;
        }
    }
    return len;
}

/* The sharpest corner trimming made in this chain (before fillets) into
 * *C->sharpest; then the joints snapped so consecutive segments share
 * their end points, tiny runs collapsed, the views into C->v: the new
 * length. */
static size_t chain_joints(chainer *C, size_t len, int closed)
{
    plist *kept = C->kept;
    size_t q, k, pairs = closed ? len : len - 1;
    for (q = 0; q < pairs; ++q) {
        const tpiece *pa = &kept->p[C->idx[q]], *pb = &kept->p[C->idx[(q + 1) % len]];
        if (len > 1 && (pa->cut_end || pb->cut_start)) {
            double phi = crossing_angle(pa, pb);
            if (phi >= KERF_TRIM_CORNER && phi < *C->sharpest) *C->sharpest = phi;
        }
    }
    for (k = 0; k < pairs; ++k) {
        tpiece *a = &kept->p[C->idx[k]], *b = &kept->p[C->idx[(k + 1) % len]];
        double mx = 0.5 * (a->pts[2 * a->degree] + b->pts[0]), my = 0.5 * (a->pts[2 * a->degree + 1] + b->pts[1]);
        a->pts[2 * a->degree] = b->pts[0] = mx;
        a->pts[2 * a->degree + 1] = b->pts[1] = my;
    }
    len = collapse_tiny(kept, C->idx, len, closed, KERF_TRIM_TINY * C->tol);
    for (k = 0; k < len; ++k) C->v[k] = pview(&kept->p[C->idx[k]]);
    return len;
}

/* A closed chain smaller (after snapping) than the chaining distance with
 * no area is no loop; other small loops are holes or islands of the offset
 * (three offsets that just fail to cover a spot leave one of a few tol) or
 * what is left of a swallowtail whose pieces all lie within tol of |d|,
 * which region_offset tells apart by the side of the input they lie on
 * (drop_wrong_side). */
static int no_loop(const chainer *C, size_t len)
{
    double lo[2] = { HUGE_VAL, HUGE_VAL }, hi[2] = { -HUGE_VAL, -HUGE_VAL }, bl[2], bh[2];
    size_t k, q;
    for (k = 0; k < len; ++k) {
        kerf_bezier_bbox_hull(&C->v[k], bl, bh, NULL);
        for (q = 0; q < 2; ++q) {
            lo[q] = fmin(lo[q], bl[q]);
            hi[q] = fmax(hi[q], bh[q]);
        }
    }
    return hypot(hi[0] - lo[0], hi[1] - lo[1]) < C->jtol && no_area(C->v, len);
}

/* Room for one more loop; nonzero when out of memory. */
static int loops_room(chainer *C)
{
    kerf_curve **nlp;
    if (C->nl < C->cap) return 0;
    nlp = (kerf_curve **)kerf__enlarge(C->alloc, C->loops, C->nl, 2 * C->cap, sizeof *nlp);
    if (!nlp) return -1;
    C->loops = nlp;
    C->cap *= 2;
    return 0;
}

/* The fillets' buffers for a chain of len pieces; nonzero when out of
 * memory. */
static int fillet_room(chainer *C, size_t len)
{
    const kerf_allocator *alloc = C->alloc;
    if (C->fcap >= len) return 0;
    kerf__free(alloc, C->afrom);
    kerf__free(alloc, C->fv);
    kerf__free(alloc, C->fp);
    kerf__free(alloc, C->fdrop);
    C->fcap = 2 * len;
    C->afrom = (size_t *)kerf__alloc(alloc, 2 * C->fcap * sizeof *C->afrom);
    C->fv = (kerf_bezier *)kerf__alloc(alloc, 3 * C->fcap * sizeof *C->fv);
    C->fp = (tpiece **)kerf__alloc(alloc, C->fcap * sizeof *C->fp);
    C->fdrop = (unsigned char *)kerf__alloc(alloc, C->fcap);
    return !C->afrom || !C->fv || !C->fp || !C->fdrop ? -1 : 0;
}

/* The chain as loop C->loops[C->nl] with its corners at the cuts rounded:
 * fillets first (they shorten pieces in place, drop those they bridge and
 * append arcs), then the views in loop order, each arc after the piece it
 * follows. */
static kerf_status fillet_chain(chainer *C, size_t len, int closed)
{
    size_t k, q, m = 0, joints = closed ? len : len - 1;
    tpiece **fp;
    if (fillet_room(C, len)) return KERF_ERR_NOMEM;
    fp = C->fp;
    C->arcs.count = 0;
    for (k = 0; k < len; ++k) {
        fp[k] = &C->kept->p[C->idx[k]];
        C->fdrop[k] = 0;
        C->afrom[2 * k] = C->afrom[2 * k + 1] = 0; /* arcs [from, to) after position k */
    }
    for (k = 0; k < joints; ++k) {
        size_t from = C->arcs.count, at = 0;
        int r;
        if (C->fdrop[k] || C->fdrop[(k + 1) % len] || !(fp[k]->cut_end || fp[(k + 1) % len]->cut_start)) continue;
        r = fillet_corner(fp, len, closed, k, C->fdrop, C->fillet, &C->arcs, &at);
        if (r < 0) return KERF_ERR_NOMEM;
        if (r > 0) {
            C->afrom[2 * at] = from;
            C->afrom[2 * at + 1] = C->arcs.count;
        }
    }
    for (k = 0; k < len; ++k) {
        if (C->fdrop[k]) continue;
        C->fv[m++] = pview(fp[k]);
        for (q = C->afrom[2 * k]; q < C->afrom[2 * k + 1]; ++q) C->fv[m++] = pview(&C->arcs.p[q]);
    }
    return kerf_curve_from_beziers(m, C->fv, closed, C->alloc, &C->loops[C->nl], NULL);
}

/* The newest loop untangled, and a closed one that touches itself split at
 * the contact (the parts checked again, as the joint moved). */
static kerf_status split_pinches(chainer *C, int closed)
{
    size_t q = C->nl - 1;
    kerf_status st = untangle(&C->loops[C->nl - 1], C->tol, C->alloc);
    if (st < 0 || !closed) return st;
    while (q < C->nl) {
        kerf_curve *pa = NULL, *pb = NULL;
        int sp = split_pinch(C->loops[q], KERF_TRIM_PINCH * C->tol, C->alloc, &pa, &pb);
        if (sp < 0) return KERF_ERR_NOMEM;
        if (sp == 0) {
            ++q;
            continue;
        }
        if (loops_room(C)) {
            kerf_curve_free(pa);
            kerf_curve_free(pb);
            return KERF_ERR_NOMEM;
        }
        kerf_curve_free(C->loops[q]);
        C->loops[q] = pa;
        C->loops[C->nl++] = pb;
        st = untangle(&C->loops[q], C->tol, C->alloc);
        if (st >= 0) st = untangle(&C->loops[C->nl - 1], C->tol, C->alloc);
        if (st < 0) return st;
    }
    return st;
}

/* One chain from kept piece i, made a loop (or dropped as none). */
static kerf_status chain_from(chainer *C, size_t i)
{
    double start[2], end[2];
    int closed;
    kerf_status st;
    size_t len = walk_chain(C, i, start, end, &closed);
    len = cut_spur(C, len, start, end, &closed);
    len = chain_joints(C, len, closed);
    if (closed && no_loop(C, len)) return KERF_OK;
    if (loops_room(C)) return KERF_ERR_NOMEM;
    if (C->fillet > 0 && len > 1)
        st = fillet_chain(C, len, closed);
    else
        st = kerf_curve_from_beziers(len, C->v, closed, C->alloc, &C->loops[C->nl], NULL);
    if (st < 0) return st;
    ++C->nl;
    return split_pinches(C, closed);
}

static void chainer_free(chainer *C)
{
    const kerf_allocator *alloc = C->alloc;
    size_t i;
    for (i = 0; i < C->nl; ++i) kerf_curve_free(C->loops[i]);
    plist_free(&C->arcs);
    kerf__free(alloc, C->afrom);
    kerf__free(alloc, C->fv);
    kerf__free(alloc, C->fp);
    kerf__free(alloc, C->fdrop);
    kerf__free(alloc, C->used);
    kerf__free(alloc, C->v);
    kerf__free(alloc, C->idx);
    kerf__free(alloc, C->loops);
    kerf__free(alloc, C->starts);
    kerf__boxtree_free(C->sx.tree);
}

static kerf_status build_loops(plist *kept, double jtol, double tol, double fillet, int join_open,
                               const kerf_allocator *alloc, kerf_region *out, double *sharpest)
{
    size_t n = kept->count, oi;
    kerf_status st = KERF_OK;
    chainer C;
    memset(&C, 0, sizeof C);
    C.kept = kept;
    C.jtol = jtol;
    C.tol = tol;
    C.fillet = fillet;
    C.join_open = join_open;
    C.alloc = alloc;
    C.sharpest = sharpest;
    C.arcs.alloc = alloc;
    C.cap = 16;
    C.used = (unsigned char *)kerf__alloc(alloc, n ? n : 1);
    C.v = (kerf_bezier *)kerf__alloc(alloc, (n ? n : 1) * sizeof *C.v);
    C.idx = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof *C.idx);
    C.loops = (kerf_curve **)kerf__alloc(alloc, C.cap * sizeof *C.loops);
    if (!C.used || !C.v || !C.loops || !C.idx) st = KERF_ERR_NOMEM;
    if (st >= 0) {
        memset(C.used, 0, n ? n : 1);
        if (start_index_build(&C.sx, kept, alloc) != 0) st = KERF_ERR_NOMEM;
    }
    if (st >= 0 && join_open && n > 1 && open_starts(&C)) st = KERF_ERR_NOMEM;
    for (oi = 0; oi < n && st >= 0; ++oi) {
        size_t i = C.starts ? C.starts[oi] : oi;
        if (!C.used[i]) st = chain_from(&C, i);
    }
    if (st >= 0 && join_open && join_open_chains(C.loops, &C.nl, 1e-3 * jtol, alloc)) st = KERF_ERR_NOMEM;
    if (st >= 0) {
        out->loops = (kerf_curve **)kerf__alloc(alloc, (C.nl ? C.nl : 1) * sizeof(kerf_curve *));
        if (!out->loops) st = KERF_ERR_NOMEM;
    }
    if (st >= 0) {
        if (C.nl) memcpy(out->loops, C.loops, C.nl * sizeof(kerf_curve *));
        out->count = C.nl;
        C.nl = 0;
    }
    chainer_free(&C);
    return st;
}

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
        box_add(b, s.points, s.degree + 1);
        *boxes += (b[2] - b[0]) * (b[3] - b[1]);
        if (all) box_add(all, s.points, s.degree + 1);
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
static int drop_duplicates(kerf_region *r, double tol, const kerf_allocator *alloc)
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
#define KERF_TRIM_DEEP 0.45
/* A lens piece ending at nothing at both ends is dropped only when its box
 * is smaller than this many tol (a loop that did not close, 48 000 tol
 * round, has points that deep where the rest of the result is amiss too:
 * said, not dropped). */
#define KERF_TRIM_LENS_MAX 1000.0
static int drop_leftovers(kerf_region *r, const input_index *ix, double rdeep, double jtol, double tol,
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
            loop_box(c, box);
            small = box_diag(box) <= KERF_TRIM_LENS_MAX * tol;
            for (k = 0; (a0 || a1 || small) && !deep && k < n; ++k) {
                kerf_curve_segment(c, k, &s, NULL, NULL, NULL);
                for (j = 0; j <= KERF_TRIM_DUP_SAMPLES && !deep; ++j) {
                    double q[2];
                    kerf__eval_point(&s, (double)j / KERF_TRIM_DUP_SAMPLES, q);
                    deep = input_closer(ix, q, rdeep);
                }
            }
            if (a0 != a1 || deep) x.gone[i] = changed = 1;
        }
    }
    sweep_gone(r, &x, alloc);
    return 0;
}

typedef struct {
    double size; /* |control polygon area| */
    double area; /* signed area: the control polygon's where it decides the sign */
    size_t i;
} oloop;

static int cmp_oloop(const void *x, const void *y)
{
    double a = ((const oloop *)x)->size, b = ((const oloop *)y)->size;
    return a > b ? -1 : (a < b ? 1 : 0);
}

/* Drop the closed loops of r whose orientation contradicts their nesting
 * (counter-clockwise at even depth, clockwise at odd).  Every kept raw piece
 * has the offset region on its left, so every loop of the true boundary is
 * oriented by its depth; a loop that is not consists of pieces with the
 * region on the wrong side: where two offsets overlap by less than tol (two
 * profiles whose offsets just touch), the lens between them is within tol of
 * |d| everywhere and survives the distance test, but it bounds the overlap,
 * not the union.  Loops are taken largest first (by control polygon area; a
 * loop can only lie inside a larger one), their depth counted among the
 * loops kept before them. */
static kerf_status drop_misoriented(kerf_region *r, const kerf_allocator *alloc)
{
    size_t n = r->count, i, k, m, nb = 0;
    oloop *order = (oloop *)kerf__alloc(alloc, (n ? n : 1) * sizeof *order);
    lbox *boxes = (lbox *)kerf__alloc(alloc, (n ? n : 1) * sizeof *boxes);
    size_t *rank = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof *rank);
    unsigned char *keep = (unsigned char *)kerf__alloc(alloc, n ? n : 1);
    kerf__boxtree *tree = NULL;
    idset cand = { NULL, 0, NULL };
    kerf_status st = KERF_OK;
    if (!order || !boxes || !rank || !keep || idset_new(&cand, n, alloc) != 0) {
        st = KERF_ERR_NOMEM;
        goto done;
    }
    for (i = 0; i < n; ++i) {
        double ap, bx, *box = boxes[nb].box;
        keep[i] = 1;
        order[i].i = i;
        order[i].size = -1.0; /* open chains: last, never containers */
        if (!kerf_curve_is_closed(r->loops[i])) continue;
        box[0] = box[1] = HUGE_VAL;
        box[2] = box[3] = -HUGE_VAL;
        polygon_area(r->loops[i], &ap, &bx, box);
        order[i].size = fabs(ap);
        order[i].area = fabs(ap) > 2.0 * bx ? ap : HUGE_VAL; /* HUGE_VAL: exact area needed */
        boxes[nb].i = i;
        ++nb;
    }
    qsort(order, n, sizeof *order, cmp_oloop);
    tree = tree_of(boxes, nb, sizeof *boxes, offsetof(lbox, box), alloc);
    if (!tree) {
        st = KERF_ERR_NOMEM;
        goto done;
    }
    for (i = 0; i < n; ++i) rank[order[i].i] = i;
    for (k = 0; k < n; ++k) {
        const kerf_curve *c;
        double q[6], area;
        size_t b;
        int depth = 0;
        i = order[k].i;
        c = r->loops[i];
        if (!kerf_curve_is_closed(c)) continue;
        area = order[k].area < HUGE_VAL ? order[k].area : kerf__curve_area(c);
        {
            double cb[4];
            loop_box(c, cb);
            nest_points(c, nest_step(area, cb), q);
        }
        nest_candidates(tree, q, &cand);
        for (b = 0; b < cand.n; ++b) {
            const lbox *lb = &boxes[cand.ids[b]];
            size_t j = lb->i;
            if (rank[j] < k && keep[j] && nested_in(r->loops[j], lb->box, q)) ++depth;
        }
        /* (zero area counts as wrong: a doubled stretch, where two raw
         * pieces overlap in opposite directions -- a part of the region
         * with no interior) */
        if (depth % 2 == 0 ? !(area > 0) : !(area < 0)) keep[i] = 0;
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
    idset_free(&cand, alloc);
    return st;
}

/* ---- crossing input loops read as their union ------------------------------------ */

/* A region's loops may touch but not cross.  Where closed input loops cross
 * (kerf_region_from_curves found it), the input is read as a filled set
 * instead (trimming.md, "Crossing input loops"): each loop is a shape (+1)
 * or a hole (-1) by the parity of the number of loops it lies inside of
 * among those it does not cross (a loop crossing another is inside it only
 * in part), and a point is in the set when the shapes around it outnumber
 * the holes, sum of role_j [winding_j(p) != 0] > 0 -- the union of
 * overlapping shapes, a figure eight's two lobes, the union of overlapping
 * holes.  The loops are cut at their crossings; a piece is boundary where
 * the set is on one side of it and not on the other, turned so that the
 * set is on its left; the pieces are chained at their ends into loops. */

/* Cuts of one loop (chain parameters). */
typedef struct {
    double *t;
    size_t n, cap;
} cutlist;

static int cut_push(const kerf_allocator *a, cutlist *l, double t)
{
    void *p = l->t;
    int r = room_for_one(a, &p, l->n, &l->cap, sizeof(double), 16);
    l->t = (double *)p;
    if (r) return -1;
    l->t[l->n++] = t;
    return 0;
}

/* The chain parameter range [*t0, *t1] of c. */
static void chain_range(const kerf_curve *c, double *t0, double *t1)
{
    kerf_bezier s;
    kerf_curve_segment(c, 0, &s, t0, NULL, NULL);
    kerf_curve_segment(c, kerf_curve_segment_count(c) - 1, &s, NULL, t1, NULL);
}

/* Whether chain parameter t of c is at a joint (within 1e-6 of its
 * segment's length in parameter): no tangent there, and a ray from there
 * runs along the joint's other segment. */
static int at_joint(const kerf_curve *c, double t)
{
    kerf_bezier s;
    double a = 0, b = 1;
    kerf_curve_segment(c, kerf__curve_locate(c, t), &s, &a, &b, NULL);
    return t - a < 1e-6 * (b - a) || b - t < 1e-6 * (b - a);
}

/* Point and unit tangent of closed chain c at chain parameter t. */
static void chain_frame(const kerf_curve *c, double t, double *p, double *tg)
{
    kerf_bezier s;
    t = kerf__chain_locate(c, t, &s);
    kerf__eval_point(&s, t, p);
    unit_tangent(&s, t, tg);
}

/* Whether cuts a < b (chain parameters; b may pass the loop's end by up to
 * a period) of closed chain c are apart: by more than rounding in
 * parameter, and the piece between them reaching farther than r from its
 * start (at its middle or its end). */
static int cuts_apart(const kerf_curve *c, double a, double b, double period, double r)
{
    double t0, t1, p[2], q[2], tg[2], m = 0.5 * (a + b);
    if (!(b - a > 1e-12 * period)) return 0;
    chain_range(c, &t0, &t1);
    chain_frame(c, a, p, tg);
    chain_frame(c, m > t1 ? m - period : m, q, tg);
    if (hypot(q[0] - p[0], q[1] - p[1]) > r) return 1;
    chain_frame(c, b > t1 ? b - period : b, q, tg);
    return hypot(q[0] - p[0], q[1] - p[1]) > r;
}

/* Winding number of closed chain c about m (no closer than eps to it along
 * the ray), counted on the ray from m along the unit vector n: the roots of
 * the homogeneous y' (across the ray) of each segment in Bernstein form
 * where x' (along it) > eps, each +1 crossing upwards and -1 downwards.
 * *unsure is set where the ray passes within rounding of a segment's end or
 * touches a segment (the caller tries another ray).  tg (not NULL): the
 * passes of c through m (within eps) are counted, into pass[0] where c runs
 * along tg there and into pass[1] where it runs against it. */
static int seg_ray(const kerf_bezier *sp, const double *m, const double *n, double eps, int *unsure,
                   const double *tg, int *pass)
{
    const kerf_bezier s = *sp;
    double cy[KERF_MAX_DEGREE + 1], roots[2 * KERF_MAX_DEGREE + 2];
    size_t cnt = 0, k;
    int pos = 1, neg = 1, ahead = 0, w = 0;
    for (k = 0; k <= s.degree; ++k) {
        double dx = s.points[2 * k] - m[0], dy = s.points[2 * k + 1] - m[1];
        double x = dx * n[0] + dy * n[1], y = -dx * n[1] + dy * n[0];
        cy[k] = (s.weights ? s.weights[k] : 1.0) * y;
        pos = pos && cy[k] > 0;
        neg = neg && cy[k] < 0;
        ahead = ahead || x > eps;
    }
    if (pos || neg || (!ahead && !tg)) return 0; /* the convex hull misses the ray */
    if (kerf_bernstein_roots(s.degree, cy, 1e-13, roots, sizeof roots / sizeof roots[0], &cnt, NULL) != KERF_OK)
        return 0;
    for (k = 0; k < cnt; ++k) {
        double D[6], x, dy;
        kerf_bezier_deriv(&s, 1, roots[k], D, NULL);
        x = (D[0] - m[0]) * n[0] + (D[1] - m[1]) * n[1];
        dy = -D[2] * n[1] + D[3] * n[0];
        if (tg && fabs(x) <= eps) ++pass[D[2] * tg[0] + D[3] * tg[1] > 0 ? 0 : 1]; /* c passes through m */
        if (!(x > eps)) continue;
        if (roots[k] < 1e-9 || roots[k] > 1.0 - 1e-9 || fabs(dy) <= 1e-9 * hypot(D[2], D[3])) *unsure = 1;
        w += dy > 0 ? 1 : -1;
    }
    return w;
}

/* The loops' segments in a box tree of their control boxes (grown by the
 * query's eps), for the winding numbers along a ray (windings_at) without a
 * pass over every segment of every loop: the side test of the pieces of
 * one long self-crossing loop was quadratic (a path of 200 000 segments:
 * most of a minute).  A segment whose box the ray from m - eps n misses
 * neither crosses it ahead of m nor passes through m, so the sums are
 * ray_winding's. */
typedef struct {
    kerf__boxtree *tree;
    size_t *loop, *seg; /* per box */
    const kerf_region *region;
    const double *m, *n, *tg;
    double eps;
    int *w, *pass; /* the query's: per loop its winding number, its passes along and against tg */
    int unsure;
    /* the loops the query's ray met, and loop i (windings_at): the only
     * ones whose entries of w, pass and the caller's wl, wr are not 0, so
     * a query costs what the ray meets, not the loop count (10 000
     * scattered stars: a pass over all loops per piece was quadratic) */
    size_t *touched, ntouched;
    unsigned char *seen;
    /* the loops' boxes (grown as the segments') in a tree of their own: a
     * loop whose box does not hold m winds 0 about it and does not pass
     * through it, and the ray meets the others' segments only before it
     * leaves their boxes, so it ends there, and the segments of the other
     * loops it meets are passed over (scattered stars: a ray to infinity
     * met O(sqrt n) of them) */
    kerf__boxtree *loop_tree;
    double *lbox;
    unsigned char *near; /* the query's loops whose box holds m */
    size_t *nears, nnear;
    double tmax;
} wind_index;

static int wind_index_build(wind_index *x, const kerf_region *region, double eps, const kerf_allocator *alloc)
{
    size_t i, k, n = 0, b = 0;
    double *boxes;
    memset(x, 0, sizeof *x);
    x->region = region;
    x->eps = eps;
    for (i = 0; i < region->count; ++i) n += kerf_curve_segment_count(region->loops[i]);
    boxes = (double *)kerf__alloc(alloc, (n ? n : 1) * 4 * sizeof(double));
    x->loop = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof(size_t));
    x->seg = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof(size_t));
    x->w = (int *)kerf__alloc(alloc, 3 * (region->count ? region->count : 1) * sizeof(int));
    x->pass = x->w ? x->w + (region->count ? region->count : 1) : NULL;
    x->touched = (size_t *)kerf__alloc(alloc, (region->count ? region->count : 1) * sizeof(size_t));
    x->seen = (unsigned char *)kerf__alloc(alloc, 2 * (region->count ? region->count : 1));
    x->near = x->seen ? x->seen + (region->count ? region->count : 1) : NULL;
    x->nears = (size_t *)kerf__alloc(alloc, (region->count ? region->count : 1) * sizeof(size_t));
    x->lbox = (double *)kerf__alloc(alloc, 4 * (region->count ? region->count : 1) * sizeof(double));
    x->ntouched = x->nnear = 0;
    x->loop_tree = NULL;
    if (x->w) memset(x->w, 0, 3 * (region->count ? region->count : 1) * sizeof(int));
    if (x->seen) memset(x->seen, 0, 2 * (region->count ? region->count : 1));
    if (x->lbox)
        for (i = 0; i < region->count; ++i) {
            x->lbox[4 * i] = x->lbox[4 * i + 1] = HUGE_VAL;
            x->lbox[4 * i + 2] = x->lbox[4 * i + 3] = -HUGE_VAL;
        }
    if (boxes && x->loop && x->seg && x->w && x->touched && x->seen && x->nears && x->lbox) {
        for (i = 0; i < region->count; ++i)
            for (k = 0; k < kerf_curve_segment_count(region->loops[i]); ++k, ++b) {
                kerf_bezier s;
                double *bx = boxes + 4 * b;
                size_t j;
                kerf_curve_segment(region->loops[i], k, &s, NULL, NULL, NULL);
                bx[0] = bx[2] = s.points[0];
                bx[1] = bx[3] = s.points[1];
                for (j = 1; j <= s.degree; ++j) {
                    bx[0] = fmin(bx[0], s.points[2 * j]);
                    bx[1] = fmin(bx[1], s.points[2 * j + 1]);
                    bx[2] = fmax(bx[2], s.points[2 * j]);
                    bx[3] = fmax(bx[3], s.points[2 * j + 1]);
                }
                kerf__box_grown(bx, 2.0 * eps, bx);
                x->loop[b] = i;
                x->seg[b] = k;
                x->lbox[4 * i] = fmin(x->lbox[4 * i], bx[0]);
                x->lbox[4 * i + 1] = fmin(x->lbox[4 * i + 1], bx[1]);
                x->lbox[4 * i + 2] = fmax(x->lbox[4 * i + 2], bx[2]);
                x->lbox[4 * i + 3] = fmax(x->lbox[4 * i + 3], bx[3]);
            }
        x->tree = kerf__boxtree_new(boxes, n, alloc);
        x->loop_tree = kerf__boxtree_new(x->lbox, region->count, alloc);
    }
    kerf__free(alloc, boxes);
    return x->tree && x->loop_tree ? 0 : -1;
}

static void wind_index_free(wind_index *x, const kerf_allocator *alloc)
{
    kerf__boxtree_free(x->tree);
    kerf__free(alloc, x->loop);
    kerf__free(alloc, x->seg);
    kerf__free(alloc, x->w);
    kerf__free(alloc, x->touched);
    kerf__free(alloc, x->seen);
    kerf__free(alloc, x->nears);
    kerf__free(alloc, x->lbox);
    kerf__boxtree_free(x->loop_tree);
}

/* Loop j among the query's touched loops. */
static void wind_touch(wind_index *x, size_t j)
{
    if (x->seen[j]) return;
    x->seen[j] = 1;
    x->touched[x->ntouched++] = j;
}

static int wind_hit(void *ctx, size_t b)
{
    wind_index *x = (wind_index *)ctx;
    size_t j = x->loop[b];
    kerf_bezier s;
    if (!x->near[j]) return 0; /* (its box does not hold m: it winds 0 about m) */
    kerf_curve_segment(x->region->loops[j], x->seg[b], &s, NULL, NULL, NULL);
    wind_touch(x, j);
    x->w[j] += seg_ray(&s, x->m, x->n, x->eps, &x->unsure, x->tg, x->pass + 2 * j);
    return 0;
}

/* Loop j's box holds the query's m: the ray must reach where it leaves
 * that box (it meets no segment of j beyond). */
static int wind_near(void *ctx, size_t j)
{
    wind_index *x = (wind_index *)ctx;
    const double *b = x->lbox + 4 * j;
    double t = HUGE_VAL;
    int k;
    x->near[j] = 1;
    x->nears[x->nnear++] = j;
    for (k = 0; k < 2; ++k) {
        if (x->n[k] > 0) t = fmin(t, (b[k + 2] - x->m[k]) / x->n[k]);
        if (x->n[k] < 0) t = fmin(t, (b[k] - x->m[k]) / x->n[k]);
    }
    if (t > x->tmax) x->tmax = t;
    return 0;
}

/* Zero the touched loops' entries of w and pass (and of wl, wr when given)
 * and forget them. */
static void wind_clear(wind_index *x, int *wl, int *wr)
{
    size_t k;
    for (k = 0; k < x->ntouched; ++k) {
        size_t j = x->touched[k];
        x->w[j] = x->pass[2 * j] = x->pass[2 * j + 1] = 0;
        if (wl) wl[j] = wr[j] = 0;
        x->seen[j] = 0;
    }
    x->ntouched = 0;
}

/* Every loop's winding number about m along the ray of direction n (ray_winding
 * for all loops at once, into x->w; the passes through m into x->pass). */
static void wind_all(wind_index *x, const double *m, const double *n, const double *tg)
{
    double pb[4];
    size_t k;
    wind_clear(x, NULL, NULL);
    x->m = m;
    x->n = n;
    x->tg = tg;
    x->unsure = 0;
    x->nnear = 0;
    x->tmax = 0.0;
    pb[0] = pb[2] = m[0];
    pb[1] = pb[3] = m[1];
    kerf__boxtree_query(x->loop_tree, pb, wind_near, x);
    if (x->nnear > 0) kerf__boxtree_ray(x->tree, m, n, -x->eps, x->tmax + x->eps, wind_hit, x);
    for (k = 0; k < x->nnear; ++k) x->near[x->nears[k]] = 0;
}

/* A union piece: loop `loop` from chain parameter a to b (b < a: wrapping
 * past the loop's end), reversed when `rev`; `used` when chained. */
typedef struct {
    size_t loop;
    double a, b;
    int rev, used;
    double p0[2], p1[2]; /* its start and end as oriented */
} upiece;

/* Append the parts of loop c from a to b (no wrap) to sc at *m, in the
 * loop's direction or (rev) against it. */
static void append_parts(const kerf_curve *c, double a, double b, int rev, segcopy *sc, size_t *m)
{
    /* (only the segments from a's to b's: a pass over all of them for each
     * piece was quadratic on a long loop) */
    size_t first = kerf__curve_locate(c, a), last = kerf__curve_locate(c, b), k;
    for (k = first; k <= last; ++k) {
        double pts[(KERF_MAX_DEGREE + 1) * 2], w[KERF_MAX_DEGREE + 1];
        size_t i = rev ? first + last - k : k;
        kerf_bezier s;
        int deg = part_of(c, i, a, b, pts, w), rat;
        if (deg < 0) continue;
        kerf_curve_segment(c, i, &s, NULL, NULL, NULL);
        rat = s.weights != NULL;
        s.degree = (size_t)deg;
        s.points = pts;
        s.weights = rat ? w : NULL;
        segcopy_set(sc, (*m)++, &s, rev);
    }
}

/* The fills of a region's loops (kerf_region_from_fills), input_union's
 * rule instead of the roles: per loop its path and its drawn orientation
 * against the stored one (sign), per path its rule (-1: no loop), and room
 * for a winding sum per path. */
typedef struct {
    const kerf_fill *fills;
    const signed char *sign;
    const int *rule;
    int *sum;
} fillset;

/* Whether a point is in the set, from the winding numbers w[j] of the
 * loops about it: by the roles, sum of role_j [w_j != 0] > 0, or (fs) in
 * some path's set by its rule. */
static int set_has(const int *role, const fillset *fs, const int *w, const size_t *loops, size_t n)
{
    /* (over the loops whose w may be nonzero: a path none of them is in
     * sums to 0, filled by neither rule) */
    size_t k;
    if (!fs) {
        int g = 0;
        for (k = 0; k < n; ++k) g += role[loops[k]] * (w[loops[k]] != 0);
        return g > 0;
    }
    for (k = 0; k < n; ++k) fs->sum[fs->fills[loops[k]].path] = 0;
    for (k = 0; k < n; ++k) fs->sum[fs->fills[loops[k]].path] += fs->sign[loops[k]] * w[loops[k]];
    for (k = 0; k < n; ++k) {
        size_t p = fs->fills[loops[k]].path;
        if (fs->rule[p] >= 0 && (fs->rule[p] == KERF_FILL_EVENODD ? fs->sum[p] % 2 != 0 : fs->sum[p] != 0)) return 1;
    }
    return 0;
}

/* Winding numbers of the region's loops just left (wl) and right (wr) of
 * the point p of loop i, whose tangent there is tg: counted from p along a
 * ray into the left, off the normal by an angle that symmetric input's
 * joints are unlikely to line up with (turned again when unsure).  Every
 * pass of a loop through p -- loop i's own, another loop's along a stretch
 * two loops share, loop i's again where it runs back along itself (a
 * triangle mesh's edges chained into one walk, each inner edge drawn both
 * ways) -- changes its winding by one from left to right: down where it
 * runs along tg, up where against it.
 * Returns 1 when a loop before i passes through p (the piece is that
 * loop's too). */
static int windings_at(wind_index *x, size_t i, const double *p, const double *tg, int *wl, int *wr)
{
    static const double turn[3] = { 0.3, -0.45, 0.7 };
    size_t k;
    int r, unsure = 1, shared = 0;
    for (r = 0; r < 3 && unsure; ++r) {
        double cs = cos(turn[r]), sn = sin(turn[r]), nv[2];
        nv[0] = -tg[1] * cs - tg[0] * sn; /* the left normal turned by turn[r] */
        nv[1] = tg[0] * cs - tg[1] * sn;
        wind_clear(x, wl, wr); /* (the previous query's entries of wl and wr too) */
        wind_all(x, p, nv, tg);
        wind_touch(x, i);
        unsure = x->unsure;
        shared = 0;
        for (k = 0; k < x->ntouched; ++k) {
            size_t j = x->touched[k];
            int *pass = x->pass + 2 * j;
            wl[j] = x->w[j];
            if (j == i && pass[0] == 0) pass[0] = 1; /* (its own piece runs along tg) */
            wr[j] = wl[j] - pass[0] + pass[1];
            if (j < i && pass[0] + pass[1] > 0) shared = 1;
        }
    }
    return shared;
}

/* On which sides of loop i's piece from chain parameter pa on for len
 * (past the loop's end: on from its start) the set is, *fl left and *fr
 * right: probed at the piece's middle, unless that is a joint (a symmetric
 * piece's often is), then off the middle.  Returns 0 when a loop before i
 * passes there too (the piece is that loop's as well, which stands for
 * it).  wind, windr: room for the loops' winding numbers. */
static int piece_sides(wind_index *wx, size_t i, double pa, double len, const int *role, const fillset *fs,
                       int *wind, int *windr, int *fl, int *fr)
{
    const kerf_region *region = wx->region;
    static const double probe[3] = { 0.5, 0.381966, 0.618034 };
    const kerf_curve *c = region->loops[i];
    double t0, t1, mid = 0.0, p[2], tg[2];
    int f;
    chain_range(c, &t0, &t1);
    for (f = 0; f < 3; ++f) {
        mid = pa + probe[f] * len;
        if (mid > t1) mid -= t1 - t0;
        if (!at_joint(c, mid)) break;
    }
    chain_frame(c, mid, p, tg);
    if (windings_at(wx, i, p, tg, wind, windr)) return 0;
    *fl = set_has(role, fs, wind, wx->touched, wx->ntouched);
    *fr = set_has(role, fs, windr, wx->touched, wx->ntouched);
    return 1;
}

static int cmp_pair(const void *x, const void *y)
{
    const size_t *a = (const size_t *)x, *b = (const size_t *)y;
    if (a[0] != b[0]) return a[0] < b[0] ? -1 : 1;
    return a[1] < b[1] ? -1 : (a[1] > b[1] ? 1 : 0);
}

/* Whether loops i and j cross: (min, max) in the sorted pairs. */
static int pairs_have(const size_t *pairs, size_t npairs, size_t i, size_t j)
{
    size_t key[2], lo = 0, hi = npairs / 2;
    key[0] = i < j ? i : j;
    key[1] = i < j ? j : i;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        int c = cmp_pair(pairs + 2 * mid, key);
        if (c == 0) return 1;
        if (c < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return 0;
}

typedef struct {
    size_t *ids, n;
} hit_list;

static int collect_hit(void *ctx, size_t id)
{
    hit_list *h = (hit_list *)ctx;
    h->ids[h->n++] = id;
    return 0;
}

/* The nearest piece start to p: unused, or the chain's first. */
typedef struct {
    const upiece *pc;
    const double *p;
    size_t first, best;
    double bd;
} start_query;

static int nearest_start_hit(void *ctx, size_t q)
{
    start_query *s = (start_query *)ctx;
    double dd = hypot(s->pc[q].p0[0] - s->p[0], s->pc[q].p0[1] - s->p[1]);
    if ((!s->pc[q].used || q == s->first) && (dd < s->bd || (dd == s->bd && q < s->best))) {
        s->bd = dd;
        s->best = q;
    }
    return 0;
}

/* The union of crossing loops (input_union), its state. */
typedef struct {
    const kerf_region *region;
    const fillset *fs;
    const kerf_allocator *alloc;
    double tol, itol;
    size_t nl;
    cutlist *cuts;
    double *boxes, *area;
    int *role, *wind, *windr;
    size_t *pairs, npairs, paircap; /* the pairs of loops that cross (2 entries each) */
    kerf__boxtree *ltree, *ptree;   /* the loops' boxes; the pieces' starts */
    size_t *lhits;
    upiece *pc;
    size_t np, pcap;
    kerf_curve **loops;
    size_t nout;
    segcopy sc;
    wind_index wx;
} unioner;

/* Pair la, lb (la != lb) of crossing loops noted; nonzero when out of
 * memory. */
static int pair_push(unioner *U, size_t la, size_t lb)
{
    void *q = U->pairs;
    size_t c2 = U->paircap / 2;
    if (room_for_one(U->alloc, &q, U->npairs / 2, &c2, 2 * sizeof(size_t), 16)) return -1;
    U->pairs = (size_t *)q;
    U->paircap = 2 * c2;
    U->pairs[U->npairs++] = la < lb ? la : lb;
    U->pairs[U->npairs++] = la < lb ? lb : la;
    return 0;
}

/* The crossings (as kerf_region_from_curves found that there are some)
 * cut their loops, and the pairs of loops that cross, each once, in order
 * for pairs_have's bisection (a scan of the pairs for each crossing and
 * each role test was cubic in the loops of a scatter of overlapping
 * stars).  Nonzero when out of memory. */
static int union_cuts(unioner *U)
{
    xinglist xl = { NULL, 0, 0 };
    size_t k;
    int fail = 0;
    if (loops_cross(U->region, U->itol, U->alloc, NULL, NULL, NULL, &xl) < 0) fail = -1;
    for (k = 0; k < xl.n && !fail; ++k) {
        const xing *c = &xl.v[k];
        if (cut_push(U->alloc, &U->cuts[c->la], c->ta) || cut_push(U->alloc, &U->cuts[c->lb], c->tb)) fail = -1;
        if (!fail && c->la != c->lb && pair_push(U, c->la, c->lb)) fail = -1;
    }
    kerf__free(U->alloc, xl.v);
    if (fail || !U->npairs) return fail;
    {
        size_t u = 2, *pairs = U->pairs;
        qsort(pairs, U->npairs / 2, 2 * sizeof(size_t), cmp_pair);
        for (k = 2; k < U->npairs; k += 2)
            if (pairs[k] != pairs[u - 2] || pairs[k + 1] != pairs[u - 1]) {
                pairs[u++] = pairs[k];
                pairs[u++] = pairs[k + 1];
            }
        U->npairs = u;
    }
    return 0;
}

/* Each loop's cuts sorted; cuts within rounding of each other, or of the
 * loop's ends, are one; so are cuts whose piece between them lies within
 * KERF_TRIM_JOIN itol of its start (a shape's corner 5e-8 off a hole's
 * corner that it fills cut a crumb of the hole's edge, whose sides the
 * loops passing within itol made undecidable). */
static void merge_cuts(unioner *U)
{
    size_t i, k, m;
    double r = KERF_TRIM_JOIN * U->itol;
    for (i = 0; i < U->nl; ++i) {
        const kerf_curve *c = U->region->loops[i];
        cutlist *cl = &U->cuts[i];
        double t0, t1, period;
        if (cl->n == 0) continue;
        chain_range(c, &t0, &t1);
        period = t1 - t0;
        qsort(cl->t, cl->n, sizeof(double), cmp_double);
        for (k = 0, m = 0; k < cl->n; ++k)
            if (m == 0 || cuts_apart(c, cl->t[m - 1], cl->t[k], period, r)) cl->t[m++] = cl->t[k];
        if (m > 1 && !cuts_apart(c, cl->t[m - 1], cl->t[0] + period, period, r)) --m;
        cl->n = m;
    }
}

/* The role of loop i: inside how many larger loops it does not cross, or
 * crosses by less than tol (nesting.c), from the loops whose boxes may
 * hold its (a box tree: every pair of loops was compared). */
static int loop_role(unioner *U, size_t i)
{
    const kerf_region *region = U->region;
    double q[6], bi[4], qb[4];
    int depth = 0, m;
    double h = nest_step(kerf__curve_area(region->loops[i]), U->boxes + 4 * i);
    size_t nh = 0, hk;
    for (m = 0; m < 3; ++m) nest_point(region->loops[i], m, h, q + 2 * m);
    ends_box(region->loops[i], bi);
    if (U->ltree) {
        hit_list hl;
        hl.ids = U->lhits;
        hl.n = 0;
        kerf__box_grown(bi, U->tol, qb);
        kerf__boxtree_query(U->ltree, qb, collect_hit, &hl);
        nh = hl.n;
    }
    for (hk = 0; hk < nh; ++hk) {
        size_t j = U->lhits[hk];
        const double *bj = U->boxes + 4 * j;
        int crosses;
        double g;
        if (j == i) continue;
        crosses = pairs_have(U->pairs, U->npairs, i, j);
        g = crosses ? U->tol : 0.0;
        if (bi[0] < bj[0] - g || bi[1] < bj[1] - g || bi[2] > bj[2] + g || bi[3] > bj[3] + g) continue;
        /* (a loop lies inside a larger one only: a triangle sharing two
         * edges with the quadrilateral it is a hole of has the nest points
         * of the quadrilateral's edges there inside it too) */
        if (U->area[j] > U->area[i] &&
            (!crosses ? nested_in(region->loops[j], bj, q)
                      : kerf__loop_within(region->loops[i], U->cuts[i].t, U->cuts[i].n, region->loops[j], U->tol)))
            ++depth;
    }
    return depth % 2 == 0 ? 1 : -1;
}

/* Every loop's role (without fill rules); nonzero when out of memory. */
static int union_roles(unioner *U)
{
    size_t i, nl = U->nl;
    for (i = 0; i < nl; ++i) U->area[i] = fabs(kerf__curve_area(U->region->loops[i]));
    if (U->fs) return 0;
    if (nl > 1) {
        U->ltree = kerf__boxtree_new(U->boxes, nl, U->alloc);
        U->lhits = (size_t *)kerf__alloc(U->alloc, nl * sizeof(size_t));
        if (!U->ltree || !U->lhits) return -1;
    }
    for (i = 0; i < nl; ++i) U->role[i] = loop_role(U, i);
    return 0;
}

/* The pieces between the cuts, kept where the set is on one side only;
 * nonzero when out of memory. */
static int union_pieces(unioner *U)
{
    size_t i, k;
    for (i = 0; i < U->nl; ++i) {
        const kerf_curve *c = U->region->loops[i];
        double t0, t1, period;
        size_t m = U->cuts[i].n;
        if (m == 0) continue;
        chain_range(c, &t0, &t1);
        period = t1 - t0;
        for (k = 0; k < m; ++k) {
            double pa = U->cuts[i].t[k], pb = U->cuts[i].t[(k + 1) % m], len = pb > pa ? pb - pa : pb + period - pa;
            double tg[2];
            int fl, fr;
            upiece u;
            if (!piece_sides(&U->wx, i, pa, len, U->role, U->fs, U->wind, U->windr, &fl, &fr) || fl == fr) continue;
            if (U->np == U->pcap) {
                void *q = U->pc;
                int r = room_for_one(U->alloc, &q, U->np, &U->pcap, sizeof *U->pc, 16);
                U->pc = (upiece *)q;
                if (r) return -1;
            }
            u.loop = i;
            u.a = pa;
            u.b = pb;
            u.rev = !fl;
            u.used = 0;
            chain_frame(c, u.rev ? pb : pa, u.p0, tg);
            chain_frame(c, u.rev ? pa : pb, u.p1, tg);
            U->pc[U->np++] = u;
        }
    }
    return 0;
}

/* The loops that cross nothing into U->loops as they are (with fill rules:
 * a loop bounds the set where it is in on one side only, with the set on
 * its left); nonzero when out of memory. */
static int union_whole_loops(unioner *U)
{
    size_t i;
    for (i = 0; i < U->nl; ++i)
        if (U->cuts[i].n == 0) {
            int rev = 0;
            if (U->fs) {
                double t0, t1;
                int fl, fr;
                chain_range(U->region->loops[i], &t0, &t1);
                if (!piece_sides(&U->wx, i, t0, t1 - t0, U->role, U->fs, U->wind, U->windr, &fl, &fr) || fl == fr)
                    continue;
                rev = !fl;
            }
            if (copy_curve(U->region->loops[i], rev, U->alloc, &U->loops[U->nout]) != KERF_OK) return -1;
            ++U->nout;
        }
    return 0;
}

/* The pieces' starts in a box tree; nonzero when out of memory. */
static int start_tree(unioner *U)
{
    size_t i, np = U->np;
    double *sb;
    if (!np) return 0;
    sb = (double *)kerf__alloc(U->alloc, np * 4 * sizeof(double));
    if (!sb) return -1;
    for (i = 0; i < np; ++i) {
        sb[4 * i] = sb[4 * i + 2] = U->pc[i].p0[0];
        sb[4 * i + 1] = sb[4 * i + 3] = U->pc[i].p0[1];
    }
    U->ptree = kerf__boxtree_new(sb, np, U->alloc);
    kerf__free(U->alloc, sb);
    return U->ptree ? 0 : -1;
}

/* Piece cur's segments appended to U->sc (after m of them). */
static void append_piece(unioner *U, size_t cur, size_t *m)
{
    const upiece *p = &U->pc[cur];
    const kerf_curve *c = U->region->loops[p->loop];
    double t0, t1;
    chain_range(c, &t0, &t1);
    if (p->b > p->a) {
        append_parts(c, p->a, p->b, p->rev, &U->sc, m);
    } else if (!p->rev) {
        append_parts(c, p->a, t1, 0, &U->sc, m);
        append_parts(c, t0, p->b, 0, &U->sc, m);
    } else {
        append_parts(c, t0, p->b, 1, &U->sc, m);
        append_parts(c, p->a, t1, 1, &U->sc, m);
    }
}

/* Segment copies e's end and f's start meet at their middle. */
static void meet_ends(unioner *U, size_t e, size_t f)
{
    double *pe = segcopy_end(&U->sc, e, 1), *pf = segcopy_end(&U->sc, f, 0);
    pe[0] = pf[0] = 0.5 * (pe[0] + pf[0]);
    pe[1] = pf[1] = 0.5 * (pe[1] + pf[1]);
}

/* The loop chained from piece i (each piece goes on with the unused one
 * starting nearest its end) into U->loops: 0, 1 when no piece goes on
 * somewhere (not a union this reads), -1 when out of memory. */
static int union_chain(unioner *U, size_t i)
{
    size_t cur = i, m = 0, first = 0;
    kerf_status s3;
    for (;;) {
        size_t from = m;
        start_query sq;
        double qb[4];
        U->pc[cur].used = 1;
        append_piece(U, cur, &m);
        /* meet the piece before at the middle of the two ends */
        if (from > first && m > from) meet_ends(U, from - 1, from);
        /* the nearest start within tol, unused or the chain's own first (a
         * box tree of the starts: a scan of all pieces for each was
         * quadratic) */
        sq.pc = U->pc;
        sq.p = U->pc[cur].p1;
        sq.first = i;
        sq.best = U->np;
        sq.bd = HUGE_VAL;
        kerf__box_about(U->pc[cur].p1, U->tol, qb);
        kerf__boxtree_query(U->ptree, qb, nearest_start_hit, &sq);
        if (sq.best == U->np || sq.bd > U->tol) return 1;
        if (sq.best == i) break;
        cur = sq.best;
    }
    if (m == 0) return 1;
    meet_ends(U, m - 1, first);
    s3 = kerf_curve_from_beziers(m, U->sc.v, 1, U->alloc, &U->loops[U->nout], NULL);
    if (s3 != KERF_OK) return s3 == KERF_ERR_NOMEM ? -1 : 1;
    ++U->nout;
    return 0;
}

/* Room for the union's loops and segment copies; nonzero when out of
 * memory. */
static int union_room(unioner *U)
{
    size_t i, total = 0;
    for (i = 0; i < U->nl; ++i) total += kerf_curve_segment_count(U->region->loops[i]) + 2 * U->cuts[i].n;
    U->loops = (kerf_curve **)kerf__alloc(U->alloc, (U->nl + U->np + 1) * sizeof *U->loops);
    return !U->loops || segcopy_new(&U->sc, total, U->alloc) ? -1 : 0;
}

/* The loops of `region` checked closed, their boxes and scale, the winding
 * index: 0, 1 when a loop is open (closed input only), -1 when out of
 * memory. */
static int union_start(unioner *U)
{
    size_t i, nl = U->nl;
    double scale = 0.0, eps;
    for (i = 0; i < nl; ++i) {
        if (!kerf_curve_is_closed(U->region->loops[i])) return 1;
        loop_box(U->region->loops[i], U->boxes + 4 * i);
        scale = fmax(scale, box_diag(U->boxes + 4 * i));
    }
    /* (a loop within itol of a point passes through it: the crossings and
     * shared stretches were found to itol, and two shapes' shared edge may
     * be 1e-8 apart where their transforms rounded differently) */
    eps = fmax(1e-9 * scale, U->itol);
    return wind_index_build(&U->wx, U->region, eps, U->alloc) != 0 ? -1 : 0;
}

/* The pieces of the union cut, classified and chained into U->loops, the
 * region of them into *out: as input_union. */
static int union_build(unioner *U, kerf_region **out)
{
    size_t i, k;
    int fail, any = U->fs != NULL;
    if ((fail = union_start(U)) != 0) return fail > 0 ? 0 : -1;
    if (union_cuts(U)) return -1;
    merge_cuts(U);
    if (union_roles(U) || union_pieces(U)) return -1;
    for (k = 0; k < U->nl; ++k) any |= U->cuts[k].n > 0;
    if (!any) return 0;
    if (union_room(U) || union_whole_loops(U) || start_tree(U)) return -1;
    for (i = 0; i < U->np; ++i)
        if (!U->pc[i].used && (fail = union_chain(U, i)) != 0) return fail;
    if (U->nout > 0) {
        kerf_status s4 =
            kerf_region_from_curves(U->nout, (const kerf_curve *const *)U->loops, U->tol, U->alloc, out, NULL);
        if (s4 != KERF_OK) {
            *out = NULL;
            return s4 == KERF_ERR_NOMEM ? -1 : 1;
        }
    } else if (U->fs) {
        *out = region_new(U->alloc, 1); /* nothing filled: no loop */
        if (!*out) return -1;
    }
    return 0;
}

/* The union of the closed loops of `region` where they cross (*out NULL
 * when none cross or the pieces do not chain), or (fs not NULL) the
 * boundary of the set they fill by the rules of fs (*out NULL when the
 * pieces do not chain; a region of no loops when nothing is filled).
 * Returns nonzero when out of memory. */
static int input_union(const kerf_region *region, double tol, const fillset *fs, const kerf_allocator *alloc,
                       kerf_region **out)
{
    size_t nl = region->count, i, n1 = nl ? nl : 1;
    int fail = 0;
    unioner U;
    memset(&U, 0, sizeof U);
    U.region = region;
    U.fs = fs;
    U.alloc = alloc;
    U.tol = tol;
    U.itol = tol / KERF_TRIM_ISECT;
    U.nl = nl;
    *out = NULL;
    U.cuts = (cutlist *)kerf__alloc(alloc, n1 * sizeof *U.cuts);
    U.boxes = (double *)kerf__alloc(alloc, 5 * n1 * sizeof(double));
    U.area = U.boxes ? U.boxes + 4 * nl : NULL;
    U.role = (int *)kerf__alloc(alloc, n1 * sizeof(int));
    U.wind = (int *)kerf__alloc(alloc, 2 * n1 * sizeof(int));
    U.windr = U.wind ? U.wind + n1 : NULL;
    if (U.cuts) memset(U.cuts, 0, n1 * sizeof *U.cuts); /* (before any failure: the clean-up frees them) */
    if (!U.cuts || !U.boxes || !U.role || !U.wind) {
        fail = -1;
    } else {
        memset(U.wind, 0, 2 * n1 * sizeof(int)); /* (windings_at keeps them 0 but where it writes) */
        fail = union_build(&U, out);
    }
    if (fail) *out = NULL;
    if (U.loops)
        for (i = 0; i < U.nout; ++i) kerf_curve_free(U.loops[i]);
    kerf__free(alloc, U.loops);
    segcopy_free(&U.sc, alloc);
    if (U.cuts)
        for (i = 0; i < nl; ++i) kerf__free(alloc, U.cuts[i].t);
    kerf__free(alloc, U.cuts);
    kerf__free(alloc, U.boxes);
    kerf__free(alloc, U.role);
    kerf__free(alloc, U.wind);
    wind_index_free(&U.wx, alloc);
    kerf__boxtree_free(U.ltree);
    kerf__boxtree_free(U.ptree);
    kerf__free(alloc, U.lhits);
    kerf__free(alloc, U.pc);
    kerf__free(alloc, U.pairs);
    return fail < 0 ? -1 : 0;
}

static kerf_status region_offset(const kerf_region *region, double d, double tol, double rawf,
                                 const kerf_trim_options *options, const kerf_allocator *alloc,
                                 kerf_region **out, double *sharpest, kerf_report *report);

/* A segment of the input for loops_cross: its box, view, loop and place. */
typedef struct {
    double box[4];
    kerf_bezier s;
    size_t loop, k; /* its loop, its place there */
    double t0, t1;  /* its chain parameters */
    double turn;    /* the sum of its control polygon's exterior angles (Lasser) */
} xseg;

/* Whether loop `loop` of the region, passing through X at the end `end`
 * (0: start, 1: end) of its segment k, crosses segment T there (X inside
 * T): the two segments of the loop meeting at X, a little before and after
 * it, lie on opposite sides of T's tangent at X. */
static int vertex_crosses(const kerf_region *region, size_t loop, size_t k, int end, const kerf_bezier *T,
                          const double *X)
{
    const kerf_curve *c = region->loops[loop];
    size_t n = kerf_curve_segment_count(c);
    kerf_bezier s1, s2;
    double t, D[4], p1[2], p2[2], side1, side2;
    kerf_curve_segment(c, end ? k : (k + n - 1) % n, &s1, NULL, NULL, NULL);
    kerf_curve_segment(c, end ? (k + 1) % n : k, &s2, NULL, NULL, NULL);
    if (kerf_bezier_nearest(T, X, &t, NULL, NULL, NULL) != KERF_OK) return 0;
    kerf_bezier_deriv(T, 1, t, D, NULL);
    kerf__eval_point(&s1, 1.0 - 1e-3, p1);
    kerf__eval_point(&s2, 1e-3, p2);
    side1 = D[2] * (p1[1] - X[1]) - D[3] * (p1[0] - X[0]);
    side2 = D[2] * (p2[1] - X[1]) - D[3] * (p2[0] - X[0]);
    return side1 * side2 < 0;
}

/* Where curves that overlap along a stretch are cut, so that the stretch
 * becomes a piece of both: the parameters inside `on` (more than 1e-9 from
 * its ends) where an end point of `other` lies on it within tol, into u;
 * returns how many (0-2). */
static int ends_on(const kerf_bezier *on, const kerf_bezier *other, double tol, double *u)
{
    int e, n = 0;
    for (e = 0; e < 2; ++e) {
        double t = 0.0, dist = HUGE_VAL;
        if (kerf_bezier_nearest(on, other->points + (e ? 2 * other->degree : 0), &t, NULL, &dist, NULL) != KERF_OK)
            continue;
        if (dist <= tol && t > 1e-9 && t < 1.0 - 1e-9) u[n++] = t;
    }
    return n;
}

/* The directions in which loop `loop` leaves its vertex v (where its
 * segment v starts) backwards (back) and forwards (fwd): towards points a
 * little way along its two segments there, as vertex_crosses takes them. */
static void vertex_rays(const kerf_region *region, size_t loop, size_t v, const double *X, double *back, double *fwd)
{
    const kerf_curve *c = region->loops[loop];
    size_t n = kerf_curve_segment_count(c);
    kerf_bezier s1, s2;
    double p[2];
    kerf_curve_segment(c, (v + n - 1) % n, &s1, NULL, NULL, NULL);
    kerf_curve_segment(c, v % n, &s2, NULL, NULL, NULL);
    kerf__eval_point(&s1, 1.0 - 1e-3, p);
    back[0] = p[0] - X[0];
    back[1] = p[1] - X[1];
    kerf__eval_point(&s2, 1e-3, p);
    fwd[0] = p[0] - X[0];
    fwd[1] = p[1] - X[1];
}

/* The angle from direction r0 counter-clockwise to r, in [0, 2 pi). */
static double ccw_angle(const double *r0, const double *r)
{
    double a = atan2(r0[0] * r[1] - r0[1] * r[0], r0[0] * r[0] + r0[1] * r[1]);
    return a < 0 ? a + 2.0 * KERF_PI : a;
}

/* Whether loops la and lb, both passing through X at a vertex (va of la,
 * vb of lb), cross there: around X the two directions of lb lie on
 * different sides of la's two (the four alternate), so lb goes from one
 * side of la to the other.  A direction of lb along one of la's (within
 * KERF_TRIM_RAY_SAME rad: the loops share a stretch or touch tangentially
 * there) is read as a contact. */
#define KERF_TRIM_RAY_SAME 1e-7
static int corners_cross(const kerf_region *region, size_t la, size_t va, size_t lb, size_t vb, const double *X)
{
    double ab[2], af[2], bb[2], bf[2], wedge, t[2];
    int k, in[2];
    vertex_rays(region, la, va, X, ab, af);
    vertex_rays(region, lb, vb, X, bb, bf);
    wedge = ccw_angle(af, ab); /* la's side from its forward direction round to its backward one */
    t[0] = ccw_angle(af, bb);
    t[1] = ccw_angle(af, bf);
    for (k = 0; k < 2; ++k) {
        if (t[k] < KERF_TRIM_RAY_SAME || t[k] > 2.0 * KERF_PI - KERF_TRIM_RAY_SAME ||
            fabs(t[k] - wedge) < KERF_TRIM_RAY_SAME)
            return 0;
        in[k] = t[k] < wedge;
    }
    return in[0] != in[1];
}

static int xing_push(const kerf_allocator *alloc, xinglist *l, size_t la, double ta, size_t lb, double tb)
{
    void *p = l->v;
    int r = room_for_one(alloc, &p, l->n, &l->cap, sizeof *l->v, 16);
    l->v = (xing *)p;
    if (r) return -1;
    l->v[l->n].la = la;
    l->v[l->n].ta = ta;
    l->v[l->n].lb = lb;
    l->v[l->n].tb = tb;
    ++l->n;
    return 0;
}

/* A sort key: a segment's smallest x and its place (small, for qsort). */
typedef struct {
    double x;
    size_t i;
} xkey;

static int cmp_xkey(const void *x, const void *y)
{
    double a = ((const xkey *)x)->x, b = ((const xkey *)y)->x;
    return a < b ? -1 : (a > b ? 1 : 0);
}

/* Whether the closed loops of the region cross, themselves or each other
 * (a non-tangential intersection, to itol): one sweep over all
 * segments' boxes sorted by smallest x; segments of one loop meeting at an
 * end point meet there at a joint, not a crossing (kerf__intersect_pair's
 * joint test); a segment failing Lasser's test is intersected with itself.
 * A corner on another segment's inside is a crossing where the loop goes
 * through (vertex_crosses), a contact where it only touches; so is a corner
 * on a corner (corners_cross).
 * Two segments meeting at a joint whose control polygons and the angle
 * between them turn by less than pi in all cannot meet again (a loop of a
 * curve turns by more than pi, and a Bezier curve turns by no more than its
 * control polygon): the star field's joints cost no intersection.
 * Open chains are left out.  1: they cross (the first crossing found: loops
 * *la <= *lb and the point at, each may be NULL), 0: not, -1: out of memory.
 * With `all` (not NULL) the sweep goes on after the first crossing and
 * appends every crossing to it (a crossing through a vertex may come more
 * than once, at the vertex's exact parameter), and where segments of two
 * loops overlap along a stretch, a cut of each where the other ends on it
 * (an entry of one loop, la == lb). */
/* The first crossing loops_cross finds, into the caller's outputs (each
 * may be NULL): the loops in order and the point; the outputs are cleared
 * after, so later crossings leave them alone. */
static void first_crossing(size_t **la, size_t **lb, double **at, size_t a, size_t b, const double *p)
{
    if (*la) **la = a < b ? a : b;
    if (*lb) **lb = a < b ? b : a;
    if (*at) memcpy(*at, p, 2 * sizeof(double));
    *la = *lb = NULL;
    *at = NULL;
}

/* The search of loops_cross, its state. */
#define KERF_XING_CAP 64
typedef struct {
    const kerf_region *region;
    double itol, jt, scale;
    const kerf_allocator *alloc;
    xseg *xs; /* the closed loops' segments, by smallest x */
    size_t n;
    kerf__isect_work *iw;
    kerf__boxtree *tree;
    size_t *near;
    kerf_intersection x[KERF_XING_CAP];
    size_t *la, *lb; /* the first crossing's outputs (NULL once given) */
    double *at;
    xinglist *all;
    int found, fail;
} xsearch;

/* Whether the sweep goes on: no failure, and no crossing yet or all of
 * them wanted. */
static int go_on(const xsearch *X) { return !X->fail && (!X->found || X->all); }

/* The closed loops' segments into X->xs sorted by smallest x, each with its
 * box, place and control polygon's turn (HUGE_VAL: it fails Lasser's
 * test); X->scale their largest extent.  Nonzero when out of memory. */
static int xsegs_sorted(xsearch *X)
{
    const kerf_region *region = X->region;
    size_t i, k, n = 0;
    xseg *raw;
    xkey *keys;
    for (i = 0; i < region->count; ++i)
        if (kerf_curve_is_closed(region->loops[i])) n += kerf_curve_segment_count(region->loops[i]);
    X->xs = (xseg *)kerf__alloc(X->alloc, (n ? n : 1) * sizeof *X->xs);
    raw = (xseg *)kerf__alloc(X->alloc, (n ? n : 1) * sizeof *raw);
    keys = (xkey *)kerf__alloc(X->alloc, (n ? n : 1) * sizeof *keys);
    if (!X->xs || !raw || !keys) {
        kerf__free(X->alloc, raw);
        kerf__free(X->alloc, keys);
        return -1;
    }
    for (i = 0, n = 0; i < region->count; ++i)
        for (k = 0; kerf_curve_is_closed(region->loops[i]) && k < kerf_curve_segment_count(region->loops[i]); ++k, ++n) {
            xseg *e = &raw[n];
            kerf_curve_segment(region->loops[i], k, &e->s, &e->t0, &e->t1, NULL);
            kerf_bezier_bbox_hull(&e->s, e->box, e->box + 2, NULL);
            e->loop = i;
            e->k = k;
            X->scale = fmax(X->scale, fmax(e->box[2] - e->box[0], e->box[3] - e->box[1]));
            keys[n].x = e->box[0];
            keys[n].i = n;
        }
    qsort(keys, n, sizeof *keys, cmp_xkey);
    for (k = 0; k < n; ++k) X->xs[k] = raw[keys[k].i];
    kerf__free(X->alloc, raw);
    kerf__free(X->alloc, keys);
    for (k = 0; k < n; ++k) {
        int simple = 1;
        kerf_bezier_lasser(&X->xs[k].s, &X->xs[k].turn, &simple, NULL);
        if (!simple) X->xs[k].turn = HUGE_VAL;
    }
    X->n = n;
    return 0;
}

/* Pairs of segments whose boxes meet, from a box tree (a sweep over x
 * compared every pair sharing an x-range: a column of stars).  Nonzero
 * when out of memory. */
static int xseg_tree(xsearch *X)
{
    size_t k, n = X->n;
    double *boxes = (double *)kerf__alloc(X->alloc, (n ? n : 1) * 4 * sizeof(double));
    X->near = (size_t *)kerf__alloc(X->alloc, (n ? n : 1) * sizeof(size_t));
    if (boxes && X->near) {
        for (k = 0; k < n; ++k) memcpy(boxes + 4 * k, X->xs[k].box, 4 * sizeof(double));
        X->tree = kerf__boxtree_new(boxes, n, X->alloc);
    }
    kerf__free(X->alloc, boxes);
    return X->tree ? 0 : -1;
}

/* A crossing of loops la (at ta) and lb (at tb) found at p. */
static void xing_found(xsearch *X, size_t la, double ta, size_t lb, double tb, const double *p)
{
    X->found = 1;
    first_crossing(&X->la, &X->lb, &X->at, la, lb, p);
    if (X->all && xing_push(X->alloc, X->all, la, ta, lb, tb)) X->fail = 1;
}

/* The crossings of segment A (failing Lasser's test) with itself. */
static void self_crossings(xsearch *X, const xseg *A)
{
    kerf_curve *one = NULL;
    size_t cnt = 0, k;
    double u0 = 0, u1 = 1;
    kerf_bezier view;
    kerf_status s1;
    if (kerf_curve_from_beziers(1, &A->s, 0, X->alloc, &one, NULL) != KERF_OK) {
        X->fail = 1;
        return;
    }
    s1 = kerf_curve_self_intersect(one, X->itol, X->alloc, X->x, KERF_XING_CAP, &cnt, NULL);
    kerf_curve_segment(one, 0, &view, &u0, &u1, NULL);
    if (s1 == KERF_ERR_NOMEM) X->fail = 1;
    if (s1 == KERF_OK)
        for (k = 0; k < cnt && k < KERF_XING_CAP && go_on(X); ++k)
            if (!X->x[k].tangential)
                xing_found(X, A->loop, A->t0 + (X->x[k].s - u0) / (u1 - u0) * (A->t1 - A->t0), A->loop,
                           A->t0 + (X->x[k].t - u0) / (u1 - u0) * (A->t1 - A->t0), X->x[k].point);
    kerf_curve_free(one);
}

/* The joint flags of A and B, segments of one loop (consecutive segments
 * only: a loop may pass through a vertex twice) into *joint; nonzero when
 * they cannot meet but there: two segments meeting at a joint whose
 * control polygons and the angle between them turn by less than pi in all
 * (a loop of a curve turns by more than pi, and a Bezier curve turns by no
 * more than its control polygon; a leg of length 0 has no direction). */
static int joint_only(const xsearch *X, const xseg *A, const xseg *B, int *joint)
{
    const double *a0 = A->s.points, *a1 = A->s.points + 2 * A->s.degree, *b0 = B->s.points,
                 *b1 = B->s.points + 2 * B->s.degree;
    size_t nk = kerf_curve_segment_count(X->region->loops[A->loop]);
    if ((A->k + 1) % nk == B->k && hypot(a1[0] - b0[0], a1[1] - b0[1]) <= X->jt) *joint |= 1;
    if ((B->k + 1) % nk == A->k && hypot(a0[0] - b1[0], a0[1] - b1[1]) <= X->jt) *joint |= 2;
    if (*joint == 1 || *joint == 2) {
        /* the legs at the joint: of the one that ends there, of the one that starts */
        const kerf_bezier *E = *joint == 1 ? &A->s : &B->s, *S = *joint == 1 ? &B->s : &A->s;
        const double *e1 = E->points + 2 * E->degree, *e0 = e1 - 2, *s0 = S->points, *s1 = s0 + 2;
        double u[2] = { e1[0] - e0[0], e1[1] - e0[1] }, v[2] = { s1[0] - s0[0], s1[1] - s0[1] };
        double turn = fabs(atan2(u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1]));
        return (u[0] != 0 || u[1] != 0) && (v[0] != 0 || v[1] != 0) && A->turn + B->turn + turn < 0.99 * KERF_PI;
    }
    return 0;
}

/* Overlapping stretches of two loops: their offsets along it lie inside
 * the set they fill (shapes drawn abutting, a slot on the border), so the
 * region is offset as their union, as for a crossing; collecting, each is
 * cut at its ends and where the other ends on it, so that the shared
 * stretch is a piece of both (input_union). */
static void overlap_cuts(xsearch *X, const xseg *A, const xseg *B)
{
    int k2, e2;
    if (!X->found) {
        /* (one loop too: a mesh's edges chained into one walk run back
         * along themselves) */
        X->found = 1;
        first_crossing(&X->la, &X->lb, &X->at, A->loop, B->loop, A->s.points);
    }
    for (k2 = 0; k2 < 2 && X->all && !X->fail; ++k2) {
        const xseg *on = k2 ? B : A, *other = k2 ? A : B;
        double u[2];
        int nu = ends_on(&on->s, &other->s, X->jt, u);
        if (xing_push(X->alloc, X->all, on->loop, on->t0, on->loop, on->t0) ||
            xing_push(X->alloc, X->all, on->loop, on->t1, on->loop, on->t1))
            X->fail = 1;
        for (e2 = 0; e2 < nu && !X->fail; ++e2) {
            double t = on->t0 + u[e2] * (on->t1 - on->t0);
            if (xing_push(X->alloc, X->all, on->loop, t, on->loop, t)) X->fail = 1;
        }
    }
}

/* Which end of s (0, 1) p lies within jt of, or -1. */
static int end_at(const kerf_bezier *s, const double *p, double jt)
{
    const double *e0 = s->points, *e1 = s->points + 2 * s->degree;
    return hypot(p[0] - e0[0], p[1] - e0[1]) <= jt ? 0 : hypot(p[0] - e1[0], p[1] - e1[1]) <= jt ? 1 : -1;
}

/* Whether hit k of A and B is a crossing: inside both; a corner on the
 * other's inside where the loop goes through (vertex_crosses), not only
 * touches; corners on corners crossing (corners_cross), not a joint (the
 * same vertex of one loop). */
static int hit_crosses(const xsearch *X, const xseg *A, const xseg *B, const double *p, int ea, int eb)
{
    const kerf_region *region = X->region;
    if (ea < 0 && eb < 0) return 1;
    if (ea < 0 || eb < 0) {
        const xseg *v = ea >= 0 ? A : B, *o = ea >= 0 ? B : A;
        return vertex_crosses(region, v->loop, v->k, ea >= 0 ? ea : eb, &o->s, p);
    } else {
        size_t na = kerf_curve_segment_count(region->loops[A->loop]);
        size_t nb = kerf_curve_segment_count(region->loops[B->loop]);
        size_t va = (A->k + (size_t)ea) % na, vb = (B->k + (size_t)eb) % nb;
        return (A->loop != B->loop || va != vb) && corners_cross(region, A->loop, va, B->loop, vb, p);
    }
}

/* The crossings of segments A and B (boxes within itol). */
static void pair_crossings(xsearch *X, const xseg *A, const xseg *B)
{
    int joint = 0;
    size_t got, k;
    if (A->loop == B->loop && joint_only(X, A, B, &joint)) return;
    got = kerf__intersect_pair(&A->s, &B->s, X->itol, joint, X->scale, X->iw, X->x, KERF_XING_CAP);
    if (got == (size_t)-1) {
        overlap_cuts(X, A, B);
        return;
    }
    for (k = 0; k < got && k < KERF_XING_CAP && go_on(X); ++k) {
        const double *p = X->x[k].point;
        int ea = end_at(&A->s, p, X->jt), eb = end_at(&B->s, p, X->jt);
        if (X->x[k].tangential || !hit_crosses(X, A, B, p, ea, eb)) continue;
        /* (at a vertex its exact parameter) */
        xing_found(X, A->loop, ea < 0 ? A->t0 + X->x[k].s * (A->t1 - A->t0) : ea ? A->t1 : A->t0, B->loop,
                   eb < 0 ? B->t0 + X->x[k].t * (B->t1 - B->t0) : eb ? B->t1 : B->t0, p);
    }
}

static int loops_cross(const kerf_region *region, double itol, const kerf_allocator *alloc, size_t *la, size_t *lb,
                       double *at, xinglist *all)
{
    xsearch X;
    size_t a, c;
    memset(&X, 0, sizeof X);
    X.region = region;
    X.itol = itol;
    X.jt = KERF_TRIM_JOIN * itol;
    X.alloc = alloc;
    X.la = la;
    X.lb = lb;
    X.at = at;
    X.all = all;
    X.iw = kerf__isect_work_new(alloc);
    if (!X.iw || xsegs_sorted(&X)) {
        kerf__free(alloc, X.xs);
        kerf__isect_work_free(X.iw);
        return -1;
    }
    if (xseg_tree(&X)) X.fail = 1;
    for (a = 0; a < X.n && go_on(&X); ++a) {
        const xseg *A = &X.xs[a];
        double q[4];
        size_t nn;
        if (A->turn == HUGE_VAL) self_crossings(&X, A);
        /* (boxes apart by up to itol: segments within itol meet) */
        kerf__box_grown(A->box, itol, q);
        nn = kerf__boxtree_after(X.tree, q, a, X.near);
        for (c = 0; c < nn && go_on(&X); ++c) pair_crossings(&X, A, &X.xs[X.near[c]]);
    }
    kerf__free(alloc, X.xs);
    kerf__free(alloc, X.near);
    kerf__boxtree_free(X.tree);
    kerf__isect_work_free(X.iw);
    return X.fail ? -1 : X.found;
}

kerf_status kerf_region_from_fills(size_t count, const kerf_curve *const *curves, const kerf_fill *fills,
                                   double tol, const kerf_allocator *alloc, kerf_region **out, kerf_report *report)
{
    kerf_region *r = NULL, *u = NULL;
    signed char *sign = NULL;
    int *rule = NULL, *sum = NULL, fail;
    size_t i;
    kerf_status st;
    fillset fs;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(out, 6, "out", report));
    *out = NULL;
    if (count == 0) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "a region needs at least one curve");
    KERF_TRY(kerf__check_ptr(curves, 2, "curves", report));
    KERF_TRY(kerf__check_ptr(fills, 3, "fills", report));
    for (i = 0; i < count; ++i) {
        if (curves[i] && !kerf_curve_is_closed(curves[i]))
            return kerf__fail(report, KERF_ERR_INVALID, 2, (long long)i, "curve %zu is open: a fill needs closed curves",
                              i);
        if (fills[i].path >= count)
            return kerf__fail(report, KERF_ERR_INVALID, 3, (long long)i, "fill %zu: path %u is not below the count %zu",
                              i, (unsigned)fills[i].path, count);
        if (fills[i].rule != KERF_FILL_NONZERO && fills[i].rule != KERF_FILL_EVENODD)
            return kerf__fail(report, KERF_ERR_INVALID, 3, (long long)i, "fill %zu: unknown rule %d", i,
                              (int)fills[i].rule);
    }
    /* the loops, nested and oriented (and checked) as any region's */
    st = kerf_region_from_curves(count, curves, tol, alloc, &r, report);
    if (st != KERF_OK) return st;
    sign = (signed char *)kerf__alloc(alloc, count);
    rule = (int *)kerf__alloc(alloc, count * sizeof *rule);
    sum = (int *)kerf__alloc(alloc, count * sizeof *sum);
    if (!sign || !rule || !sum) {
        st = kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
        goto done;
    }
    for (i = 0; i < count; ++i) rule[i] = -1;
    for (i = 0; i < count; ++i) {
        int *pr = &rule[fills[i].path];
        if (*pr >= 0 && *pr != fills[i].rule) {
            st = kerf__fail(report, KERF_ERR_INVALID, 3, (long long)i, "fill %zu: path %u has two rules", i,
                            (unsigned)fills[i].path);
            goto done;
        }
        *pr = fills[i].rule;
        /* as drawn against as kept */
        sign[i] = (kerf__curve_area(curves[i]) < 0) == (kerf__curve_area(r->loops[i]) < 0) ? 1 : -1;
    }
    fs.fills = fills;
    fs.sign = sign;
    fs.rule = rule;
    fs.sum = sum;
    fail = input_union(r, tol, &fs, alloc, &u);
    if (fail) {
        st = kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    } else if (!u) {
        st = kerf__fail(report, KERF_ERR_DEGENERATE, 1, -1,
                        "the boundary of the filled set could not be formed: its pieces do not chain at tol %g", tol);
    } else {
        *out = u;
        st = kerf__done(report, KERF_OK);
    }
done:
    kerf_region_free(r);
    kerf__free(alloc, sign);
    kerf__free(alloc, rule);
    kerf__free(alloc, sum);
    return st;
}

/* The trimmed offset (region_offset), and once more with finer raw offsets
 * where it cut a sharp corner. */
static kerf_status offset_passes(const kerf_region *region, double d, double tol, const kerf_trim_options *options,
                                 const kerf_allocator *alloc, kerf_region **out, kerf_report *report)
{
    double phi = 0.5 * KERF_PI;
    kerf_status st = region_offset(region, d, tol, KERF_TRIM_RAW, options, alloc, out, &phi, report);
    if (st >= 0 && *out) {
        /* a corner cut where raw pieces cross at phi is off by up to
         * KERF_TRIM_RAW tol / sin(phi / 2): where that exceeds tol, once
         * more with the raw offsets tight enough for the sharpest cut */
        double s = sin(0.5 * phi), phi2 = 0.5 * KERF_PI;
        if (KERF_TRIM_RAW > s) {
            kerf_region *again = NULL;
            kerf_report r2 = KERF_REPORT_INIT;
            double rawf = KERF_TRIM_RAW_SHARP * s;
            kerf_status st2;
            if (rawf < KERF_TRIM_RAW_MIN) rawf = KERF_TRIM_RAW_MIN;
            st2 = region_offset(region, d, tol, rawf, options, alloc, &again, &phi2, &r2);
            if (st2 >= 0 && again) {
                kerf_region_free(*out);
                *out = again;
                st = st2;
                if (report) {
                    r2.version = report->version;
                    *report = r2;
                }
            }
            /* (a failed second pass keeps the first result: the same up to its corners) */
        }
    }
    return st;
}

/* The region with its loops' degenerate ends replaced (regular.c) and their
 * zero-width spikes folded away (spikes.c), moving no point by more than h,
 * and without the loops that fold away whole (they bound nothing; origin
 * maps the loops kept to their input indices) into *out, or NULL when every
 * loop is regular already.  Returns 0, or -1 when out of memory. */
static int regular_region(const kerf_region *region, double h, const kerf_allocator *alloc, kerf_region **out)
{
    size_t i, j, kept = 0;
    kerf_region *r = NULL;
    *out = NULL;
    for (i = 0; i < region->count; ++i) {
        kerf_curve *c = NULL, *u = NULL;
        int flat = 0;
        if (kerf__curve_regular(region->loops[i], h, alloc, &c) != KERF_OK) goto nomem;
        if (kerf__loop_unspiked(c ? c : region->loops[i], h, alloc, &u, &flat) != KERF_OK) {
            kerf_curve_free(c);
            goto nomem;
        }
        if (u || flat) {
            kerf_curve_free(c);
            c = u;
        }
        if (!c && !flat) continue;
        if (!r) {
            r = region_new(alloc, region->count);
            if (r) r->origin = (size_t *)kerf__alloc(alloc, region->count * sizeof(size_t));
            if (!r || !r->origin) {
                kerf_curve_free(c);
                goto nomem;
            }
            r->crossing = region->crossing;
            r->count = region->count;
            for (j = 0; j < region->count; ++j) {
                r->loops[j] = NULL;
                r->origin[j] = j;
            }
        }
        r->loops[i] = c;
        if (flat) r->origin[i] = (size_t)-1;
    }
    if (!r) return 0;
    for (i = 0; i < region->count; ++i) {
        if (r->origin[i] == (size_t)-1) continue;
        if (!r->loops[i] && copy_curve(region->loops[i], 0, alloc, &r->loops[i]) != KERF_OK) goto nomem;
        r->loops[kept] = r->loops[i];
        if (kept != i) r->loops[i] = NULL;
        r->origin[kept++] = region->origin ? region->origin[i] : i;
    }
    r->count = kept;
    *out = r;
    return 0;
nomem:
    kerf_region_free(r);
    return -1;
}

static kerf_status region_offset_regular(const kerf_region *region, double d, double tol,
                                         const kerf_trim_options *options, const kerf_allocator *alloc,
                                         kerf_region **out, kerf_report *report);

/* The largest coordinate magnitude of a region's control points. */
static double region_coord_max(const kerf_region *region)
{
    size_t i;
    double m = 0.0;
    for (i = 0; i < region->count; ++i) m = fmax(m, kerf__curve_coord_max(region->loops[i]));
    return m;
}

kerf_status kerf_region_offset(const kerf_region *region, double d, double tol, const kerf_trim_options *options,
                               const kerf_allocator *alloc, kerf_region **out, kerf_report *report)
{
    kerf_region *reg = NULL;
    kerf_status st;
    if (region && out && tol > 0 && kerf__finite(tol) && kerf__finite(d)) {
        /* a tolerance the coordinates' rounding cannot meet, or one as
         * large as the distance, gives no offset worth the name (a circle
         * of radius 1e8 at tol 1e-7 vanished; --tol 0.5 at d = 0.1 was
         * taken) */
        double m = region_coord_max(region) + fabs(d);
        if (tol < KERF_TOL_REL_MIN * m) {
            KERF_BEGIN(report);
            *out = NULL;
            return kerf__fail(report, KERF_ERR_RANGE, 3, -1,
                              "tol %g is below what double precision resolves at coordinates of %g: at least %g",
                              tol, m, KERF_TOL_REL_MIN * m);
        }
        if (d != 0.0 && tol >= fabs(d)) {
            KERF_BEGIN(report);
            *out = NULL;
            return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "tol %g is not smaller than |d| = %g", tol, fabs(d));
        }
    }
    if (region && out && tol > 0 && kerf__finite(tol)) {
        /* degenerate ends (coincident control points, zero-length segments)
         * replaced within KERF_REG_MOVE tol first */
        if (regular_region(region, KERF_REG_MOVE * tol, alloc, &reg) != 0) {
            KERF_BEGIN(report);
            *out = NULL;
            return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
        }
    }
    st = region_offset_regular(reg ? reg : region, d, tol, options, alloc, out, report);
    kerf_region_free(reg);
    return st;
}

/* input_union of the region's closed loops, its open chains added to the
 * union as they are (a line drawn along a frame's edge: with it the union
 * was not read at all, and the walls two holes share stayed).  *out NULL
 * when the union does not chain; returns nonzero when out of memory. */
static int union_with_open(const kerf_region *region, double tol, const kerf_allocator *alloc, kerf_region **out)
{
    size_t i, nc = 0, no = 0;
    kerf_region view = *region, *u = NULL;
    const kerf_curve **all = NULL;
    int fail = 0;
    *out = NULL;
    for (i = 0; i < region->count; ++i) kerf_curve_is_closed(region->loops[i]) ? ++nc : ++no;
    if (no == 0) return input_union(region, tol, NULL, alloc, out);
    view.loops = (kerf_curve **)kerf__alloc(alloc, (nc ? nc : 1) * sizeof *view.loops);
    if (!view.loops) return -1;
    view.count = 0;
    view.origin = NULL;
    for (i = 0; i < region->count; ++i)
        if (kerf_curve_is_closed(region->loops[i])) view.loops[view.count++] = region->loops[i];
    if (input_union(&view, tol, NULL, alloc, &u) != 0) fail = -1;
    kerf__free(alloc, view.loops);
    if (fail || !u) return fail;
    all = (const kerf_curve **)kerf__alloc(alloc, (u->count + no) * sizeof *all);
    if (!all) {
        kerf_region_free(u);
        return -1;
    }
    for (i = 0; i < u->count; ++i) all[i] = u->loops[i];
    for (i = 0, nc = u->count; i < region->count; ++i)
        if (!kerf_curve_is_closed(region->loops[i])) all[nc++] = region->loops[i];
    {
        kerf_status st = kerf_region_from_curves(nc, all, tol, alloc, out, NULL);
        if (st != KERF_OK) *out = NULL;
        fail = st == KERF_ERR_NOMEM ? -1 : 0;
    }
    kerf__free(alloc, (void *)all);
    kerf_region_free(u);
    return fail;
}

static kerf_status region_offset_regular(const kerf_region *region, double d, double tol,
                                         const kerf_trim_options *options, const kerf_allocator *alloc,
                                         kerf_region **out, kerf_report *report)
{
    int crossing = region ? region->crossing : 0;
    if (region && out && !crossing && d != 0.0 && kerf__finite(d) && tol > 0 && kerf__finite(tol)) {
        /* loops apart by less than the intersections' tolerance, not the
         * closing one, overlap too (two squares of one grid sharing an
         * edge, 1e-8 apart where their transforms rounded differently):
         * their offsets along it lie inside the set they fill */
        crossing = loops_cross(region, tol / KERF_TRIM_ISECT, alloc, NULL, NULL, NULL, NULL);
        if (crossing < 0) {
            KERF_BEGIN(report);
            *out = NULL;
            return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
        }
    }
    if (region && out && crossing && d != 0.0 && kerf__finite(d) && tol > 0 && kerf__finite(tol)) {
        /* closed loops that cross: their union is offset (input_union; if
         * its pieces do not chain, the loops as they are) */
        kerf_region *u = NULL;
        kerf_status st;
        *out = NULL;
        if (union_with_open(region, tol, alloc, &u) != 0) {
            KERF_BEGIN(report);
            return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
        }
        if (u) {
            st = offset_passes(u, d, tol, options, alloc, out, report);
            kerf_region_free(u);
            return st;
        }
    }
    return offset_passes(region, d, tol, options, alloc, out, report);
}

/* The point of b at u moved by h along its right-hand normal into q. */
static void side_point(const kerf_bezier *b, double u, double h, double *q)
{
    double tg[2];
    kerf__eval_point(b, u, q);
    unit_tangent(b, u, tg);
    q[0] += h * tg[1];
    q[1] -= h * tg[0];
}

/* Turn piece p round (its cut flags with it). */
static void reverse_piece(tpiece *p)
{
    size_t k, n = p->degree;
    int c;
    for (k = 0; k < (n + 1) / 2; ++k) {
        double x = p->pts[2 * k], y = p->pts[2 * k + 1], w = p->w[k];
        p->pts[2 * k] = p->pts[2 * (n - k)];
        p->pts[2 * k + 1] = p->pts[2 * (n - k) + 1];
        p->w[k] = p->w[n - k];
        p->pts[2 * (n - k)] = x;
        p->pts[2 * (n - k) + 1] = y;
        p->w[n - k] = w;
    }
    c = p->cut_start;
    p->cut_start = p->cut_end;
    p->cut_end = c;
}

/* How many ends of kept pieces other than skip lie within eps of x. */
static int ends_near(const plist *kept, size_t skip, const double *x, double eps)
{
    size_t j;
    int a, count = 0;
    for (j = 0; j < kept->count; ++j)
        for (a = 0; a < 2 && j != skip; ++a) {
            double y[2];
            pend(&kept->p[j], a, y);
            if (hypot(x[0] - y[0], x[1] - y[1]) <= eps) ++count;
        }
    return count;
}

/* Next to a cusp of the raw offset the swallowtail is thinner than the
 * classification's margin, and a sliver of it can be kept: a kept offset
 * piece with one end where a kept evolute piece ends (the evolute ends at
 * the cusp, and the boundary runs on along it) and its other end at no kept
 * piece (the sliver's continuation was dropped) is removed from kept when
 * its extent is below jtol, or below KERF_TRIM_SLIVER_MAX jtol when another
 * kept piece goes on from the cusp too (the evolute is tangent to the
 * backward branch there, and a spurious crossing of the two can cut a
 * longer sliver); the chaining would otherwise take it at the cusp and
 * bridge from its other end to the evolute, moving that end, or leave an
 * open chain. */
#define KERF_TRIM_SLIVER_MAX 100.0
static void drop_cusp_slivers(plist *kept, double jtol)
{
    size_t i, j, n = kept->count, w = 0;
    double eps = 1e-3 * jtol;
    unsigned char *drop;
    int any = 0;
    for (i = 0; i < n && !any; ++i) any = kept->p[i].kind == PIECE_EVOLUTE;
    if (!any) return;
    drop = (unsigned char *)kerf__alloc(kept->alloc, n);
    if (!drop) return; /* (a cleanup: without memory the slivers stay) */
    for (i = 0; i < n; ++i) {
        const tpiece *p = &kept->p[i];
        int a;
        drop[i] = 0;
        if (p->kind != PIECE_OFFSET || !(box_diag(p->box) < KERF_TRIM_SLIVER_MAX * jtol)) continue;
        for (a = 0; a < 2 && !drop[i]; ++a) {
            double x[2], o[2];
            int at_evolute = 0;
            pend(p, a, x);
            for (j = 0; j < n && !at_evolute; ++j) {
                int b;
                if (kept->p[j].kind != PIECE_EVOLUTE) continue;
                for (b = 0; b < 2 && !at_evolute; ++b) {
                    double y[2];
                    pend(&kept->p[j], b, y);
                    at_evolute = hypot(x[0] - y[0], x[1] - y[1]) <= eps;
                }
            }
            pend(p, 1 - a, o);
            /* a dead end; a longer one only where the boundary has another
             * way on from the cusp than the evolute (a spurious crossing of
             * the evolute and the backward branch, tangent at the cusp, can
             * leave a sliver of many tol there) */
            drop[i] = at_evolute && ends_near(kept, i, o, eps) == 0 &&
                      (box_diag(p->box) < jtol || ends_near(kept, i, x, eps) >= 2);
        }
    }
    for (i = 0; i < n; ++i)
        if (!drop[i]) kept->p[w++] = kept->p[i];
    kept->count = w;
    kerf__free(kept->alloc, drop);
}

/* Whether raw piece i is classified by its middle alone (region_offset): an
 * offset piece (no join shapes about), uncut (ncuts), not crowded, whose
 * neighbours in the raw list continue it at both ends (within jt) with the
 * tangent turning by less than a right angle. */
static int lone_piece(const plist *raw, size_t i, size_t ncuts, size_t nshapes, double jt)
{
    const tpiece *p = &raw->p[i];
    int e;
    if (p->kind != PIECE_OFFSET || p->cutter || p->crowded || ncuts > 0 || nshapes > 0) return 0;
    if (i == 0 || i + 1 >= raw->count) return 0;
    for (e = 0; e < 2; ++e) {
        const tpiece *a = e ? p : &raw->p[i - 1], *b = e ? &raw->p[i + 1] : p;
        const double *x = a->pts + 2 * a->degree, *y = b->pts;
        /* the end tangents along the end legs (the weights are positive) */
        double ta[2], tb[2];
        if (b->cutter || b->kind != PIECE_OFFSET || a->kind != PIECE_OFFSET) return 0;
        if (hypot(x[0] - y[0], x[1] - y[1]) > jt) return 0;
        ta[0] = x[0] - x[-2];
        ta[1] = x[1] - x[-1];
        tb[0] = y[2] - y[0];
        tb[1] = y[3] - y[1];
        if (!(ta[0] * tb[0] + ta[1] * tb[1] > 0)) return 0; /* (a degenerate leg: 0, not lone) */
    }
    return 1;
}

/* Whether q lies inside the region of the closed loops (an odd number of
 * them wind about it): with outlined open chains (d > 0) the offset is the
 * union of the region's and the outlines', and an outline's pieces inside
 * the region are inside that set. */
static int has_open_chain(const kerf_region *region)
{
    size_t i;
    for (i = 0; i < region->count; ++i)
        if (!kerf_curve_is_closed(region->loops[i])) return 1;
    return 0;
}

/* The closed loops of a region for the parity of the loops winding about a
 * point (in_closed_region), each flattened once as kerf__winding() samples
 * it (KERF_NEST_SAMPLES points a segment; a line its end point only, which
 * crosses a ray as its samples do), in a kerf__rings: the test costs no
 * evaluations, and only the edges near the point's ray. */
typedef struct {
    kerf__rings *rings;
    size_t *first; /* per polygon: its points pts[first[k] .. first[k + 1]) */
    double *pts;
} closed_index;

static int closed_index_build(closed_index *x, const kerf_region *region, const kerf_allocator *alloc)
{
    size_t i, k, n = 0, total = 0, m = 0;
    memset(x, 0, sizeof *x);
    for (i = 0; i < region->count; ++i)
        if (kerf_curve_is_closed(region->loops[i]))
            for (k = 0; k < kerf_curve_segment_count(region->loops[i]); ++k) {
                kerf_bezier s;
                kerf_curve_segment(region->loops[i], k, &s, NULL, NULL, NULL);
                total += s.degree == 1 && !s.weights ? 1 : KERF_NEST_SAMPLES;
            }
    x->first = (size_t *)kerf__alloc(alloc, (region->count + 1) * sizeof(size_t));
    x->pts = (double *)kerf__alloc(alloc, (total ? total : 1) * 2 * sizeof(double));
    if (!x->first || !x->pts) return -1;
    for (i = 0; i < region->count; ++i) {
        const kerf_curve *c = region->loops[i];
        size_t ns = kerf_curve_segment_count(c);
        kerf_bezier s0;
        if (!kerf_curve_is_closed(c)) continue;
        x->first[n] = m;
        for (k = 0; k < ns; ++k) {
            kerf_bezier s;
            int j, count;
            kerf_curve_segment(c, k, &s, NULL, NULL, NULL);
            count = s.degree == 1 && !s.weights ? 1 : KERF_NEST_SAMPLES;
            for (j = 1; j <= count; ++j) kerf__eval_point(&s, (double)j / count, x->pts + 2 * m++);
        }
        /* (the last point closes the loop exactly, as kerf__winding() does) */
        kerf_curve_segment(c, 0, &s0, NULL, NULL, NULL);
        kerf__eval_point(&s0, 0.0, x->pts + 2 * (m - 1));
        ++n;
    }
    x->first[n] = m;
    x->rings = kerf__rings_new(x->pts, x->first, n, alloc);
    return x->rings ? 0 : -1;
}

static void closed_index_free(closed_index *x, const kerf_allocator *alloc)
{
    kerf__rings_free(x->rings);
    kerf__free(alloc, x->first);
    kerf__free(alloc, x->pts);
}

/* Whether an odd number of the region's closed loops wind about q. */
static int in_closed_region(closed_index *x, const double *q) { return kerf__rings_parity(x->rings, q); }

/* Drop the closed loops of r that lie on the wrong side of the input:
 * every point of the offset's boundary lies outside the closed loops'
 * region for d > 0 and inside it for d < 0, |d| away from its boundary (so
 * one point decides, with a margin of |d|, not tol).  What survives the
 * distance test on the wrong side: a swallowtail's remnant small enough
 * that all of it is within tol of |d|, and the raw offset of a loop smaller
 * than tol turned inside out (a halftone dot of radius r < 0.3 tol shrunk
 * by |d|: a circle of radius |d| - r, at |d| - 2 r from the dot).  Small
 * holes and islands of the offset stay.  (For d < 0 with outlined open
 * chains the outlines lie outside the region: not called then.) */
static void drop_wrong_side(kerf_region *r, closed_index *region, double d)
{
    size_t i = 0;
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
        if (in_closed_region(region, q) == (d < 0.0)) {
            ++i;
            continue;
        }
        kerf_curve_free(r->loops[i]);
        memmove(r->loops + i, r->loops + i + 1, (r->count - i - 1) * sizeof *r->loops);
        --r->count;
    }
}

/* One trimmed offset (region_offset), handed from stage to stage: the raw
 * pieces (step 2), their cuts (step 3), the kept sub-pieces (step 4) and
 * the indexes the classification asks. */
typedef struct {
    const kerf_region *region;
    double d, tol, rawf;
    double itol;  /* tol / KERF_TRIM_ISECT: the intersections' tolerance */
    double scale; /* the raw pieces' extent, for the intersection solver */
    kerf_trim_options o;
    const kerf_allocator *alloc;
    kerf_report *report;
    double *sharpest; /* the sharpest corner trimming cut (offset_passes) */
    int missed;       /* a raw offset missed its tolerance */
    int sided;        /* pieces are tested for the side of the input they lie on */
    plist raw, kept;
    jlist shapes;
    ulist *cuts, *fcuts; /* all cuts of each raw piece; those by cutters */
    kerf_intersection *isect;
    kerf__isect_work *iwork;
    input_index index;
    closed_index closed;
} trim_job;

/* The arguments of region_offset checked, the options (any version) into
 * *o. */
static kerf_status trim_args(const kerf_region *region, double d, double tol, const kerf_trim_options *options,
                             kerf_trim_options *o, kerf_report *report)
{
    KERF_TRY(kerf__check_ptr(region, 1, "region", report));
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    if (!(tol > 0) || !kerf__finite(tol)) return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "tol must be positive");
    KERF_TRY(kerf__check_length(tol, 3, "tol", report));
    if (options) {
        if (options->version != 1u && options->version != KERF_TRIM_OPTIONS_VERSION)
            return kerf__fail(report, KERF_ERR_VERSION, 4, -1, "trim options version %u is unknown", options->version);
        if (options->join < KERF_JOIN_ROUND || options->join > KERF_JOIN_BEVEL || !(options->miter_limit >= 1.0) ||
            options->cap < KERF_CAP_BUTT || options->cap > KERF_CAP_SQUARE ||
            options->method < 0 || options->method >= KERF_OFFSET_METHOD_COUNT || options->method == KERF_OFFSET_EXACT)
            return kerf__fail(report, KERF_ERR_INVALID, 4, -1, "invalid trim options (join, miter_limit >= 1, method)");
        /* version 1 callers' struct ends before fillet: copy only what they have */
        memcpy(o, options, options->version == 1u ? offsetof(kerf_trim_options, fillet) : sizeof *o);
        o->version = KERF_TRIM_OPTIONS_VERSION;
        if (!(o->fillet >= 0.0) || !kerf__finite(o->fillet))
            return kerf__fail(report, KERF_ERR_INVALID, 4, -1, "fillet radius %g must be >= 0 and finite", o->fillet);
    }
    return KERF_OK;
}

/* The offset at d = 0: the loops copied into r. */
static kerf_status offset_zero(const kerf_region *region, const kerf_allocator *alloc, kerf_region *r,
                               kerf_report *report)
{
    size_t i;
    r->loops = (kerf_curve **)kerf__alloc(alloc, region->count * sizeof(kerf_curve *));
    if (!r->loops) return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    for (i = 0; i < region->count; ++i) {
        if (copy_curve(region->loops[i], 0, alloc, &r->loops[i]) != KERF_OK) {
            r->count = i;
            return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
        }
        r->count = i + 1;
    }
    return kerf__done(report, KERF_OK);
}

/* Whether the pieces are tested for their side: every point of a region's
 * offset lies on the side of d, |d| from the input, tested where that
 * margin exceeds the tolerance, for closed input and for outlines grown
 * with it. */
static int trim_sided(const kerf_region *region, const kerf_trim_options *o, double d, double tol)
{
    int has_open = 0, has_closed = 0;
    size_t i;
    for (i = 0; i < region->count; ++i) {
        if (kerf_curve_is_closed(region->loops[i]))
            has_closed = 1;
        else
            has_open = 1;
    }
    return (!has_open || (o->outline && d > 0.0)) && has_closed && fabs(d) > KERF_TRIM_SIDE * tol;
}

static void job_free(trim_job *J)
{
    size_t i;
    const kerf_allocator *alloc = J->alloc;
    if (J->cuts)
        for (i = 0; i < J->raw.count; ++i) kerf__free(alloc, J->cuts[i].u);
    kerf__free(alloc, J->cuts);
    if (J->fcuts)
        for (i = 0; i < J->raw.count; ++i) kerf__free(alloc, J->fcuts[i].u);
    kerf__free(alloc, J->fcuts);
    kerf__free(alloc, J->isect);
    kerf__isect_work_free(J->iwork);
    plist_free(&J->raw);
    plist_free(&J->kept);
    kerf__free(alloc, J->shapes.s);
    kerf__boxtree_free(J->shapes.tree);
    kerf__free(alloc, J->index.s);
    kerf__boxtree_free(J->index.tree);
    closed_index_free(&J->closed, alloc);
}

static kerf_status loop_failed(trim_job *J, size_t i, kerf_status st)
{
    size_t name = loop_name(J->region, i);
    return kerf__fail(J->report, st, 1, (long long)name, "offsetting loop %zu failed: %s", name, kerf_status_str(st));
}

/* The cap at the chain end E with unit tangent T out of the chain, from
 * the side d's |d| points P to the other side's Q. */
static int outline_cap(trim_job *J, const double *E, const double *T, const kerf_bezier *s, unsigned end)
{
    double R = fabs(J->d), P[2], Q[2];
    P[0] = E[0] + R * T[1];
    P[1] = E[1] - R * T[0];
    Q[0] = E[0] - R * T[1];
    Q[1] = E[1] + R * T[0];
    return add_cap(&J->raw, &J->shapes, E, P, Q, T, R, J->o.cap, s, end);
}

/* Step 5, the outline of open chain i: one side, the end cap, the other
 * side (the reversed chain offset to its right), the start cap. */
static kerf_status raw_outline(trim_job *J, size_t i)
{
    const kerf_curve *loop = J->region->loops[i];
    kerf_curve *rev = NULL;
    double R = fabs(J->d), E0[2], E1[2], T0[2], T1[2];
    kerf_bezier s0, s1;
    kerf_status st = raw_loop(loop, loop, 0, R, J->tol, J->rawf, &J->o, J->alloc, &J->raw, &J->shapes, &J->missed);
    if (st >= 0) st = copy_curve(loop, 1, J->alloc, &rev);
    if (st < 0) {
        kerf_curve_free(rev);
        return loop_failed(J, i, st);
    }
    kerf_curve_segment(loop, 0, &s0, NULL, NULL, NULL);
    kerf_curve_segment(loop, kerf_curve_segment_count(loop) - 1, &s1, NULL, NULL, NULL);
    kerf__eval_point(&s0, 0.0, E0);
    kerf__eval_point(&s1, 1.0, E1);
    unit_tangent(&s0, 0.0, T0);
    unit_tangent(&s1, 1.0, T1);
    T0[0] = -T0[0];
    T0[1] = -T0[1];
    /* end cap: from this side's last point to the other side's first */
    if (outline_cap(J, E1, T1, &s1, 2u)) {
        kerf_curve_free(rev);
        return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    }
    st = raw_loop(rev, loop, 1, R, J->tol, J->rawf, &J->o, J->alloc, &J->raw, &J->shapes, &J->missed);
    kerf_curve_free(rev);
    if (st < 0) return loop_failed(J, i, st);
    /* start cap: T0 points out of the chain at its start */
    if (outline_cap(J, E0, T0, &s0, 1u)) return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    return KERF_OK;
}

/* An open chain offset on one side (no caps): the boundary of the points
 * within |d| of the chain is its offset on both sides and the circles of
 * radius |d| about its ends, and a raw piece is nearer than |d| to the
 * chain exactly past where it crosses one of them.  Crossings with this
 * side's raw offset are found anyway; the other side's (round joins: the
 * exact boundary) and the end circles are added as cutters, which cut the
 * raw pieces like any crossing but are not part of the result (a chain
 * touching itself, a raw piece running into the end circle). */
static kerf_status raw_cutters(trim_job *J)
{
    size_t i, first = J->raw.count;
    kerf_trim_options co = J->o;
    int cmissed = 0;
    double R = fabs(J->d);
    co.join = KERF_JOIN_ROUND;
    for (i = 0; i < J->region->count && !J->o.outline; ++i) {
        const kerf_curve *loop = J->region->loops[i];
        kerf_status st;
        int e;
        if (kerf_curve_is_closed(loop)) continue;
        st = raw_loop(loop, loop, 0, -J->d, J->tol, J->rawf, &co, J->alloc, &J->raw, NULL, &cmissed);
        if (st < 0) return loop_failed(J, i, st);
        for (e = 0; e < 2; ++e) {
            double E[2], P[2], M[2];
            chain_end(loop, e, E);
            P[0] = E[0] + R;
            M[0] = E[0] - R;
            P[1] = M[1] = E[1];
            if (push_arc(&J->raw, E, R, 0.0, KERF_PI, P, M) || push_arc(&J->raw, E, R, KERF_PI, KERF_PI, M, P))
                return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
        }
    }
    for (i = first; i < J->raw.count; ++i) J->raw.p[i].cutter = 1;
    return KERF_OK;
}

/* Step 2: the raw offset of every loop (outlines of open chains with their
 * caps), then the cutters. */
static kerf_status raw_offsets(trim_job *J)
{
    size_t i;
    for (i = 0; i < J->region->count; ++i) {
        const kerf_curve *loop = J->region->loops[i];
        kerf_status st;
        if (J->o.outline && !kerf_curve_is_closed(loop)) {
            KERF_TRY(raw_outline(J, i));
            continue;
        }
        st = raw_loop(loop, loop, 0, J->d, J->tol, J->rawf, &J->o, J->alloc, &J->raw, &J->shapes, &J->missed);
        if (st < 0) return loop_failed(J, i, st);
    }
    return raw_cutters(J);
}

/* Room for step 3: the scale of the raw pieces, their cut lists, the
 * intersection buffers. */
static kerf_status cuts_new(trim_job *J)
{
    size_t i, n = J->raw.count ? J->raw.count : 1;
    double sbox[4] = { 0, 0, 0, 0 };
    const plist *raw = &J->raw;
    for (i = 0; i < raw->count; ++i) {
        J->scale = fmax(J->scale, fmax(raw->p[i].box[2] - raw->p[i].box[0], raw->p[i].box[3] - raw->p[i].box[1]));
        if (i == 0 || raw->p[i].box[0] < sbox[0]) sbox[0] = raw->p[i].box[0];
        if (i == 0 || raw->p[i].box[1] < sbox[1]) sbox[1] = raw->p[i].box[1];
        if (i == 0 || raw->p[i].box[2] > sbox[2]) sbox[2] = raw->p[i].box[2];
        if (i == 0 || raw->p[i].box[3] > sbox[3]) sbox[3] = raw->p[i].box[3];
    }
    J->scale = fmax(J->scale, fmax(sbox[2] - sbox[0], sbox[3] - sbox[1]));
    J->cuts = (ulist *)kerf__alloc(J->alloc, n * sizeof(ulist));
    J->fcuts = (ulist *)kerf__alloc(J->alloc, n * sizeof(ulist));
    J->isect = (kerf_intersection *)kerf__alloc(J->alloc, 256 * sizeof(kerf_intersection));
    J->iwork = kerf__isect_work_new(J->alloc);
    /* (zeroed before any failure: the clean-up frees their lists) */
    if (J->cuts) memset(J->cuts, 0, n * sizeof(ulist));
    if (J->fcuts) memset(J->fcuts, 0, n * sizeof(ulist));
    if (!J->cuts || !J->fcuts || !J->isect || !J->iwork)
        return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    return KERF_OK;
}

/* Step 3, within a piece that may loop: its self-intersections. */
static kerf_status cut_self(trim_job *J)
{
    size_t i, k;
    for (i = 0; i < J->raw.count; ++i) {
        kerf_bezier a = pview(&J->raw.p[i]);
        double sum;
        int simple = 1;
        size_t cnt = 0;
        if (J->raw.p[i].cutter) continue;
        kerf_bezier_lasser(&a, &sum, &simple, NULL);
        if (!simple) {
            kerf_curve *one = NULL;
            if (kerf_curve_from_beziers(1, &a, 0, J->alloc, &one, NULL) == KERF_OK &&
                kerf_curve_self_intersect(one, J->itol, J->alloc, J->isect, 256, &cnt, NULL) == KERF_OK)
                for (k = 0; k < cnt; ++k)
                    if (ulist_push(J->alloc, &J->cuts[i], J->isect[k].s) ||
                        ulist_push(J->alloc, &J->cuts[i], J->isect[k].t)) {
                        kerf_curve_free(one);
                        return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
                    }
            kerf_curve_free(one);
        }
    }
    return KERF_OK;
}

/* A hit x (at s on piece i, t on piece j) where one of them is a cutter:
 * it cuts the raw piece only; where the offset of the chain's end point
 * touches its circle (tangentially, at a raw piece's end) nothing changes:
 * hits within KERF_TRIM_TINY tol of the piece's ends are left out (the
 * solver finds such a contact as several hits up to ~1e-8 apart).  Nonzero
 * when out of memory. */
static int cut_by_cutter(trim_job *J, size_t i, size_t j, const kerf_bezier *a, const kerf_bezier *b, double s,
                         double t, const double *x, const double *const *ends)
{
    int ri = J->raw.p[i].cutter ? 0 : 1;
    const double *p0 = ri ? ends[0] : ends[2], *p1 = ri ? ends[1] : ends[3];
    double et = KERF_TRIM_TINY * J->tol;
    if (hypot(x[0] - p0[0], x[1] - p0[1]) <= et || hypot(x[0] - p1[0], x[1] - p1[1]) <= et) return 0;
    {
        /* the cut may end the offset there (the band's boundary goes on
         * along the cutter): a corner of the boundary, its angle counts for
         * the second pass like a corner between raw pieces */
        double ta[2], tb[2], turn;
        unit_tangent(a, s, ta);
        unit_tangent(b, t, tb);
        turn = acute_angle(ta, tb);
        if (turn >= KERF_TRIM_CORNER && turn < *J->sharpest) *J->sharpest = turn;
    }
    return ulist_push(J->alloc, &J->cuts[ri ? i : j], ri ? s : t) ||
           ulist_push(J->alloc, &J->fcuts[ri ? i : j], ri ? s : t);
}

/* Step 3 for the near pair i, j: every intersection of the two cuts both
 * (or the raw piece, when the other is a cutter).  Nonzero when out of
 * memory. */
static int cut_pair(trim_job *J, size_t i, size_t j)
{
    plist *raw = &J->raw;
    kerf_bezier a = pview(&raw->p[i]), b;
    double ai[2], bi[2], aj[2], bj[2], jt = KERF_TRIM_JOIN * J->itol;
    const double *ends[4] = { ai, bi, aj, bj };
    int joint = 0;
    size_t got, cnt, k;
    if (raw->p[i].cutter && raw->p[j].cutter) return 0;
    if (!boxes_near(raw->p[i].box, raw->p[j].box, J->tol)) return 0;
    b = pview(&raw->p[j]);
    /* consecutive pieces share an end point: exclude the joint's
     * neighbourhood (two branches of a cusp run within tol there) */
    pend(&raw->p[i], 0, ai);
    pend(&raw->p[i], 1, bi);
    pend(&raw->p[j], 0, aj);
    pend(&raw->p[j], 1, bj);
    if (hypot(bi[0] - aj[0], bi[1] - aj[1]) <= jt) joint |= 1;
    if (hypot(ai[0] - bj[0], ai[1] - bj[1]) <= jt) joint |= 2;
    /* anything near but the next piece of the chain */
    if (!(j == i + 1 && (joint & 1))) raw->p[i].crowded = raw->p[j].crowded = 1;
    /* (a consecutive pair separated at its joint costs one test there:
     * kerf__intersect_pair's joint_apart) */
    got = kerf__intersect_pair(&a, &b, J->itol, joint, J->scale, J->iwork, J->isect, 256);
    if (got == (size_t)-1) {
        /* overlapping stretches (round joins of two corners that touch, on
         * one circle): each cut where the other ends on it (ends_on); the
         * distance test drops what lies in another's band, and the chaining
         * the second copy of the rest (an open chain on a closed loop) */
        double ua[2], ub[2];
        int na = ends_on(&a, &b, J->tol, ua), nb = ends_on(&b, &a, J->tol, ub), e;
        for (e = 0; e < na + nb; ++e)
            if (ulist_push(J->alloc, e < na ? &J->cuts[i] : &J->cuts[j], e < na ? ua[e] : ub[e - na])) return -1;
        return 0;
    }
    cnt = got < 256 ? got : 256;
    for (k = 0; k < cnt; ++k) {
        double s = J->isect[k].s, t = J->isect[k].t, *x = J->isect[k].point;
        if (raw->p[i].cutter || raw->p[j].cutter) {
            if (cut_by_cutter(J, i, j, &a, &b, s, t, x, ends)) return -1;
            continue;
        }
        /* end point to end point contacts (consecutive pieces) are joints */
        if ((hypot(x[0] - ai[0], x[1] - ai[1]) <= jt || hypot(x[0] - bi[0], x[1] - bi[1]) <= jt) &&
            (hypot(x[0] - aj[0], x[1] - aj[1]) <= jt || hypot(x[0] - bj[0], x[1] - bj[1]) <= jt))
            continue;
        if (ulist_push(J->alloc, &J->cuts[i], s) || ulist_push(J->alloc, &J->cuts[j], t)) return -1;
    }
    return 0;
}

/* Step 3 between pieces: pairs whose boxes come within tol (a box tree: a
 * sweep over x compared every pair sharing an x-range), each cut. */
static kerf_status cut_pairs(trim_job *J)
{
    pair_list near;
    size_t a0, b0;
    int fail = 0;
    memset(&near, 0, sizeof near);
    near.alloc = J->alloc;
    fail = near_pairs(&J->raw, J->tol, &near) != 0;
    for (a0 = 0; a0 < J->raw.count && !fail; ++a0)
        for (b0 = near.first[a0]; b0 < near.first[a0 + 1] && !fail; ++b0) fail = cut_pair(J, a0, near.j[b0]);
    pair_list_free(&near);
    return fail ? kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory") : KERF_OK;
}

/* Step 4 for the sub-piece t of raw piece i (cut ncut times): whether it is
 * kept.  The middle and the quarter points: a swallowtail's pieces are
 * closer than |d| everywhere inside, but only by a little where it is
 * small, so one sample can miss it.  The middle alone for a whole raw
 * offset piece that nothing cuts, nothing but its neighbours comes near,
 * and that goes on smoothly into both (no cusp at its ends): the distance
 * to the input is |d| within the raw tolerance all along it, or it lies
 * inside another part's band, farther than tol from that band's edge, all
 * along it (trimming.md, step 4). */
static int keep_piece(trim_job *J, size_t i, size_t ncut, tpiece *t)
{
    static const double us[3] = { 0.5, 0.25, 0.75 };
    kerf_bezier tb = pview(t);
    double d = J->d, tol = J->tol, rk = fabs(d) - KERF_TRIM_KEEP * tol, mid[2];
    size_t q, samples = lone_piece(&J->raw, i, ncut, J->shapes.count, KERF_TRIM_JOIN * J->itol) ? 1u : 3u;
    for (q = 0; q < samples; ++q) {
        kerf__eval_point(&tb, us[q], mid);
        if (t->kind == PIECE_OFFSET && input_closer(&J->index, mid, rk)) return 0;
        /* on the wrong side of the input: an open chain's outline inside
         * the closed loops' region (inside the set: trimming.md, mixed
         * input), or the raw offset of a part thinner than tol turned
         * inside out, which the distance test cannot tell (a dot of radius
         * r shrunk by |d| > r: a circle at |d| - 2 r from it) */
        if (q == 0 && J->sided && in_closed_region(&J->closed, mid) != (d < 0.0)) return 0;
        if (t->kind != PIECE_OFFSET || J->shapes.count > 0) { /* (joins, normals, evolutes) */
            /* against the join shapes, and the join pieces against the
             * bands too, at the point KERF_TRIM_KEEP tol off the piece away
             * from the input: miter and bevel lines and end normals lie on
             * a shape's edge, and an end normal on its segment's band's
             * edge as well */
            double away[2];
            side_point(&tb, us[q], t->side * KERF_TRIM_KEEP * tol, away);
            if (in_shape(&J->shapes, away) || (t->kind != PIECE_OFFSET && input_closer(&J->index, away, fabs(d))))
                return 0;
        }
    }
    if (t->kind == PIECE_OFFSET && t->backward && J->shapes.count > 0) {
        /* with miter and bevel joins an arc's offset that runs backwards
         * (1 + d k < 0) can be boundary too: the outer edge of the fan of
         * its normals beyond their centre, next to the corner.  The region
         * lies on the input's side of it, but the piece runs against its
         * progenitor, the input on its other side: where the region is on
         * the side the piece takes for away from the input, and not on the
         * other, it is turned round */
        double pa[2], pb[2], h = KERF_TRIM_KEEP * tol * t->side;
        side_point(&tb, 0.5, h, pa);
        side_point(&tb, 0.5, -h, pb);
        if ((in_shape(&J->shapes, pa) || input_closer(&J->index, pa, fabs(d))) &&
            !(in_shape(&J->shapes, pb) || input_closer(&J->index, pb, fabs(d))))
            reverse_piece(t);
    }
    return 1;
}

/* The sub-piece of raw piece i between its cuts prev and next (the c-th
 * of them) into t: zero when it is none (the subdivision failed, or it is
 * degenerate). */
static int sub_piece(trim_job *J, size_t i, const kerf_bezier *a, size_t c, double prev, double next, tpiece *t)
{
    const tpiece *r = &J->raw.p[i];
    const ulist *cuts = &J->cuts[i], *fcuts = &J->fcuts[i];
    size_t k;
    t->degree = a->degree;
    t->rational = a->weights != NULL;
    t->kind = r->kind;
    t->side = r->side;
    t->backward = r->backward;
    t->cut_end = c < cuts->count;
    if (t->cut_end) {
        size_t q;
        for (q = 0; q < fcuts->count && fcuts->u[q] != next; ++q) {}
        t->free_end = q < fcuts->count;
    }
    t->cut_start = c > 0;
    if (kerf_bezier_subsegment(a, prev, next, t->pts, t->w, NULL) != KERF_OK) return 0;
    if (!t->rational)
        for (k = 0; k <= t->degree; ++k) t->w[k] = 1.0;
    return !degenerate(t, J->itol);
}

/* Step 4: the indexes of the input and its join shapes, then every raw
 * piece cut at its cuts and each sub-piece classified by the distance of
 * its middle to the input; the kept ones into J->kept. */
static kerf_status classify(trim_job *J)
{
    size_t i;
    jlist *shapes = &J->shapes;
    if (shapes->count > 1) qsort(shapes->s, shapes->count, sizeof(jshape), cmp_jshape);
    if (shapes->count > 0) {
        shapes->tree = tree_of(shapes->s, shapes->count, sizeof(jshape), offsetof(jshape, box), J->alloc);
        if (!shapes->tree) return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    }
    if (index_build(J->region, shapes, J->tol, J->alloc, &J->index) != 0 ||
        closed_index_build(&J->closed, J->region, J->alloc) != 0)
        return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    for (i = 0; i < J->raw.count; ++i) {
        kerf_bezier a = pview(&J->raw.p[i]);
        ulist *cuts = &J->cuts[i];
        double prev = 0.0;
        size_t c;
        if (J->raw.p[i].cutter) continue;
        if (cuts->count > 1) qsort(cuts->u, cuts->count, sizeof(double), cmp_double);
        for (c = 0; c <= cuts->count; ++c) {
            double next = c < cuts->count ? cuts->u[c] : 1.0;
            tpiece t;
            double buf[PIECE_BUF];
            if (next - prev < 1e-12) continue;
            piece_init(&t, buf);
            if (sub_piece(J, i, &a, c, prev, next, &t) && keep_piece(J, i, cuts->count, &t)) {
                pbox(&t);
                if (plist_push(&J->kept, &t)) return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
            }
            prev = next;
        }
    }
    return KERF_OK;
}

/* Steps 6 and the clean-up: the kept pieces chained into r's loops, the
 * duplicates, the wrong side's, misoriented and left-over loops dropped;
 * *open_left the open chains closed input left.  The offset of closed
 * loops (and of outlines) is closed loops: an open chain left over lies on
 * one of them (a sliver cut between a crossing and a tangential contact of
 * overlapping pieces); closed slivers are dropped whatever the input.  Open
 * chains offset on one side give open chains, joined where one ends as
 * another starts. */
static kerf_status assemble(trim_job *J, kerf_region *r, size_t *open_left)
{
    const kerf_region *region = J->region;
    double d = J->d, tol = J->tol;
    int all_closed = 1;
    kerf_status st;
    size_t i;
    drop_cusp_slivers(&J->kept, KERF_TRIM_JOIN * tol);
    for (i = 0; i < region->count; ++i)
        if (!kerf_curve_is_closed(region->loops[i]) && !J->o.outline) all_closed = 0;
    st = build_loops(&J->kept, KERF_TRIM_JOIN * tol, tol, J->o.fillet, !all_closed, J->alloc, r, J->sharpest);
    if (st < 0) return kerf__fail(J->report, st, 5, -1, "assembling the loops failed: %s", kerf_status_str(st));
    if (drop_duplicates(r, tol, J->alloc) != 0) return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    if (all_closed && (d > 0.0 || !J->o.outline || !has_open_chain(region))) drop_wrong_side(r, &J->closed, d);
    if (all_closed && drop_misoriented(r, J->alloc) != KERF_OK)
        return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    if (all_closed &&
        drop_leftovers(r, &J->index, fabs(d) - KERF_TRIM_DEEP * tol, KERF_TRIM_JOIN * tol, tol, J->alloc) != 0)
        return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    if (all_closed)
        for (i = 0; i < r->count; ++i)
            if (!kerf_curve_is_closed(r->loops[i])) ++*open_left;
    return KERF_OK;
}

/* The status of a finished offset.  Closed input whose loops did not all
 * close: the result is not a region's boundary (trimming.md, known limits:
 * bevels and miters at large distances) -- said, not passed off as one,
 * with the cause most worth naming: loops that cross, whose union could
 * not be formed (kerf_region_offset). */
static kerf_status trim_status(trim_job *J, size_t open_left)
{
    const kerf_region *region = J->region;
    size_t la = 0, lb = 0;
    double at[2] = { 0, 0 };
    if (!open_left)
        return J->missed ? kerf__fail(J->report, KERF_WARN_TOLERANCE, 3, -1, "an offset missed its tolerance somewhere")
                         : kerf__done(J->report, KERF_OK);
    if (loops_cross(region, J->tol / KERF_TRIM_ISECT, J->alloc, &la, &lb, at, NULL) > 0)
        return kerf__fail(J->report, KERF_WARN_TOLERANCE, 1, (long long)open_left,
                          "closed input left %zu open chains: input loops %zu and %zu cross at (%.9g, %.9g), "
                          "and a region's loops may touch but not cross",
                          open_left, loop_name(region, la), loop_name(region, lb), at[0], at[1]);
    return kerf__fail(J->report, KERF_WARN_TOLERANCE, 1, (long long)open_left,
                      "closed input left %zu open chains: the trimming could not close them", open_left);
}

static kerf_status region_offset(const kerf_region *region, double d, double tol, double rawf,
                                 const kerf_trim_options *options, const kerf_allocator *alloc,
                                 kerf_region **out, double *sharpest, kerf_report *report)
{
    trim_job J;
    kerf_trim_options o0 = KERF_TRIM_OPTIONS_INIT;
    size_t open_left = 0;
    kerf_status st;
    kerf_region *r;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(out, 6, "out", report));
    *out = NULL;
    memset(&J, 0, sizeof J);
    J.o = o0;
    KERF_TRY(trim_args(region, d, tol, options, &J.o, report));
    r = region_new(alloc, 1);
    if (!r) return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    kerf__free(alloc, r->loops);
    r->loops = NULL;
    if (d == 0.0) {
        st = offset_zero(region, alloc, r, report);
        if (st < 0)
            kerf_region_free(r);
        else
            *out = r;
        return st;
    }
    J.region = region;
    J.d = d;
    J.tol = tol;
    J.rawf = rawf;
    J.itol = tol / KERF_TRIM_ISECT;
    J.alloc = alloc;
    J.report = report;
    J.sharpest = sharpest;
    J.sided = trim_sided(region, &J.o, d, tol);
    J.raw.alloc = J.kept.alloc = J.shapes.alloc = alloc;
    st = raw_offsets(&J);
    if (st >= 0) st = cuts_new(&J);
    if (st >= 0) st = cut_self(&J);
    if (st >= 0) st = cut_pairs(&J);
    if (st >= 0) st = classify(&J);
    if (st >= 0) st = assemble(&J, r, &open_left);
    if (st >= 0) {
        *out = r;
        r = NULL;
        st = trim_status(&J, open_left);
    }
    job_free(&J);
    if (r) kerf_region_free(r);
    return st;
}
