"""Exact star states against the closed forms of PHYSICS.md."""

import math

import pytest

import solver
from solver.exact import Side, impact_state, star_state


@pytest.mark.parametrize("ca, p_star, rho_star", [(1.0, 0.64039, 1.64039), (3.7, 0.41343, 2.52970)])
def test_symmetric_impact(ca, p_star, rho_star):
    c = ca ** -0.5
    s = star_state(Side(1.0, 0.5, 1.0, c), Side(1.0, -0.5, 1.0, c))
    assert s.p == pytest.approx(p_star, abs=5e-6)
    assert s.rho_left == pytest.approx(rho_star, abs=5e-6)
    assert s.u == pytest.approx(0.0, abs=1e-12)


def test_colliding_isothermal_flows_give_golden_ratio_squared():
    # rho0 = 0 makes p = c^2 rho: the isothermal gas; u = +-1, c = 1
    s = star_state(Side(1.0, 1.0, 0.0, 1.0), Side(1.0, -1.0, 0.0, 1.0))
    assert s.rho_left == pytest.approx(((1 + math.sqrt(5)) / 2) ** 2, abs=1e-6)


def test_separating_isothermal_flows_give_one_over_e():
    s = star_state(Side(1.0, -1.0, 0.0, 1.0), Side(1.0, 1.0, 0.0, 1.0))
    assert s.rho_left == pytest.approx(1 / math.e, abs=1e-9)


def test_impact_state_of_the_papers_cases():
    assert impact_state(solver.load_case("test-case")).p == pytest.approx(0.64039, abs=5e-6)
    assert impact_state(solver.load_case("al-glass-al")).p == pytest.approx(0.41343, abs=5e-6)
