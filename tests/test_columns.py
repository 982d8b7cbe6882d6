"""The one spec of the output quantities (ykq_engine.columns) and the tables that read it."""

from dataclasses import fields
from decimal import Decimal

import numpy as np
import pytest

import ykq_engine
from ykq_engine import columns, table4
from ykq_engine.cli.sweep import CSV_COLUMNS, csv_text, table_text
from ykq_engine.derived import Derived
from ykq_engine.io import workbook as report
from ykq_engine.sweeping import CaseResult


@pytest.fixture(scope="module")
def result():
    return ykq_engine.sweep(ykq_engine.paper_case())


def test_every_result_array_has_one_quantity():
    arrays = [f.name for f in fields(CaseResult) if f.name not in ("number", "label", "coupling", "load_state")]
    assert sorted(arrays) == sorted(columns.QUANTITIES)
    for q in columns.QUANTITIES.values():
        assert q.meaning and q.symbol and q.display
        assert q.is_text == (q.unit == "")
    assert {q.key for q in columns.QUANTITIES.values() if q.common} == {"speed_kmh", "F_cn_kN", "F_v_kN"}


def test_every_derived_quantity_is_a_field_of_derived(result):
    names = {f.name for f in fields(Derived)}
    assert set(columns.DERIVED) <= names
    assert [row[0] for row in result.derived.as_rows()] == [q.symbol for q in columns.DERIVED.values()]
    assert result.derived.as_rows()[2] == ("sigma", 35.0, "mm", columns.DERIVED["clearance_mm"].meaning)


def test_the_rounding_rule():
    # the double nearest to 1.0425 lies below it; at 15 significant digits, as a spreadsheet
    # shows the cell, it is the tie 1.0425, rounded away from zero: 1.043 (Table 4's F_v)
    assert Decimal(1.0425) < Decimal("1.0425")
    assert columns.format_number(1.0425, 3) == "1.043"
    assert columns.format_number(-1.0425, 3) == "-1.043"
    assert columns.format_number(0.0625, 3) == "0.063"  # an exact tie: away from zero too
    assert columns.format_number(0.0635, 3) == "0.064"
    assert columns.format_compact(2.0, 3) == "2"
    assert columns.format_compact(42.18602869, 3) == "42.186"
    assert columns.format_compact(40.0004, 3) == "40"
    # one meaning per name: the paper's Table 4 quotient is never called plain "Y/Q"
    assert columns.Y_OVER_Q.header == "Y/Q (T4) = |Y1|/Q [-]"
    assert columns.Y_OVER_Q.display_header == "Y/Q (T4) = |Y\u2081|/Q [\u2013]"
    assert columns.QUANTITIES["YQ_flange"].header == "Y/Q flange [-]"
    assert columns.POSITION.header == "position" and columns.POSITION.format("secant") == "secant"
    assert columns.Y1.number_format == "0.000"


def test_f_v_shows_the_same_in_every_table(result):
    """F_v = -1.0425 kN (stored as -1.04249999999999998) is -1.043 in the CLI table and the GUI's
    format, as the paper's Table 4 prints it and a spreadsheet shows the workbook's cell (15
    significant digits, half away from zero); the CSV and the workbook keep the full double."""
    f_v = result.cases[0].F_v_kN[0]
    assert f_v == -4.17 * 50 * 0.01 / 2
    row = next(ln for ln in table_text(result).splitlines() if ln.split()[:1] == ["2"])
    assert row.split()[2] == "-1.043" == columns.F_V.format(f_v)
    csv_row = csv_text(result).splitlines()[1].split(",")
    assert float(csv_row[CSV_COLUMNS.index("F_v_kN")]) == f_v
    ws = report.build_workbook(result)[report.RESULTS_SHEET]
    cell = ws.cell(row=report.FIRST_DATA_ROW, column=report.F_V_COLUMN)
    assert cell.value == f_v and cell.number_format == columns.F_V.number_format


