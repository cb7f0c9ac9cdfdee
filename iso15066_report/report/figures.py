"""The report's figures, drawn by matplotlib as inline SVG text.

Every function takes numbers the analysis already computed and returns an SVG document as a
string; none of them fits, filters or integrates anything (renderers never recompute).

Reproducible output: matplotlib writes random ids and the current date into SVG unless
``svg.hashsalt`` is fixed and ``metadata={"Date": None}`` (DESIGN.md, "Library facts"). Each
figure gets its own salt, so two figures inlined in the same HTML page never share an id.
Text stays text (``svg.fonttype = "none"``) so it is searchable in the HTML and extractable from
the PDF.
"""

from __future__ import annotations

import functools
import io
import math
import re
from typing import TYPE_CHECKING, Any, Callable, Sequence, TypeVar

from .figure_pool import deferrable

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def _rc_context(rc: dict[str, Any]) -> Any:
    """``matplotlib.rc_context``; matplotlib is imported when a figure is drawn, not before
    (start-up time of commands that draw none)."""
    import matplotlib

    return matplotlib.rc_context(rc)

#: Verdict colours of the report (colour-blind safe pair plus grey), the same as the CSS.
VERDICT_COLOURS = {"PASS": "#1b7837", "FAIL": "#b2182b", "NOT ASSESSED": "#6b6b6b"}
_MEASURED = "#000000"
_SIMPLE = "#e08214"
_HOSM = "#2166ac"
_FIGURE_WIDTH_IN = 6.6  # fits the A4 text width (170 mm) of the PDF


_RC = {
    "svg.fonttype": "none",
    "font.family": "DejaVu Sans",
    "font.size": 8.5,
    "axes.titlesize": 9.0,
    "axes.labelsize": 8.5,
    "legend.fontsize": 7.5,
    "xtick.labelsize": 7.5,
    "ytick.labelsize": 7.5,
    "axes.grid": True,
    "grid.color": "#d9d9d9",
    "grid.linewidth": 0.5,
    "lines.linewidth": 1.2,
    "svg.image_inline": True,
}


def _to_svg(figure: Figure, figure_id: str) -> str:
    """Serialise ``figure`` to deterministic SVG text without the XML prologue."""
    buffer = io.StringIO()
    with _rc_context({**_RC, "svg.hashsalt": f"iso15066-report:{figure_id}"}):
        figure.savefig(buffer, format="svg", metadata={"Date": None}, bbox_inches="tight")
    text = buffer.getvalue()
    # Drop the XML declaration and DOCTYPE: the SVG is inlined into an HTML5 document.
    start = text.find("<svg")
    text = text[start:]
    # The RDF metadata block names matplotlib's web site: not needed inline.
    text = re.sub(r"<metadata>.*?</metadata>\s*", "", text, count=1, flags=re.DOTALL)
    # matplotlib numbers its group ids per figure (figure_1, axes_1, ...): prefix every id and
    # every reference with the figure id so several figures can share one HTML page.
    prefix = f"{figure_id}-"
    text = re.sub(r'\bid="([^"]+)"', lambda m: f'id="{prefix}{m.group(1)}"', text)
    text = re.sub(r"url\(#([^)]+)\)", lambda m: f"url(#{prefix}{m.group(1)})", text)
    text = re.sub(r'href="#([^"]+)"', lambda m: f'href="#{prefix}{m.group(1)}"', text)
    # Scale with the page: keep the viewBox, let CSS set the width.
    text = re.sub(r'<svg([^>]*?) width="[^"]*" height="[^"]*"', r"<svg\1", text, count=1)
    return text.replace("<svg ", f'<svg class="figure" role="img" aria-label="{figure_id}" ', 1)


def _figure(height_in: float) -> Figure:
    from matplotlib.figure import Figure

    return Figure(figsize=(_FIGURE_WIDTH_IN, height_in), layout="constrained")


