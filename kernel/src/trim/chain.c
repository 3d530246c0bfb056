/*
 * trim/chain.c - step 6, the chaining: the kept pieces end to end into loops,
 * spurs and dead ends left out, joints snapped, tiny runs collapsed, open
 * chains joined; the cusps' slivers dropped first.
 *
 * Takes the kept pieces; gives the region its loops, each untangled and split
 * at pinches (untangle.c), for cleanup.c (trimming.md, "Chaining").
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "trim_internal.h"

/* A closed loop whose joints come within KERF_TRIM_PINCH tol of each other
 * (not neighbours) is two loops touching there, split (build_loops).  Small:
 * a neck of the region thinner than this is lost with it (at a tangential
 * contact the two raw pieces' cuts may agree only to ~0.1 tol along the
 * tangent: the loop is then one, through a neck that thin). */
#define KERF_TRIM_PINCH 0.05

/* Collapse the runs of tiny pieces of the chain idx[0..len) of `kept`
 * (closed or open; joints already snapped): a run of consecutive pieces whose
 * control points all fit in a box of diagonal `tiny`, between two pieces
 * that do not, is removed and its neighbours meet at the middle of its end
 * points (each moves by at most tiny / 2).  Where the raw offset of an input
 * arc of radius near |d| collapses towards its centre, it is a cluster of
 * such pieces turning back and forth, crossing each other at the rounding
 * level: the loop would not be simple.  Cut flags of a removed run pass to
 * the joint that replaces it.  A run at an end of an open chain is dropped.
 * Returns the new length. */
static size_t collapse_tiny(plist *kept, size_t *idx, size_t len, int closed, double tiny)
{
    size_t k, first = 0, out = 0, r;
    double empty[4] = BOX_EMPTY;
    if (len < 3) return len;
    if (closed) {
        /* start the scan at a piece that is not tiny (none: leave the chain) */
        while (first < len && kerf__trim_within_box(&kept->p[idx[first]], empty, tiny)) ++first;
        if (first == len) return len;
        if (first > 0) {
            /* rotate idx so that it starts there */
            for (r = 0; r < first; ++r) {
                size_t t = idx[0];
                memmove(idx, idx + 1, (len - 1) * sizeof *idx);
                idx[len - 1] = t;
            }
        }
    }
    for (k = 0; k < len;) {
        size_t m = k;
        double b[4];
        memcpy(b, empty, sizeof b);
        while (m < len && kerf__trim_within_box(&kept->p[idx[m]], b, tiny)) kerf__trim_grow_box(&kept->p[idx[m++]], b);
        if (m == k) {
            idx[out++] = idx[k++];
            continue;
        }
        /* a run [k, m): removed, its neighbours meeting in its middle, when
         * both exist (the one before is the last kept, idx[out - 1]: after a
         * run dropped at an open chain's start there is none, and idx[-1]
         * was read -- the fuzzer's UB report) */
        if (out > 0 && (m < len || closed) && m - k < len - 1) {
            tpiece *a = &kept->p[idx[out - 1]], *c = &kept->p[idx[m % len]], *f = &kept->p[idx[k]],
                   *l = &kept->p[idx[m - 1]];
            double mx = 0.5 * (f->pts[0] + l->pts[2 * l->degree]), my = 0.5 * (f->pts[1] + l->pts[2 * l->degree + 1]);
            size_t q;
            int cut = 0;
            for (q = k; q < m; ++q) cut |= kept->p[idx[q]].cut_start | kept->p[idx[q]].cut_end;
            a->pts[2 * a->degree] = c->pts[0] = mx;
            a->pts[2 * a->degree + 1] = c->pts[1] = my;
            if (cut) a->cut_end = c->cut_start = 1;
            k = m;
            continue;
        }
        if (!closed && m - k < len - 1) {
            /* a run at an end of an open chain (a cusp's slivers there, next
             * to the end point): dropped, the chain ends within tiny of where
             * it did */
            k = m;
            continue;
        }
        while (k < m) idx[out++] = idx[k++];
    }
    return out;
}

/* The open chain a followed by the open chain b, their joint (and, when
 * `closed`, the closing joint) moved to the middle of the two end points:
 * 0, or -1 when out of memory, 1 when they do not make a chain. */
