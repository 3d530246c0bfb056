// Offset curves: exact cases, the parabola of seed 002, cusps, and every
// method against the independent checker on seeded random curves.
#include <catch2/catch.hpp>

#include "support.hpp"

#include <algorithm>
#include <memory>

using kt::arc;
using kt::Rng;

namespace {

struct CurvePtr {
    kerf_curve *c = nullptr;
    ~CurvePtr() { kerf_curve_free(c); }
};

kerf_curve *chain(const std::vector<kt::Seg> &segs, bool closed = false)
{
    std::vector<kerf_bezier> v;
    for (const kt::Seg &s : segs) v.push_back(s.view());
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_beziers(v.size(), v.data(), closed, nullptr, &c, nullptr) == KERF_OK);
    return c;
}

struct Result {
    kerf_status st;
    size_t segments;
    double driver, independent;
};

Result offset(const kerf_curve *c, double d, double tol, int method)
{
    kerf_offset_options o = KERF_OFFSET_OPTIONS_INIT;
    o.method = method;
    kerf_report rep = KERF_REPORT_INIT;
    CurvePtr out;
    Result r;
    r.st = kerf_curve_offset(c, d, tol, &o, nullptr, &out.c, &rep);
    if (r.st < 0) {
        INFO(rep.message);
        REQUIRE(r.st >= 0);
    }
    r.segments = kerf_curve_segment_count(out.c);
    r.driver = rep.residual;
    REQUIRE(kerf_curve_offset_error(c, d, out.c, 100, &r.independent, nullptr) == KERF_OK);
    return r;
}

} // namespace

TEST_CASE("method names round-trip", "[offset]")
{
    for (int m = 0; m < KERF_OFFSET_METHOD_COUNT; ++m)
        CHECK(kerf_offset_method_from_name(kerf_offset_method_name(m)) == m);
    CHECK(kerf_offset_method_from_name("nonsense") == -1);
    CHECK(kerf_offset_method_name(99) == nullptr);
}

TEST_CASE("offsets of circular arcs are exact arcs", "[offset][oracle]")
{
    for (double d : { -0.7, -0.2, 0.3, 2.0 }) {
        for (int ccw = 0; ccw < 2; ++ccw) {
            // a clockwise arc offset past its centre (R - d < 0) inverts: that
            // is trimming's business, and the checker's distance to the arc
            // is then not |d|
            if (!ccw && d >= 1.5) continue;
            kt::Seg a = ccw ? arc(1, 2, 1.5, 0.2, 2.2) : arc(1, 2, 1.5, 2.2, 0.2);
            CurvePtr c;
            c.c = chain({ a });
            // exact-capable methods: one segment, rounding-level error
            for (int m : { KERF_OFFSET_EXACT, KERF_OFFSET_AUTO, KERF_OFFSET_TILLER_HANSON, KERF_OFFSET_PNC_RATIONAL }) {
                INFO("d = " << d << " ccw " << ccw << " method " << kerf_offset_method_name(m));
                Result r = offset(c.c, d, 1e-9, m);
                CHECK(r.st == KERF_OK);
                CHECK(r.segments == 1);
                CHECK(r.independent < 1e-12);
            }
            // the offset radius: R + d for counter-clockwise, R - d for clockwise
            kerf_frame f;
            REQUIRE(kerf_curve_offset_frame(c.c, d, 0.5, &f, nullptr) == KERF_OK);
            double R = ccw ? 1.5 + d : 1.5 - d;
            CHECK(std::hypot(f.point[0] - 1, f.point[1] - 2) == Approx(std::fabs(R)).epsilon(1e-14));
            CHECK(std::fabs(f.curvature) == Approx(1 / std::fabs(R)).epsilon(1e-12));
        }
    }
}

