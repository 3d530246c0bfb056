/*
 * surface.c - tensor-product Bézier patches and B-spline surfaces: evaluation,
 * partial derivatives, split, elevation, Boehm conversion to patches; normal,
 * fundamental forms and curvatures; the exact offset surface (seed 002,
 * 13.15-13.24) and the critical offset distance.  docs/algorithms/offset-surfaces.md.
 */
#include <float.h>
#include <string.h>

#include "internal.h"
#include "mesh_zip.h"

/* Patch control points in homogeneous form, stride hd = dim (+1 if rational). */
#define KERF_PATCH_MAX ((KERF_MAX_DEGREE + 1) * (KERF_MAX_DEGREE + 1))
/* Critical distance: the sampling grid (per direction) that finds the basins
 * of the curvature extremes (kextreme). */
#define KERF_SURF_GRID 33

static kerf_status check_patch(const kerf_patch *p, int arg, kerf_report *r)
{
    size_t i, n;
    KERF_TRY(kerf__check_ptr(p, arg, "patch", r));
    if (p->degree_u < 1 || p->degree_u > KERF_MAX_DEGREE || p->degree_v < 1 || p->degree_v > KERF_MAX_DEGREE)
        return kerf__fail(r, KERF_ERR_INVALID, arg, -1, "patch degrees (%zu, %zu) must be in 1..%d", p->degree_u,
                          p->degree_v, KERF_MAX_DEGREE);
    if (p->dim < 1 || p->dim > KERF_MAX_DIM)
        return kerf__fail(r, KERF_ERR_INVALID, arg, -1, "patch dim %zu must be in 1..%d", p->dim, KERF_MAX_DIM);
    KERF_TRY(kerf__check_ptr(p->points, arg, "patch points", r));
    n = (p->degree_u + 1) * (p->degree_v + 1);
    for (i = 0; i < n * p->dim; ++i)
        KERF_TRY(kerf__check_coord(p->points[i], arg, (long long)(i / p->dim), "patch control point", r));
    if (p->weights)
        for (i = 0; i < n; ++i) KERF_TRY(kerf__check_weight(p->weights[i], arg, (long long)i, r));
    return KERF_OK;
}

/* Homogeneous net (w P, w) or plain points; returns the stride. */
static size_t pack_patch(const kerf_patch *p, double *h)
{
    size_t n = (p->degree_u + 1) * (p->degree_v + 1), i, k, hd = p->dim + (p->weights ? 1 : 0);
    for (i = 0; i < n; ++i) {
        double w = p->weights ? p->weights[i] : 1.0;
        for (k = 0; k < p->dim; ++k) h[i * hd + k] = w * p->points[i * p->dim + k];
        if (p->weights) h[i * hd + p->dim] = w;
    }
    return hd;
}

static void unpack_patch(size_t n, size_t dim, int rational, const double *h, double *pts, double *w)
{
    size_t i, k, hd = dim + (rational ? 1 : 0);
    for (i = 0; i < n; ++i) {
        double wi = rational ? h[i * hd + dim] : 1.0;
        for (k = 0; k < dim; ++k) pts[i * dim + k] = h[i * hd + k] / wi;
        if (rational && w) w[i] = wi;
    }
}

/* Bernstein basis of degree n and its first two derivatives at t. */
static void basis2(size_t n, double t, double *b0, double *b1, double *b2)
{
    double lo[KERF_MAX_DEGREE + 1], lo2[KERF_MAX_DEGREE + 1];
    size_t i, k;
    memset(lo, 0, sizeof lo);
    memset(lo2, 0, sizeof lo2);
    /* degree n, n-1, n-2 bases by the triangle recursion */
    double tri[KERF_MAX_DEGREE + 1];
    tri[0] = 1.0;
    for (k = 1; k <= n; ++k) {
        tri[k] = t * tri[k - 1];
        for (i = k - 1; i >= 1; --i) tri[i] = (1.0 - t) * tri[i] + t * tri[i - 1];
        tri[0] *= (1.0 - t);
        if (k == n - 1)
            for (i = 0; i <= k; ++i) lo[i] = tri[i];
        if (n >= 2 && k == n - 2)
            for (i = 0; i <= k; ++i) lo2[i] = tri[i];
    }
    if (n == 1) lo[0] = 1.0;
    if (n == 2) lo2[0] = 1.0;
    for (i = 0; i <= n; ++i) b0[i] = tri[i];
    for (i = 0; i <= n; ++i) {
        double a = i >= 1 ? lo[i - 1] : 0.0, b = i <= n - 1 ? lo[i] : 0.0;
        b1[i] = (double)n * (a - b);
    }
    for (i = 0; i <= n; ++i) {
        double a = 0.0, b = 0.0, c = 0.0;
        if (n >= 2) {
            a = i >= 2 ? lo2[i - 2] : 0.0;
            b = (i >= 1 && i - 1 <= n - 2) ? lo2[i - 1] : 0.0;
            c = i <= n - 2 ? lo2[i] : 0.0;
        }
        b2[i] = (double)n * (double)(n - 1) * (a - 2.0 * b + c);
    }
}

/* S, S_u, S_v, S_uu, S_uv, S_vv (Cartesian, dim each) of a checked patch. */
static void patch_d2(const kerf_patch *p, double u, double v, double *out)
{
    double bu[3][KERF_MAX_DEGREE + 1], bv[3][KERF_MAX_DEGREE + 1];
    double A[6][KERF_HDIM];
    static const int ord[6][2] = { { 0, 0 }, { 1, 0 }, { 0, 1 }, { 2, 0 }, { 1, 1 }, { 0, 2 } };
    size_t i, j, k, c, m = p->degree_u, n = p->degree_v, dim = p->dim, hd = dim + (p->weights ? 1 : 0);
    basis2(m, u, bu[0], bu[1], bu[2]);
    basis2(n, v, bv[0], bv[1], bv[2]);
    memset(A, 0, sizeof A);
    /* (the homogeneous points formed here, not packed into a buffer of the
     * largest patch first: 38 KB of stack per call, most of the
     * self-intersection search's time under the sanitizers) */
    for (i = 0; i <= m; ++i)
        for (j = 0; j <= n; ++j) {
            size_t at = i * (n + 1) + j;
            double q[KERF_HDIM], w = p->weights ? p->weights[at] : 1.0;
            for (k = 0; k < dim; ++k) q[k] = w * p->points[at * dim + k];
            if (p->weights) q[dim] = w;
            for (c = 0; c < 6; ++c) {
                double b = bu[ord[c][0]][i] * bv[ord[c][1]][j];
                for (k = 0; k < hd; ++k) A[c][k] += b * q[k];
            }
        }
    if (!p->weights) {
        for (c = 0; c < 6; ++c)
            for (k = 0; k < dim; ++k) out[c * dim + k] = A[c][k];
        return;
    }
    {
        double w = A[0][dim], wu = A[1][dim], wv = A[2][dim], wuu = A[3][dim], wuv = A[4][dim], wvv = A[5][dim];
        for (k = 0; k < dim; ++k) {
            double S = A[0][k] / w;
            double Su = (A[1][k] - wu * S) / w, Sv = (A[2][k] - wv * S) / w;
            out[k] = S;
            out[dim + k] = Su;
            out[2 * dim + k] = Sv;
            out[3 * dim + k] = (A[3][k] - 2.0 * wu * Su - wuu * S) / w;
            out[4 * dim + k] = (A[4][k] - wu * Sv - wv * Su - wuv * S) / w;
            out[5 * dim + k] = (A[5][k] - 2.0 * wv * Sv - wvv * S) / w;
        }
    }
}

