"""The explorer's page: a VanillaTemplate (header, sidebar of controls, responsive
main area) built from an Explorer's parameters and figures (app.state never
imports this module, nor this one app.state).

Main area, top to bottom: the playback bar, the density, pressure and velocity
profiles and the gauge histories (two per row from ~900 px, so all four fit a
1280x720 projector; one column on a phone), the p-u plane and the side-by-side
twin, then tabs for the readouts, the x-t diagram, Compare and Study.

Built cheaply, because a class opens the page in the same minute: the sidebar's
controls are one component (app.controls), and what is not in view is built
when first shown: the x-t diagram, Compare and Study when their tab is first
opened, the twin when switched on (app.live).
"""

import html

import panel as pn
import param
from bokeh.embed import bundle as _bundle
from panel.io import resources as _resources
from panel.io import server as _server
from panel.template import base as _template_base

from solver import DESCRIPTIONS
from solver.materials import MATERIALS

from .bodies import BODIES, BODY_TITLES
from .controls import Controls
from .keys import SHORTCUTS, Keys
from .live import cell

SIDEBAR_WIDTH = 320
FIGURE_HEIGHT = 245
TIPS = {
    "rho0": "Reference density of this body's material, where its pressure is zero (units of the "
            "projectile's density).",
    "ca": "Cauchy number Ca = rho0 u_impact^2 / K: the impact's kinetic energy over the material's "
          "stiffness K. Large Ca: a soft material, strongly compressed.",
    "material": "A material of the library in physical units: rho0 and Ca then follow from the impact "
                "speed (paper eq. 6).",
    "density_term": "Switch the paper's new term (eq. 22) on, or run standard SPH.",
    "show_reference": "Overlay the Godunov reference: the same problem solved on a fine grid with the "
                      "exact Riemann solver at every cell face.",
    "side_by_side": "Run the other setting of the new term beside this one (the paper's Fig. 3 against "
                    "Fig. 4).",
    "n_per_length": "Particles per unit length: resolution; the run time grows with it.",
    "t_end": "How long to simulate, in units of L / u_impact.",
    "dt": "Fixed time step (paper: 1e-4); too large and the run goes unstable and says so.",
    "time_step": "A fixed dt, or one from the CFL bound (eq. 19) with the omega below.",
    "preset": "The paper's cases: its test case (Table 2), with a gap, and four real shields.",
    "impact_speed": "Impact speed in km/s: sets rho0 and Ca of library materials (paper eq. 6).",
    "reference_density": "The projectile's density (kg/m3): the unit of every density.",
    "speed": "Playback speed: simulated time per second of wall time.",
    "time": "The playhead: drag to see any computed frame.",
}


def _tip(explorer, pname):
    return TIPS.get(pname) or TIPS.get(pname.split("_")[0]) or explorer.param[pname].doc


def _slider(explorer, pname, label, digits=2):
    """A slider over the parameter's bounds and step, applied on release (app.controls)."""
    p = explorer.param[pname]
    return {"kind": "slider", "name": pname, "label": label, "tip": _tip(explorer, pname), "min": p.bounds[0],
            "max": p.bounds[1], "step": p.step, "digits": digits, "integer": isinstance(p, param.Integer)}


def _check(explorer, pname, label):
    return {"kind": "check", "name": pname, "label": label, "tip": _tip(explorer, pname)}


def _select(explorer, pname, label, tip=None):
    return {"kind": "select", "name": pname, "label": label, "tip": tip or _tip(explorer, pname),
            "options": list(explorer.param[pname].objects)}


def _body_section(explorer, body):
    return {"title": BODY_TITLES[body], "open": body == "layer2", "items": [
        _select(explorer, f"material_{body}", "material", TIPS["material"]),
        _slider(explorer, f"rho0_{body}", "density rho0", 3),
        _slider(explorer, f"ca_{body}", "Cauchy number Ca", 3)]}


