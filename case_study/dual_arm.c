/* case_study/dual_arm.c -- two Gen3 arms on a parked mobile base carry a box, in simulation.
 *
 * Plant: the synthesized closed-chain forward dynamics of the system (the box welded to both arms'
 * end effectors): qdd and the grasp wrenches, integrated at 1/DA_DT Hz with semi-implicit Euler
 * (qd += dt qdd; the arms' q += dt qd; the box's pose moves by the exponential of dt times its twist).
 * The grasp wrenches are the plant's force sensors.
 *
 * Controller, each period, from the synthesized solvers of the same system:
 *   box:      a = a_ref + Kd (v_ref - v) + Kp e (world axes; e: position and rotation-vector error),
 *             as its free flyer's qdd (spatial, body axes);
 *   arms:     each end effector must move as its handle: J qdd_arm = a_handle - (J' qd) (local
 *             Jacobian, fak at qdd = 0), qdd_arm its minimum-norm solution, the self-motion damped;
 *   torques:  the closed-chain inverse dynamics at that qdd: the box's wrench shared by the grasps
 *             (minimum norm) plus a squeeze along the handles' z axes (into the box), s = s_ref + Ki
 *             integral of (s_ref - s_measured);
 * and the grasps' drift (the handle-to-end-effector gap, fpk) is logged.
 *
 *   dual_arm_sim LOG.csv SUMMARY.json [DURATION_S]
 *
 * Everything model-dependent (function names, joint slices, output fields, gains, the trajectory)
 * comes from dual_arm_scenario.h, which case_study/dual_arm.py generates. No heap; the log is a
 * preallocated ring flushed between periods. */
#define _POSIX_C_SOURCE 199309L        /* clock_gettime: the per-period cost of each solver */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dyn2b/dense.h"
#include "dual_arm_scenario.h"
#include DA_PLANT_H
#include DA_ID_H
#include DA_FPK_H
#include DA_JAC_H
#include DA_FAK_H

#define NQ DA_NQ
#define NV DA_NV
#define ROW (4 + 7 + 6 + 3 + 2 * 6 + 2 * 7)   /* t, s_ref, s, gap; box pose, pose error; ref; wrenches; torques */
#define RING 1024

static double ring[RING][ROW];
static long ring_count = 0;

static int ring_flush(FILE *f)
{
    long k;
    int i;
    for (k = 0; k < ring_count; ++k) {
        fprintf(f, "%.17g", ring[k][0]);
        for (i = 1; i < ROW; ++i)
            fprintf(f, ",%.17g", ring[k][i]);
        fputc('\n', f);
    }
    ring_count = 0;
    return ferror(f) ? -1 : 0;
}

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e9 * (double)ts.tv_sec + (double)ts.tv_nsec;
}

/* R (row-major) of the unit quaternion [x, y, z, w] */
static void quat_to_R(const double *qt, double R[9])
{
    const double x = qt[0], y = qt[1], z = qt[2], w = qt[3];
    R[0] = 1 - 2 * (y * y + z * z); R[1] = 2 * (x * y - z * w);     R[2] = 2 * (x * z + y * w);
    R[3] = 2 * (x * y + z * w);     R[4] = 1 - 2 * (x * x + z * z); R[5] = 2 * (y * z - x * w);
    R[6] = 2 * (x * z - y * w);     R[7] = 2 * (y * z + x * w);     R[8] = 1 - 2 * (x * x + y * y);
}

/* qt <- qt * exp(w dt / 2), normalised: a body-axes rotation increment */
static void quat_step(double *qt, const double w[3], double dt)
{
    const double a = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * dt;
    const double s = a > 1e-12 ? sin(a / 2) / (a / dt) : dt / 2, c = cos(a / 2);
    const double d[4] = { s * w[0], s * w[1], s * w[2], c };
    const double x = qt[0], y = qt[1], z = qt[2], q0 = qt[3];
    double n;
    qt[0] = q0 * d[0] + x * d[3] + y * d[2] - z * d[1];
    qt[1] = q0 * d[1] - x * d[2] + y * d[3] + z * d[0];
    qt[2] = q0 * d[2] + x * d[1] - y * d[0] + z * d[3];
    qt[3] = q0 * d[3] - x * d[0] - y * d[1] - z * d[2];
    n = sqrt(qt[0] * qt[0] + qt[1] * qt[1] + qt[2] * qt[2] + qt[3] * qt[3]);
    qt[0] /= n; qt[1] /= n; qt[2] /= n; qt[3] /= n;
}

