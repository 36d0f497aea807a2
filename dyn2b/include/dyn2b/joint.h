/* dyn2b/joint.h -- one-DoF revolute / prismatic joints: joint poses, fused
 * "parent pose o joint pose" (the FPK hot path), joint twists, velocity-
 * product (bias) accelerations and projection of wrenches onto the joint.
 * `axis` is a unit 3-vector in the joint's frames (not re-normalised);
 * _x/_y/_z variants are the same maps for axis = e_x/e_y/e_z. */
#ifndef DYN2B_JOINT_H
#define DYN2B_JOINT_H

#include "common.h"
#include "trig.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- joint poses -------------------------------------------------------- */

/* Revolute joints come in two forms: *_revolute*(..., q, ...) and
 * *_revolute_cs*(..., c, s, ...) with c = cos q, s = sin q already known
 * (generated solvers compute all of them up front with dyn2b_sincos_n, which
 * pairs the angles on SSE2). */

/* Rodrigues: R = c 1 + s [a]x + (1-c) a a^T,  p = 0 */
DYN2B_HOT_INLINE void dyn2b_revolute_cs_pose(const double axis[3], double c,
                                             double s, double X[12])
{
    const double t = 1.0 - c;
    const double x = axis[0], y = axis[1], z = axis[2];
    X[0] = c + t * x * x;     X[1] = t * x * y - s * z; X[2] = t * x * z + s * y;
    X[3] = t * x * y + s * z; X[4] = c + t * y * y;     X[5] = t * y * z - s * x;
    X[6] = t * x * z - s * y; X[7] = t * y * z + s * x; X[8] = c + t * z * z;
    X[9] = X[10] = X[11] = 0.0;
}

DYN2B_HOT_INLINE void dyn2b_revolute_cs_pose_x(double c, double s, double X[12])
{
    X[0] = 1.0; X[1] = 0.0; X[2] = 0.0;
    X[3] = 0.0; X[4] = c;   X[5] = -s;
    X[6] = 0.0; X[7] = s;   X[8] = c;
    X[9] = X[10] = X[11] = 0.0;
}

DYN2B_HOT_INLINE void dyn2b_revolute_cs_pose_y(double c, double s, double X[12])
{
    X[0] = c;   X[1] = 0.0; X[2] = s;
    X[3] = 0.0; X[4] = 1.0; X[5] = 0.0;
    X[6] = -s;  X[7] = 0.0; X[8] = c;
    X[9] = X[10] = X[11] = 0.0;
}

DYN2B_HOT_INLINE void dyn2b_revolute_cs_pose_z(double c, double s, double X[12])
{
    X[0] = c;   X[1] = -s;  X[2] = 0.0;
    X[3] = s;   X[4] = c;   X[5] = 0.0;
    X[6] = 0.0; X[7] = 0.0; X[8] = 1.0;
    X[9] = X[10] = X[11] = 0.0;
}

DYN2B_HOT_INLINE void dyn2b_revolute_pose(const double axis[3], double q,
                                          double X[12])
{
    double c, s;
    dyn2b_sincos(q, &s, &c);
    dyn2b_revolute_cs_pose(axis, c, s, X);
}

#define DYN2B_REVOLUTE_POSE_AXIS(k)                                        \
    DYN2B_HOT_INLINE void dyn2b_revolute_pose_##k(double q, double X[12])  \
    {                                                                      \
        double c, s;                                                       \
        dyn2b_sincos(q, &s, &c);                                           \
        dyn2b_revolute_cs_pose_##k(c, s, X);                               \
    }
DYN2B_REVOLUTE_POSE_AXIS(x)
DYN2B_REVOLUTE_POSE_AXIS(y)
DYN2B_REVOLUTE_POSE_AXIS(z)
#undef DYN2B_REVOLUTE_POSE_AXIS

/* R = 1, p = q axis */
DYN2B_INLINE void dyn2b_prismatic_pose(const double axis[3], double q,
                                       double X[12])
{
    int i;
    for (i = 0; i < 9; ++i)
        X[i] = 0.0;
    X[0] = X[4] = X[8] = 1.0;
    X[9] = q * axis[0];
    X[10] = q * axis[1];
    X[11] = q * axis[2];
}

DYN2B_INLINE void dyn2b_prismatic_pose_x(double q, double X[12])
{
    const double e[3] = {1.0, 0.0, 0.0};
    dyn2b_prismatic_pose(e, q, X);
}

DYN2B_INLINE void dyn2b_prismatic_pose_y(double q, double X[12])
{
    const double e[3] = {0.0, 1.0, 0.0};
    dyn2b_prismatic_pose(e, q, X);
}

DYN2B_INLINE void dyn2b_prismatic_pose_z(double q, double X[12])
{
    const double e[3] = {0.0, 0.0, 1.0};
    dyn2b_prismatic_pose(e, q, X);
}

/* ---- fused A o joint(q) ------------------------------------------------- */

/* All pose_compose_revolute* / pose_compose_prismatic* allow C == A
 * (in-place "X = X o joint(q)"), unlike dyn2b_pose_compose. */

