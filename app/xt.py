"""The x-t diagram: pressure at every particle and every output frame of a run, as
one image (Datashader, through HoloViews), with the body interfaces as paths.

Data outnumber pixels here (301 frames x 440 particles, 132,000 values, for a
plot ~600 x 340 px), so the server aggregates them to pixels and sends the image,
not the points. The run is a curvilinear QuadMesh (``quads``: a quad around each
particle at each frame) that Datashader rasterises, so a pixel takes the mean
pressure of the quads it covers, with no gaps between frames or particles, and
zooming in (the range streams of HoloViews' ``rasterize``) re-aggregates at the
new resolution.

HoloViews and Datashader are imported when the tab is first opened (or at a
server's warm-up, app/explorer.py), so a page's first build does not pay for them.
"""

import numpy as np
import panel as pn

from .figures import COOLWARM, X_LABEL

TITLE = "x-t diagram: pressure, interfaces as particle paths"
HEIGHT = 340


def quads(frames):
    """(X, T, P) of a run, each (frames, particles): each particle's x and time at each
    frame, and its pressure. As a curvilinear QuadMesh each value fills the quad around
    its (x, t), midway to its neighbours in x and to the frames before and after."""
    x = np.stack([f.x for f in frames])
    t = np.array([f.t for f in frames])
    return x, np.broadcast_to(t[:, None], x.shape).copy(), np.stack([f.p for f in frames])


def interface_paths(frames, counts):
    """Per body interface: its x over the frames (midway between the bodies' particles)."""
    t = np.array([f.t for f in frames])
    ends = np.cumsum(counts)[:-1]
    return [(np.array([0.5 * (f.x[k - 1] + f.x[k]) for f in frames]), t) for k in ends]


def xt_plot(frames, counts, ranges):
    """The HoloViews object of the diagram (a rasterised QuadMesh and the interfaces)."""
    import holoviews as hv
    from holoviews.operation.datashader import rasterize
    X, T, P = quads(frames)
    mesh = hv.QuadMesh((X, T, P), kdims=["x", "t"], vdims=["p"])
    top = max(abs(v) for v in ranges["p"])
    image = rasterize(mesh, aggregator="mean", dynamic=True).opts(
        cmap=list(COOLWARM), clim=(-top, top), colorbar=True, clabel="p", tools=["hover"])
    paths = hv.Path([{"x": x, "t": t} for x, t in interface_paths(frames, counts)], kdims=["x", "t"]).opts(
        color="black", line_width=1.5)
    return (image * paths).opts(
        title=TITLE, xlabel=X_LABEL, ylabel="t", height=HEIGHT, responsive=True, min_width=280,
        xlim=tuple(ranges["x"]), ylim=tuple(ranges["t"]), active_tools=[], default_tools=["pan", "wheel_zoom",
                                                                                           "box_zoom", "reset", "save"])


def load():
    """Import HoloViews with its Bokeh backend, and Datashader (~2 s, once per process)."""
    import holoviews as hv
    import holoviews.operation.datashader  # noqa: F401
    if "bokeh" not in hv.Store.renderers:
        hv.extension("bokeh", logo=False)
    # canvas, as every figure of the page (app/figures.py): HoloViews draws in WebGL by
    # default, and the page would load Bokeh's WebGL bundle for the x-t and Study tabs
    hv.renderer("bokeh").webgl = False
    return hv


def warm():
    """Load, and rasterise a small run once: Datashader compiles its curvilinear
    quadmesh kernels on first use (~5 s here), then a run takes 40-60 ms."""
    import solver
    load()
    cfg = solver.Config(n_per_length=20, t_end=0.01, frame_dt=0.0025)
    res = solver.simulate(cfg)
    from .figures import axis_ranges
    xt_plot(res.frames, cfg.body_counts(), axis_ranges(cfg))[()]


class XT:
    """The x-t tab's content: a finished run's diagram once the tab is opened."""

    def __init__(self):
        self.pane = pn.Column(pn.pane.Markdown("The x-t diagram of the run appears here once it has finished."),
                              sizing_mode="stretch_width", css_classes=["sph1d-xt"])
        self.shown = None  # the record on screen
        self._pending = None
        self.opened = False

    def open(self):
        """The tab was opened: draw what is pending."""
        self.opened = True
        if self._pending is not None:
            self._draw(*self._pending)

    def show(self, record, counts, ranges):
        """A finished run's diagram: now if the tab has been opened, else when it is."""
        self._pending = (record, counts, ranges)
        if self.opened:
            self._draw(record, counts, ranges)

    def _draw(self, record, counts, ranges):
        if record is self.shown:
            return
        load()
        self.shown = record
        self.pane.objects = [pn.pane.HoloViews(xt_plot(record.frames, counts, ranges), sizing_mode="stretch_width",
                                               linked_axes=False)]