TEST_CASE("offsets of straight segments are exact", "[offset][oracle]")
{
    kt::Seg line, cubic_line;
    line.degree = 1;
    line.pts = { 0, 0, 3, 4 };
    cubic_line.degree = 3;
    cubic_line.pts = { 0, 0, 0.5, 0.5, 2.5, 2.5, 3, 3 }; // non-uniform speed
    for (const kt::Seg &s : { line, cubic_line }) {
        CurvePtr c;
        c.c = chain({ s });
        for (int m : { KERF_OFFSET_EXACT, KERF_OFFSET_AUTO, KERF_OFFSET_TILLER_HANSON }) {
            Result r = offset(c.c, 0.25, 1e-9, m);
            CHECK(r.segments == 1);
            CHECK(r.independent < 1e-13);
        }
    }
    // the exact method refuses what it cannot represent
    kt::Seg cubic;
    cubic.degree = 3;
    cubic.pts = { 0, 0, 1, 1, 2, -1, 3, 0 };
    CurvePtr c;
    c.c = chain({ cubic });
    kerf_offset_options o = KERF_OFFSET_OPTIONS_INIT;
    o.method = KERF_OFFSET_EXACT;
    kerf_curve *out = reinterpret_cast<kerf_curve *>(&o);
    kerf_report rep = KERF_REPORT_INIT;
    CHECK(kerf_curve_offset(c.c, 0.1, 1e-6, &o, nullptr, &out, &rep) == KERF_ERR_INVALID);
    CHECK(out == nullptr);
    CHECK(std::string(rep.message).find("neither a line nor a circular arc") != std::string::npos);
}

// The parabola r(t) = (t, t^2), t in [-1, 1], as a quadratic Bezier.
static kt::Seg parabola()
{
    kt::Seg s;
    s.degree = 2;
    s.pts = { -1, 1, 0, -1, 1, 1 };
    return s;
}

TEST_CASE("parabola of seed 002 at d = -0.3 and 0.3 meets 1e-6 with every method", "[offset][oracle]")
{
    CurvePtr c;
    c.c = chain({ parabola() });
    for (double d : { -0.3, 0.3 })
        for (int m = 0; m < KERF_OFFSET_METHOD_COUNT; ++m) {
            if (m == KERF_OFFSET_EXACT) continue;
            INFO("d = " << d << " method " << kerf_offset_method_name(m));
            Result r = offset(c.c, d, 1e-6, m);
            CHECK(r.st == KERF_OK);
            CHECK(r.independent <= 1e-6 * 1.02);
            CHECK(r.driver <= 1e-6);
        }
}

TEST_CASE("parabola curvature range and critical distance", "[offset][oracle]")
{
    CurvePtr c;
    c.c = chain({ parabola() });
    double kmin, kmax, tmin, tmax, dpos, dneg;
    REQUIRE(kerf_curve_curvature_range(c.c, &kmin, &tmin, &kmax, &tmax, &dpos, &dneg, nullptr) == KERF_OK);
    // kappa(t) = 2 / (1 + 4 t^2)^(3/2): max 2 at the vertex (chain parameter 0.5), min at the ends
    CHECK(kmax == Approx(2.0).epsilon(1e-12));
    CHECK(tmax == Approx(0.5).margin(1e-9));
    CHECK(kmin == Approx(2.0 / std::pow(5.0, 1.5)).epsilon(1e-12));
    CHECK(dneg == Approx(-0.5).epsilon(1e-12));
    CHECK(std::isinf(dpos));
}

