"""campaign.toml's ``[analysis]`` and ``[device]`` sections (the lab's input: its names and
units, optional fields) and the record's ``AnalysisSettings`` and ``DeviceInfo`` (what
metrics.json states, in SI) are two types each, resolved field by field in
``assessment.campaign.pipeline``. These tests keep that resolution from forgetting a field:
every section field, set to a value other than its default, must arrive in the record (under
its record name, converted), and a section field the tests do not name fails them."""

from __future__ import annotations

import pytest

from iso15066_report.assessment.campaign.pipeline import analysis_settings, device_info
from iso15066_report.io import CampaignConfig
from iso15066_report.io.campaign import campaign_sections as sections

BUTTERWORTH = {"force_filter": "butterworth", "force_filter_cutoff_hz": 80.0}

#: [analysis] key -> (the section's values, the record's field, its expected value).
ANALYSIS = {
    "force_threshold_fraction": ({"force_threshold_fraction": 0.1}, "threshold_fraction", 0.1),
    "noise_multiple": ({"noise_multiple": 5.0}, "noise_factor", 5.0),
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
    "force_filter_cutoff_hz": (BUTTERWORTH, "force_filter_cutoff", 80.0),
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
    "force_uncertainty_N": (0.0, "force_uncertainty", 0.0),
    "force_uncertainty_percent": (2.0, "force_uncertainty_percent", 2.0),
    "force_uncertainty_reason": ("traceable to zero", "force_uncertainty_reason",
                                 "traceable to zero"),
    "pressure_uncertainty_N_per_cm2": (1.5, "pressure_uncertainty", 1.5e4),  # N/cm^2 -> Pa
    "pressure_uncertainty_percent": (3.0, "pressure_uncertainty_percent", 3.0),
    "spring_rate_N_per_mm": ({"chest": 25.0}, "spring_rates", (("chest", 25.0e3),)),  # N/m
    "pad": ({"chest": "Sylomer SR 450"}, "pads", (("chest", "Sylomer SR 450"),)),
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
