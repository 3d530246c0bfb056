// Surfaces: patch derivatives against central differences, split and
// elevation, B-spline surfaces against a Cox-de Boor oracle, curvatures
// against closed forms (sphere, the explicit quadratics of seed 002 13.47-13.52)
// and the offset's curvatures (13.20-13.24) against finite differences of the
// offset surface itself; the critical distance; bad input.
#include <catch2/catch.hpp>

#include "support.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

using kt::Rng;

namespace {

struct Patch {
    size_t m = 1, n = 1, dim = 3;
    std::vector<double> pts, w;
    kerf_patch view() const { return kerf_patch{ m, n, dim, pts.data(), w.empty() ? nullptr : w.data() }; }
};

Patch random_patch(Rng &r, size_t m, size_t n, bool rational)
{
    Patch p;
    p.m = m;
    p.n = n;
    for (size_t i = 0; i <= m; ++i)
        for (size_t j = 0; j <= n; ++j) {
            p.pts.push_back(double(i) / m + r.uniform(-0.15, 0.15));
            p.pts.push_back(double(j) / n + r.uniform(-0.15, 0.15));
            p.pts.push_back(r.uniform(-0.3, 0.3));
            if (rational) p.w.push_back(r.uniform(0.5, 2.0));
        }
    return p;
}

// z = (alpha x^2 + beta y^2) / 2 over [-1, 1]^2 as an exact biquadratic patch:
// x = 2u - 1 has Bernstein coefficients (-1, 0, 1), (2u - 1)^2 has (1, -1, 1).
Patch quadric(double alpha, double beta)
{
    Patch p;
    p.m = p.n = 2;
    const double lin[3] = { -1, 0, 1 }, sq[3] = { 1, -1, 1 };
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            p.pts.push_back(lin[i]);
            p.pts.push_back(lin[j]);
            p.pts.push_back(0.5 * (alpha * sq[i] + beta * sq[j]));
        }
    return p;
}

// A band of the sphere of radius R (longitude 0..90 degrees, latitude 0..45) as
// a rational biquadratic: the tensor product of two rational quadratic arcs.
Patch sphere_band(double R)
{
    Patch p;
    p.m = p.n = 2;
    const double h1 = M_PI / 4, h2 = M_PI / 8;
    const double lon[3][3] = { { 1, 0, 1 }, { 1, std::tan(h1), std::cos(h1) }, { 0, 1, 1 } };
    const double lat[3][3] = { { 1, 0, 1 }, { 1, std::tan(h2), std::cos(h2) }, { std::cos(2 * h2), std::sin(2 * h2), 1 } };
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            p.pts.push_back(R * lat[j][0] * lon[i][0]);
            p.pts.push_back(R * lat[j][0] * lon[i][1]);
            p.pts.push_back(R * lat[j][1]);
            p.w.push_back(lon[i][2] * lat[j][2]);
        }
    return p;
}

double dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

void cross(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

// The offset point S + d n by kerf's own frame (normal) at (u, v).
void offset_point(const kerf_patch &p, double d, double u, double v, double *o)
{
    kerf_surface_frame f;
    REQUIRE(kerf_patch_frame(&p, u, v, &f, nullptr) == KERF_OK);
    for (int q = 0; q < 3; ++q) o[q] = f.point[q] + d * f.normal[q];
}

// Curvatures of the surface X(u, v) from central differences of its points:
// normal X_u x X_v, I and II, then K, H, k_max, k_min with k = -II/I.
struct Numeric {
    double normal[3], K, H, kmax, kmin;
};

Numeric numeric_offset(const kerf_patch &p, double d, double u, double v, double h)
{
    double c[3], pu[3], mu[3], pv[3], mv[3], pp[3], pm[3], mp[3], mm[3];
    offset_point(p, d, u, v, c);
    offset_point(p, d, u + h, v, pu);
    offset_point(p, d, u - h, v, mu);
    offset_point(p, d, u, v + h, pv);
    offset_point(p, d, u, v - h, mv);
    offset_point(p, d, u + h, v + h, pp);
    offset_point(p, d, u + h, v - h, pm);
    offset_point(p, d, u - h, v + h, mp);
    offset_point(p, d, u - h, v - h, mm);
    double Xu[3], Xv[3], Xuu[3], Xvv[3], Xuv[3], n[3];
    for (int q = 0; q < 3; ++q) {
        Xu[q] = (pu[q] - mu[q]) / (2 * h);
        Xv[q] = (pv[q] - mv[q]) / (2 * h);
        Xuu[q] = (pu[q] - 2 * c[q] + mu[q]) / (h * h);
        Xvv[q] = (pv[q] - 2 * c[q] + mv[q]) / (h * h);
        Xuv[q] = (pp[q] - pm[q] - mp[q] + mm[q]) / (4 * h * h);
    }
    cross(Xu, Xv, n);
    double len = std::sqrt(dot(n, n));
    Numeric r;
    for (int q = 0; q < 3; ++q) r.normal[q] = n[q] / len;
    double E = dot(Xu, Xu), F = dot(Xu, Xv), G = dot(Xv, Xv);
    double L = dot(Xuu, r.normal), M = dot(Xuv, r.normal), N = dot(Xvv, r.normal), det = E * G - F * F;
    r.K = (L * N - M * M) / det;
    r.H = -(E * N - 2 * F * M + G * L) / (2 * det);
    double disc = std::sqrt(std::max(0.0, r.H * r.H - r.K));
    r.kmax = r.H + disc;
    r.kmin = r.H - disc;
    return r;
}

} // namespace

TEST_CASE("patch derivatives match central differences; split and elevation reproduce the patch",
          "[surface][property]")
{
    Rng r(71);
    for (int trial = 0; trial < 60; ++trial) {
        size_t m = 1 + r.below(5), n = 1 + r.below(5);
        Patch P = random_patch(r, m, n, trial % 2 == 1);
        kerf_patch p = P.view();
        double u = r.uniform(0.1, 0.9), v = r.uniform(0.1, 0.9), h = 1e-5, D[18], a[3], b[3], c[3], e[3];
        REQUIRE(kerf_patch_deriv(&p, u, v, D, nullptr) == KERF_OK);
        REQUIRE(kerf_patch_eval(&p, u, v, a, nullptr) == KERF_OK);
        for (int q = 0; q < 3; ++q) CHECK(D[q] == Approx(a[q]).margin(1e-14));
        REQUIRE(kerf_patch_eval(&p, u + h, v, a, nullptr) == KERF_OK);
        REQUIRE(kerf_patch_eval(&p, u - h, v, b, nullptr) == KERF_OK);
        REQUIRE(kerf_patch_eval(&p, u, v + h, c, nullptr) == KERF_OK);
        REQUIRE(kerf_patch_eval(&p, u, v - h, e, nullptr) == KERF_OK);
        for (int q = 0; q < 3; ++q) {
            CHECK(D[3 + q] == Approx((a[q] - b[q]) / (2 * h)).margin(1e-7));
            CHECK(D[6 + q] == Approx((c[q] - e[q]) / (2 * h)).margin(1e-7));
            CHECK(D[9 + q] == Approx((a[q] - 2 * D[q] + b[q]) / (h * h)).margin(2e-3));
            CHECK(D[15 + q] == Approx((c[q] - 2 * D[q] + e[q]) / (h * h)).margin(2e-3));
        }
        // the mixed partial from differences of S_u
        double Dp[18], Dm[18];
        REQUIRE(kerf_patch_deriv(&p, u, v + h, Dp, nullptr) == KERF_OK);
        REQUIRE(kerf_patch_deriv(&p, u, v - h, Dm, nullptr) == KERF_OK);
        for (int q = 0; q < 3; ++q) CHECK(D[12 + q] == Approx((Dp[3 + q] - Dm[3 + q]) / (2 * h)).margin(1e-6));
        // split in u and v at t: the halves reproduce S
        size_t cnt = (m + 1) * (n + 1);
        std::vector<double> lp(cnt * 3), lw(cnt), hp(cnt * 3), hw(cnt);
        for (int dir = 0; dir < 2; ++dir) {
            double t = r.uniform(0.2, 0.8);
            REQUIRE(kerf_patch_split(&p, dir, t, lp.data(), lw.data(), hp.data(), hw.data(), nullptr) == KERF_OK);
            kerf_patch lo{ m, n, 3, lp.data(), P.w.empty() ? nullptr : lw.data() };
            kerf_patch hi{ m, n, 3, hp.data(), P.w.empty() ? nullptr : hw.data() };
            for (int k = 0; k < 10; ++k) {
                double s = r.uniform(), q2 = r.uniform(), x[3], y[3];
                REQUIRE(kerf_patch_eval(&lo, s, q2, x, nullptr) == KERF_OK);
                REQUIRE(kerf_patch_eval(&p, dir == 0 ? s * t : s, dir == 0 ? q2 : q2 * t, y, nullptr) == KERF_OK);
                for (int z = 0; z < 3; ++z) CHECK(x[z] == Approx(y[z]).margin(1e-13));
                REQUIRE(kerf_patch_eval(&hi, s, q2, x, nullptr) == KERF_OK);
                REQUIRE(kerf_patch_eval(&p, dir == 0 ? t + s * (1 - t) : s, dir == 0 ? q2 : t + q2 * (1 - t), y,
                                        nullptr) == KERF_OK);
                for (int z = 0; z < 3; ++z) CHECK(x[z] == Approx(y[z]).margin(1e-13));
            }
        }
        // elevation by (1, 2)
        std::vector<double> ep((m + 2) * (n + 3) * 3), ew((m + 2) * (n + 3));
        REQUIRE(kerf_patch_elevate(&p, 1, 2, ep.data(), ew.data(), nullptr) == KERF_OK);
        kerf_patch el{ m + 1, n + 2, 3, ep.data(), P.w.empty() ? nullptr : ew.data() };
        for (int k = 0; k < 10; ++k) {
            double s = r.uniform(), q2 = r.uniform(), x[3], y[3];
            REQUIRE(kerf_patch_eval(&el, s, q2, x, nullptr) == KERF_OK);
            REQUIRE(kerf_patch_eval(&p, s, q2, y, nullptr) == KERF_OK);
            for (int z = 0; z < 3; ++z) CHECK(x[z] == Approx(y[z]).margin(1e-13));
        }
    }
}

