"""Figures shaped like the explorer's profile plots, for benchmarks/first_frame_floor.py.

440 points in a ColumnDataSource with the explorer's ``p`` and ``material``
columns (what benchmarks/room.py's first-frame check looks for), 440x250 px,
Bokeh's default tools."""
import numpy as np
from bokeh.models import ColumnDataSource
from bokeh.plotting import figure


def profile_figures(n):
    x = np.linspace(0.2, 0.75, 440)
    source = ColumnDataSource(dict(x=x, p=np.tanh(20 * (0.5 - x)), material=np.where(x < 0.6, 0, 1)))
    figs = []
    for k in range(n):
        f = figure(width=440, height=250, title=f"figure {k + 1}")
        f.scatter("x", "p", source=source, size=3)
        figs.append(f)
    return figs