static int concat_chains(const kerf_curve *a, const kerf_curve *b, int closed, const kerf_allocator *alloc,
                         kerf_curve **out)
{
    size_t na = kerf_curve_segment_count(a), n = na + kerf_curve_segment_count(b), i, q;
    segcopy sc;
    int r = -1;
    *out = NULL;
    if (kerf__trim_segcopy_new(&sc, n, alloc) == 0) {
        kerf_status st;
        for (i = 0; i < n; ++i) {
            kerf_bezier s;
            kerf_curve_segment(i < na ? a : b, i < na ? i : i - na, &s, NULL, NULL, NULL);
            kerf__trim_segcopy_set(&sc, i, &s, 0);
        }
        for (q = 0; q < (closed ? 2u : 1u); ++q) {
            /* the joint between slot e (its end) and slot f (its start) */
            double *pe = kerf__trim_segcopy_end(&sc, q == 0 ? na - 1 : n - 1, 1);
            double *pf = kerf__trim_segcopy_end(&sc, q == 0 ? na : 0, 0);
            pe[0] = pf[0] = 0.5 * (pe[0] + pf[0]);
            pe[1] = pf[1] = 0.5 * (pe[1] + pf[1]);
        }
        st = kerf_curve_from_beziers(n, sc.v, closed, alloc, out, NULL);
        r = st == KERF_OK ? 0 : (st == KERF_ERR_NOMEM ? -1 : 1);
    }
    kerf__trim_segcopy_free(&sc, alloc);
    return r;
}

/* Chains are built forward from the first unused piece, so an open chain
 * whose first piece continues another's last (offsets of an open chain on
 * one side meeting at a corner where the chain crosses itself) comes out in
 * two.  Joins open chain ends to the nearest open chain start within eps
 * (the cut at a crossing: both ends are its point); a chain that then
 * returns to its own start closes.  -1 when out of memory. */
static int join_open_chains(kerf_curve **loops, size_t *count, double eps, const kerf_allocator *alloc)
{
    size_t n = *count, i, j;
    int changed = 1;
    while (changed) {
        changed = 0;
        for (i = 0; i < n && !changed; ++i) {
            double e[2], bd = HUGE_VAL;
            size_t bj = n;
            if (kerf_curve_is_closed(loops[i])) continue;
            kerf__trim_chain_end(loops[i], 1, e);
            for (j = 0; j < n; ++j) {
                double st[2], dd;
                if (j == i || kerf_curve_is_closed(loops[j])) continue;
                kerf__trim_chain_end(loops[j], 0, st);
                dd = hypot(st[0] - e[0], st[1] - e[1]);
                if (dd < bd) {
                    bd = dd;
                    bj = j;
                }
            }
            if (bj < n && bd <= eps) {
                kerf_curve *m = NULL;
                double s0[2], e1[2];
                int cr;
                kerf__trim_chain_end(loops[i], 0, s0);
                kerf__trim_chain_end(loops[bj], 1, e1);
                cr = concat_chains(loops[i], loops[bj], hypot(e1[0] - s0[0], e1[1] - s0[1]) <= eps, alloc, &m);
                if (cr < 0) return -1;
                if (cr > 0) break; /* the two stay as they are, and the joining ends */
                kerf_curve_free(loops[i]);
                kerf_curve_free(loops[bj]);
                loops[i] = m;
                loops[bj] = loops[n - 1];
                --n;
                changed = 1;
            }
        }
    }
    *count = n;
    return 0;
}

/* Chain the kept pieces into loops (with fillets; cleaned up by
 * collapse_tiny, untangle and split_pinch; open chains joined with
 * join_open); *sharpest receives the smallest acute angle at a joint where
 * trimming cut (pi/2 if none). */
/* Whether the closed chain of segments v[0..len) encloses no area (its
 * control polygon's, which is zero exactly when all of it lies on one
 * line, there and back). */
static int no_area(const kerf_bezier *v, size_t len)
{
    double A = 0.0;
    size_t k, i;
    for (k = 0; k < len; ++k)
        for (i = 0; i < v[k].degree; ++i) {
            const double *p = v[k].points + 2 * i, *q = p + 2;
            A += p[0] * q[1] - q[0] * p[1];
        }
    return A == 0.0;
}

/* The start points of the kept pieces in a box tree (build_loops). */
typedef struct {
    const plist *kept;
    kerf__boxtree *tree;
    const unsigned char *used;
    const double *at;
    double r, best;
    size_t skip, hit;
    int nearest; /* the nearest (ties: the lowest index), else the lowest index */
} start_index;

