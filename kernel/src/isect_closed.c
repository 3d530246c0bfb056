/*
 * isect_closed.c - intersections of lines and circular arcs in closed form,
 * for the trimming's pairs of raw pieces (kerf__intersect_pair): the
 * subdivision of intersect.c would find a tangential contact of a line and
 * an arc as a candidate every tol along the ~sqrt(8 R tol) where the two run
 * within tol, refine each, and overflow into "overlapping" (an offset line
 * touching a round join of the next part of a plotter mesh).  Each case
 * gives what the subdivision gives elsewhere (tests/internal checks them
 * against it); docs/algorithms/trimming.md, "Intersections".
 */
#include "internal.h"

/* Two straight integral segments that are not parallel: their crossing in
 * closed form into *out, as the subdivision and Newton would find it (the
 * crossing of the chords, within tol of both: parameters clamped to [0, 1]
 * and the nearer points' distance kept when within tol).  Returns the count
 * (0 or 1), -2 for parallel lines within tol of each other that overlap
 * along more than 2 tol (the curves run on one another: as the general
 * path's chord test finds them, whose boxes are only tol / 2 apart at most),
 * or -1 for parallel lines that touch (left to the general path). */
static int line_line(const kerf_bezier *a, const kerf_bezier *b, double tol, kerf_intersection *out)
{
    const double *a0 = a->points, *a1 = a->points + 2, *b0 = b->points, *b1 = b->points + 2;
    double u[2] = { a1[0] - a0[0], a1[1] - a0[1] }, v[2] = { b1[0] - b0[0], b1[1] - b0[1] };
    double w[2] = { b0[0] - a0[0], b0[1] - a0[1] }, den = u[0] * v[1] - u[1] * v[0];
    double lu = hypot(u[0], u[1]), lv = hypot(v[0], v[1]), x, y, pa[2], pb[2], dist;
    if (!(lu > 0 && lv > 0)) return -1;
    if (!(fabs(den) > 1e-12 * lu * lv)) {
        /* parallel: apart by more than tol, or end to end with a gap (no
         * common point); overlapping; touching: the general path */
        double off = fabs(w[0] * u[1] - w[1] * u[0]) / lu, p0 = (w[0] * u[0] + w[1] * u[1]) / lu;
        double p1 = p0 + (v[0] * u[0] + v[1] * u[1]) / lu, lo = fmin(p0, p1), hi = fmax(p0, p1);
        if (off > tol || lo > lu + tol || hi < -tol) return 0;
        return fmin(hi, lu) - fmax(lo, 0.0) > 2.0 * tol ? -2 : -1;
    }
    x = (w[0] * v[1] - w[1] * v[0]) / den;
    y = (w[0] * u[1] - w[1] * u[0]) / den;
    if (x < -tol / lu || x > 1 + tol / lu || y < -tol / lv || y > 1 + tol / lv) return 0;
    x = fmin(1.0, fmax(0.0, x));
    y = fmin(1.0, fmax(0.0, y));
    pa[0] = a0[0] + x * u[0];
    pa[1] = a0[1] + x * u[1];
    pb[0] = b0[0] + y * v[0];
    pb[1] = b0[1] + y * v[1];
    dist = hypot(pa[0] - pb[0], pa[1] - pb[1]);
    if (!(dist <= tol)) return 0;
    out->s = x;
    out->t = y;
    out->point[0] = 0.5 * (pa[0] + pb[0]);
    out->point[1] = 0.5 * (pa[1] + pb[1]);
    out->distance = dist;
    out->tangential = fabs(den) <= KERF_ISECT_TANGENT * lu * lv;
    return 1;
}

/* Whether b is an arc of a circle (a rational quadratic with |P1 - P0| =
 * |P2 - P1| and its middle at the radius), its centre and radius into C,
 * *R; tol the slack of those tests. */
