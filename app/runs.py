"""A session's runs and their way to its page: which record each role shows, and
the messages that carry it to the browser's player.

Roles: ``main`` (the run of the controls), ``twin`` (side by side: the same run
with the new term switched the other way) and ``ref`` (the Godunov reference). A
run's key is its Config, whatever role shows it (a twin is the run of its own
settings); the reference's is ``("reference", config, cells)``.
``show(role, key, make)`` takes the store's record of ``key`` (app.serving.store:
one computation per distinct run in the process) or submits a new one to the
role's runner (app.serving.compute). The page goes on showing the record it has
until a newer one has its first chunk (a stored run has all of them): a slider
dragged over five values shows each run that computes (the one under way, then
the newest; those replaced while queued never start), and a run still computing
plays as far as it has arrived.

Delivery is event-driven, not a periodic tick: a record's worker calls
``_wake`` after each chunk, which schedules one ``flush`` on the session's event
loop (safely from the worker's thread: app.serving.loop); ``flush`` sends what
the page lacks, a message per role. With no browser attached (tests, a page
built ahead of its visitor) nothing is sent, and the page's hello (app.player)
asks for what it has not got. Delivery is also end to end: a page whose run is
incomplete and has heard nothing for 1.5 s says what it has (``resume``), and
gets the rest again.
"""

import logging
import threading
import time

from . import messages
from .serving import compute, store as stores
from .serving.compute import Runner
from .serving.loop import next_tick

log = logging.getLogger(__name__)
#: a new run not on the page this long after it was asked for: say why in the status line
QUIET_MS = 60
#: a flush scheduled this long ago that has not run is scheduled again (none is lost since
#: app.serving.loop; this keeps a page from stalling if a toolkit ever drops one)
RESCHEDULE_S = 1.0


class _Role:
    __slots__ = ("name", "runner", "key", "shown", "pending", "sent", "done_sent", "mine", "resend", "sent_at")

    def __init__(self, name, runner):
        self.name, self.runner = name, runner
        self.key = self.shown = None
        self.pending = []  # records asked for after the shown one, oldest first
        self.sent, self.done_sent = 0, False
        self.resend = False  # the next message sends chunks the page asked for again
        self.sent_at = 0.0  # when its last message went (``RunControl.batch_s``)
        self.mine = set()  # ids of the records this session computed itself

    @property
    def next(self):
        return self.pending[-1] if self.pending else None


