/* paths.c - pen-down paths for kerf-plot: kerf's JSON curves (flattened
 * through libkerf's C ABI within the chord tolerance), the G-code subset kerf
 * writes, and path ordering (join touching paths, nearest neighbour with
 * reversal). */
#define _POSIX_C_SOURCE 200809L
#include "plot.h"

#include <kerf/kerf.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void kp_paths_free(kp_paths *paths)
{
    size_t i;
    for (i = 0; i < paths->count; i++)
        free(paths->items[i].xy);
    free(paths->items);
    memset(paths, 0, sizeof *paths);
}

int kp_paths_add(kp_paths *paths, const double *xy, size_t count, kp_error *err)
{
    kp_path p;
    if (count < 2)
        return 0;
    if (paths->count == paths->cap) {
        size_t cap = paths->cap ? 2 * paths->cap : 16;
        kp_path *n = realloc(paths->items, cap * sizeof *n);
        if (!n) {
            kp_fail(err, "out of memory for %zu paths", cap);
            return -1;
        }
        paths->items = n;
        paths->cap = cap;
    }
    p.count = count;
    p.xy = malloc(2 * count * sizeof *p.xy);
    if (!p.xy) {
        kp_fail(err, "out of memory for a path of %zu points", count);
        return -1;
    }
    memcpy(p.xy, xy, 2 * count * sizeof *p.xy);
    paths->items[paths->count++] = p;
    return 0;
}

/* ------------------------------------------------------- a growing polyline */

typedef struct poly {
    double *xy;
    size_t count, cap;
} poly;

static int poly_add(poly *p, double x, double y, kp_error *err)
{
    if (!isfinite(x) || !isfinite(y) || fabs(x) > 1e9 || fabs(y) > 1e9) {
        kp_fail(err, "coordinate (%g, %g) is not a finite number below 1e9 mm", x, y);
        return -1;
    }
    if (p->count && p->xy[2 * p->count - 2] == x && p->xy[2 * p->count - 1] == y)
        return 0;
    if (p->count >= KP_MAX_POINTS) {
        kp_fail(err, "a path of more than %u points: the tolerance is too fine for it", KP_MAX_POINTS);
        return -1;
    }
    if (p->count == p->cap) {
        size_t cap = p->cap ? 2 * p->cap : 64;
        double *n = realloc(p->xy, 2 * cap * sizeof *n);
        if (!n) {
            kp_fail(err, "out of memory for %zu points", cap);
            return -1;
        }
        p->xy = n;
        p->cap = cap;
    }
    p->xy[2 * p->count] = x;
    p->xy[2 * p->count + 1] = y;
    p->count++;
    return 0;
}

static int poly_flush(poly *p, kp_paths *out, kp_error *err)
{
    int rc = kp_paths_add(out, p->xy, p->count, err);
    p->count = 0;
    return rc;
}

/* ------------------------------------------------ Bézier flattening (C ABI) */

static double seg_dist(const double *p, const double *a, const double *b)
{
    double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy, t = 0;
    if (l2 > 0) {
        t = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
    }
    return hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
}

/* Rational Bézier segments with positive weights lie in their control
 * polygon's hull: a segment whose control points all lie within tol of its
 * chord is within tol of that chord. */
static int flatten(const kerf_bezier *b, double tol, int depth, poly *out, kp_error *err)
{
    size_t i, n = b->degree, d = b->dim;
    double flat = 0, a[2], e[2], lp[(KERF_MAX_DEGREE + 1) * KERF_MAX_DIM],
           rp[(KERF_MAX_DEGREE + 1) * KERF_MAX_DIM], lw[KERF_MAX_DEGREE + 1],
           rw[KERF_MAX_DEGREE + 1];
    kerf_bezier l = *b, r = *b;
    kerf_report rep = KERF_REPORT_INIT;
    a[0] = b->points[0];
    a[1] = b->points[1];
    e[0] = b->points[n * d];
    e[1] = b->points[n * d + 1];
    for (i = 1; i < n; i++) {
        double q = seg_dist(b->points + i * d, a, e);
        if (q > flat)
            flat = q;
    }
    if (flat <= tol || depth > 40)
        return poly_add(out, e[0], e[1], err);
    if (kerf_bezier_split(b, 0.5, lp, b->weights ? lw : NULL, rp, b->weights ? rw : NULL,
                          &rep) != KERF_OK) {
        kp_fail(err, "splitting a segment: %s", rep.message);
        return -1;
    }
    l.points = lp;
    r.points = rp;
    l.weights = b->weights ? lw : NULL;
    r.weights = b->weights ? rw : NULL;
    if (flatten(&l, tol, depth + 1, out, err))
        return -1;
    return flatten(&r, tol, depth + 1, out, err);
}

