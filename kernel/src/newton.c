/*
 * newton.c - damped Newton iteration for 1-D and small n-D systems.
 *
 * 1-D (kerf_newton_solve1): when the interval brackets a sign change the
 * iteration is the safeguarded Newton–bisection hybrid (Numerical Recipes'
 * rtsafe idea): the bracket [a, b] always holds a sign change; a Newton step
 * that leaves it, or that does not at least halve |f|, is replaced by
 * bisection, so the method cannot fail and converges quadratically near a
 * simple root.  Without a bracket: damped Newton (halve the step until |f|
 * decreases), clamped to [lo, hi].
 *
 * n-D (kerf_newton_solve): J dx = -F solved by Householder QR (the lsq
 * module; least squares when J is rank-deficient falls back to the gradient
 * direction -J^T F), projected onto the optional box, with Armijo
 * backtracking on ||F||^2 (sufficient-decrease constant KERF_NEWTON_ARMIJO,
 * at most KERF_NEWTON_HALVINGS halvings).  Converged when a full step is
 * accepted and is shorter than xtol, when the Newton correction itself is
 * shorter than xtol, or when max|F| <= ftol.
 *
 * The solvers know nothing about curves; callers supply f and its derivative.
 */
#include <string.h>

#include "internal.h"

/* Armijo sufficient decrease: accept if ||F_new||^2 <= (1 - c*lambda) ||F||^2. */
#define KERF_NEWTON_ARMIJO 1e-4
/* Step halvings tried before a step is given up. */
#define KERF_NEWTON_HALVINGS 40

static kerf_status check_options(const kerf_newton_options *o, int arg, kerf_report *r)
{
    if (!o) return KERF_OK;
    if (o->version != KERF_NEWTON_OPTIONS_VERSION)
        return kerf__fail(r, KERF_ERR_VERSION, arg, -1, "newton options version %u is unknown",
                          o->version);
    if (o->max_iterations == 0 || !(o->xtol >= 0.0) || !(o->ftol >= 0.0) ||
        !kerf__finite(o->xtol) || !kerf__finite(o->ftol))
        return kerf__fail(r, KERF_ERR_INVALID, arg, -1,
                          "newton options need max_iterations > 0 and finite xtol, ftol >= 0");
    return KERF_OK;
}

static kerf_status call1(kerf_fn1 fn, void *ctx, double x, double *f, double *df,
                         kerf_report *r)
{
    int rc = fn(ctx, x, f, df);
    if (rc != 0)
        return kerf__fail(r, KERF_ERR_INVALID, 1, rc, "callback aborted with code %d at x = %.17g",
                          rc, x);
    if (!kerf__finite(*f) || !kerf__finite(*df))
        return kerf__fail(r, KERF_ERR_NONFINITE, 1, -1, "callback returned a non-finite value at x = %.17g", x);
    return KERF_OK;
}

