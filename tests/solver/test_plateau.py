"""Exact states (PHYSICS.md, "Facts to test against") and the paper's Figs. 3-5."""

import dataclasses

import numpy as np
import pytest

import solver
from solver import Config, Layer

P_STAR_CA1 = 0.64039  # rho0 = 1, Ca = 1, relative speed 1
P_STAR_CA37 = 0.41343  # rho0 = 1, Ca = 3.7


def _plateau(frame, contact):
    """Median pressure of the shocked slab, away from the contact and the fronts."""
    d = np.abs(frame.x - contact)
    return float(np.median(frame.p[(d > 0.02) & (d < 0.08)]))


@pytest.mark.parametrize("ca, p_star", [(1.0, P_STAR_CA1), (3.7, P_STAR_CA37)])
def test_symmetric_impact_reaches_exact_plateau(ca, p_star):
    body = Layer(1.0, ca, 0.5, "a")
    cfg = Config(projectile=body, layers=(body,), t_end=0.2, n_per_length=400)
    res = solver.simulate(cfg)
    f = res.final
    contact = f.x[cfg.body_counts()[0]]  # first target particle stays at the contact (u* = 0)
    assert _plateau(f, contact) == pytest.approx(p_star, rel=0.01)
    # the contact is at rest: u* = 0
    assert abs(f.u[np.abs(f.x - contact) < 0.05]).max() < 0.01


def test_cfl_time_step_reaches_the_same_plateau():
    body = Layer(1.0, 1.0, 0.5, "a")
    cfg = Config(projectile=body, layers=(body,), t_end=0.2, time_step="cfl", omega=0.25)
    res = solver.simulate(cfg)
    assert res.n_steps < 2000  # larger steps than the paper's fixed 1e-4
    f = res.final
    assert _plateau(f, f.x[200]) == pytest.approx(P_STAR_CA1, rel=0.01)


def test_fig3_standard_sph_overshoots_fig4_new_term_does_not():
    cfg = solver.load_case("test-case")
    standard = solver.simulate(dataclasses.replace(cfg, density_term=False)).final
    new_term = solver.simulate(cfg).final
    assert cfg.alpha_rho == 0.3
    assert standard.p.max() > 1.05 * P_STAR_CA1  # the impact-point overshoot of Fig. 3 (~10%)
    assert new_term.p.max() == pytest.approx(P_STAR_CA1, rel=0.01)


def test_gap_case_keeps_particle_order():
    cfg = solver.load_case("test-case-gap")
    res = solver.simulate(cfg)
    n_proj = cfg.body_counts()[0]
    for f in res.frames:
        assert np.all(np.diff(f.x) > 0)
        assert f.x[n_proj - 1] < f.x[n_proj]
    # the gap closed and the target was hit: layer-1 particles were brought to rest near u* = 0
    assert res.final.p.max() == pytest.approx(P_STAR_CA1, rel=0.03)


@pytest.mark.parametrize("case", ["test-case", "al-glass-al"])
def test_cutoff_and_all_pairs_agree(case):
    cfg = dataclasses.replace(solver.load_case(case), t_end=0.2)
    a = solver.simulate(cfg).final
    b = solver.simulate(dataclasses.replace(cfg, neighbours="all")).final
    for q in ("x", "rho", "p", "u"):
        assert np.abs(getattr(a, q) - getattr(b, q)).max() < 1e-4, q
