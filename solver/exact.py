"""Exact Riemann solution for the EoS p = c^2 (rho - rho0) (PHYSICS.md).

Each side k = (rho_k, u_k, rho0_k, c_k) faces the contact through a shock
(p > p_k) or a rarefaction (p <= p_k); the velocity change across the wave is
(LeVeque, Finite Volume Methods for Hyperbolic Problems, ch. 14):

    f_k(p) = sqrt((p - p_k)(1/rho_k - 1/rho_k(p)))   shock
    f_k(p) = c_k ln(rho_k(p)/rho_k)                  rarefaction,
    rho_k(p) = rho0_k + p/c_k^2,

and the contact pressure solves f_L(p) + f_R(p) + u_R - u_L = 0
(scipy.optimize.brentq). u* = (u_L + u_R)/2 + (f_R(p*) - f_L(p*))/2.

The self-similar solution (``RiemannSolution.sample``): a shock facing side k
moves at u_k -+ j/rho_k with mass flux j = sqrt((p* - p_k)/(1/rho_k - 1/rho_k*));
a rarefaction is a fan between u_k -+ c_k and u* -+ c_k in which the
Riemann invariant u +- c ln(rho) is constant (dp/drho = c^2 is constant).
Linear acoustics at an interface 1 -> 2: pressure reflection
(Z2 - Z1)/(Z2 + Z1), transmission 2 Z2/(Z1 + Z2), Z = rho0 c.
"""

import math
from dataclasses import dataclass

import numpy as np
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


def acoustic_coefficients(z1, z2):
    """(reflection, transmission) of a pressure wave going from impedance z1 into z2."""
    return (z2 - z1) / (z2 + z1), 2.0 * z2 / (z1 + z2)


@dataclass(frozen=True)
class RiemannSolution:
    """The full solution rho(x/t), u(x/t), p(x/t) of the problem left | right."""

    left: Side
    right: Side

    @property
    def star(self):
        return star_state(self.left, self.right)

    def wave_speeds(self):
        """((head, tail) of the left wave, (tail, head) of the right wave); a shock has head == tail."""
        s = self.star
        out = []
        for side, rho_star, sign in ((self.left, s.rho_left, -1.0), (self.right, s.rho_right, 1.0)):
            if s.p > side.p:
                j = math.sqrt((s.p - side.p) / (1.0 / side.rho - 1.0 / rho_star))
                speed = side.u + sign * j / side.rho
                out.append((speed, speed))
            else:
                out.append((side.u + sign * side.c, s.u + sign * side.c))
        (lh, lt), (rt, rh) = out[0], (out[1][1], out[1][0])
        return (lh, lt), (rh, rt)

    def sample(self, xi):
        """(rho, u, p) at the similarity coordinates xi = (x - x0)/t (array)."""
        xi = np.asarray(xi, dtype=float)
        s = self.star
        (lh, lt), (rh, rt) = self.wave_speeds()
        L, R = self.left, self.right
        rho = np.empty_like(xi)
        u = np.empty_like(xi)
        zones = [
            (xi < lh, L.rho, L.u),
            ((xi >= lt) & (xi < s.u), s.rho_left, s.u),
            ((xi >= s.u) & (xi <= rt), s.rho_right, s.u),
            (xi > rh, R.rho, R.u),
        ]
        for mask, r, v in zones:
            rho[mask], u[mask] = r, v
        fan_l = (xi >= lh) & (xi < lt)
        u[fan_l] = xi[fan_l] + L.c
        rho[fan_l] = L.rho * np.exp((L.u - u[fan_l]) / L.c)
        fan_r = (xi > rt) & (xi <= rh)
        u[fan_r] = xi[fan_r] - R.c
        rho[fan_r] = R.rho * np.exp((u[fan_r] - R.u) / R.c)
        left_side = xi < s.u
        p = np.where(left_side, L.c ** 2 * (rho - L.rho0), R.c ** 2 * (rho - R.rho0))
        return rho, u, p


def interface_state(p1, layer1, layer2, u_ahead):
    """A shock of pressure p1 in layer1 (material at u_ahead ahead of it) reaching layer2.

    Returns the star state of the interface problem: its pressure is the
    transmitted pressure; p* - p1 is the reflected jump."""
    c1 = layer1.ca ** -0.5
    incident = Side(layer1.rho0, u_ahead, layer1.rho0, c1)
    behind = Side(incident.rho_at(p1), u_ahead + incident.f(p1), layer1.rho0, c1)
    return star_state(behind, Side(layer2.rho0, u_ahead, layer2.rho0, layer2.ca ** -0.5))
