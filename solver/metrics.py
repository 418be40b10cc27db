"""Error measures of an SPH run against the reference and the exact solution.

All in the non-dimensional units of PHYSICS.md: velocity errors in units of
the impact speed, pressure errors as fractions of the exact impact pressure
p* (solver.exact.impact_state).
"""

from dataclasses import dataclass

import numpy as np

from .exact import impact_state


def gauge_l1(result, ref):
    """Per gauge: the time mean of |u_sph - u_ref| over the SPH samples."""
    out = {}
    for k, name in enumerate(result.gauge_names):
        u_ref = np.interp(result.t, ref.t, ref.gauges[:, k])
        out[name] = float(np.mean(np.abs(result.gauges[:, k] - u_ref)))
    return out


def profile_l1(frame, ref, quantity="p"):
    """Mean |q_sph - q_ref| over the particles of ``frame`` (reference at the nearest time)."""
    x, rho, p, u = ref.profile_at(frame.t)
    q_ref = {"rho": rho, "p": p, "u": u}[quantity]
    return float(np.mean(np.abs(getattr(frame, quantity) - np.interp(frame.x, x, q_ref))))


def _contact_index(config):
    return config.body_counts()[0]


def impact_overshoot(frame, config, width=10):
    """max p within ``width`` particles of the projectile/target contact, over p*, minus 1."""
    k = _contact_index(config)
    p_star = impact_state(config).p
    return float(frame.p[max(0, k - width):k + width].max() / p_star - 1.0)


def interface_blips(frame, ref, config, width=3):
    """Per target-layer interface: max |p_sph - p_ref| within ``width`` particles, over p*."""
    x, rho, p, u = ref.profile_at(frame.t)
    p_star = impact_state(config).p
    ends = np.cumsum(config.body_counts())[1:-1]  # first particle of layers 2, 3, ...
    out = []
    for k in ends:
        sl = slice(k - width, k + width)
        out.append(float(np.abs(frame.p[sl] - np.interp(frame.x[sl], x, p)).max() / p_star))
    return out


def momentum_drift(result):
    """max |P(t) - P(0)| over the run, relative to the projectile's initial momentum."""
    d = result.diagnostics["momentum"]
    n_proj = result.config.body_counts()[0]
    scale = abs(result.mass[:n_proj].sum() * result.config.projectile_velocity)
    return float(np.abs(d - d[0]).max() / scale)


@dataclass(frozen=True)
class ErrorRow:
    label: str
    gauges: dict
    profile_p: float
    overshoot: float
    blips: list
    momentum: float


def error_row(label, result, ref, at):
    """Gauge L1 over the whole run; profile measures at time ``at``: the impact
    overshoot only means something while the contact still holds the impact
    state (the paper's figures use t = 0.2)."""
    f = result.frame_at(at)
    return ErrorRow(label, gauge_l1(result, ref), profile_l1(f, ref, "p"),
                    impact_overshoot(f, result.config), interface_blips(f, ref, result.config),
                    momentum_drift(result))


def format_table(rows):
    """The error table printed by ``sph1d compare``."""
    names = list(rows[0].gauges)
    head = (f"{'run':<30}" + "".join(f"{'L1 u ' + g:>10}" for g in names) + f"{'L1 p(at)':>13}"
            f"{'overshoot':>11}" + "".join(f"{'blip ' + str(k + 1):>9}" for k in range(len(rows[0].blips)))
            + f"{'momentum':>11}")
    lines = [head]
    for r in rows:
        lines.append(f"{r.label:<30}" + "".join(f"{r.gauges[g]:>10.4f}" for g in names) + f"{r.profile_p:>13.4f}"
                     f"{r.overshoot:>+11.2%}" + "".join(f"{b:>9.2%}" for b in r.blips) + f"{r.momentum:>11.1e}")
    return "\n".join(lines)
