/*
 * offset_indirect.c - the indirect PNC schemes of seed 001 (pnc-quintic,
 * pnc-rational: local quadratics or arcs at the two ends blended; pnc-quartic)
 * and the exact offsets of lines and circular arcs (kerf__offset_exact), and
 * kerf__offset_fit, the one entry to every method for the driver.  The
 * direct methods are offset_methods.c; each fits one output segment to the
 * exact offset of a progenitor piece [a, b].
 */
#include <float.h>
#include <string.h>

#include "offset_internal.h"

/* Relative tolerance of the exact-case tests (collinearity, circle identity). */
#define KERF_OFF_EXACT_TOL 1e-12

/* ---- PNC indirect schemes ---------------------------------------------------------- */

/* Local solution at one end: the quadratic (or, rational, the arc) through p
 * with tangent T and curvature k, ending at the point of its osculating
 * circle nearest q.  Writes homogeneous rows (x w, y w, w) of degree 2. */
static int local_quadratic(const double *p, const double *T, double k, const double *q, double chord,
                           int arc, double *h)
{
    double b2[2], b1[2], w1 = 1.0;
    int i;
    if (fabs(k) * chord < KERF_OFF_FLAT) {
        /* straight: a line towards the projection of q on the tangent */
        double s = (q[0] - p[0]) * T[0] + (q[1] - p[1]) * T[1];
        if (!(s > 0)) s = chord;
        b2[0] = p[0] + s * T[0];
        b2[1] = p[1] + s * T[1];
        b1[0] = 0.5 * (p[0] + b2[0]);
        b1[1] = 0.5 * (p[1] + b2[1]);
    } else {
        double N[2] = { -T[1], T[0] }, R = 1.0 / fabs(k);
        double c[2] = { p[0] + N[0] / k, p[1] + N[1] / k }, dq[2] = { q[0] - c[0], q[1] - c[1] };
        double L = hypot(dq[0], dq[1]), cr;
        if (!(L > 0)) return 1;
        b2[0] = c[0] + R * dq[0] / L;
        b2[1] = c[1] + R * dq[1] / L;
        {
            double v[2] = { b2[0] - p[0], b2[1] - p[1] };
            cr = kerf__cross2(T, v);
        }
        if (!(cr / k > 0)) return 1;
        if (!arc) {
            double lam = sqrt(0.5 * cr / k);
            b1[0] = p[0] + lam * T[0];
            b1[1] = p[1] + lam * T[1];
        } else {
            /* circular arc p -> b2: middle point where the tangents meet,
             * weight cos(half the central angle) */
            double u0[2] = { p[0] - c[0], p[1] - c[1] }, u1[2] = { b2[0] - c[0], b2[1] - c[1] };
            double cosang = (u0[0] * u1[0] + u0[1] * u1[1]) * k * k;
            double half = 0.5 * acos(fmax(-1.0, fmin(1.0, cosang)));
            double tlen;
            if (!(half < 0.5 * KERF_PI - 1e-6) || !(half > 0)) return 1;
            tlen = R * tan(half);
            b1[0] = p[0] + tlen * T[0];
            b1[1] = p[1] + tlen * T[1];
            w1 = cos(half);
        }
    }
    for (i = 0; i < 2; ++i) {
        h[i] = p[i];
        h[3 + i] = w1 * b1[i];
        h[6 + i] = b2[i];
    }
    h[2] = 1.0;
    h[5] = w1;
    h[8] = 1.0;
    return 0;
}

int kerf__off_fit_pnc_indirect(const kerf__prog *P, double a, double b, int arc, kerf__oseg *S)
{
    kerf__ends e;
    double h0[9], h1[9], e0[18], e1[18], rT1[2];
    int i, k;
    kerf__off_end_data(P, a, b, &e, 0);
    if (!(e.chord > 0)) return 1;
    rT1[0] = -e.T1[0];
    rT1[1] = -e.T1[1];
    if (local_quadratic(e.p0, e.T0, e.k0, e.p1, e.chord, arc, h0) ||
        local_quadratic(e.p1, rT1, -e.k1, e.p0, e.chord, arc, h1))
        return 1;
    kerf__elevate_rows(2, 3, h0, 3, e0);
    kerf__elevate_rows(2, 3, h1, 3, e1);
    S->degree = 5;
    S->rational = arc;
    for (i = 0; i < 3; ++i) {
        const double *r0 = e0 + 3 * i, *r1 = e1 + 3 * i;
        for (k = 0; k < 2; ++k) {
            S->pts[2 * i + k] = r0[k] / r0[2];
            S->pts[2 * (5 - i) + k] = r1[k] / r1[2];
        }
        S->w[i] = r0[2];
        S->w[5 - i] = r1[2];
    }
    if (!arc)
        for (i = 0; i < 6; ++i) S->w[i] = 1.0;
    return 0;
}

