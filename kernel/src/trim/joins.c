/*
 * trim/joins.c - the raw offset's corners and ends: round, miter and bevel
 * joins at the G0 corners of a loop, and the caps of an outline.
 *
 * Takes a corner (or an end) of the input and the offsets meeting there;
 * gives raw.c the join's pieces and, for miter and bevel joins, the convex
 * shape the classification tests (trimming.md, "Joins and caps").
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "trim_internal.h"

/* A join whose unit tangents' dot product is below this (a turn of over 154
 * degrees) has its side decided by how the two segments part at |d| from
 * the corner, curvature as well as angle (push_join); every other corner by
 * the sign of the turn alone, as before.  The curvature term matters only
 * where |d| (k_a + k_b) / 2 rivals sin(turn), which needs turns near 180
 * degrees: -0.9 (sin = 0.44) takes those in and leaves ordinary corners to
 * the rule that has always held for them.  An exact reversal (turn 0) needs
 * the curvature term: the cusp between two arcs of a letter B (test_trim:
 * "a cusp between two arcs is rounded ..."). */
#define KERF_TRIM_HAIRPIN (-0.9)

/* A straight piece P -> Q of the given kind. */
static int push_line(plist *l, const double *P, const double *Q, int kind)
{
    tpiece t;
    double buf[PIECE_BUF];
    kerf__trim_piece_init(&t, buf);
    t.degree = 1;
    t.pts[0] = P[0];
    t.pts[1] = P[1];
    t.pts[2] = Q[0];
    t.pts[3] = Q[1];
    t.w[0] = t.w[1] = 1;
    t.kind = kind;
    kerf__trim_pbox(&t);
    return kerf__trim_plist_push(l, &t);
}

/* The arc of radius R about C from angle a0 sweeping ang (signed, |ang| <
 * 4 pi / 3) as rational quadratics of at most 2 pi / 3 each, its ends
 * snapped to P and Q. */
int kerf__trim_push_arc(plist *l, const double *C, double R, double a0, double ang, const double *P,
                        const double *Q)
{
    int parts = fabs(ang) > 2.0 * KERF_PI / 3.0 ? 2 : 1, k;
    double step = ang / parts;
    tpiece t;
    double buf[PIECE_BUF];
    kerf__trim_piece_init(&t, buf);
    for (k = 0; k < parts; ++k) {
        double s0 = a0 + k * step, s1 = s0 + step, h = 0.5 * step, m = s0 + h;
        t.degree = 2;
        t.rational = 1;
        t.pts[0] = k == 0 ? P[0] : C[0] + R * cos(s0);
        t.pts[1] = k == 0 ? P[1] : C[1] + R * sin(s0);
        t.pts[2] = C[0] + R / cos(h) * cos(m);
        t.pts[3] = C[1] + R / cos(h) * sin(m);
        t.pts[4] = k == parts - 1 ? Q[0] : C[0] + R * cos(s1);
        t.pts[5] = k == parts - 1 ? Q[1] : C[1] + R * sin(s1);
        t.w[0] = 1;
        t.w[1] = cos(h);
        t.w[2] = 1;
        kerf__trim_pbox(&t);
        if (kerf__trim_plist_push(l, &t)) return -1;
    }
    return 0;
}

/* 1 + d k(t) of segment s (k signed, positive where s turns left), from
 * its point and derivatives D at t: the factor of the offset's speed,
 * negative where it runs backwards. */
static double factor_of(const double *D, double d)
{
    double v2 = D[2] * D[2] + D[3] * D[3];
    if (!(v2 > 0)) return 1.0;
    return 1.0 + d * (D[2] * D[5] - D[3] * D[4]) / (v2 * sqrt(v2));
}

/* ... at t of s, its point and derivatives into D (6 doubles). */
static double speed_factor_d(const kerf_bezier *s, double d, double t, double *D)
{
    kerf_bezier_deriv(s, 2, t, D, NULL);
    return factor_of(D, d);
}

