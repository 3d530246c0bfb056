/*
 * gpio_api.h - the line operations kerf-plot's GPIO backend needs, one
 * implementation per libgpiod API: gpio_v1.c (libgpiod 1.x: Debian 12,
 * Raspberry Pi OS bookworm) and gpio_v2.c (libgpiod 2.x), chosen at build
 * time.  backend_gpiod.c builds the timing and the safety rules on top.
 */
#ifndef KERF_PLOT_GPIO_API_H
#define KERF_PLOT_GPIO_API_H

#include "plot.h"

#define KP_CONSUMER "kerf-plot"

enum { KP_GPIO_ESTOP, KP_GPIO_XLIM, KP_GPIO_YLIM, KP_GPIO_INPUTS };

typedef struct kp_gpio kp_gpio;

/* Request every configured line: the four step/dir lines as one request,
 * outputs low; enable output "off"; pen output up (gpio pen only); the
 * inputs with edge events.  state[] receives the inputs' logical levels.
 * On error nothing stays requested and err names the key. */
kp_gpio *kp_gpio_open(const kp_config *cfg, int state[KP_GPIO_INPUTS], kp_error *err);
/* Logical levels of xstep xdir ystep ydir, in one call (one ioctl). */
int kp_gpio_set_motion(kp_gpio *g, const int levels[4]);
int kp_gpio_set_enable(kp_gpio *g, int on);
int kp_gpio_set_pen(kp_gpio *g, int down);
/* Wait up to timeout_ms for input edge events and apply them to state[]
 * (1 = active).  Returns 1 when an event was read, 0 on timeout or signal. */
int kp_gpio_poll(kp_gpio *g, int timeout_ms, int state[KP_GPIO_INPUTS]);
/* Enable off, then release every line and close the chip; NULL is ignored. */
void kp_gpio_close(kp_gpio *g);
/* The API's version string (libgpiod's). */
const char *kp_gpio_version(void);

/* For the `pins` command (backend_gpiod.c): a chip opened to list and test
 * single lines, what it says about a line, and one line requested alone. */
typedef struct kp_gpio_chip kp_gpio_chip;
typedef struct kp_gpio_probe kp_gpio_probe;
typedef struct kp_gpio_info {
    unsigned offset;
    char name[64];          /* "" when the line has none */
    char consumer[64];      /* "" when unknown */
    int output, used;
} kp_gpio_info;
/* Open the chip; on failure err says "pins.chip: cannot open ...". */
kp_gpio_chip *kp_gpio_chip_open(const char *name, kp_error *err);
void kp_gpio_chip_close(kp_gpio_chip *c);
/* One line: "chip NAME (LABEL), N lines, libgpiod VERSION". */
void kp_gpio_chip_describe(kp_gpio_chip *c, FILE *out);
/* The line a reference names; -1 when the chip has none such. */
int kp_gpio_line_info(kp_gpio_chip *c, const kp_line_ref *r, kp_gpio_info *info);
/* Request one line as an output (low) or an input; on refusal err names
 * kp_pin_keys[pin] and the holder. */
kp_gpio_probe *kp_gpio_probe_open(kp_gpio_chip *c, unsigned offset, int output, int pin,
                                  kp_error *err);
int kp_gpio_probe_get(kp_gpio_probe *p);
int kp_gpio_probe_set(kp_gpio_probe *p, int value);
void kp_gpio_probe_close(kp_gpio_probe *p);

#endif
