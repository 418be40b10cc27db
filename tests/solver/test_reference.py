"""The exact Riemann solution, the Godunov reference, and SPH measured against it."""

import dataclasses
import math

import numpy as np
import pytest

import solver
from solver.exact import RiemannSolution, Side, acoustic_coefficients, interface_state
from solver.reference import reference

P_STAR = 0.64039


def test_sampled_symmetric_impact_has_two_shocks_at_the_rankine_hugoniot_speed():
    sol = RiemannSolution(Side(1.0, 0.5, 1.0, 1.0), Side(1.0, -0.5, 1.0, 1.0))
    (lh, lt), (rh, rt) = sol.wave_speeds()
    assert lh == lt and rh == rt == pytest.approx(-lh)
    # mass conservation across the right shock: rho_R (u_R - s) = rho* (u* - s)
    s = sol.star
    assert 1.0 * (-0.5 - rh) == pytest.approx(s.rho_right * (s.u - rh), rel=1e-12)
    rho, u, p = sol.sample(np.array([lh - 1e-9, lh + 1e-9, 0.0, rh - 1e-9, rh + 1e-9]))
    np.testing.assert_allclose(u, [0.5, 0.0, 0.0, 0.0, -0.5], atol=1e-12)
    np.testing.assert_allclose(p, [0.0, P_STAR, P_STAR, P_STAR, 0.0], atol=1e-5)


def test_rarefaction_fan_is_continuous_and_keeps_its_riemann_invariant():
    sol = RiemannSolution(Side(1.0, -0.3, 1.0, 1.0), Side(1.0, 0.3, 1.0, 1.0))
    (lh, lt), _ = sol.wave_speeds()
    xi = np.linspace(lh, lt, 50)
    rho, u, p = sol.sample(xi)
    np.testing.assert_allclose(u + 1.0 * np.log(rho), -0.3 + 0.0, atol=1e-12)  # u + c ln rho
    assert rho[0] == pytest.approx(1.0, abs=1e-9) and rho[-1] == pytest.approx(sol.star.rho_left, rel=1e-9)


@pytest.mark.parametrize("case", ["al-glass-al", "st-carbon-st"])
def test_weak_shock_at_an_interface_matches_the_acoustic_coefficients(case):
    cfg = solver.load_case(case)
    a, b = cfg.layers[0], cfg.layers[1]
    r, t = acoustic_coefficients(a.impedance, b.impedance)
    for p1 in (1e-3, 1e-4):
        s = interface_state(p1, a, b, -0.5)
        # first order in the amplitude: the error shrinks with p1
        assert s.p / p1 == pytest.approx(t, abs=5 * p1)
        assert (s.p - p1) / p1 == pytest.approx(r, abs=5 * p1)


def test_reference_reaches_the_exact_impact_state():
    cfg = solver.load_case("test-case")
    ref = reference(cfg, 2000)
    x, rho, p, u = ref.profile_at(0.2)
    assert np.median(p[(x > 0.42) & (x < 0.48)]) == pytest.approx(P_STAR, rel=1e-4)
    assert p.max() == pytest.approx(P_STAR, rel=2e-3)


def test_reference_gap_closes_at_the_right_time():
    cfg = solver.load_case("test-case-gap")  # gap 0.1 closed at relative speed 1: t = 0.1
    ref = reference(cfg, 2000, times=[0.099, 0.2])
    assert np.abs(ref.p[0]).max() < 1e-12  # not yet in contact
    assert ref.p[1].max() == pytest.approx(P_STAR, rel=2e-3)


