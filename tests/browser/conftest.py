"""A real `panel serve` of the explorer and Debian's chromium driven by pytest-playwright."""

import os

import pytest

from app.devserver import free_port, start_server, stop_server

CHROMIUM = "/usr/bin/chromium"


@pytest.fixture(scope="session")
def server():
    port = free_port()
    proc = start_server(port)
    yield f"http://localhost:{port}"
    stop_server(proc)


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args):
    if not os.path.exists(CHROMIUM):
        pytest.fail(f"{CHROMIUM} is missing: run 'make chromium' (apt-get install chromium)")
    return {**browser_type_launch_args, "executable_path": CHROMIUM,
            "args": ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
                     "--disable-component-update", "--disable-sync", "--no-first-run"]}


@pytest.fixture(scope="session")
def browser_context_args(browser_context_args):
    return {**browser_context_args, "viewport": {"width": 1900, "height": 1150}}


@pytest.fixture
def page(page):
    """The page, with every non-localhost request refused and problems recorded."""
    blocked, errors = [], []

    def route(r):
        url = r.request.url
        if url.startswith(("http://localhost", "http://127.0.0.1", "ws://localhost", "ws://127.0.0.1")):
            r.continue_()
        else:
            blocked.append(url)
            r.abort()

    page.context.route("**/*", route)
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(f"pageerror: {e}"))
    page.blocked, page.errors = blocked, errors
    return page
