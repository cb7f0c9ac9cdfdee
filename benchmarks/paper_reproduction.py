"""Study: the paper's observer result and rig, re-run on the virtual twin at Table 2.

Run: ``python3 benchmarks/paper_reproduction.py`` (about 30 s on 2 cores); ``--figures DIR``
also writes the study's two figures (docs/paper-reproduction.md shows them).

What it prints, each beside the paper's number (seed Section 5, Table 2, DESIGN.md "Numbers
from the paper"):

1. Figure 7 (Section 5.3): three abdomen impacts, both observers re-run offline exactly as
   ``analyze`` scores them (:func:`iso15066_report.assessment.trials.trial_analysis.analyze_trial`):
   nu of the simple DOB and of the HOSM, their half-widths t_peak, gamma (Eq. 26) on the
   paper's signed amplitude and on 1 - |nu|, Levant's condition N >= max |d tau/dt| / J_hat.
   Both comparisons: as configured (HOSM on the unfiltered signals) and identical filtering
   (both observers fed the same low-passed current and encoder signals).
2. Figure 8 (Section 5.5): the abdomen's first-impact force against motor speed (OLS with
   intercept over 2000..6000 rpm) and where it crosses 220 N (paper: 0.0314 N/rpm, 7000 rpm).
3. Eq. 24 (Section 5.2): the open-loop release period with J_d = J_hat, K_d = 3.2 (3.92 s).
4. Which parameter closes each gap and by how much: the HOSM gain N and the low-pass cut-off
   f_c (offline, on the same impacts), the pad's Hunt-Crossley damping and the controller's
   reaction J_hat / J_d (Eq. 21: the estimated disturbance is fed back with the factor
   J_hat / J_d - 1; re-simulated).

Every deviation from Table 2 is named in the output. Choices the paper leaves open (named
too): Figure 7's speed is not stated (3000 rpm here); the cut-off is not given (the package's
2 Hz); the pad's damping is not given (the twin's 0.5 s/m); both observers are scored on the
same impacts with the HOSM online (the paper ran one experiment per observer).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run from a checkout

from iso15066_report.core.actuator.model import ActuatorParams, ControllerParams  # noqa: E402
from iso15066_report.assessment.observer_scores import observer_metrics as om  # noqa: E402
from iso15066_report.assessment.trials.trial_analysis import analyze_trial  # noqa: E402
from iso15066_report.core.observers.estimators import ObserverParams  # noqa: E402
from iso15066_report.twin.scenario import TwinScenario  # noqa: E402
from iso15066_report.twin.release import simulate_release  # noqa: E402
from iso15066_report.twin.trial import simulate_trial  # noqa: E402

#: The paper's numbers (signed nu: the paper's peaks are underestimates).
PAPER = {"nu_simple": -0.218, "nu_hosm": -0.085, "t_simple": 0.30, "t_hosm": 0.26,
         "gamma": 0.350, "slope": 0.0314, "crossing": 7000.0, "period": 3.92, "N": 50.0,
         "twin_agreement": 0.08}
TABLE_2 = ObserverParams()  # N = 50, alpha 1.1/1.5/2, l1 = l2 = 10; f_c is not in the paper
FIGURE_7_RPM = 3000.0
SWEEP_RPM = (2000.0, 3000.0, 4000.0, 5000.0, 6000.0)
GAINS = (50.0, 100.0, 200.0, 400.0, 800.0)
CUTOFFS = (1.0, 2.0, 3.0, 5.0, 20.0)
LIMIT = 220.0  # [N] abdomen transient limit
ABDOMEN_K = 10_000.0  # [N/m] Table 1 / Table A.3

#: The rig variants re-simulated over the speed sweep: (name, overrides). "Table 2" is the
#: twin as the paper states it; each other changes one thing (the last two combine).
RIGS: tuple[tuple[str, dict], ...] = (
    ("Table 2 (HOSM N = 50 online)", {}),
    ("pad damping 5 s/m (twin: 0.5)", {"pad_damping": 5.0}),
    ("controller reaction J_hat/J_d = 3 (Table 2: 2)", {"reaction": 3.0}),
    ("online HOSM N = 400 (Table 2: 50)", {"online_gain": 400.0}),
    ("online simple DOB, 2 Hz", {"online": "simple"}),
    ("pad stiffness 6 N/mm (Table 1: 10)", {"stiffness": 6_000.0}),
    ("pad 6 N/mm and online N = 400", {"stiffness": 6_000.0, "online_gain": 400.0}),
)


def _trial(args: tuple[float, int, str]):  # one worker job: (speed, repetition, rig name)
    speed, repetition, rig = args
    o = dict(dict(RIGS)[rig])
    scenario = TwinScenario("abdomen", speed, repetition, o.get("online", "hosm"),
                            seed=1000 + repetition, clock_offset=0.0,
                            pad_damping=o.get("pad_damping", 0.5),
                            pad_stiffness=o.get("stiffness", ABDOMEN_K))
    online = dataclasses.replace(TABLE_2, hosm_gain=o.get("online_gain", TABLE_2.hosm_gain))
    return simulate_trial(scenario, ActuatorParams(),
                          ControllerParams(inertia_ratio=o.get("reaction", 2.0)), online)


def _first(trial, observer: ObserverParams):
    impact = analyze_trial(trial, observer).result.impacts[0]
    return impact


def observer_figures(trials, observer: ObserverParams) -> dict[str, float | int | None]:
    """nu, t_peak and gamma of both comparisons over the first impacts, and Levant."""
    impacts = [_first(t, observer) for t in trials]
    out: dict[str, float | int | None] = {}
    for mode, metrics_of in (("conf", lambda i: i.observers),
                             ("ident", lambda i: i.identical_filtering)):
        by = {name: [next(m for m in metrics_of(i) if m.observer == name) for i in impacts]
              for name in ("simple", "hosm")}
        for name, ms in by.items():
            a = om.aggregate(name, ms)
            out[f"{mode}_nu_{name}"] = a.mean_nu
            out[f"{mode}_t_{name}"] = a.mean_half_width
        out[f"{mode}_gamma"] = om.paired_gamma(by["hosm"], by["simple"])[0]
        out[f"{mode}_gamma_abs"] = om.paired_gamma(by["hosm"], by["simple"], absolute=True)[0]
    required = [i.levant.required_gain for i in impacts if i.levant is not None]
    out["levant_needed"] = max(required)
    out["levant_violated"] = sum(r > observer.hosm_gain for r in required)
    out["levant_n"] = len(required)
    out["measured_half_width"] = float(np.mean([
        om.impact_basis(t.t, t.force_on_control_clock * t.actuator.lever_arm,
                        _control_impact(t)).measured_half_width or np.nan for t in trials]))
    return out


def _control_impact(trial):
    from iso15066_report.assessment.impacts.metrics import segment_impacts

    torque = trial.force_on_control_clock * trial.actuator.lever_arm
    return segment_impacts(trial.t, torque, noise_std=0.5 * trial.actuator.lever_arm)[0]


def slope_and_crossing(trials) -> tuple[float, float, float]:
    """OLS of the first-impact peak [N] on speed [rpm] with intercept: slope, intercept and
    the speed where the line reaches 220 N."""
    speeds = np.array([t.meta.speed_rpm for t in trials])
    peaks = np.array([_first(t, TABLE_2).peak_force for t in trials])
    slope, intercept = np.polyfit(speeds, peaks, 1)
    return float(slope), float(intercept), float((LIMIT - intercept) / slope)


def _pct(x: float | None) -> str:
    return "-" if x is None else f"{100 * x:+.1f} %"


def _ms(x: float | None) -> str:
    return "-" if x is None else f"{1000 * x:.0f} ms"


def _row(name: str, paper: str, twin: str, closest: str, note: str = "") -> str:
    cells = (c.replace("|", "\\|") for c in (name, paper, twin, closest, note))  # Markdown
    return "| " + " | ".join(cells) + " |"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--figures", type=Path, default=None, metavar="DIR",
                        help="write paper-reproduction-observers.svg and -force.svg here")
    parser.add_argument("--jobs", type=int, default=2, help="simulation processes (default 2)")
    args = parser.parse_args(argv)
    started = time.perf_counter()

    table = RIGS[0][0]
    fig7 = [(FIGURE_7_RPM, r, table) for r in (1, 2, 3)]
    closest = RIGS[-1][0]
    fig7_closest = [(FIGURE_7_RPM, r, closest) for r in (1, 2, 3)]
    jobs = (fig7[1:] + fig7_closest[1:]
            + [(s, 1, rig) for rig, _ in RIGS for s in SWEEP_RPM])
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        trials = dict(zip(jobs, pool.map(_trial, jobs, chunksize=2)))

    base = [trials[j] for j in fig7]
    table2 = observer_figures(base, TABLE_2)
    near = observer_figures([trials[j] for j in fig7_closest], TABLE_2)
    sample = observer_figures(base, dataclasses.replace(TABLE_2, hosm_gain=400.0))
    by_gain = {n: observer_figures(base, dataclasses.replace(TABLE_2, hosm_gain=n))
               for n in GAINS}
    by_cutoff = {f: observer_figures(base, dataclasses.replace(TABLE_2, lowpass_cutoff=f))
                 for f in CUTOFFS}
    rig_fit = {rig: slope_and_crossing([trials[(s, 1, rig)] for s in SWEEP_RPM])
               for rig, _ in RIGS}
    width = {rig: observer_figures([trials[(FIGURE_7_RPM, 1, rig)]], TABLE_2)
             for rig, _ in RIGS}
    period = simulate_release().period()

    _print_summary(table2, near, rig_fit, period, table, closest)
    _print_gaps(by_gain, by_cutoff, rig_fit, width, sample)
    if args.figures is not None:
        _figures(args.figures, by_gain, by_cutoff, rig_fit, trials)
    print(f"\n{len(jobs)} twin trials, {time.perf_counter() - started:.1f} s")
    return 0


def _print_summary(table2, near, rig_fit, period: float, table: str, closest: str) -> None:
    """The side-by-side table: the paper, the twin at Table 2, the closest rig."""
    slope, intercept, crossing = rig_fit[table]
    print("# The paper at Table 2 on the twin (abdomen, K = 10 N/mm, HOSM online)\n")
    print("Deviations from Table 2 and choices the paper leaves open: Figure 7's speed is not "
          f"stated ({FIGURE_7_RPM:g} rpm here); f_c is not in the paper (the package's "
          f"{TABLE_2.lowpass_cutoff:g} Hz); pad damping not given (twin 0.5 s/m); both observers "
          "scored on the same three impacts.\n")
    print(f"| quantity | paper | twin at Table 2 | twin, {closest} (observers offline at "
          "Table 2) | note |")
    print("|---|---|---|---|---|")
    c, i = "conf", "ident"

    def both(key: str, show=_pct) -> tuple[str, str]:
        return show(table2[key]), show(near[key])

    print(_row("nu simple DOB", _pct(PAPER["nu_simple"]), *both(f"{c}_nu_simple"),
               "the same in both comparisons"))
    print(_row("nu HOSM, as configured", _pct(PAPER["nu_hosm"]), *both(f"{c}_nu_hosm"),
               "unfiltered current and angle"))
    print(_row("nu HOSM, identical filtering", _pct(PAPER["nu_hosm"]), *both(f"{i}_nu_hosm"),
               "the simple DOB's low-passed inputs"))
    print(_row("t_peak simple DOB", _ms(PAPER["t_simple"]), *both(f"{c}_t_simple", _ms)))
    print(_row("t_peak HOSM, as configured", _ms(PAPER["t_hosm"]), *both(f"{c}_t_hosm", _ms)))
    print(_row("t_peak HOSM, identical filtering", _ms(PAPER["t_hosm"]),
               *both(f"{i}_t_hosm", _ms)))
    print(_row("measured force's half-width", "not given", *both("measured_half_width", _ms)))
    print(_row("gamma signed (1 + nu), as configured", _pct(PAPER["gamma"]),
               *both(f"{c}_gamma"), "rewards overestimation"))
    print(_row("gamma on 1 - |nu|, as configured", _pct(PAPER["gamma"]),
               *both(f"{c}_gamma_abs"), "equal forms for underestimates (the paper's)"))
    print(_row("gamma signed, identical filtering", _pct(PAPER["gamma"]), *both(f"{i}_gamma")))
    print(_row("gamma on 1 - |nu|, identical filtering", _pct(PAPER["gamma"]),
               *both(f"{i}_gamma_abs")))
    print(_row("Levant's condition, N = 50", "assumed to hold",
               f"violated on {table2['levant_violated']} of {table2['levant_n']}",
               f"violated on {near['levant_violated']} of {near['levant_n']}",
               f"N needed {table2['levant_needed']:.0f} / {near['levant_needed']:.0f}"))
    print(_row("abdomen slope", f"{PAPER['slope']:.4f} N/rpm", f"{slope:.4f} N/rpm",
               f"{rig_fit[closest][0]:.4f} N/rpm",
               f"OLS with intercept over {SWEEP_RPM[0]:g}..{SWEEP_RPM[-1]:g} rpm"))
    print(_row("220 N crossing", f"{PAPER['crossing']:.0f} rpm", f"{crossing:.0f} rpm",
               f"{rig_fit[closest][2]:.0f} rpm"))
    print(_row("Eq. 24 open-loop period (J_d = J_hat, K_d = 3.2)", "3.92 s (measured 4.00 s)",
               f"{period:.3f} s", "(no pad: the same)"))


def _print_gaps(by_gain, by_cutoff, rig_fit, width, sample) -> None:
    """The sweeps: which parameter closes each gap, and by how much."""
    print("\n## What closes each gap\n")
    print("HOSM gain N (offline on the same impacts; Table 2: 50):\n")
    print("| N | nu HOSM conf. | t_peak HOSM | nu HOSM ident. | gamma conf. signed / 1-\\|nu\\| "
          "| Levant violated |")
    print("|---|---|---|---|---|---|")
    for n, f in by_gain.items():
        print(f"| {n:g} | {_pct(f['conf_nu_hosm'])} | {_ms(f['conf_t_hosm'])} | "
              f"{_pct(f['ident_nu_hosm'])} | {_pct(f['conf_gamma'])} / "
              f"{_pct(f['conf_gamma_abs'])} | {f['levant_violated']} of {f['levant_n']} |")
    print("\nLow-pass cut-off f_c on current and speed (offline; not in the paper):\n")
    print("| f_c | nu simple | t_peak simple | nu HOSM ident. | gamma ident. 1-\\|nu\\| |")
    print("|---|---|---|---|---|")
    for cutoff, f in by_cutoff.items():
        print(f"| {cutoff:g} Hz | {_pct(f['conf_nu_simple'])} | {_ms(f['conf_t_simple'])} | "
              f"{_pct(f['ident_nu_hosm'])} | {_pct(f['ident_gamma_abs'])} |")
    print("\nRig (re-simulated over the speed sweep; one change from Table 2 per row):\n")
    print("| rig | slope N/rpm | 220 N crossing | measured half-width at 3000 rpm | "
          "slope against 0.0314 |")
    print("|---|---|---|---|---|")
    for rig, (b1, _, x) in rig_fit.items():
        print(f"| {rig} | {b1:.4f} | {x:.0f} rpm | {_ms(width[rig]['measured_half_width'])} | "
              f"{100 * (b1 / PAPER['slope'] - 1):+.0f} % |")
    best_n = min(GAINS, key=lambda n: abs((by_gain[n]["conf_nu_hosm"] or 0) - PAPER["nu_hosm"]))
    best_f = min(CUTOFFS, key=lambda f: abs((by_cutoff[f]["conf_nu_simple"] or 0)
                                            - PAPER["nu_simple"]))
    best_rig = min(rig_fit, key=lambda k: abs(rig_fit[k][0] - PAPER["slope"]))
    print(f"\nClosest: nu_HOSM at N = {best_n:g} ({_pct(by_gain[best_n]['conf_nu_hosm'])}, "
          f"paper {_pct(PAPER['nu_hosm'])}); nu_simple at f_c = {best_f:g} Hz "
          f"({_pct(by_cutoff[best_f]['conf_nu_simple'])}, paper {_pct(PAPER['nu_simple'])}); "
          f"slope: {best_rig} ({rig_fit[best_rig][0]:.4f} N/rpm, {rig_fit[best_rig][2]:.0f} "
          f"rpm; paper 0.0314, 7000 rpm). The sample's N = 400 offline on these impacts: "
          f"nu_HOSM {_pct(sample['conf_nu_hosm'])}, gamma {_pct(sample['conf_gamma_abs'])} on "
          "1 - |nu|.")

def _figures(folder: Path, by_gain, by_cutoff, rig_fit, trials) -> None:
    """The study's two figures (SVG, reproducible: fixed hash salt, no date)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams["svg.hashsalt"] = "paper-reproduction"
    folder.mkdir(parents=True, exist_ok=True)
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    gains = list(by_gain)
    left.plot(gains, [100 * by_gain[n]["conf_nu_hosm"] for n in gains], "o-",
              label="HOSM, as configured")
    left.plot(gains, [100 * by_gain[n]["ident_nu_hosm"] for n in gains], "s--",
              label="HOSM, identical filtering (2 Hz)")
    left.axhline(100 * PAPER["nu_hosm"], color="tab:red", ls=":", label="paper, HOSM -8.5 %")
    left.axvline(50, color="0.5", ls=":", label="Table 2: N = 50")
    left.set_xscale("log")
    left.set_xlabel("HOSM gain N")
    left.set_ylabel("mean signed peak error nu [%]")
    left.legend(fontsize=7)
    left.grid(alpha=0.3)
    cutoffs = list(by_cutoff)
    right.plot(cutoffs, [100 * by_cutoff[f]["conf_nu_simple"] for f in cutoffs], "o-",
               color="tab:orange", label="simple DOB")
    right.axhline(100 * PAPER["nu_simple"], color="tab:red", ls=":",
                  label="paper, simple -21.8 %")
    right.set_xscale("log")
    right.set_xlabel("low-pass cut-off f_c [Hz]")
    right.set_ylabel("mean signed peak error nu [%]")
    right.legend(fontsize=7)
    right.grid(alpha=0.3)
    fig.suptitle("Figure 7's three abdomen impacts on the twin (3000 rpm)")
    fig.tight_layout()
    fig.savefig(folder / "paper-reproduction-observers.svg", format="svg",
                metadata={"Date": None})
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    speeds = np.array(SWEEP_RPM)
    shown = (RIGS[0][0], RIGS[3][0], RIGS[5][0], RIGS[6][0])
    for rig in shown:
        b1, b0, _ = rig_fit[rig]
        peaks = [_first(trials[(s, 1, rig)], TABLE_2).peak_force for s in SWEEP_RPM]
        ax.plot(speeds, peaks, "o", label=f"{rig}: {b1:.4f} N/rpm")
        line = np.linspace(0, 8000, 3)
        ax.plot(line, b0 + b1 * line, ls="--", lw=0.8, color=ax.lines[-1].get_color())
    line = np.linspace(0, 8000, 3)
    ax.plot(line, PAPER["slope"] * line + (LIMIT - PAPER["slope"] * PAPER["crossing"]), "k-",
            lw=1.2, label="paper's trend: 0.0314 N/rpm")
    ax.axhline(LIMIT, color="tab:red", ls=":", label="abdomen 220 N")
    ax.set_xlabel("motor speed [rpm]")
    ax.set_ylabel("first-impact peak force [N]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(folder / "paper-reproduction-force.svg", format="svg", metadata={"Date": None})
    plt.close(fig)


if __name__ == "__main__":
    raise SystemExit(main())
