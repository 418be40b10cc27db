"""Session state and logic of the explorer: a Parameterized testable without a browser.

Data flow: a parameter change -> ``restart`` builds a Config and submits it to
this session's Runner (a worker thread); the worker appends frames to the
RunRecord; ``tick`` (a periodic callback in the session, every TICK_MS)
reads only the newest record, streams its new gauge rows into a Buffer, moves
the playhead and sends the frame under it through a Pipe. The solver never
waits for the browser, and frames of a cancelled run are never read.
"""

import contextlib
import io
import logging
import time
import weakref
from dataclasses import replace

import numpy as np
import panel as pn
import param

import solver
from solver import PRESETS, ConfigError, Layer
from solver import metrics
from solver.export import gauges_csv, material_labels, profiles_csv
from solver.kernels import KERNELS
from solver.materials import MATERIALS

from solver.materials import MATERIALS as _LIBRARY
from solver.simulate import body_names

from . import panel_writes, plots, query
from .page import release_memory_soon
from .bodies import BODIES
from .lessons import LESSONS
from .live import LiveFigures
from .readouts_view import readouts_html
from .runner import BatchRecord, ReferenceRecord, Runner, RunRecord
from .shared import SHARED
from .study_view import StudyView

log = logging.getLogger(__name__)
panel_writes.mend()  # else a run's last updates can stay queued in Panel forever

#: 30 ms: ~30 frames per second reach a page (40 ms gave 24/s, a stutter on a projector)
TICK_MS = 30
LOOP_SHARE_MS = 8  # per shown page: 3 pages or fewer tick every 30 ms, 10 every 80 ms
_OPEN = weakref.WeakSet()  # the Explorers of this process whose page is shown in a browser, not closed
REFERENCE_CELLS = 1500  # per unit length: ~4x finer than the SPH's L1 error at n = 400, ~0.2 s a case
#: playback speeds of the slow / normal / fast buttons (time units per second)
SPEEDS = {"slow": 0.05, "normal": 0.25, "fast": 1.0}
#: URL keys that belong to the page, not to the Explorer (Panel's ``theme``: the header's light/dark switch)
PAGE_KEYS = ("theme",)
REAL_CASES = ["al-glass-al", "al-carbon-al", "st-glass-st", "st-carbon-st"]
CURRENT = "current settings"
_MATERIAL_CHOICES = ["custom"] + list(MATERIALS)


#: a shown page counts as in use this long after it last played or was touched
ACTIVE_S = 10.0


def animating():
    """True while a page shown in a browser plays its run (the run may still be
    computing), or played or was touched (a key, a step, the time slider) within
    ACTIVE_S. app.pool builds no page meanwhile: a build holds the event loop for
    ~0.5 s; that page's playback froze for 0.6-1.7 s, 3 s after each visitor came,
    and a slider moved just after a playback waited for the build in progress
    (median 0.74 s against 0.24 s without the pool; benchmarks/app_latency.py)."""
    now = time.monotonic()
    return any(e.playing or now - e._active_at < ACTIVE_S for e in list(_OPEN))


def _rho0(default):
    return param.Number(default, bounds=(0.01, 20.0), step=0.01, doc="reference density rho0 "
                        "(units of the projectile's density)")


def _ca(default):
    return param.Number(default, bounds=(0.01, 50.0), step=0.01, doc="Cauchy number Ca = rho0 u^2/K")


def _material():
    return param.Selector(default="custom", objects=_MATERIAL_CHOICES,
                          doc="library material in physical units, or custom rho0/Ca")


