"""Offline tuning of the observer gains against the measured contact force, judged on held-out
trials (``iso15066-report tune LOGDIR``).

What is searched (one campaign-wide ``[observer]`` section, as campaign.toml has):

- HOSM DOB: N of Eq. 19 on a log grid, a common scaling ``s`` of alpha_1..3 (Table 2's 1.1,
  1.5, 2 times s) and the Luenberger gains l1 = l2 = l (Table 2 has them equal). A grid: the
  objective is not smooth in these (the peak is an argmax, Eq. 19 a sign function).
- Simple DOB: the low-pass cutoff f_c, by :func:`scipy.optimize.minimize_scalar` (bounded, on
  log f_c): the first-order lag makes the objective smooth in it.

Objective (what the report measures, :mod:`iso15066_report.analysis.observer_metrics`): over the
transient impacts, mean |nu| of the smoothed peaks plus mean |peak-time lag| / measured
half-width (a lag of a tenth of the impact's width costs as much as 10 % of amplitude).

Constraints:

- chattering: the RMS of the raw estimate over the approach before the first contact, where
  tau_d = 0 [N m] (sliding-mode chattering, quantisation noise and model error alike), averaged
  over the trials, at most :data:`CHATTER_LIMIT` times the smallest transient peak of those
  trials: an impact must stand out of what the estimate shows when nothing touches;
- Levant's bound (:mod:`iso15066_report.observers.estimators`, "Choice of N"):
  N >= max |d tau_d/dt| / J_hat over the training impacts. Where the chattering limit
  excludes the N an impact needs (a stiff region at high speed), that impact is *beyond
  reach*: the bound is enforced on all the others and the violations are counted and
  reported, never hidden.

Held out: k-fold by trial (trials of each body region dealt round-robin to the folds in a
seeded order). Gains are chosen on k - 1 folds and judged on the remaining one; the held-out
figures pool every fold's held-out impacts. The tuned gains are then chosen on all trials
(their in-sample figures are not the estimate of their accuracy; the held-out ones are).

Never worse: an observer's tuned gains are recommended only where they beat the configured
ones held out by more than the fold-to-fold spread (:mod:`.tune_decision`).
Each trial is run once per candidate gain set and the metrics cached, so the folds only
regroup numbers (the count of runs and the time are reported).

The scoring of one gain set on one trial is :mod:`.tune_scoring`; this module searches.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from ..errors import CampaignConfigError, ReportError
from ..logs import CAMPAIGN_FILE, CampaignConfig, load_campaign_config, read_trial
from ..logs.discover import discover_trial_files
from ..logs.trial import Trial
from ..observers.estimators import ObserverParams
from ..record import AnalysisSettings
from .tune_decision import Decision, decide
from .tune_scoring import CHATTER_LIMIT, Figures, _Prepared, _Score, _figures, _score, prepare


#: Default folds of the cross-validation by trial.
FOLDS = 5


@dataclass(frozen=True)
class TuneGrid:
    """The candidate gains.

    Attributes
    ----------
    hosm_gains : tuple of float
        [rad/s^3] N of Eq. 19.
    alpha_scales : tuple of float
        [-] s: alpha_1..3 = s x (1.1, 1.5, 2).
    luenberger : tuple of float
        [1/s] l1 = l2 = l.
    cutoff_bounds : tuple of float
        [Hz] search interval of the simple DOB's f_c.
    cutoffs : tuple of float
        [Hz] f_c values for the figure.
    """

    hosm_gains: tuple[float, ...] = (25.0, 50.0, 100.0, 200.0, 300.0, 400.0, 600.0, 800.0,
                                     1200.0, 1600.0, 2400.0, 3200.0, 4800.0, 6400.0, 9600.0)
    alpha_scales: tuple[float, ...] = (0.8, 1.0, 1.25, 1.6)
    luenberger: tuple[float, ...] = (5.0, 10.0, 20.0, 40.0)
    cutoff_bounds: tuple[float, float] = (0.5, 50.0)
    cutoffs: tuple[float, ...] = (0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0, 30.0, 50.0)


@dataclass(frozen=True)
class Fold:
    """One fold: the gains chosen on the other folds and their figures on this one."""

    index: int
    held_out: tuple[str, ...]
    hosm: ObserverParams
    cutoff: float
    hosm_figures: Figures
    simple_figures: Figures


@dataclass(frozen=True)
class TuneResult:
    """Everything ``tune`` prints and writes.

    Attributes
    ----------
    trials : tuple of str
        Trial ids used.
    rejected : tuple of str
        Files that could not be read (one line each).
    folds : tuple of Fold
    held_out_hosm, held_out_simple : Figures
        Pooled over every fold's held-out impacts, tuned gains.
    configured_hosm, configured_simple : Figures
        The campaign's gains on the same impacts (nothing tuned, so all are held out).
    tuned : ObserverParams
        Chosen on all trials.
    tuned_hosm, tuned_simple : Figures
        Its in-sample figures.
    hosm_decision, simple_decision : Decision
        Whether the tuned HOSM gains and the tuned cut-off are recommended (:func:`decide`).
    recommended : ObserverParams
        The configured gains with the recommended parts of ``tuned`` in place: the
        configured ones where a decision says keep them.
    levant_bound : float
        [rad/s^3] N the reachable impacts need (all trials).
    chatter_max_gain : float or None
        [rad/s^3] largest N of the grid that meets the chattering limit on all trials.
    beyond_reach : int
        Impacts whose Levant bound the chattering limit excludes (all trials).
    curve_gains, curve_hosm : tuple of float
        Held-out HOSM mean |nu| at each N (alpha scale and l chosen in each fold).
    curve_cutoffs, curve_simple : tuple of float
        Simple DOB mean |nu| at each f_c (nothing else to choose: all impacts).
    runs : int
        Observer runs over a whole trial.
    campaign_evaluations : int
        Gain sets evaluated on every trial.
    seconds : float
        Wall time of the search (reading the files excluded).
    read_seconds : float
        Wall time of reading and preparing the trials.
    """

    trials: tuple[str, ...]
    rejected: tuple[str, ...]
    folds: tuple[Fold, ...]
    held_out_hosm: Figures
    held_out_simple: Figures
    configured: ObserverParams
    configured_hosm: Figures
    configured_simple: Figures
    tuned: ObserverParams
    tuned_hosm: Figures
    tuned_simple: Figures
    hosm_decision: Decision
    simple_decision: Decision
    recommended: ObserverParams
    levant_bound: float
    chatter_max_gain: float | None
    chatter_limit: float
    beyond_reach: int
    curve_gains: tuple[float, ...]
    curve_hosm: tuple[float | None, ...]
    curve_cutoffs: tuple[float, ...]
    curve_simple: tuple[float | None, ...]
    runs: int
    campaign_evaluations: int
    seconds: float
    read_seconds: float = 0.0


def _hosm_candidates(base: ObserverParams, grid: TuneGrid) -> list[ObserverParams]:
    out = []
    for n in grid.hosm_gains:
        for s in grid.alpha_scales:
            for ell in grid.luenberger:
                out.append(dataclasses.replace(
                    base, hosm_gain=float(n), hosm_alpha1=round(1.1 * s, 9),
                    hosm_alpha2=round(1.5 * s, 9), hosm_alpha3=round(2.0 * s, 9),
                    luenberger_l1=float(ell), luenberger_l2=float(ell)))
    return out


def _choose_hosm(candidates: Sequence[ObserverParams], table: dict[int, list[_Score]],
                 members: Sequence[int], prepared: Sequence[_Prepared],
                 chatter_limit: float) -> tuple[int, float, float | None]:
    """Index of the best HOSM candidate on ``members``; the Levant bound enforced; the largest
    chatter-feasible N."""
    limit = chatter_limit * min(float(prepared[m].peaks.min()) for m in members)
    required = np.concatenate([prepared[m].required_gains for m in members])
    figures = [_figures([table[c][m] for m in members]) for c in range(len(candidates))]
    quiet = [c for c, f in enumerate(figures) if f.chatter is None or f.chatter <= limit]
    if not quiet:  # nothing meets the chattering limit: the quietest, and say so via figures
        best = min(range(len(candidates)), key=lambda c: figures[c].chatter or math.inf)
        return best, float(candidates[best].hosm_gain), None
    n_max = max(candidates[c].hosm_gain for c in quiet)
    reachable = required[required <= n_max]
    bound = float(reachable.max()) if reachable.size else 0.0
    feasible = [c for c in quiet if candidates[c].hosm_gain >= bound] or quiet
    best = min(feasible, key=lambda c: (figures[c].objective, candidates[c].hosm_gain))
    return best, bound, n_max


def _choose_cutoff(prepared: Sequence[_Prepared], members: Sequence[int], base: ObserverParams,
                   grid: TuneGrid, settings: AnalysisSettings, chatter_limit: float,
                   counter: list[int]) -> float:
    from scipy.optimize import minimize_scalar  # lazy: start-up time

    limit = chatter_limit * min(float(prepared[m].peaks.min()) for m in members)

    def objective(log_cutoff: float) -> float:
        params = dataclasses.replace(base, lowpass_cutoff=float(10.0 ** log_cutoff))
        counter[0] += len(members)
        f = _figures([_score(prepared[m], "simple", params, settings) for m in members])
        penalty = 0.0 if f.chatter is None or f.chatter <= limit else 10.0 * f.chatter / limit
        return float(f.objective) + penalty  # type: ignore[arg-type]

    lo, hi = (math.log10(b) for b in grid.cutoff_bounds)
    found = minimize_scalar(objective, bounds=(lo, hi), method="bounded",
                            options={"xatol": 0.01})
    return float(round(10.0 ** found.x, 2))


def fold_of_trials(trials: Sequence[Trial], folds: int, seed: int = 0) -> list[int]:
    """Fold index per trial: each body region's trials in a seeded order, dealt round-robin.

    >>> from types import SimpleNamespace as S
    >>> ts = [S(meta=S(body_region=r, trial_id=f"{r}{k}")) for r in "ab" for k in range(3)]
    >>> fold_of_trials(ts, 3)   # each fold gets one trial of each region
    [1, 2, 0, 2, 1, 0]
    """
    if folds < 2:
        raise ValueError(f"need at least 2 folds, got {folds}")
    rng = np.random.default_rng(seed)
    out = [0] * len(trials)
    regions = sorted({t.meta.body_region for t in trials})
    start = 0
    for region in regions:
        members = sorted((i for i, t in enumerate(trials) if t.meta.body_region == region),
                         key=lambda i: trials[i].meta.trial_id)
        order = rng.permutation(len(members))
        for k, j in enumerate(order):
            out[members[j]] = (start + k) % folds
        start += len(members)
    return out


def tune_trials(trials: Sequence[Trial], *, configured: ObserverParams = ObserverParams(),
                settings: AnalysisSettings = AnalysisSettings(), folds: int = FOLDS,
                seed: int = 0, grid: TuneGrid = TuneGrid(),
                chatter_limit: float = CHATTER_LIMIT,
                rejected: Sequence[str] = ()) -> TuneResult:
    """Search the gains on ``trials`` with a k-fold split by trial (module notes)."""
    started = time.perf_counter()
    rejected = list(rejected)
    kept = []
    for trial in trials:
        try:
            prepared_trial = prepare(trial, settings)
        except (ReportError, ValueError, FloatingPointError) as error:  # as analyze rejects it
            rejected.append(f"{trial.meta.source_file or trial.meta.trial_id}: {error}")
            continue
        if prepared_trial is not None:
            kept.append((trial, prepared_trial))
    if len(kept) < folds:
        raise ReportError(f"tune needs at least {folds} trials with a transient impact "
                          f"(one per fold), got {len(kept)}")
    trials = [t for t, _ in kept]
    prepared = [p for _, p in kept]
    read_seconds = time.perf_counter() - started
    started = time.perf_counter()
    n = len(prepared)
    everyone = list(range(n))
    candidates = _hosm_candidates(configured, grid)
    table = {c: [_score(p, "hosm", params, settings) for p in prepared]
             for c, params in enumerate(candidates)}
    runs = [len(candidates) * n]
    configured_hosm_scores = [_score(p, "hosm", configured, settings) for p in prepared]
    configured_simple_scores = [_score(p, "simple", configured, settings) for p in prepared]
    runs[0] += 2 * n
    assignment = fold_of_trials(trials, folds, seed)
    fold_results = []
    held_hosm: list[_Score] = []
    held_simple: list[_Score] = []
    held_required: list[np.ndarray] = []
    held_gains: list[float] = []
    per_fold_hosm: list[tuple[Figures, Figures]] = []
    per_fold_simple: list[tuple[Figures, Figures]] = []
    curve: dict[int, list[_Score]] = {k: [] for k in range(len(grid.hosm_gains))}
    per_gain = len(grid.alpha_scales) * len(grid.luenberger)
    for k in range(folds):
        test = [i for i in everyone if assignment[i] == k]
        train = [i for i in everyone if assignment[i] != k]
        best, _, _ = _choose_hosm(candidates, table, train, prepared, chatter_limit)
        cutoff = _choose_cutoff(prepared, train, configured, grid, settings, chatter_limit, runs)
        simple_params = dataclasses.replace(configured, lowpass_cutoff=cutoff)
        simple_scores = [_score(prepared[i], "simple", simple_params, settings) for i in test]
        runs[0] += len(test)
        hosm_scores = [table[best][i] for i in test]
        required = np.concatenate([prepared[i].required_gains for i in test])
        gain = candidates[best].hosm_gain
        fold_results.append(Fold(
            index=k, held_out=tuple(trials[i].meta.trial_id for i in test),
            hosm=dataclasses.replace(candidates[best], lowpass_cutoff=cutoff), cutoff=cutoff,
            hosm_figures=_figures(hosm_scores, required, gain),
            simple_figures=_figures(simple_scores)))
        per_fold_hosm.append((_figures([configured_hosm_scores[i] for i in test]),
                              fold_results[-1].hosm_figures))
        per_fold_simple.append((_figures([configured_simple_scores[i] for i in test]),
                                fold_results[-1].simple_figures))
        held_hosm += hosm_scores
        held_simple += simple_scores
        held_required.append(required)
        held_gains += [gain] * required.size
        for g in range(len(grid.hosm_gains)):  # the curve: alpha and l chosen in-fold per N
            block = range(g * per_gain, (g + 1) * per_gain)
            inner = min(block, key=lambda c: _figures([table[c][m] for m in train]).objective)
            curve[g] += [table[inner][i] for i in test]
    required_all = np.concatenate(held_required)
    violations = int(np.count_nonzero(required_all > np.array(held_gains)))
    held_out_hosm = dataclasses.replace(_figures(held_hosm), levant_violations=violations)
    best, bound, n_max = _choose_hosm(candidates, table, everyone, prepared, chatter_limit)
    cutoff = _choose_cutoff(prepared, everyone, configured, grid, settings, chatter_limit, runs)
    tuned = dataclasses.replace(candidates[best], lowpass_cutoff=cutoff)
    required_every = np.concatenate([p.required_gains for p in prepared])
    curve_cutoffs = []
    for f_c in grid.cutoffs:
        params = dataclasses.replace(configured, lowpass_cutoff=f_c)
        curve_cutoffs.append(_figures([_score(p, "simple", params, settings)
                                       for p in prepared]).mean_abs_nu)
        runs[0] += n
    simple_final = [_score(p, "simple", tuned, settings) for p in prepared]
    runs[0] += n
    configured_hosm = _figures(configured_hosm_scores, required_every, configured.hosm_gain)
    configured_simple = _figures(configured_simple_scores)
    held_out_simple = _figures(held_simple)
    hosm_decision = decide(configured_hosm, held_out_hosm, per_fold_hosm, levant=True)
    simple_decision = decide(configured_simple, held_out_simple, per_fold_simple)
    recommended = configured
    if hosm_decision.recommend:
        recommended = dataclasses.replace(tuned, lowpass_cutoff=configured.lowpass_cutoff)
    if simple_decision.recommend:
        recommended = dataclasses.replace(recommended, lowpass_cutoff=tuned.lowpass_cutoff)
    return TuneResult(
        trials=tuple(t.meta.trial_id for t in trials), rejected=tuple(rejected),
        folds=tuple(fold_results), held_out_hosm=held_out_hosm,
        held_out_simple=held_out_simple, configured=configured,
        configured_hosm=configured_hosm, configured_simple=configured_simple, tuned=tuned,
        tuned_hosm=_figures(table[best], required_every, tuned.hosm_gain),
        tuned_simple=_figures(simple_final), hosm_decision=hosm_decision,
        simple_decision=simple_decision, recommended=recommended, levant_bound=bound,
        chatter_max_gain=n_max, chatter_limit=chatter_limit,
        beyond_reach=int(np.count_nonzero(required_every > (n_max or 0.0))),
        curve_gains=tuple(float(g) for g in grid.hosm_gains),
        curve_hosm=tuple(_figures(curve[g]).mean_abs_nu for g in range(len(grid.hosm_gains))),
        curve_cutoffs=tuple(float(c) for c in grid.cutoffs), curve_simple=tuple(curve_cutoffs),
        runs=runs[0], campaign_evaluations=round(runs[0] / n),
        seconds=time.perf_counter() - started, read_seconds=read_seconds,
    )


def tune_campaign(folder: Path | str, *, folds: int = FOLDS, seed: int = 0,
                  grid: TuneGrid = TuneGrid(),
                  chatter_limit: float = CHATTER_LIMIT) -> TuneResult:
    """Read every trial of a campaign folder (a bad file is named and skipped) and tune."""
    folder = Path(folder)
    if not folder.is_dir():
        raise CampaignConfigError(f"{folder}: not a campaign folder (no such directory)")
    started = time.perf_counter()
    toml = folder / CAMPAIGN_FILE
    config = load_campaign_config(toml) if toml.exists() else CampaignConfig()
    trials, rejected = [], []
    for path in discover_trial_files(folder):
        try:
            trials.append(read_trial(path, config))
        except ReportError as error:
            rejected.append(str(error).replace(f"{folder}/", ""))
    section = getattr(config, "analysis", None)
    settings = AnalysisSettings(
        threshold_fraction=float(getattr(section, "force_threshold_fraction", 0.05)),
        noise_factor=float(getattr(section, "noise_multiple", 3.0)))
    reading = time.perf_counter() - started
    result = tune_trials(trials, configured=config.observer, settings=settings, folds=folds,
                         seed=seed, grid=grid, chatter_limit=chatter_limit, rejected=rejected)
    return dataclasses.replace(result, read_seconds=result.read_seconds + reading)


def observer_toml(params: ObserverParams, comment: str = "", from_tune: bool = False) -> str:
    """The ``[observer]`` section to paste into campaign.toml (every field, campaign.toml
    names; ``from_tune = true`` last when it carries tuned gains, so the report names tune as
    their source).

    >>> print(observer_toml(ObserverParams()).splitlines()[0])
    [observer]
    """
    lines = [f"# {line}" for line in comment.splitlines()] if comment else []
    lines.append("[observer]")
    for field in dataclasses.fields(params):
        lines.append(f"{field.name} = {float(getattr(params, field.name))!r}")
    if from_tune:
        lines.append("from_tune = true")
    return "\n".join(lines) + "\n"
