/*
 * bernstein.c - Bernstein basis and Bézier segments: evaluation (de Casteljau
 * and a batch evaluator), derivatives and hodographs, degree elevation and
 * reduction, bounding boxes.
 *
 * Method.  Single points use de Casteljau's algorithm, O(n^2) per point and
 * backward stable.  The batch evaluator uses the scaled Bernstein–Horner
 * scheme (Volk–Schumaker): for t < 1/2, B(t) = (1-t)^n sum C(n,i) P_i s^i with
 * s = t/(1-t) in [0, 1]; for t >= 1/2 the same with the points reversed and
 * s = (1-t)/t.  Every term is a non-negative multiple of a control point, so
 * the conditioning is that of the Bernstein form, at O(n) cost per point.
 * Rational segments are evaluated in homogeneous coordinates (w P, w) and
 * divided at the end.  Derivatives of rational segments follow from the
 * Leibniz rule: A = w C  =>  C^(k) = (A^(k) - sum_{i=1..k} C(k,i) w^(i)
 * C^(k-i)) / w.  Degree reduction is a constrained least-squares problem on
 * the elevation matrix, solved by the lsq module (no normal equations).
 *
 * References: Farin, Curves and Surfaces for CAGD, ch. 4-6; Piegl & Tiller,
 * The NURBS Book, ch. 1; Volk & Schumaker, Computer Aided Geometric Design;
 * seed 000 (Bézier end conditions), DESIGN.md (module split).
 */
#include <float.h>
#include <string.h>

#include "internal.h"

double kerf__binom(size_t n, size_t k)
{
    double r = 1.0;
    size_t i;
    if (k > n) return 0.0;
    if (k > n - k) k = n - k;
    for (i = 1; i <= k; ++i) r = r * (double)(n - k + i) / (double)i;
    return floor(r + 0.5);
}

size_t kerf__pack(const kerf_bezier *c, double *h)
{
    size_t i, k, d = c->dim;
    if (!c->weights) {
        memcpy(h, c->points, (c->degree + 1) * d * sizeof(double));
        return d;
    }
    for (i = 0; i <= c->degree; ++i) {
        double w = c->weights[i];
        for (k = 0; k < d; ++k) h[i * (d + 1) + k] = w * c->points[i * d + k];
        h[i * (d + 1) + d] = w;
    }
    return d + 1;
}

void kerf__unpack(size_t count, size_t dim, int rational, const double *h, double *points,
                  double *weights)
{
    size_t i, k;
    if (!rational) {
        memcpy(points, h, count * dim * sizeof(double));
        return;
    }
    for (i = 0; i < count; ++i) {
        double w = h[i * (dim + 1) + dim];
        for (k = 0; k < dim; ++k) points[i * dim + k] = h[i * (dim + 1) + k] / w;
        if (weights) weights[i] = w;
    }
}

void kerf__decasteljau(size_t degree, size_t stride, const double *h, double t, double *out)
{
    double tmp[KERF_SEG_DOUBLES];
    double s = 1.0 - t;
    size_t r, i, k;
    memcpy(tmp, h, (degree + 1) * stride * sizeof(double));
    for (r = 1; r <= degree; ++r)
        for (i = 0; i <= degree - r; ++i)
            for (k = 0; k < stride; ++k)
                tmp[i * stride + k] = s * tmp[i * stride + k] + t * tmp[(i + 1) * stride + k];
    memcpy(out, tmp, stride * sizeof(double));
}

void kerf__split_rows(size_t degree, size_t stride, const double *h, double t, double *left,
                      double *right)
{
    double tmp[KERF_SEG_DOUBLES];
    double s = 1.0 - t;
    size_t r, i, k;
    memcpy(tmp, h, (degree + 1) * stride * sizeof(double));
    memcpy(left, tmp, stride * sizeof(double));
    memcpy(right + degree * stride, tmp + degree * stride, stride * sizeof(double));
    for (r = 1; r <= degree; ++r) {
        for (i = 0; i <= degree - r; ++i)
            for (k = 0; k < stride; ++k)
                tmp[i * stride + k] = s * tmp[i * stride + k] + t * tmp[(i + 1) * stride + k];
        memcpy(left + r * stride, tmp, stride * sizeof(double));
        memcpy(right + (degree - r) * stride, tmp + (degree - r) * stride,
               stride * sizeof(double));
    }
}

