"""Case files: exact round trip, and broken files refused with every bad field named."""

from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

import ykq_engine
from ykq_engine import CaseError, CouplingCase, Profile

EXAMPLE = Path(__file__).parents[1] / "examples" / "paper_ks_r150.toml"


def test_example_file_is_the_paper_case():
    assert ykq_engine.load_case(EXAMPLE) == ykq_engine.paper_case()


def test_round_trip_paper_case(tmp_path):
    case = ykq_engine.paper_case()
    path = ykq_engine.save_case(case, tmp_path / "c.toml")
    assert ykq_engine.load_case(path) == case
    assert ykq_engine.dumps_case(ykq_engine.load_case(path)) == path.read_text()


def test_round_trip_edited_case(tmp_path):
    prof = Profile("measured", (-40.0, -20.0, 0.0, 5.0, 9.0), (-1.7, -0.9, 0.0, 1.3, 4.1))
    case = (ykq_engine.paper_case().set("track.radius_m", 187.3).set("track.cant_mm", 61.25)
            .set("track.overwidening_mm", 17.5).set("method.a3_eta_zero", False)
            .set_coupling(2, label='=HYPERLINK("x")', enabled=False, bg_m=0.1 + 0.2))
    case = replace(case, contact=replace(case.contact, profile=prof),
                   couplings=case.couplings
                   + (CouplingCase("custom \u00e9\u00f6 \"q\"", True, "custom", 12.5, 33.3, 0.45),))
    assert case.method.variant == "custom"
    path = ykq_engine.save_case(case, tmp_path / "edited.toml")
    back = ykq_engine.load_case(path)
    assert back == case
    assert back.couplings[2].bg_m == 0.1 + 0.2  # floats bit for bit


def write(tmp_path, text):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    return p


def problems_of(tmp_path, text):
    with pytest.raises(CaseError) as exc:
        ykq_engine.load_case(write(tmp_path, text))
    return str(exc.value).splitlines()


def test_negative_radius_message(tmp_path):
    assert problems_of(tmp_path, "[track]\nradius_m = -150\n") == [
        "track.radius_m = -150: must be between 100 and 350 m"]


def test_every_problem_reported_at_once(tmp_path):
    lines = problems_of(tmp_path, """
name = "x"
colour = "red"
[wagon]
tare_t = "heavy"
pitch_m = nan
wheel_radius_m = 1e300
[track]
radius_m = -150
[method]
variant = "paper"
a1_lateral_lever_p_plus_half_pitch = false
[[coupling]]
label = "a"
force_kN = -5
bg_m = true
""")
    assert "colour: unknown key" in lines
    assert "wagon.tare_t = 'heavy': must be a number" in lines
    assert "wagon.pitch_m = nan: must be a finite number" in lines
    assert "wagon.wheel_radius_m = 1e+300: must be between 0.2 and 0.7 m" in lines
    assert "track.radius_m = -150: must be between 100 and 350 m" in lines
    assert any(ln.startswith("method.a1_lateral_lever_p_plus_half_pitch = False: contradicts") for ln in lines)
    assert "coupling[1].force_kN = -5: must be between 0 and 2000 kN" in lines
    assert "coupling[1].bg_m = True: must be a number" in lines
    assert len(lines) == 8


def test_syntax_error_and_missing_file(tmp_path):
    (line,) = problems_of(tmp_path, "[track\nradius_m = 1")
    assert line.startswith(str(tmp_path / "bad.toml")) and "not valid TOML" in line
    with pytest.raises(CaseError, match="no such file"):
        ykq_engine.load_case(tmp_path / "nope.toml")


def test_radius_above_table1(tmp_path):
    (line,) = problems_of(tmp_path, "[track]\nradius_m = 500\n")
    assert line.startswith("track.radius_m = 500: must be between 100 and 350 m (Table 1")
    case = ykq_engine.load_case(write(tmp_path, "[track]\nradius_m = 500\noverwidening_mm = 0\n"))
    r = ykq_engine.sweep(case)
    assert r.derived.cant_mm == 150.0 and r.derived.overwidening_mm == 0.0


def test_profile_problems(tmp_path):
    lines = problems_of(tmp_path, "[contact.profile]\nname = 'm'\nlateral_mm = [-10, 0, 5]\ndelta_r_mm = [-1, 0, 1]\n")
    assert lines == ["contact.profile.lateral_mm = '-10..5': must cover -30..5 mm (flange contact at the "
                     "interior and exterior rail)"]
    lines = problems_of(tmp_path,
                        "[contact.profile]\nname = 'm'\nlateral_mm = [-40, 0, 0, 5]\ndelta_r_mm = [-1, 0, 0, 1]\n")
    assert lines == ["contact.profile.lateral_mm = [-40.0, 0.0, 0.0, 5.0]: must be strictly increasing"]
    lines = problems_of(tmp_path, "[contact.profile]\nname = 'own'\n")
    assert lines[0].startswith("contact.profile.name = 'own': only the bundled 'S78'")


