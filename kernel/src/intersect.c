/*
 * intersect.c - intersections of planar Bézier segments and chains, and
 * Lasser's angle criterion.
 *
 * Method.  Two segments: recursive subdivision of the pair (the larger piece
 * split at its middle) while their control-point boxes, grown by tol/2,
 * overlap; a pair whose pieces are both flat (control points within
 * KERF_ISECT_FLAT of their chords, relative to the chord) or both smaller
 * than tol gives a candidate: the chords' intersection if they cross, else
 * the pieces' middles.  Candidates are refined by Newton on A(s) - B(t) = 0
 * (2x2, parameters clamped to the segments), kept when |A(s) - B(t)| <= tol,
 * and merged when their points lie within tol (a tangential contact gives a
 * cluster of candidates and one intersection).  A self-intersection of one
 * segment is only possible when Lasser's criterion fails (sum of exterior
 * angles of the control polygon > pi, seed 000 / Lasser 1989); then the
 * segment is split in two and the halves are intersected, the shared middle
 * point excluded.  References: Sederberg & Nishita, "Curve intersection using
 * Bézier clipping", CAD 22 (1990); Lane & Riesenfeld (1980); seed 002
 * 13.11-13.14.
 */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

/* Flatness for the chord shortcut: control points within this fraction of
 * the chord length from the chord. */
#define KERF_ISECT_FLAT 1e-7
/* Subdivision depth limit (2^-50 of the parameter range). */
#define KERF_ISECT_MAX_DEPTH 50
/* Candidates kept before overlapping curves are declared degenerate. */
#define KERF_ISECT_MAX_CANDIDATES 4096
/* Pairs of pieces the subdivision visits before the curves are declared
 * overlapping: two copies of one cubic at tol 1e-9 pair about 2^k pieces
 * at level k, 2^33 before any is as small as tol (the fuzzer's hang); a
 * transversal crossing visits some 4 per level (200 to the depth limit),
 * and the trimming's tangential contacts a few thousand.  2^18 pairs cost
 * some 0.1 s. */
#define KERF_ISECT_MAX_PAIRS 262144L
/* The transversal shortcut: a pair of pieces each within this fraction of
 * its chord from the chord, whose tangent directions (the cones of their
 * control polygons' edges) stay at least KERF_ISECT_CONE_GAP radians apart,
 * crosses at most once; where the chords cross well inside both (within
 * KERF_ISECT_CHORD_IN of their ends as a fraction) that one candidate goes
 * to Newton, which converges from there (the Jacobian's columns are that
 * far from parallel).  The pair of a transversal crossing is settled some
 * 12 levels sooner: subdividing on to tol took some 40 000 pairs for the
 * 14 crossings of a 6-cubic chain's offset. */
#define KERF_ISECT_CLIP_FLAT 1e-2
#define KERF_ISECT_CONE_GAP 0.2
#define KERF_ISECT_CHORD_IN 0.05
/* Newton iterations of the refinement. */
#define KERF_ISECT_NEWTON 40

typedef struct {
    size_t n, stride;
    int rational;
    double h[KERF_SEG_DOUBLES];
    double s0, s1; /* the piece's range of the original parameter */
} piece;

typedef struct {
    double s, t;
} cand;

typedef struct {
    cand *c;
    size_t count, cap;
    int overflow;
    long left; /* pairs still to visit (KERF_ISECT_MAX_PAIRS) */
    double tol;
    /* a shared joint to stay away from: 1 = end of A at start of B,
     * 2 = start of A at end of B, 0 = none */
    int joint;
    double ja, jb; /* the joint's parameters on A and B */
    double jlim;   /* box size below which joint pairs are dropped */
} cand_list;

/* Pairs of sub-pieces that both contain a shared joint are dropped once both
 * are smaller than max(KERF_ISECT_JOINT tol, 4 L^(1/3) tol^(2/3)), L the
 * pieces' size: near a joint the two curves may run within tol of each other
 * (at an ordinary cusp both branches leave in the same direction and separate
 * like x^(3/2), so they stay within tol for a length ~ L^(1/3) tol^(2/3)), and
 * intersections that close to the joint are the joint itself. */
#define KERF_ISECT_JOINT 1000.0

static void piece_init(piece *p, const kerf_bezier *b)
{
    p->n = b->degree;
    p->rational = b->weights != NULL;
    p->stride = kerf__pack(b, p->h);
    p->s0 = 0.0;
    p->s1 = 1.0;
}

static void piece_point(const piece *p, size_t i, double *x)
{
    const double *r = p->h + i * p->stride;
    double w = p->rational ? r[2] : 1.0;
    x[0] = r[0] / w;
    x[1] = r[1] / w;
}

