"""Libraries instead of tricks (issue 24, point 3): this tree against a baseline commit, one run.

Run: ``python3 benchmarks/library_tricks.py [--baseline REV] [--runs 5] [--skip-sample]``

The baseline is a ``git worktree`` of ``REV`` (default ``cf189de``, main before issue 24's
library changes: scipy.signal re-implemented, kernels as plain Python under 200,000 samples,
chunked numerics, malloc_trim, figures drawn in a forked child, jinja2's bytecode cache in /tmp,
``os._exit``), made in a temporary folder and removed after; each tree's package is used
through ``PYTHONPATH``. Timed, in fresh processes, runs interleaved (this, baseline, baseline,
this, ...) so that the load of a shared machine hits both trees alike:

- the sample's analysis: ``python -m iso15066_report.cli analyze sample_logs -o OUT --format
  html --force --quiet`` (36 trials), wall clock from start to exit and the child's CPU time
  (user + system, ``getrusage``);
- a one-trial campaign's start-up: the same command on the sample's configuration with one of
  its trials (``abdomen_05700rpm_r1``).

Each tree runs each command once before the timed runs (numba's on-disk cache, the page
cache). Printed: the median and the fastest of each, and this tree / baseline of the medians.
Issue 24's bounds: at most 1.1x (sample) and 1.5x (one trial).

Then what each removed trick cost, in this tree, median of the same number of fresh processes:
the one-trial command ended by ``os._exit`` right after ``main`` against the normal shutdown
(the console script's, after ``gc.freeze``), and that shutdown without the freeze;
``import scipy.signal``; ``import numba`` plus the first call of the compiled HOSM step (from
numba's on-disk cache); compiling the report's templates (what jinja2's bytecode cache saved).
Last, what the console script's collector thresholds (``cli.GC_THRESHOLDS``) save on each
command, against the same run with Python's defaults.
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
TRIAL = "abdomen_05700rpm_r1"
BASELINE = "cf189de"


def timed(tree: Path, args: list[str], cwd: Path) -> tuple[float, float]:
    """([s] wall, [s] CPU) of one process running ``python args`` with ``tree``'s package."""
    env = dict(os.environ, PYTHONPATH=str(tree))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run([sys.executable, *args], env=env, cwd=cwd, capture_output=True,
                          text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode not in (0, 1, 4, 5):  # a verdict, not an error
        raise SystemExit(f"library_tricks.py: {args} with {tree} failed ({done.returncode}): "
                         f"{done.stderr.strip()[-2000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def baseline_tree(rev: str, folder: Path) -> Path:
    """A detached ``git worktree`` of ``rev`` in ``folder``."""
    subprocess.run(["git", "-C", str(REPO), "worktree", "add", "--detach", str(folder), rev],
                   check=True, capture_output=True, text=True)
    return folder


def one_trial(tree: Path, folder: Path) -> Path:
    """``tree``'s sample configuration with one trial (``tree``'s own campaign format)."""
    sys.path.insert(0, str(REPO / "tests"))
    from campaign_subset import subset_campaign

    return subset_campaign(tree / "sample_logs", folder, [TRIAL])


TRICKS = {
    "import scipy.signal": "import scipy.signal",
    "import numba, first compiled HOSM step (cached)": (
        "import numpy as np\n"
        "from iso15066_report.core.actuator.model import ActuatorParams\n"
        "from iso15066_report.core.observers import run_hosm\n"
        "run_hosm(np.zeros(10), np.zeros(10), 1e-3, ActuatorParams())"),
    "compiling the report's templates": (
        "from iso15066_report.report.render import report_environment\n"
        "report_environment().get_template('report.html.j2')"),
}


def default_thresholds(command: list[str]) -> list[str]:
    """``command`` (``-m iso15066_report.cli ...``) run by the console script with Python's
    default collector thresholds instead of ``cli.GC_THRESHOLDS``."""
    return ["-c", "import sys\nimport iso15066_report.cli as cli\n"
            "cli.GC_THRESHOLDS = (700, 10, 10)\n"
            f"sys.argv = ['iso15066-report', *{command[2:]!r}]\ncli.run()"]


def thresholds(commands: dict[str, list[str]], runs: int, cwd: Path) -> None:
    """Print what the console script's collector thresholds save, per command (interleaved
    runs, this tree)."""
    print(f"what the console script's collector thresholds (cli.GC_THRESHOLDS) save "
          f"(median of {runs} processes, wall / CPU):")
    for case, command in commands.items():
        normal, default = [], []
        for _ in range(runs):
            normal.append(timed(REPO, command, cwd))
            default.append(timed(REPO, default_thresholds(command), cwd))
        print(f"  {case}: "
              f"{statistics.median(w for w, _ in default) - statistics.median(w for w, _ in normal):+.2f} s"
              f" / {statistics.median(c for _, c in default) - statistics.median(c for _, c in normal):+.2f} s"
              f" ({statistics.median(w for w, _ in default):.2f} s with Python's defaults)")


def tricks(one_trial: list[str], runs: int, cwd: Path) -> None:
    """Print the cost of each removed trick in this tree (see the module docstring)."""
    # both variants set the console script's collector thresholds, as cli.run does
    same_gc = ("import gc\nfrom iso15066_report.cli import GC_THRESHOLDS\n"
               "gc.set_threshold(*GC_THRESHOLDS)\n")
    exit_now = ["-c", same_gc + "import os, sys\nfrom iso15066_report.cli import main\n"
                f"code = main({one_trial[2:]!r})\nsys.stdout.flush()\nos._exit(code)"]
    print(f"what each removed trick cost (this tree, median of {runs} processes, wall / CPU):")
    normal = [timed(REPO, one_trial, cwd) for _ in range(runs)]
    skipped = [timed(REPO, exit_now, cwd) for _ in range(runs)]
    print(f"  interpreter shutdown after the one-trial command (os._exit saved): "
          f"{statistics.median(w for w, _ in normal) - statistics.median(w for w, _ in skipped):+.2f} s"
          f" / {statistics.median(c for _, c in normal) - statistics.median(c for _, c in skipped):+.2f} s")
    # the console script freezes the heap out of the collector before the normal shutdown
    # (cli.run); without that the last collections traverse it
    unfrozen = ["-c", same_gc + "import sys\nfrom iso15066_report.cli import main\n"
                f"code = main({one_trial[2:]!r})\nsys.stdout.flush()\nsys.exit(code)"]
    plain = [timed(REPO, unfrozen, cwd) for _ in range(runs)]
    print(f"  the same shutdown without gc.freeze (what the freeze saves): "
          f"{statistics.median(w for w, _ in plain) - statistics.median(w for w, _ in normal):+.2f} s"
          f" / {statistics.median(c for _, c in plain) - statistics.median(c for _, c in normal):+.2f} s")
    bare = [timed(REPO, ["-c", "import numpy"], cwd) for _ in range(runs)]
    for name, code in TRICKS.items():
        with_it = [timed(REPO, ["-c", "import numpy\n" + code], cwd) for _ in range(runs)]
        print(f"  {name}: "
              f"{statistics.median(w for w, _ in with_it) - statistics.median(w for w, _ in bare):+.2f} s"
              f" / {statistics.median(c for _, c in with_it) - statistics.median(c for _, c in bare):+.2f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default=BASELINE, help=f"git revision (default {BASELINE})")
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--skip-sample", action="store_true", help="the one-trial campaign only")
    parser.add_argument("--skip-tricks", action="store_true", help="no cost of each trick")
    args = parser.parse_args()
    work = Path(tempfile.mkdtemp(prefix="library-tricks-"))
    base = work / "baseline"
    try:
        trees = {"this tree": REPO, "baseline": baseline_tree(args.baseline, base)}
        commands: dict[str, dict[str, list[str]]] = {"one trial": {}, "sample": {}}
        for k, (name, tree) in enumerate(trees.items()):
            out = ["--format", "html", "--force", "--quiet"]
            commands["one trial"][name] = [
                "-m", "iso15066_report.cli", "analyze", str(one_trial(tree, work / f"one-{k}")),
                "-o", str(work / f"out-one-{k}"), *out]
            commands["sample"][name] = [
                "-m", "iso15066_report.cli", "analyze", str(tree / "sample_logs"),
                "-o", str(work / f"out-sample-{k}"), *out]
        cases = ["one trial"] + ([] if args.skip_sample else ["sample"])
        for case in cases:  # warm-up: numba's cache, fonts, the page cache
            for name, tree in trees.items():
                timed(tree, commands[case][name], work)
        figures: dict[str, dict[str, list[tuple[float, float]]]] = {
            case: {name: [] for name in trees} for case in cases}
        for run in range(args.runs):
            order = list(trees) if run % 2 == 0 else list(reversed(trees))
            for case in cases:
                for name in order:
                    figures[case][name].append(timed(trees[name], commands[case][name], work))
        load = os.getloadavg()
        print(f"baseline {args.baseline}; median (fastest) of {args.runs} processes each; "
              f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}, {os.cpu_count()} cores")
        bounds = {"one trial": 1.5, "sample": 1.1}
        for case in cases:
            print(f"{case}: analyze --format html"
                  + (f" ({TRIAL})" if case == "one trial" else " (sample_logs, 36 trials)"))
            medians = {}
            for name in trees:
                walls = [w for w, _ in figures[case][name]]
                cpus = [c for _, c in figures[case][name]]
                medians[name] = (statistics.median(walls), statistics.median(cpus))
                print(f"  {name:10s} wall {medians[name][0]:6.2f} s (fastest {min(walls):.2f}), "
                      f"CPU {medians[name][1]:6.2f} s (least {min(cpus):.2f})")
            wall_ratio = medians["this tree"][0] / medians["baseline"][0]
            cpu_ratio = medians["this tree"][1] / medians["baseline"][1]
            print(f"  this tree / baseline: wall {wall_ratio:.2f}x, CPU {cpu_ratio:.2f}x "
                  f"(bound {bounds[case]}x)")
        if not args.skip_tricks:
            tricks(commands["one trial"]["this tree"], args.runs, work)
            thresholds({case: commands[case]["this tree"] for case in cases}, args.runs, work)
    finally:
        if base.exists():
            subprocess.run(["git", "-C", str(REPO), "worktree", "remove", "--force", str(base)],
                           capture_output=True)
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
