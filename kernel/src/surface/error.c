/*
 * error.c - a B-spline surface evaluated through its patches (patchset), the
 * foot point of a point on a surface (foot3), and the approximation's error:
 * the distance between an approximating surface and the exact offset sheet,
 * both ways, between the samples too (offset_error).  Gives approx.c its
 * certificate and the mesh its distance's Newton step.
 * docs/algorithms/offset-surfaces.md: "Approximation of the offset" (the
 * error measure).
 */
#include "surface_internal.h"

void kerf__surf_ps_free(patchset *ps)
{
    kerf__free(ps->a, ps->pts);
    kerf__free(ps->a, ps->w);
    kerf__free(ps->a, ps->su);
    kerf__free(ps->a, ps->sv);
}

int kerf__surf_ps_init(patchset *ps, const kerf_bspline_surface *s, const kerf_allocator *a)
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
void kerf__surf_ps_d2(patchset *ps, double u, double v, double *D)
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
    kerf__surf_patch_d2(&ps->pv, uu, vv, D);
    for (k = 0; k < 3; ++k) {
        D[3 + k] /= hu;
        D[6 + k] /= hv;
        D[9 + k] /= hu * hu;
        D[12 + k] /= hu * hv;
        D[15 + k] /= hv * hv;
    }
}

void kerf__surf_patch_d2_fn(void *ctx, double u, double v, double *D) { kerf__surf_patch_d2((const kerf_patch *)ctx, u, v, D); }
static void ps_d2_fn(void *ctx, double u, double v, double *D) { kerf__surf_ps_d2((patchset *)ctx, u, v, D); }

/* Foot point of q on a surface by Newton from (u, v), kept in [0, 1]^2;
 * returns the distance. */
double kerf__surf_foot3(d2_fn f, void *ctx, const double *q, double u, double v)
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
int kerf__surf_prog_offset(d2_fn f, void *ctx, double d, double u, double v, double *o)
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
int kerf__surf_gn_step(const double *Xu, const double *Xv, const double *r, double *du, double *dv)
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
        if (kerf__surf_gn_step(Ou, Ov, r, &du, &dv) != 0) break;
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
    kerf__surf_ps_d2(ps, u, v, D);
    if (kerf__surf_prog_offset(pf, pctx, d, u, v, o) == 0) {
        double r[3];
        for (k = 0; k < 3; ++k) r[k] = D[k] - o[k];
        para = sqrt(dot3(r, r));
        e2 = kerf__surf_foot3(ps_d2_fn, ps, o, u, v);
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
kerf_status kerf__surf_offset_error(d2_fn pf, void *pctx, double d, const kerf_bspline_surface *approx,
                                uint32_t samples, const kerf_allocator *a, double *error)
{
    patchset ps;
    size_t i, j, nu, nv, nn, top[KERF_SURF_ERR_TOP], ntop = 0, cap, ridge_left;
    double worst = 0.0, *e, *g, topv[KERF_SURF_ERR_TOP], q[4], x, hu, hv;
    int rc = kerf__surf_ps_init(&ps, approx, a);
    if (rc != 0) {
        kerf__surf_ps_free(&ps);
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
        kerf__surf_ps_free(&ps);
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
    kerf__surf_ps_free(&ps);
    *error = KERF_SURF_ERR_SAFETY * worst;
    return KERF_OK;
}

kerf_status kerf_patch_offset_error(const kerf_patch *patch, double d, const kerf_bspline_surface *approx,
                                    uint32_t samples, double *error, kerf_report *report)
{
    kerf_status st;
    KERF_BEGIN(report);
    KERF_TRY(kerf__surf_check_patch(patch, 1, report));
    if (patch->dim != 3) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "offset errors need dim 3");
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    KERF_TRY(kerf__surf_check_bsurf(approx, 3, report));
    if (approx->dim != 3) return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "the approximation needs dim 3");
    if (samples < 1 || samples > 1000)
        return kerf__fail(report, KERF_ERR_INVALID, 4, -1, "samples %u must be in 1..1000", samples);
    KERF_TRY(kerf__check_ptr(error, 5, "error", report));
    st = kerf__surf_offset_error(kerf__surf_patch_d2_fn, (void *)patch, d, approx, samples, NULL, error);
    if (st < 0) return kerf__fail(report, st, 3, -1, "measuring the approximation failed");
    return kerf__done(report, KERF_OK);
}

