/* config.c - kerf-plot's configuration file: defaults, parsing, validation. */
#define _POSIX_C_SOURCE 200809L
#include "plot.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

void kp_fail(kp_error *err, const char *fmt, ...)
{
    va_list ap;
    if (!err)
        return;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
}

static void line_ref(kp_line_ref *r, const char *name)
{
    memset(r, 0, sizeof *r);
    if (name) {
        snprintf(r->name, sizeof r->name, "%s", name);
        r->offset = -1;
    } else {
        r->offset = -2;
    }
}

void kp_config_defaults(kp_config *cfg)
{
    int a;
    memset(cfg, 0, sizeof *cfg);
    for (a = 0; a < KP_AXES; a++) {
        cfg->steps_per_mm[a] = 80.0; /* 200 steps/rev, 1/16 microstepping, GT2 20-tooth pulley */
        cfg->max_rate[a] = 150.0;
        cfg->max_accel[a] = 1500.0;
    }
    cfg->draw_speed = 60.0;
    cfg->draw_accel = 1000.0;
    cfg->travel_speed = 120.0;
    cfg->travel_accel = 1500.0;
    cfg->junction_deviation = 0.02; /* grbl's default $11 = 0.010; a pen tolerates more */
    cfg->arc_tolerance = 0.01;
    cfg->lookahead = 32;
    cfg->pulse_us = 2.0;            /* A4988 needs 1 us, DRV8825 1.9 us */
    cfg->dir_setup_us = 1.0;        /* A4988 200 ns, DRV8825 650 ns */
    cfg->work_width = 200.0;
    cfg->work_height = 200.0;
    snprintf(cfg->chip, sizeof cfg->chip, "gpiochip0");
    line_ref(&cfg->step[0], "xstep");
    line_ref(&cfg->dir[0], "xdir");
    line_ref(&cfg->step[1], "ystep");
    line_ref(&cfg->dir[1], "ydir");
    line_ref(&cfg->enable, "enable");
    cfg->enable.active_low = 1;     /* A4988/DRV8825 EN is active low */
    line_ref(&cfg->estop, NULL);
    line_ref(&cfg->limit[0], NULL);
    line_ref(&cfg->limit[1], NULL);
    line_ref(&cfg->pen_line, NULL);
    cfg->pen_type = KP_PEN_NONE;
    snprintf(cfg->pwm_sysfs, sizeof cfg->pwm_sysfs, "/sys/class/pwm");
    cfg->pwm_period_us = 20000.0;   /* hobby servo: 50 Hz */
    cfg->pen_up_us = 2000.0;
    cfg->pen_down_us = 1000.0;
    cfg->pen_settle_ms = 150.0;
    cfg->homing_speed = 10.0;
    cfg->homing_pulloff = 2.0;
    cfg->sim_estop_at = -1.0;
}

enum kind { K_POS, K_NONNEG, K_REAL, K_INT, K_BOOL, K_STR, K_LINE, K_PEN };

typedef struct key_def {
    const char *key;
    enum kind kind;
    size_t off;
    size_t size; /* strings */
    const char *help;
    double lo, hi; /* numbers: the accepted range (both 0: KP_NUM_MAX, see num_range) */
} key_def;

/* The magnitude no plotter setting reaches (mm, mm/s, mm/s^2, us, ms):
 * with it every step count and time the planner and the stepper form
 * stays far inside int64 and double (a steps_per_mm of 1e300 negated
 * INT64_MIN in stepper.c; 1e12 with max_rate 1e-9 ran --dry-run forever). */
#define KP_NUM_MAX 1e6
/* Steps per mm and speeds: 1 .. 10^4 steps/mm (80-400 is usual), speeds
 * from 0.01 mm/s: a metre at that takes a day, and no more steps than
 * 10^7 per metre are ever counted. */
#define KP_STEPS_MAX 1e4
#define KP_SPEED_MIN 0.01