kerf_status kerf_patch_eval(const kerf_patch *patch, double u, double v, double *out, kerf_report *report)
{
    double d[6 * KERF_MAX_DIM];
    KERF_BEGIN(report);
    KERF_TRY(check_patch(patch, 1, report));
    KERF_TRY(kerf__check_param(u, 0.0, 1.0, 2, 0, report));
    KERF_TRY(kerf__check_param(v, 0.0, 1.0, 3, 0, report));
    KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    patch_d2(patch, u, v, d);
    memcpy(out, d, patch->dim * sizeof(double));
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_patch_deriv(const kerf_patch *patch, double u, double v, double *out, kerf_report *report)
{
    KERF_BEGIN(report);
    KERF_TRY(check_patch(patch, 1, report));
    KERF_TRY(kerf__check_param(u, 0.0, 1.0, 2, 0, report));
    KERF_TRY(kerf__check_param(v, 0.0, 1.0, 3, 0, report));
    KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    patch_d2(patch, u, v, out);
    return kerf__done(report, KERF_OK);
}

/* Apply a curve operation to every column (dir 0: along u) or row (dir 1)
 * of the homogeneous net h (m+1 by n+1, stride hd). */
static void gather(const double *h, size_t m, size_t n, size_t hd, int dir, size_t line, double *row)
{
    size_t t, cnt = dir == 0 ? m + 1 : n + 1;
    for (t = 0; t < cnt; ++t) {
        size_t i = dir == 0 ? t : line, j = dir == 0 ? line : t;
        memcpy(row + t * hd, h + (i * (n + 1) + j) * hd, hd * sizeof(double));
    }
}

static void scatter(double *h, size_t m, size_t n, size_t hd, int dir, size_t line, const double *row)
{
    size_t t, cnt = dir == 0 ? m + 1 : n + 1;
    for (t = 0; t < cnt; ++t) {
        size_t i = dir == 0 ? t : line, j = dir == 0 ? line : t;
        memcpy(h + (i * (n + 1) + j) * hd, row + t * hd, hd * sizeof(double));
    }
}

kerf_status kerf_patch_split(const kerf_patch *patch, int32_t dir, double t, double *lo_points, double *lo_weights,
                             double *hi_points, double *hi_weights, kerf_report *report)
{
    double h[KERF_PATCH_MAX * KERF_HDIM], lo[KERF_PATCH_MAX * KERF_HDIM], hi[KERF_PATCH_MAX * KERF_HDIM];
    double row[KERF_SEG_DOUBLES], l[KERF_SEG_DOUBLES], r[KERF_SEG_DOUBLES];
    size_t m, n, hd, line, lines, deg, cnt;
    KERF_BEGIN(report);
    KERF_TRY(check_patch(patch, 1, report));
    if (dir != 0 && dir != 1) return kerf__fail(report, KERF_ERR_INVALID, 2, -1, "dir %d must be 0 (u) or 1 (v)", dir);
    KERF_TRY(kerf__check_param(t, 0.0, 1.0, 3, 0, report));
    KERF_TRY(kerf__check_ptr(lo_points, 4, "lo_points", report));
    KERF_TRY(kerf__check_ptr(hi_points, 6, "hi_points", report));
    if (patch->weights) {
        KERF_TRY(kerf__check_ptr(lo_weights, 5, "lo_weights", report));
        KERF_TRY(kerf__check_ptr(hi_weights, 7, "hi_weights", report));
    }
    m = patch->degree_u;
    n = patch->degree_v;
    hd = pack_patch(patch, h);
    deg = dir == 0 ? m : n;
    lines = dir == 0 ? n + 1 : m + 1;
    cnt = (m + 1) * (n + 1);
    for (line = 0; line < lines; ++line) {
        gather(h, m, n, hd, dir, line, row);
        kerf__split_rows(deg, hd, row, t, l, r);
        scatter(lo, m, n, hd, dir, line, l);
        scatter(hi, m, n, hd, dir, line, r);
    }
    unpack_patch(cnt, patch->dim, patch->weights != NULL, lo, lo_points, lo_weights);
    unpack_patch(cnt, patch->dim, patch->weights != NULL, hi, hi_points, hi_weights);
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_patch_elevate(const kerf_patch *patch, size_t ru, size_t rv, double *out_points,
                               double *out_weights, kerf_report *report)
{
    double h[KERF_PATCH_MAX * KERF_HDIM], g[KERF_PATCH_MAX * KERF_HDIM], o[KERF_PATCH_MAX * KERF_HDIM];
    double row[KERF_SEG_DOUBLES], e[KERF_SEG_DOUBLES];
    size_t m, n, hd, line, M, Nn;
    KERF_BEGIN(report);
    KERF_TRY(check_patch(patch, 1, report));
    m = patch->degree_u;
    n = patch->degree_v;
    if (m + ru > KERF_MAX_DEGREE || n + rv > KERF_MAX_DEGREE)
        return kerf__fail(report, KERF_ERR_INVALID, 2, -1, "elevated degrees (%zu, %zu) exceed %d", m + ru, n + rv,
                          KERF_MAX_DEGREE);
    KERF_TRY(kerf__check_ptr(out_points, 4, "out_points", report));
    if (patch->weights) KERF_TRY(kerf__check_ptr(out_weights, 5, "out_weights", report));
    hd = pack_patch(patch, h);
    M = m + ru;
    Nn = n + rv;
    /* u first: (m+1) x (n+1) -> (M+1) x (n+1) in g */
    for (line = 0; line <= n; ++line) {
        gather(h, m, n, hd, 0, line, row);
        kerf__elevate_rows(m, hd, row, ru, e);
        scatter(g, M, n, hd, 0, line, e);
    }
    for (line = 0; line <= M; ++line) {
        gather(g, M, n, hd, 1, line, row);
        kerf__elevate_rows(n, hd, row, rv, e);
        scatter(o, M, Nn, hd, 1, line, e);
    }
    unpack_patch((M + 1) * (Nn + 1), patch->dim, patch->weights != NULL, o, out_points, out_weights);
    return kerf__done(report, KERF_OK);
}

/* ---- differential geometry ------------------------------------------------------ */

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Curvatures and principal directions from the fundamental forms in f, by the
 * shape operator -I^-1 II written in the orthonormal tangent frame
 * e1 = S_u / |S_u|, e2 = n x e1.  With S_u = al e1 and S_v = be e1 + ga e2
 * (ga = |S_u x S_v| / al > 0) the map J = [[al, be], [0, ga]] takes (du, dv)
 * to frame coordinates, and the operator is the symmetric
 * [[a, b], [b, c]] = -J^-T II J^-1.  Its eigenvalues
 * (a + c)/2 +- hypot((a - c)/2, b) keep their accuracy at an umbilic
 * (a = c, b = 0), where H +- sqrt(H^2 - K) loses half the digits (the square
 * root of a rounding error of H^2: 1e-8 on a sphere), and the eigenvector
 * angle th = atan2(2b, a - c)/2 gives both directions in one step. */
static void curvatures(kerf_surface_frame *f)
{
    double e1[3], e2[3], al = sqrt(f->E), be, ga, ia, ib, ig, x12, x22, a, b, c, rad, th;
    int q;
    for (q = 0; q < 3; ++q) e1[q] = f->du[q] / al;
    cross3(f->normal, e1, e2);
    be = dot3(f->dv, e1);
    ga = dot3(f->dv, e2);
    ia = 1.0 / al; /* J^-1 = [[ia, ib], [0, ig]] */
    ib = -be / (al * ga);
    ig = 1.0 / ga;
    x12 = f->L * ib + f->M * ig; /* II J^-1 = [[L ia, x12], [M ia, x22]] */
    x22 = f->M * ib + f->N * ig;
    a = -ia * ia * f->L;
    b = -ia * x12;
    c = -(ib * x12 + ig * x22);
    rad = hypot(0.5 * (a - c), b);
    f->H = 0.5 * (a + c);
    f->K = a * c - b * b;
    f->k_max = f->H + rad;
    f->k_min = f->H - rad;
    th = 0.5 * atan2(2.0 * b, a - c);
    for (q = 0; q < 3; ++q) {
        f->dir_max[q] = cos(th) * e1[q] + sin(th) * e2[q];
        f->dir_min[q] = -sin(th) * e1[q] + cos(th) * e2[q];
    }
}

/* Frame of a checked 3-D patch; returns 0, or -1 where there is no normal. */
static int frame_at(const kerf_patch *p, double u, double v, kerf_surface_frame *f, double *nu, double *nv)
{
    double D[18], c[3], len, det;
    int q;
    patch_d2(p, u, v, D);
    memset(f, 0, sizeof *f);
    for (q = 0; q < 3; ++q) {
        f->point[q] = D[q];
        f->du[q] = D[3 + q];
        f->dv[q] = D[6 + q];
    }
    cross3(f->du, f->dv, c);
    len = sqrt(dot3(c, c));
    if (!(len > 0.0)) return -1;
    for (q = 0; q < 3; ++q) f->normal[q] = c[q] / len;
    f->E = dot3(f->du, f->du);
    f->F = dot3(f->du, f->dv);
    f->G = dot3(f->dv, f->dv);
    f->L = dot3(D + 9, f->normal);
    f->M = dot3(D + 12, f->normal);
    f->N = dot3(D + 15, f->normal);
    det = f->E * f->G - f->F * f->F;
    if (!(det > 0.0)) return -1;
    curvatures(f);
    if (nu && nv) {
        /* Weingarten: n_u, n_v in the tangent plane */
        double a11 = (f->F * f->M - f->G * f->L) / det, a12 = (f->F * f->L - f->E * f->M) / det;
        double a21 = (f->F * f->N - f->G * f->M) / det, a22 = (f->F * f->M - f->E * f->N) / det;
        for (q = 0; q < 3; ++q) {
            nu[q] = a11 * f->du[q] + a12 * f->dv[q];
            nv[q] = a21 * f->du[q] + a22 * f->dv[q];
        }
    }
    return 0;
}

static kerf_status check_frame_args(const kerf_patch *patch, double u, double v, const void *out, int arg_u,
                                    kerf_report *report)
{
    KERF_TRY(check_patch(patch, 1, report));
    if (patch->dim != 3)
        return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "surface frames need dim 3 (got %zu)", patch->dim);
    KERF_TRY(kerf__check_param(u, 0.0, 1.0, arg_u, 0, report));
    KERF_TRY(kerf__check_param(v, 0.0, 1.0, arg_u + 1, 0, report));
    return kerf__check_ptr(out, arg_u + 2, "out", report);
}

kerf_status kerf_patch_frame(const kerf_patch *patch, double u, double v, kerf_surface_frame *out,
                             kerf_report *report)
{
    KERF_BEGIN(report);
    KERF_TRY(check_frame_args(patch, u, v, out, 2, report));
    if (frame_at(patch, u, v, out, NULL, NULL) != 0)
        return kerf__fail(report, KERF_ERR_DEGENERATE, 1, -1, "no normal at (%g, %g): S_u x S_v = 0", u, v);
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_patch_offset_frame(const kerf_patch *patch, double d, double u, double v, kerf_surface_frame *out,
                                    kerf_report *report)
{
    kerf_surface_frame f, o;
    double nu[3], nv[3], gmax, gmin, g, s, kmax, kmin;
    int q;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    KERF_TRY(check_frame_args(patch, u, v, out, 3, report));
    if (frame_at(patch, u, v, &f, nu, nv) != 0)
        return kerf__fail(report, KERF_ERR_DEGENERATE, 1, -1, "no normal at (%g, %g): S_u x S_v = 0", u, v);
    gmax = 1.0 + d * f.k_max;
    gmin = 1.0 + d * f.k_min;
    g = gmax * gmin; /* = 1 + 2 H d + K d^2 */
    if (g == 0.0)
        return kerf__fail(report, KERF_ERR_DEGENERATE, 2, -1,
                          "(%g, %g) is a ridge point of the offset at d = %g: 1 + d k = 0", u, v, d);
    s = g < 0 ? -1.0 : 1.0;
    memset(&o, 0, sizeof o);
    for (q = 0; q < 3; ++q) {
        o.point[q] = f.point[q] + d * f.normal[q];
        o.du[q] = f.du[q] + d * nu[q];
        o.dv[q] = f.dv[q] + d * nv[q];
        o.normal[q] = s * f.normal[q]; /* 13.20 */
    }
    o.E = dot3(o.du, o.du);
    o.F = dot3(o.du, o.dv);
    o.G = dot3(o.dv, o.dv);
    /* II of the offset: -r_i . n_j with n = s n, r_i = S_i + d n_i */
    o.L = s * (f.L - d * dot3(nu, nu));
    o.M = s * (f.M - d * dot3(nu, nv));
    o.N = s * (f.N - d * dot3(nv, nv));
    o.K = f.K / g;                         /* 13.21 */
    o.H = (f.H + f.K * d) / fabs(g);       /* 13.22 */
    kmax = gmin * f.k_max / fabs(g);       /* 13.23 */
    kmin = gmax * f.k_min / fabs(g);       /* 13.24 */
    if (kmax >= kmin) {
        o.k_max = kmax;
        o.k_min = kmin;
        memcpy(o.dir_max, f.dir_max, sizeof o.dir_max);
        memcpy(o.dir_min, f.dir_min, sizeof o.dir_min);
    } else {
        o.k_max = kmin;
        o.k_min = kmax;
        memcpy(o.dir_max, f.dir_min, sizeof o.dir_max);
        memcpy(o.dir_min, f.dir_max, sizeof o.dir_min);
    }
    *out = o;
    return kerf__done(report, KERF_OK);
}

/* ---- curvature extremes ----------------------------------------------------------- */

/* sign * k_max or sign * k_min at (u, v) clamped into the square; +inf where
 * there is no normal (never the extreme). */
static double kval(const kerf_patch *p, double u, double v, int which, double sign)
{
    kerf_surface_frame f;
    u = u < 0 ? 0 : (u > 1 ? 1 : u);
    v = v < 0 ? 0 : (v > 1 ? 1 : v);
    if (frame_at(p, u, v, &f, NULL, NULL) != 0) return HUGE_VAL;
    return sign * (which ? f.k_max : f.k_min);
}

/* Rounding error of k at (u, v): de Casteljau's derivatives carry a relative
 * error of about (degree) eps of the net's size, and k = -II/I divides the
 * second derivatives' error by |S_u|^2 and |S_v|^2, so the bound is
 * KERF_SURF_ROUND (m + n + 2) eps (|k| + |2nd derivatives| / min(E, G)).
 * KERF_SURF_ROUND = 64 trades width (about 1e-13 relative on a bicubic:
 * the sphere band's range is 0.5 -+ 3e-13) for room over the estimate's
 * constant; tests/python/test_curvature_bounds.py checks the range against
 * an independent dense sampling. */
#define KERF_SURF_ROUND 64.0
static double kmargin(const kerf_patch *p, double u, double v, double k)
{
    double D[18], s2 = 0.0, e, g;
    int i;
    patch_d2(p, u, v, D);
    for (i = 9; i < 18; ++i) s2 += fabs(D[i]);
    e = dot3(D + 3, D + 3);
    g = dot3(D + 6, D + 6);
    e = e < g ? e : g;
    if (!(e > 0.0)) return 0.0;
    return KERF_SURF_ROUND * (double)(p->degree_u + p->degree_v + 2) * DBL_EPSILON * (fabs(k) + s2 / e);
}

/* Compass search for a local minimum of sign * k from (u, v), value fu: the
 * eight axis and diagonal moves of step s, the step halved where none is
 * lower, down to KERF_SURF_STEP_MIN.  For a smooth k it stops where the
 * gradient is O(step), so the value is within rounding of the local extreme
 * (a boundary extreme too: the moves are clamped into the square).  At most
 * KERF_SURF_DESCEND_EVALS evaluations: a smooth extreme takes 300-600 (37
 * halvings of 8 moves and the steps between); where k grows without bound
 * along a valley (towards a point without a normal) the walk at a small
 * step would not end: a fuzzed patch took over 10 s before the cap. */
#define KERF_SURF_STEP_MIN 1e-13
#define KERF_SURF_DESCEND_EVALS 4000
static double kdescend(const kerf_patch *p, int which, double sign, double *u, double *v, double fu, double s)
{
    static const double dirs[8][2] = { { 1, 0 }, { -1, 0 }, { 0, 1 }, { 0, -1 },
                                       { 0.7071067811865476, 0.7071067811865476 },
                                       { -0.7071067811865476, 0.7071067811865476 },
                                       { 0.7071067811865476, -0.7071067811865476 },
                                       { -0.7071067811865476, -0.7071067811865476 } };
    int k, moved, evals = 0;
    while (s > KERF_SURF_STEP_MIN && evals < KERF_SURF_DESCEND_EVALS) {
        moved = 0;
        for (k = 0; k < 8; ++k) {
            double nu = *u + s * dirs[k][0], nv = *v + s * dirs[k][1], f;
            ++evals;
            nu = nu < 0 ? 0 : (nu > 1 ? 1 : nu);
            nv = nv < 0 ? 0 : (nv > 1 ? 1 : nv);
            f = kval(p, nu, nv, which, sign);
            if (f < fu) {
                fu = f;
                *u = nu;
                *v = nv;
                moved = 1;
                break;
            }
        }
        if (!moved) s *= 0.5;
    }
    return fu;
}

/* Minimum of sign * k over the patch, widened by its rounding error: every
 * local minimum of the 33 x 33 grid (8 neighbours), best first, up to
 * KERF_SURF_STARTS of them, is refined by kdescend.  The grid only finds the
 * basins: a peak narrower than its spacing (1/32 of the square) can be
 * missed; the refinement then gives the basin's extreme to rounding. */
#define KERF_SURF_STARTS 8
static double kextreme(const kerf_patch *p, int which, double sign)
{
    enum { G = KERF_SURF_GRID };
    double val[G * G], h = 1.0 / (G - 1), best = HUGE_VAL, bu = 0.5, bv = 0.5, m;
    int start[KERF_SURF_STARTS], ns = 0, i, j, a, b, k;
    for (i = 0; i < G; ++i)
        for (j = 0; j < G; ++j) val[i * G + j] = kval(p, i * h, j * h, which, sign);
    for (i = 0; i < G; ++i)
        for (j = 0; j < G; ++j) {
            double f = val[i * G + j];
            int low = kerf__finite(f);
            for (a = i - 1; a <= i + 1 && low; ++a)
                for (b = j - 1; b <= j + 1 && low; ++b)
                    if (a >= 0 && a < G && b >= 0 && b < G && val[a * G + b] < f) low = 0;
            if (!low) continue;
            /* keep the KERF_SURF_STARTS lowest, sorted */
            if (ns < KERF_SURF_STARTS)
                k = ns++;
            else if (f < val[start[KERF_SURF_STARTS - 1]])
                k = KERF_SURF_STARTS - 1;
            else
                continue;
            for (; k > 0 && val[start[k - 1]] > f; --k) start[k] = start[k - 1];
            start[k] = i * G + j;
        }
    for (k = 0; k < ns; ++k) {
        double u = (start[k] / G) * h, v = (start[k] % G) * h;
        double f = kdescend(p, which, sign, &u, &v, val[start[k]], 0.5 * h);
        if (f < best) {
            best = f;
            bu = u;
            bv = v;
        }
    }
    if (!kerf__finite(best)) return best;
    m = kmargin(p, bu, bv, best);
    /* a k of 0 (a cylinder's axis) stays 0 rather than widening to -m: its
     * critical distance 1/m would lie beyond the coordinates' range */
    return best >= 0.0 && best - m < 0.0 ? 0.0 : best - m;
}

kerf_status kerf_patch_curvature_range(const kerf_patch *patch, double *k_min, double *k_max, double *d_pos,
                                       double *d_neg, kerf_report *report)
{
    double kmin, kmax;
    KERF_BEGIN(report);
    KERF_TRY(check_patch(patch, 1, report));
    if (patch->dim != 3)
        return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "surface curvatures need dim 3 (got %zu)", patch->dim);
    kmin = kextreme(patch, 0, 1.0);
    kmax = -kextreme(patch, 1, -1.0);
    if (!kerf__finite(kmin) || !kerf__finite(kmax))
        return kerf__fail(report, KERF_ERR_DEGENERATE, 1, -1, "the patch has no normal anywhere sampled");
    if (k_min) *k_min = kmin;
    if (k_max) *k_max = kmax;
    if (d_pos) *d_pos = kmin < 0 ? -1.0 / kmin : HUGE_VAL;
    if (d_neg) *d_neg = kmax > 0 ? -1.0 / kmax : -HUGE_VAL;
    return kerf__done(report, KERF_OK);
}

/* ---- B-spline surfaces ------------------------------------------------------------ */

static kerf_status check_bsurf(const kerf_bspline_surface *s, int arg, kerf_report *r)
{
    size_t i, n;
    KERF_TRY(kerf__check_ptr(s, arg, "surface", r));
    if (s->degree_u < 1 || s->degree_u > KERF_MAX_DEGREE || s->degree_v < 1 || s->degree_v > KERF_MAX_DEGREE)
        return kerf__fail(r, KERF_ERR_INVALID, arg, -1, "surface degrees (%zu, %zu) must be in 1..%d", s->degree_u,
                          s->degree_v, KERF_MAX_DEGREE);
    if (s->dim < 1 || s->dim > KERF_MAX_DIM)
        return kerf__fail(r, KERF_ERR_INVALID, arg, -1, "surface dim %zu must be in 1..%d", s->dim, KERF_MAX_DIM);
    if (s->count_u < s->degree_u + 1 || s->count_v < s->degree_v + 1)
        return kerf__fail(r, KERF_ERR_INVALID, arg, -1, "%zu x %zu control points are too few for degrees (%zu, %zu)",
                          s->count_u, s->count_v, s->degree_u, s->degree_v);
    KERF_TRY(kerf__check_ptr(s->points, arg, "surface points", r));
    KERF_TRY(kerf__check_ptr(s->knots_u, arg, "knots_u", r));
    KERF_TRY(kerf__check_ptr(s->knots_v, arg, "knots_v", r));
    n = s->count_u * s->count_v;
    for (i = 0; i < n * s->dim; ++i)
        KERF_TRY(kerf__check_coord(s->points[i], arg, (long long)(i / s->dim), "control point", r));
    if (s->weights)
        for (i = 0; i < n; ++i) KERF_TRY(kerf__check_weight(s->weights[i], arg, (long long)i, r));
    {
        const double *kv[2] = { s->knots_u, s->knots_v };
        size_t cnt[2] = { s->count_u + s->degree_u + 1, s->count_v + s->degree_v + 1 };
        size_t deg[2] = { s->degree_u, s->degree_v }, c;
        for (c = 0; c < 2; ++c) {
            for (i = 0; i < cnt[c]; ++i) {
                if (!kerf__finite(kv[c][i]))
                    return kerf__fail(r, KERF_ERR_NONFINITE, arg, (long long)i, "knot %zu in %c is not finite", i,
                                      c ? 'v' : 'u');
                KERF_TRY(kerf__check_coord(kv[c][i], arg, (long long)i, c ? "knot in v" : "knot in u", r));
                if (i > 0 && kv[c][i] < kv[c][i - 1])
                    return kerf__fail(r, KERF_ERR_KNOTS, arg, (long long)i, "knot %zu in %c decreases", i,
                                      c ? 'v' : 'u');
            }
            if (!(kv[c][cnt[c] - deg[c] - 1] > kv[c][deg[c]]))
                return kerf__fail(r, KERF_ERR_KNOTS, arg, -1, "the %c domain is empty", c ? 'v' : 'u');
            for (i = deg[c] + 1; i + deg[c] + 1 < cnt[c]; ++i) {
                size_t mlt = 1;
                while (i + mlt < cnt[c] - deg[c] - 1 && kv[c][i + mlt] == kv[c][i]) ++mlt;
                if (mlt > deg[c])
                    return kerf__fail(r, KERF_ERR_KNOTS, arg, (long long)i,
                                      "interior knot %zu in %c has multiplicity %zu > degree", i, c ? 'v' : 'u', mlt);
                i += mlt - 1;
            }
        }
    }
    return KERF_OK;
}

/* A net of `count` lines (along the converted direction) of `width` doubles. */
typedef struct {
    double *h;
    double *knots;
    size_t count, width, nk, cap;
} net_t;

/* Boehm: insert t once into net (degree p). */
static int insert_once(const kerf_allocator *a, net_t *net, size_t p, double t)
{
    size_t k, i, c, w = net->width;
    double *nh, *nk;
    /* span k: knots[k] <= t < knots[k+1], within [p, count - 1] */
    k = p;
    while (k + 1 < net->count && net->knots[k + 1] <= t) ++k;
    nh = (double *)kerf__alloc(a, (net->count + 1) * w * sizeof(double));
    nk = (double *)kerf__alloc(a, (net->nk + 1) * sizeof(double));
    if (!nh || !nk) {
        kerf__free(a, nh);
        kerf__free(a, nk);
        return -1;
    }
    for (i = 0; i <= net->count; ++i) {
        double *dst = nh + i * w;
        if (i + p <= k) {
            memcpy(dst, net->h + i * w, w * sizeof(double));
        } else if (i > k) {
            memcpy(dst, net->h + (i - 1) * w, w * sizeof(double));
        } else {
            double al = (t - net->knots[i]) / (net->knots[i + p] - net->knots[i]);
            for (c = 0; c < w; ++c) dst[c] = al * net->h[i * w + c] + (1.0 - al) * net->h[(i - 1) * w + c];
        }
    }
    for (i = 0; i <= k; ++i) nk[i] = net->knots[i];
    nk[k + 1] = t;
    for (i = k + 1; i < net->nk; ++i) nk[i + 1] = net->knots[i];
    kerf__free(a, net->h);
    kerf__free(a, net->knots);
    net->h = nh;
    net->knots = nk;
    ++net->count;
    ++net->nk;
    return 0;
}

/* Raise every knot inside [knots[p], knots[count]] (ends included) to
 * multiplicity p. */
static int to_bezier(const kerf_allocator *a, net_t *net, size_t p)
{
    size_t i = p;
    while (i <= net->count) {
        double t = net->knots[i];
        size_t mlt = 0, j;
        for (j = 0; j < net->nk; ++j)
            if (net->knots[j] == t) ++mlt;
        while (mlt < p) {
            if (insert_once(a, net, p, t) != 0) return -1;
            ++mlt;
        }
        /* next distinct knot within the domain */
        while (i <= net->count && net->knots[i] == t) ++i;
        if (i > net->count) break;
    }
    return 0;
}

/* Distinct span boundaries of the domain [knots[p], knots[count]]. */
static size_t spans(const double *knots, size_t p, size_t count, double *out)
{
    size_t i, n = 0;
    for (i = p; i <= count; ++i)
        if (n == 0 || knots[i] > out[n - 1]) {
            if (out) out[n] = knots[i];
            ++n;
        }
    return n - 1;
}

kerf_status kerf_bspline_surface_patch_count(const kerf_bspline_surface *surface, size_t *count_u, size_t *count_v,
                                             kerf_report *report)
{
    double *tmp;
    size_t nu, nv;
    const kerf_allocator *a = NULL;
    KERF_BEGIN(report);
    KERF_TRY(check_bsurf(surface, 1, report));
    tmp = (double *)kerf__alloc(a, (surface->count_u + surface->count_v + 2) * sizeof(double));
    if (!tmp) return kerf__fail(report, KERF_ERR_NOMEM, 1, -1, "out of memory");
    nu = spans(surface->knots_u, surface->degree_u, surface->count_u, tmp);
    nv = spans(surface->knots_v, surface->degree_v, surface->count_v, tmp);
    kerf__free(a, tmp);
    if (count_u) *count_u = nu;
    if (count_v) *count_v = nv;
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_bspline_surface_to_patches(const kerf_bspline_surface *surface, double *out_points,
                                            double *out_weights, double *spans_u, double *spans_v,
                                            kerf_report *report)
{
    const kerf_allocator *a = NULL;
    size_t p, q, hd, i, j, k, nu = 0, nv = 0, cu, cv, per;
    net_t U, V;
    double *su = NULL, *sv = NULL, *tr = NULL;
    kerf_status st = KERF_OK;
    KERF_BEGIN(report);
    KERF_TRY(check_bsurf(surface, 1, report));
    KERF_TRY(kerf__check_ptr(out_points, 2, "out_points", report));
    if (surface->weights) KERF_TRY(kerf__check_ptr(out_weights, 3, "out_weights", report));
    p = surface->degree_u;
    q = surface->degree_v;
    hd = surface->dim + (surface->weights ? 1 : 0);
    memset(&U, 0, sizeof U);
    memset(&V, 0, sizeof V);
    /* u: lines are the u-rows of the net (each count_v * hd wide) */
    U.count = surface->count_u;
    U.width = surface->count_v * hd;
    U.nk = surface->count_u + p + 1;
    U.h = (double *)kerf__alloc(a, U.count * U.width * sizeof(double));
    U.knots = (double *)kerf__alloc(a, U.nk * sizeof(double));
    su = (double *)kerf__alloc(a, (U.nk + 1) * sizeof(double));
    sv = (double *)kerf__alloc(a, (surface->count_v + q + 2) * sizeof(double));
    if (!U.h || !U.knots || !su || !sv) goto nomem;
    for (i = 0; i < surface->count_u * surface->count_v; ++i) {
        double w = surface->weights ? surface->weights[i] : 1.0;
        for (k = 0; k < surface->dim; ++k) U.h[i * hd + k] = w * surface->points[i * surface->dim + k];
        if (surface->weights) U.h[i * hd + surface->dim] = w;
    }
    memcpy(U.knots, surface->knots_u, U.nk * sizeof(double));
    nu = spans(surface->knots_u, p, surface->count_u, su);
    nv = spans(surface->knots_v, q, surface->count_v, sv);
    if (to_bezier(a, &U, p) != 0) goto nomem;
    /* v: transpose so that lines are v-columns (each cu * hd wide) */
    cu = U.count;
    cv = surface->count_v;
    V.count = cv;
    V.width = cu * hd;
    V.nk = cv + q + 1;
    V.h = (double *)kerf__alloc(a, V.count * V.width * sizeof(double));
    V.knots = (double *)kerf__alloc(a, V.nk * sizeof(double));
    if (!V.h || !V.knots) goto nomem;
    for (i = 0; i < cu; ++i)
        for (j = 0; j < cv; ++j) memcpy(V.h + (j * cu + i) * hd, U.h + (i * cv + j) * hd, hd * sizeof(double));
    memcpy(V.knots, surface->knots_v, V.nk * sizeof(double));
    if (to_bezier(a, &V, q) != 0) goto nomem;
    /* extract: span a in u starts at the u-index of its left knot minus p */
    per = (p + 1) * (q + 1);
    tr = (double *)kerf__alloc(a, per * hd * sizeof(double));
    if (!tr) goto nomem;
    {
        size_t au = 0, av, ku, kv;
        for (ku = p; ku < U.count; ++ku) {
            if (!(U.knots[ku + 1] > U.knots[ku])) continue;
            av = 0;
            for (kv = q; kv < V.count; ++kv) {
                size_t idx;
                if (!(V.knots[kv + 1] > V.knots[kv])) continue;
                for (i = 0; i <= p; ++i)
                    for (j = 0; j <= q; ++j)
                        memcpy(tr + (i * (q + 1) + j) * hd, V.h + ((kv - q + j) * cu + (ku - p + i)) * hd,
                               hd * sizeof(double));
                idx = au * nv + av;
                unpack_patch(per, surface->dim, surface->weights != NULL, tr, out_points + idx * per * surface->dim,
                             surface->weights ? out_weights + idx * per : NULL);
                ++av;
            }
            ++au;
        }
    }
    if (spans_u) memcpy(spans_u, su, (nu + 1) * sizeof(double));
    if (spans_v) memcpy(spans_v, sv, (nv + 1) * sizeof(double));
    goto done;
nomem:
    st = kerf__fail(report, KERF_ERR_NOMEM, 1, -1, "out of memory");
done:
    kerf__free(a, U.h);
    kerf__free(a, U.knots);
    kerf__free(a, V.h);
    kerf__free(a, V.knots);
    kerf__free(a, su);
    kerf__free(a, sv);
    kerf__free(a, tr);
    return st < 0 ? st : kerf__done(report, KERF_OK);
}

kerf_status kerf_bspline_surface_insert_knot(const kerf_bspline_surface *surface, int32_t dir, double t, size_t times,
                                             double *out_points, double *out_weights, double *out_knots,
                                             kerf_report *report)
{
    const kerf_allocator *a = NULL;
    size_t p, cnt, other, hd, i, j, k, mult = 0, nk;
    const double *kv;
    net_t N;
    KERF_BEGIN(report);
    KERF_TRY(check_bsurf(surface, 1, report));
    if (dir != 0 && dir != 1) return kerf__fail(report, KERF_ERR_INVALID, 2, -1, "dir %d must be 0 (u) or 1 (v)", dir);
    p = dir == 0 ? surface->degree_u : surface->degree_v;
    cnt = dir == 0 ? surface->count_u : surface->count_v;
    other = dir == 0 ? surface->count_v : surface->count_u;
    kv = dir == 0 ? surface->knots_u : surface->knots_v;
    nk = cnt + p + 1;
    KERF_TRY(kerf__check_param(t, kv[p], kv[cnt], 3, 0, report));
    KERF_TRY(kerf__check_ptr(out_points, 5, "out_points", report));
    if (surface->weights) KERF_TRY(kerf__check_ptr(out_weights, 6, "out_weights", report));
    KERF_TRY(kerf__check_ptr(out_knots, 7, "out_knots", report));
    for (i = 0; i < nk; ++i)
        if (kv[i] == t) ++mult;
    if (mult + times > p && !(t == kv[p] || t == kv[cnt]))
        return kerf__fail(report, KERF_ERR_KNOTS, 4, -1, "inserting %g %zu times would make its multiplicity %zu > %zu",
                          t, times, mult + times, p);
    if (times == 0) {
        memcpy(out_points, surface->points, surface->count_u * surface->count_v * surface->dim * sizeof(double));
        if (surface->weights) memcpy(out_weights, surface->weights, surface->count_u * surface->count_v * sizeof(double));
        memcpy(out_knots, kv, nk * sizeof(double));
        return kerf__done(report, KERF_OK);
    }
    hd = surface->dim + (surface->weights ? 1 : 0);
    memset(&N, 0, sizeof N);
    N.count = cnt;
    N.width = other * hd;
    N.nk = nk;
    N.h = (double *)kerf__alloc(a, cnt * N.width * sizeof(double));
    N.knots = (double *)kerf__alloc(a, nk * sizeof(double));
    if (!N.h || !N.knots) goto nomem;
    /* lines along the direction: line i holds the other direction's points */
    for (i = 0; i < surface->count_u; ++i)
        for (j = 0; j < surface->count_v; ++j) {
            size_t line = dir == 0 ? i : j, pos = dir == 0 ? j : i, src = i * surface->count_v + j;
            double w = surface->weights ? surface->weights[src] : 1.0, *dst = N.h + line * N.width + pos * hd;
            for (k = 0; k < surface->dim; ++k) dst[k] = w * surface->points[src * surface->dim + k];
            if (surface->weights) dst[surface->dim] = w;
        }
    memcpy(N.knots, kv, nk * sizeof(double));
    for (k = 0; k < times; ++k)
        if (insert_once(a, &N, p, t) != 0) goto nomem;
    {
        size_t cu = dir == 0 ? N.count : surface->count_u, cv = dir == 0 ? surface->count_v : N.count;
        for (i = 0; i < cu; ++i)
            for (j = 0; j < cv; ++j) {
                size_t line = dir == 0 ? i : j, pos = dir == 0 ? j : i, dst = i * cv + j;
                const double *h = N.h + line * N.width + pos * hd;
                double w = surface->weights ? h[surface->dim] : 1.0;
                for (k = 0; k < surface->dim; ++k) out_points[dst * surface->dim + k] = h[k] / w;
                if (surface->weights) out_weights[dst] = w;
            }
    }
    memcpy(out_knots, N.knots, N.nk * sizeof(double));
    kerf__free(a, N.h);
    kerf__free(a, N.knots);
    return kerf__done(report, KERF_OK);
nomem:
    kerf__free(a, N.h);
    kerf__free(a, N.knots);
    return kerf__fail(report, KERF_ERR_NOMEM, 1, -1, "out of memory");
}

static size_t bs_basis(const double *U, size_t count, size_t p, double t, double *N);

kerf_status kerf_bspline_surface_eval(const kerf_bspline_surface *surface, double u, double v, double *out,
                                      kerf_report *report)
{
    /* the (p+1)(q+1) basis functions that do not vanish at (u, v): no
     * conversion of the whole surface for one point */
    double Nu[KERF_MAX_DEGREE + 1], Nv[KERF_MAX_DEGREE + 1], acc[KERF_MAX_DIM] = { 0 }, wsum = 0.0;
    size_t su, sv, i, j, k, p, q;
    KERF_BEGIN(report);
    KERF_TRY(check_bsurf(surface, 1, report));
    p = surface->degree_u;
    q = surface->degree_v;
    KERF_TRY(kerf__check_param(u, surface->knots_u[p], surface->knots_u[surface->count_u], 2, 0, report));
    KERF_TRY(kerf__check_param(v, surface->knots_v[q], surface->knots_v[surface->count_v], 3, 0, report));
    KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    su = bs_basis(surface->knots_u, surface->count_u, p, u, Nu);
    sv = bs_basis(surface->knots_v, surface->count_v, q, v, Nv);
    for (i = 0; i <= p; ++i)
        for (j = 0; j <= q; ++j) {
            size_t idx = (su - p + i) * surface->count_v + (sv - q + j);
            double bw = Nu[i] * Nv[j] * (surface->weights ? surface->weights[idx] : 1.0);
            for (k = 0; k < surface->dim; ++k) acc[k] += bw * surface->points[idx * surface->dim + k];
            wsum += bw;
        }
    for (k = 0; k < surface->dim; ++k) out[k] = surface->weights ? acc[k] / wsum : acc[k];
    return kerf__done(report, KERF_OK);
}

/* ---- ridges ---------------------------------------------------------------------- */

#define KERF_RIDGE_BISECT 48
#define KERF_RIDGE_MAX_GRID 4096u

/* f = 1 + d k (which: 0 k_min, 1 k_max); NaN where there is no normal. */
static double ridge_f(const kerf_patch *p, double d, int which, double u, double v)
{
    kerf_surface_frame f;
    if (frame_at(p, u, v, &f, NULL, NULL) != 0) return NAN;
    return 1.0 + d * (which ? f.k_max : f.k_min);
}

/* The zero of f on the segment (u0, v0)-(u1, v1); f0 = f(u0, v0) has the
 * other sign than f at the far end. */
static void ridge_bisect(const kerf_patch *p, double d, int which, double u0, double v0, double f0, double u1,
                         double v1, double *u, double *v)
{
    double a = 0.0, b = 1.0;
    int it;
    for (it = 0; it < KERF_RIDGE_BISECT; ++it) {
        double m = 0.5 * (a + b), fm = ridge_f(p, d, which, u0 + m * (u1 - u0), v0 + m * (v1 - v0));
        if (isnan(fm)) break;
        if ((fm < 0) == (f0 < 0))
            a = m;
        else
            b = m;
    }
    *u = u0 + 0.5 * (a + b) * (u1 - u0);
    *v = v0 + 0.5 * (a + b) * (v1 - v0);
}

/* Edge ids on an n x n cell grid: horizontal edge (i, j)-(i+1, j) is
 * j (n) + i; vertical edge (i, j)-(i, j+1) is n (n+1) + i (n) + j. */
static long hedge(size_t n, size_t i, size_t j) { return (long)(j * n + i); }
static long vedge(size_t n, size_t i, size_t j) { return (long)(n * (n + 1) + i * n + j); }

typedef struct {
    long a, b; /* the two edges a cell segment joins */
    int used;
} rseg;

kerf_status kerf_patch_ridges(const kerf_patch *patch, double d, uint32_t grid, kerf_ridge_point *out,
                              size_t capacity, size_t *count, kerf_report *report)
{
    const kerf_allocator *al = NULL;
    size_t n, nedges, i, j, which, nseg = 0, segcap, npts = 0, ptcap = 0;
    double *f = NULL, *eu = NULL, *ev = NULL;
    int *has = NULL;
    long *sa = NULL, *sb = NULL;
    rseg *seg = NULL;
    kerf_ridge_point *pts = NULL;
    kerf_status st = KERF_OK;
    int32_t curve = 0;
    KERF_BEGIN(report);
    KERF_TRY(check_patch(patch, 1, report));
    if (patch->dim != 3) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "ridges need dim 3 (got %zu)", patch->dim);
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    if (grid > KERF_RIDGE_MAX_GRID)
        return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "grid %u exceeds %u", grid, KERF_RIDGE_MAX_GRID);
    KERF_TRY(kerf__check_ptr(count, 6, "count", report));
    if (capacity) KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    n = grid ? grid : KERF_RIDGE_GRID_DEFAULT;
    nedges = 2 * n * (n + 1);
    segcap = 2 * n * n;
    f = (double *)kerf__alloc(al, (n + 1) * (n + 1) * sizeof(double));
    eu = (double *)kerf__alloc(al, nedges * sizeof(double));
    ev = (double *)kerf__alloc(al, nedges * sizeof(double));
    has = (int *)kerf__alloc(al, nedges * sizeof(int));
    seg = (rseg *)kerf__alloc(al, segcap * sizeof(rseg));
    sa = (long *)kerf__alloc(al, nedges * sizeof(long));
    sb = (long *)kerf__alloc(al, nedges * sizeof(long));
    if (!f || !eu || !ev || !has || !seg || !sa || !sb) goto nomem;
    for (which = 0; which < 2; ++which) {
        double h = 1.0 / (double)n;
        nseg = 0;
        for (i = 0; i <= n; ++i)
            for (j = 0; j <= n; ++j) f[i * (n + 1) + j] = ridge_f(patch, d, (int)which, i * h, j * h);
#define FV(a, b) f[(a) * (n + 1) + (b)]
        /* crossings on the edges */
        for (i = 0; i < nedges; ++i) has[i] = 0;
        for (j = 0; j <= n; ++j)
            for (i = 0; i < n; ++i) {
                double a = FV(i, j), b = FV(i + 1, j);
                if (!isnan(a) && !isnan(b) && (a < 0) != (b < 0)) {
                    long e = hedge(n, i, j);
                    ridge_bisect(patch, d, (int)which, i * h, j * h, a, (i + 1) * h, j * h, &eu[e], &ev[e]);
                    has[e] = 1;
                }
            }
        for (i = 0; i <= n; ++i)
            for (j = 0; j < n; ++j) {
                double a = FV(i, j), b = FV(i, j + 1);
                if (!isnan(a) && !isnan(b) && (a < 0) != (b < 0)) {
                    long e = vedge(n, i, j);
                    ridge_bisect(patch, d, (int)which, i * h, j * h, a, i * h, (j + 1) * h, &eu[e], &ev[e]);
                    has[e] = 1;
                }
            }
        /* segments per cell: edges bottom, right, top, left */
        for (i = 0; i < n; ++i)
            for (j = 0; j < n; ++j) {
                long e[4] = { hedge(n, i, j), vedge(n, i + 1, j), hedge(n, i, j + 1), vedge(n, i, j) };
                long c[4];
                int k, m = 0;
                for (k = 0; k < 4; ++k)
                    if (has[e[k]]) c[m++] = e[k];
                if (m == 2) {
                    seg[nseg].a = c[0];
                    seg[nseg].b = c[1];
                    seg[nseg++].used = 0;
                } else if (m == 4) {
                    /* a saddle: the centre's sign decides which corners connect */
                    double fc = ridge_f(patch, d, (int)which, (i + 0.5) * h, (j + 0.5) * h);
                    int same = (fc < 0) == (FV(i, j) < 0);
                    /* corner (i, j) lies between the bottom and left edges */
                    seg[nseg].a = same ? e[0] : e[0];
                    seg[nseg].b = same ? e[1] : e[3];
                    seg[nseg++].used = 0;
                    seg[nseg].a = same ? e[2] : e[1];
                    seg[nseg].b = same ? e[3] : e[2];
                    seg[nseg++].used = 0;
                }
            }
#undef FV
        /* link the segments into polylines through their shared edges: every
         * crossing edge touches at most two segments (its two cells) */
        for (i = 0; i < nedges; ++i) sa[i] = sb[i] = -1;
        for (i = 0; i < nseg; ++i) {
            long ends[2] = { seg[i].a, seg[i].b };
            int k;
            for (k = 0; k < 2; ++k) {
                if (sa[ends[k]] < 0)
                    sa[ends[k]] = (long)i;
                else
                    sb[ends[k]] = (long)i;
            }
        }
        for (i = 0; i < nseg; ++i) {
            size_t start = npts, k;
            long at, s0 = (long)i, cs;
            int closed = 0;
            if (seg[i].used) continue;
            /* find an open end: walk backwards from segment i through edge a */
            at = seg[i].a;
            cs = s0;
            for (;;) {
                long nxt = sa[at] == cs ? sb[at] : sa[at];
                if (nxt < 0) break; /* an open end at edge `at` */
                if (nxt == s0) {    /* around a closed loop */
                    closed = 1;
                    break;
                }
                cs = nxt;
                at = seg[cs].a == at ? seg[cs].b : seg[cs].a;
            }
            if (closed) at = seg[i].a; /* start anywhere on a loop */
            /* forward walk from edge `at` */
            for (;;) {
                long sg;
                if (npts == ptcap) {
                    size_t nc = ptcap ? 2 * ptcap : 256;
                    kerf_ridge_point *np = (kerf_ridge_point *)kerf__enlarge(al, pts, npts, nc, sizeof *np);
                    if (!np) goto nomem;
                    pts = np;
                    ptcap = nc;
                }
                memset(&pts[npts], 0, sizeof pts[npts]);
                pts[npts].u = eu[at];
                pts[npts].v = ev[at];
                pts[npts].which = (int32_t)which;
                pts[npts].curve = curve;
                ++npts;
                sg = (sa[at] >= 0 && !seg[sa[at]].used) ? sa[at] : ((sb[at] >= 0 && !seg[sb[at]].used) ? sb[at] : -1);
                if (sg < 0) break;
                seg[sg].used = 1;
                at = seg[sg].a == at ? seg[sg].b : seg[sg].a;
                if (closed && at == seg[i].a) break; /* back at the start: not repeated */
            }
            for (k = start; k < npts; ++k) pts[k].closed = closed;
            ++curve;
        }
    }
    /* points in space */
    {
        size_t k;
        for (k = 0; k < npts; ++k) {
            kerf_surface_frame fr;
            int q;
            if (frame_at(patch, pts[k].u, pts[k].v, &fr, NULL, NULL) != 0) continue;
            for (q = 0; q < 3; ++q) {
                pts[k].point[q] = fr.point[q];
                pts[k].offset_point[q] = fr.point[q] + d * fr.normal[q];
            }
        }
    }
    *count = npts;
    if (npts > capacity) {
        st = kerf__fail(report, KERF_ERR_BUFFER, 5, (long long)npts, "%zu ridge points do not fit in %zu", npts,
                        capacity);
        goto done;
    }
    if (npts) memcpy(out, pts, npts * sizeof *pts);
    st = kerf__done(report, KERF_OK);
    goto done;
nomem:
    st = kerf__fail(report, KERF_ERR_NOMEM, 1, -1, "out of memory");
done:
    kerf__free(al, f);
    kerf__free(al, eu);
    kerf__free(al, ev);
    kerf__free(al, has);
    kerf__free(al, seg);
    kerf__free(al, sa);
    kerf__free(al, sb);
    kerf__free(al, pts);
    return st;
}

