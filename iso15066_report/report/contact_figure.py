"""The force-against-speed figure of one contact point from its record (the certificate and
the engineering report show the same one; :mod:`.speed_figure` draws it)."""

from __future__ import annotations

from markupsafe import Markup

from ..assessment.record import Analysis, RegionResult
from ..core.standard import speed_axis
from .speed_figure import contact_speed_svg
from .speed_words import band_level


def judged_limit(region: RegionResult) -> float:
    """[N] the limit the contact's forces are judged against (quasi-static for the head)."""
    return (region.speed_force_limit if region.speed_force_limit is not None
            else region.transient_force_limit)


def speed_figure(analysis: Analysis, region: RegionResult, index: int) -> Markup | None:
    trials = [t for t in analysis.trials_in(region) if t.peak_measured and t.impacts]
    if len({t.speed_rpm for t in trials}) < 2:
        return None  # no sweep: the repetitions table says it all
    band = region.fit(region.chosen_model).band
    peak_fit = next((f for f in region.peak_fits if f.model == region.peak_chosen_model), None)
    peak_band = peak_fit.band if peak_fit is not None else None
    energy = region.energy_model_reflected  # "the energy-model speed": J_hat
    # x: the speed the fit takes (the lower of commanded and measured)
    highest = [(t.fit_speed_rpm, i.peak_force, i.verdict) for t in trials if len(t.impacts) > 1
               for i in [max(t.impacts[1:], key=lambda i: i.peak_force)]]
    level = band_level(analysis)
    bound = region.permissible_speed
    return Markup(contact_speed_svg(
        figure_id=f"contact-speed-{index}",
        title=f"{region.name}: peak force against speed",
        first=[(t.fit_speed_rpm, t.fit_force, t.impacts[0].verdict) for t in trials],
        highest=highest,
        limit=judged_limit(region),
        limit_label=("quasi-static limit" if region.speed_limit_basis == "quasi-static"
                     else "transient limit"),
        grid=band.speed_rpm if band else (),
        fit_mean=band.mean if band else (),
        confidence_band=(band.confidence_lower, band.confidence_upper) if band else None,
        prediction_band=(band.prediction_lower, band.prediction_upper) if band else None,
        tolerance_upper=band.tolerance_upper if band else (),
        highest_grid=peak_band.speed_rpm if peak_band else (),
        highest_tolerance_upper=peak_band.tolerance_upper if peak_band else (),
        band_label=f"fit, {level} confidence and prediction bands",
        tolerance_label="tolerance bound",
        permissible=bound.speed_rpm,
        permissible_label="permissible" + (" (provisional)" if bound.provisional else ""),
        # never "tolerance bound" for a speed that stands on a tested speed
        permissible_suffix=(" (capped at a tested speed)"
                            if bound.basis == "capped_at_tested_speed" else ""),
        operating=region.operating_speed_rpm,
        energy_model=None if energy is None else energy.motor_speed_rpm,  # None: no actuator
        unit=speed_axis.unit(),
        axis_label=("contact speed of the robot at the contact point [mm/s]"
                    if speed_axis.is_contact() else
                    "motor speed at contact (lower of commanded and measured) [rpm]"),
    ))
