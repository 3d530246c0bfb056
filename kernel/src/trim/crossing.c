/*
 * trim/crossing.c - whether and where a region's closed loops cross
 * (loops_cross): a sweep over segment pairs whose boxes meet, joints told
 * from crossings, corners on insides and corners on corners.
 *
 * Gives offset.c and union.c the crossings (trimming.md, "Corners on
 * corners").
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "trim_internal.h"

/* A segment of the input for loops_cross: its box, view, loop and place. */
typedef struct {
    double box[4];
    kerf_bezier s;
    size_t loop, k; /* its loop, its place there */
    double t0, t1;  /* its chain parameters */
    double turn;    /* the sum of its control polygon's exterior angles (Lasser) */
} xseg;

/* Whether loop `loop` of the region, passing through X at the end `end`
 * (0: start, 1: end) of its segment k, crosses segment T there (X inside
 * T): the two segments of the loop meeting at X, a little before and after
 * it, lie on opposite sides of T's tangent at X. */
static int vertex_crosses(const kerf_region *region, size_t loop, size_t k, int end, const kerf_bezier *T,
                          const double *X)
{
    const kerf_curve *c = region->loops[loop];
    size_t n = kerf_curve_segment_count(c);
    kerf_bezier s1, s2;
    double t, D[4], p1[2], p2[2], side1, side2;
    kerf_curve_segment(c, end ? k : (k + n - 1) % n, &s1, NULL, NULL, NULL);
    kerf_curve_segment(c, end ? (k + 1) % n : k, &s2, NULL, NULL, NULL);
    if (kerf_bezier_nearest(T, X, &t, NULL, NULL, NULL) != KERF_OK) return 0;
    kerf_bezier_deriv(T, 1, t, D, NULL);
    kerf__eval_point(&s1, 1.0 - 1e-3, p1);
    kerf__eval_point(&s2, 1e-3, p2);
    side1 = D[2] * (p1[1] - X[1]) - D[3] * (p1[0] - X[0]);
    side2 = D[2] * (p2[1] - X[1]) - D[3] * (p2[0] - X[0]);
    return side1 * side2 < 0;
}

/* Where curves that overlap along a stretch are cut, so that the stretch
 * becomes a piece of both: the parameters inside `on` (more than 1e-9 from
 * its ends) where an end point of `other` lies on it within tol, into u;
 * returns how many (0-2). */
int kerf__trim_ends_on(const kerf_bezier *on, const kerf_bezier *other, double tol, double *u)
{
    int e, n = 0;
    for (e = 0; e < 2; ++e) {
        double t = 0.0, dist = HUGE_VAL;
        if (kerf_bezier_nearest(on, other->points + (e ? 2 * other->degree : 0), &t, NULL, &dist, NULL) != KERF_OK)
            continue;
        if (dist <= tol && t > 1e-9 && t < 1.0 - 1e-9) u[n++] = t;
    }
    return n;
}

/* The directions in which loop `loop` leaves its vertex v (where its
 * segment v starts) backwards (back) and forwards (fwd): towards points a
 * little way along its two segments there, as vertex_crosses takes them. */
static void vertex_rays(const kerf_region *region, size_t loop, size_t v, const double *X, double *back, double *fwd)
{
    const kerf_curve *c = region->loops[loop];
    size_t n = kerf_curve_segment_count(c);
    kerf_bezier s1, s2;
    double p[2];
    kerf_curve_segment(c, (v + n - 1) % n, &s1, NULL, NULL, NULL);
    kerf_curve_segment(c, v % n, &s2, NULL, NULL, NULL);
    kerf__eval_point(&s1, 1.0 - 1e-3, p);
    back[0] = p[0] - X[0];
    back[1] = p[1] - X[1];
    kerf__eval_point(&s2, 1e-3, p);
    fwd[0] = p[0] - X[0];
    fwd[1] = p[1] - X[1];
}

/* The angle from direction r0 counter-clockwise to r, in [0, 2 pi). */
static double ccw_angle(const double *r0, const double *r)
{
    double a = atan2(r0[0] * r[1] - r0[1] * r[0], r0[0] * r[0] + r0[1] * r[1]);
    return a < 0 ? a + 2.0 * KERF_PI : a;
}

