"""One problem of a case (or of a file, a study, a command-line option): ``Problem``, a
``(key, value, message)`` tuple that also carries a ``code`` saying what kind of problem it is,
so that a program (the GUI, a script) tells the kinds apart without reading the message, whose
wording may change. ``CaseError.problems`` holds them; ``validate`` returns them.

A Problem is the tuple it always was: it equals ``(key, value, message)``, unpacks as
``key, value, message = p`` and indexes ``p[0]`` ... ``p[2]``; the code is an attribute beside
it (two problems that differ only in their code are equal). The codes (docs/files.md,
"Problems and their codes")::

    REQUIRED       a value or a part that is needed is missing (no coupling case, bg_m with
                   entered forces, both wheel and rail of a pair, an empty name)
    TYPE           not the kind of value the input takes: a number, a finite number, true or
                   false, a text, a table, a list of numbers, a whole number
    FORMAT         a text not in the form it must have: a line break or a control character in
                   a name, a --vary that is not KEY=START:STOP:COUNT
    CHOICE         not one of the values the input takes (a wind direction, a preset, a rail
                   inclination, ...)
    RANGE          a number outside the range of the input (``case.FIELDS``, or the range an
                   option takes), the message gives it
    BEYOND_TABLE1  a radius outside Table 1 (100-350 m) while the over-widening is left to
                   Table 1: giving track.overwidening_mm widens the range (50-3000 m)
    SIZE           more than the program takes: characters of a name, points, coupling cases,
                   speeds, study points, rows of an output
    POINTS         a table of points that is no usable curve: too few points, lists of
                   different lengths, not strictly increasing, points too close, a buffer
                   characteristic not starting at the origin
    UNKNOWN_KEY    a key the case (or its file) does not have, with the closest one when it is
                   close (a typing error)
    CROSS_FIELD    the value is valid alone but not with the case's other inputs or options
                   (the checks that need several inputs or the derived values: the wheelsets
                   against the tare, the profile's coverage, the load transfer, the friction
                   law, Nadal's limit, the coupling geometry at the radius, a result the method
                   cannot compute, ...)
    FILE           a file that cannot be read as what it must be (missing, a folder, not UTF-8,
                   not TOML, empty, too large, of a later format version, a profile file that is
                   not a profile)
    OTHER          a problem given without a code: a plain (key, value, message) tuple of a
                   script (``as_problem``, ``CaseError``)

The lowest module of the engine: it imports nothing of it (``case`` and every module that finds
problems import it).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NoReturn

REQUIRED = "required"
TYPE = "type"
FORMAT = "format"
CHOICE = "choice"
RANGE = "range"
BEYOND_TABLE1 = "beyond_table1"
SIZE = "size"
POINTS = "points"
UNKNOWN_KEY = "unknown_key"
CROSS_FIELD = "cross_field"
FILE = "file"
OTHER = "other"

#: every code the engine gives, in the order docs/files.md lists them
CODES = (REQUIRED, TYPE, FORMAT, CHOICE, RANGE, BEYOND_TABLE1, SIZE, POINTS, UNKNOWN_KEY, CROSS_FIELD, FILE,
         OTHER)


class _Missing:
    """The value of a problem that has none (an unknown key, a missing section): one object,
    which a copy and a pickle give back as itself (``value is MISSING`` still holds)."""

    def __repr__(self) -> str:
        return "MISSING"

    def __reduce__(self) -> str:
        return "MISSING"  # the module's global: unpickled as the same object


#: the value of a problem without a value; ``case.format_problem`` then shows "key: message"
MISSING: Any = _Missing()

#: ``Problem.replace``'s default: the value kept (MISSING is a value a problem may be given)
_KEEP: Any = object()


class Problem(tuple[str, object, str]):
    """``(key, value, message)`` with a read-only ``code`` (one of ``CODES``). ``key``: the
    dotted key of the input (``track.radius_m``, ``coupling[2].force_kN``), a file, an option;
    ``value``: the value found (``MISSING`` when there is none); ``message``: what is wrong, as
    a user reads it after "key = value: "."""

    def __new__(cls, key: str, value: object, message: str, code: str) -> Problem:
        if not isinstance(code, str) or not code:
            raise TypeError(f"a problem's code must be a non-empty text, not {code!r}")
        self = super().__new__(cls, (key, value, message))
        object.__setattr__(self, "_code", code)
        return self

    @property
    def code(self) -> str:
        """What kind of problem it is (``REQUIRED``, ``RANGE``, ``BEYOND_TABLE1``, ...)."""
        code: str = self.__dict__["_code"]
        return code

    @property
    def key(self) -> str:
        return self[0]

    @property
    def value(self) -> object:
        return self[1]

    @property
    def message(self) -> str:
        return self[2]

    def replace(self, *, key: str | None = None, value: object = _KEEP, message: str | None = None,
                code: str | None = None) -> Problem:
        """A copy with some of its parts changed (the code kept unless given): a problem handed
        on under another key or with more words keeps its kind."""
        return type(self)(self.key if key is None else key, self.value if value is _KEEP else value,
                          self.message if message is None else message, self.code if code is None else code)

    def __setattr__(self, name: str, value: object) -> NoReturn:
        raise AttributeError(f"a Problem is read-only: cannot set {name!r}")

    def __delattr__(self, name: str) -> NoReturn:
        raise AttributeError(f"a Problem is read-only: cannot delete {name!r}")

    def __getnewargs__(self) -> tuple[str, object, str, str]:
        return (self.key, self.value, self.message, self.code)

    def __reduce__(self) -> tuple[type[Problem], tuple[str, object, str, str]]:
        """Pickled and copied with its code (a study run in another process hands its problems
        back whole)."""
        return (type(self), self.__getnewargs__())

    def __repr__(self) -> str:
        return f"Problem({self.key!r}, {self.value!r}, {self.message!r}, code={self.code!r})"


def as_problem(p: Problem | Sequence[Any], code: str = OTHER) -> Problem:
    """``p`` as a Problem: itself if it is one, else a ``(key, value, message)`` tuple (of a
    script) with ``code`` (default ``OTHER``)."""
    if isinstance(p, Problem):
        return p
    key, value, message = p
    return Problem(key, value, message, code)


def text_problem(key: str, value: object, max_chars: int) -> Problem | None:
    """The problem of a name or label ``value`` that must be a non-empty text of at most
    ``max_chars`` characters (TYPE: no text; REQUIRED: empty; SIZE: too long), or None."""
    if not isinstance(value, str):
        return Problem(key, value, "must be a non-empty text", TYPE)
    if not value.strip():
        return Problem(key, value, "must be a non-empty text", REQUIRED)
    if len(value) > max_chars:
        return Problem(key, value[:20] + "...", f"must be at most {max_chars} characters", SIZE)
    return None
