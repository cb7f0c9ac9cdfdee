"""Start-up: the analyze command imports only what its outputs need, and the console script
leaves with every byte written (issue 13)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from campaign_subset import subset_campaign  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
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
        "import iso15066_report.report.analyze_cli\n"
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
    # One MCAP trial of the sample (2,291 control samples): the observers run numba-compiled
    # and the clock alignment filters with scipy.signal (the libraries themselves, issue 24),
    # but a region with one speed is not fitted (no statsmodels), no CSV is read (no pandas)
    # and the HTML needs no PDF engine (no WeasyPrint).
    folder = subset_campaign(REPO / "sample_logs", tmp_path / "campaign",
                             ["skull_and_forehead_00400rpm_r1"])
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
    # run() ends with os._exit: the summary printed to a pipe and every output file must be
    # complete, and the exit code the verdict's (metrics.json names it).
    folder = _one_trial(tmp_path)
    env = dict(os.environ, PYTHONPATH=str(REPO))
    done = subprocess.run([sys.executable, "-m", "iso15066_report.cli", "analyze", str(folder),
                           "-o", str(tmp_path / "out"), "--format", "html"],
                          cwd=tmp_path, env=env, capture_output=True, text=True)
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    from iso15066_report.record import Analysis
    from iso15066_report.report.terminal import exit_code

    analysis = Analysis.from_json((tmp_path / "out" / "metrics.json").read_text())
    assert done.returncode == exit_code(analysis)
    assert metrics["overall"]["verdict"] in done.stdout  # the summary table reached the pipe
    assert done.stdout.rstrip().endswith("manifest.json")  # ... to its last line (the manifest is written last)
    assert (tmp_path / "out" / "report.html").read_text().rstrip().endswith("</html>")


def test_compiled_templates_are_cached_and_a_cache_that_cannot_be_written_costs_nothing(
        tmp_path, monkeypatch):
    # jinja2 compiled the report's templates in every run (0.05-0.1 s): they are cached on
    # disk, named with a hash of the renderer module, and the report is the same with or
    # without the cache.
    import tempfile

    import jinja2
    import pytest

    from iso15066_report.report import render
    from iso15066_report.report.assemble import build_view
    from iso15066_report import analyze

    view = build_view(analyze(_one_trial(tmp_path)))
    monkeypatch.setattr(tempfile, "gettempdir", lambda: str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    first = render.html_from_view(view)
    (cached,) = (tmp_path / "tmp").glob("iso15066-report-templates-*/*.cache")
    assert cached.stat().st_size > 10_000
    with monkeypatch.context() as m:  # the second environment compiles nothing
        m.setattr(jinja2.Environment, "compile", lambda *a, **k: pytest.fail("compiled again"))
        assert render.html_from_view(view) == first
    (tmp_path / "file").write_text("not a folder")
    monkeypatch.setattr(tempfile, "gettempdir", lambda: str(tmp_path / "file"))
    assert render._bytecode_cache() is None
    assert render.html_from_view(view) == first  # compiled in memory, same report
