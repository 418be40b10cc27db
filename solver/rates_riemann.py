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
   interface mixes the two spacings: a 15% pressure blip on the test case).
   When a gap closes, the other body's particles fill the kernel, n overtakes
   f n^own, and the contact is Hu & Adams' sum again: no mended density is added
   to a real one. With variable h, h_i = eta m_i / rho_i follows the compression
   (in 1D m/rho is the spacing), taken for the next step's sum.
2. p_i from the EoS; slopes of p and u per particle, the minmod of the one-sided
   differences to the neighbours i - 1 and i + 1 (a limited, MUSCL-type
   reconstruction: zero at an extremum, so a plateau stays flat). Every pair
   (i, j), x_i < x_j, of any bodies inside the reach, interacts through the
   contact pressure p*_ij of the Riemann problem between the states reconstructed
   to the pair's midpoint (R2),

       q_L = q_i + minmod(s_i d/2, (q_j - q_i)/2),   q_R = q_j - minmod(s_j d/2, (q_j - q_i)/2),

   d = x_j - x_i, q = p, u (the second limiter keeps q_L and q_R in order, so no
   reconstructed jump is inverted), and Z = rho c of each particle:

3. Momentum:

       m_i du_i/dt = - sum_j (V_i^2 + V_j^2) p*_ij dW_ij/dx_i,   V = m / rho    (R3)

   (Hu & Adams 2006, eq. 8 in 1D, with p* for their (p_i + p_j)/2 as in
   Parshikov & Medin 2002). Each pair's term is antisymmetric (dW_ij is odd), so
   momentum is conserved to round-off. No artificial viscosity: the Riemann
   solver's upwinding is the dissipation.
