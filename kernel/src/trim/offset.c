/*
 * trim/offset.c - kerf_region_offset: its arguments, degenerate ends
 * replaced, crossing loops replaced by their union, the passes (a second with
 * finer raw offsets where trimming cut a sharp corner); region_offset runs
 * the stages in order.
 *
 * The job (trim_job) goes raw.c -> cut.c -> classify.c -> chain.c ->
 * cleanup.c (trimming.md, "Global trimming", "Sharp corners").
 */
#include <float.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "trim_internal.h"

/* When trimming cut a corner sharper than that (sin(phi / 2) < KERF_TRIM_RAW),
 * the region is offset once more with the raw offsets within
 * KERF_TRIM_RAW_SHARP sin(phi / 2) tol, but not finer than KERF_TRIM_RAW_MIN tol
 * (crossings under 2.3 degrees stay beyond the bound). */
#define KERF_TRIM_RAW_SHARP 0.9
#define KERF_TRIM_RAW_MIN 0.02

static kerf_status region_offset(const kerf_region *region, double d, double tol, double rawf,
                                 const kerf_trim_options *options, const kerf_allocator *alloc,
                                 kerf_region **out, double *sharpest, kerf_report *report);

/* The trimmed offset (region_offset), and once more with finer raw offsets
 * where it cut a sharp corner. */
static kerf_status offset_passes(const kerf_region *region, double d, double tol, const kerf_trim_options *options,
                                 const kerf_allocator *alloc, kerf_region **out, kerf_report *report)
{
    double phi = 0.5 * KERF_PI;
    kerf_status st = region_offset(region, d, tol, KERF_TRIM_RAW, options, alloc, out, &phi, report);
    if (st >= 0 && *out) {
        /* a corner cut where raw pieces cross at phi is off by up to
         * KERF_TRIM_RAW tol / sin(phi / 2): where that exceeds tol, once
         * more with the raw offsets tight enough for the sharpest cut */
        double s = sin(0.5 * phi), phi2 = 0.5 * KERF_PI;
        if (KERF_TRIM_RAW > s) {
            kerf_region *again = NULL;
            kerf_report r2 = KERF_REPORT_INIT;
            double rawf = KERF_TRIM_RAW_SHARP * s;
            kerf_status st2;
            if (rawf < KERF_TRIM_RAW_MIN) rawf = KERF_TRIM_RAW_MIN;
            st2 = region_offset(region, d, tol, rawf, options, alloc, &again, &phi2, &r2);
            if (st2 >= 0 && again) {
                kerf_region_free(*out);
                *out = again;
                st = st2;
                if (report) {
                    r2.version = report->version;
                    *report = r2;
                }
            }
            /* (a failed second pass keeps the first result: the same up to its corners) */
        }
    }
    return st;
}

/* The region with its loops' degenerate ends replaced (regular.c) and their
 * zero-width spikes folded away (spikes.c), moving no point by more than h,
 * and without the loops that fold away whole (they bound nothing; origin
 * maps the loops kept to their input indices) into *out, or NULL when every
 * loop is regular already.  Returns 0, or -1 when out of memory. */
static int regular_region(const kerf_region *region, double h, const kerf_allocator *alloc, kerf_region **out)
{
    size_t i, j, kept = 0;
    kerf_region *r = NULL;
    *out = NULL;
    for (i = 0; i < region->count; ++i) {
        kerf_curve *c = NULL, *u = NULL;
        int flat = 0;
        if (kerf__curve_regular(region->loops[i], h, alloc, &c) != KERF_OK) goto nomem;
        if (kerf__loop_unspiked(c ? c : region->loops[i], h, alloc, &u, &flat) != KERF_OK) {
            kerf_curve_free(c);
            goto nomem;
        }
        if (u || flat) {
            kerf_curve_free(c);
            c = u;
        }
        if (!c && !flat) continue;
        if (!r) {
            r = kerf__trim_region_new(alloc, region->count);
            if (r) r->origin = (size_t *)kerf__alloc(alloc, region->count * sizeof(size_t));
            if (!r || !r->origin) {
                kerf_curve_free(c);
                goto nomem;
            }
            r->crossing = region->crossing;
            r->count = region->count;
            for (j = 0; j < region->count; ++j) {
                r->loops[j] = NULL;
                r->origin[j] = j;
            }
        }
        r->loops[i] = c;
        if (flat) r->origin[i] = (size_t)-1;
    }
    if (!r) return 0;
    for (i = 0; i < region->count; ++i) {
        if (r->origin[i] == (size_t)-1) continue;
        if (!r->loops[i] && kerf__trim_copy_curve(region->loops[i], 0, alloc, &r->loops[i]) != KERF_OK) goto nomem;
        r->loops[kept] = r->loops[i];
        if (kept != i) r->loops[i] = NULL;
        r->origin[kept++] = region->origin ? region->origin[i] : i;
    }
    r->count = kept;
    *out = r;
    return 0;
nomem:
    kerf_region_free(r);
    return -1;
}