/* Whether loops la and lb, both passing through X at a vertex (va of la,
 * vb of lb), cross there: around X the two directions of lb lie on
 * different sides of la's two (the four alternate), so lb goes from one
 * side of la to the other.  A direction of lb along one of la's (within
 * KERF_TRIM_RAY_SAME rad: the loops share a stretch or touch tangentially
 * there) is read as a contact. */
#define KERF_TRIM_RAY_SAME 1e-7
static int corners_cross(const kerf_region *region, size_t la, size_t va, size_t lb, size_t vb, const double *X)
{
    double ab[2], af[2], bb[2], bf[2], wedge, t[2];
    int k, in[2];
    vertex_rays(region, la, va, X, ab, af);
    vertex_rays(region, lb, vb, X, bb, bf);
    wedge = ccw_angle(af, ab); /* la's side from its forward direction round to its backward one */
    t[0] = ccw_angle(af, bb);
    t[1] = ccw_angle(af, bf);
    for (k = 0; k < 2; ++k) {
        if (t[k] < KERF_TRIM_RAY_SAME || t[k] > 2.0 * KERF_PI - KERF_TRIM_RAY_SAME ||
            fabs(t[k] - wedge) < KERF_TRIM_RAY_SAME)
            return 0;
        in[k] = t[k] < wedge;
    }
    return in[0] != in[1];
}

static int xing_push(const kerf_allocator *alloc, xinglist *l, size_t la, double ta, size_t lb, double tb)
{
    void *p = l->v;
    int r = kerf__trim_room_for_one(alloc, &p, l->n, &l->cap, sizeof *l->v, 16);
    l->v = (xing *)p;
    if (r) return -1;
    l->v[l->n].la = la;
    l->v[l->n].ta = ta;
    l->v[l->n].lb = lb;
    l->v[l->n].tb = tb;
    ++l->n;
    return 0;
}

/* A sort key: a segment's smallest x and its place (small, for qsort). */
typedef struct {
    double x;
    size_t i;
} xkey;

static int cmp_xkey(const void *x, const void *y)
{
    double a = ((const xkey *)x)->x, b = ((const xkey *)y)->x;
    return a < b ? -1 : (a > b ? 1 : 0);
}

/* The first crossing loops_cross finds, into the caller's outputs (each
 * may be NULL): the loops in order and the point; the outputs are cleared
 * after, so later crossings leave them alone. */
static void first_crossing(size_t **la, size_t **lb, double **at, size_t a, size_t b, const double *p)
{
    if (*la) **la = a < b ? a : b;
    if (*lb) **lb = a < b ? b : a;
    if (*at) memcpy(*at, p, 2 * sizeof(double));
    *la = *lb = NULL;
    *at = NULL;
}

/* The search of loops_cross, its state. */
#define KERF_XING_CAP 64
typedef struct {
    const kerf_region *region;
    double itol, jt, scale;
    const kerf_allocator *alloc;
    xseg *xs; /* the closed loops' segments, by smallest x */
    size_t n;
    kerf__isect_work *iw;
    kerf__boxtree *tree;
    size_t *near;
    kerf_intersection x[KERF_XING_CAP];
    size_t *la, *lb; /* the first crossing's outputs (NULL once given) */
    double *at;
    xinglist *all;
    int found, fail;
} xsearch;

/* Whether the sweep goes on: no failure, and no crossing yet or all of
 * them wanted. */
static int go_on(const xsearch *X) { return !X->fail && (!X->found || X->all); }

/* The closed loops' segments into X->xs sorted by smallest x, each with its
 * box, place and control polygon's turn (HUGE_VAL: it fails Lasser's
 * test); X->scale their largest extent.  Nonzero when out of memory. */
