"""What makes a page cheap for a class, without a browser: runs computed once per
process and shared, parts of the page built only when shown."""

from dataclasses import replace

import numpy as np
import pytest
from bokeh.document import Document
from panel.io.state import set_curdoc

import solver
from app.lessons import LESSONS
from app.runner import Runner
from app.shared import SharedRuns


def _done(e):
    return lambda: e._record is not None and e._record.finished and not e.playing


@pytest.fixture
def shared(monkeypatch):
    """A fresh store in place of the process's (app.state reads app.shared.SHARED)."""
    import app.state
    store = SharedRuns()
    monkeypatch.setattr(app.state, "SHARED", store)
    yield store
    store.clear()


def test_the_known_runs_are_every_preset_and_lesson_step_with_twins_and_the_compare_cases(shared):
    known = shared.known()
    runs = [c for c, why in known.items() if why == "run"]
    assert {c.name for c in runs} == set(solver.PRESETS)
    # each lesson step's run, with that step's end time (lesson 4's is the twin of step 4's
    # preset run: both are kept once)
    for step in LESSONS:
        s = step["settings"]
        assert any(c.name == s["preset"] and c.t_end == s["t_end"] and c.density_term == s["density_term"]
                   for c in known)
    assert sum(why == "twin" for why in known.values()) >= len(runs)
    for name in solver.PRESETS:  # the compare view's runs of the paper's cases
        assert solver.load_case(name) in known
    assert len(known) <= 24  # bounded: the store holds no more than these


def test_a_stored_run_is_served_at_once_as_this_sessions_own_record(explorer_factory, tick_until, shared):
    first = explorer_factory(preset="test-case", speed=2.0)
    shared.enabled = True
    first.start()
    tick_until(first, _done(first))
    assert not first._record.stored  # computed by this session, then kept for the others
    kept = first._record
    second = explorer_factory(preset="test-case", speed=2.0)
    second.start()
    rec = second._record
    assert rec.stored and rec.status == "done" and rec is not kept and rec.run_id > kept.run_id
    assert rec.frames is kept.frames and rec.readouts is kept.readouts  # the same memory, not a copy
    assert not second.runner.alive  # no worker thread was started for it
    second.tick()  # the first tick draws frame 0 and the whole gauge history
    np.testing.assert_array_equal(second.live.particles.data["p"], kept.frames[0].p)
    assert len(second.live.gauge_sources["A"].data["t"]) == len(kept.result.t)
    tick_until(second, _done(second))
    assert second.status == f"run {rec.run_id} done: 440 particles, 2000 steps (shared)"
    np.testing.assert_array_equal(second.live.particles.data["p"], kept.result.final.p)


def test_a_changed_setting_is_computed_for_the_session_and_not_kept(explorer_factory, tick_until, shared):
    shared.enabled = True
    e = explorer_factory(preset="test-case", speed=2.0)
    e.start()
    e.alpha_rho = 0.41
    tick_until(e, _done(e))
    assert not e._record.stored and e._record.config not in shared.known()
    assert shared.run(e._record.config) is None and shared.nbytes() == 0


def test_warm_fills_the_store_and_compare_takes_its_results(explorer_factory, tick_until, shared, monkeypatch):
    cases = ("al-glass-al", "al-carbon-al", "st-glass-st", "st-carbon-st")
    small = {c: why for c, why in shared.known().items() if c.name in cases}
    monkeypatch.setattr(shared, "known", lambda: small)
    seconds = shared.warm()
    assert seconds > 0 and shared.nbytes() > 0
    calls = []
    import app.runner
    monkeypatch.setattr(app.runner, "simulate", lambda *a, **k: calls.append(a) or solver.simulate(*a, **k))
    e = explorer_factory(preset="al-glass-al")
    e.run_compare()
    tick_until(e, lambda: e._compare.finished, timeout=30)
    assert calls == []  # the four paper cases came from the store
    ref = solver.simulate(solver.load_case("st-carbon-st"), keep_frames=False)
    np.testing.assert_array_equal(e._compare.results["st-carbon-st"].gauges, ref.gauges)


