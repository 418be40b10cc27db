"""The page's exports: the run on screen as CSV (the sidebar's buttons; the player asks
with its playhead, app.player)."""

import numpy as np

from solver.export import gauges_csv, material_labels, profiles_csv

from . import wire


def export(rec, what, time):
    """(file name, CSV text) of ``what`` ("gauges": every gauge's history and the rear
    face's; "profiles": the frame nearest ``time``) of record ``rec``; None if it has no
    frames or ``what`` is no export."""
    if rec is None or not rec.frames:
        return None
    if what == "gauges":
        fr = rec.frames
        return "gauges.csv", gauges_csv(np.concatenate([f.gauge_t for f in fr]),
                                        np.column_stack([np.concatenate([f.gauge_u for f in fr]),
                                                         np.concatenate([f.rear_u for f in fr])]),
                                        rec.config.gauge_names + (wire.REAR,))
    if what == "profiles":
        times = np.array([f.t for f in rec.frames])
        frame = rec.frames[int(np.argmin(np.abs(times - time)))]
        body = np.repeat(np.arange(len(rec.config.bodies)), rec.config.body_counts())
        return "profiles.csv", profiles_csv(frame, material_labels(rec.config, body))
    return None
