/*
 * kerf/surface.h - tensor-product Bézier patches and B-spline surfaces, their
 * differential geometry, and the exact offset surface (seed 002, 13.3).
 *
 * Layout: control point (i, j), i = 0..degree_u along u and j = 0..degree_v
 * along v, is points[(i * (degree_v + 1) + j) * dim + k] (the rows of the net
 * run along u); weights[i * (degree_v + 1) + j] (NULL: integral).
 *
 * Normal and curvature convention (the seed's): n = S_u x S_v / |S_u x S_v|;
 * a normal curvature is positive when its centre of curvature lies opposite
 * to n, i.e. k = -II/I.  So the unit sphere with its outward normal has
 * k_max = k_min = 1, the offset r + d n grows it for d > 0 and has curvature
 * 1/(1 + d), and the offset degenerates where 1 + d k = 0.  See
 * docs/algorithms/offset-surfaces.md.
 */
#ifndef KERF_SURFACE_H
#define KERF_SURFACE_H

#include "kerf/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A tensor-product Bézier patch (a view: kerf copies nothing). */
typedef struct kerf_patch {
    size_t degree_u;       /**< 1..KERF_MAX_DEGREE */
    size_t degree_v;       /**< 1..KERF_MAX_DEGREE */
    size_t dim;            /**< 1..KERF_MAX_DIM (3 for frames and offsets) */
    const double *points;  /**< (degree_u+1)*(degree_v+1)*dim doubles, rows along u */
    const double *weights; /**< (degree_u+1)*(degree_v+1) positive weights, or NULL */
} kerf_patch;

/** A B-spline / NURBS surface (a view).  Knot vectors have count + degree + 1
 * non-decreasing values; the domain is [knots[degree], knots[count]] in each
 * direction (clamped or not). */
typedef struct kerf_bspline_surface {
    size_t degree_u, degree_v; /**< 1..KERF_MAX_DEGREE */
    size_t count_u, count_v;   /**< control points per direction, >= degree + 1 */
    size_t dim;                /**< 1..KERF_MAX_DIM */
    const double *points;      /**< count_u*count_v*dim doubles, rows along u */
    const double *weights;     /**< count_u*count_v positive weights, or NULL */
    const double *knots_u;     /**< count_u + degree_u + 1 values */
    const double *knots_v;     /**< count_v + degree_v + 1 values */
} kerf_bspline_surface;

/** Differential geometry at one point of a surface (3-D). */
typedef struct kerf_surface_frame {
    double point[3];   /**< S */
    double du[3];      /**< S_u */
    double dv[3];      /**< S_v */
    double normal[3];  /**< unit normal (for an offset: the offset's own, +-n by 13.20) */
    double E, F, G;    /**< first fundamental form */
    double L, M, N;    /**< second fundamental form (S_uu.n, S_uv.n, S_vv.n) */
    double K;          /**< Gaussian curvature k_max k_min */
    double H;          /**< mean curvature (k_max + k_min) / 2 */
    double k_max;      /**< principal curvatures (k = -II/I), k_max >= k_min */
    double k_min;
    double dir_max[3]; /**< unit principal direction of k_max (in space) */
    double dir_min[3]; /**< unit principal direction of k_min */
} kerf_surface_frame;

/** S(u, v), u, v in [0, 1].  out: dim doubles. */
KERF_API kerf_status kerf_patch_eval(const kerf_patch *patch, double u, double v, double *out,
                                     kerf_report *report);

/**
 * S and its partial derivatives up to order 2 at (u, v): out holds 6 rows of
 * dim doubles: S, S_u, S_v, S_uu, S_uv, S_vv (rational patches by the
 * quotient rule on the homogeneous sums).
 */
KERF_API kerf_status kerf_patch_deriv(const kerf_patch *patch, double u, double v, double *out,
                                      kerf_report *report);

/**
 * Split at t in direction dir (0: u, 1: v) into two patches of the same
 * degrees (de Casteljau on every column, or row, of the homogeneous net).
 * Weights outputs may be NULL for integral patches.
 */
