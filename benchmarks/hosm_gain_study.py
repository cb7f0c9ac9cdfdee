"""Study: the HOSM gain N of Eq. 19 against the sample campaign's impacts (prints a table).

Run: ``python3 benchmarks/hosm_gain_study.py`` (about 30 s on 2 cores; ``--speeds``,
``--gains``, ``--online``, ``--campaign-gains`` to change the grids).

Why: Levant's second-order differentiator is exact only when ``N >= sup |e1'''|``, about
``max |tau_d'| / J_hat`` (core/observers/estimators.py, "Choice of N"). Table 2's N = 50 with J_hat = 1.2445
kg m^2 covers contact torques rising at up to 62 N m/s; the twin's abdomen contact at 2000 rpm
rises at about ``K l^2 omega_L`` = 210 N m/rad x 0.94 rad/s = 200 N m/s, faster at higher speed
and on stiffer regions. This script measures, per body region of the sample campaign
(``sample_logs/``: same trial seeds, repetition 1), commanded speed, online observer and N:

- ``nu_hosm``, ``nu_simple``: signed relative peak error on the FIRST impact of both observers
  re-run offline, exactly as ``analyze`` computes it (:func:`iso15066_report.assessment.trials.trial_analysis.analyze_trial`
  on the trial aligned with the twin's true clock offset), so the numbers are the report's;
- ``levant``: ``max |d tau_contact / dt| / J_hat`` [rad/s^3] over the first contact, from the
  twin's true contact torque at 1 kHz (the device force carries 0.5 N of white noise, whose
  1 kHz difference, about 100 N m/s, would swamp the rate); N >= levant is Levant's condition;
- ``chatter``: [N m] standard deviation of the offline HOSM estimate over the 0.2 s before the
  first contact (link cruising at constant speed: the estimate should be flat; its spread is the
  sliding-mode chattering plus quantisation noise); ``chat_s`` the same for the simple DOB;
- ``F1``, ``Fmax``: [N] measured peak force of the first impact and of the whole trial;
- ``sat``: control samples with the motor torque at its saturation ``max_motor_torque``;
  ``stable``: no saturated sample, every signal finite and the last 0.1 s of the log inside
  the move's range (no runaway).

The online observer matters only through the closed loop: with HOSM online a larger N changes
the controller's disturbance feed-forward and so the force; with the simple DOB online it only
changes the offline HOSM estimate.

Part 2 simulates the whole sample campaign (30 trials, the documented command with
``--hosm-gain N``) into a temporary folder for each N of ``--campaign-gains`` and runs
:func:`iso15066_report.assessment.campaign.pipeline.analyze` on it: per region the report's mean |nu| of both
observers over all impacts (re-impacts included), gamma (Eq. 26, positive: HOSM better), the
allowed speed (point estimate) and the largest peak force.

Result (what ``sample_logs/`` uses, ``--observer-hosm-gain 400``): Levant's bound of the
sample's fastest impact (skull, 6000 rpm) is about 8000 rad/s^3, but the chattering grows as
about 1.7 mN m x N (14 N m at N = 8000, more than the smallest impact torque, 11 N m), so no N
satisfies it usefully. N = 400 has the smallest worst-region mean |nu| of the HOSM over the
whole sample (0.17, against 0.24 at 300 and 0.20 at 600; the campaign-wide mean 0.146 is within
0.01 of the grid's best, 0.138 at 600), satisfies the bound for the abdomen up to 4000 rpm, and
every closed loop stays stable without saturation up to N = 20 000 (``--gains 20000``).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run from a checkout

from iso15066_report.core.actuator.model import ActuatorParams, ControllerParams
from iso15066_report.core.standard.iso import body_region
from iso15066_report.core.observers.estimators import ObserverParams, run_observer
from iso15066_report.assessment.trials.trial_analysis import analyze_trial
from iso15066_report.twin.scenario import TwinScenario
from iso15066_report.twin.trial import simulate_trial
from iso15066_report.twin.campaign_plan import plan_campaign

SAMPLE_REGIONS = ("abdomen", "chest", "skull_and_forehead")
SAMPLE_ONLINE = ("hosm", "simple", "simple")  # the sample's --online-observer, cycled
SAMPLE_SEED = 15066
CHATTER_WINDOW = 0.2  # [s] before the first contact


@dataclasses.dataclass(frozen=True)
class Row:
    region: str
    speed_rpm: float
    online: str
    gain: float
    nu_hosm: float
    nu_simple: float
    levant: float
    chatter: float
    chatter_simple: float
    first_peak: float
    max_peak: float
    saturated: int
    stable: bool


def sample_scenarios(speeds: list[float]) -> list[TwinScenario]:
    """Repetition 1 of the sample campaign's trials (their own seeds) at the given speeds."""
    plan = plan_campaign(SAMPLE_REGIONS, speeds, 1, online_observers=SAMPLE_ONLINE,
                         seed=SAMPLE_SEED)
    return list(plan.scenarios)


