"""campaign.toml's ``[analysis]``, ``[device]`` and ``[campaign]`` sections (the lab's input:
its names and units, optional fields) and the record's ``AnalysisSettings``, ``DeviceInfo`` and
``CampaignInfo`` (what metrics.json states, in SI) are two types each: a field both name is
copied by name (``record.from_section``), the rest is resolved or converted in
``assessment.campaign.pipeline``. These tests keep that from forgetting a field: every section
field, set to a value other than its default, must arrive in the record (converted where the
record names it otherwise), and a section field the tests do not name fails them."""

from __future__ import annotations

import pytest

from iso15066_report.assessment.campaign.pipeline import (analysis_settings, campaign_info,
                                                          device_info)
from iso15066_report.assessment.record import (AnalysisSettings, CampaignInfo, DeviceInfo,
                                               shared_fields)
from iso15066_report.io import CampaignConfig
from iso15066_report.io.campaign import campaign_sections as sections

BUTTERWORTH = {"force_filter": "butterworth", "force_filter_cutoff_hz": 80.0}

#: [analysis] key -> (the section's values, the record's field, its expected value).
ANALYSIS = {
    "force_threshold_fraction": ({"force_threshold_fraction": 0.1}, "force_threshold_fraction",
                                 0.1),
    "noise_multiple": ({"noise_multiple": 5.0}, "noise_multiple", 5.0),
    "alpha": ({"alpha": 0.05}, "alpha", 0.05),
    "decision_rule": ({"decision_rule": "simple acceptance"}, "decision_rule",
                      "simple acceptance"),
    "head_transient_limit": ({"head_transient_limit": "transient"}, "head_transient_limit",
                             "transient"),
    "energy_model_correction": ({"energy_model_correction": True}, "energy_model_correction",
                                True),
    "coverage": ({"coverage": 0.99}, "coverage", 0.99),
    "confidence": ({"confidence": 0.8}, "confidence", 0.8),
    "force_filter": (BUTTERWORTH, "force_filter", "butterworth"),
    "force_filter_order": ({**BUTTERWORTH, "force_filter_order": 4}, "force_filter_order", 4),
    "force_filter_cutoff_hz": (BUTTERWORTH, "force_filter_cutoff_hz", 80.0),
    "validation_rule": ({"validation_rule": "tolerance bound"}, "validation_rule",
                        "tolerance bound"),
    "force_model_tolerance": ({"force_model_tolerance": 0.15}, "force_model_tolerance", 0.15),
}
#: [analysis] keys resolved elsewhere: the lab's limits table is read by campaign_limits and
#: reaches the record as limits_edition, limits_file, limits_sha256 and limits_laxer.
ANALYSIS_ELSEWHERE = {"limits"}

#: [device] key -> (its value, the record's field, the expected value in SI).
DEVICE = {
    "name": ("GTE CBSF-75", "name", "GTE CBSF-75"),
    "serial": ("SN 1", "serial", "SN 1"),
    "calibration_date": ("2026-01-02", "calibration_date", "2026-01-02"),
    "certificate": ("C-7", "certificate", "C-7"),
    "force_uncertainty_N": (0.0, "force_uncertainty_N", 0.0),
    "force_uncertainty_percent": (2.0, "force_uncertainty_percent", 2.0),
    "force_uncertainty_reason": ("traceable to zero", "force_uncertainty_reason",
                                 "traceable to zero"),
    "pressure_uncertainty_N_per_cm2": (1.5, "pressure_uncertainty_Pa", 1.5e4),  # N/cm^2 -> Pa
    "pressure_uncertainty_percent": (3.0, "pressure_uncertainty_percent", 3.0),
    "spring_rate_N_per_mm": ({"chest": 25.0}, "spring_rates", (("chest", 25.0e3),)),  # N/m
    "pad": ({"chest": "Sylomer SR 450"}, "pad", (("chest", "Sylomer SR 450"),)),
}


def test_every_analysis_key_is_named_here_or_resolved_elsewhere():
    # A new [analysis] key fails here until the test below shows it reaching the record.
    assert set(sections.AnalysisSettings.model_fields) == set(ANALYSIS) | ANALYSIS_ELSEWHERE


