/* backend_gpiod.c - the GPIO backend over libgpiod (gpio_api.h: v1 or v2,
 * chosen at build time).  Every change of the step/dir lines is one bulk
 * set at its planned time; the e-stop and limit switches are edge-event
 * inputs polled before every edge and waited on between edges, so a press
 * (or Ctrl-C) stops stepping within one step period; the enable line is
 * requested "off" and set off on every way out. */
#define _GNU_SOURCE
#include "plot.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#if defined(KERF_PLOT_HAVE_GPIOD)
#include "gpio_api.h"

#include <errno.h>

typedef struct gb {
    const kp_config *cfg;
    kp_gpio *io;
    int state[KP_GPIO_INPUTS];      /* logical input levels, 1 = active */
    unsigned levels;
    double t_dir;                   /* run time of the last direction change, < 0: none */
    int enabled;
    struct timespec t0;             /* run time 0 */
} gb;

static const int in_bit[KP_GPIO_INPUTS] = {KP_IN_ESTOP, KP_IN_XLIMIT, KP_IN_YLIMIT};

static double since(const struct timespec *t0)
{
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    return (double)(now.tv_sec - t0->tv_sec) + 1e-9 * (double)(now.tv_nsec - t0->tv_nsec);
}

static int active(gb *g, int timeout_ms)
{
    int i, bits = 0;
    kp_gpio_poll(g->io, timeout_ms, g->state);
    for (i = 0; i < KP_GPIO_INPUTS; i++)
        if (g->state[i])
            bits |= in_bit[i];
    return bits;
}

static int gb_inputs(kp_backend *be)
{
    return active(be->impl, 0);
}

/* Wait for run time t (s): sleep in poll() on the inputs while more than
 * 200 us remain, spin for the rest.  Returns 1 early when an input becomes
 * active (one already active, like a limit switch being pulled off, does
 * not end the wait) or on Ctrl-C/SIGTERM. */
static int wait_until(gb *g, double t)
{
    int before = active(g, 0);
    for (;;) {
        double left = t - since(&g->t0);
        int ms = 0;
        if (left <= 0)
            return 0;
        if (kp_stop_requested)
            return 1;
        if (left > 200e-6)
            ms = (int)((left - 150e-6) * 1e3);
        if (active(g, ms) & ~before)
            return 1;
    }
}

static int gb_edges(kp_backend *be, const kp_edge *e, kp_error *err)
{
    gb *g = be->impl;
    int vals[4];
    if (wait_until(g, (double)e->t_ns * 1e-9))
        return 1; /* an input fired: not sent; the caller's next check stops the run */
    /* a late direction change still gets its set-up time before the step edge */
    if ((e->levels & ~g->levels & (KP_L_XSTEP | KP_L_YSTEP)) && g->t_dir >= 0) {
        double ready = g->t_dir + g->cfg->dir_setup_us * 1e-6;
        while (since(&g->t0) < ready)
            ;
    }
    vals[0] = (e->levels & KP_L_XSTEP) != 0;
    vals[1] = (e->levels & KP_L_XDIR) != 0;
    vals[2] = (e->levels & KP_L_YSTEP) != 0;
    vals[3] = (e->levels & KP_L_YDIR) != 0;
    if (kp_gpio_set_motion(g->io, vals)) {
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
    if (on && (active(g, 0) & KP_IN_ESTOP)) {
        kp_fail(err, "the e-stop is pressed: release it before starting");
        return -1;
    }
    if (kp_gpio_set_enable(g->io, on)) {
        kp_fail(err, "pins.enable: setting the line failed: %s", strerror(errno));
        return -1;
    }
    if (on) { /* enable(1) starts a run: edge times count from the lead after now */
        clock_gettime(CLOCK_MONOTONIC, &g->t0);
        g->t0.tv_nsec += KP_ENABLE_LEAD_NS;
        if (g->t0.tv_nsec >= 1000000000) {
            g->t0.tv_sec++;
            g->t0.tv_nsec -= 1000000000;
        }
        g->t_dir = -1;
    }
    g->enabled = on;
    return 0;
}

static int gb_pen(kp_backend *be, int down, kp_error *err)
{
    gb *g = be->impl;
    if (g->cfg->pen_type == KP_PEN_SERVO)
        return kp_pwm_pen_set(g->cfg, down, err);
    if (g->cfg->pen_type == KP_PEN_GPIO && kp_gpio_set_pen(g->io, down)) {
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
    kp_gpio_close(g->io);
    free(g);
    free(be);
}

int kp_gpiod_available(void)
{
    return 1;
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
    g->io = kp_gpio_open(cfg, g->state, err);
    if (!g->io || (cfg->pen_type == KP_PEN_SERVO && kp_pwm_pen_open(cfg, err))) {
        kp_gpio_close(g->io);
        free(g);
        free(be);
        return NULL;
    }
    {
        static const kp_backend ops = {"libgpiod", gb_edges, gb_enable, gb_pen, gb_wait, gb_inputs,
                                       gb_close, NULL};
        *be = ops;
    }
    be->impl = g;
    return be;
}

int kp_gpiod_pins(const kp_config *cfg, const char *test_line, FILE *out, kp_error *err)
{
    const kp_line_ref *refs[KP_PIN_COUNT];
    kp_gpio_chip *chip = kp_gpio_chip_open(cfg->chip, err);
    int i, found = !test_line, rc = 0;
    if (!chip)
        return -1;
    kp_config_pins(cfg, refs);
    kp_gpio_chip_describe(chip, out);
    for (i = 0; i < KP_PIN_COUNT && !rc; i++) {
        const char *key = kp_pin_keys[i];
        int input = i >= 5 && i <= 7; /* estop, x_limit, y_limit */
        kp_gpio_info info;
        if (refs[i]->offset == -2) {
            fprintf(out, "%-13s not wired\n", key);
            continue;
        }
        if (kp_gpio_line_info(chip, refs[i], &info)) {
            fprintf(out, "%-13s MISSING (%s)\n", key, refs[i]->name);
            continue;
        }
        fprintf(out, "%-13s line %3u %-10s %s%s%s%s\n", key, info.offset,
                info.name[0] ? info.name : "(unnamed)", info.output ? "output" : "input",
                refs[i]->active_low ? " active-low" : "", info.used ? " used by " : "",
                info.used ? (info.consumer[0] ? info.consumer : "?") : "");
        if (test_line && (!strcmp(test_line, key + 5) || (info.name[0] && !strcmp(test_line, info.name)))) {
            kp_gpio_probe *p = kp_gpio_probe_open(chip, info.offset, !input, i, err);
            found = 1;
            if (!p) {
                rc = -1;
                break;
            }
            if (input) {
                fprintf(out, "  %s reads %d\n", key, kp_gpio_probe_get(p));
            } else {
                int k;
                for (k = 0; k < 10 && !kp_stop_requested; k++) { /* 5 times at 2 Hz */
                    struct timespec half = {0, 250000000};
                    kp_gpio_probe_set(p, !(k & 1));
                    fprintf(out, "  %s -> %d\n", key, !(k & 1));
                    nanosleep(&half, NULL);
                }
                kp_gpio_probe_set(p, 0);
            }
            kp_gpio_probe_close(p);
        }
    }
    kp_gpio_chip_close(chip);
    if (!rc && !found) {
        kp_fail(err, "'%s' is not a configured line (x_step, enable, pen, ... or a line name)",
                test_line);
        rc = -1;
    }
    return rc;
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
