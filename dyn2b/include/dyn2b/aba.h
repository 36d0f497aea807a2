/* dyn2b/aba.h -- articulated-body algorithm kernels (Featherstone, RBDA
 * ch. 7, Table 7.1) for one-DoF joints.  IA[36] is a row-major 6x6 in
 * [ang; lin] screw order; X = X_p_c (pose of body i w.r.t. its parent).
 *
 * Generated ABA = straight-line sequence of calls (lambda(i) = parent):
 *
 *   a_0 = -gravity as a twist, e.g. {0,0,0, 0,0,+9.81}; v_0 = 0
 *   outward, i = 1..N:
 *     X_i   = dyn2b_pose_compose_revolute(Xtree_i, axis_i, q_i)   (or _x/_y/_z,
 *             prismatic ...) -- the pose of body i w.r.t. lambda(i)
 *     v_i   = dyn2b_twist_to_child(X_i, v_lambda);  dyn2b_twist_add_revolute(axis, qd_i, v_i)
 *     c_i   = 0;  dyn2b_acc_add_joint_bias_revolute(v_i, axis, qd_i, c_i)
 *     IA_i  = dyn2b_abi_from_rbi(M_i)
 *     pA_i  = dyn2b_aba_bias_init(M_i, v_i, fext_i or NULL)  (= v xf M v - fext)
 *   inward, i = N..1:
 *     dyn2b_aba_project_revolute(IA_i, axis, U_i, &D_i)   U = IA S, D = S^T U
 *             (or _revolute_x/_y/_z(IA_i, U_i, &D_i), _prismatic..., or
 *              dyn2b_aba_project(IA_i, S_i, ...) with an explicit S)
 *     Dinv_i = 1 / D_i
 *     u_i    = tau_i - dyn2b_joint_torque_revolute(axis, pA_i)  (= tau - S^T pA;
 *             or dyn2b_aba_u(S_i, tau_i, pA_i))
 *     if lambda(i) != 0:
 *       dyn2b_aba_reduce(IA_i, U_i, Dinv_i, Ia)            Ia = IA - U U^T/D
 *       dyn2b_abi_to_parent_acc(X_i, Ia, IA_lambda)        IA_l += XF Ia XF^T
 *       dyn2b_aba_bias_to_parent(X_i, pA_i, Ia, c_i, U_i, u_i*Dinv_i, pA_lambda)
 *                                          pA_l += XF (pA + Ia c + U u/D)
 *   outward, i = 1..N:
 *     dyn2b_aba_accel_from_parent(X_i, a_lambda, c_i, a_i)   a = X a_l + c
 *     qdd_i = dyn2b_aba_qdd(U_i, u_i, Dinv_i, a_i)            (u - U^T a)/D
 *     dyn2b_twist_add_revolute(axis, qdd_i, a_i)              a += S qdd
 */
#ifndef DYN2B_ABA_H
#define DYN2B_ABA_H

#include "common.h"
#include "screw.h"
#include "inertia.h"

#ifdef __cplusplus
extern "C" {
#endif

/* IA = 6x6 spatial matrix of the rigid-body inertia M */
DYN2B_INLINE void dyn2b_abi_from_rbi(const double M[13], double IA[36])
{
    const double *h = M + 9;
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j) {
            IA[6 * i + j] = M[3 * i + j];
            IA[6 * (i + 3) + (j + 3)] = (i == j) ? M[12] : 0.0;
        }
    /* top-right [h]x, bottom-left [h]x^T = -[h]x */
    IA[3] = 0.0;     IA[4] = -h[2];   IA[5] = h[1];
    IA[9] = h[2];    IA[10] = 0.0;    IA[11] = -h[0];
    IA[15] = -h[1];  IA[16] = h[0];   IA[17] = 0.0;
    IA[18] = 0.0;    IA[19] = h[2];   IA[20] = -h[1];
    IA[24] = -h[2];  IA[25] = 0.0;    IA[26] = h[0];
    IA[30] = h[1];   IA[31] = -h[0];  IA[32] = 0.0;
}

