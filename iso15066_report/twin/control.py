"""Controller and plant together: the impedance law Eq. 21 (corrected) at 1 kHz on the twin.

:func:`run_closed_loop` steps the controller once per control period and integrates the plant of
:mod:`iso15066_report.twin.plant` between the periods; :mod:`iso15066_report.twin.trial` builds the
scenarios around it (see its module notes for the control law, step by step).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..actuator.model import ActuatorParams, ControllerParams
from ..observers.streaming import HosmObserver, SimpleObserver
from ..observers.estimators import ObserverName, ObserverParams
from .plant import NO_PAD, PlantParams, gearbox_damping, integrate_period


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


def _smooth_sign(x: float, scale: float) -> float:
    return math.tanh(x / scale)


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
    n = ref_angle.shape[0]
    i = actuator.gear_ratio
    j_hat = actuator.reflected_inertia
    j_d = controller.virtual_inertia(j_hat)
    c_d, k_d = controller.damping, controller.stiffness
    nu, tau_c, gravity = actuator.viscous_friction, actuator.coulomb_friction, actuator.gravity_torque
    k_t, limit = actuator.torque_constant, actuator.max_motor_torque
    smoothing = plant.friction_smoothing_speed
    count = 2.0 * math.pi / encoder_counts_per_rev if encoder_counts_per_rev > 0 else 0.0
    noise = np.zeros(n) if current_noise is None else np.asarray(current_noise, dtype=np.float64)

    state = np.array([i * initial_load_angle, 0.0, initial_load_angle, 0.0])
    p = plant.as_array()
    fine_force = np.zeros(n * substeps)
    out = {name: np.empty(n) for name in ("enc", "meas", "applied", "est", "vel", "angle")}

    def read_encoder(motor_angle: float) -> float:
        return count * math.floor(motor_angle / count) if count > 0.0 else motor_angle

    obs_class = {"simple": SimpleObserver, "hosm": HosmObserver}[online_observer]
    obs = obs_class(actuator, observer, dt, initial_motor_position=read_encoder(state[0]))
    estimate = velocity = 0.0
    gain = j_hat / (i * j_d)
    previous_encoder = read_encoder(state[0])
    speed_gain = 0.0 if speed_cutoff is None else 1.0 - math.exp(-2.0 * math.pi * speed_cutoff * dt)
    encoder_speed = 0.0
    for k in range(n):
        encoder = read_encoder(state[0])
        theta = encoder / i
        if speed_cutoff is not None:
            encoder_speed += speed_gain * ((encoder - previous_encoder) / (dt * i) - encoder_speed)
            previous_encoder = encoder
            velocity = encoder_speed
        error = ref_angle[k] - theta
        error_rate = ref_speed[k] - velocity
        motor_speed = i * velocity
        friction_hat = nu * motor_speed + tau_c * _smooth_sign(motor_speed, smoothing)  # Eq. 6
        gravity_hat = gravity * math.sin(theta)  # Eq. 22
        command = (
            gain * (j_d * ref_accel[k] + c_d * error_rate + k_d * error - estimate)
            + friction_hat
            + (gravity_hat + estimate) / i
        )  # Eq. 21, erratum 3
        applied = min(max(command, -limit), limit)
        measured = applied + k_t * noise[k]  # current sensor noise [A] x k_t
        if torque_decimals is not None:
            measured = round(measured, torque_decimals)
        out["enc"][k], out["meas"][k], out["applied"][k] = encoder, measured, applied
        out["angle"][k] = state[2]
        estimate, observer_velocity = obs.step(encoder, measured)
        if speed_cutoff is None:
            velocity = observer_velocity
        out["est"][k], out["vel"][k] = estimate, observer_velocity
        integrate_period(
            state, applied, substeps, dt / substeps, p, fine_force[k * substeps : (k + 1) * substeps]
        )
    # k / rate, correctly rounded: the same float as the integer-nanosecond stamps of MCAP.
    t = np.arange(n) / (1.0 / dt)
    return LoopResult(
        t=t,
        motor_position=out["enc"],
        motor_torque=out["meas"],
        applied_torque=out["applied"],
        online_estimate=out["est"],
        online_velocity=out["vel"],
        load_position=out["angle"],
        contact_force=fine_force[::substeps].copy(),
        fine_t=np.arange(n * substeps) * (dt / substeps),
        fine_force=fine_force,
    )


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
