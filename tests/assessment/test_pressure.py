"""Pressure maps: reading, raw / smoothed / mean figures by hand, bad files, the twin's maps."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from iso15066_report.io.campaign.campaign_sections import ContactGeometry
from iso15066_report.assessment.impacts.pressure_figures import pressure_map_figures, window_cells
from iso15066_report.io.recordings.pressure_map import PressureMapError, read_pressure_map
from iso15066_report.twin.pressure import contact_pressure_map

#: A 4 x 5 map in N/cm^2 with 5 mm cells: 2 x 2 cells make the 1 cm^2 smoothing window.
HAND_MAP = """# pressure map; unit = N/cm^2; cell_size_mm = 5
0,0,0,0,0
0,10,20,0,0
0,30,80,40,0
0,0,20,0,0
"""


def test_hand_made_map_gives_the_hand_computed_figures(tmp_path: Path) -> None:
    """By hand, 5 mm cells (0.25 cm^2 each), window 2 x 2 cells = 1 cm^2:

    - raw peak: the 80 N/cm^2 cell;
    - smoothed peak: the best 2 x 2 window is rows 1-2, columns 1-2 or 2-3:
      (10 + 20 + 30 + 80) / 4 = 35 and (20 + 0 + 80 + 40) / 4 = 35; rows 2-3, columns 1-2:
      (30 + 80 + 0 + 20) / 4 = 32.5; rows 2-3, columns 2-3: (80 + 40 + 20 + 0) / 4 = 35.
      Highest: 35 N/cm^2;
    - contact: the 6 non-zero cells = 1.5 cm^2; mean (10+20+30+80+40+20) / 6 = 33.33 N/cm^2;
    - force: 200 N/cm^2 x 0.25 cm^2 = 50 N.
    """
    path = tmp_path / "t1.pressure.csv"
    path.write_text(HAND_MAP, encoding="utf-8")
    figures = pressure_map_figures(read_pressure_map(path))
    assert figures.shape == (4, 5)
    assert figures.cell_size == pytest.approx(5e-3, rel=1e-15)
    assert figures.raw_peak == pytest.approx(80.0e4, rel=1e-12)
    assert figures.smoothed_peak == pytest.approx(35.0e4, rel=1e-12)
    assert figures.smoothing_area == pytest.approx(1.0e-4, rel=1e-12)
    assert figures.contact_area == pytest.approx(1.5e-4, rel=1e-12)
    assert figures.mean_pressure == pytest.approx(200.0 / 6 * 1e4, rel=1e-12)
    assert figures.force == pytest.approx(50.0, rel=1e-12)


def test_kpa_maps_and_the_window_for_other_cell_sizes(tmp_path: Path) -> None:
    """100 kPa = 10 N/cm^2; a 2.54 mm (0.1 in) sensel: round(10 / 2.54) = 4 cells a side."""
    path = tmp_path / "k.pressure.csv"
    path.write_text("# unit = kPa; cell_size_mm = 2.54\n100,200\n", encoding="utf-8")
    pm = read_pressure_map(path)
    assert pm.values.tolist() == [[1.0e5, 2.0e5]]
    assert window_cells(pm.cell_size) == 4
    # The 4 x 4 window holds both cells (the rest of it lies outside the map: no pressure).
    assert pressure_map_figures(pm).smoothed_peak == pytest.approx(3.0e5 / 16, rel=1e-12)


@pytest.mark.parametrize(("text", "message"), [
    ("0,1\n", "must name the unit"),
    ("# unit = N/cm^2\n0,1\n", "must give the cell size"),
    ("# unit = N/cm^2; cell_size_mm = 1\n0,1\n2\n", "line 3: 1 cells, the first row has 2"),
    ("# unit = N/cm^2; cell_size_mm = 1\n0,-1\n", "line 2: pressures must be finite"),
    ("# unit = N/cm^2; cell_size_mm = 1\n0,x\n", "line 2: expected comma-separated"),
    ("# unit = psi; cell_size_mm = 1\n0\n", "must name the unit"),
])
def test_a_bad_map_is_a_one_line_error_naming_the_file(tmp_path: Path, text: str,
                                                       message: str) -> None:
    path = tmp_path / "bad.pressure.csv"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(PressureMapError) as caught:
        read_pressure_map(path)
    assert str(caught.value).startswith("bad.pressure.csv: ") and message in str(caught.value)
    assert "\n" not in str(caught.value)


def test_the_twins_map_holds_the_force_and_concentrates_at_the_edge() -> None:
    """4 cm^2 face (20 mm side), 2 mm edge radius, 1 mm cells, 150 N: the map's total is the
    force (sum p x 0.01 cm^2), its contact area covers the face and the rounded band
    (24 x 24 cells = 5.76 cm^2), the rim cells of the face press harder than its centre."""
    geometry = ContactGeometry(face_area_cm2=4.0, edge_radius_mm=2.0, cell_size_mm=1.0)
    m = contact_pressure_map(150.0, geometry)
    assert float(m.sum()) * 0.01 == pytest.approx(150.0, rel=1e-12)
    assert int((m > 0).sum()) == 24 * 24
    centre = m[m.shape[0] // 2, m.shape[1] // 2]
    rim = m[m.shape[0] // 2, 4]  # first cell inside the flat face on the centre row
    assert rim > centre
    # Linear in the force (same geometry): twice the force, twice every cell.
    np.testing.assert_allclose(contact_pressure_map(300.0, geometry), 2 * m, rtol=1e-12)


def test_a_trial_with_its_map_is_judged_on_the_smoothed_peak(tmp_path: Path) -> None:
    """The hand map beside an abdomen trial: smoothed peak 35 N/cm^2 against the abdominal
    muscle's 280 N/cm^2 transient limit (2 x 140, Table A.2): pressure PASS, figures kept."""
    from synthetic_trial import make_trial

    from iso15066_report.assessment.trials.trial_analysis import analyze_trial

    path = tmp_path / "t1.pressure.csv"
    path.write_text(HAND_MAP, encoding="utf-8")
    # 60 N peak: the map carries 200 N/cm^2 x 0.25 cm^2 = 50 N, a plausible share of it (a map
    # with less than half the trial's force is flagged, plausibility.MIN_MAP_FORCE_FRACTION).
    trial = make_trial("abdomen", 3000.0, 1, 60.0, noise=0.0)
    outcome = analyze_trial(trial, pressure_map=read_pressure_map(path))
    row = outcome.result
    assert row.pressure_map is not None and row.pressure_map.raw_peak == pytest.approx(80e4)
    assert row.pressures[0].value == pytest.approx(35.0e4) and row.pressures[0].limit == 280e4
    assert row.pressure_verdict == "PASS" and row.verdict == "PASS"
    assert row.pressure_source == "pressure_map" and row.pressure_map.file == "t1.pressure.csv"
    assert outcome.heat_map is not None and outcome.heat_map.values[2][2] == 80.0


def test_the_heat_maps_colour_bar_names_the_limit_the_contact_was_judged_at(tmp_path: Path
                                                                            ) -> None:
    """Skull and forehead under the default head_transient_limit = "quasi-static" are judged
    at the quasi-static pressure limit (the temple's 110 N/cm^2, Table A.2 location 2, the
    region's most conservative), so the colour bar says so; the chest is judged at the
    transient limit (the sternum's 2 x 120 = 240 N/cm^2)."""
    from campaign_subset import subset_campaign

    from iso15066_report.assessment.campaign.pipeline import analyze
    from iso15066_report.report.assemble import build_view

    campaign = subset_campaign(Path(__file__).parents[1] / "csv_campaign", tmp_path / "c",
                               ["skull_and_forehead_02000rpm_r1", "chest_02000rpm_r1"])
    view = build_view(analyze(campaign))
    bars = {r.name: str(r.pressure_svg) for r in view.regions}
    assert "scale: quasi-static limit, 110 N/cm²" in bars["Skull and forehead"]
    assert "transient limit" not in bars["Skull and forehead"]
    assert "scale: transient limit, 240 N/cm²" in bars["Chest"]