/* Upper triangle (00 01 02 11 12 22) of R S R^T for the symmetric 3x3
 * block S of a row-major 6x6 at S (row stride 6); reads S's upper triangle. */
DYN2B_INLINE void dyn2b_abi_rotate_sym(const double R[9], const double *S,
                                       double out[6])
{
    double T[9];
    int i, j, k, n = 0;
    for (i = 0; i < 3; ++i)                     /* T = R S */
        for (j = 0; j < 3; ++j) {
            double t = R[3 * i] * S[j];              /* S_0j, row 0: upper */
            for (k = 1; k < 3; ++k)
                t += R[3 * i + k] * (k <= j ? S[6 * k + j] : S[6 * j + k]);
            T[3 * i + j] = t;
        }
    for (i = 0; i < 3; ++i)
        for (j = i; j < 3; ++j)
            out[n++] = T[3 * i] * R[3 * j] + T[3 * i + 1] * R[3 * j + 1]
                     + T[3 * i + 2] * R[3 * j + 2];
}

/* The translation half of dyn2b_abi_to_parent_blocks: given the rotated blocks A' (upper triangle, in
 * a), B' (full) and D' (upper triangle, d) and the offset p, F = B' + P D' and a += -(F P) + P B'^T. */
DYN2B_INLINE void dyn2b_abi_translate_blocks(const double p[3], const double B[9], double a[6],
                                             double F[9], const double d[6])
{
    double Dp[9];
    int i, j, k, n;
    for (i = 0, n = 0; i < 3; ++i)               /* D' in full */
        for (j = i; j < 3; ++j, ++n)
            Dp[3 * i + j] = Dp[3 * j + i] = d[n];
    dyn2b_m3_cross_left(p, Dp, F);               /* F = P D' + B' */
    for (k = 0; k < 9; ++k)
        F[k] += B[k];
    /* a += -(F P) + P B'^T on the upper triangle:
     * (F P)_ij = (row i of F x p)_j,  (P B'^T)_ij = (p x row j of B')_i */
    for (i = 0, n = 0; i < 3; ++i)
        for (j = i; j < 3; ++j, ++n) {
            const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
            a[n] += -(F[3 * i + j1] * p[j2] - F[3 * i + j2] * p[j1])
                  + (p[i1] * B[3 * j + i2] - p[i2] * B[3 * j + i1]);
        }
}

/* Blocks of XF IAc XF^T, XF = [[R, [p]x R], [0, R]] (wrench_to_parent), for
 * a SYMMETRIC IAc = [[A, B], [B^T, D]] (only its upper triangle is read):
 * with A' = R A R^T, B' = R B R^T, D' = R D R^T and P = [p]x the result is
 *   [[A' - F P + P B'^T, F], [F^T, D']],  F = B' + P D',
 * symmetric, so a and d are upper triangles (00 01 02 11 12 22) and F the
 * full top-right block: 21 numbers instead of the 36 of a general 6x6
 * congruence (~186 multiplies instead of ~290). */
DYN2B_INLINE void dyn2b_abi_to_parent_blocks(const double X[12],
                                             const double IAc[36],
                                             double a[6], double F[9],
                                             double d[6])
{
    double T[9], B[9];
    int i, j;
    dyn2b_abi_rotate_sym(X, IAc, a);
    dyn2b_abi_rotate_sym(X, IAc + 21, d);
    for (i = 0; i < 3; ++i)                      /* T = R Bc */
        for (j = 0; j < 3; ++j)
            T[3 * i + j] = X[3 * i] * IAc[3 + j] + X[3 * i + 1] * IAc[9 + j]
                         + X[3 * i + 2] * IAc[15 + j];
    for (i = 0; i < 3; ++i)                      /* B' = T R^T */
        for (j = 0; j < 3; ++j)
            B[3 * i + j] = T[3 * i] * X[3 * j] + T[3 * i + 1] * X[3 * j + 1]
                         + T[3 * i + 2] * X[3 * j + 2];
    dyn2b_abi_translate_blocks(X + 9, B, a, F, d);
}

