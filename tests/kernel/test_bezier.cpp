// Bézier segments: basis, evaluation, derivatives, subdivision, elevation,
// reduction, bounding boxes.  Property tests are seeded (see support.hpp).
#include <catch2/catch.hpp>

#include "support.hpp"

#include <algorithm>

using kt::Rng;
using kt::Seg;

TEST_CASE("Bernstein basis sums to one and matches the closed form", "[bezier][property]")
{
    Rng r(1);
    for (int trial = 0; trial < 200; ++trial) {
        size_t n = r.below(KERF_MAX_DEGREE + 1);
        double t = r.uniform();
        std::vector<double> b(n + 1);
        REQUIRE(kerf_bernstein_basis(n, t, b.data(), nullptr) == KERF_OK);
        double sum = 0.0;
        for (size_t i = 0; i <= n; ++i) {
            sum += b[i];
            // closed form C(n,i) t^i (1-t)^(n-i), computed in long double
            long double c = 1.0L;
            for (size_t j = 1; j <= i; ++j) c = c * (long double)(n - i + j) / (long double)j;
            long double ref = c * std::pow((long double)t, (long double)i) *
                              std::pow(1.0L - (long double)t, (long double)(n - i));
            CHECK(std::fabs((long double)b[i] - ref) <= 1e-14L);
        }
        CHECK(std::fabs(sum - 1.0) <= 1e-14);
    }
}

TEST_CASE("de Casteljau and batch evaluation agree with the Bernstein sum", "[bezier][property]")
{
    Rng r(2);
    for (int trial = 0; trial < 300; ++trial) {
        size_t n = r.below(12);
        size_t dim = 1 + r.below(KERF_MAX_DIM);
        bool rational = r.uniform() < 0.4;
        Seg s = kt::random_seg(r, n, dim, rational);
        kerf_bezier b = s.view();
        std::vector<double> ts(33), many(33 * dim), basis(n + 1);
        for (size_t j = 0; j < ts.size(); ++j) ts[j] = j == 0 ? 0.0 : (j == 32 ? 1.0 : r.uniform());
        REQUIRE(kerf_bezier_eval_many(&b, ts.size(), ts.data(), many.data(), nullptr) == KERF_OK);
        for (size_t j = 0; j < ts.size(); ++j) {
            std::vector<double> p = kt::eval(b, ts[j]);
            REQUIRE(kerf_bernstein_basis(n, ts[j], basis.data(), nullptr) == KERF_OK);
            for (size_t k = 0; k < dim; ++k) {
                double num = 0.0, den = 0.0;
                for (size_t i = 0; i <= n; ++i) {
                    double w = rational ? s.w[i] : 1.0;
                    num += basis[i] * w * s.pts[i * dim + k];
                    den += basis[i] * w;
                }
                CHECK(p[k] == Approx(num / den).margin(1e-13));
                CHECK(many[j * dim + k] == Approx(p[k]).margin(1e-13));
            }
        }
    }
}

TEST_CASE("split halves reproduce the curve", "[bezier][property]")
{
    Rng r(3);
    for (int trial = 0; trial < 300; ++trial) {
        size_t n = 1 + r.below(10), dim = 2 + r.below(2);
        bool rational = r.uniform() < 0.5;
        Seg s = kt::random_seg(r, n, dim, rational);
        kerf_bezier b = s.view();
        double t = r.uniform(0.05, 0.95);
        std::vector<double> lp((n + 1) * dim), rp((n + 1) * dim), lw(n + 1), rw(n + 1);
        REQUIRE(kerf_bezier_split(&b, t, lp.data(), lw.data(), rp.data(), rw.data(), nullptr) ==
                KERF_OK);
        kerf_bezier L{ n, dim, lp.data(), rational ? lw.data() : nullptr };
        kerf_bezier R{ n, dim, rp.data(), rational ? rw.data() : nullptr };
        for (int j = 0; j <= 20; ++j) {
            double u = j / 20.0;
            CHECK(kt::dist(kt::eval(L, u).data(), kt::eval(b, u * t).data(), dim) < 1e-13);
            CHECK(kt::dist(kt::eval(R, u).data(), kt::eval(b, t + u * (1 - t)).data(), dim) < 1e-13);
        }
        // sub-segment [a, c]
        double a = r.uniform(0.0, 0.5), c = r.uniform(0.5, 1.0);
        std::vector<double> sp((n + 1) * dim), sw(n + 1);
        REQUIRE(kerf_bezier_subsegment(&b, a, c, sp.data(), sw.data(), nullptr) == KERF_OK);
        kerf_bezier S{ n, dim, sp.data(), rational ? sw.data() : nullptr };
        for (int j = 0; j <= 20; ++j) {
            double u = j / 20.0;
            CHECK(kt::dist(kt::eval(S, u).data(), kt::eval(b, a + u * (c - a)).data(), dim) < 1e-12);
        }
    }
}

