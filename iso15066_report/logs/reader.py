"""``read_trial``: any trial file -> validated, clock-aligned :class:`Trial` (or our error).

Order of work: stream the file (SHA-256 as the bytes pass; MCAP messages decoded batch by
batch into column arrays, never the whole file in memory), decode by format (:mod:`.mcap_ros2`,
:mod:`.mcap_json`, :mod:`.csv_format`), convert times, attach metadata (the MCAP record
``iso15066``, else the ``[trials]`` table, else an error naming what is missing), choose the
parameters (an explicit ``campaign.toml`` section wins over the file's, with a warning when they
differ), validate (:mod:`.validate`), salvage or reject a truncated MCAP, align the clocks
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
import hashlib
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import ValidationError

from ..actuator.model import ActuatorParams, ControllerParams
from ..errors import LogFormatError, ReportError
from ..standard.speed_axis import CONTACT_SPEED_MM_S
from .align import estimate_clock_offset
from .campaign import CampaignConfig, check_params, trial_stem
from .campaign_sections import TrialEntry
from .csv_format import FORCE_SUFFIX, decode_csv, decode_force_csv, force_csv_path
from .decoded import DecodedLog
from .mapping import Mapping
from .mcap_io import (ChannelInfo, ScanResult, SinkFactory, TopicSink, describe_error, read_bytes,
                      scan_mcap)
from .mcap_json import decode_json, json_sink
from .mcap_ros2 import Decoder, decode_ros2, decode_ros2_force, ros2_sink
from .rosbag2_bag import scan_bag
from .metadata import METADATA_NAME, meta_from_record, params_from_record, time_origin_from_record
from .trial import Trial, TrialMeta
from .units import NS_PER_UNIT, WALL_CLOCK_MIN_NS, time_to_seconds
from .validate import check_decoded, impact_is_complete


def _stem(path: Path) -> str:
    return trial_stem(path.name)


def _params_diff(embedded: Any, configured: Any) -> list[str]:
    return [f"{f.name} {getattr(embedded, f.name)!r} -> {getattr(configured, f.name)!r}"
            for f in dataclasses.fields(type(configured))
            if getattr(embedded, f.name) != getattr(configured, f.name)]


def _named_actuator(path: Path, record: dict[str, str] | None, config: CampaignConfig) -> str | None:
    """The actuator a trial file names: its ``[trials]`` row's ``actuator`` (which wins), else
    its record's (None: it names none). Read before the signals are decoded, so it raises
    nothing: a missing or bad metadata record is named later, after the format's errors."""
    row = config.trial_entry(path.name)
    if row is not None and row.actuator is not None:
        return row.actuator
    return (record.get("actuator") or None) if record else None


