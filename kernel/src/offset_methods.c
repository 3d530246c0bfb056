/*
 * offset_methods.c - the approximation methods of the seeds, each fitting one
 * output segment to the exact offset o of a progenitor piece [a, b] (local
 * parameter u in [0, 1]).  The driver (offset_curve.c) measures the result
 * and chooses the pieces.  End data: p = o, T = sign(1 + d k) r'/|r'| (the
 * sign taken inside the piece, so a cusp end gets its limit direction), and
 * the offset curvature k_o = k/|1 + d k| (seed 002 13.6-13.8; seed 001 writes
 * k/(1 - d k) for its opposite normal).  Cross products are a x b =
 * a.x b.y - a.y b.x; N = (-T.y, T.x) is the left normal.
 *
 *  tiller-hanson (seed 002 13.2.3, Tiller & Hanson 1984): offset each leg of
 *      the piece's control polygon by d along the leg's normal, intersect
 *      consecutive offset legs; the progenitor's weights are kept.
 *  hoschek-cubic (seed 000): W0 = p0, W1 = p0 + l1 T0, W2 = p1 - l2 T1, W3 = p1;
 *      l1, l2 by linear least squares on KERF_OFF_FIT_SAMPLES offset points,
 *      with chord-length parameters refined by KERF_OFF_PARAM_PASSES passes of
 *      parameter correction (each point's parameter moved to its nearest
 *      point on the current fit).
 *  klass (seed 000): the same cubic with l1, l2 such that the end curvatures
 *      equal k_o (1/k = 1/k~ - d): F1 = (2/3)(T0 x D - l2 T0 x T1) - k0 l1^2,
 *      F2 = (2/3)(D x T1 - l1 T0 x T1) - k1 l2^2 (D = p1 - p0), solved by
 *      Newton from the hoschek-cubic solution; where Newton fails, the
 *      positive root of the same system nearest that start (pnc-cubic's
 *      scan), and only without one the hoschek cubic (G1).
 *  pnc-cubic (seed 001 2.3.1, de Boor-Hollig-Sabin): the same equations
 *      (2.2, 2.3); all positive solutions are found by reducing to one
 *      unknown, l1(l2) = sqrt((2/3)(T0 x D - l2 T0 x T1)/k0), scanning
 *      KERF_OFF_SCAN values of l2 and bisecting sign changes; the solution
 *      nearest the least-squares one is taken.  Where none exists (data with
 *      inflections, long pieces) the hoschek-cubic (G1) segment is the
 *      documented fallback.
 *  hoschek-quintic (seed 000): G2 ends, W1 = p0 + l1 D0/5,
 *      W2 = 2 W1 - W0 + (l1^2 A0 + m1 D0)/20 (and mirrored at the end), with
 *      D0 = |D| T0 and A0 = |D|^2 k0 N0 (geometric end data); m1, m2 by linear
 *      least squares for given l1, l2, and l1, l2 by a Nelder-Mead minimiser
 *      of the maximum deviation.
 *  hoschek-rational (seed 000): W1 = p0 + (l1/b1) T0, W2 = p1 - (l2/b2) T1,
 *      weights 1, b1, b2, 1; the denominator-weighted residual is linear in
 *      (b1, b2, l1, l2): least squares, with parameter correction.
 *  pnc-quintic (seed 001 2.2.1): local quadratics at each end (b1 = p + l T,
 *      l^2 = (1/2)(T x (b2 - p))/k, b2 = the point of the osculating circle
 *      nearest the other end point), elevated to degree 5; the three control
 *      points of each end make the quintic.
 *  pnc-rational (seed 001 2.2.2): the same with the local solutions the
 *      osculating circular arcs (rational quadratics), a rational quintic.
 *  pnc-quartic (seed 001 2.3.2): b0 = p0, b1 = p0 + l T0, b3 = p1 - g T1,
 *      b4 = p1, l^2 = (3/4)(T0 x (b2 - p0))/k0, g^2 = (3/4)(T1 x (b2 - p1))/k1,
 *      with the heuristic b2 = (p0 + p1)/4 + X/2, X the intersection of the end
 *      tangents (inside the triangle p0 X p1, so both signs are right for
 *      convex data).
 *  fit (seed 000 "fitting method"): see kerf__off_fit_spline in
 *      offset_fit.c (a least-squares cubic B-spline per piece).
 *  exact: lines (collinear, monotone control polygons: translate by d n) and
 *      circular arcs (rational segments with |A - C w|^2 - R^2 w^2 = 0: scale
 *      the control points about the centre by (R + s d)/R, s = +1 for a
 *      counter-clockwise arc), one segment of the input's degree.
 */
#include <float.h>
#include <string.h>

#include "offset_internal.h"

/* Parameter-correction passes of the least-squares methods. */
#define KERF_OFF_PARAM_PASSES 3
/* ...of the rational cubic, which starts from the G2 cubic's parameters. */
#define KERF_OFF_PARAM_PASSES_RAT 1
/* Newton steps per parameter correction: of the least-squares passes; of the
 * samples' parameters on the G2 cubic, where the rational cubic starts (4
 * instead of 2 took the bench set from 227 to 221 control points and 240
 * random cubic offsets from 5172 to 5022); between the rational cubic's
 * passes (1 did as well as 2 there). */