KERF_API kerf_status kerf_patch_split(const kerf_patch *patch, int32_t dir, double t,
                                      double *lo_points, double *lo_weights, double *hi_points,
                                      double *hi_weights, kerf_report *report);

/** Elevate the degrees by ru and rv (degree + r <= KERF_MAX_DEGREE). */
KERF_API kerf_status kerf_patch_elevate(const kerf_patch *patch, size_t ru, size_t rv,
                                        double *out_points, double *out_weights,
                                        kerf_report *report);

/**
 * Normal, fundamental forms, Gaussian, mean and principal curvatures and
 * directions at (u, v).  dim must be 3.  KERF_ERR_DEGENERATE where
 * S_u x S_v = 0 (no normal).
 */
KERF_API kerf_status kerf_patch_frame(const kerf_patch *patch, double u, double v,
                                      kerf_surface_frame *out, kerf_report *report);

/**
 * The exact offset surface S + d n at (u, v): its point, its normal
 * sign(g) n with g = (1 + d k_max)(1 + d k_min) (13.20), K = K/g (13.21),
 * H = (H + K d)/|g| (13.22), principal curvatures by 13.23-13.24 (sorted,
 * k_max >= k_min) in the progenitor's principal directions; E..N of the
 * offset from S_u + d n_u, S_v + d n_v.  KERF_ERR_DEGENERATE where g = 0
 * (a ridge point: the offset has no normal) or the progenitor has none.
 */
KERF_API kerf_status kerf_patch_offset_frame(const kerf_patch *patch, double d, double u,
                                             double v, kerf_surface_frame *out,
                                             kerf_report *report);

/**
 * Range of the principal curvatures over the patch and the critical offset
 * distances: the offset has no degenerate point for d_neg < d < d_pos, where
 * d_pos = -1/min(k_min) (+inf if k_min >= 0 everywhere) and
 * d_neg = -1/max(k_max) (-inf if k_max <= 0 everywhere).  The extremes are
 * the 33 x 33 grid's basins (its 8 lowest local extremes) each refined to
 * rounding by a compass search, then widened by their rounding error, so the
 * range contains every sampled curvature; a peak narrower than the grid
 * spacing can be missed (docs/algorithms/offset-surfaces.md).
 * report.residual is not set.  Outputs may be NULL.
 */
KERF_API kerf_status kerf_patch_curvature_range(const kerf_patch *patch, double *k_min,
                                                double *k_max, double *d_pos, double *d_neg,
                                                kerf_report *report);

/** One point of a ridge polyline (kerf_patch_ridges). */
typedef struct kerf_ridge_point {
    double u, v;            /**< parameters on the patch */
    double point[3];        /**< S(u, v) on the progenitor */
    double offset_point[3]; /**< S + d n: where the offset degenerates */
    int32_t which;          /**< 0: 1 + d k_min = 0, 1: 1 + d k_max = 0 */
    int32_t curve;          /**< polyline index: points of a curve are consecutive, in order */
    int32_t closed;         /**< 1 when this point's polyline is closed (its last point joins its first) */
} kerf_ridge_point;

#define KERF_RIDGE_GRID_DEFAULT 64u

/**
 * Ridges of the offset at distance d: the curves in (u, v) where
 * 1 + d k_min = 0 or 1 + d k_max = 0 (the offset is singular there; seed 002
 * 13.3.2).  Found on a grid x grid partition of [0, 1]^2 (0: the default)
 * by marching squares on f = 1 + d k, every crossing located by bisection on
 * its cell edge to 1e-13 in the parameter, crossings linked into polylines
 * (cells with four crossings paired by the sign at the cell centre).  Curves
 * narrower than a grid cell can be missed; a finer grid finds them.
 * out: capacity points; *count receives the number of points.
 *   KERF_ERR_BUFFER   more points than capacity (report.index = needed; out untouched)
 *   KERF_ERR_INVALID  dim != 3, grid > 4096
 *   KERF_ERR_NOMEM
 */
