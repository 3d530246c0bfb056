/* backend_gpiod.c - the libgpiod backend (v1 API: Debian 12, Raspberry Pi OS
 * bookworm; v2 when built against libgpiod >= 2).  The four step/dir lines
 * are one bulk request and every change of them is one bulk set; the enable
 * line is requested "off"; the e-stop and limit switches are edge-event
 * inputs polled before every edge and waited on between edges, so a press
 * stops stepping within one step period. */
#define _GNU_SOURCE
#include "plot.h"

#include <errno.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#if defined(KERF_PLOT_HAVE_GPIOD)
#include <gpiod.h>

#define KP_CONSUMER "kerf-plot"

enum { IN_ESTOP, IN_XLIM, IN_YLIM, IN_COUNT };

typedef struct gb {
    const kp_config *cfg;
    struct gpiod_chip *chip;
    struct gpiod_line_bulk motion;  /* xstep xdir ystep ydir */
    int motion_low[4];              /* active-low step/dir lines, inverted in software */
    int motion_held;
    struct gpiod_line *enable, *pen, *in[IN_COUNT];
    int in_state[IN_COUNT];
    unsigned levels;
    double t_dir;                   /* run time of the last direction change, < 0: none */
    int enabled;
    struct timespec t0;             /* run time 0 */
} gb;

static const char *in_key[IN_COUNT] = {"pins.estop", "pins.x_limit", "pins.y_limit"};
static const int in_bit[IN_COUNT] = {KP_IN_ESTOP, KP_IN_XLIMIT, KP_IN_YLIMIT};

static struct gpiod_line *find_line(gb *g, const kp_line_ref *r, const char *key, kp_error *err)
{
    struct gpiod_line *l;
    if (r->offset >= 0) {
        if ((unsigned)r->offset >= gpiod_chip_num_lines(g->chip)) {
            kp_fail(err, "%s: line %d does not exist on %s (%u lines)", key, r->offset,
                    g->cfg->chip, gpiod_chip_num_lines(g->chip));
            return NULL;
        }
        l = gpiod_chip_get_line(g->chip, (unsigned)r->offset);
    } else {
        l = gpiod_chip_find_line(g->chip, r->name);
    }
    if (!l)
        kp_fail(err, "%s: no line '%s' on %s", key, r->offset >= 0 ? "?" : r->name, g->cfg->chip);
    return l;
}

static int busy(const char *key, struct gpiod_line *l, kp_error *err)
{
    const char *c = gpiod_line_consumer(l);
    kp_fail(err, "%s: line %u is held by %s (%s); is another kerf-plot or a daemon running?",
            key, gpiod_line_offset(l), c ? c : "another process", strerror(errno));
    return -1;
}

static void release(gb *g)
{
    int i;
    if (g->motion_held)
        gpiod_line_release_bulk(&g->motion);
    g->motion_held = 0;
    if (g->enable) {
        gpiod_line_set_value(g->enable, 0);
        gpiod_line_release(g->enable);
    }
    if (g->pen)
        gpiod_line_release(g->pen);
    for (i = 0; i < IN_COUNT; i++)
        if (g->in[i])
            gpiod_line_release(g->in[i]);
    g->enable = g->pen = NULL;
    memset(g->in, 0, sizeof g->in);
    if (g->chip)
        gpiod_chip_close(g->chip);
    g->chip = NULL;
}

static double since(const struct timespec *t0)
{
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    return (double)(now.tv_sec - t0->tv_sec) + 1e-9 * (double)(now.tv_nsec - t0->tv_nsec);
}

/* Read pending events; the state of each input is its last edge. */
static int poll_inputs(gb *g, int timeout_ms)
{
    struct pollfd fds[IN_COUNT];
    int idx[IN_COUNT], n = 0, i, active = 0;
    for (i = 0; i < IN_COUNT; i++)
        if (g->in[i]) {
            fds[n].fd = gpiod_line_event_get_fd(g->in[i]);
            fds[n].events = POLLIN;
            fds[n].revents = 0;
            idx[n++] = i;
        }
    if (n && poll(fds, (nfds_t)n, timeout_ms) > 0) {
        for (i = 0; i < n; i++)
            if (fds[i].revents & POLLIN) {
                struct gpiod_line_event ev;
                if (gpiod_line_event_read(g->in[idx[i]], &ev) == 0)
                    g->in_state[idx[i]] = ev.event_type == GPIOD_LINE_EVENT_RISING_EDGE;
            }
    }
    for (i = 0; i < IN_COUNT; i++)
        if (g->in_state[i])
            active |= in_bit[i];
    return active;
}

