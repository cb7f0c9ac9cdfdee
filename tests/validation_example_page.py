"""The validation example of the docs (docs/validate-an-application.md): the page, its
campaign.toml and its command."""

from __future__ import annotations

import contextlib
import io
import shlex
import shutil
from pathlib import Path
from bag_writer import write_bag  # noqa: E402
from doc_blocks import DOCS, blocks  # noqa: E402
from iso15066_report.cli import main  # noqa: E402
from iso15066_report.io import load_campaign_config, read_trial  # noqa: E402
from iso15066_report.assessment.record import Analysis  # noqa: E402

PAGE = DOCS / "validate-an-application.md"


def example_toml(page: Path = PAGE) -> str:
    (toml,) = [b for b in blocks(page, "toml") if 'id = "cell7-validation"' in b]
    return toml


def example_command(page: Path = PAGE) -> list[str]:
    (line,) = [line for b in blocks(page, "bash") for line in b.splitlines()
               if line.startswith("iso15066-report analyze")]
    return shlex.split(line.split("#")[0])[1:]  # without the program name
