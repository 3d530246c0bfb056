/*
 * offset_cusps.c - where the exact offset of a planar curve has cusps, its
 * curvature range and critical distances, and its frame at a parameter
 * (kerf_curve_offset_cusps, kerf_curve_curvature_range,
 * kerf_curve_offset_frame); the driver cuts each segment at its cusps
 * (kerf__off_segment_cusps).
 *
 * Cusps (seed 002, 13.9-13.10): 1 + d k = 0, i.e. |r'|^3 = -d (r' x r'').
 * Squared, P = |r'|^6 - d^2 (r' x r'')^2 is a polynomial for integral
 * segments (degree 6n - 6); for rational ones C = A/w gives
 * |C'| = |A'w - Aw'|/w^2 and C' x C'' = det[A; A'; A''] / w^3 with
 * A = (wx, wy, w), so P = |A'w - Aw'|^6 - d^2 det^2 w^6 (degree 12n - 6).
 * Its roots in Bernstein form where d (r' x r'') < 0 are the cusps (the
 * other sign is 1 - d k = 0).  Curvature extremes: the roots of the
 * numerator of dk/dt, (r' x r''') |r'|^2 - 3 (r' x r'') (r'.r''), degree
 * 4n - 6 (integral).
 */
#include <float.h>
#include <string.h>

#include "offset_internal.h"


/* ---- Bernstein polynomial helpers for cusps and curvature extremes ---------- */

enum { BP_MAX = KERF_ROOTS_MAX_DEGREE + 1 };

typedef struct {
    size_t n;
    double c[BP_MAX];
} bpoly;

/* Copy f into out: its coefficients only (a bpoly holds BP_MAX). */
static void bp_copy(const bpoly *f, bpoly *out)
{
    out->n = f->n;
    memcpy(out->c, f->c, (f->n + 1) * sizeof f->c[0]);
}

static int bp_mul(const bpoly *f, const bpoly *g, bpoly *out)
{
    bpoly r;
    if (f->n + g->n >= BP_MAX) return -1;
    r.n = f->n + g->n;
    kerf__bern_mul(f->n, f->c, g->n, g->c, r.c);
    bp_copy(&r, out);
    return 0;
}

/* Raise to degree m (m >= f->n) by multiplying with 1 = sum B_i^(m-n). */
static int bp_elevate(const bpoly *f, size_t m, bpoly *out)
{
    bpoly one;
    size_t i;
    if (m == f->n) {
        bp_copy(f, out);
        return 0;
    }
    one.n = m - f->n;
    for (i = 0; i <= one.n; ++i) one.c[i] = 1.0;
    return bp_mul(f, &one, out);
}

static int bp_axpy(double alpha, const bpoly *x, const bpoly *y, bpoly *out)
{
    bpoly a, b;
    size_t m = x->n > y->n ? x->n : y->n, i;
    if (bp_elevate(x, m, &a) || bp_elevate(y, m, &b)) return -1;
    out->n = m;
    for (i = 0; i <= m; ++i) out->c[i] = alpha * a.c[i] + b.c[i];
    return 0;
}

static void bp_deriv(const bpoly *f, bpoly *out)
{
    size_t i;
    if (f->n == 0) {
        out->n = 0;
        out->c[0] = 0.0;
        return;
    }
    out->n = f->n - 1;
    for (i = 0; i < f->n; ++i) out->c[i] = (double)f->n * (f->c[i + 1] - f->c[i]);
}

/* Coordinate k (0, 1, or 2 = weight) of a progenitor as a polynomial. */
static void bp_coord(const kerf__prog *P, size_t k, bpoly *out)
{
    size_t i;
    out->n = P->n;
    for (i = 0; i <= P->n; ++i) out->c[i] = (k == 2 && !P->rational) ? 1.0 : P->h[i * P->stride + k];
}

/* P(t) whose roots contain the cusps of the offset at distance d: 0 and
 * P in out, 1 when the offset provably has no cusps (out untouched), -1
 * when the degree is too high. */
