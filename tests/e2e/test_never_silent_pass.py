"""Issue 14: broken or implausible input never ends in a silent PASS.

Every test builds its campaign in ``tmp_path`` from the committed sample files: the six
abdomen trials at 2000-4000 rpm pass on their own (peaks 77-153 N below the 220 N limit), so
each mutation below is the only reason the verdict is not PASS.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest


from campaign_fuzz import (  # noqa: E402
    BASE_TRIALS,
    LBF,
    SAMPLE,
    _force_path,
    _map_force,
    _read_columns,
    _write_columns,
    copy_trial,
    sample_config,
)

from iso15066_report.assessment.impacts import plausibility  # noqa: E402
from iso15066_report.cli import main  # noqa: E402
from iso15066_report.assessment.campaign.pipeline import analyze  # noqa: E402
from iso15066_report.report.terminal import exit_code, summary_table  # noqa: E402
from iso15066_report.report.blocker_words import blocker_words
from iso15066_report.report.finding_words import flag_words


@pytest.fixture(scope="module")
def config():
    return sample_config()


def _campaign(folder: Path, config, names=BASE_TRIALS) -> Path:
    folder.mkdir(exist_ok=True)
    for name in names:
        copy_trial(folder, name, config)
    return folder


def _trial(analysis, name):
    return next(t for t in analysis.trials if t.source_file == name)


def test_base_campaign_passes_so_each_mutation_is_the_only_reason(tmp_path, config):
    analysis = analyze(_campaign(tmp_path / "c", config))
    # Every trial passes and nothing is flagged, so each mutation is the only reason a trial
    # does not. The campaign itself is not a plain PASS: no operating speed (CHARACTERISED),
    # and the abdomen's straight lines fail the lack-of-fit test on the twin's ~1 N
    # repeatability (issue 9), so its permissible speed is not determined (INCOMPLETE).
    assert all(t.verdict == "PASS" for t in analysis.trials)
    assert analysis.overall.verdict in ("PASS", "CHARACTERISED", "INCOMPLETE")
    assert {b.kind for b in analysis.overall.blockers} <= {"no_operating_speed",
                                                           "speed_not_determined"}
    assert all(not t.flags for t in analysis.trials)


# --------------------------------------------------------------------------- incomplete


def test_listed_trial_whose_file_is_absent_blocks_the_pass(tmp_path, config):
    folder = _campaign(tmp_path / "c", config)
    gone = BASE_TRIALS[3]
    (folder / gone).unlink()
    _force_path(folder, gone).unlink()
    analysis = analyze(folder)
    assert analysis.missing_trials == (gone,)
    kinds = [b.kind for b in analysis.overall.blockers]
    assert "missing_trial" in kinds and analysis.overall.verdict == "INCOMPLETE"
    message = next(blocker_words(b) for b in analysis.overall.blockers if b.kind == "missing_trial")
    assert gone in message
    assert exit_code(analysis) == 2  # an input of the campaign is missing


def test_look_alike_files_are_named_as_not_read(tmp_path, config, capsys):
    folder = _campaign(tmp_path / "c", config, BASE_TRIALS[:2])
    upper = copy_trial(folder, BASE_TRIALS[2], config, as_name="ABDOMEN_X.csv")
    (folder / upper).rename(folder / "ABDOMEN_X.CSV")  # the suffix in capitals
    (folder / "old").mkdir()
    shutil.copyfile(SAMPLE / BASE_TRIALS[3], folder / "old" / BASE_TRIALS[3])
    shutil.copyfile(SAMPLE / BASE_TRIALS[4].replace(".csv", ".force.csv"),
                    folder / "lonely.force.csv")  # a device file without its control file
    (folder / "RUN.MCAP").write_bytes(b"\x89MCAP0\r\n")
    analysis = analyze(folder)
    reasons = dict((f.path, f.reason) for f in analysis.skipped)
    assert set(reasons) == {"ABDOMEN_X.CSV", f"old/{BASE_TRIALS[3]}", "RUN.MCAP"}
    assert "'.CSV' is not '.csv'" in reasons["ABDOMEN_X.CSV"]
    assert "subfolder" in reasons[f"old/{BASE_TRIALS[3]}"]
    # A device file alone is a device-only trial (issue 21): read, never dropped. The one
    # without a [trials] row is rejected for it (not a PASS); ABDOMEN_X.force.csv, whose
    # control file lost its name, is judged on its force (and its pressure map).
    rejected = {r.path: r.reason for r in analysis.rejected}
    assert "no trial metadata" in rejected["lonely.force.csv"]
    device_only = next(t for t in analysis.trials if t.source_file == "ABDOMEN_X.force.csv")
    assert not device_only.motor_signals and device_only.pressure_verdict == "PASS"
    assert analysis.overall.verdict == "INCOMPLETE"
    assert "Files not read: 3" in summary_table(analysis)
    code = main(["analyze", str(folder), "-o", str(tmp_path / "out"), "--format", "html"])
    err = capsys.readouterr().err
    assert code == 2
    for path in reasons:
        assert f"not read {path}: " in err
    assert "rejected lonely.force.csv: " in err
    html = (tmp_path / "out" / "report.html").read_text(encoding="utf-8")
    assert "Files not read" in html and "lonely.force.csv" in html


def test_force_csv_cut_inside_its_last_row_is_rejected(tmp_path, config):
    # The case: "0.4905,2" of a cut row read as 2 N passed as "contact ended".
    folder = _campaign(tmp_path / "c", config)
    path = _force_path(folder, BASE_TRIALS[0])
    text = path.read_text(encoding="utf-8")
    rows = text.splitlines()
    cut = "\n".join(rows[:1000]) + "\n" + rows[1000][: rows[1000].index(",") + 2]
    path.write_text(cut, encoding="utf-8")
    analysis = analyze(folder)
    [rejected] = analysis.rejected
    assert rejected.path == BASE_TRIALS[0]
    assert "has no line end" in rejected.reason and "truncated" in rejected.reason
    assert analysis.overall.verdict == "INCOMPLETE" and exit_code(analysis) == 2


def test_force_record_shorter_than_the_control_record_keeps_quasi_static_not_assessed(
        tmp_path, config):
    folder = _campaign(tmp_path / "c", config)
    name = BASE_TRIALS[2]  # abdomen 3000 rpm r1: contact from about 0.69 s to 1.25 s
    path = _force_path(folder, name)
    header, table = _read_columns(path)
    _write_columns(path, header, table[: int(0.6 * len(table))])  # whole rows: no cut row
    analysis = analyze(folder)
    trial = _trial(analysis, name)
    kinds = [f.kind for f in trial.flags]
    assert "force_record_short" in kinds
    flag = next(f for f in trial.flags if f.kind == "force_record_short")
    assert flag.value > plausibility.MAX_FORCE_SHORTFALL
    assert trial.quasi_static.verdict in ("NOT ASSESSED", "FAIL")
    assert trial.verdict != "PASS"
    assert analysis.overall.verdict == "INCOMPLETE"
    assert "implausible_measurement" in [b.kind for b in analysis.overall.blockers]
    assert exit_code(analysis) == 4


# --------------------------------------------------------------------------- implausible


def _one(tmp_path, config, name=BASE_TRIALS[0], change=None, **entry):
    folder = tmp_path / "c"
    folder.mkdir()
    copy_trial(folder, name, config, **entry)
    if change is not None:
        _map_force(folder, name, change)
    analysis = analyze(folder)
    return analysis, _trial(analysis, name)


def _flag(trial, kind):
    matches = [f for f in trial.flags if f.kind == kind]
    assert matches, [flag_words(f) for f in trial.flags]
    return matches[0]


def _not_pass(analysis, trial):
    assert trial.verdict != "PASS" and trial.transient.verdict != "PASS"
    assert analysis.overall.verdict != "PASS"
    assert "implausible_measurement" in [b.kind for b in analysis.overall.blockers]


@pytest.mark.parametrize(("unit", "factor"), [("lbf", 1 / LBF), ("daN", 0.1)])
def test_force_in_another_unit_read_as_newton_is_flagged_with_its_factor(
        tmp_path, config, unit, factor):
    analysis, trial = _one(tmp_path, config, change=lambda f: f * factor)
    flag = _flag(trial, "force_model_mismatch")
    # the twin's measured / model factor is 1.000 +- 0.006, so the flag shows the unit's factor
    assert flag.value == pytest.approx(factor, rel=0.02)
    assert f"as if {unit} read as N" in flag_words(flag)
    _not_pass(analysis, trial)


def test_flat_top_at_the_maximum_is_saturated(tmp_path, config):
    analysis, trial = _one(tmp_path, config, change=lambda f: np.minimum(f, 60.0))
    flag = _flag(trial, "saturated")
    assert flag.value >= plausibility.SATURATION_RUN and flag.force == 60.0
    assert "60 N" in flag_words(flag)
    _not_pass(analysis, trial)


@pytest.mark.parametrize("tare", [-15.0, 15.0])
def test_tare_offset_before_contact_is_flagged(tmp_path, config, tare):
    analysis, trial = _one(tmp_path, config, change=lambda f: f + tare)
    flag = _flag(trial, "tare_offset")
    assert flag.value == pytest.approx(tare, abs=0.5)  # median of the pre-contact force
    _not_pass(analysis, trial)


def test_commanded_speed_three_times_the_encoder_speed_is_flagged(tmp_path, config):
    # The case: speeds x3 in the campaign table gave 17,006 rpm unchecked.
    analysis, trial = _one(tmp_path, config, speed_rpm=6000.0)
    flag = _flag(trial, "speed_mismatch")
    assert flag.value == pytest.approx(2000.0, rel=0.02)  # the encoder's 2000 rpm
    assert flag.limit == 6000.0
    _not_pass(analysis, trial)


def test_force_device_at_20_hz_cannot_resolve_the_peak(tmp_path, config):
    folder = tmp_path / "c"
    folder.mkdir()
    name = copy_trial(folder, BASE_TRIALS[0], config)
    path = _force_path(folder, name)
    header, table = _read_columns(path)
    _write_columns(path, header, table[::100])  # 2 kHz -> 20 Hz
    analysis = analyze(folder)
    trial = _trial(analysis, name)
    flag = _flag(trial, "device_too_slow")
    # rise 84 ms (abdomen, 2000 rpm) at 20 Hz: 1 sample; 5 needed -> at least ~60 Hz
    assert flag.value < plausibility.MIN_RISE_SAMPLES
    assert trial.verdict != "PASS" and analysis.overall.verdict != "PASS"


def test_weak_alignment_correlation_is_flagged():
    flag = plausibility.correlation_flag(0.62)
    assert flag.kind == "weak_alignment" and "0.620" in flag_words(flag)
    assert plausibility.correlation_flag(0.996) is None  # the twin's lowest


def test_control_file_paired_with_another_trials_force_is_not_a_pass(tmp_path, config):
    folder = tmp_path / "c"
    folder.mkdir()
    name = copy_trial(folder, BASE_TRIALS[0], config)
    shutil.copyfile(SAMPLE / "chest_05000rpm_r1.force.csv", _force_path(folder, name))
    analysis = analyze(folder)
    if analysis.rejected:  # the alignment itself refused the pair
        assert "align" in analysis.rejected[0].reason
    else:
        trial = _trial(analysis, name)
        assert trial.flags and trial.verdict != "PASS"
    assert analysis.overall.verdict != "PASS"


def test_duplicate_recordings_under_two_labels_are_both_rejected(tmp_path, config):
    folder = tmp_path / "c"
    folder.mkdir()
    a = copy_trial(folder, BASE_TRIALS[0], config)
    b = copy_trial(folder, BASE_TRIALS[0], config, as_name="abdomen_05000rpm_r9.csv",
                   speed_rpm=5000.0)
    analysis = analyze(folder)
    assert sorted(r.path for r in analysis.rejected) == sorted([a, b])
    for r in analysis.rejected:
        assert "duplicate recording: the same file (SHA-256)" in r.reason
    assert analysis.overall.verdict != "PASS" and exit_code(analysis) == 2


def test_same_force_samples_under_another_trial_are_rejected(tmp_path, config):
    folder = _campaign(tmp_path / "c", config, BASE_TRIALS[:2])
    shutil.copyfile(_force_path(folder, BASE_TRIALS[0]), _force_path(folder, BASE_TRIALS[1]))
    analysis = analyze(folder)
    rejected = {r.path: r.reason for r in analysis.rejected}
    assert set(rejected) == set(BASE_TRIALS[:2]) or BASE_TRIALS[1] in rejected
    assert any("the same force samples" in r or "align" in r for r in rejected.values())
    assert analysis.overall.verdict != "PASS"


def test_threshold_fraction_that_turns_a_clamp_into_a_short_impact_is_refused(tmp_path, config):
    folder = _campaign(tmp_path / "c", config, BASE_TRIALS[:1])
    toml = folder / "campaign.toml"
    toml.write_text(toml.read_text().replace("force_threshold_fraction = 0.05",
                                             "force_threshold_fraction = 0.85"))
    code = main(["analyze", str(folder), "-o", str(tmp_path / "out"), "--format", "html"])
    assert code == 2 and not (tmp_path / "out").exists()


def test_appendix_lists_every_setting_and_marks_the_changed_ones(tmp_path, config):
    folder = _campaign(tmp_path / "c", config, BASE_TRIALS[:2])
    toml = folder / "campaign.toml"
    toml.write_text(toml.read_text().replace("noise_multiple = 3.0", "noise_multiple = 4.0")
                    .replace("max_clock_offset = 0.5", "max_clock_offset = 0.4"))
    analysis = analyze(folder)
    rows = {r.key: r for r in analysis.settings}
    # every key of the three sections, nested mapping tables included
    for key in ("analysis.force_threshold_fraction", "analysis.alpha", "validation.min_rate",
                "validation.min_alignment_correlation", "mapping.force_axis",
                "mapping.time_source", "mapping.motor_joint", "mapping.estimate_joint",
                "mapping.columns.force", "mapping.units.force", "mapping.units.time"):
        assert key in rows, key
    changed = sorted(k for k, r in rows.items() if r.changed)
    assert changed == ["analysis.noise_multiple", "validation.max_clock_offset"]
    assert (rows["analysis.noise_multiple"].value, rows["analysis.noise_multiple"].default) == (
        "4", "3")
    assert rows["validation.max_clock_offset"].unit == "s"
    assert rows["mapping.units.force"].value == "'N'"
    out = tmp_path / "out"
    main(["analyze", str(folder), "-o", str(out), "--format", "html", "--quiet"])
    html = (out / "engineering.html").read_text(encoding="utf-8")  # every setting: there
    assert html.count('<tr class="changed">') == 2
    assert "validation.max_clock_offset" in html and "0.4\u00a0s" in html