#define KERF_OFF_CORRECT_STEPS 2
#define KERF_OFF_CORRECT_STEPS_G2 4
#define KERF_OFF_CORRECT_STEPS_RAT 1
/* Values of l2 scanned for the positive solutions of the G2 cubic equations. */
#define KERF_OFF_SCAN 64
/* Nelder-Mead iterations of the quintic's l1, l2 search. */
#define KERF_OFF_NM_ITERS 60

double kerf__offset_order(int method)
{
    switch (method) {
    case KERF_OFFSET_TILLER_HANSON: return 2.0;
    case KERF_OFFSET_HOSCHEK_CUBIC: return 4.0;
    case KERF_OFFSET_HOSCHEK_RATIONAL: return 4.0;
    case KERF_OFFSET_KLASS:
    case KERF_OFFSET_PNC_CUBIC: return 6.0;
    case KERF_OFFSET_HOSCHEK_QUINTIC: return 6.0;
    default: return 4.0;
    }
}

void kerf__off_end_data(const kerf__prog *P, double a, double b, kerf__ends *e, int with_samples)
{
    kerf__odata o0, o1, om;
    double sg;
    int i;
    kerf__offset_data(P, a, &o0);
    kerf__offset_data(P, b, &o1);
    kerf__offset_data(P, 0.5 * (a + b), &om);
    sg = om.g < 0 ? -1.0 : 1.0; /* the piece is regular: g keeps its sign inside */
    {
        double v0 = kerf__len(o0.r1[0], o0.r1[1]), v1 = kerf__len(o1.r1[0], o1.r1[1]);
        e->T0[0] = sg * o0.r1[0] / v0;
        e->T0[1] = sg * o0.r1[1] / v0;
        e->T1[0] = sg * o1.r1[0] / v1;
        e->T1[1] = sg * o1.r1[1] / v1;
    }
    memcpy(e->p0, o0.p, sizeof e->p0);
    memcpy(e->p1, o1.p, sizeof e->p1);
    e->k0 = o0.k;
    e->k1 = o1.k;
    e->D[0] = e->p1[0] - e->p0[0];
    e->D[1] = e->p1[1] - e->p0[1];
    e->chord = kerf__len(e->D[0], e->D[1]);
    if (with_samples)
        for (i = 0; i < KERF_OFF_FIT_SAMPLES; ++i)
            kerf__offset_point(P, a + (b - a) * (i + 1.0) / (KERF_OFF_FIT_SAMPLES + 1.0), e->s[i]);
}

static void set_cubic(kerf__oseg *S, const kerf__ends *e, double l1, double l2)
{
    S->degree = 3;
    S->rational = 0;
    S->pts[0] = e->p0[0];
    S->pts[1] = e->p0[1];
    S->pts[2] = e->p0[0] + l1 * e->T0[0];
    S->pts[3] = e->p0[1] + l1 * e->T0[1];
    S->pts[4] = e->p1[0] - l2 * e->T1[0];
    S->pts[5] = e->p1[1] - l2 * e->T1[1];
    S->pts[6] = e->p1[0];
    S->pts[7] = e->p1[1];
    S->w[0] = S->w[1] = S->w[2] = S->w[3] = 1.0;
}

/* Chord-length parameters of the samples between the end points. */
static void chord_params(const kerf__ends *e, double *u)
{
    double acc[KERF_OFF_FIT_SAMPLES + 1], tot = 0.0, prev[2];
    int i;
    prev[0] = e->p0[0];
    prev[1] = e->p0[1];
    for (i = 0; i < KERF_OFF_FIT_SAMPLES; ++i) {
        tot += kerf__len(e->s[i][0] - prev[0], e->s[i][1] - prev[1]);
        acc[i] = tot;
        prev[0] = e->s[i][0];
        prev[1] = e->s[i][1];
    }
    tot += kerf__len(e->p1[0] - prev[0], e->p1[1] - prev[1]);
    for (i = 0; i < KERF_OFF_FIT_SAMPLES; ++i)
        u[i] = tot > 0 ? acc[i] / tot : (i + 1.0) / (KERF_OFF_FIT_SAMPLES + 1.0);
}

/* Move each parameter towards the nearest point of S (`steps` Newton steps). */
static void correct_params(const kerf__oseg *S0, const kerf__ends *e, double *u, int steps)
{
    int i, it;
    kerf__oeval T;
    const kerf__oeval *S = &T;
    kerf__oseg_prepare(S0, &T);
    for (i = 0; i < KERF_OFF_FIT_SAMPLES; ++i)
        for (it = 0; it < steps; ++it) {
            double q[6], f, fp;
            kerf__oeval_derivs(S, u[i], q);
            f = (q[0] - e->s[i][0]) * q[2] + (q[1] - e->s[i][1]) * q[3];
            fp = q[2] * q[2] + q[3] * q[3] + (q[0] - e->s[i][0]) * q[4] + (q[1] - e->s[i][1]) * q[5];
            if (fp > 0) u[i] -= f / fp;
            if (u[i] < 0) u[i] = 0;
            if (u[i] > 1) u[i] = 1;
        }
}

static void bern3(double u, double *B)
{
    double v = 1.0 - u;
    B[0] = v * v * v;
    B[1] = 3 * u * v * v;
    B[2] = 3 * u * u * v;
    B[3] = u * u * u;
}

