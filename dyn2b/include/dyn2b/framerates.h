/* dyn2b/framerates.h -- rates of frame motion: the time derivative of frame Jacobians, a frame's
 * classical acceleration, and the partial derivatives of frame velocities and accelerations
 * (Pinocchio's getFrameJacobianTimeVariation, getFrameClassicalAcceleration,
 * getFrameVelocityDerivatives, getFrameAccelerationDerivatives).
 *
 * Screws here are dyn2b's [angular; linear]; root-frame screws (ov, oa, col) are in root axes about
 * the root's origin (Pinocchio's WORLD). A joint of n DoF has n columns col[6k .. 6k + 5], each
 * Ad(pose) S e_k (columns.lp). What leaves here into a 6 x nv matrix is stored in Pinocchio's row
 * order [linear (3); angular (3)], column k at out + k, the rows `stride` apart (row-major, stride nv).
 *
 * With ov(A) the root-frame twist of segment A, oa(A) its spatial acceleration (zero at the root),
 * p(A) A's parent segment and F the frame (its segment's ov, oa; Ad = Ad(pose(F))):
 *   d/dt col            = ov(A) xm col                              (a column moves with its body)
 *   d ov(F) / d q_k     = col_k xm (ov(F) - ov(p(A)))               (q_k turns A's subtree about col_k)
 *   d oa(F) / d q_k     = col_k xm (oa(F) - oa(p(A))) - (col_k xm ov(p(A))) xm (ov(F) - ov(p(A)))
 *   d oa(F) / d qd_k    = (ov(A) - ov(F) + ov(p(A))) xm col_k
 *   LOCAL:  v = Ad^-1 ov(F), a = Ad^-1 oa(F), d Ad^-1 / d q_k = -Ad^-1 (col_k xm), so that
 *           d v / d q_k = Ad^-1 (ov(p(A)) xm col_k),
 *           d a / d q_k = Ad^-1 (oa(p(A)) xm col_k + (ov(p(A)) xm col_k) xm (ov(F) - ov(p(A))))
 * q_k in the tangent convention for joints of several DoF (Pinocchio's: q (+) dx, the joint's motion
 * times exp(dx)), for which these hold as written. */
#ifndef DYN2B_FRAMERATES_H
#define DYN2B_FRAMERATES_H

#include "common.h"
#include "screw.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Store twist t = [w; v] as rows [v; w] at out[k * stride]. */
DYN2B_INLINE void dyn2b_rate_store(const double t[6], double *out, int stride)
{
    out[0] = t[3];
    out[stride] = t[4];
    out[2 * stride] = t[5];
    out[3 * stride] = t[0];
    out[4 * stride] = t[1];
    out[5 * stride] = t[2];
}

/* ---- root-frame motion of a segment ------------------------------------------------------------ */

/* ov = ovp + sum_k col_k qd_k (ovp NULL: the parent is at rest) */
DYN2B_INLINE void dyn2b_root_twist_n(int n, const double *ovp, const double *col, const double *qd,
                                     double ov[6])
{
    int i, k;
    for (i = 0; i < 6; ++i)
        ov[i] = ovp ? ovp[i] : 0.0;
    for (k = 0; k < n; ++k)
        for (i = 0; i < 6; ++i)
            ov[i] += col[6 * k + i] * qd[k];
}

/* dcol_k = ov xm col_k: the rate of change of the segment's columns */
DYN2B_INLINE void dyn2b_column_rates_n(int n, const double ov[6], const double *col, double *dcol)
{
    int k;
    for (k = 0; k < n; ++k)
        dyn2b_screw_cross_motion(ov, col + 6 * k, dcol + 6 * k);
}

/* oa = oap + sum_k (col_k qdd_k + dcol_k qd_k) (oap NULL: the parent is at rest) */
DYN2B_INLINE void dyn2b_root_acc_n(int n, const double *oap, const double *col, const double *dcol,
                                   const double *qd, const double *qdd, double oa[6])
{
    int i, k;
    for (i = 0; i < 6; ++i)
        oa[i] = oap ? oap[i] : 0.0;
    for (k = 0; k < n; ++k)
        for (i = 0; i < 6; ++i)
            oa[i] += col[6 * k + i] * qdd[k] + dcol[6 * k + i] * qd[k];
}

/* ---- dJ/dt of a frame F, the n columns of one joint A ----------------------------------------- */

/* WORLD: the columns' rates as they are. */
DYN2B_INLINE void dyn2b_jacobian_dot_world(int n, const double *dcol, double *out, int stride)
{
    int k;
    for (k = 0; k < n; ++k)
        dyn2b_rate_store(dcol + 6 * k, out + k, stride);
}

/* LOCAL_WORLD_ALIGNED (root axes, F's origin p; X = pose of F, ovf = ov(F)): a column [w; v + w x p]
 * has the rate [dw; dv + dw x p + w x pd], pd = v_F + w_F x p the velocity of F's origin. */
