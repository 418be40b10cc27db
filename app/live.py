"""The explorer's Bokeh figures of one page (built with app.plots); a tick then
writes only their data sources and ranges.

The page is built cheaply: the profiles, the gauges and the p-u plane come with
it; the side-by-side twin, the x-t diagram and the compare figures are built
the first time they are shown (``ensure_twin``, ``ensure_xt``,
``ensure_compare``), and what they should show meanwhile is kept and written
then. One data source shared by the density, pressure and velocity figures
(and the p-u plane) makes one message per frame instead of three.
"""

import numpy as np
import panel as pn
from bokeh.models import ColumnDataSource, Legend

from solver.export import material_labels

from . import plots, pu

QUANTITIES = ("rho", "p", "u")
_EMPTY_SEGMENTS = ("x0", "x1", "y0", "y1")
#: a main-area figure's cell: grows with the page, two per row from ~2 x 430 px
CELL_CSS = ":host { flex: 1 1 430px; width: auto !important; }"


def _clear(source):
    source.data = {k: np.zeros(0) for k in source.data}


def cell(obj=None, **kw):
    """A Bokeh pane as a cell of the main area's responsive rows."""
    return pn.pane.Bokeh(obj, sizing_mode="stretch_width", min_width=280, margin=(0, 4), stylesheets=[CELL_CSS],
                         **kw)


