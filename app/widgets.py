"""The explorer's page: controls built from the Explorer's parameters, plots from app.plots."""

import panel as pn
import param

from solver import DESCRIPTIONS
from solver.materials import MATERIALS

from .state import BODIES, BODY_TITLES

SIDEBAR_WIDTH = 330


def _slider(explorer, pname, **kw):
    """A slider applied on release (throttled), as every control of the run is."""
    p = explorer.param[pname]
    cls = pn.widgets.IntSlider if isinstance(p, param.Integer) else pn.widgets.FloatSlider
    return cls.from_param(p, throttled=True, sizing_mode="stretch_width", **kw)


def _body_card(explorer, body):
    material = pn.widgets.Select.from_param(explorer.param[f"material_{body}"], name="material",
                                            sizing_mode="stretch_width")
    rho0 = _slider(explorer, f"rho0_{body}", name="density rho0", format="0.000")
    ca = _slider(explorer, f"ca_{body}", name="Cauchy number Ca", format="0.000")

    def lock(event=None):  # a library material fixes rho0 and Ca
        custom = getattr(explorer, f"material_{body}") == "custom"
        rho0.disabled = ca.disabled = not custom

    explorer.param.watch(lock, f"material_{body}")
    lock()
    return pn.Card(material, rho0, ca, title=BODY_TITLES[body], collapsed=body != "layer2",
                   sizing_mode="stretch_width", margin=(4, 0))


def _materials_table(explorer):
    def table(*_):
        rows = ["| body | material | rho0 | Ca | c | Z |", "|---|---|---|---|---|---|"]
        for b in BODIES:
            rho0, ca = getattr(explorer, f"rho0_{b}"), getattr(explorer, f"ca_{b}")
            key = getattr(explorer, f"material_{b}")
            name = MATERIALS[key].label if key != "custom" else (explorer._names.get(b) or "custom")
            c = ca ** -0.5
            rows.append(f"| {BODY_TITLES[b].replace('Target ', '')} | {name} | {rho0:.4f} | {ca:.3f} "
                        f"| {c:.3f} | {rho0 * c:.3f} |")
        return "\n".join(rows)
    deps = [explorer.param[f"{k}_{b}"] for b in BODIES for k in ("material", "rho0", "ca")]
    return pn.pane.Markdown(pn.bind(table, *deps), sizing_mode="stretch_width",
                            styles={"font-size": "12px"})


def controls(explorer):
    preset = pn.widgets.Select.from_param(explorer.param.preset, name="case (paper presets)",
                                          sizing_mode="stretch_width")
    describe = pn.pane.Markdown(pn.bind(lambda p: DESCRIPTIONS[p], explorer.param.preset),
                                styles={"font-size": "12px"}, margin=(0, 10))
    method = pn.Column(
        pn.widgets.Checkbox.from_param(explorer.param.density_term, name="new density term (eq. 22)"),
        pn.widgets.Checkbox.from_param(explorer.param.show_reference,
                                       name="show the Godunov reference (exact Riemann faces)"),
        pn.widgets.Checkbox.from_param(explorer.param.side_by_side,
                                       name="side by side: the other setting of the new term"),
        _slider(explorer, "alpha_rho", name="alpha_rho", format="0.00"),
        _slider(explorer, "gap", name="gap", format="0.00"),
        sizing_mode="stretch_width")
    physical = pn.Card(
        _slider(explorer, "impact_speed", name="impact speed (km/s)"),
        _slider(explorer, "reference_density", name="projectile density (kg/m3)"),
        _materials_table(explorer),
        title="Materials in physical units", collapsed=True, sizing_mode="stretch_width")
    advanced = pn.Card(
        _slider(explorer, "n_per_length", name="particles per unit length"),
        _slider(explorer, "t_end", name="end time", format="0.00"),
        pn.widgets.Select.from_param(explorer.param.kernel, sizing_mode="stretch_width"),
        pn.widgets.RadioButtonGroup.from_param(explorer.param.time_step, sizing_mode="stretch_width"),
        pn.widgets.FloatInput.from_param(explorer.param.dt, name="dt (fixed)", step=1e-5,
                                         format="0.000000", sizing_mode="stretch_width"),
        _slider(explorer, "omega", name="CFL omega", format="0.00"),
        title="Advanced", collapsed=True, sizing_mode="stretch_width")
    gauges = pn.widgets.FileDownload(callback=explorer.gauges_csv, filename="gauges.csv",
                                     label="gauge histories (CSV)", button_type="light",
                                     sizing_mode="stretch_width")
    profiles = pn.widgets.FileDownload(callback=explorer.profiles_csv, filename="profiles.csv",
                                       label="profiles at the playhead (CSV)", button_type="light",
                                       sizing_mode="stretch_width")
    return pn.Column(
        "## sph1d explorer", preset, describe, method,
        *[_body_card(explorer, b) for b in BODIES], physical, advanced,
        pn.pane.Markdown("**Export** (PNG: toolbar of each plot)", margin=(8, 10, 0, 10)),
        gauges, profiles, width=SIDEBAR_WIDTH, css_classes=["sph1d-controls"])


