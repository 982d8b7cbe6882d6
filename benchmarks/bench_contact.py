"""Benchmark of the rigid wheel/rail contact geometry (ykq_engine.profiles.contact_geometry): prints the median
time of solving 1 000 lateral displacements of a wheelset (both wheels, roll solved) for
* the Manchester Contact Benchmark pair S1002 / UIC60 1:40 (399 and 495 points), y = -10..10 mm;
* the same pair over y = -15..15 mm (into the flange contact of either wheel);
* the measured wheel Car7216_0001r.whl (645 points) on the UIC60 rail, y = -10..10 mm;
and the time of preparing a pair (envelopes, gauge point, reference radius). Goal: well under
0.1 s for 1 000 displacements of a 500-point profile pair, on one core (thread pools limited
to 1 before numpy loads).

    python benchmarks/bench_contact.py [--repeat N]
"""

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import argparse  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from _timing import median_time, one_core  # noqa: E402

from ykq_engine.profiles import contact_geometry, files  # noqa: E402

DATA = Path(__file__).parents[1] / "tests" / "data" / "profiles"




def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=20)
    args = ap.parse_args()
    one_core()
    wheel = files.read_profile(DATA / "MBench_S1002_v3.prw")
    rail = files.read_profile(DATA / "MBench_UIC60_v3.prr")
    worn = files.read_profile(DATA / "Car7216_0001r.whl")
    setup = contact_geometry.ContactSetup(rail_inclination="inclined")
    pair = contact_geometry.prepare(wheel, rail, setup)
    pair_worn = contact_geometry.prepare(worn, rail, setup)
    cases = [
        ("S1002 / UIC60 1:40, 1000 y in -10..10 mm", pair, np.linspace(-10.0, 10.0, 1000)),
        ("S1002 / UIC60 1:40, 1000 y in -15..15 mm", pair, np.linspace(-15.0, 15.0, 1000)),
        ("Car7216 (measured) / UIC60, 1000 y in -10..10 mm", pair_worn, np.linspace(-10.0, 10.0, 1000)),
    ]
    print(f"prepare a pair (S1002 / UIC60): "
          f"{1e3 * median_time(lambda: contact_geometry.prepare(wheel, rail, setup), args.repeat):7.1f} ms")
    for label, p, y in cases:
        t = median_time(lambda p=p, y=y: contact_geometry.solve(p, y), args.repeat)
        ok = contact_geometry.solve(p, y).valid.mean()
        print(f"{label}: {1e3 * t:7.1f} ms  ({100 * ok:.0f} % of the displacements valid)")


if __name__ == "__main__":
    main()
