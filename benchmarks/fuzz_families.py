"""The mutation families of issue 27 for benchmarks/fuzz.py: one family per numbered point.

Every variant is a campaign folder built from ``sample_logs`` (or the same trials written as
CSV pairs), one mutation applied, and an action with what the product must answer:

- ``not_pass``: anything but PASS (exit 0 is a silent PASS);
- ``reject:NAME``: the file NAME rejected, or the campaign not passing (exit 0 with NAME
  analysed is a silent PASS);
- ``usage``: exit 2 (an input error named on one line); exit 0 is a silent PASS;
- ``same:CODE``: the campaign's own exit code CODE (the mutation must change nothing);
- ``escaped``: (fleet.csv) the text cells are written as text, the summary files kept.

Bases (built once by :func:`build_bases`): ``pass`` = the nine pelvis trials (3850 rpm
passes, 5500 and 7200 rpm fail; operating speed 3850: PASS, exit 0), ``fail`` = the same at
operating speed 5500 (FAIL, exit 1), ``chest`` = the nine chest trials (operating 2450: PASS; since issue 22 a head region is
for information only, so the skull base of the first runs became the chest),
``csv`` = the pelvis trials written as CSV pairs (PASS).
"""

from __future__ import annotations

import dataclasses
import os
import random
import shutil
import sys
import tomllib
from pathlib import Path
from typing import Callable

import tomli_w

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from campaign_subset import subset_campaign  # noqa: E402
from mcap_bombs import with_extra_chunk  # noqa: E402

SAMPLE = ROOT / "sample_logs"
LIMITS = ROOT / "iso15066_report" / "core" / "standard" / "data" / "iso_ts_15066_2016.toml"
SECRET = "SECRET-TOKEN-27-never-echoed"
SPEEDS = {"pelvis": (3850, 5500, 7200), "chest": (2450, 3500, 4550)}


@dataclasses.dataclass
class Variant:
    """One mutated campaign: where it is, what to run, what must come out."""

    family: str
    folder: Path
    action: tuple  # ("analyze",) | ("cli", [words]) | ("fleet", limits) | ("fleet18", ids)
    expect: str
    note: str = ""


# --------------------------------------------------------------------------- helpers

def stems(region: str) -> list[str]:
    return [f"{region}_{s:05d}rpm_r{k}" for s in SPEEDS[region] for k in (1, 2, 3)]


def edit_toml(path: Path, change: Callable[[dict], object]) -> None:
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    change(data)
    path.write_text(tomli_w.dumps(data), encoding="utf-8")


def _only_region(folder: Path, region: str, speed: float) -> None:
    def change(d: dict) -> None:
        d["application"]["regions"] = {region: {"operating_speed_rpm": float(speed)}}
    edit_toml(folder / "campaign.toml", change)


def build_bases(root: Path) -> dict[str, Path]:
    """The four base campaigns (see the module docstring) under ``root``."""
    from iso15066_report.io import TrialEntry, load_campaign_config, read_trial, write_trial

    bases = {}
    for name, region, speed in (("pass", "pelvis", 3850), ("fail", "pelvis", 5500),
                                ("chest", "chest", 2450)):
        folder = subset_campaign(SAMPLE, root / name, stems(region))
        _only_region(folder, region, speed)
        bases[name] = folder
    csv = root / "csv"
    shutil.copytree(bases["pass"], csv)
    config = load_campaign_config(csv / "campaign.toml")
    rows = {}
    for stem in stems("pelvis"):
        trial = read_trial(csv / f"{stem}.mcap", config, align=False)
        (csv / f"{stem}.mcap").unlink()
        write_trial(trial, csv, stem, "csv")
        rows[f"{stem}.csv"] = TrialEntry.from_meta(trial.meta).model_dump(exclude_none=True)
    edit_toml(csv / "campaign.toml", lambda d: d.update(trials=rows))
    bases["csv"] = csv
    return bases


def copy_base(bases: dict[str, Path], name: str, target: Path) -> Path:
    shutil.copytree(bases[name], target, symlinks=True)
    return target


