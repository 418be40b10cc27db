"""Pure functions from solver configs, frames and results to HoloViews objects.

No session state here: the explorer feeds these through Pipe/Buffer streams.
Dimensions: ``x`` is shared by the three profile plots (so their x axes are
linked); ``rho``, ``p``, ``u`` are distinct, each with a fixed range per
configuration (``axis_ranges``) so the axes stay still during a run.
"""

import holoviews as hv
import numpy as np

from solver.exact import impact_state
from solver.export import material_labels

PALETTE = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf")
QUANTITIES = {"rho": "density ρ", "p": "pressure p", "u": "velocity u"}
X = hv.Dimension("x", label="x (units of L)")


def material_colors(config):
    """One colour per material name, in order of first appearance (projectile first)."""
    colors = {}
    for name in material_labels(config, range(len(config.bodies))):
        colors.setdefault(name, PALETTE[len(colors) % len(PALETTE)])
    return colors


def axis_ranges(config):
    """Fixed plot ranges for x, rho, p, u, t, from the exact impact pressure p*.

    A wave entering a stiffer layer can up to double p*, reflections from the
    free ends put the material in tension; the margins cover both."""
    p_star = impact_state(config).p
    p_lo, p_hi = -0.6 * p_star, 2.2 * p_star
    bodies = config.bodies
    rho_lo = min(min(b.rho0 + p_lo * b.ca for b in bodies), min(b.rho0 for b in bodies) * 0.8)
    rho_hi = max(b.rho0 + p_hi * b.ca for b in bodies)
    v = (config.projectile_velocity, config.target_velocity)
    u_lo, u_hi = min(v) - 0.15 * abs(v[0] - v[1]), max(v) + 0.15 * abs(v[0] - v[1])
    edges = config.interfaces()
    return {"x": (edges[0] - 0.05, edges[-1] + 0.05),
            "rho": (max(0.0, rho_lo), rho_hi), "p": (p_lo, p_hi), "u": (u_lo, u_hi),
            "t": (0.0, config.t_end)}


def profile_data(frame, labels, counts, colors):
    """Columns for the profile plots, plus the current interface positions
    (midway between the last particle of one body and the first of the next)."""
    ends = np.cumsum(counts)[:-1]
    interfaces = [0.5 * (frame.x[k - 1] + frame.x[k]) for k in ends]
    labels = np.asarray(labels)
    return {"x": frame.x, "rho": frame.rho, "p": frame.p, "u": frame.u, "h": frame.h,
            "material": labels, "color": np.array([colors[m] for m in labels]),
            "t": frame.t, "interfaces": interfaces}


def empty_profile():
    return {"x": np.zeros(0), "rho": np.zeros(0), "p": np.zeros(0), "u": np.zeros(0),
            "h": np.zeros(0), "material": np.zeros(0, dtype=str), "color": np.zeros(0, dtype=str),
            "t": 0.0, "interfaces": []}


def profile_plot(data, quantity, ranges, height=230, width=640):
    """Particles of one quantity against x, coloured by material, interfaces dashed.

    Colours come as a column (one per particle) rather than a categorical
    colour map: a map needs its factors up front and breaks on empty data."""
    table = {k: data[k] for k in ("x", "rho", "p", "u", "h", "material", "color")}
    dim = hv.Dimension(quantity, label=QUANTITIES[quantity], range=ranges[quantity])
    others = [d for d in ("rho", "p", "u", "h") if d != quantity]
    points = hv.Scatter(table, X, [dim, "material", "color"] + others).opts(
        color="color", size=3.5, line_color=None, tools=["hover"],
        hover_tooltips=[("x", "@x{0.0000}"), (quantity, f"@{quantity}{{0.0000}}"), ("material", "@material"),
                        *[(d, f"@{d}{{0.0000}}") for d in others]],
        xlim=ranges["x"], ylim=ranges[quantity], height=height, width=width,
        title=f"{QUANTITIES[quantity]}   t = {data['t']:.4f}", framewise=True)
    lines = [hv.VLine(x).opts(color="#555555", line_dash="dashed", line_width=1)
             for x in data["interfaces"]]
    return hv.Overlay([points] + lines)


def legend_html(colors):
    """The material colour key (HTML), shown above the profiles."""
    items = "".join(f'<span style="margin-right:14px"><span style="display:inline-block;width:11px;'
                    f'height:11px;background:{c};margin-right:4px"></span>{m}</span>'
                    for m, c in colors.items())
    return f'<div class="sph1d-legend" style="font-size:13px">{items}</div>'


def gauge_plot(data, names, ranges, height=300, width=640):
    """Velocity histories u(t) at the Lagrangian gauges (one curve each)."""
    curves = [hv.Curve(data, hv.Dimension("t", label="t", range=ranges["t"]),
                       hv.Dimension(g, label="u", range=ranges["u"]), label=f"gauge {g}")
              .opts(line_width=2) for g in names]
    return hv.Overlay(curves).opts(xlim=ranges["t"], ylim=ranges["u"], height=height, width=width,
                                   legend_position="bottom_right", title="gauge velocities u(t)",
                                   tools=["hover"], framewise=True)


def cursor(t):
    """The playhead on the gauge plot."""
    return hv.VLine(t).opts(color="#999999", line_width=1)


def compare_plot(curves, gauge, t_end, u_range, height=230, width=640):
    """Gauge ``gauge`` of several runs (label -> (t, u)), as in the paper's Figs. 6-8."""
    items = [hv.Curve((t, u), hv.Dimension("t", range=(0, t_end)),
                      hv.Dimension("u_" + gauge, label="u"), label=label).opts(line_width=2)
             for label, (t, u) in curves.items()]
    if not items:
        items = [hv.Curve(([], []), "t", hv.Dimension("u_" + gauge, label="u"))]
    return hv.Overlay(items).opts(title=f"velocity at gauge {gauge}", xlim=(0, t_end), ylim=u_range,
                                  height=height, width=width, legend_position="bottom_right",
                                  tools=["hover"], framewise=False)