/* ---- owned surfaces ---------------------------------------------------------------- */

struct kerf_surface {
    const kerf_allocator *alloc;
    size_t p, q, cu, cv, dim;
    double *pts, *w, *ku, *kv;
};

void kerf_surface_free(kerf_surface *s)
{
    if (!s) return;
    kerf__free(s->alloc, s->pts);
    kerf__free(s->alloc, s->w);
    kerf__free(s->alloc, s->ku);
    kerf__free(s->alloc, s->kv);
    kerf__free(s->alloc, s);
}

kerf_status kerf_surface_view(const kerf_surface *surface, kerf_bspline_surface *view, kerf_report *report)
{
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(surface, 1, "surface", report));
    KERF_TRY(kerf__check_ptr(view, 2, "view", report));
    view->degree_u = surface->p;
    view->degree_v = surface->q;
    view->count_u = surface->cu;
    view->count_v = surface->cv;
    view->dim = surface->dim;
    view->points = surface->pts;
    view->weights = surface->w;
    view->knots_u = surface->ku;
    view->knots_v = surface->kv;
    return kerf__done(report, KERF_OK);
}

static kerf_surface *surface_new(const kerf_allocator *a, size_t p, size_t q, size_t cu, size_t cv, int rational)
{
    kerf_surface *s = (kerf_surface *)kerf__alloc(a, sizeof *s);
    if (!s) return NULL;
    memset(s, 0, sizeof *s);
    s->alloc = a;
    s->p = p;
    s->q = q;
    s->cu = cu;
    s->cv = cv;
    s->dim = 3;
    s->pts = (double *)kerf__alloc(a, cu * cv * 3 * sizeof(double));
    s->w = rational ? (double *)kerf__alloc(a, cu * cv * sizeof(double)) : NULL;
    s->ku = (double *)kerf__alloc(a, (cu + p + 1) * sizeof(double));
    s->kv = (double *)kerf__alloc(a, (cv + q + 1) * sizeof(double));
    if (!s->pts || (rational && !s->w) || !s->ku || !s->kv) {
        kerf_surface_free(s);
        return NULL;
    }
    return s;
}

/* ---- evaluating a B-spline surface through its patches --------------------------- */

typedef struct {
    size_t nu, nv, per, dim;
    kerf_patch pv;
    double *pts, *w, *su, *sv;
    const kerf_allocator *a;
} patchset;

static void ps_free(patchset *ps)
{
    kerf__free(ps->a, ps->pts);
    kerf__free(ps->a, ps->w);
    kerf__free(ps->a, ps->su);
    kerf__free(ps->a, ps->sv);
}

static int ps_init(patchset *ps, const kerf_bspline_surface *s, const kerf_allocator *a)
{
    memset(ps, 0, sizeof *ps);
    ps->a = a;
    if (kerf_bspline_surface_patch_count(s, &ps->nu, &ps->nv, NULL) != KERF_OK) return -1;
    ps->per = (s->degree_u + 1) * (s->degree_v + 1);
    ps->dim = s->dim;
    ps->pts = (double *)kerf__alloc(a, ps->nu * ps->nv * ps->per * s->dim * sizeof(double));
    ps->w = s->weights ? (double *)kerf__alloc(a, ps->nu * ps->nv * ps->per * sizeof(double)) : NULL;
    ps->su = (double *)kerf__alloc(a, (ps->nu + 1) * sizeof(double));
    ps->sv = (double *)kerf__alloc(a, (ps->nv + 1) * sizeof(double));
    if (!ps->pts || (s->weights && !ps->w) || !ps->su || !ps->sv) return -2;
    if (kerf_bspline_surface_to_patches(s, ps->pts, ps->w, ps->su, ps->sv, NULL) != KERF_OK) return -2;
    ps->pv.degree_u = s->degree_u;
    ps->pv.degree_v = s->degree_v;
    ps->pv.dim = s->dim;
    return 0;
}

/* S and partials (as patch_d2, but with respect to the surface parameters). */
static void ps_d2(patchset *ps, double u, double v, double *D)
{
    size_t a = 0, b = 0, k;
    double hu, hv, uu, vv;
    while (a + 1 < ps->nu && u >= ps->su[a + 1]) ++a;
    while (b + 1 < ps->nv && v >= ps->sv[b + 1]) ++b;
    ps->pv.points = ps->pts + (a * ps->nv + b) * ps->per * ps->dim;
    ps->pv.weights = ps->w ? ps->w + (a * ps->nv + b) * ps->per : NULL;
    hu = ps->su[a + 1] - ps->su[a];
    hv = ps->sv[b + 1] - ps->sv[b];
    uu = (u - ps->su[a]) / hu;
    vv = (v - ps->sv[b]) / hv;
    uu = uu < 0 ? 0 : (uu > 1 ? 1 : uu);
    vv = vv < 0 ? 0 : (vv > 1 ? 1 : vv);
    patch_d2(&ps->pv, uu, vv, D);
    for (k = 0; k < 3; ++k) {
        D[3 + k] /= hu;
        D[6 + k] /= hv;
        D[9 + k] /= hu * hu;
        D[12 + k] /= hu * hv;
        D[15 + k] /= hv * hv;
    }
}

typedef void (*d2_fn)(void *ctx, double u, double v, double *D);

static void patch_d2_fn(void *ctx, double u, double v, double *D) { patch_d2((const kerf_patch *)ctx, u, v, D); }
static void ps_d2_fn(void *ctx, double u, double v, double *D) { ps_d2((patchset *)ctx, u, v, D); }

/* Foot point of q on a surface by Newton from (u, v), kept in [0, 1]^2;
 * returns the distance. */
static double foot3(d2_fn f, void *ctx, const double *q, double u, double v)
{
    double D[18];
    int it, k;
    for (it = 0; it < 30; ++it) {
        double r[3], g0, g1, h00, h01, h11, det, du, dv;
        f(ctx, u, v, D);
        for (k = 0; k < 3; ++k) r[k] = D[k] - q[k];
        g0 = dot3(r, D + 3);
        g1 = dot3(r, D + 6);
        h00 = dot3(D + 3, D + 3) + dot3(r, D + 9);
        h01 = dot3(D + 3, D + 6) + dot3(r, D + 12);
        h11 = dot3(D + 6, D + 6) + dot3(r, D + 15);
        det = h00 * h11 - h01 * h01;
        if (!(det > 0)) {
            /* not convex here: a gradient step on the first fundamental form */
            double e = dot3(D + 3, D + 3), g = dot3(D + 6, D + 6);
            du = e > 0 ? -g0 / e : 0.0;
            dv = g > 0 ? -g1 / g : 0.0;
        } else {
            du = -(h11 * g0 - h01 * g1) / det;
            dv = -(h00 * g1 - h01 * g0) / det;
        }
        if (du > 0.25) du = 0.25;
        if (du < -0.25) du = -0.25;
        if (dv > 0.25) dv = 0.25;
        if (dv < -0.25) dv = -0.25;
        {
            /* (the move made: at the border, where the foot lies beyond it,
             * the clamped step is none) */
            double nu = u + du, nv = v + dv;
            nu = nu < 0 ? 0 : (nu > 1 ? 1 : nu);
            nv = nv < 0 ? 0 : (nv > 1 ? 1 : nv);
            du = nu - u;
            dv = nv - v;
            u = nu;
            v = nv;
        }
        if (fabs(du) < 1e-14 && fabs(dv) < 1e-14) break;
    }
    f(ctx, u, v, D);
    {
        double r[3];
        for (k = 0; k < 3; ++k) r[k] = D[k] - q[k];
        return sqrt(dot3(r, r));
    }
}

/* S + d n of a progenitor given by its evaluator; -1 without a normal. */
static int prog_offset(d2_fn f, void *ctx, double d, double u, double v, double *o)
{
    double D[18], c[3], len;
    int k;
    f(ctx, u, v, D);
    cross3(D + 3, D + 6, c);
    len = sqrt(dot3(c, c));
    if (!(len > 0)) return -1;
    for (k = 0; k < 3; ++k) o[k] = D[k] + d * c[k] / len;
    return 0;
}

/* O = S + d n of a progenitor given by its evaluator, with O_u and O_v
 * (n_u = (W_u - n (n . W_u)) / |W| for W = S_u x S_v); -1 without a normal. */
static int prog_offset_d1(d2_fn f, void *ctx, double d, double u, double v, double *O, double *Ou, double *Ov)
{
    double D[18], W[3], Wu[3], Wv[3], a[3], b[3], lw, n[3], pu, pv;
    int k;
    f(ctx, u, v, D);
    cross3(D + 3, D + 6, W);
    lw = sqrt(dot3(W, W));
    if (!(lw > 0)) return -1;
    for (k = 0; k < 3; ++k) n[k] = W[k] / lw;
    cross3(D + 9, D + 6, a); /* W_u = S_uu x S_v + S_u x S_uv */
    cross3(D + 3, D + 12, b);
    for (k = 0; k < 3; ++k) Wu[k] = a[k] + b[k];
    cross3(D + 12, D + 6, a); /* W_v = S_uv x S_v + S_u x S_vv */
    cross3(D + 3, D + 15, b);
    for (k = 0; k < 3; ++k) Wv[k] = a[k] + b[k];
    pu = dot3(n, Wu);
    pv = dot3(n, Wv);
    for (k = 0; k < 3; ++k) {
        O[k] = D[k] + d * n[k];
        Ou[k] = D[3 + k] + d * (Wu[k] - n[k] * pu) / lw;
        Ov[k] = D[6 + k] + d * (Wv[k] - n[k] * pv) / lw;
    }
    return 0;
}

/* The Gauss-Newton step (du, dv) that lowers |X(u, v) - q| with
 * r = X - q: the normal equations of [X_u X_v]; where they are rank 1 (a
 * ridge of an offset), the minimum-norm step along the gradient.  -1 when
 * there is none (r is orthogonal to both tangents, or they vanish). */
static int gn_step(const double *Xu, const double *Xv, const double *r, double *du, double *dv)
{
    double g0 = dot3(Xu, r), g1 = dot3(Xv, r), A = dot3(Xu, Xu), B = dot3(Xu, Xv), C = dot3(Xv, Xv);
    double det = A * C - B * B;
    if (fabs(det) > 1e-12 * (A + C) * (A + C)) {
        *du = -(C * g0 - B * g1) / det;
        *dv = -(A * g1 - B * g0) / det;
    } else {
        double gg = g0 * g0 + g1 * g1, Hg0 = A * g0 + B * g1, Hg1 = B * g0 + C * g1;
        double den = g0 * Hg0 + g1 * Hg1;
        if (!(den > 0)) return -1;
        *du = -g0 * gg / den;
        *dv = -g1 * gg / den;
    }
    return 0;
}

/* Distance from q to the exact offset sheet O = S + d n near (u, v): the
 * smallest |O - q| seen along a Gauss-Newton descent from (u, v), kept in
 * [0, 1]^2.  Every value is the distance to a point of O, so the result is
 * never below the true distance to the sheet, singular (ridge) points
 * included, where the descent just stops improving. */
static double foot_offset(d2_fn f, void *ctx, double d, const double *q, double u, double v)
{
    double best = HUGE_VAL;
    int it, k;
    for (it = 0; it < 30; ++it) {
        double O[3], Ou[3], Ov[3], r[3], du, dv, e;
        if (prog_offset_d1(f, ctx, d, u, v, O, Ou, Ov) != 0) break;
        for (k = 0; k < 3; ++k) r[k] = O[k] - q[k];
        e = sqrt(dot3(r, r));
        if (it > 0 && !(e < best * (1.0 - 1e-9))) { /* converged (or stalled at a ridge) */
            if (e < best) best = e;
            break;
        }
        if (e < best) best = e;
        if (gn_step(Ou, Ov, r, &du, &dv) != 0) break;
        du = du > 0.25 ? 0.25 : (du < -0.25 ? -0.25 : du);
        dv = dv > 0.25 ? 0.25 : (dv < -0.25 ? -0.25 : dv);
        u += du;
        v += dv;
        u = u < 0 ? 0 : (u > 1 ? 1 : u);
        v = v < 0 ? 0 : (v > 1 ? 1 : v);
        if (fabs(du) < 1e-14 && fabs(dv) < 1e-14) break;
    }
    return best;
}

/* How far the parabola through three equally spaced samples a, b, c rises
 * above b at its vertex, where it is concave with the vertex between a and
 * c: (c - a)^2 / (8 (2b - a - c)); else 0. */
static double peak_rise(double a, double b, double c)
{
    double den = 2.0 * b - a - c, x;
    if (!(den > 0)) return 0.0;
    x = (c - a) / (2.0 * den);
    if (x < -1.0 || x > 1.0) return 0.0;
    return (c - a) * (c - a) / (8.0 * den);
}

/* One sample of the error measure at (u, v): the larger of the distance
 * from A(u, v) to the exact offset sheet and from O(u, v) to A, each the
 * smaller of the parametric |A(u, v) - O(u, v)| and the foot search's, so
 * each is the distance to a point of the other surface. */
static double error_sample(d2_fn pf, void *pctx, double d, patchset *ps, double u, double v)
{
    double D[18], o[3], para = HUGE_VAL, e1, e2;
    int k;
    ps_d2(ps, u, v, D);
    if (prog_offset(pf, pctx, d, u, v, o) == 0) {
        double r[3];
        for (k = 0; k < 3; ++k) r[k] = D[k] - o[k];
        para = sqrt(dot3(r, r));
        e2 = foot3(ps_d2_fn, ps, o, u, v);
        e2 = e2 < para ? e2 : para;
    } else {
        e2 = 0.0; /* no normal: no offset point here to measure from */
    }
    e1 = foot_offset(pf, pctx, d, D, u, v);
    e1 = e1 < para ? e1 : para;
    return e1 > e2 ? e1 : e2;
}

/* g = (1 + d k_max)(1 + d k_min) = 1 + 2 H d + K d^2 of a progenitor given by
 * its evaluator: negative between the ridges of the offset at d, 0 on them;
 * +1 where there is no normal (no ridge is found there). */
static double prog_g(d2_fn f, void *ctx, double d, double u, double v)
{
    double D[18], W[3], lw, E, F, G, L, M, N, det;
    f(ctx, u, v, D);
    cross3(D + 3, D + 6, W);
    lw = sqrt(dot3(W, W));
    E = dot3(D + 3, D + 3);
    F = dot3(D + 3, D + 6);
    G = dot3(D + 6, D + 6);
    det = E * G - F * F;
    if (!(lw > 0) || !(det > 0)) return 1.0;
    L = dot3(D + 9, W) / lw;
    M = dot3(D + 12, W) / lw;
    N = dot3(D + 15, W) / lw;
    return 1.0 - d * (E * N - 2.0 * F * M + G * L) / det + d * d * (L * N - M * M) / det;
}

/* The cell (u0, v0) + [hu, hv] sampled again on a KERF_SURF_ERR_SUB^2
 * grid, its edges included (a peak on the domain's border lies on one),
 * where the error may peak between the samples: a cell a ridge of the
 * offset crosses (g changes sign at its corners: the exact offset has a
 * cuspidal edge there and the error a peak narrower than the spacing), and
 * the KERF_SURF_ERR_TOP cells of the largest corner samples.  Where g
 * changes sign along the cell's lower and left edges the ridge point itself
 * (bisected to 2^-30 of the edge) is sampled too: the cusp's tip.  Returns
 * the largest of these samples.  SUB = 6 and TOP = 32 trade time for the
 * peak: on the paraboloid past d_crit (tests/python/test_surface_error.py)
 * the samples alone reported 0.69 of the oracle's error, these 1.0.  The
 * top cells are at most 1/32 of the grid's (at least 4), and the ridge
 * cells at most KERF_SURF_ERR_RIDGE (nu + nv): a ridge curve crosses about
 * nu + nv cells, and where g changes sign in more than 4 times that, g is
 * at the level of its noise, not a cuspidal edge; the rest are ordinary
 * cells.  Both caps keep a coarse measure cheap (ridges in every cell of
 * a 17 x 17 grid would cost 256 x 47 = 12 032 samples for the grid's 289:
 * the fuzzer's surface target ran at 2 inputs a second under ASan). */
#define KERF_SURF_ERR_SUB 6
#define KERF_SURF_ERR_TOP 32
#define KERF_SURF_ERR_RIDGE 4
/* The measure's last factor: 1 % more than the largest sample, for what the
 * parabolas leave between samples (their cubic and quartic terms).  It
 * trades 1 % of the tolerance for the bound: without it the sphere band's
 * least-squares fit at level 2 was reported 5e-5 (relative) below the dense
 * oracle of tests/python/test_surface_error.py. */
#define KERF_SURF_ERR_SAFETY 1.01
static double refine_cell(d2_fn pf, void *pctx, double d, patchset *ps, double u0, double v0, double hu, double hv,
                         const double *gc)
{
    double worst = 0.0, x;
    int a, b, e;
    for (a = 0; a <= KERF_SURF_ERR_SUB; ++a)
        for (b = 0; b <= KERF_SURF_ERR_SUB; ++b) {
            if ((a == 0 || a == KERF_SURF_ERR_SUB) && (b == 0 || b == KERF_SURF_ERR_SUB)) continue; /* a sample */
            x = error_sample(pf, pctx, d, ps, u0 + hu * a / KERF_SURF_ERR_SUB, v0 + hv * b / KERF_SURF_ERR_SUB);
            if (!(x <= worst)) worst = x;
        }
    for (e = 0; e < 2; ++e) {
        /* e = 0: the edge along u from (u0, v0) (corners gc[0], gc[1]); 1: along v (gc[0], gc[2]) */
        double lo = 0.0, hi = 1.0, glo = gc[0], ghi = gc[1 + e];
        int it;
        if (!((glo < 0) != (ghi < 0))) continue;
        for (it = 0; it < 30; ++it) {
            double mid = 0.5 * (lo + hi);
            double gm = prog_g(pf, pctx, d, u0 + (e == 0 ? mid * hu : 0.0), v0 + (e == 1 ? mid * hv : 0.0));
            if ((gm < 0) == (glo < 0))
                lo = mid;
            else
                hi = mid;
        }
        x = error_sample(pf, pctx, d, ps, u0 + (e == 0 ? lo * hu : 0.0), v0 + (e == 1 ? lo * hv : 0.0));
        if (!(x <= worst)) worst = x;
    }
    return worst;
}

/* Corner g values of cell (i, j) of the (nu + 1) x (nv + 1) sample grid in
 * refine_cell's order (origin, along u, along v, opposite); 1 when a ridge
 * crosses the cell. */
static int cell_g(const double *g, size_t nv, size_t i, size_t j, double *q)
{
    const double *c = g + i * (nv + 1) + j;
    q[0] = c[0];
    q[1] = c[nv + 1];
    q[2] = c[1];
    q[3] = c[nv + 2];
    return (q[0] < 0) != (q[1] < 0) || (q[0] < 0) != (q[2] < 0) || (q[0] < 0) != (q[3] < 0);
}

