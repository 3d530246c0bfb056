/* gpio_v1.c - gpio_api.h over libgpiod 1.x (Debian 12's libgpiod-dev 1.6,
 * Raspberry Pi OS bookworm): gpiod_line_bulk for the four motion lines. */
#define _GNU_SOURCE
#include "gpio_api.h"

#include <gpiod.h>

#include <errno.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

struct kp_gpio {
    const kp_config *cfg;
    struct gpiod_chip *chip;
    struct gpiod_line_bulk motion;  /* xstep xdir ystep ydir */
    int motion_low[4];              /* active-low step/dir lines, inverted here */
    int motion_held;
    struct gpiod_line *enable, *pen, *in[KP_GPIO_INPUTS];
};

const char *kp_gpio_version(void)
{
    return gpiod_version_string();
}

static struct gpiod_chip *open_chip(const char *name, kp_error *err)
{
    struct gpiod_chip *chip = gpiod_chip_open_lookup(name);
    if (!chip)
        kp_fail(err, "pins.chip: cannot open GPIO chip '%s': %s", name, strerror(errno));
    return chip;
}

static struct gpiod_line *find_line(struct gpiod_chip *chip, const char *chipname,
                                    const kp_line_ref *r, const char *key, kp_error *err)
{
    struct gpiod_line *l;
    if (r->offset >= 0) {
        if ((unsigned)r->offset >= gpiod_chip_num_lines(chip)) {
            kp_fail(err, "%s: line %d does not exist on %s (%u lines)", key, r->offset, chipname,
                    gpiod_chip_num_lines(chip));
            return NULL;
        }
        l = gpiod_chip_get_line(chip, (unsigned)r->offset);
    } else {
        l = gpiod_chip_find_line(chip, r->name);
    }
    if (!l)
        kp_fail(err, "%s: no line '%s' on %s", key, r->offset >= 0 ? "?" : r->name, chipname);
    return l;
}

static void *busy(const char *key, struct gpiod_line *l, kp_error *err)
{
    const char *c = gpiod_line_consumer(l);
    kp_fail(err, "%s: line %u is held by %s (%s); is another kerf-plot or a daemon running?",
            key, gpiod_line_offset(l), c ? c : "another process", strerror(errno));
    return NULL;
}

void kp_gpio_close(kp_gpio *g)
{
    int i;
    if (!g)
        return;
    if (g->motion_held)
        gpiod_line_release_bulk(&g->motion);
    if (g->enable) {
        gpiod_line_set_value(g->enable, 0);
        gpiod_line_release(g->enable);
    }
    if (g->pen) {
        gpiod_line_set_value(g->pen, 0);
        gpiod_line_release(g->pen);
    }
    for (i = 0; i < KP_GPIO_INPUTS; i++)
        if (g->in[i])
            gpiod_line_release(g->in[i]);
    if (g->chip)
        gpiod_chip_close(g->chip);
    free(g);
}

static void *fail(kp_gpio *g)
{
    kp_gpio_close(g);
    return NULL;
}

kp_gpio *kp_gpio_open(const kp_config *cfg, int state[KP_GPIO_INPUTS], kp_error *err)
{
    const kp_line_ref *refs[KP_PIN_COUNT];
    int i, zero[4];
    kp_gpio *g = calloc(1, sizeof *g);
    if (!g) {
        kp_fail(err, "out of memory");
        return NULL;
    }
    g->cfg = cfg;
    kp_config_pins(cfg, refs);
    g->chip = open_chip(cfg->chip, err);
    if (!g->chip)
        return fail(g);
    gpiod_line_bulk_init(&g->motion);
    for (i = 0; i < 4; i++) {
        struct gpiod_line *l = find_line(g->chip, cfg->chip, refs[i], kp_pin_keys[i], err);
        if (!l)
            return fail(g);
        gpiod_line_bulk_add(&g->motion, l);
        g->motion_low[i] = refs[i]->active_low;
        zero[i] = refs[i]->active_low;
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
        busy(kp_pin_keys[culprit], gpiod_line_bulk_get_line(&g->motion, (unsigned)culprit), err);
        return fail(g);
    }
    g->motion_held = 1;
    for (i = 4; i < KP_PIN_COUNT; i++) {
        const kp_line_ref *r = refs[i];
        struct gpiod_line *l;
        int flags = r->active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0, rc;
        if (r->offset == -2 || (i == 8 && cfg->pen_type != KP_PEN_GPIO))
            continue;
        l = find_line(g->chip, cfg->chip, r, kp_pin_keys[i], err);
        if (!l)
            return fail(g);
        if (i == 4 || i == 8)
            rc = gpiod_line_request_output_flags(l, KP_CONSUMER, flags, 0);
        else
            rc = gpiod_line_request_both_edges_events_flags(l, KP_CONSUMER, flags);
        if (rc) {
            busy(kp_pin_keys[i], l, err);
            return fail(g);
        }
        if (i == 4)
            g->enable = l;
        else if (i == 8)
            g->pen = l;
        else {
            int v = gpiod_line_get_value(l);
            g->in[i - 5] = l;
            if (v < 0) {
                kp_fail(err, "%s: reading the line failed: %s", kp_pin_keys[i], strerror(errno));
                return fail(g);
            }
            state[i - 5] = v;
        }
    }
    return g;
}

