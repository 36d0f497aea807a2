/* dyn2b/solve_policy.h -- the constraint-space solves a query may choose (kinlog issue 19,
 * policy constraint_solve): L nu = b for the symmetric positive semi-definite constraint matrix L of
 * hybrid dynamics and loop constraints, m x m column-major. All inline, no BLAS/LAPACK; A, b and the
 * work arrays are overwritten.
 *
 *   cholesky: nu = L^-1 b (dense.h dyn2b_cholesky_solve_checked); returns j + 1 when pivot j is not above rtol times the largest diagonal
 *             entry (a singular or nearly singular L, e.g. a stretched arm under a full Cartesian
 *             constraint), and leaves b untouched for the caller to report.
 *   damped:   damped least squares, nu = argmin |L nu - b|^2 + lambda^2 |nu|^2 = (L^T L + lambda^2 I)^-1 L^T b.
 *   svd:      truncated SVD, nu = sum over |s_k| > tol * max |s| of v_k v_k^T b / s_k (L symmetric: its
 *             singular vectors are its eigenvectors, found by cyclic Jacobi); returns how many were cut. */
#ifndef DYN2B_SOLVE_POLICY_H
#define DYN2B_SOLVE_POLICY_H

#include "common.h"
#include "dense.h"

#ifdef __cplusplus
extern "C" {
#endif

/* work: m * m + m doubles. */
DYN2B_INLINE int dyn2b_damped_solve(int m, const double *L, double *b, double lambda, double *work)
{
    double *N = work, *r = work + m * m;
    int i, j, k;
    for (i = 0; i < m; ++i) {
        double s = 0.0;
        for (k = 0; k < m; ++k)
            s += L[k + m * i] * b[k];
        r[i] = s;
        for (j = 0; j < m; ++j) {
            double t = 0.0;
            for (k = 0; k < m; ++k)
                t += L[k + m * i] * L[k + m * j];
            N[i + m * j] = t + (i == j ? lambda * lambda : 0.0);
        }
    }
    k = dyn2b_cholesky_solve(m, N, r);
    for (i = 0; i < m; ++i)
        b[i] = r[i];
    return k;
}

/* A is overwritten (its diagonal ends as the eigenvalues); work: m * m + m doubles (V, then V^T b). */
DYN2B_INLINE int dyn2b_svd_solve(int m, double *A, double *b, double tol, double *work)
{
    double *V = work, *y = work + m * m, top = 0.0;
    int i, j, k, sweep, cut = 0;
    for (i = 0; i < m * m; ++i) V[i] = 0.0;
    for (i = 0; i < m; ++i) V[i + m * i] = 1.0;
    for (sweep = 0; sweep < 64; ++sweep) {
        double off = 0.0, all = 0.0;
        for (i = 0; i < m; ++i)
            for (j = 0; j < m; ++j) {
                all += A[i + m * j] * A[i + m * j];
                if (i != j) off += A[i + m * j] * A[i + m * j];
            }
        if (off <= 1e-32 * all) break;
        for (i = 0; i < m; ++i)
            for (j = i + 1; j < m; ++j) {
                double aij = A[i + m * j], th, t, c, s;
                if (aij == 0.0) continue;
                th = (A[j + m * j] - A[i + m * i]) / (2.0 * aij);
                t = (th >= 0.0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1.0));
                c = 1.0 / sqrt(t * t + 1.0);
                s = t * c;
                for (k = 0; k < m; ++k) {          /* A <- A G (columns i, j) */
                    double x = A[k + m * i], z = A[k + m * j];
                    A[k + m * i] = c * x - s * z;
                    A[k + m * j] = s * x + c * z;
                }
                for (k = 0; k < m; ++k) {          /* A <- G^T A (rows i, j) */
                    double x = A[i + m * k], z = A[j + m * k];
                    A[i + m * k] = c * x - s * z;
                    A[j + m * k] = s * x + c * z;
                }
                for (k = 0; k < m; ++k) {          /* V <- V G */
                    double x = V[k + m * i], z = V[k + m * j];
                    V[k + m * i] = c * x - s * z;
                    V[k + m * j] = s * x + c * z;
                }
            }
    }
    for (i = 0; i < m; ++i)
        if (fabs(A[i + m * i]) > top) top = fabs(A[i + m * i]);
    for (i = 0; i < m; ++i) {
        double s = 0.0;
        for (k = 0; k < m; ++k)
            s += V[k + m * i] * b[k];
        if (fabs(A[i + m * i]) > tol * top && top > 0.0) {
            y[i] = s / A[i + m * i];
        } else {
            y[i] = 0.0;
            ++cut;
        }
    }
    for (k = 0; k < m; ++k) {
        double s = 0.0;
        for (i = 0; i < m; ++i)
            s += V[k + m * i] * y[i];
        b[k] = s;
    }
    return cut;
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_SOLVE_POLICY_H */
