"""The package's import graph: no cycles, and each layer imports only the layers below it.

Every ``import`` and ``from ... import`` of every module is read with ``ast`` (function-level
imports included: a lazy import still couples two modules; ``if TYPE_CHECKING:`` blocks excluded,
they never run), resolved to the package's own modules, and the graph is checked.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "iso15066_report"
#: The layers, lowest first: each may import the ones before it (besides itself and COMMON).
#: A layer is a folder or a sub-folder (``core.standard``); a module belongs to the longest one
#: its name starts with. The same order is in the package docstring and each folder's
#: "May import:" line. The root package (``iso15066_report``: ``analyze`` and the notebook
#: shortcuts) sits above them all: nothing imports it.
LAYERS = ["core.standard", "core.actuator", "core.observers",
          "io", "io.recordings", "io.campaign",
          "twin",
          "assessment.record", "assessment.impacts", "assessment.observer_scores",
          "assessment.bounds", "assessment.verdicts", "assessment.trials", "assessment.plan",
          "assessment.tune", "assessment.calibration", "assessment.campaign",
          "report", "fleet", "cli"]
ALLOWED = {layer: set(LAYERS[:i]) for i, layer in enumerate(LAYERS)}
#: The folders under the package root.
FOLDERS = {"core", "io", "twin", "assessment", "report", "fleet", "cli"}
#: Top-level modules every layer may import; they import nothing of the package.
COMMON = {"errors", "exit_codes", "arguments", "input_files", "defaults", "version", ""}
ROOT = "iso15066_report"


def layer_of(module: str) -> str:
    """The layer of a dotted module name: ``"root"`` for the package itself, the name of a
    shared module for those, else the longest layer its name starts with."""
    parts = module.split(".")[1:]
    if not parts:
        return "root"
    for n in (2, 1):
        if ".".join(parts[:n]) in ALLOWED:
            return ".".join(parts[:n])
    return parts[0]


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(path: Path, modules: set[str]) -> set[str]:
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found: set[str] = set()

    def visit(node: ast.AST) -> None:
        if isinstance(node, ast.If) and _is_type_checking(node):
            for child in node.orelse:
                visit(child)
            return
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            for a in node.names:  # a submodule, or the module the name is an attribute of
                found.add(f"{target}.{a.name}" if f"{target}.{a.name}" in modules else target)
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(tree)
    out = set()
    for target in found:
        while target and target not in modules:
            target = target.rsplit(".", 1)[0] if "." in target else ""
        if target and target != name:
            out.add(target)
    return out


def _graph() -> dict[str, set[str]]:
    files = sorted(PACKAGE.rglob("*.py"))
    modules = {_module_name(p) for p in files}
    return {_module_name(p): _imports(p, modules) for p in files}


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}
    stack: list[str] = []

    def dfs(node: str) -> list[str] | None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            # a package's __init__ importing its own submodules is not a cycle of layers
            if nxt.startswith(node + "."):
                continue
            if state.get(nxt) == 1:
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                found = dfs(nxt)
                if found:
                    return found
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state:
            found = dfs(node)
            if found:
                return found
    return None


def test_the_package_has_no_import_cycle() -> None:
    assert _cycle(_graph()) is None


def test_a_cycle_is_found_when_there_is_one() -> None:
    """The checker itself: a two-module loop and a three-module loop are reported."""
    assert _cycle({"a": {"b"}, "b": {"a"}}) == ["a", "b", "a"]
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


def test_the_pipeline_imports_nothing_that_imports_it_back() -> None:
    graph = _graph()
    runner = "iso15066_report.assessment.campaign.pipeline"
    assert runner in graph
    seen, todo = set(), [runner]
    while todo:
        for nxt in graph[todo.pop()]:
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    assert runner not in seen
    # The rules never import the runner.
    assert runner not in graph["iso15066_report.assessment.verdicts.compliance"]


@pytest.mark.parametrize("layer", LAYERS)
def test_each_layer_imports_only_the_layers_below_it(layer: str) -> None:
    graph = _graph()
    bad = []
    for module, targets in graph.items():
        if layer_of(module) != layer:
            continue
        for target in targets:
            tlayer = layer_of(target)
            if tlayer == layer or tlayer in COMMON or tlayer in ALLOWED[layer]:
                continue
            if target.startswith(module + "."):  # a package's lazy names from its own modules
                continue
            bad.append(f"{module} -> {target}")
    assert not bad, f"{layer} imports outside its layers: {bad}"


def test_nothing_imports_the_root_package() -> None:
    """``iso15066_report/__init__.py`` imports the runner (``analyze``) on first use: a module
    importing the root would close a cycle through it."""
    graph = _graph()
    assert ROOT in graph
    assert [m for m, targets in graph.items() if ROOT in targets] == []


def test_the_shared_modules_import_nothing_of_the_package() -> None:
    graph = _graph()
    for name in sorted(COMMON - {""}):
        assert graph[f"iso15066_report.{name}"] == set(), name


def test_every_layer_is_a_folder_that_says_what_it_may_import() -> None:
    """Each layer folder opens with a docstring naming what it holds and a "May import:" line;
    no module is left at the top level but the CLI and the shared ones."""
    for folder in sorted(FOLDERS - {"cli"}):
        for init in sorted((PACKAGE / folder).rglob("__init__.py")):
            doc = ast.get_docstring(ast.parse(init.read_text(encoding="utf-8"))) or ""
            assert "May import:" in doc, init
    top = {p.stem for p in PACKAGE.glob("*.py")} - {"__init__"}
    assert top == COMMON - {""}
    folders = {p.parent.name for p in PACKAGE.glob("*/__init__.py")}
    assert folders == FOLDERS  # the CLI is a folder too, its subcommands' modules in it


def test_a_layer_importing_upwards_is_found() -> None:
    """The checker itself: an io module importing the assessment, the result types importing
    the rules, or anything importing the CLI, is outside its layers; the assessment importing
    io is not, and a module's layer is the longest folder its name starts with."""
    assert "assessment" not in ALLOWED["io"] and "cli" not in ALLOWED["fleet"]
    assert "assessment" not in ALLOWED["assessment.record"]
    assert "io" in ALLOWED["assessment.impacts"] and "core.observers" in ALLOWED["io"]
    assert layer_of("iso15066_report.assessment.record.trial") == "assessment.record"
    assert layer_of("iso15066_report.assessment.bounds.regression") == "assessment.bounds"
    assert "assessment.trials" not in ALLOWED["assessment.bounds"]
    assert layer_of("iso15066_report.io.ranges") == "io"
    assert layer_of("iso15066_report.core.standard.iso") == "core.standard"
    assert layer_of("iso15066_report") == "root" and layer_of("iso15066_report.errors") == "errors"
