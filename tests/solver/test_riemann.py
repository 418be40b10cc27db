"""The Riemann SPH (method = "riemann"): its pair Riemann solvers against the exact
solution, its conservation, and its plateaus and gauges against the exact impedance
match and the Godunov reference, side by side with the paper's method.

Tolerances: the pair solvers 1e-9 of p* (they converge to ~1e-15); momentum to
round-off (1e-13 of the projectile's momentum over 9,000 steps); the layer-2 plateau within 0.5% of
the exact impedance match (the issue's bound; measured <= 0.03%); the gauge L1
against the Godunov reference at most 0.8x the paper's method's on each case.
"""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import solver
from solver.exact import Side, star_state
from solver.metrics import gauge_l1, impact_overshoot, interface_blips, momentum_drift
from solver.readouts import measure
from solver.reference import reference
from solver.riemann import acoustic_star, exact_star, make_two_shock, two_shock_star

CONVERGED = make_two_shock(5)[0]

CASES = Path(__file__).resolve().parents[2] / "cases"
PAPER = ["al-glass-al", "al-carbon-al", "st-glass-st", "st-carbon-st"]
#: the materials of the paper's cases (rho0, c): aluminium, glass and carbon epoxies, steel
MATERIALS = [(1.0, 3.7 ** -0.5), (1900 / 2700, 7.6 ** -0.5), (1900 / 2700, 1.1 ** -0.5),
             (1.0, 3.9 ** -0.5), (1900 / 8000, 7.6 ** -0.5), (0.5, 0.5), (1.0, 1.0)]


def riemann(config, **changes):
    return dataclasses.replace(config, method="riemann", **changes)


def _random_problems(seed, count):
    """Pair problems of the kind a run meets: any two of the materials, densities from
    0.9 to 4.5 rho0 (the glass's 4.4-fold compression), velocities within the impact's."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        (r0l, cl), (r0r, cr) = (MATERIALS[k] for k in rng.integers(len(MATERIALS), size=2))
        yield (r0l * rng.uniform(0.9, 4.5), rng.uniform(-0.5, 0.5), r0l, cl,
               r0r * rng.uniform(0.9, 4.5), rng.uniform(-0.5, 0.5), r0r, cr)


def _exact(problem):
    rl, ul, r0l, cl, rr, ur, r0r, cr = problem
    return star_state(Side(rl, ul, r0l, cl), Side(rr, ur, r0r, cr))


def test_the_exact_pair_solver_equals_solver_exact():
    kinds = set()
    for problem in _random_problems(1, 3000):
        want = _exact(problem)
        p, u = exact_star(*problem)
        scale = max(1.0, abs(want.p))
        assert abs(p - want.p) <= 1e-9 * scale and abs(u - want.u) <= 1e-9, problem
        rl, _, r0l, cl, rr, _, r0r, cr = problem
        left = "shock" if want.p > cl * cl * (rl - r0l) else "rarefaction"
        right = "shock" if want.p > cr * cr * (rr - r0r) else "rarefaction"
        kinds.add((left, right, r0l == r0r and cl == cr))
    # every pairing of waves met, in one material and across two
    assert len(kinds) == 8


@pytest.mark.parametrize("same", [True, False])
def test_the_converged_two_shock_solution_is_exact_where_both_waves_are_shocks(same):
    met = 0
    for problem in _random_problems(2, 3000):
        if same:
            problem = problem[:6] + problem[2:4]
        want = _exact(problem)
        rl, ul, r0l, cl, rr, ur, r0r, cr = problem
        if want.p <= max(cl * cl * (rl - r0l), cr * cr * (rr - r0r)):
            continue
        met += 1
        p, u = CONVERGED(*problem)
        assert abs(p - want.p) <= 1e-9 * max(1.0, want.p) and abs(u - want.u) <= 1e-9, problem
    assert met > 500


def test_the_pair_loops_one_newton_step_is_within_10_percent_where_acoustics_is_37_off():
    """The pair loop's solver (one Newton step of the two-shock solution from the acoustic
    guess) on the hardest problem a run meets: two bodies at rest density approaching at up
    to the impact speed, any two of the paper's materials."""
    rng = np.random.default_rng(3)
    worst = worst_acoustic = 0.0
    for _ in range(2000):
        (r0l, cl), (r0r, cr) = (MATERIALS[k] for k in rng.integers(len(MATERIALS) - 2, size=2))
        du = rng.uniform(0.01, 1.0)
        want = _exact((r0l, du / 2, r0l, cl, r0r, -du / 2, r0r, cr)).p
        p, _ = two_shock_star(r0l, du / 2, r0l, cl, r0r, -du / 2, r0r, cr)
        pa, _ = acoustic_star(0.0, du / 2, r0l * cl, 0.0, -du / 2, r0r * cr)
        worst, worst_acoustic = max(worst, abs(p / want - 1)), max(worst_acoustic, abs(pa / want - 1))
    assert worst < 0.10 and worst_acoustic > 0.35


