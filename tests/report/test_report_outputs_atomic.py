"""Issue 14, outputs: the set of files is replaced as a whole, under a lock, with a manifest;
SIGTERM and failures leave no staging folder; stale ones of killed runs are removed.

Built from the hand-made Analysis of test_report_render (HTML only: fast), in ``tmp_path``.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import signal
import sys
import threading
from pathlib import Path

import pytest

from iso15066_report.report import outputs
from iso15066_report.report.outputs import MANIFEST, OutputDirectoryError, write_outputs
from iso15066_report.report.swap import OutputLockedError, Terminated, exchange, output_lock

from example_analysis import example_analysis  # noqa: E402

HTML = ("html",)


@pytest.fixture(scope="module")
def analyses():
    """Two analyses whose outputs differ (another campaign id), to tell the sets apart."""
    first = example_analysis()
    second = dataclasses.replace(first, campaign=dataclasses.replace(first.campaign,
                                                                     id="second"))
    return first, second


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_manifest_lists_every_file_with_its_sha256(tmp_path, analyses):
    out = tmp_path / "out"
    written = write_outputs(analyses[0], out, formats=HTML)
    assert written[-1].name == MANIFEST
    manifest = json.loads((out / MANIFEST).read_text())
    listed = {f["path"]: f["sha256"] for f in manifest["files"]}
    assert set(listed) == {p.name for p in written} - {MANIFEST}
    for name, digest in listed.items():
        assert hashlib.sha256((out / name).read_bytes()).hexdigest() == digest


def test_force_replaces_only_the_products_files_and_says_so(tmp_path, analyses):
    out = tmp_path / "out"
    write_outputs(analyses[0], out, formats=("html",))
    (out / "report.pdf").write_bytes(b"%PDF-1.7 earlier")  # pretend an earlier PDF run ...
    manifest = json.loads((out / MANIFEST).read_text())
    manifest["files"].append({"path": "report.pdf", "sha256": "0" * 64})
    (out / MANIFEST).write_text(json.dumps(manifest))  # ... listed in its manifest
    (out / "notes.txt").write_text("the user's own notes")
    (out / "photos").mkdir()
    (out / "photos" / "rig.txt").write_text("a photo, say")
    lines: list[str] = []
    write_outputs(analyses[1], out, formats=HTML, force=True, log=lines.append)
    assert (out / "notes.txt").read_text() == "the user's own notes"  # kept, untouched
    assert (out / "photos" / "rig.txt").read_text() == "a photo, say"
    assert not (out / "report.pdf").exists()  # an old PDF must not stand beside a new HTML
    assert json.loads((out / "metrics.json").read_text())["campaign"]["id"] == "second"
    [line] = lines
    assert "replaced the earlier report" in line and "removed report.pdf" in line
    assert "kept notes.txt, photos" in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no staging, no lock left


def test_force_refuses_output_named_files_without_a_manifest(tmp_path, analyses):
    out = tmp_path / "out"
    out.mkdir()
    (out / "report.pdf").write_bytes(b"the user's own report.pdf")
    with pytest.raises(OutputDirectoryError, match="report.pdf is not listed in a manifest"):
        write_outputs(analyses[0], out, formats=HTML, force=True)
    assert _snapshot(out) == {"report.pdf": b"the user's own report.pdf"}


def test_failure_during_force_leaves_the_old_set_whole(tmp_path, analyses, monkeypatch):
    out = tmp_path / "out"
    write_outputs(analyses[0], out, formats=HTML)
    before = _snapshot(out)

    def crash(analysis, folder, formats, *reports):
        (folder / "report.html").write_text("half")
        raise RuntimeError("renderer crashed")

    monkeypatch.setattr(outputs, "render_reports", crash)
    with pytest.raises(RuntimeError):
        write_outputs(analyses[1], out, formats=HTML, force=True)
    assert _snapshot(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_sigterm_while_writing_removes_the_staging_folder(tmp_path, analyses, monkeypatch):
    out = tmp_path / "out"
    write_outputs(analyses[0], out, formats=HTML)
    before = _snapshot(out)

    def killed(analysis, folder, formats, *reports):
        (folder / "report.html").write_text("half")
        os.kill(os.getpid(), signal.SIGTERM)  # what `kill PID` does to a running report

    monkeypatch.setattr(outputs, "render_reports", killed)
    with pytest.raises(Terminated) as stop:
        write_outputs(analyses[1], out, formats=HTML, force=True)
    assert stop.value.code == 143  # 128 + SIGTERM, the shell's convention
    assert _snapshot(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL  # the handler is put back


def test_stale_staging_folders_of_killed_runs_are_removed(tmp_path, analyses):
    dead = tmp_path / ".out.iso15066-tmp-4194999-0badc0de"  # above Linux's pid_max: no process
    older = tmp_path / ".out.tmp-0123abcd"  # the name of versions before issue 14
    alive = tmp_path / f".out.iso15066-tmp-{os.getppid()}-feedf00d"  # a live process's
    other = tmp_path / ".other.iso15066-tmp-4194999-0badc0de"  # another output folder's
    for folder in (dead, older, alive, other):
        folder.mkdir()
        (folder / "metrics.json").write_text("{}")
    write_outputs(analyses[0], tmp_path / "out", formats=HTML)
    assert not dead.exists() and not older.exists()
    assert alive.exists() and other.exists()


def test_a_second_run_into_the_same_folder_fails_while_the_first_writes(tmp_path, analyses):
    out = tmp_path / "out"
    with output_lock(tmp_path, "out"):
        with pytest.raises(OutputLockedError, match=rf"another run \(pid {os.getpid()}\)"):
            write_outputs(analyses[0], out, formats=HTML)
    assert not out.exists()
    write_outputs(analyses[0], out, formats=HTML)  # the lock is gone with its holder
    # Two runs into one new folder: the second finds it written and, without --force, fails.
    with pytest.raises(OutputDirectoryError, match="not empty"):
        write_outputs(analyses[1], out, formats=HTML)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="renameat2 is Linux's")
def test_a_reader_sees_the_old_set_or_the_new_one_never_a_mix(tmp_path, analyses):
    out = tmp_path / "out"
    write_outputs(analyses[0], out, formats=HTML)
    mixes: list[str] = []
    vanished: list[int] = []
    reads = 0
    stop = threading.Event()

    def reader() -> None:
        nonlocal reads
        while not stop.is_set():
            try:  # open the folder once, read the whole set through it (openat)
                fd = os.open(out, os.O_RDONLY | os.O_DIRECTORY)
            except FileNotFoundError:
                mixes.append("folder missing")
                continue
            try:
                def read(name: str) -> bytes:
                    with open(name, "rb", opener=lambda p, f: os.open(p, f, dir_fd=fd)) as h:
                        return h.read()
                manifest = json.loads(read(MANIFEST))
                for entry in manifest["files"]:
                    if hashlib.sha256(read(entry["path"])).hexdigest() != entry["sha256"]:
                        mixes.append(entry["path"])
                reads += 1
            except FileNotFoundError:  # the old set was removed while read: gone, not mixed
                vanished.append(1)
            finally:
                os.close(fd)

    thread = threading.Thread(target=reader)
    thread.start()
    try:
        for k in range(6):
            write_outputs(analyses[(k + 1) % 2], out, formats=HTML, force=True)
    finally:
        stop.set()
        thread.join()
    assert reads > 0 and mixes == []


def test_exchange_is_one_atomic_step_on_linux(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    (a / "x").write_text("new")
    (b / "x").write_text("old")
    atomic = exchange(a, b)
    if sys.platform.startswith("linux"):
        assert atomic
    if atomic:
        assert (b / "x").read_text() == "new" and (a / "x").read_text() == "old"
    else:  # no folder exchange on this system: nothing moved (replace_files goes file by file)
        assert (b / "x").read_text() == "old" and (a / "x").read_text() == "new"


_KILLED_WRITER = """
import dataclasses, sys
from example_analysis import example_analysis
from iso15066_report.report.outputs import write_outputs
first = example_analysis()
second = dataclasses.replace(first, campaign=dataclasses.replace(first.campaign,
                                                                 id="second"))
