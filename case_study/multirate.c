/* case_study/multirate.c -- the case study at two rates (issue 19, `make case-study-multirate`).
 *
 * The robot interface of case_study/main.c (the generated control step: RNEA with the damping controller,
 * on a plant that is the generated forward dynamics, semi-implicit Euler at 1/CS_DT Hz, with the scripted
 * push) runs twice, side by side from the same initial state:
 *   full:       the plant's ABA computes everything every period (the default policies);
 *   multi-rate: its articulated inertias, their factorizations and the poses (articulated_inertia=cached,
 *               CS_PLANT_CACHED_update) are refreshed only every CS_UPDATE_EVERY periods (100 Hz at
 *               1 kHz); every period runs only the solve part (CS_PLANT_CACHED) on the cached inertias.
 * Logged per period (into static arrays, written as CSV after the run, no I/O inside a period): both
 * commanded torques, their difference, and the time each plant evaluation took (ns, CLOCK_MONOTONIC).
 *
 *   case_study_multirate LOG.csv [DURATION_S]
 * prints one JSON line: the largest and RMS commanded-torque difference, and the mean ns per period of
 * each plant (the multi-rate one's updates included). */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "scenario.h"
#include CS_CONTROL_H
#include CS_PLANT_H
#include CS_PLANT_CACHED_H
#include CS_DIST_H

#define CS_MAX_STEPS 200000L
#define CS_COLS (2 + 3 * CS_NJ + 3)

static double logbuf[CS_MAX_STEPS][CS_COLS];

static double now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e9 * (double)t.tv_sec + (double)t.tv_nsec;
}

/* One control period of one run: the control step's torques into tau_cmd, the push, then the plant. */
typedef struct {
    double q[CS_NJ], qd[CS_NJ], tau_cmd[CS_NJ];
} run_state;

static void control(run_state *s, long k, double tau_plant[CS_NJ])
{
    static const double zero[CS_NJ] = { 0 };
    double qdd_ref[CS_NJ], fpush[6] = { 0 };
    CS_CONTROL_OUT ctl;
    CS_DIST_OUT dist;
    int i, j;
    for (i = 0; i < CS_NJ; ++i)
        qdd_ref[i] = -CS_JOINT_DAMPING * s->qd[i];
    CS_CONTROL(s->q, s->qd, qdd_ref, &ctl);
    memcpy(s->tau_cmd, ctl.tau, sizeof s->tau_cmd);
    memcpy(tau_plant, ctl.tau, sizeof s->tau_cmd);
    if (k >= CS_PUSH_START_STEP && k < CS_PUSH_END_STEP) {
        for (i = 0; i < 3; ++i)
            for (j = 0; j < 3; ++j)
                fpush[i] += ctl.CS_POSE_FIELD[3 * j + i] * CS_PUSH_FORCE[j];
        CS_DIST(s->q, zero, zero, fpush, &dist);
        for (i = 0; i < CS_NJ; ++i)
            tau_plant[i] -= dist.tau[i];
    }
}

static void integrate(run_state *s, const double qdd[CS_NJ])
{
    int i;
    for (i = 0; i < CS_NJ; ++i) {
        s->qd[i] += CS_DT * qdd[i];
        s->q[i] += CS_DT * s->qd[i];
    }
}

int main(int argc, char **argv)
{
    static run_state full, multi;
    CS_PLANT_OUT pf;
    CS_PLANT_CACHED_OUT pm;
    CS_PLANT_CACHED_CACHE cache;
    double tau_f[CS_NJ], tau_m[CS_NJ], maxdiff = 0.0, sumsq = 0.0, tf = 0.0, tm = 0.0, tu = 0.0;
    long k, steps = CS_STEPS, updates = 0;
    int i;
    FILE *f;

    if (argc < 2) {
        fprintf(stderr, "usage: %s LOG.csv [DURATION_S]\n", argv[0]);
        return 2;
    }
    if (argc > 2)
        steps = (long)floor(atof(argv[2]) / CS_DT + 0.5);
    if (steps > CS_MAX_STEPS)
        steps = CS_MAX_STEPS;
    memcpy(full.q, CS_Q0, sizeof full.q);
    memcpy(multi.q, CS_Q0, sizeof multi.q);

    for (k = 0; k < steps; ++k) {
        double t0, t1, t2, t3, d;
        control(&full, k, tau_f);
        control(&multi, k, tau_m);

        t0 = now_ns();
        CS_PLANT(full.q, full.qd, tau_f, &pf);
        t1 = now_ns();
        if (k % CS_UPDATE_EVERY == 0) {           /* the 100 Hz part */
            CS_PLANT_CACHED_UPDATE(multi.q, &cache);
            ++updates;
        }
        t2 = now_ns();
        CS_PLANT_CACHED(&cache, multi.q, multi.qd, tau_m, &pm);  /* the 1 kHz part */
        t3 = now_ns();
        tf += t1 - t0;
        tu += t2 - t1;
        tm += t3 - t1;

        logbuf[k][0] = (double)k;
        logbuf[k][1] = k * CS_DT;
        for (i = 0; i < CS_NJ; ++i) {
            logbuf[k][2 + i] = full.tau_cmd[i];
            logbuf[k][2 + CS_NJ + i] = multi.tau_cmd[i];
            d = multi.tau_cmd[i] - full.tau_cmd[i];
            logbuf[k][2 + 2 * CS_NJ + i] = d;
            if (fabs(d) > maxdiff)
                maxdiff = fabs(d);
            sumsq += d * d;
        }
        logbuf[k][2 + 3 * CS_NJ] = t1 - t0;
        logbuf[k][3 + 3 * CS_NJ] = t3 - t1;
        logbuf[k][4 + 3 * CS_NJ] = (k % CS_UPDATE_EVERY == 0) ? 1.0 : 0.0;

        integrate(&full, pf.qdd);
        integrate(&multi, pm.qdd);
    }

    f = fopen(argv[1], "w");
    if (!f) {
        perror(argv[1]);
        return 1;
    }
    fprintf(f, "%s\n", CS_MULTIRATE_HEADER);
    for (k = 0; k < steps; ++k) {
        fprintf(f, "%ld", (long)logbuf[k][0]);
        for (i = 1; i < CS_COLS; ++i)
            fprintf(f, ",%.17g", logbuf[k][i]);
        fputc('\n', f);
    }
    if (fclose(f) != 0) {
        perror(argv[1]);
        return 1;
    }
    printf("{\"steps\": %ld, \"updates\": %ld, \"update_every\": %d, \"max_abs_tau_diff\": %.6e, "
           "\"rms_tau_diff\": %.6e, \"full_ns_per_cycle\": %.2f, \"multirate_ns_per_cycle\": %.2f, "
           "\"update_ns_per_update\": %.2f}\n",
           steps, updates, CS_UPDATE_EVERY, maxdiff, steps ? sqrt(sumsq / (double)(steps * CS_NJ)) : 0.0,
           steps ? tf / steps : 0.0, steps ? tm / steps : 0.0, updates ? tu / updates : 0.0);
    return 0;
}
