"""Peak force against speed for one contact point: the figure of the certificate and of the
engineering report, read at a glance.

- Each trial's first impact (the fit's data) filled, its highest re-impact open; every marker
  has the colour of its own impact's verdict, so a trial that fails on a re-impact shows a red
  open marker above the limit and a green filled one under it (never a "failing first impact"
  under the line).
- The chosen fit with its confidence and prediction bands as one legend entry, the upper
  tolerance bound of the first impacts (solid) and of the highest peaks (dashed: each trial's
  highest peak is the second response) as another, the limit: at most six entries,
  outside the axes.
- x is the speed the fit takes: per trial the lower of the commanded and the measured contact
  speed.
- The x axis covers the tested speeds, the permissible and the operating speed; the
  energy-model speed is a marked number at the edge when it lies beyond them.
- The permissible speed a solid red line, the operating speed a dashed black one, each named
  above the axes (never over the data).
"""

from __future__ import annotations

import math
from typing import Any, Sequence

from .figure_pool import deferrable
from .figures import (VERDICT_COLOURS, none_as_nan, mathtext_literal, figure_svg, fixed_figure,
                      in_report_style)

Point = tuple[float, float, str]  # speed [rpm or the campaign's unit], force [N], verdict

_FIT = "#08519c"
_BOUND = "#e31a1c"
_GREY = "#4d4d4d"


def _colour(verdict: str) -> str:
    """The colour of a verdict's marker (NOT ASSESSED's for one without its own)."""
    return VERDICT_COLOURS.get(verdict, VERDICT_COLOURS["NOT ASSESSED"])


def _x_range(first: Sequence[Point], highest: Sequence[Point],
             speeds: Sequence[float | None]) -> float:
    """The x axis's right end: 8 % beyond the highest tested or marked speed."""
    shown = [p[0] for p in (*first, *highest)] + [s for s in speeds
                                                   if s is not None and math.isfinite(s)]
    return 1.08 * max(shown) if shown else 1.0


@deferrable
@in_report_style
def contact_speed_svg(
    *,
    figure_id: str,
    title: str,
    first: Sequence[Point],
    highest: Sequence[Point],
    limit: float,
    limit_label: str,
    grid: Sequence[float] = (),
    fit_mean: Sequence[float] = (),
    confidence_band: tuple[Sequence[float], Sequence[float]] | None = None,
    prediction_band: tuple[Sequence[float], Sequence[float]] | None = None,
    tolerance_upper: Sequence[float] = (),
    highest_grid: Sequence[float] = (),
    highest_tolerance_upper: Sequence[float] = (),
    band_label: str = "",
    tolerance_label: str = "",
    permissible: float | None = None,
    permissible_label: str = "permissible",
    permissible_suffix: str = "",
    operating: float | None = None,
    energy_model: float | None = None,
    unit: str = "rpm",
    axis_label: str = "motor speed at contact (lower of commanded and measured) [rpm]",
) -> str:
    """The figure as inline SVG text (see the module docstring).

    Parameters
    ----------
    first, highest : sequence of (speed, force [N], verdict)
        Each trial's first impact, and the highest of its re-impacts (trials that have one).
    limit : float
        [N] the limit the contact point is judged against, drawn dashed red.
    grid, fit_mean, confidence_band, prediction_band, tolerance_upper : sequences
        The chosen fit on its grid (empty: no fit drawn).
    highest_grid, highest_tolerance_upper : sequences
        The highest-peak line's upper tolerance bound on its grid, dashed (empty: none).
    permissible_suffix : str
        Printed after the permissible speed's number (e.g. the rule that caps it).
    permissible, operating, energy_model : float or None
        Speeds marked by vertical lines (the energy model's by a number when off the axis).
    """
    right = _x_range(first, highest, (permissible, operating))
    rows = _label_rows(permissible, operating, right)
    # the speed lines are named above the axes, never over the data: one row of names, two
    # when the speeds are too close for both on one
    top_margin = 0.25 + 0.13 * max(rows.values(), default=-1) + 0.13
    figure = fixed_figure(4.6, 2.5 + top_margin - 0.25, (0.5, 0.12, 0.86, top_margin))
    axes = figure.add_subplot()
    xs = none_as_nan(grid)
    handles: list[object] = []
    labels: list[str] = []
    if xs and fit_mean:
        _draw_fit(axes, xs, fit_mean, confidence_band, prediction_band, band_label or "fit",
                  handles, labels)
    _draw_tolerance_bounds(axes, xs, tolerance_upper, highest_grid, highest_tolerance_upper,
                           tolerance_label or "upper tolerance bound", handles, labels)
    _draw_limit(axes, limit, limit_label, handles, labels)
    _draw_impacts(axes, first, highest, handles, labels)
    # the markers' colours (green passes, red fails its limit) are the caption's: the legend
    # stays at six entries
    _speed_lines(axes, permissible, permissible_label, permissible_suffix, operating,
                 energy_model, right, unit, rows)
    forces = [p[1] for p in (*first, *highest)]
    top = max([limit, *forces]) * 1.15 if forces else limit * 1.15
    axes.set_xlim(0.0, right)
    axes.set_ylim(0.0, top)
    axes.set_xlabel(axis_label)
    axes.set_ylabel("peak contact force [N]")
    axes.set_title(mathtext_literal(title), pad=4.0 + 9.5 * (max(rows.values(), default=-1) + 1))
    figure.legend(handles, labels, loc="lower center", bbox_to_anchor=(0.5, 0.0), ncols=2,
                  frameon=False, fontsize=6.5)
    return figure_svg(figure, figure_id, tight=False)