TEST_CASE("curvatures of the explicit quadratics (seed 002 13.47-13.52) and of a sphere", "[surface][oracle]")
{
    // at the origin n = e_z, L = alpha, N = beta: principal curvatures -alpha, -beta
    for (auto ab : std::vector<std::pair<double, double>>{ { -2, 2 }, { 1.75, 2 }, { 0, 2 }, { 2, 2 }, { 2, 4 } }) {
        double alpha = ab.first, beta = ab.second;
        Patch Q = quadric(alpha, beta);
        kerf_patch p = Q.view();
        kerf_surface_frame f;
        REQUIRE(kerf_patch_frame(&p, 0.5, 0.5, &f, nullptr) == KERF_OK);
        CHECK(f.normal[2] == Approx(1).margin(1e-15));
        CHECK(f.k_max == Approx(std::max(-alpha, -beta)).margin(1e-12));
        CHECK(f.k_min == Approx(std::min(-alpha, -beta)).margin(1e-12));
        CHECK(f.K == Approx(alpha * beta).margin(1e-12));
        CHECK(f.H == Approx(-(alpha + beta) / 2).margin(1e-12));
        // the offset's curvatures there: -alpha / (1 - d alpha), -beta / (1 - d beta)
        // relative to n; where g = (1 - d alpha)(1 - d beta) < 0 the offset's
        // normal is -n (13.20) and both signs flip with it (13.23-13.24)
        for (double d : { 0.2, -0.3, 0.9 }) {
            if (std::fabs(1 - d * alpha) < 1e-9 || std::fabs(1 - d * beta) < 1e-9) continue;
            double g = (1 - d * alpha) * (1 - d * beta), sg = g > 0 ? 1 : -1;
            double ka = -sg * alpha / (1 - d * alpha), kb = -sg * beta / (1 - d * beta);
            kerf_surface_frame o;
            REQUIRE(kerf_patch_offset_frame(&p, d, 0.5, 0.5, &o, nullptr) == KERF_OK);
            INFO("alpha " << alpha << " beta " << beta << " d " << d);
            CHECK(o.k_max == Approx(std::max(ka, kb)).margin(1e-11));
            CHECK(o.k_min == Approx(std::min(ka, kb)).margin(1e-11));
            CHECK(o.normal[2] == Approx(sg).margin(1e-15)); // 13.20's flip
            CHECK(o.point[2] == Approx(d).margin(1e-15));
        }
    }
    // the sphere band of radius 2 with its outward normal: k = 1/2 everywhere;
    // its offset by d is the sphere of radius 2 + d
    Patch S = sphere_band(2.0);
    kerf_patch p = S.view();
    Rng r(72);
    for (int k = 0; k < 50; ++k) {
        double u = r.uniform(), v = r.uniform();
        kerf_surface_frame f, o;
        REQUIRE(kerf_patch_frame(&p, u, v, &f, nullptr) == KERF_OK);
        CHECK(std::sqrt(dot(f.point, f.point)) == Approx(2).margin(1e-14));
        CHECK(dot(f.normal, f.point) == Approx(2).margin(1e-13));
        CHECK(f.k_max == Approx(0.5).margin(1e-12));
        CHECK(f.k_min == Approx(0.5).margin(1e-12));
        for (double d : { 1.0, -0.5, -3.0 }) {
            REQUIRE(kerf_patch_offset_frame(&p, d, u, v, &o, nullptr) == KERF_OK);
            CHECK(std::sqrt(dot(o.point, o.point)) == Approx(std::fabs(2 + d)).margin(1e-13));
            // g = (1 + d/2)^2 > 0: the offset's normal stays n (13.20).  Past the
            // centre (d = -3) the offset is the sphere of radius 1 run through
            // antipodally, n points into it, and its curvature is 1/(2 + d) = -1
            CHECK(dot(o.normal, f.normal) == Approx(1).margin(1e-14));
            CHECK(o.k_max == Approx(1 / (2 + d)).margin(1e-12));
            CHECK(o.k_min == Approx(1 / (2 + d)).margin(1e-12));
            CHECK(o.K == Approx(1 / ((2 + d) * (2 + d))).margin(1e-12));
        }
    }
}

TEST_CASE("a cylinder offsets exactly to the cylinder of radius R + d", "[surface][oracle]")
{
    // a quarter of the cylinder x^2 + y^2 = R^2, 0 <= z <= 3, as a rational
    // (2, 1) patch: the arc along u, the axis along v; n points outwards
    const double R = 1.5, h = M_PI / 4;
    Patch C;
    C.m = 2;
    C.n = 1;
    const double arc[3][3] = { { R, 0, 1 }, { R, R * std::tan(h), std::cos(h) }, { R * std::cos(2 * h), R * std::sin(2 * h), 1 } };
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 2; ++j) {
            C.pts.push_back(arc[i][0]);
            C.pts.push_back(arc[i][1]);
            C.pts.push_back(3.0 * j);
            C.w.push_back(arc[i][2]);
        }
    kerf_patch p = C.view();
    Rng r(77);
    for (int k = 0; k < 40; ++k) {
        double u = r.uniform(), v = r.uniform();
        for (double d : { 0.5, -0.7, -2.5 }) {
            kerf_surface_frame o;
            REQUIRE(kerf_patch_offset_frame(&p, d, u, v, &o, nullptr) == KERF_OK);
            CHECK(std::hypot(o.point[0], o.point[1]) == Approx(std::fabs(R + d)).margin(1e-13));
            // curvature around 1/|R + d|, along the axis 0: past the axis (d = -2.5)
            // 1 + d k < 0, the offset's normal is -n (13.20), which points out of
            // the offset cylinder there, so its curvature is positive again
            double around = 1 / std::fabs(R + d);
            CHECK(std::max(o.k_max, o.k_min) == Approx(std::max(around, 0.0)).margin(1e-12));
            CHECK(std::min(o.k_max, o.k_min) == Approx(std::min(around, 0.0)).margin(1e-12));
            CHECK(o.K == Approx(0).margin(1e-12));
        }
    }
    double kmin, kmax, dpos, dneg;
    REQUIRE(kerf_patch_curvature_range(&p, &kmin, &kmax, &dpos, &dneg, nullptr) == KERF_OK);
    CHECK(kmax == Approx(1 / R).margin(1e-12));
    CHECK(dneg == Approx(-R).margin(1e-12)); // the axis
    CHECK(std::isinf(dpos));
}

TEST_CASE("the offset's normal and curvatures (13.20-13.24) match finite differences of the offset itself",
          "[surface][property]")
{
    Rng r(73);
    int tested = 0, flipped = 0;
    for (int trial = 0; trial < 40; ++trial) {
        Patch P = random_patch(r, 2 + r.below(2), 2 + r.below(2), trial % 2 == 0);
        kerf_patch p = P.view();
        double u = r.uniform(0.2, 0.8), v = r.uniform(0.2, 0.8);
        kerf_surface_frame f;
        REQUIRE(kerf_patch_frame(&p, u, v, &f, nullptr) == KERF_OK);
        // distances on both sides, some beyond a focal point (sign flips)
        double rho = 1 / std::max(std::fabs(f.k_max), std::fabs(f.k_min));
        for (double t : { -0.5, 0.3, 1.7, -2.5 }) {
            double d = t * rho;
            double gmax = 1 + d * f.k_max, gmin = 1 + d * f.k_min;
            if (std::fabs(gmax) < 0.2 || std::fabs(gmin) < 0.2) continue; // too near a ridge for differences
            kerf_surface_frame o;
            REQUIRE(kerf_patch_offset_frame(&p, d, u, v, &o, nullptr) == KERF_OK);
            Numeric nm = numeric_offset(p, d, u, v, 1e-4);
            INFO("trial " << trial << " d " << d << " g " << gmax * gmin);
            CHECK(dot(o.normal, nm.normal) == Approx(1).margin(1e-6));
            double scale = std::max({ 1.0, std::fabs(o.k_max), std::fabs(o.k_min) });
            CHECK(o.K == Approx(nm.K).margin(2e-4 * scale * scale));
            CHECK(o.H == Approx(nm.H).margin(2e-4 * scale));
            CHECK(o.k_max == Approx(nm.kmax).margin(2e-4 * scale));
            CHECK(o.k_min == Approx(nm.kmin).margin(2e-4 * scale));
            // the offset's own fundamental forms give the same curvatures
            double det = o.E * o.G - o.F * o.F, K2 = (o.L * o.N - o.M * o.M) / det;
            double H2 = -(o.E * o.N - 2 * o.F * o.M + o.G * o.L) / (2 * det);
            CHECK(K2 == Approx(o.K).margin(1e-9 * scale * scale));
            CHECK(H2 == Approx(o.H).margin(1e-9 * scale));
            ++tested;
            flipped += gmax * gmin < 0;
        }
    }
    CHECK(tested >= 60);
    CHECK(flipped >= 10);
}

TEST_CASE("critical offset distances of the explicit quadratics", "[surface][oracle]")
{
    // elliptic paraboloid z = (1.75 x^2 + 2 y^2)/2: the curvature is largest at the
    // vertex, k_min = -2 there, so d_pos = 1/2 (seed: self-intersection for d > 1/beta);
    // k_max < 0 everywhere: no critical distance on the other side
    Patch Q = quadric(1.75, 2.0);
    kerf_patch p = Q.view();
    double kmin, kmax, dpos, dneg;
    REQUIRE(kerf_patch_curvature_range(&p, &kmin, &kmax, &dpos, &dneg, nullptr) == KERF_OK);
    CHECK(kmin == Approx(-2).margin(1e-9));
    CHECK(dpos == Approx(0.5).margin(1e-9));
    CHECK(kmax < 0);
    CHECK(std::isinf(dneg));
    // hyperbolic paraboloid alpha = -2, beta = 2: k in [-2, 2] at the vertex
    Patch Hq = quadric(-2, 2);
    kerf_patch h = Hq.view();
    REQUIRE(kerf_patch_curvature_range(&h, &kmin, &kmax, &dpos, &dneg, nullptr) == KERF_OK);
    CHECK(kmin == Approx(-2).margin(1e-9));
    CHECK(kmax == Approx(2).margin(1e-9));
    CHECK(dpos == Approx(0.5).margin(1e-9));
    CHECK(dneg == Approx(-0.5).margin(1e-9));
    // beyond the critical distance the offset frame reports the ridge region by its sign flip
    kerf_surface_frame o;
    REQUIRE(kerf_patch_offset_frame(&p, 0.55, 0.5, 0.5, &o, nullptr) == KERF_OK); // (1 - 0.55 1.75)(1 - 0.55 2) < 0
    CHECK(o.normal[2] == Approx(-1).margin(1e-15));
}

