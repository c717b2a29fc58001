"""Run a scenario on a vehicle: build the run (:mod:`.closed_loop.build`), integrate, record.

>>> from fwmav import simulate
>>> result = simulate("paper-model-based", "hummingbird-robot")   # doctest: +SKIP
>>> result["e_roll"]                                               # doctest: +SKIP
"""
import math
import numbers
import os
from dataclasses import replace

import numpy as np

from .analysis import lost as lost_vehicle
from .closed_loop import dynamics, faults
from .closed_loop.build import (STATE_LIMIT, Run, build_run, component_context,  # noqa: F401
                                python_controllers, state_count)
from .closed_loop.layout import (DQ, DQT, P_DISTURBANCE, P_GUSTS, P_HOLD_EVERY,
                                 P_TAYLOR_EVERY, P_TAYLOR_ORDER, PLANT_SIZE, Q, QT,
                                 TAYLOR_MAX_ORDER, blocks_start, gust_offset)
from .components.base import is_compiled
from .components.registry import load
from .disturbances import smooth_omega_max, taylor_span
from .engine import radau as engine
from .engine.result import SIGNAL_NAMES, SimulationResult
from .errors import ComponentError, ConfigError
from .interrupt import compiled_code
from .closed_loop.control import SIG_D, SIG_D_HAT, SIG_REF, SIG_U, SIG_U_CMD, SIGNALS
from .scenarios.model import Scenario, load_scenario
from .status import Outcome, describe
from .vehicle.model import Vehicle, load_vehicle


def _as_scenario(s):
    if isinstance(s, Scenario):
        return s
    if isinstance(s, (str, os.PathLike)):
        return load_scenario(s)
    raise ConfigError(f"scenario must be a name, a path or a Scenario, got {type(s).__name__}")


def _as_vehicle(v):
    if isinstance(v, Vehicle):
        return v
    if isinstance(v, (str, os.PathLike)):
        return load_vehicle(v)
    raise ConfigError(f"vehicle must be a name, a path or a Vehicle, got {type(v).__name__}")


