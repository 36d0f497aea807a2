/* dyn2b/screw.h -- twists [w; v] and wrenches [n; f] (angular first), their
 * change of frame and spatial cross products.
 * X = X_p_c, the pose of child frame c w.r.t. parent frame p. */
#ifndef DYN2B_SCREW_H
#define DYN2B_SCREW_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- frame changes ------------------------------------------------------ */

/* tc = twist tp (in p, ref. point o_p) re-expressed in c (ref. point o_c):
 * w_c = R^T w,  v_c = R^T (v + w x p)   (Featherstone's  ^cX_p  v) */
DYN2B_INLINE void dyn2b_twist_to_child(const double X[12], const double tp[6],
                                       double tc[6])
{
    double u[3];
    dyn2b_v3_cross(tp, X + 9, u);
    u[0] += tp[3];
    u[1] += tp[4];
    u[2] += tp[5];
    dyn2b_m3t_mul_v(X, tp, tc);
    dyn2b_m3t_mul_v(X, u, tc + 3);
}

/* tp = inverse of dyn2b_twist_to_child:  w = R w_c,  v = R v_c + p x w */
DYN2B_INLINE void dyn2b_twist_to_parent(const double X[12], const double tc[6],
                                        double tp[6])
{
    double u[3];
    dyn2b_m3_mul_v(X, tc, tp);
    dyn2b_m3_mul_v(X, tc + 3, tp + 3);
    dyn2b_v3_cross(X + 9, tp, u);
    tp[3] += u[0];
    tp[4] += u[1];
    tp[5] += u[2];
}

/* fp = wrench fc (in c) re-expressed in p:  f = R f_c,  n = R n_c + p x f.
 * This is the transpose of dyn2b_twist_to_child, so power f.v is invariant. */
DYN2B_INLINE void dyn2b_wrench_to_parent(const double X[12],
                                         const double fc[6], double fp[6])
{
    double u[3];
    dyn2b_m3_mul_v(X, fc + 3, fp + 3);
    dyn2b_m3_mul_v(X, fc, fp);
    dyn2b_v3_cross(X + 9, fp + 3, u);
    fp[0] += u[0];
    fp[1] += u[1];
    fp[2] += u[2];
}

/* fc = inverse of dyn2b_wrench_to_parent:  f_c = R^T f,  n_c = R^T (n - p x f) */
DYN2B_INLINE void dyn2b_wrench_to_child(const double X[12], const double fp[6],
                                        double fc[6])
{
    double u[3];
    dyn2b_v3_cross(X + 9, fp + 3, u);
    u[0] = fp[0] - u[0];
    u[1] = fp[1] - u[1];
    u[2] = fp[2] - u[2];
    dyn2b_m3t_mul_v(X, u, fc);
    dyn2b_m3t_mul_v(X, fp + 3, fc + 3);
}

/* fp += wrench fc moved to p (RNEA inward pass, sums children at branches) */
DYN2B_INLINE void dyn2b_wrench_to_parent_acc(const double X[12],
                                             const double fc[6], double fp[6])
{
    double t[6];
    int i;
    dyn2b_wrench_to_parent(X, fc, t);
    for (i = 0; i < 6; ++i)
        fp[i] += t[i];
}

/* ---- cross products ----------------------------------------------------- */

/* out = v xm m = crm(v) m:  [w x m_w;  w x m_v + v_l x m_w] */
DYN2B_INLINE void dyn2b_screw_cross_motion(const double v[6],
                                           const double m[6], double out[6])
{
    double t[3];
    dyn2b_v3_cross(v, m, out);
    dyn2b_v3_cross(v, m + 3, out + 3);
    dyn2b_v3_cross(v + 3, m, t);
    out[3] += t[0];
    out[4] += t[1];
    out[5] += t[2];
}

/* out = v xf f = crf(v) f = -crm(v)^T f:  [w x n + v_l x f_l;  w x f_l] */
DYN2B_INLINE void dyn2b_screw_cross_force(const double v[6], const double f[6],
                                          double out[6])
{
    double t[3];
    dyn2b_v3_cross(v, f, out);
    dyn2b_v3_cross(v + 3, f + 3, t);
    out[0] += t[0];
    out[1] += t[1];
    out[2] += t[2];
    dyn2b_v3_cross(v, f + 3, out + 3);
}

/* ---- element-wise (all of these are safe when out aliases an input) ----- */

DYN2B_INLINE void dyn2b_screw_add(const double a[6], const double b[6],
                                  double out[6])
{
    int i;
    for (i = 0; i < 6; ++i)
        out[i] = a[i] + b[i];
}

/* out += s a */
DYN2B_INLINE void dyn2b_screw_scale_add(double s, const double a[6],
                                        double out[6])
{
    int i;
    for (i = 0; i < 6; ++i)
        out[i] += s * a[i];
}

DYN2B_INLINE void dyn2b_screw_copy(const double a[6], double out[6])
{
    int i;
    for (i = 0; i < 6; ++i)
        out[i] = a[i];
}

DYN2B_INLINE void dyn2b_screw_zero(double out[6])
{
    int i;
    for (i = 0; i < 6; ++i)
        out[i] = 0.0;
}

/* a^T b: power when one is a twist and the other a wrench (same frame) */
DYN2B_INLINE double dyn2b_screw_dot(const double a[6], const double b[6])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
         + a[3] * b[3] + a[4] * b[4] + a[5] * b[5];
}

/* ---- the interface's order (Pinocchio's) -------------------------------- */

/* out = a with its halves swapped: a twist [w; v] as [v; w], a wrench [n; f] as [f; n], and back
 * (Pinocchio's Motion and Force put the linear part first). Not in place: out must not alias a. */
DYN2B_INLINE void dyn2b_screw_swap(const double a[6], double out[6])
{
    int i;
    for (i = 0; i < 3; ++i) {
        out[i] = a[3 + i];
        out[3 + i] = a[i];
    }
}

/* f . (X^-1 a): wrench f (in c) against twist a (in p) brought to c, i.e. (X^-* f) . a. */
DYN2B_INLINE double dyn2b_screw_dot_child(const double X[12], const double f[6], const double a[6])
{
    double t[6];
    dyn2b_twist_to_child(X, a, t);
    return dyn2b_screw_dot(f, t);
}

/* f . (w x v) for a wrench f = [n; f] and the twist t = [w; v] of one frame: along f's force, the
 * classical acceleration of the frame's origin less its spatial acceleration (a_classical = a + w x v). */
DYN2B_INLINE double dyn2b_classical_drift(const double f[6], const double t[6])
{
    double c[3];
    dyn2b_v3_cross(t, t + 3, c);
    return f[3] * c[0] + f[4] * c[1] + f[5] * c[2];
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_SCREW_H */
