"""One study point: run the SPH solver and reduce the run to the study's metrics.

Units are those of PHYSICS.md: velocities in units of the impact speed, times
in L/c_ref, pressures as fractions of the exact impact pressure p*
(solver.exact.impact_state). Definitions are in ``spec.METRICS``.
"""

import dataclasses
import time

import numpy as np

from ..errors import ConfigError, SimulationError
from ..metrics import gauge_l1, impact_overshoot, interface_blips
from ..simulate import simulate

#: status codes stored in the Dataset's ``status`` variable
OK, UNSTABLE, FAILED, NOT_RUN = 0, 1, 2, -1
STATUS_NAMES = {OK: "ok", UNSTABLE: "unstable", FAILED: "failed", NOT_RUN: "not run"}
ARRIVAL_THRESHOLD = 0.05

# Config fields that change only the SPH, not the physics the reference solves
_SPH_ONLY = {"alpha_rho": 0.0, "density_term": True, "eta": 1.2, "alpha_u": 1.0, "beta_u": 2.0,
             "variable_h": True, "kernel": "gaussian", "time_step": "fixed", "dt": 1e-4,
             "omega": 0.25, "neighbours": "cutoff", "cutoff": 4.0, "name": "reference"}
_REFERENCES = {}  # per worker process: physical case -> ReferenceResult


def first_crossing(t, du, level):
    """First time |du| reaches ``level`` (linear interpolation), NaN if never."""
    a = np.abs(du)
    k = int(np.argmax(a >= level))
    if a[k] < level:
        return float("nan")
    if k == 0:
        return float(t[0])
    f = (level - a[k - 1]) / (a[k] - a[k - 1])
    return float(t[k - 1] + f * (t[k] - t[k - 1]))


def gauge_measures(t, u):
    """peak, final, arrival and rise time of one gauge history ``u(t)``."""
    du = u - u[0]
    big = float(np.abs(du).max())
    arrival = first_crossing(t, du, ARRIVAL_THRESHOLD)
    rise = float("nan")
    if big >= ARRIVAL_THRESHOLD:
        # the first wave: up to the first local extreme of |du| after the arrival
        a = np.abs(du)
        start = int(np.searchsorted(t, arrival))
        stop = start
        while stop + 1 < a.size and a[stop + 1] >= a[stop] - 1e-3 * big:
            stop += 1
        jump = a[stop]
        rise = first_crossing(t, du, 0.9 * jump) - first_crossing(t, du, 0.1 * jump)
    return float(u.max()), float(u[-1]), arrival, rise


def _reference_for(config, cells, at):
    from ..reference import reference
    key = (dataclasses.replace(config, **_SPH_ONLY), cells, at)
    if key not in _REFERENCES:
        if len(_REFERENCES) > 64:
            _REFERENCES.clear()
        _REFERENCES[key] = reference(config, cells, times=[at])
    return _REFERENCES[key]


def measure(config, metrics, at, reference_cells=0, should_stop=None):
    """Run ``config`` and return (status, message, values, compute seconds).

    ``values`` maps each metric to a float or a per-gauge / per-interface list;
    an unstable run gives status UNSTABLE and the solver's explanation.
    ``should_stop``: passed to simulate(); a run it stops gives NOT_RUN."""
    t0 = time.perf_counter()
    try:
        frames = []

        def keep(frame):
            if not frames or abs(frame.t - at) < abs(frames[0].t - at):
                frames[:] = [frame]

        result = simulate(config, on_frame=keep, keep_frames=False, should_stop=should_stop)
    except SimulationError as e:
        return UNSTABLE, str(e), {}, time.perf_counter() - t0
    except (ConfigError, ValueError, FloatingPointError) as e:
        return FAILED, f"{type(e).__name__}: {e}", {}, time.perf_counter() - t0
    if result.cancelled:
        return NOT_RUN, "stopped", {}, time.perf_counter() - t0
    frame = frames[0] if frames else result.final
    out = {}
    per_gauge = [gauge_measures(result.t, result.gauges[:, k]) for k in range(result.gauges.shape[1])]
    for m, col in (("peak_velocity", 0), ("final_velocity", 1), ("arrival_time", 2), ("rise_time", 3)):
        if m in metrics:
            out[m] = [g[col] for g in per_gauge]
    if "transmitted_impulse" in metrics:
        last = result.body == result.body.max()
        out["transmitted_impulse"] = float(np.sum(result.mass[last] * (result.final.u[last] - config.target_velocity)))
    if "impact_overshoot" in metrics:
        out["impact_overshoot"] = impact_overshoot(frame, config)
    if reference_cells > 0:
        ref = _reference_for(config, reference_cells, at)
        if "l1_error" in metrics:
            out["l1_error"] = list(gauge_l1(result, ref).values())
        if "interface_blip" in metrics:
            out["interface_blip"] = interface_blips(frame, ref, config)
    return OK, "", out, time.perf_counter() - t0
