"""Offline tuning of the observer gains against the measured contact force, judged on held-out
trials (``iso15066-report tune LOGDIR``).

What is searched (one campaign-wide ``[observer]`` section, as campaign.toml has):

- HOSM DOB: N of Eq. 19 on a log grid, a common scaling ``s`` of alpha_1..3 (Table 2's 1.1,
  1.5, 2 times s) and the Luenberger gains l1 = l2 = l (Table 2 has them equal). A grid: the
  objective is not smooth in these (the peak is an argmax, Eq. 19 a sign function).
- Simple DOB: the low-pass cutoff f_c, by :func:`scipy.optimize.minimize_scalar` (bounded, on
  log f_c): the first-order lag makes the objective smooth in it.

Objective (what the report measures, :mod:`iso15066_report.assessment.observer_scores.observer_metrics`): over the
transient impacts, mean |nu| of the smoothed peaks plus mean |peak-time lag| / measured
half-width (a lag of a tenth of the impact's width costs as much as 10 % of amplitude).

Constraints:

- chattering: the RMS of the raw estimate over the approach before the first contact, where
  tau_d = 0 [N m] (sliding-mode chattering, quantisation noise and model error alike), averaged
  over the trials, at most :data:`CHATTER_LIMIT` times the smallest transient peak of those
  trials: an impact must stand out of what the estimate shows when nothing touches;
- Levant's bound (:mod:`iso15066_report.core.observers.estimators`, "Choice of N"):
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

The scoring of one gain set on one trial is :mod:`.tune_scoring`, the choice of the gains on
one set of trials :mod:`.tune_search`; this module splits the trials and judges them held out.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from ...defaults import FOLDS, NOISE_FACTOR, THRESHOLD_FRACTION
from ...errors import CampaignConfigError, ReportError
from ...io import CAMPAIGN_FILE, CampaignConfig, load_campaign_config, read_trial
from ...io.campaign.discover import discover_trial_files
from ...io.recordings.trial import Trial
from ...core.observers.estimators import ObserverParams
from ..record import AnalysisSettings
from .tune_decision import Decision, decide
from .tune_scoring import (CHATTER_LIMIT, Figures, PreparedTrial, TrialScore, accuracy_figures,
                           prepare, score_trial)
from .tune_search import TuneGrid, choose_cutoff, choose_hosm, hosm_candidates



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


@dataclass(frozen=True)
class _HeldOut:
    """What the k-fold cross-validation finds (:func:`_cross_validate`).

    Attributes
    ----------
    folds : tuple of Fold
    hosm, simple : Figures
        The tuned gains' figures pooled over every fold's held-out impacts (HOSM with its
        Levant violations).
    per_fold_hosm, per_fold_simple : list of (Figures, Figures)
        (configured, tuned) figures on each fold's held-out impacts (:func:`decide`).
    curve_hosm : tuple of float or None
        Held-out HOSM mean |nu| at each N of the grid (alpha scale and l chosen in each fold).
    """

    folds: tuple[Fold, ...]
    hosm: Figures
    simple: Figures
    per_fold_hosm: list[tuple[Figures, Figures]]
    per_fold_simple: list[tuple[Figures, Figures]]
    curve_hosm: tuple[float | None, ...]


def _prepared_trials(trials: Sequence[Trial], settings: AnalysisSettings, rejected: list[str],
                     folds: int) -> tuple[list[Trial], list[PreparedTrial]]:
    """The trials with a transient impact and each one prepared for scoring
    (:func:`~.tune_scoring.prepare`); a trial that cannot be prepared is appended to
    ``rejected`` as analyze rejects it. ``ReportError`` with fewer than ``folds`` left."""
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
    return [t for t, _ in kept], [p for _, p in kept]


def _cross_validate(trials: Sequence[Trial], prepared: Sequence[PreparedTrial],
                    candidates: Sequence[ObserverParams], table: dict[int, list[TrialScore]],
                    configured: ObserverParams, configured_scores: dict[str, list[TrialScore]],
                    settings: AnalysisSettings, grid: TuneGrid, folds: int, seed: int,
                    chatter_limit: float, runs: list[int]) -> _HeldOut:
    """The k-fold cross-validation by trial (module notes): per fold the gains are chosen on
    the other folds (:func:`~.tune_search.choose_hosm`, :func:`~.tune_search.choose_cutoff`)
    and scored on this one, next to the ``configured`` gains' scores (``configured_scores``
    per observer, every trial). Observer runs are added to ``runs[0]``."""
    everyone = list(range(len(prepared)))
    assignment = fold_of_trials(trials, folds, seed)
    fold_results = []
    held_hosm: list[TrialScore] = []
    held_simple: list[TrialScore] = []
    held_required: list[np.ndarray] = []
    held_gains: list[float] = []
    per_fold_hosm: list[tuple[Figures, Figures]] = []
    per_fold_simple: list[tuple[Figures, Figures]] = []
    curve: dict[int, list[TrialScore]] = {k: [] for k in range(len(grid.hosm_gains))}
    per_gain = len(grid.alpha_scales) * len(grid.luenberger)
    for k in range(folds):
        test = [i for i in everyone if assignment[i] == k]
        train = [i for i in everyone if assignment[i] != k]
        best, _, _ = choose_hosm(candidates, table, train, prepared, chatter_limit)
        cutoff = choose_cutoff(prepared, train, configured, grid, settings, chatter_limit, runs)
        simple_params = dataclasses.replace(configured, lowpass_cutoff=cutoff)
        simple_scores = [score_trial(prepared[i], "simple", simple_params, settings)
                         for i in test]
        runs[0] += len(test)
        hosm_scores = [table[best][i] for i in test]
        required = np.concatenate([prepared[i].required_gains for i in test])
        gain = candidates[best].hosm_gain
        fold_results.append(Fold(
            index=k, held_out=tuple(trials[i].meta.trial_id for i in test),
            hosm=dataclasses.replace(candidates[best], lowpass_cutoff=cutoff), cutoff=cutoff,
            hosm_figures=accuracy_figures(hosm_scores, required, gain),
            simple_figures=accuracy_figures(simple_scores)))
        per_fold_hosm.append((accuracy_figures([configured_scores["hosm"][i] for i in test]),
                              fold_results[-1].hosm_figures))
        per_fold_simple.append((accuracy_figures([configured_scores["simple"][i]
                                                  for i in test]),
                                fold_results[-1].simple_figures))
        held_hosm += hosm_scores
        held_simple += simple_scores
        held_required.append(required)
        held_gains += [gain] * required.size
        for g in range(len(grid.hosm_gains)):  # the curve: alpha and l chosen in-fold per N
            block = range(g * per_gain, (g + 1) * per_gain)
            inner = min(block,
                        key=lambda c: accuracy_figures([table[c][m] for m in train]).objective)
            curve[g] += [table[inner][i] for i in test]
    violations = int(np.count_nonzero(np.concatenate(held_required) > np.array(held_gains)))
    return _HeldOut(
        folds=tuple(fold_results),
        hosm=dataclasses.replace(accuracy_figures(held_hosm), levant_violations=violations),
        simple=accuracy_figures(held_simple), per_fold_hosm=per_fold_hosm,
        per_fold_simple=per_fold_simple,
        curve_hosm=tuple(accuracy_figures(curve[g]).mean_abs_nu
                         for g in range(len(grid.hosm_gains))))


def _recommended(configured: ObserverParams, tuned: ObserverParams, hosm: Decision,
                 simple: Decision) -> ObserverParams:
    """The configured gains with the recommended parts of ``tuned`` in place: its HOSM gains
    when the ``hosm`` decision recommends them, its cut-off when the ``simple`` one does."""
    recommended = configured
    if hosm.recommend:
        recommended = dataclasses.replace(tuned, lowpass_cutoff=configured.lowpass_cutoff)
    if simple.recommend:
        recommended = dataclasses.replace(recommended, lowpass_cutoff=tuned.lowpass_cutoff)
    return recommended


def tune_trials(trials: Sequence[Trial], *, configured: ObserverParams = ObserverParams(),
                settings: AnalysisSettings = AnalysisSettings(), folds: int = FOLDS,
                seed: int = 0, grid: TuneGrid = TuneGrid(),
                chatter_limit: float = CHATTER_LIMIT,
                rejected: Sequence[str] = ()) -> TuneResult:
    """Search the gains on ``trials`` with a k-fold split by trial (module notes)."""
    started = time.perf_counter()
    rejected = list(rejected)
    trials, prepared = _prepared_trials(trials, settings, rejected, folds)
    read_seconds = time.perf_counter() - started
    started = time.perf_counter()
    n = len(prepared)
    everyone = list(range(n))
    candidates = hosm_candidates(configured, grid)
    table = {c: [score_trial(p, "hosm", params, settings) for p in prepared]
             for c, params in enumerate(candidates)}
    runs = [len(candidates) * n]
    configured_scores = {name: [score_trial(p, name, configured, settings) for p in prepared]
                         for name in ("hosm", "simple")}
    runs[0] += 2 * n
    held = _cross_validate(trials, prepared, candidates, table, configured, configured_scores,
                           settings, grid, folds, seed, chatter_limit, runs)
    best, bound, n_max = choose_hosm(candidates, table, everyone, prepared, chatter_limit)
    cutoff = choose_cutoff(prepared, everyone, configured, grid, settings, chatter_limit, runs)
    tuned = dataclasses.replace(candidates[best], lowpass_cutoff=cutoff)
    required_every = np.concatenate([p.required_gains for p in prepared])
    curve_cutoffs = []
    for f_c in grid.cutoffs:
        params = dataclasses.replace(configured, lowpass_cutoff=f_c)
        curve_cutoffs.append(accuracy_figures([score_trial(p, "simple", params, settings)
                                               for p in prepared]).mean_abs_nu)
        runs[0] += n
    simple_final = [score_trial(p, "simple", tuned, settings) for p in prepared]
    runs[0] += n
    configured_hosm = accuracy_figures(configured_scores["hosm"], required_every,
                                       configured.hosm_gain)
    configured_simple = accuracy_figures(configured_scores["simple"])
    hosm_decision = decide(configured_hosm, held.hosm, held.per_fold_hosm, levant=True)
    simple_decision = decide(configured_simple, held.simple, held.per_fold_simple)
    return TuneResult(
        trials=tuple(t.meta.trial_id for t in trials), rejected=tuple(rejected),
        folds=held.folds, held_out_hosm=held.hosm, held_out_simple=held.simple,
        configured=configured, configured_hosm=configured_hosm,
        configured_simple=configured_simple, tuned=tuned,
        tuned_hosm=accuracy_figures(table[best], required_every, tuned.hosm_gain),
        tuned_simple=accuracy_figures(simple_final), hosm_decision=hosm_decision,
        simple_decision=simple_decision,
        recommended=_recommended(configured, tuned, hosm_decision, simple_decision),
        levant_bound=bound, chatter_max_gain=n_max, chatter_limit=chatter_limit,
        beyond_reach=int(np.count_nonzero(required_every > (n_max or 0.0))),
        curve_gains=tuple(float(g) for g in grid.hosm_gains), curve_hosm=held.curve_hosm,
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
        force_threshold_fraction=float(getattr(section, "force_threshold_fraction",
                                               THRESHOLD_FRACTION)),
        noise_multiple=float(getattr(section, "noise_multiple", NOISE_FACTOR)))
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
