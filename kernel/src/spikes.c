/*
 * spikes.c - closed loops with their zero-width spikes folded away.
 *
 * A loop that runs out along a stretch and straight back along it bounds a
 * spike of no width: the closure of the loop's interior does not have it,
 * and the trimming cannot offset it (its two sides are one stretch with the
 * region on both; at its tip the tangent turns by exactly pi, a turn with no
 * side).  At a joint where the two segments fold back onto each other --
 * the shorter arm S lies within h of the longer arm L -- S is removed and L
 * is cut where it comes nearest S's far end Q, that end moved onto Q: the
 * chain stays continuous and no point of the region's closure moves by more
 * than h (docs/algorithms/trimming.md, "Zero-width spikes").
 */
#include <string.h>

#include "internal.h"

/* Joints whose unit tangents have a dot product above this are not tested
 * (a cheap pre-filter: arms within h of each other meet at nearly pi; -0.99
 * is 172 degrees, which lets through any fold with arms longer than 8 h). */
#define KERF_SPIKE_COS (-0.99)
/* Points of the shorter arm S tested against L: u = k / KERF_SPIKE_SAMPLES,
 * k = 1 .. KERF_SPIKE_SAMPLES (the far end included).  A lens of a line and
 * an arc has both ends of the line on the arc: the middle decides. */
#define KERF_SPIKE_SAMPLES 8

typedef struct {
    size_t degree;
    double *p, *w;      /* (degree + 1) * 2 points, degree + 1 weights or NULL */
    double a, b;        /* parameter range */
    size_t prev, next;  /* neighbours in the loop */
    int alive;
} arm;

typedef struct {
    arm *s;
    size_t n, alive;
} loop;

static kerf_bezier view(const arm *a)
{
    kerf_bezier b;
    b.degree = a->degree;
    b.dim = 2;
    b.points = a->p;
    b.weights = a->w;
    return b;
}

static void tangent(const arm *a, double u, double *t)
{
    kerf_bezier b = view(a);
    double d[4], L;
    kerf_bezier_deriv(&b, 1, u, d, NULL);
    L = hypot(d[2], d[3]);
    t[0] = L > 0.0 ? d[2] / L : 0.0;
    t[1] = L > 0.0 ? d[3] / L : 0.0;
}

static double polygon_length(const arm *a)
{
    double len = 0.0;
    size_t i;
    for (i = 0; i < a->degree; ++i) len += hypot(a->p[2 * i + 2] - a->p[2 * i], a->p[2 * i + 3] - a->p[2 * i + 1]);
    return len;
}

/* Whether every control point of a lies within h of its first. */
static int tiny(const arm *a, double h)
{
    size_t i;
    for (i = 1; i <= a->degree; ++i)
        if (hypot(a->p[2 * i] - a->p[0], a->p[2 * i + 1] - a->p[1]) > h) return 0;
    return 1;
}

static double distance_to(const arm *a, const double *q, double *t)
{
    kerf_bezier b = view(a);
    double dist = HUGE_VAL;
    if (kerf_bezier_nearest(&b, q, t, NULL, &dist, NULL) < 0) return HUGE_VAL;
    return dist;
}

/* Whether arm s (running from the joint when from_start, else into it)
 * lies within h of arm l: its sample points, the far end among them (a
 * straight s too: its ends near a curved l say nothing of its middle). */
static int arm_within(const arm *s, int from_start, const arm *l, double h)
{
    kerf_bezier b = view(s);
    size_t k, count = KERF_SPIKE_SAMPLES;
    for (k = 1; k <= count; ++k) {
        double u = (double)k / (double)count, q[2], t;
        kerf__eval_point(&b, from_start ? u : 1.0 - u, q);
        if (distance_to(l, q, &t) > h) return 0;
    }
    return 1;
}

