"""The Analysis schema: lossless JSON round trip, standard JSON, explicit states."""

from __future__ import annotations

import dataclasses
import json

import pytest

from iso15066_report.assessment import record as an
from iso15066_report.core.actuator.model import ActuatorParams, ControllerParams
from iso15066_report.core.standard.iso import BODY_REGIONS, energy_model_speed
from iso15066_report.core.observers.estimators import ObserverParams


def _check(name: str, value: float | None, limit: float) -> an.Check:
    if value is None:
        return an.Check(name, an.PASS, None, limit, "N", None, None,
                        (an.CheckReason("contact_ended"),))
    margin = limit - value
    return an.Check(name, an.PASS if margin >= 0 else an.FAIL, value, limit, "N", margin,
                    100 * margin / limit)


def example_analysis() -> an.Analysis:
    """A small but complete Analysis with awkward floats (1/3, 1e-300, -0.0)."""
    metrics = tuple(
        an.ObserverImpactMetrics(name, 0.01, 20.0, 20.0 * (1 + nu), nu, abs(nu), 0.012, hw, 0.1)
        for name, nu, hw in (("simple", -0.218, 0.30), ("hosm", -0.085, None))
    )
    impact = an.ImpactResult(
        index=0, onset_time=1.0, peak_time=1.1, end_time=1.3, duration=0.3, threshold=7.5,
        peak_force=150.0, quasi_static_force=None,
        transient=_check("transient force", 150.0, 220.0),
        quasi_static=_check("quasi-static force", None, 110.0), pressures=(),
        verdict=an.PASS, observers=metrics,
    )
    trial = an.TrialResult(
        trial_id="abdomen_3000rpm_r1", source_file="abdomen_3000rpm_r1.mcap", sha256="ab" * 32,
        body_region="abdomen", speed_rpm=3000.0, repetition=1, online_observer="hosm",
        start_time_ns=1_765_000_000_123_456_789, clock_offset=-0.0, sample_rate=1000.0,
        device_sample_rate=2000.0, noise_std=1e-300, peak_force=150.0, quasi_static_force=None,
        transient=impact.transient, quasi_static=impact.quasi_static, pressures=(),
        margin=70.0, margin_percent=100 * 70 / 220, verdict=an.PASS, impacts=(impact,),
        warnings=("salvaged <script>alert(1)</script>",),
    )
    band = an.Band((0.0, 1000.0), (0.0, 1 / 3), (-1.0, 0.1), (1.0, 0.5), (-2.0, 0.0), (2.0, 1.0))
    bound = an.SpeedBound("bounded", 6500.25)
    fits = (
        an.ForceSpeedFit("intercept", "insufficient data", 2, 2, 0.1, None, None, None, None,
                         None, (), None, None, None, None, None, (), None,
                         an.SpeedBound("insufficient data", None, (an.SpeedReason(
                             "too_few_speeds", distinct_speeds=2, needed_speeds=3),)),
                         an.SpeedBound("insufficient data", None),
                         an.SpeedBound("insufficient data", None)),
        an.ForceSpeedFit("origin", "fitted", 5, 3, 0.1, 0.0, None, 0.05, 0.001, None,
                         ((1e-6,),), 4.0, 2.0, 4.0, 2.131846786, 0.99,
                         (an.Diagnostic("Shapiro-Wilk normality", 0.9, 0.4, True),
                          an.Diagnostic("Breusch-Pagan heteroscedasticity", None, None, None,
                                        "too_few_residuals", 5, 6)),
                         band, bound, bound, an.SpeedBound("not bounded", None)),
    )
    agg = tuple(an.ObserverAggregate(o, 1, 0.2, None, -0.2, 1, 0.3, 0.01, 0.1)
                for o in ("simple", "hosm"))
    trace = an.Trace("abdomen_3000rpm_r1", "abdomen_3000rpm_r1.mcap", 0, (1.0, 1.01),
                     (0.0, 1.5), (0.0, 1.0), (0.0, 1.2), 5)
    comparison = an.ObserverComparison(agg, an.Gamma(0.35, 1, "ratio_minus_one"), trace)
    region = an.RegionResult(
        key="abdomen", name="Abdomen",
        body_region=dataclasses.replace(BODY_REGIONS["abdomen"], quasi_static_force_limit=110.0,
                                        transient_force_limit=220.0, spring_constant=10_000.0,
                                        human_mass=40.0), n_trials=1, trial_ids=(trial.trial_id,),
        max_peak_force=150.0, max_quasi_static_force=None, fits=fits, chosen_model="origin",
        chosen_model_reasons=(an.ModelReason("too_few_speeds_for_fit", model="origin"),),
        allowed_speed=bound, confidence_speed=bound,
        conservative_speed=an.SpeedBound("not bounded", None),
        energy_model=energy_model_speed("abdomen", 1.2445 / 2, 0.145, 222),
        energy_model_reflected=energy_model_speed("abdomen", 1.2445, 0.145, 222),
        verdict=an.PASS, verdict_reason=an.VerdictReason("trials_not_assessed", trials=an.TrialsReason(
            "trials_within", trials=1, assessed=1)), observers=comparison,
    )
    overall = an.OverallResult(an.PASS, "conservative_speed", "bounded", 6500.25, 6500.25 / 222,
                               0.45, "abdomen", 7000.0, "abdomen", ("face",), ())
    return an.Analysis(
        schema_version=an.SCHEMA_VERSION,
        campaign=an.CampaignInfo("C-1", "Wolfrom actuator", (("operator", "Zoë"),), "logs",
                                 1_765_000_000_123_456_789, None, "2025-12-06"),
        parameters=an.AnalysisParameters(ActuatorParams(), ControllerParams(), ObserverParams(),
                                         an.AnalysisSettings()),
        inputs=(an.InputFile("abdomen_3000rpm_r1.mcap", "ab" * 32, "analysed"),
                an.InputFile("bad.mcap", "", "rejected")),
        rejected=(an.RejectedInput("bad.mcap", "truncated MCAP"),),
        trials=(trial,), regions=(region,),
        observers=an.ObserverComparison(agg, an.Gamma(None, 0, "ratio_minus_one"), None),
        overall=overall, versions=(an.PackageVersion("iso15066-report", "0.1.0"),),
    )


