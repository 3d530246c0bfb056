/*
 * area.c - the signed area a closed planar chain bounds:
 * (1/2) int (x y' - y x') dt over its segments, exactly (Bernstein
 * products) over integral segments, by Gauss-Legendre quadrature over
 * rational ones.  Used by kerf_curve_area and by trimming's nesting,
 * orientation and sliver tests.
 */
#include <math.h>

#include "internal.h"

static const double GLX[4] = { 0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363 };
static const double GLW[4] = { 0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763 };

/* (1/2) int (x y' - y x') dt of an integral planar segment, exactly, with x
 * and y taken from the origin o: with y' = n sum_j (y_{j+1} - y_j) B_j^{n-1}
 * and int B_i^n B_j^{n-1} = C(n,i) C(n-1,j) / (2n C(2n-1,i+j)). */
static double poly_area(const kerf_bezier *s, const double o[2])
{
    size_t n = s->degree, i, j;
    const double *P = s->points;
    double area = 0.0, bn[KERF_MAX_DEGREE + 1], bn1[KERF_MAX_DEGREE + 1], b2[2 * KERF_MAX_DEGREE + 1];
    kerf__binom_row(n, bn);
    kerf__binom_row(n - 1, bn1);
    kerf__binom_row(2 * n - 1, b2);
    for (i = 0; i <= n; ++i)
        for (j = 0; j < n; ++j) {
            double I = bn[i] * bn1[j] / (2.0 * (double)n * b2[i + j]);
            double dx = P[2 * j + 2] - P[2 * j], dy = P[2 * j + 3] - P[2 * j + 1];
            area += 0.5 * (double)n * I * ((P[2 * i] - o[0]) * dy - (P[2 * i + 1] - o[1]) * dx);
        }
    return area;
}

/* The signed area of closed c, its coordinates taken from its first point:
 * the area does not depend on the origin, and a small loop far from (0, 0)
 * would otherwise get the rounding of x y' - y x' at its distance (a loop
 * 1e-10 across at 7.5 from the origin got an area of 1e-16, not 1e-21). */
double kerf__curve_area(const kerf_curve *c)
{
    size_t i, n = kerf_curve_segment_count(c);
    double area = 0.0, o[2] = { 0.0, 0.0 };
    for (i = 0; i < n; ++i) {
        kerf_bezier s;
        int k, q;
        kerf_curve_segment(c, i, &s, NULL, NULL, NULL);
        if (i == 0) o[0] = s.points[0], o[1] = s.points[1];
        if (s.degree < 1) continue;
        if (!s.weights) {
            area += poly_area(&s, o);
            continue;
        }
        {
            /* rational: with A = (w x, w y) homogeneous, x y' - y x' =
             * (A_x A_y' - A_y A_x') / w^2, a polynomial of degree 2n - 1
             * (Bernstein products) over w^2, by Gauss-Legendre quadrature */
            size_t m = s.degree, j;
            double ax[KERF_MAX_DEGREE + 1], ay[KERF_MAX_DEGREE + 1], dax[KERF_MAX_DEGREE], day[KERF_MAX_DEGREE];
            double p1[2 * KERF_MAX_DEGREE], p2[2 * KERF_MAX_DEGREE];
            for (j = 0; j <= m; ++j) {
                ax[j] = s.weights[j] * (s.points[2 * j] - o[0]);
                ay[j] = s.weights[j] * (s.points[2 * j + 1] - o[1]);
            }
            for (j = 0; j < m; ++j) {
                dax[j] = (double)m * (ax[j + 1] - ax[j]);
                day[j] = (double)m * (ay[j + 1] - ay[j]);
            }
            kerf__bern_mul(m, ax, m - 1, day, p1);
            kerf__bern_mul(m, ay, m - 1, dax, p2);
            for (j = 0; j < 2 * m; ++j) p1[j] -= p2[j];
            for (q = 0; q < 4; ++q) {
                double a = q / 4.0, b = (q + 1) / 4.0, mid = 0.5 * (a + b), h = 0.5 * (b - a);
                for (k = 0; k < 8; ++k) {
                    double x = k < 4 ? mid - h * GLX[k] : mid + h * GLX[k - 4], gw = GLW[k % 4], num, w;
                    kerf__decasteljau(2 * m - 1, 1, p1, x, &num);
                    kerf__decasteljau(m, 1, s.weights, x, &w);
                    area += 0.5 * gw * h * num / (w * w);
                }
            }
        }
    }
    return area;
}

kerf_status kerf_curve_area(const kerf_curve *curve, double *area, kerf_report *report)
{
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(curve, 1, "curve", report));
    KERF_TRY(kerf__check_ptr(area, 2, "area", report));
    *area = 0.0;
    if (kerf_curve_dim(curve) != 2) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "area: the curve must be planar");
    if (!kerf_curve_is_closed(curve)) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "area: the curve must be closed");
    *area = kerf__curve_area(curve);
    return kerf__done(report, KERF_OK);
}
