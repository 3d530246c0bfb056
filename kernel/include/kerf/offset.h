/*
 * kerf/offset.h - offset curves: the exact offset, its critical distances,
 * and its approximation by every method of the seeds behind one adaptive,
 * error-checked driver.
 *
 * The exact offset of a planar curve r at signed distance d is
 * o(t) = r(t) + d n(t), n the kerf normal (right of travel).  Its derivative is
 * o' = (1 + d k) r', its curvature k / |1 + d k|, and it has a cusp wherever
 * 1 + d k = 0 (seed 002, 13.5-13.9).  Everything here is planar (dim 2).
 */
#ifndef KERF_OFFSET_H
#define KERF_OFFSET_H

#include "kerf/common.h"
#include "kerf/bezier.h"
#include "kerf/curve.h"
#include "kerf/frame.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The approximation methods (values never change; see docs/algorithms/offset-curves.md). */
typedef enum kerf_offset_method {
    KERF_OFFSET_AUTO = 0,             /**< fewest control points, at least G1 */
    KERF_OFFSET_TILLER_HANSON = 1,    /**< offset control-polygon legs, intersect (G1) */
    KERF_OFFSET_KLASS = 2,            /**< cubic, end curvatures matched by Newton (G2) */
    KERF_OFFSET_HOSCHEK_CUBIC = 3,    /**< cubic, lambda1, lambda2 by least squares (G1) */
    KERF_OFFSET_HOSCHEK_QUINTIC = 4,  /**< quintic, G2 ends, mu by lsq, lambda by minimax (G2) */
    KERF_OFFSET_HOSCHEK_RATIONAL = 5, /**< rational cubic, beta, lambda by least squares (G1) */
    KERF_OFFSET_FIT = 6,              /**< least-squares cubic B-spline fit (C2) */
    KERF_OFFSET_PNC_QUINTIC = 7,      /**< PNC, indirect integral quintic (G2) */
    KERF_OFFSET_PNC_RATIONAL = 8,     /**< PNC, indirect rational quintic, local arcs (G2) */
    KERF_OFFSET_PNC_CUBIC = 9,        /**< PNC, direct G2 cubic (de Boor-Hollig-Sabin) (G2) */
    KERF_OFFSET_PNC_QUARTIC = 10,     /**< PNC, integral quartic (G2) */
    KERF_OFFSET_EXACT = 11            /**< lines and circular arcs only: exact, one segment */
} kerf_offset_method;

#define KERF_OFFSET_METHOD_COUNT 12

/** Name of a method ("auto", "tiller-hanson", ...), or NULL for an unknown value. */
KERF_API const char *kerf_offset_method_name(int32_t method);
/** Method of a name, or -1 for an unknown name. */
KERF_API int32_t kerf_offset_method_from_name(const char *name);

/** Options of kerf_curve_offset.  Initialise with KERF_OFFSET_OPTIONS_INIT. */
typedef struct kerf_offset_options {
    uint32_t version;      /**< KERF_OFFSET_OPTIONS_VERSION */
    int32_t method;        /**< a kerf_offset_method; default KERF_OFFSET_AUTO */
    uint32_t max_segments; /**< output segment limit; default 100000 */
    uint32_t samples;      /**< error samples per output segment and direction; default 24 */
} kerf_offset_options;

#define KERF_OFFSET_OPTIONS_VERSION 1u
#define KERF_OFFSET_OPTIONS_INIT { KERF_OFFSET_OPTIONS_VERSION, KERF_OFFSET_AUTO, 100000u, 24u }

/**
 * Frame of the exact offset at chain parameter t: point r + d n, unit tangent
 * sign(1 + d k) t, normal, curvature k / |1 + d k|, speed |1 + d k| |r'|.
 * KERF_ERR_DEGENERATE at a cusp (1 + d k = 0) or where r' = 0.
 */
KERF_API kerf_status kerf_curve_offset_frame(const kerf_curve *curve, double d, double t,
                                             kerf_frame *out, kerf_report *report);

/**
 * Range of the signed curvature over the whole chain and the critical
 * distances: the offset is free of cusps for d_neg < d < d_pos, where
 * d_pos = -1/k_min (+inf if k_min >= 0) and d_neg = -1/k_max (-inf if
 * k_max <= 0).  Extremes are found as the roots of dk/dt (integral segments:
 * exactly, from its polynomial numerator; rational: by sampling and golden
 * section refinement).  Outputs may be NULL.  t_min, t_max: where they occur.
 */