static kerf_status region_offset_regular(const kerf_region *region, double d, double tol,
                                         const kerf_trim_options *options, const kerf_allocator *alloc,
                                         kerf_region **out, kerf_report *report);

/* The largest coordinate magnitude of a region's control points. */
static double region_coord_max(const kerf_region *region)
{
    size_t i;
    double m = 0.0;
    for (i = 0; i < region->count; ++i) m = fmax(m, kerf__curve_coord_max(region->loops[i]));
    return m;
}

kerf_status kerf_region_offset(const kerf_region *region, double d, double tol, const kerf_trim_options *options,
                               const kerf_allocator *alloc, kerf_region **out, kerf_report *report)
{
    kerf_region *reg = NULL;
    kerf_status st;
    if (region && out && tol > 0 && kerf__finite(tol) && kerf__finite(d)) {
        /* a tolerance the coordinates' rounding cannot meet, or one as
         * large as the distance, gives no offset worth the name (a circle
         * of radius 1e8 at tol 1e-7 vanished; --tol 0.5 at d = 0.1 was
         * taken) */
        double m = region_coord_max(region) + fabs(d);
        if (tol < KERF_TOL_REL_MIN * m) {
            KERF_BEGIN(report);
            *out = NULL;
            return kerf__fail(report, KERF_ERR_RANGE, 3, -1,
                              "tol %g is below what double precision resolves at coordinates of %g: at least %g",
                              tol, m, KERF_TOL_REL_MIN * m);
        }
        if (d != 0.0 && tol >= fabs(d)) {
            KERF_BEGIN(report);
            *out = NULL;
            return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "tol %g is not smaller than |d| = %g", tol, fabs(d));
        }
    }
    if (region && out && tol > 0 && kerf__finite(tol)) {
        /* degenerate ends (coincident control points, zero-length segments)
         * replaced within KERF_REG_MOVE tol first */
        if (regular_region(region, KERF_REG_MOVE * tol, alloc, &reg) != 0) {
            KERF_BEGIN(report);
            *out = NULL;
            return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
        }
    }
    st = region_offset_regular(reg ? reg : region, d, tol, options, alloc, out, report);
    kerf_region_free(reg);
    return st;
}

/* input_union of the region's closed loops, its open chains added to the
 * union as they are (a line drawn along a frame's edge: with it the union
 * was not read at all, and the walls two holes share stayed).  *out NULL
 * when the union does not chain; returns nonzero when out of memory. */
