"""A following class on `make serve`'s set-up (nginx in front of two explorer processes):
a simulated teacher's page and 60 followers over real websockets (tests/support/
followers.py). Bounded: 60 followers, 10 teacher moves 5 s apart (~60 s), each move
followed by a pause of the playhead on a new moment; the teacher's page is reloaded
halfway. Times are printed (benchmarks/class_follow.py measures them against the
issue's targets); what is asserted: every page is served by the process that holds
the class, every follower got every move's run and ends on the teacher's last run and
playhead, the class survived the reload, /liveness answered throughout, and once the
class has left no page of it is held."""

import time

import followers
import numpy as np
from liveness import LivenessProbe
from servers import cpu_seconds

from app.serving.cluster import wait_ready_for_class
from app.serving.replicas import replica_of

N, MOVES, EVERY = 60, 10, 5.0


def test_sixty_followers_follow_their_teacher_through_a_reload(cluster):
    probe = LivenessProbe(cluster.url)
    marks = {}

    def settle():  # the pages the class took are built again before the teacher starts
        wait_ready_for_class(cluster, timeout=180)
        marks["cpu"], marks["t"] = [cpu_seconds(p.pid) for p in cluster.backends], time.perf_counter()
        probe.start()

    (pages, fs, events, code), m = followers.run_lesson(cluster.url, N, MOVES, EVERY, reload_after=MOVES // 2,
                                                        settle=settle)
    seconds = time.perf_counter() - marks["t"]
    cpu = sum(cpu_seconds(p.pid) for p in cluster.backends) - sum(marks["cpu"])
    probe.stop()
    print(followers.summary(m))
    t = 1000 * np.array(probe.times)
    print(f"/liveness {t.size} probes, median {np.median(t):.0f} ms, p95 {np.percentile(t, 95):.0f} ms; "
          f"server CPU {cpu:.1f} s over {seconds:.0f} s: {cpu / MOVES:.2f} s per teacher move (its pause included)")
    assert m["failed"] == []
    # one process holds the class: the one its code names, whatever nginx would balance
    where = {p.visit.upstream for p in pages} | {f.visit.upstream for f in fs} | {f.visit.ws_upstream for f in fs}
    assert where == {f"127.0.0.1:{cluster.backends[replica_of(code, 2)].port}"}, where
    assert len(pages) == 2 and pages[1].runs, "the reloaded teacher's page leads and gets its runs"
    # no update lost: every follower got every move's run, and ends where the teacher ended
    assert len(m["moves"]) == m["expected_moves"] == N * MOVES
    assert len(m["clocks"]) == m["expected_clocks"] == N * MOVES
    assert m["lost"] == []
    assert all(f.done.get(f.runs[-1][0]) == "done" for f in fs)
    assert probe.failures == [] and max(probe.times) < 5.0
    # once the class has left, nothing of it holds a page (a timer started from the
    # teacher's page once kept that page for good: app.class_link._sweep_every)
    home = cluster.served[replica_of(code, 2)]  # (the other process had none of its pages)
    last = home.wait_released(len(home.released()), timeout=90)
    print(f"after the class left: (pages alive, in the pool, in open sessions, runs held) {last}")
    assert last is not None, "no memory release after the class left"
    alive, pool_, open_, _ = last
    assert alive - pool_ - open_ == 0, home.leaks()
