/* Bezier segments: evaluation, derivatives, splitting, boxes, length,
 * nearest point and frames, on segments read from the fuzzer's bytes. */
#include "contract.h"

#define CAP (2 * (KERF_MAX_DEGREE + 8) * KERF_MAX_DIM)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in in = { data, size };
    double pts[(KERF_MAX_DEGREE + 2) * KERF_MAX_DIM], w[KERF_MAX_DEGREE + 2], out[CAP], out2[CAP];
    uint8_t shape = fuzz_u8(&in);
    size_t degree = shape & 0x80 ? fuzz_u8(&in) % 34 : shape % 8, dim = 1 + (fuzz_u8(&in) % 5), i;
    int rational = shape & 0x40;
    double t = fuzz_num(&in), t2 = fuzz_num(&in), tol = fabs(fuzz_num(&in)) * 1e-3, q[KERF_MAX_DIM];
    kerf_bezier b;
    kerf_report r = KERF_REPORT_INIT;
    kerf_status st;
    if (dim > KERF_MAX_DIM && (shape & 1)) dim = 2;
    for (i = 0; i < (KERF_MAX_DEGREE + 2) * KERF_MAX_DIM; ++i) pts[i] = i < (degree + 1) * dim ? fuzz_num(&in) : 0.0;
    for (i = 0; i < KERF_MAX_DEGREE + 2; ++i) w[i] = fuzz_weight(&in);
    for (i = 0; i < KERF_MAX_DIM; ++i) q[i] = fuzz_num(&in);
    b.degree = degree;
    b.dim = dim;
    b.points = pts;
    b.weights = rational ? w : NULL;
    if (degree > KERF_MAX_DEGREE || dim > KERF_MAX_DIM) {
        fuzz_fill(out, CAP);
        st = kerf_bezier_eval(&b, t, out, &r);
        fuzz_check(st, &r);
        if (st >= 0) fuzz_fail("an invalid segment was evaluated", st, &r);
        fuzz_untouched(st, out, CAP, &r);
        return 0;
    }
    fuzz_fill(out, CAP);
    st = kerf_bezier_eval(&b, t, out, &r);
    fuzz_check(st, &r);
    fuzz_untouched(st, out, CAP, &r);
    {
        double ts[3] = { t, t2, 0.5 };
        fuzz_fill(out, CAP);
        st = kerf_bezier_eval_many(&b, 3, ts, out, &r);
        fuzz_check(st, &r);
        fuzz_untouched(st, out, CAP, &r);
    }
    fuzz_fill(out, CAP);
    st = kerf_bezier_deriv(&b, fuzz_u8(&in) % 4, t, out, &r);
    fuzz_check(st, &r);
    fuzz_untouched(st, out, CAP, &r);
    fuzz_fill(out, CAP);
    fuzz_fill(out2, CAP);
    st = kerf_bezier_split(&b, t, out, rational ? out + CAP / 2 : NULL, out2, rational ? out2 + CAP / 2 : NULL, &r);
    fuzz_check(st, &r);
    fuzz_untouched(st, out, CAP, &r);
    fuzz_untouched(st, out2, CAP, &r);
    fuzz_fill(out, CAP);
    st = kerf_bezier_subsegment(&b, t, t2, out, rational ? out + CAP / 2 : NULL, &r);
    fuzz_check(st, &r);
    fuzz_untouched(st, out, CAP, &r);
    fuzz_fill(out, CAP);
    st = kerf_bezier_bbox(&b, out, out + KERF_MAX_DIM, &r);
    fuzz_check(st, &r);
    fuzz_untouched(st, out, CAP, &r);
    fuzz_fill(out, CAP);
    st = kerf_bezier_elevate(&b, fuzz_u8(&in) % 4, out, rational ? out + CAP / 2 : NULL, &r);
    fuzz_check(st, &r);
    fuzz_untouched(st, out, CAP, &r);
    fuzz_fill(out, 1);
    st = kerf_bezier_length(&b, fmin(fabs(t), 1.0), 1.0, tol, out, &r);
    fuzz_check(st, &r);
    fuzz_untouched(st, out, 1, &r);
    fuzz_fill(out, 3);
    st = kerf_bezier_nearest(&b, q, out, out + 1, out + 1 + KERF_MAX_DIM, &r);
    fuzz_check(st, &r);
    if (dim <= 3) {
        kerf_frame f;
        st = kerf_bezier_frame(&b, t, &f, &r);
        fuzz_check(st, &r);
    }
    return 0;
}
