"""Open loop: a constant command, whatever the vehicle does.

For a plant whose inputs are not a wrench (the flapping wings with ``[plant] commands =
"kinematics"``: ``u = (Φ, ΔΦ, φ0, s, ·, ·)``), a run with these two controllers holds one
wing motion throughout, e.g. the hover kinematics in vacuum (``flapping-vacuum``). The
attitude controller gives the first three inputs, the position controller the last three;
neither estimates a disturbance (NaN).
"""
import numpy as np
from pydantic import Field

from ..components import AttitudeController, Param, PositionController, compiled
from ..schema import Table
from ..schema.base import Vector


class OpenLoopTable(Table):
    """``[attitude]`` or ``[position]`` with ``controller = "open-loop"``."""
    command: Vector = Field(description="the three inputs it commands, in the plant's units "
                                        "(torques, forces, or the wings' kinematic commands)")


@compiled
def constant(t, y, trig, ref, command):
    """The command, whatever ``y``; no disturbance estimate."""
    return (command[0], command[1], command[2]), (np.nan, np.nan, np.nan)


class OpenLoopAttitude(AttitudeController):
    """A constant command in the first three inputs."""
    name = "open-loop"
    description = "a constant command (no feedback)"
    Table = OpenLoopTable
    parameters = {"command": Param(3, "the first three inputs")}
    update = constant


class OpenLoopPosition(PositionController):
    """A constant command in the last three inputs."""
    name = "open-loop"
    description = "a constant command (no feedback)"
    Table = OpenLoopTable
    parameters = {"command": Param(3, "the last three inputs")}
    update = constant