static int start_index_build(start_index *x, const plist *kept, const kerf_allocator *alloc)
{
    size_t k, n = kept->count;
    double *boxes = (double *)kerf__alloc(alloc, (n ? n : 1) * 4 * sizeof(double));
    x->kept = kept;
    x->tree = NULL;
    if (!boxes) return -1;
    for (k = 0; k < n; ++k) {
        kerf__trim_pend(&kept->p[k], 0, boxes + 4 * k);
        boxes[4 * k + 2] = boxes[4 * k];
        boxes[4 * k + 3] = boxes[4 * k + 1];
    }
    x->tree = kerf__boxtree_new(boxes, n, alloc);
    kerf__free(alloc, boxes);
    return x->tree ? 0 : -1;
}

static int start_hit(void *ctx, size_t j)
{
    start_index *x = (start_index *)ctx;
    double e[2], dd;
    if (x->used[j] || j == x->skip) return 0;
    kerf__trim_pend(&x->kept->p[j], 0, e);
    dd = hypot(e[0] - x->at[0], e[1] - x->at[1]);
    if (dd > x->r) return 0;
    if (x->nearest ? (dd < x->best || (dd == x->best && j < x->hit)) : j < x->hit) {
        x->best = dd;
        x->hit = j;
    }
    return 0;
}

/* The unused piece (not skip) whose start lies within r of p: the nearest
 * when dist is given (its distance there), else the first in raw order;
 * (size_t)-1 when none. */
static size_t nearest_start(start_index *x, const double *p, double r, const unsigned char *used, size_t skip,
                            double *dist)
{
    double q[4];
    kerf__box_about(p, r, q);
    x->used = used;
    x->at = p;
    x->r = r;
    x->skip = skip;
    x->hit = (size_t)-1;
    x->best = HUGE_VAL;
    x->nearest = dist != NULL;
    kerf__boxtree_query(x->tree, q, start_hit, x);
    if (dist) *dist = x->best;
    return x->hit;
}

/* Whether one of the pieces idx[0..k-1] of a chain starts within r of p. */
static int starts_own(const plist *kept, const size_t *idx, size_t k, const double *p, double r)
{
    size_t q;
    for (q = 0; q < k; ++q) {
        double e[2];
        kerf__trim_pend(&kept->p[idx[q]], 0, e);
        if (hypot(e[0] - p[0], e[1] - p[1]) <= r) return 1;
    }
    return 0;
}

/* Where a chain idx[0..len) that ends at `end` began on a spur: the k >= 1
 * (with at least two pieces from k on) where piece idx[k] starts within r
 * of the end, so that idx[k..len) closes and idx[0..k) is a piece of a
 * crossing too shallow to trim, kept with the branch it leads into (its
 * other end lies on no piece; also when the chain closed across a gap onto
 * it: next to a cusp, a sliver of the swallowtail thinner than the
 * classification's margin, where the cusp's evolute ends too); 0 when
 * there is none, or when the loop would be the smaller part: a tiny loop
 * at the end of a chain (rounding-level cuts) is no spur's remainder. */
static size_t spur_start(const plist *kept, const size_t *idx, size_t len, const double *end, double r)
{
    double bs[4] = BOX_EMPTY, bl[4] = BOX_EMPTY;
    size_t k, q;
    for (k = 1; k + 1 < len; ++k) {
        double e[2];
        kerf__trim_pend(&kept->p[idx[k]], 0, e);
        if (hypot(e[0] - end[0], e[1] - end[1]) <= r) break;
    }
    if (k + 1 >= len) return 0;
    for (q = 0; q < len; ++q) kerf__trim_grow_box(&kept->p[idx[q]], q < k ? bs : bl);
    return kerf__trim_box_diag(bl) > kerf__trim_box_diag(bs) ? k : 0;
}

/* How many pieces back from a dead end build_loops looks for a fork whose
 * other branch goes on, or for the start of one of the chain's own pieces
 * (the chain began on a spur too).  Copies of one round cap, where several
 * strokes end at a vertex, give spurs of a piece or a few: 1 leaves one of
 * the coincident-caps drawings of test_trim.py open, 3 the corpus's
 * plotter mesh (vpype-plotter-lines, five strokes at one vertex); a larger
 * value scans further at each dead end, and where a chain ends at a real
 * gap it may cut a longer stretch before the gap as a spur. */
#define KERF_TRIM_SPUR_BACK 4

