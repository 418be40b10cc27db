import contextlib
import time

import panel as pn
import pytest
from bokeh.document import Document
from panel.io.state import set_curdoc


@pytest.fixture(scope="session", autouse=True)
def compiled_solver():
    """The solver's kernels compiled (or loaded from Numba's cache) once, before any test:
    a fresh clone compiles them in 5-10 s, 29 s on this machine in a slow hour (2026-12-21), and that
    belongs to no test's wait for a run (``tick_until``'s 30 s)."""
    import solver
    solver.warm_up()


@pytest.fixture
def explorer_factory():
    from app.state import Explorer
    made = []

    def make(**params):
        e = Explorer(**params)
        made.append(e)
        return e

    yield make
    for e in made:
        e.close()
    pn.state.reset()


def _tick_until(explorer, predicate, timeout=30.0):
    """Drive the periodic callback by hand until predicate() holds."""
    end = time.perf_counter() + timeout
    while time.perf_counter() < end:
        explorer.tick()
        if predicate():
            return True
        time.sleep(0.01)
    raise AssertionError("condition not reached in time")


@pytest.fixture
def tick_until():
    return _tick_until


@contextlib.contextmanager
def _built_page(preset="test-case"):
    """(doc, explorer, page): the explorer's page in a document, as a session builds it
    (no server); closed and Panel's state reset on leaving."""
    from app.page import serve_page
    from app.state import Explorer
    from app.widgets import build_page
    doc = Document()
    with set_curdoc(doc):
        e = Explorer(preset=preset)
        page = build_page(e)
        serve_page(page, doc)
    try:
        yield doc, e, page
    finally:
        e.close()
        pn.state.reset()


@pytest.fixture
def built_page():
    """``with built_page() as (doc, explorer, page):`` one page per ``with``."""
    return _built_page
