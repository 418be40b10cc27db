"""The explorer's state and logic, without a browser (Panel applies updates synchronously)."""

import dataclasses
import re
import threading

import numpy as np
import pytest

import solver
from app.state import Explorer


def _done(e):
    return lambda: e._record is not None and e._record.finished and not e.playing


def test_first_run_streams_frames_into_the_plots(explorer_factory, tick_until):
    e = explorer_factory(preset="test-case", speed=2.0)
    e.start()
    tick_until(e, _done(e))
    rec = e._record
    assert rec.status == "done"
    data = e.live.particles.data
    assert len(data["x"]) == 440 and e.shown_frame.t == pytest.approx(0.2)
    assert len(e.live.gauge_sources["A"].data["t"]) == 2001
    ref = solver.simulate(e.config())
    np.testing.assert_array_equal(data["p"], ref.final.p)
    np.testing.assert_array_equal(e.live.gauge_sources["B"].data["B"], ref.gauge("B"))
    assert e.shown_time == "t = 0.2000"
    assert len(e.live.interfaces.data["x0"]) == 3
    assert e.live.playhead.location == pytest.approx(0.2)
    assert e.progress == 100 and re.match(r"run \d+ done: 440 particles", e.status)


def test_changing_a_parameter_starts_a_new_run(explorer_factory, tick_until):
    e = explorer_factory(preset="test-case", speed=2.0)
    e.start()
    tick_until(e, _done(e))
    first = e._record
    e.alpha_rho = 0.55
    assert e._record is not first and e._record.config.alpha_rho == 0.55
    tick_until(e, _done(e))
    ref = solver.simulate(dataclasses.replace(first.config, alpha_rho=0.55))
    np.testing.assert_array_equal(e.live.particles.data["rho"], ref.final.rho)
    assert len(e.live.gauge_sources["C"].data["t"]) == 2001  # the old run's history was cleared


def test_change_during_a_run_cancels_it_and_drops_its_frames(explorer_factory, tick_until):
    e = explorer_factory(preset="al-glass-al", n_per_length=2000, speed=2.0)
    e.start()
    old = e._record
    tick_until(e, lambda: len(old.frames) >= 3)
    e.alpha_rho = 0.6
    new = e._record
    shown = []
    tick_until(e, lambda: shown.append(e.shown_frame) or old.finished, timeout=10)
    assert old.status == "cancelled"
    assert old.frames[-1].t < old.config.t_end
    n_old = len(old.frames)
    tick_until(e, lambda: shown.append(e.shown_frame) or len(new.frames) >= 5)
    assert len(old.frames) == n_old  # the cancelled worker stopped producing
    new_ids = {id(f) for f in new.frames}
    after = [f for f in shown if f is not None and f.t > 0]
    assert after and all(id(f) in new_ids for f in after)  # only the new run reached the plots
    assert all(f.t > 0 or id(f) in new_ids for f in shown if f is not None)
    e.close()


def test_unstable_configuration_reports_and_the_app_recovers(explorer_factory, tick_until):
    e = explorer_factory(preset="test-case", speed=2.0)
    e.start()
    e.param.update(n_per_length=2000, dt=1e-3)
    tick_until(e, lambda: e._record.status == "failed")
    e.tick()
    assert "run unstable" in e.message and "CFL" in e.message and "dt <=" in e.message
    assert e.status.startswith("stopped at t =")
    e.dt = 1e-5
    e.n_per_length = 400
    tick_until(e, lambda: e._record.status == "done")
    assert e._record.result.n_steps == 20000


def test_session_destruction_stops_the_worker_threads(explorer_factory, tick_until):
    before = threading.active_count()
    e = explorer_factory(preset="al-glass-al", n_per_length=2000)
    e.start()
    e.run_compare()
    tick_until(e, lambda: len(e._record.frames) > 1)
    assert e.runner.alive and e.compare_runner.alive
    e._on_session_destroyed(None)
    assert not e.runner.alive and not e.compare_runner.alive
    assert threading.active_count() == before
    e.alpha_rho = 0.4  # after close nothing restarts
    assert not e.runner.alive


