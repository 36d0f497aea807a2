"""Derive the constants of dyn2b_sincos (dyn2b/include/dyn2b/trig.h): the Cody-Waite split of pi/2 and the
minimax polynomials for sin and cos on [-pi/4, pi/4] (a little wider, because the rounded quotient q*2/pi can
put |r| a few ulps past pi/4).  Needs mpmath (not a kinlog dependency):

    pip install --target /tmp/mpm mpmath && PYTHONPATH=/tmp/mpm python dyn2b/tools/trig_coeffs.py

sin x = x + x^3 S(x^2),  cos x = 1 - x^2/2 + x^4 C(x^2);  S and C are fitted by a plain Remez exchange in
z = x^2, minimising the *relative* error of sin x resp. cos x, then rounded to double.
"""
import mpmath as mp

mp.mp.dps = 60
XMAX = mp.mpf("0.7854")          # pi/4 = 0.785398..., plus margin for the rounded quotient
ZMAX = XMAX ** 2


def split_pio2(bits=(33, 33)):
    """pi/2 = C1 + C2 + C3 + (tiny): C1, C2 with `bits` significant bits (so k*C1, k*C2 are exact for
    |k| < 2^(53-bits)), C3 rounded to a double."""
    rest, parts = mp.pi / 2, []
    for b in bits:
        e = mp.floor(mp.log(abs(rest), 2))            # rest in [2^e, 2^(e+1))
        scale = mp.mpf(2) ** (b - 1 - e)
        c = mp.floor(rest * scale) / scale           # truncate to b bits
        parts.append(c)
        rest -= c
    parts.append(mp.mpf(float(rest)))
    rest -= parts[-1]
    return parts, rest


def remez(f, w, n, a, b, iters=30):
    """Degree-n p minimising max |w (p - f)| on [a, b]."""
    m = n + 2
    ref = [a + (b - a) * (1 - mp.cos(mp.pi * i / (m - 1))) / 2 for i in range(m)]
    grid = [a + (b - a) * (1 - mp.cos(mp.pi * i / 4000)) / 2 for i in range(4001)]
    for _ in range(iters):
        A = mp.matrix(m, m)
        rhs = mp.matrix(m, 1)
        for i, z in enumerate(ref):
            for j in range(n + 1):
                A[i, j] = z ** j
            A[i, n + 1] = (-1) ** i / w(z)
            rhs[i] = f(z)
        sol = mp.lu_solve(A, rhs)
        c = [sol[j] for j in range(n + 1)]
        err = lambda z: w(z) * (mp.polyval(c[::-1], z) - f(z))
        e = [err(z) for z in grid]
        # one extremum per sign run of the error (keeps alternation), endpoints included
        ext, i = [], 0
        while i < len(grid):
            j = i
            while j + 1 < len(grid) and mp.sign(e[j + 1]) == mp.sign(e[i]):
                j += 1
            k = max(range(i, j + 1), key=lambda t: abs(e[t]))
            ext.append(grid[k])
            i = j + 1
        while len(ext) > m:                          # drop the smaller end
            if abs(err(ext[0])) < abs(err(ext[-1])):
                ext.pop(0)
            else:
                ext.pop()
        if len(ext) < m:
            break
        ref = ext
    return c, max(abs(x) for x in e)


def main():
    parts, rest = split_pio2()
    for i, p in enumerate(parts, 1):
        print(f"PIO2_{i} = {float(p).hex()}  /* {mp.nstr(p, 25)} */")
    print(f"remaining pi/2 - (C1+C2+C3) = {mp.nstr(rest, 5)}")
    print(f"2/pi = {float(2 / mp.pi).hex()}")

    def sinc(z):
        return mp.sin(mp.sqrt(z)) / mp.sqrt(z) if z else mp.mpf(1)

    def cos_(z):
        return mp.cos(mp.sqrt(z))

    eps = mp.mpf(10) ** -40
    for n in (4, 5, 6):
        # sin: S(z) ~ (sinc(z) - 1)/z, relative error of sin = z (S - f) / sinc
        fs = lambda z: (sinc(z) - 1) / z if z > eps else mp.mpf(-1) / 6 + z / 120
        ws = lambda z: z / sinc(z)
        cs, es = remez(fs, ws, n, ZMAX * mp.mpf("1e-6"), ZMAX)
        # cos: C(z) ~ (cos - 1 + z/2)/z^2, relative error of cos = z^2 (C - f) / cos
        fc = lambda z: (cos_(z) - 1 + z / 2) / z ** 2 if z > eps else mp.mpf(1) / 24 - z / 720
        wc = lambda z: z ** 2 / cos_(z)
        cc, ec = remez(fc, wc, n, ZMAX * mp.mpf("1e-6"), ZMAX)
        print(f"degree {n}: sin rel err {mp.nstr(es, 3)} (2^{mp.nstr(mp.log(es, 2), 4)}), "
              f"cos rel err {mp.nstr(ec, 3)} (2^{mp.nstr(mp.log(ec, 2), 4)})")
        for i, c in enumerate(cs, 1):
            print(f"  S{i} = {float(c).hex()}  /* {mp.nstr(c, 20)} */")
        for i, c in enumerate(cc, 1):
            print(f"  C{i} = {float(c).hex()}  /* {mp.nstr(c, 20)} */")


if __name__ == "__main__":
    main()
