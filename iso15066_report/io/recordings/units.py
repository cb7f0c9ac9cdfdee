"""Conversion of logged signals to SI: the one place where units are changed.

Every reader hands its raw columns to :func:`to_si` (signals) or :func:`time_to_seconds`
(timestamps) together with the unit the mapping names; nothing else in the package scales a
logged value.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

TimeUnit = Literal["s", "ms", "us", "ns"]
AngleUnit = Literal["rad", "deg"]
SpeedUnit = Literal["rad/s", "deg/s", "rpm"]
TorqueUnit = Literal["N m", "mN m", "A"]
ForceUnit = Literal["N", "kN"]

NS_PER_UNIT: dict[str, int] = {"s": 1_000_000_000, "ms": 1_000_000, "us": 1_000, "ns": 1}
"""[ns] length of one time unit."""

_SCALE: dict[str, float] = {
    "rad": 1.0,
    "deg": math.pi / 180.0,
    "rad/s": 1.0,
    "deg/s": math.pi / 180.0,
    "rpm": 2.0 * math.pi / 60.0,
    "N m": 1.0,
    "mN m": 1.0e-3,
    "N": 1.0,
    "kN": 1.0e3,
}

WALL_CLOCK_MIN_NS = 1_000_000_000_000_000_000
"""[ns] timestamps above this (2001-09-09) are taken as wall-clock times since the Unix epoch."""


def to_si(values: np.ndarray, unit: str, torque_constant: float | None = None) -> np.ndarray:
    """A signal in SI units (float64).

    Parameters
    ----------
    values : ndarray
        Raw logged values.
    unit : str
        Unit of ``values``: ``rad``, ``deg``, ``rad/s``, ``deg/s``, ``rpm``, ``N m``,
        ``mN m``, ``A`` (motor current, turned into torque with ``torque_constant``), ``N``,
        ``kN``.
    torque_constant : float, optional
        [N m/A] needed for ``A``.

    Returns
    -------
    ndarray
        Values in rad, rad/s, N m or N.

    >>> to_si(np.array([180.0]), "deg")
    array([3.14159265])
    >>> to_si(np.array([2.0]), "A", torque_constant=0.0302)
    array([0.0604])
    """
    array = np.asarray(values, dtype=np.float64)
    if unit == "A":
        if torque_constant is None or not torque_constant > 0:
            raise ValueError("a current in A needs a positive torque constant [N m/A]")
        return array * torque_constant
    try:
        scale = _SCALE[unit]
    except KeyError:
        raise ValueError(f"unknown unit {unit!r}; known: {', '.join([*_SCALE, 'A'])}") from None
    return array if scale == 1.0 else array * scale


def from_si(values: np.ndarray, unit: str, torque_constant: float | None = None) -> np.ndarray:
    """Inverse of :func:`to_si` (used by the writers).

    >>> from_si(np.array([np.pi]), "deg")
    array([180.])
    """
    array = np.asarray(values, dtype=np.float64)
    if unit == "A":
        if torque_constant is None or not torque_constant > 0:
            raise ValueError("a current in A needs a positive torque constant [N m/A]")
        return array / torque_constant
    scale = _SCALE[unit]
    return array if scale == 1.0 else array / scale


def time_to_seconds(raw: np.ndarray, unit: str, origin: float | int) -> np.ndarray:
    """[s] times ``raw`` (in ``unit``) relative to ``origin`` (same unit).

    Integer nanosecond stamps are subtracted as integers first, so wall-clock stamps keep
    their nanosecond resolution; the result is ``(raw - origin) / units_per_second``.

    >>> time_to_seconds(np.array([1_700_000_000_001_000_000]), "ns", 1_700_000_000_000_000_000)
    array([0.001])
    >>> time_to_seconds(np.array([0.5, 1.5]), "s", 0)
    array([0.5, 1.5])
    """
    per_second = 1_000_000_000 // NS_PER_UNIT[unit]
    array = np.asarray(raw)
    integer = array.dtype.kind in "iu" and isinstance(origin, (int, np.integer))

    def convert(part: np.ndarray) -> np.ndarray:
        if integer:
            relative = (part.astype(np.int64) - np.int64(origin)).astype(np.float64)
        else:
            relative = part.astype(np.float64) - float(origin)
        return relative if per_second == 1 else relative / per_second

    if array.ndim != 1:
        return convert(array)
    # Block by block into the result: a long record needs no full-size temporaries (the
    # streaming reader's memory budget); the same operations, so the same values.
    out = np.empty(array.shape, dtype=np.float64)
    for start in range(0, array.size, _TIME_BLOCK):
        out[start : start + _TIME_BLOCK] = convert(array[start : start + _TIME_BLOCK])
    return out


_TIME_BLOCK = 1 << 16
"""[samples] block size of :func:`time_to_seconds`."""
