"""A pressure map as a heat map: one embedded PNG of the cells and a vector colour bar, written
as SVG text directly.

matplotlib drew the same figure in about 0.12 s of CPU (most of it laying out tick labels it
then wrote as text anyway); this module writes the few dozen SVG elements itself in a few
milliseconds: the map is one PNG image (each cell a block of whole pixels, nearest neighbour,
``origin`` at the lower left as the map's rows are read), the colour bar
:data:`PRESSURE_LEVELS` steps from 0 to the pressure limit the contact is judged at, and a
triangle above it for "at the limit and above". The colours are matplotlib's ``inferno_r``
at the steps matplotlib's ``BoundaryNorm(extend="max")`` gives them (the same figure as
before, and the colour-blind-safe sequential map it was). Text stays text (searchable,
extractable from the PDF) in the report's font.
"""

from __future__ import annotations

import base64
import io
import math
from html import escape
from typing import Sequence

#: Steps of the pressure map's colour scale (0 to the limit).
PRESSURE_LEVELS = 10
#: ``inferno_r`` at the centres of the ten steps (BoundaryNorm indices 0, 25, ..., 229 of 256)
#: and its colour for values above the top (index 256, the "over" colour): lightest for no
#: pressure, darkest at and above the limit.
STEP_COLOURS = ("#fcffa4", "#f6d746", "#fca50a", "#f37819", "#dd513a", "#bc3754", "#932667",
                "#6c186e", "#420a68", "#180c3c")
OVER_COLOUR = "#000004"
#: [pt] the figure's size (2.9 x 2.6 in, as before) and its plot box.
WIDTH, HEIGHT = 209.0, 187.0
_BOX = (34.0, 22.0, 116.0, 130.0)  # left, top, width, height
_BAR = (160.0, 28.0, 9.0, 124.0)  # left, top, width, height (below the "over" triangle)
_FONT = 'font-family="DejaVu Sans, sans-serif"'
#: The PNG's longer side at least this many pixels (cells become blocks of whole pixels).
_MIN_PIXELS = 256


def _nice_step(extent: float, most: int = 5) -> float:
    """The smallest of 1, 2, 2.5, 5 x 10^k giving at most ``most`` intervals over ``extent``.

    >>> _nice_step(28.0), _nice_step(100.0), _nice_step(7.0)
    (10.0, 20.0, 2.0)
    """
    if not extent > 0:
        return 1.0
    power = 10.0 ** math.floor(math.log10(extent / most))
    return next(m * power for m in (1.0, 2.0, 2.5, 5.0, 10.0) if extent / (m * power) <= most)


def _label(value: float) -> str:
    """A tick label: integers without a decimal point, else up to three significant digits."""
    return f"{value:.0f}" if abs(value - round(value)) < 1e-9 else f"{value:.3g}"


def _rgb(colour: str) -> tuple[int, int, int]:
    return int(colour[1:3], 16), int(colour[3:5], 16), int(colour[5:7], 16)


def _png(data: "object", top: float) -> tuple[str, int, int]:
    """The map as a base64 PNG (row 0 at the bottom), with its size in cells."""
    import numpy as np
    from PIL import Image

    values = np.asarray(data, dtype=float)
    rows, cols = values.shape
    palette = np.array([_rgb(c) for c in (*STEP_COLOURS, OVER_COLOUR)], dtype=np.uint8)
    edges = np.linspace(0.0, top, PRESSURE_LEVELS + 1)
    # BoundaryNorm: step k holds edges[k] <= v < edges[k + 1]; at or above the top: "over"
    index = np.clip(np.searchsorted(edges, np.nan_to_num(values), side="right") - 1, 0,
                    PRESSURE_LEVELS)
    pixels = palette[index[::-1]]
    block = max(1, math.ceil(_MIN_PIXELS / max(rows, cols)))
    if block > 1:
        pixels = pixels.repeat(block, axis=0).repeat(block, axis=1)
    buffer = io.BytesIO()
    Image.fromarray(pixels, "RGB").save(buffer, format="PNG", compress_level=6)
    return base64.b64encode(buffer.getvalue()).decode("ascii"), rows, cols


