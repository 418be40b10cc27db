"""A page's place in a class (app.classroom): it leads it, follows it, or explores.

The Explorer owns one ClassLink and tells it four things: the URL's class keys
(``ask``: ``class=CODE`` joins, ``teach=1`` opens a class), that its settings moved
(``moved``: a teacher publishes them), that the teacher's playhead moved (``clock``,
from the page's player) and that its run ended (``ran``: a student's values and
plateau for the teacher's picture). The class tells the link what changed
(``notify``, on the server's loop); the link applies it on its own page's next tick,
all that is due at once: a follower whose teacher moved three sliders in a row
applies the newest settings once. The teacher's run comes first: the class is told
once that run has frames, each follower shows it at once (the record the run store
shares: one computation for the class), and its own controls take the settings on a
later tick, after every follower has the run.

While a page follows, its controls and its playback bar are locked (the form says
why), and the form refuses a value sent anyway. The page's box (app.class_box)
shows the code, the buttons and, to the teacher, the class.
"""

import asyncio
import contextvars
import logging
from urllib.parse import parse_qs, urlencode

import numpy as np

from solver import ConfigError

from . import messages
from .classroom import CLASSES, GRACE_S, Refused
from .serving.loop import next_tick

log = logging.getLogger(__name__)

#: the URL's keys of a class (not settings: app.links never sees them)
CLASS_KEYS = ("class", "teach")
#: a following page gets a run's first chunks at once, then the rest at most this often
#: (the batch_s of app.runs.RunControl): 2-3 messages a run, not one per chunk
FOLLOW_BATCH_S = 0.5
#: the longest a class waits for its teacher's new run to have frames before it follows
WAIT_S = 0.5
#: the controls whose values the teacher's picture of the class can show
PICTURED = ("alpha_rho", "gap", "impact_speed", "ca_layer2", "rho0_layer2", "n_per_length")
BINS = 8
LOCKED = "Following the teacher: your controls follow the teacher's. Click 'explore on my own' to change them."
PAUSED = "The teacher has paused the class: everyone follows for now."

_sweeping = []


def _sweep_every(seconds=5.0):
    """The process's classes swept on its event loop every ``seconds`` (once per process)."""
    if _sweeping:
        return
    try:
        asyncio.get_running_loop()
    except RuntimeError:  # no event loop (a test without a server): find() and open() sweep
        return
    from tornado.ioloop import PeriodicCallback
    timer = PeriodicCallback(lambda: CLASSES.sweep(), seconds * 1000)  # (the module's, even if replaced)
    # started in an empty context: each tick is scheduled in the context it was started
    # in, and a page's (its session's current document) would keep that page for good
    contextvars.Context().run(timer.start)
    _sweeping.append(timer)


def plateau(rec, gpa):
    """The pressure plateau the run's shock leaves in its second layer (the glass of
    st-glass-st), in GPa when ``gpa`` (GPa per unit) is known, else in the solver's units."""
    if rec.readouts is None:
        return None
    states = [c.transmitted for c in rec.readouts.crossings if c.transmitted is not None]
    into = [c.transmitted for c in rec.readouts.crossings if c.transmitted is not None and c.crossing.ahead == 2]
    pick = (into or states[-1:] or [None])[0]
    if pick is None:
        return None
    return float(pick.p * gpa) if gpa else float(pick.p)


def histogram(values, lo, hi, bins=BINS):
    """[[bin's label, count]] of ``values`` over [lo, hi] (a projector's bar chart)."""
    values = np.asarray([v for v in values if v is not None and np.isfinite(v)], dtype=float)
    if values.size == 0:
        return []
    if not (np.isfinite(lo) and np.isfinite(hi)) or hi <= lo:  # the values' own range, 10% of its middle at least
        lo, hi = float(values.min()), float(values.max())
        mid, half = (lo + hi) / 2, max((hi - lo) / 2, 0.05 * abs((lo + hi) / 2), 1e-6)
        lo, hi = mid - half, mid + half
    counts, edges = np.histogram(np.clip(values, lo, hi), bins=bins, range=(lo, hi))
    digits = max(0, min(4, int(-np.floor(np.log10((hi - lo) / bins))) + 1))
    return [[f"{a:.{digits}f}-{b:.{digits}f}", int(n)] for a, b, n in zip(edges[:-1], edges[1:], counts)]


