"""The lead shock's path through the stack, by impedance matching in the p-u plane.

Each body's states reachable from a state (rho_k, u_k) by one wave lie on its
Hugoniot locus (exact.py's wave curves, LeVeque ch. 14):

    u = u_k + f_k(p)   a wave running right into the body (the body is right of the contact)
    u = u_k - f_k(p)   a wave running left into it,

f_k a shock for p > p_k and a rarefaction below. Where the lead shock meets a
boundary, the contact state (p*, u*) is where the locus of the body behind
(through the state behind the incident shock, running left) crosses the
locus of the body ahead (through its initial state, running right). p* is
the transmitted pressure; the wave reflected into the body behind is a shock
if p* is above the incident pressure, else a rarefaction. The transmitted
shock crosses the next body (initial, rest-density thickness d) in
d rho0 / j, j = sqrt(p*/(1/rho0 - 1/rho*)) its mass flux, which times the
next crossing and the gauges. After the last layer the lead shock meets the
free surface (p = 0): the free surface moves at u_b + c ln(rho_b/rho0),
twice the particle velocity jump in the acoustic limit. A Mie-Gruneisen body's
loci are its Hugoniot through the state and its isentrope (solver.exact).

Acoustic predictions (linear in p): at the impact p = Z1 Z2/(Z1 + Z2) (u_p - u_t);
at an interface the transmitted pressure T p_inc and the reflected jump
R p_inc, with R, T from exact.acoustic_coefficients, Z = rho0 c. All in
the non-dimensional units of PHYSICS.md ("Scales").
"""

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .exact import Side, acoustic_coefficients, star_state
from .setup import initial_particles


@dataclass(frozen=True)
class Crossing:
    """The lead shock meeting one boundary: the impact, an interface, the free surface."""

    name: str           #: "impact", "interface 1|2", ..., "free surface"
    t: float            #: when (for the impact: when the bodies touch)
    x0: float           #: the boundary's initial position (it moves with the material)
    behind: int         #: body index of the body behind (0 = projectile, k = layer k)
    ahead: int          #: body index of the body ahead; -1 at the free surface
    incident_p: float   #: pressure behind the incident shock (0 at the impact)
    incident_u: float   #: velocity behind it (the projectile's at the impact)
    incident_rho: float
    p: float            #: contact pressure p*: the transmitted pressure
    u: float            #: contact velocity u*
    rho_behind: float   #: density behind the reflected wave, in the body behind
    rho_ahead: float    #: density behind the transmitted shock (nan at the free surface)
    reflected: str      #: "shock" or "rarefaction"
    acoustic_p: float   #: the transmitted pressure of linear acoustics
    speed: float        #: the transmitted shock's speed through the rest-density body ahead (d rho0/j per time)
    incident_e: float = 0.0  #: specific internal energy behind the incident shock
    e_ahead: float = 0.0     #: ... behind the transmitted shock
    e_behind: float = 0.0    #: ... behind the reflected wave

    @property
    def reflected_jump(self):
        """Pressure jump of the reflected wave, p* - p_incident."""
        return self.p - self.incident_p

    @property
    def acoustic_jump(self):
        return self.acoustic_p - self.incident_p


def locus(rho, u, rho0, c, direction, p, law=None, e=0.0):
    """Velocities of the states at pressures ``p`` (array) reachable from
    (rho, u) of a body (rho0, c) by one wave running ``direction`` (+1 right,
    -1 left) into it: its Hugoniot locus, shock branch above its pressure,
    rarefaction branch below (a Mie-Gruneisen body's: ``law`` and the state's
    energy ``e``; the release branch is its isentrope, not the mirrored
    Hugoniot). Pressures the state cannot reach (rho <= 0 for the linear law,
    past the Hugoniot's limit or the isentrope's table) give nan."""
    side = Side(rho, u, rho0, c, law if law is not None and law.mie_gruneisen else None, e)
    out = np.full(np.shape(p), np.nan)
    flat = out.reshape(-1)
    for i, pi in enumerate(np.asarray(p, dtype=float).reshape(-1)):
        try:
            if side.rho_at(pi) > 0.0:
                flat[i] = u + direction * side.f(pi)
        except ValueError:  # beyond the real law's reach
            pass
    return out


def _shock_speed(rho0, p, rho):
    """Mass flux over rest density, j/rho0: how fast a shock of pressure p (into
    material at rest density and p = 0) crosses the body's initial thickness."""
    return math.sqrt(p / (1.0 / rho0 - 1.0 / rho)) / rho0


def _contact_time(config):
    return config.gap / (config.projectile_velocity - config.target_velocity) if config.gap > 0 else 0.0


@lru_cache(maxsize=64)
def crossings(config):
    """The lead shock's crossings in order: the impact, each interface, the free surface
    (a tuple, kept per Config: the readouts, the p-u plane and the gauge arrivals of one
    run all ask, and a real body's waves cost a few ms each)."""
    bodies = config.bodies
    edges = config.interfaces()
    x_contact = edges[2] if config.gap > 0 else edges[1]
    proj, first = bodies[0], bodies[1]
    u_p, u_t = config.projectile_velocity, config.target_velocity
    s = star_state(Side.of(proj, u=u_p), Side.of(first, u=u_t))
    z1, z2 = proj.impedance, first.impedance
    t = _contact_time(config)
    out = [Crossing("impact", t, x_contact, 0, 1, 0.0, u_p, proj.rho0, s.p, s.u, s.rho_left, s.rho_right,
                    "shock", z1 * z2 / (z1 + z2) * (u_p - u_t), _shock_speed(first.rho0, s.p, s.rho_right),
                    0.0, s.e_right, s.e_left)]
    x = x_contact
    for k in range(1, len(bodies)):
        prev = out[-1]
        layer = bodies[k]
        t += layer.thickness / prev.speed
        x += layer.thickness
        behind = Side.of(layer, prev.rho_ahead, prev.u, prev.e_ahead)
        if k + 1 < len(bodies):
            nxt = bodies[k + 1]
            s = star_state(behind, Side.of(nxt, u=u_t))
            _, trans = acoustic_coefficients(layer.impedance, nxt.impedance)
            out.append(Crossing(f"interface {k}|{k + 1}", t, x, k, k + 1, prev.p, prev.u, prev.rho_ahead,
                                s.p, s.u, s.rho_left, s.rho_right,
                                "shock" if s.p > prev.p else "rarefaction", trans * prev.p,
                                _shock_speed(nxt.rho0, s.p, s.rho_right), prev.e_ahead, s.e_right, s.e_left))
        else:  # the free surface: the pressure falls to 0 through a rarefaction
            u_free = prev.u - behind.f(0.0)
            out.append(Crossing("free surface", t, x, k, -1, prev.p, prev.u, prev.rho_ahead, 0.0, u_free,
                                behind.rho_at(0.0), math.nan, "rarefaction", 0.0, math.nan, prev.e_ahead,
                                math.nan, behind.e_at(0.0)))
    return tuple(out)


def gauge_arrivals(config):
    """{gauge name: time the lead shock reaches the gauge particle} (its initial position)."""
    parts = initial_particles(config)
    cross = crossings(config)
    out = {}
    for k, name in enumerate(config.gauge_names, 1):
        entry = cross[k - 1]  # the crossing that launched the shock into layer k
        depth = parts.x[parts.gauge_index[k - 1]] - entry.x0
        out[name] = entry.t + depth / entry.speed
    return out
