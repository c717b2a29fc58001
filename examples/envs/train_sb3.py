"""Train a policy for fwmav/Hover-v0 with stable-baselines3 (PPO), and compare it with the
paper's model-based controller flown through the same environment.

Not a dependency of fwmav and not run by its tests: ``pip install stable-baselines3`` (it
brings PyTorch) beside ``pip install 'fwmav[gym]'``. Usage::

    python examples/envs/train_sb3.py --plant rigid --steps 2000000 --envs 2
    python examples/envs/train_sb3.py --plant flapping --steps 300000

The rigid body is sampled at 1 kHz, so a 5 s episode is 5000 steps; ``--duration`` shortens
the episodes, ``--rate`` lowers the control rate (``[control] sample_rate``; the flapping
plant keeps its one step a wingbeat). Observations are in physical units of very different
sizes (rad, m, rad/s), so they are normalised on the fly (``VecNormalize``). The model and
the normaliser's statistics are saved to ``--out``.
"""
import argparse
from pathlib import Path

import numpy as np

import fwmav.envs  # noqa: F401  (registers fwmav/Hover-v0 and fwmav/Track-v0)
from fwmav.envs.baseline import ModelBasedPolicy, run_episode


def make_env(plant, duration, rate):
    import gymnasium
    overrides = {"control.sample_rate": rate} if rate and plant == "rigid" else None
    return gymnasium.make("fwmav/Hover-v0", plant=plant, duration=duration,
                          overrides=overrides)


def evaluate(env, act, seeds):
    """Mean and standard deviation of the returns of ``act(obs)`` over ``seeds``."""
    returns = [run_episode(env, act, seed=s)[0] for s in seeds]
    return float(np.mean(returns)), float(np.std(returns))


def main():
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv, VecNormalize

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plant", choices=("rigid", "flapping"), default="rigid")
    ap.add_argument("--steps", type=int, default=1_000_000, help="environment steps")
    ap.add_argument("--envs", type=int, default=2, help="environments in parallel")
    ap.add_argument("--duration", type=float, default=2.0, help="s per episode")
    ap.add_argument("--rate", type=float, default=None, help="Hz, rigid body only")
    ap.add_argument("--out", type=Path, default=Path("out/sb3"))
    args = ap.parse_args()

    def factory():
        return make_env(args.plant, args.duration, args.rate)

    venv = make_vec_env(factory, n_envs=args.envs,
                        vec_env_cls=SubprocVecEnv if args.envs > 1 else None)
    venv = VecNormalize(venv, norm_obs=True, norm_reward=False)
    model = PPO("MlpPolicy", venv, n_steps=2048, batch_size=256, gamma=0.995,
                learning_rate=3e-4, verbose=1, seed=0)
    model.learn(total_timesteps=args.steps)
    args.out.mkdir(parents=True, exist_ok=True)
    model.save(args.out / f"ppo-hover-{args.plant}")
    venv.save(args.out / f"vecnormalize-hover-{args.plant}.pkl")

    env = factory()
    venv.training = False

    def learned(obs):
        action, _ = model.predict(venv.normalize_obs(obs[None, :]), deterministic=True)
        return action[0]

    seeds = range(100, 105)
    print("PPO            return %.1f ± %.1f" % evaluate(env, learned, seeds))
    print("model-based    return %.1f ± %.1f" % evaluate(env, ModelBasedPolicy(env), seeds))
    print(f"(at most {env.unwrapped.n_steps} per episode)")


if __name__ == "__main__":
    main()
