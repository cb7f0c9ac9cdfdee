"""Ingest speed: reading a 60 s ROS 2 trial against a bare ``mcap`` iteration of the same file.

Run: ``python3 benchmarks/ingest.py [--seconds 60] [--repeats 5]``

The trial: 1 kHz ``sensor_msgs/msg/JointState`` and 2 kHz ``geometry_msgs/msg/WrenchStamped``
(the rigid synthetic collision test of ``tests/logs_synth.py``). Timed, best of ``repeats``:

- baseline: ``mcap.reader.make_reader(f).iter_messages()`` over every message, no decoding;
- ``read_trial``: our whole reader (scan, vectorised CDR decode, SI conversion, validation,
  clock alignment), and its parts;
- the decoders DESIGN.md asks to choose between, over the same messages: mcap-ros2-support
  (``iter_decoded_messages``), rosbags ``deserialize_cdr``, and the vectorised decoder.

Memory: tracemalloc peak of reading one trial, and of iterating a folder of three copies with
``iter_campaign`` (trials are read one at a time, so the peak must not triple).
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT))

from mcap.reader import NonSeekingReader, make_reader  # noqa: E402
from mcap_ros2.decoder import DecoderFactory as Ros2DecoderFactory  # noqa: E402

from iso15066_report.io import CampaignConfig, iter_campaign, read_trial, write_trial  # noqa: E402
from iso15066_report.io.recordings.mcap_io import TopicSink, scan_mcap  # noqa: E402
from iso15066_report.io.recordings.cdr_stream import schema_typestore  # noqa: E402
from iso15066_report.io.recordings.mcap_ros2 import decode_topic  # noqa: E402


def best(function, repeats: int) -> float:
    """[s] fastest of ``repeats`` runs."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()

    from logs_synth import synth_trial

    folder = Path(tempfile.mkdtemp(prefix="ingest-"))
    try:
        start = time.perf_counter()
        trial = synth_trial(duration=args.seconds, contact_time=args.seconds / 3)
        path = write_trial(trial, folder, "trial", "ros2-mcap")[0]
        written = time.perf_counter() - start
        n_joint, n_force = trial.t.size, trial.force_t.size
        size = path.stat().st_size
        print(f"file: {args.seconds:g} s trial, {n_joint} JointState + {n_force} WrenchStamped "
              f"messages, {size / 1e6:.1f} MB (simulated and written in {written:.1f} s)")

        def bare() -> None:
            with path.open("rb") as stream:
                for _ in make_reader(stream).iter_messages():
                    pass

        def bare_streaming() -> None:
            with path.open("rb") as stream:
                for _ in NonSeekingReader(stream).iter_messages(log_time_order=False):
                    pass

        def ours() -> None:
            read_trial(path)

        config = CampaignConfig()

        def ours_no_align() -> None:
            read_trial(path, config, align=False)

        def scan_only() -> None:
            scan_mcap(path, ["/joint_states", "/force"], TopicSink)

        scan = scan_mcap(path, ["/joint_states", "/force"])  # raw messages, for the decoders

        def fast_decode() -> None:
            for topic in ("/joint_states", "/force"):
                decode_topic(str(path), scan.topics[topic], "fast")

        def rosbags_decode() -> None:
            for topic in ("/joint_states", "/force"):
                raw = scan.topics[topic]
                store = schema_typestore(raw.schema_name, raw.schema_data.decode())
                for message in raw.data:
                    store.deserialize_cdr(message, raw.schema_name)

        def mcap_ros2_decode() -> None:
            with path.open("rb") as stream:
                reader = make_reader(stream, decoder_factories=[Ros2DecoderFactory()])
                for _ in reader.iter_decoded_messages():
                    pass

        baseline = best(bare, args.repeats)
        rows = [
            ("bare mcap iteration (make_reader.iter_messages), baseline", baseline),
            ("bare mcap NonSeekingReader iteration (file order)", best(bare_streaming, args.repeats)),
            ("read_trial (decode, validate, align)", best(ours, args.repeats)),
            ("read_trial without alignment", best(ours_no_align, args.repeats)),
            ("  scan only (one streaming pass, messages counted)", best(scan_only, args.repeats)),
            ("  vectorised CDR decode of the messages (held in a list)", best(fast_decode, args.repeats)),
            ("rosbags deserialize_cdr of the scanned messages", best(rosbags_decode, max(1, args.repeats // 2))),
            ("mcap-ros2-support iter_decoded_messages", best(mcap_ros2_decode, max(1, args.repeats // 2))),
        ]
        n = n_joint + n_force
        print(f"{'':60s} {'time s':>8s} {'us/msg':>8s} {'x bare':>7s}")
        for label, seconds in rows:
            print(f"{label:60s} {seconds:8.3f} {seconds / n * 1e6:8.2f} {seconds / baseline:7.2f}")
        ratio = rows[2][1] / baseline
        print(f"read_trial / bare iteration = {ratio:.2f} (target <= 2); against the streaming "
              f"reader {rows[2][1] / rows[1][1]:.2f}")

        tracemalloc.start()
        read_trial(path)
        one = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        for k in (1, 2):
            shutil.copy(path, folder / f"trial_{k}.mcap")
        tracemalloc.start()
        count = sum(1 for _ in iter_campaign(folder))
        three = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        print(f"memory peak: one trial {one / 1e6:.1f} MB; iter_campaign over {count} trials "
              f"{three / 1e6:.1f} MB (file {size / 1e6:.1f} MB each)")
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
