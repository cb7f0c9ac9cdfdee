"""Named actuators (issue 14): ``[actuators.NAME]`` tables, trials that name theirs, and an
analysis that never pools two actuators.

The two-actuator campaign is made by the virtual twin: actuator A is the paper's (Table 2,
i = 222), actuator B the same motor and link behind a 100:1 gearbox (J_hat = J_L + i^2 J_M,
Eq. 17: 0.277 kg m^2). Each was simulated as a campaign of its own, named by ``simulate``'s
``actuator_name``; the folders are then merged into one. The permissible speed depends on the
actuator (reflected inertia, gear ratio), so the merged campaign must give each actuator the
fit and the speeds its own campaign gives alone: the same trials and parameters, the same
numbers, to the last bit.
"""

from __future__ import annotations

import dataclasses
import shutil
import tomllib
from pathlib import Path

import pytest

from iso15066_report.report.speed_reasons import note_words, provisional_words, reasons_words
from iso15066_report.core.actuator.model import ActuatorParams
from iso15066_report.cli import main
from iso15066_report.errors import CampaignConfigError, LogFormatError
from iso15066_report.io import read_trial
from iso15066_report.io.campaign.campaign import campaign_config_from_dict, load_campaign_config
from iso15066_report.io.campaign.campaign_text import campaign_toml_text
from iso15066_report.assessment.campaign.pipeline import run_analysis
from iso15066_report.assessment.impacts.plausibility import model_factor
from iso15066_report.assessment.impacts import metrics
from iso15066_report.report.tables import impacts_csv, regions_csv
from iso15066_report.report.terminal import summary_table
from iso15066_report.twin.campaign import simulate_campaign
from iso15066_report.report.blocker_words import blocker_words

A = ActuatorParams()
B = dataclasses.replace(A, gear_ratio=100.0, reflected_inertia=A.load_inertia + 100.0**2 * A.motor_inertia)
SPEEDS = {"A": [2000.0, 3000.0, 4000.0], "B": [1000.0, 1500.0, 2000.0]}


@pytest.fixture(scope="module")
def campaigns(tmp_path_factory):
    """(merged folder, {name: its own folder}): chest, 3 speeds x 2 repetitions each."""
    root = tmp_path_factory.mktemp("actuators")
    own = {}
    for seed, (name, params) in enumerate((("A", A), ("B", B)), start=1):
        own[name] = root / name
        simulate_campaign(own[name], ["chest"], SPEEDS[name], 2, "ros2-mcap", seed=seed,
                          actuator=params, actuator_name=name)
    merged = root / "both"
    merged.mkdir()
    trials = {}
    for name, folder in own.items():
        config = load_campaign_config(folder / "campaign.toml")
        for path in folder.iterdir():
            if path.name != "campaign.toml":
                shutil.copy(path, merged / f"{name}_{path.name}")
        trials.update({f"{name}_{file}": entry for file, entry in config.trials.items()})
    config = dataclasses.replace(config, actuators={"A": A, "B": B}, trials=trials)
    (merged / "campaign.toml").write_text(campaign_toml_text(config), encoding="utf-8")
    return merged, own


@pytest.fixture(scope="module")
def analyses(campaigns):
    merged, own = campaigns
    return run_analysis(merged), {name: run_analysis(folder) for name, folder in own.items()}


def test_each_actuator_gets_its_own_fit_equal_to_its_campaign_alone(analyses):
    both, alone = analyses
    assert [(r.key, r.actuator, r.name, r.n_trials) for r in both.regions] == [
        ("chest", "A", "Chest, actuator A", 6), ("chest", "B", "Chest, actuator B", 6)]
    for region in both.regions:
        (single,) = alone[region.actuator].regions
        # Same trials, same actuator parameters: the same fits and speeds, bit for bit.
        assert region.fits == single.fits
        assert region.permissible_speed == single.permissible_speed
        assert region.energy_model == single.energy_model
    a, b = both.regions
    # Never pooled: each fit holds exactly its actuator's six trials, and the two give
    # different permissible speeds (other gear ratio, a quarter of the reflected inertia).
    assert {t.source_file[0] for t in both.trials_in(a)} == {"A"}
    assert {t.source_file[0] for t in both.trials_in(b)} == {"B"}
    # (their lines: since issue 22 the permissible speed may be capped at a tested speed, and
    # both actuators were tested at the same speeds)
    assert a.first_impact_speed.speed_rpm != pytest.approx(b.first_impact_speed.speed_rpm,
                                                           rel=0.05)
    for trial in both.trials:  # each trial analysed with its own actuator
        assert trial.actuator == trial.source_file[0]
        assert trial.flags == ()


