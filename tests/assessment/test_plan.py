"""The test planner: the bound's crossing as a function of the design, the design it picks, and
plan -> simulate -> analyze on the virtual twin narrowing the bound to the twin's true crossing."""

from __future__ import annotations

import csv
import itertools
import shlex
from pathlib import Path

import numpy as np
import pytest
from scipy import optimize

from iso15066_report.assessment.plan import plan as planner
from iso15066_report.assessment.bounds import tolerance
from iso15066_report.assessment.record import Analysis
from iso15066_report.cli import main
from iso15066_report.assessment.campaign.pipeline import analyze
from iso15066_report.core.observers.estimators import ObserverParams
from iso15066_report.assessment.plan.plan_design import (LineFit, design_crossing, optimal_design,
                                                         worst_crossing)
from iso15066_report.twin.scenario import TwinScenario
from iso15066_report.twin.trial import simulate_trial

# Issue 9's example: statsmodels' obs_ci_upper (alpha 0.1, with intercept) reaches 220 N at
# 4881.8 rpm.
SPEEDS = [1000.0, 1000.0, 2000.0, 2000.0, 3000.0, 3000.0]
FORCES = [60.0, 20.0, 30.0, 90.0, 50.0, 95.0]


def _intercept_fit(x, y) -> LineFit:
    X = np.column_stack([np.ones(len(x)), x])
    beta, *_ = np.linalg.lstsq(X, np.asarray(y), rcond=None)
    resid = np.asarray(y) - X @ beta
    return LineFit("intercept", float(beta[0]), float(beta[1]),
                   float(np.sqrt(resid @ resid / (len(x) - 2))))


def test_design_crossing_of_the_tested_design_is_the_prediction_bound_speed():
    # With the tested speeds themselves the crossing is the analysis's own bound (issue 9).
    fit = _intercept_fit(SPEEDS, FORCES)
    crossing = design_crossing(fit, SPEEDS, 220.0, alpha=0.1, coverage=0.95, confidence=0.9,
                               basis="prediction")
    assert crossing == pytest.approx(4881.8, abs=0.05)


def test_the_tolerance_basis_is_the_tolerance_module_s_bound_speed():
    # One definition of the basis: the planner's crossing for the tested design is
    # iso15066_report.assessment.bounds.tolerance's speed (issue 9), for both models.
    fit = _intercept_fit(SPEEDS, FORCES)
    expected = tolerance.tolerance_bound_speed(
        fit.intercept, fit.slope, tolerance.design_inverse(SPEEDS, "intercept"),
        fit.residual_std, len(SPEEDS) - 2, 220.0, 0.95, 0.90)
    crossing = design_crossing(fit, SPEEDS, 220.0, alpha=0.1, coverage=0.95, confidence=0.9,
                               basis="tolerance")
    assert crossing == pytest.approx(expected.speed_rpm, abs=0.05)
    x = np.asarray(SPEEDS)
    slope = float(x @ np.asarray(FORCES) / (x @ x))
    s = float(np.sqrt(np.sum((np.asarray(FORCES) - slope * x) ** 2) / 5))
    origin = LineFit("origin", 0.0, slope, s)
    expected = tolerance.tolerance_bound_speed(0.0, slope, tolerance.design_inverse(x, "origin"),
                                               s, 5, 220.0, 0.95, 0.90)
    assert design_crossing(origin, SPEEDS, 220.0, alpha=0.1, coverage=0.95, confidence=0.9,
                           basis="tolerance") == pytest.approx(expected.speed_rpm, abs=0.05)


def test_more_trials_raise_the_bound_speed_towards_the_point_estimate():
    # Adding trials lowers the leverage everywhere and raises df, so the bound reaches the
    # limit later, but never beyond the line's own crossing (L - b0) / b1.
    fit = _intercept_fit(SPEEDS, FORCES)
    levels = dict(alpha=0.1, coverage=0.95, confidence=0.9, basis="prediction")
    before = design_crossing(fit, SPEEDS, 220.0, **levels)
    after = design_crossing(fit, SPEEDS + [3000.0] * 6, 220.0, **levels)
    assert before < after < fit.point_speed(220.0)