KERF_API kerf_status kerf_patch_ridges(const kerf_patch *patch, double d, uint32_t grid,
                                       kerf_ridge_point *out, size_t capacity, size_t *count,
                                       kerf_report *report);

/** Number of Bézier patches of a B-spline surface (non-empty spans). */
KERF_API kerf_status kerf_bspline_surface_patch_count(const kerf_bspline_surface *surface,
                                                      size_t *count_u, size_t *count_v,
                                                      kerf_report *report);

/**
 * Every non-empty span as a Bézier patch, by Boehm knot insertion on the
 * homogeneous net: patch (a, b) (a-th span in u, b-th in v) is written at
 * index a * count_v + b of out_points ((degree_u+1)(degree_v+1) dim doubles
 * each) and out_weights (NULL for integral surfaces); spans_u / spans_v
 * (may be NULL) receive the count_u + 1 and count_v + 1 span boundaries.
 * Sizes from kerf_bspline_surface_patch_count.  KERF_ERR_NOMEM.
 */
KERF_API kerf_status kerf_bspline_surface_to_patches(const kerf_bspline_surface *surface,
                                                     double *out_points, double *out_weights,
                                                     double *spans_u, double *spans_v,
                                                     kerf_report *report);

/**
 * Insert the knot t `times` times in direction dir (0: u, 1: v) by Boehm's
 * algorithm on the homogeneous net (the surface is unchanged).  The new net
 * has count + times rows (or columns): out_points (same layout, rows along
 * u), out_weights (NULL for integral surfaces) and out_knots (the knot vector
 * of that direction, count + times + degree + 1 values) must have room.
 *   KERF_ERR_DOMAIN  t outside the domain; KERF_ERR_KNOTS  the multiplicity
 *                    would exceed the degree; KERF_ERR_NOMEM
 */
KERF_API kerf_status kerf_bspline_surface_insert_knot(const kerf_bspline_surface *surface, int32_t dir,
                                                      double t, size_t times, double *out_points,
                                                      double *out_weights, double *out_knots,
                                                      kerf_report *report);

/** S(u, v) of a B-spline surface, (u, v) in its domain. */
KERF_API kerf_status kerf_bspline_surface_eval(const kerf_bspline_surface *surface, double u,
                                               double v, double *out, kerf_report *report);

/* ---- offset surface approximation ------------------------------------------------- */

/** An owned B-spline surface (results of kerf's functions); free with kerf_surface_free. */
typedef struct kerf_surface kerf_surface;

/** A view of an owned surface (valid until kerf_surface_free). */
KERF_API kerf_status kerf_surface_view(const kerf_surface *surface, kerf_bspline_surface *view,
                                       kerf_report *report);
/** Free an owned surface (NULL-safe). */
KERF_API void kerf_surface_free(kerf_surface *surface);

/** Approximation methods of kerf_patch_offset_approx. */
enum {
    KERF_SURFACE_APPROX_NET = 0, /**< Patrikalakis-Prakash: offset the control net by averaged normals, subdivide */
    KERF_SURFACE_APPROX_LSQ = 1  /**< least-squares bicubic B-spline fit to exact offset points */
};

/** Options of kerf_patch_offset_approx.  Initialise with KERF_SURFACE_APPROX_OPTIONS_INIT. */
typedef struct kerf_surface_approx_options {
    uint32_t version;   /**< KERF_SURFACE_APPROX_OPTIONS_VERSION */
    int32_t method;     /**< KERF_SURFACE_APPROX_*; default least squares */
    uint32_t max_level; /**< net method: at most 2^level x 2^level sub-patches; lsq: at most 2^level + 3
                             control points per direction; default 6 */
    uint32_t samples;   /**< error samples per patch span and direction; default 8 */
} kerf_surface_approx_options;

#define KERF_SURFACE_APPROX_OPTIONS_VERSION 1u
#define KERF_SURFACE_APPROX_OPTIONS_INIT { KERF_SURFACE_APPROX_OPTIONS_VERSION, KERF_SURFACE_APPROX_LSQ, 6u, 8u }

