"""Environment steps per second on one core, against the same loop run compiled.

A step of :class:`fwmav.envs.FwmavEnv` is one sample of a scenario's sampled-data loop,
entered from Python: the action in, the period integrated, the observation, reward and
``info`` out. The baseline, timed in the same run, is the same loop driven by the compiled
driver :func:`fwmav.closed_loop.sampled.run_sampled` over as many samples, with the same
noise, holding the same command; the ratio is what stepping from Python costs. Cases:

1. ``rigid, at rest``: hover on the realistic rigid body (1 kHz, noise, delay, actuator lag)
   from the origin, no disturbance, the hover action: the cheapest period, where the
   overhead shows most. The env's last state must equal the driver's.
2. ``rigid, baseline policy``: the realistic hover from a random offset under the
   scenario's disturbances, the paper's model-based controller as a Python policy
   (:class:`fwmav.envs.baseline.ModelBasedPolicy`), against ``realistic-model-based``
   itself (its controllers compiled into the loop) over the same horizon.
3. ``flapping, at rest``: the flapping wings, one wingbeat a step, the hover kinematics.
4. ``flapping-motor, at rest``: the motor-driven wings, one wingbeat a step, the hover
   voltage.

CPU time of this process (one core), best of ``--repeat``; resets are outside the timed
steps and timed on their own.

Then the batched vector environment (:class:`fwmav.envs.FwmavVectorEnv`, from
``gymnasium.make_vec(..., vectorization_mode="vector_entry_point")``) at ``--envs``
environments, at rest as in cases 1 and 3, against gymnasium's ``SyncVectorEnv`` of as many
single environments: wall-clock steps per second (the batch runs on numba's threads, one per
core), best of ``--repeat``, the resets outside the timed steps; and against what the
compiled driver of case 1 or 3 does on every core (its samples per second on one core times
the threads).

Beside them, in the same run, the peers where they are installed (``pip install rotorpy``):
RotorPy's ``Environment.run`` at 1 kHz, its Crazyflie (``quad_params``) hovering under its
``SE3Control``, ``--seconds`` of flight, steps per second of CPU time. The caveats: another
vehicle (a 32 g quadrotor, its four rotors' thrust and drag, rotor speeds as states, a
first-order motor model) and another integrator (``scipy.integrate.solve_ivp`` RK45 over
each step, from Python), against fwmav's 12 g flapping-wing robot averaged as a rigid body
with actuator lag, noise and delay (Dormand–Prince, compiled). Both are one core's steps of
a closed loop at 1 kHz; neither is the other's model. And, where PyTorch is installed too,
RotorPy's batched ``QuadrotorEnv`` (stable-baselines3's ``VecEnv``, RK4 on torch tensors) at
``--envs`` Crazyflies and 1 kHz, holding their hover rotor speeds: wall-clock steps per
second, beside fwmav's vector environment. Usage::

    python benchmarks/bench_envs.py [--seconds 2] [--repeat 5] [--envs 64]
"""
import argparse
import time

import gymnasium
import numba
import numpy as np
from quoted import quote

from fwmav.closed_loop import dynamics
from fwmav.closed_loop.layout import P_EXTERNAL
from fwmav.closed_loop.sampled import run_sampled
from fwmav.envs import FwmavEnv  # (and registers the ids)
from fwmav.envs.baseline import ModelBasedPolicy
from fwmav.envs.episode import MAX_STEPS
from fwmav.interrupt import compiled_code
from fwmav.scenarios.model import load_scenario
from fwmav.simulation import absolute_tolerance, build_run, measurement_noise, sampled_parameters

AT_REST = {"disturbance.attitude.amplitude": 0.0, "disturbance.position.amplitude": 0.0,
           "disturbance.attitude.step.size": 0.0, "disturbance.attitude.gust.std": 0.0,
           "disturbance.position.gust.std": 0.0}
