"""The batched vector environment steps the same episodes as single environments, bit for
bit, with gymnasium's autoreset modes, and refuses what it cannot run."""
import gymnasium
import numpy as np
import pytest

import fwmav.envs  # noqa: F401  (registers the ids)
from fwmav.envs import FwmavEnv, FwmavVectorEnv, Reward
from fwmav.errors import ConfigError

SHORT = 0.04            # s: 40 samples at 1 kHz, so that episodes end and are reset
RANDOM = {"vehicle.mass": {"uniform": [0.011, 0.013]},
          "disturbance.attitude.gust.seed": {"integers": [0, 1000]}}


def _same(a, b, where="infos"):
    """``a`` equals ``b`` exactly: arrays, object arrays and nested info dicts."""
    if isinstance(b, dict):
        assert set(a) == set(b), (where, set(a) ^ set(b))
        for key in b:
            _same(a[key], b[key], f"{where}[{key!r}]")
    elif isinstance(b, np.ndarray) and b.dtype == object:
        assert len(a) == len(b), where
        for x, y in zip(a, b):
            if isinstance(y, (np.ndarray, dict)):
                _same(x, y, where)
            else:
                assert x == y, (where, x, y)
    else:
        assert np.array_equal(a, b), (where, a, b)


def _compare(mode, n, steps, task="hover", plant="rigid", push=None, **kwargs):
    """Step a FwmavVectorEnv and a SyncVectorEnv of single environments with the same seeds
    and actions (random, or ``push`` added to them); every return equal. Returns the
    outcomes of the episodes that ended."""
    batch = gymnasium.make_vec(f"fwmav/{task.title()}-v0", num_envs=n,
                               vectorization_mode="vector_entry_point", plant=plant,
                               autoreset_mode=mode, **kwargs)
    single = gymnasium.vector.SyncVectorEnv(
        [lambda: FwmavEnv(task, plant, **kwargs)] * n, autoreset_mode=mode)
    assert isinstance(batch.unwrapped, FwmavVectorEnv)
    first, info = batch.reset(seed=5)
    expected, expected_info = single.reset(seed=5)
    assert np.array_equal(first, expected)
    _same(info, expected_info)
    rng = np.random.default_rng(1)
    outcomes = []
    for k in range(steps):
        actions = 0.3 * rng.uniform(-1.0, 1.0, batch.action_space.shape)
        if push is not None:
            actions += push
        got, want = batch.step(actions), single.step(actions)
        for name, x, y in zip(("obs", "rewards", "terminated", "truncated"), got, want):
            assert x.dtype == y.dtype and np.array_equal(x, y), (k, name)
        _same(got[4], want[4])
        ended = want[4].get("final_info", want[4]).get("outcome")
        outcomes += [] if ended is None else [o for o in ended if o is not None]
    return outcomes


@pytest.mark.parametrize("mode", ["NextStep", "SameStep"])
def test_batched_episodes_equal_single_environments_bit_for_bit_across_autoresets(mode):
    ended = _compare(mode, 4, 130, duration=SHORT, randomize=RANDOM)
    assert len(ended) >= 8          # every environment ended (and was reset) at least twice
    assert set(ended) == {"ok"}


def test_batched_episodes_that_fail_end_with_the_single_environments_outcomes():
    # full pitch torque tips the body over: the error limit, or with wide limits the loop's
    # pitch guard (the third environment is left to fly on)
    push = np.zeros((3, 6))
    push[:2, 1] = 1.0
    wide = Reward(attitude_limit=100.0, position_limit=100.0)
    outcomes = _compare("NextStep", 3, 125, push=push, duration=0.12)
    assert outcomes.count("error_limit") >= 2 and "ok" in outcomes
    outcomes = _compare("SameStep", 3, 125, push=push, duration=0.12, reward=wide)
    assert "pitch_limit" in outcomes and "ok" in outcomes


def test_batched_track_episodes_on_the_flapping_wings_equal_single_environments():
    ended = _compare("SameStep", 3, 12, task="track", plant="flapping", duration=5 / 34)
    assert len(ended) >= 3


def test_a_batch_steps_its_environments_apart_each_from_its_own_seed():
    env = FwmavVectorEnv(3, duration=SHORT, randomize=RANDOM)
    obs, infos = env.reset(seed=[4, None, 4])
    assert np.array_equal(obs[0], obs[2]) and not np.array_equal(obs[0], obs[1])
    masses = infos["parameters"]["vehicle.mass"]
    assert masses[0] == masses[2] != masses[1]
    obs, *_ = env.step(np.zeros((3, 6)))
    assert np.array_equal(obs[0], obs[2])


def test_a_batch_renders_a_frame_of_each_environment():
    env = FwmavVectorEnv(2, duration=SHORT, render_mode="rgb_array")
    env.reset(seed=0)
    env.step(np.zeros((2, 6)))
    frames = env.render()
    assert len(frames) == 2 and all(f.shape == (360, 480, 3) for f in frames)
    assert FwmavVectorEnv(1, duration=SHORT).render() is None


def test_a_batch_refuses_what_it_cannot_run_and_says_why():
    env = FwmavVectorEnv(2, duration=SHORT)
    with pytest.raises(gymnasium.error.ResetNeeded):
        env.step(np.zeros((2, 6)))
    env.reset(seed=0)
    with pytest.raises(ConfigError, match=r"expected shape \(2, 6\)"):
        env.step(np.zeros(6))
    bad = np.zeros((2, 6))
    bad[1, 3] = np.nan
    with pytest.raises(ConfigError, match="row 1"):
        env.step(bad)
    obs, *_ = env.step(np.zeros((2, 6)))     # nothing was stepped by the refused actions
    assert env.unwrapped._ks.tolist() == [1, 1]
    with pytest.raises(ConfigError, match="expected numbers"):
        env.step("steady")
    with pytest.raises(ConfigError, match="2 environments"):
        env.reset(seed=[1, 2, 3])
    for seed in (True, 1.5, [1, "2"]):
        with pytest.raises(ConfigError, match="seed must be"):
            env.reset(seed=seed)
    with pytest.raises(ConfigError, match="GiB"):
        FwmavVectorEnv(10 ** 5)
    with pytest.raises(ConfigError, match="no options"):
        env.reset(options={"reset_mask": np.ones(2, bool)})
    for n in (0, 2.0, True):
        with pytest.raises(ConfigError, match="num_envs"):
            FwmavVectorEnv(n)
    with pytest.raises(ConfigError, match="autoreset_mode"):
        FwmavVectorEnv(2, autoreset_mode="Disabled")
