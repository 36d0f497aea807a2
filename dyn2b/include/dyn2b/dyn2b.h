/* dyn2b -- pure numerical kernels for kinlog-generated kinematics/dynamics
 * solvers.  C99, no heap, no recursion, no globals.
 *
 * CONVENTIONS
 * - double everywhere, SI units (m, rad, kg, s, N, N m).
 * - Pose X[12]: R row-major 3x3 in X[0..8], p in X[9..11].  X is the pose of
 *   frame "of" w.r.t. frame "wrt": columns of R = axes of "of" in "wrt",
 *   p = origin of "of" in "wrt", so x_wrt = R x_of + p.
 *   Composition X_a_c = X_a_b o X_b_c:  R = Ra Rb,  p = Ra pb + pa.
 * - Screws double[6], ANGULAR FIRST: twist [w; v], wrench [n; f].  A screw
 *   is expressed in a frame's coordinates with reference point at that
 *   frame's origin.  (pinocchio uses [linear; angular] -- swap halves.)
 * - Frame changes take X = X_p_c (child c w.r.t. parent p):
 *     twist  p->c: w_c = R^T w,  v_c = R^T (v + w x p)
 *     wrench c->p: f_p = R f_c,  n_p = R n_c + p x f_p
 *   wrench_to_parent is the transpose of twist_to_child (power preserved).
 * - Rigid-body inertia M[13] = [I (9, row-major, about the frame ORIGIN, not
 *   the COM); h = m c (3, first moment, c = COM in the frame); m], in a
 *   body frame.  6x6 form [[I, [h]x], [[h]x^T, m 1]], i.e. for a = [wd; vd]:
 *   n = I wd + h x vd,  f = m vd - h x wd.
 * - Articulated-body inertia IA[36]: row-major 6x6, same screw order.
 * - One-DoF joints, unit axis a: revolute S = [a; 0], prismatic S = [0; a].
 * - Cross products as Featherstone's crm / crf (his order is [ang; lin]):
 *     v xm m = [w x m_w; w x m_v + v_l x m_w],  v xf f = -(v xm)^T f.
 * - Gravity enters ABA/RNEA as the root acceleration a_0 = -g, e.g.
 *   {0,0,0, 0,0,+9.81} for gravity along -z of the root frame.
 * - Outputs come last; outputs must not alias inputs unless a function's
 *   comment says so.  *_acc functions ADD into their output.
 *
 * Headers: trig.h (dyn2b_sincos), pose.h (poses), joint.h (joint poses/screws), screw.h (frame
 * changes, cross products), inertia.h (rigid-body inertia, RNEA step),
 * aba.h (ABA kernels + call sequence), dense.h (small inline solves), loops.h and grasps.h (closed
 * chains), linalg.h (BLAS/LAPACK, in libdyn2b), momentum.h (centroidal momentum, Coriolis matrix),
 * energy.h (kinetic, potential energy), contact.h (impulse dynamics), framerates.h (dJ/dt, classical
 * accelerations, frame velocity and acceleration derivatives).
 */
#ifndef DYN2B_DYN2B_H
#define DYN2B_DYN2B_H

#include "common.h"
#include "trig.h"
#include "pose.h"
#include "screw.h"
#include "joint.h"
#include "free.h"
#include "spherical.h"
#include "inertia.h"
#include "aba.h"
#include "dense.h"
#include "linalg.h"
#include "loops.h"
#include "grasps.h"
#include "wholebody.h"
#include "deriv.h"
#include "momentum.h"
#include "energy.h"
#include "contact.h"
#include "framerates.h"
#include "regressor.h"
#include "rootframe.h"
#include "solve_policy.h"

#endif /* DYN2B_DYN2B_H */
