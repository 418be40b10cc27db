"""The wave readouts of a finished run as HTML tables (pure: Readouts in, text out).

Pressures in the solver's units (rho_ref u_impact^2) and, when the bodies are
library materials at the set impact speed, also in GPa; with those, the most
negative pressure is compared with the spall strength the user sets.
"""

import html
import math

from solver.materials import MATERIALS

_STYLE = ("<style>.sph1d-readouts{overflow-x:auto;max-width:100%}"
          ".sph1d-readouts table{border-collapse:collapse;font-size:12px;margin:4px 0 10px}"
          ".sph1d-readouts td,.sph1d-readouts th{padding:2px 7px;border-bottom:1px solid #8884;"
          "text-align:right}.sph1d-readouts td:first-child,.sph1d-readouts th:first-child{text-align:left}"
          ".sph1d-spall{color:#c62828;font-weight:bold}</style>")


def _num(v, spec="{:.4f}"):
    return "–" if v is None or (isinstance(v, float) and math.isnan(v)) else spec.format(v)


def _gpa(p, scale):
    return "" if scale is None or p is None else f" ({p * scale:.1f} GPa)"


def _table(head, rows):
    out = ["<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>"]
    out += ["<tr>" + "".join(f"<td>{c}</td>" for c in row) + "</tr>" for row in rows]
    return "".join(out) + "</table>"


def rear_spall_gpa(r, gpa_per_unit, bulk=False):
    """The spall strength the rear face's pullback reads, rho0 c du / 2 (GPa) with the last
    layer's c_L if it has strength (``bulk``: its bulk c0 all the same), else its bulk c0
    (docs/methods.md, "Spall")."""
    peak, dip = r.rear_pullback
    body = r.rear_body
    c = body.c_longitudinal if body.strong and not bulk else body.c
    return body.rho0 * c * (peak - dip) / 2 * gpa_per_unit


def _pullback_html(r, gpa_per_unit, spall_gpa):
    """What the rear face's pullback reads: with strength by c_L and by c0 (the readout's
    figure is c_L's), beside the strength set and the material's measured range."""
    peak, dip = r.rear_pullback
    body = r.rear_body
    text = (f" The rear face's pullback, du = {peak - dip:.3f} (units of the impact speed), reads a spall "
            f"strength rho0 c du / 2 = {rear_spall_gpa(r, gpa_per_unit):.2f} GPa")
    if body.strong:
        text += f" with c = c_L ({rear_spall_gpa(r, gpa_per_unit, bulk=True):.2f} GPa with the bulk c0)"
    text += f" against the {spall_gpa:g} GPa set" if spall_gpa is not None else ""
    measured = MATERIALS[body.name].spall if body.name in MATERIALS else None
    if measured is not None:
        text += (f"; {html.escape(MATERIALS[body.name].label)} spalls at {measured.low:g}-{measured.high:g} GPa "
                 f"in plate impacts ({html.escape(measured.source)})")
    return text + "."


def readouts_html(r, gpa_per_unit=None, spall_gpa=None):
    """HTML of solver.readouts.Readouts ``r``. ``gpa_per_unit``: GPa per pressure
    unit when the materials are physical, else None (no spall verdict then)."""
    rows = []
    for cr in r.crossings:
        c, tr, rf = cr.crossing, cr.transmitted, cr.reflected
        free = c.ahead < 0
        rows.append([
            html.escape(c.name), f"{c.t:.3f}", c.reflected,
            _num(c.p) + _gpa(c.p, gpa_per_unit), _num(c.acoustic_p),
            "–" if free else _num(tr.p if tr else None),
            _num(c.reflected_jump, "{:+.4f}"), _num(c.acoustic_jump, "{:+.4f}"),
            "–" if free else _num((rf.p - c.incident_p) if rf else None, "{:+.4f}"),
            _num(c.u, "{:+.4f}"), _num((rf if free else tr).u if (rf if free else tr) else None, "{:+.4f}"),
        ])
    waves = _table(["crossing", "t", "reflected", "p* exact", "acoustic", "SPH",
                    "reflected Δp exact", "acoustic", "SPH", "u* exact", "u SPH"], rows)
    arrivals = _table(["gauge", "arrival predicted", "arrival SPH"],
                      [[g, _num(pred, "{:.3f}"), _num(meas, "{:.3f}")] for g, (pred, meas) in r.arrivals.items()])
    peaks = _table(["body", "peak p"], [[html.escape(k), _num(v) + _gpa(v, gpa_per_unit)]
                                        for k, v in r.peak_p.items()])
    t = r.tension
    tension = (f"Most negative pressure (tension): {t.p:.4f}{_gpa(t.p, gpa_per_unit)} at t = {t.t:.3f}, "
               f"x = {t.x:.3f}, in the {html.escape(t.body)}.")
    if r.cracks:
        first = r.cracks[0]
        tension += (f' <span class="sph1d-spall">Spalled at x = {first.x:.3f}, t = {first.t:.3f} in the '
                    f'{html.escape(first.body)} (its material from x = {first.x0:.3f} at t = 0)'
                    + (f", {len(r.cracks)} cracks in all" if len(r.cracks) > 1 else "") + ".</span>")
        if r.rear_pullback is not None and r.rear_pullback[1] is not None and gpa_per_unit is not None:
            tension += _pullback_html(r, gpa_per_unit, spall_gpa)
    elif gpa_per_unit is not None and spall_gpa is not None:
        if -t.p * gpa_per_unit > spall_gpa:
            tension += (f' <span class="sph1d-spall">Spall: the tension exceeds the spall strength '
                        f'{spall_gpa:g} GPa.</span>')
        else:
            tension += f" Below the spall strength {spall_gpa:g} GPa: no spall."
    else:
        tension += " (Spall needs physical materials: choose library materials.)"
    impulse = f"Impulse taken up by the last layer by the end: {r.impulse:.4f} (momentum per unit area)."
    return (f'<div class="sph1d-readouts">{_STYLE}<b>The lead shock at each boundary</b> '
            f"(exact impedance match, linear acoustics, and what the SPH run shows once the wave has passed)"
            f"{waves}<b>Arrival of the lead shock at the gauges</b>{arrivals}{peaks}<p>{tension}</p>"
            f"<p>{impulse}</p></div>")


