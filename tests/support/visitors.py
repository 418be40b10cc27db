"""Simulated visitors for load tests and benchmarks: real HTTP and websocket
clients that do on the server what a browser does.

A visitor (``visit``) asks for the page (GET /explorer: the server builds the
session there), takes the session token out of the HTML, opens the page's
websocket with it and pulls the document, as bokehjs does; the page counts as
received when the whole document has arrived and parses. ``pull`` is the
``bokeh.client`` way in, a websocket with a new session id and no GET. Neither
decodes the document into Bokeh models (``bokeh.client`` spends ~0.1 s of
CPU per page doing so, which on a 2-core machine would be taken from the
server under test): the JSON is parsed and its models counted, and
``Visit.titles`` holds the figures' titles, so a test can check the page is whole.

Stdlib threads would each need their own event loop; these are coroutines on
one asyncio loop (tornado's clients), so 100 visitors cost one thread.
"""

import asyncio
import re
import threading
import time
from dataclasses import dataclass, field

from bokeh.client.websocket import WebSocketClientConnectionWrapper
from bokeh.protocol import Protocol
from bokeh.protocol.receiver import Receiver
from bokeh.util.token import generate_jwt_token, generate_session_id
from tornado.httpclient import AsyncHTTPClient, HTTPRequest
from tornado.websocket import websocket_connect

TOKEN = re.compile(r'"token"\s*:\s*"([^"]+)"')


@dataclass
class Visit:
    """One visitor's page: when it was asked for and received, or what went wrong."""

    started: float = 0.0
    page_at: float | None = None  # the HTML arrived (GET); None for pull()
    doc_at: float | None = None  # the whole document arrived over the websocket
    models: int = 0
    sheets: int = 0  # of the models, the stylesheets (Panel's pane updates add one or more)
    titles: list = field(default_factory=list)
    upstream: str | None = None  # the proxy's X-Sph1d-Replica header: which process served the page
    ws_upstream: str | None = None  # ... and which one took its websocket
    error: str | None = None
    socket: object = None  # kept open until close(): a visitor stays on the page
    channel: tuple = None  # (connection, protocol, next_message) of the open websocket
    document: dict | None = None  # the document's JSON and buffers (visit(keep_document=True))

    @property
    def seconds(self):
        return None if self.doc_at is None else self.doc_at - self.started

    def close(self):
        """Leave the page (call it on the event loop the visit ran on)."""
        if self.socket is not None:
            self.socket.close()
            self.socket = None


def _walk(obj, visit):
    """Count the models of a serialised document and collect the figure titles."""
    if isinstance(obj, dict):
        if obj.get("type") == "object" and "id" in obj:
            visit.models += 1
            visit.sheets += str(obj.get("name", "")).endswith("StyleSheet")
            if obj.get("name") == "Title":
                text = obj.get("attributes", {}).get("text")
                if text:
                    visit.titles.append(text)
        for v in obj.values():
            _walk(v, visit)
    elif isinstance(obj, list):
        for v in obj:
            _walk(v, visit)


async def _pull_document(ws_url, token, visit, cookie=None, timeout=60.0, keep=False):
    request = HTTPRequest(ws_url, headers={"Cookie": cookie} if cookie else None, request_timeout=timeout,
                          connect_timeout=timeout)
    sock = await websocket_connect(request, subprotocols=["bokeh", token], max_message_size=200 * 2**20)
    visit.ws_upstream = sock.headers.get("X-Sph1d-Replica")
    conn = WebSocketClientConnectionWrapper(sock)
    protocol = Protocol()
    receiver = Receiver(protocol)

    async def next_message():
        while True:
            fragment = await asyncio.wait_for(sock.read_message(), timeout)
            if fragment is None:
                raise ConnectionError("the server closed the websocket")
            msg = await receiver.consume(fragment)
            if msg is not None:
                return msg

    ack = await next_message()
    if ack.msgtype != "ACK":
        raise ConnectionError(f"expected ACK, got {ack.msgtype}")
    await protocol.create("PULL-DOC-REQ").send(conn)
    while True:
        reply = await next_message()
        if reply.msgtype == "PULL-DOC-REPLY":
            break
        if reply.msgtype == "ERROR":
            raise ConnectionError(f"server error: {reply.content}")
    visit.doc_at = time.perf_counter()
    _walk(reply.content.get("doc", {}), visit)
    if keep:
        visit.document = {"doc": reply.content.get("doc", {}), "buffers": [bytes(b.data) for b in reply.buffers]}
    visit.socket = sock
    visit.channel = (conn, protocol, next_message)  # what a student (tests/support/students.py) talks through


