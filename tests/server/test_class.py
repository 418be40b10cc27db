"""An active class against `make serve`'s set-up (nginx in front of one process per
core): simulated students who move a slider every few seconds, as the page's form does
(tests/support/students.py), and one real chromium page among them. Bounded: 30
students, 3 moves each. Times are printed (benchmarks/class_room.py measures the whole
lesson); what is asserted: every student is served, every run completes or is
superseded by its own student's next one, /liveness always answers, a class on one
lesson step's link shares its runs, and the memory is back once the class has left."""

import time

import numpy as np
import pytest
import students
from liveness import LivenessProbe
from pagejs import assert_clean, at_end, open_page, player, set_control, wait_for

from app.serving import pool

pytestmark = pytest.mark.browser

N, MOVES, EVERY = 30, 3, 5.0


def _chromium_moves(page, url, values):
    """A real page among the students: its moves' latencies (form change -> the new run's
    first frames drawn) and the frames it drew per second of playback."""
    open_page(page, url)
    wait_for(page, lambda: at_end(page, "t = 0.7500"), timeout=60)
    out = []
    for v in values:
        last = player(page)["runs"]["main"]["run"]
        t0 = page.evaluate("() => performance.now()")
        n = page.evaluate("() => window.__sph1d.events.length")
        assert set_control(page, "alpha_rho", v)
        wait_for(page, lambda: player(page)["runs"]["main"]["run"] != last, timeout=30, step=0.02)
        drawn = page.evaluate(f"() => window.__sph1d.events.slice({n}).find((e) => e[0] === 'drawn')")
        d0 = page.evaluate("() => [window.__sph1d.draws(), performance.now()]")
        page.wait_for_timeout(2000)
        d1 = page.evaluate("() => [window.__sph1d.draws(), performance.now()]")
        out.append(((drawn[2] - t0) / 1000 if drawn else None, (d1[0] - d0[0]) / ((d1[1] - d0[1]) / 1000)))
        page.wait_for_timeout(int(1000 * EVERY) - 2000)
    return out


def test_an_active_class_is_served_and_its_memory_given_back(cluster, context, guarded):
    served = cluster.served
    size = pool.pages_per_process(2)
    assert [s.wait_pool_full() for s in served] == [(size, size)] * 2
    before = [s.rss_mb() for s in served]
    cpu0 = [s.cpu_seconds() for s in served]
    probe = LivenessProbe(cluster.url)
    probe.start()
    page = guarded(context.new_page())
    start = time.perf_counter()
    sts, mine = students.run_class(cluster.url, N, MOVES, EVERY, while_running=lambda: _chromium_moves(
        page, f"{cluster.url}/explorer", [0.4003, 0.4103, 0.4203]))
    seconds = time.perf_counter() - start
    probe.stop()
    cpu = sum(s.cpu_seconds() for s in served) - sum(cpu0)
    print(students.summary(sts))
    lat = [x for x, _ in mine if x is not None]
    print(f"the chromium page: move -> first frames {[round(x, 3) for x in lat]} s; "
          f"frames drawn per second {[round(f) for _, f in mine]}")
    t = 1000 * np.array(probe.times)
    print(f"/liveness {t.size} probes, median {np.median(t):.0f} ms, p95 {np.percentile(t, 95):.0f} ms, "
          f"max {t.max():.0f} ms; server CPU {cpu:.1f} s over {seconds:.0f} s for {N * MOVES + len(mine)} moves "
          f"({cpu / (N * MOVES + len(mine)):.3f} s per move, idle pages included)")
    assert [s.error for s in sts if s.error] == []
    # each run completed, or its own student's next replaced it
    assert [(k, m.value, m.run, m.status) for k, s in enumerate(sts) for m in s.lost()] == []
    assert all(s.latencies for s in sts) and len(lat) == len(mine) == 3
    assert probe.failures == [] and max(probe.times) < 5.0
    assert_clean(page)
    marks = [len(s.released()) for s in served]
    page.close()
    # sessions are destroyed 15 s after their sockets close and their garbage collected at
    # a quiet moment (app.serving.memory); nothing of the class is left but malloc's
    # fragments. Exact: the pages alive are the pool's and the open sessions' (a leaked
    # page is one more), and no run is held beyond the pinned ones
    last = [s.wait_released(m) for s, m in zip(served, marks)]
    assert [s.wait_pool_full() for s in served] == [(size, size)] * 2
    after = [s.rss_mb() for s in served]
    print(f"after the class left: (pages alive, in the pool, in open sessions, runs held) "
          f"{last}; resident memory {[round(b) for b in before]} MB before, {[round(a) for a in after]} MB "
          f"once the pools refilled")
    assert None not in last, "no memory release after the class left"
    assert [alive - pool - open_ for alive, pool, open_, _ in last] == [0, 0], [s.leaks() for s in served]
    assert [runs for *_, runs in last] == [0, 0]
    # the pools' refill is new pages (~3 MB each); the class's own memory, a few MB a
    # process (+22 to +60 MB measured: malloc's fragments), not 30 pages' worth
    assert all(a - b < 100 for a, b in zip(after, before))


def test_a_class_on_one_lesson_steps_link_shares_its_runs(cluster):
    import visitors
    link = visitors.teachers_link(2)
    # every student moves to the same values at about the same time: one run per value and process
    sts, _ = students.run_class(cluster.url, 20, 2, EVERY, query=link, values=lambda k, j: 0.35 + 0.05 * j)
    print("on lesson 2's link: " + students.summary(sts))
    assert [s.error for s in sts if s.error] == [] and sum(len(s.lost()) for s in sts) == 0
    for j in range(2):
        runs = {s.moves[j].run for s in sts}
        assert len(runs) <= 2, runs  # one computation per process for the whole class
    shared = sum(1 for s in sts for m in s.moves if m.status == "done")
    assert shared == 40
