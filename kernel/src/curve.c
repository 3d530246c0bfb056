/*
 * curve.c - kerf_curve, the owning chain of rational Bézier segments, and its
 * conversions from and to B-spline / NURBS form.
 *
 * From a B-spline: each non-empty knot span's Bézier form by blossoming
 * (kerf__bspline_span_bezier), which equals raising every knot to
 * multiplicity p by insertion.  To a B-spline: segments are elevated to the
 * common degree, weights of each rational segment are rescaled (a rational
 * segment is unchanged by scaling all its weights) so that joint weights
 * agree, and the knot vector is the segments' parameter breaks with interior
 * multiplicity p and end multiplicity p + 1.  Reference: Piegl & Tiller, The
 * NURBS Book, 5.6 and 5.5 (degree elevation); Farin, CAGD, 7.
 */
#include <stdio.h>
#include <string.h>

#include "internal.h"

struct kerf_curve {
    kerf_allocator alloc;
    int has_alloc;
    size_t count, dim;
    int closed;
    size_t *degree;          /* per segment */
    size_t *offset;          /* first control point of each segment in points/weights */
    unsigned char *rational; /* per segment */
    double *points;          /* all segments' points, row-major */
    double *weights;         /* one weight per control point (1 for integral segments) */
    double *params;          /* count + 1 parameter breaks */
};

void kerf_curve_free(kerf_curve *curve)
{
    const kerf_allocator *a;
    kerf_allocator copy;
    if (!curve) return;
    copy = curve->alloc;
    a = curve->has_alloc ? &copy : NULL;
    kerf__free(a, curve->degree);
    kerf__free(a, curve->offset);
    kerf__free(a, curve->rational);
    kerf__free(a, curve->points);
    kerf__free(a, curve->weights);
    kerf__free(a, curve->params);
    kerf__free(a, curve);
}

/* Allocate an empty curve for `count` segments and `npts` control points. */
static kerf_curve *curve_new(const kerf_allocator *alloc, size_t count, size_t dim, size_t npts)
{
    kerf_curve *c = (kerf_curve *)kerf__alloc(alloc, sizeof *c);
    if (!c) return NULL;
    memset(c, 0, sizeof *c);
    if (alloc) {
        c->alloc = *alloc;
        c->has_alloc = 1;
    }
    c->count = count;
    c->dim = dim;
    c->degree = (size_t *)kerf__alloc(alloc, count * sizeof(size_t));
    c->offset = (size_t *)kerf__alloc(alloc, count * sizeof(size_t));
    c->rational = (unsigned char *)kerf__alloc(alloc, count);
    c->points = (double *)kerf__alloc(alloc, npts * dim * sizeof(double));
    c->weights = (double *)kerf__alloc(alloc, npts * sizeof(double));
    c->params = (double *)kerf__alloc(alloc, (count + 1) * sizeof(double));
    if (!c->degree || !c->offset || !c->rational || !c->points || !c->weights || !c->params) {
        kerf_curve_free(c);
        return NULL;
    }
    return c;
}

