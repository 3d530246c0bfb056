/*
 * bench_eval - batch evaluation of planar Bézier cubics and quintics.
 *
 * Prints, for one million random parameters in one run: points per second of
 * kerf_bezier_eval_many, of a naive per-point de Casteljau loop, of
 * kerf_bezier_eval called per point, and of a plain power-basis Horner loop
 * (the speed limit), plus each method's rounding error against de Casteljau
 * in long double on the same points.  Targets (issue 2): batch within 1.5x
 * of Horner's time, at least 3x faster than naive de Casteljau, rounding
 * error within 4x of de Casteljau's.  Figures, not a pass/fail test; the exit
 * status is 0 unless a call fails.
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <kerf/kerf.h>
#include "bench_clock.h"

#define NPTS 1000000
#define REPS 15


static unsigned long long rng_state = 0x2545F4914F6CDD1DULL;
static double urand(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

/* The naive baseline: a textbook de Casteljau per point. */
static void naive_decasteljau(size_t n, const double *p, size_t count, const double *ts, double *out)
{
    double tmp[2 * (KERF_MAX_DEGREE + 1)];
    size_t j, r, i;
    for (j = 0; j < count; ++j) {
        double t = ts[j], s = 1.0 - t;
        memcpy(tmp, p, 2 * (n + 1) * sizeof(double));
        for (r = 1; r <= n; ++r)
            for (i = 0; i <= n - r; ++i) {
                tmp[2 * i] = s * tmp[2 * i] + t * tmp[2 * i + 2];
                tmp[2 * i + 1] = s * tmp[2 * i + 1] + t * tmp[2 * i + 3];
            }
        out[2 * j] = tmp[0];
        out[2 * j + 1] = tmp[1];
    }
}

/* Power-basis coefficients a_k = C(n,k) Delta^k P_0 and a Horner loop. */
static void to_power(size_t n, const double *p, double *a)
{
    double d[2 * (KERF_MAX_DEGREE + 1)];
    size_t k, i;
    double c = 1.0;
    memcpy(d, p, 2 * (n + 1) * sizeof(double));
    for (k = 0; k <= n; ++k) {
        if (k > 0) {
            for (i = 0; i + k <= n; ++i) {
                d[2 * i] = d[2 * i + 2] - d[2 * i];
                d[2 * i + 1] = d[2 * i + 3] - d[2 * i + 1];
            }
            c = c * (double)(n - k + 1) / (double)k;
        }
        a[2 * k] = c * d[0];
        a[2 * k + 1] = c * d[1];
    }
}

static void horner(size_t n, const double *a, size_t count, const double *ts, double *out)
{
    size_t j, k;
    for (j = 0; j < count; ++j) {
        double t = ts[j], x = a[2 * n], y = a[2 * n + 1];
        for (k = n; k-- > 0;) {
            x = x * t + a[2 * k];
            y = y * t + a[2 * k + 1];
        }
        out[2 * j] = x;
        out[2 * j + 1] = y;
    }
}

static void reference(size_t n, const double *p, size_t count, const double *ts, long double *out)
{
    long double tmp[2 * (KERF_MAX_DEGREE + 1)];
    size_t j, r, i;
    for (j = 0; j < count; ++j) {
        long double t = ts[j], s = 1.0L - t;
        for (i = 0; i < 2 * (n + 1); ++i) tmp[i] = p[i];
        for (r = 1; r <= n; ++r)
            for (i = 0; i <= n - r; ++i) {
                tmp[2 * i] = s * tmp[2 * i] + t * tmp[2 * i + 2];
                tmp[2 * i + 1] = s * tmp[2 * i + 1] + t * tmp[2 * i + 3];
            }
        out[2 * j] = tmp[0];
        out[2 * j + 1] = tmp[1];
    }
}

static void error_of(const double *got, const long double *ref, size_t count, double *maxe, double *rms)
{
    size_t i;
    long double s = 0.0L, m = 0.0L;
    for (i = 0; i < 2 * count; ++i) {
        long double e = fabsl((long double)got[i] - ref[i]);
        if (e > m) m = e;
        s += e * e;
    }
    *maxe = (double)m;
    *rms = (double)sqrtl(s / (long double)(2 * count));
}

static double sink;

typedef void (*method_fn)(size_t n, const double *p, const double *a, size_t count, const double *ts,
                          double *out);

