// The trimming's and the offset driver's thresholds at their boundaries:
// for each rule, the rule's own case just inside and just outside it (a
// factor of about 1.4 from the constant either way), so that moving the
// constant by a factor of two, or to 0, fails one of them
// (tools/constants/pin.py, docs/constants.md); and the cases of the rules
// that replaced tuned constants by derived ones (the distance test's
// rounding bound, the side test's rings, the order of the orientation
// check, exact winding numbers).  Some rules are tested on the internal step
// they steer (this program links the static library).  The oracles are
// closed forms -- the miter offset of a polygon (each edge's line moved by
// d, consecutive lines intersected) and its area, circles' radii -- and
// dense sampling against the input.
#include <catch2/catch.hpp>

#include "support.hpp"

// (a C99 header: its flexible array members are no C++)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
extern "C" {
#include "trim/trim_internal.h"
}
#pragma GCC diagnostic pop

#include <array>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {

using Poly = std::vector<std::array<double, 2>>;

struct Region {
    kerf_region *r = nullptr;
    ~Region() { kerf_region_free(r); }
};

// (Control points are assigned as std::vector<double>{...}: gcc 12 at -O3
// warns a false -Wnonnull where an initializer list is copied into an
// empty vector.)

// The closed chain of the segments segs.
kerf_curve *closed_curve(const std::vector<kt::Seg> &segs)
{
    std::vector<kerf_bezier> v;
    for (const kt::Seg &s : segs) v.push_back(s.view());
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_beziers(v.size(), v.data(), 1, nullptr, &c, nullptr) == KERF_OK);
    return c;
}

// The closed loop of the polygon p (line segments), unprocessed: as chaining
// hands it to untangle.
kerf_curve *polygon_loop(const Poly &p)
{
    std::vector<kt::Seg> segs;
    for (size_t i = 0; i < p.size(); ++i) {
        kt::Seg s;
        s.degree = 1;
        const auto &a = p[i], &b = p[(i + 1) % p.size()];
        s.pts = std::vector<double>{ a[0], a[1], b[0], b[1] };
        segs.push_back(s);
    }
    return closed_curve(segs);
}

// The closed polygon p as a region (one loop of line segments).
Region polygon_region(const Poly &p)
{
    kerf_curve *c = polygon_loop(p);
    Region R;
    const kerf_curve *cs[1] = { c };
    REQUIRE(kerf_region_from_curves(1, cs, 1e-9, nullptr, &R.r, nullptr) == KERF_OK);
    kerf_curve_free(c);
    return R;
}

Region miter_offset(const Region &in, double d, double tol, double fillet = 0.0)
{
    kerf_trim_options o = KERF_TRIM_OPTIONS_INIT;
    o.join = KERF_JOIN_MITER;
    o.miter_limit = 1e3;
    o.fillet = fillet;
    Region out;
    kerf_report rep = KERF_REPORT_INIT;
    kerf_status st = kerf_region_offset(in.r, d, tol, &o, nullptr, &out.r, &rep);
    INFO(rep.message);
    REQUIRE(st == KERF_OK);
    return out;
}

double shoelace(const Poly &p)
{
    double A = 0.0;
    for (size_t i = 0; i < p.size(); ++i) {
        const auto &a = p[i], &b = p[(i + 1) % p.size()];
        A += a[0] * b[1] - b[0] * a[1];
    }
    return 0.5 * A;
}

// The counter-clockwise polygon p grown by d with miter joins (every corner
// kept, no edge vanishing): the closed form.
Poly grown(const Poly &p, double d)
{
    size_t n = p.size();
    Poly q(n);
    for (size_t i = 0; i < n; ++i) {
        const auto &a = p[(i + n - 1) % n], &b = p[i], &c = p[(i + 1) % n];
        double u[2] = { b[0] - a[0], b[1] - a[1] }, v[2] = { c[0] - b[0], c[1] - b[1] };
        double lu = std::hypot(u[0], u[1]), lv = std::hypot(v[0], v[1]);
        // outward normals (counter-clockwise: the right of the direction)
        double nu[2] = { u[1] / lu, -u[0] / lu }, nv[2] = { v[1] / lv, -v[0] / lv };
        double s = 1.0 + nu[0] * nv[0] + nu[1] * nv[1];
        q[i] = { b[0] + d * (nu[0] + nv[0]) / s, b[1] + d * (nu[1] + nv[1]) / s };
    }
    return q;
}

double total_area(const kerf_region *r)
{
    double A = 0.0;
    for (size_t i = 0; i < kerf_region_loop_count(r); ++i) {
        double a = 0.0;
        REQUIRE(kerf_region_loop_area(r, i, &a, nullptr) == KERF_OK);
        A += a;
    }
    return A;
}

size_t segments(const kerf_region *r)
{
    size_t n = 0;
    for (size_t i = 0; i < kerf_region_loop_count(r); ++i) n += kerf_curve_segment_count(kerf_region_loop(r, i));
    return n;
}

} // namespace

TEST_CASE("trimming drops pieces shorter than 0.05 tol and keeps the input's edges from 0.07 tol up (KERF_TRIM_TINY)",
          "[trim][rules]")
{
    // A square with one edge drawn in three collinear parts, the middle one
    // l long: its offset keeps that part as a piece of its own unless it is
    // below KERF_TRIM_TINY tol, the specks trimming leaves where raw pieces
    // are cut (collapse_tiny, trim/chain.c).
    const double tol = 1e-3;
    for (double f : { 0.035, 0.07 }) {
        for (double d : { -0.5, 0.5 }) {
            double l = f * tol;
            Poly sq = { { 0, 0 }, { 5, 0 }, { 5 + l, 0 }, { 10, 0 }, { 10, 10 }, { 0, 10 } };
            Region in = polygon_region(sq);
            Region out = miter_offset(in, d, tol);
            INFO("l = " << f << " tol, d = " << d);
            REQUIRE(kerf_region_loop_count(out.r) == 1);
            // the square's offset: 4 sides (d < 0), or 4 sides and their 4
            // miter corners' two legs each (d > 0: the legs meet at the miter
            // tip), the bottom side in 3 parts or, collapsed, 2
            size_t sides = d < 0 ? 4 : 4 + 4 * 2;
            CHECK(segments(out.r) == sides + (f > 0.05 ? 2 : 1));
            Poly closed = { { 0, 0 }, { 10, 0 }, { 10, 10 }, { 0, 10 } };
            CHECK(std::fabs(total_area(out.r) - shoelace(grown(closed, d))) < 40.0 * tol);
        }
    }
}

