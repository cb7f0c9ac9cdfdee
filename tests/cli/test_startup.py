"""Start-up: the analyze command imports only what its outputs need, and the console script
leaves with every byte written (issue 13)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from campaign_subset import subset_campaign  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
SAMPLE = REPO / "tests" / "csv_campaign"  # the CSV campaign (the twin, CSV pairs)
TRIAL = "abdomen_03000rpm_r1"


def _python(code: str, cwd: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(REPO))
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, env=env, capture_output=True,
                          text=True, check=True)


def _one_trial(tmp_path: Path) -> Path:
    return subset_campaign(SAMPLE, tmp_path / "campaign", [TRIAL])


def test_html_analysis_imports_neither_weasyprint_nor_statsmodels_api(tmp_path):
    # statsmodels.api pulls in every model of statsmodels; the fit needs linear_model only.
    # WeasyPrint is for the PDF alone.
    folder = _one_trial(tmp_path)
    code = (
        "import sys, json\n"
        "import iso15066_report.cli.analyze_run\n"
        "early = sorted(m for m in ('matplotlib', 'weasyprint', 'statsmodels.api', 'rosbags') if m in sys.modules)\n"
        "from iso15066_report.cli import main\n"
        f"code = main(['analyze', {str(folder)!r}, '-o', 'out', '--format', 'html', '--quiet'])\n"
        "late = sorted(m for m in ('matplotlib', 'weasyprint', 'statsmodels.api', 'rosbags') if m in sys.modules)\n"
        "print(json.dumps([code, early, late]))\n"
    )
    code_, early, late = json.loads(_python(code, tmp_path).stdout.strip().splitlines()[-1])
    assert code_ in (0, 1, 4, 5)  # a verdict, not an error
    assert early == []  # nothing heavy before a figure is drawn or a ROS 2 file met
    assert late == ["matplotlib"]  # the HTML's figures; no PDF engine, no statsmodels.api
    assert (tmp_path / "out" / "report.html").stat().st_size > 10_000


def test_html_analysis_of_a_short_mcap_trial_loads_no_pandas_statsmodels_or_weasyprint(tmp_path):
    # One MCAP trial of the sample (the chest at 2450 rpm: a head trial alone would be for
    # information, NOT ASSESSED, exit 2, issue 22 point 4): the observers run numba-compiled
    # and the clock alignment filters with scipy.signal (the libraries themselves, issue 24),
    # but a region with one speed is not fitted (no statsmodels), no CSV is read (no pandas)
    # and the HTML needs no PDF engine (no WeasyPrint).
    folder = subset_campaign(REPO / "sample_logs", tmp_path / "campaign",
                             ["chest_02450rpm_r1"])
    heavy = ("scipy.signal", "numba", "pandas", "statsmodels", "weasyprint")
    code = (
        "import sys, json\n"
        "from iso15066_report.cli import main\n"
        f"code = main(['analyze', {str(folder)!r}, '-o', 'out', '--format', 'html', '--quiet'])\n"
        f"print(json.dumps([code, sorted(m for m in {heavy!r} if m in sys.modules)]))\n"
    )
    code_, loaded = json.loads(_python(code, tmp_path).stdout.strip().splitlines()[-1])
    assert code_ in (0, 1, 4, 5)  # a verdict, not an error
    assert loaded == ["numba", "scipy.signal"]
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert len(metrics["trials"]) == 1 and metrics["trials"][0]["clock_offset"] is not None


def test_console_script_exits_with_the_code_and_everything_flushed(tmp_path):
    # The summary printed to a pipe and every output file must be complete, and the exit code
    # the verdict's (metrics.json names it).
    folder = _one_trial(tmp_path)
    env = dict(os.environ, PYTHONPATH=str(REPO))
    done = subprocess.run([sys.executable, "-m", "iso15066_report.cli", "analyze", str(folder),
                           "-o", str(tmp_path / "out"), "--format", "html"],
                          cwd=tmp_path, env=env, capture_output=True, text=True)
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    from iso15066_report.assessment.record import Analysis
    from iso15066_report.report.terminal import exit_code

    analysis = Analysis.from_json((tmp_path / "out" / "metrics.json").read_text())
    assert done.returncode == exit_code(analysis)
    assert metrics["overall"]["verdict"] in done.stdout  # the summary table reached the pipe
    assert done.stdout.rstrip().endswith("manifest.json")  # ... to its last line (the manifest is written last)
    assert (tmp_path / "out" / "report.html").read_text().rstrip().endswith("</html>")


def test_console_script_runs_the_atexit_handlers(tmp_path):
    # run() leaves through the interpreter's shutdown (no os._exit): what a library or the
    # caller registered with atexit runs, after the command's last line.
    code = ("import atexit, sys\n"
            "atexit.register(lambda: print('atexit handler ran', flush=True))\n"
            "sys.argv = ['iso15066-report', '--version']\n"
            "from iso15066_report.cli import run\n"
            "run()\n")
    env = dict(os.environ, PYTHONPATH=str(REPO))
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env,
                          capture_output=True, text=True)
    assert done.returncode == 0
    assert done.stdout.splitlines()[-1] == "atexit handler ran"
    assert done.stdout.splitlines()[0].startswith("iso15066-report ")  # --version came first


def test_only_the_console_script_sets_the_collector_thresholds(tmp_path):
    """cli.run raises the collector's thresholds for the command (benchmarks/library_tricks.py
    says what that saves); a program that imports the package, or calls ``main``, keeps its
    own: the thresholds are process state, not the library's to change."""
    folder = _one_trial(tmp_path)
    code = (
        "import gc, json, sys\n"
        "default = gc.get_threshold()\n"
        "import iso15066_report.cli as cli\n"
        "import iso15066_report.assessment.campaign.pipeline\n"
        "imported = gc.get_threshold()\n"
        f"cli.main(['analyze', {str(folder)!r}, '-o', 'out', '--format', 'html', '--quiet'])\n"
        "after_main = gc.get_threshold()\n"
        "cli.main = lambda argv=None: 0  # the console script without the analysis\n"
        "try:\n"
        "    cli.run()\n"
        "except SystemExit:\n"
        "    pass\n"
        "print(json.dumps([default, imported, after_main, gc.get_threshold(),\n"
        "                  list(cli.GC_THRESHOLDS)]))\n")
    default, imported, after_main, after_run, wanted = json.loads(
        _python(code, tmp_path).stdout.splitlines()[-1])
    assert imported == default and after_main == default
    assert after_run == wanted and wanted[0] > default[0]  # fewer young collections
