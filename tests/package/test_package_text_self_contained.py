"""The package's text refers only to what ships with it.

A docstring, a comment or the published metrics.schema.json that says "issue 22 point 5" or
"DESIGN.md" points a user at documents outside the repository, which they cannot open: the
rule is stated where it applies, or the repository's docs/ page is named.
"""

from __future__ import annotations

import re
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "iso15066_report"
OUTSIDE = re.compile(r"\bissue \d+|DESIGN\.md", re.IGNORECASE)


def test_no_package_text_refers_to_issues_or_the_design_notes() -> None:
    found = [f"{path.relative_to(PACKAGE.parent)}:{number}: {line.strip()}"
             for path in sorted(PACKAGE.rglob("*"))
             if path.suffix in {".py", ".json", ".j2", ".toml", ".css"}
             for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
             if OUTSIDE.search(line)]
    assert found == [], "\n".join(found)