/* Small dense least squares (the fitting's 2 or 4 columns, no
 * allocation).  The normal
 * equations of the column-scaled system by Cholesky when they are well
 * conditioned (smallest pivot >= KERF_OFF_NE_PIVOT of the largest: then the
 * condition number of A is below 1e3 and squaring it costs nothing that
 * matters); otherwise the kernel's Householder QR. */
#define KERF_OFF_NE_PIVOT 1e-6
static int small_lsq(size_t rows, size_t cols, const double *A, const double *b, double *x)
{
    double work[2 * KERF_OFF_FIT_SAMPLES * 8 + 64 * 8];
    double N[4][4], y[4], sc[4], pmax = 0.0, pmin = HUGE_VAL;
    size_t i, j, k;
    int ok = cols == 2 || cols == 4;
    if (ok) {
        /* A^T A and A^T b in one pass over the rows: the sums are
         * independent, so they run side by side instead of one after the
         * other (each is a chain of dependent additions) */
        double acc[4][5];
        memset(acc, 0, sizeof acc);
        if (cols == 4) {
            /* written out: the sums stay in registers */
            double s00 = 0, s01 = 0, s02 = 0, s03 = 0, s11 = 0, s12 = 0, s13 = 0, s22 = 0, s23 = 0, s33 = 0;
            double t0 = 0, t1 = 0, t2 = 0, t3 = 0;
            for (i = 0; i < rows; ++i) {
                const double *r = A + 4 * i, bi = b[i];
                s00 += r[0] * r[0];
                s01 += r[0] * r[1];
                s02 += r[0] * r[2];
                s03 += r[0] * r[3];
                s11 += r[1] * r[1];
                s12 += r[1] * r[2];
                s13 += r[1] * r[3];
                s22 += r[2] * r[2];
                s23 += r[2] * r[3];
                s33 += r[3] * r[3];
                t0 += r[0] * bi;
                t1 += r[1] * bi;
                t2 += r[2] * bi;
                t3 += r[3] * bi;
            }
            acc[0][0] = s00; acc[0][1] = s01; acc[0][2] = s02; acc[0][3] = s03;
            acc[1][1] = s11; acc[1][2] = s12; acc[1][3] = s13;
            acc[2][2] = s22; acc[2][3] = s23; acc[3][3] = s33;
            acc[0][4] = t0; acc[1][4] = t1; acc[2][4] = t2; acc[3][4] = t3;
        } else if (cols == 2) {
            double s00 = 0, s01 = 0, s11 = 0, t0 = 0, t1 = 0;
            for (i = 0; i < rows; ++i) {
                const double *r = A + 2 * i, bi = b[i];
                s00 += r[0] * r[0];
                s01 += r[0] * r[1];
                s11 += r[1] * r[1];
                t0 += r[0] * bi;
                t1 += r[1] * bi;
            }
            acc[0][0] = s00; acc[0][1] = s01; acc[1][1] = s11; acc[0][4] = t0; acc[1][4] = t1;
        }
        for (j = 0; ok && j < cols; ++j) {
            if (!(acc[j][j] > 0.0) || !kerf__finite(acc[j][j])) ok = 0;
            else sc[j] = 1.0 / sqrt(acc[j][j]);
        }
        for (j = 0; ok && j < cols; ++j) {
            for (k = j; k < cols; ++k) N[j][k] = N[k][j] = acc[j][k] * sc[j] * sc[k];
            y[j] = acc[j][4] * sc[j];
        }
    }
    if (ok) {
        /* Cholesky N = L L^T in place (lower triangle) */
        for (j = 0; ok && j < cols; ++j) {
            double dj = N[j][j];
            for (k = 0; k < j; ++k) dj -= N[j][k] * N[j][k];
            if (!(dj > 0.0)) {
                ok = 0;
                break;
            }
            if (dj > pmax) pmax = dj;
            if (dj < pmin) pmin = dj;
            N[j][j] = sqrt(dj);
            for (i = j + 1; i < cols; ++i) {
                double v = N[i][j];
                for (k = 0; k < j; ++k) v -= N[i][k] * N[j][k];
                N[i][j] = v / N[j][j];
            }
        }
        if (ok && pmin >= KERF_OFF_NE_PIVOT * pmax) {
            for (j = 0; j < cols; ++j) {
                double v = y[j];
                for (k = 0; k < j; ++k) v -= N[j][k] * y[k];
                y[j] = v / N[j][j];
            }
            for (j = cols; j-- > 0;) {
                double v = y[j];
                for (k = j + 1; k < cols; ++k) v -= N[k][j] * y[k];
                y[j] = v / N[j][j];
            }
            for (j = 0; j < cols; ++j) x[j] = y[j] * sc[j];
            return 0;
        }
    }
    if (kerf__lsq_work_size(rows, cols, 1, 0) > sizeof work / sizeof work[0]) return -1;
    return kerf__lsq_core(rows, cols, A, 1, b, 0, NULL, NULL, work, x, NULL) < 0 ? -1 : 0;
}

/* ---- Tiller-Hanson ----------------------------------------------------------- */