static int xsegs_sorted(xsearch *X)
{
    const kerf_region *region = X->region;
    size_t i, k, n = 0;
    xseg *raw;
    xkey *keys;
    for (i = 0; i < region->count; ++i)
        if (kerf_curve_is_closed(region->loops[i])) n += kerf_curve_segment_count(region->loops[i]);
    X->xs = (xseg *)kerf__alloc(X->alloc, (n ? n : 1) * sizeof *X->xs);
    raw = (xseg *)kerf__alloc(X->alloc, (n ? n : 1) * sizeof *raw);
    keys = (xkey *)kerf__alloc(X->alloc, (n ? n : 1) * sizeof *keys);
    if (!X->xs || !raw || !keys) {
        kerf__free(X->alloc, raw);
        kerf__free(X->alloc, keys);
        return -1;
    }
    for (i = 0, n = 0; i < region->count; ++i)
        for (k = 0; kerf_curve_is_closed(region->loops[i]) && k < kerf_curve_segment_count(region->loops[i]); ++k, ++n) {
            xseg *e = &raw[n];
            kerf_curve_segment(region->loops[i], k, &e->s, &e->t0, &e->t1, NULL);
            kerf_bezier_bbox_hull(&e->s, e->box, e->box + 2, NULL);
            e->loop = i;
            e->k = k;
            X->scale = fmax(X->scale, fmax(e->box[2] - e->box[0], e->box[3] - e->box[1]));
            keys[n].x = e->box[0];
            keys[n].i = n;
        }
    qsort(keys, n, sizeof *keys, cmp_xkey);
    for (k = 0; k < n; ++k) X->xs[k] = raw[keys[k].i];
    kerf__free(X->alloc, raw);
    kerf__free(X->alloc, keys);
    for (k = 0; k < n; ++k) {
        int simple = 1;
        kerf_bezier_lasser(&X->xs[k].s, &X->xs[k].turn, &simple, NULL);
        if (!simple) X->xs[k].turn = HUGE_VAL;
    }
    X->n = n;
    return 0;
}

/* Pairs of segments whose boxes meet, from a box tree (a sweep over x
 * compared every pair sharing an x-range: a column of stars).  Nonzero
 * when out of memory. */
static int xseg_tree(xsearch *X)
{
    size_t k, n = X->n;
    double *boxes = (double *)kerf__alloc(X->alloc, (n ? n : 1) * 4 * sizeof(double));
    X->near = (size_t *)kerf__alloc(X->alloc, (n ? n : 1) * sizeof(size_t));
    if (boxes && X->near) {
        for (k = 0; k < n; ++k) memcpy(boxes + 4 * k, X->xs[k].box, 4 * sizeof(double));
        X->tree = kerf__boxtree_new(boxes, n, X->alloc);
    }
    kerf__free(X->alloc, boxes);
    return X->tree ? 0 : -1;
}

/* A crossing of loops la (at ta) and lb (at tb) found at p. */
static void xing_found(xsearch *X, size_t la, double ta, size_t lb, double tb, const double *p)
{
    X->found = 1;
    first_crossing(&X->la, &X->lb, &X->at, la, lb, p);
    if (X->all && xing_push(X->alloc, X->all, la, ta, lb, tb)) X->fail = 1;
}

/* The crossings of segment A (failing Lasser's test) with itself. */
static void self_crossings(xsearch *X, const xseg *A)
{
    kerf_curve *one = NULL;
    size_t cnt = 0, k;
    double u0 = 0, u1 = 1;
    kerf_bezier view;
    kerf_status s1;
    if (kerf_curve_from_beziers(1, &A->s, 0, X->alloc, &one, NULL) != KERF_OK) {
        X->fail = 1;
        return;
    }
    s1 = kerf_curve_self_intersect(one, X->itol, X->alloc, X->x, KERF_XING_CAP, &cnt, NULL);
    kerf_curve_segment(one, 0, &view, &u0, &u1, NULL);
    if (s1 == KERF_ERR_NOMEM) X->fail = 1;
    if (s1 == KERF_OK)
        for (k = 0; k < cnt && k < KERF_XING_CAP && go_on(X); ++k)
            if (!X->x[k].tangential)
                xing_found(X, A->loop, A->t0 + (X->x[k].s - u0) / (u1 - u0) * (A->t1 - A->t0), A->loop,
                           A->t0 + (X->x[k].t - u0) / (u1 - u0) * (A->t1 - A->t0), X->x[k].point);
    kerf_curve_free(one);
}

/* The joint flags of A and B, segments of one loop (consecutive segments
 * only: a loop may pass through a vertex twice) into *joint; nonzero when
 * they cannot meet but there: two segments meeting at a joint whose
 * control polygons and the angle between them turn by less than pi in all
 * (a loop of a curve turns by more than pi, and a Bezier curve turns by no
 * more than its control polygon; a leg of length 0 has no direction). */