static void piece_box(const piece *p, double *lo, double *hi)
{
    size_t i;
    double x[2];
    piece_point(p, 0, x);
    lo[0] = hi[0] = x[0];
    lo[1] = hi[1] = x[1];
    for (i = 1; i <= p->n; ++i) {
        piece_point(p, i, x);
        lo[0] = fmin(lo[0], x[0]);
        hi[0] = fmax(hi[0], x[0]);
        lo[1] = fmin(lo[1], x[1]);
        hi[1] = fmax(hi[1], x[1]);
    }
}

static void piece_split(const piece *p, piece *l, piece *r)
{
    double m = 0.5 * (p->s0 + p->s1);
    /* the header only: split_rows writes the rows (h is KERF_SEG_DOUBLES long) */
    l->n = r->n = p->n;
    l->stride = r->stride = p->stride;
    l->rational = r->rational = p->rational;
    kerf__split_rows(p->n, p->stride, p->h, 0.5, l->h, r->h);
    l->s0 = p->s0;
    l->s1 = m;
    r->s0 = m;
    r->s1 = p->s1;
}

/* A piece's chord: its end points into a, b, their difference, its length. */
static double piece_chord(const piece *p, double *a, double *b, double *dx, double *dy)
{
    piece_point(p, 0, a);
    piece_point(p, p->n, b);
    *dx = b[0] - a[0];
    *dy = b[1] - a[1];
    return hypot(*dx, *dy);
}

/* Max distance of the control points from the chord, relative to the chord. */
static int piece_flat(const piece *p, double *a, double *b)
{
    double dx, dy, L = piece_chord(p, a, b, &dx, &dy), worst = 0.0, x[2];
    size_t i;
    if (!(L > 0)) return 0;
    for (i = 1; i < p->n; ++i) {
        piece_point(p, i, x);
        worst = fmax(worst, fabs((x[0] - a[0]) * dy - (x[1] - a[1]) * dx) / L);
        /* a control polygon folding back along the chord is not flat */
        if (((x[0] - a[0]) * dx + (x[1] - a[1]) * dy) < -KERF_ISECT_FLAT * L * L) return 0;
    }
    return worst <= KERF_ISECT_FLAT * L;
}

/* Whether p lies within flat |chord| of its chord, and its control
 * polygon runs forward along it; the angles of its edges from the chord
 * into *lo .. *hi, its chord's direction into *dir. */
static int piece_cone(const piece *p, double flat, double *lo, double *hi, double *dir)
{
    double a[2], b[2], x[2], prev[2], dx, dy, L = piece_chord(p, a, b, &dx, &dy);
    size_t i;
    if (!(L > 0)) return 0;
    *dir = atan2(dy, dx);
    *lo = HUGE_VAL;
    *hi = -HUGE_VAL;
    prev[0] = a[0];
    prev[1] = a[1];
    for (i = 1; i <= p->n; ++i) {
        double ex, ey, along, across;
        piece_point(p, i, x);
        if (i < p->n && fabs((x[0] - a[0]) * dy - (x[1] - a[1]) * dx) > flat * L * L) return 0;
        ex = x[0] - prev[0];
        ey = x[1] - prev[1];
        along = ex * dx + ey * dy;
        across = dx * ey - dy * ex;
        if (!(along > 0)) return 0; /* an edge not forward: no cone about the chord */
        *lo = fmin(*lo, atan2(across, along));
        *hi = fmax(*hi, atan2(across, along));
        prev[0] = x[0];
        prev[1] = x[1];
    }
    return 1;
}

/* Whether A's and B's tangent lines stay apart by KERF_ISECT_CONE_GAP
 * (their cones as lines: modulo pi). */
static int cones_apart(const piece *A, const piece *B)
{
    double la, ha, da, lb, hb, db, off;
    int k;
    if (!piece_cone(A, KERF_ISECT_CLIP_FLAT, &la, &ha, &da) || !piece_cone(B, KERF_ISECT_CLIP_FLAT, &lb, &hb, &db))
        return 0;
    off = db - da; /* B's cone in A's chord frame, then modulo pi */
    for (k = -3; k <= 3; ++k) {
        double b0 = lb + off + k * KERF_PI, b1 = hb + off + k * KERF_PI;
        if (b0 < ha + KERF_ISECT_CONE_GAP && la < b1 + KERF_ISECT_CONE_GAP) return 0;
    }
    return 1;
}

static void add_cand(cand_list *cl, double s, double t)
{
    if (cl->count >= cl->cap) {
        cl->overflow = 1;
        return;
    }
    cl->c[cl->count].s = s;
    cl->c[cl->count].t = t;
    ++cl->count;
}

/* Whether P (ending at the joint) and Q (starting there) can meet only
 * within tol / 2 of the joint, so that their pair needs no subdivision
 * (drop_near removes what lies within tol of it).  With Ja = P's end,
 * Jb = Q's start and t their mean end tangent: every other control point of
 * P strictly behind the line through Ja across t, by at least mA, every
 * other one of Q strictly ahead of the parallel line through Jb.  By
 * the convex hull property (positive weights) P lies behind its line and Q
 * ahead of its own, so a common point lies in the strip between the lines,
 * of width w = max(0, (Ja - Jb).t/|t|) <= |Ja - Jb|; a point of P in it has
 * Bernstein weight at most w / mA off Ja, so it is within (w / mA) DA of Ja
 * (DA: the farthest control point of P from Ja).  Exactly one joint point
 * (w = 0): the curves share nothing else. */
