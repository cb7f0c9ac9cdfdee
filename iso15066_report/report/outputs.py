"""Write every output of ``analyze`` into a fresh folder, then put the whole set in place.

A reader of OUTDIR sees the old set of files or the new one, never a mix (a kill in the old
file-by-file replacement left metrics.json saying FAIL beside a report.html saying PASS):

1. under an exclusive lock of OUTDIR (:func:`.swap.output_lock`: a second run fails at once),
   staging folders of killed earlier runs are removed (:func:`.swap.remove_stale_staging`);
2. every file is written into a new hidden staging folder beside OUTDIR (same file system),
   with ``manifest.json`` listing the product's files and their SHA-256;
3. a missing OUTDIR becomes the staging folder by one rename; an existing one (``--force``)
   trades places with it in one exchange where the kernel has one, else the files move in one by
   one with ``os.replace``, the manifest last (:func:`.swap.replace_files`), and the old set
   is removed. Only the product's own files are replaced: the files an earlier run listed in
   its manifest. Any other file in OUTDIR (the user's) is carried into the new folder by a hard
   link, untouched; a folder that holds output-named files without a manifest is refused
   (they might be the user's).

SIGTERM during the write removes the staging folder (:func:`.swap.terminate_cleanly`); a
failed run leaves OUTDIR as it was.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
from pathlib import Path
from typing import Callable, Iterable

from ..assessment.record import Analysis
from ..core.standard import speed_axis
from ..errors import ReportError
from .render import render_reports
from .swap import output_lock, remove_stale_staging, replace_files, staging_dir, terminate_cleanly
from .tables import write_tables

#: The manifest of an output folder: which files the product wrote there.
MANIFEST = "manifest.json"
#: Every file ``analyze`` may write, in the order it writes them (the manifest last).
OUTPUT_FILES = ("metrics.json", "impacts.csv", "regions.csv", "plan.csv", "report.html",
                "report.pdf", "engineering.html", "engineering.pdf", MANIFEST)
FORMATS = ("html", "pdf")
#: The certificate (``report.*``) and the engineering report (``engineering.*``).
REPORTS = ("certificate", "engineering")


class OutputDirectoryError(ReportError, FileExistsError):
    """The output folder exists and holds files, and ``--force`` was not given (or it holds
    output-named files the product did not write)."""


def _manifest_files(outdir: Path) -> set[str] | None:
    """Names an earlier run listed in ``outdir/manifest.json``; None without a readable one."""
    try:
        data = json.loads((outdir / MANIFEST).read_text(encoding="utf-8"))
        names = {str(entry["path"]) for entry in data["files"]}
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return names | {MANIFEST}


def check_output_dir(outdir: Path, *, force: bool) -> None:
    """Refuse a non-empty ``outdir`` unless ``force``; refuse a path that is a file; with
    ``force``, refuse output-named files that no manifest says the product wrote."""
    outdir = Path(outdir)
    if outdir.exists() and not outdir.is_dir():
        raise OutputDirectoryError(f"{outdir}: exists and is not a folder")
    if not outdir.is_dir() or not any(outdir.iterdir()):
        return
    if not force:
        raise OutputDirectoryError(
            f"{outdir}: folder is not empty; pass --force to replace the report in it (only "
            "the files an earlier run listed in its manifest.json; other files are kept)"
        )
    ours = _manifest_files(outdir) or set()
    foreign = sorted(p.name for p in outdir.iterdir()
                     if p.name in OUTPUT_FILES and p.name not in ours)
    if foreign:
        raise OutputDirectoryError(
            f"{outdir}: {', '.join(foreign)} {'is' if len(foreign) == 1 else 'are'} not listed "
            f"in a {MANIFEST} of this program, so --force does not replace "
            f"{'it' if len(foreign) == 1 else 'them'}; move {'it' if len(foreign) == 1 else 'them'}"
            " away or choose another output folder"
        )


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _write_manifest(staging: Path, names: list[str]) -> None:
    files = [{"path": name, "sha256": _sha256(staging / name)} for name in names]
    text = json.dumps({"written_by": "iso15066-report", "files": files}, indent=1)
    (staging / MANIFEST).write_text(text + "\n", encoding="utf-8")


def _carry_over(old: Path, staging: Path, ours: set[str]) -> list[str]:
    """Hard-link every entry of ``old`` that is not the product's into ``staging``."""
    kept = []
    for entry in sorted(old.iterdir(), key=lambda p: p.name):
        if entry.name in ours:
            continue
        target = staging / entry.name
        if entry.is_dir() and not entry.is_symlink():
            shutil.copytree(entry, target, symlinks=True, copy_function=_link_or_copy)
        else:
            _link_or_copy(entry, target)
        kept.append(entry.name)
    return kept