double kerf__trim_speed_factor(const kerf_bezier *s, double d, double t)
{
    double D[6];
    return speed_factor_d(s, d, t, D);
}

/* Segments push_evolute gives an evolute: polynomial of degree 2..11
 * (evolute degree 3n - 3), rational of degree 2..6 (6n - 6). */
int kerf__trim_has_evolute(const kerf_bezier *s)
{
    if (s->degree < 2) return 0;
    return s->weights ? 6 * s->degree - 6 <= KERF_MAX_DEGREE : 3 * s->degree - 3 <= KERF_MAX_DEGREE;
}

/* Where s's offset by d runs backwards at t (1 + d k < 0): its centre of
 * curvature there into Z (on the normal at t, within |d| on the side of d:
 * where the evolute piece ends on the end normal or cap through s(t), which
 * is split there -- for a circular arc the point its end normals cross at);
 * 0 otherwise. */
static int back_centre(const kerf_bezier *s, double d, double t, double *Z)
{
    double D[6], v2, c;
    if (!(speed_factor_d(s, d, t, D) < 0)) return 0;
    v2 = D[2] * D[2] + D[3] * D[3];
    c = D[2] * D[5] - D[3] * D[4];
    Z[0] = D[0] - v2 * D[3] / c;
    Z[1] = D[1] + v2 * D[2] / c;
    return 1;
}

/* The straight pieces A -> Z -> B (A -> B when Z is NULL) of the given kind. */
static int push_split(plist *l, const double *A, const double *B, const double *Z, int kind)
{
    if (!Z) return push_line(l, A, B, kind);
    return push_line(l, A, Z, kind) || push_line(l, Z, B, kind) ? -1 : 0;
}

/* The polygon c[0..n-1] (n = 3, 4) into sh, counter-clockwise, with its box. */
static void shape_set(jshape *sh, const double *const *c, int n)
{
    double area = 0.0;
    int k, ccw;
    for (k = 0; k < n; ++k) area += c[k][0] * c[(k + 1) % n][1] - c[k][1] * c[(k + 1) % n][0];
    ccw = area > 0;
    sh->n = n;
    sh->box[0] = sh->box[1] = HUGE_VAL;
    sh->box[2] = sh->box[3] = -HUGE_VAL;
    for (k = 0; k < n; ++k) {
        const double *src = c[ccw ? k : (n - k) % n];
        sh->v[k][0] = src[0];
        sh->v[k][1] = src[1];
        sh->box[0] = fmin(sh->box[0], src[0]);
        sh->box[1] = fmin(sh->box[1], src[1]);
        sh->box[2] = fmax(sh->box[2], src[0]);
        sh->box[3] = fmax(sh->box[3], src[1]);
    }
}

/* The distance between the end points of s. */
static double chord(const kerf_bezier *s)
{
    const double *p = s->points, *q = s->points + 2 * s->degree;
    return hypot(q[0] - p[0], q[1] - p[1]);
}

/* A join at corner V from P (end of one offset) to Q (start of the next);
 * a miter or bevel also writes its shape's polygon into sh (sh->n = 0
 * otherwise) and pushes the end normals V -> P and Q -> V, split where the
 * segments before and after (a, b) have their centres of curvature on them
 * (back_centre). */
