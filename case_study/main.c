/* case_study/main.c -- the seed paper's case study: a Kinova Gen3 under a damping controller, on a
 * simulated robot.
 *
 * Robot interface with a simulation back end: the plant is the generated forward dynamics (ABA) of the
 * same robot, integrated at 1/CS_DT Hz with semi-implicit Euler (qd += dt qdd; q += dt qd). Each period
 * the interface reads q, qd from the plant, runs the generated control step (RNEA with the damping
 * controller's external wrench and the logger spliced in), writes its torques to the plant and adds the
 * scripted disturbance (a push on the end effector, J^T f through the generated disturbance solver).
 *
 * Logging: the control step's logger writes its record into the step's output; the interface copies it
 * into a preallocated ring buffer (static, no heap, no I/O). The ring is flushed to CSV between control
 * steps when full and at the end -- never inside a step.
 *
 *   case_study_sim LOG.csv [DURATION_S]
 *
 * Everything model-dependent (function names, parameters, columns) comes from scenario.h, which
 * case_study/run.py generates from the models in models/case-study/ and the synthesized IR. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"
#include CS_CONTROL_H
#include CS_PLANT_H
#include CS_DIST_H

/* One logged row: the interface's columns (step, t, push force along z, q, qd), then the logger's record. */
#define CS_ROW (3 + 2 * CS_NJ + CS_LOG_WIDTH)

static double ring[CS_RING][CS_ROW];   /* preallocated ring buffer */
static long ring_head = 0, ring_count = 0;

static void ring_push(const double *row)
{
    memcpy(ring[(ring_head + ring_count) % CS_RING], row, sizeof(double) * CS_ROW);
    if (ring_count < CS_RING)
        ++ring_count;
    else
        ring_head = (ring_head + 1) % CS_RING;   /* never reached: flushed before it fills */
}

static int ring_flush(FILE *f)
{
    long k;
    int i;
    for (k = 0; k < ring_count; ++k) {
        const double *row = ring[(ring_head + k) % CS_RING];
        fprintf(f, "%ld", (long)row[0]);
        for (i = 1; i < CS_ROW; ++i)
            fprintf(f, ",%.17g", row[i]);
        fputc('\n', f);
    }
    ring_head = 0;
    ring_count = 0;
    return ferror(f) ? -1 : 0;
}

int main(int argc, char **argv)
{
    static const double zero[CS_NJ] = { 0 };
    double q[CS_NJ], qd[CS_NJ], qdd_ref[CS_NJ], tau[CS_NJ], row[CS_ROW];
    CS_CONTROL_OUT ctl;
    CS_PLANT_OUT plant;
    CS_DIST_OUT dist;
    long k, steps = CS_STEPS;
    int i, j;
    FILE *f;

    if (argc < 2) {
        fprintf(stderr, "usage: %s LOG.csv [DURATION_S]\n", argv[0]);
        return 2;
    }
    if (argc > 2)
        steps = (long)floor(atof(argv[2]) / CS_DT + 0.5);
    f = fopen(argv[1], "w");
    if (!f) {
        perror(argv[1]);
        return 1;
    }
    fprintf(f, "%s\n", CS_HEADER);
    memcpy(q, CS_Q0, sizeof q);
    memset(qd, 0, sizeof qd);

    for (k = 0; k < steps; ++k) {
        const double t = k * CS_DT;
        const int pushing = k >= CS_PUSH_START_STEP && k < CS_PUSH_END_STEP;
        double fpush[6] = { 0 };

        /* ---- control step: read the robot, compute, log into the record (no I/O, no heap) ---- */
        for (i = 0; i < CS_NJ; ++i)
            qdd_ref[i] = -CS_JOINT_DAMPING * qd[i];      /* joint damping through RNEA's mass matrix */
        CS_CONTROL(q, qd, qdd_ref, &ctl);
        row[0] = (double)k;
        row[1] = t;
        row[2] = pushing ? CS_PUSH_FORCE[2] : 0.0;
        for (i = 0; i < CS_NJ; ++i) {
            row[3 + i] = q[i];
            row[3 + CS_NJ + i] = qd[i];
        }
        memcpy(row + 3 + 2 * CS_NJ, ctl.CS_LOG_FIELD, sizeof(double) * CS_LOG_WIDTH);
        ring_push(row);

        /* ---- simulation back end: the environment's push, the plant's forward dynamics ---- */
        memcpy(tau, ctl.tau, sizeof tau);
        if (pushing) {
            /* the push in the end effector's axes (force through its origin): f = R^T f_world */
            for (i = 0; i < 3; ++i)
                for (j = 0; j < 3; ++j)
                    fpush[i] += ctl.CS_POSE_FIELD[3 * j + i] * CS_PUSH_FORCE[j];
            CS_DIST(q, zero, zero, fpush, &dist);      /* = -J^T f (RNEA without gravity, at rest) */
            for (i = 0; i < CS_NJ; ++i)
                tau[i] -= dist.tau[i];
        }
        CS_PLANT(q, qd, tau, &plant);
        for (i = 0; i < CS_NJ; ++i) {
            qd[i] += CS_DT * plant.qdd[i];
            q[i] += CS_DT * qd[i];
        }

        /* ---- between steps: flush the ring when full ---- */
        if (ring_count == CS_RING && ring_flush(f) != 0)
            break;
    }
    if (ring_flush(f) != 0 || fclose(f) != 0) {
        perror(argv[1]);
        return 1;
    }
    return 0;
}
