"""Which topic, field or column holds which signal, and in which unit (``[mapping]``).

The defaults describe the layout our own writers produce (and the virtual twin records):

ROS 2 MCAP (``sensor_msgs/msg/JointState`` on ``control_topic``,
``geometry_msgs/msg/WrenchStamped`` on ``force_topic``)
    - joint ``motor_joint`` ("motor"): ``position`` = motor encoder angle, ``velocity`` =
      motor speed (velocity array empty when not logged), ``effort`` = motor torque tau_M.
    - joint ``load_joint`` ("load", present only when the trial has a load position or an
      online estimate): ``position`` = load angle, ``effort`` = the online observer's load-side
      disturbance estimate; entries that were not logged are NaN, and an all-NaN optional
      signal reads back as absent. ``estimate_joint`` / ``estimate_field`` move the estimate
      elsewhere (e.g. a third joint).
    - wrench: ``force.<force_axis>`` = contact force, compression positive (``-z`` flips the
      sign; ``norm`` takes the length of the force vector).
    - or ``force_field``: a dotted path to one number of a message of any type on
      ``force_topic`` (``vector.z`` of a ``Vector3Stamped``, ``data`` of a ``Float64``,
      ``wrench.torque.z`` with ``force_lever_arm``), resolved against the definitions the file
      embeds (:mod:`.field_path`, :mod:`.cdr_field`); not together with ``force_axis``.
    - time: ``header.stamp`` (``time_source = "header"``) or the MCAP log time (``"log"``).
JSON MCAP (``message_encoding = "json"``)
    one flat object per message, field names from ``[mapping.columns]``; ``force_field``, when
    given, is the same dotted path into the force topic's objects.
CSV (``NAME.csv``, ``NAME.force.csv``)
    one header row, column names from ``[mapping.columns]``; ``delimiter`` and ``decimal``.

Units (``[mapping.units]``) apply to every format; :mod:`.units` converts to SI.
"""

from __future__ import annotations

from typing import Callable, Literal

import numpy as np

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from ..recordings.field_path import FieldPath, axis_path, parse_field_path
from ..ranges import RANGES
from .units import AngleUnit, ForceUnit, SpeedUnit, TimeUnit, TorqueUnit, to_si