def test_the_maximum_permissible_speed_is_per_actuator(analyses):
    both, alone = analyses
    assert both.overall.status == "per actuator" and both.overall.motor_speed_rpm is None
    assert [a.name for a in both.actuators] == ["A", "B"]
    for assessed in both.actuators:
        single = alone[assessed.name].overall
        assert assessed.parameters == (A if assessed.name == "A" else B)
        assert assessed.n_trials == 6
        assert assessed.overall.motor_speed_rpm == single.motor_speed_rpm
        # load speed = motor / i with the actuator's own gear ratio
        assert assessed.overall.load_speed_rpm == pytest.approx(
            single.motor_speed_rpm / assessed.parameters.gear_ratio, rel=1e-12)
        assert assessed.design is not None
        assert assessed.design.gear_ratio == assessed.parameters.gear_ratio
    # No operating speed: characterised, as each campaign alone (exit 5).
    assert both.overall.verdict == "CHARACTERISED"
    assert {alone[n].overall.verdict for n in alone} == {"CHARACTERISED"}


def test_report_outputs_name_the_actuator(analyses, tmp_path):
    both, _ = analyses
    text = summary_table(both)
    assert "Chest, actuator A" in text and "Chest, actuator B" in text
    for assessed in both.actuators:
        rpm = f"{assessed.overall.motor_speed_rpm:.0f} rpm"
        assert f"Maximum permissible speed, actuator {assessed.name}: {rpm}" in text
    regions = regions_csv(both).splitlines()
    assert regions[0].endswith(",actuator")
    chest = [line for line in regions if line.startswith("chest,")]
    assert [line.rsplit(",", 1)[1] for line in chest] == ["A", "B"]
    impacts = impacts_csv(both).splitlines()
    assert impacts[0].endswith(",actuator") and len(impacts) > 12
    # One actuator section per actuator in the report; the twin commands one per actuator.
    from iso15066_report.report.assemble import build_view

    view = build_view(both)
    assert [a.title for a in view.actuators] == ["Actuator A", "Actuator B"]
    assert [r.name for r in view.regions] == ["Chest, actuator A", "Chest, actuator B"]
    assert both.plan is not None
    commands = both.plan.simulate_command.splitlines()
    assert len(commands) == 2 and commands[0].endswith("--actuator-name A")
    # plan.csv: each planned test names the actuator it runs on (the two chest regions'
    # tests differ: 222:1 against 100:1, SPEEDS["A"] against SPEEDS["B"]).
    from iso15066_report.report.tables import plan_csv

    plan = plan_csv(both.plan).splitlines()
    assert plan[0].endswith(",actuator")
    by_actuator = {name: [line for line in plan[1:] if line.endswith("," + name)]
                   for name in "AB"}
    assert all(by_actuator.values()) and len(by_actuator["A"]) + len(by_actuator["B"]) == len(plan) - 1
    assert [r.actuator for r in both.plan.regions] == ["A", "B"]


def test_metrics_json_round_trips_the_actuators(analyses):
    both, _ = analyses
    from iso15066_report.assessment.record import Analysis

    assert Analysis.from_json(both.to_json()) == both