def test_the_two_shock_solver_on_rarefactions_is_off_by_the_cube_of_the_log():
    """A rarefaction of density ratio e^(2a): the two-shock velocity jump c 2 sinh(a) for
    the exact c 2a. Weak waves agree to third order; at the impact-sized jumps of a run,
    a few per cent."""
    c, rho0 = 3.7 ** -0.5, 1.0
    for du in (0.01, 0.1, 0.5):
        problem = (2.0, -du / 2, rho0, c, 2.0, du / 2, rho0, c)  # two rarefactions
        want = _exact(problem)
        p, _ = CONVERGED(*problem)
        a = 0.5 * np.log((rho0 + want.p / c ** 2) / 2.0)
        assert abs(p - want.p) / (2.0 * c ** 2) <= 2 * abs(a) ** 3 + 1e-12


def test_the_acoustic_solver_is_exact_for_a_contact_and_linear_for_weak_waves():
    z = 1.3
    assert acoustic_star(0.2, 0.1, z, 0.2, 0.1, 2 * z) == pytest.approx((0.2, 0.1), abs=1e-15)
    c, rho0 = 0.5, 1.0
    eps = 1e-5
    want = _exact((rho0, eps, rho0, c, rho0, -eps, rho0, c))
    p, u = acoustic_star(0.0, eps, rho0 * c, 0.0, -eps, rho0 * c)
    assert p == pytest.approx(want.p, rel=1e-4) and abs(u) < 1e-15


@pytest.fixture(scope="module")
def paper_runs():
    """Readouts of each method on the paper's cases and the test case (t_end long enough
    for the transmitted wave to cross 60% of layer 2)."""
    out = {}
    for case in PAPER + ["test-case"]:
        cfg = dataclasses.replace(solver.load_case(case), t_end=0.9 if case in PAPER else 0.6)
        out[case] = {m: solver.simulate(dataclasses.replace(cfg, method=m)) for m in ("paper", "riemann")}
    return out


@pytest.mark.parametrize("case", PAPER + ["test-case"])
def test_the_layer_2_plateau_is_the_exact_impedance_match(paper_runs, case):
    got = measure(paper_runs[case]["riemann"]).crossings[1]
    assert got.transmitted is not None
    assert got.transmitted.p == pytest.approx(got.crossing.p, rel=5e-3)
    assert got.transmitted.u == pytest.approx(got.crossing.u, abs=5e-3)


def test_the_glass_plateau_the_paper_misses(paper_runs):
    """The paper's SPH: +9.8% / +21% on the glass cases (tests/solver/test_waves.py); the
    Riemann SPH within 0.1% on both, the issue's goal."""
    for case in ("al-glass-al", "st-glass-st"):
        paper = measure(paper_runs[case]["paper"]).crossings[1]
        ours = measure(paper_runs[case]["riemann"]).crossings[1]
        assert paper.transmitted.p / paper.crossing.p - 1 > 0.09
        assert abs(ours.transmitted.p / ours.crossing.p - 1) < 1e-3


@pytest.mark.parametrize("case", PAPER + ["test-case"])
def test_momentum_is_conserved_to_round_off(paper_runs, case):
    """Each pair's force is antisymmetric; what is left is the round-off of 6,000-9,000
    steps' sums (measured 3e-15 to 2.6e-14 of the projectile's momentum)."""
    assert momentum_drift(paper_runs[case]["riemann"]) < 1e-13