class ClassLink:
    """The class of one Explorer (``explorer``: its settings, player, form and box)."""

    def __init__(self, explorer, doc):
        self.ex, self._doc = explorer, doc
        self.klass = None
        self.role = ""  # "", "student" or "teacher"
        self.box = None  # the page's ClassBox (app.class_box), once the page is built
        self.form = None  # the page's Controls, whose lock this sets
        self._due = set()
        self._applying = False
        self._waiting = None  # the teacher's run whose first frames the class waits for
        self._clock_seq = None  # the class's playhead this page last took (its number)

    # ----- from the Explorer ---------------------------------------------------------
    def ask(self, wish):
        """The URL's class keys: ``teach=1`` opens a class, ``class=CODE`` joins one; a
        wrong or ended code is said in one line and the page stays a normal page."""
        try:
            if "class" in wish:
                self.join(_text(wish["class"]))
            elif _text(wish.get("teach", "")).lower() in ("1", "true", "yes", "on"):
                self.teach()
        except Refused as exc:
            self.ex.warn(str(exc))

    def teach(self):
        self._drop()
        self.klass = CLASSES.open(self, self.ex.settings_query())
        self.role = "teacher"
        _sweep_every()
        log.info("class %s opened", self.klass.code)
        self._show()

    def join(self, code):
        c = CLASSES.find(code)
        self._drop()
        self.klass, self.role = c, "student"
        if c.join(self):
            self._apply_state()
            self.hello()
        _sweep_every()
        self._show()

    def lead(self, token):
        """The page's teacher link (its fragment, never in a URL the server sees)."""
        c = self.klass
        if c is None or not c.lead(self, token, CLASSES.now()):
            self.ex.warn("this teacher link does not lead a class here: the page stays a normal page")
            return
        self.role = "teacher"
        log.info("class %s: its teacher's page is back", c.code)
        self._show()
        self.moved()

    def hello(self, again=True):
        """The page's player is ready (its hello): a follower takes the teacher's playhead
        (``again`` False: only if it moved since this page last took it)."""
        if not self.following() or (not again and self._clock_seq == self.klass.clock["seq"]):
            return
        if self.ex.player.send(messages.clock(self.klass.clock_now(CLASSES.now()))):
            self._clock_seq = self.klass.clock["seq"]

    def moved(self):
        """The page's settings changed: a teacher's go to the class once its run has its
        first frames (or after WAIT_S), so that each follower's page gets the run in the
        message that follows the settings."""
        if self.role != "teacher" or self._applying or self.klass is None or self.klass.ended:
            return
        self._unwait()
        rec, doc = self.ex.runs.record("main"), self._doc
        if rec is None or rec.chunks or rec.finished or doc is None or doc.session_context is None:
            self._publish(rec)
            return
        self._waiting = rec
        rec.follow(self._first_frames)
        doc.add_timeout_callback(lambda: self._publish(self._waiting) if self._waiting is rec else None,
                                 int(1000 * WAIT_S))

    def _first_frames(self, rec):
        """From the run's worker: it has frames (or has ended)."""
        if rec is self._waiting:
            rec.unfollow(self._first_frames)
            next_tick(self._doc, lambda: self._publish(rec) if self._waiting is rec else None)

    def _unwait(self):
        if self._waiting is not None:
            self._waiting.unfollow(self._first_frames)
            self._waiting = None

    def _publish(self, rec):
        self._unwait()
        if self.role == "teacher" and self.klass is not None and not self.klass.ended:
            self.klass.publish(self, self.ex.settings_query(), main=rec.config if rec is not None else None)

    def clock(self, t, playing, speed):
        if self.role == "teacher" and self.klass is not None and not self.klass.ended:
            self.klass.publish_clock(self, t, playing, speed, CLASSES.now())

    def ran(self, rec):
        """A student's run ended: its values and plateau for the teacher's picture."""
        if self.role != "student" or self.klass is None or self.klass.ended or rec.status != "done":
            return
        values = {k: float(getattr(self.ex, k)) for k in PICTURED}
        try:
            self.klass.report(self, values, plateau(rec, self.ex.gpa_per_unit(rec.config)))
        except Refused:
            pass

    def following(self):
        return self.role == "student" and self.klass is not None and self.klass.following(self)

    def shown_query(self):
        """A follower's address: the class's settings (its own follow them a tick later)."""
        if self.following() and self.klass.state:
            return self.klass.state + "&" + urlencode({"class": self.klass.code})
        return None

    def extra_query(self):
        """What the page's address adds to its settings: the class it is in."""
        return {"class": self.klass.code} if self.klass is not None and not self.klass.ended else {}

    def attach(self, box, form):
        """The page's ClassBox and Controls, once built: they show the class as it stands."""
        self.box, self.form = box, form
        self._show()

    def close(self):
        self._unwait()
        self._drop()

    # ----- from the page's box ------------------------------------------------------
    def take(self, data):
        """A message from the page's ClassBox (checked: only a teacher's page changes
        the class, and only what the class allows)."""
        try:
            if "lead" in data:
                self.lead(data["lead"])
            elif isinstance(data.get("follow"), bool) and self.role == "student":
                self.klass.follow(self, data["follow"] is True)
                if data["follow"] is True:
                    self._apply_state()
                    self.hello()
                self._show()
            elif "mode" in data and self.role == "teacher":
                self.klass.set_mode(self, data["mode"])
                self._show()
            elif "gather" in data and self.role == "teacher":
                self.klass.gather(self)
                self._show()
            elif "pick" in data and self.role == "teacher" and data["pick"] in PICTURED:
                if self.box is not None:
                    self.box.pick = data["pick"]
                self._show()
        except Refused as exc:
            self.ex.warn(str(exc))

    # ----- from the class -------------------------------------------------------------
    def notify(self, what):
        """The class changed for this page (on the server's loop): applied on its next tick."""
        first = not self._due
        self._due.add(what)
        if not first:
            return
        doc = self._doc
        if doc is None or doc.session_context is None:  # no server (tests): at once
            self._apply()
        else:
            next_tick(doc, self._apply)

    def _apply(self):
        """What is due. As the page's own document, so that Panel sends the player's
        messages at once (the teacher's run, the playhead), not from a callback queued
        behind every other follower's."""
        doc = self._doc
        if doc is None or doc.session_context is None:
            self._apply_due()
            return
        from panel.io.state import set_curdoc
        with set_curdoc(doc):
            self._apply_due()

    def _apply_due(self):
        due, self._due = self._due, set()
        c = self.klass
        if c is None:
            return
        if "ended" in due or c.ended:
            self.ex.warn(f"class {c.code} has ended ({c.ended or 'closed'}): the page is yours again")
            self.klass, self.role = None, ""
            self._show()
            self.ex.send_url()
            return
        if "state" in due and self.following():
            # the teacher's run first, in this message (unless the figures must change
            # first: another case); the controls on a next tick, after every follower's run
            if c.main is not None:
                self.ex.show_run(c.main)
            self._later(self._settle)
        if "clock" in due:
            self.hello(again=False)
        if due - {"state", "clock"}:
            self._show()

    def _settle(self):
        if self.following():
            self._apply_state()
            self._show()

    def _later(self, fn):
        """``fn`` on a next tick of the page, its changes to the page's models sent as one
        message (Panel's ``unlocked``: one PATCH-DOC, not one per model changed)."""
        doc = self._doc
        if doc is None or doc.session_context is None:
            fn()
            return

        def held():
            from panel.io import unlocked
            from panel.io.state import set_curdoc
            with set_curdoc(doc), unlocked():
                fn()
        next_tick(doc, held)

    def _apply_state(self):
        """The class's settings on this page: those that differ from its own (all of them
        when the case or the lesson step differs: those set every control first)."""
        want, have = parse_qs(self.klass.state), parse_qs(self.ex.settings_query())
        diff = {k: v for k, v in want.items() if have.get(k) != v}
        if not diff:
            return
        self._applying = True
        try:
            self.ex.apply_query(want if {"preset", "lesson"} & set(diff) else diff, own=False)
        finally:
            self._applying = False

    def _drop(self):
        if self.klass is not None:
            self.klass.leave(self, CLASSES.now())
        self.klass, self.role = None, ""

    def _show(self):
        """The box, the form's lock and the player's follow mode as the class stands."""
        c, follow = self.klass, self.following()
        lock = (PAUSED if c.mode == "pause" else LOCKED) if follow else ""
        if self.form is not None and self.form.locked != lock:
            self.form.locked = lock
        player = self.ex.player
        if player is not None:
            player.param.update(follow=follow, lead=self.role == "teacher")
        self.ex.runs.batch_s = FOLLOW_BATCH_S if follow else 0.0
        if self.box is None:
            return
        state = {"role": self.role, "code": c.code if c else "", "mode": c.mode if c else "",
                 "following": follow, "census": self._census() if self.role == "teacher" else {},
                 "grace": GRACE_S}
        if self.role == "teacher":
            state["token"] = c.token_for(self)
        else:
            state["token"] = ""
        self.box.param.update(**{k: v for k, v in state.items() if getattr(self.box, k) != v})

    def _census(self):
        census = self.klass.census()
        pick = self.box.pick if self.box is not None else PICTURED[0]
        p = self.ex.param[pick]
        lo, hi = p.bounds if p.bounds else (np.nan, np.nan)
        return {"students": census["students"], "following": census["following"], "pick": pick,
                "values": histogram([v.get(pick) for v in census["values"]], lo, hi),
                "plateaus": histogram(census["plateaus"], np.nan, np.nan), "reported": len(census["plateaus"]),
                "unit": _unit(self.ex)}


def _unit(explorer):
    try:
        return "GPa" if explorer.gpa_per_unit(explorer.config()) else "units of rho_ref u^2"
    except ConfigError:
        return ""


def _text(raw):
    if isinstance(raw, (list, tuple)):
        raw = raw[-1] if raw else ""
    if isinstance(raw, bytes):
        raw = raw.decode("utf-8", errors="replace")
    return str(raw)
