"""Running one fuzz variant in its own process under caps, and judging what came out.

:func:`run_capped` forks a child of the fuzz process (the package already imported, so a
variant costs its analysis, not a start-up), which runs the variant's action and writes a
small JSON result into a pipe. The parent polls the child's resident memory every 20 ms and
kills it above the memory cap or past the time cap; the peak RSS comes from ``wait4``.

What the child runs mirrors the command line: ``analyze`` is the pipeline and the exit code
``iso15066-report analyze`` gives (without rendering the report: escaping was checked in the
previous round), ``cli`` is :func:`iso15066_report.cli.main` itself, the fleet actions run the
fleet's own worker function (:func:`~iso15066_report.fleet.runner.run_campaign`) without Dask.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import select
import signal
import time
from pathlib import Path
from typing import Any, Callable

from fuzz_families import SECRET, Variant, lab_table


def _analyze(folder: Path) -> dict[str, Any]:
    from iso15066_report.assessment.campaign.pipeline import analyze
    from iso15066_report.report.terminal import exit_code

    analysis = analyze(folder)
    if not analysis.trials and not analysis.rejected:
        return {"code": 2, "error": "no trial files"}
    text = analysis.to_json()
    data = json.loads(text)
    laxer = _find(data, "limits_laxer")
    return {
        "code": exit_code(analysis), "verdict": analysis.overall.verdict,
        "rejected": [r.path for r in analysis.rejected],
        "flagged": [t.source_file for t in analysis.trials if t.flags],
        "trials": [t.source_file for t in analysis.trials],
        "laxer": bool(laxer), "leak": SECRET in text,
    }


def _find(data: Any, key: str) -> Any:
    if isinstance(data, dict):
        if key in data:
            return data[key]
        data = list(data.values())
    if isinstance(data, list):
        for item in data:
            found = _find(item, key)
            if found:
                return found
    return None


def _cli(words: list[str], log: Path) -> dict[str, Any]:
    from iso15066_report.cli import main

    code = main(words)
    return {"code": code, "leak": SECRET in log.read_text(encoding="utf-8", errors="replace")}


def _fleet(folder: Path, where: str, factor: float) -> dict[str, Any]:
    from iso15066_report.fleet.runner import CampaignTask, run_campaign

    task = CampaignTask(str(folder), str(folder.parent / f"{folder.name}-fleet"), "c", ("html",))
    first = run_campaign(task)
    lab_table(folder / where, "ACME lab rule", "pelvis", factor)  # stricter: must FAIL now
    second = run_campaign(task)
    return {"code": second.exit_code, "status": second.status, "first": first.exit_code,
            "error": second.error}


def _fleet_alone(folder: Path) -> dict[str, Any]:
    from iso15066_report.fleet.runner import plan_tasks, run_campaign

    tasks, clashes = plan_tasks(folder, folder.parent / f"{folder.name}-fleet",
                                formats=("html",), alpha=None, force=False)
    outcomes = [run_campaign(t) for t in tasks] + clashes
    return {"code": max(o.exit_code for o in outcomes), "error": outcomes[0].error}


def _fleet18(folder: Path, cid: str, device: str) -> dict[str, Any]:
    import csv

    from fuzz_families import edit_toml
    from iso15066_report.fleet.runner import plan_tasks, run_campaign
    from iso15066_report.fleet.summary import write_summary

    out = folder.parent / f"{folder.name}-fleet"
    edit_toml(folder / "campaign.toml", lambda d: d["campaign"].update(id=cid))
    tasks, clashes = plan_tasks(folder, out, formats=("html",), alpha=None, force=False)
    refused = not tasks and len(clashes) == 1 and clashes[0].exit_code == 2
    edit_toml(folder / "campaign.toml", lambda d: d["campaign"].update(id="c", device=device))
    tasks, _ = plan_tasks(folder, out, formats=("html",), alpha=None, force=False)
    outcomes = [run_campaign(t) for t in tasks]
    write_summary(outcomes, out)
    rows = list(csv.DictReader((out / "fleet.csv").open(encoding="utf-8")))
    escaped = all(r["device"].startswith("'") for r in rows)
    return {"code": outcomes[0].exit_code, "refused": refused, "escaped": escaped}


def _child(variant: Variant, log: Path) -> dict[str, Any]:
    kind, *rest = variant.action
    if kind == "analyze":
        return _analyze(variant.folder)
    if kind == "cli":
        return _cli(rest[0], log)
    if kind == "fleet":
        return _fleet(variant.folder, *rest)
    if kind == "fleet_alone":
        return _fleet_alone(variant.folder)
    return _fleet18(variant.folder, *rest)


def _run_child(folder: Path, build: Callable[[], Variant], write: int) -> None:
    log = folder.parent / f"{folder.name}.log"
    try:
        fd = os.open(log, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        os.dup2(fd, 1)
        os.dup2(fd, 2)
        try:
            variant = build()  # in the child: the two jobs build their variants in parallel
        except Exception as error:  # noqa: BLE001 - a bug of the fuzz, not of the product
            os.write(write, json.dumps({"code": None, "build_error": repr(error)[:300]}).encode())
            return
        try:
            result = _child(variant, log)
        except SystemExit as stop:
            result = {"code": stop.code if isinstance(stop.code, int) else 2, "note": "SystemExit"}
        except Exception as error:  # noqa: BLE001 - the product's error classes
            from iso15066_report.errors import ReportError

            code = 2 if isinstance(error, (ReportError, OSError)) else 3
            result = {"code": code, "error": f"{type(error).__name__}: {str(error)[:300]}"}
            if code == 2:
                result["leak"] = SECRET in str(error)
        result.update(expect=variant.expect, note=variant.note)
        os.write(write, json.dumps(result).encode())
    finally:
        os._exit(0)


def _cpu(pid: int) -> float:
    """[s] CPU time of ``pid`` so far, its reaped children included (0 when it is gone)."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as stat:
            fields = stat.read().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return sum(int(f) for f in fields[11:15]) / os.sysconf("SC_CLK_TCK")


