// Solvers: least squares (with and without constraints, well- and
// ill-conditioned), Newton (1-D bracketed and damped, n-D), Bernstein roots.
#include <catch2/catch.hpp>

#include "support.hpp"

#include <algorithm>

using kt::Rng;

static double max_err(const std::vector<double> &a, const std::vector<double> &b)
{
    double e = 0.0;
    for (size_t i = 0; i < a.size(); ++i) e = std::max(e, std::fabs(a[i] - b[i]));
    return e;
}

TEST_CASE("least squares: consistent random systems recover the solution", "[lsq][property]")
{
    Rng r(31);
    for (int trial = 0; trial < 100; ++trial) {
        size_t n = 1 + r.below(8), m = n + r.below(10), rhs = 1 + r.below(3);
        std::vector<double> A(m * n), X(n * rhs), B(m * rhs, 0.0), got(n * rhs);
        for (double &a : A) a = r.uniform(-1, 1);
        for (double &x : X) x = r.uniform(-5, 5);
        for (size_t i = 0; i < m; ++i)
            for (size_t k = 0; k < rhs; ++k)
                for (size_t j = 0; j < n; ++j) B[i * rhs + k] += A[i * n + j] * X[j * rhs + k];
        kerf_status st = kerf_lsq_solve(m, n, A.data(), rhs, B.data(), 0, nullptr, nullptr, nullptr,
                                        got.data(), nullptr);
        REQUIRE(st >= 0);
        CHECK(max_err(got, X) < 1e-9);
    }
}

TEST_CASE("least squares: residual orthogonal to the range gives the known solution", "[lsq][property]")
{
    // b = A x + r with A^T r = 0: the minimiser is exactly x, the residual |r|.
    Rng r(32);
    for (int trial = 0; trial < 100; ++trial) {
        size_t n = 1 + r.below(5), m = n + 1 + r.below(6);
        std::vector<double> A(m * n), x(n), b(m), got(n), res(m);
        for (double &a : A) a = r.uniform(-1, 1);
        for (double &v : x) v = r.uniform(-2, 2);
        for (double &v : res) v = r.uniform(-1, 1);
        // project res onto the orthogonal complement of range(A) by Gram-Schmidt twice
        for (int pass = 0; pass < 2; ++pass) {
            std::vector<std::vector<double>> Q;
            for (size_t j = 0; j < n; ++j) {
                std::vector<double> q(m);
                for (size_t i = 0; i < m; ++i) q[i] = A[i * n + j];
                for (auto &p : Q) {
                    double d = 0;
                    for (size_t i = 0; i < m; ++i) d += p[i] * q[i];
                    for (size_t i = 0; i < m; ++i) q[i] -= d * p[i];
                }
                double nn = 0;
                for (double v : q) nn += v * v;
                for (double &v : q) v /= std::sqrt(nn);
                Q.push_back(q);
            }
            for (auto &p : Q) {
                double d = 0;
                for (size_t i = 0; i < m; ++i) d += p[i] * res[i];
                for (size_t i = 0; i < m; ++i) res[i] -= d * p[i];
            }
        }
        double rn = 0;
        for (size_t i = 0; i < m; ++i) {
            b[i] = res[i];
            for (size_t j = 0; j < n; ++j) b[i] += A[i * n + j] * x[j];
            rn += res[i] * res[i];
        }
        kerf_report rep = KERF_REPORT_INIT;
        REQUIRE(kerf_lsq_solve(m, n, A.data(), 1, b.data(), 0, nullptr, nullptr, nullptr, got.data(),
                               &rep) >= 0);
        CHECK(max_err(got, x) < 1e-10);
        CHECK(rep.residual == Approx(std::sqrt(rn)).margin(1e-12));
    }
}

