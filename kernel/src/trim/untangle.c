/*
 * trim/untangle.c - loops repaired after chaining: a loop crossing itself
 * within KERF_TRIM_TANGLE tol has the small side of each crossing cut out
 * (untangle), a loop touching itself is split in two (split_pinch).
 *
 * Takes one assembled loop; gives chain.c the loop (or loops) without the
 * crossing (trimming.md, "Untangling and pinches").
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "trim_internal.h"

/* A loop with a piece smaller than KERF_TRIM_TANGLE tol is checked for
 * crossing itself; the side of each crossing whose control points fit in a
 * box of that diagonal is cut out (untangle). */
#define KERF_TRIM_TANGLE 4.0

/* ... and so is a loop whose control polygon turns back somewhere: the
 * cosine of the angle between consecutive legs below KERF_TRIM_REVERSE. */
#define KERF_TRIM_REVERSE (-0.95)

typedef struct {
    double a, b;
} span;

static int cmp_span(const void *x, const void *y)
{
    double a = ((const span *)x)->a, b = ((const span *)y)->a;
    return a < b ? -1 : (a > b ? 1 : 0);
}

/* The part [a, b] of segment i of c (chain parameters, clamped to the
 * segment) as control points and weights; returns its degree, or -1 when the
 * segment and [a, b] do not overlap. */
int kerf__trim_part_of(const kerf_curve *c, size_t i, double a, double b, double *pts, double *w)
{
    kerf_bezier s;
    double sa, sb, ua, ub;
    size_t k;
    kerf_curve_segment(c, i, &s, &sa, &sb, NULL);
    if (!(b > sa && a < sb)) return -1;
    ua = a <= sa ? 0.0 : (a - sa) / (sb - sa);
    ub = b >= sb ? 1.0 : (b - sa) / (sb - sa);
    if (!(ub > ua) || kerf_bezier_subsegment(&s, ua, ub, pts, w, NULL) != KERF_OK) return -1;
    if (!s.weights)
        for (k = 0; k <= s.degree; ++k) w[k] = 1.0;
    return (int)s.degree;
}

/* Diagonal of the box of the control points of the part [a, b] of c. */
static double part_extent(const kerf_curve *c, double a, double b)
{
    double box[4] = BOX_EMPTY, pts[(KERF_MAX_DEGREE + 1) * 2], w[KERF_MAX_DEGREE + 1];
    size_t i, last = kerf__curve_locate(c, b);
    for (i = kerf__curve_locate(c, a); i <= last; ++i) {
        int deg = kerf__trim_part_of(c, i, a, b, pts, w);
        if (deg >= 0) kerf__trim_box_add(box, pts, (size_t)deg + 1);
    }
    return kerf__trim_box_diag(box);
}

/* Whether the direction b turns back from a: cos(a, b) < KERF_TRIM_REVERSE
 * (< 0), without square roots. */
static int turns_back(const double *a, const double *b)
{
    double dot = a[0] * b[0] + a[1] * b[1];
    return dot < 0 && dot * dot > KERF_TRIM_REVERSE * KERF_TRIM_REVERSE * (a[0] * a[0] + a[1] * a[1]) *
                                       (b[0] * b[0] + b[1] * b[1]);
}

/* Cut out of *loop the small sides of its self-crossings.  Where a raw
 * offset collapses almost to a point (an input arc whose radius is within
 * rounding of |d|), its two cusps are so close that the swallowtail between
 * them is far below tol: its branches run within rounding of each other,
 * cross at every few ulps, and no piece of it is nearer to the input than
 * |d| - KERF_TRIM_KEEP tol, so all of them are kept and chained into a
 * loop that crosses itself.  Each crossing s < t whose loop part [s, t] (or,
 * closed, the rest) has control points within a box of diagonal
 * KERF_TRIM_TANGLE tol marks that part; the union of the marked parts is cut
 * out and the parts left meet at the middle of the cut's ends.  Only loops
 * with a piece that small are checked (a swallowtail's pieces are).  Returns
 * KERF_OK (also when nothing changed) or an error; *loop is replaced only on
 * success. */
/* Whether loop c may cross itself where untangle looks: a segment within
 * a box of diagonal lim, or a control polygon that turns back (across
 * joints too): a cusp of the raw offset that survived within tol, or a fit
 * with a hook next to one -- the two branches there run within tol of each
 * other and may cross. */
