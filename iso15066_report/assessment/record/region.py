"""A body region's result (fits, permissible speed, verdict about the operating speed) and the
campaign's verdict with every reason it is not a plain PASS (:class:`Blocker`).
"""

from __future__ import annotations

from dataclasses import dataclass

from ...core.standard.iso import EnergyModelSpeed
from ...core.standard.limits import BodyRegion
from .fit import ForceSpeedFit
from .observer import ObserverComparison
from .region_flags import RegionFlag
from .region_reasons import CampaignKindReason, ModelReason, ResponseReason, VerdictReason
from .serialisation import Serialisable
from .blocker import Blocker
from .measurement import PressureHeatMap
from .validation import CampaignKind, ValidationResult
from .verdicts import (BoundStatus, ModelName, OverallVerdict, RegionVerdict, SpeedBound,
                       SpeedReason, Verdict)


@dataclass(frozen=True)
class RegionResult(Serialisable):
    """The assessment of one body region.

    Attributes
    ----------
    key : str
        The body region's key (``body_region.key``): how trials, plans and the campaign's
        result name this result.
    name : str
        The printed name: the body region's (ISO/TS 15066 Table A.2), followed by the
        contact point and the named actuator when there are any ("Chest, actuator A").
    body_region : BodyRegion
        The body region of the limits table the analysis used (the package's ISO/TS 15066
        Annex A values or a lab's ``--limits`` table): its force limits [N], spring constant
        K [N/m] and mass m_H [kg] (Table A.3), whether transient contact is advised against
        (skull/forehead and face: the report says so whatever the numbers), its locations
        with their pressure limits [Pa] and the source of the values. Its limits are also
        readable as this record's ``quasi_static_force_limit``, ``transient_force_limit``,
        ``spring_constant``, ``human_mass`` and ``transient_contact_advised_against``.
    n_trials : int
    trial_ids : tuple of str
        In table order (speed, repetition, file).
    max_peak_force : float
        [N] highest peak force of the region's trials.
    max_quasi_static_force : float or None
        [N]
    fits : tuple of ForceSpeedFit
        ``("intercept", "origin")`` in that order.
    chosen_model : str
        Model the speeds below come from: of the models that pass the lack-of-fit test, the
        one with the lower tolerance speed (the conservative choice); when both fail,
        the one with the lower tolerance speed, shown but not used (``permissible_speed``
        "not determined").
    chosen_model_reasons : tuple of ModelReason
        Why (a code and its numbers each; the report words them from ``fits``: the lack-of-fit
        results and tolerance speeds), then a ``"guarded_acceptance"`` reason when the speeds
        are derived against a force under the limit.
    allowed_speed, confidence_speed, conservative_speed, tolerance_speed : SpeedBound
        Copied from the chosen fit.
    energy_model : EnergyModelSpeed or None
        Eq. 1-3 with the controller's virtual inertia J_d (m_R = J_d / l^2); None without an
        actuator (a contact-speed campaign, ``Analysis.speed_axis``): the energy model needs
        the robot's effective mass, which such a campaign does not state.
    energy_model_reflected : EnergyModelSpeed or None
        Eq. 1-3 with the reflected inertia J_hat (for reference: no inertia shaping); None
        without an actuator.
    verdict : str
        FAIL when any trial fails; PASS when at least one trial is assessed and every assessed
        trial passes; NOT ASSESSED otherwise (no trial could be assessed).
    verdict_reason : VerdictReason
        Why (a code and the numbers and names it needs; the report words it).
    observers : ObserverComparison
    speed_force_limit : float or None
        [N] the force limit the permissible speeds (fits, energy model) are derived against:
        the transient limit, or the quasi-static one for skull, forehead and face by default.
    speed_limit_basis : str
        ``"transient"`` or ``"quasi-static"``: which limit ``speed_force_limit`` is, and why.
    force_verdict, pressure_verdict : str
        The region's verdict on force alone and on pressure alone (NOT ASSESSED when no trial
        had a pressure input).
    flags : tuple of RegionFlag
        Findings a lab must see, each a code and its numbers (the report words them): fewer
        than 3 repetitions at a measuring point, the device spring rate more than 10 % from
        the region's K, an energy-model correction applied (or asked for and not applied),
        then the commanded and measured contact speed more than 3 % apart (the report names
        the force filter findings of ``force_filter_trials`` before those).
    force_filter_trials : tuple of str
        The source files of the region's trials whose chosen force filter breaks a rule
        (their ``TrialResult.force_filter_findings``), in table order.
    energy_model_lower : str
        ``"J_hat"`` or ``"J_d"``: which energy-model speed is the lower, the one set beside the
        measured speed (empty without an actuator).
    pressure_heat_map : PressureHeatMap or None
        The map of the region's trial with the highest smoothed peak pressure.
    permissible_speed : SpeedBound
        [rpm, or mm/s on a contact-speed campaign: ``Analysis.speed_axis``, as every speed of
        this record] the region's maximum permissible speed: the chosen fit's tolerance speed, or
        "not determined" (no model passes lack of fit) / the tolerance speed's own status.
    operating_speed_rpm : float or None
        [rpm] the application's operating motor speed for this region (campaign.toml
        ``[application]``; the contact speed [mm/s] on a contact-speed campaign); None:
        characterised, not validated.
    trials_verdict : str
        The verdict of every trial at its own speed (FAIL if any exceeds a limit): the
        characterisation; ``verdict`` is about the operating speed.
    characterisation_trials : tuple of str
        Trials above the operating speed: characterisation, shown but not failing the verdict.
    unanalysed_trials : tuple of (str, float)
        (file, commanded speed [rpm]) of the trials listed for this region (and actuator) in
        campaign.toml ``[trials]`` that were not analysed: absent or rejected. Each might have
        failed, so ``permissible_speed`` is capped below the lowest of their speeds and marked
        provisional.
    peak_fits : tuple of ForceSpeedFit
        The same two models fitted to each trial's highest peak (first impact and
        re-impacts), ``("intercept", "origin")``.
    peak_chosen_model : str
        The highest-peak model chosen as for ``chosen_model``.
    peak_chosen_model_reasons : tuple of ModelReason
        Why, as for ``chosen_model_reasons`` (worded from ``peak_fits``).
    first_impact_speed, highest_peak_speed : SpeedBound
        [rpm] the chosen tolerance speed of each response (before any cap).
    response_reason : ResponseReason or None
        Which response limits ``permissible_speed`` and why (a code and its numbers); None
        when no response was compared.
    information_only : bool
        True for a head contact point (skull, forehead, face) of an application that states
        transient head contact is prevented by design: characterisation only, reported for
        information; never sets the campaign's maximum, and its verdict does not enter the
        campaign's.
    speed_without_unanalysed : SpeedBound or None
        [rpm] the permissible speed the analysed trials alone give (before that cap): what
        running the missing trials may raise it back to when they pass. None when no listed
        trial of the region is missing.
    """

    key: str
    name: str
    body_region: BodyRegion
    n_trials: int
    trial_ids: tuple[str, ...]
    max_peak_force: float
    max_quasi_static_force: float | None
    fits: tuple[ForceSpeedFit, ...]
    chosen_model: ModelName
    chosen_model_reasons: tuple[ModelReason, ...]
    allowed_speed: SpeedBound
    confidence_speed: SpeedBound
    conservative_speed: SpeedBound
    energy_model: EnergyModelSpeed | None
    energy_model_reflected: EnergyModelSpeed | None
    verdict: RegionVerdict
    verdict_reason: VerdictReason
    observers: ObserverComparison
    speed_force_limit: float | None = None
    speed_limit_basis: str = ""
    force_verdict: Verdict = "NOT ASSESSED"
    pressure_verdict: Verdict = "NOT ASSESSED"
    flags: tuple[RegionFlag, ...] = ()
    force_filter_trials: tuple[str, ...] = ()
    energy_model_lower: str = ""
    pressure_heat_map: PressureHeatMap | None = None
    tolerance_speed: SpeedBound = SpeedBound("insufficient data", None)
    permissible_speed: SpeedBound = SpeedBound("insufficient data", None)
    operating_speed_rpm: float | None = None
    trials_verdict: Verdict = "NOT ASSESSED"
    characterisation_trials: tuple[str, ...] = ()
    #: The named actuator whose trials these are (never pooled with another actuator's: the
    #: permissible speed depends on it); ``name`` then ends with it ("Chest, actuator A").
    #: None for the campaign's single unnamed ``[actuator]``.
    actuator: str | None = None
    unanalysed_trials: tuple[tuple[str, float], ...] = ()
    speed_without_unanalysed: SpeedBound | None = None
    #: "validation" (every trial at the operating speed: the repetitions decide, no fit) or
    #: "characterisation" (a speed sweep), and why (a code and its numbers; None before the
    #: region was judged either way).
    campaign_kind: CampaignKind = "characterisation"
    campaign_kind_reason: CampaignKindReason | None = None
    validation: ValidationResult | None = None
    #: The application's contact point this result is about (``[application.contact_points]``;
    #: ``name`` then ends with it); None: the implicit one of (actuator, body region).
    contact_point: str | None = None
    peak_fits: tuple[ForceSpeedFit, ...] = ()
    peak_chosen_model: ModelName = "intercept"
    peak_chosen_model_reasons: tuple[ModelReason, ...] = ()
    first_impact_speed: SpeedBound = SpeedBound("insufficient data", None)
    highest_peak_speed: SpeedBound = SpeedBound("insufficient data", None)
    response_reason: ResponseReason | None = None
    information_only: bool = False

    @property
    def quasi_static_force_limit(self) -> float:
        """[N] the body region's quasi-static force limit."""
        return self.body_region.quasi_static_force_limit

    @property
    def transient_force_limit(self) -> float:
        """[N] the body region's transient force limit."""
        return self.body_region.transient_force_limit

    @property
    def spring_constant(self) -> float:
        """[N/m] the body region's spring constant K (Table A.3)."""
        return self.body_region.spring_constant

    @property
    def human_mass(self) -> float:
        """[kg] the body region's effective mass m_H (Table A.3)."""
        return self.body_region.human_mass

    @property
    def transient_contact_advised_against(self) -> bool:
        """True where transient contact is advised against (skull/forehead, face)."""
        return self.body_region.transient_contact_advised_against

    def fit(self, model: ModelName) -> ForceSpeedFit:
        """The fit of one model (``"intercept"`` or ``"origin"``)."""
        for candidate in self.fits:
            if candidate.model == model:
                return candidate
        raise KeyError(model)


