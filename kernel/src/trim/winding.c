/*
 * trim/winding.c - winding numbers for crossing input loops: each piece
 * between crossings asked for the windings on its two sides (a ray across it,
 * the loops' segments in a box tree), and the fill rules' test of them.
 *
 * Gives union.c the sides of each piece (trimming.md, "Crossing input loops:
 * winding").
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "trim_internal.h"

int kerf__trim_cut_push(const kerf_allocator *a, cutlist *l, double t)
{
    void *p = l->t;
    int r = kerf__trim_room_for_one(a, &p, l->n, &l->cap, sizeof(double), 16);
    l->t = (double *)p;
    if (r) return -1;
    l->t[l->n++] = t;
    return 0;
}

/* The chain parameter range [*t0, *t1] of c. */
void kerf__trim_chain_range(const kerf_curve *c, double *t0, double *t1)
{
    kerf_bezier s;
    kerf_curve_segment(c, 0, &s, t0, NULL, NULL);
    kerf_curve_segment(c, kerf_curve_segment_count(c) - 1, &s, NULL, t1, NULL);
}

/* Whether chain parameter t of c is at a joint (within 1e-6 of its
 * segment's length in parameter): no tangent there, and a ray from there
 * runs along the joint's other segment. */
static int at_joint(const kerf_curve *c, double t)
{
    kerf_bezier s;
    double a = 0, b = 1;
    kerf_curve_segment(c, kerf__curve_locate(c, t), &s, &a, &b, NULL);
    return t - a < 1e-6 * (b - a) || b - t < 1e-6 * (b - a);
}

/* Point and unit tangent of closed chain c at chain parameter t. */
void kerf__trim_chain_frame(const kerf_curve *c, double t, double *p, double *tg)
{
    kerf_bezier s;
    t = kerf__chain_locate(c, t, &s);
    kerf__eval_point(&s, t, p);
    kerf__trim_unit_tangent(&s, t, tg);
}

/* Whether cuts a < b (chain parameters; b may pass the loop's end by up to
 * a period) of closed chain c are apart: by more than rounding in
 * parameter, and the piece between them reaching farther than r from its
 * start (at its middle or its end). */
int kerf__trim_cuts_apart(const kerf_curve *c, double a, double b, double period, double r)
{
    double t0, t1, p[2], q[2], tg[2], m = 0.5 * (a + b);
    if (!(b - a > 1e-12 * period)) return 0;
    kerf__trim_chain_range(c, &t0, &t1);
    kerf__trim_chain_frame(c, a, p, tg);
    kerf__trim_chain_frame(c, m > t1 ? m - period : m, q, tg);
    if (hypot(q[0] - p[0], q[1] - p[1]) > r) return 1;
    kerf__trim_chain_frame(c, b > t1 ? b - period : b, q, tg);
    return hypot(q[0] - p[0], q[1] - p[1]) > r;
}

/* Winding number of closed chain c about m (no closer than eps to it along
 * the ray), counted on the ray from m along the unit vector n: the roots of
 * the homogeneous y' (across the ray) of each segment in Bernstein form
 * where x' (along it) > eps, each +1 crossing upwards and -1 downwards.
 * *unsure is set where the ray passes within rounding of a segment's end or
 * touches a segment (the caller tries another ray).  tg (not NULL): the
 * passes of c through m (within eps) are counted, into pass[0] where c runs
 * along tg there and into pass[1] where it runs against it. */