/* Replace arm a by its part over [u0, u1]. */
static void cut(arm *a, double u0, double u1)
{
    kerf_bezier b = view(a);
    double p[(KERF_MAX_DEGREE + 1) * 2], w[KERF_MAX_DEGREE + 1];
    if (kerf_bezier_subsegment(&b, u0, u1, p, a->w ? w : NULL, NULL) != KERF_OK) return;
    memcpy(a->p, p, (a->degree + 1) * 2 * sizeof(double));
    if (a->w) memcpy(a->w, w, (a->degree + 1) * sizeof(double));
}

/* Collapse arm a onto point q. */
static void point_at(arm *a, const double *q)
{
    size_t i;
    for (i = 0; i <= a->degree; ++i) {
        a->p[2 * i] = q[0];
        a->p[2 * i + 1] = q[1];
    }
}

static void unlink_arm(loop *lp, size_t i)
{
    arm *a = &lp->s[i];
    lp->s[a->prev].next = a->next;
    lp->s[a->next].prev = a->prev;
    a->alive = 0;
    --lp->alive;
}

/* Fold the joint at the end of arm x if its two arms fold back onto each
 * other; returns the surviving arm's index, or (size_t)-1 when nothing was
 * folded. */
static size_t fold(loop *lp, size_t x, double h)
{
    size_t y = lp->s[x].next, keep;
    arm *A = &lp->s[x], *B = &lp->s[y];
    double ta[2], tb[2], t, *q;
    int s_is_b;
    if (y == x || lp->alive < 3) return (size_t)-1;
    tangent(A, 1.0, ta);
    tangent(B, 0.0, tb);
    if (ta[0] * tb[0] + ta[1] * tb[1] > KERF_SPIKE_COS) return (size_t)-1;
    s_is_b = polygon_length(B) <= polygon_length(A);
    if (s_is_b ? !arm_within(B, 1, A, h) : !arm_within(A, 0, B, h)) return (size_t)-1;
    if (s_is_b) {
        /* A runs on to the joint, B back along it to Q: A cut at Q's foot
         * (all of A when the foot is its start: A a point at Q) */
        q = B->p + 2 * B->degree;
        distance_to(A, q, &t);
        if (t > 0.0)
            cut(A, 0.0, t);
        else
            point_at(A, q);
        A->p[2 * A->degree] = q[0];
        A->p[2 * A->degree + 1] = q[1];
        A->b = B->b;
        unlink_arm(lp, y);
        keep = x;
    } else {
        q = A->p;
        distance_to(B, q, &t);
        if (t < 1.0)
            cut(B, t, 1.0);
        else
            point_at(B, q);
        B->p[0] = q[0];
        B->p[1] = q[1];
        B->a = A->a;
        unlink_arm(lp, x);
        keep = y;
    }
    if (tiny(&lp->s[keep], h) && lp->alive > 2) {
        /* the cut-down arm is a point: gone too, its neighbours joined */
        arm *k = &lp->s[keep];
        size_t p = k->prev, n = k->next;
        lp->s[n].p[0] = lp->s[p].p[2 * lp->s[p].degree];
        lp->s[n].p[1] = lp->s[p].p[2 * lp->s[p].degree + 1];
        lp->s[n].a = k->a;
        unlink_arm(lp, keep);
        keep = p;
    }
    return keep;
}

static int load(const kerf_curve *c, const kerf_allocator *alloc, loop *lp, double **pool)
{
    size_t i, total = 0, off = 0, n = kerf_curve_segment_count(c);
    for (i = 0; i < n; ++i) {
        kerf_bezier s;
        kerf_curve_segment(c, i, &s, NULL, NULL, NULL);
        total += (s.degree + 1) * 3;
    }
    lp->s = (arm *)kerf__alloc(alloc, n * sizeof(arm));
    *pool = (double *)kerf__alloc(alloc, total * sizeof(double));
    if (!lp->s || !*pool) return -1;
    lp->n = lp->alive = n;
    for (i = 0; i < n; ++i) {
        kerf_bezier s;
        arm *a = &lp->s[i];
        kerf_curve_segment(c, i, &s, &a->a, &a->b, NULL);
        a->degree = s.degree;
        a->p = *pool + off;
        off += (s.degree + 1) * 2;
        memcpy(a->p, s.points, (s.degree + 1) * 2 * sizeof(double));
        a->w = NULL;
        if (s.weights) {
            a->w = *pool + off;
            memcpy(a->w, s.weights, (s.degree + 1) * sizeof(double));
        }
        off += s.degree + 1;
        a->prev = (i + n - 1) % n;
        a->next = (i + 1) % n;
        a->alive = 1;
    }
    return 0;
}

