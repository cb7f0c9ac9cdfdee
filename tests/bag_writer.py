"""rosbag2 bags written with ``rosbags``' own Writer (not this package's writers), for tests.

The signals come from a trial this package read (a twin recording of ``sample_logs``); each
message is a ``rosbags`` typestore message (ROS 2 Humble ``sensor_msgs/msg/JointState`` on
``/joint_states``, joints ``motor`` and ``load``; ``geometry_msgs/msg/WrenchStamped`` on
``/force``) serialized to CDR by the typestore and written by
:class:`rosbags.rosbag2.Writer`, in MCAP or SQLITE3 storage, as ``ros2 bag record`` would.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from iso15066_report.io.recordings.trial import Trial

TYPESTORE = get_typestore(Stores.ROS2_HUMBLE)
STORAGE = {"mcap": StoragePlugin.MCAP, "sqlite3": StoragePlugin.SQLITE3}


def _header(stamp_ns: int, frame: str):
    Header = TYPESTORE.types["std_msgs/msg/Header"]
    Time = TYPESTORE.types["builtin_interfaces/msg/Time"]
    return Header(stamp=Time(sec=int(stamp_ns // 10**9), nanosec=int(stamp_ns % 10**9)),
                  frame_id=frame)


def write_bag(folder: Path, trial: Trial, *, storage: str = "mcap", motor: bool = True,
              origin_ns: int = 1_767_258_000_000_000_000, split_at: float | None = None
              ) -> Path:
    """Write ``trial`` as the bag folder ``folder`` (force only when ``motor`` is False).

    Times: control stamps ``origin_ns + t``, device stamps ``origin_ns + force_t`` (the
    device's own clock, as recorded), receive times equal to the stamps. ``split_at`` [s]
    starts a second storage file (a split bag) at that control time.
    """
    JointState = TYPESTORE.types["sensor_msgs/msg/JointState"]
    Wrench = TYPESTORE.types["geometry_msgs/msg/Wrench"]
    WrenchStamped = TYPESTORE.types["geometry_msgs/msg/WrenchStamped"]
    Vector3 = TYPESTORE.types["geometry_msgs/msg/Vector3"]
    zero = Vector3(x=0.0, y=0.0, z=0.0)
    messages: list[tuple[int, str, bytes]] = []
    if motor:
        load = trial.load_position if trial.load_position is not None else \
            np.full(trial.t.size, np.nan)
        velocity = trial.motor_velocity
        for k in range(trial.t.size):
            stamp = origin_ns + int(round(trial.t[k] * 1e9))
            msg = JointState(
                header=_header(stamp, "rig"), name=["motor", "load"],
                position=np.array([trial.motor_position[k], load[k]]),
                velocity=(np.array([velocity[k], np.nan]) if velocity is not None
                          else np.array([], dtype=np.float64)),
                effort=np.array([trial.motor_torque[k], np.nan]))
            messages.append((stamp, "/joint_states",
                             bytes(TYPESTORE.serialize_cdr(msg, JointState.__msgtype__))))
    for k in range(trial.force_t.size):
        stamp = origin_ns + int(round(trial.force_t[k] * 1e9))
        msg = WrenchStamped(header=_header(stamp, "device"), wrench=Wrench(
            force=Vector3(x=0.0, y=0.0, z=float(trial.force[k])), torque=zero))
        messages.append((stamp, "/force",
                         bytes(TYPESTORE.serialize_cdr(msg, WrenchStamped.__msgtype__))))
    messages.sort(key=lambda m: m[0])
    plugin = STORAGE[storage]
    split_ns = None if split_at is None else origin_ns + int(split_at * 1e9)
    parts = [messages] if split_ns is None else [
        [m for m in messages if m[0] < split_ns], [m for m in messages if m[0] >= split_ns]]
    # rosbags writes one storage file per Writer; a split bag's second file is written by a
    # second Writer and both are listed in one metadata.yaml (what rosbag2 --max-bag-size does)
    written = []
    for index, part in enumerate(parts):
        target = folder if index == 0 else folder.with_name(f"{folder.name}.part{index}")
        with Writer(target, version=9, storage_plugin=plugin) as writer:
            connections = {}
            if motor:
                connections["/joint_states"] = writer.add_connection(
                    "/joint_states", JointState.__msgtype__, typestore=TYPESTORE)
            connections["/force"] = writer.add_connection(
                "/force", WrenchStamped.__msgtype__, typestore=TYPESTORE)
            for stamp, topic, data in part:
                writer.write(connections[topic], stamp, data)
        written.append(target)
    if len(written) > 1:
        _merge_split(folder, written[1:])
    return folder


def _merge_split(folder: Path, others: list[Path]) -> None:
    """Move the other Writers' storage files into ``folder`` and list them all in its
    ``metadata.yaml`` (message counts and duration summed as rosbag2 does)."""
    import shutil

    import yaml

    meta_path = folder / "metadata.yaml"
    meta = yaml.safe_load(meta_path.read_text(encoding="utf-8"))
    info = meta["rosbag2_bagfile_information"]
    for index, other in enumerate(others, start=1):
        extra = yaml.safe_load((other / "metadata.yaml").read_text(encoding="utf-8"))
        extra_info = extra["rosbag2_bagfile_information"]
        renamed = {}
        for rel in extra_info["relative_file_paths"]:
            renamed[rel] = f"{folder.name}_{index}{Path(rel).suffix}"
            shutil.move(other / rel, folder / renamed[rel])
            info["relative_file_paths"].append(renamed[rel])
        for entry in extra_info.get("files", []):
            entry["path"] = renamed.get(entry["path"], entry["path"])
        info["message_count"] += extra_info["message_count"]
        for topic in info["topics_with_message_count"]:
            topic["message_count"] += next(
                t["message_count"] for t in extra_info["topics_with_message_count"]
                if t["topic_metadata"]["name"] == topic["topic_metadata"]["name"])
        end = (extra_info["starting_time"]["nanoseconds_since_epoch"]
               + extra_info["duration"]["nanoseconds"])
        info["duration"]["nanoseconds"] = end - info["starting_time"]["nanoseconds_since_epoch"]
        info["files"] = info.get("files", []) + extra_info.get("files", [])
        shutil.rmtree(other)
    meta_path.write_text(yaml.safe_dump(meta, sort_keys=False), encoding="utf-8")