static int cusp_poly(const kerf__prog *P, double d, bpoly *out)
{
    bpoly x, y, x1, y1, x2, y2, t1, t2, s, s3, cr;
    bp_coord(P, 0, &x);
    bp_coord(P, 1, &y);
    bp_deriv(&x, &x1);
    bp_deriv(&y, &y1);
    bp_deriv(&x1, &x2);
    bp_deriv(&y1, &y2);
    if (!P->rational) {
        /* |h|^6 - d^2 (h x h')^2; first the cheap proofs that it has no
         * cusp root, from the Bernstein coefficients (bounds of the
         * polynomials over [0, 1]): 1 + d k = 0 needs d (h x h') < 0 and
         * d^2 (h x h')^2 = |h|^6 */
        double smin = HUGE_VAL, cmax = 0.0;
        int sign_ok = 1;
        size_t i;
        if (bp_mul(&x1, &y2, &t1) || bp_mul(&y1, &x2, &t2) || bp_axpy(-1.0, &t2, &t1, &cr)) return -1;
        for (i = 0; i <= cr.n; ++i) {
            if (d * cr.c[i] < 0) sign_ok = 0;
            cmax = fmax(cmax, fabs(cr.c[i]));
        }
        if (sign_ok) return 1;
        if (bp_mul(&x1, &x1, &t1) || bp_mul(&y1, &y1, &t2) || bp_axpy(1.0, &t1, &t2, &s)) return -1;
        for (i = 0; i <= s.n; ++i) smin = fmin(smin, s.c[i]);
        if (smin > 0 && d * d * cmax * cmax < smin * smin * smin) return 1;
        if (bp_mul(&s, &s, &s3) || bp_mul(&s3, &s, &s3)) return -1;
        if (bp_mul(&cr, &cr, &cr)) return -1;
        return bp_axpy(-d * d, &cr, &s3, out);
    } else {
        bpoly w, w1, w2, gx, gy, det, w6, a, b, c;
        bp_coord(P, 2, &w);
        bp_deriv(&w, &w1);
        bp_deriv(&w1, &w2);
        /* G = A'w - A w' */
        if (bp_mul(&x1, &w, &a) || bp_mul(&w1, &x, &b) || bp_axpy(-1.0, &b, &a, &gx)) return -1;
        if (bp_mul(&y1, &w, &a) || bp_mul(&w1, &y, &b) || bp_axpy(-1.0, &b, &a, &gy)) return -1;
        if (bp_mul(&gx, &gx, &a) || bp_mul(&gy, &gy, &b) || bp_axpy(1.0, &a, &b, &s)) return -1;
        if (bp_mul(&s, &s, &s3) || bp_mul(&s3, &s, &s3)) return -1;
        /* det[A; A'; A''] with A = (x, y, w) */
        if (bp_mul(&y1, &w2, &a) || bp_mul(&w1, &y2, &b) || bp_axpy(-1.0, &b, &a, &c) || bp_mul(&x, &c, &det))
            return -1;
        if (bp_mul(&x1, &w2, &a) || bp_mul(&w1, &x2, &b) || bp_axpy(-1.0, &b, &a, &c) || bp_mul(&y, &c, &t1))
            return -1;
        if (bp_axpy(-1.0, &t1, &det, &det)) return -1;
        if (bp_mul(&x1, &y2, &a) || bp_mul(&y1, &x2, &b) || bp_axpy(-1.0, &b, &a, &c) || bp_mul(&w, &c, &t1))
            return -1;
        if (bp_axpy(1.0, &t1, &det, &det)) return -1;
        if (bp_mul(&w, &w, &w6) || bp_mul(&w6, &w, &w6) || bp_mul(&w6, &w6, &w6)) return -1;
        if (bp_mul(&det, &det, &det) || bp_mul(&det, &w6, &det)) return -1;
        return bp_axpy(-d * d, &det, &s3, out);
    }
}

/* Cusp root tolerance in the local parameter. */
#define KERF_OFF_CUSP_TOL 1e-14

static double g_at(const kerf__prog *P, double t)
{
    kerf__odata o;
    kerf__offset_data(P, t, &o);
    return o.g;
}