int kp_gpio_set_motion(kp_gpio *g, const int levels[4])
{
    int v[4], i;
    for (i = 0; i < 4; i++)
        v[i] = levels[i] != g->motion_low[i];
    return gpiod_line_set_value_bulk(&g->motion, v);
}

int kp_gpio_set_enable(kp_gpio *g, int on)
{
    return g->enable ? gpiod_line_set_value(g->enable, on) : 0;
}

int kp_gpio_set_pen(kp_gpio *g, int down)
{
    return g->pen ? gpiod_line_set_value(g->pen, down) : 0;
}

int kp_gpio_poll(kp_gpio *g, int timeout_ms, int state[KP_GPIO_INPUTS])
{
    struct pollfd fds[KP_GPIO_INPUTS];
    int idx[KP_GPIO_INPUTS], n = 0, i, got = 0;
    for (i = 0; i < KP_GPIO_INPUTS; i++)
        if (g->in[i]) {
            fds[n].fd = gpiod_line_event_get_fd(g->in[i]);
            fds[n].events = POLLIN;
            fds[n].revents = 0;
            idx[n++] = i;
        }
    if (!n) {
        if (timeout_ms > 0) {
            struct timespec ts = {timeout_ms / 1000, (long)(timeout_ms % 1000) * 1000000L};
            nanosleep(&ts, NULL);
        }
        return 0;
    }
    if (poll(fds, (nfds_t)n, timeout_ms) <= 0)
        return 0;
    for (i = 0; i < n; i++) {
        if (fds[i].revents & (POLLERR | POLLHUP | POLLNVAL)) {
            /* an input that can no longer report (line or chip gone) fails safe: active */
            state[idx[i]] = 1;
            got = 1;
            continue;
        }
        if (fds[i].revents & POLLIN) {
            struct gpiod_line_event ev;
            if (gpiod_line_event_read(g->in[idx[i]], &ev) == 0) {
                state[idx[i]] = ev.event_type == GPIOD_LINE_EVENT_RISING_EDGE;
                got = 1;
            }
        }
    }
    return got;
}


struct kp_gpio_probe {
    struct gpiod_line *line;
};

/* kp_gpio_chip is the library's chip itself, opaque to backend_gpiod.c */
static struct gpiod_chip *native(kp_gpio_chip *c)
{
    return (struct gpiod_chip *)(void *)c;
}

kp_gpio_chip *kp_gpio_chip_open(const char *name, kp_error *err)
{
    return (kp_gpio_chip *)(void *)open_chip(name, err);
}

void kp_gpio_chip_close(kp_gpio_chip *c)
{
    if (c)
        gpiod_chip_close(native(c));
}

void kp_gpio_chip_describe(kp_gpio_chip *c, FILE *out)
{
    fprintf(out, "chip %s (%s), %u lines, libgpiod %s\n", gpiod_chip_name(native(c)),
            gpiod_chip_label(native(c)), gpiod_chip_num_lines(native(c)), gpiod_version_string());
}

int kp_gpio_line_info(kp_gpio_chip *c, const kp_line_ref *r, kp_gpio_info *info)
{
    kp_error miss;
    struct gpiod_line *l = find_line(native(c), "", r, "", &miss);
    const char *name, *cons;
    if (!l)
        return -1;
    name = gpiod_line_name(l);
    cons = gpiod_line_consumer(l);
    info->offset = gpiod_line_offset(l);
    snprintf(info->name, sizeof info->name, "%s", name ? name : "");
    snprintf(info->consumer, sizeof info->consumer, "%s", cons ? cons : "");
    info->output = gpiod_line_direction(l) == GPIOD_LINE_DIRECTION_OUTPUT;
    info->used = gpiod_line_is_used(l);
    return 0;
}

kp_gpio_probe *kp_gpio_probe_open(kp_gpio_chip *c, unsigned offset, int output, int pin,
                                  kp_error *err)
{
    struct gpiod_line *l = gpiod_chip_get_line(native(c), offset);
    kp_gpio_probe *p;
    if (!l) {
        kp_fail(err, "%s: line %u does not exist on the chip", kp_pin_keys[pin], offset);
        return NULL;
    }
    if (output ? gpiod_line_request_output(l, KP_CONSUMER, 0)
               : gpiod_line_request_input(l, KP_CONSUMER))
        return busy(kp_pin_keys[pin], l, err);
    p = calloc(1, sizeof *p);
    if (!p) {
        gpiod_line_release(l);
        kp_fail(err, "out of memory");
        return NULL;
    }
    p->line = l;
    return p;
}

int kp_gpio_probe_get(kp_gpio_probe *p)
{
    return gpiod_line_get_value(p->line);
}

int kp_gpio_probe_set(kp_gpio_probe *p, int value)
{
    return gpiod_line_set_value(p->line, value);
}

void kp_gpio_probe_close(kp_gpio_probe *p)
{
    if (!p)
        return;
    gpiod_line_release(p->line);
    free(p);
}
