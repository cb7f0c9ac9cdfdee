"""Every source file the documentation names exists: docs/verdict.md's table gives each rule's
code as a path (``assessment/impacts/metrics.py``), docs/python-api.md's errata table names the
module of each correction, and a path left behind by a move would send a certification body's
reader to a file that is not there."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PACKAGE = REPO / "iso15066_report"
#: a path in backticks that ends in a source or data file of the package
PATH = re.compile(r"`((?:[a-z_]+/)+[a-z_0-9]+\.(?:py|toml|j2|css))`")
PAGES = sorted((REPO / "docs").glob("*.md")) + [REPO / "README.md"]


def _named(page: Path) -> list[str]:
    return PATH.findall(page.read_text(encoding="utf-8"))


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_every_source_path_a_page_names_exists(page: Path) -> None:
    missing = [p for p in _named(page) if not ((PACKAGE / p).is_file() or (REPO / p).is_file())]
    assert missing == [], f"{page.name} names files that do not exist: {missing}"


def test_the_rule_table_names_its_code() -> None:
    """The check has something to check: the verdict page names the modules of its rules."""
    named = _named(REPO / "docs" / "verdict.md")
    assert len(named) >= 20
    assert "assessment/impacts/metrics.py" in named
