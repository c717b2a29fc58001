"""Policy files: an MLP evaluated in NumPy, its normalisation and stacked observations."""
from pathlib import Path

import numpy as np
import pytest

from fwmav.envs.policy import Policy, load_policy, save_policy
from fwmav.errors import ConfigError


def small(history=2, size=3, seed=0):
    rng = np.random.default_rng(seed)
    layers = [(rng.normal(size=(5, size * history)), rng.normal(size=5)),
              (rng.normal(size=(2, 5)), rng.normal(size=2))]
    return Policy(layers, rng.normal(size=size * history), rng.uniform(0.5, 2, size * history),
                  obs_clip=3.0, obs_epsilon=1e-8, history=history, meta={"steps": 7})


def by_hand(policy, stacked):
    x = np.clip((stacked - policy.mean) / np.sqrt(policy.var + 1e-8), -3.0, 3.0)
    (w0, b0), (w1, b1) = policy.layers
    return np.clip(w1 @ np.tanh(w0 @ x + b0) + b1, -1.0, 1.0)


def test_the_network_sees_the_last_observations_oldest_first_padded_by_the_first():
    policy = small()
    a, b, c = np.array([0.1, 0.2, 0.3]), np.array([1.0, -1.0, 0.5]), np.array([0.0, 2.0, 1.0])
    np.testing.assert_allclose(policy(a), by_hand(policy, np.concatenate([a, a])))
    np.testing.assert_allclose(policy(b), by_hand(policy, np.concatenate([a, b])))
    np.testing.assert_allclose(policy(c), by_hand(policy, np.concatenate([b, c])))
    policy.reset()
    np.testing.assert_allclose(policy(c), by_hand(policy, np.concatenate([c, c])))


def test_filtered_errors_follow_their_recursion_from_zero_after_each_reset(tmp_path):
    rng = np.random.default_rng(2)
    layers = [(rng.normal(size=(4, 3 + 2)), rng.normal(size=4)),
              (rng.normal(size=(1, 4)), rng.normal(size=1))]
    policy = Policy(layers, np.zeros(5), np.ones(5), obs_clip=50.0, history=1,
                    filter_pairs=[[0, 2], [1, 2]], filter_decay=0.75)
    back = load_policy(save_policy(tmp_path / "f.npz", policy))
    (w0, b0), (w1, b1) = policy.layers
    for p in (policy, back):
        f = np.zeros(2)
        for _ in range(2):
            p.reset()
            f[:] = 0.0
            for obs in np.random.default_rng(3).normal(size=(6, 3)):
                f = 0.75 * f + 0.25 * np.array([obs[0] - obs[2], obs[1] - obs[2]])
                x = np.concatenate((obs, f)) / np.sqrt(1.0 + 1e-8)
                expected = np.clip(w1 @ np.tanh(w0 @ x + b0) + b1, -1.0, 1.0)
                np.testing.assert_allclose(p(obs), expected, rtol=1e-12)
    with pytest.raises(ConfigError, match="index the 3 numbers"):
        Policy(layers, np.zeros(5), np.ones(5), filter_pairs=[[0, 3], [1, 2]])
    with pytest.raises(ConfigError, match="filter_decay"):
        Policy(layers, np.zeros(5), np.ones(5), filter_pairs=[[0, 1], [1, 2]], filter_decay=1.0)


def test_a_saved_policy_loads_as_the_same_function(tmp_path):
    policy = small()
    back = load_policy(save_policy(tmp_path / "p.npz", policy))
    for obs in np.random.default_rng(1).normal(size=(5, 3)):
        np.testing.assert_array_equal(back(obs), policy(obs))
    assert back.meta == {"steps": 7} and back.history == 2


def test_bad_policy_files_are_one_clear_error(tmp_path):
    with pytest.raises(ConfigError, match="no such policy file"):
        load_policy(tmp_path / "none.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(ConfigError, match="not a policy file numpy can read"):
        load_policy(tmp_path / "junk.npz")
    np.savez(tmp_path / "partial.npz", weight_0=np.ones((2, 2)))
    with pytest.raises(ConfigError, match="not a policy file of fwmav"):
        load_policy(tmp_path / "partial.npz")
    with pytest.raises(ConfigError, match="expected an observation of 3"):
        small()(np.zeros(4))


SHIPPED = Path(__file__).resolve().parents[2] / "examples" / "envs" / "policies"


def _errors(env, policy, seed):
    """Length, return and rms position (m) and attitude (rad) errors over the last 80 % of
    an episode, from the true errors in ``info["error"]``."""
    obs, _ = env.reset(seed=seed)
    policy.reset()
    seen, done, total = [], False, 0.0
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        seen.append(info["error"].copy())
        total += reward
        done = terminated or truncated
    e = np.array(seen)[len(seen) // 5:]
    return (len(seen), total, np.sqrt(np.mean(np.sum(e[:, 3:6] ** 2, axis=1))),
            np.sqrt(np.mean(np.sum(e[:, 0:3] ** 2, axis=1))))


def _fly_shipped(plant):
    """The shipped Hover policy of ``plant`` and the baseline over the unseen seeds 100-119:
    (lengths, mean return, rms errors) of each, and the full length."""
    gymnasium = pytest.importorskip("gymnasium")
    import fwmav.envs  # noqa: F401
    from fwmav.envs import load_policy
    from fwmav.envs.baseline import ModelBasedPolicy
    policy = load_policy(SHIPPED / f"hover-{plant}.npz")
    assert policy.meta["algorithm"].startswith("PPO") and policy.pairs.shape == (6, 2)
    env = gymnasium.make("fwmav/Hover-v0", plant=plant)
    flown = [np.array([_errors(env, p, seed) for seed in range(100, 120)])
             for p in (policy, ModelBasedPolicy(env.unwrapped))]
    return [(f[:, 0].tolist(), f[:, 1].mean(), np.sqrt(np.mean(f[:, 2:] ** 2, axis=0)))
            for f in flown], env.unwrapped.n_steps


def test_the_shipped_rigid_hover_policy_holds_every_unseen_episode_closer_than_the_baseline():
    # examples/envs/train_sb3.py, 30 million steps (docs/envs.md, "Training"): measured rms
    # errors 0.32 mm and 1.66 mrad over seeds 100-119, the baseline's 1.00 mm and 8.42 mrad;
    # returns 4984.6 and 4974.6
    ((lengths, ret, rms), (_, ret_baseline, rms_baseline)), full = _fly_shipped("rigid")
    assert lengths == [full] * 20
    assert np.all(rms <= rms_baseline), (rms, rms_baseline)
    assert ret >= ret_baseline, (ret, ret_baseline)


def test_the_shipped_flapping_hover_policy_holds_every_unseen_episode_within_twice_the_baseline():
    # examples/envs/train_sb3.py with --imitate (docs/envs.md, "Training"): measured rms
    # position 1.64 mm over seeds 100-119, the baseline's 1.63 mm; returns 167.9 and 168.0
    ((lengths, ret, rms), (_, ret_baseline, rms_baseline)), full = _fly_shipped("flapping")
    assert lengths == [full] * 20
    assert rms[0] <= 2.0 * rms_baseline[0], (rms, rms_baseline)
    assert ret >= 0.98 * ret_baseline, (ret, ret_baseline)
