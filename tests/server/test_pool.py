"""Pages built while the server is idle (app.pool), against a real `panel serve`:
visitors of the default URL get them whole, a URL with a query is built for its
visitor, the pool fills again once they have gone, and a pooled page in chromium
plays its run to the end."""

import dataclasses
import functools
import os
import time

import numpy as np
import pytest
from pagejs import SET_SLIDER, assert_clean, at_end, open_page, profile, status, wait_for

import solver
from app import visitors
from app.devserver import free_port, split_cpus, start_server, stop_server
from conftest import Served

FIGURES = {"density ρ", "pressure p", "velocity u", "gauge velocities u(t)",
           "p-u plane: Hugoniot loci and impedance matches"}
SIZE = 4


@pytest.fixture(scope="module")
def pooled():
    old = os.environ.get("SPH1D_PAGE_POOL")
    os.environ["SPH1D_PAGE_POOL"] = str(SIZE)
    try:
        proc = start_server(free_port(), cpus=split_cpus()[0])
    finally:
        if old is None:
            del os.environ["SPH1D_PAGE_POOL"]
        else:
            os.environ["SPH1D_PAGE_POOL"] = old
    served = Served(proc, proc.port)
    yield served
    stop_server(proc)


def _visit(url, query=""):
    return visitors.run_crowd(url, 1, 0.0, how=functools.partial(visitors.visit, query=query))[0]


def test_default_visitors_get_whole_pooled_pages_and_a_query_gets_its_own(pooled):
    assert pooled.wait_pool_full() == (SIZE, SIZE)
    before = pooled.pool_events()
    # a URL with a query: built for its visitor, as without the pool
    own = _visit(pooled.url, "preset=test-case")
    assert own.error is None and FIGURES <= set(own.titles)
    assert pooled.pool_events()["handed out"] == before["handed out"]
    pages = [_visit(pooled.url) for _ in range(SIZE - 1)]
    after = pooled.pool_events()
    assert after["handed out"] == before["handed out"] + SIZE - 1
    for v in pages:  # the whole page: the same models as a page built on request
        assert v.error is None and v.models == own.models and FIGURES <= set(v.titles)
    print(f"GET /explorer: {[round(v.page_at - v.started, 3) for v in pages]} s from the pool, "
          f"{own.page_at - own.started:.3f} s built on request (with the websocket's document: "
          f"{[round(v.seconds, 3) for v in pages]} s against {own.seconds:.3f} s)")


def test_the_pool_fills_again_once_the_visitors_have_gone(pooled):
    assert pooled.wait_pool_full() == (SIZE, SIZE)
    start = pooled.pool_events()
    visits = visitors.run_crowd(pooled.url, SIZE + 2, 1.0)  # more than the pool holds
    assert [v.error for v in visits] == [None] * (SIZE + 2)
    t0 = time.time()
    assert pooled.wait_pool_full(timeout=120) == (SIZE, SIZE)
    events = pooled.pool_events()
    assert events["handed out"] - start["handed out"] == SIZE  # the other two were built on request
    assert events["built"] - start["built"] == SIZE
    print(f"pool of {SIZE} full again {time.time() - t0:.1f} s after the last visitor")


def test_a_pooled_page_plays_its_run_to_the_end_in_chromium(pooled, page):
    assert pooled.wait_pool_full() == (SIZE, SIZE)
    handed = pooled.pool_events()["handed out"]
    open_page(page, f"{pooled.url}/explorer")
    assert pooled.pool_events()["handed out"] == handed + 1
    wait_for(page, lambda: "done" in status(page) and at_end(page, "t = 0.7500"), timeout=120)
    cfg = solver.load_case("al-glass-al")
    final = solver.simulate(cfg, keep_frames=False).final
    shown = profile(page)
    assert len(shown["x"]) == cfg.n_particles
    np.testing.assert_allclose(shown["p"], final.p, rtol=1e-9, atol=1e-12)
    # its controls reach its own session: a new alpha_rho is a new run, played to the end
    before = status(page)
    assert page.evaluate(SET_SLIDER, ["alpha_rho", 0.5])
    wait_for(page, lambda: status(page) != before and "done" in status(page)
             and at_end(page, "t = 0.7500"), timeout=120)
    final = solver.simulate(dataclasses.replace(cfg, alpha_rho=0.5), keep_frames=False).final
    np.testing.assert_allclose(profile(page)["p"], final.p, rtol=1e-9, atol=1e-12)
    assert_clean(page)
    # its stylesheets are this server's: the document its websocket got, serialised at
    # build (app.snapshot), had Panel's rewrite of their URLs done (app.pool.patch_css);
    # without it the page asked the internet for Panel's 16 stylesheets
    assert page.blocked == []
    assert "sent as built" in pooled.log()
