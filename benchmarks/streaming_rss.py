"""Streaming ingest: peak RSS and time of reading a long ROS 2 trial, against the decoded arrays.

Run: ``python3 benchmarks/streaming_rss.py [--seconds 600] [--file PATH] [--baseline-tree DIR]``

Writes (or reuses, ``--file``) a ``--seconds`` long ROS 2 MCAP trial (1 kHz JointState, 2 kHz
WrenchStamped, ``tests/logs_synth.py``), then, in a fresh interpreter per measurement, reads it
with ``decode_file`` (the ingest: scan, decode, SI conversion) and with ``read_trial`` (plus
validation and clock alignment), and prints the RSS the read added (``VmHWM`` after minus
``VmRSS`` before, from /proc/self/status, after the imports and a warm-up read of a small file)
against the bytes of the decoded arrays (target: at most 1.5x), and the time. With
``--baseline-tree DIR`` (e.g. a checkout of the commit before the streaming reader) the same
measurement runs on that tree's package, in the same run, twice per tree in the order this,
baseline, baseline, this, and the ratio of each tree's fastest run is printed (target: no
slower; the order keeps the first-run slowness of a shared machine off either tree).

``read_trial`` stays above 1.5x by design of its clock alignment, which must keep its bits: the
three FFT cross-correlations over the whole record (``io/recordings/align.py``, ``OffsetGrid.scores``)
transform at about twice the control-record length, and each numpy ``rfft``/``irfft`` of that
length holds its output, its plan and its work buffer (about two control-record lengths
each) besides the one spectrum the product needs: about nine control-record lengths at the
peak, 0.9x the decoded arrays of this file on top of them (1.9-2.0x measured). Below that only
a correlation of other rounding (blockwise or direct sums) goes.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CHILD = r"""
import json, sys, time, tempfile
from pathlib import Path
sys.path.insert(0, sys.argv[3] + "/tests")
from logs_synth import synth_trial
from iso15066_report.io import read_trial, write_trial
from iso15066_report.io.campaign.reader import decode_file

def status(key):
    for line in open("/proc/self/status"):
        if line.startswith(key + ":"):
            return int(line.split()[1]) * 1024

small = write_trial(synth_trial(duration=1.0), Path(tempfile.mkdtemp()), "warm")[0]
try:  # trees with numerics/jit.py (before issue 24): their long-file kernels compiled, as warm-up
    from iso15066_report.numerics import jit
except ImportError:  # a tree before the relayout, or before numba on demand
    try:
        from iso15066_report import jit
    except ImportError:
        jit = None
if jit is not None:
    jit._spent = jit.PYTHON_BUDGET
read_trial(small)  # imports, caches, numba
path, what = Path(sys.argv[1]), sys.argv[2]
before = status("VmRSS")
start, cpu = time.perf_counter(), time.process_time()
if what == "decode_file":
    log = decode_file(path).trial
else:
    log = read_trial(path)
seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
peak = status("VmHWM")
arrays = [log.t, log.force_t, log.motor_position, log.motor_torque, log.force,
          log.motor_velocity, log.load_position, log.online_estimate]
decoded = sum(a.nbytes for a in arrays if a is not None)
print(json.dumps({"seconds": seconds, "cpu": cpu, "added": peak - before, "decoded": decoded}))
"""


def measure(tree: Path, path: Path, what: str) -> dict:
    """One fresh interpreter reading ``path`` with ``tree``'s package."""
    env = dict(os.environ, PYTHONPATH=str(tree))
    out = subprocess.run(  # cwd: not a tree (python -c puts the working directory first)
        [sys.executable, "-c", CHILD, str(path), what, str(ROOT)],
        env=env, check=True, capture_output=True, text=True, cwd=tempfile.gettempdir(),
    ).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=600.0)
    parser.add_argument("--file", type=Path, help="reuse (or create) this trial file")
    parser.add_argument("--baseline-tree", type=Path, help="another checkout to compare against")
    args = parser.parse_args()
    path = args.file or Path(tempfile.mkdtemp(prefix="rss-")) / "long.mcap"
    if not path.exists():
        sys.path.insert(0, str(ROOT / "tests"))
        sys.path.insert(0, str(ROOT))
        from logs_synth import synth_trial

        from iso15066_report.io import write_trial

        start = time.perf_counter()
        trial = synth_trial(duration=args.seconds, contact_time=args.seconds / 3)
        write_trial(trial, path.parent, path.stem, "ros2-mcap")
        print(f"wrote {path} in {time.perf_counter() - start:.0f} s")
    print(f"file: {path.stat().st_size / 1e6:.0f} MB; load: {os.getloadavg()[0]:.2f} (1-min avg), "
          f"{os.cpu_count()} cores")
    trees = [("this tree", ROOT)] + ([("baseline", args.baseline_tree)] if args.baseline_tree else [])
    results: dict[tuple[str, str], dict] = {}
    print(f"{'tree':10s} {'reader':12s} {'time s':>7s} {'CPU s':>6s} {'RSS added MB':>13s} {'decoded MB':>11s} {'ratio':>6s}")
    for what in ("decode_file", "read_trial"):
        # With a baseline: order this, baseline, baseline, this, and each tree's fastest run
        # (the first of two back-to-back runs measured up to 1.3x slower on a shared machine,
        # identical code on both sides): neither tree gains from its place in the order.
        order = trees + trees[::-1] if len(trees) > 1 else trees
        for label, tree in order:
            r = measure(tree, path, what)
            best = results.get((label, what))
            if best is None or r["seconds"] < best["seconds"]:
                results[(label, what)] = r
            print(f"{label:10s} {what:12s} {r['seconds']:7.2f} {r['cpu']:6.2f} {r['added'] / 1e6:13.1f} "
                  f"{r['decoded'] / 1e6:11.1f} {r['added'] / r['decoded']:6.2f}")
    if args.baseline_tree:
        for what in ("decode_file", "read_trial"):
            new, old = results[("this tree", what)], results[("baseline", what)]
            print(f"{what} (fastest of two each): time this/baseline = "
                  f"{new['seconds'] / old['seconds']:.2f}, CPU "
                  f"{new['cpu'] / old['cpu']:.2f} (target <= 1); "
                  f"RSS added this/baseline = {new['added'] / old['added']:.2f}")
    print("target: decode_file RSS added <= 1.5x the decoded arrays")


if __name__ == "__main__":
    main()
