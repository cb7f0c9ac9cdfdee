"""A ``[trials]`` row (``TrialEntry``, the lab's input) and the resolved ``TrialMeta`` are two
types; these tests keep the resolution between them from forgetting a field: every field of
either is copied by name, converted (named in ``RESOLVED_INTO_META``) or the record's alone
(``META_ONLY``), and the comparison of a row with a file's own record covers every field the
record stores."""

from __future__ import annotations

import dataclasses

import pytest

from iso15066_report.io.campaign.campaign_sections import (COPIED_TO_META, META_ONLY,
                                                           RESOLVED_INTO_META, TrialEntry)
from iso15066_report.io.campaign.trial_meta import COMPARED_WITH_RECORD, row_conflicts
from iso15066_report.io.recordings.metadata import RECORD_FIELDS
from iso15066_report.io.recordings.trial import TrialMeta

META = {f.name for f in dataclasses.fields(TrialMeta)}

#: A row with every field set to a value other than its default (speed_mm_s is its own row).
FULL_ROW = dict(body_region="chest", speed_rpm=1234.5, repetition=3, online_observer="hosm",
                trial_id="chest_3", start_time_ns=1_765_000_000_123_456_789,
                contact_area=2.5e-4, location=2, peak_pressure=95.0,
                pressure_map="chest_3.pressure.csv", actuator="left", contact_point="sternum")


def test_every_field_of_a_row_and_of_its_record_is_copied_converted_or_named():
    # A field added to TrialEntry or TrialMeta alone would otherwise be dropped silently by
    # to_meta / from_meta (the row's value never reaching the analysis, or the other way).
    row = set(TrialEntry.model_fields)
    assert row == set(COPIED_TO_META) | set(RESOLVED_INTO_META)
    assert META == set(COPIED_TO_META) | set(RESOLVED_INTO_META.values()) | set(META_ONLY)
    assert not set(META_ONLY) & row
    assert len(COPIED_TO_META) == 9  # the shared fields of today; the four others convert


def test_the_full_row_resolves_every_field_and_comes_back_unchanged():
    # Every field set: each copied one arrives with its value, the converted ones converted
    # (N/cm^2 -> Pa, the speed on the axis), and from_meta gives the same row back.
    entry = TrialEntry(**FULL_ROW)
    assert set(FULL_ROW) == set(TrialEntry.model_fields) - {"speed_mm_s"}
    meta = entry.to_meta("stem")
    for name in COPIED_TO_META:
        assert getattr(meta, name) == FULL_ROW[name], name
    assert (meta.trial_id, meta.speed_rpm) == ("chest_3", 1234.5)
    assert meta.peak_pressure == pytest.approx(95.0e4)
    assert (meta.source_file, meta.sha256) == ("", "")  # the reader's, not the row's
    back = TrialEntry.from_meta(meta)
    assert back.model_dump() == entry.model_dump()
    assert back.peak_pressure == pytest.approx(95.0)


def test_a_contact_speed_row_resolves_its_speed_and_the_file_stem_as_id():
    # speed_mm_s is the other of the two speeds: it becomes the record's speed on its axis.
    meta = TrialEntry(body_region="hand", speed_mm_s=250.0).to_meta("hand_1")
    assert (meta.speed_rpm, meta.trial_id, meta.peak_pressure) == (250.0, "hand_1", None)


def test_a_row_is_compared_with_the_file_record_on_every_field_the_record_stores():
    # The record stores every TrialMeta field but the file's name and hash; all but the
    # actuator (compared with the parameters it names) are checked against the row.
    assert set(COMPARED_WITH_RECORD) == set(RECORD_FIELDS) - {"actuator"}
    recorded = TrialEntry(**FULL_ROW).to_meta("stem")
    for name in COMPARED_WITH_RECORD:
        other = dict(FULL_ROW, **{name: {"body_region": "neck", "speed_rpm": 999.0,
                                         "repetition": 4, "online_observer": "simple",
                                         "trial_id": "other", "start_time_ns": 1,
                                         "contact_area": 1.0e-4, "location": 1,
                                         "peak_pressure": 50.0, "pressure_map": "x.csv",
                                         "contact_point": "other"}[name]})
        assert name.replace("_", " ") + ": [trials] row" in row_conflicts(
            recorded, TrialEntry(**other)), name
