// Bad input: every kind gets its documented status and a report naming the
// offending argument and index, and no output is written (outputs are
// pre-filled with a sentinel and checked afterwards).
#include <catch2/catch.hpp>

#include "support.hpp"

#include <cstring>
#include <limits>

static const double NaN = std::numeric_limits<double>::quiet_NaN();
static const double Inf = std::numeric_limits<double>::infinity();
static const double SENT = 12345.678;

static bool untouched(const std::vector<double> &v)
{
    for (double x : v)
        if (x != SENT) return false;
    return true;
}

TEST_CASE("Bezier functions reject NULL pointers", "[badinput]")
{
    const double pts[] = { 0, 0, 1, 1, 2, 0 };
    kerf_bezier b{ 2, 2, pts, nullptr };
    std::vector<double> out(16, SENT);
    kerf_report rep = KERF_REPORT_INIT;
    CHECK(kerf_bezier_eval(nullptr, 0.5, out.data(), &rep) == KERF_ERR_NULL);
    CHECK(rep.argument == 1);
    CHECK(kerf_bezier_eval(&b, 0.5, nullptr, &rep) == KERF_ERR_NULL);
    CHECK(rep.argument == 3);
    CHECK(std::strstr(rep.message, "out") != nullptr);
    kerf_bezier nopts{ 2, 2, nullptr, nullptr };
    CHECK(kerf_bezier_eval(&nopts, 0.5, out.data(), &rep) == KERF_ERR_NULL);
    CHECK(kerf_bezier_split(&b, 0.5, out.data(), nullptr, nullptr, nullptr, &rep) == KERF_ERR_NULL);
    CHECK(rep.argument == 5);
    CHECK(kerf_bezier_eval_many(&b, 3, nullptr, out.data(), &rep) == KERF_ERR_NULL);
    CHECK(kerf_bezier_bbox(&b, out.data(), nullptr, &rep) == KERF_ERR_NULL);
    CHECK(kerf_bezier_nearest(&b, nullptr, nullptr, nullptr, nullptr, &rep) == KERF_ERR_NULL);
    kerf_frame f;
    CHECK(kerf_bezier_frame(&b, 0.5, nullptr, &rep) == KERF_ERR_NULL);
    (void)f;
    CHECK(untouched(out));
}

TEST_CASE("degree, dim and count out of range", "[badinput]")
{
    std::vector<double> pts(200, 0.5), out(200, SENT);
    kerf_report rep = KERF_REPORT_INIT;
    kerf_bezier big{ KERF_MAX_DEGREE + 1, 2, pts.data(), nullptr };
    CHECK(kerf_bezier_eval(&big, 0.5, out.data(), &rep) == KERF_ERR_INVALID);
    CHECK(std::strstr(rep.message, "degree") != nullptr);
    kerf_bezier d0{ 2, 0, pts.data(), nullptr }, d5{ 2, KERF_MAX_DIM + 1, pts.data(), nullptr };
    CHECK(kerf_bezier_eval(&d0, 0.5, out.data(), &rep) == KERF_ERR_INVALID);
    CHECK(kerf_bezier_eval(&d5, 0.5, out.data(), &rep) == KERF_ERR_INVALID);
    kerf_bezier b{ 3, 2, pts.data(), nullptr };
    CHECK(kerf_bezier_elevate(&b, KERF_MAX_DEGREE, out.data(), nullptr, &rep) == KERF_ERR_INVALID);
    CHECK(kerf_bezier_reduce(&b, 3, out.data(), nullptr, &rep) == KERF_ERR_INVALID);
    kerf_bezier line{ 1, 2, pts.data(), nullptr };
    kerf_frame fr;
    kerf_bezier d1{ 2, 1, pts.data(), nullptr };
    CHECK(kerf_bezier_frame(&d1, 0.5, &fr, &rep) == KERF_ERR_INVALID);
    (void)line;
    // B-spline: too few points for the degree, wrong knot count
    const double sp[] = { 0, 0, 1, 1, 2, 0 };
    const double kn[] = { 0, 0, 0, 1, 1, 1 };
    kerf_bspline s{ 3, 2, 3, sp, nullptr, 6, kn, 0 };
    CHECK(kerf_bspline_eval(&s, 0.5, out.data(), &rep) == KERF_ERR_INVALID);
    kerf_bspline s2{ 2, 2, 3, sp, nullptr, 5, kn, 0 };
    CHECK(kerf_bspline_eval(&s2, 0.5, out.data(), &rep) == KERF_ERR_KNOTS);
    kerf_bspline s0{ 0, 2, 3, sp, nullptr, 4, kn, 0 };
    CHECK(kerf_bspline_eval(&s0, 0.5, out.data(), &rep) == KERF_ERR_INVALID);
    // curve from zero segments
    kerf_curve *c = reinterpret_cast<kerf_curve *>(&rep);
    CHECK(kerf_curve_from_beziers(0, &b, 0, nullptr, &c, &rep) == KERF_ERR_INVALID);
    CHECK(c == nullptr);
    CHECK(untouched(out));
}