kerf_status kerf_curve_from_beziers(size_t count, const kerf_bezier *segments, int closed,
                                    const kerf_allocator *alloc, kerf_curve **out,
                                    kerf_report *report)
{
    size_t i, j, npts = 0, off = 0, dim;
    kerf_curve *c;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(out, 5, "out", report));
    *out = NULL;
    if (count == 0) return kerf__fail(report, KERF_ERR_INVALID, 1, -1, "a curve needs a segment");
    KERF_TRY(kerf__check_ptr(segments, 2, "segments", report));
    dim = segments[0].dim;
    for (i = 0; i < count; ++i) {
        kerf_status st = kerf__check_bezier(&segments[i], 2, report);
        if (st < 0) {
            if (report) {
                char msg[sizeof report->message];
                memcpy(msg, report->message, sizeof msg);
                snprintf(report->message, sizeof report->message, "segment %zu: %.200s", i, msg);
                report->index = (int64_t)i;
            }
            return st;
        }
        if (segments[i].dim != dim)
            return kerf__fail(report, KERF_ERR_INVALID, 2, (long long)i,
                              "segment %zu has dim %zu, segment 0 has %zu", i, segments[i].dim, dim);
        npts += segments[i].degree + 1;
    }
    c = curve_new(alloc, count, dim, npts);
    if (!c) return kerf__fail(report, KERF_ERR_NOMEM, 4, -1, "curve allocation failed");
    c->closed = closed != 0;
    for (i = 0; i < count; ++i) {
        const kerf_bezier *s = &segments[i];
        c->degree[i] = s->degree;
        c->offset[i] = off;
        c->rational[i] = s->weights != NULL;
        memcpy(c->points + off * dim, s->points, (s->degree + 1) * dim * sizeof(double));
        for (j = 0; j <= s->degree; ++j) c->weights[off + j] = s->weights ? s->weights[j] : 1.0;
        c->params[i] = (double)i;
        off += s->degree + 1;
    }
    c->params[count] = (double)count;
    *out = c;
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_curve_from_bspline(const kerf_bspline *spline, const kerf_allocator *alloc,
                                    kerf_curve **out, kerf_report *report)
{
    size_t p, k, count = 0, first, seg, dim, j, q;
    double h[KERF_SEG_DOUBLES];
    kerf_curve *c;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(out, 3, "out", report));
    *out = NULL;
    KERF_TRY(kerf__check_bspline(spline, 1, report));
    p = spline->degree;
    dim = spline->dim;
    first = spline->periodic ? 0 : p;
    for (k = first; k < spline->count; ++k) count += spline->knots[k + 1] > spline->knots[k];
    c = curve_new(alloc, count, dim, count * (p + 1));
    if (!c) return kerf__fail(report, KERF_ERR_NOMEM, 2, -1, "curve allocation failed");
    c->closed = spline->periodic != 0;
    seg = 0;
    for (k = first; k < spline->count; ++k) {
        double a, b;
        size_t stride, off = seg * (p + 1);
        if (!(spline->knots[k + 1] > spline->knots[k])) continue;
        stride = kerf__bspline_span_bezier(spline, spline->knots[k], h, &a, &b);
        c->degree[seg] = p;
        c->offset[seg] = off;
        c->rational[seg] = spline->weights != NULL;
        for (j = 0; j <= p; ++j) {
            double w = spline->weights ? h[j * stride + dim] : 1.0;
            for (q = 0; q < dim; ++q) c->points[(off + j) * dim + q] = h[j * stride + q] / w;
            c->weights[off + j] = w;
        }
        c->params[seg] = a;
        c->params[seg + 1] = b;
        ++seg;
    }
    *out = c;
    return kerf__done(report, KERF_OK);
}

void kerf__curve_set_params(kerf_curve *c, const double *params)
{
    memcpy(c->params, params, (c->count + 1) * sizeof(double));
}

kerf_status kerf_curve_set_params(kerf_curve *curve, const double *params, kerf_report *report)
{
    size_t i;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(curve, 1, "curve", report));
    KERF_TRY(kerf__check_ptr(params, 2, "params", report));
    for (i = 0; i <= curve->count; ++i) {
        if (!kerf__finite(params[i]))
            return kerf__fail(report, KERF_ERR_NONFINITE, 2, (long long)i, "parameter break %zu is not finite", i);
        if (i > 0 && !(params[i] > params[i - 1]))
            return kerf__fail(report, KERF_ERR_KNOTS, 2, (long long)i,
                              "parameter break %zu = %.17g does not increase", i, params[i]);
    }
    kerf__curve_set_params(curve, params);
    return kerf__done(report, KERF_OK);
}

size_t kerf_curve_segment_count(const kerf_curve *curve) { return curve ? curve->count : 0; }
size_t kerf_curve_dim(const kerf_curve *curve) { return curve ? curve->dim : 0; }
int kerf_curve_is_closed(const kerf_curve *curve) { return curve ? curve->closed : 0; }

int kerf_curve_is_rational(const kerf_curve *curve)
{
    size_t i;
    if (!curve) return 0;
    for (i = 0; i < curve->count; ++i)
        if (curve->rational[i]) return 1;
    return 0;
}

