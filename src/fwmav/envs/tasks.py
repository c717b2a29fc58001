"""The tasks, their rewards and terminations, and what a normalised action commands.

**Tasks.** ``hover``: hold the origin from a random offset, at rest, under the scenario's
disturbances. ``track``: follow the scenario's references (78)-(79). Each has a default
scenario per plant (:data:`TASKS`); any sampled-data scenario may be given instead.

**Actions** lie in ``[−1, 1]^n`` (clipped there), ``0`` is the nominal hover:

- ``rigid`` (6): ``u = u_h + S a`` with ``u_h = (0, 0, 0, 0, 0, −m g)`` and
  ``S = diag(τ_s, f_s)``: the torques (N m) in units of ``τ_s,i = m g r_i``, the weight
  on the arm of the body's radius of gyration ``r_i = √(I_ii / m)``, and the body forces
  (N, z down) in units of the weight ``f_s = m g``; ``a_z = −1`` doubles the thrust.
- ``flapping`` (4): the kinematic commands ``k = (Φ, ΔΦ, φ0, s) = k_h + S_k a`` with
  ``k_h = (Φ_h, 0, 0, 0)`` the hover kinematics and ``S_k,i`` what makes, to first order
  at hover, the same thrust or torque as a unit action on the rigid body:
  ``S_k = (m g / B_00, τ_s,1 / B_11, τ_s,2 / B_22, τ_s,3 / B_33)`` with ``B`` the
  allocation's sensitivity (:func:`fwmav.vehicle.flapping.allocation.identify`). The
  plant holds them within its stroke and split-cycle limits.
- ``flapping-motor`` (4): the drive commands of the motor-driven wings
  ``v = (V_a, ΔV, V0, s) = v_h + S_v a`` (V, V, V, 1) with ``v_h = (V_h, 0, 0, 0)`` the hover
  voltage and ``S_v,i`` as ``S_k`` from the voltage allocation's sensitivity
  (:func:`fwmav.vehicle.flapping.motor_allocation.identify_motor`), each held to what its
  axis alone can reach from hover within the plant's limits (:func:`motor_reach`). The
  plant holds them within its voltage and split-cycle limits.

The normalisation uses the nominal vehicle (what the agent is told), also when the flown
vehicle is randomised.

**Reward** of a step (:class:`Reward`), from the true state at the end of the step and the
clipped action ``a`` of the step::

    r = exp(−½ (|e_p|² / ℓ_p² + |e_q|² / ℓ_q²)) · (1 − c · mean(a²))   ∈ [0, 1]

with ``e_p``, ``e_q`` the true position and attitude errors (state minus reference). It is
1 on the reference with the hover action, so an episode's return is at most its number of
steps. **Terminated** when ``|e_p| > position_limit`` or ``|e_q| > attitude_limit``, or
when the loop stops (the pitch nears ±90°, a state exceeds 1e6, the integrator fails);
**truncated** at the episode's duration.
"""
import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..errors import ConfigError

PLANTS = ("rigid", "flapping", "flapping-motor")
ACTION_NAMES = {"rigid": ("torque_roll", "torque_pitch", "torque_yaw", "force_x", "force_y",
                          "force_z"),
                "flapping": ("amplitude", "differential", "bias", "split_cycle"),
                "flapping-motor": ("voltage", "differential", "bias", "split_cycle")}


@dataclass(frozen=True)
class Task:
    """A task: its default scenario per plant, the fields it sets, those it draws."""
    name: str
    scenarios: dict
    overrides: dict = field(default_factory=dict)
    randomize: dict = field(default_factory=dict)
    duration: float = 5.0


TASKS = {
    "hover": Task(
        "hover", {"rigid": "realistic-model-based", "flapping": "flapping-hover",
                  "flapping-motor": "flapping-motor-hover"},
        overrides={"reference.attitude.amplitude": 0.0, "reference.position.amplitude": 0.0,
                   "initial.attitude_rate": 0.0, "initial.velocity": 0.0},
        randomize={"initial.attitude": {"uniform": [-0.05, 0.05], "size": 3},
                   "initial.position": {"uniform": [-0.02, 0.02], "size": 3}}),
    "track": Task("track", {"rigid": "realistic-model-based",
                            "flapping": "flapping-model-based",
                            "flapping-motor": "flapping-motor-model-based"}),
}


@dataclass(frozen=True)
class Reward:
    """The reward of a step and the limits that end an episode (see the module docstring).

    Attributes
    ----------
    position_scale, attitude_scale : float
        ``ℓ_p`` (m) and ``ℓ_q`` (rad): the errors at which the tracking factor is
        ``exp(−½)``.
    action_weight : float
        ``c`` in [0, 1]: the factor is ``1 − c`` at full action on every axis.
    position_limit, attitude_limit : float
        m and rad: an error beyond either terminates the episode.
    """
    position_scale: float = 0.05
    attitude_scale: float = 0.2
    action_weight: float = 0.2
    position_limit: float = 0.25
    attitude_limit: float = 1.0

    def __post_init__(self):
        for name in ("position_scale", "attitude_scale", "position_limit", "attitude_limit"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and value > 0 and math.isfinite(value)):
                raise ConfigError(f"Reward.{name} must be a positive number, got {value!r}")
        if not 0.0 <= self.action_weight <= 1.0:
            raise ConfigError(f"Reward.action_weight must be in [0, 1], got "
                              f"{self.action_weight!r}")

    @cached_property
    def spec(self):
        """The numbers :func:`reward_of` and :func:`beyond_limits` take: ``(ℓ_p², ℓ_q², c,
        position_limit², attitude_limit²)``."""
        return (self.position_scale ** 2, self.attitude_scale ** 2, self.action_weight,
                self.position_limit ** 2, self.attitude_limit ** 2)

    def of(self, eq2, ep2, effort):
        """The reward for ``|e_q|²``, ``|e_p|²`` and the mean squared action."""
        return reward_of(eq2, ep2, effort, self.spec)

    def outside(self, eq2, ep2):
        """True once an error is beyond its limit (or not finite)."""
        return beyond_limits(eq2, ep2, self.spec)


