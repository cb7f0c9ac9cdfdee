"""analyze() and its parts on hand-made trials with a known answer.

The trials are built here: a link that reaches the commanded speed before contact (so the
encoder shows the trial's speed at impact, which the plausibility check compares), gravity and
friction zero in the actuator and the ramp's inertial torque in the motor torque (so the plant
is exact: nothing but the contact is a disturbance), the contact force a half-sine pulse of known peak on the device clock, and the motor
torque exactly the one that balances the contact torque (tau_M = F l / i).
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

from iso15066_report.report.speed_reasons import note_words, provisional_words, reasons_words
from iso15066_report.report.region_reasons import (diagnostic_words, lack_of_fit_words,
                                                  model_words, response_words)
from iso15066_report import defaults
from iso15066_report.assessment.impacts import metrics
from iso15066_report.assessment.observer_scores import observer_metrics
from iso15066_report.assessment.bounds import regression
from iso15066_report.core.actuator.model import ActuatorParams, ControllerParams
from iso15066_report.assessment.record import (Analysis, AnalysisParameters, AnalysisSettings,
                                               CampaignInfo, RejectedInput)
from iso15066_report.assessment.campaign.pipeline import analyze
from iso15066_report.core.standard.iso import BODY_REGIONS, body_region
from iso15066_report.io import Trial, TrialMeta, write_trial
from iso15066_report.core.observers.estimators import ObserverParams, run_observer
from iso15066_report.assessment.trials.trial_analysis import analyze_trial
from iso15066_report.assessment.campaign.aggregate import assemble



from synthetic_trial import ACTUATOR, RPM, make_trial  # noqa: E402
from iso15066_report.report.blocker_words import blocker_words
from iso15066_report.report.check_words import check_words, trial_words
from iso15066_report.report.trial_warnings import trial_warnings
from iso15066_report.report.verdict_reasons import verdict_words  # noqa: E402


def test_trial_peak_margin_and_verdict_are_the_hand_values() -> None:
    outcome = analyze_trial(make_trial("abdomen", 3000.0, 1, 180.0, noise=0.0))
    row = outcome.result
    assert len(row.impacts) == 1
    # 2 kHz samples of a 0.3 s half-sine hit its peak within 1 - cos(pi 0.00025/0.3) ~ 3e-6.
    assert row.peak_force == pytest.approx(180.0, rel=1e-5)
    assert row.margin == pytest.approx(220.0 - 180.0, abs=1e-3)  # abdomen transient 220 N
    assert row.margin_percent == pytest.approx(100 * 40 / 220, abs=1e-3)
    assert row.transient.verdict == "PASS" and row.verdict == "PASS"
    # 0.3 s contact: nothing after 0.5 s, so the quasi-static check passes without a value.
    assert row.quasi_static.value is None and row.quasi_static.verdict == "PASS"
    assert row.sample_rate == pytest.approx(1000.0) and row.device_sample_rate == pytest.approx(2000.0)
    fail = analyze_trial(make_trial("abdomen", 6000.0, 1, 250.0)).result
    assert fail.verdict == "FAIL" and fail.margin == pytest.approx(-30.0, abs=0.5)


def test_clamp_fails_the_quasi_static_limit_but_not_the_transient_one() -> None:
    # 60 N pulse on a 120 N hold until 2.0 s: peak 180 N < 220 N, but 120 N > 110 N after 0.5 s.
    row = analyze_trial(make_trial("abdomen", 2000.0, 1, 60.0, hold=120.0, noise=0.0)).result
    assert row.transient.verdict == "PASS"
    assert row.quasi_static_force == pytest.approx(120.0, abs=1e-9)
    assert row.quasi_static.verdict == "FAIL"
    assert row.quasi_static.margin == pytest.approx(110.0 - 120.0, abs=1e-9)
    assert row.verdict == "FAIL"


def test_measured_torque_is_force_times_lever_arm_and_metrics_match_the_observers() -> None:
    trial = make_trial("lower_legs", 3000.0, 1, 150.0, starts=(0.8, 1.9), seed=4)
    row = analyze_trial(trial).result
    assert len(row.impacts) == 2  # two contacts 1.1 s apart: two impacts, not one
    dt = 0.001
    for name in ("simple", "hosm"):
        estimate = run_observer(name, trial.motor_position, trial.motor_torque, dt, ACTUATOR,
                                ObserverParams()).estimate
        measured = trial.force_on_control_clock * ACTUATOR.lever_arm
        control = metrics.segment_impacts(trial.t, trial.force_on_control_clock)
        for k, impact in enumerate(row.impacts):
            got = next(m for m in impact.observers if m.observer == name)
            # The measured peak is the device peak x l to the interpolation error (< 0.2 %).
            assert got.measured_peak_raw == pytest.approx(impact.peak_force * ACTUATOR.lever_arm,
                                                          rel=2e-3)
            # Smoothed: 0.18 % off a half-sine's peak plus the raw maximum's noise bias (a few
            # sigma of the device's noise x l, < 1 % of this 150 N contact).
            assert got.measured_peak < got.measured_peak_raw
            assert got.measured_peak == pytest.approx(got.measured_peak_raw, rel=1e-2)
            next_onset = control[k + 1].onset if k + 1 < len(control) else None
            # The report's basis: the moving average over 1/10 of the measured half-width, the
            # window capped at 0.5 s after onset (observer_metrics module notes).
            basis = observer_metrics.impact_basis(trial.t, measured, control[k],
                                                  next_onset=next_onset)
            assert impact.smoothing_window == pytest.approx(basis.smoothing_window, abs=1e-12)
            direct = observer_metrics.estimate_metrics(
                trial.t, measured, estimate, control[k], observer=name,
                previous_end=control[k - 1].end if k else None, next_onset=next_onset,
                smoothing_samples=basis.smoothing_samples,
                transient_duration=defaults.QUASI_STATIC_DELAY)
            assert got.nu == pytest.approx(direct.nu, abs=1e-9)
            assert got.half_width == pytest.approx(direct.half_width, abs=1e-9)


def test_device_clock_offset_is_applied_before_comparing() -> None:
    # The same contact recorded with the device clock 50 ms behind: identical results on the
    # control clock (the offset is a multiple of the device period, so the samples coincide).
    aligned = analyze_trial(make_trial("chest", 3000.0, 1, 150.0, noise=0.0)).result
    shifted = analyze_trial(make_trial("chest", 3000.0, 1, 150.0, noise=0.0,
                                       offset=0.05)).result
    assert shifted.impacts[0].onset_time == pytest.approx(aligned.impacts[0].onset_time, abs=1e-9)
    for a, b in zip(aligned.impacts[0].observers, shifted.impacts[0].observers):
        assert b.nu == pytest.approx(a.nu, abs=1e-9)


def test_trial_without_contact_is_not_assessed_and_kept_out_of_the_fit() -> None:
    row = analyze_trial(make_trial("abdomen", 3000.0, 1, 0.0, noise=0.5)).result
    assert row.impacts == () and row.verdict == "NOT ASSESSED"
    assert row.reason is not None and row.reason.code == "no_impact_detected"
    assert "no impact detected" in trial_words(row)


def _campaign(trials: list[Trial]) -> Analysis:
    outcomes = [analyze_trial(t) for t in trials]
    return assemble(outcomes, [RejectedInput("broken.mcap", "truncated MCAP")],
                    parameters=AnalysisParameters(ACTUATOR, ControllerParams(), ObserverParams(),
                                                  AnalysisSettings()),
                    campaign=CampaignInfo("C", "dev", (), "logs", None, None, None))


def test_region_fit_speeds_and_overall_minimum() -> None:
    rng = np.random.default_rng(8)
    slopes = {"abdomen": 0.030, "lower_legs": 0.020}  # [N/rpm]
    # each trial its own device noise (seed), as independent recordings have: with one noise
    # sample shared the records would be one recording rescaled (issue 27, duplicate_evidence)
    trials = [make_trial(region, speed, rep, slope * speed + rng.normal(0, 3),
                         seed=100 * k + int(speed) // 1000 * 10 + rep)
              for k, (region, slope) in enumerate(slopes.items())
              for speed in (1000.0, 2000.0, 3000.0, 4000.0) for rep in (1, 2, 3)]
    trials.append(make_trial("face", 1000.0, 1, 40.0))
    analysis = _campaign(trials)
    assert [r.key for r in analysis.regions] == ["face", "abdomen", "lower_legs"]  # table order
    abdomen = analysis.region("abdomen")
    rows = analysis.trials_of("abdomen")
    assert [r.speed_rpm for r in rows] == sorted(r.speed_rpm for r in rows)
    # x: per trial the lower of the commanded and the measured contact speed, repetitions
    # grouped by the commanded one (issue 22 point 5)
    assert all(r.fit_speed_rpm <= r.speed_rpm for r in rows)
    expected = regression.fit_both([r.fit_speed_rpm for r in rows], [r.peak_force for r in rows],
                                   limit=220.0, alpha=0.1, groups=[r.speed_rpm for r in rows])
    assert abdomen.fits == expected  # the region's fits are the regression of its rows
    chosen = abdomen.fit(abdomen.chosen_model)
    assert abdomen.conservative_speed == chosen.conservative_speed
    # The number is the tolerance speed's; it is provisional: broken.mcap was rejected and
    # [trials] does not give its region (it may be an abdomen trial that failed), and no trial
    # has a pressure input (a pressure failure below the speed could not be seen).
    permissible = abdomen.permissible_speed
    assert (permissible.status, permissible.speed_rpm, permissible.extrapolated) == (
        chosen.tolerance_speed.status, chosen.tolerance_speed.speed_rpm,
        chosen.tolerance_speed.extrapolated)
    assert permissible.provisional and not chosen.tolerance_speed.provisional
    assert permissible.reasons[:len(chosen.tolerance_speed.reasons)] == \
        chosen.tolerance_speed.reasons
    assert note_words(permissible).startswith(note_words(chosen.tolerance_speed))
    assert "broken.mcap" in note_words(permissible) and \
        "pressure of this region is not assessed" in note_words(permissible)
    # Face has one speed: insufficient data, so the campaign's maximum is not determined
    # (issue 9 point 2: no region drops out of it), and the face is named.
    overall = analysis.overall
    face = analysis.region("face")
    assert face.permissible_speed.status == "insufficient data"
    assert face.transient_contact_advised_against and "not permissible" in verdict_words(face.verdict_reason, face.validation)
    # (seed 8: with seed 7 the lower legs' line with intercept failed lack of fit, p = 0.082,
    # and since issue 22 the origin line nested in it no longer gives their speed)
    assert all(f.lack_of_fit.passed for r in ("abdomen", "lower_legs")
               for f in analysis.region(r).fits if f.model == "intercept")
    assert overall.regions_without_bound == ("face",)
    assert overall.motor_speed_rpm is None and overall.status == "not determined"
    assert set(overall.regions_not_assessed) == set(BODY_REGIONS) - {"face", "abdomen",
                                                                       "lower_legs"}
    # Every region passes, but broken.mcap was rejected: its trial might have failed, so the
    # campaign is INCOMPLETE (issue 14), never PASS, and the reason names the file; the face
    # adds the speed it lacks.
    # Every trial passes at its own speed; without an operating speed the regions are
    # characterised (issue 16), which adds the no_operating_speed reason.
    assert all(r.trials_verdict == "PASS" for r in analysis.regions)
    assert all(r.verdict == "CHARACTERISED" for r in analysis.regions)
    assert overall.verdict == "INCOMPLETE"
    # The trials carry no pressure input either: a second reason (issue 10), naming the regions;
    # and the face adds the speed it lacks (issue 9).
    kinds = [b.kind for b in overall.blockers]
    assert kinds[:1] == ["rejected_input"] and "broken.mcap" in blocker_words(overall.blockers[0])
    # no [device] U under guarded acceptance: no guard band, never a PASS (issue 21)
    assert sorted(kinds[1:]) == ["measurement_uncertainty_not_stated", "no_operating_speed",
                                 "pressure_not_assessed", "speed_not_determined"]
    pressure = next(b for b in overall.blockers if b.kind == "pressure_not_assessed")
    assert "Face, Abdomen, Lower legs" in blocker_words(pressure)
    speed_blocker = next(b for b in overall.blockers if b.kind == "speed_not_determined")
    assert "Face" in blocker_words(speed_blocker)
    # Without the face: lower legs reach 260 N at 0.020 N/rpm (~13 000 rpm), the abdomen
    # 220 N at 0.030 N/rpm (~7300 rpm), so the abdomen's permissible speed is the maximum.
    overall = _campaign([t for t in trials if t.meta.body_region != "face"]).overall
    assert overall.limiting_region == "abdomen"
    assert overall.motor_speed_rpm == abdomen.permissible_speed.speed_rpm
    assert overall.load_speed_rpm == pytest.approx(overall.motor_speed_rpm / 222.0, rel=1e-12)
    assert overall.contact_speed == pytest.approx(
        overall.load_speed_rpm * 2 * math.pi / 60 * 0.145, rel=1e-12)


def test_energy_model_uses_the_virtual_inertia_of_the_controller() -> None:
    analysis = _campaign([make_trial("abdomen", s, 1, 0.03 * s) for s in (1e3, 2e3, 3e3)])
    abdomen = analysis.region("abdomen")
    # J_d = J_hat / 2 = 0.62225 kg m^2: m_R = J_d / l^2 = 29.60 kg; with J_hat 59.19 kg.
    assert abdomen.energy_model.robot_mass == pytest.approx(0.62225 / 0.145**2, rel=1e-12)
    assert abdomen.energy_model_reflected.robot_mass == pytest.approx(59.19, abs=0.01)
    # DESIGN.md: with J_hat, v_max = 0.450 m/s = 6580 rpm at the motor.
    assert abdomen.energy_model_reflected.contact_speed == pytest.approx(0.450, abs=5e-4)
    # Smaller robot mass, smaller reduced mass, higher permitted speed.
    assert abdomen.energy_model.contact_speed > abdomen.energy_model_reflected.contact_speed


def test_observer_aggregates_count_the_impacts_they_stand_on() -> None:
    trials = [make_trial("chest", s, r, 0.03 * s, starts=(0.6, 1.8), seed=r)
              for s in (1e3, 2e3, 3e3) for r in (1, 2)]
    analysis = _campaign(trials)
    comparison = analysis.region("chest").observers
    simple = next(a for a in comparison.aggregates if a.observer == "simple")
    every = [m for t in analysis.trials for i in t.impacts for m in i.observers
             if m.observer == "simple"]
    assert simple.n_impacts == len(every) == 12  # 6 trials x 2 impacts
    assert simple.mean_abs_nu == pytest.approx(np.mean([m.abs_nu for m in every]), rel=1e-12)
    assert comparison.gamma.n_impacts <= 12
    trace = comparison.trace
    assert trace is not None and len(trace.time) <= 400
    assert len(trace.time) == len(trace.measured_torque) == len(trace.hosm_estimate)


@pytest.fixture(scope="module")
def campaign_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real campaign folder: ROS 2 MCAP files by the package's writer, one corrupt file."""
    folder = tmp_path_factory.mktemp("campaign")
    for speed in (1000.0, 2000.0, 3000.0):
        for rep in (1, 2):
            trial = make_trial("abdomen", speed, rep, 0.03 * speed + 2 * rep, seed=rep)
            write_trial(trial, folder, f"abdomen_{int(speed)}_r{rep}")
    data = (folder / "abdomen_1000_r1.mcap").read_bytes()
    (folder / "zz_truncated.mcap").write_bytes(data[: len(data) // 3])
    return folder


def test_analyze_is_the_same_with_one_or_two_jobs_and_round_trips(campaign_folder: Path) -> None:
    seen: list[tuple[int, int]] = []
    one = analyze(campaign_folder, jobs=1, progress=lambda d, n: seen.append((d, n)))
    two = analyze(campaign_folder, jobs=2)
    assert one.to_json() == two.to_json()  # deterministic order and numbers whatever jobs
    assert seen[-1] == (7, 7) and [d for d, _ in seen] == list(range(1, 8))
    assert Analysis.from_json(one.to_json()) == one
    assert [r.path for r in one.rejected] == ["zz_truncated.mcap"]
    assert {f.path: f.status for f in one.inputs}["zz_truncated.mcap"] == "rejected"
    assert len(one.trials) == 6
    assert one.campaign.date == "2025-12-06"  # 1.765e18 ns after the epoch, from the logs
    assert one.region("abdomen").trials_verdict == "PASS"
    assert json.loads(one.to_json())["overall"]["limiting_region"] == "abdomen"


def test_alpha_argument_sets_the_band_level(campaign_folder: Path) -> None:
    analysis = analyze(campaign_folder, alpha=0.05)
    assert analysis.parameters.settings.alpha == 0.05
    assert analysis.region("abdomen").fit("origin").alpha == 0.05


def test_reimpact_keeps_the_pre_contact_baseline() -> None:
    # Second contact 0.15 s after the first ends: its pre-onset window lies in the first
    # impact's decaying estimate, so the baseline before the first contact is used for both
    # (a baseline from the tail would shrink the second peak).
    trial = make_trial("abdomen", 3000.0, 1, 150.0, starts=(1.0, 1.45), noise=0.0)
    row = analyze_trial(trial).result
    assert len(row.impacts) == 2
    for name in ("simple", "hosm"):
        first, second = (next(m for m in i.observers if m.observer == name)
                         for i in row.impacts)
        assert second.baseline == first.baseline


def test_fit_takes_first_impacts_and_a_harder_reimpact_still_fails_the_trial() -> None:
    # Issue 9 point 3: each trial's first impact (at the commanded speed) is the fit's y; a
    # re-impact is checked against the limits (here 240 N > 220 N fails the trial) and, being
    # above the first impact, flagged in words (the controller drives into the body again).
    trials = [make_trial("abdomen", s, 1, 0.03 * s, noise=0.0) for s in (2000.0, 4000.0)]
    trials.append(make_trial("abdomen", 3000.0, 1, 90.0, starts=(1.0, 1.6), peaks=(90.0, 240.0),
                             noise=0.0))
    analysis = _campaign(trials)
    row = next(t for t in analysis.trials if t.speed_rpm == 3000.0)
    assert row.first_impact_force == pytest.approx(90.0, abs=0.5)
    assert row.reimpact_force == pytest.approx(240.0, abs=0.5)
    assert row.peak_force == pytest.approx(240.0, abs=0.5) and row.verdict == "FAIL"
    assert row.reimpact_above_first
    assert any("re-impact of 240" in w and "drives into the body again" in w
               for w in trial_warnings(row))
    fit = analysis.region("abdomen").fit("origin")
    # Through the origin on (2000, 60), (3000, 90), (4000, 120): exactly 0.03 N/rpm.
    assert fit.slope == pytest.approx(0.03, rel=2e-3)


def test_csv_campaign_lists_every_input_with_its_sha256(tmp_path: Path) -> None:
    # A CSV pair carries no metadata: campaign.toml's [trials] table gives it, with a 2 cm^2
    # pad, so the pressure checks run. Every file the numbers rest on is listed with its hash.
    import hashlib

    from iso15066_report.io import CampaignConfig, TrialEntry, campaign_toml_text

    entries = {}
    for speed in (1000.0, 2000.0, 3000.0):
        trial = make_trial("chest", speed, 1, 0.03 * speed)
        trial = trial.replace(meta=dataclasses.replace(trial.meta, contact_area=2e-4))
        name = f"chest_{int(speed)}"
        write_trial(trial, tmp_path, name, fmt="csv")
        entries[f"{name}.csv"] = TrialEntry.from_meta(trial.meta)
    (tmp_path / "campaign.toml").write_text(campaign_toml_text(CampaignConfig(trials=entries)))
    analysis = analyze(tmp_path)
    listed = {f.path: f for f in analysis.inputs}
    assert set(listed) == {"campaign.toml"} | {f"chest_{s}{ext}" for s in (1000, 2000, 3000)
                                               for ext in (".csv", ".force.csv")}
    for path, entry in listed.items():
        assert entry.sha256 == hashlib.sha256((tmp_path / path).read_bytes()).hexdigest()
    assert listed["campaign.toml"].status == "configuration"
    row = analysis.trials_of("chest")[2]
    # Pressure = 90 N / 2 cm^2 = 45 N/cm^2 against the chest's lowest transient limit,
    # 2 x 120 N/cm^2 (sternum, Table A.2) = 2.4e6 Pa.
    transient_pressure = row.pressures[0]
    assert transient_pressure.value == pytest.approx(row.peak_force / 2e-4, rel=1e-12)
    assert transient_pressure.limit == pytest.approx(2.4e6)
    assert transient_pressure.verdict == "PASS"


def test_measured_torque_follows_the_twins_true_contact_torque() -> None:
    # The virtual twin knows the true contact torque; force x lever arm after the reader's
    # alignment must reproduce its peak within 2 % (device noise 0.5 N class, 2 kHz sampling).
    from iso15066_report.twin.scenario import TwinScenario
    from iso15066_report.twin.trial import simulate_trial

    trial = simulate_trial(TwinScenario("abdomen", 4000.0, 1, "hosm", seed=3))
    assert trial.truth is not None and trial.truth.clock_offset is not None
    row = analyze_trial(trial.replace(clock_offset=trial.truth.clock_offset)).result
    true_peak = float(np.max(trial.truth.contact_torque))
    measured = max(m.measured_peak for i in row.impacts for m in i.observers)
    assert measured == pytest.approx(true_peak, rel=0.02)


SAMPLE_LOGS = Path(__file__).resolve().parents[1] / "csv_campaign"  # 30 CSV trials of the twin


def test_csv_campaign_end_to_end() -> None:
    analysis = analyze(SAMPLE_LOGS, jobs=2)
    assert analysis.rejected == ()
    assert len(analysis.trials) == 30  # 3 regions x 5 speeds x 2 repetitions (README)
    assert [r.key for r in analysis.regions] == ["skull_and_forehead", "chest", "abdomen"]
    for row in analysis.trials:
        # The trial verdict is the transient check of its own peak (no clamping in the twin),
        # except that a pass whose force record ends in a new contact (a rebound still above
        # the threshold at the record's end) is NOT ASSESSED: the force after 0.5 s is unknown.
        limit = body_region(row.body_region).transient_force_limit
        unmeasured = any(i.quasi_static.verdict == "NOT ASSESSED" for i in row.impacts)
        expected = "PASS" if row.peak_force <= limit else "FAIL"
        if expected == "PASS" and unmeasured:
            expected = "NOT ASSESSED"
        assert row.verdict == expected
        assert row.peak_measured and row.transient.verdict == ("PASS" if row.peak_force <= limit
                                                               else "FAIL")
    for region in analysis.regions:
        # The region's proportional fit is the closed form sum(x F) / sum(x^2) of its rows
        # (only twin-independent facts here: the twin's physics is tested by its own tests).
        # It is fitted on each trial's first impact (issue 9), not its largest peak, against
        # the speed really driven: the lower of commanded and measured (issue 22 point 5).
        rows = analysis.trials_of(region.key)
        x = np.array([min(r.speed_rpm, r.contact_speed_rpm or r.speed_rpm) for r in rows])
        f = np.array([r.impacts[0].peak_force for r in rows])
        assert region.fit("origin").slope == pytest.approx(float(x @ f / (x @ x)), rel=1e-10)
        assert region.max_peak_force == max(r.peak_force for r in rows)
        if region.key == "skull_and_forehead":
            # Judged at the quasi-static 130 N (issue 10: ISO/TS 15066 advises against
            # transient contact with the head), which every tested skull peak exceeds.
            assert (region.speed_force_limit, region.speed_limit_basis) == (130.0, "quasi-static")
            assert min(f) > 130.0
        else:
            assert region.speed_limit_basis == "transient"
        # Force rises with speed in every region, so the speeds are ordered; fitted on first
        # impacts the skull's line starts near 0 N, so its speeds are numbers too (issue 9).
        assert (region.tolerance_speed.speed_rpm < region.conservative_speed.speed_rpm
                < region.allowed_speed.speed_rpm)
    overall = analysis.overall
    # The maximum is the minimum of the regions' permissible speeds when every region has one,
    # else not determined with the regions named (never the minimum of the others).
    permissible = [r.permissible_speed.speed_rpm for r in analysis.regions]
    if None in permissible:
        assert overall.motor_speed_rpm is None and overall.status == "not determined"
        assert set(overall.regions_without_bound) == {
            r.key for r in analysis.regions if r.permissible_speed.speed_rpm is None}
    else:
        assert overall.motor_speed_rpm == min(permissible)
    # The reasons' words, as the analysis wrote them into metrics.json before the codes.
    chest, abdomen = analysis.region("chest"), analysis.region("abdomen")
    level = "upper tolerance bound (95 % of contacts, 90 % confidence)"
    assert model_words(chest.chosen_model_reasons, chest.fits) == (
        f"the lower {level} speed of the two models (with intercept 3422 rpm, through the "
        "origin 3443 rpm); with intercept passes lack of fit (p = 0.653); through the origin "
        "passes lack of fit (p = 0.661); speeds derived against 275.0 N, the largest reading "
        "that conforms to the 280 N limit under guarded acceptance (U = 5 N)")
    assert [diagnostic_words(d) for d in chest.fit("intercept").diagnostics] == [
        "", "residual variance changes with speed (p = 0.0188 < 0.05)"]
    assert [r.code for r in abdomen.chosen_model_reasons] == ["no_line_fits",
                                                               "guarded_acceptance"]
    assert model_words(abdomen.peak_chosen_model_reasons, abdomen.peak_fits) == (
        "with intercept fails lack of fit (p = 0.0485); through the origin fails lack of fit "
        f"(p = 0.0226): no line is used; through the origin is drawn, it has the lower {level} "
        "speed")
    assert response_words(abdomen.response_reason) == (
        "the first-impact line gives no permissible speed")
    assert lack_of_fit_words(abdomen.fit("intercept").lack_of_fit) == (
        "lack of fit (p = 0.0485 < 0.1): the straight line does not describe these data")
    assert Analysis.from_json(analysis.to_json()) == analysis


def test_empty_campaign_assesses_nothing_and_passes_nothing(tmp_path: Path) -> None:
    analysis = analyze(tmp_path)
    assert analysis.trials == () and analysis.regions == ()
    assert analysis.overall.verdict == "NOT ASSESSED"
    assert analysis.overall.motor_speed_rpm is None
    assert analysis.overall.regions_not_assessed == tuple(BODY_REGIONS)


def test_missing_folder_is_a_clear_error(tmp_path: Path) -> None:
    from iso15066_report.errors import CampaignConfigError

    with pytest.raises(CampaignConfigError, match="not a campaign folder"):
        analyze(tmp_path / "nope")


def test_force_record_ending_in_contact_leaves_the_quasi_static_check_not_assessed() -> None:
    """A force record that stops mid-contact (a salvaged truncated file) has not measured the
    force 0.5 s after onset: the quasi-static check is NOT ASSESSED, never a silent PASS, and so
    are the impact and the trial; the same trial recorded to its end passes. The record runs
    0.75 s past the first onset (issue 27: a shorter one is ``recording_short`` as a whole, see
    below), into a second contact it cuts 0.1 s after that contact's onset."""
    full = make_trial("abdomen", 3000.0, 1, 180.0, noise=0.0, starts=(1.0, 1.65))
    keep = full.force_t < 1.75  # pulses from 1.0 to 1.3 s and from 1.65 to 1.95 s
    cut = full.replace(force_t=full.force_t[keep], force=full.force[keep])
    row = analyze_trial(cut).result
    assert len(row.impacts) == 2
    # the control record goes on to 3 s: the force record's shortfall is flagged as before
    assert [f.kind for f in row.flags] == ["force_record_short"]
    impact = row.impacts[1]
    assert impact.transient.verdict == "PASS"  # 180 N x sin(pi/3) seen, below 220 N
    assert impact.quasi_static.verdict == "NOT ASSESSED"
    assert [r.code for r in impact.quasi_static.reasons] == ["record_ends_in_contact"]
    assert "ends in contact" in check_words(impact.quasi_static)
    assert impact.verdict == "NOT ASSESSED" and row.verdict == "NOT ASSESSED"
    assert row.quasi_static.verdict == "NOT ASSESSED"  # the trial's worst quasi-static check
    assert analyze_trial(full).result.verdict == "PASS"
    # In a region the not-assessed trial is named; its measured peak stays in the fit (n = 4).
    others = [make_trial("abdomen", v, 1, 0.03 * v, noise=0.0, seed=k)
              for k, v in enumerate((2000.0, 4000.0, 5000.0))]
    region = _campaign([cut, *others]).regions[0]
    assert region.trials_verdict == "PASS" and region.fits[1].n == 4
    assert "1 trials not assessed (a check could not be made)" in verdict_words(region.verdict_reason, region.validation)
    # The record cut 0.2 s after the only onset is too short to show a re-impact (0.6 s):
    # every check it would pass is NOT ASSESSED, its transient too (issue 27 point 2).
    early = full.replace(force_t=full.force_t[full.force_t < 1.2],
                         force=full.force[full.force_t < 1.2])
    short = analyze_trial(early).result
    assert [f.kind for f in short.flags] == ["force_record_short", "recording_short"]
    assert short.transient.verdict == "NOT ASSESSED" and short.verdict == "NOT ASSESSED"


def test_a_head_contact_between_the_quasi_static_and_transient_limit_fails_by_default() -> None:
    """Skull and forehead: 130 N quasi-static, 260 N transient (Table A.2 x 2). ISO/TS 15066
    advises against transient contact there, so by default (head_transient_limit =
    "quasi-static") a 200 N contact is judged against 130 N, the same limit the permissible speed
    is derived against: FAIL with a margin of 130 - 200 = -70 N before U. Asked for the transient
    rule, the same contact is judged against 260 N (margin +60 N before U) and passes force."""
    trial = make_trial("skull_and_forehead", 800.0, 1, 200.0, noise=0.0)
    default = analyze_trial(trial).result
    assert default.transient.limit == 130.0
    assert default.transient.value == pytest.approx(200.0, rel=1e-3)
    assert default.transient.verdict == "FAIL" and default.verdict == "FAIL"
    assert [r.code for r in default.transient.reasons] == ["head_quasi_static_limit"]
    assert "quasi-static limit" in check_words(default.transient)
    transient = analyze_trial(trial, settings=AnalysisSettings(head_transient_limit="transient"))
    assert transient.result.transient.limit == 260.0
    assert transient.result.transient.verdict == "PASS"
    # The chest keeps its transient limit whatever the head rule (280 N).
    chest = analyze_trial(make_trial("chest", 800.0, 1, 200.0, noise=0.0)).result
    assert chest.transient.limit == 280.0 and chest.transient.verdict == "PASS"
