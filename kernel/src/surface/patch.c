/*
 * patch.c - tensor-product Bézier patches: validation, evaluation with the
 * first and second partials (rational ones by the quotient rule), split and
 * degree elevation; the frame (normal, fundamental forms, principal
 * curvatures, seed 002 13.1-13.14), the offset's frame (13.15-13.24), and
 * the range of the curvatures with the critical offset distances.  Takes a
 * kerf_patch; gives the public patch functions and, to the other surface
 * files, patch_d2 and frame_at (surface_internal.h).
 * docs/algorithms/offset-surfaces.md: "Patches and surfaces" to "Critical
 * offset distance".
 */
#include "surface_internal.h"

/* Critical distance: the sampling grid (per direction) that finds the basins
 * of the curvature extremes (kextreme). */
#define KERF_SURF_GRID 33

kerf_status kerf__surf_check_patch(const kerf_patch *p, int arg, kerf_report *r)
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
size_t kerf__surf_pack_patch(const kerf_patch *p, double *h)
{
    size_t n = (p->degree_u + 1) * (p->degree_v + 1), i, k, hd = p->dim + (p->weights ? 1 : 0);
    for (i = 0; i < n; ++i) {
        double w = p->weights ? p->weights[i] : 1.0;
        for (k = 0; k < p->dim; ++k) h[i * hd + k] = w * p->points[i * p->dim + k];
        if (p->weights) h[i * hd + p->dim] = w;
    }
    return hd;
}

void kerf__surf_unpack_patch(size_t n, size_t dim, int rational, const double *h, double *pts, double *w)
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
void kerf__surf_patch_d2(const kerf_patch *p, double u, double v, double *out)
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
    KERF_TRY(kerf__surf_check_patch(patch, 1, report));
    KERF_TRY(kerf__check_param(u, 0.0, 1.0, 2, 0, report));
    KERF_TRY(kerf__check_param(v, 0.0, 1.0, 3, 0, report));
    KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    kerf__surf_patch_d2(patch, u, v, d);
    memcpy(out, d, patch->dim * sizeof(double));
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_patch_deriv(const kerf_patch *patch, double u, double v, double *out, kerf_report *report)
{
    KERF_BEGIN(report);
    KERF_TRY(kerf__surf_check_patch(patch, 1, report));
    KERF_TRY(kerf__check_param(u, 0.0, 1.0, 2, 0, report));
    KERF_TRY(kerf__check_param(v, 0.0, 1.0, 3, 0, report));
    KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    kerf__surf_patch_d2(patch, u, v, out);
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
    KERF_TRY(kerf__surf_check_patch(patch, 1, report));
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
    hd = kerf__surf_pack_patch(patch, h);
    deg = dir == 0 ? m : n;
    lines = dir == 0 ? n + 1 : m + 1;
    cnt = (m + 1) * (n + 1);
    for (line = 0; line < lines; ++line) {
        gather(h, m, n, hd, dir, line, row);
        kerf__split_rows(deg, hd, row, t, l, r);
        scatter(lo, m, n, hd, dir, line, l);
        scatter(hi, m, n, hd, dir, line, r);
    }
    kerf__surf_unpack_patch(cnt, patch->dim, patch->weights != NULL, lo, lo_points, lo_weights);
    kerf__surf_unpack_patch(cnt, patch->dim, patch->weights != NULL, hi, hi_points, hi_weights);
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_patch_elevate(const kerf_patch *patch, size_t ru, size_t rv, double *out_points,
                               double *out_weights, kerf_report *report)
{
    double h[KERF_PATCH_MAX * KERF_HDIM], g[KERF_PATCH_MAX * KERF_HDIM], o[KERF_PATCH_MAX * KERF_HDIM];
    double row[KERF_SEG_DOUBLES], e[KERF_SEG_DOUBLES];
    size_t m, n, hd, line, M, Nn;
    KERF_BEGIN(report);
    KERF_TRY(kerf__surf_check_patch(patch, 1, report));
    m = patch->degree_u;
    n = patch->degree_v;
    if (m + ru > KERF_MAX_DEGREE || n + rv > KERF_MAX_DEGREE)
        return kerf__fail(report, KERF_ERR_INVALID, 2, -1, "elevated degrees (%zu, %zu) exceed %d", m + ru, n + rv,
                          KERF_MAX_DEGREE);
    KERF_TRY(kerf__check_ptr(out_points, 4, "out_points", report));
    if (patch->weights) KERF_TRY(kerf__check_ptr(out_weights, 5, "out_weights", report));
    hd = kerf__surf_pack_patch(patch, h);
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
    kerf__surf_unpack_patch((M + 1) * (Nn + 1), patch->dim, patch->weights != NULL, o, out_points, out_weights);
    return kerf__done(report, KERF_OK);
}

/* ---- differential geometry ------------------------------------------------------ */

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
int kerf__surf_frame_at(const kerf_patch *p, double u, double v, kerf_surface_frame *f, double *nu, double *nv)
{
    double D[18], c[3], len, det;
    int q;
    kerf__surf_patch_d2(p, u, v, D);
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
    KERF_TRY(kerf__surf_check_patch(patch, 1, report));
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
    if (kerf__surf_frame_at(patch, u, v, out, NULL, NULL) != 0)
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
    if (kerf__surf_frame_at(patch, u, v, &f, nu, nv) != 0)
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
    if (kerf__surf_frame_at(p, u, v, &f, NULL, NULL) != 0) return HUGE_VAL;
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
    kerf__surf_patch_d2(p, u, v, D);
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
    KERF_TRY(kerf__surf_check_patch(patch, 1, report));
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

