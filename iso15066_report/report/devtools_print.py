"""Print several HTML files to PDF in one headless Chromium, over its DevTools pipe.

Chromium's ``--print-to-pdf`` prints one page per browser process; a report run prints two (the
certificate and the engineering report), and a browser's start-up is most of the CPU a short
print costs. Here one browser (``--remote-debugging-pipe``: the DevTools protocol as
NUL-terminated JSON on file descriptors 3 and 4) opens a tab per file and prints each with
``Page.printToPDF`` and the settings ``--print-to-pdf`` uses (CSS page size, backgrounds, no
header or footer of the browser's own, a tagged PDF, an 800 x 600 layout viewport): the bytes
are those of ``--print-to-pdf``. Measured on the sample's two reports (2-core machine, under
load): 3.4-3.7 s of CPU against 5.2-6.3 s for a browser per report.

Any failure (a Chromium that cannot print over the pipe, a closed pipe, a protocol error, the
deadline) raises :class:`DevToolsError`; the caller then prints a browser per report.
"""

from __future__ import annotations

import base64
import json
import os
import select
import signal
import time
from pathlib import Path

#: Page.printToPDF's parameters that give ``--print-to-pdf``'s output.
PRINT_PARAMETERS = {"printBackground": True, "preferCSSPageSize": True,
                    "displayHeaderFooter": False, "generateTaggedPDF": True,
                    "transferMode": "ReturnAsBase64"}
#: [CSS px] the layout viewport of ``--print-to-pdf`` (headless's default window).
VIEWPORT = {"width": 800, "height": 600, "deviceScaleFactor": 1, "mobile": False}


class DevToolsError(Exception):
    """Printing over the DevTools pipe failed; the message says where."""


class _Pipe:
    """The DevTools protocol on two pipe ends: commands out, responses and events in."""

    def __init__(self, write_fd: int, read_fd: int, deadline: float) -> None:
        self._write, self._read, self._deadline = write_fd, read_fd, deadline
        self._buffer = b""
        self._next_id = 0
        self.loaded: set[str] = set()  # sessions whose page fired its load event

    def command(self, method: str, params: dict | None = None,
                session: str | None = None) -> dict:
        """Send one command and return its result (events met on the way are recorded)."""
        self._next_id += 1
        message: dict = {"id": self._next_id, "method": method, "params": params or {}}
        if session is not None:
            message["sessionId"] = session
        data = json.dumps(message).encode("utf-8") + b"\0"
        try:
            while data:
                data = data[os.write(self._write, data):]
        except BrokenPipeError:
            raise DevToolsError("the browser closed its DevTools pipe") from None
        while True:
            reply = self._receive()
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise DevToolsError(f"{method}: {reply['error'].get('message', reply['error'])}")
                return reply.get("result", {})

    def wait_loaded(self, session: str) -> None:
        """Block until the page of ``session`` fired its load event."""
        while session not in self.loaded:
            self._receive()

    def _receive(self) -> dict:
        while b"\0" not in self._buffer:
            left = self._deadline - time.monotonic()
            if left <= 0:
                raise DevToolsError("no answer before the deadline")
            ready, _, _ = select.select([self._read], [], [], left)
            if ready:
                chunk = os.read(self._read, 1 << 20)
                if not chunk:
                    raise DevToolsError("the browser closed its DevTools pipe")
                self._buffer += chunk
        line, self._buffer = self._buffer.split(b"\0", 1)
        message = json.loads(line)
        if message.get("method") == "Page.loadEventFired" and "sessionId" in message:
            self.loaded.add(message["sessionId"])
        return message


class _Child:
    """A spawned process: wait with a deadline, kill and reap."""

    def __init__(self, pid: int) -> None:
        self.pid, self.done = pid, False

    def wait(self, timeout_s: float) -> None:
        """Reap the process; TimeoutError if it is still running after ``timeout_s`` [s]."""
        deadline = time.monotonic() + timeout_s
        while not self.done:
            if os.waitpid(self.pid, os.WNOHANG)[0]:
                self.done = True
            elif time.monotonic() > deadline:
                raise TimeoutError(f"the browser did not exit within {timeout_s:g} s")
            else:
                time.sleep(0.02)

    def kill(self) -> None:
        """SIGKILL and reap, unless already reaped."""
        if not self.done:
            os.kill(self.pid, signal.SIGKILL)
            os.waitpid(self.pid, 0)
            self.done = True


def print_pdfs(binary: str, flags: tuple[str, ...], pages: list[Path], profile: Path,
               timeout_s: float) -> list[bytes]:
    """The PDF bytes of each HTML file of ``pages``, printed by one ``binary`` process.

    The tabs lay out side by side (all navigated first), then print one after the other.
    """
    if os.name != "posix":
        raise DevToolsError("the DevTools pipe is used on POSIX systems only")
    import fcntl  # POSIX only, as this path is

    def above_four(fd: int) -> int:  # no pipe end at 0-4, where the child's ends go
        moved = fcntl.fcntl(fd, fcntl.F_DUPFD_CLOEXEC, 10)
        os.close(fd)
        return moved

    to_browser, from_us = map(above_four, os.pipe())
    to_us, from_browser = map(above_four, os.pipe())
    # the browser reads fd 3 and writes fd 4; posix_spawn places them (no preexec_fn, which is
    # unsafe in a process with threads); dup2 clears close-on-exec on the copies only
    actions = [(os.POSIX_SPAWN_OPEN, 0, os.devnull, os.O_RDONLY, 0),
               (os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0),
               (os.POSIX_SPAWN_OPEN, 2, os.devnull, os.O_WRONLY, 0),
               (os.POSIX_SPAWN_DUP2, to_browser, 3),
               (os.POSIX_SPAWN_DUP2, from_browser, 4)]
    argv = [binary, *flags, "--remote-debugging-pipe", f"--user-data-dir={profile}",
            "about:blank"]
    try:
        pid = os.posix_spawn(binary, argv, os.environ, file_actions=actions)
    except OSError as error:
        for fd in (to_browser, from_us, to_us, from_browser):
            os.close(fd)
        raise DevToolsError(f"cannot start {binary}: {error}") from None
    os.close(to_browser)
    os.close(from_browser)
    process = _Child(pid)
    try:
        pipe = _Pipe(from_us, to_us, time.monotonic() + timeout_s)
        sessions = []
        for page in pages:
            target = pipe.command("Target.createTarget", {"url": "about:blank"})["targetId"]
            session = pipe.command("Target.attachToTarget",
                                   {"targetId": target, "flatten": True})["sessionId"]
            pipe.command("Page.enable", session=session)
            pipe.command("Emulation.setDeviceMetricsOverride", VIEWPORT, session=session)
            pipe.command("Page.navigate", {"url": page.resolve().as_uri()}, session=session)
            sessions.append(session)
        printed = []
        for session in sessions:
            pipe.wait_loaded(session)
            data = pipe.command("Page.printToPDF", PRINT_PARAMETERS, session=session)["data"]
            printed.append(base64.b64decode(data))
        try:
            pipe.command("Browser.close")
        except DevToolsError:
            pass  # the browser may close the pipe before it answers
        process.wait(timeout_s=30)
        return printed
    except (OSError, ValueError, KeyError, TimeoutError) as error:
        raise DevToolsError(f"{type(error).__name__}: {error}") from None
    finally:
        process.kill()
        os.close(from_us)
        os.close(to_us)
