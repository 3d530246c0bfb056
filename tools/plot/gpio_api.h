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

#endif