TEST_CASE("cusps of the parabola's offset at d = -0.8 split the offset", "[offset][oracle]")
{
    // kappa(t) = -1/d  =>  (1 + 4 t^2)^(3/2) = -2 d  =>  t = +-sqrt((4 d^2)^(1/3) - 1) / 2
    // (seed 002 prints sqrt(3 sqrt(4 d^2) - 1) / 2: the cube root is garbled)
    double d = -0.8, tc = std::sqrt(std::cbrt(4 * d * d) - 1) / 2;
    CurvePtr c;
    c.c = chain({ parabola() });
    double cusps[4];
    int32_t kinds[4];
    size_t n = 0;
    REQUIRE(kerf_curve_offset_cusps(c.c, d, cusps, kinds, 4, &n, nullptr) == KERF_OK);
    REQUIRE(n == 2);
    CHECK(kinds[0] == KERF_CUSP_ORDINARY);
    CHECK(kinds[1] == KERF_CUSP_ORDINARY);
    // at d = -1/2 the vertex (k' = 0, k = 2) is an extraordinary point
    {
        double c2[4];
        int32_t k2[4];
        size_t n2 = 0;
        REQUIRE(kerf_curve_offset_cusps(c.c, -0.5, c2, k2, 4, &n2, nullptr) == KERF_OK);
        REQUIRE(n2 == 1);
        CHECK(c2[0] == Approx(0.5).margin(1e-6));
        CHECK(k2[0] == KERF_CUSP_EXTRAORDINARY);
    }
    // chain parameter u = (t + 1) / 2
    CHECK(cusps[0] == Approx((1 - tc) / 2).margin(1e-12));
    CHECK(cusps[1] == Approx((1 + tc) / 2).margin(1e-12));
    // no cusps on the other side or before the critical distance
    REQUIRE(kerf_curve_offset_cusps(c.c, 0.8, cusps, nullptr, 4, &n, nullptr) == KERF_OK);
    CHECK(n == 0);
    REQUIRE(kerf_curve_offset_cusps(c.c, -0.45, cusps, nullptr, 4, &n, nullptr) == KERF_OK);
    CHECK(n == 0);
    // the offset breaks exactly at the cusps, and every piece meets tol locally
    kerf_offset_options o = KERF_OFFSET_OPTIONS_INIT;
    CurvePtr out;
    kerf_report rep = KERF_REPORT_INIT;
    REQUIRE(kerf_curve_offset(c.c, d, 1e-6, &o, nullptr, &out.c, &rep) == KERF_OK);
    std::vector<double> breaks;
    for (size_t i = 0; i < kerf_curve_segment_count(out.c); ++i) {
        kerf_bezier s;
        double a, b;
        REQUIRE(kerf_curve_segment(out.c, i, &s, &a, &b, nullptr) == KERF_OK);
        breaks.push_back(a);
        // each output point is within tol of the exact offset near its parameter range
        kt::Seg para = parabola();
        kerf_bezier p = para.view();
        for (int j = 0; j <= 20; ++j) {
            double q[2], best = 1e300, prev[2] = { 0, 0 };
            bool have_prev = false;
            REQUIRE(kerf_bezier_eval(&s, j / 20.0, q, nullptr) == KERF_OK);
            // distance to a dense polyline of the exact offset around [a, b]
            for (int k = 0; k <= 4000; ++k) {
                double t = std::min(1.0, std::max(0.0, a + (b - a) * (k / 4000.0 * 1.2 - 0.1)));
                kerf_frame f;
                if (kerf_bezier_frame(&p, t, &f, nullptr) != KERF_OK) continue;
                double op[2] = { f.point[0] + d * f.normal[0], f.point[1] + d * f.normal[1] };
                if (have_prev) {
                    double ex = op[0] - prev[0], ey = op[1] - prev[1], L2 = ex * ex + ey * ey;
                    double w = L2 > 0 ? ((q[0] - prev[0]) * ex + (q[1] - prev[1]) * ey) / L2 : 0;
                    w = std::min(1.0, std::max(0.0, w));
                    best = std::min(best, std::hypot(q[0] - prev[0] - w * ex, q[1] - prev[1] - w * ey));
                }
                prev[0] = op[0];
                prev[1] = op[1];
                have_prev = true;
            }
            INFO("segment [" << a << ", " << b << "] u = " << j / 20.0);
            CHECK(best < 1e-6 * 1.05 + 1e-8); // + the dense polyline's chord error
        }
    }
    auto has = [&](double t) {
        for (double x : breaks)
            if (std::fabs(x - t) < 1e-12) return true;
        return false;
    };
    CHECK(has((1 - tc) / 2));
    CHECK(has((1 + tc) / 2));
}

// Random curves without loops: x increases along the control polygon.
static std::vector<kt::Seg> random_chain(Rng &r, size_t degree, size_t count)
{
    std::vector<kt::Seg> segs;
    double x = 0, y = r.uniform(-1, 1);
    for (size_t k = 0; k < count; ++k) {
        kt::Seg s;
        s.degree = degree;
        for (size_t i = 0; i <= degree; ++i) {
            if (i == 0 && k > 0) {
                s.pts.push_back(segs.back().pts[2 * degree]);
                s.pts.push_back(segs.back().pts[2 * degree + 1]);
                continue;
            }
            if (i > 0) x += r.uniform(0.5, 1.5);
            y = r.uniform(-1, 1);
            s.pts.push_back(x);
            s.pts.push_back(y);
        }
        segs.push_back(s);
    }
    return segs;
}

/* A random one-segment cubic (even trials) or quartic, its size (bounding-box
 * diagonal) and an offset distance of `frac` of it, kept below half the
 * critical distance on its side (no cusps); negative on every third trial. */
struct RandomCase {
    CurvePtr c;
    size_t degree;
    double size, d;
};

