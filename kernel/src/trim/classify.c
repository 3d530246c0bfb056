/*
 * trim/classify.c - step 4, the classification: each sub-piece between cuts
 * kept when its middle lies at least |d| - KERF_TRIM_KEEP tol from the input,
 * outside the join shapes, on the side of d.
 *
 * Takes the cut raw pieces and the input; gives chain.c the kept pieces. The
 * input's segments in a box tree answer "is the input nearer than r" by the
 * signs of a Bernstein polynomial's coefficients (trimming.md,
 * "Classification").
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "trim_internal.h"

/* A piece is kept when its middle is at least |d| - KERF_TRIM_KEEP tol from
 * the input: valid pieces are at |d| +- KERF_TRIM_RAW tol; the margin above
 * that keeps swallowtails as small as the tolerance from passing. */
#define KERF_TRIM_KEEP 0.6

/* The classification's test "is the input nearer than r" decides on
 * Bernstein coefficients up to this input degree, halving at most
 * KERF_TRIM_CLOSE_DEPTH times (then, and above the degree, by the nearest
 * point). */
#define KERF_TRIM_CLOSE_DEGREE 7
#define KERF_TRIM_CLOSE_DEPTH 40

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
    ix->resolve = KERF_TRIM_RESOLVE * tol;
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

/* A bound on the rounding of D's Bernstein coefficients (seg_closer) and
 * of their halvings: each coefficient a sum of n + 1 products of terms
 * whose magnitudes sum to S[k], scaled by a binomial, r^2 taken off (2n + 4
 * roundings of S[k] at most), then up to KERF_TRIM_CLOSE_DEPTH halvings,
 * each averaging (one rounding more).  Where it exceeds 2 r w_min^2 times
 * the resolution it could move the distance D decides by more than that
 * (D / w^2 = dist^2 - r^2, so a distance error e near r is 2 r e of it):
 * the nearest point decides instead (an arc of radius 1e8 offset by 1, its
 * coefficients 1e16 r^2, read every raw piece as too near; test_hardening.py
 * offsets circles of radius 1e3 ... 1e8 by 1 at tol 1e-3 and 1e-5). */
static double d_rounding(size_t n, const double *S)
{
    double big = 0.0;
    size_t k;
    for (k = 0; k <= 2 * n; ++k) big = fmax(big, S[k]);
    return (double)(2 * n + 4 + KERF_TRIM_CLOSE_DEPTH) * DBL_EPSILON * big;
}

/* Whether some point of segment s is nearer than r to q: the sign of
 * D(t) = |A(t) - q w(t)|^2 - r^2 w(t)^2 in Bernstein form (A, w the
 * homogeneous points and weight, w > 0: D < 0 exactly where the distance is
 * below r), degree 2n; -1 when undecided (degree above
 * KERF_TRIM_CLOSE_DEGREE, the depth limit: distance within rounding of r,
 * or D's rounding too large for the resolution: d_rounding).  resolve: the
 * distance within which the answer may go either way. */
static int seg_closer(const kerf_bezier *s, const double *q, double r, double resolve)
{
    double X[KERF_TRIM_CLOSE_DEGREE + 1], Y[KERF_TRIM_CLOSE_DEGREE + 1], W[KERF_TRIM_CLOSE_DEGREE + 1];
    double D[2 * KERF_TRIM_CLOSE_DEGREE + 1], cn[KERF_TRIM_CLOSE_DEGREE + 1], c2n[2 * KERF_TRIM_CLOSE_DEGREE + 1];
    double S[2 * KERF_TRIM_CLOSE_DEGREE + 1], r2 = r * r, wmin = HUGE_VAL;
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
    for (i = 0; i <= 2 * n; ++i) D[i] = S[i] = 0.0;
    for (i = 0; i <= n; ++i) {
        double xi = X[i], yi = Y[i], wi = s->weights ? r2 * W[i] : 0.0;
        for (j = 0; j <= n; ++j) {
            double a = xi * X[j], b = yi * Y[j], c = wi * W[j];
            D[i + j] += a + b - c;
            S[i + j] += fabs(a) + fabs(b) + fabs(c);
        }
    }
    for (i = 0; i <= 2 * n; ++i) {
        D[i] = D[i] / c2n[i] - (s->weights ? 0.0 : r2);
        S[i] = S[i] / c2n[i] + (s->weights ? 0.0 : r2);
    }
    for (i = 0; i <= n; ++i) wmin = fmin(wmin, s->weights ? s->weights[i] : 1.0);
    if (d_rounding(n, S) > 2.0 * r * wmin * wmin * resolve) return -1;
    return bern_negative(2 * n, D, KERF_TRIM_CLOSE_DEPTH);
}

