"""The examples of the README and of docs/ run and say what they print (documentation that
cannot rot): every campaign.toml snippet loads with the campaign loader, the Python blocks print
their comments, every link points to a file (and heading) that exists, every page is indexed."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import pytest


from doc_blocks import DOCS, README, anchors, blocks, links, pages  # noqa: E402

from iso15066_report.errors import CampaignConfigError  # noqa: E402
from iso15066_report.io.campaign.campaign import load_campaign_config  # noqa: E402

TOML_BLOCKS = [(page.name, i, text) for page in pages()
               for i, text in enumerate(blocks(page, "toml"))]


@pytest.mark.parametrize("page,index,text", TOML_BLOCKS,
                         ids=[f"{p}#{i}" for p, i, _ in TOML_BLOCKS])
def test_every_campaign_toml_snippet_loads(tmp_path: Path, page: str, index: int,
                                           text: str) -> None:
    # A snippet a lab copies must be a valid campaign.toml as it stands (unknown keys and
    # values outside their range are errors, so a renamed key fails here).
    path = tmp_path / "campaign.toml"
    path.write_text(text, encoding="utf-8")
    try:
        load_campaign_config(path)
    except CampaignConfigError as error:
        pytest.fail(f"{page}, toml block {index + 1}: {error}")


def test_there_are_snippets_to_check() -> None:
    # the pages that show campaign.toml snippets (a page renamed or a fence mistyped would
    # otherwise leave them unchecked)
    shown = {page for page, _, _ in TOML_BLOCKS}
    assert {"campaign-folder.md", "record-on-ros2.md", "characterise-a-speed.md",
            "validate-an-application.md", "device-only.md"} <= shown


def test_every_link_points_to_something_that_exists() -> None:
    broken = []
    for page in pages():
        for target in links(page):
            if target.startswith(("http://", "https://", "mailto:")):
                continue
            path, _, anchor = target.partition("#")
            file = (page.parent / path).resolve() if path else page
            if not file.exists():
                broken.append(f"{page.name}: {target}")
            elif anchor and file.suffix == ".md" and anchor not in anchors(file):
                broken.append(f"{page.name}: {target} (no such heading)")
    assert broken == []


#: The pages a lab needs (issue 26): one per task, the verdict's rules, the limitations, the
#: generated reference; the index links each (other pages may be added by anyone).
REQUIRED_PAGES = ("record-on-ros2.md", "device-only.md", "validate-an-application.md",
                  "characterise-a-speed.md", "plan-next-tests.md",
                  "tune-and-calibrate.md", "fleet.md", "metrics-json.md", "verdict.md",
                  "limitations.md", "benchmarks.md", "campaign-toml.md", "campaign-folder.md",
                  "command-line.md", "report.md", "python-api.md", "development.md")


def test_the_index_links_every_page_a_lab_needs() -> None:
    index = (DOCS / "index.md").read_text(encoding="utf-8")
    missing = [name for name in REQUIRED_PAGES if f"]({name})" not in index]
    assert missing == []


# ------------------------------------------------------------------ docs/python-api.md
PYTHON_API = DOCS / "python-api.md"


def test_python_api_metrics_example_prints_its_comments() -> None:
    (code,) = [b for b in blocks(PYTHON_API, "python") if "metrics.segment_impacts" in b]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "python-api.md", "exec"), {})  # noqa: S102 - our own docs
    # Hand values: the Gaussian pulse peaks at 0.5 s with 200 N; the estimate is 0.9 x the
    # measured peak (nu = -0.1), 10 ms late, and a Gaussian exp(-(x/0.03)^2) is
    # 2 x 0.03 x sqrt(ln 2) = 50 ms wide at half height; gamma from the paper's figures is 0.350.
    # The measured pulse is 2 x 0.02 x sqrt(ln 2) = 33 ms wide at half height: a tenth of it is
    # 3.3 ms, the 3-sample moving average (observer_metrics). It lowers the narrower measured
    # peak more: (1 + 2 exp(-(1/20)^2)) / 3 = 0.99834 against (1 + 2 exp(-(1/30)^2)) / 3 =
    # 0.99926 for the estimate, so nu = 0.9 x 0.99926 / 0.99834 - 1 = -0.0992.
    assert out.getvalue().splitlines() == [
        "0.500 s, 200.0 N",
        "transient, moving average 3 samples",
        "nu = -0.099, lag = 10 ms, t_peak = 50 ms",
        "gamma = +0.350",
    ]


def test_python_api_observer_example_prints_its_comments() -> None:
    (code,) = [b for b in blocks(PYTHON_API, "python") if "run_observer" in b]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "python-api.md", "exec"), {})  # noqa: S102 - our own docs
    printed = out.getvalue().splitlines()
    # The comments under the loop are what it prints (without their explanations).
    expected = [line[2:].split("   (")[0] for line in code.splitlines()
                if line.startswith("# simple:") or line.startswith("# hosm:")]
    assert printed == expected
    # The simple DOB's first-order 2 Hz low-pass lowers a 0.3 s half-sine's peak by about 20 %
    # (ObserverParams.lowpass_cutoff's docstring); the HOSM tracks it within a few percent.
    simple, hosm = (float(line.split()[2]) for line in printed)
    assert abs(simple / 5.0 - 0.8) < 0.02 and abs(hosm / 5.0 - 1.0) < 0.05


# ------------------------------------------------------------------ docs/campaign-folder.md
FOLDER = DOCS / "campaign-folder.md"


def _annotated() -> str:
    (toml,) = [b for b in blocks(FOLDER, "toml") if 'id = "LAB3-2026-01"' in b]
    return toml


def test_annotated_campaign_toml_is_valid(tmp_path: Path) -> None:
    path = tmp_path / "campaign.toml"
    path.write_text(_annotated(), encoding="utf-8")
    config = load_campaign_config(path)
    assert config.campaign.id == "LAB3-2026-01"
    assert config.actuator.gear_ratio == 222.0 and config.actuator.lever_arm == 0.145
    assert config.observer.lowpass_cutoff == 2.0 and config.analysis.alpha == 0.1
    entry = config.trial_entry("chest_4000rpm_r2.csv")
    assert entry is not None and entry.body_region == "chest" and entry.repetition == 2
    # the units the page states: U in N, peak pressure in N/cm^2 (stored in Pa: x 1e4)
    assert config.device.force_uncertainty_N == 4.0
    assert entry.to_meta("x").peak_pressure == pytest.approx(95.0e4)


def test_annotated_campaign_toml_documents_every_mapping_key() -> None:
    from iso15066_report.io.recordings.mapping import Columns, Mapping, Units

    toml = _annotated()
    sections = {"mapping": Mapping, "mapping.columns": Columns, "mapping.units": Units}
    # force_field excludes force_axis (and force_lever_arm goes with a torque field only), so
    # the loadable example shows them as commented-out lines.
    alternatives = {"force_field", "force_lever_arm"}
    for section, model in sections.items():
        body = toml.split(f"[{section}]", 1)[1].split("\n[", 1)[0]
        written = {line.split("=")[0].strip() for line in body.splitlines()
                   if "=" in line and not line.lstrip().startswith("#")}
        commented = {line.lstrip()[1:].split("=")[0].strip() for line in body.splitlines()
                     if line.lstrip().startswith("# ") and "=" in line}
        keys = set(model.model_fields) - {"columns", "units"}  # the nested tables: own sections
        assert keys - alternatives <= written, (section, sorted(keys - written))
        assert keys & alternatives <= commented, (section, sorted(keys & alternatives - commented))


def test_pressure_map_example_reads_as_the_page_says(tmp_path: Path) -> None:
    from iso15066_report.assessment.impacts.pressure_figures import pressure_map_figures
    from iso15066_report.io.recordings.pressure_map import read_pressure_map

    (example,) = [b for b in blocks(FOLDER, "text") if b.startswith("# pressure map;")]
    path = tmp_path / "chest_r1.pressure.csv"
    path.write_text(example, encoding="utf-8")
    figures = pressure_map_figures(read_pressure_map(path))
    # 1 mm cells: the raw peak is the highest cell, 30 N/cm^2 (stored in Pa); the smoothed
    # peak is the mean over a 1 cm^2 window of 10 x 10 cells, zero outside the 3 x 4 map:
    # (12.5 + 30 + 8 + 14.5) / 100 = 0.65 N/cm^2.
    assert figures.raw_peak == pytest.approx(30.0e4)
    assert figures.smoothed_peak == pytest.approx(0.65e4)
    assert figures.smoothing_area == pytest.approx(1.0e-4)
