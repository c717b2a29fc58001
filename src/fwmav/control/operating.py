"""Trim and linearise the vehicle and the closed loops (docs/control.md).

- :func:`plant_system`, :func:`closed_loop_system`: ``control.NonlinearIOSystem`` objects;
- :func:`trim_plant`, :func:`trim`: operating points (``control.OperatingPoint``);
- :func:`linearize_plant`, :func:`linearize`: ``control.StateSpace`` there.

Names are those of the time series: states ``roll`` … ``yaw``, ``roll_rate`` …
``yaw_rate``, ``x`` … ``z``, ``vx`` … ``vz``, then each component's states as recorded
(``position.observer[0]``, ``attitude.weights[17]``, ``actuator.lag[2]``); inputs
``u_roll`` … ``u_z`` (commands), ``d_roll`` … ``d_z`` (disturbance), ``roll_ref`` …
``z_ref`` (reference); outputs ``e_*``, ``u_*``, … .
"""
from dataclasses import replace

import numpy as np

from ..closed_loop.layout import PLANT_SIZE
from ..components.registry import component_name, load
from ..errors import ConfigError
from ..vehicle.kinematics import rotation_body_from_inertial
from . import newton, points
from .iosystem import python_control, state_space, system

#: The scenario whose vehicle side (rigid body, ideal actuators, no disturbance model)
#: is "the plant" unless another is given: its controllers are not used.
PLANT_SCENARIO = "paper-pd"


def _name(*parts):
    """A system name from ``parts`` (python-control refuses '.' in names)."""
    return "-".join(str(p) for p in parts).replace(".", "_")


def _resolve(scenario, vehicle):
    from ..simulation import _as_scenario, _as_vehicle
    scenario = _as_scenario(scenario)
    return scenario, _as_vehicle(scenario.vehicle if vehicle is None else vehicle)


def _vehicle_loop(vehicle, scenario, attitude, position):
    scenario, vehicle = _resolve(PLANT_SCENARIO if scenario is None else scenario, vehicle)
    held = points.frozen_scenario(scenario, "hover")
    pose = np.concatenate([np.broadcast_to(np.asarray(attitude, float), (3,)),
                           np.broadcast_to(np.asarray(position, float), (3,))])
    at_rest = np.concatenate([pose[:3], np.zeros(3), pose[3:], np.zeros(3)])
    return points.vehicle_function(replace(held, initial=at_rest), vehicle)


def plant_system(vehicle, scenario=None, name=None):
    """The vehicle as a ``control.NonlinearIOSystem``: states ``roll`` … ``vz`` (and those
    of the scenario's actuators, plant and disturbance model), inputs the commands
    ``u_roll`` … ``u_z`` (body torques, N m; body forces, N) and the disturbance ``d_roll``
    … ``d_z`` (torques of (3), N m; inertial forces of (61), N), outputs the states.

    ``scenario`` (a name, path or Scenario; default ``paper-pd``) gives the vehicle side:
    its plant, actuators and disturbance model, without its exogenous disturbance.
    """
    fn = _vehicle_loop(vehicle, scenario, 0.0, 0.0)
    return system(fn, name=name or _name(fn.run.vehicle.name, "plant"))


def closed_loop_system(scenario, vehicle=None, at=None, outputs=points.CLOSED_LOOP_OUTPUTS,
                       name=None):
    """The continuous-time closed loop of ``scenario`` on ``vehicle`` as a
    ``control.NonlinearIOSystem``: every state of the run (plant, controllers with their
    observers and adaptation, actuators, …) by its recorded name.

    Inputs: the disturbance ``d_roll`` … ``d_z`` and the reference ``roll_ref`` …
    ``z_ref``, added to the scenario's. Outputs: ``outputs`` (default the tracking errors
    ``e_*`` and the commands ``u_*``; any time-series name).

    ``at=None``: the scenario as it runs, a system of time (its references (78)–(79) and
    disturbance (80)); ``at="hover"`` or a time ``t`` (s): held there
    (:func:`fwmav.control.points.frozen_scenario`), a system without time.
    """
    scenario, vehicle = _resolve(scenario, vehicle)
    held = scenario if at is None else points.frozen_scenario(scenario, at)
    return system(points.closed_loop_function(held, vehicle, outputs),
                  name=name or _name(scenario.name, vehicle.name))


def _operating_point(solution):
    ct = python_control()
    return ct.OperatingPoint(solution.states, solution.inputs, solution.outputs,
                             result=solution)


