/* run.c - plan the paths, generate the steps and drive a backend, with the
 * safety rules of docs/plotter.md: stop on a signal, the e-stop or a limit
 * switch before the next step edge, then pen up and motors off; motors end
 * disabled on every way out. */
#define _POSIX_C_SOURCE 200809L
#include "plot.h"

#include <math.h>
#include <string.h>

volatile sig_atomic_t kp_stop_requested = 0;

static void on_signal(int sig)
{
    (void)sig;
    kp_stop_requested = 1;
}

void kp_install_signal_handlers(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
}

typedef struct run {
    const kp_config *cfg;
    kp_backend *be;
    const kp_run_opts *opts;
    kp_run_stats *stats;
    kp_planner pl;
    kp_stepper st;
    double pos_mm[KP_AXES];   /* machine position of the last pushed target */
    int pen;                  /* pen state of the planned blocks */
    int preview_open;         /* an SVG polyline is open */
    int preview_pen;
    int64_t sent[KP_AXES];    /* position after the edges sent to the backend, steps */
    unsigned sent_levels;
    int64_t sent_ns;          /* run time of the last edge sent: when a stopped run stopped */
    kp_error *err;
} run;

static const char *stop_reason(int stopped)
{
    switch (stopped) {
    case -1: return "stopped by a signal (Ctrl-C or SIGTERM)";
    case KP_IN_ESTOP: return "stopped by the e-stop input";
    case KP_IN_XLIMIT: return "stopped by the X limit switch";
    case KP_IN_YLIMIT: return "stopped by the Y limit switch";
    default: return "stopped";
    }
}

/* The block from the stepper's position by steps[] into the SVG preview. */
static void preview_block(run *r, int pen, const int64_t steps[KP_AXES])
{
    FILE *f = r->opts ? r->opts->preview : NULL;
    double x, y;
    if (!f)
        return;
    x = (double)(r->st.pos[0] + steps[0]) / r->cfg->steps_per_mm[0];
    y = r->cfg->work_height - (double)(r->st.pos[1] + steps[1]) / r->cfg->steps_per_mm[1];
    if (!r->preview_open || pen != r->preview_pen) {
        double px = (double)r->st.pos[0] / r->cfg->steps_per_mm[0];
        double py = r->cfg->work_height - (double)r->st.pos[1] / r->cfg->steps_per_mm[1];
        if (r->preview_open)
            fprintf(f, "\"/>\n");
        fprintf(f, "<polyline class=\"%s\" points=\"%.4f,%.4f", pen ? "down" : "up", px, py);
        r->preview_open = 1;
        r->preview_pen = pen;
    }
    fprintf(f, " %.4f,%.4f", x, y);
}

/* Execute one planned block: edges to the backend, checking the stop sources
 * before every edge. */
static int execute(run *r, const kp_block *b)
{
    kp_edge e;
    kp_run_stats *s = r->stats;
    int a;
    s->blocks++;
    if (b->pen_down)
        s->down_mm += b->mm;
    else
        s->up_mm += b->mm;
    if (r->opts && r->opts->plan_out)
        fprintf(r->opts->plan_out,
                "block %zu pen %d from %lld %lld steps %lld %lld mm %.17g nominal %.17g accel %.17g "
                "entry %.17g exit %.17g junction %.17g joined %d t %.17g\n",
                b->index, b->pen_down, (long long)r->st.pos[0], (long long)r->st.pos[1],
                (long long)b->steps[0], (long long)b->steps[1], b->mm, b->nominal, b->accel,
                b->entry, b->exit, isinf(b->junction_limit) ? -1.0 : b->junction_limit,
                b->joined, r->st.clock);
    preview_block(r, b->pen_down, b->steps);
    kp_stepper_load(&r->st, b);
    while (kp_stepper_next(&r->st, &e)) {
        if (r->be) {
            int in;
            if (kp_stop_requested) {
                s->stopped = -1;
                return 1;
            }
            in = r->be->inputs(r->be);
            if (in) {
                s->stopped = in & KP_IN_ESTOP ? KP_IN_ESTOP : in & KP_IN_XLIMIT ? KP_IN_XLIMIT
                                                                                 : KP_IN_YLIMIT;
                return 1;
            }
            switch (r->be->edges(r->be, &e, r->err)) {
            case 0:
                /* the machine position follows the edges actually sent */
                kp_edge_move(r->cfg, r->sent_levels, e.levels, r->sent);
                r->sent_levels = e.levels;
                r->sent_ns = e.t_ns;
                break;
            case 1:
                break; /* not sent: the check above stops the run */
            default:
                return -1;
            }
        }
    }
    for (a = 0; a < KP_AXES; a++) {
        int64_t n = b->steps[a] < 0 ? -b->steps[a] : b->steps[a];
        s->steps[a] += n;
    }
    s->time_s = r->st.clock;
    if (r->opts && r->opts->progress)
        r->opts->progress(r->opts->progress_ctx, r->st.clock, r->opts->total_s);
    return 0;
}

