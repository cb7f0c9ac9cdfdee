"""The folder docstrings are the map a newcomer reads first: every module of a folder whose
``__init__`` keeps a module map is named there, so a module added or moved cannot be left out of
the map."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "iso15066_report"


#: The folders whose ``__init__`` is a module map (every sub-package of the two layers whose
#: folders hold many modules, and the layers themselves, which name their sub-packages).
MAPPED = ["core", "io", "io/campaign", "io/recordings", "assessment", "assessment/impacts",
          "assessment/observer_scores", "assessment/bounds", "assessment/verdicts",
          "assessment/campaign", "assessment/plan", "assessment/tune", "assessment/calibration",
          "assessment/trials",
          "assessment/record"]


@pytest.mark.parametrize("folder", MAPPED)
def test_every_module_of_the_folder_is_on_its_map(folder: str) -> None:
    init = PACKAGE / folder / "__init__.py"
    text = ast.get_docstring(ast.parse(init.read_text(encoding="utf-8"))) or ""
    named = set(re.findall(r":mod:`\.(\w+)`", text))
    modules = {p.stem for p in (PACKAGE / folder).glob("*.py")
               if p.stem not in ("__init__", "__main__")}
    modules |= {p.parent.name for p in (PACKAGE / folder).glob("*/__init__.py")}
    assert modules - named == set(), f"{folder}/__init__.py does not name {sorted(modules - named)}"
    assert named - modules == set(), f"{folder}/__init__.py names missing {sorted(named - modules)}"


def test_every_package_folder_with_modules_has_a_map() -> None:
    """A sub-package added under core, io or assessment gets its map (and this list) too."""
    folders = {str(p.parent.relative_to(PACKAGE)) for p in PACKAGE.glob("*/**/__init__.py")
               if str(p.parent.relative_to(PACKAGE)).split("/")[0] in ("core", "io", "assessment")}
    folders -= {"core/standard", "core/actuator", "core/observers"}  # small: their docstrings
    assert folders | {"core", "io", "assessment"} == set(MAPPED)
