// Intersections: oracles (lines, circles, tangency, a symmetric loop, the
// parabola offset's self-intersection on x = 0 of seed 002) and Lasser.
#include <catch2/catch.hpp>

#include "support.hpp"

#include <cmath>

static kt::Seg seg(std::vector<double> pts, std::vector<double> w = {})
{
    kt::Seg s;
    s.degree = pts.size() / 2 - 1;
    s.pts = pts;
    s.w = w;
    return s;
}


TEST_CASE("intersections of lines and circles", "[intersect][oracle]")
{
    kerf_intersection x[8];
    size_t n = 0;
    kt::Seg l1 = seg({ 0, 0, 2, 2 }), l2 = seg({ 0, 2, 2, 0 });
    kerf_bezier a = l1.view(), b = l2.view();
    REQUIRE(kerf_bezier_intersect(&a, &b, 1e-12, nullptr, x, 8, &n, nullptr) == KERF_OK);
    REQUIRE(n == 1);
    CHECK(x[0].point[0] == Approx(1).margin(1e-14));
    CHECK(x[0].s == Approx(0.5).margin(1e-14));
    CHECK(x[0].tangential == 0);
    // a unit quarter circle against the diagonal: (sqrt(1/2), sqrt(1/2))
    kt::Seg arc = kt::arc(0, 0, 1, 0, M_PI / 2), diag = seg({ 0, 0, 1, 0.5, 2, 2 });
    kerf_bezier c = arc.view(), dg = diag.view();
    REQUIRE(kerf_bezier_intersect(&c, &dg, 1e-12, nullptr, x, 8, &n, nullptr) == KERF_OK);
    REQUIRE(n == 1);
    double r = std::hypot(x[0].point[0], x[0].point[1]);
    CHECK(r == Approx(1).margin(1e-12));
    // two circles of radius 1 centred 1 apart meet at x = 1/2, y = +-sqrt(3)/2
    kt::Seg c1 = kt::arc(0, 0, 1, -1.5, 1.5);
    kt::Seg c2 = kt::arc(0, 0, 1, M_PI - 1.5, M_PI + 1.5);
    for (size_t i = 0; i < c2.pts.size(); i += 2) c2.pts[i] += 1.0;
    kerf_bezier e1 = c1.view(), e2 = c2.view();
    REQUIRE(kerf_bezier_intersect(&e1, &e2, 1e-12, nullptr, x, 8, &n, nullptr) == KERF_OK);
    REQUIRE(n == 2);
    CHECK(x[0].point[0] == Approx(0.5).margin(1e-12));
    CHECK(std::fabs(x[0].point[1]) == Approx(std::sqrt(3.0) / 2).margin(1e-12));
    CHECK(x[0].point[1] * x[1].point[1] < 0);
}

TEST_CASE("a tangential contact is one intersection", "[intersect][oracle]")
{
    kt::Seg arc = kt::arc(0, 0, 1, M_PI / 4, 3 * M_PI / 4), tangent = seg({ -2, 1, 2, 1 });
    kerf_bezier a = arc.view(), b = tangent.view();
    kerf_intersection x[16];
    size_t n = 0;
    REQUIRE(kerf_bezier_intersect(&a, &b, 1e-9, nullptr, x, 16, &n, nullptr) == KERF_OK);
    REQUIRE(n == 1);
    CHECK(x[0].tangential == 1);
    CHECK(x[0].point[0] == Approx(0).margin(1e-6)); // a double root: sqrt(tol) accuracy along the tangent
    CHECK(x[0].point[1] == Approx(1).margin(1e-9));
    // a near-tangential miss: the line 1e-6 above the top
    kt::Seg miss = seg({ -2, 1 + 1e-6, 2, 1 + 1e-6 });
    kerf_bezier m = miss.view();
    REQUIRE(kerf_bezier_intersect(&a, &m, 1e-9, nullptr, x, 16, &n, nullptr) == KERF_OK);
    CHECK(n == 0);
    // and a near-tangential crossing 1e-6 below: two points, x = +-sqrt(2e-6)
    kt::Seg cross = seg({ -2, 1 - 1e-6, 2, 1 - 1e-6 });
    kerf_bezier cr = cross.view();
    REQUIRE(kerf_bezier_intersect(&a, &cr, 1e-12, nullptr, x, 16, &n, nullptr) == KERF_OK);
    REQUIRE(n == 2);
    CHECK(std::fabs(x[0].point[0]) == Approx(std::sqrt(2e-6 - 1e-12)).epsilon(1e-6));
}

