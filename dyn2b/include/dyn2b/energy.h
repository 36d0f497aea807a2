/* dyn2b/energy.h -- kinetic and potential energy of the moving bodies (Pinocchio's computeKineticEnergy
 * and computePotentialEnergy): sums over segments, each a scalar accumulator (J). */
#ifndef DYN2B_ENERGY_H
#define DYN2B_ENERGY_H

#include "common.h"
#include "inertia.h"

#ifdef __cplusplus
extern "C" {
#endif

/* e += 1/2 v . (M v): a body of inertia M moving with twist v (both in its frame) */
DYN2B_INLINE void dyn2b_kinetic_energy_acc(const double M[13], const double v[6], double e[1])
{
    double f[6];
    dyn2b_inertia_mul_twist(M, v, f);
    e[0] += 0.5 * (f[0] * v[0] + f[1] * v[1] + f[2] * v[2] + f[3] * v[3] + f[4] * v[4] + f[5] * v[5]);
}

/* e += m a0 . c: the potential energy of a body of inertia M (in frame X, the pose of that frame in the
 * root) in the field of the base acceleration a0 = [angular; linear] (-gravity: its linear part), c
 * the body's centre of mass in the root; m c = R h + m p. Zero at the root's origin, as Pinocchio's
 * -m g . c. */
DYN2B_INLINE void dyn2b_potential_energy_acc(const double X[12], const double M[13], const double a0[6],
                                             double e[1])
{
    double mc[3];
    dyn2b_m3_mul_v(X, M + 9, mc);
    e[0] += a0[3] * (mc[0] + M[12] * X[9]) + a0[4] * (mc[1] + M[12] * X[10]) + a0[5] * (mc[2] + M[12] * X[11]);
}

/* e = t + v: the mechanical energy of kinetic energy t and potential energy v */
DYN2B_INLINE void dyn2b_energy_sum(const double t[1], const double v[1], double e[1])
{
    e[0] = t[0] + v[0];
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_ENERGY_H */
