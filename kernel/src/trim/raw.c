/*
 * trim/raw.c - step 2, the raw offset: every loop offset by kerf_curve_offset
 * within KERF_TRIM_RAW tol, as pieces with their joins; the outlines of open
 * chains with their caps; the cutters of chains offset on one side.
 *
 * Takes the region and the options; gives cut.c the raw pieces and the join
 * shapes (trimming.md, "Raw offset").
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "trim_internal.h"

enum { EVO_WANT = 1, EVO_G1_AFTER = 2 };

/* One loop's raw offset under construction (raw_loop). */
typedef struct {
    const kerf_curve *loop, *src;
    kerf_curve *off; /* the loop's offset */
    int reversed, closed;
    int shaped; /* this loop's joins or caps can make shapes (push_join, add_cap) */
    double d, tol;
    const kerf_trim_options *o;
    plist *l;
    jlist *shapes;
    /* per segment: EVO_WANT, next to a miter or bevel corner or a butt or
     * square end (it gets its evolute); EVO_G1_AFTER, G1 at its end joint */
    unsigned char *evo;
    size_t n, m, next; /* input segments, offset segments, the next offset segment */
} rawctx;

/* The offset segments of input segment `in` (parameters a..b) appended as
 * pieces (output segments are in order, grouped by input segment);
 * nonzero when out of memory. */
static int raw_pieces(rawctx *R, const kerf_bezier *in, double a, double b)
{
    while (R->next < R->m) {
        kerf_bezier s;
        double sa, sb;
        tpiece t;
        double buf[PIECE_BUF];
        kerf_curve_segment(R->off, R->next, &s, &sa, &sb, NULL);
        if (0.5 * (sa + sb) > b) break;
        kerf__trim_from_bezier(&s, &t, buf);
        /* (rational segments only: a circular arc's backward offset is the
         * outer edge of the fan of its normals, and an ellipse arc's can be
         * the band's edge between its evolute and the corner (the elliptic
         * crescent at d = 2.6); a polynomial one's band edge there is its
         * evolute piece; and only where joins or caps make shapes, the
         * flag's one use) */
        t.backward = R->shaped && in && in->weights && b > a &&
                     kerf__trim_speed_factor(in, R->d, (0.5 * (sa + sb) - a) / (b - a)) < 0;
        ++R->next;
        if (kerf__trim_degenerate(&t, 1e-3 * R->tol)) continue;
        if (kerf__trim_plist_push(R->l, &t)) return -1;
    }
    return 0;
}

/* The join after input segment i (`in`) to the next, unless G1 there, and
 * its shape; nonzero when out of memory. */
static int raw_join(rawctx *R, size_t i, const kerf_bezier *in)
{
    int32_t g = kerf__joint_continuity(R->loop, i, R->tol, 1e-9, KERF_G1, NULL);
    size_t j = (i + 1) % R->n, fi = R->next < R->m ? R->next : 0;
    kerf_bezier sj, last, first;
    double V[2], P[2], Q[2], tP[2], tQ[2];
    jshape sh;
    if (g >= KERF_G1) {
        R->evo[i] |= EVO_G1_AFTER;
        return 0;
    }
    kerf_curve_segment(R->loop, j, &sj, NULL, NULL, NULL);
    kerf__eval_point(in, 1.0, V);
    kerf__trim_unit_tangent(in, 1.0, tP);
    kerf__trim_unit_tangent(&sj, 0.0, tQ);
    if (R->next > 0) {
        kerf_curve_segment(R->off, R->next - 1, &last, NULL, NULL, NULL);
        kerf__eval_point(&last, 1.0, P);
    } else {
        /* no offset segment ends here yet (the first input segments'
         * offsets were too short to keep): the exact offset point, on the
         * right-hand normal */
        P[0] = V[0] + R->d * tP[1];
        P[1] = V[1] - R->d * tP[0];
    }
    kerf_curve_segment(R->off, fi, &first, NULL, NULL, NULL);
    kerf__eval_point(&first, 0.0, Q);
    if (kerf__trim_push_join(R->l, V, P, Q, tP, tQ, R->d, R->o, in, &sj, &sh)) return -1;
    if (sh.n > 0) {
        /* the corner ends segment i and starts segment j (in src's
         * direction the other way round when reversed) */
        kerf_bezier s0, s1;
        size_t n = R->n;
        kerf_curve_segment(R->src, R->reversed ? n - 1 - i : i, &s0, NULL, NULL, NULL);
        kerf_curve_segment(R->src, R->reversed ? n - 1 - j : j, &s1, NULL, NULL, NULL);
        sh.seg[0] = s0.points;
        sh.seg[1] = s1.points;
        sh.end[0] = R->reversed ? 1u : 2u;
        sh.end[1] = R->reversed ? 2u : 1u;
        if (R->shapes && kerf__trim_jlist_push(R->shapes, &sh)) return -1;
        R->evo[i] |= EVO_WANT;
        R->evo[j] |= EVO_WANT;
    }
    return 0;
}