static int circle_of(const kerf_bezier *b, double tol, double *C, double *R)
{
    const double *p0, *p1, *p2;
    double u[2], v[2], det, r0, r2, m[2], c0, c2;
    if (b->degree != 2 || !b->weights || b->dim != 2) return 0;
    p0 = b->points;
    p1 = b->points + 2;
    p2 = b->points + 4;
    u[0] = p1[0] - p0[0];
    u[1] = p1[1] - p0[1];
    v[0] = p1[0] - p2[0];
    v[1] = p1[1] - p2[1];
    /* (C - p0) . u = 0 and (C - p2) . v = 0 */
    det = u[0] * v[1] - u[1] * v[0];
    if (!(fabs(det) > 1e-12 * hypot(u[0], u[1]) * hypot(v[0], v[1]))) return 0;
    c0 = p0[0] * u[0] + p0[1] * u[1];
    c2 = p2[0] * v[0] + p2[1] * v[1];
    C[0] = (c0 * v[1] - u[1] * c2) / det;
    C[1] = (u[0] * c2 - c0 * v[0]) / det;
    r0 = hypot(p0[0] - C[0], p0[1] - C[1]);
    r2 = hypot(p2[0] - C[0], p2[1] - C[1]);
    kerf__eval_point(b, 0.5, m);
    *R = r0;
    return fabs(r0 - r2) <= tol && fabs(hypot(m[0] - C[0], m[1] - C[1]) - r0) <= tol;
}

/* The angle interval [lo, lo + len] of the arc b about C (len > 0);
 * returns 1 when it runs counter-clockwise from P0 (lo is P0's angle), 0
 * when clockwise (lo is P2's). */
static int arc_span(const kerf_bezier *b, const double *C, double *lo, double *len)
{
    const double *p0 = b->points, *p2 = b->points + 4;
    double m[2], a0, a2, am, s;
    kerf__eval_point(b, 0.5, m);
    a0 = atan2(p0[1] - C[1], p0[0] - C[0]);
    a2 = atan2(p2[1] - C[1], p2[0] - C[0]);
    am = atan2(m[1] - C[1], m[0] - C[0]);
    /* counter-clockwise from a0 to a2 through am, or the other way */
    s = a2 - a0;
    while (s < 0) s += 2 * KERF_PI;
    {
        double t = am - a0;
        while (t < 0) t += 2 * KERF_PI;
        if (t <= s) {
            *lo = a0;
            *len = s;
            return 1;
        }
        *lo = a2;
        *len = 2 * KERF_PI - s;
        return 0;
    }
}

/* Two arcs of one circle that share more than 2 tol of it: they overlap
 * (the subdivision would find a candidate every tol along the stretch, each
 * refined, before it overflowed -- round joins of a mesh's corners). */
static int arcs_overlap(const kerf_bezier *a, const kerf_bezier *b, double tol)
{
    double Ca[2], Cb[2], Ra, Rb, la, na, lb, nb, d, over;
    if (!circle_of(a, tol, Ca, &Ra) || !circle_of(b, tol, Cb, &Rb)) return 0;
    if (hypot(Ca[0] - Cb[0], Ca[1] - Cb[1]) > tol || fabs(Ra - Rb) > tol) return 0;
    arc_span(a, Ca, &la, &na);
    arc_span(b, Ca, &lb, &nb);
    d = lb - la;
    while (d < 0) d += 2 * KERF_PI;
    /* b starts d after a's start: the overlap of [0, na] and [d, d + nb] on
     * the circle (and of [d - 2 pi, d - 2 pi + nb]) */
    over = fmax(0.0, fmin(na, d + nb) - d) + fmax(0.0, fmin(na, d - 2 * KERF_PI + nb) - fmax(0.0, d - 2 * KERF_PI));
    return over * Ra > 2.0 * tol;
}

static double arc_param(const kerf_bezier *c, const double *C, double th, double slack);

/* Two arcs of one circle that do not overlap (arcs_overlap) meet only at
 * end points of one lying on the other: those, as tangential contacts
 * (one tangent line there).  -1 when a and b are no arcs of one circle.
 * The general path implicitised one arc's circle on the other, a
 * polynomial that is 0 up to rounding everywhere, and isolated its "roots"
 * to the bottom: 180 us per circle of four quarter arcs, two thirds of
 * offsetting 20 000 circles. */