def materials_table(explorer, values):
    """The bodies' materials, rho0, Ca, sound speed c = Ca^-1/2 and impedance Z = rho0 c (HTML)."""
    rows = []
    for b in BODIES:
        rho0, ca, key = values[f"rho0_{b}"], values[f"ca_{b}"], values[f"material_{b}"]
        name = MATERIALS[key].label if key != "custom" else (explorer._names.get(b) or "custom")
        c = ca ** -0.5
        rows.append(f"<tr><td>{html.escape(BODY_TITLES[b].replace('Target ', ''))}</td><td>{html.escape(name)}</td>"
                    f"<td>{rho0:.4f}</td><td>{ca:.3f}</td><td>{c:.3f}</td><td>{rho0 * c:.3f}</td></tr>")
    return ("<table><tr><th>body</th><th>material</th><th>rho0</th><th>Ca</th><th>c</th><th>Z</th></tr>"
            + "".join(rows) + "</table>")


def _derive(explorer):
    """(disabled, texts) of the controls' values: a library material fixes rho0 and Ca;
    the case's description and the materials table follow the values."""
    def derive(values):
        off = [f"{k}_{b}" for b in BODIES if values[f"material_{b}"] != "custom" for k in ("rho0", "ca")]
        return off, {"describe": html.escape(DESCRIPTIONS[values["preset"]]),
                     "materials": materials_table(explorer, values)}
    return derive


def control_spec(explorer):
    """The sidebar's sections of controls, top to bottom (app.controls.Controls.spec)."""
    lesson = {"title": "Lesson", "open": True, "items": [
        {"kind": "buttons", "buttons": [
            {"name": "previous", "label": "◀ back", "tip": "the previous lesson step"},
            {"name": "next", "label": "next ▶", "primary": True,
             "tip": "the next lesson step: sets the controls and the URL"}]},
        {"kind": "note", "html": "Four steps through the physics, each with a caption above the plots and its "
                                 "own URL: click <em>next</em>."}]}
    method = {"title": None, "items": [
        _select(explorer, "preset", "case (paper presets)", TIPS["preset"]),
        {"kind": "text", "name": "describe"},
        _check(explorer, "density_term", "new density term (eq. 22)"),
        _check(explorer, "show_reference", "show the Godunov reference (exact Riemann faces)"),
        _check(explorer, "side_by_side", "side by side: the other setting of the new term"),
        _slider(explorer, "alpha_rho", "alpha_rho"),
        _slider(explorer, "gap", "gap")]}
    physical = {"title": "Materials in physical units", "items": [
        _slider(explorer, "impact_speed", "impact speed (km/s)", 1),
        _slider(explorer, "reference_density", "projectile density (kg/m3)", 0),
        _slider(explorer, "spall_strength", "spall strength (GPa)", 1),
        {"kind": "text", "name": "materials"}]}
    dt = explorer.param.dt
    advanced = {"title": "Advanced", "items": [
        _slider(explorer, "n_per_length", "particles per unit length"),
        _slider(explorer, "t_end", "end time"),
        _slider(explorer, "eta", "smoothing eta = h/dx"),
        _select(explorer, "kernel", "kernel"),
        {"kind": "radio", "name": "time_step", "label": "time step", "tip": TIPS["time_step"],
         "options": list(explorer.param.time_step.objects)},
        {"kind": "number", "name": "dt", "label": "dt (fixed)", "tip": TIPS["dt"], "min": dt.bounds[0],
         "max": dt.bounds[1], "step": 1e-5},
        _slider(explorer, "omega", "CFL omega")]}
    return [lesson, method, *[_body_section(explorer, b) for b in BODIES], physical, advanced]


