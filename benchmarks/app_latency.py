"""Explorer responsiveness in a real browser (Debian chromium via Playwright).

Prints, against a served app (panel serve, warmed):
- page load -> first frame in the page (frame 0 comes with the page's document), and
  -> the whole al-glass-al gauge history (t = 0.75) in the page;
- slider release -> first frame of the new run in the page (after warm-up; median, max of 8);
- frames per second reaching the page during playback.
Times are taken in the page (performance.now) from Bokeh ColumnDataSource change events.
Run: python benchmarks/app_latency.py
"""

import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from playwright.sync_api import sync_playwright  # noqa: E402

from app.serving.server import free_port, start_server, stop_server  # noqa: E402
from browsers import launch, local_only  # noqa: E402
from pagejs import control_input  # noqa: E402

HOOK = """() => {
  window.__frames = []; window.__gauge_done = null;
  const models = Array.from(Bokeh.documents[0].all_models);
  const prof = models.find(m => m.type === 'ColumnDataSource' && 'p' in m.data && 'x' in m.data);
  const gauge = models.find(m => m.type === 'ColumnDataSource' && 'A' in m.data && 't' in m.data);
  if (prof.data.p.length) window.__frames.push(performance.now());  // frame 0 came with the document
  prof.change.connect(() => window.__frames.push(performance.now()));
  const check = () => { if (window.__gauge_done === null && gauge.data.t.length >= 7501) window.__gauge_done = performance.now(); };
  gauge.change.connect(check); gauge.streaming.connect(check); check();
  return true; }"""
TITLE_AT = """(t) => Array.from(Bokeh.documents[0].all_models).some(m => m.type === 'panel.models.markup.HTML' && String(m.text).includes(t))"""


def main():
    port = free_port()
    proc = start_server(port)
    try:
        with sync_playwright() as p:
            browser = launch(p)
            page = local_only(browser.new_page(viewport={"width": 1900, "height": 1150}))
            page.goto(f"http://127.0.0.1:{port}/explorer")
            page.wait_for_function("() => window.Bokeh && Bokeh.documents.length > 0 && "
                                   "Array.from(Bokeh.documents[0].all_models).some(m => m.type === 'ColumnDataSource' && 'A' in m.data)")
            page.evaluate(HOOK)
            page.wait_for_function("() => window.__gauge_done !== null", timeout=60000)
            first = page.evaluate("() => window.__frames[0]")
            full = page.evaluate("() => window.__gauge_done")
            page.wait_for_function(TITLE_AT, arg="t = 0.7500", timeout=60000)
            frames = page.evaluate("() => window.__frames")[1:]  # the playback: the new frames after frame 0
            span = (frames[-1] - frames[0]) / 1000
            fps = (len(frames) - 1) / span
            print(f"page load -> first frame in the page       : {first:7.0f} ms")
            print(f"page load -> whole gauge history (t = 0.75) : {full:7.0f} ms  (target < 2000)")
            print(f"frames reaching the page during playback    : {fps:7.1f} /s over {span:.1f} s "
                  f"({len(frames)} frames; target >= 20)")

            handle = control_input(page, "alpha_rho")  # the sidebar's range input (app.controls)
            handle.focus()
            page.wait_for_timeout(500)
            lat = []
            for k in range(8):
                page.wait_for_function(TITLE_AT, arg="t = 0.7500", timeout=60000)
                page.wait_for_timeout(300)
                n = page.evaluate("() => window.__frames.length")
                t0 = page.evaluate("() => performance.now()")
                handle.press("ArrowRight" if k % 2 == 0 else "ArrowLeft")
                page.wait_for_function(f"() => window.__frames.length > {n}", timeout=30000)
                lat.append(page.evaluate(f"() => window.__frames[{n}]") - t0)
            print(f"slider release -> first new frame in page   : median {statistics.median(lat):5.0f} ms, "
                  f"max {max(lat):5.0f} ms over {len(lat)} moves (target < 200)")

            # steady state: replay the finished run (nothing else computing)
            page.wait_for_function(TITLE_AT, arg="t = 0.7500", timeout=60000)
            page.wait_for_timeout(1000)
            n = page.evaluate("() => window.__frames.length")
            page.get_by_role("button", name="⟲ restart").click()
            page.wait_for_function(f"() => window.__frames.length > {n} + 5", timeout=30000)
            page.wait_for_function(TITLE_AT, arg="t = 0.7500", timeout=60000)
            frames = page.evaluate(f"() => window.__frames.slice({n})")
            span = (frames[-1] - frames[0]) / 1000
            print(f"frames reaching the page, replay (idle)     : {(len(frames) - 1) / span:7.1f} /s over "
                  f"{span:.1f} s ({len(frames)} frames; target >= 20)")

            # a new run end to end: slider release -> whole gauge history in the page
            page.evaluate("() => { window.__gauge_done = null; }")
            t0 = page.evaluate("() => performance.now()")
            handle.press("ArrowRight")
            page.wait_for_function("() => window.__gauge_done !== null", timeout=60000)
            print(f"slider release -> whole gauge history       : "
                  f"{page.evaluate('() => window.__gauge_done') - t0:7.0f} ms  (target < 2000)")
            browser.close()
    finally:
        stop_server(proc)


if __name__ == "__main__":
    main()
