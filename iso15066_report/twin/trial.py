"""Virtual twin of the single-joint test rig: one simulated collision test -> :class:`Trial`.

The paper validated its analysis against a Simulink virtual twin (seed Section 5.1, 5.4); this is
the package's own:

- plant: the double-inertia model Eq. 4a-c with friction Eq. 6 and gravity Eq. 22, hitting a
  contact pad with the body region's spring constant (:mod:`iso15066_report.twin.plant`);
- controller: the impedance law Eq. 21 in its corrected form (an erratum of the paper) at 1 kHz,
  fed by the online observer of the trial (simple DOB Eq. 18 or HOSM DOB Eq. 19-20, the
  streaming objects of :mod:`iso15066_report.core.observers.estimators`);
- reference: the LSPB move 180 deg -> 270 deg at the commanded motor speed
  (:mod:`iso15066_report.twin.trajectory`), the pad inside its constant-speed part;
- sensors: a motor encoder with a count per revolution, a current measurement with noise and a
  reporting resolution, a force device at 2 kHz with noise, a resolution and its own clock,
  offset from the controller's. All randomness comes from one ``numpy.random.Generator`` seeded
  by the scenario.

The controller, once per control period k (``dt`` = 1 ms):

1. read the encoder, ``theta_L = theta_M / i``;
2. ``e = theta_ref - theta_L``, ``e' = omega_ref - omega_hat`` with ``omega_hat`` the encoder
   speed through the drive's low-pass (``TwinScenario.speed_cutoff``; or the observer's speed)
   and the disturbance estimate ``tau_d_hat`` the observer returned at k - 1 (one sample of
   delay: the streaming step takes the torque of its own sample);
3. Eq. 21 corrected: ``tau_M = J_hat / (i J_d) (J_d theta_ref'' + C_d e' + K_d e - tau_d_hat)
   + tau_f_hat + (tau_g_hat + tau_d_hat) / i`` with ``tau_f_hat`` Eq. 6 at ``i omega_hat`` (the
   same smoothed sign as the plant) and ``tau_g_hat`` Eq. 22 at the encoder angle; saturated
   at ``max_motor_torque``;
4. the drive applies tau_M for the period; the current sensor reports it with noise; the observer
   steps with (encoder, measured torque). So running the same observer offline on the logged
   ``motor_position`` and ``motor_torque`` reproduces ``online_estimate`` (up to the rounding of
   the logged estimate).

Inserting step 3 into Eq. 16 with perfect knowledge gives Eq. 23,
``J_d e'' + C_d e' + K_d e = tau_d``: the link feels the virtual inertia J_d.
"""

from __future__ import annotations

import math

import numpy as np

from ..core.actuator.model import ActuatorParams, ControllerParams
from ..core.standard.iso import body_region
from ..io.recordings.trial import GroundTruth, Trial
from ..core.observers.estimators import ObserverParams
from .control import run_closed_loop
from .scenario import TwinScenario
from .sensors import device_force


def _end_of_record(
    contact_force: np.ndarray, n_min: int, n_max: int, free: int, lookahead: int = 0
) -> int:
    """Number of control samples to keep: the smallest ``n_min <= n <= n_max`` such that the
    link is off the pad (zero true force) over samples ``n - free`` to ``n + lookahead - 1``
    (the device, whose record ends up to ``lookahead`` samples later on the control clock, sees
    that far), else ``n_max``.

    >>> _end_of_record(np.array([0, 5, 5, 0, 0, 0, 5, 0, 0], dtype=float), 2, 9, 2)
    5
    >>> _end_of_record(np.array([0, 5, 5, 0, 0, 0, 5, 0, 0], dtype=float), 2, 9, 2, lookahead=2)
    9
    >>> _end_of_record(np.array([0, 5, 5, 5, 5, 5, 5], dtype=float), 2, 7, 2)
    7
    """
    touching = np.concatenate(([0], np.cumsum(np.asarray(contact_force) > 0.0)))
    for n in range(max(n_min, free), n_max + 1):
        stop = min(n + lookahead, touching.size - 1)
        if touching[stop] == touching[n - free]:
            return n
    return n_max


