"""Throughput of a design sweep: the local Rust batch (rayon, both cores)
against a Dask LocalCluster (2 worker processes x 1 thread) on the same
points; issue target: the Dask run within 25 % of the local run's time.

    python tools/bench_dask.py [N]     # N points (default 10,000)

The points are the example's operating envelope, v_inf x alpha_H x rpm,
harmonic analysis. Prints the points per second of both and their ratio.
"""

import sys
import time

import numpy as np
from dask.distributed import Client, LocalCluster

import liftprop
from liftprop.distributed import sweep


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 10_000
    k = round(n ** (1 / 3))
    pts = [
        {"operating.v_inf": v, "operating.alpha_h_deg": a, "operating.rpm": r}
        for v in np.linspace(2.0, 35.0, k)
        for a in np.linspace(-10.0, 25.0, k)
        for r in np.linspace(1700.0, 2300.0, n // (k * k))
    ]
    case = liftprop.Case.example()
    sweep(case, pts[:64])  # warm up (page in the polars, the thread pool)
    t = time.perf_counter()
    local = sweep(case, pts)
    t_local = time.perf_counter() - t
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            sweep(case, pts[:64], client=client)
            t = time.perf_counter()
            remote = sweep(case, pts, client=client)
            t_dask = time.perf_counter() - t
    assert len(remote) == len(local) == len(pts)
    ok = (local["status"] == "ok").sum()
    print(f"{len(pts)} points ({ok} ok), harmonic analysis")
    print(f"local Rust batch, 2 threads: {t_local:.2f} s, {len(pts) / t_local:.0f} points/s")
    print(f"Dask LocalCluster 2x1:       {t_dask:.2f} s, {len(pts) / t_dask:.0f} points/s")
    print(f"Dask / local time: {t_dask / t_local:.2f}")


if __name__ == "__main__":
    main()
