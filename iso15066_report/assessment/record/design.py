"""The actuator section's numbers: inertia breakdown, sensitivities, bandwidths (Eq. 11-17) and
the Figure 3 grid, as computed by :mod:`iso15066_report.assessment.campaign.actuator_design`.
"""

from __future__ import annotations

from dataclasses import dataclass

from .serialisation import Serialisable


@dataclass(frozen=True)
class BandwidthGrid(Serialisable):
    """Figure 3: both drive bandwidths over gear ratios for several inertia ratios.

    J_L and K_s are held fixed and J_M = J_L / alpha^2
    (``analysis.actuator_design.bandwidth_grid``).

    Attributes
    ----------
    gear_ratios : tuple of float
        [-] i, the columns.
    inertia_ratios : tuple of float
        [-] alpha^2 = J_L / J_M, the rows.
    forward, backward : tuple of tuple of (float or None)
        [rad/s] Eq. 12a/13 and Eq. 12b/15 bandwidths, ``[row][column]``; None where the model
        gives no finite bandwidth.
    load_inertia : float
        [kg m^2] J_L.
    stiffness : float
        [N m/rad] K_s.
    """

    gear_ratios: tuple[float, ...]
    inertia_ratios: tuple[float, ...]
    forward: tuple[tuple[float | None, ...], ...]
    backward: tuple[tuple[float | None, ...], ...]
    load_inertia: float
    stiffness: float


@dataclass(frozen=True)
class ActuatorDesign(Serialisable):
    """The actuator section's numbers, closed-form in the parameters (computed once, printed).

    Attributes
    ----------
    gear_ratio : float
        [-] i.
    motor_inertia, load_inertia : float
        [kg m^2] J_M (Eq. 5a) and J_L (Eq. 5b).
    reflected_motor_inertia : float
        [kg m^2] i^2 J_M.
    reflected_inertia : float
        [kg m^2] J_hat = J_L + i^2 J_M (Eq. 17).
    gearbox_efficiency : float
        [-] eta.
    reflected_inertia_with_efficiency : float
        [kg m^2] J_L / eta + i^2 J_M.
    load_inertia_sensitivity : float
        [-] S_JL = J_L / J_hat.
    efficiency_sensitivity : float
        [-] S_eta = -J_L / (J_L + eta i^2 J_M) (erratum 5).
    stiffness : float
        [N m/rad] gearbox stiffness K_s.
    forward_bandwidth, backward_bandwidth : float or None
        [rad/s] forward (Eq. 12a, 13) and backward (Eq. 12b, 15) drive bandwidths.
    virtual_inertia : float
        [kg m^2] J_d = J_hat / (J_hat / J_d) of the controller.
    open_loop_period : float or None
        [s] Eq. 24 with J_d and K_d; None when either is not positive.
    figure3_table : BandwidthGrid
        The printed Figure 3 table (a few gear ratios).
    figure3_chart : BandwidthGrid
        The Figure 3 chart's curves (a fine log grid of gear ratios).
    """

    gear_ratio: float
    motor_inertia: float
    load_inertia: float
    reflected_motor_inertia: float
    reflected_inertia: float
    gearbox_efficiency: float
    reflected_inertia_with_efficiency: float
    load_inertia_sensitivity: float
    efficiency_sensitivity: float
    stiffness: float
    forward_bandwidth: float | None
    backward_bandwidth: float | None
    virtual_inertia: float
    open_loop_period: float | None
    figure3_table: BandwidthGrid
    figure3_chart: BandwidthGrid
