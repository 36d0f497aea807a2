/* dyn2b/loops.h -- kinematic loops: how far the two frames of a loop-closing joint are apart.
 *
 * Xw, Xo: poses (w.r.t. the root) of the joint's wrt and of frames, reached each way around the loop.
 * axis: the joint axis in the wrt frame (unit). err = [misalignment (3); gap (3)] in root coordinates:
 *   revolute:  misalignment = (Rw a) x (Ro a)      gap = po - pw
 *   prismatic: misalignment = vee(Rw Ro^T - Ro Rw^T) / 2 (rotation w.r.t. each other; sin of the angle)
 *              gap = (1 - (Rw a)(Rw a)^T)(po - pw)  (the motion along the axis is free)
 * Both are zero exactly when the loop closes. */
#ifndef DYN2B_LOOPS_H
#define DYN2B_LOOPS_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

DYN2B_INLINE void dyn2b_loop_axis_world(const double X[12], const double axis[3], double w[3])
{
    int i;
    for (i = 0; i < 3; ++i)
        w[i] = X[3 * i] * axis[0] + X[3 * i + 1] * axis[1] + X[3 * i + 2] * axis[2];
}

DYN2B_INLINE void dyn2b_loop_error_revolute(const double Xw[12], const double Xo[12],
                                            const double axis[3], double err[6])
{
    double aw[3], ao[3];
    int i;
    dyn2b_loop_axis_world(Xw, axis, aw);
    dyn2b_loop_axis_world(Xo, axis, ao);
    err[0] = aw[1] * ao[2] - aw[2] * ao[1];
    err[1] = aw[2] * ao[0] - aw[0] * ao[2];
    err[2] = aw[0] * ao[1] - aw[1] * ao[0];
    for (i = 0; i < 3; ++i)
        err[3 + i] = Xo[9 + i] - Xw[9 + i];
}

DYN2B_INLINE void dyn2b_loop_error_prismatic(const double Xw[12], const double Xo[12],
                                             const double axis[3], double err[6])
{
    double aw[3], d[3], s, M[9];
    int i, j, k;
    for (i = 0; i < 3; ++i)          /* M = Rw Ro^T */
        for (j = 0; j < 3; ++j) {
            M[3 * i + j] = 0.0;
            for (k = 0; k < 3; ++k)
                M[3 * i + j] += Xw[3 * i + k] * Xo[3 * j + k];
        }
    err[0] = 0.5 * (M[7] - M[5]);
    err[1] = 0.5 * (M[2] - M[6]);
    err[2] = 0.5 * (M[3] - M[1]);
    dyn2b_loop_axis_world(Xw, axis, aw);
    for (i = 0; i < 3; ++i)
        d[i] = Xo[9 + i] - Xw[9 + i];
    s = aw[0] * d[0] + aw[1] * d[1] + aw[2] * d[2];
    for (i = 0; i < 3; ++i)
        err[3 + i] = d[i] - s * aw[i];
}

/* A grasp (a weld or a point contact between an object frame Xo and an end-effector frame Xw):
 *   weld:          misalignment = vee(Rw Ro^T - Ro Rw^T) / 2, gap = po - pw (zero: the frames coincide)
 *   point contact: misalignment = 0 (the rotation is free), gap = po - pw */
DYN2B_INLINE void dyn2b_loop_error_weld(const double Xw[12], const double Xo[12], double err[6])
{
    double M[9];
    int i, j, k;
    for (i = 0; i < 3; ++i)          /* M = Rw Ro^T */
        for (j = 0; j < 3; ++j) {
            M[3 * i + j] = 0.0;
            for (k = 0; k < 3; ++k)
                M[3 * i + j] += Xw[3 * i + k] * Xo[3 * j + k];
        }
    err[0] = 0.5 * (M[7] - M[5]);
    err[1] = 0.5 * (M[2] - M[6]);
    err[2] = 0.5 * (M[3] - M[1]);
    for (i = 0; i < 3; ++i)
        err[3 + i] = Xo[9 + i] - Xw[9 + i];
}

DYN2B_INLINE void dyn2b_loop_error_point_contact(const double Xw[12], const double Xo[12], double err[6])
{
    int i;
    for (i = 0; i < 3; ++i) {
        err[i] = 0.0;
        err[3 + i] = Xo[9 + i] - Xw[9 + i];
    }
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_LOOPS_H */
