/*
 * offset_curve.c - the adaptive driver behind kerf_curve_offset, and the
 * methods' names.  The exact offset's evaluation is offset_eval.c, its cusps
 * and curvature range offset_cusps.c, the error measure and the screen
 * offset_error.c, the methods offset_methods.c, the independent checker
 * offset_check.c (docs/algorithms/offset-curves.md).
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

/* The measures' absolute accuracy, relative to the tolerance: a foot point
 * Newton stops as soon as an upper bound of the distance it yields is known
 * to within this (kerf__off_foot_param), so an error sample overstates
 * the true one by at most KERF_OFF_MEASURE_EPS tol and never understates
 * it. */
#define KERF_OFF_MEASURE_EPS 1e-3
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
    return kerf__off_screen_error(P, a, b, S, KERF_OFF_MEASURE_EPS * ds->tol, limit);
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

/* One regular piece [A, B] of segment P under way (drive_piece): where the
 * next output segment starts, the last one's length, the whole piece's
 * error, and the plan of equal parts. */
typedef struct {
    drive_state *ds;
    const kerf__prog *P;
    out_chain *out;
    double A, B, ta, tb; /* the piece and the chain map ta + t (tb - ta) */
    double a;            /* the next output segment's start */
    double Lacc;         /* the last accepted length */
    double ewhole;       /* the whole piece's error (auto), -1 before it is known */
    int plan, dir;       /* equal parts planned for the rest (0: none), its last change */
    int done_parts;      /* parts made by planning */
} piece_run;

/* The segment limit: the rest of the piece as one segment, so the result
 * still covers the curve and says what error it reached. */
static kerf_status piece_limit(piece_run *R)
{
    kerf__oseg S;
    double e = fit_and_measure(R->ds, R->P, R->a, R->B, &S, MEASURE_BOTH);
    if (!(e < HUGE_VAL)) return KERF_WARN_TOLERANCE;
    R->ds->missed = 1;
    return accept(R->ds, R->out, &S, e, R->a, R->B, R->ta, R->tb) ? KERF_ERR_NOMEM : KERF_WARN_TOLERANCE;
}

/* At the piece's start with auto: the previous piece's parts (neighbouring
 * pieces of a chain are alike; the plan may still take parts away, down to
 * one), or the whole piece first and, if it fails, the parts its error
 * predicts at the order KERF_OFF_PLAN_ORDER, if few (the other methods keep
 * the plain length search, which they were measured with).  1 when the
 * whole piece was accepted, -1 when out of memory, else 0. */
static int piece_start(piece_run *R)
{
    drive_state *ds = R->ds;
    kerf__oseg S;
    double e;
    if (ds->last_parts >= 2) {
        R->plan = ds->last_parts;
        ds->last_parts = 0;
        return 0;
    }
    e = fit_and_measure(ds, R->P, R->A, R->B, &S, MEASURE_SCREEN);
    if (e <= ds->tol) {
        double et = thorough_error(ds, R->P, R->A, R->B, &S);
        if (et <= ds->tol) return accept(ds, R->out, &S, et, R->A, R->B, R->ta, R->tb) ? -1 : 1;
        e = et;
    }
    R->ewhole = e;
    if (e < HUGE_VAL) {
        double n = ceil(pow(e / (KERF_OFF_AIM_NEAR * ds->tol), 1.0 / KERF_OFF_PLAN_ORDER));
        R->plan = n < 2 ? 2 : n <= KERF_OFF_PLAN_MAX ? (int)n : 0;
    }
    return 0;
}

/* Planned: the rest in `plan` equal parts; a part that fails adds one, a
 * part whose error promises that one fewer would do (at the order
 * KERF_OFF_PLAN_ORDER) takes one away -- unless the count just went up, or
 * the whole piece is known to fail.  1 when the piece is done in equal
 * parts throughout (the next piece starts with their count), -1 when out of
 * memory, 0 when the plan gave up (too many parts) or there is none. */
static int piece_plan(piece_run *R)
{
    drive_state *ds = R->ds;
    kerf__oseg S;
    while (R->plan > 0 && R->plan <= KERF_OFF_PLAN_MAX) {
        double Lp = (R->B - R->a) / R->plan;
        double e = fit_and_measure(ds, R->P, R->a, R->a + Lp, &S, MEASURE_THOROUGH);
        int plan = R->plan;
        if (R->dir != 1 && plan >= 2 && (plan > 2 || R->a > R->A || R->ewhole < 0) &&
            e * pow((double)plan / (plan - 1), KERF_OFF_PLAN_ORDER) <= KERF_OFF_PLAN_FEWER * ds->tol) {
            --R->plan;
            R->dir = -1;
            continue;
        }
        if (e <= ds->tol) {
            double end = plan == 1 ? R->B : R->a + Lp;
            if (accept(ds, R->out, &S, e, R->a, end, R->ta, R->tb)) return -1;
            R->a = end;
            R->Lacc = Lp;
            --R->plan;
            ++R->done_parts;
            R->dir = 0;
            if (R->plan == 0) {
                ds->last_parts = R->done_parts >= 2 ? R->done_parts : 0;
                return 1;
            }
            continue;
        }
        ++R->plan;
        R->dir = 1;
    }
    return 0;
}

