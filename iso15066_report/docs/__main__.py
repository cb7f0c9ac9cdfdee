"""``python3 -m iso15066_report.docs``: regenerate ``docs/campaign-toml.md`` from the code."""

from pathlib import Path

from .reference import reference_markdown

target = Path(__file__).resolve().parents[2] / "docs" / "campaign-toml.md"
target.write_text(reference_markdown() + "\n", encoding="utf-8")
print(target)
