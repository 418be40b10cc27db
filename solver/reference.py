"""High-resolution reference: a Lagrangian Godunov scheme in mass coordinates.

Each body is cut into cells of mass dm = rho0 dx. With specific volume
tau = 1/rho, the Lagrangian equations (paper eq. 7a in mass coordinates)

    dtau/dt = du/dm,   du/dt = -dp/dm,   dx_face/dt = u_face

are advanced with the exact Riemann solution at every face (solver.exact,
here in compiled form: Newton on the monotone g(p) = f_L + f_R + u_R - u_L,
safeguarded against rho <= 0, from the acoustic guess). Order 2 (default) is
MUSCL-Hancock: minmod slopes inside each body, half-step evolved face states;
order 1 is plain Godunov. Shocks keep the L1 error first order either way
(measured: halving the cells divides it by 1.94-2.00); order 2 makes it ~40%
smaller. Mass never crosses a
face, so layer interfaces stay sharp. Free ends have p = 0. The
projectile/target contact is a pair of faces: apart (or pulled into tension)
each is a free surface; when they meet they become one face. Time step
dt = cfl min(dx/c). Gauges sit in the cells that contain the SPH gauges'
initial positions, so both record the same Lagrangian points. A stack with a
Mie-Gruneisen body runs the same scheme with the energy equation
(solver.reference_real, first order).
"""

import math
from dataclasses import dataclass

import numpy as np

from ._jit import jit
from .eos import KINDS, EosParams, pressure
from .errors import SimulationError
from .reference_real import advance_real, move_faces, record_gauges
from .setup import initial_particles


@jit
def _f(p, rho, pk, rho0, c):
    """Velocity jump f_k(p) and its derivative (PHYSICS.md, exact Riemann solution)."""
    rp = rho0 + p / (c * c)
    if p > pk:
        a = p - pk
        b = 1.0 / rho - 1.0 / rp
        f = math.sqrt(a * b)
        df = (b + a / (rp * rp * c * c)) / (2.0 * f) if f > 0.0 else 1e300
        return f, df
    return c * math.log(rp / rho), 1.0 / (rp * c)


@jit
def riemann(rl, ul, r0l, cl, rr, ur, r0r, cr):
    """(p*, u*) between the states (rho, u) left and right, exact to 1e-12."""
    pl = cl * cl * (rl - r0l)
    pr = cr * cr * (rr - r0r)
    pmin = max(-r0l * cl * cl, -r0r * cr * cr)
    zl, zr = rl * cl, rr * cr
    p = (zl * zr * (ul - ur) + zr * pl + zl * pr) / (zl + zr)
    if p <= pmin:
        p = 0.5 * (pmin + max(pl, pr))
    for _ in range(60):
        fl, dfl = _f(p, rl, pl, r0l, cl)
        fr, dfr = _f(p, rr, pr, r0r, cr)
        g = fl + fr + ur - ul
        step = g / (dfl + dfr)
        new = p - step
        if new <= pmin:
            new = 0.5 * (p + pmin)
        if abs(new - p) <= 1e-13 * (1.0 + abs(p)):
            p = new
            break
        p = new
    fl, _ = _f(p, rl, pl, r0l, cl)
    fr, _ = _f(p, rr, pr, r0r, cr)
    return p, 0.5 * (ul + ur) + 0.5 * (fr - fl)


@jit
def _free_right(rho, u, rho0, c):
    """Face velocity of a free right end (p = 0) of a cell."""
    f, _ = _f(0.0, rho, c * c * (rho - rho0), rho0, c)
    return u - f


@jit
def _free_left(rho, u, rho0, c):
    f, _ = _f(0.0, rho, c * c * (rho - rho0), rho0, c)
    return u + f


@jit
def _minmod(a, b):
    if a * b <= 0.0:
        return 0.0
    return a if abs(a) < abs(b) else b