/* Pascal's triangle, rows 0..KERF_PASCAL_ROWS - 1 (row n starts at n(n+1)/2). */
#define KERF_PASCAL_ROWS 9
static const double pascal[KERF_PASCAL_ROWS * (KERF_PASCAL_ROWS + 1) / 2] = {
    1,
    1, 1,
    1, 2, 1,
    1, 3, 3, 1,
    1, 4, 6, 4, 1,
    1, 5, 10, 10, 5, 1,
    1, 6, 15, 20, 15, 6, 1,
    1, 7, 21, 35, 35, 21, 7, 1,
    1, 8, 28, 56, 70, 56, 28, 8, 1,
};

void kerf__binom_row(size_t n, double *c)
{
    size_t i;
    if (n < KERF_PASCAL_ROWS) {
        memcpy(c, pascal + n * (n + 1) / 2, (n + 1) * sizeof *c);
        return;
    }
    c[0] = 1.0;
    for (i = 0; i < n; ++i) c[i + 1] = floor(c[i] * (double)(n - i) / (double)(i + 1) + 0.5);
}

void kerf__bern_mul(size_t a, const double *f, size_t b, const double *g, double *out)
{
    double ca[KERF_ROOTS_MAX_DEGREE + 1], cb[KERF_ROOTS_MAX_DEGREE + 1], cab[2 * KERF_ROOTS_MAX_DEGREE + 1];
    size_t i, j;
    kerf__binom_row(a, ca);
    kerf__binom_row(b, cb);
    kerf__binom_row(a + b, cab);
    for (i = 0; i <= a; ++i) ca[i] *= f[i];
    for (j = 0; j <= b; ++j) cb[j] *= g[j];
    for (i = 0; i <= a + b; ++i) out[i] = 0.0;
    for (i = 0; i <= a; ++i)
        for (j = 0; j <= b; ++j) out[i + j] += ca[i] * cb[j];
    for (i = 0; i <= a + b; ++i) out[i] /= cab[i];
}

kerf_status kerf_bernstein_basis(size_t degree, double t, double *out, kerf_report *report)
{
    size_t r, i;
    KERF_BEGIN(report);
    if (degree > KERF_MAX_DEGREE)
        return kerf__fail(report, KERF_ERR_INVALID, 1, -1,
                          "degree %zu exceeds KERF_MAX_DEGREE (%d)", degree, KERF_MAX_DEGREE);
    KERF_TRY(kerf__check_param(t, 0.0, 1.0, 2, 0, report));
    KERF_TRY(kerf__check_ptr(out, 3, "out", report));
    /* Triangular scheme: B_i^r = (1-t) B_i^{r-1} + t B_{i-1}^{r-1}. */
    out[0] = 1.0;
    for (r = 1; r <= degree; ++r) {
        double saved = 0.0;
        for (i = 0; i < r; ++i) {
            double tmp = out[i];
            out[i] = saved + (1.0 - t) * tmp;
            saved = t * tmp;
        }
        out[r] = saved;
    }
    return kerf__done(report, KERF_OK);
}

void kerf__eval_point(const kerf_bezier *curve, double t, double *out)
{
    double h[KERF_SEG_DOUBLES], p[KERF_HDIM];
    size_t stride, k;
    stride = kerf__pack(curve, h);
    kerf__decasteljau(curve->degree, stride, h, t, p);
    for (k = 0; k < curve->dim; ++k) out[k] = curve->weights ? p[k] / p[curve->dim] : p[k];
}

kerf_status kerf_bezier_eval(const kerf_bezier *curve, double t, double *out,
                             kerf_report *report)
{
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bezier(curve, 1, report));
    KERF_TRY(kerf__check_param(t, 0.0, 1.0, 2, 0, report));
    KERF_TRY(kerf__check_ptr(out, 3, "out", report));
    kerf__eval_point(curve, t, out);
    return kerf__done(report, KERF_OK);
}

/* Batch evaluation by a piecewise power form.  [0, 1] is cut into
 * KERF_EVAL_PIECES equal pieces; on piece j the segment is the Bézier
 * sub-segment Q (by de Casteljau), written in the power basis of the local
 * variable s = PIECES t - j in [0, 1]: c_k = C(n,k) Delta^k Q_0.  Because the
 * pieces are short, |Delta^k Q| shrinks like PIECES^-k, so the Horner sum is
 * dominated by c_0 and its rounding error stays near de Casteljau's, while the
 * cost per point is one Horner pass plus an index computation (PIECES is a
 * power of two, so s is computed exactly).  Measured by tools/bench/bench_eval. */
