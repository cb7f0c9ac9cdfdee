"""Virtual twin of the single-joint test rig: one simulated collision test -> :class:`Trial`.

The paper validated its analysis against a Simulink virtual twin (seed Section 5.1, 5.4); this is
the package's own:

- plant: the double-inertia model Eq. 4a-c with friction Eq. 6 and gravity Eq. 22, hitting a
  contact pad with the body region's spring constant (:mod:`iso15066_report.twin.plant`);
- controller: the impedance law Eq. 21 in its corrected form (an erratum of the paper) at 1 kHz,
  fed by the online observer of the trial (simple DOB Eq. 18 or HOSM DOB Eq. 19-20, the
  streaming objects of :mod:`iso15066_report.observers.estimators`);
- reference: the LSPB move 180 deg -> 270 deg at the commanded motor speed
  (:mod:`iso15066_report.twin.trajectory`), the pad inside its constant-speed part;
- sensors: a motor encoder with a count per revolution, a current measurement with noise and a
  reporting resolution, a force device at 2 kHz with noise, a resolution and its own clock,
  offset from the controller's. All randomness comes from one ``numpy.random.Generator`` seeded
  by the scenario.

The controller, once per control period k (``dt`` = 1 ms):

1. read the encoder, ``theta_L = theta_M / i``;
2. ``e = theta_ref - theta_L``, ``e' = omega_ref - omega_hat`` with ``omega_hat`` the encoder
   speed through the drive's low-pass (``TwinScenario.speed_cutoff``; or the observer's speed)
   and the disturbance estimate ``tau_d_hat`` the observer returned at k - 1 (one sample of
   delay: the streaming step takes the torque of its own sample);
3. Eq. 21 corrected: ``tau_M = J_hat / (i J_d) (J_d theta_ref'' + C_d e' + K_d e - tau_d_hat)
   + tau_f_hat + (tau_g_hat + tau_d_hat) / i`` with ``tau_f_hat`` Eq. 6 at ``i omega_hat`` (the
   same smoothed sign as the plant) and ``tau_g_hat`` Eq. 22 at the encoder angle; saturated
   at ``max_motor_torque``;
4. the drive applies tau_M for the period; the current sensor reports it with noise; the observer
   steps with (encoder, measured torque). So running the same observer offline on the logged
   ``motor_position`` and ``motor_torque`` reproduces ``online_estimate`` (up to the rounding of
   the logged estimate).

Inserting step 3 into Eq. 16 with perfect knowledge gives Eq. 23,
``J_d e'' + C_d e' + K_d e = tau_d``: the link feels the virtual inertia J_d.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..actuator.model import RPM, ActuatorParams, ControllerParams
from ..standard.iso import body_region, region_key
from ..logs.trial import GroundTruth, Trial, TrialMeta
from ..observers.estimators import ObserverName, ObserverParams
from .control import LoopResult, plant_params, run_closed_loop
from .trajectory import LspbMove

__all__ = [
    "LoopResult",
    "ReleaseResponse",
    "TwinScenario",
    "plant_params",
    "run_closed_loop",
    "simulate_release",
    "simulate_trial",
]


@dataclass(frozen=True)
class TwinScenario:
    """One simulated collision test: what is hit, how fast, and the rig's sensors.

    Attributes
    ----------
    body_region : str
        Body region (key, name or alias of :data:`iso15066_report.standard.iso.BODY_REGIONS`); its spring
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

    def move(self, actuator: ActuatorParams) -> LspbMove:
        """The reference move at the commanded speed (load speed = motor speed / i)."""
        return LspbMove(
            start=math.radians(self.start_angle_deg),
            end=math.radians(self.end_angle_deg),
            speed=self.speed_rpm * RPM / actuator.gear_ratio,
            acceleration=self.blend_acceleration,
            start_time=self.rest_before_move,
        )


