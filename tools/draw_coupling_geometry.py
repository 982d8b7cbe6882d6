"""Draw docs/coupling-geometry.svg: the coupling geometry of docs/coupling-geometry.md.

    PYTHONPATH=src python tools/draw_coupling_geometry.py [out.svg]
    PYTHONPATH=src python tools/draw_coupling_geometry.py --table   # the doc's F-against-R table

Three panels, all computed by ykq_engine.coupling.geometry with its defaults:
(a) three wagons as chords of the curve R = 150 m (true scale), (b) plan view of the coupled
ends at R = 150 m with the screw fully tightened (true scale, wagon B is wagon A mirrored
through the interface plane), (c) buffer force F against R for the three tightening levels.
The SVG is written as text (no plotting library).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from ykq_engine.coupling import geometry as cg

OUT = Path(__file__).resolve().parents[1] / "docs" / "coupling-geometry.svg"
WIDTH, HEIGHT = 960, 1330
COLOURS = {"none": "#1f77b4", "half": "#2ca02c", "full": "#d62728"}
FONT = "font-family='DejaVu Sans, Arial, sans-serif'"


class Svg:
    def __init__(self):
        self.parts: list[str] = []

    def add(self, s: str):
        self.parts.append(s)

    def line(self, p, q, stroke="#000", width=1.0, dash=None):
        d = f" stroke-dasharray='{dash}'" if dash else ""
        self.add(f"<line x1='{p[0]:.2f}' y1='{p[1]:.2f}' x2='{q[0]:.2f}' y2='{q[1]:.2f}' "
                 f"stroke='{stroke}' stroke-width='{width}'{d}/>")

    def poly(self, pts, stroke="#000", width=1.0, fill="none", close=False, dash=None):
        tag = "polygon" if close else "polyline"
        d = f" stroke-dasharray='{dash}'" if dash else ""
        xy = " ".join(f"{x:.2f},{y:.2f}" for x, y in pts)
        self.add(f"<{tag} points='{xy}' stroke='{stroke}' stroke-width='{width}' fill='{fill}'{d}/>")

    def circle(self, c, r, stroke="#000", fill="none", width=1.0):
        self.add(f"<circle cx='{c[0]:.2f}' cy='{c[1]:.2f}' r='{r:.2f}' stroke='{stroke}' "
                 f"fill='{fill}' stroke-width='{width}'/>")

    def text(self, p, s, size=13, anchor="start", colour="#000", weight="normal"):
        s = s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
        self.add(f"<text x='{p[0]:.2f}' y='{p[1]:.2f}' font-size='{size}' text-anchor='{anchor}' "
                 f"fill='{colour}' font-weight='{weight}' {FONT}>{s}</text>")

    def render(self) -> str:
        return (f"<svg xmlns='http://www.w3.org/2000/svg' width='{WIDTH}' height='{HEIGHT}' "
                f"viewBox='0 0 {WIDTH} {HEIGHT}'>\n<rect width='100%' height='100%' fill='white'/>\n"
                + "\n".join(self.parts) + "\n</svg>\n")


def rot(p, ang):
    c, s = math.cos(ang), math.sin(ang)
    return np.array([c * p[0] - s * p[1], s * p[0] + c * p[1]])


def panel_chain(svg: Svg, g: cg.CouplingGeometry, top: float):
    """(a) three wagons as chords on R = 150 m, true scale."""
    r_m = 150.0
    psi = float(cg.relative_yaw_rad(r_m, g.length_over_buffers_m, g.pitch_m))
    scale = 19.0  # px per m
    cx, cy = WIDTH / 2, top + 48 + r_m * scale  # curve centre (below, the interior)
    svg.text((30, top + 18), "(a) wagon and identical neighbours on R = 150 m, true scale: "
             "each wagon axis is a chord between its wheelsets", 14, weight="bold")

    def to_px(p):  # world (m), origin the curve centre, y up
        return (cx + p[0] * scale, cy - p[1] * scale)

    arc = [to_px((r_m * math.sin(a), r_m * math.cos(a))) for a in np.linspace(-0.17, 0.17, 80)]
    svg.poly(arc, stroke="#888", width=1.0, dash="6,4")
    d = math.sqrt(r_m ** 2 - 0.25 * g.pitch_m ** 2)
    half_l, half_a, half_w = 0.5 * g.length_over_buffers_m, 0.5 * g.pitch_m, 1.4
    for k in (-1, 0, 1):
        ang = -k * psi  # wagon k's centre direction from the curve centre (clockwise ahead)
        def w(x, y, ang=ang):
            return to_px(rot((x, d + y), ang))
        body = [w(-half_l, -half_w), w(half_l, -half_w), w(half_l, half_w), w(-half_l, half_w)]
        svg.poly(body, stroke="#333", width=1.2, fill="#f2f2f2" if k else "#dde8f5", close=True)
        svg.line(w(-half_l, 0), w(half_l, 0), stroke="#555", width=0.8, dash="8,3,2,3")
        for xa in (-half_a, half_a):
            svg.circle(w(xa, 0), 3.0, fill="#000")
            svg.line(w(xa, -0.75), w(xa, 0.75), stroke="#000", width=2.0)
    c0 = np.array(to_px((0, d)))
    svg.text((c0[0], c0[1] + 62), f"this wagon: a = {g.pitch_m:g} m, L = {g.length_over_buffers_m:g} m",
             12, "middle")
    svg.text((c0[0] - 0.5 * g.length_over_buffers_m * scale, c0[1] + 44), "interface", 12, "middle")
    svg.text((c0[0] + 0.5 * g.length_over_buffers_m * scale, c0[1] + 44), "interface", 12, "middle")
    svg.text((30, top + 155), f"psi = 2 atan((L/2) / sqrt(R^2 - a^2/4)) = {psi:.5f} rad = "
             f"{math.degrees(psi):.3f} deg between neighbouring wagon axes;", 12)
    throw = float(cg.end_throw_mm(r_m, g.length_over_buffers_m, g.pitch_m))
    svg.text((30, top + 172), f"the coupling points (headstock centres) lie {throw:.1f} mm outside "
             "the track centreline; dots: wheelset centres on the track centreline (dashed arc).", 12)


def panel_plan(svg: Svg, g: cg.CouplingGeometry, top: float):
    """(b) plan view of the interface, true scale, full tightening at R = 150 m."""
    r_m, t = 150.0, cg.tightening_mm("full", g)
    s = cg.solve(g, r_m, t)
    th = float(s.coupling_angle_rad)
    c_i, c_o = float(s.inner_compression_mm), float(s.outer_compression_mm)
    c_a, gap = float(s.draw_gear_compression_mm), float(s.centre_gap_mm)
    x0 = 500.0 * g.length_over_buffers_m  # L/2 in mm
    half_b, rho, hw = 0.5 * g.buffer_spacing_mm, g.buffer_head_radius_mm, 0.5 * g.buffer_head_width_mm
    plane = np.array([x0 + gap, 0.0])
    n = np.array([math.cos(th), -math.sin(th)])
    scale = 0.2  # px per mm
    ox, oy = WIDTH / 2 - (x0 + gap) * scale, top + 45 + 1550 * scale


    def px(p):
        return (ox + p[0] * scale, oy - p[1] * scale)

    def mirror(p):
        p = np.asarray(p, float)
        return p - 2.0 * np.dot(p - plane, n) * n

    svg.text((30, top + 18), "(b) plan view of the coupled ends, R = 150 m, screw fully tightened, "
             "true scale", 14, weight="bold")


    def wagon_end(mapper, fill):
        m = lambda pts: [px(mapper(p)) for p in pts]  # noqa: E731
        x_hs = x0 - 620.0  # headstock face: buffers 620 mm long (UIC wagon buffers)
        svg.poly(m([(x_hs - 1100, -1400), (x_hs, -1400), (x_hs, 1400), (x_hs - 1100, 1400)]),
                 stroke="#333", width=1.0, fill=fill, close=True)
        svg.poly(m([(x_hs - 200, -1400), (x_hs, -1400), (x_hs, 1400), (x_hs - 200, 1400)]),
                 stroke="#333", width=1.0, fill="#bbb", close=True)
        svg.line(px(mapper((x_hs - 1100, 0))), px(mapper((x0 + gap, 0))), stroke="#555",
                 width=0.8, dash="10,3,2,3")
        for yb, c in ((-half_b, c_i), (half_b, c_o)):
            cc = max(c, 0.0)
            face_back = x0 - cc - 60.0
            svg.poly(m([(x_hs, yb - 95), (face_back, yb - 95), (face_back, yb + 95), (x_hs, yb + 95)]),
                     stroke="#333", width=0.8, fill="#e6e6e6", close=True)
            xc = x0 - cc - rho
            ys = np.linspace(-hw, hw, 25)
            arc = [(xc + math.sqrt(rho ** 2 - y ** 2), yb + y) for y in ys]
            svg.poly(m([(face_back, yb + hw)] + arc[::-1] + [(face_back, yb - hw)]),
                     stroke="#000", width=1.2, fill="#cfcfcf", close=True)
        hook = (x0 - g.half_coupling_length_mm + c_a, 0.0)
        svg.poly(m([(hook[0] - 420, -110), (hook[0], -110), (hook[0], 110), (hook[0] - 420, 110)]),
                 stroke="#333", width=0.8, fill="#f7e3c0", close=True)
        svg.circle(px(mapper(hook)), 4.0, fill="#000")
        return hook

    hook = wagon_end(lambda p: np.asarray(p, float), "#dde8f5")
    wagon_end(mirror, "#f2f2f2")
    svg.line(px(hook), px(mirror(hook)), stroke="#8b4513", width=3.0)
    # interface plane
    along = np.array([math.sin(th), math.cos(th)])
    svg.line(px(plane - 1550 * along), px(plane + 1550 * along), stroke="#d62728", width=1.0, dash="5,4")
    # contact point of the inner heads
    centre_i = np.array([x0 - c_i - rho, -half_b])
    contact = centre_i + rho * n
    svg.circle(px(contact), 4.0, stroke="#d62728", fill="#d62728")
    lab = [
        (px((x0 - 1690, 1250)), "wagon A (this wagon)", "start"),
        (px((x0 + 1750, 1120)), "wagon B (ahead)", "end"),
        (px((x0 - 1190, 170)), f"draw gear, C_A = {c_a:.1f} mm", "middle"),
        (px((x0 - 250, 90)), f"screw coupling, T = {float(s.tension_kN):.1f} kN", "start"),
        (px((x0 + 60, -half_b - 330)), f"inner buffers: C_T = {c_i:.1f} mm each, "
         f"F = {float(s.inner_force_kN):.1f} kN", "middle"),
        (px((x0 + 60, half_b + 280)), f"outer buffers apart: gap {float(s.outer_gap_mm):.1f} mm", "middle"),
        (px((x0 + 90, 1480)), "interface plane (radial)", "start"),
        (px((x0 - 1180, -half_b - 560)), f"red dot: contact, {float(s.head_contact_offset_mm):.0f} mm "
         "inside the inner buffer axes", "start"),
        (px((x0 - 1690, -1250)), "x forward, y to the exterior (up)", "start"),
    ]
    for p, txt, anchor in lab:
        svg.text(p, txt, 12, anchor)
    notes = [
        f"2b = {g.buffer_spacing_mm:g} mm, head radius rho = {rho:g} mm, head width {g.buffer_head_width_mm:g} mm, "
        f"L_D = {g.half_coupling_length_mm:g} mm, t = 2S^M = {t:g} mm;",
        f"theta = psi/2 = {math.degrees(th):.3f} deg: coupling line and contact normal make theta with each "
        f"wagon axis; moment arm of F about the coupling line BG = {float(s.bg_geometric_m):.3f} m.",
        "At this scale 1 mm is 0.19 px: the compressions are drawn true, the numbers give them.",
    ]
    for i, txt in enumerate(notes):
        svg.text((30, top + 685 + 17 * i), txt, 12)


def panel_force(svg: Svg, g: cg.CouplingGeometry, top: float):
    """(c) F against R, 100-350 m, for the three tightening levels."""
    svg.text((30, top + 18), "(c) inner buffer force F against the curve radius "
             "(circles: the paper's values at R = 150 m)", 14, weight="bold")
    x_l, x_r, y_t, y_b = 110.0, WIDTH - 220.0, top + 45, top + 345
    r = np.linspace(100.0, 350.0, 126)
    table = cg.force_against_radius(g, r)
    f_max = 300.0

    def px(rr, ff):
        return (x_l + (rr - 100.0) / 250.0 * (x_r - x_l), y_b - ff / f_max * (y_b - y_t))

    for ff in range(0, 301, 50):
        svg.line(px(100, ff), px(350, ff), stroke="#e3e3e3", width=0.8)
        svg.text((x_l - 8, px(100, ff)[1] + 4), f"{ff}", 12, "end")
    for rr in range(100, 351, 50):
        svg.line(px(rr, 0), px(rr, f_max), stroke="#e3e3e3", width=0.8)
        svg.text((px(rr, 0)[0], y_b + 18), f"{rr}", 12, "middle")
    svg.poly([px(100, 0), px(350, 0), px(350, f_max), px(100, f_max)], stroke="#000", width=1.0, close=True)
    svg.text(((x_l + x_r) / 2, y_b + 38), "curve radius R [m]", 13, "middle")
    svg.add(f"<text x='{x_l - 52}' y='{(y_t + y_b) / 2}' font-size='13' text-anchor='middle' {FONT} "
            f"transform='rotate(-90 {x_l - 52} {(y_t + y_b) / 2})'>buffer force F [kN]</text>")
    labels = {"none": "no initial tightening", "half": "half tightened", "full": "fully tightened"}
    for i, (lv, st) in enumerate(table.items()):
        pts = [px(rr, ff) for rr, ff in zip(r, st.inner_force_kN, strict=True)]
        svg.poly(pts, stroke=COLOURS[lv], width=2.0)
        c_t, f_paper = cg.PAPER_TARGETS[lv]
        svg.circle(px(150.0, f_paper), 5.0, stroke=COLOURS[lv], width=1.5)
        both = r[st.outer_contact]
        if both.size:
            svg.line(px(both[0], st.inner_force_kN[st.outer_contact][0] - 8),
                     px(both[0], st.inner_force_kN[st.outer_contact][0] + 8), stroke=COLOURS[lv], width=1.5)
        y = y_t + 20 + 22 * i
        svg.line((x_r + 15, y - 4), (x_r + 40, y - 4), stroke=COLOURS[lv], width=2.0)
        svg.text((x_r + 46, y), labels[lv], 12)
    svg.text((x_r + 15, y_t + 100), "tick: outer buffers", 12)
    svg.text((x_r + 15, y_t + 115), "touch from here on", 12)
    svg.text((30, y_b + 62), "Above C_T = 59 mm the default characteristic is an assumption "
             "(continued to 105 mm, 450 kN): replace it by the real buffer's.", 12)


def table_markdown(g: cg.CouplingGeometry) -> str:
    """The F-against-R table of docs/coupling-geometry.md (engine defaults, Z = 0)."""
    table = cg.force_against_radius(g, cg.STUDY_RADII_M)
    rows = ["| R [m] | tightening | psi [deg] | C_T [mm] | F [kN] | outer buffers | C_A [mm] "
            "| T [kN] | BG geometric [m] | M_TLC geometric [kN m] |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for i, r in enumerate(cg.STUDY_RADII_M):
        for lv, st in table.items():
            c_o = float(st.outer_compression_mm[i])
            outer = (f"touch: {c_o:.1f} mm, {st.outer_force_kN[i]:.1f} kN" if c_o > 0
                     else f"apart: gap {-2 * c_o:.1f} mm")
            rows.append(f"| {r:g} | {lv} | {np.degrees(st.relative_yaw_rad[i]):.3f} "
                        f"| {st.inner_compression_mm[i]:.1f} | {st.inner_force_kN[i]:.1f} | {outer} "
                        f"| {st.draw_gear_compression_mm[i]:.1f} | {st.tension_kN[i]:.1f} "
                        f"| {st.bg_geometric_m[i]:.3f} | {st.moment_one_end_kNm[i]:.1f} |")
    return "\n".join(rows)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    g = cg.CouplingGeometry()
    if argv and argv[0] == "--table":
        print(table_markdown(g))
        return
    out = Path(argv[0]) if argv else OUT
    svg = Svg()
    panel_chain(svg, g, 10.0)
    panel_plan(svg, g, 200.0)
    panel_force(svg, g, 940.0)
    out.write_text(svg.render(), encoding="utf-8")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
