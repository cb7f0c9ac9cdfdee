"""What a plausibility flag (:mod:`.plausibility`) does to a trial's verdicts and to the campaign.

:func:`apply_flags` turns every check of a flagged trial that would PASS into NOT ASSESSED (a
FAIL stays a FAIL: the conservative side), so the trial leaves the force-speed fit; a kind in
:data:`QUASI_STATIC_ONLY` unmakes only the quasi-static checks, one in :data:`PRESSURE_ONLY`
only the pressure checks. :func:`implausible_blockers` keeps the campaign from a PASS (blocker
``implausible_measurement``, and ``record_conflict`` for a ``[trials]`` row the file's record
contradicts).
"""

from __future__ import annotations

import dataclasses
from typing import Sequence

from ..record import (NOT_ASSESSED, PASS, Blocker, Check, CheckReason, ImpactResult,
                      PlausibilityFlag, TrialResult)
from ..impacts.limit_checks import combine_checks
from ..impacts.plausibility import RECORD_CONFLICT
from ..bounds.recording_coverage import RECORDING_KINDS

#: Flag kinds that leave the quasi-static checks alone would be listed here; every kind makes
#: the trial's passing checks NOT ASSESSED, except :data:`QUASI_STATIC_ONLY`.
QUASI_STATIC_ONLY = frozenset({"force_record_short"})
#: Flag kinds that make only the pressure checks NOT ASSESSED (the force is not in doubt).
PRESSURE_ONLY = frozenset({"pressure_map_mismatch"})


def _unassess(check: Check, why: Sequence[PlausibilityFlag]) -> Check:
    """``check`` NOT ASSESSED, the flags ``why`` its reason, when it would PASS; otherwise
    unchanged (a FAIL stays a FAIL)."""
    if check.verdict != PASS:
        return check
    reason = CheckReason("implausible_measurement", flags=tuple(why))
    return dataclasses.replace(check, verdict=NOT_ASSESSED, reasons=(reason,))


def _checks(transient: Check, quasi: Check, pressures: Sequence[Check],
            flags: Sequence[PlausibilityFlag]) -> tuple[Check, Check, tuple[Check, ...]]:
    """The transient, quasi-static and pressure checks of one impact (or of the trial) under
    ``flags``: a :data:`PRESSURE_ONLY` kind unmakes the pressure checks only, a
    :data:`QUASI_STATIC_ONLY` kind the quasi-static ones (force and pressure), every other kind
    all of them (:func:`_unassess`)."""
    pressure_only = [f for f in flags if f.kind in PRESSURE_ONLY]
    if pressure_only:
        pressures = tuple(_unassess(p, pressure_only) for p in pressures)
        flags = [f for f in flags if f.kind not in PRESSURE_ONLY]
        if not flags:
            return transient, quasi, pressures
    every = [f for f in flags if f.kind not in QUASI_STATIC_ONLY]
    all_kinds = list(flags)
    if every:
        return (_unassess(transient, every), _unassess(quasi, all_kinds),
                tuple(_unassess(p, all_kinds) for p in pressures))
    quasi_pressures = tuple(_unassess(p, all_kinds) if "quasi-static" in p.name else p
                            for p in pressures)
    return transient, _unassess(quasi, all_kinds), quasi_pressures


def apply_flags(result: TrialResult, flags: Sequence[PlausibilityFlag]) -> TrialResult:
    """``result`` with its flags: every check that would PASS becomes NOT ASSESSED (only the
    quasi-static ones for :data:`QUASI_STATIC_ONLY` kinds), verdicts recombined; FAIL stays."""
    if not flags:
        return result
    impacts: list[ImpactResult] = []
    for imp in result.impacts:
        transient, quasi, pressures = _checks(imp.transient, imp.quasi_static, imp.pressures,
                                              flags)
        verdict = combine_checks([c.verdict for c in (transient, quasi, *pressures)])
        impacts.append(dataclasses.replace(imp, transient=transient, quasi_static=quasi,
                                           pressures=pressures, verdict=verdict))
    transient, quasi, pressures = _checks(result.transient, result.quasi_static,
                                          result.pressures, flags)
    verdict = (combine_checks([i.verdict for i in impacts]) if impacts
               else result.verdict)
    pressure_verdict = result.pressure_verdict
    if any(f.kind in PRESSURE_ONLY for f in flags):  # the trial's pressure checks, unmade
        pressure_verdict = combine_checks([c.verdict for c in pressures])
        verdict = combine_checks([verdict, pressure_verdict])
    return dataclasses.replace(
        result, transient=transient, quasi_static=quasi, pressures=pressures, verdict=verdict,
        pressure_verdict=pressure_verdict,
        impacts=tuple(impacts), flags=tuple(flags))


def implausible_blockers(trials: Sequence[TrialResult]) -> tuple[Blocker, ...]:
    """One ``implausible_measurement`` blocker per flagged trial, naming the file and carrying
    every flag: the campaign is INCOMPLETE (never PASS) until the measurement is explained; a
    ``[trials]`` row contradicting the file's record is its own ``record_conflict`` blocker."""
    out = []
    for t in trials:
        conflicts = [f for f in t.flags if f.kind == RECORD_CONFLICT]
        others = tuple(f for f in t.flags
                       if f.kind != RECORD_CONFLICT and f.kind not in RECORDING_KINDS)
        out += [Blocker(RECORD_CONFLICT, files=(t.source_file,), flags=(f,)) for f in conflicts]
        if others:
            out.append(Blocker("implausible_measurement", files=(t.source_file,),
                               flags=others))
    return tuple(out)