static int flatten_curve(const kerf_curve *c, double tol, kp_paths *out, kp_error *err)
{
    size_t i, n = kerf_curve_segment_count(c);
    poly p = {0};
    int rc = 0;
    for (i = 0; i < n && !rc; i++) {
        kerf_bezier b;
        kerf_report rep = KERF_REPORT_INIT;
        if (kerf_curve_segment(c, i, &b, NULL, NULL, &rep) != KERF_OK) {
            kp_fail(err, "segment %zu: %s", i, rep.message);
            rc = -1;
            break;
        }
        if (i == 0)
            rc = poly_add(&p, b.points[0], b.points[1], err);
        if (!rc)
            rc = flatten(&b, tol, 0, &p, err);
    }
    if (!rc)
        rc = poly_flush(&p, out, err);
    free(p.xy);
    return rc;
}

/* ------------------------------------------------------------- a tiny JSON */

enum jtype { J_NULL, J_BOOL, J_NUM, J_STR, J_ARR, J_OBJ };

typedef struct jval jval;
struct jval {
    enum jtype type;
    double num;
    char *str;      /* J_STR value; key of an object member */
    size_t count;   /* array items / object members */
    jval *items;
    char *key;
};

typedef struct jparser {
    const char *s, *start;
    kp_error *err;
    const char *file;
    int depth;
} jparser;

static void jfree(jval *v)
{
    size_t i;
    for (i = 0; i < v->count; i++)
        jfree(&v->items[i]);
    free(v->items);
    free(v->str);
    free(v->key);
}

static void jws(jparser *p)
{
    while (*p->s == ' ' || *p->s == '\t' || *p->s == '\n' || *p->s == '\r')
        p->s++;
}

static int jerr(jparser *p, const char *what)
{
    int line = 1;
    const char *c;
    for (c = p->start; c < p->s; c++)
        line += *c == '\n';
    kp_fail(p->err, "%s:%d: not valid JSON: %s", p->file, line, what);
    return -1;
}

static int jparse(jparser *p, jval *v);

static int jstring(jparser *p, char **out)
{
    size_t cap = 16, n = 0;
    char *buf = malloc(cap);
    if (!buf)
        return jerr(p, "out of memory");
    p->s++;
    while (*p->s != '"') {
        char c = *p->s;
        if (!c || (unsigned char)c < 0x20) {
            free(buf);
            return jerr(p, "unterminated string");
        }
        if (c == '\\') {
            p->s++;
            switch (*p->s) {
            case 'n': c = '\n'; break;
            case 't': c = '\t'; break;
            case 'r': c = '\r'; break;
            case 'b': c = '\b'; break;
            case 'f': c = '\f'; break;
            case '"': case '\\': case '/': c = *p->s; break;
            case 'u': /* keys and values kerf reads are ASCII: keep a '?' */
                if (!isxdigit((unsigned char)p->s[1]) || !isxdigit((unsigned char)p->s[2]) ||
                    !isxdigit((unsigned char)p->s[3]) || !isxdigit((unsigned char)p->s[4])) {
                    free(buf);
                    return jerr(p, "bad \\u escape");
                }
                p->s += 4;
                c = '?';
                break;
            default:
                free(buf);
                return jerr(p, "bad escape");
            }
        }
        if (n + 2 > cap) {
            char *nb = realloc(buf, cap *= 2);
            if (!nb) {
                free(buf);
                return jerr(p, "out of memory");
            }
            buf = nb;
        }
        buf[n++] = c;
        p->s++;
    }
    p->s++;
    buf[n] = 0;
    *out = buf;
    return 0;
}

static int jpush(jparser *p, jval *v, size_t *cap, jval **slot)
{
    if (v->count == *cap) {
        size_t nc = *cap ? 2 * *cap : 4;
        jval *n = realloc(v->items, nc * sizeof *n);
        if (!n)
            return jerr(p, "out of memory");
        v->items = n;
        *cap = nc;
    }
    *slot = &v->items[v->count];
    memset(*slot, 0, sizeof **slot);
    return 0;
}

