/*
 * internal.h - private helpers shared by the kernel's modules: report
 * handling, input validation, homogeneous-coordinate packing, small dense
 * kernels.  Never installed; nothing here is part of the ABI.
 */
#ifndef KERF_INTERNAL_H
#define KERF_INTERNAL_H

#include <math.h>
#include <stddef.h>

#include "kerf/kerf.h"

/* Homogeneous stride: dim coordinates plus a weight. */
#define KERF_HDIM (KERF_MAX_DIM + 1)
/* Room for one segment's control points in homogeneous form. */
#define KERF_SEG_DOUBLES ((KERF_MAX_DEGREE + 1) * KERF_HDIM)

#if defined(__GNUC__)
#  define KERF_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#  define KERF_PRINTF(a, b)
#endif

/* Start a call: reset the report (if any).  Returns KERF_ERR_VERSION for an
 * uninitialised report, else KERF_OK. */
kerf_status kerf__begin(kerf_report *r);
/* Record an error or warning with its argument position, index and message. */
kerf_status kerf__fail(kerf_report *r, kerf_status s, int argument, long long index,
                       const char *fmt, ...) KERF_PRINTF(5, 6);
/* Record success (status may be a warning already described, or KERF_OK). */
kerf_status kerf__done(kerf_report *r, kerf_status s);

#define KERF_BEGIN(r)                                  \
    do {                                               \
        kerf_status kerf__s0 = kerf__begin(r);         \
        if (kerf__s0 != KERF_OK) return kerf__s0;      \
    } while (0)

#define KERF_TRY(expr)                                 \
    do {                                               \
        kerf_status kerf__s1 = (expr);                 \
        if (kerf__s1 < 0) return kerf__s1;             \
    } while (0)

/* Validation.  `arg` is the 1-based argument position used in the report. */
kerf_status kerf__check_bezier(const kerf_bezier *c, int arg, kerf_report *r);
kerf_status kerf__check_bspline(const kerf_bspline *s, int arg, kerf_report *r);
kerf_status kerf__check_param(double t, double lo, double hi, int arg, long long index,
                              kerf_report *r);
kerf_status kerf__check_ptr(const void *p, int arg, const char *name, kerf_report *r);
/* A coordinate or knot (NONFINITE, RANGE beyond KERF_COORD_MAX; `what`
 * and index name the element), a weight (also WEIGHT), a distance or
 * tolerance (`name`). */
kerf_status kerf__check_coord(double x, int arg, long long index, const char *what, kerf_report *r);
kerf_status kerf__check_weight(double w, int arg, long long index, kerf_report *r);
kerf_status kerf__check_length(double x, int arg, const char *name, kerf_report *r);
/* The smallest tolerance the offsets take, as a fraction of the largest
 * coordinate of input and offset (|x| + |d|): a circle of radius 1e8
 * offset at 1e-15 of it gave nothing, at 1e-14 the right loop (the
 * trimming's intersections work to tol / 1e4); a factor 10 above that
 * (test_trim.cpp, "tolerances the coordinates cannot resolve are
 * refused"). */
#define KERF_TOL_REL_MIN 1e-13
/* kerf_curve_offset's floor, lower: the trimming's raw offsets run at down
 * to 0.02 of its tolerance (KERF_TRIM_RAW_MIN). */
#define KERF_OFFSET_TOL_REL_MIN 1e-15

/* Pack a segment into homogeneous rows (w*P, w) of stride dim+1, or plain
 * rows of stride dim when integral.  Returns the stride. */
size_t kerf__pack(const kerf_bezier *c, double *h);
/* Unpack homogeneous rows back into points (and weights when rational). */
void kerf__unpack(size_t count, size_t dim, int rational, const double *h, double *points,
                  double *weights);

/* kerf_curve_continuity without its argument checks (a joint that exists,
 * finite tolerances), deciding only up to `upto` (KERF_G0, G1 or G2: a G1
 * joint is not tested for G2 when upto is KERF_G1); gap (not NULL): the
 * distance between the two end points. */
int32_t kerf__joint_continuity(const kerf_curve *curve, size_t joint, double tol, double angle_tol, int32_t upto,
                               double *gap);
/* kerf_bezier_eval without its argument checks, for segments the kernel
 * made or has validated. */
void kerf__eval_point(const kerf_bezier *curve, double t, double *out);
/* de Casteljau on stride-`stride` rows in place-free form: value at t. */
void kerf__decasteljau(size_t degree, size_t stride, const double *h, double t, double *out);
/* Split rows h at t into left and right (each (degree+1)*stride). */
void kerf__split_rows(size_t degree, size_t stride, const double *h, double t, double *left,
                      double *right);
/* Derivatives 0..order at t of packed rows (see kerf__pack) into out
 * ((order+1)*dim doubles, Cartesian). */
void kerf__deriv_rows(size_t n, size_t dim, int rational, const double *h, size_t order,
                      double t, double *out);
