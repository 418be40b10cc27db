"""A 1,000-point study (al-glass-al, n_per_length = 400, t_end = 0.75) on 1 then 2
local dask workers: runs per second, the scaling ratio, and the dask overhead.

    python benchmarks/study_scaling.py [--points 1000] [--workers 1,2]

Overhead = (wall time x workers - sum of the runs' own compute times) / compute
time: what scheduling, transfer and idle tails cost next to the runs. The
cluster's start-up is reported on its own line, not folded into it.
"""

import argparse
import time

import numpy as np

import solver
from solver.study import Axis, Study, run_study


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--points", type=int, default=1000)
    ap.add_argument("--workers", default="1,2")
    ap.add_argument("--case", default="al-glass-al")
    args = ap.parse_args()
    from dask.distributed import Client, LocalCluster

    base = solver.load_case(args.case)
    n_rho = 40
    n_ca = max(1, args.points // n_rho)
    study = Study(base, (Axis("layer2.rho0", tuple(np.linspace(0.2, 1.0, n_rho))),
                         Axis("layer2.ca", tuple(np.linspace(1.0, 8.0, n_ca)))))
    total = n_rho * n_ca
    print(f"{args.case}, n_per_length = {base.n_per_length}, t_end = {base.t_end}: {total} points")
    rates = {}
    for w in (int(v) for v in args.workers.split(",")):
        t0 = time.perf_counter()
        cluster = LocalCluster(n_workers=w, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None, silence_logs=40)
        client = Client(cluster)
        client.run(solver.warm_up)  # load the cached kernels on every worker before timing
        startup = time.perf_counter() - t0
        out = run_study(study, client=client)
        client.close()
        cluster.close()
        compute = out.compute_time
        overhead = (out.wall_time * w - compute) / compute
        rates[w] = out.ran / out.wall_time
        bad = sum(1 for r in out.records.values() if r[0] != 0)
        print(f"{w} worker(s): {out.wall_time:7.1f} s wall, {rates[w]:5.2f} runs/s, compute {compute:7.1f} s, "
              f"dask overhead {100 * overhead:4.1f}% (cluster start-up {startup:.1f} s), {bad} runs not ok")
    if 1 in rates and 2 in rates:
        print(f"scaling 1 -> 2 workers: {rates[2] / rates[1]:.2f}x")


if __name__ == "__main__":
    main()