def first_contact(contact_torque: np.ndarray) -> slice:
    """Indices of the first span of positive true contact torque."""
    touching = contact_torque > 0.0
    start = int(np.argmax(touching))
    after = np.flatnonzero(~touching[start:])
    stop = start + int(after[0]) if after.size else contact_torque.size
    return slice(start, stop)


def study_one(scenario: TwinScenario, gain: float, actuator: ActuatorParams,
              controller: ControllerParams, base: ObserverParams) -> Row:
    observer = dataclasses.replace(base, hosm_gain=gain)
    trial = simulate_trial(scenario, actuator, controller, observer)
    aligned = dataclasses.replace(trial, clock_offset=trial.truth.clock_offset)
    outcome = analyze_trial(aligned, observer)
    first = outcome.result.impacts[0]
    nu = {m.observer: m.nu for m in first.observers}
    dt = float(trial.t[1] - trial.t[0])
    contact = first_contact(trial.truth.contact_torque)
    window = trial.truth.contact_torque[max(contact.start - 1, 0): contact.stop + 1]
    levant = float(np.abs(np.diff(window)).max() / dt / actuator.reflected_inertia)
    before = slice(max(contact.start - int(round(CHATTER_WINDOW / dt)), 0), contact.start)
    chatter = {}
    for name in ("hosm", "simple"):
        estimate = run_observer(name, trial.motor_position, trial.motor_torque, dt, actuator,
                                observer).estimate
        chatter[name] = float(np.std(estimate[before]))
    saturated = int(np.count_nonzero(np.abs(trial.motor_torque)
                                     >= 0.999 * actuator.max_motor_torque))
    angle = trial.motor_position / actuator.gear_ratio
    end = angle[-int(round(0.1 / dt)):]
    move = scenario.move(actuator)
    finite = all(np.isfinite(a).all() for a in (trial.motor_torque, trial.motor_position,
                                                 trial.online_estimate, trial.force))
    in_range = bool(np.all((end > move.start - 0.5) & (end < move.end + 0.5)))
    return Row(
        region=scenario.body_region, speed_rpm=scenario.speed_rpm,
        online=scenario.online_observer, gain=gain, nu_hosm=nu["hosm"],
        nu_simple=nu["simple"], levant=levant, chatter=chatter["hosm"],
        chatter_simple=chatter["simple"], first_peak=first.peak_force,
        max_peak=outcome.result.peak_force, saturated=saturated,
        stable=finite and in_range and saturated == 0,
    )


def print_table(rows: list[Row]) -> None:
    header = (f"{'region':<18} {'rpm':>5} {'online':<6} {'N':>5} {'nu_hosm':>8} {'nu_simp':>8} "
              f"{'levant':>7} {'N>=lev':>6} {'chatter':>8} {'chat_s':>7} {'F1':>6} {'Fmax':>6} "
              f"{'limit':>5} {'sat':>4} {'stable':>6}")
    print(header)
    print("-" * len(header))
    previous = None
    for r in rows:
        key = (r.region, r.speed_rpm, r.online)
        if previous is not None and key[:1] != previous[:1]:
            print()
        previous = key
        limit = body_region(r.region).transient_force_limit
        print(f"{r.region:<18} {r.speed_rpm:>5.0f} {r.online:<6} {r.gain:>5.0f} "
              f"{r.nu_hosm:>+8.3f} {r.nu_simple:>+8.3f} {r.levant:>7.0f} "
              f"{'yes' if r.gain >= r.levant else 'no':>6} {r.chatter:>8.4f} "
              f"{r.chatter_simple:>7.4f} {r.first_peak:>6.1f} {r.max_peak:>6.1f} {limit:>5.0f} "
              f"{r.saturated:>4d} {'yes' if r.stable else 'NO':>6}")


def summary(rows: list[Row]) -> None:
    """Per N: the fastest impact's Levant bound and mean |nu| of both observers (sample's online)."""
    print("\nper N, sample's online observers (abdomen hosm, chest and skull simple):")
    print(f"{'N':>5} {'max levant':>10} {'all N>=lev':>10} {'mean|nu_hosm|':>13} "
          f"{'mean|nu_simp|':>13} {'max chatter':>11} {'all stable':>10}")
    sample_online = dict(zip(SAMPLE_REGIONS, SAMPLE_ONLINE))
    for gain in sorted({r.gain for r in rows}):
        sel = [r for r in rows if r.gain == gain and r.online == sample_online[r.region]]
        if not sel:
            continue
        lev = max(r.levant for r in sel)
        print(f"{gain:>5.0f} {lev:>10.0f} {'yes' if gain >= lev else 'no':>10} "
              f"{np.mean([abs(r.nu_hosm) for r in sel]):>13.3f} "
              f"{np.mean([abs(r.nu_simple) for r in sel]):>13.3f} "
              f"{max(r.chatter for r in sel):>11.4f} "
              f"{'yes' if all(r.stable for r in sel) else 'NO':>10}")


