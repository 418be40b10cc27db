"""Next-tick callbacks asked for from a worker thread reach the session, every one
(app/serving/loop.py), while the loop holds and releases the document as Panel does
around each update it sends.

A stand-in session: a tornado IOLoop on a thread and a session context that names
it; the document's change callback counts the callbacks announced to the session
(Bokeh's ``SessionCallbackAdded``), which is how a real session learns of them.
"""

import asyncio
import sys
import threading
import types
import weakref

import pytest
from bokeh.document import Document
from bokeh.document.events import SessionCallbackAdded
from tornado.ioloop import IOLoop

from app.serving.loop import next_tick

N = 20000
BURST = 5000  # longer than the interpreter's 5 ms switch interval: the threads switch inside a hold


class _Context:
    """What a session context offers next_tick: its server's application's io_loop."""

    def __init__(self, loop):
        self.server_context = types.SimpleNamespace(
            application_context=types.SimpleNamespace(io_loop=loop))


@pytest.fixture
def served_doc():
    """(doc, loop, announced): a document served on a loop of its own thread."""
    started, box = threading.Event(), {}

    async def serve():
        box["loop"], box["stop"] = IOLoop.current(), asyncio.Event()
        started.set()
        await box["stop"].wait()

    thread = threading.Thread(target=lambda: asyncio.run(serve()), daemon=True)
    thread.start()
    assert started.wait(5)
    loop = box["loop"]
    doc = Document()
    context = _Context(loop)
    doc._session_context = weakref.ref(context)
    announced = []
    doc.on_change(lambda e: announced.append(e) if isinstance(e, SessionCallbackAdded) else None)
    yield doc, loop, announced
    loop.add_callback(box["stop"].set)
    thread.join(5)
    del context


def _hold_and_release_while(loop, doc, busy):
    """On the loop: hold and release the document in bursts for as long as ``busy()``."""
    done = threading.Event()

    def burst():
        for _ in range(BURST):
            doc.hold("combine")
            doc.unhold()
        if busy():
            loop.add_callback(burst)
        else:
            done.set()

    loop.add_callback(burst)
    return done


@pytest.fixture
def switching():
    """The threads switch every 0.1 ms (5 ms by default), so that some switches fall inside
    a hold: Bokeh's own call from the thread then loses a few callbacks in most tries."""
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-4)
    yield
    sys.setswitchinterval(interval)


def test_every_callback_asked_for_from_a_thread_is_announced(served_doc, switching):
    doc, loop, announced = served_doc
    state = {"asked": 0}

    def worker():
        for _ in range(N):
            assert next_tick(doc, lambda: None)
            state["asked"] += 1

    thread = threading.Thread(target=worker)
    thread.start()
    done = _hold_and_release_while(loop, doc, thread.is_alive)
    thread.join(60)
    assert done.wait(10)
    flushed = threading.Event()
    loop.add_callback(flushed.set)  # every hop queued before this one has run
    assert flushed.wait(10)
    assert state["asked"] == N
    assert len(announced) == N  # none lost


def test_a_document_destroyed_meanwhile_is_said_gone_or_skipped(served_doc):
    doc, loop, announced = served_doc
    doc._session_context = None  # the session ended: the hop finds no session and adds nothing
    assert next_tick(doc, lambda: None) is True  # no loop known any more: Bokeh's own call
    gone = Document()
    gone.callbacks.destroy()  # what a destroyed session's document is left with (Bokeh, Panel)
    assert next_tick(gone, lambda: None) is False
