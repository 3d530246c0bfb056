/*
 * trim/evolute.c - the evolute pieces: where a segment's offset turns back (1
 * + d k < 0) next to a miter or bevel corner, the band's edge is its evolute.
 *
 * Takes an input segment and d; gives raw.c the evolute's pieces where the
 * speed factor is negative (trimming.md, "The evolute").
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "trim_internal.h"
#include "offset_internal.h"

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
        kerf__trim_piece_init(&t, buf);
        t.degree = m;
        t.rational = 1;
        t.kind = PIECE_EVOLUTE;
        for (k = 0; k <= m; ++k) {
            double w = h[3 * k + 2];
            t.pts[2 * k] = h[3 * k] / w;
            t.pts[2 * k + 1] = h[3 * k + 1] / w;
            t.w[k] = fabs(w);
        }
        kerf__trim_pbox(&t);
        return kerf__trim_plist_push(l, &t);
    }
    if (depth == 0) return 0; /* the weight vanishes in there: left out */
    kerf__split_rows(m, 3, h, 0.5, left, right);
    return push_rows(l, m, left, depth - 1) || push_rows(l, m, right, depth - 1) ? -1 : 0;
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
int kerf__trim_push_evolute(plist *l, const kerf_bezier *s, double d)
{
    double h[3 * (KERF_MAX_DEGREE + 1)], lo[3 * (KERF_MAX_DEGREE + 1)], hi[3 * (KERF_MAX_DEGREE + 1)];
    double cut[KERF_OFF_CUSPS_MAX + 2];
    size_t m, nc, k;
    kerf__prog P;
    if (!kerf__trim_has_evolute(s)) return 0;
    m = evolute_rows(s, h);
    if (s->weights && rows_one_point(m, h, seg_size(s))) return 0;
    /* the stretches: between the offset's cusps (where 1 + d k changes
     * sign, the driver's cusp search: roots of its polynomial), each
     * negative where its middle is */
    kerf__prog_init(&P, s, d);
    cut[0] = 0.0;
    nc = 1 + kerf__off_segment_cusps(&P, cut + 1, KERF_OFF_CUSPS_MAX);
    cut[nc++] = 1.0;
    for (k = 0; k + 1 < nc; ++k) {
        double a = cut[k], b = cut[k + 1];
        if (!(b > a) || !(kerf__trim_speed_factor(s, d, 0.5 * (a + b)) < 0)) continue;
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
