"""Observer throughput: numba kernels vs a plain Python loop of the same equations.

Run: ``python3 benchmarks/observers.py`` (options: ``--hours``, ``--python-seconds``).

The log is one hour at 1 kHz (3.6 million samples): the link swings +-0.5 rad at 0.2 Hz with
a soft half-sine contact every 5 s, the encoder quantised to 16384 counts/rev on the motor,
2 mN m of current noise. The kernels are timed on the whole log after a warm-up call (numba
compile and cache load excluded, best of 3, rates from the thread's CPU time so that other
processes on a shared machine do not count). The baseline is the streaming step objects
(:class:`~iso15066_report.core.observers.streaming.SimpleObserver`, ``HosmObserver``: one call of the
same compiled step per sample from a Python loop, what a controller loop pays): they are timed
on a shorter slice and their rate is extrapolated to the hour, which the output says.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import time
from typing import Callable

import numpy as np

from iso15066_report.core.actuator.model import ActuatorParams
from iso15066_report.core.observers.streaming import HosmObserver, SimpleObserver
from iso15066_report.core.observers.estimators import ObserverParams, run_hosm, run_simple

DT = 1e-3


def synthetic_log(hours: float, actuator: ActuatorParams) -> tuple[np.ndarray, np.ndarray]:
    """[rad] motor position and [N m] motor torque of a plausible 1 kHz log."""
    rng = np.random.default_rng(15066)
    n = int(round(hours * 3600.0 / DT))
    t = np.arange(n) * DT
    i, inertia = actuator.gear_ratio, actuator.reflected_inertia
    theta = 0.5 * np.sin(2.0 * math.pi * 0.2 * t)
    acceleration = -0.5 * (2.0 * math.pi * 0.2) ** 2 * np.sin(2.0 * math.pi * 0.2 * t)
    phase = np.mod(t, 5.0)
    contact = np.where(phase < 0.3, 10.0 * np.sin(math.pi * phase / 0.3), 0.0)
    torque = (inertia * acceleration + actuator.gravity_torque * np.sin(theta)) / i
    torque += 0.5 * contact / i + rng.normal(0.0, 0.002, n)
    count = 2.0 * math.pi / 16384
    position = np.floor(theta * i / count) * count
    return position, torque


def best_of(repeats: int, func: Callable[..., object], *args: object) -> tuple[float, float]:
    """[s] the fastest of ``repeats`` runs of ``func(*args)``: (CPU time of this thread, wall).

    The rate per core is taken from the thread's CPU time, so other processes sharing the
    machine do not count against it; the wall time is printed beside it.
    """
    cpu, wall = math.inf, math.inf
    for _ in range(repeats):
        start_cpu, start_wall = time.thread_time(), time.perf_counter()
        func(*args)
        cpu = min(cpu, time.thread_time() - start_cpu)
        wall = min(wall, time.perf_counter() - start_wall)
    return cpu, wall


def python_loop(
    cls: type[SimpleObserver] | type[HosmObserver],
    position: np.ndarray,
    torque: np.ndarray,
    actuator: ActuatorParams,
    params: ObserverParams,
) -> None:
    """The plain-Python baseline: one ``step`` call per sample."""
    obs = cls(actuator, params, DT, initial_motor_position=float(position[0]))
    step = obs.step
    for p, u in zip(position.tolist(), torque.tolist()):
        step(p, u)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hours", type=float, default=1.0, help="log length [h] (default 1)")
    parser.add_argument(
        "--python-seconds", type=float, default=30.0,
        help="slice of the log [s] the plain-Python loop runs on (default 30)",
    )
    args = parser.parse_args()
    actuator, params = ActuatorParams(), ObserverParams()
    position, torque = synthetic_log(args.hours, actuator)
    n = position.size
    m = min(n, int(round(args.python_seconds / DT)))
    print(f"python {platform.python_version()}, numpy {np.__version__}, "
          f"NUMBA_DISABLE_JIT={os.environ.get('NUMBA_DISABLE_JIT', '0')}, one core")
    print(f"log: {args.hours:g} h at 1 kHz = {n:,} samples; "
          f"plain-Python loop on the first {m:,} samples, extrapolated")
    print(f"{'observer':8} {'kernel [Msamples/s]':>20} {'kernel CPU / wall [s]':>22} "
          f"{'python [Msamples/s]':>20} {'python, whole log extrap. [s]':>30} {'ratio':>7}")
    for name, runner, cls in (("simple", run_simple, SimpleObserver),
                              ("hosm", run_hosm, HosmObserver)):
        runner(position[:1000], torque[:1000], DT, actuator, params)  # compile / load cache
        kernel, kernel_wall = best_of(3, runner, position, torque, DT, actuator, params)
        loop, _ = best_of(1, python_loop, cls, position[:m], torque[:m], actuator, params)
        kernel_rate, loop_rate = n / kernel, m / loop
        print(f"{name:8} {kernel_rate / 1e6:20.1f} {kernel:10.3f} / {kernel_wall:9.3f} "
              f"{loop_rate / 1e6:20.3f} {n / loop_rate:30.1f} {kernel_rate / loop_rate:6.0f}x")
    print("rates from thread CPU time; the plain-Python figure for the whole log is extrapolated")
    print("target (DESIGN.md): HOSM kernel >= 10 Msamples/s on one core")


if __name__ == "__main__":
    main()
