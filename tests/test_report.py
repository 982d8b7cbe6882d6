"""The Excel report: read back with openpyxl, every number exact, headers, charts, text cells,
atomic writes and write errors."""

from __future__ import annotations

import os
import stat
from dataclasses import replace
from pathlib import Path

import openpyxl
import pytest
from openpyxl.utils import get_column_letter

import ykq_engine
from ykq_engine.io import workbook as report, workbook_inputs as report_inputs, workbook_study as report_study
from ykq_engine.io.atomic import WriteError
from ykq_engine.io.workbook import (
    BLOCK_COLUMNS,
    CASE_HEADER_ROW,
    COLUMN_HEADER_ROW,
    F_CN_COLUMN,
    F_V_COLUMN,
    FIRST_BLOCK_COLUMN,
    FIRST_DATA_ROW,
    NOTE_COLUMN,
    V_COLUMN,
    block_column,
    build_workbook,
    case_header,
    write_workbook,
)
from ykq_engine.io.workbook_cells import save_exact

NASTY_NAME = '=HYPERLINK("http://x","y")'
NASTY_LABELS = ("+cmd", "@x", "-1")


@pytest.fixture(scope="module")
def paper_result():
    return ykq_engine.sweep(ykq_engine.paper_case())


@pytest.fixture(scope="module")
def paper_book(paper_result, tmp_path_factory):
    path = tmp_path_factory.mktemp("xlsx") / "paper.xlsx"
    out = write_workbook(paper_result, path, case_file="examples/paper_ks_r150.toml")
    assert out == path and path.is_file()
    return openpyxl.load_workbook(path)


def _nasty_result():
    case = ykq_engine.paper_case()
    couplings = list(case.couplings)
    couplings[1] = replace(couplings[1], label=NASTY_LABELS[0])
    couplings[2] = replace(couplings[2], label=NASTY_LABELS[1], enabled=False)
    couplings[3] = replace(couplings[3], label=NASTY_LABELS[2])
    case = replace(case, name=NASTY_NAME, couplings=tuple(couplings))
    return ykq_engine.sweep(case)


def test_sheets_and_layout_constants(paper_book):
    assert paper_book.sheetnames == ["Results", "Verdict", "Assessment", "Inputs", "Charts"]
    ws = paper_book["Results"]
    assert ws.freeze_panes == "C4"
    assert (V_COLUMN, NOTE_COLUMN, F_CN_COLUMN, F_V_COLUMN, FIRST_BLOCK_COLUMN) == (1, 2, 3, 4, 5)
    assert block_column(1, "Y_over_Q") == 5 + 5 + 3


def test_every_number_equals_the_engine(paper_result, paper_book):
    ws = paper_book["Results"]
    n = paper_result.speed_kmh.size
    assert n == 22
    # the table ends at V_max; the verdict block follows after one empty row (issue 8)
    assert ws.cell(row=FIRST_DATA_ROW + n, column=V_COLUMN).value is None
    assert ws.cell(row=FIRST_DATA_ROW + n + 1, column=1).value == "Verdict: FAIL"  # (4), rear end
    assert ws.max_column == FIRST_BLOCK_COLUMN + 5 * len(paper_result.cases) - 1 == 24
    for i in range(n):
        r = FIRST_DATA_ROW + i
        v = ws.cell(row=r, column=V_COLUMN)
        assert v.data_type == "n" and v.value == float(paper_result.speed_kmh[i])
        for cr in paper_result.cases:
            assert ws.cell(row=r, column=F_CN_COLUMN).value == float(cr.F_cn_kN[i])
            assert ws.cell(row=r, column=F_V_COLUMN).value == float(cr.F_v_kN[i])
        for k, cr in enumerate(paper_result.cases):
            for attr, _, kind in BLOCK_COLUMNS:
                cell = ws.cell(row=r, column=block_column(k, attr))
                expected = getattr(cr, attr)[i]
                if kind == "text":
                    assert cell.data_type == "s" and cell.value == str(expected)
                else:
                    assert type(cell.value) is float and cell.value == float(expected), (r, attr)
                    assert cell.number_format == "0.000"
    # spot check against the printed Table 4 (rounded to 3 decimals)
    assert round(ws.cell(row=FIRST_DATA_ROW, column=block_column(0, "Y1_kN")).value, 3) == 4.720
    assert round(ws.cell(row=FIRST_DATA_ROW, column=block_column(1, "Y_over_Q")).value, 3) == 0.203


