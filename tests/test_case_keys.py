"""Dotted keys of a case, coupling cases included (``coupling[2].force_kN``): one parser in the
engine, ``Case.get``/``Case.set``, the preset rule. (The preset test moved here from the GUI's
tests/gui/test_files.py with the logic it checks.)"""

import pytest

import ykq_engine
from ykq_engine.case import FIELDS, parse_coupling_key, spec_key
from ykq_engine.coupling import loads as coupling


def test_preset_keeps_a_users_label_and_the_on_off_state():
    case = ykq_engine.paper_case().set_coupling(1, label="my coupling", enabled=False)
    c = case.set("coupling[2].preset", "b36_half").couplings[1]
    assert (c.label, c.enabled, c.preset, c.compression_mm, c.force_kN, c.bg_m) == (
        "my coupling", False, "b36_half", 48.0, 140.0, 0.6039)
    c = ykq_engine.paper_case().set("coupling[1].preset", "b36_full").couplings[0]
    assert c.label == "maximum initial screw tightening"  # a preset's own label follows the preset
    assert case.set("coupling[2].force_kN", 80.0).couplings[1].preset == "b36_none"
    assert case.set("coupling[2].force_kN", 81.0).couplings[1].preset == "custom"


def test_parse_and_spec_key():
    assert parse_coupling_key("coupling[2].force_kN") == (1, "force_kN")
    assert parse_coupling_key("coupling[12].label") == (11, "label")
    assert parse_coupling_key("track.radius_m") is None
    assert parse_coupling_key("coupling.force_kN") is None
    assert parse_coupling_key("coupling[2].force_kN.x") is None
    assert spec_key("coupling[3].bg_m") == "coupling.bg_m" and "coupling.bg_m" in FIELDS
    assert spec_key("track.radius_m") == "track.radius_m"


def test_get_and_set_coupling_keys():
    case = ykq_engine.paper_case()
    assert case.get("coupling[4].bg_m") == 0.6341 and case.get("coupling[1].label") == case.couplings[0].label
    new = case.set("coupling[3].label", "mine").set("coupling[3].enabled", False)
    assert (new.couplings[2].label, new.couplings[2].enabled, new.couplings[2].preset) == ("mine", False, "b36_half")
    assert new.couplings[:2] == case.couplings[:2] and new.couplings[3] == case.couplings[3]
    # C_T, F_TLC or BG off the preset: custom; back on its values: custom stays (the preset is gone)
    bg = case.set("coupling[3].bg_m", 0.7)
    assert bg.couplings[2].preset == "custom"
    assert bg.set("coupling[3].bg_m", 0.6039).couplings[2].preset == "custom"
    assert case.set("coupling[3].preset", "custom").couplings[2].preset == "custom"
    assert case.set("coupling[3].preset", "custom").couplings[2].bg_m == 0.6039
    for key in ("coupling[5].bg_m", "coupling[0].bg_m"):
        with pytest.raises(KeyError, match="4 coupling cases"):
            case.get(key)
        with pytest.raises(KeyError, match="4 coupling cases"):
            case.set(key, 1.0)


def test_eq19_is_written_once():
    c = ykq_engine.paper_case().couplings[3]
    assert c.moment_kNm == coupling.moment_kNm(c.bg_m, c.force_kN) == 0.6341 * 200.0