def _end_of_record(
    contact_force: np.ndarray, n_min: int, n_max: int, free: int, lookahead: int = 0
) -> int:
    """Number of control samples to keep: the smallest ``n_min <= n <= n_max`` such that the
    link is off the pad (zero true force) over samples ``n - free`` to ``n + lookahead - 1``
    (the device, whose record ends up to ``lookahead`` samples later on the control clock, sees
    that far), else ``n_max``.

    >>> _end_of_record(np.array([0, 5, 5, 0, 0, 0, 5, 0, 0], dtype=float), 2, 9, 2)
    5
    >>> _end_of_record(np.array([0, 5, 5, 0, 0, 0, 5, 0, 0], dtype=float), 2, 9, 2, lookahead=2)
    9
    >>> _end_of_record(np.array([0, 5, 5, 5, 5, 5, 5], dtype=float), 2, 7, 2)
    7
    """
    touching = np.concatenate(([0], np.cumsum(np.asarray(contact_force) > 0.0)))
    for n in range(max(n_min, free), n_max + 1):
        stop = min(n + lookahead, touching.size - 1)
        if touching[stop] == touching[n - free]:
            return n
    return n_max


def simulate_trial(
    scenario: TwinScenario,
    actuator: ActuatorParams = ActuatorParams(),
    controller: ControllerParams = ControllerParams(),
    observer: ObserverParams = ObserverParams(),
) -> Trial:
    """Simulate one collision test and return it as a recording would be read, plus the truth.

    Parameters
    ----------
    scenario : TwinScenario
    actuator : ActuatorParams
        Plant and controller model (the twin's model knowledge is perfect: the same numbers).
    controller : ControllerParams
    observer : ObserverParams

    Returns
    -------
    Trial
        ``t`` from 0 at 1 kHz, encoder ``motor_position``, measured ``motor_torque``, the online
        observer's ``online_estimate``, the device's ``force_t`` (own clock, from 0) and
        ``force``; ``clock_offset`` None (a reader aligns); ``truth`` holds the true contact
        torque, the true load angle and the true clock offset.
    """
    region = body_region(scenario.body_region)
    rng = np.random.default_rng(scenario.seed)
    move = scenario.move(actuator)
    pad_angle = math.radians(scenario.pad_angle_deg)
    contact_time = move.time_at(pad_angle)  # raises when the pad is not in the cruise part
    dt = scenario.control_period
    n_min = int(math.ceil((contact_time + scenario.record_after_contact) / dt))
    n_max = int(math.ceil((contact_time + scenario.longest_record_after_contact) / dt))

    # One generator, fixed order of draws: pad scatter, clock offset, current noise, force noise.
    nominal = region.spring_constant if scenario.pad_stiffness is None else scenario.pad_stiffness
    stiffness = nominal * (1.0 + scenario.pad_stiffness_scatter * rng.standard_normal())
    offset = scenario.clock_offset
    if offset is None:
        offset = float(rng.uniform(-scenario.max_clock_offset, scenario.max_clock_offset))
    n_sim = n_max + int(math.ceil(max(offset, 0.0) / dt)) + 1  # the device may outlast the log
    current_noise = scenario.current_noise * rng.standard_normal(n_sim)
    n_force_max = int(round(n_max * dt * scenario.force_sample_rate))
    force_noise = scenario.force_noise * rng.standard_normal(n_force_max)

    plant = plant_params(
        actuator,
        inertia_scale=scenario.plant_inertia_scale,
        gearbox_damping_ratio=scenario.gearbox_damping_ratio,
        friction_smoothing_speed=scenario.friction_smoothing_speed,
        pad_angle=pad_angle,
        pad_stiffness=stiffness,
        pad_damping=scenario.pad_damping,
    )
    loop = run_closed_loop(
        move.sample(np.arange(n_sim) * dt),
        move.start,
        plant,
        actuator,
        controller,
        observer,
        scenario.online_observer,
        dt=dt,
        substeps=scenario.substeps,
        encoder_counts_per_rev=scenario.encoder_counts_per_rev,
        current_noise=current_noise,
        torque_decimals=scenario.torque_decimals,
        speed_cutoff=scenario.speed_cutoff,
    )

    n_log = _end_of_record(
        loop.contact_force, n_min, n_max,
        free=int(math.ceil((max(-offset, 0.0) + 0.05) / dt)),
        lookahead=int(math.ceil(max(offset, 0.0) / dt)) + 1,
    )
    n_force = int(round(n_log * dt * scenario.force_sample_rate))
    force_t = np.arange(n_force) / scenario.force_sample_rate  # device clock
    true_force = np.interp(force_t + offset, loop.fine_t, loop.fine_force, left=0.0, right=0.0)
    force = np.round(true_force + force_noise[:n_force], scenario.force_decimals)

    log = slice(0, n_log)
    meta = TrialMeta(
        trial_id=scenario.name,
        body_region=region.key,
        speed_rpm=float(scenario.speed_rpm),
        repetition=int(scenario.repetition),
        online_observer=scenario.online_observer,
        start_time_ns=scenario.start_time_ns,
        contact_area=scenario.contact_area,
    )
    truth = GroundTruth(
        contact_torque=loop.contact_force[log] * actuator.lever_arm,
        load_position=loop.load_position[log],
        clock_offset=offset,
    )
    return Trial(
        t=loop.t[log],
        motor_position=loop.motor_position[log],
        motor_torque=loop.motor_torque[log],
        force_t=force_t,
        force=force,
        meta=meta,
        actuator=actuator,
        controller=controller,
        online_estimate=np.round(loop.online_estimate[log], scenario.estimate_decimals),
        truth=truth,
    )


