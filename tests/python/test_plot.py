"""kerf-plot measured from its simulation trace (docs/plotter.md).

The drawing is the gallery plate offset by kerf; kerf-plot plans and steps it
with the simulation backend, which records every edge with its time.  The
tests read the trace alone as a logic analyser would and check it against
the geometry and the planner's published rules (plot_trace.py): the path
within one step of the plan, no axis above its rate or acceleration, corner
speeds by the junction-deviation formula, pen-down strokes on the offset,
pulse widths and direction set-up, the e-stop, limits and the work area."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import numpy as np
import pytest

import kerf
from kerf import io as kio
from kerf.cli import _kerf_plot_binary
from kerf.regions import offset_region

sys.path.insert(0, os.path.dirname(__file__))
from plot_trace import junction_speed, model_plan, read_plan, read_trace, step_events  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PLATE = os.path.join(ROOT, "docs", "gallery", "input", "plate.svg")
# the fixture's drawing: the plate and a star, written as SVG for `kerf plot`

CFG = {
    "steps_per_mm": (80.0, 100.0), "max_rate": (120.0, 90.0), "max_accel": (1500.0, 1100.0),
    "draw_speed": 60.0, "draw_accel": 1000.0, "travel_speed": 150.0, "travel_accel": 1800.0,
    "junction_deviation": 0.02, "pulse_us": 2.0, "dir_setup_us": 1.0,
}
CHORD = 0.01
ENABLE_LEAD_NS = 1_000_000  # the motors are on this long before the first edge (plot.h)


def _sets(cfg, extra=()):
    out = []
    for a, ax in enumerate("xy"):
        out += [f"{ax}.steps_per_mm={cfg['steps_per_mm'][a]}", f"{ax}.max_rate={cfg['max_rate'][a]}",
                f"{ax}.max_accel={cfg['max_accel'][a]}"]
    out += [f"motion.{k}={cfg[k]}" for k in ("draw_speed", "draw_accel", "travel_speed", "travel_accel",
                                             "junction_deviation")]
    out += [f"timing.pulse_us={cfg['pulse_us']}", f"timing.dir_setup_us={cfg['dir_setup_us']}",
            f"motion.arc_tolerance={CHORD}"]
    out += list(extra)
    args = []
    for s in out:
        args += ["--set", s]
    return args


def _near(points, polylines):
    """Distance from each point to the nearest of the polylines' segments."""
    import shapely
    from shapely.geometry import LineString

    segs = [LineString(p[i:i + 2]) for p in polylines for i in range(len(p) - 1)]
    tree = shapely.STRtree(segs)
    _, dist = tree.query_nearest(shapely.points(points), return_distance=True, all_matches=False)
    return dist


