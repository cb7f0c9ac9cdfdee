"""A fleet whose campaigns give their dates as a lab writes them: the record's date is the
recordings' (ISO 8601) when they have one, else campaign.toml's ``[campaign] date`` as written
("22.12.2026" is a valid entry there). The summary used to parse every date as ISO and the
whole fleet summary failed (ValueError) after every campaign had been analysed; a date that is
not an ISO date now keeps its row in fleet.csv and is named under the trends instead of being
drawn at a guessed place on the date axis."""

from __future__ import annotations

import csv
import dataclasses
import datetime as dt
from pathlib import Path

from example_analysis import example_analysis
from iso15066_report.fleet.runner import CampaignOutcome
from iso15066_report.fleet.summary import calendar_date, series, write_summary


def _campaigns(tmp_path: Path, dates: list[str]) -> list[CampaignOutcome]:
    base = example_analysis()
    outcomes = []
    for k, date in enumerate(dates):
        analysis = dataclasses.replace(base, campaign=dataclasses.replace(
            base.campaign, date=date, id=f"C{k}"))
        folder = tmp_path / f"c{k}"
        folder.mkdir()
        (folder / "metrics.json").write_text(analysis.to_json(), encoding="utf-8")
        outcomes.append(CampaignOutcome(f"C{k}", str(folder), str(folder), "analysed", 0))
    return outcomes


def test_a_lab_date_that_is_not_iso_is_listed_not_drawn_and_the_summary_is_written(
        tmp_path: Path) -> None:
    outcomes = _campaigns(tmp_path, ["2026-11-03", "22.12.2026", "2026-12-01"])
    out = tmp_path / "fleet"
    out.mkdir()
    written = write_summary(outcomes, out)
    assert [p.name for p in written] == ["fleet.csv", "fleet.html"]
    with (out / "fleet.csv").open(encoding="utf-8") as f:
        dates = {row["campaign_id"]: row["date"] for row in csv.DictReader(f)}
    assert dates == {"C0": "2026-11-03", "C1": "22.12.2026", "C2": "2026-12-01"}  # as written
    (points,) = series(outcomes).values()  # one actuator and controller: one series
    assert [(p.campaign_id, p.date) for p in points] == [
        ("C0", dt.date(2026, 11, 3)), ("C2", dt.date(2026, 12, 1))]  # in date order
    page = (out / "fleet.html").read_text(encoding="utf-8")
    assert "Not on a trend" in page and "C1 (22.12.2026)" in page
    assert "C0 (" not in page and "C2 (" not in page


def test_only_iso_dates_are_calendar_days() -> None:
    assert calendar_date("2026-02-28") == dt.date(2026, 2, 28)
    assert calendar_date("2026-02-28T23:59:59+01:00") == dt.date(2026, 2, 28)
    for text in ("28.02.2026", "02/28/2026", "2026-02-30", "Feb 2026", ""):
        assert calendar_date(text) is None, text