static int tangle_suspect(const kerf_curve *c, double lim)
{
    size_t n = kerf_curve_segment_count(c), i, j;
    double prev[2] = { 0.0, 0.0 }, first[2] = { 0.0, 0.0 };
    int have = 0, small = 0;
    kerf_bezier s;
    for (i = 0; i < n && !small; ++i) {
        double b[4] = BOX_EMPTY;
        kerf_curve_segment(c, i, &s, NULL, NULL, NULL);
        kerf__trim_box_add(b, s.points, s.degree + 1);
        small = kerf__trim_box_diag(b) <= lim;
    }
    if (small) return 1;
    for (i = 0; i < n && !small; ++i) {
        kerf_curve_segment(c, i, &s, NULL, NULL, NULL);
        for (j = 0; j < s.degree && !small; ++j) {
            double l[2], ll;
            l[0] = s.points[2 * j + 2] - s.points[2 * j];
            l[1] = s.points[2 * j + 3] - s.points[2 * j + 1];
            ll = l[0] * l[0] + l[1] * l[1];
            if (!(ll > 0)) continue;
            if (have) small = turns_back(prev, l);
            if (!have) {
                first[0] = l[0];
                first[1] = l[1];
            }
            prev[0] = l[0];
            prev[1] = l[1];
            have = 1;
        }
    }
    if (kerf_curve_is_closed(c) && have && !small) small = turns_back(prev, first);
    return small;
}

/* The self-intersections of c into a fresh *x (their count *cnt): the
 * status of kerf_curve_self_intersect, KERF_ERR_NOMEM when out of memory. */
static kerf_status tangle_hits(const kerf_curve *c, double tol, const kerf_allocator *alloc, kerf_intersection **x,
                               size_t *cnt)
{
    size_t cap = 64;
    kerf_status st;
    for (;;) {
        kerf_report rep = KERF_REPORT_INIT;
        *x = (kerf_intersection *)kerf__alloc(alloc, cap * sizeof **x);
        if (!*x) return KERF_ERR_NOMEM;
        st = kerf_curve_self_intersect(c, tol / KERF_TRIM_ISECT, alloc, *x, cap, cnt, &rep);
        if (st != KERF_ERR_BUFFER || rep.index <= (int64_t)cap) return st;
        kerf__free(alloc, *x);
        *x = NULL;
        cap = (size_t)rep.index;
    }
}

/* The spans [a, b] of chain parameter cut out at the cnt crossings x: the
 * side of each crossing within lim (the rest of a closed loop as two
 * spans), sorted and merged; their count. */
static size_t tangle_spans(const kerf_curve *c, const kerf_intersection *x, size_t cnt, double lim, double lo,
                           double hi, span *sp)
{
    int closed = kerf_curve_is_closed(c);
    size_t k, m, nsp = 0;
    for (k = 0; k < cnt; ++k) {
        double a = fmin(x[k].s, x[k].t), b = fmax(x[k].s, x[k].t), ein = part_extent(c, a, b);
        double eout = closed ? fmax(part_extent(c, b, hi), part_extent(c, lo, a)) : HUGE_VAL;
        if (ein <= eout && ein <= lim) {
            sp[nsp].a = a;
            sp[nsp++].b = b;
        } else if (eout < ein && eout <= lim) {
            /* the rest of the closed loop: [b, hi] and [lo, a] */
            sp[nsp].a = b;
            sp[nsp++].b = hi;
            sp[nsp].a = lo;
            sp[nsp++].b = a;
        }
    }
    if (nsp == 0) return 0;
    qsort(sp, nsp, sizeof *sp, cmp_span);
    for (k = 1, m = 1; k < nsp; ++k) {
        if (sp[k].a <= sp[m - 1].b)
            sp[m - 1].b = fmax(sp[m - 1].b, sp[k].b);
        else
            sp[m++] = sp[k];
    }
    return m;
}

/* The parts left between the m cut spans, in loop order: between the
 * cuts, and (closed) the one across the closing joint as the last (past
 * hi: it wraps to lo); their count. */
static size_t tangle_gaps(int closed, const span *sp, size_t m, double lo, double hi, span *gaps)
{
    size_t k, ng = 0;
    if (!closed && sp[0].a > lo) {
        gaps[ng].a = lo;
        gaps[ng++].b = sp[0].a;
    }
    for (k = 0; k + 1 < m; ++k) {
        gaps[ng].a = sp[k].b;
        gaps[ng++].b = sp[k + 1].a;
    }
    if (sp[m - 1].b < hi || (closed && sp[0].a > lo)) {
        gaps[ng].a = sp[m - 1].b;
        gaps[ng++].b = closed ? sp[0].a + (hi - lo) : hi;
    }
    return ng;
}

/* Views a and b meet at the middle of a's end and b's start. */
static void meet_middle(kerf_bezier *pa, kerf_bezier *pb)
{
    double *ea = (double *)pa->points + 2 * pa->degree, *eb = (double *)pb->points;
    ea[0] = eb[0] = 0.5 * (ea[0] + eb[0]);
    ea[1] = eb[1] = 0.5 * (ea[1] + eb[1]);
}

