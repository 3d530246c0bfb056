// Trimmed offsets of regions: a validity checker, oracles (circles,
// rounded rectangles, islands, merging, a star splitting into loops, the
// trimmed parabola of seed 002's Figure 13.8) and seeded property tests.
#include <catch2/catch.hpp>

#include "support.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

using kt::arc;
using kt::Rng;

namespace {

struct Region {
    kerf_region *r = nullptr;
    ~Region() { kerf_region_free(r); }
};

kerf_curve *chain(const std::vector<kt::Seg> &segs, bool closed)
{
    std::vector<kerf_bezier> v;
    for (const kt::Seg &s : segs) v.push_back(s.view());
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_beziers(v.size(), v.data(), closed, nullptr, &c, nullptr) == KERF_OK);
    return c;
}

kerf_curve *closed_chain(const std::vector<kt::Seg> &segs) { return chain(segs, true); }

kt::Seg line(double x0, double y0, double x1, double y1)
{
    kt::Seg s;
    s.degree = 1;
    s.pts = { x0, y0, x1, y1 };
    return s;
}

static kt::Seg cubic(double x0, double y0, double x1, double y1, double x2, double y2, double x3, double y3)
{
    kt::Seg s;
    s.degree = 3;
    s.pts = { x0, y0, x1, y1, x2, y2, x3, y3 };
    return s;
}

std::vector<kt::Seg> circle(double cx, double cy, double R, bool ccw = true)
{
    std::vector<kt::Seg> s;
    for (int k = 0; k < 4; ++k) {
        double a0 = k * M_PI / 2, a1 = (k + 1) * M_PI / 2;
        s.push_back(ccw ? arc(cx, cy, R, a0, a1) : arc(cx, cy, R, -a0, -a1));
    }
    return s;
}

std::vector<kt::Seg> rounded_rect(double w, double h, double r)
{
    return { line(r, 0, w - r, 0), arc(w - r, r, r, -M_PI / 2, 0), line(w, r, w, h - r),
             arc(w - r, h - r, r, 0, M_PI / 2), line(w - r, h, r, h), arc(r, h - r, r, M_PI / 2, M_PI),
             line(0, h - r, 0, r), arc(r, r, r, M_PI, 1.5 * M_PI) };
}

// The parameter range [*lo, *hi] of chain c: from its first segment's start
// to its last one's end.
void chain_domain(const kerf_curve *c, double *lo, double *hi)
{
    kerf_bezier s;
    kerf_curve_segment(c, 0, &s, lo, nullptr, nullptr);
    kerf_curve_segment(c, kerf_curve_segment_count(c) - 1, &s, nullptr, hi, nullptr);
}

Region make_region(const std::vector<kerf_curve *> &curves)
{
    Region R;
    std::vector<const kerf_curve *> cs(curves.begin(), curves.end());
    REQUIRE(kerf_region_from_curves(cs.size(), cs.data(), 1e-9, nullptr, &R.r, nullptr) == KERF_OK);
    for (kerf_curve *c : curves) kerf_curve_free(c);
    return R;
}

// The parabola (t, t^2), t in [-1, 1], of seed 002 as a region (one open chain).
Region parabola_region()
{
    kt::Seg par;
    par.degree = 2;
    par.pts = { -1, 1, 0, -1, 1, 1 };
    kerf_bezier p = par.view();
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_beziers(1, &p, 0, nullptr, &c, nullptr) == KERF_OK);
    return make_region({ c });
}

double distance_to_region(const kerf_region *reg, const double *q)
{
    double best = 1e300;
    for (size_t i = 0; i < kerf_region_loop_count(reg); ++i) best = std::min(best, kt::curve_distance(kerf_region_loop(reg, i), q));
    return best;
}

// Winding number of closed chain c about q, against a dense polyline.
int winding(const kerf_curve *c, const double *q)
{
    int w = 0;
    double p0[2], first[2]; // one closed polyline (no rounding gaps at the joints)
    {
        kerf_bezier s0;
        kerf_curve_segment(c, 0, &s0, nullptr, nullptr, nullptr);
        kerf_bezier_eval(&s0, 0.0, p0, nullptr);
        first[0] = p0[0];
        first[1] = p0[1];
    }
    size_t ns = kerf_curve_segment_count(c);
    for (size_t b = 0; b < ns; ++b) {
        kerf_bezier sb;
        kerf_curve_segment(c, b, &sb, nullptr, nullptr, nullptr);
        for (int k = 1; k <= 200; ++k) {
            double p1[2];
            if (b + 1 == ns && k == 200) {
                p1[0] = first[0];
                p1[1] = first[1];
            } else {
                kerf_bezier_eval(&sb, k / 200.0, p1, nullptr);
            }
            if ((p0[1] <= q[1]) != (p1[1] <= q[1])) {
                double xc = p0[0] + (q[1] - p0[1]) * (p1[0] - p0[0]) / (p1[1] - p0[1]);
                if (xc > q[0]) w += p1[1] > p0[1] ? 1 : -1;
            }
            p0[0] = p1[0];
            p0[1] = p1[1];
        }
    }
    return w;
}

// Whether closed loop `inner` lies inside closed loop `outer`: by the
// majority of five of its points (loops may touch at a point, where the
// winding number of that point is undecided).
bool inside(const kerf_curve *outer, const kerf_curve *inner)
{
    size_t n = kerf_curve_segment_count(inner);
    int in = 0;
    for (int m = 0; m < 5; ++m) {
        double pos = (m + 0.5) * n / 5.0, q[2];
        size_t k = std::min((size_t)pos, n - 1);
        kerf_bezier s;
        kerf_curve_segment(inner, k, &s, nullptr, nullptr, nullptr);
        kerf_bezier_eval(&s, pos - k, q, nullptr);
        in += winding(outer, q) != 0;
    }
    return in >= 3;
}

// Whether q lies inside the region bounded by the closed loops of `in`
// (odd number of loops winding about it).
bool in_region(const kerf_region *in, const double *q)
{
    int depth = 0;
    for (size_t i = 0; i < kerf_region_loop_count(in); ++i) depth += winding(kerf_region_loop(in, i), q) != 0;
    return depth % 2 == 1;
}

// The offset region of miter and bevel joins, measured independently of the
// trimming (trimming.md, step 4): the points within |d| of the input along
// one of its normals (the bands its segments' normals of length |d| sweep),
// within |d| of a chain's end or a corner that is not a miter or bevel
// corner (an inner one) nor a stroke's butt or square end, or
// inside a join's polygon (corner, end of one offset, [miter point,] start
// of the next, on the corner's outer side; a miter beyond the limit is a
// bevel) or a square cap's; grown onto the region for d > 0, cut out of it
// for d < 0; for open input (a stroke, or one side) the points themselves.
// The bands by dense sampling: a sign change of (x(t) - q) . x'(t) between
// samples, refined by bisection.
struct JoinRegion {
    struct Seg {
        kerf_bezier b;
        bool skip0 = false, skip1 = false;
        double lo[2], hi[2];
        std::vector<double> x, y, gx, gy; // samples and derivatives
    };
    const kerf_region *in;
    double d;
    bool closed = true;
    std::vector<Seg> segs;
    std::vector<std::vector<std::array<double, 2>>> shapes;
    std::vector<std::array<double, 4>> ends; // a stroke's butt ends: from, to
    static constexpr int N = 400;

    // outline: open chains stroked with caps `cap` (else one side of them)
    JoinRegion(const kerf_region *region, double dist, int join, double limit, bool outline = false,
               int cap = KERF_CAP_ROUND)
        : in(region), d(dist)
    {
        for (size_t L = 0; L < kerf_region_loop_count(in); ++L) {
            const kerf_curve *c = kerf_region_loop(in, L);
            size_t first = segs.size(), n = kerf_curve_segment_count(c);
            for (size_t k = 0; k < n; ++k) {
                Seg sg;
                kerf_curve_segment(c, k, &sg.b, nullptr, nullptr, nullptr);
                REQUIRE(kerf_bezier_bbox_hull(&sg.b, sg.lo, sg.hi, nullptr) == KERF_OK);
                for (int j = 0; j <= N; ++j) {
                    double D[4];
                    kerf_bezier_deriv(&sg.b, 1, (double)j / N, D, nullptr);
                    sg.x.push_back(D[0]);
                    sg.y.push_back(D[1]);
                    sg.gx.push_back(D[2]);
                    sg.gy.push_back(D[3]);
                }
                segs.push_back(sg);
            }
            closed = closed && kerf_curve_is_closed(c);
            if (outline && !kerf_curve_is_closed(c) && cap != KERF_CAP_ROUND) {
                // butt and square ends: no disc; a square one's rectangle
                Seg &a = segs[first], &b = segs[first + n - 1];
                a.skip0 = b.skip1 = true;
                for (int e = 0; e < 2; ++e) {
                    const Seg &sg = e ? b : a;
                    int j = e ? N : 0;
                    double E[2] = { sg.x[j], sg.y[j] }, len = std::hypot(sg.gx[j], sg.gy[j]), R = std::fabs(d);
                    double T[2] = { (e ? 1 : -1) * sg.gx[j] / len, (e ? 1 : -1) * sg.gy[j] / len }; // out of the chain
                    double nx = T[1] * R, ny = -T[0] * R;
                    if (cap == KERF_CAP_SQUARE)
                        shapes.push_back({ { E[0] + nx, E[1] + ny },
                                           { E[0] + nx + R * T[0], E[1] + ny + R * T[1] },
                                           { E[0] - nx + R * T[0], E[1] - ny + R * T[1] },
                                           { E[0] - nx, E[1] - ny } });
                    else
                        ends.push_back({ E[0] + nx, E[1] + ny, E[0] - nx, E[1] - ny });
                }
            }
            for (size_t k = 0; k < n; ++k) {
                if (k + 1 == n && !kerf_curve_is_closed(c)) break;
                Seg &a = segs[first + k], &b = segs[first + (k + 1) % n];
                double ta[2] = { a.gx[N], a.gy[N] }, tb[2] = { b.gx[0], b.gy[0] };
                double la = std::hypot(ta[0], ta[1]), lb = std::hypot(tb[0], tb[1]);
                ta[0] /= la, ta[1] /= la, tb[0] /= lb, tb[1] /= lb;
                double turn = ta[0] * tb[1] - ta[1] * tb[0], dot = ta[0] * tb[0] + ta[1] * tb[1];
                // a stroke has both sides: its corners' outer one
                double dd = outline && !kerf_curve_is_closed(c) ? (turn > 0 ? 1 : -1) * std::fabs(d) : d;
                if (std::fabs(std::atan2(turn, dot)) < 1e-7) {
                    // a G1 joint: inside a smooth chain the region is its
                    // normals, no disc about the joint
                    a.skip1 = b.skip0 = true;
                    continue;
                }
                if (!(turn * dd > 0)) continue; // the inner side
                if (join == KERF_JOIN_ROUND) continue; // a round join: the disc about the corner
                a.skip1 = b.skip0 = true;
                double V[2] = { a.x[N], a.y[N] };
                // kerf's normal: the right-hand one, out of the material
                double P[2] = { V[0] + dd * ta[1], V[1] - dd * ta[0] }, Q[2] = { V[0] + dd * tb[1], V[1] - dd * tb[0] };
                std::vector<std::array<double, 2>> poly = { { V[0], V[1] }, { P[0], P[1] } };
                if (join == KERF_JOIN_MITER) {
                    double w[2] = { Q[0] - P[0], Q[1] - P[1] }, t = (w[0] * tb[1] - w[1] * tb[0]) / turn;
                    double X[2] = { P[0] + t * ta[0], P[1] + t * ta[1] };
                    if (t > 0 && std::hypot(X[0] - V[0], X[1] - V[1]) <= limit * std::fabs(d)) poly.push_back({ X[0], X[1] });
                }
                poly.push_back({ Q[0], Q[1] });
                shapes.push_back(poly);
            }
        }
    }

    // Whether q is within r of segment s along a normal, or of an end it
    // does not skip.  Two stationary points closer together than the samples
    // (q next to the evolute, where they merge) show as an extremum of g of
    // the other sign than its neighbours, found by golden section.
    bool near_seg(const Seg &s, const double *q, double r) const
    {
        if (q[0] < s.lo[0] - r || q[0] > s.hi[0] + r || q[1] < s.lo[1] - r || q[1] > s.hi[1] + r) return false;
        auto dist = [&](int j) { return std::hypot(s.x[j] - q[0], s.y[j] - q[1]); };
        if (!s.skip0 && dist(0) < r) return true;
        if (!s.skip1 && dist(N) < r) return true;
        auto g = [&](double t) {
            double D[4];
            kerf_bezier_deriv(&s.b, 1, t, D, nullptr);
            return (D[0] - q[0]) * D[2] + (D[1] - q[1]) * D[3];
        };
        auto gs = [&](int j) { return (s.x[j] - q[0]) * s.gx[j] + (s.y[j] - q[1]) * s.gy[j]; };
        auto within = [&](double t) {
            double p[2];
            kerf_bezier_eval(&s.b, t, p, nullptr);
            return std::hypot(p[0] - q[0], p[1] - q[1]) < r;
        };
        // the extremum of g on [lo, hi] (golden section) crossing zero from
        // the sign of g there, nearer than r
        auto dip = [&](double lo, double hi, bool positive) {
            double phi = 0.5 * (std::sqrt(5.0) - 1);
            for (int it = 0; it < 60; ++it) {
                double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
                if ((g(x1) < g(x2)) == positive)
                    hi = x2;
                else
                    lo = x1;
            }
            double te = 0.5 * (lo + hi);
            return (g(te) <= 0) == positive && within(te);
        };
        for (int j = 1; j < N; ++j) {
            double a = gs(j - 1), m = gs(j), b = gs(j + 1);
            if (!((m - a) * (b - m) < 0) || dist(j) > r + 0.1 || (a <= 0) != (m <= 0) || (b <= 0) != (m <= 0)) continue;
            if (dip((j - 1.0) / N, (j + 1.0) / N, m > 0)) return true;
        }
        // ... and in the end intervals, where the extremum need not show
        // among the samples
        for (int j : { 1, N })
            if ((gs(j - 1) <= 0) == (gs(j) <= 0) && std::min(dist(j - 1), dist(j)) < r + 0.1 &&
                dip((j - 1.0) / N, (double)j / N, gs(j) > 0))
                return true;
        double gp = gs(0);
        for (int j = 1; j <= N; ++j) {
            double gj = gs(j);
            if ((gp <= 0) != (gj <= 0) && std::min(dist(j - 1), dist(j)) < r + 0.1) {
                double a = (j - 1.0) / N, b = (double)j / N, ga = gp;
                for (int it = 0; it < 50; ++it) {
                    double m = 0.5 * (a + b), gm = g(m);
                    if ((gm <= 0) == (ga <= 0))
                        a = m, ga = gm;
                    else
                        b = m;
                }
                double p[2];
                kerf_bezier_eval(&s.b, 0.5 * (a + b), p, nullptr);
                if (std::hypot(p[0] - q[0], p[1] - q[1]) < r) return true;
            }
            gp = gj;
        }
        return false;
    }

    // Whether q lies inside a join polygon, by more than margin.
    bool in_shapes(const double *q, double margin = 0.0) const
    {
        for (const auto &poly : shapes) {
            int pos = 0, neg = 0;
            for (size_t k = 0; k < poly.size(); ++k) {
                const auto &a = poly[k], &b = poly[(k + 1) % poly.size()];
                double L = std::hypot(b[0] - a[0], b[1] - a[1]);
                double c = ((b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])) / L;
                pos += c > margin;
                neg += c < -margin;
            }
            if (pos == (int)poly.size() || neg == (int)poly.size()) return true;
        }
        return false;
    }

    bool in_U(const double *q, double r, double margin = 0.0) const
    {
        if (in_shapes(q, margin)) return true;
        for (const Seg &s : segs)
            if (near_seg(s, q, r)) return true;
        return false;
    }

    bool in_result(const double *q) const
    {
        if (!closed) return in_U(q, std::fabs(d));
        bool r = in_region(in, q);
        bool u = in_U(q, std::fabs(d));
        return d > 0 ? (r || u) : (r && !u);
    }

    // Whether q lies on the result's boundary: q +- h mu on either side of it.
    bool on_boundary(const double *q, const double *mu, double h) const
    {
        double a[2] = { q[0] + h * mu[0], q[1] + h * mu[1] }, b[2] = { q[0] - h * mu[0], q[1] - h * mu[1] };
        return in_result(a) != in_result(b);
    }
};

// The join oracle's checks of a miter or bevel offset (join, limit; open
// input: its outline with caps `cap`, or one side): every output point away
// from its segment's ends (10 tol: the corners of the boundary) has the
// result (the region U for open input) 3 tol to one side of it -- its left,
// but the right of one side offset by d < 0 -- and none 3 tol to the other;
// every point of the result's boundary -- exact offset points, the join and
// cap polygons' edges, butt ends, end circles and the evolutes x + N / k
// where 1 + d k < 0 (the band's edge next to a corner) -- is within tol of
// the output (for one side, exact offset points on that side only, and not
// where the raw offset only touches U's edge from inside, an isolated point).
void check_joins(const kerf_region *in, double d, double tol, const kerf_region *out, int join, double limit,
                 bool outline = false, int cap = KERF_CAP_ROUND)
{
    JoinRegion U(in, d, join, limit, outline, cap);
    const bool one_side = !U.closed && !outline, flip = one_side && d < 0;
    const double h = 3 * tol, R = std::fabs(d);
    for (size_t i = 0; i < kerf_region_loop_count(out); ++i) {
        const kerf_curve *c = kerf_region_loop(out, i);
        for (size_t k = 0; k < kerf_curve_segment_count(c); ++k) {
            kerf_bezier s;
            double e0[2], e1[2];
            kerf_curve_segment(c, k, &s, nullptr, nullptr, nullptr);
            kerf_bezier_eval(&s, 0.0, e0, nullptr);
            kerf_bezier_eval(&s, 1.0, e1, nullptr);
            for (int j = 1; j < 20; ++j) {
                double D[4];
                kerf_bezier_deriv(&s, 1, j / 20.0, D, nullptr);
                if (std::hypot(D[0] - e0[0], D[1] - e0[1]) < 10 * tol || std::hypot(D[0] - e1[0], D[1] - e1[1]) < 10 * tol)
                    continue;
                double L = (flip ? -1 : 1) * std::hypot(D[2], D[3]), right[2], left[2];
                right[0] = D[0] + h * D[3] / L;
                right[1] = D[1] - h * D[2] / L;
                left[0] = D[0] - h * D[3] / L;
                left[1] = D[1] + h * D[2] / L;
                INFO("output point (" << D[0] << ", " << D[1] << ") of loop " << i);
                CHECK(U.in_result(left));
                CHECK(!U.in_result(right));
            }
        }
    }
    // exact offset points on the boundary: those inside no band, disc or
    // polygon (up to rounding), on the side of the region d points to
    int covered = 0;
    for (size_t L = 0; L < kerf_region_loop_count(in); ++L) {
        const kerf_curve *c = kerf_region_loop(in, L);
        double lo, hi;
        chain_domain(c, &lo, &hi);
        for (double dd : { d, -d }) {
            if (dd != d && !outline) continue;
            for (int j = 0; j <= 400; ++j) {
                kerf_frame f;
                double t = lo + (hi - lo) * j / 400.0;
                if (kerf_curve_offset_frame(c, dd, t, &f, nullptr) != KERF_OK) continue;
                if (U.in_U(f.point, R * (1 - 1e-10), 1e-10 * R)) continue;
                if (U.closed && in_region(in, f.point) == (d > 0)) continue;
                if (one_side) {
                    bool isolated = true;
                    for (double step : { -1e-3, 1e-3 }) {
                        kerf_frame g;
                        double th = std::min(hi, std::max(lo, t + step * (hi - lo)));
                        if (kerf_curve_offset_frame(c, dd, th, &g, nullptr) == KERF_OK && !U.in_U(g.point, R - tol))
                            isolated = false;
                    }
                    if (isolated) continue;
                }
                double e = distance_to_region(out, f.point);
                INFO("true boundary point (" << f.point[0] << ", " << f.point[1] << ") is " << e << " from the output");
                CHECK(e <= tol);
                ++covered;
            }
        }
        if (outline && !kerf_curve_is_closed(c) && cap == KERF_CAP_ROUND) {
            // the end circles
            kerf_bezier s0, s1;
            double E[2][2];
            kerf_curve_segment(c, 0, &s0, nullptr, nullptr, nullptr);
            kerf_curve_segment(c, kerf_curve_segment_count(c) - 1, &s1, nullptr, nullptr, nullptr);
            kerf_bezier_eval(&s0, 0.0, E[0], nullptr);
            kerf_bezier_eval(&s1, 1.0, E[1], nullptr);
            for (int e = 0; e < 2; ++e)
                for (int j = 0; j < 100; ++j) {
                    double q[2] = { E[e][0] + R * std::cos(2 * M_PI * j / 100), E[e][1] + R * std::sin(2 * M_PI * j / 100) };
                    if (U.in_U(q, R * (1 - 1e-10), 1e-10 * R)) continue;
                    double dist = distance_to_region(out, q);
                    INFO("end circle point (" << q[0] << ", " << q[1] << ") is " << dist << " from the output");
                    CHECK(dist <= tol);
                    ++covered;
                }
        }
    }
    // the polygons' edges, butt ends and the evolutes: on the boundary where
    // the result lies on one side only (1e-3 tol across: the oracle is exact
    // to far less), with a direction across them
    std::vector<std::array<double, 4>> cand;
    auto edge = [&](const double *a, const double *b) {
        double L = std::hypot(b[0] - a[0], b[1] - a[1]);
        for (int j = 1; j < 50; ++j)
            cand.push_back({ a[0] + (b[0] - a[0]) * j / 50.0, a[1] + (b[1] - a[1]) * j / 50.0, (b[1] - a[1]) / L,
                             -(b[0] - a[0]) / L });
    };
    for (const auto &poly : U.shapes)
        for (size_t k = 0; k < poly.size(); ++k) edge(poly[k].data(), poly[(k + 1) % poly.size()].data());
    for (const auto &e : U.ends) edge(e.data(), e.data() + 2);
    for (const auto &sg : U.segs) {
        if (!sg.skip0 && !sg.skip1) continue;
        for (int j = 0; j <= 400; ++j) {
            double D[6], t = j / 400.0;
            kerf_bezier_deriv(&sg.b, 2, t, D, nullptr);
            double v = std::hypot(D[2], D[3]), k = (D[2] * D[5] - D[3] * D[4]) / (v * v * v);
            // (a stroke: either side)
            if (!(1 + d * k < 0) && !(outline && 1 - d * k < 0)) continue;
            // the centre of curvature; the evolute runs along the normal there
            cand.push_back({ D[0] - D[3] / v / k, D[1] + D[2] / v / k, D[2] / v, D[3] / v });
        }
    }
    for (const auto &q : cand) {
        if (!U.on_boundary(q.data(), q.data() + 2, 1e-3 * tol)) continue;
        double e = distance_to_region(out, q.data());
        INFO("boundary point (" << q[0] << ", " << q[1] << ") is " << e << " from the output");
        CHECK(e <= tol);
        ++covered;
    }
    CHECK(covered > 0);
}

