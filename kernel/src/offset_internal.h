/*
 * offset_internal.h - what the offset driver (offset_curve.c) and the
 * approximation methods (offset_methods.c) share: the progenitor segment, the
 * exact offset's local data, and the output segment.  Their evaluation is
 * offset_eval.c, below both; the driver calls the methods, never the other
 * way round.
 */
#ifndef KERF_OFFSET_INTERNAL_H
#define KERF_OFFSET_INTERNAL_H

#include "internal.h"

/* |1 + d k| is clamped from below by this when the offset curvature
 * k / |1 + d k| is formed at a cusp end point, where it is infinite. */
#define KERF_OFF_GMIN 1e-12

/* Degree up to which integral segments are evaluated in power form (the
 * error measurement's hot path; Horner in t on [0, 1] for these low degrees
 * loses at most a few ulps against de Casteljau). */
#define KERF_OFF_POWER_MAX 7

/* One planar progenitor segment (local parameter t in [0, 1]) and d. */
typedef struct {
    size_t n;
    int rational;
    size_t stride;
    double h[KERF_SEG_DOUBLES];
    double d;
    const kerf_bezier *seg;
    int power;                            /* pc valid */
    double pc[2 * (KERF_OFF_POWER_MAX + 1)]; /* power coefficients: x, then y */
    double m3;                            /* power: a bound on |r'''| over [0, 1] */
} kerf__prog;

/* Power coefficients of an integral planar segment's rows (stride 2). */
void kerf__power_form(size_t n, const double *pts, double *pc);
/* Value and derivatives 0..order (<= 3) at t from power coefficients. */
/* Length of (x, y) for the hot loops: sqrt(x^2 + y^2), which unlike
 * hypot() overflows for coordinates beyond ~1e150 (far outside any drawing;
 * an overflow shows as an infinite error, never as a false pass). */
static inline double kerf__len(double x, double y) { return sqrt(x * x + y * y); }
void kerf__power_derivs(size_t n, const double *pc, double t, size_t order, double *out);

/* The exact offset at one parameter. */
typedef struct {
    double p[2];   /* o = r + d n */
    double v[2];   /* o' = (1 + d k) r' */
    double acc[2]; /* o'' = d k' r' + (1 + d k) r'' */
    double tan[2]; /* unit tangent of o: sign(1 + d k) r'/|r'| */
    double k;      /* curvature of o: k / |1 + d k| */
    double g;      /* 1 + d k */
    double r[2];   /* progenitor point */
    double r1[2];  /* progenitor r' */
    double kr;     /* progenitor curvature */
} kerf__odata;

/* An output segment. */
typedef struct {
    size_t degree;
    int rational;
    double pts[(KERF_MAX_DEGREE + 1) * 2]; /* exact offsets keep the input degree */
    double w[KERF_MAX_DEGREE + 1];
} kerf__oseg;

/* An output segment prepared for repeated evaluation (kerf__oseg_prepare):
 * its power form when its degree allows, else the segment itself. */
typedef struct {
    const kerf__oseg *S;
    int power;    /* pc (and pw, rational) hold the power form */
    double pc[2 * (KERF_OFF_POWER_MAX + 1)]; /* w x, w y (rational) or x, y */
    double pw[KERF_OFF_POWER_MAX + 1];       /* w (rational) */
} kerf__oeval;

void kerf__prog_init(kerf__prog *P, const kerf_bezier *seg, double d);
/* r, r', r'', r''' at t (8 doubles). */
void kerf__prog_derivs(const kerf__prog *P, double t, double *d4);
/* Derivatives 0..order (<= 3) of the progenitor at t. */
void kerf__prog_d(const kerf__prog *P, double t, size_t order, double *out);
/* The exact offset point r + d n from r, r' (D[0..3]) and |r'| (v). */
void kerf__offset_point_of(const kerf__prog *P, const double *D, double v, double *p);
void kerf__offset_data(const kerf__prog *P, double t, kerf__odata *o);
/* Just the exact offset point r + d n at t (cheaper than kerf__offset_data). */
void kerf__offset_point(const kerf__prog *P, double t, double *p);
/* Prepare S (which must outlive E) for evaluation. */
void kerf__oseg_prepare(const kerf__oseg *S, kerf__oeval *E);
/* Point and first two derivatives of an output segment at u (6 doubles):
 * of a prepared one, and of any one directly. */
void kerf__oeval_derivs(const kerf__oeval *E, double u, double *d3);
void kerf__oseg_derivs(const kerf__oseg *S, double u, double *d3);
/* Just the point of a prepared output segment at u. */
void kerf__oeval_point(const kerf__oeval *E, double u, double *p);
/* Measured two-sided error of S against the exact offset on [a, b], to
 * within eps (overstated by at most eps, never understated at a sample). */
double kerf__seg_error(const kerf__prog *P, double a, double b, const kerf__oseg *S,
                       unsigned samples, double eps);
/* Approximate the exact offset on [a, b] with `method`; returns 0 when a
 * segment was produced, nonzero when the method does not apply there. */
