"""``docs/metrics-json.md``: how to read ``metrics.json``, generated from the records it holds.

The tables are the records' own docstrings (``Attributes``), the field types their dataclass
annotations, the version history the comment of :data:`..record.serialisation.SCHEMA_VERSION`,
so the page changes when the layout does (the landing script regenerates it, a test fails when
the committed page is stale).
"""

from __future__ import annotations

import dataclasses
import inspect
import re
import typing

from ...assessment.record import (Analysis, Blocker, CampaignKindReason, CheckReason,
                                  Diagnostic, FilterFinding, LackOfFit, ModelReason,
                                  OverallResult, PlausibilityFlag, RegionFlag, RegionResult,
                                  ResponseReason,
                                  SpeedBound, SpeedReason, TrialResult, TrialsReason,
                                  VerdictReason)
from ...assessment.record.validation import ValidationReason, ValidationResult
from ...assessment.record import (Gamma, LevantViolation, ObserverComparison,
                                  ObserverFiltering, PeakSmoothing)
from ...assessment.record.analysis import PUBLISHED_CODES, PUBLISHED_FIELD_CODES, PUBLISHED_KINDS
from ...assessment.record.plan import NextTests, PlannedPoint, RegionPlan
from ...assessment.record.plan_reasons import (BracketReason, ConfirmationReason, PlanNote,
                                               PointReason)
from ...core.standard.limits import BodyRegion
from ...assessment.record import serialisation
from ...assessment.record.serialisation import SCHEMA_VERSION
from .docstrings import docstring_attributes, markdown_cell

#: How the table names the empty code (nothing to say).
EMPTY_CODE = '""'

#: (where the record sits in metrics.json, the record), in reading order.
RECORDS: tuple[tuple[str, type], ...] = (
    ("The top level", Analysis),
    ("`overall`", OverallResult),
    ("`overall.blockers[]`", Blocker),
    ("`regions[]`", RegionResult),
    ("`regions[].body_region`", BodyRegion),
    ("`regions[].permissible_speed` (and every other speed)", SpeedBound),
    ("`regions[].permissible_speed.reasons[]` (and every other speed's)", SpeedReason),
    ("`regions[].chosen_model_reasons[]` (and `peak_chosen_model_reasons[]`)", ModelReason),
    ("`regions[].response_reason`", ResponseReason),
    ("`regions[].campaign_kind_reason`", CampaignKindReason),
    ("`regions[].verdict_reason`", VerdictReason),
    ("`regions[].verdict_reason.trials`", TrialsReason),
    ("`regions[].validation`", ValidationResult),
    ("`regions[].validation.reason`", ValidationReason),
    ("`regions[].flags[]`", RegionFlag),
    ("`regions[].fits[].lack_of_fit` (and `peak_fits[]`)", LackOfFit),
    ("`regions[].fits[].diagnostics[]` (and `peak_fits[]`)", Diagnostic),
    ("`trials[]`", TrialResult),
    ("`trials[].transient.reasons[]` (and every check's; `trials[].reason`)", CheckReason),
    ("`trials[].flags[]` (and `overall.blockers[].flags[]`)", PlausibilityFlag),
    ("`trials[].force_filter_findings[]`", FilterFinding),
    ("`observers` (and `regions[].observers`)", ObserverComparison),
    ("`observers.filtering` (and `observers.identical_filtering.filtering`)", ObserverFiltering),
    ("`observers.smoothing`", PeakSmoothing),
    ("`observers.gamma` (and `observers.identical_filtering.gamma`)", Gamma),
    ("`observers.levant.violated[]`", LevantViolation),
    ("`plan` (the next tests)", NextTests),
    ("`plan.regions[]`", RegionPlan),
    ("`plan.regions[].points[]`", PlannedPoint),
    ("`plan.regions[].points[].reason`", PointReason),
    ("`plan.regions[].bracket_reasons[]`", BracketReason),
    ("`plan.regions[].confirmation_reason`", ConfirmationReason),
    ("`plan.regions[].notes[]`", PlanNote),
)

