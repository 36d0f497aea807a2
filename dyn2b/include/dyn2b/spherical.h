/* dyn2b/spherical.h -- the spherical (ball) joint: three rotational DoF,
 * motion subspace S = [I3; 0] (screws are [angular; linear]), configuration
 * a unit quaternion. It is the rotational half of the free flyer (free.h).
 *
 * Joint-space layout: Pinocchio's JointModelSpherical, so vectors pass
 * between the two unchanged:
 *   q[4]   = [qx, qy, qz, qw]  orientation of the child frame w.r.t. the
 *            parent frame (Hamilton, scalar last; the origins coincide);
 *   v[3]   = angular velocity (rad/s) of the child relative to the parent,
 *            in child-frame axes (qdd alike, rad/s^2);
 *   tau[3] = torque (N m) on the child, in child-frame axes.
 * A quaternion that is not of unit length is normalised (as free.h). */
#ifndef DYN2B_SPHERICAL_H
#define DYN2B_SPHERICAL_H

#include "common.h"
#include "screw.h"
#include "free.h"
#include "aba.h"

#ifdef __cplusplus
extern "C" {
#endif

/* X = pose of the child frame w.r.t. the parent: R(quat), p = 0. */
DYN2B_INLINE void dyn2b_spherical_pose(const double q[4], double X[12])
{
    dyn2b_quat_to_rot(q, X);
    X[9] = 0.0;
    X[10] = 0.0;
    X[11] = 0.0;
}

/* C = A o spherical(q); C may alias A (the position is A's). */
DYN2B_INLINE void dyn2b_pose_compose_spherical(const double A[12],
                                               const double q[4],
                                               double C[12])
{
    double J[9], R[9];
    int i;
    dyn2b_quat_to_rot(q, J);
    dyn2b_m3_mul(A, J, R);
    for (i = 0; i < 9; ++i)
        C[i] = R[i];
    C[9] = A[9];
    C[10] = A[10];
    C[11] = A[11];
}

/* t += S w: the angular half. */
DYN2B_INLINE void dyn2b_twist_add_spherical(const double w[3], double t[6])
{
    t[0] += w[0]; t[1] += w[1]; t[2] += w[2];
}

/* a += t xm (S w) = [t_ang x w; t_lin x w]. */
DYN2B_INLINE void dyn2b_acc_add_joint_bias_spherical(const double t[6],
                                                     const double w[3],
                                                     double a[6])
{
    double c[3];
    dyn2b_v3_cross(t, w, c);
    a[0] += c[0]; a[1] += c[1]; a[2] += c[2];
    dyn2b_v3_cross(t + 3, w, c);
    a[3] += c[0]; a[4] += c[1]; a[5] += c[2];
}

/* tau = S^T f: the torque of the wrench f = [torque; force]. */
DYN2B_INLINE void dyn2b_joint_torque_spherical(const double f[6],
                                               double tau[3])
{
    tau[0] = f[0]; tau[1] = f[1]; tau[2] = f[2];
}

/* ---- articulated-body algorithm, S = [I3; 0] -----------------------------
 * U = IA S: IA's first three columns (stored column after column, U[6 k + i]
 * = IA[i][k]); D = S^T U: IA's top-left 3x3 block, Dinv its inverse
 * (row-major, by cofactors); u = tau - S^T pA. A singular D (a massless
 * subtree) gives inf/NaN. */
DYN2B_INLINE void dyn2b_aba_project_spherical(const double IA[36],
                                              const double pA[6],
                                              const double tau[3],
                                              double U[18], double Dinv[9],
                                              double u[3])
{
    const double a = IA[0], b = IA[1], c = IA[2];
    const double d = IA[7], e = IA[8], f = IA[14];   /* D symmetric: [a b c; b d e; c e f] */
    const double A = d * f - e * e, B = c * e - b * f, C = b * e - c * d;
    const double inv = 1.0 / (a * A + b * B + c * C);
    int i, k;
    for (k = 0; k < 3; ++k)
        for (i = 0; i < 6; ++i)
            U[6 * k + i] = IA[6 * i + k];
    Dinv[0] = A * inv;
    Dinv[1] = Dinv[3] = B * inv;
    Dinv[2] = Dinv[6] = C * inv;
    Dinv[4] = (a * f - c * c) * inv;
    Dinv[5] = Dinv[7] = (b * c - a * e) * inv;
    Dinv[8] = (a * d - b * b) * inv;
    u[0] = tau[0] - pA[0]; u[1] = tau[1] - pA[1]; u[2] = tau[2] - pA[2];
}

/* IA_parent += X* (IA - U Dinv U^T) X^-1;
 * pA_parent += X* (pA + Ia c + U Dinv u). */
DYN2B_INLINE void dyn2b_aba_to_parent_spherical(const double X[12],
                                                const double IA[36],
                                                const double pA[6],
                                                const double c[6],
                                                const double U[18],
                                                const double Dinv[9],
                                                const double u[3],
                                                double IA_parent[36],
                                                double pA_parent[6])
{
    double W[18], Ia[36], Us[6];
    int i, j, k;
    for (k = 0; k < 3; ++k)            /* W = U Dinv (columns) */
        for (i = 0; i < 6; ++i)
            W[6 * k + i] = U[i] * Dinv[k] + U[6 + i] * Dinv[3 + k] + U[12 + i] * Dinv[6 + k];
    for (i = 0; i < 6; ++i)
        for (j = 0; j < 6; ++j)
            Ia[6 * i + j] = IA[6 * i + j] - (W[i] * U[j] + W[6 + i] * U[6 + j] + W[12 + i] * U[12 + j]);
    dyn2b_abi_to_parent_acc(X, Ia, IA_parent);
    for (i = 0; i < 6; ++i)
        Us[i] = W[i] * u[0] + W[6 + i] * u[1] + W[12 + i] * u[2];
    dyn2b_aba_bias_to_parent(X, pA, Ia, c, Us, 1.0, pA_parent);
}

/* r = u - U^T x: a 3-vector of joint forces less what the three columns of U take along x */
DYN2B_INLINE void dyn2b_u_minus_ut_spherical(const double u[3], const double U[18], const double x[6],
                                             double r[3])
{
    int k;
    for (k = 0; k < 3; ++k)
        r[k] = u[k] - dyn2b_screw_dot(U + 6 * k, x);
}

/* a = X^-1 a_parent + c; qdd = Dinv (u - U^T a); a += S qdd. */
DYN2B_INLINE void dyn2b_aba_accel_spherical(const double X[12],
                                            const double a_parent[6],
                                            const double c[6],
                                            const double U[18],
                                            const double Dinv[9],
                                            const double u[3], double a[6],
                                            double qdd[3])
{
    double r[3];
    int k;
    dyn2b_aba_accel_from_parent(X, a_parent, c, a);
    dyn2b_u_minus_ut_spherical(u, U, a, r);
    for (k = 0; k < 3; ++k)
        qdd[k] = Dinv[3 * k] * r[0] + Dinv[3 * k + 1] * r[1] + Dinv[3 * k + 2] * r[2];
    a[0] += qdd[0]; a[1] += qdd[1]; a[2] += qdd[2];
}

/* ---- hybrid dynamics (rules/drivers.lp) at a spherical joint -------------
 * A driver's sd = S^T d, ut and uc are 3-vectors; U = IA S its three columns
 * and Dinv = (S^T IA S)^-1 as above. */

/* out = a (3) */
DYN2B_INLINE void dyn2b_v3_copy(const double a[3], double out[3])
{
    out[0] = a[0]; out[1] = a[1]; out[2] = a[2];
}

/* x^T Dinv y */
DYN2B_INLINE double dyn2b_dinv3_form(const double Dinv[9], const double x[3], const double y[3])
{
    double t[3];
    dyn2b_m3_mul_v(Dinv, y, t);
    return dyn2b_v3_dot(x, t);
}

/* A driver's force at the parent: X* (d - U Dinv sd) */
DYN2B_INLINE void dyn2b_driver_to_parent_spherical(const double X[12], const double d[6],
                                                   const double sd[3], const double U[18],
                                                   const double Dinv[9], double out[6])
{
    double m[3], t[6];
    int i;
    dyn2b_m3_mul_v(Dinv, sd, m);
    for (i = 0; i < 6; ++i)
        t[i] = d[i] - (U[i] * m[0] + U[6 + i] * m[1] + U[12 + i] * m[2]);
    dyn2b_wrench_to_parent(X, t, out);
}

/* The acceleration energy of a driver's force d at the segment:
 * d . c + sd^T Dinv (ut - U^T c) */
DYN2B_INLINE double dyn2b_constraint_energy_spherical(const double d[6], const double sd[3],
                                                      const double c[6], const double U[18],
                                                      const double Dinv[9], const double ut[3])
{
    double r[3];
    dyn2b_u_minus_ut_spherical(ut, U, c, r);
    return dyn2b_screw_dot(d, c) + dyn2b_dinv3_form(Dinv, sd, r);
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_SPHERICAL_H */
