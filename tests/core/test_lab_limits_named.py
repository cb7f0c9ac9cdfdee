"""Issue 27 point 4: a lab limits table under the standard's name must be the standard's; one
under another name that is laxer is listed value by value on the title page and in
metrics.json.

The red-team case: the skull's quasi-static force 130 -> 200 N, the edition still named
"ISO/TS 15066:2016": the sample's skull PASSed at 1016 rpm with no word. The table's own rules
are tested on that edit; the analysis under a laxer table on the chest's (140 -> 200 N), since
a head contact point is not permissible whatever its limit (issue 22 point 4).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest


from chest_campaign import chest_campaign  # noqa: E402

from iso15066_report.cli import main  # noqa: E402
from iso15066_report.core.standard import iso  # noqa: E402
from iso15066_report.core.standard.limits import DEFAULT_LIMITS_FILE, LimitsFileError  # noqa: E402
from iso15066_report.core.standard.limits_compare import (LimitDeviation, deviations, laxer_values,
                                                          load_lab_limits as load_limits)

DATA = Path(iso.__file__).parent / "data" / DEFAULT_LIMITS_FILE
#: Table A.2 locations 1 and 2 (middle of forehead, temple: the skull's) at 130 N.
SKULL = 'name = "Middle of forehead"\nquasi_static_force_N = 130'
TEMPLE = 'name = "Temple"\nquasi_static_force_N = 130'
#: Table A.2 locations 8 and 9 (sternum, pectoral muscle: the chest's) at 140 N.
STERNUM = 'name = "Sternum"\nquasi_static_force_N = 140'
PECTORAL = 'name = "Pectoral muscle"\nquasi_static_force_N = 140'


def _table(tmp_path: Path, *edits: tuple[str, str], name: str = "lab.toml") -> Path:
    text = DATA.read_text(encoding="utf-8")
    for old, new in edits:
        assert old in text
        text = text.replace(old, new, 1)
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _skull_200(tmp_path: Path, edition: str | None = None) -> Path:
    edits = [(SKULL, SKULL.replace("130", "200")), (TEMPLE, TEMPLE.replace("130", "200"))]
    if edition is not None:
        edits.append(('name = "ISO/TS 15066:2016"', f'name = "{edition}"'))
    return _table(tmp_path, *edits)


def _chest_200(tmp_path: Path, edition: str) -> Path:
    return _table(tmp_path, (STERNUM, STERNUM.replace("140", "200")),
                  (PECTORAL, PECTORAL.replace("140", "200")),
                  ('name = "ISO/TS 15066:2016"', f'name = "{edition}"'))


def test_the_skull_rows_are_locations_1_and_2_at_130_n():
    # the edit below changes exactly the value the issue names (the region's force is the
    # lowest of its locations', so both)
    skull = iso.body_region("skull_and_forehead")
    assert [(a.number, a.quasi_static_force_limit) for a in skull.areas] == [(1, 130.0),
                                                                              (2, 130.0)]


@pytest.mark.parametrize("edition", [None, "iso/ts 15066 : 2016"])
def test_a_laxer_table_under_the_standards_name_is_refused(tmp_path, edition):
    path = _skull_200(tmp_path, edition)
    with pytest.raises(LimitsFileError) as caught:
        load_limits(path)
    message = str(caught.value)
    assert message.startswith(f"{path}: [edition] name ") and "\n" not in message
    assert "Skull and forehead, location 1: quasi-static force 200 N (ISO/TS 15066:2016: 130 N)" \
        in message


def test_a_stricter_table_under_the_standards_name_is_refused_too(tmp_path):
    # "must equal it": a stricter value under the standard's name is still not the standard
    path = _table(tmp_path, (SKULL, SKULL.replace("130", "120")))
    with pytest.raises(LimitsFileError, match="must equal it"):
        load_limits(path)


def test_the_standards_own_values_under_its_name_load(tmp_path):
    # a byte-different copy (a comment added) with equal values is the standard
    path = _table(tmp_path, ("# ISO/TS 15066:2016 Annex A", "# a lab's copy\n# ISO/TS 15066:2016 Annex A"))
    assert deviations(load_limits(path)) == ()


def test_deviations_name_each_value_and_which_are_laxer(tmp_path):
    path = _table(tmp_path, (SKULL, SKULL.replace("130", "200")),
                  ('name = "Sternum"\nquasi_static_force_N = 140\nquasi_static_pressure_N_per_cm2 = 120',
                   'name = "Sternum"\nquasi_static_force_N = 140\nquasi_static_pressure_N_per_cm2 = 100'),
                  ('name = "ISO/TS 15066:2016"', 'name = "Company rule"'))
    table = load_limits(path)
    found = deviations(table)
    # 200 > 130 N is laxer; 100 < 120 N/cm^2 at the sternum (location 8) is stricter
    assert found == (LimitDeviation("quasi_static_force", "skull_and_forehead", 1, 200.0, 130.0),
                     LimitDeviation("quasi_static_pressure", "chest", 8, 100.0e4, 120.0e4))
    assert laxer_values(table) == found[:1]


def test_a_laxer_table_under_its_own_name_is_listed_on_page_1_and_in_metrics(tmp_path):
    folder = chest_campaign(tmp_path / "c")
    path = _chest_200(tmp_path, "Lab rule 7")
    out = tmp_path / "out"
    code = main(["analyze", str(folder), "-o", str(out), "--limits", str(path), "--quiet",
                 "--format", "html"])
    metrics = json.loads((out / "metrics.json").read_text(encoding="utf-8"))
    laxer = metrics["parameters"]["settings"]["limits_laxer"]
    assert laxer == [{"quantity": "quasi_static_force", "region": "chest",
                      "location": n, "value": 200.0, "package_value": 140.0} for n in (8, 9)]
    html = (out / "engineering.html").read_text(encoding="utf-8")
    title = html[html.index('id="title"'):html.index('id="summary"')]
    assert "Limits laxer than ISO/TS 15066:2016" in title
    assert "Chest, location 9: quasi-static force 200 N (ISO/TS 15066:2016: 140 N)" in title
    # and on the certificate's page 1, where the customer reads the verdict (issue 23)
    html = (out / "report.html").read_text(encoding="utf-8")
    page_one = html[html.index('id="verdict"'):html.index('class="contents"')]
    assert "Limits laxer than ISO/TS 15066:2016" in page_one
    assert "Chest, location 9: quasi-static force 200 N (ISO/TS 15066:2016: 140 N)" in page_one
    # the lab's table is the one the checks use: the transient limit is 400 N, so every chest
    # trial passes (the highest peak 357.4 N + U = 5 N), the cap at 2450 rpm goes, and the
    # speed stands on the highest tested speed under the first-impact line's, 4550 rpm
    # (one-sample bound of 357.4, 352.6, 353.4 N: 368.1 N <= 395 N)
    assert code == 0 and metrics["overall"]["verdict"] == "PASS"
    assert metrics["overall"]["motor_speed_rpm"] == 4550.0
    chest = next(r for r in metrics["regions"] if r["key"] == "chest")
    assert chest["permissible_speed"]["one_sample_bound"] == pytest.approx(368.1, abs=0.05)
    assert chest["permissible_speed"]["limit"] == 395.0


def test_the_cli_refuses_the_misnamed_table_before_the_analysis(tmp_path, capsys):
    folder = chest_campaign(tmp_path / "c")
    code = main(["analyze", str(folder), "-o", str(tmp_path / "out"), "--limits",
                 str(_skull_200(tmp_path)), "--quiet"])
    assert code == 2
    assert "must equal it" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


#: Table A.2 location 3 (masticatory muscle, the face's only one) at 65 N.
FACE = 'name = "Masticatory muscle"\nquasi_static_force_N = 65'


def test_regions_not_assessed_print_the_limit_of_the_table_used(tmp_path):
    # Issue 22 point 6: the summary's rows of the regions not assessed came from the package's
    # table loaded at import, with the transient value: the Face row read 130 N. Now: the
    # limit the region would be judged against, from the table the analysis used: the face
    # (head) on its quasi-static 65 N, 50 N under a lab's stricter table; the neck's 300 N
    # (2 x 150 N) stays.
    from iso15066_report.assessment.campaign.pipeline import analyze
    from iso15066_report.report.assemble import build_view

    folder = chest_campaign(tmp_path / "c")
    base = analyze(folder)
    assert dict(base.overall.not_assessed_limits)["face"] == 65.0
    lab = _table(tmp_path, (FACE, FACE.replace("65", "50")),
                 ('name = "ISO/TS 15066:2016"', 'name = "Lab rule 8"'))
    analysis = analyze(folder, limits=lab)
    assert "face" in analysis.overall.regions_not_assessed
    limits = dict(analysis.overall.not_assessed_limits)
    assert (limits["face"], limits["neck"]) == (50.0, 300.0)
    rows = {r.region: r for r in build_view(analysis).summary}
    assert rows["Face"].limit.replace("\u00a0", " ") == "50 N"
    assert rows["Face"].verdict == "NOT ASSESSED"
    assert rows["Neck"].limit.replace("\u00a0", " ") == "300 N"
