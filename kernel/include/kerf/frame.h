/*
 * kerf/frame.h - differential geometry of curves: Frenet data, arc length,
 * nearest point.  Planar (dim 2) and spatial (dim 3).
 *
 * Planar: tangent t = r'/|r'|, normal n = (t.y, -t.x) (right of travel),
 * signed curvature k = (x'y'' - y'x'')/|r'|^3, dk/ds its arc-length derivative.
 * Spatial: principal normal, unsigned curvature |r' x r''|/|r'|^3.
 * Unused third components are 0 in 2-D.
 */
#ifndef KERF_FRAME_H
#define KERF_FRAME_H

#include "kerf/common.h"
#include "kerf/bezier.h"
#include "kerf/bspline.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Local frame of a curve at one parameter. */
typedef struct kerf_frame {
    double point[3];     /**< r(t) */
    double tangent[3];   /**< unit tangent */
    double normal[3];    /**< unit normal (2-D: kerf convention; 3-D: principal, 0 where k = 0) */
    double speed;        /**< |r'(t)| */
    double curvature;    /**< signed in 2-D, >= 0 in 3-D */
    double dcurvature;   /**< dk/ds (arc-length derivative) */
} kerf_frame;

/**
 * Frame at t.  KERF_ERR_INVALID if dim is not 2 or 3; KERF_ERR_DEGENERATE if
 * r'(t) = 0 exactly (no tangent).
 */
KERF_API kerf_status kerf_bezier_frame(const kerf_bezier *curve, double t, kerf_frame *out,
                                       kerf_report *report);
KERF_API kerf_status kerf_bspline_frame(const kerf_bspline *spline, double t, kerf_frame *out,
                                        kerf_report *report);

/**
 * Arc length over [a, b] (a <= b, both in the domain) by adaptive Gauss–
 * Legendre quadrature (8 nodes per interval, bisection until two halves agree
 * with the whole within tol, absolute).  Any dim.  KERF_WARN_TOLERANCE if the
 * recursion depth limit (KERF_LENGTH_MAX_DEPTH) or the bisection count per
 * segment (4096 for a cubic, fewer for higher degrees) stopped refinement somewhere;
 * report.residual holds the estimated error.
 */
#define KERF_LENGTH_MAX_DEPTH 40
KERF_API kerf_status kerf_bezier_length(const kerf_bezier *curve, double a, double b, double tol,
                                        double *length, kerf_report *report);
KERF_API kerf_status kerf_bspline_length(const kerf_bspline *spline, double a, double b,
                                         double tol, double *length, kerf_report *report);

/**
 * Nearest point of the curve to query (dim doubles): the global minimum of
 * |r(t) - q| over the whole domain, from all real roots of the polynomial
 * numerator of (r(t) - q) . r'(t) (kerf_bernstein_roots) and the end points.
 * Outputs (each may be NULL): *t, point (dim doubles), *distance.
 * Where several points are nearest within rounding (a circle seen from its
 * centre), any one of them is returned.
 */
KERF_API kerf_status kerf_bezier_nearest(const kerf_bezier *curve, const double *query,
                                         double *t, double *point, double *distance,
                                         kerf_report *report);
KERF_API kerf_status kerf_bspline_nearest(const kerf_bspline *spline, const double *query,
                                          double *t, double *point, double *distance,
                                          kerf_report *report);

#ifdef __cplusplus
}
#endif

#endif /* KERF_FRAME_H */