static int union_with_open(const kerf_region *region, double tol, const kerf_allocator *alloc, kerf_region **out)
{
    size_t i, nc = 0, no = 0;
    kerf_region view = *region, *u = NULL;
    const kerf_curve **all = NULL;
    int fail = 0;
    *out = NULL;
    for (i = 0; i < region->count; ++i) kerf_curve_is_closed(region->loops[i]) ? ++nc : ++no;
    if (no == 0) return kerf__trim_input_union(region, tol, NULL, alloc, out);
    view.loops = (kerf_curve **)kerf__alloc(alloc, (nc ? nc : 1) * sizeof *view.loops);
    if (!view.loops) return -1;
    view.count = 0;
    view.origin = NULL;
    for (i = 0; i < region->count; ++i)
        if (kerf_curve_is_closed(region->loops[i])) view.loops[view.count++] = region->loops[i];
    if (kerf__trim_input_union(&view, tol, NULL, alloc, &u) != 0) fail = -1;
    kerf__free(alloc, view.loops);
    if (fail || !u) return fail;
    all = (const kerf_curve **)kerf__alloc(alloc, (u->count + no) * sizeof *all);
    if (!all) {
        kerf_region_free(u);
        return -1;
    }
    for (i = 0; i < u->count; ++i) all[i] = u->loops[i];
    for (i = 0, nc = u->count; i < region->count; ++i)
        if (!kerf_curve_is_closed(region->loops[i])) all[nc++] = region->loops[i];
    {
        kerf_status st = kerf_region_from_curves(nc, all, tol, alloc, out, NULL);
        if (st != KERF_OK) *out = NULL;
        fail = st == KERF_ERR_NOMEM ? -1 : 0;
    }
    kerf__free(alloc, (void *)all);
    kerf_region_free(u);
    return fail;
}

static kerf_status region_offset_regular(const kerf_region *region, double d, double tol,
                                         const kerf_trim_options *options, const kerf_allocator *alloc,
                                         kerf_region **out, kerf_report *report)
{
    int crossing = region ? region->crossing : 0;
    if (region && out && !crossing && d != 0.0 && kerf__finite(d) && tol > 0 && kerf__finite(tol)) {
        /* loops apart by less than the intersections' tolerance, not the
         * closing one, overlap too (two squares of one grid sharing an
         * edge, 1e-8 apart where their transforms rounded differently):
         * their offsets along it lie inside the set they fill */
        crossing = kerf__trim_loops_cross(region, tol / KERF_TRIM_ISECT, alloc, NULL, NULL, NULL, NULL);
        if (crossing < 0) {
            KERF_BEGIN(report);
            *out = NULL;
            return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
        }
    }
    if (region && out && crossing && d != 0.0 && kerf__finite(d) && tol > 0 && kerf__finite(tol)) {
        /* closed loops that cross: their union is offset (input_union; if
         * its pieces do not chain, the loops as they are) */
        kerf_region *u = NULL;
        kerf_status st;
        *out = NULL;
        if (union_with_open(region, tol, alloc, &u) != 0) {
            KERF_BEGIN(report);
            return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
        }
        if (u) {
            st = offset_passes(u, d, tol, options, alloc, out, report);
            kerf_region_free(u);
            return st;
        }
    }
    return offset_passes(region, d, tol, options, alloc, out, report);
}

/* The arguments of region_offset checked, the options (any version) into
 * *o. */
static kerf_status trim_args(const kerf_region *region, double d, double tol, const kerf_trim_options *options,
                             kerf_trim_options *o, kerf_report *report)
{
    KERF_TRY(kerf__check_ptr(region, 1, "region", report));
    KERF_TRY(kerf__check_length(d, 2, "d", report));
    if (!(tol > 0) || !kerf__finite(tol)) return kerf__fail(report, KERF_ERR_INVALID, 3, -1, "tol must be positive");
    KERF_TRY(kerf__check_length(tol, 3, "tol", report));
    if (options) {
        if (options->version != 1u && options->version != KERF_TRIM_OPTIONS_VERSION)
            return kerf__fail(report, KERF_ERR_VERSION, 4, -1, "trim options version %u is unknown", options->version);
        if (options->join < KERF_JOIN_ROUND || options->join > KERF_JOIN_BEVEL || !(options->miter_limit >= 1.0) ||
            options->cap < KERF_CAP_BUTT || options->cap > KERF_CAP_SQUARE ||
            options->method < 0 || options->method >= KERF_OFFSET_METHOD_COUNT || options->method == KERF_OFFSET_EXACT)
            return kerf__fail(report, KERF_ERR_INVALID, 4, -1, "invalid trim options (join, miter_limit >= 1, method)");
        /* version 1 callers' struct ends before fillet: copy only what they have */
        memcpy(o, options, options->version == 1u ? offsetof(kerf_trim_options, fillet) : sizeof *o);
        o->version = KERF_TRIM_OPTIONS_VERSION;
        if (!(o->fillet >= 0.0) || !kerf__finite(o->fillet))
            return kerf__fail(report, KERF_ERR_INVALID, 4, -1, "fillet radius %g must be >= 0 and finite", o->fillet);
    }
    return KERF_OK;
}

