/* planner.c - grbl-style look-ahead planner: straight blocks in steps,
 * junction-deviation corner speeds, backward and forward passes over a ring
 * buffer whose last block always ends at rest (docs/algorithms/motion-planning.md). */
#include "plot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* cos(theta) beyond which a junction counts as straight or as a full reversal */
#define KP_JUNCTION_COS_LIMIT 0.999999

double kp_junction_speed(const double u1[KP_AXES], const double u2[KP_AXES], double delta,
                         const double max_accel[KP_AXES], double limit_accel)
{
    double cos_theta = 0, j[KP_AXES], jn = 0, a = limit_accel, sin_half;
    int i;
    for (i = 0; i < KP_AXES; i++)
        cos_theta -= u1[i] * u2[i];
    if (cos_theta > KP_JUNCTION_COS_LIMIT)
        return 0.0; /* reversal: stop */
    if (cos_theta < -KP_JUNCTION_COS_LIMIT)
        return INFINITY; /* straight on */
    for (i = 0; i < KP_AXES; i++) {
        j[i] = u2[i] - u1[i];
        jn += j[i] * j[i];
    }
    jn = sqrt(jn);
    for (i = 0; i < KP_AXES; i++) {
        double c = fabs(j[i]) / jn;
        if (c > 1e-12 && max_accel[i] / c < a)
            a = max_accel[i] / c;
    }
    sin_half = sqrt(0.5 * (1.0 - cos_theta));
    return sqrt(a * delta * sin_half / (1.0 - sin_half));
}

int kp_planner_init(kp_planner *pl, const kp_config *cfg, kp_error *err)
{
    memset(pl, 0, sizeof *pl);
    pl->cfg = cfg;
    pl->cap = (size_t)cfg->lookahead;
    pl->buf = calloc(pl->cap, sizeof *pl->buf);
    if (!pl->buf) {
        kp_fail(err, "out of memory for a %zu-block planner", pl->cap);
        return -1;
    }
    return 0;
}

void kp_planner_free(kp_planner *pl)
{
    free(pl->buf);
    pl->buf = NULL;
}

static kp_block *at(kp_planner *pl, size_t i)
{
    return &pl->buf[(pl->head + i) % pl->cap];
}

/* Replan after a new block, incrementally (grbl's planner_recalculate): the
 * blocks up to pl->planned are optimal already -- adding blocks can only
 * raise what the backward pass allows, and a block at its largest entry, or
 * whose entry the forward pass holds to what its predecessor can reach,
 * cannot change again -- so the backward pass runs from the newest block
 * (exit 0) down to just after it, the forward pass from it, and the
 * planned mark moves on to the last block proved optimal.  Each block is
 * passed over O(1) times amortised, whatever the look-ahead: the full
 * replanning cost O(look-ahead) per block (docs/algorithms/motion-planning.md). */
static void recompute(kp_planner *pl)
{
    size_t n = pl->count, p = pl->planned, i;
    double next_entry = 0.0;
    for (i = n; i-- > p + 1;) {
        kp_block *b = at(pl, i);
        b->exit = next_entry;
        if (b->entry != b->max_entry) {
            double v = sqrt(next_entry * next_entry + 2.0 * b->accel * b->mm);
            b->entry = v < b->max_entry ? v : b->max_entry;
        }
        next_entry = b->entry;
    }
    for (i = p; i + 1 < n; i++) {
        kp_block *b = at(pl, i), *c = at(pl, i + 1);
        double v = sqrt(b->entry * b->entry + 2.0 * b->accel * b->mm);
        if (c->entry > v) {
            c->entry = v;
            pl->planned = i + 1; /* held by its predecessor: optimal */
        }
        if (c->entry == c->max_entry)
            pl->planned = i + 1; /* at its largest: optimal */
        b->exit = c->entry;
    }
    if (n)
        at(pl, n - 1)->exit = 0.0;
}

int kp_planner_push(kp_planner *pl, const double target_mm[KP_AXES], int pen_down)
{
    const kp_config *cfg = pl->cfg;
    kp_block b;
    double len2 = 0, d[KP_AXES];
    int a;
    if (pl->count == pl->cap)
        return 1;
    memset(&b, 0, sizeof b);
    for (a = 0; a < KP_AXES; a++) {
        int64_t t = (int64_t)llround(target_mm[a] * cfg->steps_per_mm[a]);
        b.steps[a] = t - pl->pos[a];
        d[a] = (double)b.steps[a] / cfg->steps_per_mm[a];
        len2 += d[a] * d[a];
    }
    if (b.steps[0] == 0 && b.steps[1] == 0)
        return 0;
    b.mm = sqrt(len2);
    b.pen_down = pen_down;
    b.nominal = pen_down ? cfg->draw_speed : cfg->travel_speed;
    b.accel = pen_down ? cfg->draw_accel : cfg->travel_accel;
    for (a = 0; a < KP_AXES; a++) {
        double c;
        b.unit[a] = d[a] / b.mm;
        c = fabs(b.unit[a]);
        if (c > 0) {
            if (cfg->max_rate[a] / c < b.nominal)
                b.nominal = cfg->max_rate[a] / c;
            if (cfg->max_accel[a] / c < b.accel)
                b.accel = cfg->max_accel[a] / c;
        }
    }
    b.junction_limit = 0.0;
    b.max_entry = 0.0;
    b.joined = pl->have_prev;
    if (pl->have_prev) {
        double lim = pen_down ? cfg->draw_accel : cfg->travel_accel;
        b.junction_limit = kp_junction_speed(pl->prev_unit, b.unit, cfg->junction_deviation,
                                             cfg->max_accel, lim);
        b.max_entry = b.junction_limit;
        if (b.nominal < b.max_entry)
            b.max_entry = b.nominal;
        if (pl->prev_nominal < b.max_entry)
            b.max_entry = pl->prev_nominal;
    }
    b.index = pl->next_index++;
    for (a = 0; a < KP_AXES; a++) {
        pl->pos[a] += b.steps[a];
        pl->prev_unit[a] = b.unit[a];
    }
    pl->prev_nominal = b.nominal;
    pl->have_prev = 1;
    *at(pl, pl->count) = b;
    pl->count++;
    recompute(pl);
    return 0;
}

void kp_planner_stop(kp_planner *pl)
{
    pl->have_prev = 0;
}

int kp_planner_pop(kp_planner *pl, kp_block *out)
{
    if (!pl->count)
        return 0;
    *out = pl->buf[pl->head];
    pl->head = (pl->head + 1) % pl->cap;
    pl->count--;
    /* the new oldest block starts at the exit speed just handed out (it is
     * planned: its entry never changes again); an empty buffer means that
     * block ended at rest */
    if (pl->planned > 0)
        pl->planned--;
    if (!pl->count)
        pl->have_prev = 0;
    return 1;
}
