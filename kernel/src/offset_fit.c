/*
 * offset_fit.c - the fitting method (KERF_OFFSET_FIT): a clamped uniform
 * cubic B-spline of m spans fitted to the exact offset of a progenitor piece
 * by least squares, end points interpolated and end tangents kept, on
 * chord-length parameters refined by parameter correction.  The driver
 * (offset_curve.c) chooses m and measures the spans.
 */
#include <float.h>
#include <string.h>

#include "offset_internal.h"

/* Parameter-correction passes of the spline fit. */
#define KERF_OFF_PARAM_PASSES_FIT 2
/* Samples per span of the spline fit. */
#define KERF_OFF_FIT_PER_SPAN 8

/* The spline fit of fit_spline, its arrays: K samples sp of the exact
 * offset at progenitor parameters ss and spline parameters u; the clamped
 * cubic's ncp control points cp and knots; the least-squares system. */
typedef struct {
    size_t m, K, ncp, cols, rows;
    double *Am, *rhs, *x, *u, *sp, *ss, *cp, *knots;
    double T0[2], T1[2], p0[2], p1[2];
    kerf_bspline view;
} spline_fit;

/* The end points and tangents, the samples and their chord-length
 * parameters, the knots of F on [A, B]. */
static void fit_setup(spline_fit *F, const kerf__prog *P, double A, double B)
{
    size_t i, k, K = F->K, ncp = F->ncp;
    kerf__odata o0, o1, om;
    double tot = 0.0;
    kerf__offset_data(P, A, &o0);
    kerf__offset_data(P, B, &o1);
    kerf__offset_data(P, 0.5 * (A + B), &om);
    for (k = 0; k < 2; ++k) {
        double sg = om.g < 0 ? -1.0 : 1.0;
        F->T0[k] = sg * o0.r1[k] / hypot(o0.r1[0], o0.r1[1]);
        F->T1[k] = sg * o1.r1[k] / hypot(o1.r1[0], o1.r1[1]);
        F->p0[k] = o0.p[k];
        F->p1[k] = o1.p[k];
    }
    for (i = 0; i < K; ++i) {
        kerf__odata o;
        F->ss[i] = A + (B - A) * (double)i / (double)(K - 1);
        kerf__offset_data(P, F->ss[i], &o);
        F->sp[2 * i] = o.p[0];
        F->sp[2 * i + 1] = o.p[1];
    }
    F->u[0] = 0.0;
    for (i = 1; i < K; ++i) {
        tot += hypot(F->sp[2 * i] - F->sp[2 * i - 2], F->sp[2 * i + 1] - F->sp[2 * i - 1]);
        F->u[i] = tot;
    }
    for (i = 0; i < K; ++i) F->u[i] = tot > 0 ? F->u[i] / tot : (double)i / (double)(K - 1);
    for (i = 0; i < 4; ++i) {
        F->knots[i] = 0.0;
        F->knots[ncp + i] = 1.0;
    }
    for (i = 1; i < F->m; ++i) F->knots[3 + i] = (double)i / (double)F->m;
    F->view.degree = 3;
    F->view.dim = 2;
    F->view.count = ncp;
    F->view.points = F->cp;
    F->view.weights = NULL;
    F->view.knot_count = ncp + 4;
    F->view.knots = F->knots;
    F->view.periodic = 0;
}

/* The least-squares rows at the samples' parameters: basis values N_j(u_i)
 * by evaluating with unit control values; the known part p0 (N0 + N1) +
 * p1 (N_{m+1} + N_{m+2}) on the right. */
static void fit_rows(spline_fit *F)
{
    size_t i, j, k, ncp = F->ncp, cols = F->cols;
    memset(F->Am, 0, F->rows * cols * sizeof(double));
    for (i = 0; i < F->K; ++i) {
        double N[KERF_OFF_FIT_MAX_SPANS + 3];
        for (j = 0; j < ncp; ++j) {
            double val[2];
            size_t q;
            for (q = 0; q < 2 * ncp; ++q) F->cp[q] = 0.0;
            F->cp[2 * j] = 1.0;
            kerf_bspline_eval(&F->view, F->u[i], val, NULL);
            N[j] = val[0];
        }
        for (k = 0; k < 2; ++k) {
            size_t row = 2 * i + k;
            F->rhs[row] = F->sp[2 * i + k] - F->p0[k] * (N[0] + N[1]) - F->p1[k] * (N[ncp - 2] + N[ncp - 1]);
            F->Am[row * cols + 0] = F->T0[k] * N[1];
            F->Am[row * cols + 1] = -F->T1[k] * N[ncp - 2];
            for (j = 2; j + 2 < ncp + 1 && j <= F->m; ++j) F->Am[row * cols + 2 + 2 * (j - 2) + k] = N[j];
        }
    }
}

/* The control points from the solution x, then each sample's parameter
 * moved to its nearest point on the spline (parameter correction). */
