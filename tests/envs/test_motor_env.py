"""The environments on the motor-driven wings: gymnasium's API, a seed's episode, the drive
commands an action makes, and the baseline policy flying the scenario's own loop."""
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from fwmav import simulate
from fwmav.envs import FwmavEnv
from fwmav.envs.baseline import ModelBasedPolicy
from fwmav.envs.tasks import motor_actions, motor_reach, rigid_actions
from fwmav.errors import ConfigError
from fwmav.scenarios.model import load_scenario
from fwmav.vehicle.flapping.motor_allocation import identify_motor
from fwmav.vehicle.model import load_vehicle

MOTOR = "flapping-motor"
WINGBEAT = 1 / 34
PLANT = ("roll", "pitch", "yaw", "roll_rate", "pitch_rate", "yaw_rate", "x", "y", "z",
         "vx", "vy", "vz")
EXACT = {"sensors.attitude_noise": 0.0, "sensors.rate_noise": 0.0,
         "sensors.position_noise": 0.0, "sensors.velocity_noise": 0.0}


def test_check_env_passes_on_the_motor_driven_wings_one_wingbeat_a_step():
    env = gymnasium.make("fwmav/Hover-v0", plant=MOTOR, duration=3 * WINGBEAT).unwrapped
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env)
    assert [str(w.message) for w in caught if "gymnasium" in w.filename] == []
    assert env.action_space.shape == (4,) and env.observation_space.shape == (30,)
    assert env.action_names == ("voltage", "differential", "bias", "split_cycle")
    assert env.period == pytest.approx(WINGBEAT)


def test_a_zero_action_is_the_hover_voltage_and_a_unit_action_one_scale_within_reach():
    vehicle = load_vehicle("flapping-hummingbird")
    alloc = identify_motor(vehicle, 18.0)
    rigid = rigid_actions(vehicle)
    drive = motor_actions(vehicle, 18.0, 0.15)
    np.testing.assert_array_equal(drive.command(np.zeros(4)),
                                  [alloc.hover_voltage, 0, 0, 0, 0, 0])
    first_order = np.array([rigid.scale[5], *rigid.scale[:3]]) / np.diag(alloc.sensitivity)
    reach = motor_reach(alloc.hover_voltage, 18.0, 0.15)
    np.testing.assert_allclose(drive.scale[:4], np.minimum(first_order, reach))
    assert np.all(drive.hover[:4] + drive.scale[:4] <= [18.0, 2 * 18.0, 9.0, 0.15])
    # flapping-hummingbird: the split cycle's first-order scale is beyond its limit
    assert first_order[3] > 0.15 == drive.scale[3]
    a = np.array([0.3, -0.2, 0.1, -0.9])
    np.testing.assert_allclose(drive.action(drive.command(a)), a, rtol=0, atol=1e-15)


def test_a_seed_reproduces_a_motor_driven_episode_and_another_seed_does_not():
    env = FwmavEnv("hover", MOTOR, duration=6 * WINGBEAT)

    def episode(seed):
        env.action_space.seed(seed)
        obs, info = env.reset(seed=seed)
        out = [obs, info["state"]]
        for _ in range(6):
            obs, reward, _, _, info = env.step(env.action_space.sample() * 0.1)
            out += [obs, [reward], info["state"]]
        return np.concatenate(out)

    a, b, c = episode(4), episode(9), episode(4)
    assert np.array_equal(a, c) and not np.allclose(a, b)


def test_the_model_based_policy_through_the_motor_env_flies_the_scenario_s_own_loop():
    # Both loops integrate the wings adaptively between samples, the env's without the
    # controllers' states in the error norm: they agree to the integration's tolerance.
    duration, exact = 10 * WINGBEAT, {**EXACT, "scenario.rtol": 1e-12}
    env = FwmavEnv("track", MOTOR, overrides=exact, duration=duration)
    policy = ModelBasedPolicy(env)
    obs, info = env.reset(seed=1)
    states, actions, done = [info["state"]], [], False
    while not done:
        actions.append(policy(obs))
        obs, _, terminated, truncated, info = env.step(actions[-1])
        states.append(info["state"])
        done = terminated or truncated
    assert info["outcome"] == "ok"
    run = simulate(load_scenario("flapping-motor-model-based", exact), duration=duration)
    expected = np.stack([run[n] for n in PLANT], axis=1)
    assert np.abs(expected[:, 4]).max() > 1.0               # the wingbeat's pitch rate
    np.testing.assert_allclose(np.array(states), expected, rtol=0, atol=1e-8)
    # the wings were driven off hover on every command, within the action space
    actions = np.array(actions)
    assert np.all(np.abs(actions).max(axis=0) > 1e-3) and np.abs(actions).max() <= 1.0


def test_the_motor_plant_takes_only_motor_driven_scenarios():
    with pytest.raises(ConfigError, match="plant='flapping-motor' needs a scenario whose "
                                          "\\[plant\\] model is flapping-motor, got 'flapping'"):
        FwmavEnv("hover", MOTOR, scenario="flapping-hover")
    with pytest.raises(ConfigError, match="model is flapping or flapping-averaged, got "
                                          "'flapping-motor'"):
        FwmavEnv("hover", "flapping", scenario="flapping-motor-hover")
    with pytest.raises(ConfigError, match="not a flapping one, got 'flapping-motor'"):
        FwmavEnv("track", "rigid", scenario="flapping-motor-model-based")
    with pytest.raises(ConfigError, match="unknown plant 'motor': give one of rigid, "
                                          "flapping, flapping-motor"):
        FwmavEnv("hover", "motor")