_F = TypeVar("_F", bound=Callable[..., str])


def _styled(function: _F) -> _F:
    """Build the whole figure under the report's rcParams (axes read them when created)."""

    @functools.wraps(function)
    def wrapper(*args: Any, **kwargs: Any) -> str:
        with _rc_context(_RC):
            return function(*args, **kwargs)

    return wrapper  # type: ignore[return-value]


def _literal(text: str) -> str:
    """Text from a log printed as it is: a ``$`` would otherwise start matplotlib mathtext."""
    return text.replace("$", r"\$")


def _finite(values: Sequence[float | None]) -> list[float]:
    return [math.nan if v is None else float(v) for v in values]


@deferrable
@_styled
def force_speed_svg(
    *,
    figure_id: str,
    region_name: str,
    speeds_rpm: Sequence[float],
    peak_forces: Sequence[float],
    verdicts: Sequence[str],
    grid_rpm: Sequence[float],
    fit_mean: Sequence[float],
    confidence_band: tuple[Sequence[float], Sequence[float]] | None,
    prediction_band: tuple[Sequence[float], Sequence[float]] | None,
    transient_limit: float,
    allowed_speed_rpm: float | None,
    conservative_speed_rpm: float | None,
    energy_model_speed_rpm: float | None,
    fit_label: str,
    limit_label: str = "transient limit",
    confidence_level: float,
    other_fit: tuple[str, Sequence[float], Sequence[float]] | None = None,
    tolerance_upper: Sequence[float] = (),
    tolerance_speed_rpm: float | None = None,
    tolerance_label: str = "",
    permissible_label: str = "permissible (tolerance bound)",
    reimpact_speeds_rpm: Sequence[float] = (),
    reimpact_forces: Sequence[float] = (),
    reimpact_verdicts: Sequence[str] = (),
    operating_speed_rpm: float | None = None,
    highest_speeds_rpm: Sequence[float] = (),
    highest_forces: Sequence[float] = (),
    highest_verdicts: Sequence[str] = (),
    highest_tolerance_upper: Sequence[float] = (),
    highest_grid_rpm: Sequence[float] = (),
) -> str:
    """Peak force against motor speed at contact (the fit's axis) for one body region.

    Parameters
    ----------
    figure_id : str
        Unique id of the figure in the report (also its SVG salt).
    region_name : str
        Printed in the title.
    speeds_rpm, peak_forces : sequence of float
        [rpm], [N] one point per trial: its first impact (the fit's data).
    verdicts : sequence of str
        ``"PASS"``/``"FAIL"``/``"NOT ASSESSED"`` per point (colours and shapes the markers;
        a measured peak whose trial is NOT ASSESSED is in the fit, so it is drawn too).
    grid_rpm, fit_mean : sequence of float
        [rpm], [N] the chosen fit evaluated on the analysis' speed grid.
    confidence_band, prediction_band : (lower, upper) or None
        [N] bands on the same grid.
    transient_limit : float
        [N] the region's transient force limit, drawn as a horizontal line.
    allowed_speed_rpm, conservative_speed_rpm, energy_model_speed_rpm : float or None
        [rpm] speeds marked by vertical lines when they exist.
    fit_label : str
        Legend text of the fitted line (e.g. ``"OLS through origin"``).
    confidence_level : float
        [-] e.g. 0.9, for the legend.
    other_fit : (label, grid [rpm], mean [N]), optional
        The model that was not chosen, drawn thin and grey for comparison.
    tolerance_upper : sequence of float
        [N] the upper tolerance bound on the grid (drawn as a line when given).
    tolerance_speed_rpm : float or None
        [rpm] where it reaches the limit: the region's permissible speed (None: not drawn).
    tolerance_label : str
        Its level in words, e.g. ``"95 % of contacts, 90 % confidence"``.
    permissible_label : str
        The legend's words for the line at ``tolerance_speed_rpm`` (the region's permissible
        speed; "provisional" when it stands on incomplete data).
    reimpact_speeds_rpm, reimpact_forces, reimpact_verdicts : sequence
        [rpm], [N], verdict of each later impact (re-impacts): open triangles, not in the fit.
    operating_speed_rpm : float or None
        [rpm] the application's operating speed (the verdict is about it), when given.
    highest_speeds_rpm, highest_forces, highest_verdicts : sequence
        [rpm], [N], verdict of each trial's highest peak (the second response, issue 22):
        open circles.
    highest_tolerance_upper : sequence of float
        [N] the highest-peak line's upper tolerance bound on ``highest_grid_rpm`` [rpm]
        (dashed).
    """
    figure = _figure(2.8)
    axes = figure.add_subplot()
    percent = f"{confidence_level * 100:.0f} %"
    grid = _finite(grid_rpm)
    one_sided = f"{(1 - (1 - confidence_level) / 2) * 100:g} %"
    if prediction_band is not None:
        axes.fill_between(grid, _finite(prediction_band[0]), _finite(prediction_band[1]),
                          color="#9ecae1", alpha=0.35, linewidth=0,
                          label=f"two-sided {percent} prediction band")
    if confidence_band is not None:
        axes.fill_between(grid, _finite(confidence_band[0]), _finite(confidence_band[1]),
                          color="#3182bd", alpha=0.35, linewidth=0,
                          label=f"two-sided {percent} confidence band")
    if len(grid) and len(tolerance_upper):
        axes.plot(grid, _finite(tolerance_upper), color="#e31a1c", linewidth=1.0,
                  label=f"upper tolerance bound ({tolerance_label})")
    if len(highest_grid_rpm) and len(highest_tolerance_upper):
        axes.plot(_finite(highest_grid_rpm), _finite(highest_tolerance_upper), color="#e31a1c", linewidth=1.0,
                  linestyle=(0, (3, 2)), label=f"upper tolerance bound, highest peaks")
    if len(grid) and len(fit_mean):
        axes.plot(grid, _finite(fit_mean), color="#08519c", label=fit_label)
    if other_fit is not None and len(other_fit[1]):
        axes.plot(_finite(other_fit[1]), _finite(other_fit[2]), color="#7f7f7f",
                  linestyle=(0, (4, 2)), linewidth=0.9, label=f"{other_fit[0]} (not chosen)")
    axes.axhline(transient_limit, color=VERDICT_COLOURS["FAIL"], linestyle="--", linewidth=1.0,
                 label=f"{limit_label} {transient_limit:.0f} N")
    for verdict, marker in (("PASS", "o"), ("FAIL", "X"), ("NOT ASSESSED", "s")):
        xs = [s for s, v in zip(speeds_rpm, verdicts) if v == verdict]
        ys = [f for f, v in zip(peak_forces, verdicts) if v == verdict]
        if xs:
            axes.scatter(xs, ys, s=16, marker=marker, color=VERDICT_COLOURS[verdict], zorder=3,
                         label=f"first impact, {verdict.lower()}")
    for verdict in ("PASS", "FAIL", "NOT ASSESSED"):
        xs = [s for s, v in zip(highest_speeds_rpm, highest_verdicts) if v == verdict]
        ys = [f for f, v in zip(highest_forces, highest_verdicts) if v == verdict]
        if xs:
            axes.scatter(xs, ys, s=30, marker="o", facecolors="none",
                         edgecolors=VERDICT_COLOURS[verdict], linewidths=0.9, zorder=3,
                         label=f"highest peak, {verdict.lower()}")
    for verdict in ("PASS", "FAIL", "NOT ASSESSED"):
        xs = [s for s, v in zip(reimpact_speeds_rpm, reimpact_verdicts) if v == verdict]
        ys = [f for f, v in zip(reimpact_forces, reimpact_verdicts) if v == verdict]
        if xs:
            axes.scatter(xs, ys, s=22, marker="^", facecolors="none",
                         edgecolors=VERDICT_COLOURS[verdict], linewidths=0.9, zorder=3,
                         label=f"re-impact (not fitted), {verdict.lower()}")
    markers = (
        (tolerance_speed_rpm, "-", "#e31a1c", permissible_label),
        (allowed_speed_rpm, "-", "#08519c", "fit reaches limit"),
        (conservative_speed_rpm, ":", "#6a3d9a", f"one-sided {one_sided} prediction bound"),
        (energy_model_speed_rpm, "-.", "#33a02c", "energy model Eq. 1-3"),
        (operating_speed_rpm, (0, (1, 1)), "#000000", "operating speed"),
    )
    for speed, style, colour, label in markers:
        if speed is not None and math.isfinite(speed):
            axes.axvline(speed, color=colour, linestyle=style, linewidth=1.1,
                         label=f"{label}: {speed:.0f} rpm")
    axes.set_xlabel("motor speed at contact (lower of commanded and measured) [rpm]")
    axes.set_ylabel("peak contact force [N]")
    axes.set_title(_literal(f"{region_name}: peak force against speed"))
    axes.set_xlim(left=0.0)
    axes.set_ylim(bottom=0.0)
    figure.legend(loc="outside lower center", ncols=3, frameon=False)
    return _to_svg(figure, figure_id)