/* Insert cell index k of value x into the cap (<= KERF_SURF_ERR_TOP)
 * largest, sorted descending in (top, val), n of them so far. */
static void top_insert(size_t *top, double *val, size_t *n, size_t cap, size_t k, double x)
{
    size_t at;
    if (*n < cap)
        at = (*n)++;
    else if (x > val[cap - 1])
        at = cap - 1;
    else
        return;
    for (; at > 0 && val[at - 1] < x; --at) {
        top[at] = top[at - 1];
        val[at] = val[at - 1];
    }
    top[at] = k;
    val[at] = x;
}

/* The error measure of kerf_patch_offset_error for any progenitor on
 * [0, 1]^2: the largest sample, each raised by the rise of the parabolas
 * through it and its neighbours along u and along v (peak_rise), which
 * estimates a peak between the samples; the cells a ridge crosses and the
 * cells of the largest samples sampled again (refine_cell). */
static kerf_status offset_error(d2_fn pf, void *pctx, double d, const kerf_bspline_surface *approx,
                                uint32_t samples, const kerf_allocator *a, double *error)
{
    patchset ps;
    size_t i, j, nu, nv, nn, top[KERF_SURF_ERR_TOP], ntop = 0, cap, ridge_left;
    double worst = 0.0, *e, *g, topv[KERF_SURF_ERR_TOP], q[4], x, hu, hv;
    int rc = ps_init(&ps, approx, a);
    if (rc != 0) {
        ps_free(&ps);
        return rc == -1 ? KERF_ERR_INVALID : KERF_ERR_NOMEM;
    }
    nu = ps.nu * samples;
    nv = ps.nv * samples;
    hu = 1.0 / (double)nu;
    hv = 1.0 / (double)nv;
    nn = (nu + 1) * (nv + 1);
    cap = nu * nv / 32;
    cap = cap < 4 ? 4 : (cap > KERF_SURF_ERR_TOP ? KERF_SURF_ERR_TOP : cap);
    ridge_left = KERF_SURF_ERR_RIDGE * (nu + nv);
    e = (double *)kerf__alloc(a, 2 * nn * sizeof(double));
    if (!e) {
        ps_free(&ps);
        return KERF_ERR_NOMEM;
    }
    g = e + nn;
    for (i = 0; i <= nu; ++i)
        for (j = 0; j <= nv; ++j) {
            e[i * (nv + 1) + j] = error_sample(pf, pctx, d, &ps, (double)i * hu, (double)j * hv);
            g[i * (nv + 1) + j] = prog_g(pf, pctx, d, (double)i * hu, (double)j * hv);
        }
    for (i = 0; i <= nu; ++i)
        for (j = 0; j <= nv; ++j) {
            const double *c = e + i * (nv + 1) + j;
            x = *c;
            if (i > 0 && i < nu) x += peak_rise(c[-(long)(nv + 1)], *c, c[nv + 1]);
            if (j > 0 && j < nv) x += peak_rise(c[-1], *c, c[1]);
            if (!(x <= worst)) worst = x;
            if (i == nu || j == nv) continue;
            if (cell_g(g, nv, i, j, q) && ridge_left > 0) {
                --ridge_left;
                x = refine_cell(pf, pctx, d, &ps, (double)i * hu, (double)j * hv, hu, hv, q);
                if (!(x <= worst)) worst = x;
            } else {
                double m = c[0] > c[1] ? c[0] : c[1], m2 = c[nv + 1] > c[nv + 2] ? c[nv + 1] : c[nv + 2];
                top_insert(top, topv, &ntop, cap, i * (nv + 1) + j, m > m2 ? m : m2);
            }
        }
    for (i = 0; i < ntop; ++i) {
        size_t ci = top[i] / (nv + 1), cj = top[i] % (nv + 1);
        cell_g(g, nv, ci, cj, q);
        x = refine_cell(pf, pctx, d, &ps, (double)ci * hu, (double)cj * hv, hu, hv, q);
        if (!(x <= worst)) worst = x;
    }
    kerf__free(a, e);
    ps_free(&ps);
    *error = KERF_SURF_ERR_SAFETY * worst;
    return KERF_OK;
}

kerf_status kerf_patch_offset_error(const kerf_patch *patch, double d, const kerf_bspline_surface *approx,
                                    uint32_t samples, double *error, kerf_report *report)
{
    kerf_status st;
    KERF_BEGIN(report);
    KERF_TRY(check_patch(patch, 1, report));
    if (patch->dim != 3) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "offset errors need dim 3");
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    KERF_TRY(check_bsurf(approx, 3, report));
    if (approx->dim != 3) return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "the approximation needs dim 3");
    if (samples < 1 || samples > 1000)
        return kerf__fail(report, KERF_ERR_INVALID, 4, -1, "samples %u must be in 1..1000", samples);
    KERF_TRY(kerf__check_ptr(error, 5, "error", report));
    st = offset_error(patch_d2_fn, (void *)patch, d, approx, samples, NULL, error);
    if (st < 0) return kerf__fail(report, st, 3, -1, "measuring the approximation failed");
    return kerf__done(report, KERF_OK);
}

/* ---- the control-net method (seed 002 13.60) --------------------------------------- */

/* The patch refined uniformly into n x n spans as one net (homogeneous,
 * rows along u) with knots; returns 0 or -1 (memory). */
static int uniform_net(const kerf_patch *patch, size_t n, const kerf_allocator *a, net_t *U, net_t *V)
{
    size_t p = patch->degree_u, q = patch->degree_v, hd = patch->dim + (patch->weights ? 1 : 0), i, j, k;
    double h[KERF_PATCH_MAX * KERF_HDIM];
    pack_patch(patch, h);
    memset(U, 0, sizeof *U);
    memset(V, 0, sizeof *V);
    U->count = p + 1;
    U->width = (q + 1) * hd;
    U->nk = 2 * (p + 1);
    U->h = (double *)kerf__alloc(a, U->count * U->width * sizeof(double));
    U->knots = (double *)kerf__alloc(a, U->nk * sizeof(double));
    if (!U->h || !U->knots) return -1;
    memcpy(U->h, h, U->count * U->width * sizeof(double));
    for (i = 0; i < U->nk; ++i) U->knots[i] = i <= p ? 0.0 : 1.0;
    for (k = 1; k < n; ++k)
        for (i = 0; i < p; ++i)
            if (insert_once(a, U, p, (double)k / (double)n) != 0) return -1;
    V->count = q + 1;
    V->width = U->count * hd;
    V->nk = 2 * (q + 1);
    V->h = (double *)kerf__alloc(a, V->count * V->width * sizeof(double));
    V->knots = (double *)kerf__alloc(a, V->nk * sizeof(double));
    if (!V->h || !V->knots) return -1;
    for (i = 0; i < U->count; ++i)
        for (j = 0; j <= q; ++j) memcpy(V->h + (j * U->count + i) * hd, U->h + (i * (q + 1) + j) * hd, hd * sizeof(double));
    for (i = 0; i < V->nk; ++i) V->knots[i] = i <= q ? 0.0 : 1.0;
    for (k = 1; k < n; ++k)
        for (i = 0; i < q; ++i)
            if (insert_once(a, V, q, (double)k / (double)n) != 0) return -1;
    return 0;
}

/* Offset the net V (lines along v of U->count points) by averaged normals
 * into the owned surface s (rows along u). */
static void net_offset(const net_t *V, size_t cu, size_t hd, int rational, double d, kerf_surface *s)
{
    size_t cv = V->count, i, j;
#define NP(ii, jj, out)                                                                     \
    do {                                                                                    \
        const double *hh = V->h + ((jj) * cu + (ii)) * hd;                                  \
        double ww = rational ? hh[3] : 1.0;                                                 \
        (out)[0] = hh[0] / ww;                                                              \
        (out)[1] = hh[1] / ww;                                                              \
        (out)[2] = hh[2] / ww;                                                              \
    } while (0)
    for (i = 0; i < cu; ++i)
        for (j = 0; j < cv; ++j) {
            double P[3], N[3] = { 0, 0, 0 }, len;
            int si, sj, k;
            NP(i, j, P);
            for (si = -1; si <= 1; si += 2)
                for (sj = -1; sj <= 1; sj += 2) {
                    double A[3], B[3], C[3], a[3], b[3], c[3], n1[3], n2[3], l1, l2;
                    long ii = (long)i + si, jj = (long)j + sj;
                    if (ii < 0 || jj < 0 || ii >= (long)cu || jj >= (long)cv) continue;
                    NP((size_t)ii, j, A);
                    NP((size_t)ii, (size_t)jj, C);
                    NP(i, (size_t)jj, B);
                    for (k = 0; k < 3; ++k) {
                        a[k] = A[k] - P[k];
                        b[k] = B[k] - P[k];
                        c[k] = C[k] - P[k];
                    }
                    cross3(a, c, n1);
                    cross3(c, b, n2);
                    l1 = sqrt(dot3(n1, n1));
                    l2 = sqrt(dot3(n2, n2));
                    for (k = 0; k < 3; ++k) {
                        if (l1 > 0) N[k] += si * sj * n1[k] / l1;
                        if (l2 > 0) N[k] += si * sj * n2[k] / l2;
                    }
                }
            len = sqrt(dot3(N, N));
            for (k = 0; k < 3; ++k) s->pts[(i * cv + j) * 3 + k] = P[k] + (len > 0 ? d * N[k] / len : 0.0);
            if (rational) s->w[i * cv + j] = V->h[(j * cu + i) * hd + 3];
        }
#undef NP
}

/* Greville abscissa of control point i of degree p on knots k. */
static double greville(const double *k, size_t p, size_t i)
{
    double g = 0.0;
    size_t r;
    for (r = 1; r <= p; ++r) g += k[i + r];
    return g / (double)p;
}

/* The net's border vertices moved along the patch's exact normal at their
 * Greville parameters instead of 13.60's average: at the border the average
 * takes the net triangles of one side only, and its normal is off by O(h)
 * (at a corner the diagonal tilts it), so the offset border converged only
 * linearly: 0.047, 0.027, 0.015, 0.0077 at levels 1-4 on the rational bump
 * of kerf_bench_surface, its corners the worst.  With the exact normal the
 * border converges as the interior does.  s holds the offset net (rows
 * along u, knots set); V is the net it came from. */
static void net_border_normals(const kerf_patch *patch, const net_t *V, size_t cu, size_t hd, double d,
                               kerf_surface *s)
{
    size_t cv = V->count, i, j, k;
    for (i = 0; i < cu; ++i)
        for (j = 0; j < cv; ++j) {
            const double *h = V->h + (j * cu + i) * hd;
            double w = s->w ? h[3] : 1.0;
            kerf_surface_frame f;
            if (i != 0 && i != cu - 1 && j != 0 && j != cv - 1) {
                j = cv - 2; /* skip the interior of this row */
                continue;
            }
            if (frame_at(patch, greville(s->ku, s->p, i), greville(s->kv, s->q, j), &f, NULL, NULL) != 0) continue;
            for (k = 0; k < 3; ++k) s->pts[(i * cv + j) * 3 + k] = h[k] / w + d * f.normal[k];
        }
}

/* ---- the least-squares method ------------------------------------------------------ */

/* Basis N_{span-p..span}(t) of degree p on knots U (count + p + 1 values);
 * returns span (the NURBS book's BasisFuns). */
static size_t bs_basis(const double *U, size_t count, size_t p, double t, double *N)
{
    size_t span = p, j, r;
    double left[KERF_MAX_DEGREE + 1], right[KERF_MAX_DEGREE + 1];
    while (span + 1 < count && U[span + 1] <= t) ++span;
    N[0] = 1.0;
    for (j = 1; j <= p; ++j) {
        double saved = 0.0;
        left[j] = t - U[span + 1 - j];
        right[j] = U[span + j] - t;
        for (r = 0; r < j; ++r) {
            double tmp = N[r] / (right[r + 1] + left[j - r]);
            N[r] = saved + right[r + 1] * tmp;
            saved = left[j - r] * tmp;
        }
        N[j] = saved;
    }
    return span;
}

/* The least-squares bicubic with m x m control points: s must have room. */
static kerf_status lsq_fit(d2_fn pf, void *pctx, double d, size_t m, const kerf_allocator *a, kerf_surface *s)
{
    size_t spans = m - 3, M = 4 * spans + 8, i, j, k, c;
    double *A = NULL, *D = NULL, *X1 = NULL, *T = NULL, *Z = NULL, N[4];
    kerf_status st = KERF_OK;
    for (i = 0; i < m + 4; ++i) {
        double t = i < 4 ? 0.0 : (i >= m ? 1.0 : (double)(i - 3) / (double)spans);
        s->ku[i] = s->kv[i] = t;
    }
    A = (double *)kerf__alloc(a, M * m * sizeof(double));
    D = (double *)kerf__alloc(a, M * M * 3 * sizeof(double));
    X1 = (double *)kerf__alloc(a, m * M * 3 * sizeof(double));
    T = (double *)kerf__alloc(a, M * m * 3 * sizeof(double));
    Z = (double *)kerf__alloc(a, m * m * 3 * sizeof(double));
    if (!A || !D || !X1 || !T || !Z) {
        st = KERF_ERR_NOMEM;
        goto done;
    }
    memset(A, 0, M * m * sizeof(double));
    for (i = 0; i < M; ++i) {
        double t = (double)i / (double)(M - 1);
        size_t sp = bs_basis(s->ku, m, 3, t, N);
        for (k = 0; k < 4; ++k) A[i * m + sp - 3 + k] = N[k];
    }
    /* exact offset points on the M x M grid: D[a][b*3 + k] */
    for (i = 0; i < M; ++i)
        for (j = 0; j < M; ++j) {
            if (prog_offset(pf, pctx, d, (double)i / (double)(M - 1), (double)j / (double)(M - 1), D + i * M * 3 + j * 3) != 0) {
                st = KERF_ERR_DEGENERATE;
                goto done;
            }
        }
    /* u: A X1 = D (X1: m x 3M); then v: A Z = T with T[b][i*3 + k] = X1[i][b*3 + k] */
    st = kerf_lsq_solve(M, m, A, M * 3, D, 0, NULL, NULL, a, X1, NULL);
    if (st < 0) goto done;
    for (j = 0; j < M; ++j)
        for (i = 0; i < m; ++i)
            for (c = 0; c < 3; ++c) T[j * m * 3 + i * 3 + c] = X1[i * M * 3 + j * 3 + c];
    st = kerf_lsq_solve(M, m, A, m * 3, T, 0, NULL, NULL, a, Z, NULL);
    if (st < 0) goto done;
    for (i = 0; i < m; ++i)
        for (j = 0; j < m; ++j)
            for (c = 0; c < 3; ++c) s->pts[(i * m + j) * 3 + c] = Z[j * m * 3 + i * 3 + c];
    st = KERF_OK;
done:
    kerf__free(a, A);
    kerf__free(a, D);
    kerf__free(a, X1);
    kerf__free(a, T);
    kerf__free(a, Z);
    return st;
}

kerf_status kerf_patch_offset_approx(const kerf_patch *patch, double d, double tol,
                                     const kerf_surface_approx_options *options, const kerf_allocator *alloc,
                                     kerf_surface **out, kerf_report *report)
{
    kerf_surface_approx_options o = KERF_SURFACE_APPROX_OPTIONS_INIT;
    kerf_surface *best = NULL;
    double err = HUGE_VAL;
    unsigned level;
    long long tries = 0;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(out, 6, "out", report));
    *out = NULL;
    KERF_TRY(check_patch(patch, 1, report));
    if (patch->dim != 3) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "offset surfaces need dim 3");
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    if (!(tol > 0) || !kerf__finite(tol))
        return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "tolerance %g must be positive and finite", tol);
    KERF_TRY(kerf__check_length(tol, 3, "tol", report));
    if (options) {
        if (options->version != KERF_SURFACE_APPROX_OPTIONS_VERSION)
            return kerf__fail(report, KERF_ERR_VERSION, 4, -1, "approximation options version %u is unknown",
                              options->version);
        if ((options->method != KERF_SURFACE_APPROX_NET && options->method != KERF_SURFACE_APPROX_LSQ) ||
            options->max_level > 10 || options->samples < 1 || options->samples > 100)
            return kerf__fail(report, KERF_ERR_INVALID, 4, -1,
                              "approximation options need a known method, max_level <= 10, samples in 1..100");
        o = *options;
    }
    for (level = 0; level <= o.max_level; ++level) {
        kerf_surface *s = NULL;
        kerf_bspline_surface view;
        kerf_status st;
        double e;
        ++tries;
        if (o.method == KERF_SURFACE_APPROX_NET) {
            size_t n = (size_t)1 << level, hd = 3 + (patch->weights ? 1 : 0);
            net_t U, V;
            if (uniform_net(patch, n, alloc, &U, &V) != 0) {
                kerf__free(alloc, U.h);
                kerf__free(alloc, U.knots);
                kerf__free(alloc, V.h);
                kerf__free(alloc, V.knots);
                kerf_surface_free(best);
                return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
            }
            s = surface_new(alloc, patch->degree_u, patch->degree_v, U.count, V.count, patch->weights != NULL);
            if (s) {
                net_offset(&V, U.count, hd, patch->weights != NULL, d, s);
                memcpy(s->ku, U.knots, U.nk * sizeof(double));
                memcpy(s->kv, V.knots, V.nk * sizeof(double));
                net_border_normals(patch, &V, U.count, hd, d, s);
            }
            kerf__free(alloc, U.h);
            kerf__free(alloc, U.knots);
            kerf__free(alloc, V.h);
            kerf__free(alloc, V.knots);
            if (!s) {
                kerf_surface_free(best);
                return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
            }
        } else {
            size_t m = ((size_t)1 << level) + 3;
            s = surface_new(alloc, 3, 3, m, m, 0);
            if (!s) {
                kerf_surface_free(best);
                return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
            }
            st = lsq_fit(patch_d2_fn, (void *)patch, d, m, alloc, s);
            if (st < 0) {
                kerf_surface_free(s);
                kerf_surface_free(best);
                return kerf__fail(report, st, 1, -1, "the least-squares fit failed: %s", kerf_status_str(st));
            }
        }
        kerf_surface_view(s, &view, NULL);
        st = offset_error(patch_d2_fn, (void *)patch, d, &view, o.samples, alloc, &e);
        if (st < 0) {
            kerf_surface_free(s);
            kerf_surface_free(best);
            return kerf__fail(report, st, 1, -1, "measuring the approximation failed");
        }
        kerf_surface_free(best);
        best = s;
        err = e;
        if (e <= tol) break;
    }
    *out = best;
    if (report) {
        report->residual = err;
        report->iterations = tries;
    }
    if (!(err <= tol))
        return kerf__fail(report, KERF_WARN_TOLERANCE, 3, -1, "max_level %u reached: error %g > tol %g", o.max_level,
                          err, tol);
    return kerf__done(report, KERF_OK);
}

/* A B-spline surface seen on [0, 1]^2 (its domain mapped), for the generic
 * least-squares fit and error measure. */
typedef struct {
    patchset ps;
    double u0, u1, v0, v1;
} normsurf;

static void normsurf_d2(void *ctx, double a, double b, double *D)
{
    normsurf *n = (normsurf *)ctx;
    double hu = n->u1 - n->u0, hv = n->v1 - n->v0;
    int k;
    ps_d2(&n->ps, n->u0 + a * hu, n->v0 + b * hv, D);
    for (k = 0; k < 3; ++k) {
        D[3 + k] *= hu;
        D[6 + k] *= hv;
        D[9 + k] *= hu * hu;
        D[12 + k] *= hu * hv;
        D[15 + k] *= hv * hv;
    }
}

kerf_status kerf_bspline_surface_offset_approx(const kerf_bspline_surface *surface, double d, double tol,
                                               const kerf_surface_approx_options *options,
                                               const kerf_allocator *alloc, kerf_surface **out, kerf_report *report)
{
    kerf_surface_approx_options o = KERF_SURFACE_APPROX_OPTIONS_INIT;
    kerf_surface *best = NULL;
    normsurf ns;
    double err = HUGE_VAL;
    unsigned level;
    long long tries = 0;
    size_t i;
    int rc;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(out, 6, "out", report));
    *out = NULL;
    KERF_TRY(check_bsurf(surface, 1, report));
    if (surface->dim != 3) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "offset surfaces need dim 3");
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    if (!(tol > 0) || !kerf__finite(tol))
        return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "tolerance %g must be positive and finite", tol);
    KERF_TRY(kerf__check_length(tol, 3, "tol", report));
    if (options) {
        if (options->version != KERF_SURFACE_APPROX_OPTIONS_VERSION)
            return kerf__fail(report, KERF_ERR_VERSION, 4, -1, "approximation options version %u is unknown",
                              options->version);
        if (options->method != KERF_SURFACE_APPROX_LSQ || options->max_level > 10 || options->samples < 1 ||
            options->samples > 100)
            return kerf__fail(report, KERF_ERR_INVALID, 4, -1,
                              "surface approximation takes the least-squares method (the control-net method takes "
                              "one patch), max_level <= 10, samples in 1..100");
        o = *options;
    }
    rc = ps_init(&ns.ps, surface, alloc);
    if (rc != 0) {
        ps_free(&ns.ps);
        return kerf__fail(report, rc == -1 ? KERF_ERR_INVALID : KERF_ERR_NOMEM, 1, -1, "converting the surface failed");
    }
    ns.u0 = surface->knots_u[surface->degree_u];
    ns.u1 = surface->knots_u[surface->count_u];
    ns.v0 = surface->knots_v[surface->degree_v];
    ns.v1 = surface->knots_v[surface->count_v];
    for (level = 0; level <= o.max_level; ++level) {
        size_t m = ((size_t)1 << level) + 3;
        kerf_surface *s = surface_new(alloc, 3, 3, m, m, 0);
        kerf_bspline_surface view;
        kerf_status st;
        double e;
        ++tries;
        if (!s) {
            st = KERF_ERR_NOMEM;
        } else {
            st = lsq_fit(normsurf_d2, &ns, d, m, alloc, s);
            if (st >= 0) {
                kerf_surface_view(s, &view, NULL);
                st = offset_error(normsurf_d2, &ns, d, &view, o.samples, alloc, &e);
            }
        }
        if (st < 0) {
            kerf_surface_free(s);
            kerf_surface_free(best);
            ps_free(&ns.ps);
            return kerf__fail(report, st, 1, -1, "approximating the offset failed: %s", kerf_status_str(st));
        }
        kerf_surface_free(best);
        best = s;
        err = e;
        if (e <= tol) break;
    }
    ps_free(&ns.ps);
    /* the fit lives on [0, 1]^2: its knots onto the surface's domain */
    for (i = 0; i < best->cu + best->p + 1; ++i) best->ku[i] = ns.u0 + best->ku[i] * (ns.u1 - ns.u0);
    for (i = 0; i < best->cv + best->q + 1; ++i) best->kv[i] = ns.v0 + best->kv[i] * (ns.v1 - ns.v0);
    *out = best;
    if (report) {
        report->residual = err;
        report->iterations = tries;
    }
    if (!(err <= tol))
        return kerf__fail(report, KERF_WARN_TOLERANCE, 3, -1, "max_level %u reached: error %g > tol %g", o.max_level,
                          err, tol);
    return kerf__done(report, KERF_OK);
}

/* ---- tessellation ------------------------------------------------------------------ */

#define KERF_MESH_MAX_GRID 1024u
/* The adaptive mesh starts from this grid and splits triangles from there. */
#define KERF_MESH_START_GRID 4u
/* An edge's end nearer than this many tol (in space) to where the cut
 * crosses the edge is taken as on the cut (mb_mark_on): it trades moving
 * the cut by up to 0.1 tol for no sliver at it (crossings a rounding away
 * from a vertex gave triangles of zero area: 588 below 1e-12 tol^2 in the
 * test "the cut makes no sliver" without it, none with it). */
#define KERF_MESH_CUT_SNAP 0.1
/* Past a critical distance a vertex whose offset point is nearer than
 * |d| - KERF_MESH_DIST_MARGIN tol to the patch is inside the swallowtail:
 * the margin keeps the kept sheet's own points (at |d| to rounding) out,
 * and every vertex kept is within that margin of |d|. */
#define KERF_MESH_DIST_MARGIN 0.5
/* Seed points per direction for the distance to the patch (Newton from the
 * nearest), and the bisection steps that place a crossing on an edge (to
 * 2^-24 of it). */
