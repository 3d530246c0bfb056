/*
 * trim/cut.c - step 3, the cuts: every raw piece cut at all its
 * intersections, with itself and with every piece whose box comes within tol.
 *
 * Takes the raw pieces; gives classify.c each piece's cut parameters (and
 * which of them a cutter made), the sharpest corner a cutter cut
 * (trimming.md, "Cutting").
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "trim_internal.h"

static int ulist_push(const kerf_allocator *a, ulist *l, double u)
{
    if (l->count == l->cap) {
        size_t nc = l->cap ? 2 * l->cap : 8;
        double *nu = (double *)kerf__enlarge(a, l->u, l->count, nc, sizeof *nu);
        if (!nu) return -1;
        l->u = nu;
        l->cap = nc;
    }
    l->u[l->count++] = u;
    return 0;
}

/* Sort piece indices by their boxes' smallest x (bottom-up merge sort: qsort
 * has no context argument, and a global would break reentrancy). */
/* For each raw piece i, the pieces j > i whose boxes come within tol of
 * its box (not two cutters): j[first[i] .. first[i + 1]), ascending. */
typedef struct {
    const kerf_allocator *alloc;
    size_t *first, *j, count, cap;
} pair_list;

static void pair_list_free(pair_list *l)
{
    kerf__free(l->alloc, l->first);
    kerf__free(l->alloc, l->j);
}

/* Returns 0, or -1 when out of memory (l freed by the caller). */
static int near_pairs(const plist *raw, double tol, pair_list *l)
{
    size_t i, k, n = raw->count, *hit;
    double *boxes = (double *)kerf__alloc(l->alloc, (n ? n : 1) * 4 * sizeof(double));
    kerf__boxtree *tree;
    l->first = (size_t *)kerf__alloc(l->alloc, (n + 1) * sizeof(size_t));
    hit = (size_t *)kerf__alloc(l->alloc, (n ? n : 1) * sizeof(size_t));
    if (!boxes || !l->first || !hit) {
        kerf__free(l->alloc, boxes);
        kerf__free(l->alloc, hit);
        return -1;
    }
    for (i = 0; i < n; ++i) memcpy(boxes + 4 * i, raw->p[i].box, 4 * sizeof(double));
    tree = kerf__boxtree_new(boxes, n, l->alloc);
    kerf__free(l->alloc, boxes);
    if (!tree) {
        kerf__free(l->alloc, hit);
        return -1;
    }
    for (i = 0; i < n; ++i) {
        const double *b = raw->p[i].box;
        double q[4];
        size_t m;
        kerf__box_grown(b, tol, q);
        l->first[i] = l->count;
        m = kerf__boxtree_after(tree, q, i, hit);
        for (k = 0; k < m; ++k) {
            if (raw->p[i].cutter && raw->p[hit[k]].cutter) continue;
            if (l->count == l->cap) {
                size_t cap = l->cap ? 2 * l->cap : 64;
                size_t *p = (size_t *)kerf__enlarge(l->alloc, l->j, l->count, cap, sizeof *p);
                if (!p) {
                    kerf__boxtree_free(tree);
                    kerf__free(l->alloc, hit);
                    return -1;
                }
                l->j = p;
                l->cap = cap;
            }
            l->j[l->count++] = hit[k];
        }
    }
    l->first[n] = l->count;
    kerf__boxtree_free(tree);
    kerf__free(l->alloc, hit);
    return 0;
}

int kerf__trim_cmp_double(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return a < b ? -1 : (a > b ? 1 : 0);
}

static int boxes_near(const double *a, const double *b, double g)
{
    return !(a[0] - g > b[2] || b[0] - g > a[2] || a[1] - g > b[3] || b[1] - g > a[3]);
}

/* Room for step 3: the scale of the raw pieces, their cut lists, the
 * intersection buffers. */
