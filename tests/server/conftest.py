"""A real `panel serve` per test module, with the process's threads and memory in view."""

import os
import threading
import time
import urllib.request

import pytest

from app.devserver import free_port, start_server, stop_server


class Served:
    """The server process: its URL, OS thread count, resident memory and CPU time."""

    def __init__(self, proc, port):
        self.proc, self.port = proc, port
        self.url = f"http://localhost:{port}"

    def threads(self):
        return len(os.listdir(f"/proc/{self.proc.pid}/task"))

    def rss_mb(self):
        with open(f"/proc/{self.proc.pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024
        raise RuntimeError("no VmRSS")

    def cpu_seconds(self):
        with open(f"/proc/{self.proc.pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

    def steady_threads(self, hold=2.5, timeout=20.0):
        """The thread count once it has not changed for ``hold`` seconds."""
        end = time.time() + timeout
        n, since = self.threads(), time.time()
        while time.time() < end:
            time.sleep(0.25)
            m = self.threads()
            if m != n:
                n, since = m, time.time()
            elif time.time() - since >= hold:
                break
        return n

    def settle_threads(self, target, timeout=20.0):
        """Wait until the thread count is back to ``target``; returns the last count."""
        end = time.time() + timeout
        n = self.threads()
        while n > target and time.time() < end:
            time.sleep(0.25)
            n = self.threads()
        return n


@pytest.fixture(scope="module")
def served():
    port = free_port()
    proc = start_server(port)
    yield Served(proc, port)
    stop_server(proc)


class LivenessProbe(threading.Thread):
    """Asks /liveness every 50 ms and keeps the answer times (s)."""

    def __init__(self, url):
        super().__init__(daemon=True)
        self.url, self.times, self.failures = url + "/liveness", [], []
        self._halt = threading.Event()

    def run(self):
        while not self._halt.is_set():
            t0 = time.perf_counter()
            try:
                with urllib.request.urlopen(self.url, timeout=5) as r:
                    r.read()
                    ok = r.status == 200
            except OSError as e:
                ok = False
                self.failures.append(repr(e))
            if ok:
                self.times.append(time.perf_counter() - t0)
            self._halt.wait(0.05)

    def stop(self):
        self._halt.set()
        self.join(10)


@pytest.fixture
def probe(served):
    p = LivenessProbe(f"http://127.0.0.1:{served.port}")
    p.start()
    yield p
    p.stop()
