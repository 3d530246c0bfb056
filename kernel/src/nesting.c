/*
 * nesting.c - whether a point or a loop lies inside a closed chain.
 *
 * The nesting of a region's loops (which is a hole of which) and the roles
 * of crossing loops (input_union, trim/union.c) ask whether one loop lies
 * inside another.  For loops that do not cross, three points decide
 * (trim/region.c, nested_in).  A loop that crosses another by less than the tolerance -- a
 * slit drawn from a corner of a hole, its last stretch running along the
 * hole's edge at an angle of a fraction of a degree, out of it by 0.2 tol --
 * lies inside it within tol, and nests as if it did not cross
 * (docs/algorithms/trimming.md, "Crossing input loops").
 */
#include <string.h>

#include "internal.h"

/* Points tested on each piece of a loop between its crossings:
 * k / (KERF_NEST_PIECE + 1), k = 1 .. KERF_NEST_PIECE (a piece outside by
 * more than tol along a stretch shorter than the piece's eighth would pass:
 * such a stretch is a corner, whose sides cross the other loop there too and
 * are cut into pieces of their own). */
#define KERF_NEST_PIECE 7

/* Halvings of a piece whose control box still holds q before its chord
 * decides (winding): 2^-40 of the segment, far below any tolerance. */
#define KERF_WIND_DEPTH 40

/* Signed crossings of the ray from q towards +x by the chord a -> b (upward
 * +1, downward -1; the half-open rule: a point at q's height counts as
 * below, so a vertex on the ray counts once). */
static int chord_crossing(const double *a, const double *b, const double *q)
{
    double c = (b[0] - a[0]) * (q[1] - a[1]) - (q[0] - a[0]) * (b[1] - a[1]);
    if (a[1] <= q[1]) return b[1] > q[1] && c > 0 ? 1 : 0;
    return b[1] <= q[1] && c < 0 ? -1 : 0;
}

/* Signed crossings of that ray by the Bezier piece of degree n whose
 * homogeneous control points are H (x w, y w, w each; w > 0, so the piece
 * lies in the hull of its points).  A piece whose box lies left of q, or
 * above or below the ray, meets it nowhere; one wholly right of q crosses
 * it as often as any path between its ends (up(end) - up(start), which is
 * exact); one whose box holds q is halved until it does not, or its chord
 * decides at the depth limit. */
static int piece_crossings(size_t n, const double *H, const double *q, int depth)
{
    double lo[2] = { HUGE_VAL, HUGE_VAL }, hi[2] = { -HUGE_VAL, -HUGE_VAL }, a[2], b[2];
    double L[3 * (KERF_MAX_DEGREE + 1)], R[3 * (KERF_MAX_DEGREE + 1)];
    size_t i, k;
    for (i = 0; i <= n; ++i) {
        double x = H[3 * i] / H[3 * i + 2], y = H[3 * i + 1] / H[3 * i + 2];
        lo[0] = fmin(lo[0], x);
        lo[1] = fmin(lo[1], y);
        hi[0] = fmax(hi[0], x);
        hi[1] = fmax(hi[1], y);
    }
    a[0] = H[0] / H[2];
    a[1] = H[1] / H[2];
    b[0] = H[3 * n] / H[3 * n + 2];
    b[1] = H[3 * n + 1] / H[3 * n + 2];
    if (hi[0] < q[0] || lo[1] > q[1] || hi[1] <= q[1]) return 0;
    if (lo[0] > q[0]) return (b[1] > q[1]) - (a[1] > q[1]);
    if (depth == 0) return chord_crossing(a, b, q);
    /* de Casteljau at 1/2 on the homogeneous points: L the first half's,
     * R (in place) the second's */
    memcpy(R, H, 3 * (n + 1) * sizeof(double));
    for (k = 0; k <= n; ++k) {
        L[3 * k] = R[0];
        L[3 * k + 1] = R[1];
        L[3 * k + 2] = R[2];
        for (i = 0; i + k < n; ++i) {
            R[3 * i] = 0.5 * (R[3 * i] + R[3 * i + 3]);
            R[3 * i + 1] = 0.5 * (R[3 * i + 1] + R[3 * i + 4]);
            R[3 * i + 2] = 0.5 * (R[3 * i + 2] + R[3 * i + 5]);
        }
    }
    return piece_crossings(n, L, q, depth - 1) + piece_crossings(n, R, q, depth - 1);
}