/* Elevate packed rows of degree n by r into out (degree n + r). */
void kerf__elevate_rows(size_t n, size_t stride, const double *h, size_t r, double *out);
/* Binomial coefficient as a double (exact for n <= 60). */
double kerf__binom(size_t n, size_t k);
/* The binomial row C(n, 0..n) into row (n + 1 doubles), by
 * C(n, i + 1) = C(n, i) (n - i) / (i + 1): exact for n <= 56 (checked
 * against integer arithmetic), relative error below 1e-14 up to n = 256. */
void kerf__binom_row(size_t n, double *row);
/* A Bernstein polynomial c (degree n <= KERF_ROOTS_MAX_DEGREE) split at 1/2
 * into the coefficients of its halves (left[n] = right[0]: the midpoint
 * value). */
void kerf__bern_halve(size_t n, const double *c, double *left, double *right);
/* Bernstein product: f (degree a) times g (degree b) -> out (degree a+b);
 * a, b <= KERF_ROOTS_MAX_DEGREE. */
void kerf__bern_mul(size_t a, const double *f, size_t b, const double *g, double *out);
/* The signed area of closed planar chain c (counter-clockwise > 0), its
 * coordinates taken from its first point (area.c; no checks). */
double kerf__curve_area(const kerf_curve *c);

/* Allocation through the optional allocator. */
void *kerf__alloc(const kerf_allocator *a, size_t size);
void kerf__free(const kerf_allocator *a, void *p);
/* A block of cap elements of elem bytes holding the first `used` of old,
 * which is freed; NULL when out of memory (old kept).  The growing arrays'
 * step: p = kerf__enlarge(a, p, n, 2 * cap, sizeof *p). */
void *kerf__enlarge(const kerf_allocator *a, void *old, size_t used, size_t cap, size_t elem);

/* Least squares core with caller-provided workspace (see lsq.c). */
size_t kerf__lsq_work_size(size_t rows, size_t cols, size_t rhs, size_t constraints);
kerf_status kerf__lsq_core(size_t rows, size_t cols, const double *a, size_t rhs,
                           const double *b, size_t constraints, const double *c,
                           const double *d, double *work, double *x, kerf_report *r);

/* Local Bézier segment of a valid spline on the span containing t.  Writes
 * homogeneous (or plain) rows into h, the span [*a, *b], returns the stride. */
size_t kerf__bspline_span_bezier(const kerf_bspline *s, double t, double *h, double *a,
                                 double *b);

/* The segment of a curve that chain parameter t falls in: the first i with
 * t <= params[i + 1] (the last segment past the end), by bisection. */
size_t kerf__curve_locate(const kerf_curve *c, double t);
/* Replace a curve's parameter breaks (count + 1 increasing values). */
void kerf__curve_set_params(kerf_curve *c, const double *params);
/* The largest magnitude of a curve's control point coordinates (the
 * offsets' tolerance floors, KERF_TOL_REL_MIN). */
double kerf__curve_coord_max(const kerf_curve *c);

#define KERF_PI 3.14159265358979323846

/* Global distance from q to a set of planar chains (box-pruned nearest
 * points; see offset_check.c). */
double kerf__curves_distance(const kerf_curve *const *curves, size_t count, const double *q);
/* Whether q lies within r of the curve (a valid Bezier, r > 0) at a point
 * where the distance is stationary -- q on one of its normals, nearer than r:
 * the band swept by its normals -- or at an end point not in skip_ends
 * (bit 0: t = 0, bit 1: t = 1), whose disc then counts whole. */
int kerf__bezier_band(const kerf_bezier *curve, const double *q, double r, unsigned skip_ends);
/* Work buffers of kerf__intersect_pair, allocated once by its caller for
 * any number of calls (kerf__isect_work_free releases them). */
typedef struct kerf__isect_work kerf__isect_work;
kerf__isect_work *kerf__isect_work_new(const kerf_allocator *alloc);
void kerf__isect_work_free(kerf__isect_work *w);
/* |A' x B'| <= this |A'| |B'| marks a tangential contact (intersect.c,
 * isect_closed.c). */
#define KERF_ISECT_TANGENT 1e-6
/* Intersections of a and b (planar, no shared joint) in closed form where
 * they are two lines, a line and a circular arc, or two overlapping arcs of
 * one circle (isect_closed.c): the count written into out (at most cap),
 * (size_t)-1 for an overlap, KERF__ISECT_OPEN when no closed form applies. */
#define KERF__ISECT_OPEN ((size_t)-2)
size_t kerf__intersect_closed(const kerf_bezier *a, const kerf_bezier *b, double tol, kerf_intersection *out,
                              size_t cap);
/* Intersections of two planar segments sharing a joint (see intersect.c). */
size_t kerf__intersect_pair(const kerf_bezier *a, const kerf_bezier *b, double tol, int joint, double scale,
                            kerf__isect_work *work, kerf_intersection *out, size_t cap);

