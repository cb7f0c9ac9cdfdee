"""Issue 21: recordings as a rig writes them, rosbag2 bag folders (one trial each).

Every bag is written by ``rosbags``' own Writer (tests/bag_writer.py: typestore JointState and
WrenchStamped messages, MCAP or SQLITE3 storage), from the signals of the committed sample's
twin recordings, so each bag trial must give the numbers of the MCAP file it was made from
(the round trip: same samples, same stamps).
"""

from __future__ import annotations

import shutil
import tomllib
from pathlib import Path

import pytest
import tomli_w


from bag_writer import write_bag  # noqa: E402

from iso15066_report.assessment.campaign.pipeline import analyze  # noqa: E402
from iso15066_report.cli import main  # noqa: E402
from iso15066_report.io import load_campaign_config, read_trial  # noqa: E402
from iso15066_report.io.campaign.discover import discover_trial_files, skipped_files  # noqa: E402

SAMPLE = Path(__file__).resolve().parents[2] / "sample_logs"
EXTERNAL = Path("/work/shared/external/ros2-bags")
CONFIG = load_campaign_config(SAMPLE / "campaign.toml")
SAMPLE_TOML = tomllib.loads((SAMPLE / "campaign.toml").read_text(encoding="utf-8"))


def bag_campaign(folder: Path, stems: list[str], storage: str, *, motor: bool = True,
                 key=lambda stem, storage: stem, change=None) -> Path:
    """``folder`` with one bag per sample trial ``stem`` (and its pressure map beside it),
    the sample's campaign.toml with a ``[trials]`` row per bag keyed by ``key(stem)``."""
    folder.mkdir(parents=True)
    data = {k: v for k, v in SAMPLE_TOML.items() if k != "trials"}
    rows = {}
    for stem in stems:
        row = SAMPLE_TOML["trials"][f"{stem}.mcap"]
        trial = read_trial(SAMPLE / f"{stem}.mcap", CONFIG, align=False)
        write_bag(folder / stem, trial, storage=storage, motor=motor,
                  origin_ns=row["start_time_ns"])
        shutil.copy(SAMPLE / f"{stem}.pressure.csv", folder / f"{stem}.pressure.csv")
        rows[key(stem, storage)] = row
    data["trials"] = rows
    # The application names only the regions the bags test (issue 27 point 5: a region it
    # names without an assessed trial keeps the campaign from a PASS).
    tested = {row["body_region"] for row in rows.values()}
    if "regions" in data.get("application", {}):
        data["application"] = {**data["application"], "regions": {
            k: v for k, v in data["application"]["regions"].items() if k in tested}}
    if change is not None:
        change(data)
    (folder / "campaign.toml").write_text(tomli_w.dumps(data), encoding="utf-8")
    return folder


def stems(region: str, speeds: tuple[int, ...], reps=(1, 2, 3)) -> list[str]:
    return [f"{region}_{speed:05d}rpm_r{rep}" for speed in speeds for rep in reps]


@pytest.fixture(scope="module")
def sample_chest():
    """The chest trials of the sample read from its MCAP files (the reference)."""
    return {t.meta.trial_id: t for t in (read_trial(SAMPLE / f"{s}.mcap", CONFIG)
                                    for s in stems("chest", (2450,)))}


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_bag_folder_reads_back_the_recording_it_was_written_from(tmp_path, storage,
                                                                 sample_chest) -> None:
    folder = bag_campaign(tmp_path / "c", stems("chest", (2450,))[:1], storage)
    bag = folder / "chest_02450rpm_r1"
    suffix = ".mcap" if storage == "mcap" else ".db3"
    # rosbags names the storage file after the folder (ros2 bag record adds "_0")
    assert (bag / "metadata.yaml").is_file() and (bag / f"chest_02450rpm_r1{suffix}").is_file()
    assert discover_trial_files(folder) == [bag]  # the folder is the trial
    assert skipped_files(folder) == []  # its storage file is not a look-alike "in a subfolder"
    trial = read_trial(bag, load_campaign_config(folder / "campaign.toml"))
    reference = sample_chest["chest_02450rpm_r1"]
    # Same samples and stamps (integer ns from the same seconds): equal to the last bit.
    assert trial.force.tolist() == reference.force.tolist()
    assert trial.motor_torque.tolist() == reference.motor_torque.tolist()
    assert trial.t == pytest.approx(reference.t, abs=1e-9)
    assert trial.clock_offset == pytest.approx(reference.clock_offset, abs=1e-9)
    assert trial.meta.body_region == "chest" and trial.meta.speed_rpm == 2450.0
    assert trial.meta.source_file == "chest_02450rpm_r1"