@deferrable
@_styled
def observer_comparison_svg(
    *,
    figure_id: str,
    title: str,
    t: Sequence[float],
    measured: Sequence[float],
    estimates: dict[str, Sequence[float]],
) -> str:
    """Measured contact torque against the observers' estimates for one impact.

    Parameters
    ----------
    t : sequence of float
        [s] time from the impact's onset (or the trace's own origin).
    measured : sequence of float
        [N m] measured contact torque (force x lever arm).
    estimates : dict of str to sequence of float
        [N m] observer name (``"simple"``, ``"hosm"``) to its load-side estimate.
    """
    figure = _figure(2.2)
    axes = figure.add_subplot()
    axes.plot(_finite(t), _finite(measured), color=_MEASURED, label="measured (force x lever arm)")
    colours = {"simple": _SIMPLE, "hosm": _HOSM}
    labels = {"simple": "simple DOB, Eq. 18", "hosm": "HOSM DOB, Eq. 19-20"}
    for name, values in estimates.items():
        axes.plot(_finite(t), _finite(values), color=colours.get(name, "#777777"),
                  linestyle="--" if name == "simple" else "-", label=labels.get(name, name))
    axes.set_xlabel("time [s]")
    axes.set_ylabel("load-side torque [N m]")
    axes.set_title(_literal(title))
    axes.legend(loc="upper right", frameon=True, framealpha=0.9)
    return _to_svg(figure, figure_id)