static int same_circle(const kerf_bezier *a, const kerf_bezier *b, double tol, kerf_intersection *out, size_t cap)
{
    double Ca[2], Cb[2], Ra, Rb;
    int w = 0, k;
    if (!circle_of(a, tol, Ca, &Ra) || !circle_of(b, tol, Cb, &Rb)) return -1;
    if (hypot(Ca[0] - Cb[0], Ca[1] - Cb[1]) > tol || fabs(Ra - Rb) > tol || !(Ra > 0)) return -1;
    for (k = 0; k < 4 && (size_t)w < cap; ++k) {
        const kerf_bezier *on = k < 2 ? b : a, *from = k < 2 ? a : b;
        double u = (double)(k % 2), X[2], Y[2], t;
        int j, dup = 0;
        kerf__eval_point(from, u, X);
        t = arc_param(on, Ca, atan2(X[1] - Ca[1], X[0] - Ca[0]), tol / Ra);
        if (t < 0) continue;
        kerf__eval_point(on, t, Y);
        if (!(hypot(X[0] - Y[0], X[1] - Y[1]) <= tol)) continue;
        for (j = 0; j < w && !dup; ++j)
            dup = hypot(out[j].point[0] - 0.5 * (X[0] + Y[0]), out[j].point[1] - 0.5 * (X[1] + Y[1])) <= tol;
        if (dup) continue;
        out[w].s = k < 2 ? u : t;
        out[w].t = k < 2 ? t : u;
        out[w].point[0] = 0.5 * (X[0] + Y[0]);
        out[w].point[1] = 0.5 * (X[1] + Y[1]);
        out[w].distance = hypot(X[0] - Y[0], X[1] - Y[1]);
        out[w].tangential = 1;
        ++w;
    }
    return w;
}

/* The parameter of the arc c (about C, a circle_of arc) at the point of
 * the circle at angle th, or -1 when th is off the arc by more than slack
 * (radians).  The angle swept from P0 grows with t whatever the weights
 * (an arc of a circle is a monotone parametrisation of its angle): found by
 * bisection. */
static double arc_param(const kerf_bezier *c, const double *C, double th, double slack)
{
    double lo, len, a0 = atan2(c->points[1] - C[1], c->points[0] - C[0]), phi, t0 = 0.0, t1 = 1.0;
    int ccw = arc_span(c, C, &lo, &len), k;
    phi = ccw ? th - a0 : a0 - th;
    while (phi < -KERF_PI + 0.5 * len) phi += 2 * KERF_PI;
    while (phi > KERF_PI + 0.5 * len) phi -= 2 * KERF_PI;
    if (phi < -slack || phi > len + slack) return -1.0;
    if (phi <= 0.0) return 0.0;
    if (phi >= len) return 1.0;
    for (k = 0; k < 60 && t1 - t0 > 1e-16; ++k) {
        double t = 0.5 * (t0 + t1), q[2], f;
        kerf__eval_point(c, t, q);
        f = atan2(q[1] - C[1], q[0] - C[0]);
        f = ccw ? f - a0 : a0 - f;
        while (f < -KERF_PI + 0.5 * len) f += 2 * KERF_PI;
        while (f > KERF_PI + 0.5 * len) f -= 2 * KERF_PI;
        if (f < phi)
            t0 = t;
        else
            t1 = t;
    }
    return 0.5 * (t0 + t1);
}

/* A straight integral segment l against a circular arc c: their crossings
 * (or a tangential contact within tol) in closed form into out (s on l, t
 * on c; swapped when swap), as many as fit in cap.  -1 when c is not an arc
 * of a circle (left to the general path).  The subdivision found a
 * tangential contact as a candidate every tol along the stretch where the
 * two run within tol (~sqrt(8 R tol) long), each refined, and overflowed. */