def _choose_params(
    config: CampaignConfig, record: dict[str, str] | None, path: str, named: str | None
) -> tuple[str | None, ActuatorParams, ControllerParams, list[str], str]:
    """The trial's actuator (name, parameters), controller, warnings and actuator mismatch.

    The actuator is the one the trial names (``named``, from its ``[trials]`` row or its
    record) among ``[actuators.NAME]``, else the single ``[actuator]``. An explicit
    section wins over the file's embedded parameters; when the file's record names another
    actuator or other actuator parameters than the trial is analysed with, the mismatch is
    returned (the trial is flagged: a trial analysed with another actuator's parameters never
    passes silently); a controller difference is a warning.
    """
    warnings: list[str] = []
    mismatch = ""
    recorded_name = None if record is None else (record.get("actuator") or None)
    try:
        # A record's actuator name assigns the trial only among named actuators; with the
        # single unnamed [actuator] it is analysed with that (its parameters still compared).
        name, configured_actuator = config.actuator_for(
            named if config.actuators else None, path)
    except ValueError as error:  # CampaignConfigError: names the trial and the known ones
        raise LogFormatError(str(error)) from error
    chosen: list[Any] = []
    for section, cls in (("actuator", ActuatorParams), ("controller", ControllerParams)):
        configured = configured_actuator if section == "actuator" else config.controller
        explicit = section in config.explicit_sections or (
            section == "actuator" and bool(config.actuators))
        embedded = None
        if record:
            try:  # the file's own parameters pass the checks of campaign.toml's
                embedded = params_from_record(record, section, cls)
                if embedded is not None and not explicit:
                    check_params(section, embedded, f"'{METADATA_NAME}' metadata record")
            except (ValueError, TypeError) as error:  # CampaignConfigError is a ValueError
                raise LogFormatError(f"{path}: bad {error}") from error
        if explicit or embedded is None:
            if embedded is not None and embedded != configured:
                diffs = ", ".join(_params_diff(embedded, configured))
                where = (f"[actuators.{name}]" if section == "actuator" and name is not None
                         else f"[{section}]")
                if section == "actuator":
                    mismatch = (f"the file's '{METADATA_NAME}' record holds other actuator "
                                f"parameters than {where} of campaign.toml it is analysed "
                                f"with: {diffs} (recorded -> analysed): is it this "
                                "actuator's trial?")
                else:
                    warnings.append(f"{path}: {where} of campaign.toml overrides the file's "
                                    f"values: {diffs}")
            chosen.append(configured)
        else:
            chosen.append(embedded)
    if recorded_name is not None and name is not None and recorded_name != name and not mismatch:
        mismatch = (f"the file's '{METADATA_NAME}' record names actuator {recorded_name!r}, "
                    f"but it is analysed with [actuators.{name}]: is it this actuator's trial?")
    return name, chosen[0], chosen[1], warnings, mismatch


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


def _sink_factory(path: str, mapping: Mapping, decoder: Decoder) -> SinkFactory:
    """Sinks for the mapped topics: decode by each channel's message encoding as it streams."""

    def make(info: ChannelInfo, expected: int | None) -> TopicSink:
        role = "control" if info.topic == mapping.control_topic else "force"
        if info.message_encoding == "cdr":
            return ros2_sink(info, expected, path=path, mapping=mapping, decoder=decoder, role=role)
        if info.message_encoding == "json":
            return json_sink(info, expected, path=path, mapping=mapping, role=role)
        return TopicSink(info, expected)  # decode_file names the encoding

    return make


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


def check_scan_integrity(path: Path, scan: ScanResult, wanted: tuple[str, ...]) -> None:
    """Reject a corrupt MCAP, and one whose summary counts other messages than were read.

    Only a genuine truncation (:attr:`ScanResult.truncated`) may be salvaged; a checksum or
    record failure before the end of the file is corruption, and then neither the data nor the
    metadata record read before it is trusted. An intact file whose summary statistics list
    more (or fewer) messages on a wanted topic than the pass read has lost records silently
    (inner lengths that skip messages)."""
    if scan.error is not None and not scan.truncated:
        size = path.stat().st_size if path.exists() else 0
        raise LogFormatError(
            f"{path}: corrupt MCAP ({describe_error(scan.error)}) at byte {scan.error_offset} of "
            f"{size}: a checksum or a record fails before the end of the file, so neither its "
            "data nor its metadata is trusted (only a file cut at its end is salvaged)"
        ) from scan.error
    if scan.error is None and scan.summary_counts is not None:
        for topic in wanted:
            listed = scan.summary_counts.get(topic)
            read = scan.message_counts.get(topic, 0)
            if listed is not None and listed != read:
                raise LogFormatError(
                    f"{path}: the file's summary lists {listed} messages on '{topic}' but "
                    f"{read} were read: records inside the file are cut or corrupt"
                )


