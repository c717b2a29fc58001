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


def test_the_shipped_rigid_hover_policy_flies_every_unseen_episode_full_length():
    # examples/envs/train_sb3.py, 2.5 million steps (docs/envs.md, "Training"): measured
    # 4919 +- 162 over seeds 100-119, every episode full length, rms errors 4.0 mm and
    # 15.1 mrad over the last 80 % (the baseline's 1.0 mm and 8.4 mrad: not yet as good).
    gymnasium = pytest.importorskip("gymnasium")
    import fwmav.envs  # noqa: F401
    from fwmav.envs import load_policy
    from fwmav.envs.baseline import run_episode
    policy = load_policy(SHIPPED / "hover-rigid.npz")
    assert policy.meta["algorithm"].startswith("PPO") and policy.history == 8
    env = gymnasium.make("fwmav/Hover-v0")
    returns, lengths = [], []
    for seed in range(100, 120):
        total, steps, info = run_episode(env, policy, seed=seed)
        returns.append(total)
        lengths.append(steps)
    assert lengths == [env.unwrapped.n_steps] * 20
    assert np.mean(returns) > 4850