static kerf_status emit(const loop *lp, size_t first, const kerf_allocator *alloc, kerf_curve **out)
{
    kerf_bezier *views = (kerf_bezier *)kerf__alloc(alloc, lp->alive * sizeof *views);
    double *par = (double *)kerf__alloc(alloc, (lp->alive + 1) * sizeof *par);
    size_t k, i = first;
    kerf_status st = KERF_ERR_NOMEM;
    if (views && par) {
        /* parameters from the first arm on, increasing (the loop may start
         * anywhere: each arm keeps its span's length) */
        double t = lp->s[first].a;
        for (k = 0; k < lp->alive; ++k, i = lp->s[i].next) {
            double len = lp->s[i].b - lp->s[i].a;
            views[k] = view(&lp->s[i]);
            par[k] = t;
            t += len > 0.0 ? len : 1.0;
        }
        par[lp->alive] = t;
        st = kerf_curve_from_beziers(lp->alive, views, 1, alloc, out, NULL);
        if (st >= 0) kerf__curve_set_params(*out, par);
    }
    kerf__free(alloc, views);
    kerf__free(alloc, par);
    return st;
}

kerf_status kerf__loop_unspiked(const kerf_curve *curve, double h, const kerf_allocator *alloc, kerf_curve **out,
                                int *flat)
{
    size_t n = kerf_curve_segment_count(curve), i, top = 0, folds = 0, first;
    loop lp;
    double *pool = NULL;
    size_t *stack = NULL;
    kerf_status st = KERF_OK;
    *out = NULL;
    *flat = 0;
    if (!kerf_curve_is_closed(curve) || kerf_curve_dim(curve) != 2 || n < 2) return KERF_OK;
    memset(&lp, 0, sizeof lp);
    if (load(curve, alloc, &lp, &pool) != 0) goto nomem;
    /* each fold removes an arm and pushes at most two joints: 3 n bounds it */
    stack = (size_t *)kerf__alloc(alloc, 3 * n * sizeof(size_t));
    if (!stack) goto nomem;
    for (i = 0; i < n; ++i) stack[top++] = n - 1 - i;
    while (top > 0) {
        size_t x = stack[--top], k;
        if (!lp.s[x].alive) continue;
        k = fold(&lp, x, h);
        if (k == (size_t)-1) continue;
        ++folds;
        stack[top++] = k;
        stack[top++] = lp.s[k].prev;
    }
    for (first = 0; !lp.s[first].alive; ++first) {}
    /* what is left may be a spike alone: the loop bounds nothing */
    if (lp.alive == 2) {
        const arm *a = &lp.s[first], *b = &lp.s[lp.s[first].next];
        if (polygon_length(b) <= polygon_length(a) ? arm_within(b, 1, a, h) : arm_within(a, 0, b, h)) {
            *flat = 1;
            folds = 0;
        }
    }
    if (folds > 0) st = emit(&lp, first, alloc, out);
    kerf__free(alloc, stack);
    kerf__free(alloc, lp.s);
    kerf__free(alloc, pool);
    return st;
nomem:
    kerf__free(alloc, stack);
    kerf__free(alloc, lp.s);
    kerf__free(alloc, pool);
    return KERF_ERR_NOMEM;
}