def bandwidth_figure(
    *,
    gear_ratios: Sequence[float],
    curves: Sequence[tuple[str, str, Sequence[float]]],
    design_gear_ratio: float | None = None,
) -> Figure:
    """Forward and backward drive bandwidth against gear ratio (the paper's Figure 3).

    Parameters
    ----------
    gear_ratios : sequence of float
        [-] the x axis (log scale).
    curves : sequence of (kind, label, bandwidth)
        ``kind`` is ``"forward"`` or ``"backward"``; ``bandwidth`` [rad/s] on ``gear_ratios``.
    design_gear_ratio : float, optional
        [-] the actuator's own gear ratio, marked by a vertical line.
    """
    with _rc_context(_RC):
        return _bandwidth_figure(gear_ratios, curves, design_gear_ratio)


def _bandwidth_figure(gear_ratios: Sequence[float],
                      curves: Sequence[tuple[str, str, Sequence[float]]],
                      design_gear_ratio: float | None) -> Figure:
    figure = _figure(3.0)
    axes = figure.add_subplot()
    styles = {"forward": "--", "backward": "-"}
    forward_colours = ["#fdae6b", "#e6550d", "#a63603", "#7f2704"]
    backward_colours = ["#9ecae1", "#3182bd", "#08519c", "#08306b"]
    counts = {"forward": 0, "backward": 0}
    for kind, label, bandwidth in curves:
        palette = forward_colours if kind == "forward" else backward_colours
        colour = palette[counts[kind] % len(palette)]
        counts[kind] += 1
        axes.plot(_finite(gear_ratios), _finite(bandwidth), linestyle=styles.get(kind, "-"),
                  color=colour, label=f"{kind}, {label}")
    if design_gear_ratio is not None:
        axes.axvline(design_gear_ratio, color="#444444", linestyle=":", linewidth=0.9,
                     label=f"this actuator, i = {design_gear_ratio:g}")
    axes.set_xscale("log")
    axes.set_yscale("log")
    _plain_log_labels(axes)
    axes.set_xlabel("gear ratio i [-]")
    axes.set_ylabel("bandwidth [rad/s]")
    axes.set_title("Forward and backward drive bandwidth (Eq. 12-15, Figure 3)")
    figure.legend(loc="outside lower center", ncols=3, frameon=False)
    return figure


