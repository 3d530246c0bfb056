#include "gpiod_double.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace fake {

state &S()
{
    static state s;
    return s;
}

int64_t now_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

void reset(const std::vector<std::string> &names)
{
    for (auto &l : S().lines)
        for (int fd : l.evfd)
            if (fd >= 0)
                close(fd);
    S() = state();
    S().lines.resize(names.size());
    for (size_t i = 0; i < names.size(); i++) {
        S().lines[i].offset = static_cast<unsigned>(i);
        S().lines[i].name = names[i];
    }
}

static int logical(const gpiod_line &l)
{
    return l.physical ^ (l.active_low ? 1 : 0);
}

void drive(unsigned offset, int value)
{
    gpiod_line &l = S().lines.at(offset);
    int before = logical(l);
    l.physical = value ^ (l.active_low ? 1 : 0);
    if (l.events && before != value) {
        gpiod_line_event ev;
        std::memset(&ev, 0, sizeof ev);
        ev.event_type = value ? GPIOD_LINE_EVENT_RISING_EDGE : GPIOD_LINE_EVENT_FALLING_EDGE;
        if (write(l.evfd[1], &ev, sizeof ev) != static_cast<ssize_t>(sizeof ev))
            std::abort();
    }
}

int physical(unsigned offset)
{
    return S().lines.at(offset).physical;
}

static void record(const char *op, std::vector<unsigned> off, std::vector<int> val, int flags = 0)
{
    S().log.push_back(call{op, std::move(off), std::move(val), flags, now_ns()});
}

static int take(gpiod_line *l, const char *consumer, int direction, int flags)
{
    if (l->held_elsewhere || l->requested) {
        errno = EBUSY;
        return -1;
    }
    l->requested = true;
    l->consumer = consumer;
    l->direction = direction;
    l->active_low = (flags & GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW) != 0;
    return 0;
}

}  // namespace fake

using namespace fake;

const char *gpiod_version_string(void) { return "test-double"; }

struct gpiod_chip *gpiod_chip_open_lookup(const char *descr)
{
    if (S().chip_name != descr && std::string("/dev/") + S().chip_name != descr) {
        errno = ENOENT;
        return nullptr;
    }
    S().open_chips++;
    return new gpiod_chip{&S().lines};
}

void gpiod_chip_close(struct gpiod_chip *chip)
{
    S().open_chips--;
    delete chip;
}

const char *gpiod_chip_name(struct gpiod_chip *) { return S().chip_name.c_str(); }
const char *gpiod_chip_label(struct gpiod_chip *) { return "fake"; }
unsigned int gpiod_chip_num_lines(struct gpiod_chip *chip)
{
    return static_cast<unsigned>(chip->lines->size());
}

struct gpiod_line *gpiod_chip_get_line(struct gpiod_chip *chip, unsigned int offset)
{
    if (offset >= chip->lines->size()) {
        errno = EINVAL;
        return nullptr;
    }
    return &(*chip->lines)[offset];
}

struct gpiod_line *gpiod_chip_find_line(struct gpiod_chip *chip, const char *name)
{
    for (auto &l : *chip->lines)
        if (l.name == name)
            return &l;
    errno = ENOENT;
    return nullptr;
}

unsigned int gpiod_line_offset(struct gpiod_line *line) { return line->offset; }
const char *gpiod_line_name(struct gpiod_line *line) { return line->name.c_str(); }
const char *gpiod_line_consumer(struct gpiod_line *line)
{
    return line->consumer.empty() ? nullptr : line->consumer.c_str();
}
int gpiod_line_direction(struct gpiod_line *line) { return line->direction; }
bool gpiod_line_is_used(struct gpiod_line *line) { return line->requested || line->held_elsewhere; }