async def visit(base_url, path="/explorer", query="", timeout=60.0, keep_document=False):
    """A browser's visit as the server sees it: GET the page, then its websocket.
    ``keep_document``: keep the document it got (``Visit.document``)."""
    v = Visit(started=time.perf_counter())
    url = f"{base_url}{path}" + (f"?{query}" if query else "")
    try:
        response = await AsyncHTTPClient().fetch(url, request_timeout=timeout, connect_timeout=timeout)
        v.page_at = time.perf_counter()
        v.upstream = response.headers.get("X-Sph1d-Replica")
        m = TOKEN.search(response.body.decode())
        if m is None:
            raise ConnectionError("no session token in the page")
        cookie = "; ".join(c.split(";", 1)[0] for c in response.headers.get_list("Set-Cookie")) or None
        ws_url = base_url.replace("http", "ws", 1) + f"{path}/ws"
        await _pull_document(ws_url, m.group(1), v, cookie=cookie, timeout=timeout, keep=keep_document)
    except Exception as exc:  # counted and reported by the caller: a failed visitor
        v.error = f"{type(exc).__name__}: {exc}"
    return v


async def pull(base_url, path="/explorer", timeout=60.0):
    """The ``bokeh.client.pull_session`` way: a websocket with a new session id, no GET."""
    v = Visit(started=time.perf_counter())
    token = generate_jwt_token(generate_session_id())
    try:
        await _pull_document(base_url.replace("http", "ws", 1) + f"{path}/ws", token, v, timeout=timeout)
    except Exception as exc:
        v.error = f"{type(exc).__name__}: {exc}"
    return v


async def crowd(base_url, n, within, how=visit, **kw):
    """``n`` visitors arriving evenly over ``within`` seconds; returns their Visits."""
    async def one(k):
        await asyncio.sleep(within * k / max(1, n - 1) if n > 1 else 0.0)
        return await how(base_url, **kw)
    return await asyncio.gather(*(one(k) for k in range(n)))


def teachers_link(lesson):
    """The query in the address bar of a page that has opened lesson step ``lesson``:
    every setting of the page (app.session.Explorer.query): the link a class gets
    when its teacher copies it."""
    from urllib.parse import urlencode

    from bokeh.document import Document
    from panel.io.state import set_curdoc

    from app import query
    from app.session import Explorer
    with set_curdoc(Document()):
        e = Explorer()
        e.open_lesson(lesson)
        link = urlencode(query.encode(e, Explorer.URL_PARAMS))
        e.close()
    return link


def summary(visits):
    """Median, p95 and max page time (s) of the visits that succeeded, and the failures."""
    import numpy as np
    ok = np.array([v.seconds for v in visits if v.error is None])
    failed = [v.error for v in visits if v.error is not None]
    if ok.size == 0:
        return {"ok": 0, "failed": len(failed), "errors": failed[:3]}
    return {"ok": int(ok.size), "failed": len(failed), "median": float(np.median(ok)),
            "p95": float(np.percentile(ok, 95)), "max": float(ok.max()), "errors": failed[:3]}


def run_crowd(base_url, n, within, hold=None, how=visit, **kw):
    """``crowd`` from synchronous code, on an event loop and thread of its own (a
    caller's thread may have a loop running, as pytest-playwright's sync API keeps
    one). ``hold(visits)`` runs (in a worker thread) while every page is open; then
    every visitor leaves. ``kw`` goes to ``how`` (``query=`` for ``visit``). Returns
    the Visits."""
    async def scenario():
        vs = await crowd(base_url, n, within, how=how, **kw)
        try:
            if hold is not None:
                await asyncio.get_running_loop().run_in_executor(None, hold, vs)
        finally:
            for v in vs:
                v.close()
            await asyncio.sleep(0.2)  # the close frames go out
        return vs

    return on_own_loop(scenario, "sph1d-visitors")[0]


def on_own_loop(scenario, name, while_running=None):
    """``asyncio.run(scenario())`` on a thread of its own (a caller's thread may have a
    loop running, as pytest-playwright's sync API keeps one), ``while_running()`` in the
    caller's thread meanwhile; returns (the scenario's value, while_running's), and
    re-raises here what the scenario raised."""
    out = {}

    def target():
        try:
            out["value"] = asyncio.run(scenario())
        except BaseException as exc:  # re-raised in the caller's thread
            out["error"] = exc

    t = threading.Thread(target=target, name=name)
    t.start()
    during = while_running() if while_running is not None else None
    t.join()
    if "error" in out:
        raise out["error"]
    return out["value"], during


def describe(name, visits, liveness=None):
    """One line: served, failed, page median/p95/max, and /liveness times (s) if given."""
    import numpy as np
    s = summary(visits)
    line = (f"{name}: {s['ok']} served, {s['failed']} failed; page median {s.get('median', 0):.2f} s, "
            f"p95 {s.get('p95', 0):.2f} s, max {s.get('max', 0):.2f} s")
    if liveness:
        t = 1000 * np.asarray(liveness)
        line += (f"; /liveness {t.size} probes, median {np.median(t):.0f} ms, p95 {np.percentile(t, 95):.0f} ms, "
                 f"max {t.max():.0f} ms")
    if s["errors"]:
        line += f"; errors: {s['errors']}"
    return line
