"""One recording counted twice: near-identical trials and shared pressure maps.

:func:`~.trial_files.reject_duplicates` rejects byte-equal files and byte-equal force samples.
A copy with a millinewton of noise added to its force passes that test, and 18 of them raised
the sample's chest from 3408 to 3442 rpm. Independent repetitions differ twice over:

- their control records (encoder, motor torque, time stamps) are never byte-equal: the encoder
  and the current are measured anew (none of the sample's 36 trials share one);
- their force records, sample by sample, correlate far from 1: the device's own noise and the
  clock offset differ. In the sample the highest same-index correlation of two repetitions is
  0.9987, and even shifted to their best alignment two repetitions of the twin (whose physics
  repeat exactly) reach 0.99998 (pelvis, 7200 rpm). :data:`MIN_DUPLICATE_CORRELATION` lies
  above both: a copy with 1 mN of noise on 50-500 N reaches 1 - 1e-9.

So two trials are one recording (``duplicate_recording``, a blocker: the campaign cannot PASS)
when their force samples correlate at or above :data:`MIN_DUPLICATE_CORRELATION` index by
index; the blocker says when their control records are byte-equal too (the red team's copies).
Byte-equal control records alone are not enough: a simulated campaign's noise-free control
signals repeat exactly at one speed while its device noise differs. A pressure map whose bytes are used by
trials of different speeds (``shared_pressure_map``) is a blocker too: one contact's map says
nothing of a contact at another speed.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ...io.recordings.trial import Trial
from ..record import Blocker, TrialResult

DUPLICATE_RECORDING = "duplicate_recording"
SHARED_PRESSURE_MAP = "shared_pressure_map"
#: [-] same-index force correlation from which two recordings are one (module docstring).
MIN_DUPLICATE_CORRELATION = 0.99999
#: [-] records compared only when the shorter has at least this fraction of the longer's
#: samples (a copy cut by a few samples is still compared, over the common part).
MIN_LENGTH_RATIO = 0.9
#: Samples either side of a trial's force peak index within which another is compared: a copy
#: keeps the index of its peak (noise far below the peak's curvature moves it a sample or so).
PEAK_INDEX_WINDOW = 3


@dataclass(frozen=True, eq=False)
class RecordingPrint:
    """What the cross-trial comparison needs of one trial (made in the worker that read it).

    ``control_sha256``: SHA-256 of the control record (times, motor position and torque);
    ``force``: the device's force samples as recorded [N]."""

    source_file: str
    control_sha256: str
    force: np.ndarray

    @property
    def peak_index(self) -> int:
        return int(np.argmax(self.force)) if self.force.size else -1


def recording_print(trial: Trial, force: np.ndarray) -> RecordingPrint:
    """The :class:`RecordingPrint` of ``trial`` with its ``force`` samples as recorded [N]
    (before any chosen filter; kept in float32, enough for a correlation near 1)."""
    digest = hashlib.sha256()
    for array in (trial.t, trial.motor_position, trial.motor_torque):
        digest.update(np.ascontiguousarray(array, dtype=np.float64).tobytes())
    return RecordingPrint(trial.meta.source_file, digest.hexdigest(),
                          np.asarray(force, dtype=np.float32))


def force_correlation(a: np.ndarray, b: np.ndarray) -> float | None:
    """[-] Pearson correlation of two force records index by index over their common length;
    None when their lengths differ by more than :data:`MIN_LENGTH_RATIO` allows or one is
    constant.

    >>> x = np.sin(np.linspace(0.0, 3.0, 400)) * 100.0
    >>> round(force_correlation(x, x + 1e-3 * np.cos(np.arange(400.0))), 9)
    1.0
    """
    n = min(a.size, b.size)
    if n < 3 or n < MIN_LENGTH_RATIO * max(a.size, b.size):
        return None
    x = a[:n].astype(np.float64) - float(np.mean(a[:n], dtype=np.float64))
    y = b[:n].astype(np.float64) - float(np.mean(b[:n], dtype=np.float64))
    energy = float(np.sqrt(np.dot(x, x) * np.dot(y, y)))
    return float(np.dot(x, y)) / energy if energy > 0.0 else None


