"""Components of the closed loop, and the registry of the built-in ones.

A component is one class (:mod:`.base`): it declares its file table, states and
parameters, and provides a compiled law. The paper's attitude controllers are
registered here by name; any other is named in a scenario by reference,
``"path/to/file.py:Class"`` (relative to the scenario file) or ``"package.module:Class"``
(:mod:`.registry`). docs/extending.md is the contract.
"""
from .base import Component, Context, Param, State, compiled


class AttitudeController(Component):
    """An attitude controller: the measured plant state in, the body torque out.

    ``update(t, y, trig, ref, **declared)`` returns ``(torque, d_hat)``, two 3-tuples (or
    arrays of 3): the commanded torques (N m) and its estimate of the disturbance torques
    (NaN where it has none). ``y`` is the measured plant state (12: angles, rates,
    position, velocity), ``trig`` the sines and cosines of its angles
    (:func:`fwmav.vehicle.kinematics.euler_trig`), ``ref`` the attitude reference
    ``(value, rate, acceleration)``, three 3-tuples. Each declared state arrives as an
    array with its rate ``<name>_rate`` beside it, which ``update`` writes; each
    parameter and scratch array by its name.
    """
    kind = "attitude"
    equation = ""


__all__ = ["AttitudeController", "Component", "Context", "Param", "State", "compiled"]
