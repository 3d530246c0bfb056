/*
 * mesh_internal.h - the private interface of the offset-mesh files: the
 * mesh under construction and the cut (mesh_cut.c), and what mesh.c gives
 * mesh_surface.c.
 */
#ifndef KERF_MESH_INTERNAL_H
#define KERF_MESH_INTERNAL_H

#include "surface_internal.h"
#include "mesh_zip.h"

#define KERF_MESH_MAX_GRID 1024u

/* The adaptive mesh starts from this grid and splits triangles from there. */
#define KERF_MESH_START_GRID 4u

/* An edge's end nearer than this many tol (in space) to where the cut
 * crosses the edge is taken as on the cut (mb_mark_on): it trades moving
 * the cut by up to 0.1 tol for no sliver at it (crossings a rounding away
 * from a vertex gave triangles of zero area: 588 below 1e-12 tol^2 in the
 * test "the cut makes no sliver" without it, none with it). */
#define KERF_MESH_CUT_SNAP 0.1

/* Past a critical distance a vertex whose offset point is nearer than
 * |d| - KERF_MESH_DIST_MARGIN tol to the patch is inside the swallowtail:
 * the margin keeps the kept sheet's own points (at |d| to rounding) out,
 * and every vertex kept is within that margin of |d|. */
#define KERF_MESH_DIST_MARGIN 0.5

/* A closed chain of cut edges no larger than this many tol is the cut about
 * a point-type self-intersection, and is filled (mesh_zip.h): the cut
 * vertices lie within tol/2 of |d|, a ring of 0.75 tol about the point for
 * the torus through its axis (R 3, r 1, d 3.5); a larger closed chain is
 * one side of a closed crease, joined to the other. */
#define KERF_MESH_ZIP_POINT 4.0

struct kerf_mesh {
    const kerf_allocator *alloc;
    size_t nv, nt;
    double *xyz, *nrm, *kmax, *kmin, *uv;
    uint32_t *tri;
    unsigned char *cut; /* per vertex: 1 on a cut (the zipper's input), else 0 */
};

/* What the side of the cut is measured against: the patches of the
 * progenitor (one, or every patch of a B-spline surface: a swallowtail
 * made by another patch is cut too), with KERF_MESH_DIST_GRID^2 seed points
 * each (Newton's starts) and each one's box (its control points' bounds,
 * which hold it: a patch whose box is farther than the bound asked about
 * is skipped). */
typedef struct {
    size_t np;
    const kerf_patch *patch;
    double *seeds; /* np KERF_MESH_DIST_GRID^2 points, 3 each */
    double *box;   /* np boxes: lo[3], hi[3] */
    double *reach; /* np: KERF_MESH_DIST_REACH times the longest diagonal of a seed cell (a patch
                    * whose nearest seed is farther than the bound plus this is skipped) */
} mdist;

/* The mesh under construction: vertices (u, v) deduplicated by a hash of
 * their exact bits (midpoints are computed symmetrically, so neighbours
 * share them), triangles. */
typedef struct {
    const kerf_allocator *a;
    const kerf_patch *patch; /* vertices are exact offset points of this patch at distance d */
    double d;
    double *uv, *xyz;
    size_t nv, capv;
    uint32_t *tri;
    size_t nt, capt;
    long *hash;
    size_t hcap;
    int degenerate; /* a vertex without a normal was asked for */
    signed char *inside; /* per vertex: in a region the cut removes (1), not (0), not known yet (-1) */
    size_t ninside;
    double snap; /* an edge's end nearer than this (in space) to its crossing is on the cut (mb_mark_on) */
    int trimming;    /* the cut is made (options.trim, and something to cut) */
    double dlim;     /* |d| - KERF_MESH_DIST_MARGIN tol: a vertex nearer the patch is inside */
    const mdist *dist; /* what "nearer" is measured to */
    long skip;         /* the patch of dist not to measure (this one, when its own offset cannot come nearer), or -1 */
    long *src;       /* NULL, or per vertex where it came from (copied with the vertex) */
} mbuild;

/* Cut polygons in the parameter plane: the two pre-images of every
 * self-intersection curve joined into one loop. */
typedef struct {
    double *xy; /* 2 per point */
    size_t *start, n, np;
    unsigned char *first; /* per loop: 1 where a curve's loops begin (a closed curve has two: an annulus) */
    kerf_status warn; /* the search's warning (it stopped early), else KERF_OK */
} polys;

/* mesh_cut.c */
kerf_status kerf__surf_cut_polys(const kerf_patch *patch, double d, double step, const kerf_allocator *a, polys *P);
int kerf__surf_cut_simple(const mbuild *m, const polys *P, long a, long b, long c, double tol);
int kerf__surf_inside_polys(const polys *P, double u, double v);
int kerf__surf_mb_clip(mbuild *m, long a, long b, long c);
long kerf__surf_mb_find(const mbuild *m, double u, double v);
int kerf__surf_mb_mark_on(mbuild *m, long a, long b);
int kerf__surf_mb_room(mbuild *m);
int kerf__surf_mb_side_room(mbuild *m, size_t i);
int kerf__surf_mb_tri(mbuild *m, long a, long b, long c);
long kerf__surf_mb_vertex(mbuild *m, double u, double v);
void kerf__surf_mdist_free(const kerf_allocator *a, mdist *D);
kerf_status kerf__surf_mdist_init(const kerf_allocator *a, mdist *D, const kerf_patch *P, size_t np);
double kerf__surf_mdist_to(const mdist *D, const double *q, double own, double stop, long skip);
int kerf__surf_offset_pt(const kerf_patch *p, double d, double u, double v, double *o);
int kerf__surf_polys_cross_tri(const polys *P, const double *t);
double kerf__surf_seg_dist(const double *q, const double *a, const double *b);

/* mesh.c */
kerf_status kerf__surf_check_mesh_args(double d, double tol, const kerf_mesh_options *options, kerf_mesh **out,
                                   kerf_mesh_options *o, kerf_report *report);
void kerf__surf_mb_free(mbuild *m);
kerf_status kerf__surf_mesh_done(kerf_status st, double err, size_t n, double tol, kerf_status warn, kerf_report *report);
kerf_mesh *kerf__surf_mesh_new(const kerf_allocator *a, size_t nv);
kerf_status kerf__surf_mesh_patch(const kerf_patch *patch, double d, double tol, const kerf_mesh_options *o,
                              const kerf_allocator *alloc, const mdist *D, int zip, kerf_mesh **out, double *err,
                              size_t *grid, kerf_status *warn);
int kerf__surf_mesh_zip(kerf_mesh *m, const mdist *D, double d, double tol, size_t *cap);
int kerf__surf_split_pinched(mbuild *m);

#endif
