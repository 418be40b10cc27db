"""The runs a page shows, as jobs of app.serving.compute: each fills a record that
sessions read and send to their pages.

A RunRecord is one simulate() call. Its frames are kept (float64: exports and the
x-t raster read them) and cut into the page's chunks as they come (app.wire): the
first after ``FIRST_FRAMES`` frames, so that a page shows the new run within a
few milliseconds of its start; the next before the page, playing at normal speed
(0.25 time units per second), could run out of frames (``AHEAD``: when half of the
playback time it has been sent is over), and the rest at the end. The default run
(0.17 s of work) is three chunks: 8 frames, ~100, the rest. The chunks are made once per record, in its
worker thread, whichever and however many pages show it (app.serving.store).
Followers (``follow``) are called from the worker after each new chunk and
when the run ends.
"""

import threading
import time

import numpy as np

from solver import simulate
from solver.readouts import measure
from solver.reference import reference

from . import wire
from .serving.compute import STUDY, Job

FIRST_FRAMES = 8
#: the next chunk leaves once this fraction of the playback time the page holds is over
AHEAD = 0.5
#: the playback speed chunks are timed for (app.player.SPEEDS["normal"])
PLAY_SPEED = 0.25
#: the least time between two chunks: a run computed slower than it plays (a crowded
#: server) is sent in few messages, not one per frame
MIN_GAP_S = 0.05


class _Followed(Job):
    """A job whose record is followed by the sessions that show it."""

    def __init__(self):
        super().__init__()
        self.chunks = []
        self._followers = []
        self._lock = threading.Lock()

    def follow(self, fn):
        """Call ``fn(record)`` after each new chunk and when the run ends (from the worker)."""
        with self._lock:
            self._followers.append(fn)

    def unfollow(self, fn):
        with self._lock:
            if fn in self._followers:
                self._followers.remove(fn)

    def followed_by_others(self, fn):
        """True if anyone but ``fn`` follows the record (another page shows the run)."""
        with self._lock:
            return any(f != fn for f in self._followers)  # (bound methods: equal, not identical)

    def _tell(self):
        with self._lock:
            followers = list(self._followers)
        for fn in followers:
            try:
                fn(self)
            except Exception:  # a follower's bug is the follower's: the run goes on
                import logging
                logging.getLogger(__name__).exception("a follower of run %s failed", self.run_id)

    def on_finished(self):
        self._tell()


class RunRecord(_Followed):
    """One simulate() call: frames, the page's chunks, the result and its readouts."""

    def __init__(self, config):
        super().__init__()
        self.config = config
        self.frames = []
        self.result = None
        self.readouts = None  # solver.readouts.Readouts of the finished run
        self.html = {}  # its readouts' HTML, by what else it depends on (app.session)
        self.first_frame_at = None
        self._pending, self._first_chunk_at, self._next_at = [], None, 0.0

    def _add(self, frame):
        now = time.perf_counter()
        if self.first_frame_at is None:
            self.first_frame_at = now
        self.frames.append(frame)
        self._pending.append(frame)
        if (not self.chunks and len(self._pending) >= FIRST_FRAMES) or (self.chunks and now >= self._next_at):
            self._flush()

    def _flush(self):
        if self._pending:
            first = len(self.frames) - len(self._pending)
            self.chunks.append(wire.encode(self._pending, first, self.config.gauge_names))
            self._pending = []
            now = time.perf_counter()
            if self._first_chunk_at is None:
                self._first_chunk_at = now
            held = (self.frames[-1].t - self.frames[0].t) / PLAY_SPEED  # playback seconds sent so far
            self._next_at = max(self._first_chunk_at + AHEAD * held, now + MIN_GAP_S)
            self._tell()

    def execute(self, should_stop):
        self.result = simulate(self.config, on_frame=self._add, should_stop=should_stop)
        if not self.result.cancelled:
            self.readouts = measure(self.result)  # measured here, off the server's event loop
        self._close_chunks()

    def _close_chunks(self):
        """The last frames as the last chunk, before the record says it has finished:
        its followers are told once, and send the last chunk with the end."""
        if self._pending:
            first = len(self.frames) - len(self._pending)
            self.chunks.append(wire.encode(self._pending, first, self.config.gauge_names))
            self._pending = []

    def on_finished(self):
        self._close_chunks()  # a run that failed: the frames it made are shown
        super().on_finished()

    def whole(self):
        """The finished run as one chunk (a stored run: one message to each new page)."""
        return wire.encode(self.frames, 0, self.config.gauge_names)

    @property
    def progress(self):
        """Fraction of t_end computed so far."""
        return self.frames[-1].t / self.config.t_end if self.frames else 0.0

    @property
    def nbytes(self):
        arrays = sum(a.nbytes for f in self.frames for a in vars(f).values() if isinstance(a, np.ndarray))
        return arrays + sum(c.nbytes for c in self.chunks)


