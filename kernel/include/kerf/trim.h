/*
 * kerf/trim.h - regions (sets of loops) and their trimmed offsets: the
 * boundary of the set of points within |d| of the input (d > 0) or of the
 * region shrunk by |d| (d < 0), as simple, correctly oriented and nested
 * loops (seed 000 "remove loops"; seed 002 13.9-13.14, Figure 13.8).
 *
 * A kerf_region owns its loops (kerf_curve chains).  Closed loops are
 * oriented by nesting when a region is made: outer boundaries
 * counter-clockwise, holes clockwise, whatever direction they were drawn in,
 * so that kerf's normal (right of travel) points out of the material and
 * d > 0 grows the region.
 */
#ifndef KERF_TRIM_H
#define KERF_TRIM_H

#include "kerf/common.h"
#include "kerf/curve.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct kerf_region kerf_region;

/** Joins at G0 corners of the input. */
enum {
    KERF_JOIN_ROUND = 0, /**< an exact circular arc about the corner (rational quadratic) */
    KERF_JOIN_MITER = 1, /**< the offset edges extended to their intersection (a bevel beyond miter_limit) */
    KERF_JOIN_BEVEL = 2  /**< a straight segment between the offset end points */
};

/** End caps of outlined open chains. */
enum {
    KERF_CAP_BUTT = 0,   /**< a straight line across the end */
    KERF_CAP_ROUND = 1,  /**< a half circle about the end point */
    KERF_CAP_SQUARE = 2  /**< the butt pushed out by |d| along the end tangent */
};

/** Options of kerf_region_offset.  Initialise with KERF_TRIM_OPTIONS_INIT. */
typedef struct kerf_trim_options {
    uint32_t version;     /**< KERF_TRIM_OPTIONS_VERSION */
    int32_t join;         /**< KERF_JOIN_*; default round */
    double miter_limit;   /**< miter length / |d| beyond which a miter becomes a bevel; default 4 */
    int32_t method;       /**< offset method (kerf_offset_method); default auto */
    int32_t outline;      /**< nonzero: open chains are outlined on both sides (a stroke of half-width |d|) */
    int32_t cap;          /**< KERF_CAP_* for outlines; default butt */
    /* version 2 */
    double fillet;        /**< radius of the arcs rounding the corners trimming leaves
                               (where swallowtails were cut away); 0 = sharp, the default */
} kerf_trim_options;

#define KERF_TRIM_OPTIONS_VERSION 2u
#define KERF_TRIM_OPTIONS_INIT { KERF_TRIM_OPTIONS_VERSION, KERF_JOIN_ROUND, 4.0, 0, 0, KERF_CAP_BUTT, 0.0 }

/**
 * A region from count planar chains (copied).  Closed chains are re-oriented
 * by nesting (outer counter-clockwise, holes clockwise); they may touch each
 * other or themselves at points.  Closed chains that cross (each other or
 * themselves, found here to tol), or that share a stretch (two shapes drawn
 * abutting), are offset as the filled set they bound (kerf_region_offset);
 * the loops are kept as given.  Open chains are kept as
 * drawn.  Cubics with coincident control points are smooth curves: their
 * tangent where r' vanishes at an end is the limit one (kerf_region_offset
 * and kerf_curve_offset replace such ends within 1e-3 tol first,
 * docs/algorithms/offset-curves.md "Degenerate ends").  *out receives a new
 * region (kerf_region_free), NULL on error.
 *   KERF_ERR_INVALID  count == 0, a chain not planar, a closed chain whose
 *                     ends do not meet within tol (report.index = chain)
 */
KERF_API kerf_status kerf_region_from_curves(size_t count, const kerf_curve *const *curves, double tol,
                                             const kerf_allocator *alloc, kerf_region **out,
                                             kerf_report *report);

/** Fill rules of kerf_region_from_fills (SVG's fill-rule). */
enum kerf_fill_rule {
    KERF_FILL_NONZERO = 0, /**< inside where the winding numbers of the path's chains sum to nonzero */
    KERF_FILL_EVENODD = 1  /**< ...sum to an odd number */
};

/** How one chain of kerf_region_from_fills is filled: the path it belongs
 * to and that path's rule (every chain of a path gives the same rule). */
typedef struct kerf_fill {
    uint32_t path; /**< the path (0 .. count - 1) */
    int32_t rule;  /**< a kerf_fill_rule */
} kerf_fill;

