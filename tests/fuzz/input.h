/*
 * input.h - how the fuzz targets read their inputs from the fuzzer's bytes:
 * a cursor, numbers (mostly small values on a grid, so that geometry meets
 * and crosses, sometimes any bit pattern), weights, Bezier segments and
 * planar chains.
 */
#ifndef KERF_FUZZ_INPUT_H
#define KERF_FUZZ_INPUT_H

#include <kerf/kerf.h>

#include <math.h>
#include <stdint.h>
#include <string.h>

#define FUZZ_CHAIN_MAX 6
#define FUZZ_CHAIN_STORE (FUZZ_CHAIN_MAX * 12)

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

/* A Bézier segment as fuzz_bezier and fuzz_measure read it: a shape byte
 * (bit 7: any degree up to 33, else 0..7; bit 6: rational), a dimension
 * byte, npre numbers into pre (the target's parameters), then the points
 * and the weights.  pts holds (KERF_MAX_DEGREE + 2) * KERF_MAX_DIM doubles,
 * w KERF_MAX_DEGREE + 2.  Returns the shape byte. */
static inline uint8_t fuzz_read_bezier(fuzz_in *in, kerf_bezier *b, double *pts, double *w, double *pre,
                                       size_t npre)
{
    uint8_t shape = fuzz_u8(in);
    size_t degree = shape & 0x80 ? fuzz_u8(in) % 34 : shape % 8, dim = 1 + (fuzz_u8(in) % 5), i;
    for (i = 0; i < npre; ++i) pre[i] = fuzz_num(in);
    if (dim > KERF_MAX_DIM && (shape & 1)) dim = 2;
    for (i = 0; i < (KERF_MAX_DEGREE + 2) * KERF_MAX_DIM; ++i) pts[i] = i < (degree + 1) * dim ? fuzz_num(in) : 0.0;
    for (i = 0; i < KERF_MAX_DEGREE + 2; ++i) w[i] = fuzz_weight(in);
    b->degree = degree;
    b->dim = dim;
    b->points = pts;
    b->weights = shape & 0x40 ? w : NULL;
    return shape;
}

/* A planar chain of up to FUZZ_CHAIN_MAX segments of degree 1..3 whose consecutive ends
 * meet; closed ones end at their start.  store: FUZZ_CHAIN_STORE doubles. */
static inline kerf_curve *fuzz_chain(fuzz_in *in, int closed, double *store)
{
    kerf_bezier segs[FUZZ_CHAIN_MAX];
    size_t n = 1 + fuzz_u8(in) % FUZZ_CHAIN_MAX, k, i;
    double x = fuzz_num(in), y = fuzz_num(in), x0 = x, y0 = y;
    kerf_curve *c = NULL;
    for (k = 0; k < n; ++k) {
        double *p = store + k * 8, *w = store + FUZZ_CHAIN_MAX * 8 + k * 4;
        uint8_t shape = fuzz_u8(in);
        size_t deg = 1 + shape % 3;
        p[0] = x;
        p[1] = y;
        for (i = 1; i <= deg; ++i) {
            p[2 * i] = fuzz_num(in);
            p[2 * i + 1] = fuzz_num(in);
        }
        if (closed && k + 1 == n) {
            p[2 * deg] = x0;
            p[2 * deg + 1] = y0;
        }
        for (i = 0; i <= deg; ++i) w[i] = fuzz_weight(in);
        x = p[2 * deg];
        y = p[2 * deg + 1];
        segs[k].degree = deg;
        segs[k].dim = 2;
        segs[k].points = p;
        segs[k].weights = shape & 0x40 ? w : NULL;
    }
    if (kerf_curve_from_beziers(n, segs, closed, NULL, &c, NULL) != KERF_OK) return NULL;
    return c;
}

#endif
