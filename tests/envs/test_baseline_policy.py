"""The paper's controller as a policy through the environment is the scenario's own loop;
actions and randomisation are what docs/envs.md says."""
import numpy as np
import pytest

from fwmav import simulate
from fwmav.envs import FwmavEnv
from fwmav.envs.baseline import ModelBasedPolicy, run_episode
from fwmav.envs.tasks import flapping_actions, rigid_actions
from fwmav.errors import ConfigError
from fwmav.scenarios.model import load_scenario
from fwmav.sweep.spec import draw, parameter_tables
from fwmav.vehicle.model import load_vehicle

PLANT = ("roll", "pitch", "yaw", "roll_rate", "pitch_rate", "yaw_rate", "x", "y", "z",
         "vx", "vy", "vz")
# exact sensors (their delay stays) and no actuator lag (the env's starts at hover)
QUIET = {"sensors.attitude_noise": 0.0, "sensors.rate_noise": 0.0,
         "sensors.position_noise": 0.0, "sensors.velocity_noise": 0.0,
         "actuators.torque_lag": 0.0, "actuators.force_lag": 0.0}


def test_the_model_based_policy_through_the_env_flies_the_scenario_s_own_loop():
    env = FwmavEnv("track", overrides=QUIET, duration=0.3)
    policy = ModelBasedPolicy(env)
    obs, info = env.reset(seed=1)
    states, done = [info["state"]], False
    while not done:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        states.append(info["state"])
        done = terminated or truncated
    assert info["outcome"] == "ok"
    run = simulate(load_scenario("realistic-model-based",
                                 {**QUIET, "scenario.output_step": 0.001}), duration=0.3)
    expected = np.stack([run[n] for n in PLANT], axis=1)
    assert np.abs(expected).max(axis=0).min() > 0.01          # it moved on every axis
    np.testing.assert_allclose(np.array(states), expected, rtol=0, atol=1e-12)


def test_the_policy_holds_hover_with_noise_where_no_action_falls():
    env = FwmavEnv("hover", duration=0.4)
    total, steps, info = run_episode(env, ModelBasedPolicy(env), seed=3)
    assert (steps, info["outcome"]) == (400, "ok") and total > 0.9 * steps
    _, steps, info = run_episode(env, lambda obs: np.zeros(6), seed=3)
    assert info["outcome"] == "error_limit" and steps < 400


def test_a_zero_action_is_the_nominal_hover_and_a_unit_action_one_scale():
    vehicle = load_vehicle("flapping-hummingbird")
    weight = vehicle.mass * vehicle.gravity
    rigid = rigid_actions(vehicle)
    np.testing.assert_array_equal(rigid.command(np.zeros(6)), [0, 0, 0, 0, 0, -weight])
    np.testing.assert_allclose(rigid.scale[:3], weight * np.sqrt(np.diag(vehicle.inertia)
                                                                 / vehicle.mass))
    np.testing.assert_allclose(rigid.command(np.full(6, 2.0)), rigid.command(np.ones(6)))
    a = np.linspace(-0.9, 0.9, 6)
    np.testing.assert_allclose(rigid.action(rigid.command(a)), a, rtol=0, atol=1e-15)
    wings = flapping_actions(vehicle)
    from fwmav.vehicle.flapping.allocation import identify
    alloc = identify(vehicle)
    b = np.diag(alloc.sensitivity)
    assert wings.hover[0] == alloc.hover_amplitude
    np.testing.assert_allclose(wings.scale[:4] * b, [weight, *rigid.scale[:3]])


def test_randomisation_draws_the_sweep_s_distributions_from_the_env_generator():
    randomize = {"vehicle.mass": {"uniform": [0.010, 0.011]},
                 "model_error.inertia_scale": {"uniform": [0.8, 1.2], "size": 3}}
    env = FwmavEnv("hover", duration=0.01, randomize=randomize)
    _, info = env.reset(seed=5)
    drawn = info["parameters"]
    # the task's initial offset first, then the given fields, drawn as a random sweep draws
    tables = {**env.task.randomize, **randomize}
    expected = draw(parameter_tables(tables), np.random.default_rng(5), 1)[0]
    assert drawn == expected
    assert env.flown_vehicle.mass == drawn["vehicle.mass"] != env.vehicle.mass
    np.testing.assert_allclose(env.scenario.model_error.inertia_scale,
                               drawn["model_error.inertia_scale"])
    np.testing.assert_allclose(info["state"][0:3], drawn["initial.attitude"])
    _, again = env.reset()
    assert again["parameters"]["vehicle.mass"] != drawn["vehicle.mass"]


def test_randomised_fields_have_their_distributions_moments_over_many_episodes():
    # an independent check of the draws: the moments each distribution has by definition,
    # over 400 resets of one environment (4 standard errors for means, 20 % for spreads)
    randomize = {"model_error.inertia_scale": {"uniform": [0.8, 1.2], "size": 3},
                 "vehicle.mass": {"normal": [12e-3, 0.5e-3]},
                 "sensors.seed": {"integers": [0, 10]}}
    env = FwmavEnv("hover", duration=0.01, randomize=randomize)
    n = 400
    drawn = [env.reset(seed=0 if i == 0 else None)[1]["parameters"] for i in range(n)]
    inertia = np.array([d["model_error.inertia_scale"] for d in drawn]).ravel()
    mass = np.array([d["vehicle.mass"] for d in drawn])
    seeds = np.array([d["sensors.seed"] for d in drawn])
    attitude = np.array([d["initial.attitude"] for d in drawn]).ravel()   # the task's own
    for values, mean, var in ((inertia, 1.0, 0.4 ** 2 / 12), (mass, 12e-3, 0.5e-3 ** 2),
                              (seeds, 4.5, (10 ** 2 - 1) / 12), (attitude, 0.0, 0.1 ** 2 / 12)):
        assert abs(values.mean() - mean) < 4.0 * np.sqrt(var / values.size)
        assert values.var() == pytest.approx(var, rel=0.2)
    assert inertia.min() >= 0.8 and inertia.max() < 1.2 and np.abs(attitude).max() <= 0.05
    assert set(seeds.tolist()) == set(range(10))          # integers: the upper end excluded


def test_a_randomisation_file_is_a_sweep_file_s_parameters(tmp_path):
    path = tmp_path / "dr.toml"
    path.write_text('[parameters."initial.position"]\nvalues = [[0.01, 0.0, 0.0]]\n')
    env = FwmavEnv("hover", duration=0.01, randomize=path)
    _, info = env.reset(seed=0)
    assert info["parameters"]["initial.position"] == [0.01, 0.0, 0.0]
    np.testing.assert_array_equal(info["state"][6:9], [0.01, 0.0, 0.0])
    path.write_text('[parameters."initial.position"]\nuniform = [0.0]\n')
    with pytest.raises(ConfigError, match="initial.position"):
        FwmavEnv("hover", randomize=path)
