"""ykq_engine.problems: a problem is the (key, value, message) tuple it always was, with a code
that says what kind of problem it is, so that nobody has to read the message to tell."""

import copy
import pickle

import pytest

import ykq_engine
from ykq_engine import CaseError, Problem, problems as P
from ykq_engine.case import _MISSING, format_problem
from ykq_engine.cli_common import _FileCaseError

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
    exc = CaseError([Problem(RADIUS, 90.0, "must be between 100 and 350 m", P.BEYOND_TABLE1),
                     ("track.radius", _MISSING, "unknown key")])
    back = pickle.loads(pickle.dumps(exc))
    assert type(back) is CaseError and str(back) == str(exc)
    assert back.problems == exc.problems and [p.code for p in back.problems] == [P.BEYOND_TABLE1, P.OTHER]
    assert back.problems[1].value is _MISSING
    named = pickle.loads(pickle.dumps(_FileCaseError("my.toml", exc.problems)))
    assert named.path == "my.toml" and named.problems == exc.problems and str(named) == str(exc)
