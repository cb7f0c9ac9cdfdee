"""One simulated collision test as a scenario: what is hit, how fast, and the rig's sensors.

:class:`TwinScenario` is what :func:`iso15066_report.twin.trial.simulate_trial` runs and what a
campaign plan (:mod:`iso15066_report.twin.campaign_plan`) lists, one per trial: its fields are the
test's settings, its methods the reference move and the plant they make.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..core.actuator.model import RPM, ActuatorParams
from ..core.standard.iso import region_key
from ..core.observers.estimators import ObserverName
from ..io.recordings.trial import TrialMeta
from .control import plant_params
from .plant import PlantParams
from .trajectory import LspbMove


@dataclass(frozen=True)
class TwinScenario:
    """One simulated collision test: what is hit, how fast, and the rig's sensors.

    Attributes
    ----------
    body_region : str
        Body region (key, name or alias of :data:`iso15066_report.core.standard.iso.BODY_REGIONS`); its spring
        constant K is the pad's.
    speed_rpm : float
        [rpm] commanded MOTOR speed of the move (load speed ``speed_rpm / i``).
    repetition : int
        1-based repetition index.
    online_observer : {"simple", "hosm"}
        Observer that feeds the controller.
    seed : int
        Seed of the trial's random generator (noise, pad scatter, clock offset).
    trial_id : str or None
        Defaults to ``"<region>_<speed:05d>rpm_r<repetition>"``.
    start_angle_deg, end_angle_deg, pad_angle_deg : float
        [deg] the move (seed Section 5.3: 180 -> 270) and where the pad is touched.
    blend_acceleration : float
        [rad/s^2] load-side acceleration of the LSPB blends.
    rest_before_move, record_after_contact : float
        [s] log time before the move starts, and (at least) after the reference reaches the
        pad.
    max_record_after_contact : float or None
        [s] the recording goes on after ``record_after_contact`` until the link is off the pad
        at the end of both records (the control log, and the device's, which ends up to
        ``|clock_offset|`` earlier or later on the control clock) with 50 ms to spare, as an
        operator stops the logger once the arm is free, but at most this long after the
        reference reaches the pad. A link clamped on the pad is recorded this
        long: the quasi-static check (force more than 0.5 s after onset) needs the record to
        outlast every contact by 0.5 s or to end free of contact. None (default):
        ``record_after_contact + 1.2`` s.
    pad_damping : float
        [s/m] Hunt-Crossley damping of the pad, ``F = K delta (1 + lambda delta')``
        (:mod:`iso15066_report.twin.plant`); 0.5 s/m: restitution about 0.9 at 0.3 m/s.
    pad_stiffness_scatter : float
        [-] relative standard deviation of the pad spring from trial to trial (placement, pad
        wear): repetitions scatter as real ones do.
    pad_stiffness : float or None
        [N/m] the pad's spring before the scatter; None: the body region's K (Table A.3). A
        calibrated twin (``iso15066-report calibrate``) sets the rig's own, which is softer
        where a pad sits in series with the device's spring.
    plant_inertia_scale : float
        [-] the plant's motor and load inertias J_M, J_L times this (the controller and the
        observers keep the campaign's J_hat): a calibrated rig's effective inertia.
    gearbox_damping_ratio : float
        [-] structural damping of the gearbox mode (see :mod:`iso15066_report.twin.plant`).
    friction_smoothing_speed : float
        [rad/s] motor speed scale of the smoothed sign of Eq. 6 (plant and controller).
    speed_cutoff : float or None
        [Hz] the controller's load speed (damping term of Eq. 21, friction model) is the
        encoder's backward difference through a first-order low-pass at this cutoff (a drive's
        speed filter). None: use the online observer's speed estimate instead (seed Fig. 4);
        with the simple DOB's slow low-pass that delays the damping and makes re-impacts grow.
    control_period : float
        [s] controller and observer period (1 kHz, seed Section 5.1).
    substeps : int
        RK4 sub-steps per control period (10: 100 us).
    encoder_counts_per_rev : int
        Motor encoder counts per motor revolution (after quadrature).
    current_noise : float
        [A] standard deviation of the measured motor current (torque = current x k_t).
    torque_decimals, estimate_decimals : int
        The logged motor torque [N m] and online estimate [N m] are rounded to this many
        decimals (the drive's reporting resolution; 5: 10 uN m, about 0.3 mA). The controller
        and observer work with the rounded torque, so an offline re-run on the log reproduces
        the online estimate up to its own rounding.
    force_sample_rate : float
        [Hz] force device rate (PRMS: 2 kHz).
    force_noise : float
        [N] standard deviation of the measured force.
    force_decimals : int
        The measured force is rounded to this many decimals (1: 0.1 N resolution).
    clock_offset : float or None
        [s] ``t_control = t_device + offset``; None draws it uniformly in
        ``+-max_clock_offset``.
    max_clock_offset : float
        [s] range of the drawn clock offset.
    start_time_ns : int or None
        Wall-clock start of the log [ns since the Unix epoch] written into the metadata.
    contact_area : float or None
        [m^2] contact area of the pad, written into the metadata (enables the pressure check);
        None: not given.
    """

    body_region: str
    speed_rpm: float
    repetition: int = 1
    online_observer: ObserverName = "hosm"
    seed: int = 0
    trial_id: str | None = None
    start_angle_deg: float = 180.0
    end_angle_deg: float = 270.0
    pad_angle_deg: float = 225.0
    blend_acceleration: float = 30.0
    rest_before_move: float = 0.1
    record_after_contact: float = 0.8
    max_record_after_contact: float | None = None
    pad_damping: float = 0.5
    pad_stiffness_scatter: float = 0.03
    pad_stiffness: float | None = None
    plant_inertia_scale: float = 1.0
    gearbox_damping_ratio: float = 0.05
    friction_smoothing_speed: float = 0.5
    speed_cutoff: float | None = 50.0
    control_period: float = 1.0e-3
    substeps: int = 10
    encoder_counts_per_rev: int = 16384
    current_noise: float = 0.02
    torque_decimals: int = 5
    estimate_decimals: int = 4
    force_sample_rate: float = 2000.0
    force_noise: float = 0.5
    force_decimals: int = 1
    clock_offset: float | None = None
    max_clock_offset: float = 0.15
    start_time_ns: int | None = None
    contact_area: float | None = None

    def __post_init__(self) -> None:
        problems = []
        if not (self.speed_rpm > 0.0 and math.isfinite(self.speed_rpm)):
            problems.append(f"speed_rpm must be a positive number, got {self.speed_rpm}")
        if self.repetition < 1:
            problems.append(f"repetition must be at least 1, got {self.repetition}")
        if not self.end_angle_deg > self.start_angle_deg:
            problems.append(
                f"the move must run in the positive direction (the pad's side), got "
                f"{self.start_angle_deg} -> {self.end_angle_deg} deg"
            )
        if self.online_observer not in ("simple", "hosm"):
            problems.append(f"online_observer must be 'simple' or 'hosm', got {self.online_observer!r}")
        if self.substeps < 1 or not self.control_period > 0.0:
            problems.append("substeps must be >= 1 and control_period > 0")
        if not self.longest_record_after_contact >= self.record_after_contact > 0.0:
            problems.append(
                "record_after_contact must be positive and at most max_record_after_contact, got "
                f"{self.record_after_contact} and {self.max_record_after_contact} s"
            )
        if self.encoder_counts_per_rev < 0 or min(self.current_noise, self.force_noise) < 0.0:
            problems.append("encoder counts and noise levels must not be negative")
        if problems:
            raise ValueError("invalid twin scenario: " + "; ".join(problems))

    @property
    def longest_record_after_contact(self) -> float:
        """[s] ``max_record_after_contact``, or ``record_after_contact + 1.2`` when None."""
        if self.max_record_after_contact is None:
            return self.record_after_contact + 1.2
        return self.max_record_after_contact

    @property
    def name(self) -> str:
        """The trial id (and file stem)."""
        if self.trial_id is not None:
            return self.trial_id
        return f"{region_key(self.body_region)}_{int(round(self.speed_rpm)):05d}rpm_r{self.repetition}"

    def meta(self, actuator: str | None = None) -> TrialMeta:
        """What the simulated trial is (its file's ``iso15066`` record and its ``[trials]``
        row): region key, speed, repetition, online observer, start, contact area, and the
        name of the ``[actuators.NAME]`` it runs on (None: the single ``[actuator]``)."""
        return TrialMeta(
            trial_id=self.name,
            body_region=region_key(self.body_region),
            speed_rpm=float(self.speed_rpm),
            repetition=int(self.repetition),
            online_observer=self.online_observer,
            start_time_ns=self.start_time_ns,
            contact_area=self.contact_area,
            actuator=actuator,
        )

    def move(self, actuator: ActuatorParams) -> LspbMove:
        """The reference move at the commanded speed (load speed = motor speed / i)."""
        return LspbMove(
            start=math.radians(self.start_angle_deg),
            end=math.radians(self.end_angle_deg),
            speed=self.speed_rpm * RPM / actuator.gear_ratio,
            acceleration=self.blend_acceleration,
            start_time=self.rest_before_move,
        )

    def plant(self, actuator: ActuatorParams, pad_stiffness: float) -> PlantParams:
        """The twin's plant for this scenario: the rig's inertia, gearbox damping and friction
        smoothing, and the pad at ``pad_angle_deg`` with this trial's spring ``pad_stiffness``
        [N/m] (drawn around the nominal, see ``pad_stiffness_scatter``)."""
        return plant_params(
            actuator,
            inertia_scale=self.plant_inertia_scale,
            gearbox_damping_ratio=self.gearbox_damping_ratio,
            friction_smoothing_speed=self.friction_smoothing_speed,
            pad_angle=math.radians(self.pad_angle_deg),
            pad_stiffness=pad_stiffness,
            pad_damping=self.pad_damping,
        )