TEST_CASE("self-intersection of a symmetric loop and Lasser's criterion", "[intersect][oracle]")
{
    // symmetric about x = 0: the double point lies on x = 0 at parameters s and 1 - s
    kt::Seg loop = seg({ -1, 0, 3, 3, -3, 3, 1, 0 });
    kerf_bezier b = loop.view();
    double sum;
    int simple;
    REQUIRE(kerf_bezier_lasser(&b, &sum, &simple, nullptr) == KERF_OK);
    CHECK(simple == 0);
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_beziers(1, &b, 0, nullptr, &c, nullptr) == KERF_OK);
    kerf_intersection x[8];
    size_t n = 0;
    REQUIRE(kerf_curve_self_intersect(c, 1e-12, nullptr, x, 8, &n, nullptr) == KERF_OK);
    REQUIRE(n == 1);
    CHECK(x[0].point[0] == Approx(0).margin(1e-12));
    CHECK(x[0].s + x[0].t == Approx(1).margin(1e-12));
    // x(s) = 0 in closed form: x(s) = -1 + 12 s - 30 s^2 + 20 s^3, root below 1/2
    double s = x[0].s;
    CHECK(-1 + 12 * s - 30 * s * s + 20 * s * s * s == Approx(0).margin(1e-12));
    kerf_curve_free(c);
    // a quarter-circle polygon turns by pi/2: simple
    kt::Seg arc = kt::arc(0, 0, 1, 0, M_PI / 2);
    kerf_bezier a = arc.view();
    REQUIRE(kerf_bezier_lasser(&a, &sum, &simple, nullptr) == KERF_OK);
    CHECK(sum == Approx(M_PI / 2).epsilon(1e-14));
    CHECK(simple == 1);
}

TEST_CASE("the parabola's offset at d = -0.8 crosses itself on x = 0 (seed 002)", "[intersect][oracle]")
{
    // x(t) + d 2t/sqrt(1+4t^2) = 0 with t != 0: sqrt(1 + 4 t^2) = -2d  =>  t = +-sqrt(4 d^2 - 1)/2,
    // y = t^2 - d / sqrt(1 + 4t^2) = t^2 + 1/2
    double d = -0.8, tc = std::sqrt(4 * d * d - 1) / 2;
    kt::Seg par = seg({ -1, 1, 0, -1, 1, 1 });
    kerf_bezier p = par.view();
    kerf_curve *c = nullptr, *off = nullptr;
    REQUIRE(kerf_curve_from_beziers(1, &p, 0, nullptr, &c, nullptr) == KERF_OK);
    kerf_offset_options o = KERF_OFFSET_OPTIONS_INIT;
    REQUIRE(kerf_curve_offset(c, d, 1e-10, &o, nullptr, &off, nullptr) == KERF_OK);
    kerf_intersection x[16];
    size_t n = 0;
    REQUIRE(kerf_curve_self_intersect(off, 1e-10, nullptr, x, 16, &n, nullptr) == KERF_OK);
    REQUIRE(n == 1);
    CHECK(x[0].point[0] == Approx(0).margin(1e-9));
    CHECK(x[0].point[1] == Approx(tc * tc + 0.5).margin(1e-9));
    // chain parameters map linearly onto each offset segment's progenitor
    // range, so they match the progenitor parameters u = (t + 1)/2 only to
    // the approximation's parametrisation drift
    CHECK(x[0].s == Approx((1 - tc) / 2).margin(1e-3));
    CHECK(x[0].t == Approx((1 + tc) / 2).margin(1e-3));
    kerf_curve_free(off);
    kerf_curve_free(c);
}

// The self-intersections (at 1e-12) of the chain of segments a, b.
static std::vector<kerf_intersection> two_segment_self_hits(const kt::Seg &a, const kt::Seg &b, bool closed)
{
    kerf_bezier s[2] = { a.view(), b.view() };
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_beziers(2, s, closed, nullptr, &c, nullptr) == KERF_OK);
    kerf_intersection x[8];
    size_t n = 0;
    kerf_status st = kerf_curve_self_intersect(c, 1e-12, nullptr, x, 8, &n, nullptr);
    kerf_curve_free(c);
    REQUIRE(st == KERF_OK);
    return std::vector<kerf_intersection>(x, x + n);
}

TEST_CASE("consecutive segments: only the joint when they stay apart, a crossing when one turns back", "[intersect][oracle]")
{
    // A runs along y = 0 from (0, 0) to (2, 0); B leaves the joint (2, 0).
    // Apart: B goes on to the right, every control point ahead of the joint
    // (the joint test settles the pair at once) -- no intersection.  Back: B
    // turns and crosses y = 0 again; its crossing of A is where B's y
    // vanishes, found by subdivision (the joint test cannot separate them).
    kt::Seg a = seg({ 0, 0, 0.7, 0, 1.3, 0, 2, 0 });
    kt::Seg apart = seg({ 2, 0, 2.5, 1, 3.5, 1, 4, 0 });
    kt::Seg back = seg({ 2, 0, 2.5, 1, 0.5, 1, 1, -1 });
    for (int turn = 0; turn < 2; ++turn) {
        std::vector<kerf_intersection> x = two_segment_self_hits(a, turn ? back : apart, false);
        size_t n = x.size();
        if (!turn) {
            CHECK(n == 0);
        } else {
            REQUIRE(n == 1);
            // B's y(u) = 3u(1-u)^2 + 3u^2(1-u) - u^3 = 3u - 3u^2 - u^3 = 0 at
            // u = (-3 + sqrt(21)) / 2, where x = B's x(u)
            double u = (-3 + std::sqrt(21.0)) / 2, v = 1 - u;
            double xb = 2 * v * v * v + 3 * 2.5 * u * v * v + 3 * 0.5 * u * u * v + u * u * u;
            CHECK(x[0].point[1] == Approx(0).margin(1e-12));
            CHECK(x[0].point[0] == Approx(xb).margin(1e-12));
        }
    }
}

