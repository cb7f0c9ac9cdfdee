"""A body region's flags (``RegionResult.flags``: too few repetitions, the device spring off the
region's K, the energy-model correction, the commanded and measured contact speed apart) carry
a code and the numbers and names they print; report/region_flag_words.py words them.

Each expected sentence below is the one main's analysis built and stored in
``RegionResult.flags`` for the same input (``lab_rules.repetition_flags``,
``spring_rate_flag``, ``region_rules`` and ``contact_speed.speed_axis_flags`` of main, run on
these cases), before the sentences moved to the report: the report must print the same words.
"""

from __future__ import annotations

import ast
import dataclasses
import json
import typing
from pathlib import Path
from types import SimpleNamespace as T

import pytest

from iso15066_report.assessment.impacts.contact_speed import speed_axis_flags
from iso15066_report.assessment.record import (REGION_FLAG_CODES, DeviceInfo, RegionFlag,
                                               RegionFlagCode, RegionResult)
from iso15066_report.assessment.record.analysis import json_schema
from iso15066_report.assessment.verdicts import lab_rules
from iso15066_report.core.standard import speed_axis
from iso15066_report.core.standard.iso import body_region
from iso15066_report.report import region_flag_words as rfw
from iso15066_report.report import trial_warnings as tw
from iso15066_report.report.contact_page import contact_page
from iso15066_report.report.region_flag_words import region_flag_words

PACKAGE = Path(rfw.__file__).resolve().parents[1]
LABS = "three per measuring point is what labs do"
NOT_K = "the measured force does not represent this body region"


def _words(flags) -> tuple[str, ...]:
    return tuple(map(region_flag_words, flags))


def test_too_few_repetitions_name_each_speed_and_its_count_as_main_did() -> None:
    (flag,) = lab_rules.repetition_flags(
        [T(speed_rpm=2000.0), T(speed_rpm=2000.0), T(speed_rpm=3000.0)], "Chest")
    assert (flag.code, flag.region, flag.speeds, flag.counts, flag.minimum) == (
        "few_repetitions", "Chest", (2000.0, 3000.0), (2, 1), 3)
    assert region_flag_words(flag) == (
        f"Chest: fewer than 3 repetitions at 2000 rpm (2), 3000 rpm (1): {LABS}")
    # 2450.4 rpm twice (printed to the rpm), 3500 rpm three times (enough: not named)
    rows = [T(speed_rpm=2450.4)] * 2 + [T(speed_rpm=3500.0)] * 3
    assert _words(lab_rules.repetition_flags(rows, "Abdomen")) == (
        f"Abdomen: fewer than 3 repetitions at 2450 rpm (2): {LABS}",)
    # a contact-speed campaign prints its speeds in mm/s (the axis the report renders in)
    contact = lab_rules.repetition_flags([T(speed_rpm=100.0), T(speed_rpm=150.0)], "Chest")
    with speed_axis.using(speed_axis.CONTACT_SPEED_MM_S):
        assert _words(contact) == (
            f"Chest: fewer than 3 repetitions at 100 mm/s (1), 150 mm/s (1): {LABS}",)
    assert lab_rules.repetition_flags([T(speed_rpm=2000.0)] * 3, "Chest") == ()


@pytest.mark.parametrize("key, rate, words", [
    ("chest", 30e3, "Chest: the device spring rate 30 N/mm differs from K = 25 N/mm (Table A.3) "
                    f"by +20 %, more than 10 %: {NOT_K}"),
    ("abdomen", 8.5e3, "Abdomen: the device spring rate 8.5 N/mm differs from K = 10 N/mm "
                       f"(Table A.3) by -15 %, more than 10 %: {NOT_K}"),
    ("skull_and_forehead", 123456.0, "Skull and forehead: the device spring rate 123 N/mm "
                                     "differs from K = 150 N/mm (Table A.3) by -18 %, more "
                                     f"than 10 %: {NOT_K}"),
])
def test_a_device_spring_off_the_regions_k_words_both_rates_as_main_did(key, rate,
                                                                        words) -> None:
    region = body_region(key)
    flag = lab_rules.spring_rate_flag(region, DeviceInfo(spring_rates=((key, rate),)))
    assert flag is not None and flag.code == "spring_rate_differs"
    assert (flag.rate, flag.spring_constant, flag.tolerance) == (
        rate, region.spring_constant, 0.10)
    assert flag.difference == pytest.approx(rate / region.spring_constant - 1.0, rel=1e-12)
    assert region_flag_words(flag) == words
    # within 10 % (26 N/mm against 25) or not given: no flag
    assert lab_rules.spring_rate_flag(body_region("chest"),
                                      DeviceInfo(spring_rates=(("chest", 26e3),))) is None
    assert lab_rules.spring_rate_flag(region, DeviceInfo()) is None