def _draw_fit(axes: Any, xs: list[float], fit_mean: Sequence[float],
              confidence_band: tuple[Sequence[float], Sequence[float]] | None,
              prediction_band: tuple[Sequence[float], Sequence[float]] | None, label: str,
              handles: list[object], labels: list[str]) -> None:
    """The chosen fit's mean force [N] on its grid, over its prediction and confidence bands;
    the three are one legend entry."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    if prediction_band is not None:
        axes.fill_between(xs, none_as_nan(prediction_band[0]), none_as_nan(prediction_band[1]),
                          color="#c6dbef", linewidth=0)
    if confidence_band is not None:
        axes.fill_between(xs, none_as_nan(confidence_band[0]), none_as_nan(confidence_band[1]),
                          color="#6baed6", alpha=0.6, linewidth=0)
    axes.plot(xs, none_as_nan(fit_mean), color=_FIT, linewidth=1.2)
    handles.append((Patch(color="#c6dbef"), Patch(color="#6baed6"),
                    Line2D([], [], color=_FIT)))
    labels.append(label)


def _draw_tolerance_bounds(axes: Any, xs: list[float], tolerance_upper: Sequence[float],
                           highest_grid: Sequence[float],
                           highest_tolerance_upper: Sequence[float], label: str,
                           handles: list[object], labels: list[str]) -> None:
    """The upper tolerance bounds [N]: of the first impacts solid on the fit's grid, of the
    highest peaks dashed on theirs (each drawn only when given)."""
    from matplotlib.lines import Line2D

    solid = Line2D([], [], color=_BOUND, linewidth=1.0)
    dashed = Line2D([], [], color=_BOUND, linewidth=1.0, linestyle=(0, (3, 2)))
    drawn_first = bool(xs and tolerance_upper)
    drawn_highest = bool(highest_grid and highest_tolerance_upper)
    if drawn_first:
        axes.plot(xs, none_as_nan(tolerance_upper), color=_BOUND, linewidth=1.0)
    if drawn_highest:
        axes.plot(none_as_nan(highest_grid), none_as_nan(highest_tolerance_upper), color=_BOUND,
                  linewidth=1.0, linestyle=(0, (3, 2)))
    if drawn_first:
        handles.append(solid)
        labels.append(f"{label}, first impacts")
    if drawn_highest:
        handles.append(dashed)
        labels.append(f"{label}, highest peaks")


def _draw_limit(axes: Any, limit: float, limit_label: str, handles: list[object],
                labels: list[str]) -> None:
    """The force limit [N] the contact point is judged against, dashed red."""
    from matplotlib.lines import Line2D

    axes.axhline(limit, color=VERDICT_COLOURS["FAIL"], linestyle="--", linewidth=1.0)
    handles.append(Line2D([], [], color=VERDICT_COLOURS["FAIL"], linestyle="--"))
    labels.append(f"{limit_label} {limit:.0f} N")


def _draw_impacts(axes: Any, first: Sequence[Point], highest: Sequence[Point],
                  handles: list[object], labels: list[str]) -> None:
    """Each trial's first impact filled and its highest re-impact open, each marker in the
    colour of its own impact's verdict."""
    from matplotlib.lines import Line2D

    if first:
        axes.scatter([p[0] for p in first], [p[1] for p in first], s=18, zorder=4,
                     c=[_colour(p[2]) for p in first], marker="o", linewidths=0)
        handles.append(Line2D([], [], marker="o", linestyle="", color=_GREY))
        labels.append("first impact (fitted)")
    if highest:
        axes.scatter([p[0] for p in highest], [p[1] for p in highest], s=26, zorder=4,
                     marker="^", facecolors="none",
                     edgecolors=[_colour(p[2]) for p in highest], linewidths=1.0)
        handles.append(Line2D([], [], marker="^", linestyle="", markerfacecolor="none",
                              color=_GREY))
        labels.append("highest re-impact of the trial")


