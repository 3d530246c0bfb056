/* stepper.c - step generation: a trapezoidal time law per block, the major
 * axis stepped at equal distances along the block, the minor axis by
 * Bresenham, step pulses of the configured width, direction changes the
 * configured set-up time before the next step edge. */
#include "plot.h"

#include <math.h>
#include <string.h>

void kp_stepper_init(kp_stepper *st, const kp_config *cfg)
{
    memset(st, 0, sizeof *st);
    st->cfg = cfg;
    st->t_last_dir = -1.0;
    st->t_fall = -1.0;
}

static unsigned dir_bits(const kp_config *cfg, const kp_block *b, unsigned levels)
{
    unsigned out = levels & ~(unsigned)(KP_L_XDIR | KP_L_YDIR);
    /* a positive move sets the direction line (logical 1) unless inverted */
    int xpos = b->steps[0] > 0, ypos = b->steps[1] > 0;
    if (b->steps[0] == 0)
        out |= levels & KP_L_XDIR;
    else if (xpos != (cfg->invert_dir[0] != 0))
        out |= KP_L_XDIR;
    if (b->steps[1] == 0)
        out |= levels & KP_L_YDIR;
    else if (ypos != (cfg->invert_dir[1] != 0))
        out |= KP_L_YDIR;
    return out;
}

void kp_stepper_load(kp_stepper *st, const kp_block *blk)
{
    double ve = blk->entry, vx = blk->exit, vn = blk->nominal, a = blk->accel, L = blk->mm;
    double sa, sd;
    int64_t ax = blk->steps[0] < 0 ? -blk->steps[0] : blk->steps[0];
    int64_t ay = blk->steps[1] < 0 ? -blk->steps[1] : blk->steps[1];
    st->blk = *blk;
    st->active = 1;
    st->major = ay > ax;
    st->n = st->major ? ay : ax;
    st->k = 0;
    st->acc = 0;
    st->phase = 0;
    st->t0 = st->clock;
    if (ve > vn)
        ve = vn;
    if (vx > vn)
        vx = vn;
    sa = (vn * vn - ve * ve) / (2 * a);
    sd = (vn * vn - vx * vx) / (2 * a);
    st->v_peak = vn;
    if (sa + sd > L) {
        double vp2 = (2 * a * L + ve * ve + vx * vx) / 2;
        double vp = sqrt(vp2);
        if (vp < ve)
            vp = ve;
        if (vp < vx)
            vp = vx;
        st->v_peak = vp;
        sa = (vp * vp - ve * ve) / (2 * a);
        if (sa < 0)
            sa = 0;
        if (sa > L)
            sa = L;
        sd = L - sa;
    }
    st->s_acc = sa;
    st->s_cruise = L - sa - sd;
    if (st->s_cruise < 0)
        st->s_cruise = 0;
    st->blk.entry = ve;
    st->blk.exit = vx;
    st->t_acc = (st->v_peak - ve) / a;
    st->t_cruise = st->s_cruise / st->v_peak;
    st->t_dec = (st->v_peak - vx) / a;
}

double kp_profile_time(const kp_stepper *st, double s)
{
    double ve = st->blk.entry, vp = st->v_peak, a = st->blk.accel, u, disc;
    if (s <= st->s_acc)
        return 2 * s / (ve + sqrt(ve * ve + 2 * a * s));
    if (s <= st->s_acc + st->s_cruise)
        return st->t_acc + (s - st->s_acc) / vp;
    u = s - st->s_acc - st->s_cruise;
    disc = vp * vp - 2 * a * u;
    if (disc < 0)
        disc = 0;
    return st->t_acc + st->t_cruise + 2 * u / (vp + sqrt(disc));
}

static int64_t ns(double t)
{
    return (int64_t)llround(t * 1e9);
}

int kp_stepper_next(kp_stepper *st, kp_edge *edge)
{
    const kp_config *cfg = st->cfg;
    double pw = cfg->pulse_us * 1e-6, setup = cfg->dir_setup_us * 1e-6;
    if (!st->active)
        return 0;
    if (st->phase == 1) { /* falling edge of the pulse just raised */
        st->levels &= ~(unsigned)(KP_L_XSTEP | KP_L_YSTEP);
        edge->t_ns = ns(st->t_fall);
        edge->levels = st->levels;
        st->phase = 0;
        if (st->k == st->n) {
            st->active = 0;
            /* the block ends with its last step; the profile's end is that step's time */
        }
        return 1;
    }
    if (st->k == 0 && st->phase == 0) {
        unsigned want = dir_bits(cfg, &st->blk, st->levels);
        st->phase = 2; /* direction handled */
        if (want != st->levels) {
            double t = st->clock;
            if (st->t_fall > t)
                t = st->t_fall; /* never during a pulse */
            st->levels = want;
            st->t_last_dir = t;
            edge->t_ns = ns(t);
            edge->levels = st->levels;
            return 1;
        }
    }
    {
        double s, t, earliest;
        unsigned bits;
        int64_t m = st->major ? st->blk.steps[0] : st->blk.steps[1];
        int64_t am = m < 0 ? -m : m;
        st->k++;
        s = st->blk.mm * (double)st->k / (double)st->n;
        t = st->t0 + kp_profile_time(st, s);
        earliest = st->t_fall + pw;            /* low time at least one pulse width */
        if (st->t_last_dir + setup > earliest)
            earliest = st->t_last_dir + setup; /* direction set-up */
        if (t < earliest) {
            st->t0 += earliest - t;            /* delay the rest of the block */
            t = earliest;
        }
        bits = st->major ? KP_L_YSTEP : KP_L_XSTEP;
        st->pos[st->major] += st->blk.steps[st->major] > 0 ? 1 : -1;
        st->acc += am;
        if (2 * st->acc >= st->n) {
            int minor = !st->major;
            st->acc -= st->n;
            bits |= minor ? KP_L_YSTEP : KP_L_XSTEP;
            st->pos[minor] += st->blk.steps[minor] > 0 ? 1 : -1;
        }
        st->levels |= bits;
        edge->t_ns = ns(t);
        edge->levels = st->levels;
        st->t_fall = t + pw;
        st->phase = 1;
        if (st->k == st->n)
            st->clock = t;
        return 1;
    }
}

void kp_edge_move(const kp_config *cfg, unsigned before, unsigned after, int64_t pos[KP_AXES])
{
    unsigned rising = after & ~before;
    if (rising & KP_L_XSTEP)
        pos[0] += ((after & KP_L_XDIR) != 0) != (cfg->invert_dir[0] != 0) ? 1 : -1;
    if (rising & KP_L_YSTEP)
        pos[1] += ((after & KP_L_YDIR) != 0) != (cfg->invert_dir[1] != 0) ? 1 : -1;
}

void kp_stepper_wait(kp_stepper *st, double seconds)
{
    if (st->t_fall > st->clock)
        st->clock = st->t_fall;
    st->clock += seconds;
}