print("ready", flush=True)
k = 0
while True:  # until killed
    write_outputs((first, second)[k % 2], sys.argv[1], formats=("html",), force=True)
    k += 1
"""


def _complete_set(folder: Path, others: frozenset[str] = frozenset()) -> str:
    """The campaign id of a folder whose every file but ``others`` (the user's) matches its
    manifest (else fail)."""
    manifest = json.loads((folder / MANIFEST).read_text())
    for entry in manifest["files"]:
        assert hashlib.sha256((folder / entry["path"]).read_bytes()).hexdigest() == entry["sha256"]
    names = {p.name for p in folder.iterdir()} - {MANIFEST} - others
    assert names == {entry["path"] for entry in manifest["files"]}  # no file of another set
    return json.loads((folder / "metrics.json").read_text())["campaign"]["id"]


def test_sigkill_while_replacing_leaves_the_old_set_or_the_new_one(tmp_path, analyses):
    # kill -9 (no handler, no clean-up) at moments spread over the writes: the folder is
    # always one whole set, and the next run removes the killed run's staging folder.
    import random
    import subprocess
    import time

    out = tmp_path / "out"
    write_outputs(analyses[0], out, formats=HTML)
    rng = random.Random(15066)
    # the package of this checkout and the tests' helpers (example_analysis) on the child's path
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(Path(outputs.__file__).parents[2]), str(Path(__file__).parents[1]),
         os.environ.get("PYTHONPATH", "")]))
    seen = set()
    for _ in range(6):
        child = subprocess.Popen([sys.executable, "-c", _KILLED_WRITER, str(out)], env=env,
                                 stdout=subprocess.PIPE, text=True)
        assert child.stdout.readline().strip() == "ready"
        time.sleep(rng.uniform(0.0, 1.5))
        child.send_signal(signal.SIGKILL)
        child.wait()
        child.stdout.close()
        seen.add(_complete_set(out))
    assert seen <= {"second", analyses[0].campaign.id}
    write_outputs(analyses[1], out, formats=HTML, force=True)  # the next run cleans up
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_without_a_folder_exchange_the_files_move_one_by_one_the_manifest_last(
        tmp_path, analyses, monkeypatch):
    # Where the system cannot swap two folders (Windows, macOS), each file moves in by
    # os.replace and the manifest last: until then the folder's manifest is the old one. The
    # result is the same set, the user's files kept, the old PDF removed.
    from iso15066_report.report import swap

    out = tmp_path / "out"
    write_outputs(analyses[0], out, formats=("html",))
    (out / "report.pdf").write_bytes(b"%PDF-1.7 earlier")
    manifest = json.loads((out / MANIFEST).read_text())
    manifest["files"].append({"path": "report.pdf", "sha256": "0" * 64})
    (out / MANIFEST).write_text(json.dumps(manifest))
    (out / "notes.txt").write_text("the user's own notes")
    monkeypatch.setattr(swap, "exchange", lambda new, target: False)
    moved: list[str] = []
    replace = os.replace

    def recorded(source, target):
        if Path(target).parent == out:
            moved.append(Path(target).name)
        replace(source, target)

    monkeypatch.setattr(swap.os, "replace", recorded)
    lines: list[str] = []
    write_outputs(analyses[1], out, formats=HTML, force=True, log=lines.append)
    assert moved[-1] == MANIFEST and sorted(moved[:-1]) == sorted(
        e["path"] for e in json.loads((out / MANIFEST).read_text())["files"])
    assert _complete_set(out, frozenset({"notes.txt"})) == "second"
    assert (out / "notes.txt").read_text() == "the user's own notes"
    assert not (out / "report.pdf").exists()
    assert json.loads((out / "metrics.json").read_text())["campaign"]["id"] == "second"
    [line] = lines
    assert "removed report.pdf" in line and "kept notes.txt" in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]
