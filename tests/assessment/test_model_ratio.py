"""Issue 27 point 9: a force read low by a factor short of a unit's (a quieter sensor, a torque
divided by a too long lever arm) shows in the measured-to-model force ratio and keeps the
campaign from a PASS.

The campaign is the CSV campaign's six abdomen trials (tests/campaign_fuzz.py BASE_TRIALS,
the twin: ratio 1.000, sd 0.002); each variant scales every trial's force by one factor.
"""

from __future__ import annotations

from pathlib import Path

import pytest


from campaign_fuzz import BASE_TRIALS, _map_force, copy_trial, sample_config  # noqa: E402

from iso15066_report.defaults import FORCE_MODEL_TOLERANCE  # noqa: E402
from iso15066_report.assessment.campaign.pipeline import analyze  # noqa: E402
from iso15066_report.assessment.impacts.plausibility import MAX_MODEL_FACTOR  # noqa: E402
from iso15066_report.report.blocker_words import blocker_words


def _campaign(folder: Path, factor: float, tolerance: float | None = None):
    folder.mkdir()
    config = sample_config()
    for name in BASE_TRIALS:
        copy_trial(folder, name, config)
        if factor != 1.0:
            _map_force(folder, name, lambda f: f * factor)
    if tolerance is not None:
        import tomllib

        import tomli_w

        toml = folder / "campaign.toml"
        data = tomllib.loads(toml.read_text(encoding="utf-8"))
        data.setdefault("analysis", {})["force_model_tolerance"] = tolerance
        toml.write_text(tomli_w.dumps(data), encoding="utf-8")
    return analyze(folder)


def _off(analysis) -> bool:
    return "force_model_ratio_off" in {b.kind for b in analysis.overall.blockers}


def test_the_twins_force_is_the_models_within_a_percent(tmp_path):
    analysis = _campaign(tmp_path / "c", 1.0)
    ratio = analysis.force_model_ratio
    # the twin's device measures the plant's true force: k = 1 up to the model's ~0.2 % scatter
    assert ratio.n == 6 and abs(ratio.mean - 1.0) < 0.01 and ratio.std < 0.01
    assert all(abs(t.model_force_ratio - 1.0) < 0.01 for t in analysis.trials)
    assert ratio.within and not _off(analysis)


@pytest.mark.parametrize("factor", [0.8, 0.9, 1 / 1.38])
def test_a_force_read_low_is_caught_by_the_campaign_mean(tmp_path, factor):
    # every trial alone is inside the unit check's 1/1.5 to 1.5 (no trial flagged), but the
    # mean (the factor, within the twin's 0.2 %) is more than 8 % from 1
    analysis = _campaign(tmp_path / "c", factor)
    assert all(1 / MAX_MODEL_FACTOR < t.model_force_ratio < MAX_MODEL_FACTOR
               and not t.flags for t in analysis.trials)
    ratio = analysis.force_model_ratio
    assert ratio.mean == pytest.approx(factor, abs=0.01)
    assert abs(ratio.mean - 1.0) > FORCE_MODEL_TOLERANCE and not ratio.within
    assert _off(analysis) and analysis.overall.verdict != "PASS"
    message = next(blocker_words(b) for b in analysis.overall.blockers
                   if b.kind == "force_model_ratio_off")
    assert f"{ratio.mean:.3f} times" in message and "accepted 0.92 to 1.08" in message


def test_five_percent_low_is_within_the_default_and_caught_by_a_tighter_one(tmp_path):
    # x 0.95: within the 8 % the seed paper's model and rig agree to, so not this check's to
    # catch by default (the device's calibration bounds it); a lab that knows its model to
    # 4 % sets force_model_tolerance = 0.04 and it is caught
    default = _campaign(tmp_path / "a", 0.95)
    assert default.force_model_ratio.mean == pytest.approx(0.95, abs=0.01)
    assert default.force_model_ratio.within and not _off(default)
    tight = _campaign(tmp_path / "b", 0.95, tolerance=0.04)
    assert tight.parameters.settings.force_model_tolerance == 0.04
    assert not tight.force_model_ratio.within and _off(tight)


def test_a_lever_arm_38_percent_too_long_is_caught(tmp_path):
    # The campaign's lever arm 1.38 x the rig's (0.145 m -> 0.2001 m): the measured contact
    # torque F l is 1.38 x the model's; the CSV files carry no parameters of their own, so no
    # actuator mismatch is flagged and each trial stays inside 1/1.5 to 1.5.
    import tomllib

    import tomli_w

    folder = tmp_path / "c"
    folder.mkdir()
    config = sample_config()
    for name in BASE_TRIALS:
        copy_trial(folder, name, config)
    toml = folder / "campaign.toml"
    data = tomllib.loads(toml.read_text(encoding="utf-8"))
    data["actuator"]["lever_arm"] = data["actuator"]["lever_arm"] * 1.38
    toml.write_text(tomli_w.dumps(data), encoding="utf-8")
    analysis = analyze(folder)
    assert not any(t.flags for t in analysis.trials)
    assert analysis.force_model_ratio.mean == pytest.approx(1.38, abs=0.02)
    assert _off(analysis)