def test_vmax_row_is_labelled_and_v_stays_numeric(paper_result, paper_book):
    ws = paper_book["Results"]
    last = FIRST_DATA_ROW + paper_result.speed_kmh.size - 1
    assert ws.cell(row=last, column=V_COLUMN).value == paper_result.derived.vmax_kmh
    assert ws.cell(row=last, column=NOTE_COLUMN).value == "= V_max"
    assert ws.cell(row=last, column=NOTE_COLUMN).data_type == "s"
    notes = [ws.cell(row=r, column=NOTE_COLUMN).value for r in range(FIRST_DATA_ROW, last)]
    assert notes == [None] * (last - FIRST_DATA_ROW)


def test_merged_headers_name_the_cases(paper_result, paper_book):
    ws = paper_book["Results"]
    merged = {str(m) for m in ws.merged_cells.ranges}
    assert {"A2:A3", "B2:B3", "C2:C3", "D2:D3"} <= merged
    assert ws["A2"].value == "V [km/h]" and ws["C2"].value == "F_cn [kN]" and ws["D2"].value == "F_v [kN]"
    expected = ["(1) without buffing/draw-gear moment", "(2) no initial screw tightening",
                "(3) screw initially half tightened", "(4) maximum initial screw tightening"]
    for k, (cr, text) in enumerate(zip(paper_result.cases, expected, strict=True)):
        first = FIRST_BLOCK_COLUMN + 5 * k
        span = f"{get_column_letter(first)}{CASE_HEADER_ROW}:{get_column_letter(first + 4)}{CASE_HEADER_ROW}"
        assert span in merged
        assert ws.cell(row=CASE_HEADER_ROW, column=first).value == text == case_header(cr)
        heads = [ws.cell(row=COLUMN_HEADER_ROW, column=first + j).value for j in range(5)]
        assert heads == ["Y1 [kN]", "Q_e [kN]", "Q_i [kN]", "Y/Q (T4) = |Y1|/Q [-]", "position"]
    header_merges = {m for m in merged if ws[m.split(":")[0]].row <= COLUMN_HEADER_ROW}
    assert len(header_merges) == 4 + len(paper_result.cases)  # the verdict block below merges its own
    assert ws["A1"].value == paper_result.case.name


def test_print_setup(paper_book):
    for name in ("Results", "Inputs", "Charts"):
        ws = paper_book[name]
        assert ws.page_setup.paperSize == 9  # A4
    res = paper_book["Results"]
    assert res.page_setup.orientation == "landscape"
    assert res.print_title_rows == "$2:$3" and res.print_title_cols == "$A:$D"
    assert [b.id for b in res.col_breaks.brk] == [14]  # after case (2), as Table 4
    assert paper_book["Inputs"].sheet_properties.pageSetUpPr.fitToPage is True


def _refs(series):
    return series.xVal.numRef.f, series.yVal.numRef.f, series.tx.v


def test_charts_refer_to_the_results_columns(paper_result, paper_book):
    ws = paper_book["Charts"]
    charts = ws._charts
    assert len(charts) == 3  # Y1, the paper's Y/Q, and the flanging-wheel Y/Q with its limits (issue 8)
    n = paper_result.speed_kmh.size
    first, last = FIRST_DATA_ROW, FIRST_DATA_ROW + n - 1
    x_ref = f"'Results'!$A${first}:$A${last}"
    # the first two charts (the third, the flanging-wheel Y/Q, has tests of its own)
    for chart, attr, y_title in zip(charts, ("Y1_kN", "Y_over_Q"), ("Y1 [kN]", "Y/Q (T4) = |Y1|/Q [-]"),
                                    strict=False):
        assert len(chart.series) == len(paper_result.cases) == 4
        for k, (s, cr) in enumerate(zip(chart.series, paper_result.cases, strict=True)):
            col = get_column_letter(block_column(k, attr))
            assert _refs(s) == (x_ref, f"'Results'!${col}${first}:${col}${last}", case_header(cr))
        assert chart.x_axis.delete is False and chart.y_axis.delete is False
        assert _title_text(chart.x_axis.title) == "V [km/h]"
        assert _title_text(chart.y_axis.title) == y_title
        assert "R = 150 m" in _title_text(chart.title)
    # the referenced cells really hold the case's values
    res = paper_book["Results"]
    s = charts[1].series[2]
    col = openpyxl.utils.column_index_from_string(s.yVal.numRef.f.split("!")[1].split(":")[0].split("$")[1])
    assert [res.cell(row=r, column=col).value for r in range(first, last + 1)] == \
        [float(x) for x in paper_result.cases[2].Y_over_Q]


