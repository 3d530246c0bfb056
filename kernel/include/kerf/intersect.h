/*
 * kerf/intersect.h - intersections of planar Bézier segments and chains, and
 * Lasser's angle criterion (seed 000; seed 002 13.11-13.14).
 *
 * Intersections are found by recursive subdivision with control-point box
 * pruning (a segment lies in the hull of its control points), candidates from
 * boxes smaller than tol, refined by Newton on A(s) - B(t) = 0 and merged when
 * they lie within tol of each other, so a tangential contact (where Newton
 * converges slowly and subdivision produces a cluster) is reported once.
 */
#ifndef KERF_INTERSECT_H
#define KERF_INTERSECT_H

#include "kerf/common.h"
#include "kerf/bezier.h"
#include "kerf/curve.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Lasser's criterion: the sum of the absolute exterior angles of the control
 * polygon (zero-length legs skipped).  If it is at most pi the segment cannot
 * intersect itself.  *angle_sum receives the sum; *simple (may be NULL)
 * receives 1 when the sum is <= pi.  Planar segments.
 */
KERF_API kerf_status kerf_bezier_lasser(const kerf_bezier *curve, double *angle_sum, int *simple,
                                        kerf_report *report);

/** One intersection: parameters on both curves and the point. */
typedef struct kerf_intersection {
    double s;        /**< parameter on the first curve (segment: [0,1]; chain: chain parameter) */
    double t;        /**< parameter on the second curve */
    double point[2]; /**< the intersection point (midpoint of both evaluations) */
    double distance; /**< |A(s) - B(t)| after refinement */
    int32_t tangential; /**< 1 where the tangents are parallel within 1e-6 (a touching contact) */
} kerf_intersection;

/**
 * All intersections of two planar segments within tol (absolute, the size of
 * the boxes at which subdivision stops and the merge distance).  out:
 * capacity entries, sorted by s; *count receives the number found.
 *   KERF_ERR_BUFFER     more than capacity (report.index = needed)
 *   KERF_ERR_INVALID    dim != 2 or tol <= 0
 */
KERF_API kerf_status kerf_bezier_intersect(const kerf_bezier *a, const kerf_bezier *b, double tol,
                                           const kerf_allocator *alloc, kerf_intersection *out,
                                           size_t capacity, size_t *count, kerf_report *report);

/**
 * Self-intersections of a planar chain: pairs s < t of chain parameters with
 * C(s) = C(t), within one segment (segments that fail Lasser's test are
 * split and their halves intersected) and between segments.  Shared joints
 * of consecutive segments (and the closing joint of a closed chain) are not
 * intersections.  out: capacity entries sorted by s; *count receives the
 * number found.  Errors as kerf_bezier_intersect.
 */
KERF_API kerf_status kerf_curve_self_intersect(const kerf_curve *curve, double tol,
                                               const kerf_allocator *alloc, kerf_intersection *out,
                                               size_t capacity, size_t *count, kerf_report *report);

#ifdef __cplusplus
}
#endif

#endif /* KERF_INTERSECT_H */
