"""Many campaigns on Dask distributed: ``iso15066-report fleet ROOT -o OUTDIR``.

Every folder under ROOT holding a ``campaign.toml`` is a campaign. Each one is a Dask task
(:func:`run_campaign`, one campaign per worker process, its trials read serially) that writes
the campaign's report into ``OUTDIR/<campaign id>/`` exactly as ``iso15066-report analyze
FOLDER -o OUTDIR/<campaign id>`` writes it (the ``command`` recorded in metrics.json is that
command). The scheduler is a :class:`distributed.LocalCluster` sized to the machine (one
single-threaded worker process per core) or the user's cluster (``--scheduler
tcp://HOST:PORT``, started with ``dask scheduler`` and ``dask worker``; ROOT and OUTDIR must
then be the same paths on every worker, e.g. a shared file system).

Reruns: a campaign whose inputs (every file of its folder, by SHA-256, with the analysis
options and the package version) are those recorded in ``OUTDIR/<id>/fleet-inputs.json`` is
skipped, its report kept; ``force`` redoes it. A campaign that fails (bad campaign.toml, no
trial, a bug) is reported with its one-line error and the others go on. The summary
(:mod:`.summary`) is written last: ``fleet.csv`` and ``fleet.html``.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import re
import sys
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

from ..version import __version__
from ..errors import CampaignConfigError, ReportError
from ..input_files import MAX_TEXT_FILE, open_regular, read_regular

STATE_FILE = "fleet-inputs.json"
"""In each campaign's output folder: the SHA-256 of its inputs when its report was written."""

CAMPAIGN_FILE = "campaign.toml"

SUMMARY_NAMES = ("fleet.csv", "fleet.html", STATE_FILE)
"""Files the fleet writes in its output folder beside the campaigns' folders: no campaign id
may take one of these names (compared case-folded: a case-insensitive file system)."""

# Worst first: the fleet's exit code is its campaigns' most severe one (exit_codes.py: 3 a bug,
# 2 an input problem, 1 FAIL, 4 INCOMPLETE, 5 CHARACTERISED, 0 PASS).
_SEVERITY = (3, 2, 1, 4, 5, 0)


@dataclass(frozen=True)
class CampaignTask:
    """What a worker needs to analyse one campaign (paths as strings: they travel)."""

    folder: str
    outdir: str
    campaign_id: str
    formats: tuple[str, ...] = ("html", "pdf")
    alpha: float | None = None
    force: bool = False


@dataclass(frozen=True)
class CampaignOutcome:
    """What became of one campaign.

    ``status``: ``"analysed"``, ``"skipped"`` (inputs unchanged since its report was written)
    or ``"failed"`` (``error`` says why). ``exit_code``: that of ``analyze`` on the campaign
    (``iso15066_report.exit_codes``), 2 or 3 for a failure. ``seconds``: [s] in the worker.
    """

    campaign_id: str
    folder: str
    outdir: str
    status: str
    exit_code: int
    inputs_sha256: str = ""
    error: str = ""
    seconds: float = 0.0


def find_campaigns(root: Path, exclude: Path | None = None) -> list[Path]:
    """Every folder under ``root`` (itself included) with a campaign.toml, sorted; hidden
    folders and ``exclude`` (the output folder) are not searched."""
    root = Path(root)
    if not root.is_dir():
        raise CampaignConfigError(f"{root}: not a folder (expected a folder of campaign folders)")
    skip = exclude.resolve() if exclude is not None else None
    found = []
    for folder, subfolders, files in os.walk(root):
        here = Path(folder)
        subfolders[:] = sorted(d for d in subfolders if not d.startswith(".")
                               and (skip is None or (here / d).resolve() != skip))
        if CAMPAIGN_FILE in files:
            found.append(here)
    return sorted(found)


def campaign_id(folder: Path) -> str:
    """``[campaign] id`` of the folder's campaign.toml, else the folder's name, made safe as a
    folder name (anything but letters, digits, ``.``, ``_`` and ``-`` becomes ``_``)."""
    name = folder.resolve().name
    try:
        raw = read_regular(folder / CAMPAIGN_FILE, "campaign file", MAX_TEXT_FILE, OSError)
        config = tomllib.loads(raw.decode("utf-8"))
        name = str(config.get("campaign", {}).get("id") or name)
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError, AttributeError, RecursionError):
        pass  # the worker reports the broken file
    safe = re.sub(r"[^A-Za-z0-9._-]", "_", name).strip(".")
    return safe or "campaign"


def _file_sha256(path: Path) -> str:
    """SHA-256 of a regular file's bytes; a device, FIFO or unreadable file is hashed as
    what it is (never read: /dev/zero has no end, a FIFO no writer)."""
    digest = hashlib.sha256()
    try:
        with open_regular(path, "file", OSError) as stream:
            while block := stream.read(1 << 20):
                digest.update(block)
    except OSError as error:
        return f"unreadable: {error}"
    return digest.hexdigest()


