/* Offsets: a chain's offset (every method), and regions of closed and open
 * chains offset and trimmed, with joins, caps, outlines and fills. */
#include "contract.h"
#include "input.h"

#define MAXLOOP 3

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in in = { data, size };
    double store[MAXLOOP][FUZZ_CHAIN_STORE];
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
        kerf_curve *c = fuzz_chain(&in, !(flags & (1 << k)) , store[k]);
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
