/* dyn2b/deriv.h -- kernels of the analytical derivatives of inverse and
 * forward dynamics (RNEA partial derivatives column by column, and M^-1 by
 * the articulated-body recursion).  Screws are [ang; lin]; S[6] is a joint's
 * motion subspace column in its segment's frame (sign of the joint included);
 * X = X_p_c, the pose of the segment w.r.t. its parent (as in aba.h).
 *
 * Joint motion derivative used throughout: the motion transform to the child
 * X(q) = J(q)^-1 C^-1 satisfies d/dq (X m) = -S x (X m) = (X m) x S. */
#ifndef DYN2B_DERIV_H
#define DYN2B_DERIV_H

#include "common.h"
#include "screw.h"
#include "inertia.h"

/* df = M da + dv xf (M v) + v xf (M dv): the derivative of the body wrench
 * M a + v xf M v along a direction in which v and a change by dv, da. */
DYN2B_INLINE void dyn2b_body_wrench_derivative(const double M[13],
                                               const double v[6],
                                               const double dv[6],
                                               const double da[6],
                                               double df[6])
{
    double h[6], t[6];
    int i;
    dyn2b_inertia_mul_twist(M, da, df);
    dyn2b_inertia_mul_twist(M, v, h);
    dyn2b_screw_cross_force(dv, h, t);
    for (i = 0; i < 6; ++i)
        df[i] += t[i];
    dyn2b_inertia_mul_twist(M, dv, h);
    dyn2b_screw_cross_force(v, h, t);
    for (i = 0; i < 6; ++i)
        df[i] += t[i];
}

/* Seed of the column of q_k at the segment k moves:
 * dv = v x S, da = a x S (a the segment's acceleration, gravity included). */
DYN2B_INLINE void dyn2b_seed_position(const double S[6], const double v[6],
                                      const double a[6], double dv[6],
                                      double da[6])
{
    dyn2b_screw_cross_motion(v, S, dv);
    dyn2b_screw_cross_motion(a, S, da);
}

/* Seed of the column of qd_k: dv = S, da = v x S. */
DYN2B_INLINE void dyn2b_seed_velocity(const double S[6], const double v[6],
                                      double dv[6], double da[6])
{
    dyn2b_screw_copy(S, dv);
    dyn2b_screw_cross_motion(v, S, da);
}

/* Outward below the seed: dv = X dvp, da = X dap + (dv x S) qd. */
DYN2B_INLINE void dyn2b_derivative_outward(const double X[12],
                                           const double S[6], double qd,
                                           const double dvp[6],
                                           const double dap[6], double dv[6],
                                           double da[6])
{
    double t[6];
    dyn2b_twist_to_child(X, dvp, dv);
    dyn2b_twist_to_child(X, dap, da);
    dyn2b_screw_cross_motion(dv, S, t);
    dyn2b_screw_scale_add(qd, t, da);
}

/* Inward from the seed of q_k: dFp = X* (dF + S xf F), F the segment's
 * composite wrench (the joint transform itself turns with q_k:
 * d/dq X* = d/dq X^T = (-crm(S) X)^T = X^T crf(S)). */
DYN2B_INLINE void dyn2b_derivative_seed_to_parent(const double X[12],
                                                  const double S[6],
                                                  const double F[6],
                                                  const double dF[6],
                                                  double dFp[6])
{
    double t[6];
    int i;
    dyn2b_screw_cross_force(S, F, t);
    for (i = 0; i < 6; ++i)
        t[i] = dF[i] + t[i];
    dyn2b_wrench_to_parent(X, t, dFp);
}

/* ---- M^-1 (ABA on unit torques, all columns at once) ------------------- */

/* mu = -Dinv S^T F: the row entry of M^-1 before the outward correction,
 * for a column k strictly below the segment (its unit torque is elsewhere). */
DYN2B_INLINE double dyn2b_minv_u(const double S[6], double Dinv,
                                 const double F[6])
{
    return -Dinv * dyn2b_screw_dot(S, F);
}

/* Fp = X* (F + U mu); F NULL for the segment's own column (F = 0 there). */
DYN2B_INLINE void dyn2b_minv_column_to_parent(const double X[12],
                                              const double F[6],
                                              const double U[6], double mu,
                                              double Fp[6])
{
    double t[6];
    int i;
    for (i = 0; i < 6; ++i)
        t[i] = (F ? F[i] : 0.0) + U[i] * mu;
    dyn2b_wrench_to_parent(X, t, Fp);
}

/* Outward: ap = X a_parent; m = mu - Dinv U^T ap; a = ap + S m.  Returns m,
 * the entry of M^-1.  a_parent NULL: a top segment (its parent is fixed). */
DYN2B_INLINE double dyn2b_minv_row(const double X[12], const double ap_[6],
                                   const double S[6], const double U[6],
                                   double Dinv, double mu, double a[6])
{
    double m;
    int i;
    if (!ap_) {
        for (i = 0; i < 6; ++i)
            a[i] = S[i] * mu;
        return mu;
    }
    dyn2b_twist_to_child(X, ap_, a);
    m = mu - Dinv * dyn2b_screw_dot(U, a);
    for (i = 0; i < 6; ++i)
        a[i] += S[i] * m;
    return m;
}

/* ---- dense n x n (row-major) ------------------------------------------- */

/* C = -A B (C must not alias A or B) */
DYN2B_INLINE void dyn2b_mat_neg_mul(int n, const double *A, const double *B,
                                    double *C)
{
    int i, j, k;
    for (i = 0; i < n; ++i) {
        double *c = C + n * i;
        for (j = 0; j < n; ++j)
            c[j] = 0.0;
        for (k = 0; k < n; ++k) {
            const double a = -A[n * i + k];
            const double *b = B + n * k;
            for (j = 0; j < n; ++j)
                c[j] += a * b[j];
        }
    }
}

DYN2B_INLINE void dyn2b_mat_zero(int n, double *A)
{
    int i;
    for (i = 0; i < n; ++i)
        A[i] = 0.0;
}

#endif /* DYN2B_DERIV_H */
