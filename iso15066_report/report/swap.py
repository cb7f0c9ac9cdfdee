"""File-system steps of replacing an output folder as a whole.

- :func:`output_lock`: an exclusive lock (``fcntl.flock``; ``msvcrt.locking`` on Windows) on
  ``.NAME.iso15066-lock`` beside the output folder, so a second run into the same folder fails
  at once with a clear message (the system drops the lock when a process dies, even by
  SIGKILL; the file is removed after the run);
- :func:`staging_dir`: a fresh hidden folder ``.NAME.iso15066-tmp-PID-TOKEN`` beside it (same
  file system, so moving it into place is a rename), made with the mode any folder the user
  makes gets (0777 less the umask), not ``tempfile.mkdtemp``'s 0700;
- :func:`remove_stale_staging`: staging folders of earlier runs whose process is gone (killed)
  are removed, recognised by that name (and the ``.NAME.tmp-XXXXXXXX`` name of older versions);
- :func:`replace_files`: the new set takes the old one's place. Where the kernel can swap two
  folders in one step (Linux 3.15+: ``renameat2`` with ``RENAME_EXCHANGE``, which Python's
  ``os`` does not expose, called through ``ctypes`` on Linux only) the staging folder and the
  output folder trade places, so a reader, and a SIGKILL at any moment, sees the old set or the
  new one, never a mix. Elsewhere (Windows, macOS, file systems that refuse the exchange) each
  file moves into place by ``os.replace`` (atomic per file), the old product's files that the
  new set lacks are removed, and the manifest moves last: until it does, the folder's manifest
  is the old one and a file that changed no longer matches its SHA-256, so a reader that checks
  the manifest knows the set is being replaced;
- :func:`terminate_cleanly`: SIGTERM during the write raises :class:`Terminated`, so the staging
  folder is removed like on any other error (exit status 143).
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import secrets
import shutil
import signal
import sys
import threading
from pathlib import Path
from typing import Iterator, Sequence

from ..errors import ReportError

STAGING_TAG = "iso15066-tmp"
LOCK_TAG = "iso15066-lock"
_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


class OutputLockedError(ReportError, BlockingIOError):
    """Another run is writing the same output folder."""


class Terminated(SystemExit):
    """SIGTERM arrived while the outputs were written (exit status 143 = 128 + 15)."""

    def __init__(self) -> None:
        super().__init__(128 + signal.SIGTERM)


@contextlib.contextmanager
def output_lock(parent: Path, name: str) -> Iterator[Path]:
    """Hold the exclusive lock of output folder ``parent/name`` for the block.

    Raises
    ------
    OutputLockedError
        Another process holds it (its pid is named when it wrote it).
    """
    path = parent / f".{name}.{LOCK_TAG}"
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
        try:
            _lock(fd)
        except BlockingIOError:
            holder = os.read(fd, 32).decode("ascii", "replace").strip() or "another process"
            os.close(fd)
            raise OutputLockedError(
                f"{parent / name}: another run (pid {holder}) is writing this output folder "
                "now; wait for it or choose another folder") from None
        try:  # the file may have been removed by the run that held it: lock the one in place
            same = os.fstat(fd).st_ino == os.stat(path).st_ino
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)
    try:
        os.ftruncate(fd, 0)
        os.write(fd, str(os.getpid()).encode("ascii"))
        yield path
    finally:
        if os.name != "nt":
            with contextlib.suppress(FileNotFoundError):
                os.unlink(path)  # while locked: a run waiting for the lock finds another file
        os.close(fd)
        if os.name == "nt":  # Windows removes no open file
            with contextlib.suppress(OSError):
                os.unlink(path)


def _lock(fd: int) -> None:
    """Lock the open file ``fd`` exclusively, without waiting (BlockingIOError if held)."""
    if sys.platform == "win32":
        import msvcrt

        os.lseek(fd, 1 << 30, os.SEEK_SET)  # one byte far beyond the pid: it stays readable
        try:
            msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)
        except OSError as error:
            raise BlockingIOError(*error.args) from error
        finally:
            os.lseek(fd, 0, os.SEEK_SET)
        return
    import fcntl

    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)


def staging_dir(parent: Path, name: str) -> Path:
    """A new, empty hidden folder ``parent/.NAME.iso15066-tmp-PID-TOKEN``."""
    while True:
        candidate = parent / f".{name}.{STAGING_TAG}-{os.getpid()}-{secrets.token_hex(4)}"
        try:
            candidate.mkdir()
        except FileExistsError:
            continue
        return candidate


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, another user's
        return True
    return True


def remove_stale_staging(parent: Path, name: str) -> list[Path]:
    """Remove the staging folders of earlier runs of ``name`` whose process is gone; call it
    holding :func:`output_lock` (no run of ours is writing then). Returns what was removed."""
    ours = re.compile(rf"^\.{re.escape(name)}\.{STAGING_TAG}-(\d+)-[0-9a-f]{{8}}$")
    older = re.compile(rf"^\.{re.escape(name)}\.tmp-[0-9a-f]{{8}}$")  # older releases
    removed = []
    for entry in parent.iterdir():
        match = ours.match(entry.name)
        stale = (match is not None and int(match.group(1)) != os.getpid()
                 and not _alive(int(match.group(1)))) or older.match(entry.name) is not None
        if stale and entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry, ignore_errors=True)
            removed.append(entry)
    return removed


def _renameat2():  # type: ignore[no-untyped-def]
    """libc's ``renameat2`` on Linux, else None."""
    if not sys.platform.startswith("linux"):
        return None
    import ctypes
    import ctypes.util

    libc_name = ctypes.util.find_library("c")
    if libc_name is None:
        return None
    try:
        function = ctypes.CDLL(libc_name, use_errno=True).renameat2
    except (OSError, AttributeError):
        return None
    function.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p,
                         ctypes.c_uint]
    function.restype = ctypes.c_int
    return function


