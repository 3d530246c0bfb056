// Thread stress: the kernel's main entry points called from 8 threads at
// once on shared inputs (the const curves, splines and region are read by
// every thread), each result compared bit for bit with the serial one.
// The kernel keeps no global state (docs/threading.md): a difference, a
// crash or a sanitizer report here is a data race.
#include <catch2/catch.hpp>

#include "support.hpp"

#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

namespace {

typedef std::vector<double> Bits;

void put_curve(const kerf_curve *c, Bits &out)
{
    size_t n = kerf_curve_segment_count(c);
    out.push_back((double)n);
    for (size_t i = 0; i < n; ++i) {
        kerf_bezier s;
        double lo, hi;
        kerf_curve_segment(c, i, &s, &lo, &hi, nullptr);
        out.push_back(lo);
        out.push_back(hi);
        out.insert(out.end(), s.points, s.points + (s.degree + 1) * s.dim);
        if (s.weights) out.insert(out.end(), s.weights, s.weights + s.degree + 1);
    }
}

struct Shared {
    std::vector<double> cubic = { 0, 0, 1, 2, 3, -2, 4, 0 }, other = { 0, -1, 1, 3, 3, 1, 4, -1 };
    kerf_curve *chain = nullptr;
    kerf_region *region = nullptr;
    Shared()
    {
        // a closed cubic chain (a lobed loop) and a region of 24 of them
        std::vector<kerf_curve *> loops;
        for (int k = 0; k < 24; ++k) {
            std::vector<double> pts;
            int n = 12;
            for (int i = 0; i < n; ++i) {
                double a = 2 * M_PI * (i + 0.5) / n, r = (i % 2 ? 0.6 : 1.0) * (1.0 + 0.01 * k);
                pts.push_back(3.0 * (k % 6) + r * std::cos(a));
                pts.push_back(3.0 * (k / 6) + r * std::sin(a));
            }
            std::vector<double> knots;
            for (int i = 0; i <= n; ++i) knots.push_back(i);
            kerf_bspline s{ 3, 2, (size_t)n, pts.data(), nullptr, knots.size(), knots.data(), 1 };
            kerf_curve *c = nullptr;
            REQUIRE(kerf_curve_from_bspline(&s, nullptr, &c, nullptr) == KERF_OK);
            loops.push_back(c);
        }
        chain = loops[0];
        std::vector<const kerf_curve *> cs(loops.begin(), loops.end());
        REQUIRE(kerf_region_from_curves(cs.size(), cs.data(), 1e-9, nullptr, &region, nullptr) == KERF_OK);
        for (size_t k = 1; k < loops.size(); ++k) kerf_curve_free(loops[k]);
    }
    ~Shared()
    {
        kerf_curve_free(chain);
        kerf_region_free(region);
    }
};

// One round of every entry point family, its results appended to out.
void work(const Shared &s, Bits &out)
{
    kerf_bezier a{ 3, 2, s.cubic.data(), nullptr }, b{ 3, 2, s.other.data(), nullptr };
    std::vector<double> t(257), p(2 * 257);
    for (size_t i = 0; i < t.size(); ++i) t[i] = i / 256.0;
    double len = 0.0;
    out.push_back(kerf_bezier_eval_many(&a, t.size(), t.data(), p.data(), nullptr));
    out.insert(out.end(), p.begin(), p.end());
    out.push_back(kerf_bezier_length(&a, 0, 1, 1e-12, &len, nullptr));
    out.push_back(len);
    kerf_intersection hits[16];
    size_t nh = 0;
    out.push_back(kerf_bezier_intersect(&a, &b, 1e-10, nullptr, hits, 16, &nh, nullptr));
    for (size_t i = 0; i < nh; ++i) {
        out.push_back(hits[i].s);
        out.push_back(hits[i].t);
    }
    kerf_curve *off = nullptr;
    out.push_back(kerf_curve_offset(s.chain, -0.3, 1e-6, nullptr, nullptr, &off, nullptr));
    if (off) {
        put_curve(off, out);
        kerf_intersection self[64];
        size_t ns = 0;
        out.push_back(kerf_curve_self_intersect(off, 1e-9, nullptr, self, 64, &ns, nullptr));
        for (size_t i = 0; i < ns; ++i) out.push_back(self[i].s);
        kerf_curve_free(off);
    }
    for (double d : { 0.25, -0.2 }) {
        kerf_region *r = nullptr;
        out.push_back(kerf_region_offset(s.region, d, 1e-4, nullptr, nullptr, &r, nullptr));
        if (!r) continue;
        out.push_back((double)kerf_region_loop_count(r));
        for (size_t i = 0; i < kerf_region_loop_count(r); ++i) put_curve(kerf_region_loop(r, i), out);
        kerf_region_free(r);
    }
}

} // namespace

TEST_CASE("8 threads on shared inputs give the serial results bit for bit", "[threads]")
{
    const Shared s;
    Bits serial;
    work(s, serial);
    REQUIRE(serial.size() > 1000);
    const int nthreads = 8, rounds = 3;
    std::vector<Bits> got(nthreads * rounds);
    std::vector<std::thread> pool;
    for (int k = 0; k < nthreads; ++k)
        pool.emplace_back([&, k] {
            for (int r = 0; r < rounds; ++r) work(s, got[k * rounds + r]);
        });
    for (std::thread &th : pool) th.join();
    for (size_t k = 0; k < got.size(); ++k) {
        INFO("thread " << k / rounds << ", round " << k % rounds);
        REQUIRE(got[k].size() == serial.size());
        CHECK(std::memcmp(got[k].data(), serial.data(), serial.size() * sizeof(double)) == 0);
    }
}
