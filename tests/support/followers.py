"""A class over real websockets (app.classroom): a simulated teacher's page and the pages
of its followers, as their browsers use them (Bokeh's protocol, tests/support/students.py).

The teacher (``Teacher``) opens ``?teach=1``, reads its class's code and token off its
document's class box, moves a control (the form's message) and its playhead (the
player's ``clock`` message, as app/js/player.js sends it on a teacher's page), and can
leave and come back with its token, as a reload does. A follower opens ``?class=CODE``,
says hello and records when each run's first frames came (its "run" message) and
each playhead the class sent it ("clock"). ``lesson`` plays a class's script and
returns what every page saw, for the class test and benchmark.
"""

import asyncio
import time
from dataclasses import dataclass, field

import students
import visitors


def _box(doc):
    """(class box id, code, token) from a pulled document (app.class_box)."""
    found = {}

    def walk(obj, box=None):
        if isinstance(obj, dict):
            attrs = obj.get("attributes", {}) if obj.get("type") == "object" else {}
            esm = attrs.get("esm")
            if isinstance(esm, str) and "sph1d-class" in esm:
                box = found["id"] = obj["id"]
            if box is not None and "census" in attrs and "token" in attrs:
                found["code"], found["token"] = attrs.get("code"), attrs.get("token")
            for v in obj.values():
                walk(v, box)
        elif isinstance(obj, list):
            for v in obj:
                walk(v, box)

    walk(doc)
    return found.get("id"), found.get("code"), found.get("token")


@dataclass
class Page:
    """One page of the class, over its websocket: what the player was sent."""

    visit: object = None
    player: str | None = None
    form: str | None = None
    box: str | None = None
    runs: list = field(default_factory=list)  # (run id, when its "run" message came)
    clocks: list = field(default_factory=list)  # (when, t, playing, speed) of each "clock" message
    done: dict = field(default_factory=dict)  # run id -> how it ended
    messages: int = 0  # websocket messages the server sent it (Bokeh's: each a header, content, buffers)
    kinds: dict = field(default_factory=dict)  # what they carried: a player message's kind, or "models"
    error: str | None = None
    _reader: object = None

    async def open(self, base_url, query):
        v = await visitors.visit(base_url, query=query, keep_document=True)
        self.visit = v
        if v.error is not None:
            self.error = v.error
            return None
        doc = v.document["doc"]
        self.player, self.form, initial = students._component_ids(doc)
        self.box = _box(doc)[0]
        v.document = None
        if initial:
            self.runs.append((initial, time.perf_counter()))
        self._reader = asyncio.ensure_future(self._read())
        await students._patch(v.channel[0], students.READY)
        await students._patch(v.channel[0], students._hello(self.player, initial))
        return doc

    async def _read(self):
        _, _, next_message = self.visit.channel
        try:
            while True:
                try:
                    msg = await next_message()
                except asyncio.TimeoutError:  # a quiet minute (the teacher has not moved): still open
                    continue
                self.messages += 1
                if msg.msgtype != "PATCH-DOC":
                    continue
                now = time.perf_counter()
                for ev in msg.content.get("events", []):
                    if ev.get("kind") != "MessageSent":
                        self.kinds["models"] = self.kinds.get("models", 0) + 1
                        continue
                    values = students._plain(ev.get("msg_data", {}).get("values", {}))
                    if values.get("model", {}).get("id") != self.player:
                        continue
                    data = values.get("data", {})
                    kind = data.get("kind")
                    self.kinds[kind] = self.kinds.get(kind, 0) + 1
                    if kind == "run" and not data.get("resent") and all(r != data.get("run") for r, _ in self.runs):
                        self.runs.append((data["run"], now))
                    elif kind == "clock":
                        self.clocks.append((now, data.get("t"), data.get("playing"), data.get("speed")))
                    if isinstance(data.get("done"), dict):
                        self.done[data.get("run")] = data["done"].get("status")
        except ConnectionError as exc:
            self.error = self.error or f"{type(exc).__name__}: {exc}"

    async def send(self, model, data):
        await students._patch(self.visit.channel[0], students._event(model, data))

    def close(self):
        if self._reader is not None:
            self._reader.cancel()
        if self.visit is not None:
            self.visit.close()


@dataclass
class Event:
    what: str  # "move" or "clock"
    sent: float
    value: object  # a move's value; a clock's (t, playing, speed)
    run: int | None = None  # a move's run, as the teacher's page got it


async def _wait(predicate, timeout, step=0.02):
    end = time.perf_counter() + timeout
    while time.perf_counter() < end:
        if predicate():
            return True
        await asyncio.sleep(step)
    return False


