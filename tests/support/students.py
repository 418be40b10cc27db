"""Simulated students: visitors (visitors.py) who then use the page as its browser
does, over its websocket, with Bokeh's protocol: the player's hello, then a control
moved every few seconds (the form's message, app.controls), and what comes back.

A student records, per move, when the page's player got the new run's first frames
(its "run" message) and how that run ended (its "done"), and every message and byte
the server sent: what a class costs the server and the classroom's network, without
a browser per student (the class benchmark and test add one real chromium)."""

import asyncio
import time
from dataclasses import dataclass, field

import visitors

#: as the page's player (app/js/runs.js ASK_MS): an incomplete run and this long without a message
ASK_S = 1.5


def _plain(value):
    """Bokeh's serialised values (maps, bytes references) as plain Python."""
    if isinstance(value, dict):
        if value.get("type") == "map":
            return {k: _plain(v) for k, v in value.get("entries", [])}
        if value.get("type") == "bytes":
            return b""
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return value


def _component_ids(doc):
    """(player id, form id, the first run the page holds) from a pulled document."""
    found = {}

    def walk(obj):
        if isinstance(obj, dict):
            attrs = obj.get("attributes", {}) if obj.get("type") == "object" else {}
            esm = attrs.get("esm")
            if isinstance(esm, str):
                if "sph1d-player" in esm:
                    found["player"] = obj["id"]
                elif "sph1d-form" in esm:
                    found["form"] = obj["id"]
            if "initial" in attrs and "targets" in attrs:
                runs = [m for m in _plain(attrs["initial"]) if isinstance(m, dict) and m.get("role") == "main"]
                found["initial"] = runs[0]["run"] if runs else None
            for v in obj.values():
                walk(v)
        elif isinstance(obj, list):
            for v in obj:
                walk(v)

    walk(doc)
    return found.get("player"), found.get("form"), found.get("initial")


@dataclass
class Move:
    value: float
    sent: float
    run: int | None = None  # the run the page was sent for it
    first_at: float | None = None  # when its first frames came
    status: str | None = None  # how that run ended
    timing: dict | None = None  # the server's: seconds to the run's start, its first chunk, its end


@dataclass
class Student:
    visit: object
    moves: list = field(default_factory=list)
    messages: int = 0
    bytes: int = 0
    error: str | None = None
    done: dict = field(default_factory=dict)  # run id -> status
    asks: int = 0  # how often it asked for the rest of a run (nothing heard for ASK_S)

    @property
    def latencies(self):
        return [m.first_at - m.sent for m in self.moves if m.first_at is not None]

    def lost(self):
        """Moves whose run neither ended well nor was superseded by a later move's."""
        out = []
        for k, m in enumerate(self.moves):
            if m.status == "done":
                continue
            later = any(n.run is not None for n in self.moves[k + 1:])
            if not later:
                out.append(m)
        return out


async def _patch(conn, event):
    """Send ``event`` as the page's own PATCH-DOC message (what BokehJS sends for a
    component's ``send_msg``)."""
    from bokeh.protocol.messages.patch_doc import patch_doc
    await patch_doc(patch_doc.create_header(), {}, {"events": [event]}).send(conn)


def _map(d):
    """A plain dict as Bokeh's serialised map."""
    return {"type": "map", "entries": [[k, _map(v) if isinstance(v, dict) else v] for k, v in d.items()]}