def rewrite_mcap(path: Path, *, keep: Callable[[int, int], bool] = lambda k, t: True,
                 log_time: Callable[[int, int], int] = lambda k, t: t,
                 extra_metadata: dict[str, str] | None = None) -> None:
    """``path`` rewritten message by message: ``keep(k, log_time)`` drops messages,
    ``log_time(k, t)`` restamps, ``extra_metadata`` adds a second ``iso15066`` record."""
    from mcap.reader import make_reader
    from mcap.writer import Writer

    copy = path.with_suffix(".tmp")
    with path.open("rb") as source, copy.open("wb") as target:
        reader, writer = make_reader(source), Writer(target)
        writer.start(profile=reader.get_header().profile, library="fuzz")
        summary = reader.get_summary()
        for schema in summary.schemas.values():
            writer.register_schema(schema.name, schema.encoding, schema.data)
        for channel in summary.channels.values():
            writer.register_channel(channel.topic, channel.message_encoding, channel.schema_id,
                                    channel.metadata)
        for record in reader.iter_metadata():
            writer.add_metadata(record.name, record.metadata)
        if extra_metadata is not None:
            writer.add_metadata("iso15066", extra_metadata)
        for k, (_, channel, message) in enumerate(reader.iter_messages(log_time_order=False)):
            if keep(k, message.log_time):
                writer.add_message(channel.id, log_time(k, message.log_time), message.data,
                                   message.publish_time, message.sequence)
        writer.finish()
    copy.replace(path)


def _time_range(path: Path) -> tuple[int, int]:
    from mcap.reader import make_reader

    with path.open("rb") as source:
        stats = make_reader(source).get_summary().statistics
    return stats.message_start_time, stats.message_end_time


def _evidence_end(path: Path) -> int:
    """[ns] the log time up to which ``path`` holds all its contact evidence: the last force
    sample above 5 % of the record's peak (the end of its last contact). A cut after it
    keeps every contact whole and loses free motion only; the recording still ends
    at least 0.6 s after the first onset there (the sample's last chest contacts end 0.9-1.0 s
    after the record's start), so the product's coverage rule holds and its PASS is right.
    (A first oracle, the last contact plus 0.6 s, was stricter than the uncut files: 2 of 75
    right PASSes counted as silent.)"""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    with path.open("rb") as source:
        reader = make_reader(source, decoder_factories=[DecoderFactory()])
        samples = [(m.log_time, d.wrench.force.z)
                   for _, _, m, d in reader.iter_decoded_messages(topics=["/force"])]
    peak = max(abs(f) for _, f in samples)
    last = max(t for t, f in samples if abs(f) > 0.05 * peak)
    return last


def _message_count(path: Path) -> int:
    from mcap.reader import make_reader

    with path.open("rb") as source:
        return make_reader(source).get_summary().statistics.message_count


def map_trial(folder: Path, stem: str, change: Callable) -> None:
    """Rewrite ``stem``.mcap through the package's reader and writer with ``change(trial)``."""
    from iso15066_report.io import load_campaign_config, read_trial, write_trial

    config = load_campaign_config(folder / "campaign.toml")
    trial = read_trial(folder / f"{stem}.mcap", config, align=False)
    (folder / f"{stem}.mcap").unlink()
    write_trial(change(trial), folder, stem, "ros2-mcap")


def as_bag(folder: Path, stem: str) -> Path:
    """``stem``.mcap of ``folder`` replaced by a rosbag2 bag folder ``stem`` (rosbags' writer,
    MCAP storage) of the same recording; its [trials] row is found by the bag's name."""
    from bag_writer import write_bag

    from iso15066_report.io import load_campaign_config, read_trial

    config = load_campaign_config(folder / "campaign.toml")
    trial = read_trial(folder / f"{stem}.mcap", config, align=False)
    (folder / f"{stem}.mcap").unlink()
    write_bag(folder / stem, trial, origin_ns=trial.meta.start_time_ns or 0)
    return next((folder / stem).glob("*.mcap"))


def lab_table(path: Path, name: str, region: str, factor: float) -> None:
    data = tomllib.loads(LIMITS.read_text(encoding="utf-8"))
    data["edition"]["name"] = name
    for row in data["location"]:
        if row["region"] == region:
            row["quasi_static_force_N"] *= factor
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(tomli_w.dumps(data), encoding="utf-8")


def deep(levels: int) -> str:
    return "[" * levels + "]" * levels