#define KERF_EVAL_PIECES 8

/* Power coefficients of rows h (degree n, stride) into c. */
static void power_coeffs(size_t n, size_t stride, const double *h, double *c)
{
    double d[KERF_SEG_DOUBLES], bin[KERF_MAX_DEGREE + 1];
    size_t i, k, q;
    memcpy(d, h, (n + 1) * stride * sizeof(double));
    kerf__binom_row(n, bin);
    for (k = 0; k <= n; ++k) {
        for (q = 0; q < stride; ++q) c[k * stride + q] = bin[k] * d[q];
        for (i = 0; i + k < n; ++i)
            for (q = 0; q < stride; ++q) d[i * stride + q] = d[(i + 1) * stride + q] - d[i * stride + q];
    }
}

/* Table of KERF_EVAL_PIECES power-coefficient blocks of (n+1)*stride, plus
 * one block for t = 1 exactly: the end point as a constant. */
static void piece_table(size_t n, size_t stride, const double *h, double *table)
{
    double left[KERF_SEG_DOUBLES], right[KERF_SEG_DOUBLES], rest[KERF_SEG_DOUBLES];
    size_t j;
    memcpy(rest, h, (n + 1) * stride * sizeof(double));
    for (j = 0; j < KERF_EVAL_PIECES; ++j) {
        /* split the remaining [j/P, 1] at the next break: local t = 1/(P - j) */
        if (j + 1 < KERF_EVAL_PIECES) {
            kerf__split_rows(n, stride, rest, 1.0 / (double)(KERF_EVAL_PIECES - j), left, right);
            power_coeffs(n, stride, left, table + j * (n + 1) * stride);
            memcpy(rest, right, (n + 1) * stride * sizeof(double));
        } else {
            power_coeffs(n, stride, rest, table + j * (n + 1) * stride);
        }
    }
    {
        double *end = table + KERF_EVAL_PIECES * (n + 1) * stride;
        size_t q;
        for (q = 0; q < (n + 1) * stride; ++q) end[q] = 0.0;
        memcpy(end, h + n * stride, stride * sizeof(double));
    }
}

/* Piece of t and the local variable.  t = 1 lands in the extra block
 * KERF_EVAL_PIECES, which holds the constant P_n (see piece_table). */
static size_t piece_of(double t, double *s)
{
    double x = t * (double)KERF_EVAL_PIECES;
    size_t j = (size_t)x;
    *s = x - (double)j;
    return j;
}

/* Output stores.  Batches larger than the caches are memory-bound; there,
 * streaming (non-temporal) stores of each 16-byte point skip the read for
 * ownership of the output lines.  Used from KERF_EVAL_STREAM_MIN points on,
 * on SSE2 targets, when out is 16-byte aligned; plain stores otherwise. */
#define KERF_EVAL_STREAM_MIN 65536
#if defined(__SSE2__)
#  include <emmintrin.h>
#  define KERF_HAVE_STREAM 1
#else
#  define KERF_HAVE_STREAM 0
#endif

static void store2(double *dst, double x, double y, int stream)
{
#if KERF_HAVE_STREAM
    if (stream) {
        _mm_stream_pd(dst, _mm_set_pd(y, x));
        return;
    }
#else
    (void)stream;
#endif
    dst[0] = x;
    dst[1] = y;
}

static int use_stream(const double *out, size_t count)
{
#if KERF_HAVE_STREAM
    return count >= KERF_EVAL_STREAM_MIN && ((size_t)out & 15u) == 0;
#else
    (void)out;
    (void)count;
    return 0;
#endif
}

static void stream_fence(int stream)
{
#if KERF_HAVE_STREAM
    if (stream) _mm_sfence();
#else
    (void)stream;
#endif
}