def decode_file(
    path: Path, config: CampaignConfig | None = None, decoder: Decoder = "fast"
) -> DecodedLog:
    """The signals, metadata and parameters of one trial file, not yet validated or aligned."""
    path = Path(path)
    config = config or CampaignConfig()
    mapping = config.mapping
    record: dict[str, str] | None = None
    scan_error: Exception | None = None
    name = str(path)
    motor_signals = True
    if path.name.endswith(FORCE_SUFFIX):  # NAME.force.csv alone: a device-only trial
        control_path = path.with_name(path.name[: -len(FORCE_SUFFIX)] + ".csv")
        if control_path.exists():
            raise LogFormatError(f"{path}: a device file; read its control file "
                                 f"{control_path.name} instead")
        data = read_bytes(path)
        sha = hashlib.sha256(data).hexdigest()
        actuator_name, actuator, controller, warnings, mismatch = _choose_params(
            config, None, name, _named_actuator(path, None, config))
        decoded = decode_force_csv(path, data, mapping)
        motor_signals = False
    elif path.name.endswith(".csv"):
        force_path = force_csv_path(path)
        data = read_bytes(path)
        force_data = read_bytes(force_path)
        sha = hashlib.sha256(data).hexdigest()
        actuator_name, actuator, controller, warnings, mismatch = _choose_params(
            config, None, name, _named_actuator(path, None, config))
        decoded = decode_csv(path, data, force_path, force_data, mapping, actuator.torque_constant)
    else:
        wanted = (mapping.control_topic, mapping.force_topic)
        scan = (scan_bag if path.is_dir() else scan_mcap)(
            path, wanted, _sink_factory(name, mapping, decoder))
        sha = scan.sha256
        scan_error = scan.error
        check_scan_integrity(path, scan, wanted)
        missing = [topic for topic in wanted if topic not in scan.topics]
        # The device's force without any control topic: a device-only trial (an intact file:
        # a truncated one might have lost the control topic's first chunk).
        motor_signals = not (missing == [mapping.control_topic] and scan_error is None)
        if missing and motor_signals:
            present = ", ".join(sorted(scan.message_counts)) or "none"
            cut = f"; the file is truncated ({describe_error(scan_error)})" if scan_error else ""
            raise LogFormatError(
                f"{path}: missing topic{'s' if len(missing) > 1 else ''} "
                f"{', '.join(repr(m) for m in missing)} (topics in the file: {present}){cut}"
            )
        record = scan.metadata.get(METADATA_NAME)
        actuator_name, actuator, controller, warnings, mismatch = _choose_params(
            config, record, name, _named_actuator(path, record, config))
        encoding = scan.topics[mapping.force_topic if not motor_signals
                               else mapping.control_topic].message_encoding
        try:
            if not motor_signals:
                decoded = decode_ros2_force(scan, mapping)
            elif encoding == "cdr":
                decoded = decode_ros2(scan, mapping, actuator.torque_constant)
            elif encoding == "json":
                decoded = decode_json(scan, mapping, actuator.torque_constant)
            else:
                raise LogFormatError(
                    f"{path}: topic '{mapping.control_topic}' has message encoding "
                    f"{encoding!r}; expected cdr (ROS 2) or json"
                )
        except LogFormatError as error:
            if scan_error is not None:
                raise LogFormatError(
                    f"{error}; the file is truncated ({describe_error(scan_error)})"
                ) from scan_error
            raise
    source = force_source(path, mapping, None if path.name.endswith(".csv") else encoding)
    if mapping.force_lever_arm is not None and not path.name.endswith(".csv"):
        warnings.append(
            f"{path}: force = {mapping.force_field} / {mapping.force_lever_arm:g} m ([mapping] "
            "force_lever_arm): the force component perpendicular to the lever at that "
            "distance; a contact force inclined to the lever or nearer the axis is larger"
        )
    origin = time_origin_from_record(record) if record else None
    t, force_t, start = _seconds(decoded, origin, mapping.units.time)
    meta = _meta(path, record, config)
    conflict = row_conflicts(meta, config.trial_entry(path.name)) if record else ""
    meta = assign_contact_point(path, meta, config)
    meta = dataclasses.replace(meta, actuator=actuator_name)  # the one it is analysed with
    if meta.start_time_ns is None and start is not None:  # the log has a wall-clock start
        meta = dataclasses.replace(meta, start_time_ns=start)
    return DecodedLog(
        path=name,
        sha256=sha,
        t=t,
        force_t=force_t,
        motor_position=decoded["motor_position"],
        motor_torque=decoded["motor_torque"],
        force=decoded["force"],
        motor_velocity=decoded["motor_velocity"],
        load_position=decoded["load_position"],
        online_estimate=decoded["online_estimate"],
        meta=dataclasses.replace(meta, source_file=path.name, sha256=sha),
        actuator=actuator,
        controller=controller,
        start_time_ns=start,
        error=scan_error,
        warnings=warnings,
        force_source=source,
        actuator_mismatch=mismatch,
        record_conflict=conflict,
        motor_signals=motor_signals,
    )


