"""The ``calibrate`` sub-command: fit the twin to a campaign
(:func:`iso15066_report.assessment.calibration.calibrate.calibrate_trials`), print the fitted parameters and
the held-out errors, write ``twin.toml`` (the ``[twin]`` block ``simulate --twin`` and ``plan
--twin`` read), ``calibration.csv`` and ``calibration.svg``. Never edits the campaign."""

from __future__ import annotations

import argparse
import csv
import io
from pathlib import Path

from ..defaults import FOLDS
from ..errors import CampaignConfigError, ReportError
from ..report.outputs import OutputDirectoryError

#: Files ``calibrate`` writes into its output folder (nothing else is touched).
OUTPUT_FILES = ("twin.toml", "calibration.csv", "calibration.svg")


def _check_output(out: Path, force: bool) -> None:
    """Refuse a folder holding any of :data:`OUTPUT_FILES` unless ``force`` (like analyze)."""
    if out.exists() and not out.is_dir():
        raise OutputDirectoryError(f"{out}: exists and is not a folder")
    present = [name for name in OUTPUT_FILES if (out / name).exists()]
    if present and not force:
        raise OutputDirectoryError(f"{out}: already holds {', '.join(present)}; pass --force "
                                   "to replace them")


def calibration_csv(result) -> str:  # type: ignore[no-untyped-def]
    """The fitted values, then each held-out trial, then each region's slope."""
    buffer = io.StringIO()
    w = csv.writer(buffer, lineterminator="\n")
    w.writerow(["kind", "name", "value", "low_95", "high_95", "unit"])
    for v in result.values:
        w.writerow(["fitted", v.name, f"{v.value:.6g}", f"{v.low:.6g}", f"{v.high:.6g}", v.unit])
    for name, why in result.fixed:
        w.writerow(["fixed", name, "", "", "", why])
    for h in result.held_out:
        w.writerow(["held_out_peak", h.trial_id, f"{h.predicted_peak:.6g}",
                    f"{h.measured_peak:.6g}", f"{h.error:.6g}", "N"])
    for s in result.slopes:
        w.writerow(["held_out_slope", s.region, f"{s.predicted:.6g}", f"{s.measured:.6g}",
                    f"{s.error:.6g}", "N/rpm"])
    return buffer.getvalue()


