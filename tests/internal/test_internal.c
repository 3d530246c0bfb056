/*
 * Internal kernel helpers against brute force (linked to the static
 * library, which keeps the kerf__ symbols the shared one hides):
 *   - the box tree (boxtree.c) against every box's overlap test;
 *   - the closed forms of kerf__intersect_pair (a line and a circular arc,
 *     of any weights; a cubic, integral or rational, and an arc) against
 *     the subdivision of kerf_bezier_intersect;
 *   - nesting.c: kerf__winding of a square, and of a circle of radius 500
 *     drawn in four rational arcs at points 1e-3 in and out of it, against
 *     the closed form, and
 *     kerf__loop_within of a triangle whose corner sticks out of the square
 *     by a given amount against that amount.
 * Exit status 0 when all hold; the failures are printed.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "internal.h"

static unsigned long long state = 88172645463325252ULL;

static double uniform(void)
{
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return (double)(state >> 11) / 9007199254740992.0;
}

typedef struct {
    size_t count;
    unsigned char *seen;
} hits;

static int on_hit(void *ctx, size_t id)
{
    hits *h = (hits *)ctx;
    h->seen[id] = 1;
    ++h->count;
    return 0;
}

/* The tree of N boxes (layout 0: a column sharing an x-range among
 * scattered ones; 1: every box the same, all keys tied) against every
 * box's overlap test. */
static size_t boxtree_mismatches(size_t N, int layout)
{
    enum { NMAX = 3000, Q = 400 };
    static double boxes[4 * NMAX];
    static unsigned char seen[NMAX];
    size_t i, q, bad = 0;
    kerf__boxtree *t;
    for (i = 0; i < N; ++i) {
        double x = uniform() * 100, y = uniform() * 100, w = uniform() * uniform() * 20, h = uniform() * 3;
        if (i % 3 == 0) x = 50.0;
        if (layout == 1) x = y = 40.0, w = h = 5.0;
        boxes[4 * i] = x;
        boxes[4 * i + 1] = y;
        boxes[4 * i + 2] = x + w;
        boxes[4 * i + 3] = y + h;
    }
    t = kerf__boxtree_new(boxes, N, NULL);
    if (!t) return 1;
    for (q = 0; q < Q; ++q) {
        double x = uniform() * 110 - 5, y = uniform() * 110 - 5, qb[4];
        hits h;
        size_t expect = 0;
        qb[0] = x;
        qb[1] = y;
        qb[2] = x + uniform() * 10;
        qb[3] = y + uniform() * 10;
        for (i = 0; i < N; ++i) seen[i] = 0;
        h.count = 0;
        h.seen = seen;
        kerf__boxtree_query(t, qb, on_hit, &h);
        for (i = 0; i < N; ++i) {
            const double *b = boxes + 4 * i;
            int over = b[0] <= qb[2] && qb[0] <= b[2] && b[1] <= qb[3] && qb[1] <= b[3];
            expect += (size_t)over;
            if (over != seen[i]) ++bad;
        }
        if (h.count != expect) ++bad;
    }
    kerf__boxtree_free(t);
    return bad;
}

static int test_boxtree(void)
{
    /* sizes around the fan-out's powers (8: one group; 9, 65: a partial
     * last run) and a large one */
    static const size_t sizes[] = { 1, 8, 9, 64, 65, 513, 3000 };
    size_t k, bad = 0;
    int layout;
    for (layout = 0; layout < 2; ++layout)
        for (k = 0; k < sizeof sizes / sizeof sizes[0]; ++k) {
            size_t b = boxtree_mismatches(sizes[k], layout);
            if (b) printf("boxtree: %zu boxes (layout %d): %zu mismatches against brute force\n", sizes[k], layout, b);
            bad += b;
        }
    return bad != 0;
}

/* A random circular arc of up to 229 degrees as a rational quadratic:
 * points ap (3), weights aw (1, cos h, 1), moved by a random factor when
 * reweighted (any parametrisation of the arc). */