def campaign_study(gains: list[float], jobs: int) -> None:
    """Part 2: the sample campaign regenerated with each N and analysed as the report does."""
    from iso15066_report.assessment.campaign.pipeline import analyze
    from iso15066_report.twin.campaign import write_campaign

    print("\npart 2: the whole sample campaign (30 trials) per N, analysed (report's aggregates)")
    header = (f"{'N':>5} {'region':<18} {'impacts':>7} {'|nu|hosm':>8} {'nu hosm':>8} "
              f"{'|nu|simp':>8} {'gamma':>7} {'allowed rpm':>11} {'Fmax':>6}  {'all |nu|hosm':>12}")
    print(header)
    print("-" * len(header))
    for gain in gains:
        plan = plan_campaign(SAMPLE_REGIONS, [2000.0, 3000.0, 4000.0, 5000.0, 6000.0], 2,
                             online_observers=SAMPLE_ONLINE, seed=SAMPLE_SEED,
                             observer=ObserverParams(hosm_gain=gain))
        with tempfile.TemporaryDirectory() as folder:
            write_campaign(plan, Path(folder) / "sample", "csv", jobs=jobs)
            analysis = analyze(Path(folder) / "sample", jobs=jobs)
        total = count = 0.0
        for region in analysis.regions:
            agg = {a.observer: a for a in region.observers.aggregates}
            total += agg["hosm"].mean_abs_nu * agg["hosm"].n_impacts
            count += agg["hosm"].n_impacts
        for k, region in enumerate(sorted(analysis.regions, key=lambda r: SAMPLE_REGIONS.index(r.key))):
            agg = {a.observer: a for a in region.observers.aggregates}
            g = region.observers.gamma.value
            speed = region.allowed_speed.speed_rpm
            print(f"{gain:>5.0f} {region.key:<18} {agg['hosm'].n_impacts:>7d} "
                  f"{agg['hosm'].mean_abs_nu:>8.3f} {agg['hosm'].mean_nu:>+8.3f} "
                  f"{agg['simple'].mean_abs_nu:>8.3f} {'-' if g is None else f'{g:+.2f}':>7} "
                  f"{'-' if speed is None else f'{speed:.0f}':>11} {region.max_peak_force:>6.1f}"
                  + (f"  {total / count:>12.3f}" if k == 0 else ""))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", nargs="+", type=float, default=[2000.0, 4000.0, 6000.0])
    parser.add_argument("--gains", nargs="+", type=float,
                        default=[50.0, 100.0, 200.0, 400.0, 800.0, 8000.0])
    parser.add_argument("--online", nargs="+", choices=("simple", "hosm"),
                        default=["hosm", "simple"],
                        help="online observers to simulate (the sample's per region first)")
    parser.add_argument("--campaign-gains", nargs="*", type=float,
                        default=[50.0, 200.0, 300.0, 400.0, 500.0, 600.0, 800.0],
                        help="N values for part 2 (none: skip it)")
    parser.add_argument("--jobs", type=int, default=2, help="processes for part 2")
    args = parser.parse_args()
    actuator, controller, base = ActuatorParams(), ControllerParams(), ObserverParams()
    started = time.perf_counter()
    rows = []
    for scenario in sample_scenarios(args.speeds):
        for name in sorted(set(args.online), key=lambda o: o != scenario.online_observer):
            s = dataclasses.replace(scenario, online_observer=name)
            for gain in args.gains:
                rows.append(study_one(s, gain, actuator, controller, base))
    print(f"HOSM gain study: J_hat = {actuator.reflected_inertia} kg m^2, Levant's condition "
          f"N >= max|d tau/dt| / J_hat [rad/s^3]; sample seed {SAMPLE_SEED}, repetition 1\n")
    print_table(rows)
    summary(rows)
    print(f"\n{len(rows)} trials in {time.perf_counter() - started:.1f} s")
    if args.campaign_gains:
        started = time.perf_counter()
        campaign_study(args.campaign_gains, args.jobs)
        print(f"\n{len(args.campaign_gains)} campaigns in {time.perf_counter() - started:.1f} s")


if __name__ == "__main__":
    main()
