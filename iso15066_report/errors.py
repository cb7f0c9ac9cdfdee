"""Exceptions of the package.

Every error raised on bad input subclasses :class:`ReportError` and also the builtin it refines,
so ``except ValueError`` keeps working for callers that do not know this package. Low-level
causes (``struct.error``, ``McapError``, ...) are chained with ``raise ... from``; the message
names the file, the topic or column, and what was expected.
"""

from __future__ import annotations


class ReportError(Exception):
    """Base class of every error this package raises on purpose."""


class LogFormatError(ReportError, ValueError):
    """A trial file cannot be turned into a :class:`~iso15066_report.io.recordings.trial.Trial`.

    Raised for truncated or corrupt files, missing topics or columns, NaN or infinite samples,
    non-monotonic or duplicated timestamps, drifting sample rates and force channels that never
    rise above their noise. The message starts with the file name.
    """


class CampaignConfigError(ReportError, ValueError):
    """``campaign.toml`` is missing, malformed, has unknown keys or out-of-range values."""


class AlignmentError(LogFormatError):
    """The device clock cannot be aligned with the controller clock."""


class UnknownBodyRegionError(ReportError, KeyError):
    """A body-region name that is not in the ISO/TS 15066 table (message lists the known ones)."""

    def __str__(self) -> str:  # KeyError quotes its argument; we want the plain sentence.
        return str(self.args[0]) if self.args else ""


class MissingExtraError(ReportError, ImportError):
    """An optional part of the package was asked for but its libraries are not installed; the
    message names the extra that installs them."""


#: The optional parts: extra -> (the module it needs, what it is for).
EXTRAS = {"pdf": ("weasyprint", "the PDF report"), "fleet": ("distributed", "the fleet command")}


def require_extra(extra: str) -> None:
    """Raise :class:`MissingExtraError` unless the module of ``extra`` (:data:`EXTRAS`) can be
    found, without importing it (WeasyPrint's import alone takes about a second)."""
    import importlib.util

    module, purpose = EXTRAS[extra]
    try:
        found = importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        found = False
    if not found:
        raise MissingExtraError(missing_extra_message(extra))


def missing_extra_message(extra: str) -> str:
    """One line: what needs which module, and the command that installs it."""
    module, purpose = EXTRAS[extra]
    hint = "; or put Chromium on PATH; or choose --format html" if extra == "pdf" else ""
    return (f"{purpose} needs {module}, which is not installed: "
            f"pip install 'iso15066-report[{extra}]'{hint}")
