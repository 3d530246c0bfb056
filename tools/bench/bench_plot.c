/*
 * bench_plot.c - kerf-plot's planning plus step generation in simulation,
 * in steps per second, against what a plotter needs in real time.
 *
 * The drawing: rings of 20-point stars and 256-gon circles (short blocks,
 * sharp and shallow corners), plotted at 80 steps/mm with the pen down at
 * 100 mm/s, through the simulation backend (no trace, then a trace written
 * to a temporary file).  A plotter at 80 steps/mm and 100 mm/s needs 8 000
 * steps/s per axis; the figure of merit is the simulated machine time over
 * the wall time (how many times faster than real time).
 */
#define _POSIX_C_SOURCE 200809L
#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "bench_clock.h"

#define PI 3.14159265358979323846


static void drawing(kp_paths *p, int rings)
{
    kp_error err;
    double xy[2 * 257];
    int r, k, i;
    memset(p, 0, sizeof *p);
    for (r = 0; r < rings; r++)
        for (k = 0; k < 16; k++) {
            double cx = 20 + 40 * (k % 4), cy = 20 + 40 * (k / 4), rad = 5 + 0.7 * r;
            int star = (k + r) % 2 == 0, n = star ? 40 : 256;
            for (i = 0; i <= n; i++) {
                double a = 2 * PI * i / n, rr = star && (i % 2) ? 0.45 * rad : rad;
                xy[2 * i] = cx + rr * cos(a);
                xy[2 * i + 1] = cy + rr * sin(a);
            }
            if (kp_paths_add(p, xy, (size_t)n + 1, &err)) {
                fprintf(stderr, "%s\n", err.msg);
                exit(1);
            }
        }
}

static void run(const char *label, const kp_config *cfg, const kp_paths *paths, const char *trace)
{
    kp_error err;
    kp_run_stats st;
    kp_run_opts opts;
    kp_backend *be;
    double t0, wall, steps;
    memset(&opts, 0, sizeof opts);
    be = kp_sim_open(cfg, trace, &err);
    if (!be) {
        fprintf(stderr, "%s\n", err.msg);
        exit(1);
    }
    t0 = bench_now();
    if (kp_run(cfg, paths, be, &opts, &st, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        exit(1);
    }
    wall = bench_now() - t0;
    be->close(be);
    steps = (double)(st.steps[0] + st.steps[1]);
    printf("%-28s %9zu blocks %11.0f steps  machine %8.1f s  wall %7.3f s  %11.0f steps/s  "
           "%7.0fx real time  (%.0fx the 16 000 steps/s two axes need)\n",
           label, st.blocks, steps, st.time_s, wall, steps / wall, st.time_s / wall,
           steps / wall / 16000.0);
}

int main(int argc, char **argv)
{
    kp_config cfg;
    kp_paths paths;
    kp_error err;
    int rings = argc > 1 ? atoi(argv[1]) : 12;
    char path[512];
    const char *tmp = getenv("TMPDIR");
    kp_config_defaults(&cfg);
    if (kp_config_set(&cfg, "motion.draw_speed", "100", &err) ||
        kp_config_set(&cfg, "motion.travel_speed", "150", &err) ||
        kp_config_set(&cfg, "machine.width", "200", &err) ||
        kp_config_set(&cfg, "machine.height", "200", &err) || kp_config_validate(&cfg, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    snprintf(path, sizeof path, "%s/kerf-bench-plot-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    drawing(&paths, rings);
    printf("kerf-plot planning + step generation, simulation backend; %zu paths, 80 steps/mm, "
           "100 mm/s pen down\n", paths.count);
    run("no trace", &cfg, &paths, NULL);
    {
        int fd = mkstemp(path);
        if (fd < 0) {
            perror("mkstemp");
            return 1;
        }
        close(fd);
        run("trace written to a file", &cfg, &paths, path);
        remove(path);
    }
    cfg.lookahead = 4;
    run("no trace, look-ahead 4", &cfg, &paths, NULL);
    kp_paths_free(&paths);
    return 0;
}
