/* dyn2b/contact.h -- impulse dynamics on the joint-space inertia M (Pinocchio's impulseDynamics with
 * rigid contacts), along the tree of the velocity DoFs so that no work is spent on the zeros of M.
 *
 * The DoF tree: parent[i] is the DoF before DoF i on its way to the root (-1 below the root); a joint's
 * DoFs follow each other, and parent[i] < i (the joint order is depth first). It is stored in doubles,
 * exact small integers, as every constant of a solver. M (n x n, row-major) has non-zeros only at DoFs
 * one of which is at or above the other; its factor M = L^T L (Featherstone's LTL, RBDA 6.5) keeps that
 * pattern: L is lower triangular with entries only at (i, j), j at or above i, and here its diagonal
 * holds 1 / L_ii.
 *
 * A contact's Jacobian J is its frame's LOCAL Jacobian (6 x n, rows [linear; angular], wholebody.h), of
 * which a 3d contact constrains the first k = 3 rows (the velocity of the frame's origin) and a 6d
 * contact all k = 6; its columns vanish but on the DoFs from `tip` (the last DoF of the joint moving the
 * frame) up to the root, its chain. With the contacts stacked, Jc, the impulses lambda and the velocity
 * after the impact solve
 *     M (v_after - v) = Jc^T lambda,    Jc v_after = -r Jc v        (r the restitution coefficient)
 * through Y = L^-T Jc^T (zero off each contact's chain), K = Y^T Y = Jc M^-1 Jc^T, K lambda = -(1 + r) Jc v,
 * v_after = v + L^-1 Y lambda. */
#ifndef DYN2B_CONTACT_H
#define DYN2B_CONTACT_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DYN2B_UP(parent, i) ((int)(parent)[i])

/* -(1 + r), the factor of the velocity change at a contact, for a restitution coefficient 0 <= r <= 1;
 * NaN outside (Pinocchio refuses such an r) */
DYN2B_INLINE double dyn2b_restitution_factor(const double r[1])
{
    return (r[0] >= 0.0 && r[0] <= 1.0) ? -(1.0 + r[0]) : NAN;
}

/* 0 for a restitution coefficient 0 <= r <= 1, NaN outside: added to every output it makes NaN */
DYN2B_INLINE double dyn2b_restitution_check(const double r[1])
{
    return (r[0] >= 0.0 && r[0] <= 1.0) ? 0.0 : NAN;
}

/* L = the LTL factor of M (see above); L's entries off the tree's pattern are not written. A matrix that
 * is not positive definite gives NaN or infinite entries. */
DYN2B_INLINE void dyn2b_ltl_factor(int n, const double *parent, const double *M, double *L)
{
    int i, j, k;
    for (i = 0; i < n; ++i)
        for (j = i; j >= 0; j = DYN2B_UP(parent, j))
            L[n * i + j] = M[n * i + j];
    for (k = n - 1; k >= 0; --k) {
        const double a = sqrt(L[n * k + k]), ainv = 1.0 / a;
        for (i = DYN2B_UP(parent, k); i >= 0; i = DYN2B_UP(parent, i))
            L[n * k + i] *= ainv;
        for (i = DYN2B_UP(parent, k); i >= 0; i = DYN2B_UP(parent, i))
            for (j = i; j >= 0; j = DYN2B_UP(parent, j))
                L[n * i + j] -= L[n * k + i] * L[n * k + j];
        L[n * k + k] = ainv;
    }
}

/* Y (k x n, row r = y_r, zero off the chain) with L^T y_r = J_r^T, the first k rows J_r of J */
DYN2B_INLINE void dyn2b_contact_rows(int k, int n, const double *parent, int tip, const double *L,
                                     const double *J, double *Y)
{
    int r, i, j;
    for (r = 0; r < k; ++r) {
        double *y = Y + n * r;
        for (i = 0; i < n; ++i)
            y[i] = 0.0;
        for (i = tip; i >= 0; i = DYN2B_UP(parent, i))
            y[i] = J[n * r + i];
        for (i = tip; i >= 0; i = DYN2B_UP(parent, i)) {
            const double x = y[i] * L[n * i + i];
            y[i] = x;
            for (j = DYN2B_UP(parent, i); j >= 0; j = DYN2B_UP(parent, j))
                y[j] -= L[n * i + j] * x;
        }
    }
}

/* The k1 x k2 block Y1 Y2^T of K = Y^T Y (Y1 zero off the chain from tip1) at out[i stride + j]; with
 * out_sym also its transpose at out_sym[j stride + i] (the block across the diagonal) */
DYN2B_INLINE void dyn2b_contact_block(int k1, int k2, int n, const double *parent, int tip1, const double *Y1,
                                      const double *Y2, double *out, double *out_sym, int stride)
{
    int i, j, c;
    for (i = 0; i < k1; ++i)
        for (j = 0; j < k2; ++j) {
            double s = 0.0;
            for (c = tip1; c >= 0; c = DYN2B_UP(parent, c))
                s += Y1[n * i + c] * Y2[n * j + c];
            out[i * stride + j] = s;
            if (out_sym)
                out_sym[j * stride + i] = s;
        }
}

/* b = -(1 + r) J_k v: the change of the contact's velocity the impact makes; NaN unless 0 <= r <= 1 */
DYN2B_INLINE void dyn2b_contact_velocity(int k, int n, const double *parent, int tip, const double *J,
                                         const double *v, const double r[1], double *b)
{
    const double s = dyn2b_restitution_factor(r);
    int i, c;
    for (i = 0; i < k; ++i) {
        double x = 0.0;
        for (c = tip; c >= 0; c = DYN2B_UP(parent, c))
            x += J[n * i + c] * v[c];
        b[i] = s * x;
    }
}

/* z += Y^T lambda (Y: k x n, zero off the chain from tip) */
DYN2B_INLINE void dyn2b_contact_back(int k, int n, const double *parent, int tip, const double *Y,
                                     const double *lambda, double *z)
{
    int i, c;
    for (c = tip; c >= 0; c = DYN2B_UP(parent, c)) {
        double s = 0.0;
        for (i = 0; i < k; ++i)
            s += Y[n * i + c] * lambda[i];
        z[c] += s;
    }
}

/* out = v + L^-1 z, L x = z solved from the root outward; NaN unless 0 <= r <= 1 */
DYN2B_INLINE void dyn2b_contact_after(int n, const double *parent, const double *L, const double *z,
                                      const double *v, const double r[1], double *DYN2B_RESTRICT out)
{
    const double nan_ = dyn2b_restitution_check(r);
    int i, j;
    for (i = 0; i < n; ++i) {
        double s = z[i];
        for (j = DYN2B_UP(parent, i); j >= 0; j = DYN2B_UP(parent, j))
            s -= L[n * i + j] * out[j];
        out[i] = s * L[n * i + i];
    }
    for (i = 0; i < n; ++i)
        out[i] += v[i] + nan_;
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_CONTACT_H */
