"""The command line: ``analyze`` on a campaign with bad files, exit codes, output handling,
``bandwidth``, ``--help``/``--version``.

The campaign is made once per module by the virtual twin (3 abdomen trials at 2000, 4000 and
6000 rpm), plus a truncated copy of one file, a trial whose metadata names an unknown body
region, and ``<script>`` in a trial id and in ``campaign.toml``. Reports are HTML only here
(the PDF is tested in test_report_render.py and test_report_golden.py), to keep this module fast.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
from pathlib import Path
from typing import Sequence

import pytest

from iso15066_report import __version__
from iso15066_report.core.actuator.model import ActuatorParams
from iso15066_report.assessment.record import Analysis, Blocker
from iso15066_report.assessment.verdicts.overall import overall_verdict
from iso15066_report.cli import main
from iso15066_report.errors import ReportError
from iso15066_report.io.recordings.writer import write_trial
from iso15066_report.report.terminal import exit_code
from iso15066_report.twin.scenario import TwinScenario
from iso15066_report.twin.trial import simulate_trial

SCRIPT_ID = "abd<script>alert(1)</script>"
SCRIPT_OPERATOR = "<script>alert(2)</script>"
OUTPUTS = ("metrics.json", "impacts.csv", "regions.csv", "plan.csv", "report.html",
           "engineering.html", "manifest.json")


@pytest.fixture(scope="module")
def campaign(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("campaign")
    for seed, speed in enumerate((2000.0, 4000.0, 6000.0), start=1):
        trial = simulate_trial(TwinScenario(body_region="abdomen", speed_rpm=speed, repetition=1,
                                            online_observer="hosm", seed=seed))
        if speed == 4000.0:
            trial = trial.replace(meta=dataclasses.replace(trial.meta, trial_id=SCRIPT_ID))
        write_trial(trial, folder, f"abdomen_{speed:.0f}")
    other = simulate_trial(TwinScenario(body_region="chest", speed_rpm=3000.0, repetition=1,
                                        online_observer="hosm", seed=9))
    write_trial(other.replace(meta=dataclasses.replace(other.meta, body_region="elbw")),
                folder, "unknown_region")
    data = (folder / "abdomen_2000.mcap").read_bytes()
    (folder / "corrupt.mcap").write_bytes(data[: len(data) // 2])
    (folder / "campaign.toml").write_text(
        f'[campaign]\nid = "XSS-1"\ndevice = "rig"\noperator = "{SCRIPT_OPERATOR}"\n'
        "[observer]\nhosm_gain = 60.0\n", encoding="utf-8")
    return folder


@pytest.fixture(scope="module")
def first_run(campaign: Path, tmp_path_factory: pytest.TempPathFactory
              ) -> tuple[int, Path, list[str], dict[str, bytes]]:
    out = tmp_path_factory.mktemp("runs") / "out"
    argv = ["analyze", str(campaign), "-o", str(out), "--format", "html", "--force"]
    import contextlib
    import io

    stderr = io.StringIO()
    with contextlib.redirect_stderr(stderr):
        code = main(argv)
    return code, out, stderr.getvalue().splitlines(), {n: (out / n).read_bytes() for n in OUTPUTS}


def test_bad_files_are_rejected_but_the_report_is_written_with_exit_code_2(
        first_run: tuple[int, Path, list[str], dict[str, bytes]]) -> None:
    code, out, stderr, files = first_run
    assert code == 2  # an input was rejected
    assert sorted(p.name for p in out.iterdir()) == sorted(OUTPUTS)  # no PDF: --format html
    # Each rejected file is one line on stderr naming it and the reason.
    rejected = [line for line in stderr if line.startswith("iso15066-report: rejected ")]
    assert len(rejected) == 2
    assert rejected[0].startswith("iso15066-report: rejected corrupt.mcap: ")
    assert "truncated MCAP" in rejected[0]  # cut in half: a truncation, not corruption
    assert rejected[1].startswith("iso15066-report: rejected unknown_region.mcap: ")
    assert "unknown body region 'elbw'" in rejected[1]
    # The file is named once, not "rejected corrupt.mcap: corrupt.mcap: ...".
    assert rejected[0].count("corrupt.mcap") == 1, rejected[0]
    assert rejected[1].count("unknown_region.mcap") == 1, rejected[1]
    metrics = json.loads(files["metrics.json"])
    assert [r["path"] for r in metrics["rejected"]] == ["corrupt.mcap", "unknown_region.mcap"]
    # The three good trials are still analysed.
    assert [t["speed_rpm"] for t in metrics["trials"]] == [2000.0, 4000.0, 6000.0]
    html = files["report.html"].decode("utf-8")
    assert "corrupt.mcap" in html and "unknown_region.mcap" in html
    assert "unknown body region &#39;elbw&#39;" in html


def test_script_text_from_logs_and_campaign_is_escaped(
        first_run: tuple[int, Path, list[str], dict[str, bytes]]) -> None:
    html = first_run[3]["report.html"].decode("utf-8")
    assert "<script" not in html.lower()
    assert "abd&lt;script&gt;alert(1)&lt;/script&gt;" in html  # trial id from MCAP metadata
    assert "&lt;script&gt;alert(2)&lt;/script&gt;" in html  # operator from campaign.toml
    # The CSV keeps the text as it is (a CSV is data, not markup) and quotes nothing away.
    assert SCRIPT_ID in first_run[3]["impacts.csv"].decode("utf-8")


def test_same_inputs_give_byte_identical_outputs(
        campaign: Path, first_run: tuple[int, Path, list[str], dict[str, bytes]]) -> None:
    _, out, _, files = first_run
    argv = ["analyze", str(campaign), "-o", str(out), "--format", "html", "--force"]
    assert main(argv) == 2
    for name in OUTPUTS:
        assert (out / name).read_bytes() == files[name], name
    # No staging folder is left beside the output.
    assert [p.name for p in out.parent.iterdir()] == ["out"]


def test_observer_gains_and_alpha_override_the_campaign(
        campaign: Path, first_run: tuple[int, Path, list[str], dict[str, bytes]],
        tmp_path: Path) -> None:
    out = tmp_path / "gains"
    argv = ["analyze", str(campaign), "-o", str(out), "--format", "html", "--quiet",
            "--observer-l1", "12", "--alpha", "0.05"]
    assert main(argv) == 2
    analysis = Analysis.from_json((out / "metrics.json").read_text(encoding="utf-8"))
    observer = analysis.parameters.observer
    assert observer.luenberger_l1 == 12.0  # the option
    assert observer.hosm_gain == 60.0  # the campaign's value, not the default 50
    assert analysis.parameters.settings.alpha == 0.05
    assert analysis.command[-4:] == ("--observer-l1", "12", "--alpha", "0.05")
    # A 95 % prediction band is wider than the 90 % one: its conservative speed is lower.
    before = Analysis.from_json(first_run[3]["metrics.json"].decode("utf-8"))
    wide, narrow = analysis.region("abdomen"), before.region("abdomen")
    if wide.conservative_speed.is_number and narrow.conservative_speed.is_number:
        assert wide.conservative_speed.speed_rpm < narrow.conservative_speed.speed_rpm


def test_non_empty_output_folder_is_refused_without_force(
        campaign: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "taken"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    assert main(["analyze", str(campaign), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not empty" in err[0] and "--force" in err[0]
    assert [p.name for p in out.iterdir()] == ["notes.txt"]


def test_failed_run_leaves_no_half_report(campaign: Path, tmp_path: Path,
                                          monkeypatch: pytest.MonkeyPatch,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    from iso15066_report.report import outputs

    def broken(analysis: Analysis, folder: Path, formats: object, *reports: object
               ) -> list[Path]:
        (folder / "report.html").write_text("half")
        raise RuntimeError("renderer crashed")

    monkeypatch.setattr(outputs, "render_reports", broken)
    out = tmp_path / "out"
    assert main(["analyze", str(campaign), "-o", str(out), "--quiet"]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1] == ("iso15066-report: internal error: RuntimeError: renderer crashed "
                       "(rerun with --debug for the traceback)")
    assert list(tmp_path.iterdir()) == []  # neither out/ nor a staging folder


def test_errors_are_one_line_and_debug_shows_the_exception(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    missing = tmp_path / "nope"
    assert main(["analyze", str(missing), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err == f"iso15066-report: error: {missing}: not a folder (expected a campaign folder)\n"
    with pytest.raises(ReportError, match="not a folder"):
        main(["--debug", "analyze", str(missing), "-o", str(tmp_path / "o")])
    # Usage errors are exit code 2 as well (argparse's own message).
    assert main(["analyze", str(tmp_path), "-o", "x", "--format", "docx"]) == 2
    assert "invalid format list 'docx'" in capsys.readouterr().err
    assert main(["analyze", str(tmp_path), "-o", "x", "--jobs", "0"]) == 2


def _judged(analysis: Analysis, verdicts: Sequence[str],
            blockers: Sequence[Blocker] = ()) -> Analysis:
    """``analysis`` with these region verdicts and blockers, its overall verdict rederived the
    way the pipeline derives it (``overall.overall_verdict``)."""
    regions = tuple(dataclasses.replace(r, verdict=v) for r, v in zip(analysis.regions, verdicts))
    overall = dataclasses.replace(analysis.overall, blockers=tuple(blockers),
                                  verdict=overall_verdict([r.verdict for r in regions], blockers))
    return dataclasses.replace(analysis, regions=regions, overall=overall)


def test_exit_code_follows_the_overall_verdict_and_rejected_input_wins(
        first_run: tuple[int, Path, list[str], dict[str, bytes]]) -> None:
    analysis = Analysis.from_json(first_run[3]["metrics.json"].decode("utf-8"))
    n = len(analysis.regions)
    assert n >= 1
    clean = dataclasses.replace(analysis, rejected=())
    assert exit_code(_judged(clean, ["FAIL"] * n)) == 1
    assert exit_code(_judged(clean, ["PASS"] * n)) == 0
    # The run itself had a rejected file: exit 2, and its overall verdict is not PASS.
    assert analysis.rejected and exit_code(analysis) == 2
    assert analysis.overall.verdict != "PASS"
    assert any(b.kind == "rejected_input" for b in analysis.overall.blockers)
    assert exit_code(_judged(clean, ["PASS"] * n, [Blocker("missing_trial")])) == 2
    assert exit_code(_judged(clean, ["FAIL"] * n, [Blocker("rejected_input")])) == 2
    # Nothing fails but a check is missing: INCOMPLETE, 4; only the operating speed: 5.
    assert exit_code(_judged(clean, ["PASS"] * n, [Blocker("pressure_not_assessed")])) == 4
    assert exit_code(_judged(clean, ["PASS"] * n, [Blocker("no_operating_speed")])) == 5
    assert exit_code(_judged(clean, ["FAIL"] * n, [Blocker("no_operating_speed")])) == 1
    assert exit_code(dataclasses.replace(clean, regions=())) == 2  # nothing assessed
    # Regions with trials but no impact anywhere: NOT ASSESSED is never a pass (exit 0).
    assert exit_code(_judged(clean, ["NOT ASSESSED"] * n)) == 2
    two = dataclasses.replace(clean, regions=clean.regions[:1] * 2)  # an assessed and an unassessed
    assert exit_code(_judged(two, ["PASS", "NOT ASSESSED"])) == 0


def test_help_shows_examples_and_version_is_printed(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"iso15066-report {__version__}"
    for command in ("analyze", "bandwidth"):
        assert main([command, "--help"]) == 0
        text = capsys.readouterr().out
        assert "examples:" in text and f"iso15066-report {command} " in text
    assert main(["analyze", "--help"]) == 0
    text = capsys.readouterr().out
    for code, meaning in (("0", "PASS"), ("1", "FAIL"), ("2", "rejected"), ("3", "internal"),
                          ("4", "INCOMPLETE"), ("5", "CHARACTERISED")):
        assert re.search(rf"^  {code}  .*{meaning}", text, re.MULTILINE), (code, meaning)


def test_bandwidth_prints_eq15_for_the_table2_actuator(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    plot = tmp_path / "figure3.svg"
    assert main(["bandwidth", "--plot", str(plot)]) == 0
    out = capsys.readouterr().out
    # Eq. 15 by hand: w^2 = (1 + sqrt 2) K_s (1/J_L + 1/(i^2 J_M)), with i^2 J_M = J_hat - J_L.
    a = ActuatorParams()
    expected = math.sqrt((1 + math.sqrt(2)) * a.gearbox_stiffness
                         * (1 / a.load_inertia + 1 / (a.reflected_inertia - a.load_inertia)))
    printed = float(re.search(r"backward drive B\(s\), Eq\. 12b/15: ([\d.]+) rad/s", out)[1])
    assert printed == pytest.approx(expected, abs=0.05)  # printed with one decimal
    # Figure 3 table: one row per default gear ratio; the chart is an SVG document.
    rows = [line.split()[0] for line in out.splitlines() if re.match(r"\s*\d+\s+\d", line)]
    assert rows == ["10", "30", "100", "222", "300", "1000"]
    assert plot.read_text(encoding="utf-8").startswith("<svg")


def test_empty_folder_is_an_error_and_writes_nothing(tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    logs = tmp_path / "logs"
    logs.mkdir()
    out = tmp_path / "out"
    assert main(["analyze", str(logs), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"iso15066-report: error: {logs}: no trial files found")
    assert err.count("\n") == 1 and not out.exists()
    assert main(["analyze", str(logs), "-o", str(logs)]) == 2  # never write into the campaign
    assert "must not be the campaign folder" in capsys.readouterr().err


def test_campaign_with_only_bad_files_still_reports_not_assessed(
        campaign: Path, tmp_path: Path) -> None:
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / "corrupt.mcap").write_bytes((campaign / "corrupt.mcap").read_bytes())
    out = tmp_path / "out"
    assert main(["analyze", str(logs), "-o", str(out), "--format", "html", "--quiet"]) == 2
    metrics = json.loads((out / "metrics.json").read_text(encoding="utf-8"))
    assert metrics["overall"]["verdict"] == "NOT ASSESSED" and metrics["regions"] == []
    # The certificate says so on page 1; the engineering report's summary lists every region.
    certificate = (out / "report.html").read_text(encoding="utf-8")
    assert "No contact point was assessed." in certificate and "corrupt.mcap" in certificate
    assert 'verdict-pass">PASS' not in certificate
    html = (out / "engineering.html").read_text(encoding="utf-8")
    assert "No body region was assessed" in html and "corrupt.mcap" in html
    # All 12 ISO regions appear in the summary as NOT ASSESSED, none as PASS.
    assert html.count('verdict-na">NOT ASSESSED') >= 12 and 'verdict-pass">PASS' not in html


def test_bandwidth_gear_ratio_option_keeps_the_motor(capsys: pytest.CaptureFixture[str]) -> None:
    # Same motor and load, i = 100: Eq. 15 with J_M = (J_hat - J_L) / 222^2 unchanged.
    assert main(["bandwidth", "--gear-ratio", "100"]) == 0
    out = capsys.readouterr().out
    a = ActuatorParams()
    j_m = (a.reflected_inertia - a.load_inertia) / 222.0**2
    expected = math.sqrt((1 + math.sqrt(2)) * a.gearbox_stiffness
                         * (1 / a.load_inertia + 1 / (100.0**2 * j_m)))
    printed = float(re.search(r"backward drive B\(s\), Eq\. 12b/15: ([\d.]+) rad/s", out)[1])
    assert printed == pytest.approx(expected, abs=0.05)
    assert main(["bandwidth", "--gear-ratio", "0.5"]) == 2  # i < 1 is refused
    assert "--gear-ratio must be at least 1" in capsys.readouterr().err


def test_summary_names_assessed_regions_without_a_bound(
        first_run: tuple[int, Path, list[str], dict[str, bytes]]) -> None:
    """A region with no permissible speed makes the maximum not determined (issue 9): the
    terminal says so and names the region, as the title page does, never a blank or a number."""
    from iso15066_report.report.terminal import summary_table

    analysis = Analysis.from_json(first_run[3]["metrics.json"].decode("utf-8"))
    unbounded = dataclasses.replace(analysis, overall=dataclasses.replace(
        analysis.overall, regions_without_bound=("abdomen",), motor_speed_rpm=None,
        load_speed_rpm=None, contact_speed=None, limiting_region=None,
        status="not determined"))
    line = next(x for x in summary_table(unbounded).splitlines()
                if x.startswith("Maximum permissible speed"))
    assert line.startswith("Maximum permissible speed: not determined: no permissible speed "
                           "for Abdomen")


def test_summary_names_the_trials_not_assessed(
        first_run: tuple[int, Path, list[str], dict[str, bytes]]) -> None:
    """A NOT ASSESSED trial is not part of any region's PASS: the terminal names it."""
    from iso15066_report.report.terminal import summary_table

    analysis = Analysis.from_json(first_run[3]["metrics.json"].decode("utf-8"))
    assert "Trials not assessed" not in summary_table(analysis)
    first = analysis.trials[0]
    one = dataclasses.replace(analysis, trials=(
        dataclasses.replace(first, verdict="NOT ASSESSED"), *analysis.trials[1:]))
    assert (f"Trials not assessed: 1 ({first.trial_id}); the reasons are in the report"
            in summary_table(one).splitlines())
