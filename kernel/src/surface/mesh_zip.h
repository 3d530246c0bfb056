/* Closing the cracks a cut leaves in a trimmed offset mesh (mesh_zip.c).
 *
 * A trimmed offset is cut on both sheets of each self-intersection: the
 * two sheets' cut edges lie on the same curve in space, but each sheet has
 * its own vertices there, so the mesh has a crack along every crease.
 * kerf__mesh_zip merges the two sides into one. */
#ifndef KERF_MESH_ZIP_H
#define KERF_MESH_ZIP_H

#include "internal.h"

/* Whether point x is within tol of the closed-up offset (its distance to
 * the progenitor within |d| +- tol): 1 yes, 0 no. */
typedef int (*kerf__zip_accept)(void *ctx, const double *x);

/* The mesh the zipper works on: nv vertices (xyz, 3 each), nt triangles
 * (tri, 3 each, consistently oriented) in an array of room for cap, and per
 * vertex cut[i] nonzero where vertex i lies on a cut. */
typedef struct {
    const double *xyz;
    const unsigned char *cut;
    size_t nv;
    uint32_t *tri;
    size_t nt, cap;
} kerf__zip_mesh;

/* Close the cracks between cut edges (the boundary edges whose ends both
 * lie on a cut, chained): from each bridge and rung (mesh_zip.c) the two
 * sides are merged, each next vertex put into the other side's edge (its
 * triangle split) when within `thin` of it, or welded to the vertex across
 * (nearer than a tenth of `thin`), else the crack filled by triangles; each
 * closed chain no larger than `small` (coordinate range) that bounds a hole
 * is filled by its ears; bridges and rungs are no longer than `small`;
 * accept takes every new edge's midpoint and triangle's centroid.
 * Vertices welded away are left in no triangle (the caller drops them);
 * m->tri may be reallocated (m->cap grows), m->nt changes.  0, or -1 out
 * of memory. */
int kerf__mesh_zip(const kerf_allocator *a, kerf__zip_mesh *m, double thin, double small, kerf__zip_accept accept,
                   void *ctx);

/* out[v] = 1 for every vertex v on a boundary edge (one without its
 * reverse), else 0.  0, or -1 out of memory. */
int kerf__mesh_boundary(const kerf_allocator *a, const uint32_t *tri, size_t nt, size_t nv, unsigned char *out);

#endif
