"""The paper's PD attitude controller (81), written as a user's component.

    u_pd = −K_p e_r1 − K_d ė_r1,     e_r1 = x_r1 − x_r1d,  ė_r1 = x_r2 − ẋ_r1d     (81)

A scenario names it by file and class (the path is relative to the scenario file):

    [attitude]
    controller = "paper_pd.py:PaperPD"
    Kp = 30000.0
    Kd = 0.5

Copy this file to start your own controller; docs/extending.md is the contract.
"""
import numpy as np
from pydantic import Field

from fwmav.components import AttitudeController, Param, compiled
from fwmav.linalg3 import load3, mv, neg, rows, sub
from fwmav.schema import SPDMatrix, Table


class Gains(Table):
    """The keys of ``[attitude]`` (besides ``controller``), validated as every file of fwmav is."""
    Kp: SPDMatrix = Field(description="N m/rad, proportional gain K_p of (81)")
    Kd: SPDMatrix = Field(description="N m s/rad, derivative gain K_d of (81)")


@compiled
def update(t, y, trig, ref, Kp, Kd):
    """The torque of (81) on the measured state ``y``, and no disturbance estimate.

    ``y``: angles, rates, position, velocity (12); ``ref``: the attitude reference
    (value, rate, acceleration), three 3-tuples; ``Kp``, ``Kd``: (3, 3) arrays.
    """
    angles, rates = load3(y, 0), load3(y, 3)
    qd, dqd, _ = ref
    torque = sub(neg(mv(rows(Kp), sub(angles, qd))), mv(rows(Kd), sub(rates, dqd)))
    return torque, (np.nan, np.nan, np.nan)


class PaperPD(AttitudeController):
    """PD attitude control (81), no disturbance observer."""
    name = "paper-pd-user"
    Table = Gains
    parameters = {"Kp": Param((3, 3), "proportional gain", "N m/rad"),
                  "Kd": Param((3, 3), "derivative gain", "N m s/rad")}
    update = update
