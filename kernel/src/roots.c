/*
 * roots.c - all real roots on [0, 1] of a polynomial in Bernstein form.
 *
 * Method: recursive de Casteljau subdivision with Descartes' rule of signs
 * for the Bernstein basis (the number of roots in an interval is at most, and
 * of the same parity as, the number of sign changes of its coefficients; the
 * convex-hull property is the case of no change):
 *   - all coefficients beyond the rounding bound and of one strict sign: no
 *     root, the interval is dropped;
 *   - exactly one sign change with both end coefficients significant: exactly
 *     one simple root, refined by bracketed Newton (kerf_newton_solve1) on the
 *     local coefficients;
 *   - otherwise split at the midpoint; an interval narrower than tol that
 *     still cannot be excluded holds a multiple root or a cluster narrower than
 *     tol, reported once at its point of least |p|.
 * The rounding bound is KERF_ROOTS_ROUNDING * (n + 1) * DBL_EPSILON * max|c_i|
 * of the input: coefficients within it are treated as possibly zero, which is
 * what makes double roots (where p touches zero) findable in floating point.
 * Clustered roots farther apart than tol are separated by the subdivision.
 *
 * References: Lane & Riesenfeld, "Bounds on a polynomial", BIT 1981; Mørken &
 * Reimers, "An unconditionally convergent method for computing zeros of
 * splines and polynomials", Math. Comp. 2007; DESIGN.md (roots module).
 */
#include <float.h>
#include <string.h>

#include "internal.h"

/* Safety factor on the de Casteljau rounding-error bound (n+1) eps max|c|. */
#define KERF_ROOTS_ROUNDING 8.0
/* Subdivision depth limit: 2^-60 is below any useful tol. */
#define KERF_ROOTS_MAX_DEPTH 60

typedef struct {
    size_t n;
    double bound;
    double tol;
    double *out;
    size_t cap;
    size_t count;
    /* The last root came from an unresolvable interval ending at last_hi
     * with |p| = last_val: an adjacent one is the same (numerically zero)
     * stretch and is merged into it. */
    int zero_open;
    double last_hi;
    double last_val;
} roots_ctx;

typedef struct {
    size_t n;
    const double *c;
} local_poly;

/* Value and derivative of a Bernstein polynomial at s by de Casteljau. */
static void bern_eval_d(size_t n, const double *c, double s, double *f, double *df)
{
    double tmp[KERF_ROOTS_MAX_DEGREE + 1];
    size_t r, i;
    memcpy(tmp, c, (n + 1) * sizeof(double));
    for (r = 1; r < n; ++r)
        for (i = 0; i <= n - r; ++i) tmp[i] = (1.0 - s) * tmp[i] + s * tmp[i + 1];
    if (n == 0) {
        *f = tmp[0];
        *df = 0.0;
        return;
    }
    *df = (double)n * (tmp[1] - tmp[0]);
    *f = (1.0 - s) * tmp[0] + s * tmp[1];
}

static int local_fn(void *ctx, double s, double *f, double *df)
{
    const local_poly *p = (const local_poly *)ctx;
    bern_eval_d(p->n, p->c, s, f, df);
    return 0;
}

static void push_root(roots_ctx *rc, double t)
{
    rc->zero_open = 0;
    if (rc->count > 0 && fabs(t - rc->out[rc->count - 1]) <= rc->tol) return;
    if (rc->count < rc->cap) rc->out[rc->count] = t;
    ++rc->count;
}

/* An interval that cannot be excluded and cannot be resolved further: report
 * its point of least |p|, merged with an adjacent such interval. */
static void push_unresolved(roots_ctx *rc, const double *c, double lo, double hi)
{
    size_t n = rc->n;
    double best = fabs(c[0]), bt = lo, f, df;
    bern_eval_d(n, c, 0.5, &f, &df);
    if (fabs(f) < best) {
        best = fabs(f);
        bt = 0.5 * (lo + hi);
    }
    if (fabs(c[n]) < best) {
        best = fabs(c[n]);
        bt = hi;
    }
    if (rc->zero_open && rc->count > 0 && lo == rc->last_hi) {
        if (best < rc->last_val && rc->count <= rc->cap) {
            rc->out[rc->count - 1] = bt;
            rc->last_val = best;
        }
        rc->last_hi = hi;
        return;
    }
    push_root(rc, bt);
    rc->zero_open = 1;
    rc->last_hi = hi;
    rc->last_val = best;
}

