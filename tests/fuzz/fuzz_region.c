/* Regions: closed chains filled the way SVG fills paths (nonzero and
 * even-odd, chains grouped into paths, wrong path numbers and rules
 * sometimes), the region of nested loops, and the loops' areas. */
#include "contract.h"
#include "input.h"

#define MAXLOOP 4

static void check_region(kerf_status made, kerf_region *reg, kerf_report *rp)
{
    kerf_report r = KERF_REPORT_INIT;
    kerf_status st;
    size_t i, n = kerf_region_loop_count(reg);
    double area;
    fuzz_check(made, rp);
    fuzz_handle(made, reg, rp);
    for (i = 0; i < n; ++i) {
        if (kerf_region_loop(reg, i) == NULL) fuzz_fail("a loop below the count is NULL", made, rp);
        FUZZ_CALL(&area, 1, kerf_region_loop_area(reg, i, &area, &r));
    }
    if (reg && kerf_region_loop(reg, n) != NULL) fuzz_fail("a loop past the count", made, rp);
    kerf_region_free(reg);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in in = { data, size };
    double store[MAXLOOP][FUZZ_CHAIN_STORE];
    kerf_curve *loops[MAXLOOP] = { NULL };
    kerf_fill fills[MAXLOOP];
    size_t nl = 1 + fuzz_u8(&in) % MAXLOOP, k, m = 0;
    uint8_t flags = fuzz_u8(&in);
    double tol = flags & 0x80 ? fuzz_num(&in) : 1e-9;
    kerf_report r = KERF_REPORT_INIT;
    kerf_status st;
    kerf_region *reg = NULL;
    for (k = 0; k < nl; ++k) {
        uint8_t f = fuzz_u8(&in);
        kerf_curve *c = fuzz_chain(&in, !(f & 0x80), store[k]);
        if (!c) continue;
        fills[m].path = f & 0x40 ? (uint32_t)(f % 8) : (uint32_t)((f % 2) * m / 2);
        fills[m].rule = f & 0x20 ? (int32_t)(f % 3) : (int32_t)((fills[m].path + (flags & 1)) % 2);
        loops[m++] = c;
    }
    if (m == 0) return 0;
    st = kerf_region_from_fills(m, (const kerf_curve *const *)loops, fills, tol, NULL, &reg, &r);
    check_region(st, reg, &r);
    reg = NULL;
    st = kerf_region_from_curves(m, (const kerf_curve *const *)loops, tol, NULL, &reg, &r);
    check_region(st, reg, &r);
    for (k = 0; k < m; ++k) kerf_curve_free(loops[k]);
    return 0;
}