kerf_status kerf__trim_cuts_new(trim_job *J)
{
    size_t i, n = J->raw.count ? J->raw.count : 1;
    double sbox[4] = { 0, 0, 0, 0 };
    const plist *raw = &J->raw;
    for (i = 0; i < raw->count; ++i) {
        J->scale = fmax(J->scale, fmax(raw->p[i].box[2] - raw->p[i].box[0], raw->p[i].box[3] - raw->p[i].box[1]));
        if (i == 0 || raw->p[i].box[0] < sbox[0]) sbox[0] = raw->p[i].box[0];
        if (i == 0 || raw->p[i].box[1] < sbox[1]) sbox[1] = raw->p[i].box[1];
        if (i == 0 || raw->p[i].box[2] > sbox[2]) sbox[2] = raw->p[i].box[2];
        if (i == 0 || raw->p[i].box[3] > sbox[3]) sbox[3] = raw->p[i].box[3];
    }
    J->scale = fmax(J->scale, fmax(sbox[2] - sbox[0], sbox[3] - sbox[1]));
    J->cuts = (ulist *)kerf__alloc(J->alloc, n * sizeof(ulist));
    J->fcuts = (ulist *)kerf__alloc(J->alloc, n * sizeof(ulist));
    J->isect = (kerf_intersection *)kerf__alloc(J->alloc, 256 * sizeof(kerf_intersection));
    J->iwork = kerf__isect_work_new(J->alloc);
    /* (zeroed before any failure: the clean-up frees their lists) */
    if (J->cuts) memset(J->cuts, 0, n * sizeof(ulist));
    if (J->fcuts) memset(J->fcuts, 0, n * sizeof(ulist));
    if (!J->cuts || !J->fcuts || !J->isect || !J->iwork)
        return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    return KERF_OK;
}

/* Step 3, within a piece that may loop: its self-intersections. */
kerf_status kerf__trim_cut_self(trim_job *J)
{
    size_t i, k;
    for (i = 0; i < J->raw.count; ++i) {
        kerf_bezier a = kerf__trim_pview(&J->raw.p[i]);
        double sum;
        int simple = 1;
        size_t cnt = 0;
        if (J->raw.p[i].cutter) continue;
        kerf_bezier_lasser(&a, &sum, &simple, NULL);
        if (!simple) {
            kerf_curve *one = NULL;
            if (kerf_curve_from_beziers(1, &a, 0, J->alloc, &one, NULL) == KERF_OK &&
                kerf_curve_self_intersect(one, J->itol, J->alloc, J->isect, 256, &cnt, NULL) == KERF_OK)
                for (k = 0; k < cnt; ++k)
                    if (ulist_push(J->alloc, &J->cuts[i], J->isect[k].s) ||
                        ulist_push(J->alloc, &J->cuts[i], J->isect[k].t)) {
                        kerf_curve_free(one);
                        return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
                    }
            kerf_curve_free(one);
        }
    }
    return KERF_OK;
}

/* A hit x (at s on piece i, t on piece j) where one of them is a cutter:
 * it cuts the raw piece only; where the offset of the chain's end point
 * touches its circle (tangentially, at a raw piece's end) nothing changes:
 * hits within KERF_TRIM_TINY tol of the piece's ends are left out (the
 * solver finds such a contact as several hits up to ~1e-8 apart).  Nonzero
 * when out of memory. */
static int cut_by_cutter(trim_job *J, size_t i, size_t j, const kerf_bezier *a, const kerf_bezier *b, double s,
                         double t, const double *x, const double *const *ends)
{
    int ri = J->raw.p[i].cutter ? 0 : 1;
    const double *p0 = ri ? ends[0] : ends[2], *p1 = ri ? ends[1] : ends[3];
    double et = KERF_TRIM_TINY * J->tol;
    if (hypot(x[0] - p0[0], x[1] - p0[1]) <= et || hypot(x[0] - p1[0], x[1] - p1[1]) <= et) return 0;
    {
        /* the cut may end the offset there (the band's boundary goes on
         * along the cutter): a corner of the boundary, its angle counts for
         * the second pass like a corner between raw pieces */
        double ta[2], tb[2], turn;
        kerf__trim_unit_tangent(a, s, ta);
        kerf__trim_unit_tangent(b, t, tb);
        turn = kerf__trim_acute_angle(ta, tb);
        if (turn >= KERF_TRIM_CORNER && turn < *J->sharpest) *J->sharpest = turn;
    }
    return ulist_push(J->alloc, &J->cuts[ri ? i : j], ri ? s : t) ||
           ulist_push(J->alloc, &J->fcuts[ri ? i : j], ri ? s : t);
}