def test_a_trial_assigned_to_the_wrong_actuator_is_flagged_not_pass(campaigns, tmp_path):
    # A's 3000 rpm trial listed under actuator B: its record holds A's parameters, so it is
    # flagged (never analysed silently with B's gear ratio), NOT ASSESSED, and the campaign
    # cannot pass.
    merged, _ = campaigns
    folder = tmp_path / "wrong"
    shutil.copytree(merged, folder)
    data = tomllib.loads((folder / "campaign.toml").read_text())
    wrong = "A_chest_03000rpm_r1.mcap"
    data["trials"][wrong]["actuator"] = "B"
    config = campaign_config_from_dict(data)
    (folder / "campaign.toml").write_text(campaign_toml_text(config))
    trial = read_trial(folder / wrong, config)
    assert trial.meta.actuator == "B" and trial.actuator == B
    assert "gear_ratio 222.0 -> 100.0" in trial.actuator_mismatch
    analysis = run_analysis(folder)
    row = next(t for t in analysis.trials if t.source_file == wrong)
    # The record's parameters name it; Eq. 16's model torque with B's gear ratio is off by
    # k = 1.96 (beyond plausibility.MAX_MODEL_FACTOR = 1.5): flagged twice over.
    assert [f.kind for f in row.flags] == ["actuator_mismatch", "force_model_mismatch"]
    assert row.verdict == "NOT ASSESSED" and row.actuator == "B"
    assert analysis.overall.verdict == "INCOMPLETE"
    assert any(b.kind == "implausible_measurement" and wrong in blocker_words(b)
               for b in analysis.overall.blockers)
    b_region = next(r for r in analysis.regions if r.actuator == "B")
    assert b_region.n_trials == 7  # listed with B, but its checks are not made


def test_the_model_torque_check_uses_the_trial_s_own_actuator(campaigns):
    # Eq. 16's model contact torque from the trial's own actuator matches the measured one
    # (twin: 1.000 +- 0.006); with the other actuator's gear ratio and inertia it does not.
    merged, _ = campaigns
    config = load_campaign_config(merged / "campaign.toml")
    path = merged / "A_chest_03000rpm_r1.mcap"

    def factor(cfg):
        trial = read_trial(path, cfg)
        impact = max(metrics.segment_impacts(trial.force_t, trial.force), key=lambda i: i.peak_force)
        return model_factor(trial, impact.onset_time + trial.clock_offset,
                            impact.end_time + trial.clock_offset)

    assert factor(config) == pytest.approx(1.0, abs=0.01)
    other = dataclasses.replace(config, trials={
        **config.trials, path.name: config.trials[path.name].model_copy(update={"actuator": "B"})})
    assert factor(other) > 1.5  # i 222 -> 100: the motor torque reflects to far less


def test_a_recording_in_a_campaign_of_several_actuators_must_name_one(campaigns, tmp_path):
    merged, _ = campaigns
    data = tomllib.loads((merged / "campaign.toml").read_text())
    # A [trials] row without actuator: a campaign error naming the trial and the known ones.
    del data["trials"]["A_chest_02000rpm_r1.mcap"]["actuator"]
    with pytest.raises(CampaignConfigError, match=r"\[trials\.'A_chest_02000rpm_r1\.mcap'\]: "
                       r"names no actuator, and campaign.toml has several \(known actuators: "
                       r"A, B\)"):
        campaign_config_from_dict(data)
    data["trials"]["A_chest_02000rpm_r1.mcap"]["actuator"] = "C"
    with pytest.raises(CampaignConfigError, match=r"names actuator 'C', not in campaign.toml "
                       r"\(known actuators: A, B\)"):
        campaign_config_from_dict(data)
    # A recording whose record names an actuator the campaign does not have is rejected.
    del data["trials"]["A_chest_02000rpm_r1.mcap"]
    config = campaign_config_from_dict(data)
    config = dataclasses.replace(config, actuators={"B": B, "C": A})
    with pytest.raises(LogFormatError, match=r"A_chest_02000rpm_r1\.mcap: names actuator 'A', "
                       r"not in campaign.toml \(known actuators: B, C\)"):
        read_trial(merged / "A_chest_02000rpm_r1.mcap", config)


