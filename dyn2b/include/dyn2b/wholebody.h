/* dyn2b/wholebody.h -- whole-body quantities: composite inertias (CRBA), Jacobian columns and the
 * centre of mass.  Screws angular first as everywhere in dyn2b; the Jacobians that leave here
 * are stored in Pinocchio's row order [linear (3); angular (3)], one column at a time into a
 * row-major matrix with `stride` columns. */
#ifndef DYN2B_WHOLEBODY_H
#define DYN2B_WHOLEBODY_H

#include "common.h"
#include "screw.h"
#include "inertia.h"

/* B = A (13 numbers of a rigid-body inertia) */
DYN2B_INLINE void dyn2b_inertia_copy(const double A[13], double B[13])
{
    int i;
    for (i = 0; i < 13; ++i)
        B[i] = A[i];
}

/* Mp += Mc expressed in the parent (X = X_p_c): the composite-inertia step of CRBA */
DYN2B_INLINE void dyn2b_inertia_to_parent_acc(const double X[12],
                                              const double Mc[13], double Mp[13])
{
    double t[13];
    dyn2b_inertia_to_parent(X, Mc, t);
    dyn2b_inertia_add(Mp, t, Mp);
}

/* out[0 .. n-1] = 0 */
DYN2B_INLINE void dyn2b_zero_n(int n, double *out)
{
    int i;
    for (i = 0; i < n; ++i)
        out[i] = 0.0;
}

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

#endif /* DYN2B_WHOLEBODY_H */