#define KERF_MESH_DIST_GRID 17
#define KERF_MESH_DIST_BISECT 24
/* A patch is skipped by the distance when its nearest seed lies farther
 * than the bound plus this many times its longest seed-cell diagonal (at
 * least the distance from any point of a cell to its nearest corner, for a
 * cell bulging no more than half a diagonal).  It trades searches for
 * safety: at 0 the torus at 3.5 (tol 3e-3) keeps a vertex 0.71 tol below
 * |d| (inside the 0.5 tol margin: misjudged), at 0.25 and up none; 1 costs
 * 4.4 s there against 4.2 s at 0.75 and 5.1 s at 2. */
#define KERF_MESH_DIST_REACH 1.0

/* A closed chain of cut edges no larger than this many tol is the cut about
 * a point-type self-intersection, and is filled (mesh_zip.h): the cut
 * vertices lie within tol/2 of |d|, a ring of 0.75 tol about the point for
 * the torus through its axis (R 3, r 1, d 3.5); a larger closed chain is
 * one side of a closed crease, joined to the other. */
#define KERF_MESH_ZIP_POINT 4.0

struct kerf_mesh {
    const kerf_allocator *alloc;
    size_t nv, nt;
    double *xyz, *nrm, *kmax, *kmin, *uv;
    uint32_t *tri;
    unsigned char *cut; /* per vertex: 1 on a cut (the zipper's input), else 0 */
};

void kerf_mesh_free(kerf_mesh *m)
{
    if (!m) return;
    kerf__free(m->alloc, m->xyz);
    kerf__free(m->alloc, m->nrm);
    kerf__free(m->alloc, m->kmax);
    kerf__free(m->alloc, m->kmin);
    kerf__free(m->alloc, m->uv);
    kerf__free(m->alloc, m->tri);
    kerf__free(m->alloc, m->cut);
    kerf__free(m->alloc, m);
}

kerf_status kerf_mesh_get(const kerf_mesh *mesh, kerf_mesh_data *data, kerf_report *report)
{
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(mesh, 1, "mesh", report));
    KERF_TRY(kerf__check_ptr(data, 2, "data", report));
    data->vertex_count = mesh->nv;
    data->triangle_count = mesh->nt;
    data->vertices = mesh->xyz;
    data->normals = mesh->nrm;
    data->k_max = mesh->kmax;
    data->k_min = mesh->kmin;
    data->uv = mesh->uv;
    data->triangles = mesh->tri;
    return kerf__done(report, KERF_OK);
}

/* The exact offset point at (u, v) (S + d n); -1 where there is no normal. */
static int offset_pt(const kerf_patch *p, double d, double u, double v, double *o)
{
    kerf_surface_frame f;
    int k;
    if (frame_at(p, u, v, &f, NULL, NULL) != 0) return -1;
    for (k = 0; k < 3; ++k) o[k] = f.point[k] + d * f.normal[k];
    return 0;
}

/* Distance from q to the segment a-b. */
static double seg_dist(const double *q, const double *a, const double *b)
{
    double ab[3], aq[3], t, L2, x[3];
    int k;
    for (k = 0; k < 3; ++k) {
        ab[k] = b[k] - a[k];
        aq[k] = q[k] - a[k];
    }
    L2 = dot3(ab, ab);
    t = L2 > 0 ? dot3(aq, ab) / L2 : 0.0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    for (k = 0; k < 3; ++k) x[k] = a[k] + t * ab[k] - q[k];
    return sqrt(dot3(x, x));
}

/* What the side of the cut is measured against: the patches of the
 * progenitor (one, or every patch of a B-spline surface: a swallowtail
 * made by another patch is cut too), with KERF_MESH_DIST_GRID^2 seed points
 * each (Newton's starts) and each one's box (its control points' bounds,
 * which hold it: a patch whose box is farther than the bound asked about
 * is skipped). */
typedef struct {
    size_t np;
    const kerf_patch *patch;
    double *seeds; /* np KERF_MESH_DIST_GRID^2 points, 3 each */
    double *box;   /* np boxes: lo[3], hi[3] */
    double *reach; /* np: KERF_MESH_DIST_REACH times the longest diagonal of a seed cell (a patch
                    * whose nearest seed is farther than the bound plus this is skipped) */
} mdist;

/* The mesh under construction: vertices (u, v) deduplicated by a hash of
 * their exact bits (midpoints are computed symmetrically, so neighbours
 * share them), triangles. */
typedef struct {
    const kerf_allocator *a;
    const kerf_patch *patch; /* vertices are exact offset points of this patch at distance d */
    double d;
    double *uv, *xyz;
    size_t nv, capv;
    uint32_t *tri;
    size_t nt, capt;
    long *hash;
    size_t hcap;
    int degenerate; /* a vertex without a normal was asked for */
    signed char *inside; /* per vertex: in a region the cut removes (1), not (0), not known yet (-1) */
    size_t ninside;
    double snap; /* an edge's end nearer than this (in space) to its crossing is on the cut (mb_mark_on) */
    int trimming;    /* the cut is made (options.trim, and something to cut) */
    double dlim;     /* |d| - KERF_MESH_DIST_MARGIN tol: a vertex nearer the patch is inside */
    const mdist *dist; /* what "nearer" is measured to */
    long skip;         /* the patch of dist not to measure (this one, when its own offset cannot come nearer), or -1 */
    long *src;       /* NULL, or per vertex where it came from (copied with the vertex) */
} mbuild;

static size_t mb_key(double u, double v)
{
    uint64_t x, y;
    memcpy(&x, &u, 8);
    memcpy(&y, &v, 8);
    x ^= y * 0x9E3779B97F4A7C15ULL;
    x ^= x >> 29;
    x *= 0xBF58476D1CE4E5B9ULL;
    x ^= x >> 32;
    return (size_t)x;
}

static int mb_rehash(mbuild *m, size_t cap)
{
    long *h = (long *)kerf__alloc(m->a, cap * sizeof(long));
    size_t i;
    if (!h) return -1;
    for (i = 0; i < cap; ++i) h[i] = -1;
    for (i = 0; i < m->nv; ++i) {
        size_t k = mb_key(m->uv[2 * i], m->uv[2 * i + 1]) & (cap - 1);
        while (h[k] >= 0) k = (k + 1) & (cap - 1);
        h[k] = (long)i;
    }
    kerf__free(m->a, m->hash);
    m->hash = h;
    m->hcap = cap;
    return 0;
}

/* Index of vertex (u, v) if it exists, else -1. */
static long mb_find(const mbuild *m, double u, double v)
{
    size_t k;
    if (!m->hcap) return -1;
    k = mb_key(u, v) & (m->hcap - 1);
    while (m->hash[k] >= 0) {
        long i = m->hash[k];
        if (m->uv[2 * i] == u && m->uv[2 * i + 1] == v) return i;
        k = (k + 1) & (m->hcap - 1);
    }
    return -1;
}

/* Room for one more vertex; -1 out of memory. */
static int mb_room(mbuild *m)
{
    size_t nc;
    double *n, *x;
    if (m->nv < m->capv) return 0;
    nc = m->capv ? 2 * m->capv : 1024;
    n = (double *)kerf__enlarge(m->a, m->uv, m->nv, nc, 2 * sizeof(double));
    if (!n) return -1;
    m->uv = n;
    x = (double *)kerf__enlarge(m->a, m->xyz, m->nv, nc, 3 * sizeof(double));
    if (!x) return -1;
    m->xyz = x;
    if (m->src) {
        long *s = (long *)kerf__enlarge(m->a, m->src, m->nv, nc, sizeof(long));
        if (!s) return -1;
        m->src = s;
    }
    m->capv = nc;
    return 0;
}

/* Index of vertex (u, v), added when new (with its exact offset point);
 * -1 out of memory (or no normal there: m->degenerate). */
static long mb_vertex(mbuild *m, double u, double v)
{
    size_t k;
    if (2 * (m->nv + 1) > m->hcap && mb_rehash(m, m->hcap ? 2 * m->hcap : 1024) != 0) return -1;
    k = mb_key(u, v) & (m->hcap - 1);
    while (m->hash[k] >= 0) {
        long i = m->hash[k];
        if (m->uv[2 * i] == u && m->uv[2 * i + 1] == v) return i;
        k = (k + 1) & (m->hcap - 1);
    }
    if (mb_room(m) != 0) return -1;
    if (offset_pt(m->patch, m->d, u, v, m->xyz + 3 * m->nv) != 0) {
        m->degenerate = 1;
        return -1;
    }
    m->uv[2 * m->nv] = u;
    m->uv[2 * m->nv + 1] = v;
    m->hash[k] = (long)m->nv;
    return (long)m->nv++;
}

static int mb_tri(mbuild *m, long a, long b, long c)
{
    if (m->nt == m->capt) {
        size_t nc = m->capt ? 2 * m->capt : 2048;
        uint32_t *n = (uint32_t *)kerf__enlarge(m->a, m->tri, m->nt, nc, 3 * sizeof(uint32_t));
        if (!n) return -1;
        m->tri = n;
        m->capt = nc;
    }
    m->tri[3 * m->nt] = (uint32_t)a;
    m->tri[3 * m->nt + 1] = (uint32_t)b;
    m->tri[3 * m->nt + 2] = (uint32_t)c;
    ++m->nt;
    return 0;
}

/* Points cut_polys makes room for before it knows how many there are
 * (a search that finds more runs again with room for all). */
#define KERF_SX_FIRST_CAP 8192

/* Cut polygons in the parameter plane: the two pre-images of every
 * self-intersection curve joined into one loop. */
typedef struct {
    double *xy; /* 2 per point */
    size_t *start, n, np;
    unsigned char *first; /* per loop: 1 where a curve's loops begin (a closed curve has two: an annulus) */
    kerf_status warn; /* the search's warning (it stopped early), else KERF_OK */
} polys;

/* Whether (u, v) lies in a region the cut removes: inside the region of
 * some curve (the union: swallowtails of different curves overlap), each
 * curve's region by the parity of its loops (a closed curve's two loops
 * bound an annulus). */
static int inside_polys(const polys *P, double u, double v)
{
    size_t k, i;
    int in = 0;
    for (k = 0; k < P->n; ++k) {
        size_t a = P->start[k], b = P->start[k + 1];
        if (P->first[k]) {
            if (in) return 1;
            in = 0;
        }
        for (i = a; i < b; ++i) {
            const double *p = P->xy + 2 * i, *q = P->xy + 2 * (i + 1 < b ? i + 1 : a);
            if ((p[1] > v) != (q[1] > v) && u < p[0] + (v - p[1]) * (q[0] - p[0]) / (q[1] - p[1])) in = !in;
        }
    }
    return in;
}

