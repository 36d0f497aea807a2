/* dyn2b/momentum.h -- whole-body momentum in the root frame: the segments' root-frame motion and
 * composite inertias, the centroidal momentum matrix and its time variation (Pinocchio's ccrba and
 * dccrba), and the Coriolis matrix in Pinocchio's factorization (computeCoriolisMatrix).
 *
 * Screws are [angular; linear] in root axes about the root's origin (Pinocchio's WORLD; dyn2b.h).
 * A joint with n velocity DoF has n columns col[6k .. 6k+5], k < n: its motion subspace in the root
 * frame (wholebody.h's joint columns), one per unit qd[k]. The interface's outputs (Ag, hg, dAg, dhg)
 * leave in Pinocchio's order, [linear (3); angular (3)], one column at a time into a row-major matrix
 * with `stride` columns.
 *
 * The velocity variation of a body (inertia Y = (I, c = m com, m) in the root frame, twist v = [w; u])
 * is kept as V[15] = [P (9, row-major); h (6)]: h = Y v = [n; f] its momentum and
 *     P = [w]x I - I [w]x - (c u^T + u c^T - 2 (u . c) 1)      (symmetric),
 * so that, for x = [a; b],
 *     dY/dt x = (v x* Y - Y v x) x = [P a + f x b; a x f]                        (A x)
 *     B x     = 1/2 (A x + x x* h) = [1/2 (P a + a x n); a x f]                  (Pinocchio's Coriolis B)
 *     B^T x   = 1/2 (A x - x x* h) = [1/2 (P a - a x n) + f x b; 0]
 * and, being linear in the body's terms, V sums over a subtree as Y does. A segment's largest steps are
 * forced inline (DYN2B_HOT_INLINE): gcc left them out of line in a Coriolis solver. */
#ifndef DYN2B_MOMENTUM_H
#define DYN2B_MOMENTUM_H

#include "common.h"
#include "screw.h"
#include "inertia.h"