/* the rotation vector of R (row-major) */
static void rot_log(const double R[9], double v[3])
{
    const double c = 0.5 * (R[0] + R[4] + R[8] - 1.0);
    const double th = acos(c > 1.0 ? 1.0 : c < -1.0 ? -1.0 : c);
    const double k = th < 1e-9 ? 0.5 : th / (2.0 * sin(th));
    v[0] = k * (R[7] - R[5]);
    v[1] = k * (R[2] - R[6]);
    v[2] = k * (R[3] - R[1]);
}

static void mat3_mul(const double *A, const double *B, double *C, int At, int Bt)
{
    int i, j, k;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j) {
            C[3 * i + j] = 0.0;
            for (k = 0; k < 3; ++k)
                C[3 * i + j] += (At ? A[3 * k + i] : A[3 * i + k]) * (Bt ? B[3 * j + k] : B[3 * k + j]);
        }
}

static void mat3_vec(const double *A, const double *x, double *y, int At)
{
    int i, k;
    for (i = 0; i < 3; ++i) {
        y[i] = 0.0;
        for (k = 0; k < 3; ++k)
            y[i] += (At ? A[3 * k + i] : A[3 * i + k]) * x[k];
    }
}

static void cross(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* the reference: p = p0 + A s, yaw = Y s, s = (1 - cos(2 pi t / T)) / 2, and its rates */
static void reference(double t, double p[3], double v[3], double a[3], double *yaw, double *yawd, double *yawdd)
{
    const double w = 2.0 * 3.14159265358979323846 / DA_PERIOD_T;
    const double s = (1.0 - cos(w * t)) / 2.0, sd = w * sin(w * t) / 2.0, sdd = w * w * cos(w * t) / 2.0;
    int i;
    for (i = 0; i < 3; ++i) {
        p[i] = DA_BOX0[i] + DA_AMPLITUDE[i] * s;
        v[i] = DA_AMPLITUDE[i] * sd;
        a[i] = DA_AMPLITUDE[i] * sdd;
    }
    *yaw = DA_YAW * s;
    *yawd = DA_YAW * sd;
    *yawdd = DA_YAW * sdd;
}

/* qdd of one arm (7 joints at v0 .. v0 + 6): J qdd = b by minimum norm, plus (I - J^+ J) (-D qd) */
static int arm_qdd(const double *jac, int v0, const double b[6], const double *qd, double *qdd)
{
    double A[36], y[6], z[7], Jz[6];
    int i, j, k;
    for (i = 0; i < 6; ++i)
        for (j = 0; j < 6; ++j) {
            A[6 * i + j] = 0.0;
            for (k = 0; k < 7; ++k)
                A[6 * i + j] += jac[NV * i + v0 + k] * jac[NV * j + v0 + k];
        }
    for (k = 0; k < 7; ++k)
        z[k] = -DA_NULL_DAMPING * qd[v0 + k];
    for (i = 0; i < 6; ++i) {                   /* y = (J J^T)^-1 (b - J z) */
        Jz[i] = 0.0;
        for (k = 0; k < 7; ++k)
            Jz[i] += jac[NV * i + v0 + k] * z[k];
        y[i] = b[i] - Jz[i];
    }
    if (dyn2b_cholesky_solve(6, A, y) != 0)
        return -1;
    for (k = 0; k < 7; ++k) {
        qdd[v0 + k] = z[k];
        for (i = 0; i < 6; ++i)
            qdd[v0 + k] += jac[NV * i + v0 + k] * y[i];
    }
    return 0;
}

int main(int argc, char **argv)
{
    static double q[NQ], qd[NV], qdd[NV], tau[NV], zero[NV], row[ROW];
    static DA_PLANT_OUT plant;
    static DA_ID_OUT ctl;
    static DA_FPK_OUT fpk;
    static DA_JAC_OUT jac;
    static DA_FAK_OUT fak;
    double cost[6] = { 0 };                 /* ns: plant, id, fpk, jacobian, fak, the controller's period */
    double integral = 0.0, max_ep = 0.0, max_eo = 0.0, max_gap = 0.0, max_ds = 0.0, t0, t1, tc;
    long k, steps = DA_STEPS;
    int i;
    FILE *f;

    if (argc < 3) {
        fprintf(stderr, "usage: %s LOG.csv SUMMARY.json [DURATION_S]\n", argv[0]);
        return 2;
    }
    if (argc > 3)
        steps = (long)floor(atof(argv[3]) / DA_DT + 0.5);
    f = fopen(argv[1], "w");
    if (!f) {
        perror(argv[1]);
        return 1;
    }
    fprintf(f, "%s\n", DA_HEADER);
    memcpy(q, DA_Q0, sizeof q);

    for (k = 0; k < steps; ++k) {
        const double t = k * DA_DT;
        const double s_ref = t < DA_SQUEEZE_STEP_T ? DA_SQUEEZE0 : DA_SQUEEZE1;
        double R[9], Rr[9], E[9], pr[3], vr[3], ar[3], yaw, yawd, yawdd, ep[3], eo[3], vw[3], ww[3], aw[3],
               alw[3], t3[3], squeeze[6] = { 0 }, s_meas, gap = 0.0;
        const double *pb = q + DA_BOX_Q, *vl = qd + DA_BOX_V, *wl = qd + DA_BOX_V + 3;
        int side;

        /* ---- control: the box's desired acceleration (world axes), as its free flyer's qdd ---- */
        tc = now_ns();
        quat_to_R(q + DA_BOX_Q + 3, R);
        reference(t, pr, vr, ar, &yaw, &yawd, &yawdd);
        Rr[0] = cos(yaw); Rr[1] = -sin(yaw); Rr[2] = 0; Rr[3] = sin(yaw); Rr[4] = cos(yaw); Rr[5] = 0;
        Rr[6] = 0; Rr[7] = 0; Rr[8] = 1;
        mat3_mul(Rr, R, E, 0, 1);
        rot_log(E, eo);
        mat3_vec(R, vl, vw, 0);
        mat3_vec(R, wl, ww, 0);
        for (i = 0; i < 3; ++i) {
            ep[i] = pr[i] - pb[i];
            aw[i] = ar[i] + DA_KD * (vr[i] - vw[i]) + DA_KP * ep[i];
            alw[i] = (i == 2 ? yawdd : 0.0) + DA_KD * ((i == 2 ? yawd : 0.0) - ww[i]) + DA_KP * eo[i];
        }
        memset(qdd, 0, sizeof qdd);
        mat3_vec(R, aw, qdd + DA_BOX_V, 1);
        cross(wl, vl, t3);
        for (i = 0; i < 3; ++i)
            qdd[DA_BOX_V + i] -= t3[i];          /* spatial: d/dt of the body-axes velocity */
        mat3_vec(R, alw, qdd + DA_BOX_V + 3, 1);

        /* ---- the arms: each end effector moves as its handle (the box's acceleration moved there) ---- */
        t0 = now_ns();
        DA_FPK(q, &fpk);
        t1 = now_ns(); cost[2] += t1 - t0; t0 = t1;
        DA_JAC(q, &jac);
        t1 = now_ns(); cost[3] += t1 - t0; t0 = t1;
        DA_FAK(q, qd, zero, &fak);
        t1 = now_ns(); cost[4] += t1 - t0;
        for (side = 0; side < 2; ++side) {
            const double *Xw = side ? fpk.DA_POSE_RIGHT_EE : fpk.DA_POSE_LEFT_EE, *Xb = fpk.DA_POSE_BOX;
            const double *Xh = side ? fpk.DA_POSE_RIGHT_HANDLE : fpk.DA_POSE_LEFT_HANDLE;
            const double *a0 = side ? fak.DA_ACC_RIGHT : fak.DA_ACC_LEFT;
            const double *J = side ? jac.DA_JAC_RIGHT : jac.DA_JAC_LEFT;
            double Rwb[9], d[3], pwb[3], wb[3], ab[3], b[6], u[3];
            mat3_mul(Xw, Xb, Rwb, 1, 0);                             /* the box's pose in W */
            for (i = 0; i < 3; ++i)
                d[i] = Xb[9 + i] - Xw[9 + i];
            mat3_vec(Xw, d, pwb, 1);
            mat3_vec(Rwb, qdd + DA_BOX_V + 3, wb, 0);                /* angular, W axes */
            mat3_vec(Rwb, qdd + DA_BOX_V, ab, 0);
            cross(pwb, wb, u);                                       /* linear at W's origin */
            for (i = 0; i < 3; ++i) {                                /* Jacobian rows: [linear; angular] */
                b[i] = ab[i] + u[i] - a0[DA_ACC_LINEAR + i];
                b[3 + i] = wb[i] - a0[DA_ACC_ANGULAR + i];
            }
            if (arm_qdd(J, side ? DA_RIGHT_V : DA_LEFT_V, b, qd, qdd) != 0) {
                fprintf(stderr, "t = %g: %s arm singular\n", t, side ? "right" : "left");
                fclose(f);
                return 1;
            }
            for (i = 0; i < 3; ++i)
                d[i] = Xh[9 + i] - Xw[9 + i];
            gap = fmax(gap, sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
        }

        /* ---- torques: the closed chain's inverse dynamics, the squeeze regulated ---- */
        squeeze[DA_WRENCH_FORCE + 2] = s_ref + integral;
        t0 = now_ns();
        DA_ID(q, qd, qdd, squeeze, squeeze, &ctl);
        t1 = now_ns(); cost[1] += t1 - t0;
        memcpy(tau, ctl.tau, sizeof tau);
        for (i = 0; i < 6; ++i)
            tau[DA_BOX_V + i] = 0.0;                                  /* nothing drives the box */
        cost[5] += t1 - tc;

        /* ---- simulation back end: the plant's closed-chain forward dynamics ---- */
        t0 = now_ns();
        DA_PLANT(q, qd, tau, &plant);
        t1 = now_ns(); cost[0] += t1 - t0;
        s_meas = 0.5 * (plant.DA_WRENCH_LEFT[DA_WRENCH_FORCE + 2] + plant.DA_WRENCH_RIGHT[DA_WRENCH_FORCE + 2]);
        integral += DA_DT * DA_KI * (s_ref - s_meas);

        row[0] = t; row[1] = s_ref; row[2] = s_meas; row[3] = gap;
        for (i = 0; i < 7; ++i)
            row[4 + i] = q[DA_BOX_Q + i];
        for (i = 0; i < 3; ++i) {
            row[11 + i] = ep[i];
            row[14 + i] = eo[i];
            row[17 + i] = pr[i];
        }
        for (i = 0; i < 6; ++i) {
            row[20 + i] = plant.DA_WRENCH_LEFT[i];
            row[26 + i] = plant.DA_WRENCH_RIGHT[i];
        }
        for (i = 0; i < 7; ++i) {
            row[32 + i] = tau[DA_LEFT_V + i];
            row[39 + i] = tau[DA_RIGHT_V + i];
        }
        if (t > DA_SETTLE_T) {      /* after the squeeze has settled on its first set point */
            max_ep = fmax(max_ep, sqrt(ep[0] * ep[0] + ep[1] * ep[1] + ep[2] * ep[2]));
            max_eo = fmax(max_eo, sqrt(eo[0] * eo[0] + eo[1] * eo[1] + eo[2] * eo[2]));
            if (fabs(t - DA_SQUEEZE_STEP_T) > DA_SETTLE_T)
                max_ds = fmax(max_ds, fabs(s_ref - s_meas));
        }
        max_gap = fmax(max_gap, gap);
        memcpy(ring[ring_count++], row, sizeof row);

        for (i = 0; i < NV; ++i)
            qd[i] += DA_DT * plant.qdd[i];
        for (i = 0; i < 7; ++i) {            /* the arms' joints are revolute: one coordinate each */
            q[DA_LEFT_Q + i] += DA_DT * qd[DA_LEFT_V + i];
            q[DA_RIGHT_Q + i] += DA_DT * qd[DA_RIGHT_V + i];
        }
        {
            double dp[3];
            quat_to_R(q + DA_BOX_Q + 3, R);
            mat3_vec(R, qd + DA_BOX_V, dp, 0);
            for (i = 0; i < 3; ++i)
                q[DA_BOX_Q + i] += DA_DT * dp[i];
            quat_step(q + DA_BOX_Q + 3, qd + DA_BOX_V + 3, DA_DT);
        }
        if (!isfinite(q[DA_BOX_Q])) {
            fprintf(stderr, "t = %g: the simulation diverged\n", t);
            fclose(f);
            return 1;
        }
        if (ring_count == RING && ring_flush(f) != 0)
            break;
    }
    if (ring_flush(f) != 0 || fclose(f) != 0) {
        perror(argv[1]);
        return 1;
    }
    f = fopen(argv[2], "w");
    if (!f) {
        perror(argv[2]);
        return 1;
    }
    fprintf(f, "{\n \"steps\": %ld,\n \"period_s\": %.17g,\n", steps, DA_DT);
    fprintf(f, " \"max_position_error_m\": %.17g,\n \"max_orientation_error_rad\": %.17g,\n", max_ep, max_eo);
    fprintf(f, " \"max_squeeze_error_n\": %.17g,\n \"max_grasp_gap_m\": %.17g,\n", max_ds, max_gap);
    fprintf(f, " \"ns_per_period\": {\"plant_forward_dynamics\": %.1f, \"controller_inverse_dynamics\": %.1f, "
               "\"controller_fpk\": %.1f, \"controller_jacobian\": %.1f, \"controller_fak\": %.1f, "
               "\"controller_total\": %.1f}\n}\n",
            cost[0] / steps, cost[1] / steps, cost[2] / steps, cost[3] / steps, cost[4] / steps, cost[5] / steps);
    return fclose(f) != 0;
}
