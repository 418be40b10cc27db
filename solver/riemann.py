"""Riemann problems between two particles, for the Riemann SPH (method = "riemann").

The EoS is the paper's, per material: p = c^2 (rho - rho0) (PHYSICS.md), so the
sound speed c is constant in each material. Side L faces side R along x
(x_L < x_R). Two solvers of the contact state (p*, u*), both compiled, both
branch-free in the pair loop (every ``if`` is a select):

- ``acoustic_star``: the linearised (acoustic) solution with each side's own
  impedance Z = rho c (Parshikov & Medin 2002, eq. 21; Inutsuka 2002's GSPH
  with the linear solver):

      p* = (Z_R p_L + Z_L p_R + Z_L Z_R (u_L - u_R)) / (Z_L + Z_R)
      u* = (Z_L u_L + Z_R u_R + p_L - p_R) / (Z_L + Z_R)

  exact for a contact and for acoustic waves, and it is what the pair loop
  uses: between two neighbouring particles whose states are reconstructed to
  the pair's midpoint (MUSCL), the jump is small, and where it is not (inside
  a shock front) the solver's error changes the shock's width, not its jump,
  which the pair sums conserve (docs/methods.md shows the plateaus it gives
  against the exact solver's);
- ``exact_star``: the exact solution of ``solver.exact`` (the same f_k:
  a shock or a rarefaction on each side) by Newton's method from the acoustic
  guess, a fixed number of iterations (no data-dependent loop), each iteration
  safeguarded to stay above the cavitation pressure. Tested against
  ``solver.exact.star_state`` (brentq) to 1e-9 on shocks and rarefactions,
  same and different materials. It calls libm's log (rarefaction branch) and
  so does not vectorise: ``riemann_solver = "exact"`` costs more per pair.
"""

import math

from ._jit import jit

#: Newton iterations of ``exact_star``: from the acoustic guess the error falls
#: quadratically (measured: <= 1e-13 relative after 6 for pressure ratios up
#: to 1e3 and rarefactions to 1% of the cavitation limit; tests hold 1e-9)
NEWTON_STEPS = 12


@jit
def acoustic_star(p_l, u_l, z_l, p_r, u_r, z_r):
    """(p*, u*) of the acoustic Riemann problem L | R (impedances Z = rho c)."""
    inv = 1.0 / (z_l + z_r)
    p = (z_r * p_l + z_l * p_r + z_l * z_r * (u_l - u_r)) * inv
    u = (z_l * u_l + z_r * u_r + p_l - p_r) * inv
    return p, u


@jit
def _wave(p, rho, pk, rho0, c):
    """(f_k(p), f_k'(p)): the velocity change across the wave that takes a side at
    (rho, pk) to pressure p (shock above pk, rarefaction below; solver.exact)."""
    inv_c2 = 1.0 / (c * c)
    r = rho0 + p * inv_c2  # the density behind the wave, > 0 above cavitation
    # shock: f = sqrt((p - pk)(1/rho - 1/r)) = sqrt((p - pk)^2 inv_c2 / (rho r))
    q = max(p - pk, 0.0)
    g = math.sqrt(inv_c2 / (rho * r))
    f_shock = q * g
    # d/dp [q g] = g + q dg/dp, dg/dp = -g inv_c2 / (2 r)
    df_shock = g - 0.5 * q * g * inv_c2 / r
    # rarefaction: f = c ln(r / rho), f' = 1 / (c r)
    f_rare = c * math.log(r / rho)
    df_rare = 1.0 / (c * r)
    shock = p > pk
    return (f_shock if shock else f_rare), (df_shock if shock else df_rare)


@jit
def _shock(p, pk, rho0, inv_c2, rho):
    """(f, f') of the shock branch of ``_wave`` for any p: (p - pk) g with
    g = (c^2 rho r)^-1/2, r = rho0 + p / c^2, and 1/r = rho / (rho r): one division
    and one square root (they bound the pair loop's speed)."""
    r = rho0 + p * inv_c2
    inv = 1.0 / (rho * r)
    g = math.sqrt(inv_c2 * inv)
    q = p - pk
    return q * g, g * (1.0 - 0.5 * q * inv_c2 * rho * inv)


