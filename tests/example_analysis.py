"""A hand-built ``Analysis`` (no logs, no observers run) shared by the report tests:
``example_analysis()`` and the builders it is made of."""

from __future__ import annotations

import dataclasses
import hashlib
import io
import math
import re
import subprocess
from pathlib import Path
from iso15066_report.assessment import record as an
from iso15066_report.core.standard import iso
from iso15066_report.core.actuator.model import ActuatorParams, ControllerParams
from iso15066_report.assessment.campaign.actuator_design import actuator_design
from iso15066_report.core.observers.estimators import ObserverParams
from iso15066_report.report import render_html, render_pdf
from iso15066_report.report.tables import IMPACT_COLUMNS, REGION_COLUMNS, impacts_csv, regions_csv

SCRIPT = "<script>alert('x')</script>"
ALPHA = 0.1


def _check(name: str, value: float | None, limit: float) -> an.Check:
    if value is None:
        return an.Check(name, an.PASS, None, limit, "N", None, None,
                        (an.CheckReason("contact_ended"),))
    margin = limit - value
    return an.Check(name, an.PASS if margin >= 0 else an.FAIL, value, limit, "N", margin,
                    100 * margin / limit)


def _trial(region: iso.BodyRegion, speed: float, rep: int, force: float, *, tid: str = "",
           warnings: tuple[str, ...] = ()) -> an.TrialResult:
    tid = tid or f"{region.key}_{speed:.0f}rpm_r{rep}"
    metrics = tuple(
        an.ObserverImpactMetrics(name, 0.0, force * 0.145, force * 0.145 * (1 + nu), nu, abs(nu),
                                 lag, hw, 0.1)
        for name, nu, lag, hw in (("simple", -0.218, 0.012, 0.30), ("hosm", -0.085, 0.004, 0.26))
    )
    transient = _check("transient force", force, region.transient_force_limit)
    quasi = _check("quasi-static force", None, region.quasi_static_force_limit)
    impact = an.ImpactResult(0, 1.0, 1.05, 1.3, 0.3, 0.05 * force, force, None, transient, quasi,
                             (), transient.verdict, metrics)
    margin = region.transient_force_limit - force
    return an.TrialResult(
        trial_id=tid, source_file=f"{tid}.mcap", sha256=hashlib.sha256(tid.encode()).hexdigest(),
        body_region=region.key, speed_rpm=speed, repetition=rep, online_observer="hosm",
        start_time_ns=1_765_000_000_000_000_000, clock_offset=0.0021, sample_rate=1000.0,
        device_sample_rate=2000.0, noise_std=0.3, peak_force=force, quasi_static_force=None,
        transient=transient, quasi_static=quasi, pressures=(), margin=margin,
        margin_percent=100 * margin / region.transient_force_limit, verdict=transient.verdict,
        impacts=(impact,), warnings=warnings, first_impact_force=force,
    )


def _band(slope: float, s: float) -> an.Band:
    grid = tuple(float(x) for x in range(0, 10_001, 500))
    mean = tuple(slope * x for x in grid)
    return an.Band(grid, mean, tuple(m - s for m in mean), tuple(m + s for m in mean),
                   tuple(m - 2.5 * s for m in mean), tuple(m + 2.5 * s for m in mean))


def _region(key: str, trials: list[an.TrialResult], slope: float, allowed: float,
            conservative: float, tolerance: float) -> an.RegionResult:
    region = iso.BODY_REGIONS[key]
    bound, cons = an.SpeedBound("bounded", allowed), an.SpeedBound("bounded", conservative)
    tol = an.SpeedBound("bounded", tolerance)
    lof = an.LackOfFit(0.8, 0.52, 1, 3, ALPHA, True)
    diagnostics = (an.Diagnostic("Shapiro-Wilk normality", 0.95, 0.61, True),
                   an.Diagnostic("Breusch-Pagan heteroscedasticity", 4.1, 0.043, False))
    fits = (
        an.ForceSpeedFit("intercept", "fitted", len(trials), 3, ALPHA, 1.5, 2.0, slope * 0.98,
                         1e-4, 0.45, ((4.0, -1e-4), (-1e-4, 1e-8)), 9.0, 3.0, 4.0, 2.13, 0.991,
                         diagnostics, _band(slope * 0.98, 4.0), bound, bound, cons,
                         lof, 0.95, 0.90, ((0.5, -1e-4), (-1e-4, 2e-8)), tol),
        an.ForceSpeedFit("origin", "fitted", len(trials), 3, ALPHA, 0.0, None, slope, 1e-4, None,
                         ((1e-8,),), 9.0, 3.0, 5.0, 2.01, 0.998, diagnostics,
                         _band(slope, 3.0), bound, bound, cons, lof, 0.95, 0.90, ((1e-8,),),
                         tol),
    )
    aggregates = (an.ObserverAggregate("simple", len(trials), 0.218, 0.031, -0.218, len(trials),
                                       0.30, 0.012, 0.1),
                  an.ObserverAggregate("hosm", len(trials), 0.085, 0.02, -0.085, len(trials),
                                       0.26, 0.004, 0.08))
    times = tuple(1.0 + k * 0.005 for k in range(100))
    pulse = tuple(30 * math.exp(-(((t - 1.2) / 0.05) ** 2)) for t in times)
    trace = an.Trace(trials[0].trial_id, trials[0].source_file, 0, times, pulse,
                     tuple(0.8 * p for p in pulse), tuple(0.92 * p for p in pulse), 5)
    verdict = an.FAIL if any(t.verdict == an.FAIL for t in trials) else an.PASS
    actuator = ActuatorParams()
    return an.RegionResult(
        key=key, name=region.name, body_region=region,
        n_trials=len(trials), trial_ids=tuple(t.trial_id for t in trials),
        max_peak_force=max(t.peak_force for t in trials), max_quasi_static_force=None,
        fits=fits, chosen_model="origin",
        chosen_model_reasons=(an.ModelReason("lower_of_two_models", model="origin"),),
        allowed_speed=bound, confidence_speed=bound, conservative_speed=cons,
        tolerance_speed=tol, permissible_speed=tol,
        energy_model=iso.energy_model_speed(key, actuator.reflected_inertia / 2, 0.145, 222),
        energy_model_reflected=iso.energy_model_speed(key, actuator.reflected_inertia, 0.145, 222),
        verdict=verdict, verdict_reason=an.VerdictReason(
            "trials_not_assessed", trials=an.TrialsReason("trials_within", trials=len(trials),
                                                           assessed=len(trials))
            if verdict == an.PASS else an.TrialsReason("trials_exceed", trials=len(trials),
                                                        failing=1, worst=trials[0].trial_id)),
        observers=an.ObserverComparison(aggregates, an.Gamma(0.35, len(trials), "ratio_minus_one"),
                                        trace),
    )