def test_library_materials_give_rho0_and_ca(explorer_factory, tick_until):
    e = explorer_factory(preset="al-glass-al")
    e.material_projectile = "aluminium"
    e.material_layer2 = "carbon_epoxy"
    assert e.reference_density == 2700.0
    assert e.rho0_layer2 == pytest.approx(1900 / 2700, abs=1e-6)
    assert e.ca_layer2 == pytest.approx(1.1, abs=1e-6)
    e.impact_speed = 5.0
    assert e.ca_layer2 == pytest.approx(1.1 / 4, abs=1e-6)
    assert e.ca_projectile == pytest.approx(solver.material("aluminium").cauchy(5.0), abs=1e-6)
    cfg = e.config()
    assert cfg.layers[1].name == "carbon_epoxy" and cfg.layers[1].ca == pytest.approx(0.275)


def test_presets_set_every_control(explorer_factory, tick_until):
    e = explorer_factory()
    e.preset = "test-case-gap"
    cfg = e.config()
    ref = solver.load_case("test-case-gap")
    assert (cfg.alpha_rho, cfg.gap, cfg.t_end) == (0.8, 0.1, 0.2)
    assert [l.rho0 for l in cfg.layers] == [l.rho0 for l in ref.layers]


def test_url_query_round_trip_and_refusals(explorer_factory, tick_until):
    from app import query
    e = explorer_factory()
    e.preset = "st-carbon-st"
    e.alpha_rho = 0.45
    args = query.encode(e, Explorer.URL_PARAMS)
    f = explorer_factory()
    assert f.apply_query({k: [v.encode()] for k, v in args.items()}) == []
    assert f.config() == e.config()
    g = explorer_factory()
    errors = g.apply_query({"alpha_rho": [b"lots"], "gap": [b"9"], "kernel": [b"spline9"],
                            "evil": [b"__import__('os')"], "n_per_length": [b"800"]})
    assert len(errors) == 4
    assert g.alpha_rho == 0.3 and g.gap == 0.0 and g.kernel == "gaussian" and g.n_per_length == 800
    assert "alpha_rho='lots' refused (not a number)" in g.message
    assert "unknown URL parameter 'evil'" in g.message


def test_csv_exports(explorer_factory, tick_until):
    e = explorer_factory(preset="test-case", speed=2.0)
    e.start()
    tick_until(e, _done(e))
    gauges = e.gauges_csv().getvalue().splitlines()
    assert gauges[0] == "t,A,B,C" and len(gauges) == 2002
    prof = e.profiles_csv().getvalue().splitlines()
    assert prof[0] == "x,rho,p,u,h,material" and len(prof) == 441
    assert prof[1].endswith(",gamma") and prof[-1].endswith(",alpha")


def test_compare_runs_the_four_paper_cases(explorer_factory, tick_until):
    e = explorer_factory()
    e.run_compare()
    tick_until(e, lambda: e._compare.finished, timeout=60)
    e.tick()
    data = e.live.compare_data
    assert list(data) == ["al-glass-al", "al-carbon-al", "st-glass-st", "st-carbon-st"]
    t, g = data["st-glass-st"]
    ref = solver.simulate(solver.load_case("st-glass-st"), keep_frames=False)
    np.testing.assert_array_equal(g, ref.gauges)
    assert e.compare_status == "4 of 4 runs done"
    # the figures are built when the Compare tab is first opened, with what ran before
    assert e.live.compare_figures == [] and e.live.compare_panes[1].object is None
    e.live.ensure_compare()
    shown = [r for r in e.live.compare_panes[1].object.renderers if r.visible]
    assert len(shown) == 4  # one curve per case at gauge B, the others hidden
    assert max(shown[2].data_source.data["u_B"]) == pytest.approx(ref.gauges[:, 1].max())


def test_scrubbing_pauses_and_shows_that_frame(explorer_factory, tick_until):
    e = explorer_factory(preset="test-case", speed=2.0)
    e.start()
    tick_until(e, _done(e))
    e.playing = True
    e.time = 0.1
    assert not e.playing
    assert e.shown_frame.t == pytest.approx(0.1)
    assert e.live.particles.data["u"] is not None
    e.restart_playback()
    assert e.playing and e.time == 0.0