static int joint_apart(const piece *P, const piece *Q, double tol)
{
    double Ja[2], Jb[2], x[2], t[2], tn, mA = HUGE_VAL, DA = 0.0, w;
    size_t k;
    if (P->n < 1 || Q->n < 1) return 0;
    piece_point(P, P->n, Ja);
    piece_point(Q, 0, Jb);
    piece_point(P, P->n - 1, x);
    t[0] = Ja[0] - x[0];
    t[1] = Ja[1] - x[1];
    piece_point(Q, 1, x);
    t[0] += x[0] - Jb[0];
    t[1] += x[1] - Jb[1];
    tn = hypot(t[0], t[1]);
    if (!(tn > 0)) return 0;
    t[0] /= tn;
    t[1] /= tn;
    for (k = 0; k < P->n; ++k) {
        double e;
        piece_point(P, k, x);
        e = -((x[0] - Ja[0]) * t[0] + (x[1] - Ja[1]) * t[1]);
        if (!(e > 0)) return 0;
        mA = fmin(mA, e);
        DA = fmax(DA, hypot(x[0] - Ja[0], x[1] - Ja[1]));
    }
    for (k = 1; k <= Q->n; ++k) {
        double e;
        piece_point(Q, k, x);
        e = (x[0] - Jb[0]) * t[0] + (x[1] - Jb[1]) * t[1];
        if (!(e > 0)) return 0;
    }
    w = fmax(0.0, (Ja[0] - Jb[0]) * t[0] + (Ja[1] - Jb[1]) * t[1]);
    return w == 0.0 || w / mA * DA <= 0.5 * tol;
}

static void recurse(cand_list *cl, const piece *A, const piece *B, int depth)
{
    double la[2], ha[2], lb[2], hb[2], ea, eb, g = 0.5 * cl->tol;
    if (cl->overflow) return;
    if (--cl->left < 0) {
        cl->overflow = 1;
        return;
    }
    piece_box(A, la, ha);
    piece_box(B, lb, hb);
    if (la[0] - g > hb[0] || lb[0] - g > ha[0] || la[1] - g > hb[1] || lb[1] - g > ha[1]) return;
    ea = fmax(ha[0] - la[0], ha[1] - la[1]);
    eb = fmax(hb[0] - lb[0], hb[1] - lb[1]);
    if (cl->joint && ((cl->joint == 1 && A->s1 == cl->ja && B->s0 == cl->jb) ||
                      (cl->joint == 2 && A->s0 == cl->ja && B->s1 == cl->jb))) {
        /* the sub-pair holding the joint: done once it provably meets only
         * there, or once both are small (see KERF_ISECT_JOINT) */
        if (cl->joint == 1 ? joint_apart(A, B, cl->tol) : joint_apart(B, A, cl->tol)) return;
        if (ea <= cl->jlim && eb <= cl->jlim) return;
    }
    if ((ea <= cl->tol && eb <= cl->tol) || depth >= KERF_ISECT_MAX_DEPTH) {
        add_cand(cl, 0.5 * (A->s0 + A->s1), 0.5 * (B->s0 + B->s1));
        return;
    }
    {
        double a0[2], a1[2], b0[2], b1[2];
        if (piece_flat(A, a0, a1) && piece_flat(B, b0, b1)) {
            /* chord against chord */
            double u[2] = { a1[0] - a0[0], a1[1] - a0[1] }, v[2] = { b1[0] - b0[0], b1[1] - b0[1] };
            double den = u[0] * v[1] - u[1] * v[0];
            if (fabs(den) > 1e-12 * hypot(u[0], u[1]) * hypot(v[0], v[1])) {
                double w[2] = { b0[0] - a0[0], b0[1] - a0[1] };
                double x = (w[0] * v[1] - w[1] * v[0]) / den, y = (w[0] * u[1] - w[1] * u[0]) / den;
                double sl = cl->tol / fmax(hypot(u[0], u[1]), 1e-300), tl = cl->tol / fmax(hypot(v[0], v[1]), 1e-300);
                if (x >= -sl && x <= 1 + sl && y >= -tl && y <= 1 + tl) {
                    x = fmin(1.0, fmax(0.0, x));
                    y = fmin(1.0, fmax(0.0, y));
                    add_cand(cl, A->s0 + x * (A->s1 - A->s0), B->s0 + y * (B->s1 - B->s0));
                }
                return;
            }
            {
                /* parallel chords: overlapping along more than 2 tol, the
                 * curves run on one another (an overflow at once: the
                 * subdivision would go on to KERF_ISECT_MAX_CANDIDATES
                 * pairs, each refined -- round joins of a mesh's corners on
                 * one circle); touching or barely overlapping: subdivided */
                double lu = hypot(u[0], u[1]), w[2] = { b0[0] - a0[0], b0[1] - a0[1] };
                double off = fabs(w[0] * u[1] - w[1] * u[0]) / lu, p0 = (w[0] * u[0] + w[1] * u[1]) / lu;
                double p1 = p0 + (v[0] * u[0] + v[1] * u[1]) / lu;
                double lo = fmax(0.0, fmin(p0, p1)), hi = fmin(lu, fmax(p0, p1));
                if (lu > 0 && off <= cl->tol && hi - lo > 2.0 * cl->tol) {
                    cl->overflow = 1;
                    return;
                }
            }
        }
    }
    if (cones_apart(A, B)) {
        /* a transversal pair: at most one crossing; one candidate where the
         * chords cross, when they do well inside both (KERF_ISECT_CLIP_FLAT) */
        double a0[2], a1[2], b0[2], b1[2], u[2], v[2], w[2], den, x, y;
        piece_point(A, 0, a0);
        piece_point(A, A->n, a1);
        piece_point(B, 0, b0);
        piece_point(B, B->n, b1);
        u[0] = a1[0] - a0[0];
        u[1] = a1[1] - a0[1];
        v[0] = b1[0] - b0[0];
        v[1] = b1[1] - b0[1];
        w[0] = b0[0] - a0[0];
        w[1] = b0[1] - a0[1];
        den = u[0] * v[1] - u[1] * v[0];
        x = (w[0] * v[1] - w[1] * v[0]) / den;
        y = (w[0] * u[1] - w[1] * u[0]) / den;
        if (x >= KERF_ISECT_CHORD_IN && x <= 1 - KERF_ISECT_CHORD_IN && y >= KERF_ISECT_CHORD_IN &&
            y <= 1 - KERF_ISECT_CHORD_IN) {
            add_cand(cl, A->s0 + x * (A->s1 - A->s0), B->s0 + y * (B->s1 - B->s0));
            return;
        }
    }
    if (ea >= eb) {
        piece l, r;
        piece_split(A, &l, &r);
        recurse(cl, &l, B, depth + 1);
        recurse(cl, &r, B, depth + 1);
    } else {
        piece l, r;
        piece_split(B, &l, &r);
        recurse(cl, A, &l, depth + 1);
        recurse(cl, A, &r, depth + 1);
    }
}