// The validity checker: simple, pairwise disjoint, oriented and nested
// loops; output at distance |d| from the input; the true boundary (raw exact
// offset points at distance |d| from the whole input, on the side of the
// region d points to) covered within tol.  Flags: TOUCH_OK, loops may touch
// each other tangentially (at isolated points), as two offsets that just
// touch do (no loop may pass through a point twice either way); THIN_OK,
// true boundary points with no region beyond them within tol (a part of the
// region of zero width, which trimming drops) are not required; ONE_SIDED,
// open input offset on one side: its closed loops follow the input's
// direction, not a nesting (there is no region), so their orientation is
// not checked, and isolated true boundary points (the raw offset touching
// the band within |d| from inside) are not required.
// joins: the options of an offset with miter or bevel joins, which lie off
// the |d| boundary by design: the distance and coverage tests are then
// check_joins', against the join oracle.
enum { TOUCH_OK = 1, THIN_OK = 2, ONE_SIDED = 4 };

void check_valid(const kerf_region *in, double d, double tol, const kerf_region *out, int flags = 0,
                 const kerf_trim_options *joins = nullptr)
{
    const bool joined = joins && (joins->join != KERF_JOIN_ROUND || (joins->outline && joins->cap != KERF_CAP_ROUND));
    const bool touch_ok = flags & TOUCH_OK, thin_ok = flags & THIN_OK;
    size_t nl = kerf_region_loop_count(out);
    bool closed_input = true;
    for (size_t i = 0; i < kerf_region_loop_count(in); ++i)
        closed_input = closed_input && kerf_curve_is_closed(kerf_region_loop(in, i));
    for (size_t i = 0; i < nl; ++i) {
        const kerf_curve *c = kerf_region_loop(out, i);
        kerf_intersection x[8];
        size_t n = 0, ns = kerf_curve_segment_count(c);
        REQUIRE(kerf_curve_self_intersect(c, tol * 1e-3, nullptr, x, 8, &n, nullptr) == KERF_OK);
        INFO("loop " << i << " crosses itself at " << (n ? x[0].point[0] : 0) << ", " << (n ? x[0].point[1] : 0));
        CHECK(n == 0);
        // no loop passes through one of its joints twice (a figure eight
        // touching itself at joints escapes the crossing test)
        if (kerf_curve_is_closed(c))
            for (size_t a = 0; a < ns; ++a)
                for (size_t b = a + 2; b < ns; ++b) {
                    if (a == 0 && b == ns - 1) continue;
                    kerf_bezier sa, sb;
                    double pa[2], pb[2];
                    kerf_curve_segment(c, a, &sa, nullptr, nullptr, nullptr);
                    kerf_curve_segment(c, b, &sb, nullptr, nullptr, nullptr);
                    kerf_bezier_eval(&sa, 1.0, pa, nullptr);
                    kerf_bezier_eval(&sb, 1.0, pb, nullptr);
                    INFO("loop " << i << " passes twice through (" << pa[0] << ", " << pa[1] << ")");
                    CHECK(std::hypot(pa[0] - pb[0], pa[1] - pb[1]) > tol * 1e-3);
                }
        for (size_t j = i + 1; j < nl; ++j) {
            const kerf_curve *e = kerf_region_loop(out, j);
            for (size_t a = 0; a < kerf_curve_segment_count(c); ++a)
                for (size_t b = 0; b < kerf_curve_segment_count(e); ++b) {
                    kerf_bezier sa, sb;
                    kerf_curve_segment(c, a, &sa, nullptr, nullptr, nullptr);
                    kerf_curve_segment(e, b, &sb, nullptr, nullptr, nullptr);
                    REQUIRE(kerf_bezier_intersect(&sa, &sb, tol * 1e-3, nullptr, x, 8, &n, nullptr) == KERF_OK);
                    for (size_t k = 0; k < n; ++k) {
                        INFO("loops " << i << " and " << j << " meet at (" << x[k].point[0] << ", " << x[k].point[1]
                                      << "), tangential " << x[k].tangential);
                        CHECK((touch_ok && x[k].tangential));
                    }
                }
        }
        // orientation by nesting: even depth counter-clockwise
        if (kerf_curve_is_closed(c) && !(flags & ONE_SIDED)) {
            double area;
            REQUIRE(kerf_region_loop_area(out, i, &area, nullptr) == KERF_OK);
            int depth = 0;
            for (size_t j = 0; j < nl; ++j)
                if (j != i && kerf_curve_is_closed(kerf_region_loop(out, j)) && inside(kerf_region_loop(out, j), c))
                    ++depth;
            INFO("loop " << i << " depth " << depth << " area " << area);
            CHECK((depth % 2 == 0 ? area > 0 : area < 0));
        }
        // every output point at distance |d| from the input
        for (size_t k = 0; k < kerf_curve_segment_count(c); ++k) {
            kerf_bezier s;
            kerf_curve_segment(c, k, &s, nullptr, nullptr, nullptr);
            for (int j = 0; j <= 20; ++j) {
                double q[2];
                kerf_bezier_eval(&s, j / 20.0, q, nullptr);
                if (joined) continue; // check_joins below
                double dist = distance_to_region(in, q);
                INFO("output point (" << q[0] << ", " << q[1] << ") at distance " << dist);
                CHECK(std::fabs(dist - std::fabs(d)) <= tol);
            }
        }
    }
    if (joined) {
        check_joins(in, d, tol, out, joins->join, joins->miter_limit, joins->outline, joins->cap);
        return;
    }
    // the true boundary is covered
    for (size_t i = 0; i < kerf_region_loop_count(in); ++i) {
        const kerf_curve *c = kerf_region_loop(in, i);
        double lo, hi;
        chain_domain(c, &lo, &hi);
        for (int j = 0; j <= 400; ++j) {
            double t = lo + (hi - lo) * j / 400.0;
            kerf_frame f;
            if (kerf_curve_offset_frame(c, d, t, &f, nullptr) != KERF_OK) continue;
            // on the boundary exactly when no input point is nearer than |d|
            // (up to the nearest-point solver's rounding); exact offset points
            // nearer than that lie inside swallowtails or overlaps, which the
            // trimming removes -- even those within tol of |d|, like the bottom
            // of a swallowtail just past the critical distance
            if (distance_to_region(in, f.point) < std::fabs(d) * (1 - 1e-10)) continue;
            // ... and, for closed input, on the side d points to: where input
            // loops touch, the offset of one lies inside the region of the
            // other at distance |d| from both
            if (closed_input && in_region(in, f.point) == (d > 0)) continue;
            if (flags & ONE_SIDED) {
                // one side of an open chain: the raw offset can touch the
                // boundary of the band within |d| at one point from inside
                // (a tangency with the other side's offset or an end
                // circle, which are not part of the output): an isolated
                // boundary point, not a stretch to cover
                bool isolated = true;
                for (double h : { -1e-3, 1e-3 }) {
                    kerf_frame g;
                    double th = std::min(hi, std::max(lo, t + h * (hi - lo)));
                    if (kerf_curve_offset_frame(c, d, th, &g, nullptr) == KERF_OK &&
                        !(distance_to_region(in, g.point) < std::fabs(d) - tol))
                        isolated = false;
                }
                if (isolated) continue;
            }
            if (thin_ok) {
                kerf_frame f0;
                REQUIRE(kerf_curve_offset_frame(c, 0.0, t, &f0, nullptr) == KERF_OK);
                double q[2] = { f.point[0] + (f.point[0] - f0.point[0]) / std::fabs(d) * tol,
                                f.point[1] + (f.point[1] - f0.point[1]) / std::fabs(d) * tol };
                if (distance_to_region(in, q) < std::fabs(d)) continue;
            }
            double e = distance_to_region(out, f.point);
            INFO("true boundary point (" << f.point[0] << ", " << f.point[1] << ") is " << e << " from the output");
            CHECK(e <= tol);
        }
    }
}

Region offset(const Region &in, double d, double tol, const kerf_trim_options &o)
{
    Region out;
    kerf_report rep = KERF_REPORT_INIT;
    kerf_status st = kerf_region_offset(in.r, d, tol, &o, nullptr, &out.r, &rep);
    INFO(rep.message);
    REQUIRE(st == KERF_OK);
    return out;
}

// Options with miter or bevel joins for the join oracle: the miter limit
// high enough for no miter to become a bevel (at spikes they reach far out).
kerf_trim_options joined_options(int join)
{
    kerf_trim_options o = KERF_TRIM_OPTIONS_INIT;
    o.join = join;
    o.miter_limit = 1e3;
    return o;
}

Region offset(const Region &in, double d, double tol, int join = KERF_JOIN_ROUND, double fillet = 0.0)
{
    kerf_trim_options o = KERF_TRIM_OPTIONS_INIT;
    o.join = join;
    o.fillet = fillet;
    return offset(in, d, tol, o);
}

// The outline (outline = 1) or one side (0) of open input, round caps.
Region stroke(const Region &in, double d, double tol, int outline)
{
    kerf_trim_options o = KERF_TRIM_OPTIONS_INIT;
    o.outline = outline;
    o.cap = KERF_CAP_ROUND;
    return offset(in, d, tol, o);
}

double total_area(const kerf_region *r)
{
    double s = 0;
    for (size_t i = 0; i < kerf_region_loop_count(r); ++i) {
        double a;
        REQUIRE(kerf_region_loop_area(r, i, &a, nullptr) == KERF_OK);
        s += a;
    }
    return s;
}

} // namespace

TEST_CASE("circles grow, shrink and vanish past their radius", "[trim][oracle]")
{
    for (bool ccw : { true, false }) {
        Region in = make_region({ closed_chain(circle(1, 1, 2, ccw)) });
        for (double d : { 1.0, -1.0, -1.9 }) {
            Region out = offset(in, d, 1e-7);
            REQUIRE(kerf_region_loop_count(out.r) == 1);
            CHECK(total_area(out.r) == Approx(M_PI * (2 + d) * (2 + d)).epsilon(1e-9));
            check_valid(in.r, d, 1e-7, out.r);
        }
        Region gone = offset(in, -2.5, 1e-7);
        CHECK(kerf_region_loop_count(gone.r) == 0);
    }
}

TEST_CASE("rounded rectangles and squares: joins and vanishing", "[trim][oracle]")
{
    Region rr = make_region({ closed_chain(rounded_rect(10, 6, 1)) });
    Region in1 = offset(rr, -1, 1e-7);
    REQUIRE(kerf_region_loop_count(in1.r) == 1);
    // the inner rectangle has sharp corners now: 8 x 4
    CHECK(total_area(in1.r) == Approx(8 * 4).epsilon(1e-9));
    check_valid(rr.r, -1, 1e-7, in1.r);
    Region out1 = offset(rr, 1, 1e-7);
    CHECK(total_area(out1.r) == Approx(12 * 8 - (4 - M_PI) * 4).epsilon(1e-9));
    check_valid(rr.r, 1, 1e-7, out1.r);
    Region gone = offset(rr, -3.2, 1e-7); // past the inradius 3
    CHECK(kerf_region_loop_count(gone.r) == 0);
    Region sq = make_region({ closed_chain({ line(0, 0, 4, 0), line(4, 0, 4, 4), line(4, 4, 0, 4), line(0, 4, 0, 0) }) });
    for (int join : { KERF_JOIN_ROUND, KERF_JOIN_MITER, KERF_JOIN_BEVEL }) {
        Region o = offset(sq, 0.5, 1e-7, join);
        double expect = join == KERF_JOIN_ROUND ? 16 + 8 + M_PI * 0.25 : (join == KERF_JOIN_MITER ? 25 : 16 + 8 + 0.5);
        INFO("join " << join);
        CHECK(total_area(o.r) == Approx(expect).epsilon(1e-9));
        if (join == KERF_JOIN_ROUND) check_valid(sq.r, 0.5, 1e-7, o.r);
    }
}

TEST_CASE("a region with an island: outer grows, the hole shrinks and vanishes", "[trim][oracle]")
{
    // both loops drawn counter-clockwise: the region orients the hole clockwise
    Region reg = make_region({ closed_chain(rounded_rect(10, 10, 1)),
                               closed_chain({ line(3, 3, 7, 3), line(7, 3, 7, 7), line(7, 7, 3, 7), line(3, 7, 3, 3) }) });
    double a;
    REQUIRE(kerf_region_loop_area(reg.r, 1, &a, nullptr) == KERF_OK);
    CHECK(a == Approx(-16).epsilon(1e-12));
    Region o = offset(reg, 0.5, 1e-7);
    REQUIRE(kerf_region_loop_count(o.r) == 2);
    check_valid(reg.r, 0.5, 1e-7, o.r);
    Region o2 = offset(reg, 2.5, 1e-7); // the 4 x 4 hole closes at 2
    CHECK(kerf_region_loop_count(o2.r) == 1);
    check_valid(reg.r, 2.5, 1e-7, o2.r);
    Region i1 = offset(reg, -1.0, 1e-7);
    REQUIRE(kerf_region_loop_count(i1.r) == 2);
    check_valid(reg.r, -1.0, 1e-7, i1.r);
}

TEST_CASE("outer offsets of two profiles merge", "[trim][oracle]")
{
    Region two = make_region({ closed_chain(circle(0, 0, 1)), closed_chain(circle(3, 0, 1)) });
    Region apart = offset(two, 0.4, 1e-7);
    CHECK(kerf_region_loop_count(apart.r) == 2);
    Region merged = offset(two, 0.8, 1e-7);
    REQUIRE(kerf_region_loop_count(merged.r) == 1);
    check_valid(two.r, 0.8, 1e-7, merged.r);
}

// A closed periodic cubic B-spline star: `lobes` repetitions of the radius
// pattern, control points evenly spaced in angle (radii jittered if random).
static kerf_curve *star(Rng &r, int lobes, const std::vector<double> &pattern, bool random)
{
    kt::Spline s;
    s.degree = 3;
    s.periodic = true;
    int n = lobes * (int)pattern.size();
    for (int i = 0; i < n; ++i) {
        double a = 2 * M_PI * (i + 0.5) / n, rad = pattern[i % pattern.size()] * (random ? r.uniform(0.8, 1.2) : 1.0);
        s.pts.push_back(rad * std::cos(a));
        s.pts.push_back(rad * std::sin(a));
    }
    for (int i = 0; i <= n; ++i) s.knots.push_back(i);
    kerf_bspline v = s.view();
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_bspline(&v, nullptr, &c, nullptr) == KERF_OK);
    return c;
}

TEST_CASE("loop areas: exact over integral segments, against a fine polygon over a B-spline star", "[trim][oracle]")
{
    // a 3 x 2 rectangle of lines; a clockwise one is oriented by the region
    Region rect = make_region({ closed_chain({ line(0, 0, 3, 0), line(3, 0, 3, 2), line(3, 2, 0, 2), line(0, 2, 0, 0) }) });
    double a;
    REQUIRE(kerf_region_loop_area(rect.r, 0, &a, nullptr) == KERF_OK);
    CHECK(a == Approx(6).epsilon(1e-15));
    // a circle of rational quadratic arcs (quadrature of N / w^2)
    Region disc = make_region({ closed_chain(circle(1, -2, 2.5)) });
    REQUIRE(kerf_region_loop_area(disc.r, 0, &a, nullptr) == KERF_OK);
    CHECK(a == Approx(M_PI * 6.25).epsilon(1e-12));
    // small loops far from the origin: the area does not take the rounding
    // of x y' - y x' at their distance (a square 1e-6 across at 1e4 came
    // out 1e-6 off relative)
    Region far_sq = make_region({ closed_chain({ line(1e4, 1e4, 1e4 + 1e-6, 1e4), line(1e4 + 1e-6, 1e4, 1e4 + 1e-6, 1e4 + 1e-6),
                                                 line(1e4 + 1e-6, 1e4 + 1e-6, 1e4, 1e4 + 1e-6), line(1e4, 1e4 + 1e-6, 1e4, 1e4) }) });
    REQUIRE(kerf_region_loop_area(far_sq.r, 0, &a, nullptr) == KERF_OK);
    double side = (1e4 + 1e-6) - 1e4; // the square's side as stored
    CHECK(a == Approx(side * side).epsilon(1e-9));
    // a star B-spline (cubic segments): the shoelace area of 20 000 points
    // per segment differs from the true area by O(1/N^2) ~ 1e-9 relative
    Rng r(67);
    Region st = make_region({ star(r, 5, { 2.0, 4.0, 4.5 }, true) });
    REQUIRE(kerf_region_loop_area(st.r, 0, &a, nullptr) == KERF_OK);
    const kerf_curve *c = kerf_region_loop(st.r, 0);
    double shoelace = 0.0, prev[2] = { 0, 0 }, first[2] = { 0, 0 };
    const int N = 20000;
    bool have = false;
    for (size_t i = 0; i < kerf_curve_segment_count(c); ++i) {
        kerf_bezier seg;
        REQUIRE(kerf_curve_segment(c, i, &seg, nullptr, nullptr, nullptr) == KERF_OK);
        int failed = 0;
        for (int k = 0; k < N; ++k) {
            double q[2];
            if (kerf_bezier_eval(&seg, (double)k / N, q, nullptr) != KERF_OK) ++failed;
            if (have) shoelace += 0.5 * (prev[0] * q[1] - prev[1] * q[0]);
            else {
                first[0] = q[0];
                first[1] = q[1];
            }
            prev[0] = q[0];
            prev[1] = q[1];
            have = true;
        }
        REQUIRE(failed == 0);
    }
    shoelace += 0.5 * (prev[0] * first[1] - prev[1] * first[0]);
    CHECK(a > 0);
    CHECK(a == Approx(shoelace).epsilon(1e-8));
}

TEST_CASE("a star-shaped closed B-spline offset inward splits into one loop per lobe", "[trim][oracle]")
{
    Rng r(61);
    // five fat petals on thin stems: shrinking pinches the stems (five petals
    // and the centre: six loops), the centre vanishes (five), then the petals
    Region st = make_region({ star(r, 5, { 0.8, 6, 8, 6, 0.8 }, false) });
    std::vector<size_t> counts;
    double split_at = 0;
    for (double d = -0.1; d > -3.0; d -= 0.1) {
        Region out = offset(st, d, 1e-6);
        size_t n = kerf_region_loop_count(out.r);
        counts.push_back(n);
        if (n == 5 && split_at == 0) {
            split_at = d;
            check_valid(st.r, d, 1e-6, out.r);
            // by symmetry the five loops have equal areas
            double a0;
            REQUIRE(kerf_region_loop_area(out.r, 0, &a0, nullptr) == KERF_OK);
            for (size_t i = 1; i < 5; ++i) {
                double ai;
                REQUIRE(kerf_region_loop_area(out.r, i, &ai, nullptr) == KERF_OK);
                CHECK(ai == Approx(a0).epsilon(1e-6));
            }
        }
    }
    std::string seq0;
    for (size_t n : counts) seq0 += std::to_string(n) + " ";
    INFO("first five-loop distance " << split_at << ", loop counts " << seq0);
    CHECK(split_at < 0);
    CHECK(counts.front() == 1);
    CHECK(counts.back() == 0);
    std::string seq;
    for (size_t n : counts) seq += std::to_string(n) + " ";
    INFO("loop counts " << seq);
    for (size_t n : counts) CHECK((n == 0 || n == 1 || n == 5 || n == 6));
    Region mild = offset(st, -0.2, 1e-6);
    CHECK(kerf_region_loop_count(mild.r) == 1);
    check_valid(st.r, -0.2, 1e-6, mild.r);
}

TEST_CASE("the trimmed parabola offset of seed 002 (Figure 13.8)", "[trim][oracle]")
{
    Region in = parabola_region();
    Region out = offset(in, -0.8, 1e-7);
    REQUIRE(kerf_region_loop_count(out.r) == 1);
    const kerf_curve *o = kerf_region_loop(out.r, 0);
    CHECK(kerf_curve_is_closed(o) == 0);
    // the swallowtail is gone: the corner of the trimmed offset is the double point (0, t^2 + 1/2)
    double tc = std::sqrt(4 * 0.64 - 1) / 2, corner[2] = { 0, tc * tc + 0.5 };
    CHECK(distance_to_region(out.r, corner) < 1e-7);
    double below[2] = { 0, 0.8 }; // the vertex of the raw swallowtail at (0, 0 + 0.8): trimmed away
    CHECK(distance_to_region(out.r, below) > 0.05);
    check_valid(in.r, -0.8, 1e-7, out.r);
}