/* Step 3 for the near pair i, j: every intersection of the two cuts both
 * (or the raw piece, when the other is a cutter).  Nonzero when out of
 * memory. */
static int cut_pair(trim_job *J, size_t i, size_t j)
{
    plist *raw = &J->raw;
    kerf_bezier a = kerf__trim_pview(&raw->p[i]), b;
    double ai[2], bi[2], aj[2], bj[2], jt = KERF_TRIM_JOIN * J->itol;
    const double *ends[4] = { ai, bi, aj, bj };
    int joint = 0;
    size_t got, cnt, k;
    if (raw->p[i].cutter && raw->p[j].cutter) return 0;
    if (!boxes_near(raw->p[i].box, raw->p[j].box, J->tol)) return 0;
    b = kerf__trim_pview(&raw->p[j]);
    /* consecutive pieces share an end point: exclude the joint's
     * neighbourhood (two branches of a cusp run within tol there) */
    kerf__trim_pend(&raw->p[i], 0, ai);
    kerf__trim_pend(&raw->p[i], 1, bi);
    kerf__trim_pend(&raw->p[j], 0, aj);
    kerf__trim_pend(&raw->p[j], 1, bj);
    if (hypot(bi[0] - aj[0], bi[1] - aj[1]) <= jt) joint |= 1;
    if (hypot(ai[0] - bj[0], ai[1] - bj[1]) <= jt) joint |= 2;
    /* anything near but the next piece of the chain */
    if (!(j == i + 1 && (joint & 1))) raw->p[i].crowded = raw->p[j].crowded = 1;
    /* (a consecutive pair separated at its joint costs one test there:
     * kerf__intersect_pair's joint_apart) */
    got = kerf__intersect_pair(&a, &b, J->itol, joint, J->scale, J->iwork, J->isect, 256);
    if (got == (size_t)-1) {
        /* overlapping stretches (round joins of two corners that touch, on
         * one circle): each cut where the other ends on it (ends_on); the
         * distance test drops what lies in another's band, and the chaining
         * the second copy of the rest (an open chain on a closed loop) */
        double ua[2], ub[2];
        int na = kerf__trim_ends_on(&a, &b, J->tol, ua), nb = kerf__trim_ends_on(&b, &a, J->tol, ub), e;
        for (e = 0; e < na + nb; ++e)
            if (ulist_push(J->alloc, e < na ? &J->cuts[i] : &J->cuts[j], e < na ? ua[e] : ub[e - na])) return -1;
        return 0;
    }
    cnt = got < 256 ? got : 256;
    for (k = 0; k < cnt; ++k) {
        double s = J->isect[k].s, t = J->isect[k].t, *x = J->isect[k].point;
        if (raw->p[i].cutter || raw->p[j].cutter) {
            if (cut_by_cutter(J, i, j, &a, &b, s, t, x, ends)) return -1;
            continue;
        }
        /* end point to end point contacts (consecutive pieces) are joints */
        if ((hypot(x[0] - ai[0], x[1] - ai[1]) <= jt || hypot(x[0] - bi[0], x[1] - bi[1]) <= jt) &&
            (hypot(x[0] - aj[0], x[1] - aj[1]) <= jt || hypot(x[0] - bj[0], x[1] - bj[1]) <= jt))
            continue;
        if (ulist_push(J->alloc, &J->cuts[i], s) || ulist_push(J->alloc, &J->cuts[j], t)) return -1;
    }
    return 0;
}

/* Step 3 between pieces: pairs whose boxes come within tol (a box tree: a
 * sweep over x compared every pair sharing an x-range), each cut. */
kerf_status kerf__trim_cut_pairs(trim_job *J)
{
    pair_list near;
    size_t a0, b0;
    int fail = 0;
    memset(&near, 0, sizeof near);
    near.alloc = J->alloc;
    fail = near_pairs(&J->raw, J->tol, &near) != 0;
    for (a0 = 0; a0 < J->raw.count && !fail; ++a0)
        for (b0 = near.first[a0]; b0 < near.first[a0 + 1] && !fail; ++b0) fail = cut_pair(J, a0, near.j[b0]);
    pair_list_free(&near);
    return fail ? kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory") : KERF_OK;
}