def _named_inputs(folder: Path) -> list[str]:
    """The paths campaign.toml names (``[analysis] limits``, ``[trials] pressure_map``), as
    written: outside the folder an analysis refuses them, and that refusal is re-checked when
    they change."""
    try:
        raw = read_regular(folder / CAMPAIGN_FILE, "campaign file", MAX_TEXT_FILE, OSError)
        data = tomllib.loads(raw.decode("utf-8"))
        named = [data.get("analysis", {}).get("limits")]
        named += [row.get("pressure_map") for row in data.get("trials", {}).values()]
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError, AttributeError, RecursionError):
        return []
    return sorted({n for n in named if isinstance(n, str) and n})


def inputs_sha256(folder: Path, options: dict[str, object], exclude: Path | None = None) -> str:
    """SHA-256 over every input an analysis of the campaign may read: every file below the
    folder (path and content, hidden files and subfolders included: a limits table or a
    pressure map in a subfolder, a trial look-alike), the files campaign.toml names wherever
    they are, the analysis ``options`` and the package version: what decides whether a rerun
    is needed. ``exclude``: a folder not hashed (the campaign's own output folder)."""
    folder = Path(folder)
    skip = None if exclude is None else Path(exclude).resolve()
    digest = hashlib.sha256()
    digest.update(json.dumps({"options": options, "version": __version__}, sort_keys=True).encode())
    files = []
    for here, subfolders, names in os.walk(folder):
        subfolders[:] = [d for d in subfolders if skip is None or (Path(here) / d).resolve() != skip]
        files += [Path(here) / name for name in names]
    for path in sorted(files):
        digest.update(f"{path.relative_to(folder).as_posix()}\0{_file_sha256(path)}\n".encode())
    for named in _named_inputs(folder):
        digest.update(f"named {named}\0{_file_sha256(folder / named)}\n".encode())
    return digest.hexdigest()


def analyze_command(task: CampaignTask) -> tuple[str, ...]:
    """The ``analyze`` command line that writes the same report as the fleet does."""
    command = ["iso15066-report", "analyze", task.folder, "-o", task.outdir,
               "--format", ",".join(task.formats)]
    if task.alpha is not None:
        command += ["--alpha", repr(task.alpha)]
    return (*command, "--force")


def run_campaign(task: CampaignTask) -> CampaignOutcome:
    """Analyse one campaign into ``task.outdir`` (a Dask task; never raises)."""
    start = time.perf_counter()
    outdir = Path(task.outdir)
    base = dict(campaign_id=task.campaign_id, folder=task.folder, outdir=task.outdir)
    try:
        options = {"formats": list(task.formats), "alpha": task.alpha}
        # The fleet's output folder (other campaigns' reports, the summary) is no input.
        digest = inputs_sha256(Path(task.folder), options, exclude=outdir.parent)
        state = outdir / STATE_FILE
        if not task.force and state.is_file() and (outdir / "metrics.json").is_file():
            recorded = json.loads(state.read_text(encoding="utf-8"))
            if recorded.get("inputs_sha256") == digest:
                return CampaignOutcome(**base, status="skipped", exit_code=int(recorded["exit_code"]),
                                       inputs_sha256=digest, seconds=time.perf_counter() - start)
        state.unlink(missing_ok=True)  # a run that dies now must not look up to date later
        code = _analyze_into(task)
        state.write_text(json.dumps({"inputs_sha256": digest, "exit_code": code}, indent=1) + "\n",
                         encoding="utf-8")
        return CampaignOutcome(**base, status="analysed", exit_code=code, inputs_sha256=digest,
                               seconds=time.perf_counter() - start)
    except (ReportError, OSError, ValueError) as error:
        return CampaignOutcome(**base, status="failed", exit_code=2, error=_one_line(error),
                               seconds=time.perf_counter() - start)
    except Exception as error:  # noqa: BLE001 - a bug: reported for this campaign, others go on
        return CampaignOutcome(**base, status="failed", exit_code=3,
                               error=f"internal error: {type(error).__name__}: {_one_line(error)}",
                               seconds=time.perf_counter() - start)


def _analyze_into(task: CampaignTask) -> int:
    """What ``iso15066-report analyze`` does for the campaign, quietly; its exit code."""
    from ..assessment.campaign.pipeline import analyze
    from ..report.outputs import write_outputs
    from ..report.terminal import exit_code

    folder = Path(task.folder)
    analysis = analyze(folder, jobs=1, alpha=task.alpha)
    if not analysis.trials and not analysis.rejected:
        raise CampaignConfigError(f"{folder}: no trial files found (expected *.mcap or NAME.csv "
                                  "with NAME.force.csv)")
    analysis = dataclasses.replace(analysis, command=analyze_command(task))
    write_outputs(analysis, Path(task.outdir), formats=task.formats, force=True,
                  campaign_folder=folder)
    return exit_code(analysis)


