"""Conservation and invariance: momentum to round-off, uniform motion, mirror symmetry."""

import dataclasses
import math
import threading
import time

import numba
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


def _longest_stall(work):
    """Run ``work()`` in a thread; (its wall time, the longest the calling thread went
    without running meanwhile), the calling thread waking every millisecond."""
    done = []
    worker = threading.Thread(target=lambda: done.append(_timed(work)))
    gaps, last = [0.0], time.perf_counter()
    worker.start()
    while worker.is_alive():
        time.sleep(0.001)
        now = time.perf_counter()
        gaps.append(now - last)
        last = now
    worker.join()
    return done[0], max(gaps)


def _timed(work):
    t0 = time.perf_counter()
    work()
    return time.perf_counter() - t0


@numba.njit(cache=False)  # nogil=False on purpose: the control that holds the GIL
def _spin_holding_the_gil(n):
    s = 0.0
    for k in range(n):
        s += math.sqrt(k + s % 7.0)
    return s


def test_kernels_release_the_gil():
    """Another Python thread keeps running while one compiled chunk of steps runs.

    The run is one chunk (frame_dt = t_end), sized by its measured speed to last at
    about 0.5 s on this machine under its present load; a kernel holding the GIL would
    stall the calling thread for the whole chunk. The control, a compiled loop that
    holds the GIL, shows the measure sees a stall when there is one."""
    base = dataclasses.replace(solver.load_case("al-glass-al"), t_end=0.75, frame_dt=0.75)
    probe = dataclasses.replace(base, n_per_length=100)
    solver.simulate(dataclasses.replace(probe, t_end=0.001))  # compile first
    alone = _timed(lambda: solver.simulate(probe))
    n = 100 * max(1, math.ceil(0.5 / alone))  # the cost per step grows as the particle count
    cfg = dataclasses.replace(base, n_per_length=n)
    took, stall = _longest_stall(lambda: solver.simulate(cfg, keep_frames=False))
    print(f"n_per_length {n}: one chunk of {took:.2f} s; the other thread stalled {1000 * stall:.1f} ms at most")
    assert took > 0.1  # the measure means something: the chunk lasts (sized for 0.5 s, noise allowed)
    assert stall < 0.2 * took

    _spin_holding_the_gil(10)  # compile first
    spins = max(1, int(1e7 * 0.3 / _timed(lambda: _spin_holding_the_gil(10_000_000))))
    held, held_stall = _longest_stall(lambda: _spin_holding_the_gil(spins))
    assert held_stall > 0.8 * held  # the control: a kernel that keeps the GIL stalls it
