"""Security defaults: localhost binding, the websocket origin check, nothing from the
browser run as code or used as a path."""

import ast
import base64
import http.client
import os
import re
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _handshake(port, origin, token):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    conn.request("GET", "/explorer/ws", headers={
        "Host": f"localhost:{port}", "Origin": origin, "Upgrade": "websocket", "Connection": "Upgrade",
        "Sec-WebSocket-Key": base64.b64encode(os.urandom(16)).decode(), "Sec-WebSocket-Version": "13",
        "Sec-WebSocket-Protocol": f"bokeh, {token}"})
    status = conn.getresponse().status
    conn.close()
    return status


def test_the_websocket_refuses_other_origins(served):
    def token():
        with urllib.request.urlopen(f"{served.url}/explorer", timeout=30) as r:
            return re.search(r'"token":\s*"([^"]+)"', r.read().decode()).group(1)

    assert _handshake(served.port, f"http://localhost:{served.port}", token()) == 101
    assert _handshake(served.port, "http://evil.example", token()) == 403


def test_make_serve_binds_localhost_unless_told():
    make = (ROOT / "Makefile").read_text()
    assert re.search(r"^ADDRESS \?= localhost$", make, re.M)
    serve = make.split("\nserve:", 1)[1].split("\n\n", 1)[0]
    assert "--address $(ADDRESS)" in serve and "--allow-websocket-origin $(ADDRESS):$(PORT)" in serve


def test_nothing_from_the_browser_is_evaluated_or_opened():
    """The app never calls eval/exec/compile/__import__ or open(); the URL parser maps
    known names to typed parameters (tests/solver/test_fuzz.py fuzzes it)."""
    # app/devserver.py starts `panel serve` for the tests and benchmarks (it reads the
    # server's log file); the served app never imports it
    served_app = [p for p in sorted((ROOT / "app").glob("*.py")) if p.name != "devserver.py"]
    for path in served_app:
        text = path.read_text()
        calls = {n.func.id for n in ast.walk(ast.parse(text)) if isinstance(n, ast.Call) and isinstance(n.func, ast.Name)}
        assert not calls & {"eval", "exec", "compile", "__import__", "open"}, path.name
        assert "devserver" not in text, path.name
    for path in sorted((ROOT / "solver").rglob("*.py")):
        tree = ast.parse(path.read_text())
        calls = {n.func.id for n in ast.walk(tree) if isinstance(n, ast.Call) and isinstance(n.func, ast.Name)}
        assert not calls & {"eval", "exec", "compile", "__import__"}, path.name
