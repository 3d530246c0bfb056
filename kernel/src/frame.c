/*
 * frame.c - differential geometry of Bézier and B-spline curves: frames
 * (tangent, normal, curvature and its arc-length derivative), arc length by
 * adaptive Gauss–Legendre quadrature, and the global nearest point.
 *
 * Formulas (planar, kerf convention, see kerf/common.h):
 *   k      = (x'y'' - y'x'') / v^3,                 v = |r'|
 *   dk/dt  = (x'y''' - y'x''') / v^3 - 3 (x'y'' - y'x'') (r'.r'') / v^5
 *   dk/ds  = (dk/dt) / v
 * Spatial: c = r' x r'', k = |c| / v^3,
 *   dk/dt  = (c . (r' x r''')) / (|c| v^3) - 3 |c| (r'.r'') / v^5.
 * Arc length: 8-point Gauss–Legendre on [a, b], compared with the sum over the
 * two halves; accepted when they agree within the interval's share of tol,
 * otherwise both halves recurse (to KERF_LENGTH_MAX_DEPTH).
 * Nearest point: the stationary points of |r(t) - q|^2 are the roots of the
 * polynomial numerator of (r - q) . r' (degree 2n-1 integral, 3n-1 rational),
 * all found in Bernstein form by kerf_bernstein_roots; the minimum over them
 * and the end points is global.  References: do Carmo, Differential Geometry
 * of Curves and Surfaces, 1.5; seed 002 13.1; Farin, CAGD, ch. 11.
 */
#include <float.h>
#include <string.h>

#include "internal.h"

/* Root accuracy for nearest-point candidates: the distance is stationary
 * there, so a parameter error e changes it by O(e^2). */
#define KERF_NEAREST_ROOT_TOL 1e-14

static const double GL8_X[4] = { 0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                 0.9602898564975363 };
static const double GL8_W[4] = { 0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                 0.1012285362903763 };

/* The frame where r' vanishes at an end of a segment (end 1: t = 0, end 2:
 * t = 1) of degree n: the limit of the tangent, the direction of the second
 * derivative there (turned round at t = 1, where the curve arrives against
 * it), and the limit of the curvature: with r1 = t r2 + ... near t = 0,
 * k = (r2 x r3) / (2 t |r2|^3) + O(1), infinite with the sign of r2 x r3
 * (0 where they are parallel; the same at t = 1).  A cubic with r1 = r2 = 0
 * there is straight near the end (P0 = P1 = P2): the tangent is along r3
 * and k = 0.  Anything else has no frame here (0 returned). */
static int limit_frame(size_t dim, size_t n, int end, const double *r2, const double *r3, kerf_frame *f)
{
    double L2 = sqrt(r2[0] * r2[0] + r2[1] * r2[1] + r2[2] * r2[2]);
    double L3 = sqrt(r3[0] * r3[0] + r3[1] * r3[1] + r3[2] * r3[2]);
    const double *dir;
    double L, sign, cross = 0.0;
    size_t k;
    if (end == 0) return 0;
    if (L2 > 0.0) {
        dir = r2;
        L = L2;
        sign = end == 2 ? -1.0 : 1.0;
        if (dim == 2) cross = r2[0] * r3[1] - r2[1] * r3[0];
    } else if (n <= 3 && L3 > 0.0) {
        dir = r3;
        L = L3;
        sign = 1.0;
    } else {
        return 0;
    }
    for (k = 0; k < dim; ++k) f->tangent[k] = sign * dir[k] / L;
    f->speed = 0.0;
    if (dim == 2) {
        f->normal[0] = f->tangent[1];
        f->normal[1] = -f->tangent[0];
        f->curvature = cross > 0.0 ? HUGE_VAL : (cross < 0.0 ? -HUGE_VAL : 0.0);
    } else {
        double c[3];
        c[0] = r2[1] * r3[2] - r2[2] * r3[1];
        c[1] = r2[2] * r3[0] - r2[0] * r3[2];
        c[2] = r2[0] * r3[1] - r2[1] * r3[0];
        f->curvature = (c[0] != 0.0 || c[1] != 0.0 || c[2] != 0.0) && dir == r2 ? HUGE_VAL : 0.0;
    }
    return 1;
}