/* The chaining of kept pieces into loops (build_loops), its state. */
typedef struct {
    plist *kept;
    double jtol, tol, fillet;
    int join_open;
    const kerf_allocator *alloc;
    double *sharpest;
    start_index sx;
    unsigned char *used; /* per kept piece: in a chain */
    kerf_bezier *v;      /* the chain's views */
    size_t *idx;         /* the chain: kept pieces in order */
    size_t *starts;      /* the order chains start in (open chains: where no piece ends first), or NULL */
    kerf_curve **loops;
    size_t nl, cap;
    /* the fillets' buffers */
    plist arcs;
    size_t *afrom, fcap;
    kerf_bezier *fv;
    tpiece **fp;
    unsigned char *fdrop;
} chainer;

/* Open chains start where no piece ends: chains are only built forward,
 * and one started in the middle of a run (after the turn at a crossing)
 * leaves the run's beginning to end on the wrong branch.  C->starts: the
 * pieces no other ends at, then the rest.  Nonzero when out of memory. */
static int open_starts(chainer *C)
{
    size_t n = C->kept->count, m = 0, k, lo, hi;
    joint_pt *ends = (joint_pt *)kerf__alloc(C->alloc, n * sizeof *ends);
    int pass;
    C->starts = (size_t *)kerf__alloc(C->alloc, n * sizeof *C->starts);
    if (!ends || !C->starts) {
        kerf__free(C->alloc, ends);
        return -1;
    }
    for (k = 0; k < n; ++k) {
        double e[2];
        kerf__trim_pend(&C->kept->p[k], 1, e);
        ends[k].x = e[0];
        ends[k].y = e[1];
        ends[k].k = k;
    }
    qsort(ends, n, sizeof *ends, kerf__trim_cmp_joint);
    for (pass = 0; pass < 2; ++pass)
        for (k = 0; k < n; ++k) {
            double b[2], eps = 1e-3 * C->jtol;
            int pred = 0;
            kerf__trim_pend(&C->kept->p[k], 0, b);
            for (lo = 0, hi = n; lo < hi;) {
                size_t mid = (lo + hi) / 2;
                if (ends[mid].x < b[0] - eps)
                    lo = mid + 1;
                else
                    hi = mid;
            }
            for (; lo < n && ends[lo].x <= b[0] + eps && !pred; ++lo)
                pred = ends[lo].k != k && hypot(ends[lo].x - b[0], ends[lo].y - b[1]) <= eps;
            if (pred == pass) C->starts[m++] = k;
        }
    kerf__free(C->alloc, ends);
    return 0;
}

/* The piece that goes on from `end`, where piece cur ends (or none), and
 * *bd the gap to it.  The kept pieces mostly follow each other in raw
 * order: the next one is tried first, the starts' tree asked only at the
 * points where trimming cut. */
static size_t successor(chainer *C, size_t cur, const double *end, double *bd)
{
    size_t bj = (size_t)-1;
    double e[2], exact = 1e-3 * C->jtol;
    *bd = HUGE_VAL;
    if (cur + 1 < C->kept->count && !C->used[cur + 1]) {
        kerf__trim_pend(&C->kept->p[cur + 1], 0, e);
        if (hypot(e[0] - end[0], e[1] - end[1]) <= exact) {
            *bd = 0.0;
            bj = cur + 1;
        }
    }
    /* at a crossing whose four sub-pieces were all kept (a swallowtail
     * within tol of |d|) the boundary turns onto the other branch: another
     * piece starting exactly here wins over the raw successor */
    if (bj == cur + 1 && C->kept->p[cur].cut_end) {
        /* (the first such piece in raw order) */
        size_t first = nearest_start(&C->sx, end, exact, C->used, cur + 1, NULL);
        if (first != (size_t)-1) bj = first;
    }
    if (*bd > 0.0) {
        /* the nearest unused start within jtol (nearer ones decide nothing
         * beyond the gap: see walk_chain) */
        double dd;
        size_t j2 = nearest_start(&C->sx, end, C->jtol, C->used, (size_t)-1, &dd);
        if (j2 != (size_t)-1 && dd < *bd) {
            *bd = dd;
            bj = j2;
        }
    }
    return bj;
}

/* Nothing goes on within the gap from the chain's *len pieces ending at
 * `end`: nonzero when the chain ends here (*closed, *len and end set),
 * zero when it goes on from *bj (after *len pieces). */
