/*
 * vm_gpio_sim.c - kerf-plot's libgpiod backend against a real (simulated)
 * GPIO chip: gpio-sim under qemu (scripts/test-plotter-vm).  Runs in the VM
 * as `vm_gpio_sim CHIP SYSFS_DIR`; SYSFS_DIR/sim_gpioN/value is the level the
 * chip sees on line N and SYSFS_DIR/sim_gpioN/pull drives an input.
 *
 * It plots a small drawing through the libgpiod backend, wrapped in a tap
 * that reads the chip's own view of the step and direction lines after
 * every edge, and checks: the chip saw exactly the planned number of step
 * pulses per axis and every commanded level; then it presses the e-stop
 * (a pull-up on its line) mid-run and checks that stepping stops, the pen
 * lifts and the enable line reads "off"; a limit switch likewise; and that
 * a second kerf-plot cannot take lines the first holds.
 * Ends with "N passed, N failed".
 */
#define _POSIX_C_SOURCE 200809L
#include "gpio_api.h"
#include "plot.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* line offsets of the chip, as named by the VM (LINE_NAMES) */
enum { XSTEP, XDIR, YSTEP, YDIR, ENABLE, PEN, ESTOP, XLIMIT, YLIMIT };

static int passed, failed;
static const char *sysdir;

#define CHECK(cond, ...)                                                                        \
    do {                                                                                        \
        int ok_ = (cond);                                                                       \
        if (ok_)                                                                                \
            passed++;                                                                           \
        else                                                                                    \
            failed++;                                                                           \
        printf("%s ", ok_ ? "ok  " : "FAIL");                                                   \
        printf(__VA_ARGS__);                                                                    \
        printf("\n");                                                                           \
    } while (0)

static int sim_value(int line)
{
    char p[300], buf[8] = {0};
    FILE *f;
    snprintf(p, sizeof p, "%s/sim_gpio%d/value", sysdir, line);
    f = fopen(p, "r");
    if (!f)
        return -1;
    if (!fgets(buf, sizeof buf, f))
        buf[0] = '?';
    fclose(f);
    return buf[0] == '1' ? 1 : buf[0] == '0' ? 0 : -1;
}

static int sim_pull(int line, const char *pull)
{
    char p[300];
    FILE *f;
    snprintf(p, sizeof p, "%s/sim_gpio%d/pull", sysdir, line);
    f = fopen(p, "w");
    if (!f)
        return -1;
    fputs(pull, f);
    return fclose(f);
}

/* the tap: forwards to the libgpiod backend and watches the chip */
typedef struct tap {
    kp_backend *inner;
    int last[4];            /* chip levels of xstep xdir ystep ydir */
    long rising[2];         /* step pulses the chip saw per axis */
    long mismatches;        /* commanded level not on the chip */
    long edges;
    long press_after;       /* press `press_line` after this many edges (0: never) */
    int press_line;
    long rising_at_press;
    int switches;           /* simulate limit switches at switch_at (steps) */
    long pos[2], switch_at[2];
    int closed[2];
} tap;

static int tap_edges(kp_backend *be, const kp_edge *e, kp_error *err)
{
    tap *t = be->impl;
    static const int lines[4] = {XSTEP, XDIR, YSTEP, YDIR};
    static const unsigned bits[4] = {KP_L_XSTEP, KP_L_XDIR, KP_L_YSTEP, KP_L_YDIR};
    int i, rc = t->inner->edges(t->inner, e, err);
    int pressed = t->rising_at_press >= 0;
    if (rc)
        return rc; /* not sent (an input fired) or an error */
    for (i = 0; i < 4; i++) {
        int v = sim_value(lines[i]);
        if (i == 0 && v == 1 && t->last[0] == 0) {
            t->rising[0]++;
            t->pos[0] += sim_value(XDIR) ? 1 : -1;
        }
        if (i == 2 && v == 1 && t->last[2] == 0) {
            t->rising[1]++;
            t->pos[1] += sim_value(YDIR) ? 1 : -1;
        }
        if (!pressed && v != ((e->levels & bits[i]) != 0))
            t->mismatches++;
        t->last[i] = v;
    }
    if (t->switches) {
        static const int limit_line[2] = {XLIMIT, YLIMIT};
        int a;
        for (a = 0; a < 2; a++) {
            int c = t->pos[a] <= t->switch_at[a];
            if (c != t->closed[a])
                sim_pull(limit_line[a], c ? "pull-up" : "pull-down");
            t->closed[a] = c;
        }
    }
    t->edges++;
    if (t->press_after && t->edges == t->press_after) {
        t->rising_at_press = t->rising[0] + t->rising[1];
        sim_pull(t->press_line, "pull-up");
    }
    return 0;
}