@pytest.mark.parametrize("case", PAPER + ["test-case"])
def test_no_pressure_blip_at_a_bonded_interface(paper_runs, case):
    """Behind the transmitted shock, the particles within 3 of the layer-1|2 interface
    carry the plateau: within 0.2% of p* of the Godunov reference (measured <= 0.04%,
    R4 of rates_riemann.py; 7% and 12% on the test case and al-glass-al without it),
    where the paper's method keeps 5.6% and 7.2% at al|glass and st|glass."""
    at = 0.2 if case == "test-case" else 0.4
    runs = paper_runs[case]
    ref = reference(dataclasses.replace(runs["riemann"].config, t_end=at), 2000)
    blip = {m: interface_blips(r.frame_at(at), ref, r.config)[0] for m, r in runs.items()}
    assert blip["riemann"] < 2e-3, blip
    if case in ("al-glass-al", "st-glass-st"):
        assert blip["paper"] > 0.04, blip


def test_a_body_at_rest_stays_at_rest_and_its_free_surfaces_free():
    cfg = solver.Config(method="riemann", projectile_velocity=0.0, target_velocity=0.0, t_end=0.05)
    res = solver.simulate(cfg)
    assert np.abs(res.final.u).max() < 1e-12 and np.abs(res.final.p).max() < 1e-12
    assert res.frames[0].rho == pytest.approx(cfg_rho0(cfg), abs=1e-12)


def cfg_rho0(cfg):
    from solver.setup import initial_particles
    return initial_particles(cfg).rho0


def test_the_test_case_impact_and_its_gap_closing():
    """The impact point within 1% of p* (the paper's method: -0.5%, standard SPH +7%),
    and with a gap the same after contact: the mended surface density hands over to
    the contact's, with no overshoot."""
    for name, at in (("test-case", 0.2), ("test-case-gap", 0.3)):
        cfg = riemann(solver.load_case(name), t_end=at)
        res = solver.simulate(cfg)
        frame = res.frame_at(at)
        assert abs(impact_overshoot(frame, cfg)) < 0.01, name
        assert momentum_drift(res) < 1e-14


L1_CASES = PAPER + [str(CASES / "al-glass-al-gap.toml"), str(CASES / "thin-soft-layer.toml")]


@pytest.mark.parametrize("case", L1_CASES)
def test_gauge_l1_against_the_reference_is_at_most_0_8_of_the_papers(case):
    cfg = solver.load_case(case)
    ref = reference(cfg, 4000)
    paper = gauge_l1(solver.simulate(cfg), ref)
    ours = gauge_l1(solver.simulate(riemann(cfg)), ref)
    for gauge in paper:
        assert ours[gauge] <= 0.8 * paper[gauge], (gauge, ours, paper)


def test_the_two_shock_plateaus_are_the_exact_solvers():
    """The pair loop's two-shock solver is enough: the exact solver's run gives the same
    plateaus to 1e-4 of p*; the acoustic one is not: the impact's strong shock (its p* is
    37% under the exact one) lets the contact particles pass each other."""
    cfg = dataclasses.replace(solver.load_case("al-glass-al"), t_end=0.9)
    two = measure(solver.simulate(riemann(cfg)))
    exact = measure(solver.simulate(riemann(cfg, riemann_solver="exact")))
    for a, b in zip(two.crossings[:3], exact.crossings[:3]):
        assert a.transmitted.p == pytest.approx(b.transmitted.p, abs=1e-4)
    with pytest.raises(solver.SimulationError, match="passed each other"):
        solver.simulate(riemann(cfg, riemann_solver="acoustic", t_end=0.05))


def test_the_method_is_checked_and_read_from_toml(tmp_path):
    with pytest.raises(solver.ConfigError, match="method must be one of paper, riemann"):
        solver.Config(method="godunov")
    with pytest.raises(solver.ConfigError, match="riemann_solver must be one of"):
        solver.Config(riemann_solver="hllc")
    with pytest.raises(solver.ConfigError, match="gaussian kernel only"):
        solver.Config(method="riemann", riemann_solver="exact", kernel="cubic")
    case = tmp_path / "c.toml"
    case.write_text(solver.to_toml(riemann(solver.load_case("test-case"))))
    assert solver.load_case(str(case)).method == "riemann"
    with pytest.raises(ValueError, match="one pair loop"):
        solver.simulate(riemann(solver.Config(t_end=1e-3)), pair_loop="scalar")


def test_the_cli_runs_the_riemann_method(capsys):
    from solver.cli import main
    assert main(["run", "test-case", "--method", "riemann", "--quiet"]) == 0
    assert main(["run", "test-case", "--method", "godunov"]) == 2
    assert "invalid choice: 'godunov'" in capsys.readouterr().err