/* Planar integral kernels with the degree fixed at compile time. */
#define KERF_EVAL2D_KERNEL(N)                                                         \
    static void eval2d_##N(const double *table, size_t count, const double *ts,       \
                           double *out)                                               \
    {                                                                                 \
        size_t j;                                                                     \
        int k, stream = use_stream(out, count);                                       \
        for (j = 0; j + 2 <= count; j += 2) {                                         \
            double s0, s1;                                                            \
            const double *c0 = table + piece_of(ts[j], &s0) * 2 * ((N) + 1);          \
            const double *c1 = table + piece_of(ts[j + 1], &s1) * 2 * ((N) + 1);      \
            double x0 = c0[2 * (N)], y0 = c0[2 * (N) + 1];                            \
            double x1 = c1[2 * (N)], y1 = c1[2 * (N) + 1];                            \
            for (k = (N) - 1; k >= 0; --k) {                                          \
                x0 = x0 * s0 + c0[2 * k];                                             \
                y0 = y0 * s0 + c0[2 * k + 1];                                         \
                x1 = x1 * s1 + c1[2 * k];                                             \
                y1 = y1 * s1 + c1[2 * k + 1];                                         \
            }                                                                         \
            store2(out + 2 * j, x0, y0, stream);                                      \
            store2(out + 2 * j + 2, x1, y1, stream);                                  \
        }                                                                             \
        for (; j < count; ++j) {                                                      \
            double s;                                                                 \
            const double *c = table + piece_of(ts[j], &s) * 2 * ((N) + 1);           \
            double x = c[2 * (N)], y = c[2 * (N) + 1];                                \
            for (k = (N) - 1; k >= 0; --k) {                                          \
                x = x * s + c[2 * k];                                                 \
                y = y * s + c[2 * k + 1];                                             \
            }                                                                         \
            store2(out + 2 * j, x, y, stream);                                        \
        }                                                                             \
        stream_fence(stream);                                                         \
    }
KERF_EVAL2D_KERNEL(1)
KERF_EVAL2D_KERNEL(2)
KERF_EVAL2D_KERNEL(3)
KERF_EVAL2D_KERNEL(4)
KERF_EVAL2D_KERNEL(5)
KERF_EVAL2D_KERNEL(6)
KERF_EVAL2D_KERNEL(7)

/* Any degree, dimension and weights (homogeneous rows of `stride`). */
static void eval_rows(size_t n, size_t stride, const double *table, size_t count,
                      const double *ts, size_t dim, int rational, double *out)
{
    size_t j, q;
    for (j = 0; j < count; ++j) {
        double s, acc[KERF_HDIM];
        const double *c = table + piece_of(ts[j], &s) * (n + 1) * stride;
        size_t k;
        for (q = 0; q < stride; ++q) acc[q] = c[n * stride + q];
        for (k = n; k-- > 0;)
            for (q = 0; q < stride; ++q) acc[q] = acc[q] * s + c[k * stride + q];
        if (rational) {
            double inv = 1.0 / acc[dim];
            for (q = 0; q < dim; ++q) out[j * dim + q] = acc[q] * inv;
        } else {
            for (q = 0; q < dim; ++q) out[j * dim + q] = acc[q];
        }
    }
}

/* Whether every t is in [0, 1] (none NaN), at memory speed.  On the bits u
 * of t + 0.0 (which turns -0 into +0): t in [0, 1] iff u <= L, L the bits
 * of 1.0, iff neither u nor L - u (unsigned) has its top bit set.  OR-ing
 * those over all t is a branch-free integer loop the compiler vectorises;
 * the caller's slow scan only runs when this fails. */
static int params_in_unit(const double *ts, size_t count)
{
    const uint64_t L = 0x3FF0000000000000ULL;
    uint64_t acc = 0;
    size_t i;
    for (i = 0; i < count; ++i) {
        double t = ts[i] + 0.0;
        uint64_t u;
        memcpy(&u, &t, sizeof u);
        acc |= u | (L - u);
    }
    return (acc >> 63) == 0;
}