static kerf_status frame_from_derivs(size_t dim, size_t n, int end, const double *d, kerf_frame *f,
                                     kerf_report *r)
{
    double r1[3] = { 0, 0, 0 }, r2[3] = { 0, 0, 0 }, r3[3] = { 0, 0, 0 };
    double v, v2, dot12;
    size_t k;
    for (k = 0; k < dim; ++k) {
        r1[k] = d[dim + k];
        r2[k] = d[2 * dim + k];
        r3[k] = d[3 * dim + k];
    }
    v2 = r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2];
    if (v2 == 0.0) {
        memset(f, 0, sizeof *f);
        for (k = 0; k < dim; ++k) f->point[k] = d[k];
        if (limit_frame(dim, n, end, r2, r3, f)) return KERF_OK;
        return kerf__fail(r, KERF_ERR_DEGENERATE, 1, -1,
                          "the first derivative vanishes: no tangent at this parameter");
    }
    v = sqrt(v2);
    dot12 = r1[0] * r2[0] + r1[1] * r2[1] + r1[2] * r2[2];
    memset(f, 0, sizeof *f);
    for (k = 0; k < dim; ++k) {
        f->point[k] = d[k];
        f->tangent[k] = r1[k] / v;
    }
    f->speed = v;
    if (dim == 2) {
        double cross = r1[0] * r2[1] - r1[1] * r2[0];
        double c3 = r1[0] * r3[1] - r1[1] * r3[0];
        f->normal[0] = f->tangent[1];
        f->normal[1] = -f->tangent[0];
        f->curvature = cross / (v2 * v);
        f->dcurvature = (c3 / (v2 * v) - 3.0 * cross * dot12 / (v2 * v2 * v)) / v;
    } else {
        double c[3], c13[3], cn, pn[3], pl;
        c[0] = r1[1] * r2[2] - r1[2] * r2[1];
        c[1] = r1[2] * r2[0] - r1[0] * r2[2];
        c[2] = r1[0] * r2[1] - r1[1] * r2[0];
        c13[0] = r1[1] * r3[2] - r1[2] * r3[1];
        c13[1] = r1[2] * r3[0] - r1[0] * r3[2];
        c13[2] = r1[0] * r3[1] - r1[1] * r3[0];
        cn = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        f->curvature = cn / (v2 * v);
        if (cn > 0.0) {
            f->dcurvature = ((c[0] * c13[0] + c[1] * c13[1] + c[2] * c13[2]) / (cn * v2 * v) -
                             3.0 * cn * dot12 / (v2 * v2 * v)) / v;
            for (k = 0; k < 3; ++k) pn[k] = r2[k] - dot12 / v2 * r1[k];
            pl = sqrt(pn[0] * pn[0] + pn[1] * pn[1] + pn[2] * pn[2]);
            if (pl > 0.0)
                for (k = 0; k < 3; ++k) f->normal[k] = pn[k] / pl;
        }
    }
    return KERF_OK;
}

static kerf_status check_frame_dim(size_t dim, kerf_report *r)
{
    if (dim == 2 || dim == 3) return KERF_OK;
    return kerf__fail(r, KERF_ERR_INVALID, 1, -1, "frames need dim 2 or 3, got %zu", dim);
}

kerf_status kerf_bezier_frame(const kerf_bezier *curve, double t, kerf_frame *out,
                              kerf_report *report)
{
    double h[KERF_SEG_DOUBLES], d[4 * KERF_MAX_DIM];
    kerf_frame f;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bezier(curve, 1, report));
    KERF_TRY(check_frame_dim(curve->dim, report));
    KERF_TRY(kerf__check_param(t, 0.0, 1.0, 2, 0, report));
    KERF_TRY(kerf__check_ptr(out, 3, "out", report));
    kerf__pack(curve, h);
    kerf__deriv_rows(curve->degree, curve->dim, curve->weights != NULL, h, 3, t, d);
    KERF_TRY(frame_from_derivs(curve->dim, curve->degree, t == 0.0 ? 1 : (t == 1.0 ? 2 : 0), d, &f, report));
    *out = f;
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_bspline_frame(const kerf_bspline *spline, double t, kerf_frame *out,
                               kerf_report *report)
{
    double d[4 * KERF_MAX_DIM];
    kerf_frame f;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bspline(spline, 1, report));
    KERF_TRY(check_frame_dim(spline->dim, report));
    KERF_TRY(kerf__check_ptr(out, 3, "out", report));
    KERF_TRY(kerf_bspline_deriv(spline, 3, t, d, report));
    KERF_TRY(frame_from_derivs(spline->dim, spline->degree, 0, d, &f, report));
    *out = f;
    return kerf__done(report, KERF_OK);
}

/* ---- arc length --------------------------------------------------------- */