TEST_CASE("a C whose grown ends meet within 0.035 tol closes into an annulus; ends 0.07 tol apart keep one loop "
          "(KERF_TRIM_PINCH)",
          "[trim][rules]")
{
    // A square ring cut open on its right side, the two arms ending in
    // right-angled tips facing each other g + 2 sqrt(2) d apart: grown by d
    // with miter joins the tips come g apart.  A loop whose joints come
    // within KERF_TRIM_PINCH tol is two loops touching there, split
    // (split_pinch, trim/untangle.c): the outer boundary and the hole.
    const double tol = 1e-3, d = 0.125;
    for (double f : { 0.035, 0.07 }) {
        double g = f * tol, h = 0.5 * (2.0 * std::sqrt(2.0) * d + g);
        Poly c = { { 0, 0 },  { 10, 0 },     { 10, 4 - h },  { 9, 5 - h },  { 8, 4 - h },  { 8, 2 },   { 2, 2 },
                   { 2, 8 },  { 8, 8 },      { 8, 6 + h },   { 9, 5 + h },  { 10, 6 + h }, { 10, 10 }, { 0, 10 } };
        Region in = polygon_region(c);
        Region out = miter_offset(in, d, tol);
        INFO("gap " << f << " tol");
        CHECK(kerf_region_loop_count(out.r) == (f < 0.05 ? 2u : 1u));
        // either way the area is the grown C's (the neck or the split adds
        // or takes g^2 at most)
        CHECK(std::fabs(total_area(out.r) - shoelace(grown(c, d))) < 80.0 * tol);
    }
}

size_t self_crossings(const kerf_curve *c)
{
    kerf_intersection x[16];
    size_t n = 0;
    REQUIRE(kerf_curve_self_intersect(c, 1e-12, nullptr, x, 16, &n, nullptr) == KERF_OK);
    return n;
}

TEST_CASE("a loop's self-crossing with a side within 4 tol is cut out; one with sides from 5.6 tol up is left "
          "(KERF_TRIM_TANGLE)",
          "[trim][rules]")
{
    // The square's bottom edge runs on past x = 5 + e/2, turns up and back
    // through itself: a kink whose small side, the loop (5 + e/2, 0), (5 + e,
    // 0), (5 + e, e), (5 + e/2, e), has a box diagonal of 1.118 e.  A loop
    // with a piece within KERF_TRIM_TANGLE tol is checked for crossings and
    // the small side of each within a box of that diagonal cut out
    // (kerf__trim_untangle, trim/untangle.c); e = 2.5 tol (0.7 of the
    // bound) and e = 5 tol (its piece 5 tol long, 1.25 of it).
    const double tol = 1e-3;
    for (double f : { 2.5, 5.0 }) {
        double e = f * tol;
        Poly p = { { 0, 0 }, { 5 + e, 0 }, { 5 + e, e }, { 5 + 0.5 * e, e }, { 5 + 0.5 * e, -e }, { 10, -e },
                   { 10, 10 }, { 0, 10 } };
        kerf_curve *c = polygon_loop(p);
        INFO("e = " << f << " tol");
        REQUIRE(self_crossings(c) == 1);
        REQUIRE(kerf__trim_untangle(&c, tol, nullptr) == KERF_OK);
        CHECK(self_crossings(c) == (f < 4.0 ? 0u : 1u));
        // what is cut is the kink's small side: the loop's area changes by
        // it (the kink turns counter-clockwise: e^2 / 2), to the square's (10 x
        // 10, e below the bottom's right half)
        double A = 0.0;
        REQUIRE(kerf_curve_area(c, &A, nullptr) == KERF_OK);
        double square = shoelace({ { 0, 0 }, { 5 + 0.5 * e, 0 }, { 5 + 0.5 * e, -e }, { 10, -e }, { 10, 10 }, { 0, 10 } });
        CHECK(std::fabs(A - (f < 4.0 ? square : square + 0.5 * e * e)) < 1e-12);
        kerf_curve_free(c);
    }
}

// A line piece of the given kind from a to b, pushed onto l.
void push_line(plist *l, int kind, double ax, double ay, double bx, double by)
{
    double pts[4] = { ax, ay, bx, by }, buf[PIECE_BUF];
    kerf_bezier b;
    b.degree = 1;
    b.dim = 2;
    b.points = pts;
    b.weights = nullptr;
    tpiece p;
    kerf__trim_from_bezier(&b, &p, buf);
    p.kind = kind;
    REQUIRE(kerf__trim_plist_push(l, &p) == 0);
}

