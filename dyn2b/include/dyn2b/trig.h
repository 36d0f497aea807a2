/* dyn2b/trig.h -- dyn2b_sincos: sin and cos of a joint angle at once.
 *
 * Why: every revolute joint needs both, and glibc's sincos (~120
 * instructions, with its own range reduction for any |q|) was ~60 % of a
 * folded FPK.  Joint angles are small, so this one handles
 * |q| <= DYN2B_SINCOS_MAX inline and leaves the rest to libm.
 *
 * Method (constants derived by dyn2b/tools/trig_coeffs.py, mpmath):
 * - k = nearest integer to q 2/pi, r = q - k pi/2 as a double-double
 *   rh + rl.  Cody-Waite: pi/2 = P1 + P2 + P3 + O(1e-37), P1 and P2 with
 *   33 significant bits, so k P1 and k P2 are exact for |k| < 2^20;
 *   q - k P1 is exact (Sterbenz), the rounding of  - k P2 is recovered with
 *   2Sum, k P3 is rounded (|k P3| <= 2^-46, error <= 2^-99).  So for
 *   |q| <= 2^20 the absolute error of r is ~1e-30.
 * - sin r = r + r^3 S(r^2), cos r = 1 - r^2/2 + r^4 C(r^2), S and C of
 *   degree 5: Remez fits in r^2 on |r| <= 0.7854 (pi/4 plus the few ulps
 *   the rounded quotient may add), relative error 2^-57.9 (sin) and 2^-64
 *   (cos); rl enters through the first-order terms rl cos rh, -rl sin rh;
 *   1 - r^2/2 is computed with its rounding error recovered.
 * - quadrant k mod 4: swap sin/cos if k is odd, flip sign bits; no tables,
 *   no branches.
 * Measured against long double sinl/cosl (dyn2b/tests/test_kernels.c): max
 * error < 1 ulp for |q| <= 100, absolute error ~1e-16 up to 2^20.
 * Needs IEEE double arithmetic as written (round to nearest, no
 * reassociation): under -ffast-math it is libm's sin/cos instead. */
#ifndef DYN2B_TRIG_H
#define DYN2B_TRIG_H

#include <stdint.h>
#include <string.h>
#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* |q| above this (or not finite) goes to libm: k P1, k P2 stop being exact */
#define DYN2B_SINCOS_MAX 0x1p20

/* The reduction and polynomials for DYN2B_SINCOS_MIN <= |q| <= DYN2B_SINCOS_MAX,
 * no checks, for L = 1 or 2 angles.  Written stage by stage over the lanes
 * so that for L = 2 gcc's SLP vectoriser runs both on SSE2 pairs. */
