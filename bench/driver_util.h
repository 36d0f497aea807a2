/* bench/driver_util.h -- what the C bench drivers (policy_driver.c, frame_driver.c) share: a monotonic
 * clock in ns, reproducible uniform states, and the comparison qsort needs for medians. */
#ifndef BENCH_DRIVER_UTIL_H
#define BENCH_DRIVER_UTIL_H
#include <time.h>

static double now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e9 * (double)t.tv_sec + (double)t.tv_nsec;
}

static double uniform(unsigned long *s, double lo, double hi)      /* a 64-bit LCG: the same states every run */
{
    *s = *s * 6364136223846793005UL + 1442695040888963407UL;
    return lo + (hi - lo) * (double)(*s >> 11) / 9007199254740992.0;
}

static int cmp(const void *a, const void *b)
{
    double u = *(const double *)a, v = *(const double *)b;
    return (u > v) - (u < v);
}
#endif
