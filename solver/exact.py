"""Exact Riemann star state for the EoS p = c^2 (rho - rho0) (PHYSICS.md).

Each side k = (rho_k, u_k, rho0_k, c_k) faces the contact through a shock
(p > p_k) or a rarefaction (p <= p_k); the velocity change across the wave is
(LeVeque, Finite Volume Methods for Hyperbolic Problems, ch. 14):

    f_k(p) = sqrt((p - p_k)(1/rho_k - 1/rho_k(p)))   shock
    f_k(p) = c_k ln(rho_k(p)/rho_k)                  rarefaction,
    rho_k(p) = rho0_k + p/c_k^2,

and the contact pressure solves f_L(p) + f_R(p) + u_R - u_L = 0
(scipy.optimize.brentq). u* = (u_L + u_R)/2 + (f_R(p*) - f_L(p*))/2.
"""

import math
from dataclasses import dataclass

from scipy.optimize import brentq


@dataclass(frozen=True)
class Side:
    """A uniform state next to the contact: density, velocity, reference density, sound speed."""

    rho: float
    u: float
    rho0: float
    c: float

    @property
    def p(self):
        return self.c * self.c * (self.rho - self.rho0)

    def rho_at(self, p):
        return self.rho0 + p / (self.c * self.c)

    def f(self, p):
        """Velocity jump across the wave that takes this side to pressure p."""
        r = self.rho_at(p)
        if p > self.p:
            return math.sqrt((p - self.p) * (1.0 / self.rho - 1.0 / r))
        return self.c * math.log(r / self.rho)


@dataclass(frozen=True)
class StarState:
    p: float
    u: float
    rho_left: float
    rho_right: float


def star_state(left, right):
    """Contact pressure, velocity and the densities on either side of it."""
    def g(p):
        return left.f(p) + right.f(p) + right.u - left.u

    # rho > 0 on both sides bounds p from below; f grows like sqrt(p) above
    lo = max(-left.rho0 * left.c ** 2, -right.rho0 * right.c ** 2)
    lo += 1e-12 * max(1.0, abs(lo))
    hi = max(abs(left.p), abs(right.p), 1.0)
    while g(hi) < 0:
        hi *= 4.0
    p = brentq(g, lo, hi, xtol=1e-14, rtol=1e-14, maxiter=500)
    u = 0.5 * (left.u + right.u) + 0.5 * (right.f(p) - left.f(p))
    return StarState(p, u, left.rho_at(p), right.rho_at(p))


def impact_state(config):
    """Star state of the projectile hitting the first target layer (both at rest density)."""
    proj, first = config.projectile, config.layers[0]
    return star_state(Side(proj.rho0, config.projectile_velocity, proj.rho0, proj.c),
                      Side(first.rho0, config.target_velocity, first.rho0, first.c))
