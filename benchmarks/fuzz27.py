"""The issue 27 part of benchmarks/fuzz.py: clean baselines, then every family's variants, each
in a capped child process (:mod:`fuzz_run`), with the counts per family."""

from __future__ import annotations

import collections
import os
import random
import shutil
import sys
import tempfile
import time
from pathlib import Path

from fuzz_families import FAMILIES, SAMPLE, Variant, build_bases
from fuzz_run import Running, judge

OUTCOMES = ("ok", "silent PASS", "exit 3", "over limits", "wrong answer", "leak", "fuzz error")
#: Share of the variants per family (1 when not listed): the fleet families analyse and
#: render a campaign twice (4 s CPU a variant against 0.1-1 s), so fewer of them.
WEIGHTS = {"p10_fleet_hash": 0.3, "p18_fleet_csv": 0.3}
#: What each clean base must give (exit code): the false-alarm check.
CLEAN = {"pass": 0, "fail": 1, "chest": 0, "csv": 0, "sample_logs": 0}


def _run_all(variants, args, on_result) -> None:
    """Run ``variants`` (an iterator) ``args.jobs`` at a time; ``on_result(variant, result)``."""
    cap = int(args.memory_gb * 2**30)
    running: list[Running] = []
    pending = iter(variants)
    exhausted = False
    while running or not exhausted:
        while not exhausted and len(running) < args.jobs:
            spec = next(pending, None)
            if spec is None:
                exhausted = True
                break
            running.append(Running(*spec))
        time.sleep(0.02)
        for job in list(running):
            result = job.poll(args.seconds, cap, args.hang_seconds)
            if result is not None:
                running.remove(job)
                on_result(Variant(job.family, job.folder, (), result.get("expect", ""),
                                  result.get("note", "")), result)


def _clean_runs(bases: dict[str, Path], args) -> int:
    variants = [("clean", folder, (lambda folder=folder, name=name: Variant(
        "clean", folder, ("analyze",), f"same:{CLEAN[name]}", name)))
        for name, folder in {**bases, "sample_logs": SAMPLE}.items()]
    alarms = 0

    def seen(variant: Variant, result: dict) -> None:
        nonlocal alarms
        name = variant.note
        bad = (result.get("code") != CLEAN[name] or result.get("rejected")
               or (CLEAN[name] == 0 and result.get("flagged")))
        alarms += bool(bad)
        print(f"clean {name:<12} exit {result.get('code')} ({result.get('verdict')}), "
              f"{len(result.get('trials', ()))} trials, rejected {len(result.get('rejected', ()))}"
              f", flagged {len(result.get('flagged', ()))}, {result['seconds']:.1f} s "
              f"({result['cpu']:.1f} s CPU), "
              f"{result['peak_rss'] / 2**20:.0f} MB{'  FALSE ALARM' if bad else ''}")

    _run_all(iter(variants), args, seen)
    return alarms


def _warm_up(bases: dict[str, Path]) -> None:
    """One analysis of the whole sample and of the CSV base in this process before any fork:
    the children inherit the imported modules and the kernels numba compiled (else every
    child pays the imports and numba's first call, seconds, instead of its analysis)."""
    from iso15066_report.assessment.campaign.pipeline import analyze
    from iso15066_report.cli import main  # noqa: F401 - imported once, for every child

    start = time.process_time()
    analyze(SAMPLE)
    analyze(bases["csv"])
    print(f"warm-up (imports, numba) {time.process_time() - start:.1f} s CPU")