def test_through_the_origin_the_design_goes_to_the_top_of_the_window():
    # Through the origin h(x) = x^2 / sum(x_i^2): the largest candidate adds the most to
    # sum(x_i^2), so every design trial goes there.
    fit = LineFit("origin", 0.0, 0.03, 6.0)
    design, crossing = optimal_design([fit], [2000.0] * 3 + [3000.0] * 3,
                                      [3500.0, 5000.0, 7000.0, 9000.0], 6, 3, 220.0,
                                      alpha=0.1, coverage=0.95, confidence=0.9, basis="prediction")
    assert design == ((9000.0, 6),)
    assert crossing > worst_crossing([fit], [2000.0] * 3 + [3000.0] * 3, 220.0, alpha=0.1,
                                     coverage=0.95, confidence=0.9, basis="prediction")


def test_greedy_and_exchange_find_the_exhaustive_optimum_over_both_models():
    # Two models, three points of three trials over 7 candidates: the greedy choice improved
    # by exchange reaches the best of all 84 multisets (within Brent's 0.01 rpm tolerance).
    x = [1000.0, 1000.0, 2000.0, 2000.0, 3000.0, 3000.0]
    y = [35.0, 28.0, 60.0, 66.0, 85.0, 95.0]
    fits = [_intercept_fit(x, y)]
    slope = float(np.dot(x, y) / np.dot(x, x))
    resid = np.asarray(y) - slope * np.asarray(x)
    fits.append(LineFit("origin", 0.0, slope, float(np.sqrt(resid @ resid / 5))))
    candidates = [3500.0, 4500.0, 5500.0, 6500.0, 7500.0, 8500.0, 9500.0]
    design, crossing = optimal_design(fits, x, candidates, 9, 3, 220.0, alpha=0.1,
                                      coverage=0.95, confidence=0.9, basis="prediction")
    best = max(
        worst_crossing(fits, x + [c for c in combo for _ in range(3)], 220.0, alpha=0.1,
                       coverage=0.95, confidence=0.9, basis="prediction")
        for combo in itertools.combinations_with_replacement(candidates, 3)
    )
    assert crossing == pytest.approx(best, abs=0.05)
    assert sum(n for _, n in design) == 9


# --------------------------------------------------------------------------- on the twin

# Abdomen (transient limit 220 N, Table A.2 x 2) with the HOSM online at N = 400, as in the
# sample: its first-impact peak is close to proportional to speed (0.0390 N/rpm at 2000 rpm,
# 0.0385 at 5700), so a straight line holds and lack of fit rarely rejects both models.
REGION, OBSERVER, HOSM_GAIN, LIMIT = "abdomen", "hosm", 400.0, 220.0


def _first_impact_peak(speed_rpm: float) -> float:
    """[N] the twin's first-impact peak at ``speed_rpm`` without pad scatter or device noise
    (what the fit estimates: the mean force of a trial at that speed)."""
    trial = simulate_trial(TwinScenario(REGION, speed_rpm, online_observer=OBSERVER,
                                        pad_stiffness_scatter=0.0, force_noise=0.0,
                                        clock_offset=0.0),
                           observer=ObserverParams(hosm_gain=HOSM_GAIN))
    force = trial.truth.contact_torque / trial.actuator.lever_arm
    start = int(np.flatnonzero(force > 0.0)[0])
    end = start + int(np.argmax(force[start:] <= 0.0))
    return float(force[start:end].max())


@pytest.fixture(scope="module")
def true_crossing() -> float:
    """[rpm] where the twin's first-impact peak reaches the limit (Brent on the twin itself,
    about 5698 rpm)."""
    return optimize.brentq(lambda v: _first_impact_peak(v) - LIMIT, 4000.0, 7000.0, xtol=1.0)