int kerf__off_fit_tiller_hanson(const kerf__prog *P, double a, double b, kerf__oseg *S)
{
    double l[KERF_SEG_DOUBLES], r[KERF_SEG_DOUBLES], q[KERF_SEG_DOUBLES], pts[(KERF_MAX_DEGREE + 1) * 2],
        w[KERF_MAX_DEGREE + 1], nrm[KERF_MAX_DEGREE][2];
    size_t n = P->n, i, st = P->stride;
    int have[KERF_MAX_DEGREE];
    /* the piece [a, b] as its own Bezier segment */
    kerf__split_rows(n, st, P->h, b, l, r);
    if (a > 0) {
        kerf__split_rows(n, st, l, a / b, r, q);
    } else {
        memcpy(q, l, (n + 1) * st * sizeof(double));
    }
    kerf__unpack(n + 1, 2, P->rational, q, pts, w);
    for (i = 0; i < n; ++i) {
        double dx = pts[2 * i + 2] - pts[2 * i], dy = pts[2 * i + 3] - pts[2 * i + 1], L = hypot(dx, dy);
        have[i] = L > 0;
        nrm[i][0] = have[i] ? dy / L : 0;
        nrm[i][1] = have[i] ? -dx / L : 0;
    }
    /* zero-length legs borrow the nearest neighbour's normal */
    for (i = 0; i < n; ++i)
        if (!have[i]) {
            size_t j;
            for (j = 1; j < n; ++j) {
                if (i >= j && have[i - j]) {
                    nrm[i][0] = nrm[i - j][0];
                    nrm[i][1] = nrm[i - j][1];
                    break;
                }
                if (i + j < n && have[i + j]) {
                    nrm[i][0] = nrm[i + j][0];
                    nrm[i][1] = nrm[i + j][1];
                    break;
                }
            }
            if (j == n) return 1;
        }
    S->degree = n;
    S->rational = P->rational;
    for (i = 0; i <= n; ++i) S->w[i] = P->rational ? w[i] : 1.0;
    S->pts[0] = pts[0] + P->d * nrm[0][0];
    S->pts[1] = pts[1] + P->d * nrm[0][1];
    S->pts[2 * n] = pts[2 * n] + P->d * nrm[n - 1][0];
    S->pts[2 * n + 1] = pts[2 * n + 1] + P->d * nrm[n - 1][1];
    for (i = 1; i < n; ++i) {
        /* lines x = A + s u and x = B + t v, u, v the leg directions */
        double A[2] = { pts[2 * i - 2] + P->d * nrm[i - 1][0], pts[2 * i - 1] + P->d * nrm[i - 1][1] };
        double B[2] = { pts[2 * i] + P->d * nrm[i][0], pts[2 * i + 1] + P->d * nrm[i][1] };
        double u[2] = { -nrm[i - 1][1], nrm[i - 1][0] }, v[2] = { -nrm[i][1], nrm[i][0] };
        double den = kerf__cross2(u, v);
        if (fabs(den) < 1e-12) {
            S->pts[2 * i] = pts[2 * i] + P->d * nrm[i][0];
            S->pts[2 * i + 1] = pts[2 * i + 1] + P->d * nrm[i][1];
        } else {
            double BA[2] = { B[0] - A[0], B[1] - A[1] }, s = kerf__cross2(BA, v) / den;
            S->pts[2 * i] = A[0] + s * u[0];
            S->pts[2 * i + 1] = A[1] + s * u[1];
        }
    }
    return 0;
}

/* ---- Hoschek cubic ------------------------------------------------------------ */

/* The Hoschek cubic in S after `passes` parameter corrections; u: room for
 * the samples' parameters (work). */
static int hoschek_cubic_solve(const kerf__ends *e, double *l1, double *l2, kerf__oseg *S, double *u, int passes)
{
    double A[2 * KERF_OFF_FIT_SAMPLES * 2], rhs[2 * KERF_OFF_FIT_SAMPLES], x[2];
    int pass, i, ok = 0;
    chord_params(e, u);
    *l1 = *l2 = e->chord / 3.0;
    for (pass = 0; pass <= passes; ++pass) {
        for (i = 0; i < KERF_OFF_FIT_SAMPLES; ++i) {
            double B[4];
            int c;
            bern3(u[i], B);
            for (c = 0; c < 2; ++c) {
                size_t row = (size_t)(2 * i + c);
                A[row * 2] = e->T0[c] * B[1];
                A[row * 2 + 1] = -e->T1[c] * B[2];
                rhs[row] = e->s[i][c] - e->p0[c] * (B[0] + B[1]) - e->p1[c] * (B[2] + B[3]);
            }
        }
        if (small_lsq(2 * KERF_OFF_FIT_SAMPLES, 2, A, rhs, x) != 0 || !(x[0] > 0) || !(x[1] > 0)) break;
        *l1 = x[0];
        *l2 = x[1];
        ok = 1;
        set_cubic(S, e, *l1, *l2);
        if (pass < passes) correct_params(S, e, u, KERF_OFF_CORRECT_STEPS); /* for the next pass */
    }
    set_cubic(S, e, *l1, *l2);
    return ok;
}

int kerf__off_fit_hoschek_cubic(const kerf__prog *P, double a, double b, kerf__oseg *S)
{
    kerf__ends e;
    double l1, l2, u[KERF_OFF_FIT_SAMPLES];
    kerf__off_end_data(P, a, b, &e, 1);
    if (!(e.chord > 0)) return 1;
    hoschek_cubic_solve(&e, &l1, &l2, S, u, KERF_OFF_PARAM_PASSES);
    return 0;
}

/* ---- the G2 cubic: Klass (Newton) and de Boor-Hollig-Sabin (all roots) ------- */

