/* Bezier segments: evaluation, derivatives, the hodograph, splitting,
 * boxes, degree elevation and reduction, and the Bernstein basis, on
 * segments read from the fuzzer's bytes (the measures, length and nearest
 * point, are fuzz_measure's: they cost a hundred times more per call). */
#include "contract.h"
#include "input.h"

#define CAP (2 * (KERF_MAX_DEGREE + 8) * KERF_MAX_DIM)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in in = { data, size };
    double pts[(KERF_MAX_DEGREE + 2) * KERF_MAX_DIM], w[KERF_MAX_DEGREE + 2], out[CAP], out2[CAP], pre[3];
    kerf_bezier b;
    kerf_report r = KERF_REPORT_INIT;
    kerf_status st;
    int rational = fuzz_read_bezier(&in, &b, pts, w, pre, 3) & 0x40;
    double t = pre[0], t2 = pre[1], ts[3];
    if (b.degree > KERF_MAX_DEGREE || b.dim > KERF_MAX_DIM) {
        FUZZ_CALL(out, CAP, kerf_bezier_eval(&b, t, out, &r));
        if (st >= 0) fuzz_fail("an invalid segment was evaluated", st, &r);
        return 0;
    }
    ts[0] = t;
    ts[1] = t2;
    ts[2] = 0.5;
    FUZZ_CALL(out, CAP, kerf_bezier_eval(&b, t, out, &r));
    FUZZ_CALL(out, CAP, kerf_bezier_eval_many(&b, 3, ts, out, &r));
    FUZZ_CALL(out, CAP, kerf_bezier_deriv(&b, fuzz_u8(&in) % 4, t, out, &r));
    FUZZ_CALL(out, CAP, kerf_bezier_hodograph(&b, out, &r));
    fuzz_fill(out2, CAP);
    FUZZ_CALL(out, CAP, kerf_bezier_split(&b, t, out, rational ? out + CAP / 2 : NULL, out2,
                                          rational ? out2 + CAP / 2 : NULL, &r));
    fuzz_untouched(st, out2, CAP, &r);
    FUZZ_CALL(out, CAP, kerf_bezier_subsegment(&b, t, t2, out, rational ? out + CAP / 2 : NULL, &r));
    FUZZ_CALL(out, CAP, kerf_bezier_bbox(&b, out, out + KERF_MAX_DIM, &r));
    FUZZ_CALL(out, CAP, kerf_bezier_bbox_hull(&b, out, out + KERF_MAX_DIM, &r));
    FUZZ_CALL(out, CAP, kerf_bezier_elevate(&b, fuzz_u8(&in) % 4, out, rational ? out + CAP / 2 : NULL, &r));
    FUZZ_CALL(out, CAP, kerf_bezier_reduce(&b, fuzz_u8(&in) % (b.degree + 2), out, rational ? out + CAP / 2 : NULL, &r));
    FUZZ_CALL(out, CAP, kerf_bernstein_basis(fuzz_u8(&in) % 40, t, out, &r));
    return 0;
}