/* Cusps of one segment's offset, local parameters ascending, into out. */
size_t kerf__off_segment_cusps(const kerf__prog *P, double *out, size_t cap)
{
    bpoly p;
    double roots[BP_MAX];
    size_t nr = 0, i, count = 0;
    int have = cusp_poly(P, P->d, &p);
    if (have == 1) return 0; /* none, provably */
    if (have == 0) {
        kerf_status st = kerf_bernstein_roots(p.n, p.c, KERF_OFF_CUSP_TOL, roots, BP_MAX, &nr, NULL);
        if (st != KERF_OK) nr = 0;
        for (i = 0; i < nr; ++i) {
            double D[8], cross;
            kerf__prog_derivs(P, roots[i], D);
            cross = D[2] * D[5] - D[3] * D[4];
            if (P->d * cross < 0.0 && count < cap) out[count++] = roots[i];
        }
        return count;
    }
    /* fallback: sign changes of 1 + d k, refined by bisection */
    {
        double prev = g_at(P, 0.0), tp = 0.0;
        for (i = 1; i <= KERF_OFF_FALLBACK_SAMPLES; ++i) {
            double t = (double)i / KERF_OFF_FALLBACK_SAMPLES, g = g_at(P, t);
            if ((prev < 0) != (g < 0)) {
                double lo = tp, hi = t, glo = prev;
                int it;
                for (it = 0; it < 60; ++it) {
                    double m = 0.5 * (lo + hi), gm = g_at(P, m);
                    if ((gm < 0) == (glo < 0)) {
                        lo = m;
                        glo = gm;
                    } else {
                        hi = m;
                    }
                }
                if (count < cap) out[count++] = 0.5 * (lo + hi);
            }
            prev = g;
            tp = t;
        }
    }
    return count;
}

/* ---- public: frames, curvature range, cusps ------------------------------ */

kerf_status kerf__off_check_planar(const kerf_curve *c, int arg, kerf_report *r)
{
    KERF_TRY(kerf__check_ptr(c, arg, "curve", r));
    if (kerf_curve_dim(c) != 2)
        return kerf__fail(r, KERF_ERR_INVALID, arg, -1, "offsets need a planar curve (dim 2), got dim %zu",
                          kerf_curve_dim(c));
    return KERF_OK;
}

/* Segment and local parameter of chain parameter t. */
kerf_status kerf__off_locate(const kerf_curve *c, double t, size_t *seg, double *u, kerf_report *r)
{
    size_t n = kerf_curve_segment_count(c), lo = 0, hi = n - 1;
    double a0, b0, a, b;
    kerf_bezier v;
    kerf_curve_segment(c, 0, &v, &a0, NULL, NULL);
    kerf_curve_segment(c, n - 1, &v, NULL, &b0, NULL);
    KERF_TRY(kerf__check_param(t, a0, b0, 3, 0, r));
    while (lo < hi) {
        size_t mid = (lo + hi + 1) / 2;
        kerf_curve_segment(c, mid, &v, &a, NULL, NULL);
        if (a <= t)
            lo = mid;
        else
            hi = mid - 1;
    }
    kerf_curve_segment(c, lo, &v, &a, &b, NULL);
    *seg = lo;
    *u = (t - a) / (b - a);
    if (*u < 0) *u = 0;
    if (*u > 1) *u = 1;
    return KERF_OK;
}