def controls(explorer):
    """The sidebar: the controls (one component, app.controls) and the exports."""
    form = Controls(explorer, control_spec(explorer), derive=_derive(explorer), refuse=explorer.refuse,
                    clicks={"previous": explorer.previous_lesson, "next": explorer.next_lesson},
                    dark=pn.config.theme == "dark", sizing_mode="stretch_width", margin=(4, 0),
                    css_classes=["sph1d-form-pane"])
    gauges = pn.widgets.FileDownload(callback=explorer.gauges_csv, filename="gauges.csv",
                                     label="gauge histories (CSV)", button_type="light",
                                     sizing_mode="stretch_width")
    profiles = pn.widgets.FileDownload(callback=explorer.profiles_csv, filename="profiles.csv",
                                       label="profiles at the playhead (CSV)", button_type="light",
                                       sizing_mode="stretch_width")
    return pn.Column(
        form, pn.pane.Markdown("**Export** (PNG: toolbar of each plot)", margin=(8, 10, 0, 10)),
        gauges, profiles, sizing_mode="stretch_width", css_classes=["sph1d-controls"])


HELP = "### Keyboard shortcuts\n\n" + "\n".join(f"- **{k}**: {v}" for k, v in SHORTCUTS) + (
    "\n\nEvery control shows what it means when you hover the ? beside it.")


def playback(explorer, template):
    play = pn.widgets.Toggle.from_param(explorer.param.playing, name="▶ play / ❚❚ pause", width=130)
    back = pn.widgets.Button(name="◀", width=42, description="one frame back (←)", css_classes=["sph1d-back"])
    fwd = pn.widgets.Button(name="▶", width=42, description="one frame forward (→)", css_classes=["sph1d-fwd"])
    back.on_click(lambda *_: explorer.step(-1))
    fwd.on_click(lambda *_: explorer.step(1))
    again = pn.widgets.Button(name="⟲ restart", width=90, description="play from t = 0")
    again.on_click(explorer.restart_playback)
    speeds = pn.widgets.RadioButtonGroup(options=["slow", "normal", "fast"], value="normal", width=190,
                                         description="playback speed: 0.05, 0.25 or 1 time unit per second")
    speeds.param.watch(lambda e: explorer.set_speed(e.new), "value")
    scrub = pn.widgets.FloatSlider.from_param(explorer.param.time, name="time", throttled=True,
                                              format="0.0000", width=260)
    progress = pn.indicators.Progress.from_param(explorer.param.progress, width=120, max=100,
                                                 bar_color="primary")
    status = pn.pane.Str(explorer.param.status, styles={"font-size": "12px"}, sizing_mode="stretch_width",
                         css_classes=["sph1d-status"], margin=(0, 10))
    shown = pn.pane.Str(explorer.param.shown_time, styles={"font-size": "14px", "font-weight": "bold"},
                        width=100, css_classes=["sph1d-time"])
    helper = pn.widgets.Button(name="?", width=36, description="keyboard shortcuts")
    helper.on_click(lambda *_: template.open_modal())
    keys = Keys(width=0, height=0, margin=0)
    keys.param.watch(lambda e: (template.open_modal() if e.new.startswith("help") else explorer.on_key(e.new)),
                     "press")
    tips = pn.widgets.TooltipIcon(value="Play or pause (space), step one frame (← →), restart, choose the "
                                        "speed; drag the time slider to see any computed frame.")
    bar = pn.FlexBox(play, back, fwd, again, speeds, scrub, shown, progress, helper, tips, keys,
                     flex_wrap="wrap", align_items="center", sizing_mode="stretch_width")
    return pn.Column(bar, status, sizing_mode="stretch_width")


#: the page asks nothing of another host: a classroom may be offline, and a visitor's
#: address is nobody else's business. The Vanilla template links Google's Lato on
#: every page (Panel 1.9 among its stylesheets, 1.10 as its font); the system's own
#: sans-serif font is used instead.
pn.template.VanillaTemplate._resources = {
    group: {k: v for k, v in links.items() if "fonts.googleapis.com" not in v}
    for group, links in pn.template.VanillaTemplate._resources.items()}
