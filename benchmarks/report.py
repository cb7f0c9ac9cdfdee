"""The cost of the reports on the sample campaign, side by side (issue 23).

Run from the repository root::

    python3 benchmarks/report.py            # --rounds 3 for the median of three rounds,
                                            # --whole 5 for five rounds of the whole command

What it measures, in one process, on one analysis of ``sample_logs`` (read once):

1. **Figures**: the CPU seconds of drawing every figure of both reports once, in turn (the
   figures a report shows twice are drawn once, as ``analyze`` does); matplotlib is imported
   before the clock starts (its import is a cost of any figure, not of these).
2. **The HTML run and the PDF run**: ``render_reports`` into a fresh folder with ``html`` and
   with ``html,pdf`` (both reports), each round in the order html, pdf, pdf, html; CPU seconds of
   this process and of every child process (Chromium) that ended
   (``RUSAGE_CHILDREN``), and wall seconds. Chromium runs in one process (``--single-process``,
   :data:`iso15066_report.report.pdf_engine.CHROMIUM_FLAGS`), reaped, so all of its CPU is
   counted.
   The analysis itself is the same in both runs and is measured apart (``analyze()``), so the
   ratio of whole ``analyze`` commands is printed too: (analysis + run) over (analysis + run).
4. **The whole command as a user runs it** (``--whole N``): ``analyze sample_logs`` in a fresh
   process with ``--format html``, with ``html,pdf`` (both PDFs in one browser) and with
   ``html,pdf`` printed by a browser per PDF (the baseline), N rounds interleaved; the CPU of
   the process and its children and the wall time, medians, and the ratios to the HTML run.
3. **The PDF engines** on the same two HTML texts: WeasyPrint, headless Chromium with a browser
   per report (``--print-to-pdf``) and Chromium printing both in one browser over its DevTools
   pipe (what ``analyze`` does): CPU and wall seconds and pages, and whether two prints give the
   same bytes.

The machine is shared (2 cores, other work running): wall seconds vary a lot, CPU seconds much
less; the medians of the rounds are printed.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))


def _cpu() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def _timed(function) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    cpu, wall = _cpu(), time.perf_counter()
    function()
    return _cpu() - cpu, time.perf_counter() - wall


def _figures_cpu(analysis) -> float:  # type: ignore[no-untyped-def]
    from iso15066_report.report import figure_pool
    from iso15066_report.report.render import REPORTS, report_view

    figure_pool._recording = {}
    try:
        for report in REPORTS:
            report_view(analysis, report)
        calls = list(figure_pool._recording.values())
    finally:
        figure_pool._recording = None
    start = time.process_time()
    for function, args, kwargs in calls:
        function(*args, **kwargs)
    return time.process_time() - start


def _run(analysis, formats: list[str]) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    from iso15066_report.report.render import render_reports

    with tempfile.TemporaryDirectory() as folder:
        return _timed(lambda: render_reports(analysis, Path(folder), formats))


def _engines(analysis) -> dict[str, tuple[float, float, int, bool]]:  # type: ignore[no-untyped-def]
    from pypdf import PdfReader

    from iso15066_report.report import pdf_engine
    from iso15066_report.report.figure_pool import drawn_in_parallel
    from iso15066_report.report.render import REPORTS, html_from_view, report_view
    from iso15066_report.report.text import strip_controls

    views, fill = drawn_in_parallel(lambda: {r: report_view(analysis, r) for r in REPORTS})
    texts = [fill(html_from_view(views[r], r), strip_controls) for r in REPORTS]
    out = {}
    for name in ("weasyprint", "chromium", "chromium, one browser"):
        os.environ[pdf_engine.ENV] = name.split(",")[0]
        with tempfile.TemporaryDirectory() as folder:
            paths = [Path(folder) / f"{i}.pdf" for i in range(len(texts))]

            def print_all() -> None:
                if name == "chromium, one browser":  # both over the DevTools pipe, as analyze
                    pdf_engine.write_pdfs(list(zip(texts, paths)), source_date_epoch=1_767_225_600,
                                          base_url=str(REPO / "iso15066_report" / "report" / "templates"))
                    return
                for text, path in zip(texts, paths):  # a browser per report: the baseline
                    pdf_engine.write_pdf(text, path, source_date_epoch=1_767_225_600,
                                         base_url=str(REPO / "iso15066_report" / "report" / "templates"))

            cpu, wall = _timed(print_all)
            first = [p.read_bytes() for p in paths]
            print_all()
            same = first == [p.read_bytes() for p in paths]
            pages = sum(len(PdfReader(str(p)).pages) for p in paths)
        out[name] = (cpu, wall, pages, same)
    os.environ.pop(pdf_engine.ENV, None)
    return out


_WHOLE = """
import sys
from iso15066_report.report import pdf_engine
if sys.argv[1] == "each":  # the baseline: a browser per PDF
    pdf_engine._print_in_one_browser = lambda *args, **kwargs: False