typedef struct {
    const kerf__ends *e;
} g2ctx;

static int g2_fn(void *ctx, const double *x, double *f, double *jac)
{
    const kerf__ends *e = ((const g2ctx *)ctx)->e;
    double c = kerf__cross2(e->T0, e->T1), tD = kerf__cross2(e->T0, e->D), Dt = kerf__cross2(e->D, e->T1);
    f[0] = (2.0 / 3.0) * (tD - x[1] * c) - e->k0 * x[0] * x[0];
    f[1] = (2.0 / 3.0) * (Dt - x[0] * c) - e->k1 * x[1] * x[1];
    if (jac) {
        jac[0] = -2.0 * e->k0 * x[0];
        jac[1] = -(2.0 / 3.0) * c;
        jac[2] = -(2.0 / 3.0) * c;
        jac[3] = -2.0 * e->k1 * x[1];
    }
    return 0;
}

/* Most positive root pairs of the reduced G2 system kept (it is a quartic
 * in l2 after squaring: at most four). */
#define KERF_OFF_G2_ROOTS 4
static int g2_roots(const kerf__ends *ep, double (*r)[2]);

/* Of the n >= 1 root pairs r, the index of the one nearest (l1, l2). */
static int nearest_root(double (*r)[2], int n, double l1, double l2)
{
    int i, k = 0;
    for (i = 1; i < n; ++i)
        if (fabs(r[i][0] - l1) + fabs(r[i][1] - l2) < fabs(r[k][0] - l1) + fabs(r[k][1] - l2)) k = i;
    return k;
}

int kerf__off_fit_klass(const kerf__prog *P, double a, double b, kerf__oseg *S)
{
    kerf__ends e;
    double l1, l2, u[KERF_OFF_FIT_SAMPLES], x0[2], x[2], lo[2], hi[2];
    g2ctx g;
    kerf_newton_options o = KERF_NEWTON_OPTIONS_INIT;
    kerf__off_end_data(P, a, b, &e, 1);
    if (!(e.chord > 0)) return 1;
    hoschek_cubic_solve(&e, &l1, &l2, S, u, KERF_OFF_PARAM_PASSES);
    g.e = &e;
    x0[0] = l1;
    x0[1] = l2;
    lo[0] = lo[1] = 1e-9 * e.chord;
    hi[0] = hi[1] = 3.0 * e.chord;
    o.xtol = 1e-15 * e.chord;
    o.max_iterations = 50;
    if (kerf_newton_solve(2, g2_fn, &g, lo, hi, x0, &o, x, NULL) == KERF_OK) {
        set_cubic(S, &e, x[0], x[1]);
    } else {
        /* where Newton fails from the hoschek start, the positive root of the
         * same system nearest that start (pnc-cubic's scan: the equations are
         * de Boor-Hollig-Sabin's), and only without one the hoschek-cubic
         * segment already in S (G1) */
        double r[KERF_OFF_G2_ROOTS][2];
        int n = g2_roots(&e, r);
        if (n < 0) n = 1;
        if (n > 0) {
            int k = nearest_root(r, n, l1, l2);
            set_cubic(S, &e, r[k][0], r[k][1]);
        }
    }
    return 0;
}

/* phi(l2) of the reduced G2 system, or NaN where l1 is not real. */
/* The reduced G2 system of end data e (k0 != 0):
 * l1(l2) = sqrt(q0 - q1 l2), phi(l2) = p0 - p1 l1 - k1 l2^2, with
 * q0 = (2/3) T0xD / k0, q1 = (2/3) T0xT1 / k0, p0 = (2/3) DxT1,
 * p1 = (2/3) T0xT1. */
typedef struct {
    double q0, q1, p0, p1, k1;
} g2sys;

static g2sys g2_system(const kerf__ends *e)
{
    g2sys g;
    double c = kerf__cross2(e->T0, e->T1);
    g.q0 = (2.0 / 3.0) * kerf__cross2(e->T0, e->D) / e->k0;
    g.q1 = (2.0 / 3.0) * c / e->k0;
    g.p0 = (2.0 / 3.0) * kerf__cross2(e->D, e->T1);
    g.p1 = (2.0 / 3.0) * c;
    g.k1 = e->k1;
    return g;
}

/* phi(l2) of the reduced G2 system, or NaN where l1 is not real. */
static double g2_phi(const g2sys *g, double l2, double *l1)
{
    double q = g->q0 - g->q1 * l2;
    if (!(q > 0)) return NAN;
    *l1 = sqrt(q);
    return g->p0 - g->p1 * *l1 - g->k1 * l2 * l2;
}

/* Whether phi(l2) < 0 (1), >= 0 (0) or undefined (-1), without its square
 * root: phi = A - B with A = p0 - k1 l2^2, B = p1 sqrt(q); where A and B
 * have one sign, by A^2 against B^2 = p1^2 q. */
static int g2_negative(const g2sys *g, double l2)
{
    double q = g->q0 - g->q1 * l2, A, B2;
    if (!(q > 0)) return -1;
    A = g->p0 - g->k1 * l2 * l2;
    B2 = g->p1 * g->p1 * q;
    if (g->p1 >= 0) return A <= 0 ? (A < 0 || g->p1 > 0) : A * A < B2;
    return A >= 0 ? 0 : A * A > B2;
}

