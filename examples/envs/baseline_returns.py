"""Episode returns of the paper's model-based controller flown as a policy through the
environments (the baseline of docs/envs.md), and of the hover action for comparison.

    python examples/envs/baseline_returns.py [--seeds 5]

Each row: ``fwmav/Hover-v0`` or ``fwmav/Track-v0`` on the rigid body (1 kHz, 5 s: 5000
steps), the flapping wings or the motor-driven wings (34 Hz, 5 s: 170 steps), with their
default scenarios; the mean and standard deviation of the return over the seeds 0, 1, ...,
the mean number of steps and how the episodes ended. ``benchmarks/check_docs.py`` checks
the table of docs/envs.md against :func:`measure`.
"""
import argparse
from collections import Counter

import numpy as np

from fwmav.envs import FwmavEnv
from fwmav.envs.baseline import ModelBasedPolicy, run_episode


def measure(seeds=5):
    """``{(env id, plant, policy): (mean return, its std, mean steps, "outcome n, ...")}``."""
    out = {}
    for task, name in (("hover", "fwmav/Hover-v0"), ("track", "fwmav/Track-v0")):
        for plant in ("rigid", "flapping", "flapping-motor"):
            env = FwmavEnv(task, plant)
            hover = np.zeros(len(env.action_names))
            for label, policy in (("model-based", ModelBasedPolicy(env)),
                                  ("hover action", lambda obs: hover)):
                runs = [run_episode(env, policy, seed=s) for s in range(seeds)]
                returns = [r[0] for r in runs]
                ended = Counter(r[2]["outcome"] for r in runs)
                out[name, plant, label] = (float(np.mean(returns)), float(np.std(returns)),
                                           float(np.mean([r[1] for r in runs])),
                                           ", ".join(f"{k} {v}" for k, v in sorted(ended.items())))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    args = ap.parse_args()
    print(f"{'env':18}{'plant':16}{'policy':14}{'return':>18}{'steps':>8}  ended")
    for (name, plant, label), (mean, std, steps, ended) in measure(args.seeds).items():
        print(f"{name:18}{plant:16}{label:14}{mean:10.1f} ± {std:5.1f}{steps:8.0f}  {ended}")


if __name__ == "__main__":
    main()