class _Profile:
    """A reference profile at one time, shaped as a solver Frame for app.wire."""

    def __init__(self, t, x, rho, p, u, gauge_t, gauge_u):
        self.t, self.x, self.rho, self.p, self.u = t, x, rho, p, u
        self.gauge_t, self.gauge_u = gauge_t, gauge_u


class ReferenceRecord(_Followed):
    """The Godunov reference of a config (solver.reference), profiles at its frame times,
    sent to the page as one chunk once computed (~0.2 s)."""

    def __init__(self, config, cells_per_length):
        super().__init__()
        self.config = config
        self.cells_per_length = cells_per_length
        self.result = None

    def execute(self, should_stop):
        times = np.arange(0.0, self.config.t_end + 1e-12, self.config.frame_dt)
        res = self.result = reference(self.config, self.cells_per_length, times=times)
        no_gauges = np.zeros((0, len(res.gauge_names)))
        profiles = [_Profile(t, res.x[k], res.rho[k], res.p[k], res.u[k], np.zeros(0), no_gauges)
                    for k, t in enumerate(res.times)]
        profiles[0].gauge_t, profiles[0].gauge_u = res.t, res.gauges
        self.chunks.append(wire.encode(profiles, 0, res.gauge_names))

    @property
    def progress(self):
        return 1.0 if self.result is not None else 0.0


class BatchRecord(_Followed):
    """Several configs one after the other (the Compare tab): label -> Result or error.

    ``store`` (a RunStore): the gauge histories it holds are taken from it, and the
    ones computed here are offered to it."""

    def __init__(self, configs, store=None):
        super().__init__()
        self.configs = dict(configs)
        self.results = {}
        self.errors = {}
        self.store = store

    def execute(self, should_stop):
        from solver import SimulationError
        for label, config in self.configs.items():
            if should_stop():
                return
            key = ("gauges", config)
            hit = self.store.get(key) if self.store is not None else None
            if hit is not None and hit.status == "done":
                self.results[label] = hit.result
                self._tell()
                continue
            try:
                res = simulate(config, should_stop=should_stop, keep_frames=False)
            except SimulationError as exc:
                self.errors[label] = str(exc)
                self._tell()
                continue
            if not res.cancelled:
                self.results[label] = res
                if self.store is not None:
                    self.store.start(key, _Done(res))
            self._tell()

    @property
    def progress(self):
        return (len(self.results) + len(self.errors)) / max(1, len(self.configs))


class _Done:
    """A finished result as a store record (Compare's gauge histories)."""

    status = "done"

    def __init__(self, result):
        self.result = result

    @property
    def nbytes(self):
        return self.result.gauges.nbytes + self.result.t.nbytes


class StudyRecord(_Followed):
    """A parameter study (solver.study): its points, as study-class jobs at the gate.

    With a dask scheduler named by SPH1D_SCHEDULER the points run there (not on
    this server's cores, so they take no turn here); else each point runs in this
    thread, waiting for a core behind every interactive run."""

    priority = STUDY
    uses_gate = False  # each point takes its own turn at the gate (execute)

    def __init__(self, study, client_factory=None, gate=None):
        super().__init__()
        self.study = study
        self.client_factory = client_factory
        self.gate = gate
        self.total = int(np.prod(study.shape))
        self.results = []  # (index, status, values), appended from this thread only
        self.outcome = None
        self.waiting = False  # True while a point waits for a core behind interactive runs

    def execute(self, should_stop):
        from solver.study import run_study
        from solver.study.measure import NOT_RUN, measure as measure_point
        if self.client_factory is not None:
            def took(i, s, v):
                self.results.append((i, s, v))
                self._tell()
            self.outcome = run_study(self.study, client=self.client_factory(), batch_size=1, on_result=took,
                                     should_stop=should_stop)
            return
        from solver.study import Outcome

        from .serving.compute import GATE
        gate, ticket = self.gate or GATE, self.ticket  # one turn at the gate per point
        self.outcome = Outcome(self.study)
        t0 = time.perf_counter()
        for i, cfg in self.study.points():
            if should_stop():
                return
            self.waiting = True
            computing, interactive, _ = gate.state()
            if computing >= gate.cores or interactive:
                self._tell()  # it waits: the tab says so
            if not gate.enter(ticket):
                return
            self.waiting = False
            try:
                status, message, values, seconds = measure_point(
                    cfg, self.study.metrics, self.study.profile_time(cfg), self.study.reference_cells,
                    should_stop=lambda: not gate.checkpoint(ticket) or should_stop())
            finally:
                gate.leave(ticket)
            if status != NOT_RUN:
                self.outcome.records[i] = (status, message, values, seconds)
                self.outcome.ran += 1
                self.results.append((i, status, values))
                self._tell()
        self.outcome.wall_time = time.perf_counter() - t0

    @property
    def progress(self):
        return len(self.results) / max(1, self.total)
