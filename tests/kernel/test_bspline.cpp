// B-spline / NURBS: de Boor against the Cox–de Boor basis, knot insertion,
// conversion to and from piecewise Bézier, periodic layout, derivatives.
#include <catch2/catch.hpp>

#include "support.hpp"

using kt::Rng;
using kt::Spline;

// Cox–de Boor recursion on the extended knot function: an independent oracle.
static double basis(const std::vector<double> &U, size_t i, size_t p, double t)
{
    if (p == 0) return (U[i] <= t && t < U[i + 1]) ? 1.0 : 0.0;
    double a = 0.0, b = 0.0;
    if (U[i + p] > U[i]) a = (t - U[i]) / (U[i + p] - U[i]) * basis(U, i, p - 1, t);
    if (U[i + p + 1] > U[i + 1])
        b = (U[i + p + 1] - t) / (U[i + p + 1] - U[i + 1]) * basis(U, i + 1, p - 1, t);
    return a + b;
}

// Reference evaluation: periodic splines unrolled into the open form
// (points P0..Pn-1, P0..Pp-1; knots u_-p..u_n+p).
static std::vector<double> reference(const Spline &s, double t)
{
    size_t p = s.degree, dim = s.dim, n = s.pts.size() / dim;
    std::vector<double> U, P, W;
    if (!s.periodic) {
        U = s.knots;
        P = s.pts;
        W = s.w.empty() ? std::vector<double>(n, 1.0) : s.w;
    } else {
        double T = s.knots[n] - s.knots[0];
        for (long i = -(long)p; i <= (long)(n + p); ++i) {
            long q = i < 0 ? -1 : (i >= (long)n ? 1 : 0);
            U.push_back(s.knots[(size_t)(i - q * (long)n)] + q * T);
        }
        for (size_t i = 0; i < n + p; ++i) {
            for (size_t k = 0; k < dim; ++k) P.push_back(s.pts[(i % n) * dim + k]);
            W.push_back(s.w.empty() ? 1.0 : s.w[i % n]);
        }
    }
    size_t m = P.size() / dim;
    double hi = U[m];
    double tt = t;
    if (tt >= hi) tt = std::nextafter(hi, -1e300); // right end belongs to the last span
    std::vector<double> num(dim, 0.0);
    double den = 0.0;
    for (size_t i = 0; i < m; ++i) {
        double b = basis(U, i, p, tt) * W[i];
        den += b;
        for (size_t k = 0; k < dim; ++k) num[k] += b * P[i * dim + k];
    }
    for (size_t k = 0; k < dim; ++k) num[k] /= den;
    return num;
}

static Spline make(Rng &r)
{
    size_t p = 1 + r.below(5), n = p + 1 + r.below(8);
    return kt::random_spline(r, p, n, 2 + r.below(2), r.uniform() < 0.5, (int)r.below(3));
}

TEST_CASE("de Boor agrees with the Cox-de Boor basis", "[bspline][property]")
{
    Rng r(11);
    for (int trial = 0; trial < 300; ++trial) {
        Spline s = make(r);
        kerf_bspline v = s.view();
        double lo, hi;
        REQUIRE(kerf_bspline_domain(&v, &lo, &hi, nullptr) == KERF_OK);
        for (int j = 0; j <= 20; ++j) {
            double t = j == 20 ? hi : lo + (hi - lo) * r.uniform();
            std::vector<double> a = kt::eval(v, t), b = reference(s, t);
            CHECK(kt::dist(a.data(), b.data(), s.dim) < 1e-12);
        }
    }
}

