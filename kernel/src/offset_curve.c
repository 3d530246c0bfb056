/*
 * offset_curve.c - the exact offset of planar curves, its curvature range,
 * critical distances and cusps, the two-sided error measurement, and the
 * adaptive driver behind kerf_curve_offset.
 *
 * Exact offset (seed 002, 13.5-13.8, kerf's normal to the right of travel):
 *   o = r + d n,  o' = (1 + d k) r'  (since n' = k r'),  k_o = k / |1 + d k|,
 *   o'' = d k' r' + (1 + d k) r''.
 * Cusps (13.9-13.10): 1 + d k = 0, i.e. |r'|^3 = -d (r' x r'').  Squared,
 * P = |r'|^6 - d^2 (r' x r'')^2 is a polynomial for integral segments (degree
 * 6n - 6); for rational ones C = A/w gives |C'| = |A'w - Aw'|/w^2 and
 * C' x C'' = det[A; A'; A''] / w^3 with A = (wx, wy, w), so
 * P = |A'w - Aw'|^6 - d^2 det^2 w^6 (degree 12n - 6).  Its roots in Bernstein
 * form where d (r' x r'') < 0 are the cusps (the other sign is 1 - d k = 0).
 * Curvature extremes: the roots of the numerator of dk/dt,
 * (r' x r''') |r'|^2 - 3 (r' x r'') (r'.r''), degree 4n - 6 (integral).
 *
 * Error of an output segment S on [a, b] (two-sided, cannot be fooled by the
 * parametrisation): for u_j = j/N, the foot point s* of S(u_j) on the
 * progenitor by Newton on (r(s) - q).r'(s) = 0 started at a + u_j (b - a)
 * plus the previous sample's shift from it (a warm start); then
 * |S(u_j) - o(s*)| (the nearest offset point shares the foot point, since
 * o - r is normal to r').  When those foot points run from a to b in
 * small monotone steps they bound the other direction too (kerf__seg_error);
 * else, for s_j = a + j (b - a)/N, the nearest point of S to o(s_j) by
 * Newton on (S(u) - o).S'(u) = 0.  The worst sample of
 * each direction is refined by successive parabolic interpolation between
 * its neighbours.
 *
 * Driver: each input segment is cut at its cusps; on each regular piece
 * [A, B] the longest [a, b] whose fit meets tol is searched for from a = A:
 * the error model e ~ L^order (kerf__offset_order) proposes the next length,
 * kept inside the bracket (largest feasible, smallest infeasible) and
 * bisected when the model overshoots, until the bracket is within
 * KERF_OFF_BRACKET of its upper end.  Lengths are judged by a cheap screen
 * (forward error at a few parameters and an estimate of its peak); the
 * length the search settles on is then certified by the thorough two-sided
 * measure, and one that fails becomes infeasible and the search goes on.
 * With auto, a piece is first tried whole and then in equal parts.
 * Greedy longest fitting is optimal in the number of segments when
 * feasibility is monotone in the length.
 */
#include <float.h>
#include <stdio.h>
#include <string.h>

#include "offset_internal.h"

/* Newton steps for foot points in the error measurement. */
#define KERF_OFF_NEWTON_STEPS 12
/* Newton stops below this parameter step: convergence is quadratic, so the
 * parameter is then off by O(step^2) ~ 1e-14, and a foot parameter off by h
 * moves the measured distance by O(h^2 |o'|^2 / R), far below any tolerance. */
#define KERF_OFF_NEWTON_XTOL 1e-7
/* The measures' absolute accuracy, relative to the tolerance: a foot point
 * Newton stops as soon as an upper bound of the distance it yields is known
 * to within this (see foot_param), so an error sample overstates the true
 * one by at most KERF_OFF_MEASURE_EPS tol and never understates it. */
#define KERF_OFF_MEASURE_EPS 1e-3
/* The forward measure covers the exact offset (kerf__seg_error) when its
 * samples' foot parameters start and end within KERF_OFF_FOOT_END of the
 * piece's ends (relative to its length) and advance by at most
 * KERF_OFF_FOOT_GAP sample spacings. */
#define KERF_OFF_FOOT_END 1e-9
#define KERF_OFF_FOOT_GAP 4.0
/* Successive parabolic interpolation steps refining the worst error sample
 * in the bracket of its neighbours (superlinear near a smooth peak). */
#define KERF_OFF_REFINE_STEPS 3
/* The driver stops searching when the feasible/infeasible bracket is this
 * close (relative to the infeasible length). */
#define KERF_OFF_BRACKET 0.02
/* Fits tried per output segment before the best feasible one is taken. */
#define KERF_OFF_MAX_TRIES 24
/* The driver aims its length model at this fraction of tol until a length
 * is feasible, then at KERF_OFF_AIM_NEAR; with nothing infeasible known it
 * grows a feasible length by KERF_OFF_GROW when the model gives no guess. */
#define KERF_OFF_AIM 0.7
#define KERF_OFF_AIM_NEAR 0.97
#define KERF_OFF_GROW 1.25
/* A rest of a piece shorter than this fraction of the feasible length is
 * tried as part of it before a segment is closed. */
#define KERF_OFF_TAIL 0.25
/* With `auto`, a piece whose whole fit fails is first tried in equal parts:
 * as many as its error predicts at this order (the G2 and rational cubics'
 * 6), more when a part fails, the length search (below) when more than
 * KERF_OFF_PLAN_MAX would be needed.  Halves only: where the error density
 * varies along the piece, three or four equal parts are shorter than the
 * longest feasible ones (with 4: 7 % more control points than the search
 * alone on 240 random cubic offsets, 1.3 % with 2), while halves keep what
 * the plan is for -- the star field's spans, offset at a third of the time
 * the search alone takes. */
#define KERF_OFF_PLAN_ORDER 6.0
#define KERF_OFF_PLAN_MAX 2
/* ... and one part fewer is tried when a part's error, scaled to the longer
 * parts at that order, is below this fraction of tol. */
#define KERF_OFF_PLAN_FEWER 0.15
/* When the search ends without a certified length: this many shorter
 * lengths, each KERF_OFF_SHRINK of the one before, measured thoroughly. */
#define KERF_OFF_RETRIES 8
#define KERF_OFF_SHRINK 0.85
/* Parameter-correction passes of the spline fit. */
#define KERF_OFF_PARAM_PASSES_FIT 2
/* Pieces shorter than this fraction of their segment are not split further. */
#define KERF_OFF_MIN_PIECE 1e-10

static const char *const method_names[KERF_OFFSET_METHOD_COUNT] = {
    "auto",     "tiller-hanson", "klass",       "hoschek-cubic",
    "hoschek-quintic", "hoschek-rational", "fit", "pnc-quintic",
    "pnc-rational", "pnc-cubic", "pnc-quartic", "exact"
};

const char *kerf_offset_method_name(int32_t method)
{
    if (method < 0 || method >= KERF_OFFSET_METHOD_COUNT) return NULL;
    return method_names[method];
}

int32_t kerf_offset_method_from_name(const char *name)
{
    int32_t i;
    if (!name) return -1;
    for (i = 0; i < KERF_OFFSET_METHOD_COUNT; ++i)
        if (strcmp(name, method_names[i]) == 0) return i;
    return -1;
}

/* Foot point of q on the progenitor by Newton from s, kept in [lo, hi];
 * err (not NULL): the distance |q - o(s*)| from q to the exact offset point
 * o = r + d n at the foot s*.
 *
 * With eps > 0 Newton stops as soon as an upper bound of that distance,
 * overstating it by at most eps, is known without another evaluation.  For
 * integral progenitors (power form) from the quadratic model of
 * phi(x) = |r(s + x) - q|^2 at the current s, phi0 + 2 f x + fp x^2
 * (f = (r - q).r', fp = |r'|^2 + (r - q).r''): its stationary value
 * phi0 - f^2 / fp is the squared foot distance h^2 up to the cubic
 * remainder, at most |phi'''| (1.5 x)^3 / 6 at the foot (x the Newton step,
 * the foot within 1.5 x of s), with phi''' = 2 (3 r'.r'' + (r - q).r''')
 * bounded by 2 (3 |r'| |r''| + |r - q| m3), taken twice for its variation
 * over the step; h is then off by at most rem = that remainder over h, and
 * the error |h - d| + rem (h signed by the side of q) is taken once
 * rem <= eps / 2.  For rational progenitors at the current s, once twice the
 * step times the offset's speed |o'| = |1 + d k| |r'| is at most eps: o(s)
 * is then within eps / 2 of o(s*), and s* is where |q - o| is least (the
 * normals of parallel curves coincide), so |q - o(s)| overstates the error
 * by at most eps / 2.  Without an early stop Newton runs until a step is
 * below KERF_OFF_NEWTON_XTOL and the offset point is evaluated there. */
static double foot_param(const kerf__prog *P, const double *q, double s, double lo, double hi, double eps,
                         double *err)
{
    double D[6], op[2];
    int it;
    for (it = 0; it < KERF_OFF_NEWTON_STEPS; ++it) {
        double f, fp, ds, prev = s, wx, wy;
        kerf__prog_d(P, s, 2, D);
        wx = D[0] - q[0];
        wy = D[1] - q[1];
        f = wx * D[2] + wy * D[3];
        fp = D[2] * D[2] + D[3] * D[3] + wx * D[4] + wy * D[5];
        /* beyond the centre of curvature (|d| > radius: the swallowtail side)
         * the foot point is a maximum of the distance, fp < 0: still the
         * stationary point sought, so only fp = 0 stops Newton */
        if (fp == 0.0 || !kerf__finite(fp)) break;
        ds = -f / fp;
        if (eps > 0 && err && s + ds >= lo && s + ds <= hi) {
            double v2 = D[2] * D[2] + D[3] * D[3];
            if (P->power) {
                /* (f^2 / fp = -f ds; |r'| |r''| as one root; rem <= eps / 2
                 * tested as phi3 x^3 <= 3 eps h, no division) */
                double w2 = wx * wx + wy * wy, h2 = w2 + f * ds, h = h2 > 0 ? sqrt(h2) : 0.0;
                double x = 1.5 * fabs(ds), x3 = x * x * x;
                double phi3 = 2.0 * (3.0 * sqrt(v2 * (D[4] * D[4] + D[5] * D[5])) + sqrt(w2) * P->m3);
                if (h > 0 && phi3 * x3 <= 3.0 * eps * h) {
                    /* the side of q: q - r along n = (r'.y, -r'.x) / |r'| */
                    double side = -(wx * D[3] - wy * D[2]), rem = phi3 * x3 / (6.0 * h);
                    *err = fabs((side < 0 ? -h : h) - P->d) + rem;
                    return s + ds;
                }
            } else {
                double v = sqrt(v2);
                double speed = v > 0 ? fabs(v + P->d * (D[2] * D[5] - D[3] * D[4]) / v2) : 0.0;
                if (2.0 * fabs(ds) * speed <= eps) {
                    kerf__offset_point_of(P, D, v, op);
                    *err = kerf__len(q[0] - op[0], q[1] - op[1]);
                    return s;
                }
            }
        }
        if (ds > 0.25) ds = 0.25;
        if (ds < -0.25) ds = -0.25;
        s += ds;
        if (s < lo) s = lo;
        if (s > hi) s = hi;
        if (fabs(ds) < KERF_OFF_NEWTON_XTOL || s == prev) break;
    }
    if (err) {
        kerf__offset_point(P, s, op);
        *err = kerf__len(q[0] - op[0], q[1] - op[1]);
    }
    return s;
}

