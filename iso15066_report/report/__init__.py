"""The compliance report: view assembly, matplotlib figures, jinja2 HTML, WeasyPrint PDF, CSVs.

``render_html(analysis, path)`` and ``render_pdf(analysis, path)`` print what an
:class:`~iso15066_report.compliance.Analysis` holds; they never recompute it.
"""

from __future__ import annotations

from .render import render_html, render_pdf, templates_dir

__all__ = ["render_html", "render_pdf", "templates_dir"]