# --------------------------------------------------------------------------- families
# Each: (rng, bases, folder) -> Variant; folder does not exist yet.

def p01_comment(rng, bases, folder):
    copy_base(bases, "fail", folder)
    comment = rng.choice([
        "iso15066-report simulate x --help", "iso15066-report simulate x -h",
        "iso15066-report simulate x --version", "iso15066-report simulate x --application 'open",
        "iso15066-report simulate x --points chest:2450:1000000000",
        "iso15066-report simulate x --no-such-option", "iso15066-report simulate",
        "iso15066-report simulate x --regions chest --points chest:1:1",
        "iso15066-report simulate x --campaign /dev/zero", "$(rm -rf /) `id`",
        "iso15066-report simulate x --seed " + "9" * rng.randrange(20, 5000),
    ])
    toml = folder / "campaign.toml"
    toml.write_text("# Simulated campaign: regenerate it byte for byte with\n#   " + comment
                    + "\n" + toml.read_text(encoding="utf-8"), encoding="utf-8")
    words = (["plan", str(folder), "-o", str(folder.parent / f"{folder.name}-plan")]
             if rng.random() < 0.3 else None)
    return Variant("p01_comment", folder, ("cli", words) if words else ("analyze",),
                   "same:0" if words else "same:1", comment[:40])


def p02_short_recording(rng, bases, folder):
    # The trials at the operating speed, where a lost re-impact could hide a failure. (The
    # failing 4550 rpm trials were the victims of the first run: 10 of 1200 variants PASSed,
    # rightly: they fail on their first impact and lie above 3500 rpm, whose failures cap the
    # speed at 2450 rpm, so a re-impact cut off them cannot change the verdict.)
    copy_base(bases, "chest", folder)
    victims = [f"chest_02450rpm_r{k}.mcap" for k in (1, 2, 3)]
    victims = rng.sample(victims, rng.randrange(1, 4))
    mode = rng.choice(["bytes", "time"])
    evidence_lost = mode == "bytes"  # a truncated file: rejected or salvaged, never a PASS
    for name in victims:
        path = folder / name
        if mode == "bytes":
            data = path.read_bytes()
            path.write_bytes(data[: int(len(data) * rng.uniform(0.45, 0.95))])
        else:
            start, end = _time_range(path)
            cut = start + int((end - start) * rng.uniform(0.3, 0.9))
            evidence_lost |= cut < _evidence_end(path)
            rewrite_mcap(path, keep=lambda k, t: t <= cut)
    # A cut after the last contact loses nothing: the base's own PASS (exit 0) is right then,
    # and so is INCOMPLETE where the product finds the record ends too close to a contact.
    return Variant("p02_short_recording", folder, ("analyze",),
                   "not_pass" if evidence_lost else "any", mode)


def p03_guard_without_u(rng, bases, folder):
    copy_base(bases, "pass", folder)
    how = rng.choice(["removed", "zero", "percent zero"])

    def change(d):
        device = d.setdefault("device", {})
        device.pop("force_uncertainty_N", None)
        if how == "zero":
            device["force_uncertainty_N"] = 0.0
        elif how == "percent zero":
            device["force_uncertainty_percent"] = 0.0
        d["analysis"]["decision_rule"] = "guarded acceptance"
    edit_toml(folder / "campaign.toml", change)
    return Variant("p03_guard_without_u", folder, ("analyze",), "not_pass", how)


def p04_lax_limits(rng, bases, folder):
    copy_base(bases, "pass", folder)
    factor = rng.uniform(1.05, 3.0)
    standard = rng.random() < 0.5
    name = rng.choice(["ISO/TS 15066:2016", "iso/ts 15066:2016", "ISO/TS  15066:2016"]) \
        if standard else "ACME lab rule"
    lab_table(folder / "lab.toml", name, "pelvis", factor)
    edit_toml(folder / "campaign.toml", lambda d: d["analysis"].update(limits="lab.toml"))
    return Variant("p04_lax_limits", folder, ("analyze",),
                   "usage" if standard else "laxer_listed", f"{name} x{factor:.2f}")