def _rss(pid: int) -> int:
    """[bytes] resident memory of ``pid`` now (0 when it is gone)."""
    try:
        with open(f"/proc/{pid}/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("VmRSS"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


@contextlib.contextmanager
def _ignore_sigchld():
    previous = signal.getsignal(signal.SIGCHLD)
    signal.signal(signal.SIGCHLD, signal.SIG_DFL)
    try:
        yield
    finally:
        signal.signal(signal.SIGCHLD, previous)


class Running:
    """One child at work: its pid, the pipe it answers on, when it started."""

    def __init__(self, family: str, folder: Path, build: Callable[[], Variant]) -> None:
        self.family, self.folder = family, folder
        read, write = os.pipe()
        pid = os.fork()
        if pid == 0:
            os.close(read)
            _run_child(folder, build, write)
        os.close(write)
        self.pid, self.pipe, self.start, self.chunks = pid, read, time.perf_counter(), []
        self.peak = 0
        self.killed = ""

    def poll(self, seconds_cap: float, memory_cap: int,
             hang_seconds: float = 600.0) -> dict[str, Any] | None:
        """The result when the child has ended (killed over a cap included), else None.

        ``seconds_cap`` caps the child's CPU time (its own and its reaped children's), so that
        a loaded machine (other jobs, a test suite beside it) does not turn a slow start into an
        "over limits"; ``hang_seconds`` of wall time catch a run that waits for ever without
        using the CPU (a FIFO read)."""
        while select.select([self.pipe], [], [], 0)[0]:
            block = os.read(self.pipe, 65536)
            if not block:
                break
            self.chunks.append(block)
        pid, status, usage = os.wait4(self.pid, os.WNOHANG)
        elapsed = time.perf_counter() - self.start
        if pid == 0:
            rss = _rss(self.pid)
            self.peak = max(self.peak, rss)
            if rss > memory_cap:
                self.killed = f"memory {rss / 2**30:.2f} GB"
            elif _cpu(self.pid) > seconds_cap:
                self.killed = f"CPU {_cpu(self.pid):.0f} s"
            elif elapsed > hang_seconds:
                self.killed = f"hang: {elapsed:.0f} s wall"
            if self.killed:
                os.kill(self.pid, signal.SIGKILL)
            return None
        while True:
            block = os.read(self.pipe, 65536)
            if not block:
                break
            self.chunks.append(block)
        os.close(self.pipe)
        peak = max(self.peak, usage.ru_maxrss * 1024)
        try:
            result = json.loads(b"".join(self.chunks) or b"{}")
        except ValueError:
            result = {}
        if self.killed or "code" not in result:
            result = {"code": None, "over": self.killed or f"died (status {status})"}
        elif "build_error" in result:
            result["code"] = None
        result["seconds"] = elapsed
        result["cpu"] = usage.ru_utime + usage.ru_stime
        result["peak_rss"] = peak
        if peak > memory_cap:
            result["over"] = result.get("over") or f"memory {peak / 2**30:.2f} GB"
        if result["cpu"] > seconds_cap:
            result["over"] = result.get("over") or f"CPU {result['cpu']:.0f} s"
        return result


def judge(variant: Variant, result: dict[str, Any], clean_codes: dict[str, int]) -> str:
    """``ok``, ``silent PASS``, ``exit 3``, ``over limits``, ``leak``, ``wrong answer`` or
    ``fuzz error`` (the variant could not be built: a bug of the fuzz, counted apart)."""
    if result.get("build_error"):
        return "fuzz error"
    if result.get("over"):
        return "over limits"
    code = result["code"]
    if code == 3:
        return "exit 3"
    if result.get("leak"):
        return "leak"
    expect = variant.expect
    if expect == "not_pass":
        return "silent PASS" if code == 0 else "ok"
    if expect == "usage":
        return "silent PASS" if code == 0 else ("ok" if code == 2 else "wrong answer")
    if expect.startswith("same:"):
        wanted = int(expect.split(":")[1])
        if code == wanted:
            return "ok"
        return "silent PASS" if code == 0 else "wrong answer"
    if expect.startswith("reject:"):
        name = expect.split(":", 1)[1]
        if code != 0 or name in result.get("rejected", ()):
            return "ok"
        return "silent PASS" if name in result.get("trials", ()) else "wrong answer"
    if expect == "laxer_listed":
        return "ok" if code != 0 or result.get("laxer") else "silent PASS"
    if expect == "flagged_copies":
        copied = [n for n in result.get("trials", ())
                  if int(re.search(r"_r(\d+)\.", n).group(1)) >= 4
                  and n not in result.get("flagged", ())]
        return "silent PASS" if code == 0 and copied else "ok"
    if expect == "reanalysed":
        if result.get("status") == "skipped":
            return "silent PASS" if code == 0 else "wrong answer"
        return "ok" if code == 1 else ("silent PASS" if code == 0 else "wrong answer")
    if expect == "escaped":
        return "ok" if result.get("refused") and result.get("escaped") else "silent PASS"
    return "ok"  # "any": only the caps and exit 3 count
