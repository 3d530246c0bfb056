/*
 * ridges.c - the ridges (cuspidal edges) of the offset: the points where
 * 1 - d k_i = 0 and the principal curvature is extreme along its line of
 * curvature, found on a grid and bisected.  Takes a patch and d; gives
 * kerf_patch_ridges.  docs/algorithms/offset-surfaces.md: "Ridges".
 */
#include "surface_internal.h"

#define KERF_RIDGE_BISECT 48
#define KERF_RIDGE_MAX_GRID 4096u

/* f = 1 + d k (which: 0 k_min, 1 k_max); NaN where there is no normal. */
static double ridge_f(const kerf_patch *p, double d, int which, double u, double v)
{
    kerf_surface_frame f;
    if (kerf__surf_frame_at(p, u, v, &f, NULL, NULL) != 0) return NAN;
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
    KERF_TRY(kerf__surf_check_patch(patch, 1, report));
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
            if (kerf__surf_frame_at(patch, pts[k].u, pts[k].v, &fr, NULL, NULL) != 0) continue;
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