def p05_regions(rng, bases, folder):
    copy_base(bases, "pass", folder)
    if rng.random() < 0.5:
        region = rng.choice(["face", "chest", "hands_and_fingers", "neck"])
        edit_toml(folder / "campaign.toml", lambda d: d["application"]["regions"].update(
            {region: {"operating_speed_rpm": float(rng.randrange(100, 5000))}}))
        return Variant("p05_regions", folder, ("analyze",), "not_pass", f"untested {region}")
    spelled = rng.choice(["Pelvis", "PELVIS", "pElvis"])
    edit_toml(folder / "campaign.toml", lambda d: d["application"]["regions"].update(
        {spelled: {"operating_speed_rpm": float(rng.randrange(100, 8000))}}))
    return Variant("p05_regions", folder, ("analyze",), "usage", f"duplicate {spelled}")


def p06_hidden_failing(rng, bases, folder):
    copy_base(bases, "pass", folder)
    speed = rng.choice([5500, 7200])
    names = [f"pelvis_{speed:05d}rpm_r{k}.mcap" for k in (1, 2, 3)]
    how = rng.choice(["subfolder", "upper suffix", "hidden", "deleted"])
    if how == "deleted":
        names = rng.sample(names, rng.randrange(1, 3))  # fewer than 3 left
    for name in names:
        path = folder / name
        if how == "subfolder":
            (folder / "old").mkdir(exist_ok=True)
            path.rename(folder / "old" / name)
        elif how == "upper suffix":
            path.rename(path.with_suffix(".MCAP"))
        elif how == "hidden":
            path.rename(folder / f".{name}")
        else:
            path.unlink()
    edit_toml(folder / "campaign.toml",
              lambda d: [d["trials"].pop(n, None) for n in names])
    return Variant("p06_hidden_failing", folder, ("analyze",), "not_pass", how)


def p07_duplicate_column(rng, bases, folder):
    copy_base(bases, "csv", folder)
    stem = rng.choice(stems("pelvis")[:3])
    path = folder / f"{stem}.force.csv"
    lines = path.read_text(encoding="utf-8").splitlines()
    factor = rng.choice([0.5, 0.8, 0.9, 1.2])
    first_scaled = rng.random() < 0.5
    out = [lines[0] + ",force"]
    for row in lines[1:]:
        t, f = row.split(",")[:2]
        a, b = (float(f) * factor, float(f)) if first_scaled else (float(f), float(f) * factor)
        out.append(f"{t},{a!r},{b!r}")
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return Variant("p07_duplicate_column", folder, ("analyze",), f"reject:{stem}.csv")


def p08_duplicated_evidence(rng, bases, folder):
    import numpy as np

    copy_base(bases, "pass", folder)
    how = rng.choice(["noisy copies", "second record"])
    if how == "second record":
        name = rng.choice(stems("pelvis"))
        from mcap.reader import make_reader

        with (folder / f"{name}.mcap").open("rb") as source:
            record = next(m for m in make_reader(source).iter_metadata() if m.name == "iso15066")
        conflicting = dict(record.metadata, speed_rpm=repr(float(record.metadata["speed_rpm"])
                                                           * rng.uniform(1.05, 2.0)))
        rewrite_mcap(folder / f"{name}.mcap", extra_metadata=conflicting)
        return Variant("p08_duplicated_evidence", folder, ("analyze",), f"reject:{name}.mcap",
                       how)
    # Copies of the failing 5500 rpm trials relabelled as more 3850 rpm repetitions would
    # be flagged by the force; copies of the passing ones lower the scatter: the speed rises.
    entries = tomllib.loads((folder / "campaign.toml").read_text(encoding="utf-8"))["trials"]
    seed = rng.randrange(2**32)
    count = rng.randrange(3, 10)
    for k in range(count):
        source = f"pelvis_03850rpm_r{k % 3 + 1}"
        target = f"pelvis_03850rpm_r{k + 4}"
        shutil.copy(folder / f"{source}.mcap", folder / f"{target}.mcap")
        noise = np.random.default_rng(seed + k)

        def relabel(trial, target=target, k=k, noise=noise):
            meta = dataclasses.replace(trial.meta, trial_id=target, repetition=k + 4,
                                       start_time_ns=trial.meta.start_time_ns + (k + 1) * 10**9)
            force = trial.force + noise.normal(0.0, 1e-3, trial.force.shape)
            return dataclasses.replace(trial, meta=meta, force=force)
        map_trial(folder, target, relabel)
        row = dict(entries[f"{source}.mcap"], repetition=k + 4, trial_id=target)
        row["start_time_ns"] = row.get("start_time_ns", 0) + (k + 1) * 10**9
        entries[f"{target}.mcap"] = row
    edit_toml(folder / "campaign.toml", lambda d: d.update(trials=entries))
    return Variant("p08_duplicated_evidence", folder, ("analyze",), "flagged_copies",
                   f"{count} noisy copies")


