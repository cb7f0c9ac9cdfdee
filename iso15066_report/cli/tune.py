"""The ``tune`` sub-command: print and write what :func:`iso15066_report.assessment.tune.tune.tune_campaign`
found (a table, a figure, an ``[observer]`` snippet). Never edits the campaign's files."""

from __future__ import annotations

import argparse
import csv
import io
from pathlib import Path

from ..arguments import bounded_int, positive_float
from ..errors import ReportError
from ..core.observers.estimators import ObserverParams
from ..assessment.tune.tune_scoring import Figures
from ..assessment.tune.tune import TuneResult, observer_toml, tune_campaign
from ..assessment.tune.tune_search import TuneGrid
from ..assessment.tune.tune_decision import (BETTER, LEVANT_WORSE, NOT_BETTER, NU_WORSE,
                                             WITHIN_SPREAD, Decision)

#: Files ``tune`` writes into its output folder (nothing else is touched).
OUTPUT_FILES = ("tune.csv", "tune.svg", "observer.toml")


def _hosm_gains(p: ObserverParams) -> str:
    return (f"N={p.hosm_gain:g} alpha={p.hosm_alpha1:.3g},{p.hosm_alpha2:.3g},"
            f"{p.hosm_alpha3:.3g} l1={p.luenberger_l1:g} l2={p.luenberger_l2:g}")


def _pct(value: float | None) -> str:
    return "-" if value is None else f"{100 * value:.1f} %"


def _ms(value: float | None) -> str:
    return "-" if value is None else f"{1000 * value:.1f} ms"


def _nm(value: float | None) -> str:
    return "-" if value is None else f"{value:.2f} N m"


def table_rows(result: TuneResult) -> list[list[str]]:
    """Rows of the printed table: observer, what, gains, mean |nu|, lag, chattering, Levant."""
    fold_gains = sorted({f.hosm.hosm_gain for f in result.folds})
    fold_cutoffs = sorted({f.cutoff for f in result.folds})

    def row(observer: str, what: str, gains: str, f: Figures, levant: bool) -> list[str]:
        return [observer, what, gains, _pct(f.mean_abs_nu), _ms(f.mean_abs_lag), _nm(f.chatter),
                f"{f.levant_violations} of {f.n_impacts}" if levant else "n/a"]

    span = (lambda v: f"{v[0]:g}" if len(v) == 1 else f"{v[0]:g} to {v[-1]:g}")
    return [
        row("HOSM", "configured (held out)", _hosm_gains(result.configured),
            result.configured_hosm, True),
        row("HOSM", "tuned per fold (held out)", f"N={span(fold_gains)}",
            result.held_out_hosm, True),
        row("HOSM", "tuned on all trials (in-sample)", _hosm_gains(result.tuned),
            result.tuned_hosm, True),
        row("Simple", "configured (held out)", f"f_c={result.configured.lowpass_cutoff:g} Hz",
            result.configured_simple, False),
        row("Simple", "tuned per fold (held out)", f"f_c={span(fold_cutoffs)} Hz",
            result.held_out_simple, False),
        row("Simple", "tuned on all trials (in-sample)", f"f_c={result.tuned.lowpass_cutoff:g} Hz",
            result.tuned_simple, False),
    ]


HEADER = ["observer", "gains", "values", "mean |nu|", "mean |lag|", "chattering",
          "Levant violations"]


