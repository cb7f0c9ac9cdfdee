"""Figures recorded while a view is built and drawn after (report/figure_pool.py): the same
text as drawn when called, each figure in its place, drawn in this process."""

from __future__ import annotations

import os
import warnings

from iso15066_report.report import figure_pool, figures

PARENT = os.getpid()


@figure_pool.deferrable
def _whose(name: str) -> str:
    """A 'figure' saying which process drew it."""
    return f"<svg>{name} drawn by {'parent' if os.getpid() == PARENT else 'child'}</svg>"


@figure_pool.deferrable
def _warns(name: str) -> str:
    warnings.warn(f"{name}: tight layout not applied", UserWarning)
    return f"<svg>{name}</svg>"


def _page(function, names):
    """A 'view' of figures and the text a template makes of it."""
    view, fill = figure_pool.drawn_in_parallel(lambda: [function(n) for n in names])
    return fill(" | ".join(view), str.upper), view


def test_recorded_figures_are_drawn_here_and_put_in_their_places():
    # No child process: forking next to threads is unsafe and bought nothing (issue 24).
    text, view = _page(_whose, ["a", "b", "c", "d"])
    assert all(v.startswith("<!--figure ") for v in view)  # placeholders while recording
    assert text == ("<SVG>A DRAWN BY PARENT</SVG> | <SVG>B DRAWN BY PARENT</SVG> | "
                    "<SVG>C DRAWN BY PARENT</SVG> | <SVG>D DRAWN BY PARENT</SVG>")
    assert _whose("e") == "<svg>e drawn by parent</svg>"  # outside: drawn when called


def test_the_figures_warnings_are_raised_here():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        _page(_warns, ["a", "b"])
    assert sorted(str(w.message) for w in caught) == ["a: tight layout not applied",
                                                      "b: tight layout not applied"]


def test_real_figures_are_the_svg_drawn_when_called():
    # matplotlib salts a figure's ids with its own id: the SVG does not depend on what the
    # process drew before, so recording and drawing later changes no byte.
    def two_figures():
        return [figures.pressure_heat_map_svg(
                    figure_id=f"map-{k}", title="pad", values=[[0.0, 10.0], [20.0, 30.0]],
                    cell_size_mm=2.0, limit_n_per_cm2=40.0)
                for k in range(2)]

    drawn_here = [figures.pressure_heat_map_svg.__wrapped__(
        figure_id=f"map-{k}", title="pad", values=[[0.0, 10.0], [20.0, 30.0]],
        cell_size_mm=2.0, limit_n_per_cm2=40.0) for k in range(2)]
    view, fill = figure_pool.drawn_in_parallel(two_figures)
    assert [fill(v) for v in view] == drawn_here
    assert drawn_here[0].startswith("<svg") and drawn_here[0] != drawn_here[1]
