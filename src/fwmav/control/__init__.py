"""fwmav and python-control: the vehicle and the closed loops as ``NonlinearIOSystem``
objects, their operating points and their linearisations (docs/control.md).

>>> import fwmav.control as fc                                   # doctest: +SKIP
>>> plant = fc.linearize_plant("unit")                # StateSpace, level hover
>>> loop = fc.linearize("paper-pd", "unit")           # the closed loop at hover
>>> loop.poles()

Every function evaluates the loop fwmav composes and compiles for the scenario's
components, so a user's controller, disturbance model, plant or actuators are linearised
as the built-ins are. python-control (``pip install 'fwmav[control]'``) is imported when
a system is made, not by ``import fwmav`` or ``import fwmav.control``.
"""
from .differences import jacobian
from .operating import (closed_loop_system, linearize, linearize_plant, plant_system, trim,
                        trim_plant)
from .points import frozen_scenario

__all__ = ["plant_system", "closed_loop_system", "trim_plant", "trim", "linearize_plant",
           "linearize", "jacobian", "frozen_scenario"]
