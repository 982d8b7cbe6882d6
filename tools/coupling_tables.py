"""Print the coupling tables of docs/validation.md ("Coupling forces from the geometry") from the
engine as it is: the paper case with the B36 forces from the coupling geometry at R = 150, 250,
350 m, both coupling models, and the choice of BG.

    python tools/coupling_tables.py
"""

import numpy as np

import ykq_engine
from ykq_engine.case import default_couplings
from ykq_engine.coupling import loads as coupling

RADII = (150.0, 250.0, 350.0)


def paper_with_geometry(radius_m, model="one_end", train_force_kN=0.0, variant="paper"):
    """The paper case, its B36 forces from the geometry (BG: the presets' calibrated values)."""
    case = ykq_engine.paper_case().set("method.variant", variant)
    case = ykq_engine.Case(**{**case.__dict__, "couplings": default_couplings("geometry")})
    case = case.set("track.radius_m", radius_m).set("method.coupling_model", model)
    for n in (2, 3, 4):
        case = case.set(f"coupling[{n}].train_force_kN", train_force_kN)
    return case


def summary(cr):
    """Y1 at the first speed and at V_max, the largest Y/Q of Table 4's rule and where."""
    k = int(np.argmax(cr.Y_over_Q))
    return cr.Y1_kN[0], cr.Y1_kN[-1], cr.Y_over_Q[k], cr.speed_kmh[k]


def models_table(variant):
    print("| R [m] | case | C_T [mm] | F [kN] | M_TLC [kN m] | one end: Y1(2 km/h) [kN] | max Y/Q (at V km/h) "
          "| both ends, Z = 0: Y1(2 km/h) | max Y/Q | both ends, Z = +100 kN: F_c [kN] | Y1(2 km/h) | max Y/Q |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in RADII:
        one = ykq_engine.sweep(paper_with_geometry(r, variant=variant))
        both = ykq_engine.sweep(paper_with_geometry(r, "both_ends", variant=variant))
        pull = ykq_engine.sweep(paper_with_geometry(r, "both_ends", 100.0, variant=variant))
        for n in (1, 2, 3, 4):
            a, b, c = one.by_number(n), both.by_number(n), pull.by_number(n)
            y0, _, yq, vq = summary(a)
            z0, _, zq, _ = summary(b)
            p0, _, pq, _ = summary(c)
            label = "(1) without" if n == 1 else f"({n}) {('none', 'half', 'full')[n - 2]}"
            radius = f"{r:g} (V_max {one.derived.vmax_kmh:.1f})" if n == 1 else ""
            print(f"| {radius} | {label} | {a.C_T_mm[0]:.1f} | {a.F_buffer_kN[0]:.1f} | {a.M_TLC_kNm[0]:.1f} "
                  f"| {y0:.3f} | {yq:.3f} ({vq:.4g}) | {z0:.3f} | {zq:.3f} | {c.F_c_kN[0]:.2f} | {p0:.3f} | {pq:.3f} |")


def main():
    print("### Paper variant: the B36 forces from the geometry, both coupling models\n")
    models_table("paper")
    print("\n### The lever BG in geometry mode at R = 150 m (paper variant)\n")
    print("| case | F [kN] | BG calibrated [m] | M = BG F [kN m] | Y1(2 km/h) | BG geometric [m] | M geometric (CG10) "
          "[kN m] | Y1(2 km/h) | Table 4 Y1(2 km/h) |")
    print("|---|---|---|---|---|---|---|---|---|")
    cal = paper_with_geometry(150.0)
    geo = cal
    for n in (2, 3, 4):
        geo = geo.set(f"coupling[{n}].bg_m", None)
    rc, rg = ykq_engine.sweep(cal), ykq_engine.sweep(geo)
    table4 = {2: 9.417, 3: 14.114, 4: 18.811}
    for n in (2, 3, 4):
        c, g = rc.by_number(n), rg.by_number(n)
        print(f"| ({n}) | {c.F_buffer_kN[0]:.2f} | {c.BG_m[0]:.4f} | {c.M_TLC_kNm[0]:.1f} | {c.Y1_kN[0]:.3f} "
              f"| {g.BG_m[0]:.4f} | {g.M_TLC_kNm[0]:.1f} | {g.Y1_kN[0]:.3f} | {table4[n]:.3f} |")
    loads = coupling.loads(ykq_engine.paper_case())
    print(f"\n(entered, the paper case: M = {', '.join(f'{m:.3f}' for m in loads.moment_kNm[1:])} kN m)")


if __name__ == "__main__":
    main()