def _title_text(title) -> str:
    return "".join(run.t for p in title.tx.rich.p for run in (p.r or []))


def test_inputs_sheet(paper_result, paper_book):
    ws = paper_book["Inputs"]
    rows = {}
    for r in ws.iter_rows(values_only=True):
        if r[0] is not None and r[0] not in rows:
            rows[r[0]] = r[1:]
    case = paper_result.case
    for key, spec in ykq_engine.FIELDS.items():
        if key.startswith("coupling."):
            continue
        assert key in rows, key
        value, unit, meaning = rows[key][:3]
        assert (unit or "") == spec.unit and meaning == spec.meaning
        expected = case.get(key)
        if key == "track.cant_mm":
            assert value == "from eq. (1)"
        elif key == "track.overwidening_mm":
            assert value == "from Table 1"
        elif key in ("twist.twist_per_mille", "twist.measured_unloading", "twist.yq_limit"):  # left empty
            assert expected is None and value == {
                "twist.twist_per_mille": "EN 14363's test twist g_lim (T1)",
                "twist.measured_unloading": "from twist.stiffness_kN_per_mille",
                "twist.yq_limit": "Nadal with the flange angle in use"}[key], key
        else:
            assert value == expected, key
    for i, c in enumerate(case.couplings, 1):
        for name in ("label", "enabled", "preset", "compression_mm", "force_kN", "bg_m"):
            assert rows[f"coupling[{i}].{name}"][0] == getattr(c, name)
    assert rows["contact.profile.name"][0] == "S78"
    assert rows["contact.profile.points"][0] == len(case.contact.profile.lateral_mm) == 25
    for symbol, value, unit, meaning in paper_result.derived.as_rows():
        assert rows[symbol][:3] == (value, unit, meaning)
    assert rows["V_max"][0] == paper_result.derived.vmax_kmh
    assert rows["method.variant"][0] == "paper"
    assert rows["method.a3_eta_zero"][2] == ykq_engine.FIELDS["method.a3_eta_zero"].meaning
    assert rows["program"][0] == f"ykq {ykq_engine.__version__}"
    assert rows["case file"][0] == "paper_ks_r150.toml"
    assert rows["case name"][0] == case.name
    import datetime
    datetime.datetime.fromisoformat(rows["date"][0])  # ISO


def test_unsaved_case_file(paper_result):
    wb = build_workbook(paper_result, None)
    values = [r for r in wb["Inputs"].iter_rows(values_only=True) if r[0] == "case file"]
    assert values[0][1] == "(unsaved case)"


def test_user_text_is_never_a_formula(tmp_path):
    result = _nasty_result()
    assert [c.number for c in result.cases] == [1, 2, 4]  # (3) disabled: not in the report
    path = write_workbook(result, tmp_path / "nasty.xlsx", case_file="=cmd|'-C calc'!A0.toml")
    wb = openpyxl.load_workbook(path)
    res, inp = wb["Results"], wb["Inputs"]
    assert res["A1"].value == NASTY_NAME and res["A1"].data_type == "s"
    heads = [res.cell(row=CASE_HEADER_ROW, column=FIRST_BLOCK_COLUMN + 5 * k).value for k in range(3)]
    assert heads == ["(1) without buffing/draw-gear moment", "(2) +cmd", "(4) -1"]
    found = {}
    for row in inp.iter_rows():
        key = row[0].value
        if key in ("case name", "case file", "coupling[2].label", "coupling[3].label", "coupling[4].label"):
            found[key] = (row[1].value, row[1].data_type)
    assert found == {
        "case name": (NASTY_NAME, "s"),
        "case file": ("=cmd|'-C calc'!A0.toml", "s"),
        "coupling[2].label": ("+cmd", "s"),
        "coupling[3].label": ("@x", "s"),
        "coupling[4].label": ("-1", "s"),
    }
    # no formula anywhere in the workbook
    for ws in wb.worksheets:
        for row in ws.iter_rows():
            for cell in row:
                assert cell.data_type != "f", (ws.title, cell.coordinate)
    # the charts have one series per enabled case, titled as the headers
    assert [s.tx.v for s in wb["Charts"]._charts[0].series] == heads
    # the raw XML holds the text as an inline string, not as a formula
    import zipfile
    with zipfile.ZipFile(path) as z:
        xml = z.read("xl/worksheets/sheet1.xml").decode()
    assert "<f>" not in xml and "<f " not in xml
    assert '<c r="A1" s="1" t="inlineStr"><is><t>=HYPERLINK("http://x","y")</t></is></c>' in xml


