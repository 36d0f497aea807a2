/* dyn2b/free.h -- the free-flyer joint (a floating base): six DoF, motion
 * subspace the identity, configuration a pose.
 *
 * Joint-space layout: Pinocchio's JointModelFreeFlyer, so vectors pass
 * between the two unchanged:
 *   q[7]   = [x, y, z, qx, qy, qz, qw]  position of the child frame's origin
 *            in the parent frame (m), then the unit quaternion of its
 *            orientation (Hamilton, scalar last);
 *   v[6]   = [linear (m/s); angular (rad/s)] velocity of the child frame
 *            relative to the parent, in child-frame axes (qdd alike);
 *   tau[6] = [force (N); torque (N m)] in child-frame axes.
 * dyn2b screws are [angular; linear]: the kernels swap the halves.
 *
 * A quaternion that is not of unit length is normalised (R is computed from
 * q/|q| without a square root); a zero quaternion gives NaN. */
#ifndef DYN2B_FREE_H
#define DYN2B_FREE_H

#include "common.h"
#include "screw.h"

#ifdef __cplusplus
extern "C" {
#endif

/* R of the unit quaternion q/|q|, q = (x, y, z, w); R row-major. */
DYN2B_INLINE void dyn2b_quat_to_rot(const double q[4], double R[9])
{
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    const double s = 2.0 / (x * x + y * y + z * z + w * w);
    const double xs = x * s, ys = y * s, zs = z * s;
    const double wx = w * xs, wy = w * ys, wz = w * zs;
    const double xx = x * xs, xy = x * ys, xz = x * zs;
    const double yy = y * ys, yz = y * zs, zz = z * zs;
    R[0] = 1.0 - (yy + zz); R[1] = xy - wz;         R[2] = xz + wy;
    R[3] = xy + wz;         R[4] = 1.0 - (xx + zz); R[5] = yz - wx;
    R[6] = xz - wy;         R[7] = yz + wx;         R[8] = 1.0 - (xx + yy);
}

/* X = pose of the child frame w.r.t. the parent: R(quat), p = q[0..2]. */
DYN2B_INLINE void dyn2b_free_pose(const double q[7], double X[12])
{
    dyn2b_quat_to_rot(q + 3, X);
    X[9] = q[0];
    X[10] = q[1];
    X[11] = q[2];
}

/* C = A o free(q); C may alias A. */
DYN2B_INLINE void dyn2b_pose_compose_free(const double A[12], const double q[7],
                                          double C[12])
{
    double J[12], R[9], p[3];
    int i;
    dyn2b_free_pose(q, J);
    dyn2b_m3_mul(A, J, R);
    dyn2b_m3_mul_v(A, J + 9, p);
    for (i = 0; i < 9; ++i)
        C[i] = R[i];
    C[9] = A[9] + p[0];
    C[10] = A[10] + p[1];
    C[11] = A[11] + p[2];
}

/* t += S v with S the identity up to the order of the halves. */
DYN2B_INLINE void dyn2b_twist_add_free(const double v[6], double t[6])
{
    t[0] += v[3]; t[1] += v[4]; t[2] += v[5];
    t[3] += v[0]; t[4] += v[1]; t[5] += v[2];
}

/* a += t xm (S v): the velocity-product term of a free joint (zero when t is
 * the joint's own twist, as for a floating base on a fixed world). */
DYN2B_INLINE void dyn2b_acc_add_joint_bias_free(const double t[6],
                                                const double v[6], double a[6])
{
    const double w[3] = {v[3], v[4], v[5]}, l[3] = {v[0], v[1], v[2]};
    double c[3];
    dyn2b_v3_cross(t, w, c);
    a[0] += c[0]; a[1] += c[1]; a[2] += c[2];
    dyn2b_v3_cross(t, l, c);
    a[3] += c[0]; a[4] += c[1]; a[5] += c[2];
    dyn2b_v3_cross(t + 3, w, c);
    a[3] += c[0]; a[4] += c[1]; a[5] += c[2];
}

/* tau = S^T f: [force; torque] of the wrench f = [torque; force]. */
DYN2B_INLINE void dyn2b_joint_torque_free(const double f[6], double tau[6])
{
    tau[0] = f[3]; tau[1] = f[4]; tau[2] = f[5];
    tau[3] = f[0]; tau[4] = f[1]; tau[5] = f[2];
}

/* ---- articulated-body algorithm, S = identity ---------------------------
 * U = IA S = IA and D = S^T IA S = IA, so
 *   u   = tau - pA                          (6-vector, screw order)
 *   Ia  = IA - U D^-1 U^T = 0               (nothing passes to the parent)
 *   pA_parent += X* (pA + Ia c + U D^-1 u) = X* (pA + u) = X* tau
 *   a   = X^-1 a_parent + c + S qdd with qdd = D^-1 (u - U^T (X^-1 a_parent + c))
 *       = IA^-1 u,  qdd = a - (X^-1 a_parent + c).
 * L is the Cholesky factor of IA (lower triangle, row-major 6x6; the upper
 * triangle is not written). A singular IA (a massless subtree) gives NaN. */

/* L = chol(IA): D = IA, the q-only half of the projection (articulated_inertia=cached puts it in the
 * update). */
DYN2B_INLINE void dyn2b_aba_factor_free(const double IA[36], double L[36])
{
    int i, j, k;
    for (j = 0; j < 6; ++j) {
        double d = IA[6 * j + j];
        for (k = 0; k < j; ++k)
            d -= L[6 * j + k] * L[6 * j + k];
        d = sqrt(dyn2b_pivot(d));          /* NaN for a pivot not above 0 */
        L[6 * j + j] = d;
        d = 1.0 / d;                        /* one division per column */
        for (i = j + 1; i < 6; ++i) {
            double s = IA[6 * i + j];
            for (k = 0; k < j; ++k)
                s -= L[6 * i + k] * L[6 * j + k];
            L[6 * i + j] = s * d;
        }
    }
}

/* u = [tau_torque; tau_force] - pA with tau in [force; torque]: the half that depends on qd, tau. */
DYN2B_INLINE void dyn2b_aba_project_u_free(const double pA[6], const double tau[6], double u[6])
{
    u[0] = tau[3] - pA[0]; u[1] = tau[4] - pA[1]; u[2] = tau[5] - pA[2];
    u[3] = tau[0] - pA[3]; u[4] = tau[1] - pA[4]; u[5] = tau[2] - pA[5];
}

/* Both: L = chol(IA), u = [tau_torque; tau_force] - pA. */
DYN2B_INLINE void dyn2b_aba_project_free(const double IA[36],
                                         const double pA[6],
                                         const double tau[6], double L[36],
                                         double u[6])
{
    dyn2b_aba_factor_free(IA, L);
    dyn2b_aba_project_u_free(pA, tau, u);
}

/* x = IA^-1 b from the factor L of dyn2b_aba_project_free. */
DYN2B_INLINE void dyn2b_chol6_solve(const double L[36], const double b[6],
                                    double x[6])
{
    double r[6];
    int i, k;
    for (i = 0; i < 6; ++i) {
        double s = b[i];
        r[i] = 1.0 / L[6 * i + i];          /* one division per row, used by both substitutions */
        for (k = 0; k < i; ++k)
            s -= L[6 * i + k] * x[k];
        x[i] = s * r[i];
    }
    for (i = 5; i >= 0; --i) {
        double s = x[i];
        for (k = i + 1; k < 6; ++k)
            s -= L[6 * k + i] * x[k];
        x[i] = s * r[i];
    }
}

/* a^T IA^-1 b from the factor L (hybrid dynamics: a constraint's energy
 * d^T IA^-1 u and the coupling d1^T IA^-1 d2 of two constraint forces at a
 * free flyer, where the terms with U = IA cancel). */
DYN2B_INLINE double dyn2b_chol6_form(const double L[36], const double a[6],
                                     const double b[6])
{
    double x[6], y = 0.0;
    int i;
    dyn2b_chol6_solve(L, b, x);
    for (i = 0; i < 6; ++i)
        y += a[i] * x[i];
    return y;
}

/* pA_parent += X* (pA + u)  (= X* tau: the joint's wrench on the parent). */
DYN2B_INLINE void dyn2b_aba_free_to_parent(const double X[12],
                                           const double pA[6],
                                           const double u[6],
                                           double pA_parent[6])
{
    const double t[3] = {pA[0] + u[0], pA[1] + u[1], pA[2] + u[2]};
    const double f[3] = {pA[3] + u[3], pA[4] + u[4], pA[5] + u[5]};
    double Rf[3], Rt[3], pxf[3];
    dyn2b_m3_mul_v(X, f, Rf);
    dyn2b_m3_mul_v(X, t, Rt);
    dyn2b_v3_cross(X + 9, Rf, pxf);
    pA_parent[0] += Rt[0] + pxf[0];
    pA_parent[1] += Rt[1] + pxf[1];
    pA_parent[2] += Rt[2] + pxf[2];
    pA_parent[3] += Rf[0];
    pA_parent[4] += Rf[1];
    pA_parent[5] += Rf[2];
}

/* a = IA^-1 u; qdd = [lin; ang] of a - (X^-1 a_parent + c). a_parent may be
 * NULL (a parent at rest: a zero acceleration). */
DYN2B_INLINE void dyn2b_aba_accel_free(const double X[12],
                                       const double a_parent[6],
                                       const double c[6], const double L[36],
                                       const double u[6], double a[6],
                                       double qdd[6])
{
    double a0[6];
    int i;
    for (i = 0; i < 6; ++i)
        a0[i] = c[i];
    if (a_parent) {
        double t[6];
        dyn2b_twist_to_child(X, a_parent, t);
        for (i = 0; i < 6; ++i)
            a0[i] += t[i];
    }
    dyn2b_chol6_solve(L, u, a);
    qdd[0] = a[3] - a0[3]; qdd[1] = a[4] - a0[4]; qdd[2] = a[5] - a0[5];
    qdd[3] = a[0] - a0[0]; qdd[4] = a[1] - a0[1]; qdd[5] = a[2] - a0[2];
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_FREE_H */