TEST_CASE("NaN and infinite coordinates, weights, knots and parameters", "[badinput]")
{
    std::vector<double> out(64, SENT);
    kerf_report rep = KERF_REPORT_INIT;
    double pts[] = { 0, 0, 1, NaN, 2, 0, 3, 1 };
    kerf_bezier b{ 3, 2, pts, nullptr };
    CHECK(kerf_bezier_eval(&b, 0.5, out.data(), &rep) == KERF_ERR_NONFINITE);
    CHECK(rep.index == 1);
    CHECK(rep.argument == 1);
    pts[3] = Inf;
    CHECK(kerf_bezier_bbox(&b, out.data(), out.data() + 2, &rep) == KERF_ERR_NONFINITE);
    CHECK(rep.index == 1);
    pts[3] = 1;
    double w[] = { 1, 1, Inf, 1 };
    kerf_bezier rb{ 3, 2, pts, w };
    CHECK(kerf_bezier_eval(&rb, 0.5, out.data(), &rep) == KERF_ERR_NONFINITE);
    CHECK(rep.index == 2);
    CHECK(kerf_bezier_eval(&b, NaN, out.data(), &rep) == KERF_ERR_NONFINITE);
    CHECK(rep.argument == 2);
    double ts[] = { 0.1, 0.2, Inf, 0.4 };
    CHECK(kerf_bezier_eval_many(&b, 4, ts, out.data(), &rep) == KERF_ERR_NONFINITE);
    CHECK(rep.index == 2);
    double q[] = { NaN, 0 };
    CHECK(kerf_bezier_nearest(&b, q, nullptr, out.data(), nullptr, &rep) == KERF_ERR_NONFINITE);
    const double sp[] = { 0, 0, 1, 1, 2, 0 };
    double kn[] = { 0, 0, 0, NaN, 1, 1 };
    kerf_bspline s{ 2, 2, 3, sp, nullptr, 6, kn, 0 };
    CHECK(kerf_bspline_eval(&s, 0.5, out.data(), &rep) == KERF_ERR_NONFINITE);
    CHECK(rep.index == 3);
    double A[] = { 1, 0, 0, NaN }, B[] = { 1, 1 };
    CHECK(kerf_lsq_solve(2, 2, A, 1, B, 0, nullptr, nullptr, nullptr, out.data(), &rep) ==
          KERF_ERR_NONFINITE);
    CHECK(rep.index == 3);
    double co[] = { 1, NaN, -1 };
    size_t count = 77;
    CHECK(kerf_bernstein_roots(2, co, 1e-12, out.data(), 4, &count, &rep) == KERF_ERR_NONFINITE);
    CHECK(count == 77);
    CHECK(untouched(out));
}

