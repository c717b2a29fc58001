"""One episode of a sampled-data loop stepped from outside, one sample per step.

The loop is the scenario's, its two controllers replaced by the external ones of
:mod:`fwmav.controllers.external`; everything else is the compiled sampled-data machinery of
:mod:`fwmav.closed_loop.sampled`, as :func:`fwmav.simulate` runs it: the sensors on the
delayed state with the disturbance's Taylor polynomial (``_measure``), the command held
over the period while adaptive Dormand–Prince integrates the plant and its actuators, the
guard (``_advance``). A step is one compiled call (:func:`step_episode`): the action made a
command, the period, the next measurement made the observation, and the true tracking
errors the reward needs. It is called through its compiled entry point, without numba
typing its arguments again (:func:`fwmav.closed_loop.sampled._entry`).

Nothing here uses gymnasium; :mod:`fwmav.envs.env` wraps it.
"""
import numpy as np
from numba import cfunc, njit

from ..closed_loop import dynamics
from ..closed_loop.control import reference
from ..closed_loop.layout import P_PLANT_BREAK, PLANT_SIZE
from ..closed_loop.sampled import _buffers, _entry, drive
from ..engine.common import SUCCESS
from ..errors import ConfigError
from ..interrupt import compiled_code
from ..status import Outcome

#: What :func:`step_episode` returns for an action with a non-finite entry (nothing is run).
INVALID_ACTION = int(Outcome.INVALID_INPUT)

#: The observation: the measured plant state, then the references (78)-(79) at the sample.
OBSERVATION_NAMES = (
    ("roll", "pitch", "yaw", "roll_rate", "pitch_rate", "yaw_rate", "x", "y", "z",
     "vx", "vy", "vz")
    + tuple(f"{a}_ref{d}" for d in ("", "_rate", "_acc") for a in ("roll", "pitch", "yaw"))
    + tuple(f"{a}_ref{d}" for d in ("", "_rate", "_acc") for a in ("x", "y", "z")))
OBSERVATION_SIZE = len(OBSERVATION_NAMES)
#: Integrator steps allowed per sample period.
MAX_STEPS = 100_000


def _not_recorded(t, x, p, dx, sig, work):
    pass


#: In the place of the loop's plant for the recorder (``plant()``, which the sampled-data
#: driver evaluates at the recorded samples): an episode records nothing, and the loop's plant
#: compiled once more for it would only cost time. It writes nothing (``sig`` holds the
#: command the driver holds next).
NOT_RECORDED = cfunc(dynamics.EVALUATE_SIGNATURE, cache=True, error_model="numpy")(_not_recorded)


@njit(cache=True, error_model="numpy")
def _observe(t, p, y, x, obs, err):
    """The observation at ``t`` (the measurement ``y`` and the references) into ``obs``;
    the true errors ``x − ref`` of the angles and the position into ``err``. Returns
    ``|e_q|²`` and ``|e_p|²``."""
    att, pos = reference(t, p, 0), reference(t, p, 3)
    for i in range(PLANT_SIZE):
        obs[i] = y[i]
    eq, ep = 0.0, 0.0
    for i in range(3):
        for j in range(3):
            obs[12 + 3 * j + i] = att[j][i]
            obs[21 + 3 * j + i] = pos[j][i]
        err[i] = x[i] - att[0][i]
        err[3 + i] = x[6 + i] - pos[0][i]
        eq += err[i] * err[i]
        ep += err[3 + i] * err[3 + i]
    return eq, ep


@njit(cache=True, error_model="numpy")
def step_episode(k, action, hover, scale, command, period, n_samples, x0, p, noise, delay,
                 controls, senses, plants, rhs_helds, guard, controller_end, rtol, atol,
                 max_steps, b, obs, err):
    """Step ``k``: the command ``hover + scale ⊙ clip(action, −1, 1)`` (the first
    ``action.size`` of the six, the others at hover) held over the period, then the
    observation and true errors at ``t_{k+1}``; ``k = -1``: the observation at ``t_0``.

    The loop's compiled functions come in typed lists of one (:func:`held`): numba unboxes
    such a list in about 1 µs, a compiled function passed itself in about 10.

    Returns ``(status, t, |e_q|², |e_p|², mean of the clipped action squared)``; an action
    with a non-finite entry runs nothing and returns :data:`INVALID_ACTION`.
    """
    return step_one(k, action, hover, scale, command, period, n_samples, x0, p, noise, delay,
                    controls[0], senses[0], plants[0], rhs_helds[0], guard, controller_end,
                    rtol, atol, max_steps, b, obs, err)