/* An arc of the circle (cx, cy, R) from angle a0 sweeping sw (|sw| < pi)
 * as a rational quadratic. */
static void arc_of(double cx, double cy, double R, double a0, double sw, double *ap, double *aw)
{
    double h = 0.5 * sw, m = a0 + h, c = cos(h);
    ap[0] = cx + R * cos(a0);
    ap[1] = cy + R * sin(a0);
    ap[2] = cx + R * cos(m) / c;
    ap[3] = cy + R * sin(m) / c;
    ap[4] = cx + R * cos(a0 + sw);
    ap[5] = cy + R * sin(a0 + sw);
    aw[0] = 1;
    aw[1] = c;
    aw[2] = 1;
}

static void random_arc(double *ap, double *aw, int reweighted)
{
    double cx = uniform() * 2 - 1, cy = uniform() * 2 - 1, R = 0.2 + uniform(), a0 = uniform() * 6.283;
    double sw = (uniform() * 2 - 1) * 2.0;
    double rho = reweighted ? 0.3 + 3 * uniform() : 1.0;
    arc_of(cx, cy, R, a0, sw, ap, aw);
    aw[1] *= rho;
    aw[2] = rho * rho;
}

/* Whether the closed form's n hits are the subdivision's m: each within
 * 2 tol of one of them, its parameters within ptol. */
static int same_hits(const kerf_intersection *x, size_t n, const kerf_intersection *y, size_t m, double tol,
                     double ptol)
{
    size_t i, j;
    if (n != m) return 0;
    for (i = 0; i < n; ++i) {
        int f = 0;
        for (j = 0; j < m; ++j)
            if (hypot(x[i].point[0] - y[j].point[0], x[i].point[1] - y[j].point[1]) <= 2 * tol &&
                fabs(x[i].s - y[j].s) < ptol && fabs(x[i].t - y[j].t) < ptol)
                f = 1;
        if (!f) return 0;
    }
    return 1;
}

static int test_line_arc(void)
{
    kerf__isect_work *w = kerf__isect_work_new(NULL);
    int it, trials = 0, bad = 0, found = 0;
    for (it = 0; it < 100000; ++it) {
        double ap[6], aw[3], lp[4], tol = 1e-6;
        kerf_bezier A, B;
        kerf_intersection x[8], y[64];
        size_t n, m2 = 0, i;
        int ok;
        random_arc(ap, aw, 1);
        for (i = 0; i < 4; ++i) lp[i] = uniform() * 3 - 1.5;
        A.degree = 1;
        A.dim = 2;
        A.points = lp;
        A.weights = NULL;
        B.degree = 2;
        B.dim = 2;
        B.points = ap;
        B.weights = aw;
        n = kerf__intersect_pair(&A, &B, tol, 0, 3.0, w, x, 8);
        if (kerf_bezier_intersect(&A, &B, tol, NULL, y, 64, &m2, NULL) != KERF_OK) continue;
        ++trials;
        ok = same_hits(x, n, y, m2, tol, 1e-6);
        found += (int)m2;
        if (!ok) ++bad;
    }
    kerf__isect_work_free(w);
    /* (a crossing within tol of a segment's end can be found by one and
     * not the other: a few in 1e5) */
    if (bad > trials / 10000 || found < trials / 20) {
        printf("line x arc: %d of %d differ from the subdivision (%d crossings)\n", bad, trials, found);
        return 1;
    }
    return 0;
}

/* A random cubic (integral or rational) against a random circular arc:
 * the implicitisation of kerf__intersect_pair against the subdivision. */
