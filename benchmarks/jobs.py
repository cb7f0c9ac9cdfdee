"""``--jobs 2`` against ``--jobs 1`` on the analysis part of a 480-trial campaign.

Run: ``python3 benchmarks/jobs.py [--folder DIR] [--repetitions 32] [--repeat 7]``

The campaign is the sample's simulate command with ``--repetitions 32`` (3 regions x 5 speeds
x 32 = 480 trials, CSV like the sample), simulated into ``--folder`` (kept, so a rerun reuses
it) or a temporary folder. Timed in this process, best of ``--repeat`` (the runs of 1 and 2
jobs interleaved): ``pipeline.analyze`` with 1 and 2 jobs (reading, validating and analysing
every trial, then the per-region aggregation: the analysis part, no rendering), after one
untimed warm-up (numba cache, imports).
Prints both (best of each), the speedup, whether the two results are equal
(``to_json``), the CPU time of this process and of the worker (``jobs=2`` is this process and
one worker), and the machine's load average: on a shared machine the speedup is depressed by
whatever else runs.

The speedup is judged on the median of the rounds' ratios (target >= 1.7 on 2 idle cores):
a round runs 1 and 2 jobs back to back, so both meet the same machine, while the speed of this
virtual machine drifts by 10-20 % between rounds (the best of each, also printed, may pair a
fast round of one with a slow round of the other).

The machine's own ceiling, measured in the same run, interleaved with the runs above: the
speedup of a plain CPU-bound loop (pure-Python float arithmetic, no I/O, no shared data), the
same work in one process twice against two processes at once. On 2 idle cores it is near 2;
on a virtual machine whose cores share a physical one, or under load, it is lower, and no
``--jobs`` can beat it. The efficiency printed is the campaign's speedup over that ceiling.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def simulate(folder: Path, repetitions: int) -> None:
    """The sample's campaign with ``repetitions`` repetitions per speed and region."""
    args = ["simulate", str(folder), "--regions", "abdomen", "chest", "skull_and_forehead",
            "--speeds", "2000", "3000", "4000", "5000", "6000", "--repetitions", str(repetitions),
            "--online-observer", "hosm", "simple", "simple", "--format", "csv", "--seed", "15066",
            "--observer-hosm-gain", "400", "--jobs", "2", "--quiet", "--force"]
    env = dict(os.environ, PYTHONPATH=str(REPO))
    subprocess.run([sys.executable, "-m", "iso15066_report.cli", *args], env=env, check=True)


def _spin(n: int = 8_000_000) -> float:
    """A plain CPU-bound loop (about 0.5 s, so that starting a process is a small part of it):
    the ceiling's unit of work."""
    total = 0.0
    for i in range(n):
        total += i * 0.5
    return total


def machine_ceiling() -> float:
    """The speedup of two :func:`_spin` at once in two processes over two in one process."""
    import multiprocessing as mp

    start = time.perf_counter()
    _spin()
    _spin()
    serial = time.perf_counter() - start
    start = time.perf_counter()
    processes = [mp.Process(target=_spin) for _ in range(2)]
    for process in processes:
        process.start()
    for process in processes:
        process.join()
    return serial / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--folder", type=Path)
    parser.add_argument("--repetitions", type=int, default=32)
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    sys.path.insert(0, str(REPO))
    from iso15066_report.assessment.campaign.pipeline import analyze

    temporary = args.folder is None
    folder = args.folder or Path(tempfile.mkdtemp(prefix="jobs-bench-")) / "campaign"
    try:
        if not (folder / "campaign.toml").exists():
            start = time.perf_counter()
            simulate(folder, args.repetitions)
            print(f"simulated {folder} in {time.perf_counter() - start:.0f} s")
        analyze(folder, jobs=1)  # warm-up: imports, numba cache, page cache
        runs: dict[int, list[tuple[float, float, float]]] = {1: [], 2: []}
        results = {}
        ceilings = []
        for _ in range(args.repeat):  # interleaved: the machine's load hits both alike
            ceilings.append(machine_ceiling())
            for jobs in (1, 2):
                start, cpu = time.perf_counter(), time.process_time()
                children = resource.getrusage(resource.RUSAGE_CHILDREN)
                results[jobs] = analyze(folder, jobs=jobs)
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                runs[jobs].append((time.perf_counter() - start, time.process_time() - cpu,
                                   after.ru_utime + after.ru_stime
                                   - children.ru_utime - children.ru_stime))
        times = {jobs: min(r[0] for r in runs[jobs]) for jobs in runs}
        n = len(results[1].trials) + len(results[1].rejected)
        load = os.getloadavg()
        for jobs in (1, 2):
            best = min(runs[jobs])
            print(f"analyze(jobs={jobs}) on {n} trials: {times[jobs]:.2f} s "
                  f"({times[jobs] / n * 1000:.1f} ms per trial), best of {args.repeat}; CPU of "
                  f"this process {best[1]:.2f} s, of the worker {best[2]:.2f} s")
        speedup = times[1] / times[2]
        paired = sorted(a[0] / b[0] for a, b in zip(runs[1], runs[2]))
        ceiling = statistics.median(ceilings)
        print(f"speedup 2 jobs / 1 job: median of the paired rounds "
              f"{statistics.median(paired):.2f}x (target >= 1.7 on 2 idle cores), rounds "
              f"{', '.join(f'{a[0] / b[0]:.2f}' for a, b in zip(runs[1], runs[2]))}; "
              f"best of each: {speedup:.2f}x")
        print(f"machine ceiling (plain CPU loop, 2 processes / 1): median {ceiling:.2f}x, rounds "
              f"{', '.join(f'{c:.2f}' for c in ceilings)}; efficiency (median speedup / median "
              f"ceiling) {statistics.median(paired) / ceiling:.0%}")
        print(f"results equal: {results[1].to_json() == results[2].to_json()}")
        print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on {os.cpu_count()} cores")
    finally:
        if temporary:
            shutil.rmtree(folder.parent, ignore_errors=True)


if __name__ == "__main__":
    main()
