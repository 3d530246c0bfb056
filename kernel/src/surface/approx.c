/*
 * approx.c - the offset approximated by a B-spline surface within tol: the
 * control-net method (seed 002 13.60) and least squares, refined level by
 * level until the error measure (error.c) meets tol, for a patch and for a
 * whole B-spline surface.  docs/algorithms/offset-surfaces.md:
 * "Approximation of the offset".
 */
#include "surface_internal.h"

/* The patch refined uniformly into n x n spans as one net (homogeneous,
 * rows along u) with knots; returns 0 or -1 (memory). */
static int uniform_net(const kerf_patch *patch, size_t n, const kerf_allocator *a, net_t *U, net_t *V)
{
    size_t p = patch->degree_u, q = patch->degree_v, hd = patch->dim + (patch->weights ? 1 : 0), i, j, k;
    double h[KERF_PATCH_MAX * KERF_HDIM];
    kerf__surf_pack_patch(patch, h);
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
            if (kerf__surf_insert_once(a, U, p, (double)k / (double)n) != 0) return -1;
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
            if (kerf__surf_insert_once(a, V, q, (double)k / (double)n) != 0) return -1;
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
            if (kerf__surf_frame_at(patch, greville(s->ku, s->p, i), greville(s->kv, s->q, j), &f, NULL, NULL) != 0) continue;
            for (k = 0; k < 3; ++k) s->pts[(i * cv + j) * 3 + k] = h[k] / w + d * f.normal[k];
        }
}

/* ---- the least-squares method ------------------------------------------------------ */

/* The least-squares bicubic with m x m control points: s must have room. */
static kerf_status lsq_fit(d2_fn pf, void *pctx, double d, size_t m, const kerf_allocator *a, kerf_surface *s)
{
    size_t kerf__surf_spans = m - 3, M = 4 * kerf__surf_spans + 8, i, j, k, c;
    double *A = NULL, *D = NULL, *X1 = NULL, *T = NULL, *Z = NULL, N[4];
    kerf_status st = KERF_OK;
    for (i = 0; i < m + 4; ++i) {
        double t = i < 4 ? 0.0 : (i >= m ? 1.0 : (double)(i - 3) / (double)kerf__surf_spans);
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
        size_t sp = kerf__surf_bs_basis(s->ku, m, 3, t, N);
        for (k = 0; k < 4; ++k) A[i * m + sp - 3 + k] = N[k];
    }
    /* exact offset points on the M x M grid: D[a][b*3 + k] */
    for (i = 0; i < M; ++i)
        for (j = 0; j < M; ++j) {
            if (kerf__surf_prog_offset(pf, pctx, d, (double)i / (double)(M - 1), (double)j / (double)(M - 1), D + i * M * 3 + j * 3) != 0) {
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
    KERF_TRY(kerf__surf_check_patch(patch, 1, report));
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
            s = kerf__surf_surface_new(alloc, patch->degree_u, patch->degree_v, U.count, V.count, patch->weights != NULL);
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
            s = kerf__surf_surface_new(alloc, 3, 3, m, m, 0);
            if (!s) {
                kerf_surface_free(best);
                return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
            }
            st = lsq_fit(kerf__surf_patch_d2_fn, (void *)patch, d, m, alloc, s);
            if (st < 0) {
                kerf_surface_free(s);
                kerf_surface_free(best);
                return kerf__fail(report, st, 1, -1, "the least-squares fit failed: %s", kerf_status_str(st));
            }
        }
        kerf_surface_view(s, &view, NULL);
        st = kerf__surf_offset_error(kerf__surf_patch_d2_fn, (void *)patch, d, &view, o.samples, alloc, &e);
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
    kerf__surf_ps_d2(&n->ps, n->u0 + a * hu, n->v0 + b * hv, D);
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
    KERF_TRY(kerf__surf_check_bsurf(surface, 1, report));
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
    rc = kerf__surf_ps_init(&ns.ps, surface, alloc);
    if (rc != 0) {
        kerf__surf_ps_free(&ns.ps);
        return kerf__fail(report, rc == -1 ? KERF_ERR_INVALID : KERF_ERR_NOMEM, 1, -1, "converting the surface failed");
    }
    ns.u0 = surface->knots_u[surface->degree_u];
    ns.u1 = surface->knots_u[surface->count_u];
    ns.v0 = surface->knots_v[surface->degree_v];
    ns.v1 = surface->knots_v[surface->count_v];
    for (level = 0; level <= o.max_level; ++level) {
        size_t m = ((size_t)1 << level) + 3;
        kerf_surface *s = kerf__surf_surface_new(alloc, 3, 3, m, m, 0);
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
                st = kerf__surf_offset_error(normsurf_d2, &ns, d, &view, o.samples, alloc, &e);
            }
        }
        if (st < 0) {
            kerf_surface_free(s);
            kerf_surface_free(best);
            kerf__surf_ps_free(&ns.ps);
            return kerf__fail(report, st, 1, -1, "approximating the offset failed: %s", kerf_status_str(st));
        }
        kerf_surface_free(best);
        best = s;
        err = e;
        if (e <= tol) break;
    }
    kerf__surf_ps_free(&ns.ps);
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

