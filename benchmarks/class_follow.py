"""A teacher leading a class (app.classroom) on `make serve`'s set-up: nginx in front of
one explorer process per core, the class on the process its code names.

Prints, against the issue's targets:
- one following class: ``--followers`` simulated pages (tests/support/followers.py,
  real websockets) arriving within 10 s; once the page pools have refilled, the
  teacher moves alpha_rho ``--moves`` times, ``--every`` s apart, and halfway between
  two moves pauses its playhead on a new moment; its page is reloaded halfway through.
  Per move: the teacher's move -> every follower's first frames of the new run
  (median/p95/max; target p95 <= 300 ms, goal 150); per playhead move: -> every
  follower's "clock" (target p95 <= 100 ms); server CPU per teacher move, the whole
  class (target <= 0.3 s); followers not on the teacher's last run and playhead (0);
  /liveness median/p95 (target p95 <= 200 ms); messages per follower per move;
- two classes of ``--followers``/2 at once, one following its teacher and one in free
  explore (its students moving their own alpha_rho every ``--every`` s): both classes'
  figures, side by side.
The playhead's fan-out is one small Bokeh message to each follower and nothing else: its
figure is this server's floor for anything sent to every page of a class.
Run: python benchmarks/class_follow.py [--followers 60] [--moves 10] [--every 5] [--procs 2]
"""

import argparse
import asyncio
import sys
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests"), str(ROOT / "tests" / "support"), str(ROOT / "tests" / "server")]

import followers  # noqa: E402
import numpy as np  # noqa: E402
import students  # noqa: E402
from liveness import LivenessProbe  # noqa: E402
from servers import cpu_seconds, free_port  # noqa: E402

from app.serving.cluster import start_cluster, wait_ready_for_class  # noqa: E402


def ms(values):
    v = 1000 * np.asarray(values)
    return f"median {np.median(v):.0f} ms, p95 {np.percentile(v, 95):.0f} ms, max {v.max():.0f} ms" if v.size \
        else "none"


def following(cluster, n, moves, every):
    probe = LivenessProbe(cluster.url)
    marks = {}

    def settle():
        wait_ready_for_class(cluster)
        marks["cpu"], marks["t"] = [cpu_seconds(p.pid) for p in cluster.backends], time.perf_counter()
        probe.start()

    (pages, fs, events, code), m = followers.run_lesson(cluster.url, n, moves, every, reload_after=moves // 2,
                                                        settle=settle)
    seconds = time.perf_counter() - marks["t"]
    cpu = sum(cpu_seconds(p.pid) for p in cluster.backends) - sum(marks["cpu"])
    probe.stop()
    where = {f.visit.upstream for f in fs} | {p.visit.upstream for p in pages}
    print(f"one following class of {n} (class {code}, on {len(where)} process):")
    print(f"  teacher's move -> followers' first frames: {ms(m['moves'])} ({len(m['moves'])} of "
          f"{m['expected_moves']}; target p95 <= 300 ms, goal 150)")
    print(f"  teacher's playhead -> followers': {ms(m['clocks'])} ({len(m['clocks'])} of {m['expected_clocks']}; "
          f"target p95 <= 100 ms)")
    print(f"  server CPU per teacher move, the whole class: {cpu / moves:.2f} s ({cpu:.1f} s over {seconds:.0f} s; "
          f"its playhead move and the run's computation included; target <= 0.3 s)")
    print(f"  followers off the teacher's last run and playhead: {len(m['lost'])} (target 0); pages failed: "
          f"{len(m['failed'])}; messages per follower per move: {m['messages']:.1f}")
    print(f"  /liveness: {ms(probe.times)} ({len(probe.failures)} failures; target p95 <= 200 ms)")
    return m


def two_classes(cluster, n, moves, every):
    """A following class and a free one at once, each of ``n``."""
    out = {}

    async def free_class():
        teacher = followers.Page()
        doc = await teacher.open(cluster.url, "teach=1")
        box, code, _ = followers._box(doc)
        await teacher.send(box, {"mode": "free"})
        sts = await asyncio.gather(*(students.student(
            cluster.url, "alpha_rho", [round(0.2 + 0.001 * (k * moves + j) + 0.0003, 4) for j in range(moves)],
            every, query=f"class={code}") for k in range(n)))
        for s in sts:
            s.visit.close()
        teacher.close()
        return sts

    def run_free():
        out["free"] = asyncio.run(free_class())

    free = threading.Thread(target=run_free)
    free.start()
    (_, _, _, _), m = followers.run_lesson(cluster.url, n, moves, every)
    free.join()
    print(f"two classes of {n} at once:")
    print(f"  the following one: move -> first frames {ms(m['moves'])}; playhead {ms(m['clocks'])}; "
          f"{len(m['lost'])} off the teacher's last state")
    print(f"  the free one: {students.summary(out['free'])}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--followers", type=int, default=60)
    parser.add_argument("--moves", type=int, default=10)
    parser.add_argument("--every", type=float, default=5.0)
    parser.add_argument("--procs", type=int, default=2)
    args = parser.parse_args(argv)
    cluster = start_cluster(free_port(), procs=args.procs)
    try:
        wait_ready_for_class(cluster)
        print(f"{time.strftime('%Y-%m-%d')}, {args.procs} processes behind nginx")
        following(cluster, args.followers, args.moves, args.every)
        wait_ready_for_class(cluster)
        two_classes(cluster, args.followers // 2, max(4, args.moves // 2), args.every)
    finally:
        cluster.stop()


if __name__ == "__main__":
    main()
