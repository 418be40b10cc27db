"""The teaching features without a browser: the p-u plane, readouts, stepping, lessons."""

import dataclasses
import ast
from pathlib import Path

import numpy as np
import pytest

from app.lessons import LESSONS
from solver.exact import impact_state, interface_state
from solver.waves import locus

ROOT = Path(__file__).resolve().parents[2]


def _done(e):
    return lambda: e._record is not None and e._record.finished and not e.playing


@pytest.mark.parametrize("case", ["al-glass-al", "st-carbon-st", "test-case"])
def test_pu_plane_match_points_are_the_exact_interface_states(explorer_factory, case):
    e = explorer_factory(preset=case)
    cfg = e.config()
    pts = e.live._pu_points.data
    s = impact_state(cfg)
    want = [(s.p, s.u)]
    p = s.p
    for k in (1, 2):
        st = interface_state(p, cfg.layers[k - 1], cfg.layers[k], cfg.target_velocity)
        want.append((st.p, st.u))
        p = st.p
    np.testing.assert_allclose(np.c_[pts["p"][:3], pts["u"][:3]], want, rtol=0, atol=1e-9)
    assert pts["name"][:3] == ["impact", "interface 1|2", "interface 2|3"] and pts["p"][3] == 0.0
    # each point lies on the solid locus of the body ahead (its state from rest)
    lines = e.live._pu_lines.data
    for k, (p_star, u_star) in enumerate(want, 1):
        body = cfg.bodies[k]
        assert locus(body.rho0, cfg.target_velocity, body.rho0, body.c, 1, [p_star])[0] == \
            pytest.approx(u_star, abs=1e-12)
        xs, ys = np.asarray(lines["xs"][k]), np.asarray(lines["ys"][k])
        assert np.interp(p_star, ys, xs) == pytest.approx(u_star, abs=2e-3)  # drawn through it
    assert len(lines["xs"]) == len(cfg.bodies) + 2  # + the two reflected waves' loci


def test_pu_cloud_is_the_profiles_source_with_particle_and_layer(explorer_factory, tick_until):
    e = explorer_factory(preset="test-case", speed=2.0)
    e.start()
    tick_until(e, _done(e))
    cloud = [r for r in e.live.pu_figure.renderers if getattr(r, "data_source", None) is e.live.particles]
    assert len(cloud) == 1 and cloud[0].glyph.x == "u" and cloud[0].glyph.y == "p"
    data = e.live.particles.data
    assert list(data["i"][:3]) == [0, 1, 2] and data["layer"][0] == "projectile (gamma)"
    assert data["layer"][-1] == "layer 3 (alpha)"


def test_readouts_of_a_finished_run_and_the_spall_verdict(explorer_factory, tick_until):
    e = explorer_factory(preset="al-carbon-al", speed=2.0)
    e.start()
    tick_until(e, _done(e), timeout=60)
    html = e.readouts
    assert "interface 1|2" in html and "arrival predicted" in html and "GPa" in html
    assert e.gpa_per_unit(e.config()) == pytest.approx(2700 * 1e8 / 1e9)  # aluminium at 10 km/s
    tension = -e._record.readouts.tension.p * 270.0  # GPa
    assert tension > 1.0
    e.spall_strength = 0.5 * tension
    assert "Spall: the tension exceeds" in e.readouts
    e.spall_strength = 2.0 * tension
    assert "no spall" in e.readouts
    e.preset = "test-case"  # alpha/beta are not library materials: no GPa, no verdict
    assert e.gpa_per_unit(e.config()) is None


def test_step_moves_exactly_one_frame_and_keys_map_to_it(explorer_factory, tick_until):
    e = explorer_factory(preset="test-case", speed=2.0)
    e.start()
    tick_until(e, _done(e))
    e.step(-10)
    assert e.shown_frame.t == pytest.approx(0.2 - 10 * 0.0025) and not e.playing
    e.on_key("right:1")
    assert e.shown_frame.t == pytest.approx(0.2 - 9 * 0.0025)
    e.on_key("left:2")
    e.on_key("left:3")
    assert e.shown_frame.t == pytest.approx(0.2 - 11 * 0.0025)
    e.on_key("space:4")
    assert e.playing
    e.on_key("space:5")
    assert not e.playing
    e.set_speed("fast")
    assert e.speed == 1.0


