"""The compliance report: view assembly, matplotlib figures, jinja2 HTML, WeasyPrint PDF, CSVs.

``render_html(analysis, path)`` and ``render_pdf(analysis, path)`` print what an
:class:`~iso15066_report.assessment.record.Analysis` holds; they never recompute it.
``write_outputs(analysis, folder)`` writes everything ``analyze`` writes (metrics.json,
impacts.csv, regions.csv, report.html, report.pdf) through a staging folder.
:mod:`.docs` writes the documentation generated from the code.

May import: every layer below (core, io, twin, assessment); never the fleet or the CLI.
"""

from __future__ import annotations

from typing import Any

from .render import render_html, render_pdf, render_reports, templates_dir

__all__ = ["OUTPUT_FILES", "render_html", "render_pdf", "render_reports", "templates_dir",
           "write_outputs"]


def __getattr__(name: str) -> Any:
    # outputs imports the Analysis (and through it numba); load it only when asked for.
    if name in ("OUTPUT_FILES", "write_outputs"):
        from . import outputs

        return getattr(outputs, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
