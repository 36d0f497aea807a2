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

#ifdef __cplusplus
extern "C" {
#endif

/* The per-column kernels run O(n depth) times in one solver: out of line
 * (each solver's copy, specialised by gcc's constant propagation), they keep
 * big solvers quick to compile and were no slower than inlined into one huge
 * function (Gen3 dtau/dq, callgrind). */
#ifndef DYN2B_OUTLINE       /* src/export.c defines it empty, as DYN2B_INLINE */
#if defined(__GNUC__)
#define DYN2B_OUTLINE static __attribute__((noinline, unused))
#else
#define DYN2B_OUTLINE static
#endif
#endif

/* ---- always-inline copies of screw.h / inertia.h operations, used inside
 * the out-of-line kernels below: in a big solver gcc stops inlining the
 * plain kernels there too (then every one is a call). ---------------------- */

#define DYN2B_D_CROSS(a, b, o)                                             \
    do {                                                                   \
        (o)[0] = (a)[1] * (b)[2] - (a)[2] * (b)[1];                        \
        (o)[1] = (a)[2] * (b)[0] - (a)[0] * (b)[2];                        \
        (o)[2] = (a)[0] * (b)[1] - (a)[1] * (b)[0];                        \
    } while (0)

/* tc = ^cX_p tp (dyn2b_twist_to_child) */
DYN2B_HOT_INLINE void dyn2b_d_twist_to_child(const double X[12],
                                             const double tp[6], double tc[DYN2B_RESTRICT 6])
{
    double u[3];
    DYN2B_D_CROSS(tp, X + 9, u);
    u[0] += tp[3];
    u[1] += tp[4];
    u[2] += tp[5];
    tc[0] = X[0] * tp[0] + X[3] * tp[1] + X[6] * tp[2];
    tc[1] = X[1] * tp[0] + X[4] * tp[1] + X[7] * tp[2];
    tc[2] = X[2] * tp[0] + X[5] * tp[1] + X[8] * tp[2];
    tc[3] = X[0] * u[0] + X[3] * u[1] + X[6] * u[2];
    tc[4] = X[1] * u[0] + X[4] * u[1] + X[7] * u[2];
    tc[5] = X[2] * u[0] + X[5] * u[1] + X[8] * u[2];
}

/* fp = ^pX*_c fc (dyn2b_wrench_to_parent) */
DYN2B_HOT_INLINE void dyn2b_d_wrench_to_parent(const double X[12],
                                               const double fc[6], double fp[DYN2B_RESTRICT 6])
{
    double u[3];
    fp[3] = X[0] * fc[3] + X[1] * fc[4] + X[2] * fc[5];
    fp[4] = X[3] * fc[3] + X[4] * fc[4] + X[5] * fc[5];
    fp[5] = X[6] * fc[3] + X[7] * fc[4] + X[8] * fc[5];
    DYN2B_D_CROSS(X + 9, fp + 3, u);
    fp[0] = X[0] * fc[0] + X[1] * fc[1] + X[2] * fc[2] + u[0];
    fp[1] = X[3] * fc[0] + X[4] * fc[1] + X[5] * fc[2] + u[1];
    fp[2] = X[6] * fc[0] + X[7] * fc[1] + X[8] * fc[2] + u[2];
}

/* f = M a (dyn2b_inertia_mul_twist) */
DYN2B_HOT_INLINE void dyn2b_d_inertia_mul(const double M[13], const double a[6],
                                          double f[DYN2B_RESTRICT 6])
{
    double t[3], r[3];
    DYN2B_D_CROSS(M + 9, a + 3, t);
    DYN2B_D_CROSS(M + 9, a, r);
    f[0] = M[0] * a[0] + M[1] * a[1] + M[2] * a[2] + t[0];
    f[1] = M[3] * a[0] + M[4] * a[1] + M[5] * a[2] + t[1];
    f[2] = M[6] * a[0] + M[7] * a[1] + M[8] * a[2] + t[2];
    f[3] = M[12] * a[3] - r[0];
    f[4] = M[12] * a[4] - r[1];
    f[5] = M[12] * a[5] - r[2];
}

/* out += v xf f (dyn2b_screw_cross_force, added) */
DYN2B_HOT_INLINE void dyn2b_d_cross_force_add(const double v[6],
                                              const double f[6], double out[DYN2B_RESTRICT 6])
{
    double a[3], b[3], c[3];
    DYN2B_D_CROSS(v, f, a);
    DYN2B_D_CROSS(v + 3, f + 3, b);
    DYN2B_D_CROSS(v, f + 3, c);
    out[0] += a[0] + b[0];
    out[1] += a[1] + b[1];
    out[2] += a[2] + b[2];
    out[3] += c[0];
    out[4] += c[1];
    out[5] += c[2];
}

/* dFp = X* dF and dFp += X* dF: a column's entry moving inward */
DYN2B_OUTLINE void dyn2b_derivative_to_parent(const double X[12],
                                              const double dF[6], double dFp[DYN2B_RESTRICT 6])
{
    dyn2b_d_wrench_to_parent(X, dF, dFp);
}

DYN2B_OUTLINE void dyn2b_derivative_to_parent_acc(const double X[12],
                                                  const double dF[6],
                                                  double dFp[DYN2B_RESTRICT 6])
{
    double t[6];
    int i;
    dyn2b_d_wrench_to_parent(X, dF, t);
    for (i = 0; i < 6; ++i)
        dFp[i] += t[i];
}

/* df = M da + dv xf (M v) + v xf (M dv): the derivative of the body wrench
 * M a + v xf M v along a direction in which v and a change by dv, da. */
DYN2B_OUTLINE void dyn2b_body_wrench_derivative(const double M[13],
                                               const double v[6],
                                               const double dv[6],
                                               const double da[6],
                                               double df[DYN2B_RESTRICT 6])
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
DYN2B_OUTLINE void dyn2b_seed_position(const double S[6], const double v[6],
                                      const double a[6], double dv[DYN2B_RESTRICT 6],
                                      double da[DYN2B_RESTRICT 6])
{
    dyn2b_screw_cross_motion(v, S, dv);
    dyn2b_screw_cross_motion(a, S, da);
}

/* Seed of the column of qd_k: dv = S, da = v x S. */
DYN2B_OUTLINE void dyn2b_seed_velocity(const double S[6], const double v[6],
                                      double dv[DYN2B_RESTRICT 6], double da[DYN2B_RESTRICT 6])
{
    dyn2b_screw_copy(S, dv);
    dyn2b_screw_cross_motion(v, S, da);
}

/* Outward below the seed: dv = X dvp, da = X dap + (dv x S) qd. */
DYN2B_OUTLINE void dyn2b_derivative_outward(const double X[12],
                                           const double S[6], double qd,
                                           const double dvp[6],
                                           const double dap[6], double dv[DYN2B_RESTRICT 6],
                                           double da[DYN2B_RESTRICT 6])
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
DYN2B_OUTLINE void dyn2b_derivative_seed_to_parent(const double X[12],
                                                  const double S[6],
                                                  const double F[6],
                                                  const double dF[6],
                                                  double dFp[DYN2B_RESTRICT 6])
{
    double t[6];
    int i;
    dyn2b_screw_cross_force(S, F, t);
    for (i = 0; i < 6; ++i)
        t[i] = dF[i] + t[i];
    dyn2b_wrench_to_parent(X, t, dFp);
}

/* ---- S = sgn e_k (a joint along a principal axis: k = 0..2 revolute about
 * x, y, z; 3..5 prismatic along them).  Called with literal k and sgn, the
 * inlined switches fold away and no product with a zero of S is left (the
 * compiler may not drop x * 0.0 itself). ---------------------------------- */

/* out = sgn (w x e_a) */
DYN2B_HOT_INLINE void dyn2b_v3_cross_e(const double w[3], int a, double sgn,
                                   double out[DYN2B_RESTRICT 3])
{
    switch (a) {
    case 0: out[0] = 0.0;       out[1] = sgn * w[2];  out[2] = -sgn * w[1]; break;
    case 1: out[0] = -sgn * w[2]; out[1] = 0.0;       out[2] = sgn * w[0];  break;
    default: out[0] = sgn * w[1]; out[1] = -sgn * w[0]; out[2] = 0.0;       break;
    }
}

/* out = m x (sgn e_k) = crm(m) S */
DYN2B_HOT_INLINE void dyn2b_cross_motion_e(const double m[6], int k, double sgn,
                                       double out[DYN2B_RESTRICT 6])
{
    if (k < 3) {
        dyn2b_v3_cross_e(m, k, sgn, out);
        dyn2b_v3_cross_e(m + 3, k, sgn, out + 3);
    } else {
        out[0] = out[1] = out[2] = 0.0;
        dyn2b_v3_cross_e(m, k - 3, sgn, out + 3);
    }
}

/* out = (sgn e_k) xf f = crf(S) f */
DYN2B_HOT_INLINE void dyn2b_cross_force_e(int k, double sgn, const double f[6],
                                      double out[DYN2B_RESTRICT 6])
{
    if (k < 3) {            /* [e x n; e x f] = -[n x e; f x e] */
        dyn2b_v3_cross_e(f, k, -sgn, out);
        dyn2b_v3_cross_e(f + 3, k, -sgn, out + 3);
    } else {                /* [e x f; 0] */
        dyn2b_v3_cross_e(f + 3, k - 3, -sgn, out);
        out[3] = out[4] = out[5] = 0.0;
    }
}

DYN2B_OUTLINE void dyn2b_seed_position_e(int k, double sgn, const double v[6],
                                        const double a[6], double dv[DYN2B_RESTRICT 6],
                                        double da[DYN2B_RESTRICT 6])
{
    dyn2b_cross_motion_e(v, k, sgn, dv);
    dyn2b_cross_motion_e(a, k, sgn, da);
}

DYN2B_OUTLINE void dyn2b_seed_velocity_e(int k, double sgn, const double v[6],
                                        double dv[DYN2B_RESTRICT 6], double da[DYN2B_RESTRICT 6])
{
    dyn2b_screw_zero(dv);
    dv[k] = sgn;
    dyn2b_cross_motion_e(v, k, sgn, da);
}

DYN2B_OUTLINE void dyn2b_derivative_outward_e(const double X[12], int k,
                                                 double sgn, double qd,
                                                 const double dvp[6],
                                                 const double dap[6],
                                                 double dv[DYN2B_RESTRICT 6], double da[DYN2B_RESTRICT 6])
{
    double t[6];
    int i;
    dyn2b_d_twist_to_child(X, dvp, dv);
    dyn2b_d_twist_to_child(X, dap, da);
    dyn2b_cross_motion_e(dv, k, sgn, t);
    for (i = 0; i < 6; ++i)
        da[i] += qd * t[i];
}

DYN2B_OUTLINE void dyn2b_derivative_seed_to_parent_e(const double X[12],
                                                        int k, double sgn,
                                                        const double F[6],
                                                        const double dF[6],
                                                        double dFp[DYN2B_RESTRICT 6])
{
    double t[6];
    int i;
    dyn2b_cross_force_e(k, sgn, F, t);
    for (i = 0; i < 6; ++i)
        t[i] += dF[i];
    dyn2b_d_wrench_to_parent(X, t, dFp);
}


/* df = M da + dv xf h + v xf (M dv), h = M v the segment's momentum (the
 * same for every column, computed once) */
DYN2B_OUTLINE void dyn2b_body_wrench_derivative_h(const double M[13],
                                                  const double v[6],
                                                  const double h[6],
                                                  const double dv[6],
                                                  const double da[6],
                                                  double df[DYN2B_RESTRICT 6])
{
    double g[6];
    dyn2b_d_inertia_mul(M, da, df);
    dyn2b_d_cross_force_add(dv, h, df);
    dyn2b_d_inertia_mul(M, dv, g);
    dyn2b_d_cross_force_add(v, g, df);
}

/* ---- a free flyer (the floating base, dyn2b/free.h): S = identity for
 * qd = [lin; ang], so column c of Pinocchio's order is the screw axis
 * e_{c+3} (c < 3) or e_{c-3}; a column term is its six columns side by side
 * (dv, da, dF: 36 = 6 columns of 6).  Tangent convention (Pinocchio's): q
 * moves by the base pose times exp(dx), so d/dx_c (X m) = (X m) x e_c. --- */

DYN2B_HOT_INLINE int dyn2b_free_axis(int c)
{
    return c < 3 ? c + 3 : c - 3;
}

/* s = S x: a [lin; ang] joint-space 6-vector as a screw [ang; lin] */
DYN2B_HOT_INLINE void dyn2b_free_screw(const double x[6], double s[DYN2B_RESTRICT 6])
{
    s[0] = x[3]; s[1] = x[4]; s[2] = x[5];
    s[3] = x[0]; s[4] = x[1]; s[5] = x[2];
}

/* Seeds of the six columns of q: with s = S qd, vp = v - s and
 * ap = a - S qdd - vp x s (the parent's twist and acceleration seen in the
 * segment), dv_c = vp x e_c, da_c = ap x e_c + dv_c x s; then the body term
 * dF_c (h = M v). */
DYN2B_OUTLINE void dyn2b_seed_position_free(const double M[13], const double v[6],
                                           const double a[6], const double h[6],
                                           const double qd[6], const double qdd[6],
                                           double dv[DYN2B_RESTRICT 36], double da[DYN2B_RESTRICT 36],
                                           double dF[DYN2B_RESTRICT 36])
{
    double s[6], sa[6], vp[6], ap[6], t[6];
    int c, i;
    dyn2b_free_screw(qd, s);
    dyn2b_free_screw(qdd, sa);
    for (i = 0; i < 6; ++i)
        vp[i] = v[i] - s[i];
    dyn2b_screw_cross_motion(vp, s, t);
    for (i = 0; i < 6; ++i)
        ap[i] = a[i] - sa[i] - t[i];
    for (c = 0; c < 6; ++c) {
        const int k = dyn2b_free_axis(c);
        dyn2b_cross_motion_e(vp, k, 1.0, dv + 6 * c);
        dyn2b_cross_motion_e(ap, k, 1.0, da + 6 * c);
        dyn2b_screw_cross_motion(dv + 6 * c, s, t);
        for (i = 0; i < 6; ++i)
            da[6 * c + i] += t[i];
        dyn2b_body_wrench_derivative_h(M, v, h, dv + 6 * c, da + 6 * c, dF + 6 * c);
    }
}

/* Seeds of the six columns of qd: dv_c = e_c, da_c = vp x e_c. */
DYN2B_OUTLINE void dyn2b_seed_velocity_free(const double M[13], const double v[6],
                                           const double h[6], const double qd[6],
                                           double dv[DYN2B_RESTRICT 36], double da[DYN2B_RESTRICT 36],
                                           double dF[DYN2B_RESTRICT 36])
{
    double s[6], vp[6];
    int c, i;
    dyn2b_free_screw(qd, s);
    for (i = 0; i < 6; ++i)
        vp[i] = v[i] - s[i];
    for (c = 0; c < 6; ++c) {
        const int k = dyn2b_free_axis(c);
        dyn2b_screw_zero(dv + 6 * c);
        dv[6 * c + k] = 1.0;
        dyn2b_cross_motion_e(vp, k, 1.0, da + 6 * c);
        dyn2b_body_wrench_derivative_h(M, v, h, dv + 6 * c, da + 6 * c, dF + 6 * c);
    }
}

/* Six columns outward at a one-DoF segment below the free flyer (its
 * derivative_outward and body term per column). */
DYN2B_OUTLINE void dyn2b_derivative_outward_block(const double X[12], const double S[6],
                                                 double qd, const double M[13],
                                                 const double v[6], const double h[6],
                                                 const double dvp[36], const double dap[36],
                                                 double dv[DYN2B_RESTRICT 36], double da[DYN2B_RESTRICT 36],
                                                 double dF[DYN2B_RESTRICT 36])
{
    int c;
    for (c = 0; c < 6; ++c) {
        dyn2b_derivative_outward(X, S, qd, dvp + 6 * c, dap + 6 * c, dv + 6 * c, da + 6 * c);
        dyn2b_body_wrench_derivative_h(M, v, h, dv + 6 * c, da + 6 * c, dF + 6 * c);
    }
}

DYN2B_OUTLINE void dyn2b_derivative_outward_e_block(const double X[12], int k, double sgn,
                                                   double qd, const double M[13],
                                                   const double v[6], const double h[6],
                                                   const double dvp[36], const double dap[36],
                                                   double dv[DYN2B_RESTRICT 36], double da[DYN2B_RESTRICT 36],
                                                   double dF[DYN2B_RESTRICT 36])
{
    int c;
    for (c = 0; c < 6; ++c) {
        dyn2b_derivative_outward_e(X, k, sgn, qd, dvp + 6 * c, dap + 6 * c, dv + 6 * c, da + 6 * c);
        dyn2b_body_wrench_derivative_h(M, v, h, dv + 6 * c, da + 6 * c, dF + 6 * c);
    }
}

/* dFp += X* dF, six columns */
DYN2B_OUTLINE void dyn2b_derivative_to_parent_acc_block(const double X[12],
                                                       const double dF[36],
                                                       double dFp[DYN2B_RESTRICT 36])
{
    int c;
    for (c = 0; c < 6; ++c)
        dyn2b_derivative_to_parent_acc(X, dF + 6 * c, dFp + 6 * c);
}

/* A one-DoF row's six entries of the free flyer's columns: row[c] = S^T dF_c */
DYN2B_INLINE void dyn2b_torque_row_block(const double S[6], const double dF[36],
                                         double *row)
{
    int c;
    for (c = 0; c < 6; ++c)
        row[c] = dyn2b_screw_dot(S, dF + 6 * c);
}

DYN2B_INLINE void dyn2b_torque_row_e_block(int k, double sgn, const double dF[36],
                                           double *row)
{
    int c;
    for (c = 0; c < 6; ++c)
        row[c] = sgn * dF[6 * c + k];
}

/* The free flyer's six rows of one column (S^T dF = [lin; ang] of dF), nv
 * apart, and its 6 x 6 block of its own columns. */
DYN2B_INLINE void dyn2b_torque_column_free(const double dF[6], double *col, int nv)
{
    int r;
    for (r = 0; r < 6; ++r)
        col[r * nv] = dF[dyn2b_free_axis(r)];
}

DYN2B_INLINE void dyn2b_torque_block_free(const double dF[36], double *out, int nv)
{
    int r, c;
    for (r = 0; r < 6; ++r)
        for (c = 0; c < 6; ++c)
            out[r * nv + c] = dF[6 * c + dyn2b_free_axis(r)];
}

/* Ainv = A^-1 for symmetric positive definite n x n A (row-major, both
 * triangles read as one): A = L L^T in L (lower triangle), then the columns
 * of L^-T L^-1.  Not positive definite (a massless subtree): NaN. */
DYN2B_OUTLINE void dyn2b_spd_inverse(int n, const double *A, double *DYN2B_RESTRICT L,
                                    double *DYN2B_RESTRICT Ainv)
{
    int i, j, k;
    for (j = 0; j < n; ++j) {
        double d = A[n * j + j];
        for (k = 0; k < j; ++k)
            d -= L[n * j + k] * L[n * j + k];
        d = sqrt(d);
        L[n * j + j] = d;
        for (i = j + 1; i < n; ++i) {
            double x = A[n * i + j];
            for (k = 0; k < j; ++k)
                x -= L[n * i + k] * L[n * j + k];
            L[n * i + j] = x / d;
        }
    }
    for (j = 0; j < n; ++j) {           /* column j: L y = e_j, then L^T x = y */
        for (i = 0; i < n; ++i) {
            double y = (i == j) ? 1.0 : 0.0;
            for (k = j; k < i; ++k)
                y -= L[n * i + k] * Ainv[n * k + j];
            Ainv[n * i + j] = i < j ? 0.0 : y / L[n * i + i];
        }
        for (i = n - 1; i >= 0; --i) {
            double x = Ainv[n * i + j];
            for (k = i + 1; k < n; ++k)
                x -= L[n * k + i] * Ainv[n * k + j];
            Ainv[n * i + j] = x / L[n * i + i];
        }
    }
}

/* ---- RNEA partial derivatives in root coordinates (rules/derivatives_world.lp):
 * screws [ang; lin] in root axes, reference point the root's origin.  B is a
 * segment's velocity variation of its body wrench, B x = [B11 x_ang;
 * 2 x_ang x f] (B[0..8] = B11 row-major, B[9..11] = f), summed over subtrees
 * like the composite inertia Y. ------------------------------------------- */

/* ov = Ad(P) v, oa = Ad(P) a, Y = P . I, the body wrench F = Y oa + ov x* (Y ov)
 * (root axes; summed over the subtree by dyn2b_world_composite_up, the composite
 * wrench); B from Y and ov: with h = Y ov = [n; f],
 * Y = [[I, [c]x], [-[c]x, m]] (c = Y[9..11] = m com),
 * B11 = -[n]x + [w]x I - I [w]x - (c u^T + u c^T - 2 (u . c) 1), ov = [w; u]. */
DYN2B_OUTLINE void dyn2b_world_body(const double P[12], const double I[13],
                                   const double v[6], const double a[6],
                                   double ov[DYN2B_RESTRICT 6], double oa[DYN2B_RESTRICT 6],
                                   double Y[DYN2B_RESTRICT 13], double B[DYN2B_RESTRICT 12],
                                   double F[DYN2B_RESTRICT 6])
{
    double h[6], C[9], uc;
    const double *w, *u, *c;
    int i, j;
    dyn2b_twist_to_parent(P, v, ov);
    dyn2b_twist_to_parent(P, a, oa);
    dyn2b_inertia_to_parent(P, I, Y);
    dyn2b_d_inertia_mul(Y, ov, h);
    dyn2b_d_inertia_mul(Y, oa, F);
    dyn2b_d_cross_force_add(ov, h, F);
    w = ov;
    u = ov + 3;
    c = Y + 9;
    for (j = 0; j < 3; ++j) {       /* column j of C = w x (column j of I) */
        const double col[3] = {Y[j], Y[3 + j], Y[6 + j]};
        double t[3];
        DYN2B_D_CROSS(w, col, t);
        C[j] = t[0];
        C[3 + j] = t[1];
        C[6 + j] = t[2];
    }
    uc = 2.0 * (u[0] * c[0] + u[1] * c[1] + u[2] * c[2]);
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            B[3 * i + j] = C[3 * i + j] + C[3 * j + i] - c[i] * u[j] - u[i] * c[j]
                         + (i == j ? uc : 0.0);
    /* - [n]x */
    B[1] += h[2];
    B[2] -= h[1];
    B[3] -= h[2];
    B[5] += h[0];
    B[6] += h[1];
    B[7] -= h[0];
    B[9] = h[3];
    B[10] = h[4];
    B[11] = h[5];
}

/* Column seeds: dv = ovp x J, da = oap x J + ovp x dv, dav = ov x J + dv. */
DYN2B_OUTLINE void dyn2b_world_seed(const double J[6], const double ovp[6],
                                   const double oap[6], const double ov[6],
                                   double dv[DYN2B_RESTRICT 6], double da[DYN2B_RESTRICT 6],
                                   double dav[DYN2B_RESTRICT 6])
{
    double t[6];
    int i;
    dyn2b_screw_cross_motion(ovp, J, dv);
    dyn2b_screw_cross_motion(oap, J, da);
    dyn2b_screw_cross_motion(ovp, dv, t);
    for (i = 0; i < 6; ++i)
        da[i] += t[i];
    dyn2b_screw_cross_motion(ov, J, dav);
    for (i = 0; i < 6; ++i)
        dav[i] += dv[i];
}

/* The same below the root (ovp = 0): dv = 0, da = oap x J, dav = ov x J. */
DYN2B_OUTLINE void dyn2b_world_seed_rest(const double J[6], const double oap[6],
                                        const double ov[6], double dv[DYN2B_RESTRICT 6],
                                        double da[DYN2B_RESTRICT 6], double dav[DYN2B_RESTRICT 6])
{
    dyn2b_screw_zero(dv);
    dyn2b_screw_cross_motion(oap, J, da);
    dyn2b_screw_cross_motion(ov, J, dav);
}

/* out += B x */
DYN2B_HOT_INLINE void dyn2b_world_b_mul_add(const double B[12], const double x[6],
                                            double out[DYN2B_RESTRICT 6])
{
    double t[3];
    out[0] += B[0] * x[0] + B[1] * x[1] + B[2] * x[2];
    out[1] += B[3] * x[0] + B[4] * x[1] + B[5] * x[2];
    out[2] += B[6] * x[0] + B[7] * x[1] + B[8] * x[2];
    DYN2B_D_CROSS(x, B + 9, t);
    out[3] += 2.0 * t[0];
    out[4] += 2.0 * t[1];
    out[5] += 2.0 * t[2];
}

/* Column wrenches of K's subtree, dFq = Y da + B dv + J x* F and
 * dFv = Y dav + B J; and K's row terms fa = Y J, bj = B^T J (angular part;
 * the linear part is zero): bj = B11^T J_ang + 2 f x J_lin. */
DYN2B_OUTLINE void dyn2b_world_force(const double J[6], const double Y[13],
                                    const double B[12], const double F[6],
                                    const double dv[6], const double da[6],
                                    const double dav[6], double dfq[DYN2B_RESTRICT 6],
                                    double dfv[DYN2B_RESTRICT 6], double fa[DYN2B_RESTRICT 6],
                                    double bj[DYN2B_RESTRICT 3])
{
    double t[3];
    dyn2b_d_inertia_mul(Y, da, dfq);
    dyn2b_world_b_mul_add(B, dv, dfq);
    dyn2b_d_cross_force_add(J, F, dfq);
    dyn2b_d_inertia_mul(Y, dav, dfv);
    dyn2b_world_b_mul_add(B, J, dfv);
    dyn2b_d_inertia_mul(Y, J, fa);
    DYN2B_D_CROSS(B + 9, J + 3, t);
    bj[0] = B[0] * J[0] + B[3] * J[1] + B[6] * J[2] + 2.0 * t[0];
    bj[1] = B[1] * J[0] + B[4] * J[1] + B[7] * J[2] + 2.0 * t[1];
    bj[2] = B[2] * J[0] + B[5] * J[1] + B[8] * J[2] + 2.0 * t[2];
}

/* Yp += Y, Bp += B, Fp += F */
DYN2B_OUTLINE void dyn2b_world_composite_up(const double Y[13], const double B[12],
                                           const double F[6], double Yp[DYN2B_RESTRICT 13],
                                           double Bp[DYN2B_RESTRICT 12], double Fp[DYN2B_RESTRICT 6])
{
    int i;
    for (i = 0; i < 13; ++i)
        Yp[i] += Y[i];
    for (i = 0; i < 12; ++i)
        Bp[i] += B[i];
    for (i = 0; i < 6; ++i)
        Fp[i] += F[i];
}

/* ---- the same for a joint of n DoF (a spherical joint, a free flyer): its n columns side by side,
 * J + 6c; dv, da, dav, dfq, dfv, fa six per column, bj three. Entries between a joint R of nr DoF
 * (rows) and K of nk (columns) are an nr x nk block, rows `stride` (nv) apart. */

DYN2B_OUTLINE void dyn2b_world_seed_n(int n, const double *J, const double ovp[6], const double oap[6],
                                     const double ov[6], double *dv, double *da, double *dav)
{
    int c;
    for (c = 0; c < n; ++c)
        dyn2b_world_seed(J + 6 * c, ovp, oap, ov, dv + 6 * c, da + 6 * c, dav + 6 * c);
}

DYN2B_OUTLINE void dyn2b_world_seed_rest_n(int n, const double *J, const double oap[6], const double ov[6],
                                          double *dv, double *da, double *dav)
{
    int c;
    for (c = 0; c < n; ++c)
        dyn2b_world_seed_rest(J + 6 * c, oap, ov, dv + 6 * c, da + 6 * c, dav + 6 * c);
}

DYN2B_OUTLINE void dyn2b_world_force_n(int n, const double *J, const double Y[13], const double B[12],
                                      const double F[6], const double *dv, const double *da,
                                      const double *dav, double *dfq, double *dfv, double *fa, double *bj)
{
    int c;
    for (c = 0; c < n; ++c)
        dyn2b_world_force(J + 6 * c, Y, B, F, dv + 6 * c, da + 6 * c, dav + 6 * c, dfq + 6 * c, dfv + 6 * c,
                          fa + 6 * c, bj + 3 * c);
}

/* R at or above K, R != K: out[i s + c] = J_i . dFq_c, out_v[i s + c] = J_i . dFv_c */
/* One DoF each (row R at or above column K): *out = J_R . dfq_K, *out_v = J_R . dfv_K */
DYN2B_INLINE void dyn2b_world_entry_up(const double J[6], const double dfq[6], const double dfv[6],
                                       double *out, double *out_v)
{
    *out = dyn2b_screw_dot(J, dfq);
    *out_v = dyn2b_screw_dot(J, dfv);
}

/* One DoF each (row R strictly below column K): *out = fa . da + bj . dv (angular part), *out_v with dav, J */
DYN2B_INLINE void dyn2b_world_entry_down(const double fa[6], const double bj[3], const double J[6],
                                         const double dv[6], const double da[6], const double dav[6],
                                         double *out, double *out_v)
{
    *out = dyn2b_screw_dot(fa, da) + dyn2b_v3_dot(bj, dv);
    *out_v = dyn2b_screw_dot(fa, dav) + dyn2b_v3_dot(bj, J);
}

DYN2B_OUTLINE void dyn2b_world_entry_up_n(int nr, int nk, const double *J, const double *dfq,
                                         const double *dfv, double *out, double *out_v, int stride)
{
    int i, c;
    for (i = 0; i < nr; ++i)
        for (c = 0; c < nk; ++c) {
            out[i * stride + c] = dyn2b_screw_dot(J + 6 * i, dfq + 6 * c);
            out_v[i * stride + c] = dyn2b_screw_dot(J + 6 * i, dfv + 6 * c);
        }
}

/* R = K: the joint's own columns turn with it too (J_c xm J_i), tau_i = J_i . F adds (J_c xm J_i) . F */
DYN2B_OUTLINE void dyn2b_world_entry_self_n(int n, const double *J, const double *dfq, const double *dfv,
                                           const double F[6], double *out, double *out_v, int stride)
{
    double t[6];
    int i, c;
    for (i = 0; i < n; ++i)
        for (c = 0; c < n; ++c) {
            dyn2b_screw_cross_motion(J + 6 * c, J + 6 * i, t);
            out[i * stride + c] = dyn2b_screw_dot(J + 6 * i, dfq + 6 * c) + dyn2b_screw_dot(t, F);
            out_v[i * stride + c] = dyn2b_screw_dot(J + 6 * i, dfv + 6 * c);
        }
}

/* R strictly below K: out[i s + c] = fa_i . da_c + bj_i . dv_c (angular part), out_v with dav_c, J_c */
DYN2B_OUTLINE void dyn2b_world_entry_down_n(int nr, int nk, const double *fa, const double *bj,
                                           const double *J, const double *dv, const double *da,
                                           const double *dav, double *out, double *out_v, int stride)
{
    int i, c;
    for (i = 0; i < nr; ++i)
        for (c = 0; c < nk; ++c) {
            out[i * stride + c] = dyn2b_screw_dot(fa + 6 * i, da + 6 * c) + dyn2b_v3_dot(bj + 3 * i, dv + 6 * c);
            out_v[i * stride + c] = dyn2b_screw_dot(fa + 6 * i, dav + 6 * c) + dyn2b_v3_dot(bj + 3 * i, J + 6 * c);
        }
}

/* ---- M^-1 (ABA on unit torques, all columns at once) ------------------- */

/* mu = -Dinv S^T F: the row entry of M^-1 before the outward correction,
 * for a column k strictly below the segment (its unit torque is elsewhere). */
DYN2B_INLINE double dyn2b_minv_u(const double S[6], double Dinv,
                                 const double F[6])
{
    return -Dinv * dyn2b_screw_dot(S, F);
}

/* dyn2b_minv_u for S = sgn e_k: -Dinv (sgn F[k]) */
DYN2B_INLINE double dyn2b_minv_u_e(int k, double sgn, double Dinv, const double F[6])
{
    return -Dinv * (sgn * F[k]);
}

/* Fp = X* (F + U mu); F NULL for the segment's own column (F = 0 there). */
DYN2B_OUTLINE void dyn2b_minv_column_to_parent(const double X[12],
                                              const double F[6],
                                              const double U[6], double mu,
                                              double Fp[DYN2B_RESTRICT 6])
{
    double t[6];
    int i;
    for (i = 0; i < 6; ++i)
        t[i] = (F ? F[i] : 0.0) + U[i] * mu;
    dyn2b_wrench_to_parent(X, t, Fp);
}

/* Outward: ap = X a_parent; m = mu - Dinv U^T ap; a = ap + S m.  Returns m,
 * the entry of M^-1.  a_parent NULL: a top segment (its parent is fixed). */
DYN2B_OUTLINE double dyn2b_minv_row(const double X[12], const double ap_[6],
                                   const double S[6], const double U[6],
                                   double Dinv, double mu, double a[DYN2B_RESTRICT 6])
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

/* The same with S = sgn e_k: U = sgn IA e_k, D = IA[k][k]. */
DYN2B_INLINE void dyn2b_minv_project_e(const double IA[36], int k, double sgn,
                                       double U[DYN2B_RESTRICT 6], double *D)
{
    int i;
    for (i = 0; i < 6; ++i)
        U[i] = sgn * IA[6 * i + k];
    *D = IA[7 * k];
}

DYN2B_OUTLINE double dyn2b_minv_row_e(const double X[12], const double ap_[6],
                                     int k, double sgn, const double U[6],
                                     double Dinv, double mu, double a[DYN2B_RESTRICT 6])
{
    double m;
    if (!ap_) {
        dyn2b_screw_zero(a);
        a[k] = sgn * mu;
        return mu;
    }
    dyn2b_twist_to_child(X, ap_, a);
    m = mu - Dinv * dyn2b_screw_dot(U, a);
    a[k] += sgn * m;
    return m;
}

/* ---- dense n x n (row-major) ------------------------------------------- */

/* C = -A B (C must not alias A or B) */
DYN2B_OUTLINE void dyn2b_mat_neg_mul(int n, const double *A, const double *B,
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

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_DERIV_H */