kerf_status kerf_curve_segment(const kerf_curve *curve, size_t i, kerf_bezier *out, double *a,
                               double *b, kerf_report *report)
{
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(curve, 1, "curve", report));
    if (i >= curve->count)
        return kerf__fail(report, KERF_ERR_DOMAIN, 2, (long long)i,
                          "segment %zu does not exist (the curve has %zu)", i, curve->count);
    KERF_TRY(kerf__check_ptr(out, 3, "out", report));
    out->degree = curve->degree[i];
    out->dim = curve->dim;
    out->points = curve->points + curve->offset[i] * curve->dim;
    out->weights = curve->rational[i] ? curve->weights + curve->offset[i] : NULL;
    if (a) *a = curve->params[i];
    if (b) *b = curve->params[i + 1];
    return kerf__done(report, KERF_OK);
}

size_t kerf__curve_locate(const kerf_curve *c, double t)
{
    size_t lo = 0, hi = c->count - 1; /* the answer lies in [lo, hi] */
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (t <= c->params[mid + 1])
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

static size_t max_degree(const kerf_curve *c)
{
    size_t i, p = 1;
    for (i = 0; i < c->count; ++i)
        if (c->degree[i] > p) p = c->degree[i];
    return p;
}

kerf_status kerf_curve_bspline_size(const kerf_curve *curve, size_t *degree, size_t *count,
                                    size_t *knot_count, kerf_report *report)
{
    size_t p;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(curve, 1, "curve", report));
    p = max_degree(curve);
    if (degree) *degree = p;
    if (count) *count = curve->count * p + 1;
    if (knot_count) *knot_count = curve->count * p + p + 2;
    return kerf__done(report, KERF_OK);
}

kerf_status kerf_curve_to_bspline(const kerf_curve *curve, double tol, double *out_points,
                                  double *out_weights, double *out_knots, kerf_report *report)
{
    size_t p, i, j, q, dim, rational, stride;
    double h[KERF_SEG_DOUBLES], e[KERF_SEG_DOUBLES], prev_end[KERF_HDIM];
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(curve, 1, "curve", report));
    if (!(tol >= 0.0) || !kerf__finite(tol))
        return kerf__fail(report, KERF_ERR_INVALID, 2, -1, "tol must be finite and >= 0");
    KERF_TRY(kerf__check_ptr(out_points, 3, "out_points", report));
    rational = (size_t)kerf_curve_is_rational(curve);
    if (rational) KERF_TRY(kerf__check_ptr(out_weights, 4, "out_weights", report));
    KERF_TRY(kerf__check_ptr(out_knots, 5, "out_knots", report));
    p = max_degree(curve);
    dim = curve->dim;
    stride = dim + rational;
    /* Check the joints first so nothing is written on error. */
    for (i = 0; i + 1 < curve->count; ++i) {
        const double *a = curve->points + (curve->offset[i] + curve->degree[i]) * dim;
        const double *b = curve->points + curve->offset[i + 1] * dim;
        double g = 0.0;
        for (q = 0; q < dim; ++q) g += (a[q] - b[q]) * (a[q] - b[q]);
        g = sqrt(g);
        if (g > tol) {
            if (report) report->residual = g;
            return kerf__fail(report, KERF_ERR_DEGENERATE, 1, (long long)i,
                              "segments %zu and %zu do not meet (gap %g > tol %g)", i, i + 1, g, tol);
        }
    }
    for (i = 0; i < curve->count; ++i) {
        kerf_bezier seg;
        size_t n = curve->degree[i];
        seg.degree = n;
        seg.dim = dim;
        seg.points = curve->points + curve->offset[i] * dim;
        seg.weights = rational ? curve->weights + curve->offset[i] : NULL;
        kerf__pack(&seg, h);
        kerf__elevate_rows(n, stride, h, p - n, e);
        if (rational && i > 0) {
            double scale = prev_end[dim] / e[dim];
            for (j = 0; j < (p + 1) * stride; ++j) e[j] *= scale;
        }
        for (j = 0; j <= p; ++j) {
            size_t row = i * p + j;
            double w = rational ? e[j * stride + dim] : 1.0;
            for (q = 0; q < dim; ++q) {
                double v = e[j * stride + q] / w;
                /* the joint point: average of both segments' end points */
                out_points[row * dim + q] = (j == 0 && i > 0) ? 0.5 * (out_points[row * dim + q] + v) : v;
            }
            if (rational) out_weights[row] = w;
        }
        memcpy(prev_end, e + p * stride, stride * sizeof(double));
    }
    for (j = 0; j <= p; ++j) out_knots[j] = curve->params[0];
    for (i = 1; i < curve->count; ++i)
        for (j = 0; j < p; ++j) out_knots[p + 1 + (i - 1) * p + j] = curve->params[i];
    for (j = 0; j <= p; ++j) out_knots[p + 1 + (curve->count - 1) * p + j] = curve->params[curve->count];
    return kerf__done(report, KERF_OK);
}

