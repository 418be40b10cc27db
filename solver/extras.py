"""The optional parts of sph1d and the pip extra that brings each one.

``pip install sph1d`` gives the solver and the CLI's ``cases``, ``run`` and
``compare`` with numpy, numba, scipy and tqdm only. The rest needs an extra:

    study    sph1d study, sph1d calibrate, solver.study (dask.distributed, xarray, NetCDF, Zarr)
    figures  sph1d figures (matplotlib)
    app      the explorer, ``panel serve app/explorer.py`` (Panel, HoloViews, Bokeh; and study)
    all      all three
"""

import importlib
import importlib.util

#: extra -> the modules it must make importable
EXTRAS = {
    "study": ("dask", "distributed", "xarray", "netCDF4", "zarr"),
    "figures": ("matplotlib",),
    "app": ("panel", "bokeh", "param", "dask", "distributed", "xarray"),
}


class MissingExtra(ImportError):
    """An optional dependency is not installed; the message says what to install."""


def missing(extra):
    """The modules of ``extra`` that cannot be imported here."""
    return [name for name in EXTRAS[extra] if importlib.util.find_spec(name) is None]


def need(extra, what):
    """Raise MissingExtra (one line: what needs which modules, and the pip install
    to run) unless every module of ``extra`` is installed."""
    absent = missing(extra)
    if absent:
        raise MissingExtra(f"{what} needs {', '.join(absent)}, which is not installed: "
                           f"pip install 'sph1d[{extra}]'")


def import_extra(module, extra, what):
    """``importlib.import_module(module)``, or MissingExtra naming the extra."""
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError:
        need(extra, what)
        raise  # the extra is installed but this module still is not: show the real error
