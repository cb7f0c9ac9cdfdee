"""``python3 -m iso15066_report.report.docs``: regenerate ``docs/campaign-toml.md`` and
``docs/metrics-json.md`` from the code."""

from pathlib import Path

from .metrics_page import metrics_markdown
from .reference import reference_markdown

docs = Path(__file__).resolve().parents[3] / "docs"
for name, text in (("campaign-toml.md", reference_markdown()),
                   ("metrics-json.md", metrics_markdown())):
    (docs / name).write_text(text + "\n", encoding="utf-8")
    print(docs / name)
