// kerf_curve: ownership, the optional allocator, segment views, gaps.
#include <catch2/catch.hpp>

#include "support.hpp"

#include <algorithm>
#include <string>
#include <cstdlib>


TEST_CASE("curve handles use the caller's allocator and free everything", "[curve]")
{
    kt::Counting cnt;
    kerf_allocator a = cnt.allocator();
    const double p0[] = { 0, 0, 1, 1, 2, 0 }, p1[] = { 2, 0, 3, -1, 4, 0, 5, 2 };
    const double w1[] = { 1, 2, 1, 1 };
    kerf_bezier segs[2] = { { 2, 2, p0, nullptr }, { 3, 2, p1, w1 } };
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_beziers(2, segs, 0, &a, &c, nullptr) == KERF_OK);
    CHECK(cnt.allocs > 0);
    CHECK(kerf_curve_segment_count(c) == 2);
    CHECK(kerf_curve_is_rational(c) == 1);
    kerf_bezier v;
    double lo, hi;
    REQUIRE(kerf_curve_segment(c, 1, &v, &lo, &hi, nullptr) == KERF_OK);
    CHECK(v.degree == 3);
    CHECK(v.weights != nullptr);
    CHECK(v.weights[1] == 2);
    CHECK(lo == 1.0);
    CHECK(hi == 2.0);
    REQUIRE(kerf_curve_segment(c, 0, &v, nullptr, nullptr, nullptr) == KERF_OK);
    CHECK(v.weights == nullptr);
    // to B-spline: degree 3, weights rescaled to agree at the joint, same curve
    size_t p, n, nk;
    REQUIRE(kerf_curve_bspline_size(c, &p, &n, &nk, nullptr) == KERF_OK);
    CHECK(p == 3);
    CHECK(n == 7);
    CHECK(nk == 11);
    std::vector<double> P(n * 2), W(n), K(nk);
    REQUIRE(kerf_curve_to_bspline(c, 1e-12, P.data(), W.data(), K.data(), nullptr) == KERF_OK);
    kerf_bspline s{ p, 2, n, P.data(), W.data(), nk, K.data(), 0 };
    for (int j = 0; j <= 20; ++j) {
        double t = 2.0 * j / 20;
        kerf_bezier seg = segs[t < 1 ? 0 : 1];
        double u = t < 1 ? t : t - 1;
        CHECK(kt::dist(kt::eval(s, t).data(), kt::eval(seg, u).data(), 2) < 1e-13);
    }
    kerf_curve_free(c);
    CHECK(cnt.allocs == cnt.frees);
    kerf_curve_free(nullptr);
    // allocation failure at every point: clean status, no leak, NULL handle
    for (int k = 0; k < 8; ++k) {
        kt::Counting f;
        f.fail_after = k;
        kerf_allocator fa = f.allocator();
        kerf_curve *d = reinterpret_cast<kerf_curve *>(&f);
        kerf_status st = kerf_curve_from_beziers(2, segs, 0, &fa, &d, nullptr);
        if (st == KERF_OK) {
            kerf_curve_free(d);
        } else {
            CHECK(st == KERF_ERR_NOMEM);
            CHECK(d == nullptr);
        }
        CHECK(f.allocs == f.frees);
    }
}

TEST_CASE("to_bspline refuses a chain with a gap", "[curve][badinput]")
{
    const double p0[] = { 0, 0, 1, 1 }, p1[] = { 1.1, 1, 2, 0 };
    kerf_bezier segs[2] = { { 1, 2, p0, nullptr }, { 1, 2, p1, nullptr } };
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_beziers(2, segs, 0, nullptr, &c, nullptr) == KERF_OK);
    std::vector<double> P(6, 12345.0), K(5, 12345.0);
    kerf_report rep = KERF_REPORT_INIT;
    CHECK(kerf_curve_to_bspline(c, 1e-9, P.data(), nullptr, K.data(), &rep) == KERF_ERR_DEGENERATE);
    CHECK(rep.index == 0);
    CHECK(rep.residual == Approx(0.1).margin(1e-12));
    for (double x : P) CHECK(x == 12345.0);
    kerf_curve_free(c);
}