void kerf__bern_halve(size_t n, const double *c, double *left, double *right)
{
    double tmp[KERF_ROOTS_MAX_DEGREE + 1];
    size_t r, i;
    memcpy(tmp, c, (n + 1) * sizeof(double));
    left[0] = tmp[0];
    right[n] = tmp[n];
    for (r = 1; r <= n; ++r) {
        for (i = 0; i <= n - r; ++i) tmp[i] = 0.5 * (tmp[i] + tmp[i + 1]);
        left[r] = tmp[0];
        right[n - r] = tmp[n - r];
    }
}

static void isolate(roots_ctx *rc, const double *c, double lo, double hi, int depth)
{
    size_t n = rc->n, i, changes = 0;
    int all_pos = 1, all_neg = 1, all_small = 1, prev = 0;
    double left[KERF_ROOTS_MAX_DEGREE + 1], right[KERF_ROOTS_MAX_DEGREE + 1];
    for (i = 0; i <= n; ++i) {
        double v = c[i];
        int sg = v > rc->bound ? 1 : (v < -rc->bound ? -1 : 0);
        if (sg <= 0) all_pos = 0;
        if (sg >= 0) all_neg = 0;
        if (sg != 0) {
            all_small = 0;
            if (prev != 0 && sg != prev) ++changes;
            prev = sg;
        }
    }
    if (all_pos || all_neg) return;
    if (all_small) {
        /* p is zero to working precision on the whole interval. */
        push_unresolved(rc, c, lo, hi);
        return;
    }
    if (changes == 1 && fabs(c[0]) > rc->bound && fabs(c[n]) > rc->bound) {
        /* Exactly one simple root: bracketed Newton on the local coefficients. */
        local_poly lp;
        kerf_newton_options o = KERF_NEWTON_OPTIONS_INIT;
        double s = 0.5;
        lp.n = n;
        lp.c = c;
        o.xtol = 0.5 * rc->tol / (hi - lo);
        o.max_iterations = 200;
        if (kerf_newton_solve1(local_fn, &lp, 0.0, 1.0, 0.5, &o, &s, NULL) == KERF_OK) {
            push_root(rc, lo + s * (hi - lo));
            return;
        }
    }
    if (hi - lo <= rc->tol || depth >= KERF_ROOTS_MAX_DEPTH) {
        push_unresolved(rc, c, lo, hi);
        return;
    }
    kerf__bern_halve(n, c, left, right);
    isolate(rc, left, lo, 0.5 * (lo + hi), depth + 1);
    isolate(rc, right, 0.5 * (lo + hi), hi, depth + 1);
}

kerf_status kerf_bernstein_roots(size_t degree, const double *coeffs, double tol,
                                 double *roots, size_t capacity, size_t *count,
                                 kerf_report *report)
{
    roots_ctx rc;
    double mx = 0.0;
    size_t i;
    KERF_BEGIN(report);
    if (degree > KERF_ROOTS_MAX_DEGREE)
        return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "degree %zu exceeds %d", degree,
                          KERF_ROOTS_MAX_DEGREE);
    KERF_TRY(kerf__check_ptr(coeffs, 2, "coeffs", report));
    if (!(tol > 0.0) || !kerf__finite(tol))
        return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "tol must be positive and finite");
    if (capacity > 0) KERF_TRY(kerf__check_ptr(roots, 4, "roots", report));
    KERF_TRY(kerf__check_ptr(count, 6, "count", report));
    for (i = 0; i <= degree; ++i) {
        if (!kerf__finite(coeffs[i]))
            return kerf__fail(report, KERF_ERR_NONFINITE, 2, (long long)i,
                              "coefficient %zu is not finite", i);
        mx = fmax(mx, fabs(coeffs[i]));
    }
    if (mx == 0.0)
        return kerf__fail(report, KERF_ERR_DEGENERATE, 2, -1,
                          "the polynomial is identically zero");
    {
        double local[KERF_ROOTS_MAX_DEGREE + 1];
        rc.n = degree;
        rc.bound = KERF_ROOTS_ROUNDING * (double)(degree + 1) * DBL_EPSILON * mx;
        rc.tol = tol;
        rc.cap = degree + 1;
        rc.count = 0;
        rc.zero_open = 0;
        rc.last_hi = 0.0;
        rc.last_val = 0.0;
        rc.out = local;
        isolate(&rc, coeffs, 0.0, 1.0, 0);
        if (rc.count > rc.cap)
            return kerf__fail(report, KERF_ERR_NO_CONVERGENCE, 2, (long long)rc.count,
                              "more unresolvable roots than the degree: the polynomial is "
                              "numerically zero on a wide range");
        if (rc.count > capacity)
            return kerf__fail(report, KERF_ERR_BUFFER, 5, (long long)rc.count,
                              "%zu roots found, capacity is %zu", rc.count, capacity);
        if (rc.count) memcpy(roots, local, rc.count * sizeof(double));
        *count = rc.count;
    }
    return kerf__done(report, KERF_OK);
}