/* The segments of c within the ng gaps into views (their points in pts,
 * weights in wts, room for n + 2 ng segments), each gap meeting the one
 * before at the middle of the cut's ends: their count. */
static size_t gap_views(const kerf_curve *c, const span *gaps, size_t ng, double lo, double hi, double *pts,
                        double *wts, kerf_bezier *views)
{
    size_t n = kerf_curve_segment_count(c), g, i, k, m = 0;
    for (g = 0; g < ng; ++g) {
        size_t first = m;
        int turn;
        for (turn = 0; turn < 2; ++turn) {
            /* a gap past hi continues from lo */
            double a = turn ? lo : gaps[g].a, b = turn ? gaps[g].b - (hi - lo) : fmin(gaps[g].b, hi);
            if (turn && gaps[g].b <= hi) break;
            for (i = 0; i < n; ++i) {
                double *P = pts + m * (KERF_MAX_DEGREE + 1) * 2, *W = wts + m * (KERF_MAX_DEGREE + 1);
                int deg = kerf__trim_part_of(c, i, a, b, P, W);
                if (deg < 0) continue;
                views[m].degree = (size_t)deg;
                views[m].dim = 2;
                views[m].points = P;
                views[m].weights = W;
                ++m;
            }
        }
        if (m > first && g > 0) meet_middle(&views[first - 1], &views[first]);
    }
    if (kerf_curve_is_closed(c) && m > 1) meet_middle(&views[m - 1], &views[0]);
    for (k = 0; k < m; ++k) {
        size_t q, rational = 0;
        for (q = 0; q <= views[k].degree; ++q) rational |= views[k].weights[q] != 1.0;
        if (!rational) views[k].weights = NULL;
    }
    return m;
}

/* *loop rebuilt from its parts in the ng gaps (unchanged when that
 * fails). */
static kerf_status tangle_rebuild(kerf_curve **loop, const span *gaps, size_t ng, double lo, double hi,
                                  const kerf_allocator *alloc)
{
    kerf_curve *c = *loop, *nc = NULL;
    size_t n = kerf_curve_segment_count(c), m;
    double *pts = (double *)kerf__alloc(alloc, (n + 2 * ng) * (KERF_MAX_DEGREE + 1) * 2 * sizeof *pts);
    double *wts = (double *)kerf__alloc(alloc, (n + 2 * ng) * (KERF_MAX_DEGREE + 1) * sizeof *wts);
    kerf_bezier *views = (kerf_bezier *)kerf__alloc(alloc, (n + 2 * ng) * sizeof *views);
    kerf_status st = KERF_OK;
    if (!pts || !wts || !views) {
        st = KERF_ERR_NOMEM;
    } else {
        m = gap_views(c, gaps, ng, lo, hi, pts, wts, views);
        if (m > 0 && kerf_curve_from_beziers(m, views, kerf_curve_is_closed(c), alloc, &nc, NULL) == KERF_OK) {
            kerf_curve_free(c);
            *loop = nc;
        }
    }
    kerf__free(alloc, pts);
    kerf__free(alloc, wts);
    kerf__free(alloc, views);
    return st;
}

kerf_status kerf__trim_untangle(kerf_curve **loop, double tol, const kerf_allocator *alloc)
{
    kerf_curve *c = *loop;
    size_t n = kerf_curve_segment_count(c), cnt = 0, m, ng;
    int closed = kerf_curve_is_closed(c);
    double lo, hi, lim = KERF_TRIM_TANGLE * tol, dummy;
    kerf_intersection *x = NULL;
    span *sp, *gaps;
    kerf_bezier s;
    kerf_status st;
    if (!tangle_suspect(c, lim)) return KERF_OK;
    kerf_curve_segment(c, 0, &s, &lo, &dummy, NULL);
    kerf_curve_segment(c, n - 1, &s, &dummy, &hi, NULL);
    st = tangle_hits(c, tol, alloc, &x, &cnt);
    if (st < 0 || cnt == 0) {
        kerf__free(alloc, x);
        return st == KERF_ERR_NOMEM ? st : KERF_OK;
    }
    sp = (span *)kerf__alloc(alloc, 2 * cnt * sizeof *sp);
    if (!sp) {
        kerf__free(alloc, x);
        return KERF_ERR_NOMEM;
    }
    m = tangle_spans(c, x, cnt, lim, lo, hi, sp);
    kerf__free(alloc, x);
    if (m == 0) {
        kerf__free(alloc, sp);
        return KERF_OK;
    }
    gaps = (span *)kerf__alloc(alloc, (m + 2) * sizeof *gaps);
    if (!gaps) {
        kerf__free(alloc, sp);
        return KERF_ERR_NOMEM;
    }
    ng = tangle_gaps(closed, sp, m, lo, hi, gaps);
    kerf__free(alloc, sp);
    st = ng ? tangle_rebuild(loop, gaps, ng, lo, hi, alloc) : KERF_OK;
    kerf__free(alloc, gaps);
    return st;
}