static int seg_ray(const kerf_bezier *sp, const double *m, const double *n, double eps, int *unsure,
                   const double *tg, int *pass)
{
    const kerf_bezier s = *sp;
    double cy[KERF_MAX_DEGREE + 1], roots[2 * KERF_MAX_DEGREE + 2];
    size_t cnt = 0, k;
    int pos = 1, neg = 1, ahead = 0, w = 0;
    for (k = 0; k <= s.degree; ++k) {
        double dx = s.points[2 * k] - m[0], dy = s.points[2 * k + 1] - m[1];
        double x = dx * n[0] + dy * n[1], y = -dx * n[1] + dy * n[0];
        cy[k] = (s.weights ? s.weights[k] : 1.0) * y;
        pos = pos && cy[k] > 0;
        neg = neg && cy[k] < 0;
        ahead = ahead || x > eps;
    }
    if (pos || neg || (!ahead && !tg)) return 0; /* the convex hull misses the ray */
    if (kerf_bernstein_roots(s.degree, cy, 1e-13, roots, sizeof roots / sizeof roots[0], &cnt, NULL) != KERF_OK)
        return 0;
    for (k = 0; k < cnt; ++k) {
        double D[6], x, dy;
        kerf_bezier_deriv(&s, 1, roots[k], D, NULL);
        x = (D[0] - m[0]) * n[0] + (D[1] - m[1]) * n[1];
        dy = -D[2] * n[1] + D[3] * n[0];
        if (tg && fabs(x) <= eps) ++pass[D[2] * tg[0] + D[3] * tg[1] > 0 ? 0 : 1]; /* c passes through m */
        if (!(x > eps)) continue;
        if (roots[k] < 1e-9 || roots[k] > 1.0 - 1e-9 || fabs(dy) <= 1e-9 * hypot(D[2], D[3])) *unsure = 1;
        w += dy > 0 ? 1 : -1;
    }
    return w;
}

int kerf__trim_wind_index_build(wind_index *x, const kerf_region *region, double eps, const kerf_allocator *alloc)
{
    size_t i, k, n = 0, b = 0;
    double *boxes;
    memset(x, 0, sizeof *x);
    x->region = region;
    x->eps = eps;
    for (i = 0; i < region->count; ++i) n += kerf_curve_segment_count(region->loops[i]);
    boxes = (double *)kerf__alloc(alloc, (n ? n : 1) * 4 * sizeof(double));
    x->loop = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof(size_t));
    x->seg = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof(size_t));
    x->w = (int *)kerf__alloc(alloc, 3 * (region->count ? region->count : 1) * sizeof(int));
    x->pass = x->w ? x->w + (region->count ? region->count : 1) : NULL;
    x->touched = (size_t *)kerf__alloc(alloc, (region->count ? region->count : 1) * sizeof(size_t));
    x->seen = (unsigned char *)kerf__alloc(alloc, 2 * (region->count ? region->count : 1));
    x->near = x->seen ? x->seen + (region->count ? region->count : 1) : NULL;
    x->nears = (size_t *)kerf__alloc(alloc, (region->count ? region->count : 1) * sizeof(size_t));
    x->lbox = (double *)kerf__alloc(alloc, 4 * (region->count ? region->count : 1) * sizeof(double));
    x->ntouched = x->nnear = 0;
    x->loop_tree = NULL;
    if (x->w) memset(x->w, 0, 3 * (region->count ? region->count : 1) * sizeof(int));
    if (x->seen) memset(x->seen, 0, 2 * (region->count ? region->count : 1));
    if (x->lbox)
        for (i = 0; i < region->count; ++i) {
            x->lbox[4 * i] = x->lbox[4 * i + 1] = HUGE_VAL;
            x->lbox[4 * i + 2] = x->lbox[4 * i + 3] = -HUGE_VAL;
        }
    if (boxes && x->loop && x->seg && x->w && x->touched && x->seen && x->nears && x->lbox) {
        for (i = 0; i < region->count; ++i)
            for (k = 0; k < kerf_curve_segment_count(region->loops[i]); ++k, ++b) {
                kerf_bezier s;
                double *bx = boxes + 4 * b;
                size_t j;
                kerf_curve_segment(region->loops[i], k, &s, NULL, NULL, NULL);
                bx[0] = bx[2] = s.points[0];
                bx[1] = bx[3] = s.points[1];
                for (j = 1; j <= s.degree; ++j) {
                    bx[0] = fmin(bx[0], s.points[2 * j]);
                    bx[1] = fmin(bx[1], s.points[2 * j + 1]);
                    bx[2] = fmax(bx[2], s.points[2 * j]);
                    bx[3] = fmax(bx[3], s.points[2 * j + 1]);
                }
                kerf__box_grown(bx, 2.0 * eps, bx);
                x->loop[b] = i;
                x->seg[b] = k;
                x->lbox[4 * i] = fmin(x->lbox[4 * i], bx[0]);
                x->lbox[4 * i + 1] = fmin(x->lbox[4 * i + 1], bx[1]);
                x->lbox[4 * i + 2] = fmax(x->lbox[4 * i + 2], bx[2]);
                x->lbox[4 * i + 3] = fmax(x->lbox[4 * i + 3], bx[3]);
            }
        x->tree = kerf__boxtree_new(boxes, n, alloc);
        x->loop_tree = kerf__boxtree_new(x->lbox, region->count, alloc);
    }
    kerf__free(alloc, boxes);
    return x->tree && x->loop_tree ? 0 : -1;
}

