"""Trial logs: one :class:`Trial` type, readers, writers, validation and clock alignment."""

from .trial import GroundTruth, Trial, TrialMeta

__all__ = ["GroundTruth", "Trial", "TrialMeta"]
