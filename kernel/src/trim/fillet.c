/*
 * trim/fillet.c - fillets: the corners trimming cut rounded with arcs of
 * radius kerf_trim_options.fillet (seed 000, "smoothen the cusps").
 *
 * Takes a chain's pieces at a corner; gives chain.c the shortened pieces and
 * the arc (trimming.md, "Fillets").
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "trim_internal.h"

typedef struct {
    kerf_bezier a, b;
    double rs; /* signed radius: + on the left of both pieces */
} fillet_ctx;

/* The centre offset o(s) = c(s) + rs n(s) (n the left normal) and
 * o'(s) = c'(s) (1 - rs k(s)); *g = 1 - rs k. */
static void centre_offset(const kerf_bezier *c, double rs, double s, double *o, double *o1, double *g)
{
    double D[6], v, k;
    kerf_bezier_deriv(c, 2, s, D, NULL);
    v = hypot(D[2], D[3]);
    k = v > 0 ? (D[2] * D[5] - D[3] * D[4]) / (v * v * v) : 0.0;
    *g = 1.0 - rs * k;
    o[0] = D[0] - rs * D[3] / v;
    o[1] = D[1] + rs * D[2] / v;
    o1[0] = D[2] * *g;
    o1[1] = D[3] * *g;
}

static int fillet_fn(void *ctx, const double *x, double *f, double *jac)
{
    const fillet_ctx *c = (const fillet_ctx *)ctx;
    double oa[2], ob[2], da[2], db[2], ga, gb;
    centre_offset(&c->a, c->rs, x[0], oa, da, &ga);
    centre_offset(&c->b, c->rs, x[1], ob, db, &gb);
    f[0] = oa[0] - ob[0];
    f[1] = oa[1] - ob[1];
    if (jac) {
        jac[0] = da[0];
        jac[1] = -db[0];
        jac[2] = da[1];
        jac[3] = -db[1];
    }
    return 0;
}

/* Chord length of a piece's control polygon (an upper bound of its length). */
static double plen(const tpiece *p)
{
    double L = 0.0;
    size_t k;
    for (k = 0; k < p->degree; ++k)
        L += hypot(p->pts[2 * k + 2] - p->pts[2 * k], p->pts[2 * k + 3] - p->pts[2 * k + 1]);
    return L;
}

/* The fillet circle of signed radius rs tangent to a (at x[0]) and b (at
 * x[1]), from x0.  Returns 0 when found with both tangent points inside the
 * pieces and the circle on the convex side of both (1 - rs k > 0); else a
 * mask of where the solution is stuck: 1 at a's start, 2 at a's end, 4 at
 * b's start, 8 at b's end; 16 when it failed otherwise. */
static int fillet_solve(const tpiece *a, const tpiece *b, double rs, const double *x0, double *x)
{
    fillet_ctx c;
    double lo[2] = { 0.0, 0.0 }, hi[2] = { 1.0, 1.0 }, oa[2], ob[2], da[2], db[2], ga, gb;
    kerf_newton_options no = KERF_NEWTON_OPTIONS_INIT;
    int stuck = 0;
    c.a = kerf__trim_pview(a);
    c.b = kerf__trim_pview(b);
    c.rs = rs;
    no.xtol = 1e-14;
    no.max_iterations = 60;
    x[0] = x0[0]; /* a failed solve writes nothing: judge it from the start */
    x[1] = x0[1];
    if (kerf_newton_solve(2, fillet_fn, &c, lo, hi, x0, &no, x, NULL) < 0) {
        /* no root in the box: say which side the best point leans to */
        if (x[0] <= 1e-9) stuck |= 1;
        if (x[1] >= 1.0 - 1e-9) stuck |= 8;
        return stuck ? stuck : 16;
    }
    if (x[0] <= 1e-9) stuck |= 1;
    if (x[0] >= 1.0 - 1e-9) stuck |= 2;
    if (x[1] <= 1e-9) stuck |= 4;
    if (x[1] >= 1.0 - 1e-9) stuck |= 8;
    centre_offset(&c.a, rs, x[0], oa, da, &ga);
    centre_offset(&c.b, rs, x[1], ob, db, &gb);
    if (!(hypot(oa[0] - ob[0], oa[1] - ob[1]) <= 1e-9 * fabs(rs))) stuck |= 16;
    if (!(ga > 0) || !(gb > 0)) stuck |= 16;
    return stuck;
}

