/*
 * contract.h - what every fuzz target checks on every call (the ABI
 * contract, docs/abi-stability.md and docs/error-handling.md): the status
 * is one kerf defines, the report's status equals the return, its message
 * is NUL-terminated, and on an error the outputs are untouched and an
 * out-handle is NULL.  A violation aborts, which libFuzzer reports with
 * the input.  (How the inputs are read from the fuzzer's bytes: input.h.)
 */
#ifndef KERF_FUZZ_CONTRACT_H
#define KERF_FUZZ_CONTRACT_H

#include <kerf/kerf.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FUZZ_SENTINEL 12345.678

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static inline void fuzz_fail(const char *what, kerf_status st, const kerf_report *r)
{
    fprintf(stderr, "contract violated: %s (status %d, report status %d, message '%.200s')\n", what, (int)st,
            r ? (int)r->status : 0, r ? r->message : "");
    abort();
}

/* The status and report of one call. */
static inline void fuzz_check(kerf_status st, const kerf_report *r)
{
    if (st < KERF_ERR_RANGE || st > KERF_WARN_ILL_CONDITIONED) fuzz_fail("status out of range", st, r);
    if (r->status != st) fuzz_fail("report status differs from the return", st, r);
    if (memchr(r->message, 0, sizeof r->message) == NULL) fuzz_fail("message not NUL-terminated", st, r);
}

/* An output buffer filled with the sentinel, and the check that an error
 * left it so. */
static inline void fuzz_fill(double *out, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) out[i] = FUZZ_SENTINEL;
}

static inline void fuzz_untouched(kerf_status st, const double *out, size_t n, const kerf_report *r)
{
    size_t i;
    if (st >= 0) return;
    for (i = 0; i < n; ++i)
        if (out[i] != FUZZ_SENTINEL) fuzz_fail("an error wrote an output", st, r);
}

static inline void fuzz_handle(kerf_status st, const void *h, const kerf_report *r)
{
    if (st < 0 && h != NULL) fuzz_fail("an error left an out-handle set", st, r);
    if (st >= 0 && h == NULL) fuzz_fail("success without an out-handle", st, r);
}

/* One call whose outputs out[0 .. n) must stay as they were when it fails:
 * fill them with the sentinel, call, check the status and the outputs.
 * Needs `kerf_status st` and `kerf_report r` in scope. */
#define FUZZ_CALL(out, n, call)            \
    do {                                   \
        fuzz_fill((out), (n));             \
        st = (call);                       \
        fuzz_check(st, &r);                \
        fuzz_untouched(st, (out), (n), &r); \
    } while (0)

#endif
