/* Offsets: a chain's offset (every method), and regions of closed and open
 * chains offset and trimmed, with joins, caps, outlines and fills. */
#include "contract.h"

#define MAXSEG 6
#define MAXLOOP 3

/* A chain of up to MAXSEG segments of degree 1..3 whose consecutive ends
 * meet; closed ones end at their start. */
static kerf_curve *chain(fuzz_in *in, int closed, double *store)
{
    kerf_bezier segs[MAXSEG];
    size_t n = 1 + fuzz_u8(in) % MAXSEG, k, i;
    double x = fuzz_num(in), y = fuzz_num(in), x0 = x, y0 = y;
    kerf_curve *c = NULL;
    for (k = 0; k < n; ++k) {
        double *p = store + k * 8, *w = store + MAXSEG * 8 + k * 4;
        uint8_t shape = fuzz_u8(in);
        size_t deg = 1 + shape % 3;
        p[0] = x;
        p[1] = y;
        for (i = 1; i <= deg; ++i) {
            p[2 * i] = fuzz_num(in);
            p[2 * i + 1] = fuzz_num(in);
        }
        if (closed && k + 1 == n) {
            p[2 * deg] = x0;
            p[2 * deg + 1] = y0;
        }
        for (i = 0; i <= deg; ++i) w[i] = fuzz_weight(in);
        x = p[2 * deg];
        y = p[2 * deg + 1];
        segs[k].degree = deg;
        segs[k].dim = 2;
        segs[k].points = p;
        segs[k].weights = shape & 0x40 ? w : NULL;
    }
    if (kerf_curve_from_beziers(n, segs, closed, NULL, &c, NULL) != KERF_OK) return NULL;
    return c;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in in = { data, size };
    double store[MAXLOOP][MAXSEG * 12];
    kerf_curve *loops[MAXLOOP] = { NULL };
    size_t nl = 1 + fuzz_u8(&in) % MAXLOOP, k, m = 0;
    uint8_t flags = fuzz_u8(&in);
    double d = fuzz_num(&in), tol = 1e-3 + fabs(fuzz_num(&in)) * 1e-2;
    kerf_report r = KERF_REPORT_INIT;
    kerf_status st;
    kerf_region *reg = NULL, *out = NULL;
    kerf_curve *off = NULL;
    kerf_offset_options oo = KERF_OFFSET_OPTIONS_INIT;
    kerf_trim_options to = KERF_TRIM_OPTIONS_INIT;
    if (flags & 0x80) tol = fuzz_num(&in); /* any tolerance, sometimes */
    for (k = 0; k < nl; ++k) {
        kerf_curve *c = chain(&in, !(flags & (1 << k)) , store[k]);
        if (c) loops[m++] = c;
    }
    if (m == 0) return 0;
    oo.method = (int32_t)(fuzz_u8(&in) % 12);
    oo.max_segments = 2000;
    st = kerf_curve_offset(loops[0], d, tol, &oo, NULL, &off, &r);
    fuzz_check(st, &r);
    fuzz_handle(st, off, &r);
    kerf_curve_free(off);
    st = kerf_region_from_curves(m, (const kerf_curve *const *)loops, 1e-9, NULL, &reg, &r);
    fuzz_check(st, &r);
    fuzz_handle(st, reg, &r);
    if (reg) {
        to.join = (int32_t)(fuzz_u8(&in) % 3);
        to.outline = flags & 0x10 ? 1 : 0;
        to.cap = (int32_t)(fuzz_u8(&in) % 3);
        to.fillet = flags & 0x20 ? fabs(fuzz_num(&in)) : 0.0;
        st = kerf_region_offset(reg, d, tol, &to, NULL, &out, &r);
        fuzz_check(st, &r);
        fuzz_handle(st, out, &r);
        kerf_region_free(out);
        kerf_region_free(reg);
    }
    for (k = 0; k < m; ++k) kerf_curve_free(loops[k]);
    return 0;
}