/* IA = [[a, F], [F^T, d]], a and d upper triangles (00 01 02 11 12 22), written symmetric */
DYN2B_INLINE void dyn2b_abi_set_blocks(const double a[6], const double F[9], const double d[6],
                                       double IA[36])
{
    int i, j, n;
    for (i = 0, n = 0; i < 3; ++i)
        for (j = i; j < 3; ++j, ++n) {
            IA[6 * i + j] = IA[6 * j + i] = a[n];
            IA[6 * (i + 3) + j + 3] = IA[6 * (j + 3) + i + 3] = d[n];
        }
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            IA[6 * i + j + 3] = IA[6 * (j + 3) + i] = F[3 * i + j];
}

/* IAp = XF IAc XF^T for a symmetric IAc (reads its upper triangle only);
 * IAp is written symmetric. */
DYN2B_INLINE void dyn2b_abi_to_parent(const double X[12], const double IAc[36],
                                      double IAp[36])
{
    double a[6], F[9], d[6];
    dyn2b_abi_to_parent_blocks(X, IAc, a, F, d);
    dyn2b_abi_set_blocks(a, F, d, IAp);
}

/* IAp += [[a, F], [F^T, d]], a and d upper triangles (00 01 02 11 12 22), written symmetric */
DYN2B_INLINE void dyn2b_abi_acc_blocks(const double a[6], const double F[9], const double d[6],
                                       double IAp[36])
{
    int i, j, n;
    for (i = 0, n = 0; i < 3; ++i)
        for (j = i; j < 3; ++j, ++n) {
            IAp[6 * i + j] += a[n];
            IAp[6 * (i + 3) + j + 3] += d[n];
            if (j != i) {
                IAp[6 * j + i] += a[n];
                IAp[6 * (j + 3) + i + 3] += d[n];
            }
        }
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j) {
            IAp[6 * i + j + 3] += F[3 * i + j];
            IAp[6 * (j + 3) + i] += F[3 * i + j];
        }
}

/* IAp += XF IAc XF^T (sum of children's contributions at a branch);
 * IAc symmetric as for dyn2b_abi_to_parent. */
DYN2B_INLINE void dyn2b_abi_to_parent_acc(const double X[12],
                                          const double IAc[36], double IAp[36])
{
    double a[6], F[9], d[6];
    dyn2b_abi_to_parent_blocks(X, IAc, a, F, d);
    dyn2b_abi_acc_blocks(a, F, d, IAp);
}

/* Rotated blocks of R IAc R^T (as dyn2b_abi_to_parent_blocks before its translation) for R = rotation
 * about principal axis k by an angle q of cosine c and sine s, c^2 + s^2 = 1.  In the plane
 * (i, j) = (k+1, k+2) mod 3 a 2x2 block [[bii, bij], [bji, bjj]] turns as
 *   bii' = bii - t,  bjj' = bjj + t,   t = s^2 (bii - bjj) + c s (bij + bji),
 *   bij' = bij + u,  bji' = bji + u,   u = c s (bii - bjj) - s^2 (bij + bji),
 * (for a symmetric block bij' = c s (bii - bjj) + cos 2q bij); row and column k turn by q and entry kk
 * stays.  That is 9 operations per symmetric 2x2 block of A and D instead of 21, and 12 for B's
 * instead of 24: the saving rules/calls.lp asks for at a joint whose rel rotates about its own axis. */