/* ---- PNC quartic ---------------------------------------------------------------------- */

int kerf__off_fit_pnc_quartic(const kerf__prog *P, double a, double b, kerf__oseg *S)
{
    kerf__ends e;
    double X[2], b2[2], den, lam, gam, v0[2], v1[2];
    int k;
    kerf__off_end_data(P, a, b, &e, 0);
    if (!(e.chord > 0)) return 1;
    den = kerf__cross2(e.T0, e.T1);
    if (fabs(den) < 1e-12) {
        X[0] = 0.5 * (e.p0[0] + e.p1[0]);
        X[1] = 0.5 * (e.p0[1] + e.p1[1]);
    } else {
        double s = kerf__cross2(e.D, e.T1) / den;
        X[0] = e.p0[0] + s * e.T0[0];
        X[1] = e.p0[1] + s * e.T0[1];
    }
    for (k = 0; k < 2; ++k) b2[k] = 0.25 * (e.p0[k] + e.p1[k]) + 0.5 * X[k];
    v0[0] = b2[0] - e.p0[0];
    v0[1] = b2[1] - e.p0[1];
    v1[0] = b2[0] - e.p1[0];
    v1[1] = b2[1] - e.p1[1];
    if (fabs(e.k0) * e.chord < KERF_OFF_FLAT)
        lam = 0.25 * e.chord;
    else if (0.75 * kerf__cross2(e.T0, v0) / e.k0 > 0)
        lam = sqrt(0.75 * kerf__cross2(e.T0, v0) / e.k0);
    else
        return 1;
    if (fabs(e.k1) * e.chord < KERF_OFF_FLAT)
        gam = 0.25 * e.chord;
    else if (0.75 * kerf__cross2(e.T1, v1) / e.k1 > 0)
        gam = sqrt(0.75 * kerf__cross2(e.T1, v1) / e.k1);
    else
        return 1;
    S->degree = 4;
    S->rational = 0;
    for (k = 0; k < 2; ++k) {
        S->pts[k] = e.p0[k];
        S->pts[2 + k] = e.p0[k] + lam * e.T0[k];
        S->pts[4 + k] = b2[k];
        S->pts[6 + k] = e.p1[k] - gam * e.T1[k];
        S->pts[8 + k] = e.p1[k];
    }
    for (k = 0; k < 5; ++k) S->w[k] = 1.0;
    return 0;
}

/* ---- exact cases ------------------------------------------------------------------------- */