/* Bisections per segment at most: 4096 intervals of 8 nodes each.  A smooth
 * segment meets 1e-12 of its length in a few dozen and a near-cusp one in
 * about 2 per level along one path (80 at the depth limit); the count only
 * stops a tolerance the rounding cannot meet (test_badinput: a segment of
 * length 1e50 at tol 1e-300 returns KERF_WARN_TOLERANCE at once).  It is
 * for a cubic; degree n gets 4 / (n + 1) of it, as each node costs ~n^2:
 * 65536 for all let a degree-30 segment in 4 dimensions take 10 s under
 * the fuzzer, 4096 for all still 12 s. */
#define KERF_LENGTH_MAX_SPLITS 4096L

typedef struct {
    size_t n, dim;
    int rational;
    const double *h;
    double scale; /* d(curve param)/d(local param) */
    long left;    /* bisections still allowed (KERF_LENGTH_MAX_SPLITS) */
} speed_ctx;

static double speed_at(const speed_ctx *c, double t)
{
    double d[2 * KERF_MAX_DIM], s = 0.0;
    size_t k;
    kerf__deriv_rows(c->n, c->dim, c->rational, c->h, 1, t, d);
    for (k = 0; k < c->dim; ++k) s += d[c->dim + k] * d[c->dim + k];
    return sqrt(s);
}

static double gl8(const speed_ctx *c, double a, double b)
{
    double m = 0.5 * (a + b), hw = 0.5 * (b - a), s = 0.0;
    int i;
    for (i = 0; i < 4; ++i)
        s += GL8_W[i] * (speed_at(c, m - hw * GL8_X[i]) + speed_at(c, m + hw * GL8_X[i]));
    return s * hw;
}

static double length_rec(speed_ctx *c, double a, double b, double whole, double tol,
                         int depth, double *err, int *capped)
{
    double m = 0.5 * (a + b);
    double l = gl8(c, a, m), r = gl8(c, m, b), diff = fabs(l + r - whole);
    if (diff <= tol) {
        *err += diff;
        return l + r;
    }
    /* (a count bounds the work as well as the depth: a tolerance far below
     * what the length's rounding resolves would otherwise bisect every
     * interval to the depth limit, 2^40 of them) */
    if (depth >= KERF_LENGTH_MAX_DEPTH || --c->left < 0 || !kerf__finite(diff)) {
        *err += diff;
        *capped = 1;
        return l + r;
    }
    return length_rec(c, a, m, l, 0.5 * tol, depth + 1, err, capped) +
           length_rec(c, m, b, r, 0.5 * tol, depth + 1, err, capped);
}

static double seg_length(size_t n, size_t dim, int rational, const double *h, double a, double b,
                         double tol, double *err, int *capped)
{
    speed_ctx c;
    c.n = n;
    c.dim = dim;
    c.rational = rational;
    c.h = h;
    c.scale = 1.0;
    c.left = KERF_LENGTH_MAX_SPLITS * 4 / (long)(n + 1); /* (the work per node grows with the degree) */
    if (n == 0 || b <= a) return 0.0;
    return length_rec(&c, a, b, gl8(&c, a, b), tol, 0, err, capped);
}

static kerf_status check_tol(double tol, int arg, kerf_report *r)
{
    if (tol > 0.0 && kerf__finite(tol)) return kerf__check_length(tol, arg, "tol", r);
    return kerf__fail(r, KERF_ERR_INVALID, arg, -1, "tolerance %g must be positive and finite", tol);
}

