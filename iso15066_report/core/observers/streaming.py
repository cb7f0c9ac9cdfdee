"""The two observers as streaming step objects (what a 1 kHz controller runs):
:class:`SimpleObserver` (Eq. 18) and :class:`HosmObserver` (Eq. 19-20). Each ``step`` is one
call of the compiled step function that the whole-log runners of :mod:`.estimators` run for
every sample (:mod:`.kernels`), so both give the same bits. ``step`` takes tau_M,k together
with theta_M,k [rad, N m] and returns the estimate of sample k (see :mod:`.estimators` for the
timing, the signs and the choice of N).
"""

from __future__ import annotations

from ..actuator.model import ActuatorParams
from .estimators import ObserverParams, hosm_parameters, simple_parameters


class SimpleObserver:
    """Streaming simple DOB: the same equations as :func:`run_simple`, one sample per call.

    Parameters
    ----------
    actuator : ActuatorParams
    params : ObserverParams
    dt : float
        [s] control period.
    initial_motor_position : float
        [rad] encoder angle before the first sample (the link is assumed at rest there).
    """

    def __init__(
        self,
        actuator: ActuatorParams,
        params: ObserverParams,
        dt: float,
        initial_motor_position: float = 0.0,
    ) -> None:
        from . import kernels  # numba

        self._parameters = simple_parameters(actuator, params, dt)
        self._state = kernels.simple_state(float(initial_motor_position))
        self._step = kernels.simple_step

    def step(self, motor_position: float, motor_torque: float) -> tuple[float, float]:
        """Take sample k; return (estimate [N m], load velocity [rad/s]) at sample k.

        The estimate uses positions up to k and torques up to k - 1 (sample 0 also uses
        ``motor_torque``, to start the filters); ``motor_torque`` is tau_M,k, so a controller
        calling this once per period uses the returned estimate for tau_M,k+1.
        """
        return self._step(self._state, self._parameters, float(motor_position),
                          float(motor_torque))


class HosmObserver:
    """Streaming HOSM DOB: the same equations as :func:`run_hosm`, one sample per call.

    Parameters as :class:`SimpleObserver`; the Luenberger state starts at
    ``initial_motor_position / i`` and zero speed, the differentiator at zero.
    """

    def __init__(
        self,
        actuator: ActuatorParams,
        params: ObserverParams,
        dt: float,
        initial_motor_position: float = 0.0,
    ) -> None:
        from . import kernels  # numba

        self._parameters = hosm_parameters(actuator, params, dt)
        self._state = kernels.hosm_state(float(initial_motor_position), actuator.gear_ratio)
        self._step = kernels.hosm_step

    def step(self, motor_position: float, motor_torque: float) -> tuple[float, float]:
        """Take sample k; return (estimate [N m], load velocity [rad/s]) at sample k."""
        return self._step(self._state, self._parameters, float(motor_position),
                          float(motor_torque))
