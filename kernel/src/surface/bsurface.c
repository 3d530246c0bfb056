/*
 * bsurface.c - B-spline and NURBS surfaces: validation, Boehm conversion to
 * Bézier patches, knot insertion, de Boor evaluation, and owned surfaces
 * (kerf_surface).  Gives approx.c the net and span helpers and the B-spline
 * basis.  docs/algorithms/offset-surfaces.md: "Patches and surfaces".
 */
#include "surface_internal.h"

kerf_status kerf__surf_check_bsurf(const kerf_bspline_surface *s, int arg, kerf_report *r)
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

/* Boehm: insert t once into net (degree p). */
int kerf__surf_insert_once(const kerf_allocator *a, net_t *net, size_t p, double t)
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
            if (kerf__surf_insert_once(a, net, p, t) != 0) return -1;
            ++mlt;
        }
        /* next distinct knot within the domain */
        while (i <= net->count && net->knots[i] == t) ++i;
        if (i > net->count) break;
    }
    return 0;
}

/* Distinct span boundaries of the domain [knots[p], knots[count]]. */
size_t kerf__surf_spans(const double *knots, size_t p, size_t count, double *out)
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
    KERF_TRY(kerf__surf_check_bsurf(surface, 1, report));
    tmp = (double *)kerf__alloc(a, (surface->count_u + surface->count_v + 2) * sizeof(double));
    if (!tmp) return kerf__fail(report, KERF_ERR_NOMEM, 1, -1, "out of memory");
    nu = kerf__surf_spans(surface->knots_u, surface->degree_u, surface->count_u, tmp);
    nv = kerf__surf_spans(surface->knots_v, surface->degree_v, surface->count_v, tmp);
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
    KERF_TRY(kerf__surf_check_bsurf(surface, 1, report));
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
    nu = kerf__surf_spans(surface->knots_u, p, surface->count_u, su);
    nv = kerf__surf_spans(surface->knots_v, q, surface->count_v, sv);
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
                kerf__surf_unpack_patch(per, surface->dim, surface->weights != NULL, tr, out_points + idx * per * surface->dim,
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
    KERF_TRY(kerf__surf_check_bsurf(surface, 1, report));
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
        if (kerf__surf_insert_once(a, &N, p, t) != 0) goto nomem;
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

kerf_status kerf_bspline_surface_eval(const kerf_bspline_surface *surface, double u, double v, double *out,
                                      kerf_report *report)
{
    /* the (p+1)(q+1) basis functions that do not vanish at (u, v): no
     * conversion of the whole surface for one point */
    double Nu[KERF_MAX_DEGREE + 1], Nv[KERF_MAX_DEGREE + 1], acc[KERF_MAX_DIM] = { 0 }, wsum = 0.0;
    size_t su, sv, i, j, k, p, q;
    KERF_BEGIN(report);
    KERF_TRY(kerf__surf_check_bsurf(surface, 1, report));
    p = surface->degree_u;
    q = surface->degree_v;
    KERF_TRY(kerf__check_param(u, surface->knots_u[p], surface->knots_u[surface->count_u], 2, 0, report));
    KERF_TRY(kerf__check_param(v, surface->knots_v[q], surface->knots_v[surface->count_v], 3, 0, report));
    KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    su = kerf__surf_bs_basis(surface->knots_u, surface->count_u, p, u, Nu);
    sv = kerf__surf_bs_basis(surface->knots_v, surface->count_v, q, v, Nv);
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

/* ---- owned surfaces ---------------------------------------------------------------- */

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

kerf_surface *kerf__surf_surface_new(const kerf_allocator *a, size_t p, size_t q, size_t cu, size_t cv, int rational)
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

/* Basis N_{span-p..span}(t) of degree p on knots U (count + p + 1 values);
 * returns span (the NURBS book's BasisFuns). */
size_t kerf__surf_bs_basis(const double *U, size_t count, size_t p, double t, double *N)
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
