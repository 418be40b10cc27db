"""The Godunov reference for stacks with Mie-Gruneisen bodies (solver.reference calls it).

The same Lagrangian scheme in mass coordinates as solver.reference, with the energy
equation: each cell carries tau = 1/rho, u and the total specific energy
E = e + u^2/2, advanced conservatively with the face states (p*, u*),

    dtau/dt = du*/dm,   du/dt = -dp*/dm,   dE/dt = -d(p* u*)/dm,

so mass, momentum and energy are conserved to round-off and a shock's jumps are the
Rankine-Hugoniot ones of the real law (solver.eos) whatever the face solver. The face
solver is Dukowicz's two-shock approximation (J. Comput. Phys. 61, 119, 1985): each
side's impedance W_k = rho_k (c_k + s_k |u* - u_k|), the shock impedance of a linear
Us-up Hugoniot (s = 0: the acoustic one for the linear law), iterated from the
acoustic guess a fixed number of times. First order in space and time (shocks keep
the L1 error first order anyway; solver.reference's MUSCL-Hancock is for the linear
law). Free ends have p = 0; the projectile/target contact opens under tension and
closes when the bodies meet, as in solver.reference. dt = cfl min(dx / c) with each
cell's own sound speed. Scaling as rates.py; e in units of u_impact^2.
"""

import math

import numpy as np

from ._jit import jit
from .eos import state

#: fixed-point iterations of the two-shock face solver (from the acoustic guess)
FACE_ITERATIONS = 4


@jit
def face(pl, ul, zl0, sl, rl, pr, ur, zr0, sr, rr):
    """(p*, u*) of the two-shock problem between left (p, u, rho c, s, rho) and right."""
    wl, wr = zl0, zr0
    p = (wr * pl + wl * pr + wl * wr * (ul - ur)) / (wl + wr)
    u = (wl * ul + wr * ur + pl - pr) / (wl + wr)
    for _ in range(FACE_ITERATIONS):
        wl = zl0 + rl * sl * abs(u - ul)
        wr = zr0 + rr * sr * abs(u - ur)
        p = (wr * pl + wl * pr + wl * wr * (ul - ur)) / (wl + wr)
        u = (wl * ul + wr * ur + pl - pr) / (wl + wr)
    return p, u


@jit
def advance_real(xf, xa, tau, u, en, m, law, rho0, c0, s, g0, contact, closed, bonded, t, t_stop, cfl,
                 gauge_cells, gauge_t, gauge_u, p, c):
    """Steps until t_stop or until the gauge buffers are full (as solver.reference's
    ``_advance``; ``en`` is the total specific energy E). Returns (t, closed, xa,
    samples written, the first cell past its Hugoniot's limit or -1)."""
    n = tau.shape[0]
    ps, us = np.empty(n + 1), np.empty(n + 1)
    k = 0
    while t < t_stop - 1e-14 and k < gauge_t.shape[0]:
        bad = -1
        for i in range(n):
            rho = 1.0 / tau[i]
            p[i], c[i], b = state(law[i], rho, en[i] - 0.5 * u[i] * u[i], rho0[i], c0[i], s[i], g0[i])
            if b and bad < 0:
                bad = i
        if bad >= 0:
            return t, closed, xa, k, bad
        dt = math.inf
        for i in range(n):
            dt = min(dt, m[i] * tau[i] / c[i])
        dt = min(cfl * dt, t_stop - t)
        for f in range(1, n):
            a, b = f - 1, f
            ps[f], us[f] = face(p[a], u[a], c[a] / tau[a], s[a], 1.0 / tau[a],
                                p[b], u[b], c[b] / tau[b], s[b], 1.0 / tau[b])
        ps[0], us[0] = 0.0, _free(p[0], u[0], c[0] / tau[0], -1.0)
        ps[n], us[n] = 0.0, _free(p[n - 1], u[n - 1], c[n - 1] / tau[n - 1], 1.0)
        ua = us[contact]
        if contact > 0:
            if closed and not bonded and ps[contact] < 0.0:
                closed = False
            if not closed:
                j = contact
                ua = _free(p[j - 1], u[j - 1], c[j - 1] / tau[j - 1], 1.0)
                us[j] = _free(p[j], u[j], c[j] / tau[j], -1.0)
                ps[j] = 0.0
        for i in range(n):
            right = ua if i == contact - 1 else us[i + 1]
            h = dt / m[i]
            tau[i] += h * (right - us[i])
            u[i] -= h * (ps[i + 1] - ps[i])
            en[i] -= h * (ps[i + 1] * right - ps[i] * us[i])
        xa, closed = move_faces(xf, xa, us, ua, dt, contact, closed)
        t += dt
        record_gauges(k, t, u, gauge_cells, gauge_t, gauge_u)
        k += 1
    return t, closed, xa, k, -1


@jit
def move_faces(xf, xa, us, ua, dt, contact, closed):
    """The faces drift with their velocities (the projectile's end xa with ``ua``); a gap
    that has closed makes the contact one face from then on. Returns (xa, closed)."""
    for f in range(xf.shape[0]):
        xf[f] += dt * us[f]
    xa += dt * ua
    if contact > 0 and not closed and xa >= xf[contact]:
        closed = True  # the gap closed: one face from now on
        xa = xf[contact] = 0.5 * (xa + xf[contact])
    if closed:
        xa = xf[contact]
    return xa, closed


@jit
def record_gauges(k, t, u, gauge_cells, gauge_t, gauge_u):
    """Sample k of the gauges: the time and each gauge cell's velocity."""
    gauge_t[k] = t
    for g in range(gauge_cells.shape[0]):
        gauge_u[k, g] = u[gauge_cells[g]]


@jit
def _free(p, u, z, side):
    """Face velocity of a free end (p* = 0) of a cell at (p, u), impedance z: its right
    end (side = +1) or its left (side = -1), acoustically: u + side p / z."""
    return u + side * p / z
