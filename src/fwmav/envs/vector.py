"""A batch of environments stepped in one compiled call, across the cores.

``gymnasium.make_vec("fwmav/Hover-v0", num_envs=N, vectorization_mode="vector_entry_point")``
(and Track, every plant) returns a :class:`FwmavVectorEnv`: ``N`` environments
(:class:`~.env.FwmavEnv`, each with its own seed, randomisation and episode) whose steps run
in one compiled call (:func:`step_batch`), a ``prange`` over the environments on numba's
threads (``NUMBA_NUM_THREADS``, default the cores). Each environment's step is the same
compiled code as a single environment's (:func:`fwmav.envs.episode.step_one`) and its reward
is computed the same way, so the episodes are bit for bit those of ``N`` single
environments with the same seeds (``reset(seed=s)`` seeds environment ``i`` with ``s + i``,
as :class:`gymnasium.vector.SyncVectorEnv` does). Episodes are reset in Python, one
environment at a time, with gymnasium's next-step autoreset (the step after an episode ends
returns that environment's first observation, reward 0 and neither flag) or, with
``autoreset_mode="SameStep"``, its same-step autoreset.

``infos`` hold, as a :class:`~gymnasium.vector.SyncVectorEnv` of the same environments
would, the arrays ``t``, ``state`` and ``error`` of every environment; ``outcome`` (and
``message``) of those whose episode ended, and ``parameters`` of those just reset, each with
its mask (``_outcome``, …).
"""
import gymnasium
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from numba import njit, prange, types
from numba.typed import List

from ..closed_loop import dynamics, faults
from ..closed_loop.layout import PLANT_SIZE
from ..closed_loop.sampled import _entry
from ..engine.common import RHS_INTO_SIGNATURE, SUCCESS
from ..errors import ConfigError
from ..interrupt import compiled_code
from ..status import Outcome
from .env import FwmavEnv
from .episode import MAX_STEPS, step_one
from .tasks import beyond_limits, reward_of

# the single environment's reward and termination, compiled for the batch
_reward_of = njit(cache=True, error_model="numpy", inline="always")(reward_of)
_beyond_limits = njit(cache=True, error_model="numpy", inline="always")(beyond_limits)


@njit(cache=True, error_model="numpy", parallel=True)
def step_batch(active, ks, actions, hover, scale, commands, periods, n_samples, x0s, ps,
               noises, delays, controls, senses, plants, rhs_helds, guard, controller_ends,
               rtol, atols, max_steps, bs, observations, errors, spec, status, times,
               rewards, terminated, truncated, obs, states, errs):
    """One step of each ``active`` environment ``i``: :func:`step_one` at its step
    ``ks[i]`` (then advanced) under ``actions[i]``, its loop's functions, parameters and
    buffers from the typed lists; its status, time, reward and termination (the single
    environment's :func:`fwmav.envs.tasks.reward_of` and ``beyond_limits``, compiled, on
    ``spec`` = :attr:`fwmav.envs.Reward.spec`), truncation (after ``n_samples`` steps),
    observation, true plant state and errors into row ``i`` of the outputs. The rows of
    the others are left as they are."""
    for m in prange(active.size):
        i = np.int64(m)          # a typed list's index (prange's is unsigned)
        if not active[i]:
            continue
        b, observation, error = bs[i], observations[i], errors[i]    # each list read once
        s, t, eq2, ep2, effort = step_one(
            ks[i], actions[i], hover, scale, commands[i], periods[i], n_samples, x0s[i],
            ps[i], noises[i], delays[i], controls[i], senses[i], plants[i], rhs_helds[i],
            guard, controller_ends[i], rtol, atols[i], max_steps, b, observation, error)
        ks[i] += 1
        status[i], times[i] = s, t
        if s == SUCCESS:
            rewards[i] = _reward_of(eq2, ep2, effort, spec)
            terminated[i] = _beyond_limits(eq2, ep2, spec)
        else:
            rewards[i], terminated[i] = 0.0, True
        truncated[i] = not terminated[i] and ks[i] >= n_samples
        for j in range(obs.shape[1]):
            obs[i, j] = observation[j]
        x = b.x
        for j in range(states.shape[1]):
            states[i, j] = x[j]
        for j in range(errs.shape[1]):
            errs[i, j] = error[j]