TEST_CASE("a dead end from a cusp where the boundary goes on two ways is dropped up to 100 jtol long, not beyond "
          "(KERF_TRIM_SLIVER_MAX)",
          "[trim][rules]")
{
    // At a cusp (the origin) the kept evolute piece ends and the backward
    // branch goes on; a kept offset piece of length L runs from there to
    // nothing (its continuation was dropped): a sliver of the swallowtail,
    // removed when L is below KERF_TRIM_SLIVER_MAX jtol
    // (kerf__trim_drop_cusp_slivers, trim/chain.c), longer ones left to
    // the chaining.  L = 70 and 140 jtol.
    const double jtol = 1e-2;
    for (double f : { 70.0, 140.0 }) {
        plist kept = {};
        kept.alloc = nullptr;
        push_line(&kept, PIECE_EVOLUTE, 0, -1, 0, 0);
        push_line(&kept, PIECE_OFFSET, 0, 0, f * jtol, 0);
        push_line(&kept, PIECE_OFFSET, 0, 0, -1, 1);
        kerf__trim_drop_cusp_slivers(&kept, jtol);
        INFO("L = " << f << " jtol");
        CHECK(kept.count == (f < 100.0 ? 2u : 3u));
        bool sliver = false;
        for (size_t i = 0; i < kept.count; ++i) sliver |= kept.p[i].pts[2] == f * jtol;
        CHECK(sliver == (f > 100.0));
        kerf__trim_plist_free(&kept);
    }
}

TEST_CASE("a chain that runs into a dead end three pieces past a fork goes back and closes; the scan goes no "
          "further back than four (KERF_TRIM_SPUR_BACK)",
          "[trim][rules]")
{
    // Kept pieces: the unit square's four sides, and at its corner (1, 1) a
    // spur of three pieces ending at nothing (a sliver of a cap copy, where
    // strokes meet).  The chain from the bottom side takes the spur at the
    // fork (it comes first), finds the dead end, goes back to the fork --
    // within KERF_TRIM_SPUR_BACK pieces, on a chain longer than that -- and
    // closes the square along the other branch (build_loops, trim/chain.c).
    // A chain of five pieces with a spur of three: a smaller constant does
    // not reach the fork, a larger one does not look on a chain that short.
    const double tol = 1e-3;
    plist kept = {};
    kept.alloc = nullptr;
    push_line(&kept, PIECE_OFFSET, 0, 0, 1, 0);
    push_line(&kept, PIECE_OFFSET, 1, 0, 1, 1);
    push_line(&kept, PIECE_OFFSET, 1, 1, 1.2, 1.3);
    push_line(&kept, PIECE_OFFSET, 1.2, 1.3, 1.4, 1.5);
    push_line(&kept, PIECE_OFFSET, 1.4, 1.5, 1.5, 1.8);
    push_line(&kept, PIECE_OFFSET, 1, 1, 0, 1);
    push_line(&kept, PIECE_OFFSET, 0, 1, 0, 0);
    kerf_region *r = kerf__trim_region_new(nullptr, 1);
    REQUIRE(r);
    kerf__free(nullptr, r->loops); // build_loops gives the region its loops (as region_offset does)
    r->loops = nullptr;
    double sharpest = 0.5 * M_PI;
    REQUIRE(kerf__trim_build_loops(&kept, 10 * tol, tol, 0.0, 0, nullptr, r, &sharpest) == KERF_OK);
    size_t closed = 0, open = 0;
    double area = 0.0;
    for (size_t i = 0; i < r->count; ++i) {
        if (kerf_curve_is_closed(r->loops[i])) {
            ++closed;
            double a = 0.0;
            REQUIRE(kerf_curve_area(r->loops[i], &a, nullptr) == KERF_OK);
            area += a;
        } else {
            ++open;
        }
        INFO("loop " << i << ": " << kerf_curve_segment_count(r->loops[i]) << " segments");
    }
    CHECK(closed == 1);
    CHECK(std::fabs(area - 1.0) < 1e-12);
    CHECK(open <= 1); // the spur itself, chained on its own
    kerf_region_free(r);
    kerf__trim_plist_free(&kept);
}

TEST_CASE("kept pieces whose ends are 7 tol apart chain into a loop; 14 tol apart they do not (KERF_TRIM_JOIN)",
          "[trim][rules]")
{
    // The unit square's sides as kept pieces, the bottom one stopping g
    // short of the corner: trimming chains pieces whose ends come within
    // KERF_TRIM_JOIN tol (the gaps its cuts and fits leave, a few tol),
    // the way kerf_region_offset calls build_loops (trim/offset.c); a gap
    // wider than that is one of the input's (the loop stays open).
    const double tol = 1e-3;
    for (double f : { 7.0, 14.0 }) {
        double g = f * tol;
        plist kept = {};
        kept.alloc = nullptr;
        push_line(&kept, PIECE_OFFSET, 0, 0, 1 - g, 0);
        push_line(&kept, PIECE_OFFSET, 1, 0, 1, 1);
        push_line(&kept, PIECE_OFFSET, 1, 1, 0, 1);
        push_line(&kept, PIECE_OFFSET, 0, 1, 0, 0);
        kerf_region *r = kerf__trim_region_new(nullptr, 1);
        REQUIRE(r);
        kerf__free(nullptr, r->loops); // build_loops gives the region its loops
        r->loops = nullptr;
        double sharpest = 0.5 * M_PI;
        REQUIRE(kerf__trim_build_loops(&kept, KERF_TRIM_JOIN * tol, tol, 0.0, 0, nullptr, r, &sharpest) == KERF_OK);
        INFO("gap " << f << " tol");
        // one loop, or open chains (the bottom side alone, and the others)
        size_t closed = 0;
        for (size_t i = 0; i < r->count; ++i) closed += kerf_curve_is_closed(r->loops[i]) ? 1 : 0;
        CHECK(closed == (f < 10.0 ? 1u : 0u));
        CHECK(r->count == (f < 10.0 ? 1u : 2u));
        kerf_region_free(r);
        kerf__trim_plist_free(&kept);
    }
}

