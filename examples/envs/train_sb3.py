"""Train a policy for fwmav/Hover-v0 with stable-baselines3 (PPO), export it as a weight file
that flies without PyTorch (fwmav.envs.load_policy), and compare it with the paper's
model-based controller flown through the same environment.

Not a dependency of fwmav and not run by its tests: ``pip install stable-baselines3`` (it
brings PyTorch) beside ``pip install 'fwmav[gym]'``. Usage::

    python examples/envs/train_sb3.py --plant rigid --steps 3000000 --envs 2
    python examples/envs/train_sb3.py --plant flapping --steps 300000

What the agent learns on, and what it is judged on:

- the reward it is trained on is half the environment's tracking factor and half the same
  with sharper error scales (``--position-scale``, ``--attitude-scale``: the shipped 5 cm and
  0.2 rad are flat near the reference, where the errors are millimetres), with the
  environment's action factor and a factor for the change of action between steps
  (``--rate-weight``, which keeps a policy on noisy measurements from chattering; a factor,
  not a penalty, so that every reward is positive and ending an episode early never pays);
- the network sees the last ``--stack`` observations (a filter window over the sensors'
  noise), each normalised by the running statistics of ``VecNormalize``;
- it is judged on the environment as shipped: rms position and attitude errors over the
  last 80 % of each 5 s episode (``info["error"]``, the true errors), on unseen seeds
  (100–119), and the return of the shipped reward, beside the baseline's.

Writes to ``--out``: the policy (``POLICY.npz``), the learning curve (``curve.csv``: steps,
wall seconds, mean shipped return of the episodes finished in the last rollout) and the
evaluation (``evaluation.json``).
"""
import argparse
import csv
import json
import time
from pathlib import Path

import gymnasium
import numpy as np

import fwmav.envs  # noqa: F401  (registers fwmav/Hover-v0 and fwmav/Track-v0)
from fwmav.envs.baseline import ModelBasedPolicy
from fwmav.envs.policy import Policy, load_policy, save_policy

EVALUATION_SEEDS = range(100, 120)


class Shaped(gymnasium.Wrapper):
    """The training reward: half the environment's own tracking factor, half the same with
    sharper scales (which tells millimetres apart where the shipped one is flat), times the
    environment's action factor and a factor ``1 − w mean(Δa²)/4`` for the change of
    action since the last step (in [1 − w, 1], so that the reward stays positive). The shipped
    reward's return of each episode is put in ``info["shipped_return"]`` at its end."""

    def __init__(self, env, position_scale, attitude_scale, rate_weight):
        super().__init__(env)
        spec = env.unwrapped.reward_spec
        self.coarse = spec.position_scale, spec.attitude_scale
        self.fine = position_scale, attitude_scale
        self.rate_weight, self.weight = rate_weight, spec.action_weight

    def reset(self, **kwargs):
        self.last, self.shipped = None, 0.0
        return self.env.reset(**kwargs)

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.shipped += reward
        a = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        if reward != 0.0:                  # 0: the loop stopped, or far beyond the scales
            e = info["error"]
            p2, q2 = np.sum(e[3:6] ** 2), np.sum(e[0:3] ** 2)
            tracking = sum(0.5 * np.exp(-0.5 * (p2 / lp ** 2 + q2 / lq ** 2))
                           for lp, lq in (self.coarse, self.fine))
            reward = tracking * (1.0 - self.weight * np.mean(a ** 2))
            if self.last is not None:      # a factor, never a penalty below 0: a negative
                # reward would teach the agent to end its episodes early
                reward *= 1.0 - self.rate_weight * np.mean((a - self.last) ** 2) / 4.0
        self.last = a
        if terminated or truncated:
            info["shipped_return"] = self.shipped
        return obs, float(reward), terminated, truncated, info


def make_training_env(args):
    from gymnasium.wrappers import FlattenObservation, FrameStackObservation
    env = gymnasium.make("fwmav/Hover-v0", plant=args.plant, duration=args.duration)
    env = Shaped(env, args.position_scale, args.attitude_scale, args.rate_weight)
    if args.stack > 1:
        env = FlattenObservation(FrameStackObservation(env, args.stack))
    return env


def export(model, venv, stack, meta):
    """The SB3 policy as a :class:`fwmav.envs.policy.Policy` (tanh MLP, then the action)."""
    import torch
    linear = [m for m in model.policy.mlp_extractor.policy_net if isinstance(m, torch.nn.Linear)]
    linear.append(model.policy.action_net)
    layers = [(m.weight.detach().numpy().astype(float), m.bias.detach().numpy().astype(float))
              for m in linear]
    return Policy(layers, venv.obs_rms.mean, venv.obs_rms.var, venv.clip_obs, venv.epsilon,
                  stack, "tanh", meta)


def check_export(model, venv, policy, env, stack):
    """The exported network acts as the trained one on an episode's observations."""
    obs, _ = env.reset(seed=12345)
    policy.reset()
    raw = env.unwrapped._episode.obs.copy()
    for _ in range(50):
        mine = policy(raw)
        theirs, _ = model.predict(venv.normalize_obs(obs[None, :]), deterministic=True)
        np.testing.assert_allclose(mine, np.clip(theirs[0], -1, 1), atol=1e-5)
        obs, *_ = env.step(theirs[0])
        raw = env.unwrapped._episode.obs.copy()


