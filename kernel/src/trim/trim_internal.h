/*
 * trim_internal.h - the private interface of the trimming files
 * (kernel/src/trim/): the constants, types and functions more than one
 * file shares.  The stages run raw -> cut -> classify -> chain -> cleanup
 * (offset.c runs them, with union.c first where input loops cross);
 * trimming.md has a section per file.  The files depend in one direction
 * (scripts/check-cycles): pieces <- joins <- evolute, fillet; pieces <-
 * crossing <- region; region, joins, evolute <- raw; crossing <- cut;
 * region <- classify <- cleanup; region <- untangle <- chain (with
 * fillet); winding, untangle <- union; offset.c above them all.
 */
#ifndef KERF_TRIM_INTERNAL_H
#define KERF_TRIM_INTERNAL_H

#include <stddef.h>

#include "internal.h"

/* The raw offset is computed within KERF_TRIM_RAW tol.  Where two raw pieces
 * cross at an angle phi, each within e of its exact offset, the cut moves by
 * up to e / sin(phi / 2) from the true corner: at 0.35 tol that stays within
 * tol down to phi = 41 degrees (at 0.5 tol only to 60; the random-star sweep
 * met a 67-degree corner 1.052 tol off).  The offset driver's time is not
 * monotone in its tolerance (200 stars inward: 0.5 tol 0.24 s, 0.4 tol
 * 0.47 s, 0.35 tol 0.21 s); 0.35 is no slower than 0.5 on the trimming
 * benchmark. */
#define KERF_TRIM_RAW 0.35

/* A lens piece left over with a point nearer the input than |d| -
 * KERF_TRIM_DEEP tol is dropped (drop_leftovers, cleanup.c: the
 * boundary's points all lie at |d| +- KERF_TRIM_RAW tol, with 0.1 tol for
 * the sampling). */
#define KERF_TRIM_DEEP 0.45

/* The distance within which the classification's tests "is the input
 * nearer than r" may decide either way (their rounding may not move them by
 * more): half the narrowest slack between where valid pieces lie (|d| +-
 * KERF_TRIM_RAW tol) and a test's threshold (drop_leftovers' |d| -
 * KERF_TRIM_DEEP tol).  Derived, not tuned. */
#define KERF_TRIM_RESOLVE (0.5 * (KERF_TRIM_DEEP - KERF_TRIM_RAW))

/* Kept pieces are chained when their end points are within this many tol. */
#define KERF_TRIM_JOIN 10.0

/* In an assembled loop, a run of consecutive pieces whose control points all
 * lie within a box of diagonal KERF_TRIM_TINY tol is replaced by its
 * neighbours meeting at its middle (collapse_tiny). */
#define KERF_TRIM_TINY 0.05

/* Intersections are computed to tol / KERF_TRIM_ISECT. */
#define KERF_TRIM_ISECT 1e4

/* Turns of the tangent (radians) below which a joint is no corner to fillet. */
#define KERF_TRIM_CORNER 1e-4

struct kerf_region {
    kerf_allocator alloc;
    int has_alloc;
    size_t count;
    kerf_curve **loops;
    int crossing; /* closed loops cross (kerf_region_from_curves): offset as their union */
    size_t *origin; /* the input index of each loop (NULL: the same): messages name that */
};

/* The index a message gives loop i: its index in the caller's input. */
static inline size_t loop_name(const kerf_region *r, size_t i) { return r->origin ? r->origin[i] : i; }

/* Owned copies of n segments, so that their end points can move: views v[i]
 * into slots of one buffer (points, then weights). */
typedef struct {
    kerf_bezier *v;
    double *buf;
} segcopy;

/* A curve's box (of its segments' control points) and its index. */
typedef struct {
    double box[4];
    size_t i;
} lbox;

/* Box ids, each listed once: mark[id] set while listed. */
typedef struct {
    size_t *ids, n;
    unsigned char *mark;
} idset;

/* A crossing of a region's closed loops (loops_cross): loop la at chain
 * parameter ta with loop lb at tb (la == lb: a loop crossing itself). */
typedef struct {
    size_t la, lb;
    double ta, tb;
} xing;

typedef struct {
    xing *v;
    size_t n, cap;
} xinglist;

/* A piece's control points and weights live in its list's pool (plist_push
 * copies them there) or, while it is being built, in a caller's buffer of
 * PIECE_BUF doubles (piece_init): pieces are mostly cubics, and a list of
 * them is a few times smaller than one with room for KERF_MAX_DEGREE in
 * each (the star benchmark's 60 000 pieces: 11 MB, not 49 MB of fresh pages
 * to fault in). */
#define PIECE_BUF (3 * (KERF_MAX_DEGREE + 1))

