"""The playback bar, and the browser's own playback of each run (player.js).

Why in the browser: streaming the playback from the server, frame by frame, cost
the server ~1 s of CPU per slider move (a run of ~0.12 s, then 3 s of per-session
ticks: parameter watchers, pane updates, a document patch per frame) and the page
~3,600 websocket messages, 2.3 MB. Now the server sends a run once, as it is
computed (app.wire: ~0.19 MB in 2 chunks for the default run), and the page plays
it by itself: play/pause, slow/normal/fast, one frame back and forward, the time
slider and the keys need no server, and nothing is sent back while a run plays.
player.js writes each frame into the figures' data sources (``targets``, by
model id) with ``{sync: false}``; the renderers it moves sit on Bokeh's overlay
layer (app.figures), so a frame repaints the particles, not the axes and grids
(24-31 frames per second otherwise, ~57 on this machine's chromium).

Messages to the page (``send``), once it has said hello:
- ``run``: a run begins for a role (``main``, ``twin``, ``ref``): what the page
  needs to draw it (``meta``) and its first chunks; ``done`` when it has ended;
- ``chunk``: more frames; ``status``: a line for the status bar; ``clear``: a role
  no longer shown; ``file``: an export to download.
From the page: ``hello`` (which runs it already has: a page built with its first
run in ``initial`` gets only what is newer), ``have`` (a run it shows is incomplete
and nothing has come for 1.5 s: per role the run's id, how many of its frames it
has from the first without a gap and whether it has the end; app.runs.RunControl.resume sends the rest), the
playhead when it rests (``time``, ``playing``: the profiles export and the URL use
it) and ``export`` requests.
"""

import logging
from pathlib import Path

import param
from panel.custom import JSComponent

log = logging.getLogger(__name__)

#: playback speeds of the slow / normal / fast buttons (time units per second)
SPEEDS = {"slow": 0.05, "normal": 0.25, "fast": 1.0}
SHORTCUTS = (("space", "play / pause"), ("→", "one frame forward"), ("←", "one frame back"),
             ("?", "this help"))
HELP_HTML = ("<h3>Keyboard shortcuts</h3><ul>" + "".join(f"<li><b>{k}</b>: {v}</li>" for k, v in SHORTCUTS)
             + "</ul><p>Every control shows what it means when you hover the ? beside it.</p>")


class Player(JSComponent):
    targets = param.Dict(default={}, doc="role of a Bokeh model (particles, gauges, playhead, ...) -> its id")
    initial = param.List(default=[], doc="messages the page takes as it renders (its first run, if stored)")
    speeds = param.Dict(default=dict(SPEEDS))
    help_html = param.String(default=HELP_HTML)
    time = param.Number(default=0.0, doc="the playhead where it last rested (set by the page)")
    playing = param.Boolean(default=True, doc="whether the page plays (set by the page when it rests)")

    _esm = (Path(__file__).parent / "player.js").read_text()
    _stylesheets = ["""
:host { display: block; width: 100%; }
.sph1d-player { font-size: 13px; color: var(--design-background-text-color, inherit); }
.bar { display: flex; flex-wrap: wrap; align-items: center; gap: 6px; padding: 4px 0; }
button { font: inherit; padding: 5px 10px; border-radius: 4px; cursor: pointer; color: inherit;
  border: 1px solid rgba(128, 128, 128, 0.6); background: rgba(128, 128, 128, 0.1); }
button.play { min-width: 84px; background: var(--design-primary-color, #0072b5); color: #fff; border-color: transparent; }
.speeds { display: flex; }
.speeds button { border-radius: 0; margin-left: -1px; }
.speeds button:first-child { border-radius: 4px 0 0 4px; }
.speeds button:last-child { border-radius: 0 4px 4px 0; }
.speeds button.on { background: rgba(128, 128, 128, 0.35); font-weight: 600; }
.scrub { flex: 1 1 180px; min-width: 140px; accent-color: var(--design-primary-color, #0072b5); }
.sph1d-time { font-weight: bold; font-size: 14px; min-width: 92px; font-variant-numeric: tabular-nums; }
.progress { width: 90px; }
.sph1d-status { font-size: 12px; padding: 0 4px; min-height: 16px; white-space: nowrap; overflow: hidden;
  text-overflow: ellipsis; }
dialog { border: 1px solid rgba(128, 128, 128, 0.6); border-radius: 6px; padding: 10px 18px; }
"""]

    def __init__(self, on_hello=None, on_export=None, on_have=None, **params):
        super().__init__(**params)
        self._on_hello, self._on_export, self._on_have = on_hello, on_export, on_have
        self.ready = False  # the page has rendered the bar and said hello
        self.sent = {"messages": 0, "bytes": 0}

    def send(self, msg):
        """A message to the page, if it is shown (else it asks for what it lacks in its hello)."""
        if not self.ready:
            return False
        self.sent["messages"] += 1
        self.sent["bytes"] += sum(len(c.data) for c in msg.get("chunks", ()) if hasattr(c, "data"))
        self._send_msg(_plain(msg))
        return True

    def _handle_msg(self, data):
        if not isinstance(data, dict):
            return
        if "hello" in data:
            self.ready = True
            have = data["hello"] if isinstance(data["hello"], dict) else {}
            if self._on_hello is not None:
                self._on_hello({k: v for k, v in have.items() if isinstance(v, int) and not isinstance(v, bool)})
            return
        if "have" in data:
            if self.ready and self._on_have is not None:
                self._on_have(_have(data["have"]))
            return
        t = data.get("time")
        if isinstance(t, (int, float)) and not isinstance(t, bool) and t == t and abs(t) < 1e6:
            self.param.update(time=float(t), playing=bool(data.get("playing", False)))
        what = data.get("export")
        if isinstance(what, str) and self._on_export is not None:
            out = self._on_export(what)
            if out is not None:
                name, text = out
                self.send({"kind": "file", "name": name, "text": text})


