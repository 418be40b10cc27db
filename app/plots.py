"""Pure functions from solver configs, frames and results to HoloViews objects.

No session state here. The explorer renders the live figures once with
HoloViews (``render``) and then streams by writing their Bokeh data sources:
a HoloViews re-render per frame costs ~200 ms here (measured), a data
assignment ~2 ms. The compare figures, updated once per finished run, are
rendered anew each time.
Dimensions: ``x`` is shared by the three profile plots (so their x axes are
linked); ``rho``, ``p``, ``u`` are distinct, each with a fixed range per
configuration (``axis_ranges``) so the axes stay still during a run.
"""

import holoviews as hv
import holoviews.plotting.bokeh  # noqa: F401  (registers the backend for hv.render)
import numpy as np
from bokeh.document import Document
from bokeh.models import CDSView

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


def profile_columns(frame, labels, colors, layers):
    """The per-particle columns of a profile figure's data source (also read by the
    p-u plane: ``i`` and ``layer`` say which particle a point is, in which body)."""
    labels = np.asarray(labels)
    return {"x": frame.x, "rho": frame.rho, "p": frame.p, "u": frame.u, "h": frame.h,
            "material": labels, "color": np.array([colors[m] for m in labels]),
            "i": np.arange(frame.x.size), "layer": np.asarray(layers)}


def interface_segments(frame, counts):
    """Vertical segments at the current interfaces, midway between the last
    particle of one body and the first of the next; tall enough for any axis."""
    ends = np.cumsum(counts)[:-1]
    x = np.array([0.5 * (frame.x[k - 1] + frame.x[k]) for k in ends])
    return {"x0": x, "x1": x, "y0": np.full(x.size, -1e6), "y1": np.full(x.size, 1e6)}


def empty_columns():
    return {"x": np.zeros(0), "rho": np.zeros(0), "p": np.zeros(0), "u": np.zeros(0),
            "h": np.zeros(0), "material": np.zeros(0, dtype=str), "color": np.zeros(0, dtype=str),
            "i": np.zeros(0, dtype=int), "layer": np.zeros(0, dtype=str)}


def profile_element(quantity, ranges, height=230, width=640):
    """One quantity against x: particles coloured by material (a colour column:
    a categorical map needs its factors up front), interfaces as dashed segments."""
    dim = hv.Dimension(quantity, label=QUANTITIES[quantity], range=ranges[quantity])
    others = [d for d in ("rho", "p", "u", "h") if d != quantity]
    points = hv.Scatter(empty_columns(), X, [dim, "material", "color"] + others).opts(
        color="color", size=3.5, line_color=None, tools=["hover"],
        hover_tooltips=[("x", "@x{0.0000}"), (quantity, f"@{quantity}{{0.0000}}"),
                        ("material", "@material"), *[(d, f"@{d}{{0.0000}}") for d in others]])
    lines = hv.Segments(([], [], [], [])).opts(
        color="#555555", line_dash="dashed", line_width=1)
    ref = hv.Curve(([], []), X, hv.Dimension("ref_" + quantity, label=QUANTITIES[quantity]),
                   label="reference").opts(color="black", line_width=1.2, alpha=0.8)
    return hv.Overlay([points, lines, ref]).opts(
        xlim=ranges["x"], ylim=ranges[quantity], height=height, width=width,
        title=QUANTITIES[quantity])


def gauge_element(names, ranges, height=300, width=640):
    """Velocity histories u(t) at the Lagrangian gauges, and a playhead line."""
    t = hv.Dimension("t", label="t", range=ranges["t"])
    colors = [PALETTE[k % len(PALETTE)] for k in range(len(names))]
    curves = [hv.Curve(([], []), t, hv.Dimension(g, label="u", range=ranges["u"]), label=f"gauge {g}")
              .opts(line_width=2, tools=["hover"], color=col) for g, col in zip(names, colors)]
    refs = [hv.Curve(([], []), t, hv.Dimension("ref_" + g, label="u"), label=f"reference {g}")
            .opts(line_width=1.2, line_dash="dashed", color=col) for g, col in zip(names, colors)]
    playhead = hv.VLine(0.0).opts(color="#999999", line_width=1)
    return hv.Overlay(curves + refs + [playhead]).opts(
        xlim=ranges["t"], ylim=ranges["u"], height=height, width=width,
        legend_position="top_left", title="gauge velocities u(t)")