/* C = A o rev(axis, q):  R = Ra Rj,  p = pa (joint pose has p = 0) */
DYN2B_HOT_INLINE void dyn2b_pose_compose_revolute_cs(const double A[12],
                                                     const double axis[3],
                                                     double c, double s,
                                                     double C[12])
{
    double J[12], R[9];
    int i;
    dyn2b_revolute_cs_pose(axis, c, s, J);
    dyn2b_m3_mul(A, J, R); /* via R so that C may alias A */
    for (i = 0; i < 9; ++i)
        C[i] = R[i];
    C[9] = A[9];
    C[10] = A[10];
    C[11] = A[11];
}

/* A rotation about e_k leaves column k of Ra untouched and mixes the other
 * two (u, v) = (k+1, k+2) mod 3, so each fast path is 12 multiplies instead
 * of 27. */
#define DYN2B_POSE_COMPOSE_REVOLUTE_AXIS(name, k, u, v)                    \
    DYN2B_HOT_INLINE void name(const double A[12], double c, double s,     \
                               double C[12])                               \
    {                                                                      \
        int i;                                                             \
        for (i = 0; i < 3; ++i) {                                          \
            const double au = A[3 * i + (u)], av = A[3 * i + (v)];         \
            C[3 * i + (k)] = A[3 * i + (k)];                               \
            C[3 * i + (u)] = c * au + s * av;                              \
            C[3 * i + (v)] = c * av - s * au;                              \
        }                                                                  \
        C[9] = A[9];                                                       \
        C[10] = A[10];                                                     \
        C[11] = A[11];                                                     \
    }
DYN2B_POSE_COMPOSE_REVOLUTE_AXIS(dyn2b_pose_compose_revolute_cs_x, 0, 1, 2)
DYN2B_POSE_COMPOSE_REVOLUTE_AXIS(dyn2b_pose_compose_revolute_cs_y, 1, 2, 0)
DYN2B_POSE_COMPOSE_REVOLUTE_AXIS(dyn2b_pose_compose_revolute_cs_z, 2, 0, 1)
#undef DYN2B_POSE_COMPOSE_REVOLUTE_AXIS

DYN2B_HOT_INLINE void dyn2b_pose_compose_revolute(const double A[12],
                                                  const double axis[3], double q,
                                                  double C[12])
{
    double c, s;
    dyn2b_sincos(q, &s, &c);
    dyn2b_pose_compose_revolute_cs(A, axis, c, s, C);
}

#define DYN2B_POSE_COMPOSE_REVOLUTE_Q(k)                                   \
    DYN2B_HOT_INLINE void dyn2b_pose_compose_revolute_##k(const double A[12], \
                                                          double q,        \
                                                          double C[12])    \
    {                                                                      \
        double c, s;                                                       \
        dyn2b_sincos(q, &s, &c);                                           \
        dyn2b_pose_compose_revolute_cs_##k(A, c, s, C);                    \
    }
DYN2B_POSE_COMPOSE_REVOLUTE_Q(x)
DYN2B_POSE_COMPOSE_REVOLUTE_Q(y)
DYN2B_POSE_COMPOSE_REVOLUTE_Q(z)
#undef DYN2B_POSE_COMPOSE_REVOLUTE_Q

/* C = A o pri(axis, q):  R = Ra,  p = pa + q Ra axis */
DYN2B_INLINE void dyn2b_pose_compose_prismatic(const double A[12],
                                               const double axis[3], double q,
                                               double C[12])
{
    int i;
    for (i = 0; i < 9; ++i)
        C[i] = A[i];
    for (i = 0; i < 3; ++i)
        C[9 + i] = A[9 + i] + q * (A[3 * i] * axis[0] + A[3 * i + 1] * axis[1]
                                   + A[3 * i + 2] * axis[2]);
}

/* p = pa + q * (column k of Ra) */
DYN2B_INLINE void dyn2b_pose_compose_prismatic_x(const double A[12], double q,
                                                 double C[12])
{
    int i;
    for (i = 0; i < 9; ++i)
        C[i] = A[i];
    for (i = 0; i < 3; ++i)
        C[9 + i] = A[9 + i] + q * A[3 * i];
}

DYN2B_INLINE void dyn2b_pose_compose_prismatic_y(const double A[12], double q,
                                                 double C[12])
{
    int i;
    for (i = 0; i < 9; ++i)
        C[i] = A[i];
    for (i = 0; i < 3; ++i)
        C[9 + i] = A[9 + i] + q * A[3 * i + 1];
}

DYN2B_INLINE void dyn2b_pose_compose_prismatic_z(const double A[12], double q,
                                                 double C[12])
{
    int i;
    for (i = 0; i < 9; ++i)
        C[i] = A[i];
    for (i = 0; i < 3; ++i)
        C[9 + i] = A[9 + i] + q * A[3 * i + 2];
}

/* ---- joint twists: t += S qd ------------------------------------------- */

DYN2B_INLINE void dyn2b_twist_add_revolute(const double axis[3], double qd,
                                           double t[6])
{
    t[0] += axis[0] * qd;
    t[1] += axis[1] * qd;
    t[2] += axis[2] * qd;
}

