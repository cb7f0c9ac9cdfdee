"""Torque-sensorless contact estimation: the simple DOB (Eq. 18) and the HOSM DOB (Eq. 19-20)
as one numba-compiled step each (:mod:`.kernels`), shared by the whole-log runners
(:mod:`.estimators`) and the streaming classes (:mod:`.streaming`). Their offline evaluation
and tuning are analysis (:mod:`iso15066_report.assessment`).

May import: :mod:`iso15066_report.core.standard`, :mod:`iso15066_report.core.actuator` (numpy; numba when
an observer first runs, plain Python where numba is not installed).

``from iso15066_report import observers`` gives this package; its public names are those of
:mod:`.estimators` (``run_observer``, ``ObserverParams``, ``SimpleObserver``, ``HosmObserver``).
"""

from .estimators import (  # the public observer API
    OBSERVERS, ObserverName, ObserverOutput, ObserverParams, lowpass, run_hosm,
    run_observer, run_simple,
)
from .streaming import HosmObserver, SimpleObserver

__all__ = ["OBSERVERS", "HosmObserver", "ObserverName",
           "ObserverOutput", "ObserverParams", "SimpleObserver", "lowpass",
           "run_hosm", "run_observer", "run_simple"]