/* Forward error at u: distance from S(u) to the exact offset at its foot
 * point, to within eps (foot_param).  *shift: the foot parameter's offset
 * from the proportional one, a + u (b - a) -- Newton starts there and leaves
 * the new one (the sampled measures pass it from sample to sample: a warm
 * start). */
static double err_forward(const kerf__prog *P, double a, double b, const kerf__oeval *S, double u, double eps,
                          double *shift)
{
    double q[2], s, s0 = a + u * (b - a), e;
    kerf__oeval_point(S, u, q);
    /* on the segment's own piece [a, b]: at a cusp q is the centre of
     * curvature, the foot point problem is degenerate there (fp ~ 0) and
     * Newton would jump to an unrelated part of the offset; restricted to
     * the piece the measure can only overstate the error */
    s = foot_param(P, q, s0 + *shift, a < b ? a : b, a < b ? b : a, eps, &e);
    *shift = s - s0;
    return e;
}

/* Backward error at s: distance from o(s) to the nearest point of S, to
 * within eps (Newton stops early as in foot_param, the speed being |S'|);
 * *shift as in err_forward, for u against (s - a) / (b - a). */
static double err_backward(const kerf__prog *P, double a, double b, const kerf__oeval *S, double s, double eps,
                           double *shift)
{
    double op[2], u0 = (s - a) / (b - a), u = u0 + *shift, q[6];
    int it, fresh = 0;
    kerf__offset_point(P, s, op);
    if (u < 0) u = 0;
    if (u > 1) u = 1;
    for (it = 0; it < KERF_OFF_NEWTON_STEPS; ++it) {
        double f, fp, du;
        kerf__oeval_derivs(S, u, q);
        fresh = 1;
        f = (q[0] - op[0]) * q[2] + (q[1] - op[1]) * q[3];
        fp = q[2] * q[2] + q[3] * q[3] + (q[0] - op[0]) * q[4] + (q[1] - op[1]) * q[5];
        if (!(fp > 0.0)) break;
        du = -f / fp;
        if (eps > 0 && 2.0 * fabs(du) * kerf__len(q[2], q[3]) <= eps) break;
        u += du;
        if (u < 0) u = 0;
        if (u > 1) u = 1;
        fresh = 0;
        if (fabs(du) < KERF_OFF_NEWTON_XTOL) break;
    }
    *shift = u - u0;
    if (!fresh) kerf__oeval_derivs(S, u, q);
    return kerf__len(q[0] - op[0], q[1] - op[1]);
}

typedef double (*err_fn)(const kerf__prog *, double, double, const kerf__oeval *, double, double, double *);

/* The shifts of the two samples before the last one; next_shift predicts
 * sample j's from the last one's (`shift`) by extrapolating the equally
 * spaced samples: quadratically from the fourth on, linearly for the third. */
typedef struct {
    double s1, s2;
} shift_history;

static double next_shift(shift_history *h, unsigned j, double shift)
{
    double pred = j >= 3 ? 3.0 * shift - 3.0 * h->s1 + h->s2 : j >= 2 ? 2.0 * shift - h->s1 : shift;
    h->s2 = h->s1;
    h->s1 = shift;
    return pred;
}

/* A sampled local maximum of the error: its position, value and foot shift,
 * its neighbours' values and its sample index j. */
typedef struct {
    double x, e, shift, fl, fr;
    unsigned j;
} peak;

/* Local maxima refined (sampled_max): the largest one and every other one
 * within KERF_OFF_REFINE_NEAR of it -- two arches of the error curve can peak
 * at nearly the same height, and the one whose samples straddle its top may be
 * the higher one (a random cubic's rational offset measured 0.841 tol at its
 * worst sample, 0.867 tol at the top of the other arch) -- at most
 * KERF_OFF_PEAKS of them. */
#define KERF_OFF_REFINE_NEAR 0.85
#define KERF_OFF_PEAKS 4

/* Keep the local maximum e at sample j (position x, foot shift, neighbours'
 * values fl, fr) among the KERF_OFF_PEAKS largest in list (n so far). */
static void peak_keep(peak *list, unsigned *n, double x, double e, double shift, double fl, double fr, unsigned j)
{
    unsigned k, at = *n;
    if (*n == KERF_OFF_PEAKS) {
        for (k = at = 0; k < KERF_OFF_PEAKS; ++k)
            if (list[k].e < list[at].e) at = k;
        if (!(e > list[at].e)) return;
    } else {
        ++*n;
    }
    list[at].x = x;
    list[at].e = e;
    list[at].shift = shift;
    list[at].fl = fl;
    list[at].fr = fr;
    list[at].j = j;
}

/* Successive parabolic interpolation around the sampled local maximum pk of
 * f on [x0, x1] (sample spacing h; at an end of the range: between the end
 * and its neighbour, from their midpoint).  Returns the largest value found,
 * NaN on a failure. */
static double refine_peak(err_fn f, const kerf__prog *P, double a, double b, const kerf__oeval *S, unsigned N,
                          double x0, double x1, double eps, const peak *pk)
{
    double h = (x1 - x0) / (double)N, xl, xr, xm = pk->x, fm = pk->e, fl = pk->fl, fr = pk->fr, sh,
           bshift = pk->shift;
    int it;
    if (pk->j == 0 || pk->j == N) {
        double xe = pk->j == 0 ? x0 : x1, xn = pk->j == 0 ? x0 + h : x1 - h, fn = pk->j == 0 ? fr : fl;
        double xc = 0.5 * (xe + xn), fc;
        sh = bshift;
        fc = f(P, a, b, S, xc, eps, &sh);
        if (fc != fc) return fc;
        if (fc <= fm) return fm;
        xl = pk->j == 0 ? xe : xn;
        xr = pk->j == 0 ? xn : xe;
        fl = pk->j == 0 ? fm : fn;
        fr = pk->j == 0 ? fn : fm;
        xm = xc;
        fm = fc;
    } else {
        xl = xm - h;
        xr = xm + h;
    }
    for (it = 0; it < KERF_OFF_REFINE_STEPS; ++it) {
        double dl = xm - xl, dr = xm - xr, p = dl * dl * (fm - fr) - dr * dr * (fm - fl);
        double q = dl * (fm - fr) - dr * (fm - fl), xv, fv;
        xv = q != 0.0 ? xm - 0.5 * p / q : xm;
        if (!(xv > xl && xv < xr) || xv == xm)
            xv = xr - xm > xm - xl ? 0.5 * (xm + xr) : 0.5 * (xl + xm); /* the larger side's middle */
        sh = bshift;
        fv = f(P, a, b, S, xv, eps, &sh);
        if (fv != fv) return fv;
        if (fv > fm) {
            if (xv < xm) {
                xr = xm;
                fr = fm;
            } else {
                xl = xm;
                fl = fm;
            }
            xm = xv;
            fm = fv;
            bshift = sh;
        } else if (xv < xm) {
            xl = xv;
            fl = fv;
        } else {
            xr = xv;
            fr = fv;
        }
    }
    return fm;
}

/* The largest error of f over N + 1 samples of [x0, x1], refined, each to
 * within eps.  covers (not NULL, forward measure only): whether the samples'
 * foot parameters run continuously from a to b (see kerf__seg_error).  Each
 * sample's Newton starts from the shift extrapolated from the ones before it
 * (next_shift). */
static double sampled_max(err_fn f, const kerf__prog *P, double a, double b, const kerf__oeval *S,
                          unsigned N, double x0, double x1, double eps, int *covers)
{
    double best = -1.0, shift = 0.0, sprev = a, gap = KERF_OFF_FOOT_GAP * (b - a) / (double)N;
    double e1 = 0.0, e2 = 0.0, x1s = 0.0, s1 = 0.0; /* the last two samples: e1 at x1s (shift s1), e2 before */
    shift_history hist = { 0.0, 0.0 };
    peak list[KERF_OFF_PEAKS];
    unsigned j, np = 0, k;
    if (covers) *covers = 1;
    for (j = 0; j <= N; ++j) {
        double x = x0 + (x1 - x0) * (double)j / (double)N, e;
        shift = next_shift(&hist, j, shift);
        /* the end samples' feet exactly (no early stop): covers checks
         * that they are the piece's ends */
        e = f(P, a, b, S, x, covers && (j == 0 || j == N) ? 0.0 : eps, &shift);
        if (e != e) return HUGE_VAL; /* NaN: a failure, never a pass */
        if (covers) {
            /* foot parameter a + x (b - a) + shift: from a, forward in
             * steps of at most `gap`, to b */
            double sj = a + x * (b - a) + shift, step = sj - sprev;
            if ((j == 0 || j == N) && fabs((j == 0 ? a : b) - sj) > KERF_OFF_FOOT_END * fabs(b - a)) *covers = 0;
            if (j > 0 && (step * (b - a) < 0 || fabs(step) > fabs(gap))) *covers = 0;
            sprev = sj;
        }
        if (e > best) best = e;
        /* sample j - 1 is a local maximum when neither neighbour is larger
         * (the first sample: when the second is not) */
        if (j >= 1 && e1 >= e && (j == 1 || e1 >= e2)) peak_keep(list, &np, x1s, e1, s1, j >= 2 ? e2 : 0.0, e, j - 1);
        if (j == N && e >= e1) peak_keep(list, &np, x, e, shift, e1, 0.0, N);
        e2 = e1;
        e1 = e;
        x1s = x;
        s1 = shift;
    }
    {
        double top = best;
        for (k = 0; k < np; ++k) {
            double v;
            if (!(list[k].e >= KERF_OFF_REFINE_NEAR * top)) continue;
            v = refine_peak(f, P, a, b, S, N, x0, x1, eps, &list[k]);
            if (v != v) return HUGE_VAL;
            if (v > best) best = v;
        }
    }
    return best;
}

