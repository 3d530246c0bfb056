/*
 * contract.h - what every fuzz target checks on every call (the ABI
 * contract, docs/abi-stability.md and docs/error-handling.md): the status
 * is one kerf defines, the report's status equals the return, its message
 * is NUL-terminated, and on an error the outputs are untouched and an
 * out-handle is NULL.  A violation aborts, which libFuzzer reports with
 * the input.  Also the input reader: numbers taken from the fuzzer's bytes.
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

/* Bytes as numbers: a cursor over the input. */
typedef struct {
    const uint8_t *p;
    size_t n;
} fuzz_in;

static inline uint8_t fuzz_u8(fuzz_in *in)
{
    uint8_t v = 0;
    if (in->n) {
        v = *in->p++;
        in->n--;
    }
    return v;
}

/* A double: mostly small values on a grid (so that geometry meets and
 * crosses), sometimes any bit pattern (NaN, inf, huge, denormal). */
static inline double fuzz_num(fuzz_in *in)
{
    uint8_t tag = fuzz_u8(in);
    if (tag < 200) return ((int)fuzz_u8(in) - 128) / 16.0 + (tag % 8) / 128.0;
    if (tag < 240) {
        int8_t e = (int8_t)fuzz_u8(in);
        return ((int)fuzz_u8(in) - 128) * pow(2.0, e / 2);
    }
    {
        double v = 0.0;
        uint8_t b[8];
        size_t k;
        for (k = 0; k < 8; ++k) b[k] = fuzz_u8(in);
        memcpy(&v, b, 8);
        return v;
    }
}

/* A weight: positive mostly, sometimes anything. */
static inline double fuzz_weight(fuzz_in *in)
{
    uint8_t tag = fuzz_u8(in);
    return tag < 240 ? 0.25 + tag / 64.0 : fuzz_num(in);
}

#endif
