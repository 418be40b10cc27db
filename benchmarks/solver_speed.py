"""Solver speed: al-glass-al at n_per_length = 400, t_end = 0.75, dt = 1e-4.

Prints, all measured in this one process:
- whole-run wall time, ns per pair and us per step for the SIMD pair loop
  (rates.py) and for the scalar loop it replaced (rates_scalar.py), and their
  ratio;
- the vector width the SIMD loop compiled to (from its machine code);
- the NumPy all-pairs version of the same equations (numpy_allpairs.py);
- ns per particle-step as n_per_length grows 400 -> 40,000 (N = 440 -> 44,000).

A "pair interaction" is one unordered pair (i, j) whose terms are evaluated
(the solver applies each to both particles); the NumPy version evaluates all
N(N-1)/2 of them (its N^2 arrays hold each pair twice plus the diagonal).
Each figure is the best of several runs: this machine's speed varies by
10-50% from run to run.
Run: python benchmarks/solver_speed.py [--quick]
"""

import dataclasses
import os
import re
import sys
import time

import numba
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import numpy_allpairs  # noqa: E402

import solver  # noqa: E402
from solver import _jit, kernels, rates  # noqa: E402
from solver.setup import initial_particles  # noqa: E402


def best_of(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def vector_width():
    """The widest registers of the packed double instructions in the Gaussian sweep's
    machine code. Compiled afresh without the cache: Numba shows no code it loaded."""
    sweep = rates._make_sweep(kernels.gaussian).py_func
    fresh = numba.njit(nogil=True, error_model="numpy", fastmath=_jit.FASTMATH)(sweep)
    n = 64
    x, ones = np.linspace(0.0, 1.0, n), np.ones(n)
    fresh(1, 0, n - 1, x, ones, ones, ones * 0.02, ones, ones, ones, 4.0, 0.3, 1.0, 2.0,
          np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n))
    asm = fresh.inspect_asm(fresh.signatures[0])
    packed = re.findall(r"\bv\w+pd\s+[^\n]*%([xyz])mm", asm)
    counts = {r: packed.count(r) for r in "zyx"}
    width = next((w for r, w in (("z", 512), ("y", 256), ("x", 128)) if counts[r]), 64)
    return width, counts


def main(quick=False):
    cfg = dataclasses.replace(solver.load_case("al-glass-al"), n_per_length=400, t_end=0.75, dt=1e-4)
    n = cfg.n_particles
    loops = {}
    for loop in ("simd", "scalar"):
        solver.simulate(dataclasses.replace(cfg, t_end=0.001), pair_loop=loop)  # compile / load the cache
        loops[loop] = best_of(lambda: solver.simulate(cfg, keep_frames=False, pair_loop=loop), 7)
    res = loops["simd"][1]
    print(f"al-glass-al, N = {n}, {res.n_steps} steps, {res.pairs / res.n_steps:.0f} pairs/step")
    for loop, (wall, r) in loops.items():
        print(f"  numba, {loop:6} pair loop: {wall:8.3f} s   {wall / r.pairs * 1e9:6.2f} ns/pair   "
              f"{wall / r.n_steps * 1e6:7.1f} us/step")
    print(f"  SIMD against scalar, same process: {loops['scalar'][0] / loops['simd'][0]:.2f}x")
    width, counts = vector_width()
    print(f"  vector width of the SIMD pair loop: {width}-bit ({width // 64} doubles per instruction; "
          f"packed-double instructions on zmm/ymm/xmm: {counts['z']}/{counts['y']}/{counts['x']})")

    wall = loops["simd"][0]
    parts = initial_particles(cfg)
    np_steps = 300 if quick else res.n_steps
    np_wall, (x, rho, u) = best_of(lambda: numpy_allpairs.run(parts, np_steps, cfg.dt, cfg.alpha_rho), 1)
    np_pairs = np_steps * n * (n - 1) / 2
    np_full = np_wall * res.n_steps / np_steps
    print(f"  numpy allpairs: {np_full:8.3f} s   {np_wall / np_pairs * 1e9:6.2f} ns/pair   "
          f"{np_wall / np_steps * 1e6:7.1f} us/step" + (" (from 300 steps)" if quick else ""))
    print(f"  speed-up against numpy (wall time): {np_full / wall:.0f}x")
    check = solver.simulate(dataclasses.replace(cfg, t_end=np_steps * cfg.dt, neighbours="all"),
                            keep_frames=False).final
    print(f"  same answer: max |u_numpy - u_numba(all pairs)| = {np.abs(u - check.u).max():.2e}")

    print("time per step against N (200 steps, dt = 1e-4 * 400 / n_per_length to stay CFL-stable):")
    print(f"  {'n_per_length':>12} {'N':>8} {'us/step':>9} {'ns/pair':>8} {'ns/particle-step':>17}")
    for npl in (400, 1000, 4000, 10000, 40000):
        dt = 1e-4 * 400 / npl
        c = dataclasses.replace(cfg, n_per_length=npl, t_end=200 * dt, dt=dt, frame_dt=200 * dt)
        w, r = best_of(lambda: solver.simulate(c, keep_frames=False), 3 if quick else 5)
        print(f"  {npl:12d} {c.n_particles:8d} {w / r.n_steps * 1e6:9.1f} {w / r.pairs * 1e9:8.2f} "
              f"{w / r.n_steps / c.n_particles * 1e9:17.2f}")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