4. Bonded interfaces (R4, ``bonded_edges``): where two layers of different
   spacings meet, R3 at a uniform pressure leaves a force on the particles next
   to the interface (the kernel sums over two lattices do not cancel: 6% of the
   edge's own push for a spacing ratio of 1.23, and 1.2-5% with 2 V_i V_j or a
   fixed h in place of R3's terms), and the layers' edges settle at a
   spacing whose R1 density is off: a stationary pressure blip of 7% of p* on the
   test case, 12% at al|glass. R4 adds to each side a zero-sum correction that
   makes the pressure across the interface act as that layer's own edge push, so
   a uniform pressure is in equilibrium on each layer's own lattice: the blip is
   0.01-0.04% of p* (tests/solver/test_riemann.py).

The SIMD discipline of ``rates.py``: one contiguous loop per index offset k,
every ``if`` a select, the kernel inlined (one density sweep per kernel), j's share
via a temporary. The kernel is evaluated once per pair: the density sweep keeps
each pair's dW_ij for the force sweep of the same x and h (one force sweep per
Riemann solver, whatever the kernel), and the two-shock solver's p* is computed
from the reconstructed pressures with 1/c^2 per particle (no u*, which R3 does not
use). R4 costs a few dozen scalar operations per interface per step (it reads the
pairs' dW_ij from the density sweep). Scaling as ``rates.py``: x in L, u in u_impact, rho in the
projectile's density, p in rho_ref u_impact^2.
"""

import math

import numpy as np

from ._jit import inline_jit, jit
from .kernels import w_dw, CUBIC, GAUSSIAN, PAIR_KERNELS, QUADRATIC, QUARTIC, TRUNCATED_GAUSSIAN, cubic, gaussian, quadratic, \
    quartic, truncated_gaussian
from .rates import pair_ranges
from .riemann import acoustic_star, exact_star, two_shock_pressure

ACOUSTIC, TWO_SHOCK, EXACT = 0, 1, 2
RIEMANN_SOLVERS = {"acoustic": ACOUSTIC, "two_shock": TWO_SHOCK, "exact": EXACT}

#: rows of the scratch array of riemann_rates_into
WORK_ROWS = 14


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


def _make_pair_pressure(solver):
    """p*_ij of one pair Riemann solver from the states reconstructed to the pair's
    midpoint (R2)."""

    @inline_jit
    def pair_pressure(half, p_i, p_j, u_i, u_j, sp_i, sp_j, su_i, su_j, rho_i, rho_j, c_i, c_j,
                      r0_i, r0_j, ic2_i, ic2_j):
        dp, dv = 0.5 * (p_j - p_i), 0.5 * (u_j - u_i)
        p_l, p_r = p_i + minmod(sp_i * half, dp), p_j - minmod(sp_j * half, dp)
        u_l, u_r = u_i + minmod(su_i * half, dv), u_j - minmod(su_j * half, dv)
        if solver == ACOUSTIC:
            return acoustic_star(p_l, u_l, rho_i * c_i, p_r, u_r, rho_j * c_j)[0]
        # the reconstructed states as densities of each side's EoS
        rho_l, rho_r = r0_i + p_l * ic2_i, r0_j + p_r * ic2_j
        if solver == TWO_SHOCK:
            return two_shock_pressure(p_l, u_l, rho_l, r0_i, c_i, ic2_i, p_r, u_r, rho_r, r0_j, c_j, ic2_j)
        return exact_star(rho_l, u_l, r0_i, c_i, rho_r, u_r, r0_j, c_j)[0]

    return pair_pressure


def _make_force_sweep(pair_pressure):
    """The force sweep (R3) of one pair Riemann solver; the kernel's dW_ij comes from
    the density sweep of the same positions and h."""

    @jit
    def force_sweep(k, lo, hi, x, u, p, rho, rho0, c, ic2, vol2, sp, su, dws, du, tu):
        """Add the pair forces (R3) of (i, i + k), lo <= i < hi."""
        a, b = slice(lo, hi), slice(lo + k, hi + k)
        x_i, x_j, u_i, u_j = x[a], x[b], u[a], u[b]
        p_i, p_j, sp_i, sp_j, su_i, su_j = p[a], p[b], sp[a], sp[b], su[a], su[b]
        rho_i, rho_j, c_i, c_j, v_i, v_j = rho[a], rho[b], c[a], c[b], vol2[a], vol2[b]
        r0_i, r0_j, ic2_i, ic2_j, du_i, du_j = rho0[a], rho0[b], ic2[a], ic2[b], du[a], du[b]
        for i in range(hi - lo):
            half = 0.5 * (x_j[i] - x_i[i])  # d/2 > 0
            p_star = pair_pressure(half, p_i[i], p_j[i], u_i[i], u_j[i], sp_i[i], sp_j[i], su_i[i], su_j[i],
                                   rho_i[i], rho_j[i], c_i[i], c_j[i], r0_i[i], r0_j[i], ic2_i[i], ic2_j[i])
            f_ij = (v_i[i] + v_j[i]) * p_star * dws[i]
            du_i[i] += f_ij
            tu[i] = f_ij
        for i in range(hi - lo):
            du_j[i] -= tu[i]

    return force_sweep


_d_gauss, _d_cubic, _d_quartic, _d_quad, _d_trunc = (
    _make_density_sweep(PAIR_KERNELS[k]) for k in (GAUSSIAN, CUBIC, QUARTIC, QUADRATIC, TRUNCATED_GAUSSIAN))
#: one force sweep per solver, whatever the kernel (the exact and acoustic solvers, which
#: compare solvers, are for the Gaussian only: Config checks it)
_p_two_shock, _p_acoustic, _p_exact = (_make_pair_pressure(s) for s in (TWO_SHOCK, ACOUSTIC, EXACT))
_f_two_shock, _f_acoustic, _f_exact = (_make_force_sweep(s) for s in (_p_two_shock, _p_acoustic, _p_exact))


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
def _pressure(solver, i, j, x, u, p, rho, rho0, c, ic2, sp, su):
    """p*_ij of the force sweep, for one pair (the bonded edges' pass)."""
    half = 0.5 * (x[j] - x[i])
    if solver == TWO_SHOCK:
        return _p_two_shock(half, p[i], p[j], u[i], u[j], sp[i], sp[j], su[i], su[j], rho[i], rho[j],
                            c[i], c[j], rho0[i], rho0[j], ic2[i], ic2[j])
    if solver == EXACT:
        return _p_exact(half, p[i], p[j], u[i], u[j], sp[i], sp[j], su[i], su[j], rho[i], rho[j],
                        c[i], c[j], rho0[i], rho0[j], ic2[i], ic2[j])
    return _p_acoustic(half, p[i], p[j], u[i], u[j], sp[i], sp[j], su[i], su[j], rho[i], rho[j],
                       c[i], c[j], rho0[i], rho0[j], ic2[i], ic2[j])


@jit
def _edge_push(kind, limit, vol2, h, step, shape):
    """The own push of a layer's edge on its own uniform lattice (spacing V, h),
    per unit pressure: ``shape[d]`` for the particle d spacings from the edge,
    -sum_{q > d} 2 V^2 dW(q V) over the neighbours the edge cuts off (``step`` -1:
    a right edge, they lie at +q V; +1: a left edge). Scale-free (h / V = eta):
    about 0.82, 0.17, 0.008 of the whole, summing to 1 (Gaussian, eta = 1.2)."""
    lim = limit if limit < 10.0 else 10.0  # every pair (all_pairs): the Gaussian's tail is e^-100 by 10 h
    v = math.sqrt(vol2)
    q = 1
    while q * v < lim * h and q < shape.shape[0]:
        shape[q] = -2.0 * vol2 * w_dw(kind, step * q * v, h)[1]
        q += 1
    missing, t_next = 0.0, 0.0  # shape[1 .. q - 1] hold the cut-off terms; now their tails
    for d in range(q - 1, -1, -1):
        t_d = shape[d] if d >= 1 else 0.0
        missing += t_next
        shape[d] = missing
        t_next = t_d
    return q


@jit
def bonded_edges(kind, solver, limit, k_max, lo, hi, dws, x, u, p, rho, rho0, c, ic2, vol2, sp, su, h, group,
                 variable_h, eta, cross, shape, du):
    """R4 at each bonded interface, where the density group changes between particles
    b - 1 and b (the sums of ``du`` before the division by m). The pairs across it
    keep their forces (R3), and each side gets the zero-sum correction

        p*_c (G s_i / S - g_i),   g_i = sum over i's pairs across of (V_i^2 + V_j^2) dW_ij,

    G the sum of g over the side, s_i = ``_edge_push`` of i's distance from the edge,
    S their sum over the side, p*_c the pair Riemann pressure of (b - 1, b): the
    pressure across the interface then acts on each side as that side's own edge
    push (the force a uniform pressure puts on a layer's edge from inside it), so a
    uniform pressure is in equilibrium on each layer's own lattice whatever the two
    spacings (without it: a pressure blip of 7% of p* at alpha|beta, 12% at
    al|glass). Each side's correction sums to zero: momentum stays round-off. With
    variable h the shape is the lattice's of h = eta V, the same for every edge
    (scale-free; s_i / S does not depend on the side's sign), computed once."""
    n = x.shape[0]
    reach = 0
    for b in range(1, n):
        if group[b] == group[b - 1]:
            continue
        left, right = group[b - 1], group[b]
        for i in range(max(0, b - k_max), min(n, b + k_max)):
            cross[i] = 0.0
        total = 0.0
        at = 0
        for k in range(1, k_max + 1):  # the pairs across, with dW_ij from the density sweep
            for i in range(max(lo[k], b - k), min(hi[k], b)):
                j = i + k
                if group[i] == left and group[j] == right:
                    g_ij = (vol2[i] + vol2[j]) * dws[at + i - lo[k]]
                    cross[i] += g_ij
                    cross[j] += g_ij
                    total += g_ij
            at += hi[k] - lo[k]
        if total == 0.0:
            continue  # apart: no pair across
        p_c = _pressure(solver, b - 1, b, x, u, p, rho, rho0, c, ic2, sp, su)
        for side, first, step in ((left, b - 1, -1), (right, b, 1)):
            if not variable_h:
                reach = _edge_push(kind, limit, vol2[first], h[first], step, shape)
            elif reach == 0:
                reach = _edge_push(kind, limit, 1.0, eta, step, shape)
            s_sum = 0.0
            for d in range(k_max):
                i = first + step * d
                if i < 0 or i >= n or group[i] != side:
                    break
                s_sum += shape[d] if d < reach else 0.0
            sign = 1.0 if step < 0 else -1.0
            for d in range(k_max):
                i = first + step * d
                if i < 0 or i >= n or group[i] != side:
                    break
                s_i = shape[d] if d < reach else 0.0
                du[i] += sign * p_c * (total * s_i / s_sum - cross[i])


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
    w0 = _self_weight(kind, 1.0)  # W(0, h) = W(0, 1) / h for every kernel
    for i in range(x.shape[0]):
        n_all[i] = n_own[i] = w0 / h[i]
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
    """At (x, u, h): rho (R1) into ``rho``, Du/Dt (R3, R4) into ``du``, and with
    ``variable_h`` the next step's h = eta m / rho into ``h``. ``work`` is a
    (WORK_ROWS, N) scratch array whose rows 7 and 13 hold 1/c^2 and -1/m
    (``advance_riemann`` sets them once per chunk). Returns the number of pairs evaluated."""
    n = x.shape[0]
    p, vol2, sp, su, tu, ic2 = work[0], work[1], work[2], work[3], work[4], work[7]
    k_max, limit, lo, hi = _ranges(work, x, h, cutoff, all_pairs)
    dws, pairs = _number_density(kind, k_max, lo, hi, limit, x, h, body, group, work[5], work[6], work[9], work[10])
    density_from(work[5], work[6], m_rho, f, rho)
    vol, inv_dx = work[5], work[6]  # free again: V = m / rho, and 1 / (x_{i+1} - x_i)
    for i in range(n):
        p[i] = c[i] * c[i] * (rho[i] - rho0[i])
        v = m[i] / rho[i]
        vol[i] = v
        vol2[i] = v * v
        du[i] = 0.0
    for i in range(n - 1):
        inv_dx[i] = 1.0 / (x[i + 1] - x[i])
    sp[0] = sp[n - 1] = su[0] = su[n - 1] = 0.0
    for i in range(1, n - 1):
        inv_l, inv_r = inv_dx[i - 1], inv_dx[i]
        sp[i] = minmod((p[i] - p[i - 1]) * inv_l, (p[i + 1] - p[i]) * inv_r)
        su[i] = minmod((u[i] - u[i - 1]) * inv_l, (u[i + 1] - u[i]) * inv_r)
    at = 0
    for k in range(1, k_max + 1):
        _force(solver, k, lo[k], hi[k], x, u, p, rho, rho0, c, ic2, vol2, sp, su, dws[at:], du, tu)
        at += hi[k] - lo[k]
    bonded_edges(kind, solver, limit, k_max, lo, hi, dws, x, u, p, rho, rho0, c, ic2, vol2, sp, su, h, group,
                 variable_h, eta, tu, work[8], du)
    neg_inv_m = work[13]
    for i in range(n):
        du[i] = du[i] * neg_inv_m[i]
        h[i] = eta * vol[i] if variable_h else h[i]
    return pairs