def _count(v):
    return isinstance(v, int) and not isinstance(v, bool) and v >= 0


def _have(value):
    """The page's ``have``, checked: role -> (run id, frames it has from 0 without a gap,
    whether it has the end)."""
    out = {}
    for role, entry in (value.items() if isinstance(value, dict) else ()):
        if isinstance(entry, list) and len(entry) == 3 and _count(entry[0]) and _count(entry[1]) \
                and isinstance(entry[2], bool):
            out[role] = (entry[0], entry[1], entry[2])
        elif entry is None:
            out[role] = None
    return out


def _plain(msg):
    """``msg`` with its chunks as {"header", "data"} dicts (what Bokeh serialises; bytes as buffers)."""
    if "chunks" not in msg:
        return msg
    return {**msg, "chunks": [{"header": c.header, "data": c.data} for c in msg["chunks"]]}


def initial(messages):
    """Messages for ``Player.initial`` (the page's document holds them)."""
    return [_plain(m) for m in messages]


class Exports(JSComponent):
    """The sidebar's export buttons: the player answers them (it knows the playhead)."""

    labels = param.List(default=[["profiles", "profiles at the playhead (CSV)"], ["gauges", "gauge histories (CSV)"]])

    _esm = """
export function render({ model }) {
  const box = document.createElement("div")
  box.className = "sph1d-exports"
  for (const [what, label] of model.labels) {
    const b = document.createElement("button")
    b.textContent = label
    b.dataset.export = what
    b.addEventListener("click", () => window.dispatchEvent(new CustomEvent("sph1d-export", {detail: what})))
    box.appendChild(b)
  }
  return box
}
"""
    _stylesheets = ["""
.sph1d-exports { display: flex; flex-direction: column; gap: 6px; padding: 4px 10px 10px; }
.sph1d-exports button { font: inherit; font-size: 13px; padding: 7px 10px; border-radius: 4px; cursor: pointer;
  border: 1px solid rgba(128, 128, 128, 0.6); background: rgba(128, 128, 128, 0.1); color: inherit; }
"""]


class ReadoutsView(JSComponent):
    """The wave readouts of the run on screen: the player hands them over with the run's
    end (its "done" message, also in the page's first messages), in the page itself."""

    _esm = """
export function render({ model }) {
  const box = document.createElement("div")
  box.className = "sph1d-readouts-box"
  box.innerHTML = window.__sph1d_readouts || ""
  window.addEventListener("sph1d-readouts", (e) => { box.innerHTML = e.detail })
  return box
}
"""
    _stylesheets = [":host { display: block; max-width: 100%; overflow-x: auto; }"]