DYN2B_INLINE void dyn2b_twist_add_revolute_x(double qd, double t[6]) { t[0] += qd; }
DYN2B_INLINE void dyn2b_twist_add_revolute_y(double qd, double t[6]) { t[1] += qd; }
DYN2B_INLINE void dyn2b_twist_add_revolute_z(double qd, double t[6]) { t[2] += qd; }

DYN2B_INLINE void dyn2b_twist_add_prismatic(const double axis[3], double qd,
                                            double t[6])
{
    t[3] += axis[0] * qd;
    t[4] += axis[1] * qd;
    t[5] += axis[2] * qd;
}

DYN2B_INLINE void dyn2b_twist_add_prismatic_x(double qd, double t[6]) { t[3] += qd; }
DYN2B_INLINE void dyn2b_twist_add_prismatic_y(double qd, double t[6]) { t[4] += qd; }
DYN2B_INLINE void dyn2b_twist_add_prismatic_z(double qd, double t[6]) { t[5] += qd; }

/* ---- velocity-product acceleration: a += v xm (S qd) -------------------- */
/* v is the body twist (including this joint's contribution -- the cross
 * product with S qd kills the joint's own part anyway).
 * revolute S = [axis; 0]:  a += qd [w x axis; v_l x axis] */
DYN2B_INLINE void dyn2b_acc_add_joint_bias_revolute(const double v[6],
                                                    const double axis[3],
                                                    double qd, double a[6])
{
    double t[3];
    dyn2b_v3_cross(v, axis, t);
    a[0] += qd * t[0];
    a[1] += qd * t[1];
    a[2] += qd * t[2];
    dyn2b_v3_cross(v + 3, axis, t);
    a[3] += qd * t[0];
    a[4] += qd * t[1];
    a[5] += qd * t[2];
}

/* u x e_x = (0, u_z, -u_y) */
DYN2B_INLINE void dyn2b_acc_add_joint_bias_revolute_x(const double v[6],
                                                      double qd, double a[6])
{
    a[1] += qd * v[2];
    a[2] -= qd * v[1];
    a[4] += qd * v[5];
    a[5] -= qd * v[4];
}

/* u x e_y = (-u_z, 0, u_x) */
DYN2B_INLINE void dyn2b_acc_add_joint_bias_revolute_y(const double v[6],
                                                      double qd, double a[6])
{
    a[0] -= qd * v[2];
    a[2] += qd * v[0];
    a[3] -= qd * v[5];
    a[5] += qd * v[3];
}

/* u x e_z = (u_y, -u_x, 0) */
DYN2B_INLINE void dyn2b_acc_add_joint_bias_revolute_z(const double v[6],
                                                      double qd, double a[6])
{
    a[0] += qd * v[1];
    a[1] -= qd * v[0];
    a[3] += qd * v[4];
    a[4] -= qd * v[3];
}

/* prismatic S = [0; axis]:  a += qd [0; w x axis] */
DYN2B_INLINE void dyn2b_acc_add_joint_bias_prismatic(const double v[6],
                                                     const double axis[3],
                                                     double qd, double a[6])
{
    double t[3];
    dyn2b_v3_cross(v, axis, t);
    a[3] += qd * t[0];
    a[4] += qd * t[1];
    a[5] += qd * t[2];
}

DYN2B_INLINE void dyn2b_acc_add_joint_bias_prismatic_x(const double v[6],
                                                       double qd, double a[6])
{
    a[4] += qd * v[2];
    a[5] -= qd * v[1];
}

DYN2B_INLINE void dyn2b_acc_add_joint_bias_prismatic_y(const double v[6],
                                                       double qd, double a[6])
{
    a[3] -= qd * v[2];
    a[5] += qd * v[0];
}

DYN2B_INLINE void dyn2b_acc_add_joint_bias_prismatic_z(const double v[6],
                                                       double qd, double a[6])
{
    a[3] += qd * v[1];
    a[4] -= qd * v[0];
}

/* ---- joint force: tau = S^T f ------------------------------------------ */

DYN2B_INLINE double dyn2b_joint_torque_revolute(const double axis[3],
                                                const double f[6])
{
    return axis[0] * f[0] + axis[1] * f[1] + axis[2] * f[2];
}

DYN2B_INLINE double dyn2b_joint_torque_revolute_x(const double f[6]) { return f[0]; }
DYN2B_INLINE double dyn2b_joint_torque_revolute_y(const double f[6]) { return f[1]; }
DYN2B_INLINE double dyn2b_joint_torque_revolute_z(const double f[6]) { return f[2]; }

DYN2B_INLINE double dyn2b_joint_torque_prismatic(const double axis[3],
                                                 const double f[6])
{
    return axis[0] * f[3] + axis[1] * f[4] + axis[2] * f[5];
}

DYN2B_INLINE double dyn2b_joint_torque_prismatic_x(const double f[6]) { return f[3]; }
DYN2B_INLINE double dyn2b_joint_torque_prismatic_y(const double f[6]) { return f[4]; }
DYN2B_INLINE double dyn2b_joint_torque_prismatic_z(const double f[6]) { return f[5]; }

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_JOINT_H */
