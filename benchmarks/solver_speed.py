"""Solver speed: al-glass-al at n_per_length = 400, t_end = 0.75, dt = 1e-4.

Prints wall time and nanoseconds per pair interaction for the Numba solver and
for the NumPy all-pairs version of the same equations (numpy_allpairs.py),
their ratio, and the time per step as n_per_length grows 400 -> 40,000.

A "pair interaction" is one unordered pair (i, j) whose terms are evaluated
(the solver applies each to both particles); the NumPy version evaluates all
N(N-1)/2 of them (its N^2 arrays hold each pair twice plus the diagonal).
Run: python benchmarks/solver_speed.py [--quick]
"""

import dataclasses
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import numpy_allpairs  # noqa: E402

import solver  # noqa: E402
from solver.setup import initial_particles  # noqa: E402


def best_of(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main(quick=False):
    cfg = dataclasses.replace(solver.load_case("al-glass-al"), n_per_length=400, t_end=0.75, dt=1e-4)
    solver.simulate(dataclasses.replace(cfg, t_end=0.001))  # compile / load the cache
    wall, res = best_of(lambda: solver.simulate(cfg, keep_frames=False), 5)
    ns = wall / res.pairs * 1e9
    n = cfg.n_particles
    print(f"al-glass-al, N = {n}, {res.n_steps} steps, {res.pairs / res.n_steps:.0f} pairs/step")
    print(f"  numba solver : {wall:8.3f} s   {ns:6.2f} ns/pair   {wall / res.n_steps * 1e6:7.1f} us/step")

    parts = initial_particles(cfg)
    np_steps = 300 if quick else res.n_steps
    np_wall, (x, rho, u) = best_of(lambda: numpy_allpairs.run(parts, np_steps, cfg.dt, cfg.alpha_rho), 1)
    np_pairs = np_steps * n * (n - 1) / 2
    np_full = np_wall * res.n_steps / np_steps
    print(f"  numpy allpairs: {np_full:8.3f} s   {np_wall / np_pairs * 1e9:6.2f} ns/pair   "
          f"{np_wall / np_steps * 1e6:7.1f} us/step" + (" (from 300 steps)" if quick else ""))
    print(f"  speed-up (wall time): {np_full / wall:.0f}x")
    check = solver.simulate(dataclasses.replace(cfg, t_end=np_steps * cfg.dt, neighbours="all"),
                            keep_frames=False).final
    print(f"  same answer: max |u_numpy - u_numba(all pairs)| = {np.abs(u - check.u).max():.2e}")

    print("time per step against N (200 steps, dt = 1e-4 * 400 / n_per_length to stay CFL-stable):")
    print(f"  {'n_per_length':>12} {'N':>8} {'us/step':>9} {'ns/pair':>8} {'us/step/N*1000':>15}")
    for npl in (400, 1000, 4000, 10000, 40000):
        dt = 1e-4 * 400 / npl
        c = dataclasses.replace(cfg, n_per_length=npl, t_end=200 * dt, dt=dt, frame_dt=200 * dt)
        w, r = best_of(lambda: solver.simulate(c, keep_frames=False), 3)
        print(f"  {npl:12d} {c.n_particles:8d} {w / r.n_steps * 1e6:9.1f} {w / r.pairs * 1e9:8.2f} "
              f"{w / r.n_steps / c.n_particles * 1e9:15.2f}")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
