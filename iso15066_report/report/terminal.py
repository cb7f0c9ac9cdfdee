"""The summary ``analyze`` prints on the terminal (plain text, same wording as the report)."""

from __future__ import annotations

from ..assessment.record import Analysis
from ..assessment.verdicts.overall import INPUT_BLOCKERS
from ..exit_codes import (EXIT_CHARACTERISED, EXIT_FAIL, EXIT_INCOMPLETE, EXIT_INPUT,
                          EXIT_PASS)
from .assemble import application_rows, judged_limit
from .max_speed_view import basis_words, limiting_rule, max_speed_notes, not_determined_words
from .speed_words import (EXTRAPOLATED_MARK, PROVISIONAL_LEGEND, PROVISIONAL_WORDS,
                          UNSUPPORTED_LEGEND, extrapolated_legend, region_name, rule_tag,
                          speed)
from ..core.standard import speed_axis
from .blocker_words import blocker_words
from .view import number, plain, speed_number, text_table

_HEADER = ("Body region", "Trials", "Max force", "Limit", "Permissible speed", "Fit at limit",
           "Prediction bound", "Verdict")


def summary_table(analysis: Analysis) -> str:
    """One line per assessed region, then the overall verdict and maximum speed.

    Columns: region, trials, max peak force [N], transient limit [N], the permissible speed
    (tolerance bound reaches the limit) [rpm], the point estimate where the fit reaches it
    [rpm], the one-sided prediction bound's speed [rpm], verdict.
    """
    rows = []
    for r in analysis.regions:
        # a validation has no sweep, so no speeds: say so instead of "insufficient data"
        speeds = (("validation",) * 3 if r.campaign_kind == "validation" else
                  (speed(r.permissible_speed) + rule_tag(r.permissible_speed), speed(r.allowed_speed),
                   speed(r.conservative_speed)))
        rows.append((r.name, str(r.n_trials), number(r.max_peak_force, 1, "N"),
                     number(judged_limit(r), 0, "N"), *speeds, r.verdict))
    lines = text_table(_HEADER, rows, {1, 2, 3, 4, 5, 6})
    if not analysis.regions:
        lines.append("(no body region assessed)")
    shown = [b for r in analysis.regions
             for b in (r.allowed_speed, r.conservative_speed, r.permissible_speed)]
    if any(b.extrapolated and not b.unsupported for b in shown):
        lines.append(plain(extrapolated_legend()))
    if any(b.unsupported for b in shown):
        lines.append(plain(UNSUPPORTED_LEGEND))
    if any(b.provisional for b in shown):
        lines.append(plain(PROVISIONAL_LEGEND))
    if any(r.characterisation_trials for r in analysis.regions):
        lines.append("Max force: over all trials, characterisation trials above the operating "
                     "speed included; the verdict is about the operating speed.")
    unassessed = [t.trial_id for t in analysis.trials if t.verdict == "NOT ASSESSED"]
    if unassessed:  # never silently counted: the region verdicts stand on the others
        lines.append(f"Trials not assessed: {len(unassessed)} ({', '.join(unassessed)}); "
                     "the reasons are in the report")
    overall = analysis.overall
    lines.append("")
    lines.append(f"Overall verdict: {overall.verdict}")
    lines += [plain(f"  not a plain PASS: {blocker_words(b)}") for b in overall.blockers]
    maxima = ([(f"actuator {a.name}", a.overall, a.name) for a in analysis.actuators]
              if analysis.actuators else [("", overall, None)])
    for label, maximum, name in maxima:  # one per actuator: motor speeds are not comparable
        head = f"Maximum permissible speed{', ' + label if label else ''}: "
        if maximum.motor_speed_rpm is not None and speed_axis.is_contact():
            lines.append(plain(  # a contact speed: no actuator, nothing to convert
                f"{head}{speed_number(maximum.motor_speed_rpm)}"
                f"{EXTRAPOLATED_MARK if maximum.extrapolated else ''}"
                f"{PROVISIONAL_WORDS if maximum.provisional else ''} at the contact point "
                f"(limited by {limiting_rule(analysis, maximum, name) or '?'})"))
        elif maximum.motor_speed_rpm is not None:
            limit_words = limiting_rule(analysis, maximum, name) or "?"
            lines.append(plain(
                f"{head}{speed_number(maximum.motor_speed_rpm)}"
                f"{EXTRAPOLATED_MARK if maximum.extrapolated else ''}"
                f"{PROVISIONAL_WORDS if maximum.provisional else ''} motor, "
                f"{speed_number(maximum.load_speed_rpm, 2)} load, "
                f"{number(maximum.contact_speed, 3, 'm/s')} at the contact point "
                f"(limited by {limit_words})"))
        else:  # never blank: why there is no number, the regions named (blockers above)
            lines.append(plain(f"{head}{not_determined_words(analysis, maximum, name)}"))
    lines += [plain(note) for note in max_speed_notes(analysis, point=False)]
    lines.append(plain(f"  basis: {basis_words(analysis)}"))
    lines += [plain(f"{label}: {value}") for label, value in application_rows(analysis)]
    if overall.regions_not_assessed:
        lines.append("Not assessed: " + ", ".join(region_name(k)
                                                  for k in overall.regions_not_assessed))
    if analysis.rejected:
        lines.append(f"Rejected files: {len(analysis.rejected)} (listed on stderr and in the report)")
    if analysis.skipped:
        lines.append(f"Files not read: {len(analysis.skipped)} look like trial files "
                     "(listed on stderr and in the report)")
    return "\n".join(lines)


def exit_code(analysis: Analysis) -> int:
    """The command's exit code from the overall verdict (documented in ``analyze --help``).

    0 PASS; 1 FAIL; 2 an input file rejected or a listed trial missing (wins over a failing
    region: the assessment is incomplete, so the run must not be read as a plain FAIL either), or
    nothing assessed; 4 INCOMPLETE (no failure, but something a PASS needs is missing); 5
    CHARACTERISED (complete, no failure, but no operating speed to validate against).
    """
    overall = analysis.overall
    if (analysis.rejected or any(b.kind in INPUT_BLOCKERS for b in overall.blockers)
            or overall.verdict == "NOT ASSESSED"
            or all(r.verdict == "NOT ASSESSED" for r in analysis.regions)):
        return EXIT_INPUT
    return {"FAIL": EXIT_FAIL, "NOT PERMISSIBLE": EXIT_FAIL, "INCOMPLETE": EXIT_INCOMPLETE,
            "CHARACTERISED": EXIT_CHARACTERISED}.get(overall.verdict, EXIT_PASS)