double kerf__seg_error(const kerf__prog *P, double a, double b, const kerf__oseg *S, unsigned samples,
                       double eps)
{
    kerf__oeval T;
    double ef, eb;
    int covers;
    kerf__oseg_prepare(S, &T);
    ef = sampled_max(err_forward, P, a, b, &T, samples, 0.0, 1.0, eps, &covers);
    /* When the foot parameters s*(u) of the forward samples run from a to b
     * monotonically in small steps, the foot map is a continuous surjection
     * onto [a, b]: every exact offset point o(s) is o(s*(u)) for some u, and
     * S(u) lies on the normal of o there at the forward error's distance, so
     * the backward error cannot exceed the forward one (the forward measure
     * bounds the Frechet distance).  Otherwise it is measured. */
    if (covers && ef < HUGE_VAL) return ef;
    eb = sampled_max(err_backward, P, a, b, &T, samples, a, b, eps, NULL);
    return ef > eb ? ef : eb;
}

/* ---- Bernstein polynomial helpers for cusps and curvature extremes ---------- */

enum { BP_MAX = KERF_ROOTS_MAX_DEGREE + 1 };

typedef struct {
    size_t n;
    double c[BP_MAX];
} bpoly;

/* Copy f into out: its coefficients only (a bpoly holds BP_MAX). */
static void bp_copy(const bpoly *f, bpoly *out)
{
    out->n = f->n;
    memcpy(out->c, f->c, (f->n + 1) * sizeof f->c[0]);
}

static int bp_mul(const bpoly *f, const bpoly *g, bpoly *out)
{
    bpoly r;
    if (f->n + g->n >= BP_MAX) return -1;
    r.n = f->n + g->n;
    kerf__bern_mul(f->n, f->c, g->n, g->c, r.c);
    bp_copy(&r, out);
    return 0;
}

/* Raise to degree m (m >= f->n) by multiplying with 1 = sum B_i^(m-n). */
static int bp_elevate(const bpoly *f, size_t m, bpoly *out)
{
    bpoly one;
    size_t i;
    if (m == f->n) {
        bp_copy(f, out);
        return 0;
    }
    one.n = m - f->n;
    for (i = 0; i <= one.n; ++i) one.c[i] = 1.0;
    return bp_mul(f, &one, out);
}

static int bp_axpy(double alpha, const bpoly *x, const bpoly *y, bpoly *out)
{
    bpoly a, b;
    size_t m = x->n > y->n ? x->n : y->n, i;
    if (bp_elevate(x, m, &a) || bp_elevate(y, m, &b)) return -1;
    out->n = m;
    for (i = 0; i <= m; ++i) out->c[i] = alpha * a.c[i] + b.c[i];
    return 0;
}

static void bp_deriv(const bpoly *f, bpoly *out)
{
    size_t i;
    if (f->n == 0) {
        out->n = 0;
        out->c[0] = 0.0;
        return;
    }
    out->n = f->n - 1;
    for (i = 0; i < f->n; ++i) out->c[i] = (double)f->n * (f->c[i + 1] - f->c[i]);
}

/* Coordinate k (0, 1, or 2 = weight) of a progenitor as a polynomial. */
static void bp_coord(const kerf__prog *P, size_t k, bpoly *out)
{
    size_t i;
    out->n = P->n;
    for (i = 0; i <= P->n; ++i) out->c[i] = (k == 2 && !P->rational) ? 1.0 : P->h[i * P->stride + k];
}

/* P(t) whose roots contain the cusps of the offset at distance d: 0 and
 * P in out, 1 when the offset provably has no cusps (out untouched), -1
 * when the degree is too high. */
static int cusp_poly(const kerf__prog *P, double d, bpoly *out)
{
    bpoly x, y, x1, y1, x2, y2, t1, t2, s, s3, cr;
    bp_coord(P, 0, &x);
    bp_coord(P, 1, &y);
    bp_deriv(&x, &x1);
    bp_deriv(&y, &y1);
    bp_deriv(&x1, &x2);
    bp_deriv(&y1, &y2);
    if (!P->rational) {
        /* |h|^6 - d^2 (h x h')^2; first the cheap proofs that it has no
         * cusp root, from the Bernstein coefficients (bounds of the
         * polynomials over [0, 1]): 1 + d k = 0 needs d (h x h') < 0 and
         * d^2 (h x h')^2 = |h|^6 */
        double smin = HUGE_VAL, cmax = 0.0;
        int sign_ok = 1;
        size_t i;
        if (bp_mul(&x1, &y2, &t1) || bp_mul(&y1, &x2, &t2) || bp_axpy(-1.0, &t2, &t1, &cr)) return -1;
        for (i = 0; i <= cr.n; ++i) {
            if (d * cr.c[i] < 0) sign_ok = 0;
            cmax = fmax(cmax, fabs(cr.c[i]));
        }
        if (sign_ok) return 1;
        if (bp_mul(&x1, &x1, &t1) || bp_mul(&y1, &y1, &t2) || bp_axpy(1.0, &t1, &t2, &s)) return -1;
        for (i = 0; i <= s.n; ++i) smin = fmin(smin, s.c[i]);
        if (smin > 0 && d * d * cmax * cmax < smin * smin * smin) return 1;
        if (bp_mul(&s, &s, &s3) || bp_mul(&s3, &s, &s3)) return -1;
        if (bp_mul(&cr, &cr, &cr)) return -1;
        return bp_axpy(-d * d, &cr, &s3, out);
    } else {
        bpoly w, w1, w2, gx, gy, det, w6, a, b, c;
        bp_coord(P, 2, &w);
        bp_deriv(&w, &w1);
        bp_deriv(&w1, &w2);
        /* G = A'w - A w' */
        if (bp_mul(&x1, &w, &a) || bp_mul(&w1, &x, &b) || bp_axpy(-1.0, &b, &a, &gx)) return -1;
        if (bp_mul(&y1, &w, &a) || bp_mul(&w1, &y, &b) || bp_axpy(-1.0, &b, &a, &gy)) return -1;
        if (bp_mul(&gx, &gx, &a) || bp_mul(&gy, &gy, &b) || bp_axpy(1.0, &a, &b, &s)) return -1;
        if (bp_mul(&s, &s, &s3) || bp_mul(&s3, &s, &s3)) return -1;
        /* det[A; A'; A''] with A = (x, y, w) */
        if (bp_mul(&y1, &w2, &a) || bp_mul(&w1, &y2, &b) || bp_axpy(-1.0, &b, &a, &c) || bp_mul(&x, &c, &det))
            return -1;
        if (bp_mul(&x1, &w2, &a) || bp_mul(&w1, &x2, &b) || bp_axpy(-1.0, &b, &a, &c) || bp_mul(&y, &c, &t1))
            return -1;
        if (bp_axpy(-1.0, &t1, &det, &det)) return -1;
        if (bp_mul(&x1, &y2, &a) || bp_mul(&y1, &x2, &b) || bp_axpy(-1.0, &b, &a, &c) || bp_mul(&w, &c, &t1))
            return -1;
        if (bp_axpy(1.0, &t1, &det, &det)) return -1;
        if (bp_mul(&w, &w, &w6) || bp_mul(&w6, &w, &w6) || bp_mul(&w6, &w6, &w6)) return -1;
        if (bp_mul(&det, &det, &det) || bp_mul(&det, &w6, &det)) return -1;
        return bp_axpy(-d * d, &det, &s3, out);
    }
}

/* Cusp root tolerance in the local parameter. */
#define KERF_OFF_CUSP_TOL 1e-14
/* Samples per segment of the fallback cusp search (degree too high for the
 * polynomial form) and of the rational curvature-extreme search. */
#define KERF_OFF_FALLBACK_SAMPLES 256

static double g_at(const kerf__prog *P, double t)
{
    kerf__odata o;
    kerf__offset_data(P, t, &o);
    return o.g;
}

/* Cusps of one segment's offset, local parameters ascending, into out. */
static size_t segment_cusps(const kerf__prog *P, double *out, size_t cap)
{
    bpoly p;
    double roots[BP_MAX];
    size_t nr = 0, i, count = 0;
    int have = cusp_poly(P, P->d, &p);
    if (have == 1) return 0; /* none, provably */
    if (have == 0) {
        kerf_status st = kerf_bernstein_roots(p.n, p.c, KERF_OFF_CUSP_TOL, roots, BP_MAX, &nr, NULL);
        if (st != KERF_OK) nr = 0;
        for (i = 0; i < nr; ++i) {
            double D[8], cross;
            kerf__prog_derivs(P, roots[i], D);
            cross = D[2] * D[5] - D[3] * D[4];
            if (P->d * cross < 0.0 && count < cap) out[count++] = roots[i];
        }
        return count;
    }
    /* fallback: sign changes of 1 + d k, refined by bisection */
    {
        double prev = g_at(P, 0.0), tp = 0.0;
        for (i = 1; i <= KERF_OFF_FALLBACK_SAMPLES; ++i) {
            double t = (double)i / KERF_OFF_FALLBACK_SAMPLES, g = g_at(P, t);
            if ((prev < 0) != (g < 0)) {
                double lo = tp, hi = t, glo = prev;
                int it;
                for (it = 0; it < 60; ++it) {
                    double m = 0.5 * (lo + hi), gm = g_at(P, m);
                    if ((gm < 0) == (glo < 0)) {
                        lo = m;
                        glo = gm;
                    } else {
                        hi = m;
                    }
                }
                if (count < cap) out[count++] = 0.5 * (lo + hi);
            }
            prev = g;
            tp = t;
        }
    }
    return count;
}

/* ---- public: frames, curvature range, cusps ------------------------------ */

static kerf_status check_planar(const kerf_curve *c, int arg, kerf_report *r)
{
    KERF_TRY(kerf__check_ptr(c, arg, "curve", r));
    if (kerf_curve_dim(c) != 2)
        return kerf__fail(r, KERF_ERR_INVALID, arg, -1, "offsets need a planar curve (dim 2), got dim %zu",
                          kerf_curve_dim(c));
    return KERF_OK;
}

