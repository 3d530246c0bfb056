/* gpio_v2.c - gpio_api.h over libgpiod 2.x: one line request for the four
 * motion lines (gpiod_line_request_set_values is one ioctl), one for the
 * enable and pen outputs, one with edge detection for the inputs. */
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
    struct gpiod_line_request *motion, *outs, *ins;
    unsigned motion_off[4];
    unsigned enable_off, pen_off;
    int have_enable, have_pen;
    unsigned in_off[KP_GPIO_INPUTS];
    int have_in[KP_GPIO_INPUTS];
    struct gpiod_edge_event_buffer *events;
};

const char *kp_gpio_version(void)
{
    return gpiod_api_version();
}

static struct gpiod_chip *open_chip(const char *name, kp_error *err)
{
    char path[128];
    struct gpiod_chip *chip;
    if (name[0] == '/') {
        chip = gpiod_chip_open(name);
    } else {
        snprintf(path, sizeof path, "/dev/%s", name);
        chip = gpiod_chip_open(path);
    }
    if (!chip)
        kp_fail(err, "pins.chip: cannot open GPIO chip '%s': %s", name, strerror(errno));
    return chip;
}

static size_t num_lines(struct gpiod_chip *chip)
{
    struct gpiod_chip_info *info = gpiod_chip_get_info(chip);
    size_t n = info ? gpiod_chip_info_get_num_lines(info) : 0;
    gpiod_chip_info_free(info);
    return n;
}

static int find_line(struct gpiod_chip *chip, const char *chipname, const kp_line_ref *r,
                     const char *key, unsigned *off, kp_error *err)
{
    if (r->offset >= 0) {
        size_t n = num_lines(chip);
        if ((size_t)r->offset >= n) {
            kp_fail(err, "%s: line %d does not exist on %s (%zu lines)", key, r->offset, chipname, n);
            return -1;
        }
        *off = (unsigned)r->offset;
        return 0;
    } else {
        int o = gpiod_chip_get_line_offset_from_name(chip, r->name);
        if (o < 0) {
            kp_fail(err, "%s: no line '%s' on %s", key, r->name, chipname);
            return -1;
        }
        *off = (unsigned)o;
        return 0;
    }
}

/* after a refused request: name the first of the lines someone holds */
static void busy(struct gpiod_chip *chip, const unsigned *off, const int *keys, int n,
                 kp_error *err)
{
    int i, saved = errno;
    for (i = 0; i < n; i++) {
        struct gpiod_line_info *info = gpiod_chip_get_line_info(chip, off[i]);
        if (info && gpiod_line_info_is_used(info)) {
            const char *c = gpiod_line_info_get_consumer(info);
            kp_fail(err, "%s: line %u is held by %s (%s); is another kerf-plot or a daemon "
                    "running?", kp_pin_keys[keys[i]], off[i], c && *c ? c : "another process",
                    strerror(saved));
            gpiod_line_info_free(info);
            return;
        }
        gpiod_line_info_free(info);
    }
    kp_fail(err, "%s: requesting the line failed: %s", kp_pin_keys[keys[0]], strerror(saved));
}

/* one request of n lines with the same direction; per-line active-low */
static struct gpiod_line_request *request(struct gpiod_chip *chip, const unsigned *off,
                                          const int *low, int n, int output, kp_error *err,
                                          const int *keys)
{
    struct gpiod_request_config *rc = gpiod_request_config_new();
    struct gpiod_line_config *lc = gpiod_line_config_new();
    struct gpiod_line_request *req = NULL;
    int i, ok = rc && lc;
    gpiod_request_config_set_consumer(rc, KP_CONSUMER);
    for (i = 0; ok && i < n; i++) {
        struct gpiod_line_settings *s = gpiod_line_settings_new();
        ok = s != NULL;
        if (ok) {
            gpiod_line_settings_set_direction(s, output ? GPIOD_LINE_DIRECTION_OUTPUT
                                                        : GPIOD_LINE_DIRECTION_INPUT);
            gpiod_line_settings_set_active_low(s, low[i] != 0);
            if (output)
                gpiod_line_settings_set_output_value(s, GPIOD_LINE_VALUE_INACTIVE);
            else
                gpiod_line_settings_set_edge_detection(s, GPIOD_LINE_EDGE_BOTH);
            ok = gpiod_line_config_add_line_settings(lc, &off[i], 1, s) == 0;
            gpiod_line_settings_free(s);
        }
    }
    if (ok) {
        req = gpiod_chip_request_lines(chip, rc, lc);
        if (!req)
            busy(chip, off, keys, n, err);
    } else {
        kp_fail(err, "out of memory configuring the lines");
    }
    gpiod_line_config_free(lc);
    gpiod_request_config_free(rc);
    return req;
}

