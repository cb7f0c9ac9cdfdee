"""Every trial file of a campaign through :func:`.trial_files.process_file`, in this process
or spread over ``jobs`` processes: this one and ``jobs - 1`` pool workers.

How the work is shared (``--jobs 2`` must pay on 2 cores):

- This process is one of the ``jobs``: it analyses trial files itself, one at a time from the
  end of the list, while the workers take batches of consecutive files from the front. On 2
  cores, ``jobs=2`` is this process and one worker, each on its own core; none of the cores
  is spent on a parent that only waits and unpickles.
- The configuration (its ``[trials]`` table can be large) reaches each worker once, through
  the pool initializer; a task carries only paths and the campaign folder.
- A worker hashes the companions of the files it reads (device CSV, pressure map) and packs
  each trace's series into one float64 array for the trip back (:class:`PackedTrace`).
- Batches shrink as the list empties (at most 8 files, about ``remaining / (8 jobs)``), so the
  processes finish together; each worker has at most two batches queued, so it never waits
  for this process to hand it the next.

Which process analysed a file never changes its outcome (the same function on the same
bytes), and :func:`.aggregate.assemble` orders the outcomes, so the result does not depend on
``jobs``.
"""

from __future__ import annotations

import collections
import concurrent.futures as cf
import dataclasses
import hashlib
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ...input_files import open_regular
from ...io import CampaignConfig
from ...io.recordings.csv_format import force_csv_path
from ...io.recordings.pressure_map import pressure_map_path
from ...io.recordings.rosbag2_bag import bag_sha256
from ...core.observers.estimators import ObserverParams
from ..record import AnalysisSettings, DeviceInfo, RejectedInput, Trace
from ...core.standard.iso import LimitsTable
from ...core.standard import speed_axis
from .trial_analysis import TrialOutcome
from ...io.campaign.discover import path_in_campaign
from .trial_files import process_file

#: What every trial of a campaign shares: campaign.toml, observer gains, analysis settings,
#: limits table (None: the package's), device (:func:`process_file`'s arguments after the path).
Shared = tuple[CampaignConfig, ObserverParams, AnalysisSettings, LimitsTable | None, DeviceInfo]

#: (path relative to the campaign folder, SHA-256) of each companion file of a trial.
Companions = list[tuple[str, str]]

#: Called once per trial file, in no fixed order: (path, outcome or rejection, companions).
Deliver = Callable[[Path, "TrialOutcome | RejectedInput", Companions], None]

MAX_BATCH = 8
"""Files per worker task at most (fewer, larger messages: the pool's cost per task is paid by
this process, on a core that analyses trials too)."""


def sha256(path: Path) -> str:
    """The SHA-256 of a file's bytes, hex ("" when it cannot be read); of a rosbag2 bag
    folder, its files' (:func:`~iso15066_report.io.recordings.rosbag2_bag.bag_sha256`)."""
    if path.is_dir():
        return bag_sha256(path)
    digest = hashlib.sha256()
    try:
        with open_regular(path, "file", OSError) as stream:  # never a device or a FIFO
            while block := stream.read(1 << 20):
                digest.update(block)
    except OSError:
        return ""
    return digest.hexdigest()


def companions(path: Path, folder: Path) -> Companions:
    """A trial file's companion files (device CSV, pressure map) that exist, each as
    (path relative to ``folder``, SHA-256): inputs the report lists beside the trial."""
    found = [force_csv_path(path)] if path.suffix == ".csv" else []
    found.append(pressure_map_path(path))
    return [(path_in_campaign(c, folder), sha256(c)) for c in found if c.exists()]


