/* The measures of a Bezier segment: arc length (adaptive Gauss-Legendre),
 * the nearest point (the roots of a degree 2n - 1 polynomial) and the
 * Frenet frame.  Apart from fuzz_bezier because one call here costs as
 * much as a hundred there; the segment is read as fuzz_bezier reads it. */
#include "contract.h"
#include "input.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in in = { data, size };
    double pts[(KERF_MAX_DEGREE + 2) * KERF_MAX_DIM], w[KERF_MAX_DEGREE + 2], out[2 + KERF_MAX_DIM], pre[3],
        q[KERF_MAX_DIM];
    kerf_bezier b;
    kerf_report r = KERF_REPORT_INIT;
    kerf_status st;
    size_t i;
    double t;
    fuzz_read_bezier(&in, &b, pts, w, pre, 3);
    t = pre[0];
    for (i = 0; i < KERF_MAX_DIM; ++i) q[i] = fuzz_num(&in);
    FUZZ_CALL(out, 1, kerf_bezier_length(&b, fmin(fabs(t), 1.0), 1.0, fabs(pre[2]) * 1e-3, out, &r));
    FUZZ_CALL(out, 2 + KERF_MAX_DIM, kerf_bezier_nearest(&b, q, out, out + 1, out + 1 + KERF_MAX_DIM, &r));
    if (b.dim <= 3) {
        kerf_frame f;
        st = kerf_bezier_frame(&b, t, &f, &r);
        fuzz_check(st, &r);
    }
    return 0;
}