static int dead_end(chainer *C, size_t *len, double *end, const double *start, double dclose, double gap,
                    int *closed, size_t *bj)
{
    const plist *kept = C->kept;
    const size_t *idx = C->idx;
    size_t q, alt = (size_t)-1, L = *len;
    double exact = 1e-3 * C->jtol;
    if (L == 1 && dclose <= gap) {
        *closed = 1;
        return 1;
    }
    /* back where one of its own pieces starts: the loop closes there (cut
     * by cut_spur), before any fork behind is tried (a tiny closing segment
     * of the input leaves a spur of a piece at the chain's start and a
     * rounding-level sliver loop just before its end, whose fork led
     * away) */
    if (spur_start(kept, idx, L, end, exact)) return 1;
    /* a dead end after a fork (coincident round caps of chains that meet
     * at one point: a sliver of one circle, within tol of another line's
     * band, ends where nothing goes on): the pieces since the last point
     * where another unused piece starts are a spur, left out; the chain
     * goes on along that piece instead.  (Only where every chain must
     * close: an open chain's offset ends at its end.) */
    for (q = L - 1; !C->join_open && L > KERF_TRIM_SPUR_BACK && q >= 2 && L - q <= KERF_TRIM_SPUR_BACK; --q) {
        double f[2];
        kerf__trim_pend(&kept->p[idx[q - 1]], 1, f);
        if (starts_own(kept, idx, q - 1, f, exact)) break;
        alt = nearest_start(&C->sx, f, exact, C->used, (size_t)-1, NULL);
        if (alt != (size_t)-1) break;
    }
    if (!C->join_open && L > KERF_TRIM_SPUR_BACK && q >= 2 && L - q <= KERF_TRIM_SPUR_BACK && alt == (size_t)-1) {
        /* (or back where one of its own pieces starts: the chain began on
         * a spur too, cut off by cut_spur) */
        *len = q;
        kerf__trim_pend(&kept->p[idx[q - 1]], 1, end);
        *closed = hypot(end[0] - start[0], end[1] - start[1]) <= exact;
        return 1;
    }
    if (alt == (size_t)-1) return 1;
    *len = q;
    *bj = alt;
    return 0;
}

/* The chain from kept piece i into C->idx: its length; its start and end
 * points, whether it closed. */
static size_t walk_chain(chainer *C, size_t i, double *start, double *end, int *closed)
{
    size_t len = 0, cur = i;
    *closed = 0;
    kerf__trim_pend(&C->kept->p[i], 0, start);
    for (;;) {
        size_t bj;
        double bd, dclose, gap;
        C->used[cur] = 1;
        C->idx[len++] = cur;
        kerf__trim_pend(&C->kept->p[cur], 1, end);
        dclose = hypot(end[0] - start[0], end[1] - start[1]);
        if (len > 1 && dclose <= 1e-3 * C->jtol) {
            *closed = 1;
            break;
        }
        bj = successor(C, cur, end, &bd);
        /* back at the start across a gap: closed, unless a piece starts
         * nearer (the gap is a piece still to come, not a closure).  A
         * piece that a cutter cut has a free end: only an exact
         * continuation goes on from it (bridging a gap there joined
         * unrelated pieces, moving their ends by up to 5 tol) */
        gap = C->kept->p[cur].free_end ? 1e-3 * C->jtol : C->jtol;
        if (len > 1 && dclose <= gap && !(bd < dclose)) {
            *closed = 1;
            break;
        }
        if ((bj == (size_t)-1 || bd > gap) && dead_end(C, &len, end, start, dclose, gap, closed, &bj)) break;
        cur = bj;
    }
    return len;
}

/* A chain that ends where one of its own pieces starts began on a spur
 * (spur_start): the loop is the rest, the spur is left out. */
static size_t cut_spur(chainer *C, size_t len, const double *start, const double *end, int *closed)
{
    if (len > 2 && (!*closed || hypot(end[0] - start[0], end[1] - start[1]) > 1e-3 * C->jtol)) {
        size_t k = spur_start(C->kept, C->idx, len, end, 1e-3 * C->jtol), q;
        if (k) {
            for (q = k; q < len; ++q) C->idx[q - k] = C->idx[q];
            len -= k;
            *closed = 1;
        }
    }
    return len;
}

/* The sharpest corner trimming made in this chain (before fillets) into
 * *C->sharpest; then the joints snapped so consecutive segments share
 * their end points, tiny runs collapsed, the views into C->v: the new
 * length. */