@dataclass(frozen=True)
class OverallResult(Serialisable):
    """The campaign's verdict and maximum permissible speed.

    Attributes
    ----------
    verdict : str
        :func:`iso15066_report.assessment.verdicts.overall.overall_verdict` of the region verdicts and the
        ``blockers``: NOT ASSESSED if no region is assessed, FAIL if any assessed region fails,
        else INCOMPLETE if a blocker says something a PASS needs is missing, CHARACTERISED if the
        only blocker is the missing operating speed, else PASS.
    basis : str
        Which speed the maximum stands on (``"tolerance_speed"``: the one-sided upper
        (p, 1 - alpha) tolerance bound of each region's conservatively chosen model,
        :attr:`RegionResult.permissible_speed`).
    status : str
        ``"bounded"`` when every assessed region gives a number, ``"not determined"`` when any
        does not (``"insufficient data"`` when none has enough distinct speeds).
    motor_speed_rpm, load_speed_rpm : float or None
        [rpm] minimum of the assessed regions' permissible speeds, None unless every assessed
        region has one (no region drops out of the maximum); load = motor / i. On a
        contact-speed campaign (``Analysis.speed_axis``) ``motor_speed_rpm`` is the contact
        speed [mm/s] and ``load_speed_rpm`` and ``contact_speed`` are None (no actuator).
    contact_speed : float or None
        [m/s] at the contact point, ``l * load speed``.
    limiting_region : str or None
        Key of the region that sets the minimum.
    point_motor_speed_rpm : float or None
        [rpm] the same minimum over the chosen fits' point estimates (the paper's kind of
        number, not a permissible speed); None when the maximum is not determined.
    point_limiting_region : str or None
    regions_not_assessed : tuple of str
        Keys of ISO regions without any trial, or whose trials could not be assessed (no
        impact): "not assessed", never "pass".
    regions_without_bound : tuple of str
        Assessed regions without a permissible speed ("not determined", "not bounded",
        "insufficient data"): because of them the maximum is not determined (each also adds a
        ``speed_not_determined`` blocker).
    extrapolated : bool
        True when ``motor_speed_rpm`` comes from an extrapolated bound (outside the limiting
        region's tested speeds, :attr:`SpeedBound.extrapolated`): a test at that speed must
        confirm it.
    reasons : tuple of SpeedReason
        When ``extrapolated``: why, printed beside the maximum (an ``"extrapolated"``
        :class:`SpeedReason` naming the limiting region and the tested speed it lies beyond,
        e.g. below the lowest tested speed of Skull and forehead, 2000 rpm: to confirm by a
        test at this speed); empty otherwise.
    point_extrapolated : bool
        The same for ``point_motor_speed_rpm`` (the point-estimate minimum).
    point_unsupported : bool
        True when the point estimate lies at or above a tested speed where a trial of its
        region fails (:attr:`SpeedBound.unsupported`): the data refute it.
    point_reasons : tuple of SpeedReason
        The same for the point estimate when ``point_extrapolated`` or ``point_unsupported``
        (then a ``"refuted_by_failing_trials"`` reason: where trials fail); empty otherwise.
    blockers : tuple of Blocker
        Every reason the campaign is not a plain PASS (empty for a PASS).
    force_verdict, pressure_verdict : str
        What the verdict covers: the assessed regions' force verdicts combined, and
        their pressure verdicts (NOT ASSESSED when any assessed region's pressure was not).
    provisional : bool
        True when ``motor_speed_rpm`` is given but not established: an assessed region's
        permissible speed is provisional (:attr:`SpeedBound.provisional`), or the campaign is
        INCOMPLETE. Every output prints the maximum as provisional then.
    provisional_reasons : tuple of SpeedReason
        Why (printed under the maximum): ``"provisional_regions"`` and/or
        ``"campaign_incomplete"``; empty otherwise.
    not_assessed_limits : tuple of (str, float)
        ([N]) per region in ``regions_not_assessed``, the force limit its contacts would be
        judged against, from the limits table the analysis used (a lab's with ``--limits``):
        the transient limit, the quasi-static one for the head under the default rule.
    """

    verdict: OverallVerdict
    basis: str
    status: BoundStatus
    motor_speed_rpm: float | None
    load_speed_rpm: float | None
    contact_speed: float | None
    limiting_region: str | None
    point_motor_speed_rpm: float | None
    point_limiting_region: str | None
    regions_not_assessed: tuple[str, ...]
    regions_without_bound: tuple[str, ...]
    extrapolated: bool = False
    reasons: tuple[SpeedReason, ...] = ()
    point_extrapolated: bool = False
    point_unsupported: bool = False
    point_reasons: tuple[SpeedReason, ...] = ()
    blockers: tuple[Blocker, ...] = ()
    force_verdict: Verdict = "NOT ASSESSED"
    pressure_verdict: Verdict = "NOT ASSESSED"
    provisional: bool = False
    provisional_reasons: tuple[SpeedReason, ...] = ()
    not_assessed_limits: tuple[tuple[str, float], ...] = ()
