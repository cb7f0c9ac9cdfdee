"""The certificate's contact points: page 1's row and the page of each.

Until contact points are their own records, each assessed (actuator, body region) is one
implicit contact point. Every number is the record's; the force shown beside a limit is the
one the verdict is about (the highest peak of the trials the verdict covers, re-impacts
included), and a maximum over characterisation trials is labelled as such.
"""

from __future__ import annotations

from ..assessment.record import Analysis, RegionResult, TrialResult
from ..core.standard import iso, speed_axis
from .certificate_blockers import plain_words
from .certificate_types import ContactPage, ContactRow, RepetitionRow
from .contact_rows import location_rows, pressure_heat_map_figure, speed_force_limit_text
from .contact_figure import judged_limit, speed_figure
from .speed_reasons import cap_words, note_words, rejected_words
from .speed_words import energy_speed_words, rule_tag, speed, tolerance_level
from .table_cells import pressure_cell, quasi_static_cell, reimpact_cell
from .view import MISSING, NBSP, Row, number, speed_number
from .verdict_reasons import verdict_words
from .trial_warnings import region_flags


def anchor(region: RegionResult, index: int) -> str:
    return f"contact-{region.key}" + ("" if region.actuator is None else f"-{index}")


def verdict_trials(analysis: Analysis, region: RegionResult) -> list[TrialResult]:
    """The trials the contact point's verdict is about: all but the characterisation ones."""
    return [t for t in analysis.trials_in(region)
            if t.trial_id not in region.characterisation_trials]


def _uncertainty(trials: list[TrialResult]) -> float | None:
    found = [t.transient.uncertainty for t in trials if t.transient.uncertainty is not None]
    return max(found) if found else None


def worst_peak(analysis: Analysis, region: RegionResult) -> str:
    """The highest peak (any impact) of the trials the verdict is about, with U; labelled
    "characterisation" when the contact point has no operating speed."""
    trials = [t for t in verdict_trials(analysis, region) if t.peak_measured]
    if not trials:
        return "not measured"
    worst = max(t.peak_force for t in trials)
    u = _uncertainty(trials)
    text = number(worst, 1, "N") + (f" (U {number(u, 1, 'N')})" if u else "")
    return text if region.operating_speed_rpm is not None else f"{text}, characterisation"


def _worst_pressure(trials: list[TrialResult]) -> tuple[str, str]:
    checks = [c for t in trials for c in t.pressures
              if c.name == "transient pressure" and c.value is not None]
    if not checks:
        return "not assessed", MISSING
    worst = max(checks, key=lambda c: c.value or 0.0)
    limit = number(worst.limit / 1e4, 0, "N/cm²") if worst.limit is not None else MISSING
    return number((worst.value or 0.0) / 1e4, 1, "N/cm²"), limit


def contact_row(analysis: Analysis, region: RegionResult, index: int) -> ContactRow:
    trials = verdict_trials(analysis, region)
    located = sorted({(t.location, t.location_name) for t in trials if t.location is not None})
    pressure, pressure_limit = _worst_pressure(trials)
    return ContactRow(
        anchor=anchor(region, index),
        name=region.name,
        location="; ".join(f"{n} {name}" for n, name in located) or MISSING,
        operating_speed=(speed_number(region.operating_speed_rpm)
                         if region.operating_speed_rpm is not None else "not given"),
        worst_peak=worst_peak(analysis, region),
        force_limit=number(judged_limit(region), 0, "N"),
        pressure=pressure,
        pressure_limit=pressure_limit,
        verdict=region.verdict,
    )


def _role(region: RegionResult, trial: TrialResult) -> str:
    if trial.trial_id in region.characterisation_trials:
        return "characterisation"
    if region.operating_speed_rpm is None:
        return "characterisation"
    return "verdict"


def _unless_pass(verdict: str) -> str:
    """An impact's own verdict beside its force when it is not a pass (the trial's verdict
    column says PASS for the rest)."""
    return "" if verdict == "PASS" else f" {verdict}"


def repetition_rows(analysis: Analysis, region: RegionResult) -> tuple[RepetitionRow, ...]:
    return tuple(RepetitionRow(
        trial=t.trial_id,
        speed=speed_number(t.speed_rpm),
        repetition=str(t.repetition),
        first_impact=(number(t.first_impact_force, 1, "N") + _unless_pass(t.impacts[0].verdict)
                      if t.impacts and t.first_impact_force is not None else MISSING),
        reimpact=(reimpact_cell(t) + _unless_pass(
            max(t.impacts[1:], key=lambda i: i.peak_force).verdict)
                  if len(t.impacts) > 1 else MISSING),
        quasi_static_force=quasi_static_cell(t),
        pressure=pressure_cell(t),
        verdict=t.verdict,
        role=_role(region, t),
    ) for t in analysis.trials_in(region))


