"""A robot-arm campaign on the contact-speed axis (issue 21): the measuring device's force
alone, one rosbag2 bag folder per trial written by ``rosbags``' own Writer (tests/bag_writer.py,
MCAP storage, the ``/force`` WrenchStamped topic only), speeds in mm/s.

Each trial is one transient contact, 1.2 s at 1 kHz: the device's noise (Gaussian, 0.05 N,
seeded per trial, never above 0.15 N) on 0 N, and from 0.200 s a half-sine of its own
duration (60 ms down to 40 ms: longer at lower speed, so no two recordings match) whose crest, on a
sample, is the trial's peak force F = A + B v + d_r [N] at the contact speed v [mm/s], d_r a
fixed offset per repetition.
"""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import tomli_w

from bag_writer import write_bag

#: The stated law of the sweep: F = A + B v [N], v in mm/s (chest, L = 280 N transient).
INTERCEPT_N = 20.0
SLOPE_N_PER_MM_S = 0.98
#: d_r [N] of repetitions 1, 2, 3 (mean 0: the group means lie on the line).
OFFSETS_N = (-6.0, 1.0, 5.0)
SWEEP_MM_S = (100.0, 150.0, 200.0, 250.0)
#: [N], [N/cm^2] the device's expanded uncertainties U (k = 2).
FORCE_U_N = 5.0
PRESSURE_U = 2.0
#: [m^2] the impactor's face: pressure = F / area (4 cm^2).
CONTACT_AREA = 4.0e-4
ORIGIN_NS = 1_767_258_000_000_000_000
RATE_HZ = 1000.0


def peak_force(speed: float, repetition: int) -> float:
    """[N] the stated law at ``speed`` [mm/s]."""
    return INTERCEPT_N + SLOPE_N_PER_MM_S * speed + OFFSETS_N[repetition - 1]


def force_signal(peak: float, samples: int = 50, seed: int = 0) -> SimpleNamespace:
    """1.2 s at 1 kHz: noise, then the half-sine of ``samples`` (even) samples from sample 200
    (its crest at ``200 + samples / 2``, exactly ``peak``: the noise there is below the
    half-sine's fall to the neighbouring samples), then noise again. What bag_writer reads of
    a trial without motor signals (``force_t``, ``force``)."""
    k = np.arange(1200)
    noise = np.clip(np.random.default_rng(seed).normal(0.0, 0.05, k.size), -0.15, 0.15)
    force = noise.copy()
    inside = (k >= 200) & (k <= 200 + samples)
    force[inside] += peak * np.sin(np.pi * (k[inside] - 200) / samples)
    force[200 + samples // 2] = peak
    return SimpleNamespace(force_t=k / RATE_HZ, force=force)


def trial_name(speed: float, repetition: int, region: str = "chest") -> str:
    return f"{region}_{speed:05.0f}mm_s_r{repetition}"


def write_campaign(folder: Path, speeds=SWEEP_MM_S, *, repetitions=(1, 2, 3),
                   axis_key: str = "speed_mm_s", scale: float = 1.0,
                   application: dict | None = None, extra: dict | None = None,
                   force=peak_force) -> Path:
    """``folder``: one force-only MCAP bag per (speed, repetition) and campaign.toml with a
    ``[trials]`` row per bag giving ``axis_key`` = ``scale`` x speed. No ``[actuator]``: a
    robot arm whose motor signals are not recorded (``extra`` adds or replaces sections)."""
    folder.mkdir(parents=True)
    rows = {}
    for index, speed in enumerate(speeds):
        for rep in repetitions:
            name = trial_name(speed, rep)
            samples = 2 * (32 - 3 * index - rep)  # 60 ms at the first speed, r1 ... 40 ms
            write_bag(folder / name, force_signal(force(speed, rep), samples, 10 * index + rep),
                      storage="mcap",
                      motor=False, origin_ns=ORIGIN_NS + (10 * index + rep) * 60 * 10**9)
            rows[name] = {"body_region": "chest", axis_key: scale * speed, "repetition": rep,
                          "contact_area": CONTACT_AREA}
    data = {
        "campaign": {"id": "cobot-contact-speed", "operator": "lab", "site": "cell 3"},
        "device": {"name": "force gauge", "force_uncertainty_N": FORCE_U_N,
                   "pressure_uncertainty_N_per_cm2": PRESSURE_U},
        **({"application": application} if application is not None else {}),
        **(extra or {}),
        "trials": rows,
    }
    (folder / "campaign.toml").write_text(tomli_w.dumps(data), encoding="utf-8")
    return folder
