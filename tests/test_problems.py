"""ykq_engine.problems: a problem is the (key, value, message) tuple it always was, with a code
that says what kind of problem it is, so that nobody has to read the message to tell."""

import copy
import math
import pickle
from dataclasses import replace

import pytest

import ykq_engine
from ykq_engine import CaseError, Problem, problems as P
from ykq_engine.case import _MISSING, format_problem
from ykq_engine.cli.common import _FileCaseError
from ykq_engine.profiles.pair import bundled_pair
from ykq_engine.studies.study import Axis, Study, parse_axis, study_problems
from ykq_engine.sweeping import sweep_grid
from ykq_engine.validation import TABLE1_ADVICE, validate

PAPER = ykq_engine.paper_case()
RADIUS = "track.radius_m"


# --- the type ------------------------------------------------------------------------------

def test_a_problem_is_its_three_tuple_with_a_code():
    p = Problem(RADIUS, -150.0, "must be between 100 and 350 m", code=P.RANGE)
    plain = (RADIUS, -150.0, "must be between 100 and 350 m")
    assert p == plain and plain == p and hash(p) == hash(plain)
    key, value, message = p
    assert (key, value, message) == (p[0], p[1], p[2]) == (p.key, p.value, p.message)
    assert p.code == "range" and len(p) == 3 and isinstance(p, tuple)
    assert p[:2] == (RADIUS, -150.0)
    assert format_problem(*p) == "track.radius_m = -150: must be between 100 and 350 m"
    # the code is beside the tuple: two problems of different codes are the same tuple
    assert p == Problem(*p, code=P.OTHER)


def test_a_problem_is_read_only():
    p = Problem(RADIUS, 90.0, "m", P.BEYOND_TABLE1)
    for name in ("code", "key", "other"):
        with pytest.raises(AttributeError):
            setattr(p, name, "x")
    with pytest.raises(AttributeError):
        del p.code
    with pytest.raises(TypeError):
        Problem(RADIUS, 90.0, "m", "")  # every problem has a code
    assert p.code == P.BEYOND_TABLE1


def test_repr_names_the_code():
    p = Problem(RADIUS, 90.0, "must be between 100 and 350 m", P.BEYOND_TABLE1)
    assert repr(p) == "Problem('track.radius_m', 90.0, 'must be between 100 and 350 m', code='beyond_table1')"


def test_replace_keeps_the_code_unless_given():
    p = Problem(RADIUS, 90.0, "must be between 100 and 350 m", P.BEYOND_TABLE1)
    q = p.replace(key="study.start", message="more")
    assert q == ("study.start", 90.0, "more") and q.code == P.BEYOND_TABLE1
    assert p.replace(code=P.RANGE).code == P.RANGE
    assert p.replace(value=_MISSING).value is _MISSING


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_a_problem_pickles_with_its_code_and_its_missing_value(protocol):
    for p in (Problem(RADIUS, -150.0, "must be between 100 and 350 m", P.RANGE),
              Problem("track.radius", _MISSING, "unknown key (did you mean track.radius_m?)", P.UNKNOWN_KEY)):
        back = pickle.loads(pickle.dumps(p, protocol))
        assert type(back) is Problem and back == p and back.code == p.code
        assert (back.value is _MISSING) == (p.value is _MISSING)
        assert format_problem(*back) == format_problem(*p)


def test_a_problem_copies_with_its_code():
    p = Problem("coupling", _MISSING, "needs at least one coupling case", P.REQUIRED)
    for back in (copy.copy(p), copy.deepcopy(p)):
        assert back == p and back.code == P.REQUIRED and back.value is _MISSING


def test_every_code_is_a_short_distinct_text():
    assert len(set(P.CODES)) == len(P.CODES)
    assert all(isinstance(c, str) and c.isidentifier() and c == c.lower() for c in P.CODES)
    assert {"REQUIRED", "TYPE", "RANGE", "CHOICE", "BEYOND_TABLE1", "UNKNOWN_KEY", "CROSS_FIELD", "FILE"} \
        <= {name for name in dir(P) if getattr(P, name) in P.CODES}


def test_problem_is_exported():
    assert "Problem" in ykq_engine.__all__ and ykq_engine.Problem is P.Problem


# --- CaseError -----------------------------------------------------------------------------

