/* B-splines and NURBS: domain, evaluation, derivatives, knot insertion,
 * frames, length, nearest point and the conversion to a chain. */
#include "contract.h"
#include "input.h"

#define NMAX 16
#define CAP (4 * (NMAX + KERF_MAX_DEGREE + 8) * KERF_MAX_DIM)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in in = { data, size };
    double pts[NMAX * KERF_MAX_DIM], w[NMAX], knots[NMAX + 8], out[CAP], q[KERF_MAX_DIM], t, lo = 0, hi = 0;
    uint8_t shape = fuzz_u8(&in);
    size_t degree = 1 + shape % 5, dim = 1 + fuzz_u8(&in) % 3, count = 1 + fuzz_u8(&in) % NMAX, nk, i;
    int periodic = shape & 0x40, rational = shape & 0x20;
    kerf_bspline s;
    kerf_report r = KERF_REPORT_INIT;
    kerf_status st;
    kerf_curve *c = NULL;
    nk = periodic ? count + 1 : count + degree + 1;
    if (nk > NMAX + 8) nk = NMAX + 8;
    if (shape & 0x80) nk = fuzz_u8(&in) % (NMAX + 8) + 1; /* (a wrong knot count, sometimes) */
    for (i = 0; i < NMAX * KERF_MAX_DIM; ++i) pts[i] = fuzz_num(&in);
    for (i = 0; i < NMAX; ++i) w[i] = fuzz_weight(&in);
    knots[0] = fuzz_num(&in);
    for (i = 1; i < NMAX + 8; ++i) {
        uint8_t k = fuzz_u8(&in);
        knots[i] = k < 230 ? knots[i - 1] + (k % 4) * 0.5 : fuzz_num(&in);
    }
    for (i = 0; i < KERF_MAX_DIM; ++i) q[i] = fuzz_num(&in);
    t = fuzz_num(&in);
    s.degree = degree;
    s.dim = dim;
    s.count = count;
    s.points = pts;
    s.weights = rational ? w : NULL;
    s.knot_count = nk;
    s.knots = knots;
    s.periodic = periodic ? 1 : 0;
    st = kerf_bspline_domain(&s, &lo, &hi, &r);
    fuzz_check(st, &r);
    if (st >= 0 && (shape & 1)) t = lo + (hi - lo) * fmod(fabs(t), 1.0);
    fuzz_fill(out, CAP);
    st = kerf_bspline_eval(&s, t, out, &r);
    fuzz_check(st, &r);
    fuzz_untouched(st, out, CAP, &r);
    fuzz_fill(out, CAP);
    st = kerf_bspline_deriv(&s, fuzz_u8(&in) % 4, t, out, &r);
    fuzz_check(st, &r);
    fuzz_untouched(st, out, CAP, &r);
    fuzz_fill(out, CAP);
    st = kerf_bspline_insert_knot(&s, t, 1 + fuzz_u8(&in) % 3, out, rational ? out + CAP / 2 : NULL,
                                  out + CAP / 4, &r);
    fuzz_check(st, &r);
    fuzz_untouched(st, out, CAP, &r);
    fuzz_fill(out, 1);
    st = kerf_bspline_length(&s, lo, hi, 1e-6 + fabs(t) * 1e-4, out, &r);
    fuzz_check(st, &r);
    fuzz_untouched(st, out, 1, &r);
    if (dim <= 3) {
        kerf_frame f;
        st = kerf_bspline_frame(&s, t, &f, &r);
        fuzz_check(st, &r);
    }
    st = kerf_bspline_nearest(&s, q, NULL, NULL, out, &r);
    fuzz_check(st, &r);
    st = kerf_curve_from_bspline(&s, NULL, &c, &r);
    fuzz_check(st, &r);
    fuzz_handle(st, c, &r);
    kerf_curve_free(c);
    return 0;
}
