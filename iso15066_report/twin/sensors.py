"""The test rig's sensors as the twin models them: what a reading is, given the truth.

- the motor encoder: the angle floored to whole counts (:func:`encoder_reader`);
- the drive's current measurement: the applied torque plus current noise, rounded to the
  drive's reporting resolution (:func:`current_sensor`);
- the drive's speed filter: the encoder's backward difference through a first-order low-pass
  (:func:`drive_speed_filter`);
- the force device: the true pad force sampled on the device's own clock, with noise and a
  resolution (:func:`device_force`).

The first three run once per control period inside the closed loop
(:func:`iso15066_report.twin.control.run_closed_loop`): each is a closure over its constants,
cheap enough to call a thousand times per simulated second.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np


def encoder_reader(counts_per_rev: int) -> Callable[[float], float]:
    """The motor encoder: a motor angle [rad] -> its reading [rad], floored to a whole count.

    Parameters
    ----------
    counts_per_rev : int
        Counts per motor revolution (after quadrature); 0: an ideal encoder (the angle itself).

    Returns
    -------
    callable
        ``read_encoder(motor_angle)`` [rad] -> [rad].

    >>> read_encoder = encoder_reader(4)  # a count is pi/2
    >>> read_encoder(2.0), read_encoder(-0.1)
    (1.5707963267948966, -1.5707963267948966)
    >>> encoder_reader(0)(1.25)
    1.25
    """
    count = 2.0 * math.pi / counts_per_rev if counts_per_rev > 0 else 0.0

    def read_encoder(motor_angle: float) -> float:
        return count * math.floor(motor_angle / count) if count > 0.0 else motor_angle

    return read_encoder


def current_sensor(
    torque_constant: float, torque_decimals: int | None
) -> Callable[[float, float], float]:
    """The drive's current measurement, reported as motor torque.

    Parameters
    ----------
    torque_constant : float
        [N m/A] k_t: a current noise [A] is a torque noise of k_t times it.
    torque_decimals : int or None
        The reported torque [N m] is rounded to this many decimals (None: no rounding).

    Returns
    -------
    callable
        ``measure_torque(applied, current_noise)``: [N m] applied torque and [A] noise of the
        sample -> [N m] measured torque.
    """

    def measure_torque(applied: float, current_noise: float) -> float:
        measured = applied + torque_constant * current_noise  # current sensor noise [A] x k_t
        if torque_decimals is not None:
            measured = round(measured, torque_decimals)
        return measured

    return measure_torque


def drive_speed_filter(
    cutoff: float, dt: float, gear_ratio: float, initial_encoder: float
) -> Callable[[float], float]:
    """The drive's load speed estimate: the encoder's backward difference through a first-order
    low-pass.

    Parameters
    ----------
    cutoff : float
        [Hz] cutoff of the low-pass.
    dt : float
        [s] control period (one call per period).
    gear_ratio : float
        [-] i: the load speed is the motor speed / i.
    initial_encoder : float
        [rad] encoder reading before the first call (the link at rest there: speed 0).

    Returns
    -------
    callable
        ``filtered_speed(encoder)``: [rad] this period's encoder reading -> [rad/s] the filtered
        load speed (it keeps the previous reading and the filter state between calls).
    """
    gain = 1.0 - math.exp(-2.0 * math.pi * cutoff * dt)
    previous = initial_encoder
    speed = 0.0

    def filtered_speed(encoder: float) -> float:
        nonlocal previous, speed
        speed += gain * ((encoder - previous) / (dt * gear_ratio) - speed)
        previous = encoder
        return speed

    return filtered_speed



def device_force(
    fine_t: np.ndarray,
    fine_force: np.ndarray,
    n_samples: int,
    sample_rate: float,
    clock_offset: float,
    noise: np.ndarray,
    decimals: int,
) -> tuple[np.ndarray, np.ndarray]:
    """The force device's record: the true pad force sampled on the device's own clock.

    Parameters
    ----------
    fine_t, fine_force : ndarray
        [s], [N] the true pad force at every integration sub-step, on the control clock.
    n_samples : int
        Number of device samples.
    sample_rate : float
        [Hz] device rate.
    clock_offset : float
        [s] ``t_control = t_device + offset``.
    noise : ndarray
        [N] measurement noise, at least ``n_samples`` values.
    decimals : int
        The measured force [N] is rounded to this many decimals (the device's resolution).

    Returns
    -------
    force_t, force : ndarray
        [s] device time from 0, [N] measured force (0 N plus noise outside the true record).
    """
    force_t = np.arange(n_samples) / sample_rate  # device clock
    true_force = np.interp(force_t + clock_offset, fine_t, fine_force, left=0.0, right=0.0)
    return force_t, np.round(true_force + noise[:n_samples], decimals)
