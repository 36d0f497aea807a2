/* BLAS/LAPACK-backed collection transforms and linear solves. */
#include <stddef.h>
#include "dyn2b/screw.h"
#include "dyn2b/linalg.h"

/* Fortran prototypes (reference BLAS/LAPACK, 32-bit integers).  The trailing
 * size_t arguments are the hidden CHARACTER lengths gfortran expects; passing
 * them avoids undefined behaviour with recent gfortran-built libraries. */
extern void dgemm_(const char *transa, const char *transb, const int *m,
                   const int *n, const int *k, const double *alpha,
                   const double *a, const int *lda, const double *b,
                   const int *ldb, const double *beta, double *c,
                   const int *ldc, size_t la, size_t lb);
extern void dposv_(const char *uplo, const int *n, const int *nrhs, double *a,
                   const int *lda, double *b, const int *ldb, int *info,
                   size_t luplo);
extern void dgelss_(const int *m, const int *n, const int *nrhs, double *a, const int *lda,
                    double *b, const int *ldb, double *s, const double *rcond, int *rank,
                    double *work, const int *lwork, int *info);
extern void dgesv_(const int *n, const int *nrhs, double *a, const int *lda,
                   int *ipiv, double *b, const int *ldb, int *info);

enum { TW_PARENT, TW_CHILD, WR_PARENT, WR_CHILD };

/* Column-major 6x6 of the map, built by pushing unit screws through the
 * inline kernel: a single source of truth for the formulas. */
static void pluecker(const double X[12], int kind, double P[36])
{
    int k;
    for (k = 0; k < 6; ++k) {
        double e[6] = {0, 0, 0, 0, 0, 0};
        e[k] = 1.0;
        switch (kind) {
        case TW_PARENT: dyn2b_twist_to_parent(X, e, P + 6 * k); break;
        case TW_CHILD:  dyn2b_twist_to_child(X, e, P + 6 * k); break;
        case WR_PARENT: dyn2b_wrench_to_parent(X, e, P + 6 * k); break;
        default:        dyn2b_wrench_to_child(X, e, P + 6 * k); break;
        }
    }
}

static void apply(int kind, int n, const double X[12], const double *in,
                  double *out)
{
    const int six = 6;
    const double one = 1.0, zero = 0.0;
    double P[36];
    if (n <= 0)
        return;
    pluecker(X, kind, P);
    dgemm_("N", "N", &six, &n, &six, &one, P, &six, in, &six, &zero, out,
           &six, 1, 1);
}

void dyn2b_screws_to_parent(int n, const double X[12], const double *fc,
                            double *fp)
{
    apply(WR_PARENT, n, X, fc, fp);
}

void dyn2b_wrenches_to_child(int n, const double X[12], const double *fp,
                             double *fc)
{
    apply(WR_CHILD, n, X, fp, fc);
}

void dyn2b_twists_to_parent(int n, const double X[12], const double *tc,
                            double *tp)
{
    apply(TW_PARENT, n, X, tc, tp);
}

void dyn2b_twists_to_child(int n, const double X[12], const double *tp,
                           double *tc)
{
    apply(TW_CHILD, n, X, tp, tc);
}

int dyn2b_solve_spd(int n, double *A, double *b)
{
    const int one = 1;
    int info = 0;
    if (n <= 0)
        return n < 0 ? -1 : 0; /* LAPACK would reject lda = 0 */
    dposv_("L", &n, &one, A, &n, b, &n, &info, 1);
    return info;
}

int dyn2b_solve_general(int n, double *A, double *b, int *ipiv)
{
    const int one = 1;
    int info = 0;
    if (n <= 0)
        return n < 0 ? -1 : 0;
    dgesv_(&n, &one, A, &n, ipiv, b, &n, &info);
    return info;
}

/* Minimum-norm least squares by SVD (LAPACK dgelss): for the redundant constraints of closed chains
 * (a planar loop in 3D constrains fewer directions than it names). Singular values below
 * rcond * s_max count as zero. Work arrays come from the caller (no heap): s[n], work[lwork] with
 * lwork >= 5 n. A (n x n, column-major) and b are overwritten; b holds the solution. */
int dyn2b_solve_lstsq(int n, double *A, double *b, double *s, double *work, int lwork)
{
    const int one = 1;
    const double rcond = 1e-10;
    int rank = 0, info = 0;
    dgelss_(&n, &n, &one, A, &n, b, &n, s, &rcond, &rank, work, &lwork, &info);
    return info;
}