/* One step of the length search at L with screened error e: *stop when it
 * settles (the bracket closed, or the model promising little more length
 * than the feasible one) -- but a short rest of the piece is tried whole
 * first, rather than left as a sliver; nonzero when the next length is
 * already set in *L. */
static int search_step(piece_run *R, search *s, kerf__oseg *S, double *L, double e, int *stop)
{
    drive_state *ds = R->ds;
    double rest = R->B - R->a;
    if (s->tail == 2) {
        /* the rest split in two equal halves instead of a sliver */
        if (e <= ds->tol) search_record(s, *L, e, S);
        *stop = 1;
        return 0;
    }
    if (s->tail == 1 && !(e <= ds->tol)) {
        s->tail = 2;
        *L = 0.5 * rest;
        return 1;
    }
    if (e <= ds->tol) {
        if (*L > s->Lf) search_record(s, *L, e, S);
        if (R->a + *L >= R->B) *stop = 1;
    } else if (*L < s->Li) {
        s->Li = *L;
        s->ei = e;
    }
    if (!*stop && ((s->Li < HUGE_VAL && s->Li - s->Lf <= KERF_OFF_BRACKET * s->Li) ||
                   (s->have && s->ef > 0 && pow(ds->tol / s->ef, 1.0 / s->ord) - 1.0 <= KERF_OFF_BRACKET))) {
        if (s->have && !s->tail && rest - s->Lf > 0 && rest - s->Lf < KERF_OFF_TAIL * s->Lf) {
            /* the whole rest, unless a shorter length already failed */
            s->tail = s->Li > rest ? 1 : 2;
            *L = s->tail == 1 ? rest : 0.5 * rest;
            return 1;
        }
        *stop = 1;
    }
    return 0;
}

/* The length search from R->a, first trying *L (left at the last length
 * tried): s ends with the certified length (1), or with what was learnt
 * when none was certified (0). */
static int piece_search(piece_run *R, search *s, double *Lio)
{
    drive_state *ds = R->ds;
    kerf__oseg S;
    double L = *Lio;
    int tries, done = 0;
    for (tries = 0; tries < KERF_OFF_MAX_TRIES && !done; ++tries) {
        double e = fit_and_measure(ds, R->P, R->a, R->a + L, &S, MEASURE_SCREEN), next;
        int stop = 0;
        if (search_step(R, s, &S, &L, e, &stop)) continue;
        if (stop) {
            done = search_certify(ds, R->P, R->a, s);
            if (done || (!s->have && s->Li <= KERF_OFF_MIN_PIECE)) break;
            /* the candidate failed: search on below it */
            s->tail = 0;
            e = s->eprev;
            L = s->Lprev;
        }
        next = search_next(ds, s, L, e, R->B - R->a);
        if (next < KERF_OFF_MIN_PIECE) break;
        if (s->have && next <= s->Lf * (1.0 + KERF_OFF_BRACKET) && s->Lf < R->B - R->a && !stop) {
            /* the model only creeps on: settle on what is feasible */
            if (search_certify(ds, R->P, R->a, s)) break;
            s->tail = 0;
            next = search_next(ds, s, s->Lprev, s->eprev, R->B - R->a);
            if (next < KERF_OFF_MIN_PIECE) break;
        }
        L = next;
    }
    if (s->have && !done) done = search_certify(ds, R->P, R->a, s);
    *Lio = L;
    return done;
}

/* No certified length: shorter ones, each measured thoroughly, from Lt;
 * nonzero when one met tol (into s). */
static int piece_shrink(piece_run *R, search *s, double Lt)
{
    int k;
    for (k = 0; k < KERF_OFF_RETRIES; ++k) {
        Lt *= KERF_OFF_SHRINK;
        if (Lt < KERF_OFF_MIN_PIECE) break;
        s->ef = fit_and_measure(R->ds, R->P, R->a, R->a + Lt, &s->best, MEASURE_BOTH);
        if (s->ef <= R->ds->tol) {
            s->Lf = Lt;
            return 1;
        }
    }
    return 0;
}

/* Nothing met tol: the shortest tried piece's fit (Lm) as it is, or the
 * straight chord, when it measures better: where the method cannot
 * represent the piece at all, and on slivers next to a cusp, where the
 * offset's speed vanishes and the method's end conditions make its fit
 * wild. */