def test_case_error_takes_plain_tuples_of_a_script():
    exc = CaseError([(RADIUS, 500.0, "too wide for our line"), ("name", _MISSING, "is taken")])
    assert exc.problems == [(RADIUS, 500.0, "too wide for our line"), ("name", _MISSING, "is taken")]
    assert all(isinstance(p, Problem) and p.code == P.OTHER for p in exc.problems)
    assert str(exc) == "track.radius_m = 500: too wide for our line\nname: is taken"
    (key, value, message), _ = exc.problems  # unpacks as before
    assert (key, value, message) == (RADIUS, 500.0, "too wide for our line")


def test_case_error_keeps_the_codes_it_is_given():
    exc = CaseError([Problem(RADIUS, 90.0, "m", P.BEYOND_TABLE1), ("x", 1, "y")])
    assert [p.code for p in exc.problems] == [P.BEYOND_TABLE1, P.OTHER]
    assert P.as_problem(exc.problems[0]) is exc.problems[0]


def test_a_case_error_pickles_with_its_problems():
    with pytest.raises(CaseError) as info:
        ykq_engine.sweep(PAPER.set(RADIUS, 90.0).set("track.wind_direction", "north"))
    exc = info.value
    back = pickle.loads(pickle.dumps(exc))
    assert type(back) is CaseError and str(back) == str(exc)
    assert back.problems == exc.problems and [p.code for p in back.problems] == [P.BEYOND_TABLE1, P.CHOICE]
    named = pickle.loads(pickle.dumps(_FileCaseError("my.toml", exc.problems)))
    assert named.path == "my.toml" and named.problems == exc.problems and str(named) == str(exc)


# --- every problem validate finds has its code -----------------------------------------------

PAIR = PAPER.set("contact.profile", bundled_pair())

#: (the case, the key, the value, its code): one broken input each, with real values
BROKEN = [
    (PAPER.set(RADIUS, -150.0), RADIUS, -150.0, P.RANGE),
    (PAPER.set(RADIUS, 90.0), RADIUS, 90.0, P.BEYOND_TABLE1),   # under Table 1, S from Table 1
    (PAPER.set(RADIUS, 500.0), RADIUS, 500.0, P.BEYOND_TABLE1),  # above Table 1
    (PAPER.set(RADIUS, 40.0), RADIUS, 40.0, P.RANGE),   # below what any S allows: no advice
    (PAPER.set(RADIUS, 49.9).set("track.overwidening_mm", 30.0), RADIUS, 49.9, P.RANGE),
    (PAPER.set(RADIUS, 3500.0).set("track.overwidening_mm", 0.0), RADIUS, 3500.0, P.RANGE),
    (PAPER.set(RADIUS, "150"), RADIUS, "150", P.TYPE),
    (PAPER.set(RADIUS, math.nan), RADIUS, math.nan, P.TYPE),
    (PAPER.set("wagon.tare_t", True), "wagon.tare_t", True, P.TYPE),
    (PAPER.set("speed.include_vmax", 1), "speed.include_vmax", 1, P.TYPE),
    (PAPER.set("track.wind_direction", "north"), "track.wind_direction", "north", P.CHOICE),
    (PAPER.set("method.coupling_model", "middle"), "method.coupling_model", "middle", P.CHOICE),
    (PAPER.set("method.variant", "mine"), "method.variant", "mine", P.CHOICE),
    (PAPER.set("coupling[2].tightening", "tight"), "coupling[2].tightening", "tight", P.CHOICE),
    (PAPER.set("coupling[2].force_from", "guess"), "coupling[2].force_from", "guess", P.CHOICE),
    (PAPER.set("coupling[2].force_kN", -5.0), "coupling[2].force_kN", -5.0, P.RANGE),
    (PAPER.set("coupling[1].bg_m", None), "coupling[1].bg_m", _MISSING, P.REQUIRED),
    (PAPER.set("name", " "), "name", " ", P.REQUIRED),
    (PAPER.set("name", 7), "name", 7, P.TYPE),
    (PAPER.set("coupling[3].label", "x" * 81), "coupling[3].label", "x" * 20 + "...", P.SIZE),
    (PAPER.set("limits.flange_angle_deg", 30.0).set("limits.flange_friction", 0.9),
     "limits.flange_friction", 0.9, P.CROSS_FIELD),  # above tan(30 deg) = 0.577: Nadal's limit negative
    (PAPER.set("wagon.tare_t", 2.0), "wagon.axle_mass_t", 1.1, P.CROSS_FIELD),  # two wheelsets 2.2 t
    (PAPER.set("speed.first_kmh", 60.0), "speed.first_kmh", 60.0, P.CROSS_FIELD),  # above V_max 42.8 km/h
    (PAPER.set("contact.profile", ykq_engine.Profile("bent", (-10.0, 0.0, 0.0, 10.0), (1.0, 0.0, 0.0, -1.0))),
     "contact.profile.lateral_mm", [-10.0, 0.0, 0.0, 10.0], P.POINTS),
    (PAIR.set("contact.profile.rail_inclination", "1:2"), "contact.profile.rail_inclination", "1:2", P.CHOICE),
    (PAIR.set("contact.profile.rail_inclination", 40), "contact.profile.rail_inclination", 40, P.TYPE),
    (PAIR.set("contact.profile.flange_back_mm", 1440.0), "contact.profile.flange_back_mm", 1440.0, P.CROSS_FIELD),
    (PAPER.set("coupling_geometry.buffer_head_width_mm", 2000.0), "coupling_geometry.buffer_head_width_mm",
     2000.0, P.RANGE),
]