/* The root of phi in [lo, hi], where it changes sign (flo, fhi: its values
 * there), by the Illinois variant of regula falsi: superlinear, and always
 * bracketed; it stops when the bracket is down to a few ulps or phi is
 * undefined inside (then the bracket's midpoint). */
#define KERF_OFF_ROOT_ITERS 100
static double g2_root(const g2sys *g, double lo, double flo, double hi, double fhi)
{
    int it, side = 0;
    double l1;
    for (it = 0; it < KERF_OFF_ROOT_ITERS && hi - lo > 4.0 * DBL_EPSILON * hi; ++it) {
        double m = (lo * fhi - hi * flo) / (fhi - flo), fm;
        if (!(m > lo && m < hi)) m = 0.5 * (lo + hi);
        fm = g2_phi(g, m, &l1);
        if (isnan(fm)) break;
        if (fm == 0.0) return m;
        if ((fm < 0) == (flo < 0)) {
            lo = m;
            flo = fm;
            if (side == -1) fhi *= 0.5;
            side = -1;
        } else {
            hi = m;
            fhi = fm;
            if (side == 1) flo *= 0.5;
            side = 1;
        }
    }
    return 0.5 * (lo + hi);
}

/* The positive solutions (l1, l2) of the G2 cubic's end conditions for the
 * end data e: the reduced equation phi(l2) = 0 scanned at KERF_OFF_SCAN
 * points of (0, 2 |D|] and its sign changes refined.  Writes up to
 * KERF_OFF_G2_ROOTS pairs to r (in e's orientation) and returns their count;
 * -1 when both ends are flat (then r[0] holds the one candidate, the
 * tangent-line intersection, if it has positive lengths; else 0 is returned). */
static int g2_roots(const kerf__ends *ep, double (*r)[2])
{
    kerf__ends f;
    const kerf__ends e = *ep;
    int i, swapped = 0, n = 0;
    f = e;
    if (fabs(f.k0) * f.chord < KERF_OFF_FLAT) {
        /* reduce on the other end: swap the roles of the ends (reverse the piece) */
        if (fabs(f.k1) * f.chord < KERF_OFF_FLAT) {
            double c = kerf__cross2(e.T0, e.T1);
            if (fabs(c) > 1e-12) {
                double l2 = kerf__cross2(e.T0, e.D) / c, l1 = kerf__cross2(e.D, e.T1) / c;
                if (l1 > 0 && l2 > 0) {
                    r[0][0] = l1;
                    r[0][1] = l2;
                    return -1;
                }
            }
            return 0;
        }
        memcpy(f.p0, e.p1, sizeof f.p0);
        memcpy(f.p1, e.p0, sizeof f.p1);
        f.T0[0] = -e.T1[0];
        f.T0[1] = -e.T1[1];
        f.T1[0] = -e.T0[0];
        f.T1[1] = -e.T0[1];
        f.k0 = -e.k1;
        f.k1 = -e.k0;
        f.D[0] = -e.D[0];
        f.D[1] = -e.D[1];
        swapped = 1;
    }
    {
        double hmax = 2.0 * f.chord, prevx = 0, l1;
        const g2sys g = g2_system(&f);
        int prev = -1; /* (the scan tests signs only; phi where it changes) */
        for (i = 1; i <= KERF_OFF_SCAN && n < KERF_OFF_G2_ROOTS; ++i) {
            double x = hmax * i / KERF_OFF_SCAN;
            int sg = g2_negative(&g, x);
            if (sg >= 0 && prev >= 0 && sg != prev) {
                double v0 = g2_phi(&g, prevx, &l1), v = g2_phi(&g, x, &l1);
                double l2 = g2_root(&g, prevx, v0, x, v);
                if (!isnan(g2_phi(&g, l2, &l1)) && l1 > 0 && l2 > 0) {
                    r[n][0] = swapped ? l2 : l1;
                    r[n][1] = swapped ? l1 : l2;
                    ++n;
                }
            }
            prev = sg;
            prevx = x;
        }
    }
    return n;
}

/* The G2 cubic (pnc-cubic) of the end data e in S, and (u not NULL) the
 * samples' parameters on it (chord-length, then corrected).  A single positive
 * solution is taken as it is; with several, the one nearest the Hoschek
 * cubic's tangent lengths; with none, the Hoschek cubic itself (G1).  The
 * Hoschek cubic is only fitted when it is needed. */
static void g2_cubic(const kerf__ends *e, kerf__oseg *S, double *u)
{
    double r[KERF_OFF_G2_ROOTS][2], l1h, l2h, uh[KERF_OFF_FIT_SAMPLES];
    int n = g2_roots(e, r);
    if (n == 1 || n == -1) {
        set_cubic(S, e, r[0][0], r[0][1]);
    } else {
        /* to choose between roots the chord-length solution suffices; as
         * the fallback the cubic gets its parameter corrections */
        hoschek_cubic_solve(e, &l1h, &l2h, S, uh, n > 0 ? 0 : KERF_OFF_PARAM_PASSES);
        if (n > 0) {
            int k = nearest_root(r, n, l1h, l2h);
            set_cubic(S, e, r[k][0], r[k][1]);
        }
    }
    if (u) {
        chord_params(e, u);
        correct_params(S, e, u, KERF_OFF_CORRECT_STEPS_G2);
    }
}