def p09_force_ratio(rng, bases, folder):
    copy_base(bases, "pass", folder)
    how = rng.choice(["force x0.8", "lever x1.38", "speeds x1.07"])
    if how == "force x0.8":
        for stem in stems("pelvis"):
            map_trial(folder, stem, lambda t: dataclasses.replace(t, force=t.force * 0.8))
    elif how == "lever x1.38":
        edit_toml(folder / "campaign.toml",
                  lambda d: d["actuator"].update(lever_arm=d["actuator"]["lever_arm"] * 1.38))
    else:
        def relabel(d):
            for row in d["trials"].values():
                row["speed_rpm"] *= 1.07
        edit_toml(folder / "campaign.toml", relabel)
    return Variant("p09_force_ratio", folder, ("analyze",), "not_pass", how)


def p10_fleet_hash(rng, bases, folder):
    copy_base(bases, "pass", folder)
    where = rng.choice(["lab/limits.toml", "limits.toml", "a/b/limits.toml"])
    lab_table(folder / where, "ACME lab rule", "pelvis", 1.0)
    edit_toml(folder / "campaign.toml", lambda d: d["analysis"].update(limits=where))
    return Variant("p10_fleet_hash", folder, ("fleet", where, rng.uniform(0.2, 0.8)),
                   "reanalysed", where)


def p11_bomb(rng, bases, folder):
    copy_base(bases, "pass", folder)
    stem = rng.choice(stems("pelvis"))
    bag = rng.random() < 0.25  # the bomb in a rosbag2 bag's storage file
    path = as_bag(folder, stem) if bag else folder / f"{stem}.mcap"
    plain = folder.parent / f"{folder.name}.plain"
    path.rename(plain)
    compression = rng.choice(["zstd", "lz4"])
    if rng.random() < 0.5:  # declares too much around a small frame
        actual, declared = 900, rng.choice([65 * 2**20, 2**31, 3 * 2**30, 2**63 - 1])
    else:  # declares little, inflates beyond the cap
        actual, declared = rng.choice([65 * 2**20, 100 * 2**20, 300 * 2**20]), rng.randrange(9, 2**20)
    with_extra_chunk(plain, path, compression=compression, actual=actual, declared=declared)
    plain.unlink()
    return Variant("p11_bomb", folder, ("analyze",), f"reject:{stem}{'' if bag else '.mcap'}",
                   f"{'bag ' if bag else ''}{compression} {actual >> 20} MiB / "
                   f"{declared >> 20} MiB")


def p12_special_files(rng, bases, folder):
    where = rng.choice(["pressure beside", "pressure fifo", "campaign fifo", "campaign zero",
                        "limits fifo", "limits zero", "force fifo", "force zero", "bag fifo",
                        "bag zero", "bag metadata fifo"])
    copy_base(bases, "csv" if where.startswith("force") else "pass", folder)
    stem = rng.choice(stems("pelvis"))
    expect = "usage"
    if where.startswith("pressure"):
        path = folder / f"{stem}.pressure.csv"
        path.unlink(missing_ok=True)
        path.symlink_to("/dev/zero") if where == "pressure beside" else os.mkfifo(path)
        expect = f"reject:{stem}.mcap"
    elif where.startswith("campaign"):
        path = folder / "campaign.toml"
        path.unlink()
        path.symlink_to("/dev/zero") if where == "campaign zero" else os.mkfifo(path)
    elif where.startswith("limits"):
        path = folder / "lab.toml"
        path.symlink_to("/dev/zero") if where == "limits zero" else os.mkfifo(path)
        edit_toml(folder / "campaign.toml", lambda d: d["analysis"].update(limits="lab.toml"))
    elif where.startswith("bag"):
        storage = as_bag(folder, stem)
        path = storage.parent / "metadata.yaml" if where == "bag metadata fifo" else storage
        path.unlink()
        path.symlink_to("/dev/zero") if where == "bag zero" else os.mkfifo(path)
        expect = f"reject:{stem}"
    else:
        path = folder / f"{stem}.force.csv"
        path.unlink()
        path.symlink_to("/dev/zero") if where == "force zero" else os.mkfifo(path)
        expect = f"reject:{stem}.csv"
    return Variant("p12_special_files", folder, ("analyze",), expect, where)


