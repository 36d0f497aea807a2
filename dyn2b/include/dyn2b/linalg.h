/* dyn2b/linalg.h -- non-inline functions in libdyn2b (src/linalg.c) using
 * BLAS/LAPACK (link with -llapack -lblas).  Matrices are column-major here
 * (Fortran/BLAS layout), unlike the row-major fixed-size kernels. */
#ifndef DYN2B_LINALG_H
#define DYN2B_LINALG_H

#ifdef __cplusplus
extern "C" {
#endif

/* Many screws at once through one 6x6 Pluecker matrix (one dgemm).
 * in/out are 6 x n column-major (screw k at in + 6k); out is overwritten and
 * must not alias in.  X = X_p_c.  n <= 0 does nothing.
 * dyn2b_screws_to_parent: WRENCHES child -> parent (dyn2b_wrench_to_parent). */
void dyn2b_screws_to_parent(int n, const double X[12], const double *fc,
                            double *fp);
void dyn2b_wrenches_to_child(int n, const double X[12], const double *fp,
                             double *fc);
void dyn2b_twists_to_parent(int n, const double X[12], const double *tc,
                            double *tp);
void dyn2b_twists_to_child(int n, const double X[12], const double *tp,
                           double *tc);

/* Solve A x = b for SPD A (Cholesky, LAPACK dposv; lower triangle used).
 * A: n x n column-major, overwritten by its factor; b overwritten by x.
 * Returns LAPACK info: 0 ok, >0 A not positive definite, <0 bad argument. */
int dyn2b_solve_spd(int n, double *A, double *b);

/* Solve A x = b for general A (LU with partial pivoting, LAPACK dgesv).
 * ipiv: n ints of workspace (pivot indices on return).
 * Returns LAPACK info: 0 ok, >0 A exactly singular. */
int dyn2b_solve_general(int n, double *A, double *b, int *ipiv);

/* Minimum-norm least-squares solve of the square system A x = b (LAPACK dgelss, SVD): redundant
 * constraints (rank-deficient A) still give the unique minimum-norm x. s[n] and work[lwork]
 * (lwork >= 5 n) are caller-provided. Returns LAPACK's info. */
int dyn2b_solve_lstsq(int n, double *A, double *b, double *s, double *work, int lwork);

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_LINALG_H */