/* The range of key k's value. */
static void num_range(const key_def *k, double *lo, double *hi)
{
    if (k->lo != 0 || k->hi != 0) {
        *lo = k->lo;
        *hi = k->hi;
        return;
    }
    *lo = k->kind == K_REAL ? -KP_NUM_MAX : 0.0;
    *hi = KP_NUM_MAX;
}

#define F(m) offsetof(kp_config, m)
static const key_def keys[] = {
    {"x.steps_per_mm", K_POS, F(steps_per_mm[0]), 0, "steps per mm of the X axis", 1.0, KP_STEPS_MAX},
    {"x.max_rate", K_POS, F(max_rate[0]), 0, "maximum X speed, mm/s", KP_SPEED_MIN, KP_NUM_MAX},
    {"x.max_accel", K_POS, F(max_accel[0]), 0, "maximum X acceleration, mm/s^2", KP_SPEED_MIN, KP_NUM_MAX},
    {"x.invert_dir", K_BOOL, F(invert_dir[0]), 0, "reverse the X direction line", 0, 0},
    {"y.steps_per_mm", K_POS, F(steps_per_mm[1]), 0, "steps per mm of the Y axis", 1.0, KP_STEPS_MAX},
    {"y.max_rate", K_POS, F(max_rate[1]), 0, "maximum Y speed, mm/s", KP_SPEED_MIN, KP_NUM_MAX},
    {"y.max_accel", K_POS, F(max_accel[1]), 0, "maximum Y acceleration, mm/s^2", KP_SPEED_MIN, KP_NUM_MAX},
    {"y.invert_dir", K_BOOL, F(invert_dir[1]), 0, "reverse the Y direction line", 0, 0},
    {"motion.draw_speed", K_POS, F(draw_speed), 0, "pen-down speed, mm/s", KP_SPEED_MIN, KP_NUM_MAX},
    {"motion.draw_accel", K_POS, F(draw_accel), 0, "pen-down acceleration, mm/s^2", KP_SPEED_MIN, KP_NUM_MAX},
    {"motion.travel_speed", K_POS, F(travel_speed), 0, "pen-up speed, mm/s", KP_SPEED_MIN, KP_NUM_MAX},
    {"motion.travel_accel", K_POS, F(travel_accel), 0, "pen-up acceleration, mm/s^2", KP_SPEED_MIN, KP_NUM_MAX},
    {"motion.junction_deviation", K_POS, F(junction_deviation), 0, "corner speed parameter, mm", 0, 0},
    {"motion.arc_tolerance", K_POS, F(arc_tolerance), 0, "chord error of arcs and curves, mm", 0, 0},
    {"motion.lookahead", K_INT, F(lookahead), 0, "planner buffer, blocks (2..4096)", 0, 0},
    {"timing.pulse_us", K_POS, F(pulse_us), 0, "step pulse width, microseconds", 0, 0},
    {"timing.dir_setup_us", K_NONNEG, F(dir_setup_us), 0, "direction set-up before a step, us", 0, 0},
    {"machine.width", K_POS, F(work_width), 0, "work area width, mm", 0, 0},
    {"machine.height", K_POS, F(work_height), 0, "work area height, mm", 0, 0},
    {"machine.origin_x", K_REAL, F(origin_x), 0, "drawing x at the machine origin, mm", 0, 0},
    {"machine.origin_y", K_REAL, F(origin_y), 0, "drawing y at the machine origin, mm", 0, 0},
    {"pins.chip", K_STR, F(chip), sizeof(((kp_config *)0)->chip), "GPIO chip name or path", 0, 0},
    {"pins.x_step", K_LINE, F(step[0]), 0, "X step line", 0, 0},
    {"pins.x_dir", K_LINE, F(dir[0]), 0, "X direction line", 0, 0},
    {"pins.y_step", K_LINE, F(step[1]), 0, "Y step line", 0, 0},
    {"pins.y_dir", K_LINE, F(dir[1]), 0, "Y direction line", 0, 0},
    {"pins.enable", K_LINE, F(enable), 0, "motor enable line", 0, 0},
    {"pins.estop", K_LINE, F(estop), 0, "e-stop input", 0, 0},
    {"pins.x_limit", K_LINE, F(limit[0]), 0, "X limit switch input", 0, 0},
    {"pins.y_limit", K_LINE, F(limit[1]), 0, "Y limit switch input", 0, 0},
    {"pins.pen", K_LINE, F(pen_line), 0, "pen solenoid/relay line", 0, 0},
    {"pen.type", K_PEN, F(pen_type), 0, "none, servo or gpio", 0, 0},
    {"pen.pwm_sysfs", K_STR, F(pwm_sysfs), sizeof(((kp_config *)0)->pwm_sysfs), "PWM sysfs root", 0, 0},
    {"pen.pwm_chip", K_INT, F(pwm_chip), 0, "pwmchipN", 0, 0},
    {"pen.pwm_channel", K_INT, F(pwm_channel), 0, "PWM channel on the chip", 0, 0},
    {"pen.period_us", K_POS, F(pwm_period_us), 0, "servo PWM period, us", 0, 0},
    {"pen.up_us", K_POS, F(pen_up_us), 0, "servo pulse for pen up, us", 0, 0},
    {"pen.down_us", K_POS, F(pen_down_us), 0, "servo pulse for pen down, us", 0, 0},
    {"pen.settle_ms", K_NONNEG, F(pen_settle_ms), 0, "wait after a pen move, ms", 0, 0},
    {"homing.enabled", K_BOOL, F(homing), 0, "home to the limit switches before a plot", 0, 0},
    {"homing.speed", K_POS, F(homing_speed), 0, "homing speed, mm/s", KP_SPEED_MIN, KP_NUM_MAX},
    {"homing.pulloff", K_NONNEG, F(homing_pulloff), 0, "back-off after a switch closes, mm", 0, 0},
    {"sim.start_x", K_REAL, F(sim_start[0]), 0, "simulated machine x at start, mm", 0, 0},
    {"sim.start_y", K_REAL, F(sim_start[1]), 0, "simulated machine y at start, mm", 0, 0},
    {"sim.estop_at", K_REAL, F(sim_estop_at), 0, "simulated e-stop press time, s (< 0: never)", 0, 0},
};
#undef F