def example_analysis() -> an.Analysis:
    """Abdomen passes, chest fails at 8000 rpm, face passes but is advised against."""
    abdomen = iso.BODY_REGIONS["abdomen"]
    chest = iso.BODY_REGIONS["chest"]
    face = iso.BODY_REGIONS["face"]
    abd = [_trial(abdomen, s, r, 0.03 * s + d, tid=(f"abd-{s:.0f}-{r}{SCRIPT}" if s == 2000 and r == 1 else ""),
                  warnings=(("salvaged truncated file " + SCRIPT,) if s == 4000 and r == 2 else ()))
           for s in (2000.0, 4000.0, 6000.0) for r, d in ((1, 2.0), (2, -1.5))]
    che = [_trial(chest, s, r, 0.036 * s + d) for s in (2000.0, 5000.0, 8000.0)
           for r, d in ((1, 1.0), (2, -2.0))]
    fac = [_trial(face, s, 1, 0.02 * s) for s in (1000.0, 2000.0, 3000.0)]
    trials = tuple(abd + che + fac)
    regions = (
        _region("face", fac, 0.02, 6500.0, 5200.0, 4900.0),
        _region("chest", che, 0.036, 7777.8, 7400.0, 7100.0),
        _region("abdomen", abd, 0.03, 7333.3, 6900.0, 6600.0),
    )
    assessed = {"abdomen", "chest", "face"}
    inputs = tuple(sorted(
        [an.InputFile(t.source_file, t.sha256, "analysed") for t in trials]
        + [an.InputFile("broken.mcap", "", "rejected"),
           an.InputFile("elbow_bad_region.mcap", "cd" * 32, "rejected")],
        key=lambda f: f.path))
    rejected = (an.RejectedInput("broken.mcap", "truncated MCAP: record at byte 1234 ends early"),
                an.RejectedInput("elbow_bad_region.mcap",
                                 "unknown body region 'elbw' " + SCRIPT))
    aggregates = regions[0].observers.aggregates
    return an.Analysis(
        schema_version=an.SCHEMA_VERSION,
        campaign=an.CampaignInfo("CAMPAIGN-7" + SCRIPT, "Wolfrom 222:1 testbed",
                                 (("operator", "Zoë " + SCRIPT), ("site", "Lab 3")), "logs",
                                 1_765_000_000_000_000_000, 1_765_000_900_000_000_000,
                                 "2025-12-06"),
        parameters=an.AnalysisParameters(ActuatorParams(), ControllerParams(), ObserverParams(),
                                         an.AnalysisSettings(alpha=ALPHA)),
        inputs=inputs, rejected=rejected, trials=trials, regions=regions,
        observers=an.ObserverComparison(aggregates, an.Gamma(0.35, 15, "ratio_minus_one"), None),
        overall=an.OverallResult(an.FAIL, "tolerance_speed", "bounded", 4900.0, 4900.0 / 222,
                                 4900.0 / 222 * 2 * math.pi / 60 * 0.145, "face", 6500.0, "face",
                                 tuple(k for k in iso.BODY_REGIONS if k not in assessed), ()),
        versions=(an.PackageVersion("iso15066-report", "0.1.0"),
                  an.PackageVersion("numpy", "2.4.6")),
        command=("iso15066-report", "analyze", "logs", "-o", "out"),
        actuator_design=actuator_design(ActuatorParams(), ControllerParams()),
    )
