"""The gymnasium environment: a scenario's sampled-data loop with an agent as its controller.

See :mod:`fwmav.envs` for the registered ids and docs/envs.md for the spaces, rewards,
terminations and randomisation.
"""
import gymnasium
import numpy as np
from gymnasium import spaces

from ..closed_loop import faults
from ..errors import ConfigError
from ..status import Outcome
from .episode import OBSERVATION_NAMES, OBSERVATION_SIZE, Episode
from .tasks import PLANTS, TASKS, Reward, flapping_actions, motor_actions, rigid_actions

#: Bounds of the observation space: the state limit beyond which a run is called diverged.
OBSERVATION_BOUND = 1e6


class FwmavEnv(gymnasium.Env):
    """A task on a scenario's closed loop, the agent in the place of its two controllers.

    Each step is one sample period of the scenario's sampled-data loop (``[control]
    sample_rate``; one wingbeat on the flapping plants): the action is held (zero-order
    hold) while the plant, its actuators and the disturbances are integrated, and the
    observation is what the scenario's sensors measure at the next sample (noise, delay,
    wingbeat average), never the true state, which is in ``info["state"]``.

    Parameters
    ----------
    task : {"hover", "track"}
        Hold the origin from a random offset, or follow the references (78)-(79)
        (:data:`fwmav.envs.tasks.TASKS`).
    plant : {"rigid", "flapping", "flapping-motor"}
        Actions are torques and forces on the averaged rigid body (6), the wing
        kinematics (amplitude, differential, bias, split cycle) of the flapping plant (4),
        or the drive voltages (amplitude, differential, bias, split cycle) of the
        motor-driven wings (4); normalised to [−1, 1] (:mod:`fwmav.envs.tasks`).
    scenario : str or path, optional
        A sampled-data scenario (name or TOML path); default: the task's for the plant.
    vehicle : str, path or Vehicle, optional
        The vehicle flown; default: the scenario's.
    overrides : dict, optional
        Fields of the scenario set for every episode, by dotted name (as ``--param``).
    randomize : dict or path, optional
        Distributions drawn per episode, in the sweep's format
        (:mod:`fwmav.envs.randomize`); added to the task's (hover: the initial offset),
        replacing a task's distribution of the same field.
    duration : float, optional
        s; the episode is truncated after ``round(duration · sample_rate)`` steps
        (default 5 s).
    reward : Reward, optional
        The reward's scales and the termination limits (:class:`fwmav.envs.tasks.Reward`).
    torque_scale, force_scale : float or 3 floats, optional
        N m and N per unit of action (default: :func:`fwmav.envs.tasks.torque_scale` and
        the weight).
    rtol : float, optional
        Tolerance of the plant's integration over a period (default: the scenario's).
    render_mode : {None, "rgb_array"}
        ``"rgb_array"``: :meth:`render` returns the 3-D view of ``fwmav animate``
        (:mod:`fwmav.analysis.scene`) of the true state, its path in the episode and the
        reference, 480 x 360 pixels (:mod:`fwmav.envs.render`).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, task="hover", plant="rigid", *, scenario=None, vehicle=None,
                 overrides=None, randomize=None, duration=None, reward=None,
                 torque_scale=None, force_scale=None, rtol=None, render_mode=None):
        from .setup import EpisodeSource
        if task not in TASKS:
            raise ConfigError(f"unknown task {task!r}: give one of {', '.join(TASKS)}")
        if plant not in PLANTS:
            raise ConfigError(f"unknown plant {plant!r}: give one of {', '.join(PLANTS)}")
        if render_mode not in (None, "rgb_array"):
            raise ConfigError(f"render_mode: FwmavEnv renders 'rgb_array' frames (or none), "
                              f"got {render_mode!r}")
        self.task, self.plant, self.render_mode = TASKS[task], plant, render_mode
        self._view = None
        self.source = EpisodeSource(self.task, plant, scenario, vehicle, overrides, randomize)
        base = self.source.base
        self.vehicle = self.source.nominal
        self.reward_spec = Reward() if reward is None else reward
        if not isinstance(self.reward_spec, Reward):
            raise ConfigError(f"reward must be a fwmav.envs.Reward, got "
                              f"{type(reward).__name__}")
        if plant == "flapping-motor":
            table = base.plant_table
            self.actions = motor_actions(self.vehicle, table.voltage_limit,
                                         table.split_cycle_limit, torque_scale, force_scale)
        else:
            make = flapping_actions if plant == "flapping" else rigid_actions
            self.actions = make(self.vehicle, torque_scale, force_scale)
        self.period = 1.0 / base.sample_rate
        self.duration = self.task.duration if duration is None else duration
        steps = self.duration * base.sample_rate if _number(self.duration) else -1.0
        if not steps >= 0.5 or abs(steps - round(steps)) > 1e-6 * steps:
            raise ConfigError(f"duration must be a positive whole number of sample periods "
                              f"({self.period:g} s), got {duration!r}")
        self.n_steps = int(round(steps))
        from ..simulation import MAX_RUN_BYTES
        need = 8.0 * (self.n_steps + 1) * 12        # the episode's sensor noise, drawn at reset
        if need > MAX_RUN_BYTES:
            raise ConfigError(f"an episode of {self.duration:g} s at {base.sample_rate:g} Hz "
                              f"would need about {need / 1024 ** 3:.3g} GiB for its sensor "
                              f"noise, more than the {MAX_RUN_BYTES / 1024 ** 3:g} GiB a run may "
                              f"take: give a shorter duration")
        self.rtol = base.rtol if rtol is None else rtol
        if not (_number(self.rtol) and 1e-13 <= self.rtol < 1):
            raise ConfigError(f"rtol must be in [1e-13, 1), got {rtol!r}")
        n = len(self.actions.names)
        self.action_space = spaces.Box(-1.0, 1.0, (n,), np.float32)
        self.observation_space = spaces.Box(-OBSERVATION_BOUND, OBSERVATION_BOUND,
                                            (OBSERVATION_SIZE,), np.float64)
        self.observation_names, self.action_names = OBSERVATION_NAMES, self.actions.names
        self.scenario = base
        self._action = np.zeros(n)
        self._entries = {}
        self._episode = None
        self._done = True

    def reset(self, *, seed=None, options=None):
        """Draw the episode's fields and sensor noise from ``np_random``, build its loop and
        return the first measurement; ``info`` holds the true state and the drawn fields.
        There are no ``options``: an episode's fields are drawn as the environment was made
        (``randomize``)."""
        if options:
            raise ConfigError(f"reset takes no options (got {sorted(map(str, options))}): "
                              f"an episode's fields are drawn by the environment's randomize")
        super().reset(seed=seed)
        self.scenario, vehicle, run, drawn = self.source.draw(self.np_random)
        self._run = run
        from ..simulation import sampled_parameters
        noise = self.np_random.standard_normal((self.n_steps + 1, 12))
        self._episode = Episode(run, sampled_parameters(run), noise, self.n_steps,
                                self.actions.hover, self.actions.scale, self.rtol,
                                self._entries)
        self.flown_vehicle = vehicle
        self._episode.start()
        self._done = False
        if self._view is not None:
            self._view.reset()
            self._view.record(self._episode.state, self._episode.obs)
        return self._episode.obs.copy(), {"t": 0.0, "state": self._episode.state.copy(),
                                          "error": self._episode.err.copy(),
                                          "parameters": drawn}

    def step(self, action):
        """One sample period under ``action``; see docs/envs.md for the reward and the
        terminations."""
        if self._done:
            raise gymnasium.error.ResetNeeded("the episode has ended (or not begun): call "
                                              "reset() before step()")
        if np.shape(action) != self._action.shape:
            raise ConfigError(f"action: expected shape {self._action.shape} (numbers in "
                              f"[-1, 1]), got shape {np.shape(action)}")
        try:
            self._action[:] = action
        except (TypeError, ValueError):
            raise ConfigError(f"action: expected numbers, got {action!r:.80}") from None
        ep = self._episode
        status, t, eq2, ep2, effort = ep.step(self._action)
        info = {"t": t, "state": ep.state.copy(), "error": ep.err.copy()}
        if status != 0:
            reward, terminated, outcome = 0.0, True, Outcome(status).label
            fault = faults.failure(self._run, ep.p)     # a component's law that failed
            if fault is not None:
                outcome, info["message"] = fault[0].label, fault[2]
        else:
            reward = self.reward_spec.of(eq2, ep2, effort)
            terminated = self.reward_spec.outside(eq2, ep2)
            outcome = "error_limit" if terminated else "ok"
        if self._view is not None:
            self._view.record(ep.state, ep.obs)
        truncated = not terminated and ep.k >= self.n_steps
        if terminated or truncated:
            self._done = True
            info["outcome"] = outcome
        return ep.obs.copy(), reward, terminated, truncated, info

    def render(self):
        """The view of the vehicle now, an RGB array (height, width, 3), with
        ``render_mode="rgb_array"``; None without a render mode."""
        if self.render_mode is None:
            return None
        if self._episode is None:
            raise gymnasium.error.ResetNeeded("call reset() before render()")
        if self._view is None:
            from .render import View
            self._view = View(self.vehicle, self.period)
            self._view.record(self._episode.state, self._episode.obs)
        return self._view.frame(self._episode.state, self._episode.obs,
                                self._episode.k * self.period)

    def close(self):
        self._view = None
        super().close()


def _number(value):
    return isinstance(value, (int, float, np.floating)) and not isinstance(value, bool) \
        and np.isfinite(value)


def make_env(task="hover", plant="rigid", **kwargs):
    """A :class:`FwmavEnv` (a picklable factory for vector environments)."""
    return FwmavEnv(task, plant, **kwargs)


