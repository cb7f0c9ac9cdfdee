"""docs/campaign-toml.md is generated from the models that validate campaign.toml: it must be
current, cover every section the loader accepts and every key of every model, and carry the
ranges the loader enforces."""

from __future__ import annotations

import re
from pathlib import Path

from iso15066_report.report.docs.reference import (reference_markdown, reference_sections,
                                                   section_keys)
from iso15066_report.io.campaign import campaign
from iso15066_report.io.recordings.mapping import StrictModel
from iso15066_report.io.ranges import RANGES
from pydantic import Field

PAGE = Path(__file__).resolve().parents[2] / "docs" / "campaign-toml.md"


def test_committed_reference_equals_the_generated_one():
    # Stale when a key is added, renamed or its range changes: regenerate with
    # `python3 -m iso15066_report.report.docs` (the landing script does it, like the schema).
    assert PAGE.read_text(encoding="utf-8") == reference_markdown() + "\n"


def test_every_section_the_loader_accepts_is_documented():
    headers = {h.split(".")[0].split('"')[0].rstrip() for h, _, _ in reference_sections()}
    # [actuators.NAME] has [actuator]'s keys, documented once under [actuator].
    accepted = set(campaign._SECTIONS) - {"actuators"}
    assert accepted <= headers | {"trials"}, accepted - headers


def test_every_model_key_has_a_row_and_every_range_is_shown():
    text = reference_markdown()
    for header, model, _ in reference_sections():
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


def test_every_key_says_what_it_means():
    # A reader of docs/campaign-toml.md must not need the code: each key has a meaning (its
    # `#:` comment or its entry in the model's docstring "Attributes"; a range's reason counts).
    empty = [f"[{header}] {key.key}" for header, model, _ in reference_sections()
             for key in section_keys(header, model) if not key.meaning]
    assert empty == [], ("add a `#:` comment above each of these fields (or an Attributes "
                         f"entry in the model's docstring): {empty}")


def test_one_unit_per_key_and_every_unit_a_known_quantity():
    from iso15066_report.report.docs.reference import QUANTITIES, units_by_quantity

    for header, model, _ in reference_sections():
        for key in section_keys(header, model):
            # The unit a description or a name states is the one the loader's range enforces
            # (luenberger_l2 was printed in 1/s beside its (0, 1e9] 1/s^2 range).
            if key.stated_unit and key.range_unit:
                assert key.stated_unit == key.range_unit, (header, key.key)
            assert key.unit == (key.range_unit or key.stated_unit)
    quantities = units_by_quantity()
    assert not [q for q in quantities if q.startswith("unclassified")], quantities
    # The units the file mixes today are listed as such: pressure is N/cm^2 throughout, but
    # the area a pressure is computed from is m^2 in [trials] and cm^2 in [contact].
    assert set(quantities["pressure"]) == {"N/cm^2"}
    assert {"m^2", "cm^2"} <= set(quantities["area"])
    assert '`[trials."FILE"] contact_area`' in reference_markdown()
    assert QUANTITIES["N/cm^2"] == "pressure" and QUANTITIES["m^2"] == QUANTITIES["cm^2"]


def test_units_from_names_descriptions_and_multi_name_entries():
    from iso15066_report.io.campaign.campaign_sections import DeviceSection, TrialEntry
    from iso15066_report.core.observers.estimators import ObserverParams

    device = {k.key: k for k in section_keys("device", DeviceSection)}
    assert device["force_uncertainty_N"].unit == "N"  # from its description and its name
    assert device["pressure_uncertainty_N_per_cm2"].unit == "N/cm^2"
    observer = {k.key: k for k in section_keys("observer", ObserverParams)}
    # "luenberger_l1, luenberger_l2 : float / [1/s], [1/s^2] ...": one unit each
    assert (observer["luenberger_l1"].stated_unit, observer["luenberger_l2"].stated_unit) == \
        ("1/s", "1/s^2")
    # "[rad/s^3, load side]": the unit, and the qualifier kept in the meaning
    assert observer["hosm_gain"].unit == "rad/s^3" and "load side" in observer["hosm_gain"].meaning
    trials = {k.key: k for k in section_keys('trials."FILE"', TrialEntry)}
    assert trials["peak_pressure"].unit == "N/cm^2" and trials["contact_area"].unit == "m^2"


class _Block(StrictModel):
    """A model as a contributor writes one (for the comment conventions below)."""

    #: Who tested, with the date (a comment above a block of fields describes the block).
    tested_by: str = ""
    tested_date: str = ""

    #: [N] a force, its unit in brackets.
    force: float = Field(1.0, gt=0.0,
                         allow_inf_nan=False)
    also_force: float = 2.0

    alone: str = ""


def test_comment_conventions_of_the_reference():
    keys = {k.key: k for k in section_keys("block", _Block)}
    assert keys["tested_by"].meaning.startswith("Who tested")
    assert keys["tested_date"].meaning == keys["tested_by"].meaning  # the block's comment
    assert keys["force"].unit == "N" and keys["force"].meaning == "a force, its unit in brackets."
    # a field after a multi-line definition still belongs to its block; after a blank line not
    assert keys["also_force"].meaning == keys["force"].meaning
    assert keys["alone"].meaning == ""


def test_param_sections_list_every_key_the_loader_accepts():
    # [actuator], [controller], [observer] are validated by models built from the parameter
    # dataclasses, possibly with keys of their own: the reference lists the loader's keys,
    # described by the dataclass's docstring.
    from iso15066_report.io.campaign import campaign_params as loader

    documented = {h: {k.key for k in section_keys(h, m)} for h, m, _ in reference_sections()}
    for section, model in loader._PARAM_SECTIONS.items():
        assert documented[section] == set(model.model_fields), section
