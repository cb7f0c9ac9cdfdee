"""How the report prints a speed of the fit and the levels of its bounds: the marks for an
extrapolated (*) or refuted (\u2020) speed and their legends, the region names, the band,
prediction and tolerance levels in words. Shared by the region pages, the summary, the title
page and the terminal.
"""

from __future__ import annotations

from ..assessment.record import Analysis, RegionResult, SpeedBound
from ..core.standard import iso, speed_axis
from .view import NBSP, number, speed_number

#: Appended to a speed that lies outside the tested speeds; every table that can show it is
#: followed by :func:`extrapolated_legend` (summary page, region pages, terminal summary).
EXTRAPOLATED_MARK = "*"
#: Appended instead to a speed of the fit at or above a tested speed where a trial of the region
#: fails (:attr:`SpeedBound.unsupported`), followed by :data:`UNSUPPORTED_LEGEND`.
UNSUPPORTED_MARK = "\u2020"
UNSUPPORTED_LEGEND = (
    f"{UNSUPPORTED_MARK} At or above a tested speed where a trial of the region fails: the fit "
    "takes first impacts only, and the data refute this speed (a re-impact, the quasi-static "
    "force or the pressure fails below it). Not supported by the data and not a speed to test; "
    "the permissible speed always lies below the failing speed.")


#: Appended to a permissible speed that stands on incomplete data (:attr:`SpeedBound.provisional`):
#: never printed in the words of an established speed; followed by :data:`PROVISIONAL_LEGEND`.
PROVISIONAL_WORDS = " (provisional)"
PROVISIONAL_LEGEND = (
    "(provisional) The speed stands on incomplete data: a trial listed in campaign.toml "
    "[trials] is missing or was rejected (the speed is then capped below the lowest such "
    "trial's speed, which might have failed), or a reason listed with the verdict concerns the "
    "region's data. It is not an established permissible speed; the region page names what is "
    "missing, and running or resolving it may raise the speed back.")


#: Where the energy model's speed would print on a contact-speed campaign: Eq. 1-3 need the
#: robot's effective mass at the contact point, which comes from the actuator here.
ENERGY_MODEL_NOT_AVAILABLE = ("not available: no actuator (the energy model, ISO/TS 15066 "
                              "Eq. 1-3, needs the robot's effective mass)")


def energy_speed_words(region: RegionResult) -> str:
    """The energy-model speed with J_hat (the free-body model), or why there is none.

    >>> from types import SimpleNamespace
    >>> energy_speed_words(SimpleNamespace(energy_model_reflected=None))[:28]
    'not available: no actuator ('
    """
    reflected = region.energy_model_reflected
    if reflected is None:
        return ENERGY_MODEL_NOT_AVAILABLE
    return speed_number(reflected.motor_speed_rpm)


def region_name(key: str) -> str:
    """Printed name of a region key (the key itself when the table does not know it).

    >>> region_name("upper_arms_and_elbow_joints")
    'Upper arms and elbow joints'
    """
    region = iso.BODY_REGIONS.get(key)
    return region.name if region is not None else key


def speed(bound: SpeedBound) -> str:
    """A :class:`SpeedBound` as printed: ``"6286 rpm"`` or the reason there is no number.

    A speed outside the tested range carries :data:`EXTRAPOLATED_MARK` (``"6286 rpm*"``), one
    on incomplete data :data:`PROVISIONAL_WORDS` (``"300 rpm (provisional)"``).

    >>> speed(SpeedBound("bounded", 6285.7)), speed(SpeedBound("not bounded", None))
    ('6286\\xa0rpm', 'not bounded')
    >>> speed(SpeedBound("bounded", 300.0, provisional=True))
    '300\\xa0rpm (provisional)'
    """
    if bound.status == "exceeded at zero speed":
        unit = speed_axis.unit()
        return f"0{NBSP}{unit} (limit exceeded at 0 {unit})"
    if bound.speed_rpm is None:
        return bound.status
    mark = (UNSUPPORTED_MARK if bound.unsupported else
            EXTRAPOLATED_MARK if bound.extrapolated else "")
    return (speed_number(bound.speed_rpm) + mark
            + (PROVISIONAL_WORDS if bound.provisional else ""))


