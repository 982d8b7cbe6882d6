"""Benchmark of the engine: prints the median time of
* the paper sweep (4 coupling cases x 22 speeds, the three coupling ends), goal under 5 ms (an
  earlier aim: 0.3 ms, set before the nine contact configurations were searched at every point);
* the full assessment of the paper case (the sweep and the verdict: every admissible state, both
  wind directions with "worst", the three coupling ends, the verdict's own speed grid), goal
  under 16 ms;
* a 100 000-point radius-and-speed sweep (400 radii 100-350 m x 250 speeds 0-60 km/h, every
  point for the 4 coupling cases), goal under 1 s;
on one core (thread pools limited to 1 before numpy loads). Every point searches all nine
contact configurations of the two axles (equilibrium.solve; sweep_grid uses the same solver).
"consistent" is the paper case with the consistent variant and the paper's wind rule
(with_F_cn); "worst" adds track.wind_direction = "worst" (both wind directions solved).

    python benchmarks/bench_sweep.py [--repeat N]
"""

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import argparse  # noqa: E402

import numpy as np  # noqa: E402
from _timing import median_time, one_core  # noqa: E402

import ykq_engine  # noqa: E402


def variants():
    paper = ykq_engine.paper_case()
    consistent = paper.set("method.variant", "consistent")
    return (("paper", paper), ("consistent", consistent),
            ("worst", consistent.set("track.wind_direction", "worst")))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=50)
    args = ap.parse_args()
    one_core()
    for variant, case in variants():
        t = median_time(lambda case=case: ykq_engine.sweep(case), args.repeat)
        print(f"paper sweep, {variant:<10} 4 cases x 22 speeds: median {t * 1e3:7.2f} ms  (goal < 5 ms; aim 0.3 ms)")
    # the full assessment: the table's sweep and the verdict (every admissible state, both wind
    # directions, the three coupling ends, the verdict's speeds 0 .. V_max every 0.25 km/h refined
    # around the maxima)
    for variant, case in variants():
        t = median_time(lambda case=case: ykq_engine.assess(ykq_engine.sweep(case)), args.repeat)
        n = ykq_engine.sweep(case).assessment_results[0].speed_kmh.size
        print(f"full assessment, {variant:<10} 4 cases x 3 coupling ends, {n} verdict speeds: "
              f"median {t * 1e3:7.2f} ms  (goal < 16 ms)")
    # the twisted-track load case enabled (the paper case on EN 14363's test twist): solved with
    # the uniform curve in one solve per load state, and the limiting twist in the verdict (a
    # bracketing search on the speeds of the largest Y/Q, each step one solve, checked by one
    # solve over every verdict speed)
    twisted = ykq_engine.paper_case().set("twist.enabled", True)
    t = median_time(lambda: ykq_engine.sweep(twisted), args.repeat)
    print(f"paper sweep, twisted    4 cases x 22 speeds: median {t * 1e3:7.2f} ms  (goal < 5 ms; aim 0.3 ms)")
    t = median_time(lambda: ykq_engine.assess(ykq_engine.sweep(twisted)), max(3, args.repeat // 5))
    print(f"full assessment, twisted    4 cases x 3 coupling ends, with the limiting twist: median {t * 1e3:7.2f} ms  "
          "(goal < 16 ms)")
    radii = np.linspace(100.0, 350.0, 400)
    speeds = np.linspace(0.0, 60.0, 250)
    for variant, case in variants():
        grid = ykq_engine.sweep_grid(case, radii, speeds)
        n_free = int(np.count_nonzero(grid.position == 0))
        n_other = int(np.count_nonzero(grid.position > 4))
        t = median_time(lambda case=case: ykq_engine.sweep_grid(case, radii, speeds), max(3, args.repeat // 10))
        print(f"radius x speed grid, {variant:<10} {radii.size * speeds.size} points x 4 cases "
              f"({n_free} free-position solves, {n_other} points with axle 1 off the exterior rail): "
              f"median {t:6.3f} s = {t / (radii.size * speeds.size) * 1e6:.2f} us per point  (goal < 1 s)")


if __name__ == "__main__":
    main()