def _typed(signature):
    return List.empty_list(types.FunctionType(signature))


class FwmavVectorEnv(VectorEnv):
    """``num_envs`` :class:`~.env.FwmavEnv` of the same arguments, stepped as one batch
    (see the module docstring).

    Parameters
    ----------
    num_envs : int
        The environments in the batch.
    task, plant, **kwargs
        Those of :class:`~.env.FwmavEnv`, the same for every environment.
    autoreset_mode : {"NextStep", "SameStep"}
        gymnasium's :class:`~gymnasium.vector.AutoresetMode`: the step after an episode
        ends returns the next episode's first observation (reward 0, neither flag); or the
        step that ends it does, the last observation and ``info`` of the episode in
        ``infos["final_obs"]`` and ``infos["final_info"]`` (as stable-baselines3's vector
        environments and :class:`~gymnasium.vector.SyncVectorEnv` with that mode).

    ``render()`` returns a frame of each environment (with ``render_mode="rgb_array"``).
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": ["rgb_array"],
                "render_fps": 30}

    def __init__(self, num_envs=1, task="hover", plant="rigid", *,
                 autoreset_mode=AutoresetMode.NEXT_STEP, **kwargs):
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) \
                or num_envs < 1:
            raise ConfigError(f"num_envs must be a positive whole number, got {num_envs!r}")
        modes = (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP)
        try:
            mode = AutoresetMode(autoreset_mode)
        except ValueError:
            mode = None
        if mode not in modes:
            raise ConfigError(f"autoreset_mode must be one of "
                              f"{', '.join(repr(m.value) for m in modes)}, got "
                              f"{autoreset_mode!r}")
        self.same_step = mode is AutoresetMode.SAME_STEP
        self.metadata = {**self.metadata, "autoreset_mode": mode}
        kwargs.pop("max_episode_steps", None)       # make_vec's; episodes have a duration
        self.num_envs = int(num_envs)
        first = FwmavEnv(task, plant, **kwargs)
        from ..simulation import MAX_RUN_BYTES
        need = 8.0 * (first.n_steps + 1) * 12 * self.num_envs     # the episodes' sensor noise
        if need > MAX_RUN_BYTES:
            raise ConfigError(f"{self.num_envs} environments of {first.duration:g} s episodes "
                              f"would need about {need / 1024 ** 3:.3g} GiB for their sensor "
                              f"noise, more than the {MAX_RUN_BYTES / 1024 ** 3:g} GiB a run may "
                              f"take: give fewer environments or a shorter duration")
        self.envs = [first] + [FwmavEnv(task, plant, **kwargs)
                               for _ in range(self.num_envs - 1)]
        self.render_mode = first.render_mode
        self.single_observation_space = first.observation_space
        self.single_action_space = first.action_space
        self.observation_space = batch_space(first.observation_space, self.num_envs)
        self.action_space = batch_space(first.action_space, self.num_envs)
        self.observation_names, self.action_names = first.observation_names, first.action_names
        self.n_steps, self.reward_spec = first.n_steps, first.reward_spec
        self._spec = np.array(first.reward_spec.spec)
        n = self.num_envs
        self._hover, self._scale = first.actions.hover, first.actions.scale
        self._actions = np.zeros((n, len(first.action_names)))
        self._obs = np.zeros((n, first.observation_space.shape[0]))
        self._states, self._errors = np.zeros((n, PLANT_SIZE)), np.zeros((n, 6))
        self._ks = np.zeros(n, dtype=np.int64)
        self._periods = np.zeros(n)
        self._delays, self._ends = np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64)
        self._status = np.zeros(n, dtype=np.int64)
        self._times, self._rewards = np.zeros(n), np.zeros(n)
        self._terminated, self._truncated = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
        self._active = np.zeros(n, dtype=bool)
        self._autoreset = np.zeros(n, dtype=bool)
        self._started = False
        self._lists = None
        self._entry = None

    # ---- episodes ------------------------------------------------------------------------

    def _begin(self, i, obs):
        """Environment ``i`` has just been reset: its episode into the batch."""
        ep = self.envs[i]._episode
        control, sense, plant, rhs_held, _ = ep.functions
        values = (ep.command, ep.x0, ep.p, ep.noise, control[0], sense[0], plant[0],
                  rhs_held[0], ep.b, ep.obs, ep.err, ep.atol)
        if self._lists is None:
            self._lists = [List([v]) for v in values[:4]] + [
                _typed(sig) for sig in (
                    dynamics.CONTROL_SIGNATURE, dynamics.SENSE_SIGNATURE,
                    dynamics.EVALUATE_SIGNATURE, RHS_INTO_SIGNATURE)] + [
                List([v]) for v in values[8:]]
            for lst, v in zip(self._lists[4:8], values[4:8]):
                lst.append(v)
            for lst in self._lists:              # placeholders until each is reset
                for _ in range(self.num_envs - 1):
                    lst.append(lst[0])
        for lst, v in zip(self._lists, values):
            lst[i] = v
        self._ks[i], self._periods[i] = 0, ep.period
        self._delays[i], self._ends[i] = ep.delay, ep.controller_end
        self._obs[i], self._states[i], self._errors[i] = obs, ep.state, ep.err
        self._times[i], self._rewards[i] = 0.0, 0.0
        self._terminated[i] = self._truncated[i] = False

    def _reset_one(self, i, seed=None):
        obs, info = self.envs[i].reset(seed=seed)
        self._begin(i, obs)
        return info

    def reset(self, *, seed=None, options=None):
        """Reset every environment: ``seed`` an int (environment ``i`` gets ``seed + i``),
        a list of one per environment (int or None) or None."""
        if options:
            raise ConfigError(f"reset takes no options (got {sorted(map(str, options))}): "
                              f"an episode's fields are drawn by the environment's randomize")

        def whole(value):
            return isinstance(value, (int, np.integer)) and not isinstance(value, bool)

        if seed is None or whole(seed):
            seeds = [None if seed is None else int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = list(seed) if isinstance(seed, (list, tuple, np.ndarray)) else [seed]
            if not all(s is None or whole(s) for s in seeds):
                raise ConfigError(f"reset: seed must be a whole number, a list of one per "
                                  f"environment (whole numbers or None) or None, got {seed!r}")
            seeds = [None if s is None else int(s) for s in seeds]
            if len(seeds) != self.num_envs:
                raise ConfigError(f"reset: {len(seeds)} seeds for {self.num_envs} "
                                  f"environments")
        if seed is not None:
            self._np_random_seed = seed
        infos = {}
        for i, s in enumerate(seeds):
            infos = self._add_info(infos, self._reset_one(i, s), i)
        self._autoreset[:] = False
        self._started = True
        return self._obs.copy(), infos

    # ---- steps ---------------------------------------------------------------------------

    def _arguments(self):
        (commands, x0s, ps, noises, controls, senses, plants, rhs_helds, bs, observations,
         errors, atols) = self._lists
        first = self.envs[0]._episode
        return (self._active, self._ks, self._actions, self._hover, self._scale, commands,
                self._periods, self.n_steps, x0s, ps, noises, self._delays, controls, senses,
                plants, rhs_helds, dynamics.guard, self._ends, first.rtol, atols,
                MAX_STEPS, bs, observations, errors, self._spec, self._status, self._times,
                self._rewards, self._terminated, self._truncated, self._obs, self._states,
                self._errors)

    def step(self, actions):
        """One sample period of every environment under its row of ``actions``
        (``num_envs`` × the action size); those whose episode ended at the last step are
        reset instead (next-step autoreset)."""
        if not self._started:
            raise gymnasium.error.ResetNeeded("call reset() before step()")
        try:
            actions = np.asarray(actions, dtype=float)
        except (TypeError, ValueError):
            raise ConfigError(f"actions: expected numbers, a row per environment, got "
                              f"{actions!r:.80}") from None
        if actions.shape != self._actions.shape:
            raise ConfigError(f"actions: expected shape {self._actions.shape} (a row of "
                              f"numbers in [-1, 1] per environment), got {actions.shape}")
        resets = np.flatnonzero(self._autoreset)
        if not np.isfinite(actions).all():
            bad = ~np.isfinite(actions).all(axis=1) & ~self._autoreset
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                raise ConfigError(f"actions: row {i} {np.round(actions[i], 6).tolist()} has "
                                  f"a non-finite entry: each must be a number (it is clipped "
                                  f"to [-1, 1])")
        infos = {}
        for i in resets:            # reward 0, neither flag: set by _begin
            infos = self._add_info(infos, {"parameters": self._reset_one(i)["parameters"]}, i)
        self._actions[:] = actions
        np.logical_not(self._autoreset, out=self._active)
        args = self._arguments()
        if self._entry is None:
            with compiled_code():
                step_batch(*args)
            self._entry = _entry(step_batch, args)
        else:
            # without compiled_code(), as FwmavEnv.step: a Ctrl-C is raised when it returns
            self._entry(*args)
        out = (self._obs.copy(), self._rewards.copy(), self._terminated.copy(),
               self._truncated.copy())
        n = self.num_envs
        infos["t"], infos["_t"] = self._times.copy(), np.ones(n, dtype=bool)
        infos["state"], infos["_state"] = self._states.copy(), np.ones(n, dtype=bool)
        infos["error"], infos["_error"] = self._errors.copy(), np.ones(n, dtype=bool)
        ended = self._terminated | self._truncated
        for i in np.flatnonzero(ended):
            self.envs[i]._done = True
            final = self._outcome(i)
            if not self.same_step:
                infos = self._add_info(infos, final, i)
                continue
            final = {"t": infos["t"][i], "state": infos["state"][i].copy(),
                     "error": infos["error"][i].copy(), **final}
            infos = self._add_info(infos, {"final_obs": out[0][i].copy(),
                                           "final_info": final}, i)
            reset = self._reset_one(i)
            out[0][i] = self._obs[i]
            infos["t"][i], infos["state"][i], infos["error"][i] = \
                reset["t"], reset["state"], reset["error"]
            infos = self._add_info(infos, {"parameters": reset["parameters"]}, i)
        if not self.same_step:
            self._autoreset[:] = ended
        if self.render_mode is not None:
            for env, k in zip(self.envs, self._ks):
                env._episode.k = int(k)
                if env._view is not None:
                    env._view.record(env._episode.state, env._episode.obs)
        return (*out, infos)

    def _outcome(self, i):
        status = int(self._status[i])
        if status == SUCCESS:
            return {"outcome": "error_limit" if self._terminated[i] else "ok"}
        env = self.envs[i]
        info = {"outcome": Outcome(status).label}
        fault = faults.failure(env._run, env._episode.p)
        if fault is not None:
            info["outcome"], info["message"] = fault[0].label, fault[2]
        return info

    def render(self):
        """A frame of each environment (see :meth:`fwmav.envs.FwmavEnv.render`)."""
        if self.render_mode is None:
            return None
        if not self._started:
            raise gymnasium.error.ResetNeeded("call reset() before render()")
        for env, k in zip(self.envs, self._ks):
            env._episode.k = int(k)
        return tuple(env.render() for env in self.envs)

    def close_extras(self, **kwargs):
        for env in self.envs:
            env.close()