/* The offset at d = 0: the loops copied into r. */
static kerf_status offset_zero(const kerf_region *region, const kerf_allocator *alloc, kerf_region *r,
                               kerf_report *report)
{
    size_t i;
    r->loops = (kerf_curve **)kerf__alloc(alloc, region->count * sizeof(kerf_curve *));
    if (!r->loops) return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    for (i = 0; i < region->count; ++i) {
        if (kerf__trim_copy_curve(region->loops[i], 0, alloc, &r->loops[i]) != KERF_OK) {
            r->count = i;
            return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
        }
        r->count = i + 1;
    }
    return kerf__done(report, KERF_OK);
}

/* Whether the pieces are tested for their side (inside the closed loops'
 * region for d < 0, outside for d > 0): every point of a region's offset
 * lies on the side of d, |d| from the input, for closed input and for
 * outlines grown with it.  The rings that test it are within a quarter of
 * |d| - KERF_TRIM_RAW tol of the input (closed_index, classify.c), and a
 * valid piece's point is farther than that from it, so the answer is sure
 * at any |d| > tol. */
static int trim_sided(const kerf_region *region, const kerf_trim_options *o, double d)
{
    int has_open = 0, has_closed = 0;
    size_t i;
    for (i = 0; i < region->count; ++i) {
        if (kerf_curve_is_closed(region->loops[i]))
            has_closed = 1;
        else
            has_open = 1;
    }
    return (!has_open || (o->outline && d > 0.0)) && has_closed;
}

static void job_free(trim_job *J)
{
    size_t i;
    const kerf_allocator *alloc = J->alloc;
    if (J->cuts)
        for (i = 0; i < J->raw.count; ++i) kerf__free(alloc, J->cuts[i].u);
    kerf__free(alloc, J->cuts);
    if (J->fcuts)
        for (i = 0; i < J->raw.count; ++i) kerf__free(alloc, J->fcuts[i].u);
    kerf__free(alloc, J->fcuts);
    kerf__free(alloc, J->isect);
    kerf__isect_work_free(J->iwork);
    kerf__trim_plist_free(&J->raw);
    kerf__trim_plist_free(&J->kept);
    kerf__free(alloc, J->shapes.s);
    kerf__boxtree_free(J->shapes.tree);
    kerf__free(alloc, J->index.s);
    kerf__boxtree_free(J->index.tree);
    kerf__trim_closed_index_free(&J->closed, alloc);
}

/* Steps 6 and the clean-up: the kept pieces chained into r's loops, the
 * duplicates, the wrong side's, misoriented and left-over loops dropped;
 * *open_left the open chains closed input left.  The offset of closed
 * loops (and of outlines) is closed loops: an open chain left over lies on
 * one of them (a sliver cut between a crossing and a tangential contact of
 * overlapping pieces); closed slivers are dropped whatever the input.  Open
 * chains offset on one side give open chains, joined where one ends as
 * another starts. */
