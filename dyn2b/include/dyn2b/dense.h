/* dyn2b/dense.h -- small dense solves and fills, inline (no BLAS/LAPACK call).
 *
 * Why not LAPACK here: the constraint-space systems of hybrid dynamics are tiny (one 6-D end-effector
 * constraint is m = 6). bench/linalg.c measured, with Debian's reference BLAS/LAPACK: dposv 454 ns
 * against 129 ns for this Cholesky at m = 6, 1103 against 408 ns at m = 12, 3545 against 1797 ns at
 * m = 24: below m = 48 the call overhead and the blocked code never pay off. LAPACK stays where it
 * is needed: the rank-revealing least-squares solve of closed loops (dgelss, linalg.h).
 *
 * Layout as dyn2b_solve_spd: A is m x m column-major (only the lower triangle is read), overwritten
 * by its Cholesky factor L; b is overwritten by x. */
#ifndef DYN2B_DENSE_H
#define DYN2B_DENSE_H

#include <string.h>
#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Solve A x = b for symmetric positive definite A (A = L L^T). Returns 0, or j + 1 when pivot j is not
 * above rtol times the largest diagonal entry of A (rtol = 0: the leading minor of order j + 1 is not
 * positive definite, LAPACK's info convention); b is then untouched and A partly overwritten. A negative
 * rtol tests as 0 does (and, traced, as a value: dyn2b_cholesky_solve_nan). */
DYN2B_INLINE int dyn2b_cholesky_solve_checked(int m, double *A, double *b, double rtol)
{
    int i, j, k;
    double top = 0.0;
    if (rtol > 0.0)
        for (j = 0; j < m; ++j)
            if (fabs(A[j + m * j]) > top) top = fabs(A[j + m * j]);
    for (j = 0; j < m; ++j) {
        double d = A[j + m * j];
        for (k = 0; k < j; ++k)
            d -= A[j + m * k] * A[j + m * k];
#ifdef DYN2B_TRACING
        /* on symbolic doubles (dyn2b/tools/trace.hpp), for dyn2b_cholesky_solve_nan (rtol < 0): the
           test as a value, NaN for a pivot not above 0 (any other rtol compares a value: no trace) */
        if (rtol < 0.0)
            d = dyn2b_pivot(d);
        else
#endif
        if (!(d > (rtol > 0.0 ? rtol * top : 0.0)))   /* also NaN */
            return j + 1;
        d = sqrt(d);
        A[j + m * j] = d;
        {
            const double r = 1.0 / d;       /* one division per column, not per entry */
            for (i = j + 1; i < m; ++i) {
                double s = A[i + m * j];
                for (k = 0; k < j; ++k)
                    s -= A[i + m * k] * A[j + m * k];
                A[i + m * j] = s * r;
            }
        }
    }
    for (i = 0; i < m; ++i) {
        double s = b[i];
        for (k = 0; k < i; ++k)
            s -= A[i + m * k] * b[k];
        b[i] = s / A[i + m * i];
    }
    for (i = m - 1; i >= 0; --i) {
        double s = b[i];
        for (k = i + 1; k < m; ++k)
            s -= A[k + m * i] * b[k];
        b[i] = s / A[i + m * i];
    }
    return 0;
}

DYN2B_INLINE int dyn2b_cholesky_solve(int m, double *A, double *b)
{
    return dyn2b_cholesky_solve_checked(m, A, b, 0.0);
}

/* The same solve for a caller with no status to report (hybrid dynamics, closed loops: policy
 * constraint_solve's default): a pivot not above 0 makes x NaN. Traced for the scalar form (policy
 * specialize), the pivot test is a value (dyn2b_pivot): NaN then reaches every entry of x that depends
 * on that pivot (all of x for a coupled system). */
DYN2B_INLINE void dyn2b_cholesky_solve_nan(int m, double *A, double *b)
{
    int i;
    if (dyn2b_cholesky_solve_checked(m, A, b, -1.0) != 0)
        for (i = 0; i < m; ++i)
            b[i] = NAN;
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_DENSE_H */