static int tap_enable(kp_backend *be, int on, kp_error *err)
{
    tap *t = be->impl;
    return t->inner->enable(t->inner, on, err);
}

static int tap_pen(kp_backend *be, int down, kp_error *err)
{
    tap *t = be->impl;
    return t->inner->pen(t->inner, down, err);
}

static int tap_wait(kp_backend *be, int64_t ns, kp_error *err)
{
    tap *t = be->impl;
    return t->inner->wait(t->inner, ns, err);
}

static int tap_inputs(kp_backend *be)
{
    tap *t = be->impl;
    return t->inner->inputs(t->inner);
}

static void tap_close(kp_backend *be)
{
    tap *t = be->impl;
    t->inner->close(t->inner);
}

/* The `pins` command's output (testing `line` when not NULL) into text. */
static int pins_text(const kp_config *cfg, const char *line, char *text, size_t size)
{
    kp_error err;
    FILE *f = tmpfile();
    size_t n;
    int rc;
    text[0] = 0;
    if (!f)
        return -1;
    rc = kp_gpiod_pins(cfg, line, f, &err);
    rewind(f);
    n = fread(text, 1, size - 1, f);
    text[n] = 0;
    fclose(f);
    if (rc)
        printf("     pins: %s\n", err.msg);
    return rc;
}

static void setup(kp_config *c, const char *chip)
{
    kp_error err;
    kp_config_defaults(c);
    snprintf(c->chip, sizeof c->chip, "%s", chip);
    if (kp_config_set(c, "pins.estop", "estop", &err) || kp_config_set(c, "pins.x_limit", "xlimit", &err) ||
        kp_config_set(c, "pins.y_limit", "ylimit", &err) || kp_config_set(c, "pins.pen", "pen", &err) ||
        kp_config_set(c, "pen.type", "gpio", &err) || kp_config_set(c, "pen.settle_ms", "20", &err) ||
        /* slow enough for the tap's sysfs reads under emulation */
        kp_config_set(c, "x.steps_per_mm", "20", &err) || kp_config_set(c, "y.steps_per_mm", "20", &err) ||
        kp_config_set(c, "motion.draw_speed", "20", &err) ||
        kp_config_set(c, "motion.travel_speed", "30", &err) || kp_config_validate(c, &err)) {
        printf("FAIL config: %s\n", err.msg);
        exit(1);
    }
}

static void drawing(kp_paths *p)
{
    kp_error err;
    static const double square[] = {5, 5, 15, 5, 15, 15, 5, 15, 5, 5};
    static const double diag[] = {20, 2, 27, 9};
    memset(p, 0, sizeof *p);
    if (kp_paths_add(p, square, 5, &err) || kp_paths_add(p, diag, 2, &err)) {
        printf("FAIL paths: %s\n", err.msg);
        exit(1);
    }
}

static kp_backend *open_tap(const kp_config *c, tap *t, kp_backend *outer)
{
    kp_error err;
    memset(t, 0, sizeof *t);
    memset(outer, 0, sizeof *outer);
    t->rising_at_press = -1;
    t->inner = kp_gpiod_open(c, &err);
    if (!t->inner) {
        printf("FAIL kp_gpiod_open: %s\n", err.msg);
        return NULL;
    }
    t->last[0] = sim_value(XSTEP);
    t->last[1] = sim_value(XDIR);
    t->last[2] = sim_value(YSTEP);
    t->last[3] = sim_value(YDIR);
    {
        static const kp_backend ops = {"tap", tap_edges, tap_enable, tap_pen, tap_wait, tap_inputs,
                                       tap_close, NULL};
        *outer = ops;
    }
    outer->impl = t;
    return outer;
}