@pytest.mark.parametrize("k", range(1, len(LESSONS) + 1))
def test_every_lesson_step_sets_valid_controls(explorer_factory, k):
    e = explorer_factory()
    e.open_lesson(k)
    cfg = e.config()  # refused settings would raise ConfigError
    step = LESSONS[k - 1]["settings"]
    assert e.preset == step["preset"] and cfg.t_end == step["t_end"] and e.lesson == k
    assert e.side_by_side == step["side_by_side"] and e.density_term == step["density_term"]
    assert LESSONS[k - 1]["title"] in e.lesson_caption
    e.next_lesson()
    assert e.lesson == k % len(LESSONS) + 1


def test_the_lesson_steps_in_turn_on_a_page_whose_run_has_started(explorer_factory):
    """A student's clicks through the steps: each restarts the run with the step's
    settings, and the side-by-side step runs the twin too (its figure built on the way:
    the restart came before the figure, and step 4 raised AttributeError half-done)."""
    e = explorer_factory()
    e.start()
    for k in range(1, len(LESSONS) + 1):
        e.next_lesson()
        step = LESSONS[k - 1]["settings"]
        assert e.lesson == k and e._record.config == e.config() and e.config().t_end == step["t_end"]
        if step["side_by_side"]:
            assert e._twin.config == dataclasses.replace(e.config(), density_term=not step["density_term"])
            assert e.live.twin_pane.visible and e.live.twin_figure.title.text.startswith("pressure p, ")
        else:
            assert not e.live.twin_pane.visible


def test_a_lesson_step_or_a_teachers_link_restarts_the_run_once(explorer_factory, monkeypatch):
    """A step sets a preset and then its own settings, and a teacher's link sets every
    control after the step: one restart each, with all of them (it was two per step),
    and the twin shown or hidden as the new settings say."""
    e = explorer_factory()
    e.start()
    restarts = []
    original = e.restart
    monkeypatch.setattr(e, "restart", lambda: (restarts.append(e.config()), original())[1])
    for k in (4, 2, 4):
        restarts.clear()
        e.open_lesson(k)
        step = LESSONS[k - 1]["settings"]
        assert len(restarts) == 1 and e._record.config == restarts[0] == e.config()
        assert e.config().t_end == step["t_end"] and e.config().density_term == step["density_term"]
        assert e.live.twin_pane.visible == step["side_by_side"]
        if step["side_by_side"]:
            assert e._twin.config == dataclasses.replace(e.config(), density_term=not step["density_term"])
    link = {"lesson": ["2"], "preset": ["al-glass-al"], "t_end": ["0.4"], "side_by_side": ["true"]}
    restarts.clear()
    assert e.apply_query(link) == []
    assert len(restarts) == 1 and e.config().t_end == pytest.approx(0.4) and e.lesson == 2
    assert e.live.twin_pane.visible and e._twin.config == dataclasses.replace(e.config(), density_term=False)
    restarts.clear()
    e.preset = "test-case"  # a preset from the menu sets every control: one restart too
    assert len(restarts) == 1 and e._record.config == e.config()


def test_lesson_from_the_url(explorer_factory):
    e = explorer_factory()
    assert e.apply_query({"lesson": "3", "theme": "dark"}) == []
    assert e.preset == "test-case-gap" and e.gap == pytest.approx(0.1) and e.lesson == 3
    assert e.apply_query({"lesson": "9"})  # out of range: refused with a message


def test_reference_gauges_all_draw_from_the_shared_source(explorer_factory):
    e = explorer_factory(preset="al-glass-al")
    live = e.live
    shared = [r for r in live.gauge_figure.renderers if getattr(r, "data_source", None) is live.ref_gauges]
    assert sorted(r.glyph.y for r in shared) == ["ref_A", "ref_B", "ref_C"]


def _imports(path):
    tree = ast.parse(path.read_text())
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            names.add((node.level, node.module or ""))
            names.update((node.level, f"{node.module}.{a.name}" if node.module else a.name) for a in node.names)
        elif isinstance(node, ast.Import):
            names.update((0, a.name) for a in node.names)
    return {m for _, m in names}


def test_page_and_session_state_do_not_import_each_other():
    state, page = _imports(ROOT / "app" / "state.py"), _imports(ROOT / "app" / "widgets.py")
    assert not any(m in ("widgets", "app.widgets") or m.endswith(".widgets") for m in state)
    assert not any(m in ("state", "app.state") or m.endswith(".state") for m in page)