namespace {

double cox(const std::vector<double> &U, size_t i, size_t p, double t)
{
    if (p == 0) return (U[i] <= t && t < U[i + 1]) ? 1.0 : 0.0;
    double a = 0.0, b = 0.0;
    if (U[i + p] > U[i]) a = (t - U[i]) / (U[i + p] - U[i]) * cox(U, i, p - 1, t);
    if (U[i + p + 1] > U[i + 1]) b = (U[i + p + 1] - t) / (U[i + p + 1] - U[i + 1]) * cox(U, i + 1, p - 1, t);
    return a + b;
}

} // namespace

TEST_CASE("B-spline surfaces: patches and evaluation against a Cox-de Boor oracle", "[surface][property]")
{
    Rng r(74);
    for (int trial = 0; trial < 24; ++trial) {
        size_t p = 1 + r.below(3), q = 1 + r.below(3), nu = p + 1 + r.below(4), nv = q + 1 + r.below(4);
        bool clamped = trial % 3 != 0, rational = trial % 2 == 0;
        auto knots = [&](size_t deg, size_t cnt) {
            std::vector<double> U;
            double x = 0;
            for (size_t i = 0; i < cnt + deg + 1; ++i) {
                if (clamped && (i <= deg || i >= cnt)) {
                    U.push_back(i <= deg ? 0.0 : double(cnt - deg));
                    continue;
                }
                U.push_back(clamped ? double(i - deg) : x);
                x += 1.0;
            }
            if (clamped && deg >= 2 && r.uniform() < 0.5 && cnt > deg + 2) U[deg + 2] = U[deg + 1]; // a double knot
            return U;
        };
        std::vector<double> Uu = knots(p, nu), Uv = knots(q, nv), pts, w;
        for (size_t i = 0; i < nu * nv; ++i) {
            pts.push_back(r.uniform(-1, 1));
            pts.push_back(r.uniform(-1, 1));
            pts.push_back(r.uniform(-1, 1));
            w.push_back(rational ? r.uniform(0.5, 2) : 1.0);
        }
        kerf_bspline_surface s{ p, q, nu, nv, 3, pts.data(), rational ? w.data() : nullptr, Uu.data(), Uv.data() };
        size_t cu = 0, cv = 0;
        REQUIRE(kerf_bspline_surface_patch_count(&s, &cu, &cv, nullptr) == KERF_OK);
        CHECK(cu >= 1);
        CHECK(cv >= 1);
        double a = Uu[p], b = Uu[nu], c = Uv[q], e = Uv[nv];
        // knot insertion in u and in v leaves the surface unchanged
        for (int dir = 0; dir < 2; ++dir) {
            size_t deg = dir ? q : p, times = 1 + r.below(deg);
            double t = dir ? r.uniform(c, e) : r.uniform(a, b);
            size_t ncu = dir ? nu : nu + times, ncv = dir ? nv + times : nv;
            std::vector<double> np(ncu * ncv * 3), nw(ncu * ncv), nk((dir ? nv : nu) + times + deg + 1);
            REQUIRE(kerf_bspline_surface_insert_knot(&s, dir, t, times, np.data(), rational ? nw.data() : nullptr, nk.data(),
                                                     nullptr) == KERF_OK);
            kerf_bspline_surface s2{ p, q, ncu, ncv, 3, np.data(), rational ? nw.data() : nullptr,
                                     dir ? Uu.data() : nk.data(), dir ? nk.data() : Uv.data() };
            for (int k = 0; k < 10; ++k) {
                double u = r.uniform(a, b), v = r.uniform(c, e), x1[3], x2[3];
                REQUIRE(kerf_bspline_surface_eval(&s, u, v, x1, nullptr) == KERF_OK);
                REQUIRE(kerf_bspline_surface_eval(&s2, u, v, x2, nullptr) == KERF_OK);
                for (int z = 0; z < 3; ++z) CHECK(x2[z] == Approx(x1[z]).margin(1e-12));
            }
        }
        for (int k = 0; k < 20; ++k) {
            double u = r.uniform(a, b), v = r.uniform(c, e), x[3], ref[3] = { 0, 0, 0 }, den = 0;
            for (size_t i = 0; i < nu; ++i)
                for (size_t j = 0; j < nv; ++j) {
                    double bb = cox(Uu, i, p, u) * cox(Uv, j, q, v) * w[i * nv + j];
                    den += bb;
                    for (int z = 0; z < 3; ++z) ref[z] += bb * pts[(i * nv + j) * 3 + z];
                }
            REQUIRE(kerf_bspline_surface_eval(&s, u, v, x, nullptr) == KERF_OK);
            for (int z = 0; z < 3; ++z) CHECK(x[z] == Approx(ref[z] / den).margin(1e-12));
        }
    }
}

TEST_CASE("ridges of the paraboloid's offset are the predicted circles; they appear only past 1/beta",
          "[surface][oracle][ridge]")
{
    // z = beta r^2 / 2: k_parallel = -beta / sqrt(1 + beta^2 r^2) is k_min and
    // k_meridian = -beta / (1 + beta^2 r^2)^(3/2) is k_max, so 1 + d k_min = 0 on
    // r = sqrt((beta d)^2 - 1) / beta (the circle of 13.57) and 1 + d k_max = 0
    // on r = sqrt((beta d)^(2/3) - 1) / beta; x = 2u - 1, y = 2v - 1.
    const double beta = 2.0;
    Patch Q = quadric(beta, beta);
    kerf_patch p = Q.view();
    std::vector<kerf_ridge_point> pts(20000);
    size_t n = 0;
    for (double d : { 0.6, 0.8 }) {
        REQUIRE(kerf_patch_ridges(&p, d, 96, pts.data(), pts.size(), &n, nullptr) == KERF_OK);
        double rmin = std::sqrt(beta * beta * d * d - 1) / beta, rmax = std::sqrt(std::pow(beta * d, 2.0 / 3) - 1) / beta;
        int curves_min = -1, curves_max = -1, count_min = 0, count_max = 0;
        double worst = 0, amin = 1e9, amax = -1e9;
        for (size_t k = 0; k < n; ++k) {
            const kerf_ridge_point &q = pts[k];
            double x = 2 * q.u - 1, y = 2 * q.v - 1, r = std::hypot(x, y);
            worst = std::max(worst, std::fabs(r - (q.which == 0 ? rmin : rmax)));
            if (q.which == 0) {
                ++count_min;
                if (curves_min != q.curve) curves_min = curves_min < 0 ? q.curve : -2;
                CHECK(q.closed == 1);
                double a = std::atan2(y, x);
                amin = std::min(amin, a);
                amax = std::max(amax, a);
            } else {
                ++count_max;
                if (curves_max != q.curve) curves_max = curves_max < 0 ? q.curve : -2;
            }
            // the space points: on the paraboloid, and S + d n
            CHECK(q.point[2] == Approx(0.5 * beta * (x * x + y * y)).margin(1e-12));
        }
        INFO("d " << d);
        CHECK(worst < 1e-9);
        CHECK(count_min > 30);
        CHECK(count_max > 10);
        CHECK(curves_min >= 0); // one closed curve each
        CHECK(curves_max >= 0);
        CHECK(amin < -3.0);
        CHECK(amax > 3.0);
    }
    // below d = 1/beta there is no ridge
    REQUIRE(kerf_patch_ridges(&p, 0.45, 96, pts.data(), pts.size(), &n, nullptr) == KERF_OK);
    CHECK(n == 0);
    // the elliptic paraboloid (1.75, 2): for 1/2 < d < 1/1.75 only the k_min ridge exists
    Patch E = quadric(1.75, 2.0);
    kerf_patch e = E.view();
    REQUIRE(kerf_patch_ridges(&e, 0.55, 96, pts.data(), pts.size(), &n, nullptr) == KERF_OK);
    REQUIRE(n > 0);
    for (size_t k = 0; k < n; ++k) {
        CHECK(pts[k].which == 0);
        kerf_surface_frame f;
        REQUIRE(kerf_patch_frame(&e, pts[k].u, pts[k].v, &f, nullptr) == KERF_OK);
        CHECK(1 + 0.55 * f.k_min == Approx(0).margin(1e-10));
    }
    // a buffer too small: KERF_ERR_BUFFER with the count needed, nothing written
    kerf_report rep = KERF_REPORT_INIT;
    std::vector<kerf_ridge_point> small(3);
    small[0].u = -7;
    CHECK(kerf_patch_ridges(&p, 0.6, 96, small.data(), small.size(), &n, &rep) == KERF_ERR_BUFFER);
    CHECK((size_t)rep.index == n);
    CHECK(small[0].u == -7);
    CHECK(kerf_patch_ridges(&p, 0.6, 5000, small.data(), small.size(), &n, &rep) == KERF_ERR_INVALID);
}