/* Point and derivative of a segment (packed rows) at u. */
static void pd(const piece *p, double u, double *d)
{
    kerf__deriv_rows(p->n, 2, p->rational, p->h, 1, u, d);
}

/* Newton on A(s) - B(t) = 0 from (s, t), parameters in the original ranges
 * [A.s0, A.s1] and [B.s0, B.s1] (the pieces' rows are local), until a step
 * gets no nearer within 1e-3 tol; returns the distance reached. */
static double refine(const piece *A, const piece *B, double tol, double *s, double *t)
{
    double da[4], db[4], best = HUGE_VAL;
    double ha = A->s1 - A->s0, hb = B->s1 - B->s0;
    double u = (*s - A->s0) / ha, v = (*t - B->s0) / hb, bu = u, bv = v;
    int it;
    for (it = 0; it < KERF_ISECT_NEWTON; ++it) {
        double fx, fy, det, du, dv, dist;
        pd(A, u, da);
        pd(B, v, db);
        fx = da[0] - db[0];
        fy = da[1] - db[1];
        dist = hypot(fx, fy);
        /* past the rounding floor a step no longer gets nearer: done once
         * within a thousandth of tol (it took all KERF_ISECT_NEWTON steps
         * when |du| hovered at 1e-16; a step that overshoots from afar goes
         * on) */
        if (it > 0 && !(dist < best) && best <= 1e-3 * tol) break;
        if (dist < best) {
            best = dist;
            bu = u;
            bv = v;
        }
        if (dist == 0.0) break;
        /* J = [A'  -B'] in the local parameters */
        det = da[2] * (-db[3]) - (-db[2]) * da[3];
        if (fabs(det) < 1e-300) break;
        du = (-fx * (-db[3]) - (-db[2]) * (-fy)) / det;
        dv = (da[2] * (-fy) - (-fx) * da[3]) / det;
        u = fmin(1.0, fmax(0.0, u + du));
        v = fmin(1.0, fmax(0.0, v + dv));
        if (fabs(du) < 1e-16 && fabs(dv) < 1e-16) break;
    }
    *s = A->s0 + bu * ha;
    *t = B->s0 + bv * hb;
    return best;
}

static int cmp_isect(const void *x, const void *y)
{
    const kerf_intersection *a = (const kerf_intersection *)x, *b = (const kerf_intersection *)y;
    return a->s < b->s ? -1 : (a->s > b->s ? 1 : 0);
}

