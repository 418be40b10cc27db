"""Runs shared by every session of a server process: computed once, shown to all.

A class opens the same link: the default case, a preset or a lesson step. Those
runs are the same for every visitor, so a process keeps them (``SHARED``):
the main run of each preset and lesson step (frames, gauges, readouts), its
twin for the side-by-side view, and the compare view's runs of the paper's
cases (gauges only). ``panel serve --warm`` computes them all at start-up
(``warm``); without it, the first session that finishes one stores it. Any
other configuration is computed per session, as before, and not kept.

Bounded in memory by construction: only those configurations are kept (about
20 runs, ~50 MB; ``SharedRuns.nbytes`` says). A stored run is never changed: a
session gets a RunRecord of its own pointing at the same frames.
"""

import logging
import threading
import time
from dataclasses import replace

import numpy as np

import solver
from solver import PRESETS

from .runner import Runner, RunRecord

log = logging.getLogger(__name__)


def _frame_bytes(frames):
    return sum(a.nbytes for f in frames for a in vars(f).values() if isinstance(a, np.ndarray))


class SharedRuns:
    """Finished runs and compare results of the known configurations (thread-safe)."""

    def __init__(self):
        self._lock = threading.Lock()
        self._runs = {}  # Config -> finished RunRecord (status "done")
        self._gauges = {}  # Config -> Result of simulate(keep_frames=False)
        self._known = None  # the configurations worth keeping, computed on first use
        self.enabled = False

    # ----- which runs ---------------------------------------------------------
    def known(self):
        """{Config: purpose} of the runs every visitor may ask for: the explorer's run
        of each preset and lesson step, their twins, the paper's cases for Compare."""
        if self._known is None:
            from bokeh.document import Document
            from panel.io.state import set_curdoc

            from .lessons import LESSONS
            from .state import Explorer
            known = {}
            views = [{"preset": p} for p in PRESETS] + [{"lesson": k} for k in range(1, len(LESSONS) + 1)]
            with set_curdoc(Document()):  # not the session's document: these are never shown
                for view in views:
                    e = Explorer(preset=view.get("preset", "al-glass-al"))
                    if "lesson" in view:
                        e.open_lesson(view["lesson"])
                    cfg = e.config()
                    known.setdefault(cfg, "run")
                    known.setdefault(replace(cfg, density_term=not cfg.density_term), "twin")
                    e.close()
            for name in PRESETS:
                known.setdefault(solver.load_case(name), "compare")
            self._known = known
        return self._known

    # ----- the explorer's runs --------------------------------------------------
    def has(self, config):
        """True if the run of ``config`` is stored (run() would give a record)."""
        if not self.enabled:
            return False
        with self._lock:
            return config in self._runs

    def run(self, config):
        """A new RunRecord of this session for ``config`` if the run is stored, else None."""
        if not self.enabled:
            return None
        with self._lock:
            stored = self._runs.get(config)
        if stored is None:
            return None
        rec = RunRecord(config)
        rec.run_id = next(Runner._ids)
        rec.frames, rec.result, rec.readouts = stored.frames, stored.result, stored.readouts
        rec.first_frame_at = rec.finished_at = rec.submitted
        rec.status, rec.stored = "done", True
        return rec

    def keep(self, record):
        """Store a session's finished run if its configuration is a known one."""
        if not self.enabled or record.status != "done" or record.stored or record.offered:
            return
        record.offered = True
        if record.config in self.known():
            with self._lock:
                self._runs.setdefault(record.config, record)

    # ----- the compare view's runs ----------------------------------------------
    def gauges(self, config):
        """The stored result (gauges only) of a compare run, or None."""
        if not self.enabled:
            return None
        with self._lock:
            hit = self._gauges.get(config) or self._runs.get(config)
        return None if hit is None else hit.result if isinstance(hit, RunRecord) else hit

    def keep_gauges(self, config, result):
        if self.enabled and config in self.known():
            with self._lock:
                self._gauges.setdefault(config, result)

    # ----- filling ---------------------------------------------------------------
    def warm(self):
        """Compute every known run not stored yet (``panel serve --warm``); returns the seconds."""
        self.enabled = True
        t0 = time.perf_counter()
        for config, purpose in self.known().items():
            if purpose == "compare":
                if self.gauges(config) is None:
                    self.keep_gauges(config, solver.simulate(config, keep_frames=False))
            elif self.run(config) is None:
                rec = RunRecord(config)
                rec.run(lambda: False)
                if rec.status != "done":
                    log.warning("stored run %s failed: %s", config.name, rec.error)
                self.keep(rec)
        seconds = time.perf_counter() - t0
        log.info("shared runs: %d runs, %d compare results, %.0f MB, %.1f s", len(self._runs), len(self._gauges),
                 self.nbytes() / 2**20, seconds)
        return seconds

    def nbytes(self):
        """Bytes held by the stored frames and gauge histories."""
        with self._lock:
            runs, gauges = list(self._runs.values()), list(self._gauges.values())
        total = sum(_frame_bytes(r.frames) for r in runs)
        return total + sum(r.gauges.nbytes + r.t.nbytes for r in gauges)

    def clear(self):
        with self._lock:
            self._runs.clear()
            self._gauges.clear()


#: the server process's store
SHARED = SharedRuns()
