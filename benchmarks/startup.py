"""Start-up cost: the whole ``analyze --format html`` process on a 1-trial campaign.

Run: ``python3 benchmarks/startup.py [--runs 7] [--baseline-tree DIR] [--trial NAME] [--csv]``

The campaign: the sample's ``campaign.toml`` and one of its trials (``sample_logs/``, MCAP,
default ``abdomen_05700rpm_r1``; with ``--csv`` the CSV campaign of the tests,
``tests/csv_campaign``, default ``abdomen_03000rpm_r1``). A trial name the campaign does not
hold is an error (the benchmark would time an empty campaign's usage error otherwise).
Timed: the wall clock of ``python -m iso15066_report.cli analyze DIR -o OUT --format html
--force --quiet`` from fork to exit (imports, analysis, figures, HTML, interpreter shutdown),
median of ``--runs``; and, in separate processes, the import of the analyze command alone
(``-X importtime``, its cumulative line). With ``--baseline-tree`` (e.g. a checkout of the
commit before the start-up work) both are measured for that tree too, runs interleaved so
the machine's load hits both alike, and the ratio is printed. Target: under 2 s on an idle
machine; the load average is printed because on a shared machine every figure is inflated.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
TRIAL = {"mcap": "abdomen_05700rpm_r1", "csv": "abdomen_03000rpm_r1"}


def one_trial_campaign(folder: Path, tree: Path, trial: str, csv: bool) -> Path:
    """``tree``'s sample configuration with one of its trials (and only it in ``[trials]``):
    each tree reads the campaign format of its own time. Exits naming the trial when the
    campaign has no such trial file."""
    sys.path.insert(0, str(REPO / "tests"))
    from campaign_subset import subset_campaign

    source = tree / "tests" / "csv_campaign" if csv else tree / "sample_logs"
    suffix = ".csv" if csv else ".mcap"
    if not (source / f"{trial}{suffix}").is_file():
        held = sorted(p.stem for p in source.glob(f"*{suffix}") if ".force" not in p.name)
        raise SystemExit(f"startup.py: {source} has no trial {trial}{suffix} (it holds "
                         f"{', '.join(held[:6])}, ...): pick one with --trial")
    campaign = subset_campaign(source, folder, [trial])
    if not (campaign / f"{trial}{suffix}").is_file():
        raise SystemExit(f"startup.py: {campaign}: the trial {trial} was not copied")
    return campaign


def wall(tree: Path, args: list[str], cwd: Path) -> float:
    """[s] from start to exit of one process with ``tree``'s package."""
    env = dict(os.environ, PYTHONPATH=str(tree))
    start = time.perf_counter()
    done = subprocess.run([sys.executable, *args], env=env, cwd=cwd, capture_output=True, text=True)
    elapsed = time.perf_counter() - start
    if done.returncode not in (0, 1, 4, 5):
        raise RuntimeError(f"{args} failed ({done.returncode}): {done.stderr}")
    return elapsed


def import_seconds(tree: Path, cwd: Path) -> float:
    """[s] cumulative import time of the analyze command (``-X importtime``)."""
    env = dict(os.environ, PYTHONPATH=str(tree))
    done = subprocess.run([sys.executable, "-X", "importtime", "-c",
                           "import iso15066_report.cli.analyze_run"],
                          env=env, cwd=cwd, capture_output=True, text=True, check=True)
    line = [x for x in done.stderr.splitlines() if x.endswith("iso15066_report.cli.analyze_run")][-1]
    return int(line.split("|")[1]) / 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--baseline-tree", type=Path)
    parser.add_argument("--trial", help="the trial to analyse (default: see the docstring)")
    parser.add_argument("--csv", action="store_true",
                        help="a trial of tests/csv_campaign instead of sample_logs (MCAP)")
    args = parser.parse_args()
    trial = args.trial or TRIAL["csv" if args.csv else "mcap"]
    work = Path(tempfile.mkdtemp(prefix="startup-"))
    try:
        trees = {"this tree": REPO}
        if args.baseline_tree:
            trees["baseline"] = args.baseline_tree.resolve()
        commands = {}
        for k, (name, tree) in enumerate(trees.items()):
            campaign = one_trial_campaign(work / f"campaign-{k}", tree, trial, args.csv)
            commands[name] = ["-m", "iso15066_report.cli", "analyze", str(campaign), "-o",
                              str(work / f"out-{k}"), "--format", "html", "--force", "--quiet"]
            wall(tree, commands[name], work)  # warm-up: numba cache, fonts, page cache
            metrics = json.loads((work / f"out-{k}" / "metrics.json").read_text(encoding="utf-8"))
            analysed = [t["trial_id"] for t in metrics["trials"]]
            if analysed != [trial]:
                raise SystemExit(f"startup.py: {name} analysed {analysed}, not [{trial!r}]")
        times: dict[str, list[float]] = {name: [] for name in trees}
        imports: dict[str, list[float]] = {name: [] for name in trees}
        for _ in range(args.runs):
            for name, tree in trees.items():
                times[name].append(wall(tree, commands[name], work))
                imports[name].append(import_seconds(tree, work))
        load = os.getloadavg()
        print(f"analyze --format html, 1 trial ({trial}), median of {args.runs} processes "
              f"(load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}, {os.cpu_count()} cores)")
        for name in trees:
            print(f"{name:10s} whole process {statistics.median(times[name]):6.2f} s "
                  f"(min {min(times[name]):.2f}), imports {statistics.median(imports[name]):5.2f} s")
        if "baseline" in trees:
            ratio = statistics.median(times["this tree"]) / statistics.median(times["baseline"])
            print(f"whole process this tree / baseline = {ratio:.2f}")
        print("target: whole process under 2 s (idle machine)")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