static int drain(run *r)
{
    kp_block b;
    kp_planner_stop(&r->pl);
    while (kp_planner_pop(&r->pl, &b)) {
        int rc = execute(r, &b);
        if (rc)
            return rc;
    }
    return 0;
}

static int move_to(run *r, double x, double y, int pen)
{
    double t[KP_AXES];
    int a;
    t[0] = x;
    t[1] = y;
    for (a = 0; a < KP_AXES; a++) {
        if (t[a] < r->stats->min[a])
            r->stats->min[a] = t[a];
        if (t[a] > r->stats->max[a])
            r->stats->max[a] = t[a];
    }
    while (kp_planner_push(&r->pl, t, pen) == 1) {
        kp_block b;
        int rc;
        kp_planner_pop(&r->pl, &b);
        rc = execute(r, &b);
        if (rc)
            return rc;
    }
    r->pos_mm[0] = x;
    r->pos_mm[1] = y;
    return 0;
}

static int set_pen(run *r, int down)
{
    int rc = drain(r);
    if (rc)
        return rc;
    if (down == r->pen)
        return 0;
    r->pen = down;
    if (!down)
        r->stats->pen_lifts++;
    if (r->be) {
        if (r->be->pen(r->be, down, r->err))
            return -1;
    }
    if (r->cfg->pen_type != KP_PEN_NONE && r->cfg->pen_settle_ms > 0) {
        kp_stepper_wait(&r->st, r->cfg->pen_settle_ms * 1e-3);
        if (r->be && r->be->wait(r->be, (int64_t)llround(r->st.clock * 1e9), r->err))
            return -1;
    }
    r->stats->time_s = r->st.clock;
    return 0;
}

/* The whole drawing must lie in the work area before anything moves. */
static int check_area(const kp_config *cfg, const kp_paths *paths, kp_error *err)
{
    size_t i, j;
    for (i = 0; i < paths->count; i++)
        for (j = 0; j < paths->items[i].count; j++) {
            double x = paths->items[i].xy[2 * j] - cfg->origin_x;
            double y = paths->items[i].xy[2 * j + 1] - cfg->origin_y;
            double slack = 1e-9;
            if (x < -slack || y < -slack || x > cfg->work_width + slack ||
                y > cfg->work_height + slack) {
                kp_fail(err, "path %zu point %zu at (%.3f, %.3f) mm is outside the work area "
                        "0..%g x 0..%g mm (machine.width/height, machine.origin_x/y)", i, j,
                        paths->items[i].xy[2 * j], paths->items[i].xy[2 * j + 1],
                        cfg->work_width, cfg->work_height);
                return -1;
            }
        }
    return 0;
}

static int finish(run *r, int rc)
{
    /* every way out: pen up, motors off (a second error does not hide the first) */
    if (r->be) {
        kp_error ignore;
        if (r->pen)
            r->be->pen(r->be, 0, rc ? &ignore : r->err);
        if (r->be->enable(r->be, 0, rc ? &ignore : r->err) && !rc)
            rc = -1;
    }
    if (r->opts && r->opts->preview && r->preview_open)
        fprintf(r->opts->preview, "\"/>\n");
    kp_planner_free(&r->pl);
    r->stats->stop_mm[0] = (double)r->sent[0] / r->cfg->steps_per_mm[0];
    r->stats->stop_mm[1] = (double)r->sent[1] / r->cfg->steps_per_mm[1];
    if (rc > 0) {
        char when[96], where[200];
        double t = (double)r->sent_ns * 1e-9; /* (not the clock: it is at the current block's start) */
        if (r->opts && r->opts->total_s > 0)
            snprintf(when, sizeof when, "after %.2f s of %.2f s", t, r->opts->total_s);
        else
            snprintf(when, sizeof when, "after %.2f s", t);
        snprintf(where, sizeof where,
                 "stopped at (%.4f, %.4f) mm from the origin with %zu paths done; "
                 "`jog %.4f %.4f` returns to the origin, then `--from-path %zu` goes on",
                 r->stats->stop_mm[0], r->stats->stop_mm[1], r->stats->paths_done,
                 -r->stats->stop_mm[0], -r->stats->stop_mm[1], r->stats->paths_done + 1);
        kp_fail(r->err, "%s %s; pen lifted, motors disabled; %s", stop_reason(r->stats->stopped),
                when, where);
        return 1;
    }
    return rc;
}

