// kerf-plot's libgpiod backend against the libgpiod test double
// (gpiod_double.cpp, compiled against the real <gpiod.h>).
#include <catch2/catch.hpp>

#include "gpiod_double.hpp"

extern "C" {
#include "plot.h"
}

#include <csignal>
#include <cstdlib>
#include <functional>
#include <cstdio>
#include <cstring>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace {

const std::vector<std::string> kNames = {"xstep", "xdir", "ystep", "ydir", "enable",
                                         "pen", "estop", "xlimit", "ylimit", "spare"};

kp_config config()
{
    kp_config c;
    kp_error err;
    kp_config_defaults(&c);
    REQUIRE(kp_config_set(&c, "pins.estop", "estop", &err) == 0);
    REQUIRE(kp_config_set(&c, "pins.x_limit", "xlimit active_low", &err) == 0);
    REQUIRE(kp_config_set(&c, "pins.y_limit", "8", &err) == 0);
    REQUIRE(kp_config_set(&c, "pins.pen", "pen", &err) == 0);
    REQUIRE(kp_config_set(&c, "pen.type", "gpio", &err) == 0);
    REQUIRE(kp_config_set(&c, "pen.settle_ms", "5", &err) == 0);
    REQUIRE(kp_config_set(&c, "motion.draw_speed", "40", &err) == 0);
    REQUIRE(kp_config_validate(&c, &err) == 0);
    return c;
}

// a 2 mm square and a 1 mm diagonal stroke
kp_paths drawing()
{
    kp_paths p{};
    kp_error err;
    const double sq[] = {10, 10, 12, 10, 12, 12, 10, 12, 10, 10};
    const double diag[] = {20, 5, 21, 6};
    REQUIRE(kp_paths_add(&p, sq, 5, &err) == 0);
    REQUIRE(kp_paths_add(&p, diag, 2, &err) == 0);
    return p;
}

// the fake chip with the X limit's pull-up (active low: open reads physical 1)
void reset_machine()
{
    fake::reset(kNames);
    fake::S().lines[7].physical = 1;
}

std::vector<fake::call> calls(const char *op)
{
    std::vector<fake::call> out;
    for (auto &c : fake::S().log)
        if (c.op == op)
            out.push_back(c);
    return out;
}

}  // namespace

TEST_CASE("gpiod backend requests the configured lines", "[gpiod]")
{
    reset_machine();
    kp_config cfg = config();
    kp_error err;
    kp_backend *be = kp_gpiod_open(&cfg, &err);
    REQUIRE(be != nullptr);
    // step and direction of both axes: one bulk output request, low
    auto bulk = calls("request_bulk_output");
    REQUIRE(bulk.size() == 1);
    CHECK(bulk[0].offsets == std::vector<unsigned>{0, 1, 2, 3});
    CHECK(bulk[0].values == std::vector<int>{0, 0, 0, 0});
    // enable: an active-low output requested "off" (physical high)
    auto outs = calls("request_output");
    REQUIRE(outs.size() == 2);
    CHECK(outs[0].offsets[0] == 4);
    CHECK(outs[0].values[0] == 0);
    CHECK((outs[0].flags & GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW) != 0);
    CHECK(fake::physical(4) == 1);
    CHECK(outs[1].offsets[0] == 5); // the pen solenoid, up
    CHECK(fake::physical(5) == 0);
    // e-stop and both limits: edge-event inputs, by name and by offset
    auto ev = calls("request_events");
    REQUIRE(ev.size() == 3);
    CHECK(ev[0].offsets[0] == 6);
    CHECK(ev[1].offsets[0] == 7);
    CHECK((ev[1].flags & GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW) != 0);
    CHECK(ev[2].offsets[0] == 8);
    CHECK(fake::S().lines[9].requested == false);
    be->close(be);
    for (auto &l : fake::S().lines)
        CHECK_FALSE(l.requested);
    CHECK(fake::S().open_chips == 0);
    CHECK(fake::physical(4) == 1); // released with the motors off
}

