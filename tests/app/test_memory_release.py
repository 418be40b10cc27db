"""The full garbage collection after pages close (app.page.release_memory_soon) waits
for a moment when no page plays, and for RELEASE_WAIT_S at most; it runs once per
batch of closed pages."""

import time

import pytest
from tornado.ioloop import IOLoop

from app import page


@pytest.fixture
def releases(monkeypatch):
    """The times (monotonic) at which a release ran; the pending state reset."""
    ran = []
    monkeypatch.setattr(page, "_release", lambda: (ran.append(time.monotonic()),
                                                   page._trim.update(pending=False)))
    monkeypatch.setitem(page._trim, "pending", False)
    monkeypatch.setitem(page._trim, "busy", None)
    return ran


def _run(loop, seconds):
    """Run ``loop`` for ``seconds``, then close it."""
    loop.call_later(seconds, loop.stop)
    loop.start()
    loop.close()


def test_a_release_waits_while_a_page_plays_and_runs_once_it_stops(releases):
    loop = IOLoop()
    playing = [True]
    start = time.monotonic()

    def close_pages():
        page.release_memory_soon(delay=0.2, busy=lambda: playing[0])
        page.release_memory_soon(delay=0.2)  # a second page closed: the same release
        loop.call_later(1.5, lambda: playing.__setitem__(0, False))

    loop.add_callback(close_pages)
    _run(loop, 0.2 + 3.0)
    assert len(releases) == 1  # one collection for both pages
    waited = releases[0] - start
    assert 1.5 <= waited <= 1.5 + 0.5 + 0.3  # the next check after the playback stopped (every 0.5 s)
    assert page._trim["pending"] is False


def test_a_release_runs_after_release_wait_s_even_if_pages_never_stop(releases, monkeypatch):
    monkeypatch.setattr(page, "RELEASE_WAIT_S", 1.0)
    loop = IOLoop()
    start = time.monotonic()
    loop.add_callback(lambda: page.release_memory_soon(delay=0.2, busy=lambda: True))
    _run(loop, 2.5)
    assert len(releases) == 1
    assert 1.0 <= releases[0] - start <= 1.0 + 0.5 + 0.3


def test_a_release_on_a_quiet_server_runs_after_its_delay(releases):
    loop = IOLoop()
    start = time.monotonic()
    loop.add_callback(lambda: page.release_memory_soon(delay=0.3, busy=lambda: False))
    _run(loop, 1.5)
    assert len(releases) == 1
    assert 0.3 <= releases[0] - start <= 0.3 + 0.3


def test_panels_own_collection_after_a_destroyed_document_asks_for_ours(releases, monkeypatch):
    import gc
    from panel.io import document
    monkeypatch.setattr(document, "_garbage_collect", document._garbage_collect)  # restored after
    page.defer_panels_collection()
    page.defer_panels_collection()  # idempotent
    assert document._garbage_collect.original.__module__ == "panel.io.document"
    full = []
    monkeypatch.setattr(gc, "collect", lambda *a: full.append(a))
    loop = IOLoop()
    start = time.monotonic()
    loop.add_callback(document._garbage_collect)  # as Panel's scheduled task calls it
    pending = []
    loop.call_later(0.2, lambda: pending.append(page._trim["pending"]))
    _run(loop, 5.0 + 0.8)
    assert full == []  # Panel's own gc.collect() did not run (ours is stubbed by the fixture)
    assert pending == [True]  # ours was asked for at once
    assert len(releases) == 1 and 5.0 <= releases[0] - start <= 5.0 + 0.5