def _finite(value, name):
    """``value`` as a float; ConfigError unless it is a finite real number (not a bool)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ConfigError(f"{name} must be a number, got {value!r}")
    try:
        value = float(value)
    except OverflowError:
        raise ConfigError(f"{name} must be finite, got a number too large for a float") from None
    if not math.isfinite(value):
        raise ConfigError(f"{name} must be finite, got {value!r}")
    return value


MIN_RTOL = 1e-13         # a few hundred units in the last place of a double
MAX_RUN_BYTES = 2 * 1024 ** 3   # what the arrays of one run may take (see run_bytes)


def run_bytes(scenario, n):
    """Bytes that the arrays of one run of ``scenario`` (``n`` states) take, estimated
    before it starts.

    Per output sample: the state, the recorded signals (and their intermediates), and
    for a sampled-data run the per-sample sensor noise and the recorded inputs; for a
    delayed measurement, the plant states of the delay.
    """
    samples = scenario.duration / scenario.output_step + 1.0
    values = 1 + 2 * n + 2 * len(SIGNAL_NAMES) + 30
    delayed = 0.0
    if scenario.sample_rate is not None:
        values += PLANT_SIZE * scenario.output_step * scenario.sample_rate + 24
        delayed = PLANT_SIZE * (scenario.sensors.delay * scenario.sample_rate + 1.0)
    # Independent of the horizon: the integrator's Jacobian and its real and complex LU
    # factors (about 10 n^2), the gust table and the Taylor work of the disturbance.
    extra = scenario.disturbance_extras
    gusts = extra.gust_components if np.any(extra.gust_std > 0) else 0
    return 8.0 * (samples * values + 10.0 * n * n + 64.0 * gusts + delayed)


def check_run(scenario, vehicle, *, rtol=None, duration=None, callback=None):
    """Check the arguments of :func:`simulate`; return ``(scenario, vehicle, rtol)`` resolved.

    Raises
    ------
    ConfigError
        For a scenario or vehicle that is neither a name, a path nor a loaded object;
        a ``duration`` that is not a finite number of at least one output step; an
        ``rtol`` outside ``[MIN_RTOL, 1)``; a ``callback`` that is not callable; or a
        run whose arrays would exceed ``MAX_RUN_BYTES`` (:func:`run_bytes`).
    """
    scenario = _as_scenario(scenario)
    vehicle = _as_vehicle(scenario.vehicle if vehicle is None else vehicle)
    if duration is not None:
        duration = _finite(duration, "duration")
        if not duration >= scenario.output_step:
            raise ConfigError(
                f"duration {duration:g} s is shorter than the output step "
                f"{scenario.output_step:g} s of {scenario.name}: nothing would be recorded "
                f"after t = 0 (give a duration of at least {scenario.output_step:g} s)")
        scenario = replace(scenario, duration=duration)
    steps = scenario.duration / scenario.output_step
    if abs(steps - round(steps)) > 1e-9 * max(1.0, steps):
        raise ConfigError(
            f"duration {scenario.duration:g} s of {scenario.name} is not a whole number of "
            f"output steps ({scenario.output_step:g} s): the run would end at "
            f"{round(steps) * scenario.output_step:.12g} s (give a duration of "
            f"{math.floor(steps) * scenario.output_step:.12g} or "
            f"{math.ceil(steps) * scenario.output_step:.12g} s)")
    periods = None if scenario.sample_rate is None else scenario.duration * scenario.sample_rate
    if periods is not None and abs(periods - round(periods)) > 1e-9 * max(1.0, periods):
        raise ConfigError(
            f"duration {scenario.duration:g} s of {scenario.name} is not a whole number of "
            f"sample periods (1/{scenario.sample_rate:g} s)")
    if scenario.sample_rate is None:
        python = [load(r, k).__name__ for r, k in zip(scenario.components[:2],
                                                       ("attitude", "position"))
                  if not is_compiled(load(r, k))]
        if python:
            raise ConfigError(
                f"{scenario.name}: {', '.join(python)} is plain Python (its update is not "
                f"compiled): it runs only in a sampled-data scenario, called once per sample; "
                f"set [control] sample_rate, or compile it with @fwmav.components.compiled")
    rtol = scenario.rtol if rtol is None else _finite(rtol, "rtol")
    if not MIN_RTOL <= rtol < 1:
        raise ConfigError(f"rtol must be in [{MIN_RTOL:g}, 1), got {rtol:g}")
    if callback is not None and not callable(callback):
        raise ConfigError(f"callback must be callable, got {type(callback).__name__}")
    need = run_bytes(scenario, state_count(scenario, vehicle))
    if need > MAX_RUN_BYTES:
        raise ConfigError(
            f"{scenario.name} over {scenario.duration:g} s, sampled every "
            f"{scenario.output_step:g} s, would need about {need / 1024 ** 3:.3g} GiB, more "
            f"than the {MAX_RUN_BYTES / 1024 ** 3:g} GiB a run may take: give a shorter "
            f"duration (--duration), a larger output step "
            f"(--param scenario.output_step=...), "
            + ("a lower sample rate or a shorter sensor delay, "
               if scenario.sample_rate is not None else "")
            + "fewer network nodes or fewer gust components")
    return scenario, vehicle, rtol


def simulate(scenario, vehicle=None, *, rtol=None, duration=None, callback=None):
    """Simulate a scenario on a vehicle and return a :class:`SimulationResult`.

    Parameters
    ----------
    scenario : str, path or Scenario
        Shipped scenario name, TOML path, or a loaded :class:`Scenario`.
    vehicle : str, path or Vehicle, optional
        Shipped vehicle name, TOML path, or a loaded :class:`Vehicle`; default: the
        scenario's (``[scenario] vehicle``, hummingbird-robot unless it names another).
    rtol : float, optional
        Relative tolerance of the integrator (default: the scenario's), in
        ``[MIN_RTOL, 1)``; the absolute tolerance is ``ATOL_PER_RTOL * rtol`` (see
        :func:`absolute_tolerance`).
    duration : float, optional
        Override the scenario's horizon (s): finite, at least one output step.
    callback : callable, optional
        Called with the simulated time reached, about once per simulated second.

    Returns
    -------
    SimulationResult
        Sampled every ``scenario.output_step``; a run that diverged or failed has a
        non-zero ``status``, a ``message`` and NaN samples after ``t_stop``.

    Raises
    ------
    ConfigError
        For any bad argument (:func:`check_run`), before anything is allocated.
    """
    scenario, vehicle, rtol = check_run(scenario, vehicle, rtol=rtol, duration=duration,
                                        callback=callback)
    run = build_run(scenario, vehicle)
    if scenario.sample_rate is not None:
        return simulate_sampled(run, rtol, callback)
    states, status, t_stop, stats = integrate_run(run, rtol, callback)
    return record(run, states, status, t_stop, stats)


def measurement_noise(scenario, n_samples):
    """Seeded standard normal draws for the sensors at each of ``n_samples`` samples, shape
    (n, 12); the sensor model scales them (:mod:`fwmav.vehicle.sensors`)."""
    rng = np.random.default_rng(scenario.sensors.seed)
    return rng.standard_normal((n_samples, PLANT_SIZE))


def simulate_sampled(run, rtol, callback=None):
    """Run a sampled-data scenario (:mod:`fwmav.closed_loop.sampled`) and record it."""
    sc = run.scenario
    per_output = sc.output_step * sc.sample_rate
    if abs(per_output - round(per_output)) <= 1e-6 * max(1.0, per_output):
        per_output = int(round(per_output))     # outputs at samples only
    n_samples = int(round(sc.duration * sc.sample_rate))
    delay = int(round(sc.sensors.delay * sc.sample_rate))
    atol = absolute_tolerance(run, rtol)
    p = sampled_parameters(run)
    loop, noise = run.loop, measurement_noise(sc, n_samples + 1)
    python = python_controllers(sc, p)
    failed = None
    with compiled_code():
        from .closed_loop import sampled   # not loaded for continuous runs
        args = (loop.control(), loop.sense(), loop.plant(), loop.held_rhs(), dynamics.guard,
                run.x0, p, 1.0 / sc.sample_rate, n_samples, per_output, noise, delay,
                run.controller_end, rtol, atol, MAX_STEPS)
        try:
            states, signals, status, t_stop, stats = (
                sampled.run_sampled_python(python, *args) if python
                else sampled.run_sampled(*args))
        except ComponentError as exc:       # a plain-Python law failed: what ran is kept
            (states, signals, t_stop, stats), failed = exc.partial, exc
            status = Outcome.COMPONENT_ERROR
    if callback is not None:
        callback(t_stop)
    return record(run, states, status, t_stop, stats, signals, p=p, failed=failed)


def sampled_parameters(run):
    """A copy of the run's parameters for a sampled-data run: with the samples over which
    its plant holds a command (``Plant.hold_samples``), and the span and order of the
    Taylor polynomial of its smooth disturbance at its sample rate
    (:func:`fwmav.disturbances.taylor_span`)."""
    p = run.p.copy()
    faults.clear(p)         # what a call from Python (settling the actuators) noted
    scenario = run.scenario
    plant = load(scenario.plant_model, "plant")
    p[P_HOLD_EVERY] = plant.hold_samples(scenario.plant_table,
                                         component_context(scenario, run.vehicle, "plant"))
    p[P_TAYLOR_EVERY], p[P_TAYLOR_ORDER] = taylor_span(
        smooth_omega_max(p[P_DISTURBANCE:P_DISTURBANCE + 24],
                         p[gust_offset(p):blocks_start(p[P_GUSTS])]),
        1.0 / scenario.sample_rate, TAYLOR_MAX_ORDER)
    return p


def absolute_tolerance(run, rtol):
    """Per-state absolute tolerance: each state's declared ``atol`` (per unit of rtol) times
    ``rtol``: ``ATOL_PER_RTOL`` unless a component declares otherwise.

    The NN controllers declare their RBF weights looser (1): the weights are small
    (about 1e-7) and enter only through the torque ``ŴᵀS``; an absolute error of
    ``rtol`` in a weight changes the torque by about ``rtol`` N·m and the attitude
    error by ``rtol / (K_1 K_2)``, below anything resolved. Holding them to
    ``1e-3 rtol`` made the weights, driven by the stiff error ``e_r2``, set the step
    size (docs/paper-notes.md, "Engine").
    """
    return run.atol * rtol


CHUNK = 100              # output samples per call of the compiled integrator
MAX_STEPS = 10_000_000   # per chunk


def integrate_run(run, rtol, callback=None):
    """Integrate a :class:`Run` chunk by chunk; returns ``(states, status, t_stop, stats)``."""
    atol = absolute_tolerance(run, rtol)
    states = np.full((run.t.size, run.x0.size), np.nan)
    states[0] = run.x0
    stats = np.zeros(4, dtype=np.int64)
    status, t_stop = engine.SUCCESS, run.t[0]
    rhs = run.loop.rhs()
    faults.clear(run.p)
    for start in range(0, run.t.size - 1, CHUNK):
        t_chunk = run.t[start:start + CHUNK + 1]
        with compiled_code():
            x, status, t_stop, s = engine.integrate(rhs, dynamics.guard, states[start].copy(),
                                                    t_chunk, run.p, rtol, atol, 0.0, np.inf,
                                                    MAX_STEPS)
        states[start:start + t_chunk.size] = x
        stats += s
        if callback is not None:
            callback(t_stop)
        if status != engine.SUCCESS:
            break
    return states, status, t_stop, stats


def failure_message(status, t_stop):
    """Human-readable reason a run stopped (:mod:`fwmav.status`)."""
    if status == Outcome.OK:
        return Outcome.OK.message
    why = describe(status)
    if status == Outcome.STATE_LIMIT:
        why += f" ({STATE_LIMIT:g})"
    verb = "lost" if status == Outcome.POSITION_ERROR_LIMIT else "diverged"
    return f"{verb} at t = {t_stop:.6g} s: {why}"


#: The ways a run fails that a non-finite output of a component can cause.
_DIVERGED = (Outcome.NON_FINITE, Outcome.STEP_TOO_SMALL, Outcome.TOO_MANY_STEPS,
             Outcome.SINGULAR, Outcome.STATE_LIMIT, Outcome.PITCH_LIMIT)


def record(run, states, status, t_stop, stats, signals=None, p=None, failed=None):
    """Turn integrated states into a :class:`SimulationResult` with the named signals:
    the plant's, the references, errors, inputs, disturbances and estimates, then every
    component's states under their names (``attitude.observer[0]``, ``plant.wrench[5]``).

    ``signals``: the loop's signals at the samples, ``(len(t), SIGNALS)``
    (:mod:`fwmav.closed_loop.control`); by default evaluated from the states by the
    continuous-time loop (:func:`fwmav.closed_loop.dynamics.signals`). The references are
    the ones the controllers tracked: (78)–(79), or the attitude that a position controller
    steering the thrust commanded.

    ``p``: the parameters the run ran with (default ``run.p``), where the loop recorded a
    law's failure (:mod:`.closed_loop.faults`); ``failed``: the
    :class:`~fwmav.errors.ComponentError` of a plain-Python law. Either makes the outcome
    ``component_error`` (or ``non_finite`` for an output that was not finite), with a
    message that names the component; so does a run that diverged after an output was
    found not finite at an integrator's trial state. A run whose recorded attitude error exceeds the
    scenario's ``attitude_error_limit`` is ``attitude_error_limit``; a flapping vehicle
    whose stroke stayed beyond its limit has a warning as the second line of its message
    (:mod:`fwmav.analysis.lost`).
    """
    p = run.p if p is None else p
    fault = faults.failure(run, p)
    message = None
    if failed is not None:
        status = Outcome.COMPONENT_ERROR
        message = (f"stopped at t = {failed.time:.6g} s: {failed.what}"
                   + (f"\n{failed.frames}" if failed.frames else ""))
    elif fault is not None:
        status, t_fault, why = fault
        message = f"stopped at t = {t_fault:.6g} s: {why}"
    elif status in _DIVERGED and faults.suspect(run, p) is not None:
        # an output the integrator's trial states found not finite, and then the run failed
        t_noted, why = faults.suspect(run, p)
        message = (f"stopped at t = {t_stop:.6g} s: {why} at t = {t_noted:.6g} s, and then "
                   f"{describe(status)}")
        status = Outcome.NON_FINITE
    if signals is None:
        with compiled_code():
            signals = dynamics.signals(run.loop.evaluate(), run.t, states, run.p)
    u_cmd, u, d, d_hat, ref = (signals[:, at:at + 6] for at in (SIG_U_CMD, SIG_U, SIG_D,
                                                                 SIG_D_HAT, SIG_REF))
    pose = np.concatenate([states[:, Q:Q + 3], states[:, QT:QT + 3]], axis=1)
    rates = np.concatenate([states[:, DQ:DQ + 3], states[:, DQT:DQT + 3]], axis=1)
    axes = ("roll", "pitch", "yaw", "x", "y", "z")
    rate_names = ("roll_rate", "pitch_rate", "yaw_rate", "vx", "vy", "vz")
    sig = {}
    for j, a in enumerate(axes):
        sig[a] = pose[:, j]
    for j, a in enumerate(rate_names):
        sig[a] = rates[:, j]
    for prefix, arr in (("{}_ref", ref), ("e_{}", pose - ref), ("u_{}", u_cmd),
                        ("u_applied_{}", u), ("d_{}", d), ("d_hat_{}", d_hat)):
        for j, a in enumerate(axes):
            sig[prefix.format(a)] = arr[:, j]
    # the plant's recorded outputs (Plant.outputs: the flapping wings' angles, ...)
    for j, name in enumerate(run.output_names):
        sig[name] = signals[:, SIGNALS + j]
    # every other integrated state, by the name its component declares it under
    for j, name in enumerate(run.state_names[PLANT_SIZE:], start=PLANT_SIZE):
        sig[name] = states[:, j]
    message = message or failure_message(status, t_stop)
    lost = lost_vehicle.attitude_lost(run.t, sig, run.scenario.attitude_error_limit)
    if status == Outcome.OK and lost:
        status = Outcome.ATTITUDE_ERROR_LIMIT
        message = (f"lost at t = {lost[0]:.6g} s: the attitude error reached {lost[1]:.3g} "
                   f"rad, beyond the scenario's attitude_error_limit of "
                   f"{run.scenario.attitude_error_limit:g} rad")
    warning = lost_vehicle.stroke_warning(run.t, sig, run.vehicle.flapping)
    if warning:
        message += "\n" + warning
    return SimulationResult(
        scenario=run.scenario.name, vehicle=run.vehicle.name,
        attitude_controller=run.scenario.controller_name, t=run.t, signals=sig, status=int(status),
        message=message, t_stop=float(t_stop),
        stats=dict(zip(("steps", "rejected", "rhs_evaluations", "jacobians"),
                       (int(s) for s in stats))), label=run.scenario.label)
