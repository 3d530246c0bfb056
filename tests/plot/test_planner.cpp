// kerf-plot's planner and step generator against closed forms.
#include <catch2/catch.hpp>

extern "C" {
#include "plot.h"
}

#include <cmath>
#include <vector>

static kp_config cfg_default()
{
    kp_config c;
    kp_config_defaults(&c);
    return c;
}

TEST_CASE("junction speed: grbl's formula on right angles and reversals", "[planner]")
{
    const double amax[2] = {1000, 1000};
    const double ux[2] = {1, 0}, uy[2] = {0, 1}, mx[2] = {-1, 0};
    // 90 degrees: theta = 90, sin(theta/2) = sqrt(1/2); the junction direction
    // (-1, 1)/sqrt2 has the per-axis limit 1000 / (1/sqrt2)
    double s = std::sqrt(0.5), a = std::min(1500.0, 1000.0 * std::sqrt(2.0));
    CHECK(kp_junction_speed(ux, uy, 0.02, amax, 1500) ==
          Approx(std::sqrt(a * 0.02 * s / (1 - s))).epsilon(1e-14));
    CHECK(kp_junction_speed(ux, mx, 0.02, amax, 1500) == 0.0);
    CHECK(std::isinf(kp_junction_speed(ux, ux, 0.02, amax, 1500)));
    // 60 degree turn (theta = 120): sin(60) and the limit acceleration
    const double u60[2] = {0.5, std::sqrt(3.0) / 2};
    double s120 = std::sin(M_PI / 3);
    CHECK(kp_junction_speed(ux, u60, 0.05, amax, 800) ==
          Approx(std::sqrt(800 * 0.05 * s120 / (1 - s120))).epsilon(1e-12));
}

TEST_CASE("planner: a long straight line accelerates, cruises and stops", "[planner]")
{
    kp_config c = cfg_default();
    kp_planner pl;
    kp_error err;
    REQUIRE(kp_planner_init(&pl, &c, &err) == 0);
    // ten collinear 10 mm blocks: joined at full speed, stop at the end
    for (int i = 1; i <= 10; i++) {
        double t[2] = {10.0 * i, 0};
        REQUIRE(kp_planner_push(&pl, t, 1) == 0);
    }
    kp_planner_stop(&pl);
    std::vector<kp_block> b;
    kp_block x;
    while (kp_planner_pop(&pl, &x))
        b.push_back(x);
    REQUIRE(b.size() == 10);
    CHECK(b[0].entry == 0);
    // accelerating at 1000 mm/s^2 reaches 60 mm/s within 1.8 mm: block 0 exits at nominal
    CHECK(b[0].exit == Approx(60));
    for (size_t i = 1; i + 1 < b.size(); i++)
        CHECK(b[i].entry == Approx(60));
    CHECK(b.back().exit == 0);
    kp_planner_free(&pl);
}

TEST_CASE("planner: look-ahead is safe with a short buffer", "[planner]")
{
    // many tiny collinear blocks with a 4-block buffer: each block handed out
    // can still stop within the blocks behind it
    kp_config c = cfg_default();
    c.lookahead = 4;
    kp_planner pl;
    kp_error err;
    REQUIRE(kp_planner_init(&pl, &c, &err) == 0);
    std::vector<kp_block> out;
    kp_block x;
    for (int i = 1; i <= 200; i++) {
        double t[2] = {0.1 * i, 0};
        while (kp_planner_push(&pl, t, 1) == 1) {
            REQUIRE(kp_planner_pop(&pl, &x));
            out.push_back(x);
        }
    }
    kp_planner_stop(&pl);
    while (kp_planner_pop(&pl, &x))
        out.push_back(x);
    REQUIRE(out.size() == 200);
    double vmax = 0;
    for (size_t i = 0; i < out.size(); i++) {
        if (i)
            CHECK(out[i].entry == Approx(out[i - 1].exit).margin(1e-12));
        // what the 4-block buffer allows: stopping within 4 * 0.1 mm
        CHECK(out[i].exit <= std::sqrt(2 * 1000 * 0.4) + 1e-9);
        CHECK(out[i].exit * out[i].exit <= out[i].entry * out[i].entry + 2 * 1000 * 0.1 + 1e-9);
        vmax = std::max(vmax, out[i].exit);
    }
    CHECK(vmax == Approx(std::sqrt(2 * 1000 * 0.3)).epsilon(1e-9));
    kp_planner_free(&pl);
}

TEST_CASE("stepper: trapezoid times and Bresenham positions", "[stepper]")
{
    kp_config c = cfg_default();
    kp_stepper st;
    kp_stepper_init(&st, &c);
    kp_block b{};
    b.steps[0] = 700;
    b.steps[1] = -300;
    double mmx = 700 / 80.0, mmy = 300 / 80.0;
    b.mm = std::hypot(mmx, mmy);
    b.nominal = 50;
    b.accel = 1000;
    b.entry = 10;
    b.exit = 20;
    kp_stepper_load(&st, &b);
    // distances of the three phases from the closed forms
    double sa = (50.0 * 50 - 100) / 2000, sd = (2500.0 - 400) / 2000;
    double T = (50 - 10) / 1000.0 + (b.mm - sa - sd) / 50 + (50 - 20) / 1000.0;
    CHECK(kp_profile_time(&st, b.mm) == Approx(T).epsilon(1e-12));
    CHECK(kp_profile_time(&st, sa) == Approx(0.04).epsilon(1e-12));
    kp_edge e;
    int64_t x = 0, y = 0, worst2 = 0;
    unsigned last = 0;
    int64_t last_t = -1;
    int dir_edges = 0;
    while (kp_stepper_next(&st, &e)) {
        CHECK(e.t_ns >= last_t);
        last_t = e.t_ns;
        if ((e.levels ^ last) & (KP_L_XDIR | KP_L_YDIR))
            dir_edges++;
        if ((e.levels & KP_L_XSTEP) && !(last & KP_L_XSTEP))
            x += (e.levels & KP_L_XDIR) ? 1 : -1;
        if ((e.levels & KP_L_YSTEP) && !(last & KP_L_YSTEP))
            y += (e.levels & KP_L_YDIR) ? 1 : -1;
        // distance (in steps, times 700) of the position from the line 700:-300
        int64_t cross = std::llabs(x * -300 - y * 700);
        worst2 = std::max(worst2, cross);
        last = e.levels;
    }
    CHECK(x == 700);
    CHECK(y == -300);
    CHECK(dir_edges == 1); // X positive (dir 1), Y negative (dir 0): only X's line changes
    // within half a step of the ideal line along the minor axis
    CHECK(static_cast<double>(worst2) / 700.0 <= 0.5 + 1e-12);
    CHECK(st.clock == Approx(T).epsilon(1e-9));
}
