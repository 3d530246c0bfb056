/*
 * regular.c - chains whose segments all have a tangent at their ends.
 *
 * Fonts, icons and PDF imports are full of cubics with coincident control
 * points (P0 = P1, P1 = P2 = P3) and of zero-length segments.  They are
 * smooth curves: where r' vanishes at an end, the tangent there is the limit
 * direction, that of the first derivative that does not vanish.  The offset
 * driver and the trimming need r' != 0 at every end, so such a chain is
 * replaced by a copy (docs/algorithms/offset-curves.md, "Degenerate ends"):
 *   - a segment whose control points all lie within h of its start is
 *     dropped, and the next segment starts where the previous one ended;
 *   - at an end where r' vanishes, the segment is split at the parameter tau
 *     where the chord to the end shrinks below h, and the short piece is
 *     replaced by the quadratic with the limit tangent at the end and the
 *     segment's tangent at tau (a line when the two tangents are parallel).
 * The copy moves no point by more than h, keeps the parameter breaks of
 * the original segments, and is G1 wherever the original is.
 */
#include <string.h>

#include "internal.h"

/* |r'| below this fraction of a segment's control-polygon size counts as
 * zero: coincident control points written out in decimal differ by about
 * 1e-16 of the coordinates; 1e-12 leaves 4 digits of margin above that and
 * stays far below any real control leg. */
#define KERF_REG_SPEED_REL 1e-12
/* Halvings of tau at most (tau >= 2^-60: below that the piece is not
 * representable next to its end anyway). */
#define KERF_REG_MAX_HALVINGS 60

typedef struct {
    size_t n, dim, stride;
    int rational;
    double h[KERF_SEG_DOUBLES];
} rows;

static void rows_of(const kerf_bezier *b, rows *r)
{
    r->n = b->degree;
    r->dim = b->dim;
    r->rational = b->weights != NULL;
    r->stride = kerf__pack(b, r->h);
}

static void rows_reverse(rows *r)
{
    size_t i, k, s = r->stride;
    for (i = 0; i < (r->n + 1) / 2; ++i)
        for (k = 0; k < s; ++k) {
            double t = r->h[i * s + k];
            r->h[i * s + k] = r->h[(r->n - i) * s + k];
            r->h[(r->n - i) * s + k] = t;
        }
}

static double size_of(const rows *r)
{
    double lo[KERF_MAX_DIM], hi[KERF_MAX_DIM], ext = 0.0, p[KERF_MAX_DIM];
    size_t i, k;
    for (i = 0; i <= r->n; ++i) {
        kerf__unpack(1, r->dim, r->rational, r->h + i * r->stride, p, NULL);
        for (k = 0; k < r->dim; ++k) {
            lo[k] = i ? fmin(lo[k], p[k]) : p[k];
            hi[k] = i ? fmax(hi[k], p[k]) : p[k];
        }
    }
    for (k = 0; k < r->dim; ++k) ext = fmax(ext, hi[k] - lo[k]);
    return ext;
}

static double norm(const double *v, size_t dim)
{
    double s = 0.0;
    size_t k;
    for (k = 0; k < dim; ++k) s += v[k] * v[k];
    return sqrt(s);
}

/* Whether r' vanishes at t = 0. */
static int start_degenerate(const rows *r, double size)
{
    double d[2 * KERF_MAX_DIM];
    kerf__deriv_rows(r->n, r->dim, r->rational, r->h, 1, 0.0, d);
    return norm(d + r->dim, r->dim) <= KERF_REG_SPEED_REL * size;
}

/* The limit tangent at t = 0: the first derivative that does not vanish. */
static int limit_tangent(const rows *r, double size, double *tg)
{
    double d[(KERF_MAX_DEGREE + 1) * KERF_MAX_DIM];
    size_t k, q;
    kerf__deriv_rows(r->n, r->dim, r->rational, r->h, r->n, 0.0, d);
    for (k = 2; k <= r->n; ++k) {
        double L = norm(d + k * r->dim, r->dim);
        if (L > KERF_REG_SPEED_REL * size) {
            for (q = 0; q < r->dim; ++q) tg[q] = d[k * r->dim + q] / L;
            return 1;
        }
    }
    return 0;
}

/* Output being built: segments' rows and their parameter breaks. */
typedef struct {
    const kerf_allocator *alloc;
    rows *seg;
    double *par; /* par[i]: start of segment i; par[count]: the end */
    size_t count, cap;
} build;

static int push(build *b, const rows *r, double t0)
{
    if (b->count == b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 8;
        rows *s = (rows *)kerf__enlarge(b->alloc, b->seg, b->count, cap, sizeof *s);
        double *p;
        if (!s) return -1;
        b->seg = s;
        p = (double *)kerf__enlarge(b->alloc, b->par, b->count, cap + 1, sizeof *p);
        if (!p) return -1;
        b->par = p;
        b->cap = cap;
    }
    b->seg[b->count] = *r;
    b->par[b->count++] = t0;
    return 0;
}

