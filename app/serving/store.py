"""One computation per distinct run in a server process: every session that asks for
the same run gets the same record.

A class opens the same link and moves to the same lesson step; students try the
same settings. A record is keyed by everything its run depends on (a frozen
solver Config, with the twin's and the reference's own keys: ``("twin", cfg)``,
``("reference", cfg, cells)``), so the key says exactly which run it is. Asked
for a key, the store gives
- the finished record, if one is kept;
- the record still computing, if another session started it: the asker then
  follows it (its frames reach every page that shows it, as they come);
- else nothing, and the asker computes it and offers it (``start``).

What is kept: the runs of the known views (``pin``: each preset and lesson step,
their twins and references, the Compare cases), computed when the server warms
up, for as long as the process lives (~20 runs, ~110 MB); any other run for as
long as a session holds it (a weak reference: the last page that shows it going
elsewhere frees it). Records are never changed once finished.
"""

import threading
import weakref


class RunStore:
    """Key -> record, thread-safe; ``enabled`` False (tests of one session) stores nothing."""

    def __init__(self):
        self._lock = threading.Lock()
        self._pinned = {}
        self._live = weakref.WeakValueDictionary()
        self.enabled = True
        self.hits = self.misses = 0

    def get(self, key):
        """The record of ``key`` (finished or computing), or None."""
        if not self.enabled:
            return None
        with self._lock:
            rec = self._pinned.get(key) or self._live.get(key)
            if rec is not None and rec.status in ("failed", "cancelled"):
                rec = None  # a cancelled run is nobody's; a failed one is computed again, its error said again
            if rec is None:
                self.misses += 1
            else:
                self.hits += 1
            return rec

    def start(self, key, record):
        """Offer ``record`` (just submitted) as the run of ``key``; returns the record to follow:
        ``record`` itself, or one another session offered meanwhile."""
        if not self.enabled:
            return record
        with self._lock:
            other = self._pinned.get(key) or self._live.get(key)
            if other is not None and other.status not in ("failed", "cancelled"):
                return other
            self._live[key] = record
            return record

    def pin(self, key, record):
        """Keep ``record`` for the process's life (a known view's run)."""
        with self._lock:
            self._pinned[key] = record

    def has(self, key):
        rec = self.get(key)
        return rec is not None and rec.status == "done"

    def pinned(self):
        with self._lock:
            return dict(self._pinned)

    def unpinned(self):
        """How many records are held beyond the pinned ones (by the sessions that show them)."""
        with self._lock:
            return sum(1 for k in list(self._live.keys()) if k not in self._pinned)

    def nbytes(self):
        """Bytes held by the pinned records (their ``nbytes``)."""
        return sum(getattr(r, "nbytes", 0) for r in self.pinned().values())

    def clear(self):
        with self._lock:
            self._pinned.clear()
            self._live.clear()


#: the server process's store
STORE = RunStore()