namespace {

// Newton for the foot point of q on the patch from (bu, bv): the distance.
double newton_foot(const kerf_patch &p, const double *q, double bu, double bv)
{
    for (int it = 0; it < 40; ++it) {
        double D[18];
        kerf_patch_deriv(&p, bu, bv, D, nullptr);
        double r[3] = { D[0] - q[0], D[1] - q[1], D[2] - q[2] };
        double g0 = dot(r, D + 3), g1 = dot(r, D + 6);
        double h00 = dot(D + 3, D + 3) + dot(r, D + 9), h01 = dot(D + 3, D + 6) + dot(r, D + 12),
               h11 = dot(D + 6, D + 6) + dot(r, D + 15), det = h00 * h11 - h01 * h01;
        if (!(det > 0)) break;
        double du = -(h11 * g0 - h01 * g1) / det, dv = -(h00 * g1 - h01 * g0) / det;
        bu = std::min(1.0, std::max(0.0, bu + du));
        bv = std::min(1.0, std::max(0.0, bv + dv));
        if (std::fabs(du) + std::fabs(dv) < 1e-15) break;
    }
    double x[3];
    kerf_patch_eval(&p, bu, bv, x, nullptr);
    return std::hypot(std::hypot(x[0] - q[0], x[1] - q[1]), x[2] - q[2]);
}

// The distance from q to the patch: Newton from the best point of a 9 x 9
// neighbourhood of (u, v) and from the best of a 17 x 17 grid over the
// patch, and never more than the best sample (Newton unguarded can end
// farther than it started: a random rational quartic at seed 2, offset by
// 2e-4, had a sample 2e-4 from its patch measured 0.24 away).
double nearest_dist(const kerf_patch &p, const double *q, double u, double v)
{
    double bu = u, bv = v, best = 1e300, gu = 0, gv = 0, gbest = 1e300, x[3];
    for (int s2 = -4; s2 <= 4; ++s2)
        for (int t2 = -4; t2 <= 4; ++t2) {
            double uu = std::min(1.0, std::max(0.0, u + 0.02 * s2)), vv = std::min(1.0, std::max(0.0, v + 0.02 * t2));
            kerf_patch_eval(&p, uu, vv, x, nullptr);
            double dd = std::hypot(std::hypot(x[0] - q[0], x[1] - q[1]), x[2] - q[2]);
            if (dd < best) {
                best = dd;
                bu = uu;
                bv = vv;
            }
        }
    for (int s2 = 0; s2 <= 16; ++s2)
        for (int t2 = 0; t2 <= 16; ++t2) {
            kerf_patch_eval(&p, s2 / 16.0, t2 / 16.0, x, nullptr);
            double dd = std::hypot(std::hypot(x[0] - q[0], x[1] - q[1]), x[2] - q[2]);
            if (dd < gbest) {
                gbest = dd;
                gu = s2 / 16.0;
                gv = t2 / 16.0;
            }
        }
    return std::min(std::min(best, gbest), std::min(newton_foot(p, q, bu, bv), newton_foot(p, q, gu, gv)));
}

// Independent of kerf_patch_offset_error: the approximation sampled densely
// through kerf_bspline_surface_eval, each sample's distance to the
// progenitor (nearest_dist) against |d|.
double independent_error(const kerf_patch &p, double d, const kerf_bspline_surface &a, int grid)
{
    double worst = 0;
    for (int i = 0; i <= grid; ++i)
        for (int j = 0; j <= grid; ++j) {
            double u = double(i) / grid, v = double(j) / grid, q[3];
            if (kerf_bspline_surface_eval(&a, u, v, q, nullptr) != KERF_OK) return 1e300;
            worst = std::max(worst, std::fabs(nearest_dist(p, q, u, v) - std::fabs(d)));
        }
    return worst;
}

} // namespace

TEST_CASE("offset surface approximation meets its tolerance, measured independently", "[surface][approx]")
{
    Rng r(75);
    struct Case {
        Patch P;
        double d;
    };
    std::vector<Case> cases;
    cases.push_back({ quadric(1.75, 2.0), 0.1 });
    cases.push_back({ sphere_band(2.0), 0.5 });
    for (size_t deg : { 2, 3, 4, 5 }) cases.push_back({ random_patch(r, deg, deg == 5 ? 3 : deg, deg != 2), 0.0 });
    int ci = 0;
    for (Case &c : cases) {
        kerf_patch p = c.P.view();
        if (c.d == 0.0) {
            // a third of the critical distance: the offset is regular
            double dpos, dneg;
            REQUIRE(kerf_patch_curvature_range(&p, nullptr, nullptr, &dpos, &dneg, nullptr) == KERF_OK);
            c.d = std::min(0.3 * std::min(dpos, -dneg), 0.2);
        }
        for (int method : { KERF_SURFACE_APPROX_LSQ, KERF_SURFACE_APPROX_NET })
            for (double tol : { 1e-2, 1e-3, 1e-4 }) {
                // the net method is second order (4^L patches): 1e-4 is the benchmark's
                if (method == KERF_SURFACE_APPROX_NET && tol < 1e-3) continue;
                kerf_surface_approx_options o = KERF_SURFACE_APPROX_OPTIONS_INIT;
                o.method = method;
                o.max_level = method == KERF_SURFACE_APPROX_NET ? 5 : 6;
                kerf_surface *s = nullptr;
                kerf_report rep = KERF_REPORT_INIT;
                kerf_status st = kerf_patch_offset_approx(&p, c.d, tol, &o, nullptr, &s, &rep);
                INFO("case " << ci << " method " << method << " tol " << tol << ": " << rep.message);
                REQUIRE(s != nullptr);
                kerf_bspline_surface v;
                REQUIRE(kerf_surface_view(s, &v, nullptr) == KERF_OK);
                double e = independent_error(p, c.d, v, 16);
                INFO("reported " << rep.residual << ", independent " << e << ", net " << v.count_u << " x " << v.count_v);
                // the least-squares fit meets every tolerance here; the net
                // method may run out of levels, and then says so
                if (method == KERF_SURFACE_APPROX_LSQ) CHECK(st == KERF_OK);
                if (st == KERF_OK) {
                    CHECK(rep.residual <= tol);
                    CHECK(e <= 1.05 * tol);
                } else {
                    CHECK(st == KERF_WARN_TOLERANCE); // not a silent miss
                    CHECK(rep.residual > tol);
                }
                CHECK(e <= rep.residual * (1 + 1e-9)); // the driver's measure is the stricter
                kerf_surface_free(s);
            }
        ++ci;
    }
}

TEST_CASE("the offset mesh: exact vertices, chordal tolerance, consistent orientation", "[surface][mesh]")
{
    // the sphere band of radius 2 offset by 0.5: every vertex on the sphere of
    // radius 2.5, every triangle within the chordal tolerance of it (measured
    // at random points of every triangle: 2.5 - |x|), triangles facing outwards
    Patch S = sphere_band(2.0);
    kerf_patch p = S.view();
    Rng r(76);
    for (double tol : { 1e-2, 1e-3, 1e-4 }) {
        kerf_mesh *m = nullptr;
        kerf_report rep = KERF_REPORT_INIT;
        REQUIRE(kerf_patch_offset_mesh(&p, 0.5, tol, nullptr, nullptr, &m, &rep) == KERF_OK);
        kerf_mesh_data md;
        REQUIRE(kerf_mesh_get(m, &md, nullptr) == KERF_OK);
        CHECK(rep.residual <= tol);
        // adaptive: fewer triangles than the uniform grid of its finest level
        size_t n = (size_t)rep.iterations;
        CHECK(md.triangle_count <= 2 * n * n);
        CHECK(md.triangle_count >= 32);
        // no cracks: every directed edge once; every edge off the patch's
        // boundary also the other way round (its neighbour)
        std::map<std::pair<uint32_t, uint32_t>, int> edges;
        for (size_t t = 0; t < md.triangle_count; ++t)
            for (int k = 0; k < 3; ++k) ++edges[{ md.triangles[3 * t + k], md.triangles[3 * t + (k + 1) % 3] }];
        size_t open = 0;
        for (auto &e : edges) {
            CHECK(e.second == 1);
            if (!edges.count({ e.first.second, e.first.first })) {
                const double *a = md.uv + 2 * e.first.first, *b = md.uv + 2 * e.first.second;
                bool border = (a[0] == b[0] && (a[0] == 0 || a[0] == 1)) || (a[1] == b[1] && (a[1] == 0 || a[1] == 1));
                CHECK(border);
                ++open;
            }
        }
        CHECK(open > 0);
        double worst_v = 0, worst_t = 0;
        for (size_t v = 0; v < md.vertex_count; ++v) {
            const double *x = md.vertices + 3 * v, *nn = md.normals + 3 * v;
            worst_v = std::max(worst_v, std::fabs(std::sqrt(dot(x, x)) - 2.5));
            CHECK(dot(nn, x) == Approx(2.5).margin(1e-12)); // outward unit normals
            CHECK(md.k_max[v] == Approx(0.4).margin(1e-12));
        }
        CHECK(worst_v < 1e-13);
        for (size_t t = 0; t < md.triangle_count; ++t) {
            const uint32_t *tr = md.triangles + 3 * t;
            const double *a = md.vertices + 3 * tr[0], *b = md.vertices + 3 * tr[1], *c = md.vertices + 3 * tr[2];
            double ab[3], ac[3], nt[3];
            for (int k = 0; k < 3; ++k) {
                ab[k] = b[k] - a[k];
                ac[k] = c[k] - a[k];
            }
            cross(ab, ac, nt);
            CHECK(dot(nt, md.normals + 3 * tr[0]) > 0);
            for (int k = 0; k < 3; ++k) {
                double w1 = r.uniform(), w2 = r.uniform() * (1 - w1), x[3];
                for (int q = 0; q < 3; ++q) x[q] = a[q] + w1 * ab[q] + w2 * ac[q];
                worst_t = std::max(worst_t, 2.5 - std::sqrt(dot(x, x)));
            }
        }
        INFO("tol " << tol << " grid " << n << " worst inside triangles " << worst_t);
        // midpoints are where the driver measures; inside a triangle the
        // deviation of a sphere is at most 4/3 of its edge midpoints'
        CHECK(worst_t <= 4.0 / 3.0 * tol);
        kerf_mesh_free(m);
    }
    kerf_mesh *m = nullptr;
    CHECK(kerf_patch_offset_mesh(&p, 0.5, 0.0, nullptr, nullptr, &m, nullptr) == KERF_ERR_INVALID);
    CHECK(m == nullptr);
    CHECK(kerf_patch_offset_mesh(&p, std::nan(""), 1e-3, nullptr, nullptr, &m, nullptr) == KERF_ERR_NONFINITE);
    CHECK(kerf_patch_offset_mesh(&p, 0.5, 1e-3, nullptr, nullptr, nullptr, nullptr) == KERF_ERR_NULL);
    CHECK(kerf_mesh_get(nullptr, nullptr, nullptr) == KERF_ERR_NULL);
}

