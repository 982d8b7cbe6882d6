"""The case name is an input like any other: a FIELDS key, Case.get/set, listed in the workbook."""

import ykq_engine
from ykq_engine.case import FIELDS, MAX_NAME_CHARS
from ykq_engine.io.workbook import build_workbook


def test_name_is_a_key_with_a_spec():
    spec = FIELDS["name"]
    assert spec.kind is str and "window title" in spec.meaning
    case = ykq_engine.paper_case()
    assert case.get("name") == "Ks flat wagon, R = 150 m (paper, Table 4)"
    renamed = case.set("name", "my wagon")
    assert renamed.name == "my wagon" and renamed.track == case.track
    assert ykq_engine.validate(case.set("name", "x" * (MAX_NAME_CHARS + 1)))[0][2] == \
        f"must be at most {MAX_NAME_CHARS} characters"


def test_the_inputs_sheet_lists_the_name_key():
    case = ykq_engine.paper_case().set("name", "my wagon")
    wb = build_workbook(ykq_engine.sweep(case), None)
    rows = {r[0]: r[1:] for r in wb["Inputs"].iter_rows(values_only=True) if r[0] is not None}
    assert rows["name"][:3] == ("my wagon", "", FIELDS["name"].meaning)


def test_derived_values_round_as_the_results_of_the_same_quantity():
    from ykq_engine import columns
    d = ykq_engine.derive(ykq_engine.paper_case())
    wind = columns.DERIVED["wind_kN"]
    assert d.wind_kN == 1.0425 and wind.decimals == columns.F_V.decimals == 3
    assert wind.format(d.wind_kN) == "1.043" == columns.F_V.format(-d.wind_kN)[1:]
    assert columns.DERIVED["vmax_kmh"].format(d.vmax_kmh) == "42.186" == columns.SPEED.format(d.vmax_kmh)
    assert columns.DERIVED["clearance_mm"].format(d.clearance_mm) == "35.0"
    assert columns.DERIVED["wheel_load_kN"].format(d.wheel_load_kN) == "43.000"
    assert "1.043" not in ykq_engine.FIELDS["method.a6_half_wind"].meaning


def test_semicolon_csv_profiles_with_a_decimal_comma(tmp_path):
    p = ykq_engine.s78()
    comma = tmp_path / "comma.csv"
    comma.write_text("lateral_mm,delta_r_mm\n"
                     + "".join(f"{y!r},{d!r}\n" for y, d in zip(p.lateral_mm, p.delta_r_mm, strict=True)))
    semi = tmp_path / "semi.csv"
    semi.write_text("# exported from a spreadsheet\nlateral_mm;delta_r_mm\n"
                    + "".join(f"{y!r};{d!r}\n".replace(".", ",")
                              for y, d in zip(p.lateral_mm, p.delta_r_mm, strict=True)),
                    encoding="utf-8")
    a, b = ykq_engine.load_profile_csv(comma), ykq_engine.load_profile_csv(semi)
    assert b.lateral_mm == a.lateral_mm == p.lateral_mm and b.delta_r_mm == p.delta_r_mm
    point = tmp_path / "point.csv"  # ';' with a decimal point works too
    point.write_text("".join(f"{y!r} ; {d!r}\n" for y, d in zip(p.lateral_mm, p.delta_r_mm, strict=True)))
    assert ykq_engine.load_profile_csv(point).delta_r_mm == p.delta_r_mm
    bad = tmp_path / "bad.csv"
    bad.write_text("1;x\n")
    import pytest
    with pytest.raises(ValueError, match="expected two numbers 'lateral_mm;delta_r_mm'"):
        ykq_engine.load_profile_csv(bad)


def test_the_profile_table_of_the_inputs_sheet_has_no_unit_column():
    case = ykq_engine.paper_case()
    ws = build_workbook(ykq_engine.sweep(case), None)["Inputs"]
    rows = list(ws.iter_rows(values_only=True))
    head = next(i for i, r in enumerate(rows) if r[0] == "point")
    assert rows[head][:4] == ("point", "y [mm]", "dr [mm]", None)
    prof = case.contact.profile
    points = rows[head + 1: head + 1 + len(prof.lateral_mm)]
    assert [r[:4] for r in points] == [(i, y, d, None) for i, (y, d) in
                                       enumerate(zip(prof.lateral_mm, prof.delta_r_mm, strict=True), 1)]
