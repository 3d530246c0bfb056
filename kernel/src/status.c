/*
 * status.c - status names, version queries, the report struct, allocation.
 *
 * Every public function receives an optional caller-owned kerf_report and
 * fills it through kerf__begin / kerf__fail / kerf__done.  There is no global
 * or thread-local "last error": detail travels only in the caller's struct.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

const char *kerf_status_str(kerf_status status)
{
    switch (status) {
    case KERF_OK: return "KERF_OK: success";
    case KERF_WARN_TOLERANCE: return "KERF_WARN_TOLERANCE: tolerance not reached within the limits";
    case KERF_WARN_ILL_CONDITIONED: return "KERF_WARN_ILL_CONDITIONED: solved, but ill-conditioned";
    case KERF_ERR_NULL: return "KERF_ERR_NULL: a required pointer is NULL";
    case KERF_ERR_INVALID: return "KERF_ERR_INVALID: an argument is out of range";
    case KERF_ERR_NONFINITE: return "KERF_ERR_NONFINITE: NaN or infinite input";
    case KERF_ERR_DEGENERATE: return "KERF_ERR_DEGENERATE: degenerate input";
    case KERF_ERR_NO_CONVERGENCE: return "KERF_ERR_NO_CONVERGENCE: iteration did not converge";
    case KERF_ERR_NOMEM: return "KERF_ERR_NOMEM: out of memory";
    case KERF_ERR_BUFFER: return "KERF_ERR_BUFFER: output buffer too small";
    case KERF_ERR_WEIGHT: return "KERF_ERR_WEIGHT: a weight is zero or negative";
    case KERF_ERR_KNOTS: return "KERF_ERR_KNOTS: invalid knot vector";
    case KERF_ERR_DOMAIN: return "KERF_ERR_DOMAIN: parameter outside the domain";
    case KERF_ERR_VERSION: return "KERF_ERR_VERSION: unknown struct version";
    case KERF_ERR_RANGE: return "KERF_ERR_RANGE: a number outside the accepted range";
    default: return "KERF_UNKNOWN: unknown status code";
    }
}

const char *kerf_version(void) { return KERF_VERSION_STRING; }

int kerf_abi_version(void) { return KERF_ABI_VERSION; }

kerf_status kerf_report_init(kerf_report *report, uint32_t version)
{
    if (!report) return KERF_ERR_NULL;
    if (version != KERF_REPORT_VERSION) return KERF_ERR_VERSION;
    memset(report, 0, sizeof *report);
    report->version = version;
    report->index = -1;
    return KERF_OK;
}

kerf_status kerf__begin(kerf_report *r)
{
    if (!r) return KERF_OK;
    if (r->version < 1u) return KERF_ERR_VERSION;
    r->status = KERF_OK;
    r->argument = 0;
    r->index = -1;
    r->iterations = 0;
    r->residual = 0.0;
    r->message[0] = '\0';
    return KERF_OK;
}

kerf_status kerf__fail(kerf_report *r, kerf_status s, int argument, long long index,
                       const char *fmt, ...)
{
    if (r) {
        va_list ap;
        r->status = s;
        r->argument = argument;
        r->index = (int64_t)index;
        va_start(ap, fmt);
        vsnprintf(r->message, sizeof r->message, fmt, ap);
        va_end(ap);
    }
    return s;
}

kerf_status kerf__done(kerf_report *r, kerf_status s)
{
    if (r) r->status = s;
    return s;
}

void *kerf__alloc(const kerf_allocator *a, size_t size)
{
    if (size == 0) size = 1;
    if (a && a->alloc) return a->alloc(a->ctx, size);
    return malloc(size);
}

void *kerf__enlarge(const kerf_allocator *a, void *old, size_t used, size_t cap, size_t elem)
{
    void *p;
    if (!a || (!a->alloc && !a->free)) {
        /* the C library's: realloc may grow in place (or remap pages)
         * instead of copying; on failure old stays valid, as below */
        size_t bytes = cap * elem;
        (void)used;
        return realloc(old, bytes > 0 ? bytes : 1);
    }
    p = kerf__alloc(a, cap * elem);
    if (!p) return NULL;
    if (used) memcpy(p, old, used * elem);
    kerf__free(a, old);
    return p;
}