static void random_case(Rng &r, int trial, double frac, RandomCase &rc)
{
    rc.degree = trial % 2 ? 4 : 3;
    rc.c.c = chain(random_chain(r, rc.degree, 1));
    double kmin, kmax, dpos, dneg, lo[2], hi[2];
    kerf_bezier s0;
    REQUIRE(kerf_curve_segment(rc.c.c, 0, &s0, nullptr, nullptr, nullptr) == KERF_OK);
    REQUIRE(kerf_bezier_bbox(&s0, lo, hi, nullptr) == KERF_OK);
    rc.size = std::hypot(hi[0] - lo[0], hi[1] - lo[1]);
    REQUIRE(kerf_curve_curvature_range(rc.c.c, &kmin, nullptr, &kmax, nullptr, &dpos, &dneg, nullptr) == KERF_OK);
    rc.d = (trial % 3 == 0 ? -1 : 1) * std::min(frac * rc.size, 0.5 * std::min(dpos, -dneg));
}

TEST_CASE("the driver's reported error is the independent checker's (both directions)", "[offset][property]")
{
    // The driver bounds the exact -> output direction by the forward measure
    // when the foot points cover the piece (docs/algorithms/offset-curves.md);
    // the independent checker measures both directions densely with global
    // nearest points.  The driver must not report less than it finds.
    Rng r(43);
    int compared = 0;
    for (int trial = 0; trial < 12; ++trial) {
        RandomCase rc;
        random_case(r, trial, 0.1, rc);
        const kerf_curve *cv = rc.c.c;
        double size = rc.size, d = rc.d;
        for (double rel : { 1e-2, 1e-4, 1e-6 })
            for (int m : { KERF_OFFSET_AUTO, KERF_OFFSET_PNC_CUBIC, KERF_OFFSET_HOSCHEK_RATIONAL, KERF_OFFSET_KLASS,
                           KERF_OFFSET_HOSCHEK_QUINTIC, KERF_OFFSET_PNC_RATIONAL }) {
                double tol = rel * size;
                INFO("trial " << trial << " d " << d << " tol " << tol << " method " << kerf_offset_method_name(m));
                Result res = offset(cv, d, tol, m);
                REQUIRE(res.st == KERF_OK);
                CHECK(res.independent <= 1.02 * res.driver + 1e-3 * tol);
                ++compared;
            }
    }
    CHECK(compared == 12 * 3 * 6);
}

TEST_CASE("every method meets its tolerance on random cubics and quartics (independent check)",
          "[offset][property]")
{
    Rng r(41);
    for (int trial = 0; trial < 4; ++trial) {
        RandomCase rc;
        random_case(r, trial, 0.05, rc);
        const kerf_curve *cv = rc.c.c;
        size_t degree = rc.degree;
        double size = rc.size, d = rc.d;
        for (double rel : { 1e-3, 1e-6 })
            for (int m = 0; m < KERF_OFFSET_METHOD_COUNT; ++m) {
                if (m == KERF_OFFSET_EXACT) continue;
                double tol = rel * size;
                INFO("trial " << trial << " degree " << degree << " d " << d << " tol " << tol << " method "
                              << kerf_offset_method_name(m));
                Result res = offset(cv, d, tol, m);
                CHECK(res.st == KERF_OK);
                CHECK(res.independent <= tol);
            }
    }
}

TEST_CASE("the measure refines every competitive peak (a case where the worst sample was not on the worst arch)",
          "[offset]")
{
    // trial 8 of the property test above under seed 46: the rational cubic's
    // error has two arches of nearly equal height; refining only the worst
    // sample reported 0.841 tol where the checker measures 0.867 tol
    Rng r(43, 46);
    RandomCase rc;
    for (int trial = 0; trial <= 8; ++trial) {
        kerf_curve_free(rc.c.c); // each case replaces the one before
        rc.c.c = nullptr;
        random_case(r, trial, 0.1, rc);
    }
    double tol = 1e-4 * rc.size;
    for (int m : { KERF_OFFSET_AUTO, KERF_OFFSET_HOSCHEK_RATIONAL }) {
        INFO("method " << kerf_offset_method_name(m));
        Result res = offset(rc.c.c, rc.d, tol, m);
        REQUIRE(res.st == KERF_OK);
        CHECK(res.independent > 0.85 * tol); // the case itself: near tol
        CHECK(res.independent <= 1.02 * res.driver + 1e-3 * tol);
    }
}