TEST_CASE("a fillet rounds the trimmed parabola's corner with the exact tangent circle", "[trim][oracle][fillet]")
{
    // The fillet of radius rho at the corner on x = 0 is centred where the
    // parabola's offset at distance 0.8 + rho crosses itself: (0, t'^2 + 1/2)
    // with t' = sqrt(4 (0.8 + rho)^2 - 1) / 2, and touches the two branches of
    // the 0.8-offset at their points of parameter -t' and t'.
    Region in = parabola_region();
    const double d = -0.8, tol = 1e-7;
    for (double rho : { 0.02, 0.1, 0.3 }) {
        INFO("rho " << rho);
        Region out = offset(in, d, tol, KERF_JOIN_ROUND, rho);
        REQUIRE(kerf_region_loop_count(out.r) == 1);
        const kerf_curve *o = kerf_region_loop(out.r, 0);
        double D = 0.8 + rho, tq = std::sqrt(4 * D * D - 1) / 2, centre[2] = { 0, tq * tq + 0.5 };
        // the arc: the rational quadratics at radius rho from the centre.  The
        // fillet touches the approximated offset (within tol / 2 of the exact
        // one), so centre and tangent points agree to a few tol.
        const double close = 10 * tol;
        size_t arcs = 0;
        double ends[2][2] = { { 0, 0 }, { 0, 0 } };
        std::vector<bool> is_arc(kerf_curve_segment_count(o), false);
        for (size_t k = 0; k < kerf_curve_segment_count(o); ++k) {
            kerf_bezier s;
            kerf_curve_segment(o, k, &s, nullptr, nullptr, nullptr);
            if (!s.weights || s.degree != 2) continue;
            double worst = 0;
            for (int j = 0; j <= 20; ++j) {
                double q[2];
                kerf_bezier_eval(&s, j / 20.0, q, nullptr);
                worst = std::max(worst, std::fabs(std::hypot(q[0] - centre[0], q[1] - centre[1]) - rho));
            }
            CHECK(worst < close);
            if (worst >= close) continue;
            is_arc[k] = true;
            if (arcs == 0) kerf_bezier_eval(&s, 0.0, ends[0], nullptr);
            kerf_bezier_eval(&s, 1.0, ends[1], nullptr);
            ++arcs;
        }
        REQUIRE(arcs >= 1);
        // tangent continuity at every joint of the filleted chain
        for (size_t k = 0; k + 1 < kerf_curve_segment_count(o); ++k) {
            int32_t g = -1;
            REQUIRE(kerf_curve_continuity(o, k, 1e-9, 1e-6, &g, nullptr) == KERF_OK);
            INFO("joint " << k);
            CHECK(g >= KERF_G1);
        }
        // the tangent points: the 0.8-offset at parameters -t' and t' (u = (t + 1) / 2)
        for (int side = 0; side < 2; ++side) {
            double t = side == 0 ? -tq : tq;
            kerf_frame f;
            REQUIRE(kerf_curve_offset_frame(kerf_region_loop(in.r, 0), d, (t + 1) / 2, &f, nullptr) == KERF_OK);
            double best = std::min(std::hypot(ends[0][0] - f.point[0], ends[0][1] - f.point[1]),
                                   std::hypot(ends[1][0] - f.point[0], ends[1][1] - f.point[1]));
            CHECK(best < close);
        }
        // off the fillet the output is the trimmed offset; on it no point
        // comes closer to the input than |d|
        for (size_t k = 0; k < kerf_curve_segment_count(o); ++k) {
            kerf_bezier s;
            kerf_curve_segment(o, k, &s, nullptr, nullptr, nullptr);
            for (int j = 0; j <= 20; ++j) {
                double q[2];
                kerf_bezier_eval(&s, j / 20.0, q, nullptr);
                double dist = distance_to_region(in.r, q);
                INFO("point (" << q[0] << ", " << q[1] << ") at distance " << dist);
                if (is_arc[k])
                    CHECK(dist >= 0.8 - tol);
                else
                    CHECK(std::fabs(dist - 0.8) <= tol);
            }
        }
    }
}

TEST_CASE("fillets: too large to fit stays sharp; rounded-star inner offsets; bad radius", "[trim][fillet][badinput]")
{
    Region in = parabola_region();
    // a radius whose tangent points lie beyond the ends of the branches
    Region sharp = offset(in, -0.8, 1e-7, KERF_JOIN_ROUND, 50.0);
    Region plain = offset(in, -0.8, 1e-7);
    REQUIRE(kerf_region_loop_count(sharp.r) == 1);
    CHECK(kerf_curve_segment_count(kerf_region_loop(sharp.r, 0)) ==
          kerf_curve_segment_count(kerf_region_loop(plain.r, 0)));
    // version-1 callers get no fillet; a negative or NaN radius is refused
    kerf_trim_options o = KERF_TRIM_OPTIONS_INIT;
    kerf_region *r = nullptr;
    kerf_report rep = KERF_REPORT_INIT;
    o.fillet = -1.0;
    CHECK(kerf_region_offset(in.r, -0.8, 1e-7, &o, nullptr, &r, &rep) == KERF_ERR_INVALID);
    CHECK(r == nullptr);
    o.fillet = std::nan("");
    CHECK(kerf_region_offset(in.r, -0.8, 1e-7, &o, nullptr, &r, &rep) == KERF_ERR_INVALID);
    o.fillet = 0.1;
    o.version = 1;
    REQUIRE(kerf_region_offset(in.r, -0.8, 1e-7, &o, nullptr, &r, &rep) == KERF_OK);
    CHECK(kerf_curve_segment_count(kerf_region_loop(r, 0)) == kerf_curve_segment_count(kerf_region_loop(plain.r, 0)));
    kerf_region_free(r);
    o.version = 3;
    r = nullptr;
    CHECK(kerf_region_offset(in.r, -0.8, 1e-7, &o, nullptr, &r, &rep) == KERF_ERR_VERSION);
    CHECK(r == nullptr);
    // a tolerance as large as the distance is refused (--tol 0.5 at d = 0.1
    // made the offset vanish, with exit 0)
    CHECK(kerf_region_offset(in.r, -0.8, 0.8, nullptr, nullptr, &r, &rep) == KERF_ERR_INVALID);
    CHECK(std::strstr(rep.message, "|d|") != nullptr);
    CHECK(r == nullptr);
    // a star's inward offset: every corner the trimming leaves is rounded, so
    // each loop is G1 at every joint, and no point is closer than |d|
    Rng rng(7);
    Region st = make_region({ star(rng, 5, { 2, 4, 4.5 }, true) });
    Region f = offset(st, -0.9, 1e-5, KERF_JOIN_ROUND, 0.05);
    REQUIRE(kerf_region_loop_count(f.r) >= 1);
    for (size_t i = 0; i < kerf_region_loop_count(f.r); ++i) {
        const kerf_curve *lp = kerf_region_loop(f.r, i);
        size_t n = kerf_curve_segment_count(lp);
        for (size_t k = 0; k < n; ++k) {
            int32_t g = -1;
            REQUIRE(kerf_curve_continuity(lp, k, 1e-6, 1e-6, &g, nullptr) == KERF_OK);
            INFO("loop " << i << " joint " << k);
            CHECK(g >= KERF_G1);
            kerf_bezier s;
            kerf_curve_segment(lp, k, &s, nullptr, nullptr, nullptr);
            for (int j = 0; j <= 10; ++j) {
                double q[2];
                kerf_bezier_eval(&s, j / 10.0, q, nullptr);
                CHECK(distance_to_region(st.r, q) >= 0.9 - 1.05e-5);
            }
        }
    }
}

TEST_CASE("random star-like closed B-splines, inward and outward, pass the checker", "[trim][property]")
{
    Rng r(62);
    for (int trial = 0; trial < 6; ++trial) {
        Region st = make_region({ star(r, 3 + trial % 3, { 2, 4, 4.5 }, true) });
        // d = -0.9 on trial 0 at tol 1e-4: a swallowtail about 1.3 tol deep that
        // a single middle-point distance test kept as a loop of its own
        for (double d : { -0.5, 0.7, -0.9 })
            for (double tol : { 1e-4, 1e-6 }) {
                INFO("trial " << trial << " d " << d << " tol " << tol);
                Region out = offset(st, d, tol);
                REQUIRE(kerf_region_loop_count(out.r) >= 1);
                check_valid(st.r, d, tol, out.r);
            }
    }
}

// A closed chain with G0 corners: n vertices around the origin (radii
// 2..4.5, angles jittered), each edge a line or a cubic bulging to either
// side by up to a quarter of its length.  Drawn clockwise or not at random.
static kerf_curve *cornered(Rng &r, int n)
{
    std::vector<double> vx, vy;
    for (int i = 0; i < n; ++i) {
        double a = 2 * M_PI * (i + r.uniform(-0.3, 0.3)) / n, rad = r.uniform(2.0, 4.5);
        vx.push_back(rad * std::cos(a));
        vy.push_back(rad * std::sin(a));
    }
    bool cw = r.uniform() < 0.5;
    std::vector<kt::Seg> segs;
    for (int k = 0; k < n; ++k) {
        int i = cw ? n - 1 - k : k, j = cw ? (i + n - 1) % n : (i + 1) % n;
        double dx = vx[j] - vx[i], dy = vy[j] - vy[i];
        kt::Seg sg;
        if (r.uniform() < 0.3) {
            sg = line(vx[i], vy[i], vx[j], vy[j]);
        } else {
            double b1 = r.uniform(-0.25, 0.25), b2 = r.uniform(-0.25, 0.25);
            sg.degree = 3;
            sg.pts = { vx[i], vy[i], vx[i] + dx / 3 - b1 * dy, vy[i] + dy / 3 + b1 * dx,
                       vx[i] + 2 * dx / 3 - b2 * dy, vy[i] + 2 * dy / 3 + b2 * dx, vx[j], vy[j] };
        }
        segs.push_back(sg);
    }
    return closed_chain(segs);
}

// cornered(), or nullptr when a bulge crossed another edge (not a profile).
static kerf_curve *cornered_profile(Rng &r, int n)
{
    kerf_curve *c = cornered(r, n);
    kerf_intersection x[4];
    size_t nx = 0;
    REQUIRE(kerf_curve_self_intersect(c, 1e-9, nullptr, x, 4, &nx, nullptr) == KERF_OK);
    if (nx == 0) return c;
    kerf_curve_free(c);
    return nullptr;
}

TEST_CASE("random closed chains with corners and miter or bevel joins pass the checker", "[trim][property]")
{
    Rng r(64);
    int tested = 0;
    for (int trial = 0; trial < 10; ++trial) {
        kerf_curve *c = cornered_profile(r, 5 + trial % 4);
        if (!c) continue;
        Region in = make_region({ c });
        for (int join : { KERF_JOIN_MITER, KERF_JOIN_BEVEL })
            for (double d : { -0.6, -0.25, 0.4, 1.3 }) {
                double tol = trial % 2 ? 1e-4 : 1e-6;
                INFO("trial " << trial << " join " << join << " d " << d << " tol " << tol);
                kerf_trim_options o = joined_options(join);
                Region out = offset(in, d, tol, o);
                check_valid(in.r, d, tol, out.r, 0, &o);
                ++tested;
            }
    }
    CHECK(tested >= 60);
}

// A crescent: the lower arc of the circle of radius 2 about the origin and,
// back between its ends A, B = (-+1.6, 1.2), the lower arc of radius 1.7
// about (0, 1.2 + sqrt(0.33)); its tips are corners.  Offset outward by more
// than 1.7 the inner arc's offset runs backwards next to the tips; a
// circular arc's evolute is its centre, where the end normals cross and
// bound the band (trimming.md, step 2).
TEST_CASE("a crescent's tips with miter and bevel joins pass the join oracle", "[trim][oracle]")
{
    // the big arc from A counter-clockwise through the bottom to B, in four;
    // the small one from B clockwise through its bottom back to A, in two
    double yc = 1.2 + std::sqrt(0.33), a0 = std::atan2(1.2 - yc, 1.6), a1 = -M_PI - a0;
    double b0 = std::atan2(1.2, -1.6), b1 = std::atan2(1.2, 1.6) + 2 * M_PI;
    std::vector<kt::Seg> segs;
    for (int k = 0; k < 4; ++k) segs.push_back(arc(0, 0, 2, b0 + k * (b1 - b0) / 4, b0 + (k + 1) * (b1 - b0) / 4));
    for (int k = 0; k < 2; ++k) segs.push_back(arc(0, yc, 1.7, a0 + k * (a1 - a0) / 2, a0 + (k + 1) * (a1 - a0) / 2));
    Region in = make_region({ closed_chain(segs) });
    for (int join : { KERF_JOIN_MITER, KERF_JOIN_BEVEL })
        for (double d : { -0.3, 0.5, 1.0, 2.0, 2.6 }) {
            INFO("join " << join << " d " << d);
            kerf_trim_options o = joined_options(join);
            Region out = offset(in, d, 1e-6, o);
            check_valid(in.r, d, 1e-6, out.r, 0, &o);
        }
}

// The same with ellipses, whose evolutes are curves (rational sextics for
// the conic arcs): the outer arc of x^2/2.4^2 + y^2/2^2 = 1 from the left
// tip counter-clockwise through its bottom to the right one, and back the
// arc of the ellipse with semi-axes 1.9, 1.2 about (0, 1.3) through its
// bottom; its radius of curvature runs from 3 at the bottom to 0.76, so
// grown by 0.8 to 2.6 the inner arc's offset runs backwards next to the
// tips, ever further.  Before its evolute was a piece, the bevel joins left
// open chains from d = 0.8 on.
TEST_CASE("an elliptic crescent's tips with miter and bevel joins pass the join oracle", "[trim][oracle]")
{
    const double ai = 1.9, bi = 1.2, yc = 1.3;
    // the tips: the inner ellipse's parameter t where it meets the outer one
    auto f = [&](double t) {
        double x = ai * std::cos(t), y = yc + bi * std::sin(t);
        return x * x / (2.4 * 2.4) + y * y / 4.0 - 1.0;
    };
    double lo = -M_PI / 2, hi = 0.0; // f(-pi/2) < 0 < f(0)
    REQUIRE(f(lo) < 0);
    REQUIRE(f(hi) > 0);
    for (int it = 0; it < 200; ++it) (f(0.5 * (lo + hi)) < 0 ? lo : hi) = 0.5 * (lo + hi);
    double t1 = 0.5 * (lo + hi), x = ai * std::cos(t1), y = yc + bi * std::sin(t1);
    double s0 = std::atan2(y / 2.0, -x / 2.4), s1 = std::atan2(y / 2.0, x / 2.4) + 2 * M_PI;
    double a0 = t1, a1 = -M_PI - t1;
    std::vector<kt::Seg> segs;
    for (int k = 0; k < 4; ++k)
        segs.push_back(kt::ellipse_arc(0, 0, 2.4, 2.0, s0 + k * (s1 - s0) / 4, s0 + (k + 1) * (s1 - s0) / 4));
    for (int k = 0; k < 2; ++k)
        segs.push_back(kt::ellipse_arc(0, yc, ai, bi, a0 + k * (a1 - a0) / 2, a0 + (k + 1) * (a1 - a0) / 2));
    Region in = make_region({ closed_chain(segs) });
    for (int join : { KERF_JOIN_MITER, KERF_JOIN_BEVEL })
        for (double d : { -0.3, 0.8, 1.3, 2.0, 2.6 }) {
            INFO("join " << join << " d " << d);
            kerf_trim_options o = joined_options(join);
            Region out = offset(in, d, 1e-6, o); // KERF_OK: no "open chains" warning
            check_valid(in.r, d, 1e-6, out.r, 0, &o);
        }
}

// An arc of the ellipse (2 cos t, 0.6 sin t) across its vertex t = 0
// (radius of curvature 0.18 there), cut at t = 0 and 0.3, stroked with butt
// and square caps: at its start t = -0.3 the offset inside already runs
// backwards, and the band's edge runs from the cap along the evolute,
// through both G1 joints, to the cusp in the last segment.  The evolute of
// the middle segment, next to no cap or corner, was missing until the
// flags that ask for evolutes ran on across G1 joints where the offset
// still turns back there (the butt cap at d = 0.5 failed the oracle).
TEST_CASE("an ellipse arc across its vertex stroked with butt and square caps passes the join oracle", "[trim][oracle]")
{
    std::vector<kt::Seg> segs;
    segs.push_back(kt::ellipse_arc(0, 0, 2.0, 0.6, -0.3, 0.0));
    segs.push_back(kt::ellipse_arc(0, 0, 2.0, 0.6, 0.0, 0.3));
    segs.push_back(kt::ellipse_arc(0, 0, 2.0, 0.6, 0.3, 1.4));
    Region in = make_region({ chain(segs, false) });
    for (int cap : { KERF_CAP_BUTT, KERF_CAP_SQUARE })
        for (double d : { 0.5, 1.0, 1.5, 2.0 }) {
            kerf_trim_options o = joined_options(KERF_JOIN_BEVEL);
            o.outline = 1;
            o.cap = cap;
            INFO("cap " << cap << " d " << d);
            Region out = offset(in, d, 1e-6, o);
            check_valid(in.r, d, 1e-6, out.r, 0, &o);
        }
}

// Input loops that cross are not a region (kerf_region_from_curves: they may
// touch, not cross).  Grown, two overlapping unit circles merge into their
// union's offset; shrunk by 0.3 the interior arcs' offsets break the loops,
// and the warning names the cause: the crossing, at (0.6, 0.8) exactly.
// The area enclosed by circular arcs about c of radius R from angle a0 to a1
// (counter-clockwise where a1 > a0): its part of (1/2) closed-integral of
// x dy - y dx.
static double arc_area(double cx, double cy, double R, double a0, double a1)
{
    return 0.5 * (R * R * (a1 - a0) + R * (cx * (std::sin(a1) - std::sin(a0)) - cy * (std::cos(a1) - std::cos(a0))));
}

TEST_CASE("crossing input loops are offset as their union", "[trim][oracle]")
{
    const double tol = 1e-6, t = std::atan2(0.8, 0.6);
    // two unit circles 1.2 apart, crossing at P = (0.6, +-0.8), the second
    // drawn either way round: grown, the union of the two circles of radius
    // 1.3; shrunk by 0.3, arcs of radius 0.7 about the centres and of 0.3
    // about P (the union's inner corners), tangent where they meet
    const double grown = 2 * M_PI * 1.69 - (2 * 1.69 * std::acos(0.6 / 1.3) - 0.6 * std::sqrt(4 * 1.69 - 1.44));
    const double shrunk = arc_area(0, 0, 0.7, t, 2 * M_PI - t) + arc_area(0.6, -0.8, 0.3, M_PI - t, t) +
                          arc_area(1.2, 0, 0.7, t - M_PI, M_PI - t) + arc_area(0.6, 0.8, 0.3, -t, t - M_PI);
    // the union's boundary, densely sampled: the arc of each circle outside
    // the other disc
    std::vector<std::array<double, 2>> edge;
    for (int k = 0; k <= 40000; ++k) {
        double a = t + (2 * M_PI - 2 * t) * k / 40000.0;
        edge.push_back({ std::cos(a), std::sin(a) });
        edge.push_back({ 1.2 - std::cos(a), std::sin(a) });
    }
    auto to_edge = [&](const double *q) {
        double best = HUGE_VAL;
        for (const auto &e : edge) best = std::min(best, std::hypot(q[0] - e[0], q[1] - e[1]));
        return best;
    };
    for (bool ccw : { true, false }) {
        INFO("second circle " << (ccw ? "counter-clockwise" : "clockwise"));
        Region in = make_region({ closed_chain(circle(0, 0, 1)), closed_chain(circle(1.2, 0, 1, ccw)) });
        Region g = offset(in, 0.3, tol); // KERF_OK
        REQUIRE(kerf_region_loop_count(g.r) == 1);
        CHECK(total_area(g.r) == Approx(grown).epsilon(1e-6));
        Region s = offset(in, -0.3, tol);
        REQUIRE(kerf_region_loop_count(s.r) == 1);
        CHECK(total_area(s.r) == Approx(shrunk).epsilon(1e-6));
        for (Region *r : { &g, &s }) {
            const kerf_curve *c = kerf_region_loop(r->r, 0);
            double worst = 0;
            for (size_t i = 0; i < kerf_curve_segment_count(c); ++i) {
                kerf_bezier b;
                REQUIRE(kerf_curve_segment(c, i, &b, nullptr, nullptr, nullptr) == KERF_OK);
                for (int j = 0; j <= 16; ++j) {
                    double q[2];
                    REQUIRE(kerf_bezier_eval(&b, j / 16.0, q, nullptr) == KERF_OK);
                    worst = std::max(worst, std::fabs(to_edge(q) - 0.3));
                }
            }
            CHECK(worst <= tol);
        }
        // the shrunk union's corner arc: its lowest point (0.6, 0.5) is on it
        double q[2] = { 0.6, 0.5 };
        CHECK(distance_to_region(s.r, q) <= tol);
    }
    // a circle inside the lens crosses nothing: taken as it is, nested anew
    // with the union, it stays a hole (grown by 0.05)
    Region lens = make_region(
        { closed_chain(circle(0, 0, 1)), closed_chain(circle(1.2, 0, 1)), closed_chain(circle(0.6, 0, 0.1)) });
    Region l2 = offset(lens, -0.05, tol);
    REQUIRE(kerf_region_loop_count(l2.r) == 2);
    double a0 = 0, a1 = 0;
    REQUIRE(kerf_region_loop_area(l2.r, 0, &a0, nullptr) == KERF_OK);
    REQUIRE(kerf_region_loop_area(l2.r, 1, &a1, nullptr) == KERF_OK);
    CHECK(std::min(a0, a1) == Approx(-M_PI * 0.15 * 0.15).epsilon(1e-6));
    // a bowtie, one loop crossing itself at (1, 1): its two right isosceles
    // triangles (legs sqrt 2, inradius r = sqrt 2 - 1), shrunk, are their
    // inner parallels, area ((r - 0.1) / r)^2 each; grown, one loop; both
    // pass the checker (every edge bounds the filled set)
    Region bow = make_region({ closed_chain({ line(0, 0, 2, 2), line(2, 2, 2, 0), line(2, 0, 0, 2), line(0, 2, 0, 0) }) });
    const double r = std::sqrt(2.0) - 1;
    Region in2 = offset(bow, -0.1, tol);
    REQUIRE(kerf_region_loop_count(in2.r) == 2);
    CHECK(total_area(in2.r) == Approx(2 * std::pow((r - 0.1) / r, 2)).epsilon(1e-9));
    check_valid(bow.r, -0.1, tol, in2.r);
    Region out2 = offset(bow, 0.1, tol);
    CHECK(kerf_region_loop_count(out2.r) == 1);
    check_valid(bow.r, 0.1, tol, out2.r);
    // disjoint and touching loops are read as they are (no union)
    Region apart = make_region({ closed_chain(circle(0, 0, 1)), closed_chain(circle(3, 0, 1)) });
    Region a2 = offset(apart, -0.3, tol);
    CHECK(kerf_region_loop_count(a2.r) == 2);
}

