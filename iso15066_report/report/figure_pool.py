"""The report's figures recorded while a view is built, then drawn, each in this process.

:func:`drawn_in_parallel` builds the report's view with every figure call recorded (each
returns a placeholder), then draws the recorded figures one after the other, and ``fill`` puts
each SVG where its placeholder is. The figures were once drawn half in a forked child process;
forking a process that may hold other threads is unsafe (a lock held by one of them is never
released in the child), and on the 2-core machine the child saved nothing measurable
(``benchmarks/library_tricks.py``), so they are drawn here, in turn.
"""

from __future__ import annotations

import functools
import hashlib
import pickle
import secrets
from typing import Any, Callable, TypeVar

_T = TypeVar("_T")
_F = TypeVar("_F", bound=Callable[..., str])

#: While a view is built by :func:`drawn_in_parallel`: placeholder -> (figure function, args,
#: kwargs); None otherwise (figures are drawn when called).
_recording: dict[str, tuple[Callable[..., str], tuple[Any, ...], dict[str, Any]]] | None = None


def deferrable(function: _F) -> _F:
    """Decorator of a figure function: drawn when called, or recorded under
    :func:`drawn_in_parallel` (the call returns a placeholder that ``fill`` replaces)."""

    @functools.wraps(function)
    def wrapper(*args: Any, **kwargs: Any) -> str:
        if _recording is None:
            return function(*args, **kwargs)
        # The same figure asked for twice (the certificate and the engineering report draw
        # the same contact point) is drawn once: its placeholder is keyed by its arguments.
        try:
            key = hashlib.sha256(pickle.dumps((function.__qualname__, args, kwargs))).hexdigest()
        except (pickle.PicklingError, TypeError, AttributeError):
            key = str(len(_recording))
        token = f"<!--figure {_NONCE} {key}-->"
        _recording.setdefault(token, (function, args, kwargs))
        return token

    return wrapper  # type: ignore[return-value]


_NONCE = secrets.token_hex(8)  # no text from a log can spell a placeholder


def drawn_in_parallel(build: Callable[[], _T]
                      ) -> tuple[_T, Callable[[str, Callable[[str], str]], str]]:
    """``build()`` with its figures recorded, then drawn.

    Returns ``build``'s result and ``fill(text, transform)``: ``text`` with each placeholder
    replaced by ``transform(svg)`` (the transform the text's renderer applied to the
    placeholder, e.g. the templates' control-character filter).
    """
    global _recording
    _recording = {}
    try:
        result = build()
        calls = _recording
    finally:
        _recording = None
    svgs = _draw_all(list(calls.items()))

    def fill(text: str, transform: Callable[[str], str] = lambda s: s) -> str:
        for token, svg in svgs.items():
            text = text.replace(token, transform(svg))
        return text

    return result, fill


def _draw_all(items: list[tuple[str, tuple[Callable[..., str], tuple[Any, ...],
                                           dict[str, Any]]]]) -> dict[str, str]:
    return {token: function(*args, **kwargs) for token, (function, args, kwargs) in items}
