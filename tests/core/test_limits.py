"""The limits data file (ISO/TS 15066:2016 Tables A.2, A.3) and the validation of a lab's own.

Expected values: ISO/TS 15066:2016 Table A.2 (29 locations, pressures in N/cm^2, forces per
region in N) as reproduced in the public sources the data file names (A, B); Table A.3 and the
seed paper's Table 1 for K.
"""

from __future__ import annotations

import re
import tomllib
import zipfile
from pathlib import Path

import pytest

from iso15066_report.core.standard import iso
from iso15066_report.core.standard.limits import DEFAULT_LIMITS_FILE, REGION_KEYS, LimitsFileError
from iso15066_report.core.standard.limits_file import default_limits, load_limits

DATA = Path(iso.__file__).parent / "data" / DEFAULT_LIMITS_FILE

#: Table A.2: location number -> (region key, name, quasi-static pressure [N/cm^2], force [N]).
TABLE_A2 = {
    1: ("skull_and_forehead", "Middle of forehead", 130, 130),
    2: ("skull_and_forehead", "Temple", 110, 130),
    3: ("face", "Masticatory muscle", 110, 65),
    4: ("neck", "Neck muscle", 140, 150),
    5: ("neck", "Seventh neck muscle", 210, 150),
    6: ("back_and_shoulders", "Shoulder joint", 160, 210),
    7: ("back_and_shoulders", "Fifth lumbar vertebra", 210, 210),
    8: ("chest", "Sternum", 120, 140),
    9: ("chest", "Pectoral muscle", 170, 140),
    10: ("abdomen", "Abdominal muscle", 140, 110),
    11: ("pelvis", "Pelvic bone", 210, 180),
    12: ("upper_arms_and_elbow_joints", "Deltoid muscle", 190, 150),
    13: ("upper_arms_and_elbow_joints", "Humerus", 220, 150),
    14: ("lower_arms_and_wrist_joints", "Radial bone", 190, 160),
    15: ("lower_arms_and_wrist_joints", "Forearm muscle", 180, 160),
    16: ("lower_arms_and_wrist_joints", "Arm nerve", 180, 160),
    17: ("hands_and_fingers", "Forefinger pad D", 300, 140),
    18: ("hands_and_fingers", "Forefinger pad ND", 270, 140),
    19: ("hands_and_fingers", "Forefinger end joint D", 280, 140),
    20: ("hands_and_fingers", "Forefinger end joint ND", 220, 140),
    21: ("hands_and_fingers", "Thenar eminence", 200, 140),
    22: ("hands_and_fingers", "Palm D", 260, 140),
    23: ("hands_and_fingers", "Palm ND", 260, 140),
    24: ("hands_and_fingers", "Back of the hand D", 200, 140),
    25: ("hands_and_fingers", "Back of the hand ND", 190, 140),
    26: ("thighs_and_knees", "Thigh muscle", 250, 220),
    27: ("thighs_and_knees", "Kneecap", 220, 220),
    28: ("lower_legs", "Middle of shin", 220, 130),
    29: ("lower_legs", "Calf muscle", 210, 130),
}


def test_default_table_has_the_29_locations_of_table_a2_with_their_limits() -> None:
    """Every row of Table A.2: region, name, pressure (stored in Pa: 1 N/cm^2 = 1e4 Pa, exact
    for these integers), force, and the transient values at 2x (Table A.2 footnote)."""
    table = default_limits()
    found = {a.number: (r.key, a) for r in table.regions for a in r.areas}
    assert sorted(found) == list(range(1, 30))
    for number, (key, name, pressure, force) in TABLE_A2.items():
        region_key, area = found[number]
        assert (region_key, area.name) == (key, name)
        assert area.quasi_static_pressure_limit == pressure * 1.0e4
        assert area.transient_pressure_limit == 2 * pressure * 1.0e4
        assert area.quasi_static_force_limit == force
        assert area.transient_force_limit == 2 * force
        assert area.source == f"ISO/TS 15066:2016 Table A.2 row {number} ({name})"