int kerf__trim_push_join(plist *l, const double *V, const double *P, const double *Q, const double *tP,
                         const double *tQ, double d, const kerf_trim_options *o, const kerf_bezier *a,
                         const kerf_bezier *b, jshape *sh)
{
    double Za[2], Zb[2];
    double u[2] = { P[0] - V[0], P[1] - V[1] }, v[2] = { Q[0] - V[0], Q[1] - V[1] };
    double ang = atan2(u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1]);
    double R = fabs(d), turn = tP[0] * tQ[1] - tP[1] * tQ[0];
    int outer = turn * d > 0;
    double X[2];
    sh->n = 0;
    if (hypot(P[0] - Q[0], P[1] - Q[1]) == 0.0) return 0;
    if (tP[0] * tQ[0] + tP[1] * tQ[1] < KERF_TRIM_HAIRPIN) {
        /* the chain turns back (a cusp of the boundary, a stroke's hairpin):
         * the two segments leave the corner side by side, and which side
         * of them the offset is on is decided by how they part near it, by
         * angle and by curvature:
         *   (b(s) - a(-s)) . n / s = -turn + s (k_a + k_b) / 2
         * (n the right-hand normal of the incoming tangent, a(-s) the point
         * s back along a), at s half the least of |d| and the two chords:
         * where the parting is decided, before segments that meet again
         * (a lens) come back together.  At an exact reversal turn is 0 and
         * has no sign; where the two also part by nothing (a straight
         * hairpin) the offset rounds the tip.  The arc then runs through
         * V + |d| tP. */
        kerf_frame fa, fb;
        double sep = -turn, ca = chord(a), cb = chord(b), at = 0.5 * fmin(R, fmin(ca, cb));
        if (kerf_bezier_frame(a, 1.0, &fa, NULL) == KERF_OK && kerf_bezier_frame(b, 0.0, &fb, NULL) == KERF_OK)
            sep += 0.5 * at * (fa.curvature + fb.curvature);
        outer = sep * d < 0 || sep == 0.0;
        if (outer && o->join == KERF_JOIN_ROUND) {
            double a0 = atan2(u[1], u[0]), sweep = atan2(v[1], v[0]) - a0, tip = atan2(tP[1], tP[0]) - a0;
            while (sweep <= 0.0) sweep += 2 * KERF_PI;
            while (tip < 0.0) tip += 2 * KERF_PI;
            if (tip > sweep) sweep -= 2 * KERF_PI; /* the other way round */
            return kerf__trim_push_arc(l, V, R, a0, sweep, P, Q);
        }
    }
    /* at an inner corner the raw offset's two sides cross: the straight
     * piece between them lies inside the offset region and is classified
     * like any raw piece (as a join against its corner it would survive at
     * corners that turn by a few degrees: its middle is nearer to the input
     * than |d| by |d| sin^2(ang / 2), nearer than the corner by less) */
    if (!outer) return push_line(l, P, Q, PIECE_OFFSET);
    /* round: an arc is at distance |d| from its corner: classified like any piece */
    if (o->join == KERF_JOIN_ROUND) return kerf__trim_push_arc(l, V, R, atan2(u[1], u[0]), ang, P, Q);
    sh->n = 3;
    if (o->join == KERF_JOIN_MITER) {
        double den = tP[0] * tQ[1] - tP[1] * tQ[0];
        if (fabs(den) > 1e-12) {
            double w2[2] = { Q[0] - P[0], Q[1] - P[1] }, s = (w2[0] * tQ[1] - w2[1] * tQ[0]) / den;
            X[0] = P[0] + s * tP[0];
            X[1] = P[1] + s * tP[1];
            if (s > 0 && hypot(X[0] - V[0], X[1] - V[1]) <= o->miter_limit * R) sh->n = 4;
        }
    }
    /* (beyond the miter limit: a bevel) */
    if (sh->n == 4 ? push_line(l, P, X, PIECE_JOIN) || push_line(l, X, Q, PIECE_JOIN)
                   : push_line(l, P, Q, PIECE_JOIN))
        return -1;
    if (push_split(l, V, P, back_centre(a, d, 1.0, Za) ? Za : NULL, PIECE_NORMAL) ||
        push_split(l, Q, V, back_centre(b, d, 0.0, Zb) ? Zb : NULL, PIECE_NORMAL))
        return -1;
    {
        const double *c[4];
        c[0] = V;
        c[1] = P;
        c[2] = sh->n == 4 ? X : Q;
        c[3] = Q;
        shape_set(sh, c, sh->n);
    }
    return 0;
}