def _draw_randomness(
    scenario: TwinScenario, nominal_stiffness: float, n_max: int
) -> tuple[float, float, np.ndarray, np.ndarray]:
    """The random part of a trial, from one generator seeded by the scenario, in a fixed order
    of draws: pad scatter, clock offset, current noise, force noise.

    Parameters
    ----------
    scenario : TwinScenario
    nominal_stiffness : float
        [N/m] the pad's spring before the scatter.
    n_max : int
        Control samples of the longest record.

    Returns
    -------
    pad_stiffness : float
        [N/m] this trial's pad spring.
    clock_offset : float
        [s] ``t_control = t_device + offset`` (the scenario's, else drawn).
    current_noise : ndarray
        [A] one value per simulated control period: ``n_max`` and the periods the device's
        record may outlast the log by, plus one.
    force_noise : ndarray
        [N] one value per device sample of the longest record.
    """
    rng = np.random.default_rng(scenario.seed)
    dt = scenario.control_period
    stiffness = nominal_stiffness * (1.0 + scenario.pad_stiffness_scatter * rng.standard_normal())
    offset = scenario.clock_offset
    if offset is None:
        offset = float(rng.uniform(-scenario.max_clock_offset, scenario.max_clock_offset))
    n_sim = n_max + int(math.ceil(max(offset, 0.0) / dt)) + 1  # the device may outlast the log
    current_noise = scenario.current_noise * rng.standard_normal(n_sim)
    n_force_max = int(round(n_max * dt * scenario.force_sample_rate))
    force_noise = scenario.force_noise * rng.standard_normal(n_force_max)
    return stiffness, offset, current_noise, force_noise


def simulate_trial(
    scenario: TwinScenario,
    actuator: ActuatorParams = ActuatorParams(),
    controller: ControllerParams = ControllerParams(),
    observer: ObserverParams = ObserverParams(),
) -> Trial:
    """Simulate one collision test and return it as a recording would be read, plus the truth.

    Parameters
    ----------
    scenario : TwinScenario
    actuator : ActuatorParams
        Plant and controller model (the twin's model knowledge is perfect: the same numbers).
    controller : ControllerParams
    observer : ObserverParams

    Returns
    -------
    Trial
        ``t`` from 0 at 1 kHz, encoder ``motor_position``, measured ``motor_torque``, the online
        observer's ``online_estimate``, the device's ``force_t`` (own clock, from 0) and
        ``force``; ``clock_offset`` None (a reader aligns); ``truth`` holds the true contact
        torque, the true load angle and the true clock offset.
    """
    region = body_region(scenario.body_region)
    move = scenario.move(actuator)
    contact_time = move.time_at(math.radians(scenario.pad_angle_deg))  # raises off the cruise part
    dt = scenario.control_period
    n_min = int(math.ceil((contact_time + scenario.record_after_contact) / dt))
    n_max = int(math.ceil((contact_time + scenario.longest_record_after_contact) / dt))
    nominal = region.spring_constant if scenario.pad_stiffness is None else scenario.pad_stiffness
    stiffness, offset, current_noise, force_noise = _draw_randomness(scenario, nominal, n_max)
    loop = run_closed_loop(
        move.sample(np.arange(current_noise.size) * dt), move.start,
        scenario.plant(actuator, stiffness), actuator, controller, observer,
        scenario.online_observer, dt=dt, substeps=scenario.substeps,
        encoder_counts_per_rev=scenario.encoder_counts_per_rev, current_noise=current_noise,
        torque_decimals=scenario.torque_decimals, speed_cutoff=scenario.speed_cutoff,
    )
    n_log = _end_of_record(
        loop.contact_force, n_min, n_max,
        free=int(math.ceil((max(-offset, 0.0) + 0.05) / dt)),
        lookahead=int(math.ceil(max(offset, 0.0) / dt)) + 1,
    )
    force_t, force = device_force(
        loop.fine_t, loop.fine_force, int(round(n_log * dt * scenario.force_sample_rate)),
        scenario.force_sample_rate, offset, force_noise, scenario.force_decimals,
    )
    log = slice(0, n_log)
    meta = scenario.meta()
    truth = GroundTruth(
        contact_torque=loop.contact_force[log] * actuator.lever_arm,
        load_position=loop.load_position[log],
        clock_offset=offset,
    )
    return Trial(
        t=loop.t[log],
        motor_position=loop.motor_position[log],
        motor_torque=loop.motor_torque[log],
        force_t=force_t,
        force=force,
        meta=meta,
        actuator=actuator,
        controller=controller,
        online_estimate=np.round(loop.online_estimate[log], scenario.estimate_decimals),
        truth=truth,
    )