@njit(cache=True, error_model="numpy", inline="always")
def step_one(k, action, hover, scale, command, period, n_samples, x0, p, noise, delay,
             control, sense, plant, rhs_held, guard, controller_end, rtol, atol, max_steps,
             b, obs, err):
    """:func:`step_episode` on the loop's compiled functions themselves (what a batch of
    episodes calls for each, :mod:`fwmav.envs.vector`)."""
    for i in range(action.size):
        if not np.isfinite(action[i]):
            return INVALID_ACTION, np.nan, np.nan, np.nan, np.nan
    effort = 0.0
    for i in range(command.size):
        command[i] = hover[i]
        if i < action.size:
            a = min(max(action[i], -1.0), 1.0)
            command[i] += scale[i] * a
            effort += a * a
    effort /= action.size
    status, t = drive(k, command, period, n_samples, n_samples, x0, p, noise, delay,
                      control, sense, plant, rhs_held, guard, controller_end, rtol, atol,
                      max_steps, b)
    if status != SUCCESS:
        return status, t, np.nan, np.nan, effort
    eq, ep = _observe(t, p, b.y, b.x, obs, err)
    return status, t, eq, ep, effort


def held(function, signature):
    """A typed list holding the compiled function ``function`` of ``signature``."""
    from numba import types
    from numba.typed import List
    out = List.empty_list(types.FunctionType(signature))
    out.append(function)
    return out


class Episode:
    """The buffers and compiled functions of one episode of ``n_samples`` steps.

    Parameters
    ----------
    run : fwmav.closed_loop.build.Run
        The run of the scenario with external controllers.
    p : ndarray
        Its parameters prepared for sampled data (:func:`fwmav.simulation.sampled_parameters`).
    noise : ndarray (n_samples + 1, 12)
        Standard normal draws of the sensors at each sample.
    hover, scale : ndarray (6,)
        The command of the action 0 and the command per unit of action.
    rtol : float
        Relative tolerance of the plant's integration over each period.
    """

    def __init__(self, run, p, noise, n_samples, hover, scale, rtol, entries=None):
        from ..simulation import absolute_tolerance
        sc = run.scenario
        self.period = 1.0 / sc.sample_rate
        self.n_samples = int(n_samples)
        self.delay = int(round(sc.sensors.delay * sc.sample_rate))
        self.p, self.noise, self.x0 = p, noise, run.x0
        loop = run.loop
        from ..engine.common import RHS_INTO_SIGNATURE
        self.functions = (held(loop.control(), dynamics.CONTROL_SIGNATURE),
                          held(loop.sense(), dynamics.SENSE_SIGNATURE),
                          # the plant itself where the loop asks it for its next jump
                          held(loop.plant() if p[P_PLANT_BREAK + 1] else NOT_RECORDED,
                               dynamics.EVALUATE_SIGNATURE),
                          held(loop.held_rhs(), RHS_INTO_SIGNATURE), dynamics.guard)
        self.controller_end = run.controller_end
        self.rtol, self.atol = float(rtol), absolute_tolerance(run, rtol)
        self.hover, self.scale = hover, scale
        self.command = np.zeros(6)
        self.obs, self.err = np.zeros(OBSERVATION_SIZE), np.zeros(6)
        with compiled_code():
            self.b = _buffers(self.x0, p, self.n_samples, self.n_samples, self.delay)
        self.k = 0
        #: the compiled entry points, shared by the episodes of one environment
        self.entries = entries if entries is not None else {}

    @property
    def state(self):
        """The true plant state now (a view)."""
        return self.b.x[:PLANT_SIZE]

    def _call(self, function, args):
        entry = self.entries.get(function.__name__)
        if entry is None:
            with compiled_code():
                out = function(*args)
            self.entries[function.__name__] = _entry(function, args)
            return out
        return entry(*args)

    def start(self):
        """Sample 0; see :func:`step_episode` (observation in ``obs``, errors in ``err``)."""
        return self._step(-1, np.zeros(1))

    def step(self, action):
        """One period under ``action`` (float64, C-contiguous); see :func:`step_episode`."""
        out = self._step(self.k, action)
        if out[0] == INVALID_ACTION:
            raise ConfigError(f"action {np.round(action, 6).tolist()} has a non-finite entry: "
                              f"each must be a number (it is clipped to [-1, 1])")
        self.k += 1
        return out

    def _step(self, k, action):
        control, sense, plant, rhs_held, guard = self.functions
        return self._call(step_episode, (
            k, action, self.hover, self.scale, self.command, self.period, self.n_samples,
            self.x0, self.p, self.noise, self.delay, control, sense, plant, rhs_held, guard,
            self.controller_end, self.rtol, self.atol, MAX_STEPS, self.b, self.obs, self.err))
