/*
 * kerf/common.h - status codes, the report struct, allocators, export macro.
 *
 * Conventions (stated once, here, for the whole library):
 *
 *  - Planar unit normal n = (y', -x') / |r'|: the right-hand side of the
 *    direction of travel.  Signed curvature k = (x'y'' - y'x'') / |r'|^3.
 *    The offset at signed distance d is r + d n, its cusps are where
 *    1 + d k = 0.  For a counter-clockwise closed profile d > 0 grows it and
 *    d < 0 shrinks it.  In 3-D, curvature is unsigned and the normal is the
 *    principal normal.
 *  - Doubles only.  Dimension is a run-time argument (1..KERF_MAX_DIM).
 *  - Control points are row-major double[count][dim].  Rational data carries
 *    weights in a separate array; NULL weights means integral (all ones).
 *  - Tolerances are absolute, in model units, and are always arguments or
 *    option fields; internal constants are documented where they are used.
 *  - Argument order: inputs, then outputs, then the optional report.
 *  - Every fallible function returns kerf_status: KERF_OK (0), a negative
 *    error (outputs untouched), or a positive warning (outputs valid, with a
 *    caveat the report explains).  Codes are never renumbered.
 *  - No global or thread-local state: every function is reentrant; distinct
 *    objects may be used from distinct threads at once, and const objects
 *    from many threads at once.
 */
#ifndef KERF_COMMON_H
#define KERF_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "kerf/version.h"

#if defined(_WIN32) && !defined(KERF_STATIC)
#  ifdef KERF_BUILDING
#    define KERF_API __declspec(dllexport)
#  else
#    define KERF_API __declspec(dllimport)
#  endif
#elif defined(__GNUC__) && (__GNUC__ >= 4)
#  define KERF_API __attribute__((visibility("default")))
#else
#  define KERF_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** Largest supported dimension of a control point (x, y, z, and one more). */
#define KERF_MAX_DIM 4
/** Largest supported polynomial degree of a Bézier segment or B-spline. */
#define KERF_MAX_DEGREE 30
/**
 * The numeric range every entry point accepts (docs/error-handling.md):
 * coordinates, knots, distances and tolerances of magnitude at most
 * KERF_COORD_MAX, weights in [1/KERF_WEIGHT_MAX, KERF_WEIGHT_MAX].  Within
 * it no intermediate the kernel forms overflows (the largest: |r'|^3 of
 * curvature and a segment's evolute, of third order in the coordinates, the
 * rational evolute of sixth in the weights); outside it a call returns
 * KERF_ERR_RANGE.
 */
#define KERF_COORD_MAX 1e50
#define KERF_WEIGHT_MAX 1e10

/** Status of a call: 0 ok, negative error, positive warning.  Fixed width. */
typedef int32_t kerf_status;

enum {
    KERF_OK = 0,

    /* warnings: the result is valid and returned, with a caveat */
    KERF_WARN_TOLERANCE = 1,     /**< tolerance not reached within limits; report says what was */
    KERF_WARN_ILL_CONDITIONED = 2, /**< solved, but the problem is close to singular */

    /* errors: nothing was written to the outputs */
    KERF_ERR_NULL = -1,          /**< a required pointer argument is NULL */
    KERF_ERR_INVALID = -2,       /**< an argument is out of range (degree, count, dim, option) */
    KERF_ERR_NONFINITE = -3,     /**< a coordinate, weight, knot or parameter is NaN or inf */
    KERF_ERR_DEGENERATE = -4,    /**< degenerate input (zero-length tangent, rank deficiency) */
    KERF_ERR_NO_CONVERGENCE = -5,/**< an iteration did not converge */
    KERF_ERR_NOMEM = -6,         /**< an allocation failed */
    KERF_ERR_BUFFER = -7,        /**< a caller buffer is too small; report.index says how much is needed */
    KERF_ERR_WEIGHT = -8,        /**< a weight is zero or negative */
    KERF_ERR_KNOTS = -9,         /**< knots are not non-decreasing, or a multiplicity is too high */
    KERF_ERR_DOMAIN = -10,       /**< a parameter is outside the domain */
    KERF_ERR_VERSION = -11,      /**< an options or report struct has an unknown version */
    KERF_ERR_RANGE = -12         /**< a finite number outside the accepted range (KERF_COORD_MAX, KERF_WEIGHT_MAX) */
};

/** Name and one-line meaning of a status ("KERF_OK: success").  Never NULL. */
KERF_API const char *kerf_status_str(kerf_status status);

/** The library's version string, "MAJOR.MINOR.PATCH". */
KERF_API const char *kerf_version(void);
/** The ABI major version the library was built with (the SONAME number). */
KERF_API int kerf_abi_version(void);

/**
 * Optional caller-owned detail about a call.  Initialise with KERF_REPORT_INIT
 * (or kerf_report_init) and pass its address as the last argument; pass NULL
 * when the detail is not wanted.  The library writes every field on every
 * call that receives it.  Fields are only ever appended (version grows).
 */
typedef struct kerf_report {
    uint32_t version;    /**< KERF_REPORT_VERSION */
    kerf_status status;  /**< the status the call returned */
    int32_t argument;    /**< 1-based position of the offending argument, 0 if none */
    int64_t index;       /**< offending element (control point, knot, parameter, segment), -1 if none;
                              for KERF_ERR_BUFFER the number of elements needed */
    int64_t iterations;  /**< iterations used by an iterative method, 0 if none */
    double residual;     /**< achieved residual / error of the result, 0 if not applicable */
    char message[256];   /**< human-readable sentence, NUL terminated, "" on success */
} kerf_report;

#define KERF_REPORT_VERSION 1u
#define KERF_REPORT_INIT { KERF_REPORT_VERSION, 0, 0, -1, 0, 0.0, { 0 } }
/** Initialise a report; returns KERF_ERR_NULL for NULL, KERF_ERR_VERSION for an unknown version. */
KERF_API kerf_status kerf_report_init(kerf_report *report, uint32_t version);

/**
 * Optional allocator for functions that allocate.  NULL means malloc/free.
 * alloc returns NULL on failure; free accepts NULL.  ctx is passed through.
 */
typedef struct kerf_allocator {
    void *(*alloc)(void *ctx, size_t size);
    void (*free)(void *ctx, void *ptr);
    void *ctx;
} kerf_allocator;

#ifdef __cplusplus
}
#endif

#endif /* KERF_COMMON_H */