kerf_status kerf_bezier_length(const kerf_bezier *curve, double a, double b, double tol,
                               double *length, kerf_report *report)
{
    double h[KERF_SEG_DOUBLES], err = 0.0, len;
    int capped = 0;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bezier(curve, 1, report));
    KERF_TRY(kerf__check_param(a, 0.0, 1.0, 2, 0, report));
    KERF_TRY(kerf__check_param(b, 0.0, 1.0, 3, 1, report));
    if (a > b) return kerf__fail(report, KERF_ERR_DOMAIN, 3, 1, "length needs a <= b");
    KERF_TRY(check_tol(tol, 4, report));
    KERF_TRY(kerf__check_ptr(length, 5, "length", report));
    kerf__pack(curve, h);
    len = seg_length(curve->degree, curve->dim, curve->weights != NULL, h, a, b, tol, &err,
                     &capped);
    *length = len;
    if (report) report->residual = err;
    if (capped)
        return kerf__fail(report, KERF_WARN_TOLERANCE, 4, -1,
                          "arc length depth limit reached; estimated error %g", err);
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_bspline_length(const kerf_bspline *spline, double a, double b, double tol,
                                double *length, kerf_report *report)
{
    double lo, hi, err = 0.0, total = 0.0, h[KERF_SEG_DOUBLES];
    int capped = 0;
    size_t k;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bspline(spline, 1, report));
    lo = spline->periodic ? spline->knots[0] : spline->knots[spline->degree];
    hi = spline->knots[spline->count];
    KERF_TRY(kerf__check_param(a, lo, hi, 2, 0, report));
    KERF_TRY(kerf__check_param(b, lo, hi, 3, 1, report));
    if (a > b) return kerf__fail(report, KERF_ERR_DOMAIN, 3, 1, "length needs a <= b");
    KERF_TRY(check_tol(tol, 4, report));
    KERF_TRY(kerf__check_ptr(length, 5, "length", report));
    for (k = spline->periodic ? 0 : spline->degree; k < spline->count; ++k) {
        double ua = spline->knots[k], ub = spline->knots[k + 1], sa, sb, span_tol;
        if (!(ub > ua) || ub <= a || ua >= b) continue;
        kerf__bspline_span_bezier(spline, ua, h, &ua, &ub);
        sa = a > ua ? (a - ua) / (ub - ua) : 0.0;
        sb = b < ub ? (b - ua) / (ub - ua) : 1.0;
        span_tol = tol * (fmin(b, ub) - fmax(a, ua)) / (b - a);
        total += seg_length(spline->degree, spline->dim, spline->weights != NULL, h, sa, sb,
                            span_tol, &err, &capped);
    }
    *length = total;
    if (report) report->residual = err;
    if (capped)
        return kerf__fail(report, KERF_WARN_TOLERANCE, 4, -1,
                          "arc length depth limit reached; estimated error %g", err);
    return kerf__done(report, KERF_OK);
}

/* ---- nearest point ------------------------------------------------------ */

/* The parameters in [0, 1] where |r(t) - q| is stationary, on packed rows:
 * the real roots of the numerator of (r(t) - q) . r'(t) (degree 2n - 1, or
 * 3n - 1 when rational), ascending, into roots (3 n + 2 doubles); returns
 * their count (0 when the numerator vanishes identically: every point is
 * equidistant). */
static size_t stationary_params(size_t n, size_t dim, int rational, const double *h, const double *q,
                                double *roots)
{
    double g[3 * KERF_MAX_DEGREE + 2];
    double f[KERF_MAX_DEGREE + 1], fd[KERF_MAX_DEGREE + 1], w[KERF_MAX_DEGREE + 1],
        wd[KERF_MAX_DEGREE + 1], p1[2 * KERF_MAX_DEGREE + 2], p2[2 * KERF_MAX_DEGREE + 2],
        num[2 * KERF_MAX_DEGREE + 2], prod[3 * KERF_MAX_DEGREE + 2];
    size_t stride = dim + (rational ? 1 : 0), gdeg, i, k, nr = 0;
    if (n == 0) return 0;
    gdeg = rational ? 3 * n - 1 : 2 * n - 1;
    for (i = 0; i <= gdeg; ++i) g[i] = 0.0;
    for (k = 0; k < dim; ++k) {
        for (i = 0; i <= n; ++i) f[i] = h[i * stride + k] - (rational ? q[k] * h[i * stride + dim] : q[k]);
        if (!rational) {
            for (i = 0; i < n; ++i) fd[i] = (double)n * (h[(i + 1) * stride + k] - h[i * stride + k]);
            kerf__bern_mul(n, f, n - 1, fd, prod);
        } else {
            double a[KERF_MAX_DEGREE + 1];
            for (i = 0; i <= n; ++i) {
                a[i] = h[i * stride + k];
                w[i] = h[i * stride + dim];
            }
            for (i = 0; i < n; ++i) {
                fd[i] = (double)n * (a[i + 1] - a[i]);
                wd[i] = (double)n * (w[i + 1] - w[i]);
            }
            kerf__bern_mul(n - 1, fd, n, w, p1);
            kerf__bern_mul(n - 1, wd, n, a, p2);
            for (i = 0; i < 2 * n; ++i) num[i] = p1[i] - p2[i];
            kerf__bern_mul(n, f, 2 * n - 1, num, prod);
        }
        for (i = 0; i <= gdeg; ++i) g[i] += prod[i];
    }
    if (kerf_bernstein_roots(gdeg, g, KERF_NEAREST_ROOT_TOL, roots, 3 * KERF_MAX_DEGREE + 2, &nr, NULL) != KERF_OK)
        nr = 0;
    return nr;
}

