/* dyn2b/rootframe.h -- recursions with every screw in the stationary root frame (policy frame: root).
 *
 * Every twist, acceleration, wrench and inertia is in root axes with reference point the root's origin
 * (Pinocchio's WORLD). A joint's motion subspace is its column col = Ad(pose) S (columns.lp), which moves
 * with the body, so frame changes between parent and child vanish and the joint terms take col instead:
 *   v   = v_parent + col qd
 *   a   = a_parent + col qdd + v xm (col qd)
 *   tau = col . f
 * (see dyn2b.h for the screw order and the cross products). */
#ifndef DYN2B_ROOTFRAME_H
#define DYN2B_ROOTFRAME_H

#include "common.h"
#include "screw.h"
#include "inertia.h"
#include "aba.h"

#ifdef __cplusplus
extern "C" {
#endif

/* v = vp + col qd */
DYN2B_INLINE void dyn2b_root_twist(const double vp[6], const double col[6], double qd, double v[6])
{
    int i;
    for (i = 0; i < 6; ++i)
        v[i] = vp[i] + col[i] * qd;
}

/* a = ap + col qdd + v xm (col qd) */
DYN2B_INLINE void dyn2b_root_acc(const double ap[6], const double v[6], const double col[6], double qd,
                                 double qdd, double a[6])
{
    double s[6], c[6];
    int i;
    for (i = 0; i < 6; ++i)
        s[i] = col[i] * qd;
    dyn2b_screw_cross_motion(v, s, c);
    for (i = 0; i < 6; ++i)
        a[i] = ap[i] + col[i] * qdd + c[i];
}

/* fp += fc (both in root axes: no frame change) */
DYN2B_INLINE void dyn2b_root_wrench_add(const double fc[6], double fp[6])
{
    int i;
    for (i = 0; i < 6; ++i)
        fp[i] += fc[i];
}

/* ABA, outward: IA = I0;  pA = v xf I0 v;  c = v xm (col qd) */
DYN2B_INLINE void dyn2b_root_aba_init(const double I0[13], const double v[6], const double col[6], double qd,
                                      double IA[36], double pA[6], double c[6])
{
    double s[6];
    int i;
    dyn2b_abi_from_rbi(I0, IA);
    dyn2b_aba_bias_init(I0, v, 0, pA);
    for (i = 0; i < 6; ++i)
        s[i] = col[i] * qd;
    dyn2b_screw_cross_motion(v, s, c);
}

/* ABA, inward: U = IA col;  Dinv = 1 / (col . U);  u = tau - col . pA */
DYN2B_INLINE void dyn2b_root_aba_project(const double IA[36], const double pA[6], const double col[6],
                                         double tau, double U[6], double *Dinv, double *u)
{
    double D;
    dyn2b_aba_project(IA, col, U, &D);
    *Dinv = 1.0 / D;
    *u = tau - dyn2b_screw_dot(col, pA);
}

/* ABA, inward: IAp += IA - U U^T Dinv;  pAp += pA + Ia c + U u Dinv (no frame change) */
DYN2B_INLINE void dyn2b_root_aba_to_parent(const double IA[36], const double pA[6], const double c[6],
                                           const double U[6], double Dinv, double u, double IAp[36],
                                           double pAp[6])
{
    double Ia[36];
    int i, k;
    dyn2b_aba_reduce(IA, U, Dinv, Ia);
    for (i = 0; i < 36; ++i)
        IAp[i] += Ia[i];
    for (i = 0; i < 6; ++i) {
        double s = pA[i] + U[i] * u * Dinv;
        for (k = 0; k < 6; ++k)
            s += Ia[6 * i + k] * c[k];
        pAp[i] += s;
    }
}

/* ABA, final: a' = ap + c;  qdd = (u - U . a') Dinv;  a = a' + col qdd; returns qdd */
DYN2B_INLINE double dyn2b_root_aba_accel(const double ap[6], const double c[6], const double U[6], double Dinv,
                                         double u, const double col[6], double a[6])
{
    double qdd;
    int i;
    for (i = 0; i < 6; ++i)
        a[i] = ap[i] + c[i];
    qdd = (u - dyn2b_screw_dot(U, a)) * Dinv;
    for (i = 0; i < 6; ++i)
        a[i] += col[i] * qdd;
    return qdd;
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_ROOTFRAME_H */
