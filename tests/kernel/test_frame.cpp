// Frames, arc length and nearest point against exact circles, closed forms
// and dense sampling.
#include <catch2/catch.hpp>

#include "support.hpp"

using kt::Rng;
using kt::Seg;

// Rational quadratic arc of the circle of radius R about the origin from
// angle 0 to angle phi (< pi), counter-clockwise.
static Seg arc(double R, double phi)
{
    Seg s;
    s.degree = 2;
    double h = phi / 2, w1 = std::cos(h);
    // middle control point: where the end tangents meet, at R / cos(h) along angle h
    s.pts = { R, 0, R, R * std::tan(h), R * std::cos(phi), R * std::sin(phi) };
    s.w = { 1, w1, 1 };
    return s;
}

TEST_CASE("circle frames: curvature 1/R with the kerf sign, normal to the right", "[frame][oracle]")
{
    for (double R : { 0.5, 1.0, 7.0 }) {
        Seg s = arc(R, 2.0);
        kerf_bezier b = s.view();
        for (int j = 0; j <= 10; ++j) {
            kerf_frame f;
            REQUIRE(kerf_bezier_frame(&b, j / 10.0, &f, nullptr) == KERF_OK);
            CHECK(std::hypot(f.point[0], f.point[1]) == Approx(R).epsilon(1e-14));
            // counter-clockwise: positive curvature, normal = right of travel = outward
            CHECK(f.curvature == Approx(1.0 / R).epsilon(1e-12));
            CHECK(f.dcurvature == Approx(0.0).margin(1e-10 / R));
            CHECK(f.normal[0] == Approx(f.point[0] / R).margin(1e-13));
            CHECK(f.normal[1] == Approx(f.point[1] / R).margin(1e-13));
            CHECK(f.tangent[0] == Approx(-f.point[1] / R).margin(1e-13));
        }
    }
}

TEST_CASE("parabola (t, t^2): curvature and its derivative in closed form", "[frame][oracle]")
{
    // as a Bezier on [0,1] mapped from x in [-1, 1]: r(u) = (2u-1, (2u-1)^2)
    const double pts[] = { -1, 1, 0, -1, 1, 1 };
    kerf_bezier b{ 2, 2, pts, nullptr };
    for (int j = 0; j <= 20; ++j) {
        double u = j / 20.0, x = 2 * u - 1;
        kerf_frame f;
        REQUIRE(kerf_bezier_frame(&b, u, &f, nullptr) == KERF_OK);
        double q = 1 + 4 * x * x;
        double k = 2 / std::pow(q, 1.5);                   // x'y'' - y'x'' = 2 (per dx)
        double dkdx = -24 * x / std::pow(q, 2.5);          // d/dx of 2 (1+4x^2)^(-3/2)
        double dkds = dkdx / std::sqrt(q);
        CHECK(f.curvature == Approx(k).epsilon(1e-13));
        CHECK(f.dcurvature == Approx(dkds).margin(1e-12));
        // normal (y', -x')/|r'| per dx: (2x, -1)/sqrt(q)
        CHECK(f.normal[0] == Approx(2 * x / std::sqrt(q)).margin(1e-14));
        CHECK(f.normal[1] == Approx(-1 / std::sqrt(q)).margin(1e-14));
    }
}

TEST_CASE("helix-like cubic: 3-D curvature agrees with the cross-product formula", "[frame]")
{
    Rng r(21);
    for (int trial = 0; trial < 50; ++trial) {
        Seg s = kt::random_seg(r, 3, 3, trial % 2 == 0);
        kerf_bezier b = s.view();
        double t = r.uniform(), d[12];
        kerf_frame f;
        REQUIRE(kerf_bezier_frame(&b, t, &f, nullptr) == KERF_OK);
        REQUIRE(kerf_bezier_deriv(&b, 2, t, d, nullptr) == KERF_OK);
        double *r1 = d + 3, *r2 = d + 6;
        double c[3] = { r1[1] * r2[2] - r1[2] * r2[1], r1[2] * r2[0] - r1[0] * r2[2],
                        r1[0] * r2[1] - r1[1] * r2[0] };
        double v = std::sqrt(r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]);
        CHECK(f.curvature == Approx(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) / (v * v * v))
                                 .epsilon(1e-12));
        // dk/ds by central differences of the curvature
        double h = 1e-5;
        if (t < 2 * h || t > 1 - 2 * h) continue;
        kerf_frame fp, fm;
        REQUIRE(kerf_bezier_frame(&b, t + h, &fp, nullptr) == KERF_OK);
        REQUIRE(kerf_bezier_frame(&b, t - h, &fm, nullptr) == KERF_OK);
        double fd = (fp.curvature - fm.curvature) / (2 * h) / f.speed;
        CHECK(fd == Approx(f.dcurvature).margin(1e-4 * (1 + std::fabs(f.dcurvature))));
    }
}

