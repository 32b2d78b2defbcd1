#!/usr/bin/env python3
"""Coefficients of raster/lane_exp_log.h by Chebyshev economization.

Both kernels start from an exact Taylor series, truncated far beyond double
precision (terms below 1e-40), written in exact rational arithmetic
(fractions.Fraction; ln 2 to 60 digits from decimal). The series is rewritten
in the Chebyshev basis of the reduction interval and cut to degree d, then
turned back into power-basis coefficients (Chebyshev economization: W. H.
Press et al., Numerical Recipes, 3rd ed., sec. 5.11; the truncated Chebyshev
series is within a small factor of the minimax polynomial of that degree).
The coefficients are rounded to double once (Python's float(Fraction) rounds
to nearest), and the error of the *rounded* polynomial is measured on a dense
grid in 50-digit decimal arithmetic.

  exp2:  2^r = 1 + r * q(r),  q(r) = sum_{k>=1} (ln2)^k r^(k-1) / k!,  r in [-1/2, 1/2]
         (q is economized, the leading 1 kept exact)
  log2:  log2(m) = s * P(s^2),  s = (m-1)/(m+1),
         P(z) = (2/ln2) * sum_k z^k/(2k+1)   (atanh series, ln m = 2 atanh s;
         Abramowitz & Stegun, Handbook of Mathematical Functions, 4.1.27),
         m in [sqrt(1/2), sqrt(2)), so z in [0, ((sqrt2-1)/(sqrt2+1))^2].

  exp2 in float (powLane's last step): the same economized 1 + r*q(r), of
  degree float_exp2_degree, its coefficients rounded to float (through
  double: Fraction -> double -> float).

Usage: python3 tools/fit_exp_log_coefficients.py [exp2_degree] [log2_degree] [float_exp2_degree]
Prints C++ hex-float coefficient tables and the measured relative errors.
"""
import sys
from decimal import Decimal, getcontext
from fractions import Fraction

getcontext().prec = 60
LN2 = Fraction(Decimal(2).ln())
SQRT2 = Fraction(Decimal(2).sqrt())


def binomial_rows(n):
    rows = [[Fraction(1)]]
    for i in range(1, n + 1):
        prev = rows[-1]
        rows.append([Fraction(1)] + [prev[j - 1] + prev[j] for j in range(1, i)] + [Fraction(1)])
    return rows


def chebyshev_polys(n):
    """Power-basis coefficients of T_0..T_n."""
    t = [[Fraction(1)], [Fraction(0), Fraction(1)]]
    for k in range(2, n + 1):
        a = [Fraction(0)] + [2 * c for c in t[k - 1]]
        b = t[k - 2] + [Fraction(0)] * (len(a) - len(t[k - 2]))
        t.append([x - y for x, y in zip(a, b)])
    return t[: n + 1]


def economize(coeffs, lo, hi, degree):
    """Power series sum c_k x^k on [lo, hi] -> degree-`degree` power series in x."""
    n = len(coeffs) - 1
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    # Substitute x = mid + half*t: coefficients in t.
    rows = binomial_rows(n)
    ct = [Fraction(0)] * (n + 1)
    for k, c in enumerate(coeffs):
        for j in range(k + 1):
            ct[j] += c * rows[k][j] * mid ** (k - j) * half ** j
    # Power basis in t -> Chebyshev basis, top down.
    T = chebyshev_polys(n)
    cheb = [Fraction(0)] * (n + 1)
    rest = ct[:]
    for k in range(n, -1, -1):
        cheb[k] = rest[k] / T[k][k]
        for j in range(k + 1):
            rest[j] -= cheb[k] * T[k][j]
    # Keep T_0..T_degree, back to powers of t, then of x (t = (x - mid)/half).
    pt = [Fraction(0)] * (degree + 1)
    for k in range(degree + 1):
        for j, c in enumerate(T[k]):
            pt[j] += cheb[k] * c
    rows = binomial_rows(degree)
    px = [Fraction(0)] * (degree + 1)
    for j, c in enumerate(pt):  # c * ((x - mid)/half)^j
        for i in range(j + 1):
            px[i] += c * rows[j][i] * (-mid) ** (j - i) / half ** j
    return px


