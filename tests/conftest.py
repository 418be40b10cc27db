"""Shared browser set-up: Debian's chromium, and pages that may only reach localhost."""

import os
import sys

import pytest

# the tests' own helpers (simulated visitors, the server's log and OS counters), outside
# the installed package: tests/support
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "support"))

from servers import split_cpus  # noqa: E402

CHROMIUM = "/usr/bin/chromium"
PINNED_CHROMIUM = os.path.join(os.path.dirname(__file__), "bin", "chromium-pinned")
BROWSER_CPUS = split_cpus()[1]  # the load tests leave the server a CPU of its own
os.environ.setdefault("SPH1D_BROWSER_CPUS", ",".join(map(str, BROWSER_CPUS)))
LOCAL = ("http://localhost", "http://127.0.0.1", "ws://localhost", "ws://127.0.0.1")


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args):
    if not os.path.exists(CHROMIUM):
        pytest.fail(f"{CHROMIUM} is missing: run 'make chromium' (apt-get install chromium)")
    return {**browser_type_launch_args, "executable_path": PINNED_CHROMIUM,
            # every page renders as a foreground tab would: a background page's layout
            # never finishes, and Panel then drops the session's updates
            "args": ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
                     "--disable-component-update", "--disable-sync", "--no-first-run",
                     "--disable-renderer-backgrounding", "--disable-background-timer-throttling",
                     "--disable-backgrounding-occluded-windows"]}


@pytest.fixture(scope="session")
def browser_context_args(browser_context_args):
    return {**browser_context_args, "viewport": {"width": 1900, "height": 1150}}


def guard(page):
    """Refuse every non-localhost request and record them and the page's errors."""
    blocked, errors = [], []

    def route(r):
        url = r.request.url
        if url.startswith(LOCAL):
            r.continue_()
        else:
            blocked.append(url)
            r.abort()

    page.route("**/*", route)
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(f"pageerror: {e}"))
    page.blocked, page.errors = blocked, errors
    return page


@pytest.fixture
def guarded():
    return guard


@pytest.fixture
def page(page):
    """The page, with every non-localhost request refused and problems recorded."""
    return guard(page)


#: where a test times a server, a browser or runs against each other: these run one after
#: the other on one pytest-xdist worker (make test: -n 2 --dist loadgroup), the tests of
#: the cluster (nginx and two processes: a room, a class) one after the other on the
#: other, and the physics, the installs and the architecture checks beside them
TIMED = ("app", "browser", "server")
CLUSTER = ("test_room.py", "test_class.py", "test_teacher_lesson.py")
#: of the timed folders, the ones that only install and serve (no timing)
UNTIMED = ("test_image.py",)


def pytest_collection_modifyitems(config, items):
    for item in items:
        parts = item.path.parts
        if item.path.name in CLUSTER:
            item.add_marker(pytest.mark.xdist_group("cluster"))
        elif len(parts) >= 2 and parts[-2] in TIMED and item.path.name not in UNTIMED:
            item.add_marker(pytest.mark.xdist_group("timed"))