/* Refine, filter and merge candidates of A x B into out (appending). */
static size_t finish(const piece *A, const piece *B, cand_list *cl, kerf_intersection *buf, size_t have,
                     size_t bufcap)
{
    size_t i, j, n = have;
    for (i = 0; i < cl->count; ++i) {
        double s = cl->c[i].s, t = cl->c[i].t, d = refine(A, B, cl->tol, &s, &t), da[4], db[4];
        int merged = 0;
        if (!(d <= cl->tol)) continue;
        pd(A, (s - A->s0) / (A->s1 - A->s0), da);
        pd(B, (t - B->s0) / (B->s1 - B->s0), db);
        for (j = have; j < n; ++j)
            if (hypot(buf[j].point[0] - 0.5 * (da[0] + db[0]), buf[j].point[1] - 0.5 * (da[1] + db[1])) <= cl->tol) {
                if (d < buf[j].distance) {
                    buf[j].s = s;
                    buf[j].t = t;
                    buf[j].distance = d;
                }
                merged = 1;
                break;
            }
        if (merged || n >= bufcap) continue;
        buf[n].s = s;
        buf[n].t = t;
        buf[n].point[0] = 0.5 * (da[0] + db[0]);
        buf[n].point[1] = 0.5 * (da[1] + db[1]);
        buf[n].distance = d;
        {
            double cr = da[2] * db[3] - da[3] * db[2];
            buf[n].tangential = fabs(cr) <= KERF_ISECT_TANGENT * hypot(da[2], da[3]) * hypot(db[2], db[3]);
        }
        ++n;
    }
    return n;
}

static kerf_status check_planar_seg(const kerf_bezier *b, int arg, kerf_report *r)
{
    KERF_TRY(kerf__check_bezier(b, arg, r));
    if (b->dim != 2) return kerf__fail(r, KERF_ERR_INVALID, arg, -1, "intersections need planar segments (dim 2)");
    return KERF_OK;
}

kerf_status kerf_bezier_lasser(const kerf_bezier *curve, double *angle_sum, int *simple, kerf_report *report)
{
    size_t i, n;
    double sum = 0.0, prev[2] = { 0, 0 };
    int have = 0;
    KERF_BEGIN(report);
    KERF_TRY(check_planar_seg(curve, 1, report));
    KERF_TRY(kerf__check_ptr(angle_sum, 2, "angle_sum", report));
    n = curve->degree;
    for (i = 0; i < n; ++i) {
        double v[2] = { curve->points[2 * i + 2] - curve->points[2 * i], curve->points[2 * i + 3] - curve->points[2 * i + 1] };
        if (v[0] == 0.0 && v[1] == 0.0) continue;
        if (have) sum += fabs(atan2(prev[0] * v[1] - prev[1] * v[0], prev[0] * v[0] + prev[1] * v[1]));
        prev[0] = v[0];
        prev[1] = v[1];
        have = 1;
    }
    *angle_sum = sum;
    if (simple) *simple = sum <= KERF_PI;
    return kerf__done(report, KERF_OK);
}

/* Intersections of a x b into buf[have..]; returns the new count, or
 * (size_t)-1 when the candidates overflowed (overlapping curves). */
static size_t pair_j(const piece *A, const piece *B, double tol, kerf_intersection *buf, size_t have, size_t cap,
                     cand *cbuf, int joint, double scale)
{
    cand_list cl;
    cl.c = cbuf;
    cl.count = 0;
    cl.cap = KERF_ISECT_MAX_CANDIDATES;
    cl.overflow = 0;
    cl.left = KERF_ISECT_MAX_PAIRS;
    cl.tol = tol;
    cl.joint = joint;
    cl.ja = joint == 1 ? A->s1 : A->s0;
    cl.jb = joint == 1 ? B->s0 : B->s1;
    {
        double la[2], ha[2], lb[2], hb[2], L;
        piece_box(A, la, ha);
        piece_box(B, lb, hb);
        L = fmax(scale, fmax(fmax(ha[0] - la[0], ha[1] - la[1]), fmax(hb[0] - lb[0], hb[1] - lb[1])));
        cl.jlim = fmax(KERF_ISECT_JOINT * tol, 4.0 * cbrt(L) * pow(tol, 2.0 / 3.0));
    }
    recurse(&cl, A, B, 0);
    if (cl.overflow) return (size_t)-1;
    return finish(A, B, &cl, buf, have, cap);
}

static size_t pair(const piece *A, const piece *B, double tol, kerf_intersection *buf, size_t have, size_t cap,
                   cand *cbuf)
{
    return pair_j(A, B, tol, buf, have, cap, cbuf, 0, 0.0);
}