def horner(coeffs, x):
    acc = Decimal(0)
    for c in reversed(coeffs):
        acc = acc * x + c
    return acc


def to_decimal(q):
    return Decimal(q.numerator) / Decimal(q.denominator)


def to_float32(c):
    import struct
    return struct.unpack("f", struct.pack("f", float(c)))[0]


def max_relative_error(coeffs, f, lo, hi, points=4000, rounding=float):
    cd = [Decimal(rounding(c)) for c in coeffs]  # the coefficients as rounded for the kernel
    worst, where = Decimal(0), None
    lo, hi = to_decimal(lo), to_decimal(hi)
    for i in range(points + 1):
        x = lo + (hi - lo) * i / points
        exact = f(x)
        err = abs(horner(cd, x) - exact) / abs(exact)
        if err > worst:
            worst, where = err, x
    return worst, where


def log2_of(err):
    import math
    return math.log2(err) if err > 0 else float("-inf")


def main():
    exp_degree = int(sys.argv[1]) if len(sys.argv) > 1 else 9
    log_degree = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    terms = 40

    # exp2 on [-1/2, 1/2] as 1 + r*q(r): q = (2^r - 1)/r is economized, so the
    # constant term stays exactly 1 and 2^0 = 1 (exp2 of an integer is exact).
    fact = Fraction(1)
    q = []
    for k in range(1, terms + 1):
        fact *= k
        q.append(LN2 ** k / fact)
    e2 = [Fraction(1)] + economize(q, Fraction(-1, 2), Fraction(1, 2), exp_degree - 1)
    ln2d = to_decimal(LN2)
    err, at = max_relative_error(e2, lambda r: (r * ln2d).exp(), Fraction(-1, 2), Fraction(1, 2))
    print(f"// exp2: degree {exp_degree} on [-1/2, 1/2], max relative error {float(err):.3e} "
          f"(2^{log2_of(float(err)):.1f}) at r = {float(at):.4f}")
    print("inline constexpr double kExp2Coefficients[] = {")
    for c in e2:
        print(f"    {float(c).hex()},")
    print("};")

    float_degree = int(sys.argv[3]) if len(sys.argv) > 3 else 6
    e2f = [Fraction(1)] + economize(q, Fraction(-1, 2), Fraction(1, 2), float_degree - 1)
    err, at = max_relative_error(e2f, lambda r: (r * ln2d).exp(), Fraction(-1, 2), Fraction(1, 2),
                                 rounding=to_float32)
    print(f"// exp2 in float: degree {float_degree} on [-1/2, 1/2], coefficients rounded to float, max relative "
          f"error {float(err):.3e} (2^{log2_of(float(err)):.1f}) at r = {float(at):.4f} (exact arithmetic)")
    print("inline constexpr float kExp2FloatCoefficients[] = {")
    for c in e2f:
        print(f"    {to_float32(c).hex()}f,")
    print("};")

    # log2: P(z) on [0, zmax].
    zmax = ((SQRT2 - 1) / (SQRT2 + 1)) ** 2
    p = [2 / (LN2 * (2 * k + 1)) for k in range(terms)]
    pl = economize(p, Fraction(0), zmax, log_degree)
    two_over_ln2 = 2 / ln2d

    def p_exact(z):
        if z == 0:
            return two_over_ln2
        s = z.sqrt()
        return two_over_ln2 * (((1 + s) / (1 - s)).ln() / 2) / s

    err, at = max_relative_error(pl, p_exact, Fraction(0), zmax)
    print(f"// log2: P of degree {log_degree} in z on [0, {float(zmax):.6f}], max relative error "
          f"{float(err):.3e} (2^{log2_of(float(err)):.1f}) at z = {float(at):.6f}")
    print("inline constexpr double kLog2Coefficients[] = {")
    for c in pl:
        print(f"    {float(c).hex()},")
    print("};")


if __name__ == "__main__":
    main()