static int parse_bool(const char *v, int *out)
{
    if (!strcmp(v, "true") || !strcmp(v, "yes") || !strcmp(v, "on") || !strcmp(v, "1")) {
        *out = 1;
        return 0;
    }
    if (!strcmp(v, "false") || !strcmp(v, "no") || !strcmp(v, "off") || !strcmp(v, "0")) {
        *out = 0;
        return 0;
    }
    return -1;
}

static int parse_double(const char *v, double *out)
{
    char *end;
    errno = 0;
    *out = strtod(v, &end);
    return (end == v || *end || errno || !isfinite(*out)) ? -1 : 0;
}

/* "name", "17", "name active_low", "none" */
static int parse_line(const char *v, kp_line_ref *r, kp_error *err, const char *key)
{
    char buf[128], *word, *save = NULL;
    int first = 1;
    kp_line_ref out;
    memset(&out, 0, sizeof out);
    out.offset = -2;
    snprintf(buf, sizeof buf, "%s", v);
    for (word = strtok_r(buf, " \t", &save); word; word = strtok_r(NULL, " \t", &save)) {
        if (first) {
            char *end;
            long off;
            first = 0;
            if (!strcmp(word, "none"))
                continue;
            off = strtol(word, &end, 10);
            if (*end == 0 && end != word) {
                if (off < 0 || off > 1023) {
                    kp_fail(err, "%s: line offset %ld out of range 0..1023", key, off);
                    return -1;
                }
                out.offset = (int)off;
            } else {
                if (strlen(word) >= sizeof out.name) {
                    kp_fail(err, "%s: line name '%s' is longer than 63 characters", key, word);
                    return -1;
                }
                snprintf(out.name, sizeof out.name, "%s", word);
                out.offset = -1;
            }
        } else if (!strcmp(word, "active_low")) {
            out.active_low = 1;
        } else if (!strcmp(word, "active_high")) {
            out.active_low = 0;
        } else {
            kp_fail(err, "%s: unknown line flag '%s' (active_low or active_high)", key, word);
            return -1;
        }
    }
    if (first) {
        kp_fail(err, "%s: empty value (a line name, an offset, or none)", key);
        return -1;
    }
    *r = out;
    return 0;
}