class LiveFigures:
    """Profiles (rho, p, u; linked x axes), gauges with playhead, the p-u plane; on
    demand the side-by-side twin pressure figure, the x-t diagram and the compare view."""

    def __init__(self, cfg, ranges, show_reference, side_by_side, compare_labels=()):
        self.particles = ColumnDataSource(plots.empty_columns())
        self._profile_of = {}  # id(source) -> the (labels, colors) its string columns hold
        self.interfaces = ColumnDataSource({k: np.zeros(0) for k in _EMPTY_SEGMENTS})
        self.ref_profile = ColumnDataSource({k: np.zeros(0) for k in ("x", "ref_rho", "ref_p", "ref_u")})
        self.figures, self.ref_renderers = {}, []
        for q in QUANTITIES:
            x_range = self.figures["rho"].x_range if self.figures else None
            self.figures[q], ref = plots.profile_figure(q, ranges, self.particles, self.interfaces,
                                                        self.ref_profile, x_range=x_range)
            self.ref_renderers.append(ref)
        self.ref_gauges = ColumnDataSource({"t": np.zeros(0), **{"ref_" + g: np.zeros(0) for g in cfg.gauge_names}})
        self.gauge_figure, self.gauge_sources, refs, self.playhead = plots.gauge_figure(
            cfg.gauge_names, ranges, self.ref_gauges)
        self.ref_renderers += refs
        self.pu_figure, self._pu_lines, self._pu_points = pu.pu_figure(self.particles, height=360)
        self.pu_figure.sizing_mode = "stretch_width"

        self._ranges = ranges
        self._n_interfaces = len(cfg.bodies) - 1
        self._reference_visible = bool(show_reference)
        self.twin_figure = None
        self.twin_pane = cell(visible=False, css_classes=["sph1d-twin"])
        self.xt_figure = None
        self.xt_pane = cell(css_classes=["sph1d-xt"])
        self._xt_pending = None
        self._compare_labels = list(compare_labels)
        self.compare_data = {}
        self.compare_figures, self._compare_curves = [], []
        self.compare_panes = [cell(css_classes=[f"sph1d-compare-{g}"]) for g in "ABC"]
        self.set_twin_visible(side_by_side)
        self.set_reference_visible(show_reference)
        self.reset(ranges)

    # ----- built on demand ------------------------------------------------------
    def ensure_twin(self):
        """The side-by-side pressure figure, built the first time it is shown."""
        if self.twin_figure is not None:
            return self.twin_figure
        self.twin_particles = ColumnDataSource(plots.empty_columns())
        self.twin_interfaces = ColumnDataSource({k: np.zeros(0) for k in _EMPTY_SEGMENTS})
        self.twin_figure, ref = plots.profile_figure("p", self._ranges, self.twin_particles, self.twin_interfaces,
                                                     self.ref_profile, height=360)
        self.ref_renderers.append(ref)
        self.twin_pane.object = self.twin_figure
        self.set_reference_visible(self._reference_visible)
        self._reset_twin(self._ranges)
        return self.twin_figure

    def ensure_xt(self):
        """The x-t diagram, built when its tab is first opened (with the finished run, if any)."""
        if self.xt_figure is None:
            self.xt_figure, self._xt_points, self._xt_paths, self._xt_mapper = plots.xt_figure(
                self._n_interfaces, self._ranges)
            self.xt_pane.object = self.xt_figure
            if self._xt_pending is not None:
                self._write_xt(*self._xt_pending)
        return self.xt_figure

    def ensure_compare(self):
        """The three compare figures, built when the Compare tab is first opened."""
        if not self.compare_figures:
            for g, pane in zip("ABC", self.compare_panes):
                fig, curves = plots.compare_figure(self._compare_labels, g)
                self.compare_figures.append(fig)
                self._compare_curves.append(curves)
                pane.object = fig
            data, self.compare_data = self.compare_data, {}
            self.show_compare(data)
        return self.compare_figures

    # ----- per run ------------------------------------------------------------
    def reset(self, ranges):
        """A new run: its ranges, and nothing of the previous one left on screen."""
        self._ranges = ranges
        for q, fig in self.figures.items():
            fig.y_range.start, fig.y_range.end = ranges[q]
        self.figures["rho"].x_range.start, self.figures["rho"].x_range.end = ranges["x"]
        self.gauge_figure.x_range.start, self.gauge_figure.x_range.end = ranges["t"]
        self.gauge_figure.y_range.start, self.gauge_figure.y_range.end = ranges["u"]
        for g, src in self.gauge_sources.items():
            src.data = {"t": np.zeros(0), g: np.zeros(0)}
        for src in (self.ref_profile, self.ref_gauges):
            _clear(src)
        self.playhead.location = 0.0
        self._xt_pending = None
        if self.twin_figure is not None:
            self._reset_twin(ranges)

    def _reset_twin(self, ranges):
        self.twin_figure.x_range.start, self.twin_figure.x_range.end = ranges["x"]
        self.twin_figure.y_range.start, self.twin_figure.y_range.end = ranges["p"]
        _clear(self.twin_interfaces)
        self.twin_particles.data = plots.empty_columns()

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
        self.ensure_twin()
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
        """The pane's own flag does not hide a Bokeh figure: set the figure's too. (The
        pane's flag first: set after the pane's object, Panel 1.9 reverts it.)"""
        self.twin_pane.visible = bool(visible)
        if visible:
            self.ensure_twin()
        if self.twin_figure is not None:
            self.twin_figure.visible = bool(visible)

    def set_reference_visible(self, visible):
        """The reference curves and their legend entries: a legend shows only what is drawn."""
        self._reference_visible = bool(visible)
        for r in self.ref_renderers:
            r.visible = visible
        figs = [*self.figures.values(), self.gauge_figure] + ([self.twin_figure] if self.twin_figure else [])
        refs = set(self.ref_renderers)
        for fig in figs:
            for legend in fig.center:  # where add_layout puts a legend (select() walks every model)
                if isinstance(legend, Legend):
                    for item in legend.items:
                        if any(r in refs for r in item.renderers):
                            item.visible = visible
                    legend.visible = any(item.visible for item in legend.items)

    def set_reference_gauges(self, ref):
        self.ref_gauges.data = {"t": ref.t, **{"ref_" + g: ref.gauge(g) for g in ref.gauge_names}}

    def show_reference_profile(self, ref, t):
        x, rho, p, u = ref.profile_at(t)
        self.ref_profile.data = {"x": x, "ref_rho": rho, "ref_p": p, "ref_u": u}

    def show_xt(self, rec, ranges):
        """The finished run into the x-t diagram, now if it is built, else when it is."""
        self._xt_pending = (rec, ranges)
        if self.xt_figure is not None:
            self._write_xt(rec, ranges)

    def _write_xt(self, rec, ranges):
        fig = self.xt_figure
        (x, t, p), times, paths = plots.xt_columns(rec.frames, rec.config.body_counts())
        self._xt_points.data = {"x": x, "t": t, "p": p}
        for k, src in enumerate(self._xt_paths):
            src.data = {"x": paths[k], "t": times} if k < len(paths) else {"x": np.zeros(0), "t": np.zeros(0)}
        fig.x_range.start, fig.x_range.end = ranges["x"]
        fig.y_range.start, fig.y_range.end = ranges["t"]
        self._xt_mapper.low, self._xt_mapper.high = -max(ranges["p"]), max(ranges["p"])

    def show_compare(self, data):
        """The compare runs (label -> (t, gauges)); written into the compare figures
        once they are built, with one curve per possible case (a case not run is hidden)."""
        old, self.compare_data = self.compare_data, data
        if not self.compare_figures:
            return
        t_end = max([t[-1] for t, _ in data.values()], default=0.75)
        for k, fig in enumerate(self.compare_figures):
            fig.x_range.start, fig.x_range.end = 0.0, t_end
            column = f"u_{'ABC'[k]}"
            for label, (src, renderer, item) in self._compare_curves[k].items():
                before, now = old.get(label), data.get(label)
                if before is not None and now is not None and before[1] is now[1]:
                    continue  # unchanged: 7,500-row curves are not sent again
                t, g = data.get(label, (np.zeros(0), np.zeros((0, k + 1))))
                shown = label in data and g.shape[1] > k
                if shown or len(src.data["t"]):
                    src.data = {"t": t, column: g[:, k] if shown else np.zeros(0)}
                renderer.visible = item.visible = shown
