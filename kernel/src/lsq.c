/*
 * lsq.c - dense linear least squares with linear equality constraints.
 *
 * Problem: minimise ||A X - B||_F subject to C X = D, A rows x cols, C
 * constraints x cols, X cols x rhs.
 *
 * Method (null-space method, Golub & Van Loan, Matrix Computations, 6.2):
 *  1. Householder QR of C^T = Q [R; 0].  With Y = Q^T X, the constraints read
 *     R^T Y1 = D: forward substitution gives Y1.
 *  2. A X = (A Q) Y = (AQ)_1 Y1 + (AQ)_2 Y2, so Y2 minimises
 *     ||(AQ)_2 Y2 - (B - (AQ)_1 Y1)||: Householder QR of (AQ)_2 and back
 *     substitution.
 *  3. X = Q Y.
 * No normal equations are formed, so the accuracy is governed by cond(A), not
 * cond(A)^2.  Without column pivoting the rank test is on |R_jj| relative to
 * max |R_jj| (KERF_LSQ_RANK_TOL), which detects exact and near rank loss in
 * the matrices this kernel builds (elevation, collocation, Jacobians).
 */
#include <float.h>
#include <string.h>

#include "internal.h"

size_t kerf__lsq_work_size(size_t rows, size_t cols, size_t rhs, size_t constraints)
{
    size_t n = cols, p = constraints, m = rows;
    return n * p + 2 * p + m * n + 2 * n + m * rhs + n * rhs + n + m;
}

/* Householder QR in place of column-major M (r x c, r >= c).  On return the
 * vectors v_j occupy M[j.., j], rdiag[j] = R_jj, tau[j] the reflector scale;
 * R's strict upper part stays in M. */
static void house_qr(size_t r, size_t c, double *M, double *rdiag, double *tau)
{
    size_t j, i, k;
    for (j = 0; j < c; ++j) {
        double *x = M + j * r;
        double norm = 0.0, scale = 0.0, alpha, vv;
        for (i = j; i < r; ++i) scale = fmax(scale, fabs(x[i]));
        if (scale == 0.0) {
            rdiag[j] = 0.0;
            tau[j] = 0.0;
            continue;
        }
        for (i = j; i < r; ++i) norm += (x[i] / scale) * (x[i] / scale);
        norm = scale * sqrt(norm);
        alpha = x[j] > 0.0 ? -norm : norm;
        x[j] -= alpha;
        vv = 0.0;
        for (i = j; i < r; ++i) vv += x[i] * x[i];
        tau[j] = vv > 0.0 ? 2.0 / vv : 0.0;
        rdiag[j] = alpha;
        for (k = j + 1; k < c; ++k) {
            double *y = M + k * r, s = 0.0;
            for (i = j; i < r; ++i) s += x[i] * y[i];
            s *= tau[j];
            for (i = j; i < r; ++i) y[i] -= s * x[i];
        }
    }
}

/* Apply reflector j of a QR'd matrix M (leading dim r) to vector y. */
static void house_apply(size_t r, const double *M, const double *tau, size_t j, double *y)
{
    const double *v = M + j * r;
    double s = 0.0;
    size_t i;
    if (tau[j] == 0.0) return;
    for (i = j; i < r; ++i) s += v[i] * y[i];
    s *= tau[j];
    for (i = j; i < r; ++i) y[i] -= s * v[i];
}

/* Rank test on R's diagonal; returns KERF_OK, the warning, or the error. */
static kerf_status rank_check(size_t c, const double *rdiag, size_t *bad)
{
    double mx = 0.0, mn = DBL_MAX;
    size_t j;
    for (j = 0; j < c; ++j) mx = fmax(mx, fabs(rdiag[j]));
    for (j = 0; j < c; ++j) {
        double a = fabs(rdiag[j]);
        if (!(a > KERF_LSQ_RANK_TOL * mx) || mx == 0.0) {
            *bad = j;
            return KERF_ERR_DEGENERATE;
        }
        if (a < mn) mn = a;
    }
    if (c > 0 && mn < KERF_LSQ_WARN_RATIO * mx) return KERF_WARN_ILL_CONDITIONED;
    return KERF_OK;
}