// The set circles bound as kerf reads crossing loops, and the exact distance
// to its boundary.  Each disc is a shape or a hole by the parity of the
// discs that contain it whole (that it does not cross); a point is in the
// set when the shapes holding it outnumber the holes.  Circle i is boundary
// at q where the count with disc i and without it lie on either side of 0;
// the nearest point of circle i's boundary arcs is q's radial projection
// when that is boundary, else an end of an arc: a crossing of two circles
// with the set on some of its four sides and not on others.
struct DiscSet {
    std::vector<std::array<double, 3>> c; // centre, radius
    std::vector<int> role;
    std::vector<std::array<double, 2>> corners;
    int count(const double *p, size_t skip = (size_t)-1) const
    {
        int n = 0;
        for (size_t j = 0; j < c.size(); ++j)
            if (j != skip && std::hypot(p[0] - c[j][0], p[1] - c[j][1]) < c[j][2]) n += role[j];
        return n;
    }
    bool inside(const double *p) const { return count(p) > 0; }
    bool on_circle_boundary(const double *q, size_t i) const
    {
        int g = count(q, i);
        return (g > 0) != (g + role[i] > 0);
    }
    void build()
    {
        role.assign(c.size(), 1);
        for (size_t i = 0; i < c.size(); ++i) {
            int depth = 0;
            for (size_t j = 0; j < c.size(); ++j)
                if (j != i && std::hypot(c[i][0] - c[j][0], c[i][1] - c[j][1]) + c[i][2] < c[j][2]) ++depth;
            role[i] = depth % 2 ? -1 : 1;
        }
        for (size_t i = 0; i < c.size(); ++i)
            for (size_t j = i + 1; j < c.size(); ++j) {
                double dx = c[j][0] - c[i][0], dy = c[j][1] - c[i][1], L = std::hypot(dx, dy);
                if (L >= c[i][2] + c[j][2] || L <= std::fabs(c[i][2] - c[j][2])) continue;
                double a = (L * L + c[i][2] * c[i][2] - c[j][2] * c[j][2]) / (2 * L), h = std::sqrt(c[i][2] * c[i][2] - a * a);
                for (int s : { -1, 1 }) {
                    double p[2] = { c[i][0] + a * dx / L - s * h * dy / L, c[i][1] + a * dy / L + s * h * dx / L };
                    // the four regions about the crossing: in or out of each circle
                    int in = 0;
                    double ni[2] = { (p[0] - c[i][0]) / c[i][2], (p[1] - c[i][1]) / c[i][2] };
                    double nj[2] = { (p[0] - c[j][0]) / c[j][2], (p[1] - c[j][1]) / c[j][2] };
                    for (int si : { -1, 1 })
                        for (int sj : { -1, 1 }) {
                            double q[2] = { p[0] + 1e-7 * (si * ni[0] + sj * nj[0]), p[1] + 1e-7 * (si * ni[1] + sj * nj[1]) };
                            in += inside(q);
                        }
                    if (in > 0 && in < 4) corners.push_back({ p[0], p[1] });
                }
            }
    }
    double distance(const double *p) const
    {
        double best = HUGE_VAL;
        for (size_t i = 0; i < c.size(); ++i) {
            double dx = p[0] - c[i][0], dy = p[1] - c[i][1], L = std::hypot(dx, dy);
            if (L == 0) continue;
            double q[2] = { c[i][0] + c[i][2] * dx / L, c[i][1] + c[i][2] * dy / L };
            if (on_circle_boundary(q, i)) best = std::min(best, std::fabs(L - c[i][2]));
        }
        for (const auto &x : corners) best = std::min(best, std::hypot(p[0] - x[0], p[1] - x[1]));
        return best;
    }
};

TEST_CASE("crossing loops run out of memory cleanly at every allocation", "[trim][badinput]")
{
    // the union's path allocates at many points: each failure is
    // KERF_ERR_NOMEM with no result and nothing leaked, or (where the
    // allocation was not needed) the right result -- never a wrong one
    std::vector<kerf_curve *> cs = { closed_chain(circle(0, 0, 1)), closed_chain(circle(1.2, 0, 1)) };
    double ref = 0;
    {
        Region in = make_region({ closed_chain(circle(0, 0, 1)), closed_chain(circle(1.2, 0, 1)) });
        Region out = offset(in, -0.3, 1e-6);
        ref = total_area(out.r);
    }
    int nomem = 0;
    for (long k = 0;; ++k) {
        kt::Counting cnt;
        cnt.fail_after = k;
        kerf_allocator a = cnt.allocator();
        kerf_region *in = nullptr, *out = nullptr;
        kerf_status st = kerf_region_from_curves(cs.size(), cs.data(), 1e-9, &a, &in, nullptr);
        if (st == KERF_OK) {
            kerf_report rep = KERF_REPORT_INIT;
            out = reinterpret_cast<kerf_region *>(&cnt);
            st = kerf_region_offset(in, -0.3, 1e-6, nullptr, &a, &out, &rep);
            INFO("failing at allocation " << k << ": " << rep.message);
            if (st == KERF_OK) {
                CHECK(total_area(out) == Approx(ref).epsilon(1e-12));
            } else {
                CHECK(st == KERF_ERR_NOMEM);
                CHECK(out == nullptr);
                ++nomem;
            }
        } else {
            CHECK(st == KERF_ERR_NOMEM);
            CHECK(in == nullptr);
            ++nomem;
        }
        kerf_region_free(out);
        kerf_region_free(in);
        CHECK(cnt.allocs == cnt.frees);
        if (st == KERF_OK && cnt.allocs < k) break; // no allocation failed
        if (k > 100000) break;
    }
    CHECK(nomem > 50);
    for (kerf_curve *c : cs) kerf_curve_free(c);
}

// An offset of a filled set checked against an exact model of the set
// (DiscSet, PolySet: distance() to its boundary, inside()): closed loops
// that do not cross themselves, every output point within tol of distance
// |d| from the set's boundary and on the side d points to, and every
// candidate true boundary point the model puts at |d| on that side within
// tol of the output.
template <class Model>
void check_against(const Model &u, const kerf_region *out, double d, double tol,
                   const std::vector<std::array<double, 2>> &candidates)
{
    size_t nl = kerf_region_loop_count(out), checked = 0;
    double worst = 0;
    for (size_t i = 0; i < nl; ++i) {
        const kerf_curve *c = kerf_region_loop(out, i);
        CHECK(kerf_curve_is_closed(c));
        kerf_intersection x[4];
        size_t cnt = 0;
        REQUIRE(kerf_curve_self_intersect(c, 1e-3 * tol, nullptr, x, 4, &cnt, nullptr) == KERF_OK);
        CHECK(cnt == 0);
        for (size_t k = 0; k < kerf_curve_segment_count(c); ++k) {
            kerf_bezier b;
            kerf_curve_segment(c, k, &b, nullptr, nullptr, nullptr);
            for (int j = 0; j < 16; ++j) {
                double q[2];
                kerf_bezier_eval(&b, j / 16.0, q, nullptr);
                worst = std::max(worst, std::fabs(u.distance(q) - std::fabs(d)));
                CHECK(u.inside(q) == (d < 0));
            }
        }
    }
    CHECK(worst <= tol);
    for (const auto &p : candidates) {
        if (u.distance(p.data()) < std::fabs(d) * (1 - 1e-9) || u.inside(p.data()) != (d < 0)) continue;
        ++checked;
        INFO("true boundary point " << p[0] << ", " << p[1]);
        CHECK(distance_to_region(out, p.data()) <= tol);
    }
    CHECK((checked > 0) == (nl > 0));
}

TEST_CASE("random overlapping discs are offset as the set they fill", "[trim][property]")
{
    Rng r(113);
    int tested = 0, crossing = 0;
    for (int trial = 0; trial < 40; ++trial) {
        DiscSet u;
        size_t n = 2 + r.below(3);
        for (size_t i = 0; i < n; ++i) u.c.push_back({ r.uniform(0, 2), r.uniform(0, 1.5), r.uniform(0.5, 1.2) });
        // no near-tangencies or near-triple points: the oracle's corners
        // and kerf's cuts must agree on which crossings exist
        // -- and every disc crosses another (a loop that crosses nothing is
        // nested anew among the union's loops, which the oracle does not
        // model; the lens test above has one)
        bool ok = true;
        std::vector<int> crosses(n, 0);
        for (size_t i = 0; i < n; ++i)
            for (size_t j = i + 1; j < n; ++j) {
                double L = std::hypot(u.c[i][0] - u.c[j][0], u.c[i][1] - u.c[j][1]);
                ok = ok && std::fabs(L - u.c[i][2] - u.c[j][2]) > 0.02 && std::fabs(L - std::fabs(u.c[i][2] - u.c[j][2])) > 0.02;
                if (L < u.c[i][2] + u.c[j][2] && L > std::fabs(u.c[i][2] - u.c[j][2])) crosses[i] = crosses[j] = 1;
            }
        for (size_t i = 0; i < n; ++i) ok = ok && crosses[i];
        u.build();
        for (const auto &x : u.corners)
            for (size_t k = 0; k < n; ++k) {
                double e = std::fabs(std::hypot(x[0] - u.c[k][0], x[1] - u.c[k][1]) - u.c[k][2]);
                ok = ok && (e < 1e-9 || e > 0.02); // on its two circles, clear of the others
            }
        if (!ok || u.corners.empty()) continue;
        ++crossing;
        std::vector<kerf_curve *> loops;
        for (size_t i = 0; i < n; ++i) loops.push_back(closed_chain(circle(u.c[i][0], u.c[i][1], u.c[i][2], r.below(2) == 0)));
        Region in = make_region(loops);
        std::ostringstream discs;
        discs.precision(17);
        for (const auto &e : u.c) discs << " (" << e[0] << ", " << e[1] << ", r " << e[2] << ")";
        for (double d : { -0.3, -0.1, 0.2 }) {
            const double tol = 1e-6;
            INFO("trial " << trial << " discs" << discs.str() << " d " << d);
            Region out = offset(in, d, tol);
            // the true boundary: points at |d| from the set's boundary on the
            // side d points to -- offsets of its arcs, arcs about its
            // corners -- are within tol of the output
            std::vector<std::array<double, 2>> truth;
            for (size_t i = 0; i < n; ++i)
                for (int k = 0; k < 720; ++k) {
                    double a = 2 * M_PI * (k + 0.5) / 720, q[2] = { u.c[i][0] + u.c[i][2] * std::cos(a), u.c[i][1] + u.c[i][2] * std::sin(a) };
                    if (!u.on_circle_boundary(q, i)) continue;
                    // off the boundary by |d| to the side d points to
                    for (int sgn : { -1, 1 }) truth.push_back({ q[0] + sgn * d * std::cos(a), q[1] + sgn * d * std::sin(a) });
                }
            for (const auto &x : u.corners)
                for (int k = 0; k < 720; ++k) {
                    double a = 2 * M_PI * (k + 0.5) / 720;
                    truth.push_back({ x[0] - d * std::cos(a), x[1] - d * std::sin(a) });
                }
            check_against(u, out.r, d, tol, truth);
            ++tested;
        }
    }
    CHECK(crossing >= 10);
    CHECK(tested >= 30);
}

// The set convex polygons bound as kerf reads crossing loops (roles as in
// DiscSet), with the exact distance to its boundary: each edge split at its
// crossings with the other polygons' edges, a part boundary where the set
// is on one side of its middle only.
struct PolySet {
    using P = std::array<double, 2>;
    // Where segments ab and ce cross: parameters t on ab and u on ce; the
    // determinant (0: parallel, t and u not set).
    static double cross_at(const P &a, const P &b, const P &c, const P &e, double *t, double *u)
    {
        double den = (b[0] - a[0]) * (e[1] - c[1]) - (b[1] - a[1]) * (e[0] - c[0]);
        if (den == 0) return 0;
        *t = ((c[0] - a[0]) * (e[1] - c[1]) - (c[1] - a[1]) * (e[0] - c[0])) / den;
        *u = ((c[0] - a[0]) * (b[1] - a[1]) - (c[1] - a[1]) * (b[0] - a[0])) / den;
        return den;
    }
    std::vector<std::vector<std::array<double, 2>>> poly; // counter-clockwise
    std::vector<int> role;
    std::vector<std::array<double, 4>> edges; // boundary parts, the set on the left
    static bool in_poly(const std::vector<std::array<double, 2>> &p, const double *q)
    {
        for (size_t k = 0; k < p.size(); ++k) {
            const auto &a = p[k], &b = p[(k + 1) % p.size()];
            if ((b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]) <= 0) return false;
        }
        return true;
    }
    int count(const double *q) const
    {
        int n = 0;
        for (size_t j = 0; j < poly.size(); ++j)
            if (in_poly(poly[j], q)) n += role[j];
        return n;
    }
    // the set's membership: by the roles, or (fills) member's rule
    std::function<bool(const double *)> member;
    bool inside(const double *q) const { return member ? member(q) : count(q) > 0; }
    void build()
    {
        role.assign(poly.size(), 1);
        for (size_t i = 0; i < poly.size(); ++i) {
            int depth = 0;
            for (size_t j = 0; j < poly.size(); ++j) {
                if (j == i) continue;
                bool all = true;
                for (const auto &v : poly[i]) all = all && in_poly(poly[j], v.data());
                depth += all;
            }
            role[i] = depth % 2 ? -1 : 1;
        }
        build_edges();
    }
    // the boundary parts: the polygons' edges cut where they cross, kept
    // where the set is on one side only
    void build_edges()
    {
        for (size_t i = 0; i < poly.size(); ++i)
            for (size_t k = 0; k < poly[i].size(); ++k) {
                const auto &a = poly[i][k], &b = poly[i][(k + 1) % poly[i].size()];
                std::vector<double> ts = { 0.0, 1.0 };
                for (size_t j = 0; j < poly.size(); ++j)
                    for (size_t m = 0; m < poly[j].size() && j != i; ++m) {
                        double t = 0, u = 0;
                        if (std::fabs(cross_at(a, b, poly[j][m], poly[j][(m + 1) % poly[j].size()], &t, &u)) < 1e-14)
                            continue;
                        if (t > 0 && t < 1 && u >= 0 && u <= 1) ts.push_back(t); // (a corner on it too)
                    }
                std::sort(ts.begin(), ts.end());
                for (size_t q = 0; q + 1 < ts.size(); ++q) {
                    if (ts[q + 1] - ts[q] < 1e-12) continue; // (a corner found by both its edges)
                    double m = 0.5 * (ts[q] + ts[q + 1]), L = std::hypot(b[0] - a[0], b[1] - a[1]);
                    double mid[2] = { a[0] + m * (b[0] - a[0]), a[1] + m * (b[1] - a[1]) };
                    double nx = -(b[1] - a[1]) / L * 1e-7, ny = (b[0] - a[0]) / L * 1e-7;
                    double l[2] = { mid[0] + nx, mid[1] + ny }, r[2] = { mid[0] - nx, mid[1] - ny };
                    bool il = inside(l), ir = inside(r);
                    if (il == ir) continue;
                    std::array<double, 4> e = { a[0] + ts[q] * (b[0] - a[0]), a[1] + ts[q] * (b[1] - a[1]),
                                                a[0] + ts[q + 1] * (b[0] - a[0]), a[1] + ts[q + 1] * (b[1] - a[1]) };
                    if (!il) e = { e[2], e[3], e[0], e[1] };
                    edges.push_back(e);
                }
            }
    }
    static double seg_dist(const std::array<double, 4> &e, const double *q)
    {
        double dx = e[2] - e[0], dy = e[3] - e[1], t = ((q[0] - e[0]) * dx + (q[1] - e[1]) * dy) / (dx * dx + dy * dy);
        t = std::min(1.0, std::max(0.0, t));
        return std::hypot(q[0] - e[0] - t * dx, q[1] - e[1] - t * dy);
    }
    double distance(const double *q) const
    {
        double best = HUGE_VAL;
        for (const auto &e : edges) best = std::min(best, seg_dist(e, q));
        return best;
    }
    // Candidates for the true boundary of the offset by d: the boundary
    // parts moved by |d| to the side d points to, arcs of radius |d| about
    // their ends (check_against keeps those the model puts at |d|).
    std::vector<std::array<double, 2>> candidates(double d) const
    {
        std::vector<std::array<double, 2>> truth;
        for (const auto &e : edges) {
            double L = std::hypot(e[2] - e[0], e[3] - e[1]), nx = (e[3] - e[1]) / L, ny = -(e[2] - e[0]) / L;
            for (int k = 0; k <= 40; ++k)
                truth.push_back({ e[0] + k / 40.0 * (e[2] - e[0]) + d * nx, e[1] + k / 40.0 * (e[3] - e[1]) + d * ny });
            for (int k = 0; k < 90; ++k)
                truth.push_back({ e[0] + std::fabs(d) * std::cos(2 * M_PI * (k + 0.5) / 90),
                                  e[1] + std::fabs(d) * std::sin(2 * M_PI * (k + 0.5) / 90) });
        }
        return truth;
    }
};

// A rectangle or a triangle about a random centre in [0, 2] x [0, 1.5],
// turned, counter-clockwise, of sides (rectangle) or radius (triangle) in
// [lo, hi].
std::vector<std::array<double, 2>> random_convex(Rng &r, double lo, double hi)
{
    double cx = r.uniform(0, 2), cy = r.uniform(0, 1.5), a = r.uniform(0, M_PI), w = r.uniform(lo, hi),
           h = r.uniform(lo, hi);
    std::vector<std::array<double, 2>> p;
    int sides = r.below(2) ? 4 : 3;
    for (int k = 0; k < sides; ++k) {
        double x = sides == 4 ? (k == 1 || k == 2 ? w : -w) / 2 : w * std::cos(2 * M_PI * k / 3),
               y = sides == 4 ? (k >= 2 ? h : -h) / 2 : h * std::sin(2 * M_PI * k / 3);
        p.push_back({ cx + x * std::cos(a) - y * std::sin(a), cy + x * std::sin(a) + y * std::cos(a) });
    }
    return p;
}

// Whether edges k of polygon i and m of polygon j cross: 0 not, 1 away
// from their ends (2 % of them), -1 near an end (where the oracle's and
// kerf's crossings may differ).
int edges_cross(const PolySet &u, size_t i, size_t k, size_t j, size_t m)
{
    const auto &P = u.poly[i], &Q = u.poly[j];
    double t = 0, v = 0;
    if (std::fabs(PolySet::cross_at(P[k], P[(k + 1) % P.size()], Q[m], Q[(m + 1) % Q.size()], &t, &v)) < 1e-3) return 0;
    if (!(t > -0.02 && t < 1.02 && v > -0.02 && v < 1.02)) return 0;
    return t < 0.02 || t > 0.98 || v < 0.02 || v > 0.98 ? -1 : 1;
}

// Offsets of `in` by each of ds at tol 1e-6 checked against the model u;
// returns how many.
template <class Model>
int offsets_against(const Model &u, const Region &in, std::initializer_list<double> ds, int trial)
{
    int tested = 0;
    for (double d : ds) {
        const double tol = 1e-6;
        INFO("trial " << trial << " d " << d);
        Region out = offset(in, d, tol);
        check_against(u, out.r, d, tol, u.candidates(d));
        ++tested;
    }
    return tested;
}

// Polygon p as a closed chain of lines, drawn the other way round when rev.
kerf_curve *polygon_chain(const std::vector<std::array<double, 2>> &p, bool rev)
{
    std::vector<kt::Seg> segs;
    size_t n = p.size();
    for (size_t k = 0; k < n; ++k) {
        const auto &a = p[rev ? (n - k) % n : k], &b = p[rev ? n - k - 1 : (k + 1) % n];
        segs.push_back(line(a[0], a[1], b[0], b[1]));
    }
    return closed_chain(segs);
}

TEST_CASE("random overlapping polygons are offset as the set they fill", "[trim][property]")
{
    Rng r(127);
    int tested = 0, used = 0;
    for (int trial = 0; trial < 30; ++trial) {
        PolySet u;
        size_t n = 2 + r.below(3);
        for (size_t i = 0; i < n; ++i) u.poly.push_back(random_convex(r, 0.6, 1.6));
        u.build();
        // every polygon crosses another, away from vertices (the oracle's
        // and kerf's crossings must be the same)
        bool ok = true;
        for (size_t i = 0; i < n && ok; ++i) {
            bool crosses = false;
            for (size_t j = 0; j < n; ++j)
                for (size_t k = 0; k < u.poly[i].size() && j != i; ++k)
                    for (size_t m = 0; m < u.poly[j].size(); ++m) {
                        int x = edges_cross(u, i, k, j, m);
                        if (x < 0) ok = false; // near a vertex
                        if (x > 0) crosses = true;
                    }
            ok = ok && crosses;
        }
        if (!ok || u.edges.empty()) continue;
        ++used;
        std::vector<kerf_curve *> loops;
        for (const auto &p : u.poly) loops.push_back(polygon_chain(p, r.below(2) == 0));
        Region in = make_region(loops);
        INFO("polygons " << n);
        tested += offsets_against(u, in, { -0.2, -0.05, 0.15 }, trial);
    }
    CHECK(used >= 8);
    CHECK(tested >= 24);
}

