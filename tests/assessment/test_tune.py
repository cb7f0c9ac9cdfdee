"""Offline observer tuning (issue 12): held out by trial, Levant's bound, never edits the
campaign."""

from __future__ import annotations

import hashlib
import tomllib
from pathlib import Path

import numpy as np
import pytest

from iso15066_report.core.actuator.model import ActuatorParams
from iso15066_report.cli import main
from iso15066_report.core.observers.estimators import ObserverParams
from iso15066_report.twin.scenario import TwinScenario
from iso15066_report.twin.trial import simulate_trial
from iso15066_report.twin.campaign import simulate_campaign
from iso15066_report.assessment.tune.tune import fold_of_trials, observer_toml, tune_trials
from iso15066_report.assessment.tune.tune_search import TuneGrid

#: The twin's online HOSM ran with these gains (known), Table 2's except N.
KNOWN = ObserverParams(hosm_gain=400.0)
SPEEDS = (2000.0, 2500.0, 3000.0, 3500.0)


@pytest.fixture(scope="module")
def twin_trials() -> list:
    # Abdomen contacts (10 N/mm) at 2000 to 3500 rpm, two repetitions, device clock = control
    # clock (offset 0), so the known contact torque lines up with the samples.
    return [simulate_trial(TwinScenario("abdomen", s, r, "hosm", seed=100 * r + int(s / 100),
                                        clock_offset=0.0), observer=KNOWN)
            for s in SPEEDS for r in (1, 2)]


def test_tune_recovers_a_levant_gain_and_beats_the_default_gains_held_out(twin_trials) -> None:
    # Levant's bound from the known contact: max |d tau_d/dt| / J_hat over every trial. At
    # 2000 to 3500 rpm the abdomen's contact torque rises at 210 to 420 N m/s (K l^2 omega_L),
    # so N must exceed about 170 to 340; Table 2's N = 50 violates it on every impact.
    inertia = ActuatorParams().reflected_inertia
    bound = max(float(np.max(np.abs(np.diff(t.truth.contact_torque)))) / 1e-3 / inertia
                for t in twin_trials)
    assert 250.0 < bound < 400.0
    grid = TuneGrid(hosm_gains=(50.0, 100.0, 200.0, 400.0, 800.0, 1600.0), alpha_scales=(1.0,),
                    luenberger=(10.0,), cutoffs=(2.0, 20.0))
    result = tune_trials(twin_trials, configured=ObserverParams(), folds=4, grid=grid)
    assert result.recommended.hosm_gain >= bound
    assert all(f.hosm.hosm_gain >= bound for f in result.folds)
    assert result.held_out_hosm.levant_violations == 0
    assert result.configured_hosm.levant_violations == result.configured_hosm.n_impacts
    # Held out, the tuned HOSM is more accurate than the defaults on the same impacts.
    assert result.held_out_hosm.n_impacts == result.configured_hosm.n_impacts == 8
    assert result.held_out_hosm.mean_abs_nu < result.configured_hosm.mean_abs_nu
    # The count of runs is what was evaluated: 6 HOSM candidates + the configured HOSM and
    # simple on all 8 trials, then cutoff searches and curves.
    assert result.runs >= (len(grid.hosm_gains) + 2) * 8
    assert result.seconds > 0


def test_folds_split_by_trial_and_each_trial_is_held_out_once(twin_trials) -> None:
    folds = fold_of_trials(twin_trials, 4, seed=3)
    assert sorted(folds) == [0, 0, 1, 1, 2, 2, 3, 3]  # 8 trials dealt round-robin
    grid = TuneGrid(hosm_gains=(100.0, 400.0), alpha_scales=(1.0,), luenberger=(10.0,),
                    cutoffs=(2.0,))
    result = tune_trials(twin_trials, folds=4, seed=3, grid=grid)
    held = [trial for f in result.folds for trial in f.held_out]
    assert sorted(held) == sorted(t.meta.trial_id for t in twin_trials)  # each exactly once
    with pytest.raises(ValueError, match="at least 2 folds"):
        fold_of_trials(twin_trials, 1)


def test_observer_snippet_is_a_valid_observer_section() -> None:
    params = ObserverParams(lowpass_cutoff=12.5, hosm_gain=300.0, hosm_alpha1=1.375)
    data = tomllib.loads(observer_toml(params, comment="tuned"))
    assert ObserverParams(**data["observer"]) == params  # campaign.toml's [observer] names