def playback(explorer):
    play = pn.widgets.Toggle.from_param(explorer.param.playing, name="▶ play / ❚❚ pause", width=130)
    again = pn.widgets.Button(name="⟲ restart", width=90)
    again.on_click(explorer.restart_playback)
    speed = pn.widgets.FloatSlider.from_param(explorer.param.speed, name="speed (t per s)", width=180)
    scrub = pn.widgets.FloatSlider.from_param(explorer.param.time, name="time", throttled=True,
                                              format="0.0000", width=420)
    progress = pn.indicators.Progress.from_param(explorer.param.progress, width=200, max=100,
                                                 bar_color="primary")
    status = pn.pane.Str(explorer.param.status, styles={"font-size": "12px"}, width=520,
                         css_classes=["sph1d-status"])
    shown = pn.pane.Str(explorer.param.shown_time, styles={"font-size": "14px", "font-weight": "bold"},
                        width=110, css_classes=["sph1d-time"])
    return pn.Row(play, again, speed, scrub, shown, progress, status)


def build_layout(explorer):
    """Page: playback bar on top, then controls | profiles | gauges and compare.

    The profile grid (a Bokeh GridPlot) sits directly in the top Row: nested
    in a Column inside a Row, its figures never finish their layout with
    Panel 1.9 / Bokeh 3.9, the browser never reports the document ready and
    Panel then drops every update (found by bisection; see NOTES).
    """
    live = explorer.live
    figs = live.figures
    profiles = pn.Column(*(pn.pane.Bokeh(figs[q], margin=(0, 5)) for q in ("rho", "p", "u")),
                         css_classes=["sph1d-profiles"])
    gauge_pane = pn.pane.Bokeh(live.gauge_figure, css_classes=["sph1d-gauges"])
    pick = pn.widgets.CheckBoxGroup.from_param(explorer.param.compare_cases, inline=True, width=620)
    go = pn.widgets.Button(name="compare", button_type="primary", width=120)
    go.on_click(explorer.run_compare)
    compare_block = pn.Column(
        pn.pane.Markdown("### Compare configurations\nGauge histories of several configurations, "
                         "computed in the background (the paper's Figs. 6-8 by default).", width=640),
        pick, pn.Row(go, pn.pane.Str(explorer.param.compare_status, width=500)),
        *live.compare_panes)
    legend = pn.Row(pn.pane.HTML(explorer.param.legend, margin=(0, 10)),
                    pn.pane.Str(explorer.param.reference_text, css_classes=["sph1d-reference"]))
    alert = pn.pane.Alert(explorer.param.message, alert_type="warning", width=1300,
                          visible=pn.bind(bool, explorer.param.message), css_classes=["sph1d-message"])
    main = pn.Column(playback(explorer), alert, legend,
                     pn.Row(controls(explorer), profiles, pn.Column(live.twin_pane, gauge_pane, live.xt_pane,
                                                                    compare_block)))
    tabs = pn.Tabs(("Explorer", main), ("Study", explorer.study.panel()), css_classes=["sph1d-tabs"])
    explorer.study.tabs = tabs  # a clicked map cell switches back to the explorer
    return tabs
