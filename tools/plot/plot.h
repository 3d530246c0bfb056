/*
 * plot.h - kerf-plot's modules: configuration, path input and ordering, the
 * grbl-style motion planner, step generation and the backends (simulation,
 * libgpiod).  docs/plotter.md is the user's reference, docs/algorithms/
 * motion-planning.md the planner's equations.
 *
 * Every fallible function returns 0 on success or -1 with a message in the
 * caller's kp_error buffer ("file:line: key: what is wrong").  Nothing here
 * keeps global state except the stop flag set from signal handlers.
 */
#ifndef KERF_PLOT_H
#define KERF_PLOT_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

typedef struct kp_error {
    char msg[512];
} kp_error;

void kp_fail(kp_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* ---------------------------------------------------------------- config */

enum { KP_AXES = 2 };

/* The finest chord tolerance accepted (mm): a micrometre is far below any
 * plotter's step, and finer ones only multiply the points. */
#define KP_MIN_CHORD_TOL 1e-6
/* The most points one path may flatten to (160 MB). */
#define KP_MAX_POINTS 10000000u
/* The motors are enabled this long before a run's first edge (both
 * backends): the A4988's wake-up time, the longest of the common drivers'
 * (DRV8825: 1.7 us); a longer lead only delays the start. */
#define KP_ENABLE_LEAD_NS 1000000

typedef struct kp_line_ref {
    char name[64];      /* line name, or empty when offset is used */
    int offset;         /* line offset on the chip, or -1 when name is used; -2: not wired */
    int active_low;
} kp_line_ref;

enum kp_pen_type { KP_PEN_NONE = 0, KP_PEN_SERVO = 1, KP_PEN_GPIO = 2 };

typedef struct kp_config {
    /* axes: 0 = x, 1 = y */
    double steps_per_mm[KP_AXES];
    double max_rate[KP_AXES];     /* mm/s */
    double max_accel[KP_AXES];    /* mm/s^2 */
    int invert_dir[KP_AXES];
    /* motion */
    double draw_speed, draw_accel;     /* pen down: mm/s, mm/s^2 */
    double travel_speed, travel_accel; /* pen up */
    double junction_deviation;         /* mm */
    double arc_tolerance;              /* mm: chord error of arcs and curves */
    int lookahead;                     /* planner buffer, blocks */
    double pulse_us;                   /* minimum step pulse width */
    double dir_setup_us;               /* direction set-up before a step edge */
    /* machine */
    double work_width, work_height;    /* mm, origin at the lower-left corner */
    double origin_x, origin_y;         /* drawing coordinates of the machine origin */
    /* pins */
    char chip[64];
    kp_line_ref step[KP_AXES], dir[KP_AXES];
    kp_line_ref enable, estop, limit[KP_AXES], pen_line;
    /* pen */
    int pen_type;
    char pwm_sysfs[256];               /* /sys/class/pwm */
    int pwm_chip, pwm_channel;
    double pwm_period_us, pen_up_us, pen_down_us;
    double pen_settle_ms;
    /* homing */
    int homing;
    double homing_speed, homing_pulloff;
    /* simulation */
    double sim_start[KP_AXES];         /* machine position at start (mm), for homing in simulation */
    double sim_estop_at;               /* simulated e-stop press at this run time (s); < 0: never */
} kp_config;

void kp_config_defaults(kp_config *cfg);
/* The configured lines in a fixed order (x_step x_dir y_step y_dir enable
 * estop x_limit y_limit pen) and their keys. */
enum { KP_PIN_COUNT = 9 };
extern const char *const kp_pin_keys[KP_PIN_COUNT];
void kp_config_pins(const kp_config *cfg, const kp_line_ref *refs[KP_PIN_COUNT]);
/* Parse an INI-style file ([section] then key = value); unknown keys, bad
 * values and inconsistent settings are errors naming the key. */
int kp_config_load(kp_config *cfg, const char *path, kp_error *err);
int kp_config_set(kp_config *cfg, const char *key, const char *value, kp_error *err);
int kp_config_validate(const kp_config *cfg, kp_error *err);
/* The configuration as a file kp_config_load reads back, every key with a comment. */
void kp_config_print(const kp_config *cfg, FILE *out);

/* ----------------------------------------------------------------- paths */

typedef struct kp_path {
    size_t count;
    double *xy;        /* count points, x y interleaved, mm in drawing coordinates */
} kp_path;

typedef struct kp_paths {
    size_t count, cap;
    kp_path *items;
} kp_paths;

void kp_paths_free(kp_paths *paths);
int kp_paths_add(kp_paths *paths, const double *xy, size_t count, kp_error *err);
/* kerf JSON ("segments", "loops", "bspline") flattened within tol, or the
 * G-code kerf writes (G0/G1/G2/G3, M3/M5 or Z for the pen). */
int kp_read_json(const char *path, double tol, kp_paths *out, kp_error *err);
int kp_read_gcode(const char *path, double tol, kp_paths *out, kp_error *err);
int kp_read_file(const char *path, double tol, kp_paths *out, kp_error *err);

typedef struct kp_order_stats {
    size_t joined;             /* paths appended to another because they touch */
    size_t reversed;           /* paths drawn backwards */
    size_t rotated;            /* closed loops started at another vertex */
    double travel_before;      /* pen-up mm in file order */
    double travel_after;       /* pen-up mm after ordering */
} kp_order_stats;

/* Join open paths that touch (end points within tol), then order by nearest
 * neighbour from `start`: open paths from their nearer end, closed loops from
 * their nearest vertex; kept in file order if that travels less. */
int kp_order(kp_paths *paths, const double start[2], double tol, kp_order_stats *stats,
             kp_error *err);

/* --------------------------------------------------------------- planner */

/* One straight move in steps, with its planned speeds (steps are the unit
 * of length inside the planner: mm times steps_per_mm per axis). */
typedef struct kp_block {
    int64_t steps[KP_AXES];       /* signed step counts */
    double mm;                    /* Euclidean length in mm */
    double unit[KP_AXES];         /* unit direction in mm space */
    double nominal;               /* mm/s */
    double accel;                 /* mm/s^2 */
    double max_entry;             /* mm/s: junction and nominal limit */
    double entry, exit;           /* mm/s, planned */
    double junction_limit;        /* mm/s: the junction-deviation formula (inf if straight) */
    int pen_down;
    int joined;                   /* 1: follows the previous block without a stop */
    size_t index;                 /* sequence number */
} kp_block;

typedef struct kp_planner {
    const kp_config *cfg;
    kp_block *buf;                /* ring buffer of lookahead blocks */
    size_t cap, head, count;      /* head: oldest block */
    int64_t pos[KP_AXES];         /* planned machine position (steps) at the buffer's end */
    double prev_unit[KP_AXES];
    double prev_nominal;
    int have_prev;                /* the last block can be joined (speed > 0 at junction) */
    size_t planned;               /* blocks 0..planned (from head) are optimal: replanning starts there */
    size_t next_index;
} kp_planner;

int kp_planner_init(kp_planner *pl, const kp_config *cfg, kp_error *err);
void kp_planner_free(kp_planner *pl);
/* Junction speed limit (mm/s) between unit directions u1 then u2 for
 * deviation delta and the per-axis accelerations; INFINITY when straight. */
double kp_junction_speed(const double u1[KP_AXES], const double u2[KP_AXES], double delta,
                         const double max_accel[KP_AXES], double limit_accel);
/* Append a straight move to machine position `target` (mm, machine frame).
 * A zero-length move is dropped.  Returns 1 if the buffer is full and the
 * oldest block must be taken with kp_planner_pop first, 0 when appended. */
int kp_planner_push(kp_planner *pl, const double target_mm[KP_AXES], int pen_down);
/* Force a stop after the last block (pen change, end of program). */
void kp_planner_stop(kp_planner *pl);
/* Take the oldest block (its speeds are final).  Returns 0 when empty. */
int kp_planner_pop(kp_planner *pl, kp_block *out);

/* --------------------------------------------------------------- stepper */

enum {
    KP_L_XSTEP = 1u << 0,
    KP_L_XDIR = 1u << 1,
    KP_L_YSTEP = 1u << 2,
    KP_L_YDIR = 1u << 3
};

/* One change of the step/dir outputs: the new logical levels of all four
 * lines at time t (ns from the start of the run). */
typedef struct kp_edge {
    int64_t t_ns;
    unsigned levels;   /* KP_L_* bits */
} kp_edge;

/* Step generator for one block at a time: trapezoid in time, Bresenham
 * (DDA) between the axes, pulse width and direction set-up enforced. */
typedef struct kp_stepper {
    const kp_config *cfg;
    kp_block blk;
    int active;
    int64_t n;                    /* major-axis steps of the block */
    int64_t k;                    /* major steps done */
    int64_t acc;                  /* Bresenham accumulator */
    int major;
    double t0;                    /* block start time (s) */
    double t_acc, t_cruise, t_dec, s_acc, s_cruise, v_peak; /* profile */
    unsigned levels;              /* current line levels */
    int phase;                    /* 0: next is a rising edge, 1: falling */
    double t_fall;
    double t_last_dir;            /* time of the last dir change */
    double clock;                 /* end time of the last emitted block */
    int64_t pos[KP_AXES];         /* machine position in steps after emitted edges */
    unsigned rising;              /* step bits of the pending rising edge */
} kp_stepper;

void kp_stepper_init(kp_stepper *st, const kp_config *cfg);
/* Start a block at the stepper's clock.  The direction edge is emitted now if needed. */
void kp_stepper_load(kp_stepper *st, const kp_block *blk);
/* Next edge of the loaded block; returns 0 when the block is finished. */
int kp_stepper_next(kp_stepper *st, kp_edge *edge);
/* The carriage moves of a change of the step/dir lines from `before` to
 * `after`: a rising step edge moves its axis one step the way its direction
 * line shows (a set line is the positive direction unless invert_dir). */
void kp_edge_move(const kp_config *cfg, unsigned before, unsigned after, int64_t pos[KP_AXES]);
/* Add a pause (pen settle) to the clock. */
void kp_stepper_wait(kp_stepper *st, double seconds);
/* Trapezoid: time (s, from the block start) at which distance s (mm) is reached. */
double kp_profile_time(const kp_stepper *st, double s);

/* --------------------------------------------------------------- backends */

enum kp_input { KP_IN_NONE = 0, KP_IN_ESTOP = 1, KP_IN_XLIMIT = 2, KP_IN_YLIMIT = 4 };

typedef struct kp_backend kp_backend;
struct kp_backend {
    const char *name;
    /* set step/dir lines in one bulk call at time t_ns (the backend waits for
     * it): 0 sent, 1 not sent because a stop input became active meanwhile,
     * -1 error */
    int (*edges)(kp_backend *be, const kp_edge *edge, kp_error *err);
    /* motors on/off; enable(1) also starts a run's clock (edge times count
     * from 1 ms after it, even when the motors were on already); pen up (0)
     * or down (1) */
    int (*enable)(kp_backend *be, int on, kp_error *err);
    int (*pen)(kp_backend *be, int down, kp_error *err);
    /* wait until t_ns without edges (pen settle) */
    int (*wait)(kp_backend *be, int64_t t_ns, kp_error *err);
    /* KP_IN_* bits active now (e-stop pressed, a limit switch closed) */
    int (*inputs)(kp_backend *be);
    void (*close)(kp_backend *be);
    void *impl;
};

/* Simulation: records every edge with its time to `trace` (may be NULL),
 * reports a limit switch when the simulated position leaves [0, size]. */
kp_backend *kp_sim_open(const kp_config *cfg, const char *trace, kp_error *err);
/* libgpiod (v1 or v2, chosen at build time). NULL if not built (err says so). */
kp_backend *kp_gpiod_open(const kp_config *cfg, kp_error *err);
int kp_gpiod_available(void);
/* List (and optionally toggle) the configured lines. */
int kp_gpiod_pins(const kp_config *cfg, const char *test_line, FILE *out, kp_error *err);

/* The servo pen through the kernel's PWM sysfs interface. */
int kp_pwm_pen_open(const kp_config *cfg, kp_error *err);
int kp_pwm_pen_set(const kp_config *cfg, int down, kp_error *err);
void kp_pwm_pen_close(const kp_config *cfg);

/* -------------------------------------------------------------------- run */

extern volatile sig_atomic_t kp_stop_requested;
void kp_install_signal_handlers(void);

typedef struct kp_run_stats {
    double time_s;                /* planned duration */
    size_t pen_lifts;
    double down_mm, up_mm;
    size_t blocks;
    int64_t steps[KP_AXES];       /* step edges emitted per axis */
    double min[KP_AXES], max[KP_AXES]; /* machine-frame extent, mm */
    int stopped;                  /* 0 finished, KP_IN_* or -1 (signal) when stopped */
    size_t paths_done;            /* paths drawn completely, counting the skipped ones */
    double stop_mm[KP_AXES];      /* machine position of the last step sent, mm */
} kp_run_stats;

typedef void (*kp_progress_fn)(void *ctx, double t_s, double total_s);

typedef struct kp_run_opts {
    int dry_run;                  /* plan only: no backend */
    FILE *plan_out;               /* optional: one line per planned block */
    FILE *preview;                /* optional: SVG preview of the planned moves */
    kp_progress_fn progress;
    void *progress_ctx;
    double total_s;               /* for ETA (from a dry run) */
    size_t from_path;             /* start with this path (0-based); the ones before are skipped */
} kp_run_opts;

/* Plan and run the paths (drawing coordinates) from the origin and back. */
int kp_run(const kp_config *cfg, const kp_paths *paths, kp_backend *be, const kp_run_opts *opts,
           kp_run_stats *stats, kp_error *err);
/* Relative jog (mm) with pen up, and homing (moves to the limit switches). */
int kp_jog(const kp_config *cfg, kp_backend *be, double dx, double dy, kp_error *err);
/* Homing; with leave_enabled the motors stay on afterwards (for the plot
 * that follows: a disabled stepper may lose the homed position), and off on
 * any error. */
int kp_home(const kp_config *cfg, kp_backend *be, int leave_enabled, kp_error *err);
/* The time homing takes from start (mm; NULL: from the origin), s. */
double kp_home_time(const kp_config *cfg, const double *start);

#endif