/* piece := the quadratic p0, mid, e (a line p0, e when mid is NULL), in
 * the packed form of its segment's kind (weights 1 when rational). */
static void set_piece(rows *piece, const double *p0, const double *mid, const double *e, size_t dim)
{
    double pts[3 * KERF_MAX_DIM], w[3] = { 1.0, 1.0, 1.0 };
    kerf_bezier q;
    size_t k, n = mid ? 2 : 1;
    for (k = 0; k < dim; ++k) {
        pts[k] = p0[k];
        if (mid) pts[dim + k] = mid[k];
        pts[n * dim + k] = e[k];
    }
    q.degree = n;
    q.dim = dim;
    q.points = pts;
    q.weights = piece->rational ? w : NULL;
    piece->n = n;
    kerf__pack(&q, piece->h);
}

/* The short piece at the start of r (r' = 0 there) as a quadratic or a
 * line into *piece, the rest into *rest; tau: the split parameter. */
static void split_start(const rows *r, double size, double h, rows *piece, rows *rest, double *tau)
{
    double left[KERF_SEG_DOUBLES], p0[KERF_MAX_DIM], e[KERF_MAX_DIM], t0[KERF_MAX_DIM], t1[KERF_MAX_DIM];
    double d[2 * KERF_MAX_DIM], chord[KERF_MAX_DIM];
    size_t k, i, dim = r->dim;
    double t = 0.25;
    for (i = 0; i < KERF_REG_MAX_HALVINGS; ++i, t *= 0.5) {
        kerf__split_rows(r->n, r->stride, r->h, t, left, rest->h);
        kerf__unpack(1, dim, r->rational, rest->h, e, NULL);
        kerf__unpack(1, dim, r->rational, r->h, p0, NULL);
        for (k = 0; k < dim; ++k) chord[k] = e[k] - p0[k];
        if (norm(chord, dim) <= h) break;
    }
    *tau = t;
    rest->n = r->n;
    rest->dim = dim;
    rest->rational = r->rational;
    rest->stride = r->stride;
    kerf__deriv_rows(rest->n, dim, rest->rational, rest->h, 1, 0.0, d);
    {
        double L = norm(d + dim, dim);
        for (k = 0; k < dim; ++k) t1[k] = L > 0.0 ? d[dim + k] / L : 0.0;
    }
    if (!limit_tangent(r, size, t0)) memcpy(t0, t1, sizeof t0);
    /* the quadratic's middle point: p0 + s t0 = e - u t1 (least squares in
     * the plane of the two tangents), kept when 0 < s, u < 2 |chord| */
    {
        double a = 0.0, bb = 0.0, c = 0.0, f0 = 0.0, f1 = 0.0, det, s, u, L = norm(chord, dim);
        for (k = 0; k < dim; ++k) {
            a += t0[k] * t0[k];
            bb += t0[k] * t1[k];
            c += t1[k] * t1[k];
            f0 += t0[k] * chord[k];
            f1 += t1[k] * chord[k];
        }
        det = a * c - bb * bb;
        s = det > 1e-18 ? (f0 * c - bb * f1) / det : -1.0;
        u = det > 1e-18 ? (a * f1 - bb * f0) / det : -1.0;
        piece->dim = dim;
        piece->rational = r->rational;
        piece->stride = dim + (size_t)r->rational;
        if (s > 0.0 && u > 0.0 && s < 2.0 * L && u < 2.0 * L) {
            double mid[KERF_MAX_DIM];
            for (k = 0; k < dim; ++k) mid[k] = p0[k] + s * t0[k];
            set_piece(piece, p0, mid, e, dim);
        } else {
            set_piece(piece, p0, NULL, e, dim);
        }
    }
    /* the piece ends exactly where the rest starts */
    memcpy(piece->h + piece->n * piece->stride, rest->h, rest->stride * sizeof(double));
    if (piece->rational) {
        /* the rest's start row is homogeneous (w p, w): make the piece's end
         * row the same point with weight 1 */
        double w = rest->h[dim];
        for (k = 0; k < dim; ++k) piece->h[piece->n * piece->stride + k] = rest->h[k] / w;
        piece->h[piece->n * piece->stride + dim] = 1.0;
    }
}

/* Segment r on [a, b] into the build, its degenerate ends replaced. */
static int add_segment(build *out, rows r, double a, double b, double h)
{
    double size = size_of(&r), tau;
    rows piece, rest;
    int end_bad;
    if (start_degenerate(&r, size)) {
        split_start(&r, size, h, &piece, &rest, &tau);
        if (push(out, &piece, a) != 0) return -1;
        a += tau * (b - a);
        r = rest;
    }
    rows_reverse(&r);
    end_bad = start_degenerate(&r, size);
    if (!end_bad) {
        rows_reverse(&r);
        return push(out, &r, a);
    }
    split_start(&r, size, h, &piece, &rest, &tau);
    rows_reverse(&rest);
    rows_reverse(&piece);
    if (push(out, &rest, a) != 0) return -1;
    return push(out, &piece, b - tau * (b - a));
}

