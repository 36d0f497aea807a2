/* dyn2b/regressor.h -- the body wrench as a linear map of the body's ten inertial parameters
 * (the joint-torque regressor, tau = Y pi).
 *
 * Parameters of one body, about its frame's ORIGIN and in its axes, in Pinocchio's order
 * (Inertia::toDynamicParameters):
 *   pi = [m, hx, hy, hz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]      h = m c, I about the origin
 * With twist v = [w; u] and acceleration a = [al; ad] (screw order [ang; lin]), the RNEA body wrench
 *   n = I al + w x I w + h x (ad + w x u)
 *   f = m (ad + w x u) + al x h + w x (w x h)
 * is linear in pi: f = A(v, a) pi. A is stored as ten wrenches side by side, column j at A + 6 j. */
#ifndef DYN2B_REGRESSOR_H
#define DYN2B_REGRESSOR_H

#include "common.h"
#include "joint.h"
#include "screw.h"

#ifdef __cplusplus
extern "C" {
#endif

DYN2B_INLINE void dyn2b_body_regressor(const double v[6], const double a[6], double A[60])
{
    const double *w = v, *al = a;
    double b[3], e[3], h[3], t[3], s[3];
    int j, k;
    for (j = 0; j < 60; ++j)
        A[j] = 0.0;
    /* b = ad + w x u: the linear acceleration term of m and of h */
    dyn2b_v3_cross(w, v + 3, b);
    b[0] += a[3];
    b[1] += a[4];
    b[2] += a[5];
    /* m: n = 0, f = b */
    A[3] = b[0];
    A[4] = b[1];
    A[5] = b[2];
    /* h along e_k: n = e_k x b, f = al x e_k + w x (w x e_k) */
    for (k = 0; k < 3; ++k) {
        e[0] = e[1] = e[2] = 0.0;
        e[k] = 1.0;
        dyn2b_v3_cross(e, b, A + 6 * (1 + k));
        dyn2b_v3_cross(al, e, A + 6 * (1 + k) + 3);
        dyn2b_v3_cross(w, e, t);
        dyn2b_v3_cross(w, t, s);
        A[6 * (1 + k) + 3] += s[0];
        A[6 * (1 + k) + 4] += s[1];
        A[6 * (1 + k) + 5] += s[2];
    }
    /* I (symmetric, six entries): n = I al + w x (I w), f = 0. Column of entry (r, c): the
     * unit symmetric matrix E with E[r][c] = E[c][r] = 1, so n = E al + w x (E w). */
    {
        static const int rc[6][2] = {{0, 0}, {0, 1}, {1, 1}, {0, 2}, {1, 2}, {2, 2}};
        for (k = 0; k < 6; ++k) {
            const int r = rc[k][0], c = rc[k][1];
            double *n = A + 6 * (4 + k);
            h[0] = h[1] = h[2] = 0.0;            /* E w */
            t[0] = t[1] = t[2] = 0.0;            /* E al */
            h[r] += w[c];
            t[r] += al[c];
            if (r != c) {
                h[c] += w[r];
                t[c] += al[r];
            }
            dyn2b_v3_cross(w, h, s);
            n[0] = t[0] + s[0];
            n[1] = t[1] + s[1];
            n[2] = t[2] + s[2];
        }
    }
}

/* Ap = the ten wrench columns of Ac (in child c) re-expressed in parent p, X = X_p_c. */
DYN2B_INLINE void dyn2b_regressor_to_parent(const double X[12], const double Ac[60], double Ap[60])
{
    int j;
    for (j = 0; j < 10; ++j)
        dyn2b_wrench_to_parent(X, Ac + 6 * j, Ap + 6 * j);
}

/* A one-DoF joint's row of ten entries, row[c] = s S^T (column c of A) (s = 1 or -1: the joint's sign
 * along the kernel's axis), about or along principal axis x, y, z or a general unit axis. */
DYN2B_INLINE void dyn2b_regressor_row_revolute(const double axis[3], const double A[60], double s, double row[10])
{
    int c;
    for (c = 0; c < 10; ++c)
        row[c] = s * dyn2b_joint_torque_revolute(axis, A + 6 * c);
}

DYN2B_INLINE void dyn2b_regressor_row_prismatic(const double axis[3], const double A[60], double s, double row[10])
{
    int c;
    for (c = 0; c < 10; ++c)
        row[c] = s * dyn2b_joint_torque_prismatic(axis, A + 6 * c);
}

/* the principal axes: S^T picks entry k of each wrench (revolute: the torque's, prismatic: the force's) */
DYN2B_INLINE void dyn2b_regressor_row_entry(const double A[60], int k, double s, double row[10])
{
    int c;
    for (c = 0; c < 10; ++c)
        row[c] = s * A[6 * c + k];
}

DYN2B_INLINE void dyn2b_regressor_row_revolute_x(const double A[60], double s, double row[10])
{ dyn2b_regressor_row_entry(A, 0, s, row); }
DYN2B_INLINE void dyn2b_regressor_row_revolute_y(const double A[60], double s, double row[10])
{ dyn2b_regressor_row_entry(A, 1, s, row); }
DYN2B_INLINE void dyn2b_regressor_row_revolute_z(const double A[60], double s, double row[10])
{ dyn2b_regressor_row_entry(A, 2, s, row); }
DYN2B_INLINE void dyn2b_regressor_row_prismatic_x(const double A[60], double s, double row[10])
{ dyn2b_regressor_row_entry(A, 3, s, row); }
DYN2B_INLINE void dyn2b_regressor_row_prismatic_y(const double A[60], double s, double row[10])
{ dyn2b_regressor_row_entry(A, 4, s, row); }
DYN2B_INLINE void dyn2b_regressor_row_prismatic_z(const double A[60], double s, double row[10])
{ dyn2b_regressor_row_entry(A, 5, s, row); }

/* The rows of a joint of several DoF, ten entries each (S^T of each of the ten wrenches of A), `stride`
 * apart: a spherical joint's three torques; a free flyer's six rows [force; torque]. */
DYN2B_INLINE void dyn2b_regressor_rows_spherical(const double A[60], double *out, int stride)
{
    int i, c;
    for (i = 0; i < 3; ++i)
        for (c = 0; c < 10; ++c)
            out[i * stride + c] = A[6 * c + i];
}

DYN2B_INLINE void dyn2b_regressor_rows_free(const double A[60], double *out, int stride)
{
    int i, c;
    for (i = 0; i < 3; ++i)
        for (c = 0; c < 10; ++c) {
            out[i * stride + c] = A[6 * c + 3 + i];
            out[(3 + i) * stride + c] = A[6 * c + i];
        }
}

#ifdef __cplusplus
}
#endif
#endif