typedef struct {
    size_t degree;
    int rational;
    double *pts; /* (degree + 1) points, x y interleaved */
    double *w;   /* degree + 1 weights (1 for polynomial pieces) */
    double box[4];
    int kind;       /* PIECE_OFFSET, _JOIN, _NORMAL or _EVOLUTE (how step 4 classifies it) */
    int side;       /* +1: the input lies on the piece's left (d > 0), -1: on its right */
    int backward;   /* an offset piece of a rational segment where 1 + d k < 0 (it runs
                       against its progenitor) */
    int cut_end;    /* the piece ends where trimming cut a raw piece (at a crossing) */
    int cut_start;  /* ...starts there */
    int cutter;     /* not part of the offset: only cuts the raw pieces (open chains) */
    int free_end;   /* the piece ends where a cutter cut it: nothing continues it there */
    int crowded;    /* a raw piece other than its neighbours in the chain comes within tol of its box */
} tpiece;

/* Kinds of raw pieces: the offset itself (and inner corner links, round
 * joins and caps); a miter or bevel line or a butt or square cap's; an end
 * normal of a segment at a miter or bevel corner (the corner to the end of
 * that segment's offset); the
 * evolute of a segment next to a miter or bevel corner where its offset
 * turns back (1 + d k < 0 there: the band's edge, trimming.md step 2). */
enum { PIECE_OFFSET = 0, PIECE_JOIN = 1, PIECE_NORMAL = 2, PIECE_EVOLUTE = 3 };

/* Storage blocks of a list's control points, never moved (pieces point
 * into them), freed with the list. */
typedef struct tblock {
    struct tblock *next;
    size_t used, cap;
    double v[]; /* cap doubles */
} tblock;

typedef struct {
    const kerf_allocator *alloc;
    tpiece *p;
    size_t count, cap;
    tblock *pool;
} plist;

/* The shape of a miter or bevel join (trimming.md, step 4): the convex
 * polygon corner, end of one offset, [miter point,] start of the next,
 * counter-clockwise.  Near such a corner the points within |d| of the input
 * are the bands swept by its segments' normals and this polygon, not the disc
 * about the corner: the corner is an end (bit 0: t = 0, bit 1: t = 1) of
 * the two input segments whose points arrays are seg[0], seg[1], and those
 * ends' discs do not count. */
typedef struct {
    double v[4][2];
    int n;
    double box[4];
    const double *seg[2];
    unsigned end[2];
} jshape;

typedef struct {
    const kerf_allocator *alloc;
    jshape *s;
    size_t count, cap;
    kerf__boxtree *tree; /* of the shapes' boxes, for in_shape (built once all are in) */
} jlist;

typedef struct {
    double *u;
    size_t count, cap;
} ulist;

/* The input's segments sorted by their boxes' smallest x, for distance
 * queries within a radius (the classification only needs to know whether
 * the input comes closer than |d|). */
typedef struct {
    kerf_bezier seg;
    double box[4];
    unsigned skip; /* its ends at miter or bevel corners (jshape.end bits): their discs do not count */
} iseg;

typedef struct {
    iseg *s;
    size_t n;
    kerf__boxtree *tree; /* over the segments' boxes (s's order) */
    double resolve;      /* KERF_TRIM_RESOLVE tol: what the distance tests must resolve */
} input_index;

/* Boxes b = (x lo, y lo, x hi, y hi) of control points: BOX_EMPTY grows by
 * box_add (count planar points); box_diag is its diagonal (0 when empty). */
#define BOX_EMPTY { HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL }

/* A joint of a closed loop: the end point of segment k. */
typedef struct {
    double x, y;
    size_t k;
} joint_pt;

/* Cuts of one loop (chain parameters). */
typedef struct {
    double *t;
    size_t n, cap;
} cutlist;

/* The loops' segments in a box tree of their control boxes (grown by the
 * query's eps), for the winding numbers along a ray (windings_at) without a
 * pass over every segment of every loop: the side test of the pieces of
 * one long self-crossing loop was quadratic (a path of 200 000 segments:
 * most of a minute).  A segment whose box the ray from m - eps n misses
 * neither crosses it ahead of m nor passes through m, so the sums are
 * ray_winding's. */
typedef struct {
    kerf__boxtree *tree;
    size_t *loop, *seg; /* per box */
    const kerf_region *region;
    const double *m, *n, *tg;
    double eps;
    int *w, *pass; /* the query's: per loop its winding number, its passes along and against tg */
    int unsure;
    /* the loops the query's ray met, and loop i (windings_at): the only
     * ones whose entries of w, pass and the caller's wl, wr are not 0, so
     * a query costs what the ray meets, not the loop count (10 000
     * scattered stars: a pass over all loops per piece was quadratic) */
    size_t *touched, ntouched;
    unsigned char *seen;
    /* the loops' boxes (grown as the segments') in a tree of their own: a
     * loop whose box does not hold m winds 0 about it and does not pass
     * through it, and the ray meets the others' segments only before it
     * leaves their boxes, so it ends there, and the segments of the other
     * loops it meets are passed over (scattered stars: a ray to infinity
     * met O(sqrt n) of them) */
    kerf__boxtree *loop_tree;
    double *lbox;
    unsigned char *near; /* the query's loops whose box holds m */
    size_t *nears, nnear;
    double tmax;
} wind_index;