TEST_CASE("a polygon crossing another only at its corners is offset with their union", "[trim][oracle]")
{
    // a rhombus crossing the square [0, 2]^2's right edge only at two of
    // its corners, (2, 0.5) and (2, 1.5): their union (area 4.5) -- shrunk
    // and grown against the model of the filled set
    const double tol = 1e-6;
    PolySet u;
    u.poly = { { { 0, 0 }, { 2, 0 }, { 2, 2 }, { 0, 2 } }, { { 1, 1 }, { 2, 0.5 }, { 3, 1 }, { 2, 1.5 } } };
    u.build();
    Region rh = make_region({ closed_chain({ line(0, 0, 2, 0), line(2, 0, 2, 2), line(2, 2, 0, 2), line(0, 2, 0, 0) }),
                              closed_chain({ line(1, 1, 2, 0.5), line(2, 0.5, 3, 1), line(3, 1, 2, 1.5), line(2, 1.5, 1, 1) }) });
    for (double d : { -0.1, 0.1 }) {
        INFO("rhombus d " << d);
        Region o = offset(rh, d, tol);
        CHECK(kerf_region_loop_count(o.r) == 1);
        check_against(u, o.r, d, tol, u.candidates(d));
    }
}

TEST_CASE("loops crossing at shared corners are offset with the set they fill", "[trim][oracle]")
{
    const double tol = 1e-6;
    auto polygon = polygon_chain;
    SECTION("a kite crossing a square at two of its corners")
    {
        // the kite's corners (0, 0) and (2, 2) are the square's; it runs
        // inside the square between them and outside back: their union is
        // the quadrilateral (0, 0), (2, 0), (2, 2), (-2, 4) -- as a contact
        // the loops were offset apart and left open chains
        PolySet u;
        u.poly = { { { 0, 0 }, { 2, 0 }, { 2, 2 }, { 0, 2 } }, { { 0, 0 }, { 1.8, 0.2 }, { 2, 2 }, { -2, 4 } } };
        u.build();
        for (bool rev : { false, true })
            for (double d : { -0.1, 0.1 }) {
                INFO("kite drawn " << (rev ? "clockwise" : "counter-clockwise") << ", d " << d);
                Region in = make_region({ polygon(u.poly[0], false), polygon(u.poly[1], rev) });
                Region o = offset(in, d, tol);
                CHECK(kerf_region_loop_count(o.r) == 1);
                check_against(u, o.r, d, tol, u.candidates(d));
            }
    }
    SECTION("one loop through a vertex twice: crossing there, or touching")
    {
        // the same two triangles, meeting at (1, 1): a bowtie that passes
        // straight through its vertex (1, 1) twice, crossing itself there,
        // and the loop that turns back at it, touching itself -- both fill
        // the two triangles
        PolySet u;
        u.poly = { { { 1, 1 }, { 0, 2 }, { 0, 0 } }, { { 1, 1 }, { 2, 0 }, { 2, 2 } } };
        u.build();
        const std::vector<std::array<double, 2>> bowtie = { { 0, 0 }, { 1, 1 }, { 2, 2 }, { 2, 0 }, { 1, 1 }, { 0, 2 } };
        const std::vector<std::array<double, 2>> pinch = { { 0, 0 }, { 1, 1 }, { 2, 0 }, { 2, 2 }, { 1, 1 }, { 0, 2 } };
        for (int shape = 0; shape < 2; ++shape)
            for (double d : { -0.05, 0.05 }) {
                INFO((shape ? "touching" : "crossing") << " at its vertex, d " << d);
                Region in = make_region({ polygon(shape ? pinch : bowtie, false) });
                Region o = offset(in, d, tol);
                CHECK(kerf_region_loop_count(o.r) == (d < 0 ? 2u : 1u));
                check_against(u, o.r, d, tol, u.candidates(d));
            }
    }
}

// A shape inside a hole whose corner sticks out of it by 0.2 tol (an
// icon's slit drawn from the hole's tip, its last stretch along the hole's
// edge at a slight angle): it crosses the hole, but lies inside it within
// tol, and nests as if it did not -- a shape of its own, not a hole in the
// hole (before nesting.c it vanished: the region lost it whole).
TEST_CASE("a loop crossing another by less than tol nests inside it", "[trim][oracle]")
{
    const double tol = 1e-3;
    for (double out : { 0.2 * tol, 0.9 * tol }) {
        PolySet u;
        u.poly = { { { -2, -2 }, { 6, -2 }, { 6, 6 }, { -2, 6 } },
                   { { 0, 0 }, { 4, 0 }, { 4, 4 }, { 0, 4 } },
                   { { 1, -out }, { 3, 1 }, { 1, 2 } } };
        u.build();
        u.member = [&u](const double *q) {
            return PolySet::in_poly(u.poly[0], q) && (!PolySet::in_poly(u.poly[1], q) || PolySet::in_poly(u.poly[2], q));
        };
        u.edges.clear();
        u.build_edges();
        for (double d : { -0.1, 0.1 }) {
            INFO("out by " << out << ", d " << d);
            Region in = make_region({ polygon_chain(u.poly[0], false), polygon_chain(u.poly[1], false),
                                      polygon_chain(u.poly[2], true) });
            Region o = offset(in, d, tol);
            CHECK(kerf_region_loop_count(o.r) == (d < 0 ? 3u : 2u));
            check_against(u, o.r, d, tol, u.candidates(d));
        }
    }
}

TEST_CASE("random triangles sharing a corner are offset as the set they fill", "[trim][property]")
{
    // two triangles with one corner in common, where they cross through
    // it or touch, and may cross elsewhere too; drawn either way round
    Rng r(131);
    int tested = 0, through = 0, touching = 0, same_circle = 0;
    auto angle = [](const std::array<double, 2> &v, const std::array<double, 2> &w) {
        return std::atan2(w[1] - v[1], w[0] - v[0]);
    };
    for (int trial = 0; trial < 60 && tested < 48; ++trial) {
        PolySet u;
        std::array<double, 2> V = { r.uniform(0, 2), r.uniform(0, 2) };
        for (int i = 0; i < 2; ++i) {
            double a = r.uniform(0, 2 * M_PI), b = a + r.uniform(0.4, 2.6);
            std::vector<std::array<double, 2>> t = { V, { V[0] + r.uniform(0.8, 1.8) * std::cos(a), V[1] + r.uniform(0.8, 1.8) * std::sin(a) },
                                                     { V[0] + r.uniform(0.8, 1.8) * std::cos(b), V[1] + r.uniform(0.8, 1.8) * std::sin(b) } };
            size_t k = r.below(3); // the shared corner's place in the loop
            std::rotate(t.begin(), t.begin() + (long)k, t.end());
            u.poly.push_back(t);
        }
        // well apart: the four edges' directions at V, every crossing away
        // from the corners, neither triangle inside the other
        std::vector<double> dirs;
        for (const auto &t : u.poly)
            for (const auto &w : t)
                if (w != V) dirs.push_back(angle(V, w));
        bool ok = true;
        for (size_t i = 0; i < dirs.size(); ++i)
            for (size_t j = i + 1; j < dirs.size(); ++j) {
                double g = std::fabs(std::remainder(dirs[i] - dirs[j], 2 * M_PI));
                ok = ok && g > 0.15;
            }
        for (size_t k = 0; k < 3 && ok; ++k)
            for (size_t m = 0; m < 3; ++m) {
                const auto &a = u.poly[0][k], &b = u.poly[0][(k + 1) % 3], &c = u.poly[1][m], &e = u.poly[1][(m + 1) % 3];
                double t = 0, v = 0;
                if ((a == V || b == V) && (c == V || e == V)) continue; // (they meet at V only)
                if (std::fabs(PolySet::cross_at(a, b, c, e, &t, &v)) < 1e-3) continue;
                if (t > -0.03 && t < 1.03 && v > -0.03 && v < 1.03 && (t < 0.03 || t > 0.97 || v < 0.03 || v > 0.97))
                    ok = false;
            }
        for (int i = 0; i < 2 && ok; ++i) {
            int in = 0;
            for (const auto &w : u.poly[1 - i]) in += w != V && PolySet::in_poly(u.poly[i], w.data());
            ok = in < 2;
        }
        if (!ok) continue;
        u.build();
        {
            // the four edges within a half-plane: grown, the round joins at
            // V lie on one circle and overlap along an arc
            std::vector<double> g = dirs;
            std::sort(g.begin(), g.end());
            double gap = g.front() + 2 * M_PI - g.back();
            for (size_t k = 0; k + 1 < g.size(); ++k) gap = std::max(gap, g[k + 1] - g[k]);
            same_circle += gap > M_PI;
        }
        // through V: the second's edges there on both sides of the first
        // (its edges at V span its inside counter-clockwise)
        {
            auto at_v = [&](const std::vector<std::array<double, 2>> &t, double *out_, double *back) {
                for (size_t k = 0; k < 3; ++k)
                    if (t[k] == V) {
                        *out_ = angle(V, t[(k + 1) % 3]);
                        *back = angle(V, t[(k + 2) % 3]);
                    }
            };
            double o0 = 0, b0 = 0, o1 = 0, b1 = 0;
            at_v(u.poly[0], &o0, &b0);
            at_v(u.poly[1], &o1, &b1);
            auto ccw = [](double from, double to) { double g = std::fmod(to - from, 2 * M_PI); return g < 0 ? g + 2 * M_PI : g; };
            bool i1 = ccw(o0, o1) < ccw(o0, b0), i2 = ccw(o0, b1) < ccw(o0, b0);
            (i1 != i2 ? through : touching) += 1;
        }
        std::vector<kerf_curve *> loops;
        for (const auto &t : u.poly) loops.push_back(polygon_chain(t, r.below(2) == 0));
        Region in = make_region(loops);
        for (double d : { -0.1, -0.03, 0.08 }) {
            const double tol = 1e-6;
            INFO("trial " << trial << " d " << d << " corner (" << V[0] << ", " << V[1] << ")");
            std::ostringstream desc;
            for (const auto &t : u.poly) desc << std::setprecision(17) << t[0][0] << "," << t[0][1] << " " << t[1][0] << "," << t[1][1] << " " << t[2][0] << "," << t[2][1] << "; ";
            INFO(desc.str());
            Region out = offset(in, d, tol);
            check_against(u, out.r, d, tol, u.candidates(d));
        }
        ++tested;
    }
    CHECK(tested >= 16);
    CHECK(through >= 4);
    CHECK(touching >= 4);
    CHECK(same_circle >= 2);
}

TEST_CASE("random closed chains with corners, inward and outward, pass the checker", "[trim][property]")
{
    Rng r(63);
    int tested = 0;
    for (int trial = 0; trial < 8; ++trial) {
        kerf_curve *c = cornered_profile(r, 5 + trial % 4);
        if (!c) continue;
        Region in = make_region({ c });
        for (double d : { -0.6, -0.25, 0.4 })
            for (double tol : { 1e-4, 1e-6 }) {
                INFO("trial " << trial << " d " << d << " tol " << tol);
                Region out = offset(in, d, tol);
                check_valid(in.r, d, tol, out.r);
                ++tested;
            }
    }
    CHECK(tested >= 30);
}

// The wide sweep (30 stars x 4 distances x 2 tolerances, 30 chains with
// corners x 5 x 2; ~20 s in a Release build): hidden from the default run,
// run by hand with
//   kerf_kernel_tests "[sweep]"
TEST_CASE("sweep: random stars at four distances and two tolerances pass the checker", "[.][sweep]")
{
    Rng r(62);
    for (int trial = 0; trial < 30; ++trial) {
        Region st = make_region({ star(r, 3 + trial % 3, { 2, 4, 4.5 }, true) });
        for (double d : { -0.9, -0.5, 0.7, 1.3 })
            for (double tol : { 1e-4, 1e-6 }) {
                INFO("trial " << trial << " d " << d << " tol " << tol);
                Region out = offset(st, d, tol);
                check_valid(st.r, d, tol, out.r);
            }
    }
    Rng q(63);
    for (int trial = 0; trial < 30; ++trial) {
        kerf_curve *c = cornered(q, 5 + trial % 4);
        kerf_intersection x[4];
        size_t nx = 0;
        REQUIRE(kerf_curve_self_intersect(c, 1e-9, nullptr, x, 4, &nx, nullptr) == KERF_OK);
        if (nx != 0) {
            kerf_curve_free(c);
            continue;
        }
        Region in = make_region({ c });
        for (double d : { -0.9, -0.6, -0.25, 0.4, 1.3 })
            for (double tol : { 1e-4, 1e-6 }) {
                INFO("chain with corners " << trial << " d " << d << " tol " << tol);
                Region out = offset(in, d, tol);
                check_valid(in.r, d, tol, out.r);
            }
    }
}

// Regression: star 20 of the default seed's sequence offset inward by 0.5 has two
// swallowtails; the driver's forward error used to search the foot point over
// the whole progenitor, and at a cusp (the offset point is the centre of
// curvature, a degenerate foot point problem) Newton jumped to an unrelated
// part of the offset: slivers next to the cusps measured 0.0065 and 0.022 and
// the offset reported KERF_WARN_TOLERANCE at every tol.
TEST_CASE("offsets next to swallowtail cusps meet tol (independent check)", "[trim][offset]")
{
    Rng r(62, 20261214ULL); // star 20 of the default seed's sequence, whatever the seed
    kerf_curve *c = nullptr;
    for (int trial = 0; trial <= 20; ++trial) {
        kerf_curve *x = star(r, 3 + trial % 3, { 2, 4, 4.5 }, true);
        if (trial == 20)
            c = x;
        else
            kerf_curve_free(x);
    }
    double cusps[16];
    size_t nc = 0;
    REQUIRE(kerf_curve_offset_cusps(c, -0.5, cusps, nullptr, 16, &nc, nullptr) == KERF_OK);
    CHECK(nc == 4);
    for (double tol : { 1e-4, 1e-5, 1e-6 }) {
        INFO("tol " << tol);
        kerf_offset_options o = KERF_OFFSET_OPTIONS_INIT;
        kerf_curve *off = nullptr;
        kerf_report rep = KERF_REPORT_INIT;
        CHECK(kerf_curve_offset(c, -0.5, tol, &o, nullptr, &off, &rep) == KERF_OK);
        REQUIRE(off != nullptr);
        CHECK(rep.residual <= tol);
        // oracle: each output segment against a dense polyline of the exact
        // offset c(s) + d n(s) over its own range, both ways (kerf's own
        // checker measures |distance to the input| - |d|, which inside a
        // swallowtail is its depth, not an approximation error)
        double worst = 0;
        for (size_t i = 0; i < kerf_curve_segment_count(off); ++i) {
            kerf_bezier os, is;
            double a, b, ia, ib;
            REQUIRE(kerf_curve_segment(off, i, &os, &a, &b, nullptr) == KERF_OK);
            size_t k = 0;
            while (k + 1 < kerf_curve_segment_count(c)) {
                REQUIRE(kerf_curve_segment(c, k, &is, &ia, &ib, nullptr) == KERF_OK);
                if (0.5 * (a + b) <= ib) break;
                ++k;
            }
            REQUIRE(kerf_curve_segment(c, k, &is, &ia, &ib, nullptr) == KERF_OK);
            const int N = 1500;
            std::vector<double> ex, ox;
            bool evaluated = true;
            for (int j = 0; j <= N; ++j) {
                double s = a + (b - a) * j / N, t = (s - ia) / (ib - ia), q[2] = { 0, 0 };
                kerf_frame f{};
                evaluated &= kerf_bezier_frame(&is, std::min(1.0, std::max(0.0, t)), &f, nullptr) == KERF_OK;
                ex.push_back(f.point[0] - 0.5 * f.normal[0]);
                ex.push_back(f.point[1] - 0.5 * f.normal[1]);
                evaluated &= kerf_bezier_eval(&os, double(j) / N, q, nullptr) == KERF_OK;
                ox.push_back(q[0]);
                ox.push_back(q[1]);
            }
            REQUIRE(evaluated);
            auto to_polyline = [](const double *q, const std::vector<double> &pl) {
                double best = 1e300;
                for (size_t m = 2; m < pl.size(); m += 2) {
                    double px = pl[m - 2], py = pl[m - 1], vx = pl[m] - px, vy = pl[m + 1] - py;
                    double L2 = vx * vx + vy * vy, w = L2 > 0 ? ((q[0] - px) * vx + (q[1] - py) * vy) / L2 : 0;
                    w = std::min(1.0, std::max(0.0, w));
                    best = std::min(best, std::hypot(q[0] - px - w * vx, q[1] - py - w * vy));
                }
                return best;
            };
            for (int j = 0; j <= N; j += 50) {
                worst = std::max(worst, to_polyline(&ox[2 * j], ex));
                worst = std::max(worst, to_polyline(&ex[2 * j], ox));
            }
        }
        CHECK(worst <= tol * 1.05 + 1e-8); // + the dense polylines' chord error
        kerf_curve_free(off);
    }
    kerf_curve_free(c);
}

TEST_CASE("trim edge cases and bad input", "[trim][badinput]")
{
    Region in = make_region({ closed_chain(circle(0, 0, 1)) });
    Region same = offset(in, 0.0, 1e-7);
    CHECK(kerf_region_loop_count(same.r) == 1);
    CHECK(total_area(same.r) == Approx(M_PI).epsilon(1e-12));
    Region out;
    kerf_report rep = KERF_REPORT_INIT;
    CHECK(kerf_region_offset(in.r, 0.5, 0.0, nullptr, nullptr, &out.r, &rep) == KERF_ERR_INVALID);
    CHECK(out.r == nullptr);
    kerf_trim_options o = KERF_TRIM_OPTIONS_INIT;
    o.join = 7;
    CHECK(kerf_region_offset(in.r, 0.5, 1e-6, &o, nullptr, &out.r, &rep) == KERF_ERR_INVALID);
    kerf_region *rr = nullptr;
    CHECK(kerf_region_from_curves(0, nullptr, 1e-9, nullptr, &rr, &rep) == KERF_ERR_INVALID);
    // a closed chain that does not close
    kerf_curve *bad = closed_chain({ line(0, 0, 1, 0), line(1, 0, 1, 1) });
    const kerf_curve *cs[1] = { bad };
    CHECK(kerf_region_from_curves(1, cs, 1e-9, nullptr, &rr, &rep) == KERF_ERR_INVALID);
    CHECK(std::string(rep.message).find("does not return") != std::string::npos);
    kerf_curve_free(bad);
}

// Regression: on this curve a tiny swallowtail (0.7e-3 across) lies wholly
// within tol of |d| at tol 1e-4, so the distance test keeps all four pieces at
// its double point near (0.372, 3.078); chaining must turn onto the other
// branch there and drop the closed chain left over, smaller than the
// chaining distance.
TEST_CASE("trim: a tiny swallowtail next to a cusp is removed at tol 1e-4", "[trim]")
{
    Rng r(62);
    Region st;
    for (int trial = 0; trial <= 5; ++trial) {
        Region cur = make_region({ star(r, 3 + trial % 3, { 2, 4, 4.5 }, true) });
        if (trial == 5) std::swap(st.r, cur.r);
    }
    Region out = offset(st, 0.7, 1e-4);
    CHECK(kerf_region_loop_count(out.r) == 1); // the star's outer offset, no leftover swallowtail loop
    check_valid(st.r, 0.7, 1e-4, out.r);
}

TEST_CASE("outlines of open chains with butt, round and square caps", "[trim][oracle]")
{
    for (int cap : { KERF_CAP_BUTT, KERF_CAP_ROUND, KERF_CAP_SQUARE }) {
        kt::Seg l;
        l.degree = 1;
        l.pts = { 0, 0, 4, 0 };
        kerf_bezier b = l.view();
        kerf_curve *c = nullptr;
        REQUIRE(kerf_curve_from_beziers(1, &b, 0, nullptr, &c, nullptr) == KERF_OK);
        Region in = make_region({ c });
        Region out;
        kerf_trim_options o = KERF_TRIM_OPTIONS_INIT;
        o.outline = 1;
        o.cap = cap;
        REQUIRE(kerf_region_offset(in.r, 0.5, 1e-8, &o, nullptr, &out.r, nullptr) == KERF_OK);
        REQUIRE(kerf_region_loop_count(out.r) == 1);
        CHECK(kerf_curve_is_closed(kerf_region_loop(out.r, 0)) == 1);
        double expect = cap == KERF_CAP_BUTT ? 4.0 : (cap == KERF_CAP_ROUND ? 4.0 + M_PI * 0.25 : 5.0);
        INFO("cap " << cap);
        CHECK(total_area(out.r) == Approx(expect).epsilon(1e-9));
    }
    // an S-shaped cubic stroked with round caps: a valid single loop at distance |d|
    kt::Seg s;
    s.degree = 3;
    s.pts = { 0, 0, 1, 2, 3, -1, 4, 1 };
    kerf_bezier b = s.view();
    kerf_curve *c = nullptr;
    REQUIRE(kerf_curve_from_beziers(1, &b, 0, nullptr, &c, nullptr) == KERF_OK);
    Region in = make_region({ c });
    Region out;
    kerf_trim_options o = KERF_TRIM_OPTIONS_INIT;
    o.outline = 1;
    o.cap = KERF_CAP_ROUND;
    REQUIRE(kerf_region_offset(in.r, 0.3, 1e-6, &o, nullptr, &out.r, nullptr) == KERF_OK);
    REQUIRE(kerf_region_loop_count(out.r) == 1);
    check_valid(in.r, 0.3, 1e-6, out.r);
    check_valid(in.r, -0.3, 1e-6, out.r); // both sides are part of the boundary
}