int kerf__off_fit_pnc_cubic(const kerf__prog *P, double a, double b, kerf__oseg *S)
{
    kerf__ends e;
    kerf__off_end_data(P, a, b, &e, 1);
    if (!(e.chord > 0)) return 1;
    g2_cubic(&e, S, NULL);
    return 0;
}

/* ---- Hoschek quintic ------------------------------------------------------------ */

typedef struct {
    const kerf__ends *e;
    double u[KERF_OFF_FIT_SAMPLES];
    double D0[2], A0[2], D1[2], A1[2];
    double mu[2];
} q5ctx;

static void q5_points(const q5ctx *c, double l1, double l2, double m1, double m2, kerf__oseg *S)
{
    const kerf__ends *e = c->e;
    int k;
    S->degree = 5;
    S->rational = 0;
    for (k = 0; k < 2; ++k) {
        double W0 = e->p0[k], W5 = e->p1[k];
        double W1 = W0 + l1 * c->D0[k] / 5.0, W4 = W5 - l2 * c->D1[k] / 5.0;
        S->pts[k] = W0;
        S->pts[2 + k] = W1;
        S->pts[4 + k] = 2 * W1 - W0 + (l1 * l1 * c->A0[k] + m1 * c->D0[k]) / 20.0;
        S->pts[6 + k] = 2 * W4 - W5 + (l2 * l2 * c->A1[k] + m2 * c->D1[k]) / 20.0;
        S->pts[8 + k] = W4;
        S->pts[10 + k] = W5;
    }
    for (k = 0; k < 6; ++k) S->w[k] = 1.0;
}

/* mu by least squares for fixed lambda; returns the max deviation. */
static double q5_eval(q5ctx *c, double l1, double l2, kerf__oseg *S)
{
    double A[2 * KERF_OFF_FIT_SAMPLES * 2], rhs[2 * KERF_OFF_FIT_SAMPLES], x[2], worst = 0;
    int i, k;
    kerf__oseg base;
    q5_points(c, l1, l2, 0.0, 0.0, &base);
    for (i = 0; i < KERF_OFF_FIT_SAMPLES; ++i) {
        double B[6], u = c->u[i], v = 1 - u, p[2] = { 0, 0 };
        B[0] = v * v * v * v * v;
        B[1] = 5 * u * v * v * v * v;
        B[2] = 10 * u * u * v * v * v;
        B[3] = 10 * u * u * u * v * v;
        B[4] = 5 * u * u * u * u * v;
        B[5] = u * u * u * u * u;
        for (k = 0; k < 6; ++k) {
            p[0] += B[k] * base.pts[2 * k];
            p[1] += B[k] * base.pts[2 * k + 1];
        }
        for (k = 0; k < 2; ++k) {
            size_t row = (size_t)(2 * i + k);
            A[row * 2] = B[2] * c->D0[k] / 20.0;
            A[row * 2 + 1] = B[3] * c->D1[k] / 20.0;
            rhs[row] = c->e->s[i][k] - p[k];
        }
    }
    if (small_lsq(2 * KERF_OFF_FIT_SAMPLES, 2, A, rhs, x) != 0) x[0] = x[1] = 0;
    c->mu[0] = x[0];
    c->mu[1] = x[1];
    q5_points(c, l1, l2, x[0], x[1], S);
    for (i = 0; i < KERF_OFF_FIT_SAMPLES; ++i) {
        double q[6];
        kerf__oseg_derivs(S, c->u[i], q);
        worst = fmax(worst, kerf__len(q[0] - c->e->s[i][0], q[1] - c->e->s[i][1]));
    }
    return worst;
}

