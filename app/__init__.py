"""sph1d explorer: a Panel app that streams the SPH solver's runs into the browser."""

from solver.extras import need

need("app", "the explorer (panel serve app/explorer.py)")