#: The ``[trials]`` fields a file's ``iso15066`` record also holds, compared when both give
#: them (``actuator`` assigns a trial to an actuator and is compared by :func:`_choose_params`).
_COMPARED = ("body_region", "speed_rpm", "repetition", "online_observer", "trial_id",
             "start_time_ns", "contact_area", "location", "peak_pressure", "pressure_map",
             "contact_point")


def row_conflicts(recorded: TrialMeta, row: TrialEntry | None) -> str:
    """The sentence naming every field a file's ``[trials]`` row sets to another value than
    the file's own record states (empty when they agree, the record states none, or there is
    no row): the trial is flagged,
    never PASS, because which of the two is right is the lab's to say."""
    if row is None:
        return ""
    listed = row.to_meta(recorded.trial_id)
    differ = [f"{name.replace('_', ' ')}: [trials] row {getattr(listed, name)!r}, the file's "
              f"record {getattr(recorded, name)!r}"
              for name in _COMPARED if name in row.model_fields_set or name in ("body_region", "speed_rpm")
              # a value the record does not state, the row assigns (a contact point, ...)
              if getattr(recorded, name) is not None
              and getattr(listed, name) != getattr(recorded, name)]
    if not differ:
        return ""
    return ("the campaign.toml [trials] row contradicts the file's own record ("
            + "; ".join(differ) + "): which one describes the trial?")


def assign_contact_point(path: Path, meta: TrialMeta, config: CampaignConfig) -> TrialMeta:
    """``meta`` with its contact point (the ``[trials]`` row's, else the file record's, else
    the region's only one) and the contact point's Table A.2 location when the trial names
    none.

    Raises
    ------
    LogFormatError
        An unknown contact point, one on another body region, or a trial of a region with
        several contact points that names none (naming the known ones).
    """
    application = config.application
    points = {} if application is None else application.contact_points
    if not points:
        return meta
    row = config.trial_entry(path.name)
    name = row.contact_point if row is not None and row.contact_point else meta.contact_point
    on_region = [n for n, p in points.items() if p.body_region == meta.body_region]
    known = ", ".join(on_region) or "none"
    if name is None:
        if not on_region:
            return meta  # a region without contact points: its implicit one
        if len(on_region) > 1:
            raise LogFormatError(
                f"{path}: names no contact point, and its body region {meta.body_region} has "
                f"several ({known}): give [trials.\"{path.name}\"] contact_point = \"NAME\"")
        name = on_region[0]
    if name not in points:
        raise LogFormatError(f"{path}: names contact point {name!r}, not in campaign.toml "
                             f"[application.contact_points] (on {meta.body_region}: {known})")
    point = points[name]
    if point.body_region != meta.body_region:
        raise LogFormatError(
            f"{path}: a {meta.body_region} trial names contact point {name!r}, which is on "
            f"{point.body_region} (on {meta.body_region}: {known})")
    location = meta.location if meta.location is not None else point.location
    return dataclasses.replace(meta, contact_point=name, location=location)