TEST_CASE("gpiod backend: a plot is bulk sets, direction before step", "[gpiod]")
{
    reset_machine();
    kp_config cfg = config();
    kp_paths paths = drawing();
    kp_error err;
    kp_run_stats stats;
    kp_run_opts opts{};
    kp_backend *be = kp_gpiod_open(&cfg, &err);
    REQUIRE(be != nullptr);
    fake::S().log.clear();
    int rc = kp_run(&cfg, &paths, be, &opts, &stats, &err);
    INFO(err.msg);
    REQUIRE(rc == 0);
    be->close(be);

    int64_t rising[2] = {0, 0};
    int dir[2] = {0, 0};
    int64_t dir_t[2] = {-1, -1};
    int step[2] = {0, 0};
    int64_t min_setup = INT64_MAX;
    size_t single_motion_sets = 0, bulk = 0;
    for (auto &c : fake::S().log) {
        if (c.op == "set" && c.offsets[0] < 4)
            single_motion_sets++;
        if (c.op != "set_bulk")
            continue;
        bulk++;
        REQUIRE(c.offsets == std::vector<unsigned>{0, 1, 2, 3});
        for (int a = 0; a < 2; a++) {
            int s = c.values[2 * a], d = c.values[2 * a + 1];
            if (d != dir[a]) {
                // never in the same call as a rising step of that axis
                CHECK_FALSE((s && !step[a]));
                dir[a] = d;
                dir_t[a] = c.t_ns;
            }
            if (s && !step[a]) {
                rising[a]++;
                if (dir_t[a] >= 0)
                    min_setup = std::min(min_setup, c.t_ns - dir_t[a]);
            }
            step[a] = s;
        }
    }
    CHECK(single_motion_sets == 0);
    CHECK(bulk > 0);
    CHECK(rising[0] == stats.steps[0]);
    CHECK(rising[1] == stats.steps[1]);
    // the square is 2 mm each way at 80 steps/mm, twice, plus travel; the
    // diagonal 80 each way
    CHECK(stats.steps[0] >= 4 * 160 + 80);
    CHECK(min_setup >= static_cast<int64_t>(cfg.dir_setup_us * 1000));
    // pen: down twice, up twice (solenoid line 5); motors end off
    auto sets = calls("set");
    int pen_down = 0;
    for (auto &c : sets)
        pen_down += c.offsets[0] == 5 && c.values[0] == 1;
    CHECK(pen_down == 2);
    CHECK(fake::physical(4) == 1);
    kp_paths_free(&paths);
}

namespace {

// A plot of the drawing through the backend on the double, with `act` done
// (once) right after the n-th bulk set; the backend stays open for checks.
struct stopped_run {
    kp_config cfg = config();
    kp_paths paths = drawing();
    kp_error err{};
    kp_run_stats stats{};
    kp_run_opts opts{};
    kp_backend *be = nullptr;
    int rc = 0;
    stopped_run(size_t n, std::function<void()> act)
    {
        reset_machine();
        be = kp_gpiod_open(&cfg, &err);
        REQUIRE(be != nullptr);
        fake::S().on_set_bulk = [n, act](size_t k) {
            if (k == n)
                act();
        };
        rc = kp_run(&cfg, &paths, be, &opts, &stats, &err);
        fake::S().on_set_bulk = nullptr;
    }
    ~stopped_run()
    {
        if (be)
            be->close(be);
        kp_paths_free(&paths);
    }
    bool says(const char *what) const { return std::string(err.msg).find(what) != std::string::npos; }
};

}  // namespace

TEST_CASE("gpiod backend: e-stop mid-run stops within one step and disables", "[gpiod]")
{
    stopped_run r(300, [] { fake::drive(6, 1); }); // the e-stop closes
    CHECK(r.rc == 1);
    CHECK(r.says("e-stop"));
    // not one more edge after the press
    CHECK(fake::S().bulk_sets == 300);
    // pen lifted, then the enable line set off, and it reads off (physical high, active low)
    auto sets = calls("set");
    REQUIRE(sets.size() >= 2);
    CHECK(sets.back().offsets[0] == 4);
    CHECK(sets.back().values[0] == 0);
    CHECK(fake::physical(4) == 1);
    CHECK(fake::physical(5) == 0);
    // a new run refuses to start while the e-stop is held
    int rc = kp_run(&r.cfg, &r.paths, r.be, &r.opts, &r.stats, &r.err);
    CHECK(rc == 1); // (exit status 3, as a stop: nothing was enabled)
    CHECK(r.says("e-stop is pressed"));
    CHECK(fake::physical(4) == 1);
}

TEST_CASE("gpiod backend: SIGTERM mid-run stops at the next edge and disables", "[gpiod]")
{
    kp_install_signal_handlers();
    {
        stopped_run r(200, [] { raise(SIGTERM); });
        CHECK(r.rc == 1);
        CHECK(r.says("signal"));
        CHECK(fake::S().bulk_sets == 200);
        CHECK(fake::physical(4) == 1); // enable off
        CHECK(fake::physical(5) == 0); // pen up
    }
    kp_stop_requested = 0;
    signal(SIGTERM, SIG_DFL);
    signal(SIGINT, SIG_DFL);
    signal(SIGHUP, SIG_DFL);
}

