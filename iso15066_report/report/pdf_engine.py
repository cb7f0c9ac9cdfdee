"""Print a report's HTML to an A4 PDF: headless Chromium where it is installed, else WeasyPrint.

Measured on the sample (``benchmarks/report.py``, loaded 2-core machine): Chromium prints the
certificate and the engineering report in 7.9 s of CPU against WeasyPrint's 21.8 s (WeasyPrint
lays out every table cell and SVG node in Python). Chromium prints both in one browser over its
DevTools pipe (:mod:`.devtools_print`, the same bytes as ``--print-to-pdf``, a browser start-up
less); a Chromium that cannot print there gets one browser process per PDF, side by side.
Both read the same HTML and CSS (``@page`` size and margins,
"Page N of M" in the margin boxes). What Chromium does not support is left out of its PDFs, not
faked: the running region title of the page header (CSS ``string-set``) and the page numbers of
the table of contents (``target-counter``); the contents stay links to their sections.

Reproducible bytes: Chromium's PDF is the same for the same HTML except its creation and
modification dates, which :func:`_fixed_dates` sets to the campaign's start (the same-length
``D:`` string, so every byte offset of the file stays valid), and the ids of its tagged
structure (DOM node numbers that shift between runs), which :func:`_fixed_node_ids` renumbers
in order (same length); WeasyPrint reads
``SOURCE_DATE_EPOCH``. ``ISO15066_REPORT_PDF_ENGINE=weasyprint`` (or ``chromium``) chooses the
engine explicitly; the PDF's producer names it.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Iterator

from ..errors import MissingExtraError, ReportError, missing_extra_message, require_extra

ENV = "ISO15066_REPORT_PDF_ENGINE"
#: Names of a Chromium binary, in the order they are looked for on PATH.
CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome")
#: [s] a print that takes longer is a hung browser: an error, never a half PDF.
TIMEOUT_S = 300
#: Chromium's switches: headless, no profile state, no network, no GPU, no header or footer
#: of its own (the report's CSS has them).
CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--no-pdf-header-footer",
                  "--no-first-run", "--disable-extensions", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--disable-default-apps",
                  "--host-resolver-rules=MAP * ~NOTFOUND", "--single-process")


def chromium() -> str | None:
    """Path of the Chromium binary, or None."""
    return next((p for p in map(shutil.which, CHROMIUM_NAMES) if p), None)


def engine() -> str:
    """``"chromium"`` or ``"weasyprint"``: the environment's choice, else Chromium if found."""
    chosen = os.environ.get(ENV, "").strip().lower()
    if chosen in ("chromium", "weasyprint"):
        return chosen
    if chosen:
        raise ReportError(f"{ENV}={chosen!r}: choose chromium or weasyprint")
    return "chromium" if chromium() else "weasyprint"


def require_engine() -> None:
    """Raise before any work when no PDF can be printed here: the chosen (or found) engine
    is missing. Chromium on PATH needs no extra; WeasyPrint is the ``[pdf]`` extra (looked
    for without importing it: its import alone takes about a second)."""
    if engine() == "chromium":
        if chromium() is None:
            raise ReportError(f"{ENV}=chromium, but no Chromium found on PATH "
                              f"({', '.join(CHROMIUM_NAMES)})")
        return
    require_extra("pdf")


def write_pdf(html: str, path: Path, *, source_date_epoch: int | None,
              base_url: str) -> None:
    """Write the PDF of ``html`` to ``path`` with the engine of :func:`engine`."""
    write_pdfs([(html, Path(path))], source_date_epoch=source_date_epoch, base_url=base_url)


def write_pdfs(jobs: list[tuple[str, Path]], *, source_date_epoch: int | None,
               base_url: str) -> None:
    """Write each (HTML text, PDF path) of ``jobs``: with Chromium all in one browser over its
    DevTools pipe, else (a Chromium that cannot print there) one browser process per PDF side
    by side; with WeasyPrint one after the other."""
    if engine() != "chromium":
        for html, path in jobs:
            _weasyprint_pdf(html, Path(path), source_date_epoch, base_url)
        return
    binary = chromium()
    if binary is None:
        raise ReportError(f"{ENV}=chromium, but no Chromium found on PATH "
                          f"({', '.join(CHROMIUM_NAMES)})")
    given = os.environ.get("SOURCE_DATE_EPOCH", "").strip()
    stamp = int(given) if given.isdigit() else (source_date_epoch or 0)
    with tempfile.TemporaryDirectory(prefix="iso15066-report-print-") as work:
        if len(jobs) > 1 and _print_in_one_browser(binary, jobs, Path(work), stamp):
            return
        running = []
        try:
            for k, (html, path) in enumerate(jobs):
                running.append((_start(binary, html, Path(work) / str(k)), Path(path),
                                Path(work) / str(k) / "report.pdf"))
            for process, path, out in running:
                _finish(process, path, out, stamp)
        finally:
            for process, _, _ in running:
                if process.poll() is None:
                    process.kill()
                    process.wait()


