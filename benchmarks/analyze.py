"""Time ``iso15066-report analyze`` (HTML and PDF) on the sample campaign and a 4x larger one.

Run from the repository root::

    python3 benchmarks/analyze.py            # add --repeat 3 for the best of three

What it prints, for each campaign and 1 and 2 jobs:
- the whole command as a user runs it (a fresh ``python -m iso15066_report.cli analyze``
  process: imports, analysis, figures, HTML, PDF, files moved into place), wall clock;
- the baseline in the same run: reading and validating every trial file alone
  (``logs.iter_campaign``), the floor under any analysis of those files;
- the in-process split: ``pipeline.analyze`` and the HTML+PDF rendering;
- the ratios: analyze over the baseline, 2 jobs over 1 job, and the 4x campaign over the sample
  (linear growth gives about 4 for the analysis part; the fixed start-up and the per-region
  report pages do not grow with the number of trials).

The 4x campaign is the sample's command with 8 repetitions instead of 2 (120 trials), simulated
into a temporary folder (CSV, like the sample).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SAMPLE = REPO / "sample_logs"
SIMULATE_4X = [
    "simulate", "--regions", "abdomen", "chest", "skull_and_forehead",
    "--speeds", "2000", "3000", "4000", "5000", "6000", "--repetitions", "8",
    "--online-observer", "hosm", "simple", "simple", "--format", "csv", "--seed", "15066",
    "--jobs", "2", "--quiet", "--force",
]


def _cli(args: list[str]) -> float:
    """Wall-clock seconds of one CLI process (its output discarded, failures raised)."""
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    start = time.perf_counter()
    result = subprocess.run([sys.executable, "-m", "iso15066_report.cli", *args], cwd=REPO,
                            env=env, capture_output=True, text=True, check=False)
    elapsed = time.perf_counter() - start
    if result.returncode == 3 or "Traceback" in result.stderr:  # 1, 2, 4, 5: verdicts
        raise RuntimeError(f"{' '.join(args)} failed ({result.returncode}): {result.stderr}")
    return elapsed


def _read_only(folder: Path) -> tuple[float, int]:
    """Seconds to read and validate every trial of ``folder`` in this process, and the count."""
    from iso15066_report.io.campaign.discover import iter_campaign

    start = time.perf_counter()
    count = sum(1 for _ in iter_campaign(folder))
    return time.perf_counter() - start, count


def _in_process(folder: Path, jobs: int, out: Path) -> tuple[float, float]:
    """Seconds of ``pipeline.analyze`` and of the HTML+PDF rendering, in this process."""
    from iso15066_report.assessment.campaign.pipeline import analyze
    from iso15066_report.report.render import render_reports

    start = time.perf_counter()
    analysis = analyze(folder, jobs=jobs)
    middle = time.perf_counter()
    out.mkdir(parents=True, exist_ok=True)
    render_reports(analysis, out, ("html", "pdf"))
    return middle - start, time.perf_counter() - middle


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=1, help="best of N runs (default 1)")
    options = parser.parse_args()
    sys.path.insert(0, str(REPO))

    work = Path(tempfile.mkdtemp(prefix="iso15066-bench-"))
    try:
        big = work / "campaign_4x"
        t_sim = _cli([*SIMULATE_4X[:1], str(big), *SIMULATE_4X[1:]])
        print(f"simulated the 4x campaign (120 trials) in {t_sim:.1f} s")
        _in_process(SAMPLE, 1, work / "warm-up")  # imports, numba cache, fonts: not timed
        campaigns = {"sample (36 trials)": SAMPLE, "4x (120 trials)": big}
        print(f"\n{'campaign':<19} {'jobs':>4} {'CLI total':>10} {'analyze()':>10} "
              f"{'per trial':>10} {'HTML+PDF':>9} {'read only':>10} {'analyze/read':>12}")
        cli: dict[tuple[str, int], float] = {}
        part: dict[tuple[str, int], float] = {}
        for name, folder in campaigns.items():
            read, n = min(_read_only(folder) for _ in range(options.repeat))
            for jobs in (1, 2):
                out = work / f"out_{n}_{jobs}"
                args = ["analyze", str(folder), "-o", str(out), "--force", "--quiet",
                        "--jobs", str(jobs)]
                cli[(name, jobs)] = min(_cli(args) for _ in range(options.repeat))
                runs = [_in_process(folder, jobs, work / f"in_{n}_{jobs}_{k}")
                        for k in range(options.repeat)]
                t_analyze = min(r[0] for r in runs)
                t_render = min(r[1] for r in runs)
                part[(name, jobs)] = t_analyze
                print(f"{name:<19} {jobs:>4} {cli[(name, jobs)]:>8.1f} s {t_analyze:>8.2f} s "
                      f"{t_analyze / n * 1000:>7.0f} ms {t_render:>7.1f} s {read:>8.2f} s "
                      f"{t_analyze / read:>12.1f}")
        print("")
        names = list(campaigns)
        for name in names:
            print(f"{name}: analyze() 2 jobs / 1 job = "
                  f"{part[(name, 2)] / part[(name, 1)]:.2f}; CLI total "
                  f"{cli[(name, 2)] / cli[(name, 1)]:.2f}")
        for jobs in (1, 2):
            print(f"jobs {jobs}: analyze() 4x / sample = "
                  f"{part[(names[1], jobs)] / part[(names[0], jobs)]:.2f} (4.00 = linear); "
                  f"CLI total {cli[(names[1], jobs)] / cli[(names[0], jobs)]:.2f} "
                  "(start-up and per-region pages do not grow with trials)")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