def test_split_bag_is_one_trial_named_by_its_folder(tmp_path, sample_chest) -> None:
    folder = tmp_path / "c"
    folder.mkdir()
    row = SAMPLE_TOML["trials"]["chest_02450rpm_r1.mcap"]
    trial = read_trial(SAMPLE / "chest_02450rpm_r1.mcap", CONFIG, align=False)
    bag = write_bag(folder / "run7", trial, storage="mcap", origin_ns=row["start_time_ns"],
                    split_at=1.0)
    assert sorted(p.name for p in bag.iterdir()) == ["metadata.yaml", "run7.mcap",
                                                     "run7_1.mcap"]
    data = {k: v for k, v in SAMPLE_TOML.items() if k != "trials"}
    data["trials"] = {"run7": row}
    (folder / "campaign.toml").write_text(tomli_w.dumps(data), encoding="utf-8")
    analysis = analyze(folder)
    assert [t.source_file for t in analysis.trials] == ["run7"] and not analysis.rejected
    # both storage files were read: the force record is the whole recording's
    reference = sample_chest["chest_02450rpm_r1"]
    assert analysis.trials[0].peak_force == pytest.approx(float(reference.force.max()), abs=0.05)
    assert analysis.trials[0].trial_id == "chest_02450rpm_r1"


def test_trials_row_may_be_keyed_by_the_storage_files_relative_path(tmp_path) -> None:
    folder = bag_campaign(tmp_path / "c", stems("chest", (2450,))[:2], "sqlite3",
                          key=lambda stem, storage: f"{stem}/{stem}.db3")
    analysis = analyze(folder)
    assert [t.source_file for t in analysis.trials] == ["chest_02450rpm_r1",
                                                         "chest_02450rpm_r2"]
    assert analysis.missing_trials == () and not analysis.rejected
    assert [t.repetition for t in analysis.trials] == [1, 2]


def test_real_rosbag2_bags_without_robot_topics_are_refused_naming_their_topics(
        tmp_path) -> None:
    if not EXTERNAL.is_dir():
        pytest.skip("the real rosbag2 bags are not on this machine")
    folder = tmp_path / "c"
    folder.mkdir()
    for name in ("rosbag2-talker", "rosbag2-cdr_test"):
        shutil.copytree(EXTERNAL / name, folder / name)
    analysis = analyze(folder)
    reasons = {r.path: r.reason for r in analysis.rejected}
    assert set(reasons) == {"rosbag2-talker", "rosbag2-cdr_test"} and not analysis.trials
    assert ("missing topics '/joint_states', '/force' (topics in the file: /parameter_events, "
            "/rosout, /topic)") in reasons["rosbag2-talker"]
    assert "(topics in the file: /array_topic, /test_topic)" in reasons["rosbag2-cdr_test"]


def test_other_nested_folders_are_named_with_what_to_do(tmp_path) -> None:
    folder = bag_campaign(tmp_path / "c", stems("chest", (2450,))[:1], "mcap")
    (folder / "old").mkdir()
    shutil.copy(SAMPLE / "chest_02450rpm_r2.mcap", folder / "old" / "chest_02450rpm_r2.mcap")
    unclosed = folder / "chest_02450rpm_r3"
    unclosed.mkdir()
    (unclosed / "chest_02450rpm_r3_0.mcap").write_bytes(b"\x89MCAP0\r\n")
    reasons = {s.path: s.reason for s in skipped_files(folder)}
    assert "move the trial files into the campaign folder" in reasons["old/chest_02450rpm_r2.mcap"]
    assert "'ros2 bag reindex'" in reasons["chest_02450rpm_r3/chest_02450rpm_r3_0.mcap"]
    assert [p.name for p in discover_trial_files(folder)] == ["chest_02450rpm_r1"]