def xt_columns(frames, counts, max_points=40_000):
    """The x-t diagram's data: points (x, t, p) thinned to about ``max_points``,
    the frame times, and per body interface its x over those times."""
    if not frames:
        return (np.zeros(0),) * 3, np.zeros(0), [np.zeros(0) for _ in counts[1:]]
    n = frames[0].x.size
    step_f = max(1, int(np.ceil(len(frames) * n / max_points)))
    sub = frames[::step_f]
    x = np.concatenate([f.x for f in sub])
    t = np.concatenate([np.full(n, f.t) for f in sub])
    p = np.concatenate([f.p for f in sub])
    times = np.array([f.t for f in frames])
    paths = [np.array([0.5 * (f.x[k - 1] + f.x[k]) for f in frames]) for k in np.cumsum(counts)[:-1]]
    return (x, t, p), times, paths


def xt_element(frames, counts, ranges, max_points=40_000, height=320, width=640):
    """Pressure over space and time (one point per particle per frame, thinned to
    about ``max_points``), with the body interfaces drawn as particle paths."""
    t_dim = hv.Dimension("t", label="t", range=ranges["t"])
    p_dim = hv.Dimension("p", label="pressure p")
    (x, t, p), times, paths = xt_columns(frames, counts, max_points)
    points = hv.Points((x, t, p), [X, t_dim], [p_dim]).opts(
        color="p", cmap="coolwarm", clim=(-max(ranges["p"]), max(ranges["p"])), colorbar=True,
        size=2, marker="square", line_color=None, tools=["hover"])
    lines = [hv.Curve((xs, times), X, t_dim).opts(color="black", line_width=1.5) for xs in paths]
    return hv.Overlay([points] + lines).opts(
        xlim=ranges["x"], ylim=ranges["t"], height=height, width=width,
        title="x-t diagram: pressure, interfaces as particle paths", show_legend=False)


def render(element):
    """The Bokeh figure HoloViews builds for ``element``.

    The HoloViews plot is moved to a private Document: left on the session's
    document, its session-destroyed hook removes itself while Bokeh iterates
    those hooks ("Set changed size during iteration" at ``panel serve --warm``)."""
    plot = hv.renderer("bokeh").get_plot(element)
    plot.document = Document()  # unregisters the hook from the session's document
    # HoloViews picks WebGL; for a few thousand points canvas is as fast on a
    # GPU and ~20x faster where WebGL falls back to software (headless, VMs)
    plot.state.output_backend = "canvas"
    return plot.state


def source_with(fig, column):
    """The data source of the renderer of ``fig`` whose data has ``column``."""
    for r in fig.renderers:
        if column in getattr(r, "data_source", {}).data:
            return r.data_source
    raise KeyError(column)


def share_source(fig, column, source):
    """Point the renderer of ``fig`` that draws ``column`` at ``source``; returns the renderer.

    Renderers already on ``source`` are skipped: ``source`` may hold several curves'
    columns (the reference gauges), and the first one pointed at it would match them
    all (the reference at gauges B and C was never drawn)."""
    for r in fig.renderers:
        if getattr(r, "data_source", None) is source:
            continue
        if column in getattr(r, "data_source", {}).data:
            r.data_source = source
            r.view = CDSView()
            return r
    raise KeyError(column)


def legend_html(colors):
    """The material colour key (HTML), shown above the profiles."""
    items = "".join(f'<span style="margin-right:14px"><span style="display:inline-block;width:11px;'
                    f'height:11px;background:{c};margin-right:4px"></span>{m}</span>'
                    for m, c in colors.items())
    return f'<div class="sph1d-legend" style="font-size:13px">{items}</div>'


def compare_plot(curves, gauge, t_end, u_range, height=230, width=640):
    """Gauge ``gauge`` of several runs (label -> (t, u)), as in the paper's Figs. 6-8."""
    items = [hv.Curve((t, u), hv.Dimension("t", range=(0, t_end)),
                      hv.Dimension("u_" + gauge, label="u"), label=label).opts(line_width=2)
             for label, (t, u) in curves.items()]
    if not items:
        items = [hv.Curve(([], []), "t", hv.Dimension("u_" + gauge, label="u"))]
    return hv.Overlay(items).opts(title=f"velocity at gauge {gauge}", xlim=(0, t_end), ylim=u_range,
                                  height=height, width=width, legend_position="top_left",
                                  tools=["hover"], framewise=False)