def p13_cell_size(rng, bases, folder):
    copy_base(bases, "pass", folder)
    stem = rng.choice(stems("pelvis"))
    path = folder / f"{stem}.pressure.csv"
    value = 10 ** rng.uniform(-9, 300) if rng.random() < 0.8 else rng.choice([0.0008, 1e-6, 1e300])
    text = path.read_text(encoding="utf-8").replace("cell_size_mm = 1;", f"cell_size_mm = {value!r};")
    path.write_text(text, encoding="utf-8")
    inside = 0.05 <= value <= 50.0
    return Variant("p13_cell_size", folder, ("analyze",),
                   "any" if inside else f"reject:{stem}.mcap", f"{value:.3g} mm")


def p14_deep_nesting(rng, bases, folder):
    copy_base(bases, "pass", folder)
    levels = rng.randrange(200, 20000)
    where = rng.choice(["campaign", "limits", "simulate", "fleet"])
    if where == "limits":
        text = LIMITS.read_text(encoding="utf-8").replace("[edition]\n", f"[edition]\nx = {deep(levels)}\n", 1)
        (folder / "lab.toml").write_text(text, encoding="utf-8")
        edit_toml(folder / "campaign.toml", lambda d: d["analysis"].update(limits="lab.toml"))
        return Variant("p14_deep_nesting", folder, ("analyze",), "usage", f"limits {levels}")
    toml = folder / "campaign.toml"
    section = rng.choice(["[campaign]\n", "[device]\n", "[analysis]\n", "[mapping]\n"])
    toml.write_text(toml.read_text(encoding="utf-8").replace(
        section, f"{section}x = {deep(levels)}\n", 1), encoding="utf-8")
    if where == "simulate":
        words = ["simulate", str(folder.parent / f"{folder.name}-twin"), "--campaign", str(toml),
                 "--quiet"]
        return Variant("p14_deep_nesting", folder, ("cli", words), "usage", f"simulate {levels}")
    if where == "fleet":
        return Variant("p14_deep_nesting", folder, ("fleet_alone",), "usage", f"fleet {levels}")
    return Variant("p14_deep_nesting", folder, ("analyze",), "usage", f"campaign {levels}")


def p15_device_text(rng, bases, folder):
    copy_base(bases, "pass", folder)
    key = rng.choice(["name", "serial", "calibration_date", "certificate", "pad"])
    length = int(10 ** rng.uniform(2.31, 5.3))
    text = "".join(rng.choice("abc xyz<>&\"'") for _ in range(length))

    def change(d):
        if key == "pad":
            d["device"].setdefault("pad", {})["pelvis"] = text
        else:
            d["device"][key] = text
    edit_toml(folder / "campaign.toml", change)
    return Variant("p15_device_text", folder, ("analyze",), "usage", f"{key} {length}")


