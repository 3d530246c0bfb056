/*
 * kerf/curve.h - chains of rational Bézier segments (the opaque kerf_curve).
 *
 * A kerf_curve owns a sequence of Bézier segments of one dimension, each with
 * its own degree, open or closed.  Segment i covers the parameter interval
 * [param[i], param[i+1]] of the curve it came from (the knot span for a
 * B-spline, [i, i+1] for segments given one by one).  A curve is created by
 * kerf_curve_from_beziers or kerf_curve_from_bspline, which copy their input,
 * and released with kerf_curve_free; the caller owns the handle.  A const
 * curve may be read from several threads at once.
 */
#ifndef KERF_CURVE_H
#define KERF_CURVE_H

#include "kerf/common.h"
#include "kerf/bezier.h"
#include "kerf/bspline.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct kerf_curve kerf_curve;

/**
 * A chain from count segments (copied).  All segments must share dim;
 * consecutive segments should share end points (not checked: a gap is
 * reported by kerf_curve_to_bspline).  closed != 0 marks a closed chain.
 * alloc: optional allocator, kept by the curve for its own release.
 * On success *out receives a new curve the caller frees with kerf_curve_free;
 * on error *out is set to NULL.
 *   KERF_ERR_INVALID  count == 0, dims differ (report.index = segment)
 *   plus each segment's validation errors (report.index = segment)
 */
KERF_API kerf_status kerf_curve_from_beziers(size_t count, const kerf_bezier *segments,
                                             int closed, const kerf_allocator *alloc,
                                             kerf_curve **out, kerf_report *report);

/**
 * The piecewise Bézier form of a B-spline / NURBS: each non-empty knot span
 * becomes one segment of degree p (its control points are the blossom values,
 * the same as raising every knot to multiplicity p by insertion).  A periodic spline gives a closed
 * chain.  Same ownership and errors as kerf_curve_from_beziers, plus the
 * spline's validation errors.
 */
KERF_API kerf_status kerf_curve_from_bspline(const kerf_bspline *spline,
                                             const kerf_allocator *alloc,
                                             kerf_curve **out, kerf_report *report);

/**
 * Replace the parameter breaks of a curve: params holds segment count + 1
 * strictly increasing finite values; segment i then covers [params[i],
 * params[i+1]].  On error the curve is unchanged.
 *   KERF_ERR_NULL, KERF_ERR_NONFINITE, KERF_ERR_KNOTS (not increasing;
 *   report.index = the first offending break)
 */
KERF_API kerf_status kerf_curve_set_params(kerf_curve *curve, const double *params,
                                           kerf_report *report);

/** Release a curve; NULL is ignored. */
KERF_API void kerf_curve_free(kerf_curve *curve);

/** Number of segments (0 for NULL). */
KERF_API size_t kerf_curve_segment_count(const kerf_curve *curve);
/** Dimension of the points (0 for NULL). */
KERF_API size_t kerf_curve_dim(const kerf_curve *curve);
/** 1 if closed, 0 if open or NULL. */
KERF_API int kerf_curve_is_closed(const kerf_curve *curve);
/** Whether any segment is rational (0 for NULL). */
KERF_API int kerf_curve_is_rational(const kerf_curve *curve);

/**
 * View of segment i; the pointers stay valid until the curve is freed.
 * weights is NULL for an integral segment.  Optional a, b receive the
 * segment's parameter interval.  KERF_ERR_DOMAIN if i >= segment count.
 */
KERF_API kerf_status kerf_curve_segment(const kerf_curve *curve, size_t i, kerf_bezier *out,
                                        double *a, double *b, kerf_report *report);

/**
 * Sizes of the clamped B-spline that kerf_curve_to_bspline writes: degree
 * (the largest segment degree), control point count and knot count.
 */
KERF_API kerf_status kerf_curve_bspline_size(const kerf_curve *curve, size_t *degree,
                                             size_t *count, size_t *knot_count,
                                             kerf_report *report);

/**
 * The chain as one clamped (open) B-spline / NURBS: segments are elevated to
 * the common degree p, interior knots have multiplicity p and the ends p + 1,
 * knots are the segments' parameter intervals.  Rational segments have their
 * weights rescaled so that joint weights agree.  out_points: count*dim;
 * out_weights: count (written when the curve is rational, may be NULL
 * otherwise); out_knots: knot_count (see kerf_curve_bspline_size).
 * tol: the largest gap allowed between consecutive segments' end points
 * (absolute); a joint within it gets the average of the two end points.
 *   KERF_ERR_DEGENERATE  consecutive segments are farther apart than tol
 *                        (report.index = the first segment of the gap,
 *                        report.residual = the gap)
 */
KERF_API kerf_status kerf_curve_to_bspline(const kerf_curve *curve, double tol, double *out_points,
                                           double *out_weights, double *out_knots,
                                           kerf_report *report);

#ifdef __cplusplus
}
#endif

#endif /* KERF_CURVE_H */