def _text_table(rows: list[list[str]]) -> str:
    widths = [max(len(r[i]) for r in [HEADER, *rows]) for i in range(len(HEADER))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(HEADER, widths)).rstrip(),
             "  ".join("-" * w for w in widths)]
    lines += ["  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
    return "\n".join(lines)


def tune_csv(result: TuneResult) -> str:
    """The table plus one row per fold, as CSV."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["observer", "gains", "values", "mean_abs_nu", "mean_abs_lag_s",
                     "chattering_Nm", "levant_violations", "impacts"])
    summary = [("HOSM", "configured", result.configured, result.configured_hosm),
               ("HOSM", "held_out", None, result.held_out_hosm),
               ("HOSM", "tuned", result.tuned, result.tuned_hosm),
               ("simple", "configured", result.configured, result.configured_simple),
               ("simple", "held_out", None, result.held_out_simple),
               ("simple", "tuned", result.tuned, result.tuned_simple)]
    for observer, what, params, f in summary:
        values = "" if params is None else (_hosm_gains(params) if observer == "HOSM"
                                            else f"f_c={params.lowpass_cutoff:g} Hz")
        writer.writerow([observer, what, values, f.mean_abs_nu, f.mean_abs_lag, f.chatter,
                         f.levant_violations, f.n_impacts])
    for fold in result.folds:
        for observer, f in (("HOSM", fold.hosm_figures), ("simple", fold.simple_figures)):
            values = (_hosm_gains(fold.hosm) if observer == "HOSM"
                      else f"f_c={fold.cutoff:g} Hz")
            writer.writerow([observer, f"fold_{fold.index + 1}", values, f.mean_abs_nu,
                             f.mean_abs_lag, f.chatter, f.levant_violations, f.n_impacts])
    return buffer.getvalue()


def tune_svg(result: TuneResult) -> str:
    """Held-out error against N (HOSM) and against f_c (simple DOB)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams["svg.hashsalt"] = "iso15066-tune"
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    gains = [g for g, v in zip(result.curve_gains, result.curve_hosm) if v is not None]
    values = [100 * v for v in result.curve_hosm if v is not None]
    left.plot(gains, values, "o-", color="tab:blue", label="HOSM, held out (alpha, l tuned)")
    if result.chatter_max_gain is not None:
        left.axvspan(result.chatter_max_gain * 1.0001, max(result.curve_gains) * 1.5,
                     color="0.85", label="chattering limit exceeded")
    if result.levant_bound > 0:
        left.axvline(result.levant_bound, color="tab:red", ls="--",
                     label=f"Levant bound of reachable impacts ({result.levant_bound:.0f})")
    left.axvline(result.configured.hosm_gain, color="0.3", ls=":", label="configured N")
    if result.held_out_simple.mean_abs_nu is not None:
        left.axhline(100 * result.held_out_simple.mean_abs_nu, color="tab:orange",
                     label="simple DOB, held out (f_c tuned)")
    left.set_xscale("log")
    left.set_xlabel("HOSM gain N [rad/s^3]")
    left.set_ylabel("held-out mean |nu| [%]")
    left.grid(True, which="both", alpha=0.3)
    left.legend(fontsize=7)
    cutoffs = [c for c, v in zip(result.curve_cutoffs, result.curve_simple) if v is not None]
    errors = [100 * v for v in result.curve_simple if v is not None]
    right.plot(cutoffs, errors, "s-", color="tab:orange", label="simple DOB, all impacts")
    right.axvline(result.configured.lowpass_cutoff, color="0.3", ls=":", label="configured f_c")
    right.axvline(result.tuned.lowpass_cutoff, color="tab:green", ls="--",
                  label="tuned f_c (all trials)")
    right.set_xscale("log")
    right.set_xlabel("low-pass cutoff f_c [Hz]")
    right.set_ylabel("mean |nu| [%]")
    right.grid(True, which="both", alpha=0.3)
    right.legend(fontsize=7)
    fig.suptitle("Observer tuning: error against the gain")
    fig.tight_layout()
    buffer = io.StringIO()
    fig.savefig(buffer, format="svg", metadata={"Date": None})
    plt.close(fig)
    return buffer.getvalue()


def decision_line(observer: str, decision: Decision, configured: Figures,
                  held_out: Figures) -> str:
    """What tune recommends for one observer, and why, in one line."""
    figures = (f"held out, mean |nu| {_pct(held_out.mean_abs_nu)} tuned against "
               f"{_pct(configured.mean_abs_nu)} configured")
    if decision.improvement is not None:
        spread = ("a single fold" if decision.spread is None
                  else f"{100 * decision.spread:.1f} points")
        figures += (f"; objective {100 * decision.improvement:+.1f} points better tuned, "
                    f"fold-to-fold spread {spread}")
    why = {
        BETTER: "use the tuned gains",
        NOT_BETTER: "keep the configured gains: the tuned ones are not better held out",
        WITHIN_SPREAD: "keep the configured gains: the gain held out is within the "
                       "fold-to-fold spread",
        NU_WORSE: "keep the configured gains: the tuned ones miss the peak by more held out",
        LEVANT_WORSE: "keep the configured gains: the tuned ones violate Levant's bound on "
                      f"more held-out impacts ({held_out.levant_violations} against "
                      f"{configured.levant_violations})",
    }[decision.reason]
    return f"{observer}: {why} ({figures})"


def decision_lines(result: TuneResult) -> list[str]:
    return [decision_line("HOSM", result.hosm_decision, result.configured_hosm,
                          result.held_out_hosm),
            decision_line("simple DOB", result.simple_decision, result.configured_simple,
                          result.held_out_simple)]


def snippet(result: TuneResult) -> str:
    held = result.held_out_hosm
    changed = result.hosm_decision.recommend or result.simple_decision.recommend
    head = ("iso15066-report tune: the recommended gains (tuned where they beat the configured "
            "ones held out by more than the fold-to-fold spread, configured elsewhere); "
            if changed else "iso15066-report tune: keep the configured gains (the tuned ones "
            "are not better held out by more than the fold-to-fold spread); ")
    return observer_toml(result.recommended, from_tune=changed, comment=(
        head + f"held-out estimate ({len(result.folds)}-fold by trial) of the tuned gains: "
        f"HOSM mean |nu| {_pct(held.mean_abs_nu)}, simple DOB "
        f"{_pct(result.held_out_simple.mean_abs_nu)}.\n"
        + "\n".join(decision_lines(result)) + "\n"
        + ("Paste into campaign.toml in place of its [observer] section (tune never edits it)."
           if changed else "Nothing to paste: campaign.toml's [observer] stays as it is.")))


def edge_notes(result: TuneResult, grid: TuneGrid) -> list[str]:
    """A recommended value at the end of its search range: the optimum may lie beyond it."""
    rec = result.tuned
    notes = []
    lo, hi = grid.cutoff_bounds
    if rec.lowpass_cutoff >= 0.98 * hi or rec.lowpass_cutoff <= 1.02 * lo:
        notes.append(f"the simple DOB's f_c ({rec.lowpass_cutoff:g} Hz) lies at the end of the "
                     f"search interval ({lo:g} to {hi:g} Hz)")
    for name, value, values in (("alpha scaling", rec.hosm_alpha1 / 1.1, grid.alpha_scales),
                                ("l1 = l2", rec.luenberger_l1, grid.luenberger)):
        if len(values) > 1 and (abs(value - min(values)) < 1e-9 or abs(value - max(values)) < 1e-9):
            notes.append(f"the HOSM's {name} ({value:g}) lies at the end of its grid "
                         f"({min(values):g} to {max(values):g})")
    return notes


def run_tune(args: argparse.Namespace) -> int:
    """``iso15066-report tune LOGDIR``: search, print the held-out figures, write the files."""
    out = Path(args.output)
    if out.resolve() == Path(args.logdir).resolve():
        raise ReportError(f"{out}: the output folder must not be the campaign folder")
    present = [name for name in OUTPUT_FILES if (out / name).exists()]
    if present and not getattr(args, "force", False):
        raise ReportError(f"{out}: already holds {', '.join(present)} (a previous tuning); "
                          "give --force to replace them, or another -o folder")
    result = tune_campaign(args.logdir, folds=args.folds, seed=args.seed,
                           chatter_limit=args.chatter_limit)
    for reason in result.rejected:
        print(f"rejected: {reason}")
    print(f"tune: {len(result.trials)} trials, {len(result.folds)}-fold split by trial, "
          f"objective mean |nu| + |lag| / half-width on transient impacts")
    print(_text_table(table_rows(result)))
    print("")
    for fold in result.folds:
        print(f"fold {fold.index + 1}: held out {len(fold.held_out)} trials, "
              f"{_hosm_gains(fold.hosm)}, f_c={fold.cutoff:g} Hz: HOSM "
              f"{_pct(fold.hosm_figures.mean_abs_nu)}, simple "
              f"{_pct(fold.simple_figures.mean_abs_nu)}")
    reach = (f"chattering limit ({100 * result.chatter_limit:g} % of the smallest impact "
             f"peak) allows N up to {result.chatter_max_gain:g}"
             if result.chatter_max_gain is not None else "no N meets the chattering limit")
    print(f"Levant: the {reach}; the reachable impacts need N >= {result.levant_bound:.0f}; "
          f"{result.beyond_reach} impacts need more than the chattering limit allows and stay "
          "violated (beyond reach).")
    for line in decision_lines(result):
        print(f"recommendation: {line}")
    for note in edge_notes(result, TuneGrid()):
        print(f"note: {note}")
    print(f"evaluations: {result.runs} observer runs over a whole trial "
          f"({result.campaign_evaluations} campaign evaluations) in {result.seconds:.1f} s "
          f"(reading {result.read_seconds:.1f} s)")
    out.mkdir(parents=True, exist_ok=True)
    text = snippet(result)
    for name, content in zip(OUTPUT_FILES, (tune_csv(result), tune_svg(result), text)):
        (out / name).write_text(content, encoding="utf-8")
    print("")
    print(text, end="")
    print(f"\nwrote {', '.join(str(out / n) for n in OUTPUT_FILES)} "
          "(campaign.toml not changed)")
    return 0


def _fraction(text: str) -> float:
    """A fraction above 0 and at most 1 (argparse type of --chatter-limit)."""
    value = positive_float(text)
    if value > 1.0:
        raise argparse.ArgumentTypeError(f"must be at most 1 (a fraction of the peak), got {text!r}")
    return value


def register(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
    """Add the ``tune`` sub-parser."""
    from ..assessment.tune.tune_scoring import CHATTER_LIMIT
    from ..defaults import FOLDS

    p = sub.add_parser(
        "tune",
        help="tune the observer gains against the measured force (held-out trials)",
        description=("Search the HOSM gains (N, alpha scaling, l1 = l2) on a grid and the simple "
                     "DOB's low-pass cutoff with scipy.optimize, minimising mean |nu| and "
                     "peak-time lag on transient impacts, subject to Levant's bound and a "
                     "chattering limit, judged by k-fold cross-validation by trial. Prints the "
                     "held-out figures and an [observer] snippet; never edits campaign.toml."),
    )
    p.add_argument("logdir", metavar="LOGDIR", help="campaign folder (as for analyze)")
    p.add_argument("-o", "--output", default="tune",
                   help="folder for tune.csv, tune.svg and observer.toml (default: ./tune)")
    p.add_argument("--folds", type=bounded_int(2, 100, "cross-validation needs a fold to "
                                                   "hold out and one to fit on"),
                   default=FOLDS, help=f"folds, 2 to 100 (default {FOLDS})")
    p.add_argument("--seed", type=bounded_int(0, 2**32 - 1, "the split's random generator"),
                   default=0, help="seed of the split, 0 to 2^32 - 1 (default 0)")
    p.add_argument("--force", action="store_true",
                   help="replace tune.csv, tune.svg and observer.toml already in the output "
                        "folder")
    p.add_argument("--chatter-limit", type=_fraction, default=CHATTER_LIMIT,
                   help="chattering RMS at most this fraction of the smallest impact peak "
                        f"(default {CHATTER_LIMIT:g})")
    p.set_defaults(func=run_tune)
