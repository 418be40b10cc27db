"""The explorer of one browser session: its settings (app.settings), lessons and
link (app.links), its runs (app.runs), its figures (app.views) and its player
(app.player). Testable without a browser: build it, set parameters, call
``runs.wait()``, read ``player`` messages and the parameters.

Data flow: a setting changes -> ``restart`` builds the Config and asks the
session's RunControl for its run (the process's store shares it between
sessions; else it is computed on the process's gate) -> the run's chunks go
to the page as they are computed -> the page plays them. The server runs no
per-session callback while a run plays; what it still does per run is the
readouts, the x-t diagram when its tab is open, and the exports asked for.
"""

import logging

import numpy as np
import panel as pn
import param

import solver
from solver import PRESETS, ConfigError, metrics
from solver.export import material_labels
from solver.simulate import body_names

from . import exports, figures, messages
from .class_link import CLASS_KEYS, ClassLink
from .links import Links
from .player import Player, initial
from .readouts_view import runs_html
from .records import BatchRecord, ReferenceRecord, RunRecord
from .runs import RunControl
from .serving import store as stores
from .serving.compute import Runner
from .serving.loop import next_tick
from .serving.memory import release_memory_soon
from .settings import CURRENT, REAL_CASES, Settings, method_label
from .study_view import StudyView
from .views import Figures

log = logging.getLogger(__name__)

REFERENCE_CELLS = 1500  # per unit length: ~4x finer than the SPH's L1 error at n = 400, ~0.2 s a case


def _timing(rec):
    """Seconds from a run's request to its start (the queue at the gate), to its first
    chunk, and to its end (for the class benchmark's diagnosis)."""
    def since(t):
        return None if t is None else round(t - rec.submitted, 4)
    first = getattr(rec, "_first_chunk_at", None)
    return {"queued": since(rec.started_at), "first": since(first), "end": since(rec.finished_at)}


def _view_key(cfg):
    """What the figures' ranges, colours and p-u loci depend on (not alpha_rho, say)."""
    return (cfg.bodies, cfg.projectile_velocity, cfg.target_velocity, cfg.gap, cfg.n_per_length, cfg.t_end)