def exchange(new: Path, target: Path) -> bool:
    """Swap the folders ``new`` and ``target`` in one step; False where the system cannot.

    Afterwards ``target`` holds the new set and ``new`` the old one (remove it). Without the
    exchange (another OS, a file system that refuses it) nothing is moved.
    """
    function = _renameat2()
    if function is None:
        return False
    import ctypes

    result = function(_AT_FDCWD, os.fsencode(new), _AT_FDCWD, os.fsencode(target),
                      _RENAME_EXCHANGE)
    if result == 0:
        return True
    if ctypes.get_errno() not in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP):
        raise OSError(ctypes.get_errno(), os.strerror(ctypes.get_errno()), str(target))
    return False


def replace_files(new: Path, target: Path, names: Sequence[str], stale: Sequence[str]) -> bool:
    """Put the set of files ``names`` of folder ``new`` (the manifest last) in place of the old
    set in folder ``target``, whose product files ``stale`` the new set lacks; True when it was
    one atomic exchange of the folders (see the module docstring), False when file by file.

    ``new`` also holds (hard links of) every other entry of ``target``, for the exchange.
    Afterwards ``new`` holds what is to be removed (the old set, or the stale files).
    """
    if exchange(new, target):
        return True
    *files, manifest = names
    for name in files:
        os.replace(new / name, target / name)
    for name in stale:
        with contextlib.suppress(FileNotFoundError):
            os.replace(target / name, new / name)  # out of the set, removed with ``new``
    os.replace(new / manifest, target / manifest)
    return False


@contextlib.contextmanager
def terminate_cleanly() -> Iterator[None]:
    """SIGTERM raises :class:`Terminated` inside the block (main thread only), so ``finally``
    and ``except BaseException`` clean-up runs; the previous handler is restored after."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, frame: object) -> None:
        raise Terminated()

    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)