kerf_status kerf__lsq_core(size_t rows, size_t cols, const double *a, size_t rhs,
                           const double *b, size_t constraints, const double *c,
                           const double *d, double *work, double *x, kerf_report *r)
{
    size_t m = rows, n = cols, p = constraints, q = cols - constraints;
    double *ct = work;                 /* n x p */
    double *rd_c = ct + n * p;         /* p */
    double *tau_c = rd_c + p;          /* p */
    double *aq = tau_c + p;            /* m x n */
    double *rd_a = aq + m * n;         /* n */
    double *tau_a = rd_a + n;          /* n */
    double *bred = tau_a + n;          /* m x rhs */
    double *y = bred + m * rhs;        /* n x rhs */
    double *row = y + n * rhs;         /* n */
    double *tmp = row + n;             /* m */
    size_t i, j, k, bad = 0;
    kerf_status warn = KERF_OK, st;
    double res = 0.0;

    (void)tmp;
    /* 1. QR of C^T. */
    for (j = 0; j < p; ++j)
        for (i = 0; i < n; ++i) ct[j * n + i] = c[j * n + i];
    if (p > 0) {
        house_qr(n, p, ct, rd_c, tau_c);
        st = rank_check(p, rd_c, &bad);
        if (st < 0)
            return kerf__fail(r, st, 6, (long long)bad,
                              "constraint matrix lacks full row rank (row %zu)", bad);
        if (st > 0) warn = st;
    }
    /* Y1 from R^T Y1 = D. */
    for (k = 0; k < rhs; ++k)
        for (i = 0; i < p; ++i) {
            double v = d[i * rhs + k];
            for (j = 0; j < i; ++j) v -= ct[i * n + j] * y[j * rhs + k];
            y[i * rhs + k] = v / rd_c[i];
        }
    /* AQ: apply Q^T to each row of A. */
    for (i = 0; i < m; ++i) {
        for (j = 0; j < n; ++j) row[j] = a[i * n + j];
        for (j = 0; j < p; ++j) house_apply(n, ct, tau_c, j, row);
        for (j = 0; j < n; ++j) aq[j * m + i] = row[j];
    }
    /* Reduced right-hand side. */
    for (k = 0; k < rhs; ++k)
        for (i = 0; i < m; ++i) {
            double v = b[i * rhs + k];
            for (j = 0; j < p; ++j) v -= aq[j * m + i] * y[j * rhs + k];
            bred[k * m + i] = v;
        }
    /* 2. QR of (AQ)_2 and back substitution. */
    if (q > 0) {
        double *a2 = aq + p * m;
        house_qr(m, q, a2, rd_a, tau_a);
        st = rank_check(q, rd_a, &bad);
        if (st < 0)
            return kerf__fail(r, st, 3, (long long)(bad + p),
                              "matrix lacks full column rank (column %zu of the reduced problem)",
                              bad + p);
        if (st > 0) warn = st;
        for (k = 0; k < rhs; ++k) {
            double *bk = bred + k * m;
            for (j = 0; j < q; ++j) house_apply(m, a2, tau_a, j, bk);
            for (i = q; i-- > 0;) {
                double v = bk[i];
                for (j = i + 1; j < q; ++j) v -= a2[j * m + i] * y[(p + j) * rhs + k];
                y[(p + i) * rhs + k] = v / rd_a[i];
            }
        }
    }
    /* 3. X = Q Y. */
    for (k = 0; k < rhs; ++k) {
        for (i = 0; i < n; ++i) row[i] = y[i * rhs + k];
        for (j = p; j-- > 0;) house_apply(n, ct, tau_c, j, row);
        for (i = 0; i < n; ++i) x[i * rhs + k] = row[i];
    }
    for (i = 0; i < m; ++i)
        for (k = 0; k < rhs; ++k) {
            double v = -b[i * rhs + k];
            for (j = 0; j < n; ++j) v += a[i * n + j] * x[j * rhs + k];
            res += v * v;
        }
    if (r) r->residual = sqrt(res);
    if (warn > 0)
        return kerf__fail(r, warn, 3, -1,
                          "least-squares problem is ill-conditioned (min/max |R_jj| < %g)",
                          KERF_LSQ_WARN_RATIO);
    return KERF_OK;
}

static kerf_status check_matrix(const double *m, size_t count, int arg, const char *name,
                                kerf_report *r)
{
    size_t i;
    KERF_TRY(kerf__check_ptr(m, arg, name, r));
    for (i = 0; i < count; ++i)
        if (!kerf__finite(m[i]))
            return kerf__fail(r, KERF_ERR_NONFINITE, arg, (long long)i,
                              "%s element %zu is not finite", name, i);
    return KERF_OK;
}

kerf_status kerf_lsq_solve(size_t rows, size_t cols, const double *a, size_t rhs,
                           const double *b, size_t constraints, const double *c,
                           const double *d, const kerf_allocator *alloc, double *x,
                           kerf_report *report)
{
    double *work;
    size_t ws;
    kerf_status st;
    KERF_BEGIN(report);
    if (cols == 0 || rhs == 0)
        return kerf__fail(report, KERF_ERR_INVALID, cols == 0 ? 2 : 4, -1,
                          "cols and rhs must be at least 1");
    if (constraints > cols)
        return kerf__fail(report, KERF_ERR_INVALID, 6, -1,
                          "%zu constraints exceed %zu unknowns", constraints, cols);
    if (cols > rows + constraints)
        return kerf__fail(report, KERF_ERR_INVALID, 1, -1,
                          "underdetermined: %zu unknowns, %zu rows + %zu constraints", cols, rows,
                          constraints);
    if (rows > 0) {
        KERF_TRY(check_matrix(a, rows * cols, 3, "a", report));
        KERF_TRY(check_matrix(b, rows * rhs, 5, "b", report));
    }
    if (constraints > 0) {
        KERF_TRY(check_matrix(c, constraints * cols, 7, "c", report));
        KERF_TRY(check_matrix(d, constraints * rhs, 8, "d", report));
    }
    KERF_TRY(kerf__check_ptr(x, 10, "x", report));
    ws = kerf__lsq_work_size(rows, cols, rhs, constraints);
    if (ws > ((size_t)-1) / sizeof(double))
        return kerf__fail(report, KERF_ERR_NOMEM, 1, -1, "problem too large");
    work = (double *)kerf__alloc(alloc, ws * sizeof(double));
    if (!work) return kerf__fail(report, KERF_ERR_NOMEM, 9, -1, "workspace allocation failed");
    /* Solve into the workspace's tail copy first so x stays untouched on error. */
    {
        double *xs = (double *)kerf__alloc(alloc, cols * rhs * sizeof(double));
        if (!xs) {
            kerf__free(alloc, work);
            return kerf__fail(report, KERF_ERR_NOMEM, 9, -1, "workspace allocation failed");
        }
        st = kerf__lsq_core(rows, cols, a, rhs, b, constraints, c, d, work, xs, report);
        if (st >= 0) memcpy(x, xs, cols * rhs * sizeof(double));
        kerf__free(alloc, xs);
    }
    kerf__free(alloc, work);
    return st < 0 ? st : kerf__done(report, st);
}
