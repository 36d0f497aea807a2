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

#endif /* DYN2B_GRASPS_H */
