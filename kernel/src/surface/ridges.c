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

/* The ridge search on an n x n grid: f (the ridge function at the grid
 * points, for one principal direction at a time), each edge's crossing
 * (eu, ev where has), the cells' segments, the edges' two segments (sa,
 * sb), and the points found so far. */
typedef struct {
    const kerf_patch *patch;
    double d;
    size_t n, nedges, nseg, npts, ptcap;
    double *f, *eu, *ev;
    int *has;
    long *sa, *sb;
    rseg *seg;
    kerf_ridge_point *pts;
    int32_t curve;
} rgrid;

#define FV(R, a, b) (R)->f[(a) * ((R)->n + 1) + (b)]

/* The ridge function of direction `which` at the grid points, and where it
 * changes sign along an edge, the crossing by bisection. */
static void ridge_crossings(rgrid *R, int which)
{
    size_t n = R->n, i, j;
    double h = 1.0 / (double)n;
    for (i = 0; i <= n; ++i)
        for (j = 0; j <= n; ++j) R->f[i * (n + 1) + j] = ridge_f(R->patch, R->d, which, i * h, j * h);
    for (i = 0; i < R->nedges; ++i) R->has[i] = 0;
    for (j = 0; j <= n; ++j)
        for (i = 0; i < n; ++i) {
            double a = FV(R, i, j), b = FV(R, i + 1, j);
            if (!isnan(a) && !isnan(b) && (a < 0) != (b < 0)) {
                long e = hedge(n, i, j);
                ridge_bisect(R->patch, R->d, which, i * h, j * h, a, (i + 1) * h, j * h, &R->eu[e], &R->ev[e]);
                R->has[e] = 1;
            }
        }
    for (i = 0; i <= n; ++i)
        for (j = 0; j < n; ++j) {
            double a = FV(R, i, j), b = FV(R, i, j + 1);
            if (!isnan(a) && !isnan(b) && (a < 0) != (b < 0)) {
                long e = vedge(n, i, j);
                ridge_bisect(R->patch, R->d, which, i * h, j * h, a, i * h, (j + 1) * h, &R->eu[e], &R->ev[e]);
                R->has[e] = 1;
            }
        }
}

/* Each cell's segments between its crossed edges (bottom, right, top,
 * left): one for two crossings, two for a saddle (the centre's sign
 * decides which corners connect). */
static void ridge_segments(rgrid *R, int which)
{
    size_t n = R->n, i, j;
    double h = 1.0 / (double)n;
    R->nseg = 0;
    for (i = 0; i < n; ++i)
        for (j = 0; j < n; ++j) {
            long e[4] = { hedge(n, i, j), vedge(n, i + 1, j), hedge(n, i, j + 1), vedge(n, i, j) };
            long c[4];
            int k, m = 0;
            for (k = 0; k < 4; ++k)
                if (R->has[e[k]]) c[m++] = e[k];
            if (m == 2) {
                R->seg[R->nseg].a = c[0];
                R->seg[R->nseg].b = c[1];
                R->seg[R->nseg++].used = 0;
            } else if (m == 4) {
                double fc = ridge_f(R->patch, R->d, which, (i + 0.5) * h, (j + 0.5) * h);
                int same = (fc < 0) == (FV(R, i, j) < 0);
                /* corner (i, j) lies between the bottom and left edges */
                R->seg[R->nseg].a = same ? e[0] : e[0];
                R->seg[R->nseg].b = same ? e[1] : e[3];
                R->seg[R->nseg++].used = 0;
                R->seg[R->nseg].a = same ? e[2] : e[1];
                R->seg[R->nseg].b = same ? e[3] : e[2];
                R->seg[R->nseg++].used = 0;
            }
        }
}

#undef FV

/* Append the crossing of edge `at` as a point of the current curve; 0 or
 * -1 out of memory. */
static int ridge_push(rgrid *R, long at, int which)
{
    if (R->npts == R->ptcap) {
        size_t nc = R->ptcap ? 2 * R->ptcap : 256;
        kerf_ridge_point *np = (kerf_ridge_point *)kerf__enlarge(NULL, R->pts, R->npts, nc, sizeof *np);
        if (!np) return -1;
        R->pts = np;
        R->ptcap = nc;
    }
    memset(&R->pts[R->npts], 0, sizeof R->pts[R->npts]);
    R->pts[R->npts].u = R->eu[at];
    R->pts[R->npts].v = R->ev[at];
    R->pts[R->npts].which = (int32_t)which;
    R->pts[R->npts].curve = R->curve;
    ++R->npts;
    return 0;
}

/* Link the segments into polylines through their shared edges (every
 * crossing edge touches at most two segments, its two cells'), each from
 * an open end, or anywhere on a loop.  0 or -1 out of memory. */
