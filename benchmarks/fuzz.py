"""Fuzz run (issue 14): thousands of mutated trials and campaign.toml files, with counts.

Run: ``python3 benchmarks/fuzz.py [--seeds 400] [--toml 2000]``

Every mutation of ``tests/campaign_fuzz.py`` (cut rows, wrong force units, tare offsets, clipped
tops, wrong commanded speeds, slow devices, another trial's force file) is applied ``seeds``
times to the clean abdomen trials of ``sample_logs``; each variant is read and analysed as the
campaign runner does. Printed per mutation: variants, caught (rejected or a trial verdict other
than PASS), answered exactly as expected (the named flag or a rejection), silent PASSes (must be
0), and the flag kinds seen. The baseline of the same run is the clean trials themselves: all
of them must still PASS without a flag (false alarms of the plausibility checks). Then
``toml`` mutated campaign.toml files: clean errors against accepted values, and any other
exception (must be 0).

Then (``--issue27 N``, default 2000) the families of issue 27 (``benchmarks/fuzz_families.py``,
one per numbered point), about N variants spread evenly over them, each in its own forked
process under a CPU-time and memory cap (``--seconds 120``, a wall-time hang cap ``--hang-seconds 600``, ``--memory-gb 2``; ``--jobs 2`` at a
time): printed per family are the variants, the answers as expected, silent PASSes, exit 3,
runs over a cap, other wrong answers and file content echoed; first the clean bases and the
whole sample (false alarms: must all give their own verdict without a flag). ``--seeds 0
--toml 0`` runs the issue 27 families alone.
"""

from __future__ import annotations

import argparse
import collections
import os
import random
import shutil
import sys
import tempfile
import time
from pathlib import Path

# One thread per process: the issue 27 part forks children of this process (a BLAS thread
# pool does not survive a fork), and two runs share the machine's cores anyway.
for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_name, "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT))

from campaign_fuzz import (  # noqa: E402
    BASE_TRIALS,
    MUTATIONS,
    copy_trial,
    outcome,
    sample_config,
    toml_variant,
    variant,
)

from iso15066_report.errors import CampaignConfigError  # noqa: E402
from iso15066_report.io import load_campaign_config  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=400, help="variants per mutation")
    parser.add_argument("--toml", type=int, default=2000, help="mutated campaign.toml files")
    parser.add_argument("--issue27", type=int, default=2000, metavar="N",
                        help="variants of the issue 27 families in all (0: none)")
    parser.add_argument("--families", nargs="+", default=None, help="only these families")
    parser.add_argument("--jobs", type=int, default=2, help="variants run at a time")
    parser.add_argument("--seconds", type=float, default=120.0,
                        help="CPU-time cap per run [s] (its child processes included)")
    parser.add_argument("--hang-seconds", type=float, default=600.0,
                        help="wall-time cap per run [s]: a run waiting without using the CPU")
    parser.add_argument("--memory-gb", type=float, default=2.0, help="RSS cap per run [GB]")
    parser.add_argument("--seed", type=int, default=27, help="seed of the issue 27 variants")
    parser.add_argument("--max-minutes", type=float, default=float("inf"),
                        help="no new issue 27 variants after this many minutes")
    args = parser.parse_args()
    if args.seeds == 0 and args.toml == 0:
        from fuzz27 import run_issue27

        return run_issue27(args)
    root = Path(tempfile.mkdtemp(prefix="iso15066-fuzz-"))
    silent = 0
    try:
        config = sample_config()
        clean_flags = 0
        for name in BASE_TRIALS:
            folder = root / f"clean-{name}"
            folder.mkdir()
            copy_trial(folder, name, config)
            result = outcome(folder, name)
            clean_flags += result.rejected or result.verdict != "PASS" or bool(result.flags)
        print(f"baseline: {len(BASE_TRIALS)} clean trials, {len(BASE_TRIALS) - clean_flags} "
              f"PASS without a flag, {clean_flags} false alarms")
        print(f"{'mutation':<20} {'variants':>8} {'caught':>7} {'exact':>6} {'silent':>6}  "
              "answers")
        total = 0
        start = time.perf_counter()
        for kind in sorted(MUTATIONS):
            counts: collections.Counter[str] = collections.Counter()
            answers: collections.Counter[str] = collections.Counter()
            for seed in range(args.seeds):
                folder, name, expected = variant(kind, seed, root)
                result = outcome(folder, name)
                counts["caught"] += result.caught
                counts["exact"] += result.as_expected(expected)
                counts["silent"] += result.silent_pass
                if result.rejected:
                    answers["rejected"] += 1
                else:
                    answers[result.verdict] += 1
                    answers.update(result.flags)
                shutil.rmtree(folder)
            total += args.seeds
            silent += counts["silent"]
            shown = ", ".join(f"{k} {v}" for k, v in sorted(answers.items()))
            print(f"{kind:<20} {args.seeds:>8} {counts['caught']:>7} {counts['exact']:>6} "
                  f"{counts['silent']:>6}  {shown}")
        elapsed = time.perf_counter() - start
        print(f"trial variants: {total} in {elapsed:.1f} s ({1e3 * elapsed / total:.1f} ms each), "
              f"silent PASS: {silent}")

        rng = random.Random(15066)
        path = root / "campaign.toml"
        tally: collections.Counter[str] = collections.Counter()
        for _ in range(args.toml):
            text, _section, _key, _value = toml_variant(rng)
            path.write_text(text, encoding="utf-8")
            try:
                load_campaign_config(path)
                tally["accepted"] += 1
            except CampaignConfigError as error:
                tally["clean error" if "\n" not in str(error) else "multi-line error"] += 1
            except Exception as error:  # noqa: BLE001 - counted: must be none
                tally[f"crash {type(error).__name__}"] += 1
        print("campaign.toml variants: " + ", ".join(f"{k} {v}" for k, v in sorted(tally.items())))
        crashes = sum(v for k, v in tally.items() if k.startswith("crash") or k.startswith("multi"))
    finally:
        shutil.rmtree(root, ignore_errors=True)
    failed27 = 0
    if args.issue27:
        from fuzz27 import run_issue27

        failed27 = run_issue27(args)
    return 1 if silent or crashes or clean_flags or failed27 else 0


if __name__ == "__main__":
    sys.exit(main())
