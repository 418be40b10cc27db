"""Right-hand side of the Riemann SPH (method = "riemann"; docs/methods.md).

Per step, at the positions x^k (particles sorted in x, as for the paper's loop):

1. Density from the spacing: the number density (Hu & Adams 2006: each particle's
   own mass sets its density) over the particle's density group, mended at the
   group's free and bonded edges:

       rho_i = g_i m_i max(n_i, f_i n_i^own)                             (R1)
       n_i = sum_j W(x_ij, h_ij) over i's group,  n_i^own = the same over i's body,
       f_i = 1 + max(0, rho0_i / m_i - n_i(0)) / n_i^own(0),
       g_i = rho0_i / (m_i max(n_i(0), f_i n_i^own(0)))  (1 to within 1e-6: the
             Gaussian's sum over a uniform lattice, eta = 1.2, is 1/dx to 7e-7, and
             g makes every body start exactly at rho0, at rest).

   A group is a target layer, except that the projectile and the first layer share
   one: the impact's two bodies see each other's particles as they close, which
   keeps them apart (with a group per body the contact particles passed each other
   within 41 steps on the paper's cases). Inside a body and at the impact contact
   f_i n^own <= n and R1 is Hu & Adams' sum. At a free surface, and at an edge
   bonded to the next layer, the kernel misses the particles beyond it (n = 0.74
   of the bulk's at the edge particle, eta = 1.2): there f_i restores rho0 at
   t = 0 and follows the own body's compression, so each layer keeps its own
   density up to its edge (the number density summed across a glass|aluminium
   interface mixes the two spacings: a 15% pressure blip on the test case, 7% so).
   When a gap closes, the other body's particles fill the kernel, n overtakes
   f n^own, and the contact is Hu & Adams' sum again: no mended density is added
   to a real one. With variable h, h_i = eta m_i / rho_i follows the compression
   (in 1D m/rho is the spacing), taken for the next step's sum.
2. p_i from the EoS; slopes of p and u per particle, the minmod of the one-sided
   differences to the neighbours i - 1 and i + 1 (a limited, MUSCL-type
   reconstruction: zero at an extremum, so a plateau stays flat).
3. Momentum: every pair (i, j), x_i < x_j, of any bodies inside the reach,
   interacts through the contact pressure p*_ij of the Riemann problem between
   the states reconstructed to the pair's midpoint,

       q_L = q_i + minmod(s_i d/2, (q_j - q_i)/2),   q_R = q_j - minmod(s_j d/2, (q_j - q_i)/2),

   d = x_j - x_i, q = p, u (the second limiter keeps q_L and q_R in order, so no
   reconstructed jump is inverted), and Z = rho c of each particle:

       m_i du_i/dt = - sum_j (V_i^2 + V_j^2) p*_ij dW_ij/dx_i,   V = m / rho    (R2)

   (Hu & Adams 2006, eq. 8 in 1D, with p* for their (p_i + p_j)/2 as in
   Parshikov & Medin 2002). Each pair's term is antisymmetric (dW_ij is odd), so
   momentum is conserved to round-off. No artificial viscosity: the Riemann
   solver's upwinding is the dissipation.

The SIMD discipline of ``rates.py``: one contiguous loop per index offset k,
every ``if`` a select, the kernel inlined (one density sweep per kernel), j's share
via a temporary. The kernel is evaluated once per pair: the density sweep keeps
each pair's dW_ij for the force sweep of the same x and h (one force sweep per
Riemann solver, whatever the kernel), and the two-shock solver's p* is computed
from the reconstructed pressures with 1/c^2 per particle (no u*, which R2 does not
use). Scaling as ``rates.py``: x in L, u in u_impact, rho in the
projectile's density, p in rho_ref u_impact^2.
"""

import numpy as np

from ._jit import jit
from .kernels import CUBIC, GAUSSIAN, PAIR_KERNELS, QUADRATIC, QUARTIC, TRUNCATED_GAUSSIAN, cubic, gaussian, quadratic, \
    quartic, truncated_gaussian
from .rates import pair_ranges
from .riemann import acoustic_star, exact_star, two_shock_pressure

ACOUSTIC, TWO_SHOCK, EXACT = 0, 1, 2
RIEMANN_SOLVERS = {"acoustic": ACOUSTIC, "two_shock": TWO_SHOCK, "exact": EXACT}

#: rows of the scratch array of riemann_rates_into
WORK_ROWS = 13


@jit
def minmod(a, b):
    """The smaller in magnitude of a and b when they have the same sign, else 0."""
    small = a if abs(a) < abs(b) else b
    return small if a * b > 0.0 else 0.0