def test_every_row_of_the_data_file_cites_its_source_and_a_check() -> None:
    """Each row says where its values come from (the standard's table and row) and against
    which public reproduction it was checked (A, B, C, S as the file's header explains)."""
    data = tomllib.loads(DATA.read_text(encoding="utf-8"))
    for row in data["region"]:
        assert re.fullmatch(r"ISO/TS 15066:2016 Table A\.3 row \d+ .*", row["source"])
        assert set(row["checked"].split(",")) <= {"A", "B", "C", "S"}
    for row in data["location"]:
        assert row["source"].startswith(f"ISO/TS 15066:2016 Table A.2 row {row['number']} ")
        assert set(row["checked"].split(",")) <= {"A", "B", "C", "S"}
    assert data["edition"]["pressure_unit"] == "N/cm^2"


def test_region_force_is_the_lowest_of_its_locations_and_head_regions_advise_against() -> None:
    table = default_limits()
    for region in table.regions:
        assert region.quasi_static_force_limit == min(a.quasi_static_force_limit
                                                      for a in region.areas)
    advised = [r.key for r in table.regions if r.transient_contact_advised_against]
    assert advised == ["skull_and_forehead", "face"]


def test_most_conservative_location_is_the_lowest_pressure_limit() -> None:
    """Chest: sternum 120 < pectoral muscle 170 N/cm^2; skull: temple 110 < forehead 130;
    hand: back of the hand ND 190 is the lowest of the nine hand locations."""
    assert iso.body_region("chest").most_conservative_area().number == 8
    assert iso.body_region("skull").most_conservative_area().name == "Temple"
    assert iso.body_region("hand").most_conservative_area().number == 25
    assert iso.body_region("chest").area("9").name == "Pectoral muscle"
    assert iso.body_region("chest").area("sternum").number == 8


def test_the_table_reports_its_edition_and_the_files_sha256() -> None:
    import hashlib

    table = default_limits()
    assert table.edition == "ISO/TS 15066:2016"
    assert table.sha256 == hashlib.sha256(DATA.read_bytes()).hexdigest()
    assert table.transient_multiplier == 2.0


def _lab_table(tmp_path: Path, edit: str, replacement: str) -> Path:
    text = DATA.read_text(encoding="utf-8")
    assert edit in text
    path = tmp_path / "lab_limits.toml"
    path.write_text(text.replace(edit, replacement, 1), encoding="utf-8")
    return path


def test_a_lab_table_in_the_same_format_loads_with_its_own_values(tmp_path: Path) -> None:
    """A stricter company rule: sternum 100 N/cm^2 instead of 120; everything else equal. It
    goes under its own name (under the standard's it is refused: test_lab_limits_named.py)."""
    path = _lab_table(tmp_path, 'name = "Sternum"\nquasi_static_force_N = 140\n'
                      'quasi_static_pressure_N_per_cm2 = 120',
                      'name = "Sternum"\nquasi_static_force_N = 140\n'
                      'quasi_static_pressure_N_per_cm2 = 100')
    path.write_text(path.read_text(encoding="utf-8").replace(
        'name = "ISO/TS 15066:2016"', 'name = "Company rule 2026"', 1), encoding="utf-8")
    table = load_limits(path)
    assert table.region("chest").area(8).quasi_static_pressure_limit == 100 * 1.0e4
    assert table.file == str(path) and table.sha256 != default_limits().sha256


@pytest.mark.parametrize(("edit", "replacement", "message"), [
    ('quasi_static_pressure_N_per_cm2 = 190\nsource = "ISO/TS 15066:2016 Table A.2 row 12',
     'quasi_static_pressure_N_per_cm2 = -190\nsource = "ISO/TS 15066:2016 Table A.2 row 12',
     "location 12 ('Deltoid muscle'): 'quasi_static_pressure_N_per_cm2' must be a positive "
     "number, got -190"),
    ('effective_mass_kg = 1.2', 'effective_mass_kg = 0.0',
     "region 3 ('neck'): 'effective_mass_kg' must be a positive number, got 0.0"),
    ('pressure_unit = "N/cm^2"', 'pressure_unit = "kPa"',
     "[edition]: 'pressure_unit' must be 'N/cm^2'"),
    ('key = "pelvis"', 'key = "hips"', "region 7 ('hips'): unknown body region 'hips'"),
    ('name = "Kneecap"\n', 'name = "Kneecap"\nfriction = 0.3\n',
     "location 27 ('Kneecap'): unknown key 'friction'"),
    # Table A.2: transient = 2 x quasi-static; 2.5 would pass a 350 N chest contact (280 N).
    ('transient_multiplier = 2.0', 'transient_multiplier = 2.5',
     "[edition]: 'transient_multiplier' must be at most 2 (ISO/TS 15066:2016 Table A.2"),
    ('transient_multiplier = 2.0', 'transient_multiplier = 0.5',
     "[edition]: 'transient_multiplier' must be at least 1"),
])
def test_a_broken_limits_file_is_rejected_naming_the_row(tmp_path: Path, edit: str,
                                                         replacement: str, message: str) -> None:
    path = _lab_table(tmp_path, edit, replacement)
    with pytest.raises(LimitsFileError) as caught:
        load_limits(path)
    assert str(caught.value).startswith(f"{path}: ")
    assert message in str(caught.value)


