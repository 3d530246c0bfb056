/* main.c - kerf-plot's command line (docs/plotter.md). */
#define _GNU_SOURCE
#include "plot.h"

#include <errno.h>
#include <math.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

static const char usage[] =
    "usage: kerf-plot [options] plot FILE.json|FILE.gcode ...\n"
    "       kerf-plot [options] jog DX DY        (relative, mm, pen up)\n"
    "       kerf-plot [options] pen up|down\n"
    "       kerf-plot [options] home\n"
    "       kerf-plot [options] pins [LINE]      (list the lines; with LINE, toggle it 5 times)\n"
    "       kerf-plot [options] config           (print the effective configuration)\n"
    "options:\n"
    "  -c, --config FILE   machine configuration (docs/plotter.md)\n"
    "  --set KEY=VALUE     override one configuration key, e.g. --set x.max_rate=100\n"
    "  --backend NAME      gpiod (default when built) or sim\n"
    "  --dry-run           plan only: work-area check, time estimate, pen lifts, distances\n"
    "  --trace FILE        simulation: record every edge with its time\n"
    "  --preview FILE.svg  SVG of the planned moves (pen-up moves dashed red)\n"
    "  --plan FILE         one line per planned block (speeds, junction limits)\n"
    "  --tolerance MM      chord tolerance for curves and arcs (default motion.arc_tolerance)\n"
    "  --no-order          keep the file's path order\n"
    "  --from-path N       start with the N-th path of the (ordered) drawing, after a stop\n"
    "  --place MM          put the drawing's lower-left corner MM from the machine origin\n"
    "                      (sets machine.origin_x/y from the drawing's extent)\n"
    "  --realtime          SCHED_FIFO and mlockall for the step loop (needs root or CAP_SYS_NICE)\n"
    "  -q, --quiet         no progress line\n";

typedef struct progress {
    int enabled;
    struct timespec last;
} progress;

static void show_progress(void *ctx, double t, double total)
{
    progress *p = ctx;
    struct timespec now;
    double dt;
    if (!p->enabled)
        return;
    clock_gettime(CLOCK_MONOTONIC, &now);
    dt = (double)(now.tv_sec - p->last.tv_sec) + 1e-9 * (double)(now.tv_nsec - p->last.tv_nsec);
    if (dt < 0.25 && t < total)
        return;
    p->last = now;
    if (total > 0)
        fprintf(stderr, "\rkerf-plot: %5.1f%%  %7.1f s of %7.1f s  ETA %7.1f s", 100 * t / total,
                t, total, total > t ? total - t : 0.0);
    else
        fprintf(stderr, "\rkerf-plot: %7.1f s", t);
}

static int realtime(kp_error *err)
{
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = 50;
    if (sched_setscheduler(0, SCHED_FIFO, &sp)) {
        kp_fail(err, "--realtime: SCHED_FIFO refused: %s (run as root or grant CAP_SYS_NICE)",
                strerror(errno));
        return -1;
    }
    if (mlockall(MCL_CURRENT | MCL_FUTURE)) {
        kp_fail(err, "--realtime: mlockall failed: %s", strerror(errno));
        return -1;
    }
    return 0;
}

/* An output file opened under a temporary name beside path (tmp: the name). */
static FILE *open_tmp(const char *path, char *tmp, size_t cap)
{
    int n = snprintf(tmp, cap, "%s.tmp%ld", path, (long)getpid());
    if (n < 0 || (size_t)n >= cap) {
        errno = ENAMETOOLONG;
        return NULL;
    }
    return fopen(tmp, "w");
}

/* Close a temporary output and rename it onto path when the run succeeded
 * (rc 0), or remove it; returns rc, or -1 when the file could not be
 * finished (err says why). */
static int close_tmp(FILE *f, const char *tmp, const char *path, int rc, kp_error *err)
{
    int bad = ferror(f) | fclose(f);
    if (rc) {
        remove(tmp);
        return rc;
    }
    if (bad || rename(tmp, path)) {
        kp_fail(err, "%s: cannot write: %s", path, strerror(errno));
        remove(tmp);
        return -1;
    }
    return 0;
}

