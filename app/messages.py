"""The messages between the server and the page's player (app/js/runs.js takes them,
app/js/player.js sends the page's): the one place their fields are named.

To the page (``Player.send``; built here, by app.runs, app.session and app.player):
- ``run``: a run begins for a role (``main``, ``twin`` or ``ref``): ``meta`` (what the
  page needs to draw it: particles per body, colours, names, gauges, axis ranges, t_end,
  frame_dt, the page's query) and its first ``chunks`` (app.wire), ``done`` once it has
  ended ({"text": the status line, "readouts": HTML}); (a link's moment is not a
  message: the Player's ``moment`` parameter);
- ``chunk``: more ``chunks`` of the role's run, maybe its ``done``; ``resent`` when sent
  again after the page said what it lacks;
- ``status``: a line for the status bar; ``clear``: a role no longer shown;
- ``url``: the page's query; ``readouts``: the wave readouts' HTML; ``file``: an export
  to download (``name``, ``text``);
- ``clock``: a following page's playhead, the teacher's (``t``, ``playing``, ``speed``;
  app.class_link).

From the page (``Player._handle_msg``):
- ``hello``: per role the id of the run it already has (or null);
- ``have``: per role [run id, frames it has from the first without a gap, has the end],
  when a run it shows is incomplete and nothing has come for a while
  (app.runs.RunControl.resume sends the rest);
- ``export``: what to export, with ``time``, the playhead;
- ``clock``: the teacher's page's playhead ({``t``, ``playing``, ``speed``}), sent when
  it plays, pauses, is scrubbed, stepped or sped, or a new run begins (its Player's
  ``lead``).
"""

import numpy as np

from solver.export import material_labels
from solver.simulate import body_names

from . import figures, wire

#: the runs a page shows: its own, the one beside it, the Godunov reference
ROLES = ("main", "twin", "ref")


def run(role, run_id, meta, chunks=(), done=None):
    """A run begins for ``role``."""
    msg = {"kind": "run", "role": role, "run": run_id, "meta": meta, "chunks": list(chunks)}
    if done is not None:
        msg["done"] = done
    return msg


def chunk(role, run_id, chunks=(), done=None, resent=False):
    """More of ``role``'s run."""
    msg = {"kind": "chunk", "role": role, "run": run_id, "chunks": list(chunks)}
    if done is not None:
        msg["done"] = done
    if resent:
        msg["resent"] = True
    return msg


def status(role, text):
    return {"kind": "status", "role": role, "text": text}


def clear(role):
    return {"kind": "clear", "role": role}


def url(query):
    return {"kind": "url", "query": query}


def readouts(html):
    return {"kind": "readouts", "html": html}


def file(name, text):
    return {"kind": "file", "name": name, "text": text}


def clock(state):
    """A following page's playhead: the teacher's, now (app.classroom.Class.clock_now)."""
    return {"kind": "clock", "t": float(state["t"]), "playing": bool(state["playing"]), "speed": state["speed"]}


def meta(role, rec, query=None):
    """What the page needs to draw record ``rec`` for ``role`` (a ``run`` message's
    ``meta``); ``query``: the page's address for its main run."""
    cfg = rec.config
    if role == "ref":
        return {"n": rec.result.n_cells, "frames": len(rec.result.times), "gauges": list(cfg.gauge_names),
                "t_end": cfg.t_end, "frame_dt": cfg.frame_dt}
    colors = figures.material_colors(cfg)
    names = list(material_labels(cfg, range(len(cfg.bodies))))
    counts = cfg.body_counts()
    out = {"n": cfg.n_particles, "counts": counts, "ends": np.cumsum(counts)[:-1].tolist(),
           "materials": names, "colors": [colors[m] for m in names], "layers": list(body_names(cfg)),
           "gauges": list(cfg.gauge_names) + [wire.REAR], "t_end": cfg.t_end, "frame_dt": cfg.frame_dt,
           "frames": int(round(cfg.t_end / cfg.frame_dt)) + 2}
    if query is not None:
        out["query"] = query
    return out