TEST_CASE("joint continuity classes", "[curve]")
{
    // a C2 cubic spline's Bezier joints are G2; a kinked chain is G0; a gap is a gap
    kt::Rng r(51);
    kt::Spline s = kt::random_spline(r, 3, 7, 2, false, 0);
    s.knots = { 0, 0, 0, 0, 1, 2.5, 3, 4, 4, 4, 4 }; // simple interior knots: C2 joints
    kerf_bspline v = s.view();
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_bspline(&v, nullptr, &c, nullptr) == KERF_OK);
    for (size_t j = 0; j + 1 < kerf_curve_segment_count(c); ++j) {
        int32_t g = -7;
        REQUIRE(kerf_curve_continuity(c, j, 1e-12, 1e-9, &g, nullptr) == KERF_OK);
        CHECK(g == KERF_G2);
    }
    kerf_curve_free(c);
    const double p0[] = { 0, 0, 1, 0, 2, 0 }, p1[] = { 2, 0, 2, 1, 2, 2 }, p2[] = { 2.5, 2, 3, 3, 4, 3 };
    const double q1[] = { 2, 0, 3, 0, 4, 1 }; // G1 with p0, curvature jumps from 0
    kerf_bezier segs[3] = { { 2, 2, p0, nullptr }, { 2, 2, p1, nullptr }, { 2, 2, p2, nullptr } };
    REQUIRE(kerf_curve_from_beziers(3, segs, 0, nullptr, &c, nullptr) == KERF_OK);
    int32_t g;
    REQUIRE(kerf_curve_continuity(c, 0, 1e-12, 1e-9, &g, nullptr) == KERF_OK);
    CHECK(g == KERF_G0);
    REQUIRE(kerf_curve_continuity(c, 1, 1e-12, 1e-9, &g, nullptr) == KERF_OK);
    CHECK(g == KERF_GAP);
    kerf_report rep = KERF_REPORT_INIT;
    CHECK(kerf_curve_continuity(c, 2, 1e-12, 1e-9, &g, &rep) == KERF_ERR_DOMAIN);
    kerf_curve_free(c);
    kerf_bezier g1[2] = { { 2, 2, p0, nullptr }, { 2, 2, q1, nullptr } };
    REQUIRE(kerf_curve_from_beziers(2, g1, 0, nullptr, &c, nullptr) == KERF_OK);
    REQUIRE(kerf_curve_continuity(c, 0, 1e-12, 1e-9, &g, nullptr) == KERF_OK);
    CHECK(g == KERF_G1);
    kerf_curve_free(c);
}

TEST_CASE("to NURBS with multiplicities matching the continuity", "[curve]")
{
    kt::Rng r(52);
    for (int trial = 0; trial < 20; ++trial) {
        bool rational = trial % 2 == 1;
        kt::Spline s = kt::random_spline(r, 3, 8, 2, rational, 0);
        kerf_bspline v = s.view();
        kerf_curve *c = nullptr;
        REQUIRE(kerf_curve_from_bspline(&v, nullptr, &c, nullptr) == KERF_OK);
        size_t p, n, nk, segs = kerf_curve_segment_count(c);
        REQUIRE(kerf_curve_bspline_size(c, &p, &n, &nk, nullptr) == KERF_OK);
        std::vector<double> P(n * 2), W(n), K(nk);
        size_t cnt = 0, kc = 0;
        REQUIRE(kerf_curve_to_nurbs(c, 1e-10, 1e-9, P.data(), W.data(), K.data(), &cnt, &kc, nullptr) == KERF_OK);
        // every interior joint of a C2 spline is at least C1: multiplicity p - 1
        CHECK(cnt == n - (segs - 1));
        CHECK(kc == nk - (segs - 1));
        for (size_t i = p + 1; i + p + 1 < kc; i += p - 1) CHECK(K[i] == K[i + 1]);
        // the same shape: every NURBS point lies on the chain
        P.resize(cnt * 2);
        W.resize(cnt);
        K.resize(kc);
        kerf_bspline out{ p, 2, cnt, P.data(), rational ? W.data() : nullptr, kc, K.data(), 0 };
        REQUIRE(kerf_bspline_eval(&out, 0.0, P.data() + 0, nullptr) == KERF_OK); // domain valid
        double lo, hi;
        REQUIRE(kerf_bspline_domain(&out, &lo, &hi, nullptr) == KERF_OK);
        for (int j = 0; j <= 50; ++j) {
            std::vector<double> q = kt::eval(out, j == 50 ? hi : lo + (hi - lo) * j / 50.0);
            double best = 1e300;
            for (size_t k = 0; k < segs; ++k) {
                kerf_bezier sg;
                double dd;
                REQUIRE(kerf_curve_segment(c, k, &sg, nullptr, nullptr, nullptr) == KERF_OK);
                REQUIRE(kerf_bezier_nearest(&sg, q.data(), nullptr, nullptr, &dd, nullptr) == KERF_OK);
                best = std::min(best, dd);
            }
            CHECK(best < 1e-9);
        }
        kerf_curve_free(c);
    }
}

namespace {

using kt::Seg;

kerf_curve *chain_of(const std::vector<Seg> &segs, int closed)
{
    std::vector<kerf_bezier> v;
    for (const Seg &s : segs) v.push_back(s.view());
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_beziers(v.size(), v.data(), closed, nullptr, &c, nullptr) == KERF_OK);
    return c;
}