@pytest.mark.parametrize("data, message", [
    ({"actuator": {}, "actuators": {"A": {}}}, r"give one unnamed \[actuator\] or named "
     r"\[actuators\.NAME\] tables \(A\), not both"),
    ({"actuators": {"A": {"gear_ratio": 0.5}}}, r"'actuators\.A\.gear_ratio': .*allowed "
     r"\[1, 10000\]: i = motor speed / load speed"),
    ({"actuators": {"A": {"wheel": 1.0}}}, r"unknown key 'actuators\.A\.wheel'"),
    ({"actuators": {"A": 3}}, r"\[actuators\.A\] must be a table"),
    ({"actuators": {"A" * 41: {}}}, r"must be 1 to 40 printable characters"),
    ({"trials": {"x.csv": {"body_region": "chest", "speed_rpm": 1000.0, "actuator": "A"}}},
     r"names actuator 'A', but campaign.toml has no \[actuators\.A\]"),
])
def test_bad_actuator_tables_are_campaign_errors(data, message):
    with pytest.raises(CampaignConfigError, match=message):
        campaign_config_from_dict(data)


def test_named_actuators_round_trip_through_campaign_toml():
    config = campaign_config_from_dict({"actuators": {"A": {}, "B": dataclasses.asdict(B)}})
    assert config.actuators == {"A": A, "B": B}
    text = campaign_toml_text(config)
    assert "[actuators.A]" in text and "[actuators.B]" in text and "[actuator]" not in text
    assert campaign_config_from_dict(tomllib.loads(text)).actuators == config.actuators


def test_simulate_cli_names_the_actuator(tmp_path, capsys):
    # --actuator-name writes [actuators.NAME] and names every trial (its record and [trials]).
    out = tmp_path / "sim"
    assert main(["simulate", str(out), "--regions", "chest", "--speeds", "3000",
                 "--repetitions", "1", "--actuator-name", "B", "-q"]) == 0
    config = load_campaign_config(out / "campaign.toml")
    assert list(config.actuators) == ["B"] and config.actuators["B"] == A
    assert {e.actuator for e in config.trials.values()} == {"B"}
    trial = read_trial(out / "chest_03000rpm_r1.mcap", config)
    assert trial.meta.actuator == "B" and trial.actuator_mismatch == ""


def test_parallel_workers_give_the_same_two_actuator_analysis(campaigns, analyses):
    # Regions of both actuators are assessed in the pool's workers: same record as jobs = 1.
    merged, _ = campaigns
    both, _ = analyses
    assert run_analysis(merged, jobs=2).to_json() == both.to_json()


def test_an_operating_contact_speed_is_converted_with_each_actuator(campaigns, tmp_path):
    # 0.3 m/s at the contact point is l * omega_L: motor rpm = v / l * i * 60 / (2 pi), so
    # 222:1 gives 4386 rpm and 100:1 1976 rpm for the same application (l = 0.145 m).
    import math

    merged, _ = campaigns
    folder = tmp_path / "application"
    shutil.copytree(merged, folder)
    data = tomllib.loads((folder / "campaign.toml").read_text())
    data["application"] = {"description": "one cell, two arms", "operating_contact_speed": 0.3}
    (folder / "campaign.toml").write_text(campaign_toml_text(campaign_config_from_dict(data)))
    analysis = run_analysis(folder)
    for region in analysis.regions:
        params = A if region.actuator == "A" else B
        expected = 0.3 / params.lever_arm * params.gear_ratio * 60.0 / (2.0 * math.pi)
        assert region.operating_speed_rpm == pytest.approx(expected, rel=1e-12)
    assert analysis.application is not None and analysis.application.operating_speed_rpm is None
    from iso15066_report.report.assemble import application_rows

    rows = dict(application_rows(analysis))
    assert rows["Operating speed, Chest, actuator A"].startswith("4386\u00a0rpm motor (0.300\u00a0m/s")
    assert rows["Operating speed, Chest, actuator B"].startswith("1976\u00a0rpm motor (0.300\u00a0m/s")