TEST_CASE("gpiod backend: an input that stops reporting fails safe", "[gpiod]")
{
    // the e-stop's event descriptor hangs up (the chip or line went away):
    // that counts as pressed
    stopped_run r(150, [] {
        close(fake::S().lines[6].evfd[1]);
        fake::S().lines[6].evfd[1] = -1;
    });
    CHECK(r.rc == 1);
    CHECK(r.says("e-stop"));
    CHECK(fake::S().bulk_sets == 150);
    CHECK(fake::physical(4) == 1);
}

TEST_CASE("gpiod backend: a limit switch stops the run", "[gpiod]")
{
    stopped_run r(120, [] { fake::drive(7, 1); }); // X limit (active low: the line goes to 0)
    CHECK(r.rc == 1);
    CHECK(r.says("X limit"));
    CHECK(fake::S().bulk_sets == 120);
    CHECK(fake::physical(7) == 0);
    CHECK(fake::physical(4) == 1);
}

TEST_CASE("gpiod backend refuses a line already held and leaves nothing held", "[gpiod]")
{
    reset_machine();
    fake::S().lines[2].held_elsewhere = true;
    fake::S().lines[2].consumer = "other-daemon";
    kp_config cfg = config();
    kp_error err;
    kp_backend *be = kp_gpiod_open(&cfg, &err);
    CHECK(be == nullptr);
    std::string msg = err.msg;
    CHECK(msg.find("pins.y_step: line 2 is held by other-daemon") != std::string::npos);
    CHECK(msg.find("other-daemon") != std::string::npos);
    for (auto &l : fake::S().lines)
        CHECK_FALSE(l.requested);
    CHECK(fake::S().open_chips == 0);

    // the e-stop held by someone else: the motion lines taken so far are released again
    reset_machine();
    fake::S().lines[6].held_elsewhere = true;
    be = kp_gpiod_open(&cfg, &err);
    CHECK(be == nullptr);
    CHECK(std::string(err.msg).find("pins.estop") != std::string::npos);
    for (auto &l : fake::S().lines)
        CHECK_FALSE(l.requested);
    CHECK(fake::physical(4) == 1);
}

TEST_CASE("gpiod backend: missing chip and missing lines are named", "[gpiod]")
{
    reset_machine();
    kp_config cfg = config();
    kp_error err;
    REQUIRE(kp_config_set(&cfg, "pins.chip", "gpiochip7", &err) == 0);
    CHECK(kp_gpiod_open(&cfg, &err) == nullptr);
    CHECK(std::string(err.msg).find("pins.chip: cannot open GPIO chip 'gpiochip7'") != std::string::npos);
    cfg = config();
    REQUIRE(kp_config_set(&cfg, "pins.y_dir", "ydirection", &err) == 0);
    CHECK(kp_gpiod_open(&cfg, &err) == nullptr);
    CHECK(std::string(err.msg).find("pins.y_dir: no line 'ydirection'") != std::string::npos);
    cfg = config();
    REQUIRE(kp_config_set(&cfg, "pins.enable", "40", &err) == 0);
    CHECK(kp_gpiod_open(&cfg, &err) == nullptr);
    CHECK(std::string(err.msg).find("pins.enable: line 40 does not exist") != std::string::npos);
    for (auto &l : fake::S().lines)
        CHECK_FALSE(l.requested);
    CHECK(fake::S().open_chips == 0);
}

namespace {

std::string slurp(const std::string &path)
{
    FILE *f = std::fopen(path.c_str(), "r");
    if (!f)
        return "<missing>";
    char buf[64] = {0};
    size_t n = std::fread(buf, 1, sizeof buf - 1, f);
    std::fclose(f);
    return std::string(buf, n);
}

void touch(const std::string &path)
{
    FILE *f = std::fopen(path.c_str(), "w");
    REQUIRE(f != nullptr);
    std::fclose(f);
}

}  // namespace

