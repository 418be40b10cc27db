"""Choosing alpha_rho (eq. 22) with the study machinery.

Objective (stated, so that it can be argued with): at the profile time, take
the impact overshoot o (max p at the contact over the exact p*, minus 1) and
the largest interface blip b (max |p_sph - p_ref| within 3 particles of a
layer interface, over p*). alpha_rho* is the *smallest* alpha_rho on the grid
with |o| <= tol and b <= tol (tol = 0.02 by default). The new term is a
dissipation, so the shock's rise time at the gauges grows with alpha_rho; the
smallest alpha_rho that meets the tolerance is the one that smears the shock
least. Where no alpha_rho on the grid meets it, alpha_rho* is the one that
minimises max(|o|, b), and ``met`` is False.

Profiles are taken ``after`` time units after the projectile reaches the
target (t = gap / impact speed + after), so every gap is judged at the same
stage of the impact.
"""

import dataclasses

import numpy as np

from .spec import Axis, Study

TOLERANCE = 0.02


def calibration_study(base, alphas, gaps=None, after=0.2, reference_cells=4000):
    """A grid over alpha_rho (and the gap, if ``gaps``) with the metrics the objective needs."""
    gaps = tuple(float(g) for g in gaps) if gaps is not None else None
    speed = base.projectile_velocity - base.target_velocity
    t_end = max(gaps or (base.gap,)) / speed + after
    base = dataclasses.replace(base, t_end=t_end, density_term=True)
    axes = (Axis("alpha_rho", tuple(float(a) for a in alphas)),) + ((Axis("gap", gaps),) if gaps else ())
    return Study(base, axes, metrics=("impact_overshoot", "interface_blip", "rise_time"),
                 reference_cells=reference_cells, at=after, at_from_contact=True)


def alpha_star(ds, tol=TOLERANCE):
    """alpha_rho* per remaining coordinate (e.g. per gap) from a calibration Dataset.

    Returns an xarray Dataset with ``alpha_star``, ``met`` (the tolerance was
    reachable), the overshoot and blip at alpha_star, and ``objective`` =
    max(|o|, b) for every alpha."""
    import xarray as xr
    worst = np.maximum(np.abs(ds.impact_overshoot), ds.interface_blip.max("interface"))
    worst = worst.where(ds.status == 0)
    ok = worst <= tol
    alphas = ds.alpha_rho
    first_ok = alphas.where(ok).min("alpha_rho")
    best = worst.fillna(np.inf).idxmin("alpha_rho")
    met = ok.any("alpha_rho")
    star = xr.where(met, first_ok, best)
    at = dict(alpha_rho=star)
    return xr.Dataset({
        "alpha_star": star.assign_attrs(description="smallest alpha_rho with |overshoot|, blip <= tol"),
        "met": met,
        "overshoot": ds.impact_overshoot.sel(at),
        "blip": ds.interface_blip.max("interface").sel(at),
        "objective": worst.assign_attrs(description="max(|impact overshoot|, largest interface blip), of p*"),
    }, attrs={"tolerance": tol, "objective": __doc__.split("Objective")[1].split("Profiles")[0].strip()})