def test_one_rounding_rule_as_a_spreadsheet_and_the_paper_round():
    """15 significant digits, then half away from zero: the ties of decimal values go up in
    magnitude (1.0425 -> 1.043, as Table 4 prints F_v and LibreOffice shows the cell); other
    values as Python's correctly rounded formatting."""
    f = columns.format_number
    assert (f(1.0425, 3), f(-1.0425, 3), f(0.0625, 3), f(2.5, 0), f(0.125, 2)) == \
        ("1.043", "-1.043", "0.063", "3", "0.13")
    assert (f(42.18602869374116, 3), f(0.30000000000000004, 1), f(-0.0004, 3), f(1.04249, 3)) == \
        ("42.186", "0.3", "-0.000", "1.042")
    assert f(float("nan"), 3) == "nan" and f(float("inf"), 3) == "inf" and f(1e308, 3).startswith("1000")
    assert columns.format_numbers([1e308, float("-inf"), 2.5e15 + 0.5], 3) == [f(1e308, 3), "-inf", f(2.5e15 + 0.5, 3)]
    rng = np.random.default_rng(7)
    x = np.concatenate([np.round(rng.uniform(-50, 50, 2000), 4), rng.uniform(-50, 50, 2000), [1.0425, -0.0625]])
    assert columns.format_numbers(x, 3) == [f(v, 3) for v in x]
    # the 4-decimal values: exactly those ending in 5 round away from zero
    ties = x[:2000][np.isclose(np.abs(x[:2000]) * 1e4 % 10, 5)]
    assert ties.size > 100
    assert all(abs(float(f(v, 3))) > abs(v) for v in ties)


def test_vmax_index(result):
    assert result.vmax_index == result.speed_kmh.size - 1 == 21
    without = ykq_engine.sweep(ykq_engine.paper_case().set("speed.include_vmax", False))
    assert without.speed_kmh[-1] == 42.0 and without.vmax_index is None
    # a grid that ends on V_max itself needs no extra speed: that row is the V_max row
    vmax = result.derived.vmax_kmh
    on_grid = ykq_engine.sweep(ykq_engine.paper_case().set("speed.first_kmh", vmax - 20.0)
                               .set("speed.step_kmh", 10.0))
    assert on_grid.speed_kmh.size == 3 and on_grid.vmax_index == 2
    assert on_grid.speed_kmh[-1] == pytest.approx(vmax, abs=1e-12)


def test_table4_cells_are_keyed_by_case_and_quantity(result):
    check = table4.compare_table4(result)
    keys = {(c.case, c.quantity) for c in check.cells}
    assert keys == ({(None, "F_cn_kN"), (None, "F_v_kN")}
                    | {(n, q) for n in (1, 2, 3, 4) for q in ("Y1_kN", "Q_e_kN", "Q_i_kN", "Y_over_Q")})
    cell = next(c for c in check.cells if (c.case, c.quantity, c.speed_kmh) == (3, "Y_over_Q", 34.0))
    assert cell.misprint and cell.paper == 0.036 and cell.column == "c3_Y_over_Q"
    k34 = list(result.speed_kmh).index(34.0)
    assert cell.engine == result.by_number(3).Y_over_Q[k34]
    assert table4.column_name(None, "F_v_kN") == "F_v_kN"
    assert set(check.max_abs_error) == {"F_cn_kN", "F_v_kN", "Y1_kN", "Q_e_kN", "Q_i_kN", "Y_over_Q"}


def test_the_tables_follow_the_column_sets(result):
    assert CSV_COLUMNS == ("case", "label", *(q.key for q in columns.CSV), "load_state")  # noqa: SIM300 - value tested on the left
    assert [a for a, _, _ in report.BLOCK_COLUMNS] == [q.key for q in columns.per_case(columns.RESULTS)]
    assert report.FIRST_BLOCK_COLUMN == 2 + len(columns.common(columns.RESULTS))  # noqa: SIM300 - value tested on the left
    text = table_text(result).splitlines()
    head = next(ln for ln in text if ln.split()[:1] == ["V"])
    assert head.split() == ["V", "F_cn", "F_v"] + 2 * ["Y1", "Q_e", "Q_i", "Y/Q(T4)", "pos."]
    assert np.all([q.decimals == 3 for q in columns.QUANTITIES.values() if not q.is_text])