static int joint_only(const xsearch *X, const xseg *A, const xseg *B, int *joint)
{
    const double *a0 = A->s.points, *a1 = A->s.points + 2 * A->s.degree, *b0 = B->s.points,
                 *b1 = B->s.points + 2 * B->s.degree;
    size_t nk = kerf_curve_segment_count(X->region->loops[A->loop]);
    if ((A->k + 1) % nk == B->k && hypot(a1[0] - b0[0], a1[1] - b0[1]) <= X->jt) *joint |= 1;
    if ((B->k + 1) % nk == A->k && hypot(a0[0] - b1[0], a0[1] - b1[1]) <= X->jt) *joint |= 2;
    if (*joint == 1 || *joint == 2) {
        /* the legs at the joint: of the one that ends there, of the one that starts */
        const kerf_bezier *E = *joint == 1 ? &A->s : &B->s, *S = *joint == 1 ? &B->s : &A->s;
        const double *e1 = E->points + 2 * E->degree, *e0 = e1 - 2, *s0 = S->points, *s1 = s0 + 2;
        double u[2] = { e1[0] - e0[0], e1[1] - e0[1] }, v[2] = { s1[0] - s0[0], s1[1] - s0[1] };
        double turn = fabs(atan2(u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1]));
        return (u[0] != 0 || u[1] != 0) && (v[0] != 0 || v[1] != 0) && A->turn + B->turn + turn < 0.99 * KERF_PI;
    }
    return 0;
}

/* Overlapping stretches of two loops: their offsets along it lie inside
 * the set they fill (shapes drawn abutting, a slot on the border), so the
 * region is offset as their union, as for a crossing; collecting, each is
 * cut at its ends and where the other ends on it, so that the shared
 * stretch is a piece of both (input_union). */
static void overlap_cuts(xsearch *X, const xseg *A, const xseg *B)
{
    int k2, e2;
    if (!X->found) {
        /* (one loop too: a mesh's edges chained into one walk run back
         * along themselves) */
        X->found = 1;
        first_crossing(&X->la, &X->lb, &X->at, A->loop, B->loop, A->s.points);
    }
    for (k2 = 0; k2 < 2 && X->all && !X->fail; ++k2) {
        const xseg *on = k2 ? B : A, *other = k2 ? A : B;
        double u[2];
        int nu = kerf__trim_ends_on(&on->s, &other->s, X->jt, u);
        if (xing_push(X->alloc, X->all, on->loop, on->t0, on->loop, on->t0) ||
            xing_push(X->alloc, X->all, on->loop, on->t1, on->loop, on->t1))
            X->fail = 1;
        for (e2 = 0; e2 < nu && !X->fail; ++e2) {
            double t = on->t0 + u[e2] * (on->t1 - on->t0);
            if (xing_push(X->alloc, X->all, on->loop, t, on->loop, t)) X->fail = 1;
        }
    }
}

/* Which end of s (0, 1) p lies within jt of, or -1. */
static int end_at(const kerf_bezier *s, const double *p, double jt)
{
    const double *e0 = s->points, *e1 = s->points + 2 * s->degree;
    return hypot(p[0] - e0[0], p[1] - e0[1]) <= jt ? 0 : hypot(p[0] - e1[0], p[1] - e1[1]) <= jt ? 1 : -1;
}

/* Whether hit k of A and B is a crossing: inside both; a corner on the
 * other's inside where the loop goes through (vertex_crosses), not only
 * touches; corners on corners crossing (corners_cross), not a joint (the
 * same vertex of one loop). */
static int hit_crosses(const xsearch *X, const xseg *A, const xseg *B, const double *p, int ea, int eb)
{
    const kerf_region *region = X->region;
    if (ea < 0 && eb < 0) return 1;
    if (ea < 0 || eb < 0) {
        const xseg *v = ea >= 0 ? A : B, *o = ea >= 0 ? B : A;
        return vertex_crosses(region, v->loop, v->k, ea >= 0 ? ea : eb, &o->s, p);
    } else {
        size_t na = kerf_curve_segment_count(region->loops[A->loop]);
        size_t nb = kerf_curve_segment_count(region->loops[B->loop]);
        size_t va = (A->k + (size_t)ea) % na, vb = (B->k + (size_t)eb) % nb;
        return (A->loop != B->loop || va != vb) && corners_cross(region, A->loop, va, B->loop, vb, p);
    }
}

