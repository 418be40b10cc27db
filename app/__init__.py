"""sph1d explorer: the teaching page, a Panel app whose browser plays each run.

What lives here: the page a visitor sees and its state. Settings (settings.py) and
the lessons and URL (links.py, lessons.py, query.py) make the Explorer of a session
(session.py); its runs are started, shared and sent by run control (runs.py,
records.py, wire.py), drawn by the player in the browser (player.py, player.js)
into plain Bokeh figures (figures.py, views.py, pu.py) and laid out by page.py and
sidebar.py (controls.py: the sidebar's form). The live profiles are plain Bokeh:
they change with every frame the browser draws, and a Bokeh data source written
by the page's own script is the cheapest way there. HoloViews (with Datashader)
draws where data outnumber pixels, or a study's xarray maps to a plot: the x-t
diagram (xt.py, Datashader: every particle at every output step) and the Study map
(study_view.py, a QuadMesh of the study's own Dataset). Both are built when their
tab opens.

Imports: solver, app.serving, and the toolkits (panel, bokeh, param, holoviews,
datashader). The serving machinery (app/serving/: the compute gate, the run store,
the page pool, the cluster behind nginx, the toolkit patches) imports nothing from
here. What only tests and benchmarks use lives in tests/support/, outside the
installed package.
"""

from solver.extras import need

need("app", "the explorer (panel serve app/explorer.py)")
