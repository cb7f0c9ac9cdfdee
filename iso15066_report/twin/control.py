"""Controller and plant together: the impedance law Eq. 21 (corrected) at 1 kHz on the twin.

:func:`run_closed_loop` steps the controller once per control period and integrates the plant of
:mod:`iso15066_report.twin.plant` between the periods; :mod:`iso15066_report.twin.trial` builds the
scenarios around it (see its module notes for the control law, step by step). The law itself is
:func:`impedance_law`; the encoder, current sensor and speed filter it reads are those of
:mod:`iso15066_report.twin.sensors`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..core.actuator.model import ActuatorParams, ControllerParams
from ..core.observers.streaming import HosmObserver, SimpleObserver
from ..core.observers.estimators import ObserverName, ObserverParams
from .plant import NO_PAD, PlantParams, gearbox_damping, integrate_period
from .sensors import current_sensor, drive_speed_filter, encoder_reader


@dataclass(frozen=True)
class LoopResult:
    """Raw signals of one closed-loop run, on the control clock (one value per period).

    Attributes
    ----------
    t : ndarray
        [s] control sample times ``k dt``.
    motor_position : ndarray
        [rad] encoder reading.
    motor_torque : ndarray
        [N m] measured motor torque (current sensor x k_t).
    applied_torque : ndarray
        [N m] torque the drive applied (after saturation).
    online_estimate, online_velocity : ndarray
        [N m], [rad/s] observer outputs at each sample.
    load_position : ndarray
        [rad] true load angle.
    contact_force : ndarray
        [N] true pad force.
    fine_t, fine_force : ndarray
        [s], [N] true pad force at every integration sub-step.
    """

    t: np.ndarray
    motor_position: np.ndarray
    motor_torque: np.ndarray
    applied_torque: np.ndarray
    online_estimate: np.ndarray
    online_velocity: np.ndarray
    load_position: np.ndarray
    contact_force: np.ndarray
    fine_t: np.ndarray = field(repr=False)
    fine_force: np.ndarray = field(repr=False)


#: The online observer of a trial, as the controller steps it once per period.
STREAMING_OBSERVERS = {"simple": SimpleObserver, "hosm": HosmObserver}


def impedance_law(
    actuator: ActuatorParams, controller: ControllerParams, friction_smoothing_speed: float
) -> Callable[[float, float, float, float, float, float], float]:
    """The controller of Eq. 21 (corrected, erratum 3) with its model of friction and gravity.

    Parameters
    ----------
    actuator : ActuatorParams
        The controller's model: J_hat, i, friction Eq. 6, gravity Eq. 22, the saturation.
    controller : ControllerParams
        J_hat / J_d, C_d, K_d.
    friction_smoothing_speed : float
        [rad/s] motor speed scale of the smoothed sign of Eq. 6 (the plant's).

    Returns
    -------
    callable
        ``motor_torque(theta, velocity, ref_angle, ref_speed, ref_accel, estimate)``: [rad] the
        encoder's load angle, [rad/s] the controller's load speed, [rad], [rad/s], [rad/s^2]
        the reference, [N m] the disturbance estimate of the previous period -> [N m] the motor
        torque to apply, saturated at ``max_motor_torque``.
    """
    i = actuator.gear_ratio
    j_hat = actuator.reflected_inertia
    j_d = controller.virtual_inertia(j_hat)
    c_d, k_d = controller.damping, controller.stiffness
    nu, tau_c, gravity = actuator.viscous_friction, actuator.coulomb_friction, actuator.gravity_torque
    limit = actuator.max_motor_torque
    smoothing = friction_smoothing_speed
    gain = j_hat / (i * j_d)

    def motor_torque(
        theta: float, velocity: float, ref_angle: float, ref_speed: float, ref_accel: float,
        estimate: float,
    ) -> float:
        error = ref_angle - theta
        error_rate = ref_speed - velocity
        motor_speed = i * velocity
        friction_hat = nu * motor_speed + tau_c * math.tanh(motor_speed / smoothing)  # Eq. 6
        gravity_hat = gravity * math.sin(theta)  # Eq. 22
        command = (
            gain * (j_d * ref_accel + c_d * error_rate + k_d * error - estimate)
            + friction_hat
            + (gravity_hat + estimate) / i
        )  # Eq. 21, erratum 3
        return min(max(command, -limit), limit)

    return motor_torque


def run_closed_loop(
    reference: tuple[np.ndarray, np.ndarray, np.ndarray],
    initial_load_angle: float,
    plant: PlantParams,
    actuator: ActuatorParams,
    controller: ControllerParams,
    observer: ObserverParams,
    online_observer: ObserverName,
    *,
    dt: float = 1.0e-3,
    substeps: int = 10,
    encoder_counts_per_rev: int = 16384,
    current_noise: np.ndarray | None = None,
    torque_decimals: int | None = None,
    speed_cutoff: float | None = None,
) -> LoopResult:
    """Run the controller of Eq. 21 (corrected) with an online observer on the twin's plant.

    Parameters
    ----------
    reference : (ndarray, ndarray, ndarray)
        [rad], [rad/s], [rad/s^2] reference load angle, speed and acceleration, one value per
        control period; their length is the number of periods.
    initial_load_angle : float
        [rad] the link starts at rest here, gearbox unloaded.
    plant : PlantParams
    actuator : ActuatorParams
        The controller's and observer's model (J_hat, friction, gravity, k_t, saturation).
    controller : ControllerParams
        J_hat / J_d, C_d, K_d.
    observer : ObserverParams
    online_observer : {"simple", "hosm"}
    dt : float
        [s] control period.
    substeps : int
        RK4 sub-steps per period.
    encoder_counts_per_rev : int
        Motor encoder resolution (0: ideal encoder).
    current_noise : ndarray or None
        [A] noise added to the measured current, one value per period.
    torque_decimals : int or None
        The measured torque [N m] is rounded to this many decimals (None: no rounding).
    speed_cutoff : float or None
        [Hz] low-pass of the encoder speed the controller uses; None: the observer's speed.

    Returns
    -------
    LoopResult
    """
    ref_angle, ref_speed, ref_accel = (np.asarray(r, dtype=np.float64) for r in reference)
    n, i, h = ref_angle.shape[0], actuator.gear_ratio, dt / substeps
    noise = np.zeros(n) if current_noise is None else np.asarray(current_noise, dtype=np.float64)
    read_encoder = encoder_reader(encoder_counts_per_rev)
    measure_torque = current_sensor(actuator.torque_constant, torque_decimals)
    motor_torque = impedance_law(actuator, controller, plant.friction_smoothing_speed)
    state = np.array([i * initial_load_angle, 0.0, initial_load_angle, 0.0])
    p, fine_force = plant.as_array(), np.zeros((n, substeps))  # one row per period
    enc, meas, applied_log, est, vel, angle = (np.empty(n) for _ in range(6))
    start = read_encoder(state[0])  # the encoder before the first period
    obs = STREAMING_OBSERVERS[online_observer](actuator, observer, dt, initial_motor_position=start)
    drive_speed = None if speed_cutoff is None else drive_speed_filter(speed_cutoff, dt, i, start)
    estimate = velocity = 0.0
    for k in range(n):
        encoder = read_encoder(state[0])
        if drive_speed is not None:
            velocity = drive_speed(encoder)
        applied = motor_torque(encoder / i, velocity, ref_angle[k], ref_speed[k], ref_accel[k],
                               estimate)
        measured = measure_torque(applied, noise[k])
        enc[k], meas[k], applied_log[k], angle[k] = encoder, measured, applied, state[2]
        estimate, observer_velocity = obs.step(encoder, measured)
        est[k], vel[k] = estimate, observer_velocity
        if drive_speed is None:
            velocity = observer_velocity
        integrate_period(state, applied, substeps, h, p, fine_force[k])
    # k / rate, correctly rounded: the same float as the integer-nanosecond stamps of MCAP.
    return LoopResult(t=np.arange(n) / (1.0 / dt), motor_position=enc, motor_torque=meas,
                      applied_torque=applied_log, online_estimate=est, online_velocity=vel,
                      load_position=angle, contact_force=fine_force[:, 0].copy(),
                      fine_t=np.arange(n * substeps) * h, fine_force=fine_force.reshape(-1))


def plant_params(
    actuator: ActuatorParams,
    *,
    inertia_scale: float = 1.0,
    gearbox_damping_ratio: float = 0.05,
    friction_smoothing_speed: float = 0.5,
    pad_angle: float = NO_PAD,
    pad_stiffness: float = 0.0,
    pad_damping: float = 0.0,
) -> PlantParams:
    """The twin's plant for an actuator: J_M, J_L, K_s, friction and gravity as in the model;
    ``inertia_scale`` multiplies J_M and J_L (a rig heavier or lighter than the model; the
    gearbox damping keeps its ratio)."""
    if not (inertia_scale > 0.0 and math.isfinite(inertia_scale)):
        raise ValueError(f"inertia_scale must be positive and finite, got {inertia_scale}")
    damping = gearbox_damping(actuator, gearbox_damping_ratio) * math.sqrt(inertia_scale)
    return PlantParams(
        gear_ratio=actuator.gear_ratio,
        motor_inertia=actuator.motor_inertia * inertia_scale,
        load_inertia=actuator.load_inertia * inertia_scale,
        gearbox_stiffness=actuator.gearbox_stiffness,
        gearbox_damping=damping,
        viscous_friction=actuator.viscous_friction,
        coulomb_friction=actuator.coulomb_friction,
        friction_smoothing_speed=friction_smoothing_speed,
        gravity_torque=actuator.gravity_torque,
        lever_arm=actuator.lever_arm,
        pad_angle=pad_angle,
        pad_stiffness=pad_stiffness,
        pad_damping=pad_damping,
    )
