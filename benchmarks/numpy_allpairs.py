"""The same equations as solver/ (eqs. 12, 13, 16, 20, 22; leapfrog 18a-e),
vectorised with NumPy over all N^2 pairs. Kept only as the speed baseline
for benchmarks/solver_speed.py (Gaussian kernel, fixed dt)."""

import numpy as np


def rates(x, rho, u, h, m, rho0, c, alpha_rho, alpha_u, beta_u):
    x_ij = x[:, None] - x[None, :]
    h_ij = 0.5 * (h[:, None] + h[None, :])
    s = x_ij / h_ij
    w = np.exp(-s * s) / (h_ij * np.sqrt(np.pi))
    dw = -2.0 * s * w / h_ij
    p = c * c * (rho - rho0)
    vol = m / rho
    u_ij = u[:, None] - u[None, :]
    c_ij = 0.5 * (c[:, None] + c[None, :])
    drho = rho * ((vol[None, :] * u_ij * dw).sum(1))
    drho += (alpha_rho * (p[:, None] - p[None, :]) / c_ij * vol[None, :] * np.sign(x_ij) * dw).sum(1)
    ux = u_ij * x_ij
    mu = h_ij * ux / (x_ij * x_ij + 0.01 * h_ij * h_ij)
    pi = np.where(ux < 0, 0.5 * (rho[:, None] + rho[None, :]) * (-alpha_u * c_ij * mu + beta_u * mu * mu), 0.0)
    du = -((vol[None, :] * (p[:, None] + p[None, :] + pi) * dw).sum(1)) / rho
    dh = -h / rho * drho
    return drho, du, dh


def run(parts, n_steps, dt, alpha_rho, alpha_u=1.0, beta_u=2.0):
    """Leapfrog 18a-e for n_steps; returns the final x, rho, u."""
    x, rho_h, u_h, h_h = parts.x.copy(), parts.rho.copy(), parts.u.copy(), parts.h.copy()
    drho = du = dh = None
    for k in range(n_steps):
        if k == 0:
            rho, u, h, kick = rho_h, u_h, h_h, 0.5 * dt
        else:
            rho, u, h, kick = rho_h + 0.5 * dt * drho, u_h + 0.5 * dt * du, h_h + 0.5 * dt * dh, dt
        drho, du, dh = rates(x, rho, u, h, parts.m, parts.rho0, parts.c, alpha_rho, alpha_u, beta_u)
        rho_h = rho_h + kick * drho
        u_h = u_h + kick * du
        h_h = h_h + kick * dh
        x = x + dt * u_h
    return x, rho_h + 0.5 * dt * drho, u_h + 0.5 * dt * du