def test_two_rounds_of_plan_simulate_analyze_narrow_the_bound_to_the_true_crossing(
        tmp_path, true_crossing, monkeypatch, capsys):
    # A first look as a lab without a plan would take it: one trial at each of 3 speeds below
    # the crossing, so the tolerance bound has df = 1 (with intercept) and lies far below.
    # Each round runs `plan` (the CLI), the exact simulate command it prints, and analyses the
    # new folder. Over campaign seeds 0-7 of this start, the distance shrank in both rounds for
    # 5 (seed 1 here); in the others the 3-trial start extrapolated close by chance (it is as
    # likely above the truth) or a round's replicates rejected both straight lines (lack of
    # fit: the force is slightly convex), which leaves the speed not determined.
    monkeypatch.chdir(tmp_path)
    assert main(["simulate", "r0", "--regions", REGION, "--speeds", "4500", "5000", "5500",
                 "--repetitions", "1", "--online-observer", OBSERVER, "--format", "csv",
                 "--seed", "1", "--observer-hosm-gain", f"{HOSM_GAIN:g}", "--quiet"]) == 0
    folder = "r0"
    distances = []
    for round_ in (1, 2):
        analysis = analyze(folder)
        region = analysis.region(REGION)
        distances.append(true_crossing - planner.bound_speed(analysis, region))
        # The planner's crossing of the tested design is the analysis's permissible speed (the
        # lower tolerance speed of the models that pass lack of fit): one basis, two users.
        x, _ = planner.fit_points(analysis, region)
        # Guarded acceptance with the twin's U = 5 N ([device]): the basis is L - U.
        assert worst_crossing(planner.line_fits(region), x, LIMIT - 5.0, alpha=0.1, coverage=0.95,
                              confidence=0.9, basis="tolerance") == pytest.approx(
            region.permissible_speed.speed_rpm, abs=0.05)
        capsys.readouterr()
        assert main(["plan", folder, "--budget", "6", "--csv", f"plan{round_}.csv",
                     "--simulate-into", f"r{round_}"]) == 0
        printed = capsys.readouterr().out
        command = next(line.strip() for line in printed.splitlines()
                       if line.strip().startswith("iso15066-report simulate"))
        with open(f"plan{round_}.csv", newline="", encoding="utf-8") as handle:
            rows = list(csv.DictReader(handle))
        speeds = [float(r["speed_rpm"]) for r in rows]
        assert {r["purpose"] for r in rows} >= {"design", "confirmation"}
        assert sum(int(r["repetitions"]) for r in rows if r["purpose"] == "design") == 6
        assert sum(int(r["repetitions"]) for r in rows if r["purpose"] == "confirmation") >= 3
        if round_ == 1:
            # Nothing tested above the point estimate yet: a bracket point above it, and the
            # planned speeds lie on both sides of the true crossing.
            assert any(r["purpose"] == "bracket" for r in rows)
            assert min(speeds) < true_crossing < max(speeds)
        for row in rows:  # every planned point is in the command
            assert f"{REGION}:{float(row['speed_rpm']):g}:" in command
        words = shlex.split(command)
        assert words[2] == f"r{round_}" and "--observer-hosm-gain" in words  # the same twin
        assert main(words[1:] + ["--quiet"]) == 0
        folder = f"r{round_}"
    final = analyze(folder)
    distances.append(true_crossing - planner.bound_speed(final, final.region(REGION)))
    # The bound stays conservative (below the truth) and each round brings it closer.
    assert all(d > 0 for d in distances), distances
    assert distances[2] < distances[1] < distances[0], distances
    # The tested speeds now bracket the true crossing.
    tested = [t.speed_rpm for t in final.trials_of(REGION)]
    assert min(tested) < true_crossing < max(tested)
    # The tested trials of round 0 were re-simulated identically (same seed per trial name).
    first = {t.trial_id: t.peak_force for t in analyze("r0").trials}
    assert {t.trial_id: t.peak_force for t in final.trials if t.trial_id in first} == first
    # The plan is part of the record: metrics.json round-trips it.
    assert final.plan is not None and final.plan.regions[0].key == REGION
    assert Analysis.from_json(final.to_json()) == final


def test_a_region_without_a_fit_gets_a_starting_design_around_the_origin_line(tmp_path):
    # One tested speed: no fit. The prior estimate is L / b1 with b1 = sum(x y) / sum(x^2) of
    # the data (the line through the origin), and the starting design is 0.7, 1.0, 1.3 x it.
    folder = tmp_path / "one"
    assert main(["simulate", str(folder), "--regions", REGION, "--speeds", "3000",
                 "--repetitions", "2", "--online-observer", OBSERVER, "--format", "csv",
                 "--quiet"]) == 0
    analysis = analyze(folder)
    region = analysis.plan.regions[0]
    assert region.status == "starting design"
    x, y = planner.fit_points(analysis, analysis.region(REGION))
    prior = LIMIT / (float(x @ y) / float(x @ x))
    assert [p.speed_rpm for p in region.points] == [
        planner.round_near(f * prior) for f in planner.STARTING_DESIGN]
    assert all(p.repetitions == 3 for p in region.points)
    assert region.confirmation_speed_rpm is None
    # The command of the planned points only: a new campaign of exactly these three points.
    only = planner.plan_tests(analysis, folder=folder, name="one", planned_only=True,
                              simulate_into="starting")
    words = shlex.split(only.simulate_command)
    points = words[words.index("--points") + 1:words.index("--online-observer")]
    assert points == [f"{REGION}:{p.speed_rpm:g}:3" for p in region.points]
    assert words[2] == "starting"