static int gb_inputs(kp_backend *be)
{
    return poll_inputs(be->impl, 0);
}

/* Wait for run time t (s): sleep in poll() on the inputs while more than
 * 200 us remain, spin for the rest.  Returns 1 early when an input becomes
 * active (one already active, like a limit switch being pulled off, does
 * not end the wait). */
static int wait_until(gb *g, double t)
{
    int before = poll_inputs(g, 0);
    for (;;) {
        double left = t - since(&g->t0);
        int ms = 0;
        if (left <= 0)
            return 0;
        if (kp_stop_requested)
            return 1; /* Ctrl-C or SIGTERM: the caller's next check stops the run */
        if (left > 200e-6)
            ms = (int)((left - 150e-6) * 1e3);
        if (poll_inputs(g, ms) & ~before)
            return 1;
    }
}

static int gb_edges(kp_backend *be, const kp_edge *e, kp_error *err)
{
    gb *g = be->impl;
    int vals[4], i;
    static const unsigned bit[4] = {KP_L_XSTEP, KP_L_XDIR, KP_L_YSTEP, KP_L_YDIR};
    if (wait_until(g, (double)e->t_ns * 1e-9))
        return 0; /* an input fired: the caller's next check stops the run */
    /* a late direction change still gets its set-up time before the step edge */
    if ((e->levels & ~g->levels & (KP_L_XSTEP | KP_L_YSTEP)) && g->t_dir >= 0) {
        double ready = g->t_dir + g->cfg->dir_setup_us * 1e-6;
        while (since(&g->t0) < ready)
            ;
    }
    for (i = 0; i < 4; i++)
        vals[i] = ((e->levels & bit[i]) != 0) != (g->motion_low[i] != 0);
    if (gpiod_line_set_value_bulk(&g->motion, vals)) {
        kp_fail(err, "setting the step/dir lines failed: %s", strerror(errno));
        return -1;
    }
    if ((e->levels ^ g->levels) & (KP_L_XDIR | KP_L_YDIR))
        g->t_dir = since(&g->t0);
    g->levels = e->levels;
    return 0;
}

static int gb_wait(kp_backend *be, int64_t t_ns, kp_error *err)
{
    (void)err;
    wait_until(be->impl, (double)t_ns * 1e-9);
    return 0;
}

static int gb_enable(kp_backend *be, int on, kp_error *err)
{
    gb *g = be->impl;
    if (on && (poll_inputs(g, 0) & KP_IN_ESTOP)) {
        kp_fail(err, "the e-stop is pressed: release it before starting");
        return -1;
    }
    if (g->enable && gpiod_line_set_value(g->enable, on)) {
        kp_fail(err, "pins.enable: setting the line failed: %s", strerror(errno));
        return -1;
    }
    if (on && !g->enabled) {
        clock_gettime(CLOCK_MONOTONIC, &g->t0);
        g->t0.tv_nsec += 1000000; /* first edge 1 ms after the motors are on */
        if (g->t0.tv_nsec >= 1000000000) {
            g->t0.tv_sec++;
            g->t0.tv_nsec -= 1000000000;
        }
    }
    g->enabled = on;
    return 0;
}

static int gb_pen(kp_backend *be, int down, kp_error *err)
{
    gb *g = be->impl;
    if (g->cfg->pen_type == KP_PEN_SERVO)
        return kp_pwm_pen_set(g->cfg, down, err);
    if (g->cfg->pen_type == KP_PEN_GPIO && gpiod_line_set_value(g->pen, down)) {
        kp_fail(err, "pins.pen: setting the line failed: %s", strerror(errno));
        return -1;
    }
    return 0;
}

static void gb_close(kp_backend *be)
{
    gb *g;
    if (!be)
        return;
    g = be->impl;
    if (g->cfg->pen_type == KP_PEN_SERVO) {
        kp_error ignore;
        kp_pwm_pen_set(g->cfg, 0, &ignore);
        kp_pwm_pen_close(g->cfg);
    }
    release(g);
    free(g);
    free(be);
}