/* The fills of a region's loops (kerf_region_from_fills), input_union's
 * rule instead of the roles: per loop its path and its drawn orientation
 * against the stored one (sign), per path its rule (-1: no loop), and room
 * for a winding sum per path. */
typedef struct {
    const kerf_fill *fills;
    const signed char *sign;
    const int *rule;
    int *sum;
} fillset;

/* The closed loops of a region for the parity of the loops winding about a
 * point (in_closed_region), each flattened once into chords within eps of
 * the curve (ring_chords: a line its end point only), in a kerf__rings: the
 * test costs no evaluations, and only the edges near the point's ray.  The
 * side tests ask it of points |d| -+ KERF_TRIM_RAW tol from the input, so
 * eps is a quarter of that (and the answer sure); where a segment would need
 * more than KERF_TRIM_RING_MAX chords, `coarse` is set and the tests that
 * need the answer sure are not made. */
typedef struct {
    kerf__rings *rings;
    size_t *first; /* per polygon: its points pts[first[k] .. first[k + 1]) */
    double *pts;
    int coarse;
} closed_index;

/* One trimmed offset (region_offset), handed from stage to stage: the raw
 * pieces (step 2), their cuts (step 3), the kept sub-pieces (step 4) and
 * the indexes the classification asks. */
typedef struct {
    const kerf_region *region;
    double d, tol, rawf;
    double itol;  /* tol / KERF_TRIM_ISECT: the intersections' tolerance */
    double scale; /* the raw pieces' extent, for the intersection solver */
    kerf_trim_options o;
    const kerf_allocator *alloc;
    kerf_report *report;
    double *sharpest; /* the sharpest corner trimming cut (offset_passes) */
    int missed;       /* a raw offset missed its tolerance */
    int sided;        /* pieces are tested for the side of the input they lie on */
    plist raw, kept;
    jlist shapes;
    ulist *cuts, *fcuts; /* all cuts of each raw piece; those by cutters */
    kerf_intersection *isect;
    kerf__isect_work *iwork;
    input_index index;
    closed_index closed;
} trim_job;

/* region.c */
kerf_region *kerf__trim_region_new(const kerf_allocator *alloc, size_t cap);
void kerf__trim_nest_point(const kerf_curve *c, int m, double h, double *q);
double kerf__trim_nest_step(double area, const double *box);
int kerf__trim_nested_in(const kerf_curve *outer, const double *ob, const double *q);
int kerf__trim_segcopy_new(segcopy *sc, size_t n, const kerf_allocator *alloc);
void kerf__trim_segcopy_free(segcopy *sc, const kerf_allocator *alloc);
void kerf__trim_segcopy_set(segcopy *sc, size_t i, const kerf_bezier *s, int reverse);
double *kerf__trim_segcopy_end(segcopy *sc, size_t i, int last);
kerf_status kerf__trim_copy_curve(const kerf_curve *c, int reverse, const kerf_allocator *alloc, kerf_curve **out);
void kerf__trim_chain_end(const kerf_curve *c, int last, double *p);
kerf__boxtree *kerf__trim_tree_of(const void *base, size_t n, size_t size, size_t off, const kerf_allocator *alloc);
int kerf__trim_idset_new(idset *s, size_t n, const kerf_allocator *alloc);
void kerf__trim_idset_free(idset *s, const kerf_allocator *alloc);
void kerf__trim_nest_candidates(const kerf__boxtree *t, const double *q, idset *s);
void kerf__trim_ends_box(const kerf_curve *c, double *box);
void kerf__trim_loop_box(const kerf_curve *c, double *box);
void kerf__trim_nest_points(const kerf_curve *c, double h, double *q);

/* pieces.c */
int kerf__trim_room_for_one(const kerf_allocator *a, void **p, size_t count, size_t *cap, size_t elem, size_t first);
int kerf__trim_jlist_push(jlist *l, const jshape *j);
int kerf__trim_degenerate(const tpiece *p, double eps);
void kerf__trim_piece_init(tpiece *p, double *buf);
int kerf__trim_plist_push(plist *l, const tpiece *p);
void kerf__trim_plist_free(plist *l);
kerf_bezier kerf__trim_pview(const tpiece *p);
void kerf__trim_pbox(tpiece *p);
void kerf__trim_from_bezier(const kerf_bezier *b, tpiece *p, double *buf);
void kerf__trim_unit_tangent(const kerf_bezier *s, double u, double *t);
void kerf__trim_pend(const tpiece *p, int last, double *x);
double kerf__trim_acute_angle(const double *ta, const double *tb);
double kerf__trim_crossing_angle(const tpiece *a, const tpiece *b);
void kerf__trim_box_add(double *b, const double *pts, size_t count);
double kerf__trim_box_diag(const double *b);
void kerf__trim_grow_box(const tpiece *p, double *b);
int kerf__trim_within_box(const tpiece *p, const double *b0, double tiny);

