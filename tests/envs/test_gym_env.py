"""The gymnasium environments follow gymnasium's API, reproduce a seed and vectorise."""
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import fwmav.envs  # noqa: F401  (registers the ids)
from fwmav.envs import FwmavEnv
from fwmav.errors import ConfigError

SHORT = 0.03            # s: 30 samples at 1 kHz
EXACT = {"sensors.attitude_noise": 0.0, "sensors.rate_noise": 0.0,
         "sensors.position_noise": 0.0, "sensors.velocity_noise": 0.0}


def _checked(env):
    """check_env on ``env``; the warnings it gave, those of gymnasium's checker only."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env)
    return [str(w.message) for w in caught if "gymnasium" in w.filename]


def test_check_env_passes_on_the_rigid_body_without_a_warning():
    env = gymnasium.make("fwmav/Hover-v0", duration=SHORT)
    assert _checked(env.unwrapped) == []
    assert env.action_space.shape == (6,) and env.observation_space.shape == (30,)


def test_check_env_passes_on_the_flapping_wings_one_wingbeat_a_step():
    env = gymnasium.make("fwmav.envs:fwmav/Track-v0", plant="flapping", duration=3 / 34)
    assert _checked(env.unwrapped) == []
    assert env.action_space.shape == (4,)
    assert env.unwrapped.period == pytest.approx(1 / 34)
    env.reset(seed=0)
    _, _, _, truncated, info = env.step(np.zeros(4))
    assert info["t"] == pytest.approx(1 / 34) and not truncated


def _episode(env, seed, steps=20):
    env.action_space.seed(seed)
    obs, info = env.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample() * 0.1)
        out += [obs, [reward], info["state"]]
    return np.concatenate(out), info


def test_a_seed_reproduces_an_episode_exactly_and_another_seed_does_not():
    randomize = {"vehicle.mass": {"uniform": [0.011, 0.013]},
                 "disturbance.attitude.gust.seed": {"integers": [0, 1000]}}
    first = FwmavEnv("hover", duration=SHORT, randomize=randomize)
    second = FwmavEnv("hover", duration=SHORT, randomize=randomize)
    a, _ = _episode(first, 7)
    _episode(second, 3)                               # the generator's state before is reset
    b, _ = _episode(second, 7)
    c, _ = _episode(first, 8)
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)


def test_observations_are_the_sensors_measurement_never_the_true_state():
    noisy = FwmavEnv("hover", duration=SHORT)
    obs, info = noisy.reset(seed=0)
    assert not np.allclose(obs[:12], info["state"], rtol=0, atol=1e-6)
    # without noise, the sensors' delay of two samples (2 ms) is what is left
    exact = FwmavEnv("hover", duration=SHORT, overrides=EXACT)
    obs, info = exact.reset(seed=0)
    states, measured = [info["state"]], [obs[:12]]
    for _ in range(6):
        obs, _, _, _, info = exact.step(np.full(6, 0.3))
        states.append(info["state"])
        measured.append(obs[:12])
    assert np.array_equal(measured[2:], states[:-2])
    assert np.array_equal(measured[1], states[0])        # the initial state until then
    assert not np.allclose(states[3], states[0])


def test_vector_environments_step_each_copy_as_the_single_environment_does():
    def make():
        return FwmavEnv("track", duration=SHORT)

    single = make()
    expected, _ = single.reset(seed=11)
    sync = gymnasium.vector.SyncVectorEnv([make, make])
    obs, _ = sync.reset(seed=[11, 12])
    assert np.array_equal(obs[0], expected) and not np.array_equal(obs[1], expected)
    actions = np.tile(np.linspace(-0.2, 0.2, 6, dtype=np.float32), (2, 1))
    obs, rewards, _, _, infos = sync.step(actions)
    one, reward, _, _, info = single.step(actions[0])
    assert np.array_equal(obs[0], one) and rewards[0] == reward
    assert np.array_equal(infos["state"][0], info["state"])
    pooled = gymnasium.vector.AsyncVectorEnv([make, make], context="fork")
    try:
        obs_async, _ = pooled.reset(seed=[11, 12])
        stepped = pooled.step(actions)
    finally:
        pooled.close()
    assert np.array_equal(obs_async[0], expected)
    assert np.array_equal(stepped[0], obs) and np.array_equal(stepped[1], rewards)


def test_an_episode_ends_at_its_duration_or_beyond_the_error_limits():
    env = FwmavEnv("hover", duration=SHORT)
    env.reset(seed=0)
    steps, done = 0, False
    while not done:
        _, reward, terminated, truncated, info = env.step(np.zeros(6))
        assert 0.0 <= reward <= 1.0
        steps, done = steps + 1, terminated or truncated
    assert (steps, truncated, info["outcome"]) == (30, True, "ok")
    with pytest.raises(gymnasium.error.ResetNeeded):
        env.step(np.zeros(6))
    tight = FwmavEnv("hover", duration=SHORT, reward=fwmav.envs.Reward(attitude_limit=0.01))
    tight.reset(seed=0)
    _, reward, terminated, truncated, info = tight.step(np.zeros(6))
    assert terminated and not truncated and info["outcome"] == "error_limit"
    assert np.abs(info["error"][:3]).max() > 0.01 / np.sqrt(3)


def test_the_reward_is_the_documented_formula_of_the_true_errors_and_the_clipped_action():
    # docs/envs.md: r = exp(-(|e_p|^2 / l_p^2 + |e_q|^2 / l_q^2) / 2) (1 - c mean(a^2)), from
    # the true state after the step; recomputed here from info["error"] and the action
    reward = fwmav.envs.Reward(position_scale=0.01, attitude_scale=0.05, action_weight=0.3)
    env = FwmavEnv("hover", duration=SHORT, reward=reward)
    env.reset(seed=3)
    rng = np.random.default_rng(0)
    for _ in range(10):
        action = rng.uniform(-1.5, 1.5, 6)           # some beyond [-1, 1]: clipped
        _, r, terminated, _, info = env.step(action)
        e = info["error"]
        a = np.clip(action, -1.0, 1.0)
        expected = (np.exp(-0.5 * (np.sum(e[3:6] ** 2) / 0.01 ** 2
                                   + np.sum(e[0:3] ** 2) / 0.05 ** 2))
                    * (1.0 - 0.3 * np.mean(a ** 2)))
        assert r == pytest.approx(expected, rel=1e-12, abs=1e-300)
        assert not terminated


def test_an_episode_ends_beyond_the_position_limit_with_its_last_reward():
    # Hover starts up to 2 cm from the point (per axis): a 1 mm limit is passed at once
    env = FwmavEnv("hover", duration=SHORT, reward=fwmav.envs.Reward(position_limit=1e-3))
    _, info = env.reset(seed=0)
    assert np.linalg.norm(info["error"][3:6]) > 1e-3
    _, reward, terminated, truncated, info = env.step(np.zeros(6))
    assert terminated and not truncated and info["outcome"] == "error_limit"
    assert np.linalg.norm(info["error"][3:6]) > 1e-3 and np.abs(info["error"][:3]).max() < 1.0
    assert 0.0 < reward < 1.0                      # the step's reward, not the failed loop's 0


def test_bad_arguments_are_refused_with_a_clear_message():
    with pytest.raises(ConfigError, match="unknown task"):
        FwmavEnv("hoover")
    with pytest.raises(ConfigError, match="needs a scenario whose \\[plant\\] model is flapping"):
        FwmavEnv("hover", "flapping", scenario="realistic-pd")
    with pytest.raises(ConfigError, match="sample_rate"):
        FwmavEnv("track", scenario="paper-model-based")
    with pytest.raises(ConfigError, match="whole number of sample periods"):
        FwmavEnv("hover", duration=0.0105)
    # what simulate would not allocate either (3e5 s of sensor noise at 1 kHz: 26.8 GiB)
    with pytest.raises(ConfigError, match="would need about 26.8 GiB"):
        FwmavEnv("hover", duration=3e5)
    with pytest.raises(ConfigError, match="did you mean 'vehicle.mass'"):
        FwmavEnv("hover", randomize={"vehicle.mas": {"uniform": [0.01, 0.02]}})
    with pytest.raises(ConfigError, match="'vehicle.mass': neither a TOML file nor a mapping"):
        FwmavEnv("hover", randomize="vehicle.mass")


def test_reset_refuses_options_it_would_ignore():
    env = FwmavEnv("hover", duration=SHORT)
    with pytest.raises(ConfigError, match=r"reset takes no options \(got \['mass'\]\)"):
        env.reset(seed=0, options={"mass": 0.02})
    env.reset(seed=0, options={})               # nothing asked, nothing refused


def test_a_malformed_or_non_finite_action_is_refused_and_the_episode_goes_on():
    env = FwmavEnv("hover", duration=SHORT)
    env.reset(seed=0)
    for bad, message in ((np.zeros(2), "expected shape \\(6,\\)"), (0.5, "got shape \\(\\)"),
                         (np.array(["a"] * 6), "expected numbers"),
                         (np.array([0, 0, np.nan, 0, 0, 0]), "non-finite"),
                         (np.array([0, 0, 0, np.inf, 0, 0]), "non-finite")):
        with pytest.raises(ConfigError, match=message):
            env.step(bad)
    # nothing was run: the next good step is the episode's first
    _, reward, terminated, truncated, info = env.step(np.zeros(6))
    assert np.isfinite(reward) and not terminated and not truncated
    assert info["t"] == pytest.approx(1e-3)