def calibration_svg(result) -> str:  # type: ignore[no-untyped-def]
    """Measured against calibrated force for the (up to four) largest first impacts."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams["svg.hashsalt"] = "iso15066-calibrate"
    n = max(1, len(result.traces))
    fig, axes = plt.subplots(1, n, figsize=(3.2 * n, 3.2), squeeze=False)
    for ax, (name, tau, measured, simulated) in zip(axes[0], result.traces):
        ax.plot(1000 * tau, measured, color="0.2", lw=1.2, label="measured")
        ax.plot(1000 * tau, simulated, color="tab:blue", ls="--", lw=1.2, label="calibrated twin")
        ax.set_title(name, fontsize=8)
        ax.set_xlabel("time from onset [ms]")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("force [N]")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    buffer = io.StringIO()
    fig.savefig(buffer, format="svg", metadata={"Date": None})
    plt.close(fig)
    return buffer.getvalue()


def _report_lines(result) -> list[str]:  # type: ignore[no-untyped-def]
    lines = [f"calibrate: {len(result.trials)} trials, {result.folds}-fold split by trial, "
             "first-impact force time series, least squares with a soft-L1 loss"]
    lines.append("fitted (95 % interval: grouped jackknife over the folds):")
    for v in result.values:
        lines.append(f"  {v.name:32s} {v.value:9.4g} {v.unit:5s} [{v.low:.4g}, {v.high:.4g}]")
    if result.offsets:
        changes = [1000 * v for _, v in result.offsets]
        lines.append(f"  clock offsets, per trial: {min(changes):+.1f} to {max(changes):+.1f} ms "
                     "from the reader's alignment (the pad's position follows them; held-out "
                     "predictions use the reader's)")
    lines.append("fixed:")
    lines += [f"  {name}: {why}" for name, why in result.fixed]
    errors = [abs(h.error) for h in result.held_out]
    lines.append(f"held out: first-impact peak error mean {100 * sum(errors) / len(errors):.1f} "
                 f"%, largest {100 * max(errors):.1f} % ({len(errors)} trials)")
    for s in result.slopes:
        lines.append(f"  {s.region}: slope {s.measured:.4f} N/rpm measured, {s.predicted:.4f} "
                     f"predicted held out ({100 * s.error:+.1f} %)")
    if result.skipped:
        lines.append(f"no contact, not used: {', '.join(result.skipped)}")
    lines.append(f"{result.runs} impact simulations in {result.seconds:.1f} s")
    return lines


def run_calibrate(args: argparse.Namespace) -> int:
    """``iso15066-report calibrate LOGDIR``: fit, print, write the three files."""
    from ..assessment.calibration.calibrate import calibrate_trials
    from ..io import CAMPAIGN_FILE, CampaignConfig, load_campaign_config, read_trial
    from ..io.campaign.discover import discover_trial_files
    from ..twin.calibrated import twin_toml

    logdir, out = Path(args.logdir), Path(args.output)
    if not logdir.is_dir():
        raise CampaignConfigError(f"{logdir}: not a folder (expected a campaign folder)")
    if out.resolve() == logdir.resolve():
        raise ReportError(f"{out}: the output folder must not be the campaign folder")
    _check_output(out, args.force)
    toml = logdir / CAMPAIGN_FILE
    config = load_campaign_config(toml) if toml.exists() else CampaignConfig()
    if config.speed_axis == "contact_speed_mm_s":
        raise CampaignConfigError(
            f"{toml}: the [trials] rows give contact speeds (speed_mm_s): calibrate fits the "
            "virtual twin of an actuator rig to its motor signals, and a contact-speed "
            "campaign has no actuator and no motor signals")
    trials = []
    for path in discover_trial_files(logdir):
        try:
            trials.append(read_trial(path, config))
        except ReportError as error:
            print(f"rejected: {error}")
    try:
        result = calibrate_trials(trials, config.observer, folds=args.folds,
                                  fit_reaction=args.fit_reaction,
                                  fit_offsets=args.fit_clock_offsets, source=str(logdir))
    except ValueError as error:
        raise ReportError(f"{logdir}: {error}") from None
    print("\n".join(_report_lines(result)))
    text = twin_toml(result.calibration, comment=(
        f"iso15066-report calibrate {logdir}: the rig's own twin; use it with "
        "iso15066-report simulate --twin FILE or plan --twin FILE"))
    out.mkdir(parents=True, exist_ok=True)
    for name, content in zip(OUTPUT_FILES, (text, calibration_csv(result),
                                            calibration_svg(result))):
        (out / name).write_text(content, encoding="utf-8")
    print("")
    print(text, end="")
    print(f"\nwrote {', '.join(str(out / n) for n in OUTPUT_FILES)} (the campaign not changed)")
    return 0


def register(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
    """Add the ``calibrate`` sub-parser."""
    p = sub.add_parser(
        "calibrate",
        help="fit the virtual twin's pads and rig to a campaign (held-out trials)",
        description=("Fit the twin's pad stiffness and damping per body region and the rig's "
                     "effective inertia (optionally the controller's reaction J_hat/J_d) to the "
                     "measured force of every trial's first impact, with least squares and a "
                     "robust loss, judged by k-fold cross-validation by trial. Writes a [twin] "
                     "block (twin.toml) that simulate --twin and plan --twin read, "
                     "calibration.csv and calibration.svg; never edits the campaign."),
    )
    p.add_argument("logdir", metavar="LOGDIR", help="campaign folder (as for analyze)")
    p.add_argument("-o", "--output", default="calibration",
                   help="folder for twin.toml, calibration.csv, calibration.svg "
                        "(default ./calibration)")
    p.add_argument("--folds", type=int, default=FOLDS,
                   help=f"folds (default {FOLDS}, at most the trials)")
    p.add_argument("--fit-reaction", action="store_true",
                   help="also fit the controller's effective reaction J_hat/J_d (needs trials "
                        "that separate it from the inertia)")
    p.add_argument("--fit-clock-offsets", action="store_true",
                   help="also fit each trial's clock offset (within 40 ms of the reader's "
                        "alignment): where the approach is short, the pad's position (which "
                        "follows the clock) sets the impact speed")
    p.add_argument("--force", action="store_true", help="replace the files of an earlier run")
    p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                   help="show tracebacks on errors")
    p.set_defaults(func=run_calibrate)
