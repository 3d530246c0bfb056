/*
 * kerf/bezier.h - Bézier segments, integral and rational, any dimension.
 *
 * A segment is described by a non-owning view, kerf_bezier: degree n, dim,
 * points (double[n+1][dim], row-major) and weights (double[n+1], or NULL for
 * an integral segment).  The parameter domain is [0, 1].  Functions never
 * allocate; outputs go to caller buffers whose sizes are stated per function.
 *
 * Every function validates its input and, on error, writes nothing:
 *   KERF_ERR_NULL      a required pointer is NULL (report.argument names it)
 *   KERF_ERR_INVALID   degree > KERF_MAX_DEGREE, dim outside 1..KERF_MAX_DIM,
 *                      or another count out of range
 *   KERF_ERR_NONFINITE a coordinate, weight or parameter is NaN/inf
 *                      (report.index = offending control point / parameter)
 *   KERF_ERR_WEIGHT    a weight is <= 0 (report.index = control point)
 *   KERF_ERR_DOMAIN    a parameter outside [0, 1] (report.index = parameter)
 */
#ifndef KERF_BEZIER_H
#define KERF_BEZIER_H

#include "kerf/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Non-owning view of one Bézier segment. */
typedef struct kerf_bezier {
    size_t degree;          /**< polynomial degree n, 0..KERF_MAX_DEGREE */
    size_t dim;             /**< coordinates per point, 1..KERF_MAX_DIM */
    const double *points;   /**< (n+1)*dim doubles, row-major */
    const double *weights;  /**< n+1 positive weights, or NULL (integral) */
} kerf_bezier;

/**
 * Point at t in [0, 1] by de Casteljau's algorithm (homogeneous for rational).
 * out: dim doubles.
 */
KERF_API kerf_status kerf_bezier_eval(const kerf_bezier *curve, double t, double *out,
                                      kerf_report *report);

/**
 * Points at count parameters at once (the fast path).  ts: count values in
 * [0, 1]; out: count*dim doubles.  Uses a scaled Horner scheme in Bernstein
 * form (t/(1-t) for t < 1/2, (1-t)/t otherwise) whose rounding error is of the
 * order of de Casteljau's at O(n) cost per point; see docs/algorithms/bernstein.md.
 */
KERF_API kerf_status kerf_bezier_eval_many(const kerf_bezier *curve, size_t count,
                                           const double *ts, double *out,
                                           kerf_report *report);

/**
 * Derivatives of order 0..order at t (order <= KERF_MAX_DEGREE; derivatives
 * beyond the degree of an integral segment are zero).  out: (order+1)*dim
 * doubles, row k holding the k-th derivative.  Rational segments use the
 * Leibniz rule on the homogeneous derivatives.
 */
KERF_API kerf_status kerf_bezier_deriv(const kerf_bezier *curve, size_t order, double t,
                                       double *out, kerf_report *report);

/**
 * Control points of the derivative (hodograph) of an integral segment:
 * n*(P[i+1]-P[i]), degree n-1.  out: n*dim doubles (nothing for degree 0,
 * which has the zero hodograph: the call succeeds and writes nothing).
 * KERF_ERR_INVALID for a rational segment (its derivative is not a Bézier
 * segment of the same form).
 */
KERF_API kerf_status kerf_bezier_hodograph(const kerf_bezier *curve, double *out,
                                           kerf_report *report);

/**
 * Split at t in [0, 1] into [0, t] and [t, 1].  left_points/right_points:
 * (n+1)*dim doubles each; left_weights/right_weights: n+1 doubles each, used
 * only (and then required) for a rational segment, NULL otherwise allowed.
 * The weights of the halves are those de Casteljau's algorithm yields (not
 * renormalised).
 */
KERF_API kerf_status kerf_bezier_split(const kerf_bezier *curve, double t,
                                       double *left_points, double *left_weights,
                                       double *right_points, double *right_weights,
                                       kerf_report *report);

/**
 * The sub-segment over [a, b] with 0 <= a < b <= 1, reparametrised to [0, 1].
 * out_points: (n+1)*dim; out_weights: n+1 (rational only).
 */
KERF_API kerf_status kerf_bezier_subsegment(const kerf_bezier *curve, double a, double b,
                                            double *out_points, double *out_weights,
                                            kerf_report *report);

/**
 * Degree elevation by r >= 0 (n + r <= KERF_MAX_DEGREE): the same curve with
 * degree n + r.  out_points: (n+r+1)*dim; out_weights: n+r+1 (rational only).
 */
KERF_API kerf_status kerf_bezier_elevate(const kerf_bezier *curve, size_t r,
                                         double *out_points, double *out_weights,
                                         kerf_report *report);

/**
 * Degree reduction to degree m < n by constrained least squares: the m-degree
 * control points Q minimise || E Q - P ||_2 (E the elevation matrix from m to
 * n) subject to Q[0] = P[0] and Q[m] = P[n] (for m >= 1).  Rational segments
 * are reduced in homogeneous coordinates.  out_points: (m+1)*dim;
 * out_weights: m+1 (rational only).  report.residual receives max_i |(E Q)_i
 * - P_i|, which bounds the distance between the curves for an integral segment.
 * KERF_ERR_WEIGHT if a reduced weight comes out <= 0.
 */
KERF_API kerf_status kerf_bezier_reduce(const kerf_bezier *curve, size_t m,
                                        double *out_points, double *out_weights,
                                        kerf_report *report);

/**
 * Bounding box of the control points (for rational segments, of the points,
 * which contain the curve since weights are positive).  lo, hi: dim doubles.
 */
KERF_API kerf_status kerf_bezier_bbox_hull(const kerf_bezier *curve, double *lo, double *hi,
                                           kerf_report *report);

/**
 * Tight bounding box of the curve: end points and every interior extremum of
 * each coordinate (roots of the coordinate's derivative numerator, found by
 * kerf_bernstein_roots).  lo, hi: dim doubles.
 */
KERF_API kerf_status kerf_bezier_bbox(const kerf_bezier *curve, double *lo, double *hi,
                                      kerf_report *report);

/**
 * Bernstein basis values B_i^n(t), i = 0..n, at t in [0, 1].  out: n+1 doubles.
 */
KERF_API kerf_status kerf_bernstein_basis(size_t degree, double t, double *out,
                                          kerf_report *report);

#ifdef __cplusplus
}
#endif

#endif /* KERF_BEZIER_H */
