"""The explorer's Bokeh figures of one page (built with app.figures).

The page is built cheaply: the profiles, the gauges and the p-u plane come with
it; the side-by-side twin, the x-t diagram and the Compare figures are built
the first time they are shown (``ensure_twin``, ``ensure_xt``,
``ensure_compare``). The server writes only what changes with a configuration
(axis ranges, the p-u plane's loci, the colours) and, once, the first frame of
the page's document; every frame after that is written in the browser by the
player (app.player), into the sources that ``targets`` names. One data source
shared by the density, pressure and velocity figures and the p-u plane.
"""

import numpy as np
import panel as pn
from bokeh.models import ColumnDataSource, Legend

from solver.export import material_labels

from . import figures, pu, xt

QUANTITIES = ("rho", "p", "u")
#: a main-area figure's cell: grows with the page, two per row from ~2 x 430 px
#: the gauges of the explorer's cases: one per target layer (app.bodies.BODIES)
GAUGES = ("A", "B", "C")

CELL_CSS = ":host { flex: 1 1 430px; width: auto !important; }"


def cell(obj=None, **kw):
    """A Bokeh pane as a cell of the main area's responsive rows."""
    return pn.pane.Bokeh(obj, sizing_mode="stretch_width", min_width=280, margin=(0, 4), stylesheets=[CELL_CSS],
                         **kw)


