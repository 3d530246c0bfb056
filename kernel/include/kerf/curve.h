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
 * Signed area a closed planar chain bounds (counter-clockwise > 0, y up):
 * the integral of (x y' - y x')/2, exact (closed form) over integral
 * segments, by Gauss-Legendre quadrature over rational ones; a figure
 * eight gives the sum of its lobes' signed areas.  *area receives 0 on
 * failure.
 *   KERF_ERR_INVALID  the curve is open or not planar (dim != 2)
 */
KERF_API kerf_status kerf_curve_area(const kerf_curve *curve, double *area, kerf_report *report);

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

/** Continuity classes of a joint (kerf_curve_continuity). */
enum {
    KERF_GAP = -1, /**< the end points are farther apart than tol */
    KERF_G0 = 0,   /**< positions agree */
    KERF_G1 = 1,   /**< and the unit tangents (angle <= angle_tol) */
    KERF_G2 = 2    /**< and the curvatures (|k1 - k2| <= angle_tol max(|k1|, |k2|, 1/size)) */
};

/**
 * Geometric continuity at joint i (between segment i and i+1; for a closed
 * chain joint count-1 is between the last and the first segment).  tol: the
 * largest gap (absolute); angle_tol: the largest tangent angle in radians,
 * also the relative curvature tolerance.  *g receives a KERF_G* class.
 * Planar and spatial chains (curvature is compared unsigned in 3-D).
 */
KERF_API kerf_status kerf_curve_continuity(const kerf_curve *curve, size_t joint, double tol,
                                           double angle_tol, int32_t *g, kerf_report *report);

/**
 * The chain as one clamped NURBS whose knot multiplicities match its
 * continuity: like kerf_curve_to_bspline, but every G1 joint (angle within
 * angle_tol) whose control points allow it gets multiplicity p - 1 instead of
 * p: the segments' parameter intervals are rescaled so that the joint becomes
 * C1 (h_{i+1}/h_i = |first leg of i+1| / |last leg of i|), and the joint
 * control point is removed (knot removal), which is exact for a C1 joint and
 * checked to move the curve by at most tol.  Rational chains qualify where
 * their homogeneous legs are parallel.  The shape is kept, the
 * parametrisation is not (knots run from 0 to the sum of the rescaled
 * intervals).  Buffers sized by kerf_curve_bspline_size (an upper bound);
 * *count and *knot_count receive what was written.  Degree 1 chains keep
 * multiplicity 1 (= p).  Errors as kerf_curve_to_bspline.
 */
KERF_API kerf_status kerf_curve_to_nurbs(const kerf_curve *curve, double tol, double angle_tol,
                                         double *out_points, double *out_weights, double *out_knots,
                                         size_t *count, size_t *knot_count, kerf_report *report);

#ifdef __cplusplus
}
#endif

#endif /* KERF_CURVE_H */
