"""Conservation and invariance: momentum to round-off, uniform motion, mirror symmetry."""

import dataclasses
import threading
import time

import numpy as np
import pytest

import solver
from solver import Config, Layer
from solver.kernels import KERNELS
from solver.rates import compute_rates
from solver.setup import initial_particles


def _disturbed_state(cfg, seed=1):
    rng = np.random.default_rng(seed)
    p = initial_particles(cfg)
    n = p.x.size
    dx = 1.0 / cfg.n_per_length
    x = p.x + rng.uniform(-0.2, 0.2, n) * dx
    rho = p.rho * (1 + rng.uniform(-0.3, 0.3, n))
    u = p.u + rng.normal(0, 0.3, n)
    h = p.h * (1 + rng.uniform(-0.2, 0.2, n))
    return p, x, rho, u, h


@pytest.mark.parametrize("variable_h", [False, True])
@pytest.mark.parametrize("kernel", ["gaussian", "cubic"])
def test_pair_rates_conserve_momentum_to_round_off(variable_h, kernel):
    cfg = solver.load_case("al-glass-al")
    p, x, rho, u, h = _disturbed_state(cfg)
    if not variable_h:
        h = p.h.copy()
    kind, support = KERNELS[kernel]
    drho, du, dh = np.zeros(x.size), np.zeros(x.size), np.zeros(x.size)
    compute_rates(x, rho, u, h, p.m, p.rho0, p.c, kind, 4.0 if support > 3 else support, False,
                  0.3, 1.0, 2.0, variable_h, drho, du, dh)
    force = p.m * du
    # each term is O(|force|); the sum must vanish to a few ulps of the largest
    assert abs(force.sum()) < 1e-13 * np.abs(force).sum()
    assert np.abs(force).max() > 1.0  # the state is far from equilibrium


def test_run_conserves_mass_and_momentum():
    res = solver.simulate(solver.load_case("st-glass-st"))
    d = res.diagnostics
    assert np.ptp(d["mass"]) == 0.0
    scale = np.sum(res.mass * 0.5)  # |momentum| of either body at the start
    assert np.abs(d["momentum"] - d["momentum"][0]).max() < 1e-13 * scale
    # isothermal shocks dissipate: kinetic energy falls, never rises above the start
    assert d["kinetic_energy"][-1] < 0.5 * d["kinetic_energy"][0]


def test_uniform_motion_is_unchanged():
    body = Layer(1.0, 3.7, 0.3, "al")
    cfg = Config(projectile=body, layers=(body, body), projectile_velocity=0.3,
                 target_velocity=0.3, t_end=0.1, n_per_length=200)
    res = solver.simulate(cfg)
    start = res.frames[0]
    f = res.final
    np.testing.assert_allclose(f.x, start.x + 0.3 * f.t, atol=1e-12)
    np.testing.assert_allclose(f.rho, start.rho, atol=1e-12)
    np.testing.assert_allclose(f.u, 0.3, atol=1e-12)
    np.testing.assert_allclose(f.h, start.h, atol=1e-15)
    assert np.abs(f.p).max() < 1e-11


def test_symmetric_impact_is_mirror_symmetric():
    body = Layer(1.0, 1.0, 0.4, "a")
    cfg = Config(projectile=body, layers=(body,), t_end=0.15, n_per_length=200)
    f = solver.simulate(cfg).final
    # particle k from the left mirrors particle k from the right about x = 0.4 + v t... centre of mass
    centre = 0.5 * (f.x[0] + f.x[-1])
    np.testing.assert_allclose(f.x - centre, -(f.x[::-1] - centre), atol=1e-10)
    np.testing.assert_allclose(f.rho, f.rho[::-1], atol=1e-10)
    np.testing.assert_allclose(f.u, -f.u[::-1], atol=1e-10)


def test_kernels_release_the_gil():
    cfg = dataclasses.replace(solver.load_case("al-glass-al"), t_end=0.3, frame_dt=0.3)
    solver.simulate(dataclasses.replace(cfg, t_end=0.001))  # compile first
    worker = threading.Thread(target=solver.simulate, args=(cfg,))
    gaps, last = [], time.perf_counter()
    worker.start()
    while worker.is_alive():
        time.sleep(0.001)
        now = time.perf_counter()
        gaps.append(now - last)
        last = now
    # one compiled chunk of 3000 steps takes ~0.1 s; holding the GIL would stall this loop that long
    assert len(gaps) > 20
    assert max(gaps) < 0.03