static int jparse(jparser *p, jval *v)
{
    memset(v, 0, sizeof *v);
    jws(p);
    if (++p->depth > 64)
        return jerr(p, "nested deeper than 64");
    if (*p->s == '{' || *p->s == '[') {
        int obj = *p->s == '{';
        size_t cap = 0;
        char close = obj ? '}' : ']';
        v->type = obj ? J_OBJ : J_ARR;
        p->s++;
        jws(p);
        if (*p->s == close) {
            p->s++;
            p->depth--;
            return 0;
        }
        for (;;) {
            jval *slot = NULL;
            char *key = NULL;
            jws(p);
            if (obj) {
                if (*p->s != '"')
                    return jerr(p, "expected a member name");
                if (jstring(p, &key))
                    return -1;
                jws(p);
                if (*p->s != ':') {
                    free(key);
                    return jerr(p, "expected ':'");
                }
                p->s++;
            }
            if (jpush(p, v, &cap, &slot)) {
                free(key);
                return -1;
            }
            v->count++;
            if (jparse(p, slot)) {
                free(key);
                return -1;
            }
            slot->key = key;
            jws(p);
            if (*p->s == ',') {
                p->s++;
                continue;
            }
            if (*p->s == close) {
                p->s++;
                break;
            }
            return jerr(p, obj ? "expected ',' or '}'" : "expected ',' or ']'");
        }
    } else if (*p->s == '"') {
        v->type = J_STR;
        if (jstring(p, &v->str))
            return -1;
    } else if (!strncmp(p->s, "true", 4) || !strncmp(p->s, "false", 5)) {
        v->type = J_BOOL;
        v->num = *p->s == 't';
        p->s += *p->s == 't' ? 4 : 5;
    } else if (!strncmp(p->s, "null", 4)) {
        p->s += 4;
    } else {
        char *end;
        errno = 0;
        v->num = strtod(p->s, &end);
        if (end == p->s || (*p->s != '-' && !isdigit((unsigned char)*p->s)))
            return jerr(p, "unexpected character");
        v->type = J_NUM;
        p->s = end;
    }
    p->depth--;
    return 0;
}

static const jval *jget(const jval *o, const char *key)
{
    size_t i;
    if (!o || o->type != J_OBJ)
        return NULL;
    for (i = 0; i < o->count; i++)
        if (!strcmp(o->items[i].key, key))
            return &o->items[i];
    return NULL;
}

/* points [[x, y(, z)], ...] into dim-2 rows */
static int jpoints(const jval *a, const char *where, const char *file, double **out, size_t *n,
                   kp_error *err)
{
    size_t i;
    double *pts;
    if (!a || a->type != J_ARR || a->count < 2) {
        kp_fail(err, "%s: %s.points: expected an array of at least 2 points", file, where);
        return -1;
    }
    pts = malloc(2 * a->count * sizeof *pts);
    if (!pts) {
        kp_fail(err, "out of memory");
        return -1;
    }
    for (i = 0; i < a->count; i++) {
        const jval *q = &a->items[i];
        if (q->type != J_ARR || q->count < 2 || q->count > 3 || q->items[0].type != J_NUM ||
            q->items[1].type != J_NUM || !isfinite(q->items[0].num) ||
            !isfinite(q->items[1].num)) {
            kp_fail(err, "%s: %s.points[%zu]: expected [x, y] with finite numbers", file, where, i);
            free(pts);
            return -1;
        }
        pts[2 * i] = q->items[0].num;
        pts[2 * i + 1] = q->items[1].num;
    }
    *out = pts;
    *n = a->count;
    return 0;
}

static int jweights(const jval *a, size_t n, const char *where, const char *file, double **out,
                    kp_error *err)
{
    size_t i;
    *out = NULL;
    if (!a)
        return 0;
    if (a->type != J_ARR || a->count != n) {
        kp_fail(err, "%s: %s.weights: expected %zu numbers", file, where, n);
        return -1;
    }
    *out = malloc(n * sizeof **out);
    if (!*out) {
        kp_fail(err, "out of memory");
        return -1;
    }
    for (i = 0; i < n; i++) {
        if (a->items[i].type != J_NUM || !(a->items[i].num > 0) || !isfinite(a->items[i].num)) {
            kp_fail(err, "%s: %s.weights[%zu]: must be a positive number", file, where, i);
            free(*out);
            *out = NULL;
            return -1;
        }
        (*out)[i] = a->items[i].num;
    }
    return 0;
}

