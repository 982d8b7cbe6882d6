"""The PDF report's S-curve section (``pdf_s_curve.s_curve_html``): where the case's [propel]
differs from the defaults, Z_max of both layouts as the engine computes it, the diagram."""

import numpy as np
import pytest
from PySide6.QtGui import QImage

import ykq_engine
from ykq_engine.propelling import s_curve
from ykq_gui import pdf_report, pdf_s_curve

from .test_pdf_report import pdf_text


def test_a_case_with_its_own_propel_has_the_s_curve_page(tmp_path):
    case = ykq_engine.paper_case().set("propel.force_max_kN", 400.0)
    pr = s_curve.propel(case)
    z0, z6 = pr.results[("empty", 0.0)], pr.results[("empty", 6.0)]
    # the paper's wagon: about 116.85 kN with no straight, 118.63 kN with 6 m, both set by Y/Q
    assert (z0.z_max_kN, z6.z_max_kN) == (pytest.approx(116.85, abs=0.01), pytest.approx(118.63, abs=0.01))
    out = pdf_report.write_pdf(ykq_engine.sweep(case), tmp_path / "propel.pdf")
    _, pages = pdf_text(out)
    page = next(p for p in pages if "S-curve Propelling through an S-curve" in p)
    for r, straight in ((z0, 0), (z6, 6)):
        assert (f"empty {straight}.0 {r.z_max_kN:.2f} {r.z_max_station_m:.2f} Y/Q at station "
                f"{r.z_max_station_m:.2f} m") in page
    assert "from 0 to 400 kN" in page
    # the diagram: a picture on that page, its curves in the S-curve tab's colours, the limit red
    import pypdf
    index = pages.index(page)
    assert len(pypdf.PdfReader(str(out)).pages[index].images) == 1
    image = pdf_s_curve.s_curve_image(pr, 700).convertToFormat(QImage.Format_RGB888)
    rgb = np.frombuffer(image.constBits(), np.uint8).reshape(image.height(), image.bytesPerLine())
    rgb = rgb[:, :3 * image.width()].reshape(image.height(), image.width(), 3).astype(int)
    for colour in ((0x15, 0x65, 0xC0), (0x2E, 0x7D, 0x32), (0xB7, 0x1C, 0x1C)):
        assert np.any(np.all(np.abs(rgb - colour) <= 24, axis=-1)), colour
    # the section comes after the diagrams and before the inputs
    order = [next(i for i, p in enumerate(pages) if word in p) for word in
             ("Y/Q of the flanging wheel against V", "S-curve Propelling", "Curve radius R track.radius_m")]
    assert order == sorted(order)


def test_a_case_without_its_own_propel_has_none(tmp_path):
    out = pdf_report.write_pdf(ykq_engine.sweep(ykq_engine.paper_case()), tmp_path / "plain.pdf")
    _, pages = pdf_text(out)
    assert not any("Propelling through an S-curve" in p for p in pages)


def test_report_propel_writes_the_section_for_the_default_layouts(tmp_path, capsys):
    from .test_pdf_report import EXAMPLE, report
    out = tmp_path / "default.pdf"
    assert report(["report", EXAMPLE, "--pdf", out, "--propel"]) == 0, capsys.readouterr().err
    _, pages = pdf_text(out)
    r = s_curve.propel(ykq_engine.load_case(EXAMPLE)).results[("empty", 0.0)]
    page = next(p for p in pages if "S-curve Propelling through an S-curve" in p)
    assert f"empty 0.0 {r.z_max_kN:.2f} {r.z_max_station_m:.2f} Y/Q at station" in page
    assert "from 0 to 500 kN" in page
