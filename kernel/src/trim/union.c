/*
 * trim/union.c - crossing input loops read as the set they fill: their union,
 * or the boundary by SVG's fill rules (kerf_region_from_fills), from the
 * pieces between crossings whose two sides differ, chained.
 *
 * Takes a region whose loops cross (crossing.c finds where); gives offset.c a
 * region of loops that do not (trimming.md, "Crossing input loops: the
 * union", "Fill rules").
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "trim_internal.h"

/* A union piece: loop `loop` from chain parameter a to b (b < a: wrapping
 * past the loop's end), reversed when `rev`; `used` when chained. */
typedef struct {
    size_t loop;
    double a, b;
    int rev, used;
    double p0[2], p1[2]; /* its start and end as oriented */
} upiece;

/* Append the parts of loop c from a to b (no wrap) to sc at *m, in the
 * loop's direction or (rev) against it. */
static void append_parts(const kerf_curve *c, double a, double b, int rev, segcopy *sc, size_t *m)
{
    /* (only the segments from a's to b's: a pass over all of them for each
     * piece was quadratic on a long loop) */
    size_t first = kerf__curve_locate(c, a), last = kerf__curve_locate(c, b), k;
    for (k = first; k <= last; ++k) {
        double pts[(KERF_MAX_DEGREE + 1) * 2], w[KERF_MAX_DEGREE + 1];
        size_t i = rev ? first + last - k : k;
        kerf_bezier s;
        int deg = kerf__trim_part_of(c, i, a, b, pts, w), rat;
        if (deg < 0) continue;
        kerf_curve_segment(c, i, &s, NULL, NULL, NULL);
        rat = s.weights != NULL;
        s.degree = (size_t)deg;
        s.points = pts;
        s.weights = rat ? w : NULL;
        kerf__trim_segcopy_set(sc, (*m)++, &s, rev);
    }
}

static int cmp_pair(const void *x, const void *y)
{
    const size_t *a = (const size_t *)x, *b = (const size_t *)y;
    if (a[0] != b[0]) return a[0] < b[0] ? -1 : 1;
    return a[1] < b[1] ? -1 : (a[1] > b[1] ? 1 : 0);
}

