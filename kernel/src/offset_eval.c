/*
 * offset_eval.c - evaluation below the offset driver (offset_curve.c) and
 * the approximation methods (offset_methods.c): the progenitor segment in
 * power form, the exact offset's local data at a parameter (point, tangent,
 * curvature, 1 + d k), and output segments prepared for repeated
 * evaluation.  Both files call it; it calls neither.
 *
 * Exact offset (seed 002, 13.5-13.8, kerf's normal to the right of travel):
 *   o = r + d n,  o' = (1 + d k) r'  (since n' = k r'),  k_o = k / |1 + d k|,
 *   o'' = d k' r' + (1 + d k) r''.
 */
#include <string.h>

#include "offset_internal.h"

/* Binomial coefficients C(n, k) for n <= KERF_OFF_POWER_MAX. */
static const double power_binom[KERF_OFF_POWER_MAX + 1][KERF_OFF_POWER_MAX + 1] = {
    { 1 }, { 1, 1 }, { 1, 2, 1 }, { 1, 3, 3, 1 }, { 1, 4, 6, 4, 1 }, { 1, 5, 10, 10, 5, 1 },
    { 1, 6, 15, 20, 15, 6, 1 }, { 1, 7, 21, 35, 35, 21, 7, 1 }
};

/* Power coefficients c_k = C(n, k) (Delta^k b)_0 of one channel of Bernstein
 * coefficients b (stride apart), by the forward-difference table. */
static void power_channel(size_t n, const double *b, size_t stride, double *c)
{
    double dd[KERF_OFF_POWER_MAX + 1];
    size_t i, k;
    if (n == 3) { /* the common case, unrolled */
        double b0 = b[0], b1 = b[stride], b2 = b[2 * stride], b3 = b[3 * stride];
        c[0] = b0;
        c[1] = 3.0 * (b1 - b0);
        c[2] = 3.0 * ((b2 - b1) - (b1 - b0));
        c[3] = ((b3 - b2) - (b2 - b1)) - ((b2 - b1) - (b1 - b0));
        return;
    }
    for (i = 0; i <= n; ++i) dd[i] = b[i * stride];
    for (k = 0; k <= n; ++k) {
        c[k] = power_binom[n][k] * dd[0];
        for (i = 0; i + k < n; ++i) dd[i] = dd[i + 1] - dd[i];
    }
}

void kerf__power_form(size_t n, const double *pts, double *pc)
{
    power_channel(n, pts, 2, pc);
    power_channel(n, pts + 1, 2, pc + KERF_OFF_POWER_MAX + 1);
}

void kerf__power_derivs(size_t n, const double *pc, double t, size_t order, double *out)
{
    /* synthetic division: Horner for p and its derivatives at once, one
     * loop per order so the accumulators stay in registers */
    const double *py = pc + KERF_OFF_POWER_MAX + 1;
    double x0 = 0, x1 = 0, x2 = 0, x3 = 0, y0 = 0, y1 = 0, y2 = 0, y3 = 0;
    size_t i;
    if (n == 3 && order == 2) {
        /* the foot points' case (a cubic progenitor), written out: three
         * short Horner chains side by side instead of one long one */
        out[0] = pc[0] + t * (pc[1] + t * (pc[2] + t * pc[3]));
        out[1] = py[0] + t * (py[1] + t * (py[2] + t * py[3]));
        out[2] = pc[1] + t * (2.0 * pc[2] + 3.0 * t * pc[3]);
        out[3] = py[1] + t * (2.0 * py[2] + 3.0 * t * py[3]);
        out[4] = 2.0 * pc[2] + 6.0 * t * pc[3];
        out[5] = 2.0 * py[2] + 6.0 * t * py[3];
        return;
    }
    switch (order) {
    case 0:
        for (i = n + 1; i-- > 0;) {
            x0 = x0 * t + pc[i];
            y0 = y0 * t + py[i];
        }
        break;
    case 1:
        for (i = n + 1; i-- > 0;) {
            x1 = x1 * t + x0;
            y1 = y1 * t + y0;
            x0 = x0 * t + pc[i];
            y0 = y0 * t + py[i];
        }
        break;
    case 2:
        for (i = n + 1; i-- > 0;) {
            x2 = x2 * t + x1;
            y2 = y2 * t + y1;
            x1 = x1 * t + x0;
            y1 = y1 * t + y0;
            x0 = x0 * t + pc[i];
            y0 = y0 * t + py[i];
        }
        break;
    default:
        for (i = n + 1; i-- > 0;) {
            x3 = x3 * t + x2;
            y3 = y3 * t + y2;
            x2 = x2 * t + x1;
            y2 = y2 * t + y1;
            x1 = x1 * t + x0;
            y1 = y1 * t + y0;
            x0 = x0 * t + pc[i];
            y0 = y0 * t + py[i];
        }
        break;
    }
    out[0] = x0;
    out[1] = y0;
    if (order >= 1) {
        out[2] = x1;
        out[3] = y1;
    }
    if (order >= 2) {
        out[4] = 2.0 * x2;
        out[5] = 2.0 * y2;
    }
    if (order >= 3) {
        out[6] = 6.0 * x3;
        out[7] = 6.0 * y3;
    }
}

