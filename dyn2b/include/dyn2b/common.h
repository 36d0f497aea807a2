/* dyn2b/common.h -- linkage macro and small 3-vector / 3x3 helpers.
 * See dyn2b.h for the conventions. */
#ifndef DYN2B_COMMON_H
#define DYN2B_COMMON_H

#include <math.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Fixed-size kernels are `static inline` so generated solvers get them
 * inlined without linking anything.  src/export.c defines DYN2B_INLINE as
 * empty before including dyn2b.h, which turns every kernel into an ordinary
 * external definition with the same name: that is what libdyn2b.{a,so}
 * export (e.g. for ctypes).  Never define it yourself in a TU that is
 * linked together with libdyn2b. */
#ifndef DYN2B_INLINE
#define DYN2B_INLINE static inline
/* Joint-motion kernels (sincos and what calls it) are forced inline in the
 * generated solvers: with the inline sincos they exceed gcc's -O3 inlining
 * budget, and an out-of-line call per joint cost more than sincos saved. */
#if defined(__GNUC__)
#define DYN2B_HOT_INLINE static inline __attribute__((always_inline))
#endif
#endif
#ifndef DYN2B_HOT_INLINE
#define DYN2B_HOT_INLINE DYN2B_INLINE
#endif

/* C99's restrict on the kernels' output arrays ("double out[DYN2B_RESTRICT 6]": out aliases no other
 * argument). C++ has no restrict, and no qualifier inside an array declarator, so there it is empty. */
#ifdef __cplusplus
#define DYN2B_RESTRICT
#else
#define DYN2B_RESTRICT restrict
#endif

/* out[0 .. n) = +0.0: a zeroed array of the kernels form, and a run of an output's structural zeros in
 * the scalar form (one call, which the compiler expands to vector stores, rather than one statement
 * per entry). A loop, not memset: the kernels form is traced on symbolic doubles (dyn2b/tools/trace.hpp),
 * where each store must be a 0.0 the trace records. */
DYN2B_INLINE void dyn2b_zero_n(int n, double *out)
{
    int i;
    for (i = 0; i < n; ++i)
        out[i] = 0.0;
}

/* out[i] = in[i] for i < n (a pose copied whole: the identity composed with it) */
DYN2B_INLINE void dyn2b_copy_n(int n, const double *in, double *out)
{
    int i;
    for (i = 0; i < n; ++i)
        out[i] = in[i];
}

/* d when d > 0, else NaN (also for a NaN d): a Cholesky pivot test without a branch on the value, so
 * that a trace of the code (dyn2b/tools/trace.hpp, which defines its own) records it as one operation;
 * the free-flyer ABA's 6x6 factor and dense.h's constraint solves test their pivots with it, and
 * codegen/scalar.py prints the traced test as this call. */
#ifndef DYN2B_TRACING
DYN2B_INLINE double dyn2b_pivot(double d)
{
    return d > 0.0 ? d : NAN;
}
#endif

/* ---- helpers (exported too, but not part of the generator-facing API) --- */

/* out = a x b */
DYN2B_INLINE void dyn2b_v3_cross(const double a[3], const double b[3],
                                 double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

DYN2B_INLINE double dyn2b_v3_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* out = R v  (R row-major 3x3) */
DYN2B_INLINE void dyn2b_m3_mul_v(const double R[9], const double v[3],
                                 double out[3])
{
    out[0] = R[0] * v[0] + R[1] * v[1] + R[2] * v[2];
    out[1] = R[3] * v[0] + R[4] * v[1] + R[5] * v[2];
    out[2] = R[6] * v[0] + R[7] * v[1] + R[8] * v[2];
}

/* out = R^T v */
DYN2B_INLINE void dyn2b_m3t_mul_v(const double R[9], const double v[3],
                                  double out[3])
{
    out[0] = R[0] * v[0] + R[3] * v[1] + R[6] * v[2];
    out[1] = R[1] * v[0] + R[4] * v[1] + R[7] * v[2];
    out[2] = R[2] * v[0] + R[5] * v[1] + R[8] * v[2];
}

/* C = A B */
DYN2B_INLINE void dyn2b_m3_mul(const double A[9], const double B[9],
                               double C[9])
{
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j]
                         + A[3 * i + 2] * B[6 + j];
}

/* C = R M R^T (rotating a 3x3 tensor/block into another frame) */
DYN2B_INLINE void dyn2b_m3_rotate(const double R[9], const double M[9],
                                  double C[9])
{
    double T[9];
    int i, j;
    dyn2b_m3_mul(R, M, T);
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            C[3 * i + j] = T[3 * i] * R[3 * j] + T[3 * i + 1] * R[3 * j + 1]
                         + T[3 * i + 2] * R[3 * j + 2];
}

/* C = skew(p) M  (column j of C = p x column j of M) */
DYN2B_INLINE void dyn2b_m3_cross_left(const double p[3], const double M[9],
                                      double C[9])
{
    int j;
    for (j = 0; j < 3; ++j) {
        C[j]     = p[1] * M[6 + j] - p[2] * M[3 + j];
        C[3 + j] = p[2] * M[j]     - p[0] * M[6 + j];
        C[6 + j] = p[0] * M[3 + j] - p[1] * M[j];
    }
}

/* C = M skew(p)  (row i of C = (row i of M) x p) */
DYN2B_INLINE void dyn2b_m3_cross_right(const double M[9], const double p[3],
                                       double C[9])
{
    int i;
    for (i = 0; i < 3; ++i)
        dyn2b_v3_cross(M + 3 * i, p, C + 3 * i);
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_COMMON_H */
