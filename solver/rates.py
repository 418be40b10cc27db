"""Right-hand sides of the SPH equations: one physical term per function.

Pair quantities follow one naming scheme: x_ij = x_i - x_j, u_ij = u_i - u_j,
h_ij = (h_i + h_j)/2, w_ij = W(x_ij, h_ij), dw_ij = dW/dx_i (x_ij, h_ij),
c_ij = (c_i + c_j)/2, rho_ij = (rho_i + rho_j)/2. Everything is
non-dimensional (PHYSICS.md, "Scales"): x in units of L, u of u_impact,
rho of the projectile's density, p of rho_ref u_impact^2.

Each pair is visited once (j > i in the particle order, which the
integrator keeps sorted in x) and its contribution is added to both
particles with the antisymmetry of dw_ij, so total momentum is conserved to
round-off (tested).
"""

import math

import numpy as np

from ._jit import jit
from .kernels import w_dw


@jit
def pressure(rho, rho0, c):
    """EoS per material (PHYSICS.md; the paper's eq. 14 with rho0 = 1):
    p = (rho - rho0) / Ca = c^2 (rho - rho0), c = Ca^-1/2 (eq. 8)."""
    return c * c * (rho - rho0)


@jit
def continuity_ij(u_ij, dw_ij):
    """Standard SPH continuity (eq. 12) per unit (m_j/rho_j) rho_i:
    Drho_i/Dt += rho_i (m_j/rho_j) u_ij dw_ij."""
    return u_ij * dw_ij


@jit
def density_diffusion_ij(alpha_rho, p_i, p_j, c_ij, x_ij, dw_ij):
    """The paper's new term (eq. 22 with Phi_ij of eq. 24) per unit (m_j/rho_j):
    Drho_i/Dt += alpha_rho (p_i - p_j)/c_ij (m_j/rho_j) r_ij dw_ij,
    r_ij = sign(x_ij). In 1D r_ij dw_ij = -|dw_ij| <= 0, so the term is a
    diffusion of pressure: it lowers rho_i where p_i > p_j."""
    r_ij = 1.0 if x_ij >= 0.0 else -1.0
    return alpha_rho * (p_i - p_j) / c_ij * r_ij * dw_ij


@jit
def viscosity_ij(alpha_u, beta_u, x_ij, u_ij, h_ij, rho_ij, c_ij):
    """Monaghan artificial viscosity as a pressure (eq. 16 read as in
    PHYSICS.md): Pi_ij = rho_ij (-alpha_u c_ij mu_ij + beta_u mu_ij^2) for
    approaching pairs (u_ij x_ij < 0), else 0, with
    mu_ij = h_ij u_ij x_ij / (x_ij^2 + 0.01 h_ij^2) (eq. 16b). The printed
    eq. 16a divides by rho_ij (the form for the p/rho^2 momentum equation);
    multiplied by rho_ij^2 it has the units of the p_i + p_j sum of eq. 13."""
    ux = u_ij * x_ij
    if ux >= 0.0:
        return 0.0
    mu = h_ij * ux / (x_ij * x_ij + 0.01 * h_ij * h_ij)
    return rho_ij * (-alpha_u * c_ij * mu + beta_u * mu * mu)


@jit
def compute_rates(x, rho, u, h, m, rho0, c, kind, cutoff, all_pairs,
                  alpha_rho, alpha_u, beta_u, variable_h, drho, du, dh):
    """Fill drho, du, dh with Drho/Dt (eq. 12 + 22), Du/Dt (eq. 13) and
    dh/dt (eq. 20a) at the state (x, rho, u, h). Returns the number of pairs
    evaluated.

    Neighbours: with ``all_pairs`` every pair is summed, as in the paper.
    Otherwise the pair sum keeps |x_ij| < cutoff h_ij; because x is sorted the
    sweep over j > i stops at the first j with x_j - x_i >= cutoff
    (h_i + max h)/2, which bounds every h_ij from above: O(N) per step.
    """
    n = x.shape[0]
    p = np.empty(n)
    vol = np.empty(n)
    hmax = 0.0
    for i in range(n):
        drho[i] = 0.0
        du[i] = 0.0
        p[i] = pressure(rho[i], rho0[i], c[i])
        vol[i] = m[i] / rho[i]
        if h[i] > hmax:
            hmax = h[i]
    pairs = 0
    for i in range(n):
        p_i = p[i]
        v_i = vol[i]
        rho_i = rho[i]
        reach = cutoff * 0.5 * (h[i] + hmax)
        # i's sums live in registers; only j's entries go through memory
        drho_i = 0.0
        du_i = 0.0
        for j in range(i + 1, n):
            x_ij = x[i] - x[j]
            h_ij = 0.5 * (h[i] + h[j])
            if not all_pairs:
                if -x_ij >= reach:
                    break
                if -x_ij >= cutoff * h_ij:
                    continue
            w_ij, dw_ij = w_dw(kind, x_ij, h_ij)
            pairs += 1
            p_j = p[j]
            v_j = vol[j]
            u_ij = u[i] - u[j]
            c_ij = 0.5 * (c[i] + c[j])
            # continuity: rho_i v_j u_ij dw_ij for i, rho_j v_i u_ij dw_ij for j
            cont = continuity_ij(u_ij, dw_ij)
            drho_i += rho_i * v_j * cont
            drho[j] += rho[j] * v_i * cont
            if alpha_rho != 0.0:
                diff = density_diffusion_ij(alpha_rho, p_i, p_j, c_ij, x_ij, dw_ij)
                # for j the same expression with i <-> j: p and r_ij dw_ij swap sign twice
                drho_i += v_j * diff
                drho[j] -= v_i * diff
            pi_ij = viscosity_ij(alpha_u, beta_u, x_ij, u_ij, h_ij,
                                 0.5 * (rho_i + rho[j]), c_ij)
            f_ij = (p_i + p_j + pi_ij) * dw_ij
            du_i += v_j * f_ij
            du[j] -= v_i * f_ij
        drho[i] += drho_i
        du[i] += du_i
    for i in range(n):
        du[i] = -du[i] / rho[i]
        dh[i] = -h[i] / rho[i] * drho[i] if variable_h else 0.0
    return pairs


@jit
def cfl_dt(h, c, omega):
    """CFL bound of eq. 19 with u_impact* = 1: dt = omega min_i h_i/(c_i + 1)."""
    best = math.inf
    for i in range(h.shape[0]):
        d = h[i] / (c[i] + 1.0)
        if d < best:
            best = d
    return omega * best