kerf_status kerf_bezier_eval_many(const kerf_bezier *curve, size_t count, const double *ts,
                                  double *out, kerf_report *report)
{
    double h[KERF_SEG_DOUBLES], table[(KERF_EVAL_PIECES + 1) * KERF_SEG_DOUBLES];
    size_t stride, n, i;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bezier(curve, 1, report));
    if (count == 0) return kerf__done(report, KERF_OK);
    KERF_TRY(kerf__check_ptr(ts, 3, "ts", report));
    KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    if (!params_in_unit(ts, count))
        for (i = 0; i < count; ++i)
            if (!(ts[i] >= 0.0 && ts[i] <= 1.0)) /* false for NaN too */
                return kerf__check_param(ts[i], 0.0, 1.0, 3, (long long)i, report);
    n = curve->degree;
    stride = kerf__pack(curve, h);
    piece_table(n, stride, h, table);
    if (!curve->weights && curve->dim == 2 && n >= 1 && n <= 7) {
        switch (n) {
        case 1: eval2d_1(table, count, ts, out); break;
        case 2: eval2d_2(table, count, ts, out); break;
        case 3: eval2d_3(table, count, ts, out); break;
        case 4: eval2d_4(table, count, ts, out); break;
        case 5: eval2d_5(table, count, ts, out); break;
        case 6: eval2d_6(table, count, ts, out); break;
        default: eval2d_7(table, count, ts, out); break;
        }
    } else {
        eval_rows(n, stride, table, count, ts, curve->dim, curve->weights != NULL, out);
    }
    return kerf__done(report, KERF_OK);
}

/* Homogeneous derivatives 0..order of rows h at t into hd ((order+1)*stride). */
static void rows_deriv(size_t n, size_t stride, const double *h, size_t order, double t,
                       double *hd)
{
    double diff[KERF_SEG_DOUBLES];
    size_t kd, i, k, m = n;
    memcpy(diff, h, (n + 1) * stride * sizeof(double));
    for (kd = 0; kd <= order; ++kd) {
        if (kd > n) {
            for (k = 0; k < stride; ++k) hd[kd * stride + k] = 0.0;
            continue;
        }
        kerf__decasteljau(m, stride, diff, t, hd + kd * stride);
        if (kd < n) {
            for (i = 0; i < m; ++i)
                for (k = 0; k < stride; ++k)
                    diff[i * stride + k] =
                        (double)m * (diff[(i + 1) * stride + k] - diff[i * stride + k]);
            --m;
        }
    }
}

void kerf__deriv_rows(size_t n, size_t dim, int rational, const double *h, size_t order,
                      double t, double *out)
{
    double hd[(KERF_MAX_DEGREE + 1) * KERF_HDIM];
    size_t stride = dim + (rational ? 1 : 0), kd, i, k;
    rows_deriv(n, stride, h, order, t, hd);
    if (!rational) {
        memcpy(out, hd, (order + 1) * dim * sizeof(double));
        return;
    }
    for (kd = 0; kd <= order; ++kd) {
        double w = hd[dim];
        for (k = 0; k < dim; ++k) {
            double v = hd[kd * stride + k];
            for (i = 1; i <= kd; ++i)
                v -= kerf__binom(kd, i) * hd[i * stride + dim] * out[(kd - i) * dim + k];
            out[kd * dim + k] = v / w;
        }
    }
}

kerf_status kerf_bezier_deriv(const kerf_bezier *curve, size_t order, double t, double *out,
                              kerf_report *report)
{
    double h[KERF_SEG_DOUBLES];
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bezier(curve, 1, report));
    if (order > KERF_MAX_DEGREE)
        return kerf__fail(report, KERF_ERR_INVALID, 2, -1, "order %zu exceeds %d", order,
                          KERF_MAX_DEGREE);
    KERF_TRY(kerf__check_param(t, 0.0, 1.0, 3, 0, report));
    KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    kerf__pack(curve, h);
    kerf__deriv_rows(curve->degree, curve->dim, curve->weights != NULL, h, order, t, out);
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_bezier_hodograph(const kerf_bezier *curve, double *out, kerf_report *report)
{
    size_t i, k, n, d;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bezier(curve, 1, report));
    if (curve->weights)
        return kerf__fail(report, KERF_ERR_INVALID, 1, -1,
                          "the hodograph of a rational segment is not a Bezier segment; "
                          "use kerf_bezier_deriv");
    n = curve->degree;
    d = curve->dim;
    if (n == 0) return kerf__done(report, KERF_OK);
    KERF_TRY(kerf__check_ptr(out, 2, "out", report));
    for (i = 0; i < n; ++i)
        for (k = 0; k < d; ++k)
            out[i * d + k] = (double)n * (curve->points[(i + 1) * d + k] - curve->points[i * d + k]);
    return kerf__done(report, KERF_OK);
}