TEST_CASE("degree elevation leaves the curve unchanged", "[bezier][property]")
{
    Rng r(4);
    for (int trial = 0; trial < 200; ++trial) {
        size_t n = r.below(10), dim = 1 + r.below(3), e = 1 + r.below(5);
        bool rational = r.uniform() < 0.5;
        Seg s = kt::random_seg(r, n, dim, rational);
        kerf_bezier b = s.view();
        std::vector<double> ep((n + e + 1) * dim), ew(n + e + 1);
        REQUIRE(kerf_bezier_elevate(&b, e, ep.data(), ew.data(), nullptr) == KERF_OK);
        kerf_bezier E{ n + e, dim, ep.data(), rational ? ew.data() : nullptr };
        for (int j = 0; j <= 25; ++j) {
            double u = r.uniform();
            CHECK(kt::dist(kt::eval(E, u).data(), kt::eval(b, u).data(), dim) < 1e-13);
        }
    }
}

TEST_CASE("derivatives agree with finite differences", "[bezier][property]")
{
    Rng r(5);
    for (int trial = 0; trial < 200; ++trial) {
        size_t n = 1 + r.below(8), dim = 2;
        bool rational = r.uniform() < 0.5;
        Seg s = kt::random_seg(r, n, dim, rational);
        kerf_bezier b = s.view();
        double t = r.uniform(0.1, 0.9), h = 1e-4;
        std::vector<double> d(4 * dim), dp(4 * dim), dm(4 * dim);
        REQUIRE(kerf_bezier_deriv(&b, 3, t, d.data(), nullptr) == KERF_OK);
        REQUIRE(kerf_bezier_deriv(&b, 3, t + h, dp.data(), nullptr) == KERF_OK);
        REQUIRE(kerf_bezier_deriv(&b, 3, t - h, dm.data(), nullptr) == KERF_OK);
        for (size_t k = 1; k <= 3; ++k)
            for (size_t q = 0; q < dim; ++q) {
                // central difference of the (k-1)-th derivative, error O(h^2 f^(k+2))
                double fd = (dp[(k - 1) * dim + q] - dm[(k - 1) * dim + q]) / (2 * h);
                double scale = 1.0 + std::fabs(d[k * dim + q]) + std::fabs(d[(k - 1) * dim + q]);
                CHECK(std::fabs(fd - d[k * dim + q]) <= 1e-4 * scale * (rational ? 100 : 1));
            }
        if (!rational) {
            // hodograph control points evaluate to the first derivative
            std::vector<double> hp(n * dim), p(dim);
            REQUIRE(kerf_bezier_hodograph(&b, hp.data(), nullptr) == KERF_OK);
            kerf_bezier H{ n - 1, dim, hp.data(), nullptr };
            REQUIRE(kerf_bezier_eval(&H, t, p.data(), nullptr) == KERF_OK);
            CHECK(kt::dist(p.data(), d.data() + dim, dim) < 1e-12);
        }
    }
}

TEST_CASE("derivatives of a rational quarter circle", "[bezier][oracle]")
{
    // x = (1-t^2)/(1+t^2), y = 2t/(1+t^2): unit circle, speed 2/(1+t^2)
    const double pts[] = { 1, 0, 1, 1, 0, 1 };
    const double w[] = { 1, 1, 2 };
    kerf_bezier b{ 2, 2, pts, w };
    for (double t : { 0.0, 0.25, 0.5, 0.75, 1.0 }) {
        double d[6];
        REQUIRE(kerf_bezier_deriv(&b, 2, t, d, nullptr) == KERF_OK);
        CHECK(d[0] == Approx((1 - t * t) / (1 + t * t)).margin(1e-15));
        CHECK(std::hypot(d[2], d[3]) == Approx(2 / (1 + t * t)).margin(1e-14));
        CHECK(std::hypot(d[0], d[1]) == Approx(1.0).margin(1e-15));
        // velocity is tangent: p . p' = 0
        CHECK(d[0] * d[2] + d[1] * d[3] == Approx(0.0).margin(1e-14));
        // |p'|^2 = -p . p'' on a unit circle (p.p = 1 twice differentiated)
        CHECK(d[2] * d[2] + d[3] * d[3] == Approx(-(d[0] * d[4] + d[1] * d[5])).epsilon(1e-12));
    }
}