int kp_gpiod_available(void)
{
    return 1;
}

static int open_lines(gb *g, kp_error *err)
{
    const kp_config *cfg = g->cfg;
    const kp_line_ref *m[4];
    static const char *mkey[4] = {"pins.x_step", "pins.x_dir", "pins.y_step", "pins.y_dir"};
    const kp_line_ref *ins[IN_COUNT];
    int i, zero[4] = {0, 0, 0, 0};
    g->chip = gpiod_chip_open_lookup(cfg->chip);
    if (!g->chip) {
        kp_fail(err, "pins.chip: cannot open GPIO chip '%s': %s", cfg->chip, strerror(errno));
        return -1;
    }
    m[0] = &cfg->step[0];
    m[1] = &cfg->dir[0];
    m[2] = &cfg->step[1];
    m[3] = &cfg->dir[1];
    gpiod_line_bulk_init(&g->motion);
    for (i = 0; i < 4; i++) {
        struct gpiod_line *l = find_line(g, m[i], mkey[i], err);
        if (!l)
            return -1;
        gpiod_line_bulk_add(&g->motion, l);
        g->motion_low[i] = m[i]->active_low;
        zero[i] = m[i]->active_low;
    }
    if (gpiod_line_request_bulk_output_flags(&g->motion, KP_CONSUMER, 0, zero)) {
        /* name the line someone else holds */
        int culprit = 0, saved = errno;
        for (i = 0; i < 4; i++)
            if (gpiod_line_is_used(gpiod_line_bulk_get_line(&g->motion, (unsigned)i))) {
                culprit = i;
                break;
            }
        errno = saved;
        return busy(mkey[culprit], gpiod_line_bulk_get_line(&g->motion, (unsigned)culprit), err);
    }
    g->motion_held = 1;
    if (cfg->enable.offset != -2) {
        struct gpiod_line *l = find_line(g, &cfg->enable, "pins.enable", err);
        if (!l)
            return -1;
        if (gpiod_line_request_output_flags(l, KP_CONSUMER,
                                            cfg->enable.active_low
                                                ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0, 0))
            return busy("pins.enable", l, err);
        g->enable = l;
    }
    if (cfg->pen_type == KP_PEN_GPIO) {
        struct gpiod_line *l = find_line(g, &cfg->pen_line, "pins.pen", err);
        if (!l)
            return -1;
        if (gpiod_line_request_output_flags(l, KP_CONSUMER,
                                            cfg->pen_line.active_low
                                                ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0, 0))
            return busy("pins.pen", l, err);
        g->pen = l;
    }
    ins[IN_ESTOP] = &cfg->estop;
    ins[IN_XLIM] = &cfg->limit[0];
    ins[IN_YLIM] = &cfg->limit[1];
    for (i = 0; i < IN_COUNT; i++) {
        struct gpiod_line *l;
        int v;
        if (ins[i]->offset == -2)
            continue;
        l = find_line(g, ins[i], in_key[i], err);
        if (!l)
            return -1;
        if (gpiod_line_request_both_edges_events_flags(
                l, KP_CONSUMER, ins[i]->active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0))
            return busy(in_key[i], l, err);
        g->in[i] = l;
        v = gpiod_line_get_value(l);
        if (v < 0) {
            kp_fail(err, "%s: reading the line failed: %s", in_key[i], strerror(errno));
            return -1;
        }
        g->in_state[i] = v;
    }
    return 0;
}

kp_backend *kp_gpiod_open(const kp_config *cfg, kp_error *err)
{
    kp_backend *be = calloc(1, sizeof *be);
    gb *g = calloc(1, sizeof *g);
    if (!be || !g) {
        free(be);
        free(g);
        kp_fail(err, "out of memory");
        return NULL;
    }
    g->cfg = cfg;
    g->t_dir = -1;
    if (open_lines(g, err) || (cfg->pen_type == KP_PEN_SERVO && kp_pwm_pen_open(cfg, err))) {
        release(g);
        free(g);
        free(be);
        return NULL;
    }
    be->name = "libgpiod";
    be->edges = gb_edges;
    be->enable = gb_enable;
    be->pen = gb_pen;
    be->wait = gb_wait;
    be->inputs = gb_inputs;
    be->close = gb_close;
    be->impl = g;
    return be;
}