def _label_rows(permissible: float | None, operating: float | None, right: float
                ) -> dict[str, int]:
    """The row above the axes each speed line is named in (0 next to the axes)."""
    shown = {name: speed for name, speed in (("permissible", permissible),
                                             ("operating", operating))
             if speed is not None and math.isfinite(speed)}
    rows = {name: 0 for name in shown}
    if len(shown) == 2 and abs(shown["permissible"] - shown["operating"]) < 0.3 * right:
        rows["operating"] = 1
    return rows


#: [in] the axes' width and the figure's margins beside it (left, right), and the width of
#: one character of the 7 pt speed names (DejaVu Sans: about 0.56 em)
_AXES_IN, _LEFT_IN, _RIGHT_IN, _CHAR_IN = 4.6 - 0.5 - 0.12, 0.5, 0.12, 7 * 0.56 / 72


def _side(fraction: float, characters: int) -> str:
    """Which way a speed's name runs from its line (``fraction`` of the axes' width): to the
    right where it fits before the figure's edge, else to the left, else centred.

    >>> _side(0.48, 29), _side(0.7, 40), _side(0.48, 47)
    ('left', 'right', 'center')
    """
    width = characters * _CHAR_IN
    if (1 - fraction) * _AXES_IN + _RIGHT_IN >= width:
        return "left"
    if fraction * _AXES_IN + _LEFT_IN >= width:
        return "right"
    return "center"


def _speed_lines(axes: object, permissible: float | None, permissible_label: str,
                 permissible_suffix: str, operating: float | None,
                 energy_model: float | None, right: float, unit: str,
                 rows: dict[str, int]) -> None:
    """The vertical speed lines, each named above the axes (in its row of ``rows``)."""
    lines = (("permissible", permissible, "-", _BOUND, 1.8, permissible_label,
              permissible_suffix),
             ("operating", operating, (0, (4, 2)), "#000000", 1.2, "operating", ""))
    for name, speed, style, colour, width, label, suffix in lines:
        if speed is None or not math.isfinite(speed):
            continue
        axes.axvline(speed, color=colour, linestyle=style, linewidth=width)  # type: ignore[attr-defined]
        text = f"{label} {speed:.0f} {unit}{suffix}"
        axes.annotate(  # type: ignore[attr-defined]
            text, xy=(speed, 1.0), xycoords=("data", "axes fraction"),
            xytext=(0, 1.5 + 9.5 * rows[name]), textcoords="offset points", fontsize=7,
            color=colour, va="bottom", ha=_side(speed / right, len(text)),
            annotation_clip=False)
    if energy_model is None or not math.isfinite(energy_model):
        return
    if energy_model <= right:
        # named along its own line (vertical, on its left): never across another speed line
        axes.axvline(energy_model, color="#33a02c", linestyle="-.", linewidth=0.9)  # type: ignore[attr-defined]
        axes.annotate(f"energy model {energy_model:.0f} {unit}", xy=(energy_model, 0.0),  # type: ignore[attr-defined]
                      xycoords=("data", "axes fraction"), xytext=(-2, 3),
                      textcoords="offset points", fontsize=6.5, color="#33a02c", ha="right",
                      va="bottom", rotation=90, zorder=5)
        return
    axes.annotate(f"energy model: {energy_model:.0f} {unit} (off scale) \u2192",  # type: ignore[attr-defined]
                  xy=(right, 0.0), xycoords=("data", "axes fraction"),
                  xytext=(-2, 3), textcoords="offset points", fontsize=7, color="#33a02c",
                  ha="right", va="bottom", zorder=5,
                  bbox={"facecolor": "#ffffff", "edgecolor": "none", "pad": 1.0})
