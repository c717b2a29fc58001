"""A start for PPO from the paper's model-based controller: imitation (DAgger), then the
critic alone, then PPO (``train_sb3.py --imitate``).

- **Imitation.** Rounds of ``--imitate-steps`` batch steps each: the first flown by the
  model-based controller (:class:`fwmav.envs.baseline.ModelBasedPolicy`, one per
  environment), the next ones by the network being trained, every action with Gaussian
  noise of ``--imitate-noise``; each step is labelled with the controller's action on what
  it measured (its observers run along whatever flew, as they would under the disturbance
  of a foreign command). After each round the actor of SB3's policy (the network that is
  exported) is fitted to all the labels so far by least squares (DAgger: Ross, Gordon and
  Bagnell 2011), on the features as ``VecNormalize`` normalises them, whose statistics
  are set from the same data.
- **The critic alone.** The first ``--critic-rollouts`` PPO rollouts update the value
  network only (the actor's parameters and log standard deviation frozen), so that the
  advantages that then move the actor come from a critic of this actor, not of a random one.
- **PPO** as from scratch after that.
"""
import numpy as np


def expert_labels(batch):
    """One :class:`ModelBasedPolicy` per environment of ``batch`` (a ``Batched``), called
    once per step on its raw observation: the controller's actions, clipped."""
    from fwmav.envs.baseline import ModelBasedPolicy
    experts = [ModelBasedPolicy(env) for env in batch.env.envs]

    def label():
        for i in np.flatnonzero(batch.fresh):
            experts[i].reset()
        batch.fresh[:] = False
        return np.clip(np.array([e(o) for e, o in zip(experts, batch.raw)]), -1.0, 1.0)
    return label


def actor(model, x):
    """The mean action of SB3's policy on normalised features ``x`` (a tensor)."""
    policy = model.policy
    return policy.action_net(policy.mlp_extractor.forward_actor(x))


def imitate(model, venv, batch, rounds, steps, noise, epochs, rng, every=1, log=print):
    """DAgger (the module docstring) on ``batch``; ``venv`` is the ``VecNormalize`` whose
    observation statistics are set from the features seen. Returns the rounds' mean
    squared action errors of the fitted actor on its data. One step in ``every`` is kept
    (the labels of a 1 kHz loop change little from one step to the next)."""
    import torch
    label = expert_labels(batch)
    features, targets, losses = [], [], []
    obs = batch.reset()
    for r in range(rounds):
        for step in range(steps):
            target = label()
            if r == 0:
                act = target
            else:
                with torch.no_grad():
                    x = torch.as_tensor(venv.normalize_obs(obs), dtype=torch.float32)
                    act = actor(model, x).numpy().astype(float)
            if step % every == 0:
                features.append(obs.copy())
                targets.append(target)
            obs, _, _, _ = batch.step(np.clip(act + noise * rng.standard_normal(act.shape),
                                              -1.0, 1.0))
        x_all, y_all = np.concatenate(features), np.concatenate(targets)
        venv.obs_rms.mean, venv.obs_rms.var = x_all.mean(axis=0), x_all.var(axis=0)
        venv.obs_rms.count = float(len(x_all))
        losses.append(fit(model, venv.normalize_obs(x_all), y_all, epochs, rng))
        log(f"imitation round {r}: {len(x_all)} labels, action mse {losses[-1]:.2e}")
    return losses


def fit(model, x, y, epochs, rng, batch_size=2048, learning_rate=1e-3):
    """Least squares of the actor on ``(x, y)``; returns its final mean squared error."""
    import torch
    optimiser = torch.optim.Adam(actor_parameters(model, log_std=False), lr=learning_rate)
    xt = torch.as_tensor(x, dtype=torch.float32)
    yt = torch.as_tensor(y, dtype=torch.float32)
    for _ in range(epochs):
        order = torch.as_tensor(rng.permutation(len(xt)))
        for start in range(0, len(xt), batch_size):
            rows = order[start:start + batch_size]
            loss = torch.mean((actor(model, xt[rows]) - yt[rows]) ** 2)
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
    with torch.no_grad():
        return float(torch.mean((actor(model, xt) - yt) ** 2))


def actor_parameters(model, log_std=True):
    """The parameters of the exported network (and the actions' log standard deviation)."""
    policy = model.policy
    return (list(policy.mlp_extractor.policy_net.parameters())
            + list(policy.action_net.parameters()) + ([policy.log_std] if log_std else []))


def critic_first(rollouts):
    """An SB3 callback that freezes the actor for the first ``rollouts`` rollouts."""
    from stable_baselines3.common.callbacks import BaseCallback

    class CriticFirst(BaseCallback):
        def _on_training_start(self):
            self.seen = 0
            self._freeze(rollouts > 0)

        def _freeze(self, frozen):
            for p in actor_parameters(self.model):
                p.requires_grad_(not frozen)

        def _on_rollout_end(self):
            self.seen += 1
            if self.seen == rollouts:
                self._freeze(False)

        def _on_step(self):
            return True
    return CriticFirst()
