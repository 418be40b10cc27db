"""Work handed from a worker thread to a page's event loop.

Bokeh documents ``Document.add_next_tick_callback`` as safe to call from any
thread, but it announces the new callback to the session as a document change
event, and while the loop holds the document (Bokeh's ``hold``/``unhold``,
which Panel's ``unlocked`` uses around every update it sends) such an event is
appended to a list of held events that the loop takes and empties with a read
and an assignment. An event appended by another thread between the two is lost
and its callback never runs: 17-42 of 20,000 callbacks asked for while the loop
held and released the document, threads switching every 0.1 ms (Bokeh 3.9,
tests/app/test_loop.py; none with ``next_tick``). A run's page then waited for
chunks that were never sent: "computing run 71: t = 0.158 of 0.2" for 60 s in
the load test, once in ~5 CI runs.

``next_tick(doc, fn)`` hops to the loop first (tornado's ``add_callback`` is
thread-safe) and adds the callback there, where the hold is never half-way.
"""

import asyncio


def _loop_of(doc):
    """The tornado IOLoop that serves ``doc``'s session (None outside a server)."""
    context = getattr(doc, "session_context", None)
    server = getattr(context, "server_context", None)
    application = getattr(server, "application_context", None)
    return getattr(application, "io_loop", None)


def _on(loop):
    try:
        return asyncio.get_running_loop() is loop.asyncio_loop
    except (RuntimeError, AttributeError):
        return False


def next_tick(doc, callback):
    """Run ``callback`` as a next-tick callback of ``doc``'s session, called from any
    thread. Returns False if the document is gone (its session destroyed)."""
    loop = _loop_of(doc)
    if loop is None or _on(loop):
        try:
            doc.add_next_tick_callback(callback)
        except (RuntimeError, AttributeError):  # destroyed: Bokeh's RuntimeError, or its callbacks gone
            return False
        return True
    loop.add_callback(_add, doc, callback)  # run at the loop's next iteration
    return True


def _add(doc, callback):
    if doc.session_context is None:  # the session ended meanwhile
        return
    try:
        doc.add_next_tick_callback(callback)
    except (RuntimeError, AttributeError):  # destroyed since
        pass