TEST_CASE("least squares: ill-conditioned Hilbert systems", "[lsq][oracle]")
{
    // H x = H 1 for Hilbert matrices: error grows like cond(H) eps, and
    // QR keeps it near that bound (normal equations would square it).
    struct Case {
        size_t n;
        double cond; // approximate 2-norm condition numbers of H_n
    } cases[] = { { 4, 1.55e4 }, { 6, 1.5e7 }, { 8, 1.5e10 }, { 10, 1.6e13 }, { 11, 5.2e14 } };
    for (const Case &c : cases) {
        size_t n = c.n;
        std::vector<double> H(n * n), b(n, 0.0), x(n), one(n, 1.0);
        for (size_t i = 0; i < n; ++i)
            for (size_t j = 0; j < n; ++j) {
                H[i * n + j] = 1.0 / (double)(i + j + 1);
                b[i] += H[i * n + j];
            }
        kerf_report rep = KERF_REPORT_INIT;
        kerf_status st = kerf_lsq_solve(n, n, H.data(), 1, b.data(), 0, nullptr, nullptr, nullptr,
                                        x.data(), &rep);
        REQUIRE(st >= 0);
        INFO("n = " << n << " error " << max_err(x, one));
        CHECK(max_err(x, one) < 50 * c.cond * 2.2e-16);
        CHECK(rep.residual < 1e-13);
        if (n == 11) CHECK(st == KERF_WARN_ILL_CONDITIONED);
        if (n <= 10) CHECK(st == KERF_OK);
    }
    // H_12 (cond 1.7e16) is numerically singular: a status, not a wrong answer
    size_t n = 12;
    std::vector<double> H(n * n), b(n, 1.0), x(n, 42.0);
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < n; ++j) H[i * n + j] = 1.0 / (double)(i + j + 1);
    CHECK(kerf_lsq_solve(n, n, H.data(), 1, b.data(), 0, nullptr, nullptr, nullptr, x.data(), nullptr) ==
          KERF_ERR_DEGENERATE);
    CHECK(x[0] == 42.0);
}

TEST_CASE("least squares with equality constraints", "[lsq][oracle]")
{
    // fit a line y = a + b x to points, constrained through (0, 1):
    // closed form b = sum x (y - 1) / sum x^2
    const double xs[] = { -1, 0.5, 1, 2, 3 }, ys[] = { 0.2, 1.4, 2.1, 2.8, 4.5 };
    std::vector<double> A, B;
    for (int i = 0; i < 5; ++i) {
        A.push_back(1);
        A.push_back(xs[i]);
        B.push_back(ys[i]);
    }
    const double C[] = { 1, 0 }, D[] = { 1 };
    double x[2];
    REQUIRE(kerf_lsq_solve(5, 2, A.data(), 1, B.data(), 1, C, D, nullptr, x, nullptr) == KERF_OK);
    double num = 0, den = 0;
    for (int i = 0; i < 5; ++i) {
        num += xs[i] * (ys[i] - 1);
        den += xs[i] * xs[i];
    }
    CHECK(x[0] == Approx(1.0).margin(1e-15));
    CHECK(x[1] == Approx(num / den).epsilon(1e-14));
    // a fully constrained problem is the constraint solution
    const double C2[] = { 1, 1, 1, -1 }, D2[] = { 3, 1 };
    REQUIRE(kerf_lsq_solve(5, 2, A.data(), 1, B.data(), 2, C2, D2, nullptr, x, nullptr) == KERF_OK);
    CHECK(x[0] == Approx(2.0).margin(1e-14));
    CHECK(x[1] == Approx(1.0).margin(1e-14));
}

TEST_CASE("least squares reports rank deficiency and leaves x untouched", "[lsq][badinput]")
{
    const double A[] = { 1, 2, 2, 4, 3, 6 }, B[] = { 1, 2, 3 };
    double x[2] = { 42, 42 };
    kerf_report rep = KERF_REPORT_INIT;
    CHECK(kerf_lsq_solve(3, 2, A, 1, B, 0, nullptr, nullptr, nullptr, x, &rep) == KERF_ERR_DEGENERATE);
    CHECK(rep.index == 1);
    CHECK(x[0] == 42);
    CHECK(x[1] == 42);
}

static int cubic_fn(void *ctx, double x, double *f, double *df)
{
    (void)ctx;
    *f = x * x * x - 2 * x - 5; // Wallis: root 2.0945514815423265
    *df = 3 * x * x - 2;
    return 0;
}

static int atan_fn(void *ctx, double x, double *f, double *df)
{
    (void)ctx;
    *f = std::atan(x);
    *df = 1 / (1 + x * x);
    return 0;
}

static int square_fn(void *ctx, double x, double *f, double *df)
{
    (void)ctx;
    *f = (x - 1) * (x - 1);
    *df = 2 * (x - 1);
    return 0;
}

static int abort_fn(void *ctx, double x, double *f, double *df)
{
    (void)ctx;
    (void)x;
    *f = *df = 0;
    return 7;
}

