/* Offset surfaces of a bicubic-or-lower patch in 3-D: both approximation
 * methods and their independent error, the self-intersection tracer, and
 * the trimmed and untrimmed meshes (of the patch, and of a two-patch
 * surface: cut across its patches and zipped).  Sizes are kept small (levels <= 2,
 * grids <= 8, refinement <= 2) so that one input runs in milliseconds; the
 * code paths are the full-size ones. */
#include <string.h>

#include "contract.h"
#include "input.h"

/* A mesh function's result against the contract; the mesh freed. */
static void check_mesh(kerf_status st, kerf_mesh *m, kerf_report *r)
{
    size_t i;
    fuzz_check(st, r);
    fuzz_handle(st, m, r);
    if (m) {
        kerf_mesh_data md;
        st = kerf_mesh_get(m, &md, r);
        fuzz_check(st, r);
        for (i = 0; st >= 0 && i < md.triangle_count * 3; ++i)
            if (md.triangles[i] >= md.vertex_count) fuzz_fail("a triangle names a vertex past the end", st, r);
        kerf_mesh_free(m);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in in = { data, size };
    double pts[16 * 3], w[16], err = FUZZ_SENTINEL;
    uint8_t shape = fuzz_u8(&in), knobs = fuzz_u8(&in);
    double d = fuzz_num(&in), tol = 1e-3 + fabs(fuzz_num(&in)) * 1e-2, step = fuzz_num(&in);
    size_t i, count = 0;
    kerf_patch p;
    kerf_surface_approx_options ao = KERF_SURFACE_APPROX_OPTIONS_INIT;
    kerf_mesh_options mo = KERF_MESH_OPTIONS_INIT;
    kerf_surface *s = NULL;
    kerf_mesh *m = NULL;
    kerf_selfx_point sx[128];
    kerf_report r = KERF_REPORT_INIT;
    kerf_status st;
    memset(pts, 0, sizeof pts); /* (the two-patch net may read past the patch's) */
    p.degree_u = 1 + shape % 3;
    p.degree_v = 1 + (shape >> 2) % 3;
    p.dim = 3;
    for (i = 0; i < (p.degree_u + 1) * (p.degree_v + 1) * 3; ++i) pts[i] = fuzz_num(&in);
    for (i = 0; i < 16; ++i) w[i] = fuzz_weight(&in);
    p.points = pts;
    p.weights = shape & 0x40 ? w : NULL;
    if (shape & 0x80) tol = fuzz_num(&in); /* any tolerance, sometimes */
    ao.method = knobs & 1;
    ao.max_level = (knobs >> 1) % 3;
    ao.samples = 1 + (knobs >> 3) % 4;
    st = kerf_patch_offset_approx(&p, d, tol, &ao, NULL, &s, &r);
    fuzz_check(st, &r);
    fuzz_handle(st, s, &r);
    if (s) {
        kerf_bspline_surface view;
        st = kerf_surface_view(s, &view, &r);
        fuzz_check(st, &r);
        if (st >= 0) {
            FUZZ_CALL(&err, 1, kerf_patch_offset_error(&p, d, &view, ao.samples, &err, &r));
        }
        kerf_surface_free(s);
    }
    st = kerf_patch_offset_self_intersect(&p, d, step, sx, 128, &count, &r);
    fuzz_check(st, &r);
    mo.trim = knobs & 0x20 ? 1 : 0;
    mo.refine = (knobs >> 6) % 3;
    mo.grid = 1 + fuzz_u8(&in) % 8;
    st = kerf_patch_offset_mesh(&p, d, tol, &mo, NULL, &m, &r);
    check_mesh(st, m, &r);
    if (knobs & 0x10) {
        /* two patches along u (a knot at 1/2 of multiplicity du: C0), cut
         * against each other and zipped */
        static const double ku1[] = { 0, 0, 0.5, 1, 1 }, ku2[] = { 0, 0, 0, 0.5, 0.5, 1, 1, 1 }, kv[] = { 0, 0, 1, 1 };
        kerf_bspline_surface b;
        b.degree_u = 1 + shape % 2;
        b.degree_v = 1;
        b.count_u = 2 * b.degree_u + 1;
        b.count_v = 2;
        b.dim = 3;
        b.points = pts;
        b.weights = shape & 0x40 ? w : NULL;
        b.knots_u = b.degree_u == 1 ? ku1 : ku2;
        b.knots_v = kv;
        mo.grid = 1 + mo.grid % 4;
        m = NULL;
        st = kerf_bspline_surface_offset_mesh(&b, d, tol, &mo, NULL, &m, &r);
        check_mesh(st, m, &r);
    }
    return 0;
}