TEST_CASE("self-intersection curves of the explicit quadratics' offsets match 13.53-13.59", "[surface][oracle][selfx]")
{
    // Derived (the seed's 13.57 and 13.58 print (beta d)^2 - 1 for the height;
    // it is (beta d)^2 + 1): pairs (x, y), (x, -y) meet where W = |(-a x, -b y, 1)|
    // equals b d, i.e. on the ellipse a^2 x^2 + b^2 y^2 = (b d)^2 - 1, at the
    // point (x (b - a)/b, 0, a b X^2 / (2 (b - a)) + ((b d)^2 + 1) / (2 b)).
    // Parameters: x = 2u - 1, y = 2v - 1.
    std::vector<kerf_selfx_point> pts(50000);
    size_t n = 0;
    auto check_y_curves = [&](double a, double b, double d, bool expect_x_too) {
        Patch Q = quadric(a, b);
        kerf_patch p = Q.view();
        REQUIRE(kerf_patch_offset_self_intersect(&p, d, 1.0 / 128, pts.data(), pts.size(), &n, nullptr) == KERF_OK);
        INFO("alpha " << a << " beta " << b << " d " << d);
        REQUIRE(n > 10);
        double worst = 0, xmin = 1e9, xmax = -1e9;
        int ycount = 0, xcount = 0;
        for (size_t k = 0; k < n; ++k) {
            const kerf_selfx_point &q = pts[k];
            double x1 = 2 * q.s - 1, y1 = 2 * q.t - 1, x2 = 2 * q.u - 1, y2 = 2 * q.v - 1;
            if (std::fabs(x1 - x2) < 1e-7) { // a y-direction pair
                ++ycount;
                worst = std::max(worst, std::fabs(y1 + y2));
                worst = std::max(worst, std::fabs(a * a * x1 * x1 + b * b * y1 * y1 - (b * d * b * d - 1)));
                double X = x1 * (b - a) / b;
                worst = std::max(worst, std::fabs(q.point[0] - X));
                worst = std::max(worst, std::fabs(q.point[1]));
                worst = std::max(worst, std::fabs(q.point[2] - ((b - a) != 0 ? a * b * X * X / (2 * (b - a)) : 0.0) -
                                                  (b * d * b * d + 1) / (2 * b)));
                xmin = std::min(xmin, x1);
                xmax = std::max(xmax, x1);
            } else { // an x-direction pair: (x, y), (-x, y) on a^2 x^2 + b^2 y^2 = (a d)^2 - 1
                ++xcount;
                worst = std::max(worst, std::fabs(x1 + x2));
                worst = std::max(worst, std::fabs(y1 - y2));
                worst = std::max(worst, std::fabs(a * a * x1 * x1 + b * b * y1 * y1 - (a * d * a * d - 1)));
                double Y = y1 * (a - b) / a;
                worst = std::max(worst, std::fabs(q.point[0]));
                worst = std::max(worst, std::fabs(q.point[2] - a * b * Y * Y / (2 * (a - b)) - (a * d * a * d + 1) / (2 * a)));
            }
        }
        CHECK(worst < 1e-9);
        CHECK(ycount > 10);
        CHECK((xcount > 10) == expect_x_too);
        return std::make_pair(xmin, xmax);
    };
    // elliptic paraboloid: only the y-direction curve for 1/beta < d < 1/alpha, both past 1/alpha
    auto r1 = check_y_curves(1.75, 2.0, 0.55, false);
    double half = std::sqrt(4 * 0.55 * 0.55 - 1) / 1.75; // the ellipse's x half-axis
    CHECK(r1.first < -0.95 * half);
    CHECK(r1.second > 0.95 * half);
    check_y_curves(1.75, 2.0, 0.6, true);
    // hyperbolic paraboloid (the pre-image ellipse is a circle for |alpha| = beta)
    check_y_curves(-2.0, 2.0, 0.6, false);
    // parabolic cylinder: the pre-images are the lines y = +-sqrt((beta d)^2 - 1)/beta across the patch
    auto r3 = check_y_curves(0.0, 2.0, 0.6, false);
    CHECK(r3.first < -0.999);
    CHECK(r3.second > 0.999);
    // the paraboloid (alpha = beta, umbilic): the whole circle of pre-images
    // a^2 (x^2 + y^2) = (a d)^2 - 1 meets in the one point (0, 0, ((a d)^2 + 1)/(2a)):
    // one isolated, closed pre-image curve
    {
        Patch Pq = quadric(2.0, 2.0);
        kerf_patch pq = Pq.view();
        REQUIRE(kerf_patch_offset_self_intersect(&pq, 0.6, 1.0 / 128, pts.data(), pts.size(), &n, nullptr) == KERF_OK);
        REQUIRE(n > 50);
        double worst = 0, amin = 1e9, amax = -1e9;
        for (size_t k = 0; k < n; ++k) {
            const kerf_selfx_point &q = pts[k];
            CHECK(q.isolated == 1);
            CHECK(q.curve == pts[0].curve);
            double x = 2 * q.s - 1, y = 2 * q.t - 1;
            worst = std::max(worst, std::fabs(std::hypot(x, y) - std::sqrt(1.44 - 1) / 2));
            worst = std::max(worst, std::fabs(q.point[0]) + std::fabs(q.point[1]) + std::fabs(q.point[2] - 2.44 / 4));
            amin = std::min(amin, std::atan2(y, x));
            amax = std::max(amax, std::atan2(y, x));
        }
        CHECK(worst < 1e-9);
        CHECK(pts[0].closed == 1);
        CHECK(amin < -3.0);
        CHECK(amax > 3.0);
    }
    // below the critical distance there is none
    Patch E = quadric(1.75, 2.0);
    kerf_patch e = E.view();
    REQUIRE(kerf_patch_offset_self_intersect(&e, 0.45, 0, pts.data(), pts.size(), &n, nullptr) == KERF_OK);
    CHECK(n == 0);
    kerf_report rep = KERF_REPORT_INIT;
    CHECK(kerf_patch_offset_self_intersect(&e, 0.55, 0.5, pts.data(), pts.size(), &n, &rep) == KERF_ERR_INVALID);
    std::vector<kerf_selfx_point> small(2);
    CHECK(kerf_patch_offset_self_intersect(&e, 0.55, 0, small.data(), small.size(), &n, &rep) == KERF_ERR_BUFFER);
    CHECK((size_t)rep.index == n);
}

TEST_CASE("a degenerate patch's self-intersection search ends, and what it reports is true")
{
    // (found by fuzz_surface: tests/fuzz/regress/surface) control points
    // piled up near (-8, -8, -8), cells of no size whose offsets all
    // overlap: every converged seed was compared with every point found
    // (now a hash of them) and a trimmed mesh ran the search twice (now
    // once).  The points it reports: both pre-images on the same offset
    // point.
    const double pts[12 * 3] = {-7.9765625, -7.9609375, -7.984375, -7.9765625, -8, -7.9921875, -8, -8, -8,
                                -7.8515625, -8, -7.9921875, -7.9765625, -7.9765625, -7.984375, -7.9765625,
                                -6.9609375, -7.984375, -7.9765625, -8, -7.9921875, 7.953125, 0.3125, 0.125,
                                -0.3125, 1, -6.375, 0.3125, -1, 0.5625, 0.3125, -0.3125, 0.125, 0.3125, 0.3125, -8};
    kerf_patch p = {2, 3, 3, pts, nullptr};
    std::vector<kerf_selfx_point> out(200000);
    {
        // its step of 3e-306: no curve could be traced across the domain
        // within a curve's points, nor any found point recognised (every
        // seed traced to the limit): refused
        size_t n = 0;
        kerf_report rep = KERF_REPORT_INIT;
        CHECK(kerf_patch_offset_self_intersect(&p, 0.625, 3.2044404483656242e-306, out.data(), out.size(), &n,
                                               &rep) == KERF_ERR_INVALID);
        CHECK(std::string(rep.message).find("must be in [0.0001, 0.25]") != std::string::npos);
    }
    for (double step : {1e-4, 0.0}) {
        size_t n = 0;
        kerf_report rep = KERF_REPORT_INIT;
        kerf_status st = kerf_patch_offset_self_intersect(&p, 0.625, step, out.data(), out.size(), &n, &rep);
        REQUIRE(st >= 0);
        double worst = 0;
        for (size_t k = 0; k < n; k += 7) {
            kerf_surface_frame a, b;
            if (kerf_patch_offset_frame(&p, 0.625, out[k].s, out[k].t, &a, nullptr) != KERF_OK ||
                kerf_patch_offset_frame(&p, 0.625, out[k].u, out[k].v, &b, nullptr) != KERF_OK)
                continue;
            for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(a.point[c] - b.point[c]));
        }
        CHECK(worst < 1e-6);
    }
}

TEST_CASE("a self-intersection search that finds thousands of curves stops at 100 000 points and says so",
          "[surface][selfx]")
{
    // (fuzz_surface: tests/fuzz/regress/surface/thousands-of-curves) a
    // bilinear sliver 0.04 wide and 7.7 long offset by -8: the offsets of
    // nearly all its cells cross.  The mesh's search (step 1/64) traced
    // 3 455 curves, 740 000 points (40 s under the sanitizers, run three
    // times); it now stops past KERF_SX_MAX_TOTAL, with the warning the
    // trimmed mesh passes on, and what it found is true
    const double pts[12] = { -8, -8, -7.9765625, -8, -0.3046875, -8, -7.9765625, -7.984375, -7.9765625,
                             -7.9609375, -7.984375, -7.9765625 };
    kerf_patch p = { 1, 1, 3, pts, nullptr };
    std::vector<kerf_selfx_point> out(130000);
    size_t n = 0;
    kerf_report rep = KERF_REPORT_INIT;
    CHECK(kerf_patch_offset_self_intersect(&p, -8.0, 1.0 / 64, out.data(), out.size(), &n, &rep) ==
          KERF_WARN_ILL_CONDITIONED);
    CHECK(n > 100000);
    CHECK(n <= 120000);
    CHECK(std::string(rep.message).find("points traced") != std::string::npos);
    double worst = 0;
    for (size_t k = 0; k < n; k += 97) {
        kerf_surface_frame a, b;
        if (kerf_patch_offset_frame(&p, -8.0, out[k].s, out[k].t, &a, nullptr) != KERF_OK ||
            kerf_patch_offset_frame(&p, -8.0, out[k].u, out[k].v, &b, nullptr) != KERF_OK)
            continue;
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(a.point[c] - b.point[c]));
    }
    CHECK(worst < 1e-6);
}

