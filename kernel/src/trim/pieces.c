/*
 * trim/pieces.c - the pieces the stages hand on: a raw or kept piece
 * (tpiece), its lists with their pools of control points, the join shapes'
 * list, and the small geometry every stage asks of a piece.
 *
 * Gives raw.c, cut.c, classify.c and chain.c their common currency
 * (trimming.md, "Pieces").
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "trim_internal.h"

/* Doubles per storage block (more for a piece that needs more). */
#define PIECE_BLOCK 8192

/* Room for one more element in the array *p of count elements (capacity
 * *cap, doubled from `first`); nonzero when out of memory. */
int kerf__trim_room_for_one(const kerf_allocator *a, void **p, size_t count, size_t *cap, size_t elem, size_t first)
{
    void *np;
    size_t nc;
    if (count < *cap) return 0;
    nc = *cap ? 2 * *cap : first;
    np = kerf__enlarge(a, *p, count, nc, elem);
    if (!np) return -1;
    *p = np;
    *cap = nc;
    return 0;
}

int kerf__trim_jlist_push(jlist *l, const jshape *j)
{
    void *p = l->s;
    int r = kerf__trim_room_for_one(l->alloc, &p, l->count, &l->cap, sizeof *j, 16);
    l->s = (jshape *)p;
    if (r) return -1;
    l->s[l->count++] = *j;
    return 0;
}

/* Whether all control points of p lie within eps of its first one (a
 * degenerate piece, e.g. an arc offset onto its centre). */
int kerf__trim_degenerate(const tpiece *p, double eps)
{
    size_t k;
    for (k = 1; k <= p->degree; ++k)
        if (hypot(p->pts[2 * k] - p->pts[0], p->pts[2 * k + 1] - p->pts[1]) > eps) return 0;
    return 1;
}

/* Start building a piece in buf (PIECE_BUF doubles): all fields zero. */
void kerf__trim_piece_init(tpiece *p, double *buf)
{
    memset(p, 0, sizeof *p);
    p->pts = buf;
    p->w = buf + 2 * (KERF_MAX_DEGREE + 1);
}

/* A copy of p at the end of l, its points and weights in l's pool. */
int kerf__trim_plist_push(plist *l, const tpiece *p)
{
    void *q = l->p;
    size_t n = p->degree + 1, need = 3 * n;
    tblock *b = l->pool;
    tpiece *e;
    int r = kerf__trim_room_for_one(l->alloc, &q, l->count, &l->cap, sizeof *p, 64);
    l->p = (tpiece *)q;
    if (r) return -1;
    if (!b || b->cap - b->used < need) {
        size_t cap = need > PIECE_BLOCK ? need : PIECE_BLOCK;
        b = (tblock *)kerf__alloc(l->alloc, offsetof(tblock, v) + cap * sizeof(double));
        if (!b) return -1;
        b->next = l->pool;
        b->used = 0;
        b->cap = cap;
        l->pool = b;
    }
    e = &l->p[l->count++];
    *e = *p;
    e->pts = b->v + b->used;
    e->w = e->pts + 2 * n;
    b->used += need;
    memcpy(e->pts, p->pts, 2 * n * sizeof(double));
    memcpy(e->w, p->w, n * sizeof(double));
    return 0;
}

/* Free l's pieces and their storage. */
void kerf__trim_plist_free(plist *l)
{
    while (l->pool) {
        tblock *b = l->pool;
        l->pool = b->next;
        kerf__free(l->alloc, b);
    }
    kerf__free(l->alloc, l->p);
    l->p = NULL;
    l->count = l->cap = 0;
}

kerf_bezier kerf__trim_pview(const tpiece *p)
{
    kerf_bezier b;
    b.degree = p->degree;
    b.dim = 2;
    b.points = p->pts;
    b.weights = p->rational ? p->w : NULL;
    return b;
}

void kerf__trim_pbox(tpiece *p)
{
    kerf_bezier b = kerf__trim_pview(p);
    kerf_bezier_bbox_hull(&b, p->box, p->box + 2, NULL);
}

void kerf__trim_from_bezier(const kerf_bezier *b, tpiece *p, double *buf)
{
    size_t k;
    kerf__trim_piece_init(p, buf);
    p->degree = b->degree;
    p->rational = b->weights != NULL;
    memcpy(p->pts, b->points, (b->degree + 1) * 2 * sizeof(double));
    for (k = 0; k <= b->degree; ++k) p->w[k] = b->weights ? b->weights[k] : 1.0;
    kerf__trim_pbox(p);
}

/* Unit tangent of segment s at u (end points: the limit direction). */
void kerf__trim_unit_tangent(const kerf_bezier *s, double u, double *t)
{
    double d[6], L;
    kerf_bezier_deriv(s, 1, u, d, NULL);
    L = hypot(d[2], d[3]);
    if (L == 0.0) {
        kerf_bezier_deriv(s, 2, u, d, NULL);
        L = hypot(d[4], d[5]);
        t[0] = d[4] / L;
        t[1] = d[5] / L;
        return;
    }
    t[0] = d[2] / L;
    t[1] = d[3] / L;
}

/* An end point of a piece: its end control point. */
void kerf__trim_pend(const tpiece *p, int last, double *x)
{
    const double *q = p->pts + (last ? 2 * p->degree : 0);
    x[0] = q[0];
    x[1] = q[1];
}

/* The acute angle (radians) between the tangents where piece a ends and b starts. */
/* The acute angle (0 to pi/2) between the lines of directions ta and tb. */
double kerf__trim_acute_angle(const double *ta, const double *tb)
{
    double turn = fabs(atan2(ta[0] * tb[1] - ta[1] * tb[0], ta[0] * tb[0] + ta[1] * tb[1]));
    return turn < KERF_PI - turn ? turn : KERF_PI - turn;
}

double kerf__trim_crossing_angle(const tpiece *a, const tpiece *b)
{
    kerf_bezier va = kerf__trim_pview(a), vb = kerf__trim_pview(b);
    double ta[2], tb[2];
    kerf__trim_unit_tangent(&va, 1.0, ta);
    kerf__trim_unit_tangent(&vb, 0.0, tb);
    return kerf__trim_acute_angle(ta, tb);
}

void kerf__trim_box_add(double *b, const double *pts, size_t count)
{
    size_t k;
    for (k = 0; k < count; ++k) {
        b[0] = fmin(b[0], pts[2 * k]);
        b[1] = fmin(b[1], pts[2 * k + 1]);
        b[2] = fmax(b[2], pts[2 * k]);
        b[3] = fmax(b[3], pts[2 * k + 1]);
    }
}

double kerf__trim_box_diag(const double *b)
{
    return b[2] >= b[0] ? hypot(b[2] - b[0], b[3] - b[1]) : 0.0;
}

/* The box of the control points of p grown by those of box b. */
void kerf__trim_grow_box(const tpiece *p, double *b)
{
    kerf__trim_box_add(b, p->pts, p->degree + 1);
}

int kerf__trim_within_box(const tpiece *p, const double *b0, double tiny)
{
    double b[4];
    memcpy(b, b0, sizeof b);
    kerf__trim_grow_box(p, b);
    return kerf__trim_box_diag(b) <= tiny;
}
