/* dyn2b/grasps.h -- a grasped object's wrench shared by its grasps (inverse dynamics of closed chains).
 *
 * n grasps hold one object. w: the wrench the object's motion needs, in its segment frame. map holds
 * three constant blocks, row-major, one after the other (the generator folds them from the grasp
 * frames' fixed poses in the object's segment):
 *   P (6n x 6)   the minimum-norm distribution G^+,
 *   Q (6n x 6n)  the projection I - G^+ G onto the wrenches that leave the object at rest,
 *   G (6 x 6n)   grasp k's wrench (in its frame's axes, about its origin: [torque; force]) moved to the
 *                segment frame (a point contact's torque columns are zero).
 *   lambda = P w + Q lambda_int;   w -= G lambda (what the grasps cannot carry stays in w).
 * lambda and lambda_int are n wrenches back to back; lambda must not alias the other arguments. */
#ifndef DYN2B_GRASPS_H
#define DYN2B_GRASPS_H

#include "common.h"
#include "free.h"
#include "pose.h"
#include "screw.h"

#ifdef __cplusplus
extern "C" {
#endif

DYN2B_INLINE void dyn2b_grasp_distribute(int n, const double *map, const double *lambda_int, double w[6],
                                         double *lambda)
{
    const double *P = map, *Q = map + 36 * n, *G = map + 36 * n + 36 * n * n;
    const int m = 6 * n;
    int i, j;
    for (i = 0; i < m; ++i) {
        double s = 0.0;
        for (j = 0; j < 6; ++j)
            s += P[6 * i + j] * w[j];
        for (j = 0; j < m; ++j)
            s += Q[m * i + j] * lambda_int[j];
        lambda[i] = s;
    }
    for (i = 0; i < 6; ++i) {
        double s = 0.0;
        for (j = 0; j < m; ++j)
            s += G[m * i + j] * lambda[j];
        w[i] -= s;
    }
}

/* -- a grasp's constraint rows as one block (hybrid dynamics, rules/grasp_blocks.lp) ----------------
 * D: n wrenches side by side (6 n, screw order [torque; force]), the block's constraint forces at a
 * segment; sd: their joint-space values S^T D at a one-DoF joint (in the joint's +axis coordinate,
 * as dyn2b/aba.h's u and D^-1); U = IA S, dinv = 1 / D, or at a free flyer L the Cholesky factor of IA.
 * x, x1, x2: the block's first row in the m-row constraint system. */

/* e[x..] += D^T bias + sd dinv (ut - U . bias) */
DYN2B_INLINE void dyn2b_block_energy(int n, const double *D, const double *sd, const double bias[6],
                                     const double U[6], double dinv, double ut, double *e)
{
    const double r = dinv * (ut - dyn2b_screw_dot(U, bias));
    int j;
    for (j = 0; j < n; ++j)
        e[j] += dyn2b_screw_dot(D + 6 * j, bias) + sd[j] * r;
}

/* e[x..] += D^T IA^-1 ut (a free flyer) */
DYN2B_INLINE void dyn2b_block_energy_free(int n, const double *D, const double L[36], const double ut[6],
                                          double *e)
{
    double y[6];
    int j;
    dyn2b_chol6_solve(L, ut, y);
    for (j = 0; j < n; ++j)
        e[j] += dyn2b_screw_dot(D + 6 * j, y);
}

/* e[x..] += D^T acc (the root's acceleration) */
DYN2B_INLINE void dyn2b_block_energy_root(int n, const double *D, const double acc[6], double *e)
{
    int j;
    for (j = 0; j < n; ++j)
        e[j] += dyn2b_screw_dot(D + 6 * j, acc);
}

/* Lm[(x1 + a) m + x2 + b] and Lm[(x2 + b) m + x1 + a] += sd1[a] dinv sd2[b]: two instances */
DYN2B_INLINE void dyn2b_block_coupling(int n1, int n2, const double *sd1, const double *sd2, double dinv,
                                       double *Lm, int m, int x1, int x2)
{
    int a, b;
    for (a = 0; a < n1; ++a) {
        const double s = sd1[a] * dinv;
        for (b = 0; b < n2; ++b) {
            const double l = s * sd2[b];
            Lm[(x1 + a) * m + x2 + b] += l;
            Lm[(x2 + b) * m + x1 + a] += l;
        }
    }
}

/* Lm[(x + a) m + x + b] += sd[a] dinv sd[b]: an instance with itself */
DYN2B_INLINE void dyn2b_block_coupling_diagonal(int n, const double *sd, double dinv, double *Lm, int m, int x)
{
    int a, b;
    for (a = 0; a < n; ++a)
        for (b = 0; b < n; ++b)
            Lm[(x + a) * m + x + b] += sd[a] * dinv * sd[b];
}

/* the same at a free flyer: D1_a^T IA^-1 D2_b */
DYN2B_INLINE void dyn2b_block_coupling_free(int n1, int n2, const double *D1, const double *D2,
                                            const double L[36], double *Lm, int m, int x1, int x2)
{
    double y[6];
    int a, b;
    for (b = 0; b < n2; ++b) {
        dyn2b_chol6_solve(L, D2 + 6 * b, y);
        for (a = 0; a < n1; ++a) {
            const double l = dyn2b_screw_dot(D1 + 6 * a, y);
            Lm[(x1 + a) * m + x2 + b] += l;
            Lm[(x2 + b) * m + x1 + a] += l;
        }
    }
}

DYN2B_INLINE void dyn2b_block_coupling_free_diagonal(int n, const double *D, const double L[36], double *Lm,
                                                     int m, int x)
{
    double y[6];
    int a, b;
    for (b = 0; b < n; ++b) {
        dyn2b_chol6_solve(L, D + 6 * b, y);
        for (a = 0; a < n; ++a)
            Lm[(x + a) * m + x + b] += dyn2b_screw_dot(D + 6 * a, y);
    }
}

/* out_j = X^* (D_j - sd[j] dinv U): the block's forces one segment up */
DYN2B_INLINE void dyn2b_block_to_parent(int n, const double X[12], const double *D, const double *sd,
                                        const double U[6], double dinv, double *out)
{
    double t[6];
    int i, j;
    for (j = 0; j < n; ++j) {
        const double s = sd[j] * dinv;
        for (i = 0; i < 6; ++i)
            t[i] = D[6 * j + i] - s * U[i];
        dyn2b_wrench_to_parent(X, t, out + 6 * j);
    }
}

/* *uc += sd . nu[x..];  a free flyer: uc (6) += D nu[x..] */
DYN2B_INLINE void dyn2b_block_u(int n, const double *sd, const double *nu, double *uc)
{
    int j;
    for (j = 0; j < n; ++j)
        *uc += sd[j] * nu[j];
}

DYN2B_INLINE void dyn2b_block_u_free(int n, const double *D, const double *nu, double uc[6])
{
    int i, j;
    for (j = 0; j < n; ++j)
        for (i = 0; i < 6; ++i)
            uc[i] += D[6 * j + i] * nu[j];
}

/* the cut's wrt side: out_j = -X^* d_j, X the pose of the grasp frame O w.r.t. W's segment (from the
 * poses w.r.t. the root), d_j the unit wrenches in O's axes */
DYN2B_INLINE void dyn2b_grasp_cut_directions(int n, const double Xseg[12], const double Xof[12],
                                             const double *d, double *out)
{
    double X[12], t[6];
    int i, j;
    dyn2b_pose_compose_inverse(Xseg, Xof, X);
    for (j = 0; j < n; ++j) {
        dyn2b_wrench_to_parent(X, d + 6 * j, t);
        for (i = 0; i < 6; ++i)
            out[6 * j + i] = -t[i];
    }
}

/* the rows' right-hand side: rhs_j = d_j . (v_O x (v_O - X_OW v_W)) (dyn2b_loop drift, loops.lp) */
DYN2B_INLINE void dyn2b_grasp_drift(int n, const double Xw[12], const double Xo[12], const double vo[6],
                                    const double vw[6], const double *d, double *rhs)
{
    double X[12], v[6], rel[6], c[6];
    int i, j;
    dyn2b_pose_compose_inverse(Xw, Xo, X);      /* O w.r.t. W */
    dyn2b_twist_to_child(X, vw, v);
    for (i = 0; i < 6; ++i)
        rel[i] = vo[i] - v[i];
    dyn2b_screw_cross_motion(vo, rel, c);
    for (j = 0; j < n; ++j)
        rhs[j] = dyn2b_screw_dot(d + 6 * j, c);
}

/* -- the grasps' KKT system (rules/policy_closed_chain.lp, closed_chain: kkt) ---------------------------
 * dw: the rows' unit wrenches in root coordinates (root origin), n side by side; col: a joint's motion
 * columns in root coordinates (cols of them, [angular; linear]); Jc is m x stride, row-major. */

/* out_j = X*_{root<-O} d_j */
DYN2B_INLINE void dyn2b_kkt_directions(int n, const double Xo[12], const double *d, double *out)
{
    int j;
    for (j = 0; j < n; ++j)
        dyn2b_wrench_to_parent(Xo, d + 6 * j, out + 6 * j);
}

/* Jc[(x + j) * stride + c] += sign dw_j . col_c, jc pointing at the joint's first column in row 0 */
DYN2B_INLINE void dyn2b_kkt_entry(int n, int cols, const double *dw, const double *col, double sign,
                                  double *jc, int x, int stride)
{
    int j, c;
    for (j = 0; j < n; ++j)
        for (c = 0; c < cols; ++c)
            jc[(x + j) * stride + c] += sign * dyn2b_screw_dot(dw + 6 * j, col + 6 * c);
}

/* r_j = d_j . (v_O x (v_O - X_OW v_W)) - d_j . (a_O - X_OW a_W): the rows' drift less their
 * acceleration in the unconstrained motion; a_O, a_W moved from their segments' accelerations. */
DYN2B_INLINE void dyn2b_kkt_residual(int n, const double *d, const double Xo[12], const double Xw[12],
                                     const double Xro[12], const double Xrw[12], const double a_ro[6],
                                     const double a_rw[6], const double vo[6], const double vw[6], double *r)
{
    double X[12], ao[6], aw[6], t[6], v[6], e[6], rel[6], c[6];
    int i, j;
    dyn2b_pose_compose_inverse(Xro, Xo, X);      /* O w.r.t. its segment */
    dyn2b_twist_to_child(X, a_ro, ao);
    dyn2b_pose_compose_inverse(Xrw, Xw, X);      /* W w.r.t. its segment */
    dyn2b_twist_to_child(X, a_rw, aw);
    dyn2b_pose_compose_inverse(Xw, Xo, X);       /* O w.r.t. W */
    dyn2b_twist_to_child(X, aw, t);
    dyn2b_twist_to_child(X, vw, v);
    for (i = 0; i < 6; ++i) {
        e[i] = ao[i] - t[i];
        rel[i] = vo[i] - v[i];
    }
    dyn2b_screw_cross_motion(vo, rel, c);
    for (j = 0; j < n; ++j)
        r[j] = dyn2b_screw_dot(d + 6 * j, c) - dyn2b_screw_dot(d + 6 * j, e);
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_GRASPS_H */
