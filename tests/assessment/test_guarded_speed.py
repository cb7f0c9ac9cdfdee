"""The permissible speed under guarded acceptance (ILAC-G8:2019, issue 10 with issue 9).

A reading F conforms only when F + U <= L. A permissible speed whose tolerance bound reaches L
itself would therefore be a speed at which the report's own rule says "not proven" (FAIL) for
every reading near the bound. The speed must be derived against the largest conforming reading,
L - U. Campaign: the twin's chest (transient limit 280 N, Table A.2) at 1000 / 1500 / 2000 rpm,
3 repetitions, CSV pairs written by the test.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from iso15066_report.assessment.bounds import tolerance
from iso15066_report.cli import main
from iso15066_report.assessment.campaign.pipeline import analyze
from iso15066_report.report.region_reasons import model_words


@pytest.fixture(scope="module")
def chest_campaign(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("guarded") / "chest"
    assert main(["simulate", str(folder), "--regions", "chest", "--speeds", "1000", "1500",
                 "2000", "--repetitions", "3", "--format", "csv", "--quiet"]) == 0
    return folder


def _with_uncertainty(folder: Path, u: float) -> Path:
    toml = folder / "campaign.toml"
    text, n = re.subn(r"(?m)^force_uncertainty_N = .*$", f"force_uncertainty_N = {u!r}",
                      toml.read_text())
    assert n == 1
    toml.write_text(text)
    return folder


def _bound_at_permissible(analysis) -> tuple[float, float]:
    region = analysis.region("chest") if hasattr(analysis, "region") else next(
        r for r in analysis.regions if r.key == "chest")
    fit = next(f for f in region.fits if f.model == region.chosen_model)
    # the first-impact line's speed (since issue 22 the permissible speed may be the
    # highest-peak line's or a tested speed; each line is derived against the same L - U)
    speed = region.first_impact_speed.speed_rpm
    assert speed is not None
    bound = tolerance.tolerance_bound(speed, fit.intercept or 0.0, fit.slope,
                                      np.asarray(fit.design_inverse), fit.residual_std_error,
                                      fit.df_resid, fit.coverage, fit.confidence)
    return speed, float(bound)


def test_guarded_acceptance_derives_the_permissible_speed_against_l_minus_u(chest_campaign):
    """U = 20 N: the tolerance bound at the permissible speed is 280 - 20 = 260 N (not 280 N),
    so a reading there would still conform (260 + 20 <= 280); the reason says so. U = 0: the
    bound reaches the limit itself, and the speed is higher."""
    speed_u0, bound_u0 = _bound_at_permissible(analyze(_with_uncertainty(chest_campaign, 0.0)))
    assert bound_u0 == pytest.approx(280.0, abs=0.01)
    analysis = analyze(_with_uncertainty(chest_campaign, 20.0))
    speed_u20, bound_u20 = _bound_at_permissible(analysis)
    assert bound_u20 == pytest.approx(260.0, abs=0.01)
    assert speed_u20 < speed_u0
    region = next(r for r in analysis.regions if r.key == "chest")
    guard = region.chosen_model_reasons[-1]
    assert (guard.code, guard.force, guard.limit, guard.uncertainty) == (
        "guarded_acceptance", pytest.approx(260.0), 280.0, 20.0)
    words = model_words(region.chosen_model_reasons, region.fits)
    assert "260.0 N" in words and "guarded acceptance" in words
    assert analysis.overall.motor_speed_rpm == pytest.approx(
        region.permissible_speed.speed_rpm)
    assert region.permissible_speed.speed_rpm <= speed_u20
    if region.permissible_speed.basis == "capped_at_tested_speed":  # the cap's bound too
        assert region.permissible_speed.limit == pytest.approx(260.0)
        assert region.permissible_speed.one_sample_bound <= 260.0