/**
 * Approximate the offset S + d n of a 3-D patch within tol by a B-spline
 * surface on [0, 1]^2 parametrised like the patch:
 *  - NET (seed 002 13.60, Patrikalakis-Prakash): the patch is subdivided
 *    uniformly into 2^L x 2^L sub-patches (one C0 NURBS net), every net
 *    vertex moved by d along the average of the unit normals of the up to 8
 *    net triangles around it (13.60), the border's vertices along the exact
 *    normal at their Greville parameters (the one-sided average converges
 *    only linearly there), weights kept; L = 0, 1, ... until the measured
 *    error is at most tol;
 *  - LSQ: integral clamped uniform bicubic B-splines with 4, 5, 7, 11, 19, ...
 *    control points per direction (2^k + 3), each the least-squares fit to a
 *    grid of exact offset points (separable: two QR solves), until tol.
 * The error is measured by kerf_patch_offset_error; report.residual receives
 * it, report.iterations the number of tries.
 *   KERF_WARN_TOLERANCE  max_level reached: the last result and its error
 *   KERF_ERR_INVALID     dim != 3, tol <= 0, bad options; KERF_ERR_DEGENERATE
 *                        where the patch has no normal; KERF_ERR_NOMEM
 */
KERF_API kerf_status kerf_patch_offset_approx(const kerf_patch *patch, double d, double tol,
                                              const kerf_surface_approx_options *options,
                                              const kerf_allocator *alloc, kerf_surface **out,
                                              kerf_report *report);

/**
 * The least-squares approximation of kerf_patch_offset_approx for a whole
 * B-spline / NURBS surface (all its spans at once): one clamped uniform
 * bicubic on the surface's domain, parametrised like it, within tol of the
 * offset (measured both ways as kerf_patch_offset_error does, with foot
 * points on the whole surface).  options.method must be
 * KERF_SURFACE_APPROX_LSQ (the control-net method takes one patch).
 * report.residual: the error.  KERF_WARN_TOLERANCE at max_level.
 */
KERF_API kerf_status kerf_bspline_surface_offset_approx(const kerf_bspline_surface *surface, double d,
                                                        double tol,
                                                        const kerf_surface_approx_options *options,
                                                        const kerf_allocator *alloc, kerf_surface **out,
                                                        kerf_report *report);

/**
 * Error of an approximation `approx` (on [0, 1]^2, parametrised like the
 * patch) of the offset sheet O = S + d n, both ways, on a grid of samples
 * per span and direction of approx: at every sample (u, v) the distance from
 * A(u, v) to O (Gauss-Newton on O from (u, v)) and from O(u, v) to A (Newton
 * on A), each at most the parametric |A(u, v) - O(u, v)|.  Every sampled
 * value is the distance to a point of the other surface, so never below the
 * true distance there.  Between samples it is an estimate: each sample
 * raised by the parabolas through its neighbours, the cells a ridge of the
 * offset crosses (with the ridge points) and the 32 cells of the largest
 * samples sampled again 6 x 6, and the largest value times 1.01.  Past a
 * critical distance O is the untrimmed sheet, swallowtails included; the
 * number is the distance to it near corresponding parameters.  *error
 * receives it (docs/algorithms/offset-surfaces.md says what was tested).
 */
KERF_API kerf_status kerf_patch_offset_error(const kerf_patch *patch, double d,
                                             const kerf_bspline_surface *approx, uint32_t samples,
                                             double *error, kerf_report *report);

/* ---- self-intersections ------------------------------------------------------------ */

/** One point of a traced self-intersection curve of an offset. */
typedef struct kerf_selfx_point {
    double s, t;     /**< the first pre-image (s, t) */
    double u, v;     /**< the second pre-image (u, v) != (s, t): r(s,t) + d n(s,t) = r(u,v) + d n(u,v) */
    double point[3]; /**< the offset point where the two sheets meet */
    int32_t curve;   /**< curve index: points of a curve are consecutive, in order */
    int32_t closed;  /**< 1 when the curve closes on itself */
    int32_t isolated; /**< 1: a point-type self-intersection: the whole pre-image curve (s, t) maps to
                           one point (the seed's umbilic paraboloid); (u, v) repeats (s, t) */
} kerf_selfx_point;

