"""The README's study figures, made by the study machinery (solver.study):

- alpha_star_gap.png/.csv: alpha_rho*(gap) on the paper's test case, for
  tolerances of 1% and 2% of p*, against the paper's 0.3 (no gap) and 0.8 (gap);
- map_peak_C.png: peak velocity at gauge C over the middle layer's rho0 x Ca
  (al-glass-al, studies/middle-layer.toml).

    python -m figures.study --out docs [--workers 2]
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import solver  # noqa: E402
from solver.study import load_study, run_study, save, to_dataset  # noqa: E402
from solver.study.calibrate import alpha_star, calibration_study  # noqa: E402

GAPS = (0.0, 0.001, 0.0025, 0.005, 0.0075, 0.01, 0.015, 0.02, 0.05, 0.1, 0.2)
ALPHAS = tuple(np.round(np.arange(0.0, 1.5001, 0.05), 3))
HERE = os.path.dirname(os.path.abspath(__file__))


def alpha_curve(out, client):
    ds = to_dataset(run_study(calibration_study(solver.load_case("test-case"), ALPHAS, GAPS), client=client))
    save(ds, os.path.join(out, "alpha_calibration.nc"))
    stars = {tol: alpha_star(ds, tol) for tol in (0.01, 0.02)}
    with open(os.path.join(out, "alpha_star_gap.csv"), "w") as f:
        f.write("gap,alpha_star_tol_0.01,met_0.01,alpha_star_tol_0.02,met_0.02\n")
        for g in GAPS:
            row = [f"{g:g}"]
            for s in stars.values():
                row += [f"{float(s.alpha_star.sel(gap=g)):g}", str(bool(s.met.sel(gap=g)))]
            f.write(",".join(row) + "\n")
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for tol, s in stars.items():
        ax.plot(GAPS, s.alpha_star, "o-", label=f"alpha_rho*: overshoot and blips <= {100 * tol:g}% of p*")
    ax.axhline(0.3, color="grey", ls=":", lw=1)
    ax.axhline(0.8, color="grey", ls="--", lw=1)
    ax.text(0.0, 0.29, "paper, no gap: 0.3", ha="left", va="top", fontsize=8, color="grey")
    ax.text(0.2, 0.81, "paper, gap 0.1: 0.8", ha="right", va="bottom", fontsize=8, color="grey")
    h = 1.2 / 400
    ax.axvspan(0, 4 * h, color="orange", alpha=0.12, label="gap < kernel reach 4h")
    ax.set_xscale("symlog", linthresh=0.005)
    ax.set_xlabel("gap (test case, n_per_length = 400)")
    ax.set_ylabel("alpha_rho*")
    ax.set_ylim(0, 1.0)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title("Smallest alpha_rho that removes the blips, 0.2 after contact", fontsize=10)
    fig.tight_layout()
    path = os.path.join(out, "alpha_star_gap.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path, stars


def peak_map(out, client):
    study = load_study(os.path.join(HERE, "..", "studies", "middle-layer.toml"))
    ds = to_dataset(run_study(study, client=client))
    save(ds, os.path.join(out, "middle_layer.nc"))
    peak = ds.peak_velocity.sel(gauge="C")
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    mesh = ax.pcolormesh(ds.layer2_rho0, ds.layer2_ca, peak.T, shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="peak velocity at gauge C (impact speed)")
    ax.set_xlabel("middle layer rho0 (of aluminium's)")
    ax.set_ylabel("middle layer Ca")
    ax.set_title("aluminium | ? | aluminium: what reaches the back layer", fontsize=10)
    fig.tight_layout()
    path = os.path.join(out, "map_peak_C.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main():
    ap = argparse.ArgumentParser(description="the README's study figures")
    ap.add_argument("--out", default="docs")
    ap.add_argument("--workers", type=int, default=os.cpu_count())
    args = ap.parse_args()
    from dask.distributed import Client, LocalCluster
    os.makedirs(args.out, exist_ok=True)
    with LocalCluster(n_workers=args.workers, threads_per_worker=1, host="127.0.0.1", dashboard_address=None,
                      silence_logs=40) as cluster, Client(cluster) as client:
        path, stars = alpha_curve(args.out, client)
        print(path)
        for tol, s in stars.items():
            print(f"tol {tol:g}: " + ", ".join(f"gap {g:g} -> {float(s.alpha_star.sel(gap=g)):g}" for g in GAPS))
        print(peak_map(args.out, client))


if __name__ == "__main__":
    main()