void kp_gpio_close(kp_gpio *g)
{
    if (!g)
        return;
    if (g->outs) {
        if (g->have_enable)
            gpiod_line_request_set_value(g->outs, g->enable_off, GPIOD_LINE_VALUE_INACTIVE);
        if (g->have_pen)
            gpiod_line_request_set_value(g->outs, g->pen_off, GPIOD_LINE_VALUE_INACTIVE);
        gpiod_line_request_release(g->outs);
    }
    if (g->motion)
        gpiod_line_request_release(g->motion);
    if (g->ins)
        gpiod_line_request_release(g->ins);
    gpiod_edge_event_buffer_free(g->events);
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
    unsigned off[4];
    int low[4], keys[4], i, n;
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
    for (i = 0; i < 4; i++) {
        if (find_line(g->chip, cfg->chip, refs[i], kp_pin_keys[i], &g->motion_off[i], err))
            return fail(g);
        low[i] = refs[i]->active_low;
        keys[i] = i;
    }
    g->motion = request(g->chip, g->motion_off, low, 4, 1, err, keys);
    if (!g->motion)
        return fail(g);
    /* enable and pen: one output request */
    n = 0;
    if (refs[4]->offset != -2) {
        if (find_line(g->chip, cfg->chip, refs[4], kp_pin_keys[4], &g->enable_off, err))
            return fail(g);
        off[n] = g->enable_off;
        low[n] = refs[4]->active_low;
        keys[n++] = 4;
        g->have_enable = 1;
    }
    if (cfg->pen_type == KP_PEN_GPIO) {
        if (find_line(g->chip, cfg->chip, refs[8], kp_pin_keys[8], &g->pen_off, err))
            return fail(g);
        off[n] = g->pen_off;
        low[n] = refs[8]->active_low;
        keys[n++] = 8;
        g->have_pen = 1;
    }
    if (n && !(g->outs = request(g->chip, off, low, n, 1, err, keys)))
        return fail(g);
    /* inputs with edge events */
    n = 0;
    for (i = 0; i < KP_GPIO_INPUTS; i++) {
        if (refs[5 + i]->offset == -2)
            continue;
        if (find_line(g->chip, cfg->chip, refs[5 + i], kp_pin_keys[5 + i], &g->in_off[i], err))
            return fail(g);
        g->have_in[i] = 1;
        off[n] = g->in_off[i];
        low[n] = refs[5 + i]->active_low;
        keys[n++] = 5 + i;
    }
    if (n) {
        if (!(g->ins = request(g->chip, off, low, n, 0, err, keys)))
            return fail(g);
        g->events = gpiod_edge_event_buffer_new(16);
        if (!g->events) {
            kp_fail(err, "out of memory for the edge event buffer");
            return fail(g);
        }
        for (i = 0; i < KP_GPIO_INPUTS; i++)
            if (g->have_in[i]) {
                enum gpiod_line_value v = gpiod_line_request_get_value(g->ins, g->in_off[i]);
                if (v == GPIOD_LINE_VALUE_ERROR) {
                    kp_fail(err, "%s: reading the line failed: %s", kp_pin_keys[5 + i],
                            strerror(errno));
                    return fail(g);
                }
                state[i] = v == GPIOD_LINE_VALUE_ACTIVE;
            }
    }
    return g;
}

int kp_gpio_set_motion(kp_gpio *g, const int levels[4])
{
    enum gpiod_line_value v[4];
    int i;
    for (i = 0; i < 4; i++)
        v[i] = levels[i] ? GPIOD_LINE_VALUE_ACTIVE : GPIOD_LINE_VALUE_INACTIVE;
    return gpiod_line_request_set_values(g->motion, v);
}

int kp_gpio_set_enable(kp_gpio *g, int on)
{
    if (!g->have_enable)
        return 0;
    return gpiod_line_request_set_value(g->outs, g->enable_off,
                                        on ? GPIOD_LINE_VALUE_ACTIVE : GPIOD_LINE_VALUE_INACTIVE);
}

