"""SPH interpolation kernels W(x, h) and their derivatives dW/dx in 1D.

Every kernel is normalised so that its integral over x is 1 (tested).
``x`` is the signed separation x_i - x_j, so dW/dx is odd in x.

- gaussian (paper eq. 11): W = exp(-(x/h)^2) / (h sqrt(pi)); not compact,
  below 1e-6 of its peak beyond 3.7 h, so the neighbour sum is cut at
  ``cutoff`` h_ij (default 4, PHYSICS.md).
- cubic: the M4 cubic B-spline (Monaghan 1985), support 2h, 1D factor 2/(3h).
- quartic: the quartic spline of Liu & Liu (Smoothed Particle Hydrodynamics,
  2003, eq. 3.56), support 2h, 1D factor 1/h.
- quadratic: the quadratic spline of Johnson, Stryk & Beissel (1996),
  support 2h, 1D factor 1/h.
- truncated_gaussian: the Gaussian cut at 3h (Liu & Liu 2003) and
  renormalised by erf(3) so that it still integrates to 1.

Two forms of each kernel:

- ``PAIR_KERNELS[kind](x, 1/h)``: branch-free (every ``if`` is a select), so
  the pair loop of ``rates.py`` compiles to SIMD instructions. The Gaussians
  use ``exp_neg``, a polynomial, because libm's ``exp`` is a call that LLVM
  cannot vectorise (no SVML in llvmlite's wheels).
- ``w_dw(kind, x, h)``: the scalar form with libm's ``exp``, which the
  scalar reference loop (``rates_scalar.py``) and the kernel tests use.
"""

import math

from ._jit import jit

GAUSSIAN, CUBIC, QUARTIC, QUADRATIC, TRUNCATED_GAUSSIAN = range(5)

#: kernel name -> (integer id used inside the compiled code, support in units of h;
#: inf for the Gaussian, whose sum is cut at Config.cutoff instead)
KERNELS = {
    "gaussian": (GAUSSIAN, math.inf),
    "cubic": (CUBIC, 2.0),
    "quartic": (QUARTIC, 2.0),
    "quadratic": (QUADRATIC, 2.0),
    "truncated_gaussian": (TRUNCATED_GAUSSIAN, 3.0),
}

_INV_SQRT_PI = 1.0 / math.sqrt(math.pi)
_C = tuple(1.0 / math.factorial(k) for k in range(13))  # Taylor coefficients of exp
_INV_TRUNC_NORM = 1.0 / (math.sqrt(math.pi) * math.erf(3.0))


@jit
def exp_neg(y):
    """exp(y) for y <= 0 as (T_12(y/16))^16, T_12 the degree-12 Taylor polynomial.

    Written out so that LLVM vectorises it (libm's exp is a call). The error
    of T_12 at z = y/16 is |z|^13/13! relative, times 16 after the four
    squarings, which also add <= 16 ulps: measured <= 2.9e-15 relative for
    y >= -4, 6.5e-9 at y = -16 (the Gaussian's cut-off, where W is 1e-7 of
    its peak): <= 2.3e-15 of the peak exp(0) = 1 on the whole range. Below
    y = -40 (pairs outside the cut-off, or the all-pairs sum) it returns 0,
    off by less than exp(-40) = 4e-18 (y is clamped first, so that the
    polynomial stays finite).
    """
    z = max(y, -40.0) * (1.0 / 16.0)
    # Estrin's scheme: the same polynomial as Horner's, but a dependency
    # chain of 4 multiply-adds instead of 12, so the out-of-order core
    # overlaps more pairs (the loop was latency-bound)
    z2 = z * z
    z4 = z2 * z2
    z8 = z4 * z4
    r = ((1.0 + z) + (_C[2] + _C[3] * z) * z2
         + ((_C[4] + _C[5] * z) + (_C[6] + _C[7] * z) * z2) * z4
         + (((_C[8] + _C[9] * z) + (_C[10] + _C[11] * z) * z2) + _C[12] * z4) * z8)
    r = r * r
    r = r * r
    r = r * r
    return r * r if y >= -40.0 else 0.0


@jit
def _sign(x):
    # dW/dx(0) = 0: W is even (with a kink for the splines), dW/dx odd
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)


@jit
def gaussian(x, inv_h):
    """Paper eq. 11: the hot path, one polynomial exp."""
    s = x * inv_h
    e = exp_neg(-s * s)
    # dW/dx from e directly, not from W: one multiplication fewer
    return inv_h * _INV_SQRT_PI * e, (-2.0 * _INV_SQRT_PI) * (s * inv_h) * inv_h * e


@jit
def truncated_gaussian(x, inv_h):
    q = abs(x) * inv_h
    w = inv_h * _INV_TRUNC_NORM * exp_neg(-q * q)
    inside = q < 3.0
    return (w if inside else 0.0), (-2.0 * q * w * inv_h * _sign(x) if inside else 0.0)


@jit
def cubic(x, inv_h):
    q = abs(x) * inv_h
    a = 2.0 / 3.0 * inv_h
    t = max(2.0 - q, 0.0)
    near = q < 1.0
    w = a * (1.0 - 1.5 * q * q + 0.75 * q * q * q) if near else a * 0.25 * t * t * t
    dw = a * (-3.0 * q + 2.25 * q * q) * inv_h if near else -a * 0.75 * t * t * inv_h
    return w, dw * _sign(x)


@jit
def quartic(x, inv_h):
    q = abs(x) * inv_h
    inside = q < 2.0
    w = inv_h * (2.0 / 3.0 - 9.0 / 8.0 * q * q + 19.0 / 24.0 * q * q * q - 5.0 / 32.0 * q * q * q * q)
    dw = inv_h * inv_h * (-9.0 / 4.0 * q + 19.0 / 8.0 * q * q - 5.0 / 8.0 * q * q * q)
    return (w if inside else 0.0), (dw * _sign(x) if inside else 0.0)


@jit
def quadratic(x, inv_h):
    q = abs(x) * inv_h
    inside = q < 2.0
    w = inv_h * (3.0 / 16.0 * q * q - 0.75 * q + 0.75)
    dw = inv_h * inv_h * (3.0 / 8.0 * q - 0.75)
    return (w if inside else 0.0), (dw * _sign(x) if inside else 0.0)


#: indexed by kernel id
PAIR_KERNELS = (gaussian, cubic, quartic, quadratic, truncated_gaussian)


@jit
def w_dw(kind, x, h):
    """Return (W(x, h), dW/dx(x, h)) for kernel id ``kind``, with libm's exp."""
    inv_h = 1.0 / h
    if kind == GAUSSIAN:
        s = x * inv_h
        w = inv_h * _INV_SQRT_PI * math.exp(-s * s)
        return w, -2.0 * s * w * inv_h
    if kind == TRUNCATED_GAUSSIAN:
        q = abs(x) * inv_h
        if q >= 3.0:
            return 0.0, 0.0
        w = inv_h * _INV_TRUNC_NORM * math.exp(-q * q)
        return w, -2.0 * q * w * inv_h * _sign(x)
    if kind == CUBIC:
        return cubic(x, inv_h)
    if kind == QUARTIC:
        return quartic(x, inv_h)
    return quadratic(x, inv_h)