int kp_gpiod_pins(const kp_config *cfg, const char *test_line, FILE *out, kp_error *err)
{
    struct gpiod_chip *chip = gpiod_chip_open_lookup(cfg->chip);
    const kp_line_ref *refs[9];
    static const char *keys[9] = {"pins.x_step", "pins.x_dir", "pins.y_step", "pins.y_dir",
                                  "pins.enable", "pins.estop", "pins.x_limit", "pins.y_limit",
                                  "pins.pen"};
    int i, found = !test_line;
    if (!chip) {
        kp_fail(err, "pins.chip: cannot open GPIO chip '%s': %s", cfg->chip, strerror(errno));
        return -1;
    }
    refs[0] = &cfg->step[0];
    refs[1] = &cfg->dir[0];
    refs[2] = &cfg->step[1];
    refs[3] = &cfg->dir[1];
    refs[4] = &cfg->enable;
    refs[5] = &cfg->estop;
    refs[6] = &cfg->limit[0];
    refs[7] = &cfg->limit[1];
    refs[8] = &cfg->pen_line;
    fprintf(out, "chip %s (%s), %u lines\n", gpiod_chip_name(chip), gpiod_chip_label(chip),
            gpiod_chip_num_lines(chip));
    for (i = 0; i < 9; i++) {
        struct gpiod_line *l;
        const char *name, *cons;
        if (refs[i]->offset == -2) {
            fprintf(out, "%-13s not wired\n", keys[i]);
            continue;
        }
        l = refs[i]->offset >= 0 ? gpiod_chip_get_line(chip, (unsigned)refs[i]->offset)
                                 : gpiod_chip_find_line(chip, refs[i]->name);
        if (!l) {
            fprintf(out, "%-13s MISSING (%s)\n", keys[i], refs[i]->name);
            continue;
        }
        name = gpiod_line_name(l);
        cons = gpiod_line_consumer(l);
        fprintf(out, "%-13s line %3u %-10s %s%s%s%s\n", keys[i], gpiod_line_offset(l),
                name ? name : "(unnamed)",
                gpiod_line_direction(l) == GPIOD_LINE_DIRECTION_OUTPUT ? "output" : "input",
                refs[i]->active_low ? " active-low" : "", gpiod_line_is_used(l) ? " used by " : "",
                gpiod_line_is_used(l) ? (cons ? cons : "?") : "");
        if (test_line && (!strcmp(test_line, keys[i] + 5) || (name && !strcmp(test_line, name)))) {
            int k;
            found = 1;
            if (i == 5 || i == 6 || i == 7) {
                if (gpiod_line_request_input(l, KP_CONSUMER)) {
                    gpiod_chip_close(chip);
                    return busy(keys[i], l, err);
                }
                fprintf(out, "  %s reads %d\n", keys[i], gpiod_line_get_value(l));
            } else {
                if (gpiod_line_request_output(l, KP_CONSUMER, 0)) {
                    gpiod_chip_close(chip);
                    return busy(keys[i], l, err);
                }
                for (k = 0; k < 10 && !kp_stop_requested; k++) {
                    struct timespec half = {0, 250000000};
                    gpiod_line_set_value(l, !(k & 1));
                    fprintf(out, "  %s -> %d\n", keys[i], !(k & 1));
                    nanosleep(&half, NULL);
                }
                gpiod_line_set_value(l, 0);
            }
            gpiod_line_release(l);
        }
    }
    gpiod_chip_close(chip);
    if (!found) {
        kp_fail(err, "'%s' is not a configured line (x_step, enable, pen, ... or a line name)",
                test_line);
        return -1;
    }
    return 0;
}

#else /* no libgpiod */

int kp_gpiod_available(void)
{
    return 0;
}

kp_backend *kp_gpiod_open(const kp_config *cfg, kp_error *err)
{
    (void)cfg;
    kp_fail(err, "this kerf-plot was built without libgpiod (install libgpiod-dev and rebuild); "
            "use --backend sim");
    return NULL;
}

int kp_gpiod_pins(const kp_config *cfg, const char *test_line, FILE *out, kp_error *err)
{
    (void)cfg;
    (void)test_line;
    (void)out;
    kp_fail(err, "this kerf-plot was built without libgpiod");
    return -1;
}

#endif
