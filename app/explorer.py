"""Servable entry point: ``panel serve app/explorer.py`` (URL path /explorer).

The first session of a server process (``panel serve --warm`` makes one at
start-up) loads the solver's compiled kernels and computes the runs every
visitor may ask for (app.shared). Each browser session gets its own Explorer;
its first run starts at once (a stored run costs nothing) and plays once the
browser shows the page. Pages of the default URL are built ahead while the
server is idle (app.pool).
"""

import os
import sys

import panel as pn

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import solver  # noqa: E402
from app.state import Explorer  # noqa: E402
from app import pool  # noqa: E402
from app.page import serve_page, speed_up_bokeh, tune_gc  # noqa: E402
from app.shared import SHARED  # noqa: E402
from app.widgets import build_page  # noqa: E402

pn.extension(notifications=True, throttled=True)
pn.config.throttled = True

if not pn.state.cache.get("sph1d-warm"):
    speed_up_bokeh()  # a page's Bokeh properties read, walked and serialised cheaply (app.page)
    solver.warm_up()
    SHARED.warm()  # the presets' and lessons' runs, computed once for every visitor
    tune_gc()
    pool.install()  # default pages built while the server is idle
    pn.state.cache["sph1d-warm"] = True

explorer = Explorer()
if pn.state.curdoc is not None and pn.state.curdoc.session_context is not None:
    explorer.apply_query(pn.state.session_args)
    explorer.attach()
page = build_page(explorer)
if pn.state.curdoc is not None:
    serve_page(page, pn.state.curdoc, title="sph1d explorer")
    pool.take_queries(pn.state.curdoc, explorer.take_query, Explorer.takes_query)