#ifdef __cplusplus
extern "C" {
#endif

/* v = vp + sum_k col_k qd[k]: the root-frame twist of a segment from its parent's */
DYN2B_INLINE void dyn2b_world_twist(int n, const double vp[6], const double *col, const double *qd,
                                    double v[6])
{
    int i, k;
    for (i = 0; i < 6; ++i)
        v[i] = vp[i];
    for (k = 0; k < n; ++k)
        for (i = 0; i < 6; ++i)
            v[i] += col[6 * k + i] * qd[k];
}

/* The same below the fixed root (vp = 0) */
DYN2B_INLINE void dyn2b_world_twist_rest(int n, const double *col, const double *qd, double v[6])
{
    int i, k;
    for (i = 0; i < 6; ++i)
        v[i] = col[i] * qd[0];
    for (k = 1; k < n; ++k)
        for (i = 0; i < 6; ++i)
            v[i] += col[6 * k + i] * qd[k];
}

/* Y = X . M: the inertia M of a body (in its frame, X the frame's pose in the root) in root axes about the
 * root's origin. With h' = R h and Ir = R I R^T (symmetric: its upper triangle, mirrored),
 *   Y = [Ir + m (|p|^2 1 - p p^T) + 2 (h'.p) 1 - p h'^T - h' p^T;  h' + m p;  m]
 * (dyn2b_inertia_to_parent's parallel-axis shift). Forced inline: it is a segment's largest step. */
DYN2B_HOT_INLINE void dyn2b_inertia_to_world(const double X[12], const double M[13], double Y[13])
{
    const double *p = X + 9;
    const double m = M[12];
    double T[9], h[3], d;
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            T[3 * i + j] = X[3 * i] * M[j] + X[3 * i + 1] * M[3 + j] + X[3 * i + 2] * M[6 + j];
    dyn2b_m3_mul_v(X, M + 9, h);
    d = m * dyn2b_v3_dot(p, p) + 2.0 * dyn2b_v3_dot(h, p);
    for (i = 0; i < 3; ++i)
        for (j = i; j < 3; ++j) {
            const double v = T[3 * i] * X[3 * j] + T[3 * i + 1] * X[3 * j + 1] + T[3 * i + 2] * X[3 * j + 2]
                           + (i == j ? d : 0.0) - m * p[i] * p[j] - p[i] * h[j] - h[i] * p[j];
            Y[3 * i + j] = v;
            Y[3 * j + i] = v;
        }
    for (i = 0; i < 3; ++i)
        Y[9 + i] = h[i] + m * p[i];
    Y[12] = m;
}

/* dcol_k = v xm col_k: the time derivative of a column fixed in the segment moving with twist v */
DYN2B_INLINE void dyn2b_world_dcols(int n, const double v[6], const double *col, double *dcol)
{
    int k;
    for (k = 0; k < n; ++k)
        dyn2b_screw_cross_motion(v, col + 6 * k, dcol + 6 * k);
}

/* G_k = sign X* F_k: n wrenches moved from a segment's frame (X its pose in the root) to the root
 * (sign -1 for a joint walked backwards, S = -S) */
DYN2B_INLINE void dyn2b_wrenches_to_parent(int n, double sign, const double X[12], const double *F, double *G)
{
    int i, k;
    for (k = 0; k < n; ++k) {
        dyn2b_wrench_to_parent(X, F + 6 * k, G + 6 * k);
        for (i = 0; i < 6; ++i)
            G[6 * k + i] *= sign;
    }
}

/* V = [P; h] of a body with root-frame inertia Y and twist v (see the top of this file) */
DYN2B_HOT_INLINE void dyn2b_world_variation(const double Y[13], const double v[6], double V[15])
{
    const double *w = v, *u = v + 3, *c = Y + 9;
    const double uc = 2.0 * dyn2b_v3_dot(u, c);
    double T[9];
    int i, j;
    for (j = 0; j < 3; ++j) {           /* column j of T = w x (column j of I) */
        const double col[3] = {Y[j], Y[3 + j], Y[6 + j]};
        double t[3];
        dyn2b_v3_cross(w, col, t);
        T[j] = t[0];
        T[3 + j] = t[1];
        T[6 + j] = t[2];
    }
    for (i = 0; i < 3; ++i)             /* [w]x I - I [w]x = T + T^T (I symmetric) */
        for (j = i; j < 3; ++j) {
            const double p = T[3 * i + j] + T[3 * j + i] - c[i] * u[j] - u[i] * c[j] + (i == j ? uc : 0.0);
            V[3 * i + j] = p;
            V[3 * j + i] = p;
        }
    dyn2b_inertia_mul_twist(Y, v, V + 9);
}

/* Y = X . M and V = [P; h](Y, v): a body's inertia in root axes and its velocity variation (the first
 * step of its composites, world.lp) */
DYN2B_HOT_INLINE void dyn2b_body_in_world(const double X[12], const double M[13], const double v[6], double Y[13],
                                          double V[15])
{
    dyn2b_inertia_to_world(X, M, Y);
    dyn2b_world_variation(Y, v, V);
}

/* Vp += Vc */
DYN2B_INLINE void dyn2b_variation_add(const double Vc[15], double Vp[15])
{
    int i;
    for (i = 0; i < 15; ++i)
        Vp[i] += Vc[i];
}

/* G_k = Y col_k: the momentum of the subtree of composite inertia Y per unit qd[k] (Ag's columns about
 * the root's origin) */
DYN2B_INLINE void dyn2b_inertia_cols(int n, const double Y[13], const double *col, double *G)
{
    int k;
    for (k = 0; k < n; ++k)
        dyn2b_inertia_mul_twist(Y, col + 6 * k, G + 6 * k);
}

/* out = A x = [P a + f x b; a x f] for V = [P; n; f], x = [a; b] */
DYN2B_INLINE void dyn2b_variation_mul(const double V[15], const double x[6], double out[6])
{
    const double *f = V + 12;
    double t[3];
    dyn2b_m3_mul_v(V, x, out);
    dyn2b_v3_cross(f, x + 3, t);
    out[0] += t[0];
    out[1] += t[1];
    out[2] += t[2];
    dyn2b_v3_cross(x, f, out + 3);
}

/* D_k = Y dcol_k + A col_k = d/dt (Y col_k): the columns of dAg about the root's origin, from the
 * subtree's composite inertia Y and variation V */
DYN2B_HOT_INLINE void dyn2b_variation_cols(int n, const double Y[13], const double V[15], const double *col,
                                       const double *dcol, double *D)
{
    int i, k;
    for (k = 0; k < n; ++k) {
        double t[6];
        dyn2b_inertia_mul_twist(Y, dcol + 6 * k, D + 6 * k);
        dyn2b_variation_mul(V, col + 6 * k, t);
        for (i = 0; i < 6; ++i)
            D[6 * k + i] += t[i];
    }
}

/* The Coriolis terms of a segment (Pinocchio's computeCoriolisMatrix, backward step): with the subtree's
 * composite Y and V, F_k = Y dcol_k + B col_k (a wrench; its dFdv) and H_k = (B^T col_k), whose linear
 * part is zero: only its angular part is kept, H[3k .. 3k+2]. */
DYN2B_HOT_INLINE void dyn2b_coriolis_cols(int n, const double Y[13], const double V[15], const double *col,
                                      const double *dcol, double *F, double *H)
{
    const double *nn = V + 9, *f = V + 12;
    int i, k;
    for (k = 0; k < n; ++k) {
        const double *a = col + 6 * k, *b = col + 6 * k + 3;
        double pa[3], an[3], fb[3], af[3], *Fk = F + 6 * k, *Hk = H + 3 * k;
        dyn2b_inertia_mul_twist(Y, dcol + 6 * k, Fk);
        dyn2b_m3_mul_v(V, a, pa);
        dyn2b_v3_cross(a, nn, an);
        dyn2b_v3_cross(f, b, fb);
        dyn2b_v3_cross(a, f, af);
        for (i = 0; i < 3; ++i) {
            Fk[i] += 0.5 * (pa[i] + an[i]);
            Fk[3 + i] += af[i];
            Hk[i] = 0.5 * (pa[i] - an[i]) + fb[i];
        }
    }
}

/* C's entries of row joint A (nr columns colA) and column joint R at or below it (nc wrenches F):
 * out[i stride + k] = colA_i . F_k */
DYN2B_HOT_INLINE void dyn2b_coriolis_entries_up(int nr, int nc, const double *colA, const double *F, double *out,
                                            int stride)
{
    int i, k;
    for (i = 0; i < nr; ++i)
        for (k = 0; k < nc; ++k)
            out[i * stride + k] = dyn2b_screw_dot(colA + 6 * i, F + 6 * k);
}

/* C's entries of row joint R (nr: its G and H) and column joint A strictly above it (nc columns colA,
 * their derivatives dcolA): out[i stride + k] = G_i . dcolA_k + H_i . (colA_k)_angular */
DYN2B_HOT_INLINE void dyn2b_coriolis_entries_down(int nr, int nc, const double *G, const double *H,
                                              const double *colA, const double *dcolA, double *out, int stride)
{
    int i, k;
    for (i = 0; i < nr; ++i)
        for (k = 0; k < nc; ++k)
            out[i * stride + k] = dyn2b_screw_dot(G + 6 * i, dcolA + 6 * k)
                                + dyn2b_v3_dot(H + 3 * i, colA + 6 * k);
}

/* com = c / m of the whole body's composite inertia Y (NaN without mass), its total mass m */
DYN2B_INLINE void dyn2b_inertia_com(const double Y[13], double com[3], double mass[1])
{
    com[0] = Y[9] / Y[12];
    com[1] = Y[10] / Y[12];
    com[2] = Y[11] / Y[12];
    mass[0] = Y[12];
}

/* h += sum_k G_k qd[k] (momentum about the root's origin) */
DYN2B_INLINE void dyn2b_momentum_acc(int n, const double *G, const double *qd, double h[6])
{
    int i, k;
    for (k = 0; k < n; ++k)
        for (i = 0; i < 6; ++i)
            h[i] += G[6 * k + i] * qd[k];
}

/* dh += sum_k G_k qdd[k] + D_k qd[k] (its time derivative, D = d/dt G) */
DYN2B_INLINE void dyn2b_momentum_rate_acc(int n, const double *G, const double *D, const double *qd,
                                          const double *qdd, double dh[6])
{
    int i, k;
    for (k = 0; k < n; ++k)
        for (i = 0; i < 6; ++i)
            dh[i] += G[6 * k + i] * qdd[k] + D[6 * k + i] * qd[k];
}

/* A momentum h = [n; f] about the root's origin as Pinocchio's centroidal one about the centre of
 * mass, world-aligned: out = [f; n + f x com] (also for its time derivative: d/dt com x f = 0) */
DYN2B_INLINE void dyn2b_centroidal_momentum(const double h[6], const double com[3], double out[6])
{
    double t[3];
    dyn2b_v3_cross(h + 3, com, t);
    out[0] = h[3];
    out[1] = h[4];
    out[2] = h[5];
    out[3] = h[0] + t[0];
    out[4] = h[1] + t[1];
    out[5] = h[2] + t[2];
}

/* n columns of Ag from G (about the root's origin): out[r stride + k], rows [f; n + f x com] */
DYN2B_INLINE void dyn2b_centroidal_cols(int n, const double *G, const double com[3], double *out, int stride)
{
    int k, r;
    for (k = 0; k < n; ++k) {
        double t[6];
        dyn2b_centroidal_momentum(G + 6 * k, com, t);
        for (r = 0; r < 6; ++r)
            out[r * stride + k] = t[r];
    }
}

/* n columns of dAg from D = d/dt G and G: rows [D_f; D_n + D_f x com + G_f x vcom], vcom = h_f / m the
 * centre of mass's velocity (h the momentum about the root's origin) */
DYN2B_INLINE void dyn2b_centroidal_dcols(int n, const double *D, const double *G, const double com[3],
                                         const double h[6], const double mass[1], double *out, int stride)
{
    const double vcom[3] = {h[3] / mass[0], h[4] / mass[0], h[5] / mass[0]};
    int k, r;
    for (k = 0; k < n; ++k) {
        double t[6], g[3];
        dyn2b_centroidal_momentum(D + 6 * k, com, t);
        dyn2b_v3_cross(G + 6 * k + 3, vcom, g);
        t[3] += g[0];
        t[4] += g[1];
        t[5] += g[2];
        for (r = 0; r < 6; ++r)
            out[r * stride + k] = t[r];
    }
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_MOMENTUM_H */
