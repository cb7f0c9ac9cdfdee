"""Physical ranges of every numeric ``campaign.toml`` parameter, each with its reason.

A value outside its range is a :class:`~iso15066_report.errors.CampaignConfigError` at load time
naming the key, the range, the unit and why (``lever_arm = 1e-300`` or ``gear_ratio = 1e308``
used to crash the analysis with exit 3). Every number must be a finite TOML number: ``inf``,
``nan``, booleans and numeric strings ("1.5") are errors (the models are strict).

:data:`RANGES` maps ``"section.key"`` to a :class:`Range`; keys other helpers add later without
a range here only need to be finite. ``[analysis]`` and ``[validation]`` settings are bounded
where a value would change what a check means (``force_threshold_fraction = 0.85`` turned a
1.6 s, 150 N clamp into a PASS): the bounds keep the check the one the report describes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Range:
    """Allowed interval of one parameter.

    Attributes
    ----------
    low, high : float
        Bounds; ``low_open`` / ``high_open`` exclude them.
    unit : str
        Unit of the value as written in campaign.toml ("-" for a ratio).
    reason : str
        Why the range is what it is (printed with the error).
    """

    low: float
    high: float
    unit: str
    reason: str
    low_open: bool = False
    high_open: bool = False

    def constraints(self) -> dict[str, Any]:
        """pydantic ``Field`` keywords of this range (``gt``/``ge``, ``lt``/``le``)."""
        return {("gt" if self.low_open else "ge"): self.low,
                ("lt" if self.high_open else "le"): self.high}

    def text(self) -> str:
        """``"0.001 to 5 m"`` (brackets say whether a bound is included)."""
        left = "(" if self.low_open else "["
        right = ")" if self.high_open else "]"
        unit = "" if self.unit == "-" else f" {self.unit}"
        return f"{left}{self.low:g}, {self.high:g}{right}{unit}"


def _r(low: float, high: float, unit: str, reason: str, *, low_open: bool = False,
       high_open: bool = False) -> Range:
    return Range(low, high, unit, reason, low_open, high_open)


RANGES: dict[str, Range] = {
    # [actuator]: seed Table 2 values lie well inside each range
    "actuator.gear_ratio": _r(1.0, 10_000.0, "-", "i = motor speed / load speed; no gearbox "
                              "is below 1, none reaches 10,000 (Table 2: 222)"),
    "actuator.reflected_inertia": _r(0.0, 1_000.0, "kg m^2", "J_hat of Eq. 17 of one joint",
                                     low_open=True),
    "actuator.lever_arm": _r(0.001, 5.0, "m", "link from the joint axis to the contact point "
                             "(Table 2: 0.145 m)"),
    "actuator.viscous_friction": _r(0.0, 0.01, "N m s/rad", "motor-side nu of Eq. 6: 0.01 "
                                    "gives 10 N m at 1000 rad/s, ten times a joint motor's "
                                    "torque (Table 2: 1e-7)"),
    "actuator.coulomb_friction": _r(0.0, 100.0, "N m", "motor-side tau_c of Eq. 6 "
                                    "(Table 2: 0.0065)"),
    "actuator.gravity_torque": _r(-10_000.0, 10_000.0, "N m", "G of Eq. 22 of one link"),
    "actuator.torque_constant": _r(0.0, 10.0, "N m/A", "motor torque per ampere",
                                   low_open=True),
    "actuator.load_inertia": _r(0.0, 1_000.0, "kg m^2", "J_L of Eq. 5b holds J_G: > 0 "
                                "(Eq. 12-15 divide by it)", low_open=True),
    "actuator.gearbox_stiffness": _r(0.0, 1e9, "N m/rad", "K_s of Eq. 4c", low_open=True),
    "actuator.gearbox_efficiency": _r(0.0, 1.0, "-", "eta is a fraction", low_open=True),
    "actuator.max_motor_torque": _r(0.0, 1_000.0, "N m", "motor torque saturation",
                                    low_open=True),
    # [controller]: Eq. 21
    "controller.inertia_ratio": _r(0.0, 1_000.0, "-", "J_hat / J_d of Eq. 21", low_open=True),
    "controller.damping": _r(0.0, 1e6, "N m s/rad", "C_d of Eq. 21"),
    "controller.stiffness": _r(0.0, 1e8, "N m/rad", "K_d of Eq. 21"),
    # [observer]: Table 2 and Eq. 19
    "observer.lowpass_cutoff": _r(0.0, 10_000.0, "Hz", "cutoff of the simple DOB's low-pass",
                                  low_open=True),
    "observer.luenberger_l1": _r(0.0, 1e6, "1/s", "Luenberger gain l1", low_open=True),
    "observer.luenberger_l2": _r(0.0, 1e9, "1/s^2", "Luenberger gain l2", low_open=True),
    "observer.hosm_gain": _r(0.0, 1e9, "rad/s^3", "HOSM gain N of Eq. 19", low_open=True),
    "observer.hosm_alpha1": _r(0.0, 100.0, "-", "alpha_1 of Eq. 19", low_open=True),
    "observer.hosm_alpha2": _r(0.0, 100.0, "-", "alpha_2 of Eq. 19", low_open=True),
    "observer.hosm_alpha3": _r(0.0, 100.0, "-", "alpha_3 of Eq. 19", low_open=True),
    # [analysis]: bounded where a value would change what a check means
    "analysis.force_threshold_fraction": _r(
        0.01, 0.2, "-", "the impact starts and ends where the force crosses this fraction of "
        "its peak (5 %); above 20 % the impact window misses the start and the "
        "quasi-static phase of a clamp, so a clamp could pass as a short impact"),
    "analysis.noise_multiple": _r(
        1.0, 10.0, "-", "the impact threshold is at least this many noise sigmas (3); above "
        "10 a contact of a quiet device stays below the threshold"),
    "analysis.alpha": _r(
        0.001, 0.2, "-", "1 - alpha is the level of the two-sided bands (90 %), the "
        "lack-of-fit test's and the tolerance bound's default confidence; below 80 % they are "
        "not a conservative bound"),
    "analysis.coverage": _r(
        0.9, 1.0, "-", "the maximum permissible speed's tolerance bound lies above this "
        "fraction of contacts (95 %); below 90 % one contact in ten may exceed the limit",
        high_open=True),
    "analysis.confidence": _r(
        0.8, 1.0, "-", "the confidence of that tolerance bound (90 %); below 80 % it is not a "
        "conservative bound", high_open=True),
    "analysis.force_filter_order": _r(
        1, 8, "-", "order of the Butterworth design of the force filter (applied forward and "
        "backward: effective order twice it); above 8 a low-pass rings at a contact's edges"),
    "analysis.force_filter_cutoff_hz": _r(
        0.0, 5e6, "Hz", "cut-off of the force filter: positive, and below the Nyquist "
        "frequency of the force device (half its sampling rate, at most 1e7 Hz / 2; checked "
        "per trial against the device's own rate)", low_open=True),
    "analysis.force_model_tolerance": _r(
        0.0, 0.2, "-", "the campaign's mean measured force x lever arm over the contact "
        "torque of the rigid model (Eq. 16) may differ from 1 by this much (0.08: the seed "
        "paper's twin agrees with its real rig within 8 %); above 20 % a force read at 0.8 of "
        "its value would pass", low_open=True),
    # [validation]
    "validation.max_period_deviation": _r(0.0, 1.0, "-", "a sample period more than twice the "
                                          "median is a gap", low_open=True),
    "validation.max_rate_drift": _r(0.0, 0.1, "-", "a clock drifting more than 10 % is broken",
                                    low_open=True),
    "validation.min_rate": _r(1.0, 1e6, "Hz", "lowest plausible sample rate of either clock"),
    "validation.max_rate": _r(1.0, 1e7, "Hz", "highest plausible sample rate of either clock"),
    "validation.force_noise_multiple": _r(
        3.0, 1_000.0, "-", "the force must rise this many noise sigmas; below 3 noise alone "
        "passes as a contact"),
    "validation.min_force_rise": _r(0.0, 10_000.0, "N", "smallest contact force accepted"),
    "validation.max_abs_force": _r(
        10.0, 100_000.0, "N", "larger forces mean a wrong unit; above 100 kN the unit check "
        "is off"),
    "validation.max_abs_motor_torque": _r(0.0, 10_000.0, "N m", "larger motor torques mean a "
                                          "wrong unit", low_open=True),
    "validation.max_clock_offset": _r(0.0, 60.0, "s", "half-width of the clock alignment's "
                                      "search window", low_open=True),
    "validation.min_alignment_correlation": _r(
        0.3, 1.0, "-", "below 0.3 the clock alignment accepts a force record that does not "
        "match the control record (a wrong pairing)", high_open=True),
    # [mapping]
    "mapping.force_lever_arm": _r(0.001, 5.0, "m", "distance from the torque axis of a torque "
                                  "field to the contact point (force = torque / lever arm; "
                                  "Table 2: 0.145 m)"),
    # [trials."FILE"]
    "trials.speed_rpm": _r(0.0, 100_000.0, "rpm", "commanded motor speed", low_open=True),
    "trials.speed_mm_s": _r(0.0, 10_000.0, "mm/s", "contact speed of the robot at the contact "
                            "point (ISO/TS 15066 robots run well below 10 m/s)", low_open=True),
    "trials.repetition": _r(1, 100_000, "-", "1-based repetition index"),
    "trials.contact_area": _r(0.0, 1.0, "m^2", "contact area of the pad", low_open=True),
    "trials.start_time_ns": _r(0, 2**63 - 1, "ns", "wall-clock start since the Unix epoch"),
}

#: Longest text of a campaign.toml text field (the notes), and of every other one [characters].
MAX_NOTES_CHARS = 4_000
MAX_TEXT_CHARS = 200
#: Most rows of the ``[trials]`` table: 29 body locations x 5 speeds x 3 repetitions is 435
#: trials, 10,000 is twenty such campaigns in one folder (a million rows took 2 GB and wrote
#: 510 MB of reports).
MAX_TRIALS = 10_000
#: At most this many set-up photos per campaign (each at most MAX_PHOTO_BYTES).
MAX_PHOTOS = 12
MAX_PHOTO_BYTES = 8 * 1024 * 1024
#: Longest actuator name (``[actuators.NAME]``) [characters]: printed in titles and tables.
MAX_ACTUATOR_NAME = 40


def range_of(section: str, key: str) -> Range | None:
    """The range of ``section.key`` (``trials.<file>.key`` looks up ``trials.key``)."""
    if section.startswith("trials."):
        section = "trials"
    elif section.startswith("actuators."):  # [actuators.NAME]: the [actuator] keys
        section = "actuator"
    return RANGES.get(f"{section}.{key}")


def reason_suffix(section: str, key: str) -> str:
    """``"; allowed [0.001, 5] m: link from ..."`` for an error message, or ``""``."""
    found = range_of(section, key)
    return "" if found is None else f"; allowed {found.text()}: {found.reason}"
