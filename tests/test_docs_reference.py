"""docs/campaign-toml.md is generated from the models that validate campaign.toml: it must be
current, cover every section the loader accepts and every key of every model, and carry the
ranges the loader enforces."""

from __future__ import annotations

import re
from pathlib import Path

from iso15066_report.docs.reference import _sections, reference_markdown, section_keys
from iso15066_report.logs import campaign
from iso15066_report.logs.ranges import RANGES

PAGE = Path(__file__).resolve().parents[1] / "docs" / "campaign-toml.md"


def test_committed_reference_equals_the_generated_one():
    # Stale when a key is added, renamed or its range changes: regenerate with
    # `python3 -m iso15066_report.docs` (the landing script does it, like the schema).
    assert PAGE.read_text(encoding="utf-8") == reference_markdown() + "\n"


def test_every_section_the_loader_accepts_is_documented():
    headers = {h.split(".")[0].split('"')[0].rstrip() for h, _, _ in _sections()}
    # [actuators.NAME] has [actuator]'s keys, documented once under [actuator].
    accepted = set(campaign._SECTIONS) - {"actuators"}
    assert accepted <= headers | {"trials"}, accepted - headers


def test_every_model_key_has_a_row_and_every_range_is_shown():
    text = reference_markdown()
    for header, model, _ in _sections():
        for key in section_keys(header, model):
            assert f"| `{key.key}` |" in text
    # gear_ratio's range from ranges.py, [1, 10000], with its reason.
    row = next(line for line in text.splitlines() if line.startswith("| `gear_ratio` |"))
    assert "[1, 10000]" in row and "no gearbox is below 1" in row
    # every [actuator] range of ranges.py is printed in the [actuator] table.
    actuator = text.split("## [actuator]")[1].split("\n## ")[0]
    for name, found in RANGES.items():
        if name.startswith("actuator."):
            assert re.search(rf"\| `{name.split('.')[1]}` \|.*\| {re.escape(found.text())} \|",
                             actuator), name
