"""HTML and PDF rendering of the report from the jinja2 templates in ``report/templates/``.

Two reports from one analysis (:data:`REPORTS`): the certificate (``report.*``, the customer's)
and the engineering report (``engineering.*``). Each HTML is one self-contained file: the CSS is
inlined and the figures are inline SVG, so it opens in a browser without network access. The
PDF is printed from the same HTML (A4 pages with page numbers from the CSS ``@page`` rules) by
:mod:`.pdf_engine`, dated from the campaign's start, so the same analysis gives the same PDF
bytes.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Iterable

import jinja2

from .figure_pool import drawn_in_parallel
from .text import display_text, strip_controls
from .view import ReportView, verdict_class

if TYPE_CHECKING:  # pragma: no cover
    from ..assessment.record import Analysis
    from .certificate_types import CertificateView

#: The report templates and style sheets, package data beside this module (in a checkout and
#: in an installed wheel alike).
TEMPLATES = Path(__file__).resolve().parent / "templates"


def templates_dir() -> Path:
    """Folder of the report templates (:data:`TEMPLATES`); a clear error when an incomplete
    installation lost them."""
    if not (TEMPLATES / "report.html.j2").is_file():
        raise FileNotFoundError(f"report templates not found in {TEMPLATES}; reinstall "
                                "iso15066-report")
    return TEMPLATES


def report_environment() -> jinja2.Environment:
    """The jinja2 environment of every page the package writes (the reports, the fleet
    summary): templates from :func:`templates_dir`, autoescape on, every ``{{ ... }}`` through
    :func:`_finalize`."""
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(templates_dir())),
        autoescape=True,  # every string from a log is escaped (XSS test)
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        trim_blocks=False,
        lstrip_blocks=False,
        finalize=_finalize,
    )
    env.filters["verdict_class"] = verdict_class
    return env


def _finalize(value: object) -> object:
    """Every ``{{ ... }}`` of the templates: text from the logs without control and bidi
    characters, cut and with break opportunities in long words (:mod:`.text`); markup the
    package made (figures, CSS) and numbers are left alone."""
    if isinstance(value, jinja2.utils.markupsafe.Markup):  # never bidi or NUL, even in SVG
        return jinja2.utils.markupsafe.Markup(strip_controls(str(value)))
    if isinstance(value, str):
        return display_text(value)
    return value


#: The two reports of one analysis: (template, style sheets, file stem) of each.
REPORTS = {
    "certificate": ("certificate.html.j2", ("report.css", "certificate.css"), "report"),
    "engineering": ("report.html.j2", ("report.css",), "engineering"),
}


def html_from_view(view: "ReportView | CertificateView", report: str = "engineering") -> str:
    """The HTML text of one report (``"certificate"`` or ``"engineering"``) for its view."""
    template_name, sheets, _ = REPORTS[report]
    env = report_environment()
    css = "\n".join((templates_dir() / name).read_text(encoding="utf-8") for name in sheets)
    template = env.get_template(template_name)
    return template.render(view=view, css=jinja2.utils.markupsafe.Markup(css))


def report_view(analysis: "Analysis", report: str, campaign_folder: Path | None = None
                ) -> "ReportView | CertificateView":
    """What one report shows, ready for its template (figures drawn or deferred).

    Parameters
    ----------
    analysis : Analysis
        The campaign's analysis.
    report : str
        One of :data:`REPORTS`: ``"certificate"`` or the full report.
    campaign_folder : Path, optional
        The campaign folder (the certificate's photos are read from it).

    Returns
    -------
    ReportView or CertificateView
        The certificate's view for ``"certificate"``, else the full report's.
    """
    if report == "certificate":
        from .certificate_view import build_certificate

        return build_certificate(analysis, campaign_folder)
    from .assemble import build_view

    return build_view(analysis)


def pdf_from_html(html: str, path: Path, *, source_date_epoch: int | None = None) -> None:
    """Write the A4 PDF of a report's HTML text to ``path`` (:mod:`.pdf_engine`: headless
    Chromium where installed, else WeasyPrint; the same bytes for the same HTML)."""
    from .pdf_engine import write_pdf

    write_pdf(html, Path(path), source_date_epoch=source_date_epoch,
              base_url=str(templates_dir()))


def pdf_from_view(view: "ReportView | CertificateView", path: Path, *,
                  source_date_epoch: int | None = None, report: str = "engineering") -> None:
    """Write the PDF of one report's view to ``path`` (WeasyPrint, A4)."""
    pdf_from_html(html_from_view(view, report), path, source_date_epoch=source_date_epoch)


def render_html(analysis: "Analysis", path: Path, report: str = "certificate") -> None:
    """Write one self-contained HTML report of ``analysis`` to ``path`` (UTF-8).

    Parameters
    ----------
    analysis : Analysis
        What :func:`iso15066_report.assessment.campaign.pipeline.analyze` returned.
    path : Path
        Output file.
    report : str
        ``"certificate"`` (the customer's report, default) or ``"engineering"``.
    """
    text = html_from_view(report_view(analysis, report), report)
    Path(path).write_bytes(text.encode("utf-8"))


def render_reports(analysis: "Analysis", folder: Path, formats: Iterable[str],
                   reports: Iterable[str] = tuple(REPORTS),
                   campaign_folder: Path | None = None) -> list[Path]:
    """Write each of ``reports`` (certificate: ``report.*``, engineering: ``engineering.*``)
    in each of ``formats`` into ``folder``, drawing every figure once (a figure both reports
    show is drawn once); ``campaign_folder`` gives the certificate its set-up photos."""
    from .assemble import campaign_epoch

    wanted, chosen = set(formats), [r for r in REPORTS if r in set(reports)]
    # The figures are recorded, then drawn (figure_pool); the templates' filter of markup
    # (strip_controls, _finalize) is applied to each SVG as to its placeholder.
    views, fill = drawn_in_parallel(
        lambda: {r: report_view(analysis, r, campaign_folder) for r in chosen})
    written, printing = [], []
    for report in chosen:
        stem = REPORTS[report][2]
        html = fill(html_from_view(views[report], report), strip_controls)
        if "html" in wanted:
            (folder / f"{stem}.html").write_bytes(html.encode("utf-8"))
            written.append(folder / f"{stem}.html")
        if "pdf" in wanted:
            printing.append((html, folder / f"{stem}.pdf"))
            written.append(folder / f"{stem}.pdf")
    if printing:  # both PDFs at once (pdf_engine)
        from .pdf_engine import write_pdfs

        write_pdfs(printing, source_date_epoch=campaign_epoch(analysis),
                   base_url=str(templates_dir()))
    return written


def render_pdf(analysis: "Analysis", path: Path, report: str = "certificate") -> None:
    """Write one A4 PDF report of ``analysis`` to ``path`` (same templates as the HTML)."""
    from .assemble import campaign_epoch

    pdf_from_view(report_view(analysis, report), Path(path),
                  source_date_epoch=campaign_epoch(analysis), report=report)
