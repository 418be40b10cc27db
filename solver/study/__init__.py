"""Parameter studies on dask.distributed (issue: sweeps, maps, calibrating alpha_rho).

    study = load_study("studies/middle-layer.toml")     # or Study(base, axes, ...)
    outcome = run_study(study, workers=2, journal="out.nc.journal")
    ds = to_dataset(outcome); save(ds, "out.nc")

Imports dask and xarray only when a study runs, so ``import solver`` stays light.
"""

from .dataset import load, save, to_dataset
from .measure import FAILED, NOT_RUN, OK, UNSTABLE, gauge_measures, measure
from .run import Outcome, run_study, status_counts
from .spec import METRICS, Axis, Study, apply, load_study, study_from_dict

__all__ = ["Axis", "FAILED", "METRICS", "NOT_RUN", "OK", "Outcome", "Study", "UNSTABLE", "apply",
           "gauge_measures", "load", "load_study", "measure", "run_study", "save", "status_counts",
           "study_from_dict", "to_dataset"]
