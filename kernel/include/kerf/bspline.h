/*
 * kerf/bspline.h - B-spline and NURBS curves, clamped, unclamped and periodic.
 *
 * A spline is described by a non-owning view, kerf_bspline.  Two knot layouts:
 *
 *  - periodic == 0: count control points, count + degree + 1 non-decreasing
 *    knots u[0..count+degree].  The domain is [u[degree], u[count]].  Interior
 *    knots may have multiplicity up to degree; the knots at the domain ends up
 *    to degree + 1 (clamped).  Unclamped ends are allowed.
 *  - periodic != 0: count distinct control points (the last is NOT a copy of
 *    the first), count + 1 non-decreasing knots u[0..count] with u[count] >
 *    u[0]: one period T = u[count] - u[0] of the flat knot sequence.  The knot
 *    sequence is extended by u[i + count] = u[i] + T and the points by
 *    P[i + count] = P[i]; the curve is the open spline with the count + p
 *    points P[0..count-1], P[0..p-1] on the knots u[-p..count+p] (the
 *    "wrapped" form other tools write): the span [u[k], u[k+1]] is governed
 *    by P[k..k+p].  The domain is [u[0], u[count]], and parameters outside it
 *    are reduced modulo T.
 *
 * In both layouts count >= degree + 1, degree in 1..KERF_MAX_DEGREE.
 * Functions validate as kerf_bezier's do, plus:
 *   KERF_ERR_KNOTS   knots decrease (report.index = first offending knot), a
 *                    multiplicity is too high, or the domain is empty
 *   KERF_ERR_DOMAIN  a parameter outside the domain (non-periodic only)
 */
#ifndef KERF_BSPLINE_H
#define KERF_BSPLINE_H

#include "kerf/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Non-owning view of a B-spline / NURBS curve. */
typedef struct kerf_bspline {
    size_t degree;          /**< polynomial degree p, 1..KERF_MAX_DEGREE */
    size_t dim;             /**< coordinates per point, 1..KERF_MAX_DIM */
    size_t count;           /**< number of control points, >= p + 1 */
    const double *points;   /**< count*dim doubles, row-major */
    const double *weights;  /**< count positive weights, or NULL (integral) */
    size_t knot_count;      /**< count + p + 1, or count + 1 when periodic */
    const double *knots;    /**< knot_count non-decreasing values */
    int32_t periodic;       /**< 0: open (clamped or not); nonzero: periodic */
} kerf_bspline;

/** Parameter domain [lo, hi] of a valid spline. */
KERF_API kerf_status kerf_bspline_domain(const kerf_bspline *spline, double *lo, double *hi,
                                         kerf_report *report);

/** Point at t by de Boor's algorithm (homogeneous for NURBS).  out: dim doubles. */
KERF_API kerf_status kerf_bspline_eval(const kerf_bspline *spline, double t, double *out,
                                       kerf_report *report);

/**
 * Derivatives of order 0..order at t (right-hand derivatives at a knot; at the
 * domain end, left-hand).  out: (order+1)*dim doubles.
 */
KERF_API kerf_status kerf_bspline_deriv(const kerf_bspline *spline, size_t order, double t,
                                        double *out, kerf_report *report);

/**
 * Insert knot u `times` times (Boehm's algorithm, homogeneous for NURBS).
 * The curve is unchanged.  The result keeps the layout of the input:
 * out_points: (count+times)*dim; out_weights: count+times (rational only,
 * else may be NULL); out_knots: knot_count+times.  For a periodic spline u is
 * reduced modulo the period.  KERF_ERR_KNOTS if the multiplicity of u would
 * exceed the degree; KERF_ERR_DOMAIN if u is outside the domain (open only).
 */
KERF_API kerf_status kerf_bspline_insert_knot(const kerf_bspline *spline, double u, size_t times,
                                              double *out_points, double *out_weights,
                                              double *out_knots, kerf_report *report);

#ifdef __cplusplus
}
#endif

#endif /* KERF_BSPLINE_H */