/* Whether loops i and j cross: (min, max) in the sorted pairs. */
static int pairs_have(const size_t *pairs, size_t npairs, size_t i, size_t j)
{
    size_t key[2], lo = 0, hi = npairs / 2;
    key[0] = i < j ? i : j;
    key[1] = i < j ? j : i;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        int c = cmp_pair(pairs + 2 * mid, key);
        if (c == 0) return 1;
        if (c < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return 0;
}

typedef struct {
    size_t *ids, n;
} hit_list;

static int collect_hit(void *ctx, size_t id)
{
    hit_list *h = (hit_list *)ctx;
    h->ids[h->n++] = id;
    return 0;
}

/* The nearest piece start to p: unused, or the chain's first. */
typedef struct {
    const upiece *pc;
    const double *p;
    size_t first, best;
    double bd;
} start_query;

static int nearest_start_hit(void *ctx, size_t q)
{
    start_query *s = (start_query *)ctx;
    double dd = hypot(s->pc[q].p0[0] - s->p[0], s->pc[q].p0[1] - s->p[1]);
    if ((!s->pc[q].used || q == s->first) && (dd < s->bd || (dd == s->bd && q < s->best))) {
        s->bd = dd;
        s->best = q;
    }
    return 0;
}

/* The union of crossing loops (input_union), its state. */
typedef struct {
    const kerf_region *region;
    const fillset *fs;
    const kerf_allocator *alloc;
    double tol, itol;
    size_t nl;
    cutlist *cuts;
    double *boxes, *area;
    int *role, *wind, *windr;
    size_t *pairs, npairs, paircap; /* the pairs of loops that cross (2 entries each) */
    kerf__boxtree *ltree, *ptree;   /* the loops' boxes; the pieces' starts */
    size_t *lhits;
    upiece *pc;
    size_t np, pcap;
    kerf_curve **loops;
    size_t nout;
    segcopy sc;
    wind_index wx;
} unioner;

/* Pair la, lb (la != lb) of crossing loops noted; nonzero when out of
 * memory. */
static int pair_push(unioner *U, size_t la, size_t lb)
{
    void *q = U->pairs;
    size_t c2 = U->paircap / 2;
    if (kerf__trim_room_for_one(U->alloc, &q, U->npairs / 2, &c2, 2 * sizeof(size_t), 16)) return -1;
    U->pairs = (size_t *)q;
    U->paircap = 2 * c2;
    U->pairs[U->npairs++] = la < lb ? la : lb;
    U->pairs[U->npairs++] = la < lb ? lb : la;
    return 0;
}

/* The crossings (as kerf_region_from_curves found that there are some)
 * cut their loops, and the pairs of loops that cross, each once, in order
 * for pairs_have's bisection (a scan of the pairs for each crossing and
 * each role test was cubic in the loops of a scatter of overlapping
 * stars).  Nonzero when out of memory. */
static int union_cuts(unioner *U)
{
    xinglist xl = { NULL, 0, 0 };
    size_t k;
    int fail = 0;
    if (kerf__trim_loops_cross(U->region, U->itol, U->alloc, NULL, NULL, NULL, &xl) < 0) fail = -1;
    for (k = 0; k < xl.n && !fail; ++k) {
        const xing *c = &xl.v[k];
        if (kerf__trim_cut_push(U->alloc, &U->cuts[c->la], c->ta) ||
            kerf__trim_cut_push(U->alloc, &U->cuts[c->lb], c->tb))
            fail = -1;
        if (!fail && c->la != c->lb && pair_push(U, c->la, c->lb)) fail = -1;
    }
    kerf__free(U->alloc, xl.v);
    if (fail || !U->npairs) return fail;
    {
        size_t u = 2, *pairs = U->pairs;
        qsort(pairs, U->npairs / 2, 2 * sizeof(size_t), cmp_pair);
        for (k = 2; k < U->npairs; k += 2)
            if (pairs[k] != pairs[u - 2] || pairs[k + 1] != pairs[u - 1]) {
                pairs[u++] = pairs[k];
                pairs[u++] = pairs[k + 1];
            }
        U->npairs = u;
    }
    return 0;
}

/* Each loop's cuts sorted; cuts within rounding of each other, or of the
 * loop's ends, are one; so are cuts whose piece between them lies within
 * KERF_TRIM_JOIN itol of its start (a shape's corner 5e-8 off a hole's
 * corner that it fills cut a crumb of the hole's edge, whose sides the
 * loops passing within itol made undecidable). */
static void merge_cuts(unioner *U)
{
    size_t i, k, m;
    double r = KERF_TRIM_JOIN * U->itol;
    for (i = 0; i < U->nl; ++i) {
        const kerf_curve *c = U->region->loops[i];
        cutlist *cl = &U->cuts[i];
        double t0, t1, period;
        if (cl->n == 0) continue;
        kerf__trim_chain_range(c, &t0, &t1);
        period = t1 - t0;
        qsort(cl->t, cl->n, sizeof(double), kerf__trim_cmp_double);
        for (k = 0, m = 0; k < cl->n; ++k)
            if (m == 0 || kerf__trim_cuts_apart(c, cl->t[m - 1], cl->t[k], period, r)) cl->t[m++] = cl->t[k];
        if (m > 1 && !kerf__trim_cuts_apart(c, cl->t[m - 1], cl->t[0] + period, period, r)) --m;
        cl->n = m;
    }
}

/* The role of loop i: inside how many larger loops it does not cross, or
 * crosses by less than tol (nesting.c), from the loops whose boxes may
 * hold its (a box tree: every pair of loops was compared). */
static int loop_role(unioner *U, size_t i)
{
    const kerf_region *region = U->region;
    double q[6], bi[4], qb[4];
    int depth = 0, m;
    double h = kerf__trim_nest_step(kerf__curve_area(region->loops[i]), U->boxes + 4 * i);
    size_t nh = 0, hk;
    for (m = 0; m < 3; ++m) kerf__trim_nest_point(region->loops[i], m, h, q + 2 * m);
    kerf__trim_ends_box(region->loops[i], bi);
    if (U->ltree) {
        hit_list hl;
        hl.ids = U->lhits;
        hl.n = 0;
        kerf__box_grown(bi, U->tol, qb);
        kerf__boxtree_query(U->ltree, qb, collect_hit, &hl);
        nh = hl.n;
    }
    for (hk = 0; hk < nh; ++hk) {
        size_t j = U->lhits[hk];
        const double *bj = U->boxes + 4 * j;
        int crosses;
        double g;
        if (j == i) continue;
        crosses = pairs_have(U->pairs, U->npairs, i, j);
        g = crosses ? U->tol : 0.0;
        if (bi[0] < bj[0] - g || bi[1] < bj[1] - g || bi[2] > bj[2] + g || bi[3] > bj[3] + g) continue;
        /* (a loop lies inside a larger one only: a triangle sharing two
         * edges with the quadrilateral it is a hole of has the nest points
         * of the quadrilateral's edges there inside it too) */
        if (U->area[j] > U->area[i] &&
            (!crosses ? kerf__trim_nested_in(region->loops[j], bj, q)
                      : kerf__loop_within(region->loops[i], U->cuts[i].t, U->cuts[i].n, region->loops[j], U->tol)))
            ++depth;
    }
    return depth % 2 == 0 ? 1 : -1;
}

/* Every loop's role (without fill rules); nonzero when out of memory. */
static int union_roles(unioner *U)
{
    size_t i, nl = U->nl;
    for (i = 0; i < nl; ++i) U->area[i] = fabs(kerf__curve_area(U->region->loops[i]));
    if (U->fs) return 0;
    if (nl > 1) {
        U->ltree = kerf__boxtree_new(U->boxes, nl, U->alloc);
        U->lhits = (size_t *)kerf__alloc(U->alloc, nl * sizeof(size_t));
        if (!U->ltree || !U->lhits) return -1;
    }
    for (i = 0; i < nl; ++i) U->role[i] = loop_role(U, i);
    return 0;
}

/* The pieces between the cuts, kept where the set is on one side only;
 * nonzero when out of memory. */
static int union_pieces(unioner *U)
{
    size_t i, k;
    for (i = 0; i < U->nl; ++i) {
        const kerf_curve *c = U->region->loops[i];
        double t0, t1, period;
        size_t m = U->cuts[i].n;
        if (m == 0) continue;
        kerf__trim_chain_range(c, &t0, &t1);
        period = t1 - t0;
        for (k = 0; k < m; ++k) {
            double pa = U->cuts[i].t[k], pb = U->cuts[i].t[(k + 1) % m], len = pb > pa ? pb - pa : pb + period - pa;
            double tg[2];
            int fl, fr;
            upiece u;
            if (!kerf__trim_piece_sides(&U->wx, i, pa, len, U->role, U->fs, U->wind, U->windr, &fl, &fr) || fl == fr)
                continue;
            if (U->np == U->pcap) {
                void *q = U->pc;
                int r = kerf__trim_room_for_one(U->alloc, &q, U->np, &U->pcap, sizeof *U->pc, 16);
                U->pc = (upiece *)q;
                if (r) return -1;
            }
            u.loop = i;
            u.a = pa;
            u.b = pb;
            u.rev = !fl;
            u.used = 0;
            kerf__trim_chain_frame(c, u.rev ? pb : pa, u.p0, tg);
            kerf__trim_chain_frame(c, u.rev ? pa : pb, u.p1, tg);
            U->pc[U->np++] = u;
        }
    }
    return 0;
}

/* The loops that cross nothing into U->loops as they are (with fill rules:
 * a loop bounds the set where it is in on one side only, with the set on
 * its left); nonzero when out of memory. */
static int union_whole_loops(unioner *U)
{
    size_t i;
    for (i = 0; i < U->nl; ++i)
        if (U->cuts[i].n == 0) {
            int rev = 0;
            if (U->fs) {
                double t0, t1;
                int fl, fr;
                kerf__trim_chain_range(U->region->loops[i], &t0, &t1);
                if (!kerf__trim_piece_sides(&U->wx, i, t0, t1 - t0, U->role, U->fs, U->wind, U->windr, &fl, &fr) || fl == fr)
                    continue;
                rev = !fl;
            }
            if (kerf__trim_copy_curve(U->region->loops[i], rev, U->alloc, &U->loops[U->nout]) != KERF_OK) return -1;
            ++U->nout;
        }
    return 0;
}

/* The pieces' starts in a box tree; nonzero when out of memory. */
static int start_tree(unioner *U)
{
    size_t i, np = U->np;
    double *sb;
    if (!np) return 0;
    sb = (double *)kerf__alloc(U->alloc, np * 4 * sizeof(double));
    if (!sb) return -1;
    for (i = 0; i < np; ++i) {
        sb[4 * i] = sb[4 * i + 2] = U->pc[i].p0[0];
        sb[4 * i + 1] = sb[4 * i + 3] = U->pc[i].p0[1];
    }
    U->ptree = kerf__boxtree_new(sb, np, U->alloc);
    kerf__free(U->alloc, sb);
    return U->ptree ? 0 : -1;
}

/* Piece cur's segments appended to U->sc (after m of them). */
static void append_piece(unioner *U, size_t cur, size_t *m)
{
    const upiece *p = &U->pc[cur];
    const kerf_curve *c = U->region->loops[p->loop];
    double t0, t1;
    kerf__trim_chain_range(c, &t0, &t1);
    if (p->b > p->a) {
        append_parts(c, p->a, p->b, p->rev, &U->sc, m);
    } else if (!p->rev) {
        append_parts(c, p->a, t1, 0, &U->sc, m);
        append_parts(c, t0, p->b, 0, &U->sc, m);
    } else {
        append_parts(c, t0, p->b, 1, &U->sc, m);
        append_parts(c, p->a, t1, 1, &U->sc, m);
    }
}

/* Segment copies e's end and f's start meet at their middle. */
static void meet_ends(unioner *U, size_t e, size_t f)
{
    double *pe = kerf__trim_segcopy_end(&U->sc, e, 1), *pf = kerf__trim_segcopy_end(&U->sc, f, 0);
    pe[0] = pf[0] = 0.5 * (pe[0] + pf[0]);
    pe[1] = pf[1] = 0.5 * (pe[1] + pf[1]);
}

/* The loop chained from piece i (each piece goes on with the unused one
 * starting nearest its end) into U->loops: 0, 1 when no piece goes on
 * somewhere (not a union this reads), -1 when out of memory. */
static int union_chain(unioner *U, size_t i)
{
    size_t cur = i, m = 0, first = 0;
    kerf_status s3;
    for (;;) {
        size_t from = m;
        start_query sq;
        double qb[4];
        U->pc[cur].used = 1;
        append_piece(U, cur, &m);
        /* meet the piece before at the middle of the two ends */
        if (from > first && m > from) meet_ends(U, from - 1, from);
        /* the nearest start within tol, unused or the chain's own first (a
         * box tree of the starts: a scan of all pieces for each was
         * quadratic) */
        sq.pc = U->pc;
        sq.p = U->pc[cur].p1;
        sq.first = i;
        sq.best = U->np;
        sq.bd = HUGE_VAL;
        kerf__box_about(U->pc[cur].p1, U->tol, qb);
        kerf__boxtree_query(U->ptree, qb, nearest_start_hit, &sq);
        if (sq.best == U->np || sq.bd > U->tol) return 1;
        if (sq.best == i) break;
        cur = sq.best;
    }
    if (m == 0) return 1;
    meet_ends(U, m - 1, first);
    s3 = kerf_curve_from_beziers(m, U->sc.v, 1, U->alloc, &U->loops[U->nout], NULL);
    if (s3 != KERF_OK) return s3 == KERF_ERR_NOMEM ? -1 : 1;
    ++U->nout;
    return 0;
}

/* Room for the union's loops and segment copies; nonzero when out of
 * memory. */
static int union_room(unioner *U)
{
    size_t i, total = 0;
    for (i = 0; i < U->nl; ++i) total += kerf_curve_segment_count(U->region->loops[i]) + 2 * U->cuts[i].n;
    U->loops = (kerf_curve **)kerf__alloc(U->alloc, (U->nl + U->np + 1) * sizeof *U->loops);
    return !U->loops || kerf__trim_segcopy_new(&U->sc, total, U->alloc) ? -1 : 0;
}

/* The loops of `region` checked closed, their boxes and scale, the winding
 * index: 0, 1 when a loop is open (closed input only), -1 when out of
 * memory. */
static int union_start(unioner *U)
{
    size_t i, nl = U->nl;
    double scale = 0.0, eps;
    for (i = 0; i < nl; ++i) {
        if (!kerf_curve_is_closed(U->region->loops[i])) return 1;
        kerf__trim_loop_box(U->region->loops[i], U->boxes + 4 * i);
        scale = fmax(scale, kerf__trim_box_diag(U->boxes + 4 * i));
    }
    /* (a loop within itol of a point passes through it: the crossings and
     * shared stretches were found to itol, and two shapes' shared edge may
     * be 1e-8 apart where their transforms rounded differently) */
    eps = fmax(1e-9 * scale, U->itol);
    return kerf__trim_wind_index_build(&U->wx, U->region, eps, U->alloc) != 0 ? -1 : 0;
}

/* The pieces of the union cut, classified and chained into U->loops, the
 * region of them into *out: as input_union. */
static int union_build(unioner *U, kerf_region **out)
{
    size_t i, k;
    int fail, any = U->fs != NULL;
    if ((fail = union_start(U)) != 0) return fail > 0 ? 0 : -1;
    if (union_cuts(U)) return -1;
    merge_cuts(U);
    if (union_roles(U) || union_pieces(U)) return -1;
    for (k = 0; k < U->nl; ++k) any |= U->cuts[k].n > 0;
    if (!any) return 0;
    if (union_room(U) || union_whole_loops(U) || start_tree(U)) return -1;
    for (i = 0; i < U->np; ++i)
        if (!U->pc[i].used && (fail = union_chain(U, i)) != 0) return fail;
    if (U->nout > 0) {
        kerf_status s4 =
            kerf_region_from_curves(U->nout, (const kerf_curve *const *)U->loops, U->tol, U->alloc, out, NULL);
        if (s4 != KERF_OK) {
            *out = NULL;
            return s4 == KERF_ERR_NOMEM ? -1 : 1;
        }
    } else if (U->fs) {
        *out = kerf__trim_region_new(U->alloc, 1); /* nothing filled: no loop */
        if (!*out) return -1;
    }
    return 0;
}

/* The union of the closed loops of `region` where they cross (*out NULL
 * when none cross or the pieces do not chain), or (fs not NULL) the
 * boundary of the set they fill by the rules of fs (*out NULL when the
 * pieces do not chain; a region of no loops when nothing is filled).
 * Returns nonzero when out of memory. */
int kerf__trim_input_union(const kerf_region *region, double tol, const fillset *fs, const kerf_allocator *alloc,
                           kerf_region **out)
{
    size_t nl = region->count, i, n1 = nl ? nl : 1;
    int fail = 0;
    unioner U;
    memset(&U, 0, sizeof U);
    U.region = region;
    U.fs = fs;
    U.alloc = alloc;
    U.tol = tol;
    U.itol = tol / KERF_TRIM_ISECT;
    U.nl = nl;
    *out = NULL;
    U.cuts = (cutlist *)kerf__alloc(alloc, n1 * sizeof *U.cuts);
    U.boxes = (double *)kerf__alloc(alloc, 5 * n1 * sizeof(double));
    U.area = U.boxes ? U.boxes + 4 * nl : NULL;
    U.role = (int *)kerf__alloc(alloc, n1 * sizeof(int));
    U.wind = (int *)kerf__alloc(alloc, 2 * n1 * sizeof(int));
    U.windr = U.wind ? U.wind + n1 : NULL;
    if (U.cuts) memset(U.cuts, 0, n1 * sizeof *U.cuts); /* (before any failure: the clean-up frees them) */
    if (!U.cuts || !U.boxes || !U.role || !U.wind) {
        fail = -1;
    } else {
        memset(U.wind, 0, 2 * n1 * sizeof(int)); /* (windings_at keeps them 0 but where it writes) */
        fail = union_build(&U, out);
    }
    if (fail) *out = NULL;
    if (U.loops)
        for (i = 0; i < U.nout; ++i) kerf_curve_free(U.loops[i]);
    kerf__free(alloc, U.loops);
    kerf__trim_segcopy_free(&U.sc, alloc);
    if (U.cuts)
        for (i = 0; i < nl; ++i) kerf__free(alloc, U.cuts[i].t);
    kerf__free(alloc, U.cuts);
    kerf__free(alloc, U.boxes);
    kerf__free(alloc, U.role);
    kerf__free(alloc, U.wind);
    kerf__trim_wind_index_free(&U.wx, alloc);
    kerf__boxtree_free(U.ltree);
    kerf__boxtree_free(U.ptree);
    kerf__free(alloc, U.lhits);
    kerf__free(alloc, U.pc);
    kerf__free(alloc, U.pairs);
    return fail < 0 ? -1 : 0;
}

kerf_status kerf_region_from_fills(size_t count, const kerf_curve *const *curves, const kerf_fill *fills,
                                   double tol, const kerf_allocator *alloc, kerf_region **out, kerf_report *report)
{
    kerf_region *r = NULL, *u = NULL;
    signed char *sign = NULL;
    int *rule = NULL, *sum = NULL, fail;
    size_t i;
    kerf_status st;
    fillset fs;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(out, 6, "out", report));
    *out = NULL;
    if (count == 0) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "a region needs at least one curve");
    KERF_TRY(kerf__check_ptr(curves, 2, "curves", report));
    KERF_TRY(kerf__check_ptr(fills, 3, "fills", report));
    for (i = 0; i < count; ++i) {
        if (curves[i] && !kerf_curve_is_closed(curves[i]))
            return kerf__fail(report, KERF_ERR_INVALID, 2, (long long)i, "curve %zu is open: a fill needs closed curves",
                              i);
        if (fills[i].path >= count)
            return kerf__fail(report, KERF_ERR_INVALID, 3, (long long)i, "fill %zu: path %u is not below the count %zu",
                              i, (unsigned)fills[i].path, count);
        if (fills[i].rule != KERF_FILL_NONZERO && fills[i].rule != KERF_FILL_EVENODD)
            return kerf__fail(report, KERF_ERR_INVALID, 3, (long long)i, "fill %zu: unknown rule %d", i,
                              (int)fills[i].rule);
    }
    /* the loops, nested and oriented (and checked) as any region's */
    st = kerf_region_from_curves(count, curves, tol, alloc, &r, report);
    if (st != KERF_OK) return st;
    sign = (signed char *)kerf__alloc(alloc, count);
    rule = (int *)kerf__alloc(alloc, count * sizeof *rule);
    sum = (int *)kerf__alloc(alloc, count * sizeof *sum);
    if (!sign || !rule || !sum) {
        st = kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
        goto done;
    }
    for (i = 0; i < count; ++i) rule[i] = -1;
    for (i = 0; i < count; ++i) {
        int *pr = &rule[fills[i].path];
        if (*pr >= 0 && *pr != fills[i].rule) {
            st = kerf__fail(report, KERF_ERR_INVALID, 3, (long long)i, "fill %zu: path %u has two rules", i,
                            (unsigned)fills[i].path);
            goto done;
        }
        *pr = fills[i].rule;
        /* as drawn against as kept */
        sign[i] = (kerf__curve_area(curves[i]) < 0) == (kerf__curve_area(r->loops[i]) < 0) ? 1 : -1;
    }
    fs.fills = fills;
    fs.sign = sign;
    fs.rule = rule;
    fs.sum = sum;
    fail = kerf__trim_input_union(r, tol, &fs, alloc, &u);
    if (fail) {
        st = kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    } else if (!u) {
        st = kerf__fail(report, KERF_ERR_DEGENERATE, 1, -1,
                        "the boundary of the filled set could not be formed: its pieces do not chain at tol %g", tol);
    } else {
        *out = u;
        st = kerf__done(report, KERF_OK);
    }
done:
    kerf_region_free(r);
    kerf__free(alloc, sign);
    kerf__free(alloc, rule);
    kerf__free(alloc, sum);
    return st;
}
