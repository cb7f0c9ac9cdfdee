"""Fixtures shared by the test modules.

The tests' helper modules (``campaign_subset``, ``chest_campaign``, ``bag_writer``, ...) sit
beside the tests and import as top-level modules: pyproject's ``pythonpath = ["tests"]`` puts
this folder on ``sys.path``, so no test edits it.
"""

from __future__ import annotations

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def sample_analysis():
    """The committed sample campaign (``sample_logs``) analysed once for the session: an
    immutable :class:`~iso15066_report.assessment.record.Analysis` that tests read, never change."""
    from iso15066_report.assessment.campaign.pipeline import analyze

    return analyze(REPO / "sample_logs")