def _sha(folder: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())}


def test_tune_command_prints_held_out_figures_and_leaves_the_campaign_alone(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    campaign = tmp_path / "campaign"
    simulate_campaign(campaign, ["abdomen"], [2000.0, 3000.0], 2, fmt="csv", seed=7,
                      observer=KNOWN)
    before = _sha(campaign)
    out = tmp_path / "tuned"
    assert main(["tune", str(campaign), "-o", str(out), "--folds", "2"]) == 0
    printed = capsys.readouterr().out
    assert "tuned per fold (held out)" in printed and "configured (held out)" in printed
    assert "observer runs over a whole trial" in printed
    assert "[observer]" in printed
    assert _sha(campaign) == before  # campaign.toml and the trials untouched
    assert sorted(p.name for p in out.iterdir()) == ["observer.toml", "tune.csv", "tune.svg"]
    data = tomllib.loads((out / "observer.toml").read_text(encoding="utf-8"))
    assert data["observer"]["hosm_gain"] > 0
    assert (out / "tune.svg").read_text(encoding="utf-8").startswith("<?xml")


def test_decision_keeps_the_configured_gains_when_the_tuned_ones_are_worse_held_out() -> None:
    from iso15066_report.assessment.tune.tune_decision import NU_WORSE, WITHIN_SPREAD, decide
    from iso15066_report.assessment.tune.tune_scoring import Figures

    def f(objective: float, nu: float, levant: int = 0) -> Figures:
        return Figures(73, nu, 0.005, objective, 0.5, levant)

    # The review's sample figures: tuned HOSM 8.3 % against the configured 7.5 % held out,
    # although its objective (|nu| + lag / width) is 2.9 points lower: keep the configured.
    folds = [(f(0.20, 0.07), f(0.17, 0.08)), (f(0.21, 0.08), f(0.19, 0.09)),
             (f(0.19, 0.07), f(0.15, 0.08))]
    decision = decide(f(0.20, 0.075, 54), f(0.171, 0.083, 62), folds, levant=True)
    assert not decision.recommend and decision.reason == NU_WORSE
    # Better on average, but by less than the folds scatter (improvements 0.05, -0.03, 0.04:
    # mean 0.02, s.d. 0.044): keep.
    folds = [(f(0.30, 0.2), f(0.25, 0.19)), (f(0.30, 0.2), f(0.33, 0.19)),
             (f(0.30, 0.2), f(0.26, 0.19))]
    decision = decide(f(0.30, 0.2), f(0.28, 0.19), folds)
    assert not decision.recommend and decision.reason == WITHIN_SPREAD
    assert decision.spread == pytest.approx(float(np.std([0.05, -0.03, 0.04], ddof=1)))


def test_tune_on_the_sample_never_recommends_gains_worse_held_out() -> None:
    # The committed sample (HOSM N = 400, simple DOB at 2 Hz), the grid around the N the
    # chattering limit allows (200 to 400, the default grid's choice is N = 200, alpha x 1.6,
    # l = 40): whatever is recommended is better held out than the configured gains.
    from iso15066_report.assessment.tune.tune import tune_campaign

    sample = Path(__file__).resolve().parents[2] / "sample_logs"
    grid = TuneGrid(hosm_gains=(200.0, 300.0, 400.0), alpha_scales=(1.0, 1.6),
                    luenberger=(10.0, 40.0), cutoffs=(2.0, 20.0))
    result = tune_campaign(sample, grid=grid)
    for decision, configured, held in (
            (result.hosm_decision, result.configured_hosm, result.held_out_hosm),
            (result.simple_decision, result.configured_simple, result.held_out_simple)):
        assert held.n_impacts == configured.n_impacts  # the same impacts
        if decision.recommend:
            assert held.mean_abs_nu <= configured.mean_abs_nu
            assert configured.objective - held.objective > decision.spread
    # The HOSM's tuned gains miss the peak by more held out than N = 400: kept.
    assert result.held_out_hosm.mean_abs_nu > result.configured_hosm.mean_abs_nu
    assert not result.hosm_decision.recommend
    assert result.recommended.hosm_gain == 400.0 and result.recommended.hosm_alpha1 == 1.1
    # The simple DOB at about 46 Hz against 2 Hz: 40 % -> about 1 % held out, recommended.
    assert result.simple_decision.recommend
    assert result.recommended.lowpass_cutoff == result.tuned.lowpass_cutoff > 20.0