/* The fillet's tangent pieces by trial: every pair of pieces within reach of
 * the corner (back from k and on from k + 1, never past a cut or a dropped
 * piece), each from three starts, nearest pairs first.  Returns 1 and sets
 * *ia, *ib, x when a circle is found. */
static int fillet_scan(tpiece **P, size_t len, int closed, size_t k, const unsigned char *drop, double rs,
                       size_t *ia, size_t *ib, double *x)
{
    static const double starts[3][2] = { { 0.5, 0.5 }, { 0.9, 0.1 }, { 0.1, 0.9 } };
    size_t back[64], fwd[64], nb = 0, nf = 0, i, j, s, a = k, b = (k + 1) % len;
    back[nb++] = a;
    while (nb < 64 && nb + 1 < len && (closed || a > 0) && !drop[(a + len - 1) % len] &&
           !P[(a + len - 1) % len]->cut_end && !P[a]->cut_start) {
        a = (a + len - 1) % len;
        back[nb++] = a;
    }
    fwd[nf++] = b;
    while (nf < 64 && nb + nf < len && (closed || b + 1 < len) && !drop[(b + 1) % len] && !P[b]->cut_end &&
           !P[(b + 1) % len]->cut_start) {
        b = (b + 1) % len;
        fwd[nf++] = b;
    }
    for (s = 0; s + 2 <= nb + nf; ++s)      /* s = i + j: nearest pairs first */
        for (i = 0; i < nb && i <= s; ++i) {
            j = s - i;
            if (j >= nf || back[i] == fwd[j]) continue;
            {
                size_t q;
                for (q = 0; q < 3; ++q)
                    if (fillet_solve(P[back[i]], P[fwd[j]], rs, starts[q], x) == 0) {
                        *ia = back[i];
                        *ib = fwd[j];
                        return 1;
                    }
            }
        }
    return 0;
}

/* Round the corner of a loop between positions k and k + 1 of its pieces
 * P[0..len) (closed: cyclic) with the circle of radius rho tangent to both
 * sides on the inside of the turn.  The tangent points may lie several
 * pieces away from the corner (never past another cut corner): the pieces
 * between them and the corner are marked in drop, the two touched pieces are
 * cut back to the tangent points, and the arc is pushed onto arcs, to follow
 * position *after.  Returns 1 when filleted, 0 when there is no corner (turn
 * below KERF_TRIM_CORNER) or no tangent circle touches the two sides (too
 * large for them, or beyond their radius of curvature), -1 out of memory. */
