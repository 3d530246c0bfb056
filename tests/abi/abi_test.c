/*
 * abi_test.c - a pure C99 program over the shared libkerf, as an embedding
 * CAD kernel would use it: version handshake, report struct, a segment's
 * evaluation and split, a B-spline's piecewise form through an opaque handle
 * with a counting allocator, and bad input.  Exits non-zero on any failure
 * and prints "N passed, N failed".
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kerf/kerf.h>

static int passed, failed;

#define CHECK(cond)                                                        \
    do {                                                                   \
        if (cond) {                                                        \
            ++passed;                                                      \
        } else {                                                           \
            ++failed;                                                      \
            fprintf(stderr, "%s:%d: CHECK(%s) failed\n", __FILE__, __LINE__, #cond); \
        }                                                                  \
    } while (0)

typedef struct {
    int allocs, frees;
} counting;

static void *count_alloc(void *ctx, size_t n)
{
    ((counting *)ctx)->allocs++;
    return malloc(n);
}

static void count_free(void *ctx, void *p)
{
    if (p) ((counting *)ctx)->frees++;
    free(p);
}

int main(void)
{
    kerf_report rep = KERF_REPORT_INIT;
    kerf_status st;
    char expect[32];

    /* version handshake: header and library agree */
    snprintf(expect, sizeof expect, "%d.%d.%d", KERF_VERSION_MAJOR, KERF_VERSION_MINOR,
             KERF_VERSION_PATCH);
    CHECK(strcmp(kerf_version(), expect) == 0);
    CHECK(strcmp(kerf_version(), KERF_VERSION_STRING) == 0);
    CHECK(kerf_abi_version() == KERF_ABI_VERSION);
    CHECK(sizeof(kerf_status) == 4);

    {
        /* a cubic: evaluation, batch evaluation, split */
        const double pts[] = { 0, 0, 1, 2, 3, 2, 4, 0 };
        kerf_bezier b;
        double p[2], ts[3] = { 0.0, 0.5, 1.0 }, many[6], left[8], right[8];
        b.degree = 3;
        b.dim = 2;
        b.points = pts;
        b.weights = NULL;
        st = kerf_bezier_eval(&b, 0.5, p, &rep);
        CHECK(st == KERF_OK && rep.status == KERF_OK);
        CHECK(fabs(p[0] - 2.0) < 1e-15 && fabs(p[1] - 1.5) < 1e-15);
        CHECK(kerf_bezier_eval_many(&b, 3, ts, many, NULL) == KERF_OK);
        CHECK(fabs(many[2] - 2.0) < 1e-15 && many[4] == 4.0 && many[5] == 0.0);
        CHECK(kerf_bezier_split(&b, 0.5, left, NULL, right, NULL, NULL) == KERF_OK);
        CHECK(left[6] == right[0] && left[7] == right[1]);
        /* bad input: status, argument, message; output untouched */
        p[0] = p[1] = -7.0;
        st = kerf_bezier_eval(&b, 2.0, p, &rep);
        CHECK(st == KERF_ERR_DOMAIN && rep.status == KERF_ERR_DOMAIN && rep.argument == 2);
        CHECK(strstr(rep.message, "outside") != NULL);
        CHECK(p[0] == -7.0 && p[1] == -7.0);
        CHECK(strncmp(kerf_status_str(st), "KERF_ERR_DOMAIN", 15) == 0);
    }
    {
        /* NURBS full circle through an opaque curve with our allocator */
        const double r2 = sqrt(0.5);
        const double px[9] = { 1, 1, 0, -1, -1, -1, 0, 1, 1 }, py[9] = { 0, 1, 1, 1, 0, -1, -1, -1, 0 };
        double pts[18], w[9];
        const double knots[12] = { 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4 };
        kerf_bspline s;
        kerf_allocator a;
        counting cnt = { 0, 0 };
        kerf_curve *c = NULL;
        size_t i, n;
        for (i = 0; i < 9; ++i) {
            pts[2 * i] = px[i];
            pts[2 * i + 1] = py[i];
            w[i] = (i % 2) ? r2 : 1.0;
        }
        s.degree = 2;
        s.dim = 2;
        s.count = 9;
        s.points = pts;
        s.weights = w;
        s.knot_count = 12;
        s.knots = knots;
        s.periodic = 0;
        a.alloc = count_alloc;
        a.free = count_free;
        a.ctx = &cnt;
        CHECK(kerf_curve_from_bspline(&s, &a, &c, NULL) == KERF_OK);
        n = kerf_curve_segment_count(c);
        CHECK(n == 4);
        for (i = 0; i < n; ++i) {
            kerf_bezier seg;
            double lo, hi, q[2];
            CHECK(kerf_curve_segment(c, i, &seg, &lo, &hi, NULL) == KERF_OK);
            CHECK(seg.degree == 2 && seg.weights != NULL && hi - lo == 1.0);
            CHECK(kerf_bezier_eval(&seg, 0.3, q, NULL) == KERF_OK);
            CHECK(fabs(hypot(q[0], q[1]) - 1.0) < 1e-15);
        }
        kerf_curve_free(c);
        CHECK(cnt.allocs > 0 && cnt.allocs == cnt.frees);
    }
    {
        /* solvers */
        const double co[4] = { -1.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 }; /* sum c_i B_i^3 */
        double roots[3];
        size_t count = 0;
        CHECK(kerf_bernstein_roots(3, co, 1e-14, roots, 3, &count, NULL) == KERF_OK);
        CHECK(count == 1);
    }
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