void kerf__free(const kerf_allocator *a, void *p)
{
    if (!p) return;
    if (a && a->free) {
        a->free(a->ctx, p);
        return;
    }
    free(p);
}

kerf_status kerf__check_ptr(const void *p, int arg, const char *name, kerf_report *r)
{
    if (p) return KERF_OK;
    return kerf__fail(r, KERF_ERR_NULL, arg, -1, "argument %d (%s) is NULL", arg, name);
}

kerf_status kerf__check_param(double t, double lo, double hi, int arg, long long index,
                              kerf_report *r)
{
    if (!kerf__finite(t))
        return kerf__fail(r, KERF_ERR_NONFINITE, arg, index, "parameter %lld is not finite",
                          index < 0 ? 0LL : index);
    if (t < lo || t > hi)
        return kerf__fail(r, KERF_ERR_DOMAIN, arg, index,
                          "parameter %lld = %.17g is outside the domain [%.17g, %.17g]",
                          index < 0 ? 0LL : index, t, lo, hi);
    return KERF_OK;
}

kerf_status kerf__check_coord(double x, int arg, long long index, const char *what, kerf_report *r)
{
    if (!kerf__finite(x))
        return kerf__fail(r, KERF_ERR_NONFINITE, arg, index, "%s %lld has a non-finite coordinate", what,
                          index < 0 ? 0LL : index);
    if (fabs(x) > KERF_COORD_MAX)
        return kerf__fail(r, KERF_ERR_RANGE, arg, index, "%s %lld: coordinate %.17g is beyond the accepted range %g", what,
                          index < 0 ? 0LL : index, x, KERF_COORD_MAX);
    return KERF_OK;
}

kerf_status kerf__check_weight(double w, int arg, long long index, kerf_report *r)
{
    if (!kerf__finite(w))
        return kerf__fail(r, KERF_ERR_NONFINITE, arg, index, "weight %lld is not finite", index < 0 ? 0LL : index);
    if (!(w > 0.0))
        return kerf__fail(r, KERF_ERR_WEIGHT, arg, index, "weight %lld = %g is not positive",
                          index < 0 ? 0LL : index, w);
    if (w > KERF_WEIGHT_MAX || w < 1.0 / KERF_WEIGHT_MAX)
        return kerf__fail(r, KERF_ERR_RANGE, arg, index, "weight %lld = %g is outside [%g, %g]",
                          index < 0 ? 0LL : index, w, 1.0 / KERF_WEIGHT_MAX, KERF_WEIGHT_MAX);
    return KERF_OK;
}

kerf_status kerf__check_length(double x, int arg, const char *name, kerf_report *r)
{
    if (!kerf__finite(x)) return kerf__fail(r, KERF_ERR_NONFINITE, arg, -1, "%s is not finite", name);
    if (fabs(x) > KERF_COORD_MAX)
        return kerf__fail(r, KERF_ERR_RANGE, arg, -1, "%s = %.17g is beyond %g", name, x, KERF_COORD_MAX);
    return KERF_OK;
}

kerf_status kerf__check_bezier(const kerf_bezier *c, int arg, kerf_report *r)
{
    size_t i, k;
    if (!c) return kerf__fail(r, KERF_ERR_NULL, arg, -1, "argument %d (curve) is NULL", arg);
    if (c->degree > KERF_MAX_DEGREE)
        return kerf__fail(r, KERF_ERR_INVALID, arg, -1, "degree %zu exceeds KERF_MAX_DEGREE (%d)",
                          c->degree, KERF_MAX_DEGREE);
    if (c->dim < 1 || c->dim > KERF_MAX_DIM)
        return kerf__fail(r, KERF_ERR_INVALID, arg, -1, "dim %zu is outside 1..%d", c->dim,
                          KERF_MAX_DIM);
    if (!c->points)
        return kerf__fail(r, KERF_ERR_NULL, arg, -1, "curve points pointer is NULL");
    for (i = 0; i <= c->degree; ++i) {
        for (k = 0; k < c->dim; ++k)
            KERF_TRY(kerf__check_coord(c->points[i * c->dim + k], arg, (long long)i, "control point", r));
        if (c->weights) KERF_TRY(kerf__check_weight(c->weights[i], arg, (long long)i, r));
    }
    return KERF_OK;
}
