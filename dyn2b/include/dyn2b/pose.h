/* dyn2b/pose.h -- rigid poses X[12] = [R row-major (9); p (3)].
 * X is the pose of frame "of" w.r.t. frame "wrt": x_wrt = R x_of + p. */
#ifndef DYN2B_POSE_H
#define DYN2B_POSE_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

DYN2B_INLINE void dyn2b_pose_identity(double X[12])
{
    int i;
    for (i = 0; i < 12; ++i)
        X[i] = 0.0;
    X[0] = X[4] = X[8] = 1.0;
}

/* C = A o B:  R = Ra Rb,  p = Ra pb + pa */
DYN2B_INLINE void dyn2b_pose_compose(const double A[12], const double B[12],
                                     double C[12])
{
    dyn2b_m3_mul(A, B, C);
    dyn2b_m3_mul_v(A, B + 9, C + 9);
    C[9] += A[9];
    C[10] += A[10];
    C[11] += A[11];
}

/* C = A^-1:  R = Ra^T,  p = -Ra^T pa */
DYN2B_INLINE void dyn2b_pose_inverse(const double A[12], double C[12])
{
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            C[3 * i + j] = A[3 * j + i];
    dyn2b_m3t_mul_v(A, A + 9, C + 9);
    C[9] = -C[9];
    C[10] = -C[10];
    C[11] = -C[11];
}

/* C = A^-1 o B without forming A^-1:  R = Ra^T Rb,  p = Ra^T (pb - pa).
 * Typical use: relative pose of two frames both known w.r.t. a common one. */
DYN2B_INLINE void dyn2b_pose_compose_inverse(const double A[12],
                                             const double B[12], double C[12])
{
    double d[3];
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            C[3 * i + j] = A[i] * B[j] + A[3 + i] * B[3 + j]
                         + A[6 + i] * B[6 + j];
    d[0] = B[9] - A[9];
    d[1] = B[10] - A[10];
    d[2] = B[11] - A[11];
    dyn2b_m3t_mul_v(A, d, C + 9);
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_POSE_H */
