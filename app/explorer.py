"""Servable entry point: ``panel serve app/explorer.py`` (URL path /explorer).

Importing this module warms the solver's compiled kernels once per server
process (``panel serve --warm`` runs it at start-up); each browser session
gets its own Explorer, whose first run starts when the page has loaded.
"""

import os
import sys

import holoviews as hv
import panel as pn

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import solver  # noqa: E402
from app.state import Explorer  # noqa: E402
from app.widgets import build_page  # noqa: E402

hv.extension("bokeh", logo=False)
pn.extension(notifications=True, throttled=True)
pn.config.throttled = True

if not pn.state.cache.get("sph1d-warm"):
    solver.warm_up()
    pn.state.cache["sph1d-warm"] = True

explorer = Explorer()
if pn.state.curdoc is not None and pn.state.curdoc.session_context is not None:
    explorer.apply_query(pn.state.session_args)
    explorer.attach()
build_page(explorer).servable(title="sph1d explorer")