/* ---- continuity and knot multiplicities ----------------------------------- */

static void seg_view(const kerf_curve *c, size_t i, kerf_bezier *v)
{
    v->degree = c->degree[i];
    v->dim = c->dim;
    v->points = c->points + c->offset[i] * c->dim;
    v->weights = c->rational[i] ? c->weights + c->offset[i] : NULL;
}

int32_t kerf__joint_continuity(const kerf_curve *curve, size_t joint, double tol, double angle_tol, int32_t upto,
                               double *gap_out)
{
    kerf_bezier a, b;
    size_t i, j, n = curve->count, k, dim = curve->dim;
    double da[3 * KERF_MAX_DIM], db[3 * KERF_MAX_DIM], gap = 0, ta = 0, tb = 0, dot = 0, size = 0;
    i = joint;
    j = (joint + 1) % n;
    seg_view(curve, i, &a);
    seg_view(curve, j, &b);
    kerf_bezier_deriv(&a, 1, 1.0, da, NULL);
    kerf_bezier_deriv(&b, 1, 0.0, db, NULL);
    for (k = 0; k < dim; ++k) {
        gap += (da[k] - db[k]) * (da[k] - db[k]);
        ta += da[dim + k] * da[dim + k];
        tb += db[dim + k] * db[dim + k];
        dot += da[dim + k] * db[dim + k];
    }
    gap = sqrt(gap);
    if (gap_out) *gap_out = gap;
    if (gap > tol) return KERF_GAP;
    if (upto >= KERF_G1 && ta > 0 && tb > 0 && dim >= 2 && dim <= 3) {
        double cosang = dot / sqrt(ta * tb), cr2 = 0, ang;
        /* the angle from the cross product: accurate for small angles */
        if (dim == 2) {
            double c = da[2] * db[3] - da[3] * db[2];
            cr2 = c * c;
        } else {
            double c0 = da[4] * db[5] - da[5] * db[4], c1 = da[5] * db[3] - da[3] * db[5],
                   c2 = da[3] * db[4] - da[4] * db[3];
            cr2 = c0 * c0 + c1 * c1 + c2 * c2;
        }
        ang = atan2(sqrt(cr2 / (ta * tb)), cosang);
        if (ang <= angle_tol) {
            kerf_frame fa, fb;
            if (upto < KERF_G2) return KERF_G1;
            for (k = 0; k < (a.degree + 1) * dim; ++k) size = fmax(size, fabs(a.points[k]));
            if (kerf_bezier_frame(&a, 1.0, &fa, NULL) == KERF_OK && kerf_bezier_frame(&b, 0.0, &fb, NULL) == KERF_OK) {
                double scale = fmax(fmax(fabs(fa.curvature), fabs(fb.curvature)), size > 0 ? 1.0 / size : 0.0);
                if (fabs(fa.curvature - fb.curvature) <= angle_tol * scale) return KERF_G2;
            }
            return KERF_G1;
        }
    }
    return KERF_G0;
}

kerf_status kerf_curve_continuity(const kerf_curve *curve, size_t joint, double tol, double angle_tol,
                                  int32_t *g, kerf_report *report)
{
    double gap = 0.0;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(curve, 1, "curve", report));
    if (joint >= (curve->closed ? curve->count : curve->count - 1))
        return kerf__fail(report, KERF_ERR_DOMAIN, 2, (long long)joint, "joint %zu does not exist", joint);
    if (!(tol >= 0) || !(angle_tol >= 0) || !kerf__finite(tol) || !kerf__finite(angle_tol))
        return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "tolerances must be finite and >= 0");
    KERF_TRY(kerf__check_ptr(g, 5, "g", report));
    *g = kerf__joint_continuity(curve, joint, tol, angle_tol, KERF_G2, &gap);
    if (*g == KERF_GAP && report) report->residual = gap;
    return kerf__done(report, KERF_OK);
}