/* Motors on, unless the e-stop is pressed: then nothing is enabled and
 * nothing moves (1, with the message). */
static int enable_motors(kp_backend *be, kp_error *err)
{
    if (be->inputs(be) & KP_IN_ESTOP) {
        kp_fail(err, "the e-stop is pressed: the motors were not enabled and nothing moved "
                "(release it, then start again)");
        return 1;
    }
    return be->enable(be, 1, err);
}

static int run_begin(run *r, const kp_config *cfg, kp_backend *be, const kp_run_opts *opts,
                     kp_run_stats *stats, kp_error *err)
{
    memset(r, 0, sizeof *r);
    memset(stats, 0, sizeof *stats);
    r->cfg = cfg;
    r->be = (opts && opts->dry_run) ? NULL : be;
    r->opts = opts;
    r->stats = stats;
    r->err = err;
    kp_stepper_init(&r->st, cfg);
    if (kp_planner_init(&r->pl, cfg, err))
        return -1;
    if (opts && opts->preview)
        fprintf(opts->preview,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%gmm\" height=\"%gmm\" "
                "viewBox=\"0 0 %g %g\">\n<style>polyline{fill:none;stroke-linejoin:round}"
                ".down{stroke:#1f4fd1;stroke-width:0.3}.up{stroke:#e0301e;stroke-width:0.15;"
                "stroke-dasharray:1 1}</style>\n<rect width=\"%g\" height=\"%g\" fill=\"none\" "
                "stroke=\"#999\" stroke-width=\"0.2\"/>\n",
                cfg->work_width, cfg->work_height, cfg->work_width, cfg->work_height,
                cfg->work_width, cfg->work_height);
    if (r->be) {
        int rc = r->be->pen(r->be, 0, err) ? -1 : enable_motors(r->be, err);
        if (rc > 0) {
            kp_planner_free(&r->pl);
            return rc;
        }
        if (rc)
            return finish(r, -1);
    }
    return 0;
}

int kp_run(const kp_config *cfg, const kp_paths *paths, kp_backend *be, const kp_run_opts *opts,
           kp_run_stats *stats, kp_error *err)
{
    run r;
    size_t i, j;
    int rc;
    if (check_area(cfg, paths, err))
        return -1;
    rc = run_begin(&r, cfg, be, opts, stats, err);
    if (rc)
        return rc;
    for (i = 0; i < paths->count && !rc; i++) {
        const kp_path *p = &paths->items[i];
        if (opts && i < opts->from_path) {
            stats->paths_done++; /* skipped: drawn by an earlier run */
            continue;
        }
        rc = move_to(&r, p->xy[0] - cfg->origin_x, p->xy[1] - cfg->origin_y, 0);
        if (!rc)
            rc = set_pen(&r, 1);
        for (j = 1; j < p->count && !rc; j++)
            rc = move_to(&r, p->xy[2 * j] - cfg->origin_x, p->xy[2 * j + 1] - cfg->origin_y, 1);
        if (!rc)
            rc = set_pen(&r, 0);
        if (!rc)
            stats->paths_done++;
    }
    if (!rc)
        rc = move_to(&r, 0, 0, 0);
    if (!rc)
        rc = drain(&r);
    rc = finish(&r, rc);
    if (opts && opts->preview)
        fprintf(opts->preview, "</svg>\n");
    return rc;
}

int kp_jog(const kp_config *cfg, kp_backend *be, double dx, double dy, kp_error *err)
{
    run r;
    kp_run_stats stats;
    kp_run_opts opts;
    int rc;
    memset(&opts, 0, sizeof opts);
    rc = run_begin(&r, cfg, be, &opts, &stats, err);
    if (rc)
        return rc;
    rc = move_to(&r, dx, dy, 0);
    if (!rc)
        rc = drain(&r);
    return finish(&r, rc);
}