#: Panel decides per model whether its stylesheets come from the CDN (use_cdn: Bokeh's
#: "resources" setting, which Panel's own rendering switches for a moment): in some
#: sessions (2 of 5 runs of the layout tests) components linked loading.css from the
#: CDN. The server holds every file: never the CDN.
_resources.use_cdn = _template_base.use_cdn = lambda: False
#: Panel loads MathJax (bokeh-mathjax.min.js, 1.7 MB of the page's 5.9 MB of scripts)
#: whenever a page has a Markdown or HTML pane, whether or not it holds any TeX;
#: Bokeh's own check (a model whose text is TeX) still decides. None of ours is.
_resources._panel_use_mathjax = lambda roots: False


def _lean_bundle(roots, resources, *args, **kwargs):
    """Panel's page scripts without BokehJS's WebGL bundle when no plot of the document
    draws with WebGL (Bokeh's own check; Panel asks for every bundle on a server). The
    explorer draws on canvas: 56 KB fewer compressed bytes per new browser. (The tables
    bundle stays: panel.min.js imports it, and without it the page did not render.)"""
    doc = next((r.document for r in roots if r.document is not None), None)
    if (resources is not None and doc is not None and "bokeh-gl" in resources.components
            and not _bundle._use_gl(doc.models)):
        resources = resources.clone(components=[c for c in resources.components if c != "bokeh-gl"])
    return _lean_bundle.original(roots, resources, *args, **kwargs)


# Panel's own function, also when this module is imported again (a reload wraps it once)
_lean_bundle.original = getattr(_server.bundle_resources, "original", _server.bundle_resources)
_server.bundle_resources = _lean_bundle

SYSTEM_FONT = "system-ui, -apple-system, 'Segoe UI', Roboto, 'Helvetica Neue', Arial, sans-serif"

#: the system's font for the page and the plots (the template's is Lato, from Google);
#: the header's items (the light/dark switch) at its right end;
#: below 760 px (phones) one column, the main area first (the playback bar and
#: the plots on the first screen; the sidebar's ~1,140 px of controls came first
#: and the plots only after them), and the page scrolls as one (the template
#: gives the sidebar and the main area a scroll region each, one screen high: on
#: a phone the sidebar's controls were cut off below the first screen)
PAGE_CSS = f"""
:root {{ --bokeh-base-font: {SYSTEM_FONT}; }}
body, #header .title {{ font-family: {SYSTEM_FONT}; }}
#header-items {{ margin-left: auto; width: auto; flex: 0 0 auto; padding-left: 10px; }}
@media (max-width: 760px) {{
  body, #container {{ height: auto; overflow-y: auto; }}
  #content {{ flex-direction: column; height: auto; overflow: visible; }}
  #sidebar {{ min-width: 100%; max-width: 100%; box-sizing: border-box; height: auto; overflow-y: visible; }}
  #main {{ width: 100%; min-width: 0; box-sizing: border-box; height: auto; overflow-y: visible; order: -1; }}
  #header .title {{ font-size: 17px; white-space: nowrap; overflow: hidden; text-overflow: ellipsis;
                   min-width: 0; flex: 1 1 auto; }}
}}
"""


#: NO_BUSY: the template's busy indicator follows Panel's process-wide ``state.busy``,
#: which any session's browser event flips: every visitor's spinner turned with
#: anyone's slider, each flip was a message to every open page, and a pooled page
#: (app.pool) queued 4 callbacks per visitor until it was handed out. The status
#: line says what runs; the template gets no busy indicator.

#: an inline checkbox group wraps its boxes (the six case names are 690 px wide in one line)
WRAP_CSS = ":host .bk-input-group { flex-wrap: wrap; }"


#: the light/dark switch: the same page (every setting is in its address) loaded again
#: with Panel's ``theme`` key flipped; a dark page dims a projector's room
THEME_JS = """
const url = new URL(window.location.href);
url.searchParams.set('theme', url.searchParams.get('theme') === 'dark' ? 'default' : 'dark');
window.location.href = url.toString();
"""


