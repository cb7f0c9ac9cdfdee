"""A small physical collision test for the logs tests and the ingest benchmark.

Rigid load-side model (Eq. 16 with the Table 2 actuator): J_hat thdd_L = i tau_M - tau_g -
i tau_f - tau_d, a velocity controller driving the link into a spring-damper pad and retracting
0.15 s after contact, an encoder with 4096 x 4 counts per motor revolution, a force device at
2 kHz with its own clock (``t_device = t_control - offset``) and white noise.
"""

from __future__ import annotations

import math

import numpy as np

from iso15066_report.core.actuator.model import ActuatorParams
from iso15066_report.io import Trial, TrialMeta

RPM = 2.0 * math.pi / 60.0


def synth_trial(
    duration: float = 2.0,
    speed_rpm: float = 3000.0,
    clock_offset: float = 0.035,
    force_noise: float = 0.2,
    pad_stiffness: float = 25_000.0,
    seed: int = 0,
    start_time_ns: int | None = 1_765_000_000_000_000_000,
    with_optional: bool = True,
    control_rate: float = 1000.0,
    force_rate: float = 2000.0,
    contact_time: float = 0.6,
) -> Trial:
    """A trial whose device clock runs ``clock_offset`` [s] behind the controller."""
    rng = np.random.default_rng(seed)
    actuator = ActuatorParams()
    i, J, lever = actuator.gear_ratio, actuator.reflected_inertia, actuator.lever_arm
    omega_ref = speed_rpm * RPM / i  # [rad/s] load speed
    pad_angle = omega_ref * contact_time
    k_theta = pad_stiffness * lever**2  # [N m/rad]
    c_theta = 0.02 * k_theta
    substeps = 10
    h = 1.0 / (control_rate * substeps)
    n_fine = int(round(duration * control_rate * substeps))
    theta, omega = 0.0, omega_ref
    fine_t = np.arange(n_fine) * h
    fine_theta = np.empty(n_fine)
    fine_force = np.empty(n_fine)
    fine_tau = np.empty(n_fine)
    retract_at = None
    tau_m = 0.0
    for k in range(n_fine):
        t = fine_t[k]
        if k % substeps == 0:  # the 1 kHz controller
            if retract_at is None and theta > pad_angle:
                retract_at = t + 0.15
            ref = -omega_ref if (retract_at is not None and t >= retract_at) else omega_ref
            tau_m = (40.0 * (ref - omega) + actuator.gravity_torque * math.sin(theta)) / i
            tau_m = max(-actuator.max_motor_torque, min(actuator.max_motor_torque, tau_m))
        penetration = theta - pad_angle
        contact = max(0.0, k_theta * penetration + c_theta * omega) if penetration > 0 else 0.0
        omega_m = omega * i
        friction = actuator.viscous_friction * omega_m + actuator.coulomb_friction * math.tanh(omega_m / 0.1)
        accel = (i * tau_m - actuator.gravity_torque * math.sin(theta) - i * friction - contact) / J
        omega += accel * h
        theta += omega * h
        fine_theta[k], fine_force[k], fine_tau[k] = theta, contact / lever, tau_m
    every = substeps
    n = n_fine // every
    t = np.arange(n) * 1_000_000 / 1e9 * (1000.0 / control_rate)
    t = np.round(t * 1e9).astype(np.int64) / 1e9
    counts = 2.0 * math.pi / (4096 * 4)
    motor_position = np.round(fine_theta[::every][:n] * i / counts) * counts
    motor_torque = fine_tau[::every][:n]
    n_force = int(round(duration * force_rate)) - int(round(abs(clock_offset) * force_rate)) - 2
    device_t = np.arange(n_force) * int(round(1e9 / force_rate)) / 1e9
    true_t = device_t + clock_offset  # t_control = t_device + offset
    force = np.interp(true_t, fine_t, fine_force) + force_noise * rng.standard_normal(n_force)
    optional = {}
    if with_optional:
        optional = {
            "motor_velocity": np.gradient(motor_position, t),
            "load_position": fine_theta[::every][:n].copy(),
            "online_estimate": np.interp(t, fine_t, fine_force * lever),
        }
    meta = TrialMeta(
        trial_id=f"chest_{int(speed_rpm)}_1",
        body_region="chest",
        speed_rpm=float(speed_rpm),
        repetition=1,
        online_observer="hosm",
        start_time_ns=start_time_ns,
    )
    return Trial(t=t, motor_position=motor_position, motor_torque=motor_torque, force_t=device_t,
                 force=force, meta=meta, actuator=actuator, **optional)