def _setup_rows(analysis: Analysis, region: RegionResult,
                trials: tuple[TrialResult, ...] | list[TrialResult]) -> tuple[Row, ...]:
    device = analysis.parameters.device
    rate = dict(device.spring_rates).get(region.key)
    pad = dict(device.pad).get(region.key)
    speeds = sorted({t.speed_rpm for t in trials})
    rows: list[Row] = [("Body region", region.name)]
    if region.actuator is not None:
        rows.append(("Actuator", region.actuator))
    rows.append(("Operating speed", speed_number(region.operating_speed_rpm)
                 if region.operating_speed_rpm is not None
                 else "not given: characterised, not validated"))
    rows.append(("Speeds tested", ", ".join(number(s, 0) for s in speeds)
                 + f"{NBSP}{speed_axis.unit()}" if speeds else MISSING))
    rows.append(("Trials", f"{len(trials)}"))
    rows.append(("Spring rate of the measuring device",
                 number(rate / 1e3, 0, "N/mm") if rate is not None else MISSING))
    rows.append(("Damping element (pad)", pad or MISSING))
    return tuple(rows)


def _limit_rows(region: RegionResult, trials: tuple[TrialResult, ...] | list[TrialResult]
                ) -> tuple[Row, ...]:
    return (
        ("Quasi-static force limit", number(region.quasi_static_force_limit, 0, "N")),
        ("Transient force limit", number(region.transient_force_limit, 0, "N")
         if region.speed_limit_basis != "quasi-static"
         else "none given: judged at the quasi-static limit"),
        ("Force limit judged against", speed_force_limit_text(region)),
        ("Effective spring constant K (Table A.3)",
         number(region.spring_constant / iso.N_PER_M_PER_N_PER_MM, 0, "N/mm")),
        *location_rows(trials),
    )


def _speed_rows(analysis: Analysis, region: RegionResult) -> tuple[Row, ...]:
    bound = region.permissible_speed
    rows: list[Row] = [("Maximum permissible speed", speed(bound) + rule_tag(bound))]
    tested = [t.speed_rpm for t in analysis.trials_in(region)]
    rows.append(("Highest speed tested", speed_number(max(tested)) if tested else MISSING))
    # "the energy-model speed" is the one with the reflected inertia J_hat; the
    # model assumes a free body, so it lies above a test against a backed pad
    rows.append(("Energy-model speed (for information)",
                 energy_speed_words(region)))
    return tuple(rows)


def speed_axis_note(trials: tuple[TrialResult, ...] | list[TrialResult]) -> str:
    """The trials whose encoder speed before contact is more than 3 % from the commanded
    speed, in one sentence (the engineering report lists each); empty when there are none."""
    from ..assessment.impacts.contact_speed import SPEED_DIFFERENCE_FLAG, speed_difference

    apart = [(t, d) for t in trials
             for d in [speed_difference(t.speed_rpm, t.contact_speed_rpm)]
             if d is not None and abs(d) > SPEED_DIFFERENCE_FLAG]
    if not apart:
        return ""
    low, high = min(d for _, d in apart), max(d for _, d in apart)
    spread = (f"{100 * low:+.1f}{NBSP}%" if round(1000 * low) == round(1000 * high)
              else f"{100 * low:+.1f}{NBSP}% to {100 * high:+.1f}{NBSP}%")
    which = (", ".join(t.trial_id for t, _ in apart) + ": " if len(apart) <= 2 else "")
    return (f"The motor speed measured before contact is more than "
            f"{100 * SPEED_DIFFERENCE_FLAG:g}{NBSP}% from the commanded speed in {len(apart)} "
            f"of {len(trials)} trials ({which}{spread}); each trial counts at the lower of the "
            "two (conservative).")


#: Why a permissible speed is a tested speed rather than the line's, in the certificate's
#: words (the analysis's note, with the lines' numbers, is the engineering report's).
_CAP_BECAUSE = {
    "highest_peak_lack_of_fit": "the highest peaks (first impact and re-impacts) do not follow "
                                "a straight line over the tested speeds, so only tested speeds "
                                "stand",
    "failing_trial": "trials fail at a higher tested speed below the line's speed",
    "missing_trial": "a trial at a higher speed listed in the test plan was not analysed and "
                     "might have failed",
    "unassessed_trial": "a trial at a higher speed could not be assessed and might have failed",
}