DYN2B_INLINE void dyn2b_jacobian_dot_local_world_aligned(int n, const double *col, const double *dcol,
                                                         const double X[12], const double ovf[6],
                                                         double *out, int stride)
{
    const double *p = X + 9;
    double pd[3], t[6], a[3], b[3];
    int k;
    dyn2b_v3_cross(ovf, p, pd);
    pd[0] += ovf[3];
    pd[1] += ovf[4];
    pd[2] += ovf[5];
    for (k = 0; k < n; ++k) {
        const double *c = col + 6 * k, *d = dcol + 6 * k;
        dyn2b_v3_cross(d, p, a);
        dyn2b_v3_cross(c, pd, b);
        t[0] = d[0];
        t[1] = d[1];
        t[2] = d[2];
        t[3] = d[3] + a[0] + b[0];
        t[4] = d[4] + a[1] + b[1];
        t[5] = d[5] + a[2] + b[2];
        dyn2b_rate_store(t, out + k, stride);
    }
}

/* LOCAL (F's axes and origin): Ad(X)^-1 ((ov(A) - ov(F)) xm col_k). */
DYN2B_INLINE void dyn2b_jacobian_dot_local(int n, const double *col, const double ova[6],
                                           const double ovf[6], const double X[12], double *out,
                                           int stride)
{
    double r[6], t[6], l[6];
    int i, k;
    for (i = 0; i < 6; ++i)
        r[i] = ova[i] - ovf[i];
    for (k = 0; k < n; ++k) {
        dyn2b_screw_cross_motion(r, col + 6 * k, t);
        dyn2b_twist_to_child(X, t, l);
        dyn2b_rate_store(l, out + k, stride);
    }
}

/* ---- the classical acceleration of a frame ----------------------------------------------------- */

/* From the frame's own twist t = [w; v] and spatial acceleration a = [dw; dv] (its axes and origin):
 * LOCAL out = [dv + w x v; dw] (the acceleration of the frame's origin; Pinocchio's order). */
DYN2B_INLINE void dyn2b_classical_acceleration_local(const double t[6], const double a[6], double out[6])
{
    double c[3];
    dyn2b_v3_cross(t, t + 3, c);
    out[0] = a[3] + c[0];
    out[1] = a[4] + c[1];
    out[2] = a[5] + c[2];
    out[3] = a[0];
    out[4] = a[1];
    out[5] = a[2];
}

/* LOCAL_WORLD_ALIGNED: the same rotated into root axes by the frame's pose X. */
DYN2B_INLINE void dyn2b_classical_acceleration_local_world_aligned(const double X[12], const double t[6],
                                                                   const double a[6], double out[6])
{
    double l[6];
    dyn2b_classical_acceleration_local(t, a, l);
    dyn2b_m3_mul_v(X, l, out);
    dyn2b_m3_mul_v(X, l + 3, out + 3);
}

/* The frame's twist and acceleration from its segment's (tr, ar) and its constant pose C in the
 * segment, then as above. */
DYN2B_INLINE void dyn2b_classical_acceleration_local_offset(const double C[12], const double tr[6],
                                                            const double ar[6], double out[6])
{
    double t[6], a[6];
    dyn2b_twist_to_child(C, tr, t);
    dyn2b_twist_to_child(C, ar, a);
    dyn2b_classical_acceleration_local(t, a, out);
}

DYN2B_INLINE void dyn2b_classical_acceleration_local_world_aligned_offset(const double X[12],
                                                                          const double C[12],
                                                                          const double tr[6],
                                                                          const double ar[6],
                                                                          double out[6])
{
    double t[6], a[6];
    dyn2b_twist_to_child(C, tr, t);
    dyn2b_twist_to_child(C, ar, a);
    dyn2b_classical_acceleration_local_world_aligned(X, t, a, out);
}

/* ---- partial derivatives of a frame's velocity and acceleration, the n columns of joint A ------
 * ovp, oap: ov(p(A)), oa(p(A)) (NULL: A's parent is the root, at rest); ova = ov(A); ovf, oaf: the
 * frame's segment's. Outputs 6 x nv, column k at out + k. */

/* WORLD: dv_dq = col_k xm (ovf - ovp), dv_dv = col_k */
DYN2B_INLINE void dyn2b_frame_velocity_derivatives_world(int n, const double *col, const double *ovp,
                                                         const double ovf[6], double *dq, double *dv,
                                                         int stride)
{
    double r[6], t[6];
    int i, k;
    for (i = 0; i < 6; ++i)
        r[i] = ovf[i] - (ovp ? ovp[i] : 0.0);
    for (k = 0; k < n; ++k) {
        dyn2b_screw_cross_motion(col + 6 * k, r, t);
        dyn2b_rate_store(t, dq + k, stride);
        dyn2b_rate_store(col + 6 * k, dv + k, stride);
    }
}

