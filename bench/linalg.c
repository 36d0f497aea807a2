/* bench/linalg.c -- where BLAS/LAPACK wins in dyn2b and where it does not.
 *
 * Two questions, each timed both ways on the same data (min over batches, ns per call):
 *  1. n wrenches to the parent frame: one dgemm (dyn2b_screws_to_parent, libdyn2b) against n calls
 *     of the inline kernel dyn2b_wrench_to_parent (what generated solvers do per driver force);
 *  2. an SPD m x m solve: LAPACK dposv (dyn2b_solve_spd) and dgelss (dyn2b_solve_lstsq, what the
 *     closed-loop constraint solve calls) against the inline Cholesky dyn2b_cholesky_solve
 *     (dyn2b/dense.h, what the hybrid-dynamics constraint solve calls since this measurement).
 * Both sides are checked against each other before timing.
 * Usage: linalg  -> one table row per size on stdout (tab-separated). */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dyn2b/dyn2b.h"
#include "dyn2b/linalg.h"

static double now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e9 * (double)t.tv_sec + (double)t.tv_nsec;
}

static unsigned long long rng = 88172645463325252ULL;
static double urand(void)
{
    rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

static volatile double sink;

/* ---- 1. screws ---------------------------------------------------------- */

static void wrenches_inline(int n, const double X[12], const double *in, double *out)
{
    int k;
    for (k = 0; k < n; ++k)
        dyn2b_wrench_to_parent(X, in + 6 * k, out + 6 * k);
}

static double time_screws(int blas, int n, const double X[12], const double *in, double *out, int reps)
{
    double best = 1e300;
    int b, r;
    for (b = 0; b < 15; ++b) {
        double t0 = now_ns();
        for (r = 0; r < reps; ++r) {
            if (blas)
                dyn2b_screws_to_parent(n, X, in, out);
            else
                wrenches_inline(n, X, in, out);
            sink = out[r % (6 * n)];
        }
        double t = (now_ns() - t0) / reps;
        if (t < best)
            best = t;
    }
    return best;
}

/* ---- 2. solves ---------------------------------------------------------- */

enum { DPOSV, CHOL, DGELSS };

static double time_solve(int how, int m, const double *A0, const double *b0, double *x, int reps)
{
    double A[64 * 64], b[64], s[64], work[5 * 64 + 64], best = 1e300;
    int bt, r;
    for (bt = 0; bt < 15; ++bt) {
        double t0 = now_ns();
        for (r = 0; r < reps; ++r) {
            memcpy(A, A0, sizeof(double) * (size_t)(m * m));
            memcpy(b, b0, sizeof(double) * (size_t)m);
            if (how == DPOSV)
                dyn2b_solve_spd(m, A, b);
            else if (how == CHOL)
                dyn2b_cholesky_solve(m, A, b);
            else
                dyn2b_solve_lstsq(m, A, b, s, work, 5 * m + 64);
            sink = b[r % m];
        }
        double t = (now_ns() - t0) / reps;
        if (t < best)
            best = t;
    }
    memcpy(x, b, sizeof(double) * (size_t)m);
    return best;
}

int main(void)
{
    static const int ns[] = {1, 2, 4, 8, 16, 64, 256, 1024};
    static const int ms[] = {1, 2, 3, 6, 12, 24, 48};
    static double in[6 * 1024], o1[6 * 1024], o2[6 * 1024];
    double X[12], R[9], G[64 * 64], A0[64 * 64], b0[64], x1[64], x2[64], x3[64];
    size_t i;
    int k, j, l;

    /* a proper pose: R from a random unit quaternion */
    {
        double q[4], nq = 0;
        for (k = 0; k < 4; ++k) { q[k] = urand(); nq += q[k] * q[k]; }
        nq = sqrt(nq);
        for (k = 0; k < 4; ++k) q[k] /= nq;
        R[0] = 1 - 2 * (q[2] * q[2] + q[3] * q[3]); R[1] = 2 * (q[1] * q[2] - q[0] * q[3]); R[2] = 2 * (q[1] * q[3] + q[0] * q[2]);
        R[3] = 2 * (q[1] * q[2] + q[0] * q[3]); R[4] = 1 - 2 * (q[1] * q[1] + q[3] * q[3]); R[5] = 2 * (q[2] * q[3] - q[0] * q[1]);
        R[6] = 2 * (q[1] * q[3] - q[0] * q[2]); R[7] = 2 * (q[2] * q[3] + q[0] * q[1]); R[8] = 1 - 2 * (q[1] * q[1] + q[2] * q[2]);
        memcpy(X, R, sizeof R);
        X[9] = urand(); X[10] = urand(); X[11] = urand();
    }
    for (i = 0; i < sizeof in / sizeof in[0]; ++i)
        in[i] = urand();

    printf("kind\tsize\tblas_ns\tinline_ns\tmax_abs_diff\n");
    for (k = 0; k < (int)(sizeof ns / sizeof ns[0]); ++k) {
        int n = ns[k], reps = 200000 / n + 10;
        double d = 0;
        dyn2b_screws_to_parent(n, X, in, o1);
        wrenches_inline(n, X, in, o2);
        for (j = 0; j < 6 * n; ++j)
            d = fmax(d, fabs(o1[j] - o2[j]));
        if (d > 1e-12) {
            fprintf(stderr, "screws n=%d: dgemm and inline disagree by %g\n", n, d);
            return 1;
        }
        printf("screws_to_parent\t%d\t%.1f\t%.1f\t%.1e\n", n, time_screws(1, n, X, in, o1, reps),
               time_screws(0, n, X, in, o2, reps), d);
    }
    for (k = 0; k < (int)(sizeof ms / sizeof ms[0]); ++k) {
        int m = ms[k], reps = 400000 / (m * m) + 10;
        double d = 0, tp, tc, tl;
        /* A = G G^T + m 1 (well conditioned SPD), column-major */
        for (j = 0; j < m * m; ++j)
            G[j] = urand();
        for (j = 0; j < m; ++j)
            for (l = 0; l < m; ++l) {
                double s = (j == l) ? m : 0.0;
                int t;
                for (t = 0; t < m; ++t)
                    s += G[j + m * t] * G[l + m * t];
                A0[j + m * l] = s;
            }
        for (j = 0; j < m; ++j)
            b0[j] = urand();
        tp = time_solve(DPOSV, m, A0, b0, x1, reps);
        tc = time_solve(CHOL, m, A0, b0, x2, reps);
        tl = time_solve(DGELSS, m, A0, b0, x3, reps / 4 + 10);
        for (j = 0; j < m; ++j)
            d = fmax(d, fmax(fabs(x1[j] - x2[j]), fabs(x1[j] - x3[j])));
        if (d > 1e-10) {
            fprintf(stderr, "solve m=%d: dposv, Cholesky and dgelss disagree by %g\n", m, d);
            return 1;
        }
        printf("solve_spd(dposv)\t%d\t%.1f\t%.1f\t%.1e\n", m, tp, tc, d);
        printf("solve_lstsq(dgelss)\t%d\t%.1f\t%.1f\t%.1e\n", m, tl, tc, d);
    }
    return 0;
}
