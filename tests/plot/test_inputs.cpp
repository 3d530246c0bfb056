// kerf-plot's readers on good and broken input: every prefix of a valid
// JSON, G-code and configuration file either reads or fails with a message,
// never crashes or leaks (this runs under ASan+UBSan in CI).
#include <catch2/catch.hpp>

extern "C" {
#include "plot.h"
}

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

struct temp_file {
    std::string path;
    explicit temp_file(const char *ext)
    {
        const char *dir = std::getenv("TMPDIR");
        std::string tmpl = std::string(dir && *dir ? dir : "/tmp") + "/kerf-plot-test-XXXXXX";
        std::vector<char> buf(tmpl.begin(), tmpl.end());
        buf.push_back(0);
        int fd = mkstemp(buf.data());
        REQUIRE(fd >= 0);
        close(fd);
        std::remove(buf.data());
        path = std::string(buf.data()) + ext;
    }
    void write(const std::string &text) const
    {
        FILE *f = std::fopen(path.c_str(), "wb");
        REQUIRE(f != nullptr);
        std::fwrite(text.data(), 1, text.size(), f);
        std::fclose(f);
    }
    ~temp_file() { std::remove(path.c_str()); }
};

const char *kJson =
    "{\"loops\": [{\"segments\": [{\"degree\": 3, \"points\": [[0, 0], [1, 2], [3, -2], [4, 0]]},\n"
    "  {\"points\": [[4, 0], [5, 1], [6, 0]], \"weights\": [1, 0.7, 1]}], \"closed\": false},\n"
    " {\"bspline\": {\"degree\": 2, \"knots\": [0, 0, 0, 1, 2, 2, 2],\n"
    "  \"points\": [[0, 5], [1, 7], [2, 5], [3, 7]], \"periodic\": false}}]}\n";

const char *kGcode =
    "(kerf test)\nG21 G90 G17\nG0 X1 Y1\nM3 (pen down)\nG1 X5 Y1 F600\n"
    "G2 X9 Y1 I2 J0\nG3 X13 Y1 R2\nG1 X13 Y4\nM5\nG0 X20 Y20\nG1 Z-1\nG1 X25 Y20\nG0 Z5\nM2\n";

const char *kConfig =
    "[x]\nsteps_per_mm = 100\nmax_rate = 90\n[pins]\nx_step = 17 active_low\nestop = estop\n"
    "[pen]\ntype = servo\nup_us = 1900\n[homing]\nenabled = false\n";

}  // namespace

TEST_CASE("JSON paths: the whole document, and every prefix fails cleanly", "[inputs]")
{
    temp_file f(".json");
    f.write(kJson);
    kp_paths p{};
    kp_error err;
    REQUIRE(kp_read_file(f.path.c_str(), 1e-3, &p, &err) == 0);
    REQUIRE(p.count == 2);
    // the cubic's end and the rational's end are on the first path
    CHECK(p.items[0].xy[0] == 0.0);
    CHECK(p.items[0].xy[2 * p.items[0].count - 2] == 6.0);
    CHECK(p.items[1].xy[1] == 5.0);
    kp_paths_free(&p);
    std::string text(kJson);
    size_t last = text.find_last_of('}');
    for (size_t n = 0; n < last; n++) {
        f.write(text.substr(0, n));
        kp_paths q{};
        err.msg[0] = 0;
        int rc = kp_read_file(f.path.c_str(), 1e-3, &q, &err);
        INFO("prefix " << n);
        CHECK(rc == -1);
        CHECK(err.msg[0] != 0);
        kp_paths_free(&q);
    }
}

TEST_CASE("G-code paths: the subset kerf writes, and every prefix is safe", "[inputs]")
{
    temp_file f(".gcode");
    f.write(kGcode);
    kp_paths p{};
    kp_error err;
    REQUIRE(kp_read_file(f.path.c_str(), 1e-3, &p, &err) == 0);
    REQUIRE(p.count == 2);
    // the first stroke: (1,1) -> (5,1) -> arcs -> (13,4); the second: Z-1 pen
    CHECK(p.items[0].xy[0] == 1.0);
    CHECK(p.items[0].xy[2 * p.items[0].count - 1] == 4.0);
    // the arcs' points lie on their circles: G2 (clockwise) from (5,1) to
    // (9,1) about (7,1) over the top, G3 R2 (counter-clockwise) from (9,1) to
    // (13,1) about (11,1) underneath
    bool over = false, under = false;
    for (size_t i = 0; i < p.items[0].count; i++) {
        double x = p.items[0].xy[2 * i], y = p.items[0].xy[2 * i + 1];
        if (x > 5 && x < 9) {
            CHECK(std::hypot(x - 7, y - 1) == Approx(2).margin(1e-12));
            CHECK(y >= 1.0);
            over = over || y > 2.9;
        } else if (x > 9 && x < 13) {
            CHECK(std::hypot(x - 11, y - 1) == Approx(2).margin(1e-12));
            CHECK(y <= 1.0);
            under = under || y < -0.9;
        }
    }
    CHECK(over);
    CHECK(under);
    // chords within the tolerance, and no more of them than it needs: the
    // half-circle of radius 2 at 1e-3 takes n = ceil(pi / (2 acos(1 - 1e-3/2)))
    {
        const double r = 2, tol = 1e-3;
        long n = static_cast<long>(std::ceil(M_PI / (2 * std::acos(1 - tol / r))));
        std::vector<double> sag;
        for (size_t i = 0; i + 1 < p.items[0].count; i++) {
            const double *a = p.items[0].xy + 2 * i, *b = a + 2;
            if (a[0] >= 5 && b[0] <= 9) {
                double mx = 0.5 * (a[0] + b[0]) - 7, my = 0.5 * (a[1] + b[1]) - 1;
                sag.push_back(r - std::hypot(mx, my));
            }
        }
        CHECK(static_cast<long>(sag.size()) == n);
        for (double v : sag)
            CHECK(v <= tol * (1 + 1e-9));
        CHECK(r * (1 - std::cos(M_PI / (2.0 * (n - 1)))) > tol);
    }
    CHECK(p.items[1].count == 2);
    kp_paths_free(&p);
    std::string text(kGcode);
    for (size_t n = 0; n < text.size(); n++) {
        f.write(text.substr(0, n));
        kp_paths q{};
        int rc = kp_read_file(f.path.c_str(), 1e-3, &q, &err);
        CHECK((rc == 0 || rc == -1));
        if (rc == 0)
            CHECK(q.count >= 1);
        kp_paths_free(&q);
    }
}

TEST_CASE("configuration: every prefix loads or names the problem", "[inputs]")
{
    temp_file f(".cfg");
    std::string text(kConfig);
    kp_config c;
    kp_error err;
    f.write(text);
    kp_config_defaults(&c);
    REQUIRE(kp_config_load(&c, f.path.c_str(), &err) == 0);
    CHECK(c.steps_per_mm[0] == 100);
    CHECK(c.step[0].offset == 17);
    CHECK(c.step[0].active_low == 1);
    CHECK(c.pen_type == KP_PEN_SERVO);
    for (size_t n = 0; n < text.size(); n++) {
        f.write(text.substr(0, n));
        kp_config d;
        kp_config_defaults(&d);
        kp_config before = d;
        int rc = kp_config_load(&d, f.path.c_str(), &err);
        CHECK((rc == 0 || rc == -1));
        if (rc == -1) {
            CHECK(std::string(err.msg).find(f.path) == 0);
            // nothing half applied
            CHECK(std::memcmp(&d, &before, sizeof d) == 0);
        }
    }
}
