/*
 * selfx.c - the self-intersection curves of the offset (seed 002,
 * 13.25-13.46): Newton seeds from pairs of cells whose offset boxes overlap,
 * each curve traced both ways by predictor-corrector steps, point-type
 * curves (rank 2) traced as their pre-image; gives
 * kerf_patch_offset_self_intersect.  docs/algorithms/offset-surfaces.md:
 * "Self-intersections".
 */
#include "surface_internal.h"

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
    if (kerf__surf_frame_at(p, u, v, &f, nu, nv) != 0) return -1;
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
                if (kerf__surf_gn_step(Ou, Ov, F, &du, &dv) != 0) break;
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

/* The search's state: the patch and d, its steps and tolerance, the
 * points found (res), the two halves of the curve being traced, the point
 * of each point-type curve traced (iso), the hash of res, the curves so far. */
typedef struct {
    const kerf_patch *patch;
    double d, hmax, ftol, scale;
    sxlist res, fw, bw, iso;
    sxhash hash;
    int32_t curve;
} sxsearch;

/* Each grid cell's box about its corners' offset points, widened by half
 * its extent (the cell's offset bulges beyond its corners); *scale the
 * largest |coordinate| sum.  0, or -1 with the corner without a normal in
 * *bad_u, *bad_v. */
static int sx_cell_boxes(const kerf_patch *patch, double d, double (*box)[6], double *scale, double *bad_u,
                         double *bad_v)
{
    double corner[(KERF_SX_GRID + 1) * (KERF_SX_GRID + 1)][3];
    double h = 1.0 / KERF_SX_GRID;
    size_t i, j;
    for (i = 0; i <= KERF_SX_GRID; ++i)
        for (j = 0; j <= KERF_SX_GRID; ++j) {
            double Ou[3], Ov[3];
            if (offset_d1(patch, d, i * h, j * h, corner[i * (KERF_SX_GRID + 1) + j], Ou, Ov) != 0) {
                *bad_u = i * h;
                *bad_v = j * h;
                return -1;
            }
        }
    *scale = 0.0;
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
                *scale = fmax(*scale, fabs(bx[k]) + fabs(bx[3 + k]));
            }
        }
    return 0;
}

/* A point-type self-intersection at x: its pre-image curve traced, unless
 * its point is known (each traced one's point kept once in iso: every
 * point found was compared, each with an evaluation, for each such seed --
 * 12 s on a degenerate patch).  0 or -1 out of memory. */
static int sx_point_type(sxsearch *S, const double *x)
{
    double O[3], Ou[3], Ov[3];
    size_t q;
    offset_d1(S->patch, S->d, x[0], x[1], O, Ou, Ov);
    for (q = 0; q < S->iso.n; ++q) {
        double e[3];
        int m2;
        for (m2 = 0; m2 < 3; ++m2) e[m2] = O[m2] - S->iso.p[q].point[m2];
        if (sqrt(dot3(e, e)) < 1e-9 * (1.0 + S->scale)) return 0;
    }
    if (sx_push(&S->iso, x, O, S->curve) != 0) return -1;
    if (sx_trace_point(S->patch, S->d, x, S->hmax, S->ftol, &S->res, S->curve) != 0) return -1;
    ++S->curve;
    return 0;
}

/* The curve through seed x (converged, not known yet): traced both ways
 * and joined into res, the reversed backward half, the seed, the forward
 * half.  0 or -1 out of memory. */
static int sx_curve(sxsearch *S, const double *x)
{
    double F[3], J[12], O[3], Ou[3], Ov[3];
    size_t start, q;
    int closed = 0;
    if (sx_eval(S->patch, S->d, x, F, J) == 0 && sx_rank_deficient(J)) return sx_point_type(S, x);
    S->fw.n = S->bw.n = 0;
    if (sx_trace(S->patch, S->d, x, 1.0, S->hmax, S->ftol, &S->fw, S->curve, &closed) != 0) return -1;
    if (!closed && sx_trace(S->patch, S->d, x, -1.0, S->hmax, S->ftol, &S->bw, S->curve, &closed) != 0) return -1;
    start = S->res.n;
    for (q = S->bw.n; q-- > 0;)
        if (sx_push(&S->res, &S->bw.p[q].s, S->bw.p[q].point, S->curve) != 0) return -1;
    offset_d1(S->patch, S->d, x[0], x[1], O, Ou, Ov);
    if (sx_push(&S->res, x, O, S->curve) != 0) return -1;
    for (q = 0; q < S->fw.n; ++q)
        if (sx_push(&S->res, &S->fw.p[q].s, S->fw.p[q].point, S->curve) != 0) return -1;
    for (q = start; q < S->res.n; ++q) S->res.p[q].closed = closed;
    ++S->curve;
    return 0;
}

/* Newton from every pair of non-adjacent cells whose boxes overlap, and a
 * curve from each seed that converges to a new point (until the seeds or
 * the points run out: *seeds past KERF_SX_MAX_SEEDS, or res past
 * KERF_SX_MAX_TOTAL).  0 or -1 out of memory. */