def _print_in_one_browser(binary: str, jobs: list[tuple[str, Path]], work: Path,
                          stamp: int) -> bool:
    """Print every job in one browser over the DevTools pipe (the same bytes, a browser
    start-up less per PDF); False when that browser could not, and nothing was written."""
    from .devtools_print import DevToolsError, print_pdfs

    pages = []
    for k, (html, _) in enumerate(jobs):
        page = work / f"one-{k}" / "report.html"  # the name is the title of a page without one
        page.parent.mkdir()
        page.write_text(html, encoding="utf-8")
        pages.append(page)
    flags = tuple(f for f in CHROMIUM_FLAGS if f != "--no-pdf-header-footer")
    try:
        printed = print_pdfs(binary, flags, pages, work / "one-profile", TIMEOUT_S)
    except DevToolsError:
        return False  # a browser per PDF instead (an older Chromium fails to print here)
    for (_, path), pdf in zip(jobs, printed):
        Path(path).write_bytes(_fixed_node_ids(_fixed_dates(pdf, stamp)))
    return True


def _weasyprint_pdf(html: str, path: Path, epoch: int | None, base_url: str) -> None:
    try:
        import weasyprint  # slow import; only the PDF needs it
    except ImportError as error:  # the [pdf] extra not installed
        raise MissingExtraError(missing_extra_message("pdf")) from error

    with _source_date_epoch(epoch):
        weasyprint.HTML(string=html, base_url=base_url).write_pdf(str(path))


def _start(binary: str, html: str, work: Path) -> "subprocess.Popen[str]":
    """One headless Chromium printing ``html`` into ``work``/report.pdf (its own profile)."""
    work.mkdir()
    page = work / "report.html"
    page.write_text(html, encoding="utf-8")
    command = [binary, *CHROMIUM_FLAGS, f"--user-data-dir={work / 'profile'}",
               f"--print-to-pdf={work / 'report.pdf'}", page.as_uri()]
    return subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)


def _finish(process: "subprocess.Popen[str]", path: Path, out: Path, stamp: int) -> None:
    try:
        _, stderr = process.communicate(timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise ReportError(f"{path.name}: Chromium did not print within {TIMEOUT_S} s") from None
    if process.returncode != 0 or not out.is_file() or out.stat().st_size == 0:
        last = ((stderr or "").strip().splitlines() or ["no message"])[-1]
        raise ReportError(f"{path.name}: Chromium failed to print (exit "
                          f"{process.returncode}): {last}")
    path.write_bytes(_fixed_node_ids(_fixed_dates(out.read_bytes(), stamp)))


def _pdf_date(epoch: int) -> bytes:
    """``D:YYYYMMDDHHMMSS+00'00'`` of ``epoch`` [s], Chromium's own format."""
    moment = _dt.datetime.fromtimestamp(epoch, tz=_dt.timezone.utc)
    return moment.strftime("D:%Y%m%d%H%M%S+00'00'").encode("ascii")


_DATE = re.compile(rb"/(CreationDate|ModDate) \(D:\d{14}[+-Z][^)]*\)")


def _fixed_dates(pdf: bytes, epoch: int) -> bytes:
    """``pdf`` with its creation and modification dates set to ``epoch``, each date string
    replaced by one of the same length (the cross-reference offsets stay right).

    >>> _fixed_dates(b"/CreationDate (D:20261222045334+00'00')", 0)
    b"/CreationDate (D:19700101000000+00'00')"
    """
    date = _pdf_date(epoch)

    def replace(match: re.Match[bytes]) -> bytes:
        old = match.group(0)
        new = b"/" + match.group(1) + b" (" + date + b")"
        return new if len(new) == len(old) else old

    return _DATE.sub(replace, pdf)


_NODE = re.compile(rb"\(node(\d{8})\)")


def _fixed_node_ids(pdf: bytes) -> bytes:
    """``pdf`` with the ids of its tagged structure (``(node00000020)``: Chromium's DOM node
    numbers, which shift with what the browser built before the page, so two prints of the
    same HTML differ) renumbered 1, 2, ... in their numeric order: the same length, every
    reference and the sorted ``/IDTree`` keys kept.

    >>> _fixed_node_ids(b"/ID (node00000022) /ID (node00000020) [(node00000020) 1 0 R]")
    b'/ID (node00000002) /ID (node00000001) [(node00000001) 1 0 R]'
    """
    found = sorted({int(m) for m in _NODE.findall(pdf)})
    new = {n: k for k, n in enumerate(found, start=1)}
    return _NODE.sub(lambda m: b"(node%08d)" % new[int(m.group(1))], pdf)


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
