"""The PDF engines (:mod:`iso15066_report.report.pdf_engine`): Chromium by default where it is
installed (.ci/run installs it), WeasyPrint on request; both give the same bytes twice, dated
from the campaign, never from the clock."""

from __future__ import annotations

import io
import os
import re
from pathlib import Path

import pytest
from pypdf import PdfReader

from iso15066_report.errors import ReportError
from iso15066_report.report import devtools_print, pdf_engine

#: 2026-01-01 00:00:00 UTC: the date the PDF must carry.
EPOCH = 1_767_225_600
HTML = """<!DOCTYPE html><html><head><meta charset="utf-8"><style>
@page { size: A4; margin: 20mm; @bottom-right { content: "Page " counter(page) " of "
counter(pages); } }
section { break-after: page; }
</style></head><body><section><h1>One</h1></section><section><h1>Two</h1></section></body></html>
"""


@pytest.mark.parametrize("name", ["chromium", "weasyprint"])
def test_each_engine_prints_the_same_bytes_twice_dated_from_the_campaign(
        name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(pdf_engine.ENV, name)
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    assert pdf_engine.engine() == name
    first, second = tmp_path / "a.pdf", tmp_path / "b.pdf"
    for path in (first, second):
        pdf_engine.write_pdf(HTML, path, source_date_epoch=EPOCH, base_url=str(tmp_path))
    assert first.read_bytes() == second.read_bytes()
    reader = PdfReader(str(first))
    pages = [" ".join(p.extract_text().split()) for p in reader.pages]
    assert len(pages) == 2  # the CSS page breaks ...
    assert "Page 1 of 2" in pages[0] and "Page 2 of 2" in pages[1]  # ... and margin boxes
    assert "One" in pages[0] and "Two" in pages[1]
    created = reader.metadata.get("/CreationDate")
    assert created is None or str(created).startswith("D:20260101000000")


def test_chromium_is_the_default_where_installed(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(pdf_engine.ENV, raising=False)
    assert pdf_engine.chromium() is not None, "install Debian's chromium (.ci/run does)"
    assert pdf_engine.engine() == "chromium"


def test_an_unknown_engine_is_a_one_line_error(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(pdf_engine.ENV, "prince")
    with pytest.raises(ReportError, match=r"ISO15066_REPORT_PDF_ENGINE='prince': choose "
                                          r"chromium or weasyprint"):
        pdf_engine.engine()


def test_fixed_dates_keep_every_byte_offset() -> None:
    # The same length: the cross-reference table's offsets stay right.
    pdf = b"1 0 obj\n<< /CreationDate (D:20261222045334+00'00') /ModDate " \
          b"(D:20261222045334+00'00') >>\nendobj\n"
    fixed = pdf_engine._fixed_dates(pdf, EPOCH)
    assert len(fixed) == len(pdf)
    assert fixed.count(b"(D:20260101000000+00'00')") == 2


@pytest.mark.skipif(pdf_engine.chromium() is None, reason="no Chromium here")
def test_chromium_prints_the_certificate_to_the_same_bytes_alone_or_beside_another(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # Chromium's tagged PDF numbers its structure by DOM node ids, which shift with what the
    # browser built before (the sample certificate printed alone and beside the engineering
    # report differed in 22 bytes); renumbered in order they are the same, and the file reads.
    monkeypatch.setenv(pdf_engine.ENV, "chromium")
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    golden = Path(__file__).parents[1] / "golden"
    certificate = (golden / "sample_report.html").read_text(encoding="utf-8")
    templates = str(Path(__file__).resolve().parents[2] / "iso15066_report" / "report" / "templates")
    alone, beside = tmp_path / "alone.pdf", tmp_path / "beside.pdf"
    pdf_engine.write_pdf(certificate, alone, source_date_epoch=EPOCH, base_url=templates)
    pdf_engine.write_pdfs([(certificate, beside), (HTML, tmp_path / "other.pdf")],
                          source_date_epoch=EPOCH, base_url=templates)
    # alone: Chromium's --print-to-pdf; beside another: both in one browser over the DevTools
    # pipe (report/devtools_print.py). The same bytes either way.
    assert alone.read_bytes() == beside.read_bytes()
    ids = re.findall(rb"\(node(\d{8})\)", alone.read_bytes())
    assert ids and min(int(i) for i in ids) == 1  # renumbered from 1, in order
    assert len(PdfReader(str(alone)).pages) == 9  # tests/golden/sample_pdf.yml


@pytest.mark.skipif(pdf_engine.chromium() is None, reason="no Chromium here")
def test_a_chromium_that_cannot_print_over_the_pipe_prints_a_browser_per_pdf(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # Chromium 150 answered Page.printToPDF with "Printing failed": a browser that fails over
    # the DevTools pipe (here the real one behind a wrapper that refuses the pipe switch) must
    # still give both PDFs, by a browser per PDF, with the bytes of the one-browser print.
    real = pdf_engine.chromium()
    wrapper = tmp_path / "bin" / "chromium"
    wrapper.parent.mkdir()
    wrapper.write_text("#!/bin/sh\n"
                       'for a in "$@"; do [ "$a" = --remote-debugging-pipe ] && exit 1; done\n'
                       f'exec "{real}" "$@"\n')
    wrapper.chmod(0o755)
    monkeypatch.setenv(pdf_engine.ENV, "chromium")
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    other = HTML.replace("One", "Three")
    jobs = [(HTML, tmp_path / "one-a.pdf"), (other, tmp_path / "one-b.pdf")]
    pdf_engine.write_pdfs(jobs, source_date_epoch=EPOCH, base_url=str(tmp_path))
    monkeypatch.setenv("PATH", f"{wrapper.parent}:{os.environ['PATH']}")
    assert pdf_engine.chromium() == str(wrapper)
    jobs_each = [(HTML, tmp_path / "each-a.pdf"), (other, tmp_path / "each-b.pdf")]
    pdf_engine.write_pdfs(jobs_each, source_date_epoch=EPOCH, base_url=str(tmp_path))
    for (_, one), (_, each) in zip(jobs, jobs_each):
        assert each.read_bytes() == one.read_bytes()
    # the first print went over the pipe (the real browser prints there), the second could not
    page = tmp_path / "page.html"
    page.write_text(HTML, encoding="utf-8")
    flags = tuple(f for f in pdf_engine.CHROMIUM_FLAGS if f != "--no-pdf-header-footer")
    (printed,) = devtools_print.print_pdfs(real, flags, [page], tmp_path / "p1", 120)
    assert printed.startswith(b"%PDF-") and len(PdfReader(io.BytesIO(printed)).pages) == 2
    with pytest.raises(devtools_print.DevToolsError, match="closed its DevTools pipe"):
        devtools_print.print_pdfs(str(wrapper), flags, [page], tmp_path / "p2", 120)
    assert "Three" in PdfReader(str(tmp_path / "each-b.pdf")).pages[0].extract_text()
