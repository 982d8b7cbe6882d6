"""Benchmark of studies (ykq_engine.studies.study, docs/study.md): prints the median time of
* the radius x speed map for the heat map: 200 radii 100-350 m x 200 speeds 0-85 km/h, the
  paper case's four coupling cases (sweep_grid), goal well under 1 s;
* a 10^6-point study: radii 100-350 m, each over its own speed grid up to V_max(R) in steps
  of 0.1 km/h (the finest speed.step_kmh allows; about 580 speeds per radius), as many radii
  as give 10^6 (radius, speed) points, for the four coupling cases; goal under 2 s;
* a 1000 x 1000 radius x speed map (10^6 points, sweep_grid);
* a 51-point study over a key that is looped (wagon.pitch_m) and one that is vectorised as
  coupling rows (coupling[4].force_kN);
* the Study tab's steps (study_tab.study_job: the study, then its heat map): the longest step,
  how long the window waits at most, for a radius, a coupling-force and a looped study;
on one core (thread pools limited to 1 before numpy loads). The paper case (paper variant).

    python benchmarks/bench_study.py [--repeat N]
"""

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from _timing import median_time, one_core  # noqa: E402

import ykq_engine  # noqa: E402
from ykq_engine.derived import curve  # noqa: E402
from ykq_engine.studies.maps import radius_speed_map  # noqa: E402
from ykq_engine.studies.run import run_study  # noqa: E402
from ykq_engine.studies.study import Axis, Study  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    one_core()
    case = ykq_engine.paper_case()
    radii, speeds = np.linspace(100.0, 350.0, 200), np.linspace(0.0, 85.0, 200)
    t = median_time(lambda: radius_speed_map(case, radii, speeds), args.repeat)
    print(f"radius x speed map 200 x 200 x 4 cases:        median {t:6.3f} s  (goal well under 1 s)")

    big = case.set("speed.step_kmh", 0.1).set("speed.first_kmh", 0.0)  # the finest grid a case allows
    per_radius = float(np.mean([ykq_engine.speeds_kmh(big, float(v)).size
                                for v in curve(case, np.linspace(100.0, 350.0, 101)).vmax_kmh]))
    n_radii = int(round(1e6 / per_radius))
    study = Study(big, (Axis("track.radius_m", 100.0, 350.0, n_radii),))
    vmax = curve(case, study.axes[0].values).vmax_kmh
    n = int(sum(ykq_engine.speeds_kmh(big, float(v)).size for v in vmax))
    t = median_time(lambda: run_study(study), args.repeat)
    print(f"study {n_radii} radii, {n} (radius, speed) points x 4 cases: median {t:6.3f} s  (goal < 2 s)")

    radii = np.linspace(100.0, 350.0, 1000)
    speeds = np.linspace(0.0, 85.0, 1000)
    t = median_time(lambda: radius_speed_map(case, radii, speeds), args.repeat)
    print(f"radius x speed map 1000 x 1000 x 4 cases:      median {t:6.3f} s")

    for key, lo, hi in (("wagon.pitch_m", 4.0, 10.0), ("coupling[4].force_kN", 0.0, 400.0)):
        s = Study(case, (Axis(key, lo, hi, 51),))
        t = median_time(lambda s=s: run_study(s), args.repeat)
        print(f"study {key:<22} 51 points:          median {t * 1e3:6.1f} ms")

    # the Study tab runs a study (then its heat map) one engine step at a time between the
    # window's events: the longest step is how long the window can wait (goal: well under 100 ms)
    from ykq_gui.study_tab import study_job
    for key, lo, hi, n in (("track.radius_m", 100.0, 350.0, 51), ("track.radius_m", 100.0, 350.0, 20000),
                           ("coupling[4].force_kN", 0.0, 400.0, 100000), ("wagon.pitch_m", 4.0, 10.0, 200)):
        steps, longest, t_all = study_job(Study(case, (Axis(key, lo, hi, n),))), 0.0, time.perf_counter()
        count = 0
        while True:
            t0 = time.perf_counter()
            try:
                next(steps)
            except StopIteration:
                break
            longest = max(longest, time.perf_counter() - t0)
            count += 1
        total = time.perf_counter() - t_all
        print(f"Study tab {key:<21} {n:>6} values: {count:>4} steps, longest {longest * 1e3:5.1f} ms, "
              f"all {total:6.2f} s")


if __name__ == "__main__":
    main()
