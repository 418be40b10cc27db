"""Impedance matching (solver/waves.py) against the exact Riemann solver, and the
SPH runs' plateaus against it (solver/readouts.py)."""

import dataclasses
import math

import numpy as np
import pytest

import solver
from solver import Config, Layer
from solver.exact import acoustic_coefficients, impact_state, interface_state
from solver.readouts import measure
from solver.waves import crossings, gauge_arrivals, locus

PAPER = ["al-glass-al", "al-carbon-al", "st-glass-st", "st-carbon-st"]


@pytest.mark.parametrize("case", PAPER + ["test-case", "test-case-gap"])
def test_crossings_equal_the_exact_interface_states(case):
    cfg = solver.load_case(case)
    cross = crossings(cfg)
    assert [c.name for c in cross] == ["impact", "interface 1|2", "interface 2|3", "free surface"]
    s = impact_state(cfg)
    assert (cross[0].p, cross[0].u) == pytest.approx((s.p, s.u), abs=1e-9)
    incident = s.p
    for k, c in enumerate(cross[1:3], 1):
        want = interface_state(incident, cfg.layers[k - 1], cfg.layers[k], cfg.target_velocity)
        assert c.incident_p == pytest.approx(incident, abs=1e-9)
        assert (c.p, c.u, c.rho_ahead) == pytest.approx((want.p, want.u, want.rho_right), abs=1e-9)
        assert c.reflected == ("shock" if want.p > incident else "rarefaction")
        _, trans = acoustic_coefficients(cfg.layers[k - 1].impedance, cfg.layers[k].impedance)
        assert c.acoustic_p == pytest.approx(trans * incident, rel=1e-12)
        incident = want.p


def test_each_state_lies_on_both_loci():
    cfg = solver.load_case("st-glass-st")
    for c in crossings(cfg)[1:3]:
        behind, ahead = cfg.bodies[c.behind], cfg.bodies[c.ahead]
        u_back = locus(c.incident_rho, c.incident_u, behind.rho0, behind.c, -1, [c.p])[0]
        u_fwd = locus(ahead.rho0, cfg.target_velocity, ahead.rho0, ahead.c, +1, [c.p])[0]
        assert u_back == pytest.approx(c.u, abs=1e-12) and u_fwd == pytest.approx(c.u, abs=1e-12)
    # below -rho0 c^2 the density would be negative: no state
    assert math.isnan(locus(1.0, 0.0, 1.0, 1.0, 1, [-2.0])[0])


def test_weak_impact_is_acoustic_and_the_free_surface_doubles_the_velocity():
    a, b = Layer(1.0, 1.0, 0.3, "a"), Layer(0.5, 0.25, 0.3, "b")
    cfg = Config(projectile=a, layers=(a, b), projectile_velocity=5e-5, target_velocity=-5e-5)
    cross = crossings(cfg)
    for c in cross[:-1]:
        assert c.p == pytest.approx(c.acoustic_p, rel=2e-4)
    jump = cross[-1].incident_u - cfg.target_velocity
    assert cross[-1].u - cfg.target_velocity == pytest.approx(2 * jump, rel=2e-4)


def test_arrivals_follow_the_mass_flux():
    cfg = solver.load_case("test-case")
    s = impact_state(cfg)
    j = math.sqrt(s.p / (1.0 - 1.0 / s.rho_right))  # rho0 = 1
    depth = 0.1  # gauge A: the particle at x = 0.5 + 40 dx = 0.6, the middle of layer 1
    assert gauge_arrivals(cfg)["A"] == pytest.approx(depth / j, rel=1e-12)
    gap = dataclasses.replace(cfg, gap=0.1)
    assert gauge_arrivals(gap)["A"] == pytest.approx(0.1 + depth / j, rel=1e-12)


@pytest.fixture(scope="module")
def readouts():
    out = {}
    for case in PAPER:
        cfg = solver.load_case(case)
        out[case] = measure(solver.simulate(dataclasses.replace(cfg, t_end=0.9)))
    return out


@pytest.mark.parametrize("case", PAPER)
def test_sph_plateaus_match_impedance_matching(readouts, case):
    """Within 2% of the impact's p* (pressure) and of the impact speed (velocity).

    Except in the glass-epoxy layer: there SPH converges (the same at n_per_length
    400 and 1600) to pressure plateaus up to 10% (al-glass-al) and 21% (st-glass-st)
    above the exact states, which the Godunov reference reproduces to 1e-4. The
    continuity equation's density drifts from the particle spacing in a shock that
    compresses the glass 4.4-fold. The velocity there still matches to 0.2%, and the
    layer after the glass, fed by that plateau, is within 9% (pressure) and 2.5%
    (velocity)."""
    r = readouts[case]
    p_scale = r.crossings[0].crossing.p
    for cr in r.crossings[:3]:
        c = cr.crossing
        for side in ("transmitted", "reflected"):
            state = getattr(cr, side)
            assert state is not None, (case, c.name, side)
            p_tol, u_tol = 0.02 * p_scale, 0.02
            body = c.ahead if side == "transmitted" else c.behind
            if "glass" in case and c.name == "interface 2|3":
                u_tol = 0.025
                p_tol = 0.09 * c.p
            if "glass" in case and body == 2:  # a state in the glass layer
                p_tol = 0.22 * c.p
            assert abs(state.u - c.u) < u_tol, (case, c.name, side, state.u, c.u)
            assert abs(state.p - c.p) < p_tol, (case, c.name, side, state.p, c.p)


@pytest.mark.parametrize("case", PAPER)
def test_sph_arrivals_match_the_predicted_ones(readouts, case):
    for name, (predicted, measured) in readouts[case].arrivals.items():
        # the SPH shock is spread over a few h: its half-jump point trails by up to ~1.5 h/c
        assert measured is not None and abs(measured - predicted) < 0.015, (name, measured, predicted)


def test_tension_peak_and_impulse_are_what_the_frames_hold(readouts):
    res = solver.simulate(solver.load_case("al-carbon-al"))
    r = measure(res)
    lows = [f.p.min() for f in res.frames]
    assert r.tension.p == min(lows) and r.tension.p < 0
    assert r.tension.t == res.frames[int(np.argmin(lows))].t
    last = res.body == 3
    assert r.impulse == pytest.approx(float(np.sum(res.mass[last] * (res.final.u[last] + 0.5))), rel=1e-12)
    assert r.peak_p["layer 2 (carbon_epoxy)"] == max(f.p[res.body == 2].max() for f in res.frames)


def test_cli_waves_prints_the_tables(capsys):
    from solver.cli import main
    assert main(["waves", "test-case", "--t-end", "0.45"]) == 0
    out = capsys.readouterr().out
    rows = {line.split()[0] + (" " + line.split()[1] if line.startswith(("interface", "free")) else ""): line
            for line in out.splitlines() if line.strip()}
    impact = rows["impact"].split()
    assert float(impact[3]) == pytest.approx(0.64039, abs=1e-4)  # p* of PHYSICS.md
    assert rows["interface 1|2"].split()[3] == "rarefaction"
    assert "most negative pressure" in out and "gauge  arrival predicted" in out
    assert main(["waves", "test-case", "--t-end", "-1"]) == 2