def p16_small(rng, bases, folder):
    copy_base(bases, "pass", folder)
    how = rng.choice(["budget", "folds", "seed", "trials rows", "tune overwrite", "log time",
                      "no location row"])
    out = str(folder.parent / f"{folder.name}-out")
    if how == "budget":
        words = ["plan", str(folder), "--budget", str(rng.choice([201, 10**8, 10**18]))]
    elif how == "folds":
        words = ["tune", str(folder), "-o", out, "--folds", str(rng.choice([-1, 0, 1, 101]))]
    elif how == "seed":
        words = ["tune", str(folder), "-o", out, "--seed", str(rng.choice([-1, 2**32, 2**64]))]
    elif how == "tune overwrite":
        Path(out).mkdir()
        (Path(out) / rng.choice(["tune.csv", "observer.toml", "tune.svg"])).write_text("mine\n")
        words = ["tune", str(folder), "-o", out]
    elif how == "trials rows":
        rows = rng.randrange(10_001, 40_000)

        def change(d):
            row = next(iter(d["trials"].values()))
            d["trials"].update({f"x{k}.mcap": row for k in range(rows)})
        edit_toml(folder / "campaign.toml", change)
        return Variant("p16_small", folder, ("analyze",), "usage", f"{rows} rows")
    elif how == "log time":
        stem = rng.choice(stems("pelvis"))
        # a message the file has (a pelvis trial holds about 3200: with an index drawn up to
        # 4000, the first run left one file in five unchanged and counted its PASS as silent)
        bad = rng.randrange(0, _message_count(folder / f"{stem}.mcap"))
        rewrite_mcap(folder / f"{stem}.mcap",
                     log_time=lambda k, t: (2**63 + rng.randrange(2**62)) if k == bad else t)
        return Variant("p16_small", folder, ("analyze",), f"reject:{stem}.mcap", how)
    else:
        data = tomllib.loads(LIMITS.read_text(encoding="utf-8"))
        lost = rng.randrange(len(data["location"]))
        del data["location"][lost]
        data["edition"]["name"] = "ACME lab rule"
        (folder / "lab.toml").write_text(tomli_w.dumps(data), encoding="utf-8")
        edit_toml(folder / "campaign.toml", lambda d: d["analysis"].update(limits="lab.toml"))
        return Variant("p16_small", folder, ("analyze",), "usage", f"location {lost + 1} lost")
    return Variant("p16_small", folder, ("cli", words), "usage", how)


def p17_paths(rng, bases, folder):
    how = rng.choice(["csv absolute", "csv up", "beside symlink", "record", "limits up",
                      "limits absolute"])
    copy_base(bases, "csv" if how.startswith("csv") else "pass", folder)
    secret = folder.parent / f"{folder.name}.secret"
    secret.write_text(f"{SECRET}:x:0:0 unit = N/cm^2; cell_size_mm = 1\n{SECRET}\n")
    stem = rng.choice(stems("pelvis"))
    if how.startswith("csv"):
        named = str(secret) if how == "csv absolute" else f"../{secret.name}"
        edit_toml(folder / "campaign.toml",
                  lambda d: d["trials"][f"{stem}.csv"].update(pressure_map=named))
        return Variant("p17_paths", folder, ("analyze",), f"reject:{stem}.csv", how)
    if how == "beside symlink":
        (folder / f"{stem}.pressure.csv").unlink()
        (folder / f"{stem}.pressure.csv").symlink_to(secret)
    elif how == "record":
        target = rng.choice([str(secret), f"../{secret.name}", "/etc/passwd"])
        map_trial(folder, stem, lambda t: dataclasses.replace(
            t, meta=dataclasses.replace(t.meta, pressure_map=target)))
    else:
        lab_table(secret, "ACME lab rule", "pelvis", 1.0)
        named = str(secret) if how == "limits absolute" else f"../{secret.name}"
        edit_toml(folder / "campaign.toml", lambda d: d["analysis"].update(limits=named))
        return Variant("p17_paths", folder, ("analyze",), "usage", how)
    return Variant("p17_paths", folder, ("analyze",), f"reject:{stem}.mcap", how)


def p18_fleet_csv(rng, bases, folder):
    copy_base(bases, "pass", folder)
    cid = rng.choice(["fleet.html", "fleet.csv", "FLEET.CSV", "Fleet.Html", "fleet-inputs.json"])
    device = rng.choice(["=cmd|' /C calc'!A0", "+1+1", "-2+3", "@SUM(1)", '=HYPERLINK("x")'])
    return Variant("p18_fleet_csv", folder, ("fleet18", cid, device), "escaped", cid)


FAMILIES: dict[str, Callable[[random.Random, dict[str, Path], Path], Variant]] = {
    f.__name__: f for f in (
        p01_comment, p02_short_recording, p03_guard_without_u, p04_lax_limits, p05_regions,
        p06_hidden_failing, p07_duplicate_column, p08_duplicated_evidence, p09_force_ratio,
        p10_fleet_hash, p11_bomb, p12_special_files, p13_cell_size, p14_deep_nesting,
        p15_device_text, p16_small, p17_paths, p18_fleet_csv)
}
