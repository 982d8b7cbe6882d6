"""Render the workbooks as LibreOffice prints them, for looking at every page and for the
pictures in docs/ (report-*.png).

    python tools/render_workbook.py OUT_DIR            # every page of every workbook as PNG
    python tools/render_workbook.py OUT_DIR --docs     # also the pictures in docs/

Needs LibreOffice (soffice, e.g. Debian's libreoffice-calc-nogui) and pdftoppm (poppler-utils);
the workbooks: the paper case, a 45 deg flange angle (beyond Nadal), the paper case with the
front end angled (a flanging wheel's Y/Q below 0), the measured wheel on UIC60 (a wheel/rail
pair: the Contact sheet), a case with a speed that is not assessable and a radius study.
"""

import shutil
import subprocess
import sys
from pathlib import Path

import ykq_engine
from ykq_engine.io.casefile import read_case
from ykq_engine.io.workbook import write_workbook
from ykq_engine.io.workbook_study import write_study_workbook
from ykq_engine.studies.run import run_study
from ykq_engine.studies.study import Axis, Study

ROOT = Path(__file__).resolve().parents[1]
DPI = 80

#: docs picture -> (workbook, page to find by its sheet name in the header, the n-th such page)
DOCS = {
    "report-results.png": ("paper", "Results", 1),
    "report-verdict.png": ("nadal45", "Verdict", 1),
    "report-assessment.png": ("paper", "Assessment", 1),
    "report-charts.png": ("front_end", "Charts", 1),
    "report-contact.png": ("pair", "Contact", 1),
    "report-study.png": ("study", "Study", 1),
}


def workbooks(out: Path) -> dict[str, Path]:
    paper = ykq_engine.paper_case()
    pair, _ = read_case(ROOT / "examples" / "car7216_uic60_r150.toml")
    bad = paper.set("wagon.pitch_m", 4.0).set("track.radius_m", 140.0).set("method.coupling_model", "front_end") \
        .set("speed.first_kmh", 20.0).set("speed.step_kmh", 1.0).set("coupling[2].force_kN", 150.0) \
        .set("coupling[2].bg_m", 0.634)
    cases = {"paper": paper, "nadal45": paper.set("limits.flange_angle_deg", 45.0),
             "front_end": paper.set("method.coupling_model", "front_end"), "pair": pair, "not_assessable": bad}
    paths = {}
    for name, case in cases.items():
        paths[name] = write_workbook(ykq_engine.sweep(case), out / f"{name}.xlsx")
    study = run_study(Study(paper, (Axis("track.radius_m", 100.0, 350.0, 26),)))
    paths["study"] = write_study_workbook(study, out / "study.xlsx")
    return paths


def render(xlsx: Path, out: Path) -> list[Path]:
    """The workbook's printed pages as PNG files, in order."""
    subprocess.run(["soffice", "--headless", "--convert-to", "pdf", "--outdir", str(out), str(xlsx)],
                   check=True, capture_output=True)
    pdf = out / (xlsx.stem + ".pdf")
    subprocess.run(["pdftoppm", "-r", str(DPI), "-png", str(pdf), str(out / xlsx.stem)], check=True)
    return sorted(out.glob(xlsx.stem + "-*.png"))


def sheet_of(pdf: Path, page: int) -> str:
    """The sheet a printed page belongs to: the last word of its header line."""
    text = subprocess.run(["pdftotext", "-f", str(page), "-l", str(page), "-layout", str(pdf), "-"],
                          check=True, capture_output=True, text=True).stdout
    first = next((ln for ln in text.splitlines() if ln.strip()), "")
    return first.split()[-1] if first.split() else ""


def main(argv) -> int:
    if len(argv) < 1 or not all(shutil.which(t) for t in ("soffice", "pdftoppm", "pdftotext")):
        print(__doc__)
        return 2
    out = Path(argv[0])
    out.mkdir(parents=True, exist_ok=True)
    pages = {}
    for name, xlsx in workbooks(out).items():
        pngs = render(xlsx, out)
        pages[name] = [(sheet_of(out / f"{name}.pdf", k), png) for k, png in enumerate(pngs, 1)]
        print(f"{name}: " + " ".join(f"{k}:{sheet}" for k, (sheet, _) in enumerate(pages[name], 1)))
    if "--docs" in argv:
        for picture, (name, sheet, nth) in DOCS.items():
            png = [p for s, p in pages[name] if s == sheet][nth - 1]
            shutil.copyfile(png, ROOT / "docs" / picture)
            print(f"docs/{picture}: {name}, {sheet} page {nth}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