/* Segment and local parameter of chain parameter t. */
static kerf_status locate(const kerf_curve *c, double t, size_t *seg, double *u, kerf_report *r)
{
    size_t n = kerf_curve_segment_count(c), lo = 0, hi = n - 1;
    double a0, b0, a, b;
    kerf_bezier v;
    kerf_curve_segment(c, 0, &v, &a0, NULL, NULL);
    kerf_curve_segment(c, n - 1, &v, NULL, &b0, NULL);
    KERF_TRY(kerf__check_param(t, a0, b0, 3, 0, r));
    while (lo < hi) {
        size_t mid = (lo + hi + 1) / 2;
        kerf_curve_segment(c, mid, &v, &a, NULL, NULL);
        if (a <= t)
            lo = mid;
        else
            hi = mid - 1;
    }
    kerf_curve_segment(c, lo, &v, &a, &b, NULL);
    *seg = lo;
    *u = (t - a) / (b - a);
    if (*u < 0) *u = 0;
    if (*u > 1) *u = 1;
    return KERF_OK;
}

kerf_status kerf_curve_offset_frame(const kerf_curve *curve, double d, double t, kerf_frame *out,
                                    kerf_report *report)
{
    size_t i;
    double u, a, b;
    kerf_bezier seg;
    kerf__prog P;
    kerf__odata o;
    kerf_frame f;
    KERF_BEGIN(report);
    KERF_TRY(check_planar(curve, 1, report));
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    KERF_TRY(locate(curve, t, &i, &u, report));
    kerf_curve_segment(curve, i, &seg, &a, &b, NULL);
    kerf__prog_init(&P, &seg, d);
    kerf__offset_data(&P, u, &o);
    if (o.r1[0] == 0.0 && o.r1[1] == 0.0)
        return kerf__fail(report, KERF_ERR_DEGENERATE, 3, (long long)i, "r' = 0: no normal at this parameter");
    if (o.g == 0.0)
        return kerf__fail(report, KERF_ERR_DEGENERATE, 3, (long long)i, "the offset has a cusp here (1 + d k = 0)");
    memset(&f, 0, sizeof f);
    f.point[0] = o.p[0];
    f.point[1] = o.p[1];
    f.tangent[0] = o.tan[0];
    f.tangent[1] = o.tan[1];
    f.normal[0] = o.tan[1];
    f.normal[1] = -o.tan[0];
    f.speed = hypot(o.v[0], o.v[1]) / (b - a);
    f.curvature = o.k;
    {
        /* dk_o/ds_o from k_o = k/|g|: d/dt = (k' |g| - k sign(g) d k') / g^2 */
        double D[8], v, cross, c3, dot, dk;
        kerf__prog_derivs(&P, u, D);
        v = hypot(D[2], D[3]);
        cross = D[2] * D[5] - D[3] * D[4];
        c3 = D[2] * D[7] - D[3] * D[6];
        dot = D[2] * D[4] + D[3] * D[5];
        dk = c3 / (v * v * v) - 3.0 * cross * dot / (v * v * v * v * v);
        f.dcurvature = (dk * fabs(o.g) - o.kr * (o.g < 0 ? -1.0 : 1.0) * d * dk) / (o.g * o.g) /
                       (fabs(o.g) * v);
    }
    *out = f;
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_curve_curvature_range(const kerf_curve *curve, double *k_min, double *t_min,
                                       double *k_max, double *t_max, double *d_pos, double *d_neg,
                                       kerf_report *report)
{
    size_t i, n, j;
    double kmin = DBL_MAX, kmax = -DBL_MAX, tmin = 0, tmax = 0;
    KERF_BEGIN(report);
    KERF_TRY(check_planar(curve, 1, report));
    n = kerf_curve_segment_count(curve);
    for (i = 0; i < n; ++i) {
        kerf_bezier seg;
        kerf__prog P;
        double a, b, cand[BP_MAX + 2 + KERF_OFF_FALLBACK_SAMPLES];
        size_t nc = 0;
        kerf_curve_segment(curve, i, &seg, &a, &b, NULL);
        kerf__prog_init(&P, &seg, 0.0);
        cand[nc++] = 0.0;
        cand[nc++] = 1.0;
        if (!P.rational && P.n >= 2) {
            bpoly x, y, x1, y1, x2, y2, x3, y3, A, B, C, t1, t2, num;
            double roots[BP_MAX];
            size_t nr = 0;
            bp_coord(&P, 0, &x);
            bp_coord(&P, 1, &y);
            bp_deriv(&x, &x1);
            bp_deriv(&y, &y1);
            bp_deriv(&x1, &x2);
            bp_deriv(&y1, &y2);
            bp_deriv(&x2, &x3);
            bp_deriv(&y2, &y3);
            /* (h x h'') |h|^2 - 3 (h x h') (h . h') */
            if (!(bp_mul(&x1, &y3, &t1) || bp_mul(&y1, &x3, &t2) || bp_axpy(-1.0, &t2, &t1, &A) ||
                  bp_mul(&x1, &x1, &t1) || bp_mul(&y1, &y1, &t2) || bp_axpy(1.0, &t1, &t2, &B) ||
                  bp_mul(&A, &B, &A) || bp_mul(&x1, &y2, &t1) || bp_mul(&y1, &x2, &t2) ||
                  bp_axpy(-1.0, &t2, &t1, &B) || bp_mul(&x1, &x2, &t1) || bp_mul(&y1, &y2, &t2) ||
                  bp_axpy(1.0, &t1, &t2, &C) || bp_mul(&B, &C, &B) || bp_axpy(-3.0, &B, &A, &num)) &&
                kerf_bernstein_roots(num.n, num.c, 1e-13, roots, BP_MAX, &nr, NULL) == KERF_OK)
                for (j = 0; j < nr; ++j) cand[nc++] = roots[j];
        } else if (P.rational) {
            /* sample, then golden-section refine each interior local extreme */
            double ks[KERF_OFF_FALLBACK_SAMPLES + 1];
            for (j = 0; j <= KERF_OFF_FALLBACK_SAMPLES; ++j) {
                kerf__odata o;
                kerf__offset_data(&P, (double)j / KERF_OFF_FALLBACK_SAMPLES, &o);
                ks[j] = o.kr;
            }
            for (j = 1; j < KERF_OFF_FALLBACK_SAMPLES; ++j) {
                int sgn = (ks[j] >= ks[j - 1] && ks[j] >= ks[j + 1]) ? 1
                          : (ks[j] <= ks[j - 1] && ks[j] <= ks[j + 1]) ? -1 : 0;
                if (sgn) {
                    const double gr = 0.6180339887498949;
                    double lo = (double)(j - 1) / KERF_OFF_FALLBACK_SAMPLES,
                           hi = (double)(j + 1) / KERF_OFF_FALLBACK_SAMPLES;
                    int it;
                    for (it = 0; it < 60; ++it) {
                        double c = hi - gr * (hi - lo), dd = lo + gr * (hi - lo);
                        kerf__odata oc, od;
                        kerf__offset_data(&P, c, &oc);
                        kerf__offset_data(&P, dd, &od);
                        if ((sgn > 0) == (oc.kr > od.kr))
                            hi = dd;
                        else
                            lo = c;
                    }
                    cand[nc++] = 0.5 * (lo + hi);
                }
            }
        }
        for (j = 0; j < nc; ++j) {
            kerf__odata o;
            kerf__offset_data(&P, cand[j], &o);
            if (o.kr < kmin) {
                kmin = o.kr;
                tmin = a + cand[j] * (b - a);
            }
            if (o.kr > kmax) {
                kmax = o.kr;
                tmax = a + cand[j] * (b - a);
            }
        }
    }
    if (k_min) *k_min = kmin;
    if (t_min) *t_min = tmin;
    if (k_max) *k_max = kmax;
    if (t_max) *t_max = tmax;
    if (d_pos) *d_pos = kmin < 0 ? -1.0 / kmin : HUGE_VAL;
    if (d_neg) *d_neg = kmax > 0 ? -1.0 / kmax : -HUGE_VAL;
    return kerf__done(report, KERF_OK);
}

/* Relative size of dk/ds (against k^2) below which a cusp is extraordinary. */
#define KERF_OFF_EXTRAORDINARY 1e-6

kerf_status kerf_curve_offset_cusps(const kerf_curve *curve, double d, double *params, int32_t *kinds,
                                    size_t capacity, size_t *count, kerf_report *report)
{
    size_t i, n, total = 0, j;
    double local[BP_MAX + KERF_OFF_FALLBACK_SAMPLES];
    KERF_BEGIN(report);
    KERF_TRY(check_planar(curve, 1, report));
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    if (capacity > 0) KERF_TRY(kerf__check_ptr(params, 3, "params", report));
    KERF_TRY(kerf__check_ptr(count, 5, "count", report));
    n = kerf_curve_segment_count(curve);
    for (i = 0; i < n; ++i) {
        kerf_bezier seg;
        kerf__prog P;
        double a, b;
        size_t m;
        kerf_curve_segment(curve, i, &seg, &a, &b, NULL);
        kerf__prog_init(&P, &seg, d);
        m = segment_cusps(&P, local, sizeof local / sizeof local[0]);
        for (j = 0; j < m; ++j) {
            if (total < capacity) {
                params[total] = a + local[j] * (b - a);
                if (kinds) {
                    kerf_frame f;
                    int32_t kind = KERF_CUSP_ORDINARY;
                    if (kerf_bezier_frame(&seg, local[j], &f, NULL) == KERF_OK &&
                        fabs(f.dcurvature) <= KERF_OFF_EXTRAORDINARY * f.curvature * f.curvature)
                        kind = KERF_CUSP_EXTRAORDINARY;
                    kinds[total] = kind;
                }
            }
            ++total;
        }
    }
    if (total > capacity)
        return kerf__fail(report, KERF_ERR_BUFFER, 4, (long long)total, "%zu cusps, capacity %zu", total,
                          capacity);
    *count = total;
    return kerf__done(report, KERF_OK);
}

/* ---- the driver ------------------------------------------------------------ */

/* A growing list of output segments with their chain parameter ranges. */
typedef struct {
    const kerf_allocator *alloc;
    kerf__oseg *segs;
    double *ta, *tb;
    size_t count, cap;
} out_chain;

static int chain_push(out_chain *c, const kerf__oseg *s, double ta, double tb)
{
    if (c->count == c->cap) {
        /* each array is replaced as it grows; cap counts only when all did */
        size_t nc = c->cap ? 2 * c->cap : 16;
        kerf__oseg *ns = (kerf__oseg *)kerf__enlarge(c->alloc, c->segs, c->count, nc, sizeof *ns);
        double *na, *nb;
        if (!ns) return -1;
        c->segs = ns;
        na = (double *)kerf__enlarge(c->alloc, c->ta, c->count, nc, sizeof *na);
        if (!na) return -1;
        c->ta = na;
        nb = (double *)kerf__enlarge(c->alloc, c->tb, c->count, nc, sizeof *nb);
        if (!nb) return -1;
        c->tb = nb;
        c->cap = nc;
    }
    c->segs[c->count] = *s;
    c->ta[c->count] = ta;
    c->tb[c->count] = tb;
    ++c->count;
    return 0;
}

static void chain_free(out_chain *c)
{
    kerf__free(c->alloc, c->segs);
    kerf__free(c->alloc, c->ta);
    kerf__free(c->alloc, c->tb);
    memset(c, 0, sizeof *c);
}

typedef struct {
    int method;
    unsigned samples;
    double tol;
    size_t max_segments;
    double worst;     /* largest accepted error */
    long long fits;
    int missed;       /* a piece could not meet tol */
    int last_parts;   /* auto: equal parts the previous piece was planned in (0: none) */
} drive_state;

/* The per-segment candidates of `auto` are the G2 cubic (pnc-cubic) and the
 * rational cubic (hoschek-rational, started from the G2 cubic), fitted from
 * shared end data (kerf__offset_fit_auto): the rational one when its screen
 * passes, else the smaller error (both are cubics: 4 control points). */

/* The screening measure of the length search: forward error only, at
 * KERF_OFF_SCREEN_SAMPLES + 1 parameters (a subset of the thorough
 * measure's), the worst one's peak estimated by the parabola through it and
 * its neighbours (no further evaluations).  It steers the search; a length
 * becomes output only when the thorough measure (kerf__seg_error) certifies
 * it. */
#define KERF_OFF_SCREEN_SAMPLES 8

static double screen_error(const kerf__prog *P, double a, double b, const kerf__oseg *S, double eps,
                           double limit)
{
    kerf__oeval T;
    double best = 0.0, shift = 0.0, e[KERF_OFF_SCREEN_SAMPLES + 1];
    shift_history hist = { 0.0, 0.0 };
    unsigned j, jb = 0;
    kerf__oseg_prepare(S, &T);
    for (j = 0; j <= KERF_OFF_SCREEN_SAMPLES; ++j) {
        shift = next_shift(&hist, j, shift); /* extrapolated, as in sampled_max */
        e[j] = err_forward(P, a, b, &T, (double)j / KERF_OFF_SCREEN_SAMPLES, eps, &shift);
        if (e[j] > limit) return HUGE_VAL; /* a fail is all the caller needs */
        if (!(e[j] <= best)) { /* NaN propagates as a failure */
            best = e[j];
            jb = j;
        }
    }
    if (jb > 0 && jb < KERF_OFF_SCREEN_SAMPLES && best < HUGE_VAL) {
        /* the peak between the samples: the vertex of the parabola through
         * the worst sample and its neighbours (an estimate; at most 1.5x) */
        double c = e[jb - 1] - 2.0 * e[jb] + e[jb + 1];
        if (c < 0) {
            double g = e[jb + 1] - e[jb - 1], v = e[jb] - g * g / (8.0 * c);
            best = v < 1.5 * best ? v : 1.5 * best;
        }
    }
    return best;
}

/* How fit_and_measure measures: the screen only, the screen and then the
 * thorough measure of the winner, or the thorough measure only (for lengths
 * expected to pass: the screen would only repeat a part of it). */
enum { MEASURE_SCREEN = 0, MEASURE_BOTH = 1, MEASURE_THOROUGH = 2 };

/* The thorough measure of S on [a, b] (kerf__seg_error at the driver's
 * samples and accuracy), and the screen at that accuracy (HUGE_VAL as soon
 * as a sample exceeds limit). */
static double thorough_error(const drive_state *ds, const kerf__prog *P, double a, double b, const kerf__oseg *S)
{
    return kerf__seg_error(P, a, b, S, ds->samples, KERF_OFF_MEASURE_EPS * ds->tol);
}

static double screened_error(const drive_state *ds, const kerf__prog *P, double a, double b, const kerf__oseg *S,
                             double limit)
{
    return screen_error(P, a, b, S, KERF_OFF_MEASURE_EPS * ds->tol, limit);
}

/* The thorough measure or the screen of S on [a, b]. */
static double measure(const drive_state *ds, const kerf__prog *P, double a, double b, const kerf__oseg *S,
                      int thorough)
{
    return thorough ? thorough_error(ds, P, a, b, S) : screened_error(ds, P, a, b, S, HUGE_VAL);
}

/* Fit [a, b] and measure it as `how` says. */
static double fit_and_measure(drive_state *ds, const kerf__prog *P, double a, double b, kerf__oseg *S,
                              int how)
{
    int first = how == MEASURE_THOROUGH; /* what the candidates are compared by */
    if (ds->method == KERF_OFFSET_AUTO) {
        kerf__oseg T[2];
        double e0, e1, best;
        ds->fits += 2;
        if (kerf__offset_fit_auto(P, a, b, &T[0], &T[1]) != 0) return HUGE_VAL;
        /* the rational cubic first (it starts from the G2 cubic and is the
         * better one almost everywhere); the G2 cubic is measured only when
         * the rational one fails, and the smaller error wins -- screened, it
         * only matters when it passes, so its screen gives up at the first
         * sample above tol (on the bench set it passed in 2 of the 83 fits
         * where the rational failed) */
        e1 = measure(ds, P, a, b, &T[1], first);
        e0 = e1 <= ds->tol ? HUGE_VAL
             : first       ? thorough_error(ds, P, a, b, &T[0])
                           : screened_error(ds, P, a, b, &T[0], ds->tol);
        *S = e1 <= e0 ? T[1] : T[0];
        best = e1 <= e0 ? e1 : e0;
        if (how == MEASURE_BOTH && best < HUGE_VAL) best = thorough_error(ds, P, a, b, S);
        return best;
    }
    ++ds->fits;
    if (kerf__offset_fit(ds->method, P, a, b, ds->samples, S) != 0) return HUGE_VAL;
    return measure(ds, P, a, b, S, how != MEASURE_SCREEN);
}

/* The length search of one output segment (drive_piece).  Lengths are
 * judged by the screening measure, which can only underestimate the
 * thorough one; only the length the search settles on is measured
 * thoroughly (certified).  A candidate that fails certification becomes the
 * shortest infeasible length and the search goes on below it, starting from
 * the longest screened length before it. */
typedef struct {
    double Lf, ef;   /* longest length feasible by screening, its error */
    double Lf2, ef2; /* the one before it (the fallback if Lf fails) */
    double Li, ei;   /* shortest infeasible length, its error */
    double Lprev, eprev, ord;
    int have, tail;
    kerf__oseg best, best2;
} search;

static void search_record(search *s, double L, double e, const kerf__oseg *S)
{
    s->Lf2 = s->Lf;
    s->ef2 = s->ef;
    s->best2 = s->best;
    s->Lf = L;
    s->ef = e;
    s->best = *S;
    s->have = 1;
}

/* The next length to try after length L measured e (rest: B - a). */
static double search_next(const drive_state *ds, search *s, double L, double e, double rest)
{
    double next;
    /* error model e ~ L^order; the order is re-estimated from the last two
     * tries (secant in log-log) */
    if (s->eprev > 0 && e > 0 && e < HUGE_VAL && s->eprev < HUGE_VAL && s->Lprev != L) {
        double est = log(e / s->eprev) / log(L / s->Lprev);
        if (est > 1.0 && est < 12.0) s->ord = est;
    }
    if (s->have && s->Li < HUGE_VAL && s->ei < HUGE_VAL && s->ef > 0 && s->ei > s->ef) {
        /* both sides known: interpolate log e between them */
        double t = log(KERF_OFF_AIM_NEAR * ds->tol / s->ef) / log(s->ei / s->ef);
        next = s->Lf * pow(s->Li / s->Lf, t);
    } else if (e > 0 && e < HUGE_VAL) {
        /* aim below tol until something is feasible, then near it */
        next = L * pow((s->have ? KERF_OFF_AIM_NEAR : KERF_OFF_AIM) * ds->tol / e, 1.0 / s->ord);
    } else {
        next = s->have ? KERF_OFF_GROW * s->Lf : 0.5 * L;
    }
    s->Lprev = L;
    s->eprev = e;
    if (next > rest) next = rest;
    if (!(next > s->Lf && next < s->Li)) {
        if (s->Li < HUGE_VAL)
            next = 0.5 * (s->Lf + s->Li);
        else if (s->have)
            next = KERF_OFF_GROW * s->Lf > rest ? rest : KERF_OFF_GROW * s->Lf;
        else
            next = 0.5 * L;
    }
    return next;
}

/* Certify the search's candidate; on failure fall back to the one before it.
 * Returns 1 when s->best is certified, 0 when nothing is left to certify
 * (then the search may go on: s->have says whether a screened one remains). */
static int search_certify(drive_state *ds, const kerf__prog *P, double a, search *s)
{
    while (s->have) {
        double et = thorough_error(ds, P, a, a + s->Lf, &s->best);
        if (et <= ds->tol) {
            if (et > s->ef) s->ef = et;
            return 1;
        }
        if (s->Lf < s->Li) {
            s->Li = s->Lf;
            s->ei = et;
        }
        s->Lprev = s->Lf;
        s->eprev = et;
        s->Lf = s->Lf2;
        s->ef = s->ef2;
        s->best = s->best2;
        s->have = s->Lf2 > 0;
        s->Lf2 = 0.0;
        /* the fallback is certified at once when the bracket is closed */
        if (!(s->have && s->Li - s->Lf <= KERF_OFF_BRACKET * s->Li)) return 0;
    }
    return 0;
}

/* An output segment for the piece [a, b] of P (chain map ta + t (tb - ta))
 * with its measured error e; nonzero when out of memory. */
static int accept(drive_state *ds, out_chain *out, const kerf__oseg *S, double e, double a, double b, double ta,
                  double tb)
{
    if (e > ds->worst) ds->worst = e;
    return chain_push(out, S, ta + a * (tb - ta), ta + b * (tb - ta));
}

/* Approximate the regular piece [A, B] of segment P (chain map ta + t*(tb-ta)). */
static kerf_status drive_piece(drive_state *ds, const kerf__prog *P, double A, double B, double ta,
                               double tb, out_chain *out)
{
    double a = A, order = kerf__offset_order(ds->method), Lacc = 0.0, ewhole = -1.0;
    int plan = 0, dir = 0; /* equal parts planned for the rest of the piece (0: none), last change */
    int done_parts = 0; /* parts made by planning */
    while (a < B) {
        double L = B - a;
        search s;
        kerf__oseg S;
        int tries, done = 0;
        if (out->count + 1 >= ds->max_segments) {
            /* the segment limit: the rest of the piece as one segment, so the
             * result still covers the curve and says what error it reached */
            double e = fit_and_measure(ds, P, a, B, &S, MEASURE_BOTH);
            if (!(e < HUGE_VAL)) return KERF_WARN_TOLERANCE;
            ds->missed = 1;
            return accept(ds, out, &S, e, a, B, ta, tb) ? KERF_ERR_NOMEM : KERF_WARN_TOLERANCE;
        }
        if (a == A && ds->method == KERF_OFFSET_AUTO && ds->last_parts >= 2) {
            /* the previous piece's parts: neighbouring pieces of a chain are
             * alike (the plan may still take parts away, down to one) */
            plan = ds->last_parts;
            ds->last_parts = 0;
        } else if (a == A && ds->method == KERF_OFFSET_AUTO) {
            /* auto: the whole piece first; if it fails, the parts its error
             * predicts at the order KERF_OFF_PLAN_ORDER, if few (the other
             * methods keep the plain length search, which they were
             * measured with) */
            double e = fit_and_measure(ds, P, A, B, &S, MEASURE_SCREEN);
            if (e <= ds->tol) {
                double et = thorough_error(ds, P, A, B, &S);
                if (et <= ds->tol) return accept(ds, out, &S, et, A, B, ta, tb) ? KERF_ERR_NOMEM : KERF_OK;
                e = et;
            }
            ewhole = e;
            if (e < HUGE_VAL) {
                double n = ceil(pow(e / (KERF_OFF_AIM_NEAR * ds->tol), 1.0 / KERF_OFF_PLAN_ORDER));
                plan = n < 2 ? 2 : n <= KERF_OFF_PLAN_MAX ? (int)n : 0;
            }
        }
        while (plan > 0 && plan <= KERF_OFF_PLAN_MAX) {
            /* planned: the rest in `plan` equal parts; a part that fails adds
             * one, a part whose error promises that one fewer would do (at
             * the order KERF_OFF_PLAN_ORDER) takes one away -- unless the
             * count just went up, or the whole piece is known to fail */
            double Lp = (B - a) / plan;
            double e = fit_and_measure(ds, P, a, a + Lp, &S, MEASURE_THOROUGH);
            if (dir != 1 && plan >= 2 && (plan > 2 || a > A || ewhole < 0) &&
                e * pow((double)plan / (plan - 1), KERF_OFF_PLAN_ORDER) <= KERF_OFF_PLAN_FEWER * ds->tol) {
                --plan;
                dir = -1;
                continue;
            }
            if (e <= ds->tol) {
                if (accept(ds, out, &S, e, a, plan == 1 ? B : a + Lp, ta, tb)) return KERF_ERR_NOMEM;
                a = plan == 1 ? B : a + Lp;
                Lacc = Lp;
                --plan;
                ++done_parts;
                dir = 0;
                if (plan == 0) {
                    /* planned in equal parts throughout: the next piece starts there */
                    ds->last_parts = done_parts >= 2 ? done_parts : 0;
                    return KERF_OK;
                }
                continue;
            }
            ++plan;
            dir = 1;
        }
        if (a >= B) break;
        plan = 0;
        memset(&s, 0, sizeof s);
        s.Li = s.ei = HUGE_VAL;
        s.ord = order;
        if (Lacc > 0 && Lacc < L) L = Lacc; /* the previous segment's length: a good first guess */
        if (a == A && ewhole >= 0) {
            /* the whole piece is known to fail: the model's next length */
            s.Li = B - A;
            s.ei = ewhole;
            L = search_next(ds, &s, B - A, ewhole, B - A);
        }
        for (tries = 0; tries < KERF_OFF_MAX_TRIES && !done; ++tries) {
            double e = fit_and_measure(ds, P, a, a + L, &S, MEASURE_SCREEN), next;
            int stop = 0;
            if (s.tail == 2) {
                /* the rest split in two equal halves instead of a sliver */
                if (e <= ds->tol) search_record(&s, L, e, &S);
                stop = 1;
            } else if (s.tail == 1 && !(e <= ds->tol)) {
                s.tail = 2;
                L = 0.5 * (B - a);
                continue;
            } else {
                if (e <= ds->tol) {
                    if (L > s.Lf) search_record(&s, L, e, &S);
                    if (a + L >= B) stop = 1;
                } else if (L < s.Li) {
                    s.Li = L;
                    s.ei = e;
                }
                /* done when the bracket is closed or the model promises
                 * little more length than the feasible one -- but a short
                 * rest of the piece is tried whole first, rather than left as
                 * a sliver */
                if (!stop && ((s.Li < HUGE_VAL && s.Li - s.Lf <= KERF_OFF_BRACKET * s.Li) ||
                              (s.have && s.ef > 0 &&
                               pow(ds->tol / s.ef, 1.0 / s.ord) - 1.0 <= KERF_OFF_BRACKET))) {
                    if (s.have && !s.tail && B - a - s.Lf > 0 && B - a - s.Lf < KERF_OFF_TAIL * s.Lf) {
                        /* the whole rest, unless a shorter length already failed */
                        s.tail = s.Li > B - a ? 1 : 2;
                        L = s.tail == 1 ? B - a : 0.5 * (B - a);
                        continue;
                    }
                    stop = 1;
                }
            }
            if (stop) {
                done = search_certify(ds, P, a, &s);
                if (done || (!s.have && s.Li <= KERF_OFF_MIN_PIECE)) break;
                /* the candidate failed: search on below it */
                s.tail = 0;
                e = s.eprev;
                L = s.Lprev;
            }
            next = search_next(ds, &s, L, e, B - a);
            if (next < KERF_OFF_MIN_PIECE) break;
            if (s.have && next <= s.Lf * (1.0 + KERF_OFF_BRACKET) && s.Lf < B - a && !stop) {
                /* the model only creeps on: settle on what is feasible */
                if (search_certify(ds, P, a, &s)) break;
                s.tail = 0;
                next = search_next(ds, &s, s.Lprev, s.eprev, B - a);
                if (next < KERF_OFF_MIN_PIECE) break;
            }
            L = next;
        }
        if (s.have && !done) done = search_certify(ds, P, a, &s);
        if (!done) {
            /* no certified length: shorter ones, each measured thoroughly */
            double Lt = s.have ? s.Lf : (s.Li < HUGE_VAL ? s.Li : L);
            int k;
            for (k = 0; k < KERF_OFF_RETRIES && !done; ++k) {
                Lt *= KERF_OFF_SHRINK;
                if (Lt < KERF_OFF_MIN_PIECE) break;
                s.ef = fit_and_measure(ds, P, a, a + Lt, &s.best, MEASURE_BOTH);
                if (s.ef <= ds->tol) {
                    s.Lf = Lt;
                    done = 1;
                }
            }
        }
        if (!done) {
            /* nothing met tol: take the shortest tried piece's fit as it is */
            double Lm = s.Li < HUGE_VAL ? s.Li : L;
            if (Lm < KERF_OFF_MIN_PIECE) Lm = B - a < KERF_OFF_MIN_PIECE ? B - a : KERF_OFF_MIN_PIECE;
            s.ef = fit_and_measure(ds, P, a, a + Lm, &s.best, MEASURE_BOTH);
            {
                /* the straight chord, when it measures better: where the
                 * method cannot represent the piece at all, and on slivers
                 * next to a cusp, where the offset's speed vanishes and the
                 * method's end conditions make its fit wild */
                kerf__odata o0, o1;
                kerf__oseg chord;
                double ec;
                memset(&chord, 0, sizeof chord);
                kerf__offset_data(P, a, &o0);
                kerf__offset_data(P, a + Lm, &o1);
                chord.degree = 1;
                chord.rational = 0;
                chord.pts[0] = o0.p[0];
                chord.pts[1] = o0.p[1];
                chord.pts[2] = o1.p[0];
                chord.pts[3] = o1.p[1];
                chord.w[0] = chord.w[1] = 1.0;
                ec = thorough_error(ds, P, a, a + Lm, &chord);
                if (!(s.ef < HUGE_VAL) || ec < s.ef) {
                    s.best = chord;
                    s.ef = ec;
                }
            }
            s.Lf = Lm;
            if (!(s.ef <= ds->tol)) ds->missed = 1;
        }
        if (accept(ds, out, &s.best, s.ef, a, a + s.Lf, ta, tb)) return KERF_ERR_NOMEM;
        Lacc = s.Lf;
        a = (a + s.Lf >= B || B - (a + s.Lf) < 1e-15) ? B : a + s.Lf;
    }
    return KERF_OK;
}

/* ---- the fitting method: a least-squares cubic B-spline per piece ----------- */

/* Spans tried before a piece is halved instead (keeps the dense system small). */
#define KERF_OFF_FIT_MAX_SPANS 48
/* Samples per span of the spline fit. */
#define KERF_OFF_FIT_PER_SPAN 8

/* Fit o on [A, B] with a clamped uniform cubic B-spline of m spans: end
 * points interpolated, end tangents along the offset's (c1 = p0 + al T0,
 * c_{m+1} = p1 - be T1), interior points free; least squares on chord-length
 * parameters refined by parameter correction.  Writes the m spans and their
 * progenitor ranges; returns the largest span error, or HUGE_VAL. */
static double fit_spline(drive_state *ds, const kerf__prog *P, double A, double B, size_t m,
                         const kerf_allocator *alloc, kerf__oseg *spans, double *ranges)
{
    size_t K = KERF_OFF_FIT_PER_SPAN * m + 8, ncp = m + 3, cols = 2 + 2 * (m - 1), rows = 2 * K;
    size_t i, j, k, pass;
    double *Am = NULL, *rhs = NULL, *x = NULL, *u = NULL, *sp = NULL, *ss = NULL, *cp = NULL, *knots = NULL;
    double worst = 0.0, T0[2], T1[2], p0[2], p1[2];
    kerf__odata o0, o1, om;
    kerf_bspline view;
    ++ds->fits;
    Am = (double *)kerf__alloc(alloc, rows * cols * sizeof(double));
    rhs = (double *)kerf__alloc(alloc, rows * sizeof(double));
    x = (double *)kerf__alloc(alloc, cols * sizeof(double));
    u = (double *)kerf__alloc(alloc, K * sizeof(double));
    sp = (double *)kerf__alloc(alloc, 2 * K * sizeof(double));
    ss = (double *)kerf__alloc(alloc, K * sizeof(double));
    cp = (double *)kerf__alloc(alloc, 2 * ncp * sizeof(double));
    knots = (double *)kerf__alloc(alloc, (ncp + 4) * sizeof(double));
    if (!Am || !rhs || !x || !u || !sp || !ss || !cp || !knots) {
        worst = -1.0;
        goto done;
    }
    kerf__offset_data(P, A, &o0);
    kerf__offset_data(P, B, &o1);
    kerf__offset_data(P, 0.5 * (A + B), &om);
    for (k = 0; k < 2; ++k) {
        double sg = om.g < 0 ? -1.0 : 1.0;
        T0[k] = sg * o0.r1[k] / hypot(o0.r1[0], o0.r1[1]);
        T1[k] = sg * o1.r1[k] / hypot(o1.r1[0], o1.r1[1]);
        p0[k] = o0.p[k];
        p1[k] = o1.p[k];
    }
    for (i = 0; i < K; ++i) {
        kerf__odata o;
        ss[i] = A + (B - A) * (double)i / (double)(K - 1);
        kerf__offset_data(P, ss[i], &o);
        sp[2 * i] = o.p[0];
        sp[2 * i + 1] = o.p[1];
    }
    {
        double tot = 0.0;
        u[0] = 0.0;
        for (i = 1; i < K; ++i) {
            tot += hypot(sp[2 * i] - sp[2 * i - 2], sp[2 * i + 1] - sp[2 * i - 1]);
            u[i] = tot;
        }
        for (i = 0; i < K; ++i) u[i] = tot > 0 ? u[i] / tot : (double)i / (double)(K - 1);
    }
    for (i = 0; i < 4; ++i) {
        knots[i] = 0.0;
        knots[ncp + i] = 1.0;
    }
    for (i = 1; i < m; ++i) knots[3 + i] = (double)i / (double)m;
    view.degree = 3;
    view.dim = 2;
    view.count = ncp;
    view.points = cp;
    view.weights = NULL;
    view.knot_count = ncp + 4;
    view.knots = knots;
    view.periodic = 0;
    for (pass = 0; pass <= KERF_OFF_PARAM_PASSES_FIT; ++pass) {
        /* basis values N_j(u_i) by evaluating with unit control values */
        memset(Am, 0, rows * cols * sizeof(double));
        for (i = 0; i < K; ++i) {
            double N[KERF_OFF_FIT_MAX_SPANS + 3];
            for (j = 0; j < ncp; ++j) {
                double val[2];
                size_t q;
                for (q = 0; q < 2 * ncp; ++q) cp[q] = 0.0;
                cp[2 * j] = 1.0;
                kerf_bspline_eval(&view, u[i], val, NULL);
                N[j] = val[0];
            }
            for (k = 0; k < 2; ++k) {
                size_t row = 2 * i + k;
                /* known part: p0 (N0 + N1) + p1 (N_{m+1} + N_{m+2}) */
                rhs[row] = sp[2 * i + k] - p0[k] * (N[0] + N[1]) - p1[k] * (N[ncp - 2] + N[ncp - 1]);
                Am[row * cols + 0] = T0[k] * N[1];
                Am[row * cols + 1] = -T1[k] * N[ncp - 2];
                for (j = 2; j + 2 < ncp + 1 && j <= m; ++j) Am[row * cols + 2 + 2 * (j - 2) + k] = N[j];
            }
        }
        if (kerf_lsq_solve(rows, cols, Am, 1, rhs, 0, NULL, NULL, alloc, x, NULL) < 0) {
            worst = HUGE_VAL;
            goto done;
        }
        for (k = 0; k < 2; ++k) {
            cp[k] = p0[k];
            cp[2 + k] = p0[k] + x[0] * T0[k];
            cp[2 * (ncp - 2) + k] = p1[k] - x[1] * T1[k];
            cp[2 * (ncp - 1) + k] = p1[k];
            for (j = 2; j <= m; ++j) cp[2 * j + k] = x[2 + 2 * (j - 2) + k];
        }
        /* parameter correction: each sample's parameter to its nearest point */
        for (i = 1; i + 1 < K; ++i) {
            int it;
            for (it = 0; it < 2; ++it) {
                double dv[6], f, fp;
                kerf_bspline_deriv(&view, 2, u[i], dv, NULL);
                f = (dv[0] - sp[2 * i]) * dv[2] + (dv[1] - sp[2 * i + 1]) * dv[3];
                fp = dv[2] * dv[2] + dv[3] * dv[3] + (dv[0] - sp[2 * i]) * dv[4] + (dv[1] - sp[2 * i + 1]) * dv[5];
                if (fp > 0) u[i] -= f / fp;
                if (u[i] < 0) u[i] = 0;
                if (u[i] > 1) u[i] = 1;
            }
        }
    }
    /* spans as Bezier segments; progenitor ranges from the samples' parameters */
    for (k = 0; k < m; ++k) {
        double h[KERF_SEG_DOUBLES], a, b, ub = (double)(k + 1) / (double)m;
        kerf__bspline_span_bezier(&view, (double)k / (double)m, h, &a, &b);
        spans[k].degree = 3;
        spans[k].rational = 0;
        memcpy(spans[k].pts, h, 8 * sizeof(double));
        for (j = 0; j < 4; ++j) spans[k].w[j] = 1.0;
        /* progenitor parameter at spline parameter ub: interpolate (u_i, s_i) */
        if (k + 1 == m) {
            ranges[k + 1] = B;
        } else {
            /* interpolate (u_i, s_i), then the foot point of the junction */
            double guess;
            for (i = 1; i < K && u[i] < ub; ++i) continue;
            guess = (i >= K || u[i] <= u[i - 1]) ? ss[i - 1]
                                                 : ss[i - 1] + (ss[i] - ss[i - 1]) * (ub - u[i - 1]) / (u[i] - u[i - 1]);
            guess = foot_param(P, h + 3 * 2, guess, 0.0, 1.0, 0.0, NULL);
            ranges[k + 1] = guess < A ? A : (guess > B ? B : guess);
        }
    }
    ranges[0] = A;
    for (k = 0; k < m; ++k) {
        double e = thorough_error(ds, P, ranges[k], ranges[k + 1], &spans[k]);
        if (e > worst) worst = e;
    }
done:
    kerf__free(alloc, Am);
    kerf__free(alloc, rhs);
    kerf__free(alloc, x);
    kerf__free(alloc, u);
    kerf__free(alloc, sp);
    kerf__free(alloc, ss);
    kerf__free(alloc, cp);
    kerf__free(alloc, knots);
    return worst;
}

static kerf_status drive_fit(drive_state *ds, const kerf__prog *P, double A, double B, double ta, double tb,
                             out_chain *out)
{
    kerf__oseg spans[KERF_OFF_FIT_MAX_SPANS];
    double ranges[KERF_OFF_FIT_MAX_SPANS + 1], e = HUGE_VAL;
    size_t m = 1, k;
    while (m <= KERF_OFF_FIT_MAX_SPANS) {
        e = fit_spline(ds, P, A, B, m, out->alloc, spans, ranges);
        if (e < 0) return KERF_ERR_NOMEM;
        if (e <= ds->tol) break;
        {
            /* error ~ (1/m)^4: the span count that should meet tol, plus one */
            double want = e < HUGE_VAL ? (double)m * pow(e / (KERF_OFF_AIM * ds->tol), 0.25) : 2.0 * (double)m;
            size_t next = (size_t)ceil(want);
            m = next > m ? next : m + 1;
        }
    }
    if (m > KERF_OFF_FIT_MAX_SPANS) {
        /* too many spans for one system: halve the piece */
        kerf_status s1, s2;
        double mid = 0.5 * (A + B);
        if (B - A < KERF_OFF_MIN_PIECE) {
            ds->missed = 1;
            return KERF_WARN_TOLERANCE;
        }
        s1 = drive_fit(ds, P, A, mid, ta, tb, out);
        if (s1 < 0) return s1;
        s2 = drive_fit(ds, P, mid, B, ta, tb, out);
        if (s2 < 0) return s2;
        return s1 > 0 ? s1 : s2;
    }
    if (e > ds->worst) ds->worst = e;
    for (k = 0; k < m; ++k) {
        if (out->count >= ds->max_segments) {
            ds->missed = 1;
            return KERF_WARN_TOLERANCE;
        }
        if (chain_push(out, &spans[k], ta + ranges[k] * (tb - ta), ta + ranges[k + 1] * (tb - ta)) != 0)
            return KERF_ERR_NOMEM;
    }
    return KERF_OK;
}

/* One regular piece: the fitting method covers it with its own spline
 * driver, every other method (auto included: it chooses per segment, see
 * fit_and_measure) with the segment driver. */
static kerf_status drive_regular(drive_state *ds, const kerf__prog *P, double A, double B, double ta, double tb,
                                 out_chain *out)
{
    if (ds->method == KERF_OFFSET_FIT) return drive_fit(ds, P, A, B, ta, tb, out);
    return drive_piece(ds, P, A, B, ta, tb, out);
}

static kerf_status check_offset_args(const kerf_curve *curve, double d, double tol,
                                     const kerf_offset_options *o, kerf_report *r)
{
    KERF_TRY(check_planar(curve, 1, r));
    KERF_TRY(kerf__check_length(d, 2, "d", r));
    if (!(tol > 0.0) || !kerf__finite(tol))
        return kerf__fail(r, KERF_ERR_INVALID, 3, -1, "tolerance %g must be positive and finite", tol);
    KERF_TRY(kerf__check_length(tol, 3, "tol", r));
    {
        /* the offset's coordinates reach |d| past the curve's: a tolerance
         * below their rounding is never met (d = -7e38 at tol 0.08 ran the
         * driver to its segment limit, 10 s per call under the fuzzer) */
        double m = kerf__curve_coord_max(curve) + fabs(d);
        if (tol < KERF_OFFSET_TOL_REL_MIN * m)
            return kerf__fail(r, KERF_ERR_RANGE, 3, -1,
                              "tol %g is below what double precision resolves at coordinates of %g: at least %g", tol,
                              m, KERF_OFFSET_TOL_REL_MIN * m);
    }
    if (o) {
        if (o->version != KERF_OFFSET_OPTIONS_VERSION)
            return kerf__fail(r, KERF_ERR_VERSION, 4, -1, "offset options version %u is unknown", o->version);
        if (o->method < 0 || o->method >= KERF_OFFSET_METHOD_COUNT)
            return kerf__fail(r, KERF_ERR_INVALID, 4, -1, "unknown offset method %d", (int)o->method);
        if (o->max_segments == 0 || o->samples < 4 || o->samples > 10000)
            return kerf__fail(r, KERF_ERR_INVALID, 4, -1,
                              "offset options need max_segments >= 1 and samples in 4..10000");
    }
    return KERF_OK;
}

/* Offset every segment with one method into `out`. */
static kerf_status offset_with(drive_state *ds, const kerf_curve *curve, double d, out_chain *out,
                               kerf_report *report)
{
    size_t i, n = kerf_curve_segment_count(curve), j;
    kerf_status worst = KERF_OK;
    for (i = 0; i < n; ++i) {
        kerf_bezier seg;
        kerf__prog P;
        double a, b, cuts[BP_MAX + KERF_OFF_FALLBACK_SAMPLES + 2];
        size_t nc, m;
        kerf__oseg ex;
        kerf_curve_segment(curve, i, &seg, &a, &b, NULL);
        kerf__prog_init(&P, &seg, d);
        {
            /* a zero first derivative anywhere means no normal there */
            double D[8];
            kerf__prog_derivs(&P, 0.0, D);
            if (D[2] == 0.0 && D[3] == 0.0)
                return kerf__fail(report, KERF_ERR_DEGENERATE, 1, (long long)i,
                                  "segment %zu has r' = 0 at its start (coincident control points)", i);
            kerf__prog_derivs(&P, 1.0, D);
            if (D[2] == 0.0 && D[3] == 0.0)
                return kerf__fail(report, KERF_ERR_DEGENERATE, 1, (long long)i,
                                  "segment %zu has r' = 0 at its end (coincident control points)", i);
        }
        if ((ds->method == KERF_OFFSET_EXACT || ds->method == KERF_OFFSET_AUTO) &&
            kerf__offset_exact(&P, 0.0, 1.0, &ex)) {
            ++ds->fits;
            if (chain_push(out, &ex, a, b) != 0) return KERF_ERR_NOMEM;
            continue;
        }
        if (ds->method == KERF_OFFSET_EXACT)
            return kerf__fail(report, KERF_ERR_INVALID, 4, (long long)i,
                              "segment %zu is neither a line nor a circular arc: its offset has no "
                              "exact representation (use another method)", i);
        nc = 0;
        cuts[nc++] = 0.0;
        m = segment_cusps(&P, cuts + 1, BP_MAX + KERF_OFF_FALLBACK_SAMPLES);
        for (j = 0; j < m; ++j)
            if (cuts[1 + j] > cuts[nc - 1] + 1e-12 && cuts[1 + j] < 1.0 - 1e-12) cuts[nc++] = cuts[1 + j];
        cuts[nc++] = 1.0;
        for (j = 0; j + 1 < nc; ++j) {
            kerf_status st = drive_regular(ds, &P, cuts[j], cuts[j + 1], a, b, out);
            if (st < 0) return st;
            if (st > 0) worst = st;
        }
    }
    return worst;
}

static kerf_status finish(out_chain *oc, const kerf_curve *curve, const kerf_allocator *alloc,
                          kerf_curve **out, kerf_report *report)
{
    size_t k;
    double *params;
    kerf_bezier *views;
    kerf_status st;
    if (oc->count == 0) return kerf__fail(report, KERF_ERR_DEGENERATE, 1, -1, "the offset is empty");
    views = (kerf_bezier *)kerf__alloc(alloc, oc->count * sizeof *views);
    params = (double *)kerf__alloc(alloc, (oc->count + 1) * sizeof(double));
    if (!views || !params) {
        kerf__free(alloc, views);
        kerf__free(alloc, params);
        return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    }
    for (k = 0; k < oc->count; ++k) {
        views[k].degree = oc->segs[k].degree;
        views[k].dim = 2;
        views[k].points = oc->segs[k].pts;
        views[k].weights = oc->segs[k].rational ? oc->segs[k].w : NULL;
        params[k] = oc->ta[k];
    }
    params[oc->count] = oc->tb[oc->count - 1];
    /* the breaks must increase: a zero-length piece (at a cusp) moves to the
     * next representable value */
    for (k = 1; k <= oc->count; ++k)
        if (!(params[k] > params[k - 1])) params[k] = nextafter(params[k - 1], HUGE_VAL);
    st = kerf_curve_from_beziers(oc->count, views, kerf_curve_is_closed(curve), alloc, out, NULL);
    if (st >= 0) kerf__curve_set_params(*out, params);
    kerf__free(alloc, views);
    kerf__free(alloc, params);
    if (st < 0) return kerf__fail(report, st, 1, -1, "building the offset chain failed: %s", kerf_status_str(st));
    return KERF_OK;
}

kerf_status kerf_curve_offset(const kerf_curve *curve, double d, double tol,
                              const kerf_offset_options *options, const kerf_allocator *alloc,
                              kerf_curve **out, kerf_report *report)
{
    kerf_offset_options o = KERF_OFFSET_OPTIONS_INIT;
    drive_state ds;
    out_chain oc;
    kerf_status st;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(out, 6, "out", report));
    *out = NULL;
    KERF_TRY(check_offset_args(curve, d, tol, options, report));
    if (options) o = *options;
    memset(&ds, 0, sizeof ds);
    ds.method = o.method;
    ds.samples = o.samples;
    ds.tol = tol;
    ds.max_segments = o.max_segments;
    memset(&oc, 0, sizeof oc);
    oc.alloc = alloc;
    {
        /* degenerate ends (coincident control points, zero-length segments)
         * replaced within KERF_REG_MOVE tol: their tangent is the limit one */
        kerf_curve *reg = NULL;
        if (kerf__curve_regular(curve, KERF_REG_MOVE * tol, alloc, &reg) != KERF_OK)
            return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
        st = offset_with(&ds, reg ? reg : curve, d, &oc, report);
        kerf_curve_free(reg);
    }
    if (st < 0) {
        chain_free(&oc);
        return st == KERF_ERR_NOMEM ? kerf__fail(report, st, 5, -1, "out of memory") : st;
    }
    {
        kerf_status fs = finish(&oc, curve, alloc, out, report);
        chain_free(&oc);
        if (fs < 0) return fs;
    }
    if (report) {
        report->residual = ds.worst;
        report->iterations = ds.fits;
    }
    if (ds.missed || st > 0)
        return kerf__fail(report, KERF_WARN_TOLERANCE, 3, -1,
                          "method %s did not meet tol %g everywhere: max error %g",
                          kerf_offset_method_name(ds.method), tol, ds.worst);
    return kerf__done(report, KERF_OK);
}