def basis_words(analysis: Analysis, region: RegionResult) -> str:
    """What the contact point's permissible speed stands on, in the certificate's words:
    the rule with its numbers (a cap says the tested speed and the speed really driven, issue
    22) and why; the speed's reasons where the rule has no words of its own here."""
    bound = region.permissible_speed
    note = note_words(bound)
    if bound.speed_rpm is None:
        return note.rstrip(".") or bound.status
    if bound.provisional or bound.basis not in ("capped_at_tested_speed", "tolerance_bound"):
        return note.rstrip(".") or (
            f"where the one-sided upper tolerance bound ({tolerance_level(analysis)}) of the "
            f"first-impact peak force reaches {number(judged_limit(region), 0, 'N')}")
    if bound.basis == "tolerance_bound":
        of = {"highest_peak": "each trial's highest peak"}.get(bound.response,
                                                               "the first impacts")
        return (f"where the one-sided upper tolerance bound ({tolerance_level(analysis)}) of "
                f"the peak forces of {of} reaches {number(bound.limit or judged_limit(region), 0, 'N')}"
                + ("; the first impacts' bound lies higher" if bound.response == "highest_peak"
                   else ""))
    words = cap_words(bound)
    because = _CAP_BECAUSE.get(bound.cap_reason, "")
    rejected = rejected_words(bound)
    return (words + (f", because {because}" if because else "")
            + (f"; {rejected}" if rejected else ""))


def basis_sentence(analysis: Analysis, region: RegionResult) -> str:
    """What the contact point's permissible speed stands on, in one sentence."""
    bound = region.permissible_speed
    if bound.speed_rpm is None and not bound.reasons:
        return f"Maximum permissible speed: {bound.status}."
    return plain_words(f"Basis of the permissible speed: {basis_words(analysis, region)}.")


def contact_page(analysis: Analysis, region: RegionResult, index: int) -> ContactPage:
    trials = analysis.trials_in(region)
    notes: list[str] = []  # (no transient limit for the head: the Limits table says so)
    notes += [plain_words(f) for f in region_flags(analysis, region, contact_speed=False)]
    axis = speed_axis_note(trials)
    if axis:
        notes.append(axis)
    heat = region.pressure_heat_map
    return ContactPage(
        anchor=anchor(region, index),
        name=region.name,
        verdict=region.verdict,
        reason=plain_words(f"Verdict {region.verdict}: "
                           f"{verdict_words(region.verdict_reason, region.validation)}"),
        notes=tuple(notes),
        setup_rows=_setup_rows(analysis, region, trials),
        limit_rows=_limit_rows(region, trials),
        speed_rows=_speed_rows(analysis, region),
        basis=basis_sentence(analysis, region),
        repetitions=repetition_rows(analysis, region),
        repetitions_note=(
            "\u2191: a re-impact above the trial's first impact; FAIL beside a force: that "
            "impact fails. Role \"characterisation\": above the operating speed, for the "
            "permissible speed only (Method)."),
        figure=speed_figure(analysis, region, index),
        figure_caption=(
            "Filled: first impacts; open: each trial's highest re-impact; green passes, red "
            f"fails its limit. Tolerance bounds: {tolerance_level(analysis)}."),
        pressure_figure=None if heat is None else pressure_heat_map_figure(region, trials, index),
        pressure_caption="" if heat is None else pressure_caption(region, trials),
    )


def pressure_caption(region: RegionResult, trials: tuple[TrialResult, ...] | list[TrialResult]
                     ) -> str:
    """The heat map's caption on the certificate: whose map, the value judged and its limit
    (the engineering report's caption has the map's file, raw peak, mean and force)."""
    heat = region.pressure_heat_map
    if heat is None:
        return ""
    row = next((t for t in trials if t.trial_id == heat.trial_id), None)
    check = next((c for c in row.pressures if c.name == "transient pressure"), None) \
        if row is not None else None
    judged = ""
    if row is not None and row.pressure_map is not None:
        m = row.pressure_map
        limit = (f", limit {number(check.limit / 1e4, 0, 'N/cm²')}"
                 if check is not None and check.limit is not None else "")
        judged = (f": peak over {number(m.smoothing_area * 1e4, 0, 'cm²')} "
                  f"{number(m.smoothed_peak / 1e4, 1, 'N/cm²')} (the value judged{limit})")
    block = f"; shown in blocks of {heat.decimation} x {heat.decimation} cells" \
        if heat.decimation > 1 else ""
    return f"Pressure map of {heat.trial_id}, the trial with the highest pressure{judged}{block}."
