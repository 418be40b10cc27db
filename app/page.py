"""Putting a built page into a session's document cheaply."""

import ctypes
import gc


def serve_page(page, doc, title=None):
    """``page.server_doc(doc)`` with the document's model index rebuilt once.

    Panel's template adds its roots one by one and Bokeh walks every model of
    the document again after each (Document.models.recompute); held in one
    freeze, the walk runs once at the end."""
    with doc.models.freeze():
        page.server_doc(doc, title=title)
    return doc


def tune_gc():
    """Once, after warm-up: make the cyclic GC cheap for a process that builds pages.

    A page is ~100,000 Python objects; with the default thresholds the GC scans
    the whole heap (every open page) again every few pages, which made a crowd's
    pages several times slower (100 visitors over 60 s: median 5.0 s with the
    default, 1.0 s with these). The start-up objects are frozen out of its scans,
    it runs less often, and the full collection runs when pages are closed
    (``release_memory_soon``), where the garbage is."""
    gc.freeze()
    gc.set_threshold(20000, 50, 1000)


_trim = {"pending": False}


def release_memory_soon(delay=5.0):
    """After sessions are destroyed: once the server is quiet for ``delay`` s, collect
    their cyclic garbage (Bokeh documents and models refer to each other) and give the
    freed memory back to the OS (glibc's malloc_trim; the servers run with
    PYTHONMALLOC=malloc, app.devserver, so that Python objects live in malloc's heap
    and a class that has left leaves no resident memory behind). Call on the event loop."""
    if _trim["pending"]:
        return
    _trim["pending"] = True
    from tornado.ioloop import IOLoop
    IOLoop.current().call_later(delay, _release)


def release_pending():
    """True while a release is scheduled (pages were closed and their memory is not back yet)."""
    return _trim["pending"]


def _release():
    _trim["pending"] = False
    gc.collect()
    try:
        ctypes.CDLL(None).malloc_trim(0)
    except (OSError, AttributeError):  # not glibc: the memory stays with the process
        pass
