"""Parameter studies on dask.distributed (issue: sweeps, maps, calibrating alpha_rho).

    study = load_study("studies/middle-layer.toml")     # or Study(base, axes, ...)
    outcome = run_study(study, workers=2, journal="out.nc.journal")
    ds = to_dataset(outcome); save(ds, "out.nc")

Imports dask and xarray only when a study runs, so ``import solver`` stays light;
``import solver.study`` checks that the ``study`` extra is installed.
"""

from ..extras import need

need("study", "parameter studies (sph1d study, sph1d calibrate, solver.study)")

from .dataset import load, save, to_dataset  # noqa: E402
from .measure import FAILED, NOT_RUN, OK, UNSTABLE, gauge_measures, measure  # noqa: E402
from .run import Outcome, run_study, status_counts  # noqa: E402
from .spec import METRICS, Axis, Study, apply, load_study, study_from_dict  # noqa: E402

__all__ = ["Axis", "FAILED", "METRICS", "NOT_RUN", "OK", "Outcome", "Study", "UNSTABLE", "apply",
           "gauge_measures", "load", "load_study", "measure", "run_study", "save", "status_counts",
           "study_from_dict", "to_dataset"]