/* Whether every control point of r lies within h of its first. */
static int tiny(const rows *r, double h)
{
    double p0[KERF_MAX_DIM], p[KERF_MAX_DIM], v[KERF_MAX_DIM];
    size_t i, k;
    kerf__unpack(1, r->dim, r->rational, r->h, p0, NULL);
    for (i = 1; i <= r->n; ++i) {
        kerf__unpack(1, r->dim, r->rational, r->h + i * r->stride, p, NULL);
        for (k = 0; k < r->dim; ++k) v[k] = p[k] - p0[k];
        if (norm(v, r->dim) > h) return 0;
    }
    return 1;
}

/* Move the first point of r to p (a Cartesian point). */
static void set_start(rows *r, const double *p)
{
    size_t k;
    double w = r->rational ? r->h[r->dim] : 1.0;
    for (k = 0; k < r->dim; ++k) r->h[k] = w * p[k];
}

static kerf_status assemble(build *b, const kerf_curve *curve, const kerf_allocator *alloc, kerf_curve **out)
{
    kerf_bezier *views = (kerf_bezier *)kerf__alloc(alloc, b->count * sizeof *views);
    double *pts = (double *)kerf__alloc(alloc, b->count * (KERF_MAX_DEGREE + 1) * (KERF_MAX_DIM + 1) * sizeof *pts);
    size_t i, dim = kerf_curve_dim(curve);
    kerf_status st = KERF_ERR_NOMEM;
    if (views && pts) {
        for (i = 0; i < b->count; ++i) {
            rows *r = &b->seg[i];
            double *p = pts + i * (KERF_MAX_DEGREE + 1) * (KERF_MAX_DIM + 1);
            double *w = p + (KERF_MAX_DEGREE + 1) * KERF_MAX_DIM;
            views[i].degree = r->n;
            views[i].dim = dim;
            kerf__unpack(r->n + 1, dim, r->rational, r->h, p, r->rational ? w : NULL);
            views[i].points = p;
            views[i].weights = r->rational ? w : NULL;
        }
        st = kerf_curve_from_beziers(b->count, views, kerf_curve_is_closed(curve), alloc, out, NULL);
        if (st >= 0) kerf__curve_set_params(*out, b->par);
    }
    kerf__free(alloc, views);
    kerf__free(alloc, pts);
    return st;
}

kerf_status kerf__curve_regular(const kerf_curve *curve, double h, const kerf_allocator *alloc, kerf_curve **out)
{
    size_t i, n = kerf_curve_segment_count(curve), kept = 0;
    build b;
    kerf_status st;
    int need = 0;
    double end[KERF_MAX_DIM];
    *out = NULL;
    for (i = 0; i < n && !need; ++i) {
        kerf_bezier s;
        rows r;
        double size;
        kerf_curve_segment(curve, i, &s, NULL, NULL, NULL);
        rows_of(&s, &r);
        size = size_of(&r);
        need = tiny(&r, h) || start_degenerate(&r, size);
        rows_reverse(&r);
        need = need || start_degenerate(&r, size);
    }
    if (!need) return KERF_OK;
    memset(&b, 0, sizeof b);
    b.alloc = alloc;
    for (i = 0; i < n; ++i) {
        kerf_bezier s;
        rows r;
        double a, bb;
        kerf_curve_segment(curve, i, &s, &a, &bb, NULL);
        rows_of(&s, &r);
        if (tiny(&r, h) && kept + (n - i) > 1) continue;
        if (kept) set_start(&r, end);
        if (add_segment(&b, r, a, bb, h) != 0) goto nomem;
        ++kept;
        {
            rows *last = &b.seg[b.count - 1];
            kerf__unpack(1, last->dim, last->rational, last->h + last->n * last->stride, end, NULL);
        }
        b.par[b.count] = bb;
    }
    if (b.count == 0) {
        kerf__free(alloc, b.seg);
        kerf__free(alloc, b.par);
        return KERF_OK;
    }
    if (kerf_curve_is_closed(curve)) {
        /* the chain closes where the first kept segment starts */
        double p0[KERF_MAX_DIM];
        rows *last = &b.seg[b.count - 1];
        size_t k;
        double w = last->rational ? last->h[last->n * last->stride + last->dim] : 1.0;
        kerf__unpack(1, b.seg[0].dim, b.seg[0].rational, b.seg[0].h, p0, NULL);
        for (k = 0; k < last->dim; ++k) last->h[last->n * last->stride + k] = w * p0[k];
    }
    st = assemble(&b, curve, alloc, out);
    kerf__free(alloc, b.seg);
    kerf__free(alloc, b.par);
    return st;
nomem:
    kerf__free(alloc, b.seg);
    kerf__free(alloc, b.par);
    return KERF_ERR_NOMEM;
}