TEST_CASE("cubics with coincident control points are offset with their limit tangents", "[offset][oracle]")
{
    // P0 = P1, P2 = P3 and P0 = P1 = P2: smooth curves whose r' vanishes at
    // an end (KERF_ERR_DEGENERATE before); checked by dense sampling both
    // ways: the offset's points at |d| from the cubic, the exact offset's
    // points (inside the segment, where r' != 0) on the offset
    const std::vector<std::vector<double>> cases = {
        { 0, 0, 0, 0, 10, 5, 10, 0 }, { 0, 0, 3, 5, 10, 0, 10, 0 }, { 0, 0, 0, 0, 0, 0, 10, 0 } };
    const double tol = 1e-5;
    for (const auto &pts : cases)
        for (double d : { 0.5, -0.5 }) {
            kt::Seg s;
            s.degree = 3;
            s.pts = pts;
            CurvePtr c, out;
            c.c = chain({ s });
            kerf_report rep = KERF_REPORT_INIT;
            kerf_status st = kerf_curve_offset(c.c, d, tol, nullptr, nullptr, &out.c, &rep);
            INFO("d " << d << " P1 " << pts[2] << "," << pts[3] << ": " << rep.message);
            REQUIRE(st >= 0);
            double worst = 0.0, back = 0.0;
            for (size_t i = 0; i < kerf_curve_segment_count(out.c); ++i) {
                kerf_bezier o;
                kerf_curve_segment(out.c, i, &o, nullptr, nullptr, nullptr);
                for (int k = 0; k <= 64; ++k) {
                    double q[2];
                    REQUIRE(kerf_bezier_eval(&o, k / 64.0, q, nullptr) == KERF_OK);
                    worst = std::max(worst, std::fabs(kt::curve_distance(c.c, q) - std::fabs(d)));
                }
            }
            kerf_bezier in = s.view();
            for (int k = 1; k < 2000; ++k) {
                kerf_frame f;
                REQUIRE(kerf_bezier_frame(&in, k / 2000.0, &f, nullptr) == KERF_OK);
                double q[2] = { f.point[0] + d * f.normal[0], f.point[1] + d * f.normal[1] };
                if (1.0 + d * f.curvature <= 0.0) continue; // past a cusp: not on a regular offset
                back = std::max(back, kt::curve_distance(out.c, q));
            }
            CHECK(worst <= 1.01 * tol);
            CHECK(back <= 1.01 * tol);
            // the frame at the degenerate end is the limit one
            kerf_frame f0, f1;
            double t = pts[2] == pts[0] && pts[3] == pts[1] ? 0.0 : 1.0;
            REQUIRE(kerf_bezier_frame(&in, t, &f0, nullptr) == KERF_OK);
            REQUIRE(kerf_bezier_frame(&in, t == 0.0 ? 1e-7 : 1.0 - 1e-7, &f1, nullptr) == KERF_OK);
            CHECK(f0.speed == 0.0);
            CHECK(std::hypot(f0.tangent[0] - f1.tangent[0], f0.tangent[1] - f1.tangent[1]) < 1e-5);
        }
}

namespace {

// The auto driver's output and work on twelve fixed random cubics and
// quartics (the generator's fixed seed, whatever KERF_TEST_SEED says), per
// tolerance: segments, control points, fits.
struct DriverWork {
    size_t segments = 0, control_points = 0;
    int64_t fits = 0;
};

DriverWork driver_work(double rel, int method = KERF_OFFSET_AUTO)
{
    Rng r(53, 20261214);
    DriverWork w;
    for (int trial = 0; trial < 12; ++trial) {
        RandomCase rc;
        random_case(r, trial, 0.1, rc);
        double d = trial % 4 == 3 ? 3.0 * rc.d : rc.d; // every fourth one past its cusps
        kerf_offset_options o = KERF_OFFSET_OPTIONS_INIT;
        o.method = method;
        kerf_report rep = KERF_REPORT_INIT;
        CurvePtr out;
        REQUIRE(kerf_curve_offset(rc.c.c, d, rel * rc.size, &o, nullptr, &out.c, &rep) == KERF_OK);
        size_t n = kerf_curve_segment_count(out.c);
        w.segments += n;
        for (size_t i = 0; i < n; ++i) {
            kerf_bezier s;
            REQUIRE(kerf_curve_segment(out.c, i, &s, nullptr, nullptr, nullptr) == KERF_OK);
            w.control_points += s.degree + 1;
        }
        w.fits += rep.iterations;
    }
    return w;
}

} // namespace

