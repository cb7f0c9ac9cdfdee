"""``read_trial``: any trial file -> validated, clock-aligned :class:`Trial` (or our error).

Order of work: stream the file (SHA-256 as the bytes pass; MCAP messages decoded batch by
batch into column arrays, never the whole file in memory), decode by format
(:mod:`.file_signals`: :mod:`.mcap_ros2`, :mod:`.mcap_json`, :mod:`.csv_format`), choose the
parameters (:mod:`.trial_params`: an explicit ``campaign.toml`` section wins over the file's,
with a warning when they differ), convert times, attach metadata (:mod:`.trial_meta`: the MCAP
record ``iso15066``, else the ``[trials]`` table, else an error naming what is missing), validate (:mod:`.validate`), salvage or reject a truncated MCAP, align the clocks
(:mod:`.align`).

Salvage policy: only a genuinely truncated MCAP (cut at its end: no checksum failed, no
readable summary; a corrupt one is rejected, its metadata untrusted) whose intact part holds
both topics and a
complete impact (the force falls back below the impact threshold after its peak) is read with a
warning on ``Trial.warnings``; otherwise it is rejected naming the low-level error.

``meta.sha256`` is the SHA-256 of the file read (for a CSV pair: of the control file
``NAME.csv``, so it matches ``sha256sum NAME.csv``).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np

from ...errors import LogFormatError, ReportError
from ...core.standard.speed_axis import CONTACT_SPEED_MM_S
from ..recordings.align import estimate_clock_offset
from ..campaign.campaign import CampaignConfig
from ..recordings.csv_format import FORCE_SUFFIX
from ..recordings.decoded import DecodedLog
from .file_signals import read_signals
from ..recordings.mcap_io import describe_error
from ..recordings.mcap_ros2 import Decoder
from ..recordings.metadata import time_origin_from_record
from ..recordings.trial import Trial
from .trial_meta import assign_contact_point, row_conflicts, trial_meta
from ..recordings.units import NS_PER_UNIT, WALL_CLOCK_MIN_NS, time_to_seconds
from .validate import check_decoded, impact_is_complete


def _seconds(decoded: dict[str, Any], origin_ns: int | None, time_unit: str) -> tuple[np.ndarray, np.ndarray, int | None]:
    """Control and force times [s] from the log's start, and the wall-clock start [ns]."""
    if "control_ns" in decoded:  # integer stamps: released as soon as converted (memory)
        control = decoded.pop("control_ns")
        origin = origin_ns if origin_ns is not None else (int(control[0]) if control.size else 0)
        start = origin if origin >= WALL_CLOCK_MIN_NS else None
        t = time_to_seconds(control, "ns", origin)
        del control
        return t, time_to_seconds(decoded.pop("force_ns"), "ns", origin), start
    control, force = decoded["control_time"], decoded["force_time"]
    per_unit = NS_PER_UNIT[time_unit]
    first = control[0] if control.size else 0
    if control.size and float(first) * per_unit >= WALL_CLOCK_MIN_NS:
        origin: Any = int(first) if control.dtype.kind in "iu" else float(first)
        start = int(origin * per_unit) if isinstance(origin, int) else int(round(origin * per_unit))
    else:
        origin, start = 0, None
    return time_to_seconds(control, time_unit, origin), time_to_seconds(force, time_unit, origin), start


def force_source(path: Path, mapping: Any, encoding: str | None) -> str:
    """Where the force of ``path`` was read and which ``[mapping]`` key selects another."""
    if encoding is None:
        return (f"read column '{mapping.columns.force}' of {path.name[: -len('.csv')]}"
                f"{FORCE_SUFFIX}; [mapping.columns] force selects another column")
    topic = f"topic '{mapping.force_topic}'"
    if mapping.force_field is not None:
        read = mapping.force_field
        if mapping.force_lever_arm is not None:
            read = f"{read} / {mapping.force_lever_arm:g} m (force_lever_arm)"
        return (f"read {read} of {topic}; [mapping] force_field selects another field "
                "(a dotted path, e.g. 'wrench.force.x', 'vector.z', 'data') and force_topic "
                "another topic")
    if encoding == "cdr":
        axis = mapping.force_axis
        field = "|wrench.force|" if axis == "norm" else f"wrench.force.{axis.lstrip('-')}"
        return (f"read {field} of {topic}; [mapping] force_axis "
                f"(now {axis!r}: x, y, z, -x, -y, -z or norm) selects another axis, "
                "force_field any numeric field (e.g. 'wrench.torque.z', 'vector.z', 'data') "
                "and force_topic another topic")
    return (f"read field '{mapping.columns.force}' of {topic}; [mapping.columns] force "
            "selects another field, [mapping] force_field a nested one (e.g. 'wrench.force.x')")


