"""The minimal validation example of docs/validate-an-application.md (and of the README), run
end to end as a new user would: three rosbag2 bag folders written by ``rosbags``' own Writer
(tests/bag_writer.py) from the sample's chest trials at 2450 rpm, their pressure maps beside
them, the page's ten-line campaign.toml, the page's command. Then the metrics.json snippet of
docs/metrics-json.md reads the report it wrote."""

from __future__ import annotations

import contextlib
import io
import shlex
import shutil
from pathlib import Path

import pytest


from bag_writer import write_bag  # noqa: E402
from doc_blocks import DOCS, blocks  # noqa: E402

from iso15066_report.cli import main  # noqa: E402
from iso15066_report.io import load_campaign_config, read_trial  # noqa: E402
from iso15066_report.assessment.record import Analysis  # noqa: E402

SAMPLE = Path(__file__).resolve().parents[2] / "sample_logs"
from validation_example_page import PAGE, example_command, example_toml  # noqa: E402


@pytest.fixture(scope="module")
def validation_run(tmp_path_factory) -> dict:
    """The example's folder built and its command run once (in a fresh working folder)."""
    work = tmp_path_factory.mktemp("new_user")
    args = example_command()
    folder = work / args[1]
    folder.mkdir()
    (folder / "campaign.toml").write_text(example_toml(), encoding="utf-8")
    config = load_campaign_config(folder / "campaign.toml")
    sample = load_campaign_config(SAMPLE / "campaign.toml")
    for name, entry in config.trials.items():
        # the recording of the sample's chest repetition of the same number, as a bag folder
        stem = f"chest_{entry.speed_rpm:05.0f}rpm_r{entry.repetition}"
        trial = read_trial(SAMPLE / f"{stem}.mcap", sample, align=False)
        write_bag(folder / name, trial, storage="mcap",
                  origin_ns=sample.trials[f"{stem}.mcap"].start_time_ns)
        shutil.copy(SAMPLE / f"{stem}.pressure.csv", folder / f"{name}.pressure.csv")
    with contextlib.chdir(work):
        code = main(args)
    out = work / args[args.index("-o") + 1]
    return {"work": work, "code": code, "out": out,
            "metrics": Analysis.from_json((out / "metrics.json").read_text(encoding="utf-8"))}


def test_the_example_is_ten_lines_of_three_bag_folders() -> None:
    lines = example_toml().strip().splitlines()
    assert len(lines) <= 10
    config = load_campaign_config_text(example_toml())
    assert sorted(config.trials) == ["chest_r1", "chest_r2", "chest_r3"]
    assert {e.speed_rpm for e in config.trials.values()} == {2450.0}
    assert config.application is not None and config.application.operating_speed_rpm == 2450.0


def load_campaign_config_text(text: str):
    from iso15066_report.io.campaign.campaign import campaign_config_from_dict
    import tomllib

    return campaign_config_from_dict(tomllib.loads(text))


def test_the_example_passes_as_the_page_says(validation_run: dict) -> None:
    # Three repetitions at the operating speed, peaks about 215 N + U 5 N against the chest's
    # 280 N transient limit (ISO/TS 15066 Table A.2: 2 x 140 N), pressure maps within the
    # sternum's limits: PASS, exit 0, with no blocker.
    analysis = validation_run["metrics"]
    assert validation_run["code"] == 0
    assert analysis.overall.verdict == "PASS" and analysis.overall.blockers == ()
    assert [t.source_file for t in analysis.trials] == ["chest_r1", "chest_r2", "chest_r3"]
    chest = analysis.region("chest")
    assert chest.verdict == "PASS" and chest.pressure_verdict == "PASS"
    assert all(t.peak_force + 5.0 <= 280.0 for t in analysis.trials)
    # the files the page says the report folder gets
    for name in ("report.pdf", "report.html", "metrics.json"):
        assert (validation_run["out"] / name).is_file(), name


def test_the_metrics_json_snippet_reads_that_report(validation_run: dict) -> None:
    (code,) = [b for b in blocks(DOCS / "metrics-json.md", "python") if "from_json" in b]
    report = validation_run["work"] / "report"
    shutil.copytree(validation_run["out"], report)
    out = io.StringIO()
    with contextlib.chdir(validation_run["work"]), contextlib.redirect_stdout(out):
        exec(compile(code, "metrics-json.md", "exec"), {})  # noqa: S102 - our own docs
    # the verdict and the maximum (a validation without a sweep has no fitted speed), and no
    # blocker line after them
    analysis = validation_run["metrics"]
    assert out.getvalue().splitlines() == [
        f"PASS {analysis.overall.motor_speed_rpm}"]