namespace {

// Global distance from q to the quadric patch: grid search, then Newton.
double global_distance(const kerf_patch &p, const double *q)
{
    double bu = 0.5, bv = 0.5, best = 1e300;
    for (int i = 0; i <= 16; ++i)
        for (int j = 0; j <= 16; ++j) {
            double x[3];
            kerf_patch_eval(&p, i / 16.0, j / 16.0, x, nullptr);
            double dd = std::hypot(std::hypot(x[0] - q[0], x[1] - q[1]), x[2] - q[2]);
            if (dd < best) {
                best = dd;
                bu = i / 16.0;
                bv = j / 16.0;
            }
        }
    return std::min(best, newton_foot(p, q, bu, bv));
}

} // namespace

TEST_CASE("the trimmed offset mesh of the umbilic paraboloid", "[surface][mesh][selfx]")
{
    // its self-intersection is one point with a circle of pre-images: the disc
    // inside is the swallowtail and is cut away
    Patch Q = quadric(2.0, 2.0);
    kerf_patch p = Q.view();
    kerf_mesh *m = nullptr;
    REQUIRE(kerf_patch_offset_mesh(&p, 0.6, 4e-3, nullptr, nullptr, &m, nullptr) == KERF_OK);
    kerf_mesh_data md;
    REQUIRE(kerf_mesh_get(m, &md, nullptr) == KERF_OK);
    double r = std::sqrt(1.44 - 1) / 2, inside = 0;
    for (size_t v = 0; v < md.vertex_count; ++v) {
        double x = 2 * md.uv[2 * v] - 1, y = 2 * md.uv[2 * v + 1] - 1;
        inside = std::max(inside, r - std::hypot(x, y));
    }
    CHECK(inside < 0.02 * r); // no vertex deeper inside than the cut's resolution
    kerf_mesh_free(m);
}

TEST_CASE("the trimmed offset mesh leaves no triangle in the swallowtail", "[surface][mesh][selfx]")
{
    // the elliptic paraboloid's offset at d = 0.55 has a swallowtail between its
    // y-direction self-intersection and its ridges: there the offset lies closer
    // than d to the surface.  Untrimmed, vertices there show it; trimmed, every
    // vertex is at distance d (its own foot point is its nearest)
    Patch Q = quadric(1.75, 2.0);
    kerf_patch p = Q.view();
    const double d = 0.55, tol = 4e-3;
    for (int trim : { 0, 1 }) {
        kerf_mesh_options o = KERF_MESH_OPTIONS_INIT;
        o.trim = trim;
        kerf_mesh *m = nullptr;
        kerf_report rep = KERF_REPORT_INIT;
        REQUIRE(kerf_patch_offset_mesh(&p, d, tol, &o, nullptr, &m, &rep) == KERF_OK);
        kerf_mesh_data md;
        REQUIRE(kerf_mesh_get(m, &md, nullptr) == KERF_OK);
        // (near its ridges the offset has a cuspidal edge: the adaptive mesh is
        // finest there, so the untrimmed one is large -- sampled, not all)
        double worst = 0;
        size_t vstep = std::max<size_t>(1, md.vertex_count / 2000), tstep = std::max<size_t>(1, md.triangle_count / 2000);
        INFO("vertices " << md.vertex_count << ", triangles " << md.triangle_count);
        for (size_t v = 0; v < md.vertex_count; ++v) {
            // all vertices near the cut (the pre-image ellipse 1.75^2 x^2 + 4 y^2 = 4 d^2 - 1), a sample elsewhere
            double x = 2 * md.uv[2 * v] - 1, y = 2 * md.uv[2 * v + 1] - 1;
            bool near = std::fabs(1.75 * 1.75 * x * x + 4 * y * y - (4 * d * d - 1)) < 0.03;
            if (!near && v % vstep) continue;
            double def = d - global_distance(p, md.vertices + 3 * v);
            worst = std::max(worst, def);
        }
        // triangle centroids too: nothing of the mesh is inside the swallowtail
        double worst_c = 0;
        for (size_t t = 0; t < md.triangle_count; t += tstep) {
            double c[3] = { 0, 0, 0 };
            for (int k = 0; k < 3; ++k)
                for (int q = 0; q < 3; ++q) c[q] += md.vertices[3 * md.triangles[3 * t + k] + q] / 3;
            worst_c = std::max(worst_c, d - global_distance(p, c) - 2 * tol); // a chord is inside by its sagitta
        }
        INFO("trim " << trim << ": vertices up to " << worst << " closer than d, centroids " << worst_c);
        if (trim) {
            // the cut follows the curve to 2^-6 of a grid cell: vertices on it
            // may lie inside by a hair, never by more than tol
            CHECK(worst <= tol);
            CHECK(worst_c <= 0);
            // every vertex is used
            std::vector<int> used(md.vertex_count, 0);
            for (size_t t = 0; t < 3 * md.triangle_count; ++t) used[md.triangles[t]] = 1;
            CHECK(std::count(used.begin(), used.end(), 0) == 0);
        } else {
            CHECK(worst > 0.005); // the check sees the swallowtail
        }
        kerf_mesh_free(m);
    }
}

namespace {

// The mesh's defects an exporter or a solid modeller refuses: edges of more
// than two triangles or twice in one direction, T-junctions (a vertex at
// the middle of another triangle's free edge), vertices where the
// triangles form more than one fan, triangles of zero area.
struct Defects {
    size_t bad_edges = 0, tjunctions = 0, pinched = 0, zero_area = 0;
};

// The area of triangle t in space.
double triangle_area(const kerf_mesh_data &md, size_t t)
{
    const double *A = md.vertices + 3 * md.triangles[3 * t], *B = md.vertices + 3 * md.triangles[3 * t + 1],
                 *C = md.vertices + 3 * md.triangles[3 * t + 2];
    double u[3], w[3];
    for (int k = 0; k < 3; ++k) {
        u[k] = B[k] - A[k];
        w[k] = C[k] - A[k];
    }
    return 0.5 * std::hypot(std::hypot(u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2]), u[0] * w[1] - u[1] * w[0]);
}

Defects mesh_defects(const kerf_mesh_data &md)
{
    Defects df;
    std::map<std::pair<uint32_t, uint32_t>, int> dir;
    for (size_t t = 0; t < md.triangle_count; ++t)
        for (int k = 0; k < 3; ++k) ++dir[{ md.triangles[3 * t + k], md.triangles[3 * t + (k + 1) % 3] }];
    std::set<std::pair<double, double>> uvs;
    for (size_t v = 0; v < md.vertex_count; ++v) uvs.insert({ md.uv[2 * v], md.uv[2 * v + 1] });
    for (const auto &e : dir) {
        auto back = dir.find({ e.first.second, e.first.first });
        if (e.second > 1) ++df.bad_edges;
        if (back != dir.end()) continue;
        const double *a = md.uv + 2 * e.first.first, *b = md.uv + 2 * e.first.second;
        if (uvs.count({ 0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]) })) ++df.tjunctions;
    }
    // fans: the triangles about each vertex, joined where they share an edge through it
    std::vector<std::vector<size_t>> around(md.vertex_count);
    for (size_t t = 0; t < md.triangle_count; ++t)
        for (int k = 0; k < 3; ++k) around[md.triangles[3 * t + k]].push_back(t);
    for (size_t v = 0; v < md.vertex_count; ++v) {
        const auto &ts = around[v];
        std::vector<size_t> comp(ts.size());
        for (size_t i = 0; i < ts.size(); ++i) comp[i] = i;
        std::function<size_t(size_t)> root = [&](size_t i) { return comp[i] == i ? i : comp[i] = root(comp[i]); };
        for (size_t i = 0; i < ts.size(); ++i)
            for (size_t j = i + 1; j < ts.size(); ++j) {
                int shared = 0;
                for (int a = 0; a < 3; ++a)
                    for (int b = 0; b < 3; ++b)
                        shared += md.triangles[3 * ts[i] + a] == md.triangles[3 * ts[j] + b];
                if (shared == 2) comp[root(i)] = root(j);
            }
        size_t roots = 0;
        for (size_t i = 0; i < ts.size(); ++i) roots += root(i) == i;
        if (roots > 1) ++df.pinched;
    }
    for (size_t t = 0; t < md.triangle_count; ++t)
        if (!(triangle_area(md, t) > 5e-15)) ++df.zero_area;
    return df;
}

} // namespace

TEST_CASE("the cut follows the self-intersection: conforming, exact, no larger than the untrimmed mesh",
          "[surface][mesh][selfx]")
{
    // the elliptic paraboloid past its critical distance 0.5 (tol 1e-3 and
    // 1e-4 of its box's diagonal) and past both (1.2), the umbilic one (a
    // point-type self-intersection, its disc cut out), the hyperbolic one at
    // 1.3.  A vertex is inside the swallowtail when its offset point is
    // nearer than |d| - tol/2 to the patch; an edge between the sides is cut
    // at that bound (bisection), one vertex shared by the triangles on both
    // sides: no T-junction, no pinched vertex, no sliver of zero area, and
    // every vertex at distance d within tol.  Before, the cut halved the
    // triangles its polygons crossed 6 times and kept those whose centroid
    // was outside: at d = 0.6, tol 1e-3 (absolute), 107 680 vertices for
    // 4 187 untrimmed, 5 161 T-junctions, 26 249 pinched vertices; at tol
    // 1e-3 / 1e-4 of 2 sqrt 2, vertices up to 8.4 / 83.7 tol inside the
    // swallowtail (191 tol at d = 1.2).
    struct Case {
        double a, b, d, tol;
    };
    for (const Case &c : { Case{ 1.75, 2.0, 0.6, 1e-3 }, Case{ 1.75, 2.0, 0.6, 1e-4 }, Case{ 1.75, 2.0, 0.55, 4e-3 },
                           Case{ 2.0, 2.0, 0.6, 1e-3 }, Case{ 1.75, 2.0, 1.2, 1e-3 }, Case{ -2.0, 2.0, 1.3, 1e-3 } }) {
        Patch Q = quadric(c.a, c.b);
        kerf_patch p = Q.view();
        double zmax = 0.5 * (c.a + c.b), tol = c.tol * std::sqrt(8.0 + zmax * zmax); /* of the box's diagonal */
        kerf_mesh *m = nullptr, *u = nullptr;
        kerf_mesh_options o = KERF_MESH_OPTIONS_INIT;
        o.trim = 0;
        // (>= 0: the hyperbolic one's self-intersection search stops early, a
        // warning; its sides are by distance all the same)
        REQUIRE(kerf_patch_offset_mesh(&p, c.d, tol, nullptr, nullptr, &m, nullptr) >= 0);
        REQUIRE(kerf_patch_offset_mesh(&p, c.d, tol, &o, nullptr, &u, nullptr) >= 0);
        kerf_mesh_data md, ud;
        REQUIRE(kerf_mesh_get(m, &md, nullptr) == KERF_OK);
        REQUIRE(kerf_mesh_get(u, &ud, nullptr) == KERF_OK);
        INFO("alpha " << c.a << ", d " << c.d << ", tol " << c.tol << ": " << md.vertex_count << " vertices ("
                      << ud.vertex_count << " untrimmed), " << md.triangle_count << " triangles");
        Defects df = mesh_defects(md);
        CHECK(df.bad_edges == 0);
        CHECK(df.tjunctions == 0);
        CHECK(df.pinched == 0);
        CHECK(df.zero_area == 0);
        CHECK(md.vertex_count <= ud.vertex_count + ud.vertex_count / 10);
        // (a vertex is an exact offset point: its own foot point is at d, so
        // it is never farther; inside the swallowtail it is closer)
        double closer = 0;
        size_t step = std::max<size_t>(1, md.vertex_count / 3000);
        for (size_t v = 0; v < md.vertex_count; v += step)
            closer = std::max(closer, c.d - global_distance(p, md.vertices + 3 * v));
        INFO("closer than d by up to " << closer / tol << " tol");
        CHECK(closer <= tol);
        kerf_mesh_free(m);
        kerf_mesh_free(u);
    }
}