int kerf__trim_cmp_joint(const void *a, const void *b)
{
    double x = ((const joint_pt *)a)->x, y = ((const joint_pt *)b)->x;
    return x < y ? -1 : (x > y ? 1 : 0);
}

/* A closed loop that passes twice through one point -- two joints that are
 * not neighbours, each with at least two segments between them either way,
 * within eps of each other -- is two loops touching there (where offsets
 * touch tangentially both raw pieces are cut at the contact, and chaining
 * may turn from one onto the other).  Splits c into *a and *b (both new;
 * the joint moved to the two points' middle) and returns 1; 0 when c has no
 * such point; -1 when out of memory. */
int kerf__trim_split_pinch(const kerf_curve *c, double eps, const kerf_allocator *alloc, kerf_curve **a,
                           kerf_curve **b)
{
    size_t n = kerf_curve_segment_count(c), i, j, k0 = 0, m0 = 0;
    joint_pt Js[64], *J = Js;
    segcopy sc;
    double P[2] = { 0.0, 0.0 };
    int found = 0, r = 1;
    if (n < 4) return 0;
    if (n > 64 && !(J = (joint_pt *)kerf__alloc(alloc, n * sizeof *J))) return -1;
    for (i = 0; i < n; ++i) {
        kerf_bezier s;
        double e[2];
        kerf_curve_segment(c, i, &s, NULL, NULL, NULL);
        e[0] = s.points[2 * s.degree];
        e[1] = s.points[2 * s.degree + 1];
        J[i].x = e[0];
        J[i].y = e[1];
        J[i].k = i;
    }
    /* pairs by a sweep over x (all pairs, x first, when there are few) */
    if (n > 64) qsort(J, n, sizeof *J, kerf__trim_cmp_joint);
    for (i = 0; i < n && !found; ++i)
        for (j = i + 1; j < n && (n <= 64 || J[j].x - J[i].x <= eps) && !found; ++j) {
            size_t k = J[i].k < J[j].k ? J[i].k : J[j].k, m = J[i].k < J[j].k ? J[j].k : J[i].k;
            if (fabs(J[j].x - J[i].x) > eps || m - k < 2 || n - (m - k) < 2 ||
                hypot(J[j].x - J[i].x, J[j].y - J[i].y) > eps)
                continue;
            k0 = k;
            m0 = m;
            P[0] = 0.5 * (J[i].x + J[j].x);
            P[1] = 0.5 * (J[i].y + J[j].y);
            found = 1;
        }
    if (J != Js) kerf__free(alloc, J);
    if (!found) return 0;
    if (kerf__trim_segcopy_new(&sc, n, alloc)) {
        kerf__trim_segcopy_free(&sc, alloc);
        return -1;
    }
    /* the segments in the order [k0+1 .. m0] (the first loop), then
     * [m0+1 .. n-1, 0 .. k0] (the second) */
    for (i = 0; i < n; ++i) {
        kerf_bezier s;
        kerf_curve_segment(c, (k0 + 1 + i) % n, &s, NULL, NULL, NULL);
        kerf__trim_segcopy_set(&sc, i, &s, 0);
    }
    {
        size_t na = m0 - k0, ends[4], q;
        kerf_status sa, sb = KERF_OK;
        /* the first and last segment of either loop meet at P */
        ends[0] = 0;
        ends[1] = na - 1;
        ends[2] = na;
        ends[3] = n - 1;
        for (q = 0; q < 4; ++q) {
            double *x = kerf__trim_segcopy_end(&sc, ends[q], q % 2);
            x[0] = P[0];
            x[1] = P[1];
        }
        *a = *b = NULL;
        sa = kerf_curve_from_beziers(na, sc.v, 1, alloc, a, NULL);
        if (sa == KERF_OK) sb = kerf_curve_from_beziers(n - na, sc.v + na, 1, alloc, b, NULL);
        if (sa != KERF_OK || sb != KERF_OK) {
            /* (not out of memory: the loop stays as it is) */
            kerf_curve_free(*a);
            kerf_curve_free(*b);
            *a = *b = NULL;
            r = sa == KERF_ERR_NOMEM || sb == KERF_ERR_NOMEM ? -1 : 0;
        }
    }
    kerf__trim_segcopy_free(&sc, alloc);
    return r;
}