void kerf__trim_wind_index_free(wind_index *x, const kerf_allocator *alloc)
{
    kerf__boxtree_free(x->tree);
    kerf__free(alloc, x->loop);
    kerf__free(alloc, x->seg);
    kerf__free(alloc, x->w);
    kerf__free(alloc, x->touched);
    kerf__free(alloc, x->seen);
    kerf__free(alloc, x->nears);
    kerf__free(alloc, x->lbox);
    kerf__boxtree_free(x->loop_tree);
}

/* Loop j among the query's touched loops. */
static void wind_touch(wind_index *x, size_t j)
{
    if (x->seen[j]) return;
    x->seen[j] = 1;
    x->touched[x->ntouched++] = j;
}

static int wind_hit(void *ctx, size_t b)
{
    wind_index *x = (wind_index *)ctx;
    size_t j = x->loop[b];
    kerf_bezier s;
    if (!x->near[j]) return 0; /* (its box does not hold m: it winds 0 about m) */
    kerf_curve_segment(x->region->loops[j], x->seg[b], &s, NULL, NULL, NULL);
    wind_touch(x, j);
    x->w[j] += seg_ray(&s, x->m, x->n, x->eps, &x->unsure, x->tg, x->pass + 2 * j);
    return 0;
}

/* Loop j's box holds the query's m: the ray must reach where it leaves
 * that box (it meets no segment of j beyond). */
static int wind_near(void *ctx, size_t j)
{
    wind_index *x = (wind_index *)ctx;
    const double *b = x->lbox + 4 * j;
    double t = HUGE_VAL;
    int k;
    x->near[j] = 1;
    x->nears[x->nnear++] = j;
    for (k = 0; k < 2; ++k) {
        if (x->n[k] > 0) t = fmin(t, (b[k + 2] - x->m[k]) / x->n[k]);
        if (x->n[k] < 0) t = fmin(t, (b[k] - x->m[k]) / x->n[k]);
    }
    if (t > x->tmax) x->tmax = t;
    return 0;
}

/* Zero the touched loops' entries of w and pass (and of wl, wr when given)
 * and forget them. */
static void wind_clear(wind_index *x, int *wl, int *wr)
{
    size_t k;
    for (k = 0; k < x->ntouched; ++k) {
        size_t j = x->touched[k];
        x->w[j] = x->pass[2 * j] = x->pass[2 * j + 1] = 0;
        if (wl) wl[j] = wr[j] = 0;
        x->seen[j] = 0;
    }
    x->ntouched = 0;
}

/* Every loop's winding number about m along the ray of direction n (ray_winding
 * for all loops at once, into x->w; the passes through m into x->pass). */
static void wind_all(wind_index *x, const double *m, const double *n, const double *tg)
{
    double pb[4];
    size_t k;
    wind_clear(x, NULL, NULL);
    x->m = m;
    x->n = n;
    x->tg = tg;
    x->unsure = 0;
    x->nnear = 0;
    x->tmax = 0.0;
    pb[0] = pb[2] = m[0];
    pb[1] = pb[3] = m[1];
    kerf__boxtree_query(x->loop_tree, pb, wind_near, x);
    if (x->nnear > 0) kerf__boxtree_ray(x->tree, m, n, -x->eps, x->tmax + x->eps, wind_hit, x);
    for (k = 0; k < x->nnear; ++k) x->near[x->nears[k]] = 0;
}

/* Whether a point is in the set, from the winding numbers w[j] of the
 * loops about it: by the roles, sum of role_j [w_j != 0] > 0, or (fs) in
 * some path's set by its rule. */