/**
 * A region from closed planar chains filled the way SVG fills paths: the
 * chains of path k (fills[i].path == k) bound the points where the winding
 * numbers of those chains, as drawn, sum to nonzero or to an odd number
 * (fills[i].rule), and the region is the union of its paths' sets -- a
 * path's loops may cross, overlap paths are merged.  The region's loops are
 * the boundary of that set: simple, nested and oriented as
 * kerf_region_from_curves makes them (no loop when nothing is filled), ready
 * for kerf_region_offset.  tol: as for kerf_region_from_curves (closing and
 * the crossings).  *out receives a new region, NULL on error.
 *   KERF_ERR_INVALID     count == 0, a chain not planar or open, a closed
 *                        chain whose ends do not meet within tol, a path
 *                        number >= count, an unknown rule or two rules for
 *                        one path (report.index = chain)
 *   KERF_ERR_DEGENERATE  the boundary of the filled set could not be formed
 *                        (its pieces do not chain; crossings too near to
 *                        tell apart at tol)
 */
KERF_API kerf_status kerf_region_from_fills(size_t count, const kerf_curve *const *curves, const kerf_fill *fills,
                                            double tol, const kerf_allocator *alloc, kerf_region **out,
                                            kerf_report *report);

/** Release a region; NULL is ignored. */
KERF_API void kerf_region_free(kerf_region *region);
/** Number of loops (0 for NULL). */
KERF_API size_t kerf_region_loop_count(const kerf_region *region);
/** Loop i, owned by the region (NULL if i is out of range). */
KERF_API const kerf_curve *kerf_region_loop(const kerf_region *region, size_t i);
/** Signed area of closed loop i (counter-clockwise > 0): the integral of
 * (x y' - y x')/2, exact (closed form) over integral segments, by
 * Gauss-Legendre quadrature over rational ones; 0 for an open loop. */
KERF_API kerf_status kerf_region_loop_area(const kerf_region *region, size_t i, double *area,
                                           kerf_report *report);

/**
 * The trimmed offset: each loop is offset by d (kerf_curve_offset within
 * 0.35 tol), G0 corners get joins, all pieces are cut at every intersection
 * (kerf's intersection functions, tol/1e4), the pieces with a sample point
 * closer than |d| - 0.6 tol to the input are dropped (they are inside the
 * swallowtails and overlaps), and the rest are assembled into loops end to
 * end (docs/algorithms/trimming.md).  With miter and bevel joins, and butt
 * and square caps, the offset region is the union of the bands the input
 * segments' normals of length |d| sweep and the joins' and caps' polygons
 * (no disc about such a corner or end: SVG's stroke), so the boundary can
 * also run along a segment's end normal or its evolute where its offset turns
 * back next to the corner.  Closed input gives closed loops (outer
 * counter-clockwise, holes clockwise) that neither cross nor overlap; loops
 * may touch at a point, where offsets touch.  An offset that vanishes gives
 * an empty region (not an error).  Open chains give open
 * chains on the side of d, or with options.outline the closed outline of the
 * stroke of half-width |d| with the chosen caps.  d = 0 returns a copy.
 * With options.fillet = R > 0 (options version 2) the corners trimming
 * leaves are rounded by the circle of radius R tangent to both sides on the
 * inside of the turn (its points are farther than |d| from the input); a
 * corner that no such circle touches on both sides stays sharp.
 * Closed loops that cross are offset as the set they fill: each is a shape
 * or a hole by the parity of the loops it lies inside of among those it does
 * not cross, and a point is in the set when the shapes around it outnumber
 * the holes
 * -- the union of overlapping shapes and of overlapping holes, both lobes
 * of a figure eight; that set's boundary (the loops cut at their crossings,
 * the pieces with the set on one side only) is what is offset.
 *   KERF_ERR_INVALID  tol <= 0, tol >= |d| (d != 0), bad options (fillet < 0
 *                     or not finite)
 *   KERF_ERR_RANGE    |d| or tol beyond KERF_COORD_MAX, or tol below 1e-13
 *                     of the largest coordinate (what double precision
 *                     resolves there)
 *   KERF_ERR_VERSION  options.version neither 1 nor 2
 *   KERF_WARN_TOLERANCE  an offset missed its tolerance somewhere, or closed
 *                        input left open chains the trimming could not close
 *                        (report.index: how many; the result holds them;
 *                        the message names two input loops that cross, and
 *                        where, when that is the cause and their union could
 *                        not be formed; see docs/algorithms/trimming.md's
 *                        known limits)
 */
KERF_API kerf_status kerf_region_offset(const kerf_region *region, double d, double tol,
                                        const kerf_trim_options *options, const kerf_allocator *alloc,
                                        kerf_region **out, kerf_report *report);

#ifdef __cplusplus
}
#endif

#endif /* KERF_TRIM_H */