static size_t chain_joints(chainer *C, size_t len, int closed)
{
    plist *kept = C->kept;
    size_t q, k, pairs = closed ? len : len - 1;
    for (q = 0; q < pairs; ++q) {
        const tpiece *pa = &kept->p[C->idx[q]], *pb = &kept->p[C->idx[(q + 1) % len]];
        if (len > 1 && (pa->cut_end || pb->cut_start)) {
            double phi = kerf__trim_crossing_angle(pa, pb);
            if (phi >= KERF_TRIM_CORNER && phi < *C->sharpest) *C->sharpest = phi;
        }
    }
    for (k = 0; k < pairs; ++k) {
        tpiece *a = &kept->p[C->idx[k]], *b = &kept->p[C->idx[(k + 1) % len]];
        double mx = 0.5 * (a->pts[2 * a->degree] + b->pts[0]), my = 0.5 * (a->pts[2 * a->degree + 1] + b->pts[1]);
        a->pts[2 * a->degree] = b->pts[0] = mx;
        a->pts[2 * a->degree + 1] = b->pts[1] = my;
    }
    len = collapse_tiny(kept, C->idx, len, closed, KERF_TRIM_TINY * C->tol);
    for (k = 0; k < len; ++k) C->v[k] = kerf__trim_pview(&kept->p[C->idx[k]]);
    return len;
}

/* A closed chain smaller (after snapping) than the chaining distance with
 * no area is no loop; other small loops are holes or islands of the offset
 * (three offsets that just fail to cover a spot leave one of a few tol) or
 * what is left of a swallowtail whose pieces all lie within tol of |d|,
 * which region_offset tells apart by the side of the input they lie on
 * (drop_wrong_side). */
static int no_loop(const chainer *C, size_t len)
{
    double lo[2] = { HUGE_VAL, HUGE_VAL }, hi[2] = { -HUGE_VAL, -HUGE_VAL }, bl[2], bh[2];
    size_t k, q;
    for (k = 0; k < len; ++k) {
        kerf_bezier_bbox_hull(&C->v[k], bl, bh, NULL);
        for (q = 0; q < 2; ++q) {
            lo[q] = fmin(lo[q], bl[q]);
            hi[q] = fmax(hi[q], bh[q]);
        }
    }
    return hypot(hi[0] - lo[0], hi[1] - lo[1]) < C->jtol && no_area(C->v, len);
}

/* Room for one more loop; nonzero when out of memory. */
static int loops_room(chainer *C)
{
    kerf_curve **nlp;
    if (C->nl < C->cap) return 0;
    nlp = (kerf_curve **)kerf__enlarge(C->alloc, C->loops, C->nl, 2 * C->cap, sizeof *nlp);
    if (!nlp) return -1;
    C->loops = nlp;
    C->cap *= 2;
    return 0;
}

/* The fillets' buffers for a chain of len pieces; nonzero when out of
 * memory. */
static int fillet_room(chainer *C, size_t len)
{
    const kerf_allocator *alloc = C->alloc;
    if (C->fcap >= len) return 0;
    kerf__free(alloc, C->afrom);
    kerf__free(alloc, C->fv);
    kerf__free(alloc, C->fp);
    kerf__free(alloc, C->fdrop);
    C->fcap = 2 * len;
    C->afrom = (size_t *)kerf__alloc(alloc, 2 * C->fcap * sizeof *C->afrom);
    C->fv = (kerf_bezier *)kerf__alloc(alloc, 3 * C->fcap * sizeof *C->fv);
    C->fp = (tpiece **)kerf__alloc(alloc, C->fcap * sizeof *C->fp);
    C->fdrop = (unsigned char *)kerf__alloc(alloc, C->fcap);
    return !C->afrom || !C->fv || !C->fp || !C->fdrop ? -1 : 0;
}

/* The chain as loop C->loops[C->nl] with its corners at the cuts rounded:
 * fillets first (they shorten pieces in place, drop those they bridge and
 * append arcs), then the views in loop order, each arc after the piece it
 * follows. */
static kerf_status fillet_chain(chainer *C, size_t len, int closed)
{
    size_t k, q, m = 0, joints = closed ? len : len - 1;
    tpiece **fp;
    if (fillet_room(C, len)) return KERF_ERR_NOMEM;
    fp = C->fp;
    C->arcs.count = 0;
    for (k = 0; k < len; ++k) {
        fp[k] = &C->kept->p[C->idx[k]];
        C->fdrop[k] = 0;
        C->afrom[2 * k] = C->afrom[2 * k + 1] = 0; /* arcs [from, to) after position k */
    }
    for (k = 0; k < joints; ++k) {
        size_t from = C->arcs.count, at = 0;
        int r;
        if (C->fdrop[k] || C->fdrop[(k + 1) % len] || !(fp[k]->cut_end || fp[(k + 1) % len]->cut_start)) continue;
        r = kerf__trim_fillet_corner(fp, len, closed, k, C->fdrop, C->fillet, &C->arcs, &at);
        if (r < 0) return KERF_ERR_NOMEM;
        if (r > 0) {
            C->afrom[2 * at] = from;
            C->afrom[2 * at + 1] = C->arcs.count;
        }
    }
    for (k = 0; k < len; ++k) {
        if (C->fdrop[k]) continue;
        C->fv[m++] = kerf__trim_pview(fp[k]);
        for (q = C->afrom[2 * k]; q < C->afrom[2 * k + 1]; ++q) C->fv[m++] = kerf__trim_pview(&C->arcs.p[q]);
    }
    return kerf_curve_from_beziers(m, C->fv, closed, C->alloc, &C->loops[C->nl], NULL);
}

