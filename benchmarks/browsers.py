"""The benchmarks' chromium: Debian's, headless, and pages that may only reach this machine."""

import os
import shutil


def launch(playwright, cpus=None):
    """Debian's /usr/bin/chromium as the benchmarks run it (no GPU: this machine has none);
    ``cpus``: CPU numbers to keep it on (taskset), away from the server under test."""
    args = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
            "--disable-renderer-backgrounding", "--disable-background-timer-throttling"]
    if cpus and shutil.which("taskset"):
        os.environ["SPH1D_BROWSER_CPUS"] = ",".join(map(str, cpus))
        pinned = os.path.join(os.path.dirname(__file__), "..", "tests", "bin", "chromium-pinned")
        return playwright.chromium.launch(executable_path=os.path.abspath(pinned), args=args)
    return playwright.chromium.launch(executable_path="/usr/bin/chromium", args=args)


def local_only(page):
    """Refuse every request that is not to localhost or 127.0.0.1 (there is no internet here)."""
    page.route("**/*", lambda r: r.continue_() if "127.0.0.1" in r.request.url
               or "localhost" in r.request.url else r.abort())
    return page
