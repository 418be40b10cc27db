import time

import panel as pn
import pytest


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
