/*
 * mesh_surface.c - the offset mesh of a whole B-spline surface: every patch
 * meshed on one grid (mesh.c) and cut against the whole surface, the
 * patches' vertices welded by position, pinches split and the creases zipped
 * across the patches; gives kerf_bspline_surface_offset_mesh.
 * docs/algorithms/offset-surfaces.md: "Several patches", "Zipping the
 * creases".
 */
#include "mesh_internal.h"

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
    size_t np = ps->nu * ps->nv, k, i, total = 0, capt, *base = NULL;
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
    base = (size_t *)kerf__alloc(a, (np + 1) * sizeof(size_t));
    mb.src = (long *)kerf__alloc(a, 1024 * sizeof(long));
    mb.uv = (double *)kerf__alloc(a, 1024 * 2 * sizeof(double));
    mb.xyz = (double *)kerf__alloc(a, 1024 * 3 * sizeof(double));
    if (!w.key || !w.val || !map || !base || !mb.src || !mb.uv || !mb.xyz) goto done;
    /* part k's vertices are base[k] .. base[k + 1] - 1 of them all (map, mb.src) */
    for (base[0] = 0, k = 0; k < np; ++k) base[k + 1] = base[k] + parts[k]->nv;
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
                if (kerf__surf_mb_room(&mb) != 0) goto done;
                j = (long)mb.nv++;
                memcpy(mb.xyz + 3 * j, p->xyz + 3 * i, 3 * sizeof(double));
                mb.uv[2 * j] = u0 + hu * p->uv[2 * i];
                mb.uv[2 * j + 1] = v0 + hv * p->uv[2 * i + 1];
                mb.src[j] = (long)(base[k] + i);
                w.val[slot] = j;
            }
            map[base[k] + i] = j;
        }
        for (i = 0; i < p->nt; ++i) {
            long t0 = map[base[k] + p->tri[3 * i]], t1 = map[base[k] + p->tri[3 * i + 1]];
            long t2 = map[base[k] + p->tri[3 * i + 2]];
            if (t0 == t1 || t1 == t2 || t2 == t0) continue;
            if (kerf__surf_mb_tri(&mb, t0, t1, t2) != 0) goto done;
        }
    }
    if (D && kerf__surf_split_pinched(&mb) != 0) goto done;
    m = kerf__surf_mesh_new(a, mb.nv);
    if (!m || !(m->cut = (unsigned char *)kerf__alloc(a, mb.nv ? mb.nv : 1))) goto done;
    for (i = 0; i < mb.nv; ++i) {
        /* the part of vertex src: the last base at or below it (binary search) */
        size_t s = (size_t)mb.src[i], lo_k = 0, hi_k = np, b;
        while (hi_k - lo_k > 1) {
            size_t mid = (lo_k + hi_k) / 2;
            if (base[mid] <= s)
                lo_k = mid;
            else
                hi_k = mid;
        }
        k = lo_k;
        b = base[k];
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
    if (D && kerf__surf_mesh_zip(m, D, d, tol, &capt) != 0) goto done;
    *out = m;
    m = NULL;
    st = KERF_OK;
done:
    kerf_mesh_free(m);
    kerf__surf_mb_free(&mb);
    kerf__free(a, w.key);
    kerf__free(a, w.val);
    kerf__free(a, map);
    kerf__free(a, base);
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
        st = kerf__surf_mesh_patch(P + k, d, tol, &og, a, NULL, 0, &m, &e, &g, &w);
        kerf_mesh_free(m);
        if (g > n) n = g;
    }
    og = *o;
    og.grid = (uint32_t)n;
    *err = 0.0;
    for (k = 0; k < np && st == KERF_OK; ++k) {
        size_t g;
        st = kerf__surf_mesh_patch(P + k, d, tol, &og, a, o->trim ? D : NULL, 0, parts + k, &e, &g, &w);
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
    KERF_TRY(kerf__surf_check_mesh_args(d, tol, options, out, &o, report));
    KERF_TRY(kerf__surf_check_bsurf(surface, 1, report));
    if (surface->dim != 3) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "offset meshes need dim 3");
    memset(&D, 0, sizeof D);
    if (kerf__surf_ps_init(&ps, surface, alloc) != 0) goto done;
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
    if (o.trim && kerf__surf_mdist_init(alloc, &D, P, np) != KERF_OK) goto done;
    st = mesh_parts(P, np, d, tol, &o, alloc, &D, parts, &err, &n, &warn);
    if (st == KERF_OK) st = mesh_merge(alloc, parts, &ps, o.trim ? &D : NULL, d, tol, out);
done:
    for (k = 0; parts && k < np; ++k) kerf_mesh_free(parts[k]);
    kerf__free(alloc, parts);
    kerf__free(alloc, P);
    kerf__surf_mdist_free(alloc, &D);
    kerf__surf_ps_free(&ps);
    return kerf__surf_mesh_done(st, err, n, tol, warn, report);
}

