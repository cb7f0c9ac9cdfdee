"""Every analysis default is written once, in :mod:`iso15066_report.defaults`.

Every module of the package but the defaults module is read with ``ast``; a literal written
where a default goes (a function's keyword default, a dataclass or pydantic field's default,
``Field(...)``'s default, a ``default=`` keyword, ``getattr(obj, name, fallback)``'s fallback)
that equals one of the defaults module's values must be imported from there instead. A
different quantity that happens to share the number is listed in :data:`OTHER_QUANTITIES`
with what it is.
"""

from __future__ import annotations

import ast
from pathlib import Path

from iso15066_report import defaults

PACKAGE = Path(__file__).resolve().parents[2] / "iso15066_report"
DEFAULTS_FILE = PACKAGE / "defaults.py"

#: (function or class, parameter or field; "*": any) whose default shares a number or a word
#: with a default of the analysis but is another quantity.
OTHER_QUANTITIES = {
    ("*", "compression"): "an MCAP file's chunk compression: none",
    ("*", "online_observer"): "the observer that ran online in the controller: none",
    ("ValidationSettings", "max_period_deviation"): "a sample period's deviation [-]",
    ("ValidationSettings", "max_rate_drift"): "a clock's rate drift [-]",
    ("gearbox_inertia", "planets_sun"): "the Wolfrom gearbox's planets per sun",
    ("TwinScenario", "torque_decimals"): "decimals of the twin's torque columns",
    ("TwinScenario", "gearbox_damping_ratio"): "the twin gearbox's damping ratio [-]",
    ("plant_params", "gearbox_damping_ratio"): "the twin gearbox's damping ratio [-]",
    ("TwinScenario", "pad_damping"): "the twin pad's damping [s/m]",
    ("TwinScenario", "friction_smoothing_speed"): "the twin friction model's smoothing [rad/s]",
    ("plant_params", "friction_smoothing_speed"): "the twin friction model's smoothing [rad/s]",
    ("TwinScenario", "force_noise"): "the twin force device's noise [N]",
    ("TwinScenario", "rest_before_move"): "the twin's rest before the move [s]",
    ("_nice_step", "most"): "the heat map legend's number of steps",
}


def _values() -> dict[tuple[type, object], list[str]]:
    """(type, value) -> names of the public constants of the defaults module with that value
    (bools left out: True and False are every switch's default)."""
    out: dict[tuple[type, object], list[str]] = {}
    for name, value in vars(defaults).items():
        if name.isupper() and type(value) in (int, float, str):
            out.setdefault((type(value), value), []).append(name)
    return out


def _literal(node: ast.AST | None) -> object:
    """The number or string a node writes, or None."""
    if isinstance(node, ast.Constant) and type(node.value) in (int, float, str):
        return node.value
    if (isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub)
            and isinstance(node.operand, ast.Constant) and type(node.operand.value) in (int, float)):
        return -node.operand.value
    return None


def _call_defaults(call: ast.Call) -> list[tuple[str, ast.AST]]:
    """(name, node) of what a call writes as a default: its ``default=`` keyword, and the
    fallback of ``getattr(obj, "name", fallback)``."""
    found = [("default", k.value) for k in call.keywords if k.arg == "default"]
    if isinstance(call.func, ast.Name) and call.func.id == "getattr" and len(call.args) == 3:
        found.append((str(_literal(call.args[1])), call.args[2]))
    return found


def _field_defaults(value: ast.AST) -> list[ast.AST]:
    """The nodes a class-level field's value writes its default with: the value itself, or
    a field constructor's ``default=`` and numbers (``Field(0.1, ...)``, ``field(default=1)``)."""
    if isinstance(value, ast.Call):
        return ([node for _, node in _call_defaults(value)]
                + [a for a in value.args if isinstance(_literal(a), (int, float))])
    return [value]


def literal_defaults(source: str) -> list[tuple[str, str, object, int]]:
    """(owner, name, value, line) of every literal written as a default in ``source``."""
    tree = ast.parse(source)
    out: list[tuple[str, str, object, int]] = []

    def add(owner: str, name: str, node: ast.AST | None) -> None:
        value = _literal(node)
        if value is not None:
            out.append((owner, name, value, node.lineno))

    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            args = node.args
            positional = args.posonlyargs + args.args
            for arg, default in zip(positional[len(positional) - len(args.defaults):],
                                    args.defaults):
                add(node.name, arg.arg, default)
            for arg, default in zip(args.kwonlyargs, args.kw_defaults):
                add(node.name, arg.arg, default)
        elif isinstance(node, ast.ClassDef):
            for statement in node.body:
                if isinstance(statement, ast.AnnAssign) and statement.value is not None:
                    name = getattr(statement.target, "id", "")
                    for default in _field_defaults(statement.value):
                        add(node.name, name, default)
        elif isinstance(node, ast.Call):
            for name, default in _call_defaults(node):
                add("<call>", name, default)
    return out


def _modules() -> list[Path]:
    return [p for p in sorted(PACKAGE.rglob("*.py")) if p != DEFAULTS_FILE]


def test_no_module_but_the_defaults_module_writes_a_default_of_the_analysis() -> None:
    values = _values()
    bad = []
    for path in _modules():
        for owner, name, value, line in literal_defaults(path.read_text(encoding="utf-8")):
            known = values.get((type(value), value))
            other = (owner, name) in OTHER_QUANTITIES or ("*", name) in OTHER_QUANTITIES
            if known and not other:
                bad.append(f"{path.relative_to(PACKAGE.parent)}:{line} {owner}({name}) = "
                           f"{value!r}: import it from the defaults ({' or '.join(known)})")
    assert not bad, "\n".join(bad)


def test_no_module_redefines_a_name_of_the_defaults_module() -> None:
    names = {n for n in vars(defaults) if n.isupper()}
    bad = []
    for path in _modules():
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            targets = node.targets if isinstance(node, ast.Assign) else (
                [node.target] if isinstance(node, ast.AnnAssign) else [])
            bad += [f"{path.relative_to(PACKAGE.parent)}:{node.lineno} {t.id}"
                    for t in targets if isinstance(t, ast.Name) and t.id in names]
    assert not bad, bad


def test_every_default_says_its_reason() -> None:
    """Each constant of the defaults module has a ``#:`` comment above it."""
    lines = DEFAULTS_FILE.read_text(encoding="utf-8").splitlines()
    for i, line in enumerate(lines):
        if line and line.split(" ")[0].isupper() and " = " in line:
            assert i and lines[i - 1].startswith("#:"), line


def test_the_scan_finds_a_default_written_again() -> None:
    """The checker itself: a keyword default, a field default, a ``Field`` default and a
    ``getattr`` fallback are found; a default imported by name is not."""
    source = (
        "def f(x, fraction=0.05, *, k=3.0, n=NOISE_FACTOR):\n    return getattr(x, 'a', 0.1)\n"
        "class S:\n    alpha: float = Field(0.1, ge=0)\n    rule: str = 'guarded acceptance'\n"
        "    order: int = DEFAULT\n"
    )
    found = {(owner, name, value) for owner, name, value, _ in literal_defaults(source)}
    assert found == {("f", "fraction", 0.05), ("f", "k", 3.0), ("<call>", "a", 0.1),
                     ("S", "alpha", 0.1), ("S", "rule", "guarded acceptance")}