TEST_CASE("arc length of circular arcs and of a line", "[frame][oracle]")
{
    for (double phi : { 0.3, 1.0, 2.5 }) {
        Seg s = arc(3.0, phi);
        kerf_bezier b = s.view();
        double len;
        kerf_report rep = KERF_REPORT_INIT;
        REQUIRE(kerf_bezier_length(&b, 0, 1, 1e-12, &len, &rep) == KERF_OK);
        CHECK(len == Approx(3.0 * phi).margin(1e-11));
    }
    const double line[] = { 0, 0, 1, 1, 2, 2, 3, 3 };
    kerf_bezier b{ 3, 2, line, nullptr };
    double len;
    REQUIRE(kerf_bezier_length(&b, 0.25, 1, 1e-12, &len, nullptr) == KERF_OK);
    CHECK(len == Approx(0.75 * 3 * std::sqrt(2.0)).margin(1e-12));
}

TEST_CASE("nearest point agrees with dense sampling", "[frame][property]")
{
    Rng r(22);
    for (int trial = 0; trial < 300; ++trial) {
        size_t n = 1 + r.below(6), dim = 2 + r.below(2);
        bool rational = r.uniform() < 0.5;
        Seg s = kt::random_seg(r, n, dim, rational);
        kerf_bezier b = s.view();
        std::vector<double> q(dim), p(dim);
        for (size_t k = 0; k < dim; ++k) q[k] = r.uniform(-1.5, 1.5);
        double t, dist;
        REQUIRE(kerf_bezier_nearest(&b, q.data(), &t, p.data(), &dist, nullptr) == KERF_OK);
        double best = 1e300;
        const int N = 20000;
        for (int j = 0; j <= N; ++j) best = std::min(best, kt::dist(kt::eval(b, (double)j / N).data(), q.data(), dim));
        // never farther than the sampled minimum; sampling is within O(h^2) of the true one
        CHECK(dist <= best + 1e-12);
        CHECK(best - dist < 1e-6);
        CHECK(kt::dist(kt::eval(b, t).data(), p.data(), dim) < 1e-12);
        CHECK(kt::dist(p.data(), q.data(), dim) == Approx(dist).margin(1e-14));
    }
}

TEST_CASE("nearest point on a circle from its centre and from outside", "[frame][oracle]")
{
    Seg s = arc(2.0, 2.0);
    kerf_bezier b = s.view();
    double q[2] = { 5 * std::cos(0.7), 5 * std::sin(0.7) }, t, p[2], d;
    REQUIRE(kerf_bezier_nearest(&b, q, &t, p, &d, nullptr) == KERF_OK);
    CHECK(d == Approx(3.0).margin(1e-12));
    CHECK(std::atan2(p[1], p[0]) == Approx(0.7).margin(1e-10));
    double c[2] = { 0, 0 };
    REQUIRE(kerf_bezier_nearest(&b, c, &t, p, &d, nullptr) == KERF_OK);
    CHECK(d == Approx(2.0).margin(1e-12)); // every point is nearest
    CHECK(std::hypot(p[0], p[1]) == Approx(2.0).margin(1e-12));
}

TEST_CASE("B-spline nearest and length agree with their Bezier spans", "[frame][bspline][property]")
{
    Rng r(23);
    for (int trial = 0; trial < 60; ++trial) {
        kt::Spline s = kt::random_spline(r, 3, 6 + r.below(4), 2, trial % 2 == 1, (int)(trial % 3));
        kerf_bspline v = s.view();
        double q[2] = { r.uniform(-1, 1), r.uniform(-1, 1) }, t, p[2], d, lo, hi;
        REQUIRE(kerf_bspline_domain(&v, &lo, &hi, nullptr) == KERF_OK);
        REQUIRE(kerf_bspline_nearest(&v, q, &t, p, &d, nullptr) == KERF_OK);
        double best = 1e300, len_poly = 0.0;
        const int N = 20000;
        int jbest = 0;
        std::vector<double> prev = kt::eval(v, lo);
        for (int j = 0; j <= N; ++j) {
            std::vector<double> x = kt::eval(v, j == N ? hi : lo + (hi - lo) * j / N);
            double dj = kt::dist(x.data(), q, 2);
            if (dj < best) best = dj, jbest = j;
            len_poly += kt::dist(x.data(), prev.data(), 2);
            prev = x;
        }
        // the sampled minimum refined between its neighbours (golden
        // section): at a sharp turn of a random spline the samples alone
        // miss the true minimum by up to half their spacing (1e-4 at
        // KERF_TEST_SEED=6 and 7)
        {
            double a = lo + (hi - lo) * std::max(0, jbest - 1) / N, b = lo + (hi - lo) * std::min(N, jbest + 1) / N;
            auto f = [&](double u) { return kt::dist(kt::eval(v, u).data(), q, 2); };
            const double g = 0.5 * (std::sqrt(5.0) - 1.0);
            for (int it = 0; it < 200 && b - a > 1e-15 * (hi - lo); ++it) {
                double c = b - g * (b - a), e = a + g * (b - a);
                if (f(c) < f(e)) b = e;
                else a = c;
            }
            best = std::min(best, f(0.5 * (a + b)));
        }
        CHECK(d <= best + 1e-12);
        CHECK(best - d < 1e-9);
        // the point kerf gives is the curve's at its parameter
        CHECK(kt::dist(kt::eval(v, t).data(), p, 2) < 1e-12);
        double len;
        REQUIRE(kerf_bspline_length(&v, lo, hi, 1e-10, &len, nullptr) == KERF_OK);
        // the inscribed polyline is shorter by O(h^2)
        CHECK(len >= len_poly - 1e-9);
        CHECK(len - len_poly < 1e-4 * len);
    }
}