def make_two_shock(iterations):
    """``(two_shock_star, two_shock_pressure)`` with a fixed number of Newton iterations
    (a constant of the compiled loop, so that the pair loop stays one vectorised loop)."""

    @jit
    def two_shock_pressure(pl, u_l, rho_l, rho0_l, c_l, il, pr, u_r, rho_r, rho0_r, c_r, ir):
        """p* of ``two_shock_star`` from each side's pressure, velocity, density, rho0, c
        and 1/c^2: what the pair loop needs (no u*), with nothing computed twice."""
        c2l, c2r = c_l * c_l, c_r * c_r
        p, _ = acoustic_star(pl, u_l, rho_l * c_l, pr, u_r, rho_r * c_r)
        fl_, fr_ = -rho0_l * c2l, -rho0_r * c2r
        floor = fl_ if fl_ > fr_ else fr_
        top = pl if pl > pr else pr
        start = 0.5 * (floor + top)
        p = p if p > start else start
        for _ in range(iterations):
            fl, dfl = _shock(p, pl, rho0_l, il, rho_l)
            fr, dfr = _shock(p, pr, rho0_r, ir, rho_r)
            nxt = p - (fl + fr + u_r - u_l) / (dfl + dfr)
            low = 0.5 * (p + floor)
            p = nxt if nxt > low else low
        return p

    @jit
    def two_shock_star(rho_l, u_l, rho0_l, c_l, rho_r, u_r, rho0_r, c_r):
        """(p*, u*) with a shock on both sides: f_k(p) = (p - p_k)/j_k(p), mass flux
        j_k = c_k sqrt(rho_k rho_k(p)). Exact where both waves are shocks; for a
        rarefaction of density ratio e^(2a) it gives c (2 sinh a) for c (2a), off by
        a^2/6 relative. Newton from the acoustic guess; sqrt and division only, and
        every bound a select (no branch: the pair loop stays vectorised)."""
        il, ir = 1.0 / (c_l * c_l), 1.0 / (c_r * c_r)
        pl = c_l * c_l * (rho_l - rho0_l)
        pr = c_r * c_r * (rho_r - rho0_r)
        p = two_shock_pressure(pl, u_l, rho_l, rho0_l, c_l, il, pr, u_r, rho_r, rho0_r, c_r, ir)
        fl, _ = _shock(p, pl, rho0_l, il, rho_l)
        fr, _ = _shock(p, pr, rho0_r, ir, rho_r)
        return p, 0.5 * (u_l + u_r) + 0.5 * (fr - fl)

    return two_shock_star, two_shock_pressure


#: the pair loop's two-shock solver: one Newton step from the acoustic guess. Converged
#: (make_two_shock(5): 3e-15 of the exact solution where both waves are shocks) it costs
#: 5x as much in the pair loop: from two steps on, LLVM no longer vectorises the loop
#: (al-glass-al: 17 ns per pair with 1 step, 90 with 2, 186 with 5), and the runs' plateaus
#: agree to 1e-4 of p* with the exact solver's (tests/solver/test_riemann.py)
TWO_SHOCK_STEPS = 1
two_shock_star, two_shock_pressure = make_two_shock(TWO_SHOCK_STEPS)


@jit
def exact_star(rho_l, u_l, rho0_l, c_l, rho_r, u_r, rho0_r, c_r):
    """(p*, u*) of the exact Riemann problem L | R: f_L(p) + f_R(p) + u_R - u_L = 0."""
    pl = c_l * c_l * (rho_l - rho0_l)
    pr = c_r * c_r * (rho_r - rho0_r)
    p, _ = acoustic_star(pl, u_l, rho_l * c_l, pr, u_r, rho_r * c_r)
    # the cavitation pressure: the lower of the two sides' -rho0 c^2 (the densities stay > 0)
    floor = max(-rho0_l * c_l * c_l, -rho0_r * c_r * c_r)
    p = max(p, 0.5 * (floor + max(pl, pr)))
    for _ in range(NEWTON_STEPS):
        fl, dfl = _wave(p, rho_l, pl, rho0_l, c_l)
        fr, dfr = _wave(p, rho_r, pr, rho0_r, c_r)
        step = (fl + fr + u_r - u_l) / (dfl + dfr)
        # halfway to the floor at most: F is increasing and concave, Newton from
        # above overshoots only below the root, never past the floor
        p = max(p - step, 0.5 * (p + floor))
    fl, _ = _wave(p, rho_l, pl, rho0_l, c_l)
    fr, _ = _wave(p, rho_r, pr, rho0_r, c_r)
    return p, 0.5 * (u_l + u_r) + 0.5 * (fr - fl)