def test_speed_sweep_of_mcap_bag_folders_gives_its_verdict(tmp_path, capsys) -> None:
    """A chest speed sweep (2450, 3500, 4550 rpm x 3) of bag folders in MCAP storage, the
    operating speed 2450 rpm: the chest of the sample passes (peaks 209.8-215.6 N + U = 5 N
    under 280 N at 2450 rpm; permissible speed from the fit above 2450 rpm), so PASS, exit 0,
    the same permissible speed as the sample's MCAP files give."""
    folder = bag_campaign(tmp_path / "c", stems("chest", (2450, 3500, 4550)), "mcap")
    out = tmp_path / "out"
    assert main(["analyze", str(folder), "-o", str(out), "--format", "html", "--quiet"]) == 0
    analysis = analyze(folder)
    chest = analysis.region("chest")
    assert analysis.overall.verdict == "PASS" and chest.verdict == "PASS"
    assert len(analysis.trials) == 9 and not analysis.rejected
    reference = tmp_path / "ref"
    reference.mkdir()
    data = dict(SAMPLE_TOML)
    data["trials"] = {f"{s}.mcap": SAMPLE_TOML["trials"][f"{s}.mcap"]
                      for s in stems("chest", (2450, 3500, 4550))}
    for s in stems("chest", (2450, 3500, 4550)):
        for suffix in (".mcap", ".pressure.csv"):
            shutil.copy(SAMPLE / f"{s}{suffix}", reference / f"{s}{suffix}")
    (reference / "campaign.toml").write_text(tomli_w.dumps(data), encoding="utf-8")
    expected = analyze(reference).region("chest").permissible_speed.speed_rpm
    assert chest.permissible_speed.speed_rpm == pytest.approx(expected, rel=1e-9)


VALIDATION = stems("chest", (2450,)) + stems("abdomen", (4000,)) + stems("pelvis", (3850,))


@pytest.mark.parametrize("motor", [True, False], ids=["motor and force", "force only"])
def test_validation_campaign_of_sqlite3_bags_passes_each_contact_point(tmp_path, motor,
                                                                       capsys) -> None:
    """Chest, abdomen and pelvis, each 3 repetitions at its operating speed (2450, 4000 and
    3850 rpm; sample peaks 209.8-215.6 N of 280 N, 151.5-153.5 N of 220 N, 246.1-254.0 N of
    360 N, U = 5 N), bag folders in SQLITE3 storage; again with the force topic only. Every
    repetition passes: PASS, exit 0, each region a validation with its tolerance bound."""
    folder = bag_campaign(tmp_path / "c", VALIDATION, "sqlite3", motor=motor)
    out = tmp_path / "out"
    assert main(["analyze", str(folder), "-o", str(out), "--format", "html", "--quiet"]) == 0
    analysis = analyze(folder)
    assert analysis.overall.verdict == "PASS" and not analysis.rejected
    for key in ("chest", "abdomen", "pelvis"):
        region = analysis.region(key)
        assert region.campaign_kind == "validation" and region.verdict == "PASS"
        assert region.validation.repetitions == 3 and region.validation.bound is not None
        assert region.validation.margin > 0  # the bound is under L - U
    assert all(t.motor_signals is motor for t in analysis.trials)


def test_fleet_inputs_hash_covers_the_bags_files(tmp_path) -> None:
    """A fleet reruns a campaign whose bag changed (a stale verdict otherwise)."""
    from iso15066_report.fleet.runner import inputs_sha256

    folder = bag_campaign(tmp_path / "c", stems("chest", (2450,))[:1], "mcap")
    before = inputs_sha256(folder, {})
    storage = folder / "chest_02450rpm_r1" / "chest_02450rpm_r1.mcap"
    data = bytearray(storage.read_bytes())
    data[len(data) // 2] ^= 0x01  # one bit of the recording
    storage.write_bytes(bytes(data))
    assert inputs_sha256(folder, {}) != before