def extrapolated_legend(tested_rpm: tuple[float, ...] = ()) -> str:
    """The footnote explaining :data:`EXTRAPOLATED_MARK`, with the tested range when given.

    >>> extrapolated_legend((2000.0, 8000.0, 5000.0))[:61]
    '* The speed lies outside the tested speeds (2000 to 8000\\xa0rpm)'
    """
    tested = (f" ({number(min(tested_rpm), 0)} to "
              f"{speed_number(max(tested_rpm))})" if tested_rpm else "")
    return (f"{EXTRAPOLATED_MARK} The speed lies outside the tested speeds{tested}: it rests on "
            "the straight-line fit beyond the data and needs a confirming test at the speed "
            "finally used.")


def band_level(analysis: Analysis) -> str:
    """The band level ``1 - alpha`` as printed (``"90 %"``)."""
    return f"{100 * (1 - analysis.parameters.settings.alpha):.0f}{NBSP}%"


def one_sided_level(analysis: Analysis) -> str:
    """The level of the upper end of a two-sided (1 - alpha) band: one-sided 1 - alpha/2
    (``"95 %"`` for the paper's 90 % band)."""
    return f"{100 * (1 - analysis.parameters.settings.alpha / 2):g}{NBSP}%"


def tolerance_level(analysis: Analysis) -> str:
    """The tolerance bound's levels in words (``"95 % of contacts, 90 % confidence"``)."""
    settings = analysis.parameters.settings
    return (f"{100 * settings.coverage:g}{NBSP}% of contacts, "
            f"{100 * settings.confidence:g}{NBSP}% confidence")


def prediction_words(analysis: Analysis) -> str:
    """The prediction bound with its level and sidedness, as every table labels it."""
    return (f"one-sided {one_sided_level(analysis)} upper prediction bound of one new test "
            f"(upper end of the two-sided {band_level(analysis)} band)")


def tolerance_words(analysis: Analysis) -> str:
    """The tolerance bound with its levels and sidedness, as every table labels it."""
    return f"one-sided upper tolerance bound ({tolerance_level(analysis)})"


def rule_words(bound: SpeedBound, analysis: Analysis) -> str:
    """Which rule set a permissible speed, with its numbers (never "tolerance bound"
    alone for a speed that stands on a tested speed).

    >>> from types import SimpleNamespace
    >>> a = SimpleNamespace(parameters=SimpleNamespace(settings=SimpleNamespace(
    ...     coverage=0.95, confidence=0.9, alpha=0.1)))
    >>> rule_words(SpeedBound("bounded", 400.0, basis="capped_at_tested_speed",
    ...            one_sample_bound=115.21, limit=125.0), a).replace(NBSP, " ")
    'capped at the tested speed 400 rpm (all trials pass; one-sample tolerance bound 115.2 N <= 125 N)'
    >>> rule_words(SpeedBound("bounded", 391.8, basis="capped_at_tested_speed",
    ...            one_sample_bound=115.21, limit=125.0, tested_speed_rpm=400.0),
    ...            a).replace(NBSP, " ")[:95]
    'capped at the tested speed 400 rpm, driven at 392 rpm (the lowest measured contact speed there)'
    >>> rule_words(SpeedBound("bounded", 5223.0, basis="tolerance_bound",
    ...            response="highest_peak"), a).replace(NBSP, " ")
    'one-sided tolerance bound (95 % of contacts, 90 % confidence) of the highest peaks'
    """
    if bound.basis == "capped_at_tested_speed" and bound.speed_rpm is not None:
        tested = bound.tested_speed_rpm if bound.tested_speed_rpm is not None else bound.speed_rpm
        driven = (f", driven at {speed_number(bound.speed_rpm)} (the lowest measured "
                  "contact speed there)" if round(bound.speed_rpm) < round(tested) else "")
        return (f"capped at the tested speed {speed_number(tested)}{driven} (all trials "
                f"pass; one-sample tolerance bound {number(bound.one_sample_bound, 1, 'N')} "
                f"<= {number(bound.limit, 0, 'N')})")
    if bound.basis == "tolerance_bound" and bound.speed_rpm is not None:
        of = {"first_impact": "first impacts", "highest_peak": "highest peaks"}.get(
            bound.response, "peaks")
        return f"one-sided tolerance bound ({tolerance_level(analysis)}) of the {of}"
    return ""


def rule_tag(bound: SpeedBound) -> str:
    """The rule in a table cell, after the speed: ``" (capped)"``, ``" (tolerance bound)"``.

    >>> rule_tag(SpeedBound("bounded", 400.0, basis="capped_at_tested_speed"))
    ' (capped at a tested speed)'
    """
    if bound.speed_rpm is None:
        return ""
    return {"capped_at_tested_speed": " (capped at a tested speed)",
            "tolerance_bound": " (tolerance bound)"}.get(bound.basis, "")
