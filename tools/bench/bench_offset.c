/*
 * bench_offset.c - kerf's side of the peer benchmark (tools/bench/bench_offset.py):
 * the same protocol as the kurbo harness, so both are timed inside their own
 * processes.  Reads one job per line from stdin, `d tol x0 y0 x1 y1 x2 y2 x3 y3`
 * (a planar cubic), offsets it with kerf_curve_offset (method: argv[1], default
 * "auto") and prints, per job, `time segments control_points` -- the time per
 * offset in seconds, best of several rounds of repetitions taking at least
 * ~20 ms each.  The result itself is measured by the Python side.
 *
 *     kerf_bench_offset [METHOD] < jobs
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "kerf/kerf.h"
#include "bench_clock.h"


/* One offset; returns its segment count, 0 on failure (message to stderr). */
static size_t offset_once(const kerf_curve *c, double d, double tol, const kerf_offset_options *o,
                          size_t *ctrl)
{
    kerf_curve *out = NULL;
    kerf_report rep = KERF_REPORT_INIT;
    kerf_status st = kerf_curve_offset(c, d, tol, o, NULL, &out, &rep);
    size_t n, i;
    if (st < 0) {
        fprintf(stderr, "kerf_bench_offset: %s\n", rep.message);
        return 0;
    }
    n = kerf_curve_segment_count(out);
    if (ctrl) {
        *ctrl = 0;
        for (i = 0; i < n; ++i) {
            kerf_bezier s;
            if (kerf_curve_segment(out, i, &s, NULL, NULL, NULL) == KERF_OK) *ctrl += s.degree + (i == 0 ? 1 : 0);
        }
    }
    kerf_curve_free(out);
    return n;
}

int main(int argc, char **argv)
{
    char line[4096];
    kerf_offset_options o = KERF_OFFSET_OPTIONS_INIT;
    if (argc > 1) {
        o.method = kerf_offset_method_from_name(argv[1]);
        if (o.method < 0) {
            fprintf(stderr, "kerf_bench_offset: unknown method '%s'\n", argv[1]);
            return 2;
        }
    }
    while (fgets(line, sizeof line, stdin)) {
        double v[10], best = 1e300;
        char *p = line, *end;
        int k, round;
        size_t n = 0, ctrl = 0, reps = 1;
        kerf_bezier b;
        kerf_curve *c = NULL;
        for (k = 0; k < 10; ++k, p = end) {
            v[k] = strtod(p, &end);
            if (end == p) break;
        }
        if (k < 10) continue;
        b.degree = 3;
        b.dim = 2;
        b.points = v + 2;
        b.weights = NULL;
        if (kerf_curve_from_beziers(1, &b, 0, NULL, &c, NULL) != KERF_OK) return 1;
        n = offset_once(c, v[0], v[1], &o, &ctrl);
        if (n == 0) return 1;
        /* repetitions: enough to take at least ~20 ms, best of three rounds */
        for (;;) {
            double t0 = bench_now(), el;
            size_t r;
            for (r = 0; r < reps; ++r) offset_once(c, v[0], v[1], &o, NULL);
            el = bench_now() - t0;
            if (el > 0.02 || reps > ((size_t)1 << 16)) {
                best = el / (double)reps;
                break;
            }
            reps *= 2;
        }
        for (round = 0; round < 2; ++round) {
            double t0 = bench_now(), el;
            size_t r;
            for (r = 0; r < reps; ++r) offset_once(c, v[0], v[1], &o, NULL);
            el = (bench_now() - t0) / (double)reps;
            if (el < best) best = el;
        }
        printf("%.9g %zu %zu\n", best, n, ctrl);
        fflush(stdout);
        kerf_curve_free(c);
    }
    return 0;
}