TEST_CASE("a corner trimming leaves is filleted from a turn of 1.4e-4 rad up, not at 0.7e-4 (KERF_TRIM_CORNER)",
          "[trim][fillet][rules]")
{
    // A square whose top side bends down by phi at its middle (a reflex
    // corner), grown by 0.5 with a fillet of radius 10: trimming cuts the
    // two offset sides where they cross, and the fillet rounds that corner
    // with an arc (a rational quadratic) unless the turn is below
    // KERF_TRIM_CORNER, where the arc would move the boundary by
    // rho phi^2 / 8 (1.2e-8 at 1e-4) and only add a piece
    // (kerf__trim_fillet_corner, trim/fillet.c).
    const double tol = 1e-3, rho = 10.0;
    for (double phi : { 0.7e-4, 1.4e-4 }) {
        double h = 5.0 * std::tan(0.5 * phi);
        Region in = polygon_region({ { 0, 0 }, { 10, 0 }, { 10, 10 }, { 5, 10 - h }, { 0, 10 } });
        Region out = miter_offset(in, 0.5, tol, rho);
        INFO("phi " << phi);
        REQUIRE(kerf_region_loop_count(out.r) == 1);
        const kerf_curve *c = kerf_region_loop(out.r, 0);
        size_t arcs = 0;
        for (size_t i = 0; i < kerf_curve_segment_count(c); ++i) {
            kerf_bezier s;
            REQUIRE(kerf_curve_segment(c, i, &s, nullptr, nullptr, nullptr) == KERF_OK);
            if (s.degree == 2 && s.weights) {
                ++arcs;
                // the fillet: radius rho, its middle on the bisector x = 5
                kerf_frame f;
                REQUIRE(kerf_bezier_frame(&s, 0.5, &f, nullptr) == KERF_OK);
                CHECK(std::fabs(1.0 / std::fabs(f.curvature) - rho) < 1e-6 * rho);
                CHECK(std::fabs(f.point[0] - 5.0) < 1e-9);
            }
        }
        CHECK(arcs == (phi > 1e-4 ? 1u : 0u));
    }
}

TEST_CASE("offsets of Bezier curves of degree 4 to 12 meet their tolerance (the power form's range, "
          "KERF_OFF_POWER_MAX)",
          "[offset][rules]")
{
    // The driver evaluates integral progenitors up to degree
    // KERF_OFF_POWER_MAX in power form (offset_eval.c: its binomial table
    // goes that far), de Casteljau above: every degree on either side is
    // offset within tol, checked by dense sampling against the input
    // (both ways: each output point |d| from the input, each exact offset
    // point within tol of the output).
    const double tol = 1e-5, d = 0.03;
    for (size_t n = 4; n <= 12; ++n) {
        kt::Seg s;
        s.degree = n;
        for (size_t i = 0; i <= n; ++i) {
            double x = (double)i / n;
            s.pts.push_back(x);
            s.pts.push_back(0.15 * std::sin(2.5 * x + 0.3 * (double)(i % 3)));
        }
        kerf_bezier b = s.view();
        kerf_curve *c = nullptr, *o = nullptr;
        REQUIRE(kerf_curve_from_beziers(1, &b, 0, nullptr, &c, nullptr) == KERF_OK);
        kerf_report rep = KERF_REPORT_INIT;
        INFO("degree " << n);
        REQUIRE(kerf_curve_offset(c, d, tol, nullptr, nullptr, &o, &rep) == KERF_OK);
        double worst = 0.0, back = 0.0;
        for (size_t i = 0; i < kerf_curve_segment_count(o); ++i) {
            kerf_bezier q;
            REQUIRE(kerf_curve_segment(o, i, &q, nullptr, nullptr, nullptr) == KERF_OK);
            for (int k = 0; k <= 32; ++k) {
                double p[2];
                REQUIRE(kerf_bezier_eval(&q, k / 32.0, p, nullptr) == KERF_OK);
                worst = std::max(worst, std::fabs(kt::curve_distance(c, p) - d));
            }
        }
        for (int k = 0; k <= 400; ++k) {
            kerf_frame f;
            REQUIRE(kerf_bezier_frame(&b, k / 400.0, &f, nullptr) == KERF_OK);
            double p[2] = { f.point[0] + d * f.normal[0], f.point[1] + d * f.normal[1] };
            back = std::max(back, kt::curve_distance(o, p));
        }
        CHECK(worst <= 1.01 * tol);
        CHECK(back <= 1.01 * tol);
        kerf_curve_free(o);
        kerf_curve_free(c);
    }
}

TEST_CASE("a cusp where |dk/ds| is 0.7e-6 k^2 is extraordinary, at 1.4e-6 k^2 ordinary (KERF_OFF_EXTRAORDINARY)",
          "[offset][rules]")
{
    // The parabola y = x^2 (x in [-1, 1], a quadratic: t = (x + 1) / 2):
    // k = 2 / (1 + 4x^2)^1.5, dk/ds = -24 x / (1 + 4x^2)^3, so |dk/ds| / k^2
    // = 6 |x|.  Its offset at d = -1 / k(x1) has cusps at +-x1 (so close
    // that the root finder reports them as one, at x1 within a few
    // percent); kerf_curve_offset_cusps calls a cusp extraordinary (1 + d
    // k touches 0 rather than crossing it) where |dk/ds| <= 1e-6 k^2.
    kt::Seg par;
    par.degree = 2;
    par.pts = std::vector<double>{ -1, 1, 0, -1, 1, 1 };
    kerf_bezier b = par.view();
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_beziers(1, &b, 0, nullptr, &c, nullptr) == KERF_OK);
    for (double ratio : { 0.7e-6, 1.4e-6 }) {
        double x1 = ratio / 6.0, d = -0.5 * std::pow(1.0 + 4.0 * x1 * x1, 1.5);
        double t[4];
        int32_t kinds[4];
        size_t n = 0;
        REQUIRE(kerf_curve_offset_cusps(c, d, t, kinds, 4, &n, nullptr) == KERF_OK);
        INFO("|dk/ds| / k^2 = " << ratio);
        REQUIRE(n == 1);
        CHECK(std::fabs(std::fabs(2.0 * t[0] - 1.0) - x1) < 0.1 * x1);
        CHECK(kinds[0] == (ratio < 1e-6 ? KERF_CUSP_EXTRAORDINARY : KERF_CUSP_ORDINARY));
    }
    kerf_curve_free(c);
}

