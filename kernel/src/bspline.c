/*
 * bspline.c - B-spline / NURBS curves: validation, de Boor evaluation,
 * derivatives, Boehm knot insertion, and the Bézier form of one knot span.
 *
 * Method.  Evaluation is de Boor's algorithm on the p+1 control points of the
 * span containing t (homogeneous coordinates for NURBS).  The Bézier points of
 * span [u_k, u_k+1] are blossom values b_i = f(u_k^(p-i), u_k+1^(i)), each
 * computed by de Boor's recurrence with the blossom arguments taken level by
 * level; derivatives come from that local Bézier segment, scaled by the span
 * length.  Knot insertion is Boehm's algorithm, applied `times` times in the
 * output buffers; for periodic splines the same recurrence runs on cyclic
 * indices (points mod count, knots extended by the period), which keeps the
 * flat-knot layout and the domain unchanged.
 *
 * References: de Boor, A Practical Guide to Splines; Boehm, "Inserting new
 * knots into B-spline curves", CAD 12 (1980); Piegl & Tiller, The NURBS Book,
 * ch. 2, 5; Ramshaw, "Blossoms are polar forms", CAGD 6 (1989).
 */
#include <string.h>

#include "internal.h"

/* Extended knot u_i for any integer i (periodic extension by the period). */
static double knot_at(const kerf_bspline *s, long i)
{
    if (!s->periodic || (i >= 0 && i <= (long)s->count)) return s->knots[i];
    {
        long n = (long)s->count;
        long q = i >= 0 ? i / n : -((-i + n - 1) / n);
        long r = i - q * n;
        double T = s->knots[n] - s->knots[0];
        return s->knots[r] + (double)q * T;
    }
}

static size_t cyc(long i, long n)
{
    i %= n;
    if (i < 0) i += n;
    return (size_t)i;
}

/* Control point of basis function i (the one supported from u_i).  For a
 * periodic spline the basis starting at u_i belongs to P[(i + p) mod n]: the
 * layout of the wrapped open form (P_0..P_n-1, P_0..P_p-1 on u_-p..u_n+p). */
static size_t point_index(const kerf_bspline *s, long i)
{
    if (!s->periodic) return (size_t)i;
    return cyc(i + (long)s->degree, (long)s->count);
}

/* Rotate n rows of `stride` doubles left by r (row r becomes row 0). */
static void rotate_rows(double *rows, size_t n, size_t stride, size_t r)
{
    size_t i, j, k;
    r %= n;
    if (r == 0) return;
    /* three reversals: reverse [0, r), [r, n), then all */
    for (k = 0; k < 3; ++k) {
        size_t a = k == 1 ? r : 0, b = k == 0 ? r : n;
        for (i = a, j = b - 1; i < j; ++i, --j) {
            size_t q;
            for (q = 0; q < stride; ++q) {
                double t = rows[i * stride + q];
                rows[i * stride + q] = rows[j * stride + q];
                rows[j * stride + q] = t;
            }
        }
    }
}

/* Homogeneous (or plain) row of control point i into h. */
static void point_row(const kerf_bspline *s, size_t i, double *h)
{
    size_t k, d = s->dim;
    double w = s->weights ? s->weights[i] : 1.0;
    for (k = 0; k < d; ++k) h[k] = w * s->points[i * d + k];
    if (s->weights) h[d] = w;
}

