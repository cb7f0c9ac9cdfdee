"""Issue 27 (points 7, 10, 12-18): the files a campaign reads are bounded, regular, inside it,
and never echoed; the fleet hashes all of them and keeps its own file names.

Each test builds its campaign in ``tmp_path`` from the committed sample files (three chest
trials of ``sample_logs`` at 2450 rpm, or CSV pairs of ``tests/csv_campaign``). A case that
could exhaust memory runs under an address-space cap (:func:`memory_cap`), one that could
hang under an alarm (:func:`deadline`), so a regression fails the test instead of taking the
machine.
"""

from __future__ import annotations

import contextlib
import os
import resource
import shutil
import signal
import tomllib
from pathlib import Path

import pytest
import tomli_w


from campaign_fuzz import copy_trial, sample_config  # noqa: E402
from campaign_subset import subset_campaign  # noqa: E402

from iso15066_report.assessment.campaign.pipeline import analyze  # noqa: E402
from iso15066_report.cli import main  # noqa: E402
from iso15066_report.errors import CampaignConfigError  # noqa: E402
from iso15066_report.io import load_campaign_config  # noqa: E402
from iso15066_report.io.campaign.campaign import campaign_config_from_dict  # noqa: E402
from iso15066_report.core.standard.limits import LimitsFileError  # noqa: E402
from iso15066_report.core.standard.limits_file import load_limits  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
SAMPLE = REPO / "sample_logs"
LIMITS = REPO / "iso15066_report" / "core" / "standard" / "data" / "iso_ts_15066_2016.toml"
CHEST = [f"chest_02450rpm_r{k}" for k in (1, 2, 3)]
SECRET = "SECRET-TOKEN-27-do-not-echo"


