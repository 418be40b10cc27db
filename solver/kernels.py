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

_SQRT_PI = math.sqrt(math.pi)
_TRUNC_NORM = _SQRT_PI * math.erf(3.0)


@jit
def w_dw(kind, x, h):
    """Return (W(x, h), dW/dx(x, h)) for kernel id ``kind``."""
    inv_h = 1.0 / h
    if kind == GAUSSIAN:
        # the hot path: one division, one exp
        s = x * inv_h
        w = inv_h * (1.0 / _SQRT_PI) * math.exp(-s * s)
        return w, -2.0 * s * w * inv_h
    q = abs(x) * inv_h
    sign = 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)  # dW/dx(0) = 0: odd, even with a kink
    if kind == TRUNCATED_GAUSSIAN:
        if q >= 3.0:
            return 0.0, 0.0
        w = inv_h * (1.0 / _TRUNC_NORM) * math.exp(-q * q)
        return w, -2.0 * q * w * inv_h * sign
    if q >= 2.0:
        return 0.0, 0.0
    if kind == CUBIC:
        a = 2.0 / (3.0 * h)
        if q < 1.0:
            return a * (1.0 - 1.5 * q * q + 0.75 * q**3), a * (-3.0 * q + 2.25 * q * q) / h * sign
        t = 2.0 - q
        return a * 0.25 * t**3, -a * 0.75 * t * t / h * sign
    if kind == QUARTIC:
        a = 1.0 / h
        w = a * (2.0 / 3.0 - 9.0 / 8.0 * q * q + 19.0 / 24.0 * q**3 - 5.0 / 32.0 * q**4)
        dw = a * (-9.0 / 4.0 * q + 19.0 / 8.0 * q * q - 5.0 / 8.0 * q**3) / h
        return w, dw * sign
    # QUADRATIC
    a = 1.0 / h
    return a * (3.0 / 16.0 * q * q - 0.75 * q + 0.75), a * (3.0 / 8.0 * q - 0.75) / h * sign