/* Elevate rows h (degree n, stride) by r into out (degree n+r). */
void kerf__elevate_rows(size_t n, size_t stride, const double *h, size_t r, double *out)
{
    double a[KERF_SEG_DOUBLES], b[KERF_SEG_DOUBLES];
    size_t step, i, k, m = n;
    memcpy(a, h, (n + 1) * stride * sizeof(double));
    for (step = 0; step < r; ++step) {
        for (k = 0; k < stride; ++k) {
            b[k] = a[k];
            b[(m + 1) * stride + k] = a[m * stride + k];
        }
        for (i = 1; i <= m; ++i) {
            double al = (double)i / (double)(m + 1);
            for (k = 0; k < stride; ++k)
                b[i * stride + k] = al * a[(i - 1) * stride + k] + (1.0 - al) * a[i * stride + k];
        }
        ++m;
        memcpy(a, b, (m + 1) * stride * sizeof(double));
    }
    memcpy(out, a, (m + 1) * stride * sizeof(double));
}

kerf_status kerf_bezier_elevate(const kerf_bezier *curve, size_t r, double *out_points,
                                double *out_weights, kerf_report *report)
{
    double h[KERF_SEG_DOUBLES], e[KERF_SEG_DOUBLES];
    size_t stride;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bezier(curve, 1, report));
    if (curve->degree + r > KERF_MAX_DEGREE)
        return kerf__fail(report, KERF_ERR_INVALID, 2, -1,
                          "elevated degree %zu exceeds KERF_MAX_DEGREE (%d)", curve->degree + r,
                          KERF_MAX_DEGREE);
    KERF_TRY(kerf__check_ptr(out_points, 3, "out_points", report));
    if (curve->weights) KERF_TRY(kerf__check_ptr(out_weights, 4, "out_weights", report));
    stride = kerf__pack(curve, h);
    kerf__elevate_rows(curve->degree, stride, h, r, e);
    kerf__unpack(curve->degree + r + 1, curve->dim, curve->weights != NULL, e, out_points,
                 out_weights);
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_bezier_reduce(const kerf_bezier *curve, size_t m, double *out_points,
                               double *out_weights, kerf_report *report)
{
    enum { N1 = KERF_MAX_DEGREE + 1 };
    double h[KERF_SEG_DOUBLES], q[KERF_SEG_DOUBLES], eq[KERF_SEG_DOUBLES];
    double E[N1 * N1], C[2 * N1], D[2 * KERF_HDIM];
    double work[4 * N1 * (N1 + KERF_HDIM) + 8 * N1];
    size_t n, stride, i, j, k, nc;
    double err = 0.0;
    kerf_status st;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bezier(curve, 1, report));
    n = curve->degree;
    if (m >= n)
        return kerf__fail(report, KERF_ERR_INVALID, 2, -1,
                          "target degree %zu must be below the degree %zu", m, n);
    KERF_TRY(kerf__check_ptr(out_points, 3, "out_points", report));
    if (curve->weights) KERF_TRY(kerf__check_ptr(out_weights, 4, "out_weights", report));
    stride = kerf__pack(curve, h);
    /* Elevation matrix from degree m to n: E[i][j] = C(m,j) C(n-m,i-j) / C(n,i). */
    for (i = 0; i <= n; ++i)
        for (j = 0; j <= m; ++j)
            E[i * (m + 1) + j] = (i >= j && i - j <= n - m)
                                     ? kerf__binom(m, j) * kerf__binom(n - m, i - j) / kerf__binom(n, i)
                                     : 0.0;
    nc = (m >= 1) ? 2 : 0;
    if (nc) {
        for (j = 0; j <= m; ++j) {
            C[j] = (j == 0) ? 1.0 : 0.0;
            C[(m + 1) + j] = (j == m) ? 1.0 : 0.0;
        }
        for (k = 0; k < stride; ++k) {
            D[k] = h[k];
            D[stride + k] = h[n * stride + k];
        }
    }
    st = kerf__lsq_core(n + 1, m + 1, E, stride, h, nc, C, D, work, q, NULL);
    if (st < 0)
        return kerf__fail(report, st, 1, -1, "degree reduction least squares failed: %s",
                          kerf_status_str(st));
    if (curve->weights)
        for (i = 0; i <= m; ++i)
            if (!(q[i * stride + curve->dim] > 0.0))
                return kerf__fail(report, KERF_ERR_WEIGHT, 1, (long long)i,
                                  "reduced weight %zu is not positive", i);
    kerf__elevate_rows(m, stride, q, n - m, eq);
    for (i = 0; i <= n; ++i) {
        double d2 = 0.0;
        for (k = 0; k < curve->dim; ++k) {
            double x = eq[i * stride + k], y = h[i * stride + k];
            if (curve->weights) {
                x /= eq[i * stride + curve->dim];
                y /= h[i * stride + curve->dim];
            }
            d2 += (x - y) * (x - y);
        }
        if (d2 > err) err = d2;
    }
    kerf__unpack(m + 1, curve->dim, curve->weights != NULL, q, out_points, out_weights);
    if (report) report->residual = sqrt(err);
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_bezier_bbox_hull(const kerf_bezier *curve, double *lo, double *hi,
                                  kerf_report *report)
{
    size_t i, k, d;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bezier(curve, 1, report));
    KERF_TRY(kerf__check_ptr(lo, 2, "lo", report));
    KERF_TRY(kerf__check_ptr(hi, 3, "hi", report));
    d = curve->dim;
    for (k = 0; k < d; ++k) lo[k] = hi[k] = curve->points[k];
    for (i = 1; i <= curve->degree; ++i)
        for (k = 0; k < d; ++k) {
            double v = curve->points[i * d + k];
            if (v < lo[k]) lo[k] = v;
            if (v > hi[k]) hi[k] = v;
        }
    return kerf__done(report, KERF_OK);
}