TEST_CASE("degree reduction is exact on elevated curves and bounded otherwise", "[bezier][property]")
{
    Rng r(6);
    for (int trial = 0; trial < 100; ++trial) {
        size_t m = 1 + r.below(6), e = 1 + r.below(4), dim = 2;
        Seg s = kt::random_seg(r, m, dim, false);
        kerf_bezier b = s.view();
        std::vector<double> ep((m + e + 1) * dim), q((m + 1) * dim);
        REQUIRE(kerf_bezier_elevate(&b, e, ep.data(), nullptr, nullptr) == KERF_OK);
        kerf_bezier E{ m + e, dim, ep.data(), nullptr };
        kerf_report rep = KERF_REPORT_INIT;
        REQUIRE(kerf_bezier_reduce(&E, m, q.data(), nullptr, &rep) == KERF_OK);
        CHECK(rep.residual < 1e-12);
        for (size_t i = 0; i < q.size(); ++i) CHECK(q[i] == Approx(s.pts[i]).margin(1e-12));
    }
    // A genuine reduction: the residual bounds the distance between the curves.
    for (int trial = 0; trial < 100; ++trial) {
        size_t n = 3 + r.below(6), m = 1 + r.below(n - 1), dim = 2;
        Seg s = kt::random_seg(r, n, dim, false);
        kerf_bezier b = s.view();
        std::vector<double> q((m + 1) * dim);
        kerf_report rep = KERF_REPORT_INIT;
        REQUIRE(kerf_bezier_reduce(&b, m, q.data(), nullptr, &rep) == KERF_OK);
        kerf_bezier Q{ m, dim, q.data(), nullptr };
        CHECK(kt::dist(kt::eval(Q, 0).data(), kt::eval(b, 0).data(), dim) < 1e-13);
        CHECK(kt::dist(kt::eval(Q, 1).data(), kt::eval(b, 1).data(), dim) < 1e-13);
        for (int j = 0; j <= 50; ++j) {
            double u = j / 50.0;
            CHECK(kt::dist(kt::eval(Q, u).data(), kt::eval(b, u).data(), dim) <= rep.residual + 1e-12);
        }
    }
}

TEST_CASE("tight bounding box contains dense samples and touches them", "[bezier][property]")
{
    Rng r(7);
    for (int trial = 0; trial < 200; ++trial) {
        size_t n = 1 + r.below(8), dim = 2 + r.below(2);
        bool rational = r.uniform() < 0.5;
        Seg s = kt::random_seg(r, n, dim, rational);
        kerf_bezier b = s.view();
        std::vector<double> lo(dim), hi(dim), hlo(dim), hhi(dim);
        REQUIRE(kerf_bezier_bbox(&b, lo.data(), hi.data(), nullptr) == KERF_OK);
        REQUIRE(kerf_bezier_bbox_hull(&b, hlo.data(), hhi.data(), nullptr) == KERF_OK);
        std::vector<double> slo(dim, 1e300), shi(dim, -1e300);
        const int N = 4000;
        for (int j = 0; j <= N; ++j) {
            std::vector<double> p = kt::eval(b, (double)j / N);
            for (size_t k = 0; k < dim; ++k) {
                slo[k] = std::min(slo[k], p[k]);
                shi[k] = std::max(shi[k], p[k]);
            }
        }
        for (size_t k = 0; k < dim; ++k) {
            CHECK(lo[k] <= slo[k] + 1e-12);
            CHECK(hi[k] >= shi[k] - 1e-12);
            // tight: dense sampling with step 1/4000 gets within O(h^2) of an extremum
            CHECK(slo[k] - lo[k] < 1e-5);
            CHECK(hi[k] - shi[k] < 1e-5);
            CHECK(hlo[k] <= lo[k] + 1e-15);
            CHECK(hhi[k] >= hi[k] - 1e-15);
        }
    }
}
