"""The optional parts (pyproject's extras): without WeasyPrint (``[pdf]``) and Dask
(``[fleet]``) the HTML analysis runs, and asking for the PDF or the fleet is one line naming
the extra that installs it, before any work. The libraries are made unimportable in a fresh
interpreter (``sys.modules[name] = None``, what an environment without them gives: ImportError
on import, no spec found), the command line runs for real."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from campaign_subset import subset_campaign  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
WITHOUT_EXTRAS = ("weasyprint", "dask", "distributed", "bokeh")


def _cli_without(modules: tuple[str, ...], args: list[str], cwd: Path,
                 env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    code = (
        "import sys\n"
        f"for name in {modules!r}:\n"
        "    sys.modules[name] = None  # not installed\n"
        "from iso15066_report.cli import main\n"
        f"code = main({args!r})\n"
        "print('loaded:', sorted(m for m in sys.modules if sys.modules[m] is not None\n"
        f"                       and m.split('.')[0] in {modules!r}))\n"
        "sys.exit(code)\n"
    )
    env = dict(os.environ, PYTHONPATH=str(REPO), **(env or {}))
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=600)


@pytest.fixture(scope="module")
def one_trial(tmp_path_factory: pytest.TempPathFactory) -> Path:
    # the chest: a head trial alone is for information, NOT ASSESSED, exit 2 (issue 22 point 4)
    return subset_campaign(REPO / "sample_logs", tmp_path_factory.mktemp("one") / "campaign",
                           ["chest_02450rpm_r1"])


def test_html_analysis_runs_without_the_pdf_and_fleet_extras(one_trial: Path,
                                                             tmp_path: Path) -> None:
    done = _cli_without(WITHOUT_EXTRAS, ["analyze", str(one_trial), "-o", "out", "--format",
                                         "html", "--quiet"], tmp_path)
    assert done.returncode in (0, 1, 4, 5), done.stderr  # a verdict, not an error
    assert done.stdout.splitlines()[-1] == "loaded: []"
    assert (tmp_path / "out" / "report.html").read_text().rstrip().endswith("</html>")
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert [t["trial_id"] for t in metrics["trials"]] == ["chest_02450rpm_r1"]
    assert not (tmp_path / "out" / "report.pdf").exists()


def test_asking_for_the_pdf_without_weasyprint_is_one_line_naming_the_extra(
        one_trial: Path, tmp_path: Path) -> None:
    # No PDF engine: WeasyPrint chosen (ISO15066_REPORT_PDF_ENGINE), or none chosen and no
    # Chromium on PATH (an empty folder; the interpreter is called by its full path).
    no_chromium = tmp_path / "empty-path"
    no_chromium.mkdir()
    engines = ({"ISO15066_REPORT_PDF_ENGINE": "weasyprint"},
               {"ISO15066_REPORT_PDF_ENGINE": "", "PATH": str(no_chromium)})
    for env in engines:
        for args in (["analyze", str(one_trial), "-o", "out"],  # html and pdf, the default
                     ["analyze", str(one_trial), "-o", "out", "--format", "pdf"]):
            done = _cli_without(("weasyprint",), args, tmp_path, env)
            assert done.returncode == 2  # EXIT_INPUT: the request cannot be met here
            assert done.stderr.splitlines() == [
                "iso15066-report: error: the PDF report needs weasyprint, which is not "
                "installed: pip install 'iso15066-report[pdf]'; or put Chromium on PATH; or "
                "choose --format html"]
            assert not (tmp_path / "out").exists()  # refused before the analysis


@pytest.mark.skipif(shutil.which("chromium") is None and shutil.which("chromium-browser") is None
                    and shutil.which("google-chrome") is None, reason="no Chromium here")
def test_with_chromium_the_pdf_needs_no_weasyprint(one_trial: Path, tmp_path: Path) -> None:
    # Chromium prints the PDF (report/pdf_engine.py), so the [pdf] extra is not asked for
    done = _cli_without(("weasyprint",), ["analyze", str(one_trial), "-o", "out", "--format",
                                          "pdf", "--report", "certificate", "--quiet"],
                        tmp_path, {"ISO15066_REPORT_PDF_ENGINE": "chromium"})
    assert done.returncode in (0, 1, 4, 5), done.stderr  # a verdict, not an error
    assert done.stdout.splitlines()[-1] == "loaded: []"  # WeasyPrint never imported
    assert (tmp_path / "out" / "report.pdf").read_bytes().startswith(b"%PDF-")


def test_the_fleet_without_dask_is_one_line_naming_the_extra(one_trial: Path,
                                                             tmp_path: Path) -> None:
    done = _cli_without(("dask", "distributed"), ["fleet", str(one_trial.parent), "-o", "fleet",
                                                  "--format", "html"], tmp_path)
    assert done.returncode == 2
    assert done.stderr.splitlines() == [
        "iso15066-report: error: the fleet command needs distributed, which is not installed: "
        "pip install 'iso15066-report[fleet]'"]
    assert not (tmp_path / "fleet").exists()
