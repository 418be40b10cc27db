"""A real `panel serve` of the explorer for the browser tests (chromium set-up: tests/conftest.py)."""

import pytest

from app.serving.server import free_port, start_server, stop_server


@pytest.fixture(scope="session")
def server():
    port = free_port()
    proc = start_server(port)
    yield f"http://localhost:{port}"
    stop_server(proc)