TEST_CASE("circles of radius 1e3 to 1e8 grow and shrink by 1 within tol 1e-3 to 1e-7 (the distance test's "
          "rounding bound, KERF_TRIM_RESOLVE)",
          "[trim][rules]")
{
    // The classification asks "is the input nearer than r" of Bernstein
    // coefficients of the squared distance, which at radius 1e8 are 1e16
    // r^2: where their rounding could move the answer by more than
    // KERF_TRIM_RESOLVE tol the nearest point decides (d_rounding,
    // trim/classify.c).  Without the bound nothing was left of the largest
    // (every raw piece read as too near), and a bound 1e5 times looser
    // fails here (the derived one is a worst case: 1e4 looser still
    // passes); the radius is
    // checked at 101 points of each segment of the result.
    for (double R : { 1e3, 1e6, 1e8 })
        for (double tol : { 1e-3, 1e-5, 1e-7 }) {
            if (tol < 1e-13 * R * 1.0000001) continue; // refused: below double precision there
            std::vector<kt::Seg> q;
            for (int k = 0; k < 4; ++k) q.push_back(kt::arc(0, 0, R, k * M_PI / 2, (k + 1) * M_PI / 2));
            kerf_curve *c = closed_curve(q);
            Region in;
            const kerf_curve *cs[1] = { c };
            REQUIRE(kerf_region_from_curves(1, cs, tol, nullptr, &in.r, nullptr) == KERF_OK);
            kerf_curve_free(c);
            for (double d : { 1.0, -1.0 }) {
                kerf_trim_options o = KERF_TRIM_OPTIONS_INIT;
                Region out;
                INFO("R " << R << " tol " << tol << " d " << d);
                REQUIRE(kerf_region_offset(in.r, d, tol, &o, nullptr, &out.r, nullptr) == KERF_OK);
                REQUIRE(kerf_region_loop_count(out.r) == 1);
                const kerf_curve *g = kerf_region_loop(out.r, 0);
                double worst = 0.0;
                for (size_t i = 0; i < kerf_curve_segment_count(g); ++i) {
                    kerf_bezier s;
                    REQUIRE(kerf_curve_segment(g, i, &s, nullptr, nullptr, nullptr) == KERF_OK);
                    for (int k = 0; k <= 100; ++k) {
                        double p[2];
                        REQUIRE(kerf_bezier_eval(&s, k / 100.0, p, nullptr) == KERF_OK);
                        worst = std::max(worst, std::fabs(std::hypot(p[0], p[1]) - (R + d)));
                    }
                }
                CHECK(worst < tol);
            }
        }
}

TEST_CASE("a hook that crosses back over its own line within 4 tol is cut out though all its pieces are long "
          "(KERF_TRIM_REVERSE)",
          "[trim][rules]")
{
    // The line (0, 0) -> (10, 0), then a cubic whose control polygon turns
    // back there (its first leg at cos -0.9988 to the line), dips below it
    // and crosses it again 2.4e-3 before its end: a loop of 2.4 tol with no
    // piece small enough to make untangle look.  A control polygon that
    // turns back below cos KERF_TRIM_REVERSE makes it look
    // (tangle_suspect, trim/untangle.c).  A line down the y axis closes it.
    const double tol = 1e-3;
    kt::Seg a, hook, back;
    a.degree = back.degree = 1;
    a.pts = std::vector<double>{ 0, 0, 10, 0 };
    hook.degree = 3;
    hook.pts = std::vector<double>{ 10, 0, 9.97, -0.0015, 9.97, 0.015, 0, 5 };
    back.pts = std::vector<double>{ 0, 5, 0, 0 };
    kerf_bezier v[3] = { a.view(), hook.view(), back.view() };
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_beziers(3, v, 1, nullptr, &c, nullptr) == KERF_OK);
    REQUIRE(self_crossings(c) == 1);
    REQUIRE(kerf__trim_untangle(&c, tol, nullptr) == KERF_OK);
    CHECK(self_crossings(c) == 0);
    // the cut takes the hook's tip only: the area stays the triangle's (25)
    // to within the loop's (below 1e-5) and the hook's bulge
    double A = 0.0;
    REQUIRE(kerf_curve_area(c, &A, nullptr) == KERF_OK);
    CHECK(std::fabs(A - 25.0) < 1.0);
    kerf_curve_free(c);
}

// The ellipse (A cos t, B sin t), counter-clockwise, as n cubics from t =
// rot (each the affine image of the usual cubic arc of the circle: within
// 2.7e-4 A of the ellipse at n = 4, 1e-5 A at n = 7).
kerf_curve *ellipse_loop(double A, double B, int n, double rot)
{
    std::vector<kt::Seg> segs;
    for (int i = 0; i < n; ++i) {
        double a0 = rot + 2 * M_PI * i / n, a1 = rot + 2 * M_PI * (i + 1) / n;
        double h = 4.0 / 3.0 * std::tan(0.25 * (a1 - a0));
        kt::Seg s;
        s.degree = 3;
        s.pts = std::vector<double>{ A * std::cos(a0), B * std::sin(a0),
                  A * std::cos(a0) - h * A * std::sin(a0), B * std::sin(a0) + h * B * std::cos(a0),
                  A * std::cos(a1) + h * A * std::sin(a1), B * std::sin(a1) - h * B * std::cos(a1),
                  A * std::cos(a1), B * std::sin(a1) };
        segs.push_back(s);
    }
    return closed_curve(segs);
}

// The largest deviation of loop c's points (9 a segment) from |d| away from
// curve `from`, by kt::curve_distance.
double offset_deviation(const kerf_curve *c, const kerf_curve *from, double d)
{
    double worst = 0.0;
    for (size_t k = 0; k < kerf_curve_segment_count(c); ++k) {
        kerf_bezier s;
        kerf_curve_segment(c, k, &s, nullptr, nullptr, nullptr);
        for (int j = 0; j <= 8; ++j) {
            double p[2];
            REQUIRE(kerf_bezier_eval(&s, j / 8.0, p, nullptr) == KERF_OK);
            worst = std::max(worst, std::fabs(kt::curve_distance(from, p) - std::fabs(d)));
        }
    }
    return worst;
}