static int read_curve(const jval *c, const char *where, const char *file, double tol,
                      kp_paths *out, kp_error *err)
{
    const jval *segs = jget(c, "segments"), *bs = jget(c, "bspline");
    kerf_curve *curve = NULL;
    kerf_report rep = KERF_REPORT_INIT;
    kerf_status st;
    char w[128];
    int rc = -1;
    if (segs && segs->type == J_ARR && segs->count > 0) {
        size_t i, n = segs->count;
        kerf_bezier *b = calloc(n, sizeof *b);
        double **pts = calloc(n, sizeof *pts), **wts = calloc(n, sizeof *wts);
        const jval *closed = jget(c, "closed");
        if (!b || !pts || !wts) {
            kp_fail(err, "out of memory");
            goto segs_done;
        }
        for (i = 0; i < n; i++) {
            size_t np;
            snprintf(w, sizeof w, "%s.segments[%zu]", where, i);
            if (jpoints(jget(&segs->items[i], "points"), w, file, &pts[i], &np, err) ||
                jweights(jget(&segs->items[i], "weights"), np, w, file, &wts[i], err))
                goto segs_done;
            if (np - 1 > KERF_MAX_DEGREE) {
                kp_fail(err, "%s: %s: degree %zu above %d", file, w, np - 1, KERF_MAX_DEGREE);
                goto segs_done;
            }
            b[i].degree = np - 1;
            b[i].dim = 2;
            b[i].points = pts[i];
            b[i].weights = wts[i];
        }
        st = kerf_curve_from_beziers(n, b, closed && closed->type == J_BOOL && closed->num != 0,
                                     NULL, &curve, &rep);
        if (st < 0)
            kp_fail(err, "%s: %s.segments[%lld]: %s", file, where, (long long)rep.index,
                    rep.message);
        else
            rc = flatten_curve(curve, tol, out, err);
    segs_done:
        for (i = 0; pts && wts && i < n; i++) {
            free(pts[i]);
            free(wts[i]);
        }
        free(pts);
        free(wts);
        free(b);
    } else if (bs && bs->type == J_OBJ) {
        const jval *deg = jget(bs, "degree"), *kn = jget(bs, "knots"), *per = jget(bs, "periodic");
        double *pts = NULL, *wts = NULL, *knots = NULL;
        size_t np = 0, i;
        kerf_bspline sp;
        snprintf(w, sizeof w, "%s.bspline", where);
        if (jpoints(jget(bs, "points"), w, file, &pts, &np, err) ||
            jweights(jget(bs, "weights"), np, w, file, &wts, err))
            goto bs_done;
        if (!deg || deg->type != J_NUM || deg->num < 1 || deg->num > KERF_MAX_DEGREE ||
            deg->num != floor(deg->num)) {
            kp_fail(err, "%s: %s.degree: expected an integer 1..%d", file, w, KERF_MAX_DEGREE);
            goto bs_done;
        }
        if (!kn || kn->type != J_ARR || !kn->count) {
            kp_fail(err, "%s: %s.knots: expected an array of numbers", file, w);
            goto bs_done;
        }
        knots = malloc(kn->count * sizeof *knots);
        if (!knots) {
            kp_fail(err, "out of memory");
            goto bs_done;
        }
        for (i = 0; i < kn->count; i++) {
            if (kn->items[i].type != J_NUM) {
                kp_fail(err, "%s: %s.knots[%zu]: not a number", file, w, i);
                goto bs_done;
            }
            knots[i] = kn->items[i].num;
        }
        sp.degree = (size_t)deg->num;
        sp.dim = 2;
        sp.count = np;
        sp.points = pts;
        sp.weights = wts;
        sp.knot_count = kn->count;
        sp.knots = knots;
        sp.periodic = per && per->type == J_BOOL && per->num != 0;
        st = kerf_curve_from_bspline(&sp, NULL, &curve, &rep);
        if (st < 0)
            kp_fail(err, "%s: %s: %s", file, w, rep.message);
        else
            rc = flatten_curve(curve, tol, out, err);
    bs_done:
        free(pts);
        free(wts);
        free(knots);
    } else {
        kp_fail(err, "%s: %s: expected \"segments\" (a non-empty array) or \"bspline\"", file,
                where);
    }
    kerf_curve_free(curve);
    return rc;
}

