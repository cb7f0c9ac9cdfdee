"""``calibrate`` (issue 25 point 3): a campaign simulated on a twin with known, non-default
pads and inertia is calibrated back to them; ``simulate`` and ``plan`` take the result."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from iso15066_report.cli import main
from iso15066_report.errors import CampaignConfigError
from iso15066_report.twin.calibrated import TwinCalibration, load_twin, twin_toml

#: The rig the campaign is simulated on: a pad softer than Table A.3's 10 N/mm (as a pad in
#: series with the device's spring is), more damping than the twin's 0.5 s/m, 20 % more inertia.
KNOWN = """[twin]
calibrated_from = "a known rig"
plant_inertia_scale = 1.2

[twin.pad_stiffness_N_per_mm]
abdomen = 7.0

[twin.pad_damping_s_per_m]
abdomen = 1.5
"""


def test_twin_block_round_trips_and_a_bad_value_names_the_file_and_key(tmp_path: Path) -> None:
    calibration = TwinCalibration((("abdomen", 7000.0), ("chest", 21500.0)),
                                  (("abdomen", 1.5), ("chest", 0.4)), 1.2, None, "lab")
    path = tmp_path / "twin.toml"
    path.write_text(twin_toml(calibration, comment="test"), encoding="utf-8")
    assert load_twin(path) == calibration
    assert calibration.scenario_options("abdomen") == {
        "plant_inertia_scale": 1.2, "pad_stiffness": 7000.0, "pad_damping": 1.5}
    assert calibration.scenario_options("pelvis") == {"plant_inertia_scale": 1.2}
    path.write_text(KNOWN.replace("abdomen = 7.0", "abdomen = -7.0"), encoding="utf-8")
    with pytest.raises(CampaignConfigError, match=r"twin.toml: 'twin.pad_stiffness_N_per_mm."
                                                  r"abdomen' = -7 outside"):
        load_twin(path)


def test_calibrate_recovers_a_known_rig_and_plan_rehearses_on_it(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    known = tmp_path / "known.toml"
    known.write_text(KNOWN, encoding="utf-8")
    campaign = tmp_path / "campaign"
    # Six short abdomen trials (2000 to 4000 rpm, twice each), the move from 205 deg (the pad at
    # 225): 0.05 s of rest, the approach, 0.4 s after the contact.
    assert main(["simulate", str(campaign), "--regions", "abdomen", "--speeds", "2000", "3000",
                 "4000", "--repetitions", "2", "--format", "csv", "--start-angle", "205",
                 "--twin", str(known), "--observer-hosm-gain", "400", "-q"]) == 0
    assert f"--twin {known}" in (campaign / "campaign.toml").read_text(encoding="utf-8")
    out = tmp_path / "calibration"
    assert main(["calibrate", str(campaign), "-o", str(out), "--folds", "3"]) == 0
    printed = capsys.readouterr().out
    assert "grouped jackknife" in printed and "fixed:" in printed
    fitted = load_twin(out / "twin.toml")
    # Tolerances: each trial's pad is drawn with 3 % scatter around 7 N/mm (six trials: the
    # mean within about 1.2 %), and stiffness and inertia trade off against each other (both
    # set the effective mass the pad meets): 4 % on each; the damping is seen only in the
    # rise's asymmetry (about 25 % of the force at these speeds): 20 %.
    assert dict(fitted.pad_stiffness)["abdomen"] == pytest.approx(7000.0, rel=0.04)
    assert fitted.plant_inertia_scale == pytest.approx(1.2, rel=0.04)
    assert dict(fitted.pad_damping)["abdomen"] == pytest.approx(1.5, rel=0.20)
    rows = list(csv.reader((out / "calibration.csv").open(encoding="utf-8")))
    held = [r for r in rows if r[0] == "held_out_peak"]
    assert len(held) == 6 and all(abs(float(r[4])) < 0.05 for r in held)  # peaks within 5 %
    slope = [r for r in rows if r[0] == "held_out_slope"]
    assert len(slope) == 1 and abs(float(slope[0][4])) < 0.05
    assert (out / "calibration.svg").read_text(encoding="utf-8").startswith("<?xml")
    # A second run refuses to overwrite the first's files without --force.
    assert main(["calibrate", str(campaign), "-o", str(out)]) != 0
    assert "--force" in capsys.readouterr().err
    # plan --twin: the printed simulate command rehearses on the calibrated twin, and says so.
    assert main(["plan", str(campaign), "--twin", str(out / "twin.toml"),
                 "--csv", str(tmp_path / "plan.csv")]) == 0
    printed = capsys.readouterr().out
    assert f"--twin {out / 'twin.toml'}" in printed
    assert f"Rehearsed on: the twin calibrated to {campaign}" in printed