KERF_API kerf_status kerf_curve_curvature_range(const kerf_curve *curve, double *k_min,
                                                double *t_min, double *k_max, double *t_max,
                                                double *d_pos, double *d_neg,
                                                kerf_report *report);

/** Kinds of cusps (seed 002 13.9, after Farouki & Neff). */
enum {
    KERF_CUSP_ORDINARY = 0,     /**< dk/ds != 0: 1 + d k changes sign, the offset reverses */
    KERF_CUSP_EXTRAORDINARY = 1 /**< dk/ds = 0 (|dk/ds| <= 1e-6 k^2): 1 + d k touches zero */
};

/**
 * Cusp parameters of the offset at distance d: every chain parameter where
 * 1 + d k = 0, from the roots of |r'|^6 - d^2 (r' x r'')^2 (integral) or its
 * homogeneous form (rational) in Bernstein form, keeping those where d k < 0.
 * params: capacity doubles, ascending; kinds (may be NULL): capacity values
 * KERF_CUSP_*; *count receives the number found.
 *   KERF_ERR_BUFFER if more than capacity (report.index = needed)
 */
KERF_API kerf_status kerf_curve_offset_cusps(const kerf_curve *curve, double d, double *params,
                                             int32_t *kinds, size_t capacity, size_t *count,
                                             kerf_report *report);

/**
 * Approximate the offset of a planar chain at signed distance d within the
 * absolute tolerance tol.  Each segment of the input is split at the cusps of
 * its offset, and each regular piece is approximated by the chosen method
 * under the adaptive driver: the longest piece whose approximation meets tol
 * is searched for (error model and bracketing), so splits go where the error
 * demands them.  The error of every output segment is measured against the
 * exact offset in both directions (output -> exact by foot-point Newton on the
 * progenitor at options.samples + 1 parameters, refined by parabolic
 * interpolation at the worst one; exact -> output bounded by it when the foot
 * points run monotonically over the whole piece, else measured by
 * nearest-point Newton on the segment in the same way; see
 * docs/algorithms/offset-curves.md).  Output segment i covers input chain parameters [params[i],
 * params[i+1]] (kerf_curve_segment's a, b).  Joints of the output keep the
 * method's continuity; at G0 corners of the input and at cusps the output is
 * open (joins and trimming are kerf's trimming functions).  report.residual
 * receives the largest measured error, report.iterations the number of fits.
 * On success *out is a new curve the caller frees with kerf_curve_free.
 *   KERF_WARN_TOLERANCE   max_segments reached, or a method could not meet tol
 *                         on some piece: the best result is returned and
 *                         report.residual says what was reached
 *   KERF_ERR_INVALID      dim != 2, tol <= 0, unknown method
 *   KERF_ERR_NONFINITE    d not finite
 *   KERF_ERR_RANGE        |d| or tol beyond KERF_COORD_MAX
 *   KERF_ERR_DEGENERATE   a segment with r' = 0 somewhere (no normal)
 *   KERF_ERR_NOMEM
 */
KERF_API kerf_status kerf_curve_offset(const kerf_curve *curve, double d, double tol,
                                       const kerf_offset_options *options,
                                       const kerf_allocator *alloc, kerf_curve **out,
                                       kerf_report *report);

/**
 * Independent error of an approximation `offset` of the offset of `curve` at
 * distance d, by dense sampling (samples + 1 points per segment): for every
 * sampled output point, | distance to the input segment it came from - |d| |
 * with the global nearest point (kerf_bezier_nearest), and for every sampled
 * exact offset point, its global distance to the output chain.  *error
 * receives the larger of the two maxima.  Used by the tests and benchmarks.
 * Inside a swallowtail (between two cusps and around them) the exact offset
 * itself is closer to the input than |d|, so there this measures the
 * swallowtail's depth, not the approximation error: use it on offsets
 * without cusps, or on trimmed ones.
 */
KERF_API kerf_status kerf_curve_offset_error(const kerf_curve *curve, double d,
                                             const kerf_curve *offset, uint32_t samples,
                                             double *error, kerf_report *report);

#ifdef __cplusplus
}
#endif

#endif /* KERF_OFFSET_H */
