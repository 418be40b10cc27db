"""simulate(config) -> Result: the chunked run loop around the compiled leapfrog.

The compiled kernels take only arrays and scalars; this module unpacks the
Config, runs one chunk of steps per output frame (``Config.frame_dt``),
calls ``on_frame`` with every frame, polls ``should_stop`` between chunks
(a chunk of the paper's cases lasts well under a millisecond) and turns a
failed stability check into a SimulationError that says what to change.
"""

import math
import time
from dataclasses import replace

import numpy as np

from . import integrate
from .errors import SimulationError
from .kernels import KERNELS
from .rates import cfl_dt, pressure
from .rates_riemann import RIEMANN_SOLVERS, WORK_ROWS as RIEMANN_ROWS, number_density_into
from .result import Frame, Result
from .setup import initial_particles

_CAUSES = {
    integrate.NOT_FINITE: ("not_finite", "values became NaN or infinite"),
    integrate.DENSITY_NONPOSITIVE: ("density", "density fell to zero or below"),
    integrate.H_NONPOSITIVE: ("smoothing_length", "the smoothing length fell to zero or below"),
    integrate.ORDER_LOST: ("order", "neighbouring particles passed each other (interpenetration)"),
}


_ADVANCE = {"simd": integrate.advance, "scalar": integrate.advance_scalar}


def body_names(config):
    """Display names: 'projectile (gamma)', 'layer 1 (alpha)', ..."""
    names = [f"projectile ({config.projectile.name})" if config.projectile.name else "projectile"]
    for k, layer in enumerate(config.layers, 1):
        names.append(f"layer {k} ({layer.name})" if layer.name else f"layer {k}")
    return tuple(names)


def _failure(config, parts, status, step, t, particle, x):
    cause, what = _CAUSES[status]
    where = body_names(config)[parts.body[particle]]
    bound = cfl_dt(parts.h, parts.c, 1.0)
    if config.time_step == "fixed" and config.dt > 0.5 * bound:
        advice = (f"dt = {config.dt:g} is near or above the CFL bound min h/(c+1) = {bound:.3g} "
                  f"(eq. 19): use dt <= {0.25 * bound:.2g} or time_step = 'cfl'")
    elif cause == "order":
        advice = "raise alpha_u/beta_u or alpha_rho, or use a smaller dt"
    else:
        advice = "use a smaller dt (or time_step = 'cfl' with a smaller omega), or raise alpha_u"
    msg = (f"run unstable at t = {t:.4g} (step {step}): {what} at particle {particle}, "
           f"x = {x:.4g}, in the {where}; {advice}")
    return SimulationError(msg, t=t, step=step, particle=int(particle), x=float(x),
                           layer=where, cause=cause)


def surface_factors(parts, group, kind, cutoff, all_pairs):
    """(f, m g) of the Riemann SPH's density (rates_riemann.py, R1)."""
    n = parts.x.shape[0]
    n_group, n_own = np.empty(n), np.empty(n)
    work = np.empty((RIEMANN_ROWS, n))
    number_density_into(work, parts.x, parts.h, parts.body, group, kind, cutoff, all_pairs, n_group, n_own)
    f = 1.0 + np.maximum(0.0, parts.rho0 / parts.m - n_group) / n_own
    return f, parts.rho0 / np.maximum(n_group, f * n_own)