/* End cap at point E (parameter te of segment s) of an open chain, from P
 * (end of one side's offset) to Q (start of the other side's), T the
 * chain's unit tangent pointing out of the chain at E, R = |d|.  A butt or
 * square cap replaces the disc about E, like a miter or bevel the disc about
 * its corner: sh receives its polygon (square: the rectangle beyond the end;
 * butt: none, sh->n = 0) and the caller marks the chain's end; the square
 * cap's end normals E -> P and Q -> E are pieces too, and the end normal
 * (the butt cap) is split at s's centre of curvature where it lies on it. */
static int push_cap(plist *l, const double *E, const double *P, const double *Q, const double *T, double R,
                    int cap, const kerf_bezier *s, double te, jshape *sh)
{
    double Z[2], *z = back_centre(s, R, te, Z) || back_centre(s, -R, te, Z) ? Z : NULL;
    int zp; /* Z on E -> P (else on E -> Q) */
    sh->n = 0;
    zp = z && hypot(Z[0] - P[0], Z[1] - P[1]) < hypot(Z[0] - Q[0], Z[1] - Q[1]);
    if (cap == KERF_CAP_ROUND) {
        /* two quarter arcs about E through E + R T */
        double M[2] = { E[0] + R * T[0], E[1] + R * T[1] };
        const double *from[2] = { P, M }, *to[2] = { M, Q };
        int k;
        for (k = 0; k < 2; ++k) {
            double a0 = atan2(from[k][1] - E[1], from[k][0] - E[0]), a1 = atan2(to[k][1] - E[1], to[k][0] - E[0]);
            double sweep = a1 - a0;
            while (sweep > KERF_PI) sweep -= 2 * KERF_PI;
            while (sweep < -KERF_PI) sweep += 2 * KERF_PI;
            if (kerf__trim_push_arc(l, E, R, a0, sweep, from[k], to[k]) != 0) return -1;
        }
        return 0;
    }
    if (cap == KERF_CAP_SQUARE) {
        double P2[2] = { P[0] + R * T[0], P[1] + R * T[1] }, Q2[2] = { Q[0] + R * T[0], Q[1] + R * T[1] };
        const double *c[4];
        c[0] = P;
        c[1] = P2;
        c[2] = Q2;
        c[3] = Q;
        shape_set(sh, c, 4);
        return push_line(l, P, P2, PIECE_JOIN) || push_line(l, P2, Q2, PIECE_JOIN) ||
                       push_line(l, Q2, Q, PIECE_JOIN) || push_split(l, E, P, zp ? z : NULL, PIECE_NORMAL) ||
                       push_split(l, Q, E, z && !zp ? z : NULL, PIECE_NORMAL)
                   ? -1
                   : 0;
    }
    return push_split(l, P, Q, z, PIECE_JOIN);
}

/* The cap at end point E of a stroked chain (push_cap), its pieces with the
 * input on their left; a butt or square cap's shape recorded with the
 * chain's end there (the end of segment seg: bit as in jshape.end).
 * Nonzero when out of memory. */
int kerf__trim_add_cap(plist *l, jlist *shapes, const double *E, const double *P, const double *Q, const double *T,
                       double R, int cap, const kerf_bezier *seg, unsigned bit)
{
    jshape sh;
    size_t first = l->count, k;
    if (push_cap(l, E, P, Q, T, R, cap, seg, bit == 1u ? 0.0 : 1.0, &sh)) return -1;
    for (k = first; k < l->count; ++k) l->p[k].side = 1;
    if (cap == KERF_CAP_ROUND) return 0;
    if (sh.n == 0) {
        /* butt: no polygon, only the end's disc gone */
        sh.box[0] = sh.box[1] = HUGE_VAL;
        sh.box[2] = sh.box[3] = -HUGE_VAL;
    }
    sh.seg[0] = seg->points;
    sh.end[0] = bit;
    sh.seg[1] = NULL;
    sh.end[1] = 0;
    if (kerf__trim_jlist_push(shapes, &sh)) return -1;
    return 0;
}