/* How long homing takes from a carriage at start (mm, the machine frame;
 * NULL: at the origin, where the last plot left it, homing.pulloff from the
 * switches): per axis, the way to the switch and the pull-off at
 * homing.speed, each move after its direction set-up time. */
double kp_home_time(const kp_config *cfg, const double *start)
{
    double t = 0;
    int a;
    for (a = 0; a < KP_AXES; a++) {
        double to_switch = start ? fmax(start[a], 0.0) + 1.0 / cfg->steps_per_mm[a] : cfg->homing_pulloff;
        t += (to_switch + cfg->homing_pulloff) / cfg->homing_speed + 2 * cfg->dir_setup_us * 1e-6;
    }
    return t;
}

/* Homing: each axis in turn moves toward its switch one step at a time at
 * homing.speed until the switch closes, then backs off homing.pulloff. */
int kp_home(const kp_config *cfg, kp_backend *be, int leave_enabled, kp_error *err)
{
    int a, rc = 0;
    unsigned stepbit[KP_AXES] = {KP_L_XSTEP, KP_L_YSTEP};
    unsigned dirbit[KP_AXES] = {KP_L_XDIR, KP_L_YDIR};
    int inbit[KP_AXES] = {KP_IN_XLIMIT, KP_IN_YLIMIT};
    kp_edge e;
    double t = 0, t_fall = -1;
    unsigned levels = 0;
    rc = be->pen(be, 0, err) ? -1 : enable_motors(be, err);
    if (rc) {
        kp_error ignore;
        be->enable(be, 0, &ignore);
        return rc;
    }
    for (a = 0; a < KP_AXES && !rc; a++) {
        double period = 1.0 / (cfg->homing_speed * cfg->steps_per_mm[a]);
        double travel = (a ? cfg->work_height : cfg->work_width) * 1.5;
        int64_t k, limit = (int64_t)ceil(travel * cfg->steps_per_mm[a]);
        int64_t back = (int64_t)llround(cfg->homing_pulloff * cfg->steps_per_mm[a]);
        int found = 0, phase;
        for (phase = 0; phase < 2 && !rc; phase++) {
            /* phase 0: toward the switch (negative), phase 1: pull off */
            int negative = phase == 0;
            if ((!negative) != (cfg->invert_dir[a] != 0))
                levels |= dirbit[a];
            else
                levels &= ~dirbit[a];
            if (t_fall > t)
                t = t_fall; /* never change direction during a pulse */
            e.t_ns = (int64_t)llround(t * 1e9);
            e.levels = levels;
            if (be->edges(be, &e, err) < 0) {
                rc = -1;
                break;
            }
            t += cfg->dir_setup_us * 1e-6;
            for (k = 0; k < (phase ? back : limit); k++) {
                int in;
                if (kp_stop_requested) {
                    kp_fail(err, "homing stopped by a signal");
                    rc = 1;
                    break;
                }
                in = be->inputs(be);
                if (in & KP_IN_ESTOP) {
                    kp_fail(err, "homing stopped by the e-stop input");
                    rc = 1;
                    break;
                }
                if (phase == 0 && (in & inbit[a])) {
                    found = 1;
                    break;
                }
                t += period;
                e.t_ns = (int64_t)llround(t * 1e9);
                e.levels = levels | stepbit[a];
                if (be->edges(be, &e, err) < 0) {
                    rc = -1;
                    break;
                }
                t_fall = t + cfg->pulse_us * 1e-6;
                e.t_ns = (int64_t)llround(t_fall * 1e9);
                e.levels = levels;
                if (be->edges(be, &e, err) < 0) {
                    rc = -1;
                    break;
                }
            }
            if (!rc && phase == 0 && !found) {
                kp_fail(err, "homing: the %s limit switch did not close within %.0f mm",
                        a ? "Y" : "X", travel);
                rc = -1;
            }
        }
        if (!rc && (be->inputs(be) & inbit[a])) {
            kp_fail(err, "homing: the %s limit switch is still closed after pulling off %g mm",
                    a ? "Y" : "X", cfg->homing_pulloff);
            rc = -1;
        }
    }
    if (rc || !leave_enabled) {
        kp_error ignore;
        if (be->enable(be, 0, rc ? &ignore : err) && !rc)
            rc = -1;
    }
    return rc;
}