static void fit_correct(spline_fit *F)
{
    size_t i, j, k, ncp = F->ncp;
    const double *x = F->x, *sp = F->sp;
    for (k = 0; k < 2; ++k) {
        F->cp[k] = F->p0[k];
        F->cp[2 + k] = F->p0[k] + x[0] * F->T0[k];
        F->cp[2 * (ncp - 2) + k] = F->p1[k] - x[1] * F->T1[k];
        F->cp[2 * (ncp - 1) + k] = F->p1[k];
        for (j = 2; j <= F->m; ++j) F->cp[2 * j + k] = x[2 + 2 * (j - 2) + k];
    }
    for (i = 1; i + 1 < F->K; ++i) {
        int it;
        for (it = 0; it < 2; ++it) {
            double dv[6], f, fp, *u = &F->u[i];
            kerf_bspline_deriv(&F->view, 2, *u, dv, NULL);
            f = (dv[0] - sp[2 * i]) * dv[2] + (dv[1] - sp[2 * i + 1]) * dv[3];
            fp = dv[2] * dv[2] + dv[3] * dv[3] + (dv[0] - sp[2 * i]) * dv[4] + (dv[1] - sp[2 * i + 1]) * dv[5];
            if (fp > 0) *u -= f / fp;
            if (*u < 0) *u = 0;
            if (*u > 1) *u = 1;
        }
    }
}

/* The spans as Bezier segments, their progenitor ranges from the samples'
 * parameters: at each junction ub the interpolated (u_i, s_i), then the
 * foot point of the junction. */
static void fit_spans(const spline_fit *F, const kerf__prog *P, double A, double B, kerf__oseg *spans, double *ranges)
{
    size_t i, j, k, m = F->m, K = F->K;
    const double *u = F->u, *ss = F->ss;
    for (k = 0; k < m; ++k) {
        double h[KERF_SEG_DOUBLES], a, b, ub = (double)(k + 1) / (double)m;
        kerf__bspline_span_bezier(&F->view, (double)k / (double)m, h, &a, &b);
        spans[k].degree = 3;
        spans[k].rational = 0;
        memcpy(spans[k].pts, h, 8 * sizeof(double));
        for (j = 0; j < 4; ++j) spans[k].w[j] = 1.0;
        if (k + 1 == m) {
            ranges[k + 1] = B;
        } else {
            double guess;
            for (i = 1; i < K && u[i] < ub; ++i) continue;
            guess = (i >= K || u[i] <= u[i - 1]) ? ss[i - 1]
                                                 : ss[i - 1] + (ss[i] - ss[i - 1]) * (ub - u[i - 1]) / (u[i] - u[i - 1]);
            guess = kerf__off_foot_param(P, h + 3 * 2, guess, 0.0, 1.0, 0.0, NULL);
            ranges[k + 1] = guess < A ? A : (guess > B ? B : guess);
        }
    }
    ranges[0] = A;
}

/* Fit o on [A, B] with a clamped uniform cubic B-spline of m spans: end
 * points interpolated, end tangents along the offset's (c1 = p0 + al T0,
 * c_{m+1} = p1 - be T1), interior points free; least squares on chord-length
 * parameters refined by parameter correction.  Writes the m spans and their
 * progenitor ranges; 0, 1 when the least squares failed, -1 when out of
 * memory. */
int kerf__off_fit_spline(const kerf__prog *P, double A, double B, size_t m, const kerf_allocator *alloc,
                         kerf__oseg *spans, double *ranges)
{
    spline_fit F;
    size_t pass;
    int r = 0;
    memset(&F, 0, sizeof F);
    F.m = m;
    F.K = KERF_OFF_FIT_PER_SPAN * m + 8;
    F.ncp = m + 3;
    F.cols = 2 + 2 * (m - 1);
    F.rows = 2 * F.K;
    F.Am = (double *)kerf__alloc(alloc, F.rows * F.cols * sizeof(double));
    F.rhs = (double *)kerf__alloc(alloc, F.rows * sizeof(double));
    F.x = (double *)kerf__alloc(alloc, F.cols * sizeof(double));
    F.u = (double *)kerf__alloc(alloc, F.K * sizeof(double));
    F.sp = (double *)kerf__alloc(alloc, 2 * F.K * sizeof(double));
    F.ss = (double *)kerf__alloc(alloc, F.K * sizeof(double));
    F.cp = (double *)kerf__alloc(alloc, 2 * F.ncp * sizeof(double));
    F.knots = (double *)kerf__alloc(alloc, (F.ncp + 4) * sizeof(double));
    if (!F.Am || !F.rhs || !F.x || !F.u || !F.sp || !F.ss || !F.cp || !F.knots) {
        r = -1;
    } else {
        fit_setup(&F, P, A, B);
        for (pass = 0; pass <= KERF_OFF_PARAM_PASSES_FIT && r == 0; ++pass) {
            fit_rows(&F);
            if (kerf_lsq_solve(F.rows, F.cols, F.Am, 1, F.rhs, 0, NULL, NULL, alloc, F.x, NULL) < 0)
                r = 1;
            else
                fit_correct(&F);
        }
        if (r == 0) fit_spans(&F, P, A, B, spans, ranges);
    }
    kerf__free(alloc, F.Am);
    kerf__free(alloc, F.rhs);
    kerf__free(alloc, F.x);
    kerf__free(alloc, F.u);
    kerf__free(alloc, F.sp);
    kerf__free(alloc, F.ss);
    kerf__free(alloc, F.cp);
    kerf__free(alloc, F.knots);
    return r;
}