// the shoelace sum over 20 000 points per segment: an oracle independent of
// the Bernstein products and the quadrature
double sampled_area(const kerf_curve *c)
{
    double a = 0.0;
    for (size_t i = 0; i < kerf_curve_segment_count(c); ++i) {
        kerf_bezier s;
        REQUIRE(kerf_curve_segment(c, i, &s, nullptr, nullptr, nullptr) == KERF_OK);
        double p[2], q[2];
        REQUIRE(kerf_bezier_eval(&s, 0.0, p, nullptr) == KERF_OK);
        for (int k = 1; k <= 20000; ++k) {
            REQUIRE(kerf_bezier_eval(&s, k / 20000.0, q, nullptr) == KERF_OK);
            a += 0.5 * (p[0] * q[1] - q[0] * p[1]);
            p[0] = q[0];
            p[1] = q[1];
        }
    }
    return a;
}

} // namespace

TEST_CASE("curve area: circles and ellipses in closed form, cubics against sampling", "[curve][oracle]")
{
    const double pi = 3.14159265358979323846;
    std::vector<Seg> ccw, cw, ell;
    for (int k = 0; k < 4; ++k) {
        ccw.push_back(kt::arc(7.5, -3, 2, k * pi / 2, (k + 1) * pi / 2));
        cw.push_back(kt::arc(7.5, -3, 2, -k * pi / 2, -(k + 1) * pi / 2));
        ell.push_back(kt::ellipse_arc(1, 1, 3, 1, k * pi / 2, (k + 1) * pi / 2));
    }
    double a = 1.0;
    kerf_curve *c = chain_of(ccw, 1);
    REQUIRE(kerf_curve_area(c, &a, nullptr) == KERF_OK);
    CHECK(a == Approx(4 * pi).epsilon(1e-13));
    kerf_curve_free(c);
    c = chain_of(cw, 1);
    REQUIRE(kerf_curve_area(c, &a, nullptr) == KERF_OK);
    CHECK(a == Approx(-4 * pi).epsilon(1e-13));
    kerf_curve_free(c);
    c = chain_of(ell, 1);
    REQUIRE(kerf_curve_area(c, &a, nullptr) == KERF_OK);
    CHECK(a == Approx(3 * pi).epsilon(1e-13));
    kerf_curve_free(c);
    // a cubic and a line closing it, and a figure eight of two cubics (its
    // lobes' signed areas cancel)
    Seg cub, back, e1, e2;
    cub.degree = 3;
    cub.pts = { 0, 0, 1, 3, 4, -1, 5, 2 };
    back.degree = 1;
    back.pts = { 5, 2, 0, 0 };
    e1.degree = 3;
    e1.pts = { 0, 0, 1, 2, 3, -2, 4, 0 };
    e2.degree = 3;
    e2.pts = { 4, 0, 3, 2, 1, -2, 0, 0 };
    for (const auto &segs : { std::vector<Seg>{ cub, back }, std::vector<Seg>{ e1, e2 } }) {
        c = chain_of(segs, 1);
        REQUIRE(kerf_curve_area(c, &a, nullptr) == KERF_OK);
        CHECK(a == Approx(sampled_area(c)).margin(1e-7));
        kerf_curve_free(c);
    }
    c = chain_of({ e1, e2 }, 1);
    REQUIRE(kerf_curve_area(c, &a, nullptr) == KERF_OK);
    CHECK(std::fabs(a) < 1e-13);
    kerf_curve_free(c);
}

TEST_CASE("curve area refuses open and spatial chains", "[curve][badinput]")
{
    Seg l1, l2, s3;
    l1.degree = l2.degree = 1;
    l1.pts = { 0, 0, 1, 0 };
    l2.pts = { 1, 0, 0, 1 };
    kerf_curve *c = chain_of({ l1, l2 }, 0);
    double a = 5.0;
    kerf_report rep;
    CHECK(kerf_curve_area(c, &a, &rep) == KERF_ERR_INVALID);
    CHECK(a == 0.0);
    CHECK(std::string(rep.message).find("closed") != std::string::npos);
    kerf_curve_free(c);
    s3.degree = 2;
    s3.dim = 3;
    s3.pts = { 0, 0, 0, 1, 1, 1, 0, 0, 0 };
    c = chain_of({ s3 }, 1);
    CHECK(kerf_curve_area(c, &a, &rep) == KERF_ERR_INVALID);
    CHECK(std::string(rep.message).find("planar") != std::string::npos);
    kerf_curve_free(c);
    CHECK(kerf_curve_area(nullptr, &a, nullptr) == KERF_ERR_NULL);
}