static int seg_cross(const double *a, const double *b, const double *c, const double *e)
{
    double d1 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    double d2 = (b[0] - a[0]) * (e[1] - a[1]) - (b[1] - a[1]) * (e[0] - a[0]);
    double d3 = (e[0] - c[0]) * (a[1] - c[1]) - (e[1] - c[1]) * (a[0] - c[0]);
    double d4 = (e[0] - c[0]) * (b[1] - c[1]) - (e[1] - c[1]) * (b[0] - c[0]);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

/* Whether a polygon edge crosses an edge of triangle t (3 points). */
static int polys_cross_tri(const polys *P, const double *t)
{
    double lo0 = fmin(t[0], fmin(t[2], t[4])), hi0 = fmax(t[0], fmax(t[2], t[4]));
    double lo1 = fmin(t[1], fmin(t[3], t[5])), hi1 = fmax(t[1], fmax(t[3], t[5]));
    size_t k, i;
    for (k = 0; k < P->n; ++k) {
        size_t a = P->start[k], b = P->start[k + 1];
        for (i = a; i < b; ++i) {
            const double *p = P->xy + 2 * i, *q = P->xy + 2 * (i + 1 < b ? i + 1 : a);
            int e;
            if (fmax(p[0], q[0]) < lo0 || fmin(p[0], q[0]) > hi0 || fmax(p[1], q[1]) < lo1 || fmin(p[1], q[1]) > hi1)
                continue;
            for (e = 0; e < 3; ++e)
                if (seg_cross(p, q, t + 2 * e, t + 2 * ((e + 1) % 3))) return 1;
        }
    }
    return 0;
}

/* The crossings of segment p-q with the polygons' edges: how many, and at
 * *t the parameter along p-q of the one nearest to p. */
static size_t seg_crossings(const polys *P, const double *p, const double *q, double *t)
{
    double lo0 = fmin(p[0], q[0]), hi0 = fmax(p[0], q[0]), lo1 = fmin(p[1], q[1]), hi1 = fmax(p[1], q[1]);
    double best = HUGE_VAL;
    size_t k, i, cnt = 0;
    for (k = 0; k < P->n; ++k) {
        size_t s0 = P->start[k], s1 = P->start[k + 1];
        for (i = s0; i < s1; ++i) {
            const double *c = P->xy + 2 * i, *e = P->xy + 2 * (i + 1 < s1 ? i + 1 : s0);
            double r[2], w[2], den, tt;
            if (fmax(c[0], e[0]) < lo0 || fmin(c[0], e[0]) > hi0 || fmax(c[1], e[1]) < lo1 || fmin(c[1], e[1]) > hi1)
                continue;
            if (!seg_cross(p, q, c, e)) continue;
            ++cnt;
            /* p + tt (q - p) on the line c-e */
            r[0] = q[0] - p[0];
            r[1] = q[1] - p[1];
            w[0] = e[0] - c[0];
            w[1] = e[1] - c[1];
            den = r[0] * w[1] - r[1] * w[0];
            if (den == 0.0) continue;
            tt = ((c[0] - p[0]) * w[1] - (c[1] - p[1]) * w[0]) / den;
            tt = tt < 0 ? 0 : (tt > 1 ? 1 : tt);
            if (tt < best) best = tt;
        }
    }
    if (cnt) *t = best;
    return cnt;
}

/* The distance from q to patch k of D: the nearest of its seed points,
 * then Newton (foot3) from there, unless the nearest seed lies farther than
 * bound + reach (then bound). */
static double mdist_patch(const mdist *D, size_t k, const double *q, double bound)
{
    size_t i, j, n = KERF_MESH_DIST_GRID, bi = 0;
    const double *sd = D->seeds + 3 * n * n * k;
    double best = HUGE_VAL, f;
    for (i = 0; i < n * n; ++i) {
        const double *x = sd + 3 * i;
        double dd = (x[0] - q[0]) * (x[0] - q[0]) + (x[1] - q[1]) * (x[1] - q[1]) + (x[2] - q[2]) * (x[2] - q[2]);
        if (dd < best) {
            best = dd;
            bi = i;
        }
    }
    best = sqrt(best);
    if (best - D->reach[k] >= bound) return bound;
    j = bi % n;
    i = bi / n;
    f = foot3(patch_d2_fn, (void *)(D->patch + k), q, (double)i / (double)(n - 1), (double)j / (double)(n - 1));
    return fmin(best, f);
}

/* The distance from q to the progenitor, at most `own` (the distance to
 * q's own foot point, |d| for an offset point): patches whose box lies at
 * least as far as the nearest found so far are skipped, and patch `skip`
 * (-1 none), and once it is below `stop` that is the answer (the caller
 * asks only whether it is). */
static double mdist_to(const mdist *D, const double *q, double own, double stop, long skip)
{
    size_t k, c;
    double best = own;
    for (k = 0; k < D->np && !(best < stop); ++k) {
        if ((long)k == skip) continue;
        const double *b = D->box + 6 * k;
        double g = 0.0;
        for (c = 0; c < 3; ++c) {
            double e = q[c] < b[c] ? b[c] - q[c] : (q[c] > b[3 + c] ? q[c] - b[3 + c] : 0.0);
            g += e * e;
        }
        if (sqrt(g) >= best) continue;
        best = fmin(best, mdist_patch(D, k, q, best));
    }
    return best;
}

/* Whether q lies nearer than m->dlim to the progenitor. */
static int mb_nearer(const mbuild *m, const double *q)
{
    return mdist_to(m->dist, q, fabs(m->d), m->dlim, m->skip) < m->dlim;
}

static void mdist_free(const kerf_allocator *a, mdist *D)
{
    kerf__free(a, D->seeds);
    kerf__free(a, D->box);
    kerf__free(a, D->reach);
    memset(D, 0, sizeof *D);
}

/* D over the np patches at P (which outlive it); 0 or KERF_ERR_NOMEM. */
static kerf_status mdist_init(const kerf_allocator *a, mdist *D, const kerf_patch *P, size_t np)
{
    size_t k, i, j, c, n = KERF_MESH_DIST_GRID;
    memset(D, 0, sizeof *D);
    D->np = np;
    D->patch = P;
    D->seeds = (double *)kerf__alloc(a, np * n * n * 3 * sizeof(double));
    D->box = (double *)kerf__alloc(a, np * 6 * sizeof(double));
    D->reach = (double *)kerf__alloc(a, np * sizeof(double));
    if (!D->seeds || !D->box || !D->reach) {
        mdist_free(a, D);
        return KERF_ERR_NOMEM;
    }
    for (k = 0; k < np; ++k) {
        const kerf_patch *p = P + k;
        size_t cnt = (p->degree_u + 1) * (p->degree_v + 1);
        double *b = D->box + 6 * k;
        for (i = 0; i < n; ++i)
            for (j = 0; j < n; ++j)
                kerf_patch_eval(p, (double)i / (double)(n - 1), (double)j / (double)(n - 1),
                                D->seeds + 3 * (n * n * k + i * n + j), NULL);
        for (c = 0; c < 3; ++c) {
            b[c] = HUGE_VAL;
            b[3 + c] = -HUGE_VAL;
        }
        for (i = 0; i < cnt; ++i)
            for (c = 0; c < 3; ++c) {
                double x = p->points[p->dim * i + c];
                b[c] = fmin(b[c], x);
                b[3 + c] = fmax(b[3 + c], x);
            }
        D->reach[k] = 0.0;
        for (i = 0; i + 1 < n; ++i)
            for (j = 0; j + 1 < n; ++j) {
                const double *s0 = D->seeds + 3 * (n * n * k + i * n + j), *s1 = s0 + 3 * (n + 1);
                const double *s2 = s0 + 3, *s3 = s0 + 3 * n;
                double e = 0.0, f = 0.0;
                for (c = 0; c < 3; ++c) {
                    e += (s1[c] - s0[c]) * (s1[c] - s0[c]);
                    f += (s3[c] - s2[c]) * (s3[c] - s2[c]);
                }
                D->reach[k] = fmax(D->reach[k], KERF_MESH_DIST_REACH * sqrt(fmax(e, f)));
            }
    }
    return KERF_OK;
}

/* Whether the offset point at (u, v) lies in the swallowtail by distance:
 * nearer than m->dlim to the patch. */
static int mb_near_patch(const mbuild *m, double u, double v)
{
    double o[3];
    if (offset_pt(m->patch, m->d, u, v, o) != 0) return 1; /* (a ridge point: no normal, on the cuspidal edge) */
    return mb_nearer(m, o);
}

/* Room in m->inside for vertex i's entry (-1, not known, where new); -1
 * out of memory. */
static int mb_side_room(mbuild *m, size_t i)
{
    if (i >= m->ninside) {
        size_t nc = m->nv > 2 * m->ninside ? m->nv : 2 * m->ninside + 1024, k;
        signed char *n;
        if (nc <= i) nc = i + 1;
        n = (signed char *)kerf__enlarge(m->a, m->inside, m->ninside, nc, 1);
        if (!n) return -1;
        for (k = m->ninside; k < nc; ++k) n[k] = -1;
        m->inside = n;
        m->ninside = nc;
    }
    return 0;
}

/* Vertex i's side of the cut (cached per vertex): bit 0 set in a region the
 * cut removes, bit 1 set "on" the cut (mb_mark_on); -1 out of memory. */
static int mb_side(mbuild *m, long i)
{
    if (mb_side_room(m, (size_t)i) != 0) return -1;
    if (m->inside[i] < 0) m->inside[i] = (signed char)mb_nearer(m, m->xyz + 3 * i);
    return m->inside[i];
}

/* Where edge lo-hi (lo < hi), whose ends lie on either side, meets the cut:
 * the parameter from lo to hi where the distance to the patch crosses
 * m->dlim, by bisection from the ends in index order, so that both
 * triangles of the edge get the same bits (the same vertex). */
static double mb_edge_t(const mbuild *m, long lo, long hi, int out_is_hi)
{
    const double *a = m->uv + 2 * lo, *b = m->uv + 2 * hi;
    double in = out_is_hi ? 0.0 : 1.0, out = out_is_hi ? 1.0 : 0.0;
    int it;
    for (it = 0; it < KERF_MESH_DIST_BISECT; ++it) {
        double mid = 0.5 * (in + out);
        if (mb_near_patch(m, a[0] + mid * (b[0] - a[0]), a[1] + mid * (b[1] - a[1])))
            in = mid;
        else
            out = mid;
    }
    return out;
}

/* The first pass of the cut: an end of a crossed edge nearer than m->snap
 * (in space) to the crossing is "on" the cut, so that no piece thinner than
 * snap is made.  Vertices are marked rather than crossings moved onto
 * them: a crossing moved onto a vertex from only some of its edges can
 * leave the vertex's kept triangles in two fans. */
static int mb_mark_on(mbuild *m, long a, long b)
{
    long lo = a < b ? a : b, hi = a < b ? b : a;
    int slo = mb_side(m, lo), shi = mb_side(m, hi);
    const double *A, *B;
    double t, L;
    if (slo < 0 || shi < 0) return -1;
    if ((slo & 1) == (shi & 1)) return 0;
    t = mb_edge_t(m, lo, hi, !(shi & 1));
    A = m->xyz + 3 * lo;
    B = m->xyz + 3 * hi;
    L = sqrt((B[0] - A[0]) * (B[0] - A[0]) + (B[1] - A[1]) * (B[1] - A[1]) + (B[2] - A[2]) * (B[2] - A[2]));
    if (t * L <= m->snap) m->inside[lo] |= 2;
    if ((1.0 - t) * L <= m->snap) m->inside[hi] |= 2;
    return 0;
}

/* A piece of a cut triangle: the polygon p[0..n) (3 or 4 vertices, in the
 * triangle's order), a quadrilateral split along its shorter diagonal. */
static int mb_piece(mbuild *m, const long *p, size_t n)
{
    const double *P1, *P2, *P3, *P4;
    double d13 = 0, d24 = 0;
    int q;
    if (n < 3) return 0;
    if (n == 3) return mb_tri(m, p[0], p[1], p[2]);
    P1 = m->xyz + 3 * p[0];
    P2 = m->xyz + 3 * p[1];
    P3 = m->xyz + 3 * p[2];
    P4 = m->xyz + 3 * p[3];
    for (q = 0; q < 3; ++q) {
        d13 += (P1[q] - P3[q]) * (P1[q] - P3[q]);
        d24 += (P2[q] - P4[q]) * (P2[q] - P4[q]);
    }
    if (d13 <= d24) return mb_tri(m, p[0], p[1], p[2]) || mb_tri(m, p[0], p[2], p[3]) ? -1 : 0;
    return mb_tri(m, p[0], p[1], p[3]) || mb_tri(m, p[1], p[2], p[3]) ? -1 : 0;
}

/* Emit triangle (a, b, c) (vertex indices, counter-clockwise), cut (after
 * mb_mark_on over every triangle): its part outside the swallowtails, the
 * polygon of its vertices outside or on the cut, in order, with the
 * crossings of its edges from an outside to an inside vertex between them
 * (marching triangles: neighbours share each edge's crossing, so the cut
 * mesh is conforming, and the vertices on the cut belong to the kept
 * part).  A triangle with all three vertices on the cut is kept where its
 * centroid is outside. */
static int mb_clip(mbuild *m, long a, long b, long c)
{
    long v[3] = { a, b, c }, poly[6];
    int sd[3], k, nout = 0, nin = 0;
    size_t n = 0;
    if (!m->trimming) return mb_tri(m, a, b, c);
    for (k = 0; k < 3; ++k) {
        int s0 = mb_side(m, v[k]);
        if (s0 < 0) return -1;
        sd[k] = (s0 & 2) ? 2 : (s0 & 1); /* 0 outside, 1 inside, 2 on the cut */
        nout += sd[k] == 0;
        nin += sd[k] == 1;
    }
    if (nin == 0 && nout > 0) return mb_tri(m, a, b, c);
    if (nout == 0) {
        if (nin > 0) return 0;
        {
            double gu = (m->uv[2 * a] + m->uv[2 * b] + m->uv[2 * c]) / 3;
            double gv = (m->uv[2 * a + 1] + m->uv[2 * b + 1] + m->uv[2 * c + 1]) / 3;
            return mb_near_patch(m, gu, gv) ? 0 : mb_tri(m, a, b, c);
        }
    }
    for (k = 0; k < 3; ++k) {
        int e = (k + 1) % 3;
        if (sd[k] != 1) poly[n++] = v[k];
        if (sd[k] + sd[e] == 1) { /* one outside, one inside */
            long lo = v[k] < v[e] ? v[k] : v[e], hi = v[k] < v[e] ? v[e] : v[k], x;
            double t = mb_edge_t(m, lo, hi, sd[hi == v[k] ? k : e] == 0);
            x = mb_vertex(m, m->uv[2 * lo] + t * (m->uv[2 * hi] - m->uv[2 * lo]),
                          m->uv[2 * lo + 1] + t * (m->uv[2 * hi + 1] - m->uv[2 * lo + 1]));
            if (x < 0 || mb_side_room(m, (size_t)x) != 0) return -1;
            /* (outside, by the bisection's last test, and on the cut: the zipper's) */
            m->inside[x] = m->inside[x] < 0 ? 2 : (signed char)(m->inside[x] | 2);
            poly[n++] = x;
        }
    }
    return mb_piece(m, poly, n);
}

/* Whether the cut crosses triangle (a, b, c) simply enough for mb_clip:
 * each edge at most once, and where the polygons turn inside it, within
 * tol (in space) of the chord mb_clip puts between the two crossings.
 * 1 simple, 0 not, -1 no normal at a point evaluated. */
static int cut_simple(const mbuild *m, const polys *P, long a, long b, long c, double tol)
{
    const double *t[3] = { m->uv + 2 * a, m->uv + 2 * b, m->uv + 2 * c };
    double X[2][2], OX[2][3];
    size_t k, i, e, nx = 0;
    int have = 0;
    for (e = 0; e < 3; ++e) {
        double u;
        size_t n = seg_crossings(P, t[e], t[(e + 1) % 3], &u);
        if (n > 1) return 0;
        if (n == 1) {
            if (nx == 2) return 0;
            X[nx][0] = t[e][0] + u * (t[(e + 1) % 3][0] - t[e][0]);
            X[nx][1] = t[e][1] + u * (t[(e + 1) % 3][1] - t[e][1]);
            ++nx;
        }
    }
    if (nx == 1) return 0; /* (a polygon vertex on an edge: split it away) */
    for (k = 0; k < P->n; ++k)
        for (i = P->start[k]; i < P->start[k + 1]; ++i) {
            const double *q = P->xy + 2 * i;
            double d0 = (t[1][0] - t[0][0]) * (q[1] - t[0][1]) - (t[1][1] - t[0][1]) * (q[0] - t[0][0]);
            double d1 = (t[2][0] - t[1][0]) * (q[1] - t[1][1]) - (t[2][1] - t[1][1]) * (q[0] - t[1][0]);
            double d2 = (t[0][0] - t[2][0]) * (q[1] - t[2][1]) - (t[0][1] - t[2][1]) * (q[0] - t[2][0]);
            double O[3];
            if (!((d0 > 0 && d1 > 0 && d2 > 0) || (d0 < 0 && d1 < 0 && d2 < 0))) continue;
            if (nx == 0) return 0; /* a polygon wholly inside: split until it crosses edges */
            if (!have) {
                if (offset_pt(m->patch, m->d, X[0][0], X[0][1], OX[0]) != 0 ||
                    offset_pt(m->patch, m->d, X[1][0], X[1][1], OX[1]) != 0)
                    return -1;
                have = 1;
            }
            if (offset_pt(m->patch, m->d, q[0], q[1], O) != 0) return -1;
            if (seg_dist(O, OX[0], OX[1]) > tol) return 0;
        }
    return 1;
}

/* The cut polygons of the offset's self-intersections (curve points at
 * most `step` apart); 0 or a negative status. */
static kerf_status cut_polys(const kerf_patch *patch, double d, double step, const kerf_allocator *a, polys *P)
{
    size_t n = 0, i, k, np = 0;
    kerf_selfx_point *pts = NULL;
    size_t cap = KERF_SX_FIRST_CAP;
    kerf_status st;
    memset(P, 0, sizeof *P);
    /* (room for most searches' points at once: asking for the count first
     * ran every search twice) */
    for (;;) {
        pts = (kerf_selfx_point *)kerf__alloc(a, cap * sizeof *pts);
        if (!pts) return KERF_ERR_NOMEM;
        st = kerf_patch_offset_self_intersect(patch, d, step, pts, cap, &n, NULL);
        if (st != KERF_ERR_BUFFER || n <= cap) break;
        kerf__free(a, pts);
        cap = n;
    }
    if (st < 0) {
        kerf__free(a, pts);
        return st;
    }
    if (n == 0) {
        kerf__free(a, pts);
        P->warn = st;
        return KERF_OK;
    }
    P->warn = st; /* (the search stopped early: the mesh says so) */
    /* each curve: (s, t) forwards, then (u, v) backwards; a closed curve gives two loops */
    P->xy = (double *)kerf__alloc(a, 2 * n * 2 * sizeof(double));
    P->start = (size_t *)kerf__alloc(a, (2 * n + 2) * sizeof(size_t));
    P->first = (unsigned char *)kerf__alloc(a, 2 * n + 2);
    if (!P->xy || !P->start || !P->first) {
        kerf__free(a, pts);
        return KERF_ERR_NOMEM;
    }
    for (i = 0; i < n;) {
        size_t e = i;
        while (e < n && pts[e].curve == pts[i].curve) ++e;
        /* (an open point-type curve bounds nothing: its pre-images run
         * there and back along one line, a polygon without inside whose
         * every crossing is double -- the torus offset through its axis) */
        if (e - i >= 2 && !(pts[i].isolated && !pts[i].closed)) {
            P->first[P->n] = 1;
            P->start[P->n++] = np;
            for (k = i; k < e; ++k) {
                P->xy[2 * np] = pts[k].s;
                P->xy[2 * np + 1] = pts[k].t;
                ++np;
            }
            /* an isolated (point-type) curve bounds its region alone: (u, v) repeats (s, t) */
            if (!pts[i].isolated) {
                if (pts[i].closed) {
                    P->first[P->n] = 0;
                    P->start[P->n++] = np;
                }
                for (k = e; k-- > i;) {
                    P->xy[2 * np] = pts[k].u;
                    P->xy[2 * np + 1] = pts[k].v;
                    ++np;
                }
            }
        }
        i = e;
    }
    P->start[P->n] = np;
    P->np = np;
    kerf__free(a, pts);
    return KERF_OK;
}

/* ---- adaptive refinement ---- */

typedef struct {
    long *t; /* 3 per leaf */
    size_t n, cap;
} leaves;

static int leaf_push(const kerf_allocator *a, leaves *l, long x, long y, long z)
{
    if (l->n == l->cap) {
        size_t nc = l->cap ? 2 * l->cap : 1024;
        long *nt = (long *)kerf__enlarge(a, l->t, l->n, nc, 3 * sizeof(long));
        if (!nt) return -1;
        l->t = nt;
        l->cap = nc;
    }
    l->t[3 * l->n] = x;
    l->t[3 * l->n + 1] = y;
    l->t[3 * l->n + 2] = z;
    ++l->n;
    return 0;
}

/* Chordal error of triangle (a, b, c): the exact offset at the edge
 * midpoints against the chords, at the centroid against the plane point. */
static int tri_error(const mbuild *m, long a, long b, long c, double *err)
{
    const double *ua = m->uv + 2 * a, *ub = m->uv + 2 * b, *uc = m->uv + 2 * c;
    const double *pa = m->xyz + 3 * a, *pb = m->xyz + 3 * b, *pc = m->xyz + 3 * c;
    double q[3], e = 0.0, x[3];
    int k;
    if (offset_pt(m->patch, m->d, 0.5 * (ua[0] + ub[0]), 0.5 * (ua[1] + ub[1]), q) != 0) return -1;
    e = fmax(e, seg_dist(q, pa, pb));
    if (offset_pt(m->patch, m->d, 0.5 * (ub[0] + uc[0]), 0.5 * (ub[1] + uc[1]), q) != 0) return -1;
    e = fmax(e, seg_dist(q, pb, pc));
    if (offset_pt(m->patch, m->d, 0.5 * (uc[0] + ua[0]), 0.5 * (uc[1] + ua[1]), q) != 0) return -1;
    e = fmax(e, seg_dist(q, pc, pa));
    if (offset_pt(m->patch, m->d, (ua[0] + ub[0] + uc[0]) / 3, (ua[1] + ub[1] + uc[1]) / 3, q) != 0) return -1;
    for (k = 0; k < 3; ++k) x[k] = (pa[k] + pb[k] + pc[k]) / 3 - q[k];
    *err = fmax(e, sqrt(dot3(x, x)));
    return 0;
}

/* Split triangles until their chordal error is at most tol (or depth runs
 * out); leaves collected.  Returns 0, -1 memory, -2 no normal. */
static int adapt(mbuild *m, leaves *L, const polys *P, double tol, long a, long b, long c, unsigned depth,
                 unsigned cdepth, unsigned level, double *worst, unsigned *deepest)
{
    double e;
    long ab, bc, ca;
    const double *ua, *ub, *uc;
    int simple = 1;
    if (P && P->n) {
        /* wholly inside a region the cut removes: no need to refine it */
        double t[6] = { m->uv[2 * a], m->uv[2 * a + 1], m->uv[2 * b], m->uv[2 * b + 1], m->uv[2 * c], m->uv[2 * c + 1] };
        if (inside_polys(P, t[0], t[1]) && inside_polys(P, t[2], t[3]) && inside_polys(P, t[4], t[5]) &&
            !polys_cross_tri(P, t))
            return 0;
        /* where the cut crosses it, split until mb_clip's chord follows the cut within tol */
        simple = cut_simple(m, P, a, b, c, tol);
        if (simple < 0) return -2;
    }
    if (tri_error(m, a, b, c, &e) != 0) return -2;
    if ((e <= tol || depth == 0) && (simple || cdepth == 0)) {
        if (e > *worst) *worst = e;
        if (level > *deepest) *deepest = level;
        return leaf_push(m->a, L, a, b, c);
    }
    ua = m->uv + 2 * a;
    ub = m->uv + 2 * b;
    uc = m->uv + 2 * c;
    ab = mb_vertex(m, 0.5 * (ua[0] + ub[0]), 0.5 * (ua[1] + ub[1]));
    if (ab < 0) return m->degenerate ? -2 : -1;
    ub = m->uv + 2 * b; /* the arrays may have moved */
    uc = m->uv + 2 * c;
    bc = mb_vertex(m, 0.5 * (ub[0] + uc[0]), 0.5 * (ub[1] + uc[1]));
    if (bc < 0) return m->degenerate ? -2 : -1;
    ua = m->uv + 2 * a;
    uc = m->uv + 2 * c;
    ca = mb_vertex(m, 0.5 * (uc[0] + ua[0]), 0.5 * (uc[1] + ua[1]));
    if (ca < 0) return m->degenerate ? -2 : -1;
    {
        int r;
        unsigned dn = depth ? depth - 1 : 0, cn = cdepth ? cdepth - 1 : 0;
        if ((r = adapt(m, L, P, tol, a, ab, ca, dn, cn, level + 1, worst, deepest)) != 0) return r;
        if ((r = adapt(m, L, P, tol, ab, b, bc, dn, cn, level + 1, worst, deepest)) != 0) return r;
        if ((r = adapt(m, L, P, tol, ca, bc, c, dn, cn, level + 1, worst, deepest)) != 0) return r;
        return adapt(m, L, P, tol, ab, bc, ca, dn, cn, level + 1, worst, deepest);
    }
}

/* The vertices strictly inside edge a-b that neighbours' refinement made
 * (midpoints of midpoints ...), in order from a to b, appended to out. */
static size_t edge_inner(const mbuild *m, long a, long b, long *out, size_t n, size_t cap)
{
    long mid;
    if (n >= cap) return n;
    mid = mb_find(m, 0.5 * (m->uv[2 * a] + m->uv[2 * b]), 0.5 * (m->uv[2 * a + 1] + m->uv[2 * b + 1]));
    if (mid < 0) return n;
    n = edge_inner(m, a, mid, out, n, cap);
    if (n < cap) out[n++] = mid;
    return edge_inner(m, mid, b, out, n, cap);
}

/* A copy of vertex v (its parameters and point), outside the hash: the
 * same (u, v) on another sheet of the cut; -1 out of memory. */
static long mb_copy_vertex(mbuild *m, long v)
{
    if (mb_room(m) != 0) return -1;
    memcpy(m->uv + 2 * m->nv, m->uv + 2 * v, 2 * sizeof(double));
    memcpy(m->xyz + 3 * m->nv, m->xyz + 3 * v, 3 * sizeof(double));
    if (m->src) m->src[m->nv] = m->src[v];
    if ((size_t)v < m->ninside) {
        if (mb_side_room(m, m->nv) != 0) return -1;
        m->inside[m->nv] = m->inside[v];
    }
    return (long)m->nv++;
}

/* Where a thin strip of the swallowtail passes through a vertex (narrower
 * than the mesh there), the kept triangles about it form two fans that
 * touch only at it: a pinched vertex, which OpenMesh cannot link.  Each fan
 * but the first gets its own copy of the vertex (the two sheets meet there;
 * they are not one piece of surface).  0 or -1 out of memory. */
static int split_pinched(mbuild *m)
{
    size_t nv = m->nv, nt = m->nt, k, v;
    size_t *first = (size_t *)kerf__alloc(m->a, (nv + 1) * sizeof(size_t));
    size_t *list = (size_t *)kerf__alloc(m->a, (nt ? 3 * nt : 1) * sizeof(size_t));
    size_t *comp = NULL, cap = 0;
    long *copies = NULL;
    int r = 0;
    if (!first || !list) {
        r = -1;
        goto out;
    }
    memset(first, 0, (nv + 1) * sizeof(size_t));
    for (k = 0; k < 3 * nt; ++k) ++first[m->tri[k] + 1];
    for (v = 0; v < nv; ++v) first[v + 1] += first[v];
    {
        size_t *fill = (size_t *)kerf__alloc(m->a, (nv ? nv : 1) * sizeof(size_t));
        if (!fill) {
            r = -1;
            goto out;
        }
        memcpy(fill, first, nv * sizeof(size_t));
        for (k = 0; k < 3 * nt; ++k) list[fill[m->tri[k]]++] = k / 3;
        kerf__free(m->a, fill);
    }
    for (v = 0; v < nv; ++v) {
        size_t a = first[v], n = first[v + 1] - a, i, j, q;
        if (n < 2) continue;
        if (n > cap) {
            kerf__free(m->a, comp);
            kerf__free(m->a, copies);
            cap = 2 * n;
            comp = (size_t *)kerf__alloc(m->a, cap * sizeof(size_t));
            copies = (long *)kerf__alloc(m->a, cap * sizeof(long));
            if (!comp || !copies) {
                r = -1;
                goto out;
            }
        }
        for (i = 0; i < n; ++i) {
            comp[i] = i;
            copies[i] = -1;
        }
        /* join the triangles that share an edge through v, until nothing changes */
        for (q = 1; q;) {
            q = 0;
            for (i = 0; i < n; ++i)
                for (j = i + 1; j < n; ++j) {
                    const uint32_t *ti = m->tri + 3 * list[a + i], *tj = m->tri + 3 * list[a + j];
                    int e, f, shared = 0;
                    if (comp[i] == comp[j]) continue;
                    for (e = 0; e < 3; ++e)
                        for (f = 0; f < 3; ++f) shared += ti[e] != v && ti[e] == tj[f];
                    if (shared) {
                        size_t lo = comp[i] < comp[j] ? comp[i] : comp[j];
                        comp[i] = comp[j] = lo;
                        q = 1;
                    }
                }
        }
        for (i = 0; i < n; ++i) {
            /* each fan but the one with the first triangle (comp 0) its own copy */
            uint32_t *t = m->tri + 3 * list[a + i];
            int e;
            if (comp[i] == 0) continue;
            if (copies[comp[i]] < 0) copies[comp[i]] = mb_copy_vertex(m, (long)v);
            if (copies[comp[i]] < 0) {
                r = -1;
                goto out;
            }
            for (e = 0; e < 3; ++e)
                if (t[e] == v) t[e] = (uint32_t)copies[comp[i]];
        }
    }
out:
    kerf__free(m->a, first);
    kerf__free(m->a, list);
    kerf__free(m->a, comp);
    kerf__free(m->a, copies);
    return r;
}

/* Whether and how the cut is made: where the offset self-intersects (P has
 * curves), d is past a critical distance (a swallowtail whose
 * self-intersection lies beyond the patch: the parabolic cylinder between
 * its ridges) or the progenitor has other patches (whose offsets may cross
 * this one's), the sides are taken by the distance to the progenitor D;
 * else nothing is cut. */
static void mb_trim_setup(mbuild *m, const polys *P, double tol, const mdist *D)
{
    double dpos = HUGE_VAL, dneg = -HUGE_VAL;
    if (kerf_patch_curvature_range(m->patch, NULL, NULL, &dpos, &dneg, NULL) != KERF_OK) dpos = dneg = 0.0;
    m->trimming = D->np > 1 || P->n > 0 || m->d >= dpos || m->d <= dneg;
    m->dlim = fabs(m->d) - KERF_MESH_DIST_MARGIN * tol;
    m->dist = D;
    m->skip = -1;
    if (P->n == 0 && !P->warn && m->d < dpos && m->d > dneg && m->patch >= D->patch && m->patch < D->patch + D->np)
        /* (no fold and no self-intersection: this patch's own offset is
         * nowhere nearer to it than |d|, as for a patch alone) */
        m->skip = (long)(m->patch - D->patch);
}

static void mb_free(mbuild *m)
{
    kerf__free(m->a, m->uv);
    kerf__free(m->a, m->xyz);
    kerf__free(m->a, m->tri);
    kerf__free(m->a, m->hash);
    kerf__free(m->a, m->inside);
    kerf__free(m->a, m->src);
    memset(m, 0, sizeof *m);
}

/* The leaves of the adaptive refinement from the start grid n x n (depth
 * levels more, the cut's triangles refine more): L, the error in *err and
 * the finest level as a grid size in *grid.  0, -1 memory, -2 no normal. */
static int mesh_leaves(mbuild *mb, const polys *P, const kerf_mesh_options *o, double tol, size_t n, leaves *L,
                       double *err, size_t *grid)
{
    unsigned deepest = 0, depth = 0;
    size_t i, j;
    *err = 0.0;
    /* the start grid's triangles, (u, v) counter-clockwise: their normal
     * is r_u x r_v = g S_u x S_v, the direction of the offset's normal
     * (13.18); with a fixed grid they are the leaves, else each is split
     * where its chordal error exceeds tol */
    while (!o->grid && (n << (depth + 1)) <= KERF_MESH_MAX_GRID) ++depth;
    for (i = 0; i < n; ++i)
        for (j = 0; j < n; ++j) {
            long a = (long)(i * (n + 1) + j), b = (long)((i + 1) * (n + 1) + j), c = b + 1, e = a + 1;
            double t = o->grid ? HUGE_VAL : tol;
            int r = adapt(mb, L, P, t, a, b, c, depth, depth + o->refine, 0, err, &deepest);
            if (r == 0) r = adapt(mb, L, P, t, a, c, e, depth, depth + o->refine, 0, err, &deepest);
            if (r != 0) return r;
        }
    if (o->grid) {
        /* the fixed grid's error, measured the same way */
        size_t k;
        for (k = 0; k < L->n; ++k) {
            double e;
            if (tri_error(mb, L->t[3 * k], L->t[3 * k + 1], L->t[3 * k + 2], &e) != 0) return -2;
            if (e > *err) *err = e;
        }
    }
    *grid = n << deepest;
    return 0;
}

/* The leaves as triangles: where a neighbour was split finer, the leaf's
 * edges carry its vertices: then a fan about the leaf's centroid, so the
 * mesh has no cracks.  All of them first, then each cut (mb_clip): a
 * crossing vertex made before a later leaf's edges were read could pass
 * for a neighbour's midpoint there. */
static kerf_status mesh_emit(mbuild *mb, const leaves *L)
{
    size_t k, cap = 4 * ((size_t)1 << 11);
    long *ring = (long *)kerf__alloc(mb->a, (3 * cap + 3) * sizeof(long));
    kerf_status st = KERF_OK;
    leaves F;
    memset(&F, 0, sizeof F);
    if (!ring) return KERF_ERR_NOMEM;
    for (k = 0; k < L->n && st >= 0; ++k) {
        long t3[3] = { L->t[3 * k], L->t[3 * k + 1], L->t[3 * k + 2] };
        size_t nr = 0, e, q;
        double gu, gv;
        long g;
        for (e = 0; e < 3; ++e) {
            ring[nr++] = t3[e];
            nr = edge_inner(mb, t3[e], t3[(e + 1) % 3], ring, nr, 3 * cap);
        }
        if (nr == 3) {
            if (leaf_push(mb->a, &F, t3[0], t3[1], t3[2])) st = KERF_ERR_NOMEM;
            continue;
        }
        gu = (mb->uv[2 * t3[0]] + mb->uv[2 * t3[1]] + mb->uv[2 * t3[2]]) / 3;
        gv = (mb->uv[2 * t3[0] + 1] + mb->uv[2 * t3[1] + 1] + mb->uv[2 * t3[2] + 1]) / 3;
        g = mb_vertex(mb, gu, gv);
        if (g < 0) {
            st = mb->degenerate ? KERF_ERR_DEGENERATE : KERF_ERR_NOMEM;
            break;
        }
        for (q = 0; q < nr && st >= 0; ++q)
            if (leaf_push(mb->a, &F, ring[q], ring[(q + 1) % nr], g)) st = KERF_ERR_NOMEM;
    }
    if (mb->trimming)
        for (k = 0; k < F.n && st >= 0; ++k) {
            size_t e;
            for (e = 0; e < 3 && st >= 0; ++e)
                if (mb_mark_on(mb, F.t[3 * k + e], F.t[3 * k + (e + 1) % 3])) st = KERF_ERR_NOMEM;
        }
    for (k = 0; k < F.n && st >= 0; ++k)
        if (mb_clip(mb, F.t[3 * k], F.t[3 * k + 1], F.t[3 * k + 2]))
            st = mb->degenerate ? KERF_ERR_DEGENERATE : KERF_ERR_NOMEM;
    kerf__free(mb->a, F.t);
    kerf__free(mb->a, ring);
    return st;
}

/* Drop the vertices the cut left unused and renumber the triangles; each
 * kept vertex's cut flag into *cut (allocated).  0 or -1 out of memory. */
static int mesh_compact(mbuild *mb, unsigned char **cut)
{
    long *map = (long *)kerf__alloc(mb->a, (mb->nv ? mb->nv : 1) * sizeof(long));
    size_t k, nv = 0;
    *cut = (unsigned char *)kerf__alloc(mb->a, mb->nv ? mb->nv : 1);
    if (!map || !*cut) {
        kerf__free(mb->a, map);
        return -1;
    }
    for (k = 0; k < mb->nv; ++k) map[k] = -1;
    for (k = 0; k < 3 * mb->nt; ++k) map[mb->tri[k]] = 0;
    for (k = 0; k < mb->nv; ++k)
        if (map[k] == 0) {
            map[k] = (long)nv;
            (*cut)[nv] = (unsigned char)(k < mb->ninside && mb->inside[k] >= 0 && (mb->inside[k] & 2));
            mb->uv[2 * nv] = mb->uv[2 * k];
            mb->uv[2 * nv + 1] = mb->uv[2 * k + 1];
            memmove(mb->xyz + 3 * nv, mb->xyz + 3 * k, 3 * sizeof(double));
            ++nv;
        }
    for (k = 0; k < 3 * mb->nt; ++k) mb->tri[k] = (uint32_t)map[mb->tri[k]];
    mb->nv = nv;
    kerf__free(mb->a, map);
    return 0;
}

/* A mesh of nv vertices whose normals and curvatures are to be filled;
 * NULL out of memory. */
static kerf_mesh *mesh_new(const kerf_allocator *a, size_t nv)
{
    kerf_mesh *m = (kerf_mesh *)kerf__alloc(a, sizeof *m);
    if (!m) return NULL;
    memset(m, 0, sizeof *m);
    m->alloc = a;
    m->nv = nv;
    m->nrm = (double *)kerf__alloc(a, (nv ? nv : 1) * 3 * sizeof(double));
    m->kmax = (double *)kerf__alloc(a, (nv ? nv : 1) * sizeof(double));
    m->kmin = (double *)kerf__alloc(a, (nv ? nv : 1) * sizeof(double));
    if (!m->nrm || !m->kmax || !m->kmin) {
        kerf_mesh_free(m);
        return NULL;
    }
    return m;
}

/* Vertex i's normal and curvatures: the offset's, or at a ridge point
 * (no normal there) the progenitor's normal and no curvature. */
static void mesh_frame(kerf_mesh *m, size_t i, const kerf_patch *patch, double d, double u, double w)
{
    kerf_surface_frame f;
    int k;
    if (kerf_patch_offset_frame(patch, d, u, w, &f, NULL) == KERF_OK) {
        for (k = 0; k < 3; ++k) m->nrm[3 * i + k] = f.normal[k];
        m->kmax[i] = f.k_max;
        m->kmin[i] = f.k_min;
    } else {
        frame_at(patch, u, w, &f, NULL, NULL);
        for (k = 0; k < 3; ++k) m->nrm[3 * i + k] = f.normal[k];
        m->kmax[i] = m->kmin[i] = NAN;
    }
}

/* Every boundary vertex of a patch's trimmed mesh inside the patch's
 * domain lies on the cut, flagged or not (a vertex the cut's margin kept
 * next to a triangle it removed), so the zipper takes it.  0 or -1. */
static int mesh_mark_cut(kerf_mesh *m)
{
    unsigned char *open = (unsigned char *)kerf__alloc(m->alloc, m->nv ? m->nv : 1);
    size_t i;
    if (!open || kerf__mesh_boundary(m->alloc, m->tri, m->nt, m->nv, open) != 0) {
        kerf__free(m->alloc, open);
        return -1;
    }
    for (i = 0; i < m->nv; ++i) {
        double u = m->uv[2 * i], v = m->uv[2 * i + 1];
        if (open[i] && u > 0 && u < 1 && v > 0 && v < 1) m->cut[i] = 1;
    }
    kerf__free(m->alloc, open);
    return 0;
}

/* The zipper's test (mesh_zip.h): x within tol of |d| from the progenitor. */
typedef struct {
    const mdist *D;
    double lo, hi;
} zip_band;

static int zip_accept(void *ctx, const double *x)
{
    const zip_band *b = (const zip_band *)ctx;
    double g = mdist_to(b->D, x, HUGE_VAL, -HUGE_VAL, -1);
    return g >= b->lo && g <= b->hi;
}

/* Drop the vertices no triangle uses (welded away by the zipper), every
 * per-vertex array with them.  0 or -1 out of memory. */
static int mesh_drop_unused(kerf_mesh *m)
{
    long *map = (long *)kerf__alloc(m->alloc, (m->nv ? m->nv : 1) * sizeof(long));
    size_t k, nv = 0;
    if (!map) return -1;
    for (k = 0; k < m->nv; ++k) map[k] = -1;
    for (k = 0; k < 3 * m->nt; ++k) map[m->tri[k]] = 0;
    for (k = 0; k < m->nv; ++k) {
        if (map[k] < 0) continue;
        map[k] = (long)nv;
        memmove(m->xyz + 3 * nv, m->xyz + 3 * k, 3 * sizeof(double));
        memmove(m->nrm + 3 * nv, m->nrm + 3 * k, 3 * sizeof(double));
        memmove(m->uv + 2 * nv, m->uv + 2 * k, 2 * sizeof(double));
        m->kmax[nv] = m->kmax[k];
        m->kmin[nv] = m->kmin[k];
        m->cut[nv] = m->cut[k];
        ++nv;
    }
    for (k = 0; k < 3 * m->nt; ++k) m->tri[k] = (uint32_t)map[m->tri[k]];
    m->nv = nv;
    kerf__free(m->alloc, map);
    return 0;
}

/* Close the cracks along the creases of a trimmed mesh (kerf__mesh_zip);
 * 0 or -1 out of memory. */
static int mesh_zip(kerf_mesh *m, const mdist *D, double d, double tol, size_t *cap)
{
    kerf__zip_mesh z;
    zip_band band;
    int r;
    z.xyz = m->xyz;
    z.cut = m->cut;
    z.nv = m->nv;
    z.tri = m->tri;
    z.nt = m->nt;
    z.cap = *cap;
    band.D = D;
    band.lo = fabs(d) - tol;
    band.hi = fabs(d) + tol;
    r = kerf__mesh_zip(m->alloc, &z, tol, KERF_MESH_ZIP_POINT * tol, zip_accept, &band);
    m->tri = z.tri;
    m->nt = z.nt;
    *cap = z.cap;
    return r < 0 || mesh_drop_unused(m) != 0 ? -1 : 0;
}

/* The offset mesh of one patch (options resolved): cut against D where
 * trimming (D NULL: not), with the cut vertices flagged in the mesh and,
 * with zip, its creases closed.  *err the measured chordal error, *grid the
 * finest level as a grid size, *warn the self-intersection search's
 * warning.  KERF_OK or a negative status. */
static kerf_status mesh_patch(const kerf_patch *patch, double d, double tol, const kerf_mesh_options *o,
                              const kerf_allocator *alloc, const mdist *D, int zip, kerf_mesh **out, double *err,
                              size_t *grid, kerf_status *warn)
{
    size_t n = o->grid ? o->grid : KERF_MESH_START_GRID, i, j, capt;
    kerf_mesh *m = NULL;
    mbuild mb;
    polys P;
    leaves L;
    kerf_status st = KERF_OK;
    int r;
    *out = NULL;
    *warn = KERF_OK;
    memset(&mb, 0, sizeof mb);
    mb.a = alloc;
    mb.patch = patch;
    mb.d = d;
    mb.snap = KERF_MESH_CUT_SNAP * tol;
    memset(&P, 0, sizeof P);
    memset(&L, 0, sizeof L);
    if (D) {
        /* the cut first: the adaptive refinement skips what it removes */
        st = cut_polys(patch, d, o->grid ? fmin(1.0 / 64.0, 0.5 / (double)o->grid) : 1.0 / 256.0, alloc, &P);
        if (st < 0) goto done;
        *warn = P.warn;
        mb_trim_setup(&mb, &P, tol, D);
    }
    for (i = 0; i <= n; ++i)
        for (j = 0; j <= n; ++j)
            if (mb_vertex(&mb, (double)i / (double)n, (double)j / (double)n) < 0) {
                st = mb.degenerate ? KERF_ERR_DEGENERATE : KERF_ERR_NOMEM;
                goto done;
            }
    r = mesh_leaves(&mb, D ? &P : NULL, o, tol, n, &L, err, grid);
    if (r != 0) {
        st = r == -2 ? KERF_ERR_DEGENERATE : KERF_ERR_NOMEM;
        goto done;
    }
    st = mesh_emit(&mb, &L);
    if (st < 0) goto done;
    if (mb.trimming && split_pinched(&mb) != 0) {
        st = KERF_ERR_NOMEM;
        goto done;
    }
    {
        unsigned char *cut = NULL;
        if (mesh_compact(&mb, &cut) != 0 || !(m = mesh_new(alloc, mb.nv))) {
            kerf__free(alloc, cut);
            st = KERF_ERR_NOMEM;
            goto done;
        }
        m->cut = cut;
    }
    m->nt = mb.nt;
    m->uv = mb.uv;
    m->tri = mb.tri;
    m->xyz = mb.xyz;
    capt = mb.capt;
    mb.uv = NULL;
    mb.tri = NULL;
    mb.xyz = NULL;
    for (i = 0; i < m->nv; ++i) mesh_frame(m, i, patch, d, m->uv[2 * i], m->uv[2 * i + 1]);
    if (mb.trimming && mesh_mark_cut(m) != 0) st = KERF_ERR_NOMEM;
    if (zip && mb.trimming && mesh_zip(m, D, d, tol, &capt) != 0) st = KERF_ERR_NOMEM;
done:
    mb_free(&mb);
    kerf__free(alloc, L.t);
    kerf__free(alloc, P.xy);
    kerf__free(alloc, P.start);
    kerf__free(alloc, P.first);
    if (st < 0) {
        kerf_mesh_free(m);
        return st;
    }
    *out = m;
    return KERF_OK;
}

/* The arguments shared by the mesh functions; options into *o. */
static kerf_status check_mesh_args(double d, double tol, const kerf_mesh_options *options, kerf_mesh **out,
                                   kerf_mesh_options *o, kerf_report *report)
{
    KERF_TRY(kerf__check_ptr(out, 6, "out", report));
    *out = NULL;
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    if (!(tol > 0) || !kerf__finite(tol))
        return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "tolerance %g must be positive and finite", tol);
    KERF_TRY(kerf__check_length(tol, 3, "tol", report));
    if (options) {
        if (options->version != KERF_MESH_OPTIONS_VERSION)
            return kerf__fail(report, KERF_ERR_VERSION, 4, -1, "mesh options version %u is unknown", options->version);
        if (options->refine > 10 || options->grid > KERF_MESH_MAX_GRID)
            return kerf__fail(report, KERF_ERR_INVALID, 4, -1, "refine %u must be <= 10 and grid %u <= %u",
                              options->refine, options->grid, KERF_MESH_MAX_GRID);
        *o = *options;
    }
    return KERF_OK;
}

