"""The sidebar's controls drawn by one component: a form of the browser's own inputs.

Why one component: a class opens the page in the same minute, and each Panel
widget costs its page build: the sidebar's 74 Bokeh models (sliders, their ⓘ
icons and rows, checkboxes, selects, cards) took ~108 ms of a ~335 ms build on
this machine (benchmarks/page_build.py). Here they are one model whose
``spec`` lists the controls; collapsed sections are the browser's <details>,
built with the page at no server cost.

The browser's range, checkbox, select, radio and number inputs stand in for
Panel's widgets. A slider sends its value as it is dragged (its ``input`` events,
at most one every ``LIVE_MS``, marked ``live``: the server's queue runs the newest
value once the run under way is done) and again on release (its ``change``
event), whose run always ends the drag.

Both ways:
- server -> browser: ``values`` (name -> value of the target's parameters),
  ``disabled`` (names) and ``texts`` (name -> HTML of a text block), kept from
  the target's parameters by one watcher;
- browser -> server: a message per change, ``{"name", "value", "live"}``, or
  ``{"click"}`` for a button. A value is checked as a URL value is
  (app.query.convert: the parameter's type and bounds); a refused one is said
  in one line (``refuse``) and the input shows the current value again.
  Messages, not a shared dict: a change made on the server meanwhile (a preset
  sets a dozen values) is never overwritten by a stale copy from the browser.
  Each message is numbered per control, and the server says the last number it
  took (``acked``, set after the value): an input shows the server's value only
  once its own messages are all taken, so the echo of an earlier step does not
  pull back a slider moved again meanwhile (five quick arrow presses, a drag). A
  value the page set is not echoed, and its number is acknowledged with the next
  change the server sends: a plain slider move costs no message back.
"""

import contextlib
from pathlib import Path

import param
from panel.custom import JSComponent
from panel.io import hold

from .query import convert

#: the least time between two values of a dragged slider sent to the server
LIVE_MS = 60