TEST_CASE("pins lists the configured lines and reads an input", "[gpiod][pins]")
{
    reset_machine();
    fake::S().lines[3].held_elsewhere = true;
    fake::S().lines[3].consumer = "other";
    kp_config cfg = config();
    kp_error err;
    char *buf = nullptr;
    size_t len = 0;
    FILE *out = open_memstream(&buf, &len);
    REQUIRE(out != nullptr);
    fake::drive(6, 1); // the e-stop pressed
    CHECK(kp_gpiod_pins(&cfg, "estop", out, &err) == 0);
    std::fclose(out);
    std::string text(buf, len);
    std::free(buf);
    INFO(text);
    CHECK(text.find("chip gpiochip0 (fake), 10 lines, libgpiod test-double") != std::string::npos);
    CHECK(text.find("pins.x_step   line   0 xstep      input") != std::string::npos);
    CHECK(text.find("pins.y_dir    line   3 ydir       input used by other") != std::string::npos);
    CHECK(text.find("pins.enable   line   4 enable     input active-low") != std::string::npos);
    CHECK(text.find("pins.estop reads 1") != std::string::npos);
    for (auto &l : fake::S().lines)
        CHECK_FALSE(l.requested);
    CHECK(fake::S().open_chips == 0);
    // a line that is not configured, and a held one to test
    out = open_memstream(&buf, &len);
    CHECK(kp_gpiod_pins(&cfg, "laser", out, &err) == -1);
    CHECK(std::string(err.msg).find("'laser' is not a configured line") != std::string::npos);
    CHECK(kp_gpiod_pins(&cfg, "y_dir", out, &err) == -1);
    CHECK(std::string(err.msg).find("pins.y_dir: line 3 is held by other") != std::string::npos);
    std::fclose(out);
    std::free(buf);
    CHECK(fake::S().open_chips == 0);
}

TEST_CASE("servo pen through the PWM sysfs interface", "[gpiod][pen]")
{
    reset_machine();
    const char *tmp = std::getenv("TMPDIR");
    std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/kerf-pwm-XXXXXX";
    std::vector<char> rootbuf(tmpl.begin(), tmpl.end());
    rootbuf.push_back(0);
    char *root = rootbuf.data();
    REQUIRE(mkdtemp(root) != nullptr);
    std::string chip = std::string(root) + "/pwmchip1", ch = chip + "/pwm3";
    REQUIRE(mkdir(chip.c_str(), 0755) == 0);
    touch(chip + "/export");
    kp_config cfg = config();
    kp_error err;
    REQUIRE(kp_config_set(&cfg, "pen.type", "servo", &err) == 0);
    REQUIRE(kp_config_set(&cfg, "pen.pwm_sysfs", root, &err) == 0);
    REQUIRE(kp_config_set(&cfg, "pen.pwm_chip", "1", &err) == 0);
    REQUIRE(kp_config_set(&cfg, "pen.pwm_channel", "3", &err) == 0);
    REQUIRE(kp_config_set(&cfg, "pen.up_us", "1900", &err) == 0);
    REQUIRE(kp_config_set(&cfg, "pen.down_us", "1150", &err) == 0);

    SECTION("no channel appears after export: a clear error, nothing held")
    {
        CHECK(kp_gpiod_open(&cfg, &err) == nullptr);
        CHECK(std::string(err.msg).find("pwm3/period") != std::string::npos);
        CHECK(slurp(chip + "/export") == "3");
        for (auto &l : fake::S().lines)
            CHECK_FALSE(l.requested);
    }
    SECTION("an exported channel: period, pen up, enabled; down and up; off at close")
    {
        REQUIRE(mkdir(ch.c_str(), 0755) == 0);
        touch(ch + "/period");
        touch(ch + "/duty_cycle");
        touch(ch + "/enable");
        kp_backend *be = kp_gpiod_open(&cfg, &err);
        INFO(err.msg);
        REQUIRE(be != nullptr);
        CHECK(slurp(ch + "/period") == "20000000");
        CHECK(slurp(ch + "/duty_cycle") == "1900000");
        CHECK(slurp(ch + "/enable") == "1");
        REQUIRE(be->pen(be, 1, &err) == 0);
        CHECK(slurp(ch + "/duty_cycle") == "1150000");
        // the pen line (solenoid) is not requested for a servo pen
        CHECK_FALSE(fake::S().lines[5].requested);
        be->close(be);
        CHECK(slurp(ch + "/duty_cycle") == "1900000");
        CHECK(slurp(ch + "/enable") == "0");
        std::remove((ch + "/period").c_str());
        std::remove((ch + "/duty_cycle").c_str());
        std::remove((ch + "/enable").c_str());
        rmdir(ch.c_str());
    }
    std::remove((chip + "/export").c_str());
    rmdir(chip.c_str());
    rmdir(root);
}