static void print_stats(FILE *f, const kp_run_stats *s, const kp_order_stats *o, int ordered)
{
    fprintf(f, "time estimate %.3f s\npen lifts %zu\npen-down distance %.3f mm\n"
            "pen-up distance %.3f mm\n", s->time_s, s->pen_lifts, s->down_mm, s->up_mm);
    if (ordered)
        fprintf(f, "ordering: %zu joined, %zu reversed, %zu rotated, pen-up travel %.3f -> %.3f mm "
                "(saved %.3f mm)\n", o->joined, o->reversed, o->rotated, o->travel_before, o->travel_after,
                o->travel_before - o->travel_after);
    fprintf(f, "extent x %.3f..%.3f y %.3f..%.3f mm\nsteps x %lld y %lld\nblocks %zu\n",
            s->min[0], s->max[0], s->min[1], s->max[1], (long long)s->steps[0],
            (long long)s->steps[1], s->blocks);
}

int main(int argc, char **argv)
{
    kp_config cfg;
    kp_error err;
    const char *config = NULL, *backend = NULL, *trace = NULL, *preview = NULL, *plan = NULL;
    const char *sets[64];
    int nsets = 0, dry = 0, order = 1, rt = 0, quiet = 0, i, rc = 0;
    double tol = -1;
    long from_path = 1;
    double place = -1;
    kp_backend *be = NULL;
    kp_paths paths = {0};
    kp_order_stats ostats;
    progress prog;
    memset(&err, 0, sizeof err);
    memset(&ostats, 0, sizeof ostats);
    memset(&prog, 0, sizeof prog);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if ((!strcmp(a, "-c") || !strcmp(a, "--config")) && i + 1 < argc)
            config = argv[++i];
        else if (!strcmp(a, "--set") && i + 1 < argc) {
            if (nsets == 64) {
                fprintf(stderr, "kerf-plot: at most 64 --set options\n");
                return 2;
            }
            sets[nsets++] = argv[++i];
        } else if (!strcmp(a, "--backend") && i + 1 < argc)
            backend = argv[++i];
        else if (!strcmp(a, "--trace") && i + 1 < argc)
            trace = argv[++i];
        else if (!strcmp(a, "--preview") && i + 1 < argc)
            preview = argv[++i];
        else if (!strcmp(a, "--plan") && i + 1 < argc)
            plan = argv[++i];
        else if (!strcmp(a, "--tolerance") && i + 1 < argc) {
            char *end;
            tol = strtod(argv[++i], &end);
            if (*end || !(tol >= KP_MIN_CHORD_TOL) || !isfinite(tol)) {
                fprintf(stderr, "kerf-plot: --tolerance: '%s' is not a number >= %g mm\n", argv[i],
                        KP_MIN_CHORD_TOL);
                return 2;
            }
        } else if (!strcmp(a, "--from-path") && i + 1 < argc) {
            char *end;
            from_path = strtol(argv[++i], &end, 10);
            if (*end || from_path < 1) {
                fprintf(stderr, "kerf-plot: --from-path: '%s' is not a path number (1, 2, ...)\n",
                        argv[i]);
                return 2;
            }
        } else if (!strcmp(a, "--place") && i + 1 < argc) {
            char *end;
            place = strtod(argv[++i], &end);
            if (*end || !(place >= 0) || !isfinite(place)) {
                fprintf(stderr, "kerf-plot: --place: '%s' is not a distance >= 0 in mm\n", argv[i]);
                return 2;
            }
        } else if (!strcmp(a, "--dry-run"))
            dry = 1;
        else if (!strcmp(a, "--no-order"))
            order = 0;
        else if (!strcmp(a, "--realtime"))
            rt = 1;
        else if (!strcmp(a, "-q") || !strcmp(a, "--quiet"))
            quiet = 1;
        else if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            fputs(usage, stdout);
            return 0;
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "kerf-plot: unknown option %s\n%s", a, usage);
            return 2;
        } else
            break;
    }
    if (i >= argc) {
        fputs(usage, stderr);
        return 2;
    }
    kp_config_defaults(&cfg);
    if (config && kp_config_load(&cfg, config, &err)) {
        fprintf(stderr, "kerf-plot: %s\n", err.msg);
        return 2;
    }
    for (int k = 0; k < nsets; k++) {
        char key[128];
        const char *eq = strchr(sets[k], '=');
        if (!eq || eq == sets[k] || (size_t)(eq - sets[k]) >= sizeof key) {
            fprintf(stderr, "kerf-plot: --set %s: expected KEY=VALUE\n", sets[k]);
            return 2;
        }
        memcpy(key, sets[k], (size_t)(eq - sets[k]));
        key[eq - sets[k]] = 0;
        if (kp_config_set(&cfg, key, eq + 1, &err)) {
            fprintf(stderr, "kerf-plot: --set: %s\n", err.msg);
            return 2;
        }
    }
    if (kp_config_validate(&cfg, &err)) {
        fprintf(stderr, "kerf-plot: %s%s%s\n", config ? config : "", config ? ": " : "", err.msg);
        return 2;
    }
    if (tol <= 0)
        tol = cfg.arc_tolerance;
    if (!backend)
        backend = kp_gpiod_available() ? "gpiod" : "sim";
    if (strcmp(backend, "sim") && strcmp(backend, "gpiod")) {
        fprintf(stderr, "kerf-plot: --backend: '%s' is not gpiod or sim\n", backend);
        return 2;
    }
    if (trace && strcmp(backend, "sim")) {
        fprintf(stderr, "kerf-plot: --trace needs --backend sim\n");
        return 2;
    }

    if (!strcmp(argv[i], "config")) {
        kp_config_print(&cfg, stdout);
        return 0;
    }
    if (!strcmp(argv[i], "pins")) {
        if (kp_gpiod_pins(&cfg, i + 1 < argc ? argv[i + 1] : NULL, stdout, &err)) {
            fprintf(stderr, "kerf-plot: pins: %s\n", err.msg);
            return 1;
        }
        return 0;
    }
    if (!strcmp(argv[i], "plot")) {
        int k;
        if (i + 1 >= argc) {
            fprintf(stderr, "kerf-plot: plot: no input file\n");
            return 2;
        }
        for (k = i + 1; k < argc; k++)
            if (kp_read_file(argv[k], tol, &paths, &err)) {
                fprintf(stderr, "kerf-plot: %s\n", err.msg);
                kp_paths_free(&paths);
                return 2;
            }
        if (place >= 0) {
            double lo[2] = {INFINITY, INFINITY};
            size_t pi, pj;
            for (pi = 0; pi < paths.count; pi++)
                for (pj = 0; pj < paths.items[pi].count; pj++) {
                    if (paths.items[pi].xy[2 * pj] < lo[0])
                        lo[0] = paths.items[pi].xy[2 * pj];
                    if (paths.items[pi].xy[2 * pj + 1] < lo[1])
                        lo[1] = paths.items[pi].xy[2 * pj + 1];
                }
            cfg.origin_x = lo[0] - place;
            cfg.origin_y = lo[1] - place;
        }
        if (order) {
            double start[2];
            start[0] = cfg.origin_x;
            start[1] = cfg.origin_y;
            if (kp_order(&paths, start, 1e-6, &ostats, &err)) {
                fprintf(stderr, "kerf-plot: %s\n", err.msg);
                kp_paths_free(&paths);
                return 1;
            }
        }
    } else if (strcmp(argv[i], "jog") && strcmp(argv[i], "pen") && strcmp(argv[i], "home")) {
        fprintf(stderr, "kerf-plot: unknown command '%s'\n%s", argv[i], usage);
        return 2;
    }
    if (rt && realtime(&err)) {
        fprintf(stderr, "kerf-plot: %s\n", err.msg);
        kp_paths_free(&paths);
        return 1;
    }
    kp_install_signal_handlers();

    if (!strcmp(argv[i], "plot")) {
        kp_run_stats stats, est;
        kp_run_opts opts;
        FILE *pv = NULL, *pf = NULL;
        char pv_tmp[4096], pf_tmp[4096];
        double homing_s = 0;
        memset(&opts, 0, sizeof opts);
        if ((size_t)from_path > paths.count) {
            fprintf(stderr, "kerf-plot: --from-path %ld: the drawing has %zu paths\n", from_path,
                    paths.count);
            kp_paths_free(&paths);
            return 2;
        }
        opts.from_path = (size_t)from_path - 1;
        /* a dry run first: the work-area check before any file is written, and
         * the time estimate for the ETA */
        opts.dry_run = 1;
        if (kp_run(&cfg, &paths, NULL, &opts, &est, &err)) {
            fprintf(stderr, "kerf-plot: %s\n", err.msg);
            kp_paths_free(&paths);
            return 2;
        }
        /* (written to temporary names and renamed once the run is done: an
         * existing preview was truncated to nothing when a later step failed) */
        if (preview && !(pv = open_tmp(preview, pv_tmp, sizeof pv_tmp))) {
            fprintf(stderr, "kerf-plot: %s: cannot write: %s\n", preview, strerror(errno));
            kp_paths_free(&paths);
            return 2;
        }
        if (plan && !(pf = open_tmp(plan, pf_tmp, sizeof pf_tmp))) {
            fprintf(stderr, "kerf-plot: %s: cannot write: %s\n", plan, strerror(errno));
            if (pv) {
                fclose(pv);
                remove(pv_tmp);
            }
            kp_paths_free(&paths);
            return 2;
        }
        opts.preview = pv;
        opts.plan_out = pf;
        opts.total_s = est.time_s; /* (the run's own clock: homing comes before it) */
        if (cfg.homing) /* the estimate includes homing, from where the carriage is */
            homing_s = kp_home_time(&cfg, strcmp(backend, "sim") ? NULL : cfg.sim_start);
        est.time_s += homing_s;
        opts.dry_run = dry;
        prog.enabled = !quiet && !dry && isatty(2);
        clock_gettime(CLOCK_MONOTONIC, &prog.last);
        opts.progress = show_progress;
        opts.progress_ctx = &prog;
        if (!dry) {
            be = strcmp(backend, "sim") ? kp_gpiod_open(&cfg, &err) : kp_sim_open(&cfg, trace, &err);
            if (!be)
                rc = -1;
            else if (cfg.homing)
                rc = kp_home(&cfg, be, 1, &err); /* the plot follows with the motors on */
        }
        if (!rc && dry && !pv && !pf)
            stats = est; /* the estimate was this dry run */
        else if (!rc) {
            rc = kp_run(&cfg, &paths, be, &opts, &stats, &err);
            stats.time_s += homing_s;
        }
        if (prog.enabled)
            fputc('\n', stderr);
        if (pv)
            rc = close_tmp(pv, pv_tmp, preview, rc, &err);
        if (pf)
            rc = close_tmp(pf, pf_tmp, plan, rc, &err);
        if (!rc) {
            if (dry)
                printf("dry run: %zu paths, work area %g x %g mm: ok\n", paths.count,
                       cfg.work_width, cfg.work_height);
            else
                printf("plotted %zu paths with the %s backend\n", paths.count, be->name);
            print_stats(stdout, &stats, &ostats, order);
            if (cfg.homing)
                printf("homing %.3f s of the time, from %s\n", homing_s,
                       strcmp(backend, "sim") ? "the origin (where the last plot ended)" : "sim.start_x/y");
        }
    } else {
        be = strcmp(backend, "sim") ? kp_gpiod_open(&cfg, &err) : kp_sim_open(&cfg, trace, &err);
        if (!be)
            rc = -1;
        else if (!strcmp(argv[i], "home"))
            rc = kp_home(&cfg, be, 0, &err);
        else if (!strcmp(argv[i], "jog")) {
            char *e1 = NULL, *e2 = NULL;
            double dx = i + 2 < argc ? strtod(argv[i + 1], &e1) : NAN;
            double dy = i + 2 < argc ? strtod(argv[i + 2], &e2) : NAN;
            if (!isfinite(dx) || !isfinite(dy) || (e1 && *e1) || (e2 && *e2)) {
                kp_fail(&err, "jog: expected DX DY in mm");
                rc = -1;
            } else {
                rc = kp_jog(&cfg, be, dx, dy, &err);
            }
        } else {
            int down = i + 1 < argc && !strcmp(argv[i + 1], "down");
            if (i + 1 >= argc || (!down && strcmp(argv[i + 1], "up"))) {
                kp_fail(&err, "pen: expected up or down");
                rc = -1;
            } else {
                rc = be->pen(be, down, &err);
            }
        }
    }
    if (be)
        be->close(be);
    kp_paths_free(&paths);
    if (rc) {
        fprintf(stderr, "kerf-plot: %s\n", err.msg);
        return rc > 0 ? 3 : 1;
    }
    return 0;
}