async def lesson(base_url, n, moves, every, name="alpha_rho", reload_after=None, arrive_within=10.0,
                 settle=None):
    """A teacher's page and ``n`` followers arriving within ``arrive_within`` s; then
    ``moves`` times, every ``every`` s: the teacher moves ``name``, and halfway to the next
    move pauses its playhead on a new moment; after move ``reload_after`` its page is
    reloaded (left and opened again from its link). ``settle()``: waited for in a thread
    once the class has arrived, before the first move (the servers' page pools refilled,
    as they are when a teacher starts a minute after the students came in). Returns (teacher pages, followers,
    events, the class's code)."""
    teacher = Page()
    doc = await teacher.open(base_url, "teach=1")
    if doc is None:
        raise ConnectionError(f"the teacher's page: {teacher.error}")
    _, code, token = _box(doc)
    if not code or not token:
        raise AssertionError("the teacher's page holds no class code and token")
    pages = [teacher]

    async def arrive(k):
        await asyncio.sleep(arrive_within * k / max(1, n - 1))
        f = Page()
        await f.open(base_url, f"class={code}")
        return f

    followers = await asyncio.gather(*(arrive(k) for k in range(n)))
    await asyncio.sleep(2.0)
    if settle is not None:
        await asyncio.get_running_loop().run_in_executor(None, settle)
    events = []
    for j in range(moves):
        value = round(0.11 + 0.013 * j, 4)
        ev = Event("move", time.perf_counter(), value)
        events.append(ev)
        seen = len(teacher.runs)
        await teacher.send(teacher.form, {"name": name, "value": value, "seq": j + 1, "live": False})
        await _wait(lambda s=seen: len(teacher.runs) > s, 30)
        ev.run = teacher.runs[-1][0] if len(teacher.runs) > seen else None
        await asyncio.sleep(every / 2)
        t = round(0.05 + 0.01 * j, 4)
        events.append(Event("clock", time.perf_counter(), (t, False, 0.25)))
        await teacher.send(teacher.player, {"clock": {"t": t, "playing": False, "speed": 0.25}})
        await asyncio.sleep(every / 2)
        if reload_after is not None and j == reload_after:
            teacher.close()
            teacher = Page()
            await teacher.open(base_url, f"class={code}")
            await teacher.send(teacher.box, {"lead": token})  # its fragment's token (app/js/classbox.js)
            pages.append(teacher)
    await asyncio.sleep(3.0)
    return pages, followers, events, code


def measure(pages, followers, events):
    """What the class saw: per teacher move and follower, seconds from the move to the
    follower's first frames of the teacher's run; per playhead move and follower, seconds
    to the follower's "clock" with that moment; the followers that did not end on the
    teacher's last run and playhead (lost updates); failed pages."""
    moves, clocks, lost = [], [], []
    for f in followers:
        if f.error:
            continue
        got = dict(f.runs)
        for ev in events:
            if ev.what == "move" and ev.run is not None and ev.run in got:
                moves.append(got[ev.run] - ev.sent)
            elif ev.what == "clock":
                t = ev.value[0]
                at = [when for when, tt, playing, _ in f.clocks if when >= ev.sent and playing is False
                      and tt is not None and abs(tt - t) < 1e-9]
                if at:
                    clocks.append(at[0] - ev.sent)
        last_move = next(ev for ev in reversed(events) if ev.what == "move")
        last_clock = next(ev for ev in reversed(events) if ev.what == "clock")
        missed = sum(1 for ev in events if ev.what == "move" and ev.run is not None and ev.run not in got)
        ends = (f.runs[-1][0] if f.runs else None, f.clocks[-1][1] if f.clocks else None)
        if ends != (last_move.run, last_clock.value[0]) or missed:
            lost.append((ends, (last_move.run, last_clock.value[0]), missed))
    failed = [p.error for p in list(pages) + list(followers) if p.error]
    n_moves = sum(ev.what == "move" for ev in events)
    served = [f for f in followers if not f.error]
    messages = sum(f.messages for f in served) / max(1, len(served)) / max(1, n_moves)
    return {"moves": moves, "clocks": clocks, "lost": lost, "failed": failed, "messages": messages,
            "expected_moves": sum(ev.what == "move" for ev in events) * len(followers),
            "expected_clocks": sum(ev.what == "clock" for ev in events) * len(followers)}


def summary(m):
    import numpy as np
    def line(xs):
        a = 1000 * np.asarray(xs)
        return (f"median {np.median(a):.0f} ms, p95 {np.percentile(a, 95):.0f} ms, max {a.max():.0f} ms"
                if a.size else "none")
    return (f"teacher's move -> followers' first frames ({len(m['moves'])} of {m['expected_moves']}): "
            f"{line(m['moves'])}; playhead -> followers ({len(m['clocks'])} of {m['expected_clocks']}): "
            f"{line(m['clocks'])}; {len(m['lost'])} followers off the teacher's last state; "
            f"{len(m['failed'])} pages failed; {m['messages']:.1f} messages per follower per move")


def run_lesson(base_url, *args, **kw):
    """``lesson`` on an event loop and thread of its own; returns its result and ``measure``'s."""
    async def scenario():
        pages, followers, events, code = await lesson(base_url, *args, **kw)
        for p in list(pages) + list(followers):
            p.close()
        await asyncio.sleep(0.2)
        return pages, followers, events, code

    pages, followers, events, code = visitors.on_own_loop(scenario, "sph1d-lesson")[0]
    return (pages, followers, events, code), measure(pages, followers, events)
