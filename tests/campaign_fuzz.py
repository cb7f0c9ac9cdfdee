"""Mutated campaigns for the fuzz tests (tests/e2e/test_fuzz_campaigns.py) and the fuzz benchmark
(benchmarks/fuzz.py): each mutation turns a clean, passing trial of ``sample_logs`` into a
broken or implausible one that must end in a rejection, a plausibility flag, a FAIL or a
NOT ASSESSED trial, never a silent PASS (issue 14).

A variant is one folder with ``campaign.toml`` and one (or two) CSV pairs, written by the
mutation from the committed sample files; :func:`outcome` analyses it and names what caught it.
"""

from __future__ import annotations

import dataclasses
import io
import random
import shutil
from pathlib import Path
from typing import Callable

import numpy as np

from iso15066_report.assessment.record import RejectedInput
from iso15066_report.io import campaign_toml_text, load_campaign_config
from iso15066_report.io.campaign.campaign import CampaignConfig
from iso15066_report.assessment.campaign.pipeline import analysis_settings
from iso15066_report.assessment.trials.trial_files import process_file
from iso15066_report.report.finding_words import filter_finding_words, flag_words

SAMPLE = Path(__file__).resolve().parent / "csv_campaign"  # the CSV campaign (the twin, CSV pairs)
#: Clean trials that pass on their own (abdomen, peaks 77-153 N below the 220 N limit).
BASE_TRIALS = tuple(f"abdomen_0{speed}rpm_r{rep}.csv" for speed in (2000, 3000, 4000)
                    for rep in (1, 2))
LBF = 4.4482216152605  # N per lbf


def sample_config() -> CampaignConfig:
    return load_campaign_config(SAMPLE / "campaign.toml")


def copy_trial(folder: Path, name: str, config: CampaignConfig, as_name: str | None = None,
               **entry_changes: object) -> str:
    """Copy the CSV pair ``name`` of sample_logs (and its pressure map) into ``folder`` (as
    ``as_name``) and add its ``[trials]`` row (with ``entry_changes``) to
    ``folder/campaign.toml``."""
    target = as_name or name
    shutil.copyfile(SAMPLE / name, folder / target)
    shutil.copyfile(SAMPLE / name.replace(".csv", ".force.csv"),
                    folder / target.replace(".csv", ".force.csv"))
    pressure = SAMPLE / name.replace(".csv", ".pressure.csv")
    if pressure.exists():  # the twin's pressure map: the trial's pressure input
        shutil.copyfile(pressure, folder / target.replace(".csv", ".pressure.csv"))
    toml = folder / "campaign.toml"
    current = load_campaign_config(toml) if toml.exists() else dataclasses.replace(
        config, trials={})
    entry = config.trials[name].model_copy(update=entry_changes)
    toml.write_text(campaign_toml_text(dataclasses.replace(
        current, trials={**current.trials, target: entry})), encoding="utf-8")
    return target


def _read_columns(path: Path) -> tuple[str, np.ndarray]:
    text = path.read_text(encoding="utf-8")
    header, _, body = text.partition("\n")
    return header, np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2)


def _write_columns(path: Path, header: str, table: np.ndarray) -> None:
    lines = [header] + [",".join(repr(float(v)) for v in row) for row in table]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def _force_path(folder: Path, name: str) -> Path:
    return folder / name.replace(".csv", ".force.csv")


def _map_force(folder: Path, name: str, change: Callable[[np.ndarray], np.ndarray]) -> None:
    path = _force_path(folder, name)
    header, table = _read_columns(path)
    table[:, 1] = change(table[:, 1])
    _write_columns(path, header, table)


# --------------------------------------------------------------------------- mutations
# Each takes (rng, folder, base trial name, config), writes the variant, and returns what the
# product must say: "rejected", a plausibility flag kind, or "not_pass" (any of FAIL, NOT
# ASSESSED, a flag or a rejection).