int kp_gpio_set_pen(kp_gpio *g, int down)
{
    if (!g->have_pen)
        return 0;
    return gpiod_line_request_set_value(g->outs, g->pen_off,
                                        down ? GPIOD_LINE_VALUE_ACTIVE : GPIOD_LINE_VALUE_INACTIVE);
}

int kp_gpio_poll(kp_gpio *g, int timeout_ms, int state[KP_GPIO_INPUTS])
{
    struct pollfd fd;
    int n, k, i, got = 0;
    if (!g->ins) {
        if (timeout_ms > 0) {
            struct timespec ts = {timeout_ms / 1000, (long)(timeout_ms % 1000) * 1000000L};
            nanosleep(&ts, NULL);
        }
        return 0;
    }
    fd.fd = gpiod_line_request_get_fd(g->ins);
    fd.events = POLLIN;
    fd.revents = 0;
    if (poll(&fd, 1, timeout_ms) <= 0)
        return 0;
    if (fd.revents & (POLLERR | POLLHUP | POLLNVAL)) {
        /* the inputs can no longer report (chip gone): fail safe, all active */
        for (i = 0; i < KP_GPIO_INPUTS; i++)
            if (g->have_in[i])
                state[i] = 1;
        return 1;
    }
    if (!(fd.revents & POLLIN))
        return 0;
    n = gpiod_line_request_read_edge_events(g->ins, g->events, 16);
    for (k = 0; k < n; k++) {
        struct gpiod_edge_event *ev = gpiod_edge_event_buffer_get_event(g->events, (unsigned long)k);
        unsigned off = gpiod_edge_event_get_line_offset(ev);
        for (i = 0; i < KP_GPIO_INPUTS; i++)
            if (g->have_in[i] && g->in_off[i] == off) {
                state[i] = gpiod_edge_event_get_event_type(ev) == GPIOD_EDGE_EVENT_RISING_EDGE;
                got = 1;
            }
    }
    return got;
}


struct kp_gpio_probe {
    struct gpiod_line_request *req;
    unsigned offset;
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
    struct gpiod_chip_info *ci = gpiod_chip_get_info(native(c));
    fprintf(out, "chip %s (%s), %zu lines, libgpiod %s\n", ci ? gpiod_chip_info_get_name(ci) : "?",
            ci ? gpiod_chip_info_get_label(ci) : "?", ci ? gpiod_chip_info_get_num_lines(ci) : 0,
            gpiod_api_version());
    gpiod_chip_info_free(ci);
}

int kp_gpio_line_info(kp_gpio_chip *c, const kp_line_ref *r, kp_gpio_info *info)
{
    kp_error miss;
    unsigned off;
    struct gpiod_line_info *li;
    const char *name, *cons;
    if (find_line(native(c), "", r, "", &off, &miss) || !(li = gpiod_chip_get_line_info(native(c), off)))
        return -1;
    name = gpiod_line_info_get_name(li);
    cons = gpiod_line_info_get_consumer(li);
    info->offset = off;
    snprintf(info->name, sizeof info->name, "%s", name ? name : "");
    snprintf(info->consumer, sizeof info->consumer, "%s", cons ? cons : "");
    info->output = gpiod_line_info_get_direction(li) == GPIOD_LINE_DIRECTION_OUTPUT;
    info->used = gpiod_line_info_is_used(li);
    gpiod_line_info_free(li);
    return 0;
}

kp_gpio_probe *kp_gpio_probe_open(kp_gpio_chip *c, unsigned offset, int output, int pin,
                                  kp_error *err)
{
    int low = 0;
    kp_gpio_probe *p = calloc(1, sizeof *p);
    if (!p) {
        kp_fail(err, "out of memory");
        return NULL;
    }
    p->offset = offset;
    p->req = request(native(c), &offset, &low, 1, output, err, &pin);
    if (!p->req) {
        free(p);
        return NULL;
    }
    return p;
}

int kp_gpio_probe_get(kp_gpio_probe *p)
{
    return (int)gpiod_line_request_get_value(p->req, p->offset);
}

int kp_gpio_probe_set(kp_gpio_probe *p, int value)
{
    return gpiod_line_request_set_value(p->req, p->offset,
                                        value ? GPIOD_LINE_VALUE_ACTIVE : GPIOD_LINE_VALUE_INACTIVE);
}

void kp_gpio_probe_close(kp_gpio_probe *p)
{
    if (!p)
        return;
    gpiod_line_request_release(p->req);
    free(p);
}
