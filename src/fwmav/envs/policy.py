"""Trained policies as small weight files that fly without PyTorch.

A policy file (``.npz``) holds a multilayer perceptron and what it needs around it:

- ``obs_mean``, ``obs_var``, ``obs_clip``, ``obs_epsilon``: the observation's normalisation,
  ``clip((o − mean) / sqrt(var + ε), −clip, clip)`` (stable-baselines3's ``VecNormalize``);
- ``history``: how many observations the network sees, oldest first (1: the last one only;
  the first observation of an episode stands in for those before it, as gymnasium's
  ``FrameStackObservation`` pads);
- optionally ``filter_pairs`` (k × 2 indices into the observation) and ``filter_decay`` λ:
  after the observations the network sees k filtered errors, each
  ``f ← λ f + (1 − λ)(o[m] − o[r])`` at every call for its pair ``(m, r)`` (a measured
  signal and its reference), from ``f = 0`` at ``reset``: a memory of the slowly varying
  error that a few observations cannot hold;
- ``weight_0, bias_0, …, weight_{n−1}, bias_{n−1}``: the layers, ``tanh`` between them
  (``activation`` names another: ``relu``), none after the last;
- ``meta``: a JSON text of how it was trained (algorithm, steps, seed, environment), kept
  as given.

:func:`load_policy` returns a :class:`Policy`, ``policy(obs) -> action`` clipped to [−1, 1],
usable with :func:`fwmav.envs.baseline.run_episode` (which calls its ``reset``).
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..errors import ConfigError

_ACTIVATIONS = {"tanh": np.tanh, "relu": lambda x: np.maximum(x, 0.0)}


class Policy:
    """A deterministic MLP policy on normalised, stacked observations."""

    def __init__(self, layers, obs_mean, obs_var, obs_clip=10.0, obs_epsilon=1e-8, history=1,
                 activation="tanh", meta=None, filter_pairs=(), filter_decay=0.0):
        self.layers = [(np.asarray(w, float), np.asarray(b, float)) for w, b in layers]
        self.mean, self.var = np.asarray(obs_mean, float), np.asarray(obs_var, float)
        self.clip, self.epsilon = float(obs_clip), float(obs_epsilon)
        self.history = int(history)
        self.pairs = np.asarray(filter_pairs, dtype=np.int64).reshape(-1, 2)
        self.decay = float(filter_decay)
        if not 0.0 <= self.decay < 1.0:
            raise ConfigError(f"policy: filter_decay must be in [0, 1), got {filter_decay!r}")
        if activation not in _ACTIVATIONS:
            raise ConfigError(f"policy activation {activation!r}: give one of "
                              f"{', '.join(_ACTIVATIONS)}")
        self.activation = activation
        self.meta = dict(meta or {})
        size = self.layers[0][0].shape[1]
        if self.mean.shape != (size,) or self.var.shape != (size,):
            raise ConfigError(f"policy: the normalisation has {self.mean.size} entries, its "
                              f"first layer takes {size}")
        for (w, b), (w_next, _) in zip(self.layers, self.layers[1:] + [(None, None)]):
            if b.shape != (w.shape[0],) or (w_next is not None and
                                            w_next.shape[1] != w.shape[0]):
                raise ConfigError("policy: its layers do not fit one another")
        stacked = size - len(self.pairs)
        if stacked <= 0 or stacked % self.history:
            raise ConfigError(f"policy: {size} inputs are not {self.history} observations and "
                              f"{len(self.pairs)} filtered errors")
        self.observation_size = stacked // self.history
        if self.pairs.size and not (0 <= self.pairs.min()
                                    and self.pairs.max() < self.observation_size):
            raise ConfigError(f"policy: filter_pairs must index the {self.observation_size} "
                              f"numbers of an observation")
        self.reset()

    def reset(self):
        """Forget the observations of the last episode."""
        self._seen = None
        self._filtered = np.zeros(len(self.pairs))

    def __call__(self, obs):
        obs = np.asarray(obs, dtype=float).reshape(-1)
        if obs.size != self.observation_size:
            raise ConfigError(f"policy: expected an observation of {self.observation_size} "
                              f"numbers, got {obs.size}")
        if self._seen is None:
            self._seen = np.tile(obs, (self.history, 1))
        else:
            self._seen = np.vstack((self._seen[1:], obs))
        if self.pairs.size:
            self._filtered = (self.decay * self._filtered
                              + (1.0 - self.decay) * (obs[self.pairs[:, 0]] - obs[self.pairs[:, 1]]))
        x = np.concatenate((self._seen.reshape(-1), self._filtered))
        x = (x - self.mean) / np.sqrt(self.var + self.epsilon)
        x = np.clip(x, -self.clip, self.clip)
        act = _ACTIVATIONS[self.activation]
        for k, (w, b) in enumerate(self.layers):
            x = w @ x + b
            if k < len(self.layers) - 1:
                x = act(x)
        return np.clip(x, -1.0, 1.0)


def save_policy(path, policy: Policy) -> Path:
    """Write ``policy`` to ``path`` (.npz) as :func:`load_policy` reads it."""
    arrays = {"obs_mean": policy.mean, "obs_var": policy.var, "obs_clip": policy.clip,
              "obs_epsilon": policy.epsilon, "history": policy.history,
              "activation": policy.activation, "meta": json.dumps(policy.meta)}
    if policy.pairs.size:
        arrays["filter_pairs"], arrays["filter_decay"] = policy.pairs, policy.decay
    for k, (w, b) in enumerate(policy.layers):
        arrays[f"weight_{k}"], arrays[f"bias_{k}"] = w, b
    path = Path(path)
    np.savez_compressed(path, **arrays)
    return path


def load_policy(path) -> Policy:
    """The policy in the ``.npz`` file ``path`` (see the module docstring)."""
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = dict(data)
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such policy file") from None
    except (OSError, ValueError) as exc:
        raise ConfigError(f"{path}: not a policy file numpy can read ({exc})") from None
    try:
        n = sum(1 for key in arrays if key.startswith("weight_"))
        layers = [(arrays[f"weight_{k}"], arrays[f"bias_{k}"]) for k in range(n)]
        return Policy(layers, arrays["obs_mean"], arrays["obs_var"],
                      float(arrays["obs_clip"]), float(arrays["obs_epsilon"]),
                      int(arrays["history"]), str(arrays["activation"]),
                      json.loads(str(arrays["meta"])), arrays.get("filter_pairs", ()),
                      float(arrays.get("filter_decay", 0.0)))
    except (KeyError, ValueError, IndexError) as exc:
        raise ConfigError(f"{path}: not a policy file of fwmav (missing or bad {exc})") from None