def _one_line(error: BaseException) -> str:
    return " ".join((str(error) or type(error).__name__).split())


def plan_tasks(root: Path, outdir: Path, *, formats: Sequence[str], alpha: float | None,
               force: bool) -> tuple[list[CampaignTask], list[CampaignOutcome]]:
    """One task per campaign under ``root``; campaigns whose id another campaign already has
    are failures (their reports would overwrite each other)."""
    tasks: list[CampaignTask] = []
    clashes: list[CampaignOutcome] = []
    owner: dict[str, str] = {}
    outdir = Path(os.path.abspath(outdir))
    for folder in find_campaigns(root, exclude=outdir):
        folder_text = os.path.abspath(folder)
        cid = campaign_id(folder)
        if cid.lower() in SUMMARY_NAMES:
            clashes.append(CampaignOutcome(
                cid, folder_text, "", "failed", 2,
                error=f"{folder}: campaign id {cid!r} is the name of a file of the fleet "
                      f"summary ({', '.join(SUMMARY_NAMES)}); give the campaign another "
                      "[campaign] id"))
            continue
        if cid in owner:
            clashes.append(CampaignOutcome(
                cid, folder_text, "", "failed", 2,
                error=f"{folder}: campaign id {cid!r} is already that of {owner[cid]}; give "
                      "each campaign its own [campaign] id"))
            continue
        owner[cid] = folder_text
        tasks.append(CampaignTask(folder_text, str(outdir / cid), cid, tuple(formats), alpha, force))
    return tasks, clashes


def fleet_exit_code(outcomes: Sequence[CampaignOutcome]) -> int:
    """The most severe of the campaigns' exit codes (0 for an empty fleet is not given:
    no campaign at all is a usage error, raised before)."""
    codes = {o.exit_code for o in outcomes}
    return next(code for code in _SEVERITY if code in codes)


def _client(scheduler: str | None, workers: int | None):  # type: ignore[no-untyped-def]
    import logging

    from distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(scheduler, timeout="30s")
        except (OSError, TimeoutError) as error:
            raise CampaignConfigError(f"--scheduler {scheduler}: cannot connect ({_one_line(error)})") from error
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           silence_logs=logging.ERROR)
    return Client(cluster)


def run_fleet(
    root: Path | str,
    outdir: Path | str,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    formats: Sequence[str] = ("html", "pdf"),
    alpha: float | None = None,
    force: bool = False,
    progress: bool = True,
    say: Callable[[str], None] = print,
) -> list[CampaignOutcome]:
    """Analyse every campaign under ``root`` on Dask, write the fleet summary; the outcomes
    in campaign-folder order. ``workers`` sizes the LocalCluster (default: one per core)."""
    from distributed import as_completed

    from .summary import write_summary

    root, outdir = Path(root), Path(outdir)
    tasks, outcomes = plan_tasks(root, outdir, formats=formats, alpha=alpha, force=force)
    if not tasks and not outcomes:
        raise CampaignConfigError(f"{root}: no campaign folder (a folder with {CAMPAIGN_FILE}) under it")
    outdir.mkdir(parents=True, exist_ok=True)
    client = _client(scheduler, workers)
    try:
        link = _dashboard(client)
        if link:
            say(f"Dask dashboard: {link}")
        futures = [client.submit(run_campaign, task, key=f"iso15066-campaign-{k}-{task.campaign_id}",
                                 pure=False) for k, task in enumerate(tasks)]
        by_key = {f.key: task for f, task in zip(futures, tasks)}
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=len(futures), unit="campaign", desc="fleet", file=sys.stderr,
                       disable=None)
        try:
            for future in as_completed(futures):
                try:
                    outcomes.append(future.result())
                except Exception as error:  # noqa: BLE001 - a worker died (KilledWorker, ...)
                    task = by_key[future.key]
                    outcomes.append(CampaignOutcome(task.campaign_id, task.folder, task.outdir,
                                                    "failed", 3, error=f"worker failed: {_one_line(error)}"))
                if bar is not None:
                    bar.update(1)
        finally:
            if bar is not None:
                bar.close()
    finally:
        cluster = client.cluster
        client.close()
        if cluster is not None:
            cluster.close()
    outcomes.sort(key=lambda o: o.folder)
    write_summary(outcomes, outdir)
    return outcomes


def _dashboard(client) -> str:  # type: ignore[no-untyped-def]
    """The dashboard's address, or "" when the scheduler serves none (bokeh not installed)."""
    try:
        services = client.scheduler_info().get("services", {})
    except Exception:  # noqa: BLE001 - the address is a courtesy
        return ""
    return client.dashboard_link if "dashboard" in services else ""


__all__ = ["CampaignOutcome", "CampaignTask", "find_campaigns", "fleet_exit_code", "run_campaign",
           "run_fleet"]