kerf_status kerf_bezier_intersect(const kerf_bezier *a, const kerf_bezier *b, double tol,
                                  const kerf_allocator *alloc, kerf_intersection *out, size_t capacity,
                                  size_t *count, kerf_report *report)
{
    piece A, B;
    kerf_intersection *buf;
    cand *cbuf;
    size_t n;
    KERF_BEGIN(report);
    KERF_TRY(check_planar_seg(a, 1, report));
    KERF_TRY(check_planar_seg(b, 2, report));
    if (!(tol > 0) || !kerf__finite(tol)) return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "tol must be positive");
    if (capacity > 0) KERF_TRY(kerf__check_ptr(out, 5, "out", report));
    KERF_TRY(kerf__check_ptr(count, 7, "count", report));
    cbuf = (cand *)kerf__alloc(alloc, KERF_ISECT_MAX_CANDIDATES * sizeof(cand));
    buf = (kerf_intersection *)kerf__alloc(alloc, KERF_ISECT_MAX_CANDIDATES * sizeof(kerf_intersection));
    if (!cbuf || !buf) {
        kerf__free(alloc, cbuf);
        kerf__free(alloc, buf);
        return kerf__fail(report, KERF_ERR_NOMEM, 4, -1, "out of memory");
    }
    piece_init(&A, a);
    piece_init(&B, b);
    n = pair(&A, &B, tol, buf, 0, KERF_ISECT_MAX_CANDIDATES, cbuf);
    kerf__free(alloc, cbuf);
    if (n == (size_t)-1) {
        kerf__free(alloc, buf);
        return kerf__fail(report, KERF_ERR_DEGENERATE, 1, -1,
                          "the segments overlap along a stretch: infinitely many intersections");
    }
    qsort(buf, n, sizeof buf[0], cmp_isect);
    if (n > capacity) {
        kerf__free(alloc, buf);
        return kerf__fail(report, KERF_ERR_BUFFER, 5, (long long)n, "%zu intersections, capacity %zu", n, capacity);
    }
    if (n) memcpy(out, buf, n * sizeof buf[0]);
    kerf__free(alloc, buf);
    *count = n;
    return kerf__done(report, KERF_OK);
}

/* Drop intersections [from, n) whose point lies within tol of p. */
static size_t drop_near(kerf_intersection *buf, size_t from, size_t n, const double *p, double tol)
{
    size_t i, k = from;
    for (i = from; i < n; ++i)
        if (hypot(buf[i].point[0] - p[0], buf[i].point[1] - p[1]) > tol) buf[k++] = buf[i];
    return k;
}

/* Lasser on a piece's (Cartesian) control polygon. */
static int piece_simple(const piece *p)
{
    size_t i;
    double sum = 0.0, prev[2] = { 0, 0 }, a[2], b[2];
    int have = 0;
    for (i = 0; i < p->n; ++i) {
        double v[2];
        piece_point(p, i, a);
        piece_point(p, i + 1, b);
        v[0] = b[0] - a[0];
        v[1] = b[1] - a[1];
        if (v[0] == 0.0 && v[1] == 0.0) continue;
        if (have) sum += fabs(atan2(prev[0] * v[1] - prev[1] * v[0], prev[0] * v[0] + prev[1] * v[1]));
        prev[0] = v[0];
        prev[1] = v[1];
        have = 1;
    }
    return sum <= KERF_PI;
}

/* Self-intersections of one piece: split while Lasser fails. */
static size_t self_piece(const piece *P, double tol, kerf_intersection *buf, size_t n, size_t cap, cand *cbuf,
                         int depth, double scale)
{
    piece l, r;
    size_t m;
    double mid[2];
    if (piece_simple(P) || depth > 24) return n;
    piece_split(P, &l, &r);
    m = pair_j(&l, &r, tol, buf, n, cap, cbuf, 1, scale);
    if (m == (size_t)-1) return m;
    piece_point(&l, l.n, mid);
    m = drop_near(buf, n, m, mid, tol);
    m = self_piece(&l, tol, buf, m, cap, cbuf, depth + 1, scale);
    if (m == (size_t)-1) return m;
    return self_piece(&r, tol, buf, m, cap, cbuf, depth + 1, scale);
}

/* One chain's self-intersection search (kerf_curve_self_intersect): its
 * pieces, their chain parameter ranges pa..pb, the candidates' buffers. */
typedef struct {
    const kerf_curve *curve;
    const piece *pcs;
    const double *pa, *pb;
    size_t n;
    double tol, scale;
    kerf_intersection *buf;
    cand *cbuf;
} self_search;

/* The hits of piece i with itself and with the nn pieces near[] after it
 * whose boxes come within tol / 2, appended to S->buf after `total` in
 * chain parameters; the joints pcs[i] shares with a piece (its end: the next
 * piece; its start: the closing joint -- both for a closed chain of two
 * pieces) dropped.  The new total, or (size_t)-1 for overlapping parts. */
