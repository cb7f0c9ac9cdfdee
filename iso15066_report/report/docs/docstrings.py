"""The code's own documentation read for the generated pages: a class's numpy-style
``Attributes`` section (:func:`docstring_attributes`) and a docstring's text as one Markdown
table cell (:func:`markdown_cell`). Both pages, ``campaign.toml``'s reference
(:mod:`.reference`) and ``metrics.json``'s (:mod:`.metrics_page`), read their tables so.
"""

from __future__ import annotations

import inspect
import re


def docstring_attributes(cls: type) -> dict[str, str]:
    """The numpy-style ``Attributes`` section of ``cls``'s docstring: name -> text.

    An entry of several names (``l1, l2 : float``) whose text starts with one bracketed unit
    per name (``[1/s], [1/s^2] gains``) gives each name its own unit.

    Parameters
    ----------
    cls : type
        A class whose docstring may hold an ``Attributes`` section.

    Returns
    -------
    dict of str to str
        Each attribute's description, its lines joined by spaces (empty when an entry has no
        text); an empty dict without the section.

    >>> class Gains:
    ...     '''Two gains.
    ...
    ...     Attributes
    ...     ----------
    ...     l1, l2 : float
    ...         [1/s], [1/s^2] the observer's gains.
    ...     '''
    >>> docstring_attributes(Gains)
    {'l1': "[1/s] the observer's gains.", 'l2': "[1/s^2] the observer's gains."}
    """
    doc = inspect.getdoc(cls) or ""
    if "Attributes\n" not in doc:
        return {}
    body = doc.split("Attributes\n", 1)[1].split("\n", 1)[1]  # skip the ---- line
    entries: list[tuple[list[str], str]] = []
    for line in body.splitlines():
        if line and not line.startswith(" "):
            if re.match(r"^[A-Z][a-z]+\n?$", line) or line.startswith("---"):
                break
            entries.append(([n.strip() for n in line.split(":", 1)[0].split(",")], ""))
        elif line.strip() and entries:
            names, text = entries[-1]
            entries[-1] = (names, (text + " " + line.strip()).strip())
    out: dict[str, str] = {}
    for names, text in entries:
        units = re.match(r"^((?:\[[^\]]+\],\s*)+\[[^\]]+\])\s*", text)
        found = re.findall(r"\[([^\]]+)\]", units.group(1)) if units else []
        for index, name in enumerate(names):
            out[name] = f"[{found[index]}] {text[units.end():]}" \
                if units and len(found) == len(names) else text
    return out


def markdown_cell(text: str) -> str:
    """``text`` in one Markdown table cell: Sphinx roles and ````literals```` as code.

    Parameters
    ----------
    text : str
        Docstring text (reStructuredText roles and double-backquoted literals).

    Returns
    -------
    str
        One line: a role (``:func:`` and the like, with its ``~`` and leading dots dropped)
        and a double-backquoted literal become single-backquoted code, ``|`` is escaped,
        newlines become spaces.

    >>> markdown_cell(":func:`~.metrics.gamma` of ``a | b``\\nper trial")
    '`metrics.gamma` of `a \\\\| b` per trial'
    """
    text = re.sub(r":[a-z]+:`~?\.*([^`]+)`", r"`\1`", text)
    text = re.sub(r"``([^`]+)``", r"`\1`", text)
    return text.replace("|", "\\|").replace("\n", " ")