TEST_CASE("knot insertion leaves the curve unchanged", "[bspline][property]")
{
    Rng r(12);
    for (int trial = 0; trial < 300; ++trial) {
        Spline s = make(r);
        kerf_bspline v = s.view();
        double lo, hi;
        REQUIRE(kerf_bspline_domain(&v, &lo, &hi, nullptr) == KERF_OK);
        double u = r.uniform() < 0.3 ? s.knots[s.degree + r.below(2)] : lo + (hi - lo) * r.uniform();
        if (s.periodic && r.uniform() < 0.3) u = s.knots[r.below(s.knots.size() - 1)];
        size_t times = 1 + r.below(s.degree);
        std::vector<double> P((v.count + times) * s.dim), W(v.count + times),
            K(v.knot_count + times);
        kerf_status st = kerf_bspline_insert_knot(&v, u, times, P.data(), W.data(), K.data(), nullptr);
        if (st == KERF_ERR_KNOTS) continue; // multiplicity would exceed the degree
        REQUIRE(st == KERF_OK);
        Spline t2 = s;
        t2.pts = P;
        t2.w = s.w.empty() ? std::vector<double>() : W;
        t2.knots = K;
        kerf_bspline v2 = t2.view();
        double lo2, hi2;
        REQUIRE(kerf_bspline_domain(&v2, &lo2, &hi2, nullptr) == KERF_OK);
        CHECK(lo2 == lo);
        CHECK(hi2 == hi);
        for (int j = 0; j <= 30; ++j) {
            double t = j == 30 ? hi : lo + (hi - lo) * j / 30.0;
            CHECK(kt::dist(kt::eval(v, t).data(), kt::eval(v2, t).data(), s.dim) < 1e-12);
        }
    }
}

TEST_CASE("B-spline to piecewise Bezier and back", "[bspline][curve][property]")
{
    Rng r(13);
    for (int trial = 0; trial < 200; ++trial) {
        Spline s = make(r);
        kerf_bspline v = s.view();
        kerf_curve *c = nullptr;
        REQUIRE(kerf_curve_from_bspline(&v, nullptr, &c, nullptr) == KERF_OK);
        REQUIRE(c != nullptr);
        CHECK(kerf_curve_is_closed(c) == (s.periodic ? 1 : 0));
        size_t ns = kerf_curve_segment_count(c);
        // every segment matches the spline on its knot span
        for (size_t i = 0; i < ns; ++i) {
            kerf_bezier seg;
            double a, b;
            REQUIRE(kerf_curve_segment(c, i, &seg, &a, &b, nullptr) == KERF_OK);
            for (int j = 0; j <= 10; ++j) {
                double u = j / 10.0;
                CHECK(kt::dist(kt::eval(seg, u).data(), kt::eval(v, a + u * (b - a)).data(), s.dim) <
                      1e-12);
            }
        }
        // back to one clamped spline: the same curve
        size_t p, n, nk;
        REQUIRE(kerf_curve_bspline_size(c, &p, &n, &nk, nullptr) == KERF_OK);
        Spline back;
        back.degree = p;
        back.dim = s.dim;
        back.pts.resize(n * s.dim);
        back.w.resize(s.w.empty() ? 0 : n);
        back.knots.resize(nk);
        REQUIRE(kerf_curve_to_bspline(c, 1e-12, back.pts.data(), back.w.empty() ? nullptr : back.w.data(),
                                      back.knots.data(), nullptr) == KERF_OK);
        kerf_bspline bv = back.view();
        double lo, hi, lo2, hi2;
        REQUIRE(kerf_bspline_domain(&v, &lo, &hi, nullptr) == KERF_OK);
        REQUIRE(kerf_bspline_domain(&bv, &lo2, &hi2, nullptr) == KERF_OK);
        CHECK(lo2 == lo);
        CHECK(hi2 == hi);
        for (int j = 0; j <= 40; ++j) {
            double t = j == 40 ? hi : lo + (hi - lo) * j / 40.0;
            CHECK(kt::dist(kt::eval(v, t).data(), kt::eval(bv, t).data(), s.dim) < 1e-12);
        }
        kerf_curve_free(c);
    }
}

