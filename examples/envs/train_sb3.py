"""Train a policy for fwmav/Hover-v0 (or Track-v0) with stable-baselines3 (PPO).

It trains on fwmav's batched vector environment, exports the policy as a weight file that
flies without PyTorch (fwmav.envs.load_policy), and compares it with the paper's model-based
controller flown through the same environment.

Not a dependency of fwmav and not run by its tests: ``pip install stable-baselines3`` (it
brings PyTorch) beside ``pip install 'fwmav[gym]'``. Usage::

    python examples/envs/train_sb3.py --plant rigid --steps 30000000 --envs 64
    python examples/envs/train_sb3.py --plant flapping --steps 3000000 --duration 5 \
        --position-scale 0.003 --attitude-scale 0.03 --gamma 0.99 --log-std -2.5 \
        --imitate 5 --imitate-steps 600 --critic-rollouts 8

What the agent learns on, and what it is judged on:

- the environments are one :class:`fwmav.envs.FwmavVectorEnv` (``--envs`` of them stepped in
  one compiled call, same-step autoreset), seen by SB3 through :class:`Batched`, which
  computes for all of them at once what the network sees and the training reward;
- the reward it is trained on is half the environment's tracking factor and half the same
  with sharper error scales (``--position-scale``, ``--attitude-scale``: the shipped 5 cm and
  0.2 rad are flat near the reference, where the errors are millimetres), with the
  environment's action factor and a factor for the change of action between steps
  (``--rate-weight``, which keeps a policy on noisy measurements from chattering; a factor,
  not a penalty, so that every reward is positive and ending an episode early never pays);
- the network sees the last ``--stack`` observations (a filter window over the sensors'
  noise) and the measured attitude and position errors filtered with the time constant
  ``--filter-time`` (a memory of the slowly varying error, which the disturbance observers
  give the baseline), each normalised by the running statistics of ``VecNormalize``; the
  weight file keeps both (:class:`fwmav.envs.policy.Policy`);
- with ``--imitate ROUNDS`` it starts from the paper's model-based controller: the network
  first imitates it (DAgger), then the critic alone learns the values of that network, then
  PPO goes on as from scratch (``imitation.py``);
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
from fwmav.envs import FwmavVectorEnv
from fwmav.envs.baseline import ModelBasedPolicy
from fwmav.envs.policy import Policy, load_policy, save_policy

EVALUATION_SEEDS = range(100, 120)


#: The (measured, reference) entries of an observation whose difference is filtered: the
#: attitude, then the position (fwmav.envs.episode.OBSERVATION_NAMES).
PAIRS = [[0, 12], [1, 13], [2, 14], [6, 21], [7, 22], [8, 23]]


def batched_vec_env():
    """The class :class:`Batched`, defined once stable-baselines3 is imported."""
    from gymnasium import spaces
    from stable_baselines3.common.vec_env import VecEnv

    class Batched(VecEnv):
        """A FwmavVectorEnv as SB3's VecEnv: the stacked observations and filtered errors
        (as :class:`fwmav.envs.policy.Policy` computes them) and the training reward
        (the module docstring), for every environment at once. The shipped reward's return
        of each episode is put in its last ``info["shipped_return"]``."""

        def __init__(self, n, args):
            self.env = FwmavVectorEnv(n, args.task, args.plant, duration=args.duration,
                                      autoreset_mode="SameStep")
            self.stack, self.pairs = args.stack, np.array(PAIRS)
            period = 1.0 / self.env.envs[0].scenario.sample_rate
            self.decay = float(np.exp(-period / args.filter_time))
            spec = self.env.reward_spec
            self.scales = ((spec.position_scale, spec.attitude_scale),
                           (args.position_scale, args.attitude_scale))
            self.rate_weight, self.weight = args.rate_weight, spec.action_weight
            size = self.stack * self.env.single_observation_space.shape[0] + len(PAIRS)
            space = spaces.Box(-np.inf, np.inf, (size,), np.float64)
            super().__init__(n, space, self.env.single_action_space)
            self._actions = None

        # the features of Policy: stacked observations, then the filtered errors
        def _start(self, rows, obs):
            self.seen[rows] = obs[:, None, :]
            self.filtered[rows] = (1.0 - self.decay) * (obs[:, self.pairs[:, 0]]
                                                        - obs[:, self.pairs[:, 1]])
            self.last[rows], self.shipped[rows], self.started[rows] = 0.0, 0.0, False
            self.fresh[rows] = True             # for the experts of imitation.py

        def _features(self, seen, filtered):
            return np.concatenate((seen.reshape(len(seen), -1), filtered), axis=1)

        def reset(self):
            seeds = self._seeds if any(s is not None for s in self._seeds) else None
            obs, _ = self.env.reset(seed=seeds)
            self._reset_seeds()
            n = self.num_envs
            self.seen = np.zeros((n, self.stack, obs.shape[1]))
            self.filtered = np.zeros((n, len(PAIRS)))
            self.last = np.zeros((n, self.action_space.shape[0]))
            self.shipped, self.started = np.zeros(n), np.zeros(n, dtype=bool)
            self.fresh = np.ones(n, dtype=bool)
            self._start(np.arange(n), obs)
            self.raw = obs
            return self._features(self.seen, self.filtered)

        def step_async(self, actions):
            self._actions = np.asarray(actions, dtype=float)

        def step_wait(self):
            a = np.clip(self._actions, -1.0, 1.0)
            obs, reward, terminated, truncated, infos = self.env.step(self._actions)
            done = terminated | truncated
            last_obs, error = obs.copy(), infos["error"].copy()
            if done.any():
                rows = np.flatnonzero(done)
                last_obs[rows] = np.stack(infos["final_obs"][rows])
                error[rows] = infos["final_info"]["error"][rows]
            self.shipped += reward
            p2, q2 = np.sum(error[:, 3:6] ** 2, axis=1), np.sum(error[:, 0:3] ** 2, axis=1)
            tracking = sum(0.5 * np.exp(-0.5 * (p2 / lp ** 2 + q2 / lq ** 2))
                           for lp, lq in self.scales)
            shaped = tracking * (1.0 - self.weight * np.mean(a ** 2, axis=1))
            rate = 1.0 - self.rate_weight * np.mean((a - self.last) ** 2, axis=1) / 4.0
            shaped = np.where(self.started, shaped * rate, shaped)
            shaped = np.where(reward != 0.0, shaped, 0.0)   # 0: the loop stopped, or far away
            self.last, self.started[:] = a, True
            # the episode's features go on to its last observation
            self.seen = np.concatenate((self.seen[:, 1:], last_obs[:, None, :]), axis=1)
            self.filtered = (self.decay * self.filtered + (1.0 - self.decay)
                             * (last_obs[:, self.pairs[:, 0]] - last_obs[:, self.pairs[:, 1]]))
            features = self._features(self.seen, self.filtered)
            infos_out = [{} for _ in range(self.num_envs)]
            for i in np.flatnonzero(done):
                infos_out[i] = {"terminal_observation": features[i].copy(),
                                "TimeLimit.truncated": bool(truncated[i] and not terminated[i]),
                                "shipped_return": float(self.shipped[i])}
            if done.any():
                rows = np.flatnonzero(done)
                self._start(rows, obs[rows])
                features[rows] = self._features(self.seen[rows], self.filtered[rows])
            self.raw = obs
            return features, shaped.astype(np.float32), done, infos_out

        def close(self):
            self.env.close()

        def get_attr(self, attr_name, indices=None):
            envs = self.env.envs
            return [getattr(envs[i], attr_name) for i in self._get_indices(indices)]

        def set_attr(self, attr_name, value, indices=None):
            raise NotImplementedError(attr_name)

        def env_method(self, method_name, *args, indices=None, **kwargs):
            raise NotImplementedError(method_name)

        def env_is_wrapped(self, wrapper_class, indices=None):
            return [False] * len(self._get_indices(indices))

    return Batched


def export(model, venv, stack, decay, meta):
    """The SB3 policy as a :class:`fwmav.envs.policy.Policy` (tanh MLP, then the action)."""
    import torch
    linear = [m for m in model.policy.mlp_extractor.policy_net if isinstance(m, torch.nn.Linear)]
    linear.append(model.policy.action_net)
    layers = [(m.weight.detach().numpy().astype(float), m.bias.detach().numpy().astype(float))
              for m in linear]
    return Policy(layers, venv.obs_rms.mean, venv.obs_rms.var, venv.clip_obs, venv.epsilon,
                  stack, "tanh", meta, PAIRS, decay)


def check_export(model, venv, policy, args):
    """The exported network acts as the trained one on an episode's raw observations."""
    env = batched_vec_env()(1, args)
    env.seed(12345)
    features = env.reset()
    policy.reset()
    for _ in range(50):
        mine = policy(env.raw[0])
        theirs, _ = model.predict(venv.normalize_obs(features), deterministic=True)
        np.testing.assert_allclose(mine, np.clip(theirs[0], -1, 1), atol=1e-5)
        features, _, done, _ = env.step(theirs)
        assert not done[0]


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


