"""What a format reader hands over before validation: :class:`DecodedLog`, the file's
:class:`~.trial.Trial` (SI arrays, metadata, parameters) not yet validated nor clock-aligned,
with what only the reading knows (the file's path, the low-level error that cut a truncated
file short, where the force was read).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .trial import Trial


@dataclass(frozen=True)
class DecodedLog:
    """One trial file as decoded, times in seconds from the log's start.

    Attributes
    ----------
    path : str
        The file as given (messages name it).
    trial : Trial
        Its signals, metadata and parameters; ``clock_offset`` None (not aligned yet),
        ``salvaged`` when ``error`` cut the file short.
    error : Exception or None
        The low-level error that cut a truncated file short.
    force_source : str
        Where the force was read and which mapping key selects another (for messages).
    """

    path: str
    trial: Trial
    error: Exception | None = None
    force_source: str = ""


def optional_signal(values: np.ndarray | None) -> np.ndarray | None:
    """An optional signal, None when absent or entirely NaN (our writers' "not logged")."""
    if values is None or values.size == 0 or bool(np.all(np.isnan(values))):
        return None
    return values