int kp_config_set(kp_config *cfg, const char *key, const char *value, kp_error *err)
{
    size_t i;
    char *base = (char *)cfg;
    for (i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        const key_def *k = &keys[i];
        if (strcmp(k->key, key))
            continue;
        switch (k->kind) {
        case K_POS:
        case K_NONNEG:
        case K_REAL: {
            double d;
            if (parse_double(value, &d)) {
                kp_fail(err, "%s: '%s' is not a number (%s)", key, value, k->help);
                return -1;
            }
            if ((k->kind == K_POS && !(d > 0)) || (k->kind == K_NONNEG && d < 0)) {
                kp_fail(err, "%s: must be %s, got %s (%s)", key,
                        k->kind == K_POS ? "> 0" : ">= 0", value, k->help);
                return -1;
            }
            {
                double lo, hi;
                num_range(k, &lo, &hi);
                if (d < lo || d > hi) {
                    kp_fail(err, "%s: %s is outside %g..%g (%s)", key, value, lo, hi, k->help);
                    return -1;
                }
            }
            memcpy(base + k->off, &d, sizeof d);
            return 0;
        }
        case K_INT: {
            char *end;
            long l = strtol(value, &end, 10);
            int iv;
            if (end == value || *end || l < 0 || l > 4096) {
                kp_fail(err, "%s: '%s' is not an integer in 0..4096 (%s)", key, value, k->help);
                return -1;
            }
            iv = (int)l;
            memcpy(base + k->off, &iv, sizeof iv);
            return 0;
        }
        case K_BOOL: {
            int b;
            if (parse_bool(value, &b)) {
                kp_fail(err, "%s: '%s' is not true or false", key, value);
                return -1;
            }
            memcpy(base + k->off, &b, sizeof b);
            return 0;
        }
        case K_STR:
            if (strlen(value) >= k->size || !*value) {
                kp_fail(err, "%s: must be 1..%zu characters", key, k->size - 1);
                return -1;
            }
            snprintf(base + k->off, k->size, "%s", value);
            return 0;
        case K_LINE: {
            kp_line_ref r;
            if (parse_line(value, &r, err, key))
                return -1;
            memcpy(base + k->off, &r, sizeof r);
            return 0;
        }
        case K_PEN: {
            int t;
            if (!strcmp(value, "none"))
                t = KP_PEN_NONE;
            else if (!strcmp(value, "servo"))
                t = KP_PEN_SERVO;
            else if (!strcmp(value, "gpio"))
                t = KP_PEN_GPIO;
            else {
                kp_fail(err, "%s: '%s' is not none, servo or gpio", key, value);
                return -1;
            }
            memcpy(base + k->off, &t, sizeof t);
            return 0;
        }
        }
    }
    kp_fail(err, "%s: unknown key (see docs/plotter.md for the configuration reference)", key);
    return -1;
}

static char *trim(char *s)
{
    char *e;
    while (isspace((unsigned char)*s))
        s++;
    e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = 0;
    return s;
}