void kerf__prog_init(kerf__prog *P, const kerf_bezier *seg, double d)
{
    P->n = seg->degree;
    P->rational = seg->weights != NULL;
    P->stride = kerf__pack(seg, P->h);
    P->d = d;
    P->seg = seg;
    P->power = !P->rational && P->n <= KERF_OFF_POWER_MAX;
    P->m3 = 0.0;
    if (P->power) {
        /* |r'''(t)| on [0, 1]: at most sum k(k-1)(k-2) |c_k| per coordinate */
        double mx = 0.0, my = 0.0;
        size_t k;
        kerf__power_form(P->n, P->h, P->pc);
        for (k = 3; k <= P->n; ++k) {
            double f = (double)(k * (k - 1) * (k - 2));
            mx += f * fabs(P->pc[k]);
            my += f * fabs(P->pc[KERF_OFF_POWER_MAX + 1 + k]);
        }
        P->m3 = kerf__len(mx, my);
    }
}

/* Derivatives 0..order (<= 3) of the progenitor at t. */
void kerf__prog_d(const kerf__prog *P, double t, size_t order, double *out)
{
    if (P->power)
        kerf__power_derivs(P->n, P->pc, t, order, out);
    else
        kerf__deriv_rows(P->n, 2, P->rational, P->h, order, t, out);
}

void kerf__prog_derivs(const kerf__prog *P, double t, double *d4)
{
    kerf__prog_d(P, t, 3, d4);
}

/* The exact offset point r + d n from r, r' (D[0..3]) and |r'| (v). */
void kerf__offset_point_of(const kerf__prog *P, const double *D, double v, double *p)
{
    p[0] = D[0] + (v > 0 ? P->d * D[3] / v : 0.0);
    p[1] = D[1] - (v > 0 ? P->d * D[2] / v : 0.0);
}

void kerf__offset_data(const kerf__prog *P, double t, kerf__odata *o)
{
    double D[8], v2, v, cross, c3, dot, k, dk, g, ag;
    kerf__prog_derivs(P, t, D);
    v2 = D[2] * D[2] + D[3] * D[3];
    v = sqrt(v2);
    cross = D[2] * D[5] - D[3] * D[4];
    c3 = D[2] * D[7] - D[3] * D[6];
    dot = D[2] * D[4] + D[3] * D[5];
    k = v > 0 ? cross / (v2 * v) : 0.0;
    dk = v > 0 ? c3 / (v2 * v) - 3.0 * cross * dot / (v2 * v2 * v) : 0.0; /* dk/dt */
    g = 1.0 + P->d * k;
    o->r[0] = D[0];
    o->r[1] = D[1];
    o->r1[0] = D[2];
    o->r1[1] = D[3];
    o->kr = k;
    o->g = g;
    kerf__offset_point_of(P, D, v, o->p);
    o->v[0] = g * D[2];
    o->v[1] = g * D[3];
    o->acc[0] = P->d * dk * D[2] + g * D[4];
    o->acc[1] = P->d * dk * D[3] + g * D[5];
    o->tan[0] = v > 0 ? (g < 0 ? -1.0 : 1.0) * D[2] / v : 0.0;
    o->tan[1] = v > 0 ? (g < 0 ? -1.0 : 1.0) * D[3] / v : 0.0;
    ag = fabs(g) < KERF_OFF_GMIN ? KERF_OFF_GMIN : fabs(g);
    o->k = k / ag;
}