#: The domain randomisation of the evaluation over 100 episodes: the controller's model of the
#: vehicle (what the baseline is told; the agent is told nothing) and the gusts' seeds, beside
#: the sensor noise that each episode draws anyway.
RANDOMISED = {"model_error.inertia_scale": {"uniform": [0.8, 1.2], "size": 3},
              "model_error.mass_scale": {"uniform": [0.9, 1.1]},
              "disturbance.attitude.gust.seed": {"integers": [0, 2 ** 31 - 1]},
              "disturbance.position.gust.seed": {"integers": [0, 2 ** 31 - 1]}}
RANDOMISED_SEEDS = range(1000, 1100)


def evaluate(plant, act, seeds=EVALUATION_SEEDS, duration=None, randomize=None, task="hover"):
    env = gymnasium.make(f"fwmav/{task.title()}-v0", plant=plant,   # as shipped: 5 s episodes
                         **({} if duration is None else {"duration": duration}),
                         **({} if randomize is None else {"randomize": randomize}))
    policy = act(env) if callable(act) and not hasattr(act, "layers") else act
    rows = [errors(env, policy, s) for s in seeds]
    full = env.unwrapped.n_steps
    return {"return_mean": float(np.mean([r[0] for r in rows])),
            "return_std": float(np.std([r[0] for r in rows])),
            "full_length": int(sum(r[1] == full for r in rows)), "episodes": len(rows),
            "position_rms_m": float(np.sqrt(np.mean([r[2] ** 2 for r in rows]))),
            "attitude_rms_rad": float(np.sqrt(np.mean([r[3] ** 2 for r in rows])))}


