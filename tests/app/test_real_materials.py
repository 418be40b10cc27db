"""Real materials in the explorer: library metals run on their Hugoniots (Mie-Gruneisen)
in physical units, the EoS control switches a body back to the linear law, the run
beside shows the other law, and the p-u plane and readouts follow the real loci."""

import numpy as np
import pytest

from solver.exact import impact_state
from solver.materials import MATERIALS
from solver.waves import locus

AL_AL_7 = {"impact_speed": 7.0, "material_projectile": "al2024", "material_layer1": "al2024",
           "material_layer2": "pmma", "material_layer3": "al2024"}


def test_a_library_metal_runs_on_its_hugoniot_and_an_epoxy_keeps_the_linear_law(explorer_factory):
    e = explorer_factory(preset="al-glass-al", **{**AL_AL_7, "material_layer2": "glass_epoxy"})
    cfg = e.config()
    assert [b.eos for b in cfg.bodies] == ["mie-gruneisen", "mie-gruneisen", "linear", "mie-gruneisen"]
    al = MATERIALS["al2024"].hugoniot
    assert (cfg.projectile.s, cfg.projectile.gamma0) == (al.s, al.gamma0)
    assert cfg.projectile.c0 * 7.0 == pytest.approx(al.c0, rel=1e-6)  # c0* = c0 / u_impact
    # the impact's pressure in GPa is the measured Hugoniot's: rho0 (c0 + s up) up at up = 3.5 km/s
    gpa = e.gpa_per_unit(cfg)
    # (to 1e-6: the controls hold Ca to six digits)
    assert impact_state(cfg).p * gpa == pytest.approx(2785 * (5328 + 1.338 * 3500) * 3500 / 1e9, rel=1e-6)


def test_the_eos_control_switches_a_body_to_the_linear_law_and_a_link_keeps_it(explorer_factory):
    e = explorer_factory(preset="al-glass-al", **AL_AL_7)
    e.eos_layer1 = "linear"
    assert e.config().layers[0].eos == "linear"
    again = explorer_factory(preset="al-glass-al")
    again.apply_query(dict(p.split("=", 1) for p in e.query().split("&")))
    assert [b.eos for b in again.config().bodies] == ["mie-gruneisen", "linear", "mie-gruneisen", "mie-gruneisen"]


def test_the_run_beside_is_the_same_stack_on_the_other_law(explorer_factory):
    e = explorer_factory(preset="al-glass-al", **AL_AL_7, twin="eos")
    cfg = e.config()
    twin = e.twin_config(cfg)
    assert [b.eos for b in twin.bodies] == ["linear"] * 4
    assert [(b.rho0, b.ca) for b in twin.bodies] == [(b.rho0, b.ca) for b in cfg.bodies]
    # the spring of the same stiffness at rest is 26% below the real aluminium at 7 km/s
    assert impact_state(twin).p / impact_state(cfg).p == pytest.approx(71.72 / 97.58, rel=1e-3)


def test_the_pu_plane_draws_the_real_hugoniots(explorer_factory):
    e = explorer_factory(preset="al-glass-al", **AL_AL_7)
    cfg = e.config()
    lines, pts = e.live._pu_lines.data, e.live._pu_points.data
    s = impact_state(cfg)
    assert pts["p"][0] == pytest.approx(s.p, rel=1e-12)
    body = cfg.layers[0]
    xs, ys = np.asarray(lines["xs"][1]), np.asarray(lines["ys"][1])
    assert np.interp(s.p, ys, xs) == pytest.approx(s.u, abs=2e-3)  # the target's locus through point 1
    # ... which is the Hugoniot, not the linear law's locus through the same rest state
    linear = locus(body.rho0, cfg.target_velocity, body.rho0, body.c, 1, [s.p])[0]
    assert abs(linear - s.u) > 0.05