int gpiod_line_request_bulk_output_flags(struct gpiod_line_bulk *bulk, const char *consumer,
                                         int flags, const int *default_vals)
{
    std::vector<unsigned> off;
    std::vector<int> val;
    unsigned i;
    for (i = 0; i < bulk->num_lines; i++)
        if (bulk->lines[i]->held_elsewhere || bulk->lines[i]->requested) {
            errno = EBUSY;
            record("request_bulk_output_refused", {bulk->lines[i]->offset}, {});
            return -1;
        }
    for (i = 0; i < bulk->num_lines; i++) {
        take(bulk->lines[i], consumer, GPIOD_LINE_DIRECTION_OUTPUT, flags);
        bulk->lines[i]->physical = (default_vals ? default_vals[i] : 0) ^ (bulk->lines[i]->active_low ? 1 : 0);
        off.push_back(bulk->lines[i]->offset);
        val.push_back(default_vals ? default_vals[i] : 0);
    }
    record("request_bulk_output", off, val, flags);
    return 0;
}

int gpiod_line_request_output_flags(struct gpiod_line *line, const char *consumer, int flags,
                                    int default_val)
{
    if (take(line, consumer, GPIOD_LINE_DIRECTION_OUTPUT, flags)) {
        record("request_output_refused", {line->offset}, {});
        return -1;
    }
    line->physical = default_val ^ (line->active_low ? 1 : 0);
    record("request_output", {line->offset}, {default_val}, flags);
    return 0;
}

int gpiod_line_request_output(struct gpiod_line *line, const char *consumer, int default_val)
{
    return gpiod_line_request_output_flags(line, consumer, 0, default_val);
}

int gpiod_line_request_input(struct gpiod_line *line, const char *consumer)
{
    if (take(line, consumer, GPIOD_LINE_DIRECTION_INPUT, 0))
        return -1;
    record("request_input", {line->offset}, {});
    return 0;
}

int gpiod_line_request_both_edges_events_flags(struct gpiod_line *line, const char *consumer, int flags)
{
    if (take(line, consumer, GPIOD_LINE_DIRECTION_INPUT, flags)) {
        record("request_events_refused", {line->offset}, {});
        return -1;
    }
    if (pipe2(line->evfd, O_NONBLOCK | O_CLOEXEC))
        return -1;
    line->events = true;
    record("request_events", {line->offset}, {}, flags);
    return 0;
}

int gpiod_line_event_get_fd(struct gpiod_line *line)
{
    return line->events ? line->evfd[0] : -1;
}

int gpiod_line_event_read(struct gpiod_line *line, struct gpiod_line_event *event)
{
    if (read(line->evfd[0], event, sizeof *event) != static_cast<ssize_t>(sizeof *event)) {
        errno = EAGAIN;
        return -1;
    }
    return 0;
}

int gpiod_line_get_value(struct gpiod_line *line)
{
    return line->physical ^ (line->active_low ? 1 : 0);
}

int gpiod_line_set_value(struct gpiod_line *line, int value)
{
    if (!line->requested || line->direction != GPIOD_LINE_DIRECTION_OUTPUT) {
        errno = EPERM;
        return -1;
    }
    line->physical = value ^ (line->active_low ? 1 : 0);
    record("set", {line->offset}, {value});
    return 0;
}

int gpiod_line_set_value_bulk(struct gpiod_line_bulk *bulk, const int *values)
{
    std::vector<unsigned> off;
    std::vector<int> val;
    for (unsigned i = 0; i < bulk->num_lines; i++) {
        gpiod_line *l = bulk->lines[i];
        if (!l->requested || l->direction != GPIOD_LINE_DIRECTION_OUTPUT) {
            errno = EPERM;
            return -1;
        }
        l->physical = values[i] ^ (l->active_low ? 1 : 0);
        off.push_back(l->offset);
        val.push_back(values[i]);
    }
    record("set_bulk", off, val);
    S().bulk_sets++;
    if (S().on_set_bulk)
        S().on_set_bulk(S().bulk_sets);
    return 0;
}

static void drop(gpiod_line *l)
{
    if (!l->requested)
        return;
    l->requested = false;
    l->consumer.clear();
    if (l->events) {
        close(l->evfd[0]);
        if (l->evfd[1] >= 0)
            close(l->evfd[1]);
        l->evfd[0] = l->evfd[1] = -1;
        l->events = false;
    }
    record("release", {l->offset}, {});
}

void gpiod_line_release(struct gpiod_line *line) { drop(line); }

void gpiod_line_release_bulk(struct gpiod_line_bulk *bulk)
{
    for (unsigned i = 0; i < bulk->num_lines; i++)
        drop(bulk->lines[i]);
}