/* A stretch where the offset turns back can run on across a G1 joint (an
 * ellipse's vertex between its quarter arcs): its evolute goes on along
 * the next segment, which gets one too. */
static void spread_evolutes(rawctx *R)
{
    size_t i, n = R->n;
    int changed = 1;
    while (changed) {
        changed = 0;
        for (i = 0; i < n && (i + 1 < n || R->closed); ++i) {
            size_t j = (i + 1) % n;
            kerf_bezier si, sj;
            if (!(R->evo[i] & EVO_G1_AFTER) || (R->evo[i] & EVO_WANT) == (R->evo[j] & EVO_WANT)) continue;
            kerf_curve_segment(R->loop, i, &si, NULL, NULL, NULL);
            kerf_curve_segment(R->loop, j, &sj, NULL, NULL, NULL);
            if (R->evo[i] & EVO_WANT ? kerf__trim_speed_factor(&si, R->d, 1.0) < 0
                                     : kerf__trim_speed_factor(&sj, R->d, 0.0) < 0) {
                R->evo[i] |= EVO_WANT;
                R->evo[j] |= EVO_WANT;
                changed = 1;
            }
        }
    }
}

/* The pieces of R->off with its joins, then the evolutes where the
 * wanted segments' offsets turn back; nonzero when out of memory. */
static int raw_build(rawctx *R)
{
    size_t i, n = R->n;
    for (i = 0; i < n; ++i) {
        double a, b;
        kerf_bezier in;
        kerf_curve_segment(R->loop, i, &in, &a, &b, NULL);
        if (raw_pieces(R, &in, a, b)) return -1;
        if ((i + 1 < n || R->closed) && raw_join(R, i, &in)) return -1;
    }
    if (raw_pieces(R, NULL, 0.0, HUGE_VAL)) return -1; /* (the rest: past the last input segment) */
    if (R->shaped) spread_evolutes(R);
    for (i = 0; i < n; ++i) {
        kerf_bezier s;
        if (!(R->evo[i] & EVO_WANT)) continue;
        kerf_curve_segment(R->loop, i, &s, NULL, NULL, NULL);
        if (kerf__trim_push_evolute(R->l, &s, R->d)) return -1;
    }
    return 0;
}

/* Raw offset of one loop with joins, appended to l; the shapes of its miter
 * and bevel joins appended to shapes (src: the region's loop, which is loop
 * or, reversed, loop's reversed copy -- the shapes name src's segments). */
static kerf_status raw_loop(const kerf_curve *loop, const kerf_curve *src, int reversed, double d, double tol,
                            double raw, const kerf_trim_options *o, const kerf_allocator *alloc, plist *l,
                            jlist *shapes, int *missed)
{
    kerf_offset_options oo = KERF_OFFSET_OPTIONS_INIT;
    kerf_report rep = KERF_REPORT_INIT;
    size_t i, first_piece = l->count;
    kerf_status st;
    rawctx R;
    memset(&R, 0, sizeof R);
    R.loop = loop;
    R.src = src;
    R.reversed = reversed;
    R.closed = kerf_curve_is_closed(loop);
    R.shaped = o->join != KERF_JOIN_ROUND || (!R.closed && o->outline && o->cap != KERF_CAP_ROUND);
    R.d = d;
    R.tol = tol;
    R.o = o;
    R.l = l;
    R.shapes = shapes;
    R.n = kerf_curve_segment_count(loop);
    oo.method = o->method;
    R.evo = (unsigned char *)kerf__alloc(alloc, R.n);
    if (!R.evo) return KERF_ERR_NOMEM;
    memset(R.evo, 0, R.n);
    if (!R.closed && o->outline && o->cap != KERF_CAP_ROUND) R.evo[0] = R.evo[R.n - 1] = EVO_WANT;
    st = kerf_curve_offset(loop, d, raw * tol, &oo, alloc, &R.off, &rep);
    if (st < 0) {
        kerf__free(alloc, R.evo);
        return st;
    }
    if (st > 0) *missed = 1;
    R.m = kerf_curve_segment_count(R.off);
    st = raw_build(&R) ? KERF_ERR_NOMEM : KERF_OK;
    if (st == KERF_OK)
        for (i = first_piece; i < l->count; ++i) l->p[i].side = d > 0 ? 1 : -1;
    kerf_curve_free(R.off);
    kerf__free(alloc, R.evo);
    return st;
}

static kerf_status loop_failed(trim_job *J, size_t i, kerf_status st)
{
    size_t name = loop_name(J->region, i);
    return kerf__fail(J->report, st, 1, (long long)name, "offsetting loop %zu failed: %s", name, kerf_status_str(st));
}

/* The cap at the chain end E with unit tangent T out of the chain, from
 * the side d's |d| points P to the other side's Q. */