def heat_map_svg(*, figure_id: str, title: str, values: Sequence[Sequence[float]],
                 cell_size_mm: float, limit_n_per_cm2: float | None = None,
                 limit_label: str = "transient limit") -> str:
    """The heat map of ``values`` [N/cm^2] as inline SVG text (see the module docstring);
    ``limit_n_per_cm2`` tops the colour scale (else the map's maximum), ``limit_label``
    names that limit on the colour bar."""
    import numpy as np

    data = np.asarray(values, dtype=float)
    top = limit_n_per_cm2 if limit_n_per_cm2 else (float(np.nanmax(data)) if data.size else 0.0)
    top = top or 1.0
    png, rows, cols = _png(data, top)
    x0, y0, box_w, box_h = _BOX
    width_mm, height_mm = cols * cell_size_mm, rows * cell_size_mm
    scale = min(box_w / width_mm, box_h / height_mm)  # [pt/mm], equal aspect
    image_w, image_h = width_mm * scale, height_mm * scale
    bottom = y0 + box_h  # the map sits on the box's lower left corner
    top_y = bottom - image_h
    out = [f'<svg class="figure" role="img" aria-label="{escape(figure_id)}" '
           f'xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {WIDTH:g} {HEIGHT:g}">',
           f'<rect width="{WIDTH:g}" height="{HEIGHT:g}" fill="#ffffff"/>',
           *_title(title, x0, top_y),
           f'<image x="{x0:g}" y="{top_y:.2f}" width="{image_w:.2f}" height="{image_h:.2f}" '
           f'preserveAspectRatio="none" style="image-rendering:pixelated" '
           f'href="data:image/png;base64,{png}"/>',
           f'<rect x="{x0:g}" y="{top_y:.2f}" width="{image_w:.2f}" height="{image_h:.2f}" '
           'fill="none" stroke="#000000" stroke-width="0.6"/>']
    for axis, extent in (("x", width_mm), ("y", height_mm)):
        step = _nice_step(extent)
        for k in range(int(extent / step + 1e-9) + 1):
            mm = k * step
            if axis == "x":
                x = x0 + mm * scale
                out.append(f'<line x1="{x:.2f}" y1="{bottom:.2f}" x2="{x:.2f}" '
                           f'y2="{bottom + 3:.2f}" stroke="#000000" stroke-width="0.6"/>')
                out.append(f'<text x="{x:.2f}" y="{bottom + 10:.2f}" {_FONT} font-size="6" '
                           f'text-anchor="middle">{_label(mm)}</text>')
            else:
                y = bottom - mm * scale
                out.append(f'<line x1="{x0 - 3:g}" y1="{y:.2f}" x2="{x0:g}" y2="{y:.2f}" '
                           'stroke="#000000" stroke-width="0.6"/>')
                out.append(f'<text x="{x0 - 5:g}" y="{y + 2:.2f}" {_FONT} font-size="6" '
                           f'text-anchor="end">{_label(mm)}</text>')
    out.append(f'<text x="{x0 + image_w / 2:.2f}" y="{bottom + 20:.2f}" {_FONT} '
               'font-size="6.5" text-anchor="middle">x [mm]</text>')
    out.append(f'<text transform="translate(9 {top_y + image_h / 2:.2f}) rotate(-90)" '
               f'{_FONT} font-size="6.5" text-anchor="middle">y [mm]</text>')
    out += _colour_bar(top, limit_n_per_cm2, limit_label)
    out.append("</svg>")
    return "\n".join(out)


#: [characters] a title line longer than this (at 6.5 pt over the plot and the colour bar) is
#: split after its first ": ".
_TITLE_CHARS = 44


def _title(title: str, x: float, top_y: float) -> list[str]:
    head, sep, tail = title.partition(": ")
    lines = [head + ":", tail] if len(title) > _TITLE_CHARS and sep else [title]
    first = max(9.0, top_y - 12 - 8 * (len(lines) - 1))
    return [f'<text x="{x:g}" y="{first + 8 * k:.2f}" {_FONT} font-size="6.5">{escape(line)}'
            "</text>" for k, line in enumerate(lines)]


def _colour_bar(top: float, limit: float | None, limit_label: str) -> list[str]:
    left, bar_top, width, height = _BAR
    step_h = height / PRESSURE_LEVELS
    out = []
    for k, colour in enumerate(STEP_COLOURS):
        y = bar_top + height - (k + 1) * step_h
        out.append(f'<rect x="{left:g}" y="{y:.2f}" width="{width:g}" height="{step_h:.2f}" '
                   f'fill="{colour}"/>')
    out.append(f'<path d="M{left:g} {bar_top:g} L{left + width / 2:g} {bar_top - 7:g} '
               f'L{left + width:g} {bar_top:g} Z" fill="{OVER_COLOUR}"/>')
    out.append(f'<rect x="{left:g}" y="{bar_top:g}" width="{width:g}" height="{height:g}" '
               'fill="none" stroke="#000000" stroke-width="0.5"/>')
    for k in range(6):
        value = top * k / 5
        y = bar_top + height - height * k / 5
        out.append(f'<line x1="{left + width:g}" y1="{y:.2f}" x2="{left + width + 2.5:g}" '
                   f'y2="{y:.2f}" stroke="#000000" stroke-width="0.5"/>')
        out.append(f'<text x="{left + width + 4:g}" y="{y + 2:.2f}" {_FONT} '
                   f'font-size="6">{_label(value)}</text>')
    centre = bar_top + height / 2
    lines = ["pressure [N/cm\u00b2]"]
    if limit:
        lines.append(f"scale: {limit_label}, {limit:.0f} N/cm\u00b2")
    for k, line in enumerate(lines):
        x = 190 + 8 * k
        out.append(f'<text transform="translate({x:g} {centre:.2f}) rotate(-90)" {_FONT} '
                   f'font-size="6.5" text-anchor="middle">{escape(line)}</text>')
    return out
