"""Cost of one campaign evaluation in ``iso15066-report tune``, against the kernels alone.

Run: ``python3 benchmarks/tune.py [LOGDIR]`` (default ``sample_logs``).

One campaign evaluation is one gain set scored on every trial: the HOSM kernel over the whole
trial, then the report's metrics on its transient impacts
(:func:`iso15066_report.assessment.tune.tune_scoring.score_trial`:
baseline, moving average, peaks, half-width, Eq. 25, the chattering RMS). The baseline in the
same run is the HOSM kernel alone over the same trials (what the metrics cost on top of it).
Best of 5 wall-clock repeats after a warm-up (numba compile and cache load excluded). The
search itself runs ``TuneResult.campaign_evaluations`` of these (about 320 on the sample).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run from a checkout

from iso15066_report.assessment.record import AnalysisSettings  # noqa: E402
from iso15066_report.io import CAMPAIGN_FILE, load_campaign_config, read_trial  # noqa: E402
from iso15066_report.io.campaign.discover import discover_trial_files  # noqa: E402
from iso15066_report.core.observers.estimators import run_observer  # noqa: E402
from iso15066_report.assessment.tune.tune_scoring import prepare, score_trial  # noqa: E402


def _best(fn, repeats: int = 5) -> float:
    fn()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    folder = Path(sys.argv[1] if len(sys.argv) > 1 else "sample_logs")
    config = load_campaign_config(folder / CAMPAIGN_FILE)
    trials = [read_trial(p, config) for p in discover_trial_files(folder)]
    settings = AnalysisSettings()
    prepared = [p for p in (prepare(t, settings) for t in trials) if p is not None]
    params = config.observer
    samples = sum(p.t.size for p in prepared)

    def kernels() -> None:
        for p in prepared:
            run_observer("hosm", p.trial.motor_position, p.trial.motor_torque, p.dt,
                         p.trial.actuator, params)

    def evaluation() -> None:
        for p in prepared:
            score_trial(p, "hosm", params, settings)

    kernel_s = _best(kernels)
    evaluation_s = _best(evaluation)
    print(f"{len(prepared)} trials, {samples} control samples, "
          f"{sum(len(p.transient) for p in prepared)} transient impacts")
    print(f"HOSM kernels alone:          {1000 * kernel_s:8.2f} ms per campaign "
          f"({samples / kernel_s / 1e6:.1f} M samples/s)")
    print(f"campaign evaluation (tune):  {1000 * evaluation_s:8.2f} ms per campaign")
    print(f"ratio evaluation / kernels:  {evaluation_s / kernel_s:8.1f}")


if __name__ == "__main__":
    main()
