"""The sidebar of the explorer's page: what each control is, in the order of its sections.

``control_spec`` lists the controls for app.controls (one component draws them
all); a tip for each says what it means. The texts under some controls (the
case's description, the materials table) follow the values (``_derive``).
"""

import functools
import html

import panel as pn
import param

from solver import DESCRIPTIONS, load_case
from solver.materials import MATERIALS

from .bodies import BODIES, BODY_TITLES
from .class_box import ClassBox
from .controls import Controls
from .lessons import LESSONS
from .player import Exports

_NUMBERS = {4: "Four", 5: "Five", 6: "Six", 7: "Seven", 8: "Eight"}

SIDEBAR_WIDTH = 320
FIGURE_HEIGHT = 245
TIPS = {
    "rho0": "Reference density of this body's material, where its pressure is zero (units of the "
            "projectile's density).",
    "ca": "Cauchy number Ca = rho0 u_impact^2 / K: the impact's kinetic energy over the material's "
          "stiffness K. Large Ca: a soft material, strongly compressed.",
    "material": "A material of the library in physical units: rho0 and Ca then follow from the impact "
                "speed (paper eq. 6).",
    "eos": "The paper's linear law p = c^2 (rho - rho0), or Mie-Gruneisen on the material's measured "
           "shock Hugoniot Us = c0 + s up: real metals stiffen as they are compressed, and the heat a "
           "shock leaves raises their pressure (gamma0).",
    "density_term": "Switch the paper's new term (eq. 22) on, or run standard SPH.",
    "show_reference": "Overlay the Godunov reference: the same problem solved on a fine grid with the "
                      "exact Riemann solver at every cell face.",
    "side_by_side": "Run a second run beside this one: the other setting of the new term (the paper's "
                    "Fig. 3 against Fig. 4), or the other method.",
    "method": "The paper's SPH (density from the continuity equation, with its new term), or the Riemann "
              "SPH (density from the particle spacing; each pair pushed by the contact pressure of a "
              "Riemann problem between them).",
    "twin": "What the run beside changes: the new term, the method, or the equation of state (eos: "
            "the linear law beside the real Hugoniots).",
    "n_per_length": "Particles per unit length: resolution; the run time grows with it.",
    "t_end": "How long to simulate, in units of L / u_impact.",
    "dt": "Fixed time step (paper: 1e-4); too large and the run goes unstable and says so.",
    "time_step": "A fixed dt, or one from the CFL bound (eq. 19) with the omega below.",
    "preset": ("The paper's cases: its test case (Table 2), with a gap, and four real shields; and a plate "
               "impact of Al 2024 with strength and spall at 0.8 km/s, whose rear face a VISAR would record."),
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
    return {"title": BODY_TITLES[body], "name": f"section_{body}", "open": body == "layer2", "items": [
        _select(explorer, f"material_{body}", "material", TIPS["material"]),
        _slider(explorer, f"rho0_{body}", "density rho0", 3),
        _slider(explorer, f"ca_{body}", "Cauchy number Ca", 3),
        {"kind": "radio", "name": f"eos_{body}", "label": "equation of state", "tip": TIPS["eos"],
         "options": list(explorer.param[f"eos_{body}"].objects)},
        _slider(explorer, f"s_{body}", "Hugoniot slope s", 3),
        _slider(explorer, f"gamma0_{body}", "Gruneisen gamma0", 2)]}


def _law(values, b):
    key = values[f"material_{b}"]
    if key != "custom" and MATERIALS[key].hugoniot is None:
        return "linear: no open Us-up fit found"
    if values[f"eos_{b}"] == "linear":
        return "linear"
    return f"Mie-Gruneisen, s {values[f's_{b}']:.3f}, gamma0 {values[f'gamma0_{b}']:.2f}"


@functools.lru_cache
def _n_bodies(case):
    """How many bodies (the projectile and the layers) case ``case`` has."""
    return len(load_case(case).bodies)


def materials_table(explorer, values):
    """The bodies' materials, rho0, Ca, sound speed at rest c = Ca^-1/2 (c0 of a
    Hugoniot), impedance Z = rho0 c and equation of state (HTML)."""
    rows = []
    for b in BODIES[:_n_bodies(values["preset"])]:
        rho0, ca, key = values[f"rho0_{b}"], values[f"ca_{b}"], values[f"material_{b}"]
        name = MATERIALS[key].label if key != "custom" else (explorer._names.get(b) or "custom")
        c = ca ** -0.5
        rows.append(f"<tr><td>{html.escape(BODY_TITLES[b].replace('Target ', ''))}</td><td>{html.escape(name)}</td>"
                    f"<td>{rho0:.4f}</td><td>{ca:.3f}</td><td>{c:.3f}</td><td>{rho0 * c:.3f}</td>"
                    f"<td>{html.escape(_law(values, b))}</td></tr>")
    return ("<table><tr><th>body</th><th>material</th><th>rho0</th><th>Ca</th><th>c</th><th>Z</th><th>EoS</th></tr>"
            + "".join(rows) + "</table>")


def _derive(explorer):
    """(disabled, texts) of the controls' values: a library material fixes rho0, Ca, s
    and gamma0 (a material without a Hugoniot also its linear law); s and gamma0 apply to
    the Mie-Gruneisen law; a body the case does not have is hidden (its section's name);
    the case's description and the materials table follow the values."""
    def derive(values):
        n_bodies = _n_bodies(values["preset"])
        off = [f"section_{b}" for b in BODIES[n_bodies:]]
        for b in BODIES[:n_bodies]:
            key = values[f"material_{b}"]
            if key != "custom":
                off += [f"{k}_{b}" for k in ("rho0", "ca", "s", "gamma0")]
                if MATERIALS[key].hugoniot is None:
                    off.append(f"eos_{b}")
            elif values[f"eos_{b}"] == "linear":
                off += [f"s_{b}", f"gamma0_{b}"]
        return off, {"describe": html.escape(DESCRIPTIONS[values["preset"]]),
                     "materials": materials_table(explorer, values), "lesson_caption": lesson_html(explorer.lesson)}
    return derive


def lesson_html(k):
    """Step ``k``'s title and caption (HTML; empty for 0), shown in the Lesson section
    beside the plots on a screen wider than a phone's, so that on a projector the caption
    pushes no plot below the fold (app.page shows it above the plots on a phone)."""
    if not k:
        return ""
    step = LESSONS[k - 1]
    return f'<p class="lesson-title">{html.escape(step["title"])}</p><p>{html.escape(step["caption"])}</p>'


def control_spec(explorer):
    """The sidebar's sections of controls, top to bottom (app.controls.Controls.spec)."""
    lesson = {"title": "Lesson", "open": True, "items": [
        {"kind": "buttons", "buttons": [
            {"name": "previous", "label": "◀ back", "tip": "the previous lesson step"},
            {"name": "next", "label": "next ▶", "primary": True,
             "tip": "the next lesson step: sets the controls and the URL"}]},
        {"kind": "text", "name": "lesson_caption"},
        {"kind": "note", "html": f"{_NUMBERS[len(LESSONS)]} steps through the physics, each with a caption above "
                                 "the plots and its own URL: click <em>next</em>."}]}
    method = {"title": None, "items": [
        _select(explorer, "preset", "case", TIPS["preset"]),
        {"kind": "text", "name": "describe"},
        {"kind": "radio", "name": "method", "label": "method", "tip": TIPS["method"],
         "options": list(explorer.param.method.objects)},
        _check(explorer, "density_term", "new density term (eq. 22)"),
        _check(explorer, "show_reference", "show the Godunov reference (exact Riemann faces)"),
        _check(explorer, "side_by_side", "side by side"),
        {"kind": "radio", "name": "twin", "label": "beside it: the other", "tip": TIPS["twin"],
         "options": list(explorer.param.twin.objects)},
        _slider(explorer, "alpha_rho", "alpha_rho"),
        _slider(explorer, "gap", "gap")]}
    physical = {"title": "Materials in physical units", "items": [
        _slider(explorer, "impact_speed", "impact speed (km/s)", 1),
        _slider(explorer, "reference_density", "projectile density (kg/m3)", 0),
        _slider(explorer, "spall_strength", "spall strength (GPa)", 1),
        _check(explorer, "strength", "strength (library metals: G0, Y0)"),
        _check(explorer, "fracture", "spall fracture of the target"),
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
    """The sidebar: the controls (one component, app.controls) and the exports (the
    player answers them: it knows the playhead)."""
    form = Controls(explorer, control_spec(explorer), derive=_derive(explorer), refuse=explorer.refuse,
                    setter=explorer.set_from_page, also=("lesson",),
                    clicks={"previous": explorer.previous_lesson, "next": explorer.next_lesson},
                    dark=pn.config.theme == "dark", sizing_mode="stretch_width", margin=(4, 0),
                    css_classes=["sph1d-form-pane"])
    box = ClassBox(on_msg=explorer.class_link.take, sizing_mode="stretch_width", margin=(4, 0))
    explorer.class_link.attach(box, form)
    return pn.Column(
        box, form, pn.pane.Markdown("**Export** (PNG: toolbar of each plot)", margin=(8, 10, 0, 10)),
        Exports(sizing_mode="stretch_width"), sizing_mode="stretch_width", css_classes=["sph1d-controls"])


