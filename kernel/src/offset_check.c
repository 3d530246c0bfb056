/*
 * offset_check.c - the independent checker (kerf_curve_offset_error): the
 * two-sided distance between an offset approximation and the exact offset
 * by dense sampling and global nearest points, sharing nothing with the
 * driver's own measure (offset_error.c) but the exact offset's evaluation.
 */
#include <float.h>
#include <string.h>

#include "offset_internal.h"


/* ---- the independent checker ------------------------------------------------ */

double kerf__curves_distance(const kerf_curve *const *curves, size_t count, const double *q)
{
    size_t i, k;
    double best = HUGE_VAL;
    for (i = 0; i < count; ++i) {
        size_t n = kerf_curve_segment_count(curves[i]);
        for (k = 0; k < n; ++k) {
            kerf_bezier s;
            double lo[2], hi[2], dx, dy, dist;
            kerf_curve_segment(curves[i], k, &s, NULL, NULL, NULL);
            kerf_bezier_bbox_hull(&s, lo, hi, NULL);
            dx = fmax(0.0, fmax(lo[0] - q[0], q[0] - hi[0]));
            dy = fmax(0.0, fmax(lo[1] - q[1], q[1] - hi[1]));
            if (hypot(dx, dy) >= best) continue; /* the box is farther than the best so far */
            if (kerf_bezier_nearest(&s, q, NULL, NULL, &dist, NULL) == KERF_OK && dist < best) best = dist;
        }
    }
    return best;
}

static double chain_distance(const kerf_curve *c, const double *q)
{
    return kerf__curves_distance(&c, 1, q);
}

kerf_status kerf_curve_offset_error(const kerf_curve *curve, double d, const kerf_curve *offset,
                                    uint32_t samples, double *error, kerf_report *report)
{
    size_t k, n, m;
    uint32_t j;
    double worst = 0.0;
    KERF_BEGIN(report);
    KERF_TRY(kerf__off_check_planar(curve, 1, report));
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    KERF_TRY(kerf__off_check_planar(offset, 3, report));
    if (samples < 1) return kerf__fail(report, KERF_ERR_INVALID, 4, -1, "samples must be at least 1");
    KERF_TRY(kerf__check_ptr(error, 5, "error", report));
    n = kerf_curve_segment_count(curve);
    m = kerf_curve_segment_count(offset);
    /* output -> progenitor: | distance to the source segment - |d| | */
    for (k = 0; k < m; ++k) {
        kerf_bezier s, src;
        double a, b, u, mid;
        size_t i;
        kerf_curve_segment(offset, k, &s, &a, &b, NULL);
        mid = 0.5 * (a + b);
        if (kerf__off_locate(curve, mid, &i, &u, NULL) != KERF_OK)
            return kerf__fail(report, KERF_ERR_DOMAIN, 3, (long long)k,
                              "offset segment %zu lies outside the input's parameter range", k);
        kerf_curve_segment(curve, i, &src, NULL, NULL, NULL);
        for (j = 0; j <= samples; ++j) {
            double q[2], dist;
            kerf_bezier_eval(&s, (double)j / samples, q, NULL);
            kerf_bezier_nearest(&src, q, NULL, NULL, &dist, NULL);
            worst = fmax(worst, fabs(dist - fabs(d)));
        }
    }
    /* exact offset -> output: global distance to the output chain */
    for (k = 0; k < n; ++k) {
        kerf_bezier s;
        kerf__prog P;
        kerf_curve_segment(curve, k, &s, NULL, NULL, NULL);
        kerf__prog_init(&P, &s, d);
        for (j = 0; j <= samples; ++j) {
            kerf__odata o;
            kerf__offset_data(&P, (double)j / samples, &o);
            worst = fmax(worst, chain_distance(offset, o.p));
        }
    }
    *error = worst;
    return kerf__done(report, KERF_OK);
}