class StrictModel(BaseModel):
    """A frozen pydantic model that rejects unknown keys (every campaign.toml section).

    Strict: a number must be a TOML number (booleans and numeric strings such as ``"1.5"`` are
    errors, an integer is accepted for a float) and finite (``inf``, ``nan`` are errors).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


class Columns(StrictModel):
    """Field (JSON) or column (CSV) names of each signal.

    Attributes
    ----------
    time : str
        Time of the control loop's samples.
    motor_position : str
        The motor encoder angle.
    motor_torque : str
        The motor torque (or the motor current, with ``[mapping.units] motor_torque = "A"``).
    motor_velocity : str
        The motor speed (optional: differentiated from the angle when absent).
    load_position : str
        The load-side angle (optional).
    online_estimate : str
        The estimate of the observer that ran in the controller, load side (optional).
    force_time : str
        Time of the force device's samples (its own clock, in ``NAME.force.csv``).
    force : str
        The measured contact force.
    """

    time: str = "t"
    motor_position: str = "motor_position"
    motor_torque: str = "motor_torque"
    motor_velocity: str = "motor_velocity"
    load_position: str = "load_position"
    online_estimate: str = "online_estimate"
    force_time: str = "t"
    force: str = "force"


class Units(StrictModel):
    """Unit of each logged signal (converted to SI by :func:`.units.to_si`).

    Attributes
    ----------
    time : str
        Unit of both time columns (control loop and force device).
    motor_position : str
        Unit of the motor angle.
    motor_velocity : str
        Unit of the motor speed.
    motor_torque : str
        Unit of the motor torque; ``"A"``: a current, times ``[actuator] torque_constant``.
    load_position : str
        Unit of the load angle.
    online_estimate : str
        Unit of the online observer's estimate (load-side torque).
    force : str
        Unit of the contact force (not with a torque field, which is read in N m).
    """

    time: TimeUnit = "s"
    motor_position: AngleUnit = "rad"
    motor_velocity: SpeedUnit = "rad/s"
    motor_torque: TorqueUnit = "N m"
    load_position: AngleUnit = "rad"
    online_estimate: Literal["N m", "mN m"] = "N m"
    force: ForceUnit = "N"


class Mapping(StrictModel):
    """Topic, field and column mapping of a campaign (see the module docstring).

    Attributes
    ----------
    control_topic : str
        The ROS 2 topic (or MCAP channel) of the control loop: ``sensor_msgs/msg/JointState``.
    force_topic : str
        The topic of the force device: ``geometry_msgs/msg/WrenchStamped`` by default.
    time_source : str
        The stamp a ROS 2 message is timed by: ``"header"`` (``header.stamp``) or ``"log"``
        (the recorder's log time; for messages without a header).
    motor_joint : str
        The JointState name whose position, velocity and effort are the motor's angle, speed
        and torque.
    load_joint : str
        The JointState name of the load angle (optional signal).
    estimate_joint : str
        The JointState name that carries the online observer's estimate ...
    estimate_field : str
        ... in this field of it.
    force_axis : str
        Which component of ``wrench.force`` is the contact force, compression positive:
        ``x``, ``y``, ``z``, the same with ``-`` (sign flipped), or ``norm`` (the length of the
        force vector).
    delimiter : str
        CSV field separator.
    decimal : str
        CSV decimal mark (must differ from the delimiter).
    columns : Columns
        ``[mapping.columns]``: field and column names.
    units : Units
        ``[mapping.units]``: the unit of each logged signal.
    """

    control_topic: str = "/joint_states"
    force_topic: str = "/force"
    time_source: Literal["header", "log"] = "header"
    motor_joint: str = "motor"
    load_joint: str = "load"
    estimate_joint: str = "load"
    estimate_field: Literal["position", "velocity", "effort"] = "effort"
    force_axis: Literal["x", "y", "z", "-x", "-y", "-z", "norm"] = "z"
    #: Dotted path to the force in a message of any type (MCAP, ROS 2 or JSON): ``force_axis``'s
    #: general form; a leading ``-`` flips the sign (:mod:`.field_path`).
    force_field: str | None = None
    #: [m] divides a torque field [N m] into a force [N] (required for, and only for, a torque).
    force_lever_arm: float | None = Field(None, **RANGES["mapping.force_lever_arm"].constraints())
    delimiter: Literal[",", ";", "\t"] = ","
    decimal: Literal[".", ","] = "."
    columns: Columns = Columns()
    units: Units = Units()

    @model_validator(mode="after")
    def _decimal_differs_from_delimiter(self) -> "Mapping":
        if self.decimal == self.delimiter:
            raise ValueError(f"decimal {self.decimal!r} must differ from delimiter {self.delimiter!r}")
        return self

    @field_validator("force_field")
    @classmethod
    def _field_path(cls, value: str | None) -> str | None:
        if value is not None:
            parse_field_path(value)  # ValueError naming what is wrong
        return value

    @model_validator(mode="after")
    def _one_force_source(self) -> "Mapping":
        if self.force_field is None:
            if self.force_lever_arm is not None:
                raise ValueError(
                    "force_lever_arm divides a torque field into a force, but force_axis reads "
                    "wrench.force.<axis> (a force): give force_field = \"wrench.torque.<axis>\" "
                    "or drop force_lever_arm"
                )
            return self
        if "force_axis" in self.model_fields_set:
            raise ValueError(
                f"give force_field ({self.force_field!r}) or force_axis ({self.force_axis!r}), "
                f"not both: force_axis = \"x\" means force_field = \"wrench.force.x\""
            )
        path = parse_field_path(self.force_field)
        if path.is_torque and self.force_lever_arm is None:
            raise ValueError(
                f"force_field {self.force_field!r} is a torque [N m], not a force: set "
                "force_lever_arm [m], the distance from the torque axis to the contact point "
                "(force = torque / force_lever_arm), or name a force field"
            )
        if self.force_lever_arm is not None and path.is_force and not path.is_torque:
            raise ValueError(
                f"force_field {self.force_field!r} is a force: force_lever_arm divides a "
                "torque and must not be given with it"
            )
        if self.force_lever_arm is not None and self.units.force != "N":
            raise ValueError(
                f"units.force = {self.units.force!r} applies to a force field; a torque field "
                f"({self.force_field!r}) is read in N m and divided by force_lever_arm"
            )
        return self

    def force_paths(self) -> dict[str, FieldPath]:
        """The message field(s) the force is read from: ``{"force": path}``, or the three
        axes ``{"x", "y", "z"}`` of ``wrench.force`` for ``force_axis = "norm"``."""
        if self.force_field is not None:
            return {"force": parse_field_path(self.force_field)}
        if self.force_axis == "norm":
            return {axis: axis_path(axis) for axis in "xyz"}
        return {"force": axis_path(self.force_axis)}

    @property
    def force_from_torque(self) -> bool:
        """The force field is a torque, divided by ``force_lever_arm``."""
        return self.force_lever_arm is not None

    def force_key(self) -> str:
        """The ``[mapping]`` setting the force field comes from, as messages name it."""
        if self.force_field is not None:
            return f"[mapping] force_field {self.force_field!r}"
        return f"[mapping] force_axis {self.force_axis!r}"

    @field_validator("control_topic", "force_topic", "motor_joint", "load_joint", "estimate_joint")
    @classmethod
    def _not_empty(cls, value: str) -> str:
        if not value.strip():
            raise ValueError("must not be empty")
        return value


def force_from_fields(column: Callable[[str], np.ndarray], mapping: Mapping) -> np.ndarray:
    """The contact force [N] from the column(s) of :meth:`.mapping.Mapping.force_paths`:
    the length of the force vector for ``norm``, the sign of a ``-`` path applied, a torque
    [N m] divided by ``force_lever_arm`` [m] (:mod:`.field_path`), else ``units.force`` to N."""
    paths = mapping.force_paths()
    if set(paths) == {"x", "y", "z"}:
        fx, fy, fz = (column(axis) for axis in "xyz")
        force = np.sqrt(fx**2 + fy**2 + fz**2)
        del fx, fy, fz
    else:
        force = column("force")
        if paths["force"].negate:
            np.negative(force, out=force)
    if mapping.force_lever_arm is not None:
        np.divide(force, mapping.force_lever_arm, out=force)
        return force
    return to_si(force, mapping.units.force)


DEFAULT_MAPPING = Mapping()