class Explorer(param.Parameterized):
    """The live explorer of one browser session (its page: app.widgets.build_page)."""

    preset = param.Selector(default="al-glass-al", objects=list(PRESETS), doc="the paper's cases")
    impact_speed = param.Number(10.0, bounds=(0.5, 30.0), step=0.5, doc="impact speed (km/s)")
    reference_density = param.Number(2700.0, bounds=(100.0, 25000.0), step=10.0,
                                      doc="projectile density (kg/m3): the density scale")
    material_projectile = _material()
    rho0_projectile = _rho0(1.0)
    ca_projectile = _ca(3.7)
    material_layer1 = _material()
    rho0_layer1 = _rho0(1.0)
    ca_layer1 = _ca(3.7)
    material_layer2 = _material()
    rho0_layer2 = _rho0(0.7037)
    ca_layer2 = _ca(7.6)
    material_layer3 = _material()
    rho0_layer3 = _rho0(1.0)
    ca_layer3 = _ca(3.7)
    alpha_rho = param.Number(0.3, bounds=(0.0, 2.0), step=0.01, doc=(
        "Strength of the paper's pressure diffusion in the continuity equation (eq. 22): it smooths "
        "pressure jumps between particles, which removes the spurious blips at interfaces."))
    density_term = param.Boolean(True, doc="the paper's new density term (eq. 22)")
    gap = param.Number(0.0, bounds=(0.0, 0.5), step=0.01, doc=(
        "Distance the projectile flies before it touches the target (units of L); the bodies "
        "close it at their relative speed."))
    n_per_length = param.Integer(400, bounds=(50, 4000), step=50, doc="particles per unit length")
    t_end = param.Number(0.75, bounds=(0.01, 3.0), step=0.01, doc="end time")
    eta = param.Number(1.2, bounds=(0.5, 4.0), step=0.05, doc=(
        "Smoothing length over particle spacing, h = eta dx: how many neighbours each particle "
        "averages over; larger smooths shocks more."))
    kernel = param.Selector(default="gaussian", objects=list(KERNELS), doc=(
        "The smoothing function W(x, h) each particle spreads over its neighbours; the paper uses "
        "the Gaussian (eq. 11)."))
    time_step = param.Selector(default="fixed", objects=["fixed", "cfl"])
    dt = param.Number(1e-4, bounds=(1e-6, 1e-3), doc="fixed time step")
    omega = param.Number(0.25, bounds=(0.01, 1.0), step=0.01, doc=(
        "CFL safety factor (eq. 19): the time step as a fraction of the time a sound wave needs "
        "to cross one smoothing length."))
    spall_strength = param.Number(1.5, bounds=(0.01, 100.0), step=0.1, doc=(
        "Tension (GPa) the material withstands before it breaks apart (spalls); compared with the "
        "run's most negative pressure when the materials are physical."))
    lesson = param.Integer(0, bounds=(0, len(LESSONS)), doc="the Lesson step shown (0: none)")
    lesson_caption = param.String("")
    readouts = param.String("", doc="the wave readouts of the finished run (HTML)")

    playing = param.Boolean(True)
    speed = param.Number(0.25, bounds=(0.01, 2.0), step=0.01, doc="playback: time units per second")
    time = param.Number(0.0, bounds=(0.0, 0.75), step=0.0025, doc="playhead")
    progress = param.Integer(0, bounds=(0, 100))
    status = param.String("")
    message = param.String("", doc="the last error or warning shown to the user")
    compare_cases = param.ListSelector(default=list(REAL_CASES), objects=list(PRESETS) + [CURRENT])
    compare_status = param.String("")
    legend = param.String("")
    shown_time = param.String("t = 0.0000", doc="time of the frame on screen")
    show_reference = param.Boolean(False, doc="overlay the Godunov reference (solver.reference)")
    side_by_side = param.Boolean(False, doc="the same run with the new term switched the other way, "
                                 "beside it (the paper's Fig. 3 vs Fig. 4)")
    reference_text = param.String("", doc="L1 errors against the reference")

    CONFIG_PARAMS = ("impact_speed", "reference_density",
                     *(f"{k}_{b}" for b in BODIES for k in ("material", "rho0", "ca")),
                     "alpha_rho", "density_term", "gap", "n_per_length", "t_end", "eta", "kernel",
                     "time_step", "dt", "omega")
    URL_PARAMS = ("lesson", "preset") + CONFIG_PARAMS + ("show_reference", "side_by_side", "spall_strength")

    def __init__(self, **params):
        preset = params.get("preset", self.param.preset.default)
        super().__init__(preset=preset)
        self._doc = pn.state.curdoc
        self._notifications = pn.state.notifications if self._doc is not None else None
        self._names = {}
        self._geometry = None
        self.runner = Runner("sph1d-solver")
        self.compare_runner = Runner("sph1d-compare")
        self.reference_runner = Runner("sph1d-reference")
        self.twin_runner = Runner("sph1d-twin")
        self._twin = None
        self.live = None  # the figures, built once the parameters are set
        self._xt_shown = None
        self._reference = None
        self._reference_shown = False
        self._record = None
        self._compare = None
        self._compare_sent = -1
        self._started = self._closed = False
        self._batch, self._restart_due = 0, False  # _one_restart
        self._periodic = None
        self._ticking = False
        self._last_tick = None
        self._active_at = -ACTIVE_S  # when the page last played or was touched (animating)
        self._frame_index = -1
        self._sent_frames = 0
        self._notified = set()
        self._readouts_of = None  # the run whose readouts are shown
        self.shown_frame = None
        self._apply_preset(preset)
        self.param.update(**{k: v for k, v in params.items() if k != "preset"})
        cfg = self._safe_config() or solver.load_case(preset)
        self._view_config(cfg)
        self.live = LiveFigures(cfg, self._ranges, self.show_reference, self.side_by_side,
                                self.param.compare_cases.objects)
        self.live.show_config(cfg, self._colors, self._ranges)
        self.study = StudyView(self)
        if self._doc is not None and self._doc.session_context is not None:
            pn.state.on_session_destroyed(self._on_session_destroyed)

    # ----- configuration ------------------------------------------------
    def _apply_preset(self, name):
        cfg = solver.load_case(name)
        values = {"alpha_rho": cfg.alpha_rho, "gap": cfg.gap, "n_per_length": cfg.n_per_length,
                  "t_end": cfg.t_end, "density_term": cfg.density_term, "kernel": cfg.kernel, "eta": cfg.eta,
                  "time_step": cfg.time_step, "dt": cfg.dt, "omega": cfg.omega}
        for key, body in zip(BODIES, cfg.bodies):
            values.update({f"material_{key}": "custom", f"rho0_{key}": body.rho0, f"ca_{key}": body.ca})
            self._names[key] = body.name
        self._geometry = cfg
        self.param.update(**values)

    @param.depends("preset", watch=True)
    def _on_preset(self):
        with self._one_restart():
            self._apply_preset(self.preset)

    @param.depends("impact_speed", "reference_density", *(f"material_{b}" for b in BODIES), watch=True)
    def _on_material(self):
        """Library materials give rho0 and Ca from the impact speed (paper eq. 6)."""
        values = {}
        if self.material_projectile != "custom":
            values["reference_density"] = MATERIALS[self.material_projectile].density
        ref = values.get("reference_density", self.reference_density)
        for b in BODIES:
            key = getattr(self, f"material_{b}")
            if key != "custom":
                rho0, ca = MATERIALS[key].nondim(self.impact_speed, ref)
                values[f"rho0_{b}"], values[f"ca_{b}"] = round(rho0, 6), round(ca, 6)
                self._names[b] = key
        self.param.update(**values)

    def config(self):
        """The solver Config of the current controls (ConfigError if refused)."""
        geo = self._geometry
        bodies = [Layer(getattr(self, f"rho0_{b}"), getattr(self, f"ca_{b}"), g.thickness, self._names[b])
                  for b, g in zip(BODIES, geo.bodies)]
        frame_dt = max(geo.frame_dt, self.t_end / 600)  # at most ~600 frames per run
        return solver.Config(
            name=self.preset, projectile=bodies[0], layers=tuple(bodies[1:]),
            projectile_velocity=geo.projectile_velocity, target_velocity=geo.target_velocity,
            gap=self.gap, n_per_length=self.n_per_length, alpha_rho=self.alpha_rho, eta=self.eta,
            density_term=self.density_term, kernel=self.kernel, time_step=self.time_step,
            dt=self.dt, omega=self.omega, t_end=self.t_end, frame_dt=frame_dt)

    def _safe_config(self):
        try:
            return self.config()
        except ConfigError:
            return None

    @param.depends(*CONFIG_PARAMS, watch=True)
    def _on_config(self):
        if self._batch:
            self._restart_due = True
            return
        self._write_url()
        self.restart()

    @contextlib.contextmanager
    def _one_restart(self):
        """Several settings changed together (a preset, a lesson step, a URL's query)
        restart the run once, at the end, with all of them: a lesson step restarted it
        twice (its preset, then its settings), each time resetting every figure and
        drawing a first frame, ~35 ms apiece for a teacher's link to step 4 (app.pool)."""
        self._batch += 1
        try:
            yield
        finally:
            self._batch -= 1
            if self._batch == 0 and self._restart_due:
                self._restart_due = False
                if self.live is not None:
                    self.live.set_twin_visible(self.side_by_side)
                self._write_url()
                self.restart()

    # ----- URL ----------------------------------------------------------
    def apply_query(self, args):
        """Apply URL query values; refused ones are reported and the defaults kept.
        ``lesson=N`` first applies step N's settings; the URL's other values win."""
        args = {k: v for k, v in args.items() if k not in PAGE_KEYS}
        updates, errors = query.parse(args, self, self.URL_PARAMS)
        with self._one_restart():
            if updates.get("lesson"):
                self.open_lesson(updates.pop("lesson"))
            updates.pop("lesson", None)
            if "preset" in updates:
                self.preset = updates.pop("preset")
            if updates:
                self.param.update(**updates)
        if errors:
            self._warn("; ".join(errors))
        return errors

    @classmethod
    def takes_query(cls, args):
        """True if a page already built with the defaults can take the URL query ``args``
        (app.pool): every value accepted and none that shapes the page (PAGE_KEYS)."""
        if any(k in PAGE_KEYS for k in args):
            return False
        return not query.parse(args, cls, cls.URL_PARAMS)[1]

    def take_query(self, args):
        """A built page's visitor's URL query (app.pool): applied as ``apply_query`` does
        before a build, and, if a stored run is now the page's, its first frame drawn at
        once, as ``attach`` does (the page arrives with it); another run is computing."""
        self.apply_query(args)
        rec = self._record
        if rec is not None and self._started and self._sent_frames == 0 and SHARED.has(rec.config):
            self._tick_run(0.0)

    def _write_url(self):
        if self._doc is not None and pn.state.location is not None:
            pn.state.location.update_query(**query.encode(self, self.URL_PARAMS))

    # ----- lessons ----------------------------------------------------------
    def open_lesson(self, k):
        """Step k of LESSONS (1-based): its settings, its caption; 0 closes the lesson."""
        k = int(np.clip(k, 0, len(LESSONS)))
        if k == 0:
            self.param.update(lesson=0, lesson_caption="")
            return
        step = LESSONS[k - 1]
        settings = dict(step["settings"])
        with self._one_restart():
            if "preset" in settings:  # first: a preset sets every control, the step then changes some
                self.preset = settings.pop("preset")
            self.param.update(**settings, lesson=k, lesson_caption=f"**{step['title']}**\n\n{step['caption']}")
        self._write_url()

    def next_lesson(self, *_):
        self.open_lesson(self.lesson % len(LESSONS) + 1)

    def previous_lesson(self, *_):
        self.open_lesson((self.lesson - 2) % len(LESSONS) + 1 if self.lesson else len(LESSONS))

    # ----- running --------------------------------------------------------
    def attach(self):
        """In a server session: the first run starts at once (computing while the browser
        loads the page; a stored run costs nothing), and once the browser shows the page
        a tick every TICK_MS draws it. A stored first run is set up, and its first
        frame and gauge histories drawn, inside the page's build: the page arrives
        with them (its first frame needs no tick after "document ready"), a page built
        ahead for the pool (app.pool) is serialised then (app.snapshot) as its
        visitor's websocket gets it, and a page built on request is the same page.

        Bokeh's own periodic callback, not Panel's (which waits for "document
        ready" per call), added at ready: a session no browser shows (bokeh.client,
        the ``--warm`` session) costs the event loop nothing after its build."""
        if self._periodic is None and not self._closed:
            cfg = self._safe_config()
            if cfg is not None and SHARED.has(cfg):
                self.start()  # a stored run: set up now, inside the page's build,
                self._tick_run(0.0)  # and its first frame drawn: the page arrives with it
            else:
                self._doc.add_timeout_callback(self.start, 0)
            pn.state.onload(self._on_ready)

    def _page_left(self):
        """True once the browser that showed the page has closed its websocket."""
        ctx = self._doc.session_context if self._doc is not None else None
        session = getattr(ctx, "session", None)
        return session is not None and session.connection_count == 0

    def _on_ready(self):
        """The browser shows the page: from now on ticks draw, and playback's clock runs."""
        if self._closed or self._periodic is not None:
            return
        _OPEN.add(self)
        self.start()
        self.tick()  # the first frame now, not a tick period later
        self._periodic = self._doc.add_periodic_callback(self.tick, TICK_MS)

    def start(self):
        """First run of the session."""
        if self._started or self._closed:
            return
        self._started = True
        self.restart()

    def restart(self):
        """Cancel the run in progress and start one with the current controls."""
        if not self._started or self._closed:
            return
        try:
            cfg = self.config()
        except ConfigError as exc:
            self._fail(f"Settings refused: {exc}")
            return
        if self._record is not None and self._record.status == "failed":
            self.message = ""  # the error belonged to the previous settings
        stored = SHARED.run(cfg)
        if stored is not None:
            self.runner.cancel()
            self._record = stored
        else:
            self._record = self.runner.submit(RunRecord(cfg))
        self._view_config(cfg)
        self.live.reset(self._ranges)
        self.live.show_config(cfg, self._colors, self._ranges)
        self.readouts = ""
        self.reference_text = ""
        self._twin = None
        if self.side_by_side:
            self._submit_twin(cfg)
        self._reference, self._reference_shown = None, False
        if self.show_reference:
            self._reference = self.reference_runner.submit(ReferenceRecord(cfg, REFERENCE_CELLS))
        self._sent_frames = 0
        self._frame_index = -1
        self.shown_frame = None
        self._ticking = True
        try:
            self.param.time.bounds = (0.0, cfg.t_end)
            self.param.update(time=0.0, playing=True, progress=0)
        finally:
            self._ticking = False
        self.status = "compiling the solver (first run in this server process)..." \
            if not solver.is_compiled() else "starting..."

    def _view_config(self, cfg):
        self._colors = plots.material_colors(cfg)
        self.legend = plots.legend_html(self._colors)
        self._ranges = plots.axis_ranges(cfg)
        body = np.repeat(np.arange(len(cfg.bodies)), cfg.body_counts())
        self._labels = material_labels(cfg, body)
        self._layers = np.asarray(body_names(cfg))[body]

    def tick(self):
        """Periodic callback: stream what the worker produced since the last tick.

        With many sessions the ticks share the server's event loop: each session
        then updates its page less often (every TICK_MS, at least LOOP_SHARE_MS per
        open session), so the loop keeps time for pages, widgets and /liveness."""
        if self._page_left():
            # the browser has gone: its runs stop now; Bokeh destroys the session
            # SESSION_LIFETIME_MS later (app.devserver), which a crowd's late sockets need
            self.close()
            return
        now = time.perf_counter()
        if self._last_tick is not None and now - self._last_tick < LOOP_SHARE_MS * len(_OPEN) / 1000:
            return
        wall = 0.0 if self._last_tick is None else min(now - self._last_tick, 0.25)
        self._last_tick = now
        if self.playing:
            self._active_at = time.monotonic()
        # No hold around the tick: a plain doc.hold() lost Panel's widget updates
        # with many sessions (Panel 1.9 writes them straight to the socket), and
        # Panel 1.10's pn.io.hold() writes the browser's own slider changes, taken
        # in while it holds, back to the browser, where a stale one can overwrite
        # the value the user has just set (tests/browser: 2 runs in 3 failed)
        try:
            self._tick_run(wall)
            self._tick_compare()
            self.study.tick()
        except Exception:  # never let a display bug kill the session's callback
            log.exception("tick failed")

    @param.depends("show_reference", watch=True)
    def _on_show_reference(self):
        if self.live is None:
            return
        self._write_url()
        self.live.set_reference_visible(self.show_reference)
        rec = self._record
        if self.show_reference and rec is not None and self._reference is None:
            self._reference = self.reference_runner.submit(ReferenceRecord(rec.config, REFERENCE_CELLS))
            self._reference_shown = False

    def _submit_twin(self, cfg):
        twin = replace(cfg, density_term=not cfg.density_term)
        stored = SHARED.run(twin)
        if stored is not None:
            self.twin_runner.cancel()
        self._twin = stored or self.twin_runner.submit(RunRecord(twin))
        label = f"with the new term (alpha_rho = {twin.alpha_rho:g})" if twin.density_term \
            else "standard SPH (no density term)"
        # shown (and built) here: a lesson step that turns side_by_side on restarts the run
        # (its settings) before the side_by_side watcher shows the figure
        self.live.set_twin_visible(True)
        self.live.twin_figure.title.text = f"pressure p, {label}"

    @param.depends("side_by_side", watch=True)
    def _on_side_by_side(self):
        if self.live is None:
            return
        if self._batch:  # the batch's one restart shows the twin of its new run
            self._restart_due = True
            return
        self._write_url()
        self.live.set_twin_visible(self.side_by_side)
        rec = self._record
        if self.side_by_side and rec is not None and self._twin is None:
            self._submit_twin(rec.config)
            self._frame_index = -1

    def _tick_reference(self, rec):
        ref = self._reference
        if ref is None or ref.config is not rec.config or not ref.finished:
            return
        if ref.status == "failed":
            self.reference_text = f"reference failed: {ref.error}"
            self._reference = None
            return
        res = ref.result
        if not self._reference_shown:
            self._reference_shown = True
            self.live.set_reference_gauges(res)
            self._frame_index = -1  # redraw the frame with its reference profile
        if rec.status == "done" and not self.reference_text:
            l1 = metrics.gauge_l1(rec.result, res)
            self.reference_text = "L1 vs reference: " + ", ".join(f"u {g} {v:.4f}" for g, v in l1.items())

    def _tick_run(self, wall):
        rec = self._record
        if rec is None:
            return
        self._tick_reference(rec)
        frames = rec.frames
        n = len(frames)
        cfg = rec.config
        if n > self._sent_frames:
            new = frames[self._sent_frames:n]
            self.live.stream_gauges(cfg.gauge_names, np.concatenate([f.gauge_t for f in new]),
                                    np.concatenate([f.gauge_u for f in new]))
            self._sent_frames = n
        if n:
            newest = frames[n - 1].t
            if self.playing:
                t = min(self.time + self.speed * wall, newest)
                self._set_time(t)
                if rec.finished and t >= newest:
                    self.playing = False
            self._show(rec, self.time)
        self.progress = int(round(100 * rec.progress))
        self.status = self._status_text(rec)
        if rec.status == "done" and self._xt_shown is not rec:
            self._xt_shown = rec
            SHARED.keep(rec)
            self.live.show_xt(rec, self._ranges)
            self._show_readouts(rec)
        if self._twin is not None and self._twin.status == "done":
            SHARED.keep(self._twin)
        if rec.status == "done" and not self.playing and self._compare is None:
            self.run_compare()  # once the first run has played, not competing with it
        if rec.status == "failed" and rec.run_id not in self._notified:
            self._notified.add(rec.run_id)
            self._fail(rec.error)

    def _status_text(self, rec):
        t_now = rec.frames[-1].t if rec.frames else 0.0
        if rec.status == "compiling":
            return "compiling the solver (first run in this server process, a few seconds)..."
        if rec.status == "running":
            return f"running: t = {t_now:.3f} of {rec.config.t_end:g}"
        if rec.status == "done" and rec.stored:
            # short: it must fit a phone's width (the run is the process's shared one, app.shared)
            return f"run {rec.run_id} done: {rec.config.n_particles} particles, {rec.result.n_steps} steps (shared)"
        if rec.status == "done":
            wall = rec.finished_at - rec.submitted
            return (f"run {rec.run_id} done: {rec.config.n_particles} particles, {rec.result.n_steps} steps "
                    f"in {wall:.2f} s")
        if rec.status == "failed":
            return f"stopped at t = {t_now:.3f}: {rec.error}"
        return rec.status

    def _set_time(self, t):
        self._ticking = True
        try:
            self.time = t
        finally:
            self._ticking = False

    @param.depends("time", watch=True)
    def _on_scrub(self):
        if self._ticking:
            return
        self._active_at = time.monotonic()
        self.playing = False
        if self._record is not None:
            self._show(self._record, self.time)

    def _show(self, rec, t):
        frames = rec.frames
        if not frames:
            return
        k = int(np.clip(round((t - frames[0].t) / rec.config.frame_dt), 0, len(frames) - 1))
        if k == self._frame_index:
            return
        self._frame_index = k
        f = frames[k]
        counts = rec.config.body_counts()
        self.live.show(f, self._labels, self._colors, counts, self._layers)
        twin = self._twin
        if twin is not None and len(twin.frames) > k:
            self.live.show_twin(twin.frames[k], self._labels, self._colors, counts, self._layers)
        elif twin is not None and twin.status == "failed":
            self.live.twin_figure.title.text = f"twin run stopped: {twin.error[:80]}"
        ref = self._reference
        if self._reference_shown and ref is not None and ref.config is rec.config:
            self.live.show_reference_profile(ref.result, f.t)
        self.shown_time = f"t = {f.t:.4f}"
        self.shown_frame = f

    def restart_playback(self, *_):
        self._set_time(0.0)
        self.playing = True

    def step(self, frames):
        """Pause and move the playhead exactly ``frames`` frames (of the run's frame_dt)."""
        self._active_at = time.monotonic()
        rec = self._record
        self.playing = False
        if rec is None or not rec.frames:
            return
        k = self._frame_index if self._frame_index >= 0 else 0
        k = int(np.clip(k + frames, 0, len(rec.frames) - 1))
        self._set_time(rec.frames[k].t)
        self._show(rec, self.time)

    def set_speed(self, name):
        self.speed = SPEEDS[name]

    def on_key(self, press):
        """A keyboard shortcut from the page (app.keys): 'space', 'right', 'left'."""
        self._active_at = time.monotonic()
        key = press.split(":", 1)[0]
        if key == "space":
            if not self.playing and self._record is not None and self._record.frames \
                    and self._frame_index >= len(self._record.frames) - 1 and self._record.finished:
                self._set_time(0.0)  # at the end: play again from the start
            self.playing = not self.playing
        elif key == "right":
            self.step(1)
        elif key == "left":
            self.step(-1)

    # ----- readouts ------------------------------------------------------------
    def gpa_per_unit(self, cfg):
        """GPa per pressure unit (rho_ref u_impact^2) when every body is a library material
        at the set impact speed (its rho0 and Ca match the library's), else None."""
        names = [b.name for b in cfg.bodies]
        if not all(n in _LIBRARY for n in names):
            return None
        ref = _LIBRARY[names[0]].density
        for body in cfg.bodies:
            rho0, ca = _LIBRARY[body.name].nondim(self.impact_speed, ref)
            if abs(rho0 - body.rho0) > 1e-3 * rho0 or abs(ca - body.ca) > 1e-3 * ca:
                return None
        return ref * (self.impact_speed * 1e3) ** 2 / 1e9

    def _show_readouts(self, rec):
        if rec.readouts is None:
            return
        self._readouts_of = rec
        self.readouts = readouts_html(rec.readouts, self.gpa_per_unit(rec.config), self.spall_strength)

    @param.depends("spall_strength", watch=True)
    def _on_spall(self):
        self._write_url()
        if self._readouts_of is not None and self._readouts_of is self._record:
            self._show_readouts(self._readouts_of)  # redrawn with the new spall strength

    # ----- compare ----------------------------------------------------------
    def run_compare(self, *_):
        configs = {}
        for name in self.compare_cases:
            try:
                configs[name] = self.config() if name == CURRENT else solver.load_case(name)
            except ConfigError as exc:
                self._fail(f"Settings refused: {exc}")
                return
        if not configs:
            self.compare_status = "choose at least one case"
            return
        self._compare = self.compare_runner.submit(BatchRecord(configs, store=SHARED))
        self._compare_sent = -1
        self.compare_status = f"computing {len(configs)} runs..."

    def _tick_compare(self):
        job = self._compare
        if job is None:
            return
        done = len(job.results) + len(job.errors)
        if done != self._compare_sent:
            self._compare_sent = done
            self.live.show_compare({label: (r.t, r.gauges) for label, r in job.results.items()})
            self.compare_status = f"{done} of {len(job.configs)} runs done" + (
                "; " + "; ".join(f"{k}: {v}" for k, v in job.errors.items()) if job.errors else "")

    # ----- messages, export, lifecycle -----------------------------------
    def _fail(self, text):
        self.message = text
        self.status = text
        if self._notifications is not None:
            self._notifications.error(text, duration=10000)
        log.info("user-facing error: %s", text)

    def refuse(self, text):
        """A value from the page not taken (app.controls): say why in one line."""
        self._warn(text)

    def _warn(self, text):
        self.message = text
        if self._notifications is not None:
            self._notifications.warning(text, duration=10000)

    def gauges_csv(self):
        rec = self._record
        if rec is None or not rec.frames:
            return io.StringIO("")
        fr = rec.frames
        return io.StringIO(gauges_csv(np.concatenate([f.gauge_t for f in fr]),
                                      np.concatenate([f.gauge_u for f in fr]), rec.config.gauge_names))

    def profiles_csv(self):
        rec = self._record
        if rec is None or not rec.frames:
            return io.StringIO("")
        k = max(self._frame_index, 0)
        return io.StringIO(profiles_csv(rec.frames[k], self._labels))

    def close(self, remove_callback=True):
        """Stop this session's threads and callback (idempotent)."""
        self._closed = True
        _OPEN.discard(self)
        if self._periodic is not None and remove_callback:
            try:
                self._doc.remove_periodic_callback(self._periodic)
            except ValueError:  # already removed with the session
                pass
        self._periodic = None
        self.runner.close()
        self.compare_runner.close()
        self.reference_runner.close()
        self.twin_runner.close()
        self.study.close()

    def _on_session_destroyed(self, session_context):
        # the document drops its callbacks itself; removing one here, while it
        # iterates them, fails with "Set changed size during iteration"
        self.close(remove_callback=False)
        release_memory_soon(busy=animating)  # not while a page plays (app.page)
