/*
 * kerf/solve.h - numeric solvers that know nothing about curves:
 * constrained linear least squares, damped Newton (1-D and n-D), and the
 * real roots of polynomials in Bernstein form.
 */
#ifndef KERF_SOLVE_H
#define KERF_SOLVE_H

#include "kerf/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- linear least squares ------------------------------------------------ */

/**
 * Minimise ||A X - B||_F subject to C X = D, by Householder QR without
 * normal equations (null-space method: QR of C^T, then QR of the reduced A).
 *   a: rows x cols (row-major), b: rows x rhs, c: constraints x cols,
 *   d: constraints x rhs (c, d NULL when constraints == 0), x: cols x rhs.
 * Requires constraints <= cols <= rows + constraints and rhs >= 1.
 * alloc: optional, for the O((rows + constraints) * (cols + rhs)) workspace.
 * report.residual receives ||A X - B||_F.
 *   KERF_ERR_DEGENERATE       C lacks full row rank, or A lacks full column
 *                             rank on the null space of C (report.index =
 *                             the column where |R_jj| <= KERF_LSQ_RANK_TOL *
 *                             max|R|); x untouched
 *   KERF_WARN_ILL_CONDITIONED solved, but min|R_jj|/max|R_jj| is below
 *                             KERF_LSQ_WARN_RATIO (condition number > 1e12)
 *   KERF_ERR_INVALID, KERF_ERR_NULL, KERF_ERR_NONFINITE, KERF_ERR_NOMEM
 */
#define KERF_LSQ_RANK_TOL 1e-14
#define KERF_LSQ_WARN_RATIO 1e-12
KERF_API kerf_status kerf_lsq_solve(size_t rows, size_t cols, const double *a, size_t rhs,
                                    const double *b, size_t constraints, const double *c,
                                    const double *d, const kerf_allocator *alloc, double *x,
                                    kerf_report *report);

/* ---- Newton ---------------------------------------------------------------- */

/** Options for the Newton solvers.  Initialise with KERF_NEWTON_OPTIONS_INIT. */
typedef struct kerf_newton_options {
    uint32_t version;        /**< KERF_NEWTON_OPTIONS_VERSION */
    uint32_t max_iterations; /**< default 100 */
    double xtol;             /**< stop when the step is below xtol (absolute, max-norm); default 1e-13 */
    double ftol;             /**< stop when max|f| <= ftol; default 0 (off) */
} kerf_newton_options;

#define KERF_NEWTON_OPTIONS_VERSION 1u
#define KERF_NEWTON_OPTIONS_INIT { KERF_NEWTON_OPTIONS_VERSION, 100u, 1e-13, 0.0 }

/**
 * 1-D function: write f(x) to *f and f'(x) to *df; return 0, or nonzero to
 * abort the solve (reported as KERF_ERR_INVALID with that code in report.index).
 */
typedef int (*kerf_fn1)(void *ctx, double x, double *f, double *df);

/**
 * Solve f(x) = 0 on [lo, hi] from x0.  If f(lo) and f(hi) differ in sign, the
 * root is kept bracketed: a Newton step that leaves the bracket or fails to
 * halve |f| is replaced by bisection, so convergence is guaranteed.
 * Otherwise damped Newton (step halving until |f| decreases) clamped to
 * [lo, hi].  options NULL = defaults.  report.iterations, report.residual
 * (|f(x)|) are set.
 *   KERF_ERR_NO_CONVERGENCE  no root within max_iterations (x untouched)
 *   KERF_ERR_INVALID         lo > hi, x0 outside [lo, hi], or a callback abort
 */
KERF_API kerf_status kerf_newton_solve1(kerf_fn1 fn, void *ctx, double lo, double hi, double x0,
                                        const kerf_newton_options *options, double *x,
                                        kerf_report *report);

/** Largest system size for kerf_newton_solve. */
#define KERF_NEWTON_MAX_DIM 16

/**
 * n-D function: write f(x) (n values) and, when jac is not NULL, the Jacobian
 * (n x n, row-major, jac[i*n + j] = df_i/dx_j).  Return 0 or nonzero to abort.
 */
typedef int (*kerf_fnn)(void *ctx, const double *x, double *f, double *jac);

/**
 * Solve F(x) = 0 for n <= KERF_NEWTON_MAX_DIM unknowns from x0, optionally
 * within the box [lo, hi] (both NULL = unbounded).  Each step solves J dx =
 * -F by QR (least squares when J is singular), projects onto the box and is
 * halved until ||F||^2 decreases (Armijo); if halving fails, a gradient step
 * is tried.  x: n doubles.  report.residual = max|F(x)|.
 *   KERF_ERR_NO_CONVERGENCE, KERF_ERR_INVALID, KERF_ERR_NULL, KERF_ERR_NONFINITE
 */
KERF_API kerf_status kerf_newton_solve(size_t n, kerf_fnn fn, void *ctx, const double *lo,
                                       const double *hi, const double *x0,
                                       const kerf_newton_options *options, double *x,
                                       kerf_report *report);

/* ---- roots ----------------------------------------------------------------- */

/** Largest degree accepted by kerf_bernstein_roots. */
#define KERF_ROOTS_MAX_DEGREE 128

/**
 * All distinct real roots in [0, 1] of p(t) = sum c_i B_i^n(t), ascending.
 * Method: recursive isolation by the roots of the derivative (between two
 * consecutive critical points p is monotone, so a sign change brackets exactly
 * one root, refined by bracketed Newton to tol); a critical point where |p| is
 * below the evaluation's rounding bound is a multiple root.  Intervals whose
 * Bernstein coefficients share a strict sign are discarded (convex hull).
 * tol: absolute accuracy in t (> 0; 1e-15 is about the limit of doubles).
 * roots: capacity doubles.  *count receives the number found.
 *   KERF_ERR_BUFFER      more roots than capacity (report.index = needed)
 *   KERF_ERR_DEGENERATE  p is identically zero (every t is a root)
 *   KERF_ERR_INVALID     degree > KERF_ROOTS_MAX_DEGREE or tol <= 0
 */
KERF_API kerf_status kerf_bernstein_roots(size_t degree, const double *coeffs, double tol,
                                          double *roots, size_t capacity, size_t *count,
                                          kerf_report *report);

#ifdef __cplusplus
}
#endif

#endif /* KERF_SOLVE_H */