def test_analysis_json_round_trip_is_lossless() -> None:
    original = example_analysis()
    text = original.to_json()
    again = an.Analysis.from_json(text)
    # Equality of frozen dataclasses compares every float exactly: repr round-trips.
    assert again == original
    assert again.to_json() == text
    # Tuples come back as tuples (hashable, frozen), not lists.
    assert isinstance(again.trials[0].impacts, tuple)
    assert again.region("abdomen").fit("origin").covariance == ((1e-6,),)
    # The sign of -0.0 and a subnormal-range float survive.
    assert str(again.trials[0].clock_offset) == "-0.0"
    assert again.trials[0].noise_std == 1e-300


def test_analysis_json_is_standard_json_without_nan() -> None:
    text = example_analysis().to_json()
    assert "NaN" not in text and "Infinity" not in text
    data = json.loads(text)
    assert data["regions"][0]["fits"][0]["allowed_speed"] == {
        "status": "insufficient data", "speed_rpm": None,
        # schema 10: codes and numbers, not a sentence (the report words them)
        "reasons": [{"code": "too_few_speeds", "speed_rpm": None, "line_speed_rpm": None,
                     "status": "", "names": [], "names_at_speed": [], "region": "", "side": "",
                     "force": None, "limit": None, "alpha": None, "p_value": None,
                     "distinct_speeds": 2, "needed_speeds": 3, "cap": None}],
        "extrapolated": False, "unsupported": False, "provisional": False,
        # issue 22: the codes of a permissible speed (empty for a fit's speed)
        "basis": "", "response": "", "one_sample_bound": None, "limit": None, "cap_reason": "",
        "rejected_caps": [],
        # issue 22 point 5: a cap's tested (commanded) speed beside the speed driven there
        "tested_speed_rpm": None}


def test_nan_in_analysis_is_refused_not_written() -> None:
    bad = an.SpeedBound("bounded", float("nan"))
    with pytest.raises(ValueError, match="non-finite"):
        bad.to_dict()


def test_unknown_key_and_wrong_status_are_errors() -> None:
    with pytest.raises(ValueError, match="SpeedBound: extra: unknown key"):
        an.SpeedBound.from_dict({"status": "bounded", "speed_rpm": 1.0, "extra": 1})
    with pytest.raises(ValueError, match="status: Input should be 'bounded'"):
        an.SpeedBound.from_dict({"status": "probably fine", "speed_rpm": 1.0})
    # Strict: a boolean or a numeric string is not a speed.
    for wrong in (True, "7000"):
        with pytest.raises(ValueError, match="speed_rpm: Input should be a valid number"):
            an.SpeedBound.from_dict({"status": "bounded", "speed_rpm": wrong})


def test_unknown_key_in_a_nested_parameter_record_is_an_error() -> None:
    data = json.loads(example_analysis().to_json())
    data["parameters"]["actuator"]["gear_ratio_typo"] = 160.0
    with pytest.raises(ValueError, match="parameters.actuator.gear_ratio_typo: unknown key"):
        an.Analysis.from_json(json.dumps(data))


def test_committed_schema_is_the_one_the_record_generates() -> None:
    """metrics.schema.json is what consumers of metrics.json validate against: it must change
    with the record (regenerate: ``python3 -m iso15066_report.assessment.record``)."""
    committed = json.loads(an.SCHEMA_FILE.read_text(encoding="utf-8"))
    assert committed == an.json_schema(), (
        "metrics.schema.json is out of date: run python3 -m iso15066_report.assessment.record")


def test_metrics_json_validates_against_the_committed_schema() -> None:
    import jsonschema
    schema = json.loads(an.SCHEMA_FILE.read_text(encoding="utf-8"))
    data = json.loads(example_analysis().to_json())
    jsonschema.Draft202012Validator(schema).validate(data)
    data["overall"]["verdict"] = "PROBABLY"
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.Draft202012Validator(schema).validate(data)


def test_other_schema_version_is_refused() -> None:
    data = json.loads(example_analysis().to_json())
    data["schema_version"] = 999
    with pytest.raises(ValueError, match="schema_version 999"):
        an.Analysis.from_json(json.dumps(data))