/* ---- the independent checker ------------------------------------------------ */

double kerf__curves_distance(const kerf_curve *const *curves, size_t count, const double *q)
{
    size_t i, k;
    double best = HUGE_VAL;
    for (i = 0; i < count; ++i) {
        size_t n = kerf_curve_segment_count(curves[i]);
        for (k = 0; k < n; ++k) {
            kerf_bezier s;
            double lo[2], hi[2], dx, dy, dist;
            kerf_curve_segment(curves[i], k, &s, NULL, NULL, NULL);
            kerf_bezier_bbox_hull(&s, lo, hi, NULL);
            dx = fmax(0.0, fmax(lo[0] - q[0], q[0] - hi[0]));
            dy = fmax(0.0, fmax(lo[1] - q[1], q[1] - hi[1]));
            if (hypot(dx, dy) >= best) continue; /* the box is farther than the best so far */
            if (kerf_bezier_nearest(&s, q, NULL, NULL, &dist, NULL) == KERF_OK && dist < best) best = dist;
        }
    }
    return best;
}

static double chain_distance(const kerf_curve *c, const double *q)
{
    return kerf__curves_distance(&c, 1, q);
}

kerf_status kerf_curve_offset_error(const kerf_curve *curve, double d, const kerf_curve *offset,
                                    uint32_t samples, double *error, kerf_report *report)
{
    size_t k, n, m;
    uint32_t j;
    double worst = 0.0;
    KERF_BEGIN(report);
    KERF_TRY(check_planar(curve, 1, report));
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    KERF_TRY(check_planar(offset, 3, report));
    if (samples < 1) return kerf__fail(report, KERF_ERR_INVALID, 4, -1, "samples must be at least 1");
    KERF_TRY(kerf__check_ptr(error, 5, "error", report));
    n = kerf_curve_segment_count(curve);
    m = kerf_curve_segment_count(offset);
    /* output -> progenitor: | distance to the source segment - |d| | */
    for (k = 0; k < m; ++k) {
        kerf_bezier s, src;
        double a, b, u, mid;
        size_t i;
        kerf_curve_segment(offset, k, &s, &a, &b, NULL);
        mid = 0.5 * (a + b);
        if (locate(curve, mid, &i, &u, NULL) != KERF_OK)
            return kerf__fail(report, KERF_ERR_DOMAIN, 3, (long long)k,
                              "offset segment %zu lies outside the input's parameter range", k);
        kerf_curve_segment(curve, i, &src, NULL, NULL, NULL);
        for (j = 0; j <= samples; ++j) {
            double q[2], dist;
            kerf_bezier_eval(&s, (double)j / samples, q, NULL);
            kerf_bezier_nearest(&src, q, NULL, NULL, &dist, NULL);
            worst = fmax(worst, fabs(dist - fabs(d)));
        }
    }
    /* exact offset -> output: global distance to the output chain */
    for (k = 0; k < n; ++k) {
        kerf_bezier s;
        kerf__prog P;
        kerf_curve_segment(curve, k, &s, NULL, NULL, NULL);
        kerf__prog_init(&P, &s, d);
        for (j = 0; j <= samples; ++j) {
            kerf__odata o;
            kerf__offset_data(&P, (double)j / samples, &o);
            worst = fmax(worst, chain_distance(offset, o.p));
        }
    }
    *error = worst;
    return kerf__done(report, KERF_OK);
}