static int ridge_link(rgrid *R, int which)
{
    size_t i;
    for (i = 0; i < R->nedges; ++i) R->sa[i] = R->sb[i] = -1;
    for (i = 0; i < R->nseg; ++i) {
        long ends[2] = { R->seg[i].a, R->seg[i].b };
        int k;
        for (k = 0; k < 2; ++k) {
            if (R->sa[ends[k]] < 0)
                R->sa[ends[k]] = (long)i;
            else
                R->sb[ends[k]] = (long)i;
        }
    }
    for (i = 0; i < R->nseg; ++i) {
        size_t start = R->npts, k;
        long at, s0 = (long)i, cs;
        int closed = 0;
        if (R->seg[i].used) continue;
        /* find an open end: walk backwards from segment i through edge a */
        at = R->seg[i].a;
        cs = s0;
        for (;;) {
            long nxt = R->sa[at] == cs ? R->sb[at] : R->sa[at];
            if (nxt < 0) break; /* an open end at edge `at` */
            if (nxt == s0) {    /* around a closed loop */
                closed = 1;
                break;
            }
            cs = nxt;
            at = R->seg[cs].a == at ? R->seg[cs].b : R->seg[cs].a;
        }
        if (closed) at = R->seg[i].a; /* start anywhere on a loop */
        /* forward walk from edge `at` */
        for (;;) {
            long sg;
            if (ridge_push(R, at, which) != 0) return -1;
            sg = (R->sa[at] >= 0 && !R->seg[R->sa[at]].used)
                     ? R->sa[at]
                     : ((R->sb[at] >= 0 && !R->seg[R->sb[at]].used) ? R->sb[at] : -1);
            if (sg < 0) break;
            R->seg[sg].used = 1;
            at = R->seg[sg].a == at ? R->seg[sg].b : R->seg[sg].a;
            if (closed && at == R->seg[i].a) break; /* back at the start: not repeated */
        }
        for (k = start; k < R->npts; ++k) R->pts[k].closed = closed;
        ++R->curve;
    }
    return 0;
}

kerf_status kerf_patch_ridges(const kerf_patch *patch, double d, uint32_t grid, kerf_ridge_point *out,
                              size_t capacity, size_t *count, kerf_report *report)
{
    const kerf_allocator *al = NULL;
    size_t n, k;
    int which;
    rgrid R;
    kerf_status st = KERF_OK;
    KERF_BEGIN(report);
    KERF_TRY(kerf__surf_check_patch(patch, 1, report));
    if (patch->dim != 3) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "ridges need dim 3 (got %zu)", patch->dim);
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    if (grid > KERF_RIDGE_MAX_GRID)
        return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "grid %u exceeds %u", grid, KERF_RIDGE_MAX_GRID);
    KERF_TRY(kerf__check_ptr(count, 6, "count", report));
    if (capacity) KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    memset(&R, 0, sizeof R);
    R.patch = patch;
    R.d = d;
    n = R.n = grid ? grid : KERF_RIDGE_GRID_DEFAULT;
    R.nedges = 2 * n * (n + 1);
    R.f = (double *)kerf__alloc(al, (n + 1) * (n + 1) * sizeof(double));
    R.eu = (double *)kerf__alloc(al, R.nedges * sizeof(double));
    R.ev = (double *)kerf__alloc(al, R.nedges * sizeof(double));
    R.has = (int *)kerf__alloc(al, R.nedges * sizeof(int));
    R.seg = (rseg *)kerf__alloc(al, 2 * n * n * sizeof(rseg));
    R.sa = (long *)kerf__alloc(al, R.nedges * sizeof(long));
    R.sb = (long *)kerf__alloc(al, R.nedges * sizeof(long));
    if (!R.f || !R.eu || !R.ev || !R.has || !R.seg || !R.sa || !R.sb) goto nomem;
    for (which = 0; which < 2; ++which) {
        ridge_crossings(&R, which);
        ridge_segments(&R, which);
        if (ridge_link(&R, which) != 0) goto nomem;
    }
    /* points in space */
    for (k = 0; k < R.npts; ++k) {
        kerf_surface_frame fr;
        int q;
        if (kerf__surf_frame_at(patch, R.pts[k].u, R.pts[k].v, &fr, NULL, NULL) != 0) continue;
        for (q = 0; q < 3; ++q) {
            R.pts[k].point[q] = fr.point[q];
            R.pts[k].offset_point[q] = fr.point[q] + d * fr.normal[q];
        }
    }
    *count = R.npts;
    if (R.npts > capacity) {
        st = kerf__fail(report, KERF_ERR_BUFFER, 5, (long long)R.npts, "%zu ridge points do not fit in %zu", R.npts,
                        capacity);
        goto done;
    }
    if (R.npts) memcpy(out, R.pts, R.npts * sizeof *R.pts);
    st = kerf__done(report, KERF_OK);
    goto done;
nomem:
    st = kerf__fail(report, KERF_ERR_NOMEM, 1, -1, "out of memory");
done:
    kerf__free(al, R.f);
    kerf__free(al, R.eu);
    kerf__free(al, R.ev);
    kerf__free(al, R.has);
    kerf__free(al, R.seg);
    kerf__free(al, R.sa);
    kerf__free(al, R.sb);
    kerf__free(al, R.pts);
    return st;
}