TEST_CASE("1-D Newton: bracketed and damped", "[newton][oracle]")
{
    double x;
    kerf_report rep = KERF_REPORT_INIT;
    REQUIRE(kerf_newton_solve1(cubic_fn, nullptr, 0, 4, 0.1, nullptr, &x, &rep) == KERF_OK);
    CHECK(x == Approx(2.0945514815423265).margin(1e-14));
    CHECK(rep.iterations < 40);
    // atan from x0 = 3: plain Newton diverges; the bracket saves it
    REQUIRE(kerf_newton_solve1(atan_fn, nullptr, -10, 10, 3.0, nullptr, &x, nullptr) == KERF_OK);
    CHECK(x == Approx(0.0).margin(1e-13));
    // no bracket: damped Newton from x0 = 3 within [0.5, 10]... has no root: no convergence
    CHECK(kerf_newton_solve1(atan_fn, nullptr, 0.5, 10, 3.0, nullptr, &x, nullptr) ==
          KERF_ERR_NO_CONVERGENCE);
    // no sign change but a (double) root inside: damped Newton converges linearly
    REQUIRE(kerf_newton_solve1(square_fn, nullptr, 0, 3, 2.5, nullptr, &x, &rep) == KERF_OK);
    CHECK(x == Approx(1.0).margin(1e-10));
    CHECK(rep.iterations > 20); // linear, not quadratic, at a double root
    rep = KERF_REPORT_INIT;
    CHECK(kerf_newton_solve1(abort_fn, nullptr, 0, 1, 0.5, nullptr, &x, &rep) == KERF_ERR_INVALID);
    CHECK(rep.index == 7);
}

static int circle_line(void *ctx, const double *x, double *f, double *jac)
{
    (void)ctx;
    // x^2 + y^2 = 4, x - y = 1
    f[0] = x[0] * x[0] + x[1] * x[1] - 4;
    f[1] = x[0] - x[1] - 1;
    if (jac) {
        jac[0] = 2 * x[0];
        jac[1] = 2 * x[1];
        jac[2] = 1;
        jac[3] = -1;
    }
    return 0;
}

static int powell_badly_scaled(void *ctx, const double *x, double *f, double *jac)
{
    (void)ctx;
    // More, Garbow, Hillstrom problem 3: root (1.098159e-5, 9.106146)
    f[0] = 1e4 * x[0] * x[1] - 1;
    f[1] = std::exp(-x[0]) + std::exp(-x[1]) - 1.0001;
    if (jac) {
        jac[0] = 1e4 * x[1];
        jac[1] = 1e4 * x[0];
        jac[2] = -std::exp(-x[0]);
        jac[3] = -std::exp(-x[1]);
    }
    return 0;
}

static int broyden_tridiagonal(void *ctx, const double *x, double *f, double *jac)
{
    // MGH problem 30, n = 10: f_i = (3 - 2 x_i) x_i - x_{i-1} - 2 x_{i+1} + 1
    size_t n = *static_cast<size_t *>(ctx);
    for (size_t i = 0; i < n; ++i) {
        double xm = i > 0 ? x[i - 1] : 0, xp = i + 1 < n ? x[i + 1] : 0;
        f[i] = (3 - 2 * x[i]) * x[i] - xm - 2 * xp + 1;
        if (jac) {
            for (size_t j = 0; j < n; ++j) jac[i * n + j] = 0;
            jac[i * n + i] = 3 - 4 * x[i];
            if (i > 0) jac[i * n + i - 1] = -1;
            if (i + 1 < n) jac[i * n + i + 1] = -2;
        }
    }
    return 0;
}

TEST_CASE("n-D Newton", "[newton][oracle]")
{
    double x0[2] = { 3, 0 }, x[2];
    kerf_report rep = KERF_REPORT_INIT;
    REQUIRE(kerf_newton_solve(2, circle_line, nullptr, nullptr, nullptr, x0, nullptr, x, &rep) == KERF_OK);
    double ex = (1 + std::sqrt(7.0)) / 2;
    CHECK(x[0] == Approx(ex).margin(1e-13));
    CHECK(x[1] == Approx(ex - 1).margin(1e-13));
    // the box selects the other intersection
    double lo[2] = { -3, -3 }, hi[2] = { 0, 0 }, y0[2] = { -0.5, -0.5 };
    REQUIRE(kerf_newton_solve(2, circle_line, nullptr, lo, hi, y0, nullptr, x, nullptr) == KERF_OK);
    CHECK(x[0] == Approx((1 - std::sqrt(7.0)) / 2).margin(1e-13));
    double p0[2] = { 0, 1 };
    REQUIRE(kerf_newton_solve(2, powell_badly_scaled, nullptr, nullptr, nullptr, p0, nullptr, x, &rep) ==
            KERF_OK);
    CHECK(x[0] == Approx(1.098159329699759e-05).epsilon(1e-9));
    CHECK(x[1] == Approx(9.106146739866838).epsilon(1e-9));
    size_t n = 10;
    std::vector<double> b0(n, -1.0), bx(n), f(n);
    REQUIRE(kerf_newton_solve(n, broyden_tridiagonal, &n, nullptr, nullptr, b0.data(), nullptr, bx.data(),
                              &rep) == KERF_OK);
    broyden_tridiagonal(&n, bx.data(), f.data(), nullptr);
    for (double v : f) CHECK(std::fabs(v) < 1e-13);
    CHECK(rep.residual < 1e-13);
}

