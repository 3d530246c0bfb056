/* Bezier patches and B-spline surfaces: evaluation, derivatives, splitting,
 * degree elevation, frames of the surface and of its exact offset, the
 * curvature range and the ridges; a B-spline surface's evaluation, knot
 * insertion and its patches.  (The offset approximations and meshes are
 * fuzz_surface's.) */
#include "contract.h"
#include "input.h"

#define NP 6 /* control points per direction of the B-spline surface, at most */
#define CAP (4 * (KERF_MAX_DEGREE + 2) * 8 * KERF_MAX_DIM)

static void read_patch(fuzz_in *in, kerf_patch *p, double *pts, double *w)
{
    uint8_t shape = fuzz_u8(in);
    size_t du = shape & 0x80 ? fuzz_u8(in) % 34 : 1 + shape % 3, dv = 1 + (shape >> 2) % 3, i, n;
    p->degree_u = du;
    p->degree_v = dv;
    p->dim = shape & 0x20 ? 1 + fuzz_u8(in) % 5 : 3;
    n = (du + 1) * (dv + 1);
    for (i = 0; i < n * p->dim && i < (KERF_MAX_DEGREE + 2) * 4 * KERF_MAX_DIM; ++i) pts[i] = fuzz_num(in);
    for (i = 0; i < n && i < (KERF_MAX_DEGREE + 2) * 4; ++i) w[i] = fuzz_weight(in);
    p->points = pts;
    p->weights = shape & 0x40 ? w : NULL;
}

static void patch_calls(fuzz_in *in, const kerf_patch *p, double *out)
{
    kerf_report r = KERF_REPORT_INIT;
    kerf_status st;
    kerf_surface_frame f;
    kerf_ridge_point ridge[64];
    size_t count = 0;
    double u = fuzz_num(in), v = fuzz_num(in), d = fuzz_num(in), lo[4];
    int rational = p->weights != NULL;
    size_t half = CAP / 2;
    FUZZ_CALL(out, CAP, kerf_patch_eval(p, u, v, out, &r));
    FUZZ_CALL(out, CAP, kerf_patch_deriv(p, u, v, out, &r));
    FUZZ_CALL(out, CAP, kerf_patch_split(p, fuzz_u8(in) % 3, u, out, rational ? out + half / 2 : NULL, out + half,
                                         rational ? out + half + half / 2 : NULL, &r));
    FUZZ_CALL(out, CAP, kerf_patch_elevate(p, fuzz_u8(in) % 3, fuzz_u8(in) % 3, out, rational ? out + half : NULL, &r));
    st = kerf_patch_frame(p, u, v, &f, &r);
    fuzz_check(st, &r);
    st = kerf_patch_offset_frame(p, d, u, v, &f, &r);
    fuzz_check(st, &r);
    if (p->degree_u > 3 || p->degree_v > 3) return; /* the range samples 33 x 33 frames */
    FUZZ_CALL(lo, 4, kerf_patch_curvature_range(p, lo, lo + 1, lo + 2, lo + 3, &r));
    st = kerf_patch_ridges(p, d, 1 + fuzz_u8(in) % 12, ridge, 64, &count, &r);
    fuzz_check(st, &r);
}

static void surface_calls(fuzz_in *in, double *out)
{
    double pts[NP * NP * 3], w[NP * NP], ku[NP + 8], kv[NP + 8];
    kerf_bspline_surface s;
    kerf_report r = KERF_REPORT_INIT;
    kerf_status st;
    size_t i, cu = 0, cv = 0;
    uint8_t shape = fuzz_u8(in);
    double u, v;
    s.degree_u = 1 + shape % 3;
    s.degree_v = 1 + (shape >> 2) % 3;
    s.count_u = s.degree_u + 1 + fuzz_u8(in) % (NP - s.degree_u);
    s.count_v = s.degree_v + 1 + fuzz_u8(in) % (NP - s.degree_v);
    s.dim = 3;
    for (i = 0; i < NP * NP * 3; ++i) pts[i] = fuzz_num(in);
    for (i = 0; i < NP * NP; ++i) w[i] = fuzz_weight(in);
    ku[0] = kv[0] = 0.0;
    for (i = 1; i < NP + 8; ++i) {
        uint8_t a = fuzz_u8(in), b = fuzz_u8(in);
        ku[i] = a < 240 ? ku[i - 1] + (a % 3) * 0.5 : fuzz_num(in);
        kv[i] = b < 240 ? kv[i - 1] + (b % 3) * 0.5 : fuzz_num(in);
    }
    s.points = pts;
    s.weights = shape & 0x40 ? w : NULL;
    s.knots_u = ku;
    s.knots_v = kv;
    u = fuzz_num(in);
    v = fuzz_num(in);
    FUZZ_CALL(out, CAP, kerf_bspline_surface_eval(&s, u, v, out, &r));
    FUZZ_CALL(out, CAP, kerf_bspline_surface_insert_knot(&s, shape >> 7, u, 1 + fuzz_u8(in) % 3, out,
                                                         s.weights ? out + CAP / 2 : NULL, out + CAP - 32, &r));
    st = kerf_bspline_surface_patch_count(&s, &cu, &cv, &r);
    fuzz_check(st, &r);
    if (st >= 0 && cu * cv * (s.degree_u + 1) * (s.degree_v + 1) * 3 <= CAP / 2 && cu + cv + 2 <= 64)
        FUZZ_CALL(out, CAP, kerf_bspline_surface_to_patches(&s, out, s.weights ? out + CAP / 2 : NULL,
                                                            out + CAP - 128, out + CAP - 64, &r));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static double out[CAP];
    double pts[(KERF_MAX_DEGREE + 2) * 4 * KERF_MAX_DIM], w[(KERF_MAX_DEGREE + 2) * 4];
    fuzz_in in = { data, size };
    kerf_patch p;
    if (fuzz_u8(&in) & 1) {
        surface_calls(&in, out);
        return 0;
    }
    read_patch(&in, &p, pts, w);
    patch_calls(&in, &p, out);
    return 0;
}