@pytest.mark.parametrize(("case", "key", "value", "code"), BROKEN)
def test_each_broken_input_has_its_code(case, key, value, code):
    found = validate(case)
    assert all(isinstance(p, Problem) for p in found)
    assert [(p.key, p.code) for p in found] == [(key, code)], found
    shown = found[0].value
    assert shown is value or shown == value or (isinstance(value, float) and math.isnan(value)), found


def test_the_advice_goes_with_the_code_and_nowhere_else():
    for case, *_ in BROKEN:
        for p in validate(case):
            assert (p.code == P.BEYOND_TABLE1) == (TABLE1_ADVICE in p.message), p


def test_no_problem_of_a_case_is_without_a_code():
    every = [p for case, *_ in BROKEN for p in validate(case)]
    every += validate(replace(PAPER, couplings=()))  # no coupling case at all
    every += validate(replace(PAPER, couplings=PAPER.couplings * 4))  # 16 > 12
    assert len(every) >= len(BROKEN)
    assert all(isinstance(p, Problem) and p.code in P.CODES and p.code != P.OTHER for p in every), every
    assert {p.code for p in every} >= {P.REQUIRED, P.TYPE, P.CHOICE, P.RANGE, P.BEYOND_TABLE1, P.SIZE, P.POINTS,
                                       P.CROSS_FIELD}


def test_case_files_and_keys_have_their_codes():
    def codes(text):
        with pytest.raises(CaseError) as info:
            ykq_engine.loads_case(text)
        return [(p.key, p.code) for p in info.value.problems]

    assert codes("[track]\nradius = 150\n") == [("track.radius", P.UNKNOWN_KEY)]
    assert codes("[track]\nradius_m = 'a'\n") == [(RADIUS, P.TYPE)]
    assert codes("[track]\nradius_m = 500\n") == [(RADIUS, P.BEYOND_TABLE1)]
    assert codes("[track\n") == [("<text>", P.FILE)]
    assert codes("") == [("<text>", P.FILE)]
    assert codes("format_version = 3\n") == [("format_version", P.FILE)]
    assert codes('name = "two\\nlines"\n') == [("name", P.FORMAT)]
    with pytest.raises(CaseError) as info:
        PAPER.get("track.radius")
    assert [(p.key, p.code) for p in info.value.problems] == [("track.radius", P.UNKNOWN_KEY)]


def test_studies_have_their_codes():
    def codes(start, stop, count=5):
        return [(p.key, p.code) for p in study_problems(Study(PAPER, (Axis(RADIUS, start, stop, count),)))]

    # below Table 1 from 50 m, as validate says of R = 90 m: an over-widening given allows it
    assert codes(50.0, 150.0) == [(RADIUS, P.BEYOND_TABLE1)]
    assert codes(40.0, 150.0) == [(RADIUS, P.RANGE)]  # below any radius
    (low,) = study_problems(Study(PAPER, (Axis(RADIUS, 90.0, 150.0, 5),)))
    assert low.value == 90.0 and low.message.endswith(
        "(Table 1; give track.overwidening_mm for tighter curves, then from 50 m)")
    assert codes(150.0, 600.0) == [(RADIUS, P.BEYOND_TABLE1)]
    assert codes(150.0, math.inf) == [(RADIUS, P.TYPE)]
    assert codes(100.0, 350.0, 0) == [(RADIUS, P.RANGE)]
    assert codes(100.0, 350.0) == []
    with pytest.raises(CaseError) as info:
        parse_axis("track.radius_m=100:350")
    assert [p.code for p in info.value.problems] == [P.FORMAT]
    with pytest.raises(CaseError) as info:
        sweep_grid(PAPER, [150.0, 400.0], [10.0])
    assert [(p.key, p.value, p.code) for p in info.value.problems] == [(RADIUS, 400.0, P.BEYOND_TABLE1)]
