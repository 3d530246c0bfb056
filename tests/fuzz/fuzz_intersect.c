/* Intersections of two planar segments, and a chain's self-intersections. */
#include "contract.h"
#include "input.h"

#define CAP 64

static void segment(fuzz_in *in, kerf_bezier *b, double *pts, double *w)
{
    size_t i;
    uint8_t shape = fuzz_u8(in);
    b->degree = 1 + shape % 5;
    b->dim = 2;
    for (i = 0; i <= b->degree; ++i) {
        pts[2 * i] = fuzz_num(in);
        pts[2 * i + 1] = fuzz_num(in);
        w[i] = fuzz_weight(in);
    }
    b->points = pts;
    b->weights = shape & 0x40 ? w : NULL;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in in = { data, size };
    double pa[12], wa[6], pb[12], wb[6], tol = 1e-9 + fabs(fuzz_num(&in)) * 1e-3;
    kerf_bezier a, b, segs[2];
    kerf_intersection hits[CAP];
    size_t n = 7777;
    kerf_report r = KERF_REPORT_INIT;
    kerf_status st;
    kerf_curve *c = NULL;
    segment(&in, &a, pa, wa);
    segment(&in, &b, pb, wb);
    st = kerf_bezier_intersect(&a, &b, tol, NULL, hits, CAP, &n, &r);
    fuzz_check(st, &r);
    if (st == KERF_ERR_BUFFER && r.index <= CAP) fuzz_fail("a buffer error below the capacity", st, &r);
    segs[0] = a;
    segs[1] = b;
    st = kerf_curve_from_beziers(2, segs, fuzz_u8(&in) & 1, NULL, &c, &r);
    fuzz_check(st, &r);
    fuzz_handle(st, c, &r);
    if (c) {
        st = kerf_curve_self_intersect(c, tol, NULL, hits, CAP, &n, &r);
        fuzz_check(st, &r);
        kerf_curve_free(c);
    }
    return 0;
}
