/* bench/frame_driver.c -- one solver under the policies frame: body and frame: root, on the
 * same states, in one process. bench/run.py (bench_frames) generates frame_bench.h: the two headers and
 *   CALL_BODY(k, out) / CALL_ROOT(k, out)   the calls on state k (q[k], qd[k], x[k]: qdd or tau)
 *   OUT_BODY / OUT_ROOT                     their output structs
 *   SAME_RESULT                             1 when both give the same numbers (RNEA, ABA), 0 otherwise
 * Prints one JSON line: median and fastest-batch ns per call of each, and the largest relative difference. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "driver_util.h"

#include "frame_bench.h"

#define NS 1000

static double q[NS][NJ], qd[NS][NJ], x[NS][NJ];
static volatile double sink;


int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 101, r, k;
    unsigned long seed = 19;
    double body[1001], root[1001], err = 0.0;
    OUT_BODY a;
    OUT_ROOT b;
    size_t i, n = sizeof a / sizeof(double);
    if (reps > 1001) reps = 1001;
    for (k = 0; k < NS; ++k)
        for (r = 0; r < NJ; ++r) {
            q[k][r] = uniform(&seed, -3.14159, 3.14159);
            qd[k][r] = uniform(&seed, -2.0, 2.0);
            x[k][r] = uniform(&seed, -5.0, 5.0);
        }
    for (k = 0; SAME_RESULT && k < NS; ++k) {
        CALL_BODY(k, a);
        CALL_ROOT(k, b);
        for (i = 0; i < n; ++i) {
            const double u = ((const double *)&a)[i];      /* relative to the value, absolute below 1 */
            const double d = fabs(u - ((const double *)&b)[i]) / (fabs(u) > 1.0 ? fabs(u) : 1.0);
            if (d > err) err = d;
        }
    }
    for (r = 0; r < reps; ++r) {
        double t0 = now_ns(), t1, t2;
        for (k = 0; k < NS; ++k) { CALL_BODY(k, a); sink += ((const double *)&a)[0]; }
        t1 = now_ns();
        for (k = 0; k < NS; ++k) { CALL_ROOT(k, b); sink += ((const double *)&b)[0]; }
        t2 = now_ns();
        body[r] = (t1 - t0) / NS; root[r] = (t2 - t1) / NS;
    }
    qsort(body, (size_t)reps, sizeof body[0], cmp);
    qsort(root, (size_t)reps, sizeof root[0], cmp);
    printf("{\"body_ns\": %.2f, \"root_ns\": %.2f, \"body_min_ns\": %.2f, \"root_min_ns\": %.2f, "
           "\"ratio_min\": %.4f, \"same_result\": %d, \"max_rel_diff\": %.3e}\n",
           body[reps / 2], root[reps / 2], body[0], root[0], root[0] / body[0], SAME_RESULT, err);
    return 0;
}
