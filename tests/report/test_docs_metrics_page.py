"""docs/metrics-json.md is generated from the records metrics.json holds: current, every field
of the records it lists, and the schema versions from the comment of SCHEMA_VERSION."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from iso15066_report.report.docs.metrics_page import RECORDS, metrics_markdown, schema_history
from iso15066_report.assessment.record import SCHEMA_VERSION, Analysis

PAGE = Path(__file__).resolve().parents[2] / "docs" / "metrics-json.md"


def test_committed_page_equals_the_generated_one():
    # Stale when a record gains, loses or re-documents a field: `python3 -m iso15066_report.report.docs`
    # regenerates it (the landing script does it, like the schema).
    assert PAGE.read_text(encoding="utf-8") == metrics_markdown() + "\n"


def test_every_field_of_each_listed_record_has_a_row():
    text = metrics_markdown()
    for where, record in RECORDS:
        section = text.split(f"## {where}\n", 1)[1].split("\n## ", 1)[0]
        for field in dataclasses.fields(record):
            assert f"| `{field.name}` |" in section, (where, field.name)
    # every top-level key of metrics.json is in the top-level table
    top = text.split("## The top level\n", 1)[1].split("\n## ", 1)[0]
    assert {f.name for f in dataclasses.fields(Analysis)} == {
        line.split("`")[1] for line in top.splitlines() if line.startswith("| `")}


def test_schema_versions_are_listed_in_order_up_to_the_current_one():
    history = schema_history()
    versions = [v for v, _ in history]
    assert versions == sorted(versions) and versions[0] == 2  # 1: the first published layout
    assert "`SpeedBound.unsupported`" in dict(history)[2]  # the comment's first entry, verbatim
    text = metrics_markdown()
    assert f"`schema_version` {SCHEMA_VERSION}." in text
    for version in range(2, SCHEMA_VERSION + 1):
        assert f"- **{version}**: " in text