@contextlib.contextmanager
def memory_cap(extra_bytes: int = 1536 * 2**20):
    """The process's address space capped at what it maps now plus ``extra_bytes``: a reader
    that allocates gigabytes from a small file raises MemoryError instead of swapping."""
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    with open("/proc/self/status", encoding="ascii") as status:
        mapped = next(int(line.split()[1]) * 1024 for line in status if line.startswith("VmSize"))
    resource.setrlimit(resource.RLIMIT_AS, (mapped + extra_bytes, hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


@contextlib.contextmanager
def deadline(seconds: int = 20):
    """A ``TimeoutError`` after ``seconds`` (SIGALRM interrupts a blocking open of a FIFO)."""
    def expire(signum, frame):  # noqa: ARG001
        raise TimeoutError(f"still reading after {seconds} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def chest_campaign(folder: Path) -> Path:
    """Three passing chest trials of sample_logs (peaks below the 140 N limit)."""
    return subset_campaign(SAMPLE, folder, CHEST)


def _edit_toml(path: Path, change) -> None:
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    change(data)
    path.write_text(tomli_w.dumps(data), encoding="utf-8")


def _rejection(analysis, stem: str) -> str:
    return next(r.reason for r in analysis.rejected if r.path.startswith(stem))


def _deep(levels: int = 500) -> str:
    return "[" * levels + "]" * levels


# --------------------------------------------------------------------------- point 1

@pytest.mark.parametrize("comment", [
    "#   iso15066-report simulate x --help",  # argparse's SystemExit(0): exit 0, no report
    "#   iso15066-report simulate x --application 'unclosed",  # shlex ValueError: exit 3
    "#   iso15066-report simulate x --points chest:2450:1000000000",  # 23.5 GB
    "#   iso15066-report simulate x --no-such-option",  # argparse usage text, exit 2
])
def test_a_campaign_toml_comment_is_never_parsed_as_a_command(tmp_path, capsys, comment):
    folder = subset_campaign(SAMPLE, tmp_path / "c", CHEST + [f"chest_04550rpm_r{k}"
                                                             for k in (1, 2, 3)])
    toml = folder / "campaign.toml"
    text = toml.read_text(encoding="utf-8")
    assert "[simulation]" in text  # the twin's settings, as data
    clean_code = main(["analyze", str(folder), "-o", str(tmp_path / "clean"), "--format", "html"])
    toml.write_text("# Simulated campaign: regenerate it byte for byte with\n" + comment + "\n"
                    + text, encoding="utf-8")
    capsys.readouterr()
    with memory_cap(), deadline(120):
        code = main(["analyze", str(folder), "-o", str(tmp_path / "out"), "--format", "html"])
        assert code == clean_code != 0  # the campaign's own verdict: a chest trial fails
        assert (tmp_path / "out" / "report.html").is_file()
        assert main(["plan", str(folder), "--csv", str(tmp_path / "plan.csv")]) == 0
    printed = capsys.readouterr().out
    command = next(line.strip() for line in printed.splitlines()
                   if line.strip().startswith("iso15066-report simulate"))
    # From [simulation] and the trials, not from the comment: the sample's seed and start.
    assert "--seed 15066 --start-angle 210" in command and "1000000000" not in command
    assert "--help" not in command and "unclosed" not in command


# --------------------------------------------------------------------------- point 7

def test_a_force_csv_with_a_duplicate_column_name_is_rejected_naming_file_and_column(tmp_path):
    # `t,force,force`: pandas would read the first as `force` and rename the second
    # `force.1`; which one the device meant cannot be known, so the file is refused.
    folder = tmp_path / "dup"
    folder.mkdir()
    name = copy_trial(folder, "abdomen_02000rpm_r1.csv", sample_config())
    force = folder / name.replace(".csv", ".force.csv")
    lines = force.read_text(encoding="utf-8").splitlines()
    rows = [lines[0] + ",force"] + [f"{row},{float(row.split(',')[1]) * 0.8!r}"
                                    for row in lines[1:]]
    force.write_text("\n".join(rows) + "\n", encoding="utf-8")
    analysis = analyze(folder)
    assert not analysis.trials
    reason = _rejection(analysis, "abdomen_02000rpm_r1")
    assert "abdomen_02000rpm_r1.force.csv: column 3 repeats 'force' of column 2" in reason
    assert "duplicate column name" in reason


# --------------------------------------------------------------------------- point 10

def _lab_table(path: Path, chest_force_n: float) -> None:
    """The package's table under a lab's name, the chest's force limit set to a value."""
    data = tomllib.loads(LIMITS.read_text(encoding="utf-8"))
    data["edition"]["name"] = "ACME lab rule 27"
    for row in data["location"]:
        if row["region"] == "chest":
            row["quasi_static_force_N"] = chest_force_n
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(tomli_w.dumps(data), encoding="utf-8")


def test_fleet_reanalyses_a_campaign_whose_limits_table_in_a_subfolder_changed(tmp_path):
    from iso15066_report.fleet.runner import CampaignTask, run_campaign

    folder = chest_campaign(tmp_path / "c")
    _lab_table(folder / "lab" / "limits.toml", 140.0)  # the standard's chest value
    _edit_toml(folder / "campaign.toml", lambda d: d["analysis"].update(limits="lab/limits.toml"))
    task = CampaignTask(str(folder), str(tmp_path / "out"), "c", ("html",))
    first = run_campaign(task)
    assert first.status == "analysed", first.error
    assert run_campaign(task).status == "skipped"  # nothing changed
    # Stricter: 10 N for the chest, under every peak of the three trials: they now FAIL.
    _lab_table(folder / "lab" / "limits.toml", 10.0)
    again = run_campaign(task)
    assert again.status == "analysed" and again.exit_code == 1  # FAIL, not a stale result
    assert again.inputs_sha256 != first.inputs_sha256


def test_fleet_rechecks_a_limits_table_outside_the_campaign_when_it_changes(tmp_path):
    from iso15066_report.fleet.runner import CampaignTask, inputs_sha256, run_campaign

    folder = chest_campaign(tmp_path / "c")
    _lab_table(tmp_path / "shared" / "limits.toml", 140.0)
    _edit_toml(folder / "campaign.toml",
               lambda d: d["analysis"].update(limits="../shared/limits.toml"))
    task = CampaignTask(str(folder), str(tmp_path / "out"), "c", ("html",))
    outcome = run_campaign(task)
    # Outside the folder: refused (point 17), and the table is still part of the hash.
    assert outcome.status == "failed" and outcome.exit_code == 2
    assert "outside the campaign folder" in outcome.error
    before = inputs_sha256(folder, {})
    _lab_table(tmp_path / "shared" / "limits.toml", 10.0)
    assert inputs_sha256(folder, {}) != before


def test_a_fleet_written_inside_the_campaign_folder_is_no_input_of_it(tmp_path):
    from iso15066_report.fleet.runner import CampaignTask, run_campaign

    folder = chest_campaign(tmp_path / "c")
    task = CampaignTask(str(folder), str(folder / "fleet-out" / "c"), "c", ("html",))
    assert run_campaign(task).status == "analysed"
    (folder / "fleet-out" / "fleet.html").write_text("<p>summary</p>", encoding="utf-8")
    assert run_campaign(task).status == "skipped"  # its own reports and the summary: no input
    (folder / "notes").mkdir()
    (folder / "notes" / "extra.txt").write_text("a file below the campaign", encoding="utf-8")
    assert run_campaign(task).status == "analysed"  # any other file below it is


# --------------------------------------------------------------------------- point 11

def test_mcap_chunks_that_declare_or_inflate_beyond_the_cap_are_refused(tmp_path):
    from mcap_bombs import with_extra_chunk

    from iso15066_report.io.recordings.mcap_limits import MAX_CHUNK_BYTES

    folder = chest_campaign(tmp_path / "c")
    plain = tmp_path / "plain.mcap"
    (folder / "chest_02450rpm_r1.mcap").rename(plain)
    # An honest extra chunk (900 zero bytes: 100 empty records of an unknown opcode, which
    # a reader skips) keeps the trial readable: the cap does not refuse a normal chunk.
    with_extra_chunk(plain, folder / "chest_02450rpm_r1.mcap", actual=900)
    # zstd: declares 1000 bytes, inflates to 200 MiB (more than the 64 MiB cap).
    with_extra_chunk(plain, folder / "chest_02450rpm_r2.mcap", actual=200 * 2**20,
                     declared=1000)
    # lz4: declares 3 GiB (the bomb) around a small frame.
    with_extra_chunk(plain, folder / "chest_02450rpm_r3.mcap", compression="lz4",
                     actual=900, declared=3 * 2**30)
    assert (folder / "chest_02450rpm_r2.mcap").stat().st_size < 2**20  # a small file
    with memory_cap(1024 * 2**20):  # 1 GiB over what the process maps: the bomb is 3
        analysis = analyze(folder)
    assert [t.source_file for t in analysis.trials] == ["chest_02450rpm_r1.mcap"]
    assert MAX_CHUNK_BYTES == 64 * 2**20
    assert "chest_02450rpm_r2.mcap: chunk 1 inflates to more than 64 MiB" in _rejection(
        analysis, "chest_02450rpm_r2")
    assert "chest_02450rpm_r3.mcap: chunk 1 declares 3072.0 MiB uncompressed, more than the " \
           "64 MiB" in _rejection(analysis, "chest_02450rpm_r3")


def test_rosbag2_bags_with_a_bomb_a_fifo_or_a_storage_path_out_of_the_bag_are_refused(
        tmp_path):
    # rosbags inflates MCAP chunks and opens what metadata.yaml names without a bound: the
    # bag folder is checked first (io/recordings/bag_limits.py).
    from bag_writer import write_bag
    from mcap_bombs import with_extra_chunk

    from iso15066_report.io import read_trial

    folder = chest_campaign(tmp_path / "c")
    config = load_campaign_config(folder / "campaign.toml")
    for stem in CHEST:
        trial = read_trial(folder / f"{stem}.mcap", config, align=False)
        (folder / f"{stem}.mcap").unlink()
        write_bag(folder / stem, trial)
    bomb = next((folder / CHEST[0]).glob("*.mcap"))
    plain = tmp_path / "plain.mcap"
    bomb.rename(plain)
    with_extra_chunk(plain, bomb, actual=200 * 2**20, declared=1000)
    storage = next((folder / CHEST[1]).glob("*.mcap"))
    metadata = folder / CHEST[1] / "metadata.yaml"
    metadata.write_text(metadata.read_text(encoding="utf-8").replace(
        storage.name, f"../../{storage.name}"), encoding="utf-8")  # out of the bag
    shutil.copy(storage, tmp_path / storage.name)
    fifo = next((folder / CHEST[2]).glob("*.mcap"))
    fifo.unlink()
    os.mkfifo(fifo)
    with deadline(60), memory_cap():
        analysis = analyze(folder)
    assert not analysis.trials
    assert "chunk 1 inflates to more than 64 MiB" in _rejection(analysis, CHEST[0])
    assert "a storage file of the bag lies outside the bag folder" in _rejection(
        analysis, CHEST[1])
    assert "a storage file of the bag is a FIFO (named pipe)" in _rejection(analysis, CHEST[2])


# --------------------------------------------------------------------------- point 12

def test_dev_zero_and_fifos_are_refused_at_once_wherever_a_campaign_reads_a_file(tmp_path):
    folder = chest_campaign(tmp_path / "c")
    fifo = folder / "pipe.csv"
    os.mkfifo(fifo)
    (folder / "chest_02450rpm_r1.pressure.csv").unlink()
    (folder / "chest_02450rpm_r1.pressure.csv").symlink_to("/dev/zero")  # beside the trial
    (folder / "chest_02450rpm_r2.pressure.csv").unlink()
    os.mkfifo(folder / "chest_02450rpm_r2.pressure.csv")  # a FIFO beside the trial
    with deadline(60), memory_cap():
        analysis = analyze(folder)
        # A symlink to /dev/zero leaves the folder (point 17): refused before it is opened.
        assert "chest_02450rpm_r1.pressure.csv: the pressure map lies outside the campaign " \
               "folder" in _rejection(analysis, "chest_02450rpm_r1")
        assert "r2.pressure.csv: the pressure map is a FIFO (named pipe)" in _rejection(
            analysis, "chest_02450rpm_r2")
        assert [t.source_file for t in analysis.trials] == ["chest_02450rpm_r3.mcap"]
        with pytest.raises(LimitsFileError, match="/dev/zero: limits file is a device"):
            load_limits("/dev/zero")
        with pytest.raises(LimitsFileError, match="pipe.csv: limits file is a FIFO"):
            load_limits(fifo)
        os.mkfifo(tmp_path / "campaign.toml")
        with pytest.raises(CampaignConfigError, match="campaign file is a FIFO"):
            load_campaign_config(tmp_path / "campaign.toml")
        (folder / "campaign.toml").unlink()
        (folder / "campaign.toml").symlink_to("/dev/zero")
        with pytest.raises(CampaignConfigError, match="campaign file is a device"):
            load_campaign_config(folder / "campaign.toml")


def test_a_pressure_map_named_in_trials_that_is_a_fifo_is_rejected(tmp_path):
    folder = tmp_path / "csv"
    folder.mkdir()
    os.mkfifo(folder / "pipe.csv")
    copy_trial(folder, "abdomen_02000rpm_r1.csv", sample_config(), pressure_map="pipe.csv")
    with deadline(60):
        analysis = analyze(folder)
    assert "pipe.csv: the pressure map is a FIFO (named pipe); only a regular file is read" \
        in _rejection(analysis, "abdomen_02000rpm_r1")


def test_a_force_csv_that_is_a_fifo_or_dev_zero_is_rejected(tmp_path):
    folder = tmp_path / "csv"
    folder.mkdir()
    config = sample_config()
    for name, special in (("abdomen_02000rpm_r1.csv", "fifo"), ("abdomen_02000rpm_r2.csv", "zero")):
        copy_trial(folder, name, config)
        force = folder / name.replace(".csv", ".force.csv")
        force.unlink()
        if special == "fifo":
            os.mkfifo(force)
        else:
            force.symlink_to("/dev/zero")
    with deadline(60), memory_cap():
        analysis = analyze(folder)
    assert not analysis.trials
    assert "a FIFO (named pipe); only a regular file is read" in _rejection(
        analysis, "abdomen_02000rpm_r1")
    assert "is a device; only a regular file is read" in _rejection(analysis,
                                                                     "abdomen_02000rpm_r2")


# --------------------------------------------------------------------------- point 13

@pytest.mark.parametrize("cell_size", ["0.0008", "1e-6", "1e300", "60"])
def test_a_pressure_map_cell_size_outside_the_range_of_real_maps_is_rejected(tmp_path,
                                                                             cell_size):
    # 0.0008 mm made the 1 cm^2 window 12,500 cells a side (2 GB from a 5 KB file); 1e-6 and
    # 1e300 ended in MemoryError and OverflowError.
    folder = chest_campaign(tmp_path / "c")
    path = folder / "chest_02450rpm_r1.pressure.csv"
    text = path.read_text(encoding="utf-8").replace("cell_size_mm = 1;",
                                                    f"cell_size_mm = {cell_size};")
    path.write_text(text, encoding="utf-8")
    with memory_cap():
        analysis = analyze(folder)
    reason = _rejection(analysis, "chest_02450rpm_r1")
    assert f"cell_size_mm = {float(cell_size):g} is outside 0.05 to 50 mm" in reason
    assert len(analysis.trials) == 2


def test_a_pressure_map_with_more_cells_than_a_sensor_has_is_rejected_before_it_is_parsed(
        tmp_path):
    # 5 million cells on one line (10 MB): parsed into floats they took 160 MB; refused at
    # the count of its commas, under a cap that the floats alone would come near.
    folder = chest_campaign(tmp_path / "c")
    path = folder / "chest_02450rpm_r1.pressure.csv"
    path.write_text("# unit = N/cm^2; cell_size_mm = 1\n" + ",".join(["0"] * 5_000_000) + "\n",
                    encoding="utf-8")
    with memory_cap(512 * 2**20):
        reason = _rejection(analyze(folder), "chest_02450rpm_r1")
    assert "more than 4194304 cells (2048 x 2048)" in reason


# --------------------------------------------------------------------------- point 14

def test_deep_nesting_is_a_clean_error_in_campaign_toml_limits_and_simulate(tmp_path, capsys):
    folder = chest_campaign(tmp_path / "c")
    toml = folder / "campaign.toml"
    toml.write_text(toml.read_text(encoding="utf-8").replace(
        "[campaign]\n", f"[campaign]\nx = {_deep()}\n", 1), encoding="utf-8")
    with pytest.raises(CampaignConfigError, match="nested too deeply"):
        load_campaign_config(toml)
    assert main(["analyze", str(folder), "-o", str(tmp_path / "out"), "--format", "html"]) == 2
    assert "nested too deeply" in capsys.readouterr().err
    deep_limits = tmp_path / "limits.toml"
    deep_limits.write_text(LIMITS.read_text(encoding="utf-8").replace(
        "[edition]\n", f"[edition]\nx = {_deep()}\n", 1), encoding="utf-8")
    with pytest.raises(LimitsFileError, match="nested too deeply"):
        load_limits(deep_limits)
    assert main(["simulate", str(tmp_path / "twin"), "--campaign", str(toml), "--quiet"]) == 2
    assert "nested too deeply" in capsys.readouterr().err


def test_a_deeply_nested_campaign_fails_alone_in_a_fleet(tmp_path):
    from iso15066_report.fleet.runner import plan_tasks, run_campaign

    chest_campaign(tmp_path / "root" / "good")
    bad = chest_campaign(tmp_path / "root" / "bad")
    (bad / "campaign.toml").write_text(f"x = {_deep()}\n", encoding="utf-8")
    tasks, clashes = plan_tasks(tmp_path / "root", tmp_path / "out", formats=("html",),
                                alpha=None, force=False)
    assert not clashes and sorted(t.campaign_id for t in tasks) == ["bad", "twin-seed-15066"]
    outcomes = {t.campaign_id: run_campaign(t) for t in tasks}
    assert outcomes["bad"].status == "failed" and outcomes["bad"].exit_code == 2
    assert "nested too deeply" in outcomes["bad"].error
    assert outcomes["twin-seed-15066"].status == "analysed"


# --------------------------------------------------------------------------- point 15

@pytest.mark.parametrize("key", ["name", "serial", "calibration_date", "certificate"])
def test_device_text_fields_are_bounded_like_the_campaign_fields(tmp_path, key):
    folder = chest_campaign(tmp_path / "c")
    _edit_toml(folder / "campaign.toml", lambda d: d["device"].update({key: "x" * 10_000}))
    with pytest.raises(CampaignConfigError, match=rf"'device\.{key}': String should have at "
                                                  r"most 200 characters"):
        load_campaign_config(folder / "campaign.toml")


def test_a_device_pad_text_is_bounded_too(tmp_path):
    folder = chest_campaign(tmp_path / "c")
    _edit_toml(folder / "campaign.toml", lambda d: d["device"]["pad"].update(chest="p" * 10_000))
    with pytest.raises(CampaignConfigError, match=r"'device\.pad\.chest': String should have"):
        load_campaign_config(folder / "campaign.toml")


# --------------------------------------------------------------------------- point 16

def test_a_trials_table_is_bounded(tmp_path):
    data = tomllib.loads((SAMPLE / "campaign.toml").read_text(encoding="utf-8"))
    row = data["trials"]["chest_02450rpm_r1.mcap"]
    data["trials"] = {f"t{k}.mcap": row for k in range(10_001)}
    with pytest.raises(CampaignConfigError, match="10001 rows, more than the 10000"):
        campaign_config_from_dict(data, "campaign.toml")


def test_a_limits_table_without_the_sternum_row_is_refused(tmp_path):
    data = tomllib.loads(LIMITS.read_text(encoding="utf-8"))
    data["location"] = [row for row in data["location"] if row["name"] != "Sternum"]
    path = tmp_path / "limits.toml"
    path.write_text(tomli_w.dumps(data), encoding="utf-8")
    # The chest keeps its pectoral row, so the region itself is there; the sternum's 120
    # N/cm^2 (stricter than the pectoral muscle's 170) would silently be lost.
    with pytest.raises(LimitsFileError, match=r"no \[\[location\]\] row for location 8 "
                                              r"\(Sternum, Chest\)"):
        load_limits(path)


@pytest.mark.parametrize("words", [
    ["plan", "{c}", "--budget", "100000000"],  # searched for hours
    ["plan", "{c}", "--repetitions", "100000000"],
    ["tune", "{c}", "--folds", "1"],  # exit 3: no fold to fit on
    ["tune", "{c}", "--seed", "-1"],  # exit 3: numpy's seed must not be negative
    ["tune", "{c}", "--chatter-limit", "nan"],
])
def test_out_of_range_plan_and_tune_options_are_usage_errors(tmp_path, capsys, words):
    folder = chest_campaign(tmp_path / "c")
    with deadline(60):
        assert main([w.format(c=folder) for w in words]) == 2
    assert f"argument {words[2]}:" in capsys.readouterr().err


def test_tune_does_not_overwrite_a_previous_tuning_without_force(tmp_path, capsys):
    folder = chest_campaign(tmp_path / "c")
    out = tmp_path / "tune"
    out.mkdir()
    (out / "observer.toml").write_text("[observer]\nhosm_gain = 400.0\n", encoding="utf-8")
    assert main(["tune", str(folder), "-o", str(out)]) == 2
    assert "already holds observer.toml" in capsys.readouterr().err
    assert (out / "observer.toml").read_text(encoding="utf-8") == "[observer]\nhosm_gain = 400.0\n"


def test_a_log_time_past_2_to_the_63_ns_is_a_clear_rejection(tmp_path):
    from mcap.reader import make_reader
    from mcap.writer import Writer

    folder = chest_campaign(tmp_path / "c")
    path = folder / "chest_02450rpm_r1.mcap"
    copy = tmp_path / "copy.mcap"
    with path.open("rb") as source, copy.open("wb") as target:
        reader, writer = make_reader(source), Writer(target)
        writer.start(profile=reader.get_header().profile, library="test")
        summary = reader.get_summary()
        for schema in summary.schemas.values():
            writer.register_schema(schema.name, schema.encoding, schema.data)
        for channel in summary.channels.values():
            writer.register_channel(channel.topic, channel.message_encoding, channel.schema_id,
                                    channel.metadata)
        for record in reader.iter_metadata():
            writer.add_metadata(record.name, record.metadata)
        for k, (_, channel, message) in enumerate(reader.iter_messages(log_time_order=False)):
            log_time = 2**63 + 5 if k == 49 else message.log_time  # the 50th message
            writer.add_message(channel.id, log_time, message.data, message.publish_time,
                               message.sequence)
        writer.finish()
    copy.replace(path)
    for source in ("header", "log"):  # whichever clock the analysis uses
        _edit_toml(folder / "campaign.toml", lambda d: d["mapping"].update(time_source=source))
        analysis = analyze(folder)
        assert "chest_02450rpm_r1.mcap: message 50: log time at or after 2^63 ns" in \
            _rejection(analysis, "chest_02450rpm_r1")


# --------------------------------------------------------------------------- point 17

def test_pressure_maps_outside_the_campaign_are_refused_and_never_echoed(tmp_path):
    outside = tmp_path / "outside.csv"
    outside.write_text(f"{SECRET}:x:0:0\n", encoding="utf-8")
    folder = tmp_path / "csv"
    folder.mkdir()
    config = sample_config()
    names = ["abdomen_02000rpm_r1.csv", "abdomen_02000rpm_r2.csv", "abdomen_03000rpm_r1.csv"]
    copy_trial(folder, names[0], config)
    (folder / "abdomen_02000rpm_r1.pressure.csv").unlink(missing_ok=True)
    (folder / "abdomen_02000rpm_r1.pressure.csv").symlink_to(outside)  # a symlink out
    copy_trial(folder, names[1], config, pressure_map=str(outside))  # absolute
    copy_trial(folder, names[2], config, pressure_map="../outside.csv")  # up and out
    out = tmp_path / "out"
    code = main(["analyze", str(folder), "-o", str(out), "--format", "html"])
    assert code == 2  # no trial left
    analysis = analyze(folder)
    for name in names:
        reason = _rejection(analysis, name[:-4])
        assert "the pressure map lies outside the campaign folder" in reason
        assert SECRET not in reason
    for name in ("report.html", "metrics.json"):
        assert SECRET not in (out / name).read_text(encoding="utf-8")


def test_a_rejected_pressure_map_inside_the_folder_is_not_quoted(tmp_path, capsys):
    folder = chest_campaign(tmp_path / "c")
    path = folder / "chest_02450rpm_r1.pressure.csv"
    path.write_text(f"# unit = {SECRET}; cell_size_mm = 1\n{SECRET},1\n", encoding="utf-8")
    out = tmp_path / "out"
    main(["analyze", str(folder), "-o", str(out), "--format", "html"])
    reason = _rejection(analyze(folder), "chest_02450rpm_r1")
    assert "line 2: expected comma-separated pressures" in reason
    assert SECRET not in reason and SECRET not in capsys.readouterr().err
    for name in ("report.html", "metrics.json"):
        assert SECRET not in (out / name).read_text(encoding="utf-8")


def test_a_pressure_map_named_by_the_files_own_record_stays_inside_the_folder(tmp_path):
    import dataclasses

    from iso15066_report.io import read_trial, write_trial

    folder = chest_campaign(tmp_path / "c")
    config = load_campaign_config(folder / "campaign.toml")
    trial = read_trial(folder / "chest_02450rpm_r1.mcap", config, align=False)
    trial = dataclasses.replace(trial, meta=dataclasses.replace(trial.meta,
                                                                pressure_map="/etc/passwd"))
    (folder / "chest_02450rpm_r1.mcap").unlink()
    write_trial(trial, folder, "chest_02450rpm_r1", "ros2-mcap")
    reason = _rejection(analyze(folder), "chest_02450rpm_r1")
    assert "/etc/passwd: the pressure map lies outside the campaign folder" in reason
    assert "root:" not in reason


def test_an_analysis_limits_table_outside_the_folder_is_refused_unless_on_the_command_line(
        tmp_path, capsys):
    folder = chest_campaign(tmp_path / "c")
    _lab_table(tmp_path / "lab.toml", 140.0)
    _edit_toml(folder / "campaign.toml", lambda d: d["analysis"].update(limits="../lab.toml"))
    assert main(["analyze", str(folder), "-o", str(tmp_path / "o1"), "--format", "html"]) == 2
    assert "the limits table ([analysis] limits) lies outside the campaign folder" in \
        capsys.readouterr().err
    _edit_toml(folder / "campaign.toml", lambda d: d["analysis"].pop("limits"))
    # The same table given on the command line is the user's own choice: read.
    code = main(["analyze", str(folder), "-o", str(tmp_path / "o2"), "--format", "html",
                 "--limits", str(tmp_path / "lab.toml")])
    assert code in (0, 4, 5)  # not an input error


# --------------------------------------------------------------------------- point 18

def test_fleet_csv_escapes_formula_cells_and_keeps_numbers(tmp_path):
    from iso15066_report.fleet.summary import COLUMNS, write_csv

    row = {c: "" for c in COLUMNS}
    row.update(campaign_id="c", device='=HYPERLINK("http://x")', max_speed_rpm="-1.5",
               error="+cmd|' /C calc'!A0")
    write_csv([row], tmp_path / "fleet.csv")
    import csv

    got = next(csv.DictReader((tmp_path / "fleet.csv").open(encoding="utf-8")))
    assert got["device"] == "'=HYPERLINK(\"http://x\")"  # as impacts.csv writes it
    assert got["error"].startswith("'+cmd")
    assert got["max_speed_rpm"] == "-1.5"  # a number stays a number


@pytest.mark.parametrize("cid", ["fleet.html", "fleet.csv", "FLEET.HTML"])
def test_a_campaign_id_that_is_a_summary_file_name_is_refused(tmp_path, cid):
    from iso15066_report.fleet.runner import plan_tasks

    folder = chest_campaign(tmp_path / "root" / "c")
    _edit_toml(folder / "campaign.toml", lambda d: d["campaign"].update(id=cid))
    tasks, failed = plan_tasks(tmp_path / "root", tmp_path / "out", formats=("html",),
                               alpha=None, force=False)
    assert not tasks and len(failed) == 1 and failed[0].exit_code == 2
    assert "is the name of a file of the fleet summary" in failed[0].error
