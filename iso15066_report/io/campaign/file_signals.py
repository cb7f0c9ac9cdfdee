"""A trial file's signals by format, before their times are converted and its metadata is
read: a CSV pair (``NAME.csv`` + ``NAME.force.csv``), a device-only ``NAME.force.csv``, an MCAP
file or a rosbag2 folder (streamed: messages decoded batch by batch into column arrays as the
SHA-256 passes), with the parameters the trial is analysed with (:mod:`.trial_params`).

A corrupt MCAP is rejected here (:func:`check_scan_integrity`); a truncated one is handed on
with its :attr:`FileSignals.error` for the salvage decision.
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any, NamedTuple

from ...errors import LogFormatError
from ..campaign.campaign import CampaignConfig
from ..recordings.csv_format import FORCE_SUFFIX, decode_csv, decode_force_csv, force_csv_path
from ..recordings.mapping import Mapping
from ..recordings.mcap_io import (ChannelInfo, ScanResult, SinkFactory, TopicSink, describe_error,
                                  read_bytes, scan_mcap)
from ..recordings.mcap_json import decode_json, json_sink
from ..recordings.mcap_ros2 import Decoder, decode_ros2, decode_ros2_force, ros2_sink
from ..recordings.metadata import METADATA_NAME
from ..recordings.rosbag2_bag import scan_bag
from .trial_params import ChosenParams, choose_params, named_actuator


class FileSignals(NamedTuple):
    """What one trial file's format reader found."""

    sha256: str
    """Of the file read (a CSV pair's: of its control file)."""
    decoded: dict[str, Any]
    """The signal arrays by name, times still in the log's unit."""
    params: ChosenParams
    record: dict[str, str] | None = None
    """The MCAP's ``iso15066`` metadata record (None: none, or a CSV)."""
    error: Exception | None = None
    """The low-level error that cut a truncated MCAP short."""
    encoding: str | None = None
    """The message encoding the signals were read in (None: a CSV)."""
    motor_signals: bool = True
    """False for a device-only trial: the force, no control log."""


def read_signals(path: Path, config: CampaignConfig, decoder: Decoder) -> FileSignals:
    """The signals of ``path`` by its format: device CSV, CSV pair, else MCAP or rosbag2."""
    if path.name.endswith(FORCE_SUFFIX):  # NAME.force.csv alone: a device-only trial
        return _device_csv(path, config)
    if path.name.endswith(".csv"):
        return _csv_pair(path, config)
    return _mcap(path, config, decoder)


def _device_csv(path: Path, config: CampaignConfig) -> FileSignals:
    """A device-only trial's ``NAME.force.csv`` (refused when its control file exists)."""
    control_path = path.with_name(path.name[: -len(FORCE_SUFFIX)] + ".csv")
    if control_path.exists():
        raise LogFormatError(f"{path}: a device file; read its control file "
                             f"{control_path.name} instead")
    data = read_bytes(path)
    sha = hashlib.sha256(data).hexdigest()
    params = choose_params(config, None, str(path), named_actuator(path, None, config))
    decoded = decode_force_csv(path, data, config.mapping)
    return FileSignals(sha, decoded, params, motor_signals=False)


def _csv_pair(path: Path, config: CampaignConfig) -> FileSignals:
    """A CSV pair: the control file ``path`` and its ``NAME.force.csv``."""
    force_path = force_csv_path(path)
    data = read_bytes(path)
    force_data = read_bytes(force_path)
    sha = hashlib.sha256(data).hexdigest()
    params = choose_params(config, None, str(path), named_actuator(path, None, config))
    decoded = decode_csv(path, data, force_path, force_data, config.mapping,
                         params.actuator.torque_constant)
    return FileSignals(sha, decoded, params)


def _mcap(path: Path, config: CampaignConfig, decoder: Decoder) -> FileSignals:
    """An MCAP file or rosbag2 folder: scanned once, checked, decoded by message encoding.

    A format error of a truncated file names the truncation too.
    """
    mapping = config.mapping
    wanted = (mapping.control_topic, mapping.force_topic)
    scan = (scan_bag if path.is_dir() else scan_mcap)(
        path, wanted, _sink_factory(str(path), mapping, decoder))
    scan_error = scan.error
    check_scan_integrity(path, scan, wanted)
    motor_signals = _has_motor_signals(path, scan, mapping)
    record = scan.metadata.get(METADATA_NAME)
    params = choose_params(config, record, str(path), named_actuator(path, record, config))
    encoding = scan.topics[mapping.force_topic if not motor_signals
                           else mapping.control_topic].message_encoding
    try:
        if not motor_signals:
            decoded = decode_ros2_force(scan, mapping)
        elif encoding == "cdr":
            decoded = decode_ros2(scan, mapping, params.actuator.torque_constant)
        elif encoding == "json":
            decoded = decode_json(scan, mapping, params.actuator.torque_constant)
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
    return FileSignals(scan.sha256, decoded, params, record, scan_error, encoding, motor_signals)


def _has_motor_signals(path: Path, scan: ScanResult, mapping: Mapping) -> bool:
    """Whether the file holds the control topic; False for a device-only trial (the device's
    force without any control topic, in an intact file: a truncated one might have lost the
    control topic's first chunk).

    Raises
    ------
    LogFormatError
        Any other topic missing (the topics in the file named).
    """
    wanted = (mapping.control_topic, mapping.force_topic)
    missing = [topic for topic in wanted if topic not in scan.topics]
    motor_signals = not (missing == [mapping.control_topic] and scan.error is None)
    if missing and motor_signals:
        present = ", ".join(sorted(scan.message_counts)) or "none"
        cut = f"; the file is truncated ({describe_error(scan.error)})" if scan.error else ""
        raise LogFormatError(
            f"{path}: missing topic{'s' if len(missing) > 1 else ''} "
            f"{', '.join(repr(m) for m in missing)} (topics in the file: {present}){cut}"
        )
    return motor_signals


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