void kerf__offset_point(const kerf__prog *P, double t, double *p)
{
    double D[4];
    kerf__prog_d(P, t, 1, D);
    kerf__offset_point_of(P, D, kerf__len(D[2], D[3]), p);
}

void kerf__oseg_prepare(const kerf__oseg *S, kerf__oeval *E)
{
    E->S = S;
    E->power = S->degree <= KERF_OFF_POWER_MAX;
    if (!E->power) return;
    if (!S->rational) {
        kerf__power_form(S->degree, S->pts, E->pc);
    } else {
        /* homogeneous rows (w x, w y) and w in power form */
        double hx[2 * (KERF_OFF_POWER_MAX + 1)];
        size_t i;
        for (i = 0; i <= S->degree; ++i) {
            hx[2 * i] = S->w[i] * S->pts[2 * i];
            hx[2 * i + 1] = S->w[i] * S->pts[2 * i + 1];
        }
        kerf__power_form(S->degree, hx, E->pc);
        power_channel(S->degree, S->w, 1, E->pw);
    }
}

void kerf__oeval_derivs(const kerf__oeval *E, double u, double *d3)
{
    size_t i, n = E->S->degree;
    if (!E->power) {
        kerf__oseg_derivs(E->S, u, d3);
        return;
    }
    if (!E->S->rational) {
        kerf__power_derivs(n, E->pc, u, 2, d3);
    } else {
        /* C = A/w, C' = (A' - w'C)/w, C'' = (A'' - 2 w'C' - w''C)/w;
         * A and w with their derivatives by one synthetic division */
        const double *px = E->pc, *py = E->pc + KERF_OFF_POWER_MAX + 1, *pw = E->pw;
        double x0 = 0, x1 = 0, x2 = 0, y0 = 0, y1 = 0, y2 = 0, w0 = 0, w1 = 0, w2 = 0, iw;
        int k;
        for (i = n + 1; i-- > 0;) {
            x2 = x2 * u + x1;
            y2 = y2 * u + y1;
            w2 = w2 * u + w1;
            x1 = x1 * u + x0;
            y1 = y1 * u + y0;
            w1 = w1 * u + w0;
            x0 = x0 * u + px[i];
            y0 = y0 * u + py[i];
            w0 = w0 * u + pw[i];
        }
        iw = 1.0 / w0;
        for (k = 0; k < 2; ++k) {
            double a0 = k ? y0 : x0, a1 = k ? y1 : x1, a2 = 2.0 * (k ? y2 : x2);
            double c = a0 * iw;
            double c1 = (a1 - w1 * c) * iw;
            d3[k] = c;
            d3[2 + k] = c1;
            d3[4 + k] = (a2 - 2.0 * w1 * c1 - 2.0 * w2 * c) * iw;
        }
    }
}

/* Just the point of a prepared output segment at u (the forward error's
 * foot point problem needs no more). */
void kerf__oeval_point(const kerf__oeval *E, double u, double *p)
{
    size_t i, n = E->S->degree;
    double d3[6];
    if (!E->power) {
        kerf__oseg_derivs(E->S, u, d3);
        p[0] = d3[0];
        p[1] = d3[1];
        return;
    }
    if (!E->S->rational) {
        kerf__power_derivs(n, E->pc, u, 0, p);
    } else {
        const double *px = E->pc, *py = E->pc + KERF_OFF_POWER_MAX + 1, *pw = E->pw;
        double x = 0, y = 0, w = 0;
        for (i = n + 1; i-- > 0;) {
            x = x * u + px[i];
            y = y * u + py[i];
            w = w * u + pw[i];
        }
        p[0] = x / w;
        p[1] = y / w;
    }
}

void kerf__oseg_derivs(const kerf__oseg *S, double u, double *d3)
{
    double h[KERF_SEG_DOUBLES];
    size_t i, n = S->degree;
    if (!S->rational) {
        kerf__deriv_rows(n, 2, 0, S->pts, 2, u, d3);
        return;
    }
    for (i = 0; i <= n; ++i) {
        h[3 * i] = S->w[i] * S->pts[2 * i];
        h[3 * i + 1] = S->w[i] * S->pts[2 * i + 1];
        h[3 * i + 2] = S->w[i];
    }
    kerf__deriv_rows(n, 2, 1, h, 2, u, d3);
}