kerf_status kerf__check_bspline(const kerf_bspline *s, int arg, kerf_report *r)
{
    size_t i, k, p, n, need, mult;
    double lo, hi;
    if (!s) return kerf__fail(r, KERF_ERR_NULL, arg, -1, "argument %d (spline) is NULL", arg);
    p = s->degree;
    n = s->count;
    if (p < 1 || p > KERF_MAX_DEGREE)
        return kerf__fail(r, KERF_ERR_INVALID, arg, -1, "degree %zu is outside 1..%d", p,
                          KERF_MAX_DEGREE);
    if (s->dim < 1 || s->dim > KERF_MAX_DIM)
        return kerf__fail(r, KERF_ERR_INVALID, arg, -1, "dim %zu is outside 1..%d", s->dim,
                          KERF_MAX_DIM);
    if (n < p + 1)
        return kerf__fail(r, KERF_ERR_INVALID, arg, -1,
                          "%zu control points are too few for degree %zu (need %zu)", n, p, p + 1);
    need = s->periodic ? n + 1 : n + p + 1;
    if (s->knot_count != need)
        return kerf__fail(r, KERF_ERR_KNOTS, arg, -1,
                          "%zu knots given, %s spline with %zu points of degree %zu needs %zu",
                          s->knot_count, s->periodic ? "a periodic" : "an open", n, p, need);
    if (!s->points) return kerf__fail(r, KERF_ERR_NULL, arg, -1, "spline points pointer is NULL");
    if (!s->knots) return kerf__fail(r, KERF_ERR_NULL, arg, -1, "spline knots pointer is NULL");
    for (i = 0; i < n; ++i) {
        for (k = 0; k < s->dim; ++k)
            KERF_TRY(kerf__check_coord(s->points[i * s->dim + k], arg, (long long)i, "control point", r));
        if (s->weights) KERF_TRY(kerf__check_weight(s->weights[i], arg, (long long)i, r));
    }
    for (i = 0; i < need; ++i) {
        if (!kerf__finite(s->knots[i]))
            return kerf__fail(r, KERF_ERR_NONFINITE, arg, (long long)i, "knot %zu is not finite", i);
        KERF_TRY(kerf__check_coord(s->knots[i], arg, (long long)i, "knot", r));
        if (i > 0 && s->knots[i] < s->knots[i - 1])
            return kerf__fail(r, KERF_ERR_KNOTS, arg, (long long)i,
                              "knot %zu = %.17g decreases from %.17g", i, s->knots[i],
                              s->knots[i - 1]);
    }
    lo = s->periodic ? s->knots[0] : s->knots[p];
    hi = s->periodic ? s->knots[n] : s->knots[n];
    if (!(hi > lo))
        return kerf__fail(r, KERF_ERR_KNOTS, arg, -1, "the domain [%.17g, %.17g] is empty", lo, hi);
    /* Multiplicities: interior <= p, domain ends (open) <= p + 1. */
    for (i = 0; i < need; i += mult) {
        size_t cap;
        mult = 1;
        while (i + mult < need && s->knots[i + mult] == s->knots[i]) ++mult;
        if (s->periodic) {
            size_t m = mult;
            if (i + mult == need || i == 0) {
                /* u_0 and u_n are the same knot of the closed curve. */
                size_t a = 0, b = 0;
                while (a < n && s->knots[a] == s->knots[0]) ++a;
                while (b < n && s->knots[n - b] == s->knots[n]) ++b;
                m = a + b - 1;
            }
            cap = p;
            if (m > cap)
                return kerf__fail(r, KERF_ERR_KNOTS, arg, (long long)i,
                                  "knot %zu has multiplicity %zu, more than the degree %zu", i, m, p);
        } else {
            int at_end = s->knots[i] == lo || s->knots[i] == hi ||
                         s->knots[i] < lo || s->knots[i] > hi;
            cap = at_end ? p + 1 : p;
            if (mult > cap)
                return kerf__fail(r, KERF_ERR_KNOTS, arg, (long long)i,
                                  "knot %zu has multiplicity %zu, more than %zu allowed there", i,
                                  mult, cap);
        }
    }
    return KERF_OK;
}

kerf_status kerf_bspline_domain(const kerf_bspline *spline, double *lo, double *hi,
                                kerf_report *report)
{
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bspline(spline, 1, report));
    KERF_TRY(kerf__check_ptr(lo, 2, "lo", report));
    KERF_TRY(kerf__check_ptr(hi, 3, "hi", report));
    *lo = spline->periodic ? spline->knots[0] : spline->knots[spline->degree];
    *hi = spline->knots[spline->count];
    return kerf__done(report, KERF_OK);
}

/* Reduce a periodic parameter into [u_0, u_n). */
static double wrap_param(const kerf_bspline *s, double t)
{
    double u0 = s->knots[0], T = s->knots[s->count] - u0;
    double x = fmod(t - u0, T);
    if (x < 0.0) x += T;
    if (x >= T) x = 0.0;
    return u0 + x;
}

/* Span index k with u_k <= t < u_k+1 (non-empty); at the open domain end the
 * last non-empty span.  t must be in the domain (wrapped when periodic). */
