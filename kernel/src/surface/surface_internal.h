/*
 * surface_internal.h - the private interface of the offset-surface files
 * (kernel/src/surface/): what patch.c, bsurface.c and error.c give the
 * others.  The files depend in one direction: patch <- bsurface <- error <-
 * approx; patch <- ridges; error <- selfx; error <- mesh_cut <- mesh <-
 * mesh_surface.
 */
#ifndef KERF_SURFACE_INTERNAL_H
#define KERF_SURFACE_INTERNAL_H

#include <float.h>
#include <string.h>

#include "internal.h"

/* Patch control points in homogeneous form, stride hd = dim (+1 if rational). */
#define KERF_PATCH_MAX ((KERF_MAX_DEGREE + 1) * (KERF_MAX_DEGREE + 1))

static inline double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static inline void cross3(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* A net of `count` lines (along the converted direction) of `width` doubles. */
typedef struct {
    double *h;
    double *knots;
    size_t count, width, nk, cap;
} net_t;

struct kerf_surface {
    const kerf_allocator *alloc;
    size_t p, q, cu, cv, dim;
    double *pts, *w, *ku, *kv;
};

typedef struct {
    size_t nu, nv, per, dim;
    kerf_patch pv;
    double *pts, *w, *su, *sv;
    const kerf_allocator *a;
} patchset;

typedef void (*d2_fn)(void *ctx, double u, double v, double *D);

/* patch.c */
kerf_status kerf__surf_check_patch(const kerf_patch *p, int arg, kerf_report *r);
int kerf__surf_frame_at(const kerf_patch *p, double u, double v, kerf_surface_frame *f, double *nu, double *nv);
size_t kerf__surf_pack_patch(const kerf_patch *p, double *h);
void kerf__surf_patch_d2(const kerf_patch *p, double u, double v, double *out);
void kerf__surf_unpack_patch(size_t n, size_t dim, int rational, const double *h, double *pts, double *w);

/* bsurface.c */
size_t kerf__surf_bs_basis(const double *U, size_t count, size_t p, double t, double *N);
kerf_status kerf__surf_check_bsurf(const kerf_bspline_surface *s, int arg, kerf_report *r);
int kerf__surf_insert_once(const kerf_allocator *a, net_t *net, size_t p, double t);
size_t kerf__surf_spans(const double *knots, size_t p, size_t count, double *out);
kerf_surface *kerf__surf_surface_new(const kerf_allocator *a, size_t p, size_t q, size_t cu, size_t cv, int rational);

/* error.c */
double kerf__surf_foot3(d2_fn f, void *ctx, const double *q, double u, double v);
int kerf__surf_gn_step(const double *Xu, const double *Xv, const double *r, double *du, double *dv);
kerf_status kerf__surf_offset_error(d2_fn pf, void *pctx, double d, const kerf_bspline_surface *approx,
                                uint32_t samples, const kerf_allocator *a, double *error);
void kerf__surf_patch_d2_fn(void *ctx, double u, double v, double *D);
int kerf__surf_prog_offset(d2_fn f, void *ctx, double d, double u, double v, double *o);
void kerf__surf_ps_d2(patchset *ps, double u, double v, double *D);
void kerf__surf_ps_free(patchset *ps);
int kerf__surf_ps_init(patchset *ps, const kerf_bspline_surface *s, const kerf_allocator *a);

#endif
