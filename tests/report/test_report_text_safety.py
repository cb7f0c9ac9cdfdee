"""Issue 14: text from the logs cannot mislead or stall the report.

A campaign made here carries a trial name with NUL, a right-to-left override and a spreadsheet
formula, and campaign notes with one 4000-character word (the bound of campaign.toml; a
10,000-character word took WeasyPrint 226 s to lay out).
"""

from __future__ import annotations

import csv
import re
from pathlib import Path


from campaign_fuzz import BASE_TRIALS, copy_trial, sample_config  # noqa: E402

from iso15066_report.cli import main  # noqa: E402
from iso15066_report.report.text import (  # noqa: E402
    LONG_WORD,
    break_long_words,
    csv_cell,
    display_text,
    strip_controls,
)

EVIL_ID = "=HYPERLINK(\"http://x\")\u202egnp.exe\x00"


def test_text_helpers_strip_break_and_quote():
    assert strip_controls("a\x00b\u202ec\u2066d\x1be\tf\ng") == "abcde\tf\ng"
    broken = break_long_words("w" * 1000)
    assert max(len(part) for part in broken.split("\u200b")) <= LONG_WORD
    assert break_long_words("0" * 64) == "0" * 64  # a SHA-256 digest keeps its form
    assert display_text("x" * 20_000).endswith("[15000 more characters cut]")
    for formula in ("=1+1", "+1", "-1+cmd", "@SUM(A1)", "\t=1"):
        assert csv_cell(formula).startswith("'")
    assert csv_cell("chest") == "chest"


def test_report_of_misleading_names_and_a_long_word(tmp_path, capsys):
    config = sample_config()
    folder = tmp_path / "c"
    folder.mkdir()
    copy_trial(folder, BASE_TRIALS[0], config, trial_id=EVIL_ID)
    toml = folder / "campaign.toml"
    text = toml.read_text(encoding="utf-8")
    notes = re.search(r'^notes = ".*"$', text, re.M).group(0)
    toml.write_text(text.replace(notes, 'notes = "' + "N" * 4000 + '"'), encoding="utf-8")
    out = tmp_path / "out"
    code = main(["analyze", str(folder), "-o", str(out)])
    printed = capsys.readouterr().out
    assert code in (0, 4, 5)  # the run itself is fine: one trial, no rejection
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "\u202e" not in html and "\x00" not in html
    assert "gnp.exe" in html  # the name is shown, only its controls are gone
    # the words a reader sees: the package's embedded images (a pressure map's PNG as a data
    # URI, issue 23) are markup, not text, and are left out of the count
    words = re.split(r"[\s\u200b<>]", re.sub(r'"data:image/[a-z]+;base64,[A-Za-z0-9+/=]*"',
                                               '""', html))
    longest = max(len(w) for w in words)
    assert longest < 1000  # the 4000-character word got break opportunities
    assert (out / "report.pdf").stat().st_size > 10_000
    assert "\u202e" not in printed and "\x00" not in printed
    with open(out / "impacts.csv", newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    assert rows[0]["trial_id"].startswith("'=HYPERLINK")  # shown as text, never run
    assert float(rows[0]["peak_force_N"]) > 0  # numbers untouched