def _make_density_sweep(pair_kernel):
    """The density sweep of one kernel: it also keeps each pair's dW_ij for the force."""

    @jit
    def density_sweep(k, lo, hi, x, h, body, group, limit, n_all, n_own, dws, t_all, t_own):
        """Add W_ij of the pairs (i, i + k), lo <= i < hi, inside the reach: to n_all
        where i and j are of one density group, to n_own where they are of one body;
        dW_ij/dx_i of every pair inside the reach (0 outside) into ``dws[:hi - lo]``.
        Returns the pairs inside the reach."""
        a, b = slice(lo, hi), slice(lo + k, hi + k)
        x_i, x_j, h_i, h_j, body_i, body_j = x[a], x[b], h[a], h[b], body[a], body[b]
        g_i, g_j = group[a], group[b]
        na_i, na_j, no_i, no_j = n_all[a], n_all[b], n_own[a], n_own[b]
        pairs = 0
        for i in range(hi - lo):
            x_ij = x_i[i] - x_j[i]
            h_ij = 0.5 * (h_i[i] + h_j[i])
            w_ij, dw_ij = pair_kernel(x_ij, 1.0 / h_ij)
            inside = -x_ij < limit * h_ij
            pairs += 1 if inside else 0
            w = w_ij if inside & (g_i[i] == g_j[i]) else 0.0
            w_own = w if body_i[i] == body_j[i] else 0.0
            na_i[i] += w
            no_i[i] += w_own
            t_all[i] = w
            t_own[i] = w_own
            dws[i] = dw_ij if inside else 0.0
        for i in range(hi - lo):
            na_j[i] += t_all[i]
            no_j[i] += t_own[i]
        return pairs

    return density_sweep


def _make_force_sweep(solver):
    """The force sweep (R2) of one pair Riemann solver; the kernel's dW_ij comes from
    the density sweep of the same positions and h."""

    @jit
    def force_sweep(k, lo, hi, x, u, p, rho, rho0, c, ic2, vol2, sp, su, dws, du, tu):
        """Add the pair forces (R2) of (i, i + k), lo <= i < hi."""
        a, b = slice(lo, hi), slice(lo + k, hi + k)
        x_i, x_j, u_i, u_j = x[a], x[b], u[a], u[b]
        p_i, p_j, sp_i, sp_j, su_i, su_j = p[a], p[b], sp[a], sp[b], su[a], su[b]
        rho_i, rho_j, c_i, c_j, v_i, v_j = rho[a], rho[b], c[a], c[b], vol2[a], vol2[b]
        r0_i, r0_j, ic2_i, ic2_j, du_i, du_j = rho0[a], rho0[b], ic2[a], ic2[b], du[a], du[b]
        for i in range(hi - lo):
            dw_ij = dws[i]
            half = 0.5 * (x_j[i] - x_i[i])  # d/2 > 0
            dp, dv = 0.5 * (p_j[i] - p_i[i]), 0.5 * (u_j[i] - u_i[i])
            mp_i, mp_j = minmod(sp_i[i] * half, dp), minmod(sp_j[i] * half, dp)
            mu_i, mu_j = minmod(su_i[i] * half, dv), minmod(su_j[i] * half, dv)
            p_l, p_r = p_i[i] + mp_i, p_j[i] - mp_j
            u_l, u_r = u_i[i] + mu_i, u_j[i] - mu_j
            if solver == ACOUSTIC:
                p_star, _ = acoustic_star(p_l, u_l, rho_i[i] * c_i[i], p_r, u_r, rho_j[i] * c_j[i])
            else:
                # the reconstructed states as densities of each side's EoS
                rho_l = r0_i[i] + p_l * ic2_i[i]
                rho_r = r0_j[i] + p_r * ic2_j[i]
                if solver == TWO_SHOCK:
                    p_star = two_shock_pressure(p_l, u_l, rho_l, r0_i[i], c_i[i], ic2_i[i],
                                                p_r, u_r, rho_r, r0_j[i], c_j[i], ic2_j[i])
                else:
                    p_star, _ = exact_star(rho_l, u_l, r0_i[i], c_i[i], rho_r, u_r, r0_j[i], c_j[i])
            f_ij = (v_i[i] + v_j[i]) * p_star * dw_ij
            du_i[i] += f_ij
            tu[i] = f_ij
        for i in range(hi - lo):
            du_j[i] -= tu[i]

    return force_sweep


_d_gauss, _d_cubic, _d_quartic, _d_quad, _d_trunc = (
    _make_density_sweep(PAIR_KERNELS[k]) for k in (GAUSSIAN, CUBIC, QUARTIC, QUADRATIC, TRUNCATED_GAUSSIAN))
#: one force sweep per solver, whatever the kernel (the exact and acoustic solvers, which
#: compare solvers, are for the Gaussian only: Config checks it)
_f_two_shock, _f_acoustic, _f_exact = (_make_force_sweep(s) for s in (TWO_SHOCK, ACOUSTIC, EXACT))


@jit
def _density(kind, k, lo, hi, x, h, body, group, limit, n_all, n_own, dws, t_all, t_own):
    args = (k, lo, hi, x, h, body, group, limit, n_all, n_own, dws, t_all, t_own)
    if kind == GAUSSIAN:
        return _d_gauss(*args)
    if kind == CUBIC:
        return _d_cubic(*args)
    if kind == QUARTIC:
        return _d_quartic(*args)
    if kind == QUADRATIC:
        return _d_quad(*args)
    return _d_trunc(*args)


