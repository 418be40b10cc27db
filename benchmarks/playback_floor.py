"""Frames drawn per second: the explorer's playback against the toolkit's floor, on the
same browser CPU, visits alternated in one sitting.

The floor (benchmarks/floor/animated.py) is four bare Bokeh figures whose 440 points
a JS loop moves every animation frame, with the same calls as the explorer's player
and the points on the overlay layer as the explorer's are: the most BokehJS draws per
second on this machine's chromium for that much content. The explorer's figure is its
first playback after the page opens (the default run, 3 s). The browser runs on one
CPU (``--browser-cpus``, default: all but the first), the servers on the first, as
if the browser were on a student's machine. Prints per page the median and range.
Run: python benchmarks/playback_floor.py [--visits 5] [--viewport 1280x720]
"""

import argparse
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "benchmarks"), str(ROOT / "tests" / "support")]

from browsers import launch, local_only  # noqa: E402
from first_frame_floor import serve  # noqa: E402
from servers import free_port, split_cpus, start_server, stop_server, wait_pool_full  # noqa: E402


def rate(page, counter, seconds=2.0):
    d0, t0 = page.evaluate(f"() => [{counter}, performance.now()]")
    page.wait_for_timeout(int(1000 * seconds))
    d1, t1 = page.evaluate(f"() => [{counter}, performance.now()]")
    return (d1 - d0) / ((t1 - t0) / 1000)


def main():
    from playwright.sync_api import sync_playwright
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--visits", type=int, default=5)
    parser.add_argument("--viewport", default="1280x720")
    args = parser.parse_args()
    width, height = map(int, args.viewport.split("x"))
    server_cpus, browser_cpus = split_cpus()
    floor, floor_url = serve("bokeh", "animated.py", free_port())
    port = free_port()
    explorer = start_server(port, cpus=server_cpus)
    results = {"bare Bokeh, four figures": [], "the explorer's first playback": []}
    try:
        wait_pool_full(explorer)
        with sync_playwright() as p:
            browser = launch(p, cpus=browser_cpus)
            for _ in range(args.visits):
                context = browser.new_context(viewport={"width": width, "height": height})
                page = local_only(context.new_page())
                page.goto(floor_url)
                page.wait_for_function("() => window.__floor_draws > 10", timeout=60000)
                results["bare Bokeh, four figures"].append(rate(page, "window.__floor_draws"))
                context.close()
                context = browser.new_context(viewport={"width": width, "height": height})
                page = local_only(context.new_page())
                page.goto(f"http://127.0.0.1:{port}/explorer")
                page.wait_for_function("() => window.__sph1d && window.__sph1d.draws() > 5", timeout=60000)
                results["the explorer's first playback"].append(rate(page, "window.__sph1d.draws()"))
                context.close()
            browser.close()
    finally:
        stop_server(explorer)
        floor.terminate()
    where = f"browser on CPU {browser_cpus}, servers on CPU {server_cpus}, {width}x{height}"
    print(f"frames drawn per second ({args.visits} visits each, alternated; {where}):")
    for name, values in results.items():
        print(f"  {name:32s}: median {statistics.median(values):5.1f} [{min(values):.1f}-{max(values):.1f}]")


if __name__ == "__main__":
    main()
