"""HTML and PDF rendering of the report from the jinja2 templates in ``templates/``.

The HTML is one self-contained file: the CSS is inlined and the figures are inline SVG, so it
opens in a browser without network access. The PDF is made by WeasyPrint from the same HTML (A4
pages with page numbers from the CSS ``@page`` rules). WeasyPrint embeds font timestamps unless
``SOURCE_DATE_EPOCH`` is set; :func:`render_pdf` sets it from the campaign date when the
environment does not, so the same analysis gives the same PDF bytes.
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path
from typing import TYPE_CHECKING, Iterable, Iterator

import jinja2

from ..errors import MissingExtraError, missing_extra_message
from .figure_pool import drawn_in_parallel
from .text import display_text, strip_controls
from .view import ReportView, verdict_class

if TYPE_CHECKING:  # pragma: no cover
    from ..record import Analysis

_PACKAGE_DIR = Path(__file__).resolve().parent.parent


def templates_dir() -> Path:
    """Folder of the report templates: inside the installed package, else the repository's."""
    for candidate in (_PACKAGE_DIR / "templates", _PACKAGE_DIR.parent / "templates"):
        if (candidate / "report.html.j2").is_file():
            return candidate
    raise FileNotFoundError(
        f"report templates not found in {_PACKAGE_DIR / 'templates'} or "
        f"{_PACKAGE_DIR.parent / 'templates'}; reinstall iso15066-report"
    )


def _environment() -> jinja2.Environment:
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


def html_from_view(view: ReportView) -> str:
    """The report's HTML text for a :class:`ReportView`."""
    env = _environment()
    css = (templates_dir() / "report.css").read_text(encoding="utf-8")
    template = env.get_template("report.html.j2")
    return template.render(view=view, css=jinja2.utils.markupsafe.Markup(css))


def pdf_from_html(html: str, path: Path, *, source_date_epoch: int | None = None) -> None:
    """Write the PDF of the report's HTML text to ``path`` (WeasyPrint, A4)."""
    try:
        import weasyprint  # slow import; only the PDF needs it
    except ImportError as error:  # the [pdf] extra not installed
        raise MissingExtraError(missing_extra_message("pdf")) from error

    with _source_date_epoch(source_date_epoch):
        document = weasyprint.HTML(string=html, base_url=str(templates_dir()))
        document.write_pdf(str(path))


def pdf_from_view(view: ReportView, path: Path, *, source_date_epoch: int | None = None) -> None:
    """Write the PDF of a :class:`ReportView` to ``path`` (WeasyPrint, A4)."""
    pdf_from_html(html_from_view(view), path, source_date_epoch=source_date_epoch)


@contextlib.contextmanager
def _source_date_epoch(default: int | None) -> Iterator[None]:
    """Set ``SOURCE_DATE_EPOCH`` for the duration of the block unless the caller already did."""
    if default is None or "SOURCE_DATE_EPOCH" in os.environ:
        yield
        return
    os.environ["SOURCE_DATE_EPOCH"] = str(int(default))
    try:
        yield
    finally:
        os.environ.pop("SOURCE_DATE_EPOCH", None)


def render_html(analysis: "Analysis", path: Path) -> None:
    """Write the self-contained HTML report of ``analysis`` to ``path`` (UTF-8).

    Parameters
    ----------
    analysis : Analysis
        What :func:`iso15066_report.analysis.pipeline.analyze` returned.
    path : Path
        Output file.
    """
    from .assemble import build_view

    text = html_from_view(build_view(analysis))
    Path(path).write_bytes(text.encode("utf-8"))


def render_reports(analysis: "Analysis", folder: Path, formats: Iterable[str]) -> list[Path]:
    """Write ``report.html`` and/or ``report.pdf`` into ``folder``, drawing the figures once."""
    from .assemble import build_view, campaign_epoch

    wanted = set(formats)
    # The figures are recorded, then drawn (figure_pool); the templates' filter of markup
    # (strip_controls, _finalize) is applied to each SVG as to its placeholder.
    view, fill = drawn_in_parallel(lambda: build_view(analysis))
    html = fill(html_from_view(view), strip_controls)
    written = []
    if "html" in wanted:
        (folder / "report.html").write_bytes(html.encode("utf-8"))
        written.append(folder / "report.html")
    if "pdf" in wanted:
        pdf_from_html(html, folder / "report.pdf", source_date_epoch=campaign_epoch(analysis))
        written.append(folder / "report.pdf")
    return written


def render_pdf(analysis: "Analysis", path: Path) -> None:
    """Write the A4 PDF report of ``analysis`` to ``path`` (same templates as the HTML)."""
    from .assemble import build_view, campaign_epoch

    pdf_from_view(build_view(analysis), Path(path),
                  source_date_epoch=campaign_epoch(analysis))