static char *slurp(const char *path, kp_error *err)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    if (!f) {
        kp_fail(err, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    if (fseek(f, 0, SEEK_END) || (n = ftell(f)) < 0 || fseek(f, 0, SEEK_SET)) {
        kp_fail(err, "%s: cannot read", path);
        fclose(f);
        return NULL;
    }
    buf = malloc((size_t)n + 1);
    if (!buf || fread(buf, 1, (size_t)n, f) != (size_t)n) {
        kp_fail(err, "%s: cannot read %ld bytes", path, n);
        free(buf);
        fclose(f);
        return NULL;
    }
    buf[n] = 0;
    fclose(f);
    if (strlen(buf) != (size_t)n) {
        kp_fail(err, "%s: contains a NUL byte (not a text file)", path);
        free(buf);
        return NULL;
    }
    return buf;
}

int kp_read_json(const char *path, double tol, kp_paths *out, kp_error *err)
{
    char *text = slurp(path, err);
    jparser p;
    jval root;
    const jval *loops;
    int rc = 0;
    size_t before = out->count;
    if (!text)
        return -1;
    p.s = p.start = text;
    p.err = err;
    p.file = path;
    p.depth = 0;
    if (jparse(&p, &root)) {
        jfree(&root);
        free(text);
        return -1;
    }
    jws(&p);
    if (*p.s) {
        rc = jerr(&p, "text after the value");
    } else if (root.type != J_OBJ) {
        kp_fail(err, "%s: expected an object with \"segments\", \"bspline\" or \"loops\"", path);
        rc = -1;
    } else if ((loops = jget(&root, "loops")) != NULL) {
        size_t i;
        if (loops->type != J_ARR) {
            kp_fail(err, "%s: loops: expected an array", path);
            rc = -1;
        }
        for (i = 0; !rc && i < loops->count; i++) {
            char w[32];
            snprintf(w, sizeof w, "loops[%zu]", i);
            rc = read_curve(&loops->items[i], w, path, tol, out, err);
        }
    } else {
        rc = read_curve(&root, "curve", path, tol, out, err);
    }
    jfree(&root);
    free(text);
    if (!rc && out->count == before) {
        kp_fail(err, "%s: no paths to draw", path);
        rc = -1;
    }
    return rc;
}

/* ---------------------------------------------------------------- G-code */

static int arc_points(poly *p, double x0, double y0, double x1, double y1, double cx, double cy,
                      int ccw, double tol, kp_error *err)
{
    double r = hypot(x0 - cx, y0 - cy), r1 = hypot(x1 - cx, y1 - cy);
    double a0 = atan2(y0 - cy, x0 - cx), a1 = atan2(y1 - cy, x1 - cx), sweep, step;
    long i, n;
    if (fabs(r - r1) > 1e-3 + 1e-6 * r) {
        kp_fail(err, "arc end is %g mm from the circle of radius %g", fabs(r - r1), r);
        return -1;
    }
    sweep = a1 - a0;
    if (ccw && sweep <= 1e-12)
        sweep += 2 * M_PI;
    if (!ccw && sweep >= -1e-12)
        sweep -= 2 * M_PI;
    /* chord error r (1 - cos(step / 2)) <= tol */
    step = tol < r ? 2 * acos(1 - tol / r) : M_PI / 2;
    {
        /* (counted in double first: a radius so large that the step
         * rounds to 0 made the count inf, and its conversion UB -- the
         * fuzzer's report) */
        double nd = ceil(fabs(sweep) / step);
        n = !(nd <= 1e6) ? 1000001L : nd < 1 ? 1 : (long)nd;
    }
    if (n > 1000000) {
        kp_fail(err, "an arc of radius %g needs more than 10^6 chords", r);
        return -1;
    }
    for (i = 1; i < n; i++) {
        double a = a0 + sweep * (double)i / (double)n;
        if (poly_add(p, cx + r * cos(a), cy + r * sin(a), err))
            return -1;
    }
    return poly_add(p, x1, y1, err);
}

/* One line of f, of any length, into *buf (grown as needed, NUL-terminated,
 * its newline kept): 1, 0 at the end of the file, -1 out of memory.  (A
 * fixed buffer of 1024 bytes split a long ';' comment, and its rest was
 * read as words: a move.) */
static int read_line(FILE *f, char **buf, size_t *cap)
{
    size_t n = 0;
    if (!*buf) {
        *cap = 256;
        *buf = (char *)malloc(*cap);
        if (!*buf)
            return -1;
    }
    for (;;) {
        if (!fgets(*buf + n, (int)(*cap - n), f))
            return n > 0;
        n += strlen(*buf + n);
        if (n > 0 && (*buf)[n - 1] == '\n')
            return 1;
        if (n + 1 >= *cap) {
            char *q = *cap > ((size_t)-1) / 2 ? NULL : (char *)realloc(*buf, *cap * 2);
            if (!q)
                return -1;
            *buf = q;
            *cap *= 2;
        }
    }
}

int kp_read_gcode(const char *path, double tol, kp_paths *out, kp_error *err)
{
    FILE *f = fopen(path, "r");
    char *line = NULL;
    size_t cap = 0;
    int lineno = 0, motion = 0, relative = 0, pen = 0, rc = 0, got = 0;
    double x = 0, y = 0, scale = 1.0;
    size_t before = out->count;
    poly p = {0};
    if (!f) {
        kp_fail(err, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    while (!rc && (got = read_line(f, &line, &cap)) > 0) {
        char *s = line;
        double val[26];
        int have[26] = {0}, g[8], ng = 0, m = -1, i;
        lineno++;
        while (*s && !rc) {
            char c = (char)toupper((unsigned char)*s), *end;
            if (isspace((unsigned char)*s)) {
                s++;
                continue;
            }
            if (c == ';')
                break;
            if (c == '(') {
                char *close = strchr(s, ')');
                if (!close) {
                    kp_fail(err, "%s:%d: unclosed comment", path, lineno);
                    rc = -1;
                    break;
                }
                s = close + 1;
                continue;
            }
            if (c == '%' ) {
                s++;
                continue;
            }
            if (c < 'A' || c > 'Z') {
                kp_fail(err, "%s:%d: unexpected '%c'", path, lineno, *s);
                rc = -1;
                break;
            }
            s++;
            errno = 0;
            val[c - 'A'] = strtod(s, &end);
            if (end == s || !isfinite(val[c - 'A'])) {
                kp_fail(err, "%s:%d: word %c without a number", path, lineno, c);
                rc = -1;
                break;
            }
            s = end;
            if (c == 'G') {
                if (ng < 8)
                    g[ng++] = (int)lround(val[c - 'A'] * 10);
            } else if (c == 'M') {
                m = (int)lround(val[c - 'A']);
            } else {
                have[c - 'A'] = 1;
            }
        }
        if (rc)
            break;
        for (i = 0; i < ng; i++) {
            switch (g[i]) {
            case 0: case 10: case 20: case 30: motion = g[i] / 10; break;
            case 200: scale = 25.4; break;
            case 210: scale = 1.0; break;
            case 900: relative = 0; break;
            case 910: relative = 1; break;
            case 170: case 40: case 940: case 540: case 800: case 610: case 640: break;
            case 180: case 190:
                kp_fail(err, "%s:%d: only the XY plane (G17) is supported", path, lineno);
                rc = -1;
                break;
            default:
                kp_fail(err, "%s:%d: G%g is not in the subset kerf writes", path, lineno,
                        g[i] / 10.0);
                rc = -1;
            }
        }
        if (rc)
            break;
        if (m == 3 || m == 4)
            pen = 1;
        else if (m == 5 || m == 2 || m == 30) {
            pen = 0;
            rc = poly_flush(&p, out, err);
        } else if (m >= 0 && m != 0 && m != 1 && m != 6 && m != 7 && m != 8 && m != 9) {
            kp_fail(err, "%s:%d: M%d is not in the subset kerf writes", path, lineno, m);
            rc = -1;
        }
        if (!rc && have['Z' - 'A']) {
            int down = val['Z' - 'A'] < 0;
            if (!down && pen)
                rc = poly_flush(&p, out, err);
            pen = down;
        }
        if (!rc && (have['X' - 'A'] || have['Y' - 'A'])) {
            double nx = x, ny = y;
            if (have['X' - 'A'])
                nx = relative ? x + val['X' - 'A'] * scale : val['X' - 'A'] * scale;
            if (have['Y' - 'A'])
                ny = relative ? y + val['Y' - 'A'] * scale : val['Y' - 'A'] * scale;
            if (motion == 0 || !pen) {
                rc = poly_flush(&p, out, err);
            } else {
                if (!p.count)
                    rc = poly_add(&p, x, y, err);
                if (!rc && motion == 1)
                    rc = poly_add(&p, nx, ny, err);
                else if (!rc) {
                    double cx, cy;
                    if (have['R' - 'A']) {
                        double r = val['R' - 'A'] * scale, dx = nx - x, dy = ny - y;
                        double d = hypot(dx, dy), h2 = r * r - d * d / 4, h, sgn;
                        if (d == 0 || h2 < -1e-9 * r * r) {
                            kp_fail(err, "%s:%d: arc radius %g cannot join the points", path,
                                    lineno, r);
                            rc = -1;
                            break;
                        }
                        h = h2 > 0 ? sqrt(h2) : 0;
                        sgn = ((motion == 3) == (r > 0)) ? 1 : -1;
                        cx = (x + nx) / 2 - sgn * h * dy / d;
                        cy = (y + ny) / 2 + sgn * h * dx / d;
                    } else if (have['I' - 'A'] || have['J' - 'A']) {
                        cx = x + (have['I' - 'A'] ? val['I' - 'A'] * scale : 0);
                        cy = y + (have['J' - 'A'] ? val['J' - 'A'] * scale : 0);
                    } else {
                        kp_fail(err, "%s:%d: G%d needs I/J or R", path, lineno, motion);
                        rc = -1;
                        break;
                    }
                    rc = arc_points(&p, x, y, nx, ny, cx, cy, motion == 3, tol, err);
                    if (rc) {
                        char inner[sizeof err->msg];
                        snprintf(inner, sizeof inner, "%s", err->msg);
                        kp_fail(err, "%s:%d: %s", path, lineno, inner);
                    }
                }
            }
            x = nx;
            y = ny;
        }
    }
    fclose(f);
    free(line);
    if (!rc && got < 0) {
        kp_fail(err, "%s:%d: out of memory reading a line", path, lineno + 1);
        rc = -1;
    }
    if (!rc)
        rc = poly_flush(&p, out, err);
    free(p.xy);
    if (!rc && out->count == before) {
        kp_fail(err, "%s: no pen-down moves (M3 or Z below 0)", path);
        rc = -1;
    }
    return rc;
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix), i;
    if (n < m)
        return 0;
    for (i = 0; i < m; i++)
        if (tolower((unsigned char)s[n - m + i]) != suffix[i])
            return 0;
    return 1;
}

int kp_read_file(const char *path, double tol, kp_paths *out, kp_error *err)
{
    if (ends_with(path, ".json"))
        return kp_read_json(path, tol, out, err);
    if (ends_with(path, ".gcode") || ends_with(path, ".nc") || ends_with(path, ".ngc") ||
        ends_with(path, ".gc"))
        return kp_read_gcode(path, tol, out, err);
    kp_fail(err, "%s: unknown file type (kerf JSON .json or G-code .gcode/.nc/.ngc); "
            "`kerf plot` converts SVG and DXF", path);
    return -1;
}

/* -------------------------------------------------------------- ordering */

static double dist2(const double *a, const double *b)
{
    return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]);
}