def run_issue27(args) -> int:
    """The issue 27 run; 1 when anything but ``ok`` was seen (or a false alarm), else 0."""
    root = Path(tempfile.mkdtemp(prefix="iso15066-fuzz27-"))
    try:
        bases = build_bases(root / "bases")
        _warm_up(bases)
        alarms = _clean_runs(bases, args)
        sys.stdout.flush()
        names = [n for n in FAMILIES if args.families is None or n in args.families]
        weights = {n: WEIGHTS.get(n, 1.0) for n in names}
        per_family = {n: max(1, round(args.issue27 * w / sum(weights.values())))
                      for n, w in weights.items()}
        counts: dict[str, collections.Counter[str]] = {n: collections.Counter() for n in names}
        notes: dict[str, collections.Counter[str]] = {n: collections.Counter() for n in names}
        peaks: dict[str, float] = collections.defaultdict(float)
        cpu: dict[str, float] = collections.defaultdict(float)
        slowest: dict[str, float] = collections.defaultdict(float)
        most_cpu: dict[str, float] = collections.defaultdict(float)
        work = root / "variants"
        work.mkdir()
        start = time.perf_counter()

        def variants():
            for k in range(max(per_family.values())):
                if time.perf_counter() - start > 60 * args.max_minutes:
                    print(f"... --max-minutes {args.max_minutes:g} reached: no new variants",
                          flush=True)
                    return
                for name in (n for n in names if k < per_family[n]):
                    folder = work / f"{name}-{k}"
                    rng = random.Random(f"{args.seed}/{name}/{k}")
                    yield name, folder, (lambda name=name, rng=rng, folder=folder:
                                         FAMILIES[name](rng, bases, folder))

        def seen(variant: Variant, result: dict) -> None:
            outcome = judge(variant, result, CLEAN)
            counts[variant.family][outcome] += 1
            done = sum(sum(c.values()) for c in counts.values())
            if done % 100 == 0:
                so_far = sum((c for c in counts.values()), collections.Counter())
                print(f"... {done} variants, {time.perf_counter() - start:.0f} s: "
                      + ", ".join(f"{k} {v}" for k, v in sorted(so_far.items())), flush=True)
            if outcome != "ok":
                detail = (result.get("over") or result.get("build_error") or result.get("error")
                          or f"exit {result['code']}")
                notes[variant.family][f"{outcome}: {variant.note} -> {detail}"[:160]] += 1
                print(f"  {variant.family} {variant.folder.name}: {outcome}: {variant.note} -> "
                      f"{detail}"[:200], flush=True)
            peaks[variant.family] = max(peaks[variant.family], result["peak_rss"])
            slowest[variant.family] = max(slowest[variant.family], result["seconds"])
            most_cpu[variant.family] = max(most_cpu[variant.family], result["cpu"])
            cpu[variant.family] += result["cpu"]
            name = variant.folder.name  # the folder and its own siblings only (not -10 of -1)
            for path in [variant.folder, *variant.folder.parent.glob(f"{name}-*"),
                         *variant.folder.parent.glob(f"{name}.*")]:
                if not path.exists() and not path.is_symlink():
                    continue
                if path.is_dir() and not path.is_symlink():
                    shutil.rmtree(path, ignore_errors=True)
                else:
                    path.unlink(missing_ok=True)

        _run_all(variants(), args, seen)
        elapsed = time.perf_counter() - start
        print(f"\n{'family':<24} {'runs':>5} " + " ".join(f"{o:>12}" for o in OUTCOMES)
              + f" {'peak MB':>8} {'max s':>6} {'max CPU':>7} {'CPU s':>6}")
        totals: collections.Counter[str] = collections.Counter()
        for name in names:
            c = counts[name]
            totals.update(c)
            print(f"{name:<24} {sum(c.values()):>5} " + " ".join(f"{c[o]:>12}" for o in OUTCOMES)
                  + f" {peaks[name] / 2**20:>8.0f} {slowest[name]:>6.1f} {most_cpu[name]:>7.1f} "
                  f"{cpu[name] / max(1, sum(c.values())):>6.2f}")
        print(f"{'all':<24} {sum(totals.values()):>5} "
              + " ".join(f"{totals[o]:>12}" for o in OUTCOMES))
        print(f"{sum(totals.values())} variants in {elapsed:.0f} s; false alarms on the clean "
              f"bases and sample: {alarms}")
        for name in names:
            for text, n in notes[name].most_common(6):
                print(f"  {name}: {n} x {text}")
        bad = sum(v for k, v in totals.items() if k != "ok")
        return 1 if bad or alarms else 0
    finally:
        shutil.rmtree(root, ignore_errors=True)