def _plant_solution(vehicle, attitude, position, scenario):
    fn = _vehicle_loop(vehicle, scenario, attitude, position)
    x0 = fn.x0.copy()
    free_states = np.arange(x0.size) >= PLANT_SIZE      # actuator, plant states: settle
    free_inputs = np.isin(fn.input_names, points.COMMAND_INPUTS)
    u0 = np.zeros(len(fn.input_names))          # from the force that holds the weight
    weight = np.array([0.0, 0.0, -fn.run.vehicle.mass * fn.run.vehicle.gravity])
    u0[3:6] = rotation_body_from_inertial(x0[:3]) @ weight
    return fn, newton.solve(fn, 0.0, x0, u0, free_states, free_inputs)


def trim_plant(vehicle, attitude=(0.0, 0.0, 0.0), position=(0.0, 0.0, 0.0), scenario=None):
    """The commands that hold the vehicle at rest at ``attitude`` (rad) and ``position``
    (m), without disturbance: a ``control.OperatingPoint`` of :func:`plant_system`
    (``result`` holds the remaining rates and the iterations). At hover the force is
    ``−m g`` along the body z axis (z points down, (61))."""
    return _operating_point(_plant_solution(vehicle, attitude, position, scenario)[1])


def linearize_plant(vehicle, attitude=(0.0, 0.0, 0.0), scenario=None):
    """The vehicle linearised at rest at ``attitude`` (default: level hover), under the
    trim commands: a ``control.StateSpace`` with the names of :func:`plant_system`.

    At hover its input matrix is ``I_p⁻¹`` on the rate rows (commanded and disturbance
    torques) and ``R_IB/m = I/m`` on the velocity rows (body forces); the inertial
    disturbance forces enter there as ``I/m``.
    """
    fn, solution = _plant_solution(vehicle, attitude, (0.0, 0.0, 0.0), scenario)
    return state_space(fn, 0.0, solution.states, solution.inputs,
                       name=_name(fn.run.vehicle.name, "plant", "linearized"))


def _closed_loop_solution(scenario, vehicle, at, outputs):
    if at is None:
        raise ConfigError("a closed loop has operating points only held at a point: "
                          "at='hover' or a time on the reference (s)")
    scenario, vehicle = _resolve(scenario, vehicle)
    plant = load(scenario.plant_model, "plant")
    if getattr(plant, "needs_wingbeat_sampling", False):
        name = component_name(scenario.plant_model, "plant")
        hint = (" Trim and linearise its averaged counterpart: plant.model = "
                "\"flapping-averaged\"" if name == "flapping" else "")
        raise ConfigError(f"the {name} plant has no operating point: its wrench follows the "
                          f"phase of the wingbeat.{hint}")
    fn = points.closed_loop_function(points.frozen_scenario(scenario, at), vehicle, outputs)
    n, m = fn.x0.size, len(fn.input_names)
    return fn, newton.solve(fn, 0.0, fn.x0, np.zeros(m), np.ones(n, bool), np.zeros(m, bool))


def trim(scenario, vehicle=None, at="hover", outputs=points.CLOSED_LOOP_OUTPUTS):
    """The equilibrium of the closed loop held at ``at`` (``"hover"`` or a time on the
    reference, s), without disturbance: a ``control.OperatingPoint`` of
    :func:`closed_loop_system` with the same ``at`` (every state: plant, observers,
    weights, …)."""
    return _operating_point(_closed_loop_solution(scenario, vehicle, at, outputs)[1])


def linearize(scenario, vehicle=None, at="hover", outputs=points.CLOSED_LOOP_OUTPUTS):
    """The closed loop of ``scenario`` on ``vehicle`` linearised at its equilibrium held at
    ``at``: a ``control.StateSpace``.

    ``at="hover"``: the reference at its offsets (for the paper's, level hover at the
    origin); ``at=t`` (s): the reference's value at ``t``, held (rates zero). The states,
    inputs (``d_*``, ``*_ref``) and outputs are those of :func:`closed_loop_system`.
    """
    fn, solution = _closed_loop_solution(scenario, vehicle, at, outputs)
    label = at if isinstance(at, str) else f"t={at:g}s"
    return state_space(fn, 0.0, solution.states, solution.inputs,
                       name=_name(fn.run.scenario.name, fn.run.vehicle.name, label))


__all__ = ["plant_system", "closed_loop_system", "trim_plant", "trim", "linearize_plant",
           "linearize"]