static void piece_last_resort(piece_run *R, search *s, double Lm)
{
    drive_state *ds = R->ds;
    double a = R->a, ec;
    kerf__odata o0, o1;
    kerf__oseg chord;
    if (Lm < KERF_OFF_MIN_PIECE) Lm = R->B - a < KERF_OFF_MIN_PIECE ? R->B - a : KERF_OFF_MIN_PIECE;
    s->ef = fit_and_measure(ds, R->P, a, a + Lm, &s->best, MEASURE_BOTH);
    memset(&chord, 0, sizeof chord);
    kerf__offset_data(R->P, a, &o0);
    kerf__offset_data(R->P, a + Lm, &o1);
    chord.degree = 1;
    chord.rational = 0;
    chord.pts[0] = o0.p[0];
    chord.pts[1] = o0.p[1];
    chord.pts[2] = o1.p[0];
    chord.pts[3] = o1.p[1];
    chord.w[0] = chord.w[1] = 1.0;
    ec = thorough_error(ds, R->P, a, a + Lm, &chord);
    if (!(s->ef < HUGE_VAL) || ec < s->ef) {
        s->best = chord;
        s->ef = ec;
    }
    s->Lf = Lm;
    if (!(s->ef <= ds->tol)) ds->missed = 1;
}

/* The next output segment from R->a by the length search (planning gave
 * none), L the rest of the piece when this step began; nonzero when out of
 * memory. */
static int piece_next(piece_run *R, double L)
{
    drive_state *ds = R->ds;
    search s;
    int done;
    memset(&s, 0, sizeof s);
    s.Li = s.ei = HUGE_VAL;
    s.ord = kerf__offset_order(ds->method);
    if (R->Lacc > 0 && R->Lacc < L) L = R->Lacc; /* the previous segment's length: a good first guess */
    if (R->a == R->A && R->ewhole >= 0) {
        /* the whole piece is known to fail: the model's next length */
        s.Li = R->B - R->A;
        s.ei = R->ewhole;
        L = search_next(ds, &s, R->B - R->A, R->ewhole, R->B - R->A);
    }
    done = piece_search(R, &s, &L);
    if (!done) done = piece_shrink(R, &s, s.have ? s.Lf : (s.Li < HUGE_VAL ? s.Li : L));
    if (!done) piece_last_resort(R, &s, s.Li < HUGE_VAL ? s.Li : L);
    if (accept(ds, R->out, &s.best, s.ef, R->a, R->a + s.Lf, R->ta, R->tb)) return -1;
    R->Lacc = s.Lf;
    R->a = (R->a + s.Lf >= R->B || R->B - (R->a + s.Lf) < 1e-15) ? R->B : R->a + s.Lf;
    return 0;
}

/* Approximate the regular piece [A, B] of segment P (chain map ta + t*(tb-ta)). */
static kerf_status drive_piece(drive_state *ds, const kerf__prog *P, double A, double B, double ta,
                               double tb, out_chain *out)
{
    piece_run R;
    memset(&R, 0, sizeof R);
    R.ds = ds;
    R.P = P;
    R.out = out;
    R.A = A;
    R.B = B;
    R.ta = ta;
    R.tb = tb;
    R.a = A;
    R.ewhole = -1.0;
    while (R.a < B) {
        double L = B - R.a;
        int r = 0;
        if (out->count + 1 >= ds->max_segments) return piece_limit(&R);
        if (R.a == A && ds->method == KERF_OFFSET_AUTO) r = piece_start(&R);
        if (r == 0) r = piece_plan(&R);
        if (r < 0) return KERF_ERR_NOMEM;
        if (r > 0) return KERF_OK;
        if (R.a >= B) break;
        R.plan = 0;
        if (piece_next(&R, L)) return KERF_ERR_NOMEM;
    }
    return KERF_OK;
}

/* ---- the fitting method: a least-squares cubic B-spline per piece ----------- */

/* The spline fit of [A, B] in m spans (offset_fit.c), each span's error
 * by the thorough measure: the largest, HUGE_VAL when the least squares
 * failed, -1 when out of memory. */
static double fit_spline(drive_state *ds, const kerf__prog *P, double A, double B, size_t m,
                         const kerf_allocator *alloc, kerf__oseg *spans, double *ranges)
{
    size_t k;
    double worst = 0.0;
    int r;
    ++ds->fits;
    r = kerf__off_fit_spline(P, A, B, m, alloc, spans, ranges);
    if (r != 0) return r < 0 ? -1.0 : HUGE_VAL;
    for (k = 0; k < m; ++k) {
        double e = thorough_error(ds, P, ranges[k], ranges[k + 1], &spans[k]);
        if (e > worst) worst = e;
    }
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
    KERF_TRY(kerf__off_check_planar(curve, 1, r));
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
        double a, b, cuts[KERF_OFF_CUSPS_MAX + 2];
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
        m = kerf__off_segment_cusps(&P, cuts + 1, KERF_OFF_CUSPS_MAX);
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