static int line_arc(const kerf_bezier *l, const kerf_bezier *c, double tol, int swap, kerf_intersection *out,
                    size_t cap)
{
    double C[2], R, u[2], f[2], uu, h, foot, lu, ss[2], slack;
    int k, m = 0, w = 0, tangential;
    if (l->degree != 1 || l->weights || l->dim != 2 || !circle_of(c, 1e-9 * hypot(c->points[0], c->points[1]) + tol * 1e-3, C, &R))
        return -1;
    u[0] = l->points[2] - l->points[0];
    u[1] = l->points[3] - l->points[1];
    f[0] = l->points[0] - C[0];
    f[1] = l->points[1] - C[1];
    uu = u[0] * u[0] + u[1] * u[1];
    lu = sqrt(uu);
    if (!(lu > 0 && R > 0)) return -1;
    h = (f[0] * u[1] - f[1] * u[0]) / lu; /* signed distance of C from the line */
    if (fabs(h) > R + tol) return 0;
    foot = -(f[0] * u[0] + f[1] * u[1]) / uu;
    /* a contact where the two crossings would lie within 2 tol of each
     * other (or the line passes within tol outside the circle) */
    tangential = R * R - h * h <= tol * tol;
    if (tangential) {
        ss[0] = foot;
        m = 1;
    } else {
        double q = sqrt(R * R - h * h) / lu;
        ss[0] = foot - q;
        ss[1] = foot + q;
        m = 2;
    }
    slack = tol / R;
    for (k = 0; k < m && (size_t)w < cap; ++k) {
        /* (clamped to the segment: its end may lie within tol of the arc) */
        double s = fmin(1.0, fmax(0.0, ss[k])), X[2], Y[2], th, t;
        if (w > 0 && fabs(s - (swap ? out[w - 1].t : out[w - 1].s)) * lu <= tol) continue;
        X[0] = l->points[0] + s * u[0];
        X[1] = l->points[1] + s * u[1];
        th = atan2(X[1] - C[1], X[0] - C[0]);
        t = arc_param(c, C, th, slack);
        if (t < 0) continue;
        kerf__eval_point(c, t, Y);
        if (!(hypot(X[0] - Y[0], X[1] - Y[1]) <= tol)) continue;
        out[w].s = swap ? t : s;
        out[w].t = swap ? s : t;
        out[w].point[0] = 0.5 * (X[0] + Y[0]);
        out[w].point[1] = 0.5 * (X[1] + Y[1]);
        out[w].distance = hypot(X[0] - Y[0], X[1] - Y[1]);
        out[w].tangential = tangential;
        ++w;
    }
    return w;
}

/* A segment P of degree 2 .. KERF_ISECT_IMPLICIT_MAX (integral or rational)
 * against a circular arc c, by implicitisation: g(t) = |P(t) - C|^2 - R^2
 * in Bernstein form (degree 2n) has the crossings as its roots, and a
 * contact within tol (the curves touching, or passing within tol without
 * meeting) as a root of g' where ||P - C| - R| <= tol; each is kept where
 * its point lies on the arc's span, within tol of the arc (out: s on P, t
 * on c; swapped when swap).  -1 when c is no circle's arc or P is not such
 * a segment.  The subdivision took 25 000 - 38 000 pairs for one such
 * contact of a cubic's offset and a round join (trimming.md,
 * "Intersections"). */