def beside_html(runs):
    """The transmitted pressure at each boundary for each run shown ((label, Readouts)
    pairs: the run and its twin), against the exact impedance match."""
    first = runs[0][1]
    rows = []
    for k, cr in enumerate(first.crossings):
        if cr.crossing.ahead < 0:
            continue
        row = [html.escape(cr.crossing.name), _num(cr.crossing.p)]
        for _, r in runs:
            tr = r.crossings[k].transmitted
            row.append("–" if tr is None else f"{tr.p:.4f} ({100 * (tr.p / cr.crossing.p - 1):+.2f}%)")
        rows.append(row)
    head = ["boundary", "p* exact"] + [f"SPH: {label}" for label, _ in runs]
    return "<b>Transmitted pressure, side by side</b>" + _table(head, rows)


_LINE_COLOURS = ("#1f77b4", "#d62728", "#2ca02c")


def _sparkline(series, width=260, height=60):
    """An inline SVG of each (t, y) series over a shared box, y from its extremes."""
    ys = [y for _, y in series]
    lo, hi = min(float(y.min()) for y in ys), max(float(y.max()) for y in ys)
    span = hi - lo or 1.0
    t_end = max(float(t[-1]) for t, _ in series) or 1.0
    lines = []
    for (t, y), colour in zip(series, _LINE_COLOURS):
        pts = " ".join(f"{width * ti / t_end:.1f},{height - 2 - (height - 4) * (yi - lo) / span:.1f}"
                       for ti, yi in zip(t, y))
        lines.append(f'<polyline fill="none" stroke="{colour}" stroke-width="1.5" points="{pts}"/>')
    return (f'<svg width="{width}" height="{height}" viewBox="0 0 {width} {height}" role="img" '
            f'aria-label="energy over time">{"".join(lines)}</svg>')


def conservation_html(runs):
    """Mass, momentum and energy of each run over time ((label, Result.diagnostics) pairs):
    the largest drift of mass, momentum and total energy (kinetic + internal, which each
    method's energy equation conserves), and the heat the shocks left behind (internal
    energy less what the bodies store reversibly), with heat(t)/E(0) drawn for each run."""
    rows, series = [], []
    for (label, d), colour in zip(runs, _LINE_COLOURS):
        mass, mom, total, heat = d["mass"], d["momentum"], d["total_energy"], d["heat"]
        e0 = max(total[0], 1e-300)
        scale = math.sqrt(2.0 * mass[0] * max(d["kinetic_energy"][0], 1e-300))  # a momentum of the run
        rows.append([f'<span style="color:{colour}">■</span> {html.escape(label)}',
                     f"{abs(mass - mass[0]).max() / mass[0]:.1e}", f"{abs(mom - mom[0]).max() / scale:.1e}",
                     f"{abs(total - total[0]).max() / e0:.1e}", f"{100 * heat[-1] / e0:.2f}%"])
        series.append((d["t"], heat / e0))
    head = ["run", "mass drift", "momentum drift", "energy drift", "heat left by the shocks"]
    return ("<b>Conservation</b> (drifts relative to the mass, the momentum sqrt(2 M E_kin) and the "
            "energy E = kinetic + internal; heat: the internal energy the shocks left, beyond what the "
            "materials store elastically, as a share of E)" + _table(head, rows)
            + f"<div>heat(t) / E, t from 0 to {float(runs[0][1]['t'][-1]):.2f}</div>" + _sparkline(series))


def runs_html(runs, gpa_per_unit, spall_gpa):
    """The readouts of the run on show and of the one beside it (``runs``: [(label,
    record)], the shown run first): the first's readouts, both methods' transmitted
    pressures side by side, each run's conservation. Kept on the first record: the pages
    that show it (a class) build it once."""
    rec = runs[0][1]
    key = (gpa_per_unit, spall_gpa, tuple((label, r.run_id) for label, r in runs))
    if key not in rec.html:
        text = readouts_html(rec.readouts, gpa_per_unit, spall_gpa)
        if len(runs) > 1:
            text += beside_html([(label, r.readouts) for label, r in runs])
        rec.html[key] = text + conservation_html([(label, r.result.diagnostics) for label, r in runs])
    return rec.html[key]