TEST_CASE("the driver's output size and work on fixed cubics are as recorded (pins its tuned constants)",
          "[offset][regression]")
{
    // Not a correctness test (the property tests check the tolerance): the
    // figures each of the driver's constants (KERF_OFF_AIM, _GROW, _TAIL,
    // _PLAN_*, _BRACKET, ...) steers.  Moving one by a factor of two changes
    // them (tools/constants/pin.py, docs/constants.md); a change of the
    // driver that moves them on purpose records the new figures here with
    // the benchmark's (tools/bench/bench_offset.py) before and after.
    struct Row {
        double rel;
        size_t segments, control_points;
        int64_t fits;
    };
    const Row rows[] = { { 1e-2, 22, 88, 58 },
                         { 1e-3, 25, 100, 68 },
                         { 1e-4, 35, 140, 194 },
                         { 1e-5, 51, 204, 410 },
                         { 1e-6, 70, 280, 532 } };
    for (const Row &row : rows) {
        DriverWork w = driver_work(row.rel);
        INFO("tol " << row.rel << " x size: " << w.segments << " segments, " << w.control_points
                    << " control points, " << w.fits << " fits");
        CHECK(w.segments == row.segments);
        CHECK(w.control_points == row.control_points);
        CHECK(w.fits == row.fits);
    }
}

TEST_CASE("each method's output size and work on fixed cubics are as recorded (pins the constants of the "
          "retries and the methods)",
          "[offset][regression]")
{
    // As the test before, for each method the driver runs (auto aside):
    // the retries after a failed certificate (KERF_OFF_RETRIES, _SHRINK),
    // the growth where a fit fails (_GROW), the quintic's search
    // (_NM_ITERS), the spline fit's passes and spans (_PARAM_PASSES_FIT,
    // _FIT_PER_SPAN, _FIT_MAX_SPANS) steer these figures.
    struct Row {
        int method;
        double rel;
        size_t segments, control_points;
        int64_t fits;
    };
    const Row rows[] = {
        { KERF_OFFSET_TILLER_HANSON, 1e-3, 47, 218, 233 },
        { KERF_OFFSET_TILLER_HANSON, 1e-6, 5507, 26793, 71493 },
        { KERF_OFFSET_KLASS, 1e-3, 32, 128, 115 },
        { KERF_OFFSET_KLASS, 1e-6, 84, 336, 269 },
        { KERF_OFFSET_HOSCHEK_CUBIC, 1e-3, 37, 148, 112 },
        { KERF_OFFSET_HOSCHEK_CUBIC, 1e-6, 230, 920, 604 },
        { KERF_OFFSET_HOSCHEK_QUINTIC, 1e-3, 36, 216, 117 },
        { KERF_OFFSET_HOSCHEK_QUINTIC, 1e-6, 105, 630, 355 },
        { KERF_OFFSET_HOSCHEK_RATIONAL, 1e-3, 23, 92, 54 },
        { KERF_OFFSET_HOSCHEK_RATIONAL, 1e-6, 71, 284, 279 },
        { KERF_OFFSET_FIT, 1e-3, 84, 336, 53 },
        { KERF_OFFSET_FIT, 1e-6, 598, 2392, 172 },
        { KERF_OFFSET_PNC_QUINTIC, 1e-3, 43, 258, 137 },
        { KERF_OFFSET_PNC_QUINTIC, 1e-6, 165, 990, 454 },
        { KERF_OFFSET_PNC_RATIONAL, 1e-3, 37, 222, 123 },
        { KERF_OFFSET_PNC_RATIONAL, 1e-6, 119, 714, 361 },
        { KERF_OFFSET_PNC_CUBIC, 1e-3, 31, 124, 91 },
        { KERF_OFFSET_PNC_CUBIC, 1e-6, 93, 372, 306 },
        { KERF_OFFSET_PNC_QUARTIC, 1e-3, 66, 330, 401 },
        { KERF_OFFSET_PNC_QUARTIC, 1e-6, 536, 2680, 1701 },
    };
    for (const Row &row : rows) {
        DriverWork w = driver_work(row.rel, row.method);
        INFO("method " << row.method << ", tol " << row.rel << " x size: " << w.segments << " segments, "
                       << w.control_points << " control points, " << w.fits << " fits");
        CHECK(w.segments == row.segments);
        CHECK(w.control_points == row.control_points);
        CHECK(w.fits == row.fits);
    }
}