/* The newest loop untangled, and a closed one that touches itself split at
 * the contact (the parts checked again, as the joint moved). */
static kerf_status split_pinches(chainer *C, int closed)
{
    size_t q = C->nl - 1;
    kerf_status st = kerf__trim_untangle(&C->loops[C->nl - 1], C->tol, C->alloc);
    if (st < 0 || !closed) return st;
    while (q < C->nl) {
        kerf_curve *pa = NULL, *pb = NULL;
        int sp = kerf__trim_split_pinch(C->loops[q], KERF_TRIM_PINCH * C->tol, C->alloc, &pa, &pb);
        if (sp < 0) return KERF_ERR_NOMEM;
        if (sp == 0) {
            ++q;
            continue;
        }
        if (loops_room(C)) {
            kerf_curve_free(pa);
            kerf_curve_free(pb);
            return KERF_ERR_NOMEM;
        }
        kerf_curve_free(C->loops[q]);
        C->loops[q] = pa;
        C->loops[C->nl++] = pb;
        st = kerf__trim_untangle(&C->loops[q], C->tol, C->alloc);
        if (st >= 0) st = kerf__trim_untangle(&C->loops[C->nl - 1], C->tol, C->alloc);
        if (st < 0) return st;
    }
    return st;
}

/* One chain from kept piece i, made a loop (or dropped as none). */
static kerf_status chain_from(chainer *C, size_t i)
{
    double start[2], end[2];
    int closed;
    kerf_status st;
    size_t len = walk_chain(C, i, start, end, &closed);
    len = cut_spur(C, len, start, end, &closed);
    len = chain_joints(C, len, closed);
    if (closed && no_loop(C, len)) return KERF_OK;
    if (loops_room(C)) return KERF_ERR_NOMEM;
    if (C->fillet > 0 && len > 1)
        st = fillet_chain(C, len, closed);
    else
        st = kerf_curve_from_beziers(len, C->v, closed, C->alloc, &C->loops[C->nl], NULL);
    if (st < 0) return st;
    ++C->nl;
    return split_pinches(C, closed);
}

static void chainer_free(chainer *C)
{
    const kerf_allocator *alloc = C->alloc;
    size_t i;
    for (i = 0; i < C->nl; ++i) kerf_curve_free(C->loops[i]);
    kerf__trim_plist_free(&C->arcs);
    kerf__free(alloc, C->afrom);
    kerf__free(alloc, C->fv);
    kerf__free(alloc, C->fp);
    kerf__free(alloc, C->fdrop);
    kerf__free(alloc, C->used);
    kerf__free(alloc, C->v);
    kerf__free(alloc, C->idx);
    kerf__free(alloc, C->loops);
    kerf__free(alloc, C->starts);
    kerf__boxtree_free(C->sx.tree);
}