class Explorer(Links, Settings):
    """The live explorer of one browser session (its page: app.page.build_page)."""

    readouts = param.String("", doc="the wave readouts of the finished run (HTML)")
    status = param.String("", doc="the status line of the run on the page")
    message = param.String("", doc="the last error or warning shown to the user")
    compare_cases = param.ListSelector(default=list(REAL_CASES), objects=list(PRESETS) + [CURRENT])
    compare_status = param.String("")
    legend = param.String("")
    reference_text = param.String("", doc="L1 errors against the reference")

    URL_PARAMS = ("lesson", "preset") + Settings.CONFIG_PARAMS + ("show_reference", "side_by_side", "twin")

    def __init__(self, **params):
        self._init_links()
        self._doc = pn.state.curdoc
        self._notifications = pn.state.notifications if self._doc is not None else None
        self._started = self._closed = self._live = False
        self._view = None  # (config, colors, labels, layers) the figures are set up for
        self._cfg = None  # the Config of the run on show
        self.live = self.player = None  # the figures and the bar, built once the parameters are set
        self.class_link = ClassLink(self, self._doc)  # the class it leads, follows or is not in
        super().__init__(**params)
        cfg = self.safe_config() or solver.load_case(self.preset)
        ranges = figures.axis_ranges(cfg)
        self.live = Figures(cfg, ranges, self.show_reference, self.side_by_side, self.param.compare_cases.objects)
        self.player = Player(on_hello=self._on_hello, on_export=self.export, on_have=lambda h: self.runs.resume(h),
                             on_clock=self.class_link.clock,
                             time=float(self.time), moment=float(self.time),
                             targets=self.live.targets(), sizing_mode="stretch_width", margin=(0, 4))
        self.live.on_targets = lambda: setattr(self.player, "targets", self.live.targets())
        self.runs = RunControl(self.player, self._doc, self._meta, self._done, page_left=self._page_left)
        self._compare = None
        self.compare_runner = Runner("sph1d-compare")
        self._view_config(cfg, first=True)
        self.study = StudyView(self)
        if self._doc is not None and self._doc.session_context is not None:
            pn.state.on_session_destroyed(self._on_session_destroyed)

    # ----- configuration ------------------------------------------------
    @param.depends("time", watch=True)
    def _on_time(self):
        """A link's moment (``time=`` in the URL): the page shows the run there, paused."""
        if self.player is not None:  # else it is built with it
            self.player.moment = float(self.time)

    @param.depends("preset", watch=True)
    def _on_preset(self):
        with self.one_restart():
            self._apply_preset(self.preset)

    @param.depends(*Settings.CONFIG_PARAMS, watch=True)
    def _on_config(self):
        if self._batch:
            self._restart_due = True
            return
        self.restart()

    def set_from_page(self, name, value, live=False):
        """A control's value from the page (app.controls); ``live``: a slider still dragged."""
        self._live = live
        try:
            setattr(self, name, value)
        finally:
            self._live = False

    def _view_config(self, cfg, first=False):
        colors = figures.material_colors(cfg)
        body = np.repeat(np.arange(len(cfg.bodies)), cfg.body_counts())
        labels, layers = material_labels(cfg, body), np.asarray(body_names(cfg))[body]
        self._view = (cfg, colors, labels, layers)
        self.legend = figures.legend_html(colors)
        self.live.show_config(cfg, colors, figures.axis_ranges(cfg))
        if first:  # the page's document holds the initial state, drawn before the player runs
            from solver.setup import initial_particles
            parts = initial_particles(cfg)
            frame = solver.Frame(0.0, 0, parts.x, parts.rho, 0.0 * parts.rho, parts.u, parts.h,
                                 np.zeros(1), np.zeros((1, len(cfg.layers))))
            self.live.show_frame(frame, labels, colors, layers, cfg.body_counts())

    # ----- running --------------------------------------------------------
    def attach(self):
        """In a server session: the first run starts at once (computing while the browser
        loads the page; a stored run costs nothing and comes with the page's document)."""
        self.start()
        msgs = self.runs.messages("main") + (self.runs.messages("twin") if self.side_by_side else [])
        if msgs:
            self.player.initial = initial(msgs)

    def start(self):
        if self._started or self._closed:
            return
        self._started = True
        self.restart()

    def restart(self):
        """Show the run of the current controls (and its twin and reference if asked)."""
        if not self._started or self._closed:
            return
        try:
            cfg = self.config()
        except ConfigError as exc:
            self.fail(f"Settings refused: {exc}")
            return
        if self.message.startswith("Settings refused") or self.message.startswith("run unstable"):
            self.message = ""  # the error belonged to the previous settings
        if _view_key(cfg) != _view_key(self._view[0]):
            self._view_config(cfg)
        shown = self.runs.record("main")
        if shown is None or shown.config != cfg:
            self.live.show_rear_marks(None)  # the last run's, until this one ends
        self._cfg = cfg
        self.runs.show("main", cfg, lambda: RunRecord(cfg), live=self._live)
        self._show_twin(cfg)
        self._show_reference(cfg)
        self.reference_text = ""
        self.class_link.moved()

    def _show_twin(self, cfg):
        self.live.set_twin_visible(self.side_by_side)
        if not self.side_by_side:
            self.runs.hide("twin")
            return
        twin = self.twin_config(cfg)
        self.live.twin_figure.title.text = f"pressure p, {method_label(twin, self.twin)}"
        self.runs.show("twin", twin, lambda: RunRecord(twin), live=self._live)

    def _show_reference(self, cfg):
        self.live.set_reference_visible(self.show_reference)
        if not self.show_reference:
            self.runs.hide("ref")
            return
        self.runs.show("ref", ("reference", cfg, REFERENCE_CELLS), lambda: ReferenceRecord(cfg, REFERENCE_CELLS))

    @param.depends("show_reference", watch=True)
    def _on_show_reference(self):
        if self.live is None:
            return
        self.live.set_reference_visible(self.show_reference)
        if self._started and not self._batch and self._cfg is not None:
            self._show_reference(self._cfg)
            self.send_url()

    @param.depends("side_by_side", "twin", watch=True)
    def _on_side_by_side(self):
        if self.live is None:
            return
        self.live.set_twin_visible(self.side_by_side)
        if self._batch:
            self._restart_due = True
        elif self._started and self._cfg is not None:
            self._show_twin(self._cfg)
            self.send_url()

    def send_url(self):
        self.player.send(messages.url(self.query()))
        self.class_link.moved()

    def show_run(self, cfg):
        """Show the run of ``cfg`` before the settings that make it (a class's follower:
        the teacher's run first, the controls after); False if the figures are not set
        up for it (another case: the settings first)."""
        if not self._started or self._closed or _view_key(cfg) != _view_key(self._view[0]):
            return False
        self.runs.show("main", cfg, lambda: RunRecord(cfg))
        return True

    # ----- a class (app.class_link) -----------------------------------------------
    def apply_query(self, args, own=True):
        """A URL's query (Links.apply_query); in the page's ``own``, class keys join or open a class."""
        args = dict(args)
        wish = {k: args.pop(k) for k in CLASS_KEYS if k in args}
        errors = super().apply_query(args)
        if own and wish:
            self.class_link.ask(wish)
        return errors

    @classmethod
    def takes_query(cls, args):
        return super().takes_query({k: v for k, v in args.items() if k not in CLASS_KEYS})

    def extra_query(self):
        return self.class_link.extra_query()

    def query(self):
        return self.class_link.shown_query() or super().query()

    def _meta(self, role, rec):
        return messages.meta(role, rec, self.query() if role == "main" else None)

    def _done(self, role, rec):
        """The "done" message of a record, and what its end changes on the server."""
        if role == "main":
            text = self._status_text(rec)
            self.status = text
            if rec.status == "done":
                self._show_readouts(rec)
                self.live.xt.show(rec, rec.config.body_counts(), figures.axis_ranges(rec.config))
                self.live.show_rear_marks(rec.readouts)
            else:
                self.readouts = ""
                self.live.show_rear_marks(None)
                if rec.status == "failed":
                    self.fail(rec.error)
            self._reference_errors()
            self.class_link.ran(rec)
            return {"text": text, "status": rec.status, "readouts": self.readouts, "timing": _timing(rec)}
        if role == "ref":
            self._reference_errors()
        main = self.runs.shown("main")
        if role == "twin" and rec.status == "done" and main is not None and main.status == "done":
            self._show_readouts(main)  # the twin's readouts beside the run's
            self.player.send(messages.readouts(self.readouts))
        if rec.status == "failed":
            text = f"{role} run stopped: {rec.error[:120]}"
            if role == "twin":
                self.live.twin_figure.title.text = f"twin run stopped: {rec.error[:80]}"
            return {"text": text, "status": rec.status}
        return {"text": "", "status": rec.status}

    def _status_text(self, rec):
        if rec.status == "done":
            shared = "" if self.runs.own("main") else " (shared)"
            took = (rec.finished_at or rec.started_at or 0.0) - (rec.started_at or 0.0)  # (its end stamped after)
            return (f"run {rec.run_id} done: {rec.config.n_particles} particles, {rec.result.n_steps} steps in "
                    f"{took:.2f} s{shared}")
        if rec.status == "failed":
            t_now = rec.frames[-1].t if rec.frames else 0.0
            return f"stopped at t = {t_now:.3f}: {rec.error}"
        return f"run {rec.run_id} {rec.status}"

    def _reference_errors(self):
        rec, ref = self.runs.shown("main"), self.runs.shown("ref")
        if rec is None or ref is None or rec.status != "done" or ref.status != "done" or ref.config != rec.config:
            return
        l1 = metrics.gauge_l1(rec.result, ref.result)
        self.reference_text = "L1 vs reference: " + ", ".join(f"u {g} {v:.4f}" for g, v in l1.items())

    def _show_readouts(self, rec):
        """The readouts of the run on show, and of the run beside it once it is done: each
        method's transmitted pressures side by side, and each run's conservation."""
        if rec.readouts is None:
            return
        runs = [(method_label(rec.config, self.twin if self.side_by_side else None), rec)]
        twin = self.runs.shown("twin") if self.side_by_side else None
        if twin is not None and twin.status == "done" and twin.readouts is not None:
            runs.append((method_label(twin.config, self.twin), twin))
        self.readouts = runs_html(runs, self.gpa_per_unit(rec.config), self.spall_strength)

    @param.depends("spall_strength", watch=True)
    def _on_spall(self):
        if not getattr(self, "_started", False):  # (the controls' first values: no run shown yet)
            return
        rec = self.runs.shown("main")
        if rec is not None and rec.status == "done":
            self._show_readouts(rec)
            self.player.send(messages.readouts(self.readouts))
        if self._started:
            self.send_url()

    def _page_left(self):
        """True once the browser that showed the page has closed its websocket."""
        if not self.player.ready:
            return False
        ctx = self._doc.session_context if self._doc is not None else None
        session = getattr(ctx, "session", None)
        return session is not None and session.connection_count == 0

    def _on_hello(self, have):
        self.start()
        self.runs.hello(have)
        self.class_link.hello()

    def take_query(self, args):
        """A built page's visitor's URL query (app.serving.pool): applied as ``apply_query``
        does before a build; the page's document then holds the run of those settings if
        it is stored, as ``attach`` does."""
        self.apply_query(args)
        self.attach()

    # ----- compare ----------------------------------------------------------
    def run_compare(self, *_):
        configs = {}
        for name in self.compare_cases:
            try:
                configs[name] = self.config() if name == CURRENT else solver.load_case(name)
            except ConfigError as exc:
                self.fail(f"Settings refused: {exc}")
                return
        if not configs:
            self.compare_status = "choose at least one case"
            return
        self._compare = self.compare_runner.submit(BatchRecord(configs, store=stores.STORE))
        self._compare.follow(self._compare_progress)
        self.compare_status = f"computing {len(configs)} runs..."

    def _compare_progress(self, job):
        if self._doc is not None and self._doc.session_context is not None:
            next_tick(self._doc, lambda: self.show_compare(job))

    def show_compare(self, job=None):
        job = job or self._compare
        if job is None or job is not self._compare:
            return
        done = len(job.results) + len(job.errors)
        self.live.show_compare({label: (r.t, r.gauges) for label, r in job.results.items()})
        self.compare_status = f"{done} of {len(job.configs)} runs done" + (
            "; " + "; ".join(f"{k}: {v}" for k, v in job.errors.items()) if job.errors else "")

    # ----- messages, export, lifecycle -----------------------------------
    def fail(self, text):
        self.message = text
        self.status = text
        self.player.send(messages.status("main", text))
        if self._notifications is not None:
            self._notifications.error(text, duration=10000)
        log.info("user-facing error: %s", text)

    def warn(self, text):
        self.message = text
        if self._notifications is not None:
            self._notifications.warning(text, duration=10000)

    refuse = warn  # a value from the page not taken (app.controls): said in one line

    def export(self, what):
        """(file name, CSV text) of an export the page asked for, from the run on screen
        (app.exports), at the playhead."""
        return exports.export(self.runs.shown("main"), what, self.player.time)

    def close(self):
        """Stop this session's threads (idempotent)."""
        self._closed = True
        self.class_link.close()
        self.runs.close()
        self.compare_runner.close()
        self.study.close()

    def _on_session_destroyed(self, session_context):
        self.close()
        release_memory_soon()