/* Squared distance from q to the point of packed rows at t (the point into x). */
static double dist2_at(size_t n, size_t dim, int rational, const double *h, const double *q, double t, double *x)
{
    double pt[KERF_HDIM], d2 = 0.0;
    size_t k;
    kerf__decasteljau(n, dim + (rational ? 1 : 0), h, t, pt);
    for (k = 0; k < dim; ++k) {
        x[k] = rational ? pt[k] / pt[dim] : pt[k];
        d2 += (x[k] - q[k]) * (x[k] - q[k]);
    }
    return d2;
}

/* Nearest point on packed rows over [0, 1]: *t, point, squared distance. */
static void seg_nearest(size_t n, size_t dim, int rational, const double *h, const double *q,
                        double *bt, double *bp, double *bd2)
{
    double cand[3 * KERF_MAX_DEGREE + 4];
    size_t nr = stationary_params(n, dim, rational, h, q, cand + 1), nc = nr + 2, i;
    cand[0] = 0.0;
    cand[nr + 1] = 1.0;
    *bd2 = DBL_MAX;
    for (i = 0; i < nc; ++i) {
        double x[KERF_MAX_DIM], d2 = dist2_at(n, dim, rational, h, q, cand[i], x);
        if (d2 < *bd2) {
            *bd2 = d2;
            *bt = cand[i];
            memcpy(bp, x, dim * sizeof(double));
        }
    }
}

int kerf__bezier_band(const kerf_bezier *curve, const double *q, double r, unsigned skip_ends)
{
    double h[KERF_SEG_DOUBLES], roots[3 * KERF_MAX_DEGREE + 2], x[KERF_MAX_DIM], r2 = r * r;
    size_t n = curve->degree, dim = curve->dim, nr, i;
    int rational = curve->weights != NULL;
    if (!(r > 0)) return 0;
    kerf__pack(curve, h);
    if (!(skip_ends & 1u) && dist2_at(n, dim, rational, h, q, 0.0, x) < r2) return 1;
    if (!(skip_ends & 2u) && dist2_at(n, dim, rational, h, q, 1.0, x) < r2) return 1;
    nr = stationary_params(n, dim, rational, h, q, roots);
    for (i = 0; i < nr; ++i)
        if (dist2_at(n, dim, rational, h, q, roots[i], x) < r2) return 1;
    return 0;
}

static kerf_status check_query(const double *q, size_t dim, kerf_report *r)
{
    size_t k;
    KERF_TRY(kerf__check_ptr(q, 2, "query", r));
    for (k = 0; k < dim; ++k)
        if (!kerf__finite(q[k]))
            return kerf__fail(r, KERF_ERR_NONFINITE, 2, (long long)k,
                              "query coordinate %zu is not finite", k);
    return KERF_OK;
}

kerf_status kerf_bezier_nearest(const kerf_bezier *curve, const double *query, double *t,
                                double *point, double *distance, kerf_report *report)
{
    double h[KERF_SEG_DOUBLES], bt = 0.0, bp[KERF_MAX_DIM], bd2;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bezier(curve, 1, report));
    KERF_TRY(check_query(query, curve->dim, report));
    kerf__pack(curve, h);
    seg_nearest(curve->degree, curve->dim, curve->weights != NULL, h, query, &bt, bp, &bd2);
    if (t) *t = bt;
    if (point) memcpy(point, bp, curve->dim * sizeof(double));
    if (distance) *distance = sqrt(bd2);
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_bspline_nearest(const kerf_bspline *spline, const double *query, double *t,
                                 double *point, double *distance, kerf_report *report)
{
    double h[KERF_SEG_DOUBLES], best_t = 0.0, best_p[KERF_MAX_DIM], best = DBL_MAX;
    size_t k;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bspline(spline, 1, report));
    KERF_TRY(check_query(query, spline->dim, report));
    for (k = spline->periodic ? 0 : spline->degree; k < spline->count; ++k) {
        double ua = spline->knots[k], ub = spline->knots[k + 1], st, sp[KERF_MAX_DIM], sd2;
        if (!(ub > ua)) continue;
        kerf__bspline_span_bezier(spline, ua, h, &ua, &ub);
        seg_nearest(spline->degree, spline->dim, spline->weights != NULL, h, query, &st, sp, &sd2);
        if (sd2 < best) {
            best = sd2;
            best_t = ua + st * (ub - ua);
            memcpy(best_p, sp, spline->dim * sizeof(double));
        }
    }
    if (t) *t = best_t;
    if (point) memcpy(point, best_p, spline->dim * sizeof(double));
    if (distance) *distance = sqrt(best);
    return kerf__done(report, KERF_OK);
}