TEST_CASE("zero and negative weights", "[badinput]")
{
    std::vector<double> out(64, SENT);
    kerf_report rep = KERF_REPORT_INIT;
    const double pts[] = { 0, 0, 1, 1, 2, 0 };
    for (double bad : { 0.0, -1.0, -0.0 }) {
        double w[] = { 1, bad, 1 };
        kerf_bezier b{ 2, 2, pts, w };
        CHECK(kerf_bezier_eval(&b, 0.5, out.data(), &rep) == KERF_ERR_WEIGHT);
        CHECK(rep.index == 1);
        CHECK(kerf_bezier_split(&b, 0.5, out.data(), out.data() + 8, out.data() + 16,
                                out.data() + 24, &rep) == KERF_ERR_WEIGHT);
        double sw[] = { 1, 1, bad };
        const double kn[] = { 0, 0, 0, 1, 1, 1 };
        kerf_bspline s{ 2, 2, 3, pts, sw, 6, kn, 0 };
        CHECK(kerf_bspline_eval(&s, 0.5, out.data(), &rep) == KERF_ERR_WEIGHT);
        CHECK(rep.index == 2);
    }
    CHECK(untouched(out));
}

TEST_CASE("non-monotone knots and excessive multiplicity", "[badinput]")
{
    std::vector<double> out(64, SENT);
    kerf_report rep = KERF_REPORT_INIT;
    const double pts[] = { 0, 0, 1, 1, 2, 0, 3, 1 };
    const double kn[] = { 0, 0, 0, 2, 1, 1, 1 };
    kerf_bspline s{ 2, 2, 4, pts, nullptr, 7, kn, 0 };
    CHECK(kerf_bspline_eval(&s, 0.5, out.data(), &rep) == KERF_ERR_KNOTS);
    CHECK(rep.index == 4);
    CHECK(std::strstr(rep.message, "knot 4") != nullptr);
    const double triple[] = { 0, 0, 0, 1, 1, 1, 2, 2, 2 }; // interior multiplicity 3 > p = 2
    const double pts6[] = { 0, 0, 1, 1, 2, 0, 3, 1, 4, 0, 5, 1 };
    kerf_bspline s3{ 2, 2, 6, pts6, nullptr, 9, triple, 0 };
    CHECK(kerf_bspline_eval(&s3, 0.5, out.data(), &rep) == KERF_ERR_KNOTS);
    const double flat[] = { 1, 1, 1, 1, 1, 1, 1 };
    kerf_bspline se{ 2, 2, 4, pts, nullptr, 7, flat, 0 };
    CHECK(kerf_bspline_eval(&se, 1, out.data(), &rep) == KERF_ERR_KNOTS);
    // insertion beyond the degree
    const double kn2[] = { 0, 0, 0, 0.5, 1, 1, 1 };
    kerf_bspline ok{ 2, 2, 4, pts, nullptr, 7, kn2, 0 };
    CHECK(kerf_bspline_insert_knot(&ok, 0.5, 2, out.data(), nullptr, out.data() + 32, &rep) ==
          KERF_ERR_KNOTS);
    CHECK(untouched(out));
}

TEST_CASE("parameters outside the domain", "[badinput]")
{
    std::vector<double> out(64, SENT);
    kerf_report rep = KERF_REPORT_INIT;
    const double pts[] = { 0, 0, 1, 1, 2, 0, 3, 1 };
    kerf_bezier b{ 3, 2, pts, nullptr };
    CHECK(kerf_bezier_eval(&b, 1.0000001, out.data(), &rep) == KERF_ERR_DOMAIN);
    CHECK(kerf_bezier_eval(&b, -1e-300, out.data(), &rep) == KERF_ERR_DOMAIN);
    double ts[] = { 0, 0.5, 2 };
    CHECK(kerf_bezier_eval_many(&b, 3, ts, out.data(), &rep) == KERF_ERR_DOMAIN);
    CHECK(rep.index == 2);
    CHECK(kerf_bezier_subsegment(&b, 0.6, 0.4, out.data(), nullptr, &rep) == KERF_ERR_DOMAIN);
    CHECK(kerf_bezier_length(&b, 0, 1.5, 1e-9, out.data(), &rep) == KERF_ERR_DOMAIN);
    const double kn[] = { 0, 0, 0, 0.5, 1, 1, 1 };
    kerf_bspline s{ 2, 2, 4, pts, nullptr, 7, kn, 0 };
    CHECK(kerf_bspline_eval(&s, 1.5, out.data(), &rep) == KERF_ERR_DOMAIN);
    CHECK(kerf_bspline_insert_knot(&s, -0.5, 1, out.data(), nullptr, out.data() + 32, &rep) ==
          KERF_ERR_DOMAIN);
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_beziers(1, &b, 0, nullptr, &c, nullptr) == KERF_OK);
    kerf_bezier seg;
    CHECK(kerf_curve_segment(c, 1, &seg, nullptr, nullptr, &rep) == KERF_ERR_DOMAIN);
    kerf_curve_free(c);
    CHECK(untouched(out));
}