class Figures:
    """Profiles (rho, p, u; linked x axes), gauges with playhead, the p-u plane; on
    demand the side-by-side twin pressure figure, the x-t diagram and the compare view."""

    def __init__(self, cfg, ranges, show_reference, side_by_side, compare_labels=()):
        self.n_interfaces = len(cfg.bodies) - 1
        self.particles = ColumnDataSource(figures.empty_columns())
        self.ref_profile = ColumnDataSource({k: np.zeros(0) for k in ("x", "ref_rho", "ref_p", "ref_u")})
        self.figures, self.ref_renderers, self.interfaces = {}, [], []
        for q in QUANTITIES:
            x_range = self.figures["rho"].x_range if self.figures else None
            self.figures[q], ref, lines = figures.profile_figure(q, ranges, self.particles, self.n_interfaces,
                                                                 self.ref_profile, x_range=x_range)
            self.ref_renderers.append(ref)
            self.interfaces.append(lines)
        # a line per gauge the explorer's cases can have (one per target layer), shown per case
        self._gauges_shown = set(cfg.gauge_names)
        names = GAUGES if len(cfg.gauge_names) <= len(GAUGES) else cfg.gauge_names
        self.ref_gauges = ColumnDataSource({"t": np.zeros(0), **{"ref_" + g: np.zeros(0) for g in names}})
        self.gauge_figure, self.gauges, refs, self.playhead = figures.gauge_figure(names, ranges, self.ref_gauges)
        self.ref_renderers += refs
        self.rear_marks = self.gauge_figure.select_one({"name": "rear_marks"})
        self.pu_figure, self._pu_lines, self._pu_points = pu.pu_figure(self.particles, height=245)
        self.pu_figure.sizing_mode = "stretch_width"

        self._ranges = ranges
        self._reference_visible = bool(show_reference)
        self._reference_set = None  # what set_reference_visible last applied
        self.twin_figure = None
        # in its own cell (app.page.twin_cell): not a flex item itself
        self.twin_pane = pn.pane.Bokeh(None, visible=False, sizing_mode="stretch_width", margin=(0, 4),
                                       css_classes=["sph1d-twin"])
        self.xt = xt.XT()
        self._compare_labels = list(compare_labels)
        self.compare_data = {}
        self.compare_figures, self._compare_curves = [], []
        self.compare_panes = [cell(css_classes=[f"sph1d-compare-{g}"]) for g in "ABC"]
        self.on_targets = None  # called when a figure built later adds targets (the twin)
        self.set_twin_visible(side_by_side)
        self.set_reference_visible(show_reference)
        self.set_ranges(ranges)

    def targets(self):
        """The ids of the models the player writes (app/js/player.js)."""
        ids = {"particles": self.particles.id, "ref_profile": self.ref_profile.id, "gauges": self.gauges.id,
               "ref_gauges": self.ref_gauges.id, "playhead": self.playhead.id,
               "interfaces": [[src.id, fig.y_range.id] for src, fig in zip(self.interfaces, self.figures.values())]}
        if self.twin_figure is not None:
            ids.update(twin_particles=self.twin_particles.id,
                       twin_interfaces=[[self._twin_interfaces.id, self.twin_figure.y_range.id]])
        return ids

    # ----- built on demand ------------------------------------------------------
    def ensure_twin(self):
        """The side-by-side pressure figure, built the first time it is shown."""
        if self.twin_figure is not None:
            return self.twin_figure
        self.twin_particles = ColumnDataSource(figures.empty_columns())
        self.twin_figure, ref, self._twin_interfaces = figures.profile_figure(
            "p", self._ranges, self.twin_particles, self.n_interfaces, self.ref_profile)
        self.ref_renderers.append(ref)
        self.twin_pane.object = self.twin_figure
        self.set_reference_visible(self._reference_visible, again=True)
        self._set_twin_ranges(self._ranges)
        if self.on_targets is not None:
            self.on_targets()
        return self.twin_figure

    def ensure_compare(self):
        """The three compare figures, built when the Compare tab is first opened."""
        if not self.compare_figures:
            for g, pane in zip("ABC", self.compare_panes):
                fig, curves = figures.compare_figure(self._compare_labels, g)
                self.compare_figures.append(fig)
                self._compare_curves.append(curves)
                pane.object = fig
            data, self.compare_data = self.compare_data, {}
            self.show_compare(data)
        return self.compare_figures

    # ----- per configuration ----------------------------------------------------
    def set_ranges(self, ranges):
        """A configuration's fixed axis ranges (Bokeh sends only those that change)."""
        self._ranges = ranges
        for q, fig in self.figures.items():
            fig.y_range.start, fig.y_range.end = ranges[q]
        self.figures["rho"].x_range.start, self.figures["rho"].x_range.end = ranges["x"]
        self.gauge_figure.x_range.start, self.gauge_figure.x_range.end = ranges["t"]
        self.gauge_figure.y_range.start, self.gauge_figure.y_range.end = ranges["u"]
        if self.twin_figure is not None:
            self._set_twin_ranges(ranges)

    def _set_twin_ranges(self, ranges):
        self.twin_figure.x_range.start, self.twin_figure.x_range.end = ranges["x"]
        self.twin_figure.y_range.start, self.twin_figure.y_range.end = ranges["p"]

    def show_rear_marks(self, readouts):
        """The marks of the rear face's trace of the run on show (none while it computes); a
        label closer than 4% of the time axis to the one before it goes above its mark."""
        marks = readouts.rear_marks if readouts is not None else ()
        near = 0.04 * (self._ranges["t"][1] - self._ranges["t"][0])
        dy = [6 if k and m[1] - marks[k - 1][1] < near else -14 for k, m in enumerate(marks)]
        dx = [-44 if m[1] > self._ranges["t"][1] - 2 * near else 4 for m in marks]  # not past the right edge
        data = {"t": [m[1] for m in marks], "u": [m[2] for m in marks], "label": [m[0] for m in marks],
                "dx": dx, "dy": dy}
        if data != dict(self.rear_marks.data):  # (no change, no message to the page)
            self.rear_marks.data = data

    def show_config(self, cfg, colors, ranges):
        """The p-u plane's loci and match points, the axes, and the gauges of a configuration."""
        labels = list(material_labels(cfg, range(len(cfg.bodies))))
        pu.show_config(self.pu_figure, self._pu_lines, self._pu_points, cfg, colors, labels, ranges)
        self.set_ranges(ranges)
        self._gauges_shown = set(cfg.gauge_names)
        self._show_gauge_items()

    def _show_gauge_items(self):
        """The gauge figure's lines and legend entries of the gauges the case has (its
        references only while the reference is shown)."""
        refs = set(self.ref_renderers)
        for legend in self.gauge_figure.above:
            if isinstance(legend, Legend):
                for item in legend.items:
                    label = item.label.value
                    name = label.split()[-1] if label.startswith(("gauge ", "reference ")) else None
                    shown = name is None or name in self._gauges_shown
                    if any(r in refs for r in item.renderers):
                        shown = shown and self._reference_visible
                    item.visible = shown
                    for r in item.renderers:
                        r.visible = shown

    def show_frame(self, frame, labels, colors, layers, counts):
        """A frame in the page's document (its first frame, drawn before the player runs)."""
        self.particles.data = figures.profile_columns(frame, labels, colors, layers)
        x = figures.interface_positions(frame, counts)
        for src, fig in zip(self.interfaces, self.figures.values()):
            src.data = figures.interface_columns(x, (fig.y_range.start, fig.y_range.end))

    # ----- reference, x-t, compare ----------------------------------------------
    def set_twin_visible(self, visible):
        """The pane's own flag does not hide a Bokeh figure: set the figure's too. (The
        pane's flag first: set after the pane's object, Panel 1.9 reverts it.)"""
        self.twin_pane.visible = bool(visible)
        if visible:
            self.ensure_twin()
        if self.twin_figure is not None:
            self.twin_figure.visible = bool(visible)

    def set_reference_visible(self, visible, again=False):
        """The reference curves and their legend entries: a legend shows only what is drawn
        (nothing to do if that is so already, unless ``again``: a figure was added)."""
        if self._reference_set == bool(visible) and not again:
            return
        self._reference_visible = self._reference_set = bool(visible)
        for r in self.ref_renderers:
            r.visible = visible
        figs = [*self.figures.values(), self.gauge_figure] + ([self.twin_figure] if self.twin_figure else [])
        refs = set(self.ref_renderers)
        for fig in figs:
            for legend in fig.center + fig.above:  # where add_layout puts a legend (select() walks every model)
                if isinstance(legend, Legend):
                    for item in legend.items:
                        if any(r in refs for r in item.renderers):
                            item.visible = visible
                    legend.visible = any(item.visible for item in legend.items)
        self._show_gauge_items()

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