kerf_status kerf_curve_offset_frame(const kerf_curve *curve, double d, double t, kerf_frame *out,
                                    kerf_report *report)
{
    size_t i;
    double u, a, b;
    kerf_bezier seg;
    kerf__prog P;
    kerf__odata o;
    kerf_frame f;
    KERF_BEGIN(report);
    KERF_TRY(kerf__off_check_planar(curve, 1, report));
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    KERF_TRY(kerf__off_locate(curve, t, &i, &u, report));
    kerf_curve_segment(curve, i, &seg, &a, &b, NULL);
    kerf__prog_init(&P, &seg, d);
    kerf__offset_data(&P, u, &o);
    if (o.r1[0] == 0.0 && o.r1[1] == 0.0)
        return kerf__fail(report, KERF_ERR_DEGENERATE, 3, (long long)i, "r' = 0: no normal at this parameter");
    if (o.g == 0.0)
        return kerf__fail(report, KERF_ERR_DEGENERATE, 3, (long long)i, "the offset has a cusp here (1 + d k = 0)");
    memset(&f, 0, sizeof f);
    f.point[0] = o.p[0];
    f.point[1] = o.p[1];
    f.tangent[0] = o.tan[0];
    f.tangent[1] = o.tan[1];
    f.normal[0] = o.tan[1];
    f.normal[1] = -o.tan[0];
    f.speed = hypot(o.v[0], o.v[1]) / (b - a);
    f.curvature = o.k;
    {
        /* dk_o/ds_o from k_o = k/|g|: d/dt = (k' |g| - k sign(g) d k') / g^2 */
        double D[8], v, cross, c3, dot, dk;
        kerf__prog_derivs(&P, u, D);
        v = hypot(D[2], D[3]);
        cross = D[2] * D[5] - D[3] * D[4];
        c3 = D[2] * D[7] - D[3] * D[6];
        dot = D[2] * D[4] + D[3] * D[5];
        dk = c3 / (v * v * v) - 3.0 * cross * dot / (v * v * v * v * v);
        f.dcurvature = (dk * fabs(o.g) - o.kr * (o.g < 0 ? -1.0 : 1.0) * d * dk) / (o.g * o.g) /
                       (fabs(o.g) * v);
    }
    *out = f;
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_curve_curvature_range(const kerf_curve *curve, double *k_min, double *t_min,
                                       double *k_max, double *t_max, double *d_pos, double *d_neg,
                                       kerf_report *report)
{
    size_t i, n, j;
    double kmin = DBL_MAX, kmax = -DBL_MAX, tmin = 0, tmax = 0;
    KERF_BEGIN(report);
    KERF_TRY(kerf__off_check_planar(curve, 1, report));
    n = kerf_curve_segment_count(curve);
    for (i = 0; i < n; ++i) {
        kerf_bezier seg;
        kerf__prog P;
        double a, b, cand[BP_MAX + 2 + KERF_OFF_FALLBACK_SAMPLES];
        size_t nc = 0;
        kerf_curve_segment(curve, i, &seg, &a, &b, NULL);
        kerf__prog_init(&P, &seg, 0.0);
        cand[nc++] = 0.0;
        cand[nc++] = 1.0;
        if (!P.rational && P.n >= 2) {
            bpoly x, y, x1, y1, x2, y2, x3, y3, A, B, C, t1, t2, num;
            double roots[BP_MAX];
            size_t nr = 0;
            bp_coord(&P, 0, &x);
            bp_coord(&P, 1, &y);
            bp_deriv(&x, &x1);
            bp_deriv(&y, &y1);
            bp_deriv(&x1, &x2);
            bp_deriv(&y1, &y2);
            bp_deriv(&x2, &x3);
            bp_deriv(&y2, &y3);
            /* (h x h'') |h|^2 - 3 (h x h') (h . h') */
            if (!(bp_mul(&x1, &y3, &t1) || bp_mul(&y1, &x3, &t2) || bp_axpy(-1.0, &t2, &t1, &A) ||
                  bp_mul(&x1, &x1, &t1) || bp_mul(&y1, &y1, &t2) || bp_axpy(1.0, &t1, &t2, &B) ||
                  bp_mul(&A, &B, &A) || bp_mul(&x1, &y2, &t1) || bp_mul(&y1, &x2, &t2) ||
                  bp_axpy(-1.0, &t2, &t1, &B) || bp_mul(&x1, &x2, &t1) || bp_mul(&y1, &y2, &t2) ||
                  bp_axpy(1.0, &t1, &t2, &C) || bp_mul(&B, &C, &B) || bp_axpy(-3.0, &B, &A, &num)) &&
                kerf_bernstein_roots(num.n, num.c, 1e-13, roots, BP_MAX, &nr, NULL) == KERF_OK)
                for (j = 0; j < nr; ++j) cand[nc++] = roots[j];
        } else if (P.rational) {
            /* sample, then golden-section refine each interior local extreme */
            double ks[KERF_OFF_FALLBACK_SAMPLES + 1];
            for (j = 0; j <= KERF_OFF_FALLBACK_SAMPLES; ++j) {
                kerf__odata o;
                kerf__offset_data(&P, (double)j / KERF_OFF_FALLBACK_SAMPLES, &o);
                ks[j] = o.kr;
            }
            for (j = 1; j < KERF_OFF_FALLBACK_SAMPLES; ++j) {
                int sgn = (ks[j] >= ks[j - 1] && ks[j] >= ks[j + 1]) ? 1
                          : (ks[j] <= ks[j - 1] && ks[j] <= ks[j + 1]) ? -1 : 0;
                if (sgn) {
                    const double gr = 0.6180339887498949;
                    double lo = (double)(j - 1) / KERF_OFF_FALLBACK_SAMPLES,
                           hi = (double)(j + 1) / KERF_OFF_FALLBACK_SAMPLES;
                    int it;
                    for (it = 0; it < 60; ++it) {
                        double c = hi - gr * (hi - lo), dd = lo + gr * (hi - lo);
                        kerf__odata oc, od;
                        kerf__offset_data(&P, c, &oc);
                        kerf__offset_data(&P, dd, &od);
                        if ((sgn > 0) == (oc.kr > od.kr))
                            hi = dd;
                        else
                            lo = c;
                    }
                    cand[nc++] = 0.5 * (lo + hi);
                }
            }
        }
        for (j = 0; j < nc; ++j) {
            kerf__odata o;
            kerf__offset_data(&P, cand[j], &o);
            if (o.kr < kmin) {
                kmin = o.kr;
                tmin = a + cand[j] * (b - a);
            }
            if (o.kr > kmax) {
                kmax = o.kr;
                tmax = a + cand[j] * (b - a);
            }
        }
    }
    if (k_min) *k_min = kmin;
    if (t_min) *t_min = tmin;
    if (k_max) *k_max = kmax;
    if (t_max) *t_max = tmax;
    if (d_pos) *d_pos = kmin < 0 ? -1.0 / kmin : HUGE_VAL;
    if (d_neg) *d_neg = kmax > 0 ? -1.0 / kmax : -HUGE_VAL;
    return kerf__done(report, KERF_OK);
}

/* Relative size of dk/ds (against k^2) below which a cusp is extraordinary. */
#define KERF_OFF_EXTRAORDINARY 1e-6

kerf_status kerf_curve_offset_cusps(const kerf_curve *curve, double d, double *params, int32_t *kinds,
                                    size_t capacity, size_t *count, kerf_report *report)
{
    size_t i, n, total = 0, j;
    double local[BP_MAX + KERF_OFF_FALLBACK_SAMPLES];
    KERF_BEGIN(report);
    KERF_TRY(kerf__off_check_planar(curve, 1, report));
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    if (capacity > 0) KERF_TRY(kerf__check_ptr(params, 3, "params", report));
    KERF_TRY(kerf__check_ptr(count, 5, "count", report));
    n = kerf_curve_segment_count(curve);
    for (i = 0; i < n; ++i) {
        kerf_bezier seg;
        kerf__prog P;
        double a, b;
        size_t m;
        kerf_curve_segment(curve, i, &seg, &a, &b, NULL);
        kerf__prog_init(&P, &seg, d);
        m = kerf__off_segment_cusps(&P, local, sizeof local / sizeof local[0]);
        for (j = 0; j < m; ++j) {
            if (total < capacity) {
                params[total] = a + local[j] * (b - a);
                if (kinds) {
                    kerf_frame f;
                    int32_t kind = KERF_CUSP_ORDINARY;
                    if (kerf_bezier_frame(&seg, local[j], &f, NULL) == KERF_OK &&
                        fabs(f.dcurvature) <= KERF_OFF_EXTRAORDINARY * f.curvature * f.curvature)
                        kind = KERF_CUSP_EXTRAORDINARY;
                    kinds[total] = kind;
                }
            }
            ++total;
        }
    }
    if (total > capacity)
        return kerf__fail(report, KERF_ERR_BUFFER, 4, (long long)total, "%zu cusps, capacity %zu", total,
                          capacity);
    *count = total;
    return kerf__done(report, KERF_OK);
}