/* LOCAL: dv_dq = Ad^-1 (ovp xm col_k), dv_dv = Ad^-1 col_k (X = pose of F) */
DYN2B_INLINE void dyn2b_frame_velocity_derivatives_local(int n, const double *col, const double *ovp,
                                                         const double X[12], double *dq, double *dv,
                                                         int stride)
{
    double t[6], l[6];
    int k;
    for (k = 0; k < n; ++k) {
        if (ovp) {
            dyn2b_screw_cross_motion(ovp, col + 6 * k, t);
            dyn2b_twist_to_child(X, t, l);
        } else {
            dyn2b_screw_zero(l);
        }
        dyn2b_rate_store(l, dq + k, stride);
        dyn2b_twist_to_child(X, col + 6 * k, l);
        dyn2b_rate_store(l, dv + k, stride);
    }
}

/* The acceleration's terms of column k in root coordinates (before LOCAL's Ad^-1):
 *   gq = col xm (oaf - oap) - (col xm ovp) xm (ovf - ovp)      (WORLD's da_dq)
 *   gv = (ova - ovf + ovp) xm col                              (da_dv)
 *   vq = col xm (ovf - ovp)                                    (dv_dq)
 * LOCAL subtracts col xm oaf, col xm ovf from gq and vq (the turning of Ad^-1). */
DYN2B_INLINE void dyn2b_frame_acc_terms(const double c[6], const double *ovp, const double *oap,
                                        const double ova[6], const double ovf[6], const double oaf[6],
                                        int local, double gq[6], double gv[6], double vq[6])
{
    double dv[6], da[6], s[6], t[6], u[6];
    int i;
    for (i = 0; i < 6; ++i) {
        dv[i] = ovf[i] - (ovp ? ovp[i] : 0.0);
        da[i] = oaf[i] - (oap ? oap[i] : 0.0);
        s[i] = ova[i] - ovf[i] + (ovp ? ovp[i] : 0.0);
    }
    if (local) {        /* col xm (x - y) - col xm x = -col xm y = y xm col */
        if (oap)
            dyn2b_screw_cross_motion(oap, c, gq);
        else
            dyn2b_screw_zero(gq);
        if (ovp)
            dyn2b_screw_cross_motion(ovp, c, vq);
        else
            dyn2b_screw_zero(vq);
    } else {
        dyn2b_screw_cross_motion(c, da, gq);
        dyn2b_screw_cross_motion(c, dv, vq);
    }
    if (ovp) {          /* - (col xm ovp) xm dv = (ovp xm col) xm dv */
        dyn2b_screw_cross_motion(ovp, c, t);
        dyn2b_screw_cross_motion(t, dv, u);
        for (i = 0; i < 6; ++i)
            gq[i] += u[i];
    }
    dyn2b_screw_cross_motion(s, c, gv);
}

/* WORLD: dv_dq, da_dq, da_dv, da_da (= col) */
DYN2B_INLINE void dyn2b_frame_acceleration_derivatives_world(int n, const double *col, const double *ovp,
                                                             const double *oap, const double ova[6],
                                                             const double ovf[6], const double oaf[6],
                                                             double *vq, double *aq, double *av,
                                                             double *aa, int stride)
{
    double gq[6], gv[6], tq[6];
    int k;
    for (k = 0; k < n; ++k) {
        dyn2b_frame_acc_terms(col + 6 * k, ovp, oap, ova, ovf, oaf, 0, gq, gv, tq);
        dyn2b_rate_store(tq, vq + k, stride);
        dyn2b_rate_store(gq, aq + k, stride);
        dyn2b_rate_store(gv, av + k, stride);
        dyn2b_rate_store(col + 6 * k, aa + k, stride);
    }
}

/* LOCAL (X = pose of F): the same terms brought into F by Ad(X)^-1 */
DYN2B_INLINE void dyn2b_frame_acceleration_derivatives_local(int n, const double *col, const double *ovp,
                                                             const double *oap, const double ova[6],
                                                             const double ovf[6], const double oaf[6],
                                                             const double X[12], double *vq, double *aq,
                                                             double *av, double *aa, int stride)
{
    double gq[6], gv[6], tq[6], l[6];
    int k;
    for (k = 0; k < n; ++k) {
        dyn2b_frame_acc_terms(col + 6 * k, ovp, oap, ova, ovf, oaf, 1, gq, gv, tq);
        dyn2b_twist_to_child(X, tq, l);
        dyn2b_rate_store(l, vq + k, stride);
        dyn2b_twist_to_child(X, gq, l);
        dyn2b_rate_store(l, aq + k, stride);
        dyn2b_twist_to_child(X, gv, l);
        dyn2b_rate_store(l, av + k, stride);
        dyn2b_twist_to_child(X, col + 6 * k, l);
        dyn2b_rate_store(l, aa + k, stride);
    }
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_FRAMERATES_H */