int kerf__offset_fit(int method, const kerf__prog *P, double a, double b, unsigned samples,
                     kerf__oseg *out);
/* The two per-segment candidates of `auto` from shared end data: the G2
 * cubic (pnc-cubic) and the rational cubic (hoschek-rational); each exactly
 * what kerf__offset_fit gives for its method.  0 when produced. */
int kerf__offset_fit_auto(const kerf__prog *P, double a, double b, kerf__oseg *g2, kerf__oseg *rat);
/* Whether the whole segment's offset is exact by translation (lines) or by
 * scaling about the centre (circular arcs); fills out (degree of the input). */
int kerf__offset_exact(const kerf__prog *P, double a, double b, kerf__oseg *out);
/* Approximation order of a method (error ~ length^order), for the driver's
 * length model. */
double kerf__offset_order(int method);

/* offset_error.c: the foot point of q on the progenitor by Newton from s,
 * kept in [lo, hi] (err: |q - o(s*)|, within eps when eps > 0); the screen
 * of the driver's length search (forward error at a few parameters, its
 * peak estimated; HUGE_VAL as soon as a sample exceeds limit). */
double kerf__off_foot_param(const kerf__prog *P, const double *q, double s, double lo, double hi, double eps,
                            double *err);
double kerf__off_screen_error(const kerf__prog *P, double a, double b, const kerf__oseg *S, double eps,
                              double limit);

/* Samples per segment of the fallback cusp search (degree too high for the
 * polynomial form) and of the rational curvature-extreme search. */
#define KERF_OFF_FALLBACK_SAMPLES 256
/* The most cusps kerf__off_segment_cusps gives for one segment. */
#define KERF_OFF_CUSPS_MAX (KERF_ROOTS_MAX_DEGREE + 1 + KERF_OFF_FALLBACK_SAMPLES)

/* offset_cusps.c: a planar chain's check (argument arg), the segment and
 * local parameter of chain parameter t, one segment's cusps (local
 * parameters ascending, at most cap). */
kerf_status kerf__off_check_planar(const kerf_curve *c, int arg, kerf_report *r);
kerf_status kerf__off_locate(const kerf_curve *c, double t, size_t *seg, double *u, kerf_report *r);
size_t kerf__off_segment_cusps(const kerf__prog *P, double *out, size_t cap);

/* Offset points sampled per least-squares fit. */
#define KERF_OFF_FIT_SAMPLES 8

/* Relative size below which an end curvature counts as zero (times 1/chord). */
#define KERF_OFF_FLAT 1e-9

/* a x b of plane vectors. */
static inline double kerf__cross2(const double *a, const double *b) { return a[0] * b[1] - a[1] * b[0]; }

/* A piece's end data for the methods: the exact offset's end points,
 * tangents and curvatures, its chord, and sample points. */
typedef struct {
    double p0[2], p1[2], T0[2], T1[2], k0, k1, chord, D[2];
    double s[KERF_OFF_FIT_SAMPLES][2]; /* sample points of the exact offset */
} kerf__ends;

/* offset_methods.c: the end data of [a, b] (with the samples when
 * with_samples), and the G2 cubic (pnc-cubic). */
void kerf__off_end_data(const kerf__prog *P, double a, double b, kerf__ends *e, int with_samples);
int kerf__off_fit_pnc_cubic(const kerf__prog *P, double a, double b, kerf__oseg *S);
/* ... and the other direct methods, each as kerf__offset_fit gives it. */
int kerf__off_fit_tiller_hanson(const kerf__prog *P, double a, double b, kerf__oseg *S);
int kerf__off_fit_klass(const kerf__prog *P, double a, double b, kerf__oseg *S);
int kerf__off_fit_hoschek_cubic(const kerf__prog *P, double a, double b, kerf__oseg *S);
int kerf__off_fit_hoschek_quintic(const kerf__prog *P, double a, double b, kerf__oseg *S);
int kerf__off_fit_hoschek_rational(const kerf__prog *P, double a, double b, kerf__oseg *S);
/* offset_indirect.c: the indirect schemes (arc: pnc-rational, else
 * pnc-quintic) and pnc-quartic. */
int kerf__off_fit_pnc_indirect(const kerf__prog *P, double a, double b, int arc, kerf__oseg *S);
int kerf__off_fit_pnc_quartic(const kerf__prog *P, double a, double b, kerf__oseg *S);

/* Spans tried before a piece is halved instead (keeps the dense system small). */
#define KERF_OFF_FIT_MAX_SPANS 48
/* offset_fit.c: the least-squares cubic B-spline of m spans (at most
 * KERF_OFF_FIT_MAX_SPANS) to the exact offset on [A, B], its spans and their
 * progenitor ranges (m + 1); 0, 1 when the least squares failed, -1 when out
 * of memory. */
int kerf__off_fit_spline(const kerf__prog *P, double A, double B, size_t m, const kerf_allocator *alloc,
                         kerf__oseg *spans, double *ranges);

#endif /* KERF_OFFSET_INTERNAL_H */