class RunControl:
    """The runs of one session. ``meta(role, record)`` -> the page's description of a
    record's run; ``done(role, record)`` -> the "done" message's fields, called once
    per record as it is first sent finished; ``player``: its ``send`` and ``ready``."""

    def __init__(self, player, doc, meta, done, page_left=lambda: False, store=None, gate=None):
        store, gate = store or stores.STORE, gate or compute.GATE
        self.player, self.doc, self.store = player, doc, store
        self._meta, self._done, self._page_left = meta, done, page_left
        keep = lambda job: getattr(job, "followed_by_others", lambda fn: False)(self._wake)  # noqa: E731
        self.roles = {r: _Role(r, Runner(f"sph1d-{r}", gate=gate, stop_also=page_left, keep=keep))
                      for r in messages.ROLES}
        self._lock = threading.Lock()
        self._scheduled = 0.0  # when the pending flush was asked for (0: none is)
        self.closed = False
        self.gate = gate
        #: 0: a run's chunks go as they are computed; else, after a run's first chunks, the
        #: rest at most this often and with its end (a page that follows a class: one
        #: computation, 60 pages, and every message to a page costs the server the same
        #: whatever it carries)
        self.batch_s = 0.0

    # ----- what each role shows -------------------------------------------------------
    def record(self, role):
        """The record the page shows for ``role`` (or will, once it has frames)."""
        r = self.roles[role]
        return r.next or r.shown

    def shown(self, role):
        return self.roles[role].shown

    def own(self, role):
        """True if the record ``role`` shows was computed by this session (not shared)."""
        r = self.roles[role]
        return r.shown is not None and r.shown.run_id in r.mine

    def show(self, role, key, make, live=False):
        """Show the run of ``key`` for ``role``: the store's, or ``make()`` submitted now.
        ``live``: a value of a slider still being dragged (the run in progress finishes)."""
        r = self.roles[role]
        if self.closed or key == r.key:
            return self.record(role)
        r.key = key
        rec = self.store.get(key)
        if rec is None:
            fresh = make()
            r.runner.submit(fresh, replace_running=not live)
            r.mine.add(fresh.run_id)
            rec = self.store.start(key, fresh)
            if rec is not fresh:  # another session started it meanwhile: follow that one
                fresh.cancel(self.gate)
        else:
            r.runner.cancel()  # this session's own run of an older key is not needed
        self._switch_later(r, rec)
        return rec

    def hide(self, role):
        """Stop showing ``role`` (its run is cancelled if it is this session's alone)."""
        r = self.roles[role]
        r.runner.cancel()
        for rec in [r.shown, *r.pending]:
            if rec is not None:
                rec.unfollow(self._wake)
        had = r.shown is not None
        r.key = r.shown = None
        r.pending = []
        if had:
            self.player.send(messages.clear(role))

    def _switch_later(self, r, rec):
        if rec in r.pending:
            r.pending.remove(rec)
        r.pending.append(rec)
        rec.follow(self._wake)
        if rec.chunks or rec.finished:
            self.flush()
        elif self.doc is not None and self.doc.session_context is not None and self.player.ready \
                and r.name == "main" and not self.batch_s:
            # the callback holds the run's id, not the record: Bokeh's session callbacks are
            # freed by the cyclic collector only, and a record is ~5 MB of frames
            run_id = rec.run_id
            self.doc.add_timeout_callback(lambda: self._say_waiting(r, run_id), QUIET_MS)

    def _say_waiting(self, r, run_id):
        rec = r.next
        if rec is None or rec.run_id != run_id or rec.chunks or rec.finished:
            return
        ahead = self.gate.ahead_of(rec.ticket)
        text = (f"run {rec.run_id} waits for a free core: {ahead} run{'s' if ahead != 1 else ''} ahead"
                if ahead else f"computing run {rec.run_id}...")
        self.player.send(messages.status(r.name, text))

    # ----- delivery -----------------------------------------------------------------------
    def _wake(self, record):
        """From a record's worker: a chunk or the end. One flush is scheduled on the loop."""
        if self.closed or self.doc is None or not self.player.ready:
            return
        now = time.monotonic()
        with self._lock:
            # one flush at a time; a flush asked for this long ago and not run is not waited for
            if self._scheduled and now - self._scheduled < RESCHEDULE_S:
                return
            self._scheduled = now
        if not next_tick(self.doc, self._flush_scheduled):  # the page is gone: nothing to show it to
            with self._lock:
                self._scheduled = 0.0

    def _flush_scheduled(self):
        with self._lock:
            self._scheduled = 0.0
        # as the session's own document, Panel sends the player's messages at once (else it
        # queues each in another next-tick callback, which holds the message's ~0.1 MB of
        # frames until the cyclic collector runs)
        from panel.io.state import set_curdoc
        with set_curdoc(self.doc):
            self.flush()

    def flush(self):
        """Send the page what it lacks of each role's record (on the session's loop)."""
        if self.closed:
            return
        for r in self.roles.values():
            try:
                self._flush_role(r)
            except Exception:  # a display bug must not stop the other roles or the session
                log.exception("sending the %s run failed", r.name)

    def _flush_role(self, r):
        for rec in [p for p in r.pending if p.cancelled and p is not r.next]:
            r.pending.remove(rec)  # replaced or stopped: never shown
            rec.unfollow(self._wake)
        ready = [p for p in r.pending if p.chunks or (p.finished and p is r.next)]
        nxt = ready[-1] if ready else None
        if nxt is not None:
            for old in [r.shown, *r.pending[:r.pending.index(nxt)]]:
                if old is not None and old is not nxt:
                    old.unfollow(self._wake)
            r.pending = r.pending[r.pending.index(nxt) + 1:]
            r.shown, r.sent, r.done_sent = nxt, 0, False
            msg = messages.run(r.name, nxt.run_id, self._meta(r.name, nxt))
        elif r.shown is not None and (len(r.shown.chunks) > r.sent or (r.shown.finished and not r.done_sent)):
            if self.batch_s and not r.shown.finished and not r.resend \
                    and time.monotonic() - r.sent_at < self.batch_s:
                return  # with the next chunk after batch_s, or with the end
            msg = messages.chunk(r.name, r.shown.run_id, resent=r.resend)
            r.resend = False
        else:
            return
        rec = r.shown
        chunks = list(rec.chunks)  # the worker may append meanwhile: what is sent is counted
        finished = rec.finished
        msg["chunks"] = chunks[r.sent:]
        r.sent = len(chunks)
        if finished and not r.done_sent and r.sent == len(rec.chunks):
            r.done_sent = True
            msg["done"] = self._done(r.name, rec)
        r.sent_at = time.monotonic()
        self.player.send(msg)

    def messages(self, role):
        """What a page without this role's run needs to show it whole (``Player.initial``)."""
        r = self.roles[role]
        rec = r.next or r.shown
        if rec is None or not rec.finished or rec.status != "done":
            return []
        for old in [r.shown, *r.pending]:
            if old is not None and old is not rec:
                old.unfollow(self._wake)
        r.shown, r.pending, r.sent, r.done_sent = rec, [], len(rec.chunks), True
        return [messages.run(role, rec.run_id, self._meta(role, rec), [whole(rec)], self._done(role, rec))]

    def hello(self, have):
        """The page says which run of each role it has: it gets the rest of those, or all of
        the ones it lacks."""
        for name, r in self.roles.items():
            if r.shown is not None and have.get(name) != r.shown.run_id and not r.pending:
                r.pending = [r.shown]  # sent again from its first chunk
                r.shown = None
        self.flush()

    def resume(self, have):
        """The page says what it has of each role's run (``Player``'s ``have``: (id, the
        frames it has from the first without a gap, has the end), or None): the shown
        run's chunks from the first it lacks on, and its end, are sent again. Delivery
        is end to end: a flush or a message lost anywhere between a worker and the page
        (a toolkit's race, the network) costs the page an ask, not the run."""
        again = False
        for name, r in self.roles.items():
            if r.shown is None or name not in have:
                continue
            entry = have[name]
            if entry is None or entry[0] != r.shown.run_id:
                if not r.pending:  # it lacks the run: sent again from its first chunk
                    r.pending, r.shown = [r.shown], None
                    again = True
                continue
            _, frames, ended = entry
            chunks = r.shown.chunks
            whole = 0  # the chunks the page has in full, from the first on
            while whole < r.sent and chunks[whole].header["first"] + chunks[whole].header["count"] <= frames:
                whole += 1
            if whole < r.sent or (r.done_sent and not ended):
                log.warning("the page lacked %d of the %d chunks of run %s%s: sent again", r.sent - whole,
                            r.sent, r.shown.run_id, " and its end" if r.done_sent and not ended else "")
                r.sent, r.done_sent, r.resend = whole, False, True
                again = True
        if again:
            self.flush()

    def wait(self, timeout=30.0):
        """Wait until every role's record has finished and been sent (tests, benchmarks)."""
        end = time.perf_counter() + timeout
        while time.perf_counter() < end:
            self.flush()
            pending = [r for r in self.roles.values() if r.pending or
                       (r.shown is not None and not (r.shown.finished and r.done_sent))]
            if not pending:
                return True
            time.sleep(0.005)
        return False

    def close(self):
        self.closed = True
        for r in self.roles.values():
            r.runner.close()
            for rec in [r.shown, *r.pending]:
                if rec is not None:
                    rec.unfollow(self._wake)


def whole(record):
    """A finished record as one chunk, made once per record (every page that opens with
    it gets the same object)."""
    chunk = getattr(record, "_whole", None)
    if chunk is None:
        chunk = record.chunks[0] if len(record.chunks) == 1 else record.whole()
        record._whole = chunk
    return chunk
