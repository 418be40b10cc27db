"""Start `panel serve` of the explorer in a subprocess (browser tests and benchmarks)."""

import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def split_cpus():
    """(server CPUs, browser CPUs) for a load test on one machine: the server gets the
    first CPU and the browsers the others, as if they ran on the users' machines.

    Measured on two cores: ten chromium pages sharing the server's CPUs kept its event
    loop waiting for a CPU 60-100% of the time (/liveness p95 295-491 ms); on a core of
    its own, 42.5 ms. A higher nice value for the browsers does not do it: each chromium
    process starts its own session, the kernel's autogroups share the CPU between
    sessions, and chromium sets its own threads' priorities. One CPU: no split."""
    cpus = sorted(os.sched_getaffinity(0))
    return (cpus[:1], cpus[1:]) if len(cpus) >= 2 else (None, cpus)


def start_server(port, extra=(), timeout=120, cpus=None):
    """Serve app/explorer.py on 127.0.0.1:port; returns the Popen once /liveness answers.

    ``cpus``: CPU numbers to run the server on (Linux ``taskset``), so that a load
    test's browsers on the other CPUs cannot starve it; ``proc.cpus`` says what was
    applied (None: all). The server's output goes to a file (``proc.log_path``), not
    to a pipe: a pipe nobody reads fills up (64 KiB) and then blocks the server."""
    env = dict(os.environ)
    env.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba-cache"))
    cmd = [sys.executable, "-m", "panel", "serve", str(ROOT / "app" / "explorer.py"),
           "--port", str(port), "--address", "127.0.0.1",
           "--allow-websocket-origin", f"localhost:{port}", "--allow-websocket-origin", f"127.0.0.1:{port}",
           "--liveness", "--warm", "--check-unused-sessions", "500", "--unused-session-lifetime", "1000", *extra]
    pinned = sorted(cpus) if cpus and shutil.which("taskset") else None
    if pinned:
        cmd = ["taskset", "-c", ",".join(map(str, pinned)), *cmd]
    log = tempfile.NamedTemporaryFile("w", prefix="sph1d-serve-", suffix=".log", delete=False)
    proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT)
    log.close()
    proc.log_path, proc.cpus = log.name, pinned
    deadline = time.time() + timeout
    while time.time() < deadline:
        if proc.poll() is not None:
            _give_up(proc, "panel serve exited")
        try:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/liveness", timeout=2) as r:
                if r.status == 200:
                    return proc
        except OSError:
            time.sleep(0.3)
    _give_up(proc, f"panel serve did not answer /liveness within {timeout} s")


def _give_up(proc, why):
    """Stop the server and remove its log file, raising with what it wrote."""
    text = server_log(proc)
    stop_server(proc)
    raise RuntimeError(f"{why}:\n{text}")


def server_log(proc):
    """What the server has written so far."""
    with open(proc.log_path, errors="replace") as f:
        return f.read()


def stop_server(proc):
    proc.terminate()
    try:
        proc.wait(10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(10)
    try:
        os.unlink(proc.log_path)
    except OSError:
        pass