def batch_size(remaining: int, jobs: int) -> int:
    """Files in the next worker batch when ``remaining`` files are left for ``jobs``
    processes: about ``remaining / (8 jobs)``, between 1 and :data:`MAX_BATCH`, so that the
    last batches are single files and no process waits long for another at the end.

    >>> [batch_size(n, 2) for n in (480, 128, 100, 40, 16, 3)]
    [8, 8, 6, 2, 1, 1]
    """
    return max(1, min(MAX_BATCH, remaining // (8 * jobs)))


@dataclass(frozen=True)
class PackedTrace:
    """A :class:`Trace` on its way back from a worker: the four series as one float64 array
    (pickled as bytes, not as 1,600 float objects); :meth:`unpack` gives the same Trace."""

    trace: Trace  # with empty series
    series: np.ndarray  # time, measured torque, simple and HOSM estimates, one row each

    @staticmethod
    def of(trace: Trace) -> "PackedTrace":
        series = np.array([trace.time, trace.measured_torque, trace.simple_estimate,
                           trace.hosm_estimate], dtype=np.float64)
        return PackedTrace(dataclasses.replace(trace, time=(), measured_torque=(),
                                               simple_estimate=(), hosm_estimate=()), series)

    def unpack(self) -> Trace:
        time, measured, simple, hosm = (tuple(row) for row in self.series.tolist())
        return dataclasses.replace(self.trace, time=time, measured_torque=measured,
                                   simple_estimate=simple, hosm_estimate=hosm)


_WORKER_STATE: Shared | None = None
"""A pool worker's :data:`Shared` (set once per worker by :func:`_init_worker`)."""


def _init_worker(*shared: object) -> None:
    """Pool initializer: keep what every trial of the campaign shares in the worker."""
    global _WORKER_STATE
    _WORKER_STATE = shared  # type: ignore[assignment]


def _process_batch(paths: Sequence[Path], folder: Path
                   ) -> list[tuple[TrialOutcome | RejectedInput, Companions]]:
    """In a worker: each file's outcome, traces packed, with its companions' SHA-256."""
    assert _WORKER_STATE is not None, "worker started without _init_worker"
    out = []
    for path in paths:
        with speed_axis.using(getattr(_WORKER_STATE[0], "speed_axis", None)):
            item = process_file(path, *_WORKER_STATE)
        if isinstance(item, TrialOutcome) and item.trace is not None:
            item = dataclasses.replace(item, trace=PackedTrace.of(item.trace))  # type: ignore[arg-type]
        out.append((item, companions(path, folder)))
    return out


def _unpacked(item: TrialOutcome | RejectedInput) -> TrialOutcome | RejectedInput:
    if isinstance(item, TrialOutcome) and isinstance(item.trace, PackedTrace):
        return dataclasses.replace(item, trace=item.trace.unpack())
    return item


def process_files(files: Sequence[Path], folder: Path, shared: Shared, jobs: int,
                  deliver: Deliver) -> None:
    """:func:`process_file` over ``files`` (absolute paths in the campaign ``folder``) in
    ``jobs`` processes (this one and ``jobs - 1`` workers; 1: this one alone), each outcome
    handed to ``deliver`` with the file's companions as soon as it is known."""
    if jobs < 1:
        raise ValueError(f"jobs must be at least 1, got {jobs}")
    workers = min(jobs, len(files)) - 1
    if workers < 1:
        for path in files:
            deliver(path, process_file(path, *shared), companions(path, folder))
        return
    queue = collections.deque(files)
    with cf.ProcessPoolExecutor(max_workers=workers, initializer=_init_worker,
                                initargs=shared) as pool:
        pending: dict[cf.Future, list[Path]] = {}

        def feed() -> None:  # at most two batches per worker: one running, one queued;
            while len(queue) > 1 and len(pending) < 2 * workers:  # the last file is ours
                batch = [queue.popleft() for _ in range(min(batch_size(len(queue), jobs),
                                                            len(queue) - 1))]
                pending[pool.submit(_process_batch, batch, folder)] = batch

        def collect(finished: Sequence[cf.Future]) -> None:
            for future in finished:
                batch = pending.pop(future)
                for path, (item, hashed) in zip(batch, future.result()):
                    deliver(path, _unpacked(item), hashed)

        feed()
        while queue:
            path = queue.pop()  # this process: from the end, one file at a time
            deliver(path, process_file(path, *shared), companions(path, folder))
            collect([f for f in pending if f.done()])
            feed()
        while pending:
            finished, _ = cf.wait(list(pending), return_when=cf.FIRST_COMPLETED)
            collect(list(finished))
