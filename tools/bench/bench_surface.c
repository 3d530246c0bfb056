/*
 * bench_surface - offset surface approximation: control points, achieved
 * error and time of both methods (control-net offset, least squares) at
 * tolerances 1e-3 .. 1e-6 of the patch size, on the paraboloid patch
 * z = (1.75 x^2 + 2 y^2) / 2 over [-1, 1]^2 at d = 0.1 (the case SISL's
 * s1365 is quoted for: 6x4 to 108x114 bicubic coefficients, missing its
 * tolerance by 1.6x to 89x below 1e-2) and on a rational bicubic bump.
 * Figures, not a test.
 *
 *     build/tools/bench/kerf_bench_surface
 */
#include <kerf/kerf.h>

#include <math.h>
#include <stdio.h>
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
    return 0;
}