static int set_has(const int *role, const fillset *fs, const int *w, const size_t *loops, size_t n)
{
    /* (over the loops whose w may be nonzero: a path none of them is in
     * sums to 0, filled by neither rule) */
    size_t k;
    if (!fs) {
        int g = 0;
        for (k = 0; k < n; ++k) g += role[loops[k]] * (w[loops[k]] != 0);
        return g > 0;
    }
    for (k = 0; k < n; ++k) fs->sum[fs->fills[loops[k]].path] = 0;
    for (k = 0; k < n; ++k) fs->sum[fs->fills[loops[k]].path] += fs->sign[loops[k]] * w[loops[k]];
    for (k = 0; k < n; ++k) {
        size_t p = fs->fills[loops[k]].path;
        if (fs->rule[p] >= 0 && (fs->rule[p] == KERF_FILL_EVENODD ? fs->sum[p] % 2 != 0 : fs->sum[p] != 0)) return 1;
    }
    return 0;
}

/* Winding numbers of the region's loops just left (wl) and right (wr) of
 * the point p of loop i, whose tangent there is tg: counted from p along a
 * ray into the left, off the normal by an angle that symmetric input's
 * joints are unlikely to line up with (turned again when unsure).  Every
 * pass of a loop through p -- loop i's own, another loop's along a stretch
 * two loops share, loop i's again where it runs back along itself (a
 * triangle mesh's edges chained into one walk, each inner edge drawn both
 * ways) -- changes its winding by one from left to right: down where it
 * runs along tg, up where against it.
 * Returns 1 when a loop before i passes through p (the piece is that
 * loop's too). */
static int windings_at(wind_index *x, size_t i, const double *p, const double *tg, int *wl, int *wr)
{
    static const double turn[3] = { 0.3, -0.45, 0.7 };
    size_t k;
    int r, unsure = 1, shared = 0;
    for (r = 0; r < 3 && unsure; ++r) {
        double cs = cos(turn[r]), sn = sin(turn[r]), nv[2];
        nv[0] = -tg[1] * cs - tg[0] * sn; /* the left normal turned by turn[r] */
        nv[1] = tg[0] * cs - tg[1] * sn;
        wind_clear(x, wl, wr); /* (the previous query's entries of wl and wr too) */
        wind_all(x, p, nv, tg);
        wind_touch(x, i);
        unsure = x->unsure;
        shared = 0;
        for (k = 0; k < x->ntouched; ++k) {
            size_t j = x->touched[k];
            int *pass = x->pass + 2 * j;
            wl[j] = x->w[j];
            if (j == i && pass[0] == 0) pass[0] = 1; /* (its own piece runs along tg) */
            wr[j] = wl[j] - pass[0] + pass[1];
            if (j < i && pass[0] + pass[1] > 0) shared = 1;
        }
    }
    return shared;
}

/* On which sides of loop i's piece from chain parameter pa on for len
 * (past the loop's end: on from its start) the set is, *fl left and *fr
 * right: probed at the piece's middle, unless that is a joint (a symmetric
 * piece's often is), then off the middle.  Returns 0 when a loop before i
 * passes there too (the piece is that loop's as well, which stands for
 * it).  wind, windr: room for the loops' winding numbers. */
int kerf__trim_piece_sides(wind_index *wx, size_t i, double pa, double len, const int *role, const fillset *fs,
                           int *wind, int *windr, int *fl, int *fr)
{
    const kerf_region *region = wx->region;
    static const double probe[3] = { 0.5, 0.381966, 0.618034 };
    const kerf_curve *c = region->loops[i];
    double t0, t1, mid = 0.0, p[2], tg[2];
    int f;
    kerf__trim_chain_range(c, &t0, &t1);
    for (f = 0; f < 3; ++f) {
        mid = pa + probe[f] * len;
        if (mid > t1) mid -= t1 - t0;
        if (!at_joint(c, mid)) break;
    }
    kerf__trim_chain_frame(c, mid, p, tg);
    if (windings_at(wx, i, p, tg, wind, windr)) return 0;
    *fl = set_has(role, fs, wind, wx->touched, wx->ntouched);
    *fr = set_has(role, fs, windr, wx->touched, wx->ntouched);
    return 1;
}