int kerf__winding(const kerf_curve *c, const double *q)
{
    size_t i, k, n = kerf_curve_segment_count(c);
    int w = 0;
    double first[2], prev[2], H[3 * (KERF_MAX_DEGREE + 1)];
    kerf_bezier s;
    for (i = 0; i < n; ++i) {
        kerf_curve_segment(c, i, &s, NULL, NULL, NULL);
        for (k = 0; k <= s.degree; ++k) {
            double wk = s.weights ? s.weights[k] : 1.0;
            H[3 * k] = wk * s.points[2 * k];
            H[3 * k + 1] = wk * s.points[2 * k + 1];
            H[3 * k + 2] = wk;
        }
        /* a rounding gap at the joint before it, as a chord */
        if (i == 0) {
            first[0] = s.points[0];
            first[1] = s.points[1];
        } else {
            w += chord_crossing(prev, s.points, q);
        }
        w += piece_crossings(s.degree, H, q, KERF_WIND_DEPTH);
        prev[0] = s.points[2 * s.degree];
        prev[1] = s.points[2 * s.degree + 1];
    }
    if (n > 0) w += chord_crossing(prev, first, q);
    return w;
}

/* Whether q lies within r of closed chain c (segments whose control
 * polygon's box is farther than r are skipped). */
static int near_chain(const kerf_curve *c, const double *q, double r)
{
    size_t i, n = kerf_curve_segment_count(c);
    for (i = 0; i < n; ++i) {
        kerf_bezier s;
        double lo[2], hi[2], dist = HUGE_VAL;
        kerf_curve_segment(c, i, &s, NULL, NULL, NULL);
        kerf_bezier_bbox_hull(&s, lo, hi, NULL);
        if (q[0] < lo[0] - r || q[0] > hi[0] + r || q[1] < lo[1] - r || q[1] > hi[1] + r) continue;
        if (kerf_bezier_nearest(&s, q, NULL, NULL, &dist, NULL) == KERF_OK && dist <= r) return 1;
    }
    return 0;
}

double kerf__chain_locate(const kerf_curve *c, double t, kerf_bezier *s)
{
    double a = 0, b = 1;
    kerf_curve_segment(c, kerf__curve_locate(c, t), s, &a, &b, NULL);
    t = b > a ? (t - a) / (b - a) : 0.0;
    return t < 0 ? 0.0 : (t > 1 ? 1.0 : t);
}

/* The point of chain c at chain parameter t. */
static void chain_point(const kerf_curve *c, double t, double *p)
{
    kerf_bezier s;
    double u = kerf__chain_locate(c, t, &s);
    kerf__eval_point(&s, u, p);
}

int kerf__loop_within(const kerf_curve *inner, const double *cuts, size_t ncuts, const kerf_curve *outer,
                      double tol)
{
    kerf_bezier s;
    double t0, t1, period;
    size_t k, m, n = kerf_curve_segment_count(inner), pieces = ncuts ? ncuts : 1;
    kerf_curve_segment(inner, 0, &s, &t0, NULL, NULL);
    kerf_curve_segment(inner, n - 1, &s, NULL, &t1, NULL);
    period = t1 - t0;
    for (k = 0; k < pieces; ++k) {
        double pa = ncuts ? cuts[k] : t0, pb = ncuts ? cuts[(k + 1) % ncuts] : t1;
        double len = ncuts <= 1 ? period : (pb > pa ? pb - pa : pb + period - pa);
        for (m = 1; m <= KERF_NEST_PIECE; ++m) {
            double t = pa + len * (double)m / (KERF_NEST_PIECE + 1), p[2];
            if (t > t1) t -= period;
            chain_point(inner, t, p);
            if (kerf__winding(outer, p) == 0 && !near_chain(outer, p, tol)) return 0;
        }
    }
    return 1;
}
