"""The folder docstrings are the map a newcomer reads first: every module of a folder whose
``__init__`` keeps a module map is named there, so a module added or moved cannot be left out of
the map."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "iso15066_report"


@pytest.mark.parametrize("folder", ["analysis"])
def test_every_module_of_the_folder_is_on_its_map(folder: str) -> None:
    init = PACKAGE / folder / "__init__.py"
    text = ast.get_docstring(ast.parse(init.read_text(encoding="utf-8"))) or ""
    named = set(re.findall(r":mod:`\.(\w+)`", text))
    modules = {p.stem for p in (PACKAGE / folder).glob("*.py") if p.stem != "__init__"}
    assert modules - named == set(), f"{folder}/__init__.py does not name {sorted(modules - named)}"
    assert named - modules == set(), f"{folder}/__init__.py names missing {sorted(named - modules)}"
