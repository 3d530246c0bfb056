/* The solvers: constrained least squares on small dense systems, the
 * Bernstein-form root finder, and both Newton solvers on a polynomial
 * system read from the input (its callback aborting sometimes). */
#include "contract.h"
#include "input.h"

#define LMAX 6

typedef struct {
    double c[KERF_NEWTON_MAX_DIM][4]; /* f_i(x) = c0 + c1 x_i + c2 x_i^2 + c3 x_{i+1} */
    size_t n;
    int abort_at; /* the call that aborts, 0: none */
    int calls;
} poly;

static int fn1(void *ctx, double x, double *f, double *df)
{
    poly *p = ctx;
    if (++p->calls == p->abort_at) return 7;
    *f = p->c[0][0] + x * (p->c[0][1] + x * p->c[0][2]);
    *df = p->c[0][1] + 2 * x * p->c[0][2];
    return 0;
}

static int fnn(void *ctx, const double *x, double *f, double *jac)
{
    poly *p = ctx;
    size_t i, j, n = p->n;
    if (++p->calls == p->abort_at) return 7;
    for (i = 0; i < n; ++i) {
        size_t k = (i + 1) % n;
        f[i] = p->c[i][0] + x[i] * (p->c[i][1] + x[i] * p->c[i][2]) + p->c[i][3] * x[k];
        if (!jac) continue;
        for (j = 0; j < n; ++j) jac[i * n + j] = 0.0;
        jac[i * n + i] = p->c[i][1] + 2 * x[i] * p->c[i][2];
        jac[i * n + k] += p->c[i][3];
    }
    return 0;
}

static void lsq(fuzz_in *in)
{
    double a[LMAX * LMAX], b[LMAX * 2], c[LMAX * LMAX], dd[LMAX * 2], x[LMAX * 2];
    size_t rows = fuzz_u8(in) % (LMAX + 1), cols = fuzz_u8(in) % (LMAX + 1), rhs = fuzz_u8(in) % 3,
           cons = fuzz_u8(in) % 3, i;
    kerf_report r = KERF_REPORT_INIT;
    kerf_status st;
    for (i = 0; i < LMAX * LMAX; ++i) a[i] = fuzz_num(in);
    for (i = 0; i < LMAX * LMAX; ++i) c[i] = fuzz_num(in);
    for (i = 0; i < LMAX * 2; ++i) b[i] = fuzz_num(in), dd[i] = fuzz_num(in);
    if (cons > cols) cons = cols;
    if (rows * cols > LMAX * LMAX || cons * cols > LMAX * LMAX) return;
    FUZZ_CALL(x, cols * rhs, kerf_lsq_solve(rows, cols, a, rhs, b, cons, cons ? c : NULL, cons ? dd : NULL, NULL, x, &r));
}

static void roots(fuzz_in *in)
{
    double coeffs[KERF_ROOTS_MAX_DEGREE + 2], out[KERF_ROOTS_MAX_DEGREE + 2];
    size_t degree = fuzz_u8(in), i, count = 0;
    kerf_report r = KERF_REPORT_INIT;
    kerf_status st;
    double tol = fuzz_u8(in) & 1 ? fuzz_num(in) : 1e-12;
    if (degree > KERF_ROOTS_MAX_DEGREE + 1) degree %= 16;
    for (i = 0; i <= degree; ++i) coeffs[i] = fuzz_num(in);
    FUZZ_CALL(out, KERF_ROOTS_MAX_DEGREE + 2,
              kerf_bernstein_roots(degree, coeffs, tol, out, fuzz_u8(in) % (KERF_ROOTS_MAX_DEGREE + 2), &count, &r));
    for (i = 1; st >= 0 && i < count; ++i)
        if (!(out[i - 1] < out[i])) fuzz_fail("roots not distinct and ascending", st, &r);
    for (i = 0; st >= 0 && i < count; ++i)
        if (!(out[i] >= 0.0 && out[i] <= 1.0)) fuzz_fail("a root outside [0, 1]", st, &r);
}

static void newton(fuzz_in *in)
{
    poly p;
    double lo[KERF_NEWTON_MAX_DIM], hi[KERF_NEWTON_MAX_DIM], x0[KERF_NEWTON_MAX_DIM], x[KERF_NEWTON_MAX_DIM];
    kerf_newton_options o = KERF_NEWTON_OPTIONS_INIT;
    kerf_report r = KERF_REPORT_INIT;
    kerf_status st;
    uint8_t flags = fuzz_u8(in);
    size_t i, j;
    p.n = 1 + fuzz_u8(in) % (KERF_NEWTON_MAX_DIM + 1);
    p.abort_at = flags & 1 ? fuzz_u8(in) % 8 : 0;
    p.calls = 0;
    for (i = 0; i < KERF_NEWTON_MAX_DIM; ++i) {
        for (j = 0; j < 4; ++j) p.c[i][j] = fuzz_num(in);
        lo[i] = fuzz_num(in);
        hi[i] = lo[i] + fabs(fuzz_num(in));
        x0[i] = fuzz_num(in);
    }
    o.max_iterations = fuzz_u8(in);
    o.xtol = flags & 2 ? fuzz_num(in) : o.xtol;
    o.ftol = flags & 4 ? fuzz_num(in) : o.ftol;
    FUZZ_CALL(x, 1, kerf_newton_solve1(fn1, &p, lo[0], hi[0], flags & 8 ? x0[0] : 0.5 * (lo[0] + hi[0]), &o, x, &r));
    p.calls = 0;
    FUZZ_CALL(x, KERF_NEWTON_MAX_DIM, kerf_newton_solve(p.n, fnn, &p, flags & 16 ? lo : NULL, flags & 16 ? hi : NULL,
                                                        x0, &o, x, &r));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in in = { data, size };
    switch (fuzz_u8(&in) % 3) {
    case 0: lsq(&in); break;
    case 1: roots(&in); break;
    default: newton(&in); break;
    }
    return 0;
}
