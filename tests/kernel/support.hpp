// support.hpp - shared helpers for the kernel tests: a seeded generator whose
// seed is printed (and can be set with KERF_TEST_SEED), random curves, and
// small geometric utilities.  Oracles live in the tests, not here.
#pragma once

#include <kerf/kerf.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace kt {

// The property-test seed: KERF_TEST_SEED if set, else a fixed default.
// Printed once so any failure can be replayed.
inline uint64_t seed()
{
    static uint64_t s = [] {
        const char *e = std::getenv("KERF_TEST_SEED");
        uint64_t v = e ? std::strtoull(e, nullptr, 10) : 20261214ULL;
        std::printf("kerf property tests: seed %llu (set KERF_TEST_SEED to replay)\n",
                    (unsigned long long)v);
        return v;
    }();
    return s;
}

struct Rng {
    uint64_t state;
    explicit Rng(uint64_t salt) : state(seed() ^ (salt * 0x9E3779B97F4A7C15ULL)) {}
    // the generator of a given seed whatever KERF_TEST_SEED says (for
    // regression data drawn from one seed's sequence)
    Rng(uint64_t salt, uint64_t fixed_seed) : state(fixed_seed ^ (salt * 0x9E3779B97F4A7C15ULL)) {}
    uint64_t next()
    {
        uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31);
    }
    double uniform(double a = 0.0, double b = 1.0)
    {
        return a + (b - a) * (double)(next() >> 11) * (1.0 / 9007199254740992.0);
    }
    size_t below(size_t n) { return (size_t)(next() % n); }
};

struct Seg {
    size_t degree = 0, dim = 2;
    std::vector<double> pts, w;
    kerf_bezier view() const
    {
        kerf_bezier b;
        b.degree = degree;
        b.dim = dim;
        b.points = pts.data();
        b.weights = w.empty() ? nullptr : w.data();
        return b;
    }
};

// The exact arc of radius R about (cx, cy) from angle a0 to a1 (|a1 - a0| < pi)
// as a rational quadratic: middle weight cos of the half angle.
// The arc of the ellipse (cx + A cos t, cy + B sin t) from t = a0 to a1
// (|a1 - a0| < pi) as a rational quadratic: the circle's, scaled.
inline Seg ellipse_arc(double cx, double cy, double A, double B, double a0, double a1)
{
    Seg s;
    s.degree = 2;
    double h = 0.5 * (a1 - a0), m = 0.5 * (a0 + a1), c = std::cos(h);
    s.pts = { cx + A * std::cos(a0), cy + B * std::sin(a0), cx + A * std::cos(m) / c, cy + B * std::sin(m) / c,
              cx + A * std::cos(a1), cy + B * std::sin(a1) };
    s.w = { 1, c, 1 };
    return s;
}

inline Seg arc(double cx, double cy, double R, double a0, double a1)
{
    return ellipse_arc(cx, cy, R, R, a0, a1);
}

inline Seg random_seg(Rng &r, size_t degree, size_t dim, bool rational)
{
    Seg s;
    s.degree = degree;
    s.dim = dim;
    for (size_t i = 0; i < (degree + 1) * dim; ++i) s.pts.push_back(r.uniform(-1.0, 1.0));
    if (rational)
        for (size_t i = 0; i <= degree; ++i) s.w.push_back(r.uniform(0.3, 3.0));
    return s;
}

struct Spline {
    size_t degree = 3, dim = 2;
    bool periodic = false;
    std::vector<double> pts, w, knots;
    kerf_bspline view() const
    {
        kerf_bspline s;
        s.degree = degree;
        s.dim = dim;
        s.count = pts.size() / dim;
        s.points = pts.data();
        s.weights = w.empty() ? nullptr : w.data();
        s.knot_count = knots.size();
        s.knots = knots.data();
        s.periodic = periodic ? 1 : 0;
        return s;
    }
};

// Random spline: clamped, unclamped or periodic, with some repeated knots.
inline Spline random_spline(Rng &r, size_t degree, size_t count, size_t dim, bool rational,
                            int kind /* 0 clamped, 1 unclamped, 2 periodic */)
{
    Spline s;
    s.degree = degree;
    s.dim = dim;
    s.periodic = kind == 2;
    for (size_t i = 0; i < count * dim; ++i) s.pts.push_back(r.uniform(-1.0, 1.0));
    if (rational)
        for (size_t i = 0; i < count; ++i) s.w.push_back(r.uniform(0.3, 3.0));
    size_t nk = s.periodic ? count + 1 : count + degree + 1;
    // Interior knots (strictly inside the domain) may be doubled when p >= 2.
    size_t lo = s.periodic ? 2 : degree + 2, hi = count - 1;
    double u = r.uniform(-1.0, 1.0);
    for (size_t i = 0; i < nk; ++i) {
        bool clamped_end = kind == 0 && (i <= degree || i > count);
        bool repeat = degree >= 2 && i >= lo && i <= hi && s.knots[i - 1] != s.knots[i - 2] &&
                      r.uniform() < 0.2;
        if (i > 0 && !clamped_end && !repeat) u += r.uniform(0.2, 1.0);
        s.knots.push_back(u);
    }
    return s;
}

// An allocator that counts, and fails every allocation from the
// fail_after-th on (-1: never): for the out-of-memory tests.
struct Counting {
    long allocs = 0, frees = 0, fail_after = -1;
    kerf_allocator allocator() { return kerf_allocator{ alloc, release, this }; }
    static void *alloc(void *ctx, size_t n)
    {
        Counting *c = static_cast<Counting *>(ctx);
        if (c->fail_after >= 0 && c->allocs >= c->fail_after) return nullptr;
        ++c->allocs;
        return std::malloc(n);
    }
    static void release(void *ctx, void *p)
    {
        Counting *c = static_cast<Counting *>(ctx);
        if (p) ++c->frees;
        std::free(p);
    }
};

inline double dist(const double *a, const double *b, size_t dim)
{
    double s = 0.0;
    for (size_t k = 0; k < dim; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
    return std::sqrt(s);
}

// Point at t; NaN coordinates if the call fails, so no comparison passes.
inline std::vector<double> eval(const kerf_bezier &b, double t)
{
    std::vector<double> p(b.dim);
    if (kerf_bezier_eval(&b, t, p.data(), nullptr) != KERF_OK)
        for (double &x : p) x = std::nan("");
    return p;
}

inline std::vector<double> eval(const kerf_bspline &s, double t)
{
    std::vector<double> p(s.dim);
    if (kerf_bspline_eval(&s, t, p.data(), nullptr) != KERF_OK)
        for (double &x : p) x = std::nan("");
    return p;
}

// Distance from q to the nearest point of any segment of chain c (each
// segment's global nearest point: the dense-sampling oracles' measure).
inline double curve_distance(const kerf_curve *c, const double *q)
{
    double best = HUGE_VAL;
    for (size_t k = 0; k < kerf_curve_segment_count(c); ++k) {
        kerf_bezier s;
        double dd;
        kerf_curve_segment(c, k, &s, nullptr, nullptr, nullptr);
        if (kerf_bezier_nearest(&s, q, nullptr, nullptr, &dd, nullptr) == KERF_OK && dd < best) best = dd;
    }
    return best;
}

} // namespace kt