static int test_poly_arc(void)
{
    kerf__isect_work *w = kerf__isect_work_new(NULL);
    int it, trials = 0, bad = 0, found = 0;
    for (it = 0; it < 20000; ++it) {
        double ap[6], aw[3], cp[8], cw[4], tol = 1e-6;
        kerf_bezier A, B;
        kerf_intersection x[16], y[64];
        size_t n, m2 = 0, i;
        int ok;
        random_arc(ap, aw, 0);
        for (i = 0; i < 8; ++i) cp[i] = uniform() * 3 - 1.5;
        for (i = 0; i < 4; ++i) cw[i] = 0.5 + uniform();
        A.degree = 3;
        A.dim = 2;
        A.points = cp;
        A.weights = it % 2 ? cw : NULL;
        B.degree = 2;
        B.dim = 2;
        B.points = ap;
        B.weights = aw;
        n = kerf__intersect_pair(&A, &B, tol, 0, 3.0, w, x, 16);
        if (n == (size_t)-1 || kerf_bezier_intersect(&A, &B, tol, NULL, y, 64, &m2, NULL) != KERF_OK) continue;
        ++trials;
        ok = same_hits(x, n, y, m2, tol, HUGE_VAL);
        found += (int)m2;
        if (!ok) ++bad;
    }
    kerf__isect_work_free(w);
    if (bad > trials / 1000 || found < trials / 10) {
        printf("cubic x arc: %d of %d differ from the subdivision (%d crossings)\n", bad, trials, found);
        return 1;
    }
    return 0;
}

/* Two arcs of one circle meet where an end of one lies on the other: one
 * point for arcs end to end or leaving one point both ways, none for arcs
 * apart -- the closed form (same_circle), the hit tangential, at the
 * shared end's parameters. */
static int test_same_circle(void)
{
    int it, bad = 0;
    for (it = 0; it < 3000; ++it) {
        double cx = uniform() * 200 - 100, cy = uniform() * 200 - 100, R = 0.01 + uniform() * 50;
        double a0 = uniform() * 6.283, s1 = 0.2 + uniform() * 2.5, s2 = 0.2 + uniform() * 2.5, gap;
        double ap[6], aw[3], bp[6], bw[3], tol = 1e-9 * (1 + R);
        int kind = it % 3; /* 0: end to end, 1: apart, 2: from one point both ways */
        size_t n, expect;
        kerf_bezier A, B;
        kerf_intersection x[8];
        gap = kind == 1 ? 0.1 + uniform() * 0.5 : 0.0;
        if (kind == 1 && s1 + s2 + 2 * gap > 2 * KERF_PI) continue;
        arc_of(cx, cy, R, a0, s1, ap, aw);
        if (kind == 2)
            arc_of(cx, cy, R, a0, -s2, bp, bw);
        else
            arc_of(cx, cy, R, a0 + s1 + gap, s2, bp, bw);
        A.degree = B.degree = 2;
        A.dim = B.dim = 2;
        A.points = ap;
        A.weights = aw;
        B.points = bp;
        B.weights = bw;
        n = kerf__intersect_closed(&A, &B, tol, x, 8);
        expect = kind == 1 ? 0 : 1;
        if (n != expect) {
            ++bad;
            continue;
        }
        if (n == 1 && (!x[0].tangential || fabs(x[0].s - (kind == 0 ? 1.0 : 0.0)) > 1e-6 || fabs(x[0].t) > 1e-6))
            ++bad;
    }
    if (bad) printf("arcs of one circle: %d wrong\n", bad);
    return bad != 0;
}

static kerf_curve *polygon(const double *xy, size_t n)
{
    kerf_bezier s[8];
    double pts[8][4];
    size_t i;
    kerf_curve *c = NULL;
    for (i = 0; i < n; ++i) {
        pts[i][0] = xy[2 * i];
        pts[i][1] = xy[2 * i + 1];
        pts[i][2] = xy[2 * ((i + 1) % n)];
        pts[i][3] = xy[2 * ((i + 1) % n) + 1];
        s[i].degree = 1;
        s[i].dim = 2;
        s[i].points = pts[i];
        s[i].weights = NULL;
    }
    return kerf_curve_from_beziers(n, s, 1, NULL, &c, NULL) == KERF_OK ? c : NULL;
}

