/* dyn2b/wholebody.h -- whole-body quantities: composite inertias (CRBA), Jacobian columns and the
 * centre of mass.  Screws angular first as everywhere in dyn2b; the Jacobians that leave here
 * are stored in Pinocchio's row order [linear (3); angular (3)], one column at a time into a
 * row-major matrix with `stride` columns. */
#ifndef DYN2B_WHOLEBODY_H
#define DYN2B_WHOLEBODY_H

#include "common.h"
#include "screw.h"
#include "inertia.h"

#ifdef __cplusplus
extern "C" {
#endif

/* B = A (13 numbers of a rigid-body inertia) */
DYN2B_INLINE void dyn2b_inertia_copy(const double A[13], double B[13])
{
    int i;
    for (i = 0; i < 13; ++i)
        B[i] = A[i];
}

/* Mp += Mc expressed in the parent (X = X_p_c): the composite-inertia step of CRBA. As
 * dyn2b_inertia_to_parent, but R I R^T and the parallel-axis terms only for the upper triangle
 * (I is symmetric), mirrored. */
DYN2B_INLINE void dyn2b_inertia_to_parent_acc(const double X[12],
                                              const double Mc[13], double Mp[13])
{
    const double *p = X + 9;
    const double m = Mc[12];
    double T[9], h[3], d;
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            T[3 * i + j] = X[3 * i] * Mc[j] + X[3 * i + 1] * Mc[3 + j] + X[3 * i + 2] * Mc[6 + j];
    dyn2b_m3_mul_v(X, Mc + 9, h);
    d = m * dyn2b_v3_dot(p, p) + 2.0 * dyn2b_v3_dot(h, p);
    for (i = 0; i < 3; ++i)
        for (j = i; j < 3; ++j) {
            const double v = T[3 * i] * X[3 * j] + T[3 * i + 1] * X[3 * j + 1] + T[3 * i + 2] * X[3 * j + 2]
                           + (i == j ? d : 0.0) - m * p[i] * p[j] - p[i] * h[j] - h[i] * p[j];
            Mp[3 * i + j] += v;
            if (j != i)
                Mp[3 * j + i] += v;
        }
    for (i = 0; i < 3; ++i)
        Mp[9 + i] += h[i] + m * p[i];
    Mp[12] += m;
}

/* f = M S for a joint's motion subspace S (its column of the 6x6 inertia, the CRBA column force):
 * revolute S = [a; 0]: f = [I a; a x h];  prismatic S = [0; a]: f = [h x a; m a].
 * Explicit kernels: the compiler may not fold M times a constant unit vector (x * 0.0 is not 0 in IEEE). */
DYN2B_INLINE void dyn2b_inertia_column_revolute(const double axis[3], const double M[13], double f[6])
{
    dyn2b_m3_mul_v(M, axis, f);
    dyn2b_v3_cross(axis, M + 9, f + 3);
}

DYN2B_INLINE void dyn2b_inertia_column_prismatic(const double axis[3], const double M[13], double f[6])
{
    dyn2b_v3_cross(M + 9, axis, f);
    f[3] = M[12] * axis[0];
    f[4] = M[12] * axis[1];
    f[5] = M[12] * axis[2];
}

/* e_x, e_y, e_z: column k of I; e_k x h */
DYN2B_INLINE void dyn2b_inertia_column_revolute_x(const double M[13], double f[6])
{
    f[0] = M[0]; f[1] = M[3]; f[2] = M[6];
    f[3] = 0.0; f[4] = -M[11]; f[5] = M[10];
}

DYN2B_INLINE void dyn2b_inertia_column_revolute_y(const double M[13], double f[6])
{
    f[0] = M[1]; f[1] = M[4]; f[2] = M[7];
    f[3] = M[11]; f[4] = 0.0; f[5] = -M[9];
}

DYN2B_INLINE void dyn2b_inertia_column_revolute_z(const double M[13], double f[6])
{
    f[0] = M[2]; f[1] = M[5]; f[2] = M[8];
    f[3] = -M[10]; f[4] = M[9]; f[5] = 0.0;
}

/* h x e_k; m e_k */
DYN2B_INLINE void dyn2b_inertia_column_prismatic_x(const double M[13], double f[6])
{
    f[0] = 0.0; f[1] = M[11]; f[2] = -M[10];
    f[3] = M[12]; f[4] = 0.0; f[5] = 0.0;
}

DYN2B_INLINE void dyn2b_inertia_column_prismatic_y(const double M[13], double f[6])
{
    f[0] = -M[11]; f[1] = 0.0; f[2] = M[9];
    f[3] = 0.0; f[4] = M[12]; f[5] = 0.0;
}

DYN2B_INLINE void dyn2b_inertia_column_prismatic_z(const double M[13], double f[6])
{
    f[0] = M[10]; f[1] = -M[9]; f[2] = 0.0;
    f[3] = 0.0; f[4] = 0.0; f[5] = M[12];
}

/* f = -f (a joint walked backwards: S = -S) */
DYN2B_INLINE void dyn2b_screw_negate(double f[6])
{
    int i;
    for (i = 0; i < 6; ++i)
        f[i] = -f[i];
}

/* col = Ad(X) S: a joint's motion subspace S, in its frame, seen from the frame X is expressed in
 * (its root): revolute S = [a; 0] -> [R a; p x R a];  prismatic S = [0; a] -> [0; R a]. */
DYN2B_INLINE void dyn2b_joint_column_revolute(const double axis[3], const double X[12], double col[6])
{
    dyn2b_m3_mul_v(X, axis, col);
    dyn2b_v3_cross(X + 9, col, col + 3);
}

DYN2B_INLINE void dyn2b_joint_column_prismatic(const double axis[3], const double X[12], double col[6])
{
    col[0] = col[1] = col[2] = 0.0;
    dyn2b_m3_mul_v(X, axis, col + 3);
}

#define DYN2B_JOINT_COLUMN_AXIS(k, c)                                                   \
    DYN2B_INLINE void dyn2b_joint_column_revolute_##k(const double X[12], double col[6])  \
    {                                                                                   \
        col[0] = X[(c)]; col[1] = X[3 + (c)]; col[2] = X[6 + (c)];                      \
        dyn2b_v3_cross(X + 9, col, col + 3);                                            \
    }                                                                                   \
    DYN2B_INLINE void dyn2b_joint_column_prismatic_##k(const double X[12], double col[6]) \
    {                                                                                   \
        col[0] = col[1] = col[2] = 0.0;                                                 \
        col[3] = X[(c)]; col[4] = X[3 + (c)]; col[5] = X[6 + (c)];                      \
    }
DYN2B_JOINT_COLUMN_AXIS(x, 0)
DYN2B_JOINT_COLUMN_AXIS(y, 1)
DYN2B_JOINT_COLUMN_AXIS(z, 2)
#undef DYN2B_JOINT_COLUMN_AXIS

/* Store twist t = [w; v] as a Jacobian column [v; w]: out[k * stride], k = 0..5 */
DYN2B_INLINE void dyn2b_jacobian_store(const double t[6], double *out, int stride)
{
    out[0] = t[3];
    out[stride] = t[4];
    out[2 * stride] = t[5];
    out[3 * stride] = t[0];
    out[4 * stride] = t[1];
    out[5 * stride] = t[2];
}

/* World: the column as it is (root axes, root origin). */
DYN2B_INLINE void dyn2b_jacobian_column_world(const double col[6], double *out, int stride)
{
    dyn2b_jacobian_store(col, out, stride);
}

/* Local, world aligned: root axes, reference point F's origin p (X = pose of F):
 * v_F = v + w x p. */
DYN2B_INLINE void dyn2b_jacobian_column_local_world_aligned(const double col[6], const double X[12],
                                                            double *out, int stride)
{
    double t[6];
    dyn2b_v3_cross(col, X + 9, t + 3);
    t[0] = col[0];
    t[1] = col[1];
    t[2] = col[2];
    t[3] += col[3];
    t[4] += col[4];
    t[5] += col[5];
    dyn2b_jacobian_store(t, out, stride);
}

/* Local: F's axes and origin (X = pose of F w.r.t. the root). */
DYN2B_INLINE void dyn2b_jacobian_column_local(const double col[6], const double X[12],
                                              double *out, int stride)
{
    double t[6];
    dyn2b_twist_to_child(X, col, t);
    dyn2b_jacobian_store(t, out, stride);
}

/* s = [R h + m p; m]: first moment of mass and mass of inertia M (in frame X) in root axes */
DYN2B_INLINE void dyn2b_com_segment(const double X[12], const double M[13], double s[4])
{
    dyn2b_m3_mul_v(X, M + 9, s);
    s[0] += M[12] * X[9];
    s[1] += M[12] * X[10];
    s[2] += M[12] * X[11];
    s[3] = M[12];
}

/* sp += sc */
DYN2B_INLINE void dyn2b_com_add(const double sc[4], double sp[4])
{
    sp[0] += sc[0];
    sp[1] += sc[1];
    sp[2] += sc[2];
    sp[3] += sc[3];
}

/* com = h / m, mass = m of the sums s = [h; m] (NaN without mass) */
DYN2B_INLINE void dyn2b_com_total(const double s[4], double com[3], double mass[1])
{
    com[0] = s[0] / s[3];
    com[1] = s[1] / s[3];
    com[2] = s[2] / s[3];
    mass[0] = s[3];
}

/* Column of Jcom for a joint with root-frame column col = [w; v] supporting the bodies whose sums
 * are s = [h; m]: (m v + w x h) / mass, stored at out[k * stride], k = 0..2 */
DYN2B_INLINE void dyn2b_com_column(const double col[6], const double s[4], const double mass[1],
                                   double *out, int stride)
{
    double t[3];
    const double r = 1.0 / mass[0];
    dyn2b_v3_cross(col, s, t);
    out[0] = (s[3] * col[3] + t[0]) * r;
    out[stride] = (s[3] * col[4] + t[1]) * r;
    out[2 * stride] = (s[3] * col[5] + t[2]) * r;
}

/* ---- a free flyer (Pinocchio's JointModelFreeFlyer): qd = [linear; angular], so its motion subspace
 * S = [0 I; I 0] maps unit qd[k] to the twist [0; e_k] (k < 3: a prismatic joint along e_k) or
 * [e_(k-3); 0] (k >= 3: a revolute one). Its six columns are those one-DoF kernels, side by side. */

/* F = Ic S: six wrenches F[6k .. 6k+5] */
DYN2B_INLINE void dyn2b_inertia_column_free(const double M[13], double F[36])
{
    dyn2b_inertia_column_prismatic_x(M, F);
    dyn2b_inertia_column_prismatic_y(M, F + 6);
    dyn2b_inertia_column_prismatic_z(M, F + 12);
    dyn2b_inertia_column_revolute_x(M, F + 18);
    dyn2b_inertia_column_revolute_y(M, F + 24);
    dyn2b_inertia_column_revolute_z(M, F + 30);
}

/* F = Ic S for a spherical joint (S = [I3; 0]): three wrenches, those of revolute joints about x, y, z */
DYN2B_INLINE void dyn2b_inertia_column_spherical(const double M[13], double F[18])
{
    dyn2b_inertia_column_revolute_x(M, F);
    dyn2b_inertia_column_revolute_y(M, F + 6);
    dyn2b_inertia_column_revolute_z(M, F + 12);
}

/* M's entries between a one-DoF joint (row `row`) and a free flyer that supports it: S^T f, the
 * 6-vector [force; torque] of wrench f, written along the row (row[k]) and down the column (col[k nv]) */
DYN2B_INLINE void dyn2b_mass_entry_free(const double f[6], double *row, double *col, int nv)
{
    row[0] = col[0] = f[3];
    row[1] = col[nv] = f[4];
    row[2] = col[2 * nv] = f[5];
    row[3] = col[3 * nv] = f[0];
    row[4] = col[4 * nv] = f[1];
    row[5] = col[5 * nv] = f[2];
}

/* The free flyer's 6 x 6 diagonal block S^T Ic S from F = Ic S: out[i nv + k] = (S^T F_k)[i] */
DYN2B_INLINE void dyn2b_mass_block_free(const double F[36], double *out, int nv)
{
    int i, k;
    for (k = 0; k < 6; ++k)
        for (i = 0; i < 3; ++i) {
            out[i * nv + k] = F[6 * k + 3 + i];
            out[(i + 3) * nv + k] = F[6 * k + i];
        }
}

/* Ad(X) S: the free flyer's six columns col[6k .. 6k+5] in root axes and origin */
DYN2B_INLINE void dyn2b_joint_column_free(const double X[12], double col[36])
{
    dyn2b_joint_column_prismatic_x(X, col);
    dyn2b_joint_column_prismatic_y(X, col + 6);
    dyn2b_joint_column_prismatic_z(X, col + 12);
    dyn2b_joint_column_revolute_x(X, col + 18);
    dyn2b_joint_column_revolute_y(X, col + 24);
    dyn2b_joint_column_revolute_z(X, col + 30);
}

/* Ad(X) S for a spherical joint (S = [I3; 0]): its three columns col[6k .. 6k+5], k = x, y, z, those of
 * revolute joints about the child frame's axes */
DYN2B_INLINE void dyn2b_joint_column_spherical(const double X[12], double col[18])
{
    dyn2b_joint_column_revolute_x(X, col);
    dyn2b_joint_column_revolute_y(X, col + 6);
    dyn2b_joint_column_revolute_z(X, col + 12);
}

/* Six Jacobian (or Jcom) columns of a free flyer, side by side from out */
DYN2B_INLINE void dyn2b_jacobian_columns_free_world(const double col[36], double *out, int stride)
{
    int k;
    for (k = 0; k < 6; ++k)
        dyn2b_jacobian_column_world(col + 6 * k, out + k, stride);
}
DYN2B_INLINE void dyn2b_jacobian_columns_free_local_world_aligned(const double col[36], const double X[12],
                                                                  double *out, int stride)
{
    int k;
    for (k = 0; k < 6; ++k)
        dyn2b_jacobian_column_local_world_aligned(col + 6 * k, X, out + k, stride);
}
DYN2B_INLINE void dyn2b_jacobian_columns_free_local(const double col[36], const double X[12],
                                                    double *out, int stride)
{
    int k;
    for (k = 0; k < 6; ++k)
        dyn2b_jacobian_column_local(col + 6 * k, X, out + k, stride);
}
DYN2B_INLINE void dyn2b_com_columns_free(const double col[36], const double s[4], const double mass[1],
                                        double *out, int stride)
{
    int k;
    for (k = 0; k < 6; ++k)
        dyn2b_com_column(col + 6 * k, s, mass, out + k, stride);
}

/* ---- a spherical joint (dyn2b/spherical.h): S = [I3; 0], three revolute columns about the joint
 * frame's x, y, z axes; and the Jacobian and Jcom columns of any joint of n DoF, side by side. */

DYN2B_INLINE void dyn2b_jacobian_columns_n_world(int n, const double *col, double *out, int stride)
{
    int k;
    for (k = 0; k < n; ++k)
        dyn2b_jacobian_column_world(col + 6 * k, out + k, stride);
}
DYN2B_INLINE void dyn2b_jacobian_columns_n_local_world_aligned(int n, const double *col, const double X[12],
                                                               double *out, int stride)
{
    int k;
    for (k = 0; k < n; ++k)
        dyn2b_jacobian_column_local_world_aligned(col + 6 * k, X, out + k, stride);
}
DYN2B_INLINE void dyn2b_jacobian_columns_n_local(int n, const double *col, const double X[12], double *out,
                                                 int stride)
{
    int k;
    for (k = 0; k < n; ++k)
        dyn2b_jacobian_column_local(col + 6 * k, X, out + k, stride);
}
DYN2B_INLINE void dyn2b_com_columns_n(int n, const double *col, const double s[4], const double mass[1],
                                      double *out, int stride)
{
    int k;
    for (k = 0; k < n; ++k)
        dyn2b_com_column(col + 6 * k, s, mass, out + k, stride);
}

/* out_k = X* in_k for n wrenches side by side (a joint's column forces carried inward) */
DYN2B_INLINE void dyn2b_wrench_to_parent_n(int n, const double X[12], const double *in, double *out)
{
    int k;
    for (k = 0; k < n; ++k)
        dyn2b_wrench_to_parent(X, in + 6 * k, out + 6 * k);
}

/* M's entries between the n DoF of a joint R (its column forces F_k, rows R_k) and a spherical joint A
 * that supports it (S_A = [I3; 0]: the torque of F_k): row[k nv + i] = col[i nv + k] = F_k[i] */
DYN2B_INLINE void dyn2b_mass_entries_spherical(int n, const double *F, double *row, double *col, int nv)
{
    int i, k;
    for (k = 0; k < n; ++k)
        for (i = 0; i < 3; ++i)
            row[k * nv + i] = col[i * nv + k] = F[6 * k + i];
}

/* A spherical joint's 3 x 3 diagonal block S^T Ic S from F = Ic S: out[k nv + i] = F_k[i] */
DYN2B_INLINE void dyn2b_mass_block_spherical(const double F[18], double *out, int nv)
{
    int i, k;
    for (k = 0; k < 3; ++k)
        for (i = 0; i < 3; ++i)
            out[k * nv + i] = F[6 * k + i];
}

/* The same with a free flyer A (S_A^T F_k = [force; torque] of F_k): row[k nv + i] = col[i nv + k] */
DYN2B_INLINE void dyn2b_mass_entries_free(int n, const double *F, double *row, double *col, int nv)
{
    int i, k;
    for (k = 0; k < n; ++k)
        for (i = 0; i < 3; ++i) {
            row[k * nv + i] = col[i * nv + k] = F[6 * k + 3 + i];
            row[k * nv + 3 + i] = col[(3 + i) * nv + k] = F[6 * k + i];
        }
}

/* out[i stride] += k in[i], i < rows: a mimic follower's column (in, rows one apart) added, times its
 * multiplier k, onto its leader's column of a row-major matrix; with stride 1, a spherical joint's
 * 3-vector driver terms (sd, ut, uc) added onto one another */
DYN2B_INLINE void dyn2b_column_scale_add(int rows, double k, const double *in, double *out, int stride)
{
    int i;
    for (i = 0; i < rows; ++i)
        out[i * stride] += k * in[i];
}
#ifdef __cplusplus
}
#endif

#endif /* DYN2B_WHOLEBODY_H */
