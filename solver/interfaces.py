"""R4 of the Riemann SPH (rates_riemann.py, docs/methods.md): the bonded interfaces.

Where two layers of different spacings meet, the pair sums of R3 at a uniform
pressure do not cancel on the particles next to the interface, and the layers' edges
settle at a spacing whose density is off: a stationary pressure blip of 7% of p* on
the test case, 12% at al|glass. ``bonded_edges`` corrects each side so that the
pressure across acts on it as that layer's own edge push. It reads the pairs' dW_ij
from the density sweep and costs a few dozen scalar operations per interface per
step. Scaling as rates.py.
"""

import math

from ._jit import jit
from .kernels import w_dw
from .pair_pressure import pair_pressure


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
                 variable_h, eta, cross, shape, du, de):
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
        p_c, u_c = pair_pressure(solver, b - 1, b, x, u, p, rho, rho0, c, ic2, sp, su)
        for side, first, step in ((left, b - 1, -1), (right, b, 1)):
            if not variable_h:
                reach = _edge_push(kind, limit, vol2[first], h[first], step, shape)
            elif reach == 0:
                reach = _edge_push(kind, limit, 1.0, eta, step, shape)
            count = 0  # the side's particles within k_max of the edge
            while count < k_max and 0 <= first + step * count < n and group[first + step * count] == side:
                count += 1
            s_sum = 0.0
            for d in range(min(count, reach)):
                s_sum += shape[d]
            sign = 1.0 if step < 0 else -1.0
            for d in range(count):
                s_i = shape[d] if d < reach else 0.0
                i = first + step * d
                corr = sign * p_c * (total * s_i / s_sum - cross[i])
                du[i] += corr
                # its work, relative to the interface's u*, heats the particle: the side's
                # corrections sum to zero, so kinetic plus internal energy is kept (R5)
                de[i] += corr * (u[i] - u_c)
