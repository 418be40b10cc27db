"""The benchmarks' chromium: Debian's, headless, and pages that may only reach this machine."""


def launch(playwright):
    """Debian's /usr/bin/chromium as the benchmarks run it (no GPU: this machine has none)."""
    return playwright.chromium.launch(executable_path="/usr/bin/chromium",
                                      args=["--no-sandbox", "--disable-gpu", "--disable-background-networking"])


def local_only(page):
    """Refuse every request that is not to localhost or 127.0.0.1 (there is no internet here)."""
    page.route("**/*", lambda r: r.continue_() if "127.0.0.1" in r.request.url
               or "localhost" in r.request.url else r.abort())
    return page
