"""The virtual twin against the paper (Eq. 24, Eq. 27, Eq. 1-3) and against physics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from iso15066_report.core.standard import iso
from iso15066_report.core.actuator.model import RPM, ActuatorParams, ControllerParams
from iso15066_report.errors import UnknownBodyRegionError
from iso15066_report.core.observers.estimators import ObserverParams, run_observer
from iso15066_report.twin.scenario import TwinScenario
from iso15066_report.twin.release import simulate_release
from iso15066_report.twin.trial import simulate_trial
from iso15066_report.twin.plant import (
    NO_PAD,
    PlantParams,
    contact_force,
    gearbox_mode_frequency,
    integrate_period,
)
from iso15066_report.twin.trajectory import LspbMove

ACTUATOR = ActuatorParams()
CONTROLLER = ControllerParams()


def peak_force(trial) -> float:
    """[N] true peak pad force of a simulated trial."""
    return float(trial.truth.contact_torque.max() / trial.actuator.lever_arm)


def first_impact_peak(trial) -> float:
    """[N] true peak pad force of the first contact (until the link first leaves the pad).

    Eq. 1-3 and Eq. 27 describe the impact at the commanded speed; a re-impact after the bounce
    happens at whatever speed the controller brought the link back with.
    """
    force = trial.truth.contact_torque / trial.actuator.lever_arm
    onset = int(np.argmax(force > 0.0))
    released = np.flatnonzero(force[onset:] == 0.0)
    end = onset + int(released[0]) if released.size else force.size
    return float(force[onset:end].max())


def test_open_loop_release_oscillates_with_the_eq24_period():
    # Seed Section 5.2: J_d = J_hat, K_d = 3.2 N m/rad, released at 90 deg, reference 0:
    # Eq. 24 gives T = 2 pi sqrt(J_d / K_d) = 3.92 s. The paper's rig measured 4.00 s (2.04 %);
    # the twin's model knowledge is perfect, so 2 % is the bound with room to spare.
    response = simulate_release(duration=9.0)
    expected = 2.0 * math.pi * math.sqrt(ACTUATOR.reflected_inertia / 3.2)
    assert expected == pytest.approx(3.92, abs=0.005)
    assert response.period() == pytest.approx(expected, rel=0.02)
    # It oscillates about the reference 0 with the release amplitude (no damping, C_d = 0):
    # after two periods the amplitude is still within 5 % of 90 deg (friction is compensated).
    assert np.degrees(response.load_position[-4000:].max()) == pytest.approx(90.0, rel=0.05)


@pytest.mark.parametrize("online_observer", ["simple", "hosm"])
def test_peak_force_grows_linearly_with_speed_for_the_abdomen(online_observer):
    # Eq. 27: peak force proportional to motor speed; the issue asks R^2 > 0.98 over 1000-6000
    # rpm for the abdomen (the paper's Figure 8 experiment). Both for the first impact (at the
    # commanded speed) and for the trial's largest force (what the analysis fits; a re-impact
    # can be the larger one at low speed).
    speeds = np.arange(1000.0, 6001.0, 1000.0)
    trials = [
        simulate_trial(TwinScenario("abdomen", s, online_observer=online_observer, seed=7))
        for s in speeds
    ]
    for peaks in (np.array([first_impact_peak(t) for t in trials]),
                  np.array([peak_force(t) for t in trials])):
        slope, intercept = np.polyfit(speeds, peaks, 1)
        residual = peaks - (slope * speeds + intercept)
        assert 1.0 - residual.var() / peaks.var() > 0.98
        assert np.all(np.diff(peaks) > 0.0)


def energy_model_force(speed_rpm: float, inertia: float, human_mass: float | None) -> float:
    """[N] Eq. 1-3: F = v sqrt(mu K) at the contact point, m_R = J / l^2; no human mass: mu = m_R."""
    region = iso.body_region("abdomen")
    speed = speed_rpm * RPM / ACTUATOR.gear_ratio * ACTUATOR.lever_arm
    robot_mass = iso.robot_mass_from_inertia(inertia, ACTUATOR.lever_arm)
    mu = robot_mass if human_mass is None else iso.reduced_mass(human_mass, robot_mass)
    return speed * math.sqrt(mu * region.spring_constant)


@pytest.mark.parametrize("speed_rpm", [2000.0, 6000.0])
def test_abdomen_peak_force_lies_between_the_energy_model_bounds(speed_rpm):
    # Eq. 1-3 with J_d (m_R = J_d / l^2 = 29.6 kg, m_H = 40 kg, mu = 17.0 kg) predicts F_E.
    # The twin differs in two known ways: (1) the pad is fixed on its stand (the PRMS has no
    # moving human mass), so mu -> m_R: a factor sqrt(m_R / mu) = 1.32; (2) the paper-default
    # observers (simple DOB at 2 Hz, HOSM with N = 50) lag a 0.2 s impact, so the inertia felt
    # lies between J_d and J_hat: up to sqrt(2) more. So F / F_E must lie in
    # [sqrt(m_R(J_d) / mu), sqrt(m_R(J_hat) / mu)] = [1.32, 1.87], with 5 % either side for the
    # pad damping and the controller's damping push C_d (omega_ref - omega) during contact.
    j_d = CONTROLLER.virtual_inertia(ACTUATOR.reflected_inertia)
    f_energy = energy_model_force(speed_rpm, j_d, iso.body_region("abdomen").human_mass)
    low = energy_model_force(speed_rpm, j_d, None) / f_energy
    high = energy_model_force(speed_rpm, ACTUATOR.reflected_inertia, None) / f_energy
    assert (low, high) == pytest.approx((1.319, 1.866), abs=0.002)
    scenario = TwinScenario("abdomen", speed_rpm, pad_stiffness_scatter=0.0)
    ratio = first_impact_peak(simulate_trial(scenario)) / f_energy
    assert 0.95 * low <= ratio <= 1.05 * high


def test_fast_observer_makes_the_link_feel_the_virtual_inertia():
    # With a fast online observer (simple DOB at 50 Hz) the inertia shaping of Eq. 21/23 acts
    # during the impact: the peak is the fixed-pad energy model with J_d (Eq. 1-3, mu = m_R)
    # within 10 % (pad damping, gearbox compliance, one sample of observer delay).
    scenario = TwinScenario("abdomen", 4000.0, online_observer="simple", pad_stiffness_scatter=0.0)
    j_d = CONTROLLER.virtual_inertia(ACTUATOR.reflected_inertia)
    trial = simulate_trial(scenario, observer=ObserverParams(lowpass_cutoff=50.0))
    assert first_impact_peak(trial) == pytest.approx(energy_model_force(4000.0, j_d, None), rel=0.10)


def test_link_pressed_on_the_pad_settles_to_the_eq23_static_force():
    # Eq. 23 at rest: tau_d = K_d e. The reference stops at 270 deg behind the pad at 225 deg;
    # with an unbiased, fast observer (HOSM, N = 500: no Coulomb sign at rest, unlike the simple
    # DOB's) the link settles on the soft pad and F l = K_d (theta_ref - theta_L), within 2 %
    # (encoder quantisation and HOSM chattering). K_d e / l is about 26 N for e = 0.76 rad.
    scenario = TwinScenario("abdomen", 6000.0, online_observer="hosm", record_after_contact=3.5)
    trial = simulate_trial(scenario, observer=ObserverParams(hosm_gain=500.0))
    last = slice(-500, None)  # the final 0.5 s
    force = trial.truth.contact_torque[last] / ACTUATOR.lever_arm
    assert force.std() < 0.05 * force.mean()  # at rest, not bouncing
    error = math.radians(270.0) - trial.motor_position[last] / ACTUATOR.gear_ratio
    expected = CONTROLLER.stiffness * error.mean() / ACTUATOR.lever_arm
    assert expected == pytest.approx(26.4, abs=0.5)
    assert force.mean() == pytest.approx(expected, rel=0.02)


@pytest.mark.parametrize("region", ["abdomen", "skull_and_forehead"])
def test_halving_the_integration_step_changes_the_peak_force_by_under_1_percent(region):
    # 10 RK4 sub-steps per 1 ms control period (100 us) against 20 (50 us), soft and stiff pad.
    base = TwinScenario(region, 5000.0, seed=3)
    coarse = peak_force(simulate_trial(base))
    fine = peak_force(simulate_trial(TwinScenario(region, 5000.0, seed=3, substeps=20)))
    assert abs(coarse - fine) / fine < 0.01


def test_same_seed_gives_the_same_trial_and_another_seed_other_noise():
    scenario = TwinScenario("chest", 3000.0, seed=42)
    first, second = simulate_trial(scenario), simulate_trial(scenario)
    assert first == second
    other = simulate_trial(TwinScenario("chest", 3000.0, seed=43))
    assert not np.array_equal(first.force, other.force)
    # The physics is the same: peaks differ only by the pad scatter (3 % std -> ~1.5 % force).
    assert peak_force(other) == pytest.approx(peak_force(first), rel=0.08)


@pytest.mark.parametrize("online_observer", ["simple", "hosm"])
def test_offline_observer_on_the_log_reproduces_the_online_estimate(online_observer):
    # The controller's observer stepped with the logged encoder and measured torque, so the
    # whole-log runner on the same arrays gives the same numbers, up to the 1e-4 N m rounding
    # of the logged estimate (estimate_decimals = 4).
    trial = simulate_trial(TwinScenario("abdomen", 4000.0, online_observer=online_observer, seed=1))
    offline = run_observer(
        online_observer, trial.motor_position, trial.motor_torque, 1e-3, trial.actuator
    )
    assert np.max(np.abs(offline.estimate - trial.online_estimate)) <= 0.5e-4 + 1e-9


def test_device_force_is_the_true_force_on_the_offset_clock():
    scenario = TwinScenario("abdomen", 4000.0, seed=5, clock_offset=0.083)
    trial = simulate_trial(scenario)
    assert trial.truth.clock_offset == 0.083
    assert trial.clock_offset is None  # a reader aligns; the twin does not give it away
    fine = np.interp(trial.force_t + 0.083, trial.t, trial.truth.contact_torque / 0.145)
    inside = (trial.force_t + 0.083 > 0.01) & (trial.force_t + 0.083 < trial.t[-1] - 0.01)
    residual = (trial.force - fine)[inside]
    # Noise 0.5 N std; linear interpolation of the 1 kHz truth adds little on this smooth
    # (Hunt-Crossley) pulse: 20 %.
    assert residual.std() == pytest.approx(0.5, rel=0.2)
    assert abs(residual.mean()) < 0.05
    # Ignoring the offset leaves the impact edges misaligned by 83 ms: far larger residuals.
    unaligned = trial.force - np.interp(trial.force_t, trial.t, trial.truth.contact_torque / 0.145)
    assert unaligned.std() > 10 * residual.std()
    assert trial.force.max() > 100 * scenario.force_noise  # the impact stands clear of noise


def test_pad_only_pushes_and_the_link_bounces_back():
    trial = simulate_trial(TwinScenario("skull_and_forehead", 1000.0, online_observer="simple"))
    torque = trial.truth.contact_torque
    pad = math.radians(225.0)
    assert torque.min() >= 0.0
    assert np.all(torque[trial.truth.load_position < pad] == 0.0)
    in_contact = torque > 0.0
    starts = np.flatnonzero(in_contact[1:] & ~in_contact[:-1])
    assert starts.size >= 2  # bounced off, came back


def test_link_hits_the_pad_at_the_commanded_speed():
    # speed_rpm is the motor speed: 7000 rpm at the motor is 31.5 rpm at the load (i = 222,
    # DESIGN.md). The reference cruises at that speed; the link tracks it within 2 %.
    trial = simulate_trial(TwinScenario("abdomen", 7000.0))
    angle = trial.truth.load_position
    first = int(np.argmax(trial.truth.contact_torque > 0.0))
    speed = (angle[first - 5] - angle[first - 25]) / 0.020
    assert speed / RPM == pytest.approx(31.53, rel=0.02)


def test_encoder_reports_whole_counts_and_the_torque_its_resolution():
    trial = simulate_trial(TwinScenario("abdomen", 3000.0))
    counts = trial.motor_position / (2.0 * math.pi / 16384)
    assert np.max(np.abs(counts - np.round(counts))) < 1e-6
    assert np.max(np.abs(trial.motor_torque * 1e5 - np.round(trial.motor_torque * 1e5))) < 1e-6
    assert np.diff(trial.t).max() == pytest.approx(1e-3) and np.diff(trial.force_t).min() == pytest.approx(5e-4)


def test_pad_outside_the_constant_speed_part_is_rejected():
    with pytest.raises(ValueError, match="constant-speed"):
        simulate_trial(TwinScenario("abdomen", 6000.0, pad_angle_deg=182.0))
    with pytest.raises(UnknownBodyRegionError, match="known regions"):
        simulate_trial(TwinScenario("elbow_of_the_moon", 1000.0))
    with pytest.raises(ValueError, match="positive direction"):
        TwinScenario("abdomen", 1000.0, start_angle_deg=270.0, end_angle_deg=180.0)
    with pytest.raises(ValueError, match="speed_rpm must be a positive"):
        TwinScenario("abdomen", -5.0)


def test_lspb_reference_cruises_at_its_speed_and_ends_at_rest():
    move = LspbMove(math.pi, 1.5 * math.pi, speed=2.0, acceleration=20.0, start_time=0.1)
    t = np.linspace(0.0, 1.5, 15001)
    angle, speed, accel = move.sample(t)
    assert angle[0] == math.pi and angle[-1] == pytest.approx(1.5 * math.pi, abs=1e-12)
    assert speed.max() == pytest.approx(2.0) and speed[-1] == 0.0
    # the reference speed is the derivative of the reference angle (within the grid's 1e-4 s)
    assert np.max(np.abs(np.gradient(angle, t) - speed)) < 2e-3
    smooth = accel[:-2] == accel[2:]  # away from the acceleration steps at the blend edges
    assert np.max(np.abs(np.gradient(speed, t)[1:-1][smooth] - accel[1:-1][smooth])) < 1e-6
    assert move.duration == pytest.approx(0.5 * math.pi / 2.0 + 2.0 / 20.0)  # D / v + v / a


def test_gearbox_mode_rings_at_the_double_inertia_pole_and_conserves_energy():
    # Eq. 4 without friction, gravity, damping or pad: a twisted gearbox oscillates at
    # w = sqrt(K_s (1/J_L + 1/(i^2 J_M))) (the pole of Eq. 12b), and energy is conserved.
    a = ACTUATOR
    plant = PlantParams(
        gear_ratio=a.gear_ratio, motor_inertia=a.motor_inertia, load_inertia=a.load_inertia,
        gearbox_stiffness=a.gearbox_stiffness, gearbox_damping=0.0, viscous_friction=0.0,
        coulomb_friction=0.0, friction_smoothing_speed=1.0, gravity_torque=0.0,
        lever_arm=a.lever_arm, pad_angle=NO_PAD,
    )
    p = plant.as_array()
    state = np.array([a.gear_ratio * 1e-3, 0.0, 0.0, 0.0])  # 1 mrad of twist, at rest

    def energy(x: np.ndarray) -> float:
        twist = x[0] / a.gear_ratio - x[2]
        return 0.5 * (a.motor_inertia * x[1] ** 2 + a.load_inertia * x[3] ** 2
                      + a.gearbox_stiffness * twist**2)

    e0 = energy(state)
    dt, steps = 1e-5, 2000  # 20 ms, about 3 periods of the 6.3 ms mode
    twist = np.empty(steps)
    scratch = np.empty(1)
    for k in range(steps):
        twist[k] = state[0] / a.gear_ratio - state[2]
        integrate_period(state, 0.0, 1, dt, p, scratch)
    assert energy(state) == pytest.approx(e0, rel=1e-6)
    down = np.flatnonzero((twist[:-1] > 0) & (twist[1:] <= 0))
    period = np.mean(np.diff(down)) * dt
    assert 2.0 * math.pi / period == pytest.approx(gearbox_mode_frequency(a), rel=0.01)


def test_contact_force_is_spring_plus_damper_in_compression_only():
    plant = PlantParams(
        gear_ratio=222.0, motor_inertia=1e-5, load_inertia=0.03, gearbox_stiffness=3e4,
        gearbox_damping=0.0, viscous_friction=0.0, coulomb_friction=0.0,
        friction_smoothing_speed=1.0, gravity_torque=0.0, lever_arm=0.145,
        pad_angle=1.0, pad_stiffness=1.0e4, pad_damping=0.5,
    )
    p = plant.as_array()
    # 0.01 rad past the pad at 0.145 m: 1.45 mm -> 14.5 N, times (1 + 0.5 s/m x 0.145 m/s).
    assert contact_force(1.01, 1.0, p) == pytest.approx(14.5 * (1.0 + 0.5 * 0.145))
    assert contact_force(1.0, 1.0, p) == 0.0  # touch-down: no force jump (Hunt-Crossley)
    assert contact_force(0.99, 1.0, p) == 0.0  # not touching
    assert contact_force(1.01, -20.0, p) == 0.0  # leaving faster than the pad recovers: no pull


@pytest.mark.parametrize(
    ("region", "speed_rpm", "observer", "seed", "offset"),
    [("chest", 2000.0, "simple", 4, -0.1), ("chest", 4000.0, "simple", 5, 0.12),
     ("abdomen", 3000.0, "hosm", 4, 0.05), ("abdomen", 5000.0, "hosm", 2, 0.0)],
)
def test_the_record_ends_free_of_contact_or_outlasts_a_clamp_by_half_a_second(
        region, speed_rpm, observer, seed, offset):
    # The quasi-static check of ISO/TS 15066 needs the force more than 0.5 s after onset, so a
    # trial must not end in the middle of a contact younger than that. The logger stops once
    # the link is off the pad at the end of both records (the device's ends |offset| earlier
    # or later on the control clock), with 50 ms to spare; a link that stays clamped on the pad
    # (the reference runs on to 270 deg, past the pad at 225 deg) is recorded until
    # max_record_after_contact (default: 1.2 s after the earliest stop) (the abdomen at 5000 rpm with
    # seed 2 ends clamped; the other three end free).
    scenario = TwinScenario(region, speed_rpm, online_observer=observer, seed=seed,
                            clock_offset=offset)
    trial = simulate_trial(scenario, observer=ObserverParams(hosm_gain=400.0))
    contact_time = scenario.move(ACTUATOR).time_at(math.radians(scenario.pad_angle_deg))
    duration = trial.t[-1] + 1e-3
    assert contact_time + scenario.record_after_contact - 1e-3 <= duration
    assert duration <= contact_time + scenario.record_after_contact + 1.2 + 1e-3
    in_contact = trial.truth.contact_torque > 0.0
    if in_contact[-1]:
        # clamped: the last contact began more than 0.5 s before the end, at the maximum length
        last_free = np.flatnonzero(~in_contact)[-1]
        assert trial.t[-1] - trial.t[last_free] > 0.5
        assert duration == pytest.approx(contact_time + scenario.record_after_contact + 1.2,
                                         abs=2e-3)
    else:
        tail = int(round((max(-offset, 0.0) + 0.05) / 1e-3))
        assert not in_contact[-tail:].any()
        # the device's last 50 ms hold noise only (0.5 N rms): no contact on its clock either
        assert np.abs(trial.force[-100:]).max() < 4 * scenario.force_noise