/* joins.c */
int kerf__trim_push_arc(plist *l, const double *C, double R, double a0, double ang, const double *P,
                        const double *Q);
double kerf__trim_speed_factor(const kerf_bezier *s, double d, double t);
int kerf__trim_has_evolute(const kerf_bezier *s);
int kerf__trim_push_join(plist *l, const double *V, const double *P, const double *Q, const double *tP,
                         const double *tQ, double d, const kerf_trim_options *o, const kerf_bezier *a,
                         const kerf_bezier *b, jshape *sh);
int kerf__trim_add_cap(plist *l, jlist *shapes, const double *E, const double *P, const double *Q, const double *T,
                       double R, int cap, const kerf_bezier *seg, unsigned bit);

/* evolute.c */
int kerf__trim_push_evolute(plist *l, const kerf_bezier *s, double d);

/* raw.c */
kerf_status kerf__trim_raw_offsets(trim_job *J);

/* cut.c */
int kerf__trim_cmp_double(const void *x, const void *y);
kerf_status kerf__trim_cuts_new(trim_job *J);
kerf_status kerf__trim_cut_self(trim_job *J);
kerf_status kerf__trim_cut_pairs(trim_job *J);

/* classify.c */
int kerf__trim_input_closer(const input_index *ix, const double *q, double r);
int kerf__trim_has_open_chain(const kerf_region *region);
void kerf__trim_closed_index_free(closed_index *x, const kerf_allocator *alloc);
int kerf__trim_in_closed_region(closed_index *x, const double *q);
kerf_status kerf__trim_classify(trim_job *J);

/* fillet.c */
int kerf__trim_fillet_corner(tpiece **P, size_t len, int closed, size_t k, unsigned char *drop, double rho,
                             plist *arcs, size_t *after);

/* chain.c */
kerf_status kerf__trim_build_loops(plist *kept, double jtol, double tol, double fillet, int join_open,
                                   const kerf_allocator *alloc, kerf_region *out, double *sharpest);
void kerf__trim_drop_cusp_slivers(plist *kept, double jtol);

/* untangle.c */
int kerf__trim_part_of(const kerf_curve *c, size_t i, double a, double b, double *pts, double *w);
kerf_status kerf__trim_untangle(kerf_curve **loop, double tol, const kerf_allocator *alloc);
int kerf__trim_cmp_joint(const void *a, const void *b);
int kerf__trim_split_pinch(const kerf_curve *c, double eps, const kerf_allocator *alloc, kerf_curve **a,
                           kerf_curve **b);

/* cleanup.c */
int kerf__trim_drop_duplicates(kerf_region *r, double tol, const kerf_allocator *alloc);
int kerf__trim_drop_leftovers(kerf_region *r, const input_index *ix, double rdeep, double jtol, double tol,
                              const kerf_allocator *alloc);
kerf_status kerf__trim_drop_misoriented(kerf_region *r, const kerf_allocator *alloc);
void kerf__trim_drop_wrong_side(kerf_region *r, closed_index *region, double d);

/* winding.c */
int kerf__trim_cut_push(const kerf_allocator *a, cutlist *l, double t);
void kerf__trim_chain_range(const kerf_curve *c, double *t0, double *t1);
void kerf__trim_chain_frame(const kerf_curve *c, double t, double *p, double *tg);
int kerf__trim_cuts_apart(const kerf_curve *c, double a, double b, double period, double r);
int kerf__trim_wind_index_build(wind_index *x, const kerf_region *region, double eps, const kerf_allocator *alloc);
void kerf__trim_wind_index_free(wind_index *x, const kerf_allocator *alloc);
int kerf__trim_piece_sides(wind_index *wx, size_t i, double pa, double len, const int *role, const fillset *fs,
                           int *wind, int *windr, int *fl, int *fr);

/* union.c */
int kerf__trim_input_union(const kerf_region *region, double tol, const fillset *fs, const kerf_allocator *alloc,
                           kerf_region **out);

/* crossing.c */
int kerf__trim_ends_on(const kerf_bezier *on, const kerf_bezier *other, double tol, double *u);
int kerf__trim_loops_cross(const kerf_region *region, double itol, const kerf_allocator *alloc, size_t *la, size_t *lb,
                           double *at, xinglist *all);

#endif