/* Joint i of the chain as homogeneous rows (degree p, stride values per
 * row): h[i + 1], the interval after it, set so that a G1 joint with
 * parallel homogeneous legs becomes C1; nonzero when the joint's knot can
 * go (the joint the neighbours imply lies within tol of it). */
static int joint_c1(const kerf_curve *curve, const double *rows, size_t p, size_t stride, size_t rational, size_t i,
                    double tol, double angle_tol, double *h)
{
    const double *J = rows + (i + 1) * p * stride, *A = J - stride, *B = J + stride;
    double la = 0, lb = 0, dotv = 0, cr = 0, dev = 0, wj;
    size_t q, dim = stride - rational;
    h[i + 1] = curve->params[i + 2] - curve->params[i + 1];
    if (p < 2) return 0;
    if (kerf__joint_continuity(curve, i, tol, angle_tol, KERF_G1, NULL) < KERF_G1) return 0;
    for (q = 0; q < stride; ++q) {
        double a = J[q] - A[q], b = B[q] - J[q];
        size_t r2;
        la += a * a;
        lb += b * b;
        dotv += a * b;
        /* |a|^2 |b|^2 sin^2 by Lagrange's identity, without cancellation */
        for (r2 = q + 1; r2 < stride; ++r2) {
            double m = a * (B[r2] - J[r2]) - (J[r2] - A[r2]) * b;
            cr += m * m;
        }
    }
    if (!(la > 0 && lb > 0 && dotv > 0) || cr > angle_tol * angle_tol * la * lb) return 0;
    la = sqrt(la);
    lb = sqrt(lb);
    h[i + 1] = h[i] * lb / la;
    /* the joint implied by the neighbours must be the joint: within tol */
    wj = rational ? J[dim] : 1.0;
    for (q = 0; q < dim; ++q) {
        double m = (h[i + 1] * A[q] + h[i] * B[q]) / (h[i] + h[i + 1]);
        double mw = rational ? (h[i + 1] * A[dim] + h[i] * B[dim]) / (h[i] + h[i + 1]) : 1.0;
        double d = m / mw - J[q] / wj;
        dev += d * d;
    }
    if (sqrt(dev) <= tol) return 1;
    h[i + 1] = curve->params[i + 2] - curve->params[i + 1];
    return 0;
}