TEST_CASE("a swallowtail whose self-intersection lies beyond the patch is cut too", "[surface][mesh][selfx]")
{
    // the parabolic cylinder z = y^2 at d = 1.2: its pre-images would meet at
    // |y| = 1.09, beyond the patch, so no self-intersection is traced; the
    // whole patch's offset lies closer than d to the patch (between its
    // ridges, and in the wings up to the unseen curve).  Cut by the polygons
    // alone, it was kept whole (every vertex 45 to 206 tol inside)
    Patch Q = quadric(0.0, 2.0);
    kerf_patch p = Q.view();
    kerf_mesh *m = nullptr;
    REQUIRE(kerf_patch_offset_mesh(&p, 1.2, 3e-3, nullptr, nullptr, &m, nullptr) >= 0);
    kerf_mesh_data md;
    REQUIRE(kerf_mesh_get(m, &md, nullptr) == KERF_OK);
    CHECK(md.triangle_count == 0);
    CHECK(md.vertex_count == 0);
    kerf_mesh_free(m);
    // below the critical distance 0.5 nothing is cut
    REQUIRE(kerf_patch_offset_mesh(&p, 0.4, 3e-3, nullptr, nullptr, &m, nullptr) == KERF_OK);
    REQUIRE(kerf_mesh_get(m, &md, nullptr) == KERF_OK);
    kerf_mesh *u = nullptr;
    kerf_mesh_options o = KERF_MESH_OPTIONS_INIT;
    o.trim = 0;
    REQUIRE(kerf_patch_offset_mesh(&p, 0.4, 3e-3, &o, nullptr, &u, nullptr) == KERF_OK);
    kerf_mesh_data ud;
    REQUIRE(kerf_mesh_get(u, &ud, nullptr) == KERF_OK);
    CHECK(md.triangle_count == ud.triangle_count);
    kerf_mesh_free(m);
    kerf_mesh_free(u);
}

TEST_CASE("the cut makes no sliver: corners within 0.1 tol of it are on it (KERF_MESH_CUT_SNAP)",
          "[surface][mesh][selfx]")
{
    // across distances past the critical one, elliptic, hyperbolic and
    // umbilic paraboloids: no triangle of area below 1e-12 tol^2.  Cut where
    // the curve crosses an edge a rounding away from its end (snap 0), the
    // same sweep at tol 1e-3 and 1e-4 gave 3 147 such triangles, some of
    // area 0; with the snap the smallest was 6.5e-8 tol^2
    size_t slivers = 0;
    double smallest = HUGE_VAL;
    for (double a : { 1.75, -2.0, 2.0 })
        for (int k = 0; k < 8; ++k) {
            double d = 0.52 + 0.1 * k, zmax = 0.5 * (std::fabs(a) + 2.0), tol = 1e-3 * std::sqrt(8.0 + zmax * zmax);
            Patch Q = quadric(a, 2.0);
            kerf_patch p = Q.view();
            kerf_mesh *m = nullptr;
            REQUIRE(kerf_patch_offset_mesh(&p, d, tol, nullptr, nullptr, &m, nullptr) >= 0);
            kerf_mesh_data md;
            REQUIRE(kerf_mesh_get(m, &md, nullptr) == KERF_OK);
            for (size_t t = 0; t < md.triangle_count; ++t) {
                double area = triangle_area(md, t);
                smallest = std::min(smallest, area / (tol * tol));
                if (area <= 1e-12 * tol * tol) ++slivers;
            }
            kerf_mesh_free(m);
        }
    INFO("smallest triangle " << smallest << " tol^2");
    CHECK(slivers == 0);
}

namespace {

// z = |x| on [-1, 1] x [0, 1]: cubic in u with a triple knot at 1/2 (a C0
// crease, two patches), linear in v.  Its offset towards the valley (d > 0)
// is two planes whose parts past their crossing lie nearer than d to the
// other half: a cut across the patches.
struct Vee {
    std::vector<double> pts, ku{ 0, 0, 0, 0, 0.5, 0.5, 0.5, 1, 1, 1, 1 }, kv{ 0, 0, 1, 1 };
    Vee()
    {
        for (int i = 0; i < 7; ++i) {
            double x = -1.0 + i / 3.0;
            for (int j = 0; j < 2; ++j) {
                pts.push_back(x);
                pts.push_back(j);
                pts.push_back(std::fabs(x));
            }
        }
    }
    kerf_bspline_surface view() const { return kerf_bspline_surface{ 3, 1, 7, 2, 3, pts.data(), nullptr, ku.data(), kv.data() }; }
    // distance from q to the V (two segments in x-z; y stays in [0, 1])
    static double dist(const double *q)
    {
        double best = HUGE_VAL;
        for (int s = -1; s <= 1; s += 2) {
            double t = std::max(0.0, std::min(1.0, (s * q[0] + q[2]) / 2.0)); // foot at (s t, t)
            best = std::min(best, std::hypot(q[0] - s * t, q[2] - t));
        }
        return best;
    }
};

} // namespace

TEST_CASE("two patches whose offsets cross are cut against each other and zipped closed", "[surface][mesh][selfx]")
{
    // d = 0.3, tol 1e-3: every vertex within tol of d from the surface, and
    // the crease closed: each directed edge once, the only boundary on the
    // domain's border, one disk (V - E + F = 1).  Untrimmed, the parts past
    // the crossing lie up to 0.21 nearer than d
    Vee V;
    kerf_bspline_surface s = V.view();
    const double d = 0.3, tol = 1e-3;
    kerf_mesh *m = nullptr, *u = nullptr;
    kerf_report rep = KERF_REPORT_INIT;
    REQUIRE(kerf_bspline_surface_offset_mesh(&s, d, tol, nullptr, nullptr, &m, &rep) == KERF_OK);
    kerf_mesh_data md;
    REQUIRE(kerf_mesh_get(m, &md, nullptr) == KERF_OK);
    REQUIRE(md.triangle_count > 0);
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t i = 0; i < md.vertex_count; ++i) {
        double g = Vee::dist(md.vertices + 3 * i);
        lo = std::min(lo, g);
        hi = std::max(hi, g);
    }
    CHECK(lo >= d - tol);
    CHECK(hi <= d + tol);
    std::map<std::pair<uint32_t, uint32_t>, int> directed;
    for (size_t t = 0; t < md.triangle_count; ++t)
        for (int e = 0; e < 3; ++e) ++directed[{ md.triangles[3 * t + e], md.triangles[3 * t + (e + 1) % 3] }];
    size_t open = 0, inner = 0;
    for (const auto &kv : directed) {
        CHECK(kv.second == 1);
        if (directed.count({ kv.first.second, kv.first.first })) continue;
        ++open;
        for (uint32_t x : { kv.first.first, kv.first.second }) {
            double uu = md.uv[2 * x], vv = md.uv[2 * x + 1];
            bool border = std::fabs(uu) < 1e-12 || std::fabs(uu - 1) < 1e-12 || std::fabs(vv) < 1e-12 ||
                          std::fabs(vv - 1) < 1e-12;
            inner += !border;
        }
    }
    CHECK(open > 0);
    CHECK(inner == 0);
    std::set<uint32_t> used(md.triangles, md.triangles + 3 * md.triangle_count);
    long euler = long(used.size()) - long((directed.size() + open) / 2) + long(md.triangle_count);
    CHECK(euler == 1);
    kerf_mesh_options o = KERF_MESH_OPTIONS_INIT;
    o.trim = 0;
    REQUIRE(kerf_bspline_surface_offset_mesh(&s, d, tol, &o, nullptr, &u, nullptr) == KERF_OK);
    kerf_mesh_data ud;
    REQUIRE(kerf_mesh_get(u, &ud, nullptr) == KERF_OK);
    double ulo = HUGE_VAL;
    for (size_t i = 0; i < ud.vertex_count; ++i) ulo = std::min(ulo, Vee::dist(ud.vertices + 3 * i));
    CHECK(ulo < d - 0.2);
    kerf_mesh_free(m);
    kerf_mesh_free(u);
    // bad input
    CHECK(kerf_bspline_surface_offset_mesh(&s, d, tol, nullptr, nullptr, nullptr, nullptr) == KERF_ERR_NULL);
    CHECK(kerf_bspline_surface_offset_mesh(&s, d, 0.0, nullptr, nullptr, &m, nullptr) == KERF_ERR_INVALID);
    CHECK(m == nullptr);
    kerf_bspline_surface flat = s;
    flat.dim = 2;
    CHECK(kerf_bspline_surface_offset_mesh(&flat, d, tol, nullptr, nullptr, &m, &rep) == KERF_ERR_INVALID);
    CHECK(kerf_bspline_surface_offset_mesh(nullptr, d, tol, nullptr, nullptr, &m, &rep) == KERF_ERR_NULL);
}

