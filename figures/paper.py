"""Regenerate the paper's Figs. 3, 4, 5 (test-case profiles at t = 0.2) and
6, 7, 8 (gauge velocities A, B, C of the four real-material cases), each with
the Godunov reference (solver.reference) overlaid, as PNG plus the CSV data
behind each. Used by ``sph1d figures --out DIR``.
"""

import dataclasses
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import solver  # noqa: E402
from solver.export import material_labels  # noqa: E402
from solver.metrics import gauge_l1, profile_l1  # noqa: E402
from solver.reference import reference  # noqa: E402

REAL_CASES = ("al-glass-al", "al-carbon-al", "st-glass-st", "st-carbon-st")
PROFILE_FIGS = {
    3: ("test-case", {"density_term": False}, "Fig. 3: test case, standard SPH, t = 0.2"),
    4: ("test-case", {}, "Fig. 4: test case, alpha_rho = 0.3, t = 0.2"),
    5: ("test-case-gap", {}, "Fig. 5: test case, gap 0.1, alpha_rho = 0.8, t = 0.2"),
}


def _profile_figure(number, out, cells):
    name, change, title = PROFILE_FIGS[number]
    cfg = dataclasses.replace(solver.load_case(name), **change)
    res = solver.simulate(cfg)
    ref = reference(cfg, cells, times=[0.2])
    f = res.frame_at(0.2)
    x, rho, p, u = ref.profile_at(0.2)
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for ax, q, sph, exact, label in ((axes[0], "rho", f.rho, rho, "density"), (axes[1], "p", f.p, p, "pressure")):
        ax.plot(f.x, sph, ".", ms=3, label="SPH")
        ax.plot(x, exact, "k-", lw=1, label="reference")
        ax.set_ylabel(label)
        ax.set_title(f"L1 error {profile_l1(f, ref, q):.4f}", fontsize=9, loc="right")
    axes[0].legend(loc="upper right")
    axes[1].set_xlabel("x")
    fig.suptitle(title)
    fig.tight_layout()
    png = out / f"fig{number}.png"
    fig.savefig(png, dpi=120)
    plt.close(fig)
    labels = material_labels(cfg, res.body)
    rows = ["x,rho,p,u,material,rho_ref,p_ref,u_ref"]
    for k in range(f.x.size):
        rows.append(f"{f.x[k]:.8g},{f.rho[k]:.8g},{f.p[k]:.8g},{f.u[k]:.8g},{labels[k]},"
                    f"{np.interp(f.x[k], x, rho):.8g},{np.interp(f.x[k], x, p):.8g},"
                    f"{np.interp(f.x[k], x, u):.8g}")
    (out / f"fig{number}.csv").write_text("\n".join(rows) + "\n")
    return png


def _gauge_figures(out, cells):
    runs = {}
    for name in REAL_CASES:
        cfg = solver.load_case(name)
        runs[name] = (solver.simulate(cfg, keep_frames=False), reference(cfg, cells, times=[cfg.t_end]))
    t = runs[REAL_CASES[0]][0].t
    pngs = []
    for number, (k, gauge) in zip((6, 7, 8), enumerate("ABC")):
        fig, ax = plt.subplots(figsize=(8, 4.5))
        columns = {"t": t}
        for name, (res, ref) in runs.items():
            (line,) = ax.plot(res.t, res.gauges[:, k], lw=1.8,
                              label=f"{name} (L1 {gauge_l1(res, ref)[gauge]:.4f})")
            ax.plot(ref.t, ref.gauges[:, k], "--", lw=1, color=line.get_color())
            columns[f"{name}"] = np.interp(t, res.t, res.gauges[:, k])
            columns[f"{name}_ref"] = np.interp(t, ref.t, ref.gauges[:, k])
        ax.set_xlabel("t")
        ax.set_ylabel(f"u at gauge {gauge}")
        ax.set_title(f"Fig. {number + 0}: velocity at point {gauge} (dashed: reference)")
        ax.legend(fontsize=8, loc="upper left")
        fig.tight_layout()
        png = out / f"fig{number}.png"
        fig.savefig(png, dpi=120)
        plt.close(fig)
        np.savetxt(out / f"fig{number}.csv", np.column_stack(list(columns.values())), delimiter=",",
                   header=",".join(columns), comments="", fmt="%.8g")
        pngs.append(png)
    return pngs


def make_all(out, cells=4000):
    """Write fig3..fig8 (.png, .csv) into ``out``; returns the PNG paths."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    return [_profile_figure(n, out, cells) for n in (3, 4, 5)] + _gauge_figures(out, cells)