TEST_CASE("B-spline derivatives agree with finite differences", "[bspline][property]")
{
    Rng r(14);
    for (int trial = 0; trial < 200; ++trial) {
        Spline s = make(r);
        kerf_bspline v = s.view();
        double lo, hi;
        REQUIRE(kerf_bspline_domain(&v, &lo, &hi, nullptr) == KERF_OK);
        double t = lo + (hi - lo) * r.uniform(0.05, 0.95), h = 1e-6 * (hi - lo);
        // stay inside one span so the difference sees one polynomial piece
        bool near_knot = false;
        for (double k : s.knots) near_knot |= std::fabs(k - t) < 2 * h;
        if (near_knot) continue;
        std::vector<double> d(2 * s.dim), pp = kt::eval(v, t + h), pm = kt::eval(v, t - h);
        REQUIRE(kerf_bspline_deriv(&v, 1, t, d.data(), nullptr) == KERF_OK);
        for (size_t k = 0; k < s.dim; ++k) {
            double fd = (pp[k] - pm[k]) / (2 * h);
            CHECK(std::fabs(fd - d[s.dim + k]) <= 1e-5 * (1 + std::fabs(d[s.dim + k])));
        }
    }
}

TEST_CASE("periodic spline is closed and smooth across the seam", "[bspline][oracle]")
{
    // uniform periodic cubic: 6 points on a hexagon, C2 everywhere
    Spline s;
    s.degree = 3;
    s.periodic = true;
    for (int i = 0; i < 6; ++i) {
        s.pts.push_back(std::cos(i * M_PI / 3));
        s.pts.push_back(std::sin(i * M_PI / 3));
    }
    for (int i = 0; i <= 6; ++i) s.knots.push_back(i);
    kerf_bspline v = s.view();
    double d0[8], d1[8];
    REQUIRE(kerf_bspline_deriv(&v, 2, 0.0, d0, nullptr) == KERF_OK);
    REQUIRE(kerf_bspline_deriv(&v, 2, 6.0 - 1e-12, d1, nullptr) == KERF_OK);
    for (int k = 0; k < 6; ++k) CHECK(d0[k] == Approx(d1[k]).margin(1e-9));
    // uniform cubic at the knot u_k, where span k (points P_k..P_k+3) starts:
    // (P_k + 4 P_k+1 + P_k+2) / 6
    for (int k = 0; k < 6; ++k) {
        std::vector<double> p = kt::eval(v, (double)k);
        for (int q = 0; q < 2; ++q) {
            double ex = (s.pts[(k % 6) * 2 + q] + 4 * s.pts[((k + 1) % 6) * 2 + q] +
                         s.pts[((k + 2) % 6) * 2 + q]) / 6;
            CHECK(p[q] == Approx(ex).margin(1e-14));
        }
    }
    // parameters wrap modulo the period
    std::vector<double> a = kt::eval(v, 1.25), b = kt::eval(v, 7.25), c = kt::eval(v, -4.75);
    CHECK(kt::dist(a.data(), b.data(), 2) < 1e-13);
    CHECK(kt::dist(a.data(), c.data(), 2) < 1e-13);
}

TEST_CASE("NURBS circle: exact radius", "[bspline][oracle]")
{
    // the classic 9-point rational quadratic full circle
    const double r2 = std::sqrt(0.5);
    Spline s;
    s.degree = 2;
    double px[] = { 1, 1, 0, -1, -1, -1, 0, 1, 1 }, py[] = { 0, 1, 1, 1, 0, -1, -1, -1, 0 };
    for (int i = 0; i < 9; ++i) {
        s.pts.push_back(px[i]);
        s.pts.push_back(py[i]);
        s.w.push_back(i % 2 ? r2 : 1.0);
    }
    s.knots = { 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4 };
    kerf_bspline v = s.view();
    for (int j = 0; j <= 400; ++j) {
        std::vector<double> p = kt::eval(v, 4.0 * j / 400);
        CHECK(std::hypot(p[0], p[1]) == Approx(1.0).margin(2e-16 * 8));
    }
    double len;
    REQUIRE(kerf_bspline_length(&v, 0, 4, 1e-13, &len, nullptr) == KERF_OK);
    CHECK(len == Approx(2 * M_PI).margin(1e-12));
}