async def student(base_url, name, values, every, query="", timeout=60.0, wait_last=60.0):
    """A visitor who opens the page, says hello as its player does, then sets control
    ``name`` to each of ``values``, one every ``every`` seconds, and stays ``every``
    seconds after the last, and until that last run has ended (``wait_last`` s at most);
    returns the Student."""
    v = await visitors.visit(base_url, query=query, timeout=timeout, keep_document=True)
    st = Student(v)
    if v.error is not None:
        st.error = v.error
        return st
    player, form, initial = _component_ids(v.document["doc"])
    v.document = None  # not kept: a class's documents are ~100 MB
    if player is None or form is None:
        st.error = "no player or form in the page"
        return st
    _, _, next_message = v.channel
    runs_seen = {initial} if initial else set()
    # what it has of its newest run (chunks by first frame, the end), and when it last
    # heard: it asks for the rest as the page's player does (app/js/runs.js, ASK_MS)
    have = {"run": initial, "got": {}, "ended": bool(initial), "heard": time.perf_counter()}

    async def read():
        while True:
            msg = await next_message()
            st.messages += 1
            st.bytes += sum(len(b.data) for b in msg.buffers) + len(str(msg.content))
            if msg.msgtype != "PATCH-DOC":
                continue
            for ev in msg.content.get("events", []):
                if ev.get("kind") != "MessageSent":
                    continue
                values_ = _plain(ev.get("msg_data", {}).get("values", {}))
                if values_.get("model", {}).get("id") != player:
                    continue
                data = values_.get("data", {})
                kind, run = data.get("kind"), data.get("run")
                have["heard"] = time.perf_counter()
                if kind == "run" and run != have["run"] and not data.get("resent"):
                    have.update(run=run, got={}, ended=False)
                if run == have["run"]:
                    for c in data.get("chunks", []):
                        h = c.get("header", {})
                        have["got"][h.get("first")] = h.get("count", 0)
                    have["ended"] = have["ended"] or isinstance(data.get("done"), dict)
                if kind == "run" and run not in runs_seen:
                    runs_seen.add(run)
                    pending = [m for m in st.moves if m.run is None]
                    if pending:  # the newest move without a run: the run is the last value asked for
                        for m in pending:
                            m.run = run
                        pending[-1].first_at = time.perf_counter()
                    elif st.moves:
                        # a session's runs come in the order they were asked for: a new run after
                        # every move had one is the newest move's (the one it had was the run of
                        # the move before, whose first chunk crossed the newest move on its way;
                        # seen when the server was slower than a move per 5 s)
                        st.moves[-1].run, st.moves[-1].first_at = run, time.perf_counter()
                        st.moves[-1].status = st.done.get(run)
                if isinstance(data.get("done"), dict):
                    st.done[run] = data["done"].get("status")
                    for m in st.moves:
                        if m.run == run:
                            m.status, m.timing = st.done[run], data["done"].get("timing")

    async def ask():
        while True:
            await asyncio.sleep(0.25)
            if have["run"] is not None and not have["ended"] and time.perf_counter() - have["heard"] > ASK_S:
                have["heard"] = time.perf_counter()
                st.asks += 1
                whole = 0  # frames from the first without a gap, as the player counts them
                while whole in have["got"]:
                    whole += have["got"][whole]
                await _patch(v.channel[0], _event(player, {"have": {
                    "main": [have["run"], whole, False], "twin": None, "ref": None}}))

    reader = asyncio.ensure_future(read())
    asker = asyncio.ensure_future(ask())
    try:
        await _patch(v.channel[0], READY)
        await _patch(v.channel[0], _hello(player, initial))
        for k, value in enumerate(values):
            st.moves.append(Move(value, time.perf_counter()))
            await _patch(v.channel[0], _event(form, {"name": name, "value": value, "seq": k + 1, "live": False}))
            await asyncio.sleep(every)
        end = time.perf_counter() + wait_last
        while st.moves and st.moves[-1].status is None and time.perf_counter() < end:
            await asyncio.sleep(0.1)  # the last run: to its end, however crowded the server
    except Exception as exc:
        st.error = f"{type(exc).__name__}: {exc}"
    finally:
        reader.cancel()
        asker.cancel()
    if reader.done() and not reader.cancelled() and reader.exception() is not None:
        st.error = st.error or f"{type(reader.exception()).__name__}: {reader.exception()}"
    return st


def _event(model_id, data):
    return {"kind": "MessageSent", "msg_type": "bokeh_event",
            "msg_data": {"type": "event", "name": "data_event",
                         "values": {"type": "map", "entries": [["model", {"id": model_id}], ["data", _map(data)]]}}}


#: what bokehjs sends once the page is rendered and idle: Panel then writes the session's
#: messages at once (its ``state._connected``), not from a next-tick callback each
READY = {"kind": "MessageSent", "msg_type": "bokeh_event",
         "msg_data": {"type": "event", "name": "document_ready", "values": {"type": "map", "entries": []}}}


def _hello(player, initial):
    return _event(player, {"hello": {"main": initial, "twin": None, "ref": None}})


def run_class(base_url, n, moves, every, name="alpha_rho", values=None, query="", arrive_within=3.0,
              while_running=None):
    """``n`` students arriving within ``arrive_within`` s, each making ``moves`` moves every
    ``every`` s (``values(k, j)``: student k's j-th value; default: values no other student
    uses), on an event loop and thread of their own; ``while_running()`` runs meanwhile in
    the caller's thread (a chromium visitor). Returns (students, what while_running returned)."""
    values = values or (lambda k, j: round(0.05 + 0.001 * (k * moves + j) + 0.0003, 4))

    async def one(k):
        await asyncio.sleep(arrive_within * k / max(1, n - 1) if n > 1 else 0.0)
        return await student(base_url, name, [values(k, j) for j in range(moves)], every, query=query)

    async def scenario():
        sts = await asyncio.gather(*(one(k) for k in range(n)))
        for st in sts:
            st.visit.close()
        await asyncio.sleep(0.2)
        return sts

    return visitors.on_own_loop(scenario, "sph1d-class", while_running)


def summary(students):
    """One line: students served, failed, moves, latency median/p95/max (s), runs lost."""
    import numpy as np
    lat = np.array([x for s in students for x in s.latencies])
    failed = [s.error for s in students if s.error]
    lost = sum(len(s.lost()) for s in students)
    moves = sum(len(s.moves) for s in students)
    msgs = [s.messages / max(1, len(s.moves)) for s in students if s.moves]
    mb = [s.bytes / max(1, len(s.moves)) / 1e6 for s in students if s.moves]
    asks = sum(s.asks for s in students)
    line = (f"{len(students) - len(failed)} students served, {len(failed)} failed, {moves} moves, {lost} runs lost, "
            f"{asks} asks for the rest of a run; "
            f"move -> first frames median {np.median(lat):.3f} s, p95 {np.percentile(lat, 95):.3f} s, "
            f"max {lat.max():.3f} s; per move {np.mean(msgs):.1f} messages, {np.mean(mb):.3f} MB") if lat.size \
        else f"{len(students)} students, none got a run; errors {failed[:3]}"
    return line