def evaluation(plant, policy, task="hover"):
    """The policy and the baseline on the environment as shipped (seeds 100-119) and under
    :data:`RANDOMISED` (seeds 1000-1099)."""
    return {"policy": evaluate(plant, policy, task=task),
            "baseline": evaluate(plant, ModelBasedPolicy, task=task),
            "policy_randomised": evaluate(plant, policy, RANDOMISED_SEEDS, randomize=RANDOMISED,
                                          task=task),
            "baseline_randomised": evaluate(plant, ModelBasedPolicy, RANDOMISED_SEEDS,
                                            randomize=RANDOMISED, task=task)}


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
    from stable_baselines3.common.vec_env import VecNormalize

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", choices=("hover", "track"), default="hover")
    ap.add_argument("--plant", choices=("rigid", "flapping"), default="rigid")
    ap.add_argument("--steps", type=int, default=30_000_000, help="environment steps")
    ap.add_argument("--envs", type=int, default=64, help="environments in the batch")
    ap.add_argument("--duration", type=float, default=2.0, help="s per training episode")
    ap.add_argument("--stack", type=int, default=4, help="observations the network sees")
    ap.add_argument("--filter-time", type=float, default=0.5,
                    help="s, time constant of the filtered errors")
    ap.add_argument("--position-scale", type=float, default=0.002, help="m")
    ap.add_argument("--attitude-scale", type=float, default=0.01, help="rad")
    ap.add_argument("--rate-weight", type=float, default=0.5)
    ap.add_argument("--n-steps", type=int, default=256, help="PPO steps per environment "
                                                              "and rollout")
    ap.add_argument("--gamma", type=float, default=0.998, help="PPO's discount per step")
    ap.add_argument("--learning-rate", type=float, default=3e-4)
    ap.add_argument("--log-std", type=float, default=-1.0,
                    help="initial log standard deviation of the actions")
    ap.add_argument("--imitate", type=int, default=0, metavar="ROUNDS",
                    help="start with ROUNDS of imitation of the model-based controller "
                         "(imitation.py)")
    ap.add_argument("--imitate-steps", type=int, default=1000, help="batch steps per round")
    ap.add_argument("--imitate-every", type=int, default=1, help="keep one step's label "
                                                                   "in this many")
    ap.add_argument("--imitate-noise", type=float, default=0.1, help="action noise (std)")
    ap.add_argument("--imitate-epochs", type=int, default=20)
    ap.add_argument("--critic-rollouts", type=int, default=10,
                    help="after imitation, rollouts that train the critic alone")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=Path("out/sb3"))
    ap.add_argument("--evaluate", type=Path, metavar="POLICY",
                    help="only evaluate this policy file (and the baseline)")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    if args.evaluate is not None:
        result = evaluation(args.plant, load_policy(args.evaluate), args.task)
        (args.out / "evaluation.json").write_text(json.dumps(result, indent=2))
        print(json.dumps(result, indent=2))
        return

    batch = batched_vec_env()(args.envs, args)
    batch.seed(args.seed)
    venv = VecNormalize(batch, norm_obs=True, norm_reward=False)
    hyper = dict(n_steps=args.n_steps, batch_size=args.n_steps * args.envs // 4, gamma=args.gamma,
                 gae_lambda=0.95, learning_rate=args.learning_rate, ent_coef=0.0, clip_range=0.2,
                 n_epochs=5, policy_kwargs={"net_arch": [128, 128],
                                             "log_std_init": args.log_std})
    import torch
    torch.set_num_threads(2)             # the batch and the network take turns on the cores
    model = PPO("MlpPolicy", venv, verbose=0, seed=args.seed, **hyper)
    start, curve = time.perf_counter(), []
    imitated, callbacks = {}, []
    if args.imitate:
        import imitation
        losses = imitation.imitate(model, venv, batch, args.imitate, args.imitate_steps,
                                   args.imitate_noise, args.imitate_epochs,
                                   np.random.default_rng(args.seed), args.imitate_every)
        imitated = {"rounds": args.imitate, "steps": args.imitate * args.imitate_steps
                    * args.envs, "every": args.imitate_every, "noise": args.imitate_noise,
                    "epochs": args.imitate_epochs,
                    "action_mse": losses, "critic_rollouts": args.critic_rollouts,
                    "seconds": round(time.perf_counter() - start)}
        callbacks.append(imitation.critic_first(args.critic_rollouts))
        save_policy(args.out / f"{args.task}-{args.plant}-imitated.npz",
                    export(model, venv, args.stack, batch.decay, {"imitation": imitated}))
    offset = imitated.get("steps", 0)
    finished = []

    class Curve(BaseCallback):
        def _on_rollout_end(self):
            curve.append((offset + self.num_timesteps, time.perf_counter() - start,
                          float(np.mean(finished)) if finished else float("nan"), len(finished)))
            print("%9d steps %7.0f s  shipped return %.1f (%d episodes)" % curve[-1],
                  flush=True)
            finished.clear()

        def _on_step(self):
            finished.extend(i["shipped_return"] for i in self.locals["infos"]
                            if "shipped_return" in i)
            return True
    model.learn(total_timesteps=args.steps, callback=[Curve(), *callbacks])
    with open(args.out / "curve.csv", "w", newline="") as f:
        csv.writer(f).writerows([("steps", "seconds", "return", "episodes"), *curve])

    venv.training = False
    meta = {"algorithm": "PPO (stable-baselines3)", "steps": args.steps, "seed": args.seed,
            "environment": f"fwmav/{args.task.title()}-v0, plant={args.plant}, "
                           f"{args.duration} s episodes, "
                           f"{args.envs} in a FwmavVectorEnv",
            "hyperparameters": hyper, "position_scale": args.position_scale,
            "attitude_scale": args.attitude_scale, "rate_weight": args.rate_weight,
            "stack": args.stack, "filter_time": args.filter_time,
            "imitation": imitated, "seconds": round(time.perf_counter() - start)}
    policy = export(model, venv, args.stack, batch.decay, meta)
    check_export(model, venv, policy, args)
    path = save_policy(args.out / f"{args.task}-{args.plant}.npz", policy)
    result = {**evaluation(args.plant, load_policy(path), args.task), "meta": meta}
    short = evaluate(args.plant, ModelBasedPolicy, duration=args.duration, task=args.task)
    result["baseline_training_episodes"] = short
    curve_figure(curve, short["return_mean"], args.out / "curve.png",
                 f"PPO on fwmav/{args.task.title()}-v0 ({args.plant}), {args.duration:g} s "
                 f"episodes" + (f", after {offset:,} steps of imitation" if offset else ""))
    (args.out / "evaluation.json").write_text(json.dumps(result, indent=2))
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
