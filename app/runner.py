"""Background runs for one browser session: a worker thread, the newest job wins.

No Panel here: the worker only fills a RunRecord (frames, status, error) that
the session's periodic callback reads. Frames are tagged by the record they
belong to, so a cancelled run's frames never reach the plots: the session
only ever reads the record it submitted last.
"""

import itertools
import logging
import os
import threading
import time

import numpy as np

from solver import SimulationError, is_compiled, simulate
from solver.readouts import measure
from solver.reference import reference

log = logging.getLogger(__name__)


class Job:
    """Something the worker runs: ``execute(should_stop)`` fills the record."""

    def __init__(self):
        self.run_id = None
        self.status = "queued"  # queued, compiling, running, done, cancelled, failed
        self.error = None
        self.cancelled = False
        self.submitted = time.perf_counter()
        self.finished_at = None

    @property
    def finished(self):
        return self.status in ("done", "cancelled", "failed")

    def run(self, should_stop):
        self.status = "running" if is_compiled() else "compiling"
        try:
            self.execute(should_stop)
        except SimulationError as exc:
            self.error, self.status = str(exc), "failed"
        except Exception as exc:  # a bug must not kill the worker or the server
            log.exception("run %s failed", self.run_id)
            self.error, self.status = f"internal error: {exc!r}", "failed"
        else:
            self.status = "cancelled" if self.cancelled or should_stop() else "done"
        self.finished_at = time.perf_counter()


class RunRecord(Job):
    """One simulate() call; frames are appended as the worker produces them."""

    def __init__(self, config):
        super().__init__()
        self.config = config
        self.frames = []
        self.result = None
        self.readouts = None  # solver.readouts.Readouts of the finished run
        self.first_frame_at = None
        self.stored = False  # True: the frames are the process's shared run (app.shared)
        self.offered = False  # True once offered to the shared store (app.shared.keep)

    def _add(self, frame):
        if self.first_frame_at is None:
            self.first_frame_at = time.perf_counter()
            self.status = "running"
        self.frames.append(frame)

    def execute(self, should_stop):
        self.result = simulate(self.config, on_frame=self._add, should_stop=should_stop)
        if not self.result.cancelled:  # measured here, off the server's event loop
            self.readouts = measure(self.result)

    @property
    def progress(self):
        """Fraction of t_end computed so far."""
        return self.frames[-1].t / self.config.t_end if self.frames else 0.0


class ReferenceRecord(Job):
    """The Godunov reference of a config (solver.reference), profiles at its frame times."""

    def __init__(self, config, cells_per_length):
        super().__init__()
        self.config = config
        self.cells_per_length = cells_per_length
        self.result = None

    def execute(self, should_stop):
        times = np.arange(0.0, self.config.t_end + 1e-12, self.config.frame_dt)
        self.result = reference(self.config, self.cells_per_length, times=times)

    @property
    def progress(self):
        return 1.0 if self.result is not None else 0.0


class BatchRecord(Job):
    """Several configs one after the other (the compare view): label -> Result or error.

    ``store`` (app.shared.SharedRuns): results it holds are taken from it, and
    the runs it wants are given to it."""

    def __init__(self, configs, store=None):
        super().__init__()
        self.configs = dict(configs)
        self.results = {}
        self.errors = {}
        self.store = store

    def execute(self, should_stop):
        for label, config in self.configs.items():
            if should_stop():
                return
            hit = self.store.gauges(config) if self.store is not None else None
            if hit is not None:
                self.results[label] = hit
                continue
            try:
                self.results[label] = simulate(config, should_stop=should_stop, keep_frames=False)
            except SimulationError as exc:
                self.errors[label] = str(exc)
            else:
                if self.store is not None and not self.results[label].cancelled:
                    self.store.keep_gauges(config, self.results[label])

    @property
    def progress(self):
        return (len(self.results) + len(self.errors)) / max(1, len(self.configs))


class StudyRecord(Job):
    """A parameter study (solver.study) on the shared dask client; results as they come."""

    def __init__(self, study, client_factory):
        super().__init__()
        self.study = study
        self.client_factory = client_factory
        self.total = int(np.prod(study.shape))
        self.results = []  # (index, status, values), appended from this thread only
        self.outcome = None

    def execute(self, should_stop):
        from solver.study import run_study
        self.status = "running"
        self.outcome = run_study(self.study, client=self.client_factory(), batch_size=1,
                                 on_result=lambda i, s, v: self.results.append((i, s, v)),
                                 should_stop=should_stop)

    @property
    def progress(self):
        return len(self.results) / max(1, self.total)


def _name_os_thread(name):
    """Give this thread its name in the OS too (/proc/PID/task/TID/comm, top -H; Linux,
    15 bytes), so that the solver threads can be told apart from the server's own."""
    try:
        import ctypes
        ctypes.CDLL(None).prctl(15, name.encode()[:15], 0, 0, 0)  # PR_SET_NAME
    except (OSError, AttributeError):  # not Linux: the name stays Python's only
        pass


def _lower_priority(niceness=10):
    """Give this worker thread a lower CPU priority than the server's event loop,
    so that pages, widgets and /liveness stay quick while runs compute (Linux)."""
    try:
        os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), niceness)
    except (AttributeError, OSError):  # not Linux, or not allowed: run at normal priority
        pass


class Runner:
    """A daemon worker thread, started on the first submit, that runs the newest job.

    ``submit`` cancels the job in progress (it stops at its next chunk, within
    milliseconds) and any queued one; ``close`` stops and joins the thread.
    """

    _ids = itertools.count(1)

    def __init__(self, name="sph1d-solver"):
        self.name = name
        self._cv = threading.Condition()
        self._pending = None
        self._current = None
        self._closed = False
        self._thread = None

    def submit(self, job):
        with self._cv:
            if self._closed:
                raise RuntimeError("runner is closed")
            job.run_id = next(self._ids)
            if self._current is not None:
                self._current.cancelled = True
            self._drop_pending()
            self._pending = job
            if self._thread is None:
                self._thread = threading.Thread(target=self._loop, name=self.name, daemon=True)
                self._thread.start()
            self._cv.notify()
        return job

    def _drop_pending(self):
        """The queued job, if any, will never run: it ends here as cancelled (under _cv)."""
        job, self._pending = self._pending, None
        if job is not None:
            job.cancelled = True
            job.status, job.finished_at = "cancelled", time.perf_counter()

    def cancel(self):
        with self._cv:
            for job in (self._current, self._pending):
                if job is not None:
                    job.cancelled = True

    def _loop(self):
        _name_os_thread(self.name)
        _lower_priority()
        while True:
            with self._cv:
                while self._pending is None and not self._closed:
                    self._cv.wait()
                if self._closed:
                    return
                job, self._pending = self._pending, None
                self._current = job
            job.run(lambda: job.cancelled or self._closed)
            with self._cv:
                self._current = None

    @property
    def alive(self):
        return self._thread is not None and self._thread.is_alive()

    def close(self, timeout=5.0):
        """Stop the worker; returns True when the thread has ended."""
        with self._cv:
            self._closed = True
            if self._current is not None:
                self._current.cancelled = True
            self._drop_pending()
            self._cv.notify()
        if self._thread is not None:
            self._thread.join(timeout)
            return not self._thread.is_alive()
        return True
