"""``analyze``'s output folder and files get the usual modes given the umask, like any the user makes.

``tempfile.mkdtemp`` makes 0700 folders; the staging folder becomes OUTDIR by a rename, so it
must be made with the default 0777 less the umask (0755 under umask 022), and the files with
0666 less the umask (0644).
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from iso15066_report.report.outputs import OUTPUT_FILES, write_outputs

from example_analysis import example_analysis  # noqa: E402  (hand-built Analysis, no logs)


def _mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


@pytest.mark.parametrize(("umask", "formats", "folder_mode", "file_mode"), [
    (0o022, ("html", "pdf"), 0o755, 0o644),  # the usual umask: the brief's numbers
    (0o027, ("html",), 0o750, 0o640),        # another umask: follows it, not a fixed 0755
])
def test_output_folder_and_files_follow_the_umask(tmp_path: Path, umask: int,
                                                  formats: tuple[str, ...], folder_mode: int,
                                                  file_mode: int) -> None:
    outdir = tmp_path / "nested" / "report"
    previous = os.umask(umask)
    try:
        written = write_outputs(example_analysis(), outdir, formats=formats)
    finally:
        os.umask(previous)
    assert _mode(outdir) == folder_mode
    # Every file analyze writes for these formats, each with the umask's file mode (the
    # hand-built analysis has no plan, so no plan.csv).
    # Both reports (the certificate report.*, the engineering report engineering.*).
    expected = [n for n in OUTPUT_FILES
                if (not n.startswith(("report.", "engineering.")) or n.split(".")[1] in formats)
                and n != "plan.csv"]
    assert [p.name for p in written] == expected
    assert {p.name: _mode(p) for p in written} == {n: file_mode for n in expected}
    # The parent it had to create too, and nothing of the staging folder left beside.
    assert _mode(outdir.parent) == folder_mode
    assert [p.name for p in outdir.parent.iterdir()] == ["report"]
