"""The tests mirror the package: a test module lives in the folder of the layer it tests
(``tests/core/`` ... ``tests/cli/``), or in ``tests/e2e/`` (whole campaigns through the command
line, the documentation's examples) or ``tests/package/`` (the structure itself). Shared
helpers are plain modules in ``tests/`` (on the path by pyproject's ``pythonpath``): no test
edits ``sys.path`` and no test module imports another, so a test can move without breaking one
that borrowed from it."""

from __future__ import annotations

import ast
from pathlib import Path

TESTS = Path(__file__).resolve().parents[1]
PACKAGE = TESTS.parent / "iso15066_report"
EXTRA = {"e2e", "package"}


def _test_modules() -> list[Path]:
    return sorted(TESTS.rglob("test_*.py"))


def test_every_test_module_is_in_the_folder_of_a_layer() -> None:
    layers = {p.parent.name for p in PACKAGE.glob("*/__init__.py")}
    folders = {p.relative_to(TESTS).parts[0] for p in _test_modules()
               if len(p.relative_to(TESTS).parts) > 1}
    assert not [p.name for p in TESTS.glob("test_*.py")]  # none left at the top
    assert folders <= layers | EXTRA, folders - layers - EXTRA
    assert layers <= folders  # every layer has its tests


def _imported_modules(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            names.add(node.module)
    return names


def _edits_sys_path(path: Path) -> bool:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if (isinstance(node, ast.Attribute) and node.attr in ("insert", "append", "extend")
                and isinstance(node.value, ast.Attribute) and node.value.attr == "path"
                and isinstance(node.value.value, ast.Name) and node.value.value.id == "sys"):
            return True
    return False


def test_no_test_module_imports_another_or_edits_sys_path() -> None:
    tests = {p.stem for p in _test_modules()}
    offenders = {p.name: sorted(_imported_modules(p) & tests) for p in _test_modules()}
    assert {k: v for k, v in offenders.items() if v} == {}
    files = _test_modules() + sorted(TESTS.glob("*.py"))
    assert [p.name for p in files if _edits_sys_path(p)] == []


def test_the_checks_find_what_they_look_for(tmp_path: Path) -> None:
    """The checkers themselves: an import of a test module and a sys.path edit are seen."""
    bad = tmp_path / "test_bad.py"
    bad.write_text("import sys\nsys.path.insert(0, 'x')\nfrom test_other import helper\n")
    assert _edits_sys_path(bad) and "test_other" in _imported_modules(bad)
    good = tmp_path / "test_good.py"
    good.write_text("import sys\nprint(sys.path)\nfrom example_analysis import example_analysis\n")
    assert not _edits_sys_path(good) and "test_other" not in _imported_modules(good)