from iso15066_report.cli import main
sys.exit(main(["analyze", sys.argv[2], "-o", sys.argv[3], "--quiet", "--format", sys.argv[4]]))
"""


def _whole(rounds: int) -> None:
    import subprocess

    def run(mode: str, formats: str) -> tuple[float, float]:
        with tempfile.TemporaryDirectory() as folder:
            env = dict(os.environ, PYTHONPATH=str(REPO))
            return _timed(lambda: subprocess.run(
                [sys.executable, "-c", _WHOLE, mode, str(REPO / "sample_logs"),
                 str(Path(folder) / "out"), formats], env=env, check=True,
                stdout=subprocess.DEVNULL))

    kinds = {"HTML": ("one", "html"), "HTML + PDF, one browser": ("one", "html,pdf"),
             "HTML + PDF, a browser per PDF": ("each", "html,pdf")}
    times: dict[str, list[tuple[float, float]]] = {k: [] for k in kinds}
    for _ in range(rounds):
        for kind, (mode, formats) in kinds.items():
            times[kind].append(run(mode, formats))
    med = statistics.median
    h_cpu, h_wall = med(t[0] for t in times["HTML"]), med(t[1] for t in times["HTML"])
    print(f"whole analyze command, a fresh process each, {rounds} round(s) (medians):")
    for kind, values in times.items():
        cpu, wall = med(t[0] for t in values), med(t[1] for t in values)
        print(f"  {kind:30s} {cpu:6.2f} s CPU {wall:6.2f} s wall, "
              f"{cpu / h_cpu:.2f}x / {wall / h_wall:.2f}x the HTML run")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=1)
    parser.add_argument("--whole", type=int, default=0, metavar="N",
                        help="also time N rounds of the whole command in fresh processes")
    parsed = parser.parse_args()
    rounds = parsed.rounds

    import matplotlib.backends.backend_svg  # noqa: F401  (imported before the clocks start)
    import matplotlib.figure  # noqa: F401

    from iso15066_report.assessment.campaign.pipeline import analyze

    analysis_cpu, analysis_wall = 0.0, 0.0
    holder = {}
    analysis_cpu, analysis_wall = _timed(lambda: holder.setdefault("a", analyze(REPO / "sample_logs")))
    analysis = holder["a"]
    _run(analysis, ["html"])  # warm: fonts, template cache

    figures, html, pdf = [], [], []
    for _ in range(rounds):
        figures.append(_figures_cpu(analysis))
        a = _run(analysis, ["html"])
        b = _run(analysis, ["html", "pdf"])
        c = _run(analysis, ["html", "pdf"])
        d = _run(analysis, ["html"])
        html += [a, d]
        pdf += [b, c]
    med = statistics.median
    h_cpu, h_wall = med(x[0] for x in html), med(x[1] for x in html)
    p_cpu, p_wall = med(x[0] for x in pdf), med(x[1] for x in pdf)
    from iso15066_report.report import pdf_engine

    print(f"sample_logs, {rounds} round(s), PDF engine of the runs: {pdf_engine.engine()}")
    print(f"figures (both reports, drawn once each): {med(figures):.2f} s CPU")
    print(f"analyze() alone: {analysis_cpu:.2f} s CPU, {analysis_wall:.2f} s wall")
    print(f"HTML run (both reports): {h_cpu:.2f} s CPU, {h_wall:.2f} s wall")
    print(f"PDF run (HTML + PDF, both reports): {p_cpu:.2f} s CPU, {p_wall:.2f} s wall")
    print(f"PDF run / HTML run: {p_cpu / h_cpu:.2f} (CPU), {p_wall / h_wall:.2f} (wall)")
    print(f"whole analyze, PDF / HTML: {(analysis_cpu + p_cpu) / (analysis_cpu + h_cpu):.2f} "
          f"(CPU), {(analysis_wall + p_wall) / (analysis_wall + h_wall):.2f} (wall)")
    print("PDF engines on the same HTML (certificate + engineering report):")
    for name, (cpu, wall, pages, same) in _engines(analysis).items():
        print(f"  {name:22s} {cpu:6.2f} s CPU {wall:6.2f} s wall, {pages} pages, "
              f"same bytes twice: {same}")
    if parsed.whole:
        _whole(parsed.whole)


if __name__ == "__main__":
    main()