def theme_switch():
    """The header's light/dark button: it names the theme it switches to."""
    dark = pn.config.theme == "dark"
    switch = pn.widgets.Button(name="☀ light" if dark else "☾ dark", width=80, button_type="light",
                               description="the page in light colours" if dark else
                               "the page in dark colours (projectors)", css_classes=["sph1d-theme"],
                               margin=(0, 10))
    switch.js_on_click(code=THEME_JS)
    return switch


def build_page(explorer):
    """The page of one session's Explorer."""
    live = explorer.live
    figs = live.figures
    template = pn.template.VanillaTemplate(
        title="sph1d · shock waves in layered materials", sidebar_width=SIDEBAR_WIDTH,
        header_background="#1f3a5f", modal=[pn.pane.Markdown(HELP)], raw_css=[PAGE_CSS],
        busy_indicator=None)  # Panel's is process-wide (see NO_BUSY)
    template.header.append(theme_switch())
    grid = pn.FlexBox(*(cell(figs[q]) for q in ("rho", "p", "u")), cell(live.gauge_figure), flex_wrap="wrap",
                      sizing_mode="stretch_width", css_classes=["sph1d-profiles"])
    extra = pn.FlexBox(cell(live.pu_figure), live.twin_pane, flex_wrap="wrap", sizing_mode="stretch_width")
    template.main.append(pn.Column(playback(explorer, template), *_notices(explorer), grid, extra,
                                   _tabs(explorer), sizing_mode="stretch_width"))
    template.sidebar.append(controls(explorer))
    return template


def _tabs(explorer):
    """Readouts, x-t diagram, Compare and Study; all but the first are built when opened."""
    live = explorer.live
    pick = pn.widgets.CheckBoxGroup.from_param(explorer.param.compare_cases, inline=True,
                                               sizing_mode="stretch_width", stylesheets=[WRAP_CSS])
    go = pn.widgets.Button(name="compare", button_type="primary", width=120)
    go.on_click(explorer.run_compare)
    compare_block = pn.Column(
        pn.pane.Markdown("Gauge histories of several configurations, computed in the background "
                         "(the paper's Figs. 6-8 by default)."),
        pick, pn.Row(go, pn.pane.Str(explorer.param.compare_status)), *live.compare_panes,
        sizing_mode="stretch_width")
    readouts = pn.pane.HTML(explorer.param.readouts, sizing_mode="stretch_width",
                            css_classes=["sph1d-readouts-pane"])
    study = pn.Column(sizing_mode="stretch_width")
    tabs = pn.Tabs(("Wave readouts", readouts), ("x-t diagram", live.xt_pane), ("Compare", compare_block),
                   ("Study", study), sizing_mode="stretch_width", css_classes=["sph1d-tabs"])
    build = {1: live.ensure_xt, 2: live.ensure_compare,
             3: lambda: study.objects or study.append(explorer.study.panel())}
    tabs.param.watch(lambda e: build.get(e.new, lambda: None)(), "active")
    explorer.study.tabs = tabs  # a clicked map cell switches back to the first tab
    return tabs


def _notices(explorer):
    """The material colour key, the reference's errors, the warning and the lesson caption."""
    legend = pn.Row(pn.pane.HTML(explorer.param.legend, margin=(0, 10)),
                    pn.pane.Str(explorer.param.reference_text, css_classes=["sph1d-reference"]),
                    sizing_mode="stretch_width")
    alert = pn.pane.Alert(explorer.param.message, alert_type="warning", sizing_mode="stretch_width",
                          visible=pn.bind(bool, explorer.param.message), css_classes=["sph1d-message"])
    lesson = pn.pane.Markdown(explorer.param.lesson_caption, sizing_mode="stretch_width",
                              visible=pn.bind(bool, explorer.param.lesson_caption),
                              css_classes=["sph1d-lesson-main"], styles={"font-size": "13px"})
    return alert, lesson, legend