def _meta(path: Path, record: dict[str, str] | None, config: CampaignConfig) -> TrialMeta:
    if record is not None and config.speed_axis == CONTACT_SPEED_MM_S:
        raise LogFormatError(
            f"{path}: its '{METADATA_NAME}' record states a commanded motor speed "
            f"({record.get('speed_rpm', '?')} rpm), but the campaign's [trials] rows give "
            "contact speeds (speed_mm_s): a file recorded on an actuator rig does not belong "
            "to a contact-speed campaign (no actuator converts one speed to the other)")
    if record is not None:
        try:
            meta = meta_from_record(record, _stem(path))
        except (ValueError, TypeError) as error:
            raise LogFormatError(f"{path}: bad '{METADATA_NAME}' metadata record: {error}") from error
        try:  # the same checks as a [trials] row: known body region, speed > 0, ...
            entry = TrialEntry.from_meta(meta)
        except ValidationError as error:
            problems = "; ".join(
                f"{'.'.join(str(p) for p in item['loc'])}: {item['msg']}" for item in error.errors()
            )
            raise LogFormatError(f"{path}: bad '{METADATA_NAME}' metadata record: {problems}") from error
        return dataclasses.replace(meta, body_region=entry.body_region)
    entry = config.trial_entry(path.name)
    if entry is None:
        raise LogFormatError(
            f"{path}: no trial metadata: neither an MCAP metadata record '{METADATA_NAME}' nor a "
            f"[trials.\"{path.name}\"] entry in campaign.toml (body_region, speed_rpm or "
            "speed_mm_s, repetition)"
        )
    return entry.to_meta(_stem(path))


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
    settings = config.validation
    warnings = list(log.warnings)
    if log.error is not None:
        analysis = config.analysis  # the impact threshold the metrics will use
        complete = log.force.size > 0 and impact_is_complete(
            log.force, analysis.force_threshold_fraction, analysis.noise_multiple
        )
        if not complete:
            raise LogFormatError(
                f"{path}: truncated MCAP ({describe_error(log.error)}); the intact part "
                f"({log.t.size} control and {log.force.size} force samples) does not hold a "
                f"complete impact"
            ) from log.error
        warnings.append(
            f"{path}: truncated MCAP ({describe_error(log.error)}); salvaged the intact "
            f"part ({log.t.size} control and {log.force.size} force samples, the impact is complete)"
        )
    check_decoded(log, settings)
    if log.motor_signals and config.speed_axis == CONTACT_SPEED_MM_S:
        # Conservative: the fit's x is the lower of the commanded and the measured speed
        #; a motor encoder cannot be compared with a contact speed without
        # an actuator, so the trial would lose that check. Its axis is the motor speed.
        raise LogFormatError(
            f"{path}: records motor signals ([mapping] control topic), but the campaign's "
            "[trials] rows give contact speeds (speed_mm_s): a trial with motor signals is "
            "on the motor-speed axis (give speed_rpm and the [actuator]), or record the "
            "contact-speed campaign with the measuring device's force alone")
    assert log.meta is not None and log.actuator is not None and log.controller is not None
    offset = correlation = None
    if align and log.motor_signals:  # a device-only trial has one clock: nothing to align
        alignment = estimate_clock_offset(
            log.t, log.motor_position, log.motor_torque, log.force_t, log.force, log.actuator,
            max_offset=settings.max_clock_offset,
            min_correlation=settings.min_alignment_correlation,
            path=str(path),
        )
        offset, correlation = alignment.offset, alignment.correlation
    return Trial(
        t=log.t,
        motor_position=log.motor_position,
        motor_torque=log.motor_torque,
        force_t=log.force_t,
        force=log.force,
        meta=log.meta,
        actuator=log.actuator,
        controller=log.controller,
        motor_velocity=log.motor_velocity,
        load_position=log.load_position,
        online_estimate=log.online_estimate,
        clock_offset=offset,
        warnings=tuple(warnings),
        alignment_correlation=correlation,
        actuator_mismatch=log.actuator_mismatch,
        record_conflict=log.record_conflict,
        motor_signals=log.motor_signals,
        salvaged=log.error is not None,
    )