static int sx_seeds(sxsearch *S, double (*box)[6], size_t *seeds)
{
    double h = 1.0 / KERF_SX_GRID;
    size_t a, b;
    for (a = 0; a < KERF_SX_GRID * KERF_SX_GRID && *seeds <= KERF_SX_MAX_SEEDS && S->res.n <= KERF_SX_MAX_TOTAL; ++a)
        for (b = a + 1; b < KERF_SX_GRID * KERF_SX_GRID && *seeds <= KERF_SX_MAX_SEEDS && S->res.n <= KERF_SX_MAX_TOTAL;
             ++b) {
            size_t ai = a / KERF_SX_GRID, aj = a % KERF_SX_GRID, bi = b / KERF_SX_GRID, bj = b % KERF_SX_GRID;
            const double *A = box[a], *B = box[b];
            double x[4];
            int seen;
            if ((ai > bi ? ai - bi : bi - ai) <= 1 && (aj > bj ? aj - bj : bj - aj) <= 1) continue;
            if (A[0] > B[3] || B[0] > A[3] || A[1] > B[4] || B[1] > A[4] || A[2] > B[5] || B[2] > A[5]) continue;
            x[0] = (ai + 0.5) * h;
            x[1] = (aj + 0.5) * h;
            x[2] = (bi + 0.5) * h;
            x[3] = (bj + 0.5) * h;
            if (++*seeds > KERF_SX_MAX_SEEDS) break;
            if (sx_newton(S->patch, S->d, x, S->ftol) != 0) continue;
            if (fabs(x[0] - x[2]) + fabs(x[1] - x[3]) < S->hmax) continue; /* the trivial solution */
            seen = sx_known(&S->res, &S->hash, x, 2.0 * S->hmax);
            if (seen < 0) return -1;
            if (!seen && sx_curve(S, x) != 0) return -1;
        }
    return 0;
}

kerf_status kerf_patch_offset_self_intersect(const kerf_patch *patch, double d, double step, kerf_selfx_point *out,
                                             size_t capacity, size_t *count, kerf_report *report)
{
    const kerf_allocator *al = NULL;
    double box[KERF_SX_GRID * KERF_SX_GRID][6], bu = 0, bv = 0;
    size_t seeds = 0;
    sxsearch S;
    kerf_status st = KERF_OK;
    KERF_BEGIN(report);
    KERF_TRY(kerf__surf_check_patch(patch, 1, report));
    if (patch->dim != 3) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "self-intersections need dim 3");
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    if (!(step == 0.0 || (step >= KERF_SX_MIN_STEP && step <= 0.25)))
        return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "step %g must be in [%g, 0.25] (0: default)", step,
                          KERF_SX_MIN_STEP);
    KERF_TRY(kerf__check_ptr(count, 6, "count", report));
    if (capacity) KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    memset(&S, 0, sizeof S);
    S.patch = patch;
    S.d = d;
    S.hmax = step > 0 ? step : 1.0 / 64.0;
    S.res.a = S.fw.a = S.bw.a = S.hash.a = S.iso.a = al;
    /* (cells at least 2 hmax wide, as sx_known's radius) */
    S.hash.g = (size_t)fmax(1.0, fmin((double)KERF_SX_HASH, floor(1.0 / (2.0 * S.hmax))));
    if (sx_cell_boxes(patch, d, box, &S.scale, &bu, &bv) != 0)
        return kerf__fail(report, KERF_ERR_DEGENERATE, 1, -1, "the patch has no normal at (%g, %g)", bu, bv);
    S.ftol = 1e-12 * (1.0 + S.scale);
    if (sx_seeds(&S, box, &seeds) != 0) {
        st = kerf__fail(report, KERF_ERR_NOMEM, 1, -1, "out of memory");
        goto done;
    }
    *count = S.res.n;
    if (S.res.n > capacity) {
        st = kerf__fail(report, KERF_ERR_BUFFER, 5, (long long)S.res.n, "%zu points do not fit in %zu", S.res.n,
                        capacity);
        goto done;
    }
    if (S.res.n) memcpy(out, S.res.p, S.res.n * sizeof *S.res.p);
    if (seeds > KERF_SX_MAX_SEEDS)
        st = kerf__fail(report, KERF_WARN_ILL_CONDITIONED, 1, (long long)KERF_SX_MAX_SEEDS,
                        "the offset's cells overlap nearly everywhere (a degenerate patch?): the search stopped "
                        "after %d seeds, and curves may be missing", KERF_SX_MAX_SEEDS);
    else if (S.res.n > KERF_SX_MAX_TOTAL)
        st = kerf__fail(report, KERF_WARN_ILL_CONDITIONED, 1, (long long)S.res.n,
                        "%zu points traced on %ld curves (a degenerate patch?): the search stopped, and curves may "
                        "be missing", S.res.n, (long)S.curve);
    else
        st = kerf__done(report, KERF_OK);
done:
    kerf__free(al, S.res.p);
    kerf__free(al, S.fw.p);
    kerf__free(al, S.bw.p);
    kerf__free(al, S.hash.next);
    kerf__free(al, S.iso.p);
    return st;
}