static void reverse(kp_path *p)
{
    size_t i, n = p->count;
    for (i = 0; i < n / 2; i++) {
        double tx = p->xy[2 * i], ty = p->xy[2 * i + 1];
        p->xy[2 * i] = p->xy[2 * (n - 1 - i)];
        p->xy[2 * i + 1] = p->xy[2 * (n - 1 - i) + 1];
        p->xy[2 * (n - 1 - i)] = tx;
        p->xy[2 * (n - 1 - i) + 1] = ty;
    }
}

static double travel(const kp_paths *ps, const double start[2])
{
    double t = 0;
    const double *at = start;
    size_t i;
    for (i = 0; i < ps->count; i++) {
        t += sqrt(dist2(at, ps->items[i].xy));
        at = ps->items[i].xy + 2 * (ps->items[i].count - 1);
    }
    return t + sqrt(dist2(at, start));
}

/* a closed loop (last point = first) made to start at vertex k */
static int rotate(kp_path *p, size_t k)
{
    size_t n = p->count - 1, i; /* distinct vertices */
    double *xy = malloc(2 * p->count * sizeof *xy);
    if (!xy)
        return -1;
    for (i = 0; i <= n; i++) {
        xy[2 * i] = p->xy[2 * ((k + i) % n)];
        xy[2 * i + 1] = p->xy[2 * ((k + i) % n) + 1];
    }
    free(p->xy);
    p->xy = xy;
    return 0;
}

