"""The playback bar, and the browser's own playback of each run (app/js/player.js).

Why in the browser: streaming the playback from the server, frame by frame, cost
the server ~1 s of CPU per slider move (a run of ~0.12 s, then 3 s of per-session
ticks: parameter watchers, pane updates, a document patch per frame) and the page
~3,600 websocket messages, 2.3 MB. Now the server sends a run once, as it is
computed (app.wire), and the page plays it by itself: play/pause, slow/normal/fast,
one frame back and forward, the time slider and the keys need no server, and
nothing is sent back while a run plays. The page writes each frame into the
figures' data sources (``targets``, by model id) with ``{sync: false}``; the
renderers it moves sit on Bokeh's overlay layer (app.figures), so a frame repaints
the particles, not the axes and grids.

The page's code is ES modules in app/js, each tested by itself with node
(tests/js): decode.js (the wire format), clock.js (the playhead), runs.js (the
server's messages, app.messages), draw.js (a frame's columns) and player.js (the
bar and the wiring). ``bundle`` joins them into the one module Panel loads.
The messages both ways: app.messages.
"""

import logging
import re
from pathlib import Path

import param
from panel.custom import JSComponent

from . import messages

log = logging.getLogger(__name__)

JS = Path(__file__).parent / "js"
_LOCAL_IMPORT = re.compile(r'^import \{[^}]*\} from "\./[a-z_]+\.js"\n', re.M)


def bundle(*modules):
    """The ES modules ``modules`` of app/js, in an order where each comes after those it
    imports, as one module: their imports of each other dropped, and only the last one's
    exports kept (Panel loads a component's ``_esm`` as a single module)."""
    parts = []
    for k, name in enumerate(modules):
        text = _LOCAL_IMPORT.sub("", (JS / name).read_text())
        if k < len(modules) - 1:
            text = re.sub(r"^export (?=(async )?function|const|class)", "", text, flags=re.M)
        parts.append(f"// ----- app/js/{name}\n{text}")
    return "\n".join(parts)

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
    moment = param.Number(default=0.0, doc=(
        "a link's moment (set by the server from the URL's time=): the page shows its run there, paused; "
        "0: none"))
    playing = param.Boolean(default=True, doc="whether the page plays (set by the page when it rests)")
    follow = param.Boolean(default=False, doc="the page follows a teacher's playhead: its bar is locked")
    lead = param.Boolean(default=False, doc="the page leads a class: it says every move of its playhead")

    _esm = bundle("decode.js", "clock.js", "draw.js", "runs.js", "player.js")
    _stylesheets = ["""
:host { display: block; width: 100%; }
.sph1d-player { font-size: 13px; color: var(--design-background-text-color, inherit); }
.bar { display: flex; flex-wrap: wrap; align-items: center; gap: 6px; padding: 4px 0; }
button { font: inherit; padding: 5px 10px; border-radius: 4px; cursor: pointer; color: inherit;
  border: 1px solid rgba(128, 128, 128, 0.6); background: rgba(128, 128, 128, 0.1); }
button.play { min-width: 84px; background: var(--design-primary-color, #0072b5); color: #fff;
  border-color: transparent; }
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
.sph1d-follow { font-size: 12px; font-weight: 600; padding: 2px 4px; color: #b06f00; }
.sph1d-follow[hidden] { display: none; }
button:disabled, input:disabled { opacity: 0.5; cursor: not-allowed; }
dialog { border: 1px solid rgba(128, 128, 128, 0.6); border-radius: 6px; padding: 10px 18px; }
"""]

    def __init__(self, on_hello=None, on_export=None, on_have=None, on_clock=None, **params):
        super().__init__(**params)
        self._on_hello, self._on_export, self._on_have = on_hello, on_export, on_have
        self._on_clock = on_clock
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
        if "clock" in data:
            c = data["clock"]
            if self.lead and self._on_clock is not None and isinstance(c, dict) and _finite(c.get("t")) \
                    and (c.get("speed") is None or _finite(c.get("speed"))):
                self._on_clock(float(c["t"]), c.get("playing") is True,
                               None if c.get("speed") is None else float(c["speed"]))
            return
        t = data.get("time")
        if isinstance(t, (int, float)) and not isinstance(t, bool) and t == t and abs(t) < 1e6:
            self.param.update(time=float(t), playing=bool(data.get("playing", False)))
        what = data.get("export")
        if isinstance(what, str) and self._on_export is not None:
            out = self._on_export(what)
            if out is not None:
                name, text = out
                self.send(messages.file(name, text))


def _finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and v == v and abs(v) < 1e6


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


def initial(msgs):
    """Messages for ``Player.initial`` (the page's document holds them)."""
    return [_plain(m) for m in msgs]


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