def test_reference_converges_at_the_shock_limited_first_order():
    cfg = solver.load_case("al-glass-al")
    runs = {n: reference(cfg, n) for n in (250, 500, 1000, 2000, 4000)}

    def l1(a, b):
        return np.mean([np.abs(a.gauges[:, k] - np.interp(a.t, b.t, b.gauges[:, k])).mean() for k in range(3)])

    # Halving the cells at least halves the error against one run 4x finer than the finer
    # grid (measured 2.31 and 2.23; exact first order would give 7/3 = 2.33).
    assert l1(runs[250], runs[2000]) / l1(runs[500], runs[2000]) >= 2.0
    assert l1(runs[500], runs[4000]) / l1(runs[1000], runs[4000]) >= 2.0
    # Each grid against its own 4x finer run: shocks cap L1 at first order, so this
    # ratio sits at the limit of 2 (measured 2.00, 1.94) rather than above it.
    e1, e2 = l1(runs[250], runs[1000]), l1(runs[500], runs[2000])
    assert e1 / e2 > 1.85
    assert e2 < 0.002
    # MUSCL-Hancock beats plain Godunov on the same cells
    assert l1(reference(cfg, 500, order=1), runs[2000]) > 1.3 * e2


@pytest.mark.parametrize("case", ["al-glass-al", "al-carbon-al", "st-glass-st", "st-carbon-st"])
def test_sph_gauges_match_the_reference_and_converge(case):
    cfg = solver.load_case(case)
    ref = reference(cfg, 4000)
    errors = []
    for n in (400, 800, 1600):
        # dt shrinks with the spacing, as the CFL bound does (st-glass-st at n = 1600,
        # dt = 1e-4 is unstable and says so)
        sph = solver.simulate(dataclasses.replace(cfg, n_per_length=n, dt=1e-4 * 400 / n), keep_frames=False)
        g = np.column_stack([np.interp(sph.t, ref.t, ref.gauges[:, k]) for k in range(3)])
        errors.append(np.abs(g - sph.gauges).mean(axis=0))
    e400, e800, e1600 = errors
    assert e400.max() <= 0.01  # velocity units of the impact speed
    assert np.all(e800 < e400) and np.all(e1600 < e800)
    assert math.isfinite(e1600.sum())


def test_error_measures_show_the_papers_finding():
    from solver.metrics import error_row
    cfg = solver.load_case("test-case")
    ref = reference(cfg, 4000)
    new = error_row("new", solver.simulate(cfg), ref, 0.2)
    std = error_row("std", solver.simulate(dataclasses.replace(cfg, density_term=False)), ref, 0.2)
    assert std.overshoot > 0.05 and abs(new.overshoot) < 0.01  # Fig. 3 vs Fig. 4 at the impact point
    assert std.blips[0] > 0.10 and new.blips[0] < 0.02  # the alpha|beta interface blip
    assert new.profile_p < 0.02 and new.momentum < 1e-14


def test_cli_compare_prints_the_error_table(capsys):
    from solver.cli import main
    assert main(["compare", "test-case", "--cells", "1000"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1].split()[:2] == ["run", "L1"] and out[2].startswith("paper's SPH, alpha_rho = 0.3")
    assert out[3].startswith("standard SPH") and out[4].startswith("Riemann SPH") and len(out) == 5
    assert main(["compare", "test-case", "--cells", "5"]) == 2
    assert "--cells must be in" in capsys.readouterr().err


def test_cli_figures_writes_the_papers_figs_3_to_8(tmp_path, capsys):
    from solver.cli import main
    assert main(["figures", "--out", str(tmp_path), "--cells", "500"]) == 0
    for n in range(3, 9):
        png, csv = tmp_path / f"fig{n}.png", tmp_path / f"fig{n}.csv"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
        header = csv.read_text().splitlines()[0]
        if n <= 5:
            assert header == "x,rho,p,u,material,rho_ref,p_ref,u_ref"
        else:
            assert header.split(",")[:3] == ["t", "al-glass-al", "al-glass-al_ref"]
    rows = (tmp_path / "fig3.csv").read_text().splitlines()[1:]
    p = [float(r.split(",")[2]) for r in rows]
    assert max(p) > 1.05 * 0.64039  # Fig. 3 keeps its overshoot


def test_solver_does_not_import_matplotlib_for_the_figures_command():
    import subprocess
    import sys
    code = "import sys, solver.cli; print('matplotlib' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True).stdout.strip() == "False"