kerf_status kerf_curve_to_nurbs(const kerf_curve *curve, double tol, double angle_tol, double *out_points,
                                double *out_weights, double *out_knots, size_t *count, size_t *knot_count,
                                kerf_report *report)
{
    size_t p, n, i, j, q, dim, stride, rational, np = 0, nk = 0;
    double *rows = NULL, *h = NULL, T = 0.0;
    unsigned char *removed = NULL;
    kerf_status st;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(curve, 1, "curve", report));
    if (!(angle_tol >= 0) || !kerf__finite(angle_tol))
        return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "angle_tol must be finite and >= 0");
    KERF_TRY(kerf__check_ptr(out_points, 4, "out_points", report));
    if (kerf_curve_is_rational(curve)) KERF_TRY(kerf__check_ptr(out_weights, 5, "out_weights", report));
    KERF_TRY(kerf__check_ptr(out_knots, 6, "out_knots", report));
    KERF_TRY(kerf__check_ptr(count, 7, "count", report));
    KERF_TRY(kerf__check_ptr(knot_count, 8, "knot_count", report));
    /* the plain conversion first: validates, checks the gaps, elevates, aligns weights */
    {
        size_t pp, cc, kk;
        kerf_curve_bspline_size(curve, &pp, &cc, &kk, NULL);
        rows = (double *)kerf__alloc(curve->has_alloc ? &curve->alloc : NULL, cc * (KERF_MAX_DIM + 1) * sizeof(double));
        h = (double *)kerf__alloc(curve->has_alloc ? &curve->alloc : NULL, (curve->count + 1) * sizeof(double));
        removed = (unsigned char *)kerf__alloc(curve->has_alloc ? &curve->alloc : NULL, curve->count + 1);
        if (!rows || !h || !removed) {
            st = kerf__fail(report, KERF_ERR_NOMEM, 1, -1, "out of memory");
            goto done;
        }
        {
            double *pts = rows, *w = rows + cc * KERF_MAX_DIM, *kn = h; /* scratch: points, weights */
            double *knots = (double *)kerf__alloc(curve->has_alloc ? &curve->alloc : NULL, kk * sizeof(double));
            if (!knots) {
                st = kerf__fail(report, KERF_ERR_NOMEM, 1, -1, "out of memory");
                goto done;
            }
            st = kerf_curve_to_bspline(curve, tol, pts, w, knots, report);
            kerf__free(curve->has_alloc ? &curve->alloc : NULL, knots);
            (void)kn;
            if (st < 0) goto done;
        }
        p = pp;
        n = curve->count;
        dim = curve->dim;
        rational = (size_t)kerf_curve_is_rational(curve);
        stride = dim + rational;
        /* homogeneous rows in place: rows[i] = (w P, w) */
        {
            double *pts = rows, *w = rows + cc * KERF_MAX_DIM;
            double *tmp = (double *)kerf__alloc(curve->has_alloc ? &curve->alloc : NULL, cc * stride * sizeof(double));
            if (!tmp) {
                st = kerf__fail(report, KERF_ERR_NOMEM, 1, -1, "out of memory");
                goto done;
            }
            for (i = 0; i < cc; ++i) {
                double ww = rational ? w[i] : 1.0;
                for (q = 0; q < dim; ++q) tmp[i * stride + q] = ww * pts[i * dim + q];
                if (rational) tmp[i * stride + dim] = ww;
            }
            memcpy(rows, tmp, cc * stride * sizeof(double));
            kerf__free(curve->has_alloc ? &curve->alloc : NULL, tmp);
        }
    }
    /* interval lengths: G1 joints with parallel homogeneous legs become C1 */
    h[0] = curve->params[1] - curve->params[0];
    for (i = 0; i + 1 < n; ++i)
        removed[i] = (unsigned char)joint_c1(curve, rows, p, stride, rational, i, tol, angle_tol, h);
    /* assemble: control points, skipping removed joints; knots */
    for (i = 0; i < n; ++i) {
        size_t first = (i == 0) ? 0 : 1;
        for (j = first; j <= p; ++j) {
            const double *r = rows + (i * p + j) * stride;
            if (j == p && i + 1 < n && removed[i]) continue;
            for (q = 0; q < dim; ++q) out_points[np * dim + q] = rational ? r[q] / r[dim] : r[q];
            if (rational && out_weights) out_weights[np] = r[dim];
            ++np;
        }
    }
    for (j = 0; j <= p; ++j) out_knots[nk++] = 0.0;
    for (i = 0; i + 1 < n; ++i) {
        T += h[i];
        for (j = 0; j < (removed[i] ? p - 1 : p); ++j) out_knots[nk++] = T;
    }
    T += h[n - 1];
    for (j = 0; j <= p; ++j) out_knots[nk++] = T;
    *count = np;
    *knot_count = nk;
    st = kerf__done(report, KERF_OK);
done:
    kerf__free(curve->has_alloc ? &curve->alloc : NULL, rows);
    kerf__free(curve->has_alloc ? &curve->alloc : NULL, h);
    kerf__free(curve->has_alloc ? &curve->alloc : NULL, removed);
    return st;
}

double kerf__curve_coord_max(const kerf_curve *c)
{
    size_t i, j;
    double m = 0.0;
    for (i = 0; i < kerf_curve_segment_count(c); ++i) {
        kerf_bezier s;
        kerf_curve_segment(c, i, &s, NULL, NULL, NULL);
        for (j = 0; j < (s.degree + 1) * s.dim; ++j) m = fmax(m, fabs(s.points[j]));
    }
    return m;
}
