"""The ``--jobs`` processes: this process and ``jobs - 1`` workers share the trial files; the
configuration reaches each worker once (pool initializer), a task carries only paths, and the
result is the one of ``jobs=1`` (issue 13)."""

from __future__ import annotations

import concurrent.futures as cf
import pickle
import shutil
from pathlib import Path

from iso15066_report.assessment.campaign import pipeline
from iso15066_report.assessment.trials import trial_pool
from iso15066_report.io.campaign.discover import discover_trial_files
from iso15066_report.assessment.campaign.pipeline import analyze

SAMPLE = Path(__file__).resolve().parents[1] / "csv_campaign"  # the CSV campaign


class RecordingPool(cf.ProcessPoolExecutor):
    """The real process pool, noting what it is given to send to its workers."""

    made: list["RecordingPool"] = []

    def __init__(self, *args, **kwargs):  # noqa: D107
        super().__init__(*args, **kwargs)
        self.initargs = kwargs.get("initargs", ())
        self.tasks: list[tuple] = []
        RecordingPool.made.append(self)

    def submit(self, fn, /, *args, **kwargs):  # noqa: D102
        self.tasks.append((fn, args, kwargs))
        return super().submit(fn, *args, **kwargs)


def test_workers_get_the_configuration_once_and_tasks_only_a_path(tmp_path, monkeypatch):
    # Six sample trials (CSV: their metadata is in campaign.toml's [trials] table, which the
    # workers need). Before issue 13 every task pickled the whole configuration.
    folder = tmp_path / "campaign"
    folder.mkdir()
    shutil.copy(SAMPLE / "campaign.toml", folder / "campaign.toml")
    for csv in sorted(SAMPLE.glob("abdomen_0[23]000rpm_r*.csv")) + sorted(SAMPLE.glob("chest_02000rpm_r*.csv")):
        shutil.copy(csv, folder / csv.name)
    serial = analyze(folder, jobs=1)
    RecordingPool.made.clear()
    monkeypatch.setattr(trial_pool.cf, "ProcessPoolExecutor", RecordingPool)
    parallel = analyze(folder, jobs=2)
    assert parallel.to_json() == serial.to_json()  # byte-identical whatever the pool does
    (pool,) = RecordingPool.made
    assert pool._max_workers == 1  # jobs=2: this process and one worker, one per core
    config, observer, settings, _limits, _device = pool.initargs  # limits, device: issue 10
    assert len(config.trials) == 30  # the whole [trials] table, sent with the initializer
    n_files = len(serial.trials) + len(serial.rejected)
    assert all(fn is trial_pool._process_batch for fn, _, _ in pool.tasks)  # regions: here
    sent = [path for _, (batch, _folder), _ in pool.tasks for path in batch]
    trial_files = [Path(p) for p in discover_trial_files(folder)]
    # The worker takes consecutive files from the front, this process the rest from the
    # back (at least the last one): each file analysed once, by one of the two.
    assert n_files == 6 and 1 <= len(sent) < 6 and sent == trial_files[: len(sent)]
    for fn, args, kwargs in pool.tasks:
        batch, given = args
        assert kwargs == {} and given == folder.absolute()
        assert all(isinstance(p, Path) for p in batch)
        # paths, not a configuration (this one is 7 kB)
        assert len(pickle.dumps(args)) < 300 * (len(batch) + 1)
    assert len(pickle.dumps(config)) > 4000


def test_batches_shrink_to_single_files_at_the_end():
    # A batch is about remaining / (8 jobs) files, 1 to 8: 480 files in 2 processes start
    # with batches of 8 and end with single files, so the processes finish together.
    remaining, sizes = 480, []
    while remaining:
        sizes.append(trial_pool.batch_size(remaining, 2))
        remaining -= sizes[-1]
    assert sum(sizes) == 480 and sizes[0] == 8 and sizes[-16:] == [1] * 16
    assert sizes == sorted(sizes, reverse=True)
    assert trial_pool.batch_size(10_000, 3) == trial_pool.MAX_BATCH


def test_every_file_is_delivered_once_whatever_the_number_of_jobs(tmp_path):
    # Control files the CSV reader rejects at once (no device file NAME.force.csv) still go through the pool: each is
    # delivered exactly once, for 1 to 4 processes, with its rejection naming the file.
    folder = tmp_path / "campaign"
    folder.mkdir()
    files = []
    for k in range(7):
        path = folder / f"abdomen_02000rpm_r{k + 1}.csv"
        path.write_text("t,current\n")
        files.append(path)
    shared = (pipeline.CampaignConfig(), pipeline.CampaignConfig().observer,
              pipeline.analysis_settings(pipeline.CampaignConfig(), None), None,
              pipeline.DeviceInfo())
    for jobs in (1, 2, 3, 4):
        got = []
        trial_pool.process_files(files, folder, shared, jobs,
                                 lambda path, item, hashed: got.append((path, item, hashed)))
        assert sorted(p for p, _, _ in got) == files
        assert all(isinstance(item, pipeline.RejectedInput) and item.path == path.name
                   and f"{path.stem}.force.csv" in item.reason for path, item, _ in got)
        assert all(hashed == [] for _, _, hashed in got)  # no companion files exist


def test_a_packed_trace_comes_back_the_same():
    # The trace crosses the pipe as one float64 array; unpacked, every float is the same.
    trace = trial_pool.Trace(trial_id="t", source_file="t.csv", impact_index=1,
                           time=(0.1, 0.2000000000000001, 0.3), measured_torque=(1.0, -2.5, 1e-300),
                           simple_estimate=(0.0, -0.0, 3.0), hosm_estimate=(1 / 3, 2 / 3, 1.0),
                           decimation=2)
    packed = pickle.loads(pickle.dumps(trial_pool.PackedTrace.of(trace)))
    back = packed.unpack()
    assert back == trace and repr(back) == repr(trace)  # -0.0 stays -0.0
