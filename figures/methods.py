"""docs/convergence.png: the gauge L1 of each method against n_per_length, from
docs/convergence.csv (written by ``python benchmarks/methods.py --convergence``).

    python -m figures.methods [--csv docs/convergence.csv] [--out docs/convergence.png]
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DOCS = os.path.join(os.path.dirname(HERE), "docs")
LABELS = {"paper": "the paper's SPH (alpha_rho = 0.3)", "riemann": "Riemann SPH (two-shock pair solver)"}


def convergence_figure(csv, out):
    data = np.genfromtxt(csv, delimiter=",", names=True)
    n = data["n_per_length"]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for method, marker in (("paper", "o"), ("riemann", "s")):
        l1 = data[f"l1_{method}"]
        slope = np.polyfit(np.log(n), np.log(l1), 1)[0]
        ax.loglog(n, l1, marker=marker, label=f"{LABELS[method]}: slope {slope:.2f}")
    ax.loglog(n, l1[0] * (n / n[0]) ** -1.0, "k:", lw=1, label="first order (n^-1)")
    ax.set_xlabel("particles per unit length")
    ax.set_ylabel("gauge L1 against the reference (mean of A, B, C)")
    ax.set_title("al-glass-al: convergence of the gauge histories")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--csv", default=os.path.join(DOCS, "convergence.csv"))
    parser.add_argument("--out", default=os.path.join(DOCS, "convergence.png"))
    args = parser.parse_args()
    print(convergence_figure(args.csv, args.out))


if __name__ == "__main__":
    main()