@jit
def _face_states(tau, u, m, rho0, c, body, dt, second_order, tl, ul, tr, ur):
    """Per cell, the states at its left (tl, ul) and right (tr, ur) faces.

    First order: the cell averages. Second order (MUSCL-Hancock): minmod
    slopes of tau and u within each body (never across an interface, which
    stays sharp), evolved half a step with the cell's own fluxes."""
    n = tau.shape[0]
    for i in range(n):
        st = 0.0
        su = 0.0
        if second_order and 0 < i < n - 1 and body[i - 1] == body[i] == body[i + 1]:
            st = _minmod(tau[i] - tau[i - 1], tau[i + 1] - tau[i])
            su = _minmod(u[i] - u[i - 1], u[i + 1] - u[i])
        t_minus, t_plus = tau[i] - 0.5 * st, tau[i] + 0.5 * st
        if t_minus <= 0.0 or t_plus <= 0.0:
            st, t_minus, t_plus = 0.0, tau[i], tau[i]
        u_minus, u_plus = u[i] - 0.5 * su, u[i] + 0.5 * su
        c2 = c[i] * c[i]
        p_minus = c2 * (1.0 / t_minus - rho0[i])
        p_plus = c2 * (1.0 / t_plus - rho0[i])
        h = 0.5 * dt / m[i]
        dtau = h * (u_plus - u_minus)
        du = -h * (p_plus - p_minus)
        tl[i], ul[i] = t_minus + dtau, u_minus + du
        tr[i], ur[i] = t_plus + dtau, u_plus + du
        if tl[i] <= 0.0 or tr[i] <= 0.0:
            tl[i], ul[i], tr[i], ur[i] = tau[i], u[i], tau[i], u[i]


@jit
def _advance(xf, xa, tau, u, m, rho0, c, body, second_order, contact, closed, bonded, t, t_stop, cfl,
             gauge_cells, gauge_t, gauge_u):
    """Steps until t_stop or until the gauge buffers are full. Faces: xf[k]
    between cells k-1 and k; the contact face (index ``contact``) is xa
    (projectile side) and xf[contact] (target side).
    Returns (t, closed, xa, samples written)."""
    n = tau.shape[0]
    ps = np.empty(n + 1)
    us = np.empty(n + 1)
    tl, ul, tr, ur = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    k = 0
    while t < t_stop - 1e-14 and k < gauge_t.shape[0]:
        dt = math.inf
        for i in range(n):
            d = m[i] * tau[i] / c[i]
            if d < dt:
                dt = d
        dt = min(cfl * dt, t_stop - t)
        _face_states(tau, u, m, rho0, c, body, dt, second_order, tl, ul, tr, ur)
        for f in range(1, n):
            ps[f], us[f] = riemann(1.0 / tr[f - 1], ur[f - 1], rho0[f - 1], c[f - 1],
                                   1.0 / tl[f], ul[f], rho0[f], c[f])
        ps[0], us[0] = 0.0, _free_left(1.0 / tl[0], ul[0], rho0[0], c[0])
        ps[n], us[n] = 0.0, _free_right(1.0 / tr[n - 1], ur[n - 1], rho0[n - 1], c[n - 1])
        ua = us[contact]
        if contact > 0:
            if closed and not bonded and ps[contact] < 0.0:
                closed = False  # the contact cannot hold tension: it opens
            if not closed:
                j = contact
                ua = _free_right(1.0 / tr[j - 1], ur[j - 1], rho0[j - 1], c[j - 1])
                us[j] = _free_left(1.0 / tl[j], ul[j], rho0[j], c[j])
                ps[j] = 0.0
        for i in range(n):
            right = ua if i == contact - 1 else us[i + 1]
            tau[i] += dt / m[i] * (right - us[i])
            u[i] -= dt / m[i] * (ps[i + 1] - ps[i])
        xa, closed = move_faces(xf, xa, us, ua, dt, contact, closed)
        t += dt
        record_gauges(k, t, u, gauge_cells, gauge_t, gauge_u)
        k += 1
    return t, closed, xa, k


@dataclass
class ReferenceResult:
    """Same outputs as simulate(): gauges at the SPH gauges' Lagrangian points
    and profiles at the requested times (cell centres)."""

    t: np.ndarray
    gauges: np.ndarray
    gauge_names: tuple
    times: np.ndarray
    x: list
    rho: list
    p: list
    u: list
    body: np.ndarray
    n_cells: int

    def gauge(self, name):
        return self.gauges[:, self.gauge_names.index(name)]

    def profile_at(self, t):
        k = int(np.argmin(np.abs(self.times - t)))
        return self.x[k], self.rho[k], self.p[k], self.u[k]