TEST_CASE("corners where the offset crosses itself at a shallow angle stay within tol", "[trim][oracle]")
{
    // Just past the critical distance 1/2 of the parabola's vertex the two
    // branches of its offset cross on x = 0 at a shallow angle phi: a corner
    // cut from raw offsets within e moves by up to e / sin(phi / 2), so the
    // trimming offsets such a region once more with tighter raw offsets.
    // (The point (0, |d|) at the bottom of the swallowtail is not the corner:
    // at d = -0.51 it is 0.98 tol inside the region and 1.0 tol below the
    // corner (0, 0.5101); check_valid once took it for a boundary point.)
    Region in = parabola_region();
    for (double d : { -0.51, -0.52, -0.55, -0.6 })
        for (double tol : { 1e-4, 1e-6 }) {
            INFO("d " << d << " tol " << tol);
            Region out = offset(in, d, tol);
            REQUIRE(kerf_region_loop_count(out.r) == 1);
            check_valid(in.r, d, tol, out.r);
            // the crossing angle: the branches cross at the offsets of the
            // parameters +-t*, t* = sqrt(4 d^2 - 1) / 2, with the parabola's
            // tangents (1, +-2 t*) there
            double ts = std::sqrt(4 * d * d - 1) / 2, phi = 2 * std::atan(2 * ts);
            phi = std::min(phi, 3.14159265358979323846 - phi);
            INFO("crossing angle " << phi * 180 / 3.14159265358979323846 << " degrees");
            if (d == -0.51) CHECK(std::sin(phi / 2) < 0.35); // beyond what the first pass covers
            // the corner itself: the offsets of the parabola's points +-t*
            // (in the Bezier parameter of parabola_region, x = 2u - 1)
            kerf_frame f;
            const kerf_curve *pc = kerf_region_loop(in.r, 0);
            double lo, hi, u = 0.5 + 0.5 * ts;
            kerf_bezier s0;
            REQUIRE(kerf_curve_segment(pc, 0, &s0, &lo, &hi, nullptr) == KERF_OK);
            REQUIRE(kerf_curve_offset_frame(pc, d, lo + (hi - lo) * u, &f, nullptr) == KERF_OK);
            CHECK(std::fabs(f.point[0]) < 1e-12);
            double corner_error = distance_to_region(out.r, f.point);
            INFO("corner (" << f.point[0] << ", " << f.point[1] << ") is " << corner_error / tol << " tol from the output");
            CHECK(corner_error <= tol);
        }
}

// Inputs of the seeded sweeps that once failed the checker (found with other
// KERF_TEST_SEED values), kept as fixed data: the distance, the Bezier
// segments of a closed chain (4 numbers: a line, 8: a cubic), the tolerance.
struct Regression {
    double d;
    std::vector<std::vector<double>> segs;
    double tol = 1e-4;
};

static const Regression regressions[] = {
    // a sliver closed by a shallow crossing next to a corner turning by 0.39 degrees (outward): d = 0.4
    { 0.4, {
          { 4.375766117027939, 0.9779491200078472, 3.3776897453440498, 1.442483516750223, 2.1568695448174844, 1.1958592406459303, 1.25153649082175, 1.9564970808156439 },
          { 1.25153649082175, 1.9564970808156439, 0.6845780218510991, 2.246625103569224, 0.0897766268526153, 1.9482565322622534, -0.4866277464625268, 2.0387330338719014 },
          { -0.4866277464625268, 2.0387330338719014, -1.442974819378703, 1.9758188890045187, -2.2870054643541042, 2.222413732012233, -2.9612973457493945, 2.9367555812419823 },
          { -2.9612973457493945, 2.9367555812419823, -3.9700613626980807, -0.8490278731430468 },
          { -3.9700613626980807, -0.8490278731430468, -1.9873807528620844, -1.6526233224626257 },
          { -1.9873807528620844, -1.6526233224626257, -1.3837054479350699, -1.9021090011255979, -0.8274114320439778, -2.2133549980021487, -0.48588301710132403, -2.804542552522899 },
          { -0.48588301710132403, -2.804542552522899, 1.6256191436217953, -2.056802513476037 },
          { 1.6256191436217953, -2.056802513476037, 2.0127110344682144, -0.5652639719232959, 3.719597778082498, -0.2697474638737538, 4.375766117027939, 0.9779491200078472 } } },
    // the same beside a corner turning by 0.92 degrees (the loop drawn clockwise): d = 0.4
    { 0.4, {
          { 1.9387911464274608, -3.136544298893311, 1.0706432766693317, -2.7446430044646237, 0.42735788591787915, -3.6982655948304455, -0.40374603157643285, -3.528026548271371 },
          { -0.40374603157643285, -3.528026548271371, -0.7404500887280727, -2.615474581090431, -1.6770648631917977, -2.3499418391460374, -2.3118354251540323, -1.758862306856087 },
          { -2.3118354251540323, -1.758862306856087, -2.664007590587548, -0.9456609997683068, -2.5222253200981175, -0.060132788799476464, -2.6837308951576904, 0.7809867292656718 },
          { -2.6837308951576904, 0.7809867292656718, -1.1672172502591471, 3.722641440733254 },
          { -1.1672172502591471, 3.722641440733254, -0.18444876131335158, 3.286474134232548, 0.6654533848855241, 2.6532467928801804, 1.4661831743693454, 1.9470897228420168 },
          { 1.4661831743693454, 1.9470897228420168, 2.196537940478739, 1.3235630863692236, 3.3577939140497968, 1.7688796289445292, 3.9996139291828405, 0.92574403558987 },
          { 3.9996139291828405, 0.92574403558987, 2.848305728753405, -0.19277582511993102, 2.7587456933986694, -1.8499267794330458, 1.9387911464274608, -3.136544298893311 } } },
    // an open sliver left by a shallow crossing at a corner turning by 0.96 degrees (inward): d = -0.6
    { -0.6, {
          { 2.9591306223053406, -0.6584978073801777, 2.433803701498016, 2.4493584007079563 },
          { 2.433803701498016, 2.4493584007079563, -0.7631481073036481, 2.199491467634546 },
          { -0.7631481073036481, 2.199491467634546, -3.5050093490733665, 2.425616696849547 },
          { -3.5050093490733665, 2.425616696849547, -3.855773625576309, 1.2677328499137217, -4.040933338388421, 0.10867727750286083, -3.529638415641184, -1.0553060192442372 },
          { -3.529638415641184, -1.0553060192442372, -2.507038352764262, -1.2296999363290304, -1.9388804408609748, -2.3389488512458554, -0.8424939809512095, -2.3615531909545515 },
          { -0.8424939809512095, -2.3615531909545515, 0.00908211562949545, -2.364895008484412, 0.8979709266042247, -2.76004700414026, 1.6883273986176008, -2.1205389943101323 },
          { 1.6883273986176008, -2.1205389943101323, 2.4662145021929134, -1.9411366272671209, 2.669687469753648, -1.2624546624229385, 2.9591306223053406, -0.6584978073801777 } } },
    // the link of an inner corner turning by 2.28 degrees: d = -0.25
    { -0.25, {
          { 3.9420747878198794, 0.37302762349573376, 2.876694386207655, 0.11288978382150194, 2.090999556139524, 0.5396890777195033, 1.472979979995568, 1.3783164028804964 },
          { 1.472979979995568, 1.3783164028804964, 0.347349423614977, 2.785150908940064, -1.3068987242497494, 2.4850111728073268, -2.8010336975140304, 2.701897485904739 },
          { -2.8010336975140304, 2.701897485904739, -2.2813347482696757, 1.8145132401572344, -2.6174164036084893, 0.9122192875925446, -2.754193720534324, 0.013397684409479315 },
          { -2.754193720534324, 0.013397684409479315, -1.4296044012118228, -2.5251690874396653 },
          { -1.4296044012118228, -2.5251690874396653, -0.24183728243967978, -2.319380378583568, 0.1066846392213806, -3.812946570116648, 1.1899080827933695, -3.8188442758717045 },
          { 1.1899080827933695, -3.8188442758717045, 2.175022145135673, -2.4660184872755724, 3.9813720773792722, -1.6523737787255397, 3.9420747878198794, 0.37302762349573376 } } },
    // a star (periodic cubic B-spline) whose raw offset collapses towards a centre of curvature: tiny pieces crossing at the rounding level: d = 1.3
    { 1.3, {
          { 2.6942938226939512, 2.94299716052279, 2.5823759498759724, 3.485681850472284, 1.7871373354479325, 3.5937491366405556, 1.1226681082183094, 3.4097414316156716 },
          { 1.1226681082183094, 3.4097414316156716, 0.4581988809886864, 3.225733726590788, -0.0755009590425201, 2.749651030372748, -0.7415636883242889, 2.6334279023497302 },
          { -0.7415636883242889, 2.6334279023497302, -1.4076264176060578, 2.517204774326712, -2.206052036138389, 2.7608412144987162, -2.6937268334451603, 2.5397910372703256 },
          { -2.6937268334451603, 2.5397910372703256, -3.1814016307519317, 2.3187408600419355, -3.3583256068331435, 1.6330040654131506, -3.1584324907835475, 1.0516444284449984 },
          { -3.1584324907835475, 1.0516444284449984, -2.958539374733951, 0.47028479147684615, -2.3818291665535467, -0.006697687830673427, -2.2180036310031785, -0.5899582945634249 },
          { -2.2180036310031785, -0.5899582945634249, -2.0541780954528104, -1.1732189012961762, -2.303237232532478, -1.8627576354541593, -2.1857666902105772, -2.4665375196521886 },
          { -2.1857666902105772, -2.4665375196521886, -2.068296147888677, -3.0703174038502175, -1.584295926165209, -3.5883384380882926, -1.0752320923430223, -3.475257847378783 },
          { -1.0752320923430223, -3.475257847378783, -0.5661682585208359, -3.3621772566692734, -0.03204081259993086, -2.6179950410121786, 0.6759018732921187, -2.4581618641095435 },
          { 0.6759018732921187, -2.4581618641095435, 1.3838445591841682, -2.2983286872069084, 2.2656024850473617, -2.722844549058733, 2.9346498177408638, -2.6122353886477763 },
          { 2.9346498177408638, -2.6122353886477763, 3.603697150434366, -2.5016262282368196, 4.060033889958175, -1.8558920455630812, 3.8127081477943765, -1.257047263226011 },
          { 3.8127081477943765, -1.257047263226011, 3.565382405630579, -0.6582024808889408, 2.6143941817791734, -0.10624709888853867, 2.4246015042495115, 0.6583816389770205 },
          { 2.4246015042495115, 0.6583816389770205, 2.234808826719849, 1.4230103768425797, 2.806211695511931, 2.400312470573296, 2.6942938226939512, 2.94299716052279 } } },

    // a star whose swallowtail near the critical distance is far below tol: its
    // branches cross at every few ulps and were chained into a tangle: d = 1.3
    { 1.3, {
          { 2.759322501913151, 3.006124618952839, 2.587846196407652, 3.60507473058664, 1.8524203256497014, 3.886877394007679, 1.1952740814095995, 3.718398520647794 },
          { 1.1952740814095995, 3.718398520647794, 0.5381278371694973, 3.549919647287909, -0.04073878055275676, 2.9311592371471002, -0.7188410597589476, 2.7283157642998797 },
          { -0.7188410597589476, 2.7283157642998797, -1.3969433389651384, 2.525472291452659, -2.1742812796552657, 2.7385457558990263, -2.7136971577830726, 2.5253524613424743 },
          { -2.7136971577830726, 2.5253524613424743, -3.25311303591088, 2.3121591667859227, -3.5546068514763665, 1.672699113226451, -3.371332053160074, 1.0980569129614244 },
          { -3.371332053160074, 1.0980569129614244, -3.1880572548437818, 0.5234147126963982, -2.520013842645711, 0.013590365725817094, -2.3361192862784517, -0.6174050323583946 },
          { -2.3361192862784517, -0.6174050323583946, -2.152224729911192, -1.2484004304426064, -2.452479029374743, -2.000566879640449, -2.356185263794255, -2.7104292805921117 },
          { -2.356185263794255, -2.7104292805921117, -2.259891498213767, -3.4202916815437754, -1.7670496675892386, -4.087850034249259, -1.231978082032414, -3.9137520486085986 },
          { -1.231978082032414, -3.9137520486085986, -0.6969064964755891, -3.7396540629679382, -0.11960515598646737, -2.7238997389811335, 0.5120462351873714, -2.3506150928350635 },
          { 0.5120462351873714, -2.3506150928350635, 1.1436976263612102, -1.9773304466889934, 1.829699068219766, -2.246515478383658, 2.3524403281690103, -2.1223325615078137 },
          { 2.3524403281690103, -2.1223325615078137, 2.875181588118255, -1.9981496446319693, 3.2346626661581883, -1.4805987791856154, 3.1730212957992596, -0.9654854629015761 },
          { 3.1730212957992596, -0.9654854629015761, 3.111379925440331, -0.45037214661753666, 2.62861610668254, 0.06230362050418842, 2.58347082717712, 0.7766902839883323 },
          { 2.58347082717712, 0.7766902839883323, 2.5383255476717, 1.491076947472476, 2.930798807418651, 2.4071745073190387, 2.759322501913151, 3.006124618952839 } }, 1e-6 },
    // a spur: the chain began on the piece before a crossing next to a corner
    // turning by 0.08 degrees (outward), kept because it lies within tol: d = 1.3
    { 1.3, {
          { 2.3931362262509475, -0.2458246297368014, 2.1620463289893292, 1.0205212699456094, 2.1859238551034457, 2.2688886587474553, 2.65626239055594, 3.4857747547321027 },
          { 2.65626239055594, 3.4857747547321027, 1.4793648254085199, 3.480690103294529, 0.22947220029851284, 3.832147016487248, -0.7353929630890099, 2.7913982486760465 },
          { -0.7353929630890099, 2.7913982486760465, -1.4431653957126414, 2.356435102032932, -2.2078697650057433, 2.274445945180233, -3.010004316086864, 2.424521274048473 },
          { -3.010004316086864, 2.424521274048473, -3.463913814036176, 1.4085026737325113, -3.790622829218975, 0.3882405106672266, -3.113091993657232, -0.6655243147254267 },
          { -3.113091993657232, -0.6655243147254267, -2.593104013258659, -1.7869594683428802, -1.8091299843095467, -2.711039140597731, -0.9403993582193498, -3.5717549376808506 },
          { -0.9403993582193498, -3.5717549376808506, 2.92185411707665, -3.125985593938171 },
          { 2.92185411707665, -3.125985593938171, 2.3931362262509475, -0.2458246297368014 } }, 1e-6 },
    // a loop closed across a 6 tol gap where the piece bridging it was still to
    // come; snapping the ends together moved them 1.7 tol off: d = -0.9
    { -0.9, {
          { 1.6587046296566388, 3.308932129498727, 1.2662752456522233, 3.835475522659868, 0.30040453959420216, 3.8047608470484087, -0.30949822136799987, 3.359999521644922 },
          { -0.30949822136799987, 3.359999521644922, -0.9194009823302018, 2.915238196241435, -1.1733357981965846, 2.056430221045921, -1.6322796890308213, 1.4274225258064295 },
          { -1.6322796890308213, 1.4274225258064295, -2.0912235798650576, 0.7984148305669378, -2.7551765456671475, 0.39920741528346915, -3.029327087326335, -0.2300396183932748 },
          { -3.029327087326335, -0.2300396183932748, -3.3034776289855223, -0.8592866520700188, -3.187825746501807, -1.7185733041400382, -2.6856986435121546, -2.102676833369822 },
          { -2.6856986435121546, -2.102676833369822, -2.183571540522502, -2.486780362599606, -1.2949692170269111, -2.395700768989154, -0.3943612688026028, -2.6390959632849196 },
          { -0.3943612688026028, -2.6390959632849196, 0.5062466794217055, -2.882491157580685, 1.4188602523747316, -3.460361139782667, 2.260258110252126, -3.357850477089496 },
          { 2.260258110252126, -3.357850477089496, 3.1016559681295206, -3.2553398143963244, 3.871838110931284, -2.4724485068079987, 3.76477749630377, -1.6969456843988726 },
          { 3.76477749630377, -1.6969456843988726, 3.6577168816762566, -0.9214428619897472, 2.6734135096194658, -0.15332852475982162, 2.271767792615665, 0.7726293748220117 },
          { 2.271767792615665, 0.7726293748220117, 1.8701220756118646, 1.698587274403845, 2.0511340136610543, 2.782388736337586, 1.6587046296566388, 3.308932129498727 } } },
};

TEST_CASE("trimming regressions: slivers and spurs at shallow crossings, inner corner links, collapsing pieces",
          "[trim][oracle]")
{
    int k = 0;
    for (const Regression &g : regressions) {
        const double tol = g.tol;
        std::vector<kt::Seg> segs;
        for (const std::vector<double> &c : g.segs) {
            kt::Seg s;
            s.degree = c.size() / 2 - 1;
            s.pts = c;
            segs.push_back(s);
        }
        Region in = make_region({ closed_chain(segs) });
        INFO("regression " << k << " d " << g.d << " tol " << tol);
        Region out = offset(in, g.d, tol);
        CHECK(kerf_region_loop_count(out.r) == 1);
        check_valid(in.r, g.d, tol, out.r);
        ++k;
    }
    CHECK(k == 8);
}

// An open chain of n random cubics, x increasing along each control polygon.
// A cubic from (x, y) rightwards: each control point dx in [lo, hi] on, y
// in [-1, 1]; (x, y) moves to its end.
static kt::Seg random_cubic(Rng &r, double &x, double &y, double lo, double hi)
{
    kt::Seg s;
    s.degree = 3;
    s.pts = { x, y };
    for (int i = 1; i <= 3; ++i) {
        x += r.uniform(lo, hi);
        y = r.uniform(-1, 1);
        s.pts.push_back(x);
        s.pts.push_back(y);
    }
    return s;
}

static kerf_curve *random_open_chain(Rng &r, int n)
{
    std::vector<kt::Seg> segs;
    double x = 0, y = r.uniform(-1, 1);
    for (int k = 0; k < n; ++k) segs.push_back(random_cubic(r, x, y, 0.5, 1.5));
    kerf_curve *c = chain(segs, false);
    return c;
}

// Random open chains of 1-3 cubics (G0 corners where they meet, any shape the
// random control points give: loops, cusps of the offset, tight turns)
// stroked with round caps: the outline is the boundary of the region within
// |d| of the chain, so the checker applies as it is.  (Run under seeds 1-12
// as well while it was written: all pass.)
TEST_CASE("random open chains stroked with round caps pass the checker", "[trim][property]")
{
    Rng r(71);
    int tested = 0;
    for (int trial = 0; trial < 12; ++trial) {
        Region in = make_region({ random_open_chain(r, 1 + trial % 3) });
        for (double d : { 0.2, 0.5 })
            for (double tol : { 1e-4, 1e-6 }) {
                INFO("trial " << trial << " d " << d << " tol " << tol);
                Region out = stroke(in, d, tol, 1);
                check_valid(in.r, d, tol, out.r);
                ++tested;
            }
    }
    CHECK(tested == 48);
}

// The same kind of chains offset on one side (trimmed, no caps): near the
// chain's ends a raw piece's nearest input point can move onto the end
// point, where its distance to the input falls below |d| with no other
// piece crossing it (before the end circles cut the raw pieces, 12 of 1 280
// cases over 8 seeds failed, trial 15 at the default seed; seeds 1-20 pass
// now).
TEST_CASE("random open chains offset on one side pass the checker", "[trim][property]")
{
    Rng r(73);
    int tested = 0;
    for (int trial = 0; trial < 16; ++trial) {
        Region in = make_region({ random_open_chain(r, 1 + trial % 3) });
        for (double d : { -0.5, -0.2, 0.2, 0.5 })
            for (double tol : { 1e-4, 1e-6 }) {
                INFO("trial " << trial << " d " << d << " tol " << tol);
                Region out = offset(in, d, tol);
                check_valid(in.r, d, tol, out.r, ONE_SIDED);
                ++tested;
            }
    }
    CHECK(tested == 128);
}

// Open chains of lines and cubics with corners (random_open_chain's kind of
// cubics: tight turns, offsets with cusps), stroked with miter or bevel joins
// and butt, square or round caps, and offset on one side with those joins,
// against the join oracle (check_joins): the stroke is the region the
// segments' normals of length |d| sweep, with the joins' and square caps'
// polygons (SVG's stroke), and one side is that region's boundary on the
// side d points to.
TEST_CASE("random open chains with miter, bevel or round joins and butt, square or round caps pass the join oracle",
          "[trim][property]")
{
    Rng r(101);
    int tested = 0;
    for (int trial = 0; trial < 12; ++trial) {
        std::vector<kt::Seg> segs;
        double x = 0, y = r.uniform(-1, 1);
        for (int k = 0; k < 2 + trial % 3; ++k) {
            if ((trial + k) % 3 == 0) {
                double qx = x + r.uniform(0.5, 1.5), qy = r.uniform(-1, 1);
                segs.push_back(line(x, y, qx, qy));
                x = qx, y = qy;
            } else {
                segs.push_back(random_cubic(r, x, y, 0.3, 1.0));
            }
        }
        Region in = make_region({ chain(segs, false) });
        kerf_trim_options o = joined_options(trial % 2 ? KERF_JOIN_BEVEL : KERF_JOIN_MITER);
        double d = trial % 3 == 0 ? 0.15 : trial % 3 == 1 ? 0.4 : 0.8, tol = (trial / 2) % 2 ? 1e-4 : 1e-6;
        for (int mode = 0; mode < 5; ++mode) {
            // one side at +d and -d, then the stroke with each cap
            o.outline = mode >= 2;
            o.cap = mode == 2 ? KERF_CAP_BUTT : mode == 3 ? KERF_CAP_SQUARE : KERF_CAP_ROUND;
            double dm = mode == 1 ? -d : d;
            INFO("trial " << trial << " join " << o.join << " mode " << mode << " d " << dm << " tol " << tol);
            Region out = offset(in, dm, tol, o);
            check_valid(in.r, dm, tol, out.r, o.outline ? 0 : ONE_SIDED, &o);
            ++tested;
            if (mode == 2 || mode == 3) {
                // the same stroke with round joins: discs about the corners
                kerf_trim_options ro = o;
                ro.join = KERF_JOIN_ROUND;
                INFO("round joins");
                Region rout = offset(in, dm, tol, ro);
                check_valid(in.r, dm, tol, rout.r, 0, &ro);
                ++tested;
            }
        }
    }
    CHECK(tested == 84);
}

