"""The /liveness probe of the load tests: a separate process, as a load balancer is."""

import os
import subprocess
import sys
import tempfile

_PROBE = """
import os, sys, time, urllib.request
url, out = sys.argv[1], open(sys.argv[2], "w", buffering=1)
parent = os.getppid()
while os.getppid() == parent:  # ends with the test process, however that ends
    t0 = time.perf_counter()
    try:
        with urllib.request.urlopen(url, timeout=5) as r:
            r.read()
            out.write(f"{time.perf_counter() - t0 if r.status == 200 else -1}\\n")
    except OSError as e:
        out.write(f"-1 {e!r}\\n")
    time.sleep(0.05)
"""


class LivenessProbe:
    """Asks /liveness every 50 ms from its own process, as a load balancer would
    (a thread in the test process would time the test's own busy threads too)."""

    def __init__(self, url):
        self.url = url + "/liveness"
        self._log = tempfile.NamedTemporaryFile("r", suffix=".probe", delete=False)
        self.times, self.failures = [], []
        self._proc = None

    def start(self):
        self._proc = subprocess.Popen([sys.executable, "-c", _PROBE, self.url, self._log.name])

    def stop(self):
        """Stop asking and read the answers; once only (later calls do nothing)."""
        if self._proc is None or self._proc.returncode is not None:
            return
        self._proc.terminate()
        self._proc.wait(10)
        for line in open(self._log.name).read().splitlines():
            if line.startswith("-1"):
                self.failures.append(line)
            elif line:
                self.times.append(float(line))
        os.unlink(self._log.name)