TEST_CASE("tolerances and report versions", "[badinput]")
{
    const double pts[] = { 0, 0, 1, 1 };
    kerf_bezier b{ 1, 2, pts, nullptr };
    double len = SENT;
    kerf_report rep = KERF_REPORT_INIT;
    CHECK(kerf_bezier_length(&b, 0, 1, 0.0, &len, &rep) == KERF_ERR_INVALID);
    CHECK(kerf_bezier_length(&b, 0, 1, -1.0, &len, &rep) == KERF_ERR_INVALID);
    CHECK(kerf_bezier_length(&b, 0, 1, NaN, &len, &rep) == KERF_ERR_INVALID);
    CHECK(len == SENT);
    kerf_report bad;
    std::memset(&bad, 0, sizeof bad);
    CHECK(kerf_bezier_length(&b, 0, 1, 1e-9, &len, &bad) == KERF_ERR_VERSION);
    CHECK(kerf_report_init(&bad, 99) == KERF_ERR_VERSION);
    CHECK(kerf_report_init(nullptr, KERF_REPORT_VERSION) == KERF_ERR_NULL);
    kerf_newton_options o = KERF_NEWTON_OPTIONS_INIT;
    o.version = 0;
    double x;
    CHECK(kerf_newton_solve1([](void *, double v, double *f, double *df) { *f = v; *df = 1; return 0; },
                             nullptr, -1, 1, 0.5, &o, &x, &rep) == KERF_ERR_VERSION);
}

