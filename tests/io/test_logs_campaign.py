"""campaign.toml: written text loads back equal; unknown keys and out-of-range values are
rejected naming the key; iter_campaign reads trials one at a time and rejects bad files."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from logs_synth import synth_trial  # noqa: E402

from iso15066_report.core.actuator.model import ActuatorParams, ControllerParams  # noqa: E402
from iso15066_report.errors import CampaignConfigError  # noqa: E402
from iso15066_report.io import (CampaignConfig, CampaignInfo, Mapping, RejectedFile, Trial,
                                TrialEntry, Units, campaign_toml_text, discover_trial_files,
                                iter_campaign, load_campaign_config, write_trial)
from iso15066_report.core.observers.estimators import ObserverParams  # noqa: E402


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "campaign.toml"
    path.write_text(text)
    return path


def test_written_campaign_toml_loads_back_to_an_equal_config(tmp_path):
    config = CampaignConfig(
        campaign=CampaignInfo(id="C-17", device="PRMS v2", operator="A. Tester", notes='say "hi"\nok'),
        actuator=dataclasses.replace(ActuatorParams(), gear_ratio=160.0, lever_arm=0.2),
        controller=ControllerParams(inertia_ratio=3.0),
        observer=ObserverParams(hosm_gain=40.0),
        mapping=Mapping(force_axis="-x", units=Units(motor_torque="A")),
        trials={
            "b.csv": TrialEntry(body_region="Lower legs", speed_rpm=5000.5, repetition=2),
            "a.mcap": TrialEntry(body_region="chest", speed_rpm=3000.0, start_time_ns=1_765_000_000_123_456_789,
                                 contact_area=1.5e-4, online_observer="hosm"),
        },
    )
    text = campaign_toml_text(config)
    assert text == campaign_toml_text(config)  # deterministic
    loaded = load_campaign_config(_write(tmp_path, text))
    assert loaded == config
    assert loaded.trials["b.csv"].body_region == "lower_legs"  # aliases become keys
    assert loaded.trials["a.mcap"].start_time_ns == 1_765_000_000_123_456_789  # int64 exact
    assert text.index('[trials."a.mcap"]') < text.index('[trials."b.csv"]')  # sorted


def test_missing_sections_take_the_defaults(tmp_path):
    loaded = load_campaign_config(_write(tmp_path, '[campaign]\nid = "x"\n'))
    assert loaded.actuator == ActuatorParams() and loaded.mapping == Mapping()
    assert loaded.explicit_sections == frozenset({"campaign"})


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[actuator]\ngear_ration = 222.0\n", r"unknown key 'actuator.gear_ration'"),
        ("[mapping.units]\nforce = \"N\"\nspeed = 1\n", r"unknown key 'mapping.units.speed'"),
        ("[plots]\n", r"unknown section or key 'plots'"),
        ("[actuator]\ngear_ratio = 0.5\n", r"'actuator.gear_ratio': Input should be greater than or equal to 1"),
        ("[actuator]\nreflected_inertia = -1.0\n", r"'actuator.reflected_inertia': Input should be greater than 0"),
        ("[actuator]\nload_inertia = 2.0\n", r"'actuator.load_inertia' \(2.0\) must be below"),
        # J_L = 0 was accepted and the analysis died in Eq. 12a/15 (ZeroDivisionError)
        ("[actuator]\nload_inertia = 0.0\n", r"'actuator.load_inertia': Input should be greater than 0"),
        ("[actuator]\ngearbox_efficiency = 1.2\n", r"'actuator.gearbox_efficiency'"),
        ("[observer]\nhosm_gain = nan\n", r"'observer.hosm_gain'"),
        ("[mapping.units]\nmotor_position = \"grad\"\n", r"'mapping.units.motor_position'"),
        ("[trials.\"x.csv\"]\nbody_region = \"tail\"\nspeed_rpm = 3000.0\n",
         r"unknown body region 'tail'; known regions: skull_and_forehead, face, neck"),
        ("[trials.\"x.csv\"]\nbody_region = \"chest\"\n", r"'trials.x.csv': Value error, give the trial's speed once: 'speed_rpm'"),
        ("[trials.\"x.csv\"]\nbody_region = \"chest\"\nspeed_rpm = -5.0\n", r"speed_rpm"),
        ("[actuator\ngear_ratio = 2\n", r"not valid TOML"),
        ("[mapping]\ndecimal = \",\"\n", r"decimal ',' must differ from delimiter ','"),
    ],
)
def test_bad_campaign_file_is_rejected_naming_the_key(tmp_path, text, message):
    path = _write(tmp_path, text)
    with pytest.raises(CampaignConfigError, match=message) as caught:
        load_campaign_config(path)
    assert str(caught.value).startswith(str(path))


def test_missing_campaign_file_is_a_config_error(tmp_path):
    with pytest.raises(CampaignConfigError, match="cannot read campaign file"):
        load_campaign_config(tmp_path / "campaign.toml")


def test_trials_table_is_found_by_file_name_or_stem():
    entry = TrialEntry(body_region="neck", speed_rpm=100.0)
    config = CampaignConfig(trials={"run1": entry})
    assert config.trial_entry("run1.csv") == entry and config.trial_entry("run2.csv") is None


def test_trials_table_stem_keeps_the_dots_inside_a_trial_name():
    # "abdomen.v1" and "abdomen.v2" are different trials: cutting the name at its first dot
    # gave the file abdomen.v2.mcap the row of abdomen.v1.csv (wrong region and speed, silently).
    v1 = TrialEntry(body_region="neck", speed_rpm=100.0)
    v2 = TrialEntry(body_region="abdomen", speed_rpm=200.0)
    config = CampaignConfig(trials={"abdomen.v1.csv": v1, "run_1.5ms.csv": v2})
    assert config.trial_entry("abdomen.v2.mcap") is None
    assert config.trial_entry("abdomen.v1.mcap") == v1
    assert config.trial_entry("run_1.5ms.force.csv") == v2 and config.trial_entry("run_1.mcap") is None


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    """A folder with a good ROS 2 trial, a good CSV trial, a CSV without table entry and junk."""
    folder = tmp_path_factory.mktemp("campaign")
    trial = synth_trial(duration=1.2)
    write_trial(trial, folder, "a_good", "ros2-mcap")
    write_trial(trial, folder, "b_good", "csv")
    write_trial(trial, folder, "c_untabled", "csv")
    (folder / "d_junk.mcap").write_bytes(b"\x89MCAP0\r\nnot really")
    (folder / "notes.txt").write_text("ignored")
    config = CampaignConfig(trials={"b_good.csv": TrialEntry.from_meta(trial.meta)})
    (folder / "campaign.toml").write_text(campaign_toml_text(config))
    return folder


def test_discovery_lists_mcap_and_control_csv_files_sorted(campaign):
    assert [p.name for p in discover_trial_files(campaign)] == [
        "a_good.mcap", "b_good.csv", "c_untabled.csv", "d_junk.mcap"
    ]


def test_iter_campaign_yields_trials_and_rejections_with_reasons(campaign):
    items = list(iter_campaign(campaign))
    assert [type(i) for i in items] == [Trial, Trial, RejectedFile, RejectedFile]
    assert items[0].meta.source_file == "a_good.mcap" and items[1].meta.source_file == "b_good.csv"
    assert items[1].clock_offset == pytest.approx(0.035, abs=1e-3)  # synth_trial default offset
    assert items[2] == RejectedFile(
        "c_untabled.csv",
        items[2].reason,
    ) and "no trial metadata" in items[2].reason and "[trials.\"c_untabled.csv\"]" in items[2].reason
    assert items[3].path == "d_junk.mcap" and "not a readable MCAP file" in items[3].reason


def test_iter_campaign_reads_each_file_only_when_asked(tmp_path):
    # Files are opened one at a time: a file removed after the first trial was yielded is
    # reported missing, which it could not be if everything had been read up front.
    trial = synth_trial(duration=1.0)
    write_trial(trial, tmp_path, "a", "ros2-mcap")
    write_trial(trial, tmp_path, "b", "ros2-mcap")
    iterator = iter_campaign(tmp_path)
    assert next(iterator).meta.source_file == "a.mcap"
    (tmp_path / "b.mcap").unlink()
    second = next(iterator)
    assert isinstance(second, RejectedFile) and "cannot read file" in second.reason


def test_iter_campaign_raises_for_a_bad_campaign_toml(tmp_path):
    (tmp_path / "campaign.toml").write_text("[actuator]\ngear_ratio = 0\n")
    with pytest.raises(CampaignConfigError, match="gear_ratio"):
        list(iter_campaign(tmp_path))