def reference(config, cells_per_length=4000, times=None, cfl=0.5, contact="free", order=2):
    """Run the Godunov reference of ``config`` to t_end; profiles at ``times``
    (default: every Config.frame_dt). ``contact="free"`` lets the projectile/
    target contact open under tension (physical); ``"bonded"`` glues it once
    closed, as SPH's kernel sum across the contact effectively does."""
    if contact not in ("free", "bonded"):
        raise ValueError(f"contact must be 'free' or 'bonded', got {contact!r}")
    if order not in (1, 2):
        raise ValueError(f"order must be 1 (Godunov) or 2 (MUSCL-Hancock), got {order!r}")
    xs, ms, r0s, cs, bodies = [], [], [], [], []
    edges = []
    start = 0.0
    for k, body in enumerate(config.bodies):
        if k == 1:
            start += config.gap
        n = max(4, round(body.thickness * cells_per_length))
        dx = body.thickness / n
        edges.append(start + dx * np.arange(n + 1))
        ms.append(np.full(n, body.rho0 * dx))
        r0s.append(np.full(n, body.rho0))
        cs.append(np.full(n, body.c))
        bodies.append(np.full(n, k))
        xs.append(start + dx * (np.arange(n) + 0.5))
        start += body.thickness
    n_proj = ms[0].size
    xf = np.concatenate([edges[0][:-1]] + [e[:-1] for e in edges[1:-1]] + [edges[-1]])
    # the target's first face sits at the gap's far side; the projectile's end is xa
    xa = edges[0][-1]
    xf[n_proj] = edges[1][0]
    m, rho0, c, body = map(np.concatenate, (ms, r0s, cs, bodies))
    real = any(b.eos != "linear" for b in config.bodies)
    if real:  # solver.reference_real: the same scheme with the energy equation
        law = np.concatenate([np.full(mk.size, KINDS[b.eos], dtype=np.int64) for mk, b in zip(ms, config.bodies)])
        s_k = np.concatenate([np.full(mk.size, b.s) for mk, b in zip(ms, config.bodies)])
        g_k = np.concatenate([np.full(mk.size, b.gamma0) for mk, b in zip(ms, config.bodies)])
        c0 = c.copy()
        p_now, c_now = np.zeros(m.size), c.copy()
    tau = 1.0 / rho0
    u = np.where(body == 0, config.projectile_velocity, config.target_velocity).astype(float)
    centres = np.concatenate(xs)
    sph_gauges = initial_particles(config)
    gx = sph_gauges.x[sph_gauges.gauge_index]
    gauge_cells = np.array([int(np.argmin(np.abs(centres - x))) for x in gx], dtype=np.int64)

    if times is None:
        times = np.arange(0.0, config.t_end + 1e-12, config.frame_dt)
    times = np.asarray(times, dtype=float)
    gauge_t = [np.zeros(1)]
    gauge_u = [u[gauge_cells][None, :].copy()]
    en = 0.5 * u * u  # total specific energy (the real law's scheme): e = 0 at rest
    out = {"x": [], "rho": [], "p": [], "u": []}
    t, closed = 0.0, config.gap == 0.0
    buf_t, buf_u = np.empty(4096), np.empty((4096, gauge_cells.size))
    for stop in times:
        while t < stop - 1e-14:
            if real:
                t, closed, xa, k, bad = advance_real(xf, xa, tau, u, en, m, law, rho0, c0, s_k, g_k, n_proj, closed,
                                                     contact == "bonded", t, float(stop), cfl, gauge_cells,
                                                     buf_t, buf_u, p_now, c_now)
                if bad >= 0:
                    raise SimulationError(f"reference: cell {bad} compressed to the end of its Hugoniot at "
                                          f"t = {t:.4g}", t=t, step=0, particle=int(bad), x=math.nan,
                                          layer=str(config.bodies[body[bad]].name), cause="compression")
            else:
                t, closed, xa, k = _advance(xf, xa, tau, u, m, rho0, c, body, order == 2, n_proj, closed,
                                            contact == "bonded",
                                            t, float(stop), cfl, gauge_cells, buf_t, buf_u)
            gauge_t.append(buf_t[:k].copy())
            gauge_u.append(buf_u[:k].copy())
        right = xf[1:].copy()
        right[n_proj - 1] = xa
        rho = 1.0 / tau
        out["x"].append(0.5 * (xf[:-1] + right))
        out["rho"].append(rho.copy())
        if real:
            params = EosParams(law, rho0, c0, s_k, g_k)
            out["p"].append(pressure(params, rho, en - 0.5 * u * u))
        else:
            out["p"].append(c * c * (rho - rho0))
        out["u"].append(u.copy())
    gt, gu = np.concatenate(gauge_t), np.concatenate(gauge_u)
    return ReferenceResult(gt, gu, config.gauge_names, times, out["x"], out["rho"], out["p"], out["u"],
                           body, int(m.size))
