"""The README: short, its sections, its commands and examples executed or checked against the
code (documentation that cannot rot). Its former Python and annotated campaign.toml examples
live in docs/ now, tested by tests/e2e/test_docs_examples.py with the same assertions."""

from __future__ import annotations

import re
from pathlib import Path


from doc_blocks import DOCS, README, blocks  # noqa: E402

from iso15066_report import exit_codes  # noqa: E402

TEXT = README.read_text(encoding="utf-8")


def test_readme_is_short_and_has_the_sections_a_lab_needs() -> None:
    assert len(TEXT.splitlines()) <= 150
    headings = re.findall(r"^## (.*)$", TEXT, re.MULTILINE)
    assert headings == ["Set-up", "Your own campaign: a validation in three recordings",
                        "How to read the verdict", "Limitations", "Source paper",
                        "Documentation"]
    # what it is, in two sentences, before the first section
    intro = " ".join(TEXT.split("\n## ", 1)[0].splitlines()[1:]).strip()
    assert len(re.findall(r"[.!?](?:\s|$)", intro)) == 2
    assert "not a certification by itself" in " ".join(TEXT.split())
    assert "![" in TEXT and "(docs/report-title-page.png)" in TEXT


def test_readme_set_up_commands_come_first() -> None:
    setup = TEXT.split("## Set-up", 1)[1].split("\n## ", 1)[0]
    commands = [line for b in blocks(README, "bash") for line in b.splitlines()]
    assert commands[:4] == [
        "python3 -m venv .venv && . .venv/bin/activate",
        "sudo apt-get install libpango-1.0-0 libpangoft2-1.0-0 fonts-dejavu-core",
        # the PDF is the default output: the first command installs its extra
        "python3 -m pip install -e '.[pdf]' && iso15066-report analyze sample_logs -o report --force",
        "python3 -m pip install -e '.[test]' && python3 -m pytest -n auto --dist loadfile",
    ]
    assert all(c in setup for c in commands[:4])
    ci = (README.parent / ".ci" / "run").read_text(encoding="utf-8")
    # the Debian packages the README names are the ones CI installs
    for package in ("libpango-1.0-0", "libpangoft2-1.0-0", "fonts-dejavu-core",
                    "poppler-utils", "chromium"):
        assert package in setup and package in ci, package
    # CI runs the README's test command
    assert "python3 -m pytest -q -n auto --dist loadfile" in ci


def test_readme_validation_example_is_the_one_the_suite_runs() -> None:
    # tests/e2e/test_docs_validation_example.py builds the three bag folders, writes this
    # campaign.toml, runs this command and checks PASS, exit 0: the README shows the same.
    from validation_example_page import PAGE, example_command, example_toml

    assert example_toml(README) == example_toml(PAGE)
    assert example_command(README) == example_command(PAGE)
    assert len(example_toml(README).strip().splitlines()) <= 10


def test_readme_exit_codes_are_the_ones_the_command_line_returns() -> None:
    table = TEXT.split("## How to read the verdict", 1)[1].split("\n## ", 1)[0]
    rows = re.findall(r"^\| (\d) \|\s*([A-Z ]*?)\s*\| (.*) \|$", table, re.MULTILINE)
    codes = {value for name, value in vars(exit_codes).items()
             if name.startswith("EXIT_") and isinstance(value, int)}
    # one row per exit code exit_codes.py defines, in order
    assert [int(code) for code, _, _ in rows] == sorted(codes)
    assert (exit_codes.EXIT_PASS, exit_codes.EXIT_FAIL, exit_codes.EXIT_INCOMPLETE,
            exit_codes.EXIT_CHARACTERISED) == (0, 1, 4, 5)
    # `analyze --help` gives each verdict word the README names under the same code
    entries = re.split(r"\n  (?=\d  )", exit_codes.EXIT_CODES_HELP)
    help_by_code = {int(e.strip()[0]): " ".join(e.split()) for e in entries[1:]}
    for code, verdict, meaning in rows:
        for word in filter(None, (w.strip() for w in verdict.split(" or "))):
            assert f"{word}:" in help_by_code[int(code)], (code, word)
        # and the row's first words are the help's (the README may shorten the rest)
        first = " ".join(meaning.replace("`", "").split()[:4])
        assert first in help_by_code[int(code)], (code, first)


def test_readme_links_every_task_page() -> None:
    for page in ("record-on-ros2.md", "device-only.md", "validate-an-application.md",
                 "characterise-a-speed.md", "plan-next-tests.md", "tune-and-calibrate.md",
                 "fleet.md", "metrics-json.md", "verdict.md", "limitations.md",
                 "campaign-toml.md", "benchmarks.md", "index.md"):
        assert f"(docs/{page}" in TEXT, page
        assert (DOCS / page).is_file()
