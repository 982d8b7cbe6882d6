"""ykq_engine: quasi-static curving of a two-axle railway vehicle (guiding force Y, Y/Q) with
the buffing/draw-gear moment, after the paper in docs/method.md. Pure numerics: no Qt.

Public API::

    import ykq_engine
    case = ykq_engine.paper_case()          # Ks wagon, R = 150 m, Table 4's four cases
    result = ykq_engine.sweep(case)         # result.cases[k].Y1_kN, .Y_over_Q, .YQ_flange ...
    verdict = ykq_engine.assess(result)     # limits, margins, pass / fail / not assessable
    ykq_engine.save_case(case, "my.toml")
    case = ykq_engine.load_case("my.toml")
    for p in ykq_engine.validate(case):     # Problem: (key, value, message) with p.code
        print(p.code, p.key, p.message)     # codes: ykq_engine.problems (RANGE, BEYOND_TABLE1, ...)
"""

from .assessment import Verdict, assess
from .case import (
                   FIELDS,
                   Case,
                   CaseError,
                   Contact,
                   CouplingCase,
                   Limits,
                   Method,
                   SpeedGrid,
                   StudySettings,
                   Track,
                   Wagon,
                   paper_case,
)
from .derived import derive, speeds_kmh
from .io.casefile import case_from_dict, case_to_dict, dumps_case, load_case, loads_case, save_case
from .problems import Problem
from .profiles.delta_r import Profile, load_profile_csv, s78
from .sweeping import CaseResult, GridResult, SweepResult, sweep, sweep_grid
from .validation import validate
from .version import __version__

__all__ = [
    "FIELDS", "Case", "CaseError", "CaseResult", "Contact", "CouplingCase", "GridResult", "Limits",
    "Method", "Problem", "Profile", "SpeedGrid", "StudySettings", "SweepResult", "Track", "Wagon", "__version__",
    "case_from_dict", "case_to_dict", "derive", "dumps_case", "load_case", "load_profile_csv", "loads_case",
    "paper_case", "s78", "save_case", "speeds_kmh", "sweep", "sweep_grid", "validate", "Verdict",
    "assess",
]
