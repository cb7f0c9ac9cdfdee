"""Honest observer metrics (issue 12): smoothed peaks, identical filtering, transient impacts
only, Levant's condition per impact, the free-motion model-fit diagnostic."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from iso15066_report.assessment.observer_scores import observer_evaluation as oe
from iso15066_report.assessment.observer_scores import free_motion as fm
from iso15066_report.assessment.observer_scores import observer_metrics as om
from iso15066_report.core.actuator.model import ActuatorParams
from iso15066_report.assessment.verdicts.overall import overall_verdict
from iso15066_report.io import Trial, TrialMeta, load_campaign_config, read_trial
from iso15066_report.assessment.impacts.metrics import segment_impacts
from iso15066_report.core.observers.estimators import ObserverParams, lowpass, run_hosm, run_simple
from iso15066_report.assessment.trials.trial_analysis import analyze_trial
from iso15066_report.report.blocker_words import blocker_words
from iso15066_report.report.check_words import impact_kind_words
from iso15066_report.report.finding_words import free_motion_words
from iso15066_report.report.trial_warnings import trial_warnings

DT = 0.001
ACTUATOR = ActuatorParams()
SAMPLE = Path(__file__).resolve().parents[1] / "csv_campaign"  # the CSV campaign (the twin, CSV pairs)


def _half_sine(t: np.ndarray, start: float, width: float, amplitude: float) -> np.ndarray:
    inside = (t > start) & (t < start + width)
    return np.where(inside, amplitude * np.sin(np.pi * (t - start) / width), 0.0)


def _held_trial(force_at, duration: float = 3.0, noise: float = 0.0, seed: int = 0) -> Trial:
    """The link held still against an obstacle pressing with ``force_at(t)`` [N]: the motor
    torque balances the contact torque, so tau_d = force x l exactly (Eq. 16, theta_L' = 0)."""
    t = np.arange(0.0, duration, DT)
    device_t = np.arange(0.0, duration, DT / 2)
    rng = np.random.default_rng(seed)
    meta = TrialMeta(trial_id="held", body_region="abdomen", speed_rpm=3000.0, repetition=1,
                     source_file="held.mcap")
    return Trial(t=t, motor_position=np.zeros_like(t),
                 motor_torque=force_at(t) * ACTUATOR.lever_arm / ACTUATOR.gear_ratio,
                 force_t=device_t, force=force_at(device_t) + rng.normal(0, noise, device_t.size),
                 meta=meta, actuator=ACTUATOR, clock_offset=0.0)


def test_moving_average_lowers_a_half_sine_peak_by_the_dirichlet_factor_only() -> None:
    # 0.3 s half-sine: half-width H = 0.2 s, window H / 10 = 20 ms -> 21 samples at 1 kHz.
    t = np.arange(0.0, 1.0, DT)
    tau = _half_sine(t, 0.2, 0.3, 10.0)
    impact = segment_impacts(t, tau, noise_std=0.01)[0]
    basis = om.impact_basis(t, tau, impact)
    assert basis.measured_half_width == pytest.approx(0.2, abs=1e-4)
    assert basis.smoothing_samples == 21
    # Centred mean of 21 samples of cos(pi k dt / 0.3), k = -10..10 (the peak lies on a sample).
    k = np.arange(-10, 11)
    factor = float(np.mean(np.cos(np.pi * k * DT / 0.3)))
    assert factor == pytest.approx(math.sin(math.pi * 0.021 / 0.6) / (math.pi * 0.021 / 0.6),
                                   abs=1e-5)  # sin(x)/x, x = pi W / (2 D): 0.2 % off
    smooth = om.moving_average(tau, basis.smoothing_samples)
    assert smooth.max() == pytest.approx(10.0 * factor, rel=1e-9)


def test_smoothed_peak_removes_the_chattering_bias_of_the_raw_maximum() -> None:
    # Issue 12: a 10 N m half-sine estimated with HOSM-like chattering (sigma 0.65 N m, white at
    # 1 kHz). The raw maximum sits about 2 to 3 sigma above the peak, +13 % or more; after the
    # 21-sample average sigma is 0.65 / sqrt(21) = 0.14 N m, so the peak is within 3 %.
    t = np.arange(0.0, 2.0, DT)
    tau = _half_sine(t, 0.8, 0.3, 10.0)
    rng = np.random.default_rng(12)
    estimate = tau + rng.normal(0.0, 0.65, t.size)
    impact = segment_impacts(t, tau, noise_std=0.01)[0]
    basis = om.impact_basis(t, tau, impact)
    m = om.estimate_metrics(t, tau, estimate, impact, observer="hosm",
                            smoothing_samples=basis.smoothing_samples, transient_duration=0.5)
    assert m.nu_raw is not None and m.nu_raw > 0.10
    assert abs(m.nu) < 0.03
    assert m.measured_peak_raw == pytest.approx(10.0, rel=1e-4)


def test_a_slow_rest_on_the_pad_is_a_rest_segment_kept_out_of_the_averages() -> None:
    # A 150 N impact at 0.5 s, then from 1.5 s the link settles onto the pad: the force rises
    # as 40 (1 - cos) over 0.6 s to 80 N and stays: it never falls to half within 0.5 s.
    def force(t: np.ndarray) -> np.ndarray:
        settle = np.clip((t - 1.5) / 0.6, 0.0, 1.0)
        rest = np.where(t > 1.5, 40.0 * (1.0 - np.cos(np.pi * settle)), 0.0)
        return _half_sine(t, 0.5, 0.3, 150.0) + rest

    outcome = analyze_trial(_held_trial(force, duration=3.5))
    kinds = [i.kind for i in outcome.result.impacts]
    assert kinds == ["transient", "rest"]
    assert outcome.result.impacts[1].rest_window is not None
    assert "rest on the pad" in impact_kind_words(outcome.result.impacts[1])
    comparison = oe.observer_comparison([outcome.result], None)
    assert [a.n_impacts for a in comparison.aggregates] == [1, 1]  # the transient only
    assert [(r.impact_index, round(r.peak_force)) for r in comparison.rest_segments] == [(1, 80)]
    # The trace shows the transient impact, not the rest.
    assert outcome.trace is not None and outcome.trace.impact_index == 0


def test_levant_condition_is_checked_against_the_half_sines_rate() -> None:
    # 20 N m half-sine of 0.3 s: max |d tau/dt| = pi A / D = 209.4 N m/s at onset, so
    # N >= 209.4 / J_hat = 168.3 rad/s^3 (J_hat = 1.2445 kg m^2, Table 2).
    amplitude = 20.0 / ACTUATOR.lever_arm  # [N]
    trial = _held_trial(lambda t: _half_sine(t, 1.0, 0.3, amplitude))
    expected = math.pi * 20.0 / 0.3 / ACTUATOR.reflected_inertia
    low = analyze_trial(trial, ObserverParams(hosm_gain=50.0)).result.impacts[0].levant
    high = analyze_trial(trial, ObserverParams(hosm_gain=400.0)).result.impacts[0].levant
    assert low is not None and high is not None
    # A moving average never raises the largest slope; at the onset's kink it lowers it by
    # less than 1 % (the 21-sample window is 7 % of the pulse).
    assert expected * 0.99 < low.required_gain <= expected
    assert low.max_torque_rate == pytest.approx(low.required_gain * ACTUATOR.reflected_inertia,
                                                rel=1e-12)
    assert not low.satisfied and low.hosm_gain == 50.0
    assert high.satisfied


def test_identical_filtering_feeds_both_observers_the_same_lowpassed_inputs() -> None:
    # Seed Sections 5.3 and 5.4: the same low-pass on current and speed (torque and position)
    # for both observers; the filter acts on the observers' inputs, not on their outputs.
    t = np.arange(0.0, 2.0, DT)
    count = 2 * np.pi / 16384  # a quantised encoder, a link moving back and forth
    load = 0.3 * np.sin(2 * np.pi * 0.7 * t) + 0.1 * t
    position = count * np.floor(ACTUATOR.gear_ratio * load / count)
    torque = _half_sine(t, 0.5, 0.2, 30.0) * ACTUATOR.lever_arm / ACTUATOR.gear_ratio + 0.01
    params = ObserverParams(hosm_gain=400.0)
    simple = run_simple(position, torque, DT, ACTUATOR, params)
    # The HOSM's filtered angle has exactly the simple DOB's low-passed speed as its rate (a
    # linear filter started at rest commutes with the backward difference).
    filtered_angle = lowpass(position, params.lowpass_cutoff, DT)
    motor_speed = ACTUATOR.gear_ratio * simple.load_velocity
    np.testing.assert_allclose(np.diff(filtered_angle) / DT, motor_speed[1:], rtol=0,
                               atol=1e-7 * float(np.abs(motor_speed).max()))
    meta = TrialMeta(trial_id="moving", body_region="abdomen", speed_rpm=3000.0, repetition=1)
    trial = Trial(t=t, motor_position=position, motor_torque=torque, force_t=t,
                  force=np.zeros_like(t), meta=meta, actuator=ACTUATOR, clock_offset=0.0)
    estimates = oe.observer_estimates(trial, params)
    identical = oe.identically_filtered(estimates, params, DT)
    assert identical["simple"] is estimates["simple"]  # its inputs are already low-passed
    expected = run_hosm(filtered_angle, lowpass(torque, params.lowpass_cutoff, DT), DT,
                        ACTUATOR, params).estimate
    # (numba and plain Python differ in the last bits: libm's cbrt against x ** (2/3))
    np.testing.assert_allclose(identical["hosm"], expected, rtol=0, atol=1e-9)
    # The estimate is not what low-passing the unfiltered HOSM's output gives.
    output_filtered = lowpass(estimates["hosm"], params.lowpass_cutoff, DT)
    assert float(np.abs(identical["hosm"] - output_filtered).max()) > 0.1


def test_identical_filtering_mode_is_recorded_beside_the_configured_one() -> None:
    # 17.4 N m over 0.3 s rises at 182 N m/s: N = 400 satisfies Levant (needs 147), so the
    # unfiltered HOSM follows the contact.
    trial = _held_trial(lambda t: _half_sine(t, 1.0, 0.3, 120.0), noise=0.3)
    impact = analyze_trial(trial, ObserverParams(hosm_gain=400.0)).result.impacts[0]
    configured = {m.observer: m for m in impact.observers}
    identical = {m.observer: m for m in impact.identical_filtering}
    assert identical["simple"] == configured["simple"]  # already low-passed
    # A 2 Hz first-order lag lowers a 0.3 s half-sine's peak by about 20 % (core/observers/estimators.py,
    # ObserverParams.lowpass_cutoff): the simple DOB is LP[tau_d] here.
    assert abs(configured["simple"].nu + 0.2) < 0.01
    assert abs(configured["hosm"].nu) < 0.10
    # Fed the same low-passed torque, the HOSM sees the simple DOB's lowered, lagged input and
    # adds its own overshoot on it (its sliding-mode dynamics, N = 400): its peak lies above
    # the simple DOB's and below the unfiltered HOSM's.
    assert (configured["simple"].estimated_peak < identical["hosm"].estimated_peak
            < configured["hosm"].estimated_peak)
    assert identical["hosm"].nu < 0.0


def _sample_trial(name: str) -> tuple[Trial, ObserverParams]:
    config = load_campaign_config(SAMPLE / "campaign.toml")
    return read_trial(SAMPLE / f"{name}.csv", config), config.observer


@pytest.mark.parametrize("name", ["abdomen_03000rpm_r1", "skull_and_forehead_06000rpm_r1"])
def test_wrong_gear_ratio_is_flagged_by_the_free_motion_residual(name: str) -> None:
    # The same recording analysed with i = 160 instead of the rig's 222: i tau_M and theta_L
    # no longer balance J theta_L'' + tau_g in free motion. Measured on the sample: the HOSM
    # residual is 0.2 to 2.4 % of the impact peaks with 222 and 8 to 76 % with 160.
    trial, observer = _sample_trial(name)
    right_result = analyze_trial(trial, observer).result
    right = right_result.free_motion
    wrong_trial = dataclasses.replace(trial, actuator=dataclasses.replace(trial.actuator,
                                                                          gear_ratio=160.0))
    wrong_result = analyze_trial(wrong_trial, observer).result
    wrong = wrong_result.free_motion
    assert right is not None and wrong is not None
    assert right.n_samples > 300 and not right.flagged
    assert right.hosm_relative is not None and right.hosm_relative < 0.03
    assert wrong.flagged and wrong.hosm_relative > fm.FREE_MOTION_THRESHOLD  # type: ignore[operator]
    assert "probably do not match the hardware" in free_motion_words(wrong)
    assert any("model fit" in w for w in trial_warnings(wrong_result))
    assert not any("model fit" in w for w in wrong_result.warnings)  # the reader's only
    # A flagged mismatch is a blocker: the campaign cannot be a plain PASS (COMMON.md).
    blockers = oe.model_mismatch_blockers([wrong_result])
    assert [b.kind for b in blockers] == ["model_mismatch"]
    assert overall_verdict(["PASS"], blockers) == "INCOMPLETE"
    assert oe.model_mismatch_blockers([right_result]) == ()


def test_a_campaign_analysed_with_the_wrong_gear_ratio_cannot_pass(tmp_path: Path) -> None:
    # Issue 12: with i = 160 instead of 222 the analysis used to run silently to PASS with
    # plausible nu values. Now every trial's free-motion residual is flagged and the campaign
    # carries a model_mismatch blocker, so its verdict is never PASS (COMMON.md verdicts).
    import sys
    import tomllib

    import tomli_w

    from campaign_subset import subset_campaign

    from iso15066_report.assessment.campaign.pipeline import analyze

    stems = [f"abdomen_0{s}000rpm_r{r}" for s in (2, 3, 4) for r in (1, 2)]
    right = analyze(subset_campaign(SAMPLE, tmp_path / "right", stems))
    folder = subset_campaign(SAMPLE, tmp_path / "wrong", stems)
    config = tomllib.loads((folder / "campaign.toml").read_text(encoding="utf-8"))
    config["actuator"]["gear_ratio"] = 160.0
    (folder / "campaign.toml").write_text(tomli_w.dumps(config), encoding="utf-8")
    wrong = analyze(folder)
    assert "model_mismatch" not in [b.kind for b in right.overall.blockers]
    assert all(t.free_motion is not None and t.free_motion.flagged for t in wrong.trials)
    kinds = [b.kind for b in wrong.overall.blockers]
    assert kinds.count("model_mismatch") == 1
    assert wrong.overall.verdict != "PASS"
    message = next(blocker_words(b) for b in wrong.overall.blockers if b.kind == "model_mismatch")
    assert "6 of 6 trials" in message and "probably do not match the hardware" in message
    assert wrong.region("abdomen").observers.free_motion.flagged == tuple(  # type: ignore[union-attr]
        t.trial_id for t in wrong.trials)


def test_each_observer_gain_says_where_it_comes_from(tmp_path: Path) -> None:
    from iso15066_report.assessment.observer_scores.observer_sources import observer_sources
    from iso15066_report.io.campaign.campaign import CampaignConfig
    from iso15066_report.io.campaign.campaign_text import campaign_toml_text

    toml = tmp_path / "campaign.toml"
    toml.write_text("[observer]\nhosm_gain = 400.0\nluenberger_l1 = 10.0\n", encoding="utf-8")
    config = load_campaign_config(toml)
    sources = {s.key: s for s in observer_sources(config.observer, config)}
    # Stated by the campaign: N = 400 (not Table 2's 50), l1 = 10 (Table 2's).
    assert (sources["hosm_gain"].source, sources["hosm_gain"].equals_table_2) == ("campaign", False)
    assert (sources["luenberger_l1"].source, sources["luenberger_l1"].equals_table_2) == (
        "campaign", True)
    # Not stated: Table 2's gains; the cut-off is not in the paper, so the package's default.
    assert (sources["hosm_alpha1"].source, sources["hosm_alpha1"].equals_table_2) == (
        "table_2", True)
    assert (sources["lowpass_cutoff"].source, sources["lowpass_cutoff"].equals_table_2) == (
        "package_default", None)
    # --observer-hosm-gain 800 on the command line overrides the campaign's 400.
    used = dataclasses.replace(config.observer, hosm_gain=800.0)
    assert {s.key: s.source for s in observer_sources(used, config)}["hosm_gain"] == "command_line"
    # Gains pasted from tune's observer.toml carry from_tune = true: their source is tune, and
    # the flag survives a round trip through campaign.toml.
    toml.write_text("[observer]\nlowpass_cutoff = 46.59\nfrom_tune = true\n", encoding="utf-8")
    config = load_campaign_config(toml)
    assert {s.key: s.source for s in observer_sources(config.observer, config)}[
        "lowpass_cutoff"] == "tune"
    toml.write_text(campaign_toml_text(config), encoding="utf-8")
    assert load_campaign_config(toml).observer_from_tune
    assert "from_tune" not in campaign_toml_text(CampaignConfig())  # not written when false
