"""The "Next tests" section and the terminal table of ``iso15066-report plan``: the
:class:`~iso15066_report.assessment.record.NextTests` record as formatted text (nothing recomputed)."""

from __future__ import annotations

from ..assessment.record import NextTests, PlannedPoint, RegionPlan
from ..core.standard import speed_axis
from .plan_words import (basis_words, bracket_words, confirmation_basis_words, criterion_words,
                         limit_words, notes_words, point_words)
from .view import (MISSING, NBSP, PlanPointRow, PlanRegionRow, PlanView, number, percent,
                   plain, speed_number, text_table)

#: Where the twin's command would print on a contact-speed campaign (no actuator to simulate).
NO_TWIN = ("not available: the virtual twin simulates an actuator rig, and a contact-speed "
           "campaign has no actuator; run the planned contact speeds on the robot")

PURPOSE_WORDS = {"missing": "missing: run first", "bracket": "bracket", "design": "design",
                 "confirmation": "confirmation"}


def _speed(value: float | None) -> str:
    return speed_number(value)


def _tested(plan: RegionPlan) -> str:
    if not plan.tested_speeds_rpm:
        return "none"
    low, high = plan.tested_speeds_rpm[0], plan.tested_speeds_rpm[-1]
    unit = speed_axis.unit()
    span = f"{low:.0f}{NBSP}{unit}" if low == high else f"{low:.0f}-{high:.0f}{NBSP}{unit}"
    return f"{plan.n_trials} trials, {len(plan.tested_speeds_rpm)} speeds, {span}"


def confirmation_text(plan: RegionPlan) -> str:
    """The confirmation set in words: speed, rule, and the predicted chance that it passes."""
    point = next((p for p in plan.points if p.purpose == "confirmation"), None)
    basis = confirmation_basis_words(plan)
    if point is None and plan.confirmation_speed_rpm is not None:
        return f"{_speed(plan.confirmation_speed_rpm)} ({basis})"
    if point is None:
        return notes_words(plan) or basis
    rule = (f"each of {point.repetitions} trials at or below "
            f"{number(plan.limit - plan.force_uncertainty, 1, 'N')} "
            f"({limit_words(plan)} limit {number(plan.limit, 0, 'N')} less U = "
            f"{number(plan.force_uncertainty, 1, 'N')})")
    chance = ("" if plan.confirmation_pass_probability is None else
              f"; today's fit predicts all pass with probability "
              f"{percent(plan.confirmation_pass_probability, 0)}")
    return f"{_speed(point.speed_rpm)} ({basis}): {rule}{chance}"


def _point_row(plan: RegionPlan, point: PlannedPoint, first: bool) -> PlanPointRow:
    return PlanPointRow(
        region=plan.name if first else "",
        purpose=PURPOSE_WORDS[point.purpose],
        speed=_speed(point.speed_rpm),
        trials=str(point.repetitions),
        predicted_force=number(point.predicted_force, 1, "N"),
        note=point_words(point, plan),
    )


def plan_view(plan: NextTests) -> PlanView:
    """What the report's "Next tests" section and the terminal print."""
    points = tuple(_point_row(r, p, k == 0) for r in plan.regions
                   for k, p in enumerate(r.points))
    regions = tuple(
        PlanRegionRow(
            region=r.name,
            tested=_tested(r),
            point_speed=_speed(r.point_speed_rpm),
            bound_speed=_speed(r.bound_speed_rpm),
            expected_bound=_speed(r.expected_bound_speed_rpm),
            bracket=("yes" if r.bracketed else f"no: {bracket_words(r)}"),
            confirmation=confirmation_text(r),
        )
        for r in plan.regions
    )
    # A starting design's note is its confirmation line already.
    notes = tuple(f"{r.name}: {notes_words(r)}" for r in plan.regions
                  if r.notes and r.status != "starting design")
    intro = (
        "The tests that would settle each region's permissible speed, in the order to run "
        "them: bracket the speed where the force reaches the limit when the tested speeds do "
        "not yet lie on both sides of it, then the design trials that shrink the bound at the "
        "limit the most, then the confirmation set at the speed finally chosen. Basis: the "
        f"{basis_words(plan)}. Predicted forces are today's fit; rerun the plan after each "
        "round."
    )
    settings = (
        ("Design budget", f"{plan.budget} trials per region"),
        ("Trials per bracket and design point", str(plan.repetitions)),
        ("Confirmation set", f"{plan.confirmation_repetitions} trials"),
    )
    return PlanView(intro=intro, criterion=f"Design criterion: {criterion_words(plan)}.",
                    points=points, regions=regions, notes=notes, settings=settings,
                    simulate_command=plan.simulate_command or (
                        NO_TWIN if speed_axis.is_contact() else MISSING))


def rehearsal_line(plan: NextTests) -> str:
    """Which twin the plan rehearses on."""
    if not plan.twin_file:
        return ("Rehearsed on: the twin at the campaign's parameters (pads of Table A.3, not "
                "calibrated to this rig; iso15066-report calibrate fits one).")
    from ..twin.calibrated import load_twin

    try:
        described = load_twin(plan.twin_file).describe()
    except ValueError:
        described = "a calibrated twin"
    return f"Rehearsed on: {described}, from {plan.twin_file}."


def plan_table(plan: NextTests) -> str:
    """The plan on the terminal: points, then per region the estimates, then the command."""
    view = plan_view(plan)
    lines = [f"Next tests (basis: {basis_words(plan)}; design budget {plan.budget} trials per "
             f"region, {plan.repetitions} per point)", ""]
    lines += text_table(("Body region", "Purpose", "Speed", "Trials", "Predicted force", "Why"),
                        [(p.region, p.purpose, p.speed, p.trials, p.predicted_force, p.note)
                         for p in view.points], {2, 3, 4})
    lines.append("")
    lines += text_table(("Body region", "Point estimate", "Bound now", "Bound after plan",
                         "Bracketed"),
                        [(r.region, r.point_speed, r.bound_speed, r.expected_bound, r.bracket)
                         for r in view.regions], {1, 2, 3})
    lines.append("")
    lines += [plain(f"Confirmation, {r.region}: {r.confirmation}") for r in view.regions]
    lines += [plain(n) for n in view.notes]
    if speed_axis.is_contact() and not plan.simulate_command:
        return "\n".join([*lines, "", f"Rehearsal on the virtual twin: {NO_TWIN}"])
    lines += ["", "Run the plan on the virtual twin (from the folder that holds the campaign):",
              f"  {plan.simulate_command}", rehearsal_line(plan)]
    return "\n".join(lines)