def test_reference_overlay_fills_in_with_its_l1_errors(explorer_factory, tick_until):
    from solver import metrics
    from solver.reference import reference
    e = explorer_factory(preset="al-glass-al", speed=2.0, show_reference=True)
    e.start()
    tick_until(e, lambda: _done(e)() and e.reference_text.startswith("L1"), timeout=60)
    assert all(r.visible for r in e.live.ref_renderers)
    ref = reference(e.config(), 1500, times=e._reference.result.times)
    np.testing.assert_allclose(e.live.ref_gauges.data["ref_B"], ref.gauge("B"))
    l1 = metrics.gauge_l1(e._record.result, ref)
    assert f"u A {l1['A']:.4f}" in e.reference_text and l1["A"] < 0.01
    x, rho, p, u = ref.profile_at(e.shown_frame.t)
    np.testing.assert_allclose(e.live.ref_profile.data["ref_p"], p)
    e.show_reference = False
    assert not any(r.visible for r in e.live.ref_renderers)


def test_xt_diagram_shows_the_finished_run(explorer_factory, tick_until):
    e = explorer_factory(preset="test-case", speed=2.0)
    e.start()
    tick_until(e, _done(e))
    assert e.live.xt_pane.object is None  # built when its tab is first opened
    fig = e.live.ensure_xt()
    assert e.live.xt_pane.object is fig
    points = [r for r in fig.renderers if "p" in r.data_source.data]
    assert len(points) == 1 and len(points[0].data_source.data["p"]) >= 20_000
    paths = [r for r in fig.renderers if r not in points]
    assert len(paths) == 3  # contact and the two layer interfaces
    n_proj = e.config().body_counts()[0]
    last = e._record.frames[-1]
    path = paths[0].data_source.data  # the projectile/target contact over time
    assert len(path["t"]) == len(e._record.frames) and path["t"][-1] == pytest.approx(0.2)
    assert path["x"][-1] == pytest.approx(0.5 * (last.x[n_proj - 1] + last.x[n_proj]), abs=1e-12)


def test_side_by_side_shows_standard_sph_beside_the_new_term(explorer_factory, tick_until):
    e = explorer_factory(preset="test-case", speed=2.0, side_by_side=True)
    e.start()
    tick_until(e, lambda: _done(e)() and e._twin.finished)
    e._frame_index = -1
    e.tick()
    assert e.live.twin_pane.visible and "standard SPH" in e.live.twin_figure.title.text
    standard = solver.simulate(dataclasses.replace(e.config(), density_term=False))
    np.testing.assert_array_equal(e.live.twin_particles.data["p"], standard.final.p)
    # Fig. 3 beside Fig. 4: the overshoot only on the standard side
    assert e.live.twin_particles.data["p"].max() > 1.05 * 0.64039 > 1.01 * e.live.particles.data["p"].max()


@pytest.mark.parametrize("how", ["close", "submit"])
def test_a_job_still_queued_ends_cancelled_when_it_is_dropped(how):
    """Closing the runner, or submitting a newer job, drops the queued one: it ends
    cancelled with its finish time, never left 'queued'."""
    from app.runner import Job, Runner

    started, release = threading.Event(), threading.Event()

    class Blocking(Job):
        def execute(self, should_stop):
            started.set()
            release.wait(5)

    r = Runner("sph1d-test")
    first = r.submit(Blocking())
    assert started.wait(5)
    queued = r.submit(Blocking())  # waits behind the first
    if how == "close":
        assert not r.close(timeout=0.05)  # the first still runs
    else:
        newest = r.submit(Blocking())
    assert queued.finished and queued.status == "cancelled" and queued.finished_at is not None
    assert first.cancelled and not first.finished  # asked to stop; it ends at its next check
    release.set()
    if how == "submit":
        assert r.close(timeout=5)
        assert newest.finished  # ran, or dropped by close
    r._thread.join(5)
    assert not r.alive and first.finished
