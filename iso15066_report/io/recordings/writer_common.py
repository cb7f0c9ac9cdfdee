"""Pieces shared by the writers: the time origin, integer stamps, signals in mapping units."""

from __future__ import annotations

import numpy as np

from .mapping import Mapping
from .trial import Trial
from .units import from_si

DEFAULT_ORIGIN_NS = 1_000_000_000_000
"""[ns] log time of ``t = 0`` when the trial has no wall-clock start (1000 s after the epoch:
far below any wall-clock time, and leaves room for device stamps before the control start)."""


def time_origin(trial: Trial) -> int:
    """[ns] log time written for ``t = 0``: the trial's wall-clock start, else a fixed value."""
    start = trial.meta.start_time_ns
    return int(start) if start is not None else DEFAULT_ORIGIN_NS


def sample_times(count: int, rate: float) -> np.ndarray:
    """[s] ``count`` sample times at ``rate`` [Hz] from 0 that survive every writer exactly.

    ``k * round(1e9 / rate) / 1e9``: integer nanoseconds over 1e9, which is what the readers
    compute from MCAP stamps, so a trial sampled on these times reads back bit-identical.
    ``np.arange(count) / rate`` is the same for integer rates in Hz (both are the correctly
    rounded k / rate); ``np.arange(count) * period`` can differ by one ulp.

    >>> sample_times(3, 1000.0)
    array([0.   , 0.001, 0.002])
    """
    period_ns = int(round(1e9 / rate))
    return np.arange(count, dtype=np.int64) * period_ns / 1e9


def stamps_ns(t: np.ndarray, origin_ns: int) -> np.ndarray:
    """[ns] integer stamps ``origin + round(t * 1e9)``.

    Times are quantised to 1 ns; a time that is ``integer_ns / 1e9`` reads back bit-identical
    (the readers compute ``(stamp - origin) / 1e9``).
    """
    relative = np.rint(np.asarray(t, dtype=np.float64) * 1e9).astype(np.int64)
    stamps = relative + np.int64(origin_ns)
    if stamps.size and int(stamps.min()) < 0:
        raise ValueError("times before the log time origin cannot be written as MCAP log times")
    return stamps


def signal_columns(trial: Trial, mapping: Mapping) -> dict[str, np.ndarray | None]:
    """Every signal of ``trial`` in the units the mapping names (the inverse of the readers)."""
    units = mapping.units
    torque_constant = trial.actuator.torque_constant

    def convert(values: np.ndarray | None, unit: str) -> np.ndarray | None:
        return None if values is None else from_si(values, unit, torque_constant)

    return {
        "motor_position": convert(trial.motor_position, units.motor_position),
        "motor_torque": convert(trial.motor_torque, units.motor_torque),
        "motor_velocity": convert(trial.motor_velocity, units.motor_velocity),
        "load_position": convert(trial.load_position, units.load_position),
        "online_estimate": convert(trial.online_estimate, units.online_estimate),
        "force": convert(trial.force, units.force),
    }


def wrench_rows(force: np.ndarray, mapping: Mapping) -> np.ndarray:
    """``(n, 6)`` WrenchStamped rows (force x, y, z, torque x, y, z) that the ROS 2 reader
    maps back to ``force`` [mapping units]: on ``force_axis`` (``norm``: along +z), or on the
    ``force_field`` ``[-]wrench.force.<axis>`` / ``[-]wrench.torque.<axis>`` (a torque is
    ``force * force_lever_arm``); another field is not a WrenchStamped one (ValueError)."""
    rows = np.zeros((force.size, 6))
    if mapping.force_field is None and mapping.force_axis == "norm":
        rows[:, 2] = force
        return rows
    path = mapping.force_paths()["force"]
    parts = path.parts
    if len(parts) != 3 or parts[0] != "wrench" or parts[1] not in ("force", "torque") or \
            parts[2] not in ("x", "y", "z"):
        raise ValueError(f"the ROS 2 writer writes geometry_msgs/msg/WrenchStamped: force_field "
                         f"{str(path)!r} is not wrench.force.<axis> or wrench.torque.<axis>")
    column = "xyz".index(str(parts[2])) + (3 if parts[1] == "torque" else 0)
    values = -force if path.negate else force
    rows[:, column] = values * mapping.force_lever_arm if mapping.force_lever_arm else values
    return rows
