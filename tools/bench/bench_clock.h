/*
 * bench_clock.h - the benchmarks' clock: seconds on the monotonic clock.
 */
#ifndef KERF_BENCH_CLOCK_H
#define KERF_BENCH_CLOCK_H

#include <time.h>

static double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#endif /* KERF_BENCH_CLOCK_H */
