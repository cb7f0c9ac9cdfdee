"""Virtual twin speed: the numba plant kernel vs the same kernel as plain Python, and whole trials.

Run: ``python3 benchmarks/twin.py``.

1. Plant: one second of the double-inertia plant with the pad (10 RK4 sub-steps per 1 ms
   control period, 10 000 steps), called once per control period as the controller loop calls
   it; numba (after a warm-up call) against the kernel's own ``py_func`` (the same code as plain
   Python, which is what ``NUMBA_DISABLE_JIT=1`` runs). CPU time of this thread, best of 3.
2. Whole trials: ``simulate_trial`` (controller loop in Python with the streaming observer,
   plant in numba) for the abdomen at 2000 and 6000 rpm, and the sample campaign regenerated
   in one process (simulation plus CSV writing).
"""

from __future__ import annotations

import math
import tempfile
import time
from pathlib import Path

import numpy as np

from iso15066_report.core.actuator.model import ActuatorParams
from iso15066_report.twin.scenario import TwinScenario
from iso15066_report.twin.trial import simulate_trial
from iso15066_report.twin.campaign import write_campaign
from iso15066_report.twin.campaign_plan import plan_campaign
from iso15066_report.twin.control import plant_params
from iso15066_report.twin.plant import integrate_period


def _cpu() -> float:
    return time.thread_time()


def plant_second(kernel, substeps: int = 10) -> float:
    """CPU seconds to integrate 1 s of contact at 1 kHz x ``substeps`` (best of 3)."""
    actuator = ActuatorParams()
    p = plant_params(actuator, pad_angle=math.pi + 0.01, pad_stiffness=1.0e4, pad_damping=0.5).as_array()
    best = math.inf
    for _ in range(3):
        state = np.array([actuator.gear_ratio * math.pi, 0.0, math.pi, 1.0])
        force = np.empty(substeps)
        start = _cpu()
        for _ in range(1000):
            kernel(state, 0.05, substeps, 1e-3 / substeps, p, force)
        best = min(best, _cpu() - start)
    return best


def main() -> None:
    integrate_period(np.zeros(4), 0.0, 1, 1e-4, plant_params(ActuatorParams()).as_array(), np.empty(1))
    jit = plant_second(integrate_period)
    python = plant_second(integrate_period.py_func)
    print(f"plant, 1 s simulated (10 000 RK4 steps): numba {jit * 1e3:.2f} ms, "
          f"plain Python {python * 1e3:.0f} ms, ratio {python / jit:.0f}x")
    for speed in (2000.0, 6000.0):
        scenario = TwinScenario("abdomen", speed)
        simulate_trial(scenario)
        start = _cpu()
        trial = simulate_trial(scenario)
        elapsed = _cpu() - start
        print(f"simulate_trial abdomen {speed:.0f} rpm: {trial.t.size} control periods "
              f"({trial.t[-1]:.2f} s simulated) in {elapsed * 1e3:.0f} ms CPU "
              f"({elapsed / trial.t.size * 1e6:.1f} us per period)")
    plan = plan_campaign(["abdomen", "chest", "skull_and_forehead"],
                         [2000.0, 3000.0, 4000.0, 5000.0, 6000.0], 2,
                         online_observers=["hosm", "simple", "simple"], seed=15066)
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        write_campaign(plan, Path(folder), "csv")
        wall = time.perf_counter() - start
    print(f"sample campaign (30 trials, CSV) in one process: {wall:.2f} s wall")


if __name__ == "__main__":
    main()