int kp_config_load(kp_config *cfg, const char *path, kp_error *err)
{
    FILE *f = fopen(path, "r");
    char line[512], section[64] = "";
    int lineno = 0;
    kp_config work = *cfg;
    if (!f) {
        kp_fail(err, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    while (fgets(line, sizeof line, f)) {
        char *s, *eq, key[160];
        lineno++;
        if (!strchr(line, '\n') && !feof(f)) {
            kp_fail(err, "%s:%d: line longer than %zu characters", path, lineno, sizeof line - 2);
            fclose(f);
            return -1;
        }
        s = strchr(line, '#');
        if (s)
            *s = 0;
        s = trim(line);
        if (!*s)
            continue;
        if (*s == '[') {
            char *close = strchr(s, ']');
            if (!close || close[1] || close - s - 1 >= (long)sizeof section || close == s + 1) {
                kp_fail(err, "%s:%d: bad section header '%s'", path, lineno, s);
                fclose(f);
                return -1;
            }
            *close = 0;
            snprintf(section, sizeof section, "%s", trim(s + 1));
            continue;
        }
        eq = strchr(s, '=');
        if (!eq) {
            kp_fail(err, "%s:%d: expected key = value, got '%s'", path, lineno, s);
            fclose(f);
            return -1;
        }
        *eq = 0;
        if (!*section) {
            kp_fail(err, "%s:%d: key '%s' before any [section]", path, lineno, trim(s));
            fclose(f);
            return -1;
        }
        snprintf(key, sizeof key, "%s.%s", section, trim(s));
        if (kp_config_set(&work, key, trim(eq + 1), err)) {
            char inner[sizeof err->msg];
            snprintf(inner, sizeof inner, "%s", err->msg);
            kp_fail(err, "%s:%d: %s", path, lineno, inner);
            fclose(f);
            return -1;
        }
    }
    fclose(f);
    if (kp_config_validate(&work, err)) {
        char inner[sizeof err->msg];
        snprintf(inner, sizeof inner, "%s", err->msg);
        kp_fail(err, "%s: %s", path, inner);
        return -1;
    }
    *cfg = work;
    return 0;
}

static int same_line(const kp_line_ref *a, const kp_line_ref *b)
{
    if (a->offset == -2 || b->offset == -2)
        return 0;
    if (a->offset >= 0 || b->offset >= 0)
        return a->offset == b->offset;
    return !strcmp(a->name, b->name);
}

const char *const kp_pin_keys[KP_PIN_COUNT] = {"pins.x_step", "pins.x_dir",   "pins.y_step",
                                               "pins.y_dir",  "pins.enable",  "pins.estop",
                                               "pins.x_limit", "pins.y_limit", "pins.pen"};

void kp_config_pins(const kp_config *cfg, const kp_line_ref *refs[KP_PIN_COUNT])
{
    refs[0] = &cfg->step[0];
    refs[1] = &cfg->dir[0];
    refs[2] = &cfg->step[1];
    refs[3] = &cfg->dir[1];
    refs[4] = &cfg->enable;
    refs[5] = &cfg->estop;
    refs[6] = &cfg->limit[0];
    refs[7] = &cfg->limit[1];
    refs[8] = &cfg->pen_line;
}

int kp_config_validate(const kp_config *cfg, kp_error *err)
{
    static const char *axis[KP_AXES] = {"x", "y"};
    const kp_line_ref *lines[KP_PIN_COUNT];
    int a, i, j;
    for (a = 0; a < KP_AXES; a++) {
        /* one full step period (high + low) at the maximum rate must fit two pulse widths */
        double rate = cfg->max_rate[a] * cfg->steps_per_mm[a];
        double limit = 1e6 / (2.0 * cfg->pulse_us);
        if (rate > limit) {
            kp_fail(err, "%s.max_rate: %g mm/s at %g steps/mm is %.0f steps/s, more than the "
                    "%.0f steps/s that a %g us pulse allows (timing.pulse_us)", axis[a],
                    cfg->max_rate[a], cfg->steps_per_mm[a], rate, limit, cfg->pulse_us);
            return -1;
        }
        if (rate > 200000.0) {
            kp_fail(err, "%s.max_rate: %.0f steps/s is beyond what a Linux GPIO line can do "
                    "(at most 200000)", axis[a], rate);
            return -1;
        }
    }
    if (cfg->arc_tolerance < KP_MIN_CHORD_TOL) {
        kp_fail(err, "motion.arc_tolerance: %g mm is below %g mm, far finer than any plotter's "
                "step", cfg->arc_tolerance, KP_MIN_CHORD_TOL);
        return -1;
    }
    if (cfg->lookahead < 2) {
        kp_fail(err, "motion.lookahead: must be at least 2 blocks, got %d", cfg->lookahead);
        return -1;
    }
    if (cfg->pen_type == KP_PEN_GPIO && cfg->pen_line.offset == -2) {
        kp_fail(err, "pen.type: gpio needs pins.pen (the solenoid or relay line)");
        return -1;
    }
    if (cfg->pen_type == KP_PEN_SERVO &&
        (cfg->pen_up_us >= cfg->pwm_period_us || cfg->pen_down_us >= cfg->pwm_period_us)) {
        kp_fail(err, "pen.up_us/pen.down_us: a pulse must be shorter than pen.period_us (%g us)",
                cfg->pwm_period_us);
        return -1;
    }
    if (cfg->homing && (cfg->limit[0].offset == -2 || cfg->limit[1].offset == -2)) {
        kp_fail(err, "homing.enabled: homing needs pins.x_limit and pins.y_limit");
        return -1;
    }
    kp_config_pins(cfg, lines);
    for (i = 0; i < 4; i++)
        if (lines[i]->offset == -2) {
            kp_fail(err, "%s: the step and direction lines must be wired (not none)",
                    kp_pin_keys[i]);
            return -1;
        }
    for (i = 0; i < KP_PIN_COUNT; i++)
        for (j = i + 1; j < KP_PIN_COUNT; j++)
            if (same_line(lines[i], lines[j])) {
                kp_fail(err, "%s: same line as %s", kp_pin_keys[j], kp_pin_keys[i]);
                return -1;
            }
    return 0;
}

static void print_line(FILE *out, const kp_line_ref *r)
{
    if (r->offset == -2)
        fputs("none", out);
    else if (r->offset >= 0)
        fprintf(out, "%d", r->offset);
    else
        fputs(r->name, out);
    if (r->offset != -2 && r->active_low)
        fputs(" active_low", out);
}

void kp_config_print(const kp_config *cfg, FILE *out)
{
    static const char *pens[3] = {"none", "servo", "gpio"};
    const char *base = (const char *)cfg;
    char section[32] = "";
    size_t i;
    for (i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        const key_def *k = &keys[i];
        const char *dot = strchr(k->key, '.');
        size_t n = (size_t)(dot - k->key);
        if (strlen(section) != n || strncmp(section, k->key, n)) {
            snprintf(section, sizeof section, "%.*s", (int)n, k->key);
            fprintf(out, "%s[%s]\n", i ? "\n" : "", section);
        }
        fprintf(out, "%s = ", dot + 1);
        switch (k->kind) {
        case K_POS:
        case K_NONNEG:
        case K_REAL: {
            double d;
            memcpy(&d, base + k->off, sizeof d);
            fprintf(out, "%.17g", d);
            break;
        }
        case K_INT:
        case K_BOOL:
        case K_PEN: {
            int v;
            memcpy(&v, base + k->off, sizeof v);
            if (k->kind == K_INT)
                fprintf(out, "%d", v);
            else if (k->kind == K_BOOL)
                fputs(v ? "true" : "false", out);
            else
                fputs(pens[v], out);
            break;
        }
        case K_STR:
            fputs(base + k->off, out);
            break;
        case K_LINE: {
            kp_line_ref r;
            memcpy(&r, base + k->off, sizeof r);
            print_line(out, &r);
            break;
        }
        }
        fprintf(out, "    # %s\n", k->help);
    }
}