def reward_of(eq2, ep2, effort, spec):
    """The reward of a step (the module docstring) for ``|e_q|²``, ``|e_p|²``, the mean
    squared action and :attr:`Reward.spec`: plain arithmetic, which the batched environment
    compiles (:mod:`fwmav.envs.vector`) and a single one runs as Python."""
    return math.exp(-0.5 * (ep2 / spec[0] + eq2 / spec[1])) * (1.0 - spec[2] * effort)


def beyond_limits(eq2, ep2, spec):
    """True once an error is beyond its limit of :attr:`Reward.spec` (or not finite)."""
    return not (ep2 <= spec[3] and eq2 <= spec[4])


@dataclass(frozen=True)
class Actions:
    """What a normalised action commands: ``command = hover + scale ⊙ a`` on the first
    ``len(names)`` of the six inputs."""
    names: tuple
    hover: np.ndarray
    scale: np.ndarray

    def command(self, action):
        """The six inputs an action (clipped to [−1, 1]) commands."""
        a = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        out = self.hover.copy()
        out[:a.size] += self.scale[:a.size] * a
        return out

    def action(self, command):
        """The normalised action (not clipped) that commands ``command`` (its first
        ``len(names)`` entries)."""
        n = len(self.names)
        return (np.asarray(command, dtype=float)[:n] - self.hover[:n]) / self.scale[:n]


def torque_scale(vehicle):
    """``τ_s,i = m g √(I_ii / m)``, N m: the weight on the radius of gyration of each axis."""
    weight = vehicle.mass * vehicle.gravity
    return weight * np.sqrt(np.diag(vehicle.inertia) / vehicle.mass)


def _scale(value, default, name):
    out = np.broadcast_to(np.asarray(default if value is None else value, dtype=float),
                          (3,)).copy()
    if not (np.all(np.isfinite(out)) and np.all(out > 0)):
        raise ConfigError(f"{name} must be positive (a number or 3), got {value!r}")
    return out


def rigid_actions(vehicle, torque=None, force=None):
    """Torques and forces (:class:`Actions`); ``torque``, ``force``: the scales, N m and
    N (default :func:`torque_scale` and the weight)."""
    weight = vehicle.mass * vehicle.gravity
    scale = np.concatenate([_scale(torque, torque_scale(vehicle), "torque_scale"),
                            _scale(force, weight, "force_scale")])
    return Actions(ACTION_NAMES["rigid"], np.array([0, 0, 0, 0, 0, -weight], float), scale)


def _as_rigid(vehicle, sensitivity, torque, force):
    """The change of each of four commands that makes the rigid body's unit action of its
    axis (thrust, roll, pitch, yaw), to first order: the scale over the allocation's own
    sensitivity ``B[i, i]``."""
    rigid = rigid_actions(vehicle, torque, force)
    b = np.diag(sensitivity)
    return np.array([rigid.scale[5] / b[0], rigid.scale[0] / b[1], rigid.scale[1] / b[2],
                     rigid.scale[2] / b[3]])


def flapping_actions(vehicle, torque=None, force=None):
    """The wing kinematics (:class:`Actions`), scaled as the rigid body's actions."""
    from ..vehicle.flapping.allocation import identify
    alloc = identify(vehicle)
    scale = np.concatenate([_as_rigid(vehicle, alloc.sensitivity, torque, force), [0.0, 0.0]])
    return Actions(ACTION_NAMES["flapping"],
                   np.array([alloc.hover_amplitude, 0, 0, 0, 0, 0], float), scale)


def motor_reach(hover_voltage, voltage_limit, split_cycle_limit):
    """The largest departure from hover each drive command can take alone within the motor
    plant's limits (:func:`fwmav.vehicle.flapping.motor.within_voltage_limits`): the
    amplitude between 0 and the limit, ``min(V_h, V_lim − V_h)``; the differential
    ``2 (V_lim − V_h)`` (each wing ``V_h ± ΔV/2``); the bias ``min(V_lim / 2, V_lim − V_h)``
    (``|V0| + V_h`` within the limit, the bias within half of it); the split cycle its limit."""
    room = voltage_limit - hover_voltage
    return np.array([min(hover_voltage, room), 2.0 * room, min(0.5 * voltage_limit, room),
                     split_cycle_limit])


def motor_actions(vehicle, voltage_limit, split_cycle_limit, torque=None, force=None):
    """The drive commands of the motor-driven wings (:class:`Actions`), scaled as the rigid
    body's actions, each within :func:`motor_reach`; ``voltage_limit`` (V) and
    ``split_cycle_limit``: the scenario's ``[plant]``."""
    from ..vehicle.flapping.motor_allocation import identify_motor
    alloc = identify_motor(vehicle, voltage_limit)
    first_order = _as_rigid(vehicle, alloc.sensitivity, torque, force)
    reach = motor_reach(alloc.hover_voltage, voltage_limit, split_cycle_limit)
    scale = np.concatenate([np.minimum(np.abs(first_order), reach)
                            * np.sign(first_order), [0.0, 0.0]])
    return Actions(ACTION_NAMES["flapping-motor"],
                   np.array([alloc.hover_voltage, 0, 0, 0, 0, 0], float), scale)