DYN2B_INLINE void dyn2b_abi_rotate_axis_blocks(int k, double c, double s, const double IAc[36],
                                               double a[6], double B[9], double d[6])
{
    /* UT[r][t]: position of entry (r, t) in an upper triangle 00 01 02 11 12 22 */
    static const int UT[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const double ss = s * s, cs = c * s, s2 = cs + cs;  /* sin^2 q, sin 2q / 2, sin 2q */
    const double c2 = 1.0 - (ss + ss);                   /* cos 2q */
    double *out[2];
    const double *blk[2];
    int b;
    out[0] = a; out[1] = d;
    blk[0] = IAc; blk[1] = IAc + 21;
    for (b = 0; b < 2; ++b) {                            /* A and D: symmetric */
        const double *S = blk[b];
#define DYN2B_SYM_(r, t) ((r) <= (t) ? S[6 * (r) + (t)] : S[6 * (t) + (r)])
        const double sii = DYN2B_SYM_(i, i), sjj = DYN2B_SYM_(j, j), sij = DYN2B_SYM_(i, j);
        const double sik = DYN2B_SYM_(i, k), sjk = DYN2B_SYM_(j, k);
#undef DYN2B_SYM_
        const double dd = sii - sjj, t = ss * dd + s2 * sij;
        out[b][UT[i][i]] = sii - t;
        out[b][UT[j][j]] = sjj + t;
        out[b][UT[i][j]] = cs * dd + c2 * sij;
        out[b][UT[i][k]] = c * sik - s * sjk;
        out[b][UT[j][k]] = s * sik + c * sjk;
        out[b][UT[k][k]] = S[7 * k];
    }
    {                                                    /* B: full, at rows 0-2, columns 3-5 */
        const double *Bc = IAc + 3;
        const double bii = Bc[6 * i + i], bij = Bc[6 * i + j], bji = Bc[6 * j + i], bjj = Bc[6 * j + j];
        const double dd = bii - bjj, sm = bij + bji;
        const double t = ss * dd + cs * sm, u = cs * dd - ss * sm;
        B[3 * i + i] = bii - t;
        B[3 * j + j] = bjj + t;
        B[3 * i + j] = bij + u;
        B[3 * j + i] = bji + u;
        B[3 * i + k] = c * Bc[6 * i + k] - s * Bc[6 * j + k];
        B[3 * j + k] = s * Bc[6 * i + k] + c * Bc[6 * j + k];
        B[3 * k + i] = c * Bc[6 * k + i] - s * Bc[6 * k + j];
        B[3 * k + j] = s * Bc[6 * k + i] + c * Bc[6 * k + j];
        B[3 * k + k] = Bc[6 * k + k];
    }
}

/* dyn2b_abi_to_parent_acc for an X whose rotation is about principal axis k (x, y, z = 0, 1, 2): its
 * cosine and sine are read from R (c = R_ii, s = R_ji), the rest of R is taken to be the identity's.
 * The rules choose it where that holds exactly: a revolute joint about axis k whose constant offset
 * fixes axis k, its cosine and sine from dyn2b_sincos (rules/calls.lp; a continuous joint's (cos, sin)
 * are the user's and need not have c^2 + s^2 = 1). */
#define DYN2B_ABI_TO_PARENT_ACC_AXIS(name, k)                                            \
    DYN2B_INLINE void name(const double X[12], const double IAc[36], double IAp[36])      \
    {                                                                                     \
        double a[6], B[9], F[9], d[6];                                                    \
        const int i_ = ((k) + 1) % 3, j_ = ((k) + 2) % 3;                                 \
        dyn2b_abi_rotate_axis_blocks((k), X[4 * i_], X[3 * j_ + i_], IAc, a, B, d);       \
        dyn2b_abi_translate_blocks(X + 9, B, a, F, d);                                    \
        dyn2b_abi_acc_blocks(a, F, d, IAp);                                               \
    }
DYN2B_ABI_TO_PARENT_ACC_AXIS(dyn2b_abi_to_parent_acc_revolute_x, 0)
DYN2B_ABI_TO_PARENT_ACC_AXIS(dyn2b_abi_to_parent_acc_revolute_y, 1)
DYN2B_ABI_TO_PARENT_ACC_AXIS(dyn2b_abi_to_parent_acc_revolute_z, 2)
#undef DYN2B_ABI_TO_PARENT_ACC_AXIS

/* dyn2b_abi_to_parent_acc for X = Xoff R_k(q), given Xoff and the joint's cosine c and sine s (c^2 + s^2 = 1):
 * Ia is turned about axis k by the double angle (dyn2b_abi_rotate_axis_blocks), then carried through the
 * constant Xoff by the general congruence.  Where Xoff's rotation is a signed permutation the scalar form
 * finds its products by 0 and +-1 and drops them, so the second step costs only the translation; the
 * rules choose it there (rules/calls.lp). */
#define DYN2B_ABI_TO_PARENT_ACC_CS_AXIS(name, k)                                                   \
    DYN2B_INLINE void name(const double Xoff[12], double c, double s, const double IAc[36],      \
                           double IAp[36])                                                        \
    {                                                                                             \
        double a[6], B[9], d[6], Ir[36];                                                          \
        dyn2b_abi_rotate_axis_blocks((k), c, s, IAc, a, B, d);                                    \
        dyn2b_abi_set_blocks(a, B, d, Ir);                                                        \
        dyn2b_abi_to_parent_acc(Xoff, Ir, IAp);                                                   \
    }
DYN2B_ABI_TO_PARENT_ACC_CS_AXIS(dyn2b_abi_to_parent_acc_revolute_cs_x, 0)
DYN2B_ABI_TO_PARENT_ACC_CS_AXIS(dyn2b_abi_to_parent_acc_revolute_cs_y, 1)
DYN2B_ABI_TO_PARENT_ACC_CS_AXIS(dyn2b_abi_to_parent_acc_revolute_cs_z, 2)
#undef DYN2B_ABI_TO_PARENT_ACC_CS_AXIS

/* U = IA S,  D = S^T U */
DYN2B_INLINE void dyn2b_aba_project(const double IA[36], const double S[6],
                                    double U[6], double *D)
{
    int i, k;
    for (i = 0; i < 6; ++i) {
        double s = 0.0;
        for (k = 0; k < 6; ++k)
            s += IA[6 * i + k] * S[k];
        U[i] = s;
    }
    *D = dyn2b_screw_dot(S, U);
}

/* same with S = [axis; 0] */
DYN2B_INLINE void dyn2b_aba_project_revolute(const double IA[36],
                                             const double axis[3], double U[6],
                                             double *D)
{
    int i;
    for (i = 0; i < 6; ++i)
        U[i] = dyn2b_v3_dot(IA + 6 * i, axis);
    *D = dyn2b_v3_dot(axis, U);
}

/* same with S = [0; axis] */
DYN2B_INLINE void dyn2b_aba_project_prismatic(const double IA[36],
                                              const double axis[3], double U[6],
                                              double *D)
{
    int i;
    for (i = 0; i < 6; ++i)
        U[i] = dyn2b_v3_dot(IA + 6 * i + 3, axis);
    *D = dyn2b_v3_dot(axis, U + 3);
}

/* axis-aligned fast paths: U = column k of IA, D = IA[k][k]
 * (k = 0,1,2 revolute x,y,z; 3,4,5 prismatic x,y,z) */
#define DYN2B_ABA_PROJECT_AXIS(name, k)                                    \
    DYN2B_INLINE void name(const double IA[36], double U[6], double *D)    \
    {                                                                      \
        int i;                                                             \
        for (i = 0; i < 6; ++i)                                            \
            U[i] = IA[6 * i + (k)];                                        \
        *D = U[k];                                                         \
    }
DYN2B_ABA_PROJECT_AXIS(dyn2b_aba_project_revolute_x, 0)
DYN2B_ABA_PROJECT_AXIS(dyn2b_aba_project_revolute_y, 1)
DYN2B_ABA_PROJECT_AXIS(dyn2b_aba_project_revolute_z, 2)
DYN2B_ABA_PROJECT_AXIS(dyn2b_aba_project_prismatic_x, 3)
DYN2B_ABA_PROJECT_AXIS(dyn2b_aba_project_prismatic_y, 4)
DYN2B_ABA_PROJECT_AXIS(dyn2b_aba_project_prismatic_z, 5)
#undef DYN2B_ABA_PROJECT_AXIS

/* Ia = IA - U U^T Dinv  (Ia may alias IA: element-wise).  Left general on
 * purpose: the full 36-entry loop vectorises; a mirrored upper triangle
 * measured ~400 instructions more per Gen3 ABA. */
DYN2B_INLINE void dyn2b_aba_reduce(const double IA[36], const double U[6],
                                   double Dinv, double Ia[36])
{
    int i, j;
    for (i = 0; i < 6; ++i)
        for (j = 0; j < 6; ++j)
            Ia[6 * i + j] = IA[6 * i + j] - U[i] * U[j] * Dinv;
}

/* The same for a joint about or along principal axis k (U = column k of IA, D = U[k]): row and column k
 * of Ia are IA[k][j] - U[k] U[j] / D = U[j] - U[j] = 0, written as exact zeros, so that what follows
 * (the congruence to the parent, Ia c) has a zero row and column, which the scalar form drops.  The
 * other entries are IA - U w^T with w = U / D: two operations per entry instead of three, computed on
 * the upper triangle and mirrored (U_i w_j and U_j w_i are the same number only in exact arithmetic, so
 * the scalar form would otherwise compute both).  Ia may alias IA: only the upper triangle is read. */
#define DYN2B_ABA_REDUCE_AXIS(name, k)                                                     \
    DYN2B_INLINE void name(const double IA[36], const double U[6], double Dinv,            \
                           double Ia[36])                                                  \
    {                                                                                      \
        double w[6];                                                                       \
        int i, j;                                                                          \
        for (i = 0; i < 6; ++i)                                                            \
            w[i] = U[i] * Dinv;                                                            \
        for (i = 0; i < 6; ++i)                                                            \
            for (j = i; j < 6; ++j)                                                        \
                Ia[6 * i + j] = Ia[6 * j + i] = IA[6 * i + j] - U[i] * w[j];               \
        for (i = 0; i < 6; ++i)                                                            \
            Ia[6 * i + (k)] = Ia[6 * (k) + i] = 0.0;                                       \
    }
DYN2B_ABA_REDUCE_AXIS(dyn2b_aba_reduce_revolute_x, 0)
DYN2B_ABA_REDUCE_AXIS(dyn2b_aba_reduce_revolute_y, 1)
DYN2B_ABA_REDUCE_AXIS(dyn2b_aba_reduce_revolute_z, 2)
DYN2B_ABA_REDUCE_AXIS(dyn2b_aba_reduce_prismatic_x, 3)
DYN2B_ABA_REDUCE_AXIS(dyn2b_aba_reduce_prismatic_y, 4)
DYN2B_ABA_REDUCE_AXIS(dyn2b_aba_reduce_prismatic_z, 5)
#undef DYN2B_ABA_REDUCE_AXIS

/* pA = v xf (M v) - fext; fext (in body coordinates) may be NULL */
DYN2B_INLINE void dyn2b_aba_bias_init(const double M[13], const double v[6],
                                      const double fext[6], double pA[6])
{
    double mv[6];
    int i;
    dyn2b_inertia_mul_twist(M, v, mv);
    dyn2b_screw_cross_force(v, mv, pA);
    if (fext)
        for (i = 0; i < 6; ++i)
            pA[i] -= fext[i];
}

/* u = tau - S^T pA */
DYN2B_INLINE double dyn2b_aba_u(const double S[6], double tau,
                                const double pA[6])
{
    return tau - dyn2b_screw_dot(S, pA);
}

/* pAp += XF (pA + Ia c + U uDinv), uDinv = u / D */
DYN2B_INLINE void dyn2b_aba_bias_to_parent(const double X[12],
                                           const double pA[6],
                                           const double Ia[36],
                                           const double c[6],
                                           const double U[6], double uDinv,
                                           double pAp[6])
{
    double pa[6];
    int i, k;
    for (i = 0; i < 6; ++i) {
        double s = pA[i] + U[i] * uDinv;
        for (k = 0; k < 6; ++k)
            s += Ia[6 * i + k] * c[k];
        pa[i] = s;
    }
    dyn2b_wrench_to_parent_acc(X, pa, pAp);
}

/* a = X a_parent + c  (a_parent in the parent's frame) */
DYN2B_INLINE void dyn2b_aba_accel_from_parent(const double X[12],
                                              const double ap[6],
                                              const double c[6], double a[6])
{
    int i;
    dyn2b_twist_to_child(X, ap, a);
    for (i = 0; i < 6; ++i)
        a[i] += c[i];
}

/* qdd = (u - U^T a) Dinv */
DYN2B_INLINE double dyn2b_aba_qdd(const double U[6], double u, double Dinv,
                                  const double a[6])
{
    return (u - dyn2b_screw_dot(U, a)) * Dinv;
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_ABA_H */