TEST_CASE("an open chain's outline does not keep a speck loop where a butt cap meets the offset",
          "[trim][property][regression]")
{
    // KERF_TEST_SEED=2's trial 8 of the join oracle above: the butt cap of
    // the last cubic ends on the offset within 2e-10, and the piece between
    // closed a loop 1e-10 across whose area (the rounding at 7.5 from the
    // origin) came out 1e-16, too large for a sliver
    Region in = make_region({ chain({ cubic(0, 0.30345247191539881, 0.33066869369849977, -0.46449409017383614, 1.027723510077861,
                                            0.26711458720348658, 1.662927216055974, 0.57771855517549886),
                                      line(1.662927216055974, 0.57771855517549886, 2.8977077343851949, -0.36188386592111077),
                                      cubic(2.8977077343851949, -0.36188386592111077, 3.644666415488321, -0.22650673886071648,
                                            4.3375550965596821, -0.12031412666794195, 5.0825908257088006, -0.91383182413539532),
                                      cubic(5.0825908257088006, -0.91383182413539532, 5.9937649060611351, -0.87558647218950414,
                                            6.9815408159040597, 0.17779193513198721, 7.4666380267052563, 0.17740321932717862) },
                                    false) });
    for (int join : { KERF_JOIN_BEVEL, KERF_JOIN_ROUND }) {
        kerf_trim_options o = joined_options(join);
        o.outline = 1;
        o.cap = KERF_CAP_BUTT;
        INFO("join " << join);
        Region out = offset(in, 0.8, 1e-6, o);
        CHECK(kerf_region_loop_count(out.r) == 1);
        check_valid(in.r, 0.8, 1e-6, out.r, 0, &o);
    }
}

static std::vector<kt::Seg> polygon(const std::vector<double> &xy)
{
    std::vector<kt::Seg> s;
    size_t n = xy.size() / 2;
    for (size_t i = 0; i < n; ++i)
        s.push_back(line(xy[2 * i], xy[2 * i + 1], xy[2 * ((i + 1) % n)], xy[2 * ((i + 1) % n) + 1]));
    return s;
}

// Area of the intersection of two discs of radii r1, r2 whose centres are c
// apart (|r1 - r2| < c < r1 + r2).
static double lens_area(double r1, double r2, double c)
{
    return r1 * r1 * std::acos((c * c + r1 * r1 - r2 * r2) / (2 * c * r1)) +
           r2 * r2 * std::acos((c * c + r2 * r2 - r1 * r1) / (2 * c * r2)) -
           0.5 * std::sqrt((-c + r1 + r2) * (c + r1 - r2) * (c - r1 + r2) * (c + r1 + r2));
}

// The closed chain of the unit circles about (0, 0) and (2, 0), both
// counter-clockwise, drawn as one loop through their contact (1, 0).
static std::vector<kt::Seg> figure_eight()
{
    std::vector<kt::Seg> s = circle(0, 0, 1);
    for (int k = 0; k < 4; ++k) s.push_back(arc(2, 0, 1, M_PI + k * M_PI / 2, M_PI + (k + 1) * M_PI / 2));
    return s;
}

TEST_CASE("touching profiles and offsets that touch: nesting, loop counts and areas", "[trim][oracle][contact]")
{
    struct Case {
        const char *name;
        std::vector<std::vector<kt::Seg>> loops;
        double d;
        int count;      // expected loops (0: either 1 or 2, at an exact tangency)
        double area;    // expected total area (closed form; NAN: not checked)
        bool thin = false;
    };
    const double NaN = std::nan("");
    auto two = [](double R) { return 2 * M_PI * R * R - lens_area(R, R, 3.0); };
    std::vector<Case> cases = {
        // offsets of two unit circles 3 apart touch at d = 0.5; just past it
        // the lens between them (within tol of |d| everywhere) is no loop
        { "two circles", { circle(0, 0, 1), circle(3, 0, 1) }, 0.5, 0, 2 * M_PI * 2.25 },
        { "two circles", { circle(0, 0, 1), circle(3, 0, 1) }, 0.5 + 1e-9, 0, 2 * M_PI * 2.25 },
        { "two circles", { circle(0, 0, 1), circle(3, 0, 1) }, 0.5 - 1e-9, 2, 2 * M_PI * std::pow(1.5 - 1e-9, 2) },
        { "two circles", { circle(0, 0, 1), circle(3, 0, 1) }, 0.5 + 3e-5, 1, two(1.5 + 3e-5) },
        { "two circles", { circle(0, 0, 1), circle(3, 0, 1) }, 0.5 - 3e-5, 2, 2 * M_PI * std::pow(1.5 - 3e-5, 2) },
        // profiles touching themselves: at a vertex, tangentially
        { "hourglass", { polygon({ 0, 0, 3, 0, 1.5, 1.5, 3, 3, 0, 3, 1.5, 1.5 }) }, 0.1, 1, NaN },
        { "hourglass", { polygon({ 0, 0, 3, 0, 1.5, 1.5, 3, 3, 0, 3, 1.5, 1.5 }) }, -0.1, 2, NaN },
        { "hourglass", { polygon({ 0, 0, 3, 0, 1.5, 1.5, 3, 3, 0, 3, 1.5, 1.5 }) }, -0.3, 2, NaN },
        { "squares at a corner", { polygon({ 0, 0, 1, 0, 1, 1, 2, 1, 2, 2, 1, 2, 1, 1, 0, 1 }) }, 0.1, 1, NaN },
        { "squares at a corner", { polygon({ 0, 0, 1, 0, 1, 1, 2, 1, 2, 2, 1, 2, 1, 1, 0, 1 }) }, -0.1, 2, 2 * 0.64 },
        { "figure eight", { figure_eight() }, 0.2, 1, 2 * M_PI * 1.44 - lens_area(1.2, 1.2, 2.0) },
        { "figure eight", { figure_eight() }, 0.5, 1, 2 * M_PI * 2.25 - lens_area(1.5, 1.5, 2.0) },
        { "figure eight", { figure_eight() }, -0.2, 2, 2 * M_PI * 0.64 },
        { "tangent circles", { circle(0, 0, 1), circle(2, 0, 1) }, 0.2, 1, 2 * M_PI * 1.44 - lens_area(1.2, 1.2, 2.0) },
        { "tangent circles", { circle(0, 0, 1), circle(2, 0, 1) }, -0.2, 2, 2 * M_PI * 0.64 },
        // a hole touching the outer boundary from inside (both start at the contact)
        { "hole touching outer", { circle(0, 0, 2), circle(1, 0, 1) }, 0.2, 2, M_PI * (4.84 - 0.64) },
        { "hole touching outer", { circle(0, 0, 2), circle(1, 0, 1) }, -0.2, 1, M_PI * 3.24 - lens_area(1.8, 1.2, 1.0) },
        { "hole touching outer", { circle(0, 0, 2), circle(1, 0, 1) }, -0.45, 1, M_PI * 1.55 * 1.55 - lens_area(1.55, 1.45, 1.0) },
        // a neck 1 wide between two blocks: it closes at d = -0.5; a neck
        // thinner than 0.05 tol (here: zero) vanishes with it
        { "dumbbell", { polygon({ -3, -2, -1, -2, -1, -0.5, 1, -0.5, 1, -2, 3, -2, 3, 2, 1, 2, 1, 0.5, -1, 0.5, -1, 2, -3, 2 }) }, -0.4, 1, NaN },
        { "dumbbell", { polygon({ -3, -2, -1, -2, -1, -0.5, 1, -0.5, 1, -2, 3, -2, 3, 2, 1, 2, 1, 0.5, -1, 0.5, -1, 2, -3, 2 }) }, -0.5 + 1e-5, 1, NaN },
        { "dumbbell", { polygon({ -3, -2, -1, -2, -1, -0.5, 1, -0.5, 1, -2, 3, -2, 3, 2, 1, 2, 1, 0.5, -1, 0.5, -1, 2, -3, 2 }) }, -0.5 - 1e-5, 2, NaN },
        { "dumbbell", { polygon({ -3, -2, -1, -2, -1, -0.5, 1, -0.5, 1, -2, 3, -2, 3, 2, 1, 2, 1, 0.5, -1, 0.5, -1, 2, -3, 2 }) }, -0.5, 2, NaN, true },
        { "dumbbell", { polygon({ -3, -2, -1, -2, -1, -0.5, 1, -0.5, 1, -2, 3, -2, 3, 2, 1, 2, 1, 0.5, -1, 0.5, -1, 2, -3, 2 }) }, -0.6, 2, NaN },
    };
    for (const Case &c : cases)
        for (double tol : { 1e-4, 1e-7 }) {
            std::vector<kerf_curve *> cs;
            for (const auto &l : c.loops) cs.push_back(closed_chain(l));
            Region in = make_region(cs);
            INFO(c.name << ", d " << c.d << ", tol " << tol);
            if (std::string(c.name) == "hole touching outer") {
                // nesting: the hole touches the outer loop at its first point
                double a0, a1;
                REQUIRE(kerf_region_loop_area(in.r, 0, &a0, nullptr) == KERF_OK);
                REQUIRE(kerf_region_loop_area(in.r, 1, &a1, nullptr) == KERF_OK);
                CHECK(a0 == Approx(4 * M_PI).epsilon(1e-12));
                CHECK(a1 == Approx(-M_PI).epsilon(1e-12));
            }
            Region out = offset(in, c.d, tol);
            size_t n = kerf_region_loop_count(out.r);
            if (c.count)
                CHECK(n == (size_t)c.count);
            else
                CHECK((n == 1 || n == 2));
            if (!std::isnan(c.area)) CHECK(std::fabs(total_area(out.r) - c.area) <= 30 * tol);
            check_valid(in.r, c.d, tol, out.r, TOUCH_OK | (c.thin ? THIN_OK : 0));
        }
}

// Shapes of a grid drawn one by one share edges that their transforms
// rounded differently: 1e-8 apart, more than the closing tolerance (1e-9)
// but far less than tol.  They are read as touching (the union is offset),
// as exactly shared edges are: apart, each square would be shrunk alone
// and a block touching a hole's edge from inside would be an island.
// Areas in closed form (Steiner: A + P r, a quarter disc r^2 pi / 4 at
// each convex right angle, minus r^2 at each reflex one).
TEST_CASE("shapes sharing an edge to within rounding are offset as their union", "[trim][oracle][contact]")
{
    const double tol = 1e-3, r = 0.2;
    for (double g : { 0.0, 1e-8, 5e-8 }) {
        INFO("gap " << g);
        auto sq = [](double x0, double y0, double x1, double y1) {
            return closed_chain({ line(x0, y0, x1, y0), line(x1, y0, x1, y1), line(x1, y1, x0, y1), line(x0, y1, x0, y0) });
        };
        {
            Region two = make_region({ sq(0, 0, 1, 1), sq(1 + g, 0, 2, 1) });
            Region in = offset(two, -r, tol), out = offset(two, r, tol);
            CHECK(kerf_region_loop_count(in.r) == 1);
            CHECK(std::fabs(total_area(in.r) - (2 - 2 * r) * (1 - 2 * r)) <= 30 * tol);
            CHECK(kerf_region_loop_count(out.r) == 1);
            CHECK(std::fabs(total_area(out.r) - (2 + 6 * r + M_PI * r * r)) <= 30 * tol);
        }
        {
            // a frame around a hole [0, 4]^2 with a block [3, 4] x [1, 2]
            // touching the hole's right edge from inside: the hole has a notch
            Region framed = make_region({ sq(-2, -2, 6, 6), sq(0, 0, 4, 4), sq(3, 1, 4 - g, 2) });
            Region in = offset(framed, -r, tol);
            double hole = 15 + 18 * r + 6 * M_PI * r * r / 4 - 2 * r * r;
            CHECK(kerf_region_loop_count(in.r) == 2);
            CHECK(std::fabs(total_area(in.r) - ((8 - 2 * r) * (8 - 2 * r) - hole)) <= 30 * tol);
        }
        {
            // a block filling the hole's corner, its left edge g inside the
            // hole's: the hole is an L (a crumb of its edge cut at the
            // corner, between the cuts of the block's two corners there,
            // left a crack down to it)
            Region framed = make_region({ sq(-2, -2, 6, 6), sq(0, 0, 4, 4), sq(g, 0, 1, 1) });
            Region in = offset(framed, -r, tol);
            double hole = 15 + 16 * r + 5 * M_PI * r * r / 4 - r * r;
            CHECK(kerf_region_loop_count(in.r) == 2);
            CHECK(std::fabs(total_area(in.r) - ((8 - 2 * r) * (8 - 2 * r) - hole)) <= 30 * tol);
        }
    }
}

// A square hole with a zero-width spike at a corner: the loop runs down its
// left edge past the corner by s and straight back (an overshoot of the
// closing segment, "V 4.673 Z" where the path began at 4.674).  The region
// is the closure of the interior, which has no spike: the offset is that of
// the square hole without it (the checker's input).  Before the spikes were
// folded (spikes.c) every s from 0.1 tol up left an open piece at d < 0,
// and s >= 10 tol at d > 0.
TEST_CASE("zero-width spikes of a loop are no part of its region", "[trim][oracle][spike]")
{
    for (double tol : { 1e-3, 1e-6 })
        for (double rel : { 0.1, 0.8, 10.0, 5e4 })
            for (double d : { -0.05, 0.05 }) {
                double s = rel * tol, R = std::fabs(d);
                std::vector<kerf_curve *> spiked = {
                    closed_chain(polygon({ 0, 0, 10, 0, 10, 10, 0, 10 })),
                    closed_chain(polygon({ 3, 3, 7, 3, 7, 7, 3, 7, 3, 3 - s })) };
                std::vector<kerf_curve *> clean = { closed_chain(polygon({ 0, 0, 10, 0, 10, 10, 0, 10 })),
                                                    closed_chain(polygon({ 3, 3, 7, 3, 7, 7, 3, 7 })) };
                Region in = make_region(spiked), ref = make_region(clean);
                INFO("tol " << tol << ", spike " << rel << " tol, d " << d);
                Region out = offset(in, d, tol);
                REQUIRE(kerf_region_loop_count(out.r) == 2);
                for (size_t i = 0; i < 2; ++i) CHECK(kerf_curve_is_closed(kerf_region_loop(out.r, i)));
                // closed form: the outer square's offset less the hole's
                double area = d > 0 ? 100 + 40 * R + M_PI * R * R - (4 - 2 * R) * (4 - 2 * R)
                                    : (10 - 2 * R) * (10 - 2 * R) - (16 + 16 * R + M_PI * R * R);
                CHECK(std::fabs(total_area(out.r) - area) <= 30 * tol);
                check_valid(ref.r, d, tol, out.r);
            }
}

// What is not a spike: a thin lens of a line and an arc has both ends of the
// line on the arc (its middle decides, 0.004 off it); it is a loop, grown
// and shrunk.  And what bounds nothing: a loop drawn there and back (a line
// closed on itself) is left out, inside the square and outside it; before,
// it was a slot (d < 0) or a stadium (d > 0).
TEST_CASE("a thin lens is a loop; a loop drawn there and back bounds nothing", "[trim][oracle][spike]")
{
    const double tol = 1e-5;
    kt::Seg bow = kt::arc(0, -1.0, 1.0 + 0.004, M_PI / 2 + 0.1, M_PI / 2 - 0.1);
    double ax = bow.pts[0], ay = bow.pts[1], bx = bow.pts[4], by = bow.pts[5];
    for (double d : { 0.01, -0.001 }) {
        Region in = make_region({ closed_chain({ line(bx, by, ax, ay), bow }) });
        INFO("lens, d " << d);
        Region out = offset(in, d, tol);
        REQUIRE(kerf_region_loop_count(out.r) == 1);
        check_valid(in.r, d, tol, out.r);
    }
    for (double x0 : { 3.0, 13.0 })
        for (double d : { -0.05, 0.05 }) {
            Region in = make_region({ closed_chain(polygon({ 0, 0, 10, 0, 10, 10, 0, 10 })),
                                      closed_chain(polygon({ x0, 3, x0 + 2, 4 })) });
            INFO("there and back at x " << x0 << ", d " << d);
            Region out = offset(in, d, tol);
            REQUIRE(kerf_region_loop_count(out.r) == 1);
            double R = std::fabs(d);
            CHECK(std::fabs(total_area(out.r) - (d > 0 ? 100 + 40 * R + M_PI * R * R : (10 - 2 * R) * (10 - 2 * R))) <=
                  30 * tol);
        }
}

// A dot smaller than tol (a halftone's) shrunk by more than its radius r:
// its raw offset is a circle of radius |d| - r turned inside out, |d| - 2 r
// from it, within the distance test's margin of |d|.  It lies outside the
// region, and every piece is tested for its side (KERF_TRIM_SIDE): nothing
// is left, alone or next to a square.  Grown, the dot is a circle.
TEST_CASE("a dot smaller than tol vanishes when shrunk past its radius", "[trim][oracle][spike]")
{
    const double tol = 1e-3, r = 0.2 * tol, d = 50 * tol;
    Region dot = make_region({ closed_chain(circle(0, 0, r)) });
    Region shrunk = offset(dot, -d, tol), grown = offset(dot, d, tol);
    CHECK(kerf_region_loop_count(shrunk.r) == 0);
    REQUIRE(kerf_region_loop_count(grown.r) == 1);
    CHECK(std::fabs(total_area(grown.r) - M_PI * (r + d) * (r + d)) <= 30 * tol * (r + d));
    Region both = make_region({ closed_chain(circle(0, 0, r)), closed_chain(polygon({ 1, -1, 3, -1, 3, 1, 1, 1 })) });
    Region out = offset(both, -d, tol);
    REQUIRE(kerf_region_loop_count(out.r) == 1);
    CHECK(std::fabs(total_area(out.r) - (2 - 2 * d) * (2 - 2 * d)) <= 30 * tol);
}

// The cusp where the two bowls of a letter B meet: the arcs arrive heading
// west and leave heading east, a turn of exactly pi whose sign is nothing.
// Shrunk, the offset rounds the cusp (an arc about it, through the tip
// direction); grown, the notch fills.  The side is decided by how the arcs
// part at |d| (their curvatures: push_join, KERF_TRIM_HAIRPIN).  Before, the
// join was the chord through the cusp at d < 0, and the loop stayed open.
TEST_CASE("a cusp between two arcs is rounded when shrunk and filled when grown", "[trim][oracle][spike]")
{
    std::vector<kt::Seg> b = { line(0, 0, 3, 0), kt::arc(3, 2, 2, -M_PI / 2, 0), kt::arc(3, 2, 2, 0, M_PI / 2),
                               kt::arc(3, 6, 2, -M_PI / 2, 0), kt::arc(3, 6, 2, 0, M_PI / 2), line(3, 8, 0, 8),
                               line(0, 8, 0, 0) };
    for (double tol : { 1e-4, 1e-7 })
        for (double d : { -0.5, -0.2, 0.2, 0.5 }) {
            Region in = make_region({ closed_chain(b) });
            INFO("tol " << tol << ", d " << d);
            Region out = offset(in, d, tol);
            REQUIRE(kerf_region_loop_count(out.r) == 1);
            CHECK(kerf_curve_is_closed(kerf_region_loop(out.r, 0)));
            check_valid(in.r, d, tol, out.r);
        }
}

// The parabola's two cusps coincide at its vertex at d = -1/2 (kappa(0) = 2,
// kappa'(0) = 0: an extraordinary point); just before, none; just after, a
// swallowtail of width ~ sqrt of the excess.
TEST_CASE("trimming where two cusps coincide: the parabola at d = -1/2", "[trim][oracle]")
{
    Region par = parabola_region();
    for (double d : { -0.5, -0.5 + 1e-9, -0.5 - 1e-9, -0.5 - 1e-6, -0.5 + 1e-6 })
        for (double tol : { 1e-4, 1e-7 }) {
            INFO("d " << d << ", tol " << tol);
            Region out = offset(par, d, tol);
            CHECK(kerf_region_loop_count(out.r) == 1);
            check_valid(par.r, d, tol, out.r);
        }
}

// Open chains that touch themselves, offset on one side and outlined: the
// chain's end on its first edge (a T), its end on its start (a triangle
// drawn open), a vertex on an edge, a vertex on a vertex.  On one side, the
// raw offset of a later edge runs into the band within |d| of an earlier
// edge on the earlier edge's other side, where no raw piece of this side
// crosses it: the other side's offset cuts it (before, the T and the vertex
// on an edge kept pieces 0.05 from the input at d = 0.1).
TEST_CASE("open chains that touch themselves, on one side and outlined", "[trim][oracle][contact]")
{
    std::vector<std::vector<double>> chains = {
        { 0, 0, 2, 0, 2, 1, 1, 1, 1, 0 },
        { 0, 0, 1, 0, 1, 1, 0, 0 },
        { 0, 0, 2, 0, 2, 1, 1, 0, 1, -1 },
        { 0, 0, 3, 0, 3, 2, 1.5, 0, 0, 2 },
    };
    for (size_t ci = 0; ci < chains.size(); ++ci) {
        const auto &xy = chains[ci];
        std::vector<kt::Seg> segs;
        for (size_t i = 0; i + 3 < xy.size(); i += 2) segs.push_back(line(xy[i], xy[i + 1], xy[i + 2], xy[i + 3]));
        kerf_curve *c = chain(segs, false);
        Region in = make_region({ c });
        for (int outline : { 0, 1 })
            for (double d : { 0.1, -0.1, 0.3, -0.3 })
                for (double tol : { 1e-4, 1e-7 }) {
                    if (outline && d < 0) continue;
                    INFO("chain " << ci << ", outline " << outline << ", d " << d << ", tol " << tol);
                    Region out = stroke(in, d, tol, outline);
                    // the triangle's inradius is (2 - sqrt 2) / 2 = 0.293: nothing inside at 0.3
                    if (ci == 1 && !outline && d == -0.3) CHECK(kerf_region_loop_count(out.r) == 0);
                    if (ci == 1 && !outline && d == -0.1) CHECK(kerf_region_loop_count(out.r) == 1);
                    check_valid(in.r, d, tol, out.r, TOUCH_OK | (outline ? 0 : ONE_SIDED));
                }
    }
}