int kerf__off_fit_hoschek_quintic(const kerf__prog *P, double a, double b, kerf__oseg *S)
{
    kerf__ends e;
    q5ctx c;
    double simplex[3][2], fv[3];
    int i, it, k;
    kerf__off_end_data(P, a, b, &e, 1);
    if (!(e.chord > 0)) return 1;
    c.e = &e;
    chord_params(&e, c.u);
    for (k = 0; k < 2; ++k) {
        /* geometric G2 end data: speed |D|, acceleration |D|^2 k N */
        double N0 = k == 0 ? -e.T0[1] : e.T0[0], N1 = k == 0 ? -e.T1[1] : e.T1[0];
        c.D0[k] = e.chord * e.T0[k];
        c.D1[k] = e.chord * e.T1[k];
        c.A0[k] = e.chord * e.chord * e.k0 * N0;
        c.A1[k] = e.chord * e.chord * e.k1 * N1;
    }
    /* Nelder-Mead on (l1, l2) minimising the max deviation */
    simplex[0][0] = 1.0;
    simplex[0][1] = 1.0;
    simplex[1][0] = 1.2;
    simplex[1][1] = 1.0;
    simplex[2][0] = 1.0;
    simplex[2][1] = 1.2;
    for (i = 0; i < 3; ++i) fv[i] = q5_eval(&c, simplex[i][0], simplex[i][1], S);
    for (it = 0; it < KERF_OFF_NM_ITERS; ++it) {
        int hi = 0, lo = 0, mid;
        double cen[2], xr[2], fr;
        for (i = 1; i < 3; ++i) {
            if (fv[i] > fv[hi]) hi = i;
            if (fv[i] < fv[lo]) lo = i;
        }
        mid = 3 - hi - lo;
        if (hi == lo) mid = (hi + 1) % 3;
        cen[0] = 0.5 * (simplex[lo][0] + simplex[mid][0]);
        cen[1] = 0.5 * (simplex[lo][1] + simplex[mid][1]);
        xr[0] = 2 * cen[0] - simplex[hi][0];
        xr[1] = 2 * cen[1] - simplex[hi][1];
        fr = (xr[0] > 0 && xr[1] > 0) ? q5_eval(&c, xr[0], xr[1], S) : HUGE_VAL;
        if (fr < fv[lo]) {
            double xe[2] = { 3 * cen[0] - 2 * simplex[hi][0], 3 * cen[1] - 2 * simplex[hi][1] };
            double fe = (xe[0] > 0 && xe[1] > 0) ? q5_eval(&c, xe[0], xe[1], S) : HUGE_VAL;
            if (fe < fr) {
                simplex[hi][0] = xe[0];
                simplex[hi][1] = xe[1];
                fv[hi] = fe;
            } else {
                simplex[hi][0] = xr[0];
                simplex[hi][1] = xr[1];
                fv[hi] = fr;
            }
        } else if (fr < fv[mid]) {
            simplex[hi][0] = xr[0];
            simplex[hi][1] = xr[1];
            fv[hi] = fr;
        } else {
            double xc[2] = { 0.5 * (cen[0] + simplex[hi][0]), 0.5 * (cen[1] + simplex[hi][1]) };
            double fc = q5_eval(&c, xc[0], xc[1], S);
            if (fc < fv[hi]) {
                simplex[hi][0] = xc[0];
                simplex[hi][1] = xc[1];
                fv[hi] = fc;
            } else {
                for (i = 0; i < 3; ++i)
                    if (i != lo) {
                        simplex[i][0] = 0.5 * (simplex[i][0] + simplex[lo][0]);
                        simplex[i][1] = 0.5 * (simplex[i][1] + simplex[lo][1]);
                        fv[i] = q5_eval(&c, simplex[i][0], simplex[i][1], S);
                    }
            }
        }
    }
    {
        int lo = 0;
        for (i = 1; i < 3; ++i)
            if (fv[i] < fv[lo]) lo = i;
        q5_eval(&c, simplex[lo][0], simplex[lo][1], S);
    }
    return 0;
}

/* ---- Hoschek rational cubic ------------------------------------------------------ */

/* The rational cubic from the end data e, S holding the fallback (the G2
 * cubic) and u the samples' parameters on it: a warm start, so
 * KERF_OFF_PARAM_PASSES_RAT corrections suffice. */
static void hoschek_rational_from(const kerf__ends *ep, kerf__oseg *S, double *u)
{
    const kerf__ends e = *ep;
    double A[2 * KERF_OFF_FIT_SAMPLES * 4], rhs[2 * KERF_OFF_FIT_SAMPLES], x[4];
    int pass, i, c;
    for (pass = 0; pass <= KERF_OFF_PARAM_PASSES_RAT; ++pass) {
        for (i = 0; i < KERF_OFF_FIT_SAMPLES; ++i) {
            double B[4];
            bern3(u[i], B);
            for (c = 0; c < 2; ++c) {
                size_t row = (size_t)(2 * i + c);
                double P0 = e.s[i][c] - e.p0[c], P3 = e.s[i][c] - e.p1[c];
                A[row * 4 + 0] = P0 * B[1];
                A[row * 4 + 1] = P3 * B[2];
                A[row * 4 + 2] = -e.T0[c] * B[1];
                A[row * 4 + 3] = e.T1[c] * B[2];
                rhs[row] = -(P0 * B[0] + P3 * B[3]);
            }
        }
        if (small_lsq(2 * KERF_OFF_FIT_SAMPLES, 4, A, rhs, x) != 0) break;
        if (!(x[0] > 0 && x[1] > 0 && x[2] > 0 && x[3] > 0)) break;
        S->degree = 3;
        S->rational = 1;
        for (c = 0; c < 2; ++c) {
            S->pts[c] = e.p0[c];
            S->pts[2 + c] = e.p0[c] + x[2] / x[0] * e.T0[c];
            S->pts[4 + c] = e.p1[c] - x[3] / x[1] * e.T1[c];
            S->pts[6 + c] = e.p1[c];
        }
        S->w[0] = 1.0;
        S->w[1] = x[0];
        S->w[2] = x[1];
        S->w[3] = 1.0;
        if (pass < KERF_OFF_PARAM_PASSES_RAT) correct_params(S, &e, u, KERF_OFF_CORRECT_STEPS_RAT); /* next pass */
    }
}

int kerf__off_fit_hoschek_rational(const kerf__prog *P, double a, double b, kerf__oseg *S)
{
    kerf__ends e;
    double u[KERF_OFF_FIT_SAMPLES];
    kerf__off_end_data(P, a, b, &e, 1);
    if (!(e.chord > 0)) return 1;
    g2_cubic(&e, S, u); /* the start, and the fallback */
    hoschek_rational_from(&e, S, u);
    return 0;
}

int kerf__offset_fit_auto(const kerf__prog *P, double a, double b, kerf__oseg *g2, kerf__oseg *rat)
{
    kerf__ends e;
    double u[KERF_OFF_FIT_SAMPLES];
    kerf__off_end_data(P, a, b, &e, 1);
    if (!(e.chord > 0)) return 1;
    g2_cubic(&e, g2, u);
    *rat = *g2;
    hoschek_rational_from(&e, rat, u);
    return 0;
}