/* The mesh functions' ending: the report and the warnings. */
static kerf_status mesh_done(kerf_status st, double err, size_t n, double tol, kerf_status warn, kerf_report *report)
{
    if (st < 0) return kerf__fail(report, st, 1, -1, "meshing failed: %s", kerf_status_str(st));
    if (report) {
        report->residual = err;
        report->iterations = (int64_t)n;
    }
    if (!(err <= tol))
        return kerf__fail(report, KERF_WARN_TOLERANCE, 3, -1, "grid %zu reached: chordal error %g > tol %g", n, err, tol);
    if (warn)
        return kerf__fail(report, KERF_WARN_ILL_CONDITIONED, 1, -1, "the trim may be incomplete: the search for "
                          "self-intersections stopped early (a degenerate patch?)");
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_patch_offset_mesh(const kerf_patch *patch, double d, double tol, const kerf_mesh_options *options,
                                   const kerf_allocator *alloc, kerf_mesh **out, kerf_report *report)
{
    kerf_mesh_options o = KERF_MESH_OPTIONS_INIT;
    kerf_status st, warn = KERF_OK;
    double err = HUGE_VAL;
    size_t n = 0;
    mdist D;
    KERF_BEGIN(report);
    KERF_TRY(check_mesh_args(d, tol, options, out, &o, report));
    KERF_TRY(check_patch(patch, 1, report));
    if (patch->dim != 3) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "offset meshes need dim 3");
    memset(&D, 0, sizeof D);
    st = o.trim ? mdist_init(alloc, &D, patch, 1) : KERF_OK;
    if (st == KERF_OK) st = mesh_patch(patch, d, tol, &o, alloc, o.trim ? &D : NULL, 1, out, &err, &n, &warn);
    mdist_free(alloc, &D);
    return mesh_done(st, err, n, tol, warn, report);
}

/* ---- the mesh of a B-spline surface: its patches', welded ----------------------- */

/* Welding the patches' vertices: positions equal to q (1e-9 of the size) are
 * one vertex.  A hash of the rounded coordinates; a lookup tries the
 * neighbouring cell on each coordinate's nearer side too, so two points a
 * rounding apart across a cell's edge are found. */
typedef struct {
    int64_t *key; /* 3 per slot */
    long *val;    /* -1 empty */
    size_t cap;
    double q;
} weld;

static size_t weld_slot(const weld *w, const int64_t *k)
{
    uint64_t h = (uint64_t)k[0] * 0x9E3779B97F4A7C15ULL ^ (uint64_t)k[1] * 0xC2B2AE3D27D4EB4FULL ^
                 (uint64_t)k[2] * 0x165667B19E3779F9ULL;
    size_t i = (size_t)(h ^ (h >> 29)) & (w->cap - 1);
    while (w->val[i] >= 0 && memcmp(w->key + 3 * i, k, 3 * sizeof(int64_t)) != 0) i = (i + 1) & (w->cap - 1);
    return i;
}

/* The vertex at x (within q), else -1 with its slot in *slot. */
static long weld_find(const weld *w, const double *X, const double *x, size_t *slot)
{
    int64_t r[3], alt[3], k[3];
    int c, bits;
    for (c = 0; c < 3; ++c) {
        double s = x[c] / w->q, f = floor(s + 0.5);
        r[c] = (int64_t)f;
        alt[c] = s >= f ? r[c] + 1 : r[c] - 1;
    }
    *slot = weld_slot(w, r);
    for (bits = 0; bits < 8; ++bits) {
        size_t i;
        for (c = 0; c < 3; ++c) k[c] = (bits >> c) & 1 ? alt[c] : r[c];
        i = bits ? weld_slot(w, k) : *slot;
        if (w->val[i] >= 0) {
            const double *y = X + 3 * w->val[i];
            if (fabs(y[0] - x[0]) <= w->q && fabs(y[1] - x[1]) <= w->q && fabs(y[2] - x[2]) <= w->q) return w->val[i];
        }
    }
    memcpy(w->key + 3 * *slot, r, sizeof r);
    return -1;
}

/* The patches' meshes as one: vertices welded, uv in the surface's
 * parameters (patch k is span (k / nv, k % nv)), triangles whose corners
 * weld together dropped; where trimmed, pinched vertices split and the
 * creases zipped across the patches.  0 or a negative status. */
static kerf_status mesh_merge(const kerf_allocator *a, kerf_mesh **parts, const patchset *ps, const mdist *D, double d,
                              double tol, kerf_mesh **out)
{
    size_t np = ps->nu * ps->nv, k, i, total = 0, capt, base = 0;
    double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL }, size = 0.0;
    long *map = NULL;
    kerf_mesh *m = NULL;
    kerf_status st = KERF_ERR_NOMEM;
    mbuild mb;
    weld w;
    memset(&mb, 0, sizeof mb);
    memset(&w, 0, sizeof w);
    mb.a = a;
    for (k = 0; k < np; ++k)
        for (i = 0; i < parts[k]->nv; ++i) {
            int c;
            for (c = 0; c < 3; ++c) {
                lo[c] = fmin(lo[c], parts[k]->xyz[3 * i + c]);
                hi[c] = fmax(hi[c], parts[k]->xyz[3 * i + c]);
            }
            ++total;
        }
    for (i = 0; i < 3 && total; ++i) size = fmax(size, hi[i] - lo[i]);
    w.q = 1e-9 * (size > 0 ? size : 1.0);
    for (w.cap = 1024; w.cap < 2 * total; w.cap *= 2) {}
    w.key = (int64_t *)kerf__alloc(a, 3 * w.cap * sizeof(int64_t));
    w.val = (long *)kerf__alloc(a, w.cap * sizeof(long));
    map = (long *)kerf__alloc(a, (total ? total : 1) * sizeof(long));
    mb.src = (long *)kerf__alloc(a, 1024 * sizeof(long));
    mb.uv = (double *)kerf__alloc(a, 1024 * 2 * sizeof(double));
    mb.xyz = (double *)kerf__alloc(a, 1024 * 3 * sizeof(double));
    if (!w.key || !w.val || !map || !mb.src || !mb.uv || !mb.xyz) goto done;
    mb.capv = 1024;
    for (i = 0; i < w.cap; ++i) w.val[i] = -1;
    for (k = 0; k < np; ++k) {
        const kerf_mesh *p = parts[k];
        size_t su = k / ps->nv, sv = k % ps->nv;
        double u0 = ps->su[su], hu = ps->su[su + 1] - u0, v0 = ps->sv[sv], hv = ps->sv[sv + 1] - v0;
        for (i = 0; i < p->nv; ++i) {
            size_t slot;
            long j = weld_find(&w, mb.xyz, p->xyz + 3 * i, &slot);
            if (j < 0) {
                if (mb_room(&mb) != 0) goto done;
                j = (long)mb.nv++;
                memcpy(mb.xyz + 3 * j, p->xyz + 3 * i, 3 * sizeof(double));
                mb.uv[2 * j] = u0 + hu * p->uv[2 * i];
                mb.uv[2 * j + 1] = v0 + hv * p->uv[2 * i + 1];
                mb.src[j] = (long)(base + i);
                w.val[slot] = j;
            }
            map[base + i] = j;
        }
        for (i = 0; i < p->nt; ++i) {
            long t0 = map[base + p->tri[3 * i]], t1 = map[base + p->tri[3 * i + 1]], t2 = map[base + p->tri[3 * i + 2]];
            if (t0 == t1 || t1 == t2 || t2 == t0) continue;
            if (mb_tri(&mb, t0, t1, t2) != 0) goto done;
        }
        base += p->nv;
    }
    if (D && split_pinched(&mb) != 0) goto done;
    m = mesh_new(a, mb.nv);
    if (!m || !(m->cut = (unsigned char *)kerf__alloc(a, mb.nv ? mb.nv : 1))) goto done;
    for (i = 0; i < mb.nv; ++i) {
        size_t s = (size_t)mb.src[i], b = 0;
        for (k = 0; s >= b + parts[k]->nv; ++k) b += parts[k]->nv;
        memcpy(m->nrm + 3 * i, parts[k]->nrm + 3 * (s - b), 3 * sizeof(double));
        m->kmax[i] = parts[k]->kmax[s - b];
        m->kmin[i] = parts[k]->kmin[s - b];
        m->cut[i] = parts[k]->cut ? parts[k]->cut[s - b] : 0;
    }
    m->nt = mb.nt;
    m->xyz = mb.xyz;
    m->uv = mb.uv;
    m->tri = mb.tri;
    capt = mb.capt;
    mb.xyz = mb.uv = NULL;
    mb.tri = NULL;
    if (D && mesh_zip(m, D, d, tol, &capt) != 0) goto done;
    *out = m;
    m = NULL;
    st = KERF_OK;
done:
    kerf_mesh_free(m);
    mb_free(&mb);
    kerf__free(a, w.key);
    kerf__free(a, w.val);
    kerf__free(a, map);
    return st;
}

/* Every patch meshed on the grid n (the finest any patch needs for tol
 * when options.grid is 0), cut against the whole surface: parts[k]. */
static kerf_status mesh_parts(const kerf_patch *P, size_t np, double d, double tol, const kerf_mesh_options *o,
                              const kerf_allocator *a, const mdist *D, kerf_mesh **parts, double *err, size_t *grid,
                              kerf_status *warn)
{
    kerf_mesh_options og = *o;
    size_t k, n = o->grid;
    double e;
    kerf_status st = KERF_OK, w;
    for (k = 0; k < np && !o->grid && st == KERF_OK; ++k) {
        kerf_mesh *m = NULL;
        size_t g = 0;
        og.trim = 0;
        st = mesh_patch(P + k, d, tol, &og, a, NULL, 0, &m, &e, &g, &w);
        kerf_mesh_free(m);
        if (g > n) n = g;
    }
    og = *o;
    og.grid = (uint32_t)n;
    *err = 0.0;
    for (k = 0; k < np && st == KERF_OK; ++k) {
        size_t g;
        st = mesh_patch(P + k, d, tol, &og, a, o->trim ? D : NULL, 0, parts + k, &e, &g, &w);
        if (st == KERF_OK && e > *err) *err = e;
        if (st == KERF_OK && w) *warn = w;
    }
    *grid = n;
    return st;
}

kerf_status kerf_bspline_surface_offset_mesh(const kerf_bspline_surface *surface, double d, double tol,
                                             const kerf_mesh_options *options, const kerf_allocator *alloc,
                                             kerf_mesh **out, kerf_report *report)
{
    kerf_mesh_options o = KERF_MESH_OPTIONS_INIT;
    kerf_status st = KERF_ERR_NOMEM, warn = KERF_OK;
    kerf_mesh **parts = NULL;
    kerf_patch *P = NULL;
    double err = HUGE_VAL;
    size_t np = 0, k, n = 0;
    patchset ps;
    mdist D;
    KERF_BEGIN(report);
    KERF_TRY(check_mesh_args(d, tol, options, out, &o, report));
    KERF_TRY(check_bsurf(surface, 1, report));
    if (surface->dim != 3) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "offset meshes need dim 3");
    memset(&D, 0, sizeof D);
    if (ps_init(&ps, surface, alloc) != 0) goto done;
    np = ps.nu * ps.nv;
    P = (kerf_patch *)kerf__alloc(alloc, np * sizeof *P);
    parts = (kerf_mesh **)kerf__alloc(alloc, np * sizeof *parts);
    if (!P || !parts) goto done;
    for (k = 0; k < np; ++k) {
        P[k] = ps.pv;
        P[k].points = ps.pts + k * ps.per * ps.dim;
        P[k].weights = ps.w ? ps.w + k * ps.per : NULL;
        parts[k] = NULL;
    }
    if (o.trim && mdist_init(alloc, &D, P, np) != KERF_OK) goto done;
    st = mesh_parts(P, np, d, tol, &o, alloc, &D, parts, &err, &n, &warn);
    if (st == KERF_OK) st = mesh_merge(alloc, parts, &ps, o.trim ? &D : NULL, d, tol, out);
done:
    for (k = 0; parts && k < np; ++k) kerf_mesh_free(parts[k]);
    kerf__free(alloc, parts);
    kerf__free(alloc, P);
    mdist_free(alloc, &D);
    ps_free(&ps);
    return mesh_done(st, err, n, tol, warn, report);
}

/* ---- self-intersections of the offset ------------------------------------------------ */

#define KERF_SX_GRID 24
#define KERF_SX_MAX_POINTS 20000
/* The smallest predictor step: KERF_SX_MAX_POINTS steps of it span 2 in
 * the parameters, more than the domain's diagonal.  Below it a curve ends
 * unfinished, and nothing is ever near enough to count as found (a step of
 * 6e-306 traced every seed to the point limit: 10 s). */
#define KERF_SX_MIN_STEP 1e-4
#define KERF_SX_NEWTON 12
/* Newton seeds tried at most (pairs of cells whose offset boxes overlap):
 * the tests' folding offsets need up to 17 818 of the grid's 165 600 (the
 * search fails them at 6 000); a degenerate patch (its control points
 * piled up: cells of no size whose offsets all overlap) tried all of them,
 * 5 s of Newton for nothing.  30 000 leave those surfaces 1.7 times their
 * need; past it the search stops with KERF_WARN_ILL_CONDITIONED (curves may
 * be missing). */
#define KERF_SX_MAX_SEEDS 30000
/* Points traced at most, all curves together: five curves of the longest
 * (a curve across the domain at the smallest step has 14 000).  A fuzzed
 * patch (tests/fuzz/regress/surface/thousands-of-curves) gave 3 455 curves,
 * 740 000 points and 3.1e8 comparisons with those known: 40 s under the
 * sanitizers for its searches (8.7 s at 200 000 points); past it the search
 * stops with KERF_WARN_ILL_CONDITIONED, as past the seeds. */
#define KERF_SX_MAX_TOTAL (5 * KERF_SX_MAX_POINTS)

/* The offset O = S + d n and its partials at (u, v); -1 without a normal. */
static int offset_d1(const kerf_patch *p, double d, double u, double v, double *O, double *Ou, double *Ov)
{
    kerf_surface_frame f;
    double nu[3], nv[3];
    int k;
    if (frame_at(p, u, v, &f, nu, nv) != 0) return -1;
    for (k = 0; k < 3; ++k) {
        O[k] = f.point[k] + d * f.normal[k];
        Ou[k] = f.du[k] + d * nu[k];
        Ov[k] = f.dv[k] + d * nv[k];
    }
    return 0;
}

/* F = O(s,t) - O(u,v) and J = [O_s, O_t, -O_u, -O_v] (3 x 4, row-major). */
static int sx_eval(const kerf_patch *p, double d, const double *x, double *F, double *J)
{
    double A[3], As[3], At[3], B[3], Bu[3], Bv[3];
    int k;
    if (offset_d1(p, d, x[0], x[1], A, As, At) != 0 || offset_d1(p, d, x[2], x[3], B, Bu, Bv) != 0) return -1;
    for (k = 0; k < 3; ++k) {
        F[k] = A[k] - B[k];
        J[4 * k] = As[k];
        J[4 * k + 1] = At[k];
        J[4 * k + 2] = -Bu[k];
        J[4 * k + 3] = -Bv[k];
    }
    return 0;
}

static double det3(double a, double b, double c, double d_, double e, double f, double g, double h, double i)
{
    return a * (e * i - f * h) - b * (d_ * i - f * g) + c * (d_ * h - e * g);
}

/* Null vector of the 3 x 4 J by cofactors (13.41-13.44 up to the factor). */
static void sx_tangent(const double *J, double *T)
{
    int k;
    for (k = 0; k < 4; ++k) {
        int c[3], m = 0, q;
        for (q = 0; q < 4; ++q)
            if (q != k) c[m++] = q;
        T[k] = ((k % 2) ? -1.0 : 1.0) * det3(J[c[0]], J[c[1]], J[c[2]], J[4 + c[0]], J[4 + c[1]], J[4 + c[2]],
                                             J[8 + c[0]], J[8 + c[1]], J[8 + c[2]]);
    }
}