def simulate(config, on_frame=None, should_stop=None, keep_frames=True, pair_loop="simd"):
    """Run ``config`` to ``config.t_end``; see Result for what comes back.

    pair_loop: "simd" (the solver's vectorised loop, ``rates.py``) or
    "scalar" (the reference loop it is tested and benchmarked against).

    on_frame(frame): called with every output Frame (also t = 0) as the run goes.
    should_stop(): polled between chunks; True ends the run early with
    ``Result.cancelled`` set. Raises SimulationError if the run goes unstable.
    """
    started = time.perf_counter()
    if pair_loop not in _ADVANCE:
        raise ValueError(f"pair_loop must be one of {', '.join(_ADVANCE)}, got {pair_loop!r}")
    advance = _ADVANCE[pair_loop]
    riemann = config.method == "riemann"
    if riemann and pair_loop != "simd":
        raise ValueError("method 'riemann' has one pair loop, the SIMD one: use pair_loop='simd'")
    parts = initial_particles(config)
    n = parts.x.shape[0]
    kind, support = KERNELS[config.kernel]
    cutoff = config.cutoff if math.isinf(support) else support
    all_pairs = config.neighbours == "all"
    alpha_rho = config.effective_alpha_rho

    x = parts.x.copy()
    rho_h, u_h, h_h = parts.rho.copy(), parts.u.copy(), parts.h.copy()
    drho, du, dh = np.zeros(n), np.zeros(n), np.zeros(n)
    rho, u, h = rho_h.copy(), u_h.copy(), h_h.copy()
    gi = parts.gauge_index
    m = parts.m
    if riemann:
        solver_id = RIEMANN_SOLVERS[config.riemann_solver]
        group = np.maximum(parts.body, 1)  # density groups (rates_riemann.py, R1)
        norm, m_rho = surface_factors(parts, group, kind, cutoff, all_pairs)

    frames, gauge_t, gauge_u = [], [np.zeros(1)], [parts.u[gi][None, :].copy()]
    diag = {"t": [], "mass": [], "momentum": [], "kinetic_energy": [], "energy": []}
    c2 = parts.c * parts.c

    def snapshot(t, step, new_t, new_u):
        p = pressure(rho, parts.rho0, parts.c)
        return Frame(t, step, x.copy(), rho.copy(), p, u.copy(), h.copy(), new_t, new_u)

    def emit(t, step, new_t, new_u):
        diag["t"].append(t)
        diag["mass"].append(m.sum())
        diag["momentum"].append(np.dot(m, u))
        kinetic = 0.5 * np.dot(m, u * u)
        diag["kinetic_energy"].append(kinetic)
        # + the elastic energy the EoS stores, e(rho) = int p/rho^2 drho from rho0
        ratio = parts.rho0 / rho
        diag["energy"].append(kinetic + np.dot(m, c2 * (ratio - 1.0 - np.log(ratio))))
        if not keep_frames and on_frame is None:
            return None  # nobody looks at this frame: skip the copies
        frame = snapshot(t, step, new_t, new_u)
        if keep_frames:
            frames.append(frame)
        if on_frame is not None:
            on_frame(frame)
        return frame

    final = emit(0.0, 0, gauge_t[0], gauge_u[0])
    t, step, dt_prev, first, pairs, cancelled = 0.0, 0, 0.0, True, 0, False
    fixed = config.time_step == "fixed"
    total_steps = max(1, math.ceil(config.t_end / config.dt - 1e-9)) if fixed else 0
    per_frame = max(1, round(config.frame_dt / config.dt)) if fixed else 0
    while (step < total_steps) if fixed else (t < config.t_end * (1 - 1e-12)):
        if should_stop is not None and should_stop():
            cancelled = True
            break
        if fixed:
            steps, dt = min(per_frame, total_steps - step), config.dt
        else:
            span = min(config.frame_dt, config.t_end - t)
            steps = max(1, math.ceil(span / cfl_dt(h_h, parts.c, config.omega)))
            dt = span / steps
        chunk_u = np.empty((steps, gi.shape[0]))
        if riemann:
            status, done, particle, chunk_pairs = integrate.advance_riemann(
                x, rho_h, u_h, h_h, du, u, m, m_rho, norm, parts.body, group, parts.rho0, parts.c,
                steps, dt, dt_prev, first, kind, solver_id, cutoff, all_pairs,
                config.variable_h, config.eta, gi, chunk_u)
        else:
            status, done, particle, chunk_pairs = advance(
                x, rho_h, u_h, h_h, drho, du, dh, rho, u, h, m, parts.rho0, parts.c,
                steps, dt, dt_prev, first, kind, cutoff, all_pairs,
                alpha_rho, config.alpha_u, config.beta_u, config.variable_h, gi, chunk_u)
        chunk_t = (step + np.arange(1, done + 1)) * dt if fixed else t + dt * np.arange(1, done + 1)
        first, dt_prev, pairs = False, dt, pairs + chunk_pairs
        step += done
        t = step * dt if fixed else float(chunk_t[-1])
        if status != integrate.OK:
            raise _failure(config, parts, status, step, t, particle, x[particle])
        gauge_t.append(chunk_t)
        gauge_u.append(chunk_u[:done])
        integrate.full_step(rho_h, u_h, h_h, drho, du, dh, dt_prev, rho, u, h)
        final = emit(t, step, chunk_t, chunk_u[:done])

    if final is None:  # frames were not wanted: the final state still is
        final = snapshot(t, step, gauge_t[-1], gauge_u[-1])
    return Result(
        config=config,
        t=np.concatenate(gauge_t),
        gauges=np.concatenate(gauge_u),
        gauge_names=config.gauge_names,
        gauge_index=gi,
        frames=frames,
        final=final,
        body=parts.body,
        body_names=body_names(config),
        mass=m,
        diagnostics={k: np.asarray(v) for k, v in diag.items()},
        n_steps=step,
        pairs=pairs,
        wall_time=time.perf_counter() - started,
        cancelled=cancelled,
    )


def is_compiled():
    """True once the leapfrog kernel is compiled (or loaded from the cache) in this process."""
    return bool(integrate.advance.signatures)


def warm_up():
    """Compile (or load from the cache) every kernel a run can use; ~0.5 s warm, 5-10 s cold."""
    from .config import Config
    tiny = Config(n_per_length=20, t_end=4e-4, frame_dt=2e-4)
    simulate(tiny)
    simulate(replace(tiny, time_step="cfl"))
    simulate(replace(tiny, method="riemann"))
    from .reference import reference  # the Godunov reference's kernels too
    reference(tiny, 200, order=1)
    reference(tiny, 200)
