/*
 * offset_error.c - the two-sided error of an output segment against the
 * exact offset (kerf__seg_error, the driver's certificate) and the screen
 * that steers the driver's length search (kerf__off_screen_error).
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
 */
#include <float.h>
#include <string.h>

#include "offset_internal.h"

/* Newton steps for foot points in the error measurement. */
#define KERF_OFF_NEWTON_STEPS 12
/* Newton stops below this parameter step: convergence is quadratic, so the
 * parameter is then off by O(step^2) ~ 1e-14, and a foot parameter off by h
 * moves the measured distance by O(h^2 |o'|^2 / R), far below any tolerance. */
#define KERF_OFF_NEWTON_XTOL 1e-7
/* The forward measure covers the exact offset (kerf__seg_error) when its
 * samples' foot parameters start and end within KERF_OFF_FOOT_END of the
 * piece's ends (relative to its length) and advance by at most
 * KERF_OFF_FOOT_GAP sample spacings. */
#define KERF_OFF_FOOT_END 1e-9
#define KERF_OFF_FOOT_GAP 4.0
/* Successive parabolic interpolation steps refining the worst error sample
 * in the bracket of its neighbours (superlinear near a smooth peak). */
#define KERF_OFF_REFINE_STEPS 3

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
double kerf__off_foot_param(const kerf__prog *P, const double *q, double s, double lo, double hi, double eps,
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
    s = kerf__off_foot_param(P, q, s0 + *shift, a < b ? a : b, a < b ? b : a, eps, &e);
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


/* The screening measure of the length search: forward error only, at
 * KERF_OFF_SCREEN_SAMPLES + 1 parameters (a subset of the thorough
 * measure's), the worst one's peak estimated by the parabola through it and
 * its neighbours (no further evaluations).  It steers the search; a length
 * becomes output only when the thorough measure (kerf__seg_error) certifies
 * it. */
#define KERF_OFF_SCREEN_SAMPLES 8

double kerf__off_screen_error(const kerf__prog *P, double a, double b, const kerf__oseg *S, double eps,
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