int kerf__trim_fillet_corner(tpiece **P, size_t len, int closed, size_t k, unsigned char *drop, double rho,
                             plist *arcs, size_t *after)
{
    double ta[2], tb[2], ang, L, x0[2], x[2], rs;
    size_t ia = k, ib = (k + 1) % len, steps, walked = 2;
    int attempt;
    {
        kerf_bezier va = kerf__trim_pview(P[k]), vb = kerf__trim_pview(P[(k + 1) % len]);
        kerf__trim_unit_tangent(&va, 1.0, ta);
        kerf__trim_unit_tangent(&vb, 0.0, tb);
    }
    ang = atan2(ta[0] * tb[1] - ta[1] * tb[0], ta[0] * tb[0] + ta[1] * tb[1]);
    if (fabs(ang) < KERF_TRIM_CORNER) return 0;
    rs = ang > 0 ? rho : -rho;
    /* first guess: the pieces holding the tangent points of the fillet of
     * the two tangent lines, at distance L from the corner */
    L = rho * tan(0.5 * fabs(ang));
    {
        double acc = plen(P[ia]);
        while (acc < L && walked < len && (closed || ia > 0) && !drop[(ia + len - 1) % len] &&
               !P[(ia + len - 1) % len]->cut_end && !P[ia]->cut_start) {
            ia = (ia + len - 1) % len;
            acc += plen(P[ia]);
            ++walked;
        }
        x0[0] = acc > L ? (acc - L) / plen(P[ia]) : 0.0;
        acc = plen(P[ib]);
        while (acc < L && walked < len && (closed || ib + 1 < len) && !drop[(ib + 1) % len] &&
               !P[ib]->cut_end && !P[(ib + 1) % len]->cut_start) {
            ib = (ib + 1) % len;
            acc += plen(P[ib]);
            ++walked;
        }
        x0[1] = acc > L ? 1.0 - (acc - L) / plen(P[ib]) : 1.0;
    }
    for (attempt = 0; attempt < 16 + 2 * (int)len; ++attempt) {
        int stuck = fillet_solve(P[ia], P[ib], rs, x0, x);
        if (!stuck) break;
        if (stuck & 16 && !(stuck & 15)) {
            /* Newton found nothing it can lean on: try the pieces within reach */
            if (!fillet_scan(P, len, closed, k, drop, rs, &ia, &ib, x)) return 0;
            break;
        }
        /* move the piece on a stuck side one step: away from the corner when
         * stuck at its far end, towards it when stuck at its near end */
        steps = 0;
        if ((stuck & 1) && walked < len && (closed || ia > 0) && !P[ia]->cut_start &&
            !P[(ia + len - 1) % len]->cut_end) {
            ia = (ia + len - 1) % len;
            ++walked;
            ++steps;
        } else if ((stuck & 2) && ia != k) {
            ia = (ia + 1) % len;
            --walked;
            ++steps;
        }
        if ((stuck & 8) && walked < len && (closed || ib + 1 < len) && !P[ib]->cut_end &&
            !P[(ib + 1) % len]->cut_start) {
            ib = (ib + 1) % len;
            ++walked;
            ++steps;
        } else if ((stuck & 4) && ib != (k + 1) % len) {
            ib = (ib + len - 1) % len;
            --walked;
            ++steps;
        }
        if (!steps) {
            if (!fillet_scan(P, len, closed, k, drop, rs, &ia, &ib, x)) return 0;
            break; /* the scan found the circle */
        }
        x0[0] = 0.5;
        x0[1] = 0.5;
    }
    if (attempt == 16 + 2 * (int)len && !fillet_scan(P, len, closed, k, drop, rs, &ia, &ib, x)) return 0;
    {
        /* cut the two pieces back to the tangent points, drop those between */
        kerf_bezier va = kerf__trim_pview(P[ia]), vb = kerf__trim_pview(P[ib]);
        double pa[(KERF_MAX_DEGREE + 1) * 2], pb[(KERF_MAX_DEGREE + 1) * 2], wa[KERF_MAX_DEGREE + 1],
            wb[KERF_MAX_DEGREE + 1], PA[2], PB[2], C[2], o1[2], g, a0, a1, sweep;
        size_t q;
        if (kerf_bezier_subsegment(&va, 0.0, x[0], pa, wa, NULL) != KERF_OK ||
            kerf_bezier_subsegment(&vb, x[1], 1.0, pb, wb, NULL) != KERF_OK)
            return 0;
        kerf__eval_point(&va, x[0], PA);
        kerf__eval_point(&vb, x[1], PB);
        centre_offset(&va, rs, x[0], C, o1, &g);
        a0 = atan2(PA[1] - C[1], PA[0] - C[0]);
        a1 = atan2(PB[1] - C[1], PB[0] - C[0]);
        sweep = a1 - a0; /* the arc turns with the corner */
        if (ang > 0 && sweep < 0) sweep += 2.0 * KERF_PI;
        if (ang < 0 && sweep > 0) sweep -= 2.0 * KERF_PI;
        if (kerf__trim_push_arc(arcs, C, rho, a0, sweep, PA, PB) != 0) return -1;
        memcpy(P[ia]->pts, pa, (P[ia]->degree + 1) * 2 * sizeof(double));
        memcpy(P[ib]->pts, pb, (P[ib]->degree + 1) * 2 * sizeof(double));
        for (q = 0; q <= P[ia]->degree; ++q) P[ia]->w[q] = P[ia]->rational ? wa[q] : 1.0;
        for (q = 0; q <= P[ib]->degree; ++q) P[ib]->w[q] = P[ib]->rational ? wb[q] : 1.0;
        kerf__trim_pbox(P[ia]);
        kerf__trim_pbox(P[ib]);
        for (q = (ia + 1) % len; q != ib; q = (q + 1) % len) drop[q] = 1;
        *after = ia;
    }
    return 1;
}
