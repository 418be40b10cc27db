"""Start `panel serve` of the explorer in a subprocess (browser tests and benchmarks)."""

import os
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_server(port, extra=(), timeout=120):
    """Serve app/explorer.py on 127.0.0.1:port; returns the Popen once /liveness answers."""
    env = dict(os.environ)
    env.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba-cache"))
    cmd = [sys.executable, "-m", "panel", "serve", str(ROOT / "app" / "explorer.py"),
           "--port", str(port), "--address", "127.0.0.1",
           "--allow-websocket-origin", f"localhost:{port}", "--allow-websocket-origin", f"127.0.0.1:{port}",
           "--liveness", "--warm", "--check-unused-sessions", "500", "--unused-session-lifetime", "1000", *extra]
    proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    deadline = time.time() + timeout
    while time.time() < deadline:
        if proc.poll() is not None:
            raise RuntimeError("panel serve exited:\n" + proc.stdout.read())
        try:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/liveness", timeout=2) as r:
                if r.status == 200:
                    return proc
        except OSError:
            time.sleep(0.3)
    proc.kill()
    raise RuntimeError(f"panel serve did not answer /liveness within {timeout} s")


def stop_server(proc):
    proc.terminate()
    try:
        proc.wait(10)
    except subprocess.TimeoutExpired:
        proc.kill()
