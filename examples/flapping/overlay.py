"""Fly a flapping scenario on the beating wings and on their wingbeat mean; overlay the two.

    python examples/flapping/overlay.py [SCENARIO] [--out FIGURE.png]

Writes the figure of docs/flapping-results.md (position, yaw and roll against the reference, on
both plants) and prints the rms errors over [5 s, end] of each.
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from fwmav import simulate  # noqa: E402
from fwmav.scenarios.model import load_scenario  # noqa: E402

PLANTS = (("flapping", "beating wings"), ("flapping-averaged", "wingbeat mean"))
AXES = ("x", "y", "z", "yaw", "roll")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", default="flapping-model-based")
    ap.add_argument("--out", default="flapping-overlay.png")
    args = ap.parse_args(argv)
    runs = {plant: simulate(load_scenario(args.scenario, {"plant.model": plant}))
            for plant, _ in PLANTS}
    fig, axes = plt.subplots(len(AXES), 1, figsize=(8, 10), sharex=True)
    for ax, axis in zip(axes, AXES):
        first = runs[PLANTS[0][0]]
        ax.plot(first.t, first[f"{axis}_ref"], "k:", lw=1, label="reference")
        for (plant, label), style in zip(PLANTS, ("-", "--")):
            ax.plot(runs[plant].t, runs[plant][axis], style, lw=1, label=label)
        ax.set_ylabel(f"{axis} ({'m' if axis in 'xyz' else 'rad'})")
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle(f"{args.scenario}: the beating wings and their wingbeat mean")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    for plant, label in PLANTS:
        r = runs[plant]
        late = r.t >= 5.0
        print(f"{label:14s}", "  ".join(
            f"{a} {np.sqrt(np.mean(r[f'e_{a}'][late] ** 2)):.2g}" for a in AXES))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