static size_t self_hits_of(const self_search *S, size_t i, const size_t *near, size_t nn, size_t total)
{
    const piece *pcs = S->pcs;
    const double *pa = S->pa, *pb = S->pb;
    kerf_intersection *buf = S->buf;
    size_t from = total, c, k;
    total = self_piece(&pcs[i], S->tol, buf, total, KERF_ISECT_MAX_CANDIDATES, S->cbuf, 0, S->scale);
    if (total == (size_t)-1) return total;
    for (k = from; k < total; ++k) {
        buf[k].s = pa[i] + buf[k].s * (pb[i] - pa[i]);
        buf[k].t = pa[i] + buf[k].t * (pb[i] - pa[i]);
    }
    for (c = 0; c < nn; ++c) {
        size_t j = near[c];
        int next = j == i + 1, closing = kerf_curve_is_closed(S->curve) && i == 0 && j == S->n - 1;
        from = total;
        total = pair_j(&pcs[i], &pcs[j], S->tol, buf, total, KERF_ISECT_MAX_CANDIDATES, S->cbuf,
                       next ? 1 : (closing ? 2 : 0), S->scale);
        if (total == (size_t)-1) return total;
        if (next) {
            double jp[2];
            piece_point(&pcs[i], pcs[i].n, jp);
            total = drop_near(buf, from, total, jp, S->tol);
        }
        if (closing) {
            double jp[2];
            piece_point(&pcs[i], 0, jp);
            total = drop_near(buf, from, total, jp, S->tol);
        }
        for (k = from; k < total; ++k) {
            buf[k].s = pa[i] + buf[k].s * (pb[i] - pa[i]);
            buf[k].t = pa[j] + buf[k].t * (pb[j] - pa[j]);
        }
    }
    return total;
}

kerf_status kerf_curve_self_intersect(const kerf_curve *curve, double tol, const kerf_allocator *alloc,
                                      kerf_intersection *out, size_t capacity, size_t *count,
                                      kerf_report *report)
{
    size_t n, i, k, total = 0;
    kerf_intersection *buf;
    cand *cbuf;
    piece *pcs;
    double *pa, *pb, clo[2] = { 0, 0 }, chi[2] = { 0, 0 }, scale = 0.0;
    kerf_status st = KERF_OK;
    kerf__boxtree *tree = NULL;
    size_t *near = NULL, nn;
    self_search S;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(curve, 1, "curve", report));
    if (kerf_curve_dim(curve) != 2) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "intersections need a planar curve");
    if (!(tol > 0) || !kerf__finite(tol)) return kerf__fail(report, KERF_ERR_INVALID, 2, -1, "tol must be positive");
    if (capacity > 0) KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    KERF_TRY(kerf__check_ptr(count, 6, "count", report));
    n = kerf_curve_segment_count(curve);
    cbuf = (cand *)kerf__alloc(alloc, KERF_ISECT_MAX_CANDIDATES * sizeof(cand));
    buf = (kerf_intersection *)kerf__alloc(alloc, KERF_ISECT_MAX_CANDIDATES * sizeof(kerf_intersection));
    pcs = (piece *)kerf__alloc(alloc, n * sizeof(piece));
    pa = (double *)kerf__alloc(alloc, n * sizeof(double));
    pb = (double *)kerf__alloc(alloc, n * sizeof(double));
    if (!cbuf || !buf || !pcs || !pa || !pb) {
        st = kerf__fail(report, KERF_ERR_NOMEM, 1, -1, "out of memory");
        goto done;
    }
    for (i = 0; i < n; ++i) {
        kerf_bezier v;
        double lo[2], hi[2];
        kerf_curve_segment(curve, i, &v, &pa[i], &pb[i], NULL);
        piece_init(&pcs[i], &v);
        piece_box(&pcs[i], lo, hi);
        if (i == 0) {
            clo[0] = lo[0];
            clo[1] = lo[1];
            chi[0] = hi[0];
            chi[1] = hi[1];
        }
        clo[0] = fmin(clo[0], lo[0]);
        clo[1] = fmin(clo[1], lo[1]);
        chi[0] = fmax(chi[0], hi[0]);
        chi[1] = fmax(chi[1], hi[1]);
    }
    scale = fmax(chi[0] - clo[0], chi[1] - clo[1]);
    S.curve = curve;
    S.pcs = pcs;
    S.pa = pa;
    S.pb = pb;
    S.n = n;
    S.tol = tol;
    S.scale = scale;
    S.buf = buf;
    S.cbuf = cbuf;
    /* the pairs whose boxes come within tol / 2 (the subdivision's own
     * first test: no other pair has a candidate), from a box tree */
    {
        double *boxes = (double *)kerf__alloc(alloc, (n ? n : 1) * 4 * sizeof(double));
        if (boxes) {
            for (i = 0; i < n; ++i) piece_box(&pcs[i], boxes + 4 * i, boxes + 4 * i + 2);
            tree = kerf__boxtree_new(boxes, n, alloc);
        }
        kerf__free(alloc, boxes);
        near = (size_t *)kerf__alloc(alloc, (n ? n : 1) * sizeof(size_t));
        if (!tree || !near) {
            st = kerf__fail(report, KERF_ERR_NOMEM, 1, -1, "out of memory");
            goto done;
        }
    }
    for (i = 0; i < n && total != (size_t)-1; ++i) {
        double q[4];
        piece_box(&pcs[i], q, q + 2);
        kerf__box_grown(q, 0.5 * tol, q);
        nn = kerf__boxtree_after(tree, q, i, near);
        total = self_hits_of(&S, i, near, nn, total);
    }
    if (total == (size_t)-1) {
        st = kerf__fail(report, KERF_ERR_DEGENERATE, 1, -1, "parts of the curve overlap: infinitely many intersections");
        goto done;
    }
    for (k = 0; k < total; ++k)
        if (buf[k].s > buf[k].t) {
            double x = buf[k].s;
            buf[k].s = buf[k].t;
            buf[k].t = x;
        }
    qsort(buf, total, sizeof buf[0], cmp_isect);
    if (total > capacity) {
        st = kerf__fail(report, KERF_ERR_BUFFER, 4, (long long)total, "%zu intersections, capacity %zu", total, capacity);
        goto done;
    }
    if (total) memcpy(out, buf, total * sizeof buf[0]);
    *count = total;
    st = kerf__done(report, KERF_OK);
