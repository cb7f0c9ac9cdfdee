"""A twin calibrated to a lab's own rig: the ``[twin]`` TOML block ``iso15066-report calibrate``
writes and ``simulate --twin FILE`` / ``plan --twin FILE`` read.

The block::

    [twin]
    calibrated_from = "sample_logs"          # the campaign it was fitted to (free text)
    plant_inertia_scale = 1.02               # the rig's J_M, J_L over the campaign's model
    reaction = 2.0                           # optional: effective J_hat / J_d of Eq. 21

    [twin.pad_stiffness_N_per_mm]            # per body region (region keys)
    abdomen = 6.1

    [twin.pad_damping_s_per_m]               # Hunt-Crossley lambda per body region
    abdomen = 0.55

A region the block does not name keeps the twin's defaults (Table A.3's K, 0.5 s/m).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import CampaignConfigError

#: Ranges a calibrated value must lie in (the twin's physics holds there).
STIFFNESS_RANGE = (0.1, 1000.0)  # [N/mm]
DAMPING_RANGE = (0.0, 50.0)  # [s/m]
INERTIA_RANGE = (0.1, 10.0)  # [-]
REACTION_RANGE = (0.5, 10.0)  # [-]


@dataclass(frozen=True)
class TwinCalibration:
    """A rig's own twin parameters.

    Attributes
    ----------
    pad_stiffness : tuple of (str, float)
        (region key, [N/m]) the pad's spring per body region.
    pad_damping : tuple of (str, float)
        (region key, [s/m]) the pad's Hunt-Crossley damping per body region.
    plant_inertia_scale : float
        [-] the plant's J_M and J_L over the campaign's model (the controller keeps J_hat).
    reaction : float or None
        [-] the controller's effective J_hat / J_d; None: the campaign's.
    calibrated_from : str
        The campaign it was fitted to.
    """

    pad_stiffness: tuple[tuple[str, float], ...] = ()
    pad_damping: tuple[tuple[str, float], ...] = ()
    plant_inertia_scale: float = 1.0
    reaction: float | None = None
    calibrated_from: str = ""

    def scenario_options(self, region: str) -> dict[str, float]:
        """The :class:`~.scenario.TwinScenario` fields this calibration sets for ``region``."""
        out: dict[str, float] = {"plant_inertia_scale": self.plant_inertia_scale}
        stiffness, damping = dict(self.pad_stiffness), dict(self.pad_damping)
        if region in stiffness:
            out["pad_stiffness"] = stiffness[region]
        if region in damping:
            out["pad_damping"] = damping[region]
        return out

    def describe(self) -> str:
        """One line: what the twin was calibrated to, and its pads."""
        pads = ", ".join(f"{r} {k / 1e3:.3g} N/mm" for r, k in self.pad_stiffness)
        source = f" to {self.calibrated_from}" if self.calibrated_from else ""
        return (f"the twin calibrated{source} (pads {pads or 'as Table A.3'}; inertia x "
                f"{self.plant_inertia_scale:.3g})")


def _number(path: Path, key: str, value: Any, bounds: tuple[float, float]) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise CampaignConfigError(f"{path}: '{key}' must be a finite number, got {value!r}")
    if not bounds[0] <= float(value) <= bounds[1]:
        raise CampaignConfigError(
            f"{path}: '{key}' = {value:g} outside {bounds[0]:g} to {bounds[1]:g}")
    return float(value)


def load_twin(path: Path | str) -> TwinCalibration:
    """Read the ``[twin]`` block of ``path`` (one line naming the file and key on a problem)."""
    from ..core.standard.iso import region_key

    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as error:
        raise CampaignConfigError(f"{path}: cannot read the twin file: {error}") from None
    block = data.get("twin")
    if not isinstance(block, dict):
        raise CampaignConfigError(f"{path}: no [twin] table (expected calibrate's output)")
    known = {"calibrated_from", "plant_inertia_scale", "reaction", "pad_stiffness_N_per_mm",
             "pad_damping_s_per_m"}
    unknown = sorted(set(block) - known)
    if unknown:
        raise CampaignConfigError(f"{path}: unknown key 'twin.{unknown[0]}'; known: "
                                  f"{', '.join(sorted(known))}")

    def per_region(name: str, bounds: tuple[float, float], scale: float) -> tuple:
        table = block.get(name, {})
        if not isinstance(table, dict):
            raise CampaignConfigError(f"{path}: [twin.{name}] must be a table of body regions")
        out = []
        for region, value in table.items():
            try:
                key = region_key(region)
            except (KeyError, ValueError) as error:
                raise CampaignConfigError(f"{path}: [twin.{name}] {error}") from None
            out.append((key, scale * _number(path, f"twin.{name}.{region}", value, bounds)))
        return tuple(sorted(out))

    reaction = block.get("reaction")
    return TwinCalibration(
        pad_stiffness=per_region("pad_stiffness_N_per_mm", STIFFNESS_RANGE, 1e3),
        pad_damping=per_region("pad_damping_s_per_m", DAMPING_RANGE, 1.0),
        plant_inertia_scale=_number(path, "twin.plant_inertia_scale",
                                    block.get("plant_inertia_scale", 1.0), INERTIA_RANGE),
        reaction=(None if reaction is None
                  else _number(path, "twin.reaction", reaction, REACTION_RANGE)),
        calibrated_from=str(block.get("calibrated_from", "")),
    )


def twin_toml(calibration: TwinCalibration, comment: str = "") -> str:
    """The ``[twin]`` block of ``calibration`` (loads back equal to 4 significant digits:
    the values are rounded as written)."""
    import tomli_w

    block: dict[str, Any] = {"calibrated_from": calibration.calibrated_from,
                             "plant_inertia_scale": round(calibration.plant_inertia_scale, 4)}
    if calibration.reaction is not None:
        block["reaction"] = round(calibration.reaction, 4)
    block["pad_stiffness_N_per_mm"] = {r: float(f"{k / 1e3:.4g}")
                                       for r, k in calibration.pad_stiffness}
    block["pad_damping_s_per_m"] = {r: float(f"{d:.4g}") for r, d in calibration.pad_damping}
    head = "".join(f"# {line}\n" for line in comment.splitlines())
    return head + tomli_w.dumps({"twin": block})