def test_control_characters_do_not_break_the_export(tmp_path):
    case = replace(ykq_engine.paper_case(), name="bad\x01name")
    path = write_workbook(ykq_engine.sweep(case), tmp_path / "ctl.xlsx")
    assert openpyxl.load_workbook(path)["Results"]["A1"].value == "bad\ufffdname"


def test_no_enabled_case(tmp_path):
    case = ykq_engine.paper_case()
    case = replace(case, couplings=tuple(replace(c, enabled=False) for c in case.couplings))
    result = ykq_engine.sweep(case)
    assert result.cases == []
    wb = openpyxl.load_workbook(write_workbook(result, tmp_path / "none.xlsx"))
    ws = wb["Results"]
    assert [ws.cell(row=FIRST_DATA_ROW + i, column=1).value for i in range(result.speed_kmh.size)] == \
        [float(v) for v in result.speed_kmh]
    assert wb["Charts"]._charts == []


def test_interrupted_write_keeps_the_old_file(paper_result, tmp_path, monkeypatch):
    path = tmp_path / "out.xlsx"
    write_workbook(paper_result, path)
    old = path.read_bytes()

    real_save = openpyxl.Workbook.save

    def broken_save(self, filename):
        real_save(self, filename)  # writes the whole zip into the temp file ...
        filename.write(b"\0" * 100)
        raise OSError(28, "No space left on device")  # ... then the disk is full

    monkeypatch.setattr(openpyxl.Workbook, "save", broken_save)
    with pytest.raises(WriteError) as err:
        write_workbook(_nasty_result(), path)
    assert str(path) in str(err.value) and "No space left" in str(err.value)
    assert path.read_bytes() == old
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.xlsx"]

    def crash(self, filename):
        filename.write(b"PK\x03\x04 half a zip")
        raise RuntimeError("killed")

    monkeypatch.setattr(openpyxl.Workbook, "save", crash)
    with pytest.raises(RuntimeError):
        write_workbook(paper_result, path)
    assert path.read_bytes() == old
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.xlsx"]


