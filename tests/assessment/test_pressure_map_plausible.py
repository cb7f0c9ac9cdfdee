"""A pressure map that carries far less force than the trial measured is implausible (issue 14).

The map's force (pressure x cell area, summed) is the contact force the map saw; the twin's
maps carry the trial's peak force exactly. An all-zero map (a film that did not register) and a
map exported in N/mm^2 (= MPa) but read as N/cm^2 (every value x 0.01) both passed the pressure
checks, and the campaign read "Overall verdict: PASS" with exit code 0 (before issue 16). Campaign: the twin's
chest at 1000 / 1500 / 2000 rpm, 3 repetitions, CSV pairs with pressure maps, written here.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from iso15066_report.cli import main
from iso15066_report.assessment.campaign.pipeline import analyze


@pytest.fixture(scope="module")
def chest_campaign(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("pmap") / "chest"
    assert main(["simulate", str(folder), "--regions", "chest", "--speeds", "1000", "1500",
                 "2000", "--repetitions", "3", "--format", "csv", "--quiet"]) == 0
    return folder


def _scale_map(path: Path, factor: float) -> None:
    lines = path.read_text().splitlines()
    body = [re.sub(r"[0-9.]+", lambda m: f"{float(m.group()) * factor:.6f}", line)
            for line in lines[1:]]
    path.write_text("\n".join([lines[0], *body]) + "\n")


def _trial(analysis, name: str):
    return next(t for t in analysis.trials if t.source_file == name)


def test_a_plausible_campaign_passes_and_a_dead_or_mis_scaled_map_cannot(chest_campaign):
    clean = analyze(chest_campaign)
    # The twin's maps carry the peak force: complete, no operating speed (issue 16).
    assert clean.overall.verdict == "CHARACTERISED"
    assert all(not t.flags for t in clean.trials)
    _scale_map(chest_campaign / "chest_01500rpm_r2.pressure.csv", 0.0)   # did not register
    _scale_map(chest_campaign / "chest_02000rpm_r1.pressure.csv", 0.01)  # MPa read as N/cm^2
    analysis = analyze(chest_campaign)
    for name, ratio in (("chest_01500rpm_r2.csv", 0.0), ("chest_02000rpm_r1.csv", 0.01)):
        trial = _trial(analysis, name)
        assert [f.kind for f in trial.flags] == ["pressure_map_mismatch"]
        assert trial.flags[0].value == pytest.approx(trial.pressure_map.force, abs=1e-9)
        clean_force = _trial(clean, name).pressure_map.force
        assert trial.pressure_map.force == pytest.approx(ratio * clean_force, rel=1e-4, abs=1e-9)
        assert trial.flags[0].value < 0.5 * trial.peak_force
        # Only the pressure is in doubt: the force checks stand, the pressure ones are unmade.
        assert trial.force_verdict == "PASS"
        assert {c.verdict for c in trial.pressures} == {"NOT ASSESSED"}
        assert trial.verdict == "NOT ASSESSED"
    assert not _trial(analysis, "chest_01500rpm_r1.csv").flags
    assert analysis.overall.verdict == "INCOMPLETE"
    assert "implausible_measurement" in {b.kind for b in analysis.overall.blockers}
