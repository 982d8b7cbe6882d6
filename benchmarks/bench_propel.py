"""Benchmark of propelling through an S-curve (ykq_engine.propelling.s_curve): prints the median time of
the map of the paper's wagon over 100 stations x 50 compressive forces on each layout (R = 150 m
both ways, no intermediate straight and 6 m; both curves where the wagon straddles them, the
paper case's wind), and of the whole ``propel`` answer (both maps, Z_max by k-section, the
stations at Z_max), and of the radius scan (``radius_for_force``: the smallest radius that
holds Z = 100 kN, and 150 kN that no radius holds). Goal: the 100 x 50 map under 1 s on one
core (thread pools limited to 1 before numpy loads).

    python benchmarks/bench_propel.py [--repeat N]
"""

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import argparse  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from _timing import median_time, one_core  # noqa: E402

import ykq_engine  # noqa: E402
from ykq_engine.propelling import s_curve, smallest_radius  # noqa: E402

EXAMPLE = Path(__file__).parents[1] / "examples" / "paper_ks_r150.toml"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    one_core()
    case = ykq_engine.load_case(EXAMPLE)
    forces = np.linspace(0.0, case.propel.force_max_kN, 50)
    for straight in (case.propel.straight_1_m, case.propel.straight_2_m):
        layout = s_curve.Layout(case.propel.radius_1_m, case.propel.radius_2_m, straight)
        stations = s_curve.stations_m(case, layout, 100)
        t = median_time(lambda layout=layout, stations=stations: s_curve.evaluate(case, layout, stations, forces),
                        args.repeat)
        print(f"map 100 stations x 50 forces, straight {straight:g} m: {t:.3f} s (goal < 1 s)")
    t = median_time(lambda: s_curve.propel(case, 100, 50), args.repeat)
    print(f"propel (both layouts: maps, Z_max, the stations at Z_max): {t:.3f} s")
    for z in (100.0, 150.0):
        t = median_time(lambda z=z: smallest_radius.radius_for_force(case, z), args.repeat)
        print(f"radius scan for Z = {z:g} kN (126 radii x 101 stations x 3 forces x 2 layouts, the edge refined): "
              f"{t:.3f} s")


if __name__ == "__main__":
    main()