TEST_CASE("offset approximation of a whole NURBS surface (several spans)", "[surface][approx]")
{
    // a rational bicubic B-spline surface with 3 x 3 spans and bumps
    Rng r(78);
    const size_t cu = 6, cv = 6;
    std::vector<double> pts, w, U = { 0, 0, 0, 0, 1, 2, 3, 3, 3, 3 };
    for (size_t i = 0; i < cu; ++i)
        for (size_t j = 0; j < cv; ++j) {
            pts.push_back(double(i) / (cu - 1) + r.uniform(-0.05, 0.05));
            pts.push_back(double(j) / (cv - 1) + r.uniform(-0.05, 0.05));
            pts.push_back(r.uniform(-0.12, 0.12));
            w.push_back(r.uniform(0.7, 1.4));
        }
    kerf_bspline_surface s{ 3, 3, cu, cv, 3, pts.data(), w.data(), U.data(), U.data() };
    // a third of the critical distance over all its patches
    size_t nu, nv;
    REQUIRE(kerf_bspline_surface_patch_count(&s, &nu, &nv, nullptr) == KERF_OK);
    std::vector<double> pp(nu * nv * 16 * 3), pw(nu * nv * 16);
    REQUIRE(kerf_bspline_surface_to_patches(&s, pp.data(), pw.data(), nullptr, nullptr, nullptr) == KERF_OK);
    double dcrit = 1e300;
    for (size_t k = 0; k < nu * nv; ++k) {
        kerf_patch pk{ 3, 3, 3, pp.data() + k * 48, pw.data() + k * 16 };
        double dpos, dneg;
        REQUIRE(kerf_patch_curvature_range(&pk, nullptr, nullptr, &dpos, &dneg, nullptr) == KERF_OK);
        dcrit = std::min({ dcrit, dpos, -dneg });
    }
    const double d = std::min(0.3 * dcrit, 0.1);
    // the progenitor sampled once for the independent nearest-point search
    const int G = 60;
    std::vector<double> grid((G + 1) * (G + 1) * 3);
    for (int i = 0; i <= G; ++i)
        for (int j = 0; j <= G; ++j)
            REQUIRE(kerf_bspline_surface_eval(&s, 3.0 * i / G, 3.0 * j / G, grid.data() + (i * (G + 1) + j) * 3, nullptr) == KERF_OK);
    auto distance = [&](const double *q) {
        int bi = 0, bj = 0;
        double best = 1e300;
        for (int i = 0; i <= G; ++i)
            for (int j = 0; j <= G; ++j) {
                const double *x = grid.data() + (i * (G + 1) + j) * 3;
                double dd = std::hypot(std::hypot(x[0] - q[0], x[1] - q[1]), x[2] - q[2]);
                if (dd < best) {
                    best = dd;
                    bi = i;
                    bj = j;
                }
            }
        // two finer local searches around the best sample
        double cu0 = 3.0 * bi / G, cv0 = 3.0 * bj / G, h = 3.0 / G;
        for (int pass = 0; pass < 4; ++pass) {
            double nu0 = cu0, nv0 = cv0;
            for (int a = -5; a <= 5; ++a)
                for (int b = -5; b <= 5; ++b) {
                    double u = std::min(3.0, std::max(0.0, cu0 + a * h / 5)), v = std::min(3.0, std::max(0.0, cv0 + b * h / 5)), x[3];
                    kerf_bspline_surface_eval(&s, u, v, x, nullptr);
                    double dd = std::hypot(std::hypot(x[0] - q[0], x[1] - q[1]), x[2] - q[2]);
                    if (dd < best) {
                        best = dd;
                        nu0 = u;
                        nv0 = v;
                    }
                }
            cu0 = nu0;
            cv0 = nv0;
            h /= 5;
        }
        return best;
    };
    for (double tol : { 1e-3, 1e-4 }) {
        kerf_surface *a = nullptr;
        kerf_report rep = KERF_REPORT_INIT;
        REQUIRE(kerf_bspline_surface_offset_approx(&s, d, tol, nullptr, nullptr, &a, &rep) == KERF_OK);
        kerf_bspline_surface v;
        REQUIRE(kerf_surface_view(a, &v, nullptr) == KERF_OK);
        CHECK(v.knots_u[0] == 0.0);
        CHECK(v.knots_u[v.count_u + 3] == 3.0); // on the surface's domain
        double worst = 0;
        for (int i = 0; i <= 16; ++i)
            for (int j = 0; j <= 16; ++j) {
                double q[3];
                REQUIRE(kerf_bspline_surface_eval(&v, 3.0 * i / 16, 3.0 * j / 16, q, nullptr) == KERF_OK);
                worst = std::max(worst, std::fabs(distance(q) - d));
            }
        INFO("tol " << tol << " reported " << rep.residual << " independent " << worst << " net " << v.count_u);
        CHECK(rep.residual <= tol);
        CHECK(worst <= 1.05 * tol);
        kerf_surface_free(a);
    }
    kerf_surface_approx_options o = KERF_SURFACE_APPROX_OPTIONS_INIT;
    o.method = KERF_SURFACE_APPROX_NET;
    kerf_surface *a = nullptr;
    CHECK(kerf_bspline_surface_offset_approx(&s, d, 1e-3, &o, nullptr, &a, nullptr) == KERF_ERR_INVALID);
    CHECK(a == nullptr);
}

TEST_CASE("surface bad input", "[surface][badinput]")
{
    Patch Q = quadric(1, 2);
    kerf_patch p = Q.view();
    kerf_surface_frame f;
    double out[18];
    kerf_report rep = KERF_REPORT_INIT;
    CHECK(kerf_patch_eval(nullptr, 0.5, 0.5, out, &rep) == KERF_ERR_NULL);
    CHECK(kerf_patch_eval(&p, 1.5, 0.5, out, &rep) == KERF_ERR_DOMAIN);
    CHECK(kerf_patch_eval(&p, 0.5, std::nan(""), out, &rep) == KERF_ERR_NONFINITE);
    CHECK(kerf_patch_frame(&p, 0.5, 0.5, nullptr, &rep) == KERF_ERR_NULL);
    kerf_patch bad = p;
    bad.degree_u = 0;
    CHECK(kerf_patch_eval(&bad, 0.5, 0.5, out, &rep) == KERF_ERR_INVALID);
    bad = p;
    bad.dim = 2;
    CHECK(kerf_patch_frame(&bad, 0.5, 0.5, &f, &rep) == KERF_ERR_INVALID);
    std::vector<double> nanpts = Q.pts;
    nanpts[7] = INFINITY;
    bad = p;
    bad.points = nanpts.data();
    CHECK(kerf_patch_eval(&bad, 0.5, 0.5, out, &rep) == KERF_ERR_NONFINITE);
    CHECK(rep.index == 2);
    std::vector<double> w(9, 1.0);
    w[4] = 0.0;
    bad = p;
    bad.weights = w.data();
    CHECK(kerf_patch_eval(&bad, 0.5, 0.5, out, &rep) == KERF_ERR_WEIGHT);
    CHECK(rep.index == 4);
    CHECK(kerf_patch_split(&p, 2, 0.5, out, nullptr, out, nullptr, &rep) == KERF_ERR_INVALID);
    CHECK(kerf_patch_elevate(&p, 40, 0, out, nullptr, &rep) == KERF_ERR_INVALID);
    CHECK(kerf_patch_offset_frame(&p, std::nan(""), 0.5, 0.5, &f, &rep) == KERF_ERR_NONFINITE);
    // a ridge point: the elliptic paraboloid's vertex at d = 1/beta
    CHECK(kerf_patch_offset_frame(&p, 0.5, 0.5, 0.5, &f, &rep) == KERF_ERR_DEGENERATE);
    // a collapsed patch has no normal
    Patch flat = quadric(0, 0);
    for (size_t i = 0; i < flat.pts.size(); i += 3) flat.pts[i + 1] = 0;
    kerf_patch fl = flat.view();
    CHECK(kerf_patch_frame(&fl, 0.5, 0.5, &f, &rep) == KERF_ERR_DEGENERATE);
    // B-spline surfaces: decreasing knots, multiplicity above the degree, too few points
    std::vector<double> U = { 0, 0, 1, 1 }, V = { 0, 0, 0.5, 0.2, 1, 1 }, pts(12 * 3, 0.0);
    kerf_bspline_surface s{ 1, 1, 2, 4, 3, pts.data(), nullptr, U.data(), V.data() };
    CHECK(kerf_bspline_surface_eval(&s, 0.5, 0.5, out, &rep) == KERF_ERR_KNOTS);
    CHECK(rep.index == 3);
    std::vector<double> V2 = { 0, 0, 0.5, 0.5, 1, 1 };
    s.knots_v = V2.data();
    CHECK(kerf_bspline_surface_eval(&s, 0.5, 0.5, out, &rep) == KERF_ERR_KNOTS);
    s.count_u = 1;
    CHECK(kerf_bspline_surface_eval(&s, 0.5, 0.5, out, &rep) == KERF_ERR_INVALID);
    size_t cu, cv;
    CHECK(kerf_bspline_surface_patch_count(nullptr, &cu, &cv, &rep) == KERF_ERR_NULL);
    {
        std::vector<double> K = { 0, 0, 0, 1, 1, 1 }, P(9 * 3, 0.0), ins(20 * 3), kn(10);
        kerf_bspline_surface q2{ 2, 2, 3, 3, 3, P.data(), nullptr, K.data(), K.data() };
        CHECK(kerf_bspline_surface_insert_knot(&q2, 0, 1.5, 1, ins.data(), nullptr, kn.data(), &rep) == KERF_ERR_DOMAIN);
        CHECK(kerf_bspline_surface_insert_knot(&q2, 0, 0.5, 3, ins.data(), nullptr, kn.data(), &rep) == KERF_ERR_KNOTS);
        CHECK(kerf_bspline_surface_insert_knot(&q2, 2, 0.5, 1, ins.data(), nullptr, kn.data(), &rep) == KERF_ERR_INVALID);
    }
}
