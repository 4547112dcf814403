#!/usr/bin/env python3
"""Benchmark of liftprop.evaluate_batch: the complete harmonic pipeline
(steady aeroelastic state, 10 natural modes, harmonic response 1P..5P with
the damped modes) on 1000 operating points of the example, v_inf x alpha_H
(40 x 25), all cores (and one thread).

Prints points per second and the Python overhead per point: the wall time
of the call minus the time spent in Rust's Study::evaluate (measured inside
Rust), relative to the Rust time.

    python tools/bench_batch.py [--points-v 40] [--points-alpha 25] [--repeat 3]
"""

import argparse
import os
import time

import numpy as np

import liftprop
from liftprop import _liftprop


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--points-v", type=int, default=40)
    ap.add_argument("--points-alpha", type=int, default=25)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    case = liftprop.Case.example()
    ov = [
        {"operating.v_inf": float(v), "operating.alpha_h_deg": float(al)}
        for v in np.linspace(5.0, 35.0, a.points_v)
        for al in np.linspace(0.0, 30.0, a.points_alpha)
    ]
    n = len(ov)
    print(f"{n} points, harmonic analysis, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}")
    for threads in (None, 1):
        best = None
        for _ in range(a.repeat):
            t = time.perf_counter()
            cols, rust = _liftprop.evaluate_batch_raw(case, ov, "harmonic", threads, 16, 6)
            wall = time.perf_counter() - t
            failed = sum(s != "ok" for s in cols["status"])
            if best is None or wall < best[0]:
                best = (wall, rust, failed)
        wall, rust, failed = best
        label = "all cores" if threads is None else "1 thread "
        print(
            f"{label}: {n / wall:7.0f} points/s (wall {wall:.3f} s, Rust {rust:.3f} s, "
            f"Python overhead {100 * (wall - rust) / rust:.2f} % = "
            f"{1e6 * (wall - rust) / n:.1f} us/point, {failed} failed)"
        )


if __name__ == "__main__":
    main()