/* How far (a fraction of the offset tolerance) the offset and the trimming
 * may move the input to replace degenerate segment ends (regular.c): small
 * enough to vanish against tol, large enough that the replaced pieces stay
 * far above the intersection tolerance (tol / 1e4). */
#define KERF_REG_MOVE 1e-3
/* A copy of curve whose segments have r' != 0 at both ends (regular.c):
 * segments within h of a point dropped, degenerate ends replaced, no point
 * moved by more than h; *out = NULL when the curve needs no change.
 * KERF_OK or KERF_ERR_NOMEM. */
kerf_status kerf__curve_regular(const kerf_curve *curve, double h, const kerf_allocator *alloc, kerf_curve **out);
/* Chords per segment, at least, of the polygons the trimming's side tests
 * count windings on (trim/classify.c, closed_index). */
#define KERF_NEST_SAMPLES 32

/* Winding number of closed chain c about q, exact: each segment's crossings
 * of the ray from q by its ends where its control box lies right of q,
 * halved where the box holds q (nesting.c; a polyline of 32 chords a
 * segment was 0.15 inside a circle of radius 500 drawn in four arcs, and a
 * ring 0.1 wide nested wrong). */
int kerf__winding(const kerf_curve *c, const double *q);

/* The segment of chain c holding chain parameter t, into *s, and t's
 * parameter on it, clamped to [0, 1] (nesting.c). */
double kerf__chain_locate(const kerf_curve *c, double t, kerf_bezier *s);

/* Whether closed chain inner lies inside closed chain outer within tol:
 * points of each of inner's pieces between its sorted chain parameters cuts
 * (ncuts of them; none: the whole loop is one piece) lie inside outer or
 * within tol of it (nesting.c). */
int kerf__loop_within(const kerf_curve *inner, const double *cuts, size_t ncuts, const kerf_curve *outer,
                      double tol);

/* A copy of a closed planar loop with its zero-width spikes folded away
 * (spikes.c): where the shorter arm of a joint lies within h of the longer
 * one, it is removed and the longer one cut where it comes nearest; no point
 * of the loop's closure moves by more than h.  *out = NULL when there is
 * nothing to fold (open or spatial chains) and when the loop folds away
 * whole: then *flat = 1 (it bounds nothing: a line drawn there and back).
 * KERF_OK or KERF_ERR_NOMEM. */
kerf_status kerf__loop_unspiked(const kerf_curve *curve, double h, const kerf_allocator *alloc, kerf_curve **out,
                                int *flat);

/* A static R-tree over n boxes (xmin, ymin, xmax, ymax each; boxtree.c),
 * for candidate searches.  NULL when out of memory. */
typedef struct kerf__boxtree kerf__boxtree;
kerf__boxtree *kerf__boxtree_new(const double *boxes, size_t n, const kerf_allocator *alloc);
void kerf__boxtree_free(kerf__boxtree *t);
/* fn(ctx, id) for every box that overlaps q (closed boxes), in tree order,
 * until fn returns nonzero: that value is returned (else 0). */
int kerf__boxtree_query(const kerf__boxtree *t, const double *q, int (*fn)(void *ctx, size_t id), void *ctx);
/* The same for every box nearer than r to the point p (a node farther is
 * not entered: a query of a disc, where the box about it visits every node
 * of its corners). */
int kerf__boxtree_near(const kerf__boxtree *t, const double *p, double r, int (*fn)(void *ctx, size_t id), void *ctx);
/* The same for every box the ray p + t dir, tmin <= t <= tmax, meets
 * (closed boxes, slab test; tmax HUGE_VAL for a ray without end). */
int kerf__boxtree_ray(const kerf__boxtree *t, const double *p, const double *dir, double tmin, double tmax,
                      int (*fn)(void *ctx, size_t id), void *ctx);
/* The ids j > i of the boxes that overlap q, ascending, into out (room for
 * every box): each pair of a set once, in a sweep's order.  Their count. */
size_t kerf__boxtree_after(const kerf__boxtree *t, const double *q, size_t i, size_t *out);

/* Closed polygons (points pts[2 first[i]] .. for polygon i < n, up to
 * first[i + 1]; each closes from its last point to its first) and the
 * parity of the number of them that wind about a point (rings.c: a box tree
 * of their edges in chunks; O(log n + the edges near the ray) per point).
 * pts and first stay the caller's.  NULL when out of memory. */
typedef struct kerf__rings kerf__rings;
kerf__rings *kerf__rings_new(const double *pts, const size_t *first, size_t n, const kerf_allocator *alloc);
void kerf__rings_free(kerf__rings *x);
int kerf__rings_parity(kerf__rings *x, const double *q);

/* Box b (x0, y0, x1, y1) grown by g on every side, into out (may be b). */
void kerf__box_grown(const double *b, double g, double *out);

/* The box of half-width r about point p, into out. */
void kerf__box_about(const double *p, double r, double *out);

static inline int kerf__finite(double x) { return isfinite(x) != 0; }

#endif /* KERF_INTERNAL_H */
