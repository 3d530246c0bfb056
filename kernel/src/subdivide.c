/*
 * subdivide.c - de Casteljau subdivision of Bézier segments: split at t and
 * extraction of the sub-segment over [a, b].
 *
 * Method: the de Casteljau triangle at t gives both halves' control points
 * (its left and right edges).  The sub-segment over [a, b] is the left part of
 * the split at b, split again at a/b.  Rational segments are split in
 * homogeneous coordinates.  Reference: Farin, Curves and Surfaces for CAGD, 4.6.
 */
#include "internal.h"

kerf_status kerf_bezier_split(const kerf_bezier *curve, double t, double *left_points,
                              double *left_weights, double *right_points, double *right_weights,
                              kerf_report *report)
{
    double h[KERF_SEG_DOUBLES], l[KERF_SEG_DOUBLES], r[KERF_SEG_DOUBLES];
    size_t stride, n;
    int rational;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bezier(curve, 1, report));
    KERF_TRY(kerf__check_param(t, 0.0, 1.0, 2, 0, report));
    rational = curve->weights != NULL;
    KERF_TRY(kerf__check_ptr(left_points, 3, "left_points", report));
    if (rational) KERF_TRY(kerf__check_ptr(left_weights, 4, "left_weights", report));
    KERF_TRY(kerf__check_ptr(right_points, 5, "right_points", report));
    if (rational) KERF_TRY(kerf__check_ptr(right_weights, 6, "right_weights", report));
    n = curve->degree;
    stride = kerf__pack(curve, h);
    kerf__split_rows(n, stride, h, t, l, r);
    kerf__unpack(n + 1, curve->dim, rational, l, left_points, left_weights);
    kerf__unpack(n + 1, curve->dim, rational, r, right_points, right_weights);
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_bezier_subsegment(const kerf_bezier *curve, double a, double b,
                                   double *out_points, double *out_weights, kerf_report *report)
{
    double h[KERF_SEG_DOUBLES], l[KERF_SEG_DOUBLES], r[KERF_SEG_DOUBLES];
    size_t stride, n;
    int rational;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bezier(curve, 1, report));
    KERF_TRY(kerf__check_param(a, 0.0, 1.0, 2, 0, report));
    KERF_TRY(kerf__check_param(b, 0.0, 1.0, 3, 1, report));
    if (!(a < b))
        return kerf__fail(report, KERF_ERR_DOMAIN, 3, 1,
                          "sub-segment needs a < b (a = %.17g, b = %.17g)", a, b);
    rational = curve->weights != NULL;
    KERF_TRY(kerf__check_ptr(out_points, 4, "out_points", report));
    if (rational) KERF_TRY(kerf__check_ptr(out_weights, 5, "out_weights", report));
    n = curve->degree;
    stride = kerf__pack(curve, h);
    if (b < 1.0) {
        kerf__split_rows(n, stride, h, b, l, r);
    } else {
        size_t i;
        for (i = 0; i < (n + 1) * stride; ++i) l[i] = h[i];
    }
    if (a > 0.0) {
        kerf__split_rows(n, stride, l, a / b, h, r);
        kerf__unpack(n + 1, curve->dim, rational, r, out_points, out_weights);
    } else {
        kerf__unpack(n + 1, curve->dim, rational, l, out_points, out_weights);
    }
    return kerf__done(report, KERF_OK);
}