/**
 * Self-intersection curves of the offset S + d n of a 3-D patch (seed 002,
 * 13.25-13.46): starting points by subdivision (pairs of non-adjacent cells
 * of a 24 x 24 partition whose offset boxes overlap, refined by minimum-norm
 * Newton on r(s,t) + d n(s,t) - r(u,v) - d n(u,v) = 0), then each curve
 * traced both ways by its tangent (13.41-13.44: the null vector of the 3 x 4
 * Jacobian, normalised to unit speed in the (s, t) plane as 13.45-13.46 do)
 * with a predictor step of at most `step` (parameter units, 0: 1/64) and a
 * Newton corrector, halving the step where the corrector fails.  A curve
 * ends at the domain boundary, where its two pre-images meet (at a ridge),
 * or when it closes.  Each curve is reported once (not also with its
 * pre-images swapped).  Where the Jacobian has rank 2 (a whole curve of
 * pre-images meets in one point, as for the paraboloid of revolution) the
 * pre-image curve of that point is traced instead (O(s, t) = P, rank 1) and
 * reported once with `isolated` set.  out: capacity points, *count the number found.
 *   KERF_WARN_ILL_CONDITIONED  the search stopped after 30 000 Newton seeds
 *                     (a degenerate patch whose cells' offsets all overlap)
 *                     or 100 000 points traced in all:
 *                     what was found is reported, curves may be missing; a
 *                     trimmed mesh of it says so with the same status
 *   KERF_ERR_BUFFER   more points than capacity (report.index = needed)
 *   KERF_ERR_INVALID  dim != 3, step neither 0 nor in [1e-4, 0.25] (below
 *                     1e-4 a curve's 20 000 points cannot span the domain);
 *   KERF_ERR_NOMEM
 */
KERF_API kerf_status kerf_patch_offset_self_intersect(const kerf_patch *patch, double d, double step,
                                                      kerf_selfx_point *out, size_t capacity,
                                                      size_t *count, kerf_report *report);

/* ---- tessellation ---------------------------------------------------------------- */

/** An owned triangle mesh (kerf_patch_offset_mesh); free with kerf_mesh_free. */
typedef struct kerf_mesh kerf_mesh;

/** The arrays of a mesh (valid until kerf_mesh_free). */
typedef struct kerf_mesh_data {
    size_t vertex_count;
    size_t triangle_count;
    const double *vertices;    /**< 3 per vertex: points of the exact offset */
    const double *normals;     /**< 3 per vertex: the offset's unit normal (13.20) */
    const double *k_max;       /**< per vertex: principal curvatures of the offset (13.23-13.24) */
    const double *k_min;
    const double *uv;          /**< 2 per vertex: the patch parameters */
    const uint32_t *triangles; /**< 3 vertex indices per triangle, counter-clockwise about the normals */
} kerf_mesh_data;

/** Options of kerf_patch_offset_mesh.  Initialise with KERF_MESH_OPTIONS_INIT. */
typedef struct kerf_mesh_options {
    uint32_t version; /**< KERF_MESH_OPTIONS_VERSION */
    int32_t trim;     /**< nonzero (default): cut the self-intersected regions away */
    uint32_t refine;  /**< extra halvings (past the chordal error's) of the triangles the cut crosses, until
                           the cut is straight within tol across each (0..10, default 6) */
    uint32_t grid;    /**< 0 (default): n chosen by tol; else this n (1..1024): patches meshed alike
                           share their boundary vertices */
} kerf_mesh_options;

#define KERF_MESH_OPTIONS_VERSION 1u
#define KERF_MESH_OPTIONS_INIT { KERF_MESH_OPTIONS_VERSION, 1, 6u, 0u }

