"""The sidebar's class box: join a class, follow or explore; the teacher's code, modes
and picture of the class (app/js/classbox.js draws it; app.class_link fills it)."""

from pathlib import Path

import param
from panel.custom import JSComponent

from .class_link import PICTURED


class ClassBox(JSComponent):
    role = param.String("", doc='"" (no class), "student" or "teacher"')
    code = param.String("")
    mode = param.String("", doc="the class's mode (app.classroom.MODES)")
    following = param.Boolean(False)
    token = param.String("", doc="the teacher link's token: on the teacher's page only")
    census = param.Dict(default={}, doc="the teacher's picture: counts and histograms (app.class_link)")
    pick = param.Selector(default=PICTURED[0], objects=list(PICTURED), doc="the control the picture shows")
    pictured = param.List(default=list(PICTURED))
    grace = param.Number(0.0, doc="seconds a class waits for its teacher's page to come back")

    def __init__(self, on_msg=None, **params):
        super().__init__(**params)
        self._on_msg = on_msg

    def _handle_msg(self, data):
        if isinstance(data, dict) and self._on_msg is not None:
            self._on_msg(data)

    _esm = (Path(__file__).parent / "js" / "classbox.js").read_text()
    _stylesheets = ["""
:host { display: block; font-size: 13px; color: var(--design-background-text-color, inherit); }
.sph1d-class { display: flex; flex-direction: column; gap: 6px; padding: 6px 10px;
  border: 1px solid rgba(128, 128, 128, 0.35); border-radius: 4px; margin: 4px 0; }
.join { display: flex; align-items: center; gap: 6px; }
.join input { flex: 1 1 80px; min-width: 0; font: inherit; padding: 5px 6px; text-transform: uppercase;
  border: 1px solid rgba(128, 128, 128, 0.6); border-radius: 4px; }
.teach { font-size: 12px; white-space: nowrap; color: inherit; opacity: 0.8; }
button { font: inherit; padding: 5px 10px; border-radius: 4px; cursor: pointer; color: inherit;
  border: 1px solid rgba(128, 128, 128, 0.6); background: rgba(128, 128, 128, 0.1); }
button.primary { background: var(--design-primary-color, #0072b5); border-color: transparent; color: #fff; }
button:disabled { opacity: 0.55; cursor: not-allowed; }
.line { font-weight: 600; }
.code { font-size: 15px; }
.code-value { font-size: 34px; font-weight: 700; letter-spacing: 0.12em; font-variant-numeric: tabular-nums; }
.where { font-size: 11px; opacity: 0.8; word-break: break-all; }
.modes { display: flex; }
.modes button { flex: 1 1 0; border-radius: 0; margin-left: -1px; padding: 5px 4px; }
.modes button:first-child { border-radius: 4px 0 0 4px; }
.modes button:last-child { border-radius: 0 4px 4px 0; }
.modes button.on { background: rgba(128, 128, 128, 0.35); font-weight: 600; }
.row { display: flex; gap: 8px; flex-wrap: wrap; }
.pick { font: inherit; padding: 4px; border-radius: 4px; border: 1px solid rgba(128, 128, 128, 0.6); }
.chart-title { font-weight: 600; margin-top: 4px; }
.bar-row { display: flex; align-items: center; gap: 6px; font-size: 12px; font-variant-numeric: tabular-nums; }
.bar-label { flex: 0 0 96px; text-align: right; }
.bar { display: inline-block; height: 12px; background: var(--design-primary-color, #0072b5); border-radius: 2px; }
.bar-n { font-weight: 600; }
"""]