static long find_span(const kerf_bspline *s, double t)
{
    long p = (long)s->degree, n = (long)s->count;
    long lo = s->periodic ? 0 : p, hi = n - 1;
    if (t >= s->knots[n]) {
        long k = n - 1;
        while (k > lo && s->knots[k] == s->knots[k + 1]) --k;
        return k;
    }
    while (lo < hi) {
        long mid = (lo + hi + 1) / 2;
        if (s->knots[mid] <= t)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

static kerf_status check_t(const kerf_bspline *s, double *t, int arg, kerf_report *r)
{
    if (!kerf__finite(*t))
        return kerf__fail(r, KERF_ERR_NONFINITE, arg, 0, "parameter is not finite");
    if (s->periodic) {
        *t = wrap_param(s, *t);
        return KERF_OK;
    }
    return kerf__check_param(*t, s->knots[s->degree], s->knots[s->count], arg, 0, r);
}

/* de Boor / blossom on span k: level r uses argument x[r-1]. */
static void blossom(const kerf_bspline *s, long k, const double *x, size_t stride, double *out)
{
    double d[KERF_SEG_DOUBLES];
    long p = (long)s->degree, j;
    size_t q;
    long r;
    for (j = 0; j <= p; ++j) point_row(s, point_index(s, k - p + j), d + (size_t)j * stride);
    for (r = 1; r <= p; ++r)
        for (j = p; j >= r; --j) {
            double a = knot_at(s, k - p + j), b = knot_at(s, k + j - r + 1);
            double al = (x[r - 1] - a) / (b - a);
            for (q = 0; q < stride; ++q)
                d[(size_t)j * stride + q] =
                    (1.0 - al) * d[(size_t)(j - 1) * stride + q] + al * d[(size_t)j * stride + q];
        }
    memcpy(out, d + (size_t)p * stride, stride * sizeof(double));
}

size_t kerf__bspline_span_bezier(const kerf_bspline *s, double t, double *h, double *a, double *b)
{
    long k = find_span(s, t);
    size_t p = s->degree, i, j, stride = s->dim + (s->weights ? 1 : 0);
    double x[KERF_MAX_DEGREE];
    double ua = knot_at(s, k), ub = knot_at(s, k + 1);
    for (i = 0; i <= p; ++i) {
        for (j = 0; j < p; ++j) x[j] = j < p - i ? ua : ub;
        blossom(s, k, x, stride, h + i * stride);
    }
    *a = ua;
    *b = ub;
    return stride;
}

kerf_status kerf_bspline_eval(const kerf_bspline *spline, double t, double *out,
                              kerf_report *report)
{
    double x[KERF_MAX_DEGREE], v[KERF_HDIM];
    size_t j, k, stride;
    long span;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bspline(spline, 1, report));
    KERF_TRY(check_t(spline, &t, 2, report));
    KERF_TRY(kerf__check_ptr(out, 3, "out", report));
    span = find_span(spline, t);
    for (j = 0; j < spline->degree; ++j) x[j] = t;
    stride = spline->dim + (spline->weights ? 1 : 0);
    blossom(spline, span, x, stride, v);
    for (k = 0; k < spline->dim; ++k) out[k] = spline->weights ? v[k] / v[spline->dim] : v[k];
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_bspline_deriv(const kerf_bspline *spline, size_t order, double t, double *out,
                               kerf_report *report)
{
    double h[KERF_SEG_DOUBLES], pts[KERF_SEG_DOUBLES], w[KERF_MAX_DEGREE + 1];
    double a, b, s, scale = 1.0;
    size_t i, k;
    kerf_bezier seg;
    kerf_status st;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bspline(spline, 1, report));
    if (order > KERF_MAX_DEGREE)
        return kerf__fail(report, KERF_ERR_INVALID, 2, -1, "order %zu exceeds %d", order,
                          KERF_MAX_DEGREE);
    KERF_TRY(check_t(spline, &t, 3, report));
    KERF_TRY(kerf__check_ptr(out, 4, "out", report));
    kerf__bspline_span_bezier(spline, t, h, &a, &b);
    kerf__unpack(spline->degree + 1, spline->dim, spline->weights != NULL, h, pts, w);
    seg.degree = spline->degree;
    seg.dim = spline->dim;
    seg.points = pts;
    seg.weights = spline->weights ? w : NULL;
    s = (t - a) / (b - a);
    s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
    st = kerf_bezier_deriv(&seg, order, s, out, NULL);
    if (st != KERF_OK) return kerf__fail(report, st, 1, -1, "span evaluation failed");
    for (i = 1; i <= order; ++i) {
        scale /= (b - a);
        for (k = 0; k < spline->dim; ++k) out[i * spline->dim + k] *= scale;
    }
    return kerf__done(report, KERF_OK);
}

/* One Boehm insertion of u (span k of `view`) into rows in place: rows hold
 * view->count rows of `stride` doubles with room for one more.  The knots and
 * count of `view` describe the state before the insertion and are not
 * changed here (see add_knot).  Periodic rows are in internal order here
 * (row i belongs to the basis starting at u_i; see kerf_bspline_insert_knot). */
static void insert_rows(const kerf_bspline *view, long k, double *rows, size_t stride, double u)
{
    long p = (long)view->degree, n = (long)view->count, i, m, last_shift;
    double blend[KERF_SEG_DOUBLES];
    size_t q;
    /* Blended rows Q_i, i = k-p+1..k, from the old rows. */
    for (i = k - p + 1; i <= k; ++i) {
        double a = knot_at(view, i), b = knot_at(view, i + p);
        double al = (u - a) / (b - a);
        const double *P0 = rows + (view->periodic ? cyc(i - 1, n) : (size_t)(i - 1)) * stride;
        const double *P1 = rows + (view->periodic ? cyc(i, n) : (size_t)i) * stride;
        for (q = 0; q < stride; ++q)
            blend[(size_t)(i - (k - p + 1)) * stride + q] = (1.0 - al) * P0[q] + al * P1[q];
    }
    /* Unchanged rows at old indices k..last_shift move right by one; when
     * periodic, the ones past k+n-p are the wrapped images of rows 0..k-p,
     * which keep their place. */
    last_shift = n - 1;
    if (view->periodic && k + n - p < n - 1) last_shift = k + n - p;
    for (m = last_shift; m >= k; --m)
        memcpy(rows + (size_t)(m + 1) * stride, rows + (size_t)m * stride, stride * sizeof(double));
    for (i = k - p + 1; i <= k; ++i) {
        long pos = i;
        if (view->periodic) {
            pos %= (n + 1);
            if (pos < 0) pos += n + 1;
        }
        memcpy(rows + (size_t)pos * stride, blend + (size_t)(i - (k - p + 1)) * stride,
               stride * sizeof(double));
    }
}

/* Knot u goes in at position k+1 of the layout's knots. */
static void add_knot(kerf_bspline *view, double *knots, long k, double u)
{
    memmove(knots + k + 2, knots + k + 1, (view->knot_count - (size_t)(k + 1)) * sizeof(double));
    knots[k + 1] = u;
    view->count += 1;
    view->knot_count += 1;
}

kerf_status kerf_bspline_insert_knot(const kerf_bspline *spline, double u, size_t times,
                                     double *out_points, double *out_weights, double *out_knots,
                                     kerf_report *report)
{
    size_t i, k, mult = 0, d;
    kerf_bspline view;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_bspline(spline, 1, report));
    KERF_TRY(check_t(spline, &u, 2, report));
    KERF_TRY(kerf__check_ptr(out_points, 4, "out_points", report));
    if (spline->weights) KERF_TRY(kerf__check_ptr(out_weights, 5, "out_weights", report));
    KERF_TRY(kerf__check_ptr(out_knots, 6, "out_knots", report));
    if (spline->periodic) {
        /* u_0 and u_n are one knot of the closed curve. */
        for (i = 0; i < spline->count; ++i) mult += spline->knots[i] == u;
        if (u == spline->knots[0])
            for (i = spline->count; i > 0 && spline->knots[i] == spline->knots[spline->count]; --i)
                mult += 1;
        if (u == spline->knots[0]) mult -= 1;
    } else {
        for (i = 0; i < spline->knot_count; ++i) mult += spline->knots[i] == u;
    }
    if (mult + times > spline->degree)
        return kerf__fail(report, KERF_ERR_KNOTS, 2, -1,
                          "knot %.17g has multiplicity %zu; %zu more would exceed the degree %zu",
                          u, mult, times, spline->degree);
    d = spline->dim;
    view = *spline;
    view.points = out_points;
    view.weights = NULL;
    view.knots = out_knots;
    memcpy(out_knots, spline->knots, spline->knot_count * sizeof(double));
    /* Rational: insert w*P and w with the same coefficients, then divide. */
    for (i = 0; i < spline->count; ++i) {
        double w = spline->weights ? spline->weights[i] : 1.0;
        if (spline->weights) out_weights[i] = w;
        for (k = 0; k < d; ++k) out_points[i * d + k] = w * spline->points[i * d + k];
    }
    for (i = 0; i < times; ++i) {
        long span = find_span(&view, u);
        size_t p = spline->degree;
        if (view.periodic) {
            /* to internal order: row i for the basis from u_i is user row i + p */
            rotate_rows(out_points, view.count, d, p);
            if (spline->weights) rotate_rows(out_weights, view.count, 1, p);
        }
        insert_rows(&view, span, out_points, d, u);
        if (spline->weights) insert_rows(&view, span, out_weights, 1, u);
        if (view.periodic) {
            rotate_rows(out_points, view.count + 1, d, view.count + 1 - p % (view.count + 1));
            if (spline->weights)
                rotate_rows(out_weights, view.count + 1, 1, view.count + 1 - p % (view.count + 1));
        }
        add_knot(&view, out_knots, span, u);
    }
    if (spline->weights)
        for (i = 0; i < view.count; ++i)
            for (k = 0; k < d; ++k) out_points[i * d + k] /= out_weights[i];
    return kerf__done(report, KERF_OK);
}
