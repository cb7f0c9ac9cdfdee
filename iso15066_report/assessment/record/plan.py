"""The next tests per body region (:func:`iso15066_report.assessment.plan.plan.plan_tests`): bracket,
design points, confirmation set and the twin command that rehearses them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .plan_reasons import BracketReason, ConfirmationReason, PlanNote, PointReason
from .serialisation import Serialisable

#: The bound a plan shrinks (:attr:`NextTests.basis`): ``"tolerance"`` the one-sided regression
#: tolerance bound (`coverage` of contacts at `confidence`), ``"prediction"`` the upper end of
#: the two-sided (1 - `alpha`) prediction band.
PlanBasis = Literal["prediction", "tolerance"]
#: How a plan's design trials are chosen (:attr:`NextTests.criterion`): ``"c_optimal"`` they
#: maximise the speed at which the bound reaches the limit, predicted with today's fit and the
#: planned speeds' leverage and degrees of freedom, the lower over both models (the least
#: variance of the inverse prediction at the crossing), over a grid of candidate speeds, greedy
#: choice then exchange.
DesignCriterion = Literal["c_optimal"]
#: Which of a region's limits its plan is derived against (:attr:`RegionPlan.limit_basis`).
LimitBasis = Literal["transient", "quasi-static"]


@dataclass(frozen=True)
class PlannedPoint(Serialisable):
    """One measuring point of the next tests: a speed and how many trials to run there.

    Attributes
    ----------
    speed_rpm : float
        [rpm] commanded motor speed.
    repetitions : int
        Trials at this speed.
    purpose : {"missing", "bracket", "design", "confirmation"}
        A trial listed in campaign.toml ``[trials]`` but not analysed (absent or rejected),
        to run first; bracketing the limit crossing, the design that shrinks the bound at the
        limit, or the confirmation set at the chosen speed.
    predicted_force : float or None
        [N] today's fit at this speed (None without a fit).
    reason : PointReason
        Why this point (a code and its numbers; the report words it).
    """

    speed_rpm: float
    repetitions: int
    purpose: Literal["missing", "bracket", "design", "confirmation"]
    predicted_force: float | None
    reason: PointReason


@dataclass(frozen=True)
class RegionPlan(Serialisable):
    """The next tests of one body region (:mod:`iso15066_report.assessment.plan.plan`).

    Attributes
    ----------
    key, name : str
        Body region.
    status : {"planned", "starting design", "capped", "validation"}
        "starting design" when the data give no usable fit yet (the speeds then come from the
        prior estimate, ``bracket_reasons`` say which); "capped" when trials fail at a tested
        speed at or below the fit's point estimate, so the permissible speed is capped below it
        and the only useful new test lies between the cap and the failing speed; "validation"
        for a contact point validated at its operating speed (no sweep: more repetitions there
        only when it has too few or a small margin).
    limit : float
        [N] the force limit the permissible speed is derived against.
    limit_basis : {"transient", "quasi-static"}
        Which of the region's limits ``limit`` is.
    n_trials : int
        Trials in today's fit.
    tested_speeds_rpm : tuple of float
        [rpm] distinct tested speeds of the fit.
    point_speed_rpm, bound_speed_rpm : float or None
        [rpm] today's point estimate and bound speed (the basis of the permissible speed).
    bracketed : bool
        Whether the tested speeds already bracket the crossing (one at or below the bound
        speed, one at or above the point estimate).
    bracket_reasons : tuple of BracketReason
        Whether they bracket it, or what is missing (one or two reasons), or why a starting
        design.
    expected_bound_speed_rpm : float or None
        [rpm] the bound speed predicted after the bracket and design trials (today's
        coefficients and residual spread, the planned design's leverage and degrees of freedom).
    window_rpm : tuple of float
        [rpm] (lowest, highest) speed of the design's candidate grid; empty without one.
    confirmation_speed_rpm : float or None
        [rpm] where the confirmation set runs.
    confirmation_reason : ConfirmationReason
        Why that speed (the application's operating speed, or the bound rounded down), and
        whether the set is done already.
    force_uncertainty : float
        [N] expanded uncertainty U of the device at the limit; each confirmation trial must
        stay at or below ``limit - U``.
    confirmation_pass_probability : float or None
        [-] probability that every confirmation trial stays at or below ``limit - U``, from
        today's fit (normal prediction distribution); None without a fit.
    points : tuple of PlannedPoint
        In the order to run them: bracket, design, confirmation.
    notes : tuple of PlanNote
        What the lab should know about the plan (none, one or a few; the report joins them).
    actuator : str or None
        The named actuator (``[actuators.NAME]``) whose region this is; None for the
        campaign's single unnamed ``[actuator]``. Its tests run on that actuator only.
    """

    key: str
    name: str
    status: Literal["planned", "starting design", "capped", "validation"]
    limit: float
    limit_basis: LimitBasis
    n_trials: int
    tested_speeds_rpm: tuple[float, ...]
    point_speed_rpm: float | None
    bound_speed_rpm: float | None
    bracketed: bool
    bracket_reasons: tuple[BracketReason, ...]
    expected_bound_speed_rpm: float | None
    window_rpm: tuple[float, ...]
    confirmation_speed_rpm: float | None
    confirmation_reason: ConfirmationReason
    force_uncertainty: float
    confirmation_pass_probability: float | None
    points: tuple[PlannedPoint, ...]
    notes: tuple[PlanNote, ...] = ()
    actuator: str | None = None


@dataclass(frozen=True)
class NextTests(Serialisable):
    """The planner's proposal for a campaign (``iso15066-report plan``, the report's "Next
    tests").

    Attributes
    ----------
    budget : int
        Design trials per region (beyond the bracket and the confirmation).
    repetitions : int
        Trials per bracket and design point.
    confirmation_repetitions : int
        Trials of the confirmation set (at least 3).
    basis : {"tolerance", "prediction"}
        The bound the plan shrinks (:data:`PlanBasis`): ``"tolerance"`` the one-sided
        regression tolerance bound (``coverage`` of contacts at ``confidence``),
        ``"prediction"`` the upper end of the two-sided (1 - ``alpha``) prediction band.
    alpha : float
        [-] the bands' level (``"prediction"``: the two-sided (1 - alpha) band).
    coverage, confidence : float
        [-] ``"tolerance"``: the share of contacts the bound covers, at this confidence.
    criterion : {"c_optimal"}
        How the design was chosen (:data:`DesignCriterion`): ``"c_optimal"`` the design
        trials maximise the speed at which the bound reaches the limit (the least variance of
        the inverse prediction at the crossing), over ``candidates`` speeds of ``window``.
    window : tuple of float
        [-] the design's candidate speeds run from ``window[0]`` to ``window[1]`` x each
        region's point estimate.
    candidates : int
        Candidate speeds of that window.
    regions : tuple of RegionPlan
    simulate_command : str
        The ``iso15066-report simulate`` command that runs the campaign with the plan on the
        virtual twin (the tested points plus the planned ones).
    twin_file : str
        The calibrated twin's file the command rehearses on (``--twin``); empty: the twin at
        the campaign's parameters, not calibrated to the rig.
    """

    budget: int
    repetitions: int
    confirmation_repetitions: int
    basis: PlanBasis
    alpha: float
    coverage: float
    confidence: float
    criterion: DesignCriterion
    window: tuple[float, ...]
    candidates: int
    regions: tuple[RegionPlan, ...]
    simulate_command: str
    twin_file: str = ""