TEST_CASE("numbers beyond the range contract are refused, not iterated on", "[badinput]")
{
    // a line to (1e200, 1e200): its speed squared overflowed and the arc
    // length bisected every interval to depth 40 (2^40 calls, a hang)
    std::vector<double> out(16, SENT);
    kerf_report rep = KERF_REPORT_INIT;
    const double far[] = { 0, 0, 1e200, 1e200 };
    const double edge[] = { 0, 0, KERF_COORD_MAX, 0, KERF_COORD_MAX, KERF_COORD_MAX }, unit[] = { 0, 0, 1, 0, 1, 1 };
    kerf_bezier bf{ 1, 2, far, nullptr }, be{ 2, 2, edge, nullptr }, bu{ 2, 2, unit, nullptr };
    double len = SENT;
    CHECK(kerf_bezier_length(&bf, 0, 1, 1e-3, &len, &rep) == KERF_ERR_RANGE);
    CHECK(rep.index == 1);
    CHECK(std::strstr(rep.message, "control point 1") != nullptr);
    CHECK(len == SENT);
    CHECK(kerf_bezier_eval(&bf, 0.5, out.data(), &rep) == KERF_ERR_RANGE);
    CHECK(untouched(out));
    // at the edge of the range: accepted, and a tolerance far below what
    // the length's rounding resolves stops at the bisection count
    double unit_len = 0.0;
    CHECK(kerf_bezier_length(&be, 0, 1, 1e-300, &len, &rep) == KERF_WARN_TOLERANCE);
    REQUIRE(kerf_bezier_length(&bu, 0, 1, 1e-14, &unit_len, nullptr) == KERF_OK);
    CHECK(len == Approx(unit_len * KERF_COORD_MAX).epsilon(1e-12));
    // weights: the homogeneous products stay finite within [1e-10, 1e10]
    const double arc[] = { 1, 0, 1, 1, 0, 1 };
    const double w_small[] = { 1, 1e-12, 1 }, w_big[] = { 1, 1e12, 1 }, w_edge[] = { 1, 1e-10, 1 };
    kerf_bezier ws{ 2, 2, arc, w_small }, wb{ 2, 2, arc, w_big }, we{ 2, 2, arc, w_edge };
    CHECK(kerf_bezier_eval(&ws, 0.5, out.data(), &rep) == KERF_ERR_RANGE);
    CHECK(kerf_bezier_eval(&wb, 0.5, out.data(), &rep) == KERF_ERR_RANGE);
    CHECK(rep.index == 1);
    CHECK(untouched(out));
    CHECK(kerf_bezier_eval(&we, 0.5, out.data(), &rep) == KERF_OK);
    // knots, and a B-spline's points
    const double pts[] = { 0, 0, 1, 1, 2, 0 }, knots_far[] = { 0, 0, 1e60, 2e60, 2e60 };
    const double knots[] = { 0, 0, 0.5, 1, 1 };
    kerf_bspline kf{ 1, 2, 3, pts, nullptr, 5, knots_far, 0 };
    CHECK(kerf_bspline_eval(&kf, 0.5, out.data(), &rep) == KERF_ERR_RANGE);
    CHECK(std::strstr(rep.message, "knot 2") != nullptr);
    const double pts_far[] = { 0, 0, 1, 1e51, 2, 0 };
    kerf_bspline pf{ 1, 2, 3, pts_far, nullptr, 5, knots, 0 };
    CHECK(kerf_bspline_eval(&pf, 0.5, out.data(), &rep) == KERF_ERR_RANGE);
    CHECK(rep.index == 1);
    // distances and tolerances of an offset
    const double seg[] = { 0, 0, 1, 0 };
    kerf_bezier s{ 1, 2, seg, nullptr };
    kerf_curve *c = nullptr, *o = nullptr;
    REQUIRE(kerf_curve_from_beziers(1, &s, 0, nullptr, &c, nullptr) == KERF_OK);
    CHECK(kerf_curve_offset(c, 1e60, 1e-3, nullptr, nullptr, &o, &rep) == KERF_ERR_RANGE);
    CHECK(rep.argument == 2);
    CHECK(kerf_curve_offset(c, 0.1, 1e60, nullptr, nullptr, &o, &rep) == KERF_ERR_RANGE);
    CHECK(rep.argument == 3);
    // an offset 7e38 away at tol 0.08: its coordinates' rounding is 1e22
    // (the driver ran to its segment limit, 10 s under the fuzzer)
    CHECK(kerf_curve_offset(c, -6.8e38, 0.08, nullptr, nullptr, &o, &rep) == KERF_ERR_RANGE);
    CHECK(std::strstr(rep.message, "double precision") != nullptr);
    CHECK(o == nullptr);
    kerf_curve_free(c);
}

TEST_CASE("status strings name every code", "[status]")
{
    for (kerf_status s : { KERF_OK, KERF_WARN_TOLERANCE, KERF_WARN_ILL_CONDITIONED, KERF_ERR_NULL,
                           KERF_ERR_INVALID, KERF_ERR_NONFINITE, KERF_ERR_DEGENERATE,
                           KERF_ERR_NO_CONVERGENCE, KERF_ERR_NOMEM, KERF_ERR_BUFFER, KERF_ERR_WEIGHT,
                           KERF_ERR_KNOTS, KERF_ERR_DOMAIN, KERF_ERR_VERSION, KERF_ERR_RANGE }) {
        const char *name = kerf_status_str(s);
        REQUIRE(name != nullptr);
        CHECK(std::strncmp(name, "KERF_", 5) == 0);
        CHECK(std::strstr(name, "UNKNOWN") == nullptr);
    }
    CHECK(std::strstr(kerf_status_str(-999), "UNKNOWN") != nullptr);
}