/* Minimum-norm Newton: x <- x - J^T (J J^T)^-1 F until |F| <= ftol.
 * Returns 0 on convergence inside [0, 1]^4. */
static int sx_newton(const kerf_patch *p, double d, double *x, double ftol)
{
    int it, k;
    for (it = 0; it < KERF_SX_NEWTON; ++it) {
        double F[3], J[12], G[9], y[3], det, inv[9], nf;
        if (sx_eval(p, d, x, F, J) != 0) return -1;
        nf = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
        if (nf <= ftol) return 0;
        for (k = 0; k < 3; ++k) {
            int m;
            for (m = 0; m < 3; ++m)
                G[3 * k + m] = J[4 * k] * J[4 * m] + J[4 * k + 1] * J[4 * m + 1] + J[4 * k + 2] * J[4 * m + 2] +
                               J[4 * k + 3] * J[4 * m + 3];
        }
        det = det3(G[0], G[1], G[2], G[3], G[4], G[5], G[6], G[7], G[8]);
        if (!(fabs(det) > 1e-300)) return -1;
        inv[0] = (G[4] * G[8] - G[5] * G[7]) / det;
        inv[1] = (G[2] * G[7] - G[1] * G[8]) / det;
        inv[2] = (G[1] * G[5] - G[2] * G[4]) / det;
        inv[3] = (G[5] * G[6] - G[3] * G[8]) / det;
        inv[4] = (G[0] * G[8] - G[2] * G[6]) / det;
        inv[5] = (G[2] * G[3] - G[0] * G[5]) / det;
        inv[6] = (G[3] * G[7] - G[4] * G[6]) / det;
        inv[7] = (G[1] * G[6] - G[0] * G[7]) / det;
        inv[8] = (G[0] * G[4] - G[1] * G[3]) / det;
        for (k = 0; k < 3; ++k) y[k] = inv[3 * k] * F[0] + inv[3 * k + 1] * F[1] + inv[3 * k + 2] * F[2];
        for (k = 0; k < 4; ++k) {
            x[k] -= J[k] * y[0] + J[4 + k] * y[1] + J[8 + k] * y[2];
            if (x[k] < -1e-12 || x[k] > 1 + 1e-12) return -1;
        }
    }
    {
        double F[3], J[12];
        if (sx_eval(p, d, x, F, J) != 0) return -1;
        return sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]) <= ftol ? 0 : -1;
    }
}

/* Newton on the system with coordinate k of x held where it is (a curve's
 * end on the domain's boundary stays on it: the free corrector moved it up
 * to 2e-4 back inside, and the cut's polygon left a sliver of the
 * swallowtail along the boundary); 0 converged, -1 not (x unchanged). */
static int sx_newton_pinned(const kerf_patch *p, double d, double *x, int k, double ftol)
{
    double y[4];
    int it, q;
    memcpy(y, x, sizeof y);
    for (it = 0; it < KERF_SX_NEWTON; ++it) {
        double F[3], J[12], A[9], det, dx[3];
        int c, col[3];
        if (sx_eval(p, d, y, F, J) != 0) return -1;
        if (sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]) <= ftol) {
            memcpy(x, y, sizeof y);
            return 0;
        }
        for (c = 0, q = 0; q < 4; ++q)
            if (q != k) col[c++] = q;
        for (q = 0; q < 3; ++q)
            for (c = 0; c < 3; ++c) A[3 * q + c] = J[4 * q + col[c]];
        det = det3(A[0], A[1], A[2], A[3], A[4], A[5], A[6], A[7], A[8]);
        if (!(fabs(det) > 1e-300)) return -1;
        /* Cramer's rule: A dx = F */
        dx[0] = det3(F[0], A[1], A[2], F[1], A[4], A[5], F[2], A[7], A[8]) / det;
        dx[1] = det3(A[0], F[0], A[2], A[3], F[1], A[5], A[6], F[2], A[8]) / det;
        dx[2] = det3(A[0], A[1], F[0], A[3], A[4], F[1], A[6], A[7], F[2]) / det;
        for (c = 0; c < 3; ++c) {
            y[col[c]] -= dx[c];
            if (y[col[c]] < -1e-12 || y[col[c]] > 1 + 1e-12) return -1;
        }
    }
    return -1;
}

typedef struct {
    const kerf_allocator *a;
    kerf_selfx_point *p;
    size_t n, cap;
} sxlist;

static int sx_push(sxlist *l, const double *x, const double *O, int32_t curve)
{
    if (l->n == l->cap) {
        size_t nc = l->cap ? 2 * l->cap : 256;
        kerf_selfx_point *np = (kerf_selfx_point *)kerf__enlarge(l->a, l->p, l->n, nc, sizeof *np);
        if (!np) return -1;
        l->p = np;
        l->cap = nc;
    }
    memset(&l->p[l->n], 0, sizeof l->p[l->n]);
    l->p[l->n].s = x[0];
    l->p[l->n].t = x[1];
    l->p[l->n].u = x[2];
    l->p[l->n].v = x[3];
    l->p[l->n].point[0] = O[0];
    l->p[l->n].point[1] = O[1];
    l->p[l->n].point[2] = O[2];
    l->p[l->n].curve = curve;
    ++l->n;
    return 0;
}

/* Whether x (or x with its pre-images swapped) is within r of a traced point. */
/* The found points hashed by their (s, t) on a grid of cells at least r
 * wide, for sx_known: a pass over every point found for each converged
 * seed was most of the search's time where many seeds converge. */
#define KERF_SX_HASH 64
typedef struct {
    const kerf_allocator *a;
    size_t head[KERF_SX_HASH * KERF_SX_HASH]; /* per cell: 1 + its last point, 0: none */
    size_t *next;                             /* per point: 1 + the cell's point before it */
    size_t n, cap;                            /* points hashed; room in next */
    size_t g;                                 /* cells per side */
} sxhash;

static size_t sx_cell(const sxhash *h, double s, double t)
{
    double g = (double)h->g;
    size_t i = s <= 0 ? 0 : (s >= 1 ? h->g - 1 : (size_t)(s * g)), j = t <= 0 ? 0 : (t >= 1 ? h->g - 1 : (size_t)(t * g));
    if (i >= h->g) i = h->g - 1;
    if (j >= h->g) j = h->g - 1;
    return i * KERF_SX_HASH + j;
}

/* Hash the points of l not hashed yet. */
static int sx_hash_catch_up(sxhash *h, const sxlist *l)
{
    if (l->n > h->cap) {
        size_t cap = l->n * 2, *nx = (size_t *)kerf__alloc(h->a, cap * sizeof(size_t));
        if (!nx) return -1;
        if (h->n) memcpy(nx, h->next, h->n * sizeof(size_t));
        kerf__free(h->a, h->next);
        h->next = nx;
        h->cap = cap;
    }
    for (; h->n < l->n; ++h->n) {
        size_t c = sx_cell(h, l->p[h->n].s, l->p[h->n].t);
        h->next[h->n] = h->head[c];
        h->head[c] = h->n + 1;
    }
    return 0;
}

static int sx_near(const sxlist *l, const sxhash *h, const double *x, const double *y, double r)
{
    /* points whose (s, t) lies within r of (y0, y1): the cells around it */
    double g = (double)h->g;
    long ci = (long)(y[0] * g), cj = (long)(y[1] * g), i, j;
    for (i = ci - 1; i <= ci + 1; ++i)
        for (j = cj - 1; j <= cj + 1; ++j) {
            size_t k;
            if (i < 0 || j < 0 || i >= (long)h->g || j >= (long)h->g) continue;
            for (k = h->head[(size_t)i * KERF_SX_HASH + (size_t)j]; k; k = h->next[k - 1]) {
                const kerf_selfx_point *q = &l->p[k - 1];
                double a = fabs(q->s - x[0]) + fabs(q->t - x[1]) + fabs(q->u - x[2]) + fabs(q->v - x[3]);
                double b = fabs(q->s - x[2]) + fabs(q->t - x[3]) + fabs(q->u - x[0]) + fabs(q->v - x[1]);
                if (a < r || b < r) return 1;
            }
        }
    return 0;
}

/* Whether a point of l lies within r of x = (s, t, u, v) or of its swap:
 * such a point's (s, t) lies within r of (x0, x1) or of (x2, x3). */
static int sx_known(const sxlist *l, sxhash *h, const double *x, double r)
{
    if (sx_hash_catch_up(h, l) != 0) return -1;
    return sx_near(l, h, x, x, r) || sx_near(l, h, x, x + 2, r);
}

/* Trace from x0 in direction sign; appends points (not x0) to tmp. */
static int sx_trace(const kerf_patch *p, double d, const double *x0, double sign, double hmax, double ftol,
                    sxlist *tmp, int32_t curve, int *closed)
{
    double x[4], prevT[4], h = hmax;
    int k, first = 1, steps = 0;
    memcpy(x, x0, sizeof x);
    *closed = 0;
    for (steps = 0; steps < KERF_SX_MAX_POINTS; ++steps) {
        double F[3], J[12], T[4], nst, y[4], O[3], Ou[3], Ov[3];
        if (sx_eval(p, d, x, F, J) != 0) return 0;
        sx_tangent(J, T);
        nst = sqrt(T[0] * T[0] + T[1] * T[1]); /* unit speed in (s, t): 13.45-13.46 */
        if (!(nst > 1e-14 * (fabs(T[2]) + fabs(T[3]) + 1e-300))) nst = sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2] + T[3] * T[3]);
        if (!(nst > 0)) return 0;
        for (k = 0; k < 4; ++k) T[k] /= nst;
        if (first) {
            for (k = 0; k < 4; ++k) T[k] *= sign;
            first = 0;
        } else if (T[0] * prevT[0] + T[1] * prevT[1] + T[2] * prevT[2] + T[3] * prevT[3] < 0) {
            for (k = 0; k < 4; ++k) T[k] = -T[k];
        }
        memcpy(prevT, T, sizeof T);
        for (;;) {
            for (k = 0; k < 4; ++k) y[k] = x[k] + h * T[k];
            /* leaving the domain: step onto the boundary instead, then stop */
            {
                double lim = 1.0;
                int out = 0;
                for (k = 0; k < 4; ++k) {
                    if (y[k] < 0 && T[k] < 0) {
                        lim = fmin(lim, -x[k] / (h * T[k]));
                        out = 1;
                    }
                    if (y[k] > 1 && T[k] > 0) {
                        lim = fmin(lim, (1 - x[k]) / (h * T[k]));
                        out = 1;
                    }
                }
                if (out) {
                    int pin = -1;
                    for (k = 0; k < 4; ++k) {
                        y[k] = x[k] + lim * h * T[k];
                        if (y[k] <= 0 || y[k] >= 1) pin = k;
                        y[k] = y[k] < 0 ? 0 : (y[k] > 1 ? 1 : y[k]);
                    }
                    if (lim * h < 1e-12) return 0;
                    if (pin < 0 || sx_newton_pinned(p, d, y, pin, ftol) != 0)
                        if (sx_newton(p, d, y, ftol) != 0) return 0;
                    if (offset_d1(p, d, y[0], y[1], O, Ou, Ov) != 0) return 0;
                    if (sx_push(tmp, y, O, curve) != 0) return -1;
                    return 0;
                }
            }
            if (sx_newton(p, d, y, ftol) == 0) break;
            h *= 0.5;
            if (h < 1e-7 * hmax) return 0;
        }
        /* the two pre-images meet: the curve ends at a ridge (where they come
         * close, or where the step carried them past each other: then the
         * curve would run on as itself with its pre-images swapped) */
        if (fabs(y[0] - y[2]) + fabs(y[1] - y[3]) < 0.5 * hmax) return 0;
        if ((y[0] - y[2]) * (x[0] - x[2]) + (y[1] - y[3]) * (x[1] - x[3]) < 0) return 0;
        if (offset_d1(p, d, y[0], y[1], O, Ou, Ov) != 0) return 0;
        if (sx_push(tmp, y, O, curve) != 0) return -1;
        /* closed: back near the start after leaving it */
        if (steps > 4 && fabs(y[0] - x0[0]) + fabs(y[1] - x0[1]) + fabs(y[2] - x0[2]) + fabs(y[3] - x0[3]) < 0.75 * h) {
            *closed = 1;
            return 0;
        }
        memcpy(x, y, sizeof x);
        if (h < hmax) h = fmin(hmax, 1.5 * h);
    }
    return 0;
}

/* Rank of the 3 x 4 Jacobian below 3: the smallest eigenvalue of J J^T
 * tiny against the largest (Gershgorin bound for the largest). */
static int sx_rank_deficient(const double *J)
{
    double G[9], det, tr;
    int k, m;
    for (k = 0; k < 3; ++k)
        for (m = 0; m < 3; ++m)
            G[3 * k + m] = J[4 * k] * J[4 * m] + J[4 * k + 1] * J[4 * m + 1] + J[4 * k + 2] * J[4 * m + 2] +
                           J[4 * k + 3] * J[4 * m + 3];
    det = det3(G[0], G[1], G[2], G[3], G[4], G[5], G[6], G[7], G[8]);
    tr = G[0] + G[4] + G[8];
    /* det = l1 l2 l3 <= l_min tr^2: l_min >= det / tr^2 */
    return !(det > 1e-10 * tr * tr * tr);
}

/* The pre-image curve of the point P = O(x0) where O(s, t) = P has rank 1:
 * traced by the null direction of the 2 x 2 matrix [O_s O_t]^T [O_s O_t]
 * with Gauss-Newton corrections; appended to res as one isolated curve. */
static int sx_trace_point(const kerf_patch *p, double d, const double *x0, double hmax, double ftol, sxlist *res,
                          int32_t curve)
{
    double P[3], Ou[3], Ov[3], x[2] = { x0[0], x0[1] }, prev[2] = { 0, 0 };
    size_t start = res->n, k;
    int steps, closed = 0, dir;
    if (offset_d1(p, d, x[0], x[1], P, Ou, Ov) != 0) return 0;
    for (dir = 0; dir < 1; ++dir) {
        for (steps = 0; steps < KERF_SX_MAX_POINTS; ++steps) {
            double O[3], a, b, c, t0, t1, n, y[2], q[4];
            int it, ok = 0;
            if (offset_d1(p, d, x[0], x[1], O, Ou, Ov) != 0) break;
            q[0] = q[2] = x[0];
            q[1] = q[3] = x[1];
            if (sx_push(res, q, O, curve) != 0) return -1;
            /* null direction of [[a, b], [b, c]] (rank 1): (-b, a) or (c, -b) */
            a = dot3(Ou, Ou);
            b = dot3(Ou, Ov);
            c = dot3(Ov, Ov);
            if (a >= c) {
                t0 = -b;
                t1 = a;
            } else {
                t0 = c;
                t1 = -b;
            }
            n = sqrt(t0 * t0 + t1 * t1);
            if (!(n > 0)) break;
            t0 /= n;
            t1 /= n;
            if (steps > 0 && t0 * prev[0] + t1 * prev[1] < 0) {
                t0 = -t0;
                t1 = -t1;
            }
            prev[0] = t0;
            prev[1] = t1;
            y[0] = x[0] + hmax * t0;
            y[1] = x[1] + hmax * t1;
            if (y[0] < 0 || y[0] > 1 || y[1] < 0 || y[1] > 1) break;
            /* Gauss-Newton onto O(s, t) = P */
            for (it = 0; it < KERF_SX_NEWTON; ++it) {
                double F[3], du, dv;
                int m2;
                if (offset_d1(p, d, y[0], y[1], O, Ou, Ov) != 0) break;
                for (m2 = 0; m2 < 3; ++m2) F[m2] = O[m2] - P[m2];
                if (sqrt(dot3(F, F)) <= ftol) {
                    ok = 1;
                    break;
                }
                if (gn_step(Ou, Ov, F, &du, &dv) != 0) break;
                y[0] += du;
                y[1] += dv;
            }
            if (!ok) break;
            if (steps > 4 && fabs(y[0] - x0[0]) + fabs(y[1] - x0[1]) < 0.75 * hmax) {
                closed = 1;
                break;
            }
            x[0] = y[0];
            x[1] = y[1];
        }
    }
    for (k = start; k < res->n; ++k) {
        res->p[k].closed = closed;
        res->p[k].isolated = 1;
    }
    return 0;
}

kerf_status kerf_patch_offset_self_intersect(const kerf_patch *patch, double d, double step, kerf_selfx_point *out,
                                             size_t capacity, size_t *count, kerf_report *report)
{
    const kerf_allocator *al = NULL;
    double box[KERF_SX_GRID * KERF_SX_GRID][6], corner[(KERF_SX_GRID + 1) * (KERF_SX_GRID + 1)][3];
    double h = 1.0 / KERF_SX_GRID, hmax, ftol, scale = 0.0;
    sxlist res, fw, bw, iso; /* iso: the point of each point-type curve traced */
    int32_t curve = 0;
    size_t i, j, a, b, seeds = 0;
    int seen;
    sxhash hash;
    kerf_status st = KERF_OK;
    KERF_BEGIN(report);
    KERF_TRY(check_patch(patch, 1, report));
    if (patch->dim != 3) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "self-intersections need dim 3");
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    if (!(step == 0.0 || (step >= KERF_SX_MIN_STEP && step <= 0.25)))
        return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "step %g must be in [%g, 0.25] (0: default)", step,
                          KERF_SX_MIN_STEP);
    KERF_TRY(kerf__check_ptr(count, 6, "count", report));
    if (capacity) KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    hmax = step > 0 ? step : 1.0 / 64.0;
    memset(&res, 0, sizeof res);
    memset(&fw, 0, sizeof fw);
    memset(&bw, 0, sizeof bw);
    memset(&hash, 0, sizeof hash);
    memset(&iso, 0, sizeof iso);
    res.a = fw.a = bw.a = hash.a = iso.a = al;
    /* (cells at least 2 hmax wide, as sx_known's radius) */
    hash.g = (size_t)fmax(1.0, fmin((double)KERF_SX_HASH, floor(1.0 / (2.0 * hmax))));
    for (i = 0; i <= KERF_SX_GRID; ++i)
        for (j = 0; j <= KERF_SX_GRID; ++j) {
            double Ou[3], Ov[3];
            if (offset_d1(patch, d, i * h, j * h, corner[i * (KERF_SX_GRID + 1) + j], Ou, Ov) != 0)
                return kerf__fail(report, KERF_ERR_DEGENERATE, 1, -1, "the patch has no normal at (%g, %g)", i * h, j * h);
        }
    for (i = 0; i < KERF_SX_GRID; ++i)
        for (j = 0; j < KERF_SX_GRID; ++j) {
            double *bx = box[i * KERF_SX_GRID + j], ext = 0.0;
            int k, c;
            for (k = 0; k < 3; ++k) {
                bx[k] = HUGE_VAL;
                bx[3 + k] = -HUGE_VAL;
            }
            for (c = 0; c < 4; ++c) {
                const double *q = corner[(i + (size_t)(c & 1)) * (KERF_SX_GRID + 1) + j + (size_t)(c >> 1)];
                for (k = 0; k < 3; ++k) {
                    bx[k] = fmin(bx[k], q[k]);
                    bx[3 + k] = fmax(bx[3 + k], q[k]);
                }
            }
            for (k = 0; k < 3; ++k) ext = fmax(ext, bx[3 + k] - bx[k]);
            for (k = 0; k < 3; ++k) {
                bx[k] -= 0.5 * ext; /* the cell's offset bulges beyond its corners */
                bx[3 + k] += 0.5 * ext;
                scale = fmax(scale, fabs(bx[k]) + fabs(bx[3 + k]));
            }
        }
    ftol = 1e-12 * (1.0 + scale);
    for (a = 0; a < KERF_SX_GRID * KERF_SX_GRID && seeds <= KERF_SX_MAX_SEEDS && res.n <= KERF_SX_MAX_TOTAL; ++a)
        for (b = a + 1; b < KERF_SX_GRID * KERF_SX_GRID && seeds <= KERF_SX_MAX_SEEDS && res.n <= KERF_SX_MAX_TOTAL;
             ++b) {
            size_t ai = a / KERF_SX_GRID, aj = a % KERF_SX_GRID, bi = b / KERF_SX_GRID, bj = b % KERF_SX_GRID;
            const double *A = box[a], *B = box[b];
            double x[4];
            int closed = 0;
            if ((ai > bi ? ai - bi : bi - ai) <= 1 && (aj > bj ? aj - bj : bj - aj) <= 1) continue;
            if (A[0] > B[3] || B[0] > A[3] || A[1] > B[4] || B[1] > A[4] || A[2] > B[5] || B[2] > A[5]) continue;
            x[0] = (ai + 0.5) * h;
            x[1] = (aj + 0.5) * h;
            x[2] = (bi + 0.5) * h;
            x[3] = (bj + 0.5) * h;
            if (++seeds > KERF_SX_MAX_SEEDS) break;
            if (sx_newton(patch, d, x, ftol) != 0) continue;
            if (fabs(x[0] - x[2]) + fabs(x[1] - x[3]) < hmax) continue; /* the trivial solution */
            seen = sx_known(&res, &hash, x, 2.0 * hmax);
            if (seen < 0) goto nomem;
            if (seen) continue;
            {
                double F[3], J[12];
                if (sx_eval(patch, d, x, F, J) == 0 && sx_rank_deficient(J)) {
                    /* a point-type self-intersection: skip if its point is
                     * known (each traced one's point kept once in iso: every
                     * point found was compared, each with an evaluation,
                     * for each such seed -- 12 s on a degenerate patch) */
                    double O[3], Ou[3], Ov[3];
                    size_t q;
                    int known = 0;
                    offset_d1(patch, d, x[0], x[1], O, Ou, Ov);
                    for (q = 0; q < iso.n && !known; ++q) {
                        double e[3];
                        int m2;
                        for (m2 = 0; m2 < 3; ++m2) e[m2] = O[m2] - iso.p[q].point[m2];
                        if (sqrt(dot3(e, e)) < 1e-9 * (1.0 + scale)) known = 1;
                    }
                    if (!known) {
                        if (sx_push(&iso, x, O, curve) != 0) goto nomem;
                        if (sx_trace_point(patch, d, x, hmax, ftol, &res, curve) != 0) goto nomem;
                        ++curve;
                    }
                    continue;
                }
            }
            /* trace both ways from the seed, join: reversed backward half, seed, forward half */
            fw.n = bw.n = 0;
            if (sx_trace(patch, d, x, 1.0, hmax, ftol, &fw, curve, &closed) != 0) goto nomem;
            if (!closed && sx_trace(patch, d, x, -1.0, hmax, ftol, &bw, curve, &closed) != 0) goto nomem;
            {
                size_t start = res.n, q;
                double O[3], Ou[3], Ov[3];
                for (q = bw.n; q-- > 0;)
                    if (sx_push(&res, &bw.p[q].s, bw.p[q].point, curve) != 0) goto nomem;
                offset_d1(patch, d, x[0], x[1], O, Ou, Ov);
                if (sx_push(&res, x, O, curve) != 0) goto nomem;
                for (q = 0; q < fw.n; ++q)
                    if (sx_push(&res, &fw.p[q].s, fw.p[q].point, curve) != 0) goto nomem;
                for (q = start; q < res.n; ++q) res.p[q].closed = closed;
            }
            ++curve;
        }
    *count = res.n;
    if (res.n > capacity) {
        st = kerf__fail(report, KERF_ERR_BUFFER, 5, (long long)res.n, "%zu points do not fit in %zu", res.n, capacity);
        goto done;
    }
    if (res.n) memcpy(out, res.p, res.n * sizeof *res.p);
    if (seeds > KERF_SX_MAX_SEEDS)
        st = kerf__fail(report, KERF_WARN_ILL_CONDITIONED, 1, (long long)KERF_SX_MAX_SEEDS,
                        "the offset's cells overlap nearly everywhere (a degenerate patch?): the search stopped "
                        "after %d seeds, and curves may be missing", KERF_SX_MAX_SEEDS);
    else if (res.n > KERF_SX_MAX_TOTAL)
        st = kerf__fail(report, KERF_WARN_ILL_CONDITIONED, 1, (long long)res.n,
                        "%zu points traced on %ld curves (a degenerate patch?): the search stopped, and curves may "
                        "be missing", res.n, (long)curve);
    else
        st = kerf__done(report, KERF_OK);
    goto done;
nomem:
    st = kerf__fail(report, KERF_ERR_NOMEM, 1, -1, "out of memory");
done:
    kerf__free(al, res.p);
    kerf__free(al, fw.p);
    kerf__free(al, bw.p);
    kerf__free(al, hash.next);
    kerf__free(al, iso.p);
    return st;
}