def decode_file(
    path: Path, config: CampaignConfig | None = None, decoder: Decoder = "fast"
) -> DecodedLog:
    """The signals, metadata and parameters of one trial file, not yet validated or aligned."""
    path = Path(path)
    config = config or CampaignConfig()
    mapping = config.mapping
    name = str(path)
    read = read_signals(path, config, decoder)
    record, decoded, sha = read.record, read.decoded, read.sha256
    warnings = read.params.warnings
    source = force_source(path, mapping, None if path.name.endswith(".csv") else read.encoding)
    if mapping.force_lever_arm is not None and not path.name.endswith(".csv"):
        warnings.append(
            f"{path}: force = {mapping.force_field} / {mapping.force_lever_arm:g} m ([mapping] "
            "force_lever_arm): the force component perpendicular to the lever at that "
            "distance; a contact force inclined to the lever or nearer the axis is larger"
        )
    origin = time_origin_from_record(record) if record else None
    t, force_t, start = _seconds(decoded, origin, mapping.units.time)
    meta = trial_meta(path, record, config)
    conflict = row_conflicts(meta, config.trial_entry(path.name)) if record else ""
    meta = assign_contact_point(path, meta, config)
    meta = dataclasses.replace(meta, actuator=read.params.name)  # the one it is analysed with
    if meta.start_time_ns is None and start is not None:  # the log has a wall-clock start
        meta = dataclasses.replace(meta, start_time_ns=start)
    trial = Trial(
        t=t,
        force_t=force_t,
        motor_position=decoded["motor_position"],
        motor_torque=decoded["motor_torque"],
        force=decoded["force"],
        motor_velocity=decoded["motor_velocity"],
        load_position=decoded["load_position"],
        online_estimate=decoded["online_estimate"],
        meta=dataclasses.replace(meta, source_file=path.name, sha256=sha),
        actuator=read.params.actuator,
        controller=read.params.controller,
        warnings=tuple(warnings),
        actuator_mismatch=read.params.mismatch,
        record_conflict=conflict,
        motor_signals=read.motor_signals,
        salvaged=read.error is not None,
    )
    return DecodedLog(path=name, trial=trial, error=read.error, force_source=source)



def read_trial(
    path: Path, config: CampaignConfig | None = None, *, align: bool = True, decoder: Decoder = "fast"
) -> Trial:
    """Read, validate and clock-align one trial file.

    Parameters
    ----------
    path : Path
        ``*.mcap`` or the control file ``NAME.csv`` of a CSV pair.
    config : CampaignConfig, optional
        The campaign's configuration (mapping, parameters, trials table); defaults otherwise.
    align : bool
        Estimate ``Trial.clock_offset`` (:mod:`.align`); False leaves it None.
    decoder : {"fast", "rosbags"}
        ROS 2 CDR decoder: the vectorised one or rosbags' ``deserialize_cdr``.

    Raises
    ------
    LogFormatError
        Naming the file and the problem (subclass ``AlignmentError`` for the clocks).
    """
    config = config or CampaignConfig()
    try:
        return _read_trial(Path(path), config, align, decoder)
    except LogFormatError:
        raise
    except ReportError as error:
        raise LogFormatError(f"{path}: {error}") from error
    except Exception as error:  # noqa: BLE001 - last line of defence: corrupt input, never a traceback
        raise LogFormatError(f"{path}: cannot read ({describe_error(error)})") from error


def _read_trial(path: Path, config: CampaignConfig, align: bool, decoder: Decoder) -> Trial:
    log = decode_file(path, config, decoder)
    trial = log.trial
    settings = config.validation
    warnings = list(trial.warnings)
    if log.error is not None:
        analysis = config.analysis  # the impact threshold the metrics will use
        complete = trial.force.size > 0 and impact_is_complete(
            trial.force, analysis.force_threshold_fraction, analysis.noise_multiple
        )
        if not complete:
            raise LogFormatError(
                f"{path}: truncated MCAP ({describe_error(log.error)}); the intact part "
                f"({trial.t.size} control and {trial.force.size} force samples) does not hold a "
                f"complete impact"
            ) from log.error
        warnings.append(
            f"{path}: truncated MCAP ({describe_error(log.error)}); salvaged the intact "
            f"part ({trial.t.size} control and {trial.force.size} force samples, the impact is complete)"
        )
    check_decoded(log, settings)
    if trial.motor_signals and config.speed_axis == CONTACT_SPEED_MM_S:
        # Conservative: the fit's x is the lower of the commanded and the measured speed
        #; a motor encoder cannot be compared with a contact speed without
        # an actuator, so the trial would lose that check. Its axis is the motor speed.
        raise LogFormatError(
            f"{path}: records motor signals ([mapping] control topic), but the campaign's "
            "[trials] rows give contact speeds (speed_mm_s): a trial with motor signals is "
            "on the motor-speed axis (give speed_rpm and the [actuator]), or record the "
            "contact-speed campaign with the measuring device's force alone")
    offset = correlation = None
    if align and trial.motor_signals:  # a device-only trial has one clock: nothing to align
        alignment = estimate_clock_offset(
            trial.t, trial.motor_position, trial.motor_torque, trial.force_t, trial.force,
            trial.actuator,
            max_offset=settings.max_clock_offset,
            min_correlation=settings.min_alignment_correlation,
            path=str(path),
        )
        offset, correlation = alignment.offset, alignment.correlation
    return trial.replace(clock_offset=offset, warnings=tuple(warnings),
                         alignment_correlation=correlation)
