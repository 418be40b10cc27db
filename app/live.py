"""The explorer's Bokeh figures: built once with HoloViews (app.plots), then only
their data sources and ranges are written, from the session's tick.

A HoloViews re-render per frame costs ~200 ms here, a data write ~2 ms
(measured); one data source shared by the density, pressure and velocity
figures makes one message per frame instead of three.
"""

import numpy as np
import panel as pn
from bokeh.models import ColumnDataSource, Legend, LinearColorMapper, Span

from solver.export import material_labels

from . import plots, pu

QUANTITIES = ("rho", "p", "u")
_EMPTY_SEGMENTS = ("x0", "x1", "y0", "y1")


def _clear(source):
    source.data = {k: np.zeros(0) for k in source.data}


class LiveFigures:
    """Profiles (rho, p, u; linked x axes), gauges with playhead, the side-by-side
    twin pressure figure, the reference overlays, the x-t diagram and the compare view."""

    def __init__(self, cfg, ranges, show_reference, side_by_side, compare_labels=()):
        self.figures = {q: plots.render(plots.profile_element(q, ranges)) for q in QUANTITIES}
        for q in ("p", "u"):
            self.figures[q].x_range = self.figures["rho"].x_range
        self.particles = ColumnDataSource(plots.empty_columns())
        self._profile_of = {}  # id(source) -> the (labels, colors) its string columns hold
        self.interfaces = ColumnDataSource({k: [] for k in _EMPTY_SEGMENTS})
        self.ref_profile = ColumnDataSource({"x": [], "ref_rho": [], "ref_p": [], "ref_u": []})
        self.ref_renderers = []
        for q, fig in self.figures.items():
            plots.share_source(fig, "color", self.particles)
            plots.share_source(fig, "x0", self.interfaces)
            self.ref_renderers.append(plots.share_source(fig, "ref_" + q, self.ref_profile))

        self.gauge_figure = plots.render(plots.gauge_element(cfg.gauge_names, ranges))
        self.gauge_sources = {g: plots.source_with(self.gauge_figure, g) for g in cfg.gauge_names}
        self.ref_gauges = ColumnDataSource({"t": [], **{"ref_" + g: [] for g in cfg.gauge_names}})
        self.ref_renderers += [plots.share_source(self.gauge_figure, "ref_" + g, self.ref_gauges)
                               for g in cfg.gauge_names]
        self.playhead = self.gauge_figure.select_one({"type": Span})

        self.twin_figure = plots.render(plots.profile_element("p", ranges))
        self.twin_particles = ColumnDataSource(plots.empty_columns())
        self.twin_interfaces = ColumnDataSource({k: [] for k in _EMPTY_SEGMENTS})
        plots.share_source(self.twin_figure, "color", self.twin_particles)
        plots.share_source(self.twin_figure, "x0", self.twin_interfaces)
        self.ref_renderers.append(plots.share_source(self.twin_figure, "ref_p", self.ref_profile))
        self.twin_pane = pn.pane.Bokeh(self.twin_figure, css_classes=["sph1d-twin"])
        self.set_twin_visible(side_by_side)

        xt = plots.render(plots.xt_element([], cfg.body_counts(), ranges))
        self._xt_points = plots.source_with(xt, "p")
        self._xt_paths = [r.data_source for r in xt.renderers if r.data_source is not self._xt_points]
        self.xt_pane = pn.pane.Bokeh(xt, css_classes=["sph1d-xt"])
        self.pu_figure, self._pu_lines, self._pu_points = pu.pu_figure(self.particles)
        self.pu_pane = pn.pane.Bokeh(self.pu_figure, css_classes=["sph1d-pu-pane"])
        self.compare_data = {}
        self.compare_figures, self._compare_curves = [], []
        for g in "ABC":
            fig = plots.render(plots.compare_plot({lab: ([], []) for lab in compare_labels}, g, 0.75, (-0.6, 0.6)))
            legend = fig.select_one({"type": Legend})
            items = {item.label["value"]: item for item in legend.items}
            self._compare_curves.append({lab: (items[lab].renderers[0].data_source, items[lab].renderers[0],
                                               items[lab]) for lab in compare_labels})
            self.compare_figures.append(fig)
        self.compare_panes = [pn.pane.Bokeh(f, css_classes=[f"sph1d-compare-{g}"])
                              for f, g in zip(self.compare_figures, "ABC")]
        self.show_compare({})
        self.set_reference_visible(show_reference)
        self.reset(ranges)

    # ----- per run ------------------------------------------------------------
    def reset(self, ranges):
        """A new run: its ranges, and nothing of the previous one left on screen."""
        for q, fig in self.figures.items():
            fig.y_range.start, fig.y_range.end = ranges[q]
        self.figures["rho"].x_range.start, self.figures["rho"].x_range.end = ranges["x"]
        self.gauge_figure.x_range.start, self.gauge_figure.x_range.end = ranges["t"]
        self.gauge_figure.y_range.start, self.gauge_figure.y_range.end = ranges["u"]
        self.twin_figure.x_range.start, self.twin_figure.x_range.end = ranges["x"]
        self.twin_figure.y_range.start, self.twin_figure.y_range.end = ranges["p"]
        for g, src in self.gauge_sources.items():
            src.data = {"t": np.zeros(0), g: np.zeros(0)}
        for src in (self.ref_profile, self.ref_gauges, self.twin_interfaces):
            _clear(src)
        self.twin_particles.data = plots.empty_columns()
        self.playhead.location = 0.0

    def stream_gauges(self, names, t, u):
        """Append gauge samples: only the new rows travel to the browser."""
        for k, g in enumerate(names):
            self.gauge_sources[g].stream({"t": t, g: u[:, k]})

    def show_config(self, cfg, colors, ranges):
        """The p-u plane's loci and match points for a new configuration."""
        labels = list(material_labels(cfg, range(len(cfg.bodies))))
        pu.show_config(self.pu_figure, self._pu_lines, self._pu_points, cfg, colors, labels, ranges)

    def show(self, frame, labels, colors, counts, layers):
        self._write_profile(self.particles, frame, labels, colors, layers)
        self.interfaces.data = plots.interface_segments(frame, counts)
        self.playhead.location = frame.t

    def show_twin(self, frame, labels, colors, counts, layers):
        self._write_profile(self.twin_particles, frame, labels, colors, layers)
        self.twin_interfaces.data = plots.interface_segments(frame, counts)

    def _write_profile(self, source, frame, labels, colors, layers):
        """A frame into a profile source. Within a run only the numbers change: the
        material and colour columns (strings, sent as JSON lists, not as binary
        arrays) go with the run's first frame and are then left as they are."""
        written = self._profile_of.get(id(source))
        if written is not None and written[0] is labels and written[1] is colors \
                and len(source.data["x"]) == len(frame.x):
            source.data.update(x=frame.x, rho=frame.rho, p=frame.p, u=frame.u, h=frame.h)
        else:
            source.data = plots.profile_columns(frame, labels, colors, layers)
            self._profile_of[id(source)] = (labels, colors)  # held: their ids stay theirs

    # ----- reference, x-t, compare ----------------------------------------------
    def set_twin_visible(self, visible):
        """The pane's own flag does not hide a Bokeh figure: set the figure's too."""
        self.twin_pane.visible = self.twin_figure.visible = bool(visible)

    def set_reference_visible(self, visible):
        """The reference curves and their legend entries: a legend shows only what is drawn."""
        for r in self.ref_renderers:
            r.visible = visible
        for fig in [*self.figures.values(), self.gauge_figure, self.twin_figure]:
            for legend in fig.select({"type": Legend}):
                for item in legend.items:
                    if any(r in self.ref_renderers for r in item.renderers):
                        item.visible = visible
                legend.visible = any(item.visible for item in legend.items)

    def set_reference_gauges(self, ref):
        self.ref_gauges.data = {"t": ref.t, **{"ref_" + g: ref.gauge(g) for g in ref.gauge_names}}

    def show_reference_profile(self, ref, t):
        x, rho, p, u = ref.profile_at(t)
        self.ref_profile.data = {"x": x, "ref_rho": rho, "ref_p": p, "ref_u": u}

    def show_xt(self, rec, ranges):
        """Write the finished run into the x-t figure (rendered once: a HoloViews
        re-render blocks the server for ~0.2 s, every session waiting on it)."""
        fig = self.xt_pane.object
        (x, t, p), times, paths = plots.xt_columns(rec.frames, rec.config.body_counts())
        # HoloViews keeps a copy of p as the colour column
        self._xt_points.data = {**{k: p for k in self._xt_points.data}, "x": x, "t": t}
        for src, xs in zip(self._xt_paths, paths):
            src.data = {"x": xs, "t": times}
        fig.x_range.start, fig.x_range.end = ranges["x"]
        fig.y_range.start, fig.y_range.end = ranges["t"]
        mapper = fig.select_one({"type": LinearColorMapper})
        mapper.low, mapper.high = -max(ranges["p"]), max(ranges["p"])

    def show_compare(self, data):
        """Write the compare runs (label -> (t, gauges)) into the compare figures,
        made once with one curve per possible case; a case not run is hidden."""
        old, self.compare_data = self.compare_data, data
        t_end = max([t[-1] for t, _ in data.values()], default=0.75)
        for k, fig in enumerate(self.compare_figures):
            fig.x_range.start, fig.x_range.end = 0.0, t_end
            for label, (src, renderer, item) in self._compare_curves[k].items():
                before, now = old.get(label), data.get(label)
                if before is not None and now is not None and before[1] is now[1]:
                    continue  # unchanged: 7,500-row curves are not sent again
                t, g = data.get(label, (np.zeros(0), np.zeros((0, k + 1))))
                shown = label in data and g.shape[1] > k
                if shown or len(src.data["t"]):
                    src.data = {**src.data, "t": t, f"u_{'ABC'[k]}": g[:, k] if shown else np.zeros(0)}
                renderer.visible = item.visible = shown
