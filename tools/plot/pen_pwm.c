/* pen_pwm.c - a servo pen through the kernel's PWM sysfs interface
 * (pwmchipN/export, pwmM/period, duty_cycle, enable).  libgpiod cannot make
 * hardware PWM and a bit-banged servo pulse jitters, so kerf-plot never
 * drives a servo from a GPIO line. */
#define _POSIX_C_SOURCE 200809L
#include "plot.h"

#include <errno.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

static int put(const char *path, const char *value, kp_error *err)
{
    FILE *f = fopen(path, "w");
    int bad;
    if (!f) {
        kp_fail(err, "pen: cannot open %s: %s", path, strerror(errno));
        return -1;
    }
    bad = fputs(value, f) < 0;
    bad |= fclose(f) != 0;
    if (bad) {
        kp_fail(err, "pen: writing '%s' to %s failed: %s", value, path, strerror(errno));
        return -1;
    }
    return 0;
}

static void chan_path(const kp_config *cfg, const char *file, char *out, size_t n)
{
    snprintf(out, n, "%s/pwmchip%d/pwm%d%s%s", cfg->pwm_sysfs, cfg->pwm_chip, cfg->pwm_channel,
             file ? "/" : "", file ? file : "");
}

int kp_pwm_pen_open(const kp_config *cfg, kp_error *err)
{
    char p[512], v[32];
    struct stat sb;
    chan_path(cfg, NULL, p, sizeof p);
    if (stat(p, &sb)) {
        char ex[400];
        int tries;
        snprintf(ex, sizeof ex, "%s/pwmchip%d/export", cfg->pwm_sysfs, cfg->pwm_chip);
        snprintf(v, sizeof v, "%d", cfg->pwm_channel);
        if (put(ex, v, err))
            return -1;
        /* udev may take a moment to make the new channel writable */
        for (tries = 0; tries < 50 && stat(p, &sb); tries++) {
            struct timespec ms10 = {0, 10000000};
            nanosleep(&ms10, NULL);
        }
    }
    snprintf(v, sizeof v, "%.0f", cfg->pwm_period_us * 1e3);
    chan_path(cfg, "period", p, sizeof p);
    if (put(p, v, err))
        return -1;
    if (kp_pwm_pen_set(cfg, 0, err))
        return -1;
    chan_path(cfg, "enable", p, sizeof p);
    return put(p, "1", err);
}

int kp_pwm_pen_set(const kp_config *cfg, int down, kp_error *err)
{
    char p[512], v[32];
    chan_path(cfg, "duty_cycle", p, sizeof p);
    snprintf(v, sizeof v, "%.0f", (down ? cfg->pen_down_us : cfg->pen_up_us) * 1e3);
    return put(p, v, err);
}

void kp_pwm_pen_close(const kp_config *cfg)
{
    char p[512];
    kp_error ignore;
    chan_path(cfg, "enable", p, sizeof p);
    put(p, "0", &ignore);
}