/* Root tolerance for extremum parameters: the box is insensitive to it
 * (the coordinate is stationary there), so a loose value is enough. */
#define KERF_BBOX_ROOT_TOL 1e-12

kerf_status kerf_bezier_bbox(const kerf_bezier *curve, double *lo, double *hi,
                             kerf_report *report)
{
    double h[KERF_SEG_DOUBLES], pt[KERF_HDIM];
    double num[2 * KERF_MAX_DEGREE + 2], roots[2 * KERF_MAX_DEGREE + 2];
    double f[KERF_MAX_DEGREE + 1], fd[KERF_MAX_DEGREE + 1], w[KERF_MAX_DEGREE + 1],
        wd[KERF_MAX_DEGREE + 1], p1[2 * KERF_MAX_DEGREE + 2], p2[2 * KERF_MAX_DEGREE + 2];
    size_t i, k, d, n, stride, nr, ndeg;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bezier(curve, 1, report));
    KERF_TRY(kerf__check_ptr(lo, 2, "lo", report));
    KERF_TRY(kerf__check_ptr(hi, 3, "hi", report));
    d = curve->dim;
    n = curve->degree;
    stride = kerf__pack(curve, h);
    for (k = 0; k < d; ++k) {
        double a = curve->points[k], b = curve->points[n * d + k];
        lo[k] = a < b ? a : b;
        hi[k] = a < b ? b : a;
    }
    if (n < 2) return kerf__done(report, KERF_OK);
    for (k = 0; k < d; ++k) {
        for (i = 0; i <= n; ++i) f[i] = h[i * stride + k];
        for (i = 0; i < n; ++i) fd[i] = (double)n * (f[i + 1] - f[i]);
        if (!curve->weights) {
            memcpy(num, fd, n * sizeof(double));
            ndeg = n - 1;
        } else {
            /* (f/w)' numerator: f' w - f w', degree 2n-1 in Bernstein form. */
            for (i = 0; i <= n; ++i) w[i] = h[i * stride + d];
            for (i = 0; i < n; ++i) wd[i] = (double)n * (w[i + 1] - w[i]);
            kerf__bern_mul(n - 1, fd, n, w, p1);
            kerf__bern_mul(n - 1, wd, n, f, p2);
            for (i = 0; i < 2 * n; ++i) num[i] = p1[i] - p2[i];
            ndeg = 2 * n - 1;
        }
        if (kerf_bernstein_roots(ndeg, num, KERF_BBOX_ROOT_TOL, roots,
                                 sizeof roots / sizeof roots[0], &nr, NULL) != KERF_OK)
            continue; /* identically zero derivative: the coordinate is constant */
        for (i = 0; i < nr; ++i) {
            double v;
            kerf__decasteljau(n, stride, h, roots[i], pt);
            v = curve->weights ? pt[k] / pt[d] : pt[k];
            if (v < lo[k]) lo[k] = v;
            if (v > hi[k]) hi[k] = v;
        }
    }
    return kerf__done(report, KERF_OK);
}