DYN2B_HOT_INLINE void dyn2b_sincos_lanes(int L, const double *q, double *s,
                                         double *c)
{
    const double
        INV_PIO2 = 0x1.45f306dc9c883p-1,                /* 2/pi */
        P1 = 0x1.921fb544p+0,                           /* 33 bits */
        P2 = 0x1.0b4611a6p-34,                          /* 33 bits */
        P3 = 0x1.3198a2e037073p-69,
        S1 = -0x1.5555555555548p-3, S2 = 0x1.111111110f7d0p-7,
        S3 = -0x1.a01a019bfdeb1p-13, S4 = 0x1.71de3567cfeeep-19,
        S5 = -0x1.ae5e5a8edae60p-26, S6 = 0x1.5d8fd0e1a0253p-33,
        C1 = 0x1.555555555554bp-5, C2 = -0x1.6c16c16c14f91p-10,
        C3 = 0x1.a01a019c844aep-16, C4 = -0x1.27e4f7eac1707p-22,
        C5 = 0x1.1ee9d7b297d45p-29, C6 = -0x1.8fa498d0932adp-37,
        SHIFTER = 0x1.8p52; /* x + 1.5*2^52 - 1.5*2^52 rounds x to an integer */
    double ks[2], rh[2], rl[2], sn[2], cn[2];
    uint64_t n[2], bs[2], bc[2];
    int i;
    for (i = 0; i < L; ++i)
        ks[i] = q[i] * INV_PIO2 + SHIFTER;
    for (i = 0; i < L; ++i) {
        const double k = ks[i] - SHIFTER;
        const double r1 = q[i] - k * P1, t = k * P2;
        const double rh0 = r1 - t;
        const double bv = rh0 - r1; /* 2Sum: e = exact (r1 - t) - rh0 */
        const double e = (r1 - (rh0 - bv)) - (t + bv);
        const double lo = e - k * P3;
        rh[i] = rh0 + lo;
        rl[i] = lo - (rh[i] - rh0);
    }
    for (i = 0; i < L; ++i) {
        const double r = rh[i], l = rl[i];
        const double z = r * r, hz = 0.5 * z, w = 1.0 - hz;
        const double ps = S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6))));
        const double pc = C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6))));
        sn[i] = r + ((l - hz * l) + r * z * ps);
        cn[i] = w + (((1.0 - w) - hz) + (z * z * pc - r * l));
    }
    /* quadrant k mod 4 = low bits of ks's significand, on the bit patterns
     * (random angles would mispredict branches).  k odd: swap; sin negated
     * for k = 2, 3 mod 4, cos for k = 1, 2 */
    memcpy(n, ks, (size_t)L * sizeof n[0]);
    memcpy(bs, sn, (size_t)L * sizeof bs[0]);
    memcpy(bc, cn, (size_t)L * sizeof bc[0]);
    for (i = 0; i < L; ++i) {
        const uint64_t x = (bs[i] ^ bc[i]) & (0u - (n[i] & 1u));
        bs[i] ^= x ^ ((n[i] & 2u) << 62);
        bc[i] ^= x ^ (((n[i] + 1u) & 2u) << 62);
    }
    memcpy(s, bs, (size_t)L * sizeof bs[0]);
    memcpy(c, bc, (size_t)L * sizeof bc[0]);
}

/* below: q^3/6 < ulp(q)/2 and q^2/2 < 2^-55 < ulp(1-)/2, so sin q rounds to q
 * (keeping -0) and cos q to 1 */
#define DYN2B_SINCOS_MIN 0x1p-27

DYN2B_HOT_INLINE void dyn2b_sincos(double q, double *s, double *c)
{
#ifndef __FAST_MATH__
    const double a = fabs(q);
    if (a < DYN2B_SINCOS_MIN) {
        *s = q;
        *c = 1.0;
        return;
    }
    if (a <= DYN2B_SINCOS_MAX) {
        dyn2b_sincos_lanes(1, &q, s, c);
        return;
    }
#endif
    *s = sin(q); /* large, Inf, NaN: libm (NaN in, NaN out; Inf -> NaN) */
    *c = cos(q);
}

/* s[0..1], c[0..1] = sin, cos of q[0..1]: dyn2b_sincos for two angles, on
 * SSE2 pairs when both are in the polynomial range */
DYN2B_HOT_INLINE void dyn2b_sincos2(const double q[2], double s[2], double c[2])
{
#ifndef __FAST_MATH__
    const double a0 = fabs(q[0]), a1 = fabs(q[1]);
    if (a0 >= DYN2B_SINCOS_MIN && a0 <= DYN2B_SINCOS_MAX
        && a1 >= DYN2B_SINCOS_MIN && a1 <= DYN2B_SINCOS_MAX) {
        dyn2b_sincos_lanes(2, q, s, c);
        return;
    }
#endif
    dyn2b_sincos(q[0], s, c);
    dyn2b_sincos(q[1], s + 1, c + 1);
}

/* s[i], c[i] = sin, cos of q[i] for i < n, two at a time */
DYN2B_HOT_INLINE void dyn2b_sincos_n(int n, const double *q, double *s,
                                     double *c)
{
    int i;
    for (i = 0; i + 1 < n; i += 2)
        dyn2b_sincos2(q + i, s + i, c + i);
    if (i < n)
        dyn2b_sincos(q[i], s + i, c + i);
}

#ifdef __cplusplus
}
#endif

#endif /* DYN2B_TRIG_H */