#: The run is not stopped as lost: an open-loop hover of the motor-driven wings drifts out of
#: the shipped scenario's 0.25 m within the 2 s timed (the env's own limit ends its episode,
#: and the driver is timed over the same number of samples).
NOT_LOST = {"scenario.position_error_limit": 1e3, "scenario.attitude_error_limit": 1e3}
ORIGIN = {"initial.attitude": {"values": [[0.0, 0.0, 0.0]]},
          "initial.position": {"values": [[0.0, 0.0, 0.0]]}}


def env_steps(env, policy, repeat, seed=0):
    """Best CPU time per step (s) over ``repeat`` episodes, and per reset."""
    best, resets = np.inf, np.inf
    for r in range(repeat):
        t0 = time.process_time()
        obs, _ = env.reset(seed=seed)
        resets = min(resets, time.process_time() - t0)
        if hasattr(policy, "reset"):
            policy.reset()
        steps, done = 0, False
        t0 = time.process_time()
        while not done:
            obs, _, terminated, truncated, info = env.step(policy(obs))
            steps, done = steps + 1, terminated or truncated
        best = min(best, (time.process_time() - t0) / steps)
    return best, resets, steps, info


def driver(run, p, noise, n, rtol, repeat):
    """``run_sampled`` over ``n`` samples of ``run``'s loop; returns (best CPU s per sample,
    last state)."""
    loop, sc = run.loop, run.scenario
    delay = int(round(sc.sensors.delay * sc.sample_rate))
    args = (loop.control(), loop.sense(), loop.plant(), loop.held_rhs(),
            dynamics.guard, run.x0, None, 1.0 / sc.sample_rate, n, n,
            noise, delay, run.controller_end, rtol, absolute_tolerance(run, rtol), MAX_STEPS)
    with compiled_code():
        run_sampled(*args[:6], p.copy(), *args[7:])          # compiled before it is timed
        spent = np.inf
        for _ in range(repeat):
            q = p.copy()
            t0 = time.process_time()
            X, _, status, _, _ = run_sampled(*args[:6], q, *args[7:])
            spent = min(spent, time.process_time() - t0)
    assert status == 0, status
    return spent / n, X[-1]


def at_rest(plant, seconds, repeat):
    """Case 1, 3 or 4: the env holding hover against the driver holding the same command."""
    kwargs = dict(overrides={**(AT_REST if plant == "rigid" else {}), **NOT_LOST},
                  randomize=ORIGIN, duration=seconds)
    env = FwmavEnv("hover", plant, **kwargs)
    zero = np.zeros(len(env.action_names), dtype=np.float32)
    per_step, per_reset, steps, info = env_steps(env, lambda obs: zero, repeat)
    wrapped = gymnasium.make("fwmav/Hover-v0", plant=plant, **kwargs)
    per_wrapped = env_steps(wrapped, lambda obs: zero, repeat)[0]
    env.reset(seed=0)
    episode = env.unwrapped._episode
    p = episode.p.copy()
    p[P_EXTERNAL:P_EXTERNAL + 3] = env.actions.hover[0:3]
    p[P_EXTERNAL + 6:P_EXTERNAL + 9] = env.actions.hover[3:6]
    run = env.source.draw(np.random.default_rng(0))[2]
    per_sample, last = driver(run, p, episode.noise, steps, env.rtol, repeat)
    assert np.array_equal(last[:12], info["state"]), "the env and the driver differ"
    return per_step, per_wrapped, per_reset, per_sample, steps


def with_policy(seconds, repeat):
    """Case 2: the baseline policy through the env against the scenario's compiled loop."""
    env = FwmavEnv("hover", duration=seconds)
    per_step, per_reset, steps, info = env_steps(env, ModelBasedPolicy(env), repeat, seed=1)
    assert info["outcome"] == "ok", info
    scenario = load_scenario("realistic-model-based", env.source.overrides)
    run = build_run(scenario, env.vehicle)
    noise = measurement_noise(scenario, steps + 1)
    per_sample, _ = driver(run, sampled_parameters(run), noise, steps, env.rtol, repeat)
    return per_step, per_reset, per_sample, steps