static int test_nesting(void)
{
    static const double sq[8] = { 0, 0, 1, 0, 1, 1, 0, 1 };
    const double tol = 1e-3;
    kerf_curve *square = polygon(sq, 4);
    int bad = 0, it, k;
    if (!square) return 1;
    for (it = 0; it < 10000; ++it) {
        double q[2] = { uniform() * 1.4 - 0.2, uniform() * 1.4 - 0.2 };
        int in = q[0] > 0 && q[0] < 1 && q[1] > 0 && q[1] < 1;
        if (fabs(q[0]) < 1e-9 || fabs(q[0] - 1) < 1e-9 || fabs(q[1]) < 1e-9 || fabs(q[1] - 1) < 1e-9) continue;
        if ((kerf__winding(square, q) == 1) != in) ++bad;
    }
    if (bad) printf("winding: %d of 10000 points on the wrong side of the unit square\n", bad);
    /* a triangle P (0.5, -e), Q (0.8, 0.5), R (0.2, 0.5): out of the square
     * by e at P, cut where it crosses y = 0 (as input_union cuts it) */
    for (k = 0; k < 4; ++k) {
        static const double out[4] = { 0.2, 0.9, 1.5, 4.0 };
        double e = out[k] * tol, tri[6] = { 0.5, -e, 0.8, 0.5, 0.2, 0.5 };
        double cuts[2] = { e / (0.5 + e), 2.0 + 0.5 / (0.5 + e) };
        kerf_curve *t = polygon(tri, 3);
        int got = t ? kerf__loop_within(t, cuts, 2, square, tol) : -1;
        if (got != (out[k] < 1.0)) {
            printf("loop_within: a corner out by %g tol gives %d\n", out[k], got);
            ++bad;
        }
        kerf_curve_free(t);
    }
    kerf_curve_free(square);
    return bad != 0;
}

/* The circle of radius R about the origin in four exact arcs (rational
 * quadratics) from angle rot: kerf__winding about points a distance h in
 * and out of it, at random angles, against 1 and 0.  (A polyline of 32
 * chords an arc is R (1 - cos(pi / 128)) = 0.15 inside it at R = 500.) */
static int test_winding_circle(void)
{
    const double R = 500.0, rot = 0.3, h = 1e-3, c = cos(KERF_PI / 4);
    kerf_bezier s[4];
    double pts[4][6], w[3] = { 1.0, 0.0, 1.0 };
    kerf_curve *circle = NULL;
    int k, bad = 0, it;
    w[1] = c;
    for (k = 0; k < 4; ++k) {
        double a0 = rot + k * KERF_PI / 2, a1 = a0 + KERF_PI / 2, m = 0.5 * (a0 + a1);
        pts[k][0] = R * cos(a0);
        pts[k][1] = R * sin(a0);
        pts[k][2] = R * cos(m) / c;
        pts[k][3] = R * sin(m) / c;
        pts[k][4] = R * cos(a1);
        pts[k][5] = R * sin(a1);
        s[k].degree = 2;
        s[k].dim = 2;
        s[k].points = pts[k];
        s[k].weights = w;
    }
    if (kerf_curve_from_beziers(4, s, 1, NULL, &circle, NULL) != KERF_OK) return 1;
    for (it = 0; it < 2000; ++it) {
        double t = uniform() * 2 * KERF_PI, r = it % 2 ? R + h : R - h, q[2];
        q[0] = r * cos(t);
        q[1] = r * sin(t);
        if (kerf__winding(circle, q) != (it % 2 ? 0 : 1)) ++bad;
    }
    if (bad) printf("winding: %d of 2000 points 1e-3 from a circle of radius 500 on the wrong side\n", bad);
    kerf_curve_free(circle);
    return bad;
}

int main(void)
{
    int fails = test_boxtree() + test_line_arc() + test_poly_arc() + test_same_circle() + test_nesting() +
                test_winding_circle();
    if (!fails) printf("internal: all passed\n");
    return fails != 0;
}