def run_plot(*args, check=True):
    p = subprocess.run([_kerf_plot_binary(), *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"kerf-plot {' '.join(args)} -> {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p


@pytest.fixture(scope="module")
def plate(tmp_path_factory):
    """The plate offset outward by 1.5 mm and a five-pointed star beside it
    offset with mitred corners (sharp corners for the junction limits),
    plotted in simulation."""
    d = tmp_path_factory.mktemp("plot")
    curves = [c.to_curve() if isinstance(c, kerf.BSpline) else c for c in kio.load_any(PLATE)]
    loops = offset_region(curves, 1.5, tol=1e-4)
    plate_loops = len(loops)
    ang = np.pi / 2 + np.arange(10) * np.pi / 5
    rad = np.where(np.arange(10) % 2 == 0, 20.0, 8.0)
    star = np.c_[110 + rad * np.cos(ang), -30 + rad * np.sin(ang)]
    edges = [kerf.Bezier([star[i], star[(i + 1) % 10]]) for i in range(10)]
    loops += offset_region([kerf.Curve(edges, closed=True)], 1.5, tol=1e-4, join="miter")
    src = str(d / "plate.json")
    kio.save_any(src, loops)
    lo = np.min([np.min(c.eval(np.linspace(*c.domain, 400)), axis=0) for c in loops], axis=0)
    origin = lo - 5.0
    extra = [f"machine.origin_x={origin[0]}", f"machine.origin_y={origin[1]}", "machine.width=150",
             "machine.height=70", "motion.lookahead=4096"]
    trace, plan = str(d / "plate.trace"), str(d / "plate.plan")
    out = run_plot("--backend", "sim", "--trace", trace, "--plan", plan, "--preview", str(d / "p.svg"),
                   *_sets(CFG, extra), "plot", src).stdout
    return {"loops": loops, "plate_loops": plate_loops, "origin": origin, "trace": read_trace(trace), "plan": read_plan(plan),
            "stdout": out, "dir": d, "src": src, "extra": extra}


def _major_counts(plan):
    return np.array([max(abs(b.steps[0]), abs(b.steps[1])) for b in plan])


def test_trace_events_match_the_plan_block_by_block(plate):
    ev = step_events(plate["trace"])
    plan = plate["plan"]
    n = _major_counts(plan)
    assert len(ev.t) == int(n.sum())
    # every step event lies within one step of its block's straight segment
    # (Bresenham keeps the minor axis within half a step), and each block
    # ends exactly on its target
    worst = 0.0
    k = 0
    for b, nb in zip(plan, n):
        p = ev.pos[k:k + nb].astype(float)
        a = np.array(b.start, float)
        d = np.array(b.steps, float)
        s = np.clip((p - a) @ d / (d @ d), 0.0, 1.0)
        dist = np.linalg.norm(p - (a + s[:, None] * d), axis=1)
        worst = max(worst, float(dist.max()))
        assert tuple(ev.pos[k + nb - 1]) == (b.start[0] + b.steps[0], b.start[1] + b.steps[1])
        k += nb
    assert worst <= 1.0, worst
    print(f"max distance of a step from its planned segment: {worst:.3f} steps")


def test_pulse_width_and_direction_setup(plate):
    tr = plate["trace"]
    pw, setup = tr.pulse_us * 1e3, tr.dir_setup_us * 1e3
    for ax in "xy":
        st = tr.line == f"{ax}step"
        t, lv = tr.t[st], tr.level[st]
        assert np.all(lv[0::2] == 1) and np.all(lv[1::2] == 0)
        high = t[1::2] - t[0::2]
        assert high.min() >= pw - 1, high.min()
        low = t[2::2] - t[1:-1:2]
        assert low.min() >= pw - 1
        # every rising edge comes at least the set-up time after the last change of its dir line
        dt = tr.t[tr.line == f"{ax}dir"]
        rise = t[0::2]
        idx = np.searchsorted(dt, rise, side="right") - 1
        has = idx >= 0
        gap = rise[has] - dt[idx[has]]
        assert gap.min() >= setup - 1, gap.min()
        # and no dir change while the step line is high
        inside = np.searchsorted(t, dt, side="right")
        assert np.all(inside % 2 == 0)


def test_no_axis_exceeds_its_rate(plate):
    ev = step_events(plate["trace"])
    m = 10
    for a in range(2):
        t = ev.axis_t[a] * 1e-9
        dirs = ev.axis_dir[a]
        # windows of m steps in one direction: minor-axis steps come up to one
        # major step late (Bresenham), so the measured rate may exceed the true
        # one by at most m / (m - 1)
        same = np.array([np.all(dirs[i:i + m + 1] == dirs[i]) for i in range(len(t) - m)])
        span = (t[m:] - t[:-m])[same]
        v = m / (CFG["steps_per_mm"][a] * span)
        assert v.max() <= CFG["max_rate"][a] * m / (m - 1), (a, v.max())
        print(f"axis {'xy'[a]}: max measured rate {v.max():.2f} mm/s (limit {CFG['max_rate'][a]})")


def test_no_axis_exceeds_its_acceleration_within_blocks(plate):
    """Acceleration from the edge times: speeds over windows of m steps of one
    axis inside one block, differenced.  The block's major axis steps at the
    exact times of the trapezoid; a minor axis may come up to one major step
    late, which bounds the measurement error used as the allowance."""
    ev = step_events(plate["trace"])
    plan = plate["plan"]
    n = _major_counts(plan)
    ends = np.cumsum(n)
    starts = ends - n
    m = 8
    peak_ratio = 0.0
    for b, s0, s1 in zip(plan, starts, ends):
        t_ev = ev.t[s0:s1] * 1e-9
        p_ev = ev.pos[s0:s1]
        prev = np.array(b.start)
        moved = np.vstack([p_ev[:1] - prev, np.diff(p_ev, axis=0)])
        major = 0 if abs(b.steps[0]) >= abs(b.steps[1]) else 1
        dmaj = np.diff(t_ev).max() if len(t_ev) > 1 else 0.0
        for a in range(2):
            ta = t_ev[moved[:, a] != 0]
            if len(ta) < 2 * m + 2:
                continue
            jitter = 2e-9 if a == major else dmaj + 2e-9
            spm = CFG["steps_per_mm"][a]
            span = ta[m:] - ta[:-m]
            v = m / (spm * span)
            mid = 0.5 * (ta[m:] + ta[:-m])
            dv = v[m:] - v[:-m]
            dtm = mid[m:] - mid[:-m]
            acc = np.abs(dv) / dtm
            # error of each speed: v * 2 jitter / (span - 2 jitter); of the
            # midpoints: jitter each
            ev1 = v[:-m] * 2 * jitter / np.maximum(span[:-m] - 2 * jitter, 1e-12)
            ev2 = v[m:] * 2 * jitter / np.maximum(span[m:] - 2 * jitter, 1e-12)
            allow = (ev1 + ev2) / np.maximum(dtm - 2 * jitter, 1e-12)
            amax_axis = CFG["max_accel"][a]
            planned = b.accel * abs(b.steps[a] / spm) / b.mm
            assert planned <= amax_axis * (1 + 1e-9)
            bad = acc > amax_axis * (1 + 1e-6) + allow
            assert not bad.any(), (b.index, a, acc[bad][:3], allow[bad][:3])
            if a == major:
                tight = acc - allow
                assert np.all(tight <= planned * (1 + 1e-4) + 1e-6), (b.index, tight.max(), planned)
                peak_ratio = max(peak_ratio, float(tight.max() / planned))
    # the planner does accelerate at its limit somewhere (the test measures something)
    assert peak_ratio > 0.95, peak_ratio
    print(f"peak measured/planned major-axis acceleration: {peak_ratio:.4f}")


def test_planned_speeds_equal_an_independent_model(plate):
    """Entry and exit speeds of every block from the blocks' geometry alone
    (junction deviation, per-axis limits, backward and forward passes with
    unlimited look-ahead): the planner, given a buffer longer than any path,
    must reproduce them."""
    plan = plate["plan"]
    for i in range(1, len(plan)):
        if plan[i].pen != plan[i - 1].pen:
            assert not plan[i].joined
    entry, exits, nominal, accel, units = model_plan(plan, CFG)
    e = np.array([b.entry for b in plan])
    x = np.array([b.exit for b in plan])
    assert np.allclose(e, entry, rtol=1e-7, atol=1e-7)
    assert np.allclose(x, exits, rtol=1e-7, atol=1e-7)
    assert np.allclose([b.nominal for b in plan], nominal, rtol=1e-9)
    assert np.allclose([b.accel for b in plan], accel, rtol=1e-9)
    # and the star's corners (ten, less the one where the loop starts and
    # ends) are limited by the formula itself
    limited = sum(1 for i in range(1, len(plan)) if plan[i].joined and
                  math.isfinite(plan[i].junction) and
                  abs(plan[i].entry - plan[i].junction) < 1e-6 * max(1.0, plan[i].junction))
    assert limited >= 9, limited


def test_corner_speeds_measured_from_the_trace_obey_the_formula(plate):
    """At every junction the speed measured over the step before and the step
    after it stays below the junction-deviation limit computed here, with the
    allowance of what the acceleration can change over one step."""
    ev = step_events(plate["trace"])
    plan = plate["plan"]
    n = _major_counts(plan)
    ends = np.cumsum(n)
    spm = np.array(CFG["steps_per_mm"])
    checked = 0
    near = 0
    for i in range(1, len(plan)):
        b0, b1 = plan[i - 1], plan[i]
        if not b1.joined or n[i - 1] < 2 or n[i] < 2:
            continue
        u0 = np.array(b0.steps) / spm
        u0 /= np.linalg.norm(u0)
        u1 = np.array(b1.steps) / spm
        u1 /= np.linalg.norm(u1)
        lim = min(junction_speed(u0, u1, CFG["junction_deviation"], CFG["max_accel"],
                                 CFG["draw_accel"] if b1.pen else CFG["travel_accel"]), b0.nominal, b1.nominal)
        k = ends[i - 1] - 1  # last event of block i-1
        s_before = b0.mm / n[i - 1]
        s_after = b1.mm / n[i]
        v_before = s_before / ((ev.t[k] - ev.t[k - 1]) * 1e-9)
        v_after = s_after / ((ev.t[k + 1] - ev.t[k]) * 1e-9)
        slack_b = math.sqrt(lim ** 2 + 2 * b0.accel * s_before) - lim
        slack_a = math.sqrt(lim ** 2 + 2 * b1.accel * s_after) - lim
        assert v_before <= lim + slack_b + 1e-6, (i, v_before, lim)
        assert v_after <= lim + slack_a + 1e-6, (i, v_after, lim)
        checked += 1
        near += v_before >= 0.9 * lim and v_after >= 0.9 * lim
    assert checked > 100
    assert near > 0.1 * checked
    print(f"{checked} corners measured, {near} taken at >= 90 % of their limit")


def test_pen_down_strokes_lie_on_the_offset(plate):
    """Positions with the pen down, in drawing millimetres, lie within the
    chord tolerance plus one step of the offset curves, and every point of
    the offset has a pen-down position that close."""
    pytest.importorskip("shapely")
    ev = step_events(plate["trace"])
    spm = np.array(CFG["steps_per_mm"])
    pts = ev.pos / spm + plate["origin"]
    down = ev.pen == 1
    bound = CHORD + float(np.linalg.norm(1.0 / spm)) + 1e-9
    dense = []
    for c in plate["loops"]:
        dense.append(c.eval(np.linspace(*c.domain, 20000)))
    dist = _near(pts[down], dense)
    assert dist.max() <= bound, dist.max()
    # strokes: consecutive pen-down events
    starts = np.flatnonzero(np.diff(np.r_[0, down.astype(int)]) == 1)
    stops_ = np.flatnonzero(np.diff(np.r_[down.astype(int), 0]) == -1)
    strokes = [pts[a:b + 1] for a, b in zip(starts, stops_)]
    assert len(strokes) == len(plate["loops"])
    cover = _near(np.vstack(dense), strokes)
    assert cover.max() <= bound, cover.max()
    print(f"{len(strokes)} strokes; max distance to the offset {dist.max():.4f} mm, "
          f"coverage {cover.max():.4f} mm (bound {bound:.4f})")


def test_dry_run_reports_and_agrees_with_the_simulation(plate):
    dry = run_plot("--dry-run", *_sets(CFG, plate["extra"]), "plot", plate["src"]).stdout
    real = plate["stdout"]

    def field(text, name):
        for line in text.splitlines():
            if line.startswith(name):
                return float(line.split()[len(name.split())])
        raise AssertionError(f"{name} missing in\n{text}")

    for name in ("time estimate", "pen lifts", "pen-down distance", "pen-up distance"):
        assert field(dry, name) == pytest.approx(field(real, name), rel=1e-9)
    assert field(dry, "pen lifts") == len(plate["loops"])
    # pen-down distance is the length of the flattened offset: within the chord error
    length = sum(c.length() for c in plate["loops"])
    assert field(dry, "pen-down distance") == pytest.approx(length, rel=2e-3)
    # the duration in the trace equals the estimate
    tr = plate["trace"]
    en = tr.t[tr.line == "enable"]
    assert (en[-1] - en[0] - ENABLE_LEAD_NS) * 1e-9 == pytest.approx(field(dry, "time estimate"), abs=6e-4)  # (printed to 1 ms)
    assert "saved" in dry


def test_ordering_saves_travel(tmp_path):
    """Nearest-neighbour ordering with reversal, and joining of touching paths."""
    segs = []
    rng = np.random.default_rng(4)
    for i in range(30):
        a = rng.uniform(0, 100, 2)
        b = a + rng.uniform(-10, 10, 2)
        segs.append({"segments": [{"degree": 1, "points": [a.tolist(), b.tolist()]}]})
    # two halves of one stroke drawn as separate paths, meeting at (50, 50)
    segs.append({"segments": [{"degree": 1, "points": [[40, 50], [50, 50]]}]})
    segs.append({"segments": [{"degree": 1, "points": [[60, 50], [50, 50]]}]})
    import json

    src = tmp_path / "s.json"
    src.write_text(json.dumps({"loops": segs}))
    out = run_plot("--backend", "sim", "--dry-run", "--set", "machine.width=120", "--set",
                   "machine.height=120", "--set", "machine.origin_x=-10", "--set", "machine.origin_y=-10",
                   "plot", str(src)).stdout
    unordered = run_plot("--backend", "sim", "--dry-run", "--no-order", "--set", "machine.width=120", "--set",
                         "machine.height=120", "--set", "machine.origin_x=-10", "--set",
                         "machine.origin_y=-10", "plot", str(src)).stdout
    line = [x for x in out.splitlines() if x.startswith("ordering")][0]
    w = line.replace(",", "").split()
    joined, before, after = int(w[1]), float(w[9]), float(w[11])
    assert joined == 1
    assert after < 0.5 * before
    up = [float(x.split()[2]) for x in out.splitlines() if x.startswith("pen-up distance")][0]
    up0 = [float(x.split()[2]) for x in unordered.splitlines() if x.startswith("pen-up distance")][0]
    assert up == pytest.approx(after, rel=1e-3)
    assert up < 0.5 * up0
    lifts = [int(x.split()[2]) for x in out.splitlines() if x.startswith("pen lifts")][0]
    assert lifts == 31


def test_estop_in_simulation_stops_lifts_and_disables(plate, tmp_path):
    trace = str(tmp_path / "e.trace")
    p = run_plot("--backend", "sim", "--trace", trace, *_sets(CFG, plate["extra"] + ["sim.estop_at=3.0"]),
                 "plot", plate["src"], check=False)
    assert p.returncode == 3, p.stderr
    assert "e-stop" in p.stderr and "motors disabled" in p.stderr
    tr = read_trace(trace)
    steps = tr.t[np.isin(tr.line, ["xstep", "ystep"]) & (tr.level == 1)]
    en = tr.t[tr.line == "enable"]
    lv = tr.level[tr.line == "enable"]
    assert lv[-1] == 0
    # the e-stop closed at 3.0 s of run time; stepping stopped at the next edge
    t0 = en[0] + ENABLE_LEAD_NS
    assert (steps[-1] - t0) * 1e-9 <= 3.0
    assert steps[-1] < en[-1]
    pen = tr.level[tr.line == "pen"]
    assert pen[-1] == 0


def test_the_trace_has_the_enable_lead_before_the_first_edge(plate):
    # the GPIO backend enables the motors, then sends the first edge 1 ms
    # later; the trace records the same (it had enable at the first edge's
    # instant)
    tr = plate["trace"]
    first_edge = tr.t[np.isin(tr.line, ["xstep", "ystep", "xdir", "ydir"])].min()
    en = tr.t[(tr.line == "enable") & (tr.level == 1)]
    assert len(en) == 1
    assert first_edge - en[0] >= ENABLE_LEAD_NS
    assert tr.t[0] == en[0] or tr.line[0] == "pen"


@pytest.mark.parametrize("at", [1.234, 3.0, 4.567])
def test_the_stop_message_gives_the_time_of_the_stop(plate, tmp_path, at):
    # the time in the message is when stepping stopped (the last step sent),
    # not the start of the block it stopped in
    import re

    trace = str(tmp_path / "e.trace")
    p = run_plot("--backend", "sim", "--trace", trace, *_sets(CFG, plate["extra"] + [f"sim.estop_at={at}"]),
                 "plot", plate["src"], check=False)
    assert p.returncode == 3, p.stderr
    said = float(re.search(r"after ([0-9.]+) s of", p.stderr)[1])
    tr = read_trace(trace)
    run0 = tr.t[tr.line == "enable"][0] + ENABLE_LEAD_NS
    last = tr.t[np.isin(tr.line, ["xstep", "ystep", "xdir", "ydir"])].max()
    assert said == pytest.approx((last - run0) * 1e-9, abs=0.006)
    assert at - 0.01 <= said <= at + 0.005  # (printed to 10 ms)


def test_a_pressed_estop_refuses_to_enable_the_motors(plate, tmp_path):
    trace = str(tmp_path / "e.trace")
    for extra in ([], ["homing.enabled=true", "pins.x_limit=xlimit", "pins.y_limit=ylimit"]):
        p = run_plot("--backend", "sim", "--trace", trace, *_sets(CFG, plate["extra"] + ["sim.estop_at=0"] + extra),
                     "plot", plate["src"], check=False)
        assert p.returncode == 3, p.stderr
        assert "the e-stop is pressed: the motors were not enabled and nothing moved" in p.stderr
        tr = read_trace(trace)
        assert not np.any((tr.line == "enable") & (tr.level == 1))
        assert not np.any(np.isin(tr.line, ["xstep", "ystep"]))
    p = run_plot("--backend", "sim", *_sets(CFG, ["sim.estop_at=0"]), "jog", "1", "1", check=False)
    assert p.returncode == 3 and "the e-stop is pressed" in p.stderr


def test_work_area_is_checked_before_anything_moves(plate, tmp_path):
    trace = str(tmp_path / "l.trace")
    extra = [e for e in plate["extra"] if not e.startswith("machine.origin_x")]
    extra += [f"machine.origin_x={plate['origin'][0] + 20}"]
    p = run_plot("--backend", "sim", "--trace", trace, *_sets(CFG, extra), "plot", plate["src"], check=False)
    assert p.returncode == 2 and "outside the work area" in p.stderr
    assert "(machine.width/height, machine.origin_x/y)" in p.stderr
    assert not os.path.exists(trace)


def test_stop_reports_where_and_resumes(plate, tmp_path):
    """After an e-stop the message gives the position of the last step sent
    and how to go on; --from-path then draws the rest."""
    import re

    trace = str(tmp_path / "s.trace")
    p = run_plot("--backend", "sim", "--trace", trace, *_sets(CFG, plate["extra"] + ["sim.estop_at=5.0"]),
                 "plot", plate["src"], check=False)
    assert p.returncode == 3, p.stderr
    m = re.search(r"stopped at \((-?[0-9.]+), (-?[0-9.]+)\) mm from the origin with (\d+) paths done; "
                  r"`jog (-?[0-9.]+) (-?[0-9.]+)` returns to the origin, then `--from-path (\d+)`", p.stderr)
    assert m, p.stderr
    x, y, done, jx, jy, nxt = float(m[1]), float(m[2]), int(m[3]), float(m[4]), float(m[5]), int(m[6])
    ev = step_events(read_trace(trace))
    last = ev.pos[-1] / np.array(CFG["steps_per_mm"])
    assert (x, y) == pytest.approx(tuple(last), abs=1e-4)
    assert (jx, jy) == (-x, -y) and nxt == done + 1
    assert 1 <= done < len(plate["loops"])
    trace2 = str(tmp_path / "r.trace")
    run_plot("--backend", "sim", "--trace", trace2, *_sets(CFG, plate["extra"]), "--from-path", str(nxt),
             "plot", plate["src"])
    ev2 = step_events(read_trace(trace2))
    strokes = np.count_nonzero(np.diff(np.r_[0, ev2.pen]) == 1)
    assert strokes == len(plate["loops"]) - done
    p = run_plot("--backend", "sim", "--from-path", "99", "plot", plate["src"], check=False)
    assert p.returncode == 2 and "the drawing has" in p.stderr


def test_limit_switch_stops_a_move(tmp_path):
    """The simulated X switch sits 1 mm behind the start: a jog of -5 mm
    runs into it, stops at the step that closes it, and disables."""
    trace = str(tmp_path / "lim.trace")
    p = run_plot("--backend", "sim", "--trace", trace, "--set", "sim.start_x=1", "--set", "x.steps_per_mm=80",
                 "jog", "-5", "0", check=False)
    assert p.returncode == 3, p.stderr
    assert "X limit switch" in p.stderr and "motors disabled" in p.stderr
    tr = read_trace(trace)
    ev = step_events(tr)
    # 80 steps reach the switch's edge; the 81st closes it; no step after that
    assert ev.pos[-1][0] == -81
    assert tr.line[-1] == "enable" and tr.level[-1] == 0


def test_realtime_flag(tmp_path):
    """--realtime: as root SCHED_FIFO and mlockall succeed; as an unprivileged
    user it is refused with a message that says what to do."""
    good = tmp_path / "ok.json"
    good.write_text('{"segments": [{"points": [[1, 1], [5, 5]]}]}')
    binary = _kerf_plot_binary()
    if os.geteuid() == 0:
        p = run_plot("--realtime", "--backend", "sim", "plot", str(good))
        assert "plotted 1 paths" in p.stdout
        import shutil

        if shutil.which("setpriv"):
            q = subprocess.run(["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", binary,
                                "--realtime", "--backend", "sim", "pen", "up"],
                               capture_output=True, text=True)
            if "failed to execute" in q.stderr:
                pytest.skip("the unprivileged user cannot reach kerf-plot here")
            assert q.returncode == 1, q.stderr
            assert "--realtime: SCHED_FIFO refused" in q.stderr and "CAP_SYS_NICE" in q.stderr
    else:
        q = run_plot("--realtime", "--backend", "sim", "plot", str(good), check=False)
        assert q.returncode in (0, 1)
        if q.returncode == 1:
            assert "CAP_SYS_NICE" in q.stderr


def test_homing_in_simulation(tmp_path, plate):
    trace = str(tmp_path / "h.trace")
    extra = plate["extra"] + ["homing.enabled=true", "pins.x_limit=xlimit", "pins.y_limit=ylimit",
                              "sim.start_x=37.5", "sim.start_y=12.25", "homing.pulloff=2"]
    p = run_plot("--backend", "sim", "--trace", trace, *_sets(CFG, extra), "plot", plate["src"])
    tr = read_trace(trace)
    ev = step_events(tr)
    spm = np.array(CFG["steps_per_mm"])
    # homing ran first: the carriage went from its start to the switch (one
    # step past 0) and back by the pull-off, then plotted from there
    start = np.round(np.array([37.5, 12.25]) * spm)
    lowest = ev.pos.min(axis=0) + start
    assert tuple(lowest) == (-1, -1)
    assert p.returncode == 0
    # the motors stay on from homing through the plot (a disabled stepper may
    # lose the homed position), and are off at the end
    assert list(tr.level[tr.line == "enable"]) == [1, 0]
    # the time estimate includes homing: from the simulated start to one step
    # past the switch and back by the pull-off, at homing.speed (10 mm/s)
    home = sum((x + 1 / spm[a] + 2) / 10 + 2e-6 for a, x in enumerate((37.5, 12.25)))
    dry = run_plot("--backend", "sim", "--dry-run", *_sets(CFG, extra), "plot", plate["src"]).stdout
    plain = run_plot("--backend", "sim", "--dry-run", *_sets(CFG, plate["extra"]), "plot", plate["src"]).stdout

    def estimate(text):
        return float(text.split("time estimate ")[1].split()[0])

    assert estimate(dry) - estimate(plain) == pytest.approx(home, abs=1e-3)
    assert estimate(p.stdout) == pytest.approx(estimate(dry), abs=1e-9)
    assert f"homing {home:.3f} s of the time, from sim.start_x/y" in dry
    # and the trace's duration agrees with the estimate
    en = tr.t[tr.line == "enable"]
    assert (en[-1] - en[0]) * 1e-9 == pytest.approx(estimate(dry), abs=2e-3)


def test_bad_config_names_the_key(tmp_path):
    cases = {
        "[x]\nsteps_per_mm = -3\n": "x.steps_per_mm: must be > 0",
        "[x]\nsteps_per_mm = abc\n": "x.steps_per_mm: 'abc' is not a number",
        "[x]\nspeed = 3\n": "x.speed: unknown key",
        "steps = 3\n": "before any [section]",
        "[pins]\nx_step = 3\ny_step = 3\n": "pins.y_step: same line as pins.x_step",
        "[pen]\ntype = laser\n": "pen.type: 'laser' is not none, servo or gpio",
        "[pen]\ntype = gpio\n": "pen.type: gpio needs pins.pen",
        "[homing]\nenabled = yes\n": "homing.enabled: homing needs pins.x_limit",
        "[x]\nmax_rate = 5000\n": "x.max_rate: 5000 mm/s at 80 steps/mm",
        "[pins]\nenable = 4 sideways\n": "pins.enable: unknown line flag 'sideways'",
        "[motion\n": "bad section header",
        "[motion]\nlookahead = 1\n": "motion.lookahead: must be at least 2",
        "[motion]\narc_tolerance = 1e-9\n": "motion.arc_tolerance: 1e-09 mm is below 1e-06 mm",
        # bounded so that no step count or time overflows or runs forever
        # (1e300 steps/mm negated INT64_MIN in stepper.c; 1e12 with a rate of
        # 1e-9 mm/s ran --dry-run forever)
        "[x]\nsteps_per_mm = 1e300\n": "x.steps_per_mm: 1e300 is outside 1..10000",
        "[x]\nsteps_per_mm = 1e12\nmax_rate = 1e-9\n": "x.steps_per_mm: 1e12 is outside 1..10000",
        "[y]\nmax_rate = 1e-9\n": "y.max_rate: 1e-9 is outside 0.01..1e+06",
        "[machine]\nwidth = 1e300\n": "machine.width: 1e300 is outside 0..1e+06",
    }
    for text, msg in cases.items():
        cfg = tmp_path / "bad.cfg"
        cfg.write_text(text)
        p = run_plot("-c", str(cfg), "--backend", "sim", "--dry-run", "plot", "x.json", check=False)
        assert p.returncode == 2, (text, p.stderr)
        assert msg in p.stderr, (text, p.stderr)
        assert str(cfg) in p.stderr


def test_bad_inputs(tmp_path):
    good = tmp_path / "ok.json"
    good.write_text('{"segments": [{"points": [[1, 1], [5, 5]]}]}')
    cases = {
        "a.json": ('{"segments": [{"points": [[0, 0], [1, 1]]}', "not valid JSON"),
        "b.json": ('{"segments": [{"points": [[0, 0]]}]}', "points: expected an array of at least 2"),
        "c.json": ('{"segments": [{"points": [[0, 0], [1, "x"]]}]}', "points[1]"),
        "d.json": ('{"segments": [{"points": [[0, 0], [1, 1], [2, 0]], "weights": [1, -1, 1]}]}',
                   "weights[1]: must be a positive number"),
        "e.json": ('[1, 2]', "expected an object"),
        "f.gcode": ("G1 X1 Y1\n", "no pen-down moves"),
        "g.gcode": ("M3\nG1 X1 Y\n", "word Y without a number"),
        "h.gcode": ("M3\nG5 X1\n", "G5 is not in the subset"),
        "i.gcode": ("M3\nG2 X10 Y0 I1 J0\n", "arc end"),
        # (a radius whose chord step rounds to 0: the count was inf, its
        # conversion to long UB -- a fuzzer finding)
        "k.gcode": ("M3\nG1 X0 Y0\nG2 X2e300 Y0 I1e300 J0\n", "more than 10^6 chords"),
        "j.svg": ("<svg/>", "unknown file type"),
    }
    for name, (text, msg) in cases.items():
        f = tmp_path / name
        f.write_text(text)
        p = run_plot("--backend", "sim", "--dry-run", "plot", str(f), check=False)
        assert p.returncode == 2, (name, p.stderr)
        assert msg in p.stderr, (name, p.stderr)
    p = run_plot("--backend", "sim", "--dry-run", "plot", str(tmp_path / "missing.json"), check=False)
    assert p.returncode == 2 and "cannot open" in p.stderr
    p = run_plot("--backend", "sim", "--trace", str(tmp_path / "no" / "t.trace"), "plot", str(good), check=False)
    assert p.returncode == 1 and "cannot write the trace" in p.stderr
    p = run_plot("--backend", "warp", "plot", str(good), check=False)
    assert p.returncode == 2
    p = run_plot("--backend", "sim", "jog", "1", "x", check=False)
    assert p.returncode == 1 and "jog: expected DX DY" in p.stderr


def test_gcode_lines_of_any_length(tmp_path):
    # the reader took 1 024 bytes at a time: after byte 1 023 of a long ';'
    # comment, the rest was executed as words (here a move to X90 Y90, far
    # from the square)
    f = tmp_path / "long.gcode"
    f.write_text("G21 G90\nG0 X1 Y1\nM3\n;" + "c" * 1022 + " G1 X90 Y90\nG1 X5 Y1\nG1 X5 Y5\nM5\n"
                 + "(" + "k" * 5000 + ")\n")
    trace = tmp_path / "t.trace"
    run_plot("--backend", "sim", "--trace", str(trace), "plot", str(f))
    ev = step_events(read_trace(trace))
    spm = np.array(CFG["steps_per_mm"])
    far = np.max(np.abs(ev.pos), axis=0) / spm
    assert far[0] < 6 and far[1] < 6, far


def test_gcode_input_matches_json_input(tmp_path, plate):
    """The same offset written by `kerf offset` as plotter G-code (G2/G3 arcs,
    M3/M5) and as JSON plots the same strokes within the chord tolerance."""
    gc = tmp_path / "plate.gcode"
    subprocess.run([sys.executable, "-m", "kerf.cli", "offset", PLATE, "-d", "1.5", "--tol", "1e-4",
                    "--plotter", "--origin", "as-drawn", "-o", str(gc)], check=True, capture_output=True)
    trace = str(tmp_path / "g.trace")
    run_plot("--backend", "sim", "--trace", trace, *_sets(CFG, plate["extra"]), "plot", str(gc))
    ev = step_events(read_trace(trace))
    spm = np.array(CFG["steps_per_mm"])
    pytest.importorskip("shapely")
    pts = (ev.pos / spm + plate["origin"])[ev.pen == 1]
    dist = _near(pts, [c.eval(np.linspace(*c.domain, 20000)) for c in plate["loops"]])
    assert dist.max() <= CHORD + 1e-4 + float(np.linalg.norm(1 / spm)) + 1e-9


def test_kerf_plot_command_offsets_then_plots(tmp_path, plate):
    pv = tmp_path / "pv.svg"
    p = subprocess.run([sys.executable, "-m", "kerf.cli", "plot", PLATE, "-d", "1.5", "--backend", "sim",
                        "--origin", "as-drawn", "--dry-run", "--preview", str(pv),
                        *sum([["--set", e] for e in plate["extra"]], [])],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "dry run" in p.stdout and f"pen lifts {plate['plate_loops']}" in p.stdout
    text = pv.read_text()
    assert text.count('class="down"') == plate["plate_loops"]
    assert 'class="up"' in text


def test_ordering_enters_loops_at_their_nearest_vertex(tmp_path):
    """Closed squares along a line, each drawn from its far corner: entered
    at the corner nearest the pen instead, the pen-up travel is the gaps
    between them (plus the way back)."""
    import json

    loops = []
    for i in range(6):
        x = 10 + 20 * i
        sq = [[x + 10, 10], [x + 10, 20], [x, 20], [x, 10], [x + 10, 10]]
        loops.append({"segments": [{"degree": 1, "points": [sq[k], sq[k + 1]]} for k in range(4)],
                      "closed": True})
    src = tmp_path / "sq.json"
    src.write_text(json.dumps({"loops": loops}))
    sets = ["--set", "machine.width=200", "--set", "machine.height=50"]
    out = run_plot("--backend", "sim", "--dry-run", *sets, "plot", str(src)).stdout
    w = [x for x in out.splitlines() if x.startswith("ordering")][0].replace(",", "").split()
    rotated, after = int(w[5]), float(w[11])
    assert rotated == 6
    # from the origin to (10, 10), then 20 mm from each square's (x, 10) to
    # the next one's, and back from the last square's (110, 10) to the origin
    # (drawn from their far corners, the file's order would start at (20, 10))
    expect = math.hypot(10, 10) + 5 * 20 + math.hypot(110, 10)
    before = float(w[9])
    assert before == pytest.approx(math.hypot(20, 10) + 5 * 20 + math.hypot(120, 10), abs=1e-3)
    assert after == pytest.approx(expect, abs=1e-3)


def test_jog_pen_and_pins_commands(tmp_path):
    trace = str(tmp_path / "j.trace")
    run_plot("--backend", "sim", "--trace", trace, "jog", "10", "5.5")
    ev = step_events(read_trace(trace))
    assert tuple(ev.pos[-1]) == (800, 440)
    assert np.all(ev.pen == 0)
    run_plot("--backend", "sim", "--trace", trace, "pen", "down")
    tr = read_trace(trace)
    assert list(tr.line) == ["pen"] and tr.level[0] == 1
    p = run_plot("--backend", "sim", "pen", "sideways", check=False)
    assert p.returncode == 1 and "pen: expected up or down" in p.stderr
    p = run_plot("--set", "pins.chip=gpiochip97", "pins", check=False)
    assert p.returncode == 1
    assert "gpiochip97" in p.stderr


def test_config_prints_every_documented_key_and_reads_back(tmp_path):
    """`kerf-plot config` prints a file that loads back to the same
    configuration, and docs/plotter.md's reference has every key."""
    import re

    out = run_plot("-c", os.path.join(ROOT, "docs", "plotter-example.cfg"), "config").stdout
    f = tmp_path / "round.cfg"
    f.write_text(out)
    again = run_plot("-c", str(f), "config").stdout
    assert again == out
    assert "x_step = GPIO17" in out and "enable = GPIO24 active_low" in out and "type = servo" in out
    keys, section = set(), None
    for line in out.splitlines():
        if line.startswith("["):
            section = line.strip("[]")
        elif "=" in line:
            keys.add(f"{section}.{line.split('=')[0].strip()}")
    doc = open(os.path.join(ROOT, "docs", "plotter.md")).read()
    table = doc[doc.index("## Configuration reference"):doc.index("## Safety behaviour")]
    documented = set(re.findall(r"`([a-z]+\.[a-z_]+)`", table))
    assert keys <= documented, keys - documented
    assert len(keys) == 45


def test_example_config_plans_the_gallery_plate(tmp_path):
    """The documented example configuration validates and plans a drawing
    (dry run; the GPIO lines it names exist only on a Raspberry Pi)."""
    cfg = os.path.join(ROOT, "docs", "plotter-example.cfg")
    p = subprocess.run([sys.executable, "-m", "kerf.cli", "plot", PLATE, "-d", "1.5", "-c", cfg, "--backend",
                        "sim", "--dry-run", "--set", "machine.origin_x=-2", "--set", "machine.origin_y=-60"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "work area 280 x 200 mm: ok" in p.stdout


def test_place_puts_the_lower_left_corner(plate, tmp_path):
    plan = str(tmp_path / "p.plan")
    run_plot("--backend", "sim", "--dry-run", "--place", "2", "--plan", plan, *_sets(CFG), "plot", plate["src"])
    blocks = [b for b in read_plan(plan) if b.pen]
    spm = np.array(CFG["steps_per_mm"])
    pts = np.array([b.start for b in blocks] + [np.add(b.start, b.steps) for b in blocks]) / spm
    assert pts.min(axis=0) == pytest.approx([2.0, 2.0], abs=0.5 / spm.min())
    p = run_plot("--place", "-1", "plot", plate["src"], check=False)
    assert p.returncode == 2 and "--place" in p.stderr


def test_an_existing_preview_survives_a_failed_run(tmp_path):
    # the preview was opened (truncated) before the backend, and a backend
    # that cannot open left it empty; now it is written beside and renamed
    good = tmp_path / "ok.json"
    good.write_text('{"segments": [{"points": [[1, 1], [5, 5]]}]}')
    pv = tmp_path / "pv.svg"
    pv.write_text("an earlier preview")
    p = run_plot("--backend", "gpiod", "--set", "pins.chip=/nonexistent/gpiochip", "--preview", str(pv),
                 "plot", str(good), check=False)
    assert p.returncode != 0
    assert pv.read_text() == "an earlier preview"
    assert [f.name for f in tmp_path.iterdir() if ".tmp" in f.name] == []
    run_plot("--backend", "sim", "--dry-run", "--preview", str(pv), "plot", str(good))
    assert 'class="down"' in pv.read_text()


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_kerf_plot_wrapper_forwards_signals_and_waits_for_the_safe_stop(tmp_path, sig):
    # subprocess.call killed kerf-plot hard on Ctrl-C (pen down, motors on),
    # and SIGTERM ended the wrapper alone; a stand-in for kerf-plot that
    # stops safely on the signal and exits 3 shows what the wrapper does
    # (with subprocess.call in its place both cases fail)
    import signal
    import time

    child = tmp_path / "child.py"
    log = tmp_path / "log"
    child.write_text(
        "import signal, sys, time\n"
        f"log = open({str(log)!r}, 'w')\n"
        "def stop(s, f):\n"
        "    log.write(f'stopped by {s}: pen up, motors off\\n'); log.flush(); sys.exit(3)\n"
        "signal.signal(signal.SIGINT, stop); signal.signal(signal.SIGTERM, stop)\n"
        "log.write('plotting\\n'); log.flush()\n"
        "time.sleep(60)\n")
    wrapper = subprocess.Popen([sys.executable, "-c",
                                "import sys; from kerf.cli import _run_forwarding_signals; "
                                f"sys.exit(_run_forwarding_signals([sys.executable, {str(child)!r}]))"])
    for _ in range(200):
        if log.exists() and "plotting" in log.read_text():
            break
        time.sleep(0.05)
    wrapper.send_signal(getattr(signal, sig))
    assert wrapper.wait(timeout=30) == 3
    assert f"stopped by {int(getattr(signal, sig))}" in log.read_text()