/**
 * Triangulate the exact offset S + d n of a 3-D patch within the chordal
 * tolerance tol, adaptively: from a 4 x 4 grid (two triangles per cell),
 * every triangle whose exact offset at its edge midpoints or centroid lies
 * farther than tol from its chords or plane is split into four (to at most
 * 1024 cells per direction); leaves next to finer neighbours are fanned about
 * their centroid through the neighbours' edge vertices, so the mesh has no
 * cracks (report.residual: the largest measured error; report.iterations:
 * the finest level as a grid size).  Vertex
 * normals and curvatures are the offset's exact ones (ridge points, where
 * the offset has no normal, get the progenitor's normal and NaN curvatures).
 * With options.trim (the default), where the offset self-intersects or d is
 * past a critical distance, the swallowtails are cut away: the parts whose
 * offset points lie nearer than |d| - tol/2 to the patch (so every vertex
 * kept is within tol/2 of |d|).  Triangles the self-intersection curves'
 * polygons (kerf_patch_offset_self_intersect) cross are split (up to
 * options.refine more levels) until the curve is within tol of a chord
 * across each; each edge between the sides is cut where the distance
 * crosses the bound, one vertex (an exact offset point) shared by both its
 * triangles, so the trimmed mesh has no T-junctions; a corner within 0.1 tol
 * of the cut is taken as on it (no sliver), and a vertex where two kept
 * fans touch is split (no pinched vertex).  The two sheets' cuts along each
 * self-intersection are then zipped: their cut vertices merged into one
 * chain (each put into the other side's edge, or welded within 0.1 tol),
 * and where they part wider than tol the crack filled with triangles whose
 * new edge midpoints and centroids lie within |d| +- tol of the patch, so
 * the mesh is closed along a crease that reaches the border or closes on
 * itself, and about a point-type self-intersection; a crease whose two
 * ends are tips inside the sheet is left open.  The distance is to this
 * patch only (kerf_bspline_surface_offset_mesh cuts across patches).  With options.grid = n the mesh is the uniform n x n grid
 * whatever the error (which is still measured and returned): neighbouring
 * patches meshed with the same n have the same boundary vertices.  options
 * NULL: the defaults.
 *   KERF_WARN_TOLERANCE  the finest level (1024) did not reach tol somewhere (near
 *                        ridges the offset has a cuspidal edge): the mesh and its error
 *   KERF_ERR_INVALID, KERF_ERR_VERSION, KERF_ERR_DEGENERATE (no normal on the
 *   patch), KERF_ERR_NOMEM
 */
KERF_API kerf_status kerf_patch_offset_mesh(const kerf_patch *patch, double d, double tol,
                                            const kerf_mesh_options *options,
                                            const kerf_allocator *alloc, kerf_mesh **out,
                                            kerf_report *report);
/**
 * The offset of a B-spline surface meshed as kerf_patch_offset_mesh meshes
 * a patch, every patch on one grid (options.grid, or the finest grid any
 * patch needs for tol), with the vertices the patches share welded (equal
 * positions to 1e-9 of the size), so the mesh of a closed surface is
 * watertight; uv are the surface's parameters.  With options.trim every
 * patch is cut against the whole surface: a vertex whose offset point lies
 * nearer than |d| - tol/2 to any patch is removed, so a swallowtail made
 * where two patches' offsets cross (or the offset through a torus's axis)
 * is cut away too, and the creases are zipped across the patches.
 * Triangles whose corners weld into one vertex (a collapsed patch edge) are
 * dropped.  Statuses as kerf_patch_offset_mesh.
 */
KERF_API kerf_status kerf_bspline_surface_offset_mesh(const kerf_bspline_surface *surface, double d, double tol,
                                                      const kerf_mesh_options *options,
                                                      const kerf_allocator *alloc, kerf_mesh **out,
                                                      kerf_report *report);
/** The arrays of a mesh. */
KERF_API kerf_status kerf_mesh_get(const kerf_mesh *mesh, kerf_mesh_data *data, kerf_report *report);
/** Free a mesh (NULL-safe). */
KERF_API void kerf_mesh_free(kerf_mesh *mesh);

#ifdef __cplusplus
}
#endif

#endif /* KERF_SURFACE_H */
