"""The report's figures, drawn by matplotlib as inline SVG text.

Every function takes numbers the analysis already computed and returns an SVG document as a
string; none of them fits, filters or integrates anything (renderers never recompute).

Reproducible output: matplotlib writes random ids and the current date into SVG unless
``svg.hashsalt`` is fixed and ``metadata={"Date": None}``. Each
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


def figure_svg(figure: Figure, figure_id: str, *, tight: bool = True) -> str:
    """Serialise ``figure`` to deterministic SVG text without the XML prologue.

    ``tight=False`` for a figure laid out by hand (:func:`fixed_figure`): the tight bounding
    box and a layout engine each draw the whole figure once more (most of a figure's time)."""
    buffer = io.StringIO()
    with _rc_context({**_RC, "svg.hashsalt": f"iso15066-report:{figure_id}"}):
        figure.savefig(buffer, format="svg", metadata={"Date": None},
                       bbox_inches="tight" if tight else None)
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


def fixed_figure(width_in: float, height_in: float, margins_in: tuple[float, float, float,
                                                                    float]) -> Figure:
    """A figure of one axes with fixed margins (left, right, bottom, top) [in]: no layout
    engine, drawn once (see :func:`figure_svg`)."""
    from matplotlib.figure import Figure

    left, right, bottom, top = margins_in
    figure = Figure(figsize=(width_in, height_in))
    figure.subplots_adjust(left=left / width_in, right=1 - right / width_in,
                           bottom=bottom / height_in, top=1 - top / height_in)
    return figure


def _figure(height_in: float) -> Figure:
    from matplotlib.figure import Figure

    return Figure(figsize=(_FIGURE_WIDTH_IN, height_in), layout="constrained")


_F = TypeVar("_F", bound=Callable[..., str])


def in_report_style(function: _F) -> _F:
    """Build the whole figure under the report's rcParams (axes read them when created)."""

    @functools.wraps(function)
    def wrapper(*args: Any, **kwargs: Any) -> str:
        with _rc_context(_RC):
            return function(*args, **kwargs)

    return wrapper  # type: ignore[return-value]


def mathtext_literal(text: str) -> str:
    """Text from a log printed as it is: a ``$`` would otherwise start matplotlib mathtext.

    Parameters
    ----------
    text : str
        A title or label taken from the inputs (a trial id, a region's name).

    Returns
    -------
    str
        ``text`` with every ``$`` escaped.

    >>> print(mathtext_literal("cost $5"))
    cost \\$5
    """
    return text.replace("$", r"\$")


def none_as_nan(values: Sequence[float | None]) -> list[float]:
    """A series with missing values (None) as matplotlib draws it: a gap at each NaN.

    Parameters
    ----------
    values : sequence of float or None
        The series, in its own unit.

    Returns
    -------
    list of float
        The same values as floats, None as NaN.

    >>> none_as_nan([1, None, 2.5])
    [1.0, nan, 2.5]
    """
    return [math.nan if v is None else float(v) for v in values]


@deferrable
@in_report_style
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
    figure = fixed_figure(_FIGURE_WIDTH_IN, 2.2, (0.6, 0.15, 0.45, 0.3))
    axes = figure.add_subplot()
    axes.plot(none_as_nan(t), none_as_nan(measured), color=_MEASURED,
              label="measured (force x lever arm)")
    colours = {"simple": _SIMPLE, "hosm": _HOSM}
    labels = {"simple": "simple DOB, Eq. 18", "hosm": "HOSM DOB, Eq. 19-20"}
    for name, values in estimates.items():
        axes.plot(none_as_nan(t), none_as_nan(values), color=colours.get(name, "#777777"),
                  linestyle="--" if name == "simple" else "-", label=labels.get(name, name))
    axes.set_xlabel("time [s]")
    axes.set_ylabel("load-side torque [N m]")
    axes.set_title(mathtext_literal(title))
    axes.legend(loc="upper right", frameon=True, framealpha=0.9)
    return figure_svg(figure, figure_id, tight=False)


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
    figure = fixed_figure(_FIGURE_WIDTH_IN, 3.4, (0.65, 0.15, 1.15, 0.3))
    axes = figure.add_subplot()
    styles = {"forward": "--", "backward": "-"}
    forward_colours = ["#fdae6b", "#e6550d", "#a63603", "#7f2704"]
    backward_colours = ["#9ecae1", "#3182bd", "#08519c", "#08306b"]
    counts = {"forward": 0, "backward": 0}
    for kind, label, bandwidth in curves:
        palette = forward_colours if kind == "forward" else backward_colours
        colour = palette[counts[kind] % len(palette)]
        counts[kind] += 1
        axes.plot(none_as_nan(gear_ratios), none_as_nan(bandwidth), linestyle=styles.get(kind, "-"),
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
    figure.legend(loc="lower center", bbox_to_anchor=(0.5, 0.0), ncols=3, frameon=False)
    return figure


def _plain_log_labels(axes: Any) -> None:
    """Log-axis tick labels as plain numbers ("200", "1000") instead of mathtext ("2 x 10^2"):
    the same ticks, and no mathtext parsing, which took most of this figure's drawing time
    (start-up budget of a report)."""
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
    return figure_svg(bandwidth_figure(gear_ratios=gear_ratios, curves=curves,
                                    design_gear_ratio=design_gear_ratio), figure_id, tight=False)


@deferrable
def pressure_heat_map_svg(*, figure_id: str, title: str, values: Sequence[Sequence[float]],
                          cell_size_mm: float, limit_n_per_cm2: float | None = None,
                          limit_label: str = "transient limit") -> str:
    """A pressure map [N/cm^2] as a heat map: the map one embedded PNG image, the colour bar
    vector in :data:`.heat_map_svg.PRESSURE_LEVELS` steps up to the pressure limit the contact is judged at
    when given (the darkest step means at the limit and above it); ``limit_label`` names that
    limit on the colour bar (``"quasi-static limit"`` for the head). Written as SVG text by
    :mod:`.heat_map_svg`, without matplotlib (a twentieth of its time)."""
    from .heat_map_svg import heat_map_svg

    return heat_map_svg(figure_id=figure_id, title=title, values=values,
                        cell_size_mm=cell_size_mm, limit_n_per_cm2=limit_n_per_cm2,
                        limit_label=limit_label)