int kerf__offset_exact(const kerf__prog *P, double a, double b, kerf__oseg *out)
{
    size_t n = P->n, i;
    double pts[(KERF_MAX_DEGREE + 1) * 2], w[KERF_MAX_DEGREE + 1], scale = 0;
    if (a != 0.0 || b != 1.0) return 0;
    kerf__unpack(n + 1, 2, P->rational, P->h, pts, w);
    for (i = 0; i <= n; ++i) scale = fmax(scale, fmax(fabs(pts[2 * i]), fabs(pts[2 * i + 1])));
    {
        /* a line: collinear control points, monotone along the chord */
        double dx = pts[2 * n] - pts[0], dy = pts[2 * n + 1] - pts[1], L = hypot(dx, dy);
        int line = L > 0;
        double prev = 0;
        for (i = 0; line && i <= n; ++i) {
            double vx = pts[2 * i] - pts[0], vy = pts[2 * i + 1] - pts[1];
            double along = (vx * dx + vy * dy) / L, off = (vx * dy - vy * dx) / L;
            if (fabs(off) > KERF_OFF_EXACT_TOL * (scale + L) || along < prev - KERF_OFF_EXACT_TOL * L) line = 0;
            prev = along;
        }
        if (line) {
            double nx = dy / L, ny = -dx / L;
            out->degree = n;
            out->rational = P->rational;
            for (i = 0; i <= n; ++i) {
                out->pts[2 * i] = pts[2 * i] + P->d * nx;
                out->pts[2 * i + 1] = pts[2 * i + 1] + P->d * ny;
                out->w[i] = P->rational ? w[i] : 1.0;
            }
            return 1;
        }
    }
    if (P->rational && n >= 2) {
        /* a circular arc: centre from three points, then the identity
         * |A - C w|^2 - R^2 w^2 = 0 checked on its Bernstein coefficients */
        double q0[KERF_HDIM], qm[KERF_HDIM], q1[KERF_HDIM], C[2], R2, f;
        double ax, ay, bx, by, cx, cy, den;
        double fx[KERF_MAX_DEGREE + 1], fy[KERF_MAX_DEGREE + 1], ww[KERF_MAX_DEGREE + 1];
        double sx[2 * KERF_MAX_DEGREE + 1], sy[2 * KERF_MAX_DEGREE + 1], sw[2 * KERF_MAX_DEGREE + 1], mx = 0;
        kerf__odata o;
        kerf__decasteljau(n, 3, P->h, 0.0, q0);
        kerf__decasteljau(n, 3, P->h, 0.5, qm);
        kerf__decasteljau(n, 3, P->h, 1.0, q1);
        ax = q0[0] / q0[2];
        ay = q0[1] / q0[2];
        bx = qm[0] / qm[2];
        by = qm[1] / qm[2];
        cx = q1[0] / q1[2];
        cy = q1[1] / q1[2];
        /* (the circumcentre relative to the first point: from the
         * coordinates themselves its rounding grows with their square, and
         * an arc of radius 3 at 450 from the origin failed the identity) */
        bx -= ax;
        by -= ay;
        cx -= ax;
        cy -= ay;
        den = 2.0 * (bx * cy - by * cx);
        if (fabs(den) < 1e-14 * (bx * bx + by * by + cx * cx + cy * cy + 1e-300)) return 0;
        C[0] = ax + ((bx * bx + by * by) * cy - (cx * cx + cy * cy) * by) / den;
        C[1] = ay + ((cx * cx + cy * cy) * bx - (bx * bx + by * by) * cx) / den;
        R2 = (ax - C[0]) * (ax - C[0]) + (ay - C[1]) * (ay - C[1]);
        for (i = 0; i <= n; ++i) {
            fx[i] = P->h[3 * i] - C[0] * P->h[3 * i + 2];
            fy[i] = P->h[3 * i + 1] - C[1] * P->h[3 * i + 2];
            ww[i] = P->h[3 * i + 2];
        }
        kerf__bern_mul(n, fx, n, fx, sx);
        kerf__bern_mul(n, fy, n, fy, sy);
        kerf__bern_mul(n, ww, n, ww, sw);
        for (i = 0; i <= 2 * n; ++i) mx = fmax(mx, fabs(R2 * sw[i]));
        /* relative, and no finer than the rounding of the coordinates
         * themselves: |A - C w|^2 carries 2 R w eps |A| of it (an arc of
         * radius 3 at 44 445 from the origin has 1e-11 of it) */
        mx = KERF_OFF_EXACT_TOL * mx + 32.0 * DBL_EPSILON * scale * sqrt(R2) * (mx / (R2 > 0 ? R2 : 1.0));
        for (i = 0; i <= 2 * n; ++i)
            if (fabs(sx[i] + sy[i] - R2 * sw[i]) > mx) return 0;
        kerf__offset_data(P, 0.5, &o);
        f = (sqrt(R2) + (o.kr > 0 ? 1.0 : -1.0) * P->d) / sqrt(R2);
        out->degree = n;
        out->rational = 1;
        for (i = 0; i <= n; ++i) {
            out->pts[2 * i] = C[0] + f * (pts[2 * i] - C[0]);
            out->pts[2 * i + 1] = C[1] + f * (pts[2 * i + 1] - C[1]);
            out->w[i] = w[i];
        }
        return 1;
    }
    return 0;
}

int kerf__offset_fit(int method, const kerf__prog *P, double a, double b, unsigned samples, kerf__oseg *out)
{
    (void)samples;
    switch (method) {
    case KERF_OFFSET_TILLER_HANSON: return kerf__off_fit_tiller_hanson(P, a, b, out);
    case KERF_OFFSET_KLASS: return kerf__off_fit_klass(P, a, b, out);
    case KERF_OFFSET_HOSCHEK_CUBIC: return kerf__off_fit_hoschek_cubic(P, a, b, out);
    case KERF_OFFSET_HOSCHEK_QUINTIC: return kerf__off_fit_hoschek_quintic(P, a, b, out);
    case KERF_OFFSET_HOSCHEK_RATIONAL: return kerf__off_fit_hoschek_rational(P, a, b, out);
    case KERF_OFFSET_PNC_QUINTIC: return kerf__off_fit_pnc_indirect(P, a, b, 0, out);
    case KERF_OFFSET_PNC_RATIONAL: return kerf__off_fit_pnc_indirect(P, a, b, 1, out);
    case KERF_OFFSET_PNC_CUBIC: return kerf__off_fit_pnc_cubic(P, a, b, out);
    case KERF_OFFSET_PNC_QUARTIC: return kerf__off_fit_pnc_quartic(P, a, b, out);
    default: return kerf__off_fit_pnc_cubic(P, a, b, out);
    }
}