def test_a_table_missing_a_region_is_rejected(tmp_path: Path) -> None:
    data = DATA.read_text(encoding="utf-8")
    start = data.index('[[region]]\nkey = "lower_legs"')
    end = data.index("[[location]]")
    path = tmp_path / "short.toml"
    path.write_text(data[:start] + data[end:], encoding="utf-8")
    with pytest.raises(LimitsFileError, match="no \\[\\[region\\]\\] row for lower_legs"):
        load_limits(path)
    assert REGION_KEYS[-1] == "lower_legs"


def test_not_toml_and_missing_file_are_clear_errors(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("[edition\n", encoding="utf-8")
    with pytest.raises(LimitsFileError, match="bad.toml: not a TOML limits file"):
        load_limits(bad)
    with pytest.raises(LimitsFileError, match="cannot read limits file"):
        load_limits(tmp_path / "absent.toml")


def test_the_wheel_ships_the_data_file(tmp_path: Path) -> None:
    """Built with hatchling from the source tree (no network): the table is inside the wheel
    where :func:`default_limits` looks for it (``iso15066_report/core/standard/data/``)."""
    hatchling = pytest.importorskip("hatchling.builders.wheel")
    root = Path(iso.__file__).parents[3]  # the source tree
    builder = hatchling.WheelBuilder(str(root))
    wheel = next(iter(builder.build(directory=str(tmp_path), versions=["standard"])))
    with zipfile.ZipFile(wheel) as archive:
        names = archive.namelist()
    assert f"iso15066_report/core/standard/data/{DEFAULT_LIMITS_FILE}" in names


def test_cli_rejects_a_broken_limits_file_before_the_analysis(tmp_path: Path, capsys) -> None:
    """``--limits FILE`` with a bad row: exit 2 (a usage/input error), one line naming the
    file and the row, and no output folder written."""
    from iso15066_report.cli import main

    path = _lab_table(tmp_path, 'effective_mass_kg = 1.2', 'effective_mass_kg = -1.2')
    sample = Path(iso.__file__).parents[3] / "sample_logs"
    code = main(["analyze", str(sample), "-o", str(tmp_path / "out"), "--limits", str(path),
                 "--quiet"])
    assert code == 2
    err = capsys.readouterr().err
    assert "region 3 ('neck'): 'effective_mass_kg' must be a positive number, got -1.2" in err
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


def test_analysis_names_the_edition_and_sha256_of_the_table_it_used(tmp_path: Path) -> None:
    """A lab table passed to analyze() is the one the Analysis records (edition, file,
    SHA-256), and its stricter limit is the one the checks use."""
    import hashlib

    from iso15066_report.assessment.campaign.pipeline import analyze

    text = DATA.read_text(encoding="utf-8").replace(
        'name = "ISO/TS 15066:2016"', 'name = "Company rule 2026 (ISO/TS 15066:2016 - 10 %)"', 1)
    path = tmp_path / "company.toml"
    path.write_text(text, encoding="utf-8")
    table = load_limits(path)
    assert table.edition.startswith("Company rule 2026")
    assert table.sha256 == hashlib.sha256(path.read_bytes()).hexdigest()
    campaign = tmp_path / "campaign"
    campaign.mkdir()
    analysis = analyze(campaign, limits=path)
    settings = analysis.parameters.settings
    assert settings.limits_edition == table.edition
    assert settings.limits_sha256 == table.sha256
    assert settings.limits_file == "company.toml"


def test_a_lab_limits_file_is_listed_among_the_input_files_with_its_sha256(tmp_path: Path
                                                                          ) -> None:
    """The verdicts depend on the lab's table as much as on the logs: ``--limits FILE`` (outside
    the campaign folder: listed by its name) and ``[analysis] limits`` (inside: its path
    relative to the folder) are input files of metrics.json and of the report's appendix, with
    the SHA-256 of the file's bytes (hashlib, the same digest the edition line prints); the
    package's own table is not an input file (its SHA-256 is on the edition line)."""
    import hashlib
    import json
    import tomllib

    import tomli_w

    from iso15066_report.cli import main

    from campaign_subset import subset_campaign

    source = Path(__file__).parents[1] / "csv_campaign"
    campaign = subset_campaign(source, tmp_path / "campaign", ["chest_02000rpm_r1"])
    text = DATA.read_text(encoding="utf-8").replace(
        'name = "ISO/TS 15066:2016"', 'name = "Company rule 2026"', 1)
    outside = tmp_path / "company.toml"
    outside.write_text(text, encoding="utf-8")
    digest = hashlib.sha256(outside.read_bytes()).hexdigest()

    def inputs(out: Path) -> dict[str, tuple[str, str]]:
        data = json.loads((out / "metrics.json").read_text(encoding="utf-8"))
        return {f["path"]: (f["sha256"], f["status"]) for f in data["inputs"]}

    main(["analyze", str(campaign), "-o", str(tmp_path / "builtin"), "--quiet", "--format", "html"])
    assert not [p for p, (_, status) in inputs(tmp_path / "builtin").items()
                if status == "limits"]

    main(["analyze", str(campaign), "-o", str(tmp_path / "cli"), "--limits", str(outside),
          "--quiet", "--format", "html"])
    assert inputs(tmp_path / "cli")["company.toml"] == (digest, "limits")
    html = (tmp_path / "cli" / "report.html").read_text(encoding="utf-8")
    assert html.count(digest) >= 2  # the edition line and the input files' table

    (campaign / "rules").mkdir()
    (campaign / "rules" / "lab.toml").write_text(text, encoding="utf-8")
    config = tomllib.loads((campaign / "campaign.toml").read_text(encoding="utf-8"))
    config.setdefault("analysis", {})["limits"] = "rules/lab.toml"
    (campaign / "campaign.toml").write_text(tomli_w.dumps(config), encoding="utf-8")
    main(["analyze", str(campaign), "-o", str(tmp_path / "toml"), "--quiet", "--format", "html"])
    assert inputs(tmp_path / "toml")["rules/lab.toml"] == (digest, "limits")


@pytest.mark.parametrize("key", ["skull_and_forehead", "face"])
def test_a_lab_table_without_the_head_rule_keeps_it(tmp_path: Path, key: str) -> None:
    """A lab table that leaves out ``transient_contact_advised_against`` (a careless copy of
    the format): the head regions keep the standard's rule, so the permissible speed stays
    derived against the quasi-static limit (130 N for the skull, 65 N for the face: Table A.2)
    and not twice it; the other regions keep none (chest: 280 N transient)."""
    from iso15066_report.assessment.impacts.limit_checks import speed_force_limit

    path = tmp_path / "lab.toml"
    path.write_text(DATA.read_text(encoding="utf-8").replace(
        "transient_contact_advised_against = true\n", ""), encoding="utf-8")
    table = load_limits(path)
    region = table.region(key)
    assert region.transient_contact_advised_against
    assert speed_force_limit(region) == (TABLE_A2_FORCE[key], "quasi-static")
    assert speed_force_limit(table.region("chest")) == (280.0, "transient")


@pytest.mark.parametrize("key", ["skull_and_forehead", "face"])
def test_a_lab_table_cannot_lift_the_head_rule(tmp_path: Path, key: str) -> None:
    """An explicit false for a head region is an error naming the row and the setting that
    judges the head at the transient limit deliberately (and says so in the report)."""
    data = DATA.read_text(encoding="utf-8")
    start = data.index(f'key = "{key}"')
    end = data.index("[[region]]", start)
    path = tmp_path / "lab.toml"
    path.write_text(data[:start] + data[start:end].replace(
        "transient_contact_advised_against = true", "transient_contact_advised_against = false")
        + data[end:], encoding="utf-8")
    with pytest.raises(LimitsFileError) as caught:
        load_limits(path)
    message = str(caught.value)
    assert message.startswith(f"{path}: region ") and f"({key!r})" in message
    assert "head_transient_limit" in message and "\n" not in message


#: [N] Table A.2 quasi-static force of the head regions (TABLE_A2 above: locations 1-3).
TABLE_A2_FORCE = {"skull_and_forehead": 130.0, "face": 65.0}