static int is_closed(const kp_path *p, double tol)
{
    return dist2(p->xy, p->xy + 2 * (p->count - 1)) <= tol * tol;
}

int kp_order(kp_paths *ps, const double start[2], double tol, kp_order_stats *stats,
             kp_error *err)
{
    size_t i, j, n, *order;
    long *entry;
    char *used;
    memset(stats, 0, sizeof *stats);
    stats->travel_before = travel(ps, start);
    /* join: an open path whose end touches another open path's end */
    for (i = 0; i < ps->count; i++) {
        int again = 1;
        while (again && !is_closed(&ps->items[i], tol)) {
            again = 0;
            for (j = 0; j < ps->count; j++) {
                kp_path *a = &ps->items[i], *b = &ps->items[j];
                double *merged;
                if (j == i || is_closed(b, tol))
                    continue;
                if (dist2(a->xy + 2 * (a->count - 1), b->xy + 2 * (b->count - 1)) <= tol * tol) {
                    reverse(b);
                    stats->reversed++;
                } else if (dist2(a->xy, b->xy) <= tol * tol) {
                    reverse(a);
                    stats->reversed++;
                } else if (dist2(b->xy + 2 * (b->count - 1), a->xy) <= tol * tol) {
                    kp_path t = *a;
                    *a = *b;
                    *b = t;
                }
                if (dist2(a->xy + 2 * (a->count - 1), b->xy) > tol * tol)
                    continue;
                merged = realloc(a->xy, 2 * (a->count + b->count - 1) * sizeof *merged);
                if (!merged) {
                    kp_fail(err, "out of memory joining paths");
                    return -1;
                }
                memcpy(merged + 2 * a->count, b->xy + 2, 2 * (b->count - 1) * sizeof *merged);
                a->xy = merged;
                a->count += b->count - 1;
                free(b->xy);
                ps->items[j] = ps->items[--ps->count];
                if (i == ps->count)
                    i = j; /* a moved into the hole */
                stats->joined++;
                again = 1;
                break;
            }
        }
    }
    /* nearest neighbour: an open path entered at its nearer end (reversed
     * if that is its last point), a closed one at its nearest vertex (the
     * loop rotated to start there).  Greedy can lose to the drawing's own
     * order, so the choices are applied only when they travel less. */
    n = ps->count;
    order = malloc((n ? n : 1) * sizeof *order);
    entry = malloc((n ? n : 1) * sizeof *entry);
    used = calloc(n ? n : 1, 1);
    if (!order || !entry || !used) {
        free(order);
        free(entry);
        free(used);
        kp_fail(err, "out of memory ordering %zu paths", n);
        return -1;
    }
    {
        double before = travel(ps, start), after = 0, here[2];
        here[0] = start[0];
        here[1] = start[1];
        for (i = 0; i < n; i++) {
            size_t best = 0, k;
            long best_entry = 0; /* vertex index, or -1: the open path reversed */
            double bd = INFINITY;
            for (j = 0; j < n; j++) {
                const kp_path *p = &ps->items[j];
                if (used[j])
                    continue;
                if (is_closed(p, tol)) {
                    for (k = 0; k + 1 < p->count; k++) {
                        double d = dist2(here, p->xy + 2 * k);
                        if (d < bd) {
                            bd = d;
                            best = j;
                            best_entry = (long)k;
                        }
                    }
                } else {
                    double d0 = dist2(here, p->xy), d1 = dist2(here, p->xy + 2 * (p->count - 1));
                    if (d0 < bd) {
                        bd = d0;
                        best = j;
                        best_entry = 0;
                    }
                    if (d1 < bd) {
                        bd = d1;
                        best = j;
                        best_entry = -1;
                    }
                }
            }
            used[best] = 1;
            order[i] = best;
            entry[i] = best_entry;
            after += sqrt(bd);
            {
                const kp_path *p = &ps->items[best];
                const double *end = best_entry < 0 ? p->xy
                                    : is_closed(p, tol) ? p->xy + 2 * best_entry
                                                        : p->xy + 2 * (p->count - 1);
                here[0] = end[0];
                here[1] = end[1];
            }
        }
        after += sqrt(dist2(here, start));
        if (after < before) {
            kp_path *out = malloc((n ? n : 1) * sizeof *out);
            if (!out) {
                free(order);
                free(entry);
                free(used);
                kp_fail(err, "out of memory ordering %zu paths", n);
                return -1;
            }
            for (i = 0; i < n; i++) {
                kp_path *p = &ps->items[order[i]];
                if (entry[i] < 0) {
                    reverse(p);
                    stats->reversed++;
                } else if (entry[i] > 0 && rotate(p, (size_t)entry[i])) {
                    free(out);
                    free(order);
                    free(entry);
                    free(used);
                    kp_fail(err, "out of memory rotating a loop");
                    return -1;
                } else if (entry[i] > 0) {
                    stats->rotated++;
                }
                out[i] = *p;
            }
            memcpy(ps->items, out, n * sizeof *out);
            free(out);
        }
    }
    free(order);
    free(entry);
    free(used);
    stats->travel_after = travel(ps, start);
    return 0;
}