// Random open chains that cross themselves: 4-8 random lines or cubics in a
// 2 x 2 square, offset on one side and outlined.  Where the chain crosses
// itself the one-sided offsets of its two branches meet at a corner and
// must come out as one chain (chains are built forward from the first
// unused piece, so the second half had been left as a chain of its own);
// a closed chain of two pieces shares both joints (the checker's
// self-intersection took the closing one for a crossing).
TEST_CASE("random open chains that cross themselves pass the checker", "[trim][property]")
{
    Rng r(97);
    int tested = 0;
    for (int trial = 0; trial < 40; ++trial) {
        int nv = 4 + trial % 5;
        std::vector<kt::Seg> segs;
        double px = r.uniform(0, 2), py = r.uniform(0, 2);
        for (int k = 0; k < nv; ++k) {
            double qx = r.uniform(0, 2), qy = r.uniform(0, 2);
            if (trial % 2) {
                kt::Seg cs;
                cs.degree = 3;
                cs.pts = { px, py, r.uniform(0, 2), r.uniform(0, 2), r.uniform(0, 2), r.uniform(0, 2), qx, qy };
                segs.push_back(cs);
            } else {
                segs.push_back(line(px, py, qx, qy));
            }
            px = qx;
            py = qy;
        }
        kerf_curve *c = chain(segs, false);
        Region in = make_region({ c });
        for (int outline : { 0, 1 })
            for (double d : { 0.05, -0.05, 0.15, -0.15 }) {
                if (outline && d < 0) continue;
                double tol = trial % 4 < 2 ? 1e-4 : 1e-6;
                INFO("trial " << trial << ", outline " << outline << ", d " << d << ", tol " << tol);
                Region out = stroke(in, d, tol, outline);
                check_valid(in.r, d, tol, out.r, outline ? 0 : ONE_SIDED);
                ++tested;
            }
    }
    CHECK(tested == 240);
}

// ---- fills (kerf_region_from_fills) ---------------------------------------------

namespace {
// A region from fills; REQUIREs success.
Region fill_region(const std::vector<kerf_curve *> &curves, const std::vector<kerf_fill> &fills)
{
    Region r;
    kerf_report rep = KERF_REPORT_INIT;
    kerf_status st = kerf_region_from_fills(curves.size(), curves.data(), fills.data(), 1e-9, nullptr, &r.r, &rep);
    for (kerf_curve *c : curves) kerf_curve_free(c);
    INFO(rep.message);
    REQUIRE(st == KERF_OK);
    return r;
}
} // namespace

TEST_CASE("fills: nested circles by the nonzero and even-odd rules", "[trim][fill][oracle]")
{
    const kerf_fill nz = { 0, KERF_FILL_NONZERO }, eo = { 0, KERF_FILL_EVENODD };
    // both drawn counter-clockwise: nonzero fills the disc, even-odd the ring
    Region disc = fill_region({ closed_chain(circle(0, 0, 2)), closed_chain(circle(0, 0, 1)) }, { nz, nz });
    CHECK(kerf_region_loop_count(disc.r) == 1);
    CHECK(total_area(disc.r) == Approx(4 * M_PI).epsilon(1e-12));
    Region ring = fill_region({ closed_chain(circle(0, 0, 2)), closed_chain(circle(0, 0, 1)) }, { eo, eo });
    CHECK(kerf_region_loop_count(ring.r) == 2);
    CHECK(total_area(ring.r) == Approx(3 * M_PI).epsilon(1e-12));
    // the inner one drawn the other way: a ring by both rules
    Region ring2 = fill_region({ closed_chain(circle(0, 0, 2)), closed_chain(circle(0, 0, 1, false)) }, { nz, nz });
    CHECK(kerf_region_loop_count(ring2.r) == 2);
    CHECK(total_area(ring2.r) == Approx(3 * M_PI).epsilon(1e-12));
    // the region offsets as any: the ring shrunk by 0.1
    Region o = offset(ring, -0.1, 1e-7);
    CHECK(kerf_region_loop_count(o.r) == 2);
    CHECK(total_area(o.r) == Approx(M_PI * (1.9 * 1.9 - 1.1 * 1.1)).epsilon(1e-6));
}

TEST_CASE("fills: paths are filled apart and painted together", "[trim][fill][oracle]")
{
    // a square [0, 4]^2 and a donut inside it (circles R 1.5, r 0.5 about
    // (2, 2)), even-odd: as two paths the donut lies on the square (one
    // loop, the square's area); as one path even-odd leaves the donut's
    // ring empty (winding 2 there)
    auto square = [] { return closed_chain({ line(0, 0, 4, 0), line(4, 0, 4, 4), line(4, 4, 0, 4), line(0, 4, 0, 0) }); };
    const kerf_fill p0 = { 0, KERF_FILL_EVENODD }, p1 = { 1, KERF_FILL_EVENODD };
    Region two = fill_region({ square(), closed_chain(circle(2, 2, 1.5)), closed_chain(circle(2, 2, 0.5)) }, { p0, p1, p1 });
    CHECK(kerf_region_loop_count(two.r) == 1);
    CHECK(total_area(two.r) == Approx(16).epsilon(1e-12));
    Region one = fill_region({ square(), closed_chain(circle(2, 2, 1.5)), closed_chain(circle(2, 2, 0.5)) }, { p0, p0, p0 });
    CHECK(kerf_region_loop_count(one.r) == 3);
    CHECK(total_area(one.r) == Approx(16 - 2 * M_PI).epsilon(1e-12));
}

TEST_CASE("fills: overlapping circles by the nonzero and even-odd rules", "[trim][fill][oracle]")
{
    // unit circles 1.2 apart; the lens between them 2 acos(0.6) - 0.96
    const double lens = 2 * std::acos(0.6) - 0.6 * 1.6;
    for (bool ccw : { true, false }) {
        INFO("second circle " << (ccw ? "counter-clockwise" : "clockwise"));
        // nonzero: the union when both run one way; the two crescents when
        // they run opposite ways (winding 0 in the lens), as even-odd gives
        // whatever the directions
        Region nz = fill_region({ closed_chain(circle(0, 0, 1)), closed_chain(circle(1.2, 0, 1, ccw)) },
                                { { 0, KERF_FILL_NONZERO }, { 0, KERF_FILL_NONZERO } });
        CHECK(total_area(nz.r) == Approx(ccw ? 2 * M_PI - lens : 2 * M_PI - 2 * lens).epsilon(1e-9));
        CHECK(kerf_region_loop_count(nz.r) == (ccw ? 1u : 2u));
        Region eo = fill_region({ closed_chain(circle(0, 0, 1)), closed_chain(circle(1.2, 0, 1, ccw)) },
                                { { 0, KERF_FILL_EVENODD }, { 0, KERF_FILL_EVENODD } });
        CHECK(total_area(eo.r) == Approx(2 * M_PI - 2 * lens).epsilon(1e-9));
        CHECK(kerf_region_loop_count(eo.r) == 2);
        // as two paths: painted together, the union
        Region two = fill_region({ closed_chain(circle(0, 0, 1)), closed_chain(circle(1.2, 0, 1, ccw)) },
                                 { { 0, KERF_FILL_EVENODD }, { 1, KERF_FILL_EVENODD } });
        CHECK(total_area(two.r) == Approx(2 * M_PI - lens).epsilon(1e-9));
    }
}

TEST_CASE("fills: loops that share stretches", "[trim][fill][oracle]")
{
    auto poly = [](const std::vector<std::array<double, 2>> &p) { return polygon_chain(p, false); };
    const std::vector<std::array<double, 2>> A = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } };
    const kerf_fill nz = { 0, KERF_FILL_NONZERO }, eo = { 0, KERF_FILL_EVENODD }, nz1 = { 1, KERF_FILL_NONZERO };
    for (const kerf_fill &f : { nz, eo }) {
        INFO("rule " << f.rule);
        // two unit squares sharing an edge, the second drawn either way:
        // the 2 x 1 rectangle (six edges), shrunk by 0.1 one loop
        for (bool rev : { false, true }) {
            std::vector<std::array<double, 2>> B = { { 1, 0 }, { 2, 0 }, { 2, 1 }, { 1, 1 } };
            if (rev) std::reverse(B.begin(), B.end());
            Region r = fill_region({ poly(A), poly(B) }, { f, f });
            REQUIRE(kerf_region_loop_count(r.r) == 1);
            CHECK(kerf_curve_segment_count(kerf_region_loop(r.r, 0)) == 6);
            CHECK(total_area(r.r) == Approx(2).epsilon(1e-12));
            Region o = offset(r, -0.1, 1e-7);
            CHECK(kerf_region_loop_count(o.r) == 1);
            CHECK(total_area(o.r) == Approx(1.8 * 0.8).epsilon(1e-9));
        }
        // a square sharing half of that edge: one loop of eight edges
        Region p = fill_region({ poly(A), poly({ { 1, 0.5 }, { 2, 0.5 }, { 2, 1.5 }, { 1, 1.5 } }) }, { f, f });
        REQUIRE(kerf_region_loop_count(p.r) == 1);
        CHECK(kerf_curve_segment_count(kerf_region_loop(p.r, 0)) == 8);
        CHECK(total_area(p.r) == Approx(2).epsilon(1e-12));
    }
    // one square twice: the same way round, nonzero fills it and even-odd
    // not (winding 2); opposite ways neither (winding 0), as two paths both
    Region same = fill_region({ poly(A), poly(A) }, { nz, nz });
    CHECK(kerf_region_loop_count(same.r) == 1);
    CHECK(total_area(same.r) == Approx(1).epsilon(1e-12));
    Region twice = fill_region({ poly(A), poly(A) }, { eo, eo });
    CHECK(kerf_region_loop_count(twice.r) == 0);
    std::vector<std::array<double, 2>> Ar(A.rbegin(), A.rend());
    Region cancel = fill_region({ poly(A), poly(Ar) }, { nz, nz });
    CHECK(kerf_region_loop_count(cancel.r) == 0);
    Region paths = fill_region({ poly(A), poly(Ar) }, { nz, nz1 });
    CHECK(kerf_region_loop_count(paths.r) == 1);
    CHECK(total_area(paths.r) == Approx(1).epsilon(1e-12));
    // nothing filled offsets to nothing
    Region none = offset(cancel, 0.1, 1e-6);
    CHECK(kerf_region_loop_count(none.r) == 0);
}

TEST_CASE("random polygons filled by random rules are offset as the set they fill", "[trim][fill][property]")
{
    // 2-4 turned rectangles and triangles, each drawn either way round, in
    // one or two paths with a rule each; the model: a point is in path P's
    // set when the signed count of P's polygons around it (+1 drawn
    // counter-clockwise, -1 clockwise) is nonzero or odd by P's rule, in the
    // set when in some path's.  A third are shrunk copies of the one
    // before, inside it.
    Rng r(137);
    int tested = 0, used = 0, nested = 0;
    for (int trial = 0; trial < 30; ++trial) {
        PolySet u;
        size_t n = 2 + r.below(3);
        std::vector<int> sign, path;
        int rule[2] = { (int)r.below(2), (int)r.below(2) };
        for (size_t i = 0; i < n; ++i) {
            std::vector<std::array<double, 2>> p = random_convex(r, 0.5, 1.8);
            if (i > 0 && r.below(3) == 0) {
                // a third of them inside the one before: nesting, where
                // the rules differ most
                const auto &q = u.poly[i - 1];
                double mx = 0, my = 0, f = r.uniform(0.3, 0.6);
                for (const auto &v : q) {
                    mx += v[0] / q.size();
                    my += v[1] / q.size();
                }
                p = q;
                for (auto &v : p) v = { mx + f * (v[0] - mx), my + f * (v[1] - my) };
            }
            u.poly.push_back(p);
            sign.push_back(r.below(2) ? 1 : -1);
            path.push_back((int)r.below(2));
        }
        u.member = [&u, sign, path, rule](const double *q) {
            int sum[2] = { 0, 0 };
            for (size_t j = 0; j < u.poly.size(); ++j)
                if (PolySet::in_poly(u.poly[j], q)) sum[path[j]] += sign[j];
            for (int k = 0; k < 2; ++k)
                if (rule[k] == KERF_FILL_EVENODD ? sum[k] % 2 != 0 : sum[k] != 0) return true;
            return false;
        };
        // crossings away from the vertices (the model's and kerf's
        // crossings must be the same)
        bool ok = true;
        for (size_t i = 0; i < n && ok; ++i)
            for (size_t j = i + 1; j < n && ok; ++j)
                for (size_t k = 0; k < u.poly[i].size() && ok; ++k)
                    for (size_t m = 0; m < u.poly[j].size(); ++m) ok = ok && edges_cross(u, i, k, j, m) >= 0;
        if (!ok) continue;
        u.build();
        if (u.edges.empty()) continue;
        ++used;
        for (size_t i = 0; i < n; ++i)
            for (size_t j = 0; j < n; ++j) {
                bool all = i != j;
                for (const auto &v : u.poly[i]) all = all && PolySet::in_poly(u.poly[j], v.data());
                nested += all;
            }
        std::vector<kerf_curve *> loops;
        std::vector<kerf_fill> fills;
        for (size_t i = 0; i < n; ++i) {
            loops.push_back(polygon_chain(u.poly[i], sign[i] < 0));
            fills.push_back({ (uint32_t)path[i], rule[path[i]] });
        }
        Region in = fill_region(loops, fills);
        INFO("polygons " << n);
        tested += offsets_against(u, in, { -0.1, 0.05 }, trial);
    }
    CHECK(used >= 8);
    CHECK(tested >= 16);
    CHECK(nested >= 1);
}

TEST_CASE("fills: bad input gets a status and no region", "[trim][fill][badinput]")
{
    std::vector<kerf_curve *> cs = { closed_chain(circle(0, 0, 1)), closed_chain(circle(3, 0, 1)) };
    kerf_curve *open = chain({ line(0, 0, 1, 0) }, false);
    auto status = [&](std::vector<kerf_curve *> curves, const kerf_fill *fills, int *index) {
        kerf_region *r = reinterpret_cast<kerf_region *>(&cs);
        kerf_report rep = KERF_REPORT_INIT;
        kerf_status st = kerf_region_from_fills(curves.size(), curves.data(), fills, 1e-9, nullptr, &r, &rep);
        CHECK(r == nullptr);
        CHECK(std::string(rep.message).size() > 0);
        if (index) *index = (int)rep.index;
        return st;
    };
    int idx = -1;
    const kerf_fill ok[2] = { { 0, KERF_FILL_NONZERO }, { 0, KERF_FILL_NONZERO } };
    CHECK(status(cs, nullptr, nullptr) == KERF_ERR_NULL);
    CHECK(status({ cs[0], open }, ok, &idx) == KERF_ERR_INVALID);
    CHECK(idx == 1);
    const kerf_fill far[2] = { { 0, KERF_FILL_NONZERO }, { 2, KERF_FILL_NONZERO } };
    CHECK(status(cs, far, &idx) == KERF_ERR_INVALID);
    CHECK(idx == 1);
    const kerf_fill odd[2] = { { 0, KERF_FILL_NONZERO }, { 1, 7 } };
    CHECK(status(cs, odd, &idx) == KERF_ERR_INVALID);
    CHECK(idx == 1);
    const kerf_fill two[2] = { { 0, KERF_FILL_NONZERO }, { 0, KERF_FILL_EVENODD } };
    CHECK(status(cs, two, &idx) == KERF_ERR_INVALID);
    CHECK(idx == 1);
    {
        kerf_region *r = nullptr;
        CHECK(kerf_region_from_fills(0, cs.data(), ok, 1e-9, nullptr, &r, nullptr) == KERF_ERR_INVALID);
        CHECK(kerf_region_from_fills(2, cs.data(), ok, 1e-9, nullptr, nullptr, nullptr) == KERF_ERR_NULL);
        CHECK(r == nullptr);
    }
    for (kerf_curve *c : cs) kerf_curve_free(c);
    kerf_curve_free(open);
}

TEST_CASE("fills run out of memory cleanly at every allocation", "[trim][fill][badinput]")
{
    std::vector<kerf_curve *> cs = { closed_chain(circle(0, 0, 1)), closed_chain(circle(1.2, 0, 1, false)),
                                     closed_chain(circle(0.6, 0, 0.2)) };
    const kerf_fill f[3] = { { 0, KERF_FILL_EVENODD }, { 0, KERF_FILL_EVENODD }, { 1, KERF_FILL_NONZERO } };
    double ref = 0;
    {
        kerf_region *r = nullptr;
        REQUIRE(kerf_region_from_fills(3, cs.data(), f, 1e-9, nullptr, &r, nullptr) == KERF_OK);
        ref = total_area(r);
        kerf_region_free(r);
    }
    int nomem = 0;
    for (long k = 0;; ++k) {
        kt::Counting cnt;
        cnt.fail_after = k;
        kerf_allocator a = cnt.allocator();
        kerf_region *r = reinterpret_cast<kerf_region *>(&cnt);
        kerf_status st = kerf_region_from_fills(3, cs.data(), f, 1e-9, &a, &r, nullptr);
        INFO("failing at allocation " << k);
        if (st == KERF_OK) {
            CHECK(total_area(r) == Approx(ref).epsilon(1e-12));
        } else {
            CHECK(st == KERF_ERR_NOMEM);
            CHECK(r == nullptr);
            ++nomem;
        }
        kerf_region_free(st == KERF_OK ? r : nullptr);
        CHECK(cnt.allocs == cnt.frees);
        if (st == KERF_OK && cnt.allocs < k) break;
        if (k > 100000) break;
    }
    CHECK(nomem > 20);
    for (kerf_curve *c : cs) kerf_curve_free(c);
}

TEST_CASE("tolerances the coordinates cannot resolve are refused", "[trim]")
{
    // a circle of radius 1e8: its rational quarters close 2.4e-8 apart
    // (sin(2 pi) rounded), within its coordinates' rounding, and it is one
    // loop at the closing tolerance 1e-9; offset at 1e-15 of its radius it
    // gave no loop at all, at 1e-14 the right one, and below
    // KERF_TOL_REL_MIN = 1e-13 of the coordinates (and |d|) the tolerance is
    // refused
    const double R = 1e8;
    std::vector<kt::Seg> q;
    for (int k = 0; k < 4; ++k) {
        double a0 = k * M_PI / 2, a1 = (k + 1) * M_PI / 2, m = 0.5 * (a0 + a1), r1 = R / std::cos(M_PI / 4);
        kt::Seg s;
        s.degree = 2;
        s.pts = { R * std::cos(a0), R * std::sin(a0), r1 * std::cos(m), r1 * std::sin(m), R * std::cos(a1),
                  R * std::sin(a1) };
        s.w = { 1, std::cos(M_PI / 4), 1 };
        q.push_back(s);
    }
    Region in = make_region({ closed_chain(q) });
    kerf_report rep = KERF_REPORT_INIT;
    for (double rel : { 1e-6, 1e-10, 2e-13 }) {
        Region out;
        INFO("tol " << rel << " of the radius");
        REQUIRE(kerf_region_offset(in.r, 0.01 * R, rel * R, nullptr, nullptr, &out.r, &rep) >= 0);
        REQUIRE(kerf_region_loop_count(out.r) == 1);
        kerf_bezier s;
        kerf_curve_segment(kerf_region_loop(out.r, 0), 0, &s, nullptr, nullptr, nullptr);
        CHECK(std::hypot(s.points[0], s.points[1]) == Approx(1.01 * R).epsilon(1e-9));
    }
    kerf_region *r = nullptr;
    CHECK(kerf_region_offset(in.r, 0.01 * R, 1e-15 * R, nullptr, nullptr, &r, &rep) == KERF_ERR_RANGE);
    CHECK(std::strstr(rep.message, "double precision") != nullptr);
    CHECK(r == nullptr);
}

namespace {

// What the trimming makes of fixed random stars (grown and shrunk) and
// cornered profiles (miter and bevel joins): loops, segments, control points.
struct TrimWork {
    size_t loops = 0, segments = 0, control_points = 0;
};

void add_work(const Region &out, TrimWork &w)
{
    w.loops += kerf_region_loop_count(out.r);
    for (size_t i = 0; i < kerf_region_loop_count(out.r); ++i) {
        const kerf_curve *c = kerf_region_loop(out.r, i);
        size_t n = kerf_curve_segment_count(c);
        w.segments += n;
        for (size_t k = 0; k < n; ++k) {
            kerf_bezier s;
            REQUIRE(kerf_curve_segment(c, k, &s, nullptr, nullptr, nullptr) == KERF_OK);
            w.control_points += s.degree + 1;
        }
    }
}

TrimWork trim_work(double tol)
{
    Rng r(71, 20261214);
    TrimWork w;
    for (int trial = 0; trial < 6; ++trial) {
        Region st = make_region({ star(r, 3 + trial % 3, { 2, 4, 4.5 }, true) });
        for (double d : { -0.9, -0.5, 0.7 }) add_work(offset(st, d, tol), w);
    }
    for (int trial = 0; trial < 6; ++trial) {
        kerf_curve *c = cornered_profile(r, 5 + trial % 4);
        if (!c) continue;
        Region in = make_region({ c });
        for (int join : { KERF_JOIN_MITER, KERF_JOIN_BEVEL })
            for (double d : { -0.6, 0.4, 1.3 }) {
                kerf_trim_options o = joined_options(join);
                add_work(offset(in, d, tol, o), w);
            }
    }
    return w;
}

} // namespace

TEST_CASE("the trimming's output on fixed stars and cornered profiles is as recorded (pins its tuned constants)",
          "[trim][regression]")
{
    // Not a correctness test (the property tests check validity): the
    // figures the trimming's constants (KERF_TRIM_RAW, _KEEP, _JOIN, _TINY,
    // _TANGLE, ...) steer.  Moving one by a factor of two changes them or
    // breaks a validity test (tools/constants/pin.py, docs/constants.md); a
    // change of the trimming that moves them on purpose records the new
    // figures here with the trimming benchmark's before and after.
    struct Row {
        double tol;
        size_t loops, segments, control_points;
    };
    const Row rows[] = { { 1e-3, 54, 1059, 3726 }, { 1e-4, 54, 1304, 4706 }, { 1e-6, 54, 2109, 7926 } };
    for (const Row &row : rows) {
        TrimWork w = trim_work(row.tol);
        INFO("tol " << row.tol << ": " << w.loops << " loops, " << w.segments << " segments, " << w.control_points
                    << " control points");
        CHECK(w.loops == row.loops);
        CHECK(w.segments == row.segments);
        CHECK(w.control_points == row.control_points);
    }
}