done:
    kerf__free(alloc, cbuf);
    kerf__free(alloc, buf);
    kerf__free(alloc, pcs);
    kerf__free(alloc, pa);
    kerf__free(alloc, pb);
    kerf__free(alloc, near);
    kerf__boxtree_free(tree);
    return st;
}

/* The pair test's candidate and result buffers (internal.h). */
struct kerf__isect_work {
    const kerf_allocator *alloc;
    cand *cbuf;
    kerf_intersection *buf;
};

kerf__isect_work *kerf__isect_work_new(const kerf_allocator *alloc)
{
    kerf__isect_work *w = (kerf__isect_work *)kerf__alloc(alloc, sizeof *w);
    if (!w) return NULL;
    w->alloc = alloc;
    w->cbuf = (cand *)kerf__alloc(alloc, KERF_ISECT_MAX_CANDIDATES * sizeof(cand));
    w->buf = (kerf_intersection *)kerf__alloc(alloc, KERF_ISECT_MAX_CANDIDATES * sizeof(kerf_intersection));
    if (!w->cbuf || !w->buf) {
        kerf__isect_work_free(w);
        return NULL;
    }
    return w;
}

void kerf__isect_work_free(kerf__isect_work *w)
{
    if (!w) return;
    kerf__free(w->alloc, w->cbuf);
    kerf__free(w->alloc, w->buf);
    kerf__free(w->alloc, w);
}

/* For the trimming: intersections of a x b where they may share an end
 * point (joint = 1: end of a at start of b, 2: start of a at end of b, 3:
 * both), the region near a shared joint excluded as in kerf_curve_self_intersect
 * with the given scale.  Writes at most cap entries into out; returns the
 * count, or (size_t)-1 when the curves overlap along a stretch. */
size_t kerf__intersect_pair(const kerf_bezier *a, const kerf_bezier *b, double tol, int joint, double scale,
                            kerf__isect_work *work, kerf_intersection *out, size_t cap)
{
    piece A, B;
    cand *cbuf = work->cbuf;
    kerf_intersection *buf = work->buf;
    size_t n = 0, m, k;
    if (joint == 0) {
        /* lines and circular arcs in closed form (isect_closed.c) */
        size_t got = kerf__intersect_closed(a, b, tol, out, cap);
        if (got != KERF__ISECT_OPEN) return got;
    }
    piece_init(&A, a);
    piece_init(&B, b);
    if (joint == 3) {
        /* both ends shared (a closed pair): split b and treat the halves */
        piece l, r;
        double jp[2];
        piece_split(&B, &l, &r);
        m = pair_j(&A, &l, tol, buf, 0, KERF_ISECT_MAX_CANDIDATES, cbuf, 2, scale);
        if (m != (size_t)-1) m = pair_j(&A, &r, tol, buf, m, KERF_ISECT_MAX_CANDIDATES, cbuf, 1, scale);
        if (m != (size_t)-1) {
            piece_point(&l, l.n, jp);
            m = drop_near(buf, 0, m, jp, tol);
        }
    } else {
        m = pair_j(&A, &B, tol, buf, 0, KERF_ISECT_MAX_CANDIDATES, cbuf, joint, scale);
    }
    if (m != (size_t)-1) {
        if (joint) {
            double jp[2];
            if (joint == 1 || joint == 3) {
                piece_point(&A, A.n, jp);
                m = drop_near(buf, 0, m, jp, tol);
            }
            if (joint == 2 || joint == 3) {
                piece_point(&A, 0, jp);
                m = drop_near(buf, 0, m, jp, tol);
            }
        }
        for (k = 0; k < m && k < cap; ++k) out[k] = buf[k];
        n = m;
    } else {
        n = (size_t)-1;
    }
    return n;
}