static kerf_status assemble(trim_job *J, kerf_region *r, size_t *open_left)
{
    const kerf_region *region = J->region;
    double d = J->d, tol = J->tol;
    int all_closed = 1;
    kerf_status st;
    size_t i;
    kerf__trim_drop_cusp_slivers(&J->kept, KERF_TRIM_JOIN * tol);
    for (i = 0; i < region->count; ++i)
        if (!kerf_curve_is_closed(region->loops[i]) && !J->o.outline) all_closed = 0;
    st = kerf__trim_build_loops(&J->kept, KERF_TRIM_JOIN * tol, tol, J->o.fillet, !all_closed, J->alloc, r,
                                J->sharpest);
    if (st < 0) return kerf__fail(J->report, st, 5, -1, "assembling the loops failed: %s", kerf_status_str(st));
    if (kerf__trim_drop_duplicates(r, tol, J->alloc) != 0)
        return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    if (all_closed && (d > 0.0 || !J->o.outline || !kerf__trim_has_open_chain(region)))
        kerf__trim_drop_wrong_side(r, &J->closed, d);
    if (all_closed && kerf__trim_drop_misoriented(r, J->alloc) != KERF_OK)
        return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    if (all_closed &&
        kerf__trim_drop_leftovers(r, &J->index, fabs(d) - KERF_TRIM_DEEP * tol, KERF_TRIM_JOIN * tol, tol,
                                  J->alloc) != 0)
        return kerf__fail(J->report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    if (all_closed)
        for (i = 0; i < r->count; ++i)
            if (!kerf_curve_is_closed(r->loops[i])) ++*open_left;
    return KERF_OK;
}

/* The status of a finished offset.  Closed input whose loops did not all
 * close: the result is not a region's boundary (trimming.md, known limits:
 * bevels and miters at large distances) -- said, not passed off as one,
 * with the cause most worth naming: loops that cross, whose union could
 * not be formed (kerf_region_offset). */
static kerf_status trim_status(trim_job *J, size_t open_left)
{
    const kerf_region *region = J->region;
    size_t la = 0, lb = 0;
    double at[2] = { 0, 0 };
    if (!open_left)
        return J->missed ? kerf__fail(J->report, KERF_WARN_TOLERANCE, 3, -1, "an offset missed its tolerance somewhere")
                         : kerf__done(J->report, KERF_OK);
    if (kerf__trim_loops_cross(region, J->tol / KERF_TRIM_ISECT, J->alloc, &la, &lb, at, NULL) > 0)
        return kerf__fail(J->report, KERF_WARN_TOLERANCE, 1, (long long)open_left,
                          "closed input left %zu open chains: input loops %zu and %zu cross at (%.9g, %.9g), "
                          "and a region's loops may touch but not cross",
                          open_left, loop_name(region, la), loop_name(region, lb), at[0], at[1]);
    return kerf__fail(J->report, KERF_WARN_TOLERANCE, 1, (long long)open_left,
                      "closed input left %zu open chains: the trimming could not close them", open_left);
}

static kerf_status region_offset(const kerf_region *region, double d, double tol, double rawf,
                                 const kerf_trim_options *options, const kerf_allocator *alloc,
                                 kerf_region **out, double *sharpest, kerf_report *report)
{
    trim_job J;
    kerf_trim_options o0 = KERF_TRIM_OPTIONS_INIT;
    size_t open_left = 0;
    kerf_status st;
    kerf_region *r;
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(out, 6, "out", report));
    *out = NULL;
    memset(&J, 0, sizeof J);
    J.o = o0;
    KERF_TRY(trim_args(region, d, tol, options, &J.o, report));
    r = kerf__trim_region_new(alloc, 1);
    if (!r) return kerf__fail(report, KERF_ERR_NOMEM, 5, -1, "out of memory");
    kerf__free(alloc, r->loops);
    r->loops = NULL;
    if (d == 0.0) {
        st = offset_zero(region, alloc, r, report);
        if (st < 0)
            kerf_region_free(r);
        else
            *out = r;
        return st;
    }
    J.region = region;
    J.d = d;
    J.tol = tol;
    J.rawf = rawf;
    J.itol = tol / KERF_TRIM_ISECT;
    J.alloc = alloc;
    J.report = report;
    J.sharpest = sharpest;
    J.sided = trim_sided(region, &J.o, d);
    J.raw.alloc = J.kept.alloc = J.shapes.alloc = alloc;
    st = kerf__trim_raw_offsets(&J);
    if (st >= 0) st = kerf__trim_cuts_new(&J);
    if (st >= 0) st = kerf__trim_cut_self(&J);
    if (st >= 0) st = kerf__trim_cut_pairs(&J);
    if (st >= 0) st = kerf__trim_classify(&J);
    if (st >= 0) st = assemble(&J, r, &open_left);
    if (st >= 0) {
        *out = r;
        r = NULL;
        st = trim_status(&J, open_left);
    }
    job_free(&J);
    if (r) kerf_region_free(r);
    return st;
}