/* Whether segment s is nearer than r to q (its box b first): by
 * seg_closer, by the nearest point where that cannot decide.  With ends in
 * skip (at miter or bevel corners), only its band and its other ends count
 * (kerf__bezier_band), once seg_closer finds it nearer at all. */
static int one_closer(const kerf_bezier *s, const double *b, const double *q, double r, double resolve,
                      unsigned skip)
{
    double dx = fmax(0.0, fmax(b[0] - q[0], q[0] - b[2])), dy = fmax(0.0, fmax(b[1] - q[1], q[1] - b[3])), dist;
    int c;
    if (hypot(dx, dy) >= r) return 0;
    c = seg_closer(s, q, r, resolve);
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
    return one_closer(&e->seg, e->box, c->q, c->r, c->ix->resolve, e->skip);
}

int kerf__trim_input_closer(const input_index *ix, const double *q, double r)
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

/* The point of b at u moved by h along its right-hand normal into q. */
static void side_point(const kerf_bezier *b, double u, double h, double *q)
{
    double tg[2];
    kerf__eval_point(b, u, q);
    kerf__trim_unit_tangent(b, u, tg);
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
int kerf__trim_has_open_chain(const kerf_region *region)
{
    size_t i;
    for (i = 0; i < region->count; ++i)
        if (!kerf_curve_is_closed(region->loops[i])) return 1;
    return 0;
}

/* Chords of a segment's ring in closed_index (at most this many: 8192
 * chords, 128 KB, for a segment 1e7 times longer than eps; a finer need
 * marks the index coarse).  A segment within the bound needs
 * sqrt(M2 / (8 eps)) chords: a quarter circle of radius 100 offset by 1e-3
 * some 350, by 0.1 some 35. */
#define KERF_TRIM_RING_MAX 8192

/* How many chords of equal parameter steps keep within eps of segment s: 1
 * for a line; for an integral segment from the bound |r''| <= n (n - 1)
 * max |second differences of its points| (a chord over a step h is within
 * h^2 max |r''| / 8 of its arc); for a rational one by doubling from
 * KERF_NEST_SAMPLES until the control points of each step's piece lie
 * within eps of its chord (the piece lies in their hull).  0 when more than
 * KERF_TRIM_RING_MAX would be needed. */
static size_t ring_chords(const kerf_bezier *s, double eps)
{
    size_t n = s->degree, i, k;
    if (n == 1 && !s->weights) return 1;
    if (!s->weights) {
        double m2 = 0.0, need;
        for (i = 0; i + 2 <= n; ++i) {
            const double *p = s->points + 2 * i;
            m2 = fmax(m2, hypot(p[4] - 2.0 * p[2] + p[0], p[5] - 2.0 * p[3] + p[1]));
        }
        need = ceil(sqrt((double)(n * (n - 1)) * m2 / (8.0 * eps)));
        if (!(need <= KERF_TRIM_RING_MAX)) return 0;
        return need < KERF_NEST_SAMPLES ? KERF_NEST_SAMPLES : (size_t)need;
    }
    for (k = KERF_NEST_SAMPLES; k <= KERF_TRIM_RING_MAX; k *= 2) {
        double pts[(KERF_MAX_DEGREE + 1) * 2], w[KERF_MAX_DEGREE + 1], dev = 0.0;
        for (i = 0; i < k && dev <= eps; ++i) {
            size_t j;
            double ax, ay, L;
            if (kerf_bezier_subsegment(s, (double)i / k, (double)(i + 1) / k, pts, w, NULL) != KERF_OK) return 0;
            ax = pts[2 * n] - pts[0];
            ay = pts[2 * n + 1] - pts[1];
            L = hypot(ax, ay);
            for (j = 1; j < n; ++j) {
                double vx = pts[2 * j] - pts[0], vy = pts[2 * j + 1] - pts[1];
                dev = fmax(dev, L > 0 ? fabs(ax * vy - ay * vx) / L : hypot(vx, vy));
            }
        }
        if (dev <= eps) return k;
    }
    return 0;
}

/* The rings of the region's closed loops, each segment in ring_chords(eps)
 * chords (KERF_NEST_SAMPLES where the index is coarse). */
static int closed_index_build(closed_index *x, const kerf_region *region, double eps, const kerf_allocator *alloc)
{
    size_t i, k, n = 0, total = 0, m = 0, *chords, ns_all = 0, q = 0;
    memset(x, 0, sizeof *x);
    for (i = 0; i < region->count; ++i)
        if (kerf_curve_is_closed(region->loops[i])) ns_all += kerf_curve_segment_count(region->loops[i]);
    chords = (size_t *)kerf__alloc(alloc, (ns_all ? ns_all : 1) * sizeof *chords);
    if (!chords) return -1;
    for (i = 0; i < region->count; ++i)
        if (kerf_curve_is_closed(region->loops[i]))
            for (k = 0; k < kerf_curve_segment_count(region->loops[i]); ++k) {
                kerf_bezier s;
                kerf_curve_segment(region->loops[i], k, &s, NULL, NULL, NULL);
                chords[q] = ring_chords(&s, eps);
                if (chords[q] == 0) {
                    x->coarse = 1;
                    chords[q] = KERF_NEST_SAMPLES;
                }
                total += chords[q++];
            }
    x->first = (size_t *)kerf__alloc(alloc, (region->count + 1) * sizeof(size_t));
    x->pts = (double *)kerf__alloc(alloc, (total ? total : 1) * 2 * sizeof(double));
    if (!x->first || !x->pts) {
        kerf__free(alloc, chords);
        return -1;
    }
    q = 0;
    for (i = 0; i < region->count; ++i) {
        const kerf_curve *c = region->loops[i];
        size_t ns = kerf_curve_segment_count(c);
        kerf_bezier s0;
        if (!kerf_curve_is_closed(c)) continue;
        x->first[n] = m;
        for (k = 0; k < ns; ++k) {
            kerf_bezier s;
            size_t j, count = chords[q++];
            kerf_curve_segment(c, k, &s, NULL, NULL, NULL);
            for (j = 1; j <= count; ++j) kerf__eval_point(&s, (double)j / (double)count, x->pts + 2 * m++);
        }
        /* (the last point closes the loop exactly) */
        kerf_curve_segment(c, 0, &s0, NULL, NULL, NULL);
        kerf__eval_point(&s0, 0.0, x->pts + 2 * (m - 1));
        ++n;
    }
    x->first[n] = m;
    kerf__free(alloc, chords);
    x->rings = kerf__rings_new(x->pts, x->first, n, alloc);
    return x->rings ? 0 : -1;
}

void kerf__trim_closed_index_free(closed_index *x, const kerf_allocator *alloc)
{
    kerf__rings_free(x->rings);
    kerf__free(alloc, x->first);
    kerf__free(alloc, x->pts);
}

/* Whether an odd number of the region's closed loops wind about q. */
int kerf__trim_in_closed_region(closed_index *x, const double *q) { return kerf__rings_parity(x->rings, q); }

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
    kerf_bezier tb = kerf__trim_pview(t);
    double d = J->d, tol = J->tol, rk = fabs(d) - KERF_TRIM_KEEP * tol, mid[2];
    size_t q, samples = lone_piece(&J->raw, i, ncut, J->shapes.count, KERF_TRIM_JOIN * J->itol) ? 1u : 3u;
    for (q = 0; q < samples; ++q) {
        kerf__eval_point(&tb, us[q], mid);
        if (t->kind == PIECE_OFFSET && kerf__trim_input_closer(&J->index, mid, rk)) return 0;
        /* on the wrong side of the input: an open chain's outline inside
         * the closed loops' region (inside the set: trimming.md, mixed
         * input), or the raw offset of a part thinner than tol turned
         * inside out, which the distance test cannot tell (a dot of radius
         * r shrunk by |d| > r: a circle at |d| - 2 r from it) */
        if (q == 0 && J->sided && !J->closed.coarse && kerf__trim_in_closed_region(&J->closed, mid) != (d < 0.0))
            return 0;
        if (t->kind != PIECE_OFFSET || J->shapes.count > 0) { /* (joins, normals, evolutes) */
            /* against the join shapes, and the join pieces against the
             * bands too, at the point KERF_TRIM_KEEP tol off the piece away
             * from the input: miter and bevel lines and end normals lie on
             * a shape's edge, and an end normal on its segment's band's
             * edge as well */
            double away[2];
            side_point(&tb, us[q], t->side * KERF_TRIM_KEEP * tol, away);
            if (in_shape(&J->shapes, away) ||
                (t->kind != PIECE_OFFSET && kerf__trim_input_closer(&J->index, away, fabs(d))))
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
        if ((in_shape(&J->shapes, pa) || kerf__trim_input_closer(&J->index, pa, fabs(d))) &&
            !(in_shape(&J->shapes, pb) || kerf__trim_input_closer(&J->index, pb, fabs(d))))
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
    return !kerf__trim_degenerate(t, J->itol);
}

/* Step 4: the indexes of the input and its join shapes, then every raw
 * piece cut at its cuts and each sub-piece classified by the distance of
 * its middle to the input; the kept ones into J->kept. */
kerf_status kerf__trim_classify(trim_job *J)
{
    size_t i;
    jlist *shapes = &J->shapes;
    if (shapes->count > 1) qsort(shapes->s, shapes->count, sizeof(jshape), cmp_jshape);
    if (shapes->count > 0) {
        shapes->tree = kerf__trim_tree_of(shapes->s, shapes->count, sizeof(jshape), offsetof(jshape, box), J->alloc);
        if (!shapes->tree) return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    }
    if (index_build(J->region, shapes, J->tol, J->alloc, &J->index) != 0 ||
        closed_index_build(&J->closed, J->region, 0.25 * (fabs(J->d) - KERF_TRIM_RAW * J->tol), J->alloc) != 0)
        return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    for (i = 0; i < J->raw.count; ++i) {
        kerf_bezier a = kerf__trim_pview(&J->raw.p[i]);
        ulist *cuts = &J->cuts[i];
        double prev = 0.0;
        size_t c;
        if (J->raw.p[i].cutter) continue;
        if (cuts->count > 1) qsort(cuts->u, cuts->count, sizeof(double), kerf__trim_cmp_double);
        for (c = 0; c <= cuts->count; ++c) {
            double next = c < cuts->count ? cuts->u[c] : 1.0;
            tpiece t;
            double buf[PIECE_BUF];
            if (next - prev < 1e-12) continue;
            kerf__trim_piece_init(&t, buf);
            if (sub_piece(J, i, &a, c, prev, next, &t) && keep_piece(J, i, cuts->count, &t)) {
                kerf__trim_pbox(&t);
                if (kerf__trim_plist_push(&J->kept, &t))
                    return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
            }
            prev = next;
        }
    }
    return KERF_OK;
}