_INTRO = """\
# metrics.json

Generated from the code by `python3 -m iso15066_report.report.docs`; do not edit by hand (a test fails
when this page is stale).

`iso15066-report analyze` writes `metrics.json` beside the report: every number the report
prints, as one JSON object (the package's `Analysis` record). Its JSON Schema is
[`iso15066_report/metrics.schema.json`](../iso15066_report/metrics.schema.json), generated from
the same record and shipped in the package, for tools that consume `metrics.json`. Speeds are
motor rpm unless a key says otherwise (`contact_speed` [m/s]), forces N, pressures Pa (the report
prints N/cm^2), times s. A value that does not exist is `null`, never a made-up number.

The file is read back losslessly by the package:

```python
from pathlib import Path
from iso15066_report.assessment.record import Analysis
from iso15066_report.report.blocker_words import blocker_words

analysis = Analysis.from_json(Path("report/metrics.json").read_text(encoding="utf-8"))
print(analysis.overall.verdict, analysis.overall.motor_speed_rpm)
for blocker in analysis.overall.blockers:
    print(blocker.kind, blocker_words(blocker))
```

A blocker holds its kind and the names and numbers it found, no sentence: `blocker_words`
gives the words the terminal summary and the report print.

or with any JSON tool, e.g. `jq -r '.overall.verdict' report/metrics.json`. The reader is strict:
an unknown key or another `schema_version` is an error. This package reads and writes
`schema_version` {version}.

The verdict is `overall.verdict` (PASS, FAIL, INCOMPLETE, CHARACTERISED, NOT ASSESSED; the exit
code of `analyze` says the same), the reasons it is not a plain PASS are `overall.blockers`, the
maximum permissible speed is `overall.motor_speed_rpm` (per actuator in `actuators[].overall`
when the campaign names several), and each region's verdict and speed are in `regions[]`.
"""


def _type_text(annotation: typing.Any) -> str:
    text = annotation if isinstance(annotation, str) else getattr(annotation, "__name__", "")
    text = re.sub(r"tuple\[([\w |]+), \.\.\.\]", r"list of \1", str(text))
    text = text.replace(" | None", " or null")
    for python, json_type in (("str", "string"), ("float", "number"), ("int", "integer"),
                              ("bool", "true/false")):  # whole words: PlannedPoint keeps its int
        text = re.sub(rf"\b{python}\b", json_type, text)
    return text


def record_rows(record: type) -> list[tuple[str, str, str]]:
    """(key, type, meaning) of every field of ``record``."""
    from ...assessment import record as records

    documented = docstring_attributes(record)
    out = []
    for f in dataclasses.fields(record):
        kind = _type_text(f.type)
        meaning = documented.get(f.name, "")
        if not meaning:  # a nested record: its own summary line
            nested = getattr(records, kind.split()[-1] if " of " in kind else kind.split()[0],
                             None)
            if isinstance(nested, type) and dataclasses.is_dataclass(nested):
                meaning = _summary(nested)
        out.append((f.name, kind, meaning))
    return out


def _summary(record: type) -> str:
    return (inspect.getdoc(record) or "").split("\n\n")[0].replace("\n", " ")


def schema_history() -> list[tuple[int, str]]:
    """(version, what it added or changed) from the comment above ``SCHEMA_VERSION``."""
    lines = inspect.getsource(serialisation).splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("SCHEMA_VERSION ="))
    comment = []
    for line in reversed(lines[:at]):
        if not line.startswith("#:"):
            break
        comment.insert(0, line[2:].strip())
    parts = re.split(r"(?:^|\s)(\d+): ", " ".join(comment))
    return [(int(parts[i]), parts[i + 1].strip()) for i in range(1, len(parts) - 1, 2)]


def metrics_markdown() -> str:
    """The whole page (deterministic)."""
    lines = _INTRO.format(version=SCHEMA_VERSION).splitlines()
    for where, record in RECORDS:
        lines += ["", f"## {where}", "", markdown_cell(_summary(record)), "", "| key | type | meaning |", "|---|---|---|"]
        lines += [f"| `{key}` | {markdown_cell(kind)} | {markdown_cell(meaning)} |"
                  for key, kind, meaning in record_rows(record)]
        coded = [(field, codes) for (name, field), codes in PUBLISHED_FIELD_CODES.items()
                 if name == record.__name__]
        if record.__name__ in PUBLISHED_CODES:
            coded.insert(0, ("code", PUBLISHED_CODES[record.__name__]))
        for field, codes in coded:  # the codes and their meaning
            lines += ["", f"| `{field}` | meaning |", "|---|---|"]
            lines += [f"| `{code or EMPTY_CODE}` | {markdown_cell(meaning)} |"
                      for code, meaning in codes.items()]
        kinds = PUBLISHED_KINDS.get(record.__name__)
        if kinds:  # the kinds, their meaning and the fields they use
            lines += ["", "| `kind` | meaning |", "|---|---|"]
            lines += [f"| `{kind}` | {markdown_cell(meaning)} |" for kind, meaning in kinds.items()]
    lines += ["", "## Schema versions", "",
              "`schema_version` is raised whenever a field is added, removed or changes meaning. "
              "Version 1 is the first published layout.", ""]
    history = dict(schema_history())
    lines += [f"- **{version}**: " + markdown_cell(history.get(version, "(not described in the code: "
                                                     "see the commit that raised it)"))
              for version in range(2, SCHEMA_VERSION + 1)]
    return "\n".join(lines)
