/*
 * bench_trim.c - the trimming benchmark's star field in process (no Python):
 * n copies of tools/bench/bench_trim.py's 5-lobe star B-spline side by side,
 * offset by d = +0.5 and -0.5 at tol 9e-4 (1e-4 of its size).  Prints, best
 * of `rounds` runs: the raw offsets alone (kerf_curve_offset of every star at
 * the tolerance the trimming gives them) and the whole kerf_region_offset,
 * with the output size.  Figures, not a test.
 *
 *     kerf_bench_trim [COPIES [ROUNDS]]     (default 1000 copies, 5 rounds)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "kerf/kerf.h"
#include "bench_clock.h"

#define STAR_POINTS 15
/* the share of tol the trimming gives the raw offsets (kernel/src/trim/offset.c, KERF_TRIM_RAW) */
#define RAW_SHARE 0.35


static kerf_curve *star(double cx)
{
    static const double radius[3] = { 2.0, 4.0, 4.5 };
    double pts[2 * STAR_POINTS], knots[STAR_POINTS + 1];
    kerf_bspline s;
    kerf_curve *c = NULL;
    int i;
    for (i = 0; i < STAR_POINTS; ++i) {
        double a = 2.0 * 3.14159265358979323846 * (i + 0.5) / STAR_POINTS;
        pts[2 * i] = cx + radius[i % 3] * cos(a);
        pts[2 * i + 1] = radius[i % 3] * sin(a);
    }
    for (i = 0; i <= STAR_POINTS; ++i) knots[i] = i;
    s.degree = 3;
    s.dim = 2;
    s.count = STAR_POINTS;
    s.points = pts;
    s.weights = NULL;
    s.knot_count = STAR_POINTS + 1;
    s.knots = knots;
    s.periodic = 1;
    return kerf_curve_from_bspline(&s, NULL, &c, NULL) == KERF_OK ? c : NULL;
}

int main(int argc, char **argv)
{
    int n = argc > 1 ? atoi(argv[1]) : 1000, rounds = argc > 2 ? atoi(argv[2]) : 5, i, r, k;
    const double tol = 9e-4, ds[2] = { 0.5, -0.5 };
    kerf_curve **cs;
    kerf_region *region = NULL;
    if (n < 1 || rounds < 1) {
        fprintf(stderr, "usage: kerf_bench_trim [COPIES [ROUNDS]]\n");
        return 2;
    }
    cs = (kerf_curve **)calloc((size_t)n, sizeof *cs);
    if (!cs) return 1;
    for (i = 0; i < n; ++i)
        if (!(cs[i] = star(12.0 * i))) return 1;
    if (kerf_region_from_curves((size_t)n, (const kerf_curve *const *)cs, tol, NULL, &region, NULL) != KERF_OK)
        return 1;
    printf("kerf %s: %d stars, tol %g, best of %d\n", kerf_version(), n, tol, rounds);
    for (k = 0; k < 2; ++k) {
        double d = ds[k], traw = HUGE_VAL, ttrim = HUGE_VAL;
        size_t raw_segments = 0, segments = 0, loops = 0;
        kerf_offset_options o = KERF_OFFSET_OPTIONS_INIT;
        kerf_trim_options to = KERF_TRIM_OPTIONS_INIT;
        for (r = 0; r < rounds; ++r) {
            double t0 = bench_now(), t;
            kerf_region *out = NULL;
            raw_segments = 0;
            for (i = 0; i < n; ++i) {
                kerf_curve *oc = NULL;
                if (kerf_curve_offset(cs[i], d, RAW_SHARE * tol, &o, NULL, &oc, NULL) < 0) return 1;
                raw_segments += kerf_curve_segment_count(oc);
                kerf_curve_free(oc);
            }
            t = bench_now() - t0;
            if (t < traw) traw = t;
            t0 = bench_now();
            if (kerf_region_offset(region, d, tol, &to, NULL, &out, NULL) < 0) return 1;
            t = bench_now() - t0;
            if (t < ttrim) ttrim = t;
            loops = kerf_region_loop_count(out);
            segments = 0;
            for (i = 0; i < (int)loops; ++i) segments += kerf_curve_segment_count(kerf_region_loop(out, (size_t)i));
            kerf_region_free(out);
        }
        printf("d %+.1f: raw offsets %.3f s (%zu segments, %.2f us each); trimmed offset %.3f s "
               "(%zu loops, %zu segments)\n",
               d, traw, raw_segments, 1e6 * traw / (double)raw_segments, ttrim, loops, segments);
    }
    kerf_region_free(region);
    for (i = 0; i < n; ++i) kerf_curve_free(cs[i]);
    free(cs);
    return 0;
}