@pytest.mark.parametrize("key, factor, spring", [("chest", "0.9129", "25 N/mm (Table A.3) by +20 %"),
                                                 ("abdomen", "0.5774", "10 N/mm (Table A.3) by +200 %")])
def test_the_energy_model_correction_words_its_factor_as_main_did(sample_analysis, key, factor,
                                                                  spring) -> None:
    """``region_rules`` with the correction on: a 30 N/mm device spring flags the spring and
    the factor sqrt(K / 30 N/mm); without a spring rate the correction is not applied."""
    region = sample_analysis.region(key)
    trials = sample_analysis.trials_in(region)  # three per speed: no repetition flag
    name = region.body_region.name

    def flags(device):
        return lab_rules.region_rules(region, region.body_region, trials, device, 280.0,
                                      "transient", {}, True)["flags"]

    with_rate = flags(DeviceInfo(spring_rates=((key, 30e3),)))
    assert [f.code for f in with_rate] == ["spring_rate_differs", "energy_model_correction"]
    assert with_rate[1].factor == pytest.approx((region.spring_constant / 30e3) ** 0.5,
                                                rel=1e-12)
    assert _words(with_rate) == (
        f"{name}: the device spring rate 30 N/mm differs from K = {spring}, more than 10 %: "
        f"{NOT_K}",
        f"{name}: energy-model correction applied to the limit checks, measured forces x "
        f"sqrt(K / k_device) = x {factor} (the force-speed fit uses the measured forces)")
    without = flags(DeviceInfo())
    assert [f.code for f in without] == ["energy_model_correction_not_applied"]
    assert _words(without) == (
        f"{name}: energy-model correction asked for, but [device] gives no spring rate for "
        "this region: not applied",)
    # a device spring equal to K: sqrt(K / K) = 1, applied and changing nothing (main said
    # "gives no spring rate for this region" although the device gave one)
    equal = flags(DeviceInfo(spring_rates=((key, region.spring_constant),)))
    assert [(f.code, f.factor) for f in equal] == [("energy_model_correction", 1.0)]
    assert _words(equal)[0].endswith("= x 1.0000 (the force-speed fit uses the measured forces)")
    off = lab_rules.region_rules(region, region.body_region, trials, DeviceInfo(), 280.0,
                                 "transient", {}, False)["flags"]
    assert off == ()  # the correction off (the default): nothing to flag


def test_the_contact_speed_apart_words_both_speeds_as_main_did() -> None:
    rows = [T(trial_id="chest_02450rpm_r1", speed_rpm=2450.0, contact_speed_rpm=2545.3),
            T(trial_id="skull_00500rpm_r1", speed_rpm=500.0, contact_speed_rpm=483.3984375),
            T(trial_id="ok", speed_rpm=500.0, contact_speed_rpm=490.0),  # 2 %: within 3 %
            T(trial_id="none", speed_rpm=500.0, contact_speed_rpm=None)]  # no encoder
    flags = speed_axis_flags(rows)
    assert [(f.code, f.trial_id, f.commanded_rpm, f.measured_rpm, f.tolerance)
            for f in flags] == [
        ("contact_speed_differs", "chest_02450rpm_r1", 2450.0, 2545.3, 0.03),
        ("contact_speed_differs", "skull_00500rpm_r1", 500.0, 483.3984375, 0.03)]
    assert flags[1].difference == pytest.approx(-0.0332031, rel=1e-6)
    assert _words(flags) == (
        "chest_02450rpm_r1: the encoder speed before contact, 2545 rpm, differs from the "
        "commanded 2450 rpm by +3.9 % (more than 3 %)",
        "skull_00500rpm_r1: the encoder speed before contact, 483 rpm, differs from the "
        "commanded 500 rpm by -3.3 % (more than 3 %)")


