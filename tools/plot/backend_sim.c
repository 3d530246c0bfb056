/* backend_sim.c - the simulation backend: no hardware, every edge of every
 * line recorded with its time to a trace file; limit switches close when the
 * simulated carriage passes below 0 (sim.start_x/y set where it starts), and
 * sim.estop_at presses a simulated e-stop. */
#define _POSIX_C_SOURCE 200809L
#include "plot.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct sim {
    const kp_config *cfg;
    FILE *trace;
    unsigned levels;
    int enable, pen;
    int64_t pos[KP_AXES];
    int64_t base_ns, last_ns, run_ns;
} sim;

static void rec(sim *s, int64_t t, const char *line, int value)
{
    if (s->trace)
        fprintf(s->trace, "%lld %s %d\n", (long long)t, line, value);
}

static int sim_edges(kp_backend *be, const kp_edge *e, kp_error *err)
{
    sim *s = be->impl;
    static const char *names[4] = {"xstep", "xdir", "ystep", "ydir"};
    int64_t t = s->base_ns + e->t_ns;
    unsigned changed = e->levels ^ s->levels, i;
    if (s->cfg->sim_estop_at >= 0 && (double)e->t_ns * 1e-9 >= s->cfg->sim_estop_at) {
        /* like the GPIO backend waiting for this edge: the press comes first */
        s->run_ns = (int64_t)llround(s->cfg->sim_estop_at * 1e9);
        return 1;
    }
    if (t < s->last_ns) {
        kp_fail(err, "simulation: edge at %lld ns before the previous one at %lld ns",
                (long long)t, (long long)s->last_ns);
        return -1;
    }
    for (i = 0; i < 4; i++)
        if (changed & (1u << i))
            rec(s, t, names[i], (e->levels >> i) & 1);
    kp_edge_move(s->cfg, s->levels, e->levels, s->pos);
    s->levels = e->levels;
    s->last_ns = t;
    s->run_ns = e->t_ns;
    return 0;
}

static int sim_enable(kp_backend *be, int on, kp_error *err)
{
    sim *s = be->impl;
    (void)err;
    if (on != s->enable) /* (now: the enable line leads the first edge) */
        rec(s, s->last_ns, "enable", on);
    if (on) /* enable(1) starts a run: its clock starts 1 ms later, as the GPIO backend's does */
        s->base_ns = s->last_ns + KP_ENABLE_LEAD_NS;
    if (on) {
        s->last_ns = s->base_ns;
        s->run_ns = 0;
    }
    s->enable = on;
    return 0;
}

static int sim_pen(kp_backend *be, int down, kp_error *err)
{
    sim *s = be->impl;
    (void)err;
    if (down != s->pen)
        rec(s, s->last_ns, "pen", down);
    s->pen = down;
    return 0;
}

static int sim_wait(kp_backend *be, int64_t t_ns, kp_error *err)
{
    sim *s = be->impl;
    (void)err;
    if (s->base_ns + t_ns > s->last_ns)
        s->last_ns = s->base_ns + t_ns;
    s->run_ns = t_ns;
    return 0;
}

static int sim_inputs(kp_backend *be)
{
    sim *s = be->impl;
    int in = 0;
    if (s->cfg->sim_estop_at >= 0 && (double)s->run_ns * 1e-9 >= s->cfg->sim_estop_at)
        in |= KP_IN_ESTOP;
    if (s->pos[0] < 0)
        in |= KP_IN_XLIMIT;
    if (s->pos[1] < 0)
        in |= KP_IN_YLIMIT;
    return in;
}

static void sim_close(kp_backend *be)
{
    sim *s;
    if (!be)
        return;
    s = be->impl;
    if (s->trace && s->trace != stdout)
        fclose(s->trace);
    free(s);
    free(be);
}

kp_backend *kp_sim_open(const kp_config *cfg, const char *trace, kp_error *err)
{
    kp_backend *be = calloc(1, sizeof *be);
    sim *s = calloc(1, sizeof *s);
    int a;
    if (!be || !s) {
        free(be);
        free(s);
        kp_fail(err, "out of memory");
        return NULL;
    }
    s->cfg = cfg;
    for (a = 0; a < KP_AXES; a++)
        s->pos[a] = llround(cfg->sim_start[a] * cfg->steps_per_mm[a]);
    if (trace) {
        s->trace = strcmp(trace, "-") ? fopen(trace, "w") : stdout;
        if (!s->trace) {
            kp_fail(err, "%s: cannot write the trace: %s", trace, strerror(errno));
            free(be);
            free(s);
            return NULL;
        }
        fprintf(s->trace, "# kerf-plot trace 1: time_ns line level (logical levels)\n"
                "# steps_per_mm %.17g %.17g\n# invert_dir %d %d\n# pulse_us %.17g dir_setup_us %.17g\n",
                cfg->steps_per_mm[0], cfg->steps_per_mm[1], cfg->invert_dir[0],
                cfg->invert_dir[1], cfg->pulse_us, cfg->dir_setup_us);
    }
    {
        static const kp_backend ops = {"simulation", sim_edges, sim_enable, sim_pen, sim_wait,
                                       sim_inputs, sim_close, NULL};
        *be = ops;
    }
    be->impl = s;
    return be;
}