/* The crossings of segments A and B (boxes within itol). */
static void pair_crossings(xsearch *X, const xseg *A, const xseg *B)
{
    int joint = 0;
    size_t got, k;
    if (A->loop == B->loop && joint_only(X, A, B, &joint)) return;
    got = kerf__intersect_pair(&A->s, &B->s, X->itol, joint, X->scale, X->iw, X->x, KERF_XING_CAP);
    if (got == (size_t)-1) {
        overlap_cuts(X, A, B);
        return;
    }
    for (k = 0; k < got && k < KERF_XING_CAP && go_on(X); ++k) {
        const double *p = X->x[k].point;
        int ea = end_at(&A->s, p, X->jt), eb = end_at(&B->s, p, X->jt);
        if (X->x[k].tangential || !hit_crosses(X, A, B, p, ea, eb)) continue;
        /* (at a vertex its exact parameter) */
        xing_found(X, A->loop, ea < 0 ? A->t0 + X->x[k].s * (A->t1 - A->t0) : ea ? A->t1 : A->t0, B->loop,
                   eb < 0 ? B->t0 + X->x[k].t * (B->t1 - B->t0) : eb ? B->t1 : B->t0, p);
    }
}

/* Whether the closed loops of the region cross, themselves or each other
 * (a non-tangential intersection, to itol): one sweep over all
 * segments' boxes sorted by smallest x; segments of one loop meeting at an
 * end point meet there at a joint, not a crossing (kerf__intersect_pair's
 * joint test); a segment failing Lasser's test is intersected with itself.
 * A corner on another segment's inside is a crossing where the loop goes
 * through (vertex_crosses), a contact where it only touches; so is a corner
 * on a corner (corners_cross).
 * Two segments meeting at a joint whose control polygons and the angle
 * between them turn by less than pi in all cannot meet again (a loop of a
 * curve turns by more than pi, and a Bezier curve turns by no more than its
 * control polygon): the star field's joints cost no intersection.
 * Open chains are left out.  1: they cross (the first crossing found: loops
 * *la <= *lb and the point at, each may be NULL), 0: not, -1: out of memory.
 * With `all` (not NULL) the sweep goes on after the first crossing and
 * appends every crossing to it (a crossing through a vertex may come more
 * than once, at the vertex's exact parameter), and where segments of two
 * loops overlap along a stretch, a cut of each where the other ends on it
 * (an entry of one loop, la == lb). */
int kerf__trim_loops_cross(const kerf_region *region, double itol, const kerf_allocator *alloc, size_t *la, size_t *lb,
                           double *at, xinglist *all)
{
    xsearch X;
    size_t a, c;
    memset(&X, 0, sizeof X);
    X.region = region;
    X.itol = itol;
    X.jt = KERF_TRIM_JOIN * itol;
    X.alloc = alloc;
    X.la = la;
    X.lb = lb;
    X.at = at;
    X.all = all;
    X.iw = kerf__isect_work_new(alloc);
    if (!X.iw || xsegs_sorted(&X)) {
        kerf__free(alloc, X.xs);
        kerf__isect_work_free(X.iw);
        return -1;
    }
    if (xseg_tree(&X)) X.fail = 1;
    for (a = 0; a < X.n && go_on(&X); ++a) {
        const xseg *A = &X.xs[a];
        double q[4];
        size_t nn;
        if (A->turn == HUGE_VAL) self_crossings(&X, A);
        /* (boxes apart by up to itol: segments within itol meet) */
        kerf__box_grown(A->box, itol, q);
        nn = kerf__boxtree_after(X.tree, q, a, X.near);
        for (c = 0; c < nn && go_on(&X); ++c) pair_crossings(&X, A, &X.xs[X.near[c]]);
    }
    kerf__free(alloc, X.xs);
    kerf__free(alloc, X.near);
    kerf__boxtree_free(X.tree);
    kerf__isect_work_free(X.iw);
    return X.fail ? -1 : X.found;
}