def test_the_sample_prints_mains_flags_on_the_region_page_and_once_on_the_certificate(
        sample_analysis) -> None:
    """The sample's chest: seven trials whose encoder ran 3.1 to 4.1 % fast (main's sentences);
    the certificate leaves them out of the contact point's notes (it says the contact speed
    once, for the region)."""
    chest = sample_analysis.region("chest")
    assert {f.code for f in chest.flags} == {"contact_speed_differs"} and len(chest.flags) == 7
    words = tw.region_flags(sample_analysis, chest)
    assert words[0] == ("chest_02450rpm_r1: the encoder speed before contact, 2545 rpm, differs "
                        "from the commanded 2450 rpm by +3.9 % (more than 3 %)")
    assert words[-1] == ("chest_04550rpm_r2: the encoder speed before contact, 4689 rpm, "
                         "differs from the commanded 4550 rpm by +3.1 % (more than 3 %)")
    assert tw.region_flags(sample_analysis, chest, contact_speed=False) == ()
    notes = contact_page(sample_analysis, chest, 0).notes
    assert not any("encoder speed before contact" in n for n in notes)
    # in metrics.json a flag is its code and numbers
    data = json.loads(sample_analysis.to_json())
    (first, *_) = next(r for r in data["regions"] if r["key"] == "chest")["flags"]
    assert first["code"] == "contact_speed_differs" and first["commanded_rpm"] == 2450.0
    assert RegionFlag.from_dict(first) == chest.flags[0]


def test_the_speed_axis_test_reads_the_code_not_the_words() -> None:
    speed = RegionFlag("contact_speed_differs", trial_id="chest_r1", commanded_rpm=2000.0,
                       measured_rpm=2100.0, difference=0.05, tolerance=0.03)
    # a flag whose printed words begin like a contact-speed sentence is still not one
    look_alike = RegionFlag("energy_model_correction_not_applied",
                            region="chest_r1: the encoder speed before contact")
    assert tw.is_speed_axis_flag(speed) and not tw.is_speed_axis_flag(look_alike)


def test_every_code_has_words_and_a_published_meaning() -> None:
    codes = set(typing.get_args(RegionFlagCode))
    assert set(rfw._WORDS) == codes == set(REGION_FLAG_CODES)
    published = json_schema()["$defs"]["RegionFlag"]["properties"]["code"]["oneOf"]
    assert [c["const"] for c in published] == list(REGION_FLAG_CODES)
    assert all(c["description"] == REGION_FLAG_CODES[c["const"]] for c in published)
    hints = typing.get_type_hints(RegionResult)
    assert hints["flags"] == tuple[RegionFlag, ...]
    assert not {"message", "note", "text"} & {f.name for f in dataclasses.fields(RegionFlag)}


def test_no_assessment_module_words_a_region_flag() -> None:
    """The analysis never builds these sentences (the words live in the report)."""
    paths = sorted((PACKAGE / "assessment").rglob("*.py"))
    assert len(paths) > 40
    for path in paths:
        text = path.read_text(encoding="utf-8")
        for words in ("per measuring point is what labs do", "repetitions at {",
                      "does not represent this body region", "N/mm differs from",
                      "applied to the limit checks, measured", "correction asked for",
                      "encoder speed before contact,", "differs from the commanded"):
            assert words not in text, f"{path.name} builds a sentence of the report: {words!r}"


def test_the_report_finds_no_flag_by_its_words() -> None:
    """No report module tests a flag's sentence (``startswith``, ``in``) to find its kind."""
    for path in sorted(PACKAGE.joinpath("report").rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                    and node.func.attr in ("startswith", "endswith")
                    and "flag" in ast.unparse(node.func.value).lower()):
                pytest.fail(f"{path.name}:{node.lineno} reads a flag's words: "
                            f"{ast.unparse(node)}")
    source = PACKAGE.joinpath("report", "trial_warnings.py").read_text(encoding="utf-8")
    assert "startswith" not in source and "encoder speed" not in source