def _pairs(prints: Sequence[RecordingPrint]) -> list[tuple[int, int, tuple[float, bool]]]:
    """(i, j, (r, byte-equal control records)) of every pair that is one recording: force
    samples correlating at r >= :data:`MIN_DUPLICATE_CORRELATION`. Compared only near equal
    peak indices (sorted by it), so the work grows with the trials, not their square, and
    pairs with byte-equal control records (a copy whose force was shifted) as well."""
    candidates = set()
    order = sorted(range(len(prints)), key=lambda k: prints[k].peak_index)
    for pos, i in enumerate(order):
        for j in order[pos + 1:]:
            if prints[j].peak_index - prints[i].peak_index > PEAK_INDEX_WINDOW:
                break
            candidates.add((min(i, j), max(i, j)))
    by_control: dict[str, list[int]] = {}
    for k, p in enumerate(prints):
        by_control.setdefault(p.control_sha256, []).append(k)
    candidates.update((i, j) for members in by_control.values()
                      for n, i in enumerate(members) for j in members[n + 1:])
    out = []
    for i, j in sorted(candidates):
        a, b = prints[i], prints[j]
        r = force_correlation(a.force, b.force)
        if r is None or r < MIN_DUPLICATE_CORRELATION:
            continue
        out.append((i, j, (r, a.control_sha256 == b.control_sha256)))
    return out


def duplicate_blockers(prints: Sequence[RecordingPrint]) -> tuple[Blocker, ...]:
    """One ``duplicate_recording`` blocker per group of trials that are one recording."""
    parent = list(range(len(prints)))

    def root(k: int) -> int:
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    reasons: dict[int, set[tuple[float, bool]]] = {}
    for i, j, why in _pairs(prints):
        parent[root(j)] = root(i)
        reasons.setdefault(i, set()).add(why)
    groups: dict[int, list[int]] = {}
    for k in range(len(prints)):
        groups.setdefault(root(k), []).append(k)
    out = []
    for members in groups.values():
        if len(members) < 2:
            continue
        names = tuple(sorted(prints[k].source_file for k in members))
        pairs = sorted({w for k in members for w in reasons.get(k, ())})
        out.append(Blocker(DUPLICATE_RECORDING, files=names,
                           correlations=tuple(r for r, _ in pairs),
                           byte_equal=tuple(e for _, e in pairs)))
    return tuple(sorted(out, key=_order))


def _order(blocker: Blocker) -> tuple:
    """The order of the groups: by their size, their correlations (as printed, 7 decimals)
    and their files, as the report lists them."""
    shown = sorted({(f"{r:.7f}", e) for r, e in zip(blocker.correlations, blocker.byte_equal)})
    return str(len(blocker.files)), shown, blocker.files


def shared_pressure_map_blockers(trials: Sequence[TrialResult]) -> tuple[Blocker, ...]:
    """One ``shared_pressure_map`` blocker per pressure map (by its bytes' SHA-256) used by
    trials of different speeds."""
    by_map: dict[str, list[TrialResult]] = {}
    for t in trials:
        if t.pressure_map is not None:
            by_map.setdefault(t.pressure_map.sha256, []).append(t)
    out = []
    for rows in by_map.values():
        speeds = sorted({t.speed_rpm for t in rows})
        if len(speeds) < 2:
            continue
        files = tuple(sorted({t.pressure_map.file for t in rows if t.pressure_map is not None}))
        out.append(Blocker(SHARED_PRESSURE_MAP, files=files, at_speeds=tuple(speeds),
                           trials=tuple(sorted(t.source_file for t in rows))))
    return tuple(out)
