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
    from app.serving.cluster import main, public_origins
    make = (ROOT / "Makefile").read_text()
    assert re.search(r"^ADDRESS \?= localhost$", make, re.M)
    serve = make.split("\nserve:", 1)[1].split("\n\n", 1)[0]
    assert "app.serving.cluster --address $(ADDRESS) --port $(PORT)" in serve
    assert public_origins("localhost", 5006) == ["localhost:5006"]  # what app.serving.cluster allows unless told
    assert "public_origins(args.address, args.port)" in __import__("inspect").getsource(main)


def test_nothing_from_the_browser_is_evaluated_or_opened():
    """The app never calls eval/exec/compile/__import__ or open(); the URL parser maps
    known names to typed parameters (tests/solver/test_fuzz.py fuzzes it)."""
    # app/serving/server.py starts `panel serve` for make serve and the tests (it reads the
    # server's log file), app/serving/cluster.py starts the processes and nginx of `make
    # serve`: the served app never imports them (the load tests' clients are in tests/)
    tools = ("server.py", "cluster.py")
    served_app = [p for p in sorted((ROOT / "app").rglob("*.py")) if p.name not in tools]
    for path in served_app:
        tree = ast.parse(path.read_text())
        calls = {n.func.id for n in ast.walk(tree) if isinstance(n, ast.Call) and isinstance(n.func, ast.Name)}
        assert not calls & {"eval", "exec", "compile", "__import__", "open"}, path.name
        # the project's own imports (app..., or relative ones), by their last name
        ours = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names
                if a.name.startswith("app.")}
        for n in ast.walk(tree):
            if isinstance(n, ast.ImportFrom) and (n.level > 0 or (n.module or "").startswith("app")):
                ours |= {n.module or ""} | {f"{n.module}.{a.name}" if n.module else a.name for a in n.names}
        assert not {m.rsplit(".", 1)[-1] for m in ours} & {t[:-3] for t in tools}, path.name
    for path in sorted((ROOT / "solver").rglob("*.py")):
        tree = ast.parse(path.read_text())
        calls = {n.func.id for n in ast.walk(tree) if isinstance(n, ast.Call) and isinstance(n.func, ast.Name)}
        assert not calls & {"eval", "exec", "compile", "__import__"}, path.name