// A closed chain of two segments shares both its joints between the same
// pair: neither is a crossing (the closing joint of a two-segment lens was
// reported as one); a real crossing between them still is.
TEST_CASE("closed chains of two segments: both joints are joints", "[intersect][oracle]")
{
    // a lens of two parabolic arcs meeting at corners (-1, 0) and (1, 0)
    kt::Seg up, down;
    up.degree = down.degree = 2;
    up.pts = { -1, 0, 0, 1, 1, 0 };
    down.pts = { 1, 0, 0, -1, -1, 0 };
    // an eight: two S-shaped cubics, mirror images about y = 0, cross at (0, 0)
    kt::Seg a = seg({ -1, 0, -0.3, 1.5, 0.3, -1.5, 1, 0 });
    kt::Seg b = seg({ 1, 0, 0.3, 1.5, -0.3, -1.5, -1, 0 });
    for (int eight = 0; eight < 2; ++eight) {
        std::vector<kerf_intersection> x = two_segment_self_hits(eight ? a : up, eight ? b : down, true);
        size_t n = x.size();
        if (!eight) {
            CHECK(n == 0);
        } else {
            // y(t) = 4.5 t (1 - t) (1 - 2t) vanishes at t = 1/2 on both, at x = 0
            REQUIRE(n == 1);
            CHECK(x[0].point[0] == Approx(0).margin(1e-12));
            CHECK(x[0].point[1] == Approx(0).margin(1e-12));
            CHECK(x[0].s == Approx(0.5).margin(1e-9)); // chain parameter: segment 0 at its middle
            CHECK(x[0].t == Approx(1.5).margin(1e-9));
        }
    }
}

TEST_CASE("intersection bad input and overlap", "[intersect][badinput]")
{
    kt::Seg l1 = seg({ 0, 0, 2, 2 });
    kerf_bezier a = l1.view();
    kerf_intersection x[4];
    size_t n = 77;
    kerf_report rep = KERF_REPORT_INIT;
    CHECK(kerf_bezier_intersect(&a, &a, 1e-9, nullptr, x, 4, &n, &rep) == KERF_ERR_DEGENERATE);
    CHECK(n == 77);
    CHECK(kerf_bezier_intersect(&a, &a, 0.0, nullptr, x, 4, &n, &rep) == KERF_ERR_INVALID);
    kt::Seg l3 = seg({ 0, 0, 0, 2, 2, 2 });
    kt::Seg wave = seg({ -1, 1, 1, 3, 1, -1, 3, 1 });
    kerf_bezier w = wave.view(), b3 = l3.view();
    (void)b3;
    kt::Seg hline = seg({ -2, 1, 4, 1 });
    kerf_bezier h = hline.view();
    CHECK(kerf_bezier_intersect(&w, &h, 1e-9, nullptr, x, 1, &n, &rep) == KERF_ERR_BUFFER);
    CHECK(rep.index == 3);
}

// The self-intersection search takes its candidate pairs from a box tree
// (boxtree.c): a random walk of 120 segments in a square, crossing itself
// ~1 500 times, against the count of crossings found pair by pair with
// kerf_bezier_intersect over every pair that is not a joint.
TEST_CASE("self-intersections from the box tree match every pair's", "[intersect][oracle]")
{
    kt::Rng r(77);
    const int n = 120;
    std::vector<double> xy(2 * (n + 1));
    for (double &v : xy) v = r.uniform(0.0, 10.0);
    std::vector<kt::Seg> segs;
    for (int i = 0; i < n; ++i) {
        kt::Seg s;
        s.degree = 1;
        s.pts = std::vector<double>{ xy[2 * i], xy[2 * i + 1], xy[2 * i + 2], xy[2 * i + 3] };
        segs.push_back(s);
    }
    std::vector<kerf_bezier> v;
    for (const kt::Seg &s : segs) v.push_back(s.view());
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_beziers(v.size(), v.data(), 0, nullptr, &c, nullptr) == KERF_OK);
    std::vector<kerf_intersection> x(20000);
    size_t count = 0;
    REQUIRE(kerf_curve_self_intersect(c, 1e-10, nullptr, x.data(), x.size(), &count, nullptr) == KERF_OK);
    size_t brute = 0;
    for (int i = 0; i < n; ++i)
        for (int j = i + 2; j < n; ++j) {
            kerf_intersection y[4];
            size_t m = 0;
            REQUIRE(kerf_bezier_intersect(&v[i], &v[j], 1e-10, nullptr, y, 4, &m, nullptr) == KERF_OK);
            brute += m;
        }
    CHECK(brute > 1000);
    CHECK(count == brute);
    kerf_curve_free(c);
}