@pytest.mark.parametrize("key", sorted(ANALYSIS))
def test_an_analysis_key_reaches_the_record(key):
    # The record differs from the default's exactly where the key says (a forgotten key
    # would leave the default in metrics.json while the lab's campaign.toml says otherwise).
    values, field, expected = ANALYSIS[key]
    default = analysis_settings(CampaignConfig(), None)
    record = analysis_settings(CampaignConfig(analysis=sections.AnalysisSettings(**values)),
                               None)
    assert getattr(record, field) == pytest.approx(expected)
    assert getattr(default, field) != getattr(record, field)


def test_every_device_key_is_named_here():
    assert set(sections.DeviceSection.model_fields) == set(DEVICE)


@pytest.mark.parametrize("key", sorted(DEVICE))
def test_a_device_key_reaches_the_record_in_si(key):
    value, field, expected = DEVICE[key]
    # a U of 0 is stated with its reason (the section requires it)
    extra = {"force_uncertainty_N": 0.0} if key == "force_uncertainty_reason" else {}
    if key == "force_uncertainty_N":
        extra = {"force_uncertainty_reason": "traceable to zero"}
    record = device_info(CampaignConfig(device=sections.DeviceSection(**{key: value}, **extra)))
    assert getattr(record, field) == expected
    assert getattr(device_info(CampaignConfig()), field) != expected


#: [campaign] key -> (its value, the record's field, the expected value there).
CAMPAIGN = {
    "id": ("C-42", "id", "C-42"),
    "device": ("GTE CBSF-75", "device", "GTE CBSF-75"),
    "simulated": (True, "simulated", True),
    "photos": (["rig.png"], "photos", ("rig.png",)),  # checked by the pipeline, given here
}
#: [campaign] keys the record holds as printed rows: (record field, expected row).
CAMPAIGN_ROWS = {
    "operator": ("fields", ("operator", "A. Tester")),
    "site": ("fields", ("site", "cell 3")),
    "date": ("fields", ("date", "22.12.2026")),
    "notes": ("fields", ("notes", "pads new")),
    "tested_by": ("approvals", ("Tested by", "A. Tester", "")),
    "tested_date": ("approvals", ("Tested by", "", "2026-12-22")),
    "reviewed_by": ("approvals", ("Reviewed by", "B. Reviewer", "")),
    "reviewed_date": ("approvals", ("Reviewed by", "", "2026-12-23")),
    "approved_by": ("approvals", ("Approved by", "C. Approver", "")),
    "approved_date": ("approvals", ("Approved by", "", "2026-12-24")),
}


def test_the_record_names_a_key_otherwise_only_where_it_holds_something_else():
    # One name per concept: a section key missing from the record's fields is one the record
    # converts (SI) or derives rows from, never the same value under another name.
    analysis = set(sections.AnalysisSettings.model_fields)
    assert analysis - set(shared_fields(AnalysisSettings, sections.AnalysisSettings)) == {
        "limits"}  # read as a table: limits_edition, _file, _sha256, _laxer
    device = set(sections.DeviceSection.model_fields)
    assert device - set(shared_fields(DeviceInfo, sections.DeviceSection)) == {
        "pressure_uncertainty_N_per_cm2", "spring_rate_N_per_mm"}  # Pa and N/m in the record
    campaign = set(sections.CampaignInfo.model_fields)
    # the record's date is resolved (the recordings' date), the lab's is among the rows
    assert campaign - set(shared_fields(CampaignInfo, sections.CampaignInfo)) == set(
        CAMPAIGN_ROWS) - {"date"}


def test_every_campaign_key_is_named_here():
    assert set(sections.CampaignInfo.model_fields) == set(CAMPAIGN) | set(CAMPAIGN_ROWS)


@pytest.mark.parametrize("key", sorted(CAMPAIGN) + sorted(CAMPAIGN_ROWS))
def test_a_campaign_key_reaches_the_record(key, tmp_path):
    value, field, expected = CAMPAIGN[key] if key in CAMPAIGN else (
        CAMPAIGN_ROWS[key][1][1] or CAMPAIGN_ROWS[key][1][2], *CAMPAIGN_ROWS[key])
    photos = tuple(value) if key == "photos" else ()  # the pipeline passes the checked ones
    config = CampaignConfig(campaign=sections.CampaignInfo(**{key: value}))
    record = campaign_info(config, tmp_path, photos)
    default = campaign_info(CampaignConfig(), tmp_path)
    got = getattr(record, field)
    if field in ("fields", "approvals"):
        assert expected in got and expected not in getattr(default, field)
    else:
        assert got == expected and getattr(default, field) != expected
