"""The actuator section's numbers live in the Analysis (``ActuatorDesign``); the report prints them.

Hand computations with the Table 2 actuator (i = 222, J_hat = 1.2445 kg m^2, J_L = 2.5 % of
J_hat, K_s = 3e4 N m/rad, eta = 0.85) and the Table 2 controller (J_hat / J_d = 2, K_d = 5).
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import numpy as np
import pytest

from iso15066_report.core import actuator as act
from iso15066_report.assessment import record as an
from iso15066_report.core.actuator.model import ActuatorParams, ControllerParams
from iso15066_report.assessment.campaign.actuator_design import (FIGURE3_GRID, actuator_design,
                                                                 figure3_curves)
from iso15066_report.report import render_html

from example_analysis import example_analysis  # noqa: E402  (the hand-built Analysis)

A = ActuatorParams()
DESIGN = actuator_design(A, ControllerParams())


def test_inertia_breakdown_and_sensitivities_by_hand() -> None:
    j_l = 0.025 * 1.2445
    i2jm = 1.2445 - j_l  # Eq. 17: J_hat = J_L + i^2 J_M defines J_M
    # Products and sums of a few floats: 1e-12 relative is round-off.
    assert DESIGN.load_inertia == pytest.approx(j_l, rel=1e-12)
    assert DESIGN.reflected_motor_inertia == pytest.approx(i2jm, rel=1e-12)
    assert DESIGN.motor_inertia == pytest.approx(i2jm / 222**2, rel=1e-12)
    assert DESIGN.reflected_inertia == pytest.approx(1.2445, rel=1e-12)
    assert DESIGN.reflected_inertia_with_efficiency == pytest.approx(j_l / 0.85 + i2jm, rel=1e-12)
    assert DESIGN.load_inertia_sensitivity == pytest.approx(0.025, rel=1e-12)
    # S_eta with the i^2 of erratum 5: -J_L / (J_L + eta i^2 J_M).
    assert DESIGN.efficiency_sensitivity == pytest.approx(-j_l / (j_l + 0.85 * i2jm), rel=1e-12)
    # Eq. 24: T = 2 pi sqrt(J_d / K_d) with J_d = 1.2445 / 2 and K_d = 5.
    assert DESIGN.virtual_inertia == pytest.approx(0.62225, rel=1e-12)
    assert DESIGN.open_loop_period == pytest.approx(2 * math.pi * math.sqrt(0.62225 / 5),
                                                    rel=1e-12)


def test_bandwidths_and_figure3_are_the_actuator_models() -> None:
    j_l, k = DESIGN.load_inertia, 3.0e4
    # Eq. 15 / erratum 6: omega^2 = (1 + sqrt 2) K (1/J_L + 1/(i^2 J_M)), about 1545 rad/s.
    expected = math.sqrt((1 + math.sqrt(2)) * k * (1 / j_l + 1 / DESIGN.reflected_motor_inertia))
    assert DESIGN.backward_bandwidth == pytest.approx(expected, rel=1e-12)
    assert round(DESIGN.backward_bandwidth) == 1545
    assert DESIGN.forward_bandwidth == act.forward_bandwidth(j_l, A.motor_inertia, 222, k)
    # The stored table and chart are the actuator model's bandwidths, cell by cell (same floats:
    # J_M = J_L / alpha^2, row = inertia ratio, column = gear ratio).
    def cells(bandwidth, gears, ratios):  # noqa: ANN001, ANN202
        return tuple(tuple(float(bandwidth(j_l, j_l / np.float64(r), np.float64(g), k))
                           for g in gears) for r in ratios)

    table = DESIGN.figure3_table
    assert table.forward == cells(act.forward_bandwidth, table.gear_ratios, table.inertia_ratios)
    assert table.backward == cells(act.backward_bandwidth, table.gear_ratios, table.inertia_ratios)
    assert DESIGN.figure3_chart.gear_ratios == FIGURE3_GRID
    ratios = (1.0, 10.0, 100.0, 1000.0)
    curves = figure3_curves(DESIGN.figure3_chart)
    assert curves[0] == ("forward", "alpha\u00b2 = 1",
                         list(cells(act.forward_bandwidth, FIGURE3_GRID, ratios)[0]))
    assert curves[-1][2] == list(cells(act.backward_bandwidth, FIGURE3_GRID, ratios)[-1])


def test_design_round_trips_through_json_and_old_json_still_loads() -> None:
    analysis = dataclasses.replace(example_analysis(), actuator_design=DESIGN)
    assert an.Analysis.from_json(analysis.to_json()) == analysis
    # metrics.json written before the field existed: no actuator section, nothing invented.
    data = an.Analysis.from_json(analysis.to_json()).to_dict()
    del data["actuator_design"]
    assert an.Analysis.from_dict(data).actuator_design is None


def _words(path: Path) -> str:
    import html

    text = path.read_text(encoding="utf-8")
    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", text)).replace("\u00a0", " ").split())


def test_report_prints_the_stored_design_not_a_recomputation(tmp_path: Path) -> None:
    # Numbers no model gives for these parameters: the report must print exactly them.
    table = DESIGN.figure3_table
    forward = tuple(tuple(None if (r, c) == (0, 0) else 111.0 for c in range(len(row)))
                    for r, row in enumerate(table.forward))
    fake = dataclasses.replace(
        DESIGN, backward_bandwidth=2 * math.pi * 700.0, forward_bandwidth=None,
        reflected_inertia_with_efficiency=9.8765, efficiency_sensitivity=-0.5,
        open_loop_period=12.5, figure3_table=dataclasses.replace(table, forward=forward))
    analysis = dataclasses.replace(example_analysis(), actuator_design=fake)
    render_html(analysis, tmp_path / "r.html", report="engineering")
    text = _words(tmp_path / "r.html")
    # 2 pi x 700 rad/s = 4398.2 rad/s = 700.0 Hz.
    assert "Backward drive B(s), Eq. 12b, 15 4398.2 rad/s (700.0 Hz)" in text
    assert "Forward drive F(s), Eq. 12a, 13 \u2014 (\u2014)" in text
    assert "(J_L / eta + i\u00b2 J_M) 9.8765 kg m\u00b2" in text
    assert "S_eta (erratum 5) -50.00 %" in text
    assert "Open-loop period (Eq. 24) 12.50 s" in text
    # Figure 3 table, first row (i = 10): forward alpha^2 = 1 missing, the others 111.
    row = re.search(r"10 \u2014 \d+ 111 \d+ 111 \d+ 111 \d+ 30 ", text)
    assert row is not None
    # Without a design the section is left out rather than recomputed.
    render_html(dataclasses.replace(analysis, actuator_design=None), tmp_path / "none.html",
                report="engineering")
    assert 'id="actuator"' not in (tmp_path / "none.html").read_text(encoding="utf-8")
