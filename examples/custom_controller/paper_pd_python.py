"""The paper's PD attitude controller (81) in plain Python, for prototyping.

A controller whose ``update`` is not compiled runs in a sampled-data scenario only
(``[control] sample_rate``), called once per sample with NumPy arrays; everything else
(the plant between samples, the position controller, the recording) stays compiled.
Decorate ``update`` with ``@fwmav.components.compiled`` once it works, for the speed
of a built-in. ``realistic-pd-python.toml`` flies it on the realistic PD scenario.
"""
import math

from pydantic import Field

from fwmav.components import AttitudeController, Param
from fwmav.schema import SPDMatrix, Table


class Gains(Table):
    """The keys of ``[attitude]`` besides ``controller``."""
    Kp: SPDMatrix = Field(description="N m/rad, proportional gain K_p of (81)")
    Kd: SPDMatrix = Field(description="N m s/rad, derivative gain K_d of (81)")


def update(t, y, trig, ref, Kp, Kd):
    """(81) on the measured angles and rates ``y[0:6]``: plain Python floats and NumPy."""
    qd, dqd, _ = ref
    e = [y[i] - qd[i] for i in range(3)]
    de = [y[3 + i] - dqd[i] for i in range(3)]
    torque = tuple(-(Kp[i, 0] * e[0] + Kp[i, 1] * e[1] + Kp[i, 2] * e[2])
                   - (Kd[i, 0] * de[0] + Kd[i, 1] * de[1] + Kd[i, 2] * de[2])
                   for i in range(3))
    return torque, (math.nan, math.nan, math.nan)


class PaperPDPython(AttitudeController):
    """PD attitude control (81) in plain Python."""
    name = "paper-pd-python"
    Table = Gains
    parameters = {"Kp": Param((3, 3), "proportional gain", "N m/rad"),
                  "Kd": Param((3, 3), "derivative gain", "N m s/rad")}
    update = staticmethod(update)
