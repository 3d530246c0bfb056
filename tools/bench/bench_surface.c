/*
 * bench_surface - offset surface approximation: control points, achieved
 * error and time of both methods (control-net offset, least squares) at
 * tolerances 1e-3 .. 1e-6 of the patch size, on the paraboloid patch
 * z = (1.75 x^2 + 2 y^2) / 2 over [-1, 1]^2 at d = 0.1 (the case SISL's
 * s1365 is quoted for: 6x4 to 108x114 bicubic coefficients, missing its
 * tolerance by 1.6x to 89x below 1e-2) and on a rational bicubic bump;
 * then trimmed offset meshes of whole B-spline surfaces (the 16-patch NURBS
 * torus below and past its tube radius, a two-patch V whose halves' offsets
 * cross): vertices, triangles, boundary edges left open, time, against the
 * untrimmed mesh's time.  Figures, not a test.
 *
 *     build/tools/bench/kerf_bench_surface
 */
#include <kerf/kerf.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "bench_clock.h"


static void run(const char *name, const kerf_patch *p, double d, double size)
{
    static const double rel[] = { 1e-3, 1e-4, 1e-5, 1e-6 };
    static const char *mname[] = { "net", "lsq" };
    int m, k;
    for (m = 0; m < 2; ++m)
        for (k = 0; k < 4; ++k) {
            kerf_surface_approx_options o = KERF_SURFACE_APPROX_OPTIONS_INIT;
            kerf_surface *s = NULL;
            kerf_report r = KERF_REPORT_INIT;
            kerf_bspline_surface v;
            double t0, t1, tol = rel[k] * size;
            kerf_status st;
            o.method = m;
            o.max_level = m == 0 ? 7 : 8;
            t0 = bench_now();
            st = kerf_patch_offset_approx(p, d, tol, &o, NULL, &s, &r);
            t1 = bench_now();
            if (st < 0 || !s) {
                printf("%-12s %-4s %8.0e  error: %s\n", name, mname[m], rel[k], r.message);
                continue;
            }
            kerf_surface_view(s, &v, NULL);
            printf("%-12s %-4s %8.0e %5zu x %-5zu %9zu %10.3g %8.3f %9lld%s\n", name, mname[m], rel[k], v.count_u,
                   v.count_v, v.count_u * v.count_v, r.residual / tol, t1 - t0, (long long)r.iterations,
                   st == KERF_WARN_TOLERANCE ? "  (max level: tolerance missed, said so)" : "");
            kerf_surface_free(s);
        }
}

/* The boundary edges of a mesh (directed edges without their reverse), by
 * sorting the directed edges. */
static int cmp_u64(const void *a, const void *b)
{
    unsigned long long x = *(const unsigned long long *)a, y = *(const unsigned long long *)b;
    return x < y ? -1 : x > y;
}

static size_t open_edges(const kerf_mesh_data *md)
{
    size_t n = 3 * md->triangle_count, i, open = 0;
    unsigned long long *e = (unsigned long long *)malloc((n ? n : 1) * sizeof *e);
    if (!e) return (size_t)-1;
    for (i = 0; i < n; ++i) {
        unsigned long long a = md->triangles[i], b = md->triangles[i % 3 == 2 ? i - 2 : i + 1];
        e[i] = a << 32 | b;
    }
    qsort(e, n, sizeof *e, cmp_u64);
    for (i = 0; i < n; ++i) {
        unsigned long long r = (e[i] & 0xffffffffULL) << 32 | e[i] >> 32;
        if (!bsearch(&r, e, n, sizeof *e, cmp_u64)) ++open;
    }
    free(e);
    return open;
}

static void mesh_run(const char *name, const kerf_bspline_surface *s, double d, double tol)
{
    kerf_mesh_options o = KERF_MESH_OPTIONS_INIT;
    kerf_mesh *m = NULL, *u = NULL;
    kerf_report r = KERF_REPORT_INIT;
    kerf_mesh_data md;
    double t0, t1, t2;
    kerf_status st;
    o.trim = 0;
    t0 = bench_now();
    st = kerf_bspline_surface_offset_mesh(s, d, tol, &o, NULL, &u, NULL);
    t1 = bench_now();
    if (st >= 0) st = kerf_bspline_surface_offset_mesh(s, d, tol, NULL, NULL, &m, &r);
    t2 = bench_now();
    if (st < 0 || kerf_mesh_get(m, &md, NULL) != KERF_OK) {
        printf("%-10s %6.2f  error: %s\n", name, d, r.message);
    } else {
        printf("%-10s %6.2f %8.0e %8zu %9zu %6zu %9.3f %9.3f\n", name, d, tol, md.vertex_count, md.triangle_count,
               open_edges(&md), t2 - t1, t1 - t0);
    }
    kerf_mesh_free(m);
    kerf_mesh_free(u);
}

