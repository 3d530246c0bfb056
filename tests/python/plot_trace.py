"""Reading kerf-plot's simulation trace and plan files, and an independent
Python model of the planner's rules, for tests/python/test_plot.py.

Nothing here calls kerf-plot's C code: the trace is measured as a logic
analyser would, and the planner's speeds are recomputed from the blocks'
geometry with the published formulas (junction deviation, backward and
forward passes with unlimited look-ahead)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class Trace:
    steps_per_mm: tuple
    invert: tuple
    pulse_us: float
    dir_setup_us: float
    t: np.ndarray        # ns, every edge
    line: np.ndarray     # line name per edge
    level: np.ndarray


def read_trace(path):
    spm, inv, pulse, setup = None, (0, 0), None, None
    rows = []
    with open(path) as f:
        for raw in f:
            if raw.startswith("#"):
                w = raw[1:].split()
                if w and w[0] == "steps_per_mm":
                    spm = (float(w[1]), float(w[2]))
                elif w and w[0] == "invert_dir":
                    inv = (int(w[1]), int(w[2]))
                elif w and w[0] == "pulse_us":
                    pulse, setup = float(w[1]), float(w[3])
                continue
            a, b, c = raw.split()
            rows.append((int(a), b, int(c)))
    t = np.array([r[0] for r in rows], dtype=np.int64)
    line = np.array([r[1] for r in rows])
    level = np.array([r[2] for r in rows], dtype=np.int64)
    return Trace(spm, inv, pulse, setup, t, line, level)


@dataclass
class StepEvents:
    t: np.ndarray        # ns of each step event (rising edge on either axis, same instant merged)
    pos: np.ndarray      # machine position in steps after the event, shape (n, 2)
    pen: np.ndarray      # pen level at the event
    axis_t: list         # per axis: times of its rising step edges
    axis_dir: list       # per axis: +1/-1 of each of its steps


def step_events(tr: Trace) -> StepEvents:
    dirs = {"xdir": 0, "ydir": 0}
    pen = 0
    pos = [0, 0]
    ev_t, ev_pos, ev_pen = [], [], []
    axis_t, axis_dir = [[], []], [[], []]
    for t, name, lv in zip(tr.t.tolist(), tr.line.tolist(), tr.level.tolist()):
        if name in dirs:
            dirs[name] = lv
        elif name == "pen":
            pen = lv
        elif name in ("xstep", "ystep") and lv == 1:
            a = 0 if name == "xstep" else 1
            d = 1 if (dirs["xdir" if a == 0 else "ydir"] != 0) != (tr.invert[a] != 0) else -1
            pos[a] += d
            axis_t[a].append(t)
            axis_dir[a].append(d)
            if ev_t and ev_t[-1] == t:
                ev_pos[-1] = list(pos)
            else:
                ev_t.append(t)
                ev_pos.append(list(pos))
                ev_pen.append(pen)
    return StepEvents(np.array(ev_t, dtype=np.int64), np.array(ev_pos, dtype=np.int64).reshape(-1, 2),
                      np.array(ev_pen), [np.array(x, dtype=np.int64) for x in axis_t],
                      [np.array(x) for x in axis_dir])


@dataclass
class Block:
    index: int
    pen: int
    start: tuple        # steps
    steps: tuple        # signed step counts
    mm: float
    nominal: float
    accel: float
    entry: float
    exit: float
    junction: float     # the planner's junction limit (inf when straight)
    joined: int         # follows the previous block without a stop
    t: float            # start time, s

    @property
    def pen_break(self):
        return not self.joined


def read_plan(path):
    out = []
    with open(path) as f:
        for raw in f:
            w = raw.split()
            kv = {w[i]: w[i + 1:i + 3] for i in range(0, len(w) - 1) if not _isnum(w[i])}
            j = float(kv["junction"][0])
            out.append(Block(int(kv["block"][0]), int(kv["pen"][0]),
                             (int(kv["from"][0]), int(kv["from"][1])),
                             (int(kv["steps"][0]), int(kv["steps"][1])), float(kv["mm"][0]),
                             float(kv["nominal"][0]), float(kv["accel"][0]), float(kv["entry"][0]),
                             float(kv["exit"][0]), math.inf if j < 0 else j, int(kv["joined"][0]),
                             float(kv["t"][0])))
    return out


def _isnum(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


def junction_speed(u1, u2, delta, max_accel, limit_accel):
    """grbl's junction deviation: the speed at which the centripetal
    acceleration on a circle of deviation delta tangent to both segments
    equals the acceleration available along the junction direction."""
    cos_theta = -float(np.dot(u1, u2))
    if cos_theta > 0.999999:
        return 0.0
    if cos_theta < -0.999999:
        return math.inf
    j = np.asarray(u2) - np.asarray(u1)
    j = j / np.linalg.norm(j)
    a = limit_accel
    for i in range(2):
        if abs(j[i]) > 1e-12:
            a = min(a, max_accel[i] / abs(j[i]))
    s = math.sqrt(0.5 * (1.0 - cos_theta))
    return math.sqrt(a * delta * s / (1.0 - s))


def model_plan(blocks, cfg):
    """Entry and exit speeds with unlimited look-ahead, from the geometry of
    the blocks alone: nominal and acceleration limited per axis, junction
    limits, a stop at every pen change and at the end, then the backward and
    forward passes over each run of joined blocks."""
    spm = cfg["steps_per_mm"]
    units, nominal, accel, max_entry = [], [], [], []
    for i, b in enumerate(blocks):
        d = np.array([b.steps[0] / spm[0], b.steps[1] / spm[1]])
        L = float(np.linalg.norm(d))
        u = d / L
        v = cfg["draw_speed"] if b.pen else cfg["travel_speed"]
        a = cfg["draw_accel"] if b.pen else cfg["travel_accel"]
        for k in range(2):
            if abs(u[k]) > 0:
                v = min(v, cfg["max_rate"][k] / abs(u[k]))
                a = min(a, cfg["max_accel"][k] / abs(u[k]))
        units.append(u)
        nominal.append(v)
        accel.append(a)
    stops = [True] * len(blocks)   # stop before block i
    for i in range(1, len(blocks)):
        stops[i] = blocks[i].pen != blocks[i - 1].pen or blocks[i].pen_break
    for i, b in enumerate(blocks):
        if stops[i]:
            max_entry.append(0.0)
        else:
            lim = cfg["draw_accel"] if b.pen else cfg["travel_accel"]
            vj = junction_speed(units[i - 1], units[i], cfg["junction_deviation"], cfg["max_accel"], lim)
            max_entry.append(min(vj, nominal[i], nominal[i - 1]))
    n = len(blocks)
    entry = [0.0] * n
    nxt = 0.0
    for i in range(n - 1, -1, -1):
        exit_v = 0.0 if (i == n - 1 or stops[i + 1]) else nxt
        entry[i] = min(max_entry[i], math.sqrt(exit_v ** 2 + 2 * accel[i] * blocks[i].mm))
        nxt = entry[i]
    for i in range(n - 1):
        if stops[i + 1]:
            continue
        reach = math.sqrt(entry[i] ** 2 + 2 * accel[i] * blocks[i].mm)
        entry[i + 1] = min(entry[i + 1], reach)
    exits = [0.0 if (i == n - 1 or stops[i + 1]) else entry[i + 1] for i in range(n)]
    return entry, exits, nominal, accel, units