@jit
def _force(solver, k, lo, hi, x, u, p, rho, rho0, c, ic2, vol2, sp, su, dws, du, tu):
    args = (k, lo, hi, x, u, p, rho, rho0, c, ic2, vol2, sp, su, dws, du, tu)
    if solver == TWO_SHOCK:
        _f_two_shock(*args)
    elif solver == EXACT:
        _f_exact(*args)
    else:
        _f_acoustic(*args)


@jit
def _self_weight(kind, h):
    """W(0, h) of the kernel ``kind``."""
    if kind == GAUSSIAN:
        return gaussian(0.0, 1.0 / h)[0]
    if kind == CUBIC:
        return cubic(0.0, 1.0 / h)[0]
    if kind == QUARTIC:
        return quartic(0.0, 1.0 / h)[0]
    if kind == QUADRATIC:
        return quadratic(0.0, 1.0 / h)[0]
    return truncated_gaussian(0.0, 1.0 / h)[0]


@jit
def _ranges(work, x, h, cutoff, all_pairs):
    """(K, limit, lo, hi): the sweeps' ranges, as the paper's loop's (rates.pair_ranges)."""
    return pair_ranges(work[11], work[12], x, h, cutoff, all_pairs, work[9], work[10])


@jit
def _number_density(kind, k_max, lo, hi, limit, x, h, body, group, n_all, n_own, t_all, t_own):
    """n_all and n_own (R1's sums); returns (every swept pair's dW_ij, offset k's from
    ``sum_{k' < k} (hi[k'] - lo[k'])`` on, for the force sweeps of the same x and h;
    the pairs inside the reach)."""
    total = 0
    for k in range(1, k_max + 1):
        total += hi[k] - lo[k]
    dws = np.empty(total)
    for i in range(x.shape[0]):
        n_all[i] = n_own[i] = _self_weight(kind, h[i])
    at = pairs = 0
    for k in range(1, k_max + 1):
        pairs += _density(kind, k, lo[k], hi[k], x, h, body, group, limit, n_all, n_own, dws[at:], t_all, t_own)
        at += hi[k] - lo[k]
    return dws, pairs


@jit
def number_density_into(work, x, h, body, group, kind, cutoff, all_pairs, n_all, n_own):
    """n_all_i = sum_j W(x_ij, h_ij) over every particle, n_own_i over i's own body
    (i's own W(0, h_i) included in both)."""
    k_max, limit, lo, hi = _ranges(work, x, h, cutoff, all_pairs)
    _number_density(kind, k_max, lo, hi, limit, x, h, body, group, n_all, n_own, work[9], work[10])


@jit
def density_from(n_all, n_own, m_rho, f, rho):
    """R1: rho_i = m_i g_i max(n_all_i, f_i n_own_i); ``m_rho`` holds m_i g_i."""
    for i in range(rho.shape[0]):
        a, b = n_all[i], f[i] * n_own[i]
        rho[i] = m_rho[i] * (a if a > b else b)


@jit
def riemann_rates_into(work, x, u, h, m, m_rho, f, body, group, rho0, c, kind, solver, cutoff, all_pairs,
                       variable_h, eta, rho, du):
    """At (x, u, h): rho (R1) into ``rho``, Du/Dt (R2) into ``du``, and with
    ``variable_h`` the next step's h = eta m / rho into ``h``. ``work`` is a
    (WORK_ROWS, N) scratch array. Returns the number of pairs evaluated."""
    n = x.shape[0]
    p, vol2, sp, su, tu, ic2 = work[0], work[1], work[2], work[3], work[4], work[7]
    k_max, limit, lo, hi = _ranges(work, x, h, cutoff, all_pairs)
    dws, pairs = _number_density(kind, k_max, lo, hi, limit, x, h, body, group, work[5], work[6], work[9], work[10])
    density_from(work[5], work[6], m_rho, f, rho)
    for i in range(n):
        p[i] = c[i] * c[i] * (rho[i] - rho0[i])
        v = m[i] / rho[i]
        vol2[i] = v * v
        ic2[i] = 1.0 / (c[i] * c[i])
        du[i] = 0.0
    sp[0] = sp[n - 1] = su[0] = su[n - 1] = 0.0
    for i in range(1, n - 1):
        inv_l, inv_r = 1.0 / (x[i] - x[i - 1]), 1.0 / (x[i + 1] - x[i])
        sp[i] = minmod((p[i] - p[i - 1]) * inv_l, (p[i + 1] - p[i]) * inv_r)
        su[i] = minmod((u[i] - u[i - 1]) * inv_l, (u[i + 1] - u[i]) * inv_r)
    at = 0
    for k in range(1, k_max + 1):
        _force(solver, k, lo[k], hi[k], x, u, p, rho, rho0, c, ic2, vol2, sp, su, dws[at:], du, tu)
        at += hi[k] - lo[k]
    for i in range(n):
        du[i] = -du[i] / m[i]
        h[i] = eta * m[i] / rho[i] if variable_h else h[i]
    return pairs