def _plain_log_labels(axes: Any) -> None:
    """Log-axis tick labels as plain numbers ("200", "1000") instead of mathtext ("2 x 10^2"):
    the same ticks, and no mathtext parsing, which took most of this figure's drawing time
    (start-up budget of a report, issue 13)."""
    from matplotlib.ticker import LogFormatter

    for axis in (axes.xaxis, axes.yaxis):
        axis.set_major_formatter(LogFormatter(labelOnlyBase=False))
        axis.set_minor_formatter(LogFormatter(labelOnlyBase=False, minor_thresholds=(1, 0.4)))


@deferrable
def bandwidth_svg(
    *,
    figure_id: str,
    gear_ratios: Sequence[float],
    curves: Sequence[tuple[str, str, Sequence[float]]],
    design_gear_ratio: float | None = None,
) -> str:
    """:func:`bandwidth_figure` as inline SVG text (``figure_id`` salts its ids)."""
    return _to_svg(bandwidth_figure(gear_ratios=gear_ratios, curves=curves,
                                    design_gear_ratio=design_gear_ratio), figure_id)


@deferrable
@_styled
def pressure_heat_map_svg(*, figure_id: str, title: str, values: Sequence[Sequence[float]],
                          cell_size_mm: float, limit_n_per_cm2: float | None = None,
                          limit_label: str = "transient limit") -> str:
    """A pressure map [N/cm^2] as a heat map (vector quads, so the SVG is deterministic), the
    colour scale up to the pressure limit the contact is judged at when given, so red means
    near the limit; ``limit_label`` names that limit on the colour bar (``"quasi-static
    limit"`` for the head under the default head_transient_limit)."""
    import numpy as np

    data = np.asarray(values, dtype=float)
    figure = _figure(3.0)
    ax = figure.add_subplot(1, 1, 1)
    rows, cols = data.shape
    x = np.arange(cols + 1) * cell_size_mm
    y = np.arange(rows + 1) * cell_size_mm
    top = limit_n_per_cm2 if limit_n_per_cm2 else (float(data.max()) or 1.0)
    mesh = ax.pcolormesh(x, y, data, cmap="inferno_r", vmin=0.0, vmax=top, shading="flat",
                         rasterized=False)
    ax.set_aspect("equal")
    ax.grid(False)
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(title)
    bar = figure.colorbar(mesh, ax=ax, fraction=0.046, pad=0.04)
    bar.set_label("pressure [N/cm\u00b2]" + (f"\nscale: {limit_label}, "
                                               f"{limit_n_per_cm2:.0f} N/cm\u00b2"
                                               if limit_n_per_cm2 else ""))
    return _to_svg(figure, figure_id)