static void meshes(void)
{
    double R = 3, rr = 1, h = sqrt(0.5), tp[9][9][3], tw[9][9], vp[7][2][3];
    const double circ[9][3] = { { 1, 0, 1 }, { 1, 1, h }, { 0, 1, 1 }, { -1, 1, h }, { -1, 0, 1 },
                                { -1, -1, h }, { 0, -1, 1 }, { 1, -1, h }, { 1, 0, 1 } };
    static const double tk[12] = { 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4 };
    static const double vku[11] = { 0, 0, 0, 0, 0.5, 0.5, 0.5, 1, 1, 1, 1 }, vkv[4] = { 0, 0, 1, 1 };
    int i, j;
    for (i = 0; i < 9; ++i)
        for (j = 0; j < 9; ++j) {
            double tx = R + rr * circ[j][0];
            tp[i][j][0] = tx * circ[i][0];
            tp[i][j][1] = tx * circ[i][1];
            tp[i][j][2] = rr * circ[j][1];
            tw[i][j] = circ[i][2] * circ[j][2];
        }
    for (i = 0; i < 7; ++i)
        for (j = 0; j < 2; ++j) {
            vp[i][j][0] = -1.0 + i / 3.0;
            vp[i][j][1] = j;
            vp[i][j][2] = fabs(vp[i][j][0]);
        }
    {
        kerf_bspline_surface torus = { 2, 2, 9, 9, 3, &tp[0][0][0], &tw[0][0], tk, tk };
        kerf_bspline_surface vee = { 3, 1, 7, 2, 3, &vp[0][0][0], NULL, vku, vkv };
        printf("\ntrimmed offset meshes of whole surfaces (cut across the patches, creases zipped)\n");
        printf("%-10s %6s %8s %8s %9s %6s %9s %9s\n", "surface", "d", "tol", "vertices", "triangles", "open",
               "time s", "untrimmed");
        mesh_run("torus", &torus, 0.25, 3e-3);
        mesh_run("torus", &torus, 3.5, 3e-3);
        mesh_run("torus", &torus, 3.5, 1e-3);
        mesh_run("torus", &torus, -1.5, 3e-3);
        mesh_run("vee", &vee, 0.3, 1e-3);
        mesh_run("vee", &vee, 0.3, 1e-5);
    }
}

int main(void)
{
    const double lin[3] = { -1, 0, 1 }, sq[3] = { 1, -1, 1 };
    double P[27], B[48], W[16];
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j) {
            P[(i * 3 + j) * 3] = lin[i];
            P[(i * 3 + j) * 3 + 1] = lin[j];
            P[(i * 3 + j) * 3 + 2] = 0.5 * (1.75 * sq[i] + 2.0 * sq[j]);
        }
    for (i = 0; i < 4; ++i)
        for (j = 0; j < 4; ++j) {
            B[(i * 4 + j) * 3] = i / 3.0;
            B[(i * 4 + j) * 3 + 1] = j / 3.0;
            B[(i * 4 + j) * 3 + 2] = (i == 1 || i == 2) && (j == 1 || j == 2) ? 0.4 : 0.0;
            W[i * 4 + j] = (i + j) % 2 ? 1.5 : 1.0;
        }
    {
        kerf_patch par = { 2, 2, 3, P, NULL }, bump = { 3, 3, 3, B, W };
        printf("offset surface approximation: tolerance relative to the patch size (bbox diagonal)\n");
        printf("%-12s %-4s %8s %13s %9s %10s %8s %9s\n", "patch", "how", "tol", "net", "ctrl pts", "err/tol",
               "time s", "tries");
        run("paraboloid", &par, 0.1, sqrt(4.0 + 4.0 + 3.75 * 3.75 / 4.0));
        run("bump", &bump, 0.1, sqrt(1.0 + 1.0 + 0.3 * 0.3));
    }
    meshes();
    return 0;
}