def test_fleet_summary_gives_each_actuator_its_rows_and_its_maximum(campaigns, tmp_path):
    # In the fleet summary a region row carries its own actuator (gear ratio, reflected
    # inertia) and that actuator's maximum: a motor rpm behind 222:1 says nothing about one
    # behind 100:1, and the two actuators are two series of re-validations, not one.
    from iso15066_report.fleet.runner import CampaignOutcome
    from iso15066_report.fleet.summary import fleet_rows, series

    merged, _own = campaigns
    analysis = run_analysis(merged)
    (tmp_path / "metrics.json").write_text(analysis.to_json(), encoding="utf-8")
    outcome = CampaignOutcome("both", "both", str(tmp_path), "analysed", 0)
    rows = fleet_rows([outcome])
    assert [(r["actuator_name"], r["region"]) for r in rows] == [("A", "chest"), ("B", "chest")]
    for row, name, params in zip(rows, "AB", (A, B)):
        mine = next(a for a in analysis.actuators if a.name == name)
        assert row["actuator"].startswith(f"i={params.gear_ratio:g} J={params.reflected_inertia:g}")
        assert float(row["campaign_max_speed_rpm"]) == mine.overall.motor_speed_rpm
        region = next(r for r in analysis.regions if r.actuator == name)
        assert float(row["max_speed_rpm"]) == region.permissible_speed.speed_rpm
    assert rows[0]["campaign_max_speed_rpm"] != rows[1]["campaign_max_speed_rpm"]
    analysis_date = analysis.campaign.date
    assert analysis_date and len(series([outcome])) == 2  # one series per actuator


def test_a_missing_trial_caps_only_its_own_actuators_region(campaigns, analyses, tmp_path):
    # [trials] names each trial's actuator: the missing file is B's, so only B's chest is
    # capped below its speed and provisional; A's keeps its speed, bit for bit.
    merged, _ = campaigns
    both, _ = analyses
    folder = tmp_path / "both"
    shutil.copytree(merged, folder)
    gone = next(name for name, entry in load_campaign_config(folder / "campaign.toml")
                .trials.items() if entry.actuator == "B" and entry.speed_rpm == 1500.0)
    (folder / gone).unlink()
    analysis = run_analysis(folder)
    a, b = analysis.regions
    assert (a.actuator, b.actuator) == ("A", "B")
    assert a.permissible_speed == both.regions[0].permissible_speed
    assert not a.permissible_speed.provisional and a.unanalysed_trials == ()
    assert b.unanalysed_trials == ((gone, 1500.0),)
    assert b.speed_without_unanalysed is not None and b.permissible_speed.provisional
    # B is tested at 1000, 1500 and 2000 rpm; the five trials left give a bound above 1500 rpm
    # (about 2900, extrapolated), so the missing 1500 rpm trial caps it: strictly below 1500,
    # at the highest tested speed whose trials are all present and pass, 1000 rpm.
    assert b.speed_without_unanalysed.speed_rpm > 1500.0
    assert all(t.verdict == "PASS" for t in analysis.trials_in(b) if t.speed_rpm == 1000.0)
    # at the speed really driven there, the lowest encoder contact speed of its trials (issue
    # 22 point 5)
    driven = min(min(t.contact_speed_rpm, 1000.0) for t in analysis.trials_in(b)
                 if t.speed_rpm == 1000.0)
    assert 0.97 * 1000.0 < driven <= 1000.0
    assert (b.permissible_speed.status, b.permissible_speed.speed_rpm) == ("bounded", driven)
    assert b.permissible_speed.tested_speed_rpm == 1000.0
    assert not b.permissible_speed.extrapolated  # a tested speed now
    assert gone in note_words(b.permissible_speed)
    assert analysis.overall.verdict == "INCOMPLETE"
    # each actuator's maximum is printed beside INCOMPLETE: provisional, B's from its cap
    maxima = {x.name: x.overall for x in analysis.actuators}
    assert maxima["B"].motor_speed_rpm == driven and maxima["B"].provisional
    assert maxima["A"].provisional and "INCOMPLETE" in provisional_words(maxima["A"])