@dataclass(frozen=True)
class ReleaseResponse:
    """The paper's open-loop test (seed Section 5.2): released at rest, no pad.

    Attributes
    ----------
    t : ndarray
        [s] control sample times.
    load_position : ndarray
        [rad] true load angle.
    """

    t: np.ndarray
    load_position: np.ndarray

    def period(self) -> float:
        """[s] mean period from the upward zero crossings of the load angle (linear interp.)."""
        angle = self.load_position
        rising = np.flatnonzero((angle[:-1] < 0.0) & (angle[1:] >= 0.0))
        if rising.size < 2:
            raise ValueError("fewer than two upward zero crossings: no period to measure")
        fraction = -angle[rising] / (angle[rising + 1] - angle[rising])
        crossings = self.t[rising] + fraction * (self.t[rising + 1] - self.t[rising])
        return float(np.mean(np.diff(crossings)))


def simulate_release(
    actuator: ActuatorParams = ActuatorParams(),
    controller: ControllerParams = ControllerParams(inertia_ratio=1.0, damping=0.0, stiffness=3.2),
    observer: ObserverParams = ObserverParams(),
    *,
    online_observer: ObserverName = "simple",
    release_angle_deg: float = 90.0,
    duration: float = 9.0,
    dt: float = 1.0e-3,
    substeps: int = 10,
    speed_cutoff: float | None = 50.0,
) -> ReleaseResponse:
    """The open-loop test of seed Section 5.2: reference 0, link released at 90 deg at rest.

    With friction and gravity compensated by Eq. 21 the link oscillates with the period of
    Eq. 24, ``T = 2 pi sqrt(J_d / K_d)`` (3.92 s for J_d = J_hat, K_d = 3.2, C_d = 0).
    """
    n = int(math.ceil(duration / dt))
    zeros = np.zeros(n)
    loop = run_closed_loop(
        (zeros, zeros, zeros),
        math.radians(release_angle_deg),
        plant_params(actuator),
        actuator,
        controller,
        observer,
        online_observer,
        dt=dt,
        substeps=substeps,
        speed_cutoff=speed_cutoff,
    )
    return ReleaseResponse(t=loop.t, load_position=loop.load_position)