int main(int argc, char **argv)
{
    kp_config cfg;
    kp_paths paths;
    kp_run_opts opts;
    kp_run_stats st;
    kp_error err;
    kp_backend outer, *be;
    tap t;
    int rc;
    if (argc != 3) {
        fprintf(stderr, "usage: %s CHIP SYSFS_DIR\n", argv[0]);
        return 2;
    }
    sysdir = argv[2];
    printf("     kerf-plot's GPIO backend over libgpiod %s\n", kp_gpio_version());
    setup(&cfg, argv[1]);
    drawing(&paths);
    memset(&opts, 0, sizeof opts);
    sim_pull(ESTOP, "pull-down");
    sim_pull(XLIMIT, "pull-down");
    sim_pull(YLIMIT, "pull-down");
    /* the wiring docs/plotter.md asks for: a pull-up on the drivers' active-low
     * EN, so that a released line (kerf-plot exited or crashed) means off */
    sim_pull(ENABLE, "pull-up");

    /* 1. a whole plot: the chip sees every planned pulse */
    be = open_tap(&cfg, &t, &outer);
    if (!be)
        return 1;
    CHECK(sim_value(ENABLE) == 1, "enable requested off (active low: physical high)");
    rc = kp_run(&cfg, &paths, be, &opts, &st, &err);
    CHECK(rc == 0, "plot through libgpiod: rc %d %s", rc, rc ? err.msg : "");
    CHECK(t.rising[0] == st.steps[0] && t.rising[1] == st.steps[1],
          "step pulses seen by the chip x %ld y %ld, planned x %lld y %lld", t.rising[0], t.rising[1],
          (long long)st.steps[0], (long long)st.steps[1]);
    CHECK(st.steps[0] >= 2 * 2 * 10 * 20 + 7 * 20, "the plan has the drawing's steps (x %lld)",
          (long long)st.steps[0]);
    CHECK(t.mismatches == 0, "every commanded level of %ld edges read back from the chip "
          "(%ld mismatches)", t.edges, t.mismatches);
    CHECK(sim_value(ENABLE) == 1 && sim_value(PEN) == 0, "after the plot: motors off, pen up");
    printf("     planned %.2f s, %zu pen lifts, %.1f mm pen down\n", st.time_s, st.pen_lifts,
           st.down_mm);

    /* 2. a second kerf-plot cannot take the lines the first holds */
    {
        kp_backend *other = kp_gpiod_open(&cfg, &err);
        CHECK(other == NULL && strstr(err.msg, "held by kerf-plot") != NULL,
              "a second open is refused: %s", other ? "(opened!)" : err.msg);
        if (other)
            other->close(other);
    }
    be->close(be);

    /* 3. e-stop mid-run: stepping stops, pen up, enable off */
    be = open_tap(&cfg, &t, &outer);
    if (!be)
        return 1;
    t.press_after = 400;
    t.press_line = ESTOP;
    rc = kp_run(&cfg, &paths, be, &opts, &st, &err);
    CHECK(rc == 1 && strstr(err.msg, "e-stop") != NULL, "e-stop stops the run: %s", err.msg);
    CHECK(t.rising_at_press >= 0 && t.rising[0] + t.rising[1] - t.rising_at_press <= 1,
          "step pulses after the press: %ld (at most one step period)",
          t.rising[0] + t.rising[1] - t.rising_at_press);
    CHECK(t.edges <= t.press_after + 1, "edges after the press: %ld", t.edges - t.press_after);
    CHECK(sim_value(ENABLE) == 1, "enable reads off (physical high) after the e-stop");
    CHECK(sim_value(PEN) == 0, "pen up after the e-stop");
    /* held: a new run refuses to start */
    rc = kp_run(&cfg, &paths, be, &opts, &st, &err);
    CHECK(rc == 1 && strstr(err.msg, "e-stop is pressed") != NULL, "refuses to start while pressed: %s",
          err.msg);
    sim_pull(ESTOP, "pull-down");
    be->close(be);

    /* 4. a limit switch mid-run */
    be = open_tap(&cfg, &t, &outer);
    if (!be)
        return 1;
    t.press_after = 250;
    t.press_line = XLIMIT;
    rc = kp_run(&cfg, &paths, be, &opts, &st, &err);
    CHECK(rc == 1 && strstr(err.msg, "X limit") != NULL, "X limit stops the run: %s", err.msg);
    CHECK(t.rising[0] + t.rising[1] - t.rising_at_press <= 1, "step pulses after the switch: %ld",
          t.rising[0] + t.rising[1] - t.rising_at_press);
    CHECK(sim_value(ENABLE) == 1, "enable reads off after the limit");
    sim_pull(XLIMIT, "pull-down");
    be->close(be);
    CHECK(sim_value(ENABLE) == 1, "enable still off after the lines are released (pull-up)");
    sim_pull(ENABLE, "pull-down");
    CHECK(sim_value(ENABLE) == 0, "without the pull-up a released EN line would read on: the "
          "wiring needs it");

    /* 5. homing: each axis runs to its switch (simulated by the tap at -60
     * and -40 steps from the start) and pulls off 1 mm (20 steps) */
    if (kp_config_set(&cfg, "homing.enabled", "true", &err) ||
        kp_config_set(&cfg, "homing.speed", "20", &err) ||
        kp_config_set(&cfg, "homing.pulloff", "1", &err) || kp_config_validate(&cfg, &err)) {
        printf("FAIL homing config: %s\n", err.msg);
        return 1;
    }
    be = open_tap(&cfg, &t, &outer);
    if (!be)
        return 1;
    t.switches = 1;
    t.switch_at[0] = -60;
    t.switch_at[1] = -40;
    rc = kp_home(&cfg, be, 0, &err);
    CHECK(rc == 0, "homing: rc %d %s", rc, rc ? err.msg : "");
    CHECK(t.pos[0] == -40 && t.pos[1] == -20, "homed and pulled off to x %ld y %ld steps (-40, -20)",
          t.pos[0], t.pos[1]);
    CHECK(!t.closed[0] && !t.closed[1] && sim_value(ENABLE) == 1, "switches open, motors off");
    be->close(be);

    /* 6. the pins listing names every configured line with its offset */
    {
        char text[4096];
        rc = pins_text(&cfg, NULL, text, sizeof text);
        CHECK(rc == 0 && strstr(text, "pins.x_step   line   0 xstep") &&
              strstr(text, "pins.estop    line   6 estop") && strstr(text, "pins.pen      line   5 pen"),
              "pins lists the lines:\n%s", text);
    }
    /* and `pins estop` reads the input: released, then pressed */
    {
        int level;
        for (level = 0; level < 2; level++) {
            char text[4096];
            sim_pull(ESTOP, level ? "pull-up" : "pull-down");
            rc = pins_text(&cfg, "estop", text, sizeof text);
            CHECK(rc == 0 && strstr(text, level ? "pins.estop reads 1" : "pins.estop reads 0"),
                  "pins estop with the line %s reads %d", level ? "pulled up" : "pulled down", level);
        }
        sim_pull(ESTOP, "pull-down");
    }

    /* 7. timing without the tap, at a plotter's rates (80 steps/mm, 60 mm/s
     * pen down: 4 800 steps/s per axis): the backend waits for every edge's
     * time, so the run never ends before the plan, and here it keeps up */
    {
        kp_config fast;
        struct timespec a, b;
        double wall;
        setup(&fast, argv[1]);
        if (kp_config_set(&fast, "x.steps_per_mm", "80", &err) ||
            kp_config_set(&fast, "y.steps_per_mm", "80", &err) ||
            kp_config_set(&fast, "motion.draw_speed", "60", &err) ||
            kp_config_set(&fast, "motion.travel_speed", "120", &err) || kp_config_validate(&fast, &err)) {
            printf("FAIL fast config: %s\n", err.msg);
            return 1;
        }
        be = kp_gpiod_open(&fast, &err);
        if (!be) {
            printf("FAIL kp_gpiod_open: %s\n", err.msg);
            return 1;
        }
        clock_gettime(CLOCK_MONOTONIC, &a);
        rc = kp_run(&fast, &paths, be, &opts, &st, &err);
        clock_gettime(CLOCK_MONOTONIC, &b);
        wall = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
        CHECK(rc == 0 && wall >= st.time_s, "untapped plot at 4800 steps/s: planned %.3f s, took %.3f s "
              "(%lld + %lld steps)", st.time_s, wall, (long long)st.steps[0], (long long)st.steps[1]);
        printf("     wall / planned = %.4f\n", wall / st.time_s);
        be->close(be);
    }

    kp_paths_free(&paths);
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
