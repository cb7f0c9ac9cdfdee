"""``make_trial``: a synthetic trial (force pulse, motor signals) for the analysis tests."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
import numpy as np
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

#: the actuator without gravity and friction: the motor signals carry the contact only
ACTUATOR = ActuatorParams(gravity_torque=0.0, coulomb_friction=0.0, viscous_friction=0.0)
RPM = 2.0 * math.pi / 60.0  # rad/s per rpm


def make_trial(region: str, speed: float, repetition: int, peak: float, *,
               offset: float = 0.0, starts: tuple[float, ...] = (1.0,), width: float = 0.3,
               noise: float = 0.3, seed: int = 0, hold: float | None = None,
               peaks: tuple[float, ...] | None = None) -> Trial:
    """A trial whose contact force is ``peak`` half-sines at ``starts`` (+ optional hold);
    ``peaks`` gives each half-sine its own peak instead."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 3.0, 0.001)
    device_t = np.arange(0.0, 3.0, 0.0005) - offset  # t_control = t_device + offset

    def force_at(tc: np.ndarray) -> np.ndarray:
        heights = peaks if peaks is not None else (peak,) * len(starts)
        f = sum(np.where((tc > s) & (tc < s + width),
                         h * np.sin(np.pi * (tc - s) / width), 0.0)
                for s, h in zip(starts, heights))
        if hold is not None:  # a clamp: held force from the first onset to 2.0 s
            f = f + np.where((tc > starts[0]) & (tc < 2.0), hold, 0.0)
        return np.asarray(f, dtype=np.float64)

    meta = TrialMeta(trial_id=f"{region}_{speed:g}_r{repetition}", body_region=region,
                     speed_rpm=speed, repetition=repetition,
                     source_file=f"{region}_{speed:g}_r{repetition}.mcap",
                     start_time_ns=1_765_000_000_000_000_000 + int(speed) * 1000 + repetition)
    # The link starts from rest and reaches the commanded speed at 0.5 s (raised-cosine speed
    # ramp); the motor torque also supplies the ramp's inertial torque J_hat thdd_M / i.
    omega, ramp = speed * RPM, 0.5
    up = t < ramp
    position = np.where(up, 0.5 * omega * (t - ramp / np.pi * np.sin(np.pi * t / ramp)),
                        0.5 * omega * ramp + omega * (t - ramp))
    accel = np.where(up, 0.5 * omega * np.pi / ramp * np.sin(np.pi * t / ramp), 0.0)
    i = ACTUATOR.gear_ratio
    inertial = ACTUATOR.reflected_inertia * accel / i  # [N m] load side
    return Trial(t=t, motor_position=position,
                 motor_torque=(force_at(t) * ACTUATOR.lever_arm + inertial) / i,
                 force_t=device_t, force=force_at(device_t + offset)
                 + rng.normal(0.0, noise, device_t.size),
                 meta=meta, actuator=ACTUATOR, clock_offset=offset)