def test_a_session_that_no_browser_shows_starts_its_run_but_never_ticks(shared):
    """A server session: its first run starts at once; the periodic tick is added only
    when the browser says the page is ready (pn.state.onload)."""
    from app.state import _OPEN, Explorer

    class Request:
        arguments, cookies, headers = {}, {}, {}

    class Context:  # what Bokeh gives a server session's document
        id, server_context, request = "s1", None, Request()
        def with_locked_document(self, f):  # noqa: E301 - a stand-in
            return f(None)

    doc = Document()
    doc._session_context = lambda: Context()
    with set_curdoc(doc):
        e = Explorer(preset="test-case")
        e.attach()
    try:
        timeouts = [cb for cb in doc.session_callbacks if type(cb).__name__ == "TimeoutCallback"]
        periodic = [cb for cb in doc.session_callbacks if type(cb).__name__ == "PeriodicCallback"]
        assert len(timeouts) == 1 and periodic == [] and e not in _OPEN
        timeouts[0].callback()  # the loop runs it: the first run starts
        assert e._started and e._record is not None
        with set_curdoc(doc):
            e._on_ready()  # the browser's "document ready"
        periodic = [cb for cb in doc.session_callbacks if type(cb).__name__ == "PeriodicCallback"]
        assert len(periodic) == 1 and e in _OPEN
    finally:
        e.close(remove_callback=False)
    assert e not in _OPEN


def test_a_stored_first_run_is_set_up_and_drawn_inside_the_pages_build(explorer_factory, tick_until, shared):
    """With its run stored, a session's page is built with frame 0 and the whole gauge
    histories in it (what a pooled page is serialised with, app.snapshot): no timeout
    callback, and the first tick at "document ready" sends nothing again."""
    from app.state import Explorer
    shared.enabled = True
    first = explorer_factory(preset="test-case", speed=2.0)
    first.start()
    tick_until(first, _done(first))
    kept = first._record

    class Request:
        arguments, cookies, headers = {}, {}, {}

    class Context:
        id, server_context, request = "s2", None, Request()
        def with_locked_document(self, f):  # noqa: E301 - a stand-in
            return f(None)

    doc = Document()
    doc._session_context = lambda: Context()
    assert shared.has(kept.config) and not shared.has(replace(kept.config, alpha_rho=0.41))
    with set_curdoc(doc):
        e = Explorer(preset="test-case")
        last_id = next(Runner._ids)
        e.attach()
    try:
        assert e._record.run_id == last_id + 1  # one record made for it, none thrown away
        assert [cb for cb in doc.session_callbacks if type(cb).__name__ == "TimeoutCallback"] == []
        assert e._started and e._record.stored and e.playing and e.time == 0.0
        np.testing.assert_array_equal(e.live.particles.data["p"], kept.frames[0].p)
        gauges = {k: len(src.data["t"]) for k, src in e.live.gauge_sources.items()}
        assert gauges == {k: len(kept.result.t) for k in gauges}
        assert e.status.startswith(f"run {e._record.run_id} done") and e.progress == 100
        changes = []
        doc.on_change(changes.append)
        e._last_tick = None
        e._tick_run(0.0)  # what the first tick at "document ready" does with no time passed
        assert changes == []
    finally:
        e.close(remove_callback=False)


def test_hidden_parts_are_built_only_when_first_shown(explorer_factory):
    e = explorer_factory(preset="test-case")
    live = e.live
    assert live.twin_figure is None and live.xt_figure is None and live.compare_figures == []
    assert e.study._map is None
    e.side_by_side = True
    assert live.twin_figure is not None and live.twin_pane.visible and live.twin_pane.object is live.twin_figure
    e.side_by_side = False
    assert not live.twin_pane.visible and not live.twin_figure.visible
    assert live.ensure_xt() is live.xt_figure is live.xt_pane.object
    figs = live.ensure_compare()
    assert len(figs) == 3 and [p.object for p in live.compare_panes] == figs
    assert e.study.figure is e.study._map  # built on first use


def test_each_stored_record_gets_a_new_run_id(shared):
    shared.enabled = True
    cfg = solver.load_case("test-case")
    shared.known = lambda: {cfg: "run"}
    from app.runner import RunRecord
    rec = RunRecord(cfg)
    rec.run_id = next(Runner._ids)
    rec.run(lambda: False)
    shared.keep(rec)
    a, b = shared.run(cfg), shared.run(cfg)
    assert a.run_id != b.run_id and a.frames is b.frames is rec.frames
