// A test double of libgpiod v1 for kerf-plot's GPIO backend: the functions
// the backend calls, compiled against the real <gpiod.h>, over one fake chip
// that records every request and every set with its time.
#pragma once
#include <gpiod.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

struct gpiod_line {
    unsigned offset = 0;
    std::string name;
    std::string consumer;      // holder's name when requested (by us or another process)
    bool requested = false;    // requested through this double
    bool held_elsewhere = false;
    int direction = GPIOD_LINE_DIRECTION_INPUT;
    bool active_low = false;
    bool events = false;
    int physical = 0;
    int evfd[2] = {-1, -1};
};

struct gpiod_chip {
    std::vector<gpiod_line> *lines;
};

namespace fake {

struct call {
    std::string op;                 // "request_bulk_output", "set_bulk", "set", "request_output", ...
    std::vector<unsigned> offsets;
    std::vector<int> values;        // logical values
    int flags = 0;
    int64_t t_ns = 0;               // steady clock
};

struct state {
    std::string chip_name = "gpiochip0";
    std::vector<gpiod_line> lines;
    std::vector<call> log;
    std::function<void(size_t)> on_set_bulk;  // called after the n-th bulk set
    size_t bulk_sets = 0;
    int open_chips = 0;
};

state &S();
void reset(const std::vector<std::string> &names);
// drive an input line to a logical level, queueing the edge event as the kernel would
void drive(unsigned offset, int logical);
int physical(unsigned offset);
int64_t now_ns();

}  // namespace fake
