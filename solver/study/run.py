"""Running a study on dask.distributed: batching, failures, resume.

- Cluster: ``client`` if given, else ``Client(scheduler)`` for a running
  scheduler (``tcp://host:8786``), else a ``LocalCluster`` of ``workers``
  single-threaded worker processes (default: one per core).
- Batching: the points are cut into batches of ``batch_size`` runs (default:
  about eight batches per worker, at most 50 runs each), so that one task
  lasts seconds and scheduling costs little next to it.
- Failures: a run that goes unstable is recorded with status "unstable" and
  the solver's message; a batch lost to a dying worker leaves its points "not
  run" and the study goes on.
- Resume: with ``journal`` set, each finished point is appended to that file
  (JSON lines, flushed per batch) before it counts as done; run again with the
  same study and journal, and the finished points are read back, not re-run.
"""

import json
import os
import time
from dataclasses import dataclass, field

from ..errors import ConfigError
from .measure import NOT_RUN, measure


@dataclass
class Outcome:
    """A finished (or stopped) study before it becomes a Dataset."""

    study: object
    records: dict = field(default_factory=dict)  # flat index -> (status, message, values, seconds)
    ran: int = 0            # points computed by this call (the rest came from the journal)
    resumed: int = 0        # points read back from the journal
    lost: int = 0           # points in batches that raised on the cluster
    stopped: bool = False   # should_stop ended it early
    wall_time: float = 0.0  # seconds from submission to the last result
    workers: int = 0

    @property
    def compute_time(self):
        """Sum of the runs' own compute seconds (measured on the workers)."""
        return sum(r[3] for r in self.records.values())


def _run_batch(items, metrics, reference_cells):
    """Worker side: measure each (index, config, profile time); never raises for one bad run."""
    return [(i, *measure(cfg, metrics, at, reference_cells)) for i, cfg, at in items]


def _read_journal(path, fingerprint):
    records = {}
    if not path or not os.path.exists(path):
        return records
    with open(path) as f:
        lines = f.read().splitlines()
    if not lines:
        return records
    head = json.loads(lines[0])
    if head.get("fingerprint") != fingerprint:
        raise ConfigError(f"{path} belongs to a different study (delete it or choose another --out)")
    for line in lines[1:]:
        try:
            i, status, message, values, seconds = json.loads(line)
        except ValueError:
            break  # a line cut short by an interruption: that point runs again
        records[int(i)] = (status, message, values, seconds)
    return records


def _open_journal(path, fingerprint, fresh):
    if not path:
        return None
    f = open(path, "a")
    if fresh:
        f.write(json.dumps({"fingerprint": fingerprint, "format": "sph1d-study-journal-1"}) + "\n")
        f.flush()
    return f


def _batches(items, size):
    return [items[k:k + size] for k in range(0, len(items), size)]


def _client(client, scheduler, workers):
    from dask.distributed import Client, LocalCluster
    if client is not None:
        return client, False
    if scheduler:
        return Client(scheduler, timeout="10s"), True
    cluster = LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None, silence_logs=40)
    return Client(cluster), True


def run_study(study, *, client=None, scheduler=None, workers=None, batch_size=None, journal=None,
              on_result=None, should_stop=None):
    """Compute every point of ``study`` that is not already in ``journal``.

    on_result(index, status, values) is called in this process as results come
    in (the app fills its map with it); should_stop() is polled between batches.
    Returns an Outcome; ``to_dataset(outcome)`` turns it into xarray."""
    from dask.distributed import as_completed
    fingerprint = study.fingerprint()
    records = _read_journal(journal, fingerprint)
    out = Outcome(study, records=dict(records), resumed=len(records))
    todo = [(i, cfg, study.profile_time(cfg)) for i, cfg in study.points() if i not in records]
    if on_result is not None:
        for i, (status, _, values, _) in records.items():
            on_result(i, status, values)
    if not todo:
        return out
    client, owned = _client(client, scheduler, workers)
    log = _open_journal(journal, fingerprint, fresh=not records)
    try:
        n_workers = max(1, len(client.scheduler_info(n_workers=-1)["workers"]))
        out.workers = n_workers
        size = batch_size or max(1, min(50, -(-len(todo) // (8 * n_workers))))
        started = time.perf_counter()
        batches = _batches(todo, size)
        futures = client.map(_run_batch, batches, metrics=study.metrics,
                             reference_cells=study.reference_cells, pure=False)
        sizes = {f.key: len(b) for f, b in zip(futures, batches)}
        for future in as_completed(futures):
            try:
                rows = future.result()
            except Exception:  # a worker died or the batch could not run: those points stay "not run"
                out.lost += sizes[future.key]
                continue
            for i, status, message, values, seconds in rows:
                out.records[i] = (status, message, values, seconds)
                out.ran += 1
                if log is not None:
                    log.write(json.dumps([i, status, message, values, seconds]) + "\n")
                if on_result is not None:
                    on_result(i, status, values)
            if log is not None:
                log.flush()
            if should_stop is not None and should_stop():
                out.stopped = True
                for f in futures:
                    f.cancel()
                break
        out.wall_time = time.perf_counter() - started
    finally:
        if log is not None:
            log.close()
        if owned:
            cluster = getattr(client, "cluster", None)
            client.close()
            if cluster is not None:
                cluster.close()
    return out


def status_counts(outcome):
    """{status code: number of points}, the never-run ones included."""
    counts = {}
    n = 1
    for s in outcome.study.shape:
        n *= s
    for i in range(n):
        s = outcome.records.get(i, (NOT_RUN,))[0]
        counts[s] = counts.get(s, 0) + 1
    return counts