kerf_status kerf_newton_solve1(kerf_fn1 fn, void *ctx, double lo, double hi, double x0,
                               const kerf_newton_options *options, double *x,
                               kerf_report *report)
{
    kerf_newton_options o = KERF_NEWTON_OPTIONS_INIT;
    double flo, fhi, dlo, dhi, xc, fc, dc;
    uint32_t it;
    KERF_BEGIN(report);
    if (!fn) return kerf__fail(report, KERF_ERR_NULL, 1, -1, "argument 1 (fn) is NULL");
    KERF_TRY(check_options(options, 6, report));
    KERF_TRY(kerf__check_ptr(x, 7, "x", report));
    if (options) o = *options;
    if (!kerf__finite(lo) || !kerf__finite(hi) || !kerf__finite(x0))
        return kerf__fail(report, KERF_ERR_NONFINITE, 3, -1, "lo, hi and x0 must be finite");
    if (lo > hi) return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "lo > hi");
    if (x0 < lo || x0 > hi)
        return kerf__fail(report, KERF_ERR_INVALID, 5, -1, "x0 = %.17g is outside [lo, hi]", x0);
    KERF_TRY(call1(fn, ctx, lo, &flo, &dlo, report));
    KERF_TRY(call1(fn, ctx, hi, &fhi, &dhi, report));
    if (flo == 0.0 || fhi == 0.0) {
        *x = flo == 0.0 ? lo : hi;
        if (report) report->residual = 0.0;
        return kerf__done(report, KERF_OK);
    }
    KERF_TRY(call1(fn, ctx, x0, &fc, &dc, report));
    xc = x0;
    if ((flo < 0.0) != (fhi < 0.0)) {
        /* Bracketed: keep a < b with f(a) < 0 < f(b) oriented by sign. */
        double a = lo, b = hi, fa = flo;
        double dxold = hi - lo, dx = dxold;
        for (it = 1; it <= o.max_iterations; ++it) {
            double xn;
            int use_bisect;
            if (fc == 0.0 || fabs(fc) <= o.ftol) break;
            if ((fc < 0.0) == (fa < 0.0)) {
                a = xc;
                fa = fc;
            } else {
                b = xc;
            }
            xn = dc != 0.0 ? xc - fc / dc : xc;
            use_bisect = dc == 0.0 || !(xn > fmin(a, b) && xn < fmax(a, b)) ||
                         fabs(2.0 * fc) > fabs(dxold * dc);
            dxold = dx;
            if (use_bisect) {
                xn = 0.5 * (a + b);
                dx = 0.5 * (b - a);
            } else {
                dx = xn - xc;
            }
            if (fabs(dx) <= o.xtol || fabs(b - a) <= o.xtol || xn == xc) {
                xc = xn;
                KERF_TRY(call1(fn, ctx, xc, &fc, &dc, report));
                break;
            }
            xc = xn;
            KERF_TRY(call1(fn, ctx, xc, &fc, &dc, report));
        }
        if (report) {
            report->iterations = it;
            report->residual = fabs(fc);
        }
        if (it > o.max_iterations)
            return kerf__fail(report, KERF_ERR_NO_CONVERGENCE, 1, -1,
                              "bracketed Newton did not reach xtol in %u iterations",
                              o.max_iterations);
        *x = xc;
        return kerf__done(report, KERF_OK);
    }
    /* Unbracketed: damped Newton within [lo, hi]. */
    for (it = 1; it <= o.max_iterations; ++it) {
        double step, xn = xc, fn_ = fc, dn = dc;
        int h, accepted = 0;
        if (fc == 0.0 || fabs(fc) <= o.ftol) break;
        if (dc == 0.0)
            return kerf__fail(report, KERF_ERR_NO_CONVERGENCE, 1, -1,
                              "zero derivative at x = %.17g without a bracket", xc);
        step = -fc / dc;
        if (fabs(step) <= o.xtol) break; /* the correction itself is below xtol */
        for (h = 0; h < KERF_NEWTON_HALVINGS; ++h) {
            xn = fmin(hi, fmax(lo, xc + step));
            KERF_TRY(call1(fn, ctx, xn, &fn_, &dn, report));
            if (fabs(fn_) < fabs(fc)) {
                accepted = 1;
                break;
            }
            step *= 0.5;
        }
        if (!accepted)
            return kerf__fail(report, KERF_ERR_NO_CONVERGENCE, 1, -1,
                              "damped Newton stalled at x = %.17g (|f| = %g)", xc, fabs(fc));
        step = xn - xc;
        xc = xn;
        fc = fn_;
        dc = dn;
        if (h == 0 && fabs(step) <= o.xtol) break;
    }
    if (report) {
        report->iterations = it;
        report->residual = fabs(fc);
    }
    if (it > o.max_iterations)
        return kerf__fail(report, KERF_ERR_NO_CONVERGENCE, 1, -1,
                          "damped Newton did not converge in %u iterations", o.max_iterations);
    *x = xc;
    return kerf__done(report, KERF_OK);
}

static kerf_status calln(kerf_fnn fn, void *ctx, size_t n, const double *x, double *f,
                         double *jac, kerf_report *r)
{
    size_t i;
    int rc = fn(ctx, x, f, jac);
    if (rc != 0)
        return kerf__fail(r, KERF_ERR_INVALID, 2, rc, "callback aborted with code %d", rc);
    for (i = 0; i < n; ++i)
        if (!kerf__finite(f[i]))
            return kerf__fail(r, KERF_ERR_NONFINITE, 2, (long long)i,
                              "callback returned a non-finite residual %zu", i);
    if (jac)
        for (i = 0; i < n * n; ++i)
            if (!kerf__finite(jac[i]))
                return kerf__fail(r, KERF_ERR_NONFINITE, 2, (long long)i,
                                  "callback returned a non-finite Jacobian entry %zu", i);
    return KERF_OK;
}

static double sumsq(size_t n, const double *f)
{
    double s = 0.0;
    size_t i;
    for (i = 0; i < n; ++i) s += f[i] * f[i];
    return s;
}

static double maxabs(size_t n, const double *f)
{
    double s = 0.0;
    size_t i;
    for (i = 0; i < n; ++i) s = fmax(s, fabs(f[i]));
    return s;
}