def _link_or_copy(source: str | Path, target: str | Path) -> None:
    if Path(source).is_symlink():
        os.symlink(os.readlink(source), target)
        return
    try:
        os.link(source, target)
    except OSError:
        shutil.copy2(source, target)


def write_outputs(
    analysis: Analysis, outdir: Path, *, formats: Iterable[str] = FORMATS, force: bool = False,
    log: Callable[[str], None] | None = None, reports: Iterable[str] = REPORTS,
    campaign_folder: Path | None = None,
) -> list[Path]:
    """Write ``metrics.json``, the CSV tables, the requested reports and ``manifest.json`` into
    ``outdir`` as one set (see the module docstring).

    Parameters
    ----------
    analysis : Analysis
    outdir : Path
        Created when missing. An existing non-empty folder needs ``force``; then the files of
        the earlier report (its manifest) are replaced or removed, other files are kept.
    formats : iterable of str
        Subset of ``("html", "pdf")``.
    reports : iterable of str
        Subset of ``("certificate", "engineering")``; metrics.json and the CSV tables are the
        same whichever are written.
    campaign_folder : Path, optional
        The campaign folder, for the certificate's set-up photos.
    log : callable, optional
        Receives one line saying what ``force`` replaced, removed and kept.

    Returns
    -------
    list of Path
        The files written, in :data:`OUTPUT_FILES` order.
    """
    outdir = Path(outdir)
    wanted, chosen = set(formats), set(reports)
    unknown = wanted - set(FORMATS)
    if unknown:
        raise ValueError(f"unknown report format(s) {sorted(unknown)}; choose from html, pdf")
    if chosen - set(REPORTS):
        raise ValueError(f"unknown report(s) {sorted(chosen - set(REPORTS))}; choose from "
                         "certificate, engineering")
    parent = outdir.absolute().parent
    parent.mkdir(parents=True, exist_ok=True)
    # every speed in the tables and reports in the campaign's unit (rpm or mm/s)
    with speed_axis.using(analysis.speed_axis), output_lock(parent, outdir.name), \
            terminate_cleanly():
        check_output_dir(outdir, force=force)  # again under the lock: another run may be done
        remove_stale_staging(parent, outdir.name)
        staging = staging_dir(parent, outdir.name)
        try:
            (staging / "metrics.json").write_bytes((analysis.to_json() + "\n").encode("utf-8"))
            write_tables(analysis, staging)
            if wanted and chosen:
                render_reports(analysis, staging, wanted, chosen, campaign_folder)
            written = [name for name in OUTPUT_FILES if (staging / name).exists()]
            _write_manifest(staging, written)
            written.append(MANIFEST)
            if outdir.is_dir() and any(outdir.iterdir()):
                ours = _manifest_files(outdir) or set()
                kept = _carry_over(outdir, staging, ours)
                old = sorted(ours & {p.name for p in outdir.iterdir()})
                gone = [n for n in old if n not in written]
                replace_files(staging, outdir, written, gone)
                if log is not None:
                    log(f"{outdir}: replaced the earlier report ({', '.join(old)})"
                        + (f"; removed {', '.join(gone)} (not written by this run)" if gone else "")
                        + (f"; kept {', '.join(kept)} (not ours)" if kept else ""))
                shutil.rmtree(staging, ignore_errors=True)  # now the old set (or what is left of it)
            else:
                if os.name == "nt" and outdir.is_dir():
                    outdir.rmdir()  # an empty folder: Windows renames no folder over one
                os.rename(staging, outdir)  # replaces an empty folder too (POSIX rename)
        except BaseException:
            shutil.rmtree(staging, ignore_errors=True)
            raise
    return [outdir / name for name in written]
