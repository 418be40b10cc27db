"""The pair states and contact pressure of the Riemann SPH (R2 of rates_riemann.py).

Each particle's p and u are reconstructed to the pair's midpoint with its limited
slope (MUSCL-type: the minmod of its one-sided differences), and p*_ij solves the
Riemann problem between the two reconstructed states with one of the pair solvers of
``riemann.py``. ``p_two_shock``, ``p_acoustic`` and ``p_exact`` are Numba-inlined into
the force sweep (a call with several returns kept LLVM from vectorising it: 43 ns per
pair against 16); ``pair_pressure`` is the same for one pair of indices (R4, the
bonded interfaces). Scaling as rates.py.
"""

from ._jit import inline_jit, jit
from .riemann import acoustic_star, exact_star, two_shock_pressure

ACOUSTIC, TWO_SHOCK, EXACT = 0, 1, 2
RIEMANN_SOLVERS = {"acoustic": ACOUSTIC, "two_shock": TWO_SHOCK, "exact": EXACT}


@jit
def minmod(a, b):
    """The smaller in magnitude of a and b when they have the same sign, else 0."""
    small = a if abs(a) < abs(b) else b
    return small if a * b > 0.0 else 0.0


def _make_pair_pressure(solver):
    """(p*_ij, u*_ij) of one pair Riemann solver from the states reconstructed to the
    pair's midpoint (R2). u* is the acoustic one of the reconstructed states (R5:
    it splits the pair's work between the two particles; exact for a contact and
    for acoustic waves, and the split does not change the total)."""

    @inline_jit
    def from_states(half, p_i, p_j, u_i, u_j, sp_i, sp_j, su_i, su_j, rho_i, rho_j, c_i, c_j,
                    r0_i, r0_j, ic2_i, ic2_j):
        dp, dv = 0.5 * (p_j - p_i), 0.5 * (u_j - u_i)
        p_l, p_r = p_i + minmod(sp_i * half, dp), p_j - minmod(sp_j * half, dp)
        u_l, u_r = u_i + minmod(su_i * half, dv), u_j - minmod(su_j * half, dv)
        z_l, z_r = rho_i * c_i, rho_j * c_j
        p_a, u_star = acoustic_star(p_l, u_l, z_l, p_r, u_r, z_r)
        if solver == ACOUSTIC:
            return p_a, u_star
        # the reconstructed states as densities of each side's EoS, linearised at the
        # particle's own state: rho(p) = r0 + p / c^2 (r0 = rho0 for the linear law)
        rho_l, rho_r = r0_i + p_l * ic2_i, r0_j + p_r * ic2_j
        if solver == TWO_SHOCK:
            return two_shock_pressure(p_l, u_l, rho_l, r0_i, c_i, ic2_i, p_r, u_r, rho_r, r0_j, c_j, ic2_j), u_star
        return exact_star(rho_l, u_l, r0_i, c_i, rho_r, u_r, r0_j, c_j)[0], u_star

    return from_states


p_two_shock, p_acoustic, p_exact = (_make_pair_pressure(s) for s in (TWO_SHOCK, ACOUSTIC, EXACT))


@jit
def pair_pressure(solver, i, j, x, u, p, rho, rho0, c, ic2, sp, su):
    """(p*_ij, u*_ij) of the force sweep for the pair of particles (i, j), i < j."""
    half = 0.5 * (x[j] - x[i])
    if solver == TWO_SHOCK:
        return p_two_shock(half, p[i], p[j], u[i], u[j], sp[i], sp[j], su[i], su[j], rho[i], rho[j],
                           c[i], c[j], rho0[i], rho0[j], ic2[i], ic2[j])
    if solver == EXACT:
        return p_exact(half, p[i], p[j], u[i], u[j], sp[i], sp[j], su[i], su[j], rho[i], rho[j],
                       c[i], c[j], rho0[i], rho0[j], ic2[i], ic2[j])
    return p_acoustic(half, p[i], p[j], u[i], u[j], sp[i], sp[j], su[i], su[j], rho[i], rho[j],
                      c[i], c[j], rho0[i], rho0[j], ic2[i], ic2[j])
