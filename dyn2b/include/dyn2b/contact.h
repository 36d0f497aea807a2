/* dyn2b/contact.h -- impulse dynamics on the joint-space inertia M (Pinocchio's impulseDynamics with
 * rigid contacts): dense row-major n x n kernels around its Cholesky factor M = L L^T.
 *
 * A contact's Jacobian J is its frame's LOCAL Jacobian (6 x n, rows [linear; angular], wholebody.h), of
 * which a 3d contact constrains the first k = 3 rows (the velocity of the frame's origin) and a 6d
 * contact all k = 6. With the contacts stacked, Jc, the impulses lambda and the velocity after the
 * impact solve
 *     M (v_after - v) = Jc^T lambda,    Jc v_after = -r Jc v        (r the restitution coefficient)
 * through Y = L^-1 Jc^T, K = Y^T Y = Jc M^-1 Jc^T, K lambda = -(1 + r) Jc v, v_after = v + L^-T Y lambda. */
#ifndef DYN2B_CONTACT_H
#define DYN2B_CONTACT_H

#include "common.h"

/* L (n x n, row-major, lower triangle written) = the Cholesky factor of the symmetric positive definite
 * A (its lower triangle read); a matrix that is not gives NaN or infinite entries. */
DYN2B_INLINE void dyn2b_cholesky_lower(int n, const double *A, double *L)
{
    int i, j, k;
    for (j = 0; j < n; ++j) {
        double d = A[n * j + j];
        for (k = 0; k < j; ++k)
            d -= L[n * j + k] * L[n * j + k];
        d = sqrt(d);
        L[n * j + j] = d;
        for (i = j + 1; i < n; ++i) {
            double x = A[n * i + j];
            for (k = 0; k < j; ++k)
                x -= L[n * i + k] * L[n * j + k];
            L[n * i + j] = x / d;
        }
    }
}

/* Y (k x n, row r = y_r) with L y_r = J_r^T for the first k rows J_r of J (n columns) */
DYN2B_INLINE void dyn2b_contact_rows(int k, int n, const double *L, const double *J, double *Y)
{
    int r, i, j;
    for (r = 0; r < k; ++r) {
        const double *b = J + n * r;
        double *y = Y + n * r;
        for (i = 0; i < n; ++i) {
            double s = b[i];
            for (j = 0; j < i; ++j)
                s -= L[n * i + j] * y[j];
            y[i] = s / L[n * i + i];
        }
    }
}

/* The k1 x k2 block Y1 Y2^T of K = Y^T Y (rows of Y1, Y2: n long) at out[i stride + j]; with out_sym
 * also its transpose at out_sym[j stride + i] (the block across the diagonal) */
DYN2B_INLINE void dyn2b_contact_block(int k1, int k2, int n, const double *Y1, const double *Y2, double *out,
                                      double *out_sym, int stride)
{
    int i, j, c;
    for (i = 0; i < k1; ++i)
        for (j = 0; j < k2; ++j) {
            double s = 0.0;
            for (c = 0; c < n; ++c)
                s += Y1[n * i + c] * Y2[n * j + c];
            out[i * stride + j] = s;
            if (out_sym)
                out_sym[j * stride + i] = s;
        }
}

/* b = -(1 + r) J_k v: the change of the contact's velocity the impact makes (first k rows of J, n columns);
 * NaN unless 0 <= r <= 1 */
DYN2B_INLINE void dyn2b_contact_velocity(int k, int n, const double *J, const double *v, const double r[1],
                                         double *b)
{
    const double s = (r[0] >= 0.0 && r[0] <= 1.0) ? -(1.0 + r[0]) : NAN;
    int i, c;
    for (i = 0; i < k; ++i) {
        double x = 0.0;
        for (c = 0; c < n; ++c)
            x += J[n * i + c] * v[c];
        b[i] = s * x;
    }
}

/* z += Y^T lambda (Y: k x n, lambda: k) */
DYN2B_INLINE void dyn2b_contact_back(int k, int n, const double *Y, const double *lambda, double *z)
{
    int i, c;
    for (i = 0; i < k; ++i)
        for (c = 0; c < n; ++c)
            z[c] += Y[n * i + c] * lambda[i];
}

/* out = v + L^-T z (out holds L^-T z while it is solved for, from the last entry up) */
DYN2B_INLINE void dyn2b_contact_after(int n, const double *L, const double *z, const double *v,
                                      double *restrict out)
{
    int i, k;
    for (i = n - 1; i >= 0; --i) {
        double s = z[i];
        for (k = i + 1; k < n; ++k)
            s -= L[n * k + i] * out[k];
        out[i] = s / L[n * i + i];
    }
    for (i = 0; i < n; ++i)
        out[i] += v[i];
}

#endif /* DYN2B_CONTACT_H */