def batched(plant, n_envs, steps, repeat):
    """Wall-clock steps per second of the vector environment and of a SyncVectorEnv of
    ``n_envs`` single environments, at rest, ``steps`` steps from a reset; best of
    ``repeat``. Their last observations must be equal."""
    kwargs = dict(plant=plant, overrides={**(AT_REST if plant == "rigid" else {}), **NOT_LOST},
                  randomize=ORIGIN)
    vector = gymnasium.make_vec("fwmav/Hover-v0", num_envs=n_envs,
                                vectorization_mode="vector_entry_point", **kwargs)
    sync = gymnasium.vector.SyncVectorEnv(
        [lambda: FwmavEnv("hover", **kwargs)] * n_envs)
    rates, last = [], []
    for env in (vector, sync):
        zero = np.zeros(env.action_space.shape)
        env.reset(seed=0)
        env.step(zero)                                  # compiled before it is timed
        best = np.inf
        for _ in range(repeat):
            env.reset(seed=0)
            t0 = time.perf_counter()
            for _ in range(steps):
                obs, _, terminated, truncated, _ = env.step(zero)
            best = min(best, time.perf_counter() - t0)
            assert not (terminated | truncated).any(), "an episode ended in the timed steps"
        rates.append(n_envs * steps / best)
        last.append(obs)
    assert np.array_equal(*last), "the vector environment and the single ones differ"
    return rates


def rotorpy_steps(seconds, repeat):
    """RotorPy's Environment.run: (best CPU s per step, steps), or None without rotorpy."""
    try:
        from rotorpy.controllers.quadrotor_control import SE3Control
        from rotorpy.environments import Environment
        from rotorpy.trajectories.hover_traj import HoverTraj
        from rotorpy.vehicles.crazyflie_params import quad_params
        from rotorpy.vehicles.multirotor import Multirotor
    except ImportError:
        return None
    best, steps = np.inf, int(round(seconds * 1000))
    for _ in range(repeat):
        sim = Environment(vehicle=Multirotor(quad_params), controller=SE3Control(quad_params),
                          trajectory=HoverTraj(), sim_rate=1000)
        t0 = time.process_time()
        result = sim.run(t_final=seconds, use_mocap=False, terminate=False, plot=False,
                         animate_bool=False, verbose=False)
        best = min(best, time.process_time() - t0)
        steps = len(result["time"])
    return best / steps, steps


