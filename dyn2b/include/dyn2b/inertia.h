/* dyn2b/inertia.h -- rigid-body inertia M[13] = [I (9, row-major, about the
 * frame ORIGIN); h = m c (3); m (1)], all in one body frame.
 * As a 6x6 in [ang; lin] order: [[I, [h]x], [[h]x^T, m 1]]. */
#ifndef DYN2B_INERTIA_H
#define DYN2B_INERTIA_H

#include "common.h"
#include "screw.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Build M about the origin of target frame T.
 *   m     mass
 *   com   COM position c, in T coordinates
 *   Icom  rotational inertia about the COM, in the coordinates of a frame B
 *         (e.g. the URDF <inertial> frame) whose orientation w.r.t. T is R
 *   R     row-major rotation of B w.r.t. T (columns = B's axes in T);
 *         NULL means B is aligned with T.
 * I_o = R Icom R^T + m (|c|^2 1 - c c^T),  h = m c. */
DYN2B_INLINE void dyn2b_inertia_from_com(double m, const double com[3],
                                         const double Icom[9],
                                         const double R[9], double M[13])
{
    const double cc = dyn2b_v3_dot(com, com);
    int i, j;
    if (R)
        dyn2b_m3_rotate(R, Icom, M);
    else
        for (i = 0; i < 9; ++i)
            M[i] = Icom[i];
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            M[3 * i + j] += m * ((i == j ? cc : 0.0) - com[i] * com[j]);
    M[9] = m * com[0];
    M[10] = m * com[1];
    M[11] = m * com[2];
    M[12] = m;
}

/* f = M a:  n = I w + h x v,  f_l = m v - h x w */
DYN2B_INLINE void dyn2b_inertia_mul_twist(const double M[13], const double a[6],
                                          double f[6])
{
    double t[3];
    dyn2b_m3_mul_v(M, a, f);
    dyn2b_v3_cross(M + 9, a + 3, t);
    f[0] += t[0];
    f[1] += t[1];
    f[2] += t[2];
    dyn2b_v3_cross(M + 9, a, t);
    f[3] = M[12] * a[3] - t[0];
    f[4] = M[12] * a[4] - t[1];
    f[5] = M[12] * a[5] - t[2];
}

/* RNEA body step: f = M a + v xf (M v)  (net wrench needed by the body), in the form with the fewest
 * products. With b = a_v + w x v_v, the origin's classical acceleration, and h = m c, the Jacobi identity
 * turns the four cross products of h into two:
 *   n = I w' + w x (I w) + h x b,   f = m b + w' x h + w x (w x h). */
DYN2B_INLINE void dyn2b_rnea_body_wrench(const double M[13], const double v[6],
                                         const double a[6], double f[6])
{
    double b[3], Iw[3], t[3], u[3], wh[3];
    int i;
    dyn2b_v3_cross(v, v + 3, b);
    for (i = 0; i < 3; ++i)
        b[i] += a[3 + i];
    dyn2b_m3_mul_v(M, a, f);
    dyn2b_m3_mul_v(M, v, Iw);
    dyn2b_v3_cross(v, Iw, t);
    dyn2b_v3_cross(M + 9, b, u);
    for (i = 0; i < 3; ++i)
        f[i] += t[i] + u[i];
    dyn2b_v3_cross(v, M + 9, wh);
    dyn2b_v3_cross(v, wh, u);
    dyn2b_v3_cross(a, M + 9, t);
    for (i = 0; i < 3; ++i)
        f[3 + i] = M[12] * b[i] + t[i] + u[i];
}

/* Mp = Mc expressed in parent p (X = X_p_c).  With h' = R h_c:
 *   m_p = m,  h_p = h' + m p,
 *   I_p = R I_c R^T + m(|p|^2 1 - p p^T) + 2 (h'.p) 1 - p h'^T - h' p^T
 * (general parallel-axis shift from o_c to o_p, valid for any COM). */
DYN2B_INLINE void dyn2b_inertia_to_parent(const double X[12],
                                          const double Mc[13], double Mp[13])
{
    const double *p = X + 9;
    const double m = Mc[12];
    double h[3], pp, hp;
    int i, j;
    dyn2b_m3_rotate(X, Mc, Mp);
    dyn2b_m3_mul_v(X, Mc + 9, h);
    pp = dyn2b_v3_dot(p, p);
    hp = dyn2b_v3_dot(h, p);
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            Mp[3 * i + j] += (i == j ? m * pp + 2.0 * hp : 0.0)
                           - m * p[i] * p[j] - p[i] * h[j] - h[i] * p[j];
    for (i = 0; i < 3; ++i)
        Mp[9 + i] = h[i] + m * p[i];
    Mp[12] = m;
}

/* C = A + B: lumping two bodies given in the same frame (e.g. across a
 * fixed joint, after dyn2b_inertia_to_parent).  C may alias A or B. */
DYN2B_INLINE void dyn2b_inertia_add(const double A[13], const double B[13],
                                    double C[13])
{
    int i;
    for (i = 0; i < 13; ++i)
        C[i] = A[i] + B[i];
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_INERTIA_H */