def test_variant_and_switches(tmp_path):
    case = ykq_engine.load_case(write(tmp_path,
                                      "[method]\nvariant = 'custom'\na1_lateral_lever_p_plus_half_pitch = true\n"))
    assert case.method.a1_lateral_lever_p_plus_half_pitch and not case.method.a2_wind_always_exterior
    assert ykq_engine.load_case(write(tmp_path, "[method]\nvariant = 'paper'\n")).method == ykq_engine.Method.paper()
    assert ykq_engine.load_case(write(tmp_path, "name = 'n'\n")).method.variant == "consistent"
    assert problems_of(tmp_path, "[method]\nvariant = 'magic'\n") == [
        "method.variant = 'magic': must be 'paper', 'consistent' or 'custom'"]


def test_save_refuses_invalid_case_and_keeps_old_file(tmp_path):
    path = ykq_engine.save_case(ykq_engine.paper_case(), tmp_path / "c.toml")
    before = path.read_bytes()
    with pytest.raises(CaseError, match="track.radius_m = 50"):
        ykq_engine.save_case(ykq_engine.paper_case().set("track.radius_m", 50.0), path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["c.toml"]


def test_cross_field_checks():
    probs = ykq_engine.validate(ykq_engine.paper_case().set("wagon.axle_mass_t", 4.0).set("wagon.tare_t", 7.0))
    assert probs[0][0] == "wagon.axle_mass_t" and "less than the tare" in probs[0][2]
    probs = ykq_engine.validate(ykq_engine.paper_case().set("speed.first_kmh", 50.0))
    assert probs == [("speed.first_kmh", 50.0, "must not exceed V_max = 42.186 km/h")]


def test_huge_integers_are_problems_not_crashes(tmp_path):
    big = "1" + "0" * 400
    lines = problems_of(tmp_path, f"[track]\nradius_m = {big}\n[contact.profile]\nname = 'p'\n"
                                  f"lateral_mm = [-{big}, 0, 5]\ndelta_r_mm = [-1, 0, 1]\n")
    assert lines == ["track.radius_m = 100000000000...(401 digits): must be a finite number",
                     "contact.profile.lateral_mm = -inf: every point must be a finite number"]


_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True) | st.text(max_size=5),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=4), inner, max_size=3),
    max_leaves=8)
_SECTION_KEYS = {s: sorted(k.split(".", 1)[1] for k in ykq_engine.FIELDS if k.startswith(s + "."))
                 for s in ("wagon", "track", "contact", "speed", "method", "coupling")}


@st.composite
def broken_case_dicts(draw):
    data = {}
    for section, keys in _SECTION_KEYS.items():
        if draw(st.booleans()):
            table = {k: draw(_VALUES) for k in draw(st.lists(st.sampled_from(keys), max_size=4))}
            data[section] = [table] if section == "coupling" else table
    if draw(st.booleans()):
        data["contact"] = dict(data.get("contact", {}), profile=draw(_VALUES))
    if draw(st.booleans()):
        data["name"] = draw(_VALUES)
    return data


@settings(max_examples=150, deadline=None)
@given(data=broken_case_dicts())
def test_any_dict_gives_a_case_or_a_case_error(data):
    """Whatever a TOML file holds, loading gives a valid case or CaseError lines: never another
    exception, never a line without its key."""
    try:
        case = ykq_engine.case_from_dict(data)
    except CaseError as exc:
        assert exc.problems and all(isinstance(p[0], str) and p[0] for p in exc.problems)
        assert str(exc).count("\n") == len(exc.problems) - 1
    else:
        assert ykq_engine.validate(case) == []


def test_files_carry_their_format_version(tmp_path):
    """Saved files say format_version = 2; a file without it is version 1 (ykq 0.1) and reads as
    before; a later version is refused, saying so, and a bad value names the key and the range."""
    from ykq_engine.io.casefile import FORMAT_VERSION
    assert FORMAT_VERSION == 2
    path = ykq_engine.save_case(ykq_engine.paper_case(), tmp_path / "c.toml")
    assert path.read_text().splitlines()[0] == "format_version = 2"
    text = path.read_text()
    without = text.replace("format_version = 2\n", "")
    assert ykq_engine.loads_case(without) == ykq_engine.loads_case(text) == ykq_engine.paper_case()
    assert ykq_engine.loads_case("format_version = 1\n" + without) == ykq_engine.paper_case()
    with pytest.raises(ykq_engine.CaseError) as err:
        ykq_engine.loads_case(text.replace("format_version = 2", "format_version = 3"))
    assert err.value.problems == [("format_version", 3, "this file is of format version 3, written by a later "
                                   "ykq; this one reads versions 1 to 2: open it with the later version")]
    for bad in ("0", "2.5", "true", '"2"'):
        with pytest.raises(ykq_engine.CaseError) as err:
            ykq_engine.loads_case(text.replace("format_version = 2", f"format_version = {bad}"))
        assert [p[0] for p in err.value.problems] == ["format_version"]
        assert err.value.problems[0][2] == "must be a whole number 1 to 2"