TEST_CASE("a hole of long cubic arcs grown or shrunk by 1.5 to 10 tol keeps its one loop (the side tests' rings "
          "within a quarter of |d|, KERF_TRIM_RING_MAX)",
          "[trim][rules]")
{
    // A square with an elliptic hole (semi-axes 100 and 40) drawn as three
    // or seven cubics.  The side tests ask whether a point lies inside the
    // closed loops by a polygon of their chords; with 32 chords a segment
    // those were 0.05 from the arcs, and pieces |d| = 3e-6 from the hole --
    // a valid offset -- read as inside: dropped, the hole left open or lost
    // (29 of 360 such offsets).  The chords now keep within a quarter of
    // |d| - KERF_TRIM_RAW tol (ring_chords, trim/classify.c).  Every result
    // has the outer loop and the hole, closed, the hole's points |d| from
    // the ellipse by a dense polyline of it.
    const double A = 100, B = 40;
    for (double tol : { 1e-3, 1e-6 })
        for (double f : { 1.5, 3.0, 10.0 })
            for (int n : { 3, 7 })
                for (double sgn : { 1.0, -1.0 }) {
                    double d = sgn * f * tol, rot = 0.3;
                    kerf_curve *hole = ellipse_loop(A, B, n, rot);
                    Region sq = polygon_region({ { -300, -300 }, { 300, -300 }, { 300, 300 }, { -300, 300 } });
                    const kerf_curve *cs[2] = { kerf_region_loop(sq.r, 0), hole };
                    Region in;
                    REQUIRE(kerf_region_from_curves(2, cs, 1e-9, nullptr, &in.r, nullptr) == KERF_OK);
                    kerf_trim_options o = KERF_TRIM_OPTIONS_INIT;
                    Region out;
                    INFO("tol " << tol << " d " << d << " " << n << " cubics");
                    REQUIRE(kerf_region_offset(in.r, d, tol, &o, nullptr, &out.r, nullptr) == KERF_OK);
                    REQUIRE(kerf_region_loop_count(out.r) == 2);
                    for (size_t i = 0; i < 2; ++i) {
                        const kerf_curve *c = kerf_region_loop(out.r, i);
                        REQUIRE(kerf_curve_is_closed(c));
                        kerf_bezier s0;
                        kerf_curve_segment(c, 0, &s0, nullptr, nullptr, nullptr);
                        if (std::fabs(s0.points[0]) > 200) continue; // the square's
                        CHECK(offset_deviation(c, hole, d) <= 1.01 * tol);
                    }
                    kerf_curve_free(hole);
                }
}

TEST_CASE("a hole close inside its outer loop, drawn in fewer cubics, stays a hole of the offset (the loops "
          "ordered by area, not by control polygon)",
          "[trim]")
{
    // An elliptic ring 0.27 to 0.3 wide: the outer ellipse (100.3, 40.3) in
    // 9 to 16 cubics, the hole (100, 40) in 7 or 8, shrunk and grown by
    // 0.03.  The loops' orientation check (drop_misoriented, trim/cleanup.c)
    // takes them largest first; by control polygon area the hole's offset,
    // of fewer and longer cubics, came first, counted no loop around it and
    // was dropped as misoriented: the ring came out filled (44 of 96 such
    // offsets).  Both loops, the outer counter-clockwise and the hole
    // clockwise, each |d| from its ellipse.
    const double tol = 3e-3;
    for (int n1 : { 9, 12, 16 })
        for (int n2 : { 7, 8 })
            for (double d : { -0.03, 0.03 }) {
                kerf_curve *outer = ellipse_loop(100.3, 40.3, n1, 0.3), *hole = ellipse_loop(100, 40, n2, 0.3);
                const kerf_curve *cs[2] = { outer, hole };
                Region in, out;
                REQUIRE(kerf_region_from_curves(2, cs, 1e-9, nullptr, &in.r, nullptr) == KERF_OK);
                kerf_trim_options o = KERF_TRIM_OPTIONS_INIT;
                INFO(n1 << " and " << n2 << " cubics, d " << d);
                REQUIRE(kerf_region_offset(in.r, d, tol, &o, nullptr, &out.r, nullptr) == KERF_OK);
                REQUIRE(kerf_region_loop_count(out.r) == 2);
                for (size_t i = 0; i < 2; ++i) {
                    const kerf_curve *c = kerf_region_loop(out.r, i);
                    double a = 0.0;
                    REQUIRE(kerf_curve_area(c, &a, nullptr) == KERF_OK);
                    // the hole's offset runs clockwise, |d| from the hole
                    CHECK(offset_deviation(c, a < 0 ? hole : outer, d) <= 1.01 * tol);
                }
                double a0 = 0.0, a1 = 0.0;
                kerf_curve_area(kerf_region_loop(out.r, 0), &a0, nullptr);
                kerf_curve_area(kerf_region_loop(out.r, 1), &a1, nullptr);
                CHECK(a0 * a1 < 0);
                kerf_curve_free(outer);
                kerf_curve_free(hole);
            }
}

