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
#include "internal.h"

/* Points tested on each piece of a loop between its crossings:
 * k / (KERF_NEST_PIECE + 1), k = 1 .. KERF_NEST_PIECE (a piece outside by
 * more than tol along a stretch shorter than the piece's eighth would pass:
 * such a stretch is a corner, whose sides cross the other loop there too and
 * are cut into pieces of their own). */
#define KERF_NEST_PIECE 7

int kerf__winding(const kerf_curve *c, const double *q)
{
    size_t i, n = kerf_curve_segment_count(c);
    int j, w = 0;
    double prev[2], first[2];
    kerf_bezier s;
    kerf_curve_segment(c, 0, &s, NULL, NULL, NULL);
    kerf__eval_point(&s, 0.0, prev);
    first[0] = prev[0];
    first[1] = prev[1];
    for (i = 0; i < n; ++i) {
        kerf_curve_segment(c, i, &s, NULL, NULL, NULL);
        for (j = 1; j <= KERF_NEST_SAMPLES; ++j) {
            double p[2];
            if (i + 1 == n && j == KERF_NEST_SAMPLES) {
                p[0] = first[0];
                p[1] = first[1];
            } else {
                kerf__eval_point(&s, (double)j / KERF_NEST_SAMPLES, p);
            }
            if (prev[1] <= q[1]) {
                if (p[1] > q[1] && (p[0] - prev[0]) * (q[1] - prev[1]) - (q[0] - prev[0]) * (p[1] - prev[1]) > 0) ++w;
            } else if (p[1] <= q[1] &&
                       (p[0] - prev[0]) * (q[1] - prev[1]) - (q[0] - prev[0]) * (p[1] - prev[1]) < 0) {
                --w;
            }
            prev[0] = p[0];
            prev[1] = p[1];
        }
    }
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