def cut_inside_row(rng: random.Random, folder: Path, name: str, config: CampaignConfig) -> str:
    copy_trial(folder, name, config)
    path = _force_path(folder, name)
    data = path.read_bytes()
    ends = [i for i, b in enumerate(data) if b == 0x0A]
    k = rng.randrange(len(ends) // 5, len(ends) - 1)  # anywhere after the first fifth
    cut = rng.randrange(ends[k] + 2, ends[k + 1])  # inside row k + 1, after its first char
    path.write_bytes(data[:cut])
    return "rejected"


def cut_at_row_end(rng: random.Random, folder: Path, name: str, config: CampaignConfig) -> str:
    copy_trial(folder, name, config)
    path = _force_path(folder, name)
    lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    keep = rng.randrange(len(lines) // 5, int(len(lines) * 0.8))
    path.write_text("".join(lines[:keep]), encoding="utf-8")
    return "not_pass"


def wrong_force_unit(rng: random.Random, folder: Path, name: str, config: CampaignConfig) -> str:
    copy_trial(folder, name, config)
    factor = rng.choice([1 / LBF, 0.1, 0.001, LBF, 10.0])  # lbf/daN/kN read as N, and back
    _map_force(folder, name, lambda f: f * factor)
    return "force_model_mismatch"


def force_partly_read(rng: random.Random, folder: Path, name: str,
                      config: CampaignConfig) -> str:
    """The force read off by a factor short of a unit's: another axis that carries part of
    the force (force_field on x of a pad pressed along z), a torque divided by a wrong lever
    arm, another actuator's gear ratio (x 1.96: 222:1 read as 100:1)."""
    copy_trial(folder, name, config)
    factor = rng.choice([0.55, 0.6, 0.625, 0.65, 1.6, 1.8, 1.96])
    _map_force(folder, name, lambda f: f * factor)
    return "force_model_mismatch"


def tare_offset(rng: random.Random, folder: Path, name: str, config: CampaignConfig) -> str:
    copy_trial(folder, name, config)
    sign = rng.choice([-1.0, 1.0])
    fraction = rng.uniform(0.1, 0.4)
    _map_force(folder, name, lambda f: f + sign * fraction * float(np.max(f)))
    return "tare_offset"


def clipped(rng: random.Random, folder: Path, name: str, config: CampaignConfig) -> str:
    copy_trial(folder, name, config)
    fraction = rng.uniform(0.5, 0.95)
    _map_force(folder, name, lambda f: np.minimum(f, fraction * float(np.max(f))))
    return "saturated"


def _set_analysis(folder: Path, **changes: object) -> None:
    """Rewrite ``folder/campaign.toml`` with ``[analysis]`` settings changed."""
    toml = folder / "campaign.toml"
    current = load_campaign_config(toml)
    toml.write_text(campaign_toml_text(dataclasses.replace(
        current, analysis=current.analysis.model_copy(update=changes))), encoding="utf-8")


def clipped_filtered(rng: random.Random, folder: Path, name: str,
                     config: CampaignConfig) -> str:
    """A clipped top seen through a chosen low-pass inside its own rules (the abdomen's
    impacts last 50 ms or more: 4 / half-width is below 100 Hz): the filter rounds the flat
    top off, so only the recorded samples show the clipping."""
    clipped(rng, folder, name, config)
    _set_analysis(folder, force_filter="butterworth",
                  force_filter_order=rng.choice([1, 2, 4, 8]),
                  force_filter_cutoff_hz=rng.choice([100.0, 200.0, 400.0, 900.0]))
    return "saturated"


def slow_device_filtered(rng: random.Random, folder: Path, name: str,
                         config: CampaignConfig) -> str:
    """A device too slow for the contact (50 Hz and slower) seen through a chosen low-pass
    below its Nyquist frequency: the filter widens and merges the contacts (the onset comes
    earlier, the half-width over a merged span grows), so only the recorded samples show the
    device is too slow or the cut-off too low for the contact."""
    copy_trial(folder, name, config)
    path = _force_path(folder, name)
    header, table = _read_columns(path)
    step = rng.choice([40, 50])  # 2 kHz -> 50, 40 Hz
    _write_columns(path, header, table[rng.randrange(step)::step])
    # 0.2 to 0.3 x the rate: inside the Nyquist rule, low enough to widen the contacts
    _set_analysis(folder, force_filter="butterworth", force_filter_order=rng.choice([1, 2, 4]),
                  force_filter_cutoff_hz=rng.choice([0.2, 0.25, 0.3]) * 2000.0 / step)
    return "not_pass"


def wrong_speed(rng: random.Random, folder: Path, name: str, config: CampaignConfig) -> str:
    factor = rng.choice([0.5, 0.7, 0.8, 1.25, 1.5, 2.0, 3.0])
    copy_trial(folder, name, config, speed_rpm=config.trials[name].speed_rpm * factor)
    return "speed_mismatch"


def slow_device(rng: random.Random, folder: Path, name: str, config: CampaignConfig) -> str:
    copy_trial(folder, name, config)
    path = _force_path(folder, name)
    header, table = _read_columns(path)
    step = rng.choice([40, 50, 80, 100, 150])  # 2 kHz -> 50, 40, 25, 20, 13.3 Hz
    _write_columns(path, header, table[rng.randrange(step)::step])
    return "not_pass"  # too few samples on the rise (flag) or no impact kept (NOT ASSESSED)


def other_trials_force(rng: random.Random, folder: Path, name: str,
                       config: CampaignConfig) -> str:
    copy_trial(folder, name, config)
    others = [n for n in config.trials if not n.startswith(name.split("_")[0])]
    donor = rng.choice(others)  # another region: another pad, another force profile
    shutil.copyfile(SAMPLE / donor.replace(".csv", ".force.csv"), _force_path(folder, name))
    return "not_pass"


MUTATIONS: dict[str, Callable[[random.Random, Path, str, CampaignConfig], str]] = {
    "cut_inside_row": cut_inside_row,
    "cut_at_row_end": cut_at_row_end,
    "wrong_force_unit": wrong_force_unit,
    "force_partly_read": force_partly_read,
    "tare_offset": tare_offset,
    "clipped": clipped,
    "clipped_filtered": clipped_filtered,
    "wrong_speed": wrong_speed,
    "slow_device": slow_device,
    "slow_device_filtered": slow_device_filtered,
    "other_trials_force": other_trials_force,
}


@dataclasses.dataclass(frozen=True)
class Outcome:
    """How the product answered one variant."""

    rejected: bool
    verdict: str  # the trial's verdict ("" when rejected)
    flags: tuple[str, ...]  # plausibility flag kinds
    message: str  # the rejection reason or the flags' messages

    @property
    def silent_pass(self) -> bool:
        """A PASS without any flag: what no mutation may end in."""
        return not self.rejected and self.verdict == "PASS" and not self.flags

    @property
    def caught(self) -> bool:
        """Rejected, or a trial verdict other than PASS (FAIL, or NOT ASSESSED with a flag or
        a note saying why), or a chosen force filter's finding (a blocker: no campaign PASS)."""
        return (self.rejected or self.verdict != "PASS"
                or any(k.startswith("force_filter_") for k in self.flags))

    def as_expected(self, expected: str) -> bool:
        """True when the product answered exactly as the mutation says (a rejection, or the
        named flag); a FAIL or another flag is conservative too, only less precise."""
        if expected == "rejected":
            return self.rejected
        if expected == "not_pass":
            return self.caught
        return expected in self.flags and self.caught


def outcome(folder: Path, name: str) -> Outcome:
    """Analyse the trial ``name`` of the variant ``folder`` as the campaign runner does."""
    config = load_campaign_config(folder / "campaign.toml")
    item = process_file(folder / name, config, config.observer, analysis_settings(config, None))
    if isinstance(item, RejectedInput):
        return Outcome(True, "", (), item.reason)
    result = item.result
    # A chosen force filter's finding is a blocker of the campaign (force_filter.py): counted
    # with the flags, it keeps the trial's PASS from being a PASS of the campaign.
    kinds = (tuple(f.kind for f in result.flags)
             + tuple(f.kind for f in result.force_filter_findings))
    messages = ([flag_words(f) for f in result.flags]
                + [filter_finding_words(f) for f in result.force_filter_findings])
    return Outcome(False, result.verdict, kinds, "; ".join(messages))


def variant(kind: str, seed: int, root: Path) -> tuple[Path, str, str]:
    """Write variant ``seed`` of mutation ``kind`` under ``root``: (folder, trial, expected)."""
    rng = random.Random(f"{kind}-{seed}")
    folder = root / f"{kind}-{seed}"
    folder.mkdir(parents=True)
    name = rng.choice(BASE_TRIALS)
    expected = MUTATIONS[kind](rng, folder, name, sample_config())
    return folder, name, expected


# --------------------------------------------------------------------------- campaign.toml

#: Values no numeric parameter may take silently (the issue's crashes, and TOML's odd numbers).
BAD_NUMBERS = ("inf", "-inf", "nan", "true", "false", '"1.5"', "1e308", "-1e308", "1e-300",
               "-1.0", "0", "1.5", "1e6", "-0.0")


def numeric_keys(config: CampaignConfig) -> list[tuple[str, str]]:
    """(section, key) of every numeric setting of the sections with numbers."""
    out = []
    for section in ("actuator", "controller", "observer", "analysis", "validation"):
        value = getattr(config, section)
        names = (value.model_dump() if hasattr(value, "model_dump")
                 else dataclasses.asdict(value))
        out += [(section, k) for k, v in names.items()
                if isinstance(v, (int, float)) and not isinstance(v, bool)]
    return sorted(out)


def toml_variant(rng: random.Random) -> tuple[str, str, str, str]:
    """(text of a campaign.toml with one mutated number, section, key, value)."""
    section, key = rng.choice(numeric_keys(CampaignConfig()))
    value = rng.choice(BAD_NUMBERS)
    return f"[{section}]\n{key} = {value}\n", section, key, value