#define KERF_ISECT_IMPLICIT_MAX 7
static int poly_arc(const kerf_bezier *P, const kerf_bezier *c, double tol, int swap, kerf_intersection *out,
                    size_t cap)
{
    double C[2], R, fx[KERF_ISECT_IMPLICIT_MAX + 1], fy[KERF_ISECT_IMPLICIT_MAX + 1], fw[KERF_ISECT_IMPLICIT_MAX + 1];
    double g[2 * KERF_ISECT_IMPLICIT_MAX + 1], gx[2 * KERF_ISECT_IMPLICIT_MAX + 1], dg[2 * KERF_ISECT_IMPLICIT_MAX];
    double roots[4 * KERF_ISECT_IMPLICIT_MAX + 2], ts[4 * KERF_ISECT_IMPLICIT_MAX + 2];
    size_t n = P->degree, m = 2 * n, nr = 0, nc = 0, k, nt = 0;
    int w = 0;
    if (P->dim != 2 || n < 2 || n > KERF_ISECT_IMPLICIT_MAX ||
        !circle_of(c, 1e-9 * hypot(c->points[0], c->points[1]) + tol * 1e-3, C, &R) || !(R > 0))
        return -1;
    /* (rational P: in homogeneous form, w^2 (|P - C|^2 - R^2), same roots) */
    for (k = 0; k <= n; ++k) {
        fw[k] = P->weights ? P->weights[k] : 1.0;
        fx[k] = fw[k] * (P->points[2 * k] - C[0]);
        fy[k] = fw[k] * (P->points[2 * k + 1] - C[1]);
    }
    kerf__bern_mul(n, fx, n, fx, g);
    kerf__bern_mul(n, fy, n, fy, gx);
    for (k = 0; k <= m; ++k) g[k] += gx[k];
    kerf__bern_mul(n, fw, n, fw, gx);
    for (k = 0; k <= m; ++k) g[k] -= R * R * gx[k];
    for (k = 0; k < m; ++k) dg[k] = (double)m * (g[k + 1] - g[k]);
    if (kerf_bernstein_roots(m, g, 1e-14, roots, sizeof roots / sizeof roots[0] / 2, &nr, NULL) < 0) return -1;
    for (k = 0; k < nr; ++k) ts[nt++] = roots[k];
    if (kerf_bernstein_roots(m - 1, dg, 1e-14, roots, sizeof roots / sizeof roots[0] / 2, &nc, NULL) < 0) return -1;
    for (k = 0; k < nc; ++k) {
        double X[2];
        kerf__eval_point(P, roots[k], X);
        if (fabs(hypot(X[0] - C[0], X[1] - C[1]) - R) <= tol) ts[nt++] = roots[k];
    }
    ts[nt++] = 0.0; /* (the ends: one may lie within tol of the arc) */
    ts[nt++] = 1.0;
    for (k = 0; k < nt && (size_t)w < cap; ++k) {
        double X[2], Y[2], D[4], T[2], th, t, dist, cr;
        int j, dup = 0;
        kerf__eval_point(P, ts[k], X);
        th = atan2(X[1] - C[1], X[0] - C[0]);
        t = arc_param(c, C, th, tol / R);
        if (t < 0) continue;
        kerf__eval_point(c, t, Y);
        dist = hypot(X[0] - Y[0], X[1] - Y[1]);
        if (!(dist <= tol)) continue;
        for (j = 0; j < w && !dup; ++j)
            dup = hypot(out[j].point[0] - 0.5 * (X[0] + Y[0]), out[j].point[1] - 0.5 * (X[1] + Y[1])) <= tol;
        if (dup) continue;
        kerf_bezier_deriv(P, 1, ts[k], D, NULL);
        T[0] = -(Y[1] - C[1]); /* the arc's tangent direction (either way) */
        T[1] = Y[0] - C[0];
        cr = D[2] * T[1] - D[3] * T[0];
        out[w].s = swap ? t : ts[k];
        out[w].t = swap ? ts[k] : t;
        out[w].point[0] = 0.5 * (X[0] + Y[0]);
        out[w].point[1] = 0.5 * (X[1] + Y[1]);
        out[w].distance = dist;
        out[w].tangential = fabs(cr) <= KERF_ISECT_TANGENT * hypot(D[2], D[3]) * hypot(T[0], T[1]);
        ++w;
    }
    return w;
}

/* Which closed form applies: two straight integral segments; two arcs of
 * one circle that overlap (only that: -1); a straight segment and an arc;
 * a polynomial segment and an arc. */
size_t kerf__intersect_closed(const kerf_bezier *a, const kerf_bezier *b, double tol, kerf_intersection *out,
                              size_t cap)
{
    if (a->degree == 1 && b->degree == 1 && !a->weights && !b->weights && a->dim == 2 && cap > 0) {
        int got = line_line(a, b, tol, out);
        if (got >= 0) return (size_t)got;
        if (got == -2) return (size_t)-1;
    }
    if (arcs_overlap(a, b, tol)) return (size_t)-1;
    if (cap > 0 && a->degree == 2 && b->degree == 2 && a->weights && b->weights) {
        int got = same_circle(a, b, tol, out, cap);
        if (got >= 0) return (size_t)got;
    }
    if (cap > 0 && (a->degree == 1) != (b->degree == 1)) {
        int got = a->degree == 1 ? line_arc(a, b, tol, 0, out, cap) : line_arc(b, a, tol, 1, out, cap);
        if (got >= 0) return (size_t)got;
    }
    if (cap > 0 && a->degree >= 2 && b->degree == 2 && b->weights) {
        int got = poly_arc(a, b, tol, 0, out, cap);
        if (got >= 0) return (size_t)got;
    }
    if (cap > 0 && b->degree >= 2 && a->degree == 2 && a->weights) {
        int got = poly_arc(b, a, tol, 1, out, cap);
        if (got >= 0) return (size_t)got;
    }
    return KERF__ISECT_OPEN;
}