TEST_CASE("a ring 0.1 wide of radius 500, its circles in exact arcs, nests and offsets as a ring (exact winding "
          "numbers)",
          "[trim]")
{
    // Nesting asks whether the hole's points lie inside the outer circle;
    // by a polyline of 32 chords an arc the outer one was 0.15 inside its
    // circle and the hole, 0.1 in, read as outside it: two filled discs,
    // one loop out (94 of 216 such rings of radius 100 to 2000, 0.03 to 0.3
    // wide).  kerf__winding is exact now (nesting.c).
    for (int n2 : { 4, 5 })
        for (double d : { -0.01, 0.01 }) {
            std::vector<kt::Seg> o, h;
            for (int k = 0; k < 4; ++k) o.push_back(kt::arc(0, 0, 500.1, k * M_PI / 2, (k + 1) * M_PI / 2));
            for (int k = 0; k < n2; ++k)
                h.push_back(kt::arc(0, 0, 500.0, 0.3 + 2 * M_PI * k / n2, 0.3 + 2 * M_PI * (k + 1) / n2));
            kerf_curve *outer = closed_curve(o), *hole = closed_curve(h);
            const kerf_curve *cs[2] = { outer, hole };
            Region in, out;
            REQUIRE(kerf_region_from_curves(2, cs, 1e-9, nullptr, &in.r, nullptr) == KERF_OK);
            kerf_trim_options opt = KERF_TRIM_OPTIONS_INIT;
            INFO("hole in " << n2 << " arcs, d " << d);
            REQUIRE(kerf_region_offset(in.r, d, 1e-3, &opt, nullptr, &out.r, nullptr) == KERF_OK);
            REQUIRE(kerf_region_loop_count(out.r) == 2);
            for (size_t i = 0; i < 2; ++i) {
                const kerf_curve *c = kerf_region_loop(out.r, i);
                double a = 0.0;
                REQUIRE(kerf_curve_area(c, &a, nullptr) == KERF_OK);
                // the outer circle grows by d, the hole (clockwise) shrinks by it
                double R = a > 0 ? 500.1 + d : 500.0 - d;
                CHECK(std::fabs(std::fabs(a) - M_PI * R * R) < 2 * M_PI * R * 1e-3);
            }
            kerf_curve_free(outer);
            kerf_curve_free(hole);
        }
}

TEST_CASE("a closed loop at 1e6 whose ends miss by 0.7e-12 of that closes; by 1.4e-12 it is refused at tol 1e-9 "
          "(KERF_TRIM_ROUNDING)",
          "[trim][badinput][rules]")
{
    // kerf_region_from_curves takes a closed chain whose ends meet within
    // tol, or within KERF_TRIM_ROUNDING of its coordinates' size: their
    // rounding (a circle of radius 1e8 closes 2.4e-8 apart); a gap beyond
    // both is a drawing error, refused naming the curve (trim/region.c).
    const double m = 1e6;
    for (double f : { 0.7, 1.4 }) {
        double g = f * 1e-12 * m;
        // the square (m, m) - (m + 1, m + 1), its closing side ending g above
        // its start
        const double xy[5][2] = { { m, m }, { m + 1, m }, { m + 1, m + 1 }, { m, m + 1 }, { m, m + g } };
        std::vector<kt::Seg> segs;
        for (int i = 0; i < 4; ++i) {
            kt::Seg e;
            e.degree = 1;
            e.pts = std::vector<double>{ xy[i][0], xy[i][1], xy[i + 1][0], xy[i + 1][1] };
            segs.push_back(e);
        }
        std::vector<kerf_bezier> v;
        for (const kt::Seg &s : segs) v.push_back(s.view());
        kerf_curve *c = nullptr;
        kerf_status made = kerf_curve_from_beziers(v.size(), v.data(), 1, nullptr, &c, nullptr);
        INFO("gap " << f << "e-12 of 1e6: " << kerf_status_str(made));
        REQUIRE(made == KERF_OK);
        const kerf_curve *cs[1] = { c };
        kerf_region *r = nullptr;
        kerf_report rep = KERF_REPORT_INIT;
        kerf_status st = kerf_region_from_curves(1, cs, 1e-9, nullptr, &r, &rep);
        CHECK(st == (f < 1.0 ? KERF_OK : KERF_ERR_INVALID));
        if (st != KERF_OK) CHECK(std::string(rep.message).find("curve 0 does not return to its start") != std::string::npos);
        kerf_region_free(r);
        kerf_curve_free(c);
    }
}

// The loops of an assembled offset as drop_duplicates gets them: the square
// (0, 0) - (10, 10) and the given closed polygons, in a region.
kerf_region *assembled(const std::vector<Poly> &extra)
{
    kerf_region *r = kerf__trim_region_new(nullptr, 2 + extra.size());
    REQUIRE(r);
    r->loops[r->count++] = polygon_loop({ { 0, 0 }, { 10, 0 }, { 10, 10 }, { 0, 10 } });
    for (const Poly &p : extra) r->loops[r->count++] = polygon_loop(p);
    return r;
}

// A strip [2, 8] x [y0, y1] along the square's bottom edge, inside it.
Poly strip(double y0, double y1) { return { { 2, y0 }, { 8, y0 }, { 8, y1 }, { 2, y1 } }; }

TEST_CASE("a closed strip along another loop is a sliver, dropped, below a mean width of 1 tol and within 2 tol of "
          "it (KERF_TRIM_SLIVER, _SLIVER_NEAR)",
          "[trim][rules]")
{
    // What a crossing too shallow to trim leaves: a thin loop against the
    // boundary (kerf__trim_drop_duplicates, trim/cleanup.c).  Dropped when
    // its mean width 2 |area| / length is below KERF_TRIM_SLIVER tol and all
    // its samples lie within KERF_TRIM_SLIVER_NEAR tol of the other loops;
    // each threshold at 0.7 and 1.4 of it, the other clear.
    const double tol = 1e-3;
    struct Case {
        double y0, y1;
        bool dropped;
    } cases[] = {
        { 0.3 * tol, 1.0 * tol, true },   // width 0.7 tol, 1 tol from the edge at most
        { 0.3 * tol, 1.7 * tol, false },  // width 1.4 tol
        { 0.9 * tol, 1.4 * tol, true },   // width 0.5 tol, 1.4 tol from the edge
        { 2.3 * tol, 2.8 * tol, false },  // width 0.5 tol, 2.8 tol from it
    };
    for (const Case &c : cases) {
        kerf_region *r = assembled({ strip(c.y0, c.y1) });
        INFO("strip from " << c.y0 / tol << " to " << c.y1 / tol << " tol");
        REQUIRE(kerf__trim_drop_duplicates(r, tol, nullptr) == 0);
        CHECK(r->count == (c.dropped ? 1u : 2u));
        kerf_region_free(r);
    }
}