def errors(env, act, seed):
    """Return, steps, and rms position (m) and attitude (rad) errors over the last 80 %."""
    obs, info = env.reset(seed=seed)
    if hasattr(act, "reset"):
        act.reset()
    total, seen, done = 0.0, [], False
    while not done:
        obs, reward, terminated, truncated, info = env.step(act(obs))
        total += reward
        seen.append(info["error"].copy())
        done = terminated or truncated
    e = np.array(seen)[len(seen) // 5:]
    return (total, len(seen), float(np.sqrt(np.mean(np.sum(e[:, 3:6] ** 2, axis=1)))),
            float(np.sqrt(np.mean(np.sum(e[:, 0:3] ** 2, axis=1)))))


def evaluate(plant, act, seeds=EVALUATION_SEEDS, duration=None):
    env = gymnasium.make("fwmav/Hover-v0", plant=plant,       # as shipped: 5 s episodes
                         **({} if duration is None else {"duration": duration}))
    policy = act(env) if callable(act) and not hasattr(act, "layers") else act
    rows = [errors(env, policy, s) for s in seeds]
    full = env.unwrapped.n_steps
    return {"return_mean": float(np.mean([r[0] for r in rows])),
            "return_std": float(np.std([r[0] for r in rows])),
            "full_length": int(sum(r[1] == full for r in rows)), "episodes": len(rows),
            "position_rms_m": float(np.sqrt(np.mean([r[2] ** 2 for r in rows]))),
            "attitude_rms_rad": float(np.sqrt(np.mean([r[3] ** 2 for r in rows])))}


def curve_figure(curve, baseline, path, title):
    """Return of the training episodes against environment steps and against wall time,
    the baseline's return on episodes of the same length dashed."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    steps, seconds, returns = (np.array([row[i] for row in curve], float) for i in range(3))
    figure = Figure(figsize=(9.0, 3.6))
    FigureCanvasAgg(figure)
    for panel, x, label in zip(figure.subplots(1, 2, sharey=True), (steps, seconds / 60.0),
                               ("environment steps", "wall time (min, 2 cores)")):
        panel.plot(x, returns, color="tab:blue", lw=1.2, label="PPO")
        panel.axhline(baseline, color="0.3", ls="--", lw=1.0, label="model-based baseline")
        panel.set_xlabel(label)
        panel.grid(True, alpha=0.3)
    figure.axes[0].set_ylabel("return of a training episode")
    figure.axes[0].legend(loc="lower right", fontsize="small")
    figure.suptitle(title, fontsize="medium")
    figure.tight_layout()
    figure.savefig(path, dpi=100)


def main():
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv, VecNormalize

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plant", choices=("rigid", "flapping"), default="rigid")
    ap.add_argument("--steps", type=int, default=3_000_000, help="environment steps")
    ap.add_argument("--envs", type=int, default=2, help="environments in parallel")
    ap.add_argument("--duration", type=float, default=2.0, help="s per training episode")
    ap.add_argument("--stack", type=int, default=8, help="observations the network sees")
    ap.add_argument("--position-scale", type=float, default=0.002, help="m")
    ap.add_argument("--attitude-scale", type=float, default=0.01, help="rad")
    ap.add_argument("--rate-weight", type=float, default=0.5)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=Path("out/sb3"))
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    venv = make_vec_env(lambda: make_training_env(args), n_envs=args.envs, seed=args.seed,
                        vec_env_cls=SubprocVecEnv if args.envs > 1 else None)
    venv = VecNormalize(venv, norm_obs=True, norm_reward=False)
    hyper = dict(n_steps=4096, batch_size=512, gamma=0.998, gae_lambda=0.95,
                 learning_rate=3e-4, ent_coef=0.0, clip_range=0.2, n_epochs=10)
    import torch
    torch.set_num_threads(1)             # the environments take the other core
    model = PPO("MlpPolicy", venv, verbose=0, seed=args.seed, **hyper)
    start, curve = time.perf_counter(), []

    finished = []

    class Curve(BaseCallback):
        def _on_rollout_end(self):
            curve.append((self.num_timesteps, time.perf_counter() - start,
                          float(np.mean(finished)) if finished else float("nan"), len(finished)))
            print("%9d steps %7.0f s  shipped return %.1f (%d episodes)" % curve[-1],
                  flush=True)
            finished.clear()

        def _on_step(self):
            finished.extend(i["shipped_return"] for i in self.locals["infos"]
                            if "shipped_return" in i)
            return True
    model.learn(total_timesteps=args.steps, callback=Curve())
    with open(args.out / "curve.csv", "w", newline="") as f:
        csv.writer(f).writerows([("steps", "seconds", "return", "episodes"), *curve])

    venv.training = False
    meta = {"algorithm": "PPO (stable-baselines3)", "steps": args.steps, "seed": args.seed,
            "environment": f"fwmav/Hover-v0, plant={args.plant}, {args.duration} s episodes",
            "hyperparameters": hyper, "position_scale": args.position_scale,
            "attitude_scale": args.attitude_scale, "rate_weight": args.rate_weight,
            "stack": args.stack, "seconds": round(time.perf_counter() - start)}
    policy = export(model, venv, args.stack, meta)
    check_export(model, venv, policy, make_training_env(args), args.stack)
    path = save_policy(args.out / f"hover-{args.plant}.npz", policy)
    result = {"policy": evaluate(args.plant, load_policy(path)),
              "baseline": evaluate(args.plant, ModelBasedPolicy), "meta": meta}
    short = evaluate(args.plant, ModelBasedPolicy, duration=args.duration)
    result["baseline_training_episodes"] = short
    curve_figure(curve, short["return_mean"], args.out / "curve.png",
                 f"PPO on fwmav/Hover-v0 ({args.plant}), {args.duration:g} s episodes")
    (args.out / "evaluation.json").write_text(json.dumps(result, indent=2))
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
