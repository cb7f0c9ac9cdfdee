"""Fuzzing (issue 14): mutated trials of the sample campaign never end in a silent PASS, and a
mutated campaign.toml is a clean one-line error or a valid configuration, never a crash.

A few hundred variants here (fast); ``benchmarks/fuzz.py`` runs thousands and reports counts.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest


from campaign_fuzz import MUTATIONS, outcome, toml_variant, variant  # noqa: E402

from iso15066_report.errors import CampaignConfigError  # noqa: E402
from iso15066_report.io import load_campaign_config  # noqa: E402
from iso15066_report.io.ranges import range_of  # noqa: E402

SEEDS = 25  # per mutation: 11 x 25 = 275 trial variants


@pytest.fixture(scope="module")
def root(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


@pytest.mark.parametrize("kind", sorted(MUTATIONS))
def test_mutated_trial_is_never_a_silent_pass(root, kind):
    missed = []
    exact = 0
    for seed in range(SEEDS):
        folder, name, expected = variant(kind, seed, root)
        result = outcome(folder, name)
        if not result.caught:
            missed.append((seed, result))
        exact += result.as_expected(expected)
        if result.rejected:  # a rejection is one line naming the file
            assert "\n" not in result.message and result.message.startswith(name[: -len(".csv")])
    assert not missed, missed
    # The named check (or the rejection) catches most variants itself; the others end in a
    # FAIL or NOT ASSESSED for another stated reason (e.g. a big tare also fails the limit).
    assert exact >= SEEDS // 2, (kind, exact)


def test_mutated_campaign_toml_is_a_clean_error_or_a_valid_config(tmp_path):
    rng = random.Random(15066)
    path = tmp_path / "campaign.toml"
    errors = accepted = 0
    for _ in range(150):
        text, section, key, value = toml_variant(rng)
        path.write_text(text, encoding="utf-8")
        try:
            config = load_campaign_config(path)
        except CampaignConfigError as error:
            message = str(error)
            assert "\n" not in message and message.startswith(str(path))
            assert f"{section}.{key}" in message
            errors += 1
            continue
        accepted += 1
        number = float(getattr(getattr(config, section), key))
        bound = range_of(section, key)
        assert value not in ("inf", "-inf", "nan", "true", "false", '"1.5"')
        if bound is not None:  # an accepted value lies inside its stated physical range
            assert bound.low <= number <= bound.high, (section, key, value)
    assert errors > 100 and accepted > 0  # most of BAD_NUMBERS are out of every range
