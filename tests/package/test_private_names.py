"""No module imports another module's private name.

A leading underscore says "used only inside this module": a newcomer may rename or change it
by reading that one module. A private name imported elsewhere is a public interface in
disguise, and the change breaks a module the newcomer never opened. So a name another module
needs is public (no underscore, a docstring) or lives in the module that needs it.

Every ``from ... import`` of every module is read with ``ast``: function-level imports and
``if TYPE_CHECKING:`` blocks included (both still couple the two modules). An alias
(``import register as _register``) is the importer's own private name and is fine. The tests
and benchmarks are held to the same rule for the package's names, so that they exercise what
the package offers, not its insides.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PACKAGE = REPO / "iso15066_report"
ROOT = "iso15066_report"


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(REPO).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _is_private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def private_imports(source: str, module: str, is_package: bool = False) -> list[str]:
    """The private names of the package that ``source`` (the module ``module``, a package's
    ``__init__`` when ``is_package``) imports from another module, as ``module.name``."""
    package = module if is_package else module.rpartition(".")[0]
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            outside = target != ROOT and not target.startswith(ROOT + ".")
            if outside or target == module:  # another library's names, or the module's own
                continue
            found += [f"{target}.{a.name}" for a in node.names if _is_private(a.name)]
        elif isinstance(node, ast.Import):
            found += [a.name for a in node.names if a.name.startswith(ROOT + ".")
                      and any(_is_private(part) for part in a.name.split("."))]
    return found


def _offences(files: list[Path]) -> list[str]:
    out = []
    for path in files:
        for name in private_imports(path.read_text(encoding="utf-8"), _module_name(path),
                                    path.name == "__init__.py"):
            out.append(f"{path.relative_to(REPO)} imports {name}")
    return out


def test_no_module_of_the_package_imports_a_private_name_of_another() -> None:
    files = sorted(PACKAGE.rglob("*.py"))
    assert len(files) > 100  # the whole package is read, not an empty folder
    offences = _offences(files)
    assert not offences, "make the name public (with a docstring) or move it:\n" + "\n".join(
        offences)


@pytest.mark.parametrize("folder", ["tests", "benchmarks"])
def test_tests_and_benchmarks_import_only_public_names_of_the_package(folder: str) -> None:
    files = sorted((REPO / folder).rglob("*.py"))
    assert files
    assert _offences(files) == []


def test_the_checker_finds_a_private_import() -> None:
    """The checker itself, on a module written here: the top-level and the function-level
    private imports are found, relative and absolute; a public name, a dunder, an alias, the
    module's own names and other libraries' private names are not."""
    source = (
        "from __future__ import annotations\n"
        "import numpy._core\n"
        "from numpy.linalg import _umath_linalg\n"
        "from .figures import _finite, figure_svg\n"
        "from .figures import none_as_nan as _nan\n"
        "from ..version import __version__\n"
        "from iso15066_report.io.recordings import align\n"
        "from iso15066_report.report.speed_figure import _own\n"
        "import iso15066_report.report._hidden\n"
        "def draw():\n"
        "    from ..io.recordings.align import _smooth\n"
        "    return _smooth\n"
    )
    assert private_imports(source, "iso15066_report.report.speed_figure") == [
        "iso15066_report.report.figures._finite",
        "iso15066_report.report._hidden",
        "iso15066_report.io.recordings.align._smooth",
    ]
    # A package's __init__: one dot is the package itself.
    assert private_imports("from .campaign import _bounded\n", "iso15066_report.io",
                           is_package=True) == ["iso15066_report.io.campaign._bounded"]
    assert private_imports("from .figures import figure_svg\n",
                           "iso15066_report.report.speed_figure") == []
