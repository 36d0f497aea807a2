/* bench/policy_driver.c -- the cached-ABA solve part against the full ABA on the same states.
 * Built by bench/run.py (bench_policies) with the generated gen3_aba.h (default policies) and
 * gen3_aba_cached.h (articulated_inertia=cached). The multi-rate use: one update, then many solves at new
 * (qd, tau); the full ABA recomputes everything at each. Prints one JSON line. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <time.h>

#include "driver_util.h"

#include "gen3_aba.h"
#include "gen3_aba_cached.h"

#define NS 1000
#define NJ GEN3_ABA_NJ

static double q[NS][NJ], qd[NS][NJ], tau[NS][NJ];
static volatile double sink;


#include <stdlib.h>

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 101, r, k, i;
    unsigned long seed = 19;
    double full[1001], solve[1001], update[1001], err = 0.0;
    gen3_aba_cached_cache cache;
    gen3_aba_out a;
    gen3_aba_cached_out b;
    if (reps > 1001) reps = 1001;
    for (k = 0; k < NS; ++k)
        for (i = 0; i < NJ; ++i) {
            q[k][i] = uniform(&seed, -3.14159, 3.14159);
            qd[k][i] = uniform(&seed, -2.0, 2.0);
            tau[k][i] = uniform(&seed, -5.0, 5.0);
        }
    /* check: with the cache updated at q, the solve equals the full ABA */
    for (k = 0; k < NS; ++k) {
        gen3_aba(q[k], qd[k], tau[k], &a);
        gen3_aba_cached_update(q[k], &cache);
        gen3_aba_cached(&cache, q[k], qd[k], tau[k], &b);
        for (i = 0; i < NJ; ++i)
            if (fabs(a.qdd[i] - b.qdd[i]) > err) err = fabs(a.qdd[i] - b.qdd[i]);
    }
    for (r = 0; r < reps; ++r) {
        double t0 = now_ns(), t1, t2, t3;
        for (k = 0; k < NS; ++k) { gen3_aba(q[k], qd[k], tau[k], &a); sink += a.qdd[0]; }
        t1 = now_ns();
        for (k = 0; k < NS; ++k) { gen3_aba_cached(&cache, q[0], qd[k], tau[k], &b); sink += b.qdd[0]; }
        t2 = now_ns();
        for (k = 0; k < NS; ++k) { gen3_aba_cached_update(q[k], &cache); sink += cache.dinv_link1_root[0]; }
        t3 = now_ns();
        full[r] = (t1 - t0) / NS; solve[r] = (t2 - t1) / NS; update[r] = (t3 - t2) / NS;
    }
    qsort(full, (size_t)reps, sizeof full[0], cmp);
    qsort(solve, (size_t)reps, sizeof solve[0], cmp);
    qsort(update, (size_t)reps, sizeof update[0], cmp);
    /* the fastest batch as well as the median: on a loaded machine the median mostly times preemption */
    printf("{\"full_ns\": %.2f, \"solve_ns\": %.2f, \"update_ns\": %.2f, \"ratio\": %.4f, "
           "\"full_min_ns\": %.2f, \"solve_min_ns\": %.2f, \"update_min_ns\": %.2f, \"ratio_min\": %.4f, "
           "\"max_abs_diff\": %.3e}\n",
           full[reps / 2], solve[reps / 2], update[reps / 2], solve[reps / 2] / full[reps / 2],
           full[0], solve[0], update[0], solve[0] / full[0], err);
    return 0;
}
