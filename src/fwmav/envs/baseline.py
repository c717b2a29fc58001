"""The paper's model-based controller as a policy acting through the environment.

:class:`ModelBasedPolicy` flies the episode's scenario's own controllers — by default the
model-based attitude control (18) with its disturbance observer (12)-(13) and the position
control (73) with its observer (67)-(69), on the flapping plant (73) realised by thrust and
tilt — on the measurement in the observation. They are the compiled controllers of the
scenario's own loop (``control_values`` of :mod:`fwmav.closed_loop.compose`), with their
states on arrays of the policy's, advanced by forward Euler at the sample rate as in
:mod:`fwmav.closed_loop.sampled`, and starting from the first measurement. Their command
becomes the normalised action (:class:`fwmav.envs.tasks.Actions`), on the flapping plant
through the allocation the plant would otherwise make (:func:`fwmav.vehicle.flapping.plant.
allocate`), on the motor-driven wings through their allocation in volts
(:func:`fwmav.vehicle.flapping.motor.allocate_voltage`). With the same sensor noise that is
the loop :func:`fwmav.simulate` runs; a test checks it without noise.

>>> env = FwmavEnv("hover")                                  # doctest: +SKIP
>>> policy = ModelBasedPolicy(env)                           # doctest: +SKIP
>>> total, steps, info = run_episode(env, policy, seed=0)    # doctest: +SKIP
"""
from dataclasses import replace

import numpy as np

from ..closed_loop.layout import PLANT_SIZE
from ..interrupt import compiled_code


def _kinematics_allocation():
    from ..vehicle.flapping.plant import allocate
    return allocate


def _voltage_allocation():
    from ..vehicle.flapping.motor import allocate_voltage
    return allocate_voltage


#: The plant's own compiled allocation, ``allocate(u, hover, inverse, limits)``, of each
#: plant whose actions are not torques and forces.
ALLOCATIONS = {"flapping": _kinematics_allocation, "flapping-motor": _voltage_allocation}


class ModelBasedPolicy:
    """The scenario's controllers as a policy: ``policy(obs) -> action``.

    Call :meth:`reset` after each ``env.reset()``: the next call reads the episode's
    scenario and the nominal vehicle (all the controllers are told) and starts the
    controllers' states from that observation's measurement, as a scenario's start from
    its initial state. The references are the scenario's at the policy's own clock
    (``k T``), the same as in the observation.
    """

    def __init__(self, env):
        self.env = env.unwrapped
        self.reset()

    def reset(self):
        """Forget the episode."""
        self._run = None
        self._k = 0

    def _start(self, obs):
        from ..closed_loop.build import build_run
        env = self.env
        scenario = replace(env.scenario, initial=np.array(obs[0:PLANT_SIZE], dtype=float))
        run = build_run(scenario, env.vehicle)
        self._run, self._x, self._p = run, run.x0.copy(), run.p.copy()
        self._dx = np.zeros(run.x0.size)
        self._control, self._entry = run.loop.control_values, None
        self._allocation = None
        if env.plant in ALLOCATIONS:
            from ..closed_loop.build import component_context
            from ..components.registry import load
            plant = load(scenario.components[3], "plant")
            values = plant.values(scenario.plant_table,
                                  component_context(scenario, env.vehicle, "plant"))
            self._allocation = tuple(np.asarray(values[n], dtype=float)
                                     for n in ("hover", "inverse", "limits"))
            self._allocate = ALLOCATIONS[env.plant]()

    def command(self, obs):
        """The six commands (torques N m, forces N) of the controllers on ``obs``."""
        if self._run is None:
            self._start(obs)
        y = np.array(obs[0:PLANT_SIZE], dtype=float)
        args = (self._k * self.env.period, y, self._x, self._p, self._dx)
        if self._entry is None:     # then its compiled entry point, without typing again
            from ..closed_loop.sampled import _entry
            with compiled_code():
                u, _ = self._control(*args)
            self._entry = _entry(self._control, args)
        else:
            u, _ = self._entry(*args)
        end = self._run.controller_end
        self._x[PLANT_SIZE:end] += self.env.period * self._dx[PLANT_SIZE:end]
        self._k += 1
        return u

    def __call__(self, obs):
        """The normalised action (not clipped) for the observation ``obs``."""
        u = self.command(obs)
        if self._allocation is not None:
            with compiled_code():
                u = np.array([*self._allocate(u, *self._allocation), 0.0, 0.0])
        return self.env.actions.action(u)


def run_episode(env, policy, seed=None):
    """Fly one episode of ``env`` with ``policy`` (with ``reset()`` if it has one); returns
    ``(return, steps, last info)``."""
    obs, info = env.reset(seed=seed)
    if hasattr(policy, "reset"):
        policy.reset()
    total, steps, done = 0.0, 0, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        steps += 1
        done = terminated or truncated
    return total, steps, info
