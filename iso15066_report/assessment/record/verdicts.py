"""The words a verdict is given in (PASS, FAIL, NOT ASSESSED; INCOMPLETE and CHARACTERISED for
a region or campaign), a speed derived from a fit or the reason there is none
(:class:`SpeedBound`), and one comparison with a limit (:class:`Check`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .serialisation import _Serialisable


Verdict = Literal["PASS", "FAIL", "NOT ASSESSED"]
PASS: Verdict = "PASS"
FAIL: Verdict = "FAIL"
NOT_ASSESSED: Verdict = "NOT ASSESSED"

#: The campaign's verdict (:class:`OverallResult`): a region verdict plus two that only a whole
#: campaign can have. INCOMPLETE: nothing fails, but something a PASS needs is missing or not
#: trustworthy (see :class:`Blocker`); CHARACTERISED: complete and nothing fails, but no
#: operating speed was given, so the report can only say up to which speed contact is permissible.
OverallVerdict = Literal["PASS", "FAIL", "NOT PERMISSIBLE", "INCOMPLETE", "CHARACTERISED",
                         "NOT ASSESSED"]
#: A body region's verdict: PASS / FAIL about the application's operating speed,
#: CHARACTERISED when there is none to validate (or no permissible speed to compare it with):
#: "permissible up to X rpm", neither PASS nor FAIL; NOT ASSESSED without any measured trial.
#: INCOMPLETE: a validation with fewer than 3 repetitions at the operating speed.
RegionVerdict = Literal["PASS", "FAIL", "NOT PERMISSIBLE", "CHARACTERISED", "INCOMPLETE",
                        "NOT ASSESSED"]
INCOMPLETE: OverallVerdict = "INCOMPLETE"
#: A failing verdict: an operating speed on a head contact point (skull,
#: forehead, face), where ISO/TS 15066 (A.3.2) does not permit transient contact, without the
#: application stating that transient head contact is prevented by design.
NOT_PERMISSIBLE: OverallVerdict = "NOT PERMISSIBLE"
CHARACTERISED: OverallVerdict = "CHARACTERISED"

BoundStatus = Literal["bounded", "not bounded", "insufficient data", "exceeded at zero speed",
                      "not determined", "per actuator"]
ModelName = Literal["intercept", "origin"]
#: What a region's permissible speed stands on, a code the report puts in words:
#: ``"tolerance_bound"`` the fitted line's one-sided regression tolerance bound reaching the
#: limit; ``"capped_at_tested_speed"`` a tested speed where every trial passes and the
#: one-sample tolerance bound of the highest peaks is at or under the limit; ``"not_determined"``
#: no number; empty for a speed that is not a permissible speed (fit speeds, bands).
SpeedBasis = Literal["", "tolerance_bound", "capped_at_tested_speed", "not_determined"]
TOLERANCE_BOUND: SpeedBasis = "tolerance_bound"
CAPPED_AT_TESTED_SPEED: SpeedBasis = "capped_at_tested_speed"
NOT_DETERMINED_BASIS: SpeedBasis = "not_determined"
#: The response a permissible speed was derived from: each trial's first impact (at the contact
#: speed) or its highest peak (first impact and re-impacts).
Response = Literal["", "first_impact", "highest_peak"]
#: Why a speed was capped at a tested speed: a failing trial above it, a listed trial not
#: analysed, a trial NOT ASSESSED (it might have failed), the highest-peak line failing lack of
#: fit.
CapReason = Literal["", "failing_trial", "missing_trial", "unassessed_trial",
                    "highest_peak_lack_of_fit"]


@dataclass(frozen=True)
class SpeedBound(_Serialisable):
    """A speed derived from a fit, or the reason there is none.

    Attributes
    ----------
    status : str
        ``"bounded"`` (``speed_rpm`` holds the number), ``"not bounded"`` (the curve never
        reaches the limit: for the point estimate a slope not positive, for an upper bound one
        that falls with speed, ``b1 + t sqrt(V11) <= 0``),
        ``"insufficient data"`` (fewer than three distinct speeds), ``"exceeded at zero speed"``
        (the curve is above the limit already at 0 rpm; ``speed_rpm`` is 0.0), ``"not
        determined"`` (a region's permissible speed when no straight line describes its data:
        both models fail the lack-of-fit test; ``note`` says so).
    speed_rpm : float or None
        [rpm] motor speed at which the curve reaches the limit.
    note : str
        One sentence for the report explaining the status (and the extrapolation, if any).
    extrapolated : bool
        True when ``speed_rpm`` lies outside the range of tested speeds: the number rests on
        the straight-line model beyond the data, and ISO/TS 15066 verification still needs a
        test at the speed finally used.
    unsupported : bool
        True when ``speed_rpm`` lies at or above a tested speed where a trial of the region
        fails: the fit takes first impacts only, and the data refute this speed (a re-impact,
        the quasi-static force or the pressure fails below it). Never a speed to confirm by a
        test; ``note`` names the failing speed. The permissible speed itself is capped instead
        (:func:`~iso15066_report.assessment.bounds.speed_basis.cap_at_failing_trials`).
    provisional : bool
        True when the speed stands on data known to be incomplete for its region: a trial
        listed in campaign.toml ``[trials]`` is absent or rejected (the speed is then capped
        below the lowest such trial's speed, :func:`~iso15066_report.assessment.bounds.speed_basis.
        cap_at_missing_trials`), or a blocker concerns the region's data (an implausible
        measurement, a force-filter finding, the pressure not assessed, a model mismatch, a
        rejected file of unknown region). Not an established speed: every output prints it
        as provisional; ``note`` names what is missing and what settles it.
    basis : str
        :data:`SpeedBasis` code of a permissible speed (empty for other speeds).
    response : str
        :data:`Response`: which peak the limiting speed was derived from.
    one_sample_bound : float or None
        [N] at a cap (``basis == "capped_at_tested_speed"``): the one-sided upper one-sample
        tolerance bound of the trials' highest peaks at that tested speed (same coverage and
        confidence as the fit's).
    limit : float or None
        [N] the force the speed is derived against (L, or L - U under guarded acceptance).
    cap_reason : str
        :data:`CapReason`: why the speed is a tested speed rather than the line's.
    rejected_caps : tuple of (float, float or None)
        ([rpm], [N]) tested speeds above the cap where every trial passes but the one-sample
        bound exceeds ``limit`` (None: a single trial, no bound): the cap moved down past
        them.
    tested_speed_rpm : float or None
        [rpm] at a cap: the commanded speed of the tested speed it stands on. ``speed_rpm`` is
        the lowest of it and its trials' measured contact speeds (the speed really
        driven), so it can lie below.
    """

    status: BoundStatus
    speed_rpm: float | None
    note: str = ""
    extrapolated: bool = False
    unsupported: bool = False
    provisional: bool = False
    basis: SpeedBasis = ""
    response: Response = ""
    one_sample_bound: float | None = None
    limit: float | None = None
    cap_reason: CapReason = ""
    rejected_caps: tuple[tuple[float, float | None], ...] = ()
    tested_speed_rpm: float | None = None

    @property
    def is_number(self) -> bool:
        """True when ``speed_rpm`` is a usable speed (bounded or exceeded at zero speed)."""
        return self.speed_rpm is not None


@dataclass(frozen=True)
class Check(_Serialisable):
    """One limit check of ISO/TS 15066 (transient force, quasi-static force, pressure).

    Attributes
    ----------
    name : str
        ``"transient force"``, ``"quasi-static force"``, ``"transient pressure"`` or
        ``"quasi-static pressure"``.
    verdict : str
        PASS / FAIL / NOT ASSESSED.
    value : float or None
        The measured quantity ([N] or [Pa]); None when not measurable (no contact area, no
        contact beyond 0.5 s).
    limit : float or None
        The limit of the body region ([N] or [Pa]).
    unit : str
        ``"N"`` or ``"Pa"``.
    margin : float or None
        ``limit - value`` in ``unit`` (positive = below the limit); under guarded acceptance
        after the expanded uncertainty, ``limit - (value + U)``.
    margin_percent : float or None
        [%] ``100 * margin / limit``.
    note : str
        Why a check is NOT ASSESSED or passes without a value.
    uncertainty : float or None
        [unit] expanded uncertainty U (k = 2) of ``value`` the decision used; None when the
        device gives none (then U = 0).
    decision : str
        The decision rule's finding (ILAC-G8:2019): ``"conforming"``, ``"not proven"``
        (``value <= limit < value + U`` under guarded acceptance: the verdict is FAIL),
        ``"nonconforming"``; empty when no value was judged.
    """

    name: str
    verdict: Verdict
    value: float | None
    limit: float | None
    unit: str
    margin: float | None
    margin_percent: float | None
    note: str = ""
    uncertainty: float | None = None
    decision: str = ""