static std::vector<double> bernstein_from_roots(const std::vector<double> &roots)
{
    // product of (t - r_i) in Bernstein form: multiply by (t - r) = -r B0^1 + (1 - r) B1^1
    std::vector<double> c = { 1.0 };
    for (double r : roots) {
        size_t n = c.size() - 1;
        std::vector<double> out(n + 2, 0.0);
        for (size_t i = 0; i <= n + 1; ++i) {
            // (t - r) * sum c_i B_i^n = sum over degree n+1 with the product rule
            double a = i <= n ? c[i] * (double)(n + 1 - i) / (double)(n + 1) * (-r) : 0.0;
            double b = i >= 1 ? c[i - 1] * (double)i / (double)(n + 1) * (1 - r) : 0.0;
            out[i] = a + b;
        }
        c = out;
    }
    return c;
}

TEST_CASE("Bernstein roots: simple, double, clustered, endpoint", "[roots][oracle]")
{
    struct Case {
        std::vector<double> roots;   // factors (t - r)
        std::vector<double> expect;  // distinct roots in [0, 1]
        double tol;
    } cases[] = {
        { { 0.25, 0.5, 0.75 }, { 0.25, 0.5, 0.75 }, 1e-13 },
        { { 0.3, 0.3, 0.8 }, { 0.3, 0.8 }, 1e-7 },               // a double root
        { { 0.6, 0.6, 0.6 }, { 0.6 }, 1e-5 },                     // a triple root
        { { 0.5, 0.5 + 1e-6, 0.1 }, { 0.1, 0.5, 0.5 + 1e-6 }, 1e-9 }, // a clustered pair
        { { 0.0, 1.0, 0.4 }, { 0.0, 0.4, 1.0 }, 1e-14 },          // end points
        { { -0.5, 1.5, 0.7 }, { 0.7 }, 1e-13 },                  // roots outside [0, 1]
    };
    for (const Case &c : cases) {
        std::vector<double> co = bernstein_from_roots(c.roots), got(co.size());
        size_t count = 0;
        REQUIRE(kerf_bernstein_roots(co.size() - 1, co.data(), 1e-15, got.data(), got.size(), &count,
                                     nullptr) == KERF_OK);
        REQUIRE(count == c.expect.size());
        for (size_t i = 0; i < count; ++i) CHECK(got[i] == Approx(c.expect[i]).margin(c.tol));
    }
}

TEST_CASE("Bernstein roots of random polynomials with known roots", "[roots][property]")
{
    Rng r(33);
    for (int trial = 0; trial < 300; ++trial) {
        size_t k = 1 + r.below(10);
        std::vector<double> roots;
        for (size_t i = 0; i < k; ++i) roots.push_back(r.uniform(-0.2, 1.2));
        std::vector<double> co = bernstein_from_roots(roots), got(co.size());
        std::vector<double> inside;
        for (double x : roots)
            if (x >= 0 && x <= 1) inside.push_back(x);
        std::sort(inside.begin(), inside.end());
        // skip draws with roots closer than the conditioning allows to separate
        bool close = false;
        for (size_t i = 1; i < inside.size(); ++i) close |= inside[i] - inside[i - 1] < 1e-3;
        if (close) continue;
        size_t count = 0;
        REQUIRE(kerf_bernstein_roots(co.size() - 1, co.data(), 1e-15, got.data(), got.size(), &count,
                                     nullptr) == KERF_OK);
        REQUIRE(count == inside.size());
        for (size_t i = 0; i < count; ++i) CHECK(got[i] == Approx(inside[i]).margin(1e-9));
    }
}

TEST_CASE("Bernstein roots: degenerate and overflow cases", "[roots][badinput]")
{
    const double zero[] = { 0, 0, 0 };
    double out[4];
    size_t count = 99;
    kerf_report rep = KERF_REPORT_INIT;
    CHECK(kerf_bernstein_roots(2, zero, 1e-12, out, 4, &count, &rep) == KERF_ERR_DEGENERATE);
    CHECK(count == 99);
    std::vector<double> co = bernstein_from_roots({ 0.2, 0.5, 0.9 });
    CHECK(kerf_bernstein_roots(3, co.data(), 1e-12, out, 2, &count, &rep) == KERF_ERR_BUFFER);
    CHECK(rep.index == 3);
    const double cst[] = { 2, 2 };
    REQUIRE(kerf_bernstein_roots(1, cst, 1e-12, out, 4, &count, nullptr) == KERF_OK);
    CHECK(count == 0);
    CHECK(kerf_bernstein_roots(1, cst, 0.0, out, 4, &count, nullptr) == KERF_ERR_INVALID);
}