static int outline_cap(trim_job *J, const double *E, const double *T, const kerf_bezier *s, unsigned end)
{
    double R = fabs(J->d), P[2], Q[2];
    P[0] = E[0] + R * T[1];
    P[1] = E[1] - R * T[0];
    Q[0] = E[0] - R * T[1];
    Q[1] = E[1] + R * T[0];
    return kerf__trim_add_cap(&J->raw, &J->shapes, E, P, Q, T, R, J->o.cap, s, end);
}

/* Step 5, the outline of open chain i: one side, the end cap, the other
 * side (the reversed chain offset to its right), the start cap. */
static kerf_status raw_outline(trim_job *J, size_t i)
{
    const kerf_curve *loop = J->region->loops[i];
    kerf_curve *rev = NULL;
    double R = fabs(J->d), E0[2], E1[2], T0[2], T1[2];
    kerf_bezier s0, s1;
    kerf_status st = raw_loop(loop, loop, 0, R, J->tol, J->rawf, &J->o, J->alloc, &J->raw, &J->shapes, &J->missed);
    if (st >= 0) st = kerf__trim_copy_curve(loop, 1, J->alloc, &rev);
    if (st < 0) {
        kerf_curve_free(rev);
        return loop_failed(J, i, st);
    }
    kerf_curve_segment(loop, 0, &s0, NULL, NULL, NULL);
    kerf_curve_segment(loop, kerf_curve_segment_count(loop) - 1, &s1, NULL, NULL, NULL);
    kerf__eval_point(&s0, 0.0, E0);
    kerf__eval_point(&s1, 1.0, E1);
    kerf__trim_unit_tangent(&s0, 0.0, T0);
    kerf__trim_unit_tangent(&s1, 1.0, T1);
    T0[0] = -T0[0];
    T0[1] = -T0[1];
    /* end cap: from this side's last point to the other side's first */
    if (outline_cap(J, E1, T1, &s1, 2u)) {
        kerf_curve_free(rev);
        return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    }
    st = raw_loop(rev, loop, 1, R, J->tol, J->rawf, &J->o, J->alloc, &J->raw, &J->shapes, &J->missed);
    kerf_curve_free(rev);
    if (st < 0) return loop_failed(J, i, st);
    /* start cap: T0 points out of the chain at its start */
    if (outline_cap(J, E0, T0, &s0, 1u)) return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    return KERF_OK;
}

/* An open chain offset on one side (no caps): the boundary of the points
 * within |d| of the chain is its offset on both sides and the circles of
 * radius |d| about its ends, and a raw piece is nearer than |d| to the
 * chain exactly past where it crosses one of them.  Crossings with this
 * side's raw offset are found anyway; the other side's (round joins: the
 * exact boundary) and the end circles are added as cutters, which cut the
 * raw pieces like any crossing but are not part of the result (a chain
 * touching itself, a raw piece running into the end circle). */
static kerf_status raw_cutters(trim_job *J)
{
    size_t i, first = J->raw.count;
    kerf_trim_options co = J->o;
    int cmissed = 0;
    double R = fabs(J->d);
    co.join = KERF_JOIN_ROUND;
    for (i = 0; i < J->region->count && !J->o.outline; ++i) {
        const kerf_curve *loop = J->region->loops[i];
        kerf_status st;
        int e;
        if (kerf_curve_is_closed(loop)) continue;
        st = raw_loop(loop, loop, 0, -J->d, J->tol, J->rawf, &co, J->alloc, &J->raw, NULL, &cmissed);
        if (st < 0) return loop_failed(J, i, st);
        for (e = 0; e < 2; ++e) {
            double E[2], P[2], M[2];
            kerf__trim_chain_end(loop, e, E);
            P[0] = E[0] + R;
            M[0] = E[0] - R;
            P[1] = M[1] = E[1];
            if (kerf__trim_push_arc(&J->raw, E, R, 0.0, KERF_PI, P, M) ||
                kerf__trim_push_arc(&J->raw, E, R, KERF_PI, KERF_PI, M, P))
                return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
        }
    }
    for (i = first; i < J->raw.count; ++i) J->raw.p[i].cutter = 1;
    return KERF_OK;
}

/* Step 2: the raw offset of every loop (outlines of open chains with their
 * caps), then the cutters. */
kerf_status kerf__trim_raw_offsets(trim_job *J)
{
    size_t i;
    for (i = 0; i < J->region->count; ++i) {
        const kerf_curve *loop = J->region->loops[i];
        kerf_status st;
        if (J->o.outline && !kerf_curve_is_closed(loop)) {
            KERF_TRY(raw_outline(J, i));
            continue;
        }
        st = raw_loop(loop, loop, 0, J->d, J->tol, J->rawf, &J->o, J->alloc, &J->raw, &J->shapes, &J->missed);
        if (st < 0) return loop_failed(J, i, st);
    }
    return raw_cutters(J);
}