def test_new_file_replaces_the_old(paper_result, tmp_path):
    path = tmp_path / "out.xlsx"
    path.write_bytes(b"old")
    write_workbook(paper_result, path)
    assert openpyxl.load_workbook(path).sheetnames == ["Results", "Verdict", "Assessment", "Inputs", "Charts"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.xlsx"]


def test_missing_folder_raises_write_error(paper_result, tmp_path):
    path = tmp_path / "no" / "such" / "folder" / "out.xlsx"
    with pytest.raises(WriteError) as err:
        write_workbook(paper_result, path)
    assert str(path) in str(err.value)
    assert isinstance(err.value, OSError)


def test_read_only_folder_raises_write_error(paper_result, tmp_path, monkeypatch):
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(stat.S_IRUSR | stat.S_IXUSR)
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        # root ignores the mode bits: refuse the file creation as the kernel does for others
        import tempfile
        real_mkstemp = tempfile.mkstemp

        def mkstemp(*args, dir=None, **kw):
            if Path(dir) == folder:
                raise PermissionError(13, "Permission denied", str(folder))
            return real_mkstemp(*args, dir=dir, **kw)

        monkeypatch.setattr(tempfile, "mkstemp", mkstemp)
    try:
        path = folder / "out.xlsx"
        with pytest.raises(WriteError) as err:
            write_workbook(paper_result, path)
        assert str(path) in str(err.value)
        assert list(folder.iterdir()) == []
    finally:
        folder.chmod(stat.S_IRWXU)


def test_locked_file_raises_write_error(paper_result, tmp_path, monkeypatch):
    """A file open in another program (Excel on Windows): the rename is refused."""
    path = tmp_path / "locked.xlsx"
    path.write_bytes(b"the old report")

    def refuse(src, dst):
        raise PermissionError(13, "Permission denied", str(dst))

    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(WriteError) as err:
        write_workbook(paper_result, path)
    msg = str(err.value)
    assert str(path) in msg and "open in another program" in msg
    assert path.read_bytes() == b"the old report"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["locked.xlsx"]


def test_full_precision_survives_the_file(tmp_path):
    """openpyxl alone would write %.16g; the report writes every float exactly."""
    wb = openpyxl.Workbook()
    values = [42.186028693741164, 0.1 + 0.2, 1 / 3, -1e-300, 2.0 ** 0.5 * 1e20, 5e-324]
    for i, x in enumerate(values, 1):
        wb.active.cell(row=i, column=1, value=x)
    path = tmp_path / "exact.xlsx"
    with path.open("wb") as fh:
        save_exact(wb, fh)
    back = openpyxl.load_workbook(path).active
    assert [back.cell(row=i, column=1).value for i in range(1, len(values) + 1)] == values
    from openpyxl.cell import _writer
    assert _writer.safe_string(0.1 + 0.2) == "0.3"  # openpyxl's own formatting is restored


def test_target_is_a_folder_raises_write_error(paper_result, tmp_path):
    path = tmp_path / "taken.xlsx"
    path.mkdir()
    with pytest.raises(WriteError) as err:
        write_workbook(paper_result, path)
    assert str(path) in str(err.value)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["taken.xlsx"]


def test_report_module_imports_no_qt():
    import subprocess
    import sys
    code = ("import sys, ykq_engine.io.workbook; "
            "bad = [m for m in sys.modules if m.startswith(('PySide', 'PyQt', 'shiboken'))]; "
            "sys.exit(1 if bad else 0)")
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0
    assert Path(report.__file__).parts[-2:] == ("io", "workbook.py")


def _texts(ws) -> list[str]:
    return [c for row in ws.iter_rows(values_only=True) for c in row if isinstance(c, str)]


def test_the_twisted_track_in_the_workbook(paper_book):
    # the paper wagon at R = 150 m on EN 14363's test twist of its 9 m wheelbase, 20/9 + 2 = 4.222
    # per mille, k_t = 2.25 kN/per mille: dQ_t = 9.5 kN; case (4)'s twisted-track Y/Q 1.249 (axle 2
    # interior, rear end angled, V_max) exceeds Nadal's 1.200, its limiting twist 3.80 per mille
    case = ykq_engine.load_case(Path(__file__).parents[1] / "examples" / "paper_ks_r150.toml").set(
        "twist.enabled", True)
    result = ykq_engine.sweep(case)
    v = ykq_engine.assess(result)
    c4 = v.cases[3]
    yq_t = next(k for k in c4.checks if k.name == "Y/Q twist")
    assert yq_t.value == pytest.approx(1.249, abs=5e-4) and yq_t.margin == pytest.approx(-0.049, abs=5e-4)
    assert c4.limiting_twist.yq_per_mille == pytest.approx(3.80, abs=0.005)
    assert v.twist.unloading_kN == pytest.approx(9.5, abs=1e-9)
    wb = build_workbook(result)
    ws = wb[report.VERDICT_SHEET]
    # the check's row: its numbers exact, shown with 3 decimals
    row = next(r for r in range(1, ws.max_row + 1) if ws.cell(row=r, column=1).value == "Y/Q twist"
               and ws.cell(row=r, column=5).value == yq_t.value)
    assert ws.cell(row=row, column=5).number_format == "0.000"
    assert [ws.cell(row=row, column=j).value for j in (10, 11, 12)] == [yq_t.limit, yq_t.margin, "fail"]
    texts = _texts(ws)
    lt = c4.limiting_twist
    assert (f"limiting twist: twisted Y/Q reaches its limit at {lt.yq_per_mille:.3f} \u2030, dQ/Q0 at "
            f"{lt.unloading_per_mille:.3f} \u2030 (empty wagon)") in texts
    # 3.7997 per mille (3.800; the search's tolerance, 0.005 kN of dQ_t, is 0.002 per mille)
    assert "limiting twist: twisted Y/Q reaches its limit at 3.800 \u2030, dQ/Q0 at 9.957 \u2030 (empty wagon)" in texts
    assert "verdict: FAIL (3 of 4 coupling cases pass); the twisted track exceeds its limits in (4)" in texts
    assert report.TWIST_GOVERNS not in texts  # (4): the Y/Q limit 0.876/0.8 is used more than 1.249/1.2
    summary = next(t for t in texts if t.startswith("Twisted track: "))
    assert "twist 4.222 \u2030 (EN 14363's test twist g_lim for 2a* = 9 m" in summary
    assert "k_t = 2.250 kN/\u2030 (twist.stiffness_kN_per_mille = 2.25 kN/\u2030); dQ_t = 9.500 kN" in summary
    assert "dQ_t/Q0 = 0.221 (empty)" in summary
    assert ("Twisted-track limits: Y/Q 1.200 (Nadal with the flange angle in use (twist.yq_limit empty)); "
            "flanging-wheel dQ/Q0 0.6 (twist.unloading_limit; UIC 530-2 / EN 14363: 0.6)") in texts
    # its own sheet after Assessment: the twisted track's columns, one block per case
    assert wb.sheetnames == ["Results", "Verdict", "Assessment", "Twisted track", "Inputs", "Charts"]
    ws = wb[report.TWIST_SHEET]
    qs = ykq_engine.columns.TWIST
    heads = [c.value for c in ws[report.ASSESSMENT_COLUMN_ROW]][1:1 + len(qs)]
    assert heads == [q.header for q in qs]
    assert ws.cell(row=report.ASSESSMENT_CASE_ROW, column=2 + 3 * len(qs)).value == \
        "(4) maximum initial screw tightening"
    col = 2 + 3 * len(qs) + [q.key for q in qs].index("YQ_flange_twist")
    cell = ws.cell(row=report.ASSESSMENT_FIRST_DATA_ROW + result.vmax_index, column=col)
    assert cell.value == float(result.cases[3].YQ_flange_twist[result.vmax_index]) == yq_t.value
    assert cell.number_format == "0.000" and cell.fill.fgColor.rgb.endswith("F4C7C3")  # beyond 1.200: red
    # the Charts sheet: a fourth chart, Y/Q twist of every case from that sheet, and its limit
    chart = wb[report.CHARTS_SHEET]._charts[3]
    j = [q.key for q in qs].index("YQ_flange_twist")
    assert [s.yVal.numRef.f for s in chart.series[:4]] == [
        f"'Twisted track'!${get_column_letter(2 + k * len(qs) + j)}${report.ASSESSMENT_FIRST_DATA_ROW}:"
        f"${get_column_letter(2 + k * len(qs) + j)}${report.ASSESSMENT_FIRST_DATA_ROW + len(result.speed_kmh) - 1}"
        for k in range(4)]
    assert chart.series[4].graphicalProperties.line.dashStyle == "dash"
    assert (chart.y_axis.scaling.min, chart.y_axis.scaling.max) == (0.0, 1.4)  # 1.249, the limit 1.200
    # the twist's inputs as entered
    inputs = {r[0]: r[1] for r in wb[report_inputs.INPUTS_SHEET].iter_rows(values_only=True) if r[0]}
    assert inputs["twist.enabled"] is True and inputs["twist.stiffness_kN_per_mille"] == 2.25
    # a case without the twist: none of it
    assert not [t for t in _texts(paper_book[report.VERDICT_SHEET]) if "twist" in t]
    assert report.TWIST_SHEET not in paper_book.sheetnames


def test_a_study_workbook_has_the_twisted_track_columns():
    # the paper case over the twist 2 .. 6 per mille: case (4)'s worst Y/Q on twisted track crosses
    # Nadal's 1.200 at its limiting twist 3.80 per mille (above 2, below 4 and 6: red there)
    from ykq_engine.studies.run import run_study
    from ykq_engine.studies.study import TWIST_COLUMNS, Axis, Study
    study = run_study(Study(ykq_engine.paper_case().set("twist.enabled", True),
                            (Axis("twist.twist_per_mille", 2.0, 6.0, 3),)))
    ws = report_study.build_study_workbook(study)[report_study.STUDY_SHEET]
    header = next(r for r in range(1, ws.max_row + 1) if ws.cell(row=r, column=2).value == "case")
    heads = [c.value for c in ws[header]]
    col = heads.index("worst Y/Q twist [-]") + 1
    assert heads[-len(TWIST_COLUMNS):] == [q.header for q in TWIST_COLUMNS]
    margin = heads.index("margin Y/Q twist [-]") + 1
    case4 = [r for r in range(header + 1, ws.max_row + 1) if ws.cell(row=r, column=2).value == 4]
    values = [ws.cell(row=r, column=col).value for r in case4]
    c4 = study.cases[3]
    assert values == [float(x) for x in c4.YQ_flange_twist]
    assert values[0] < 1.2 < values[1] and values[1] < values[2]
    fills = [ws.cell(row=r, column=margin).fill.fgColor.rgb for r in case4]
    assert [f.endswith("F4C7C3") for f in fills] == [False, True, True]
