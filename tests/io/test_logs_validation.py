"""Bad trial files are rejected with a precise error: file, signal, first bad index or time."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from logs_synth import synth_trial  # noqa: E402

from iso15066_report.errors import AlignmentError, LogFormatError  # noqa: E402
from iso15066_report.io import CampaignConfig, Mapping, TrialEntry, Units, read_trial, write_trial  # noqa: E402
from iso15066_report.io.campaign.campaign_sections import ValidationSettings  # noqa: E402
from iso15066_report.io.campaign.validate import check_times, force_noise  # noqa: E402

CHUNK = 1 << 16  # [samples] the faults below sit beyond the first 65,536 samples


@pytest.fixture(scope="module")
def trial():
    return synth_trial(duration=1.2)


def _config(trial, **mapping):
    return CampaignConfig(mapping=Mapping(**mapping), trials={"x.csv": TrialEntry.from_meta(trial.meta)})


def _read(tmp_path, trial, fmt="csv", **mapping):
    path = write_trial(trial, tmp_path, "x", fmt)[0]
    return read_trial(path, _config(trial, **mapping))


def _with(array, index, value):
    out = np.array(array)
    out[index] = value
    return out


@pytest.mark.parametrize("fmt", ["csv", "json-mcap", "ros2-mcap"])
def test_nan_force_is_rejected_naming_signal_index_and_time(tmp_path, trial, fmt):
    bad = trial.replace(force=_with(trial.force, 1000, np.nan))
    with pytest.raises(LogFormatError, match=r"signal 'force' is nan at index 1000 \(t = 0\.500000 s\)") as caught:
        _read(tmp_path, bad, fmt)
    assert str(caught.value).startswith(str(tmp_path / "x."))


def test_infinite_motor_torque_is_rejected(tmp_path, trial):
    bad = trial.replace(motor_torque=_with(trial.motor_torque, 42, np.inf))
    with pytest.raises(LogFormatError, match=r"signal 'motor_torque' is inf at index 42 \(t = 0\.042000 s\)"):
        _read(tmp_path, bad)


def test_partly_missing_optional_signal_is_rejected_not_dropped(tmp_path, trial):
    # An optional signal that is NaN everywhere reads as absent; NaN at one sample is bad data.
    bad = trial.replace(online_estimate=_with(trial.online_estimate, 7, np.nan))
    with pytest.raises(LogFormatError, match=r"signal 'online_estimate' is nan at index 7"):
        _read(tmp_path, bad, "ros2-mcap")


@pytest.mark.parametrize("fmt", ["csv", "ros2-mcap"])
def test_duplicated_control_timestamp_is_rejected(tmp_path, trial, fmt):
    bad = trial.replace(t=_with(trial.t, 500, trial.t[499]))
    with pytest.raises(LogFormatError, match=r"control clock 't' timestamps are duplicated at index 500 \(t = 0\.499000 s"):
        _read(tmp_path, bad, fmt)


def test_non_monotonic_device_timestamp_is_rejected(tmp_path, trial):
    bad = trial.replace(force_t=_with(trial.force_t, 300, trial.force_t[298]))
    with pytest.raises(LogFormatError, match=r"force clock 'force_t' timestamps are non-monotonic at index 300 \(t = 0\.149000 s after 0\.149500 s\)"):
        _read(tmp_path, bad)


def test_gap_in_the_control_clock_is_a_drifting_rate(tmp_path, trial):
    # Samples 600.. shifted by 1 ms: one period of 2 ms against the median 1 ms (100 % > 50 %).
    t = np.array(trial.t)
    t[600:] += 0.001
    with pytest.raises(LogFormatError, match=r"sample period drifts: 2 ms at index 600 .* median 1 ms \(tolerance 50%\)"):
        _read(tmp_path, trial.replace(t=t))


def test_slowly_drifting_device_clock_is_rejected(tmp_path, trial):
    # The device period grows linearly by 4 % over the record: no single period is far off
    # the median, but the last quarter runs about 3 % slower than the first (tolerance 1 %).
    n = trial.force_t.size
    periods = 0.0005 * (1.0 + 0.04 * np.arange(n - 1) / (n - 1))
    drifting = np.concatenate([[0.0], np.cumsum(periods)])
    with pytest.raises(LogFormatError, match=r"force clock 'force_t' sample rate drifts from 19\d\d\.\d+ Hz .* to 19\d\d\.\d+ Hz \(last quarter\), more than 1\.0%"):
        _read(tmp_path, trial.replace(force_t=drifting))


def test_wrong_time_unit_is_caught_by_the_sample_rate(tmp_path, trial):
    # Times written in s but declared ms: a 1 ms period reads as 1 us, i.e. 1 MHz.
    with pytest.raises(LogFormatError, match=r"sample rate 1e\+06 Hz is outside 10 to 100000 Hz \(check the time unit"):
        _read(tmp_path, trial, units=Units(time="ms"))


def test_force_in_newton_declared_as_kilonewton_is_out_of_range(tmp_path, trial):
    # The synthetic peak is about 357 N; read as kN it is 357 kN, beyond the plausible 20 kN.
    with pytest.raises(LogFormatError, match=r"signal 'force' is .* beyond the plausible 20000 N: units out of range"):
        _read(tmp_path, trial, units=Units(force="kN"))


def test_force_that_never_rises_above_its_noise_is_rejected(tmp_path, trial):
    noise = 0.2 * np.random.default_rng(1).standard_normal(trial.force.size)
    with pytest.raises(LogFormatError, match=r"signal 'force' never rises above its noise"):
        _read(tmp_path, trial.replace(force=noise))


def test_missing_csv_column_names_the_column_and_lists_the_others(tmp_path, trial):
    with pytest.raises(LogFormatError, match=r"x\.csv: no column 'torque' \(columns: t, motor_position, motor_torque"):
        _read(tmp_path, trial, columns={"motor_torque": "torque"})


def test_non_numeric_csv_cell_names_column_and_row(tmp_path, trial):
    path = write_trial(trial, tmp_path, "x", "csv")[1]
    lines = path.read_text().splitlines()
    lines[11] = lines[11].split(",")[0] + ",12.5N"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(LogFormatError, match=r"x\.force\.csv: column 'force' row 11: not a number"):
        read_trial(tmp_path / "x.csv", _config(trial))


def test_missing_force_csv_is_named(tmp_path, trial):
    write_trial(trial, tmp_path, "x", "csv")[1].unlink()
    with pytest.raises(LogFormatError, match=r"x\.force\.csv: cannot read file"):
        read_trial(tmp_path / "x.csv", _config(trial))


def test_missing_topic_and_joint_are_named(tmp_path, trial):
    with pytest.raises(LogFormatError, match=r"missing topic '/wrench' \(topics in the file: /force, /joint_states\)"):
        _read(tmp_path, trial, "ros2-mcap", force_topic="/wrench")
    with pytest.raises(LogFormatError, match=r"topic '/joint_states' has no joint 'wheel' \(joints: motor, load\)"):
        _read(tmp_path, trial, "ros2-mcap", motor_joint="wheel")
    with pytest.raises(LogFormatError, match=r"topic '/joint_states' has no field 'pos' \(fields: t, motor_position"):
        _read(tmp_path, trial, "json-mcap", columns={"motor_position": "pos"})


def test_unalignable_device_clock_is_an_alignment_error(tmp_path, trial):
    # Device stamps 0.3 s earlier: the true offset is 0.335 s, outside a +-0.05 s search
    # window, so the best candidate lies on the window's edge.
    shifted = trial.replace(force_t=trial.force_t - 0.3)
    config = _config(trial)
    from dataclasses import replace

    config = replace(config, validation=config.validation.model_copy(update={"max_clock_offset": 0.05}))
    path = write_trial(shifted, tmp_path, "x", "csv")[0]
    with pytest.raises(AlignmentError, match=r"cannot align the device clock"):
        read_trial(path, config)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"reflected_inertia": -1.0}, r"'actuator.reflected_inertia': Input should be greater than 0"),
        ({"gear_ratio": float("nan")}, r"'actuator.gear_ratio': Input should be a finite number"),
        ({"load_inertia": 5.0}, r"'actuator.load_inertia' \(5.0\) must be below"),
    ],
)
def test_parameters_embedded_in_a_file_pass_the_campaign_toml_checks(tmp_path, trial, change, message):
    # Without an explicit [actuator] the file's own parameters drive the observers: a negative
    # inertia or a NaN gear ratio was accepted and gave a report of garbage numbers.
    from dataclasses import replace

    bad = trial.replace(actuator=replace(trial.actuator, **change))
    path = write_trial(bad, tmp_path, "x", "ros2-mcap")[0]
    with pytest.raises(LogFormatError, match=r"x\.mcap: bad 'iso15066' metadata record: " + message):
        read_trial(path, CampaignConfig(), align=False)
    # An explicit [actuator] section replaces them: the file is read with the campaign's values.
    explicit = CampaignConfig(explicit_sections=frozenset({"actuator"}))
    assert read_trial(path, explicit, align=False).actuator == explicit.actuator


def test_non_numeric_embedded_parameter_names_its_key(tmp_path, trial):
    from iso15066_report.io.recordings.metadata import params_from_record

    with pytest.raises(ValueError, match=r"key 'actuator.gear_ratio': bad value 'fast'"):
        params_from_record({"actuator.gear_ratio": "fast"}, "actuator", type(trial.actuator))


def test_jointstate_with_fewer_values_than_joints_names_topic_field_and_joint(tmp_path, trial):
    # Two joints but one position per message: the load joint's position does not exist. It
    # failed as "cannot read (IndexError: index 1 is out of bounds ...)", naming no signal.
    from mcap_ros2.writer import Writer as StockWriter

    from iso15066_report.io.recordings.cdr import JOINT_STATE, MSGDEFS, WRENCH_STAMPED

    path = tmp_path / "short.mcap"
    with path.open("wb") as stream:
        writer = StockWriter(stream)
        joint = writer.register_msgdef(JOINT_STATE, MSGDEFS[JOINT_STATE])
        wrench = writer.register_msgdef(WRENCH_STAMPED, MSGDEFS[WRENCH_STAMPED])
        for k in range(50):
            header = {"stamp": {"sec": 1, "nanosec": k * 1_000_000}, "frame_id": ""}
            message = {"header": header, "name": ["motor", "load"], "position": [0.1 * k],
                       "velocity": [], "effort": [0.01, 1.0]}
            writer.write_message("/joint_states", joint, message, 10**9 + k * 1_000_000)
            wrench_msg = {"header": header, "wrench": {"force": {"x": 0.0, "y": 0.0, "z": 1.0},
                                                       "torque": {"x": 0.0, "y": 0.0, "z": 0.0}}}
            writer.write_message("/force", wrench, wrench_msg, 10**9 + k * 1_000_000)
        writer.finish()
    config = CampaignConfig(trials={"short.mcap": TrialEntry.from_meta(trial.meta)})
    with pytest.raises(LogFormatError, match=r"short\.mcap: topic '/joint_states' has 1 position "
                       r"values per message for 2 joints \(motor, load\): none for joint 'load'"):
        read_trial(path, config, align=False)


@pytest.mark.parametrize("index, change, message", [
    (CHUNK + 7, "duplicate", r"timestamps are duplicated at index 65543 \(t = 65\.542000 s after 65\.542000 s\)"),
    (2 * CHUNK, "back", r"timestamps are non-monotonic at index 131072 \(t = 131\.070500 s after 131\.071000 s\)"),
    (3 * CHUNK - 1, "gap", r"sample period drifts: 2 ms at index 196607 \(t = 196\.608000 s\) against the median 1 ms"),
])
def test_clock_checks_name_the_first_bad_sample_beyond_the_first_chunks(index, change, message):
    # A long record (200,000 samples, 1 kHz): the first bad sample is named with its index
    # and time; the same fault again 10 samples before the end never wins. The faults sit far
    # into the record (the checks once ran in chunks of 65,536 samples; these were their
    # boundaries).
    t = np.arange(200_000) * 1e-3
    for i in (index, t.size - 10):
        if change == "duplicate":
            t[i] = t[i - 1]
        elif change == "back":
            t[i] = t[i - 1] - 0.0005
        else:
            t[i:] += 0.001
    with pytest.raises(LogFormatError, match=message):
        check_times("x.mcap", "control clock 't'", t, ValidationSettings())


def test_force_noise_partitioning_in_place_equals_the_mad_of_the_differences():
    # sigma = 1.4826 MAD(diff(force)) / sqrt(2), the medians now partition one array in place.
    rng = np.random.default_rng(4)
    for n in (10, 11, 1001, 150_000):
        force = np.cumsum(rng.normal(size=n)) + rng.standard_t(3, size=n)
        before = force.copy()
        steps = np.diff(force)
        expected = float(1.4826 * np.median(np.abs(steps - np.median(steps))) / np.sqrt(2.0))
        assert force_noise(force) == expected
        assert np.array_equal(force, before)