static void m_batch(size_t n, const double *p, const double *a, size_t count, const double *ts, double *out)
{
    kerf_bezier b;
    (void)a;
    b.degree = n;
    b.dim = 2;
    b.points = p;
    b.weights = NULL;
    if (kerf_bezier_eval_many(&b, count, ts, out, NULL) != KERF_OK) {
        fprintf(stderr, "kerf_bezier_eval_many failed\n");
        exit(1);
    }
}

static void m_single(size_t n, const double *p, const double *a, size_t count, const double *ts, double *out)
{
    kerf_bezier b;
    size_t j;
    (void)a;
    b.degree = n;
    b.dim = 2;
    b.points = p;
    b.weights = NULL;
    for (j = 0; j < count; ++j)
        if (kerf_bezier_eval(&b, ts[j], out + 2 * j, NULL) != KERF_OK) exit(1);
}

static void m_naive(size_t n, const double *p, const double *a, size_t count, const double *ts, double *out)
{
    (void)a;
    naive_decasteljau(n, p, count, ts, out);
}

static void m_horner(size_t n, const double *p, const double *a, size_t count, const double *ts, double *out)
{
    (void)p;
    horner(n, a, count, ts, out);
}

static double best_time(method_fn f, size_t n, const double *p, const double *a, const double *ts,
                        double *out)
{
    double best = 1e300;
    int r;
    for (r = 0; r < 1; ++r) {
        double t0 = bench_now(), t1;
        f(n, p, a, NPTS, ts, out);
        t1 = bench_now();
        sink += out[NPTS];
        if (t1 - t0 < best) best = t1 - t0;
    }
    return best;
}

int main(void)
{
    static const size_t degrees[2] = { 3, 5 };
    double *ts = malloc(NPTS * sizeof(double));
    double *out = malloc(2 * NPTS * sizeof(double));
    long double *ref = malloc(2 * NPTS * sizeof(long double));
    size_t d, i;
    if (!ts || !out || !ref) return 1;
    for (i = 0; i < NPTS; ++i) ts[i] = urand();
    printf("kerf %s bench_eval: %d random parameters in [0,1], best of %d round-robin runs\n",
           kerf_version(), NPTS, REPS);
    for (d = 0; d < 2; ++d) {
        size_t n = degrees[d];
        double p[2 * (KERF_MAX_DEGREE + 1)], a[2 * (KERF_MAX_DEGREE + 1)];
        const char *names[4] = { "kerf batch (eval_many)", "naive de Casteljau loop",
                                 "kerf_bezier_eval per point", "power-basis Horner" };
        method_fn fns[4] = { m_batch, m_naive, m_single, m_horner };
        double times[4], maxe[4], rms[4];
        int m;
        for (i = 0; i < 2 * (n + 1); ++i) p[i] = 200.0 * urand() - 100.0;
        to_power(n, p, a);
        reference(n, p, NPTS, ts, ref);
        printf("\nplanar degree %zu (control points in [-100, 100]^2)\n", n);
        printf("  %-28s %10s %12s %12s %12s\n", "method", "ns/point", "Mpoints/s", "max err",
               "rms err");
        /* Round-robin repetitions, best time per method: the machine's noise
         * hits every method alike, and the minimum is the least disturbed. */
        for (m = 0; m < 4; ++m) times[m] = 1e300;
        for (i = 0; i < REPS; ++i)
            for (m = 0; m < 4; ++m) {
                double t = best_time(fns[m], n, p, a, ts, out);
                if (t < times[m]) times[m] = t;
            }
        for (m = 0; m < 4; ++m) {
            fns[m](n, p, a, NPTS, ts, out);
            error_of(out, ref, NPTS, &maxe[m], &rms[m]);
            printf("  %-28s %10.2f %12.1f %12.3g %12.3g\n", names[m], 1e9 * times[m] / NPTS,
                   NPTS / times[m] / 1e6, maxe[m], rms[m]);
        }
        printf("  batch time / Horner time       = %.2f   (target <= 1.5)\n", times[0] / times[3]);
        printf("  naive de Casteljau / batch     = %.2f   (target >= 3)\n", times[1] / times[0]);
        printf("  batch max err / de Casteljau's = %.2f   (target <= 4)\n", maxe[0] / maxe[1]);
        printf("  Horner max err / de Casteljau's= %.2f\n", maxe[3] / maxe[1]);
    }
    free(ts);
    free(out);
    free(ref);
    return sink == 12345.0 ? 2 : 0;
}