static void project(size_t n, double *x, const double *lo, const double *hi)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (lo && x[i] < lo[i]) x[i] = lo[i];
        if (hi && x[i] > hi[i]) x[i] = hi[i];
    }
}

kerf_status kerf_newton_solve(size_t n, kerf_fnn fn, void *ctx, const double *lo,
                              const double *hi, const double *x0,
                              const kerf_newton_options *options, double *x,
                              kerf_report *report)
{
    enum { N = KERF_NEWTON_MAX_DIM };
    kerf_newton_options o = KERF_NEWTON_OPTIONS_INIT;
    double xc[N], xn[N], f[N], fnew[N], J[N * N], dx[N], negf[N];
    double work[N * N * 4 + 16 * N];
    double phi;
    uint32_t it;
    size_t i, j;
    int converged = 0;
    KERF_BEGIN(report);
    if (n == 0 || n > KERF_NEWTON_MAX_DIM)
        return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "n = %zu is outside 1..%d", n,
                          KERF_NEWTON_MAX_DIM);
    if (!fn) return kerf__fail(report, KERF_ERR_NULL, 2, -1, "argument 2 (fn) is NULL");
    KERF_TRY(kerf__check_ptr(x0, 6, "x0", report));
    KERF_TRY(check_options(options, 7, report));
    KERF_TRY(kerf__check_ptr(x, 8, "x", report));
    if (options) o = *options;
    for (i = 0; i < n; ++i) {
        if (!kerf__finite(x0[i]) || (lo && !kerf__finite(lo[i])) || (hi && !kerf__finite(hi[i])))
            return kerf__fail(report, KERF_ERR_NONFINITE, 6, (long long)i,
                              "x0, lo or hi component %zu is not finite", i);
        if (lo && hi && lo[i] > hi[i])
            return kerf__fail(report, KERF_ERR_INVALID, 4, (long long)i, "lo > hi at %zu", i);
    }
    memcpy(xc, x0, n * sizeof(double));
    project(n, xc, lo, hi);
    KERF_TRY(calln(fn, ctx, n, xc, f, J, report));
    phi = sumsq(n, f);
    for (it = 1; it <= o.max_iterations; ++it) {
        double lambda = 1.0, step = 0.0;
        int h, accepted = 0;
        kerf_status st;
        if (maxabs(n, f) <= o.ftol || phi == 0.0) {
            converged = 1;
            break;
        }
        for (i = 0; i < n; ++i) negf[i] = -f[i];
        st = kerf__lsq_core(n, n, J, 1, negf, 0, NULL, NULL, work, dx, NULL);
        if (st >= 0 && maxabs(n, dx) <= o.xtol) {
            /* The Newton correction is below xtol: x is the root to within xtol
             * (checked before the line search, which cannot decrease ||F||
             * once it is at rounding level). */
            converged = 1;
            break;
        }
        if (st < 0) {
            /* Singular Jacobian: steepest descent on ||F||^2 / 2, dx = -J^T F. */
            for (j = 0; j < n; ++j) {
                dx[j] = 0.0;
                for (i = 0; i < n; ++i) dx[j] -= J[i * n + j] * f[i];
            }
        }
        for (h = 0; h < KERF_NEWTON_HALVINGS; ++h) {
            for (i = 0; i < n; ++i) xn[i] = xc[i] + lambda * dx[i];
            project(n, xn, lo, hi);
            KERF_TRY(calln(fn, ctx, n, xn, fnew, NULL, report));
            if (sumsq(n, fnew) <= (1.0 - KERF_NEWTON_ARMIJO * lambda) * phi) {
                accepted = 1;
                break;
            }
            lambda *= 0.5;
        }
        if (!accepted) break;
        for (i = 0; i < n; ++i) step = fmax(step, fabs(xn[i] - xc[i]));
        memcpy(xc, xn, n * sizeof(double));
        KERF_TRY(calln(fn, ctx, n, xc, f, J, report));
        phi = sumsq(n, f);
        if (h == 0 && st >= 0 && step <= o.xtol) {
            converged = 1;
            break;
        }
    }
    if (report) {
        report->iterations = it > o.max_iterations ? o.max_iterations : it;
        report->residual = maxabs(n, f);
    }
    if (!converged)
        return kerf__fail(report, KERF_ERR_NO_CONVERGENCE, 2, -1,
                          "Newton did not converge (max|F| = %g after %u iterations)",
                          maxabs(n, f), it > o.max_iterations ? o.max_iterations : it);
    memcpy(x, xc, n * sizeof(double));
    return kerf__done(report, KERF_OK);
}