TEST_CASE("a sliver with a spike 3 tol out at an eighth of a side is no duplicate (KERF_TRIM_DUP_SAMPLES)",
          "[trim][rules]")
{
    // drop_duplicates samples each segment at KERF_TRIM_DUP_SAMPLES + 1
    // points.  A thin loop along the square's bottom edge: a line (2, y) ->
    // (8, y) and back by a quintic whose height above y is c t (t - 1/4)
    // (t - 1/2) (t - 3/4) (t - 1), 3 tol at t = 1/8, zero at the quarters:
    // seen at 8 samples, the loop is kept; at 4 it would pass for a sliver
    // and the boundary there be lost.  (More samples only cost more: they
    // find nothing the tolerance asks for.)
    const double tol = 1e-3, y = 0.5 * tol, n = 5;
    const double roots[5] = { 0.0, 0.25, 0.5, 0.75, 1.0 };
    double a[6] = { 1, 0, 0, 0, 0, 0 }; // power coefficients of the product, a[i] t^i
    for (double r : roots) {
        for (int i = 5; i >= 0; --i) a[i] = (i > 0 ? a[i - 1] : 0.0) - r * a[i];
    }
    double at8 = 0.0;
    for (int i = 5; i >= 0; --i) at8 = at8 * 0.125 + a[i];
    const double c = 3.0 * tol / at8;
    // Bernstein coefficients b_k = sum_{i <= k} C(k, i) / C(n, i) a_i
    kt::Seg top, bottom;
    top.degree = 5;
    for (int k = 0; k <= 5; ++k) {
        double b = 0.0, ck = 1.0;
        for (int i = 0; i <= k; ++i) {
            double cn = 1.0;
            for (int j = 0; j < i; ++j) cn = cn * (n - j) / (j + 1);
            b += ck / cn * a[i];
            ck = ck * (k - i) / (i + 1);
        }
        top.pts.push_back(8.0 - 6.0 * k / 5.0);
        top.pts.push_back(y + c * b);
    }
    bottom.degree = 1;
    bottom.pts = std::vector<double>{ 2, y, 8, y };
    kerf_bezier v[2] = { bottom.view(), top.view() };
    // the spike's height, from the Bezier itself
    double q[2];
    REQUIRE(kerf_bezier_eval(&v[1], 0.125, q, nullptr) == KERF_OK);
    REQUIRE(std::fabs(q[1] - y - 3.0 * tol) < 1e-12);
    kerf_curve *loop = nullptr;
    REQUIRE(kerf_curve_from_beziers(2, v, 1, nullptr, &loop, nullptr) == KERF_OK);
    kerf_region *r = assembled({});
    r->loops[r->count++] = loop;
    REQUIRE(kerf__trim_drop_duplicates(r, tol, nullptr) == 0);
    CHECK(r->count == 2u);
    kerf_region_free(r);
}

TEST_CASE("a stretch where the offset runs backwards narrower than 1/64 of its segment gets its evolute piece "
          "(the stretches from the cusps, not from 64 samples)",
          "[trim][rules]")
{
    // The cubic (0, 0), (1.2, 0), (1, 0), (1, 1) bends sharply near t =
    // 0.49 (k = 5.105); at d = -1 / (0.999 k) its offset runs backwards,
    // 1 + d k < 0, on [0.48655, 0.49480] only, between two of 64 samples
    // (which found none of it).  The evolute piece over that stretch
    // (kerf__trim_push_evolute, trim/evolute.c) runs between the offset's
    // two cusps, the centres of curvature there (bisection on 1 + d k).
    kt::Seg c;
    c.degree = 3;
    c.pts = std::vector<double>{ 0, 0, 1.2, 0, 1, 0, 1, 1 };
    kerf_bezier b = c.view();
    const double d = -0.196090272;
    auto factor = [&](double t) {
        kerf_frame f;
        REQUIRE(kerf_bezier_frame(&b, t, &f, nullptr) == KERF_OK);
        return 1.0 + d * f.curvature;
    };
    auto root = [&](double lo, double hi) { // factor(lo), factor(hi) of opposite signs
        bool neg_lo = factor(lo) < 0;
        for (int it = 0; it < 60; ++it) {
            double m = 0.5 * (lo + hi);
            ((factor(m) < 0) == neg_lo ? lo : hi) = m;
        }
        return 0.5 * (lo + hi);
    };
    REQUIRE(factor(0.4905) < 0);
    double t0 = root(0.47, 0.4905), t1 = root(0.4905, 0.51);
    for (int k = 0; k <= 64; ++k) REQUIRE(!(t0 <= k / 64.0 && k / 64.0 <= t1));
    plist l = {};
    l.alloc = nullptr;
    REQUIRE(kerf__trim_push_evolute(&l, &b, d) == 0);
    REQUIRE(l.count >= 1);
    double first[2], last[2];
    kerf__trim_pend(&l.p[0], 0, first);
    kerf__trim_pend(&l.p[l.count - 1], 1, last);
    for (int e = 0; e < 2; ++e) {
        kerf_frame f;
        REQUIRE(kerf_bezier_frame(&b, e ? t1 : t0, &f, nullptr) == KERF_OK);
        const double *got = e ? last : first;
        double want[2] = { f.point[0] + d * f.normal[0], f.point[1] + d * f.normal[1] };
        CHECK(std::hypot(got[0] - want[0], got[1] - want[1]) < 1e-6);
    }
    kerf__trim_plist_free(&l);
}