def rotorpy_batched(n_envs, steps, repeat):
    """RotorPy's batched ``QuadrotorEnv`` (PyTorch): wall-clock steps per second of
    ``n_envs`` Crazyflies at 1 kHz holding their hover rotor speeds, or None without rotorpy,
    torch, torchdiffeq or roma."""
    try:
        import roma  # noqa: F401         (what RotorPy's batched vehicle needs beside torch)
        import torch
        import torchdiffeq  # noqa: F401
        from rotorpy.learning.quadrotor_environments import DEFAULT_RESET_OPTIONS, QuadrotorEnv
        from rotorpy.vehicles.crazyflie_params import quad_params
    except ImportError:
        return None
    hover = np.sqrt(quad_params["mass"] * 9.81 / (4 * quad_params["k_eta"]))
    low, high = quad_params["rotor_speed_min"], quad_params["rotor_speed_max"]
    zeros = torch.zeros(n_envs, 3).double()
    start = {"x": zeros, "v": zeros.clone(), "w": zeros.clone(), "wind": zeros.clone(),
             "q": torch.tensor([0.0, 0.0, 0.0, 1.0]).repeat(n_envs, 1).double(),
             "rotor_speeds": torch.full((n_envs, 4), hover).double()}
    env = QuadrotorEnv(n_envs, initial_states=start, control_mode="cmd_motor_speeds",
                       quad_params=dict(quad_params), sim_rate=1000,
                       max_time=steps / 1000 + 1.0,
                       reset_options={**DEFAULT_RESET_OPTIONS, "initial_states": "deterministic"})
    action = np.full((n_envs, 4), 2.0 * (hover - low) / (high - low) - 1.0)
    best = np.inf
    for _ in range(repeat):
        env.reset()
        t0 = time.perf_counter()
        for _ in range(steps):
            _, _, done, _ = env.step(action)
        best = min(best, time.perf_counter() - t0)
        assert not np.any(done), "a Crazyflie's episode ended in the timed steps"
    return n_envs * steps / best, torch.get_num_threads()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=2.0, help="simulated s per episode")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--envs", type=int, default=64, help="environments of the vector env")
    args = ap.parse_args()
    rows = []
    step, wrapped, reset, sample, n = at_rest("rigid", args.seconds, args.repeat)
    rows.append(("rigid, at rest (raw env)", n, step, sample, reset))
    rows.append(("rigid, at rest (gymnasium.make)", n, wrapped, sample, reset))
    step, reset, sample, n = with_policy(args.seconds, args.repeat)
    rows.append(("rigid, baseline policy", n, step, sample, reset))
    step, wrapped, reset, sample, n = at_rest("flapping", args.seconds, max(1, args.repeat // 2))
    rows.append(("flapping, at rest (raw env)", n, step, sample, reset))
    step, wrapped, reset, sample, n = at_rest("flapping-motor", args.seconds,
                                              max(1, args.repeat // 2))
    rows.append(("flapping-motor, at rest (raw env)", n, step, sample, reset))
    print(f"CPU time per step, best of {args.repeat}; {args.seconds:g} s episodes")
    print(f"{'case':34}{'steps':>7}{'env steps/s':>13}{'driver samples/s':>18}"
          f"{'ratio':>8}{'reset ms':>10}")
    for name, n, step, sample, reset in rows:
        print(f"{name:34}{n:7d}{1 / step:13.0f}{1 / sample:18.0f}{step / sample:8.2f}"
              f"{reset * 1e3:10.2f}")
    threads = numba.get_num_threads()
    print(f"\nvector environment, {args.envs} environments at rest, wall clock, best of "
          f"{args.repeat}; {threads} threads")
    print(f"{'plant':16}{'steps':>7}{'vector steps/s':>16}{'Sync steps/s':>14}{'ratio':>8}"
          f"{'driver x threads':>18}{'vector / that':>15}")
    drivers = {"rigid": rows[0][3], "flapping": rows[3][3]}
    for plant, steps in (("rigid", int(round(args.seconds * 1000))), ("flapping", 10)):
        vector, sync = batched(plant, args.envs, steps, args.repeat if plant == "rigid" else 1)
        if plant == "rigid":
            vector_rigid = vector
        ideal = threads / drivers[plant]
        row = f"{plant}, at rest"
        print(f"{plant:16}{steps:7d}{vector:16.0f}{sync:14.0f}{vector / sync:8.2f}"
              f"{ideal:18.0f}{vector / ideal:15.2f}   (docs/envs.md quotes "
              f"{quote('docs/envs.md', row, 'ratio')} and "
              f"{quote('docs/envs.md', row, 'vector / that')})")
    peer = rotorpy_steps(args.seconds, max(1, args.repeat // 2))
    if peer is None:
        print("RotorPy: not installed (pip install rotorpy), not timed")
    else:
        per, n = peer
        print(f"{'RotorPy Environment.run, Crazyflie':34}{n:7d}{1 / per:13.0f}"
              f"   (fwmav's rigid raw env steps {per / rows[0][2]:.0f}x as many)")
    steps = int(round(args.seconds * 1000))
    peer = rotorpy_batched(args.envs, steps, max(1, args.repeat // 2))
    if peer is None:
        print("RotorPy QuadrotorEnv: needs rotorpy, torch, torchdiffeq and roma, not timed")
    else:
        rate, torch_threads = peer
        print(f"RotorPy QuadrotorEnv, {args.envs} Crazyflies, {steps} steps, wall clock, "
              f"{torch_threads} torch threads: {rate:.0f} steps/s (fwmav's vector "
              f"environment, rigid: {vector_rigid / rate:.1f}x as many)")


if __name__ == "__main__":
    main()