kerf_status kerf__trim_build_loops(plist *kept, double jtol, double tol, double fillet, int join_open,
                                   const kerf_allocator *alloc, kerf_region *out, double *sharpest)
{
    size_t n = kept->count, oi;
    kerf_status st = KERF_OK;
    chainer C;
    memset(&C, 0, sizeof C);
    C.kept = kept;
    C.jtol = jtol;
    C.tol = tol;
    C.fillet = fillet;
    C.join_open = join_open;
    C.alloc = alloc;
    C.sharpest = sharpest;
    C.arcs.alloc = alloc;
    C.cap = 16;
    C.used = (unsigned char *)kerf__alloc(alloc, n ? n : 1);
    C.v = (kerf_bezier *)kerf__alloc(alloc, (n ? n : 1) * sizeof *C.v);
    C.idx = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof *C.idx);
    C.loops = (kerf_curve **)kerf__alloc(alloc, C.cap * sizeof *C.loops);
    if (!C.used || !C.v || !C.loops || !C.idx) st = KERF_ERR_NOMEM;
    if (st >= 0) {
        memset(C.used, 0, n ? n : 1);
        if (start_index_build(&C.sx, kept, alloc) != 0) st = KERF_ERR_NOMEM;
    }
    if (st >= 0 && join_open && n > 1 && open_starts(&C)) st = KERF_ERR_NOMEM;
    for (oi = 0; oi < n && st >= 0; ++oi) {
        size_t i = C.starts ? C.starts[oi] : oi;
        if (!C.used[i]) st = chain_from(&C, i);
    }
    if (st >= 0 && join_open && join_open_chains(C.loops, &C.nl, 1e-3 * jtol, alloc)) st = KERF_ERR_NOMEM;
    if (st >= 0) {
        out->loops = (kerf_curve **)kerf__alloc(alloc, (C.nl ? C.nl : 1) * sizeof(kerf_curve *));
        if (!out->loops) st = KERF_ERR_NOMEM;
    }
    if (st >= 0) {
        if (C.nl) memcpy(out->loops, C.loops, C.nl * sizeof(kerf_curve *));
        out->count = C.nl;
        C.nl = 0;
    }
    chainer_free(&C);
    return st;
}

/* How many ends of kept pieces other than skip lie within eps of x. */
static int ends_near(const plist *kept, size_t skip, const double *x, double eps)
{
    size_t j;
    int a, count = 0;
    for (j = 0; j < kept->count; ++j)
        for (a = 0; a < 2 && j != skip; ++a) {
            double y[2];
            kerf__trim_pend(&kept->p[j], a, y);
            if (hypot(x[0] - y[0], x[1] - y[1]) <= eps) ++count;
        }
    return count;
}

/* Next to a cusp of the raw offset the swallowtail is thinner than the
 * classification's margin, and a sliver of it can be kept: a kept offset
 * piece with one end where a kept evolute piece ends (the evolute ends at
 * the cusp, and the boundary runs on along it) and its other end at no kept
 * piece (the sliver's continuation was dropped) is removed from kept when
 * its extent is below jtol, or below KERF_TRIM_SLIVER_MAX jtol when another
 * kept piece goes on from the cusp too (the evolute is tangent to the
 * backward branch there, and a spurious crossing of the two can cut a
 * longer sliver); the chaining would otherwise take it at the cusp and
 * bridge from its other end to the evolute, moving that end, or leave an
 * open chain. */
#define KERF_TRIM_SLIVER_MAX 100.0
void kerf__trim_drop_cusp_slivers(plist *kept, double jtol)
{
    size_t i, j, n = kept->count, w = 0;
    double eps = 1e-3 * jtol;
    unsigned char *drop;
    int any = 0;
    for (i = 0; i < n && !any; ++i) any = kept->p[i].kind == PIECE_EVOLUTE;
    if (!any) return;
    drop = (unsigned char *)kerf__alloc(kept->alloc, n);
    if (!drop) return; /* (a cleanup: without memory the slivers stay) */
    for (i = 0; i < n; ++i) {
        const tpiece *p = &kept->p[i];
        int a;
        drop[i] = 0;
        if (p->kind != PIECE_OFFSET || !(kerf__trim_box_diag(p->box) < KERF_TRIM_SLIVER_MAX * jtol)) continue;
        for (a = 0; a < 2 && !drop[i]; ++a) {
            double x[2], o[2];
            int at_evolute = 0;
            kerf__trim_pend(p, a, x);
            for (j = 0; j < n && !at_evolute; ++j) {
                int b;
                if (kept->p[j].kind != PIECE_EVOLUTE) continue;
                for (b = 0; b < 2 && !at_evolute; ++b) {
                    double y[2];
                    kerf__trim_pend(&kept->p[j], b, y);
                    at_evolute = hypot(x[0] - y[0], x[1] - y[1]) <= eps;
                }
            }
            kerf__trim_pend(p, 1 - a, o);
            /* a dead end; a longer one only where the boundary has another
             * way on from the cusp than the evolute (a spurious crossing of
             * the evolute and the backward branch, tangent at the cusp, can
             * leave a sliver of many tol there) */
            drop[i] = at_evolute && ends_near(kept, i, o, eps) == 0 &&
                      (kerf__trim_box_diag(p->box) < jtol || ends_near(kept, i, x, eps) >= 2);
        }
    }
    for (i = 0; i < n; ++i)
        if (!drop[i]) kept->p[w++] = kept->p[i];
    kept->count = w;
    kerf__free(kept->alloc, drop);
}