class Controls(JSComponent):
    spec = param.List(default=[], doc="sections of controls: {title, open, items: [{kind, name, label, ...}]}")
    values = param.Dict(default={}, doc="name -> the target's value")
    disabled = param.List(default=[], doc="names of the controls switched off")
    texts = param.Dict(default={}, doc="name -> HTML of a text block")
    dark = param.Boolean(default=False, doc="the page's dark theme (the inputs' colours)")
    acked = param.Dict(default={}, doc="name -> the number of the page's last message taken for it")
    locked = param.String(default="", doc="why every control is locked (a class follows its teacher); '': not")

    live_ms = param.Integer(default=LIVE_MS, doc="the least time between two values of a dragged slider")

    def __init__(self, target, spec, clicks=None, derive=None, refuse=None, setter=None, also=(), **params):
        """``target``: the Parameterized whose parameters the inputs set; ``clicks``:
        button name -> callable; ``derive(values) -> (disabled, texts)``; ``refuse(text)``
        says why a value from the browser was not taken; ``setter(name, value, live)``
        sets it (default: setattr on the target; ``live``: a slider still dragged);
        ``also``: the target's parameters that are no control but change what ``derive``
        gives (the lesson step shown)."""
        names = [c["name"] for s in spec for c in s["items"] if c["kind"] not in ("buttons", "text", "note")]
        self._target, self._names = target, frozenset(names)
        self._from_page = None  # (name, value) being set from the page: not echoed back
        self._acks = {}  # name -> number of the page's last message taken, not sent yet
        self._clicks, self._derive, self._refuse = dict(clicks or {}), derive, refuse
        self._setter = setter or (lambda name, value, live: setattr(target, name, value))
        values = {n: getattr(target, n) for n in names}
        disabled, texts = derive(values) if derive else ([], {})
        super().__init__(spec=spec, values=values, disabled=disabled, texts=texts, **params)
        target.param.watch(self._pull, names)
        if also and derive:
            target.param.watch(self._rederive, list(also))

    def _pull(self, *events):
        new = {e.name: e.new for e in events}
        values = {**self.values, **new}
        if self._from_page is not None:
            # the page's own value, while it is being set, is in every values update
            # sent: what it changes (a material's rho0 and Ca) may be sent before the
            # watcher of the value itself runs, with its acknowledgement, and the page
            # then shows the model's values
            values[self._from_page[0]] = self._from_page[1]
        updates = {}
        if self._from_page is not None and all((n, v) == self._from_page for n, v in new.items()):
            with param.parameterized.discard_events(self):  # the page has it already (see _take)
                self.values = values
        else:
            updates["values"] = values
        if self._derive:
            disabled, texts = self._derive(values)
            if disabled != self.disabled:
                updates["disabled"] = disabled
            if texts != self.texts:
                updates["texts"] = texts
        if updates and self._acks:  # acknowledged after the values (see the module's docstring)
            updates["acked"], self._acks = {**self.acked, **self._acks}, {}
        if updates:
            self.param.update(**updates)

    def _rederive(self, *_):
        """What ``derive`` gives changed without a control's value (``also``)."""
        disabled, texts = self._derive(self.values)
        self.param.update(disabled=disabled, texts=texts)

    def _handle_msg(self, data):
        if not isinstance(data, dict):
            return
        # the changes this message makes (the value, its echo, the locks, the run's
        # start) leave as one websocket message: Panel holds its own widgets' changes,
        # not a component message's
        doc = self._document()
        with (hold(doc) if doc is not None and doc.session_context is not None else contextlib.nullcontext()):
            self._take(data)

    def _document(self):
        for model, _ in self._models.values():
            if model.document is not None:
                return model.document
        return None

    def _take(self, data):
        if self.locked:  # the page shows the lock; a message sent anyway is refused
            if self._refuse:
                self._refuse(self.locked)
            self.param.trigger("values")
            return
        if "click" in data:
            action = self._clicks.get(data["click"]) if isinstance(data["click"], str) else None
            if action is not None:
                action()
            return
        name = data.get("name")
        if not isinstance(name, str) or name not in self._names:
            return
        text = str(data.get("value"))
        if isinstance(data.get("value"), bool):
            text = text.lower()
        try:
            value = convert(self._target.param[name], text)
        except ValueError as exc:
            if self._refuse:
                self._refuse(f"{name} = {text[:40]!r} refused ({exc}); kept {getattr(self._target, name)!r}")
            self.param.trigger("values")  # the input shows the value in force again
            self._ack(name, data.get("seq"), now=True)
            return
        # a value the page set itself is not echoed, nor its number acknowledged on its
        # own: the next change the server sends carries both (``_pull``), so a slider
        # move costs no message back; what the value changes (locks, texts, other
        # values: a library material) is sent at once, with the acknowledgement
        self._ack(name, data.get("seq"))
        self._from_page = (name, value)
        try:
            self._setter(name, value, data.get("live") is True)
        finally:
            self._from_page = None

    def _ack(self, name, seq, now=False):
        if isinstance(seq, int) and not isinstance(seq, bool):
            self._acks[name] = seq
        if now and self._acks:
            self.acked, self._acks = {**self.acked, **self._acks}, {}


    _stylesheets = ["""
:host { display: block; font-size: 13px; color: var(--design-background-text-color, inherit); }
.sph1d-form.dark { color-scheme: dark; }
.sph1d-form { display: flex; flex-direction: column; gap: 2px; padding: 2px 0 4px; }
details { border: 1px solid rgba(128, 128, 128, 0.35); border-radius: 4px; margin: 4px 0; }
summary { cursor: pointer; font-weight: 600; font-size: 15px; padding: 8px 10px;
          background: rgba(128, 128, 128, 0.08); border-radius: 4px; }
details[open] > summary { border-bottom: 1px solid rgba(128, 128, 128, 0.25); border-radius: 4px 4px 0 0; }
details > .items { padding: 4px 0; }
.row { display: flex; flex-direction: column; padding: 4px 10px; position: relative; }
.head { display: flex; align-items: center; gap: 6px; min-height: 20px; }
.head .label { flex: 1 1 auto; }
.head .value { font-weight: 600; }
.row.check .head { align-items: flex-start; }
.row.check input { margin: 2px 6px 0 0; }
input[type=range] { width: 100%; margin: 6px 0 2px; accent-color: var(--design-primary-color, #0072b5); }
select, input[type=number] { width: 100%; box-sizing: border-box; padding: 5px 6px; margin-top: 3px;
  font: inherit; border: 1px solid rgba(128, 128, 128, 0.6); border-radius: 4px; }
.radios { display: flex; margin-top: 3px; }
.radios label { flex: 1 1 0; text-align: center; padding: 5px 0; cursor: pointer;
  border: 1px solid rgba(128, 128, 128, 0.6); }
.radios label:first-child { border-radius: 4px 0 0 4px; }
.radios label:last-child { border-radius: 0 4px 4px 0; }
.radios input { position: absolute; opacity: 0; pointer-events: none; }
.radios label.on { background: rgba(128, 128, 128, 0.25); font-weight: 600; }
.buttons { flex-direction: row; gap: 20px; padding: 6px 10px; }
button { font: inherit; padding: 6px 14px; border-radius: 4px; cursor: pointer;
  border: 1px solid rgba(128, 128, 128, 0.6); background: rgba(128, 128, 128, 0.1); color: inherit; }
button.primary { background: var(--design-primary-color, #0072b5); border-color: transparent; color: #fff; }
:disabled, .disabled { opacity: 0.55; cursor: not-allowed; }
.locked { margin: 2px 0 4px; padding: 6px 10px; border-radius: 4px; font-weight: 600;
  background: rgba(230, 159, 0, 0.18); border: 1px solid rgba(230, 159, 0, 0.7); }
.locked[hidden] { display: none; }
.text, .note { padding: 2px 10px; font-size: 12px; }
.sph1d-text-lesson_caption { font-size: 13px; line-height: 1.45; }
.sph1d-text-lesson_caption:empty { display: none; }
.sph1d-text-lesson_caption p { margin: 4px 0 6px; }
.sph1d-text-lesson_caption .lesson-title { font-weight: 600; }
@media (max-width: 760px) { .sph1d-text-lesson_caption { display: none; } }
.text table { border-collapse: collapse; font-size: 12px; width: 100%; }
.text th, .text td { text-align: right; padding: 1px 3px; border-bottom: 1px solid rgba(128, 128, 128, 0.3); }
.text th:first-child, .text td:first-child, .text th:nth-child(2), .text td:nth-child(2) { text-align: left; }
.tip { flex: 0 0 auto; width: 15px; height: 15px; border-radius: 50%; border: 1px solid currentColor;
  font-size: 10px; line-height: 15px; text-align: center; opacity: 0.6; cursor: help; user-select: none; }
.tip:hover, .tip:focus { opacity: 1; }
.tip:hover::after, .tip:focus::after { content: attr(data-tip); position: absolute; right: 10px; top: 100%;
  width: 240px; z-index: 20; background: #2b2b2b; color: #fff; padding: 6px 8px; border-radius: 4px;
  font-size: 12px; font-weight: normal; line-height: 1.35; text-align: left; white-space: normal; opacity: 1; }
"""]

    _esm = (Path(__file__).parent / "js" / "controls.js").read_text()

